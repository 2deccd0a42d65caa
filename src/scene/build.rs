//! Validation: from a [`SceneSpec`] (what the file says) to a [`Scene`] (what is traced).
//! Every problem is collected with its JSON path, so one run reports them all.
//!
//! Every number is checked against its range in [`crate::limits`], so that nothing derived
//! from an accepted scene (a colour, a ray, a hit) can overflow; a value out of range is
//! reported once, at its own path, and nothing derived from it is checked (no misleading
//! second error).

use super::locate::JsonPath;
use super::mesh::{ObjSource, Transform};
use super::spec::{
    LightKind, LightSpec, MaterialRef, MaterialSpec, ObjectSpec, ScaleSpec, SceneSpec, ShapeKind, Vec3Spec,
};
use super::{Object, Scene, Settings};
use crate::geometry::{AaBox, MovingSphere, Plane, Shape, Sphere, Triangle};
use crate::light::{Light, LightArea};
use crate::limits::{self, fmt_names, fmt_number, fmt_vector, shorten};
use crate::{Camera, Color, Environment, Material};
use glam::DVec3;
use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::path::{Path, PathBuf};

/// A problem before it is located in the source.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    /// Where it is.
    pub path: JsonPath,
    /// What is wrong.
    pub message: String,
    /// For a name used twice: where it was used first.
    pub first: Option<JsonPath>,
}

/// A check of one number: the value, or a message saying its range.
type Rule = fn(f64) -> Result<f64, String>;

#[derive(Default)]
struct Checker {
    problems: Vec<Problem>,
    warnings: Vec<Problem>,
}

impl Checker {
    fn error(&mut self, path: &JsonPath, message: impl Into<String>) {
        self.problems.push(Problem { path: path.clone(), message: message.into(), first: None });
    }

    /// The value if `result` holds one; otherwise its message is reported at `path`.
    fn check<T>(&mut self, path: &JsonPath, result: Result<T, String>) -> Option<T> {
        result.map_err(|message| self.error(path, message)).ok()
    }

    /// `x` checked by `rule` (returned as it is either way: the scene is not built when
    /// anything was reported).
    fn number(&mut self, path: &JsonPath, x: f64, rule: Rule) -> f64 {
        self.check(path, rule(x)).unwrap_or(x)
    }

    /// Each component checked by `rule`, at its index; `None` if any is out of range.
    fn components(&mut self, path: &JsonPath, v: Vec3Spec, rule: Rule) -> Option<DVec3> {
        let ok = (0..3).filter(|&i| self.check(&path.index(i), rule(v[i])).is_some()).count() == 3;
        ok.then(|| DVec3::from_array(v))
    }

    fn point(&mut self, path: &JsonPath, v: Vec3Spec) -> Option<DVec3> {
        self.components(path, v, limits::coordinate)
    }

    fn color(&mut self, path: &JsonPath, v: Vec3Spec) -> Option<Color> {
        self.components(path, v, limits::colour_component)
    }

    /// A unit vector along `v`, which must be long enough to normalise.
    fn direction(&mut self, path: &JsonPath, v: Vec3Spec) -> Option<DVec3> {
        let d = self.point(path, v)?;
        let length = d.length();
        if length == 0.0 {
            self.error(path, format!("must be a non-zero direction, got {}", fmt_vector(v)));
        } else if length < limits::MIN_DIRECTION_LENGTH {
            self.error(
                path,
                format!(
                    "must be a direction of length at least {}, got {}",
                    fmt_number(limits::MIN_DIRECTION_LENGTH),
                    fmt_vector(v)
                ),
            );
        }
        d.try_normalize().filter(|_| length >= limits::MIN_DIRECTION_LENGTH)
    }

    /// A name shown by the debugger: at most [`limits::MAX_NAME_CHARS`] characters.
    fn name(&mut self, path: &JsonPath, name: Option<&str>) {
        if let Some(name) = name {
            self.check(path, limits::name(name));
        }
    }

