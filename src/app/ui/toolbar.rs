//! The top bar: scene choice, live settings, UI size and export; the load error banner.

use super::RayscopeUi;
use crate::app::scenes::SceneSource;
use crate::app::state::Command;
use std::path::PathBuf;

pub(super) fn show(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        group(ui, |ui| {
            let current = app.state.source.label();
            let mut chosen = None;
            egui::ComboBox::from_label("scene").selected_text(current).show_ui(ui, |ui| {
                for source in &app.scenes {
                    if ui.selectable_label(*source == app.state.source, source.label()).clicked() {
                        chosen = Some(source.clone());
                    }
                }
            });
            if let Some(source) = chosen {
                app.dispatch(Command::LoadScene(source));
            }
        });
        if let Some(loading) = app.loading() {
            group(ui, |ui| {
                ui.add(egui::Spinner::new());
                ui.label(format!(
                    "loading {}… {:.1} s",
                    loading.source.label(),
                    loading.elapsed.as_secs_f64()
                ));
                if ui.button("Cancel").on_hover_text("Keep the scene on screen").clicked() {
                    app.cancel_load();
                }
            });
        }
        group(ui, |ui| open_file(app, ui));
        group(ui, |ui| {
            if ui.button("Reload").clicked() {
                app.dispatch(Command::ReloadScene);
            }
            super::lesson_panel::picker(app, ui);
            let open = app.state.study.open;
            if ui
                .selectable_label(open, "Study")
                .on_hover_text("Speed against accuracy: time and error of each method, on this scene")
                .clicked()
            {
                app.dispatch(Command::Study(crate::app::study::StudyCommand::Show(!open)));
            }
        });
        ui.separator();
        group(ui, |ui| {
            let mut depth = app.state.settings.max_depth;
            if ui.add(egui::Slider::new(&mut depth, 0..=12).text("max depth")).changed() {
                app.dispatch(Command::SetMaxDepth(depth));
            }
        });
        group(ui, |ui| accel(app, ui));
        group(ui, |ui| image_size(app, ui));
        group(ui, |ui| samples(app, ui));
        group(ui, |ui| {
            for (i, light) in app.state.loaded.lights.clone().iter().enumerate() {
                let mut on = app.state.settings.lights_on.get(i).copied().unwrap_or(true);
                let name = light.name.clone().unwrap_or_else(|| format!("light {i}"));
                if ui.checkbox(&mut on, name).changed() {
                    app.dispatch(Command::SetLight(i, on));
                }
            }
        });
        ui.separator();
        group(ui, |ui| {
            ui.label("UI size");
            if ui.button("−").on_hover_text("Smaller UI").clicked() {
                app.ui_zoom = (app.ui_zoom - 0.1).max(0.5);
            }
            ui.label(format!("{:.0}%", app.ui_zoom * 100.0));
            if ui.button("+").on_hover_text("Larger UI (for projectors)").clicked() {
                app.ui_zoom = (app.ui_zoom + 0.1).min(3.0);
            }
        });
        ui.separator();
        group(ui, |ui| export_menu(app, ui));
        if let Some(status) = &app.status {
            ui.label(egui::RichText::new(status).weak());
        }
    });
    // Files dropped on the window are opened.
    let dropped: Vec<PathBuf> = ui.ctx().input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_owned())
            .filter(|p| !p.as_os_str().is_empty())
            .collect()
    });
    if let Some(path) = dropped.into_iter().next() {
        app.dispatch(Command::LoadScene(SceneSource::File(path)));
    }
    if let Some(error) = &app.state.error {
        let text = format!("Scene error (the last good scene stays on screen):\n{error}");
        egui::Frame::new().fill(egui::Color32::from_rgb(255, 228, 225)).inner_margin(6.0).show(ui, |ui| {
            ui.label(egui::RichText::new(text).color(egui::Color32::from_rgb(150, 20, 20)).monospace());
        });
    }
}

/// The file box and its Open button.
fn open_file(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let file_label = ui.label("file");
    let edit = ui
        .add(
            egui::TextEdit::singleline(&mut app.open_path)
                .hint_text("path/to/scene.json")
                .desired_width(180.0),
        )
        .labelled_by(file_label.id);
    let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    if (ui.button("Open").clicked() || enter) && !app.open_path.trim().is_empty() {
        let path = PathBuf::from(app.open_path.trim());
        app.dispatch(Command::LoadScene(SceneSource::File(path)));
    }
}

