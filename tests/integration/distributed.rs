//! Distributed ray tracing: samplers, soft shadows, depth of field, motion blur, and the
//! promise that scenes without these features are traced exactly as before.

use super::common::{scene, shipped};
use glam::DVec3;
use rayscope::geometry::{RayKind, Shape};
use rayscope::render::{pixel_color, render_with};
use rayscope::sampling::Sampler;
use rayscope::tracer::{NoObserver, Tracer};
use rayscope::{Image, Scene, render, trace_pixel};

fn with_sampling(mut s: Scene, spp: u32, sampler: Sampler) -> Scene {
    s.settings.samples_per_pixel = spp;
    s.settings.sampler = Some(sampler);
    s
}

fn rmse(a: &Image, b: &Image, pixels: &[usize]) -> f64 {
    let sum: f64 = pixels.iter().map(|&i| f64::from(a.pixels[i].x - b.pixels[i].x).powi(2)).sum();
    (sum / pixels.len() as f64).sqrt()
}

/// A flat white shape on black: the pixel value is the covered fraction of the pixel.
fn coverage_scene(objects: &str, width: u32, height: u32, fov: f64) -> Scene {
    scene(&format!(
        r#"{{ "camera": {{ "position": [0, 0, 10], "look_at": [0, 0, 0], "fov": {fov}, "width": {width}, "height": {height} }},
             "lights": [ {{ "position": [0, 0, 20] }} ],
             "materials": {{ "flat": {{ "color": [1, 1, 1], "ambient": 1, "diffuse": 0 }} }},
             "objects": [ {objects} ] }}"#
    ))
}

#[test]
fn stratified_sampling_beats_random_on_edge_pixels() {
    let s = coverage_scene(
        r#"{ "type": "triangle", "vertices": [[-3, -2.7, 0], [2.2, 3, 0], [-3, 3, 0]], "material": "flat" }"#,
        48,
        36,
        20.0,
    );
    let reference = render(&with_sampling(s.clone(), 1024, Sampler::Stratified));
    let edges: Vec<usize> =
        (0..reference.pixels.len()).filter(|&i| (0.02..0.98).contains(&reference.pixels[i].x)).collect();
    assert!(edges.len() > 30, "{} edge pixels", edges.len());
    // Stratified error falls like N^-3/4 on edges, random like N^-1/2: the gap widens with N.
    for (n, factor) in [(4, 1.0), (16, 0.8), (64, 0.7)] {
        let random = rmse(&render(&with_sampling(s.clone(), n, Sampler::Random)), &reference, &edges);
        let stratified = rmse(&render(&with_sampling(s.clone(), n, Sampler::Stratified)), &reference, &edges);
        assert!(stratified < random * factor, "N = {n}: stratified {stratified} vs random {random}");
    }
}

/// A floor in the penumbra of a 2×2 area light at height 4, half covered at height 2 by an
/// occluder over x < 0, seen from straight above over x in (−0.9, 0.9): every pixel's value
/// depends on which light points its shadow rays reach, and hardly on where in the pixel
/// they start.
fn penumbra_scene(spp: u32, sampler: Sampler) -> Scene {
    with_sampling(
        scene(
            r#"{ "camera": { "position": [0, 1, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 25.36, "width": 32, "height": 8 },
                 "settings": { "max_depth": 0 },
                 "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 2] } ],
                 "objects": [ { "type": "plane", "normal": [0, 1, 0] },
                              { "type": "box", "min": [-10, 1.9999, -10], "max": [0, 2, 10] } ] }"#,
        ),
        spp,
        sampler,
    )
}