    /// Every name used by more than one element of the list at `list`.
    fn unique<'a>(&mut self, list: &JsonPath, names: impl Iterator<Item = Option<&'a str>>) {
        let mut first = HashMap::new();
        for (i, name) in names.enumerate() {
            let Some(name) = name else { continue };
            match first.entry(name) {
                Entry::Vacant(e) => {
                    e.insert(i);
                }
                Entry::Occupied(e) => self.problems.push(Problem {
                    path: list.index(i).key("name"),
                    message: format!("the name `{}` is used twice", shorten(name)),
                    first: Some(list.index(*e.get()).key("name")),
                }),
            }
        }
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
    ck.name(&root.key("name"), spec.name.as_deref());
    let camera = camera(&mut ck, spec, &root.key("camera"));
    let background =
        spec.background.map_or(Color::ZERO, |b| ck.color(&root.key("background"), b).unwrap_or_default());
    let settings = settings(&mut ck, spec, &root.key("settings"));
    let environment = environment(&mut ck, spec, base, &root.key("environment"));
    let lights_path = root.key("lights");
    let lights =
        spec.lights.iter().enumerate().map(|(i, l)| light(&mut ck, l, &lights_path.index(i))).collect();
    ck.unique(&lights_path, spec.lights.iter().map(|l| l.name.as_deref()));
    let (materials, objects, mesh_files) = objects(&mut ck, spec, base, &root);
    let camera = match camera {
        Some(camera) if ck.problems.is_empty() => camera,
        _ => return Err(ck.problems),
    };
    let scene = Scene {
        name: spec.name.clone().unwrap_or_else(|| name.to_owned()),
        camera,
        background,
        settings,
        environment,
        lights,
        light_numbers: Vec::new(),
        materials,
        objects: std::sync::Arc::new(objects),
        warnings: Vec::new(),
        acceleration: std::sync::Arc::new(crate::accel::Accel::List { count: 0 }),
        light_buffers: Vec::new(),
        camera_buffer: None,
        mesh_files,
    };
    let mut warnings = ck.warnings;
    warnings.extend(super::unused::warnings(spec));
    Ok((scene, warnings))
}

/// The materials (named ones first, in name order; inline ones appended as objects use
/// them), the objects (a mesh's triangles in its place) and the OBJ files read.
fn objects(
    ck: &mut Checker,
    spec: &SceneSpec,
    base: &Path,
    root: &JsonPath,
) -> (Vec<Material>, Vec<Object>, Vec<PathBuf>) {
    let mut materials = Vec::new();
    let mut by_name = HashMap::new();
    for (name, m) in &spec.materials {
        let p = root.key("materials").key(name);
        if let Err(message) = limits::name(name) {
            ck.error(&p, format!("the name {message}"));
        }
        by_name.insert(name.as_str(), materials.len());
        let mut mat = material(ck, m, &p);
        mat.name = Some(name.clone());
        materials.push(mat);
    }
    let mut default_material = None;
    let mut meshes = Meshes::default();
    let mut objects =
        match crate::memory::vec_with_capacity(spec.objects.len(), crate::memory::Needed::Objects) {
            Ok(objects) => objects,
            Err(e) => {
                ck.error(
                    &root.key("objects"),
                    format!("cannot make its {} objects: {e}", spec.objects.len()),
                );
                return (materials, Vec::new(), meshes.files);
            }
        };
    for (i, o) in spec.objects.iter().enumerate() {
        let p = root.key("objects").index(i);
        ck.name(&p.key("name"), o.name.as_deref());
        let material = match &o.material {
            Some(MaterialRef::Named(n)) => by_name.get(n.as_str()).copied().unwrap_or_else(|| {
                let known = if spec.materials.is_empty() {
                    "none are defined".into()
                } else {
                    fmt_names(spec.materials.keys().map(String::as_str))
                };
                ck.error(&p.key("material"), format!("no material named `{}` (known: {known})", shorten(n)));
                0
            }),
            Some(MaterialRef::Inline(m)) => {
                materials.push(material(ck, m, &p.key("material")));
                materials.len() - 1
            }
            None => *default_material.get_or_insert_with(|| {
                materials.push(Material::default());
                materials.len() - 1
            }),
        };
        if o.kind == ShapeKind::Mesh {
            meshes.add(ck, o, &p, base, material, &mut objects);
        } else if let Some(shape) = shape(ck, o, &p) {
            let object = Object { name: o.name.clone().into(), shape, material };
            if let Err(e) = crate::memory::push(&mut objects, object, crate::memory::Needed::Objects) {
                ck.error(&p, e.to_string());
            }
        }
    }
    ck.unique(&root.key("objects"), spec.objects.iter().map(|o| o.name.as_deref()));
    (materials, objects, meshes.files)
}

