//! Speed against accuracy: render a scene many ways, measure each one's time and its error
//! against a high-sample reference, and fit how the error falls as time grows.
//!
//! A study varies one axis ([`Vary`]: the sampler, the acceleration structure, `max_depth`
//! or `cutoff`) over a list of sample counts. Each configuration is rendered `runs` times
//! (the median time is kept) and compared with the reference, over the whole image and over
//! the [regions](regions) where methods differ most: edges, penumbrae, defocus and glossy
//! reflections. [`fit`] gives each method's log–log slope with its uncertainty, the Pareto
//! front and the efficiency `1 / (MSE × time)`. This module knows nothing of files, charts
//! or the command line; `rayscope study` and the app build on it.

pub mod compare;
pub mod fit;
pub mod metrics;
pub mod regions;
pub mod stability;

use crate::accel::AccelKind;
use crate::image::ImageError;
use crate::render::try_render_with;
use crate::sampling::Sampler;
use crate::tracer::NoObserver;
use crate::{Image, Scene};
use regions::Regions;
use serde::Serialize;
use std::time::Instant;

/// What a study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// `settings.sampler`.
    Sampler,
    /// `settings.accel` (time only: the image, and so the error, must not change).
    Accel,
    /// `settings.max_depth`: what truncating the tree costs in error and saves in time.
    MaxDepth,
    /// `settings.cutoff`: the same, by weight.
    Cutoff,
    /// `settings.tolerance`: adaptive sampling (the sample count is then each pixel's
    /// limit) against uniform (`off`).
    Tolerance,
    /// `settings.light_samples`: shadow rays per area light per hit.
    LightSamples,
    /// `settings.glossy_samples`: reflected rays per glossy hit.
    GlossySamples,
}

impl Axis {
    /// The name used on the command line and in the outputs.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Axis::Sampler => "sampler",
            Axis::Accel => "accel",
            Axis::MaxDepth => "max_depth",
            Axis::Cutoff => "cutoff",
            Axis::Tolerance => "tolerance",
            Axis::LightSamples => "light_samples",
            Axis::GlossySamples => "glossy_samples",
        }
    }
}

/// One value of the axis: a method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A sampler.
    Sampler(Sampler),
    /// An acceleration structure.
    Accel(AccelKind),
    /// A recursion depth limit.
    MaxDepth(u32),
    /// A weight cutoff.
    Cutoff(f64),
    /// An adaptive-sampling tolerance, or `None` for uniform sampling.
    Tolerance(Option<f64>),
    /// Shadow rays per area light per hit.
    LightSamples(u32),
    /// Reflected rays per glossy hit.
    GlossySamples(u32),
}

impl Value {
    /// The method's name, as the outputs list it.
    #[must_use]
    pub fn label(&self) -> String {
        match self {
            Value::Sampler(s) => s.name().to_string(),
            Value::Accel(a) => a.name().to_string(),
            Value::MaxDepth(d) => format!("max_depth {d}"),
            Value::Cutoff(c) => format!("cutoff {c}"),
            Value::Tolerance(None) => "uniform".to_string(),
            Value::Tolerance(Some(t)) => format!("adaptive {t}"),
            Value::LightSamples(n) => format!("light_samples {n}"),
            Value::GlossySamples(n) => format!("glossy_samples {n}"),
        }
    }

    /// `scene` set to this value, or why its structure cannot be built.
    fn apply(&self, mut scene: Scene) -> Result<Scene, crate::accel::BuildError> {
        match *self {
            Value::Sampler(s) => scene.settings.sampler = Some(s),
            Value::Accel(a) => scene = scene.try_with_accel(a)?,
            Value::MaxDepth(d) => scene.settings.max_depth = d,
            Value::Cutoff(c) => scene.settings.cutoff = c,
            Value::Tolerance(t) => scene.settings.tolerance = t,
            Value::LightSamples(n) => scene.settings.light_samples = n,
            Value::GlossySamples(n) => scene.settings.glossy_samples = n,
        }
        Ok(scene)
    }
}

/// The axis and its values, as `--vary sampler=random,stratified` gives them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    /// What is varied.
    pub axis: Axis,
    /// The methods compared.
    pub values: Vec<Value>,
}

