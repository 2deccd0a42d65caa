//! The ray tree of one pixel and its ordered event log.
//!
//! A [`RayTree`] lists every ray the tracer spawned for a pixel (primary, shadow,
//! reflected, refracted) with what it hit and the colour it returned, and the [`Event`]s
//! in the order the recursion ran. It is built by the [`Recorder`] observer on the same
//! code path that renders the pixel, so [`RayTree::color`] equals the rendered pixel.
//! Serialised as JSON it is the schema of `rayscope trace --format json`
//! (see `docs/trace-format.md`).

pub mod json;
pub mod json_writer;
pub mod pixel;
pub mod recorder;
mod snapshot;
mod text;

pub use pixel::PixelTrace;
pub use recorder::Recorder;

use crate::Color;
use crate::geometry::RayKind;
use crate::optics::Fresnel;
use crate::sampling::CameraSample;
use crate::tracer::Stop;
use glam::DVec3;
use schemars::JsonSchema;
use serde::Serialize;

/// Index of a ray in [`RayTree::rays`].
pub type RayId = usize;

/// An object as the tree refers to it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ObjectRef {
    /// Index in the scene's `objects`.
    pub index: usize,
    /// Its name, if it has one.
    pub name: Option<String>,
}

/// Where a ray met a surface.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct HitRecord {
    /// Ray parameter (distance, for unit directions).
    pub t: f64,
    /// The object hit.
    pub object: ObjectRef,
    /// Hit point.
    #[schemars(with = "[f64; 3]")]
    pub point: DVec3,
    /// Unit normal, facing the incoming ray.
    #[schemars(with = "[f64; 3]")]
    pub normal: DVec3,
    /// Whether the outside of the surface was hit.
    pub front_face: bool,
}

/// One ray of the tree.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RayRecord {
    /// Index in [`RayTree::rays`].
    pub id: RayId,
    /// The ray that spawned it (`None` for the primary ray).
    pub parent: Option<RayId>,
    /// Primary, shadow, reflected or refracted.
    pub kind: RayKind,
    /// Recursion depth: 0 for the primary ray, parent's depth + 1 otherwise.
    pub depth: u32,
    /// Start point (already offset from the surface it leaves).
    #[schemars(with = "[f64; 3]")]
    pub origin: DVec3,
    /// Unit direction.
    #[schemars(with = "[f64; 3]")]
    pub direction: DVec3,
    /// Its factor in the pixel colour (1 for the primary ray): the product of the split
    /// shares from the eye down. The N glossy rays of one hit each carry the whole share and
    /// count 1/N of it.
    pub weight: f64,
    /// What it hit, or `None` on a miss (for a shadow ray: what blocked it).
    pub hit: Option<HitRecord>,
    /// For shadow rays: the index of the light aimed at.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light: Option<usize>,
    /// For shadow rays to area lights: the point chosen on the light.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<[f64; 3]>")]
    pub light_point: Option<DVec3>,
    /// For shadow rays: the object that blocked the light, or `None` if it got through.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocked: Option<Option<ObjectRef>>,
    /// Where light split at a dielectric hit by this ray.
    pub fresnel: Option<Fresnel>,
    /// The local (Phong) colour at its hit.
    #[schemars(with = "Option<[f64; 3]>")]
    pub local: Option<Color>,
    /// The colour it returned to its parent.
    #[schemars(with = "[f64; 3]")]
    pub color: Color,
    /// Why it has no further children (`None` if it spawned reflected/refracted rays).
    pub stop: Option<Stop>,
    /// What finding its hit cost: boxes and primitives tested, nodes or cells visited, in
    /// the scene's acceleration structure.
    pub cost: crate::accel::RayCost,
}

