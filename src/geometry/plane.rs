//! Infinite planes.
//!
//! ```json
//! { "type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor" }
//! ```

use super::ray::{Ray, SurfacePoint, gamma};
use glam::DVec3;

/// The plane through `point` with unit `normal`: `(p − point)·normal = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Any point of the plane.
    pub point: DVec3,
    /// Unit normal; its side is the front face.
    pub normal: DVec3,
}

impl Plane {
    /// `t = (point − o)·n / (d·n)`; rays parallel to the plane miss it.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        let denom = ray.direction.dot(self.normal);
        if denom == 0.0 || !denom.is_finite() {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        (t > 0.0 && t < ray.t_max).then_some(t)
    }

    /// The hit point at `t`, projected back onto the plane.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let raw = ray.at(t);
        let point = raw - self.normal * (raw - self.point).dot(self.normal);
        let scale = point.abs().max_element() + self.point.abs().max_element();
        SurfacePoint { point, normal: self.normal, error: gamma(8) * scale }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLOOR: Plane = Plane { point: DVec3::ZERO, normal: DVec3::Y };

    #[test]
    fn ray_down_hits_the_floor() {
        let t = FLOOR.intersect(&Ray::new(DVec3::new(0.0, 2.0, 0.0), -DVec3::Y)).unwrap();
        assert!((t - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ray_parallel_to_the_plane_misses_without_nan() {
        assert_eq!(FLOOR.intersect(&Ray::new(DVec3::new(0.0, 1.0, 0.0), DVec3::X)), None);
        assert_eq!(FLOOR.intersect(&Ray::new(DVec3::ZERO, DVec3::X)), None);
    }

    #[test]
    fn ray_away_from_the_plane_misses() {
        assert_eq!(FLOOR.intersect(&Ray::new(DVec3::new(0.0, 1.0, 0.0), DVec3::Y)), None);
    }

    #[test]
    fn back_side_is_hit_too() {
        let t = FLOOR.intersect(&Ray::new(DVec3::new(0.0, -3.0, 0.0), DVec3::Y)).unwrap();
        assert!((t - 3.0).abs() < 1e-12);
    }
}
