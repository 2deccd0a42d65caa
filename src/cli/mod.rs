//! Dispatch: the arguments `args` reads become checked options here, once, and each command runs.

mod animation;
mod args;
mod bench;
mod clouds;
mod commands;
pub mod io;
mod lesson;
mod plot;
mod progress;
mod study;
mod study_chart;

use anyhow::Result;
use clap::Parser;
use rayscope::{Scene, limits};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use args::*;

/// A checked command-line value, or an error naming the argument.
fn checked<T>(arg: &str, value: T, check: impl Fn(T) -> Result<T, String>) -> Result<T>
where
    T: Copy + std::fmt::Display,
{
    check(value).map_err(|message| anyhow::anyhow!("{arg} {value}: {message}"))
}

/// The image size the overrides ask for, keeping the scene's aspect ratio when only one
/// side is given.
fn image_size(overrides: Overrides, (w0, h0): (u32, u32)) -> Result<(u32, u32)> {
    let width = overrides.width.map(|w| checked("--width", w, limits::image_side)).transpose()?;
    let height = overrides.height.map(|h| checked("--height", h, limits::image_side)).transpose()?;
    // The other side, by the scene's aspect ratio; one past the limit is an error, not a
    // silently squashed image.
    let scaled = |a: u32, b0: u32, a0: u32, (given, other): (&str, &str)| -> Result<u32> {
        limits::side_by_aspect(a, b0, a0).map_err(|side| {
            anyhow::anyhow!(
                "{given} {a}: the scene's aspect ratio ({w0}x{h0}) makes the {other} {side}, more than the \
                 limit of {}; give --{other} too, or a smaller {given}",
                limits::MAX_IMAGE_SIDE
            )
        })
    };
    Ok(match (width, height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (w, scaled(w, h0, w0, ("--width", "height"))?),
        (None, Some(h)) => (scaled(h, w0, h0, ("--height", "width"))?, h),
        (None, None) => (w0, h0),
    })
}

/// Checks the overrides before any scene is read, so a bad argument is named at once.
fn check_overrides(overrides: Overrides) -> Result<()> {
    image_size(overrides, (1, 1))?;
    if let Some(d) = overrides.max_depth {
        checked("--max-depth", d, limits::max_depth)?;
    }
    if let Some(n) = overrides.spp {
        checked("--spp", n, limits::samples)?;
    }
    if let Some(n) = overrides.light_samples {
        checked("--light-samples", n, limits::rays_per_hit)?;
    }
    if let Some(n) = overrides.glossy_samples {
        checked("--glossy-samples", n, limits::rays_per_hit)?;
    }
    Ok(())
}

/// `bench --chart`'s path, checked before the benchmark runs: a PNG or SVG name, not a
/// folder, and none of the scene files the benchmark reads.
fn check_chart_path(path: &Path, scenes: &[PathBuf]) -> Result<()> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    anyhow::ensure!(
        matches!(ext.as_deref(), Some("png" | "svg")),
        "--chart {}: the name must end in .png or .svg (the format is chosen by it)",
        rayscope::limits::shown_path(path)
    );
    anyhow::ensure!(
        !path.is_dir(),
        "--chart {}: it is a folder; give the name of a file",
        rayscope::limits::shown_path(path)
    );
    rayscope::output::check_destination(path)?;
    // Each scene's own inputs too (its environment image, its meshes), so the scenes are
    // read here; a scene that cannot be read is named now rather than after the benchmark.
    // An input is named as one before any other reason the file is kept.
    for scene_path in scenes {
        let scene = Scene::from_json_file(scene_path)?;
        commands::Inputs::of(Some(scene_path), &scene).refuse(path)?;
    }
    commands::Inputs::of_files(scenes).refuse(path)?;
    Ok(rayscope::output::check_replaceable(path)?)
}

