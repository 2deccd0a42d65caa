//! The pinhole camera.
//!
//! ```json
//! "camera": { "position": [0, 1, 5], "look_at": [0, 1, 0], "up": [0, 1, 0],
//!             "fov": 45, "width": 640, "height": 480 }
//! ```
//!
//! With `aperture` (the lens diameter, default 0) and `focus_distance` (default: the distance
//! to `look_at`) it is a thin-lens camera with depth of field; with `shutter: [t0, t1]` each
//! camera ray gets a time in that interval, for motion blur. Aperture 0 and a zero-length
//! shutter are the pinhole camera, bit for bit.
//!
//! `fov` is the **vertical** field of view in degrees: it spans the image height, and the
//! horizontal extent follows from the aspect ratio `width / height`. Pixel `(0, 0)` is the
//! top-left corner; a pixel's primary ray passes through its centre.

use crate::geometry::Ray;
use glam::DVec3;

/// A pinhole camera with an orthonormal frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The eye.
    pub position: DVec3,
    /// Unit view direction (towards `look_at`).
    pub forward: DVec3,
    /// Unit vector to the right of the image.
    pub right: DVec3,
    /// Unit vector up the image.
    pub up: DVec3,
    /// Vertical field of view in degrees.
    pub fov_degrees: f64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Lens diameter (0: pinhole).
    pub aperture: f64,
    /// Distance along the view direction of the plane in perfect focus.
    pub focus_distance: f64,
    /// Shutter interval `[t0, t1]`.
    pub shutter: [f64; 2],
}

impl Camera {
    /// Builds the frame; `None` if `look_at` equals `position` or `up` is parallel to the
    /// view direction (validated scenes never hit this).
    #[must_use]
    pub fn look_at(
        position: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_degrees: f64,
        width: u32,
        height: u32,
    ) -> Option<Camera> {
        let forward = (look_at - position).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        let focus_distance = (look_at - position).length();
        Some(Camera {
            position,
            forward,
            right,
            up,
            fov_degrees,
            width,
            height,
            aperture: 0.0,
            focus_distance,
            shutter: [0.0; 2],
        })
    }

    /// The same camera with another image size (the field of view stays vertical).
    #[must_use]
    pub fn with_size(mut self, width: u32, height: u32) -> Camera {
        self.width = width;
        self.height = height;
        self
    }

    /// Whether the camera has a lens (depth of field).
    #[must_use]
    pub fn has_lens(&self) -> bool {
        self.aperture > 0.0
    }

    /// Whether the shutter stays open for a while (motion blur).
    #[must_use]
    pub fn has_shutter(&self) -> bool {
        self.shutter[1] > self.shutter[0]
    }

    /// The time for a uniform number `u`: `t0 + u·(t1 − t0)`, or exactly `t0` for an
    /// instantaneous shutter.
    #[must_use]
    pub fn time(&self, u: f64) -> f64 {
        if self.has_shutter() {
            self.shutter[0] + u * (self.shutter[1] - self.shutter[0])
        } else {
            self.shutter[0]
        }
    }

    /// The primary ray through image point `(px, py)` from the lens point `lens` (in the unit
    /// disk; scaled by the aperture radius) at `time`. Without a lens it is [`Camera::ray`].
    #[must_use]
    pub fn ray_through_lens(&self, px: f64, py: f64, lens: Option<[f64; 2]>, time: f64) -> Ray {
        self.ray_through_lens_with(self.half_extent(), px, py, lens, time)
    }

    /// [`Camera::ray_through_lens`] with [`Camera::half_extent`] computed once by the
    /// caller (a renderer asks for many rays; the result is the same bit for bit).
    #[must_use]
    pub fn ray_through_lens_with(
        &self,
        half: [f64; 2],
        px: f64,
        py: f64,
        lens: Option<[f64; 2]>,
        time: f64,
    ) -> Ray {
        let Some([lx, ly]) = lens.filter(|_| self.has_lens()) else {
            return self.ray_with(half, px, py).at_time(time);
        };
        // The pinhole ray meets the plane of focus here; every lens point aims at it. The
        // pinhole direction before normalising, `d`, has a forward component of 1 (the
        // image plane is at distance 1), so the plane at `focus_distance` is met at
        // `d · focus_distance`: no square root, division or dot product per camera ray.
        let d = self.image_point(half, px, py);
        let focus = self.position + d * self.focus_distance;
        let r = self.aperture * 0.5;
        let origin = self.position + self.right * (lx * r) + self.up * (ly * r);
        let direction = (focus - origin).try_normalize().unwrap_or_else(|| d.normalize_or(self.forward));
        Ray::new(origin, direction).at_time(time)
    }

