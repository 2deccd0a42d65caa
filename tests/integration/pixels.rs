//! The recorded tree of a pixel explains exactly what the renderer wrote for it.

use super::common::{scene, shipped, shipped_names};
use rayscope::geometry::RayKind;
use rayscope::image::as_stored;
use rayscope::render::{render_with, trace_pixel_capped};
use rayscope::tracer::NoObserver;
use rayscope::{Event, RayTree, render, trace_pixel};
use std::collections::HashSet;

#[test]
fn every_pixel_tree_color_equals_the_rendered_pixel_bit_for_bit() {
    for name in shipped_names() {
        let scene = shipped(&name, 48, 36);
        let image = render(&scene);
        for y in 0..36 {
            for x in 0..48 {
                let trace = trace_pixel(&scene, x, y).unwrap();
                let pixel = image.get(x, y).unwrap();
                assert_eq!(
                    as_stored(trace.color).to_array().map(f64::to_bits),
                    pixel.to_array().map(f64::to_bits),
                    "{name} ({x}, {y})"
                );
                for tree in &trace.samples {
                    assert_eq!(
                        tree.rays[0].color, tree.color,
                        "each sample's primary ray returns its colour"
                    );
                }
            }
        }
    }
}

#[test]
fn the_image_is_the_same_whatever_the_thread_count() {
    let scene = shipped("mirror-glass", 96, 72);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| render(&scene))
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    // And the trees of a pixel, traced from inside a busy pool, are the same too.
    let a = trace_pixel(&scene, 48, 36).unwrap().into_tree();
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| trace_pixel(&scene, 48, 36).unwrap().into_tree());
    assert_eq!(a, b);
}

#[test]
fn centre_of_mirror_glass_holds_every_ray_kind_and_a_fresnel_split() {
    let scene = shipped("mirror-glass", 640, 480);
    let tree = trace_pixel(&scene, 320, 240).unwrap().into_tree();
    let kinds: HashSet<RayKind> = tree.rays.iter().map(|r| r.kind).collect();
    for k in [RayKind::Primary, RayKind::Shadow, RayKind::Reflected, RayKind::Refracted] {
        assert!(kinds.contains(&k), "no {k:?} ray");
    }
    let f = tree.rays[0].fresnel.expect("the glass splits the primary ray");
    assert!((f.reflectance + f.transmittance - 1.0).abs() < 1e-12);
    assert_eq!((f.n1, f.n2), (1.0, 1.5));
}

#[test]
fn some_pixel_of_mirror_glass_shows_total_internal_reflection() {
    let scene = shipped("mirror-glass", 80, 60);
    let found = (0..60).flat_map(|y| (0..80).map(move |x| (x, y))).find(|&(x, y)| {
        let tree = trace_pixel(&scene, x, y).unwrap().into_tree();
        tree.rays
            .iter()
            .any(|r| r.fresnel.is_some_and(|f| f.total_internal_reflection && f.reflectance == 1.0))
    });
    assert!(found.is_some(), "no pixel shows total internal reflection");
}

#[test]
fn a_one_pixel_image_looks_straight_down_the_view_direction() {
    let scene = shipped("lecture-2d", 1, 1);
    let tree = trace_pixel(&scene, 0, 0).unwrap().into_tree();
    assert_eq!(tree.rays[0].direction, scene.camera.forward);
    assert_eq!(as_stored(tree.color), render(&scene).get(0, 0).unwrap());
}

#[test]
fn max_depth_zero_is_ray_casting() {
    let mut scene = shipped("mirror-glass", 32, 24);
    scene.settings.max_depth = 0;
    for (x, y) in [(16, 12), (8, 12), (28, 20)] {
        let tree = trace_pixel(&scene, x, y).unwrap().into_tree();
        assert!(tree.rays.iter().all(|r| matches!(r.kind, RayKind::Primary | RayKind::Shadow)), "({x}, {y})");
    }
    let centre = trace_pixel(&scene, 16, 12).unwrap().into_tree();
    assert_eq!(centre.rays[0].stop, Some(rayscope::tracer::Stop::MaxDepth));
}

