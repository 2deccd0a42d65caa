//! The debugger: its commands without any UI, and the real egui UI driven by egui_kittest
//! (no GPU, no display).

use super::common::scene_path;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rayscope::app::{AppState, Command, RayscopeUi, SceneSource};
use rayscope::diagram::PlaneChoice;
use rayscope::geometry::RayKind;
use std::collections::HashSet;
use std::path::PathBuf;

fn mirror_glass() -> AppState {
    AppState::new(SceneSource::File(scene_path("mirror-glass")))
}

fn kinds(state: &AppState) -> HashSet<RayKind> {
    state.pick.as_ref().unwrap().tree().rays.iter().map(|r| r.kind).collect()
}

fn temp_scene(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayscope-app-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn picking_a_pixel_shows_its_whole_tree_with_the_primary_ray_selected() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(320, 240));
    let pick = s.pick.as_ref().unwrap();
    assert_eq!(
        rayscope::image::as_stored(pick.tree().color),
        rayscope::render(&s.scene).get(320, 240).unwrap()
    );
    assert_eq!(s.step, pick.tree().events.len());
    assert_eq!(s.selected, Some(0));
    assert!(
        kinds(&s)
            .is_superset(&[RayKind::Primary, RayKind::Shadow, RayKind::Reflected, RayKind::Refracted].into())
    );
}

#[test]
fn stepping_moves_through_the_log_and_selects_the_ray_being_worked_on() {
    let mut s = mirror_glass();
    s.apply(Command::StepForward); // nothing picked: no effect
    assert_eq!(s.step, 0);
    s.apply(Command::PickPixel(320, 240));
    let events = s.pick.as_ref().unwrap().tree().events.clone();
    s.apply(Command::StepForward);
    assert_eq!(s.step, events.len(), "the last step is the end");
    s.apply(Command::StepFirst);
    assert_eq!((s.step, s.selected), (0, None));
    s.apply(Command::StepTo(5));
    assert_eq!(s.selected, Some(events[4].ray()));
    s.apply(Command::StepBack);
    assert_eq!((s.step, s.selected), (4, Some(events[3].ray())));
    s.apply(Command::StepLast);
    assert_eq!(s.step, events.len());
    let caption = s.caption();
    assert!(caption.starts_with("The primary ray returns the pixel colour"), "{caption}");
}

#[test]
fn selecting_a_ray_jumps_the_timeline_to_its_hit() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(320, 240));
    let tree = s.pick.as_ref().unwrap().tree().clone();
    let refracted = tree.rays.iter().find(|r| r.kind == RayKind::Refracted).unwrap().id;
    s.apply(Command::SelectRay(refracted));
    assert_eq!(s.selected, Some(refracted));
    assert!(matches!(tree.events[s.step - 1], rayscope::Event::Hit { ray, .. } if ray == refracted));
    assert!(s.caption().contains(&format!("Ray #{refracted} hits")), "{}", s.caption());
    s.apply(Command::SelectRay(9999));
    assert_eq!(s.selected, Some(refracted), "an unknown ray changes nothing");
}

#[test]
fn playing_advances_at_the_chosen_speed_and_stops_at_the_end() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(320, 240));
    s.apply(Command::StepFirst);
    s.apply(Command::SetPlaySpeed(4.0));
    s.apply(Command::TogglePlay);
    s.apply(Command::Tick(1.0));
    assert_eq!(s.step, 4);
    s.apply(Command::Tick(1000.0));
    assert_eq!(s.step, s.last_step());
    assert!(!s.playing);
}

#[test]
fn live_settings_retrace_the_picked_pixel() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(320, 240));
    let v = s.scene_version;
    s.apply(Command::SetMaxDepth(0));
    assert!(s.scene_version > v);
    assert!(kinds(&s).iter().all(|k| matches!(k, RayKind::Primary | RayKind::Shadow)));
    s.apply(Command::SetLight(0, false));
    assert!(s.scene.lights.is_empty());
    assert!(!kinds(&s).contains(&RayKind::Shadow), "no shadow rays to a light that is off");
    s.apply(Command::SetImageSize(100, 80));
    assert!(s.pick.is_none(), "pixel (320, 240) is outside a 100x80 image");
    assert_eq!((s.step, s.selected, s.playing), (0, None, false), "the steps of a pick that is gone");
    assert_eq!((s.scene.camera.width, s.scene.camera.height), (100, 80));
}

#[test]
fn after_a_retrace_the_step_and_the_selected_ray_still_agree() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(287, 177));
    // At the end: the end of the new tree, whatever its length.
    s.apply(Command::SetMaxDepth(1));
    s.apply(Command::SetMaxDepth(5));
    assert_eq!((s.step, s.selected), (s.last_step(), Some(0)));
    // A tree of the same shape (another structure) keeps a ray chosen by hand.
    s.apply(Command::SelectRay(2));
    let before = (s.step, s.selected);
    assert!(before.0 < s.last_step());
    s.apply(Command::SetAccel(rayscope::accel::AccelKind::Grid));
    assert_eq!((s.step, s.selected), before);
    // Part way in another tree: the same step, with the ray of its event, not the old number.
    let mut s = AppState::new(SceneSource::File(scene_path("shadows")));
    s.apply(Command::PickPixel(320, 300));
    s.apply(Command::SelectRay(1));
    let step = s.step;
    s.apply(Command::SetLight(0, false));
    let events = &s.pick.as_ref().unwrap().tree().events;
    assert!(events.len() > step && step > 0);
    assert_eq!((s.step, s.selected), (step, Some(events[step - 1].ray())));
}

#[test]
fn switching_a_light_off_rebuilds_the_light_buffers_for_the_lights_left() {
    // The bunny scene has two point lights and enough triangles for the wide structure.
    let mut s = AppState::new(SceneSource::File(scene_path("bunny")));
    assert_eq!(s.scene.light_buffers.len(), 2);
    s.apply(Command::SetLight(0, false));
    assert_eq!(s.scene.lights.len(), 1);
    let mut fresh = s.scene.clone();
    fresh.rebuild_acceleration();
    assert_eq!(s.scene.light_buffers, fresh.light_buffers, "one buffer, for the light still on");
    assert!(s.scene.light_buffers[0].is_some());
}

