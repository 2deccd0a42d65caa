//! The observer that records a [`RayTree`].

use super::{Event, HitRecord, ObjectRef, RayId, RayRecord, RayTree};
use crate::geometry::{Ray, RayKind};
use crate::optics::Fresnel;
use crate::tracer::{HitInfo, Observer, Stop};
use crate::{Color, Scene};

/// Default cap on the rays recorded for one pixel. A Whitted tree of depth 5 with a few
/// lights has a few hundred rays; the cap bounds memory for pathological scenes.
pub const DEFAULT_RAY_CAP: usize = 100_000;

/// Builds the ray tree and event log of one pixel from the tracer's reports.
pub struct Recorder<'a> {
    scene: &'a Scene,
    rays: Vec<RayRecord>,
    events: Vec<Event>,
    /// Open rays, innermost last; `None` for a ray past the cap (not recorded).
    stack: Vec<Option<RayId>>,
    cap: usize,
    unrecorded: u64,
}

impl<'a> Recorder<'a> {
    /// A recorder that keeps at most `cap` rays.
    #[must_use]
    pub fn new(scene: &'a Scene, cap: usize) -> Self {
        Recorder { scene, rays: Vec::new(), events: Vec::new(), stack: Vec::new(), cap, unrecorded: 0 }
    }

    /// The finished tree of pixel `(x, y)`, whose colour is `color`.
    #[must_use]
    pub fn finish(self, pixel: [u32; 2], color: Color) -> RayTree {
        RayTree {
            scene: self.scene.name.clone(),
            pixel,
            color,
            rays: self.rays,
            events: self.events,
            ray_cap: self.cap,
            truncated: self.unrecorded > 0,
            unrecorded_rays: self.unrecorded,
        }
    }

    fn object(&self, index: usize) -> ObjectRef {
        ObjectRef { index, name: self.scene.objects.get(index).and_then(|o| o.name.clone()) }
    }

    /// The innermost open ray, if it is recorded.
    fn current(&mut self) -> Option<&mut RayRecord> {
        let id = (*self.stack.last()?)?;
        self.rays.get_mut(id)
    }

    fn current_id(&self) -> Option<RayId> {
        *self.stack.last()?
    }
}

impl Observer for Recorder<'_> {
    fn wants_nearest_blocker(&self) -> bool {
        true
    }

    fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
        if self.rays.len() >= self.cap {
            self.unrecorded += 1;
            self.stack.push(None);
            return;
        }
        let parent = self.stack.iter().rev().find_map(|id| *id);
        let id = self.rays.len();
        self.rays.push(RayRecord {
            id,
            parent,
            kind,
            depth,
            origin: ray.origin,
            direction: ray.direction,
            weight,
            hit: None,
            light,
            blocked: light.map(|_| None),
            fresnel: None,
            local: None,
            color: Color::ZERO,
            stop: None,
        });
        self.stack.push(Some(id));
        self.events.push(Event::Spawn { ray: id, kind, parent });
    }

    fn ray_hit(&mut self, hit: &HitInfo) {
        let object = self.object(hit.object);
        let Some(id) = self.current_id() else { return };
        self.rays[id].hit = Some(HitRecord {
            t: hit.t,
            object,
            point: hit.point,
            normal: hit.normal,
            front_face: hit.front_face,
        });
        self.events.push(Event::Hit { ray: id, t: hit.t, object: hit.object });
    }

    fn ray_missed(&mut self) {
        if let Some(id) = self.current_id() {
            self.events.push(Event::Miss { ray: id });
        }
    }

    fn shadow_tested(&mut self, light: usize, blocker: Option<(usize, f64)>) {
        let object = blocker.map(|(i, _)| self.object(i));
        let Some(id) = self.current_id() else { return };
        self.rays[id].blocked = Some(object);
        self.events.push(Event::ShadowTest { ray: id, light, blocked_by: blocker.map(|(i, _)| i) });
    }

    fn fresnel_split(&mut self, fresnel: &Fresnel) {
        let Some(id) = self.current_id() else { return };
        self.rays[id].fresnel = Some(*fresnel);
        self.events.push(Event::FresnelSplit {
            ray: id,
            reflectance: fresnel.reflectance,
            transmittance: fresnel.transmittance,
            total_internal_reflection: fresnel.total_internal_reflection,
        });
    }

    fn local_shaded(&mut self, local: Color) {
        let Some(ray) = self.current() else { return };
        ray.local = Some(local);
        let id = ray.id;
        self.events.push(Event::LocalShade { ray: id, color: local });
    }

    fn ray_finished(&mut self, color: Color, stop: Option<Stop>) {
        if let Some(ray) = self.current() {
            ray.color = color;
            ray.stop = stop;
            let id = ray.id;
            self.events.push(Event::Return { ray: id, color });
        }
        self.stack.pop();
    }
}
