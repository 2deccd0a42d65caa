//! The lesson panel: the lesson's title, step n of N, the narration set from its Markdown,
//! the question with its answer behind a button, and the buttons a presenter needs.

use super::RayscopeUi;
use crate::app::state::Command;
use crate::lesson::markdown::{self, BlockKind};
use egui::text::LayoutJob;
use egui::{Color32, FontId, RichText, TextFormat};

/// Sets Markdown `md` in `ui` at text size `size`.
pub(super) fn markdown(ui: &mut egui::Ui, md: &str, size: f32, color: Color32) {
    for block in markdown::blocks(md) {
        let mut job = LayoutJob::default();
        job.wrap.max_width = ui.available_width();
        let lead = match block.kind {
            BlockKind::Item { number: 0, depth } => format!("{}• ", "    ".repeat(depth - 1)),
            BlockKind::Item { number, depth } => format!("{}{number}. ", "    ".repeat(depth - 1)),
            _ => String::new(),
        };
        let plain = TextFormat { font_id: FontId::proportional(size), color, ..Default::default() };
        if !lead.is_empty() {
            job.append(&lead, 0.0, plain.clone());
        }
        let heading = block.kind == BlockKind::Heading;
        for run in &block.runs {
            let mut f = plain.clone();
            if run.style.code || block.kind == BlockKind::Code {
                f.font_id = FontId::monospace(size * 0.92);
                f.background = Color32::from_black_alpha(18);
            }
            if run.style.strong || heading {
                f.color = ui.visuals().strong_text_color();
            }
            if run.style.emphasis {
                f.italics = true;
            }
            let text =
                if block.kind == BlockKind::Code { format!("{}\n", run.text) } else { run.text.clone() };
            job.append(&text, 0.0, f);
        }
        ui.label(job);
        ui.add_space(size * 0.35);
    }
}

/// The panel; `size` is the narration's text size (larger when presenting).
pub(super) fn show(app: &mut RayscopeUi, ui: &mut egui::Ui, size: f32) {
    let Some(session) = &app.state.lesson else { return };
    let (index, count) = (session.index, session.len());
    let title = session.lesson.title.clone();
    let step_title = session.resolved.as_ref().map_or_else(
        || session.lesson.steps.get(index).map(|s| s.title.clone()).unwrap_or_default(),
        |r| r.title.clone(),
    );
    let mut command = None;
    // Both wrap: in a narrow panel (a small window) they must not widen it.
    ui.add(egui::Label::new(RichText::new(&title).size(size * 0.8).weak()).wrap());
    ui.horizontal_wrapped(|ui| {
        if ui.add_enabled(index > 0, egui::Button::new("< Previous")).on_hover_text("PageUp, ←").clicked() {
            command = Some(Command::LessonPrevious);
        }
        ui.label(RichText::new(format!("step {} of {count}", index + 1)).size(size * 0.8));
        if ui
            .add_enabled(index + 1 < count, egui::Button::new("Next >"))
            .on_hover_text("PageDown, →, Space")
            .clicked()
        {
            command = Some(Command::LessonNext);
        }
        ui.separator();
        let presenting = app.state.presenting;
        if ui
            .button(if presenting { "Leave presenter mode" } else { "Present" })
            .on_hover_text("Presenter mode: full screen, large type (Esc leaves)")
            .clicked()
        {
            command = Some(Command::SetPresenting(!presenting));
        }
        if !presenting && ui.button("Close lesson").clicked() {
            command = Some(Command::CloseLesson);
        }
    });
    ui.label(RichText::new(&step_title).size(size * 1.25).strong());
    ui.separator();
    let mut text = egui::ScrollArea::vertical().auto_shrink([false, true]);
    let now = app.state.lesson.as_ref().map(|s| (&s.lesson.file, s.index));
    if app.lesson_text_shown.as_ref().map(|(f, i)| (f, *i)) != now {
        text = text.vertical_scroll_offset(0.0);
        app.lesson_text_shown = now.map(|(f, i)| (f.clone(), i));
    }
    text.show(ui, |ui| {
        let Some(session) = &app.state.lesson else { return };
        if let Some(error) = &session.error {
            ui.colored_label(Color32::from_rgb(170, 30, 30), format!("This step does not resolve: {error}"));
            return;
        }
        let Some(step) = &session.resolved else { return };
        if !session.answer_shown {
            app.answer_in_view = false;
        }
        let ink = ui.visuals().text_color();
        if let Some(intro) = &step.intro {
            markdown(ui, intro, size, ink);
        }
        markdown(ui, &step.narration, size, ink);
        if let Some(q) = &step.question {
            ui.add_space(size * 0.4);
            egui::Frame::new()
                .fill(Color32::from_rgb(253, 243, 226))
                .inner_margin(size * 0.5)
                .corner_radius(4.0)
                .show(ui, |ui| {
                    let brown = Color32::from_rgb(130, 60, 0);
                    ui.label(RichText::new("Question").size(size * 0.8).strong().color(brown));
                    markdown(ui, q, size, brown);
                    if session.answer_shown
                        && let Some(a) = &step.answer
                    {
                        ui.separator();
                        let top =
                            ui.label(RichText::new("Answer").size(size * 0.8).strong().color(brown)).rect;
                        markdown(ui, a, size, Color32::from_rgb(30, 60, 120));
                        if !app.answer_in_view {
                            // The answer from its heading down, or as much as fits from it.
                            let answer =
                                top.union(ui.min_rect().intersect(egui::Rect::everything_below(top.top())));
                            if answer.height() > ui.clip_rect().height() {
                                ui.scroll_to_rect(top, Some(egui::Align::Min));
                            } else {
                                ui.scroll_to_rect(answer, Some(egui::Align::Max));
                            }
                            app.answer_in_view = true;
                        }
                    }
                    let label = if session.answer_shown { "Hide the answer" } else { "Show the answer (A)" };
                    if ui.button(label).clicked() {
                        command = Some(Command::ToggleAnswer);
                    }
                });
        }
        if let Some(p) = &app.state.prediction {
            ui.add_space(size * 0.4);
            match &p.guess {
                None => ui.label(
                    RichText::new(format!("Predict: click in the diagram where ray {} will go.", p.ray))
                        .size(size)
                        .color(Color32::from_rgb(200, 30, 120)),
                ),
                Some((_, score)) => ui.label(
                    RichText::new(format!("Ray {}: {}.", p.ray, score.describe()))
                        .size(size)
                        .color(Color32::from_rgb(200, 30, 120)),
                ),
            };
        }
    });
    if let Some(c) = command {
        app.dispatch(c);
    }
}

/// The lesson picker: the lessons found, by title.
pub(super) fn picker(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    ui.menu_button("Lessons", |ui| {
        if app.lessons.is_empty() {
            ui.label("No lessons found (lessons/NN-topic.md).");
        }
        let mut open = None;
        for (path, title) in &app.lessons {
            let current = app.state.lesson.as_ref().is_some_and(|l| &l.lesson.file == path);
            if ui.selectable_label(current, title).clicked() {
                open = Some(path.clone());
            }
        }
        if let Some(path) = open {
            app.dispatch(Command::OpenLesson(path));
            ui.close();
        }
    });
}
