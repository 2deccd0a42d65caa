//! Triangle meshes from Wavefront OBJ files: what they load into, where their vertices go,
//! that they trace exactly like the same triangles written out, and the errors for bad
//! input, each naming the scene's JSON path, the OBJ file and its line.

use super::common::scene_path;
use glam::DVec3;
use rayscope::geometry::Shape;
use rayscope::scene::ObjectName;
use rayscope::{Scene, SceneError, render, trace_pixel};
use std::path::{Path, PathBuf};

/// A fresh folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-mesh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `obj` as `DIR/model.obj` and a scene with `objects` (JSON text) as
/// `DIR/scene.json`, and returns the scene's path.
fn write_scene(dir: &Path, obj: &str, objects: &str) -> PathBuf {
    std::fs::write(dir.join("model.obj"), obj).unwrap();
    let scene = format!(
        r#"{{
  "camera": {{ "position": [0.5, 1.5, 4], "look_at": [0.5, 0.5, 0.5], "fov": 40, "width": 48, "height": 36 }},
  "lights": [ {{ "position": [3, 6, 5] }} ],
  "materials": {{
    "glass": {{ "color": [1, 1, 1], "ambient": 0, "diffuse": 0, "specular": 0.8, "shininess": 300,
               "reflective": 1, "transparency": 1, "ior": 1.5 }}
  }},
  "objects": [
{objects}
  ]
}}"#
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, scene).unwrap();
    path
}

