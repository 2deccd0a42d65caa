//! Warnings about fields that do nothing in their scene: a scene should model no more than
//! it needs, and a field that has no effect is usually a mistake (a material meant for an
//! object that names another, an aperture without the samples to show it).
//!
//! Each warning names the field's JSON path and says why it does nothing. They are checked
//! on a scene that is otherwise valid, and never stop it from rendering.

use super::build::Problem;
use super::locate::JsonPath;
use super::spec::{MaterialRef, MaterialSpec, SceneSpec, SettingsSpec};
use crate::accel::AccelKind;
use crate::sampling::Sampler;
use std::collections::BTreeSet;

/// Every field of `spec` that does nothing, with why.
pub(crate) fn warnings(spec: &SceneSpec) -> Vec<Problem> {
    let mut out = Warnings::default();
    let root = JsonPath::default();
    camera(&mut out, spec, &root.key("camera"));
    settings(&mut out, &spec.settings, &root.key("settings"));
    if spec.environment.is_some() && spec.background.is_some() {
        out.add(
            &root.key("background"),
            "does nothing: every ray that hits nothing sees the environment map instead",
        );
    }
    for (i, l) in spec.lights.iter().enumerate() {
        let p = root.key("lights").index(i);
        if l.intensity == 0.0 {
            out.add(&p.key("intensity"), "is 0: the light adds nothing to the scene");
        } else if l.color == [0.0; 3] {
            out.add(&p.key("color"), "is black: the light adds nothing to the scene");
        }
    }
    rays_per_hit(&mut out, spec, &root.key("settings"));
    materials(&mut out, spec, &root);
    out.0
}

/// `light_samples` without an area light, `glossy_samples` without a rough material.
fn rays_per_hit(out: &mut Warnings, spec: &SceneSpec, p: &JsonPath) {
    let s = &spec.settings;
    if s.light_samples > 1 && !spec.lights.iter().any(|l| l.kind != super::spec::LightKind::Point) {
        out.add(
            &p.key("light_samples"),
            "does nothing: every light is a point, and a point light needs one shadow ray",
        );
    }
    let inline = spec.objects.iter().filter_map(|o| match &o.material {
        Some(MaterialRef::Inline(m)) => Some(m),
        _ => None,
    });
    let rough = spec.materials.values().chain(inline).any(|m| m.roughness.is_some_and(|r| r > 0.0));
    if s.glossy_samples > 1 && !rough {
        out.add(
            &p.key("glossy_samples"),
            "does nothing: no material has a roughness above 0, so every reflection is a mirror's",
        );
    }
}

#[derive(Default)]
struct Warnings(Vec<Problem>);

impl Warnings {
    fn add(&mut self, path: &JsonPath, message: impl Into<String>) {
        self.0.push(Problem { path: path.clone(), message: message.into(), first: None });
    }
}

fn camera(out: &mut Warnings, spec: &SceneSpec, p: &JsonPath) {
    let c = &spec.camera;
    let s = &spec.settings;
    let one_sample = s.samples_per_pixel <= 1;
    if c.aperture > 0.0 && one_sample {
        let why = if s.sampler.unwrap_or(Sampler::Regular) == Sampler::Regular {
            "does nothing with one regular sample per pixel: it looks through the centre of the \
             lens, as a pinhole does; depth of field needs settings.samples_per_pixel above 1"
        } else {
            "gives noise, not blur, with one sample per pixel: depth of field averages several \
             lens points, so it needs settings.samples_per_pixel above 1"
        };
        out.add(&p.key("aperture"), why);
    }
    if c.aperture == 0.0 && c.focus_distance.is_some() {
        out.add(&p.key("focus_distance"), "does nothing for a pinhole camera (camera.aperture is 0)");
    }
    let moving = spec.objects.iter().any(|o| o.center_end.is_some());
    if c.shutter[1] > c.shutter[0] && !moving {
        out.add(
            &p.key("shutter"),
            "is open but nothing moves (no sphere has a center_end), so it blurs nothing",
        );
    }
    // The reverse: a sphere that moves while the shutter is closed is drawn where it is at
    // the shutter's one instant.
    if c.shutter[1] <= c.shutter[0] {
        for (i, _) in spec.objects.iter().enumerate().filter(|(_, o)| o.center_end.is_some()) {
            let at = crate::limits::fmt_number(c.shutter[0]);
            out.add(
                &JsonPath::default().key("objects").index(i).key("center_end"),
                format!(
                    "does nothing while camera.shutter is closed (it opens and shuts at time {at}): the \
                     sphere is drawn where it is then; open the shutter, e.g. \"shutter\": [0, 1], to blur it"
                ),
            );
        }
    }
}

