//! How fast each method's error falls: a least-squares line through its points on log–log
//! axes, with the slope's standard error.

use super::Row;
use serde::Serialize;

/// A method's fitted convergence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// The method.
    pub method: String,
    /// Slope of log(RMSE) against log(samples per pixel taken, on average: the `spp` of
    /// uniform sampling): −0.5 for plain Monte Carlo.
    pub slope_spp: Option<f64>,
    /// Its standard error (needs three points or more).
    pub slope_spp_error: Option<f64>,
    /// Slope of log(RMSE) against log(time).
    pub slope_time: Option<f64>,
    /// Its standard error.
    pub slope_time_error: Option<f64>,
    /// The median efficiency `1 / (MSE × time)` over the method's points.
    pub efficiency: f64,
}

/// The least-squares slope of `y` against `x` and its standard error (`None` without two
/// distinct `x`, the error `None` with fewer than three points).
#[must_use]
pub fn slope(points: &[(f64, f64)]) -> (Option<f64>, Option<f64>) {
    let n = points.len() as f64;
    if points.len() < 2 {
        return (None, None);
    }
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 || !sxx.is_finite() {
        return (None, None);
    }
    let b = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    if points.len() < 3 {
        return (Some(b), None);
    }
    let a = my - b * mx;
    let rss: f64 = points.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
    (Some(b), Some((rss / (n - 2.0) / sxx).sqrt()))
}

/// Fits every method of `rows` (points with zero error or time are left out: the log of
/// zero has no place on the chart).
#[must_use]
pub fn fits(rows: &[Row]) -> Vec<Fit> {
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    methods
        .into_iter()
        .map(|m| {
            let mine: Vec<&Row> =
                rows.iter().filter(|r| r.method == m && r.rmse > 0.0 && r.time_s > 0.0).collect();
            let by_spp: Vec<(f64, f64)> = mine.iter().map(|r| (r.samples.ln(), r.rmse.ln())).collect();
            let by_time: Vec<(f64, f64)> = mine.iter().map(|r| (r.time_s.ln(), r.rmse.ln())).collect();
            let (slope_spp, slope_spp_error) = slope(&by_spp);
            let (slope_time, slope_time_error) = slope(&by_time);
            let mut eff: Vec<f64> = rows.iter().filter(|r| r.method == m).map(|r| r.efficiency).collect();
            eff.sort_by(f64::total_cmp);
            let efficiency = eff.get(eff.len() / 2).copied().unwrap_or(0.0);
            Fit {
                method: m.to_string(),
                slope_spp,
                slope_spp_error,
                slope_time,
                slope_time_error,
                efficiency,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_fitted_exactly_and_noise_gives_an_error() {
        let line: Vec<(f64, f64)> = (0..5).map(|i| (f64::from(i), 3.0 - 0.5 * f64::from(i))).collect();
        let (b, e) = slope(&line);
        assert!((b.unwrap() + 0.5).abs() < 1e-12);
        assert!(e.unwrap() < 1e-12);
        let noisy = [(0.0, 0.0), (1.0, 1.2), (2.0, 1.8), (3.0, 3.1)];
        let (b, e) = slope(&noisy);
        // By hand: mean x 1.5, mean y 1.525; Sxy = 4.95, Sxx = 5.
        assert!((b.unwrap() - 0.99).abs() < 1e-12);
        assert!(e.unwrap() > 0.0);
        assert_eq!(slope(&[(1.0, 2.0)]), (None, None));
        assert_eq!(slope(&[(1.0, 2.0), (1.0, 3.0)]), (None, None));
    }
}
