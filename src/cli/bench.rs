//! `rayscope bench`: rays per second of scenes on one thread and on all threads, and the
//! cost of the observer hooks. Every figure is the median of several runs, and every ratio
//! compares two measurements taken in the same run of the same build.

use super::io::{note, outln};
use anyhow::Result;
use rayscope::Scene;
use rayscope::geometry::{Ray, RayKind};
use rayscope::render::{Rendered, render_with, trace_pixel};
use rayscope::tracer::{HitInfo, NoObserver, Observer, Stop};
use rayscope::{Color, optics::Fresnel};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// A no-op observer reached through dynamic dispatch: every hook is a real, unknown call,
/// which is what the tracer would pay if its observer were not monomorphised.
struct DynNoop(Box<dyn Observer + Send>);

impl Observer for DynNoop {
    fn sample_started(&mut self, sample: &rayscope::sampling::CameraSample) {
        self.0.sample_started(sample);
    }
    fn sample_finished(&mut self, color: Color) {
        self.0.sample_finished(color);
    }
    fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
        self.0.ray_started(kind, depth, ray, weight, light);
    }
    fn ray_hit(&mut self, hit: &HitInfo) {
        self.0.ray_hit(hit);
    }
    fn ray_missed(&mut self) {
        self.0.ray_missed();
    }
    fn shadow_tested(&mut self, light: usize, blocker: Option<(usize, f64)>) {
        self.0.shadow_tested(light, blocker);
    }
    fn fresnel_split(&mut self, fresnel: &Fresnel) {
        self.0.fresnel_split(fresnel);
    }
    fn local_shaded(&mut self, local: Color) {
        self.0.local_shaded(local);
    }
    fn ray_finished(&mut self, color: Color, stop: Option<Stop>) {
        self.0.ray_finished(color, stop);
    }
}

/// An observer whose type the compiler cannot see through.
struct Opaque;
impl Observer for Opaque {}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 { xs[n / 2] } else { (xs[n / 2 - 1] + xs[n / 2]) / 2.0 }
}

/// The seconds one call of `f` takes, and its result.
fn timed<R>(f: impl FnOnce() -> R) -> (f64, R) {
    let start = Instant::now();
    let r = f();
    (start.elapsed().as_secs_f64(), r)
}

/// Median seconds of `runs` calls of `f`, after one warm-up call.
fn time(runs: usize, mut f: impl FnMut() -> Rendered) -> (f64, Rendered) {
    let mut last = f();
    let samples = (0..runs.max(1))
        .map(|_| {
            let (secs, r) = timed(&mut f);
            last = r;
            secs
        })
        .collect();
    (median(samples), last)
}

/// A candidate timed against a baseline in alternating runs (baseline, candidate,
/// candidate, baseline, …) after one warm-up call of each, so that a change in the
/// machine's load falls on both. Returns the candidate's median seconds, the median of the
/// per-pair ratios baseline / candidate (above 1: the candidate is faster), and the
/// candidate's last result.
fn paired(
    runs: usize,
    mut baseline: impl FnMut() -> Rendered,
    mut candidate: impl FnMut() -> Rendered,
) -> (f64, f64, Rendered) {
    drop(baseline());
    let mut last = candidate();
    let (mut secs, mut ratios) = (Vec::new(), Vec::new());
    for run in 0..runs.max(1) {
        // ABBA order: which one goes first alternates, so neither gains from going second.
        let (b, (c, r)) = if run % 2 == 0 {
            let b = timed(&mut baseline).0;
            (b, timed(&mut candidate))
        } else {
            let c = timed(&mut candidate);
            (timed(&mut baseline).0, c)
        };
        last = r;
        secs.push(c);
        ratios.push(b / c.max(f64::MIN_POSITIVE));
    }
    (median(secs), median(ratios), last)
}

fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| {
        anyhow::anyhow!(
            "cannot start the thread pool: {} (too little memory, or a limit on processes)",
            super::pool_error(&e)
        )
    })
}

