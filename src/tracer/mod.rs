//! The recursive (Whitted) tracer: the lecture's `Shade()`.
//!
//! For each hit, in this order:
//! 1. a shadow ray to every light in front of the surface; the local colour is the Phong
//!    sum over the lights,
//!    `Σ (ka·C + [visible] (kd·C·max(0, N·L) + ks·max(0, R·V)^n)) × light colour × intensity`,
//!    so a blocked light still gives its ambient share. A light behind the surface
//!    (`N·L ≤ 0`) adds only its ambient share whether or not it is visible, so it gets no
//!    shadow ray: the observer hears `light_behind` instead;
//! 2. if the surface is reflective, a reflected ray `R = u − 2(u·N)N`;
//! 3. if it is transparent, a refracted ray by Snell's law, with the Fresnel split.
//!
//! The returned colour is `local + wr·reflected + wt·refracted`, where for a material with
//! reflectivity `kr` and transparency `kt` and Schlick reflectance `R`:
//! - only reflective: `wr = kr`;
//! - only transparent: `wt = kt`, and under total internal reflection `wr = kt` instead;
//! - both (a dielectric): `wr = kr·R`, `wt = kt·(1 − R)`; under total internal
//!   reflection `R = 1` and `wr = max(kr, kt)` so all the transmitted energy is reflected.
//!
//! A ray's weight is the product of these factors from the eye down; a branch whose weight
//! falls below `settings.cutoff` is not traced (the `1/N` of `N` glossy rays averages them
//! and is not part of it), and reflected/refracted rays are spawned
//! only while `depth < settings.max_depth` (depth 0 is the primary ray).
//!
//! Each camera-side ray travels in a medium: the transparent objects it is inside, with a
//! priority where they overlap ([`medium`], after Schmidt and Budge, 2002). At a
//! transparent surface `n1` is the index of the medium before it and `n2` of the medium
//! beyond, and the Fresnel split records both. A surface where the medium does not change
//! (a glass wall that higher-priority water overlaps) is a false interface: it is not
//! shaded, and the ray goes on unbent as a refracted child of the same weight, with zero
//! local colour and a recorded split of `R = 0`, `T = 1`, `n1 = n2`.
//!
//! Every pixel has a ray budget, `settings.ray_budget`: the most rays of any kind (primary,
//! shadow, reflected, refracted) it may trace over all its samples. Once it is spent no
//! further ray is cast: a reflected or refracted ray not cast returns black, a shadow ray
//! not cast leaves its light unseen (the hit keeps that light's ambient share only), and
//! every ray still open then ends with [`Stop::RayBudget`]. See [`Tracer::start_pixel`].

pub mod medium;
mod observer;
mod stats;

pub use observer::{HitInfo, NoObserver, Observer, Stop};
pub use stats::RayStats;

use crate::geometry::{Ray, RayKind, SurfacePoint};
use crate::optics::{Fresnel, glossy, reflect};
use crate::sampling::{CameraSample, SampleSource, Sampler};
use crate::{Color, Scene};
use medium::{Crossing, Media};

/// Traces rays through one scene, reporting to an observer and counting rays.
pub struct Tracer<'a, O: Observer> {
    scene: &'a Scene,
    observer: O,
    stats: RayStats,
    /// The current sample's random numbers (area-light points, glossy directions).
    dims: SampleSource,
    /// Rays the current pixel may still trace (counts down from the budget).
    rays_left: u64,
    /// Whether a ray of the current pixel was not cast because the budget was spent.
    budget_exhausted: bool,
    /// The media the camera-side ray being traced is in (set before each `trace`).
    media: Media,
}

/// A secondary ray about to be traced.
struct Branch {
    kind: RayKind,
    ray: Ray,
    /// What its colour is multiplied by: the split's share (`wr`, `wt`), over the number of
    /// glossy rays that share it.
    factor: f64,
    /// What the path's weight is multiplied by: the split's share alone. The glossy rays'
    /// `1/N` averages them; it takes no light from the path, so it does not count towards the
    /// cutoff (else more glossy rays would cut more of the tree and darken the image).
    path: f64,
}

impl<'a, O: Observer> Tracer<'a, O> {
    /// A tracer for `scene`.
    pub fn new(scene: &'a Scene, observer: O) -> Self {
        Tracer {
            scene,
            observer,
            stats: RayStats::default(),
            dims: SampleSource::new(Sampler::Random, 0, 0, 1),
            rays_left: Self::budget_of(scene),
            budget_exhausted: false,
            media: Media::VACUUM,
        }
    }

    /// The per-pixel ray budget: `settings.ray_budget`, but at least the primary ray.
    fn budget_of(scene: &Scene) -> u64 {
        scene.settings.ray_budget().max(1)
    }