/// The meshes of a scene so far: their files and how many triangles they hold together.
#[derive(Default)]
struct Meshes {
    files: Vec<PathBuf>,
    triangles: usize,
    /// The OBJ file read last: entries that place the same file one after another read and
    /// parse it once. Only one is kept, so that a scene of many large files needs the
    /// memory of one at a time, as it did before.
    last: Option<(PathBuf, std::rc::Rc<ObjSource>)>,
}

impl Meshes {
    /// Reads the mesh `o` (at `p`) and appends its triangles to `objects`, named `NAME[i]`
    /// (`mesh[i]` without a name). Its zero-area triangles are left out with one warning.
    fn add(
        &mut self,
        ck: &mut Checker,
        o: &ObjectSpec,
        p: &JsonPath,
        base: &Path,
        material: usize,
        objects: &mut Vec<Object>,
    ) {
        if !fields(ck, o, p) {
            return;
        }
        let Some(file) = &o.file else { return };
        if file.trim().is_empty() {
            return ck.error(&p.key("file"), "must name an OBJ file (it is empty)");
        }
        let transform = transform(ck, o, p);
        let path = base.join(file);
        if !self.files.contains(&path) {
            self.files.push(path.clone());
        }
        let file_path = p.key("file");
        let source = match &self.last {
            Some((read, source)) if *read == path => std::rc::Rc::clone(source),
            _ => {
                // The file before is let go first.
                self.last = None;
                match ObjSource::read(&path) {
                    Ok(source) => {
                        let source = std::rc::Rc::new(source);
                        self.last = Some((path.clone(), std::rc::Rc::clone(&source)));
                        source
                    }
                    Err(message) => return ck.error(&file_path, message),
                }
            }
        };
        if self.triangles + source.triangles > limits::MAX_SCENE_MESH_TRIANGLES {
            return ck.error(
                &file_path,
                format!(
                    "its {} triangles would bring the scene's meshes to {}, more than the limit of {} for one scene",
                    source.triangles,
                    self.triangles + source.triangles,
                    limits::MAX_SCENE_MESH_TRIANGLES
                ),
            );
        }
        self.triangles += source.triangles;
        // A transform out of range has its own error; nothing is placed with it.
        let Some(transform) = transform else { return };
        let mesh = match source.load(&transform) {
            Ok(mesh) => mesh,
            Err(message) => {
                // Skipped lines may be why it failed (a face refers to a vertex on one).
                let skipped =
                    source.unknown.as_ref().map(|u| format!(" (note: {})", u.warning(&shorten(file))));
                return ck.error(&file_path, format!("{message}{}", skipped.unwrap_or_default()));
            }
        };
        if let Some(unknown) = &source.unknown {
            ck.warnings.push(Problem {
                path: file_path.clone(),
                message: unknown.warning(&shorten(file)),
                first: None,
            });
        }
        if mesh.degenerate > 0 {
            let total = mesh.degenerate + mesh.triangles.len();
            ck.warnings.push(Problem {
                path: p.clone(),
                message: format!(
                    "{} of the {total} triangles of {} are degenerate (zero area) and were left out",
                    mesh.degenerate,
                    shorten(file)
                ),
                first: None,
            });
        }
        let name: std::sync::Arc<str> = o.name.as_deref().unwrap_or("mesh").into();
        if let Err(e) =
            crate::memory::reserve_exact(objects, mesh.triangles.len(), crate::memory::Needed::Objects)
        {
            return ck.error(
                &file_path,
                format!("cannot place its {} triangles in the scene: {e}", mesh.triangles.len()),
            );
        }
        objects.extend(mesh.triangles.into_iter().map(|(i, triangle)| Object {
            name: super::ObjectName::InMesh {
                mesh: name.clone(),
                index: u32::try_from(i).unwrap_or(u32::MAX),
            },
            shape: Shape::Triangle(triangle),
            material,
        }));
    }
}