#[test]
fn every_sampler_stratifies_the_area_light_too() {
    // One sample source: the light points come from the pixel's sampler, so stratified and
    // Sobol samples stratify the penumbra, not only the pixel positions.
    let reference = render(&penumbra_scene(4096, Sampler::Stratified));
    let all: Vec<usize> = (0..reference.pixels.len()).collect();
    let lit = all.iter().filter(|&&i| reference.pixels[i].x > reference.pixels[0].x + 0.05).count();
    assert!(lit > 100, "the strip crosses the penumbra ({lit} brighter pixels)");
    let error = |spp, sampler| rmse(&render(&penumbra_scene(spp, sampler)), &reference, &all);
    for spp in [16, 64] {
        let (random, stratified, sobol) =
            (error(spp, Sampler::Random), error(spp, Sampler::Stratified), error(spp, Sampler::Sobol));
        assert!(stratified < 0.7 * random, "{spp} spp: stratified {stratified} vs random {random}");
        assert!(sobol < 0.7 * random, "{spp} spp: sobol {sobol} vs random {random}");
        if spp == 64 {
            assert!(sobol <= 1.1 * stratified, "64 spp: sobol {sobol} vs stratified {stratified}");
        }
    }
}

#[test]
fn regular_sampling_shows_structured_error_on_a_fine_pattern() {
    // Bars with a period of half a pixel: a regular 2×2 grid sees the same phase in every
    // pixel, so it reports full coverage where the truth is one half.
    let (width, fov) = (24u32, 10.0f64);
    // fov is vertical: it spans the image height of 8 pixels.
    let world_per_pixel = 2.0 * 10.0 * (fov.to_radians() / 2.0).tan() / 8.0;
    let period = world_per_pixel / 2.0;
    let half_width = f64::from(width) / 2.0 * world_per_pixel;
    let bars: Vec<String> = (0..(2 * width))
        .map(|k| {
            let centre = -half_width + period * (f64::from(k) + 0.5);
            format!(
                r#"{{ "type": "box", "min": [{}, -1, -0.01], "max": [{}, 1, 0], "material": "flat" }}"#,
                centre - period / 4.0,
                centre + period / 4.0
            )
        })
        .collect();
    let s = coverage_scene(&bars.join(","), width, 8, fov);
    let reference = render(&with_sampling(s.clone(), 1024, Sampler::Stratified));
    let all: Vec<usize> = (0..reference.pixels.len()).collect();
    let (regular_image, stratified_image) = (
        render(&with_sampling(s.clone(), 4, Sampler::Regular)),
        render(&with_sampling(s.clone(), 4, Sampler::Stratified)),
    );
    let regular = rmse(&regular_image, &reference, &all);
    let stratified = rmse(&stratified_image, &reference, &all);
    assert!(regular > 1.5 * stratified, "regular {regular} vs stratified {stratified}");
    // The structure: the regular grid's error is one bias repeated in every pixel (it sees
    // full coverage where the truth is a half); the stratified error is noise around zero.
    let bias = |img: &Image| {
        all.iter().map(|&i| f64::from(img.pixels[i].x - reference.pixels[i].x)).sum::<f64>()
            / all.len() as f64
    };
    assert!(bias(&regular_image) > 0.4, "regular bias {}", bias(&regular_image));
    assert!(bias(&stratified_image).abs() < 0.1, "stratified bias {}", bias(&stratified_image));
}