    /// Starts a new pixel: its ray budget is full again. Rays traced before the first call
    /// count against the budget of the tracer's first pixel.
    pub fn start_pixel(&mut self) {
        self.rays_left = Self::budget_of(self.scene);
        self.budget_exhausted = false;
    }

    /// Rays the current pixel may still trace.
    #[must_use]
    pub fn budget_left(&self) -> u64 {
        self.rays_left
    }

    /// Rays the current pixel has traced, of every kind.
    #[must_use]
    pub fn pixel_rays(&self) -> u64 {
        Self::budget_of(self.scene) - self.rays_left
    }

    /// Whether the current pixel needed a ray its budget did not allow.
    #[must_use]
    pub fn budget_exhausted(&self) -> bool {
        self.budget_exhausted
    }

    /// Records that the current pixel wanted more rays than its budget (for a sample that
    /// is not started because no ray is left).
    pub(crate) fn mark_budget_exhausted(&mut self) {
        self.budget_exhausted = true;
    }

    /// Traces one camera sample: `ray` is its primary ray, `source` the rest of its random
    /// numbers (the camera's dimensions already taken).
    pub fn trace_sample(&mut self, sample: &CameraSample, source: SampleSource, ray: &Ray) -> Color {
        self.dims = source;
        self.observer.sample_started(sample);
        let color = self.trace_primary(ray);
        self.observer.sample_finished(color);
        color
    }

    /// The rays traced so far.
    #[must_use]
    pub fn stats(&self) -> RayStats {
        self.stats
    }

    /// The observer, to read or reset between pixels.
    pub fn observer_mut(&mut self) -> &mut O {
        &mut self.observer
    }

    /// The observer, given back.
    #[must_use]
    pub fn into_observer(self) -> O {
        self.observer
    }

    /// The colour seen along the primary ray `ray`.
    pub fn trace_primary(&mut self, ray: &Ray) -> Color {
        self.media = Media::VACUUM;
        self.trace(ray, RayKind::Primary, 0, 1.0)
    }

    /// Traces one camera-side ray (primary, reflected or refracted) and shades its hit.
    fn trace(&mut self, ray: &Ray, kind: RayKind, depth: u32, weight: f64) -> Color {
        if self.rays_left == 0 {
            self.budget_exhausted = true;
            return Color::ZERO;
        }
        self.rays_left -= 1;
        match kind {
            RayKind::Primary => self.stats.primary += 1,
            _ => self.stats.secondary += 1,
        }
        self.observer.ray_started(kind, depth, ray, weight, None);
        let Some((object, t)) = self.nearest(ray, kind == RayKind::Primary) else {
            self.observer.ray_missed();
            let color = self.scene.miss_color(ray.direction);
            self.observer.ray_finished(color, Some(Stop::Miss));
            return color;
        };
        let surface = self.scene.objects[object].shape.surface(ray, t);
        let front_face = ray.direction.dot(surface.normal) < 0.0;
        let facing = if front_face { surface.normal } else { -surface.normal };
        self.observer.ray_hit(&HitInfo { t, object, point: surface.point, normal: facing, front_face });
        let (color, stop) = self.shade(ray, object, &surface, facing, front_face, depth, weight);
        // Rays still open when the budget ran out: their subtree was cut short.
        let stop = if self.budget_exhausted { Some(Stop::RayBudget) } else { stop };
        self.observer.ray_finished(color, stop);
        color
    }

