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

mod build;
mod error;
pub mod locate;
pub mod spec;

pub use error::{Diagnostic, SceneError};
pub use spec::SceneSpec;

use crate::accel::{BVH_THRESHOLD, Bvh};
use crate::geometry::{Ray, Shape};
use crate::sampling::Sampler;
use crate::{Camera, Color, Environment, Light, Material};
use locate::{JsonPath, Segment, line_column, locate};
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
    /// The most rays one pixel may trace, over all its samples.
    pub ray_budget: u64,
}

impl Settings {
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
    /// The bounding volume hierarchy over `objects`, built when there are enough of them
    /// (see [`crate::accel`]). After changing `objects` or the shutter, call
    /// [`Scene::rebuild_acceleration`].
    pub acceleration: Option<Bvh>,
}

impl Scene {
    /// Parses and validates scene JSON. `file` names the source in error messages.
    pub fn from_json_str(src: &str, file: &str) -> Result<Scene, SceneError> {
        let name = Path::new(file).file_stem().map_or("scene".into(), |s| s.to_string_lossy());
        let spec = parse(src, file)?;
        let locate_all = |problems: Vec<build::Problem>| -> Vec<Diagnostic> {
            problems.into_iter().map(|p| diagnostic(src, file, &p.path, p.message)).collect()
        };
        let base = Path::new(file).parent().unwrap_or(Path::new(""));
        match build::build(&spec, &name, base) {
            Ok((mut scene, warnings)) => {
                scene.warnings = locate_all(warnings);
                scene.rebuild_acceleration();
                Ok(scene)
            }
            Err(problems) => Err(SceneError::Invalid(locate_all(problems))),
        }
    }

    /// Reads, parses and validates a scene file.
    pub fn from_json_file(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let src = std::fs::read_to_string(path)
            .map_err(|source| SceneError::Io { path: path.to_owned(), source })?;
        Scene::from_json_str(&src, &path.display().to_string())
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
            Err(problems) => Err(SceneError::Invalid(
                problems.into_iter().map(|p| diagnostic(&src, "<spec>", &p.path, p.message)).collect(),
            )),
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

    /// The colour of a ray that hits nothing: the environment map, or the background.
    #[inline]
    #[must_use]
    pub fn miss_color(&self, direction: glam::DVec3) -> Color {
        match &self.environment {
            Some(env) => env.lookup(direction),
            None => self.background,
        }
    }

    /// Builds (or drops) the bounding volume hierarchy for the objects as they are now: one
    /// is built from [`BVH_THRESHOLD`] bounded objects on.
    pub fn rebuild_acceleration(&mut self) {
        let bounded = self.objects.iter().filter(|o| !matches!(o.shape, Shape::Plane(_))).count();
        self.acceleration =
            (bounded >= BVH_THRESHOLD).then(|| Bvh::build(&self.objects, self.camera.shutter));
    }

    /// This scene traced by testing every object (the baseline the hierarchy is measured
    /// against).
    #[must_use]
    pub fn without_acceleration(mut self) -> Scene {
        self.acceleration = None;
        self
    }

    /// The nearest hit: object index and `t` (on equal `t`, the lower index).
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<(usize, f64)> {
        if let Some(bvh) = &self.acceleration {
            return bvh.intersect(&self.objects, ray);
        }
        let mut best: Option<(usize, f64)> = None;
        let mut probe = *ray;
        for (i, object) in self.objects.iter().enumerate() {
            if let Some(t) = object.shape.intersect(&probe) {
                probe.t_max = t;
                best = Some((i, t));
            }
        }
        best
    }

    /// Any hit before `ray.t_max` (the first object found, in object order).
    #[inline]
    #[must_use]
    pub fn occluded(&self, ray: &Ray) -> Option<(usize, f64)> {
        if let Some(bvh) = &self.acceleration {
            return bvh.occluded(&self.objects, ray);
        }
        self.objects.iter().enumerate().find_map(|(i, o)| o.shape.intersect(ray).map(|t| (i, t)))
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
        let kinds: Vec<String> =
            counts.iter().map(|(k, n)| format!("{n} {k}{}", if *n == 1 { "" } else { plural(k) })).collect();
        let (reflective, transparent) = self.materials.iter().fold((0, 0), |(r, t), m| {
            (r + usize::from(m.reflective > 0.0), t + usize::from(m.transparency > 0.0))
        });
        format!(
            "'{}': {}x{} image, {} light{}, {} object{} ({}), {} material{} ({} reflective, {} transparent), max_depth {}",
            self.name,
            self.camera.width,
            self.camera.height,
            self.lights.len(),
            if self.lights.len() == 1 { "" } else { "s" },
            self.objects.len(),
            if self.objects.len() == 1 { "" } else { "s" },
            if kinds.is_empty() { "none".into() } else { kinds.join(", ") },
            self.materials.len(),
            if self.materials.len() == 1 { "" } else { "s" },
            reflective,
            transparent,
            self.settings.max_depth,
        )
    }
}

fn plural(kind: &str) -> &'static str {
    if kind.ends_with('x') { "es" } else { "s" }
}

/// Deserialises, keeping the JSON path and position of the first error.
fn parse(src: &str, file: &str) -> Result<SceneSpec, SceneError> {
    let mut de = serde_json::Deserializer::from_str(src);
    let result: Result<SceneSpec, _> = serde_path_to_error::deserialize(&mut de);
    let spec = result.map_err(|e| {
        let path = convert_path(e.path());
        let inner = e.into_inner();
        let full = inner.to_string();
        let suffix = format!(" at line {} column {}", inner.line(), inner.column());
        let message = full.strip_suffix(&suffix).unwrap_or(&full).to_owned();
        let (line, column) = if inner.line() > 0 {
            (inner.line(), inner.column().max(1))
        } else {
            line_column(src, locate(src, &path))
        };
        SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line,
            column,
            path: path.to_string(),
            message,
        }])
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

fn diagnostic(src: &str, file: &str, path: &JsonPath, message: String) -> Diagnostic {
    let (line, column) = line_column(src, locate(src, path));
    Diagnostic { file: file.into(), line, column, path: path.to_string(), message }
}
