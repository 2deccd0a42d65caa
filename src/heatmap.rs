//! Where the work goes: a false-colour image of what each pixel's rays cost in the
//! acceleration structure, or of how many samples it took (`rayscope render --heatmap`),
//! with a colour bar and its scale.
//!
//! Each pixel is traced by the render's own code path with an observer that sums the cost
//! of every ray of the pixel (primary, shadow, reflected, refracted, over all samples), and
//! the samples it took (fewer than `samples_per_pixel` where adaptive sampling stopped it).

use crate::Scene;
use crate::accel::RayCost;
use crate::diagram::canvas::Canvas;
use crate::render::pixel_sampled;
use crate::tracer::{Observer, Tracer};
use rayon::prelude::*;
use tiny_skia::Pixmap;

/// What a heatmap shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Box and primitive tests together.
    Tests,
    /// Bounding-box tests.
    Boxes,
    /// Primitive tests.
    Primitives,
    /// Samples taken (where adaptive sampling sent them).
    Samples,
}

impl Metric {
    /// The value of a pixel's `cost` and `samples` this metric shows.
    #[must_use]
    pub fn of(self, cost: &RayCost, samples: u32) -> u32 {
        match self {
            Metric::Tests => cost.tests(),
            Metric::Boxes => cost.boxes_tested,
            Metric::Primitives => cost.primitives_tested,
            Metric::Samples => samples,
        }
    }

    /// Words for the colour bar.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Metric::Tests => "intersection tests per pixel (boxes + primitives)",
            Metric::Boxes => "bounding-box tests per pixel",
            Metric::Primitives => "primitive tests per pixel",
            Metric::Samples => "samples per pixel",
        }
    }
}

/// Sums the cost of every ray it sees.
#[derive(Debug, Default)]
struct CostSum(RayCost);

impl Observer for CostSum {
    fn wants_cost(&self) -> bool {
        true
    }
    fn ray_cost(&mut self, cost: &RayCost) {
        self.0 = self.0.plus(*cost);
    }
}

/// Every pixel's cost, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct CostMap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The summed cost of each pixel's rays.
    pub costs: Vec<RayCost>,
    /// The samples each pixel took.
    pub samples: Vec<u32>,
}

impl CostMap {
    /// Traces every pixel (in parallel; the result does not depend on the thread count).
    /// Like [`crate::render::render`], it aborts if the map cannot be allocated;
    /// [`CostMap::try_of`] does not.
    #[must_use]
    pub fn of(scene: &Scene) -> CostMap {
        let (w, h) = (scene.camera.width, scene.camera.height);
        let n = w as usize * h as usize;
        Self::trace(scene, Vec::with_capacity(n), Vec::with_capacity(n))
    }

    /// [`CostMap::of`], but a map too large for memory is an error, not an abort.
    pub fn try_of(scene: &Scene) -> Result<CostMap, crate::image::ImageError> {
        let (w, h) = (scene.camera.width, scene.camera.height);
        let bytes = u128::from(w) * u128::from(h) * std::mem::size_of::<RayCost>() as u128;
        let error = || crate::image::ImageError::Allocation { width: w, height: h, bytes };
        let count = (w as usize).checked_mul(h as usize).ok_or_else(error)?;
        let mut costs = Vec::new();
        costs.try_reserve_exact(count).map_err(|_| error())?;
        let mut samples = Vec::new();
        samples.try_reserve_exact(count).map_err(|_| error())?;
        Ok(Self::trace(scene, costs, samples))
    }

    fn trace(scene: &Scene, mut costs: Vec<RayCost>, mut samples: Vec<u32>) -> CostMap {
        let (w, h) = (scene.camera.width, scene.camera.height);
        // Within the capacity reserved: no second allocation.
        costs.resize(w as usize * h as usize, RayCost::default());
        samples.resize(w as usize * h as usize, 0);
        let width = (w as usize).max(1);
        costs.par_chunks_mut(width).zip(samples.par_chunks_mut(width)).enumerate().for_each(
            |(y, (row, taken))| {
                let mut tracer = Tracer::new(scene, CostSum::default());
                for (x, (cost, n)) in row.iter_mut().zip(taken.iter_mut()).enumerate() {
                    tracer.observer_mut().0 = RayCost::default();
                    *n = pixel_sampled(&mut tracer, scene, x as u32, y as u32).samples;
                    *cost = tracer.observer_mut().0;
                }
            },
        );
        CostMap { width: w, height: h, costs, samples }
    }

