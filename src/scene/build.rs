//! Validation: from a [`SceneSpec`] (what the file says) to a [`Scene`] (what is traced).
//! Every problem is collected with its JSON path, so one run reports them all.

use super::locate::JsonPath;
use super::spec::{
    MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MaterialRef, MaterialSpec, ObjectSpec, SceneSpec, ShapeKind, Vec3Spec,
};
use super::{Object, Scene, Settings};
use crate::geometry::{AaBox, MovingSphere, Plane, Shape, Sphere, Triangle};
use crate::light::{Light, LightArea};
use crate::scene::spec::{LightKind, LightSpec};
use crate::{Camera, Color, Environment, Material};
use glam::DVec3;
use std::collections::HashMap;
use std::path::Path;

/// A problem before it is located in the source.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    pub path: JsonPath,
    pub message: String,
}

#[derive(Default)]
struct Checker {
    problems: Vec<Problem>,
    warnings: Vec<Problem>,
}

impl Checker {
    fn error(&mut self, path: &JsonPath, message: impl Into<String>) {
        self.problems.push(Problem { path: path.clone(), message: message.into() });
    }

    fn vector(&mut self, path: &JsonPath, v: Vec3Spec) -> DVec3 {
        if let Some(i) = v.iter().position(|c| !c.is_finite()) {
            self.error(&path.index(i), format!("must be a finite number, got {}", v[i]));
        }
        DVec3::from_array(v)
    }

    fn direction(&mut self, path: &JsonPath, v: Vec3Spec) -> DVec3 {
        let d = self.vector(path, v);
        match d.try_normalize() {
            Some(n) => n,
            None => {
                if d.is_finite() {
                    self.error(path, format!("must be a non-zero direction, got {v:?}"));
                }
                DVec3::Y
            }
        }
    }

    fn color(&mut self, path: &JsonPath, v: Vec3Spec) -> Color {
        let c = self.vector(path, v);
        if let Some(i) = v.iter().position(|c| *c < 0.0) {
            self.error(&path.index(i), format!("colour components must be ≥ 0, got {}", v[i]));
        }
        c
    }

    fn number(&mut self, path: &JsonPath, x: f64, ok: impl Fn(f64) -> bool, rule: &str) -> f64 {
        if !x.is_finite() {
            self.error(path, format!("must be a finite number, got {x}"));
        } else if !ok(x) {
            self.error(path, format!("must be {rule}, got {x}"));
        }
        x
    }

    fn unit(&mut self, path: &JsonPath, x: f64) -> f64 {
        self.number(path, x, |x| (0.0..=1.0).contains(&x), "between 0 and 1")
    }

    fn non_negative(&mut self, path: &JsonPath, x: f64) -> f64 {
        self.number(path, x, |x| x >= 0.0, "≥ 0")
    }
}

