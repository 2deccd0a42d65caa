//! Adaptive sampling: a pixel takes more samples only while its estimated error is above the
//! scene's tolerance.
//!
//! A pixel takes its samples in batches: first
//! [`Adaptive::min_samples`], then as many again, then the total doubles with each batch,
//! up to the scene's `samples_per_pixel` ([`batch_sizes`]). After each batch the standard
//! error of the pixel's mean, `s / √n` with `s` the samples' standard deviation, is
//! estimated for each channel; once the largest is at most [`Adaptive::tolerance`] the pixel
//! stops ([`SampleStop::Converged`]). Otherwise it goes on to the sample limit
//! ([`SampleStop::SampleLimit`]), or until its ray budget runs out
//! ([`SampleStop::RayBudget`]). Flat regions (a lit wall, the sky) stop after the first
//! batch; edges and penumbrae take the rest.
//!
//! For `sobol` the batches are prefixes of the pixel's one sequence of `samples_per_pixel`
//! points: every power-of-two prefix is a net, so with a power-of-two `min_samples` each
//! stopping point sees the whole pixel, lens and light, and a pixel that takes every sample
//! takes exactly the uniform render's. For `stratified` and `random` each batch is a whole
//! point set of its own size with its own seeds (a prefix of a 16 × 16 stratified grid would
//! be its top rows); each batch's mean is unbiased, but a pixel that takes every sample is
//! less well stratified than one set of that size. Sobol is the sampler to use adaptively.
//!
//! The decision uses nothing but the pixel's own samples, so it is deterministic for any
//! thread count, and a traced pixel takes exactly the samples the render took. The
//! `regular` sampler is refused with a tolerance: it has no randomness, so every batch would
//! repeat the same points and the estimate would shrink without the error doing so.
//!
//! The estimate assumes independent samples, so for stratified and Sobol points it
//! overstates the error: those pixels stop a little later than they need to. A small
//! feature that none of the first batch's samples sees (a thin highlight) is missed; a
//! larger `min_samples` makes that rarer.

use crate::Color;
use serde::Serialize;

/// Samples a pixel takes before its error is first estimated, unless the scene says.
pub const DEFAULT_MIN_SAMPLES: u32 = 16;

/// The adaptive sampling a scene asked for (`settings.tolerance`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Adaptive {
    /// The standard error of a pixel's mean (largest channel, linear colour) below which it
    /// stops taking samples.
    pub tolerance: f64,
    /// Samples taken before the first estimate (at least 2: one sample has no spread).
    pub min_samples: u32,
}

/// The batches a pixel with `limit` samples takes: `min` (at most `limit`), then as many
/// again, then doubling the total, the last cut to reach `limit` exactly. They sum to
/// `limit`; without adaptive sampling there is one batch of `limit`.
pub fn batch_sizes(min: u32, limit: u32) -> impl Iterator<Item = u32> {
    let mut total = 0u32;
    std::iter::from_fn(move || {
        if total >= limit {
            return None;
        }
        let size = if total == 0 { min.clamp(1, limit) } else { total.min(limit - total) };
        total += size;
        Some(size)
    })
}

/// The pixel key of batch `batch`: the pixel's own for the first batch (so one batch of
/// `samples_per_pixel` is exactly the uniform render's samples), mixed with the batch
/// number for the others (pixel indices stay below 2³²).
#[must_use]
pub fn batch_key(pixel: u64, batch: u32) -> u64 {
    pixel ^ (u64::from(batch) << 40)
}

/// Why a pixel stopped taking samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleStop {
    /// Its estimated error fell to the tolerance.
    Converged,
    /// It took every sample the scene allows (always the case without a tolerance).
    SampleLimit,
    /// Its ray budget ran out before the next sample.
    RayBudget,
}

impl SampleStop {
    /// The name the trace output uses.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SampleStop::Converged => "converged",
            SampleStop::SampleLimit => "sample_limit",
            SampleStop::RayBudget => "ray_budget",
        }
    }
}

/// Running mean and variance of a pixel's sample colours, per channel (Welford's update,
/// which does not cancel catastrophically the way `Σx² − n·mean²` does).
#[derive(Debug, Clone, Copy, Default)]
pub struct Estimate {
    n: u32,
    mean: Color,
    m2: Color,
}

