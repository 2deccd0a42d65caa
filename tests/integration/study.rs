//! Speed against accuracy: the study's measurements, fits and files.

use super::common::scene;
use rayscope::Scene;
use rayscope::accel::AccelKind;
use rayscope::sampling::Sampler;
use rayscope::study::fit::fits;
use rayscope::study::regions::Regions;
use rayscope::study::{Row, Value, Vary, mark_pareto, measure, render_reference};

/// A floor lit by a 2×2 area light and half shadowed by an occluder at height 2: the
/// penumbra covers the whole strip the camera sees from above (smooth, area-lit).
fn penumbra() -> Scene {
    scene(
        r#"{ "camera": { "position": [0, 1, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 25.36, "width": 32, "height": 8 },
             "settings": { "max_depth": 0 },
             "lights": [ { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 2] } ],
             "objects": [ { "type": "plane", "normal": [0, 1, 0] },
                          { "type": "sphere", "center": [5, 0, 5], "radius": 0.5 },
                          { "type": "box", "min": [-10, 1.9999, -10], "max": [0, 2, 10] } ] }"#,
    )
}

fn rows(scene: &Scene, values: &[Value], spps: &[u32], reference_spp: u32) -> Vec<Row> {
    let reference = render_reference(scene, reference_spp, &|| {}).unwrap();
    let regions = Regions::find(scene, &reference.image);
    let mut rows = Vec::new();
    for v in values {
        for &n in spps {
            rows.push(measure(scene, *v, n, 1, &reference, &regions, &|| {}).unwrap().row);
        }
    }
    mark_pareto(&mut rows);
    rows
}

#[test]
fn random_sampling_converges_at_the_monte_carlo_rate() {
    let rows = rows(&penumbra(), &[Value::Sampler(Sampler::Random)], &[4, 16, 64, 256], 4096);
    let fit = &fits(&rows)[0];
    let slope = fit.slope_spp.unwrap();
    assert!((slope + 0.5).abs() < 0.1, "random: RMSE ∝ spp^{slope}");
    assert!(fit.slope_spp_error.unwrap() < 0.1, "{fit:?}");
    // The penumbra region covers the strip; a scene with no lens or glossy surface has
    // neither region.
    let regions = &rows[0].region_rmse;
    let region = |name: &str| regions.iter().find(|(n, _)| n == name).unwrap().1;
    assert!(region("penumbra").is_some());
    assert_eq!(region("defocus"), None);
    assert_eq!(region("glossy"), None);
}

#[test]
fn stratified_and_sobol_converge_faster_than_random_on_the_penumbra() {
    let values = [
        Value::Sampler(Sampler::Random),
        Value::Sampler(Sampler::Stratified),
        Value::Sampler(Sampler::Sobol),
    ];
    let rows = rows(&penumbra(), &values, &[4, 16, 64], 4096);
    let f = fits(&rows);
    let slope = |i: usize| f[i].slope_spp.unwrap();
    assert!(slope(1) < slope(0) - 0.1, "stratified {} vs random {}", slope(1), slope(0));
    assert!(slope(2) < slope(0) - 0.1, "sobol {} vs random {}", slope(2), slope(0));
    // At 64 spp the low-discrepancy sampler is no worse than stratified.
    let at = |m: &str| rows.iter().find(|r| r.method == m && r.spp == 64).unwrap().rmse;
    assert!(
        at("sobol") <= 1.1 * at("stratified"),
        "sobol {} vs stratified {}",
        at("sobol"),
        at("stratified")
    );
}

#[test]
fn the_acceleration_structure_costs_time_but_never_accuracy() {
    let s = penumbra();
    let values: Vec<Value> =
        [AccelKind::None, AccelKind::Bvh, AccelKind::Grid, AccelKind::Wide].map(Value::Accel).to_vec();
    let rows = rows(&s, &values, &[4], 64);
    let first = rows[0].rmse;
    assert!(first > 0.0);
    for r in &rows {
        assert_eq!(r.rmse.to_bits(), first.to_bits(), "{}: the image changed", r.method);
    }
}