/// One step of the recursion, in the order the tracer ran it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// A ray is spawned.
    Spawn {
        /// The ray.
        ray: RayId,
        /// Its kind.
        kind: RayKind,
        /// Its parent.
        parent: Option<RayId>,
    },
    /// A ray hit a surface.
    Hit {
        /// The ray.
        ray: RayId,
        /// Its parameter.
        t: f64,
        /// The object.
        object: usize,
    },
    /// A ray hit nothing.
    Miss {
        /// The ray.
        ray: RayId,
    },
    /// A shadow ray's verdict.
    ShadowTest {
        /// The shadow ray.
        ray: RayId,
        /// The light it aims at.
        light: usize,
        /// What blocks it, if anything.
        blocked_by: Option<usize>,
    },
    /// A light is behind the surface a ray hit (the cosine between the surface's facing
    /// normal and the direction to the light is at most 0): it cannot light that point,
    /// so no shadow ray is cast to it.
    LightBehind {
        /// The ray whose hit faces away from the light.
        ray: RayId,
        /// The light.
        light: usize,
        /// The cosine, `n·l`.
        n_dot_l: f64,
    },
    /// Light splits into reflected and transmitted parts.
    FresnelSplit {
        /// The ray whose hit splits.
        ray: RayId,
        /// R.
        reflectance: f64,
        /// T.
        transmittance: f64,
        /// Whether all light is reflected.
        total_internal_reflection: bool,
    },
    /// The local colour at a hit is computed.
    LocalShade {
        /// The ray.
        ray: RayId,
        /// The colour.
        #[schemars(with = "[f64; 3]")]
        color: Color,
    },
    /// A ray returns its colour to its parent.
    Return {
        /// The ray.
        ray: RayId,
        /// The colour.
        #[schemars(with = "[f64; 3]")]
        color: Color,
    },
}

impl Event {
    /// For a [`Event::LightBehind`]: the ray whose hit faces away, the light and `n·l`.
    #[must_use]
    pub fn light_behind(&self) -> Option<(RayId, usize, f64)> {
        match *self {
            Event::LightBehind { ray, light, n_dot_l } => Some((ray, light, n_dot_l)),
            _ => None,
        }
    }

    /// The ray the event is about.
    #[must_use]
    pub fn ray(&self) -> RayId {
        match *self {
            Event::Spawn { ray, .. }
            | Event::Hit { ray, .. }
            | Event::Miss { ray }
            | Event::ShadowTest { ray, .. }
            | Event::LightBehind { ray, .. }
            | Event::FresnelSplit { ray, .. }
            | Event::LocalShade { ray, .. }
            | Event::Return { ray, .. } => ray,
        }
    }
}

/// A point an area light's shadow ray was aimed at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct LightPoint {
    /// The shadow ray.
    pub ray: RayId,
    /// The light.
    pub light: usize,
    /// The point on it.
    #[schemars(with = "[f64; 3]")]
    pub point: DVec3,
}

/// A sample's values: where and when it looked, and the light points its shadow rays chose.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SampleValues {
    /// Position in the pixel, lens point, time.
    #[serde(flatten)]
    pub camera: CameraSample,
    /// The points chosen on area lights, one per shadow ray to an area light.
    pub light_points: Vec<LightPoint>,
}

/// The full record of one camera sample of a pixel: its rays and its event log.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RayTree {
    /// Scene name.
    pub scene: String,
    /// The pixel `[x, y]`.
    pub pixel: [u32; 2],
    /// The sample's linear colour (for a one-sample pixel, exactly what the renderer writes).
    #[schemars(with = "[f64; 3]")]
    pub color: Color,
    /// The sample's values.
    pub sample: SampleValues,
    /// Every recorded ray; `rays[0]` is the primary ray.
    pub rays: Vec<RayRecord>,
    /// The recursion, step by step.
    pub events: Vec<Event>,
    /// The cap on recorded rays.
    pub ray_cap: usize,
    /// Whether the cap was reached (then `unrecorded_rays` were traced but not kept).
    pub truncated: bool,
    /// Rays traced beyond the cap.
    pub unrecorded_rays: u64,
}

impl RayTree {
    /// The children of ray `id`, in spawn order.
    pub fn children(&self, id: RayId) -> impl Iterator<Item = &RayRecord> {
        self.rays.iter().filter(move |r| r.parent == Some(id))
    }
}
