//! The timeline: step buttons, the step slider, play speed and the caption.

use super::RayscopeUi;
use crate::app::state::Command;

pub(super) fn show(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let last = app.state.last_step();
    let enabled = app.state.pick.is_some();
    ui.add_enabled_ui(enabled, |ui| {
        ui.horizontal(|ui| {
            let mut command = None;
            if ui.button("First").on_hover_text("First step (Home)").clicked() {
                command = Some(Command::StepFirst);
            }
            if ui.button("Previous").on_hover_text("Previous step (←)").clicked() {
                command = Some(Command::StepBack);
            }
            let play = if app.state.playing { "Pause" } else { "Play" };
            if ui.button(play).on_hover_text("Play or pause (Space)").clicked() {
                command = Some(Command::TogglePlay);
            }
            if ui.button("Next").on_hover_text("Next step (→)").clicked() {
                command = Some(Command::StepForward);
            }
            if ui.button("Last").on_hover_text("Last step (End)").clicked() {
                command = Some(Command::StepLast);
            }
            let mut step = app.state.step;
            let slider = ui.add(egui::Slider::new(&mut step, 0..=last).text("step"));
            if slider.changed() {
                command = Some(Command::StepTo(step));
            }
            let mut speed = app.state.play_speed;
            if ui.add(egui::Slider::new(&mut speed, 0.5..=30.0).logarithmic(true).text("steps/s")).changed() {
                command = Some(Command::SetPlaySpeed(speed));
            }
            if let Some(c) = command {
                app.dispatch(c);
            }
        });
    });
    let caption = app.state.caption();
    ui.label(egui::RichText::new(format!("Step {}/{}: {caption}", app.state.step, last)).size(15.0));
}