#[test]
fn the_pareto_front_keeps_the_undominated_points() {
    let row = |method: &str, time_s: f64, rmse: f64| Row {
        method: method.into(),
        sampler: "random".into(),
        spp: 1,
        runs: 1,
        time_s,
        time_min_s: time_s,
        time_max_s: time_s,
        rays: 1,
        samples: 1.0,
        rmse,
        rel_mse: 0.0,
        region_rmse: Vec::new(),
        efficiency: 0.0,
        pareto: false,
    };
    let mut rows = vec![row("a", 1.0, 0.5), row("b", 2.0, 0.2), row("c", 2.5, 0.3), row("d", 0.5, 0.9)];
    mark_pareto(&mut rows);
    let front: Vec<&str> = rows.iter().filter(|r| r.pareto).map(|r| r.method.as_str()).collect();
    assert_eq!(front, ["a", "b", "d"], "c is slower and worse than b");
}

#[test]
fn a_tolerance_against_the_scenes_regular_sampler_names_the_scenes_setting() {
    let mut regular = penumbra();
    regular.settings.sampler = Some(Sampler::Regular);
    let e = rayscope::study::configured(&regular, Value::Tolerance(Some(0.01)), 16).unwrap_err().to_string();
    assert!(
        e.contains("repeat the same points") && e.contains("the scene's settings.sampler is \"regular\""),
        "{e}"
    );
    // A sampler varied to regular with the scene's own (random) sampler says nothing of it.
    let mut tolerant = penumbra();
    tolerant.settings.sampler = Some(Sampler::Random);
    tolerant.settings.tolerance = Some(0.01);
    let e =
        rayscope::study::configured(&tolerant, Value::Sampler(Sampler::Regular), 16).unwrap_err().to_string();
    assert!(e.contains("repeat the same points") && !e.contains("the scene's settings.sampler"), "{e}");
}

#[test]
fn vary_names_its_problem() {
    assert!(Vary::parse("sampler=random,sobol").is_ok());
    assert_eq!(Vary::parse("max_depth=1,5").unwrap().values, [Value::MaxDepth(1), Value::MaxDepth(5)]);
    let e = Vary::parse("sampler=random,halton").unwrap_err();
    assert!(e.contains("sampler `halton`: expected regular, random, stratified or sobol"), "{e}");
    assert!(Vary::parse("colour=red").unwrap_err().contains(
        "`colour`: expected sampler, accel, max_depth, cutoff, tolerance, light_samples or glossy_samples"
    ));
    assert_eq!(
        Vary::parse("tolerance=off,0.01").unwrap().values,
        [Value::Tolerance(None), Value::Tolerance(Some(0.01))]
    );
    assert!(
        Vary::parse("tolerance=0").unwrap_err().contains("tolerance `0`: expected off or a number above 0")
    );
    assert!(Vary::parse("sampler").unwrap_err().contains("expected AXIS=V1,V2"));
    let e = Vary::parse("=1,2").unwrap_err();
    assert!(e.starts_with("`=1,2`: nothing before `=`: name what to vary, one of sampler, accel"), "{e}");
    assert!(Vary::parse("max_depth=99").unwrap_err().contains("from 0 to 64"));
    assert!(Vary::parse("cutoff=2").unwrap_err().contains("from 0 to 1"));
}