#[test]
fn the_share_of_shadow_rays_reaching_an_area_light_is_the_visible_fraction() {
    // A 2×2 light at height 4 over x ∈ [−1, 1]; a thin occluder at height 2 over x < 0.
    // From p = (0.3, 0, 0) a ray to light point x = lx crosses height 2 at 0.15 + lx/2,
    // so it is blocked when lx < −0.3: the visible fraction is (1 + 0.3)/2 = 0.65.
    let s = scene(
        r#"{ "camera": { "position": [0.3, 1, 0], "look_at": [0.3, 0, 0], "up": [0, 0, -1], "fov": 0.001, "width": 1, "height": 1 },
             "settings": { "samples_per_pixel": 4096, "max_depth": 0 },
             "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 2] } ],
             "objects": [ { "type": "plane", "normal": [0, 1, 0] },
                          { "type": "box", "min": [-10, 1.9999, -10], "max": [0, 2, 10] } ] }"#,
    );
    let trace = trace_pixel(&s, 0, 0).unwrap();
    let shadow: Vec<_> =
        trace.samples.iter().flat_map(|t| t.rays.iter().filter(|r| r.kind == RayKind::Shadow)).collect();
    assert_eq!(shadow.len(), 4096);
    let reached = shadow.iter().filter(|r| r.hit.is_none()).count() as f64 / 4096.0;
    assert!((reached - 0.65).abs() < 0.03, "visible fraction {reached}");
    // Every light point lies on the light.
    for t in &trace.samples {
        for lp in &t.sample.light_points {
            assert!((lp.point.y - 4.0).abs() < 1e-9 && lp.point.x.abs() <= 1.0 && lp.point.z.abs() <= 1.0);
        }
    }
}

#[test]
fn a_point_at_the_focus_distance_is_sharp_and_one_off_it_is_not() {
    let make = |wall_z: f64| {
        scene(&format!(
            r#"{{ "camera": {{ "position": [0, 0, 10], "look_at": [0, 0, 0], "fov": 1e-7, "width": 1, "height": 1,
                              "aperture": 1.0, "focus_distance": 10 }},
                 "settings": {{ "samples_per_pixel": 64, "max_depth": 0 }},
                 "objects": [ {{ "type": "plane", "point": [0, 0, {wall_z}], "normal": [0, 0, 1] }} ] }}"#
        ))
    };
    let spread = |s: &Scene| {
        let trace = trace_pixel(s, 0, 0).unwrap();
        let hits: Vec<DVec3> = trace.samples.iter().map(|t| t.rays[0].hit.as_ref().unwrap().point).collect();
        let lens_spread = trace
            .samples
            .iter()
            .map(|t| (t.rays[0].origin - trace.samples[0].rays[0].origin).length())
            .fold(0.0, f64::max);
        assert!(lens_spread > 0.3, "the primary rays start all over the lens");
        hits.iter().map(|p| (*p - hits[0]).length()).fold(0.0, f64::max)
    };
    assert!(spread(&make(0.0)) < 1e-6, "in focus: every lens sample meets the same point");
    assert!(spread(&make(5.0)) > 0.1, "half way to the lens the samples disagree");
}

fn touches_moving(trace: &rayscope::raytree::PixelTrace, scene: &Scene) -> bool {
    trace.samples.iter().flat_map(|t| &t.rays).any(|r| {
        r.hit.as_ref().is_some_and(|h| matches!(scene.objects[h.object.index].shape, Shape::MovingSphere(_)))
    })
}

#[test]
fn a_stationary_object_is_unchanged_by_motion_blur() {
    let blurred = shipped("motion-blur", 48, 32);
    let mut still = blurred.clone();
    still.camera.shutter = [0.0, 0.0];
    let (a, b) = (render(&blurred), render(&still));
    let mut compared = 0;
    for y in 0..32 {
        for x in 0..48 {
            let (ta, tb) = (trace_pixel(&blurred, x, y).unwrap(), trace_pixel(&still, x, y).unwrap());
            if !touches_moving(&ta, &blurred) && !touches_moving(&tb, &still) {
                assert_eq!(a.get(x, y), b.get(x, y), "pixel ({x}, {y})");
                compared += 1;
            }
        }
    }
    assert!(compared > 500, "{compared} pixels away from the moving spheres");
    assert_ne!(a, b, "the moving spheres do blur");
}