pub fn run(scenes: &[PathBuf], width: u32, height: u32, runs: usize, spp: Option<u32>) -> Result<ExitCode> {
    // The timed renders allocate their image like any Vec; one that cannot be had here is
    // a clean error up front, not an abort half way through the table.
    drop(rayscope::Image::try_new(width, height)?);
    let all = rayon::current_num_threads();
    let (one, many) = (pool(1)?, pool(all)?);
    let mut loaded: Vec<Scene> = Vec::new();
    for p in if scenes.is_empty() {
        rayscope::scene::scene_files(std::path::Path::new("scenes"))
    } else {
        scenes.to_vec()
    } {
        let mut scene = Scene::from_json_file(&p)?.with_image_size(width, height);
        // By default: the Whitted scenes, or with --spp the scenes made for sampling.
        if scenes.is_empty() && (scene.settings.samples_per_pixel > 1) != spp.is_some() {
            continue;
        }
        if let Some(n) = spp {
            scene.settings.samples_per_pixel = n;
        }
        loaded.push(scene);
    }
    let per_pixel = spp.map_or("the scene's samples per pixel".into(), |n| {
        rayscope::limits::counted(n, "sample") + " per pixel"
    });
    outln!(
        "rayscope bench: {width}x{height}, {per_pixel}, median of {}, 1 thread and {all} threads",
        rayscope::limits::counted(runs as u64, "run")
    )?;
    outln!("")?;
    outln!(
        "| scene | rays | Mrays/s, 1 thread | Mrays/s, {all} threads | speed-up | dyn no-op / no-op (1 thread) | trace_pixel (centre) |"
    )?;
    outln!("|---|---:|---:|---:|---:|---:|---:|")?;
    if loaded.is_empty() {
        if scenes.is_empty() {
            let kind = if spp.is_some() {
                "sampling scenes (more than 1 sample per pixel)"
            } else {
                "Whitted scenes (1 sample per pixel)"
            };
            note!(
                "note: no {kind} in scenes/ here (run from the folder that holds scenes/, or name the scenes): \
                 benchmarking the built-in default scene"
            );
        }
        loaded.push(Scene::builtin_default().with_image_size(width, height));
    }
    let status = Status::new();
    for scene in &loaded {
        status.set(scene.name.clone());
        let (t1, r) = one.install(|| time(runs, || render_with(scene, || NoObserver, &|| {})));
        let (tn, _) = many.install(|| time(runs, || render_with(scene, || NoObserver, &|| {})));
        let (td, rd) =
            one.install(|| time(runs, || render_with(scene, || DynNoop(Box::new(Opaque)), &|| {})));
        anyhow::ensure!(
            r.image == rd.image,
            "{}: the observer changed the image (a bug: please report it)",
            scene.name
        );
        let rays = r.stats.total() as f64;
        let trace_runs = 50;
        let start = Instant::now();
        for _ in 0..trace_runs {
            std::hint::black_box(trace_pixel(scene, width / 2, height / 2)?);
        }
        let trace_us = start.elapsed().as_secs_f64() / f64::from(trace_runs) * 1e6;
        status.line(format_args!(
            "| {} | {} | {:.2} | {:.2} | {:.2}x | {:.3} | {:.0} µs |",
            scene.name,
            r.stats.total(),
            rays / t1 / 1e6,
            rays / tn / 1e6,
            t1 / tn,
            td / t1,
            trace_us
        ))?;
    }
    acceleration(&loaded, runs, &many, &status)?;
    match spp {
        None => {
            diagram_figures(&loaded, width, height, &status)?;
            app_figures(&loaded, &status)?;
        }
        Some(_) => linearity(&loaded, runs, &many, &status)?,
    }
    drop(status);
    outln!("")?;
    outln!("rays = primary + shadow + reflected + refracted, counted by the tracer.")?;
    outln!("dyn no-op / no-op: time with every observer hook made a dynamic call, over time with the")?;
    outln!("monomorphised no-op observer rendering uses; above 1 shows what the generic observer saves.")?;
    Ok(ExitCode::SUCCESS)
}

