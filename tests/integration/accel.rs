//! Every acceleration structure returns exactly what testing every object returns: the
//! same hits, the same images, the same ray trees (but for what they cost).

use super::common::{shipped, shipped_names};
use glam::DVec3;
use rayscope::accel::{AccelKind, RayCost};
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

const STRUCTURES: [AccelKind; 5] =
    [AccelKind::Boxes, AccelKind::Bvh, AccelKind::Grid, AccelKind::Wide, AccelKind::Auto];

#[test]
fn every_structure_finds_exactly_the_hits_of_the_plain_loop() {
    for name in ["rtiow-final", "aa-edges", "default", "mirror-glass"] {
        let plain = shipped(name, 64, 36).without_acceleration();
        assert_eq!(plain.acceleration.kind(), AccelKind::None);
        for kind in STRUCTURES {
            let scene = plain.clone().with_accel(kind);
            for ray in rays(&scene, 3000) {
                let (a, b) = (scene.intersect(&ray), plain.intersect(&ray));
                assert_eq!(
                    a.map(|(i, t)| (i, t.to_bits())),
                    b.map(|(i, t)| (i, t.to_bits())),
                    "{name}, {kind:?}: {ray:?}"
                );
                assert_eq!(
                    scene.occluded(&ray).is_some(),
                    plain.occluded(&ray).is_some(),
                    "{name}, {kind:?}: {ray:?}"
                );
            }
        }
    }
}

#[test]
fn every_shipped_scene_renders_the_same_with_every_structure() {
    for name in shipped_names() {
        let mut scene = shipped(&name, 40, 24);
        scene.settings.samples_per_pixel = scene.settings.samples_per_pixel.min(2);
        let expected = render(&scene.clone().without_acceleration());
        for kind in STRUCTURES {
            assert_eq!(render(&scene.clone().with_accel(kind)), expected, "{name} with {kind:?}");
        }
    }
}

/// A tree with the query costs set aside: what must not depend on the structure.
fn without_costs(mut t: rayscope::raytree::PixelTrace) -> rayscope::raytree::PixelTrace {
    for tree in &mut t.samples {
        for r in &mut tree.rays {
            r.cost = RayCost::default();
        }
    }
    t
}

#[test]
fn ray_trees_are_the_same_with_every_structure_but_for_their_cost() {
    let plain = shipped("rtiow-final", 160, 90).without_acceleration();
    let bvh = plain.clone().with_accel(AccelKind::Bvh);
    let grid = plain.clone().with_accel(AccelKind::Grid);
    for (x, y) in [(80, 45), (20, 70), (140, 10)] {
        let expected = rayscope::trace_pixel(&plain, x, y).unwrap();
        for scene in [&bvh, &grid, &plain.clone().with_accel(AccelKind::Boxes)] {
            let t = rayscope::trace_pixel(scene, x, y).unwrap();
            assert_eq!(without_costs(t.clone()), without_costs(expected.clone()));
        }
        // The cost is each structure's own: every object for the plain loop, a few boxes
        // and primitives for the hierarchy, cells for the grid.
        let n = plain.objects.len() as u32;
        let p0 = &expected.samples[0].rays[0].cost;
        assert_eq!(*p0, RayCost { primitives_tested: n, ..RayCost::default() });
        let b0 = rayscope::trace_pixel(&bvh, x, y).unwrap().samples[0].rays[0].cost;
        assert!(b0.nodes_visited > 0 && b0.boxes_tested > 0 && b0.primitives_tested < n / 10, "{b0:?}");
        assert_eq!(b0.cells_visited, 0);
        let g0 = rayscope::trace_pixel(&grid, x, y).unwrap().samples[0].rays[0].cost;
        assert!(g0.cells_visited > 0 && g0.nodes_visited == 0, "{g0:?}");
    }
}