/// Loads the scene at `path`, or the built-in default, and applies the overrides.
fn load_scene(path: Option<&Path>, overrides: Overrides) -> Result<Scene> {
    check_overrides(overrides)?;
    // The structure asked for is the only one built.
    let accel = overrides.accel.map(rayscope::accel::AccelKind::from);
    let mut scene = match path {
        Some(p) => Scene::from_json_file_with(p, accel)?,
        None => Scene::builtin_default(),
    };
    let (w, h) = image_size(overrides, (scene.camera.width, scene.camera.height))?;
    scene = scene.with_image_size(w, h);
    if let Some(d) = overrides.max_depth {
        scene.settings.max_depth = d;
    }
    if let Some(n) = overrides.spp {
        scene.settings.samples_per_pixel = n;
    }
    if let Some(s) = overrides.sampler {
        scene.settings.sampler = Some(match s {
            SamplerArg::Regular => rayscope::sampling::Sampler::Regular,
            SamplerArg::Random => rayscope::sampling::Sampler::Random,
            SamplerArg::Stratified => rayscope::sampling::Sampler::Stratified,
            SamplerArg::Sobol => rayscope::sampling::Sampler::Sobol,
        });
    }
    if let Some(kind) = accel.filter(|k| *k != scene.settings.accel) {
        // The built-in scene (a file's was built with `kind` already).
        let file = path.map_or_else(|| "<built-in default>".to_owned(), |p| p.display().to_string());
        scene =
            scene.try_with_accel(kind).map_err(|error| rayscope::SceneError::OutOfMemory { file, error })?;
    }
    if let Some(o) = overrides.offset {
        scene.settings.methods.offset = o;
    }
    if let Some(m) = overrides.sphere {
        scene.settings.methods.sphere = match m {
            SphereArg::Stable => rayscope::geometry::SphereRoots::Stable,
            SphereArg::Naive => rayscope::geometry::SphereRoots::Naive,
        };
    }
    if let Some(m) = overrides.triangle {
        scene.settings.methods.triangle = match m {
            TriangleArg::Watertight => rayscope::geometry::TriangleTest::Watertight,
            TriangleArg::MollerTrumbore => rayscope::geometry::TriangleTest::MollerTrumbore,
        };
    }
    if let Some(Tolerance(t)) = overrides.tolerance {
        scene.settings.tolerance = t;
    }
    if let Some(n) = overrides.light_samples {
        scene.settings.light_samples = n;
    }
    if let Some(n) = overrides.glossy_samples {
        scene.settings.glossy_samples = n;
    }
    if let Some(why) = scene.settings.adaptive_conflict() {
        // Where each side of the conflict came from: a flag, or the scene file.
        let file = path.map_or_else(|| "the built-in scene".to_owned(), limits::shown_path);
        let sampler = if overrides.sampler.is_some() {
            "--sampler regular".to_owned()
        } else {
            format!("settings.sampler \"regular\" in {file}")
        };
        let tolerance = match overrides.tolerance {
            Some(Tolerance(Some(t))) => format!("--tolerance {}", limits::fmt_number(t)),
            _ => format!(
                "settings.tolerance {} in {file}",
                scene.settings.tolerance.map_or_else(String::new, limits::fmt_number)
            ),
        };
        anyhow::bail!("{sampler} with {tolerance}: {why} (pass --sampler stratified or --tolerance off)");
    }
    for note in idle_overrides(overrides, &scene) {
        io::note!("note: {note}");
    }
    Ok(scene)
}

/// The flags given that do nothing in `scene`, with why: as a scene file's field that does
/// nothing gets a warning, so does a flag.
fn idle_overrides(overrides: Overrides, scene: &Scene) -> Vec<String> {
    let name = rayscope::limits::shorten(&scene.name);
    let mut notes = Vec::new();
    if let Some(n) = overrides.light_samples.filter(|&n| n > 1)
        && !scene.lights.iter().any(rayscope::Light::is_area)
    {
        notes.push(format!(
            "--light-samples {n} does nothing: every light of '{name}' is a point, and a point light needs one shadow ray"
        ));
    }
    if let Some(n) = overrides.glossy_samples.filter(|&n| n > 1)
        && !scene.materials.iter().any(|m| m.roughness > 0.0)
    {
        notes.push(format!(
            "--glossy-samples {n} does nothing: no material of '{name}' has a roughness above 0, so every reflection is a mirror's"
        ));
    }
    if let Some(Tolerance(Some(t))) = overrides.tolerance
        && scene.settings.samples_per_pixel <= 1
    {
        notes.push(format!(
            "--tolerance {t} does nothing with one sample per pixel: give --spp above 1 for the pixels to stop early"
        ));
    }
    notes
}