#[test]
fn changing_a_setting_shares_the_scenes_objects_and_structures_instead_of_copying_them() {
    use std::sync::Arc;
    // The bunny: 5000 triangles, the wide structure, a camera buffer and two light buffers,
    // none of which a change of depth, samples or lights needs to copy or rebuild.
    let mut s = AppState::new(SceneSource::File(scene_path("bunny")));
    let shared = |s: &AppState| {
        let (a, b) = (&s.loaded, &s.scene);
        let camera = match (&a.camera_buffer, &b.camera_buffer) {
            (Some(x), Some(y)) => Arc::ptr_eq(x, y),
            _ => false,
        };
        (Arc::ptr_eq(&a.objects, &b.objects), Arc::ptr_eq(&a.acceleration, &b.acceleration), camera)
    };
    assert_eq!(shared(&s), (true, true, true), "the scene on screen is the loaded one");
    s.apply(Command::SetMaxDepth(2));
    s.apply(Command::SetSamples(4));
    s.apply(Command::SetLight(0, false));
    assert_eq!(shared(&s), (true, true, true));
    let light = |sc: &rayscope::Scene, i: usize| sc.light_buffers[i].clone().expect("a point light's buffer");
    assert!(Arc::ptr_eq(&light(&s.scene, 0), &light(&s.loaded, 1)), "light 1's buffer, not rebuilt");
    // Another structure is built anew; the objects are still the loaded ones.
    s.apply(Command::SetAccel(rayscope::accel::AccelKind::Grid));
    assert!(shared(&s).0);
    assert!(!Arc::ptr_eq(&s.loaded.acceleration, &s.scene.acceleration));
    // A new shape of image needs a new camera buffer, and only that.
    s.apply(Command::SetAccel(rayscope::accel::AccelKind::Auto));
    s.apply(Command::SetImageSize(300, 300));
    assert_eq!(shared(&s), (true, true, false));
    // A copy that changes its objects (a study's scaled scene) leaves the original as it was.
    let before = s.loaded.clone();
    let scaled = rayscope::study::stability::scaled(&s.loaded, 2.0);
    assert!(!Arc::ptr_eq(&scaled.objects, &s.loaded.objects));
    assert_eq!(s.loaded, before);
}

#[test]
fn a_broken_scene_shows_its_error_and_keeps_the_last_good_scene() {
    let mut s = mirror_glass();
    s.apply(Command::PickPixel(320, 240));
    let before = s.scene.clone();
    let bad = temp_scene(
        "broken",
        "{ \"objects\": [ { \"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": -1 } ] }",
    );
    s.apply(Command::LoadScene(SceneSource::File(bad.clone())));
    let error = s.error.clone().expect("an error is shown");
    assert!(error.contains("line 1") && error.contains("objects[0].radius: must be > 0, got -1"), "{error}");
    assert_eq!(s.scene, before);
    assert!(s.pick.is_some());
    assert_eq!(s.source, SceneSource::File(scene_path("mirror-glass")));
}

#[test]
fn reloading_a_changed_file_picks_up_the_change() {
    let path = temp_scene(
        "reload",
        r#"{ "name": "one", "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
    );
    let mut s = AppState::new(SceneSource::File(path.clone()));
    assert_eq!(s.scene.name, "one");
    std::fs::write(&path, r#"{ "name": "two", "objects": [] }"#).unwrap();
    s.apply(Command::ReloadScene);
    assert_eq!(s.scene.name, "two");
    std::fs::write(&path, r#"{ "name": "three", "objects": [ "#).unwrap();
    s.apply(Command::ReloadScene);
    assert_eq!(s.scene.name, "two", "a broken save keeps the last good scene");
    assert!(s.error.as_deref().unwrap().contains("the file ends"));
}

/// A save of the file changes the settings the user left alone and keeps those the user
/// changed in the app: here the file's depth and size follow the file until the user sets a
/// depth, which then stays.
#[test]
fn a_reload_follows_the_file_in_the_settings_the_user_left_alone() {
    let scene = |depth: u32, width: u32| {
        format!(
            r#"{{ "camera": {{ "position": [0, 0, 5], "look_at": [0, 0, 0], "width": {width}, "height": 40 }},
  "settings": {{ "max_depth": {depth}, "samples_per_pixel": 1 }},
  "objects": [ {{ "type": "sphere", "center": [0, 0, 0], "radius": 1 }} ] }}"#
        )
    };
    let path = temp_scene("reload-settings", &scene(4, 64));
    let mut s = AppState::new(SceneSource::File(path.clone()));
    assert_eq!((s.settings.max_depth, s.settings.width), (4, 64));
    std::fs::write(&path, scene(2, 80)).unwrap();
    s.apply(Command::ReloadScene);
    assert_eq!(
        (s.settings.max_depth, s.settings.width, s.settings.height),
        (2, 80, 40),
        "both follow the file"
    );
    assert_eq!((s.scene.settings.max_depth, s.scene.camera.width), (2, 80), "and so does the scene traced");
    s.apply(Command::SetMaxDepth(6));
    std::fs::write(&path, scene(3, 96)).unwrap();
    s.apply(Command::ReloadScene);
    assert_eq!(s.settings.max_depth, 6, "the depth the user set stays");
    assert_eq!(s.scene.settings.max_depth, 6);
    assert_eq!(s.settings.width, 96, "the size the user left alone follows the file");
}

// ---- The real UI, driven with egui_kittest ----

fn harness() -> Harness<'static, RayscopeUi> {
    harness_of_size(egui::vec2(1400.0, 860.0))
}

/// The debugger on mirror-glass in a window of `size` points.
pub(super) fn harness_of_size(size: egui::Vec2) -> Harness<'static, RayscopeUi> {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let ui = RayscopeUi::new(SceneSource::File(scene_path("mirror-glass")), &scenes, None);
    Harness::builder()
        .with_max_steps(16)
        .with_size(size)
        .build_ui_state(|ui, s: &mut RayscopeUi| s.ui(ui), ui)
}

/// Lets the background render finish, so that nothing changes between frames.
fn wait_for_render(h: &mut Harness<'static, RayscopeUi>) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    while !h.state().render_complete() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
    h.run();
}

/// A press and release of the primary button at `at`, as a user clicks.
pub(super) fn click(h: &mut Harness<'static, RayscopeUi>, at: egui::Pos2) {
    h.event(egui::Event::PointerMoved(at));
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        });
        h.step();
    }
    h.run();
}