/// The acceleration structure's menu.
fn accel(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let current = app.state.settings.accel;
    let hover = "Acceleration structure: the image stays the same, each ray's cost changes";
    if let Some(kind) = choice(ui, "accel", current, crate::accel::AccelKind::ALL, |k| k.name(), hover) {
        app.dispatch(Command::SetAccel(kind));
    }
}

/// A labelled menu of `all` showing `current`: the value picked, if it is another one.
fn choice<T: Copy + PartialEq>(
    ui: &mut egui::Ui,
    label: &str,
    current: T,
    all: impl IntoIterator<Item = T>,
    name: impl Fn(T) -> &'static str,
    hover: &str,
) -> Option<T> {
    let mut chosen = current;
    egui::ComboBox::from_label(label)
        .selected_text(name(current))
        .show_ui(ui, |ui| {
            for v in all {
                ui.selectable_value(&mut chosen, v, name(v));
            }
        })
        .response
        .on_hover_text(hover);
    (chosen != current).then_some(chosen)
}

/// The image size.
fn image_size(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let (mut w, mut h) = (app.state.settings.width, app.state.settings.height);
    ui.label("size");
    let dw = ui.add(egui::DragValue::new(&mut w).range(1..=4096).suffix(" w"));
    let dh = ui.add(egui::DragValue::new(&mut h).range(1..=4096).suffix(" h"));
    if (dw.changed() || dh.changed()) && !(dw.dragged() || dh.dragged())
        || dw.drag_stopped()
        || dh.drag_stopped()
    {
        app.dispatch(Command::SetImageSize(w, h));
    }
}

/// Samples per pixel and the sampler that places them.
fn samples(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let mut n = app.state.settings.samples_per_pixel;
    let label = ui.label("samples");
    let drag = ui
        .add(egui::DragValue::new(&mut n).range(1..=crate::limits::MAX_SAMPLES).suffix(" spp"))
        .labelled_by(label.id)
        .on_hover_text(
            "Samples per pixel: anti-aliasing, soft shadows, depth of field, glossy reflection, motion blur",
        );
    if drag.changed() && !drag.dragged() || drag.drag_stopped() {
        app.dispatch(Command::SetSamples(n));
    }
    // The sampler used when none is chosen, as the scene's settings decide it.
    let used = app.state.scene.settings.sampler();
    let hover = "Where a pixel's samples go: a regular grid, random, stratified (jittered) or Sobol";
    if let Some(s) = choice(ui, "sampler", used, crate::sampling::Sampler::ALL, |s| s.name(), hover) {
        app.dispatch(Command::SetSampler(s));
    }
}

/// The Export menu.
fn export_menu(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    // A click inside (into the folder field) keeps the menu open; a save closes it.
    let config = egui::containers::menu::MenuConfig::new()
        .close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
    egui::containers::menu::MenuButton::new("Export").config(config).ui(ui, |ui| {
        ui.horizontal(|ui| {
            let label = ui.label("folder");
            ui.text_edit_singleline(&mut app.export_dir).labelled_by(label.id);
        });
        if ui.button("Save render (PNG)").clicked() {
            app.export_render();
            ui.close();
        }
        if ui.button("Save diagram step (PNG)").clicked() {
            app.export_diagram(false);
            ui.close();
        }
        if ui.button("Save all diagram steps (PNG)").clicked() {
            app.export_diagram(true);
            ui.close();
        }
    });
}

/// Widgets that wrap to the next row of the bar together, so that a larger UI size never
/// parts a label from its control: the group starts a new row when it was too wide for
/// what is left of this one in the last frame (egui lays a row out as it goes, so a group
/// does not know its width before it is drawn, and would run off the edge).
fn group(ui: &mut egui::Ui, add: impl FnOnce(&mut egui::Ui)) {
    let id = ui.next_auto_id().with("toolbar group");
    let last: Option<f32> = ui.ctx().data(|d| d.get_temp(id));
    if last.is_some_and(|w| w > ui.available_size_before_wrap().x) {
        ui.end_row();
    }
    let width = ui.horizontal(add).response.rect.width();
    ui.ctx().data_mut(|d| d.insert_temp(id, width));
}