/// The scene at `path`, or a panic with its errors.
fn load(path: &Path) -> Scene {
    Scene::from_json_file(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The error messages of the scene at `path`, which must be refused.
fn errors(path: &Path) -> Vec<String> {
    match Scene::from_json_file(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(SceneError::Invalid(d)) => d.iter().map(ToString::to_string).collect(),
        Err(e) => panic!("not a located error: {e}"),
    }
}

/// The one error of a mesh scene whose OBJ is `obj` and whose mesh entry is `mesh`.
fn mesh_error(name: &str, obj: &str, mesh: &str) -> (String, PathBuf) {
    let dir = temp_dir(name);
    let path = write_scene(&dir, obj, mesh);
    let e = errors(&path);
    assert_eq!(e.len(), 1, "{e:?}");
    (e[0].clone(), dir.join("model.obj"))
}

fn vertices(scene: &Scene, index: usize) -> [DVec3; 3] {
    match &scene.objects[index].shape {
        Shape::Triangle(t) => t.vertices,
        other => panic!("object {index} is not a triangle: {other:?}"),
    }
}

const QUAD: &str =
    "# a unit square in the xy plane, as one quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

/// The unit cube [0, 1]³: eight vertices, six quads wound counter-clockwise from outside.
const CUBE: &str = "\
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 1
vt 0 0
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
";

#[test]
fn a_quad_loads_into_two_triangles_at_the_transformed_vertices() {
    let dir = temp_dir("quad");
    let path = write_scene(
        &dir,
        QUAD,
        r#"{ "type": "plane", "name": "floor", "normal": [0, 1, 0], "point": [0, -5, 0] },
           { "type": "mesh", "name": "quad", "file": "model.obj", "material": "glass",
             "scale": [2, 3, 1], "rotate": [0, 0, 90], "translate": [10, 0, 0] },
           { "type": "sphere", "name": "after", "center": [0, 0, -9], "radius": 1 }"#,
    );
    let scene = load(&path);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    // The floor, the two triangles in the mesh's place, then the sphere.
    let names: Vec<_> = scene.objects.iter().map(|o| o.name.to_owned_name().unwrap()).collect();
    assert_eq!(names, ["floor", "quad[0]", "quad[1]", "after"]);
    // A triangle's name is its mesh's, shared, with its number: matched without being built.
    let quad1 = &scene.objects[2].name;
    assert!(quad1.is("quad[1]") && !quad1.is("quad[01]") && !quad1.is("quad[1") && !quad1.is("quad"));
    assert!(scene.objects[0].name.is("floor") && !scene.objects[0].name.is("floor[0]"));
    match (&scene.objects[1].name, quad1) {
        (ObjectName::InMesh { mesh: a, .. }, ObjectName::InMesh { mesh: b, .. }) => {
            assert!(std::sync::Arc::ptr_eq(a, b), "each triangle holds its own copy of the mesh's name");
        }
        other => panic!("{other:?}"),
    }
    // By hand: scale (x, y, z) -> (2x, 3y, z); a quarter turn about z (x, y) -> (-y, x); + (10, 0, 0).
    // v1 (0, 0, 0) -> (0, 0, 0) -> (0, 0, 0) -> (10, 0, 0)
    // v2 (1, 0, 0) -> (2, 0, 0) -> (0, 2, 0) -> (10, 2, 0)
    // v3 (1, 1, 0) -> (2, 3, 0) -> (-3, 2, 0) -> (7, 2, 0)
    // v4 (0, 1, 0) -> (0, 3, 0) -> (-3, 0, 0) -> (7, 0, 0)
    let (v1, v2, v3, v4) = (
        DVec3::new(10.0, 0.0, 0.0),
        DVec3::new(10.0, 2.0, 0.0),
        DVec3::new(7.0, 2.0, 0.0),
        DVec3::new(7.0, 0.0, 0.0),
    );
    // The quad is split as a fan from its first vertex: (1, 2, 3) and (1, 3, 4).
    assert_eq!(vertices(&scene, 1), [v1, v2, v3]);
    assert_eq!(vertices(&scene, 2), [v1, v3, v4]);
    let glass = scene.objects[1].material;
    assert_eq!(scene.materials[glass].name.as_deref(), Some("glass"));
    assert_eq!(scene.objects[2].material, glass);
}

#[test]
fn an_obj_whose_lines_end_in_cr_alone_loads() {
    let dir = temp_dir("cr");
    let mesh = r#"{ "type": "mesh", "name": "q", "file": "model.obj" }"#;
    let cr = QUAD.replace('\n', "\r");
    // CR alone; CR lines after a CRLF header; CR lines ending in one CRLF; CRLF throughout.
    let (first, rest) = QUAD.split_once('\n').unwrap();
    for (what, text) in [
        ("CR", cr.clone()),
        ("CRLF then CR", format!("{first}\r\n{}", rest.replace('\n', "\r"))),
        ("CR then CRLF", format!("{}\r\n", cr.trim_end_matches('\r'))),
        ("CRLF", QUAD.replace('\n', "\r\n")),
    ] {
        let path = write_scene(&dir, &text, mesh);
        assert_eq!(load(&path).objects.len(), 2, "{what}: the quad's two triangles");
    }
}

#[test]
fn comments_after_numbers_and_continued_lines_read_as_obj_means_them() {
    let dir = temp_dir("cont");
    let mesh = r#"{ "type": "mesh", "name": "q", "file": "model.obj", "material": "glass" }"#;
    let obj = "v 0 0 0 # origin\nv 1 0 0\t#x\nv 1 1 0\nv 0 1 \\\n  0\nf 1 2 \\\n 3 \\\n 4 # the quad\n";
    let path = write_scene(&dir, obj, mesh);
    let scene = load(&path);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!(vertices(&scene, 0), [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)]);
    assert_eq!(vertices(&scene, 1), [DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]);
    // A line after continued ones keeps its number in errors.
    let (e, _) = mesh_error("cont-err", &format!("{obj}f 1 2 x\n"), mesh);
    assert!(e.contains("line 9: a face must be"), "{e}");
}

#[test]
fn a_vertex_with_a_colour_is_not_taken_for_one_with_a_weight() {
    // `v x y z r g b`: the colour is ignored, whatever it holds.
    let dir = temp_dir("colour");
    let obj = "v 0 0 0 nan 0.5 0.5\nv 1 0 0 1 0 0\nv 0 1 0 0 1 0\nf 1 2 3\n";
    let path = write_scene(&dir, obj, r#"{ "type": "mesh", "name": "c", "file": "model.obj" }"#);
    assert_eq!(load(&path).objects.len(), 1);
}

#[test]
fn one_obj_file_placed_twice_gives_each_entry_its_own_transform() {
    // The file is read and parsed once for both entries; each is placed by its own transform.
    let dir = temp_dir("twice");
    let path = write_scene(
        &dir,
        QUAD,
        r#"{ "type": "mesh", "name": "a", "file": "model.obj", "translate": [10, 0, 0] },
           { "type": "mesh", "name": "b", "file": "model.obj", "scale": [2, 2, 2] }"#,
    );
    let scene = load(&path);
    let names: Vec<_> = scene.objects.iter().map(|o| o.name.to_owned_name().unwrap()).collect();
    assert_eq!(names, ["a[0]", "a[1]", "b[0]", "b[1]"]);
    let (v1, v2, v3) = (DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0));
    let shift = DVec3::new(10.0, 0.0, 0.0);
    assert_eq!(vertices(&scene, 0), [v1 + shift, v2 + shift, v3 + shift]);
    assert_eq!(vertices(&scene, 2), [v1 * 2.0, v2 * 2.0, v3 * 2.0]);
    assert_eq!(scene.input_files(), [dir.join("model.obj")], "the file is one input, however often used");
}

#[test]
fn a_cube_loads_into_twelve_outward_facing_triangles_and_unused_lines_are_ignored() {
    let dir = temp_dir("cube");
    let path = write_scene(&dir, CUBE, r#"{ "type": "mesh", "file": "model.obj", "translate": [0, 0, -3] }"#);
    let scene = load(&path);
    assert_eq!(scene.objects.len(), 12);
    for (i, o) in scene.objects.iter().enumerate() {
        assert_eq!(
            o.name.to_owned_name().as_deref(),
            Some(format!("mesh[{i}]").as_str()),
            "unnamed meshes are `mesh[i]`"
        );
        let Shape::Triangle(t) = &o.shape else { panic!("not a triangle") };
        let centroid = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
        let outward = centroid - DVec3::new(0.5, 0.5, -2.5);
        assert!(t.normal().unwrap().dot(outward) > 0.0, "triangle {i} faces inwards");
        assert!(t.vertices.iter().all(|v| v.z <= -2.0 && v.z >= -3.0), "translated: {:?}", t.vertices);
    }
}

#[test]
fn translate_rotate_and_scale_apply_in_the_documented_order() {
    let dir = temp_dir("order");
    let obj = "v 1 1 0\nv 0 0 0\nv 0 0 1\nf 1 2 3\n";
    // Scale, then about x, then about y, then about z, then translate. For (1, 1, 0):
    // scale [2, 1, 1] (2, 1, 0); x by 90° (y, z) -> (-z, y): (2, 0, 1);
    // y by 90° (x, z) -> (z, -x): (1, 0, -2); z by 90° (x, y) -> (-y, x): (0, 1, -2);
    // translate [0, 0, 5]: (0, 1, 3).
    let path = write_scene(
        &dir,
        obj,
        r#"{ "type": "mesh", "file": "model.obj", "scale": [2, 1, 1], "rotate": [90, 90, 90], "translate": [0, 0, 5] }"#,
    );
    let [a, b, c] = vertices(&load(&path), 0);
    assert_eq!(a, DVec3::new(0.0, 1.0, 3.0));
    assert_eq!(b, DVec3::new(0.0, 0.0, 5.0));
    // (0, 0, 1): x by 90° (0, -1, 0); y: (0, -1, 0); z by 90°: (1, 0, 0); + (0, 0, 5).
    assert_eq!(c, DVec3::new(1.0, 0.0, 5.0));

    // Any angle: (1, 0, 0) scaled by 3, turned 30° about y: (3 cos 30°, 0, -3 sin 30°).
    let path = write_scene(
        &dir,
        "v 1 0 0\nv 0 1 0\nv 0 0 0\nf 1 2 3\n",
        r#"{ "type": "mesh", "file": "model.obj", "scale": 3, "rotate": [0, 30, 0], "translate": [1, 2, 3] }"#,
    );
    let [a, b, _] = vertices(&load(&path), 0);
    let expected = DVec3::new(1.0 + 1.5 * 3f64.sqrt(), 2.0, 3.0 - 1.5);
    assert!((a - expected).abs().max_element() < 1e-12, "{a} vs {expected}");
    assert!((b - DVec3::new(1.0, 5.0, 3.0)).abs().max_element() < 1e-12, "{b}");
}

#[test]
fn a_mirroring_scale_keeps_the_front_faces_outside() {
    let dir = temp_dir("mirror");
    // Front face +z (counter-clockwise seen from +z); mirrored in x it must still face +z.
    let path = write_scene(
        &dir,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        r#"{ "type": "mesh", "file": "model.obj", "scale": [-1, 1, 1] }"#,
    );
    let scene = load(&path);
    let Shape::Triangle(t) = &scene.objects[0].shape else { panic!() };
    assert_eq!(t.normal(), Some(DVec3::Z));
    let mut corners = t.vertices.to_vec();
    corners.sort_by(|p, q| p.to_array().partial_cmp(&q.to_array()).unwrap());
    assert_eq!(corners, [DVec3::new(-1.0, 0.0, 0.0), DVec3::ZERO, DVec3::Y]);
}

/// The cube's twelve triangles as the loader should make them with scale 0.5 and
/// translate [0.25, 0, 0.25], written out as `triangle` objects (computed by hand: every
/// coordinate is 0 or 1, times 0.5, plus the offset; each quad a, b, c, d gives the fan
/// (a, b, c), (a, c, d)).
fn cube_as_triangles() -> String {
    let v = |x: f64, y: f64, z: f64| [0.5 * x + 0.25, 0.5 * y, 0.5 * z + 0.25];
    let p = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, 1.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(1.0, 1.0, 1.0),
        v(0.0, 1.0, 1.0),
    ];
    let faces = [[1, 4, 3, 2], [5, 6, 7, 8], [1, 2, 6, 5], [2, 3, 7, 6], [3, 4, 8, 7], [4, 1, 5, 8]];
    let mut out = Vec::new();
    for [a, b, c, d] in faces {
        for [i, j, k] in [[a, b, c], [a, c, d]] {
            let [x, y, z] = [p[i - 1], p[j - 1], p[k - 1]];
            out.push(format!(
                r#"{{ "type": "triangle", "vertices": [{x:?}, {y:?}, {z:?}], "material": "glass" }}"#
            ));
        }
    }
    out.join(",\n")
}

#[test]
fn a_mesh_renders_the_same_image_as_its_triangles_written_out() {
    let floor = r#"{ "type": "plane", "normal": [0, 1, 0], "point": [0, -0.001, 0] },
                   { "type": "sphere", "center": [0.5, 0.3, -1.5], "radius": 0.3 }"#;
    let dir = temp_dir("same-image");
    let mesh = write_scene(
        &dir,
        CUBE,
        &format!(
            r#"{floor}, {{ "type": "mesh", "file": "model.obj", "scale": 0.5, "translate": [0.25, 0, 0.25], "material": "glass" }}"#
        ),
    );
    let mesh_scene = load(&mesh);
    let written = dir.join("written.json");
    let text = std::fs::read_to_string(&mesh).unwrap();
    let start = text.find("{ \"type\": \"mesh\"").unwrap();
    let end = start + text[start..].find('}').unwrap() + 1;
    std::fs::write(&written, format!("{}{}{}", &text[..start], cube_as_triangles(), &text[end..])).unwrap();
    let written_scene = load(&written);
    assert_eq!(mesh_scene.objects.len(), 14);
    assert_eq!(written_scene.objects.len(), 14);
    for i in 0..14 {
        assert_eq!(mesh_scene.objects[i].shape, written_scene.objects[i].shape, "object {i}");
    }
    let (a, b) = (render(&mesh_scene), render(&written_scene));
    let bits = |img: &rayscope::Image| -> Vec<[u32; 3]> {
        img.pixels.iter().map(|c| c.to_array().map(f32::to_bits)).collect()
    };
    assert_eq!(bits(&a), bits(&b), "the images differ");
    // And the glass cube is really in the picture: the centre pixel refracts through it.
    let trace = trace_pixel(&mesh_scene, 24, 18).unwrap();
    let hit = trace.tree().rays[0].hit.as_ref().expect("the centre pixel hits");
    assert!(hit.object.name.as_deref().is_some_and(|n| n.starts_with("mesh[")), "{hit:?}");
}

/// The shared scene with one mesh named `m` of the OBJ text `obj`, loaded.
fn mesh_named_m(name: &str, obj: &str) -> Scene {
    load(&write_scene(&temp_dir(name), obj, r#"{ "type": "mesh", "name": "m", "file": "model.obj" }"#))
}

/// The one warning about the scene's objects (the shared scene's unused "glass" material
/// gets a warning of its own, which is left out).
fn the_mesh_warning(scene: &Scene) -> String {
    let mesh: Vec<_> = scene.warnings.iter().filter(|w| w.path.starts_with("objects")).collect();
    assert_eq!(mesh.len(), 1, "{:?}", scene.warnings);
    mesh[0].to_string()
}

#[test]
fn degenerate_faces_are_left_out_with_one_warning_per_mesh() {
    // One good triangle, a zero-area one (three points on a line) and one with a repeated vertex.
    let scene = mesh_named_m(
        "degenerate",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 3 3 1\nf 2 3 1\n",
    );
    let names: Vec<_> = scene.objects.iter().map(|o| o.name.to_owned_name().unwrap()).collect();
    assert_eq!(names, ["m[0]", "m[3]"], "the triangles keep their numbers in the file");
    let w = the_mesh_warning(&scene);
    assert!(
        w.contains(
            "scene.json: line 9, column 1: objects[0]: 2 of the 4 triangles of model.obj are degenerate"
        ),
        "{w}"
    );

    // A mesh with nothing but degenerate triangles is an error.
    let (e, _) = mesh_error(
        "all-degenerate",
        "v 0 0 0\nv 1 0 0\nf 1 2 2\n",
        r#"{ "type": "mesh", "file": "model.obj" }"#,
    );
    assert!(e.ends_with("its one triangle has zero area once placed"), "{e}");
}

#[test]
fn lines_that_are_no_obj_statement_are_skipped_with_one_warning_naming_the_first() {
    let scene = mesh_named_m("unknown-statement", "v 0 0 0\nvv 1 0 0\nv 1 0 0\nv 0 1 0\nvx 9 9 9\nf 1 2 3\n");
    assert_eq!(vertices(&scene, 0), [DVec3::ZERO, DVec3::X, DVec3::Y]);
    let w = the_mesh_warning(&scene);
    assert!(w.contains("objects[0].file: line 2 of model.obj starts with `vv`"), "{w}");
    assert!(w.contains("it and 1 more like it were skipped"), "{w}");
    // A byte-order mark does not hide the first line's vertex.
    let scene = mesh_named_m("bom", "\u{feff}v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n");
    assert_eq!(vertices(&scene, 0), [DVec3::ZERO, DVec3::X, DVec3::Y]);
    assert!(scene.warnings.iter().all(|w| !w.path.starts_with("objects")), "{:?}", scene.warnings);
    // A file of nothing but known statements has no such warning.
    let clean = write_scene(
        &temp_dir("known-statements"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\ng x\nf 1 2 3\n",
        r#"{ "type": "mesh", "file": "model.obj" }"#,
    );
    let scene = load(&clean);
    assert!(scene.warnings.iter().all(|w| !w.path.starts_with("objects")), "{:?}", scene.warnings);
    // When the mesh then fails, the skipped lines are part of the error: they may be why.
    let (e, _) = mesh_error(
        "skipped-then-failed",
        "vv 5 5 5\nv 0 0 0\nv 1 0 0\nf 1 2 3\n",
        r#"{ "type": "mesh", "file": "model.obj" }"#,
    );
    assert!(e.contains("model.obj: line 4: a face refers to vertex 3, but the file has 2 vertices"), "{e}");
    assert!(e.contains("(note: line 1 of model.obj starts with `vv`"), "{e}");
}

#[test]
fn utf16_obj_files_are_named_as_such() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    for (bom, big_endian, why) in [
        (&[0xff, 0xfe][..], false, "it starts with a UTF-16 byte-order mark"),
        (&[][..], false, "it has a zero byte at its start, as UTF-16 text or binary data has"),
        (&[][..], true, "it has a zero byte at its start, as UTF-16 text or binary data has"),
    ] {
        let dir = temp_dir("utf16");
        let mut bytes = bom.to_vec();
        bytes.extend(
            text.encode_utf16().flat_map(|u| if big_endian { u.to_be_bytes() } else { u.to_le_bytes() }),
        );
        let path = write_scene(&dir, "", r#"{ "type": "mesh", "file": "model.obj" }"#);
        std::fs::write(dir.join("model.obj"), &bytes).unwrap();
        let e = errors(&path);
        assert!(e[0].contains(&format!("model.obj: {why}; save it as UTF-8 or ASCII text")), "{e:?}");
    }
}

#[test]
fn texture_and_normal_indices_are_ignored_even_out_of_range() {
    // tobj alone overflows on `1/-9` when the file has texture coordinates (a panic in a
    // debug build): those lines never reach it, as nothing of them is used.
    let dir = temp_dir("vt-vn");
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/-9/-9 2/-9/-9 3/9223372036854775807/1\n";
    let path = write_scene(&dir, obj, r#"{ "type": "mesh", "file": "model.obj" }"#);
    let scene = load(&path);
    assert_eq!(vertices(&scene, 0), [DVec3::ZERO, DVec3::X, DVec3::Y]);
}

#[test]
fn a_missing_obj_file_is_named_with_the_json_path() {
    let dir = temp_dir("missing");
    let path = write_scene(&dir, "", r#"{ "type": "mesh", "file": "nowhere.obj" }"#);
    let e = errors(&path);
    let obj = dir.join("nowhere.obj");
    let expected = format!(
        "{}: line 9, column 27: objects[0].file: cannot read OBJ file {}: no such file or folder",
        path.display(),
        obj.display()
    );
    assert!(e[0].starts_with(&expected), "{}\nexpected: {expected}", e[0]);
}

#[test]
fn an_obj_that_is_not_a_regular_file_or_too_large_is_refused_without_reading_it() {
    let dir = temp_dir("special");
    let path = write_scene(&dir, "", r#"{ "type": "mesh", "file": "." }"#);
    let e = errors(&path);
    assert!(e[0].ends_with(": not a regular file (a directory)"), "{}", e[0]);

    let huge = dir.join("huge.obj");
    let file = std::fs::File::create(&huge).unwrap();
    file.set_len(rayscope::limits::MAX_MESH_BYTES + 1).unwrap(); // sparse: nothing is written
    let path = write_scene(&dir, "", r#"{ "type": "mesh", "file": "huge.obj" }"#);
    let start = std::time::Instant::now();
    let e = errors(&path);
    std::fs::remove_file(&huge).unwrap();
    assert!(start.elapsed() < std::time::Duration::from_secs(2));
    assert!(
        e[0].ends_with(&format!(
            "cannot read OBJ file {}: too large: 268435457 bytes, the limit is 268435456 bytes (256 MiB)",
            huge.display()
        )),
        "{}",
        e[0]
    );

    #[cfg(unix)]
    {
        let fifo = dir.join("fifo.obj");
        if std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
            let path = write_scene(&dir, "", r#"{ "type": "mesh", "file": "fifo.obj" }"#);
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || tx.send(errors(&path)));
            let e = rx.recv_timeout(std::time::Duration::from_secs(10)).expect("a FIFO does not hang");
            assert!(e[0].ends_with("fifo.obj: not a regular file (a FIFO (named pipe))"), "{}", e[0]);
        } else {
            eprintln!("mkfifo is not available: the FIFO case is not tested");
        }
    }
}

#[test]
fn obj_parse_errors_name_the_file_and_the_line() {
    let mesh = r#"{ "type": "mesh", "file": "model.obj" }"#;
    let cases = [
        (
            "vertex",
            "# header\nv 0 0 0\nv 1 two 3\nf 1 2 3\n",
            "line 3: a vertex must be `v x y z` with three numbers (and an optional weight w), got `v 1 two 3`",
        ),
        (
            "short-vertex",
            "v 0 0 0\nv 1 0\nf 1 2 3\n",
            "line 2: a vertex must be `v x y z` with three numbers (and an optional weight w), got `v 1 0`",
        ),
        (
            "weight",
            "v 0 0 0\nv 1 0 0 0\nv 0 1 0\nf 1 2 3\n",
            "line 2: a vertex has the weight w = 0, got `v 1 0 0 0`",
        ),
        (
            "nan-w-then-colour",
            "v 0 0 0\nv 1 0 0 nan\nv 0 1 0\nf 1 2 3\nv 1 1 1 1 2 3\n",
            "line 2: a vertex has the weight w = NaN, got `v 1 0 0 nan` (w must be a finite number other than 0, or left out)",
        ),
        (
            "nan-weight",
            "v 0 0 0\nv 1 0 0 nan\nv 0 1 0\nf 1 2 3\n",
            "line 2: a vertex has the weight w = NaN, got `v 1 0 0 nan` (w must be a finite number other than 0, or left out)",
        ),
        (
            "face",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 x\n",
            "line 5: a face must be `f a b c ...` with whole-number vertex indices (`v`, `v/vt`, `v/vt/vn` or `v//vn`), got `f 1 2 x`",
        ),
        (
            "index",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
            "line 5: a face refers to vertex 9, but the file has 3 vertices: `f 1 2 9`",
        ),
        (
            "zero",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
            "line 4: a face refers to vertex 0 (vertices are numbered from 1): `f 0 1 2`",
        ),
        (
            "no-vertex",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n",
            "line 4: a face corner `/1` does not start with a vertex number (corners are v, v/vt, v//vn or v/vt/vn): `f /1 2 3`",
        ),
        (
            "relative",
            "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
            "line 3: a face refers to vertex -3, counted back from the 2 vertices defined before it: `f -1 -2 -3`",
        ),
        (
            "no-faces",
            "# only points\nv 0 0 0\nv 1 0 0\nf 1 2\nl 1 2\n",
            "it has no faces (no `f` line with three or more vertices)",
        ),
    ];
    for (name, obj, message) in cases {
        let (e, file) = mesh_error(name, obj, mesh);
        let expected = format!("objects[0].file: cannot load OBJ file {}: {message}", file.display());
        assert!(e.ends_with(&expected), "{name}:\n{e}\nexpected the end:\n{expected}");
        assert!(e.contains("scene.json: line 9, column 27: "), "{name}: {e}");
    }
}

#[test]
fn vertices_out_of_range_after_the_transform_are_named_by_line() {
    let obj = "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n";
    let (e, file) = mesh_error("scaled-out", obj, r#"{ "type": "mesh", "file": "model.obj", "scale": 1e9 }"#);
    let expected = format!(
        "cannot load OBJ file {}: line 2: the vertex [2, 0, 0], placed at [2e9, 0, 0] by the transform, \
         is out of range: a coordinate must be between -1e9 and 1e9, got 2e9",
        file.display()
    );
    assert!(e.ends_with(&expected), "{e}\nexpected the end:\n{expected}");

    let obj = "v 0 0 0\nv 1 0 0\nv 1e400 1 0\nf 1 2 3\n";
    let (e, _) = mesh_error("infinite", obj, r#"{ "type": "mesh", "file": "model.obj" }"#);
    assert!(
        e.ends_with(
            "line 3: the vertex [inf, 1, 0] is out of range: a coordinate must be a finite number, got inf"
        ),
        "{e}"
    );
    let obj = "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
    let (e, _) = mesh_error("nan", obj, r#"{ "type": "mesh", "file": "model.obj" }"#);
    assert!(
        e.ends_with(
            "line 3: the vertex [NaN, 1, 0] is out of range: a coordinate must be a finite number, got NaN"
        ),
        "{e}"
    );
}

#[test]
fn a_weight_that_puts_a_vertex_out_of_range_is_named_as_the_file_wrote_it() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0 1e-300\nf 1 2 3\n";
    let (e, _) = mesh_error("tiny-weight", obj, r#"{ "type": "mesh", "file": "model.obj" }"#);
    assert!(
        e.ends_with(
            "line 3: `v 0 1 0 1e-300` is divided by its weight w = 1e-300, which puts it at \
             [0, 9.999999999999999e299, 0]: a coordinate must be between -1e9 and 1e9, got 9.999999999999999e299"
        ),
        "{e}"
    );
    // A weight of 0 keeps its own message; an ordinary weight divides as the format says.
    let (e, _) = mesh_error(
        "zero-weight",
        "v 0 0 0\nv 1 0 0\nv 0 1 0 0\nf 1 2 3\n",
        r#"{ "type": "mesh", "file": "model.obj" }"#,
    );
    assert!(e.ends_with("line 3: a vertex has the weight w = 0, got `v 0 1 0 0`"), "{e}");
}

#[test]
fn a_mesh_over_the_triangle_limit_is_refused_at_the_line_that_passes_it() {
    let limit = rayscope::limits::MAX_MESH_TRIANGLES;
    // One polygon of limit + 3 vertices: limit + 1 triangles, refused before it is parsed.
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    for i in 0..limit + 3 {
        obj.push_str([" 1", " 2", " 3"][i % 3]);
    }
    obj.push('\n');
    let (e, file) = mesh_error("too-many", &obj, r#"{ "type": "mesh", "file": "model.obj" }"#);
    let expected = format!(
        "cannot load OBJ file {}: line 4: the faces so far make more than 2000000 triangles, the limit for one mesh",
        file.display()
    );
    assert!(e.ends_with(&expected), "{e}");
}

#[test]
fn mesh_fields_are_checked_like_any_other() {
    let dir = temp_dir("fields");
    std::fs::write(dir.join("model.obj"), QUAD).unwrap();
    let cases = [
        (r#"{ "type": "mesh" }"#, "objects[0]: a mesh needs `file`"),
        (
            r#"{ "type": "mesh", "file": "model.obj", "radius": 1 }"#,
            "objects[0].radius: a mesh has no `radius` (its fields: file, translate, rotate, scale)",
        ),
        (
            r#"{ "type": "sphere", "center": [0, 0, 0], "radius": 1, "scale": 2 }"#,
            "objects[0].scale: a sphere has no `scale` (its fields: center, radius, center_end)",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "scale": 0 }"#,
            "objects[0].scale: must be non-zero, got 0",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "scale": [1, 0, 1] }"#,
            "objects[0].scale[1]: must be non-zero, got 0",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "scale": [1, 2] }"#,
            "objects[0].scale: expected 3 numbers [sx, sy, sz], got 2",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "scale": "big" }"#,
            "objects[0].scale: invalid type: string \"big\", expected a number or 3 numbers [sx, sy, sz]",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "rotate": [0, 400, 0] }"#,
            "objects[0].rotate[1]: must be between -360 and 360 degrees, got 400",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "translate": [0, 1e10, 0] }"#,
            "objects[0].translate[1]: must be between -1e9 and 1e9, got 1e10",
        ),
        (
            r#"{ "type": "mesh", "file": "model.obj", "material": "gold" }"#,
            "objects[0].material: no material named `gold` (known: glass)",
        ),
    ];
    for (object, message) in cases {
        let path = write_scene(&dir, QUAD, object);
        let e = errors(&path);
        assert_eq!(e.len(), 1, "{object}: {e:?}");
        assert!(e[0].ends_with(message), "{object}:\n{}\nexpected the end: {message}", e[0]);
    }
}

#[test]
fn two_meshes_with_the_same_name_are_refused_like_any_two_objects() {
    let dir = temp_dir("duplicate");
    let path = write_scene(
        &dir,
        QUAD,
        r#"{ "type": "mesh", "name": "m", "file": "model.obj" },
           { "type": "mesh", "name": "m", "file": "model.obj" }"#,
    );
    let e = errors(&path);
    assert!(e[0].contains("objects[1].name: the name `m` is used twice (first at objects[0].name"), "{e:?}");
}

#[test]
fn the_obj_files_are_inputs_of_the_scene() {
    let dir = temp_dir("inputs");
    let path = write_scene(
        &dir,
        QUAD,
        r#"{ "type": "mesh", "name": "a", "file": "model.obj" },
           { "type": "mesh", "name": "b", "file": "model.obj", "translate": [0, 0, -1] }"#,
    );
    let scene = load(&path);
    assert_eq!(scene.objects.len(), 4);
    assert_eq!(scene.input_files(), [dir.join("model.obj")], "each file once");
    let env = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/environment.png");
    std::fs::write(
        &path,
        format!(r#"{{ "environment": {{ "image": "{env}" }}, "objects": [ {{ "type": "mesh", "file": "model.obj" }} ] }}"#),
    )
    .unwrap();
    assert_eq!(load(&path).input_files(), [PathBuf::from(env), dir.join("model.obj")]);
}

#[cfg(feature = "cli")]
#[test]
fn no_output_may_replace_an_obj_file_of_the_scene() {
    let dir = temp_dir("cli");
    let path = write_scene(&dir, CUBE, r#"{ "type": "mesh", "file": "model.obj" }"#);
    let obj = dir.join("model.obj");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args(["render", path.to_str().unwrap(), "--width", "8", "-o", obj.to_str().unwrap()])
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("this run reads"), "{text}");
    assert_eq!(std::fs::read_to_string(&obj).unwrap(), CUBE, "the OBJ file is untouched");
}

#[test]
fn the_bunny_scene_loads_and_its_pixels_hit_the_bunny() {
    let scene = Scene::from_json_file(scene_path("bunny")).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let bunny: Vec<_> =
        scene.objects.iter().filter(|o| o.name.get().is_some_and(|n| n.starts_with("bunny["))).collect();
    // The npm package `bunny` 1.0.1 has 3674 triangles, none degenerate.
    assert_eq!(bunny.len(), 3674);
    assert!(bunny.iter().all(|o| matches!(o.shape, Shape::Triangle(_))));
    assert_eq!(
        scene.acceleration.kind(),
        rayscope::accel::AccelKind::Wide,
        "so many triangles are traced through the hierarchy"
    );
    assert_eq!(scene.input_files(), [scene_path("bunny").with_file_name("meshes").join("bunny.obj")]);
    // It stands on the floor: its lowest vertex is at y = 0 (to the scene's precision).
    let lowest = bunny
        .iter()
        .filter_map(|o| match &o.shape {
            Shape::Triangle(t) => t.vertices.iter().map(|v| v.y).reduce(f64::min),
            _ => None,
        })
        .reduce(f64::min)
        .unwrap();
    assert!(lowest.abs() < 1e-4, "{lowest}");
    let scene = scene.with_image_size(64, 48);
    let trace = trace_pixel(&scene, BUNNY_PIXEL.0, BUNNY_PIXEL.1).unwrap();
    let hit = trace.tree().rays[0].hit.as_ref().expect("the pixel hits something");
    let name = hit.object.name.as_deref().unwrap_or_default();
    assert!(name.starts_with("bunny[") && name.ends_with(']'), "hit {name:?}");
}

/// A pixel of the bunny scene at 64 × 48 whose primary ray hits the bunny.
const BUNNY_PIXEL: (u32, u32) = (35, 24);

mod arbitrary_obj {
    use super::{temp_dir, write_scene};
    use proptest::prelude::*;
    use rayscope::{Scene, SceneError};

    const NUMBERS: &[&str] = &["0", "1", "-1", "0.5", "2", "0", "1", "1e400", "nan", "x", "1e9", "-0"];
    const INDICES: &[&str] = &[
        "1",
        "2",
        "3",
        "4",
        "-1",
        "-2",
        "1",
        "2",
        "3",
        "0",
        "9",
        "1/1",
        "2/1/1",
        "3//1",
        "1/-9",
        "2/-9",
        "3/-9",
        "1/9223372036854775807",
        "-9223372036854775808",
        "18446744073709551616",
        "x",
        "1/2/3/4",
        "1.5",
    ];
    const OTHERS: &[&str] = &["o", "g", "s", "usemtl", "mtllib", "#", "", "p", "vp"];

    /// One OBJ line: mostly vertices and faces whose words are likely to be read, with
    /// texture coordinates, normals, polylines and odd values among them.
    fn line() -> impl Strategy<Value = String> {
        let words = |pool: &'static [&'static str], n: std::ops::Range<usize>| {
            prop::collection::vec(prop::sample::select(pool), n).prop_map(|w| w.join(" "))
        };
        prop_oneof![
            4 => words(NUMBERS, 2..5).prop_map(|w| format!("v {w}")),
            4 => words(INDICES, 0..6).prop_map(|w| format!("f {w}")),
            1 => words(INDICES, 0..4).prop_map(|w| format!("l {w}")),
            1 => words(NUMBERS, 1..4).prop_map(|w| format!("vt {w}")),
            1 => words(NUMBERS, 2..4).prop_map(|w| format!("vn {w}")),
            1 => (prop::sample::select(OTHERS), words(NUMBERS, 0..2)).prop_map(|(k, w)| format!("{k} {w}")),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// Whatever the OBJ holds, the scene loads or is refused with a located error that
        /// names the OBJ file: never a panic.
        #[test]
        fn any_obj_text_loads_or_is_refused_naming_the_file(lines in prop::collection::vec(line(), 0..24)) {
            let dir = temp_dir("arbitrary");
            let obj = lines.join("\n");
            let path = write_scene(&dir, &obj, r#"{ "type": "mesh", "file": "model.obj", "rotate": [0, 45, 0] }"#);
            match Scene::from_json_file(&path) {
                Ok(scene) => prop_assert!(!scene.objects.is_empty()),
                Err(SceneError::Invalid(d)) => {
                    prop_assert_eq!(d.len(), 1);
                    prop_assert!(d[0].path == "objects[0].file", "{}", d[0]);
                    prop_assert!(d[0].message.contains("model.obj"), "{}", d[0]);
                }
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
    }
}

#[test]
fn a_face_index_with_too_many_digits_is_a_vertex_past_the_end() {
    let (e, _) = mesh_error(
        "huge-index",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n",
        r#"{ "type": "mesh", "file": "model.obj" }"#,
    );
    assert!(
        e.contains("a face refers to vertex 99999999999999999999999, but the file has 3 vertices"),
        "{e}"
    );
}