impl Estimate {
    /// Adds one sample's colour.
    pub fn push(&mut self, color: Color) {
        self.n += 1;
        let delta = color - self.mean;
        self.mean += delta / f64::from(self.n);
        self.m2 += delta * (color - self.mean);
    }

    /// Samples added.
    #[must_use]
    pub fn count(&self) -> u32 {
        self.n
    }

    /// The estimated standard error of the mean, largest over the channels: infinite with
    /// fewer than two samples.
    #[must_use]
    pub fn std_error(&self) -> f64 {
        if self.n < 2 {
            return f64::INFINITY;
        }
        let n = f64::from(self.n);
        let variance = self.m2 / (n - 1.0);
        (variance.max_element().max(0.0) / n).sqrt()
    }
}

/// How a pixel's samples went: what the trace of an adaptive pixel records.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PixelSampling {
    /// Samples taken.
    pub samples: u32,
    /// The most it could take (`samples_per_pixel`).
    pub limit: u32,
    /// Why it stopped.
    pub stop: SampleStop,
    /// The estimated standard error of its mean when it stopped (`None` with fewer than two
    /// samples).
    pub std_error: Option<f64>,
    /// The tolerance it was held to.
    pub tolerance: f64,
    /// Samples it took before the first estimate.
    pub min_samples: u32,
}

impl PixelSampling {
    /// Why the pixel stopped, in words: `its standard error 0.00412 reached the tolerance
    /// 0.005`.
    #[must_use]
    pub fn why_stopped(&self) -> String {
        let error = self.std_error.map_or("not estimated".to_string(), |e| format!("{e:.5}"));
        match self.stop {
            SampleStop::Converged => {
                format!(
                    "its standard error {error} reached the tolerance {}",
                    crate::limits::fmt_number(self.tolerance)
                )
            }
            SampleStop::SampleLimit => {
                format!(
                    "it reached the sample limit with standard error {error} (tolerance {})",
                    crate::limits::fmt_number(self.tolerance)
                )
            }
            SampleStop::RayBudget => format!("its ray budget ran out (standard error {error})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn why_a_pixel_stopped_prints_its_tolerance_short() {
        let a = PixelSampling {
            samples: 4,
            limit: 64,
            stop: SampleStop::Converged,
            std_error: Some(0.004),
            tolerance: 1e-300,
            min_samples: 4,
        };
        assert_eq!(a.why_stopped(), "its standard error 0.00400 reached the tolerance 1e-300");
    }

    #[test]
    fn the_estimate_is_the_textbook_standard_error_of_the_mean() {
        let values = [0.25, 1.0, 0.5, 0.0, 0.75];
        let mut e = Estimate::default();
        assert_eq!(e.std_error(), f64::INFINITY);
        for v in values {
            e.push(Color::new(v, 2.0 * v, 0.1));
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let s2 = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        // The green channel has twice the spread, so it decides.
        let expected = (4.0 * s2 / n).sqrt();
        assert!((e.std_error() - expected).abs() < 1e-12, "{} vs {expected}", e.std_error());
        assert_eq!(e.count(), 5);
    }

    #[test]
    fn batches_double_the_total_and_end_at_the_limit() {
        let sizes = |min, limit| batch_sizes(min, limit).collect::<Vec<_>>();
        assert_eq!(sizes(8, 256), [8, 8, 16, 32, 64, 128]);
        assert_eq!(sizes(8, 100), [8, 8, 16, 32, 36]);
        assert_eq!(sizes(8, 5), [5]);
        assert_eq!(sizes(8, 8), [8]);
        assert_eq!(sizes(2, 3), [2, 1]);
        for (min, limit) in [(2, 1000), (8, 16384), (16, 17)] {
            assert_eq!(batch_sizes(min, limit).sum::<u32>(), limit);
        }
        assert_eq!(batch_key(77, 0), 77);
        assert_ne!(batch_key(77, 1), batch_key(77, 2));
    }

    #[test]
    fn equal_samples_have_no_error_even_when_large() {
        let mut e = Estimate::default();
        for _ in 0..100 {
            e.push(Color::splat(1e8 + 0.1));
        }
        assert_eq!(e.std_error(), 0.0);
    }
}
