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
    assert!(e[0].contains("unknown field `radiuss` (did you mean `radius`?)"), "{}", e[0]);
    assert!(e[0].contains(&format!("line {}", line_of(&src, "radiuss"))), "{}", e[0]);
    assert!(e[0].contains("objects[2]"), "{}", e[0]);
}

#[test]
fn an_unknown_field_of_an_object_lists_the_fields_of_its_own_type() {
    let src = SPHERES.replace("\"radius\": -1", "\"radiuss\": 1");
    let e = errors(&src);
    assert!(
        e[0].contains(
            "expected one of `type`, `name`, `material`, `center`, `radius`, `center_end` (the fields of a sphere)"
        ),
        "{}",
        e[0]
    );
    // A plane's list has no radius, and so no "did you mean" either.
    let plane = r#"{ "objects": [ { "type": "plane", "normal": [0, 1, 0], "radiuss": 1 } ] }"#;
    let e = errors(plane);
    assert!(
        e[0].ends_with("unknown field `radiuss`, expected one of `type`, `name`, `material`, `point`, `normal` (the fields of a plane)"),
        "{}",
        e[0]
    );
    // An object whose type is not known keeps the whole list.
    let odd = r#"{ "objects": [ { "type": "cone", "radiuss": 1 } ] }"#;
    assert!(errors(odd).iter().all(|e| !e.contains("(the fields of")), "{:?}", errors(odd));
}

#[test]
fn truncated_json_names_the_line_where_it_ends() {
    let src = &SPHERES[..SPHERES.len() - 20];
    let e = errors(src);
    assert!(e[0].contains("the file ends"), "{}", e[0]);
    assert!(e[0].contains(&format!("line {}", src.lines().count())), "{}", e[0]);
}

#[test]
fn every_problem_is_listed_at_once() {
    let src = r#"{ "camera": { "fov": 200 }, "lights": [ { "position": [0, 1, 0], "intensity": -2 } ],
                  "objects": [ { "type": "plane", "normal": [0, 0, 0] } ] }"#;
    let e = errors(src);
    let joined = e.join("\n");
    assert_eq!(e.len(), 3, "{joined}");
    assert!(joined.contains("camera.fov: must be more than 0 and less than 180 degrees, got 200"));
    assert!(joined.contains("lights[0].intensity: must be ≥ 0, got -2"));
    assert!(joined.contains("objects[0].normal: must be a non-zero direction"));
}