#[test]
fn the_cost_of_a_ray_is_counted_as_the_structure_works() {
    // Three spheres in a row along the view, and one far off to the side.
    let json = r#"{ "camera": { "position": [0, 0, 10], "look_at": [0, 0, 0], "width": 9, "height": 9 },
        "settings": { "max_depth": 0 },
        "objects": [
          { "type": "sphere", "center": [0, 0, 0], "radius": 1 },
          { "type": "sphere", "center": [0, 0, -4], "radius": 1 },
          { "type": "sphere", "center": [0, 0, -8], "radius": 1 },
          { "type": "sphere", "center": [30, 0, 0], "radius": 1 } ] }"#;
    let scene = Scene::from_json_str(json, "row.json").unwrap();
    let centre =
        |kind| rayscope::trace_pixel(&scene.clone().with_accel(kind), 4, 4).unwrap().samples[0].rays[0].cost;
    // The plain loop tests all four. With boxes, all four boxes are tested but only the
    // first sphere: the boxes of the two behind it start beyond its hit, and the fourth is
    // off to the side.
    assert_eq!(centre(AccelKind::None), RayCost { primitives_tested: 4, ..RayCost::default() });
    assert_eq!(
        centre(AccelKind::Boxes),
        RayCost { boxes_tested: 4, primitives_tested: 1, ..RayCost::default() }
    );
    // A ray past the row's edge, parallel to it, meets no box: four box tests, no primitive.
    let edge = rayscope::trace_pixel(&scene.clone().with_accel(AccelKind::Boxes), 0, 0).unwrap();
    assert_eq!(edge.samples[0].rays[0].hit, None);
    assert_eq!(edge.samples[0].rays[0].cost, RayCost { boxes_tested: 4, ..RayCost::default() });
}

#[test]
fn auto_keeps_the_plain_loop_for_small_scenes_and_a_hierarchy_for_large() {
    for name in ["shadows", "mirror-glass", "lecture-2d", "default"] {
        assert_eq!(shipped(name, 8, 8).acceleration.kind(), AccelKind::None, "{name}");
    }
    assert_eq!(shipped("rtiow-final", 8, 8).acceleration.kind(), AccelKind::Wide);
}