#[test]
fn no_aperture_and_a_zero_length_shutter_reproduce_the_pinhole_static_image() {
    let src = std::fs::read_to_string(super::common::scene_path("motion-blur")).unwrap();
    let instant = src.replace(r#""shutter": [0, 1]"#, r#""shutter": [0.4, 0.4], "aperture": 0"#);
    // The static scene: every sphere where it is at time 0.4.
    let mut fixed: serde_json::Value = serde_json::from_str(&src).unwrap();
    fixed["camera"].as_object_mut().unwrap().remove("shutter");
    for o in fixed["objects"].as_array_mut().unwrap() {
        if let Some(end) = o.as_object_mut().unwrap().remove("center_end") {
            for i in 0..3 {
                let (c, e) = (o["center"][i].as_f64().unwrap(), end[i].as_f64().unwrap());
                o["center"][i] = serde_json::json!(c + (e - c) * 0.4);
            }
        }
    }
    let a = Scene::from_json_str(&instant, "instant.json").unwrap().with_image_size(40, 28);
    let b = Scene::from_json_str(&fixed.to_string(), "static.json").unwrap().with_image_size(40, 28);
    let (ia, ib) = (render(&a), render(&b));
    let differing =
        ia.pixels.iter().zip(&ib.pixels).filter(|(p, q)| (**p - **q).abs().max_element() > 1e-12).count();
    assert!(
        differing <= 2,
        "{differing} pixels differ (a moving sphere at t = 0.4 is only rounding away from a static one)"
    );
    let mut pinhole = shipped("depth-of-field", 40, 28);
    let lens = render(&{
        let mut s = pinhole.clone();
        s.camera.aperture = 0.0;
        s
    });
    pinhole.camera.aperture = 0.0;
    pinhole.camera.focus_distance = 123.0; // irrelevant without a lens
    assert_eq!(lens, render(&pinhole));
}

#[test]
fn one_sample_per_pixel_is_the_whitted_ray_through_the_pixel_centre_bit_for_bit() {
    for name in ["mirror-glass", "shadows", "lecture-2d"] {
        let s = shipped(name, 32, 24);
        let mut tracer = Tracer::new(&s, NoObserver);
        let mut direct = Tracer::new(&s, NoObserver);
        for (x, y) in [(0, 0), (16, 12), (31, 23), (7, 19)] {
            let expected = direct.trace_primary(&s.camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5));
            assert_eq!(
                pixel_color(&mut tracer, &s, x, y).to_array().map(f64::to_bits),
                expected.to_array().map(f64::to_bits)
            );
        }
    }
}

#[test]
fn every_sampled_pixel_trace_equals_the_render_and_is_thread_independent() {
    for name in ["soft-shadows", "depth-of-field", "glossy", "motion-blur", "environment", "aa-edges"] {
        let s = with_sampling(shipped(name, 20, 14), 4, Sampler::Stratified);
        let image = render(&s);
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| render(&s));
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| render(&s));
        assert_eq!(one, two, "{name}");
        for y in 0..14 {
            for x in 0..20 {
                let t = trace_pixel(&s, x, y).unwrap();
                assert_eq!(
                    rayscope::image::as_stored(t.color),
                    image.get(x, y).unwrap(),
                    "{name} ({x}, {y})"
                );
                assert_eq!(t.samples.len(), 4);
                let mean = t.samples.iter().map(|s| s.color).sum::<DVec3>() / 4.0;
                assert_eq!(t.color, mean);
            }
        }
    }
}

#[test]
fn render_time_tracks_the_samples_and_the_ray_count_is_linear() {
    // Rays per pixel grow linearly with samples per pixel (time is measured by the bench).
    let s = shipped("soft-shadows", 24, 18);
    let rays = |n| {
        render_with(&with_sampling(s.clone(), n, Sampler::Stratified), || NoObserver, &|| {}).stats.total()
    };
    let (r1, r4, r16) = (rays(1), rays(4), rays(16));
    let ratio = |a: u64, b: u64| a as f64 / b as f64;
    assert!((ratio(r4, r1) - 4.0).abs() < 0.2 && (ratio(r16, r4) - 4.0).abs() < 0.2, "{r1} {r4} {r16}");
}