#[test]
fn the_event_log_replays_the_recursion_in_order() {
    let scene = shipped("mirror-glass", 64, 48);
    for (x, y) in [(32, 24), (20, 30), (10, 10)] {
        let tree = trace_pixel(&scene, x, y).unwrap().into_tree();
        check_log(&tree);
    }
}

/// Spawns and returns nest like a stack; every ray has exactly one spawn, one hit-or-miss,
/// one return, in that order, and a child is spawned while its parent is open.
fn check_log(tree: &RayTree) {
    let mut open: Vec<usize> = Vec::new();
    let mut returned = vec![false; tree.rays.len()];
    let mut resolved = vec![false; tree.rays.len()];
    for e in &tree.events {
        match *e {
            Event::Spawn { ray, parent, .. } => {
                assert_eq!(parent, open.last().copied(), "ray {ray} spawned by the innermost open ray");
                assert_eq!(tree.rays[ray].parent, parent);
                open.push(ray);
            }
            Event::Return { ray, color } => {
                assert_eq!(open.pop(), Some(ray));
                assert_eq!(tree.rays[ray].color, color);
                assert!(resolved[ray], "ray {ray} returned before it hit or missed");
                returned[ray] = true;
            }
            Event::Hit { ray, .. } | Event::Miss { ray } => {
                assert_eq!(open.last(), Some(&ray));
                assert!(!resolved[ray]);
                resolved[ray] = true;
            }
            _ => assert_eq!(open.last(), Some(&e.ray())),
        }
    }
    assert!(open.is_empty() && returned.iter().all(|r| *r));
}

#[test]
fn the_ray_cap_is_reported_not_silent() {
    let scene = shipped("mirror-glass", 64, 48);
    let full = trace_pixel(&scene, 32, 24).unwrap().into_tree();
    assert!(!full.truncated);
    let capped = trace_pixel_capped(&scene, 32, 24, 3).unwrap().into_tree();
    assert_eq!(capped.rays.len(), 3);
    assert!(capped.truncated);
    assert_eq!(capped.unrecorded_rays as usize, full.rays.len() - 3);
    assert_eq!(capped.color, full.color, "the cap limits recording, not tracing");
    assert!(capped.to_text().contains("recording stopped at the cap of 3 rays"));
}

#[test]
fn out_of_range_pixels_are_an_error() {
    let scene = shipped("shadows", 10, 10);
    let e = trace_pixel(&scene, 10, 3).unwrap_err();
    assert_eq!(e.to_string(), "pixel (10, 3) is outside the 10x10 image");
}

#[test]
fn no_nan_reaches_any_colour_or_tree_in_the_shipped_scenes() {
    for name in shipped_names() {
        let scene = shipped(&name, 40, 30);
        let rendered = render_with(&scene, || NoObserver, &|| {});
        assert!(rendered.image.pixels.iter().all(|c| c.is_finite()), "{name}");
        for (x, y) in [(0, 0), (20, 15), (39, 29), (5, 25)] {
            let json = serde_json::to_string(&trace_pixel(&scene, x, y).unwrap().into_tree()).unwrap();
            assert!(!json.contains("NaN") && !json.contains("null,null"), "{name} ({x},{y})");
        }
    }
}

#[test]
fn tracer_counts_one_primary_ray_per_pixel_and_a_shadow_ray_per_light_and_hit() {
    // One sphere filling the view, one light: every pixel is one primary + one shadow ray.
    let s = scene(
        r#"{ "camera": { "position": [0, 0, 1.5], "look_at": [0, 0, 0], "fov": 30, "width": 8, "height": 6 },
             "lights": [ { "position": [0, 0, 10] } ],
             "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
    );
    let r = render_with(&s, || NoObserver, &|| {});
    assert_eq!((r.stats.primary, r.stats.shadow, r.stats.secondary), (48, 48, 0));
}
