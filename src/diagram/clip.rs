//! Clipping in pixel space, before anything reaches tiny-skia.
//!
//! tiny-skia rasterises in `f32` and fixed point: a circle of radius 10⁹ pixels or a line
//! ending 10⁹ pixels off the canvas loses all precision there and can panic inside it, and a
//! dashed line that long would be cut into millions of dashes. So every path the canvas
//! draws is first clipped here, in `f64`, to a [`ClipRect`] a generous margin larger than the
//! canvas: paths of ordinary drawings lie inside it and are passed on untouched (the same
//! points, so the same pixels), and whatever is handed on lies inside it. Non-finite points
//! are dropped, never passed on.

use glam::DVec2;

/// Most points of the outline that stands for a huge circle.
const MAX_ARC_POINTS: usize = 1 << 14;

/// An axis-aligned rectangle in pixels, the region paths are clipped to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ClipRect {
    /// Top-left corner.
    pub min: DVec2,
    /// Bottom-right corner.
    pub max: DVec2,
}

impl ClipRect {
    /// The canvas `width × height` grown by `margin` pixels on every side.
    #[must_use]
    pub fn around(width: f64, height: f64, margin: f64) -> ClipRect {
        ClipRect { min: DVec2::splat(-margin), max: DVec2::new(width + margin, height + margin) }
    }

    /// Whether `p` is finite and inside (or on the edge of) the rectangle.
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        p.is_finite() && p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The four corners, clockwise in pixel space (y down).
    #[must_use]
    pub fn corners(&self) -> [DVec2; 4] {
        [self.min, DVec2::new(self.max.x, self.min.y), self.max, DVec2::new(self.min.x, self.max.y)]
    }
}

/// The part of the segment `a → b` inside `rect` as parameters `0 ≤ s0 ≤ s1 ≤ 2` along
/// `a + h·s` with `h = (b − a)/2` (Liang–Barsky; the half vector never overflows), or `None`.
fn segment_params(a: DVec2, b: DVec2, rect: &ClipRect) -> Option<(f64, f64, DVec2)> {
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    let h = b * 0.5 - a * 0.5;
    let (mut s0, mut s1) = (0.0, 2.0);
    let bounds = [
        (-h.x, a.x - rect.min.x),
        (h.x, rect.max.x - a.x),
        (-h.y, a.y - rect.min.y),
        (h.y, rect.max.y - a.y),
    ];
    for (p, q) in bounds {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
            continue;
        }
        let s = q / p;
        if p < 0.0 {
            if s > s1 {
                return None;
            }
            s0 = f64::max(s0, s);
        } else {
            if s < s0 {
                return None;
            }
            s1 = f64::min(s1, s);
        }
    }
    Some((s0, s1, h))
}

/// The part of the segment `a → b` inside `rect`, or `None` if there is none or an end is
/// not finite. An end inside the rectangle is returned exactly as given.
#[must_use]
pub(super) fn segment(a: DVec2, b: DVec2, rect: &ClipRect) -> Option<(DVec2, DVec2)> {
    let (s0, s1, h) = segment_params(a, b, rect)?;
    // A cut end lies on the edge: clamping only undoes rounding.
    let cut = |s: f64| (a + h * s).clamp(rect.min, rect.max);
    Some((if s0 == 0.0 { a } else { cut(s0) }, if s1 == 2.0 { b } else { cut(s1) }))
}

/// A visible piece of a clipped polyline.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Run {
    /// Its points, all inside the clip rectangle.
    pub points: Vec<DVec2>,
    /// How far along the original polyline it starts, in pixels (so that dashes keep their
    /// phase); 0 for the first piece of a polyline that starts inside.
    pub offset: f64,
}

