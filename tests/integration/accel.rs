//! The bounding volume hierarchy returns exactly what testing every object returns.

use super::common::shipped;
use glam::DVec3;
use rayscope::geometry::Ray;
use rayscope::sampling::SampleRng;
use rayscope::{Scene, render};

fn rays(scene: &Scene, n: u32) -> Vec<Ray> {
    let cam = &scene.camera;
    let mut out = Vec::new();
    for i in 0..n {
        let r = SampleRng::new(u64::from(i), 7);
        // Camera rays across the image, and rays from random points in random directions.
        out.push(cam.ray(r.get(0) * f64::from(cam.width), r.get(1) * f64::from(cam.height)));
        let z = 2.0 * r.get(2) - 1.0;
        let phi = std::f64::consts::TAU * r.get(3);
        let d = DVec3::new((1.0 - z * z).sqrt() * phi.cos(), (1.0 - z * z).sqrt() * phi.sin(), z);
        let o = DVec3::new(r.get(4) * 20.0 - 10.0, r.get(5) * 3.0, r.get(6) * 20.0 - 10.0);
        let mut shadow = Ray::new(o, d);
        shadow.t_max = r.get(8) * 10.0;
        out.push(Ray::new(o, d));
        out.push(shadow);
    }
    out
}

#[test]
fn the_hierarchy_finds_exactly_the_hits_of_the_plain_loop() {
    for name in ["rtiow-final", "aa-edges"] {
        let scene = shipped(name, 64, 36);
        assert!(scene.acceleration.is_some(), "{name} has enough objects for a hierarchy");
        let plain = scene.clone().without_acceleration();
        for ray in rays(&scene, 4000) {
            let (a, b) = (scene.intersect(&ray), plain.intersect(&ray));
            assert_eq!(a.map(|(i, t)| (i, t.to_bits())), b.map(|(i, t)| (i, t.to_bits())), "{name}: {ray:?}");
            assert_eq!(scene.occluded(&ray).is_some(), plain.occluded(&ray).is_some(), "{name}: {ray:?}");
        }
    }
}

#[test]
fn renders_are_the_same_with_and_without_the_hierarchy() {
    for name in ["rtiow-final", "aa-edges"] {
        let mut scene = shipped(name, 48, 27);
        scene.settings.samples_per_pixel = 2;
        assert_eq!(render(&scene), render(&scene.clone().without_acceleration()), "{name}");
    }
}

#[test]
fn small_scenes_keep_the_plain_loop() {
    for name in ["shadows", "mirror-glass", "lecture-2d", "default"] {
        assert!(shipped(name, 8, 8).acceleration.is_none(), "{name}");
    }
}

#[test]
fn moving_spheres_are_bounded_over_the_whole_shutter() {
    // Twelve spheres streaking to the right, hit only late in the shutter.
    let objects: Vec<String> = (0..12)
        .map(|i| {
            format!(
                r#"{{ "type": "sphere", "center": [{}, 0, 0], "center_end": [{}, 0, 0], "radius": 0.2 }}"#,
                i * 2,
                i * 2 + 5
            )
        })
        .collect();
    let scene = Scene::from_json_str(
        &format!(r#"{{ "camera": {{ "shutter": [0, 1] }}, "objects": [{}] }}"#, objects.join(",")),
        "m.json",
    )
    .unwrap();
    assert!(scene.acceleration.is_some());
    let ray = Ray::new(DVec3::new(4.5, 0.0, 5.0), -DVec3::Z).at_time(0.9);
    assert_eq!(
        scene.intersect(&ray).map(|(i, _)| i),
        scene.clone().without_acceleration().intersect(&ray).map(|(i, _)| i)
    );
    assert!(
        scene.intersect(&ray).is_some(),
        "the sphere that moved from x = 0 to x = 5 is at 4.5 at t = 0.9"
    );
}

#[test]
fn a_lopsided_scene_that_makes_a_deep_tree_still_finds_every_hit() {
    // Spheres at x = 1.03^i: each split peels off the outermost few, so the surface area
    // heuristic alone would build a very deep tree.
    let objects: Vec<String> = (0..400)
        .map(|i| format!(r#"{{ "type": "sphere", "center": [{}, 0, 0], "radius": 0.001 }}"#, 1.03f64.powi(i)))
        .collect();
    let scene =
        Scene::from_json_str(&format!(r#"{{ "objects": [{}] }}"#, objects.join(",")), "deep.json").unwrap();
    let plain = scene.clone().without_acceleration();
    for i in 0..400 {
        let x = 1.03f64.powi(i);
        let ray = Ray::new(DVec3::new(x, 5.0, 0.0), -DVec3::Y);
        assert_eq!(scene.intersect(&ray).map(|(k, _)| k), Some(i as usize), "sphere {i}");
        assert_eq!(scene.intersect(&ray), plain.intersect(&ray));
        assert!(scene.occluded(&ray).is_some());
    }
}