    /// Each pixel's value of `metric`, row by row.
    fn values(&self, metric: Metric) -> impl Iterator<Item = u32> + '_ {
        self.costs.iter().zip(&self.samples).map(move |(c, &n)| metric.of(c, n))
    }

    /// The cost of pixel `(x, y)`.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Option<RayCost> {
        (x < self.width && y < self.height).then(|| self.costs[(y * self.width + x) as usize])
    }

    /// The largest value of `metric` over the image (0 for an image of no cost).
    #[must_use]
    pub fn max(&self, metric: Metric) -> u32 {
        self.values(metric).max().unwrap_or(0)
    }

    /// The mean of `metric` per pixel.
    #[must_use]
    pub fn mean(&self, metric: Metric) -> f64 {
        let n = self.costs.len().max(1) as f64;
        self.values(metric).map(f64::from).sum::<f64>() / n
    }

    /// The 99th percentile of `metric` over the image (at least 1): the top of the colour
    /// scale, so that a few very costly pixels (deep glass) do not leave the rest dark.
    #[must_use]
    pub fn scale(&self, metric: Metric) -> u32 {
        if metric == Metric::Samples {
            // Sample counts are bounded by the scene's limit: show the whole range.
            return self.max(metric).max(1);
        }
        // An image too large to sort in memory takes its largest value instead.
        let Ok(mut v) = crate::memory::vec_with_capacity(self.costs.len(), crate::memory::Needed::Heatmap)
        else {
            return self.max(metric).max(1);
        };
        v.extend(self.values(metric));
        if v.is_empty() {
            return 1;
        }
        let k = (v.len() - 1) * 99 / 100;
        let (_, p, _) = v.select_nth_unstable(k);
        (*p).max(1)
    }

    /// The map alone, the image's size, coloured as [`CostMap::draw`] colours it (what the
    /// app lays over the render).
    #[must_use]
    pub fn draw_map(&self, metric: Metric) -> Option<Pixmap> {
        let max = f64::from(self.scale(metric));
        let mut p = crate::image::try_pixmap(self.width, self.height)?;
        for (dst, v) in p.pixels_mut().iter_mut().zip(self.values(metric)) {
            let [r, g, b] = colormap(f64::from(v) / max);
            if let Some(px) = tiny_skia::PremultipliedColorU8::from_rgba(r, g, b, 255) {
                *dst = px;
            }
        }
        Some(p)
    }

    /// The heatmap image: each pixel coloured by `metric` on a linear scale from 0 to the
    /// 99th percentile (pixels above it get the top colour), and a colour bar with its
    /// scale to the right. `None` if the image cannot be allocated.
    #[must_use]
    pub fn draw(&self, metric: Metric) -> Option<Pixmap> {
        let max = self.scale(metric);
        let mut values =
            crate::memory::vec_with_capacity(self.costs.len(), crate::memory::Needed::Heatmap).ok()?;
        values.extend(self.values(metric).map(f64::from));
        let top_label = if self.max(metric) > max { format!("{max}+") } else { format!("{max}") };
        let word = match metric {
            Metric::Tests => "tests",
            Metric::Boxes => "box tests",
            Metric::Primitives => "prim. tests",
            Metric::Samples => "samples",
        };
        draw_values(
            self.width,
            self.height,
            &values,
            f64::from(max),
            word,
            [top_label, format!("{}", max / 2)],
            &[format!("mean {:.0}", self.mean(metric)), format!("max {}", self.max(metric))],
        )
    }
}

