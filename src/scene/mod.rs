//! Scenes: loading and validating scene files, and the scene the tracer reads.
//!
//! A scene file is JSON. Every field with a sensible default may be left out; unknown
//! fields are errors, so a typo is never silently ignored. A minimal scene:
//!
//! ```json
//! {
//!   "camera": { "position": [0, 1, 5], "look_at": [0, 1, 0], "fov": 45, "width": 320, "height": 240 },
//!   "lights": [ { "position": [5, 5, 5] } ],
//!   "objects": [ { "type": "sphere", "center": [0, 1, 0], "radius": 1 } ]
//! }
//! ```
//!
//! The full format, with an example of every type, is in `docs/scene-format.md`; the
//! types themselves are in [`spec`].

mod arrays;
mod build;
pub mod decisions;
mod error;
mod file;
pub mod locate;
mod mesh;
pub mod spec;
mod unused;

pub use error::{Diagnostic, SceneError, problem_count, problems_found};
pub use file::read_regular_file;
pub use spec::SceneSpec;

use crate::accel::{Accel, AccelKind, Cost};
use crate::geometry::{Ray, Shape};
use crate::limits::{self, shorten};
use crate::sampling::Sampler;
use crate::{Camera, Color, Environment, Light, Material};
use locate::{JsonPath, Segment, line_column, locate, object_keys};
use std::path::Path;

/// The built-in scene used when no scene file is given.
pub const DEFAULT_SCENE_JSON: &str = include_str!("../../scenes/default.json");

/// The scene files (`*.json`) in `dir`, sorted by name; none if it cannot be read.
#[must_use]
pub fn scene_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// An object: a shape, a material and an optional name.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Name shown by the debugger.
    pub name: Option<String>,
    /// Geometry.
    pub shape: Shape,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// When the recursion stops, and how pixels are sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Deepest level of reflected/refracted rays; 0 is pure ray casting.
    pub max_depth: u32,
    /// Branches whose weight falls below this are not traced.
    pub cutoff: f64,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// The sampler asked for (see [`Settings::sampler`] for the one used).
    pub sampler: Option<Sampler>,
    /// The most rays one pixel may trace, over all its samples, if the scene sets it (see
    /// [`Settings::ray_budget`] for the one used).
    pub ray_budget: Option<u64>,
    /// The acceleration structure asked for (`auto`: what the scene needs).
    pub accel: crate::accel::AccelKind,
    /// Cells per axis of a uniform grid, if the scene sets them.
    pub grid_resolution: Option<[u32; 3]>,
    /// The numerical methods: the robust defaults, or naive ones for teaching.
    pub methods: crate::geometry::Methods,
    /// Adaptive sampling's tolerance, if the scene asks for it (see [`Settings::adaptive`]).
    pub tolerance: Option<f64>,
    /// Samples an adaptive pixel takes before its first error estimate, if the scene says.
    pub min_samples: Option<u32>,
    /// Shadow rays to each area light per hit (1: one per camera sample).
    pub light_samples: u32,
    /// Reflected rays per hit on a glossy surface (1: one per camera sample).
    pub glossy_samples: u32,
}

impl Settings {
    /// The most rays one pixel may trace, over all its samples: the scene's
    /// `ray_budget`, else [`crate::limits::DEFAULT_RAYS_PER_SAMPLE`] for each sample (so a
    /// `--spp` override raises it too).
    #[must_use]
    pub fn ray_budget(&self) -> u64 {
        self.ray_budget.unwrap_or_else(|| crate::limits::default_ray_budget(self.samples_per_pixel))
    }

    /// The sampler used: the one asked for, else `regular` for one sample (the pixel
    /// centre, exactly as a Whitted tracer does) and `stratified` for more.
    #[must_use]
    pub fn sampler(&self) -> Sampler {
        self.sampler.unwrap_or(if self.samples_per_pixel <= 1 {
            Sampler::Regular
        } else {
            Sampler::Stratified
        })
    }

    /// Adaptive sampling, when the scene sets a `tolerance` and takes more than one sample
    /// per pixel: [`Adaptive::min_samples`] is the scene's (default
    /// [`DEFAULT_MIN_SAMPLES`](crate::sampling::adaptive::DEFAULT_MIN_SAMPLES)), at most
    /// the sample count.
    #[must_use]
    pub fn adaptive(&self) -> Option<crate::sampling::Adaptive> {
        let tolerance = self.tolerance?;
        (self.samples_per_pixel > 1).then(|| crate::sampling::Adaptive {
            tolerance,
            min_samples: self
                .min_samples
                .unwrap_or(crate::sampling::adaptive::DEFAULT_MIN_SAMPLES)
                .clamp(2, self.samples_per_pixel),
        })
    }

