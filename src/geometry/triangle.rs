//! Triangles.
//!
//! ```json
//! { "type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "red" }
//! ```

use super::ray::{Ray, SurfacePoint, gamma};
use glam::DVec3;

/// A triangle; its front face is the side of `(v1 − v0) × (v2 − v0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// The three corners, counter-clockwise seen from the front.
    pub vertices: [DVec3; 3],
}

impl Triangle {
    /// Unit normal of the front face, or `None` for a degenerate (zero-area) triangle.
    #[must_use]
    pub fn normal(&self) -> Option<DVec3> {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a).try_normalize()
    }

    /// Möller–Trumbore. Hits exactly on an edge or a corner count; degenerate triangles
    /// and rays in the triangle's plane never hit.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        let [v0, v1, v2] = self.vertices;
        let e1 = v1 - v0;
        let e2 = v2 - v0;
        let p = ray.direction.cross(e2);
        let det = e1.dot(p);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - v0;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = ray.direction.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 || v.is_nan() {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t > 0.0 && t < ray.t_max).then_some(t)
    }

    /// The hit point at `t`, projected back onto the triangle's plane.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let normal = self.normal().unwrap_or(DVec3::Y);
        let raw = ray.at(t);
        let v0 = self.vertices[0];
        let point = raw - normal * (raw - v0).dot(normal);
        let scale = self.vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f64::max)
            + point.abs().max_element();
        SurfacePoint { point, normal, error: gamma(12) * scale }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Triangle {
        Triangle { vertices: [DVec3::ZERO, DVec3::X, DVec3::Y] }
    }

    #[test]
    fn ray_through_the_inside_hits() {
        let t = tri().intersect(&Ray::new(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z)).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ray_outside_misses() {
        assert_eq!(tri().intersect(&Ray::new(DVec3::new(0.8, 0.8, 1.0), -DVec3::Z)), None);
    }

    #[test]
    fn hits_exactly_on_an_edge_and_a_corner_count() {
        assert!(tri().intersect(&Ray::new(DVec3::new(0.5, 0.0, 1.0), -DVec3::Z)).is_some());
        assert!(tri().intersect(&Ray::new(DVec3::new(0.5, 0.5, 1.0), -DVec3::Z)).is_some());
        assert!(tri().intersect(&Ray::new(DVec3::new(0.0, 0.0, 1.0), -DVec3::Z)).is_some());
    }

    #[test]
    fn degenerate_triangle_is_never_hit_and_gives_no_nan() {
        let line = Triangle { vertices: [DVec3::ZERO, DVec3::X, DVec3::X * 2.0] };
        assert_eq!(line.normal(), None);
        assert_eq!(line.intersect(&Ray::new(DVec3::new(0.5, 0.0, 1.0), -DVec3::Z)), None);
        let point = Triangle { vertices: [DVec3::ONE; 3] };
        assert_eq!(point.intersect(&Ray::new(DVec3::new(1.0, 1.0, 2.0), -DVec3::Z)), None);
    }

    #[test]
    fn ray_in_the_triangle_plane_misses() {
        assert_eq!(tri().intersect(&Ray::new(DVec3::new(-1.0, 0.2, 0.0), DVec3::X)), None);
    }

    #[test]
    fn back_face_is_hit() {
        assert!(tri().intersect(&Ray::new(DVec3::new(0.2, 0.2, -1.0), DVec3::Z)).is_some());
    }
}