/// What the app's responsiveness rests on: a click (trace the pixel with the recorder, then
/// draw its last step at a typical panel size) and a full progressive render (every pass,
/// coarse to fine) of each scene at 800x600.
fn app_figures(scenes: &[Scene], status: &Status) -> Result<()> {
    const HEAD: &str = "| scene | click: trace + diagram 700x700 (median of 20) | progressive passes at 800x600, \
                        all threads (median of 5) |";
    status.lines(&[HEAD, "|---|---:|---:|"])?;
    for scene in scenes {
        status.set(format!("{}: a click and a progressive render in the app", scene.name));
        let full = scene.clone().with_image_size(800, 600);
        let options = rayscope::diagram::DiagramOptions { width: 700, height: 700, ..Default::default() };
        let click: Vec<f64> = (0..21)
            .map(|_| {
                let start = Instant::now();
                if let Ok(trace) = trace_pixel(&full, 400, 300) {
                    std::hint::black_box(
                        rayscope::diagram::draw_with_layout(&full, trace.tree(), &options).ok(),
                    );
                }
                start.elapsed().as_secs_f64()
            })
            .skip(1)
            .collect();
        let passes: Vec<f64> = (0..6)
            .map(|_| {
                let start = Instant::now();
                for divisor in [8, 4, 2, 1] {
                    let s = full.clone().with_image_size(800 / divisor, 600 / divisor);
                    std::hint::black_box(render_with(&s, || NoObserver, &|| {}));
                }
                start.elapsed().as_secs_f64()
            })
            .skip(1)
            .collect();
        status.line(format_args!(
            "| {} | {:.2} ms | {:.0} ms |",
            scene.name,
            median(click) * 1e3,
            median(passes) * 1e3
        ))?;
    }
    Ok(())
}

/// Drawing the last step of the centre pixel's diagram at 1280x800 on one thread.
fn diagram_figures(scenes: &[Scene], width: u32, height: u32, status: &Status) -> Result<()> {
    status.lines(&[
        "",
        "| scene | diagram step, 1280x800, labels (median of 20, 1 thread) |",
        "|---|---:|",
    ])?;
    for scene in scenes {
        status.set(format!("{}: drawing a diagram step", scene.name));
        let trace = trace_pixel(scene, width / 2, height / 2)?;
        let options = rayscope::diagram::DiagramOptions::default();
        let samples: Vec<f64> = (0..21)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(rayscope::diagram::draw(scene, trace.tree(), &options).ok());
                start.elapsed().as_secs_f64()
            })
            .skip(1)
            .collect();
        status.line(format_args!("| {} | {:.2} ms |", scene.name, median(samples) * 1e3))?;
    }
    status.line(format_args!(""))?;
    Ok(())
}

/// How render time grows with samples per pixel: the time at N samples over N times the
/// time at one (1.00 is exactly linear), all threads.
fn linearity(scenes: &[Scene], runs: usize, pool: &rayon::ThreadPool, status: &Status) -> Result<()> {
    status.lines(&["", "| scene | t(1 spp) | t(4)/(4·t(1)) | t(16)/(16·t(1)) |", "|---|---:|---:|---:|"])?;
    for scene in scenes {
        let at = |n: u32| {
            let mut s = scene.clone();
            s.settings.samples_per_pixel = n;
            pool.install(|| time(runs, || render_with(&s, || NoObserver, &|| {}))).0
        };
        status.set(format!("{}: 1, 4 and 16 samples per pixel", scene.name));
        let (t1, t4, t16) = (at(1), at(4), at(16));
        status.line(format_args!(
            "| {} | {:.0} ms | {:.2} | {:.2} |",
            scene.name,
            t1 * 1e3,
            t4 / (4.0 * t1),
            t16 / (16.0 * t1)
        ))?;
    }
    Ok(())
}