/// Checks `spec` and builds the scene, or returns every problem found.
/// On success also returns the warnings (problems that do not stop rendering).
/// Relative paths (the environment image) are resolved against `base`, the scene's folder.
pub(crate) fn build(
    spec: &SceneSpec,
    name: &str,
    base: &Path,
) -> Result<(Scene, Vec<Problem>), Vec<Problem>> {
    let mut ck = Checker::default();
    let root = JsonPath::default();
    let camera = camera(&mut ck, spec, &root.key("camera"));
    let background = spec.background.map_or(Color::ZERO, |b| ck.color(&root.key("background"), b));
    let settings = settings(&mut ck, spec, &root.key("settings"));
    let lights = spec
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| light(&mut ck, l, &root.key("lights").index(i)))
        .collect();
    let environment = spec.environment.as_ref().and_then(|e| {
        let p = root.key("environment");
        let intensity = ck.non_negative(&p.key("intensity"), e.intensity);
        let rotation = ck.number(&p.key("rotation"), e.rotation, |_| true, "a number");
        Environment::load(&base.join(&e.image), intensity, rotation)
            .map_err(|msg| ck.error(&p.key("image"), msg))
            .ok()
    });
    // Named materials first, in name order; inline ones are appended as objects use them.
    let mut materials = Vec::new();
    let mut by_name = HashMap::new();
    for (name, m) in &spec.materials {
        by_name.insert(name.as_str(), materials.len());
        let mut mat = material(&mut ck, m, &root.key("materials").key(name));
        mat.name = Some(name.clone());
        materials.push(mat);
    }
    let mut default_material = None;
    let mut objects = Vec::with_capacity(spec.objects.len());
    for (i, o) in spec.objects.iter().enumerate() {
        let p = root.key("objects").index(i);
        let material = match &o.material {
            Some(MaterialRef::Named(n)) => by_name.get(n.as_str()).copied().unwrap_or_else(|| {
                let known: Vec<_> = spec.materials.keys().map(String::as_str).collect();
                let known = if known.is_empty() { "none are defined".into() } else { known.join(", ") };
                ck.error(&p.key("material"), format!("no material named `{n}` (known: {known})"));
                0
            }),
            Some(MaterialRef::Inline(m)) => {
                materials.push(material(&mut ck, m, &p.key("material")));
                materials.len() - 1
            }
            None => *default_material.get_or_insert_with(|| {
                materials.push(Material::default());
                materials.len() - 1
            }),
        };
        if let Some(shape) = shape(&mut ck, o, &p) {
            objects.push(Object { name: o.name.clone(), shape, material });
        }
    }
    if !ck.problems.is_empty() {
        return Err(ck.problems);
    }
    let scene = Scene {
        name: spec.name.clone().unwrap_or_else(|| name.to_owned()),
        camera: camera.expect("camera problems are reported above"),
        background,
        settings,
        environment,
        lights,
        materials,
        objects,
        warnings: Vec::new(),
        acceleration: None,
    };
    Ok((scene, ck.warnings))
}

fn camera(ck: &mut Checker, spec: &SceneSpec, p: &JsonPath) -> Option<Camera> {
    let c = &spec.camera;
    let position = ck.vector(&p.key("position"), c.position);
    let look_at = ck.vector(&p.key("look_at"), c.look_at);
    let up = ck.direction(&p.key("up"), c.up);
    let fov = ck.number(&p.key("fov"), c.fov, |f| f > 0.0 && f < 180.0, "between 0 and 180 degrees");
    for (key, side) in [("width", c.width), ("height", c.height)] {
        if side == 0 || side > MAX_IMAGE_SIDE {
            ck.error(&p.key(key), format!("must be between 1 and {MAX_IMAGE_SIDE} pixels, got {side}"));
        }
    }
    if (look_at - position).length_squared() == 0.0 {
        ck.error(&p.key("look_at"), "equals camera.position: the camera has no view direction");
        return None;
    }
    let mut camera = Camera::look_at(position, look_at, up, fov, c.width, c.height);
    if camera.is_none() && position.is_finite() && look_at.is_finite() {
        ck.error(&p.key("up"), format!("{:?} is parallel to the view direction", c.up));
    }
    let aperture = ck.non_negative(&p.key("aperture"), c.aperture);
    let focus = c.focus_distance.map(|f| ck.number(&p.key("focus_distance"), f, |f| f > 0.0, "> 0"));
    let [t0, t1] = [0, 1].map(|i| ck.number(&p.key("shutter").index(i), c.shutter[i], |_| true, "a number"));
    if t1 < t0 {
        ck.error(&p.key("shutter"), format!("must be [t0, t1] with t0 ≤ t1, got [{t0}, {t1}]"));
    }
    if let Some(cam) = &mut camera {
        cam.aperture = aperture;
        cam.focus_distance = focus.unwrap_or(cam.focus_distance);
        cam.shutter = [t0, t1];
    }
    camera
}

