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
mod parse;
pub mod spec;
mod unused;

pub use error::{Diagnostic, SceneError, problem_count, problems_found};
pub use file::{not_a_readable_file, read_regular_file};
pub use spec::SceneSpec;

use crate::accel::{Accel, AccelKind, Cost};
use crate::geometry::{Ray, Shape};
use crate::limits;
use crate::sampling::Sampler;
use crate::{Camera, Color, Environment, Light, Material};
use locate::{JsonPath, line_column, locate, object_keys};
use std::path::Path;
use std::sync::Arc;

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
    pub name: ObjectName,
    /// Geometry.
    pub shape: Shape,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// What the debugger calls an object: the name its entry gives it, or, for a triangle of a
/// mesh, the mesh's name and the triangle's number in it (`bunny[12]`), shared with the
/// mesh's other triangles rather than spelled out for each of a million.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum ObjectName {
    /// No name.
    #[default]
    Unnamed,
    /// The entry's `name`.
    Own(String),
    /// Triangle `index` of the mesh called `mesh`.
    InMesh {
        /// The mesh's name (`mesh` when its entry has none).
        mesh: Arc<str>,
        /// The triangle's number among the mesh's triangles (as the OBJ file lists them).
        index: u32,
    },
}

impl ObjectName {
    /// The name as the debugger shows it, if there is one.
    #[must_use]
    pub fn get(&self) -> Option<std::borrow::Cow<'_, str>> {
        match self {
            ObjectName::Unnamed => None,
            ObjectName::Own(name) => Some(std::borrow::Cow::Borrowed(name)),
            ObjectName::InMesh { mesh, index } => Some(std::borrow::Cow::Owned(format!("{mesh}[{index}]"))),
        }
    }

    /// The name as an owned string, if there is one (as ray trees record it).
    #[must_use]
    pub fn to_owned_name(&self) -> Option<String> {
        self.get().map(std::borrow::Cow::into_owned)
    }

    /// Whether the object is called `name` (without building the name).
    #[must_use]
    pub fn is(&self, name: &str) -> bool {
        match self {
            ObjectName::Unnamed => false,
            ObjectName::Own(own) => own == name,
            ObjectName::InMesh { mesh, index } => name
                .strip_prefix(&**mesh)
                .and_then(|rest| rest.strip_prefix('['))
                .and_then(|rest| rest.strip_suffix(']'))
                .is_some_and(|number| number == index.to_string()),
        }
    }
}

impl From<Option<String>> for ObjectName {
    fn from(name: Option<String>) -> ObjectName {
        name.map_or(ObjectName::Unnamed, ObjectName::Own)
    }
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