#[cfg(feature = "cli")]
#[test]
fn the_study_command_writes_its_files() {
    use std::process::Command;
    let dir = std::env::temp_dir().join(format!("rayscope-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_rayscope"))
        .args(["study", "scenes/soft-shadows.json", "--vary", "sampler=random,stratified", "--spp", "1,4"])
        .args(["--width", "24", "--height", "18", "--runs", "1", "--reference-spp", "64", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    let mut lines = csv.lines();
    insta::assert_snapshot!("study_csv_header", lines.next().unwrap());
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    assert_eq!(
        rows.iter().map(|r| (r[0], r[2])).collect::<Vec<_>>(),
        [("random", "1"), ("random", "4"), ("stratified", "1"), ("stratified", "4")]
    );
    // The JSON's layout: its keys, and each row's and fit's keys.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>().join(", ");
    let layout = format!(
        "top: {}\nrow: {}\nfit: {}\nreference: {}",
        keys(&json),
        keys(&json["rows"][0]),
        keys(&json["fits"][0]),
        keys(&json["reference"])
    );
    insta::assert_snapshot!("study_json_layout", layout);
    assert_eq!(json["reference"]["spp"], 64);
    for f in ["chart.png", "error-random-1spp.png", "error-stratified-4spp.png"] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{f}");
    }
    let svg = std::fs::read_to_string(dir.join("chart.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("random") && svg.contains("N^-1/2"));
    // A second run reuses the reference from the cache.
    let again = || {
        Command::new(env!("CARGO_BIN_EXE_rayscope"))
            .args(["study", "scenes/soft-shadows.json", "--vary", "sampler=random", "--spp", "1"])
            .args(["--width", "24", "--height", "18", "--runs", "1", "--reference-spp", "64", "-o"])
            .arg(&dir)
            .output()
            .unwrap()
    };
    let o = again();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("from "), "{err}");
    // A cache file damaged since (one value made NaN, one bit flipped) is rendered again,
    // not trusted.
    let cache = std::fs::read_dir(dir.join("cache")).unwrap().next().unwrap().unwrap().path();
    let good = std::fs::read(&cache).unwrap();
    let mut nan = good.clone();
    nan[14..18].copy_from_slice(&f32::NAN.to_le_bytes());
    let mut flipped = good.clone();
    flipped[20] ^= 1;
    // An older format's cache, and one whose start is damaged too.
    let mut older = good.clone();
    older[..6].copy_from_slice(b"RSREF1");
    let mut zeroed = good.clone();
    zeroed[..4].fill(0);
    for damaged in [nan, flipped, older, zeroed] {
        std::fs::write(&cache, &damaged).unwrap();
        let o = again();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success() && err.contains("reference: rendering 64 spp"), "{err}");
        assert_eq!(std::fs::read(&cache).unwrap(), good, "the cache is written again, as it was");
        let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
        assert!(!csv.to_lowercase().contains("nan"), "{csv}");
    }
    // The first run's images that the second does not describe are named, and kept.
    assert!(
        err.contains("also holds 3 error images of an earlier study that this one does not describe \
             (error-random-4spp.png, error-stratified-1spp.png, error-stratified-4spp.png); they are left as they were"),
        "{err}"
    );
    assert!(dir.join("error-stratified-4spp.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(feature = "cli")]
#[test]
fn bad_study_arguments_are_named() {
    use std::process::Command;
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_rayscope")).arg("study").args(args).output().unwrap();
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    assert!(
        run(&["scenes/soft-shadows.json", "--vary", "sampler=halton"]).contains("--vary sampler `halton`")
    );
    assert!(run(&["scenes/soft-shadows.json", "--spp", "0"]).contains("--spp 0"));
    assert!(run(&["no-such-scene.json"]).contains("no-such-scene.json"));
}

#[test]
fn every_naive_method_fails_somewhere_in_the_sweep_and_the_robust_one_nowhere() {
    use rayscope::study::stability::sweep;
    let s = super::common::shipped("shadows", 48, 36);
    let result = sweep(&s, &|_, _| {}).unwrap();
    let worst = |method: &str, pick: &dyn Fn(f64) -> bool| {
        result
            .points
            .iter()
            .filter(|p| p.method == method && pick(p.scale))
            .map(|p| p.acne_fraction)
            .fold(0.0, f64::max)
    };
    let all = |_: f64| true;
    assert_eq!(worst("robust", &all), 0.0, "the robust offset at every scale draws the scale-1 picture");
    assert_eq!(
        result.points.iter().filter(|p| p.method == "robust").map(|p| p.self_intersections).sum::<u64>(),
        0
    );
    assert!(worst("none", &all) > 0.01, "no offset: acne at every scale");
    assert!(result.points.iter().filter(|p| p.method == "none").all(|p| p.self_intersections > 0));
    // A fixed epsilon fails at the small scales if it is large, at the large ones if small.
    assert!(worst("epsilon:1e-4", &|s| s <= 1e-5) > 0.1);
    assert_eq!(worst("epsilon:1e-4", &|s| (1e-2..=1e6).contains(&s)), 0.0);
    assert!(worst("epsilon:1e-9", &|s| s >= 1e5) > 0.0);
    assert!(worst("normal-epsilon:1e-4", &|s| s <= 1e-5) > 0.1);
    // The textbook quadratic loses spheres once they are small and far away.
    assert!(worst("naive sphere", &|k| k >= 1e7) > 0.01);
    assert_eq!(worst("naive sphere", &|k| k <= 1e3), 0.0);
}

#[test]
fn toward_grazing_the_normal_offset_and_moller_trumbore_fail_and_the_robust_methods_do_not() {
    use rayscope::study::stability::{grazing_angles, grazing_scene, sweep_grazing};
    let points = sweep_grazing(&|_, _| {}).unwrap();
    assert_eq!(points.len(), grazing_angles().len() * 6);
    let at = |method: &str, angle: f64| {
        points.iter().find(|p| p.method == method && p.scale == angle && p.sweep == "grazing").unwrap()
    };
    for &angle in &grazing_angles() {
        let robust = at("robust", angle);
        assert_eq!((robust.acne_pixels, robust.self_intersections), (0, 0), "{angle}°");
    }
    // The floor fills the image at every angle: the robust render shows no background.
    let s = grazing_scene(0.01);
    let image = rayscope::render(&s);
    assert!(image.pixels.iter().all(|p| p.z < 0.99 || p.x > 0.0), "no blue background pixel");
    // Möller–Trumbore's determinant test drops rays that are nearly parallel to a
    // triangle: at 1e-7° every hit is lost, at 1e-3° and above none.
    let mt = at("moller-trumbore", 1e-7);
    assert_eq!(mt.missed_pixels, 32 * 32);
    assert!(
        grazing_angles().iter().filter(|&&a| a >= 1e-3).all(|&a| at("moller-trumbore", a).missed_pixels == 0)
    );
    // An offset of 1e-4 along the normal: once the light (10 away) is lower above the floor
    // than that, below 5.7e-4°, every shadow ray leaves from above the light and hits the
    // floor; above it, none does.
    for angle in [1e-4, 1e-5, 1e-7] {
        assert_eq!(at("normal-epsilon:1e-4", angle).acne_fraction, 1.0, "{angle}°");
    }
    for angle in [1e-3, 1e-2, 1.0, 30.0] {
        assert_eq!(at("normal-epsilon:1e-4", angle).acne_pixels, 0, "{angle}°");
    }
    // Without an offset the floor shadows itself at every angle somewhere.
    assert!(points.iter().filter(|p| p.method == "none").any(|p| p.acne_fraction > 0.1));
}

#[test]
fn a_large_epsilon_at_a_small_scale_leaks_light_through_the_blocker() {
    use rayscope::study::stability::sweep;
    let result = sweep(&super::common::shipped("shadows", 48, 36), &|_, _| {}).unwrap();
    let at = |method: &str, scale: f64| {
        result.points.iter().find(|p| p.method == method && p.sweep == "scale" && p.scale == scale).unwrap()
    };
    // epsilon:1e-4 in a scene 1e-5 its size: shadow rays start beyond the spheres that
    // should block them, so the shadows on the floor light up.
    assert!(at("epsilon:1e-4", 1e-5).leak_pixels > 20, "{:?}", at("epsilon:1e-4", 1e-5));
    // No offset darkens (acne), it never brightens; robust does neither.
    assert!(result.points.iter().filter(|p| p.method == "none").all(|p| p.leak_pixels == 0));
    assert!(
        result
            .points
            .iter()
            .filter(|p| p.method == "robust")
            .all(|p| p.leak_pixels == 0 && p.missed_pixels == 0)
    );
}
