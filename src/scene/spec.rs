//! The scene file format: plain serde types, one per JSON object.
//!
//! These mirror the JSON exactly (unknown fields are errors) and hold unvalidated values;
//! [`Scene::from_spec`](crate::Scene::from_spec) checks them and builds a [`Scene`](crate::Scene).
//! They are public so that a scene can also be written in code. See `docs/scene-format.md`
//! for the whole format with an example of every type.

use schemars::JsonSchema;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt;

pub use crate::limits::{MAX_DEPTH as MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MAX_SAMPLES};

/// Three numbers: a point, a vector or a linear RGB colour.
pub type Vec3Spec = [f64; 3];

/// A whole scene file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The JSON Schema the file follows, for editors (such as `../docs/scene.schema.json`);
    /// accepted and ignored by the tracer.
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// Shown in titles and trace output; defaults to the file name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// What the scene is for, in words (not used by the tracer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The pinhole camera.
    #[serde(default)]
    pub camera: CameraSpec,
    /// Colour of rays that hit nothing (default black).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_rgb")]
    pub background: Option<Vec3Spec>,
    /// Recursion and sampling settings.
    #[serde(default)]
    pub settings: SettingsSpec,
    /// A latitude–longitude map (PNG, Radiance HDR or OpenEXR) seen by rays that hit nothing
    /// (instead of `background`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment: Option<EnvironmentSpec>,
    /// Point lights.
    #[serde(default, deserialize_with = "fallible_list")]
    pub lights: Vec<LightSpec>,
    /// Named, reusable materials. (A name defined twice is an error, found in the source
    /// text: see [`Scene::from_json_str`](crate::Scene::from_json_str).)
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    /// The objects.
    #[serde(default, deserialize_with = "fallible_list")]
    pub objects: Vec<ObjectSpec>,
}

/// `camera`: see [`Camera`](crate::Camera). `fov` is vertical, in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CameraSpec {
    /// The eye (default `[0, 0, 5]`).
    #[serde(deserialize_with = "xyz")]
    pub position: Vec3Spec,
    /// The point looked at (default the origin).
    #[serde(deserialize_with = "xyz")]
    pub look_at: Vec3Spec,
    /// Up direction (default `[0, 1, 0]`).
    #[serde(deserialize_with = "xyz")]
    pub up: Vec3Spec,
    /// Vertical field of view in degrees (default 45).
    pub fov: f64,
    /// Image width in pixels (default 640).
    pub width: u32,
    /// Image height in pixels (default 480).
    pub height: u32,
    /// Lens diameter for depth of field (default 0: pinhole).
    pub aperture: f64,
    /// Distance of the plane in focus (default: the distance to `look_at`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub focus_distance: Option<f64>,
    /// Shutter interval `[t0, t1]` for motion blur (default `[0, 0]`: no blur).
    #[serde(deserialize_with = "shutter")]
    pub shutter: [f64; 2],
}

impl Default for CameraSpec {
    fn default() -> Self {
        CameraSpec {
            position: [0.0, 0.0, 5.0],
            look_at: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov: 45.0,
            width: 640,
            height: 480,
            aperture: 0.0,
            focus_distance: None,
            shutter: [0.0; 2],
        }
    }
}

