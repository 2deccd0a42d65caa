//! The lecture's Shade(): shadows, Phong, reflection, refraction and Fresnel weights.

use super::common::{scene, shipped};
use glam::DVec3;
use rayscope::geometry::RayKind;
use rayscope::tracer::Stop;
use rayscope::{RayRecord, RayTree, trace_pixel};

/// A 1×1 camera looking straight down at the floor's origin, one light at (2, 4, 0), and
/// an occluding sphere of radius 0.3 at `occluder`.
fn floor_scene(occluder: [f64; 3]) -> rayscope::Scene {
    scene(&format!(
        r#"{{ "camera": {{ "position": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "width": 1, "height": 1 }},
             "lights": [ {{ "position": [2, 4, 0] }} ],
             "objects": [ {{ "type": "plane", "normal": [0, 1, 0], "name": "floor" }},
                          {{ "type": "sphere", "center": {occluder:?}, "radius": 0.3, "name": "occluder" }} ] }}"#
    ))
}

fn shadow_rays(tree: &RayTree) -> Vec<&RayRecord> {
    tree.rays.iter().filter(|r| r.kind == RayKind::Shadow).collect()
}

#[test]
fn an_occluder_between_the_point_and_the_light_blocks_it() {
    let tree = trace_pixel(&floor_scene([1.0, 2.0, 0.0]), 0, 0).unwrap().into_tree();
    let shadow = shadow_rays(&tree)[0];
    assert_eq!(shadow.stop, Some(Stop::Blocked));
    let blocker = shadow.blocked.clone().flatten().expect("blocked");
    assert_eq!(blocker.name.as_deref(), Some("occluder"));
    let hit = shadow.hit.as_ref().unwrap();
    let to_light = (DVec3::new(2.0, 4.0, 0.0)).length();
    assert!(hit.t > 0.0 && hit.t < to_light);
    // Only the ambient share of the light is left.
    let ambient = 0.1 * 0.8;
    assert!((tree.color - DVec3::splat(ambient)).abs().max_element() < 1e-12, "{:?}", tree.color);
}

#[test]
fn an_occluder_beside_the_shadow_ray_does_not_block_it() {
    let tree = trace_pixel(&floor_scene([1.0, 2.0, 2.0]), 0, 0).unwrap().into_tree();
    assert_eq!(shadow_rays(&tree)[0].stop, Some(Stop::ReachedLight));
}

#[test]
fn an_occluder_behind_the_light_does_not_block_it() {
    let tree = trace_pixel(&floor_scene([3.0, 6.0, 0.0]), 0, 0).unwrap().into_tree();
    let shadow = shadow_rays(&tree)[0];
    assert_eq!(shadow.stop, Some(Stop::ReachedLight));
    assert!(shadow.hit.is_none());
    // Lit: ambient + Lambert with N·L = 4/√20.
    let expected = 0.8 * (0.1 + 0.9 * 4.0 / 20f64.sqrt());
    assert!((tree.color.x - expected).abs() < 1e-12, "{} vs {expected}", tree.color.x);
}

#[test]
fn the_fewer_lights_reach_a_point_the_darker_it_is() {
    let make = |occluders: &str| {
        scene(&format!(
            r#"{{ "camera": {{ "position": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "width": 1, "height": 1 }},
                 "lights": [ {{ "position": [2, 4, 0] }}, {{ "position": [-2, 4, 0] }} ],
                 "objects": [ {{ "type": "plane", "normal": [0, 1, 0] }} {occluders} ] }}"#
        ))
    };
    let none = trace_pixel(&make(""), 0, 0).unwrap().into_tree().color.x;
    let one = trace_pixel(&make(r#", { "type": "sphere", "center": [1, 2, 0], "radius": 0.3 }"#), 0, 0)
        .unwrap()
        .color
        .x;
    let both = trace_pixel(
        &make(r#", { "type": "sphere", "center": [1, 2, 0], "radius": 0.3 }, { "type": "sphere", "center": [-1, 2, 0], "radius": 0.3 }"#),
        0,
        0,
    )
    .unwrap()
    .color
    .x;
    assert!(none > one && one > both, "{none} > {one} > {both}");
    assert!((both - 2.0 * 0.1 * 0.8).abs() < 1e-12, "two ambient shares remain");
}

#[test]
fn local_colour_is_ambient_plus_lambert_plus_phong() {
    // Eye on the z axis looking at a unit sphere; the hit is (0, 0, 1) with N = +z.
    let s = scene(
        r#"{ "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 1, "height": 1 },
             "lights": [ { "position": [3, 0, 5], "color": [1, 0.5, 0.25], "intensity": 2 } ],
             "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1,
                            "material": { "color": [0.5, 0.25, 1], "ambient": 0.1, "diffuse": 0.7, "specular": 0.3, "shininess": 10 } } ] }"#,
    );
    let tree = trace_pixel(&s, 0, 0).unwrap().into_tree();
    let (c, light) = (DVec3::new(0.5, 0.25, 1.0), DVec3::new(1.0, 0.5, 0.25) * 2.0);
    // L = (3, 0, 4)/5, so N·L = 0.8; R = reflect(−L, N) = (−0.6, 0, 0.8); V = +z, R·V = 0.8.
    let expected = (0.1 * c + 0.7 * 0.8 * c + DVec3::splat(0.3 * 0.8f64.powi(10))) * light;
    assert!((tree.color - expected).abs().max_element() < 1e-12, "{:?} vs {expected:?}", tree.color);
    assert_eq!(tree.rays[0].local, Some(tree.color));
}

