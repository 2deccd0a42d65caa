//! The 2D cross-section view: geometry of the cut, the default plane, steps and goldens.

use super::common::{compare_with_golden, shipped};
use rayscope::diagram::section::{Section, section};
use rayscope::diagram::{CrossSection, DiagramOptions, PlaneChoice, draw, step_count};
use rayscope::geometry::{RayKind, Shape, Sphere};
use rayscope::trace_pixel;

fn plane_of(
    scene: &str,
    x: u32,
    y: u32,
    choice: PlaneChoice,
) -> (rayscope::Scene, rayscope::RayTree, CrossSection) {
    let s = shipped(scene, 320, 200);
    let tree = trace_pixel(&s, x, y).unwrap().into_tree();
    let plane = CrossSection::choose(&s, &tree, choice);
    (s, tree, plane)
}

#[test]
fn a_sphere_cut_at_distance_d_is_a_circle_of_radius_sqrt_r2_minus_d2() {
    let (_, _, plane) = plane_of("lecture-2d", 160, 100, PlaneChoice::Incidence);
    let center = plane.origin + plane.u * 3.0 + plane.v * -1.5 + plane.normal * 0.6;
    match section(&Shape::Sphere(Sphere { center, radius: 1.0 }), &plane, 0.0) {
        Section::Circle { center: c, radius } => {
            assert!((radius - (1.0f64 - 0.36).sqrt()).abs() < 1e-12);
            assert!((c.x - 3.0).abs() < 1e-12 && (c.y + 1.5).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let far = plane.origin + plane.normal * 1.5;
    assert!(
        matches!(section(&Shape::Sphere(Sphere { center: far, radius: 1.0 }), &plane, 0.0), Section::Missed { distance } if (distance - 0.5).abs() < 1e-12)
    );
}

#[test]
fn a_point_in_the_plane_projects_onto_itself() {
    let (_, _, plane) = plane_of("mirror-glass", 160, 100, PlaneChoice::Incidence);
    for (x, y) in [(0.0, 0.0), (2.5, -1.0), (-7.0, 3.25)] {
        let p = plane.origin + plane.u * x + plane.v * y;
        let q = plane.project(p);
        assert!(plane.distance(p).abs() < 1e-12);
        assert!((q.x - x).abs() < 1e-12 && (q.y - y).abs() < 1e-12);
        let back = plane.origin + plane.u * q.x + plane.v * q.y;
        assert!((back - p).length() < 1e-12);
    }
}

#[test]
fn the_first_reflected_and_refracted_rays_lie_in_the_plane_of_incidence() {
    for (scene, x, y) in [("mirror-glass", 160, 100), ("lecture-2d", 170, 95), ("default", 200, 110)] {
        let (s, tree, plane) = plane_of(scene, x, y, PlaneChoice::Incidence);
        assert_eq!(plane.choice, PlaneChoice::Incidence, "{scene}");
        let size = (s.camera.position - tree.rays[0].hit.as_ref().unwrap().point).length();
        let firsts: Vec<_> =
            tree.children(0).filter(|r| matches!(r.kind, RayKind::Reflected | RayKind::Refracted)).collect();
        assert!(!firsts.is_empty(), "{scene}");
        for r in firsts {
            for p in [r.origin, r.origin + r.direction * size] {
                assert!(plane.distance(p).abs() < 1e-5 * size, "{scene} ray {}: {}", r.id, plane.distance(p));
            }
        }
    }
}

#[test]
fn a_miss_falls_back_to_the_horizontal_plane_and_says_why() {
    let s = shipped("lecture-2d", 320, 200);
    let tree = trace_pixel(&s, 0, 0).unwrap().into_tree();
    assert!(tree.rays[0].hit.is_none());
    let plane = CrossSection::choose(&s, &tree, PlaneChoice::Incidence);
    assert_eq!(plane.choice, PlaneChoice::Horizontal);
    assert!(plane.reason.contains("misses"), "{}", plane.reason);
}

#[test]
fn there_is_a_step_per_event_and_every_step_differs_from_the_one_before() {
    let (s, tree, _) = plane_of("lecture-2d", 160, 100, PlaneChoice::Incidence);
    assert_eq!(step_count(&tree), tree.events.len() + 1);
    let mut previous: Option<Vec<u8>> = None;
    for step in 0..step_count(&tree) {
        let options = DiagramOptions { step, width: 480, height: 300, ..DiagramOptions::default() };
        let data = draw(&s, &tree, &options).unwrap().data().to_vec();
        if let Some(p) = &previous {
            assert_ne!(p, &data, "step {step} looks like step {}", step - 1);
        }
        previous = Some(data);
    }
    let past = DiagramOptions { step: step_count(&tree), ..DiagramOptions::default() };
    assert!(draw(&s, &tree, &past).unwrap_err().to_string().contains("does not exist"));
}

fn golden(name: &str, scene: &str, pixel: (u32, u32), step: Option<usize>, plane: PlaneChoice) {
    let s = shipped(scene, 320, 200);
    let tree = trace_pixel(&s, pixel.0, pixel.1).unwrap().into_tree();
    let step = match step {
        Some(k) => k,
        None => tree.events.len(),
    };
    let pixmap = draw(
        &s,
        &tree,
        &DiagramOptions { plane, step, width: 960, height: 600, ..DiagramOptions::default() },
    )
    .unwrap();
    compare_with_golden(name, &pixmap);
}

#[test]
fn golden_lecture_2d_first_step() {
    golden("lecture-2d-step-0", "lecture-2d", (160, 100), Some(0), PlaneChoice::Incidence);
}

#[test]
fn golden_lecture_2d_middle_step() {
    let s = shipped("lecture-2d", 320, 200);
    let middle = trace_pixel(&s, 160, 100).unwrap().into_tree().events.len() / 2;
    golden("lecture-2d-step-middle", "lecture-2d", (160, 100), Some(middle), PlaneChoice::Incidence);
}

#[test]
fn golden_lecture_2d_last_step() {
    golden("lecture-2d-step-last", "lecture-2d", (160, 100), None, PlaneChoice::Incidence);
}

#[test]
fn golden_mirror_glass_refraction_and_fresnel() {
    golden("mirror-glass-last", "mirror-glass", (160, 100), None, PlaneChoice::Incidence);
}

#[test]
fn golden_mirror_glass_horizontal_plane() {
    golden("mirror-glass-horizontal", "mirror-glass", (160, 100), None, PlaneChoice::Horizontal);
}

#[test]
fn the_centre_of_lecture_2d_tells_the_whole_story_in_one_plane() {
    // Its image is 641×401 so that pixel (320, 200) looks exactly along the view direction,
    // in the plane of the sphere centres, the eye and the light.
    let s = rayscope::Scene::from_json_file(super::common::scene_path("lecture-2d")).unwrap();
    let tree = trace_pixel(&s, 320, 200).unwrap().into_tree();
    let plane = CrossSection::choose(&s, &tree, PlaneChoice::Incidence);
    assert!(tree.rays.len() > 10);
    for r in &tree.rays {
        assert!(plane.distance(r.origin).abs() < 1e-9, "ray {} starts off the plane", r.id);
        assert!(plane.normal.dot(r.direction).abs() < 1e-9, "ray {} leaves the plane", r.id);
    }
    assert!(s.lights.iter().all(|l| plane.distance(l.position).abs() < 1e-9));
}

fn golden_pixel(name: &str, scene: &str, pixel: (u32, u32), spp: u32) {
    let mut s = shipped(scene, 320, 200);
    s.settings.samples_per_pixel = spp;
    let trace = trace_pixel(&s, pixel.0, pixel.1).unwrap();
    let options = DiagramOptions { width: 960, height: 600, ..DiagramOptions::default() };
    let pixmap = rayscope::diagram::draw_pixel(&s, &trace, 0, &options).unwrap().pixmap;
    compare_with_golden(name, &pixmap);
}

#[test]
fn golden_soft_shadows_with_the_spread_of_shadow_rays_and_the_pixel_samples() {
    golden_pixel("soft-shadows-samples", "soft-shadows", (105, 150), 16);
}

#[test]
fn golden_depth_of_field_with_lens_samples() {
    golden_pixel("depth-of-field-lens", "depth-of-field", (40, 130), 16);
}

#[test]
fn the_sample_positions_of_different_samplers_draw_differently() {
    let draw_with = |sampler| {
        let mut s = shipped("aa-edges", 160, 120);
        s.settings.samples_per_pixel = 16;
        s.settings.sampler = Some(sampler);
        let trace = trace_pixel(&s, 60, 60).unwrap();
        rayscope::diagram::draw_pixel(
            &s,
            &trace,
            0,
            &DiagramOptions { width: 640, height: 400, ..DiagramOptions::default() },
        )
        .unwrap()
        .pixmap
        .data()
        .to_vec()
    };
    use rayscope::sampling::Sampler;
    let (regular, random, stratified) =
        (draw_with(Sampler::Regular), draw_with(Sampler::Random), draw_with(Sampler::Stratified));
    assert_ne!(regular, random);
    assert_ne!(random, stratified);
    assert_ne!(regular, stratified);
    let s = shipped("soft-shadows", 64, 48);
    let trace = trace_pixel(&s, 10, 10).unwrap();
    let e = rayscope::diagram::draw_pixel(&s, &trace, 16, &DiagramOptions::default()).err().unwrap();
    assert_eq!(e.to_string(), "sample 16 does not exist: this pixel has samples 0 to 15 (16 per pixel)");
}

#[test]
fn a_click_on_a_drawn_ray_finds_that_ray() {
    // A floor pixel: the primary ray and, from its end, two shadow rays.
    let (s, tree, _) = plane_of("shadows", 160, 170, PlaneChoice::Incidence);
    assert!(tree.rays.iter().skip(1).all(|r| r.kind == RayKind::Shadow));
    let options = DiagramOptions { width: 800, height: 500, ..DiagramOptions::default() };
    let drawing = rayscope::diagram::draw_with_layout(&s, &tree, &options).unwrap();
    let primary = drawing.rays.iter().find(|r| r.id == 0).unwrap();
    let middle = (primary.start + primary.end) * 0.5;
    assert_eq!(drawing.ray_at(middle, 4.0), Some(0));
    assert_eq!(rayscope::diagram::ray_at(&drawing.rays, middle + glam::DVec2::new(0.0, 3.0), 4.0), Some(0));
    assert_eq!(drawing.ray_at(glam::DVec2::new(-50.0, -50.0), 4.0), None, "far from every ray");
}

#[test]
fn a_floor_that_crosses_the_view_is_drawn_though_its_nearest_point_is_off_view() {
    // A floor pixel of `shadows`: the ground's anchor (its point nearest the plane's origin)
    // lies outside the view, but the ground crosses it at the primary ray's hit.
    let (s, tree, plane) = plane_of("shadows", 160, 150, PlaneChoice::Incidence);
    let hit = tree.rays[0].hit.as_ref().expect("the primary ray hits the ground");
    assert_eq!(hit.object.name.as_deref(), Some("ground"));
    let ground = &s.objects[hit.object.index].shape;
    let Section::Line { point, direction } = section(ground, &plane, 0.0) else {
        panic!("the ground's cut is a line");
    };
    let options = DiagramOptions { width: 800, height: 500, ..DiagramOptions::default() };
    let drawing = rayscope::diagram::draw_with_layout(&s, &tree, &options).unwrap();
    let (w, h) = (f64::from(drawing.pixmap.width()), f64::from(drawing.pixmap.height()));
    let inside = |p: glam::DVec2| p.x >= 0.0 && p.y >= 0.0 && p.x < w && p.y < h;
    assert!(!inside(drawing.to_pixel(point)), "the case under test: the anchor is off view");
    // Points of the ground's line in view, away from every drawn ray, are ink (but for
    // the few a label covers).
    let (at, step) = (plane.project(hit.point), direction.normalize() * (1.0 / drawing.scale));
    let (mut checked, mut ink) = (0, 0);
    for k in (-600..=600).step_by(7) {
        let p = drawing.to_pixel(at + step * f64::from(k));
        let clear = drawing.rays.iter().all(|r| r.distance_to(p) > 8.0);
        if !(inside(p) && clear && p.y < h - 60.0) {
            continue;
        }
        let c = drawing.pixmap.pixel(p.x as u32, p.y as u32).unwrap();
        let light = u32::from(c.red()) + u32::from(c.green()) + u32::from(c.blue());
        ink += usize::from(light < 3 * 160);
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} points of the line were in view");
    assert!(ink * 10 >= checked * 8, "the ground line is missing: {ink} of {checked} points are ink");
}

#[test]
fn framed_on_its_step_a_ray_is_shown_up_to_what_it_meets() {
    // A floor pixel whose primary ray is long beside the tree's other rays: at each step
    // about a ray that has found its hit, that hit is in view, whatever the diagram's shape.
    let s = shipped("shadows", 640, 480);
    let tree = trace_pixel(&s, 540, 290).unwrap().into_tree();
    let plane = CrossSection::choose(&s, &tree, PlaneChoice::Incidence);
    for (width, height) in [(1280, 800), (500, 800)] {
        for step in 1..step_count(&tree) {
            let options = DiagramOptions {
                step,
                width,
                height,
                framing: rayscope::diagram::Framing::Step,
                ..DiagramOptions::default()
            };
            let drawing = rayscope::diagram::draw_with_layout(&s, &tree, &options).unwrap();
            let Some(event) = tree.events.get(step - 1) else { continue };
            let rayscope::raytree::Event::Hit { ray, .. } = event else { continue };
            let hit = tree.rays[*ray].hit.as_ref().unwrap();
            let p = drawing.to_pixel(plane.project(hit.point));
            let (w, h) = (f64::from(width), f64::from(height));
            assert!(
                p.x >= 0.0 && p.y >= 0.0 && p.x < w && p.y < h,
                "{width}x{height} step {step}: hit at {p}"
            );
        }
    }
}
