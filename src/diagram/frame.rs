//! Framing: from plane coordinates to pixels, keeping world units square.

use glam::DVec2;

/// Points farther than this from the plane origin are left out of the framing: their
/// extent would overflow, and a view that wide would show nothing anyway.
const MAX_FRAMED: f64 = 1e100;

/// A uniform scale and offset from plane coordinates to pixels (y up in the world, down in
/// the image).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// World point at the left/bottom of the view.
    pub min: DVec2,
    /// World point at the right/top.
    pub max: DVec2,
    /// Pixels per world unit.
    pub scale: f64,
    /// Pixel rectangle of the view: left, top, width, height.
    pub area: (f64, f64, f64, f64),
}

impl Frame {
    /// Fits the bounds of `points` (plus a margin) into `area`, with equal scales on both axes.
    /// Points that are not finite, or absurdly far away, are ignored; an area less than a
    /// pixel wide or high counts as one pixel, so the scale is always finite and positive.
    #[must_use]
    pub fn fit(points: &[DVec2], area: (f64, f64, f64, f64)) -> Frame {
        let area = (area.0, area.1, area.2.max(1.0), area.3.max(1.0));
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in points.iter().filter(|p| p.is_finite() && p.abs().max_element() <= MAX_FRAMED) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if !lo.is_finite() {
            (lo, hi) = (DVec2::splat(-1.0), DVec2::splat(1.0));
        }
        let size = (hi - lo).max(DVec2::splat(1e-9));
        let margin = size.max_element() * 0.08;
        lo -= DVec2::splat(margin);
        hi += DVec2::splat(margin);
        let size = hi - lo;
        let scale = (area.2 / size.x).min(area.3 / size.y);
        // Centre the content in the area.
        let centre = (lo + hi) * 0.5;
        let half = DVec2::new(area.2, area.3) / scale * 0.5;
        Frame { min: centre - half, max: centre + half, scale, area }
    }

    /// The same frame magnified `zoom` times about the centre of the view and shifted by
    /// `pan` output pixels; unchanged if that would not give a finite view.
    #[must_use]
    pub fn zoomed(self, zoom: f64, pan: DVec2) -> Frame {
        if !(zoom > 0.0 && zoom.is_finite()) || (zoom == 1.0 && pan == DVec2::ZERO) {
            return self;
        }
        let scale = self.scale * zoom;
        let centre = (self.min + self.max) * 0.5 + DVec2::new(-pan.x, pan.y) / scale;
        let half = DVec2::new(self.area.2, self.area.3) / scale * 0.5;
        let frame = Frame { min: centre - half, max: centre + half, scale, area: self.area };
        let finite = scale.is_finite() && scale > 0.0 && frame.min.is_finite() && frame.max.is_finite();
        if finite && frame.min.cmplt(frame.max).all() { frame } else { self }
    }

    /// Pixel position of a plane point.
    #[must_use]
    pub fn pixel_of(&self, p: DVec2) -> DVec2 {
        DVec2::new(
            self.area.0 + (p.x - self.min.x) * self.scale,
            self.area.1 + (self.max.y - p.y) * self.scale,
        )
    }

    /// Where the ray `p + t·d` (t ≥ 0) leaves the view, in plane coordinates.
    #[must_use]
    pub fn exit(&self, p: DVec2, d: DVec2) -> Option<DVec2> {
        let mut t_exit = f64::INFINITY;
        for axis in 0..2 {
            if d[axis] > 0.0 {
                t_exit = t_exit.min((self.max[axis] - p[axis]) / d[axis]);
            } else if d[axis] < 0.0 {
                t_exit = t_exit.min((self.min[axis] - p[axis]) / d[axis]);
            }
        }
        (t_exit.is_finite() && t_exit > 0.0).then(|| p + d * t_exit)
    }

    /// Where the infinite line through `p` along `d` crosses the view, in plane coordinates
    /// (the ends along `d` first), or `None` if it misses the view. For a `p` inside the view
    /// the ends are exactly [`Frame::exit`] along `d` and along `−d`.
    #[must_use]
    pub fn chord(&self, p: DVec2, d: DVec2) -> Option<(DVec2, DVec2)> {
        if !(p.is_finite() && d.is_finite()) || d == DVec2::ZERO {
            return None;
        }
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for axis in 0..2 {
            if d[axis] == 0.0 {
                if p[axis] < self.min[axis] || p[axis] > self.max[axis] {
                    return None;
                }
                continue;
            }
            let (a, b) = ((self.min[axis] - p[axis]) / d[axis], (self.max[axis] - p[axis]) / d[axis]);
            let (enter, leave) = if d[axis] > 0.0 { (a, b) } else { (b, a) };
            t0 = t0.max(enter);
            t1 = t1.min(leave);
        }
        (t0.is_finite() && t1.is_finite() && t0 < t1).then(|| (p + d * t1, p + d * t0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finite(f: &Frame) -> bool {
        f.min.is_finite() && f.max.is_finite() && f.scale.is_finite() && f.scale > 0.0
    }

    #[test]
    fn huge_and_non_finite_points_still_give_a_finite_view() {
        let area = (0.0, 0.0, 640.0, 400.0);
        let huge = [DVec2::new(-3e7, -3e7), DVec2::new(3e7, 3e7), DVec2::new(1.0, 2.0)];
        let f = Frame::fit(&huge, area);
        assert!(finite(&f), "{f:?}");
        assert!(f.pixel_of(DVec2::new(1.0, 2.0)).is_finite());
        let absurd =
            [DVec2::new(-f64::MAX, 0.0), DVec2::new(f64::MAX, 1.0), DVec2::NAN, DVec2::new(0.0, 1.0)];
        let f = Frame::fit(&absurd, area);
        assert!(finite(&f), "{f:?}");
        assert!(f.pixel_of(DVec2::new(0.0, 1.0)).is_finite());
        // No room at all: still a finite, upright frame.
        let f = Frame::fit(&huge, (0.0, 0.0, 640.0, -50.0));
        assert!(finite(&f), "{f:?}");
    }

    #[test]
    fn a_line_through_the_view_is_cut_at_its_edges_and_one_outside_is_not_drawn() {
        let f = Frame::fit(&[DVec2::ZERO, DVec2::new(10.0, 5.0)], (0.0, 0.0, 640.0, 400.0));
        let (p, d) = (DVec2::new(3.0, 2.0), DVec2::new(0.6, 0.8));
        assert_eq!(f.chord(p, d), Some((f.exit(p, d).unwrap(), f.exit(p, -d).unwrap())));
        // Through a point far outside, across the view.
        let (a, b) = f.chord(DVec2::new(-1e9, 2.0), DVec2::X).unwrap();
        assert_eq!((a.y, b.y), (2.0, 2.0));
        assert!((a.x - f.max.x).abs() < 1e-6 && (b.x - f.min.x).abs() < 1e-6, "{a} {b}");
        assert_eq!(f.chord(DVec2::new(0.0, -1e9), DVec2::X), None);
        assert_eq!(f.chord(DVec2::new(f64::NAN, 0.0), DVec2::X), None);
    }

    #[test]
    fn a_zoom_that_would_overflow_leaves_the_frame_as_it_was() {
        let f = Frame::fit(&[DVec2::ZERO, DVec2::ONE], (0.0, 0.0, 640.0, 400.0));
        let z = f.zoomed(1e308, DVec2::ZERO);
        assert!(finite(&z), "{z:?}");
        let z = f.zoomed(2.0, DVec2::new(1e308, 0.0));
        assert!(finite(&z), "{z:?}");
    }
}
