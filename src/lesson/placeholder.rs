//! Live numbers: `{…}` placeholders in narration filled from the step's own trace.

use crate::raytree::{PixelTrace, RayRecord, RayTree};
use crate::{Color, Scene};

/// What a placeholder is filled from: the step's scene, pixel trace and shown sample.
pub struct Source<'a> {
    /// The scene as traced (for object names).
    pub scene: &'a Scene,
    /// The pixel's trace.
    pub trace: &'a PixelTrace,
    /// The tree of the sample shown.
    pub tree: &'a RayTree,
}

/// A number as lessons print it: 4 decimals (`0.0400`), never `-0.0000`; a number too small
/// for 4 decimals but not zero in scientific notation with 3 digits (`2.38e-16`), so that
/// the t of a self-intersecting shadow ray does not read as 0.
#[must_use]
pub fn number(x: f64) -> String {
    if x != 0.0 && x.abs() < 5e-5 {
        return format!("{x:.2e}");
    }
    fixed(x)
}

/// 4 decimals, never `-0.0000`: how vector components print (a component of 1e-16 is
/// rounding, not news).
fn fixed(x: f64) -> String {
    let s = format!("{x:.4}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// A vector as lessons print it: `(x, y, z)`, each with 4 decimals.
#[must_use]
pub fn vector(v: Color) -> String {
    format!("({}, {}, {})", fixed(v.x), fixed(v.y), fixed(v.z))
}

/// An angle in degrees as lessons print it: `41.8°`.
#[must_use]
pub fn degrees(cos: f64) -> String {
    let d = cos.clamp(-1.0, 1.0).acos().to_degrees();
    format!("{d:.1}°")
}

/// Fills every placeholder of `text`; the error names every one that fails.
/// `{{` and `}}` are literal braces.
pub fn fill(text: &str, source: &Source<'_>) -> Result<String, Vec<String>> {
    let mut errors = Vec::new();
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(['{', '}']) {
        out.push_str(&rest[..i]);
        let tail = &rest[i..];
        if let Some(t) = tail.strip_prefix("{{") {
            out.push('{');
            rest = t;
        } else if let Some(t) = tail.strip_prefix("}}") {
            out.push('}');
            rest = t;
        } else if let Some(t) = tail.strip_prefix('}') {
            errors.push("a `}` with no `{` (write `}}` for a literal brace)".to_owned());
            rest = t;
        } else {
            let Some(end) = tail.find('}') else {
                errors.push("a `{` with no `}` (write `{{` for a literal brace)".to_owned());
                rest = "";
                break;
            };
            let name = &tail[1..end];
            match value_of(name.trim(), source) {
                Ok(value) => out.push_str(&value),
                Err(why) => errors.push(format!("placeholder `{{{name}}}`: {why}")),
            }
            rest = &tail[end + 1..];
        }
    }
    out.push_str(rest);
    if errors.is_empty() { Ok(out) } else { Err(errors) }
}

/// How narration names an object: its name, or its type and index (`sphere #2`).
fn object_name(scene: &Scene, index: usize) -> String {
    match scene.objects.get(index) {
        Some(o) => o.name.to_owned_name().unwrap_or_else(|| format!("{} #{index}", o.shape.type_name())),
        None => format!("object #{index}"),
    }
}

fn value_of(name: &str, s: &Source<'_>) -> Result<String, String> {
    let words: Vec<&str> = name.split_whitespace().collect();
    let tree = s.tree;
    Ok(match words.as_slice() {
        ["pixel", "color"] => vector(s.trace.color),
        ["pixel"] => format!("({}, {})", s.trace.pixel[0], s.trace.pixel[1]),
        ["rays"] => tree.rays.len().to_string(),
        ["events"] => tree.events.len().to_string(),
        ["samples"] => s.trace.samples.len().to_string(),
        ["samples", what @ ("limit" | "stop" | "error")] => {
            let a = s.trace.sampling.as_ref().ok_or_else(|| {
                format!("`samples {what}` needs adaptive sampling (settings.tolerance in the scene)")
            })?;
            match *what {
                "limit" => a.limit.to_string(),
                "stop" => a.stop.name().replace('_', " "),
                _ => a.std_error.map_or_else(|| "none".to_string(), number),
            }
        }
        ["objects"] => s.scene.objects.len().to_string(),
        ["accel"] => s.scene.acceleration.kind().name().to_owned(),
        ["tests"] => tree.rays.iter().map(|r| u64::from(r.cost.tests())).sum::<u64>().to_string(),
        ["sample", "position"] => {
            let [u, v] = tree.sample.camera.position;
            format!("({}, {})", number(u), number(v))
        }
        ["sample", "time"] => number(
            tree.sample
                .camera
                .time
                .ok_or("`sample time` needs a scene with moving spheres (a shutter interval)")?,
        ),
        ["sample", "lens"] => {
            let [u, v] = tree.sample.camera.lens.ok_or("`sample lens` needs a camera with an aperture")?;
            format!("({}, {})", number(u), number(v))
        }
        ["ray", n, field @ ..] => {
            let id = n.parse::<usize>().map_err(|_| format!("`{n}` is not a ray number"))?;
            let ray = tree.rays.get(id).ok_or_else(|| {
                format!("the tree has {}", crate::limits::counted(tree.rays.len() as u64, "ray"))
            })?;
            ray_value(ray, field, s.scene)?
        }
        _ => return Err(unknown(name, &PLACEHOLDERS, "")),
    })
}

/// Every placeholder but the per-ray ones (`ray N` and a field of [`RAY_FIELDS`]).
pub const PLACEHOLDERS: [&str; 14] = [
    "pixel color",
    "pixel",
    "rays",
    "events",
    "samples",
    "samples limit",
    "samples stop",
    "samples error",
    "objects",
    "accel",
    "tests",
    "sample position",
    "sample time",
    "sample lens",
];

/// The fields of `{ray N …}`.
pub const RAY_FIELDS: [&str; 26] = [
    "t",
    "kind",
    "depth",
    "weight",
    "object",
    "point",
    "normal",
    "origin",
    "direction",
    "color",
    "local",
    "stop",
    "fresnel R",
    "fresnel T",
    "fresnel n1",
    "fresnel n2",
    "fresnel cos_i",
    "fresnel cos_t",
    "theta_i",
    "theta_t",
    "cost",
    "cost tests",
    "cost boxes",
    "cost primitives",
    "cost nodes",
    "cost cells",
];

/// `unknown placeholder`, with the likeliest of `known` it is a typo of (`{pixel colour}`:
/// did you mean `{pixel color}`?), written after `prefix` (`ray 3 ` for a ray's field).
fn unknown(name: &str, known: &[&str], prefix: &str) -> String {
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ");
    match crate::limits::likely_typo(&name, known.iter().copied()) {
        Some((_, k)) => format!("unknown placeholder (did you mean `{{{prefix}{k}}}`?)"),
        None => "unknown placeholder".into(),
    }
}

fn ray_value(ray: &RayRecord, field: &[&str], scene: &Scene) -> Result<String, String> {
    let id = ray.id;
    let hit = || ray.hit.as_ref().ok_or_else(|| format!("ray {id} hits nothing"));
    let fresnel = || ray.fresnel.ok_or_else(|| format!("ray {id} has no Fresnel split"));
    let cos_t =
        || fresnel()?.cos_t.ok_or_else(|| format!("ray {id} is totally internally reflected: no cos_t"));
    Ok(match field {
        ["t"] => number(hit()?.t),
        ["kind"] => ray.kind.name().to_owned(),
        ["depth"] => ray.depth.to_string(),
        ["weight"] => number(ray.weight),
        ["object"] => object_name(scene, hit()?.object.index),
        ["point"] => vector(hit()?.point),
        ["normal"] => vector(hit()?.normal),
        ["origin"] => vector(ray.origin),
        ["direction"] => vector(ray.direction),
        ["color"] => vector(ray.color),
        ["local"] => vector(ray.local.ok_or_else(|| format!("ray {id} has no local colour"))?),
        ["stop"] => {
            ray.stop.ok_or_else(|| format!("ray {id} did not stop: it has children"))?.name().to_owned()
        }
        ["fresnel", "R"] => number(fresnel()?.reflectance),
        ["fresnel", "T"] => number(fresnel()?.transmittance),
        ["fresnel", "n1"] => number(fresnel()?.n1),
        ["fresnel", "n2"] => number(fresnel()?.n2),
        ["fresnel", "cos_i"] => number(fresnel()?.cos_i),
        ["fresnel", "cos_t"] => number(cos_t()?),
        ["theta_i"] => degrees(fresnel()?.cos_i),
        ["theta_t"] => degrees(cos_t()?),
        ["cost"] => ray.cost.describe(),
        ["cost", "tests"] => ray.cost.tests().to_string(),
        ["cost", "boxes"] => ray.cost.boxes_tested.to_string(),
        ["cost", "primitives"] => ray.cost.primitives_tested.to_string(),
        ["cost", "nodes"] => ray.cost.nodes_visited.to_string(),
        ["cost", "cells"] => ray.cost.cells_visited.to_string(),
        _ => {
            // The likeliest field, judged on the field alone (`ray 0 ` is no part of a typo).
            return Err(unknown(&field.join(" "), &RAY_FIELDS, &format!("ray {id} ")));
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_vectors_and_angles() {
        assert_eq!(number(0.04), "0.0400");
        assert_eq!(number(-0.00004), "-4.00e-5");
        assert_eq!(number(2.38e-16), "2.38e-16");
        assert_eq!(number(0.00006), "0.0001");
        assert_eq!(number(-0.0), "0.0000");
        assert_eq!(number(-1.5), "-1.5000");
        assert_eq!(vector(Color::new(1.0, -0.25, 0.0)), "(1.0000, -0.2500, 0.0000)");
        assert_eq!(vector(Color::new(1.1e-16, -1e-9, 1.0)), "(0.0000, 0.0000, 1.0000)");
        assert_eq!(degrees(0.5), "60.0°");
        assert_eq!(degrees(1.0), "0.0°");
    }

    #[test]
    fn braces() {
        let scene = Scene::builtin_default();
        let trace = crate::trace_pixel(&scene, 0, 0).unwrap();
        let source = Source { scene: &scene, trace: &trace, tree: trace.tree() };
        assert_eq!(fill("{{x}} {pixel}", &source).unwrap(), "{x} (0, 0)");
        assert_eq!(fill("a } b", &source).unwrap_err().len(), 1);
        assert!(fill("a {pixel", &source).unwrap_err()[0].contains("no `}`"));
        assert_eq!(fill("{x} {y}", &source).unwrap_err().len(), 2);
    }

    #[test]
    fn every_listed_placeholder_is_known_and_typos_get_a_suggestion() {
        let scene = Scene::builtin_default();
        let trace = crate::trace_pixel(&scene, 320, 240).unwrap();
        let source = Source { scene: &scene, trace: &trace, tree: trace.tree() };
        let known = PLACEHOLDERS
            .iter()
            .map(|p| (*p).to_owned())
            .chain(RAY_FIELDS.iter().map(|f| format!("ray 0 {f}")));
        for p in known {
            // Known: filled, or refused for a reason of this tree (no lens, no split).
            if let Err(why) = value_of(&p, &source) {
                assert!(!why.contains("unknown placeholder"), "{p}: {why}");
            }
        }
        let why = |p: &str| value_of(p, &source).unwrap_err();
        assert_eq!(why("pixel colour"), "unknown placeholder (did you mean `{pixel color}`?)");
        assert_eq!(why("ray 0 wieght"), "unknown placeholder (did you mean `{ray 0 weight}`?)");
        assert_eq!(why("samples  stopp"), "unknown placeholder (did you mean `{samples stop}`?)");
        assert_eq!(why("bogus"), "unknown placeholder");
        // A one-letter field is no typo of another (`ray 0 ` does not count as letters).
        assert_eq!(why("ray 0 x"), "unknown placeholder");
        assert_eq!(why("ray 0 zz"), "unknown placeholder");
    }
}
