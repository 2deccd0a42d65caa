//! Rays and the one place that spawns secondary rays.
//!
//! Every secondary ray (shadow, reflected, refracted) starts on a surface. Floating-point
//! hit points are only accurate to within a small error bound, so a ray started exactly at
//! the computed point may re-hit the surface it left ("shadow acne", self-intersection).
//! [`spawn_ray`] and [`spawn_ray_to`] own the fix: they push the origin off the surface
//! along the normal by the hit's error bound, in the direction the new ray travels, and
//! then round away from the surface by one ULP (the method of pbrt-v4's `OffsetRayOrigin`).
//! The error bound scales with the magnitude of the coordinates involved, so the offset
//! works at every scene scale; no caller adds an epsilon of its own.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A ray `p(t) = origin + t · direction` for `t` in `(0, t_max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
    /// Hits at or beyond this parameter are ignored (infinite for most rays; the distance
    /// to the light for shadow rays).
    pub t_max: f64,
    /// The moment in the shutter interval the ray belongs to (moving objects are where they
    /// are at this time); every ray spawned from it inherits it.
    pub time: f64,
}

impl Ray {
    /// A ray from `origin` along the unit vector `direction`, unbounded.
    #[must_use]
    pub fn new(origin: DVec3, direction: DVec3) -> Self {
        Ray { origin, direction, t_max: f64::INFINITY, time: 0.0 }
    }

    /// The same ray at another time.
    #[must_use]
    pub fn at_time(mut self, time: f64) -> Self {
        self.time = time;
        self
    }

    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.direction
    }
}

/// What a secondary ray is for: the closed set of ray kinds in a Whitted tracer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RayKind {
    /// From the eye through a pixel.
    Primary,
    /// From a hit point towards a light, to test visibility.
    Shadow,
    /// Mirror reflection, `R = u − 2(u·N)N`.
    Reflected,
    /// Transmission through a dielectric, by Snell's law.
    Refracted,
}

impl RayKind {
    /// The lower-case name used in JSON and text output.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            RayKind::Primary => "primary",
            RayKind::Shadow => "shadow",
            RayKind::Reflected => "reflected",
            RayKind::Refracted => "refracted",
        }
    }
}

/// `γ(n) = nε / (1 − nε)`: the classic bound on the relative error of `n` floating-point
/// operations (pbrt, section 6.8).
#[must_use]
pub const fn gamma(n: u32) -> f64 {
    let ne = n as f64 * (f64::EPSILON * 0.5);
    ne / (1.0 - ne)
}

/// A point on a surface, with what is needed to leave it safely.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The (refined) hit point.
    pub point: DVec3,
    /// Unit geometric normal (any orientation; only its line matters here).
    pub normal: DVec3,
    /// Absolute bound on the error of `point` along any axis.
    pub error: f64,
}

/// Multiplies the error bound: a margin for the arithmetic of the next intersection test,
/// which must see the offset origin strictly on its side of the surface.
const OFFSET_SAFETY: f64 = 4.0;

/// Moves `p` off its surface to the side that `w` points to, by the error bound, then one
/// ULP further away from the surface on every axis.
#[inline]
#[must_use]
pub fn offset_origin(surface: &SurfacePoint, w: DVec3) -> DVec3 {
    let n = if w.dot(surface.normal) < 0.0 { -surface.normal } else { surface.normal };
    let d = OFFSET_SAFETY * surface.error * n.abs().element_sum().max(1.0);
    let mut po = surface.point + n * d;
    // Step one ULP further on every axis the normal moves along, so that neither rounding
    // of the sum nor a zero error bound can leave the origin on the surface.
    for i in 0..3 {
        if n[i] > 0.0 {
            po[i] = po[i].next_up();
        } else if n[i] < 0.0 {
            po[i] = po[i].next_down();
        }
    }
    po
}

/// Spawns a ray leaving `surface` along the unit vector `direction`.
///
/// This and [`spawn_ray_to`] are the only ways a secondary ray is made.
#[inline]
#[must_use]
pub fn spawn_ray(surface: &SurfacePoint, direction: DVec3) -> Ray {
    Ray::new(offset_origin(surface, direction), direction)
}

/// How much of the way to its light a shadow ray falls short: `t_max` is the distance
/// times `1 − SHADOW_EPSILON`.
///
/// A light that lies on a surface (a lamp on the floor, a light on a sphere) meets the
/// segment to it only at its end, which is not part of the segment. The rounded hit of
/// that surface falls on either side of the rounded distance, a few ULPs away, and on the
/// near side it would block the light: shading points would be lit or not at random. So
/// the segment stops a billionth of its length before the light. The cost is that a
/// blocker closer to a light than that is not seen (pbrt stops `1e-4` short, in `f32`).
pub const SHADOW_EPSILON: f64 = 1e-9;

