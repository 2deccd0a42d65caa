//! The debugger reads scenes on a thread of its own: a large mesh never freezes the window,
//! the scene on screen stays live meanwhile, and the newest choice wins.

use super::common::scene_path;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rayscope::app::{Command, RayscopeUi, SceneSource};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// A scene with a mesh of about 80 000 triangles: long enough to read (a second or more in
/// a debug build) that the first frames after asking for it come before it is ready.
/// The large scene, in a folder of the test's own (`tag`): a test that writes its file must
/// not be seen by the file watch of another running at the same time, which would reload.
fn large_scene(tag: &str) -> SceneSource {
    let dir = std::env::temp_dir().join(format!("rayscope-app-loading-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("sheet.obj");
    if !obj.exists() {
        let n = 200;
        let mut text = String::new();
        for j in 0..n {
            for i in 0..n {
                text += &format!(
                    "v {} 0 {}\n",
                    f64::from(i) / f64::from(n) - 0.5,
                    f64::from(j) / f64::from(n) - 0.5
                );
            }
        }
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let a = j * n + i + 1;
                text += &format!("f {a} {} {}\nf {a} {} {}\n", a + 1, a + n + 1, a + n + 1, a + n);
            }
        }
        std::fs::write(&obj, text).unwrap();
    }
    let scene = dir.join("large.json");
    std::fs::write(
        &scene,
        r#"{ "name": "large", "camera": { "position": [0, 2, 2], "look_at": [0, 0, 0], "width": 64, "height": 48 },
             "lights": [ { "position": [0, 4, 0] } ],
             "objects": [ { "type": "mesh", "file": "sheet.obj" } ] }"#,
    )
    .unwrap();
    SceneSource::File(scene)
}

fn ui_on_mirror_glass() -> RayscopeUi {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut ui = RayscopeUi::new(SceneSource::File(scene_path("mirror-glass")), &scenes, None);
    // Every load goes on in the background, however small its scene.
    ui.load_wait = Duration::ZERO;
    ui
}

fn harness(ui: RayscopeUi) -> Harness<'static, RayscopeUi> {
    Harness::builder()
        .with_max_steps(16)
        .with_size(egui::vec2(1400.0, 860.0))
        .build_ui_state(|ui, s: &mut RayscopeUi| s.ui(ui), ui)
}

/// Draws frames until no scene is being read (at most a minute).
fn wait_for_load(h: &mut Harness<'static, RayscopeUi>) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while h.state().loading().is_some() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    assert_eq!(h.state().loading(), None, "the scene was not read within a minute");
}

#[test]
fn a_large_scene_loads_in_the_background_while_the_last_one_stays_live() {
    let large = large_scene("background");
    let mut ui = ui_on_mirror_glass();
    ui.dispatch(Command::LoadScene(large.clone()));
    // Nothing has changed yet, and the scene on screen still answers.
    assert_eq!(ui.state.scene.name, "mirror-glass");
    assert_eq!(ui.loading().map(|l| l.source), Some(large.clone()));
    ui.dispatch(Command::PickPixel(320, 240));
    assert!(ui.state.pick.is_some(), "a pixel of the old scene can be picked while the new one loads");
    let mut h = harness(ui);
    h.step();
    assert!(h.state().loading().is_some(), "read before the first frame: the mesh is too small to test with");
    h.get_by_label_contains("loading large.json…");
    wait_for_load(&mut h);
    h.step();
    assert_eq!(h.state().state.scene.name, "large");
    assert_eq!(h.state().state.source, large);
    assert!(h.state().state.pick.is_none(), "the old scene's pick is gone with it");
    assert!(h.query_by_label_contains("loading large.json").is_none(), "the bar still says loading");
}

