//! `rayscope check` warns about fields that do nothing in their scene; no shipped scene has
//! any.

use rayscope::Scene;
use std::path::PathBuf;

/// A scene with one of every field that does nothing.
const IDLE: &str = r#"{
  "camera": { "aperture": 0.1, "shutter": [0, 1] },
  "background": [0.2, 0.3, 0.4],
  "environment": { "image": "environment.png" },
  "settings": { "max_depth": 0, "cutoff": 0.01, "tolerance": 0.01, "min_samples": 4,
                "grid_resolution": [4, 4, 4], "accel": "bvh", "light_samples": 4 },
  "lights": [ { "position": [0, 5, 0], "intensity": 0 }, { "position": [0, 5, 5], "color": [0, 0, 0] } ],
  "materials": {
    "unused": { "roughness": 0.3, "ior": 1.3 },
    "used": { "roughness": 0.2, "glossy": "phong", "ior": 1.2, "priority": 2, "shininess": 10 }
  },
  "objects": [
    { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "used" },
    { "type": "sphere", "center": [2, 0, 0], "radius": 1, "material": { "glossy": "square" } }
  ]
}"#;

/// A scene with the camera fields that need samples, at one sample per pixel.
const PINHOLE: &str = r#"{
  "camera": { "aperture": 0, "focus_distance": 3 },
  "settings": { "sampler": "random", "min_samples": 4, "tolerance": 0.1, "samples_per_pixel": 8, "glossy_samples": 4 },
  "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ]
}"#;

fn warnings_of(src: &str) -> String {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/idle.json");
    let scene = Scene::from_json_str(src, &file.to_string_lossy()).unwrap_or_else(|e| panic!("{e}"));
    let prefix = format!("{}: ", file.display());
    scene.warnings.iter().map(|w| w.to_string().replacen(&prefix, "", 1)).collect::<Vec<_>>().join("\n")
}

#[test]
fn fields_that_do_nothing_are_warned_about_at_their_paths() {
    insta::assert_snapshot!("idle_fields", warnings_of(IDLE));
}

#[test]
fn a_focus_distance_without_an_aperture_is_warned_about_but_a_used_tolerance_is_not() {
    insta::assert_snapshot!("pinhole_focus", warnings_of(PINHOLE));
}

#[test]
fn no_shipped_scene_has_a_field_that_does_nothing() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut files = rayscope::scene::scene_files(&root.join("scenes"));
    files.extend(rayscope::scene::scene_files(&root.join("lessons/scenes")));
    let mut found = Vec::new();
    for file in files {
        let scene = Scene::from_json_file(&file).unwrap();
        found.extend(scene.warnings.iter().map(ToString::to_string));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn a_moving_sphere_under_a_closed_shutter_is_warned_about_at_its_center_end() {
    let src = r#"{
      "objects": [
        { "type": "sphere", "center": [0, 0, 0], "radius": 1 },
        { "type": "sphere", "center": [2, 0, 0], "radius": 1, "center_end": [3, 0, 0] }
      ]
    }"#;
    let warnings = warnings_of(src);
    // Found at the line of the second sphere, where its center_end is written.
    assert!(
        warnings.starts_with("line 4, column ")
            && warnings.contains(": objects[1].center_end: does nothing while camera.shutter is closed"),
        "{warnings}"
    );
    assert_eq!(warnings.lines().count(), 1, "{warnings}");
    // With the shutter open the same sphere blurs, and nothing is said.
    let open =
        src.replacen("{\n      \"objects\"", "{ \"camera\": { \"shutter\": [0, 1] },\n      \"objects\"", 1);
    assert_eq!(warnings_of(&open), "");
}