/// `settings`: when the recursion stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SettingsSpec {
    /// Deepest recursion level of reflected/refracted rays (default 5; 0 is ray casting).
    pub max_depth: u32,
    /// A branch whose weight (its factor in the pixel colour) is below this is not traced
    /// (default 0.001).
    pub cutoff: f64,
    /// Samples per pixel, averaged with a box filter (default 1).
    pub samples_per_pixel: u32,
    /// Where the samples go: `regular`, `random`, `stratified` or `sobol` (default: `regular`
    /// for one sample, which is the pixel centre, and `stratified` for more). It places every
    /// random dimension: pixel position, lens, time, area-light points, glossy directions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampler: Option<crate::sampling::Sampler>,
    /// The most rays one pixel may trace, over all its samples (default
    /// [`DEFAULT_RAYS_PER_SAMPLE`](crate::limits::DEFAULT_RAYS_PER_SAMPLE) for each sample).
    /// A pixel that reaches it stops tracing; its tree says so and `render` counts it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ray_budget: Option<u64>,
    /// The acceleration structure: `none`, `boxes`, `bvh`, `grid` or `auto` (the default:
    /// the plain loop for a few objects, a hierarchy for many). The image is the same
    /// whatever is chosen; only the speed and the recorded cost differ.
    #[serde(skip_serializing_if = "is_auto")]
    pub accel: crate::accel::AccelKind,
    /// Cells per axis of the `grid` (default: from the object count).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grid_resolution: Option<[u32; 3]>,
    /// How secondary rays leave their surface: `robust` (the default), or for teaching
    /// `none`, `epsilon:<e>` (along the ray) or `normal-epsilon:<e>`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<String>,
    /// Sphere roots: `stable` (the default) or `naive` (the textbook formula).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sphere: Option<crate::geometry::SphereRoots>,
    /// Triangle test: `watertight` (the default) or `moller-trumbore`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub triangle: Option<crate::geometry::TriangleTest>,
    /// Adaptive sampling: a pixel stops taking samples once the estimated standard error of
    /// its mean (largest channel, linear colour) is at most this, or at `samples_per_pixel`.
    /// Unset (the default): every pixel takes every sample.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Samples an adaptive pixel takes before it first estimates its error (default 16, at
    /// least 2, at most `samples_per_pixel`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_samples: Option<u32>,
    /// Shadow rays to each area light from every hit, averaged (default 1, at most 256):
    /// more rays per hit instead of more camera samples for soft shadows.
    pub light_samples: u32,
    /// Reflected rays from every hit on a glossy surface, averaged (default 1, at most 256).
    /// Each level of glossy reflection multiplies the rays by this.
    pub glossy_samples: u32,
}

fn is_auto(a: &crate::accel::AccelKind) -> bool {
    *a == crate::accel::AccelKind::Auto
}

impl Default for SettingsSpec {
    fn default() -> Self {
        SettingsSpec {
            max_depth: 5,
            cutoff: 1e-3,
            samples_per_pixel: 1,
            sampler: None,
            ray_budget: None,
            accel: crate::accel::AccelKind::Auto,
            grid_resolution: None,
            offset: None,
            sphere: None,
            triangle: None,
            tolerance: None,
            min_samples: None,
            light_samples: 1,
            glossy_samples: 1,
        }
    }
}

/// `environment`: a latitude–longitude map, seen by every ray that hits nothing. It does not
/// light diffuse surfaces (only `lights` do); mirrors and glass show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// The image, relative to the scene file: a Radiance HDR (`.hdr`) or OpenEXR (`.exr`)
    /// file, read as linear radiance (values above 1 kept), or else a PNG (sRGB, decoded to
    /// linear).
    pub image: String,
    /// Multiplies the map (default 1, at most 10⁶).
    #[serde(default = "one")]
    pub intensity: f64,
    /// Turn about the vertical axis in degrees, −360 to 360 (default 0).
    #[serde(default)]
    pub rotation: f64,
}

/// The `type` of a light.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LightKind {
    /// A point (the default).
    #[default]
    Point,
    /// A parallelogram with edges `u` and `v` centred on `position`.
    Rect,
    /// A ball of `radius` around `position`.
    Sphere,
}

/// One entry of `lights`: a point light.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    /// `point` (default), `rect` or `sphere`.
    #[serde(default, rename = "type")]
    pub kind: LightKind,
    /// Name shown by the debugger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Where the light is (required).
    #[serde(deserialize_with = "xyz")]
    pub position: Vec3Spec,
    /// Linear RGB colour (default white).
    #[serde(default = "white", deserialize_with = "rgb")]
    pub color: Vec3Spec,
    /// Brightness (default 1).
    #[serde(default = "one")]
    pub intensity: f64,
    /// `rect` lights: first edge.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub u: Option<Vec3Spec>,
    /// `rect` lights: second edge.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub v: Option<Vec3Spec>,
    /// `sphere` lights: radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
}

fn white() -> Vec3Spec {
    [1.0; 3]
}

fn one() -> f64 {
    1.0
}