    /// Why these settings cannot sample adaptively, if they cannot: the `regular` grid
    /// fills its rows in order, so stopping after its first samples would see only the top
    /// of the pixel.
    #[must_use]
    pub fn adaptive_conflict(&self) -> Option<String> {
        (self.adaptive().is_some() && self.sampler() == Sampler::Regular).then(|| {
            "adaptive sampling (a tolerance) needs the random, stratified or sobol sampler: \
             the regular grid's first samples are its top rows, so a pixel that stops early \
             would be biased"
                .to_string()
        })
    }
}

/// A validated scene, ready to trace.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Name, from the file's `name` or its file stem.
    pub name: String,
    /// The camera (also holds the image size).
    pub camera: Camera,
    /// Colour of rays that hit nothing.
    pub background: Color,
    /// Recursion settings.
    pub settings: Settings,
    /// What rays that hit nothing see instead of `background`.
    pub environment: Option<Environment>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Materials: named ones in name order, then inline ones.
    pub materials: Vec<Material>,
    /// Objects, in file order (their index is the object id in ray trees).
    pub objects: Vec<Object>,
    /// Problems that do not stop rendering (a degenerate triangle, say).
    pub warnings: Vec<Diagnostic>,
    /// The acceleration structure over `objects` that `settings.accel` asks for (see
    /// [`crate::accel`]). After changing `objects`, the shutter or `settings.accel`, call
    /// [`Scene::rebuild_acceleration`].
    pub acceleration: Accel,
    /// The OBJ files its meshes were read from.
    pub mesh_files: Vec<std::path::PathBuf>,
}

impl Scene {
    /// Parses and validates scene JSON. `file` names the source in error messages.
    ///
    /// A leading UTF-8 byte-order mark is skipped (lines and columns are counted without
    /// it, as editors show them). A material name defined twice in `materials` is an
    /// error at its second definition; serde alone would keep the last silently.
    pub fn from_json_str(src: &str, file: &str) -> Result<Scene, SceneError> {
        let src = src.strip_prefix('\u{feff}').unwrap_or(src);
        // A file's name may hold what a name may not (an escape sequence, a direction
        // override): shown as escapes, both as the scene's default name and in messages.
        let raw_file = file;
        let file = &*crate::limits::escaped(file);
        let name = Path::new(file).file_stem().map_or("scene".into(), |s| s.to_string_lossy());
        // Locating a problem scans the source, so only the first ones are located and the
        // rest are counted: 20,000 copies of a bad object stay a quick, readable answer.
        let locate_all = |problems: Vec<build::Problem>| -> Vec<Diagnostic> {
            let total = problems.len();
            let max = crate::limits::MAX_DIAGNOSTICS;
            let mut located: Vec<Diagnostic> =
                problems.iter().take(max).map(|p| diagnostic(src, file, p)).collect();
            // In the order of the file, as a reader goes through it.
            located.sort_by_key(|d| (d.line, d.column));
            if total > max {
                located.push(Diagnostic::not_shown(file, total - max));
            }
            located
        };
        let base = Path::new(raw_file).parent().unwrap_or(Path::new(""));
        let spec = parse(src, file)?;
        let mut diagnostics = duplicate_materials(src, file);
        match build::build(&spec, &name, base) {
            Ok((mut scene, warnings)) if diagnostics.is_empty() => {
                scene.warnings = locate_all(warnings);
                scene.rebuild_acceleration();
                Ok(scene)
            }
            Ok(_) => Err(SceneError::Invalid(diagnostics)),
            Err(problems) => {
                diagnostics.extend(locate_all(problems));
                Err(SceneError::Invalid(diagnostics))
            }
        }
    }

