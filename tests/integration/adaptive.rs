//! Adaptive sampling: pixels take samples only while their estimated error is above
//! `settings.tolerance`; the trace says how many and why they stopped.

use super::common::shipped;
use rayscope::Scene;
use rayscope::heatmap::{CostMap, Metric};
use rayscope::image::as_stored;
use rayscope::render::{render_with, trace_pixel};
use rayscope::sampling::{SampleStop, Sampler};
use rayscope::study::compare::{UNIFORM, against_uniform};
use rayscope::study::regions::Regions;
use rayscope::study::{Value, measure, render_reference};
use rayscope::tracer::NoObserver;

/// The two-light hard-shadow scene with `tolerance` and a sample limit of `spp`.
fn shadows(sampler: Sampler, spp: u32, tolerance: Option<f64>) -> Scene {
    let mut s = shipped("shadows", 64, 48);
    s.settings.sampler = Some(sampler);
    s.settings.samples_per_pixel = spp;
    s.settings.tolerance = tolerance;
    s
}

#[test]
fn adaptive_reaches_uniform_error_with_at_least_30_percent_fewer_samples() {
    // Point lights: the floor, the shadows and the background are flat; only silhouettes
    // and shadow edges need many samples. Stratified batches are less well stratified
    // together than one set (see `sampling::adaptive`), so it is held to a tighter tolerance.
    for (sampler, tolerance) in [(Sampler::Sobol, 0.01), (Sampler::Stratified, 0.005)] {
        let base = shadows(sampler, 1, None);
        let reference = render_reference(&base, 2048, &|| {}).unwrap();
        let regions = Regions::find(&base, &reference.image);
        let row = |value, spp| measure(&base, value, spp, 1, &reference, &regions, &|| {}).unwrap().row;
        let uniform: Vec<_> = [16, 64, 256].map(|n| row(Value::Tolerance(None), n)).into();
        let adaptive = row(Value::Tolerance(Some(tolerance)), 256);
        assert_eq!(uniform[1].samples, 64.0);
        let mut rows = uniform.clone();
        rows.push(adaptive.clone());
        let compared = against_uniform(&rows);
        assert_eq!(compared.len(), 1);
        let c = &compared[0];
        let saved = c.samples_saved_at_equal_error.unwrap();
        assert!(
            saved >= 0.3,
            "{sampler:?}: {} samples per pixel for RMSE {}, uniform needs {:?}",
            c.samples,
            c.rmse,
            c.uniform_samples_at_equal_error
        );
        if sampler == Sampler::Sobol {
            // And directly: below uniform's error at 64 spp with under 70% of its samples.
            let (u, a) = (&uniform[1], &adaptive);
            assert!(a.rmse <= u.rmse, "adaptive RMSE {} above uniform's {}", a.rmse, u.rmse);
            assert!(a.samples <= 0.7 * u.samples, "{} samples per pixel", a.samples);
        }
        assert_eq!(rows.iter().filter(|r| r.method == UNIFORM).count(), 3);
    }
}

#[test]
fn flat_pixels_stop_at_the_first_batch_and_edges_take_more() {
    let s = shadows(Sampler::Sobol, 256, Some(0.01));
    let map = CostMap::of(&s);
    let samples = |x: u32, y: u32| map.samples[(y * map.width + x) as usize];
    // The top-left corner sees only the background: every sample is the same colour.
    assert_eq!(samples(0, 0), 16);
    let trace = trace_pixel(&s, 0, 0).unwrap();
    let sampling = trace.sampling.unwrap();
    assert_eq!((sampling.samples, sampling.limit, sampling.stop), (16, 256, SampleStop::Converged));
    assert!(sampling.std_error.unwrap() <= 0.01);
    assert_eq!(trace.samples.len(), 16, "one recorded tree per sample taken");
    // Some pixels (on silhouettes) take every sample, and most take the first batch only.
    let full = map.samples.iter().filter(|&&n| n == 256).count();
    let first = map.samples.iter().filter(|&&n| n == 16).count();
    assert!(full > 0 && first > map.samples.len() / 2, "{full} full, {first} at the first batch");
    // The heatmap of samples shows these counts; its scale is the largest.
    assert_eq!(map.max(Metric::Samples), 256);
    assert!(map.draw(Metric::Samples).is_some());
}

