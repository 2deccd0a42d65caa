//! Diagrams of scenes with objects far larger than the view, rays running far off it and
//! extreme zooms: drawn without panicking, and still showing the eye and the rays.

use super::common::{scene, scene_path};
use rayscope::diagram::{DiagramOptions, PlaneChoice, draw};
use rayscope::trace_pixel;

/// lecture-2d with `extra` objects added.
fn lecture_with(extra: &[serde_json::Value]) -> rayscope::Scene {
    let text = std::fs::read_to_string(scene_path("lecture-2d")).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["objects"].as_array_mut().unwrap().extend(extra.iter().cloned());
    scene(&json.to_string())
}

fn sphere(radius: f64) -> serde_json::Value {
    serde_json::json!({ "type": "sphere", "name": "sky", "center": [0.3, 0.8, -1], "radius": radius, "material": "blue" })
}

/// Draws every plane, framed on the rays and on the whole scene, checks that no drawing is
/// blank, and returns the share of background pixels in each.
fn draws_everywhere(s: &rayscope::Scene, pixels: &[(u32, u32)], zoom: f64) -> Vec<f64> {
    let mut shares = Vec::new();
    for &(x, y) in pixels {
        let tree = trace_pixel(s, x, y).unwrap().into_tree();
        for plane in [PlaneChoice::Incidence, PlaneChoice::Horizontal, PlaneChoice::Vertical] {
            for whole_scene in [false, true] {
                let options = DiagramOptions {
                    plane,
                    whole_scene,
                    width: 480,
                    height: 300,
                    zoom,
                    ..DiagramOptions::default()
                };
                let what = format!("pixel ({x}, {y}), {plane:?}, whole scene {whole_scene}, zoom {zoom}");
                let pixmap = draw(s, &tree, &options).unwrap_or_else(|e| panic!("{what}: {e}"));
                let pixels = pixmap.pixels();
                let background =
                    pixels.iter().filter(|p| (p.red(), p.green(), p.blue()) == (252, 252, 250)).count();
                assert!(background < pixels.len(), "{what}: blank");
                shares.push(background as f64 / pixels.len() as f64);
            }
        }
    }
    shares
}

#[test]
fn a_sphere_of_radius_3e7_around_the_scene_is_drawn() {
    // (320, 200) meets the glass sphere first; (5, 5) meets only the huge sphere, from inside.
    let shares = draws_everywhere(&lecture_with(&[sphere(3e7)]), &[(320, 200), (5, 5)], 1.0);
    // Framed on the rays of (320, 200) (the first three planes × two framings), the view
    // lies inside the huge sphere: its fill covers the background.
    for &share in shares[..6].iter().step_by(2) {
        assert!(share < 0.01, "{share} of the drawing is background");
    }
}

#[test]
fn a_sphere_of_radius_1e9_and_huge_planes_boxes_and_triangles_are_drawn() {
    let s = lecture_with(&[
        sphere(1e9),
        serde_json::json!({ "type": "plane", "name": "floor", "normal": [0, 1, 0], "point": [0, -1, 0], "material": "green" }),
        serde_json::json!({ "type": "box", "name": "slab", "min": [-1e9, -3, -1e9], "max": [1e9, -2, 1e9], "material": "mirror" }),
        serde_json::json!({ "type": "triangle", "name": "sheet", "vertices": [[-1e9, -1.5, -1e9], [1e9, -1.5, -1e9], [0, -1.5, 1e9]], "material": "blue" }),
    ]);
    draws_everywhere(&s, &[(320, 200), (320, 390), (5, 5)], 1.0);
}

#[test]
fn extreme_zooms_put_ray_ends_far_off_the_canvas_and_still_draw() {
    let s = lecture_with(&[sphere(3e7)]);
    for zoom in [1e-9, 1e7] {
        draws_everywhere(&s, &[(320, 200)], zoom);
    }
}