    /// Half the width and half the height of the image plane at distance 1 from the eye:
    /// `tan(fov / 2)` scaled by the aspect ratio, and `tan(fov / 2)`.
    #[must_use]
    pub fn half_extent(&self) -> [f64; 2] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let half_height = (self.fov_degrees.to_radians() * 0.5).tan();
        [half_height * w / h, half_height]
    }

    /// The primary ray through the image point `(px, py)`, in pixel units from the top-left
    /// corner (`(x + 0.5, y + 0.5)` is the centre of pixel `(x, y)`).
    #[must_use]
    pub fn ray(&self, px: f64, py: f64) -> Ray {
        self.ray_with(self.half_extent(), px, py)
    }

    /// [`Camera::ray`] with the [`Camera::half_extent`] given.
    fn ray_with(&self, half: [f64; 2], px: f64, py: f64) -> Ray {
        let d = self.image_point(half, px, py);
        if d == self.forward {
            // Exactly the view direction (renormalising could change its last bit). This is
            // the image centre, or an offset so small (about 1e-13 of the image) that adding
            // it rounds away.
            return Ray::new(self.position, self.forward);
        }
        Ray::new(self.position, d.normalize_or(self.forward))
    }

    /// The point of the image plane at distance 1 in front of the eye that `(px, py)` maps
    /// to, relative to the eye: the pinhole ray's direction before it is normalised.
    #[inline]
    fn image_point(&self, [half_width, half_height]: [f64; 2], px: f64, py: f64) -> DVec3 {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        // Map to [-1, 1]; for the centre of a 1×1 image both are exactly 0.
        let sx = (2.0 * px / w - 1.0) * half_width;
        let sy = (1.0 - 2.0 * py / h) * half_height;
        if sx == 0.0 && sy == 0.0 {
            return self.forward;
        }
        self.forward + sx * self.right + sy * self.up
    }

    /// The pixel whose area the point `p` projects into, if it is in front of the camera
    /// and inside the image.
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<(f64, f64)> {
        let v = p - self.position;
        let z = v.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let [half_width, half_height] = self.half_extent();
        let sx = v.dot(self.right) / z / half_width;
        let sy = v.dot(self.up) / z / half_height;
        let (px, py) = ((sx + 1.0) * 0.5 * w, (1.0 - sy) * 0.5 * h);
        (px >= 0.0 && py >= 0.0 && px <= w && py <= h).then_some((px, py))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_pixel_ray_goes_exactly_along_the_view_direction() {
        let cam =
            Camera::look_at(DVec3::new(1.0, 2.0, 3.0), DVec3::new(-2.0, 0.5, -7.0), DVec3::Y, 60.0, 1, 1)
                .unwrap();
        let r = cam.ray(0.5, 0.5);
        assert_eq!(r.direction, cam.forward);
    }

    #[test]
    fn vertical_fov_spans_the_image_height() {
        let cam = Camera::look_at(DVec3::ZERO, -DVec3::Z, DVec3::Y, 90.0, 200, 100).unwrap();
        let top = cam.ray(100.0, 0.0).direction;
        assert!((top.y.atan2(-top.z).to_degrees() - 45.0).abs() < 1e-9);
        let right = cam.ray(200.0, 50.0).direction;
        assert!((right.x / -right.z - 2.0).abs() < 1e-9, "aspect 2 doubles the width");
    }

    #[test]
    fn degenerate_frames_are_refused() {
        assert!(Camera::look_at(DVec3::ONE, DVec3::ONE, DVec3::Y, 45.0, 4, 4).is_none());
        assert!(Camera::look_at(DVec3::ZERO, DVec3::Y, DVec3::Y, 45.0, 4, 4).is_none());
    }

    #[test]
    fn every_lens_point_sees_the_focus_plane_in_the_same_place() {
        let mut cam =
            Camera::look_at(DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, DVec3::Y, 40.0, 64, 48).unwrap();
        cam.aperture = 0.5;
        cam.focus_distance = 4.0;
        let pinhole = cam.ray(20.5, 30.5);
        let t = cam.focus_distance / pinhole.direction.dot(cam.forward);
        let sharp = pinhole.at(t);
        for lens in [[0.0, 0.0], [1.0, 0.0], [-0.3, 0.9], [0.7, -0.7]] {
            let r = cam.ray_through_lens(20.5, 30.5, Some(lens), 0.0);
            let along = (sharp - r.origin).dot(r.direction);
            assert!((r.at(along) - sharp).length() < 1e-12, "lens point {lens:?}");
        }
        // Off the focus plane the lens points disagree: that is the blur.
        let near = cam.ray_through_lens(20.5, 30.5, Some([1.0, 0.0]), 0.0).at(1.0);
        assert!((near - cam.ray_through_lens(20.5, 30.5, Some([-1.0, 0.0]), 0.0).at(1.0)).length() > 0.1);
    }

    #[test]
    fn no_aperture_and_no_shutter_is_the_pinhole_bit_for_bit() {
        let cam = Camera::look_at(DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, DVec3::Y, 40.0, 64, 48).unwrap();
        assert_eq!(cam.ray_through_lens(3.5, 7.5, Some([0.4, -0.2]), cam.time(0.7)), cam.ray(3.5, 7.5));
    }

    #[test]
    fn projection_inverts_the_primary_ray() {
        let cam = Camera::look_at(DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, DVec3::Y, 40.0, 64, 48).unwrap();
        let r = cam.ray(10.5, 20.5);
        let (px, py) = cam.project(r.at(3.0)).unwrap();
        assert!((px - 10.5).abs() < 1e-9 && (py - 20.5).abs() < 1e-9);
    }
}