#[test]
fn the_trace_of_an_adaptive_pixel_takes_exactly_the_renders_samples() {
    let s = shadows(Sampler::Sobol, 64, Some(0.01));
    let image = render_with(&s, || NoObserver, &|| {}).image;
    let map = CostMap::of(&s);
    let mut stops = std::collections::BTreeSet::new();
    // A few pixels that stopped at the first batch and a few that took every sample.
    let index = |pick: &dyn Fn(u32) -> bool| -> Vec<u32> {
        let all = map.samples.iter().enumerate().filter(|(_, n)| pick(**n)).map(|(i, _)| i as u32);
        all.step_by(7).take(4).collect()
    };
    let picked: Vec<u32> = [index(&|n| n == 16), index(&|n| n == 64), index(&|n| n > 16 && n < 64)].concat();
    for (x, y) in picked.into_iter().map(|i| (i % 64, i / 64)) {
        let trace = trace_pixel(&s, x, y).unwrap();
        assert_eq!(as_stored(trace.color), image.get(x, y).unwrap(), "({x}, {y})");
        let sampling = trace.sampling.unwrap();
        assert_eq!(sampling.samples, map.samples[(y * 64 + x) as usize], "({x}, {y})");
        assert_eq!(trace.samples.len() as u32, sampling.samples);
        let indices: Vec<u32> = trace.samples.iter().map(|t| t.sample.camera.index).collect();
        assert_eq!(indices, (0..sampling.samples).collect::<Vec<_>>(), "samples numbered in order");
        if sampling.stop == SampleStop::Converged {
            assert!(sampling.std_error.unwrap() <= 0.01);
        } else {
            assert_eq!(sampling.samples, 64);
        }
        stops.insert(format!("{:?}", sampling.stop));
        let json = trace.to_json(0);
        assert_eq!(json["sampling"]["samples"], sampling.samples);
        assert_eq!(json["sampling"]["stop"], sampling.stop.name());
        let text = trace.to_text(0);
        assert!(text.contains("adaptive sampling:") && text.contains("stopped because"), "{text}");
    }
    assert_eq!(stops.len(), 2, "both converged and limited pixels among these: {stops:?}");
}

#[test]
fn adaptive_images_do_not_depend_on_the_thread_count() {
    let s = shadows(Sampler::Stratified, 64, Some(0.005));
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| render_with(&s, || NoObserver, &|| {}))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.image, two.image);
    assert_eq!((one.samples, one.stats), (two.samples, two.stats));
    assert!(one.samples < 64 * 64 * 48, "{} samples", one.samples);
}

#[test]
fn without_a_tolerance_nothing_changes_and_one_sample_stays_whitted() {
    // A tolerance with one sample per pixel has nothing to adapt: the image is the Whitted
    // one, bit for bit, and the trace records no sampling.
    let whitted = shadows(Sampler::Regular, 1, None);
    let with = shadows(Sampler::Regular, 1, Some(0.01));
    assert!(with.settings.adaptive().is_none());
    assert_eq!(rayscope::render::render(&whitted), rayscope::render::render(&with));
    assert!(trace_pixel(&with, 5, 5).unwrap().sampling.is_none());
    // Without a tolerance every pixel takes every sample.
    let uniform = shadows(Sampler::Sobol, 16, None);
    let r = render_with(&uniform, || NoObserver, &|| {});
    assert_eq!(r.samples, 16 * 64 * 48);
    assert!(trace_pixel(&uniform, 5, 5).unwrap().sampling.is_none());
}

#[test]
fn a_tolerance_with_the_regular_grid_is_refused_where_it_is_set() {
    let base = r#"{ "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "width": 8, "height": 6 },
        "settings": SETTINGS, "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#;
    let load = |settings: &str| {
        Scene::from_json_str(&base.replace("SETTINGS", settings), "adaptive.json").map_err(|e| e.to_string())
    };
    let e = load(r#"{ "samples_per_pixel": 16, "sampler": "regular", "tolerance": 0.01 }"#).unwrap_err();
    assert!(e.contains("settings.sampler") && e.contains("regular"), "{e}");
    let e = load(r#"{ "samples_per_pixel": 16, "tolerance": -1 }"#).unwrap_err();
    assert!(e.contains("settings.tolerance") && e.contains("> 0"), "{e}");
    let e = load(r#"{ "samples_per_pixel": 16, "tolerance": 0.01, "min_samples": 1 }"#).unwrap_err();
    assert!(e.contains("settings.min_samples") && e.contains("between 2"), "{e}");
    let ok = load(r#"{ "samples_per_pixel": 64, "tolerance": 0.01, "min_samples": 500 }"#).unwrap();
    assert_eq!(ok.settings.adaptive().unwrap().min_samples, 64, "at most the sample limit");
}