impl Vary {
    /// Parses `AXIS=V1,V2,…`; the error says what was expected.
    pub fn parse(text: &str) -> Result<Vary, String> {
        let (axis, list) = text
            .split_once('=')
            .ok_or_else(|| format!("`{text}`: expected AXIS=V1,V2,… (e.g. sampler=random,stratified)"))?;
        let axis = match axis.trim() {
            "sampler" => Axis::Sampler,
            "accel" => Axis::Accel,
            "max_depth" => Axis::MaxDepth,
            "cutoff" => Axis::Cutoff,
            "tolerance" => Axis::Tolerance,
            "light_samples" => Axis::LightSamples,
            "glossy_samples" => Axis::GlossySamples,
            "" => {
                return Err(format!(
                    "`{text}`: nothing before `=`: name what to vary, one of sampler, accel, max_depth, \
                     cutoff, tolerance, light_samples or glossy_samples"
                ));
            }
            other => {
                return Err(format!(
                    "`{other}`: expected sampler, accel, max_depth, cutoff, tolerance, light_samples or glossy_samples"
                ));
            }
        };
        let mut values = Vec::new();
        let items: Vec<&str> = list.split(',').map(str::trim).collect();
        if let Some(k) = items.iter().position(|v| v.is_empty()).filter(|_| items.len() > 1) {
            return Err(format!("item {} of `{list}` is empty; separate the values by single commas", k + 1));
        }
        for v in items.into_iter().filter(|v| !v.is_empty()) {
            let value = match axis {
                Axis::Sampler => Value::Sampler(Sampler::from_name(v).ok_or_else(|| {
                    format!("sampler `{v}`: expected regular, random, stratified or sobol")
                })?),
                Axis::Accel => {
                    Value::Accel(AccelKind::ALL.into_iter().find(|a| a.name() == v).ok_or_else(|| {
                        format!("accel `{v}`: expected none, boxes, bvh, grid, wide or auto")
                    })?)
                }
                Axis::MaxDepth => Value::MaxDepth(
                    v.parse::<u32>()
                        .ok()
                        .and_then(|d| crate::limits::max_depth(d).ok())
                        .ok_or_else(|| format!("max_depth `{v}`: expected a whole number from 0 to 64"))?,
                ),
                Axis::Cutoff => Value::Cutoff(
                    v.parse::<f64>()
                        .ok()
                        .filter(|c| (0.0..=1.0).contains(c))
                        .ok_or_else(|| format!("cutoff `{v}`: expected a number from 0 to 1"))?,
                ),
                Axis::LightSamples | Axis::GlossySamples => {
                    let n =
                        v.parse::<u32>().ok().and_then(|n| crate::limits::rays_per_hit(n).ok()).ok_or_else(
                            || format!("{} `{v}`: expected a whole number from 1 to 256", axis.name()),
                        )?;
                    if axis == Axis::LightSamples { Value::LightSamples(n) } else { Value::GlossySamples(n) }
                }
                Axis::Tolerance if v == "off" => Value::Tolerance(None),
                Axis::Tolerance => Value::Tolerance(Some(
                    v.parse::<f64>().ok().and_then(|t| crate::limits::tolerance(t).ok()).ok_or_else(
                        || format!("tolerance `{v}`: expected off or a number above 0 such as 0.005"),
                    )?,
                )),
            };
            if !values.contains(&value) {
                values.push(value);
            }
        }
        if values.is_empty() {
            return Err(format!("`{text}`: no values to compare"));
        }
        Ok(Vary { axis, values })
    }
}

/// One configuration's measurements.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The method (the axis value).
    pub method: String,
    /// The sampler the configuration used (the method itself when the sampler is varied).
    pub sampler: String,
    /// Samples per pixel.
    pub spp: u32,
    /// Timed renders.
    pub runs: u32,
    /// Median render time, seconds.
    pub time_s: f64,
    /// Fastest and slowest of the runs, seconds.
    pub time_min_s: f64,
    /// See `time_min_s`.
    pub time_max_s: f64,
    /// Rays traced by one render.
    pub rays: u64,
    /// Samples per pixel taken, on average: `spp` for uniform sampling, fewer where
    /// adaptive sampling stopped pixels early.
    pub samples: f64,
    /// Root mean square error against the reference, over every pixel and channel.
    pub rmse: f64,
    /// Relative mean squared error: the mean of `(x − r)² / (r² + 0.01)`.
    pub rel_mse: f64,
    /// RMSE inside each region found from the reference (`None` where the region is empty).
    pub region_rmse: Vec<(String, Option<f64>)>,
    /// `1 / (MSE × time)`: higher is better.
    pub efficiency: f64,
    /// Whether no other configuration is both faster and more accurate.
    pub pareto: bool,
}

/// A reference image and what it was made from.
#[derive(Debug, Clone)]
pub struct Reference {
    /// The image.
    pub image: Image,
    /// Its samples per pixel.
    pub spp: u32,
    /// Its sampler.
    pub sampler: Sampler,
}

/// What goes wrong in a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// An image could not be allocated.
    #[error(transparent)]
    Image(#[from] ImageError),
    /// A configuration the scene cannot render as asked.
    #[error("{method}: {why}")]
    Configuration {
        /// The method.
        method: String,
        /// What is wrong.
        why: String,
    },
    /// The reference does not have the study's size.
    #[error("the reference is {0}x{1}, the study renders {2}x{3}")]
    ReferenceSize(u32, u32, u32, u32),
}