/// A mesh's `scale`, `rotate` and `translate`, if all are in range.
fn transform(ck: &mut Checker, o: &ObjectSpec, p: &JsonPath) -> Option<Transform> {
    let d = Transform::default();
    let translate = o.translate.map_or(Some(d.translate), |t| ck.point(&p.key("translate"), t));
    let rotate = o.rotate.map_or(Some(d.rotate), |r| ck.components(&p.key("rotate"), r, limits::rotation));
    let scale = match o.scale {
        None => Some(d.scale),
        Some(ScaleSpec::Uniform(s)) => ck.check(&p.key("scale"), limits::mesh_scale(s)).map(DVec3::splat),
        Some(ScaleSpec::Axes(v)) => ck.components(&p.key("scale"), v, limits::mesh_scale),
    };
    Some(Transform { scale: scale?, rotate: rotate?, translate: translate? })
}

fn camera(ck: &mut Checker, spec: &SceneSpec, p: &JsonPath) -> Option<Camera> {
    let c = &spec.camera;
    let position = ck.point(&p.key("position"), c.position);
    let look_at = ck.point(&p.key("look_at"), c.look_at);
    let up = ck.direction(&p.key("up"), c.up);
    let fov = ck.check(&p.key("fov"), limits::fov(c.fov));
    let width = ck.check(&p.key("width"), limits::image_side(c.width));
    let height = ck.check(&p.key("height"), limits::image_side(c.height));
    let lens = lens(ck, spec, p);
    // Nothing derived from a value out of range is checked: its own error names the cause.
    let (position, look_at) = (position?, look_at?);
    if (look_at - position).try_normalize().is_none() {
        let message = if look_at == position {
            "equals camera.position: the camera has no view direction".to_owned()
        } else {
            format!(
                "is too close to camera.position ({} away) to give a view direction",
                fmt_vector((look_at - position).to_array())
            )
        };
        ck.error(&p.key("look_at"), message);
        return None;
    }
    let Some(mut camera) = Camera::look_at(position, look_at, up?, fov?, width?, height?) else {
        ck.error(&p.key("up"), format!("{} is parallel to the view direction", fmt_vector(c.up)));
        return None;
    };
    let (aperture, focus, shutter) = lens?;
    camera.aperture = aperture;
    camera.focus_distance = focus.unwrap_or(camera.focus_distance);
    camera.shutter = shutter;
    Some(camera)
}

/// The camera's aperture, focus distance (if given) and shutter interval.
fn lens(ck: &mut Checker, spec: &SceneSpec, p: &JsonPath) -> Option<(f64, Option<f64>, [f64; 2])> {
    let c = &spec.camera;
    let aperture = ck.check(&p.key("aperture"), limits::length(c.aperture));
    let focus = c.focus_distance.map(|f| ck.check(&p.key("focus_distance"), limits::positive_length(f)));
    let shutter = p.key("shutter");
    let t0 = ck.check(&shutter.index(0), limits::time(c.shutter[0]));
    let t1 = ck.check(&shutter.index(1), limits::time(c.shutter[1]));
    let (t0, t1) = (t0?, t1?);
    if t1 < t0 {
        ck.error(
            &shutter,
            format!("must be [t0, t1] with t0 ≤ t1, got [{}, {}]", fmt_number(t0), fmt_number(t1)),
        );
        return None;
    }
    let focus = match focus {
        Some(f) => Some(f?),
        None => None,
    };
    Some((aperture?, focus, [t0, t1]))
}

