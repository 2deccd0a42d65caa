//! Framing: from plane coordinates to pixels, keeping world units square.

use glam::DVec2;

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
    #[must_use]
    pub fn fit(points: &[DVec2], area: (f64, f64, f64, f64)) -> Frame {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in points.iter().filter(|p| p.is_finite()) {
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
    /// `pan` output pixels.
    #[must_use]
    pub fn zoomed(self, zoom: f64, pan: DVec2) -> Frame {
        if !(zoom > 0.0 && zoom.is_finite()) || (zoom == 1.0 && pan == DVec2::ZERO) {
            return self;
        }
        let scale = self.scale * zoom;
        let centre = (self.min + self.max) * 0.5 + DVec2::new(-pan.x, pan.y) / scale;
        let half = DVec2::new(self.area.2, self.area.3) / scale * 0.5;
        Frame { min: centre - half, max: centre + half, scale, area: self.area }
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
}