fn settings(out: &mut Warnings, s: &SettingsSpec, p: &JsonPath) {
    if s.tolerance.is_some() && s.samples_per_pixel <= 1 {
        out.add(
            &p.key("tolerance"),
            "does nothing with one sample per pixel: adaptive sampling chooses how many of \
             samples_per_pixel to take",
        );
    }
    if s.min_samples.is_some() && s.tolerance.is_none() {
        out.add(
            &p.key("min_samples"),
            "does nothing without settings.tolerance: every pixel takes samples_per_pixel samples",
        );
    }
    if s.grid_resolution.is_some() && s.accel != AccelKind::Grid {
        out.add(
            &p.key("grid_resolution"),
            format!("does nothing: settings.accel is `{}`, not `grid`", s.accel.name()),
        );
    }
    if s.max_depth == 0 && s.cutoff != SettingsSpec::default().cutoff {
        out.add(
            &p.key("cutoff"),
            "does nothing with max_depth 0: no reflected or refracted branch is ever traced",
        );
    }
}

/// The named materials no object uses, and fields of used materials that have no effect.
fn materials(out: &mut Warnings, spec: &SceneSpec, root: &JsonPath) {
    // Inserted one by one: `collect` into a set first gathers every object's name in a
    // `Vec`, a large allocation for a scene of many objects (and few materials).
    let mut used: BTreeSet<&str> = BTreeSet::new();
    for o in &spec.objects {
        if let Some(MaterialRef::Named(name)) = &o.material {
            used.insert(name.as_str());
        }
    }
    for (name, m) in &spec.materials {
        let p = root.key("materials").key(name);
        if used.contains(name.as_str()) {
            material(out, m, &p);
        } else {
            out.add(&p, "no object uses this material, so none of its fields does anything");
        }
    }
    for (i, o) in spec.objects.iter().enumerate() {
        if let Some(MaterialRef::Inline(m)) = &o.material {
            material(out, m, &root.key("objects").index(i).key("material"));
        }
    }
}

/// Fields of a material that its other fields make idle.
fn material(out: &mut Warnings, m: &MaterialSpec, p: &JsonPath) {
    let reflective = m.reflective.unwrap_or(0.0) > 0.0;
    let transparent = m.transparency.unwrap_or(0.0) > 0.0;
    let rough = m.roughness.unwrap_or(0.0) > 0.0;
    if rough && !reflective && !transparent {
        out.add(
            &p.key("roughness"),
            "does nothing: it blurs reflected rays, and this material reflects nothing \
             (reflective and transparency are 0)",
        );
    }
    if m.glossy.is_some() && !rough {
        out.add(&p.key("glossy"), "does nothing: it shapes the blur of roughness, which is 0");
    }
    if m.ior.is_some() && !transparent {
        out.add(&p.key("ior"), "does nothing: it bends refracted rays, and transparency is 0");
    }
    if m.priority.is_some() && !transparent {
        out.add(
            &p.key("priority"),
            "does nothing: it orders overlapping transparent objects, and transparency is 0",
        );
    }
    if m.shininess.is_some() && m.specular.unwrap_or(0.0) == 0.0 {
        out.add(&p.key("shininess"), "does nothing: it shapes the highlight, and specular is 0");
    }
}
