//! Axis-aligned boxes.
//!
//! ```json
//! { "type": "box", "min": [-1, 0, -1], "max": [1, 2, 1], "material": "wood" }
//! ```

use super::ray::{Ray, SurfacePoint, gamma};
use glam::DVec3;

/// The box `min ≤ p ≤ max` (component-wise), solid: rays from inside hit its walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AaBox {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner, strictly greater than `min` on every axis.
    pub max: DVec3,
}

impl AaBox {
    /// The slab method. An axis the ray runs parallel to is handled explicitly, so a ray
    /// lying exactly in a face's plane never yields `0 · ∞ = NaN`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        let (t_enter, t_exit) = self.slabs(ray)?;
        if t_enter > 0.0 && t_enter < ray.t_max {
            Some(t_enter)
        } else if t_exit > 0.0 && t_exit < ray.t_max && t_enter <= 0.0 {
            Some(t_exit) // the ray starts inside
        } else {
            None
        }
    }

    /// The parameter interval in which the ray's line is inside the box.
    fn slabs(&self, ray: &Ray) -> Option<(f64, f64)> {
        let mut t_enter = f64::NEG_INFINITY;
        let mut t_exit = f64::INFINITY;
        for axis in 0..3 {
            let o = ray.origin[axis];
            let d = ray.direction[axis];
            if d == 0.0 {
                if o < self.min[axis] || o > self.max[axis] {
                    return None;
                }
                continue;
            }
            let (mut t0, mut t1) = ((self.min[axis] - o) / d, (self.max[axis] - o) / d);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            t_enter = t_enter.max(t0);
            t_exit = t_exit.min(t1);
        }
        (t_enter <= t_exit && t_exit.is_finite()).then_some((t_enter, t_exit))
    }

    /// The hit point at `t`, snapped onto the face it lies on, with that face's normal.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let mut point = ray.at(t);
        // The face is the one the point is nearest to, relative to the box's size.
        let size = (self.max - self.min).max(DVec3::splat(f64::MIN_POSITIVE));
        let mut best = (f64::INFINITY, 0usize, false);
        for axis in 0..3 {
            let to_min = (point[axis] - self.min[axis]).abs() / size[axis];
            let to_max = (point[axis] - self.max[axis]).abs() / size[axis];
            if to_min < best.0 {
                best = (to_min, axis, false);
            }
            if to_max < best.0 {
                best = (to_max, axis, true);
            }
        }
        let (_, axis, upper) = best;
        let mut normal = DVec3::ZERO;
        normal[axis] = if upper { 1.0 } else { -1.0 };
        point[axis] = if upper { self.max[axis] } else { self.min[axis] };
        point = point.clamp(self.min, self.max);
        let scale = point.abs().max_element() + self.min.abs().max(self.max.abs()).max_element();
        SurfacePoint { point, normal, error: gamma(6) * scale }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> AaBox {
        AaBox { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) }
    }

    #[test]
    fn ray_hits_the_near_face_with_its_normal() {
        let r = Ray::new(DVec3::new(0.2, 0.3, 5.0), -DVec3::Z);
        let t = cube().intersect(&r).unwrap();
        assert!((t - 4.0).abs() < 1e-12);
        assert_eq!(cube().surface(&r, t).normal, DVec3::Z);
    }

    #[test]
    fn ray_from_inside_hits_the_far_wall() {
        let r = Ray::new(DVec3::ZERO, DVec3::X);
        let t = cube().intersect(&r).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
        assert_eq!(cube().surface(&r, t).normal, DVec3::X);
    }

    #[test]
    fn ray_beside_or_behind_misses() {
        assert_eq!(cube().intersect(&Ray::new(DVec3::new(2.0, 0.0, 5.0), -DVec3::Z)), None);
        assert_eq!(cube().intersect(&Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::Z)), None);
    }

    #[test]
    fn ray_in_a_face_plane_gives_no_nan() {
        let r = Ray::new(DVec3::new(-5.0, 1.0, 0.0), DVec3::X);
        if let Some(t) = cube().intersect(&r) {
            assert!(t.is_finite());
            assert!(cube().surface(&r, t).normal.is_finite());
        }
    }
}
