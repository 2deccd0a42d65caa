//! The observer that records a [`RayTree`].

use super::{Event, HitRecord, LightPoint, ObjectRef, PixelTrace, RayId, RayRecord, RayTree, SampleValues};
use crate::geometry::{Ray, RayKind};
use crate::optics::Fresnel;
use crate::sampling::CameraSample;
use crate::tracer::{HitInfo, Observer, Stop};
use crate::{Color, Scene};

/// Default cap on the rays recorded for one pixel, over all its samples. A Whitted tree of
/// depth 5 with a few lights has a few hundred rays, and the busiest pixel of the shipped
/// scenes about 1,200 (32 samples); the cap bounds memory and `trace --format json`
/// (about 3.3 kB a ray, so some 35 MB at the cap) for pathological scenes, whose rays are
/// still traced (up to the ray budget) but not kept.
pub const DEFAULT_RAY_CAP: usize = 10_000;

/// Builds the ray tree and event log of each sample of one pixel from the tracer's reports.
pub struct Recorder<'a> {
    scene: &'a Scene,
    /// Finished samples.
    done: Vec<RayTree>,
    /// The sample being traced.
    sample: Option<CameraSample>,
    rays: Vec<RayRecord>,
    events: Vec<Event>,
    /// Open rays, innermost last; `None` for a ray past the cap (not recorded).
    stack: Vec<Option<RayId>>,
    /// The most rays kept over all samples, and how many are kept so far.
    cap: usize,
    kept: usize,
    unrecorded: u64,
    /// Rays started over all samples, recorded or not.
    started: u64,
    /// Whether some ray ended with [`Stop::RayBudget`].
    budget_stop: bool,
}

impl<'a> Recorder<'a> {
    /// A recorder that keeps at most `cap` rays over all samples of the pixel, or the
    /// scene's ray budget if that is smaller (the tracer never casts more).
    #[must_use]
    pub fn new(scene: &'a Scene, cap: usize) -> Self {
        let budget = usize::try_from(scene.settings.ray_budget().max(1)).unwrap_or(usize::MAX);
        Recorder {
            scene,
            done: Vec::new(),
            sample: None,
            rays: Vec::new(),
            events: Vec::new(),
            stack: Vec::new(),
            cap: cap.min(budget),
            kept: 0,
            unrecorded: 0,
            started: 0,
            budget_stop: false,
        }
    }

    /// The finished record of pixel `(x, y)`, whose colour (the average of its samples) is
    /// `color`. Its `traced_rays` are the rays reported to the recorder, and it is
    /// `budget_exhausted` if one of them ended with [`Stop::RayBudget`] (the tracer knows
    /// better: [`trace_pixel`](crate::trace_pixel) takes both from it).
    #[must_use]
    pub fn finish(mut self, pixel: [u32; 2], color: Color) -> PixelTrace {
        if self.sample.is_some() || !self.rays.is_empty() {
            self.close_sample(color);
        }
        let settings = &self.scene.settings;
        PixelTrace {
            scene: self.scene.name.clone(),
            pixel,
            color,
            samples_per_pixel: settings.samples_per_pixel,
            sampler: settings.sampler(),
            methods: settings.methods,
            ray_budget: settings.ray_budget(),
            budget_exhausted: self.budget_stop,
            traced_rays: self.started,
            sampling: None,
            samples: self
                .done
                .into_iter()
                .map(|mut t| {
                    t.pixel = pixel;
                    t
                })
                .collect(),
        }
    }

    fn close_sample(&mut self, color: Color) {
        let camera = self.sample.take().unwrap_or(CameraSample {
            index: 0,
            position: [0.5, 0.5],
            lens: None,
            time: None,
        });
        let rays = std::mem::take(&mut self.rays);
        let light_points = rays
            .iter()
            .filter_map(|r| Some(LightPoint { ray: r.id, light: r.light?, point: r.light_point? }))
            .collect();
        let unrecorded = std::mem::take(&mut self.unrecorded);
        self.done.push(RayTree {
            scene: self.scene.name.clone(),
            pixel: [0, 0],
            color,
            sample: SampleValues { camera, light_points },
            rays,
            events: std::mem::take(&mut self.events),
            ray_cap: self.cap,
            truncated: unrecorded > 0,
            unrecorded_rays: unrecorded,
        });
        self.stack.clear();
    }

    fn object(&self, index: usize) -> ObjectRef {
        ObjectRef { index, name: self.scene.objects.get(index).and_then(|o| o.name.to_owned_name()) }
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

    fn wants_cost(&self) -> bool {
        true
    }

    fn ray_cost(&mut self, cost: &crate::accel::RayCost) {
        if let Some(r) = self.current() {
            r.cost = *cost;
        }
    }

    fn sample_started(&mut self, sample: &CameraSample) {
        self.sample = Some(*sample);
    }

    fn sample_finished(&mut self, color: Color) {
        self.close_sample(color);
    }

    fn ray_started(&mut self, kind: RayKind, depth: u32, ray: &Ray, weight: f64, light: Option<usize>) {
        self.started += 1;
        if self.kept >= self.cap {
            self.unrecorded += 1;
            self.stack.push(None);
            return;
        }
        let parent = self.stack.iter().rev().find_map(|id| *id);
        let id = self.rays.len();
        self.kept += 1;
        let light_point = light
            .filter(|l| self.scene.lights.get(*l).is_some_and(|l| l.is_area()))
            .map(|_| ray.at(crate::geometry::target_distance(ray)));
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
            light_point,
            blocked: light.map(|_| None),
            fresnel: None,
            local: None,
            color: Color::ZERO,
            stop: None,
            cost: crate::accel::RayCost::default(),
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

    fn light_behind(&mut self, light: usize, n_dot_l: f64) {
        let Some(id) = self.current_id() else { return };
        self.events.push(Event::LightBehind { ray: id, light, n_dot_l });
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
        self.budget_stop |= stop == Some(Stop::RayBudget);
        if let Some(ray) = self.current() {
            ray.color = color;
            ray.stop = stop;
            let id = ray.id;
            self.events.push(Event::Return { ray: id, color });
        }
        self.stack.pop();
    }
}