    /// Shades the hit of `ray` on `object` at `surface`, whose unit normal `n` faces the
    /// ray: the local colour, then the reflected and refracted children. Returns the colour
    /// and why the ray has no children, if it has none.
    #[allow(clippy::too_many_arguments)]
    fn shade(
        &mut self,
        ray: &Ray,
        object: usize,
        surface: &SurfacePoint,
        n: glam::DVec3,
        front_face: bool,
        depth: u32,
        weight: f64,
    ) -> (Color, Option<Stop>) {
        let scene = self.scene;
        let material = &scene.materials[scene.objects[object].material];
        let u = ray.direction;
        // The media on both sides of a transparent surface; a false interface is passed.
        let crossing = (material.transparency > 0.0).then(|| self.media.cross(scene, object, front_face));
        if let Some(crossing) = crossing.filter(|c| !c.interface) {
            return self.pass_through(ray, surface, n, depth, weight, &crossing);
        }

        // 1. Shadow rays and the local Phong colour.
        let local = self.local_colour(ray, material, surface, n, depth, weight);
        self.observer.local_shaded(local);
        if !material.spawns_secondary() {
            return (local, Some(Stop::Opaque));
        }
        if depth >= scene.settings.max_depth {
            return (local, Some(Stop::MaxDepth));
        }

        // 2–3. The reflected and refracted branches and their weights. A glossy surface
        // sends `glossy_samples` reflected rays (one by default), each with its share of the
        // reflected weight; the first direction is drawn here, the others just before they
        // are traced.
        let glossy_rays = if material.roughness > 0.0 { scene.settings.glossy_samples.max(1) } else { 1 };
        let share = if glossy_rays == 1 { 1.0 } else { 1.0 / f64::from(glossy_rays) };
        let mirror = reflect(u, n);
        let mut reflected = mirror;
        let glossy_dim = if material.roughness > 0.0 { self.dims.reserve_2d() } else { 0 };
        if material.roughness > 0.0 {
            let u2 = self.dims.split_2d(glossy_dim, 0, glossy_rays);
            reflected = glossy(mirror, n, material.roughness, material.glossy, u2);
        }
        let mut branches: [Option<Branch>; 2] = [None, None];
        let (kr, kt) = (material.reflective, material.transparency);
        // Reflected rays stay in this ray's media; refracted ones are in the media beyond.
        let media = self.media;
        let beyond = crossing.map_or(media, |c| c.after);
        if let Some(Crossing { n1, n2, .. }) = crossing {
            let (fresnel, refracted) = Fresnel::at(u, n, n1, n2);
            self.observer.fresnel_split(&fresnel);
            let (wr, wt) = match (refracted, kr > 0.0) {
                (None, _) => (kr.max(kt), 0.0),
                (Some(_), true) => (kr * fresnel.reflectance, kt * fresnel.transmittance),
                (Some(_), false) => (0.0, kt),
            };
            if wr > 0.0 {
                branches[0] = Some(Branch {
                    kind: RayKind::Reflected,
                    ray: scene.settings.methods.offset.spawn(surface, reflected).at_time(ray.time),
                    factor: wr * share,
                    path: wr,
                });
            }
            if let Some(dir) = refracted.filter(|_| wt > 0.0) {
                branches[1] = Some(Branch {
                    kind: RayKind::Refracted,
                    ray: scene.settings.methods.offset.spawn(surface, dir).at_time(ray.time),
                    factor: wt,
                    path: wt,
                });
            }
        } else {
            branches[0] = Some(Branch {
                kind: RayKind::Reflected,
                ray: scene.settings.methods.offset.spawn(surface, reflected).at_time(ray.time),
                factor: kr * share,
                path: kr,
            });
        }

        let mut color = local;
        let mut traced = false;
        for branch in branches.into_iter().flatten() {
            let child_weight = weight * branch.path;
            if child_weight < scene.settings.cutoff {
                continue;
            }
            traced = true;
            self.media = if branch.kind == RayKind::Refracted { beyond } else { media };
            color += branch.factor * self.trace(&branch.ray, branch.kind, depth + 1, child_weight);
            if branch.kind == RayKind::Reflected {
                for k in 1..glossy_rays {
                    if self.rays_left == 0 {
                        // Each further ray would be refused and add nothing.
                        self.budget_exhausted = true;
                        break;
                    }
                    let u2 = self.dims.split_2d(glossy_dim, k, glossy_rays);
                    let dir = glossy(mirror, n, material.roughness, material.glossy, u2);
                    let again = scene.settings.methods.offset.spawn(surface, dir).at_time(ray.time);
                    self.media = media;
                    color += branch.factor * self.trace(&again, RayKind::Reflected, depth + 1, child_weight);
                }
            }
        }
        self.media = media;
        (color, if traced { None } else { Some(Stop::Cutoff) })
    }

    /// The local colour of a hit (step 1 of [`Tracer::shade`]): for each light its ambient
    /// share, and, where a shadow ray reaches it, its diffuse and specular (Phong) share;
    /// an area light by the average of its `light_samples` shadow rays. Always inlined:
    /// kept out of line, it made a render 7% slower (median user time, 6 interleaved runs).
    #[inline(always)]
    fn local_colour(
        &mut self,
        ray: &Ray,
        material: &crate::Material,
        surface: &SurfacePoint,
        n: glam::DVec3,
        depth: u32,
        weight: f64,
    ) -> Color {
        let scene = self.scene;
        let u = ray.direction;
        let mut local = Color::ZERO;
        let light_samples = scene.settings.light_samples.max(1);
        for (index, light) in scene.lights.iter().enumerate() {
            let radiance = light.radiance();
            local += material.ambient * material.color * radiance;
            // An area light is sampled: `light_samples` shadow rays to random points on it,
            // averaged (one by default). A point light needs one.
            let (rays, share) =
                if light.is_area() { (light_samples, 1.0 / f64::from(light_samples)) } else { (1, 1.0) };
            let d = if light.is_area() { self.dims.reserve_2d() } else { 0 };
            for k in 0..rays {
                let target = if light.is_area() {
                    light.sample_point(self.dims.split_2d(d, k, rays))
                } else {
                    light.position
                };
                let to_light = scene.settings.methods.offset.spawn_to(surface, target).at_time(ray.time);
                let l = to_light.direction;
                let n_dot_l = n.dot(l);
                let facing_light = n_dot_l > 0.0; // false for NaN too
                if !facing_light {
                    // The light is behind the surface (or in its plane): it adds neither
                    // diffuse nor specular light whatever lies between, so no shadow ray
                    // is needed to know that.
                    self.observer.light_behind(index, n_dot_l);
                    continue;
                }
                if self.rays_left == 0 {
                    // The budget is spent: this shadow ray and the remaining ones would each
                    // be refused (and add nothing). Only the cheap ambient terms of the
                    // remaining lights are still added.
                    self.budget_exhausted = true;
                    break;
                }
                if self.light_visible(&to_light, index, depth + 1, weight, radiance) {
                    let r = reflect(-l, n);
                    // No highlight when R points away from the eye, even for n = 0.
                    let r_dot_v = r.dot(-u);
                    let specular = if material.specular > 0.0 && r_dot_v > 0.0 {
                        material.specular * r_dot_v.powf(material.shininess)
                    } else {
                        0.0
                    };
                    local += (material.diffuse * n_dot_l * material.color + Color::splat(specular))
                        * radiance
                        * share;
                }
            }
        }
        local
    }