/// The range of the whole-number field at `path` (`camera.width`,
/// `settings.grid_resolution[1]`) in its value check's words, "must be between 1 and 16384
/// pixels": for a type error that knows only the range of the number's type.
pub(super) fn whole_number_range(path: &str) -> Option<String> {
    let field = path.split('[').next()?;
    let words = match field {
        "camera.width" | "camera.height" => limits::image_side(0).err(),
        "settings.max_depth" => limits::max_depth(u32::MAX).err(),
        "settings.samples_per_pixel" => limits::samples(0).err(),
        "settings.min_samples" => limits::min_samples(0).err(),
        "settings.light_samples" | "settings.glossy_samples" => limits::rays_per_hit(0).err(),
        "settings.grid_resolution" => limits::grid_resolution(0).err(),
        "settings.ray_budget" => limits::ray_budget(0).err(),
        _ => None,
    }?;
    Some(words.split(", got ").next()?.to_owned())
}

fn settings(ck: &mut Checker, spec: &SceneSpec, p: &JsonPath) -> Settings {
    let s = &spec.settings;
    let settings = Settings {
        max_depth: ck.check(&p.key("max_depth"), limits::max_depth(s.max_depth)).unwrap_or(0),
        cutoff: ck.number(&p.key("cutoff"), s.cutoff, limits::fraction),
        samples_per_pixel: ck
            .check(&p.key("samples_per_pixel"), limits::samples(s.samples_per_pixel))
            .unwrap_or(1),
        sampler: s.sampler,
        ray_budget: s.ray_budget.and_then(|b| ck.check(&p.key("ray_budget"), limits::ray_budget(b))),
        accel: s.accel,
        grid_resolution: s.grid_resolution.and_then(|r| {
            let checked = r.iter().try_for_each(|&n| limits::grid_resolution(n).map(drop)).map(|()| r);
            ck.check(&p.key("grid_resolution"), checked)
        }),
        methods: crate::geometry::Methods {
            offset: s
                .offset
                .as_deref()
                .and_then(|o| ck.check(&p.key("offset"), crate::geometry::Offset::parse(o)))
                .unwrap_or_default(),
            sphere: s.sphere.unwrap_or_default(),
            triangle: s.triangle.unwrap_or_default(),
        },
        tolerance: s.tolerance.and_then(|t| ck.check(&p.key("tolerance"), limits::tolerance(t))),
        min_samples: s.min_samples.and_then(|n| ck.check(&p.key("min_samples"), limits::min_samples(n))),
        light_samples: ck.check(&p.key("light_samples"), limits::rays_per_hit(s.light_samples)).unwrap_or(1),
        glossy_samples: ck
            .check(&p.key("glossy_samples"), limits::rays_per_hit(s.glossy_samples))
            .unwrap_or(1),
    };
    if let Some(why) = settings.adaptive_conflict() {
        let key = if s.sampler.is_some() { "sampler" } else { "tolerance" };
        ck.error(&p.key(key), why);
    }
    settings
}

fn environment(ck: &mut Checker, spec: &SceneSpec, base: &Path, p: &JsonPath) -> Option<Environment> {
    let e = spec.environment.as_ref()?;
    if e.image.trim().is_empty() {
        ck.error(&p.key("image"), "must name a PNG, HDR or EXR file (it is empty)");
        return None;
    }
    let intensity = ck.number(&p.key("intensity"), e.intensity, limits::intensity);
    let rotation = ck.number(&p.key("rotation"), e.rotation, limits::rotation);
    Environment::load(&base.join(&e.image), intensity, rotation)
        .map_err(|msg| ck.error(&p.key("image"), msg))
        .ok()
}

fn material(ck: &mut Checker, m: &MaterialSpec, p: &JsonPath) -> Material {
    let d = Material::default();
    let mut number = |key: &str, x: Option<f64>, default: f64, rule: Rule| {
        x.map_or(default, |x| ck.number(&p.key(key), x, rule))
    };
    let mut material = Material {
        name: None,
        color: d.color,
        ambient: number("ambient", m.ambient, d.ambient, limits::coefficient),
        diffuse: number("diffuse", m.diffuse, d.diffuse, limits::coefficient),
        specular: number("specular", m.specular, d.specular, limits::coefficient),
        shininess: number("shininess", m.shininess, d.shininess, limits::shininess),
        reflective: number("reflective", m.reflective, d.reflective, limits::fraction),
        transparency: number("transparency", m.transparency, d.transparency, limits::fraction),
        ior: number("ior", m.ior, d.ior, limits::ior),
        roughness: number("roughness", m.roughness, d.roughness, limits::fraction),
        glossy: m.glossy.unwrap_or(d.glossy),
        priority: m.priority.unwrap_or(d.priority),
    };
    if let Some(c) = m.color {
        material.color = ck.color(&p.key("color"), c).unwrap_or_default();
    }
    material
}