/// Clicks the centre of the render, as a user would.
fn click_render_centre(h: &mut Harness<'static, RayscopeUi>) {
    wait_for_render(h);
    let centre = h.get_by_label("Render").rect().center();
    click(h, centre);
}

#[test]
fn the_render_stays_where_it_is_when_a_pixel_and_a_ray_are_picked() {
    let mut h = harness();
    wait_for_render(&mut h);
    let before = h.get_by_label("Render").rect();
    // A glass pixel: a deep tree with long titles.
    let at = before.min + (before.max - before.min) * egui::vec2(287.0 / 640.0, 177.0 / 480.0);
    click(&mut h, at);
    assert!(h.state().state.pick.is_some());
    assert_eq!(h.get_by_label("Render").rect(), before, "the tree panel widened");
    let deepest =
        h.state().state.pick.as_ref().unwrap().tree().rays.iter().max_by_key(|r| r.depth).unwrap().id;
    h.state_mut().dispatch(Command::SelectRay(deepest));
    h.run();
    assert_eq!(h.get_by_label("Render").rect(), before, "the details widened the panel");
}

#[test]
fn clicking_the_render_shows_a_tree_with_every_ray_kind() {
    let mut h = harness();
    h.run();
    assert!(h.query_all_by_label_contains("Click a pixel of the render").count() >= 1);
    click_render_centre(&mut h);
    let pick = h.state().state.pick.as_ref().expect("the click traced a pixel");
    assert_eq!(pick.pixel, (320, 240));
    for kind in ["primary", "shadow", "reflected", "refracted"] {
        assert!(
            h.query_all_by_label_contains(&format!(" {kind} ")).count() > 0,
            "no {kind} node in the tree panel"
        );
    }
}

#[test]
fn next_advances_the_step_and_changes_the_caption() {
    let mut h = harness();
    h.run();
    click_render_centre(&mut h);
    h.get_by_label("First").click();
    h.run();
    assert_eq!(h.state().state.step, 0);
    h.get_by_label_contains("Step 0/");
    h.get_by_label("Next").click();
    h.run();
    assert_eq!(h.state().state.step, 1);
    h.get_by_label_contains("Step 1/");
    h.get_by_label_contains("Primary ray #0 leaves the eye through pixel (320, 240)");
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().state.step, 2, "→ steps too");
    // Two presses that arrive in one frame (a clicker's quick double step) are two steps.
    for _ in 0..2 {
        for pressed in [true, false] {
            h.input_mut().events.push(egui::Event::Key {
                key: egui::Key::ArrowRight,
                physical_key: None,
                pressed,
                repeat: false,
                modifiers: egui::Modifiers::NONE,
            });
        }
    }
    h.step();
    assert_eq!(h.state().state.step, 4, "two presses in one frame");
}

#[test]
fn selecting_a_node_shows_its_t() {
    let mut h = harness();
    h.run();
    click_render_centre(&mut h);
    let tree = h.state().state.pick.as_ref().unwrap().tree().clone();
    let refracted = tree.rays.iter().find(|r| r.kind == RayKind::Refracted).unwrap();
    let t = refracted.hit.as_ref().unwrap().t;
    let title = rayscope::app::ray_title(&h.state().state.scene, refracted);
    // The tree node is the first widget with this title (the details panel may repeat it).
    h.get_all_by_label(&title).next().expect("the refracted ray's node").click();
    h.run();
    assert_eq!(h.state().state.selected, Some(refracted.id));
    assert!(h.query_all_by_label(&format!("{t:.5}")).count() >= 1, "the details show t = {t:.5}");
}

#[test]
fn switching_the_plane_redraws_the_diagram() {
    let mut h = harness();
    h.run();
    click_render_centre(&mut h);
    let before = h.state().diagram_draws();
    assert!(before >= 1);
    h.get_by_label("horizontal").click();
    h.run();
    assert_eq!(h.state().state.plane, PlaneChoice::Horizontal);
    assert!(h.state().diagram_draws() > before);
}

#[test]
fn loading_a_broken_scene_in_the_ui_shows_the_error_and_keeps_the_scene() {
    let mut h = harness();
    h.run();
    let bad = temp_scene("ui-broken", "{ \"camera\": { \"fov\": 500 } }");
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "file").focus();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "file").type_text(bad.to_str().unwrap());
    h.run();
    h.get_by_label("Open").click();
    h.run();
    h.get_by_label_contains("camera.fov: must be more than 0 and less than 180 degrees, got 500");
    assert_eq!(h.state().state.scene.name, "mirror-glass");
}

#[test]
fn the_export_menu_stays_open_to_type_its_folder() {
    let mut h = harness();
    h.run();
    h.get_by_label("Export").click();
    h.run();
    // A real click into the field, as a user makes: it must not close the menu.
    let field = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "folder").rect().center();
    click(&mut h, field);
    assert!(h.query_by_label("Save render (PNG)").is_some(), "the menu closed on a click into its field");
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "folder").type_text("/out");
    h.run();
    assert_eq!(h.state().export_dir, "./out");
    assert!(h.query_by_label("Save render (PNG)").is_some());
}

