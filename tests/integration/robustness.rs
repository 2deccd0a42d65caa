//! Spawned rays never re-hit the surface they leave, at every scene scale from 1e-4 to 1e6,
//! and grazing, tangent and degenerate cases give no NaN.

use glam::DVec3;
use proptest::prelude::*;
use rayscope::geometry::{AaBox, Plane, Ray, Shape, Sphere, Triangle, spawn_ray, spawn_ray_to};

fn unit(z: f64, phi: f64) -> DVec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

prop_compose! {
    fn any_unit()(z in -1.0f64..1.0, phi in 0.0f64..std::f64::consts::TAU) -> DVec3 { unit(z, phi) }
}

prop_compose! {
    /// A scale 10^e for e in [-4, 6] and an offset of the object from the origin, up to
    /// 100 times its size (so coordinates are large compared with the object).
    fn placement()(e in -4.0f64..6.0, dir in any_unit(), far in 0.0f64..100.0) -> (f64, DVec3) {
        let s = 10f64.powf(e);
        (s, dir * far * s)
    }
}

/// Shoots a ray at `target` from `from_side`, and returns the surface point found.
fn hit_at(
    shape: &Shape,
    target: DVec3,
    approach: DVec3,
    scale: f64,
) -> Option<(Ray, rayscope::geometry::SurfacePoint)> {
    let origin = target + approach * 3.0 * scale;
    let ray = Ray::new(origin, (target - origin).normalize());
    let t = shape.intersect(&ray)?;
    Some((ray, shape.surface(&ray, t)))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn spawned_rays_never_rehit_their_own_sphere(
        (s, offset) in placement(), r in 0.1f64..2.0, a in any_unit(), b in any_unit(), w in any_unit(),
    ) {
        let sphere = Sphere { center: offset, radius: r * s };
        let shape = Shape::Sphere(sphere);
        // Approach from the outside hemisphere of the target point.
        let approach = if b.dot(a) > 0.05 { b } else { (b + 2.0 * a).normalize() };
        let Some((_, surface)) = hit_at(&shape, offset + a * sphere.radius, approach, sphere.radius) else {
            return Ok(()); // a grazing approach may hit elsewhere first or miss
        };
        let n = surface.normal;
        let out = spawn_ray(&surface, w);
        let cos = w.dot(n);
        if cos > 0.0 {
            prop_assert_eq!(shape.intersect(&out), None, "outgoing ray re-hit its sphere");
        } else if cos < -1e-6 {
            // Going in: the next hit is the far side of the chord, not the start point.
            let chord = -2.0 * sphere.radius * cos;
            let t = shape.intersect(&out);
            prop_assert!(t.is_some_and(|t| t > 0.5 * chord), "t = {:?}, chord = {}", t, chord);
        }
    }

    #[test]
    fn spawned_rays_never_rehit_their_own_plane(
        (s, offset) in placement(), n in any_unit(), a in any_unit(), b in any_unit(), w in any_unit(),
    ) {
        let plane = Plane { point: offset, normal: n };
        let shape = Shape::Plane(plane);
        let tangent = (a - n * a.dot(n)) * s;
        let side = if b.dot(n).abs() > 0.05 { b } else { (b + n).normalize() };
        let Some((_, surface)) = hit_at(&shape, offset + tangent, side, s) else { return Ok(()) };
        prop_assume!(w.dot(n).abs() > 1e-9);
        prop_assert_eq!(shape.intersect(&spawn_ray(&surface, w)), None);
    }

    #[test]
    fn spawned_rays_never_rehit_their_own_triangle(
        (s, offset) in placement(), e1 in any_unit(), e2 in any_unit(),
        u in 0.0f64..1.0, v in 0.0f64..1.0, b in any_unit(), w in any_unit(),
    ) {
        let tri = Triangle { vertices: [offset, offset + e1 * s, offset + e2 * s] };
        let Some(n) = tri.normal() else { return Ok(()) };
        prop_assume!(e1.cross(e2).length() > 0.05);
        let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
        let target = offset + (e1 * u + e2 * v) * s;
        let shape = Shape::Triangle(tri);
        let side = if b.dot(n).abs() > 0.05 { b } else { (b + n).normalize() };
        let Some((_, surface)) = hit_at(&shape, target, side, s) else { return Ok(()) };
        prop_assume!(w.dot(n).abs() > 1e-9);
        prop_assert_eq!(shape.intersect(&spawn_ray(&surface, w)), None);
    }

    #[test]
    fn rays_leaving_a_box_face_never_rehit_it(
        (s, offset) in placement(), axis in 0usize..3, upper in any::<bool>(),
        p in (0.01f64..0.99, 0.01f64..0.99), w in any_unit(),
    ) {
        let b = AaBox { min: offset, max: offset + DVec3::new(1.0, 2.0, 3.0) * s };
        let mut target = b.min + (b.max - b.min) * DVec3::new(p.0, p.1, 0.5);
        target[axis] = if upper { b.max[axis] } else { b.min[axis] };
        let mut n = DVec3::ZERO;
        n[axis] = if upper { 1.0 } else { -1.0 };
        let shape = Shape::Box(b);
        let Some((_, surface)) = hit_at(&shape, target, (n + DVec3::splat(0.1)).normalize(), s) else { return Ok(()) };
        let w = if w.dot(surface.normal) < 0.0 { -w } else { w };
        prop_assume!(w.dot(surface.normal) > 1e-9);
        prop_assert_eq!(shape.intersect(&spawn_ray(&surface, w)), None);
    }

    #[test]
    fn shadow_rays_to_a_light_outside_never_hit_their_own_sphere(
        (s, offset) in placement(), a in any_unit(), l in any_unit(), d in 1.1f64..100.0,
    ) {
        let sphere = Sphere { center: offset, radius: s };
        let shape = Shape::Sphere(sphere);
        let Some((_, surface)) = hit_at(&shape, offset + a * s, a, s) else { return Ok(()) };
        let light = offset + (a + l).normalize_or(a) * d * s;
        // A light above the tangent plane must be visible from the point.
        prop_assume!((light - surface.point).dot(surface.normal) > 1e-6 * s);
        prop_assert_eq!(shape.intersect(&spawn_ray_to(&surface, light)), None);
    }
}