/// A material: all fields optional, see [`Material`](crate::Material) for the defaults.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Surface colour, scaling ambient and diffuse light (linear RGB, default `[0.8, 0.8, 0.8]`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_rgb")]
    pub color: Option<Vec3Spec>,
    /// Share of each light that arrives even in shadow (default 0.1, 0 to 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ambient: Option<f64>,
    /// Lambert coefficient (default 0.9, 0 to 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diffuse: Option<f64>,
    /// Phong coefficient; the highlight has the light's colour (default 0, 0 to 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specular: Option<f64>,
    /// Phong exponent n of `(R·V)^n` (default 32, 0 to 10⁶).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f64>,
    /// Weight of the mirror-reflected ray, 0 to 1 (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reflective: Option<f64>,
    /// Weight of the refracted ray, 0 to 1 (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transparency: Option<f64>,
    /// Index of refraction of the inside; the outside is the medium around the object (default 1.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ior: Option<f64>,
    /// Blur of the reflected ray, 0 to 1 (default 0: a perfect mirror).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness: Option<f64>,
    /// How `roughness` spreads reflected rays: `square` (default) or `phong`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glossy: Option<crate::material::GlossyLobe>,
    /// For overlapping transparent objects: a ray inside several is in the medium of the one with the highest priority (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priority: Option<u32>,
}

/// An object's `material`: the name of an entry of `materials`, or a material inline.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialRef {
    /// `"material": "glass"`
    Named(String),
    /// `"material": { "color": [1, 0, 0] }`
    Inline(MaterialSpec),
}

impl<'de> Deserialize<'de> for MaterialRef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RefVisitor;
        impl<'de> Visitor<'de> for RefVisitor {
            type Value = MaterialRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a material name or an inline material object")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<MaterialRef, E> {
                Ok(MaterialRef::Named(v.to_owned()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<MaterialRef, A::Error> {
                MaterialSpec::deserialize(de::value::MapAccessDeserializer::new(map)).map(MaterialRef::Inline)
            }
        }
        deserializer.deserialize_any(RefVisitor)
    }
}

impl JsonSchema for MaterialRef {
    fn schema_name() -> Cow<'static, str> {
        "MaterialRef".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        plain_or(
            "The name of an entry of `materials`, or a material inline.",
            "string",
            generator.subschema_for::<MaterialSpec>(),
        )
    }
}

/// The schema of a field written either as a plain JSON value of type `plain` or as
/// `other` (the hand-written `Deserialize` impls above and below accept exactly these two).
fn plain_or(description: &str, plain: &str, other: schemars::Schema) -> schemars::Schema {
    schemars::json_schema!({ "description": description, "anyOf": [{ "type": plain }, other] })
}

impl Serialize for MaterialRef {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            MaterialRef::Named(name) => serializer.serialize_str(name),
            MaterialRef::Inline(spec) => spec.serialize(serializer),
        }
    }
}

/// The `type` of an object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// Needs `center` and `radius`.
    Sphere,
    /// Needs `normal`; `point` defaults to the origin.
    Plane,
    /// Needs `vertices`.
    Triangle,
    /// Needs `min` and `max`.
    Box,
    /// Needs `file`, a Wavefront OBJ file; `translate`, `rotate` and `scale` are optional.
    /// Expands into one triangle object per face when the scene is built.
    Mesh,
}

/// A mesh's `scale`: one factor for every axis, or one per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScaleSpec {
    /// `"scale": 2`
    Uniform(f64),
    /// `"scale": [1, 2, 1]`
    Axes(Vec3Spec),
}

impl ScaleSpec {
    /// The factors along x, y and z.
    #[must_use]
    pub fn factors(self) -> Vec3Spec {
        match self {
            ScaleSpec::Uniform(s) => [s; 3],
            ScaleSpec::Axes(v) => v,
        }
    }
}

impl<'de> Deserialize<'de> for ScaleSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ScaleVisitor;
        impl<'de> Visitor<'de> for ScaleVisitor {
            type Value = ScaleSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or 3 numbers [sx, sy, sz]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ScaleSpec, E> {
                Ok(ScaleSpec::Uniform(v))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ScaleSpec, E> {
                Ok(ScaleSpec::Uniform(v as f64))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ScaleSpec, E> {
                Ok(ScaleSpec::Uniform(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<ScaleSpec, A::Error> {
                Exactly::<f64, 3> { what: "numbers [sx, sy, sz]", element: std::marker::PhantomData }
                    .visit_seq(seq)
                    .map(ScaleSpec::Axes)
            }
        }
        deserializer.deserialize_any(ScaleVisitor)
    }
}

impl JsonSchema for ScaleSpec {
    fn schema_name() -> Cow<'static, str> {
        "ScaleSpec".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        plain_or(
            "One factor for every axis, or one per axis `[sx, sy, sz]`.",
            "number",
            generator.subschema_for::<Vec3Spec>(),
        )
    }
}

impl Serialize for ScaleSpec {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            ScaleSpec::Uniform(s) => serializer.serialize_f64(*s),
            ScaleSpec::Axes(v) => v.serialize(serializer),
        }
    }
}