fn settings(ck: &mut Checker, spec: &SceneSpec, p: &JsonPath) -> Settings {
    let s = &spec.settings;
    if s.max_depth > MAX_DEPTH_LIMIT {
        ck.error(&p.key("max_depth"), format!("must be at most {MAX_DEPTH_LIMIT}, got {}", s.max_depth));
    }
    if !(1..=crate::scene::spec::MAX_SAMPLES).contains(&s.samples_per_pixel) {
        ck.error(
            &p.key("samples_per_pixel"),
            format!("must be between 1 and {}, got {}", crate::scene::spec::MAX_SAMPLES, s.samples_per_pixel),
        );
    }
    Settings {
        max_depth: s.max_depth,
        cutoff: ck.unit(&p.key("cutoff"), s.cutoff),
        samples_per_pixel: s.samples_per_pixel.max(1),
        sampler: s.sampler,
        ray_budget: crate::limits::ray_budget(s.ray_budget)
            .map_err(|m| ck.error(&p.key("ray_budget"), m))
            .unwrap_or(crate::limits::DEFAULT_RAY_BUDGET),
    }
}

fn material(ck: &mut Checker, m: &MaterialSpec, p: &JsonPath) -> Material {
    let d = Material::default();
    Material {
        name: None,
        color: m.color.map_or(d.color, |c| ck.color(&p.key("color"), c)),
        ambient: m.ambient.map_or(d.ambient, |x| ck.non_negative(&p.key("ambient"), x)),
        diffuse: m.diffuse.map_or(d.diffuse, |x| ck.non_negative(&p.key("diffuse"), x)),
        specular: m.specular.map_or(d.specular, |x| ck.non_negative(&p.key("specular"), x)),
        shininess: m.shininess.map_or(d.shininess, |x| ck.non_negative(&p.key("shininess"), x)),
        reflective: m.reflective.map_or(d.reflective, |x| ck.unit(&p.key("reflective"), x)),
        transparency: m.transparency.map_or(d.transparency, |x| ck.unit(&p.key("transparency"), x)),
        ior: m.ior.map_or(d.ior, |x| ck.number(&p.key("ior"), x, |x| x > 0.0, "> 0")),
        roughness: m.roughness.map_or(d.roughness, |x| ck.unit(&p.key("roughness"), x)),
        glossy: m.glossy.unwrap_or(d.glossy),
        priority: m.priority.unwrap_or(d.priority),
    }
}

fn light(ck: &mut Checker, l: &LightSpec, p: &JsonPath) -> Light {
    let (kind, allowed): (&str, &[&str]) = match l.kind {
        LightKind::Point => ("point", &[]),
        LightKind::Rect => ("rect", &["u", "v"]),
        LightKind::Sphere => ("sphere", &["radius"]),
    };
    for (field, set) in [("u", l.u.is_some()), ("v", l.v.is_some()), ("radius", l.radius.is_some())] {
        if set && !allowed.contains(&field) {
            ck.error(&p.key(field), format!("a {kind} light has no `{field}`"));
        }
    }
    for field in allowed {
        let set = match *field {
            "u" => l.u.is_some(),
            "v" => l.v.is_some(),
            _ => l.radius.is_some(),
        };
        if !set {
            ck.error(p, format!("a {kind} light needs `{field}`"));
        }
    }
    let area = match l.kind {
        LightKind::Point => LightArea::Point,
        LightKind::Rect => {
            let u = ck.vector(&p.key("u"), l.u.unwrap_or([1.0, 0.0, 0.0]));
            let v = ck.vector(&p.key("v"), l.v.unwrap_or([0.0, 0.0, 1.0]));
            if l.u.is_some()
                && l.v.is_some()
                && u.cross(v).length_squared() == 0.0
                && u.is_finite()
                && v.is_finite()
            {
                ck.error(
                    &p.key("v"),
                    format!("the edges u and v must span an area, got u = {u:?} and v = {v:?}"),
                );
            }
            LightArea::Rect { u, v }
        }
        LightKind::Sphere => LightArea::Sphere {
            radius: ck.number(&p.key("radius"), l.radius.unwrap_or(1.0), |r| r > 0.0, "> 0"),
        },
    };
    Light {
        name: l.name.clone(),
        position: ck.vector(&p.key("position"), l.position),
        color: ck.color(&p.key("color"), l.color),
        intensity: ck.non_negative(&p.key("intensity"), l.intensity),
        area,
    }
}