/// Parses the arguments and runs the command.
pub fn run() -> Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help, version and usage errors; printing them must not panic either.
            let _ = e.print();
            return Ok(ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2)));
        }
    };
    if cli.command.as_ref().is_some_and(Command::renders) {
        start_worker_threads()?;
    }
    match cli.command {
        None => commands::app(None, None, false),
        Some(Command::App { scene, lesson, present }) => {
            let presenting = present.is_some();
            let lesson = lesson.or(present).map(|name| lesson::find(&name)).transpose()?;
            // A lesson that does not parse is refused here, with its file and line.
            if let Some(file) = &lesson {
                rayscope::lesson::Lesson::from_file(file)?;
            }
            commands::app(scene, lesson, presenting)
        }
        Some(Command::Render { scene, output, overrides, threads, heatmap }) => {
            let pool = thread_pool(threads)?;
            let path = scene;
            let scene = load_scene(path.as_deref(), overrides)?;
            let inputs = commands::Inputs::of(path.as_deref(), &scene);
            let render = || match heatmap {
                Some(metric) => commands::heatmap(&scene, &inputs, &output, metric.into()),
                None => commands::render(&scene, &inputs, &output),
            };
            match pool {
                Some(pool) => pool.install(render),
                None => render(),
            }
        }
        Some(Command::Trace { scene, pixel, format, sample, output, overrides }) => {
            let path = scene;
            let scene = load_scene(path.as_deref(), overrides)?;
            let inputs = commands::Inputs::of(path.as_deref(), &scene);
            commands::trace(&scene, &inputs, pixel, sample, format == Format::Json, &output)
        }
        Some(Command::Diagram { scene, request, output, overrides }) => {
            let (w, h) = request.size;
            for (side, value) in [("width", w), ("height", h)] {
                limits::diagram_side(value)
                    .map_err(|message| anyhow::anyhow!("--size {w}x{h}: the {side} {message}"))?;
            }
            let path = scene;
            let scene = load_scene(path.as_deref(), overrides)?;
            let inputs = commands::Inputs::of(path.as_deref(), &scene);
            commands::diagram(&scene, &inputs, &request, &output)
        }
        Some(Command::Check { scene }) => commands::check(&scene),
        Some(Command::Schema { which }) => {
            let schema = match which {
                SchemaArg::Scene => rayscope::schema::scene(),
                SchemaArg::Trace => rayscope::schema::trace(),
            };
            io::write_stdout(rayscope::schema::pretty(&schema).as_bytes())?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Bench { scenes, width, height, runs, spp, accel, clouds, chart }) => {
            checked("--width", width, limits::image_side)?;
            checked("--height", height, limits::image_side)?;
            checked("--runs", runs, limits::bench_runs)?;
            if let Some(n) = spp {
                checked("--spp", n, limits::samples)?;
            }
            if let Some(AccelList(kinds)) = accel {
                if let Some(max) = clouds {
                    anyhow::ensure!(
                        (10..=1_000_000).contains(&max),
                        "--clouds {max}: expected 10 to 1000000 spheres"
                    );
                    let largest = 10usize.pow(max.ilog10());
                    if largest != max {
                        io::note!(
                            "note: --clouds {max}: the clouds are powers of ten, so the largest is {largest} spheres"
                        );
                    }
                }
                if let Some(path) = &chart {
                    check_chart_path(path, &scenes)?;
                }
                anyhow::ensure!(
                    spp.is_none(),
                    "--spp: bench --accel measures each scene at its own samples per pixel; leave out \
                     --spp (it is for the sampling benchmark, bench without --accel)"
                );
                let code = bench::accel(&scenes, width, height, runs, &kinds)?;
                if let Some(max) = clouds {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
                    let points = clouds::measure(&kinds, max, runs, &pool)?;
                    if let Some(path) = chart {
                        clouds::chart(&points, &path)?;
                        io::note!("wrote {}", rayscope::limits::shown_path(&path));
                    }
                }
                return Ok(code);
            }
            bench::run(&scenes, width, height, runs, spp)
        }
        Some(Command::Study {
            scene,
            vary,
            spp,
            runs,
            reference_spp,
            width,
            height,
            threads,
            stability,
            output,
        }) => {
            anyhow::ensure!(
                output != Path::new("-"),
                "-o -: study writes a folder of results (tables, charts, images), not to standard \
                 output; give a folder name"
            );
            if stability {
                let pool = thread_pool(threads)?;
                let path = scene;
                let scene = load_scene(Some(&path), Overrides { width, height, ..Overrides::default() })?;
                commands::Inputs::of(Some(&path), &scene)
                    .refuse_in_folder(&output, study::stability_writes)?;
                return match pool {
                    Some(pool) => pool.install(|| study::stability(&scene, &output)),
                    None => study::stability(&scene, &output),
                };
            }
            let vary = rayscope::study::Vary::parse(&vary).map_err(|e| anyhow::anyhow!("--vary {e}"))?;
            anyhow::ensure!(!spp.is_empty(), "--spp: give at least one sample count");
            for &n in &spp {
                checked("--spp", n, limits::samples)?;
            }
            checked("--runs", runs as usize, limits::bench_runs)?;
            // A sample count given twice is measured once, as a method given twice is.
            let mut spp = spp;
            let mut seen = std::collections::HashSet::new();
            spp.retain(|n| seen.insert(*n));
            let reference_spp = match reference_spp {
                Some(n) => {
                    let n = checked("--reference-spp", n, limits::samples)?;
                    let most = spp.iter().copied().max().unwrap_or(1);
                    anyhow::ensure!(
                        n > most,
                        "--reference-spp {n}: not more samples than --spp {most}; the reference must be less noisy than what it measures"
                    );
                    n
                }
                None => study::default_reference_spp(&spp),
            };
            let most = spp.iter().copied().max().unwrap_or(1);
            if reference_spp < most.saturating_mul(4) {
                io::note!(
                    "note: the reference has {reference_spp} samples per pixel, less than 4 times --spp {most}: \
                     its own noise is part of the error measured at {most}"
                );
            }
            let pool = thread_pool(threads)?;
            let overrides = Overrides { width, height, ..Overrides::default() };
            let path = scene;
            let scene = load_scene(Some(&path), overrides)?;
            commands::Inputs::of(Some(&path), &scene).refuse_in_folder(&output, study::writes)?;
            let request =
                study::Request { scene: &scene, vary: &vary, spp: &spp, runs, reference_spp, out: &output };
            match pool {
                Some(pool) => pool.install(|| study::run(&request)),
                None => study::run(&request),
            }
        }
        Some(Command::Lesson { lesson, export, list, check, root }) => match (lesson, list, check) {
            (_, Some(dir), _) => lesson::list(&dir),
            (_, None, Some(target)) => lesson::check(&target, root.as_deref()),
            (Some(name), None, None) => {
                let file = lesson::find(&name)?;
                match export {
                    Some(dir) => lesson::export(&file, &dir, root.as_deref()),
                    None => lesson::show(&file, root.as_deref()),
                }
            }
            (None, None, None) => anyhow::bail!("rayscope lesson: give a LESSON file, --list or --check"),
        },
    }
}