    /// Reads, parses and validates a scene file.
    ///
    /// Only a regular file of at most [`MAX_SCENE_BYTES`](limits::MAX_SCENE_BYTES) is read
    /// (see [`read_regular_file`]); anything else is a [`SceneError::Io`]. Text that is not
    /// UTF-8 is an error at the line and column of the first bad byte.
    pub fn from_json_file(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let bytes = read_regular_file(path, limits::MAX_SCENE_BYTES)
            .map_err(|cause| SceneError::Io { path: path.to_owned(), cause })?;
        let file = path.display().to_string();
        let src = utf8(bytes, &file)?;
        Scene::from_json_str(&src, &file)
    }

    /// Validates a scene written in code. Errors carry the JSON path but no position.
    pub fn from_spec(spec: &SceneSpec) -> Result<Scene, SceneError> {
        let src = serde_json::to_string_pretty(spec).unwrap_or_default();
        let name = spec.name.as_deref().unwrap_or("scene");
        match build::build(spec, name, Path::new("")) {
            Ok((mut scene, _)) => {
                scene.rebuild_acceleration();
                Ok(scene)
            }
            Err(problems) => {
                Err(SceneError::Invalid(problems.iter().map(|p| diagnostic(&src, "<spec>", p)).collect()))
            }
        }
    }

    /// The built-in default scene (`scenes/default.json`, embedded in the binary).
    #[must_use]
    pub fn builtin_default() -> Scene {
        Scene::from_json_str(DEFAULT_SCENE_JSON, "<built-in default>")
            .expect("the embedded default scene is valid (checked by a test)")
    }

    /// This scene with another image size; the vertical field of view is kept.
    #[must_use]
    pub fn with_image_size(mut self, width: u32, height: u32) -> Scene {
        self.camera = self.camera.with_size(width, height);
        self
    }

    /// The files the scene was made from besides the scene file itself (its environment
    /// image, its meshes' OBJ files), which no output of a run may replace.
    #[must_use]
    pub fn input_files(&self) -> Vec<std::path::PathBuf> {
        let environment = self.environment.iter().filter_map(|e| e.source.clone());
        environment.chain(self.mesh_files.iter().cloned()).collect()
    }

    /// The colour of a ray that hits nothing: the environment map, or the background.
    #[inline]
    #[must_use]
    pub fn miss_color(&self, direction: glam::DVec3) -> Color {
        match &self.environment {
            Some(env) => env.lookup(direction),
            None => self.background,
        }
    }

    /// Builds the acceleration structure `settings.accel` asks for over the objects as they
    /// are now.
    pub fn rebuild_acceleration(&mut self) {
        let shutter = self.camera.shutter;
        let bounds: Vec<_> = self.objects.iter().map(|o| o.shape.bounds(shutter)).collect();
        self.acceleration = Accel::build(self.settings.accel, &bounds, self.settings.grid_resolution);
    }

    /// This scene with another acceleration structure (the image is the same).
    #[must_use]
    pub fn with_accel(mut self, kind: AccelKind) -> Scene {
        self.settings.accel = kind;
        self.rebuild_acceleration();
        self
    }

    /// This scene traced by testing every object (the baseline structures are measured
    /// against).
    #[must_use]
    pub fn without_acceleration(self) -> Scene {
        self.with_accel(AccelKind::None)
    }

