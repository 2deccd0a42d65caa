//! The pinhole camera.
//!
//! ```json
//! "camera": { "position": [0, 1, 5], "look_at": [0, 1, 0], "up": [0, 1, 0],
//!             "fov": 45, "width": 640, "height": 480 }
//! ```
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
        Some(Camera { position, forward, right, up, fov_degrees, width, height })
    }

    /// The same camera with another image size (the field of view stays vertical).
    #[must_use]
    pub fn with_size(mut self, width: u32, height: u32) -> Camera {
        self.width = width;
        self.height = height;
        self
    }

    /// The primary ray through the image point `(px, py)`, in pixel units from the top-left
    /// corner (`(x + 0.5, y + 0.5)` is the centre of pixel `(x, y)`).
    #[must_use]
    pub fn ray(&self, px: f64, py: f64) -> Ray {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let half_height = (self.fov_degrees.to_radians() * 0.5).tan();
        let half_width = half_height * w / h;
        // Map to [-1, 1]; for the centre of a 1×1 image both are exactly 0.
        let sx = (2.0 * px / w - 1.0) * half_width;
        let sy = (1.0 - 2.0 * py / h) * half_height;
        if sx == 0.0 && sy == 0.0 {
            // Exactly the view direction (renormalising could change its last bit).
            return Ray::new(self.position, self.forward);
        }
        let d = self.forward + sx * self.right + sy * self.up;
        Ray::new(self.position, d.normalize_or(self.forward))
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
        let half_height = (self.fov_degrees.to_radians() * 0.5).tan();
        let half_width = half_height * w / h;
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
    fn projection_inverts_the_primary_ray() {
        let cam = Camera::look_at(DVec3::new(0.0, 1.0, 5.0), DVec3::ZERO, DVec3::Y, 40.0, 64, 48).unwrap();
        let r = cam.ray(10.5, 20.5);
        let (px, py) = cam.project(r.at(3.0)).unwrap();
        assert!((px - 10.5).abs() < 1e-9 && (py - 20.5).abs() < 1e-9);
    }
}