/// A false-colour image of one value per pixel (`width × height`, row by row), on a linear
/// scale from 0 to `max` (higher values get the top colour), with a colour bar to the
/// right: `title` above it, `scale` = [top label, middle label] beside it and `footer`
/// lines below. `None` if the image cannot be allocated.
#[must_use]
pub fn draw_values(
    width: u32,
    height: u32,
    values: &[f64],
    max: f64,
    title: &str,
    scale: [String; 2],
    footer: &[String],
) -> Option<Pixmap> {
    let bar = 150u32;
    let (w, h) = (width, height.max(120));
    let mut c = Canvas::new(w + bar, h, [24, 24, 28, 255])?;
    {
        let data = c.pixmap.pixels_mut();
        for y in 0..height {
            for x in 0..width {
                let Some(&value) = values.get((y * width + x) as usize) else { continue };
                let [r, g, b] = colormap(if max > 0.0 { value / max } else { 0.0 });
                if let Some(p) = tiny_skia::PremultipliedColorU8::from_rgba(r, g, b, 255) {
                    data[(y * (w + bar) + x) as usize] = p;
                }
            }
        }
    }
    // The colour bar: 0 at the bottom, the maximum at the top.
    let (x0, top, bottom) = (w as f32 + 16.0, 28.0f32, h as f32 - 28.0);
    let steps = (bottom - top).max(1.0) as u32;
    for i in 0..steps {
        let v = 1.0 - f64::from(i) / f64::from(steps.max(1));
        let [r, g, b] = colormap(v);
        c.rect(x0, top + i as f32, 22.0, 1.0, [r, g, b, 255]);
    }
    let size = 12.0;
    let white = [235, 235, 240, 255];
    c.text(x0 + 28.0, top - 6.0, &scale[0], size, white);
    c.text(x0 + 28.0, (top + bottom) / 2.0 - 6.0, &scale[1], size, white);
    c.text(x0 + 28.0, bottom - 6.0, "0", size, white);
    c.text(x0 - 8.0, 6.0, title, size, white);
    for (k, line) in footer.iter().enumerate() {
        c.text(x0 - 8.0, bottom + 4.0 + 12.0 * k as f32, line, size, white);
    }
    Some(c.pixmap)
}

/// A perceptually ordered colour for `v` in [0, 1]: dark blue through purple and orange to
/// pale yellow (a few stops of matplotlib's "inferno", linearly blended).
#[must_use]
pub fn colormap(v: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 6] = [
        [0.0, 0.0, 4.0],
        [40.0, 11.0, 84.0],
        [101.0, 21.0, 110.0],
        [188.0, 55.0, 84.0],
        [249.0, 142.0, 9.0],
        [252.0, 255.0, 164.0],
    ];
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 } * (STOPS.len() - 1) as f64;
    let i = (v.floor() as usize).min(STOPS.len() - 2);
    let f = v - i as f64;
    let mix = |k: usize| (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8;
    [mix(0), mix(1), mix(2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_sums_every_ray_of_the_pixel_as_its_tree_records_it() {
        let scene = Scene::builtin_default().with_image_size(32, 24);
        let map = CostMap::of(&scene);
        for (x, y) in [(16, 12), (3, 20), (30, 2)] {
            let trace = crate::render::trace_pixel(&scene, x, y).unwrap();
            // The tree's shadow rays ask for the nearest blocker, the render for any: add
            // up the camera-side rays, whose queries are the same, and compare those.
            let from_tree: u32 = trace.samples[0]
                .rays
                .iter()
                .filter(|r| r.kind != crate::geometry::RayKind::Shadow)
                .map(|r| r.cost.primitives_tested)
                .sum();
            let shadows =
                trace.samples[0].rays.iter().filter(|r| r.kind == crate::geometry::RayKind::Shadow).count()
                    as u32;
            let got = map.get(x, y).unwrap().primitives_tested;
            // The default scene has no structure: a camera-side ray tests every object, a
            // shadow ray stops at its first blocker (so at most every object).
            let n = scene.objects.len() as u32;
            assert!(got >= from_tree && got <= from_tree + shadows * n, "({x}, {y}): {got} vs {from_tree}");
        }
        assert!(map.max(Metric::Tests) >= scene.objects.len() as u32);
    }

    #[test]
    fn colours_run_from_dark_to_light() {
        let lum = |c: [u8; 3]| 0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2]);
        let mut last = -1.0;
        for i in 0..=20 {
            let l = lum(colormap(f64::from(i) / 20.0));
            assert!(l > last, "step {i}");
            last = l;
        }
        assert_eq!(colormap(f64::NAN), colormap(0.0));
    }
}
