//! Rendering a whole image in parallel, and tracing one pixel into a ray tree.
//!
//! Both go through [`pixel_color`], so the recorded tree of a pixel returns exactly the
//! colour the renderer writes for it. Rows are rendered in parallel with rayon; a pixel's
//! colour depends only on the scene and the pixel, never on the thread that traced it.

use crate::raytree::recorder::DEFAULT_RAY_CAP;
use crate::raytree::{PixelTrace, Recorder};
use crate::sampling::{CameraSample, SampleRng, concentric_disk};
use crate::tracer::{NoObserver, Observer, RayStats, Tracer};
use crate::{Color, Image, Scene};
use rayon::prelude::*;

/// The colour of pixel `(x, y)`, traced with `tracer`: the average (box filter) of the
/// scene's samples per pixel. Each sample's position in the pixel, lens point and time
/// come from its own random numbers, seeded by (pixel, sample, dimension). With one sample
/// and the default sampler this is one primary ray through the pixel centre, exactly.
pub fn pixel_color<O: Observer>(tracer: &mut Tracer<'_, O>, scene: &Scene, x: u32, y: u32) -> Color {
    let count = scene.settings.samples_per_pixel.max(1);
    let sampler = scene.settings.sampler();
    let camera = &scene.camera;
    let pixel = u64::from(y) * u64::from(camera.width) + u64::from(x);
    let mut sum = Color::ZERO;
    for index in 0..count {
        let rng = SampleRng::new(pixel, index);
        let position = sampler.position(index, count, &rng);
        let lens = camera.has_lens().then(|| concentric_disk([rng.get(2), rng.get(3)]));
        let time = camera.has_shutter().then(|| camera.time(rng.get(4)));
        let ray = camera.ray_through_lens(
            f64::from(x) + position[0],
            f64::from(y) + position[1],
            lens,
            time.unwrap_or(camera.shutter[0]),
        );
        let sample = CameraSample { index, position, lens, time };
        let color = tracer.trace_sample(&sample, rng, &ray);
        if count == 1 {
            return color;
        }
        sum += color;
    }
    sum / f64::from(count)
}

/// A rendered image and the rays it took.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The image.
    pub image: Image,
    /// Rays traced, by kind.
    pub stats: RayStats,
}

/// Renders the scene with all threads of the current rayon pool.
#[must_use]
pub fn render(scene: &Scene) -> Image {
    render_with(scene, || NoObserver, &|| {}).image
}

/// Renders with a fresh observer per row (made by `observer`), calling `row_done` after
/// each row (for progress bars).
pub fn render_with<O, F>(scene: &Scene, observer: F, row_done: &(dyn Fn() + Sync)) -> Rendered
where
    O: Observer,
    F: Fn() -> O + Sync,
{
    let (width, height) = (scene.camera.width, scene.camera.height);
    let mut image = Image::new(width, height);
    let stats = image
        .pixels
        .par_chunks_mut(width as usize)
        .enumerate()
        .map(|(y, row)| {
            let mut tracer = Tracer::new(scene, observer());
            for (x, pixel) in row.iter_mut().enumerate() {
                *pixel = pixel_color(&mut tracer, scene, x as u32, y as u32);
            }
            row_done();
            tracer.stats()
        })
        .reduce(RayStats::default, |mut a, b| {
            a += b;
            a
        });
    Rendered { image, stats }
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
/// average, which is exactly the colour [`render`] writes for the pixel.
pub fn trace_pixel(scene: &Scene, x: u32, y: u32) -> Result<PixelTrace, PixelOutOfRange> {
    trace_pixel_capped(scene, x, y, DEFAULT_RAY_CAP)
}

/// [`trace_pixel`] keeping at most `cap` rays over all samples (the trees say if the cap
/// was reached).
pub fn trace_pixel_capped(scene: &Scene, x: u32, y: u32, cap: usize) -> Result<PixelTrace, PixelOutOfRange> {
    let (width, height) = (scene.camera.width, scene.camera.height);
    if x >= width || y >= height {
        return Err(PixelOutOfRange { x, y, width, height });
    }
    let mut tracer = Tracer::new(scene, Recorder::new(scene, cap));
    let color = pixel_color(&mut tracer, scene, x, y);
    Ok(tracer.into_observer().finish([x, y], color))
}
