//! `rayscope trace --format json` written as it is made, a ray or an event at a time.
//!
//! [`PixelTrace::to_json`] builds the whole document as a `serde_json::Value` first: about
//! five times the size of its text, and `Value` grows without a way to fail, so a pixel of
//! 10,000 rays needed 196 MB and aborted under a memory limit that its text trace met with
//! a sixth of that. This writer gives the same bytes (the keys of every object sorted, as
//! `Value` sorts them, and serde_json's pretty layout): each object is made as a `Value`
//! with its long lists left empty, and the lists are written from their items one by one.

use super::{PixelTrace, RayTree};
use serde::Serialize;
use serde_json::Value;
use std::io::{self, Write};

/// Writes the JSON of [`PixelTrace::to_json`]`(shown)`, pretty-printed, byte for byte as
/// `serde_json::to_writer_pretty` writes that value.
///
/// # Errors
/// Those of `w`, and serde_json's (as `io::Error`s).
pub fn write_trace(w: &mut dyn Write, trace: &PixelTrace, shown: usize) -> io::Result<()> {
    let Some(tree) = trace.samples.get(shown) else {
        // No such sample: there is no tree to repeat, and nothing long to stream.
        return serde_json::to_writer_pretty(w, &trace.to_json(shown)).map_err(io::Error::from);
    };
    let bare = PixelTrace { samples: Vec::new(), ..shallow(trace) };
    let skeleton = serde_json::to_value(super::json::TraceJson {
        trace: &bare,
        sample: shown,
        truncated: trace.truncated(),
        ray_cap: tree.ray_cap,
        unrecorded_rays: trace.samples.iter().map(|s| s.unrecorded_rays).sum::<u64>(),
        rays: &[],
        events: &[],
    })?;
    write_object(w, 0, skeleton, &mut |w, key, indent| match key {
        "samples" => write_list(w, indent, &trace.samples, &mut |w, t, indent| write_tree(w, t, indent)),
        "rays" => write_list(w, indent, &tree.rays, &mut write_item),
        "events" => write_list(w, indent, &tree.events, &mut write_item),
        _ => Ok(false),
    })
}

/// One sample's tree, its rays and events streamed.
fn write_tree(w: &mut dyn Write, tree: &RayTree, indent: usize) -> io::Result<()> {
    let bare = RayTree {
        scene: tree.scene.clone(),
        pixel: tree.pixel,
        color: tree.color,
        sample: tree.sample.clone(),
        rays: Vec::new(),
        events: Vec::new(),
        ray_cap: tree.ray_cap,
        truncated: tree.truncated,
        unrecorded_rays: tree.unrecorded_rays,
    };
    write_object(w, indent, serde_json::to_value(&bare)?, &mut |w, key, indent| match key {
        "rays" => write_list(w, indent, &tree.rays, &mut write_item),
        "events" => write_list(w, indent, &tree.events, &mut write_item),
        _ => Ok(false),
    })
}

/// The pixel's own fields, without its samples (which are streamed).
fn shallow(trace: &PixelTrace) -> PixelTrace {
    PixelTrace {
        scene: trace.scene.clone(),
        pixel: trace.pixel,
        color: trace.color,
        samples_per_pixel: trace.samples_per_pixel,
        sampler: trace.sampler,
        methods: trace.methods,
        ray_budget: trace.ray_budget,
        budget_exhausted: trace.budget_exhausted,
        traced_rays: trace.traced_rays,
        sampling: trace.sampling,
        samples: Vec::new(),
    }
}

/// Writes the object `skeleton` at nesting depth `indent`. For each key, `streamed` may
/// write the value itself (returning true); otherwise the skeleton's value is written.
fn write_object(
    w: &mut dyn Write,
    indent: usize,
    skeleton: Value,
    streamed: &mut dyn FnMut(&mut dyn Write, &str, usize) -> io::Result<bool>,
) -> io::Result<()> {
    let Value::Object(map) = skeleton else { return write_value(w, &skeleton, indent) };
    if map.is_empty() {
        return w.write_all(b"{}");
    }
    w.write_all(b"{\n")?;
    let last = map.len() - 1;
    for (i, (key, value)) in map.iter().enumerate() {
        pad(w, indent + 1)?;
        serde_json::to_writer(&mut *w, key)?;
        w.write_all(b": ")?;
        if !streamed(w, key, indent + 1)? {
            write_value(w, value, indent + 1)?;
        }
        w.write_all(if i == last { b"\n" } else { b",\n" })?;
    }
    pad(w, indent)?;
    w.write_all(b"}")
}

/// Writes `items` as a JSON list at depth `indent`, each by `item`. Returns true (written).
fn write_list<T>(
    w: &mut dyn Write,
    indent: usize,
    items: &[T],
    item: &mut dyn FnMut(&mut dyn Write, &T, usize) -> io::Result<()>,
) -> io::Result<bool> {
    if items.is_empty() {
        w.write_all(b"[]")?;
        return Ok(true);
    }
    w.write_all(b"[\n")?;
    for (i, x) in items.iter().enumerate() {
        pad(w, indent + 1)?;
        item(w, x, indent + 1)?;
        w.write_all(if i + 1 == items.len() { b"\n" } else { b",\n" })?;
    }
    pad(w, indent)?;
    w.write_all(b"]")?;
    Ok(true)
}

/// One item of a list, through `Value` as the whole document would be (so its keys are
/// sorted the same way).
fn write_item<T: Serialize>(w: &mut dyn Write, x: &T, indent: usize) -> io::Result<()> {
    write_value(w, &serde_json::to_value(x)?, indent)
}

/// `value` pretty-printed, its lines after the first indented to depth `indent`.
fn write_value(w: &mut dyn Write, value: &Value, indent: usize) -> io::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    let mut lines = text.split('\n');
    if let Some(first) = lines.next() {
        w.write_all(first.as_bytes())?;
    }
    for line in lines {
        w.write_all(b"\n")?;
        pad(w, indent)?;
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// The indentation of depth `indent` (serde_json's pretty layout: two spaces a level).
fn pad(w: &mut dyn Write, indent: usize) -> io::Result<()> {
    for _ in 0..indent {
        w.write_all(b"  ")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    /// The streamed JSON equals the whole value pretty-printed, byte for byte, for one
    /// sample and many, every sample shown, a truncated tree and an exhausted budget.
    #[test]
    fn the_streamed_json_is_the_whole_value_written_out() {
        let dir = env!("CARGO_MANIFEST_DIR");
        let cases: [(&str, u32, u32, Option<u32>); 4] = [
            ("scenes/default.json", 320, 200, None),
            ("scenes/soft-shadows.json", 240, 300, None),
            ("scenes/mirror-glass.json", 330, 250, Some(3)),
            ("scenes/glossy.json", 200, 150, None),
        ];
        let mut truncated = false;
        for (file, x, y, budget) in cases {
            let mut scene = Scene::from_json_file(format!("{dir}/{file}")).unwrap();
            if let Some(b) = budget {
                scene.settings.ray_budget = Some(u64::from(b));
            }
            let trace = crate::trace_pixel(&scene, x, y).unwrap();
            truncated |= trace.budget_exhausted;
            for shown in [0, trace.samples.len() - 1] {
                let whole = serde_json::to_string_pretty(&trace.to_json(shown)).unwrap();
                let mut streamed = Vec::new();
                write_trace(&mut streamed, &trace, shown).unwrap();
                assert_eq!(String::from_utf8(streamed).unwrap(), whole, "{file} ({x}, {y}), sample {shown}");
            }
        }
        assert!(truncated, "one case exhausts its budget");
    }
}