    /// The nearest hit: object index and `t` (on equal `t`, the lower index).
    ///
    /// Hits farther than [`MAX_RAY_DISTANCE`](limits::MAX_RAY_DISTANCE) are ignored: a
    /// plane tilted by 1e-300 from a ray meets it 1e300 away, and points so far out would
    /// overflow what is computed from them. Every scene the limits accept ends well inside.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<(usize, f64)> {
        self.intersect_counted(ray, &mut ())
    }

    /// [`Scene::intersect`], reporting the work to `cost`.
    #[inline]
    pub fn intersect_counted<C: Cost>(&self, ray: &Ray, cost: &mut C) -> Option<(usize, f64)> {
        let ray = &within_reach(ray);
        let objects = &self.objects;
        let methods = self.settings.methods;
        if !methods.default_tests() {
            return self
                .acceleration
                .intersect(ray, cost, |i, r| objects[i].shape.intersect_with(r, &methods));
        }
        self.acceleration.intersect(ray, cost, |i, r| objects[i].shape.intersect(r))
    }

    /// Any hit before `ray.t_max` (which one depends on the structure); like
    /// [`Scene::intersect`], nothing beyond [`MAX_RAY_DISTANCE`](limits::MAX_RAY_DISTANCE).
    #[inline]
    #[must_use]
    pub fn occluded(&self, ray: &Ray) -> Option<(usize, f64)> {
        self.occluded_counted(ray, &mut ())
    }

    /// [`Scene::occluded`], reporting the work to `cost`.
    #[inline]
    pub fn occluded_counted<C: Cost>(&self, ray: &Ray, cost: &mut C) -> Option<(usize, f64)> {
        let ray = &within_reach(ray);
        let objects = &self.objects;
        let methods = self.settings.methods;
        if !methods.default_tests() {
            return self
                .acceleration
                .occluded(ray, cost, |i, r| objects[i].shape.intersect_with(r, &methods));
        }
        self.acceleration.occluded(ray, cost, |i, r| objects[i].shape.intersect(r))
    }

    /// How the debugger names an object: its name, or its type and index.
    #[must_use]
    pub fn object_label(&self, index: usize) -> String {
        match self.objects.get(index) {
            Some(Object { name: Some(n), .. }) => format!("'{n}'"),
            Some(o) => format!("{} #{index}", o.shape.type_name()),
            None => format!("object #{index}"),
        }
    }

    /// A one-line summary of what the scene holds, as `rayscope check` prints it.
    #[must_use]
    pub fn summary(&self) -> String {
        let mut counts = std::collections::BTreeMap::<&str, usize>::new();
        for o in &self.objects {
            *counts.entry(o.shape.type_name()).or_default() += 1;
        }
        let kinds: Vec<String> = counts.iter().map(|(k, n)| limits::counted(*n as u64, k)).collect();
        let (reflective, transparent) = self.materials.iter().fold((0, 0), |(r, t), m| {
            (r + usize::from(m.reflective > 0.0), t + usize::from(m.transparency > 0.0))
        });
        format!(
            "'{}': {}x{} image, {}, {} ({}), {} ({} reflective, {} transparent), max_depth {}",
            self.name,
            self.camera.width,
            self.camera.height,
            limits::counted(self.lights.len() as u64, "light"),
            limits::counted(self.objects.len() as u64, "object"),
            if kinds.is_empty() { "none".into() } else { kinds.join(", ") },
            limits::counted(self.materials.len() as u64, "material"),
            reflective,
            transparent,
            self.settings.max_depth,
        )
    }
}

/// `ray` with hits beyond [`limits::MAX_RAY_DISTANCE`] ignored.
#[inline]
fn within_reach(ray: &Ray) -> Ray {
    Ray { t_max: ray.t_max.min(limits::MAX_RAY_DISTANCE), ..*ray }
}

/// Deserialises, keeping the JSON path and position of the first error.
fn parse(src: &str, file: &str) -> Result<SceneSpec, SceneError> {
    // serde would read an object's fields from an array by position; the format has none.
    if let Some(path) = arrays::first_array_for_object(src) {
        let (line, column) = line_column(src, locate(src, &path));
        return Err(SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line,
            column,
            path: path.to_string(),
            message: "expected an object ({ \"key\": value, … }), found an array".into(),
        }]));
    }
    let mut de = serde_json::Deserializer::from_str(src);
    let result: Result<SceneSpec, _> = serde_path_to_error::deserialize(&mut de);
    let spec = result.map_err(|e| {
        let path = convert_path(e.path());
        let inner = e.into_inner();
        let full = inner.to_string();
        let suffix = format!(" at line {} column {}", inner.line(), inner.column());
        let message = full.strip_suffix(&suffix).unwrap_or(&full).to_owned();
        // A wrong number of elements is found at the end of the array: point at its start.
        let counted = message.starts_with("expected ") && message.contains(", got ");
        let (line, column) = if inner.line() > 0 && !counted {
            (inner.line(), inner.column().max(1))
        } else {
            line_column(src, locate(src, &path))
        };
        // The whole text as JSON, read once for the messages and the part-by-part pass.
        let whole = serde_json::from_str::<serde_json::Value>(src);
        let message = match not_a_json_number(src, line, column) {
            Some(word) if message == "expected value" || message == "invalid number" => {
                format!("{word} is not a JSON number: write a finite number")
            }
            _ => worded(&as_written(&message, src, line, column), &path, whole.as_ref().ok()),
        };
        let first = Diagnostic { file: file.into(), line, column, path: path.to_string(), message };
        let (mut all, hidden) = other_type_errors(src, file, &first, whole);
        all.push(first);
        all.sort_by_key(|d| (d.line, d.column));
        if hidden > 0 {
            all.push(Diagnostic::not_shown(file, hidden));
        }
        SceneError::Invalid(all)
    })?;
    // Trailing garbage after the document is an error too.
    de.end().map_err(|e| {
        SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line: e.line(),
            column: e.column(),
            path: "(root)".into(),
            message: "unexpected text after the end of the scene".into(),
        }])
    })?;
    Ok(spec)
}