/// The pieces of the polyline `pts` inside `rect`. A polyline wholly inside comes back as one
/// run of the same points; a non-finite point breaks the line there.
#[must_use]
pub(super) fn polyline(pts: &[DVec2], rect: &ClipRect) -> Vec<Run> {
    if pts.iter().all(|p| rect.contains(*p)) {
        return if pts.len() < 2 { Vec::new() } else { vec![Run { points: pts.to_vec(), offset: 0.0 }] };
    }
    let mut runs: Vec<Run> = Vec::new();
    let mut open = false; // the last run ends where the next segment starts
    let mut along = 0.0;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if let Some((start, end)) = segment(a, b, rect) {
            match runs.last_mut() {
                Some(run) if open && start == a => run.points.push(end),
                _ => {
                    let offset = along + segment_length(a, start);
                    runs.push(Run { points: vec![start, end], offset });
                }
            }
            open = end == b;
        } else {
            open = false;
        }
        along += segment_length(a, b);
    }
    runs
}

/// Length of `a → b`, or 0 if it is not finite (it then only shifts the dash phase).
fn segment_length(a: DVec2, b: DVec2) -> f64 {
    let h = b * 0.5 - a * 0.5;
    let l = 2.0 * h.x.hypot(h.y);
    if l.is_finite() { l } else { 0.0 }
}

/// The closed polygon `pts` clipped to `rect` (Sutherland–Hodgman), with non-finite points
/// dropped; empty if nothing is left. A polygon wholly inside comes back unchanged.
#[must_use]
pub(super) fn polygon(pts: &[DVec2], rect: &ClipRect) -> Vec<DVec2> {
    if pts.iter().all(|p| rect.contains(*p)) {
        return pts.to_vec();
    }
    let mut out: Vec<DVec2> = pts.iter().copied().filter(|p| p.is_finite()).collect();
    // Each edge of the rectangle: axis, bound, and whether inside is above the bound.
    let edges =
        [(0, rect.min.x, true), (0, rect.max.x, false), (1, rect.min.y, true), (1, rect.max.y, false)];
    for (axis, bound, above) in edges {
        let inside = |p: DVec2| if above { p[axis] >= bound } else { p[axis] <= bound };
        let input = std::mem::take(&mut out);
        let Some(&last) = input.last() else { break };
        let mut prev = last;
        for &cur in &input {
            if inside(cur) != inside(prev) {
                out.push(crossing(prev, cur, axis, bound));
            }
            if inside(cur) {
                out.push(cur);
            }
            prev = cur;
        }
    }
    if out.len() < 3 { Vec::new() } else { out }
}

/// Where the segment `a → b` (on both sides of the line `p[axis] = bound`) crosses it.
fn crossing(a: DVec2, b: DVec2, axis: usize, bound: f64) -> DVec2 {
    let h = b * 0.5 - a * 0.5;
    let s = ((bound - a[axis]) / h[axis]).clamp(0.0, 2.0);
    let mut p = a + h * s;
    p[axis] = bound;
    p
}

/// What of a circle to draw.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Disc {
    /// The whole circle lies inside the rectangle: draw it as it is.
    Whole,
    /// Draw this closed polygon instead: the disc clipped to the rectangle (the rectangle
    /// itself if the disc covers it; empty if they do not meet or the input is not finite).
    Clipped(Vec<DVec2>),
}

/// The disc of radius `r` around `c` against `rect`; where its edge crosses the rectangle
/// the edge is approximated within `tolerance` pixels.
#[must_use]
pub(super) fn circle(c: DVec2, r: f64, rect: &ClipRect, tolerance: f64) -> Disc {
    if !(c.is_finite() && r.is_finite() && r >= 0.0) {
        return Disc::Clipped(Vec::new());
    }
    if rect.contains(c - DVec2::splat(r)) && rect.contains(c + DVec2::splat(r)) {
        return Disc::Whole;
    }
    let distance = |p: DVec2| {
        let h = p * 0.5 - c * 0.5;
        2.0 * h.x.hypot(h.y)
    };
    if distance(c.clamp(rect.min, rect.max)) >= r {
        return Disc::Clipped(Vec::new());
    }
    if rect.corners().iter().all(|p| distance(*p) <= r) {
        return Disc::Clipped(rect.corners().to_vec());
    }
    Disc::Clipped(polygon(&wedge(c, r, rect, tolerance), rect))
}