/// `rayscope bench --accel LIST`: each structure on each scene, in one run: build time,
/// memory, tests per ray, Mrays/s on one and on all threads, and the speed relative to
/// `bvh` (today's default for large scenes) measured in the same run. Every structure's
/// image is checked against the plain loop's.
pub fn accel(
    scenes: &[PathBuf],
    width: u32,
    height: u32,
    runs: usize,
    kinds: &[rayscope::accel::AccelKind],
) -> Result<ExitCode> {
    use rayscope::accel::AccelKind;
    drop(rayscope::Image::try_new(width, height)?);
    let all = rayon::current_num_threads();
    let (one, many) = (pool(1)?, pool(all)?);
    let files = if scenes.is_empty() {
        vec![PathBuf::from("scenes/rtiow-final.json"), PathBuf::from("scenes/bunny.json")]
    } else {
        scenes.to_vec()
    };
    // Every scene is read before the table starts: a missing one is an error on its own,
    // not a table cut short after its heading.
    let mut scenes_read = Vec::with_capacity(files.len());
    for file in &files {
        let scene = Scene::from_json_file(file).map_err(|e| {
            if scenes.is_empty() {
                anyhow::anyhow!(
                    "{e}\nhint: `bench --accel` reads scenes/rtiow-final.json and scenes/bunny.json by default: \
                     run it from the folder that holds scenes/ (the repository), or name the scene files"
                )
            } else {
                anyhow::Error::from(e)
            }
        })?;
        scenes_read.push((file.clone(), scene.with_image_size(width, height)));
    }
    outln!(
        "rayscope bench --accel: {width}x{height}, median of {}, 1 thread and {all} threads",
        rayscope::limits::counted(runs as u64, "run")
    )?;
    outln!("")?;
    outln!(
        "| scene | objects | accel | build | memory | tests/ray | Mrays/s, 1 thread | Mrays/s, {all} threads | vs bvh, 1 thread | vs bvh, {all} threads |"
    )?;
    outln!("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|")?;
    let status = Status::new();
    for (file, loaded) in scenes_read {
        // The baseline of the ratios, measured in this run whether or not it is listed.
        let built = |kind| {
            let error = |error| rayscope::SceneError::OutOfMemory { file: file.display().to_string(), error };
            loaded.clone().try_with_accel(kind).map_err(error)
        };
        let bvh = built(AccelKind::Bvh)?;
        let reference = one.install(|| render_with(&bvh, || NoObserver, &|| {}));
        for &kind in kinds {
            status.set(format!("{}: {}", loaded.name, kind.name()));
            let started = Instant::now();
            let scene = built(kind)?;
            let build = started.elapsed().as_secs_f64();
            // The plain loop on a large scene is slow: fewer runs are enough to show it.
            let k_runs = if scene.acceleration.kind() == AccelKind::None && scene.objects.len() > 100 {
                1
            } else {
                runs
            };
            // Each structure alternates with the baseline, so that the ratio compares runs
            // made under the same load.
            // The baseline itself is timed alone: against itself it would show only noise.
            let render = |s: &Scene| render_with(s, || NoObserver, &|| {});
            let measure = |pool: &rayon::ThreadPool| {
                if kind == AccelKind::Bvh {
                    let (t, r) = pool.install(|| time(k_runs, || render(&scene)));
                    (t, 1.0, r)
                } else {
                    pool.install(|| paired(k_runs, || render(&bvh), || render(&scene)))
                }
            };
            let (t1, ratio_1, r) = measure(&one);
            let (tn, ratio_n, _) = measure(&many);
            anyhow::ensure!(
                r.image == reference.image,
                "{}: --accel {} gives another image than bvh (a bug: please report it)",
                scene.name,
                kind.name()
            );
            let map = many.install(|| rayscope::heatmap::CostMap::of(&scene));
            let tests: f64 = map.costs.iter().map(|c| f64::from(c.tests())).sum();
            let rays = r.stats.total() as f64;
            let name = match kind {
                AccelKind::Auto => format!("auto ({})", scene.acceleration.kind().name()),
                k => k.name().to_owned(),
            };
            let (vs_1, vs_n) = if kind == AccelKind::Bvh {
                ("1 (baseline)".to_owned(), "1 (baseline)".to_owned())
            } else {
                (format!("{ratio_1:.2}x"), format!("{ratio_n:.2}x"))
            };
            status.line(format_args!(
                "| {} | {} | {name} | {:.1} ms | {:.0} KiB | {:.1} | {:.2} | {:.2} | {vs_1} | {vs_n} |",
                scene.name,
                scene.objects.len(),
                build * 1e3,
                scene.acceleration_memory() as f64 / 1024.0,
                tests / rays.max(1.0),
                rays / t1 / 1e6,
                rays / tn / 1e6,
            ))?;
        }
    }
    drop(status);
    outln!("")?;
    outln!("tests/ray: box and primitive tests over all rays (shadow rays stop at their first blocker).")?;
    outln!(
        "vs bvh: the median over alternating runs of the bvh's time over this structure's, measured in this run (above 1: faster)."
    )?;
    Ok(ExitCode::SUCCESS)
}