/// After the first error of type or shape, the others: each top-level entry, each light,
/// material and object deserialised on its own, so that `check` lists every part that is
/// wrong rather than stopping at the first. Empty when the text is not valid JSON (there is
/// then no telling where one part ends). The checks of values (ranges, names) need the
/// whole scene, so they run once these are fixed.
///
/// As for the checks of values, only the first [`limits::MAX_DIAGNOSTICS`] are located
/// (locating scans the source); the second value is how many more there are.
fn other_type_errors(
    src: &str,
    file: &str,
    first: &Diagnostic,
    whole: serde_json::Result<serde_json::Value>,
) -> (Vec<Diagnostic>, usize) {
    use serde_json::{Map, Value};
    let whole = match whole {
        Ok(whole) => whole,
        // Too deep to read as a whole (serde_json stops at 128 levels, to keep its stack):
        // say so, rather than let the count look complete.
        Err(e) if e.to_string().starts_with("recursion limit exceeded") => {
            let note = Diagnostic {
                file: file.into(),
                line: e.line(),
                column: e.column(),
                path: "(root)".into(),
                message: "arrays and objects nest more than 127 levels deep here, so the rest of the \
                          file was not checked part by part: there may be more problems once the ones \
                          above are fixed"
                    .into(),
            };
            let said = first.message.starts_with("recursion limit exceeded");
            return (if said { Vec::new() } else { vec![note] }, 0);
        }
        Err(_) => return (Vec::new(), 0),
    };
    let Value::Object(root) = whole.clone() else { return (Vec::new(), 0) };
    let mut out: Vec<Diagnostic> = Vec::new();
    let mut hidden = 0;
    let mut probe = |value: Value, index: Option<usize>| {
        let Err(e) = serde_path_to_error::deserialize::<_, SceneSpec>(value) else { return };
        let mut path = convert_path(e.path());
        // The probe held one element: its index in the file is `index`.
        if let (Some(i), Some(Segment::Index(_))) = (index, path.0.get(1)) {
            path.0[1] = Segment::Index(i);
        }
        let shown = path.to_string();
        if shown == first.path || out.iter().any(|d| d.path == shown) {
            return;
        }
        if out.len() + 1 >= limits::MAX_DIAGNOSTICS {
            hidden += 1;
            return;
        }
        let (line, column) = line_column(src, locate(src, &path));
        out.push(Diagnostic {
            file: file.into(),
            line,
            column,
            path: shown,
            message: worded(&e.into_inner().to_string(), &path, Some(&whole)),
        });
    };
    let one = |key: &str, value: Value| Value::Object(Map::from_iter([(key.to_owned(), value)]));
    for (key, value) in root {
        match (key.as_str(), value) {
            ("objects" | "lights", Value::Array(items)) => {
                for (i, item) in items.into_iter().enumerate() {
                    probe(one(&key, Value::Array(vec![item])), Some(i));
                }
            }
            ("materials", Value::Object(materials)) => {
                for (name, material) in materials {
                    probe(one(&key, one(&name, material)), None);
                }
            }
            (_, value) => probe(one(&key, value), None),
        }
    }
    (out, hidden)
}

/// serde's `unknown field` of an object lists the fields of every object type, as one Rust
/// type holds them all: this keeps those of the object's own `type` (with the fields every
/// object has), so that the list, and the "did you mean" chosen from it, fit the object.
/// Any other message, or an object whose type cannot be read, is left as it is.
fn for_object_type(message: &str, path: &JsonPath, root: Option<&serde_json::Value>) -> String {
    const EXPECTED: &str = ", expected one of ";
    let (Some(root), [Segment::Key(list), Segment::Index(i), Segment::Key(_)]) = (root, path.0.as_slice())
    else {
        return message.to_owned();
    };
    let (Some(at), true, "objects") =
        (message.find(EXPECTED), message.starts_with("unknown field `"), list.as_str())
    else {
        return message.to_owned();
    };
    let kind = root.get("objects").and_then(|o| o.get(*i)).and_then(|o| o.get("type")).cloned();
    let Some(kind) = kind.and_then(|k| serde_json::from_value::<spec::ShapeKind>(k).ok()) else {
        return message.to_owned();
    };
    let fields: Vec<String> =
        ["type", "name", "material"].iter().chain(build::fields_of(kind)).map(|f| format!("`{f}`")).collect();
    format!("{}{EXPECTED}{} (the fields of a {})", &message[..at], fields.join(", "), build::kind_name(kind))
}