/// One entry of `objects`. The fields a shape needs depend on its `type`; a field that
/// belongs to another type is an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// `sphere`, `plane`, `triangle`, `box` or `mesh`; the fields the object needs depend on it.
    #[serde(rename = "type")]
    pub kind: ShapeKind,
    /// Name shown by the debugger (unique among the objects).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The name of an entry of `materials`, or a material inline (default: the default material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialRef>,
    /// Spheres: the centre.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub center: Option<Vec3Spec>,
    /// Spheres: the radius (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Spheres only: the centre at time 1 (the sphere moves in a straight line).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub center_end: Option<Vec3Spec>,
    /// Planes: a point on the plane (default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub point: Option<Vec3Spec>,
    /// Planes: the normal (non-zero); its side is the front face.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub normal: Option<Vec3Spec>,
    /// Triangles: three points; the front face is the side of (v1 − v0) × (v2 − v0).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_vertices")]
    pub vertices: Option<[Vec3Spec; 3]>,
    /// Boxes: the corner with the smallest coordinates.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub min: Option<Vec3Spec>,
    /// Boxes: the opposite corner; it must exceed `min` on every axis.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub max: Option<Vec3Spec>,
    /// Meshes only: the Wavefront OBJ file, relative to the scene file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Meshes only: moves every vertex by this, after the scale and the rotation.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub translate: Option<Vec3Spec>,
    /// Meshes only: turns every vertex about the x, then the y, then the z axis, in
    /// degrees, after the scale.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "opt_xyz")]
    pub rotate: Option<Vec3Spec>,
    /// Meshes only: scales every vertex about the OBJ's origin, first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<ScaleSpec>,
}

impl ObjectSpec {
    /// An object of the given type with no fields set.
    #[must_use]
    pub fn new(kind: ShapeKind) -> Self {
        ObjectSpec {
            kind,
            name: None,
            material: None,
            center: None,
            radius: None,
            center_end: None,
            point: None,
            normal: None,
            vertices: None,
            min: None,
            max: None,
            file: None,
            translate: None,
            rotate: None,
            scale: None,
        }
    }

    /// A sphere.
    #[must_use]
    pub fn sphere(center: Vec3Spec, radius: f64) -> Self {
        ObjectSpec { center: Some(center), radius: Some(radius), ..Self::new(ShapeKind::Sphere) }
    }

    /// An infinite plane.
    #[must_use]
    pub fn plane(point: Vec3Spec, normal: Vec3Spec) -> Self {
        ObjectSpec { point: Some(point), normal: Some(normal), ..Self::new(ShapeKind::Plane) }
    }

    /// A triangle.
    #[must_use]
    pub fn triangle(vertices: [Vec3Spec; 3]) -> Self {
        ObjectSpec { vertices: Some(vertices), ..Self::new(ShapeKind::Triangle) }
    }

    /// An axis-aligned box.
    #[must_use]
    pub fn aabox(min: Vec3Spec, max: Vec3Spec) -> Self {
        ObjectSpec { min: Some(min), max: Some(max), ..Self::new(ShapeKind::Box) }
    }

    /// A triangle mesh read from a Wavefront OBJ file (relative to the scene's folder).
    #[must_use]
    pub fn mesh(file: &str) -> Self {
        ObjectSpec { file: Some(file.to_owned()), ..Self::new(ShapeKind::Mesh) }
    }

    /// This object with a name.
    #[must_use]
    pub fn named(mut self, name: &str) -> Self {
        self.name = Some(name.to_owned());
        self
    }

    /// This object with a reference to a named material.
    #[must_use]
    pub fn with_material(mut self, name: &str) -> Self {
        self.material = Some(MaterialRef::Named(name.to_owned()));
        self
    }
}

/// Reads exactly `N` elements, and says how many there were otherwise ("expected 3
/// numbers [x, y, z], got 4"): serde alone would say "trailing characters".
struct Exactly<T, const N: usize> {
    /// What the elements are, with their form: `numbers [x, y, z]`.
    what: &'static str,
    element: std::marker::PhantomData<T>,
}

