//! Rendering a whole image in parallel, and tracing one pixel into a ray tree.
//!
//! Both go through [`pixel_color`], so the recorded tree of a pixel returns exactly the
//! colour the renderer writes for it. Rows are rendered in parallel with rayon; a pixel's
//! colour depends only on the scene and the pixel, never on the thread that traced it.
//!
//! Each pixel may trace at most `settings.ray_budget` rays over all its samples (see
//! [`crate::tracer`]); [`Rendered::budget_exhausted_pixels`] counts the pixels that needed
//! more. The image stores colours as `f32`: [`Image::get`] of a pixel is its traced colour
//! rounded to `f32` ([`crate::image::as_stored`]).

use crate::image::ImageError;
use crate::raytree::recorder::DEFAULT_RAY_CAP;
use crate::raytree::{PixelTrace, Recorder};
use crate::sampling::adaptive::{Estimate, PixelSampling, batch_key, batch_sizes};
use crate::sampling::{CameraSample, SampleSource, SampleStop, Sampler, concentric_disk};
use crate::tracer::{NoObserver, Observer, RayStats, Tracer};
use crate::{Color, Image, Scene};
use rayon::prelude::*;

/// The colour of pixel `(x, y)`, traced with `tracer`: the average (box filter) of the
/// scene's samples per pixel. Each sample's position in the pixel, lens point and time
/// come from its own random numbers, seeded by (pixel, sample, dimension). With one sample
/// and the default sampler this is one primary ray through the pixel centre, exactly.
///
/// The pixel starts with a full ray budget ([`Tracer::start_pixel`]). If the budget runs out,
/// no further sample is started and the colour is the average of the samples traced (the
/// last of them cut short); [`Tracer::budget_exhausted`] then says so. With a tolerance
/// ([`Settings::adaptive`](crate::scene::Settings::adaptive)) the pixel may stop earlier:
/// see [`pixel_sampled`], which also says how many samples it took.
pub fn pixel_color<O: Observer>(tracer: &mut Tracer<'_, O>, scene: &Scene, x: u32, y: u32) -> Color {
    pixel_sampled(tracer, scene, x, y).color
}

/// A pixel's colour and how its samples went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampled {
    /// The colour: the mean of the samples taken.
    pub color: Color,
    /// Samples taken (started: the last may have been cut short by the ray budget).
    pub samples: u32,
    /// Why the pixel took no more.
    pub stop: SampleStop,
    /// The estimated standard error of the mean, for an adaptive pixel with two samples or
    /// more (`None` otherwise: it is not computed when nothing uses it).
    pub std_error: Option<f64>,
}

/// [`pixel_color`], and how many samples the pixel took and why it stopped.
///
/// Without a tolerance the pixel takes its `samples_per_pixel` samples as one point set.
/// With one, it takes them in batches (see [`crate::sampling::adaptive`]), each a whole
/// point set of its size, and stops after the first batch that brings its estimated error
/// to the tolerance.
pub fn pixel_sampled<O: Observer>(tracer: &mut Tracer<'_, O>, scene: &Scene, x: u32, y: u32) -> Sampled {
    tracer.start_pixel();
    let count = scene.settings.samples_per_pixel.max(1);
    let sampler = scene.settings.sampler();
    let adaptive = scene.settings.adaptive();
    let camera = &scene.camera;
    let pixel = u64::from(y) * u64::from(camera.width) + u64::from(x);
    let half = camera.half_extent();
    let mut sum = Color::ZERO;
    let mut traced = 0;
    let mut estimate = Estimate::default();
    let mut stop = SampleStop::SampleLimit;
    let first = adaptive.map_or(count, |a| a.min_samples);
    // Sobol points are one sequence whose power-of-two prefixes are nets: its batches are
    // prefixes of the pixel's `count` samples. The other samplers' batches are point sets
    // of their own.
    let nested = sampler == Sampler::Sobol;
    'batches: for (batch, size) in batch_sizes(first, count).enumerate() {
        let key = if nested { pixel } else { batch_key(pixel, batch as u32) };
        for j in 0..size {
            if tracer.budget_exhausted() || tracer.budget_left() == 0 {
                tracer.mark_budget_exhausted();
                break 'batches;
            }
            let source = if nested {
                SampleSource::new(sampler, key, traced, count)
            } else {
                SampleSource::new(sampler, key, j, size)
            };
            let position = source.pixel_position();
            let lens = camera.has_lens().then(|| concentric_disk(source.lens()));
            let time = camera.has_shutter().then(|| camera.time(source.time()));
            let ray = camera.ray_through_lens_with(
                half,
                f64::from(x) + position[0],
                f64::from(y) + position[1],
                lens,
                time.unwrap_or(camera.shutter[0]),
            );
            let sample = CameraSample { index: traced, position, lens, time };
            let color = tracer.trace_sample(&sample, source, &ray);
            if count == 1 {
                let stop =
                    if tracer.budget_exhausted() { SampleStop::RayBudget } else { SampleStop::SampleLimit };
                return Sampled { color, samples: 1, stop, std_error: None };
            }
            sum += color;
            traced += 1;
            if adaptive.is_some() {
                estimate.push(color);
            }
        }
        if let Some(a) = adaptive
            && traced < count
            && estimate.std_error() <= a.tolerance
        {
            stop = SampleStop::Converged;
            break;
        }
    }
    if tracer.budget_exhausted() {
        stop = SampleStop::RayBudget;
    }
    let std_error = (adaptive.is_some() && traced >= 2).then(|| estimate.std_error());
    Sampled { color: sum / f64::from(traced), samples: traced, stop, std_error }
}