    /// Why these settings cannot sample adaptively, if they cannot: the `regular` grid has
    /// no randomness, so each batch would repeat the same points (the centres of the same
    /// strata) and the error estimate would shrink without the error doing so.
    #[must_use]
    pub fn adaptive_conflict(&self) -> Option<String> {
        (self.adaptive().is_some() && self.sampler() == Sampler::Regular).then(|| {
            "adaptive sampling (a tolerance) needs the random, stratified or sobol sampler: \
             the regular grid's batches would repeat the same points, so the spread between \
             them would say nothing about the error"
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
    /// Each light's number in the scene file, by index in `lights`, once some lights were
    /// switched off ([`Scene::with_lights_on`]); empty while `lights` is the file's list.
    /// Labels ([`Scene::light_label`]) use it, so a light keeps its number while others
    /// are off.
    pub light_numbers: Vec<usize>,
    /// Materials: named ones in name order, then inline ones.
    pub materials: Vec<Material>,
    /// Objects, in file order (their index is the object id in ray trees). Shared, like
    /// the structures below, by the scene's clones: the app and studies clone a scene for
    /// each change of a setting, and a million-triangle mesh is not copied for that. Change
    /// them through [`Arc::make_mut`] (which copies only while shared).
    pub objects: Arc<Vec<Object>>,
    /// Problems that do not stop rendering (a degenerate triangle, say).
    pub warnings: Vec<Diagnostic>,
    /// The acceleration structure over `objects` that `settings.accel` asks for (see
    /// [`crate::accel`]). After changing `objects`, the shutter or `settings.accel`, call
    /// [`Scene::rebuild_acceleration`].
    pub acceleration: Arc<Accel>,
    /// Each light's [`LightBuffer`](crate::accel::LightBuffer), by index in `lights`: built
    /// with the `wide` structure for point lights (`None` otherwise), and used by
    /// [`Scene::shadow_counted`]. A buffer that no longer matches its light (after `lights`
    /// changed) is never wrong, only unused; [`Scene::rebuild_acceleration`] rebuilds them.
    pub light_buffers: Vec<Option<Arc<crate::accel::LightBuffer>>>,
    /// The camera's [`CameraBuffer`](crate::accel::CameraBuffer), built with the `wide`
    /// structure and used by [`Scene::primary_counted`]; like the light buffers, never
    /// wrong when the camera has moved, only unused.
    pub camera_buffer: Option<Arc<crate::accel::CameraBuffer>>,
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
        Scene::from_json_str_with(src, file, None)
    }

    /// [`Scene::from_json_str`] with `accel`, if given, in place of the file's
    /// `settings.accel`: only that structure is built (not the file's first, which would
    /// need its own time and memory).
    pub fn from_json_str_with(src: &str, file: &str, accel: Option<AccelKind>) -> Result<Scene, SceneError> {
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
        let spec = match parse::parse(src, file) {
            Ok(spec) => spec,
            Err(parse::Unread { error: SceneError::Invalid(mut diagnostics), rest: Some(rest) }) => {
                // The parts that read are checked for their values in the same run, so that
                // one `check` lists the problems of both kinds; so is every material defined
                // twice (serde keeps only the last, so no part sees it).
                diagnostics = merged(file, diagnostics, duplicate_materials(src, file));
                if let Err(problems) = build::build(&rest.spec, &name, base) {
                    let own = |p: &build::Problem| !rest.paths.iter().any(|a| p.path.0.starts_with(&a.0));
                    let values: Vec<build::Problem> = problems.into_iter().filter(own).collect();
                    diagnostics = merged(file, diagnostics, locate_all(values));
                }
                return Err(SceneError::Invalid(diagnostics));
            }
            Err(unread) => return Err(unread.error),
        };
        let mut diagnostics = duplicate_materials(src, file);
        match build::build(&spec, &name, base) {
            Ok((mut scene, warnings)) if diagnostics.is_empty() => {
                scene.warnings = locate_all(warnings);
                if let Some(kind) = accel {
                    scene.settings.accel = kind;
                }
                scene
                    .try_rebuild_acceleration()
                    .map_err(|error| SceneError::OutOfMemory { file: file.to_owned(), error })?;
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
        Scene::from_json_file_with(path, None)
    }

    /// [`Scene::from_json_file`] with `accel`, if given, in place of the file's
    /// `settings.accel` (see [`Scene::from_json_str_with`]).
    pub fn from_json_file_with(
        path: impl AsRef<Path>,
        accel: Option<AccelKind>,
    ) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let bytes = read_regular_file(path, limits::MAX_SCENE_BYTES).map_err(|cause| {
            // `-` means standard input to many tools; a scene is read from a file only.
            let cause = if path == Path::new("-") && cause.kind() == std::io::ErrorKind::NotFound {
                std::io::Error::other(
                    "there is no file of that name, and a scene is not read from standard input: give the scene file's path",
                )
            } else {
                cause
            };
            SceneError::Io { path: path.to_owned(), cause }
        })?;
        let file = path.display().to_string();
        let src = utf8(bytes, &file)?;
        Scene::from_json_str_with(&src, &file, accel)
    }

    /// Validates a scene written in code. Errors carry the JSON path but no position.
    pub fn from_spec(spec: &SceneSpec) -> Result<Scene, SceneError> {
        let src = serde_json::to_string_pretty(spec).unwrap_or_default();
        let name = spec.name.as_deref().unwrap_or("scene");
        match build::build(spec, name, Path::new("")) {
            Ok((mut scene, _)) => {
                scene
                    .try_rebuild_acceleration()
                    .map_err(|error| SceneError::OutOfMemory { file: "<spec>".to_owned(), error })?;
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
        let before = self.camera.half_extent();
        self.camera = self.camera.with_size(width, height);
        // The camera buffer's cells cover the image: a new shape of image needs new ones.
        if self.camera_buffer.is_some() && self.camera.half_extent() != before {
            self.camera_buffer = self.bounds().ok().and_then(|b| self.build_camera_buffer(&b));
        }
        self
    }

    /// The files the scene was made from besides the scene file itself (its environment
    /// image, its meshes' OBJ files), which no output of a run may replace.
    #[must_use]
    pub fn input_files(&self) -> Vec<std::path::PathBuf> {
        let environment = self.environment.iter().filter_map(|e| e.source.clone());
        environment.chain(self.mesh_files.iter().cloned()).collect()
    }

    /// [`Scene::input_files`], each with what it is ("environment image", "mesh (OBJ)
    /// file"), as messages that refuse to replace one name it.
    #[must_use]
    pub fn labelled_input_files(&self) -> Vec<(std::path::PathBuf, &'static str)> {
        let environment = self.environment.iter().filter_map(|e| e.source.clone());
        let environment = environment.map(|p| (p, "environment image"));
        environment.chain(self.mesh_files.iter().map(|p| (p.clone(), "mesh (OBJ) file"))).collect()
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
    /// are now. The old structure and buffers are dropped first, so the two never take
    /// memory together. A structure too large for memory is a [`BuildError`]; the scene is
    /// then left with none (`Accel::List`, every object tested), which is still correct.
    ///
    /// [`BuildError`]: crate::accel::BuildError
    pub fn try_rebuild_acceleration(&mut self) -> Result<(), crate::accel::BuildError> {
        self.acceleration = Arc::new(Accel::List { count: self.objects.len() });
        self.light_buffers = Vec::new();
        self.camera_buffer = None;
        let bounds = self.bounds().map_err(|cause| crate::accel::BuildError {
            structure: match self.settings.accel {
                AccelKind::Auto => Accel::chosen_for(self.objects.len()),
                kind => kind,
            },
            objects: self.objects.len(),
            cause,
        })?;
        self.acceleration =
            Arc::new(Accel::build(self.settings.accel, &bounds, self.settings.grid_resolution)?);
        self.build_light_buffers(&bounds);
        self.camera_buffer = (self.acceleration.kind() == AccelKind::Wide)
            .then(|| self.build_camera_buffer(&bounds))
            .flatten();
        Ok(())
    }

    /// [`Scene::try_rebuild_acceleration`], aborting (as a `Vec` does) if memory runs out:
    /// for scenes known to be small, such as those made in code and tests.
    pub fn rebuild_acceleration(&mut self) {
        if let Err(e) = self.try_rebuild_acceleration() {
            e.cause.abort();
        }
    }

    /// Rebuilds the light buffers only, after `lights` changed (the structure and the
    /// camera buffer do not depend on the lights).
    pub fn rebuild_light_buffers(&mut self) {
        // The buffers only save time: without memory for the bounds there are none.
        self.light_buffers = Vec::new();
        if let Ok(bounds) = self.bounds() {
            self.build_light_buffers(&bounds);
        }
    }

    /// Every object's bounds over the shutter interval, as the structures are built from.
    fn bounds(&self) -> Result<Vec<Option<crate::geometry::Aabb>>, crate::memory::OutOfMemory> {
        let mut bounds = crate::memory::vec_with_capacity(self.objects.len(), crate::memory::Needed::Bounds)?;
        bounds.extend(self.objects.iter().map(|o| o.shape.bounds(self.camera.shutter)));
        Ok(bounds)
    }

    /// The camera buffer over `bounds`. Only spheres end its lists early: their hits lie in
    /// their boxes. A triangle's need not (for a ray in the triangle's plane the watertight
    /// test's `t` is rounding noise); the naive sphere test's do not either, and under it
    /// [`Scene::primary_counted`] tests whole lists.
    fn build_camera_buffer(
        &self,
        bounds: &[Option<crate::geometry::Aabb>],
    ) -> Option<Arc<crate::accel::CameraBuffer>> {
        crate::accel::CameraBuffer::build(&self.camera, bounds, |i| {
            matches!(self.objects[i].shape, Shape::Sphere(_) | Shape::MovingSphere(_))
        })
        .map(Arc::new)
    }

    /// A light buffer for each of the first [`MAX_LIGHT_BUFFERS`](limits::MAX_LIGHT_BUFFERS)
    /// point lights, with the `wide` structure.
    fn build_light_buffers(&mut self, bounds: &[Option<crate::geometry::Aabb>]) {
        self.light_buffers = if self.acceleration.kind() == AccelKind::Wide {
            let mut built = 0;
            self.lights
                .iter()
                .map(|l| match l.area {
                    crate::light::LightArea::Point if built < limits::MAX_LIGHT_BUFFERS => {
                        built += 1;
                        crate::accel::LightBuffer::build(l.position, bounds).map(Arc::new)
                    }
                    _ => None,
                })
                .collect()
        } else {
            Vec::new()
        };
    }

    /// This scene with another acceleration structure (the image is the same), or
    /// a [`BuildError`](crate::accel::BuildError) if that structure does not fit.
    pub fn try_with_accel(mut self, kind: AccelKind) -> Result<Scene, crate::accel::BuildError> {
        self.settings.accel = kind;
        self.try_rebuild_acceleration()?;
        Ok(self)
    }

    /// [`Scene::try_with_accel`], aborting if memory runs out (as
    /// [`Scene::rebuild_acceleration`]).
    #[must_use]
    pub fn with_accel(self, kind: AccelKind) -> Scene {
        self.try_with_accel(kind).unwrap_or_else(|e| e.cause.abort())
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
        let objects: &[Object] = &self.objects;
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
        let objects: &[Object] = &self.objects;
        let methods = self.settings.methods;
        if !methods.default_tests() {
            return self
                .acceleration
                .occluded(ray, cost, |i, r| objects[i].shape.intersect_with(r, &methods));
        }
        self.acceleration.occluded(ray, cost, |i, r| objects[i].shape.intersect(r))
    }

    /// [`Scene::occluded_counted`] for a shadow ray made by
    /// [`spawn_ray_to`](crate::geometry::spawn_ray_to) towards the position of light
    /// `light`: answered by the light's buffer where it has one and can (the same answer,
    /// whether something blocks the ray, found with fewer tests), else by the structure.
    #[inline]
    pub fn shadow_counted<C: Cost>(&self, ray: &Ray, light: usize, cost: &mut C) -> Option<(usize, f64)> {
        if let Some(Some(buffer)) = self.light_buffers.get(light) {
            let ray = &within_reach(ray);
            let objects: &[Object] = &self.objects;
            let methods = self.settings.methods;
            let answer = if methods.default_tests() {
                buffer.occluded(ray, cost, |i, r| objects[i].shape.intersect(r))
            } else {
                buffer.occluded(ray, cost, |i, r| objects[i].shape.intersect_with(r, &methods))
            };
            if let Some(hit) = answer {
                return hit;
            }
        }
        self.occluded_counted(ray, cost)
    }

    /// Bytes the acceleration holds: the structure, and the camera and light buffers.
    #[must_use]
    pub fn acceleration_memory(&self) -> usize {
        let buffers = self.light_buffers.iter().flatten().map(|b| b.size().bytes);
        let camera = self.camera_buffer.as_ref().map(|b| b.size().bytes);
        self.acceleration.memory() + buffers.chain(camera).sum::<usize>()
    }

    /// [`Scene::intersect_counted`] for a camera ray: answered by the camera buffer where
    /// there is one and it can (the same hit, found with fewer tests), else by the structure.
    /// Its lists stop early at spheres only under the stable sphere test, whose hits lie in
    /// their boxes; the naive test's need not (and may be chosen after the buffer was built,
    /// by `--sphere naive`).
    #[inline]
    pub fn primary_counted<C: Cost>(&self, ray: &Ray, cost: &mut C) -> Option<(usize, f64)> {
        if let Some(buffer) = &self.camera_buffer {
            let ray = &within_reach(ray);
            let objects: &[Object] = &self.objects;
            let methods = self.settings.methods;
            let answer = if methods.default_tests() {
                buffer.nearest(ray, true, cost, |i, r| objects[i].shape.intersect(r))
            } else {
                let stop_early = methods.sphere == crate::geometry::SphereRoots::Stable;
                buffer.nearest(ray, stop_early, cost, |i, r| objects[i].shape.intersect_with(r, &methods))
            };
            if let Some(hit) = answer {
                return hit;
            }
        }
        self.intersect_counted(ray, cost)
    }

    /// The scene with only the lights `on` marks true, by index in `lights` as they are now
    /// (after an earlier call, the lights left; a light with no entry stays on). Each light
    /// kept keeps its number in the file for labels
    /// ([`Scene::light_number`]), and its light buffer: a buffer depends only on its own
    /// light and the objects.
    #[must_use]
    pub fn with_lights_on(mut self, on: &[bool]) -> Scene {
        let kept: Vec<usize> =
            (0..self.lights.len()).filter(|&i| on.get(i).copied().unwrap_or(true)).collect();
        if kept.len() == self.lights.len() {
            return self;
        }
        self.light_numbers = kept.iter().map(|&i| self.light_number(i)).collect();
        self.lights = kept.iter().map(|&i| self.lights[i].clone()).collect();
        let mut buffers = std::mem::take(&mut self.light_buffers);
        self.light_buffers = kept.iter().map(|&i| buffers.get_mut(i).and_then(Option::take)).collect();
        self
    }

    /// The number in the scene file of light `index` of `lights`: `index` itself unless
    /// lights were switched off ([`Scene::with_lights_on`]).
    #[must_use]
    pub fn light_number(&self, index: usize) -> usize {
        self.light_numbers.get(index).copied().unwrap_or(index)
    }

    /// How the debugger names light `index` of `lights`: `light N 'name'` (or `light N`),
    /// with `N` its number in the scene file.
    #[must_use]
    pub fn light_label(&self, index: usize) -> String {
        let n = self.light_number(index);
        match self.lights.get(index).and_then(|l| l.name.as_deref()) {
            Some(name) => format!("light {n} '{name}'"),
            None => format!("light {n}"),
        }
    }

    /// How the debugger names an object: its name, or its type and index.
    #[must_use]
    pub fn object_label(&self, index: usize) -> String {
        match self.objects.get(index) {
            Some(o) => match o.name.get() {
                Some(n) => format!("'{n}'"),
                None => format!("{} #{index}", o.shape.type_name()),
            },
            None => format!("object #{index}"),
        }
    }

    /// A one-line summary of what the scene holds, as `rayscope check` prints it.
    #[must_use]
    pub fn summary(&self) -> String {
        let mut counts = std::collections::BTreeMap::<&str, usize>::new();
        for o in self.objects.iter() {
            *counts.entry(o.shape.type_name()).or_default() += 1;
        }
        let kinds: Vec<String> = counts.iter().map(|(k, n)| limits::counted(*n as u64, k)).collect();
        let (reflective, transparent) = self.materials.iter().fold((0, 0), |(r, t), m| {
            (r + usize::from(m.reflective > 0.0), t + usize::from(m.transparency > 0.0))
        });
        // The file's named materials, and those the build added: inline ones and the default
        // material of objects that name none.
        let unnamed = self.materials.iter().filter(|m| m.name.is_none()).count();
        let materials = match unnamed {
            0 => limits::counted(self.materials.len() as u64, "material"),
            n => format!(
                "{} ({} inline or the default)",
                limits::counted(self.materials.len() as u64, "material"),
                n
            ),
        };
        format!(
            "'{}': {}x{} image, {}, {} ({}), {} ({} reflective, {} transparent), max_depth {}",
            self.name,
            self.camera.width,
            self.camera.height,
            limits::counted(self.lights.len() as u64, "light"),
            limits::counted(self.objects.len() as u64, "object"),
            if kinds.is_empty() { "none".into() } else { kinds.join(", ") },
            materials,
            reflective,
            transparent,
            self.settings.max_depth,
        )
    }
}

/// Two lists of located problems as one, in the order of the file, with at most
/// [`MAX_DIAGNOSTICS`](limits::MAX_DIAGNOSTICS) shown and the rest counted in one last line.
fn merged(file: &str, a: Vec<Diagnostic>, b: Vec<Diagnostic>) -> Vec<Diagnostic> {
    let mut hidden = 0;
    let mut all = Vec::with_capacity(a.len() + b.len());
    for mut list in [a, b] {
        hidden += error::take_not_shown(&mut list);
        all.extend(list);
    }
    all.sort_by_key(|d| (d.line, d.column));
    let max = limits::MAX_DIAGNOSTICS;
    if all.len() > max {
        hidden += all.len() - max;
        all.truncate(max);
    }
    if hidden > 0 {
        all.push(Diagnostic::not_shown(file, hidden));
    }
    all
}

/// `ray` with hits beyond [`limits::MAX_RAY_DISTANCE`] ignored.
#[inline]
fn within_reach(ray: &Ray) -> Ray {
    Ray { t_max: ray.t_max.min(limits::MAX_RAY_DISTANCE), ..*ray }
}

/// The text of a scene file, or an error at the first byte that is not UTF-8.
/// Why `bytes` look like UTF-16 text (a byte-order mark, or a zero byte among the first
/// two, as UTF-16 text or binary data has), which a text format read as UTF-8 should say
/// rather than report what the bytes then seem to be.
pub(crate) fn utf16_start(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        Some("it starts with a UTF-16 byte-order mark")
    } else if bytes.first() == Some(&0) || bytes.get(1) == Some(&0) {
        Some("it has a zero byte at its start, as UTF-16 text or binary data has")
    } else {
        None
    }
}

fn utf8(bytes: Vec<u8>, file: &str) -> Result<String, SceneError> {
    if let Some(why) = utf16_start(&bytes) {
        return Err(SceneError::Invalid(vec![Diagnostic {
            file: file.into(),
            line: 1,
            column: 1,
            path: "(root)".into(),
            message: format!("the file is not UTF-8 text: {why}; save it as UTF-8"),
        }]));
    }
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

/// A problem located in `src`; one that refers to another place (a name used twice) says
/// where that is.
fn diagnostic(src: &str, file: &str, problem: &build::Problem) -> Diagnostic {
    let offset = locate(src, &problem.path);
    let (line, column) = line_column(src, offset);
    let mut message = problem.message.clone();
    // A number too small for a double reads as 0: blame what the file wrote.
    if message.ends_with(", got 0") || message.ends_with(", got -0") {
        let written = parse::number_at(src, offset);
        if written.bytes().take_while(|b| !matches!(b, b'e' | b'E')).any(|b| (b'1'..=b'9').contains(&b)) {
            message.push_str(&format!(
                " ({} in the file, too small for a double, reads as 0)",
                limits::shorten(written)
            ));
        }
    }
    if let Some(other) = &problem.first {
        let (l, c) = line_column(src, locate(src, other));
        message.push_str(&format!(" (first at {other}, line {l}, column {c})"));
    }
    Diagnostic { file: file.into(), line, column, path: problem.path.to_string(), message }
}
