//! The app's Study panel: the study job through its commands (no window), the chart's
//! geometry, and the panel itself driven with egui_kittest.

use super::app::{click, harness_of_size};
use egui_kittest::kittest::Queryable;
use rayscope::app::study::chart;
use rayscope::app::{AppState, Command, SceneSource, StudyCommand, StudyStatus};
use rayscope::study::metrics;
use std::time::{Duration, Instant};

/// The built-in scene with a tiny study filled in: two samplers at 1 and 4 spp, 16×12.
fn tiny() -> AppState {
    let mut s = AppState::new(SceneSource::Builtin);
    let form = &mut s.study.form;
    form.vary = "sampler=random,stratified".into();
    form.spp = "1,4".into();
    (form.width, form.height) = (16, 12);
    form.reference_spp = "64".into();
    s
}

fn study(s: &mut AppState, c: StudyCommand) {
    s.apply(Command::Study(c));
}

/// Polls until the study thread is done.
fn finish(s: &mut AppState) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while s.study.is_running() && Instant::now() < deadline {
        if let Some(p) = s.study.progress() {
            assert!((0.0..=1.0).contains(&p.fraction), "{p:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
        study(s, StudyCommand::Poll);
    }
    assert!(!s.study.is_running(), "the study did not finish in time");
}

#[test]
fn a_study_runs_to_completion_with_a_row_for_every_configuration() {
    let mut s = tiny();
    assert_eq!(s.study.status, StudyStatus::Idle);
    study(&mut s, StudyCommand::Run);
    assert_eq!(s.study.error, None);
    assert!(s.study.is_running());
    let p = s.study.progress().expect("a running study has progress");
    assert_eq!(p.total, 4);
    finish(&mut s);
    assert_eq!(s.study.status, StudyStatus::Finished);
    assert!(s.study.progress().is_none());
    let r = s.study.results.as_ref().unwrap();
    let reference = r.reference.as_ref().expect("the reference");
    assert_eq!((reference.image.width, reference.image.height, reference.spp), (16, 12, 64));
    let got: Vec<(&str, u32)> = r.rows.iter().map(|row| (row.method.as_str(), row.spp)).collect();
    assert_eq!(got, [("random", 1), ("random", 4), ("stratified", 1), ("stratified", 4)]);
    for (row, m) in r.rows.iter().zip(&r.measured) {
        assert!(row.time_s > 0.0 && row.rmse > 0.0 && row.rays > 0, "{row:?}");
        assert_eq!((m.image.width, m.image.height), (16, 12));
    }
    assert!(r.rows.iter().any(|row| row.pareto), "someone is on the Pareto front");
    assert_eq!(r.fits.iter().map(|f| f.method.as_str()).collect::<Vec<_>>(), ["random", "stratified"]);
    assert!(r.fits.iter().all(|f| f.slope_time.is_some() && f.slope_spp.is_some()));
    assert_eq!(r.errors.len(), 4);
    assert!(r.errors.iter().all(|e| e.len() == 16 * 12));
    assert!(r.error_scale > 0.0);
    assert!(r.chart_points().iter().all(Option::is_some));

    // Again on the same scene and size: the reference is reused, not rendered again.
    let before = reference.image.clone();
    study(&mut s, StudyCommand::Run);
    finish(&mut s);
    assert_eq!(s.study.status, StudyStatus::Finished);
    assert_eq!(s.study.results.as_ref().unwrap().reference.as_ref().unwrap().image, before);
}

#[test]
fn picking_a_point_selects_its_row_and_its_pixels_tell_their_error() {
    let mut s = tiny();
    study(&mut s, StudyCommand::Run);
    finish(&mut s);
    let r = s.study.results.clone().unwrap();
    let target = r.rows.iter().position(|row| row.method == "stratified" && row.spp == 4).unwrap();
    let points = r.chart_points();
    let at = points[target].unwrap();
    assert_eq!(chart::nearest(&points, at, 1e-9), Some(target));
    study(&mut s, StudyCommand::Select(chart::nearest(&points, at, 1e-9)));
    assert_eq!(s.study.selected, Some(target));
    let version = s.study.version;
    study(&mut s, StudyCommand::Select(Some(target)));
    assert_eq!(s.study.version, version, "the same pick changes nothing");
    // Pixel (5, 7) of the picked render, against the reference.
    let m = &r.measured[target];
    let reference = &r.reference.as_ref().unwrap().image;
    let map = metrics::error_map(&m.image, reference);
    let p = r.pixel(target, 5, 7).unwrap();
    assert_eq!(p.error, map[7 * 16 + 5]);
    assert_eq!(p.render, m.image.pixels[7 * 16 + 5]);
    assert_eq!(p.reference, reference.pixels[7 * 16 + 5]);
    assert_eq!(p.error, f64::from((p.render - p.reference).abs().element_sum()) / 3.0);
    assert_eq!(r.pixel(target, 16, 0), None, "outside the image");
    assert_eq!(r.pixel(99, 0, 0), None, "no such configuration");
    study(&mut s, StudyCommand::Select(Some(99)));
    assert_eq!(s.study.selected, None, "an unknown row picks nothing");
}

#[test]
fn bad_fields_are_errors_in_words_and_start_nothing() {
    let cases: [(&str, &str, &str); 6] = [
        (
            "colour=red",
            "1,4",
            "`colour`: expected sampler, accel, max_depth, cutoff, tolerance, light_samples or glossy_samples",
        ),
        (
            "sampler=random,jittered",
            "1,4",
            "sampler `jittered`: expected regular, random, stratified or sobol",
        ),
        ("sampler", "1,4", "expected AXIS=V1,V2"),
        ("sampler=random", "1,x", "spp `x`: expected a whole number"),
        ("sampler=random", "0", "spp `0`: must be between 1 and 16384, got 0"),
        ("sampler=random", " , ", "spp: give at least one sample count"),
    ];
    for (vary, spp, expected) in cases {
        let mut s = tiny();
        s.study.form.vary = vary.into();
        s.study.form.spp = spp.into();
        study(&mut s, StudyCommand::Run);
        let error = s.study.error.clone().unwrap_or_default();
        assert!(error.contains(expected), "{vary} / {spp}: {error}");
        assert!(!s.study.is_running());
        assert_eq!(s.study.status, StudyStatus::Idle);
        assert!(s.study.results.is_none());
    }
    let mut s = tiny();
    s.study.form.reference_spp = "lots".into();
    study(&mut s, StudyCommand::Run);
    assert!(s.study.error.as_deref().unwrap().contains("reference spp `lots`"), "{:?}", s.study.error);
    s.study.form.reference_spp = String::new();
    s.study.form.width = 0;
    study(&mut s, StudyCommand::Run);
    assert!(s.study.error.as_deref().unwrap().starts_with("width: must be between 1"), "{:?}", s.study.error);
}

#[test]
fn a_cancelled_study_stops_and_keeps_what_it_measured() {
    let mut s = tiny();
    s.study.form.spp = "1,4,16,64".into();
    s.study.form.vary = "sampler=random,stratified,sobol".into();
    s.study.form.reference_spp = "1024".into();
    study(&mut s, StudyCommand::Run);
    study(&mut s, StudyCommand::Run);
    assert!(s.study.error.as_deref().unwrap().contains("still running"), "{:?}", s.study.error);
    study(&mut s, StudyCommand::Cancel);
    assert_eq!(s.study.status, StudyStatus::Cancelling);
    finish(&mut s);
    assert_eq!(s.study.status, StudyStatus::Cancelled);
    let r = s.study.results.as_ref().unwrap();
    assert!(r.rows.len() < 12, "{} rows: the cancel came too late", r.rows.len());
}

#[test]
fn the_nearest_point_is_picked_within_the_radius_only() {
    let points = [Some([0.0, 0.0]), None, Some([10.0, 0.0]), Some([3.0, 4.0]), Some([f64::NAN, 0.0])];
    assert_eq!(chart::nearest(&points, [2.0, 3.0], 5.0), Some(3));
    assert_eq!(chart::nearest(&points, [1.0, 0.0], 5.0), Some(0));
    assert_eq!(chart::nearest(&points, [9.0, 1.0], 5.0), Some(2));
    assert_eq!(chart::nearest(&points, [5.0, -1.0], 6.0), Some(0), "a tie goes to the first");
    assert_eq!(chart::nearest(&points, [5.0, 20.0], 5.0), None, "nothing within the radius");
    assert_eq!(chart::nearest(&[], [0.0, 0.0], 5.0), None);
}

#[test]
fn log_axes_tick_and_label_the_real_values() {
    let ticks = chart::log_ticks(-2.01, 0.01);
    let decades: Vec<f64> = ticks.iter().filter(|t| t.step == 1.0).map(|t| t.at).collect();
    assert_eq!(decades, [-2.0, -1.0, 0.0]);
    assert_eq!(ticks.len(), 3 + 2 * 8, "1 to 9 in each of two decades, and 1");
    assert!(ticks.iter().any(|t| (t.at - (-2.0 + 5f64.log10())).abs() < 1e-12 && t.step == 0.3));
    // Shorter than the 1–9 ticks can mark: even steps in the log.
    let short = chart::log_ticks(-1.98, -1.97);
    assert!(short.len() >= 3, "{short:?}");
    assert!(chart::log_ticks(1.0, 1.0).is_empty());
    assert!(chart::log_ticks(f64::NAN, 1.0).is_empty());
    assert!(chart::log_ticks(-300.0, 300.0).len() <= 10, "a huge zoom-out stays cheap");
    assert_eq!(chart::number(0.0123), "0.0123");
    assert_eq!(chart::number(0.5), "0.5");
    assert_eq!(chart::number(250.0), "250");
    assert_eq!(chart::number(2e-7), "2e-7");
    assert_eq!(chart::number(10f64.powf(-2.0)), "0.01");
    assert_eq!(chart::seconds(0.012), "12 ms");
    assert_eq!(chart::seconds(0.00085), "850 µs");
    assert_eq!(chart::seconds(1.5), "1.5 s");
    assert_eq!(chart::seconds(10f64.powf(-3.0)), "1 ms");
}

#[test]
fn each_method_gets_its_fitted_line_and_slope_in_the_legend() {
    let mut s = tiny();
    study(&mut s, StudyCommand::Run);
    finish(&mut s);
    let r = s.study.results.as_ref().unwrap();
    for fit in &r.fits {
        let [a, b] = chart::fit_line(&r.rows, fit).expect("two points make a line");
        assert!(((b[1] - a[1]) / (b[0] - a[0]) - fit.slope_time.unwrap()).abs() < 1e-9);
        let legend = chart::legend(fit);
        assert!(legend.starts_with(&format!("{}: {:.2}", fit.method, fit.slope_time.unwrap())), "{legend}");
        assert!(legend.contains(&format!("{:.2} vs spp", fit.slope_spp.unwrap())), "{legend}");
    }
    let front = chart::pareto_front(&r.rows);
    assert_eq!(front.len(), r.rows.iter().filter(|row| row.pareto).count());
    assert!(front.windows(2).all(|w| w[0][0] <= w[1][0]), "fastest first");
}

// ---- The panel in the real UI, driven with egui_kittest ----

#[test]
fn the_panel_runs_a_study_and_a_click_on_a_point_shows_its_images() {
    let mut h = harness_of_size(egui::vec2(1500.0, 1000.0));
    h.run();
    h.get_by_label("Study").click();
    h.run();
    assert!(h.state().state.study.open);
    // The defaults, from the scene's 640×480.
    let form = h.state().state.study.form.clone();
    assert_eq!(
        (form.vary.as_str(), form.spp.as_str(), form.width, form.height, form.runs),
        ("sampler=random,stratified,sobol", "1,4,16,64", 96, 72, 1)
    );
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "vary");
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "spp");
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "reference spp");
    // A bad axis, typed: the error shows in the panel.
    let vary = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "vary");
    vary.focus();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "vary").type_text("x");
    h.run();
    h.get_by_label("Run study").click();
    h.run();
    h.get_by_label_contains("vary: sampler `sobolx`: expected regular, random, stratified or sobol");
    {
        let form = &mut h.state_mut().state.study.form;
        form.vary = "sampler=random,stratified".into();
        form.spp = "1,4".into();
        (form.width, form.height) = (16, 12);
        form.reference_spp = "64".into();
    }
    h.get_by_label("Run study").click();
    h.run();
    let deadline = Instant::now() + Duration::from_secs(120);
    while h.state().state.study.is_running() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    h.run();
    assert_eq!(h.state().state.study.status, StudyStatus::Finished);
    h.get_by_label("Study chart");
    // The legend: each method with its fitted slopes.
    // (The slope against time depends on the timing, noisy for renders of a few
    // milliseconds; the one against spp does not, and is negative.)
    for method in ["random", "stratified"] {
        h.get_by_label_contains(&format!("{method}: "));
    }
    assert_eq!(h.query_all_by_label_contains(" vs time, -").count(), 2);
    assert!(h.query_all_by_label_contains("Click a point of the chart").count() > 0);
    let target = 3;
    let at = h.state().study_point_on_screen(target).expect("the point is drawn");
    click(&mut h, at);
    assert_eq!(h.state().state.study.selected, Some(target), "the click did not pick the point");
    let error_image = h.get_by_label("Study error image").rect();
    h.get_by_label("Study render");
    h.event(egui::Event::PointerMoved(error_image.min + egui::vec2(1.0, 1.0)));
    h.run();
    let r = h.state().state.study.results.as_ref().unwrap();
    let expected = format!("pixel (0, 0): error {:.4}", r.pixel(target, 0, 0).unwrap().error);
    h.get_by_label_contains(&expected);
}