/// A rendered image and the rays it took.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The image.
    pub image: Image,
    /// Rays traced, by kind.
    pub stats: RayStats,
    /// Pixels that needed more rays than `settings.ray_budget` allows: their trees end
    /// with [`Stop::RayBudget`](crate::tracer::Stop::RayBudget). 0 for a sane scene.
    pub budget_exhausted_pixels: u64,
    /// Samples taken over all pixels: `samples_per_pixel` for each, unless adaptive
    /// sampling stopped some earlier (or their ray budget ran out).
    pub samples: u64,
    /// The fewest and the most samples any pixel took (`[u32::MAX, 0]` for no pixels).
    pub samples_range: [u32; 2],
}

/// Renders the scene with all threads of the current rayon pool.
///
/// The image is allocated like any `Vec`: if that fails the process aborts. For large
/// images use [`try_render_with`], which returns an error instead.
#[must_use]
pub fn render(scene: &Scene) -> Image {
    render_with(scene, || NoObserver, &|| {}).image
}

/// Renders with a fresh observer per row (made by `observer`), calling `row_done` after
/// each row (for progress bars). Like [`render`], it aborts if the image cannot be
/// allocated; [`try_render_with`] does not.
pub fn render_with<O, F>(scene: &Scene, observer: F, row_done: &(dyn Fn() + Sync)) -> Rendered
where
    O: Observer,
    F: Fn() -> O + Sync,
{
    let image = Image::new(scene.camera.width, scene.camera.height);
    render_into(scene, image, observer, row_done)
}

/// [`render_with`], but an image too large to allocate is an error
/// ([`ImageError::Allocation`]), not an abort.
pub fn try_render_with<O, F>(
    scene: &Scene,
    observer: F,
    row_done: &(dyn Fn() + Sync),
) -> Result<Rendered, ImageError>
where
    O: Observer,
    F: Fn() -> O + Sync,
{
    let image = Image::try_new(scene.camera.width, scene.camera.height)?;
    Ok(render_into(scene, image, observer, row_done))
}

/// Renders into `image`, which has the camera's size.
fn render_into<O, F>(scene: &Scene, mut image: Image, observer: F, row_done: &(dyn Fn() + Sync)) -> Rendered
where
    O: Observer,
    F: Fn() -> O + Sync,
{
    let width = (image.width as usize).max(1);
    let (stats, budget_exhausted_pixels, samples, samples_range) = image
        .pixels
        .par_chunks_mut(width)
        .enumerate()
        .map(|(y, row)| {
            let mut tracer = Tracer::new(scene, observer());
            let (mut exhausted, mut samples, mut range) = (0, 0, [u32::MAX, 0]);
            for (x, pixel) in row.iter_mut().enumerate() {
                let sampled = pixel_sampled(&mut tracer, scene, x as u32, y as u32);
                *pixel = sampled.color.as_vec3();
                exhausted += u64::from(tracer.budget_exhausted());
                samples += u64::from(sampled.samples);
                range = [range[0].min(sampled.samples), range[1].max(sampled.samples)];
            }
            row_done();
            (tracer.stats(), exhausted, samples, range)
        })
        .reduce(
            || (RayStats::default(), 0, 0, [u32::MAX, 0]),
            |(mut a, m, s, r), (b, n, t, q)| {
                a += b;
                (a, m + n, s + t, [r[0].min(q[0]), r[1].max(q[1])])
            },
        );
    Rendered { image, stats, budget_exhausted_pixels, samples, samples_range }
}

