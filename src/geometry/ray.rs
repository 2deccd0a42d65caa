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

/// Spawns a shadow ray from `surface` towards `target` (a light), with `t_max` set to the
/// distance to the target, so that objects beyond the light do not block it.
#[inline]
#[must_use]
pub fn spawn_ray_to(surface: &SurfacePoint, target: DVec3) -> Ray {
    let origin = offset_origin(surface, target - surface.point);
    let to_target = target - origin;
    let distance = to_target.length();
    if distance > 0.0 && distance.is_finite() {
        Ray { origin, direction: to_target / distance, t_max: distance, time: 0.0 }
    } else {
        // The light sits on the surface point itself: nothing can lie between them.
        Ray { origin, direction: surface.normal, t_max: 0.0, time: 0.0 }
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
        assert!((r.t_max - 4.0).abs() < 1e-9);
        assert!((r.direction - DVec3::Y).length() < 1e-12);
    }
}