/// A content key for the reference of `scene` at `spp`: the same scene, size and settings
/// give the same key (for caching it).
#[must_use]
pub fn reference_key(scene: &Scene, spp: u32, sampler: Sampler) -> u64 {
    let text = format!("{:?}|{spp}|{}", scene, sampler.name());
    // FNV-1a over the scene's full description.
    text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The reference's samples per pixel when none is given: 16 times the largest measured
/// count (its error is then a quarter of the smallest measured one for plain Monte Carlo,
/// far less for stratified), at least 1024, at most the sample limit. `rayscope study` and
/// the app's Study panel both use it.
#[must_use]
pub fn default_reference_spp(spp: &[u32]) -> u32 {
    let max = spp.iter().copied().max().unwrap_or(1);
    max.saturating_mul(16).clamp(1024, crate::limits::MAX_SAMPLES)
}

/// Renders the reference: `spp` stratified samples per pixel, every pixel all of them
/// (its error falls fastest of
/// the unbiased samplers on every kind of pixel, and it is not one of the point sets whose
/// own structure the study would then favour at equal counts).
pub fn render_reference(
    scene: &Scene,
    spp: u32,
    row_done: &(dyn Fn() + Sync),
) -> Result<Reference, StudyError> {
    let sampler = Sampler::Stratified;
    let mut s = scene.clone();
    s.settings.samples_per_pixel = spp;
    s.settings.sampler = Some(sampler);
    s.settings.tolerance = None;
    let image = try_render_with(&s, || NoObserver, row_done)?.image;
    Ok(Reference { image, spp, sampler })
}

/// A configuration's render, kept for its error image.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The numbers.
    pub row: Row,
    /// The last render.
    pub image: Image,
}

/// `scene` as configuration `value` at `spp` samples measures it, or why that cannot be
/// run (checked for every configuration before a study renders anything).
pub fn configured(scene: &Scene, value: Value, spp: u32) -> Result<Scene, StudyError> {
    let mut s = value
        .apply(scene.clone())
        .map_err(|e| StudyError::Configuration { method: value.label(), why: e.to_string() })?;
    s.settings.samples_per_pixel = spp;
    if let Some(why) = s.settings.adaptive_conflict() {
        // The regular sampler is the scene's (a study varies the tolerance, not both).
        let why = if scene.settings.sampler == Some(crate::sampling::Sampler::Regular) {
            format!("{why}; the scene's settings.sampler is \"regular\"")
        } else {
            why
        };
        return Err(StudyError::Configuration { method: value.label(), why });
    }
    Ok(s)
}

/// Renders `value` at `spp` `runs` times and compares it with `reference` over `regions`.
pub fn measure(
    scene: &Scene,
    value: Value,
    spp: u32,
    runs: u32,
    reference: &Reference,
    regions: &Regions,
    row_done: &(dyn Fn() + Sync),
) -> Result<Measured, StudyError> {
    let s = configured(scene, value, spp)?;
    let (w, h) = (s.camera.width, s.camera.height);
    if (reference.image.width, reference.image.height) != (w, h) {
        return Err(StudyError::ReferenceSize(reference.image.width, reference.image.height, w, h));
    }
    let timed = || -> Result<_, StudyError> {
        let start = Instant::now();
        let r = try_render_with(&s, || NoObserver, row_done)?;
        Ok((r, start.elapsed().as_secs_f64()))
    };
    let (mut rendered, first) = timed()?;
    let mut times = vec![first];
    for _ in 1..runs.max(1) {
        let (r, t) = timed()?;
        times.push(t);
        rendered = r;
    }
    times.sort_by(f64::total_cmp);
    let time_s = times[times.len() / 2];
    let mse = metrics::mse(&rendered.image, &reference.image, None);
    let region_rmse = regions
        .named()
        .map(|(name, mask)| (name.to_string(), metrics::rmse_in(&rendered.image, &reference.image, mask)))
        .collect();
    let row = Row {
        method: value.label(),
        sampler: s.settings.sampler().name().to_string(),
        spp,
        runs: runs.max(1),
        time_s,
        time_min_s: times[0],
        time_max_s: times[times.len() - 1],
        rays: rendered.stats.total(),
        samples: rendered.samples as f64 / (f64::from(w) * f64::from(h)).max(1.0),
        rmse: mse.sqrt(),
        rel_mse: metrics::rel_mse(&rendered.image, &reference.image),
        region_rmse,
        efficiency: if mse > 0.0 && time_s > 0.0 { 1.0 / (mse * time_s) } else { f64::INFINITY },
        pareto: false,
    };
    Ok(Measured { row, image: rendered.image })
}

/// Marks the rows on the Pareto front (no other row is at least as fast and at least as
/// accurate, and better in one).
pub fn mark_pareto(rows: &mut [Row]) {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.time_s, r.rmse)).collect();
    for (i, r) in rows.iter_mut().enumerate() {
        let (t, e) = points[i];
        r.pareto = !points
            .iter()
            .enumerate()
            .any(|(j, &(tj, ej))| j != i && tj <= t && ej <= e && (tj < t || ej < e));
    }
}