/// The fields each shape type takes; the others are refused, naming the type.
fn fields_of(kind: ShapeKind) -> &'static [&'static str] {
    match kind {
        ShapeKind::Sphere => &["center", "radius", "center_end"],
        ShapeKind::Plane => &["point", "normal"],
        ShapeKind::Triangle => &["vertices"],
        ShapeKind::Box => &["min", "max"],
    }
}

fn kind_name(kind: ShapeKind) -> &'static str {
    match kind {
        ShapeKind::Sphere => "sphere",
        ShapeKind::Plane => "plane",
        ShapeKind::Triangle => "triangle",
        ShapeKind::Box => "box",
    }
}

fn shape(ck: &mut Checker, o: &ObjectSpec, p: &JsonPath) -> Option<Shape> {
    let kind = kind_name(o.kind);
    let present = [
        ("center", o.center.is_some()),
        ("radius", o.radius.is_some()),
        ("center_end", o.center_end.is_some()),
        ("point", o.point.is_some()),
        ("normal", o.normal.is_some()),
        ("vertices", o.vertices.is_some()),
        ("min", o.min.is_some()),
        ("max", o.max.is_some()),
    ];
    let allowed = fields_of(o.kind);
    for (field, _) in present.iter().filter(|(f, set)| *set && !allowed.contains(f)) {
        ck.error(&p.key(field), format!("a {kind} has no `{field}` (its fields: {})", allowed.join(", ")));
    }
    let mut need = |field: &str, set: bool| {
        if !set {
            ck.error(p, format!("a {kind} needs `{field}`"));
        }
        set
    };
    let shape = match o.kind {
        ShapeKind::Sphere => {
            let (has_c, has_r) = (need("center", o.center.is_some()), need("radius", o.radius.is_some()));
            if !(has_c && has_r) {
                return None;
            }
            let center = ck.vector(&p.key("center"), o.center?);
            let radius = ck.number(&p.key("radius"), o.radius?, |r| r > 0.0, "> 0");
            let sphere = Sphere { center, radius };
            match o.center_end {
                Some(end) => {
                    let velocity = ck.vector(&p.key("center_end"), end) - center;
                    Shape::MovingSphere(MovingSphere { start: sphere, velocity })
                }
                None => Shape::Sphere(sphere),
            }
        }
        ShapeKind::Plane => {
            if !need("normal", o.normal.is_some()) {
                return None;
            }
            let point = ck.vector(&p.key("point"), o.point.unwrap_or([0.0; 3]));
            let normal = ck.direction(&p.key("normal"), o.normal?);
            Shape::Plane(Plane { point, normal })
        }
        ShapeKind::Triangle => {
            if !need("vertices", o.vertices.is_some()) {
                return None;
            }
            let vs = o.vertices?;
            let vp = p.key("vertices");
            let vertices = [0, 1, 2].map(|i| ck.vector(&vp.index(i), vs[i]));
            let triangle = Triangle { vertices };
            if triangle.normal().is_none() && vertices.iter().all(|v| v.is_finite()) {
                ck.warnings.push(Problem {
                    path: vp,
                    message: "the triangle is degenerate (zero area) and will never be hit".into(),
                });
            }
            Shape::Triangle(triangle)
        }
        ShapeKind::Box => {
            let (has_min, has_max) = (need("min", o.min.is_some()), need("max", o.max.is_some()));
            if !(has_min && has_max) {
                return None;
            }
            let min = ck.vector(&p.key("min"), o.min?);
            let max = ck.vector(&p.key("max"), o.max?);
            if let Some(axis) = (0..3).find(|&a| max[a] <= min[a]) {
                ck.error(
                    &p.key("max"),
                    format!(
                        "must exceed min on every axis; on axis {} max is {} and min is {}",
                        ["x", "y", "z"][axis],
                        max[axis],
                        min[axis]
                    ),
                );
            }
            Shape::Box(AaBox { min, max })
        }
    };
    Some(shape)
}
