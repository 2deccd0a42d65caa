//! The observer the tracer reports to, with no-op defaults.
//!
//! The tracer is generic over [`Observer`]; rendering uses [`NoObserver`], whose empty
//! methods monomorphise away, and the debugger uses the
//! [`Recorder`](crate::raytree::Recorder), which builds a [`RayTree`](crate::RayTree).
//! Calls nest like the recursion: `ray_started` … `ray_finished` brackets each ray, and
//! everything reported in between belongs to the innermost open ray.

use crate::Color;
use crate::geometry::{Ray, RayKind};
use crate::optics::Fresnel;
use crate::sampling::CameraSample;
use serde::Serialize;

/// A hit as reported to the observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HitInfo {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Index of the object hit.
    pub object: usize,
    /// Hit point.
    pub point: glam::DVec3,
    /// Unit surface normal, facing the incoming ray.
    pub normal: glam::DVec3,
    /// Whether the ray hit the outside (front face) of the surface.
    pub front_face: bool,
}

/// Why a ray has no further children.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// It hit nothing and returned the background.
    Miss,
    /// It hit a surface that neither reflects nor transmits.
    Opaque,
    /// The surface would spawn secondary rays, but the depth limit was reached.
    MaxDepth,
    /// Every secondary ray it would spawn weighs less than the cutoff.
    Cutoff,
    /// A shadow ray that reached its light.
    ReachedLight,
    /// A shadow ray stopped by an object.
    Blocked,
    /// The pixel's ray budget (`settings.ray_budget`) ran out while this ray was open:
    /// some ray it would have spawned (reflected, refracted or shadow, here or further
    /// down its subtree) was not traced, so its colour is what it had gathered by then.
    /// Every ray still open when the budget runs out, up to the primary ray, ends so.
    RayBudget,
}

impl Stop {
    /// The snake-case name used in JSON and text output.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Stop::Miss => "miss",
            Stop::Opaque => "opaque",
            Stop::MaxDepth => "max_depth",
            Stop::Cutoff => "cutoff",
            Stop::ReachedLight => "reached_light",
            Stop::Blocked => "blocked",
            Stop::RayBudget => "ray_budget",
        }
    }
}

/// Receives what the tracer does, in the order it does it. Every method defaults to a
/// no-op.
pub trait Observer {
    /// Whether the observer wants the nearest blocker of shadow rays rather than any
    /// blocker. Visibility, and so every colour, is the same either way.
    #[inline(always)]
    fn wants_nearest_blocker(&self) -> bool {
        false
    }

    /// Whether the observer wants each ray's query cost ([`Observer::ray_cost`]). When
    /// false (rendering), nothing is counted at all.
    #[inline(always)]
    fn wants_cost(&self) -> bool {
        false
    }

    /// What finding the current ray's hit cost in the acceleration structure.
    #[inline(always)]
    fn ray_cost(&mut self, cost: &crate::accel::RayCost) {
        let _ = cost;
    }

    /// A camera sample of the pixel starts; its primary ray follows.
    #[inline(always)]
    fn sample_started(&mut self, sample: &CameraSample) {
        let _ = sample;
    }
    /// The sample's primary ray returned `color`.
    #[inline(always)]
    fn sample_finished(&mut self, color: Color) {
        let _ = color;
    }
    /// A ray of `kind` at recursion `depth` starts; `weight` is its factor in the pixel
    /// colour; `light` is the light a shadow ray is aimed at.
    #[inline(always)]
    fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
        let _ = (kind, depth, ray, weight, light);
    }
    /// The current ray hit a surface.
    #[inline(always)]
    fn ray_hit(&mut self, hit: &HitInfo) {
        let _ = hit;
    }
    /// The current ray hit nothing.
    #[inline(always)]
    fn ray_missed(&mut self) {}
    /// The current ray is a shadow ray; `blocker` is what stopped it, if anything.
    #[inline(always)]
    fn shadow_tested(&mut self, light: usize, blocker: Option<(usize, f64)>) {
        let _ = (light, blocker);
    }
    /// The current ray's hit faces away from light `light` (`n_dot_l`, the cosine between
    /// the facing normal and the direction to the light, is at most 0), so no shadow ray is
    /// cast to it.
    #[inline(always)]
    fn light_behind(&mut self, light: usize, n_dot_l: f64) {
        let _ = (light, n_dot_l);
    }
    /// Light splits at a dielectric hit by the current ray.
    #[inline(always)]
    fn fresnel_split(&mut self, fresnel: &Fresnel) {
        let _ = fresnel;
    }
    /// The local (Phong) colour at the current ray's hit was computed.
    #[inline(always)]
    fn local_shaded(&mut self, local: Color) {
        let _ = local;
    }
    /// The current ray returns `color`; `stop` says why it has no more children, or is
    /// `None` if it spawned reflected or refracted rays.
    #[inline(always)]
    fn ray_finished(&mut self, color: Color, stop: Option<Stop>) {
        let _ = (color, stop);
    }
}

/// The observer that observes nothing: what rendering uses.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn wants_nearest_blocker(&self) -> bool {
        (**self).wants_nearest_blocker()
    }
    fn wants_cost(&self) -> bool {
        (**self).wants_cost()
    }
    fn ray_cost(&mut self, cost: &crate::accel::RayCost) {
        (**self).ray_cost(cost);
    }
    fn sample_started(&mut self, sample: &CameraSample) {
        (**self).sample_started(sample);
    }
    fn sample_finished(&mut self, color: Color) {
        (**self).sample_finished(color);
    }
    fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
        (**self).ray_started(kind, depth, ray, weight, light);
    }
    fn ray_hit(&mut self, hit: &HitInfo) {
        (**self).ray_hit(hit);
    }
    fn ray_missed(&mut self) {
        (**self).ray_missed();
    }
    fn shadow_tested(&mut self, light: usize, blocker: Option<(usize, f64)>) {
        (**self).shadow_tested(light, blocker);
    }
    fn light_behind(&mut self, light: usize, n_dot_l: f64) {
        (**self).light_behind(light, n_dot_l);
    }
    fn fresnel_split(&mut self, fresnel: &Fresnel) {
        (**self).fresnel_split(fresnel);
    }
    fn local_shaded(&mut self, local: Color) {
        (**self).local_shaded(local);
    }
    fn ray_finished(&mut self, color: Color, stop: Option<Stop>) {
        (**self).ray_finished(color, stop);
    }
}