#[test]
fn the_newest_choice_wins_over_a_load_still_going_on() {
    let large = large_scene("newest");
    // How long the large scene takes to read, so the test can wait until it surely has been.
    let started = Instant::now();
    large.load().expect("the large scene is valid");
    let read_time = started.elapsed();

    let mut ui = ui_on_mirror_glass();
    let asked = Instant::now();
    ui.dispatch(Command::LoadScene(large));
    ui.dispatch(Command::LoadScene(SceneSource::File(scene_path("shadows"))));
    let mut h = harness(ui);
    wait_for_load(&mut h);
    assert_eq!(h.state().state.scene.name, "shadows");
    // The large scene's thread finishes after the choice that replaced it: its scene is
    // thrown away, not shown over the one chosen last.
    while asked.elapsed() < read_time * 3 + Duration::from_millis(500) {
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    assert_eq!(h.state().state.scene.name, "shadows");
}

#[test]
fn cancelling_a_load_keeps_the_scene_on_screen() {
    let mut ui = ui_on_mirror_glass();
    ui.dispatch(Command::LoadScene(large_scene("cancel")));
    let mut h = harness(ui);
    h.step();
    h.get_by_label("Cancel").click();
    h.step();
    assert_eq!(h.state().loading(), None);
    assert_eq!(h.state().state.scene.name, "mirror-glass");
    assert!(h.state().status.as_deref().unwrap_or("").contains("stopped loading"), "{:?}", h.state().status);
}

#[test]
fn a_lesson_step_that_loads_its_scene_replaces_a_load_still_going_on() {
    let mut ui = ui_on_mirror_glass();
    ui.dispatch(Command::LoadScene(large_scene("lesson")));
    let lesson = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lessons/01-ray-casting.md");
    ui.dispatch(Command::OpenLesson(lesson));
    assert_eq!(ui.loading(), None, "the lesson's scene is newer than the load asked for before it");
    let name = ui.state.scene.name.clone();
    assert_ne!(name, "large");
}

#[test]
fn a_small_scene_loads_at_once_with_the_default_wait() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut ui = RayscopeUi::new(SceneSource::File(scene_path("mirror-glass")), &scenes, None);
    ui.dispatch(Command::LoadScene(SceneSource::File(scene_path("shadows"))));
    assert_eq!((ui.state.scene.name.as_str(), ui.loading()), ("shadows", None));
    // A reload while nothing else loads reads the scene on screen.
    ui.dispatch(Command::ReloadScene);
    assert_eq!((ui.state.scene.name.as_str(), ui.loading()), ("shadows", None));
}

#[test]
fn the_window_opens_on_a_scene_as_new_does_when_it_reads_at_once() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let source = SceneSource::File(scene_path("shadows"));
    let opened = RayscopeUi::opening(source.clone(), &scenes, None);
    let made = RayscopeUi::new(source.clone(), &scenes, None);
    assert_eq!(opened.loading(), None);
    assert_eq!(opened.state.source, source);
    assert_eq!(opened.state.scene, made.state.scene);
    assert_eq!(opened.state.settings, made.state.settings);
    // A file that cannot be read: the built-in scene with the error, as `new` gives.
    let missing = SceneSource::File(PathBuf::from("/nonexistent/scene.json"));
    let opened = RayscopeUi::opening(missing.clone(), &scenes, None);
    let made = RayscopeUi::new(missing, &scenes, None);
    assert_eq!(opened.state.source, SceneSource::Builtin);
    assert_eq!(opened.state.scene, made.state.scene);
    assert_eq!(opened.state.error, made.state.error);
    assert!(opened.state.error.as_deref().unwrap_or("").contains("/nonexistent/scene.json"));
}

#[test]
fn a_large_scene_given_at_start_arrives_after_the_window_is_up() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let large = large_scene("startup");
    let ui = RayscopeUi::opening(large.clone(), &scenes, None);
    let mut h = harness(ui);
    wait_for_load(&mut h);
    assert_eq!(h.state().state.source, large);
    assert_eq!(h.state().state.scene.name, "large");
    assert_eq!(h.state().state.error, None);
}