/// The part of the disc that can meet `rect`: the whole disc (as a polygon) when its centre
/// is inside, else the sector that the rectangle subtends, with the centre as its apex.
fn wedge(c: DVec2, r: f64, rect: &ClipRect, tolerance: f64) -> Vec<DVec2> {
    let inside = rect.contains(c);
    let mid = (rect.min + rect.max) * 0.5;
    let u = (mid - c).try_normalize().unwrap_or(DVec2::X);
    let (lo, hi) = if inside {
        (0.0, std::f64::consts::TAU)
    } else {
        rect.corners()
            .iter()
            .map(|p| u.angle_to(*p - c))
            .fold((0.0f64, 0.0f64), |(lo, hi), a| (lo.min(a), hi.max(a)))
    };
    // The chord of `step` strays at most `tolerance` from the arc: r·(1 − cos(step/2)) =
    // 2r·sin²(step/4), in a form that stays accurate for huge radii.
    let step = 4.0 * (tolerance / (2.0 * r)).sqrt().min(1.0).asin();
    let n = ((hi - lo) / step.max(f64::MIN_POSITIVE)).ceil().clamp(8.0, MAX_ARC_POINTS as f64) as usize;
    let count = if inside { n } else { n + 1 };
    let at = |i: usize| {
        let a = lo + (hi - lo) * i as f64 / n as f64;
        c + (u * a.cos() + u.perp() * a.sin()) * r
    };
    let arc = (0..count).map(at);
    if inside { arc.collect() } else { std::iter::once(c).chain(arc).collect() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> ClipRect {
        ClipRect::around(100.0, 50.0, 10.0)
    }

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn a_segment_inside_is_kept_exactly() {
        let (a, b) = (v(0.1, 0.3), v(99.7, 49.9));
        assert_eq!(segment(a, b, &rect()), Some((a, b)));
    }

    #[test]
    fn a_segment_outside_is_dropped() {
        assert_eq!(segment(v(-50.0, -50.0), v(200.0, -20.0), &rect()), None);
        assert_eq!(segment(v(200.0, 0.0), v(300.0, 40.0), &rect()), None);
        // Passing by a corner.
        assert_eq!(segment(v(-40.0, 10.0), v(10.0, -40.0), &rect()), None);
    }

    #[test]
    fn a_crossing_segment_is_cut_at_the_edges() {
        let (a, b) = segment(v(-1e9, 20.0), v(1e9, 20.0), &rect()).unwrap();
        assert!((a - v(-10.0, 20.0)).length() < 1e-6, "{a}");
        assert!((b - v(110.0, 20.0)).length() < 1e-6, "{b}");
        // One end inside: that end is kept exactly.
        let (a, b) = segment(v(50.0, 25.0), v(50.0, 1e300), &rect()).unwrap();
        assert_eq!(a, v(50.0, 25.0));
        assert!((b - v(50.0, 60.0)).length() < 1e-6, "{b}");
        // Ends at ±f64::MAX do not overflow.
        let (a, b) = segment(v(-f64::MAX, 20.0), v(f64::MAX, 20.0), &rect()).unwrap();
        assert!(rect().contains(a) && rect().contains(b), "{a} {b}");
    }

    #[test]
    fn non_finite_input_is_dropped() {
        assert_eq!(segment(v(f64::NAN, 0.0), v(10.0, 10.0), &rect()), None);
        assert_eq!(segment(v(0.0, 0.0), v(f64::INFINITY, 10.0), &rect()), None);
        let runs =
            polyline(&[v(0.0, 0.0), v(10.0, 10.0), v(f64::NAN, 5.0), v(20.0, 20.0), v(30.0, 20.0)], &rect());
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0].points, vec![v(0.0, 0.0), v(10.0, 10.0)]);
        assert_eq!(runs[1].points, vec![v(20.0, 20.0), v(30.0, 20.0)]);
        let poly = polygon(
            &[v(0.0, 0.0), v(f64::NAN, 1.0), v(40.0, 0.0), v(f64::INFINITY, 1.0), v(0.0, 40.0)],
            &rect(),
        );
        assert_eq!(poly, vec![v(0.0, 0.0), v(40.0, 0.0), v(0.0, 40.0)]);
        assert_eq!(circle(v(f64::NAN, 0.0), 5.0, &rect(), 0.1), Disc::Clipped(Vec::new()));
        assert_eq!(circle(v(0.0, 0.0), f64::INFINITY, &rect(), 0.1), Disc::Clipped(Vec::new()));
    }

    #[test]
    fn a_polyline_inside_is_one_run_of_the_same_points() {
        let pts = [v(1.0, 1.0), v(50.0, 40.0), v(90.0, 2.0)];
        assert_eq!(polyline(&pts, &rect()), vec![Run { points: pts.to_vec(), offset: 0.0 }]);
        assert!(polyline(&pts[..1], &rect()).is_empty());
    }

    #[test]
    fn a_polyline_leaving_and_coming_back_is_two_runs_that_keep_the_dash_phase() {
        let pts = [v(0.0, 20.0), v(200.0, 20.0), v(200.0, 30.0), v(0.0, 30.0)];
        let runs = polyline(&pts, &rect());
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0].points, vec![v(0.0, 20.0), v(110.0, 20.0)]);
        assert_eq!(runs[0].offset, 0.0);
        assert_eq!(runs[1].points, vec![v(110.0, 30.0), v(0.0, 30.0)]);
        // 200 along the first segment, 10 down, 90 back to the edge.
        assert!((runs[1].offset - 300.0).abs() < 1e-9, "{}", runs[1].offset);
    }

    #[test]
    fn a_polygon_is_clipped_to_the_rectangle() {
        let inside = [v(0.0, 0.0), v(40.0, 0.0), v(0.0, 40.0)];
        assert_eq!(polygon(&inside, &rect()), inside.to_vec());
        let big = [v(-1e12, -1e12), v(1e12, -1e12), v(1e12, 1e12), v(-1e12, 1e12)];
        let clipped = polygon(&big, &rect());
        assert_eq!(clipped.len(), 4, "{clipped:?}");
        for corner in rect().corners() {
            assert!(clipped.iter().any(|p| (*p - corner).length() < 1e-6), "{corner} not in {clipped:?}");
        }
        // A triangle with one corner far outside keeps its two inside corners.
        let tri = polygon(&[v(10.0, 10.0), v(20.0, 10.0), v(1e9, 1e9)], &rect());
        assert!(tri.contains(&v(10.0, 10.0)) && tri.contains(&v(20.0, 10.0)), "{tri:?}");
        assert!(tri.iter().all(|p| rect().contains(*p)), "{tri:?}");
        assert!(polygon(&[v(500.0, 500.0), v(600.0, 500.0), v(600.0, 600.0)], &rect()).is_empty());
    }

    #[test]
    fn circles_are_kept_skipped_filled_or_cut() {
        assert_eq!(circle(v(50.0, 25.0), 20.0, &rect(), 0.1), Disc::Whole);
        assert_eq!(circle(v(500.0, 25.0), 100.0, &rect(), 0.1), Disc::Clipped(Vec::new()));
        // The view inside a huge disc: the rectangle itself.
        assert_eq!(circle(v(50.0, 25.0), 3e9, &rect(), 0.1), Disc::Clipped(rect().corners().to_vec()));
        // A huge disc whose edge crosses the view: its edge there is nearly straight.
        let Disc::Clipped(cut) = circle(v(50.0, 25.0 + 1e9), 1e9, &rect(), 0.1) else { panic!() };
        assert!(cut.len() >= 4 && cut.len() < 100, "{}", cut.len());
        assert!(cut.iter().all(|p| rect().contains(*p)), "{cut:?}");
        let edge: Vec<_> = cut.iter().filter(|p| p.y < 40.0).collect();
        assert!(edge.iter().all(|p| (p.y - 25.0).abs() < 0.1), "{edge:?}");
        // A small circle over the edge of the view.
        let Disc::Clipped(cut) = circle(v(0.0, 25.0), 30.0, &rect(), 0.1) else { panic!() };
        assert!(cut.iter().all(|p| rect().contains(*p)) && cut.len() > 8, "{cut:?}");
    }
}