/// A pixel outside the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("pixel ({x}, {y}) is outside the {width}x{height} image")]
pub struct PixelOutOfRange {
    /// Requested x.
    pub x: u32,
    /// Requested y.
    pub y: u32,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
}

/// Traces pixel `(x, y)` with the recorder: the ray tree of each of its samples, and their
/// average, which is exactly the colour [`render`] traces for the pixel (and stores rounded
/// to `f32`). It keeps at most [`DEFAULT_RAY_CAP`] rays, or the scene's ray budget if that
/// is smaller.
pub fn trace_pixel(scene: &Scene, x: u32, y: u32) -> Result<PixelTrace, PixelOutOfRange> {
    trace_pixel_capped(scene, x, y, DEFAULT_RAY_CAP)
}

/// [`trace_pixel`] keeping at most `cap` rays (or the scene's ray budget, if smaller) over
/// all samples. The trees say if the cap was reached, and the trace if the budget was.
pub fn trace_pixel_capped(scene: &Scene, x: u32, y: u32, cap: usize) -> Result<PixelTrace, PixelOutOfRange> {
    let (width, height) = (scene.camera.width, scene.camera.height);
    if x >= width || y >= height {
        return Err(PixelOutOfRange { x, y, width, height });
    }
    let mut tracer = Tracer::new(scene, Recorder::new(scene, cap));
    let sampled = pixel_sampled(&mut tracer, scene, x, y);
    let (exhausted, rays) = (tracer.budget_exhausted(), tracer.pixel_rays());
    let mut trace = tracer.into_observer().finish([x, y], sampled.color);
    trace.budget_exhausted = exhausted;
    trace.traced_rays = rays;
    trace.sampling = scene.settings.adaptive().map(|a| PixelSampling {
        samples: sampled.samples,
        limit: scene.settings.samples_per_pixel,
        stop: sampled.stop,
        std_error: sampled.std_error,
        tolerance: a.tolerance,
        min_samples: a.min_samples,
    });
    Ok(trace)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::as_stored;
    use crate::tracer::Stop;

    /// The hardening issue's scene: six nested glass spheres, depth 64, no cutoff, so a
    /// full tree would have about 2^64 rays. Their indices alternate, so that every surface
    /// splits the ray (between equal indices nothing is reflected).
    const DEEP_GLASS: &str = r#"{
        "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 4, "height": 3 },
        "settings": { "max_depth": 64, "cutoff": 0 },
        "lights": [ { "position": [5, 5, 5] } ],
        "materials": { "glass": { "color": [1, 1, 1], "transparency": 0.9, "reflective": 0.9, "ior": 1.5 },
                       "flint": { "color": [1, 1, 1], "transparency": 0.9, "reflective": 0.9, "ior": 1.7 } },
        "objects": [
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "glass" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.1, "material": "flint" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.2, "material": "glass" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.3, "material": "flint" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.4, "material": "glass" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1.5, "material": "flint" }
        ]
    }"#;

    fn deep_glass() -> Scene {
        Scene::from_json_str(DEEP_GLASS, "deep-glass.json").unwrap()
    }

    /// The pixels of the 4x3 deep-glass image whose primary ray meets the glass: the two
    /// middle columns (the outer ones miss it with the default 45° field of view).
    const ON_GLASS: [(u32, u32); 6] = [(1, 0), (2, 0), (1, 1), (2, 1), (1, 2), (2, 2)];

    fn shipped(name: &str, width: u32, height: u32) -> Scene {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.json"));
        Scene::from_json_file(path).unwrap().with_image_size(width, height)
    }

    #[test]
    fn the_ray_budget_stops_a_pixel_whose_tree_would_never_end() {
        let mut scene = deep_glass();
        // A budget above the recording cap, to see both at work.
        scene.settings.ray_budget = Some(200_000);
        let rendered = render_with(&scene, || NoObserver, &|| {});
        assert_eq!(rendered.budget_exhausted_pixels, 6, "every pixel that sees the glass hits the budget");
        assert_eq!(rendered.stats.total(), 6 * scene.settings.ray_budget() + 6, "the rest is 6 misses");
        for (x, y) in (0..3).flat_map(|y| (0..4).map(move |x| (x, y))) {
            let trace = trace_pixel(&scene, x, y).unwrap();
            let tree = trace.tree();
            if !ON_GLASS.contains(&(x, y)) {
                assert!(
                    !trace.budget_exhausted && tree.rays.len() == 1 && tree.rays[0].stop == Some(Stop::Miss)
                );
                continue;
            }
            assert!(trace.budget_exhausted, "({x}, {y})");
            assert_eq!(trace.traced_rays, scene.settings.ray_budget());
            assert_eq!(tree.rays[0].stop, Some(Stop::RayBudget), "the primary ray was cut short");
            assert!(tree.truncated && tree.rays.len() == DEFAULT_RAY_CAP, "recording stops at the cap");
            assert_eq!(
                as_stored(trace.color).to_array().map(f64::to_bits),
                rendered.image.get(x, y).unwrap().to_array().map(f64::to_bits),
                "the tree explains the pixel even when the budget cut it short ({x}, {y})"
            );
        }
        // With a narrower view every pixel sees the glass, and every pixel hits the budget.
        let narrow = DEEP_GLASS.replace(r#""width""#, r#""fov": 20, "width""#);
        let narrow = Scene::from_json_str(&narrow, "narrow.json").unwrap();
        let rendered = render_with(&narrow, || NoObserver, &|| {});
        assert_eq!(rendered.budget_exhausted_pixels, 12);
        for (x, y) in [(0, 0), (3, 2)] {
            let trace = trace_pixel(&narrow, x, y).unwrap();
            assert_eq!(trace.tree().rays[0].stop, Some(Stop::RayBudget));
            assert_eq!(as_stored(trace.color), rendered.image.get(x, y).unwrap());
        }
    }

    #[test]
    fn rays_open_when_the_budget_runs_out_end_with_the_budget_stop_and_return_what_they_had() {
        let mut scene = deep_glass();
        scene.settings.ray_budget = Some(40);
        let trace = trace_pixel(&scene, 2, 1).unwrap();
        let tree = trace.tree();
        assert!(trace.budget_exhausted && !tree.truncated);
        assert_eq!((tree.rays.len(), trace.traced_rays), (40, 40), "all 40 rays recorded");
        // The open rays at the end are the chain from the last ray back to the primary.
        let mut open = Vec::new();
        let mut id = Some(tree.rays.len() - 1);
        while let Some(i) = id {
            open.push(i);
            id = tree.rays[i].parent;
        }
        for r in &tree.rays {
            let cut = r.stop == Some(Stop::RayBudget);
            // The last ray traced may itself have been a leaf (a miss, a shadow ray).
            if r.id != tree.rays.len() - 1 {
                assert_eq!(cut, open.contains(&r.id), "ray {}: {:?}", r.id, r.stop);
            }
            // Every colour is still its local colour plus its traced children's shares.
            if let Some(local) = r.local {
                let sum = tree
                    .children(r.id)
                    .filter(|c| c.kind != crate::geometry::RayKind::Shadow)
                    .fold(local, |acc, c| acc + c.weight / r.weight * c.color);
                assert!((sum - r.color).abs().max_element() < 1e-9, "ray {}", r.id);
            }
        }
        let text = trace.to_text(0);
        assert!(text.contains("[ray_budget]") && text.contains("ray budget ran out"), "{text}");
        let json = trace.to_json(0);
        assert_eq!(json["budget_exhausted"], true);
        assert_eq!(json["ray_budget"], 40);
        assert_eq!(json["rays"][0]["stop"], "ray_budget");
    }

    #[test]
    fn the_trace_json_of_a_budget_exhausted_pixel_is_bounded_and_says_why() {
        let mut scene = deep_glass();
        scene.settings.ray_budget = Some(200_000);
        let trace = trace_pixel(&scene, 2, 1).unwrap();
        let json = serde_json::to_string_pretty(&trace.to_json(0)).unwrap();
        assert!(json.len() < 40_000_000, "{} bytes", json.len());
        let value: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(value["truncated"], true);
        assert_eq!(value["budget_exhausted"], true);
        assert_eq!(value["ray_cap"], DEFAULT_RAY_CAP);
        assert_eq!(value["traced_rays"], scene.settings.ray_budget());
        assert_eq!(value["unrecorded_rays"], scene.settings.ray_budget() - DEFAULT_RAY_CAP as u64);
    }

    #[test]
    fn the_recorder_keeps_no_more_than_the_budget() {
        let mut scene = deep_glass();
        scene.settings.ray_budget = Some(7);
        let tree = trace_pixel_capped(&scene, 1, 1, 1000).unwrap().into_tree();
        assert_eq!((tree.ray_cap, tree.rays.len(), tree.truncated), (7, 7, false));
    }

    #[test]
    fn the_budget_is_per_pixel_so_the_image_does_not_depend_on_threads() {
        let mut scene = deep_glass();
        scene.settings.ray_budget = Some(5_000);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| render_with(&scene, || NoObserver, &|| {}))
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one.image, two.image);
        assert_eq!((one.budget_exhausted_pixels, two.budget_exhausted_pixels), (6, 6));
        assert_eq!(one.stats, two.stats);
    }

    #[test]
    fn a_sampled_pixel_stops_starting_samples_when_its_budget_is_spent() {
        let mut scene = deep_glass();
        scene.settings.samples_per_pixel = 8;
        scene.settings.ray_budget = Some(300);
        let image = render(&scene);
        for (x, y) in [(1, 0), (2, 1)] {
            let trace = trace_pixel(&scene, x, y).unwrap();
            assert!(trace.budget_exhausted);
            assert!(trace.samples.len() < 8, "{} samples", trace.samples.len());
            let last = trace.samples.last().unwrap();
            assert_eq!(last.rays[0].stop, Some(Stop::RayBudget));
            let mean = trace.samples.iter().map(|s| s.color).sum::<Color>() / trace.samples.len() as f64;
            assert_eq!(trace.color, mean, "the average of the samples traced");
            assert_eq!(as_stored(trace.color), image.get(x, y).unwrap());
        }
    }

    #[test]
    fn without_a_setting_the_budget_is_so_many_rays_per_sample() {
        let mut scene = deep_glass();
        assert_eq!(scene.settings.ray_budget(), crate::limits::DEFAULT_RAYS_PER_SAMPLE);
        let trace = trace_pixel(&scene, 2, 1).unwrap();
        assert!(trace.budget_exhausted && !trace.truncated());
        assert_eq!(trace.traced_rays, crate::limits::DEFAULT_RAYS_PER_SAMPLE);
        scene.settings.samples_per_pixel = 3;
        assert_eq!(scene.settings.ray_budget(), 3 * crate::limits::DEFAULT_RAYS_PER_SAMPLE);
        scene.settings.ray_budget = Some(10);
        assert_eq!(scene.settings.ray_budget(), 10, "a budget the scene sets wins");
    }

    #[test]
    fn shipped_scenes_stay_far_within_the_budget_and_the_recording_cap() {
        let names = ["default", "mirror-glass", "glossy", "depth-of-field", "soft-shadows", "rtiow-final"];
        for name in names {
            let scene = shipped(name, 24, 18);
            let rendered = render_with(&scene, || NoObserver, &|| {});
            assert_eq!(rendered.budget_exhausted_pixels, 0, "{name}");
            let trace = trace_pixel(&scene, 12, 9).unwrap();
            assert!(!trace.budget_exhausted && !trace.truncated(), "{name}");
            assert_eq!(trace.samples.len() as u32, scene.settings.samples_per_pixel.max(1));
        }
    }

    #[test]
    fn a_failed_allocation_is_an_error_from_try_render_with() {
        // The camera is never that large through a scene file; the renderer must still not
        // abort if it is.
        let mut scene = deep_glass();
        scene.camera.width = u32::MAX;
        scene.camera.height = u32::MAX;
        let e = try_render_with(&scene, || NoObserver, &|| {}).unwrap_err();
        assert!(matches!(e, ImageError::Allocation { .. }), "{e}");
        let ok = try_render_with(&shipped("shadows", 8, 6), || NoObserver, &|| {}).unwrap();
        assert_eq!(ok.image, render(&shipped("shadows", 8, 6)));
    }
}