#[test]
fn problems_of_type_and_of_value_are_listed_in_one_run_in_file_order() {
    let src = r#"{
  "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "fov": -5 },
  "materials": { "m": { "color": "red" } },
  "objects": [
    { "type": "sphere", "center": [0, 0, 0], "radius": "one", "material": "m" },
    { "type": "sphere", "center": [0, 0, 0], "radius": -2, "material": "m" },
    { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "nope" }
  ]
}"#;
    let e = errors(src);
    let joined = e.join("\n");
    assert_eq!(e.len(), 5, "{joined}");
    let expected = [
        ("camera.fov: must be more than 0 and less than 180 degrees, got -5", "\"fov\""),
        ("materials.m.color: invalid type: string \"red\"", "\"red\""),
        ("objects[0].radius: invalid type: string \"one\"", "\"one\""),
        ("objects[1].radius: must be > 0, got -2", "-2"),
        ("objects[2].material: no material named `nope`", "\"nope\""),
    ];
    for ((what, needle), line) in expected.iter().zip(&e) {
        assert!(line.contains(what), "{what}: {joined}");
        assert!(line.starts_with(&format!("bad.json: line {}, ", line_of(src, needle))), "{line}");
    }
    // The parts set aside are not blamed for the values of what replaced them: a plain
    // sphere stands for objects[0], the default material for m, and neither is an error.
    assert!(!joined.contains("objects[0].material"), "{joined}");
    // Past the limit, the problems of both kinds are counted in one last line.
    let mut objects = Vec::new();
    for i in 0..300 {
        let radius = if i % 2 == 0 { "\"x\"" } else { "-1" };
        objects.push(format!(r#"{{ "type": "sphere", "center": [0, 0, 0], "radius": {radius} }}"#));
    }
    let e = errors(&format!(r#"{{ "objects": [{}] }}"#, objects.join(",\n")));
    assert_eq!(e.len(), rayscope::limits::MAX_DIAGNOSTICS + 1, "{e:?}");
    // It belongs to no place in the file, so it names none.
    assert!(e.last().unwrap().ends_with(": and 200 more like these, not shown"), "{e:?}");
    assert!(!e.last().unwrap().contains("line "), "{e:?}");
    assert!(
        e[0].contains("objects[0].radius: invalid type") && e[1].contains("objects[1].radius: must be > 0"),
        "{e:?}"
    );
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
    assert!(e[0].contains("camera.up: [0, 2, 0] is parallel to the view direction"), "{}", e[0]);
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
    assert!(e[0].contains("unknown value `cube`"), "{}", e[0]);
}

#[test]
fn numbers_too_large_for_a_double_and_wrong_types_are_reported() {
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 1e999, 0], "radius": 1 } ] }"#);
    assert!(
        e[0].ends_with("objects[0].center[1]: the number 1e999 is out of range: numbers must be within ±1.7976931348623157e308"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 0], "radius": 1 } ] }"#);
    assert!(e[0].ends_with("objects[0].center: expected 3 numbers [x, y, z], got 2"), "{}", e[0]);
    let e = errors(r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": "one" } ] }"#);
    assert!(e[0].contains("objects[0].radius: invalid type: string \"one\", expected a number"), "{}", e[0]);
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

#[test]
fn a_wrong_number_of_elements_says_how_many_were_expected_and_given() {
    let src =
        "{ \"objects\": [\n  { \"type\": \"sphere\",\n    \"center\": [0, 0, 0, 1], \"radius\": 1 } ] }";
    let e = errors(src);
    assert_eq!(e, ["bad.json: line 3, column 15: objects[0].center: expected 3 numbers [x, y, z], got 4"]);
    let e =
        errors(r#"{ "objects": [ { "type": "triangle", "vertices": [[0, 0, 0], [1, 0], [0, 1, 0]] } ] }"#);
    assert!(e[0].ends_with("objects[0].vertices[1]: expected 3 numbers [x, y, z], got 2"), "{}", e[0]);
    let e = errors(r#"{ "objects": [ { "type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0]] } ] }"#);
    assert!(
        e[0].ends_with("objects[0].vertices: expected 3 vertices [[x, y, z], [x, y, z], [x, y, z]], got 2"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "background": [1, 1, 1, 1] }"#);
    assert!(e[0].ends_with("background: expected 3 numbers [r, g, b], got 4"), "{}", e[0]);
    let e = errors(r#"{ "camera": { "shutter": [0] } }"#);
    assert!(e[0].ends_with("camera.shutter: expected 2 numbers [t0, t1], got 1"), "{}", e[0]);
    let e = errors(r#"{ "lights": [ { "position": 5 } ] }"#);
    assert!(
        e[0].contains("lights[0].position: invalid type: integer `5`, expected 3 numbers [x, y, z]"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "lights": [ { "position": [0, "up", 0] } ] }"#);
    assert!(
        e[0].contains("lights[0].position[1]: invalid type: string \"up\", expected a number"),
        "{}",
        e[0]
    );
}

#[test]
fn a_byte_order_mark_is_accepted_and_positions_stay_right() {
    let src = format!("\u{feff}{SPHERES}");
    let e = errors(&src);
    let line = line_of(SPHERES, "\"radius\": -1");
    assert_eq!(e, [format!("bad.json: line {line}, column 17: objects[2].radius: must be > 0, got -1")]);
    let ok = format!("\u{feff}{}", r#"{ "camera": { "fov": 30 } }"#);
    assert!(Scene::from_json_str(&ok, "bom.json").is_ok());
    let e = errors("\u{feff}{ \"camera\": { \"fov\": 0 } }");
    assert!(e[0].starts_with("bad.json: line 1, column 22: camera.fov:"), "{}", e[0]);
}

#[test]
fn an_unreadable_file_names_its_cause_once() {
    let e = Scene::from_json_file("nope.json").unwrap_err();
    let message = e.to_string();
    assert!(message.starts_with("cannot read scene file nope.json: "), "{message}");
    assert_eq!(message.matches("no such file or folder").count(), 1, "{message}");
    assert!(!message.contains("os error"), "{message}");
    // The cause is in the message, so it is not given again as the source (anyhow's `{:#}`
    // and other reports print the whole chain).
    assert!(std::error::Error::source(&e).is_none());
}

#[test]
fn invalid_utf8_is_reported_at_its_line_and_column() {
    let path = std::env::temp_dir().join(format!("rayscope-latin1-{}.json", std::process::id()));
    std::fs::write(&path, b"{\n  \"name\": \"caf\xe9\"\n}").unwrap();
    let e = Scene::from_json_file(&path).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    let d = e.diagnostics();
    assert_eq!(d.len(), 1, "{e}");
    assert_eq!((d[0].line, d[0].column, d[0].path.as_str()), (2, 15, "(root)"));
    assert_eq!(d[0].message, "the file is not UTF-8 text: byte 0xE9 at byte offset 16 is not valid UTF-8");
}

#[test]
fn echoed_values_are_short() {
    let e = errors(r#"{ "camera": { "fov": 1e308 } }"#);
    assert!(
        e[0].ends_with("camera.fov: must be more than 0 and less than 180 degrees, got 1e308"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "camera": { "width": 1e308 } }"#);
    assert!(
        e[0].contains(
            "camera.width: invalid type: the number 1e308 has a fraction or exponent (write the whole number without one), expected a whole number, and this field must be between 1 and 16384 pixels"
        ),
        "{}",
        e[0]
    );
    // A whole number too large for 64 bits is read as a float; it has no fraction to blame.
    let e = errors(r#"{ "camera": { "width": 18446744073709551617 } }"#);
    assert!(e[0].contains("camera.width: invalid type: whole number out of range"), "{}", e[0]);
    let e = errors(r#"{ "camera": { "width": -0 } }"#);
    assert!(e[0].contains("camera.width: invalid type: negative zero `-0`"), "{}", e[0]);
    let long = "x".repeat(1_000_000);
    for src in [
        format!(
            r#"{{ "objects": [ {{ "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "{long}" }} ] }}"#
        ),
        format!(r#"{{ "objects": [ {{ "type": "sphere", "{long}": 1 }} ] }}"#),
        format!(r#"{{ "camera": {{ "fov": "{long}" }} }}"#),
        format!(r#"{{ "materials": {{ "{long}": {{ "ior": 0 }} }} }}"#),
        format!(r#"{{ "objects": [ {{ "type": "{long}" }} ] }}"#),
    ] {
        let e = errors(&src);
        let joined = e.join("\n");
        assert!(joined.len() < 1000, "{} characters:\n{}", joined.len(), &joined[..2000.min(joined.len())]);
        assert!(joined.contains("… (1000000 characters)"), "{joined}");
    }
}

#[test]
fn a_rect_light_too_small_for_its_area_to_be_a_number_is_told_so() {
    let e = errors(
        r#"{ "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [1e-200, 0, 0], "v": [0, 0, 1e-200] } ] }"#,
    );
    assert!(
        e[0].contains("must span an area") && e[0].contains("so short that the area they span rounds to 0"),
        "{}",
        e[0]
    );
    // Parallel edges are not called short.
    let e = errors(
        r#"{ "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [4, 0, 0] } ] }"#,
    );
    assert!(!e[0].contains("so short"), "{}", e[0]);
}

#[test]
fn vectors_print_as_json_arrays() {
    let e = errors(
        r#"{ "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [4, 0, 0] } ] }"#,
    );
    assert!(
        e[0].ends_with(
            "lights[0].v: the edges u and v must span an area, got u = [2, 0, 0] and v = [4, 0, 0]"
        ),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "objects": [ { "type": "plane", "normal": [0, 0, 0] } ] }"#);
    assert!(e[0].ends_with("objects[0].normal: must be a non-zero direction, got [0, 0, 0]"), "{}", e[0]);
}

#[test]
fn a_material_defined_twice_is_an_error_at_its_second_definition() {
    let src = "{ \"materials\": {\n    \"glass\": { \"ior\": 1.5 },\n    \"red\": {},\n    \"glass\": { \"ior\": 1.3 } } }";
    let e = errors(src);
    assert_eq!(e, ["bad.json: line 4, column 5: materials.glass: defined twice (first at line 2, column 5)"]);
    // Listed with the other problems, of values and of shapes.
    let e = errors(&src.replace("\"red\": {}", "\"red\": { \"ior\": -1 }"));
    assert_eq!(e.len(), 2, "{e:?}");
    let e = errors(&src.replace("\"red\": {}", "\"red\": { \"color\": [1, 1] }"));
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].ends_with("materials.red.color: expected 3 numbers [r, g, b], got 2"), "{e:?}");
    assert!(e[1].ends_with("materials.glass: defined twice (first at line 2, column 5)"), "{e:?}");
}

#[test]
fn numbers_too_large_for_a_double_do_not_hide_the_other_problems() {
    let src = r#"{
  "camera": { "position": [0, 0, 5], "aperture": -1e999 },
  "materials": { "m": { "color": [1, 1e400, 1] } },
  "lights": [ { "position": [0, 5, 0], "intensity": -1 }, { "position": [0, 5, 1e309] } ],
  "objects": [
    { "type": "sphere", "name": "   ", "center": [0, 0, 0], "radius": 1, "material": "m" },
    { "type": "sphere", "center": [0, 0, 0], "radius": 2e308 },
    { "type": "sphere", "center": [0, 0, 0], "radius": -1, "material": "nope" }
  ]
}"#;
    let e = errors(src);
    let range = "is out of range: numbers must be within ±1.7976931348623157e308";
    let at = |line: usize, what: &str| {
        format!(
            "bad.json: line {line}, column {}",
            src.lines().nth(line - 1).unwrap().find(what).unwrap() + 1
        )
    };
    assert_eq!(
        e,
        [
            format!("{}: camera.aperture: the number -1e999 {range}", at(2, "-1e999")),
            format!("{}: materials.m.color[1]: the number 1e400 {range}", at(3, "1e400")),
            format!("{}: lights[0].intensity: must be ≥ 0, got -1", at(4, "-1 }")),
            format!("{}: lights[1].position[2]: the number 1e309 {range}", at(4, "1e309")),
            // Spaces the file wrote are its own, not a number masked.
            format!(
                "{}: objects[0].name: must not be empty or only spaces (leave the name out instead)",
                at(6, "\"   \"")
            ),
            format!("{}: objects[1].radius: the number 2e308 {range}", at(7, "2e308")),
            format!("{}: objects[2].radius: must be > 0, got -1", at(8, "-1")),
            format!("{}: objects[2].material: no material named `nope` (known: m)", at(8, "\"nope\"")),
        ],
    );
}

#[test]
fn object_and_light_names_used_twice_name_both_places() {
    let src = r#"{
  "lights": [ { "name": "key", "position": [0, 5, 0] },
              { "name": "key", "position": [0, 6, 0] } ],
  "objects": [
    { "type": "sphere", "name": "ball", "center": [0, 0, 0], "radius": 1 },
    { "type": "sphere", "center": [2, 0, 0], "radius": 1 },
    { "type": "sphere", "name": "ball", "center": [4, 0, 0], "radius": 1 }
  ]
}"#;
    let e = errors(src);
    assert_eq!(
        e,
        [
            "bad.json: line 3, column 25: lights[1].name: the name `key` is used twice (first at lights[0].name, line 2, column 25)",
            "bad.json: line 7, column 33: objects[2].name: the name `ball` is used twice (first at objects[0].name, line 5, column 33)",
        ]
    );
}

#[test]
fn names_are_limited_in_length() {
    let long = "n".repeat(201);
    let src = format!(
        r#"{{ "name": "{long}", "lights": [ {{ "name": "{long}", "position": [0, 5, 0] }} ],
             "materials": {{ "{long}": {{}} }},
             "objects": [ {{ "type": "plane", "name": "{long}", "normal": [0, 1, 0] }} ] }}"#
    );
    let e = errors(&src);
    assert_eq!(e.len(), 4, "{e:?}");
    for (d, path) in e.iter().zip(["name", "lights[0].name", "materials.nnnn", "objects[0].name"]) {
        assert!(d.contains(path) && d.ends_with("must be at most 200 characters, got 201"), "{d}");
    }
    let ok = "n".repeat(200);
    assert!(Scene::from_json_str(&format!(r#"{{ "name": "{ok}" }}"#), "ok.json").is_ok());
}

#[test]
fn magnitudes_are_limited_so_nothing_overflows() {
    let e = errors(r#"{ "background": [1e308, 0, 0], "materials": { "m": { "ambient": 1e308 } } }"#);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].ends_with("background[0]: colour components must be at most 1e6, got 1e308"), "{}", e[0]);
    assert!(e[1].ends_with("materials.m.ambient: must be at most 1000, got 1e308"), "{}", e[1]);
    let e = errors(
        r#"{ "objects": [ { "type": "box", "min": [-1e308, -1e308, -1e308], "max": [1e308, 1, 1] } ] }"#,
    );
    assert_eq!(e.len(), 4, "{e:?}");
    assert!(e[0].ends_with("objects[0].min[0]: must be between -1e9 and 1e9, got -1e308"), "{}", e[0]);
    let e = errors(
        r#"{ "lights": [ { "position": [0, 1, 0], "intensity": 1e7 } ], "settings": { "max_depth": 65 } }"#,
    );
    // In the order of the file.
    assert!(e[0].ends_with("lights[0].intensity: must be at most 1e6, got 1e7"), "{}", e[0]);
    assert!(e[1].ends_with("settings.max_depth: must be between 0 and 64, got 65"), "{}", e[1]);
}

#[test]
fn an_overflowing_camera_names_the_real_cause() {
    let e = errors(r#"{ "camera": { "position": [1e200, 0, 0], "look_at": [-1e200, 0, 0] } }"#);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].ends_with("camera.position[0]: must be between -1e9 and 1e9, got 1e200"), "{}", e[0]);
    assert!(e[1].ends_with("camera.look_at[0]: must be between -1e9 and 1e9, got -1e200"), "{}", e[1]);
    assert!(!e.join("\n").contains("parallel"));
    // At the limits, the camera works.
    let s = Scene::from_json_str(
        r#"{ "camera": { "position": [1e9, 1e9, 1e9], "look_at": [-1e9, -1e9, -1e9] } }"#,
        "c.json",
    );
    assert!(s.is_ok(), "{:?}", s.err().map(|e| e.to_string()));
    let e = errors(r#"{ "camera": { "position": [1e-300, 0, 0], "look_at": [2e-300, 0, 0] } }"#);
    assert!(e[0].contains("camera.look_at: is too close to camera.position"), "{}", e[0]);
}

#[test]
fn an_array_where_the_format_has_an_object_is_an_error_where_it_is() {
    // serde alone reads a struct from an array by position: these were accepted.
    for (src, at) in [
        ("[]", "line 1, column 1: (root)"),
        (r#"["a name"]"#, "line 1, column 1: (root)"),
        ("{\n  \"camera\": [[0, 0, 9], [0, 0, 0], [0, 1, 0], 170]\n}", "line 2, column 13: camera"),
        (r#"{ "settings": [] }"#, "line 1, column 15: settings"),
        (r#"{ "lights": [ [1, 2, 3] ] }"#, "line 1, column 15: lights[0]"),
    ] {
        let e = errors(src);
        assert_eq!(e.len(), 1, "{src}: {e:?}");
        assert!(
            e[0].ends_with(&format!("{at}: expected an object ({{ \"key\": value, … }}), found an array")),
            "{src}: {}",
            e[0]
        );
    }
}

#[test]
fn nan_and_infinity_are_named_and_serde_type_names_are_not() {
    for (word, src) in [
        ("NaN", r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": NaN } ] }"#),
        ("Infinity", r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": -Infinity } ] }"#),
        ("Infinity", r#"{ "camera": { "fov": Infinity } }"#),
    ] {
        let e = errors(src);
        assert!(
            e[0].contains(&format!("{word} is not a JSON number: write a finite number")),
            "{src}: {}",
            e[0]
        );
    }
    let e = errors(r#"{ "camera": 5 }"#);
    assert!(e[0].ends_with("camera: invalid type: integer `5`, expected an object"), "{}", e[0]);
    let e = errors(r#"{ "settings": { "samples_per_pixel": 4294967296 } }"#);
    assert!(
        e[0].ends_with("expected a whole number, and this field must be between 1 and 16384"),
        "{}",
        e[0]
    );
    assert!(!e[0].contains("u32"), "{}", e[0]);
}

#[test]
fn a_whole_number_out_of_its_types_range_is_told_its_fields_range() {
    for (src, path, range) in [
        (r#"{ "camera": { "width": -5 } }"#, "camera.width", "between 1 and 16384 pixels"),
        (r#"{ "camera": { "height": 99999999999 } }"#, "camera.height", "between 1 and 16384 pixels"),
        (r#"{ "settings": { "max_depth": -3 } }"#, "settings.max_depth", "between 0 and 64"),
        (r#"{ "settings": { "ray_budget": -1 } }"#, "settings.ray_budget", "between 1 and 100000000 rays"),
        (
            r#"{ "settings": { "grid_resolution": [4, -1, 4] } }"#,
            "settings.grid_resolution[1]",
            "between 1 and 256",
        ),
    ] {
        let e = errors(src);
        // A negative number is said to be negative; a positive one out of range, invalid.
        let said = if src.contains('-') { "` is negative: " } else { ": invalid value: integer `" };
        assert!(
            e[0].contains(&format!("{path}: "))
                && e[0].contains(said)
                && e[0].ends_with(&format!("expected a whole number, and this field must be {range}")),
            "{src}: {}",
            e[0]
        );
    }
    // A field without a range of its own keeps the type's words.
    let e = errors(r#"{ "materials": { "m": { "priority": -1 } }, "objects": [] }"#);
    assert!(e[0].contains("expected a whole number from 0 to 4294967295"), "{}", e[0]);
}

#[test]
fn an_escape_in_a_string_that_json_does_not_allow_is_explained() {
    for escape in [r"\ud800b", r"\udc00", r"\ud800\u0041"] {
        let e = errors(&format!(r#"{{ "name": "a{escape}", "objects": [] }}"#));
        assert!(
            e[0].ends_with(
                "name: a `\\u` escape here is one half of a UTF-16 surrogate pair (`\\ud800` to `\\udfff`) \
                 without the other; write the character itself, or both halves (`\\ud83d\\ude00` is one character)"
            ),
            "{escape}: {}",
            e[0]
        );
    }
    let e = errors(r#"{ "name": "a\q", "objects": [] }"#);
    assert!(e[0].contains("name: invalid escape: after a `\\` in a string only"), "{}", e[0]);
    // A pair, and the character itself, are fine.
    for name in [r"\ud83d\ude00", "\u{1F600}"] {
        let src = format!(r#"{{ "name": "a{name}", "objects": [] }}"#);
        assert!(Scene::from_json_str(&src, "good.json").is_ok(), "{src}");
    }
}

#[test]
fn names_are_neither_empty_nor_terminal_control_sequences() {
    let e =
        errors(r#"{ "objects": [ { "type": "sphere", "name": "", "center": [0, 0, 0], "radius": 1 } ] }"#);
    assert!(e[0].contains("objects[0].name: must not be empty"), "{}", e[0]);
    let e = errors(r#"{ "name": "a\u001b]0;TITLE\u0007b" }"#);
    assert!(e[0].contains("name: must not contain control characters; character 2 is U+001B"), "{}", e[0]);
    let e = errors(r#"{ "lights": [ { "name": "sun\nmoon", "position": [0, 1, 0] } ] }"#);
    assert!(
        e[0].contains("lights[0].name: must not contain control characters; character 4 is U+000A"),
        "{}",
        e[0]
    );
    let e = errors(r#"{ "materials": { "": { "color": [1, 0, 0] } } }"#);
    assert!(e[0].contains("the name must not be empty"), "{}", e[0]);
    let e = errors(r#"{ "lights": [ { "name": "  ", "position": [0, 1, 0] } ] }"#);
    assert!(e[0].contains("lights[0].name: must not be empty or only spaces"), "{}", e[0]);
    // Text echoed from the file never reaches the terminal as an escape sequence.
    let e = errors(
        r#"{ "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "\u001b[31mred" } ] }"#,
    );
    assert!(e[0].contains("no material named `\\u{1b}[31mred`"), "{}", e[0]);
    assert!(!e.iter().any(|m| m.contains('\u{1b}')), "{e:?}");
}

#[test]
fn a_scene_with_thousands_of_problems_counts_them_all() {
    let bad: Vec<String> =
        (0..250).map(|_| r#"{ "type": "sphere", "center": [0, 0, 0], "radius": -1 }"#.to_string()).collect();
    let src = format!(r#"{{ "objects": [ {} ] }}"#, bad.join(", "));
    let e = Scene::from_json_str(&src, "bad.json").unwrap_err();
    let d = e.diagnostics();
    assert_eq!(d.len(), rayscope::limits::MAX_DIAGNOSTICS + 1, "the first ones located, the rest counted");
    assert_eq!(rayscope::scene::problem_count(d), 250);
}

#[test]
fn an_empty_file_name_is_named_as_empty() {
    let e = errors(r#"{ "environment": { "image": "" }, "objects": [ { "type": "mesh", "file": " " } ] }"#);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].ends_with("environment.image: must name a PNG, HDR or EXR file (it is empty)"), "{}", e[0]);
    assert!(e[1].ends_with("objects[0].file: must name an OBJ file (it is empty)"), "{}", e[1]);
}

#[test]
fn a_misspelt_name_gets_a_suggestion_and_a_strange_one_does_not() {
    let e = errors(r#"{ "settings": { "sampler": "sobel" } }"#);
    assert!(e[0].contains("unknown value `sobel` (did you mean `sobol`?), expected one of"), "{}", e[0]);
    let e = errors(r#"{ "settings": { "sampler": "Stratified" } }"#);
    assert!(e[0].contains("unknown value `Stratified` (write it `stratified`)"), "{}", e[0]);
    let e = errors(r#"{ "settings": { "sampler": "xyz" } }"#);
    assert!(e[0].contains("unknown value `xyz`, expected one of") && !e[0].contains("mean"), "{}", e[0]);
    let e = errors(r#"{ "camera": { "fovv": 40 } }"#);
    assert!(e[0].contains("unknown field `fovv` (did you mean `fov`?)"), "{}", e[0]);
    let e = errors(r#"{ "name": "open"#);
    assert!(e[0].ends_with("name: the file ends inside a string (its closing `\"` is missing)"), "{}", e[0]);
}

#[test]
fn a_whole_number_is_blamed_for_what_the_file_wrote() {
    // serde reads 640.0 and a 26-digit integer alike as floating point; the file tells them apart.
    for (written, words) in [
        ("640.0", "the number 640.0 has a fraction or exponent"),
        ("6.4e2", "the number 6.4e2 has a fraction or exponent"),
        ("99999999999999999999999999", "whole number out of range, 99999999999999999999999999"),
    ] {
        let e = errors(&format!(r#"{{ "camera": {{ "width": {written} }} }}"#));
        assert!(e[0].contains(&format!("camera.width: invalid type: {words}")), "{written}: {}", e[0]);
    }
}

#[test]
fn a_name_of_a_closed_set_written_as_another_kind_of_value_says_what_it_found() {
    for (value, found) in
        [("5", "a number"), ("true", "true or false"), ("null", "null"), (r#"["sphere"]"#, "an array")]
    {
        let e = errors(&format!(
            r#"{{ "objects": [ {{ "type": {value}, "center": [0, 0, 0], "radius": 1 }} ] }}"#
        ));
        assert!(
            e[0].ends_with(&format!(
                "objects[0].type: expected one of this field's names, as a string in quotes, found {found}"
            )),
            "{}",
            e[0]
        );
    }
}

#[test]
fn a_comment_is_said_to_be_one() {
    for src in ["{\n  // the camera\n  \"camera\": {}\n}", r#"{ "camera": /* wide */ {} }"#] {
        let e = errors(src);
        assert!(
            e[0].ends_with("this looks like a comment, and JSON has no comments (remove it)"),
            "{}",
            e[0]
        );
    }
}

#[test]
fn a_file_too_deep_to_check_part_by_part_says_so() {
    let deep = format!("{}{}", "[".repeat(200), "]".repeat(200));
    let src = format!(
        r#"{{ "lights": [{{ "position": [0, 0, 0], "qq": {deep} }}], "objects": [{{ "type": "sphere", "radius": "r" }}] }}"#
    );
    let e = errors(&src);
    assert_eq!(e.len(), 2, "{e:#?}");
    assert!(
        e[1].contains("nest more than 127 levels deep here, so the rest of the file was not checked"),
        "{}",
        e[1]
    );
}

#[test]
fn every_part_of_the_wrong_type_or_shape_is_listed_not_just_the_first() {
    let src = r#"{
  "camera": {"fov": "wide"},
  "lights": [{"position": [1, 2, 3]}, {"position": [1, 2]}],
  "materials": {"a": {"diffuse": "x"}, "b": {"color": [1, 1, 1]}},
  "objects": [
    {"type": "sphere", "center": [0, 0, 0, 4]},
    {"type": "sfere", "center": [0, 0, 0]},
    {"type": "sphere", "center": [0, 0, 0], "radius": 1}
  ],
  "bogus": 1
}"#;
    let e = errors(src);
    let expected = [
        "bad.json: line 2, column 26: camera.fov: invalid type: string \"wide\"",
        "bad.json: line 3, column 52: lights[1].position: expected 3 numbers",
        "bad.json: line 4, column 34: materials.a.diffuse: invalid type: string \"x\"",
        "bad.json: line 6, column 34: objects[0].center: expected 3 numbers",
        "bad.json: line 7, column 14: objects[1].type: unknown value `sfere`",
        "bad.json: line 10, column 12: bogus: unknown field `bogus`",
    ];
    assert_eq!(e.len(), expected.len(), "{e:#?}");
    for (got, want) in e.iter().zip(expected) {
        assert!(got.starts_with(want), "{got}\n  expected to start with\n{want}");
    }
    // The good parts (light 0, material b, object 2) are not blamed.
    assert!(
        !e.iter().any(|d| d.contains("lights[0]") || d.contains("materials.b") || d.contains("objects[2]"))
    );
}

/// The column, in characters, of the first occurrence of `needle` on its line (1-based).
fn char_column_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).expect("needle in text");
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    text[line_start..at].chars().count() + 1
}

#[test]
fn a_character_that_is_not_ascii_beside_a_syntax_error_is_named_and_never_panics() {
    // Each: the scene, the character the error is at, and words the message must hold.
    let cases = [
        (r#"{"camera":{"fov":“45”},"objects":[]}"#, "“", "straight double quotes"),
        (r#"{“camera”:{}}"#, "“", "straight double quotes"),
        (r#"{"camera":{"fov":45°},"objects":[]}"#, "°", "U+00B0"),
        (r#"{"camera":{"width":−5}}"#, "−", "hyphen-minus"),
        (r#"{"objects":[{"type":"sphere","radius":１}]}"#, "１", "full-width digit"),
        (r#"{"objects":[], é}"#, "é", "only inside a string"),
        (r#"{"camera":{"fov":4é5},"objects":[]}"#, "é", "U+00E9"),
        ("{\"objects\":[]\u{a0}}", "\u{a0}", "ordinary space"),
    ];
    for (src, at, words) in cases {
        let e = errors(src);
        let column = char_column_of(src, at);
        assert!(e[0].starts_with(&format!("bad.json: line 1, column {column}:")), "{src}: {}", e[0]);
        assert!(e[0].contains(words), "{src}: {}", e[0]);
    }
    // A second byte order mark is named as one (the first is allowed).
    let e = errors("\u{feff}\u{feff}{\"objects\":[]}");
    assert!(e[0].contains("byte order mark"), "{}", e[0]);
}

#[test]
fn columns_count_characters_and_messages_do_not_depend_on_text_earlier_on_the_line() {
    // The same errors after a name of 21 two-byte letters and after one of 21 ASCII letters:
    // the same column (in characters) and the same words.
    for tail in [
        r#""camera":{"fov":200,}}"#,
        r#""camera":{"width":640.0}}"#,
        r#""camera":{"width":1e400}}"#,
        "\"objects\":[], // c\n\"x\":1}",
        "\"objects\":[] // c\n}",
    ] {
        let accented = format!("{{\"name\":\"{}\", {tail}", "é".repeat(21));
        let plain = format!("{{\"name\":\"{}\", {tail}", "a".repeat(21));
        assert_eq!(errors(&accented), errors(&plain), "{tail}");
    }
    let e = errors(r#"{"name":"ééé", "camera":{"width":640.0}}"#);
    assert!(e[0].contains("the number 640.0 has a fraction or exponent"), "{}", e[0]);
    let e = errors(r#"{"name":"ééé", "camera":{"width":1e400}}"#);
    assert!(e[0].contains("the number 1e400 is out of range"), "{}", e[0]);
    // A comment after a value is called one, as one where a key should be is.
    let e = errors("{\"name\":\"ééé\", \"objects\":[] // c\n}");
    assert!(e[0].contains("this looks like a comment"), "{}", e[0]);
}

#[test]
fn a_whole_number_written_with_a_fraction_is_named_so_also_beside_another_error() {
    let src = r#"{
  "objects": [ { "type": "sphere", "radiuss": 1 } ],
  "settings": { "max_depth": 5.0 },
  "camera": { "width": 640.0 }
}"#;
    let e = errors(src);
    let of = |path: &str| e.iter().find(|d| d.contains(path)).unwrap_or_else(|| panic!("{path}: {e:?}"));
    assert!(of("settings.max_depth").contains("the number 5.0 has a fraction or exponent"), "{e:?}");
    assert!(of("camera.width").contains("the number 640.0 has a fraction or exponent"), "{e:?}");
    assert!(!e.iter().any(|d| d.contains("out of range (shown rounded)")), "{e:?}");
}

#[test]
fn a_number_too_small_for_a_double_is_blamed_as_written() {
    let e = errors(r#"{"objects":[{"type":"sphere","center":[0,0,0],"radius":1e-400}]}"#);
    assert!(
        e[0].ends_with("must be > 0, got 0 (1e-400 in the file, too small for a double, reads as 0)"),
        "{}",
        e[0]
    );
    // A zero written as one is just 0.
    for zero in ["0", "0.0e5", "-0.0"] {
        let e = errors(&format!(r#"{{"objects":[{{"type":"sphere","center":[0,0,0],"radius":{zero}}}]}}"#));
        assert!(!e[0].contains("too small for a double"), "{zero}: {}", e[0]);
    }
}

#[test]
fn a_scene_saved_as_utf16_is_named_as_such() {
    let dir = std::env::temp_dir().join(format!("rayscope-utf16-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = r#"{ "camera": { "width": 4, "height": 3 } }"#;
    let le: Vec<u8> = text.encode_utf16().flat_map(u16::to_le_bytes).collect();
    let with_bom = [&[0xff, 0xfe][..], &le].concat();
    for (name, bytes, why) in [
        ("bom.json", with_bom, "it starts with a UTF-16 byte-order mark"),
        ("plain.json", le, "it has a zero byte at its start"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let e = Scene::from_json_file(&path).unwrap_err();
        let d = &e.diagnostics()[0];
        assert_eq!((d.line, d.column), (1, 1));
        assert!(d.message.starts_with(&format!("the file is not UTF-8 text: {why}")), "{}", d.message);
        assert!(d.message.ends_with("save it as UTF-8"), "{}", d.message);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Text that is not JSON is told how JSON writes it: a bare word in double quotes, keys in
/// double quotes, no `.5` or `01`; a negative whole number is said to be negative.
#[test]
fn text_that_is_not_json_is_told_how_json_writes_it() {
    for (src, words) in [
        (
            "hello world",
            "(root): `hello` is not a JSON value: text is written in double quotes (\"hello\"), and a scene file is one JSON object",
        ),
        ("name: x", "(root): `name` is not a JSON value"),
        ("{'name': 'x'}", "(root): a key must be in double quotes: JSON writes text in double quotes"),
        ("{name: 1}", "(root): a key must be in double quotes: write \"name\""),
        (
            r#"{"name": nul}"#,
            "name: `nul` is not a JSON value: text is written in double quotes (\"nul\") (the values that are words are true, false and null)",
        ),
        (
            r#"{"settings": {"cutoff": .5}}"#,
            "settings.cutoff: a JSON number starts with a digit: write 0.5, not .5",
        ),
        (
            r#"{"settings": {"max_depth": 01}}"#,
            "settings.max_depth: a JSON number has no leading zeros: write 1, not 01",
        ),
        (
            r#"{"settings": {"max_depth": -1}}"#,
            "settings.max_depth: `-1` is negative: expected a whole number, and this field must be between 0 and 64",
        ),
    ] {
        let e = errors(src);
        assert!(e[0].contains(words), "{src}: {}", e[0]);
    }
}