/// Spawns a shadow ray from `surface` towards `target` (a light), with `t_max` set to the
/// distance to the target less [`SHADOW_EPSILON`] of it, so that neither objects beyond
/// the light nor a surface the light lies on block it.
#[inline]
#[must_use]
pub fn spawn_ray_to(surface: &SurfacePoint, target: DVec3) -> Ray {
    shadow_ray(offset_origin(surface, target - surface.point), target, surface.normal)
}

/// How far the target of a shadow ray made by [`shadow_ray`] is from its origin (its
/// `t_max` before the [`SHADOW_EPSILON`] was taken off), within rounding.
#[inline]
#[must_use]
pub fn target_distance(ray: &Ray) -> f64 {
    ray.t_max / (1.0 - SHADOW_EPSILON)
}

/// The shadow ray from `origin` to `target`, stopping [`SHADOW_EPSILON`] short; along
/// `normal` with `t_max` 0 (no ray at all) when the two points are the same.
#[inline]
#[must_use]
pub fn shadow_ray(origin: DVec3, target: DVec3, normal: DVec3) -> Ray {
    let to_target = target - origin;
    let distance = to_target.length();
    if distance > 0.0 && distance.is_finite() {
        Ray { origin, direction: to_target / distance, t_max: distance * (1.0 - SHADOW_EPSILON), time: 0.0 }
    } else {
        // The light sits on the surface point itself: nothing can lie between them.
        Ray { origin, direction: normal, t_max: 0.0, time: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_origin_to_the_side_of_the_direction() {
        let s = SurfacePoint { point: DVec3::new(1.0, 2.0, 3.0), normal: DVec3::Y, error: 1e-12 };
        assert!(offset_origin(&s, DVec3::new(0.3, 1.0, 0.0)).y > 2.0);
        assert!(offset_origin(&s, DVec3::new(0.3, -1.0, 0.0)).y < 2.0);
    }

    #[test]
    fn offset_is_at_least_one_ulp_even_with_zero_error() {
        let s = SurfacePoint { point: DVec3::new(0.0, 1e6, 0.0), normal: DVec3::Y, error: 0.0 };
        assert!(offset_origin(&s, DVec3::Y).y > 1e6);
    }

    #[test]
    fn shadow_ray_stops_at_the_light() {
        let s = SurfacePoint { point: DVec3::ZERO, normal: DVec3::Y, error: 1e-15 };
        let r = spawn_ray_to(&s, DVec3::new(0.0, 4.0, 0.0));
        assert!(r.t_max < 4.0 && r.t_max > 4.0 - 1e-8, "{}", r.t_max);
        assert!((target_distance(&r) - 4.0).abs() < 1e-14, "{}", target_distance(&r));
        assert!((r.direction - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn a_light_on_a_surface_is_not_blocked_by_it() {
        use crate::geometry::{Plane, Sphere};
        let floor = Plane { point: DVec3::ZERO, normal: DVec3::Y };
        let wall = Plane { point: DVec3::new(0.0, 0.0, -2.0), normal: DVec3::Z };
        let ball = Sphere { center: DVec3::new(1.5, 0.6, 0.5), radius: 0.5 };
        let on_floor = DVec3::new(-1.5, 0.0, 1.0);
        let on_ball = DVec3::new(1.5, 1.1, 0.5);
        let u = |i: u64, d: u32| crate::sampling::SampleRng::new(i, 3).get(d);
        let mut rays = 0;
        for i in 0..20_000 {
            // Points on the wall, above the floor and above the ball's top.
            let p = DVec3::new(u(i, 0) * 8.0 - 4.0, 1.2 + u(i, 1) * 3.0, -2.0);
            let r = ray(&wall, p);
            let s = wall.surface(&r, wall.intersect(&r).expect("aimed at the wall"));
            let to_floor_light = spawn_ray_to(&s, on_floor);
            assert_eq!(floor.intersect(&to_floor_light), None, "{to_floor_light:?}");
            let to_ball_light = spawn_ray_to(&s, on_ball);
            assert_eq!(ball.intersect(&to_ball_light), None, "{to_ball_light:?}");
            rays += 2;
        }
        assert_eq!(rays, 40_000);
    }

    /// A ray from in front of `plane` that hits it at about `p`.
    fn ray(plane: &crate::geometry::Plane, p: DVec3) -> Ray {
        let from = p + plane.normal * 5.0 + DVec3::new(0.3, 0.2, 0.0);
        Ray::new(from, (p - from).normalize())
    }
}