/// The words of a type error at `path`: [`tidy`]'s, with the fields of an object's own type
/// for an unknown field, and a whole number's own range where serde knows only its type's.
fn worded(message: &str, path: &JsonPath, root: Option<&serde_json::Value>) -> String {
    with_field_range(tidy(&for_object_type(message, path, root)), path)
}

/// A whole number refused for its type's range (`-5` as a `u32`: "from 0 to 4294967295")
/// is told its field's range instead, as the value check would: "must be between 1 and
/// 16384 pixels".
fn with_field_range(message: String, path: &JsonPath) -> String {
    const TYPE_RANGE: &str = "expected a whole number from 0 to ";
    let (Some(at), Some(range)) = (message.find(TYPE_RANGE), build::whole_number_range(&path.to_string()))
    else {
        return message;
    };
    let digits = at + TYPE_RANGE.len();
    let end = message[digits..].find(|c: char| !c.is_ascii_digit()).map_or(message.len(), |e| digits + e);
    format!("{}expected a whole number, and this field {range}{}", &message[..at], &message[end..])
}

/// A serde message with what it echoes from the file made short: numbers between
/// backticks are printed by [`limits::fmt_number`] (serde would print `1e308` with 309
/// digits), and long quoted text is shortened by [`shorten`].
fn tidy(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(512));
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest.as_bytes()[open];
        let body = &rest[open + 1..];
        let close = match quote {
            b'`' => body.find('`'),
            _ => closing_quote(body),
        };
        let Some(close) = close else { break };
        let quoted = &body[..close];
        out.push_str(&rest[..=open]);
        match quoted.parse::<f64>() {
            Ok(x) if quote == b'`' && quoted.bytes().any(|b| b.is_ascii_digit()) => {
                out.push_str(&limits::fmt_number(x));
            }
            _ => out.push_str(&shorten(quoted)),
        }
        out.push(char::from(quote));
        rest = &body[close + 1..];
    }
    out.push_str(rest);
    plain_words(&out)
}

/// serde's words for a number, or for what stands where a value should, put by what the
/// file has at 1-based `line` and `column` (where serde stopped, just after it):
/// - a whole number written `640.0` or `6.4e2` is "written with a fraction or exponent",
///   and one with too many digits is "out of range": serde reads both as floating point and
///   prints them alike;
/// - a number beyond the range of `f64` (`1e400`) is named;
/// - a comment (`//`, `/*`) is said to be one: JSON has none.
fn as_written(message: &str, src: &str, line: usize, column: usize) -> String {
    let Some(text) = src.lines().nth(line.saturating_sub(1)) else { return message.to_owned() };
    // serde's column is that of the last character it read (1-based).
    let end = text.char_indices().nth(column).map_or(text.len(), |(i, _)| i);
    let number_char = |c: char| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-');
    let before = &text[..end];
    let start = before.rfind(|c: char| !number_char(c)).map_or(0, |i| i + 1);
    let token = &before[start..];
    const FLOAT: &str = "invalid type: floating point `";
    if let Some(at) = message.find(FLOAT)
        && token.bytes().any(|b| b.is_ascii_digit())
    {
        let tail = &message[at + FLOAT.len()..];
        let tail = &tail[tail.find('`').map_or(tail.len(), |i| i + 1)..];
        let words = if token.contains(['.', 'e', 'E']) && token != "-0" {
            // Not between backticks: the message's numbers there are printed short, as 640.
            format!(
                "invalid type: the number {} has a fraction or exponent (write the whole number \
                 without one)",
                shorten(token)
            )
        } else if token.trim_start_matches('-').trim_start_matches('0').is_empty() {
            "invalid type: negative zero `-0`".to_owned()
        } else {
            format!("invalid type: whole number out of range, {}", shorten(token))
        };
        return format!("{}{words}{tail}", &message[..at]);
    }
    if message == "number out of range" && token.bytes().any(|b| b.is_ascii_digit()) {
        return format!(
            "the number {} is out of range: numbers must be within ±1.7976931348623157e308",
            shorten(token)
        );
    }
    let after = text[end.saturating_sub(1).min(text.len())..].trim_start();
    if (message == "expected value" || message.starts_with("key must be a string"))
        && (after.starts_with("//") || after.starts_with("/*") || before.trim_end().ends_with('/'))
    {
        return format!("{message}: this looks like a comment, and JSON has no comments (remove it)");
    }
    // serde_json's words for a value of the wrong kind where it reads a name of a closed set
    // (an object's `type`, `accel`, `sampler`): there is a value, just not a string.
    if message == "expected value" {
        let found = match after.chars().next() {
            Some('0'..='9' | '-') => "a number",
            Some('t' | 'f') => "true or false",
            Some('n') => "null",
            Some('[') => "an array",
            Some('{') => "an object",
            _ => return message.to_owned(),
        };
        return format!("expected one of this field's names, as a string in quotes, found {found}");
    }
    message.to_owned()
}