/// For the scenes that use an acceleration structure: rays per second with it and with
/// every object tested, all threads, in the same run.
fn acceleration(scenes: &[Scene], runs: usize, pool: &rayon::ThreadPool, status: &Status) -> Result<()> {
    let accelerated: Vec<&Scene> =
        scenes.iter().filter(|s| s.acceleration.kind() != rayscope::accel::AccelKind::None).collect();
    if accelerated.is_empty() {
        return Ok(());
    }
    status.lines(&[
        "",
        "| scene | objects | accel | Mrays/s, with it | Mrays/s, every object | speed-up |",
        "|---|---:|---|---:|---:|---:|",
    ])?;
    let mut smaller = false;
    for scene in accelerated {
        status.set(format!("{}: with {}", scene.name, scene.acceleration.kind().name()));
        let (tb, r) = pool.install(|| time(runs, || render_with(scene, || NoObserver, &|| {})));
        let (w, h) = plain_size(scene);
        let plain = scene.clone().without_acceleration().with_image_size(w, h);
        status.set(format!("{}: every object, at {w}x{h}", scene.name));
        let (tp, rp) = pool.install(|| time(runs.min(3), || render_with(&plain, || NoObserver, &|| {})));
        let with_it = r.stats.total() as f64 / tb / 1e6;
        let every = rp.stats.total() as f64 / tp / 1e6;
        let at = if (w, h) == (scene.camera.width, scene.camera.height) {
            String::new()
        } else {
            smaller = true;
            format!(" (at {w}x{h})")
        };
        status.line(format_args!(
            "| {} | {} | {} | {:.2} | {:.3}{at} | {:.1}x |",
            scene.name,
            scene.objects.len(),
            scene.acceleration.kind().name(),
            with_it,
            every,
            with_it / every.max(f64::MIN_POSITIVE)
        ))?;
    }
    if smaller {
        status.bar.finish_and_clear();
        outln!("")?;
        outln!(
            "every object (at WxH): the plain loop is timed on a smaller image of the same view, so that a run"
        )?;
        outln!(
            "takes tens of seconds rather than many minutes; its rays per second barely depend on the image size."
        )?;
    }
    Ok(())
}

/// The object tests one timed run of the plain loop may take (tens of seconds for a scene
/// of glass, whose secondary rays are not counted here).
const PLAIN_LOOP_TESTS: f64 = 4e8;

/// The image size at which a scene's plain loop is timed: its own, or a smaller one of the
/// same aspect when pixels × samples × objects would pass [`PLAIN_LOOP_TESTS`].
fn plain_size(scene: &Scene) -> (u32, u32) {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let tests = f64::from(w)
        * f64::from(h)
        * f64::from(scene.settings.samples_per_pixel.max(1))
        * scene.objects.len().max(1) as f64;
    if tests <= PLAIN_LOOP_TESTS {
        return (w, h);
    }
    let scale = (PLAIN_LOOP_TESTS / tests).sqrt();
    let side = |x: u32| ((f64::from(x) * scale).round() as u32).clamp(16, x);
    (side(w), side(h))
}

/// What the benchmark is measuring, as a spinner line on a terminal (nothing otherwise), so
/// that a long run is seen to be working.
struct Status {
    bar: indicatif::ProgressBar,
}

impl Status {
    fn new() -> Status {
        use std::io::IsTerminal;
        let bar = if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_style(
                indicatif::ProgressStyle::with_template("{spinner} measuring {msg} ({elapsed})")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
            );
            bar.enable_steady_tick(std::time::Duration::from_millis(200));
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        Status { bar }
    }

    fn set(&self, what: String) {
        self.bar.set_message(what);
        self.bar.reset_elapsed();
    }

    /// Prints a line of the table to standard output, with the spinner cleared first.
    fn line(&self, args: std::fmt::Arguments<'_>) -> Result<()> {
        self.bar.suspend(|| super::io::out_line(args))
    }

    /// Prints several lines, as [`Status::line`].
    fn lines(&self, lines: &[&str]) -> Result<()> {
        self.bar.suspend(|| lines.iter().try_for_each(|l| super::io::out_line(format_args!("{l}"))))
    }
}

impl Drop for Status {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;

    fn nothing() -> Rendered {
        Rendered {
            image: rayscope::Image::new(1, 1),
            stats: rayscope::tracer::RayStats::default(),
            budget_exhausted_pixels: 0,
            samples: 0,
            samples_range: [u32::MAX, 0],
        }
    }

    #[test]
    fn the_baseline_and_the_candidate_alternate_in_abba_order_after_a_warm_up_of_each() {
        let log = RefCell::new(String::new());
        let (c, ratio, _) = paired(
            3,
            || {
                log.borrow_mut().push('b');
                nothing()
            },
            || {
                log.borrow_mut().push('c');
                std::thread::sleep(std::time::Duration::from_millis(2));
                nothing()
            },
        );
        assert_eq!(log.into_inner(), "bcbccbbc");
        assert!(c >= 0.002, "the candidate's median {c} s");
        assert!(ratio > 0.0 && ratio < 1.0, "the slower candidate's ratio is below 1: {ratio}");
    }

    #[test]
    fn a_median_is_the_middle_value_or_the_mean_of_the_two_middle_ones() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
    }
}