#[test]
fn a_missing_environment_image_is_named() {
    let e = Scene::from_json_str(r#"{ "environment": { "image": "no-such-sky.png" } }"#, "scenes/x.json")
        .unwrap_err();
    let text = e.to_string();
    assert!(text.contains("environment.image: cannot read PNG scenes/no-such-sky.png"), "{text}");
}

#[test]
fn area_light_fields_are_checked_by_type() {
    let e = Scene::from_json_str(
        r#"{ "lights": [ { "type": "rect", "position": [0, 1, 0], "u": [1, 0, 0] } ] }"#,
        "l.json",
    )
    .unwrap_err();
    assert!(e.to_string().contains("lights[0]: a rect light needs `v`"), "{e}");
    let e = Scene::from_json_str(r#"{ "lights": [ { "position": [0, 1, 0], "radius": 2 } ] }"#, "l.json")
        .unwrap_err();
    assert!(e.to_string().contains("lights[0].radius: a point light has no `radius`"), "{e}");
    let e = Scene::from_json_str(r#"{ "settings": { "samples_per_pixel": 0 } }"#, "l.json").unwrap_err();
    assert!(e.to_string().contains("settings.samples_per_pixel: must be between 1 and 16384, got 0"), "{e}");
    let e = Scene::from_json_str(r#"{ "settings": { "sampler": "halton" } }"#, "l.json").unwrap_err();
    assert!(e.to_string().contains("unknown value `halton`"), "{e}");
}

#[test]
fn light_samples_cast_that_many_shadow_rays_per_hit_and_their_average_is_the_visible_fraction() {
    // The visible-fraction scene of above: with 64 shadow rays per hit, one camera sample
    // already measures the fraction 0.65, and its tree holds all 64 rays.
    let mut s = scene(
        r#"{ "camera": { "position": [0.3, 1, 0], "look_at": [0.3, 0, 0], "up": [0, 0, -1], "fov": 0.001, "width": 1, "height": 1 },
             "settings": { "max_depth": 0, "light_samples": 64 },
             "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 2], "intensity": 1 } ],
             "materials": { "m": { "color": [1, 1, 1], "ambient": 0, "diffuse": 1, "specular": 0 } },
             "objects": [ { "type": "plane", "normal": [0, 1, 0], "material": "m" },
                          { "type": "box", "min": [-10, 1.9999, -10], "max": [0, 2, 10], "material": "m" } ] }"#,
    );
    let trace = trace_pixel(&s, 0, 0).unwrap();
    let tree = trace.tree();
    let shadow: Vec<_> = tree.rays.iter().filter(|r| r.kind == RayKind::Shadow).collect();
    assert_eq!((trace.samples.len(), shadow.len()), (1, 64));
    let reached = shadow.iter().filter(|r| r.hit.is_none()).count() as f64 / 64.0;
    // A regular sample: the 64 points are the centres of an 8 × 8 grid over the light. The
    // visible part, lx > −0.3, is 5.2 columns wide, and 5 column centres lie in it: 40 of 64.
    assert_eq!(reached, 40.0 / 64.0);
    assert_eq!(tree.sample.light_points.len(), 64);
    // The colour is the diffuse term averaged over the rays that got through.
    assert_eq!(as_stored_color(trace.color), render(&s).get(0, 0).unwrap());
    // One ray per hit by default: the tree of a Whitted scene keeps one shadow ray per light.
    s.settings.light_samples = 1;
    let one = trace_pixel(&s, 0, 0).unwrap();
    assert_eq!(one.tree().rays.iter().filter(|r| r.kind == RayKind::Shadow).count(), 1);
}

#[test]
fn more_light_samples_per_hit_lower_the_penumbras_error_at_one_camera_sample() {
    let reference = render(&penumbra_scene(4096, Sampler::Stratified));
    let all: Vec<usize> = (0..reference.pixels.len()).collect();
    let error = |n| {
        let mut s = penumbra_scene(1, Sampler::Random);
        s.settings.light_samples = n;
        rmse(&render(&s), &reference, &all)
    };
    let (one, four, sixteen) = (error(1), error(4), error(16));
    assert!(four < 0.7 * one && sixteen < 0.7 * four, "1: {one}, 4: {four}, 16: {sixteen}");
}

#[test]
fn glossy_samples_spawn_that_many_reflected_rays_each_with_its_share() {
    let mut s = shipped("glossy", 48, 32);
    s.settings.samples_per_pixel = 1;
    s.settings.glossy_samples = 8;
    let image = render(&s);
    // Some pixel sees a glossy surface: its primary ray has 8 reflected children.
    let mut found = false;
    for (x, y) in (0..32).flat_map(|y| (0..48).map(move |x| (x, y))) {
        let trace = trace_pixel(&s, x, y).unwrap();
        let tree = trace.tree();
        let children: Vec<_> = tree.children(0).filter(|c| c.kind == RayKind::Reflected).collect();
        let material = tree.rays[0].hit.as_ref().map(|h| &s.materials[s.objects[h.object.index].material]);
        if material.is_some_and(|m| m.roughness > 0.0 && m.reflective > 0.0) && !children.is_empty() {
            assert_eq!(children.len(), 8, "({x}, {y})");
            let w = children[0].weight;
            assert!(children.iter().all(|c| (c.weight - w).abs() < 1e-12), "equal shares");
            assert_eq!(as_stored_color(trace.color), image.get(x, y).unwrap(), "({x}, {y})");
            found = true;
            break;
        }
    }
    assert!(found, "no glossy pixel found");
}

fn as_stored_color(c: rayscope::Color) -> glam::DVec3 {
    rayscope::image::as_stored(c)
}

#[test]
fn more_glossy_rays_average_the_reflection_and_never_cut_it() {
    // A glossy ball that reflects half of a white background, with a cutoff of 0.3: its
    // reflected rays carry weight 0.5, and sharing it among N rays (each counting 1/N of the
    // colour) must not make them fall below the cutoff. They did: with 2 rays each had 0.25
    // and was skipped, and the ball went black.
    let trace = |glossy_samples: u32| {
        let src = format!(
            r#"{{
              "camera": {{ "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 8, "height": 8, "fov": 20 }},
              "background": [1, 1, 1],
              "settings": {{ "max_depth": 3, "cutoff": 0.3, "glossy_samples": {glossy_samples} }},
              "lights": [ {{ "position": [5, 5, 5] }} ],
              "materials": {{ "g": {{ "color": [0.5, 0.5, 0.5], "ambient": 0, "diffuse": 0, "specular": 0,
                                     "reflective": 0.5, "roughness": 0.2, "glossy": "phong" }} }},
              "objects": [ {{ "type": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "g" }} ]
            }}"#
        );
        trace_pixel(&Scene::from_json_str(&src, "glossy-cutoff.json").unwrap(), 4, 4).unwrap()
    };
    for n in [1, 2, 4, 16] {
        let t = trace(n);
        let reflected: Vec<_> = t.tree().rays.iter().filter(|r| r.kind == RayKind::Reflected).collect();
        assert_eq!(reflected.len(), n as usize, "{n} glossy rays");
        assert!(reflected.iter().all(|r| (r.weight - 0.5).abs() < 1e-12), "{n} glossy rays: weights");
        // Every ray escapes to the white background: the ball shows half of it, whatever N.
        assert!((t.color.x - 0.5).abs() < 1e-9, "{n} glossy rays: {}", t.color.x);
        super::shading::check_colour_sums(t.tree());
    }
    // The shipped glossy scene with several glossy rays: the trees add up the same way.
    let mut scene = shipped("glossy", 64, 48);
    scene.settings.glossy_samples = 4;
    for (x, y) in [(32, 24), (20, 30), (45, 20)] {
        super::shading::check_colour_sums(trace_pixel(&scene, x, y).unwrap().tree());
    }
}