/// For every ray with children: returned colour = local + Σ (child weight / weight) × child colour.
pub(crate) fn check_colour_sums(tree: &RayTree) {
    for r in tree.rays.iter().filter(|r| r.kind != RayKind::Shadow && r.hit.is_some()) {
        let mut sum = r.local.unwrap();
        // The N glossy rays of one hit share its reflection: each counts 1/N.
        let reflected = tree.children(r.id).filter(|c| c.kind == RayKind::Reflected).count() as f64;
        for child in tree.children(r.id).filter(|c| c.kind != RayKind::Shadow) {
            let share = if child.kind == RayKind::Reflected { 1.0 / reflected } else { 1.0 };
            sum += (child.weight / r.weight) * share * child.color;
        }
        assert!((sum - r.color).abs().max_element() < 1e-9, "ray {}: {sum:?} vs {:?}", r.id, r.color);
    }
}

#[test]
fn reflected_and_refracted_rays_follow_the_laws_and_their_weights() {
    let scene = shipped("mirror-glass", 160, 120);
    for (x, y) in [(80, 60), (70, 50), (95, 75), (40, 55), (120, 40)] {
        let tree = trace_pixel(&scene, x, y).unwrap().into_tree();
        check_colour_sums(&tree);
        for child in tree.rays.iter().filter(|r| matches!(r.kind, RayKind::Reflected | RayKind::Refracted)) {
            let parent = &tree.rays[child.parent.unwrap()];
            let hit = parent.hit.as_ref().unwrap();
            let (u, n, d) = (parent.direction, hit.normal, child.direction);
            match child.kind {
                RayKind::Reflected => assert!((d - (u - 2.0 * u.dot(n) * n)).length() < 1e-12),
                _ => {
                    let f = parent.fresnel.unwrap();
                    let sin_i = u.cross(n).length();
                    let sin_t = d.cross(n).length();
                    assert!((f.n1 * sin_i - f.n2 * sin_t).abs() < 1e-9, "Snell at ray {}", child.id);
                    assert!(d.dot(n) < 0.0, "the refracted ray crosses the surface");
                }
            }
            if let Some(f) = parent.fresnel {
                // Glass here is reflective 1 and transparent 1: weights R and 1 − R.
                let factor = child.weight / parent.weight;
                let want = if child.kind == RayKind::Reflected { f.reflectance } else { f.transmittance };
                assert!((factor - want).abs() < 1e-12, "ray {}: {factor} vs {want}", child.id);
            }
        }
    }
}

#[test]
fn total_internal_reflection_sends_all_energy_to_the_reflected_ray() {
    let scene = shipped("mirror-glass", 80, 60);
    let mut seen = 0;
    for y in 0..60 {
        for x in 0..80 {
            let tree = trace_pixel(&scene, x, y).unwrap().into_tree();
            for r in tree.rays.iter().filter(|r| r.fresnel.is_some_and(|f| f.total_internal_reflection)) {
                let kids: Vec<_> = tree.children(r.id).filter(|c| c.kind != RayKind::Shadow).collect();
                assert!(kids.iter().all(|c| c.kind == RayKind::Reflected));
                for k in kids {
                    assert_eq!(k.weight, r.weight);
                    seen += 1;
                }
            }
        }
    }
    assert!(seen > 0);
}

