//! The chart's geometry, without egui: where each configuration sits on log–log axes
//! (egui_plot has no log axis, so the chart plots `log10(time)` against `log10(RMSE)` and
//! labels its ticks with the real values), which point a click picks, each method's fitted
//! line, the Pareto front and the tick marks.

use crate::study::Row;
use crate::study::fit::Fit;

/// A row's point on the chart: `[log10(time in s), log10(RMSE)]`, or `None` if either is
/// zero or not finite (the log of zero has no place on the chart, as in [`crate::study::fit`]).
#[must_use]
pub fn point(row: &Row) -> Option<[f64; 2]> {
    let ok = |v: f64| v > 0.0 && v.is_finite();
    (ok(row.time_s) && ok(row.rmse)).then(|| [row.time_s.log10(), row.rmse.log10()])
}

/// The index of the point nearest to `at` no farther than `max_distance` (all in the same
/// units, on screen: points), or `None`. Points that are `None` or not finite are skipped;
/// of two at the same distance the first wins.
#[must_use]
pub fn nearest(points: &[Option<[f64; 2]>], at: [f64; 2], max_distance: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in points.iter().enumerate() {
        let Some([x, y]) = *p else { continue };
        let d = (x - at[0]).hypot(y - at[1]);
        if d.is_finite() && d <= max_distance && best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

/// The chart points of `method`'s rows, in the order of their sample counts.
#[must_use]
pub fn series(rows: &[Row], method: &str) -> Vec<[f64; 2]> {
    let mut mine: Vec<&Row> = rows.iter().filter(|r| r.method == method).collect();
    mine.sort_by_key(|r| r.spp);
    mine.into_iter().filter_map(point).collect()
}

/// The fitted line of `fit` across its method's points on the chart: its slope against
/// time through the points' centroid (where a least-squares line passes), from the fastest
/// point to the slowest. `None` without a slope.
#[must_use]
pub fn fit_line(rows: &[Row], fit: &Fit) -> Option<[[f64; 2]; 2]> {
    let slope = fit.slope_time?;
    let points = series(rows, &fit.method);
    let n = points.len() as f64;
    let (mx, my) =
        (points.iter().map(|p| p[0]).sum::<f64>() / n, points.iter().map(|p| p[1]).sum::<f64>() / n);
    let lo = points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let at = |x: f64| [x, my + slope * (x - mx)];
    (lo < hi).then(|| [at(lo), at(hi)])
}

/// A method's legend entry: its name and its fitted log–log slopes, against time (the
/// chart's) and against samples per pixel (−0.5 is plain Monte Carlo).
#[must_use]
pub fn legend(fit: &Fit) -> String {
    let slope = |s: Option<f64>, e: Option<f64>| match (s, e) {
        (Some(s), Some(e)) => format!("{s:.2} ± {e:.2}"),
        (Some(s), None) => format!("{s:.2}"),
        _ => "–".into(),
    };
    format!(
        "{}: {} vs time, {} vs spp",
        fit.method,
        slope(fit.slope_time, fit.slope_time_error),
        slope(fit.slope_spp, fit.slope_spp_error)
    )
}

/// The Pareto front's points, fastest first (a line through them bounds what is possible).
#[must_use]
pub fn pareto_front(rows: &[Row]) -> Vec<[f64; 2]> {
    let mut front: Vec<[f64; 2]> = rows.iter().filter(|r| r.pareto).filter_map(point).collect();
    front.sort_by(|a, b| a[0].total_cmp(&b[0]));
    front
}

/// A tick of a log axis: its position (`log10` of the value) and the distance to the next
/// tick of its kind, which decides how strongly its grid line is drawn and whether its
/// label fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// `log10` of the value.
    pub at: f64,
    /// The spacing of ticks of this kind, in the same units.
    pub step: f64,
}

/// Ticks of a log axis showing `log10` values from `min` to `max`: every 1, 2, … 9 × 10ⁿ
/// (the decades strongest, 2 and 5 next); on a span too short to hold three of them, ticks
/// evenly spaced in the log; on a very long span, every few decades.
#[must_use]
pub fn log_ticks(min: f64, max: f64) -> Vec<Tick> {
    if !(min.is_finite() && max.is_finite()) || max <= min {
        return Vec::new();
    }
    let span = max - min;
    if span > 24.0 {
        let step = (span / 8.0).ceil();
        let first = (min / step).ceil() as i64;
        let last = (max / step).floor() as i64;
        return (first..=last).map(|k| Tick { at: k as f64 * step, step }).collect();
    }
    let mut ticks = Vec::new();
    for decade in (min.floor() as i64)..=(max.ceil() as i64) {
        for k in 1..=9u32 {
            let at = decade as f64 + f64::from(k).log10();
            let step = match k {
                1 => 1.0,
                2 | 5 => 0.3,
                _ => 0.05,
            };
            if (min..=max).contains(&at) {
                ticks.push(Tick { at, step });
            }
        }
    }
    if ticks.len() >= 3 {
        return ticks;
    }
    let step = 10f64.powf((span / 4.0).log10().floor());
    let first = (min / step).ceil() as i64;
    let last = (max / step).floor() as i64;
    (first..=last).map(|k| Tick { at: k as f64 * step, step }).collect()
}

/// `v` with three significant digits at most, without trailing zeros: `0.0123`, `250`,
/// `2e-7`.
#[must_use]
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-4..5).contains(&e) {
        let decimals = (2 - e).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

/// A duration in seconds with a unit that keeps it readable: `850 µs`, `12 ms`, `1.5 s`.
#[must_use]
pub fn seconds(s: f64) -> String {
    let a = s.abs();
    if a >= 1.0 || a == 0.0 {
        format!("{} s", number(s))
    } else if a >= 1e-3 {
        format!("{} ms", number(s * 1e3))
    } else if a >= 1e-6 {
        format!("{} µs", number(s * 1e6))
    } else {
        format!("{} ns", number(s * 1e9))
    }
}