    /// A false interface: a transparent surface met inside a medium of higher priority
    /// (`crossing.interface` is false). Nothing is lit, reflected or bent here, so the local
    /// colour is zero, the recorded split is of an unchanged medium (`R = 0`, `T = 1`,
    /// `n1 = n2`), and the ray goes on in the same direction as a refracted child of the
    /// same weight, in the media beyond the surface. Like any child it needs
    /// `depth < max_depth`.
    fn pass_through(
        &mut self,
        ray: &Ray,
        surface: &SurfacePoint,
        n: glam::DVec3,
        depth: u32,
        weight: f64,
        crossing: &Crossing,
    ) -> (Color, Option<Stop>) {
        self.observer.local_shaded(Color::ZERO);
        if depth >= self.scene.settings.max_depth {
            return (Color::ZERO, Some(Stop::MaxDepth));
        }
        self.observer.fresnel_split(&Fresnel::unchanged_medium(ray.direction, n, crossing.n1));
        let onward = self.scene.settings.methods.offset.spawn(surface, ray.direction).at_time(ray.time);
        let media = self.media;
        self.media = crossing.after;
        let color = self.trace(&onward, RayKind::Refracted, depth + 1, weight);
        self.media = media;
        (color, None)
    }

    /// The nearest hit of `ray`, its cost reported if the observer wants it (a rendering
    /// observer does not, and then nothing is counted).
    #[inline]
    fn nearest(&mut self, ray: &Ray, primary: bool) -> Option<(usize, f64)> {
        if self.observer.wants_cost() {
            let mut cost = crate::accel::RayCost::default();
            let hit = if primary {
                self.scene.primary_counted(ray, &mut cost)
            } else {
                self.scene.intersect_counted(ray, &mut cost)
            };
            self.observer.ray_cost(&cost);
            hit
        } else if primary {
            self.scene.primary_counted(ray, &mut ())
        } else {
            self.scene.intersect(ray)
        }
    }

    /// Traces the shadow ray towards light `index`; true if nothing blocks it. With the
    /// pixel's ray budget spent it casts nothing and returns false (the light is unseen).
    fn light_visible(&mut self, ray: &Ray, index: usize, depth: u32, weight: f64, radiance: Color) -> bool {
        if self.rays_left == 0 {
            self.budget_exhausted = true;
            return false;
        }
        self.rays_left -= 1;
        self.stats.shadow += 1;
        self.observer.ray_started(RayKind::Shadow, depth, ray, weight, Some(index));
        let blocker = if self.observer.wants_nearest_blocker() {
            self.nearest(ray, false)
        } else if self.observer.wants_cost() {
            let mut cost = crate::accel::RayCost::default();
            let blocker = self.scene.shadow_counted(ray, index, &mut cost);
            self.observer.ray_cost(&cost);
            blocker
        } else {
            self.scene.shadow_counted(ray, index, &mut ())
        };
        match blocker {
            Some((object, t)) if self.observer.wants_nearest_blocker() => {
                let surface = self.scene.objects[object].shape.surface(ray, t);
                let front_face = ray.direction.dot(surface.normal) < 0.0;
                let normal = if front_face { surface.normal } else { -surface.normal };
                self.observer.ray_hit(&HitInfo { t, object, point: surface.point, normal, front_face });
            }
            Some(_) => {}
            None => self.observer.ray_missed(),
        }
        self.observer.shadow_tested(index, blocker);
        let (color, stop) = match blocker {
            Some(_) => (Color::ZERO, Stop::Blocked),
            None => (radiance, Stop::ReachedLight),
        };
        self.observer.ray_finished(color, Some(stop));
        blocker.is_none()
    }
}
