//! JSON Schemas of the scene format and of the trace output, generated from the serde
//! types themselves (with `schemars`), so they cannot drift from the loader or the tracer.
//!
//! `rayscope schema scene` prints [`scene`], `rayscope schema trace` prints [`trace`]; both
//! are committed as `docs/scene.schema.json` and `docs/trace.schema.json`, and a test fails
//! when those are stale. Every description is a doc comment of the type or field.

mod hand_written;

use schemars::generate::SchemaSettings;
use serde_json::Value;

/// The JSON Schema (draft 2020-12) of a scene file: what
/// [`Scene::from_json_str`](crate::Scene::from_json_str) accepts before it checks ranges.
/// Fields with defaults are not required, and unknown fields are refused.
#[must_use]
pub fn scene() -> Value {
    let mut schema =
        SchemaSettings::draft2020_12().into_generator().into_root_schema_for::<crate::scene::SceneSpec>();
    schema.insert("title".into(), "rayscope scene".into());
    schema.to_value()
}

/// The JSON Schema (draft 2020-12) of `rayscope trace --format json`: what
/// [`PixelTrace::to_json`](crate::raytree::PixelTrace::to_json) writes.
#[must_use]
pub fn trace() -> Value {
    let mut schema = SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator()
        .into_root_schema_for::<crate::raytree::json::TraceJson<'static>>();
    schema.insert("title".into(), "rayscope trace".into());
    schema.to_value()
}

/// A schema as pretty JSON with a final newline: exactly the
/// committed file.
#[must_use]
pub fn pretty(schema: &Value) -> String {
    let mut text = serde_json::to_string_pretty(schema).unwrap_or_default();
    text.push('\n');
    text
}
