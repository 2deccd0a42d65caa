//! The `app`, `render`, `trace`, `check` and `diagram` commands (`diagram --all-steps` is in [`steps`]).

use super::io::{StdoutClosed, note, outln};
use super::progress::RowProgress;
use anyhow::{Context, Result, bail};
use rayscope::diagram::{self, DiagramOptions};
use rayscope::output::{OutputError, Target, refuse_inputs, write_target};
use rayscope::render::{trace_pixel, try_render_with};
use rayscope::tracer::NoObserver;
use rayscope::{Scene, SceneError};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod steps;

/// `rayscope` with no command, or `rayscope app [SCENE]`: the debugger window.
#[cfg(feature = "app")]
pub fn app(scene: Option<PathBuf>, lesson: Option<PathBuf>, present: bool) -> Result<ExitCode> {
    use rayscope::app::{self, SceneSource, Start};
    let file = scene.clone();
    let source = scene.map_or(SceneSource::Builtin, SceneSource::File);
    let local = Path::new("scenes");
    let scenes_dir =
        if local.is_dir() { local.to_owned() } else { Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes") };
    match app::run(Start { source, lesson, present }, &scenes_dir) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            note!("rayscope: {e}");
            // The window would have shown a broken scene's error; without one, say it here
            // too, so that the commands suggested above are not tried on it blind.
            if let (app::AppError::NoDisplay, Some(path)) = (&e, file)
                && let Err(scene_error) = Scene::from_json_file(&path)
            {
                note!("\nThe scene does not load either:\n{scene_error}");
            }
            Ok(ExitCode::FAILURE)
        }
    }
}

/// Without the `app` feature there is no window: say where to go instead.
#[cfg(not(feature = "app"))]
pub fn app(_scene: Option<PathBuf>, _lesson: Option<PathBuf>, _present: bool) -> Result<ExitCode> {
    outln!(
        "rayscope: a step-through ray debugger.\n\n\
         This build has no debugger window (it was built without the `app` feature). Use:\n  \
         rayscope render [SCENE] -o out.png      render a scene (the built-in default if none)\n  \
         rayscope trace  [SCENE] --pixel X,Y     explain one pixel's colour as a ray tree\n  \
         rayscope diagram [SCENE] --pixel X,Y    draw the pixel's rays in a 2D cross-section\n  \
         rayscope check  SCENE                   validate a scene file\n\n\
         Run `rayscope --help` for every option."
    )?;
    Ok(ExitCode::SUCCESS)
}

