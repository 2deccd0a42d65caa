//! The `render`, `trace` and `check` commands.

use super::progress::RowProgress;
use anyhow::{Context, Result};
use rayscope::diagram::{self, DiagramOptions};
use rayscope::render::{render_with, trace_pixel};
use rayscope::tracer::NoObserver;
use rayscope::{Scene, SceneError};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// `rayscope` with no command, or `rayscope app [SCENE]`: the debugger window.
#[cfg(feature = "app")]
pub fn app(scene: Option<std::path::PathBuf>) -> Result<ExitCode> {
    use rayscope::app::{self, SceneSource};
    let source = scene.map_or(SceneSource::Builtin, SceneSource::File);
    let local = Path::new("scenes");
    let scenes_dir =
        if local.is_dir() { local.to_owned() } else { Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes") };
    match app::run(source, &scenes_dir) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("rayscope: {e}");
            Ok(ExitCode::FAILURE)
        }
    }
}

/// Without the `app` feature there is no window: say where to go instead.
#[cfg(not(feature = "app"))]
pub fn app(_scene: Option<std::path::PathBuf>) -> Result<ExitCode> {
    println!(
        "rayscope: a step-through ray debugger.\n\n\
         This build has no debugger window (it was built without the `app` feature). Use:\n  \
         rayscope render [SCENE] -o out.png      render a scene (the built-in default if none)\n  \
         rayscope trace  [SCENE] --pixel X,Y     explain one pixel's colour as a ray tree\n  \
         rayscope diagram [SCENE] --pixel X,Y    draw the pixel's rays in a 2D cross-section\n  \
         rayscope check  SCENE                   validate a scene file\n\n\
         Run `rayscope --help` for every option."
    );
    Ok(ExitCode::SUCCESS)
}

pub fn render(scene: &Scene, output: &Path) -> Result<ExitCode> {
    let progress = RowProgress::new(scene.camera.height);
    let start = Instant::now();
    let rendered = render_with(scene, || NoObserver, &|| progress.row_done());
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    rendered.image.save_png(output)?;
    eprintln!(
        "rendered '{}' at {}x{} to {} in {:.2} s ({} rays, {:.2} Mrays/s)",
        scene.name,
        scene.camera.width,
        scene.camera.height,
        output.display(),
        seconds,
        rendered.stats.total(),
        rendered.stats.total() as f64 / seconds.max(1e-9) / 1e6
    );
    Ok(ExitCode::SUCCESS)
}

/// The tree of sample `k`, or an error naming how many samples there are.
fn sample_of(trace: &rayscope::raytree::PixelTrace, k: usize) -> Result<&rayscope::RayTree> {
    trace.sample(k).with_context(|| {
        format!(
            "--sample {k}: this pixel has samples 0 to {} ({} per pixel)",
            trace.samples.len() - 1,
            trace.samples.len()
        )
    })
}

pub fn trace(scene: &Scene, (x, y): (u32, u32), sample: usize, json: bool) -> Result<ExitCode> {
    let trace = trace_pixel(scene, x, y)?;
    sample_of(&trace, sample)?;
    if json {
        let text =
            serde_json::to_string_pretty(&trace.to_json(sample)).context("cannot serialise the ray tree")?;
        println!("{text}");
    } else {
        print!("{}", trace.to_text(sample));
    }
    Ok(ExitCode::SUCCESS)
}

pub fn check(path: &Path) -> Result<ExitCode> {
    match Scene::from_json_file(path) {
        Ok(scene) => {
            for w in &scene.warnings {
                eprintln!("warning: {w}");
            }
            println!("{}: ok: {}", path.display(), scene.summary());
            Ok(ExitCode::SUCCESS)
        }
        Err(SceneError::Invalid(diagnostics)) => {
            for d in &diagnostics {
                eprintln!("error: {d}");
            }
            eprintln!(
                "{}: {} problem{} found",
                path.display(),
                diagnostics.len(),
                if diagnostics.len() == 1 { "" } else { "s" }
            );
            Ok(ExitCode::FAILURE)
        }
        Err(e) => Err(e.into()),
    }
}

pub fn diagram(scene: &Scene, req: &super::DiagramArgs, output: &Path) -> Result<ExitCode> {
    let trace = trace_pixel(scene, req.pixel.0, req.pixel.1)?;
    let tree = sample_of(&trace, req.sample)?;
    let image = if req.side_by_side { Some(rayscope::render(scene)) } else { None };
    let mut options = DiagramOptions {
        plane: req.plane.into(),
        step: req.step.unwrap_or(usize::MAX),
        width: req.size.0,
        height: req.size.1,
        whole_scene: req.whole_scene,
        ..DiagramOptions::default()
    };
    let draw_one = |options: &DiagramOptions| -> Result<tiny_skia::Pixmap> {
        Ok(match &image {
            Some(image) => diagram::side_by_side(scene, &trace, req.sample, image, options)?,
            None => diagram::draw_pixel(scene, &trace, req.sample, options)?.pixmap,
        })
    };
    let save = |pixmap: &tiny_skia::Pixmap, path: &Path| -> Result<()> {
        pixmap.save_png(path).with_context(|| format!("cannot write PNG {}", path.display()))
    };
    if req.all_steps {
        let stem = output.file_stem().map_or("diagram".into(), |s| s.to_string_lossy().into_owned());
        let dir = output.parent().unwrap_or(Path::new(""));
        let count = diagram::step_count(tree);
        let mut frames = Vec::new();
        for step in 0..count {
            options.step = step;
            let pixmap = draw_one(&options)?;
            save(&pixmap, &dir.join(format!("{stem}-{step:03}.png")))?;
            if req.gif {
                frames.push(pixmap);
            }
        }
        eprintln!("wrote {count} steps to {}", dir.join(format!("{stem}-NNN.png")).display());
        if req.gif {
            let path = dir.join(format!("{stem}.gif"));
            super::animation::write_gif(&path, &frames)?;
            eprintln!("wrote {}", path.display());
        }
    } else {
        save(&draw_one(&options)?, output)?;
        eprintln!("wrote {}", output.display());
    }
    Ok(ExitCode::SUCCESS)
}