fn light(ck: &mut Checker, l: &LightSpec, p: &JsonPath) -> Light {
    ck.name(&p.key("name"), l.name.as_deref());
    let (kind, allowed): (&str, &[&str]) = match l.kind {
        LightKind::Point => ("point", &[]),
        LightKind::Rect => ("rect", &["u", "v"]),
        LightKind::Sphere => ("sphere", &["radius"]),
    };
    for (field, set) in [("u", l.u.is_some()), ("v", l.v.is_some()), ("radius", l.radius.is_some())] {
        if set && !allowed.contains(&field) {
            ck.error(&p.key(field), format!("a {kind} light has no `{field}`"));
        } else if !set && allowed.contains(&field) {
            ck.error(p, format!("a {kind} light needs `{field}`"));
        }
    }
    let area = match l.kind {
        LightKind::Point => LightArea::Point,
        LightKind::Rect => rect(ck, l, p),
        LightKind::Sphere => LightArea::Sphere {
            radius: ck.number(&p.key("radius"), l.radius.unwrap_or(1.0), limits::positive_length),
        },
    };
    Light {
        name: l.name.clone(),
        position: ck.point(&p.key("position"), l.position).unwrap_or_default(),
        color: ck.color(&p.key("color"), l.color).unwrap_or_default(),
        intensity: ck.number(&p.key("intensity"), l.intensity, limits::intensity),
        area,
    }
}

/// A rect light's edges, which must span an area.
fn rect(ck: &mut Checker, l: &LightSpec, p: &JsonPath) -> LightArea {
    let (Some(u), Some(v)) = (l.u, l.v) else {
        return LightArea::Rect { u: DVec3::X, v: DVec3::Z };
    };
    match (ck.point(&p.key("u"), u), ck.point(&p.key("v"), v)) {
        (Some(eu), Some(ev)) => {
            if eu.cross(ev).length_squared() == 0.0 {
                // Edges neither zero nor parallel whose area still rounds to 0 are too small.
                // (Scaled by their largest component first: their lengths underflow too.)
                let scaled = |e: DVec3| e / e.abs().max_element();
                let tiny = eu != DVec3::ZERO
                    && ev != DVec3::ZERO
                    && scaled(eu).cross(scaled(ev)).length_squared() > 0.0;
                let why = if tiny {
                    "; they are not parallel, but so short that the area they span rounds to 0: make them longer"
                } else {
                    ""
                };
                ck.error(
                    &p.key("v"),
                    format!(
                        "the edges u and v must span an area, got u = {} and v = {}{why}",
                        fmt_vector(u),
                        fmt_vector(v)
                    ),
                );
            }
            LightArea::Rect { u: eu, v: ev }
        }
        _ => LightArea::Rect { u: DVec3::X, v: DVec3::Z },
    }
}

/// The fields each shape type takes; the others are refused, naming the type.
pub(super) fn fields_of(kind: ShapeKind) -> &'static [&'static str] {
    match kind {
        ShapeKind::Sphere => &["center", "radius", "center_end"],
        ShapeKind::Plane => &["point", "normal"],
        ShapeKind::Triangle => &["vertices"],
        ShapeKind::Box => &["min", "max"],
        ShapeKind::Mesh => &["file", "translate", "rotate", "scale"],
    }
}

pub(super) fn kind_name(kind: ShapeKind) -> &'static str {
    match kind {
        ShapeKind::Sphere => "sphere",
        ShapeKind::Plane => "plane",
        ShapeKind::Triangle => "triangle",
        ShapeKind::Box => "box",
        ShapeKind::Mesh => "mesh",
    }
}