impl<'de, T: Deserialize<'de> + Copy + Default, const N: usize> Visitor<'de> for Exactly<T, N> {
    type Value = [T; N];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{N} {}", self.what)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
        let mut out = [T::default(); N];
        let mut count = 0;
        while count < N {
            match seq.next_element()? {
                Some(x) => out[count] = x,
                None => break,
            }
            count += 1;
        }
        if count == N {
            while seq.next_element::<de::IgnoredAny>()?.is_some() {
                count += 1;
            }
        }
        if count == N {
            Ok(out)
        } else {
            Err(de::Error::custom(format!("expected {N} {}, got {count}", self.what)))
        }
    }
}

fn exactly<'de, D: Deserializer<'de>, T: Deserialize<'de> + Copy + Default, const N: usize>(
    deserializer: D,
    what: &'static str,
) -> Result<[T; N], D::Error> {
    deserializer.deserialize_seq(Exactly::<T, N> { what, element: std::marker::PhantomData })
}

/// A point or vector in a scene file.
#[derive(Clone, Copy, Default)]
struct Xyz(Vec3Spec);

impl<'de> Deserialize<'de> for Xyz {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        exactly(deserializer, "numbers [x, y, z]").map(Xyz)
    }
}

/// A colour in a scene file.
#[derive(Clone, Copy, Default)]
struct Rgb(Vec3Spec);

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        exactly(deserializer, "numbers [r, g, b]").map(Rgb)
    }
}

fn xyz<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec3Spec, D::Error> {
    Xyz::deserialize(deserializer).map(|v| v.0)
}

/// The first words of the error a list too long for memory gives (see [`fallible_list`]),
/// by which the reader knows not to look for more problems part by part.
pub(crate) const LIST_OUT_OF_MEMORY: &str = "cannot read the list:";

/// A list read as serde reads a `Vec`, but grown fallibly: a scene's objects or lights that
/// do not fit in memory are an error at the list, where serde's own `Vec` would abort the
/// process. (Each object takes several hundred bytes once read, so a 64 MiB file of short
/// objects needs over a gigabyte.)
fn fallible_list<'de, D, T>(deserializer: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct List<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for List<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a sequence")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut items = Vec::new();
            while let Some(item) = seq.next_element()? {
                if items.len() == items.capacity() {
                    // Room for the grown list, and for a quarter as much again: what the entries
                    // still to come hold besides themselves (names, inline materials) and
                    // what is made of them next, which would otherwise abort near the limit.
                    let grown = crate::memory::reserve(&mut items, 1, crate::memory::Needed::ReadList)
                        .and_then(|()| {
                            let margin = items.capacity().saturating_mul(size_of::<T>()) / 4;
                            crate::memory::room_for(margin, crate::memory::Needed::ReadList)
                        });
                    grown.map_err(|e| {
                        de::Error::custom(format!(
                            "{LIST_OUT_OF_MEMORY} {e}, with {} of its entries read",
                            items.len()
                        ))
                    })?;
                }
                items.push(item);
            }
            Ok(items)
        }
    }
    deserializer.deserialize_seq(List(std::marker::PhantomData))
}

fn opt_xyz<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<Vec3Spec>, D::Error> {
    Option::<Xyz>::deserialize(deserializer).map(|v| v.map(|v| v.0))
}

fn rgb<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec3Spec, D::Error> {
    Rgb::deserialize(deserializer).map(|v| v.0)
}

fn opt_rgb<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<Vec3Spec>, D::Error> {
    Option::<Rgb>::deserialize(deserializer).map(|v| v.map(|v| v.0))
}

fn opt_vertices<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<[Vec3Spec; 3]>, D::Error> {
    struct Vertices([Vec3Spec; 3]);
    impl<'de> Deserialize<'de> for Vertices {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            let vs: [Xyz; 3] = exactly(deserializer, "vertices [[x, y, z], [x, y, z], [x, y, z]]")?;
            Ok(Vertices(vs.map(|v| v.0)))
        }
    }
    Option::<Vertices>::deserialize(deserializer).map(|v| v.map(|v| v.0))
}

fn shutter<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[f64; 2], D::Error> {
    exactly(deserializer, "numbers [t0, t1]")
}