/// `NaN` or `Infinity` (as JavaScript writes them) at 1-based `line` and `column` of
/// `src`: JSON has no such numbers, and serde only says it expected a value there.
fn not_a_json_number(src: &str, line: usize, column: usize) -> Option<&'static str> {
    let text = src.lines().nth(line.checked_sub(1)?)?;
    // serde points at the word, or just after a sign before it.
    let at: String = text.chars().skip(column.saturating_sub(2)).take(10).collect();
    let at = at.trim_start_matches([' ', ':', ',', '[', '-', '+']);
    ["NaN", "Infinity", "nan", "inf"]
        .into_iter()
        .find(|w| at.starts_with(w))
        .map(|w| if w.starts_with('N') || w.starts_with('n') { "NaN" } else { "Infinity" })
}

/// serde's words for what it expected, in the scene format's terms: `struct CameraSpec`
/// is "an object", `u32` a whole number in its range.
fn plain_words(message: &str) -> String {
    let mut out = message.to_owned();
    if let Some(at) = out.find("expected struct ") {
        let end = out[at + 16..]
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .map_or(out.len(), |e| at + 16 + e);
        out.replace_range(at..end, "expected an object");
    }
    for (from, to) in [
        ("expected u32", "expected a whole number from 0 to 4294967295"),
        ("expected u64", "expected a whole number from 0 to 18446744073709551615"),
        ("expected usize", "expected a whole number from 0 to 18446744073709551615"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected an array"),
        ("invalid type: sequence", "invalid type: array"),
        ("invalid type: map", "invalid type: object"),
    ] {
        out = out.replace(from, to);
    }
    // The end of the file, met inside something still open.
    for (from, to) in [
        ("EOF while parsing an object", "the file ends before this object is closed (a `}` is missing)"),
        ("EOF while parsing a list", "the file ends before this array is closed (a `]` is missing)"),
        ("EOF while parsing a string", "the file ends inside a string (its closing `\"` is missing)"),
        ("EOF while parsing a value", "the file ends where a value should be"),
    ] {
        out = out.replace(from, to);
    }
    // Escapes in strings. serde says "leading" of a lone trailing half too.
    const UNPAIRED: &str = "a `\\u` escape here is one half of a UTF-16 surrogate pair (`\\ud800` to \
                            `\\udfff`) without the other; write the character itself, or both halves \
                            (`\\ud83d\\ude00` is one character)";
    if out == "lone leading surrogate in hex escape" || out == "unexpected end of hex escape" {
        out = UNPAIRED.to_owned();
    } else if out == "invalid escape" {
        out = "invalid escape: after a `\\` in a string only `\"`, `\\`, `/`, `b`, `f`, `n`, `r`, `t`, \
               or `u` and four hex digits may follow"
            .to_owned();
    }
    out = with_suggestion(&out.replace("unknown variant `", "unknown value `"));
    // serde_json reads a whole number too large for 64 bits as a float: say which it is.
    const FLOAT: &str = "invalid type: floating point `";
    if let Some(at) = out.find(FLOAT) {
        let value = &out[at + FLOAT.len()..];
        let value = &value[..value.find('`').unwrap_or(value.len())];
        let words = if value == "-0" {
            "invalid type: negative zero `"
        } else if value.contains(['.', 'e', 'E']) {
            "invalid type: number with a fraction or exponent `"
        } else {
            "invalid type: whole number out of range (shown rounded) `"
        };
        out.replace_range(at..at + FLOAT.len(), words);
    }
    out
}

/// `unknown field `radiuss`, expected one of `type`, …, `radius`, …` with `(did you mean
/// `radius`?)` after the unknown name when one of the expected ones is a likely typo of it.
fn with_suggestion(message: &str) -> String {
    for lead in ["unknown field `", "unknown value `"] {
        let Some(at) = message.find(lead) else { continue };
        let after = &message[at + lead.len()..];
        let Some(end) = after.find('`') else { continue };
        let (unknown, rest) = (&after[..end], &after[end + 1..]);
        let candidates = rest.split('`').skip(1).step_by(2);
        let best = candidates
            .map(|c| (strsim::damerau_levenshtein(&unknown.to_lowercase(), &c.to_lowercase()), c))
            .min_by_key(|(d, _)| *d);
        // At most two edits, and fewer than the name has letters (`x` is no typo of `y`).
        if let Some((d, c)) = best.filter(|(d, _)| *d <= 2 && *d < unknown.chars().count()) {
            let hint = if d == 0 { format!(" (write it `{c}`)") } else { format!(" (did you mean `{c}`?)") };
            return format!("{}{lead}{unknown}`{hint}{rest}", &message[..at]);
        }
    }
    message.to_owned()
}

/// The byte offset of the `"` that closes a Debug-escaped string whose body is `s`.
fn closing_quote(s: &str) -> Option<usize> {
    let mut escaped = false;
    for (i, c) in s.char_indices() {
        match c {
            _ if escaped => escaped = false,
            '\\' => escaped = true,
            '"' => return Some(i),
            _ => {}
        }
    }
    None
}

/// The text of a scene file, or an error at the first byte that is not UTF-8.
fn utf8(bytes: Vec<u8>, file: &str) -> Result<String, SceneError> {
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let valid = std::str::from_utf8(&bytes[..offset]).unwrap_or_default();
        let valid = valid.strip_prefix('\u{feff}').unwrap_or(valid);
        let (line, column) = line_column(valid, valid.len());
        SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line,
            column,
            path: "(root)".into(),
            message: format!(
                "the file is not UTF-8 text: byte 0x{:02X} at byte offset {offset} is not valid UTF-8",
                bytes[offset]
            ),
        }])
    })
}