#[test]
fn saving_the_render_writes_the_scene_as_it_is_now() {
    let dir = std::env::temp_dir().join(format!("rayscope-app-{}-export-render", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let saved = dir.join("mirror-glass-render.png");
    let mut h = harness();
    h.run();
    wait_for_render(&mut h);
    h.state_mut().export_dir = dir.to_str().unwrap().to_owned();
    let save = |h: &mut Harness<'static, RayscopeUi>| {
        let _ = std::fs::remove_file(&saved);
        h.get_by_label("Export").click();
        h.run();
        h.get_by_label("Save render (PNG)").click();
        h.run();
        let png = tiny_skia::Pixmap::load_png(&saved).expect("the render was saved");
        let expected = rayscope::render(&h.state().state.scene).to_pixmap().unwrap();
        assert_eq!(png.data(), expected.data(), "the PNG is not the scene's render");
    };
    // The finished render on screen is what is saved.
    save(&mut h);
    // Straight after a change, before the new render is whole: the scene as changed, not
    // the image still on screen.
    h.state_mut().dispatch(Command::SetMaxDepth(1));
    assert!(!h.state().render_complete());
    save(&mut h);
    // An export folder not made yet is made, as `lesson --export` makes its own.
    let deeper = dir.join("new").join("deeper");
    h.state_mut().export_dir = deeper.to_str().unwrap().to_owned();
    h.get_by_label("Export").click();
    h.run();
    h.get_by_label("Save render (PNG)").click();
    h.run();
    assert!(deeper.join("mirror-glass-render.png").is_file(), "{:?}", h.state().status);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A saved diagram step is drawn as the diagram on screen is: its plane, framing, legend,
/// structure and selected ray (at the diagram's own size).
#[test]
fn a_saved_diagram_step_is_drawn_as_on_screen() {
    let dir = std::env::temp_dir().join(format!("rayscope-app-{}-export-diagram", std::process::id()));
    let mut h = harness();
    h.run();
    h.state_mut().export_dir = dir.to_str().unwrap().to_owned();
    h.state_mut().dispatch(Command::PickPixel(300, 200));
    h.state_mut().dispatch(Command::StepTo(3));
    let s = &mut h.state_mut().state;
    s.framing = rayscope::diagram::Framing::Tree;
    s.legend = rayscope::diagram::LegendMode::Full;
    s.show_structure = true;
    s.plane = rayscope::diagram::PlaneChoice::Horizontal;
    h.get_by_label("Export").click();
    h.run();
    h.get_by_label("Save diagram step (PNG)").click();
    h.run();
    let s = &h.state().state;
    let pick = s.pick.as_ref().unwrap();
    let saved = dir.join(format!("{}-300-200-003.png", s.scene.name));
    let png = tiny_skia::Pixmap::load_png(&saved).unwrap_or_else(|e| panic!("{e}: {:?}", h.state().status));
    let options = rayscope::diagram::DiagramOptions {
        plane: rayscope::diagram::PlaneChoice::Horizontal,
        step: 3,
        selected: s.selected,
        framing: rayscope::diagram::Framing::Tree,
        legend: rayscope::diagram::LegendMode::Full,
        structure: true,
        ..Default::default()
    };
    let expected = rayscope::diagram::draw(&s.scene, pick.tree(), &options).unwrap();
    assert_eq!(png.data(), expected.data(), "the saved step is not the diagram as set on screen");
    let plain = rayscope::diagram::draw(
        &s.scene,
        pick.tree(),
        &rayscope::diagram::DiagramOptions { step: 3, ..Default::default() },
    )
    .unwrap();
    assert_ne!(png.data(), plain.data(), "the settings change the drawing");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_bar_forgets_notes_and_a_typed_path_that_were_about_another_scene() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut ui = RayscopeUi::new(SceneSource::File(scene_path("mirror-glass")), &scenes, None);
    ui.open_path = "/tmp/watched.json".into();
    ui.status = Some("reloaded watched.json".into());
    ui.dispatch(Command::LoadScene(SceneSource::File(scene_path("shadows"))));
    assert_eq!((ui.open_path.as_str(), ui.status.as_deref()), ("", None));
    // A path typed and opened stays in its field.
    let typed = scene_path("soft-shadows");
    ui.open_path = typed.to_str().unwrap().to_owned();
    ui.dispatch(Command::LoadScene(SceneSource::File(typed.clone())));
    assert_eq!(ui.open_path, typed.to_str().unwrap());
    // A lesson's step that shows another scene clears it too.
    let lesson = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lessons").join("03-shadows.md");
    ui.dispatch(Command::OpenLesson(lesson));
    assert_ne!(ui.state.source, SceneSource::File(typed.clone()), "the lesson shows its own scene");
    assert_eq!(ui.open_path, "");
    ui.dispatch(Command::CloseLesson);
    ui.open_path = typed.to_str().unwrap().to_owned();
    ui.dispatch(Command::LoadScene(SceneSource::File(typed.clone())));
    // Export's request for a pixel goes once one is picked; other notes stay.
    ui.status = Some("pick a pixel first".into());
    ui.dispatch(Command::PickPixel(10, 10));
    assert_eq!(ui.status, None);
    ui.status = Some("wrote render.png".into());
    ui.dispatch(Command::PickPixel(11, 10));
    assert_eq!(ui.status.as_deref(), Some("wrote render.png"));
}

#[test]
fn in_a_small_window_a_lesson_leaves_room_for_the_render_and_the_diagram() {
    // 800x600, a laptop's or an old projector's: the tree, the render, the diagram the
    // narration talks about and the lesson panel all show, side by side, none over another.
    let mut h = harness_of_size(egui::vec2(800.0, 600.0));
    h.state_mut().dispatch(Command::OpenLesson(lesson_path("05-refraction.md")));
    h.run();
    wait_for_render(&mut h);
    let render = h.get_by_label("Render").rect();
    let diagram = h.get_by_label("Cross-section diagram").rect();
    let close = h.get_by_label("Close lesson").rect();
    let next = h.get_by_label("Next >").rect();
    let rects = format!("render {render:?}, diagram {diagram:?}, close {close:?}, next {next:?}");
    assert!(render.width() >= 150.0 && diagram.width() >= 250.0, "{rects}");
    assert!(diagram.height() >= 150.0, "{rects}");
    // The lesson panel's buttons are right of the diagram and inside the window.
    assert!(next.left() >= diagram.right() && close.left() >= diagram.right(), "{rects}");
    assert!(next.right() <= 800.0 && close.right() <= 800.0, "{rects}");
    assert!(render.right() <= 800.0 && !render.intersects(diagram), "{rects}");
}

#[test]
fn in_a_small_window_the_study_panel_fits_beside_the_render() {
    let mut h = harness_of_size(egui::vec2(800.0, 600.0));
    h.state_mut().dispatch(Command::Study(rayscope::app::study::StudyCommand::Show(true)));
    h.run();
    wait_for_render(&mut h);
    let render = h.get_by_label("Render").rect();
    let run = h.get_by_label("Run study").rect();
    let vary = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "vary").rect();
    let rects = format!("render {render:?}, run {run:?}, vary {vary:?}");
    assert!(render.width() >= 150.0, "{rects}");
    assert!(run.left() >= render.right() && vary.left() >= render.right(), "{rects}");
    assert!(run.right() <= 800.0 && vary.right() <= 800.0, "{rects}");
}

#[test]
fn an_answer_revealed_below_long_narration_is_scrolled_into_view() {
    let dir = std::env::temp_dir().join(format!("rayscope-app-{}-answer", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let lesson = dir.join("01-long.md");
    let paragraphs = (1..=30).map(|i| format!("Paragraph {i} of a long explanation.")).collect::<Vec<_>>();
    let scene = scene_path("mirror-glass");
    std::fs::write(
        &lesson,
        format!(
            "---\ntitle: Long\nscene: {}\n---\n\n## Only\npixel: 320, 240\n\n{}\n\n? Where does it go?\n! Towards the normal.\n",
            scene.display(),
            paragraphs.join("\n\n")
        ),
    )
    .unwrap();
    let mut h = harness_of_size(egui::vec2(1024.0, 600.0));
    h.state_mut().dispatch(Command::OpenLesson(lesson));
    h.state_mut().dispatch(Command::SetPresenting(true));
    h.run();
    assert!(h.state().state.lesson.as_ref().unwrap().error.is_none());
    h.state_mut().dispatch(Command::ToggleAnswer);
    h.run();
    let answer = h.get_by_label_contains("Towards the normal").rect();
    assert!(answer.top() >= 0.0 && answer.bottom() <= 600.0, "the answer is off screen at {answer:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn while_a_prediction_waits_the_tree_does_not_give_the_answer_away() {
    // The refraction lesson's first step asks where ray 3 will go.
    let mut h = harness();
    h.state_mut().dispatch(Command::OpenLesson(lesson_path("05-refraction.md")));
    h.run();
    let ray = h.state().state.prediction.as_ref().expect("a predict step").ray;
    let hidden = format!("#{ray} refracted t=");
    assert!(h.query_by_label_contains(&hidden).is_none(), "the tree shows where ray {ray} goes");
    assert!(h.query_by_label_contains("#9 ").is_none(), "a ray still to come is listed");
    // What the log has already shown stays: the primary ray's hit and the shadow ray.
    h.get_by_label_contains("#0 primary t=");
    assert!(h.get_all_by_label_contains("#1 shadow reaches").next().is_some());
    // Once guessed, the whole tree is back.
    h.state_mut().dispatch(Command::Guess([0.0, 0.0]));
    h.run();
    assert!(h.get_all_by_label_contains(&hidden).next().is_some());
    assert!(h.get_all_by_label_contains("#9 ").next().is_some());
}

#[test]
fn a_scene_file_changed_on_disk_is_reloaded_by_the_running_ui() {
    let path = temp_scene(
        "watch",
        r#"{ "name": "before", "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ] }"#,
    );
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let ui = RayscopeUi::new(SceneSource::File(path.clone()), &scenes, None);
    let mut h = Harness::builder()
        .with_max_steps(16)
        .with_size(egui::vec2(1200.0, 800.0))
        .build_ui_state(|ui, s: &mut RayscopeUi| s.ui(ui), ui);
    h.run();
    assert_eq!(h.state().state.scene.name, "before");
    std::fs::write(&path, r#"{ "name": "after", "objects": [] }"#).unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
    while h.state().state.scene.name != "after" && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    assert_eq!(h.state().state.scene.name, "after", "the edit on disk was not picked up");
    assert!(h.state().status.as_deref().unwrap_or("").contains("reloaded"));
}

#[test]
fn a_mesh_file_changed_on_disk_reloads_its_scene() {
    let scene = temp_scene(
        "watch-mesh",
        r#"{ "name": "meshed", "objects": [ { "type": "mesh", "name": "m", "file": "m.obj" } ] }"#,
    );
    let obj = scene.with_file_name("m.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let ui = RayscopeUi::new(SceneSource::File(scene), &scenes, None);
    let mut h = Harness::builder()
        .with_max_steps(16)
        .with_size(egui::vec2(1200.0, 800.0))
        .build_ui_state(|ui, s: &mut RayscopeUi| s.ui(ui), ui);
    h.run();
    assert_eq!(h.state().state.scene.objects.len(), 1);
    // The mesh gains a triangle; the scene file itself is untouched.
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n").unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
    while h.state().state.scene.objects.len() != 2 && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    assert_eq!(h.state().state.scene.objects.len(), 2, "the edit of the mesh was not picked up");
    assert!(h.state().status.as_deref().unwrap_or("").contains("reloaded"));
}

#[test]
fn a_sample_of_a_sampled_pixel_can_be_chosen_and_stepped_through() {
    let mut s = AppState::new(SceneSource::File(scene_path("soft-shadows")));
    s.apply(Command::SetImageSize(96, 72));
    s.apply(Command::PickPixel(30, 50));
    let pick = s.pick.as_ref().unwrap();
    assert_eq!(pick.trace.samples.len(), 16);
    assert_eq!(rayscope::image::as_stored(pick.trace.color), rayscope::render(&s.scene).get(30, 50).unwrap());
    s.apply(Command::SelectSample(5));
    let pick = s.pick.as_ref().unwrap();
    assert_eq!(pick.tree().sample.camera.index, 5);
    assert_eq!(s.step, pick.tree().events.len());
    s.apply(Command::StepFirst);
    s.apply(Command::StepForward);
    assert!(s.caption().starts_with("Primary ray #0 leaves the eye"), "{}", s.caption());
    s.apply(Command::SelectSample(99));
    assert_eq!(s.pick.as_ref().unwrap().sample, 5, "an unknown sample changes nothing");
}

#[test]
fn the_sample_slider_in_the_ui_moves_to_another_sample() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut ui = RayscopeUi::new(SceneSource::File(scene_path("soft-shadows")), &scenes, None);
    ui.dispatch(Command::SetImageSize(96, 72));
    ui.dispatch(Command::PickPixel(30, 50));
    let mut h = Harness::builder()
        .with_max_steps(16)
        .with_size(egui::vec2(1400.0, 860.0))
        .build_ui_state(|ui, s: &mut RayscopeUi| s.ui(ui), ui);
    h.run();
    h.get_by_label_contains("the average of 16 stratified samples");
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "sample").focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().state.pick.as_ref().unwrap().sample, 1);
}

// ---- Lessons in the debugger ----

fn lesson_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lessons").join(name)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The state shows step `i` of `lesson` as the lesson module resolves it on its own.
fn assert_shows(s: &AppState, lesson: &rayscope::lesson::Lesson, i: usize) {
    let expected = lesson.resolve_step(i, &root()).unwrap();
    let session = s.lesson.as_ref().expect("a lesson is open");
    assert_eq!(session.index, i);
    assert_eq!(session.resolved.as_ref().unwrap().narration, expected.narration);
    let pick = s.pick.as_ref().unwrap();
    assert_eq!(pick.pixel, expected.pixel);
    assert_eq!(pick.trace, expected.trace);
    assert_eq!(s.step, expected.step, "step {i}");
    assert_eq!(s.plane, expected.plane);
    if let Some(h) = expected.highlight {
        assert_eq!(s.selected, Some(h), "step {i}: the highlighted ray is selected");
    }
}

#[test]
fn a_lesson_opens_moves_and_closes_through_commands() {
    let path = lesson_path("05-refraction.md");
    let lesson = rayscope::lesson::Lesson::from_file(&path).unwrap();
    let mut s = AppState::new(SceneSource::Builtin);
    s.apply(Command::OpenLesson(path));
    assert_shows(&s, &lesson, 0);
    s.apply(Command::LessonPrevious);
    assert_shows(&s, &lesson, 0);
    for i in 1..lesson.len() {
        s.apply(Command::LessonNext);
        assert_shows(&s, &lesson, i);
    }
    s.apply(Command::LessonNext);
    assert_shows(&s, &lesson, lesson.len() - 1);
    s.apply(Command::LessonGoTo(1));
    assert_shows(&s, &lesson, 1);
    // The answer is hidden on each new step.
    s.apply(Command::ToggleAnswer);
    assert!(s.lesson.as_ref().unwrap().answer_shown);
    s.apply(Command::LessonNext);
    assert!(!s.lesson.as_ref().unwrap().answer_shown);
    s.apply(Command::CloseLesson);
    assert!(s.lesson.is_none());
    assert!(s.pick.is_some(), "closing a lesson keeps the pixel on screen");
}

#[test]
fn closing_a_lesson_keeps_its_scene_as_the_file_has_it() {
    // The recursion-depth lesson starts at max_depth 0 on mirror-glass.
    let file = rayscope::Scene::from_json_file(scene_path("mirror-glass")).unwrap();
    let mut s = AppState::new(SceneSource::Builtin);
    s.apply(Command::OpenLesson(lesson_path("07-recursion-depth.md")));
    assert_eq!(s.settings.max_depth, 0);
    assert_ne!(file.settings.max_depth, 0);
    let pixel = s.pick.as_ref().unwrap().pixel;
    s.apply(Command::CloseLesson);
    assert_eq!(s.source, SceneSource::File(scene_path("mirror-glass")));
    assert_eq!(s.settings.max_depth, file.settings.max_depth, "the lesson's depth stayed after Close");
    assert_eq!(s.scene.settings.max_depth, file.settings.max_depth);
    // The same pixel, traced again at the file's depth.
    let pick = s.pick.as_ref().unwrap();
    assert_eq!(pick.pixel, pixel);
    assert_eq!(pick.trace, rayscope::trace_pixel(&file, pixel.0, pixel.1).unwrap());
    // The scene's own samples and sampler, too (the acceleration lesson sets spp 1 and a width).
    let rtiow = rayscope::Scene::from_json_file(scene_path("rtiow-final")).unwrap();
    s.apply(Command::OpenLesson(lesson_path("15-acceleration.md")));
    assert_eq!((s.settings.samples_per_pixel, s.settings.width), (1, 320));
    s.apply(Command::CloseLesson);
    assert_eq!(
        (s.settings.samples_per_pixel, s.settings.width, s.settings.height),
        (rtiow.settings.samples_per_pixel, rtiow.camera.width, rtiow.camera.height)
    );
}

#[test]
fn the_toolbar_sets_samples_and_the_sampler() {
    let mut h = harness();
    h.run();
    assert_eq!(h.state().state.settings.sampler, None);
    h.get_by_label("sampler").click();
    h.run();
    h.get_by_label("sobol").click();
    h.run();
    assert_eq!(h.state().state.settings.sampler, Some(rayscope::sampling::Sampler::Sobol));
    assert_eq!(h.state().state.scene.settings.sampler(), rayscope::sampling::Sampler::Sobol);
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "samples").set_value_accesskit(16.0);
    h.run();
    assert_eq!(h.state().state.scene.settings.samples_per_pixel, 16);
}

#[test]
fn steps_on_the_same_scene_do_not_restart_the_render() {
    let mut s = AppState::new(SceneSource::Builtin);
    s.apply(Command::OpenLesson(lesson_path("05-refraction.md")));
    let version = s.scene_version;
    s.apply(Command::LessonNext);
    assert_eq!(s.scene_version, version, "same scene, same settings: the render is kept");
    // The recursion-depth lesson changes max_depth between steps: a new render.
    s.apply(Command::OpenLesson(lesson_path("07-recursion-depth.md")));
    let depth = s.settings.max_depth;
    let version = s.scene_version;
    s.apply(Command::LessonNext);
    assert_ne!(s.settings.max_depth, depth);
    assert_ne!(s.scene_version, version);
}

#[test]
fn a_broken_lesson_says_where_and_changes_nothing() {
    let path = temp_scene("broken-lesson", "---\ntitle: T\n---\n");
    let mut s = mirror_glass();
    s.apply(Command::OpenLesson(path));
    assert!(s.lesson.is_none());
    assert!(
        s.error.as_deref().unwrap().contains("scene.json:1: the front matter has no `scene`"),
        "{:?}",
        s.error
    );
}

#[test]
fn presenter_mode_blanks_only_while_presenting_and_esc_leaves_it() {
    let scenes = root().join("scenes");
    let mut ui = RayscopeUi::new(SceneSource::Builtin, &scenes, None);
    use egui::Key;
    // Without a lesson the arrows step through the log.
    assert_eq!(ui.key_command(Key::ArrowRight), Some(Command::StepForward));
    ui.dispatch(Command::OpenLesson(lesson_path("05-refraction.md")));
    for key in [Key::PageDown, Key::ArrowRight, Key::ArrowDown, Key::Space] {
        assert_eq!(ui.key_command(key), Some(Command::LessonNext), "{key:?}");
    }
    for key in [Key::PageUp, Key::ArrowLeft, Key::ArrowUp] {
        assert_eq!(ui.key_command(key), Some(Command::LessonPrevious), "{key:?}");
    }
    assert_eq!(ui.key_command(Key::B), None, "B blanks only in presenter mode");
    assert_eq!(ui.key_command(Key::F5), Some(Command::SetPresenting(true)));
    ui.dispatch(Command::SetPresenting(true));
    assert_eq!(ui.key_command(Key::B), Some(Command::ToggleBlank));
    ui.dispatch(Command::ToggleBlank);
    assert!(ui.state.blank);
    assert_eq!(ui.key_command(Key::Escape), Some(Command::SetPresenting(false)));
    ui.dispatch(Command::SetPresenting(false));
    assert!(!ui.state.presenting && !ui.state.blank, "leaving presenter mode unblanks");
    ui.dispatch(Command::ToggleBlank);
    assert!(!ui.state.blank);
}

#[test]
fn a_guess_is_scored_against_the_true_ray_and_the_ray_is_revealed() {
    let src = "---\ntitle: P\nscene: lecture-2d\n---\n\n## Guess\npixel: 320, 200\nshow: ray 2 spawn\npredict: ray 3\n\nWhere?\n";
    // A lesson folder of its own, beside a copy of the scene it names.
    let dir = std::env::temp_dir().join(format!("rayscope-predict-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("lessons")).unwrap();
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::copy(scene_path("lecture-2d"), dir.join("scenes/lecture-2d.json")).unwrap();
    let path = dir.join("lessons/01-predict.md");
    std::fs::write(&path, src).unwrap();
    let mut s = AppState::new(SceneSource::Builtin);
    s.apply(Command::OpenLesson(path));
    assert_eq!(s.lesson.as_ref().unwrap().error, None);
    let p = s.prediction.clone().expect("a predict step");
    assert_eq!(p.ray, 3);
    assert!(s.step < p.reveal);
    let pick = s.pick.as_ref().unwrap();
    let ray = pick.tree().rays[3].clone();
    let plane = rayscope::diagram::CrossSection::choose(&s.scene, pick.tree(), s.plane);
    let start = plane.project(ray.origin);
    let along = glam::DVec2::new(ray.direction.dot(plane.u), ray.direction.dot(plane.v)).normalize();
    // A guess one unit to the side of a point two units along: atan(1/2) off, one unit away.
    let guess = start + along * 2.0 + along.perp();
    s.apply(Command::Guess(guess.to_array()));
    let (_, score) = s.prediction.as_ref().unwrap().guess.unwrap();
    assert!((score.angle_degrees - 0.5f64.atan().to_degrees()).abs() < 1e-6, "{score:?}");
    assert!((score.distance - 1.0).abs() < 1e-9, "{score:?}");
    assert_eq!(s.step, p.reveal, "the true ray is drawn");
    assert_eq!(s.selected, Some(3));
    // A second guess changes nothing.
    s.apply(Command::Guess([0.0, 0.0]));
    assert_eq!(s.prediction.as_ref().unwrap().guess.unwrap().1, score);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn beside_a_lesson_the_diagram_is_at_least_as_wide_as_the_render() {
    let mut h = harness();
    h.run();
    let width = |h: &Harness<'static, RayscopeUi>, label: &str| h.get_by_label(label).rect().width();
    h.get_by_label("Lessons").click();
    h.run();
    h.get_by_label("Refraction — Snell's law and total internal reflection").click();
    h.run();
    let (render, diagram) = (width(&h, "Render"), width(&h, "Cross-section diagram"));
    assert!(diagram >= render, "diagram {diagram} wide, render {render}, at 1400x860 beside the lesson");
}

#[test]
fn in_the_ui_next_three_times_changes_narration_step_and_diagram() {
    let mut h = harness();
    h.run();
    h.get_by_label("Lessons").click();
    h.run();
    h.get_by_label("Refraction — Snell's law and total internal reflection").click();
    h.run();
    let path = lesson_path("05-refraction.md");
    let lesson = rayscope::lesson::Lesson::from_file(&path).unwrap();
    assert_shows(&h.state().state, &lesson, 0);
    let n = lesson.len();
    h.get_by_label_contains(&format!("step 1 of {n}"));
    // The first step is a predict step: a click in the diagram is the guess, and the true
    // ray is drawn.
    let p = h.state().state.prediction.clone().expect("step 1 predicts a ray");
    let at = h.get_by_label("Cross-section diagram").rect().center();
    click(&mut h, at);
    let state = &h.state().state;
    assert!(state.prediction.as_ref().unwrap().guess.is_some(), "the click was not taken as a guess");
    assert_eq!(state.step, p.reveal);
    assert!(h.query_all_by_label_contains(&format!("Ray {}: ", p.ray)).count() > 0, "the score is not shown");
    let mut narrations =
        vec![h.state().state.lesson.as_ref().unwrap().resolved.as_ref().unwrap().narration.clone()];
    let mut draws = h.state().diagram_draws();
    for i in 1..=3 {
        if i == 2 {
            // What a presenter's clicker sends.
            h.key_press(egui::Key::PageDown);
        } else {
            h.get_by_label("Next >").click();
        }
        h.run();
        assert_shows(&h.state().state, &lesson, i);
        h.get_by_label_contains(&format!("step {} of {n}", i + 1));
        let step = lesson.resolve_step(i, &root()).unwrap();
        // The narration on screen is the step's, its first words found as a label.
        let words: String = step.narration.chars().take(30).collect();
        assert!(h.query_all_by_label_contains(&words).count() > 0, "step {i}: `{words}` is not shown");
        let narration = h.state().state.lesson.as_ref().unwrap().resolved.as_ref().unwrap().narration.clone();
        assert!(!narrations.contains(&narration), "step {i} shows an earlier narration");
        narrations.push(narration);
        let now = h.state().diagram_draws();
        assert!(now > draws, "step {i}: the diagram was not redrawn");
        draws = now;
        if let Some(id) = step.highlight {
            assert_eq!(h.state().state.selected, Some(id));
        }
    }
    // Presenter mode from the panel, and back with Esc.
    h.get_by_label("Present").click();
    h.run();
    assert!(h.state().state.presenting);
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(!h.state().state.presenting);
}

#[test]
fn the_heatmap_replaces_the_render_and_a_click_on_it_traces_the_pixel() {
    let mut h = harness();
    wait_for_render(&mut h);
    h.get_by_label("heatmap").click();
    h.run();
    assert!(h.state().state.show_heatmap);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !h.state().heatmap_ready() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    assert!(h.state().heatmap_ready(), "the heatmap was not computed");
    h.run();
    assert!(h.query_all_by_label_contains("Heatmap: box + primitive tests per pixel").count() > 0);
    click_render_centre(&mut h);
    assert_eq!(h.state().state.pick.as_ref().map(|p| p.pixel), Some((320, 240)));
    // Over the heatmap the read-out gives the pixel's tests, as the heatmap counts them.
    let centre = h.get_by_label("Render").rect().center();
    h.event(egui::Event::PointerMoved(centre));
    h.run();
    let costs = rayscope::heatmap::CostMap::of(&h.state().state.scene);
    let cost = costs.get(320, 240).unwrap();
    let words = format!(
        "pixel (320, 240): {} tests ({} boxes, {} primitives)",
        cost.tests(),
        cost.boxes_tested,
        cost.primitives_tested
    );
    assert!(h.query_all_by_label_contains(&words).count() > 0, "no read-out `{words}`");
}

#[test]
fn the_tree_panel_says_what_rayscope_decided_and_why() {
    let mut h = harness();
    wait_for_render(&mut h);
    h.get_by_label("What rayscope decided").click();
    h.run();
    h.get_by_label_contains("structure: none");
    h.get_by_label_contains("under 12, so testing each one costs less");
    h.get_by_label_contains("path: Whitted");
    h.get_by_label_contains("methods: robust");
}

#[test]
fn with_a_light_off_the_tree_and_captions_name_the_others_by_their_file_numbers() {
    // shadows.json: light 0 'warm' and light 1 'cool'.
    let mut s = AppState::new(SceneSource::File(scene_path("shadows")));
    s.apply(Command::SetLight(0, false));
    s.apply(Command::PickPixel(320, 300));
    let tree = s.pick.as_ref().unwrap().tree().clone();
    let shadow = tree.rays.iter().find(|r| r.kind == RayKind::Shadow).expect("a shadow ray to 'cool'");
    let title = rayscope::app::ray_title(&s.scene, shadow);
    assert!(title.contains("light 1 'cool'") || title.contains("blocked"), "{title}");
    let step = 1 + tree.events.iter().position(|e| e.ray() == shadow.id).unwrap();
    let caption = rayscope::diagram::caption(&s.scene, &tree, step);
    assert!(caption.contains("light 1 'cool'") && !caption.contains("light 0"), "{caption}");
}

#[test]
fn a_new_lesson_step_starts_at_the_top_of_its_text() {
    // A short window, so that the narration has to scroll.
    let open = || {
        let mut h = harness_of_size(egui::vec2(1400.0, 300.0));
        h.run();
        h.get_by_label("Lessons").click();
        h.run();
        h.get_by_label("Refraction — Snell's law and total internal reflection").click();
        h.run();
        h
    };
    let lesson = rayscope::lesson::Lesson::from_file(lesson_path("05-refraction.md")).unwrap();
    let words = |i: usize| -> String {
        lesson.resolve_step(i, &root()).unwrap().narration.chars().take(30).collect()
    };
    let top = |h: &Harness<'static, RayscopeUi>, i: usize| h.get_by_label_contains(&words(i)).rect().top();
    let next = |h: &mut Harness<'static, RayscopeUi>| {
        h.get_by_label("Next >").click();
        h.run();
    };
    // Where step 2's text starts when step 1 was not scrolled.
    let mut fresh = open();
    next(&mut fresh);
    let unscrolled = top(&fresh, 1);
    // Step 1 read to below its first lines, then step 2.
    let mut h = open();
    let start = top(&h, 0);
    h.get_by_label_contains(&words(0)).scroll_down();
    h.run();
    let scrolled = top(&h, 0);
    assert!(scrolled < start - 50.0, "the text did not scroll: its top from {start} to {scrolled}");
    next(&mut h);
    let now = top(&h, 1);
    assert!((now - unscrolled).abs() < 1.0, "step 2's text starts at {now}, not at the top ({unscrolled})");
}

#[test]
fn f_asks_the_window_for_full_screen_and_f_again_leaves_it() {
    let mut h = harness();
    h.run();
    // The full-screen requests of the last frame.
    let asked = |h: &Harness<'static, RayscopeUi>| -> Vec<bool> {
        let commands = h.output().viewport_output.values().flat_map(|v| v.commands.iter());
        commands
            .filter_map(|c| match c {
                egui::ViewportCommand::Fullscreen(on) => Some(*on),
                _ => None,
            })
            .collect()
    };
    assert!(asked(&h).is_empty());
    // One frame with the press in it (`key_press` gives the press and the release a frame
    // each, and the output kept is the last frame's).
    let press = |h: &mut Harness<'static, RayscopeUi>| {
        h.input_mut().events.push(egui::Event::Key {
            key: egui::Key::F,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        });
        h.step();
    };
    press(&mut h);
    assert_eq!(asked(&h), vec![true], "F asks for full screen");
    h.step();
    assert!(asked(&h).is_empty(), "asked once, not every frame");
    press(&mut h);
    assert_eq!(asked(&h), vec![false], "F again leaves it");
}

#[test]
fn a_larger_ui_wraps_the_toolbar_between_groups_never_inside_one() {
    let mut h = harness();
    h.run();
    let centre_y = |h: &Harness<'static, RayscopeUi>, label: &str| h.get_by_label(label).rect().center().y;
    let mut rows_seen = Vec::new();
    for zoom in [1.0, 1.1, 1.2, 1.3, 1.5, 1.7, 2.0] {
        h.state_mut().ui_zoom = zoom;
        // A group's width is known from the frame before.
        h.run();
        h.run();
        for (a, b) in [("file", "Open"), ("Reload", "Study"), ("UI size", "+"), ("UI size", "−")] {
            let (ya, yb) = (centre_y(&h, a), centre_y(&h, b));
            assert!((ya - yb).abs() < 2.0, "at {zoom}: `{a}` at y {ya} and `{b}` at y {yb}, on two rows");
        }
        // And no group runs off the window's right edge instead of starting a row.
        for label in ["Open", "Study", "sun", "+", "Export"] {
            // In points: the window is 1400 pixels, 1400 / zoom points.
            let (right, edge) = (h.get_by_label(label).rect().right(), 1400.0 / zoom);
            assert!(right <= edge, "at {zoom}: `{label}` ends at x {right}, past the window's {edge}");
        }
        rows_seen.push(centre_y(&h, "Export") > centre_y(&h, "Open") + 10.0);
    }
    // The bar did wrap somewhere, or the test would show nothing.
    assert!(rows_seen.iter().any(|&wrapped| wrapped), "{rows_seen:?}");
}
