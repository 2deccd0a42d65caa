//! Schemas written by hand for the types of modules that carry no schemars derive
//! (`sampling`, `tracer`): the samplers, the stop reasons and a sample's values.
//!
//! Each list of names is taken from the type itself (its `name()` over every variant, with
//! an exhaustive `match` so that a new variant does not compile until it is listed here),
//! and each object says `additionalProperties: false`, so a field added to the trace output
//! but not here fails the test that validates real traces against the schema.

use crate::sampling::adaptive::PixelSampling;
use crate::sampling::{CameraSample, SampleStop, Sampler};
use crate::tracer::Stop;
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use std::borrow::Cow;

/// A string schema allowing exactly `names`.
fn names(description: &str, names: &[&str]) -> Schema {
    json_schema!({ "description": description, "type": "string", "enum": names })
}

impl JsonSchema for Sampler {
    fn schema_name() -> Cow<'static, str> {
        "Sampler".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let all = Sampler::ALL.map(Sampler::name);
        names(
            "How the samples of a pixel are placed: `regular` (a grid), `random`, `stratified` \
             (jittered) or `sobol` (Owen-scrambled Sobol points).",
            &all,
        )
    }
}

impl JsonSchema for SampleStop {
    fn schema_name() -> Cow<'static, str> {
        "SampleStop".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let all = [SampleStop::Converged, SampleStop::SampleLimit, SampleStop::RayBudget];
        // A new variant must be listed above before this compiles.
        let _exhaustive = |s: SampleStop| match s {
            SampleStop::Converged | SampleStop::SampleLimit | SampleStop::RayBudget => (),
        };
        names(
            "Why a pixel stopped taking samples: its error fell to the tolerance (`converged`), \
             it took every sample (`sample_limit`), or its ray budget ran out (`ray_budget`).",
            &all.map(SampleStop::name),
        )
    }
}

impl JsonSchema for Stop {
    fn schema_name() -> Cow<'static, str> {
        "Stop".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let all = [
            Stop::Miss,
            Stop::Opaque,
            Stop::MaxDepth,
            Stop::Cutoff,
            Stop::ReachedLight,
            Stop::Blocked,
            Stop::RayBudget,
        ];
        // A new variant must be listed above before this compiles.
        let _exhaustive = |s: Stop| match s {
            Stop::Miss
            | Stop::Opaque
            | Stop::MaxDepth
            | Stop::Cutoff
            | Stop::ReachedLight
            | Stop::Blocked
            | Stop::RayBudget => (),
        };
        names(
            "Why a ray has no further children: it missed, hit an opaque surface, reached \
             `max_depth`, weighed less than the `cutoff`, reached its light (shadow rays), \
             was blocked (shadow rays), or the pixel's ray budget ran out.",
            &all.map(Stop::name),
        )
    }
}

impl JsonSchema for CameraSample {
    fn schema_name() -> Cow<'static, str> {
        "CameraSample".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        // Fields of `CameraSample` as serialised: index, position, lens, time.
        let _fields = |c: CameraSample| {
            let CameraSample { index: _, position: _, lens: _, time: _ } = c;
        };
        let pair = json_schema!({
            "type": "array", "items": { "type": "number" }, "minItems": 2, "maxItems": 2
        });
        json_schema!({
            "description": "Where and when the sample looks from.",
            "type": "object",
            "properties": {
                "index": { "description": "Index of the sample in its pixel.", "type": "integer", "minimum": 0 },
                "position": {
                    "description": "Position inside the pixel, in [0, 1)² from its top-left corner.",
                    "allOf": [pair]
                },
                "lens": {
                    "description": "Point on the lens, in the unit disk (null for a pinhole camera).",
                    "anyOf": [pair, { "type": "null" }]
                },
                "time": {
                    "description": "Time in the shutter interval (null for an instantaneous shutter).",
                    "type": ["number", "null"]
                }
            },
            "required": ["index", "position", "lens", "time"],
            "additionalProperties": false
        })
    }
}

impl JsonSchema for PixelSampling {
    fn schema_name() -> Cow<'static, str> {
        "PixelSampling".into()
    }

    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        let _fields = |p: PixelSampling| {
            let PixelSampling { samples: _, limit: _, stop: _, std_error: _, tolerance: _, min_samples: _ } =
                p;
        };
        let stop = generator.subschema_for::<SampleStop>();
        let count = json_schema!({ "type": "integer", "minimum": 0 });
        json_schema!({
            "description": "How an adaptive pixel's samples went.",
            "type": "object",
            "properties": {
                "samples": { "description": "Samples taken.", "allOf": [count] },
                "limit": { "description": "The most it could take (`samples_per_pixel`).", "allOf": [count] },
                "stop": { "description": "Why it stopped.", "allOf": [stop] },
                "std_error": {
                    "description": "The estimated standard error of its mean when it stopped (null with fewer than two samples).",
                    "type": ["number", "null"]
                },
                "tolerance": { "description": "The tolerance it was held to.", "type": "number" },
                "min_samples": { "description": "Samples it took before the first estimate.", "allOf": [count] }
            },
            "required": ["samples", "limit", "stop", "std_error", "tolerance", "min_samples"],
            "additionalProperties": false
        })
    }
}