/// The files a run reads, which none of its outputs may replace.
pub struct Inputs {
    files: Vec<(PathBuf, &'static str)>,
}

impl Inputs {
    /// The scene file (if any) and the files it names.
    pub fn of(scene_file: Option<&Path>, scene: &Scene) -> Inputs {
        let mut files: Vec<(PathBuf, &'static str)> =
            scene_file.map(|p| (p.to_owned(), "scene file")).into_iter().collect();
        files.extend(scene.labelled_input_files());
        Inputs { files }
    }

    /// The scene files of a run that reads several (`bench`).
    pub fn of_files(paths: &[PathBuf]) -> Inputs {
        Inputs { files: paths.iter().map(|p| (p.clone(), "scene file")).collect() }
    }

    /// Where `output` goes, refusing an input of the run, and a folder before any work.
    fn target(&self, output: &Path) -> Result<Target> {
        let target = self.pattern_target(output)?;
        if let Target::File(path) = &target {
            anyhow::ensure!(
                !path.is_dir(),
                "-o {}: it is a folder; give the name of a file",
                rayscope::limits::shown_path(path)
            );
            // `-o new/`: a folder by its spelling, and one that does not exist.
            anyhow::ensure!(
                !rayscope::output::spelled_as_folder(path),
                "-o {}: it names a folder (it ends in {}), and there is none; give the name of a file, \
                 such as {}",
                rayscope::limits::shown_path(path),
                std::path::MAIN_SEPARATOR,
                rayscope::limits::shown_path(&path.join("out.png"))
            );
            rayscope::output::check_destination(path)?;
        }
        Ok(target)
    }

    /// Where the files named after `output` go (`--all-steps`: OUT-000.png, …), refusing an
    /// input of the run; the names themselves are checked when they are made.
    fn pattern_target(&self, output: &Path) -> Result<Target> {
        let target = Target::from_arg(output);
        if let Target::File(path) = &target {
            refuse_inputs(path, &self.files)?;
        }
        Ok(target)
    }

    /// [`Inputs::target`] for a PNG: an existing file there must be a PNG rayscope wrote (or empty), so
    /// that a slip of `-o` cannot replace a scene or a note with an image.
    fn png_target(&self, output: &Path) -> Result<Target> {
        let target = self.target(output)?;
        // Image bytes would only garble the terminal (and could leave it in a strange mode).
        anyhow::ensure!(
            !(target == Target::Stdout && io::IsTerminal::is_terminal(&io::stdout())),
            "-o -: refusing to write a PNG image to the terminal; redirect it to a file \
             (`> out.png`) or a program (`| display`), or give a file name with -o"
        );
        if let Target::File(path) = &target {
            rayscope::output::check_replaceable_png(path)?;
        }
        if let Target::File(path) = &target {
            let png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
            // A device or pipe (`/dev/null`, a FIFO) has no use for an extension.
            let file_or_new = path.is_file() || !path.exists();
            if !png && file_or_new {
                note!(
                    "note: {} does not end in .png; it is written as a PNG image all the same",
                    rayscope::limits::shown_path(path)
                );
            }
        }
        Ok(target)
    }

    /// Refuses `output` if it is an input of the run.
    pub fn refuse(&self, output: &Path) -> Result<()> {
        Ok(refuse_inputs(output, &self.files)?)
    }

    /// Refuses an output folder in which a run would replace one of its inputs: an input
    /// whose path inside `folder` is one that `writes` says the run writes.
    pub fn refuse_in_folder(&self, folder: &Path, writes: impl Fn(&Path) -> bool) -> Result<()> {
        // A link, or a folder, at a name the run writes would be refused when written: say
        // so now. (`cache` and `images` are the run's own folders.)
        for entry in std::fs::read_dir(folder).into_iter().flatten().flatten() {
            let name = PathBuf::from(entry.file_name());
            let own = name == Path::new("cache") || name == Path::new("images");
            if writes(&name) && !own {
                rayscope::output::check_destination(&entry.path())?;
                rayscope::output::check_replaceable(&entry.path())?;
            }
        }
        let Ok(folder) = folder.canonicalize() else { return Ok(()) };
        for (input, what) in &self.files {
            if let Some(inside) =
                input.canonicalize().ok().and_then(|i| i.strip_prefix(&folder).ok().map(Path::to_owned))
                && writes(&inside)
            {
                anyhow::bail!(
                    "refusing to write {}: it is the {what} this run reads (choose another output folder)",
                    rayscope::limits::shown_path(&folder.join(inside))
                );
            }
        }
        Ok(())
    }
}

/// Writes to `target`; a reader that closed standard output ends the run quietly.
fn emit(target: &Target, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
    write_target(target, write).map_err(|e| match (&target, &e) {
        (Target::Stdout, OutputError::Write { cause, .. }) if cause.kind() == io::ErrorKind::BrokenPipe => {
            StdoutClosed.into()
        }
        _ => e.into(),
    })
}

/// Warns before a render that will take very long (see
/// [`rayscope::limits::long_render_warning`]).
fn warn_if_long(scene: &Scene) {
    let c = &scene.camera;
    let threads = rayon::current_num_threads();
    if let Some(w) =
        rayscope::limits::long_render_warning(c.width, c.height, scene.settings.samples_per_pixel, threads)
    {
        note!("warning: {w}");
    }
}

pub fn render(scene: &Scene, inputs: &Inputs, output: &Path) -> Result<ExitCode> {
    let target = inputs.png_target(output)?;
    warn_if_long(scene);
    let progress = RowProgress::new(scene.camera.height);
    let start = Instant::now();
    let rendered = try_render_with(scene, || NoObserver, &|| progress.row_done())?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    emit(&target, |w| rendered.image.write_png(w).map_err(rayscope::image::ImageError::into_io))?;
    note!(
        "rendered '{}' at {}x{} to {} in {:.2} s ({} rays, {:.2} Mrays/s)",
        scene.name,
        scene.camera.width,
        scene.camera.height,
        target.display(),
        seconds,
        rendered.stats.total(),
        rendered.stats.total() as f64 / seconds.max(1e-9) / 1e6
    );
    if let Some(a) = scene.settings.adaptive() {
        let pixels = f64::from(scene.camera.width) * f64::from(scene.camera.height);
        let limit = scene.settings.samples_per_pixel;
        let mean = rendered.samples as f64 / pixels.max(1.0);
        let [fewest, most] = rendered.samples_range;
        let share = 100.0 * mean / f64::from(limit);
        // Two decimals below 1%: "0%" would read as no work at all.
        let share = if share < 1.0 { format!("{share:.2}") } else { format!("{share:.0}") };
        note!(
            "adaptive sampling (tolerance {}, {} to {limit} samples a pixel): {mean:.1} samples per pixel on average, {fewest} to {most} taken: {share}% of a uniform render's",
            rayscope::limits::fmt_number(a.tolerance),
            a.min_samples,
        );
    }
    if rendered.budget_exhausted_pixels > 0 {
        let (n, budget) = (rendered.budget_exhausted_pixels, scene.settings.ray_budget());
        note!("{n} pixels hit the ray budget (settings.ray_budget = {budget})");
    }
    Ok(ExitCode::SUCCESS)
}

/// `rayscope render --heatmap METRIC`: what each pixel's rays cost, in false colour.
pub fn heatmap(
    scene: &Scene,
    inputs: &Inputs,
    output: &Path,
    metric: rayscope::heatmap::Metric,
) -> Result<ExitCode> {
    let target = inputs.png_target(output)?;
    // The map is drawn at the image size plus a colour bar; refuse what cannot be allocated.
    drop(rayscope::Image::try_new(scene.camera.width + 150, scene.camera.height.max(120))?);
    warn_if_long(scene);
    let start = Instant::now();
    let map = rayscope::heatmap::CostMap::try_of(scene)?;
    let pixmap = map.draw(metric).context("cannot allocate the heatmap image")?;
    let png = rayscope::image::encode_pixmap_png(&pixmap).context("cannot encode the heatmap")?;
    emit(&target, |w| w.write_all(&png))?;
    note!(
        "heatmap of '{}' (accel {}, asked for {}): {} — mean {:.1}, max {} per pixel; written to {} in {:.2} s",
        scene.name,
        scene.acceleration.kind().name(),
        scene.settings.accel.name(),
        metric.label(),
        map.mean(metric),
        map.max(metric),
        target.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

/// The tree of sample `k`, or an error naming how many samples there are.
fn sample_of(trace: &rayscope::raytree::PixelTrace, k: usize) -> Result<&rayscope::RayTree> {
    trace.sample(k).with_context(|| match stopped_early(trace) {
        Some(why) => format!("--sample {k}: this pixel has samples 0 to {}; {why}", trace.samples.len() - 1),
        None => format!("--sample {k}: {}", rayscope::limits::sample_range(trace.samples.len())),
    })
}

/// For an adaptive pixel that took fewer samples than its limit, why: the range of samples
/// is then this pixel's, not the scene's.
fn stopped_early(trace: &rayscope::raytree::PixelTrace) -> Option<String> {
    match &trace.sampling {
        Some(a) if a.samples < a.limit && !trace.samples.is_empty() => Some(format!(
            "adaptive sampling stopped it after {} of up to {}: {}",
            a.samples,
            a.limit,
            a.why_stopped()
        )),
        _ => None,
    }
}

/// Traces `--pixel`, naming the argument when it is outside the image.
fn trace_arg(scene: &Scene, (x, y): (u32, u32)) -> Result<rayscope::raytree::PixelTrace> {
    trace_pixel(scene, x, y).map_err(|e| anyhow::anyhow!("--pixel {x},{y}: {e}"))
}

pub fn trace(
    scene: &Scene,
    inputs: &Inputs,
    pixel: (u32, u32),
    sample: usize,
    json: bool,
    output: &Path,
) -> Result<ExitCode> {
    let target = inputs.target(output)?;
    if let Target::File(path) = &target {
        refuse_to_replace_with_trace(path)?;
    }
    let trace = trace_arg(scene, pixel)?;
    sample_of(&trace, sample)?;
    emit(&target, |w| {
        if json {
            // Streamed a ray and an event at a time: the whole document as one value would
            // take five times its size (and abort where that does not fit).
            rayscope::raytree::json_writer::write_trace(&mut *w, &trace, sample)?;
            w.write_all(b"\n")
        } else {
            w.write_all(trace.to_text(sample).as_bytes())
        }
    })?;
    if let Target::File(path) = &target {
        note!("wrote {}", rayscope::limits::shown_path(path));
        // A name that promises an image, or the other format, would mislead whoever opens it.
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let what = if json { "a trace as JSON" } else { "a trace as text" };
        let misleading = match ext.as_deref() {
            Some("png" | "gif" | "svg" | "jpg" | "jpeg" | "webp" | "bmp" | "tif" | "tiff") => true,
            Some("json") => !json,
            Some("txt") => json,
            _ => false,
        };
        if misleading && path.is_file() {
            note!(
                "note: {} holds {what}, whatever its name suggests{}",
                rayscope::limits::shown_path(path),
                if ext.as_deref() == Some("json") { " (--format json writes JSON)" } else { "" }
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Refuses, before any work, an existing file at `path` that holds something other than a
/// trace: a note or a scene is not the user's to lose to `trace -o`. An empty file, or a
/// trace an earlier run wrote (text or JSON), is replaced.
fn refuse_to_replace_with_trace(path: &Path) -> Result<()> {
    if !path.is_file() {
        return Ok(());
    }
    let file = std::fs::File::open(path).map_err(|e| {
        anyhow::anyhow!(
            "refusing to replace {}: it cannot be read to see whether it is a trace ({}); remove it first or choose another name",
            rayscope::limits::shown_path(path),
            rayscope::limits::io_words(&e)
        )
    })?;
    let empty = file.metadata().is_ok_and(|m| m.len() == 0);
    anyhow::ensure!(
        empty || rayscope::raytree::PixelTrace::is_written_trace(file),
        "refusing to replace {}: it is not a trace that rayscope wrote (text or JSON); remove it first or choose another name",
        rayscope::limits::shown_path(path)
    );
    Ok(())
}

pub fn check(path: &Path) -> Result<ExitCode> {
    match Scene::from_json_file(path) {
        Ok(scene) => {
            for w in &scene.warnings {
                note!("warning: {w}");
            }
            outln!("{}: ok: {}", rayscope::limits::shown_path(path), scene.summary())?;
            for d in scene.decisions() {
                outln!("  {:<9} {} ({})", format!("{}:", d.topic), d.choice, d.why)?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(SceneError::Invalid(diagnostics)) => {
            for d in &diagnostics {
                note!("error: {d}");
            }
            note!("{}", rayscope::scene::problems_found(&rayscope::limits::shown_path(path), &diagnostics));
            Ok(ExitCode::FAILURE)
        }
        Err(e) => Err(e.into()),
    }
}

fn png_bytes(pixmap: &tiny_skia::Pixmap) -> io::Result<Vec<u8>> {
    rayscope::image::encode_pixmap_png(pixmap).map_err(io::Error::other)
}

pub fn diagram(scene: &Scene, inputs: &Inputs, req: &super::DiagramArgs, output: &Path) -> Result<ExitCode> {
    anyhow::ensure!(
        !(req.whole_scene && matches!(req.frame, super::args::FrameArg::Step)),
        "--whole-scene and --frame step ask for two framings (every object, or what the step is \
         about); give one of them"
    );
    let target = if req.all_steps { inputs.pattern_target(output)? } else { inputs.png_target(output)? };
    let trace = trace_arg(scene, req.pixel)?;
    let tree = sample_of(&trace, req.sample)?;
    if let Some(step) = req.step {
        let last = tree.events.len();
        anyhow::ensure!(
            step <= last,
            "--step {step}: step {step} does not exist: this tree has steps 0 to {last}"
        );
    }
    if let Some(ray) = req.structure {
        let n = tree.rays.len();
        anyhow::ensure!(
            ray < n,
            "--structure {ray}: the tree has {}, 0 to {}",
            rayscope::limits::counted(n as u64, "ray"),
            n.saturating_sub(1)
        );
    }
    if req.side_by_side {
        diagram::slide_width((scene.camera.width, scene.camera.height), req.size)?;
    }
    // The render beside the diagram is a whole render: warned about and shown as `render`
    // shows it.
    let image = if req.side_by_side {
        warn_if_long(scene);
        let progress = RowProgress::new(scene.camera.height);
        let rendered = try_render_with(scene, || NoObserver, &|| progress.row_done())?;
        progress.finish();
        Some(rendered.image)
    } else {
        None
    };
    let options = DiagramOptions {
        plane: req.plane.into(),
        step: req.step.unwrap_or(usize::MAX),
        width: req.size.0,
        height: req.size.1,
        whole_scene: req.whole_scene,
        framing: req.frame.into(),
        legend: req.legend.into(),
        structure: req.structure.is_some(),
        selected: req.structure,
        ..DiagramOptions::default()
    };
    let draw_one = |options: &DiagramOptions| -> Result<tiny_skia::Pixmap> {
        Ok(match &image {
            Some(image) => diagram::side_by_side(scene, &trace, req.sample, image, options)?,
            None => diagram::draw_pixel(scene, &trace, req.sample, options)?.pixmap,
        })
    };
    if !req.all_steps {
        let pixmap = draw_one(&options)?;
        emit(&target, |w| w.write_all(&png_bytes(&pixmap)?))?;
        if let Target::File(path) = &target {
            note!("wrote {}", rayscope::limits::shown_path(path));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Target::File(output) = target else {
        bail!("-o -: --all-steps writes one file per step; give a file name such as steps/diagram.png")
    };
    steps::write_all(inputs, req.gif, tree, &output, options, &draw_one)
}