/// Whether the object has the fields its type needs; a field of another type is reported.
fn fields(ck: &mut Checker, o: &ObjectSpec, p: &JsonPath) -> bool {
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
        ("file", o.file.is_some()),
        ("translate", o.translate.is_some()),
        ("rotate", o.rotate.is_some()),
        ("scale", o.scale.is_some()),
    ];
    let allowed = fields_of(o.kind);
    for (field, _) in present.iter().filter(|(f, set)| *set && !allowed.contains(f)) {
        ck.error(&p.key(field), format!("a {kind} has no `{field}` (its fields: {})", allowed.join(", ")));
    }
    let required: &[&str] = match o.kind {
        ShapeKind::Sphere => &["center", "radius"],
        ShapeKind::Plane => &["normal"],
        ShapeKind::Triangle => &["vertices"],
        ShapeKind::Box => &["min", "max"],
        ShapeKind::Mesh => &["file"],
    };
    let mut complete = true;
    for field in required.iter().filter(|f| !present.iter().any(|(g, set)| g == *f && *set)) {
        ck.error(p, format!("a {kind} needs `{field}`"));
        complete = false;
    }
    complete
}

/// The shape of an object other than a mesh, if its fields are all there (wrong values are
/// reported, and then the shape is built anyway: the scene is not, as there are problems).
fn shape(ck: &mut Checker, o: &ObjectSpec, p: &JsonPath) -> Option<Shape> {
    if !fields(ck, o, p) {
        return None;
    }
    Some(match o.kind {
        ShapeKind::Sphere => sphere(ck, o, p)?,
        ShapeKind::Plane => {
            let point = ck.point(&p.key("point"), o.point.unwrap_or([0.0; 3])).unwrap_or_default();
            let normal = ck.direction(&p.key("normal"), o.normal?).unwrap_or(DVec3::Y);
            Shape::Plane(Plane { point, normal })
        }
        ShapeKind::Triangle => triangle(ck, o.vertices?, &p.key("vertices")),
        ShapeKind::Box => aabox(ck, o.min?, o.max?, p),
        ShapeKind::Mesh => return None,
    })
}

fn sphere(ck: &mut Checker, o: &ObjectSpec, p: &JsonPath) -> Option<Shape> {
    let center = ck.point(&p.key("center"), o.center?).unwrap_or_default();
    let radius = ck.number(&p.key("radius"), o.radius?, limits::positive_length);
    let sphere = Sphere { center, radius };
    Some(match o.center_end {
        Some(end) => {
            let end = ck.point(&p.key("center_end"), end).unwrap_or(center);
            Shape::MovingSphere(MovingSphere { start: sphere, velocity: end - center })
        }
        None => Shape::Sphere(sphere),
    })
}

fn triangle(ck: &mut Checker, vs: [Vec3Spec; 3], p: &JsonPath) -> Shape {
    let checked = [0, 1, 2].map(|i| ck.point(&p.index(i), vs[i]));
    let triangle = Triangle { vertices: checked.map(Option::unwrap_or_default) };
    if triangle.normal().is_none() && checked.iter().all(Option::is_some) {
        ck.warnings.push(Problem {
            path: p.clone(),
            message: "the triangle is degenerate (zero area) and will never be hit".into(),
            first: None,
        });
    }
    Shape::Triangle(triangle)
}

fn aabox(ck: &mut Checker, min: Vec3Spec, max: Vec3Spec, p: &JsonPath) -> Shape {
    let (lo, hi) = (ck.point(&p.key("min"), min), ck.point(&p.key("max"), max));
    if let (Some(lo), Some(hi)) = (lo, hi)
        && let Some(axis) = (0..3).find(|&a| hi[a] <= lo[a])
    {
        ck.error(
            &p.key("max"),
            format!(
                "must exceed min on every axis; on axis {} max is {} and min is {}",
                ["x", "y", "z"][axis],
                fmt_number(hi[axis]),
                fmt_number(lo[axis])
            ),
        );
    }
    Shape::Box(AaBox { min: lo.unwrap_or_default(), max: hi.unwrap_or(DVec3::ONE) })
}