#[test]
fn tangent_and_grazing_rays_give_finite_results_everywhere() {
    let shapes = [
        Shape::Sphere(Sphere { center: DVec3::ZERO, radius: 1.0 }),
        Shape::Plane(Plane { point: DVec3::ZERO, normal: DVec3::Y }),
        Shape::Triangle(Triangle { vertices: [DVec3::ZERO, DVec3::X, DVec3::Z] }),
        Shape::Box(AaBox { min: DVec3::splat(-1.0), max: DVec3::ONE }),
    ];
    let rays = [
        Ray::new(DVec3::new(-5.0, 1.0, 0.0), DVec3::X), // tangent to the sphere, along a box edge
        Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X), // in the plane / triangle plane
        Ray::new(DVec3::new(1.0, 0.0, 0.0), DVec3::Y),  // starting on the sphere, tangent
        Ray::new(DVec3::new(0.5, 5.0, 0.0), -DVec3::Y), // exactly onto the triangle's edge
        Ray::new(DVec3::ZERO, DVec3::new(1.0, 1e-300, 0.0).normalize()),
    ];
    for shape in &shapes {
        for ray in &rays {
            if let Some(t) = shape.intersect(ray) {
                assert!(t.is_finite() && t > 0.0, "{shape:?} {ray:?}");
                let p = shape.surface(ray, t);
                assert!(
                    p.point.is_finite() && p.normal.is_finite() && p.error.is_finite(),
                    "{shape:?} {ray:?}"
                );
                assert!((p.normal.length() - 1.0).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn a_whole_scene_at_extreme_scales_renders_the_same_picture() {
    // The same scene scaled by 1e-4 and 1e6 must give the same image as at scale 1, up to
    // rounding: no acne, no lost shadows.
    let base = |k: f64| {
        let v = |x: f64| x * k;
        format!(
            r#"{{ "camera": {{ "position": [0, {}, {}], "look_at": [0, {}, 0], "width": 40, "height": 30 }},
                 "lights": [ {{ "position": [{}, {}, {}] }} ],
                 "materials": {{ "m": {{ "reflective": 0.5, "specular": 0.5 }}, "g": {{ "reflective": 1, "transparency": 1, "ior": 1.5 }} }},
                 "objects": [ {{ "type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "m" }},
                              {{ "type": "sphere", "center": [{}, {}, 0], "radius": {}, "material": "m" }},
                              {{ "type": "sphere", "center": [{}, {}, 0], "radius": {}, "material": "g" }} ] }}"#,
            v(1.5),
            v(6.0),
            v(0.8),
            v(3.0),
            v(5.0),
            v(4.0),
            v(-1.1),
            v(1.0),
            v(1.0),
            v(1.1),
            v(1.0),
            v(1.0)
        )
    };
    let render = |k: f64| rayscope::render(&rayscope::Scene::from_json_str(&base(k), "s.json").unwrap());
    let reference = render(1.0);
    for k in [1e-4, 1e6] {
        let image = render(k);
        let differing = reference
            .pixels
            .iter()
            .zip(&image.pixels)
            .filter(|(a, b)| (**a - **b).abs().max_element() > 1e-6)
            .count();
        assert!(differing <= 3, "scale {k}: {differing} of 1200 pixels differ");
    }
}

mod naive_methods {
    use glam::DVec3;
    use rayscope::geometry::{Ray, Sphere, Triangle};

    #[test]
    fn the_textbook_quadratic_loses_a_tiny_far_sphere_that_the_stable_one_keeps() {
        // A 1 cm sphere 10 000 km away: b² and 4ac agree in every digit the f64 keeps.
        let (d, r) = (1e7, 1e-2);
        let s = Sphere { center: DVec3::new(0.3, -0.2, d), radius: r };
        let mut wrong = 0;
        for k in 0..200 {
            // Rays through the sphere at different offsets from its centre.
            let off = (f64::from(k) / 200.0 - 0.5) * 1.6 * r;
            let target = s.center + DVec3::new(off, 0.0, 0.0);
            let ray = Ray::new(DVec3::ZERO, target.normalize());
            let truth = {
                // Distance to the near surface, from the chord's half length; the miss
                // distance from a cross product, which does not cancel.
                let along = s.center.dot(ray.direction);
                let miss = s.center.cross(ray.direction).length();
                along - (r * r - miss * miss).max(0.0).sqrt()
            };
            let stable = s.intersect(&ray).expect("the stable roots find the sphere");
            assert!((stable - truth).abs() < 1e-3 * r, "stable {stable} vs {truth}");
            match s.intersect_naive(&ray) {
                Some(t) if (t - truth).abs() < 1e-3 * r => {}
                _ => wrong += 1,
            }
        }
        assert!(wrong > 100, "the naive roots should miss or misplace most of these hits ({wrong} of 200)");
    }

    #[test]
    fn moller_trumbore_agrees_with_the_watertight_test_away_from_edges() {
        let t = Triangle {
            vertices: [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)],
        };
        let ray = Ray::new(DVec3::new(0.1, -0.2, 5.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(t.intersect(&ray), t.intersect_moller_trumbore(&ray));
        // A grazing ray at 1e-9 rad: the watertight test keeps it, the epsilon drops it.
        let graze = Ray::new(DVec3::new(0.0, -5.0, 5e-9), DVec3::new(0.0, 1.0, -1e-9).normalize());
        assert!(t.intersect(&graze).is_some());
        assert_eq!(t.intersect_moller_trumbore(&graze), None);
    }
}

mod chosen_methods {
    use super::super::common::{scene, shipped};
    use rayscope::geometry::{Offset, SphereRoots};
    use rayscope::{render, trace_pixel};

    /// Pixels whose colour differs by more than 0.05 in some channel.
    fn differing(a: &rayscope::Image, b: &rayscope::Image) -> usize {
        a.pixels.iter().zip(&b.pixels).filter(|(p, q)| (**p - **q).abs().max_element() > 0.05).count()
    }

    #[test]
    fn no_offset_gives_acne_and_the_robust_offset_none() {
        let robust = shipped("shadows", 120, 90);
        let mut none = robust.clone();
        none.settings.methods.offset = Offset::None;
        let (a, b) = (render(&robust), render(&none));
        let acne = differing(&a, &b);
        assert!(acne > a.pixels.len() / 100, "only {acne} acne pixels with no offset");
        // A fixed epsilon suits this unit-sized scene: the picture is the robust one.
        let mut eps = robust.clone();
        eps.settings.methods.offset = Offset::Epsilon(1e-4);
        assert!(differing(&a, &render(&eps)) < a.pixels.len() / 200);
    }

    #[test]
    fn the_methods_are_read_from_the_scene_and_recorded_in_the_trace() {
        let s = scene(
            r#"{ "settings": { "offset": "epsilon:0.001", "sphere": "naive", "triangle": "moller-trumbore" },
                 "camera": { "width": 8, "height": 6 }, "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
        );
        assert_eq!(s.settings.methods.offset, Offset::Epsilon(0.001));
        assert_eq!(s.settings.methods.sphere, SphereRoots::Naive);
        let trace = trace_pixel(&s, 4, 3).unwrap();
        let json = trace.to_json(0);
        assert_eq!(json["methods"]["offset"], "epsilon:0.001");
        assert_eq!(json["methods"]["sphere"], "naive");
        assert_eq!(json["methods"]["triangle"], "moller-trumbore");
        assert!(trace.to_text(0).contains("offset epsilon:0.001, sphere naive, triangle moller-trumbore"));
        // The robust defaults are not written out.
        let plain = trace_pixel(&shipped("shadows", 8, 6), 4, 3).unwrap().to_json(0);
        assert!(plain.get("methods").is_none());
    }

    #[test]
    fn a_bad_method_names_its_place() {
        let e = rayscope::Scene::from_json_str(r#"{ "settings": { "offset": "epsilon:0" } }"#, "m.json")
            .unwrap_err();
        assert!(
            e.to_string().contains("settings.offset: `epsilon:0`: the distance must be a number in (0, 1]"),
            "{e}"
        );
        let e =
            rayscope::Scene::from_json_str(r#"{ "settings": { "sphere": "fast" } }"#, "m.json").unwrap_err();
        assert!(e.to_string().contains("unknown value `fast`"), "{e}");
    }
}

/// A light that lies on a surface (on the floor, on a ball's top) meets its shadow rays
/// only at their end: with every structure, no shadow ray from the wall is blocked by the
/// surface the light lies on, neither in the recorded trees (which ask each structure for
/// the nearest blocker) nor in the render's query (`shadow_counted`, which `wide` answers
/// from the light buffers' lists). They were blocked at
/// random by rounding before the rays stopped `SHADOW_EPSILON` short of the light.
#[test]
fn a_light_on_a_surface_never_shadows_the_points_it_sees() {
    for accel in ["none", "bvh", "grid", "wide"] {
        let s = crate::common::scene(&format!(
            r#"{{ "camera": {{ "position": [0, 4, 6], "look_at": [0, 4, -2], "fov": 30, "width": 24, "height": 16 }},
                 "settings": {{ "max_depth": 0, "accel": "{accel}" }},
                 "lights": [ {{ "position": [-1.5, 0, 1] }}, {{ "position": [1.5, 1.1, 0.5] }} ],
                 "objects": [ {{ "type": "plane", "normal": [0, 1, 0] }},
                              {{ "type": "plane", "point": [0, 0, -2], "normal": [0, 0, 1] }},
                              {{ "type": "sphere", "center": [1.5, 0.6, 0.5], "radius": 0.5 }} ] }}"#
        ));
        let mut shadow_rays = 0;
        for y in 0..16 {
            for x in 0..24 {
                let trace = rayscope::trace_pixel(&s, x, y).unwrap();
                for r in trace.samples.iter().flat_map(|t| &t.rays) {
                    if r.kind == rayscope::geometry::RayKind::Shadow {
                        assert!(
                            r.hit.is_none(),
                            "{accel}: pixel ({x}, {y}) ray {} blocked: {:?}",
                            r.id,
                            r.hit
                        );
                        shadow_rays += 1;
                    }
                }
            }
        }
        assert!(shadow_rays > 500, "{accel}: {shadow_rays} shadow rays");
        let wall = &s.objects[1].shape;
        for i in 0..2000 {
            let p = DVec3::new(-4.0 + (i % 50) as f64 * 0.16, 1.5 + (i / 50) as f64 * 0.08, -2.0);
            let from = p + DVec3::new(0.3, 0.2, 5.0);
            let ray = Ray::new(from, (p - from).normalize());
            let surface = wall.surface(&ray, wall.intersect(&ray).expect("aimed at the wall"));
            for (l, light) in s.lights.iter().enumerate() {
                let shadow = spawn_ray_to(&surface, light.position);
                let blocker = s.shadow_counted(&shadow, l, &mut ());
                assert_eq!(blocker, None, "{accel}: from {:?} to light {l}", surface.point);
            }
        }
    }
}
