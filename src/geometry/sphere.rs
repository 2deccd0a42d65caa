//! Spheres.
//!
//! ```json
//! { "type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "glass", "name": "ball" }
//! ```

use super::ray::{Ray, SurfacePoint, gamma};
use glam::DVec3;

/// A sphere with centre `c` and radius `R`: `(p − c)·(p − c) − R² = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: DVec3,
    /// Radius, > 0.
    pub radius: f64,
}

impl Sphere {
    /// The nearest root of the ray–sphere quadratic in `(0, ray.t_max)`.
    ///
    /// Uses the numerically stable form: the discriminant is computed as
    /// `R² − |f − (f·d)d|²` (Ray Tracing Gems, ch. 7), which does not cancel for small
    /// spheres far from the origin, and the two roots as `q/a` and `c/q` with
    /// `q = −(b + sign(b)·√Δ)`, which avoids subtracting nearly equal numbers.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        let f = ray.origin - self.center;
        let d = ray.direction;
        let a = d.length_squared();
        let b = f.dot(d); // half of the usual b
        let c = f.length_squared() - self.radius * self.radius;
        if c > 0.0 && b > 0.0 {
            // The origin is outside and the ray moves away: both roots are negative (their
            // product c/a is positive and their sum −2b/a negative), as the formulas below
            // would find, so this only skips their divisions.
            return None;
        }
        let l = f - (b / a) * d;
        let disc = a * (self.radius * self.radius - l.length_squared());
        if disc < 0.0 || disc.is_nan() {
            return None; // miss (or NaN input)
        }
        let q = -(b + b.signum() * disc.sqrt());
        if q == 0.0 {
            return None; // the origin lies on the sphere and the ray grazes it: no t > 0
        }
        let (t0, t1) = (q / a, c / q);
        let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        [near, far].into_iter().find(|&t| t > 0.0 && t < ray.t_max)
    }

    /// The textbook root, `(−b ± √(b² − 4ac)) / 2a`, for teaching
    /// ([`SphereRoots::Naive`](super::SphereRoots::Naive)): for a small sphere far from the
    /// ray's origin `b²` and `4ac` are nearly equal, their difference loses every digit, and
    /// hits are missed or misplaced.
    #[must_use]
    pub fn intersect_naive(&self, ray: &Ray) -> Option<f64> {
        let oc = ray.origin - self.center;
        let a = ray.direction.dot(ray.direction);
        let b = 2.0 * oc.dot(ray.direction);
        let c = oc.dot(oc) - self.radius * self.radius;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 || disc.is_nan() {
            return None;
        }
        let root = disc.sqrt();
        let (t0, t1) = ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a));
        [t0, t1].into_iter().find(|&t| t > 0.0 && t < ray.t_max)
    }

    /// The hit point at `t`, re-projected onto the sphere, and its outward normal.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let raw = ray.at(t) - self.center;
        let len = raw.length();
        // A hit exactly at the centre cannot happen for radius > 0; guard anyway.
        let normal = if len > 0.0 { raw / len } else { DVec3::Y };
        let point = self.center + normal * self.radius;
        let scale = self.center.abs().max_element() + self.radius + point.abs().max_element();
        SurfacePoint { point, normal, error: gamma(8) * scale }
    }
}

/// A sphere moving in a straight line: at time `t` its centre is `center + t·velocity`
/// (so `center` at time 0 and `center_end` at time 1 in scene files).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingSphere {
    /// The sphere at time 0.
    pub start: Sphere,
    /// Motion of the centre per unit of time.
    pub velocity: DVec3,
}

impl MovingSphere {
    /// The sphere at `time`.
    #[inline]
    #[must_use]
    pub fn at(&self, time: f64) -> Sphere {
        Sphere { center: self.start.center + self.velocity * time, radius: self.start.radius }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Sphere {
        Sphere { center: DVec3::new(0.0, 0.0, -5.0), radius: 1.0 }
    }

    #[test]
    fn ray_through_centre_hits_the_near_side() {
        let t = unit().intersect(&Ray::new(DVec3::ZERO, -DVec3::Z)).unwrap();
        assert!((t - 4.0).abs() < 1e-12);
    }

    #[test]
    fn tangent_ray_touches_once() {
        let r = Ray::new(DVec3::new(1.0, 0.0, 0.0), -DVec3::Z);
        let t = unit().intersect(&r).unwrap();
        assert!((t - 5.0).abs() < 1e-6);
        let p = unit().surface(&r, t);
        assert!(p.normal.is_finite() && (p.normal - DVec3::X).length() < 1e-6);
    }

    #[test]
    fn ray_starting_inside_hits_the_far_side() {
        let r = Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z);
        let t = unit().intersect(&r).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sphere_behind_the_ray_is_missed() {
        assert_eq!(unit().intersect(&Ray::new(DVec3::ZERO, DVec3::Z)), None);
    }

    #[test]
    fn ray_beside_the_sphere_misses() {
        assert_eq!(unit().intersect(&Ray::new(DVec3::new(1.5, 0.0, 0.0), -DVec3::Z)), None);
    }

    #[test]
    fn tiny_sphere_far_away_is_hit_accurately() {
        // Naive b² − 4ac loses every digit here: |f|² = 1e16 against R² = 1e-8.
        let s = Sphere { center: DVec3::new(0.0, 0.0, -1e8), radius: 1e-4 };
        let t = s.intersect(&Ray::new(DVec3::ZERO, -DVec3::Z)).unwrap();
        assert!((t - (1e8 - 1e-4)).abs() < 1e-6, "t = {t}");
        let off = Ray::new(DVec3::new(0.0, 0.99e-4, 0.0), -DVec3::Z);
        assert!(s.intersect(&off).is_some(), "a ray just inside the rim must hit");
    }

    #[test]
    fn t_max_excludes_far_hits() {
        let mut r = Ray::new(DVec3::ZERO, -DVec3::Z);
        r.t_max = 3.0;
        assert_eq!(unit().intersect(&r), None);
    }
}
