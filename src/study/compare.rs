//! Adaptive against uniform sampling, at equal error and at equal time.
//!
//! Uniform sampling's measured points (method `uniform`) are joined by straight lines on
//! log–log axes; each adaptive point is then set against that line: how many samples (and
//! how much time) uniform sampling needs for the same RMSE, and what RMSE it reaches in the
//! same time. Outside the uniform points' range there is no answer (`None`), not a guess.

use super::Row;
use serde::Serialize;

/// The method name of uniform sampling in a tolerance study.
pub const UNIFORM: &str = "uniform";

/// One adaptive configuration set against uniform sampling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The adaptive method (`adaptive 0.005`).
    pub method: String,
    /// Its sample limit.
    pub spp: u32,
    /// Samples per pixel it took, on average.
    pub samples: f64,
    /// Its RMSE.
    pub rmse: f64,
    /// Its median time, seconds.
    pub time_s: f64,
    /// Samples per pixel uniform sampling needs for the same RMSE.
    pub uniform_samples_at_equal_error: Option<f64>,
    /// `1 − samples / uniform_samples_at_equal_error`: the share of samples adaptive
    /// sampling saves at equal error (negative if it costs more).
    pub samples_saved_at_equal_error: Option<f64>,
    /// Time uniform sampling needs for the same RMSE, seconds.
    pub uniform_time_at_equal_error: Option<f64>,
    /// RMSE uniform sampling reaches in the same time.
    pub uniform_rmse_at_equal_time: Option<f64>,
}

/// `y` at `x` on the polyline through `points` in log–log space (sorted here by `x`);
/// `None` outside the points' range or with fewer than two.
#[must_use]
pub fn log_interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(a, b)| *a > 0.0 && *b > 0.0 && a.is_finite() && b.is_finite())
        .map(|(a, b)| (a.ln(), b.ln()))
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let x = x.ln();
    p.windows(2).find(|w| w[0].0 <= x && x <= w[1].0).map(|w| {
        let (x0, y0, x1, y1) = (w[0].0, w[0].1, w[1].0, w[1].1);
        let f = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
        (y0 + f * (y1 - y0)).exp()
    })
}

/// Every adaptive row of `rows` set against the `uniform` rows (empty without them).
#[must_use]
pub fn against_uniform(rows: &[Row]) -> Vec<Comparison> {
    let uniform: Vec<&Row> = rows.iter().filter(|r| r.method == UNIFORM).collect();
    if uniform.len() < 2 {
        return Vec::new();
    }
    let samples_by_error: Vec<(f64, f64)> = uniform.iter().map(|r| (r.rmse, r.samples)).collect();
    let time_by_error: Vec<(f64, f64)> = uniform.iter().map(|r| (r.rmse, r.time_s)).collect();
    let error_by_time: Vec<(f64, f64)> = uniform.iter().map(|r| (r.time_s, r.rmse)).collect();
    rows.iter()
        .filter(|r| r.method != UNIFORM)
        .map(|r| {
            let equal = log_interpolate(&samples_by_error, r.rmse);
            Comparison {
                method: r.method.clone(),
                spp: r.spp,
                samples: r.samples,
                rmse: r.rmse,
                time_s: r.time_s,
                uniform_samples_at_equal_error: equal,
                samples_saved_at_equal_error: equal.map(|u| 1.0 - r.samples / u),
                uniform_time_at_equal_error: log_interpolate(&time_by_error, r.rmse),
                uniform_rmse_at_equal_time: log_interpolate(&error_by_time, r.time_s),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_follows_a_power_law_exactly_and_refuses_to_extrapolate() {
        // RMSE = 0.4 / √N: at RMSE 0.05 uniform sampling needs N = 64.
        let points: Vec<(f64, f64)> = [4.0f64, 16.0, 256.0].iter().map(|&n| (0.4 / n.sqrt(), n)).collect();
        let n = log_interpolate(&points, 0.05).unwrap();
        assert!((n - 64.0).abs() < 1e-9, "{n}");
        assert_eq!(log_interpolate(&points, 0.5), None, "above the largest error measured");
        assert_eq!(log_interpolate(&points, 0.01), None, "below the smallest");
        assert_eq!(log_interpolate(&points[..1], 0.2), None);
    }
}