/// Starts rayon's global pool of one thread per core now. Rayon would start it at the first
/// parallel loop and panic if the system refused the threads (a memory or process limit),
/// and it tries only once. So the threads are tried first: if the system refuses them all
/// at once, the global pool renders on this thread alone.
fn start_worker_threads() -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let builder = if threads_start_together(cores) {
        rayon::ThreadPoolBuilder::new()
    } else {
        rayon::ThreadPoolBuilder::new().num_threads(1).use_current_thread()
    };
    builder.build_global().map_err(|e| {
        anyhow::anyhow!(
            "cannot start the worker threads: {} (too little memory, or too many threads)",
            pool_error(&e)
        )
    })
}

/// What the system said when a thread pool could not start, once: rayon's error repeats
/// its cause in its own message, so the chain would print it twice.
pub(crate) fn pool_error(e: &rayon::ThreadPoolBuildError) -> String {
    match std::error::Error::source(e).and_then(|s| s.downcast_ref::<std::io::Error>()) {
        Some(io) => limits::io_words(io),
        None => e.to_string(),
    }
}

/// Whether `n` threads can be alive at once: each is started and waits until all are, or
/// until one is refused; then all are ended and joined (their stacks are given back).
fn threads_start_together(n: usize) -> bool {
    let mut started = Vec::with_capacity(n);
    for _ in 0..n {
        let (keep, wait) = std::sync::mpsc::channel::<()>();
        match std::thread::Builder::new().spawn(move || {
            let _ = wait.recv();
        }) {
            Ok(thread) => started.push((keep, thread)),
            Err(_) => break,
        }
    }
    let all = started.len() == n;
    for (keep, thread) in started {
        drop(keep);
        let _ = thread.join();
    }
    all
}

/// The pool for `--threads N` (checked before anything is started), or `None` for the
/// default pool of one thread per core.
fn thread_pool(threads: Option<usize>) -> Result<Option<rayon::ThreadPool>> {
    let Some(n) = threads else { return Ok(None) };
    checked("--threads", n, limits::threads)?;
    rayon::ThreadPoolBuilder::new().num_threads(n).build().map(Some).map_err(|e| {
        anyhow::anyhow!(
            "cannot start {n} worker threads: {} (too little memory, or a limit on processes)",
            pool_error(&e)
        )
    })
}