#[test]
fn the_scene_file_and_its_limits_choose_the_grid() {
    let scene = Scene::from_json_str(
        r#"{ "settings": { "accel": "grid", "grid_resolution": [4, 2, 1] }, "objects": [ { "type": "sphere", "center": [0,0,0], "radius": 1 } ] }"#,
        "g.json",
    )
    .unwrap();
    match &*scene.acceleration {
        rayscope::accel::Accel::Grid(g) => assert_eq!(g.resolution(), [4, 2, 1]),
        other => panic!("{other:?}"),
    }
    let why = |scene: &Scene| scene.decisions().into_iter().find(|d| d.topic == "structure").unwrap().why;
    assert!(why(&scene).ends_with("4×2×1 cells, as settings.grid_resolution asks"), "{}", why(&scene));
    // A resolution past the grid's memory limits is halved, and the decision says so.
    let big = Scene::from_json_str(
        r#"{ "settings": { "accel": "grid", "grid_resolution": [256, 256, 256] }, "objects": [ { "type": "sphere", "center": [0,0,0], "radius": 1 } ] }"#,
        "g.json",
    )
    .unwrap();
    assert!(
        why(&big)
            .contains("128×128×128 cells: settings.grid_resolution 256×256×256 was halved until it fits"),
        "{}",
        why(&big)
    );
    let e = Scene::from_json_str(r#"{ "settings": { "grid_resolution": [4, 0, 1] } }"#, "g.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("settings.grid_resolution"), "{e}");
    let e =
        Scene::from_json_str(r#"{ "settings": { "accel": "octree" } }"#, "g.json").unwrap_err().to_string();
    assert!(e.contains("octree") && e.contains("grid"), "{e}");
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
    assert_eq!(scene.acceleration.kind(), AccelKind::Wide);
    let ray = Ray::new(DVec3::new(4.5, 0.0, 5.0), -DVec3::Z).at_time(0.9);
    for kind in STRUCTURES {
        assert_eq!(
            scene.clone().with_accel(kind).intersect(&ray).map(|(i, _)| i),
            scene.clone().without_acceleration().intersect(&ray).map(|(i, _)| i),
            "{kind:?}"
        );
    }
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
    let grid = scene.clone().with_accel(AccelKind::Grid);
    for i in 0..400 {
        let x = 1.03f64.powi(i);
        let ray = Ray::new(DVec3::new(x, 5.0, 0.0), -DVec3::Y);
        assert_eq!(scene.intersect(&ray).map(|(k, _)| k), Some(i as usize), "sphere {i}");
        assert_eq!(scene.intersect(&ray), plain.intersect(&ray));
        assert_eq!(grid.intersect(&ray), plain.intersect(&ray), "grid, sphere {i}");
        assert!(scene.occluded(&ray).is_some());
        assert!(grid.occluded(&ray).is_some());
    }
}

#[test]
fn the_grid_walks_flat_scenes_and_rays_along_cell_edges() {
    // Triangles all in the plane y = 0 (a grid one cell thick), on a 10 x 10 lattice whose
    // edges fall on cell boundaries; rays along the axes, through corners and grazing.
    let mut objects = Vec::new();
    for i in 0..10 {
        for k in 0..10 {
            let (x, z) = (f64::from(i), f64::from(k));
            objects.push(format!(
                r#"{{ "type": "triangle", "vertices": [[{x}, 0, {z}], [{}, 0, {z}], [{x}, 0, {}]] }}"#,
                x + 1.0,
                z + 1.0
            ));
        }
    }
    let scene =
        Scene::from_json_str(&format!(r#"{{ "objects": [{}] }}"#, objects.join(",")), "flat.json").unwrap();
    let plain = scene.clone().without_acceleration();
    let grid = scene.clone().with_accel(AccelKind::Grid);
    let mut rays = Vec::new();
    for i in 0..=20 {
        let a = f64::from(i) * 0.5;
        rays.push(Ray::new(DVec3::new(a, 1.0, a), -DVec3::Y)); // straight down onto corners
        rays.push(Ray::new(DVec3::new(-1.0, 0.0, a), DVec3::X)); // along the plane itself
        rays.push(Ray::new(DVec3::new(a, 2.0, -1.0), DVec3::new(0.0, -0.2, 1.0).normalize()));
        rays.push(Ray::new(DVec3::new(5.0, 0.5, 5.0), DVec3::new(a - 5.0, -0.5, 1.0).normalize()));
    }
    for ray in rays {
        assert_eq!(grid.intersect(&ray), plain.intersect(&ray), "{ray:?}");
        assert_eq!(grid.occluded(&ray).is_some(), plain.occluded(&ray).is_some(), "{ray:?}");
    }
}

#[test]
fn the_box_log_records_exactly_the_nodes_and_cells_a_query_visits() {
    use rayscope::accel::BoxLog;
    let scene = shipped("rtiow-final", 64, 36);
    for kind in [AccelKind::Bvh, AccelKind::Grid, AccelKind::Wide] {
        let s = scene.clone().with_accel(kind);
        for (x, y) in [(32.0, 18.0), (5.5, 30.5), (60.0, 2.0)] {
            let ray = s.camera.ray(x, y);
            let mut cost = RayCost::default();
            let hit = s.intersect_counted(&ray, &mut cost);
            let mut log = BoxLog::default();
            assert_eq!(s.intersect_counted(&ray, &mut log), hit, "recording changes nothing");
            let visits = if kind == AccelKind::Grid { cost.cells_visited } else { cost.nodes_visited };
            assert_eq!(log.boxes.len() as u32, visits, "{kind:?} at ({x}, {y})");
            assert!(visits > 0, "{kind:?} at ({x}, {y})");
        }
    }
    // The diagram draws them: with the overlay the picture differs, without it it does not.
    let trace = rayscope::trace_pixel(&scene.clone().with_accel(AccelKind::Bvh), 32, 18).unwrap();
    let options = rayscope::diagram::DiagramOptions {
        width: 400,
        height: 300,
        selected: Some(0),
        ..Default::default()
    };
    let plain = rayscope::diagram::draw_pixel(&scene, &trace, 0, &options).unwrap().pixmap;
    let boxed = rayscope::diagram::draw_pixel(
        &scene,
        &trace,
        0,
        &rayscope::diagram::DiagramOptions { structure: true, ..options },
    )
    .unwrap()
    .pixmap;
    assert_ne!(plain.data(), boxed.data());
}

/// A scene of random spheres, triangles, a moving sphere and a plane, seen through a lens
/// with an open shutter, lit by a point light above, a point light inside a glass bulb and
/// an area light: what the camera and light buffers must get exactly right.
fn buffer_scene(seed: u32) -> Scene {
    let u = |i: u64, d: u32| SampleRng::new(i, seed).get(d);
    let mut objects = vec![
        r#"{ "type": "plane", "point": [0, -2, 0], "normal": [0, 1, 0] }"#.to_string(),
        r#"{ "type": "sphere", "name": "bulb", "center": [1, 3, 0], "radius": 0.4, "material": { "transparency": 1, "ior": 1.5 } }"#.to_string(),
        r#"{ "type": "sphere", "center": [0, 0, 0], "radius": 0.5, "center_end": [0.6, 0, 0] }"#.to_string(),
    ];
    for i in 0..150u64 {
        let c = [u(i, 0) * 16.0 - 8.0, u(i, 1) * 6.0 - 2.0, u(i, 2) * 16.0 - 8.0];
        if i % 5 == 0 {
            let p = |k: u32| c.map(|x| x + u(i, 10 + k) * 1.2 - 0.6);
            let (a, b, d) = (p(0), p(1), p(2));
            objects.push(format!(r#"{{ "type": "triangle", "vertices": [{a:?}, {b:?}, {d:?}] }}"#));
        } else {
            objects.push(format!(
                r#"{{ "type": "sphere", "center": {c:?}, "radius": {} }}"#,
                0.05 + u(i, 3) * 0.7
            ));
        }
    }
    let json = format!(
        r#"{{ "camera": {{ "position": [3, 4, 14], "look_at": [0, 0, 0], "fov": 50, "width": 48, "height": 32,
               "aperture": 0.4, "focus_distance": 12, "shutter": [0, 1] }},
             "settings": {{ "samples_per_pixel": 2, "max_depth": 3 }},
             "lights": [ {{ "position": [2, 12, 4] }}, {{ "position": [1, 3, 0], "intensity": 0.5 }},
                         {{ "type": "rect", "position": [-6, 8, 2], "u": [2, 0, 0], "v": [0, 0, 2], "intensity": 0.5 }} ],
             "objects": [ {} ] }}"#,
        objects.join(",\n")
    );
    Scene::from_json_str(&json, "buffers.json").unwrap()
}

#[test]
fn the_camera_and_light_buffers_answer_exactly_as_the_plain_loop() {
    use rayscope::geometry::{SurfacePoint, spawn_ray_to};
    let mut scenes: Vec<Scene> = (1..=3).map(buffer_scene).collect();
    scenes.push(shipped("rtiow-final", 64, 36));
    scenes.push(shipped("bunny", 64, 36));
    let mut answered = [0u32; 2];
    for scene in scenes {
        let wide = scene.clone().with_accel(AccelKind::Wide);
        let plain = scene.clone().without_acceleration();
        assert!(wide.camera_buffer.is_some(), "{}", scene.name);
        assert!(wide.light_buffers.iter().any(Option::is_some), "{}", scene.name);
        assert!(plain.camera_buffer.is_none() && plain.light_buffers.is_empty());
        let cam = &wide.camera;
        for i in 0..1500u64 {
            let r = SampleRng::new(i, 11);
            let lens = cam.has_lens().then(|| rayscope::sampling::concentric_disk([r.get(2), r.get(3)]));
            let (px, py) = (r.get(0) * f64::from(cam.width), r.get(1) * f64::from(cam.height));
            let ray = cam.ray_through_lens(px, py, lens, cam.time(r.get(4)));
            let mut cost = RayCost::default();
            let hit = wide.primary_counted(&ray, &mut cost);
            assert_eq!(hit, plain.intersect(&ray), "{}: camera ray {ray:?}", scene.name);
            answered[0] += u32::from(cost.cells_visited == 1 && cost.boxes_tested == 0);
            let Some((object, t)) = hit else { continue };
            let surface: SurfacePoint = wide.objects[object].shape.surface(&ray, t);
            for (index, light) in wide.lights.iter().enumerate() {
                let shadow = spawn_ray_to(&surface, light.position).at_time(ray.time);
                let mut cost = RayCost::default();
                let blocked = wide.shadow_counted(&shadow, index, &mut cost).is_some();
                assert_eq!(
                    blocked,
                    plain.occluded(&shadow).is_some(),
                    "{}: shadow ray {shadow:?}",
                    scene.name
                );
                answered[1] += u32::from(cost.cells_visited == 1 && cost.boxes_tested == 0);
            }
        }
        // And the images agree, over every sample.
        assert_eq!(render(&wide), render(&plain), "{}", scene.name);
    }
    // The buffers, not the hierarchy, answered most of them.
    assert!(answered[0] > 5000 && answered[1] > 5000, "{answered:?} answered by the buffers");
}

#[test]
fn only_the_wide_structure_builds_buffers_and_a_camera_ray_then_visits_no_box() {
    let scene = shipped("rtiow-final", 64, 36);
    for kind in [AccelKind::None, AccelKind::Boxes, AccelKind::Bvh, AccelKind::Grid] {
        let s = scene.clone().with_accel(kind);
        assert!(s.camera_buffer.is_none() && s.light_buffers.is_empty(), "{kind:?}");
    }
    let trace = rayscope::trace_pixel(&scene.clone().with_accel(AccelKind::Wide), 32, 20).unwrap();
    let primary = &trace.samples[0].rays[0];
    assert_eq!(
        (primary.cost.cells_visited, primary.cost.boxes_tested, primary.cost.nodes_visited),
        (1, 0, 0)
    );
    assert!(primary.cost.primitives_tested >= 1);
    // The naive sphere test, set after the buffer was built: the buffer tests its whole
    // list (more primitives than when it stops early), and finds the plain loop's hit.
    let mut naive = scene.clone().with_accel(AccelKind::Wide);
    naive.settings.methods.sphere = rayscope::geometry::SphereRoots::Naive;
    let traced = rayscope::trace_pixel(&naive, 32, 20).unwrap();
    let plain = rayscope::trace_pixel(&naive.clone().without_acceleration(), 32, 20).unwrap();
    assert_eq!(traced.samples[0].rays[0].hit, plain.samples[0].rays[0].hit);
    let tested = |s: &Scene| -> u32 {
        (0..64)
            .step_by(3)
            .map(|x| rayscope::trace_pixel(s, x, 12).unwrap().samples[0].rays[0].cost.primitives_tested)
            .sum()
    };
    assert!(tested(&naive) > tested(&scene.clone().with_accel(AccelKind::Wide)));
    let bvh = rayscope::trace_pixel(&scene.with_accel(AccelKind::Bvh), 32, 20).unwrap();
    assert!(bvh.samples[0].rays[0].cost.boxes_tested > 0);
    assert_eq!(bvh.samples[0].rays[0].hit, primary.hit);
}

#[test]
fn a_triangle_hit_in_front_of_its_box_is_not_passed_over_by_the_camera_buffer() {
    // Found by a review: the camera lies in the triangle's plane, so for the rays of this
    // one-row image the watertight test's `t` is rounding noise, and pixel 788 "hits" the
    // triangle at t = 1.22, in front of its box. Sorted lists that stopped at the box's hit
    // (t = 1.75) took the box instead; every other structure takes the triangle.
    let json = r#"{"camera":{"position":[1.6903640585379396,-0.7256240472168312,1.2390587061636316],"look_at":[0.9142375583237023,-1.172606896402252,0.8297273951387643],"fov":0.04161492276139855,"width":801,"height":1},"settings":{"max_depth":0,"accel":"wide"},"lights":[{"position":[0,100,0]}],"objects":[{"type":"triangle","vertices":[[-5.432469845503816,-3.2599162196324425,4.080086610874826],[-14.155027444156575,-8.465148830661237,-1.285162407281505],[-1.3448081238258403,-4.468700625248809,-8.757104539488587]],"material":{"color":[1,0,0],"ambient":1}},{"type":"box","min":[0.5226421462553412,-1.5420283324247963,0.05703563759313782],"max":[0.5826421462553413,-1.4820283324247963,0.11703563759313781],"material":{"color":[0,1,0],"ambient":1}}]}"#;
    let scene = Scene::from_json_str(json, "coplanar.json").unwrap();
    assert!(scene.camera_buffer.is_some());
    let plain = scene.clone().without_acceleration();
    assert_eq!(render(&scene), render(&plain));
    let hit = |s: &Scene| {
        rayscope::trace_pixel(s, 788, 0).unwrap().samples[0].rays[0].hit.as_ref().map(|h| h.object.index)
    };
    assert_eq!(hit(&scene), hit(&plain));
}

#[test]
fn no_camera_buffer_is_built_where_its_lists_would_be_long_everywhere() {
    // Boxes that each cover the whole view: every cell would list all of them.
    let walls: Vec<String> = (0..200)
        .map(|i| {
            let z = -5.0 - f64::from(i) * 0.01;
            format!(r#"{{ "type": "box", "min": [-50, -50, {z}], "max": [50, 50, {}] }}"#, z + 0.001)
        })
        .collect();
    let json = format!(
        r#"{{ "camera": {{ "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 32, "height": 24 }},
             "lights": [ {{ "position": [0, 0, 4] }} ], "objects": [ {} ] }}"#,
        walls.join(",")
    );
    let scene = Scene::from_json_str(&json, "walls.json").unwrap();
    assert_eq!(scene.acceleration.kind(), AccelKind::Wide);
    assert!(scene.camera_buffer.is_none());
    assert_eq!(render(&scene), render(&scene.clone().without_acceleration()));
}
