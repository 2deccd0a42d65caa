//! Bad scene input is reported with file, line:column, JSON path, and what was expected.

use rayscope::{Scene, SceneError};

fn errors(json: &str) -> Vec<String> {
    match Scene::from_json_str(json, "bad.json") {
        Ok(_) => panic!("accepted a bad scene:\n{json}"),
        Err(e) => e.diagnostics().iter().map(ToString::to_string).collect(),
    }
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle in text")].matches('\n').count() + 1
}

const SPHERES: &str = r#"{
  "objects": [
    { "type": "sphere", "center": [0, 0, 0], "radius": 1 },
    { "type": "sphere", "center": [2, 0, 0], "radius": 1 },
    { "type": "sphere", "center": [4, 0, 0],
      "radius": -1 }
  ]
}"#;

#[test]
fn negative_radius_names_the_path_the_line_and_the_value() {
    let e = errors(SPHERES);
    assert_eq!(e.len(), 1, "{e:?}");
    let line = line_of(SPHERES, "\"radius\": -1");
    assert!(e[0].starts_with(&format!("bad.json: line {line}, column 17:")), "{}", e[0]);
    assert!(e[0].ends_with("objects[2].radius: must be > 0, got -1"), "{}", e[0]);
}

#[test]
fn an_unknown_field_is_an_error_not_a_silent_default() {
    let src = SPHERES.replace("\"radius\": -1", "\"radiuss\": 1");
    let e = errors(&src);
    assert!(e[0].contains("unknown field `radiuss`"), "{}", e[0]);
    assert!(e[0].contains(&format!("line {}", line_of(&src, "radiuss"))), "{}", e[0]);
    assert!(e[0].contains("objects[2]"), "{}", e[0]);
}

#[test]
fn truncated_json_names_the_line_where_it_ends() {
    let src = &SPHERES[..SPHERES.len() - 20];
    let e = errors(src);
    assert!(e[0].contains("EOF while parsing"), "{}", e[0]);
    assert!(e[0].contains(&format!("line {}", src.lines().count())), "{}", e[0]);
}

#[test]
fn every_problem_is_listed_at_once() {
    let src = r#"{ "camera": { "fov": 200 }, "lights": [ { "position": [0, 1, 0], "intensity": -2 } ],
                  "objects": [ { "type": "plane", "normal": [0, 0, 0] } ] }"#;
    let e = errors(src);
    let joined = e.join("\n");
    assert_eq!(e.len(), 3, "{joined}");
    assert!(joined.contains("camera.fov: must be between 0 and 180 degrees, got 200"));
    assert!(joined.contains("lights[0].intensity: must be ≥ 0, got -2"));
    assert!(joined.contains("objects[0].normal: must be a non-zero direction"));
}

#[test]
fn a_missing_material_reference_lists_the_known_ones() {
    let src = r#"{ "materials": { "glass": {}, "mirror": {} },
                  "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glas" } ] }"#;
    let e = errors(src);
    assert!(
        e[0].contains("objects[0].material: no material named `glas` (known: glass, mirror)"),
        "{}",
        e[0]
    );
}

#[test]
fn degenerate_cameras_are_refused() {
    let e = errors(r#"{ "camera": { "position": [1, 2, 3], "look_at": [1, 2, 3] } }"#);
    assert!(e[0].contains("camera.look_at: equals camera.position"), "{}", e[0]);
    let e = errors(r#"{ "camera": { "position": [0, 0, 0], "look_at": [0, 5, 0], "up": [0, 2, 0] } }"#);
    assert!(e[0].contains("camera.up: [0.0, 2.0, 0.0] is parallel to the view direction"), "{}", e[0]);
    let e = errors(r#"{ "camera": { "width": 0 } }"#);
    assert!(e[0].contains("camera.width: must be between 1 and 16384 pixels, got 0"), "{}", e[0]);
}

#[test]
fn fields_of_another_shape_and_missing_fields_are_named() {
    let e = errors(
        r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "normal": [0, 1, 0] } ] }"#,
    );
    assert!(
        e[0].contains("objects[0].normal: a sphere has no `normal` (its fields: center, radius, center_end)"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0] } ] }"#);
    assert!(e[0].contains("objects[0]: a sphere needs `radius`"), "{}", e[0]);
    let e = errors(r#"{ "objects": [ { "type": "cube" } ] }"#);
    assert!(e[0].contains("unknown variant `cube`"), "{}", e[0]);
}

#[test]
fn numbers_too_large_for_a_double_and_wrong_types_are_reported() {
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 1e999, 0], "radius": 1 } ] }"#);
    assert!(e[0].contains("number out of range"), "{}", e[0]);
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 0], "radius": 1 } ] }"#);
    assert!(e[0].contains("objects[0].center") && e[0].contains("expected an array of length 3"), "{}", e[0]);
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": "one" } ] }"#);
    assert!(e[0].contains("objects[0].radius: invalid type: string \"one\", expected f64"), "{}", e[0]);
}

#[test]
fn boxes_must_have_volume_and_coefficients_stay_in_range() {
    let e = errors(r#"{ "objects": [ { "type": "box", "min": [0, 0, 0], "max": [1, 0, 1] } ] }"#);
    assert!(e[0].contains("objects[0].max: must exceed min on every axis; on axis y"), "{}", e[0]);
    let e = errors(r#"{ "materials": { "m": { "reflective": 1.5 } } }"#);
    assert!(e[0].contains("materials.m.reflective: must be between 0 and 1, got 1.5"), "{}", e[0]);
}

#[test]
fn a_degenerate_triangle_is_a_warning_not_an_error() {
    let s = Scene::from_json_str(
        r#"{ "objects": [ { "type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [2, 0, 0]] } ] }"#,
        "t.json",
    )
    .unwrap();
    assert_eq!(s.warnings.len(), 1);
    assert!(s.warnings[0].to_string().contains("objects[0].vertices: the triangle is degenerate"));
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let e = Scene::from_json_file("no/such/scene.json").unwrap_err();
    assert!(matches!(e, SceneError::Io { .. }));
    assert!(e.to_string().contains("no/such/scene.json"));
}

#[test]
fn a_sphere_needs_only_a_center_and_a_radius() {
    let s = Scene::from_json_str(
        r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
        "m.json",
    )
    .unwrap();
    assert_eq!(s.objects.len(), 1);
    assert_eq!(s.settings.max_depth, 5);
    assert_eq!((s.camera.width, s.camera.height), (640, 480));
}

#[test]
fn every_shipped_scene_and_the_builtin_default_are_valid() {
    for name in super::common::shipped_names() {
        let s =
            Scene::from_json_file(super::common::scene_path(&name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    }
    assert!(!Scene::builtin_default().objects.is_empty());
}