/// A material name defined twice in `materials`, at each later definition.
fn duplicate_materials(src: &str, file: &str) -> Vec<Diagnostic> {
    let materials = JsonPath::default().key("materials");
    let mut first = std::collections::HashMap::new();
    let mut found = Vec::new();
    for (name, offset) in object_keys(src, &materials) {
        match first.get(&name) {
            None => {
                first.insert(name, offset);
            }
            Some(_) if found.len() >= crate::limits::MAX_DIAGNOSTICS => break,
            Some(&at) => {
                let (line, column) = line_column(src, offset);
                let (first_line, first_column) = line_column(src, at);
                found.push(Diagnostic {
                    file: file.into(),
                    line,
                    column,
                    path: materials.key(&name).to_string(),
                    message: format!("defined twice (first at line {first_line}, column {first_column})"),
                });
            }
        }
    }
    found
}

fn convert_path(path: &serde_path_to_error::Path) -> JsonPath {
    use serde_path_to_error::Segment as S;
    JsonPath(
        path.iter()
            .filter_map(|s| match s {
                S::Seq { index } => Some(Segment::Index(*index)),
                S::Map { key } => Some(Segment::Key(key.clone())),
                S::Enum { variant } => Some(Segment::Key(variant.clone())),
                S::Unknown => None,
            })
            .collect(),
    )
}

/// A problem located in `src`; one that refers to another place (a name used twice) says
/// where that is.
fn diagnostic(src: &str, file: &str, problem: &build::Problem) -> Diagnostic {
    let (line, column) = line_column(src, locate(src, &problem.path));
    let mut message = problem.message.clone();
    if let Some(other) = &problem.first {
        let (l, c) = line_column(src, locate(src, other));
        message.push_str(&format!(" (first at {other}, line {l}, column {c})"));
    }
    Diagnostic { file: file.into(), line, column, path: problem.path.to_string(), message }
}
