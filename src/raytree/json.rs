//! The JSON of `rayscope trace --format json`: a [`PixelTrace`] with the tree of the sample
//! shown repeated at the top level. One type serialises it and describes it (its
//! [`JsonSchema`] is `docs/trace.schema.json`), so the schema cannot miss a field.

use super::{Event, PixelTrace, RayRecord};
use schemars::JsonSchema;
use serde::Serialize;

/// A pixel's trace as `rayscope trace --format json` writes it.
#[derive(Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct TraceJson<'a> {
    /// The pixel and every sample's tree.
    #[serde(flatten)]
    pub trace: &'a PixelTrace,
    /// The sample whose `rays` and `events` are shown at the top level (`--sample`).
    pub sample: usize,
    /// Whether any sample hit the cap on recorded rays.
    pub truncated: bool,
    /// The cap on recorded rays, over all samples of the pixel.
    pub ray_cap: usize,
    /// Rays traced beyond the cap (so not recorded), over all samples.
    pub unrecorded_rays: u64,
    /// Every recorded ray of the sample shown; `rays[0]` is its primary ray.
    pub rays: &'a [RayRecord],
    /// The recursion of the sample shown, step by step.
    pub events: &'a [Event],
}