#[test]
fn branches_below_the_cutoff_are_not_traced() {
    let mut scene = shipped("mirror-glass", 64, 48);
    let before = trace_pixel(&scene, 32, 24).unwrap().into_tree();
    assert!(before.children(0).any(|c| c.kind == RayKind::Reflected), "R = 0.04 is traced at cutoff 0.001");
    scene.settings.cutoff = 0.05;
    let after = trace_pixel(&scene, 32, 24).unwrap().into_tree();
    assert!(!after.children(0).any(|c| c.kind == RayKind::Reflected), "R = 0.04 < 0.05 is cut");
    assert!(after.rays.iter().all(|r| r.weight >= 0.05));
}

#[test]
fn a_light_behind_the_surface_gets_no_shadow_ray_and_leaves_its_ambient_share() {
    // The camera looks down at the floor; one light above it, one below it.
    let scene = scene(
        r#"{ "camera": { "position": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "width": 1, "height": 1 },
             "lights": [ { "position": [2, 4, 0], "name": "above" }, { "position": [1, -3, 0], "name": "below" } ],
             "objects": [ { "type": "plane", "normal": [0, 1, 0], "name": "floor" } ] }"#,
    );
    let trace = trace_pixel(&scene, 0, 0).unwrap();
    let tree = trace.clone().into_tree();
    let shadows = shadow_rays(&tree);
    assert_eq!(shadows.len(), 1, "one shadow ray, to the light above");
    assert_eq!(shadows[0].light, Some(0));
    let behind: Vec<_> = tree
        .events
        .iter()
        .filter_map(|e| match *e {
            rayscope::Event::LightBehind { ray, light, n_dot_l } => Some((ray, light, n_dot_l)),
            _ => None,
        })
        .collect();
    // n·l for the light below, from the floor's origin: −3/√10.
    assert_eq!(behind.len(), 1, "{:?}", tree.events);
    let (ray, light, n_dot_l) = behind[0];
    assert_eq!((ray, light), (0, 1));
    assert!((n_dot_l + 3.0 / 10f64.sqrt()).abs() < 1e-9, "{n_dot_l}");
    // Both ambient shares, and Lambert from the light above only (default material:
    // colour 0.8, ambient 0.1, diffuse 0.9, no specular).
    let expected = 0.8 * (0.1 + 0.1 + 0.9 * 4.0 / 20f64.sqrt());
    assert!((tree.color - DVec3::splat(expected)).abs().max_element() < 1e-12, "{:?}", tree.color);
    // The render, which records nothing, stores the same colour (as f32) bit for bit.
    let image = rayscope::render::render(&scene);
    assert_eq!(image.get(0, 0).unwrap(), trace.color.as_vec3().as_dvec3());
}

#[test]
fn a_light_switched_off_is_gone_and_the_others_keep_their_numbers() {
    // Three unnamed point lights around a floor, and a sphere so the scene is `wide`
    // enough for light buffers to matter.
    let json = |lights: &str| {
        format!(
            r#"{{ "camera": {{ "position": [0, 6, 6], "look_at": [0, 0, 0], "width": 24, "height": 16 }},
                 "settings": {{ "accel": "wide" }},
                 "lights": [ {lights} ],
                 "objects": [ {{ "type": "plane", "normal": [0, 1, 0] }},
                              {{ "type": "sphere", "center": [0, 1, 0], "radius": 1 }} ] }}"#
        )
    };
    let (a, b, c) = (
        r#"{ "position": [-4, 5, 2] }"#,
        r#"{ "position": [4, 5, 2], "name": "cool" }"#,
        r#"{ "position": [0, 7, -3] }"#,
    );
    let full = scene(&json(&format!("{a}, {b}, {c}")));
    let off = full.clone().with_lights_on(&[false, true, true]);
    assert_eq!(off.lights.len(), 2);
    assert_eq!((off.light_label(0), off.light_label(1)), ("light 1 'cool'".into(), "light 2".into()));
    // Switching another off counts from the scene file, not from the lights left.
    let only_2 = off.clone().with_lights_on(&[false, true]);
    assert_eq!(only_2.light_label(0), "light 2");
    assert_eq!(full.light_label(2), "light 2", "with every light on, numbers are indices");
    // The image is the scene written without the light, bit for bit (the buffers kept
    // belong to the lights kept).
    let written = scene(&json(&format!("{b}, {c}")));
    assert_eq!(rayscope::render(&off), rayscope::render(&written));
    assert_eq!(rayscope::render(&only_2), rayscope::render(&scene(&json(c))));
    assert_eq!(off.light_buffers.len(), 2);
}
