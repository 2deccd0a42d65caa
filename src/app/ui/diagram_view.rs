//! The cross-section view: the diagram module's pixmap for the current step, with the
//! selected ray highlighted; click a ray to select it, scroll to zoom, drag to pan. The
//! view moves smoothly from what one step is about to what the next is about. On a
//! lesson's predict step a click is the class's guess instead.

use crate::app::state::{AppState, Command};
use crate::diagram::{DiagramOptions, DrawnRay, Framing, PlaneChoice, content, draw_pixel, ray_at};
use egui::{Color32, Sense, Stroke, Vec2};
use glam::DVec2;
use std::time::Instant;

/// How long the move from one step's framing to the next takes, in seconds.
const MOVE_SECONDS: f32 = 0.35;

/// What a drawn texture shows: redraw when any of it changes.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    version: u64,
    pixel: (u32, u32),
    sample: usize,
    options: DiagramOptions,
}

/// A move of the view between two framings.
#[derive(Debug, Clone, Copy)]
struct Move {
    from: [f64; 4],
    to: [f64; 4],
    /// egui's clock (seconds) when the move began: a test harness advances it per frame.
    started: f64,
}

impl Move {
    /// The rectangle shown now, and whether the move is over.
    fn at(&self, now: f64) -> ([f64; 4], bool) {
        let t = (((now - self.started) as f32) / MOVE_SECONDS).clamp(0.0, 1.0);
        // Ease in and out.
        let s = f64::from(t * t * (3.0 - 2.0 * t));
        let r = std::array::from_fn(|i| self.from[i] + (self.to[i] - self.from[i]) * s);
        (r, t >= 1.0)
    }
}

pub(super) struct DiagramView {
    texture: Option<egui::TextureHandle>,
    key: Option<Key>,
    rays: Vec<DrawnRay>,
    /// Plane point of a pixel and back, for the last drawing.
    drawing: Option<crate::diagram::Drawing>,
    zoom: f64,
    pan: [f64; 2],
    /// The framing shown last, and the move in progress.
    shown: Option<[f64; 4]>,
    moving: Option<Move>,
    /// Where the framing was computed for (pixel, sample, plane): a new pick jumps.
    framed_for: Option<((u32, u32), usize, PlaneChoice, u64)>,
    /// How long the last redraw took (for the status line).
    pub(super) last_draw_ms: f64,
    /// How many times the diagram was drawn (tests use it to see a redraw).
    pub(super) draws: u64,
}

impl Default for DiagramView {
    fn default() -> Self {
        DiagramView {
            texture: None,
            key: None,
            rays: Vec::new(),
            drawing: None,
            zoom: 1.0,
            pan: [0.0; 2],
            shown: None,
            moving: None,
            framed_for: None,
            last_draw_ms: 0.0,
            draws: 0,
        }
    }
}

impl DiagramView {
    /// The plane rectangle to draw now: the step's framing, reached by a smooth move from
    /// the last one when only the step changed.
    fn view(&mut self, state: &AppState, options: &DiagramOptions, now: f64) -> Option<[f64; 4]> {
        let pick = state.pick.as_ref()?;
        let target = content(&state.scene, &pick.trace, pick.sample, options).ok()?;
        let place = (pick.pixel, pick.sample, state.plane, state.scene_version);
        let same_place = self.framed_for == Some(place);
        self.framed_for = Some(place);
        match (self.shown, same_place) {
            (Some(shown), true) => {
                let heading = self.moving.map_or(shown, |m| m.to);
                if heading != target {
                    self.moving = Some(Move { from: shown, to: target, started: now });
                }
            }
            _ => {
                self.moving = None;
                self.shown = Some(target);
            }
        }
        if let Some(m) = self.moving {
            let (r, done) = m.at(now);
            self.shown = Some(r);
            if done {
                self.moving = None;
            }
        }
        self.shown
    }

    /// Whether the view is still moving (the UI keeps repainting until it stops).
    pub(super) fn is_moving(&self) -> bool {
        self.moving.is_some()
    }

    pub(super) fn show(&mut self, state: &AppState, ui: &mut egui::Ui, presenting: bool) -> Option<Command> {
        let mut command = None;
        // The width given, before a row of buttons can widen the Ui.
        let given = ui.available_width();
        if !presenting {
            ui.horizontal_wrapped(|ui| {
                ui.label("Cross-section plane:");
                for (choice, label) in [
                    (PlaneChoice::Incidence, "incidence"),
                    (PlaneChoice::Horizontal, "horizontal"),
                    (PlaneChoice::Vertical, "vertical"),
                ] {
                    if ui.selectable_label(state.plane == choice, label).clicked() {
                        command = Some(Command::SetPlane(choice));
                    }
                }
                ui.separator();
                let follow = state.framing == Framing::Step;
                if ui
                    .selectable_label(follow, "follow step")
                    .on_hover_text("Frame what the current step is about (off: the whole tree)")
                    .clicked()
                {
                    command = Some(Command::SetFraming(if follow { Framing::Tree } else { Framing::Step }));
                }
                let boxes = state.show_structure;
                if ui
                    .selectable_label(boxes, "boxes")
                    .on_hover_text("The boxes or grid cells the selected ray's query visited, in order")
                    .clicked()
                {
                    command = Some(Command::ShowStructure(!boxes));
                }
                let legend = state.legend;
                let (next, label) = match legend {
                    crate::diagram::LegendMode::Compact => {
                        (crate::diagram::LegendMode::Full, "legend: compact")
                    }
                    crate::diagram::LegendMode::Full => (crate::diagram::LegendMode::Hidden, "legend: full"),
                    crate::diagram::LegendMode::Hidden => {
                        (crate::diagram::LegendMode::Compact, "legend: off")
                    }
                };
                if ui.button(label).on_hover_text("Compact, full or no legend").clicked() {
                    command = Some(Command::SetLegend(next));
                }
                if self.draws > 0 {
                    ui.label(egui::RichText::new(format!("drawn in {:.1} ms", self.last_draw_ms)).weak());
                }
            });
        }
        let Some(pick) = &state.pick else {
            ui.label("Pick a pixel of the render to draw its rays here.");
            return command;
        };
        let size = Vec2::new(ui.available_width().min(given), ui.available_height()).max(Vec2::splat(64.0));
        // In presenter mode the diagram is drawn at two thirds of the screen's pixels and
        // magnified, so lines and labels come out half as large again: legible from the back.
        let ppp = ui.ctx().pixels_per_point() * if presenting { 2.0 / 3.0 } else { 1.0 };
        let (pw, ph) = (((size.x * ppp) as u32).clamp(64, 8192), ((size.y * ppp) as u32).clamp(64, 8192));
        let mut options = DiagramOptions {
            plane: state.plane,
            step: state.step,
            width: pw,
            height: ph,
            whole_scene: false,
            selected: state.selected,
            zoom: self.zoom,
            pan: self.pan,
            // While the class guesses, the whole tree: framing the step would hint at the answer.
            framing: if state.prediction.as_ref().is_some_and(|p| p.guess.is_none()) {
                Framing::Tree
            } else {
                state.framing
            },
            view: None,
            legend: if presenting { crate::diagram::LegendMode::Compact } else { state.legend },
            // Presenter mode magnifies the whole drawing instead.
            text_scale: if presenting { 1.0 } else { text_scale(ph, ppp) },
            structure: state.show_structure,
        };
        let now = ui.input(|i| i.time);
        options.view = self.view(state, &options, now);
        let key = Key {
            version: state.scene_version,
            pixel: pick.pixel,
            sample: pick.sample,
            options: options.clone(),
        };
        if self.key.as_ref() != Some(&key) {
            let start = Instant::now();
            if let Ok(drawing) = draw_pixel(&state.scene, &pick.trace, pick.sample, &options) {
                let image = egui::ColorImage::from_rgba_premultiplied(
                    [pw as usize, ph as usize],
                    drawing.pixmap.data(),
                );
                match &mut self.texture {
                    Some(t) => t.set(image, egui::TextureOptions::LINEAR),
                    None => {
                        self.texture =
                            Some(ui.ctx().load_texture("diagram", image, egui::TextureOptions::LINEAR))
                    }
                }
                self.rays = drawing.rays.clone();
                self.drawing = Some(drawing);
                self.draws += 1;
            }
            self.last_draw_ms = start.elapsed().as_secs_f64() * 1e3;
            self.key = Some(key);
        }
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Cross-section diagram"));
        let painter = ui.painter_at(rect);
        if let Some(t) = &self.texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            painter.image(t.id(), rect, uv, Color32::WHITE);
        }
        // Output pixels of the drawing to screen points and back.
        let to_screen = |p: DVec2| rect.min + egui::vec2(p.x as f32, p.y as f32) / ppp;
        let predicting = state.prediction.as_ref().is_some_and(|p| p.guess.is_none());
        if let (Some(p), Some(d)) = (&state.prediction, &self.drawing) {
            if let Some(((at, score), ray)) = p.guess.as_ref().zip(pick.tree().rays.get(p.ray)) {
                let plane = crate::diagram::CrossSection::choose(&state.scene, pick.tree(), state.plane);
                let guess = to_screen(d.to_pixel(DVec2::from_array(*at)));
                let start = to_screen(d.to_pixel(plane.project(ray.origin)));
                let magenta = Color32::from_rgb(220, 40, 140);
                painter.line_segment([start, guess], Stroke::new(2.0, magenta));
                painter.circle_stroke(guess, 8.0, Stroke::new(3.0, magenta));
                painter.text(
                    guess + egui::vec2(12.0, -12.0),
                    egui::Align2::LEFT_BOTTOM,
                    format!("guess: {:.1}° off", score.angle_degrees),
                    egui::FontId::proportional(if presenting { 22.0 } else { 15.0 }),
                    magenta,
                );
            } else if predicting {
                // Wrapped to the view's width, on a pale band so it reads over the drawing.
                let galley = ui.painter().layout(
                    format!("Where will ray {} go? Click where you think it goes.", p.ray),
                    egui::FontId::proportional(if presenting { 30.0 } else { 18.0 }),
                    Color32::from_rgb(200, 30, 120),
                    (rect.width() - 24.0).max(40.0),
                );
                let at = rect.center_top() + egui::vec2(-galley.size().x / 2.0, 40.0);
                let band = egui::Rect::from_min_size(at, galley.size()).expand(6.0);
                painter.rect_filled(band, 4.0, Color32::from_rgba_unmultiplied(255, 255, 255, 220));
                painter.galley(at, galley, Color32::from_rgb(200, 30, 120));
            }
        }
        if self.is_moving() {
            ui.ctx().request_repaint();
        }
        if response.hovered() && !predicting {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.zoom = (self.zoom * f64::from(scroll * 0.004).exp()).clamp(0.2, 50.0);
            }
        }
        if response.dragged() && !predicting {
            let d = response.drag_delta() * ppp;
            self.pan = [self.pan[0] + f64::from(d.x), self.pan[1] + f64::from(d.y)];
        }
        if response.double_clicked() {
            self.zoom = 1.0;
            self.pan = [0.0; 2];
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let at = (p - rect.min) * ppp;
            let at = DVec2::new(f64::from(at.x), f64::from(at.y));
            if predicting {
                if let Some(d) = &self.drawing {
                    command = Some(Command::Guess(d.to_plane(at).to_array()));
                }
            } else if let Some(id) = ray_at(&self.rays, at, 8.0 * f64::from(ppp)) {
                command = Some(Command::SelectRay(id));
            }
        }
        command
    }
}

/// The diagram's text magnification for a view drawn `pixels` high at `ppp` pixels a point:
/// its labels are 14 points high, as the rest of the UI's text is sized in points, so "UI
/// size +" makes them larger on screen, as it does every other text (at most a 25th of the
/// view's height, or 11 pixels, so that a small view is not all labels). The diagram alone
/// sizes its labels by the image's height ([`crate::diagram::label_size`]), which suits an
/// exported image of any size.
fn text_scale(pixels: u32, ppp: f32) -> f64 {
    let wanted = (14.0 * f64::from(ppp)).min((f64::from(pixels) / 25.0).max(11.0));
    wanted / crate::diagram::label_size(pixels)
}

#[cfg(test)]
mod tests {
    use super::text_scale;
    use crate::diagram::label_size;

    #[test]
    fn labels_grow_on_screen_with_the_ui_size() {
        // The diagram's font in pixels for a view 700 pixels high, at each UI size.
        let font = |ppp: f32| label_size(700) * text_scale(700, ppp);
        assert!((text_scale(700, 1.0) - 1.0).abs() < 1e-12, "100% draws as before");
        assert!(font(1.5) > font(1.0) * 1.4, "{} against {}", font(1.5), font(1.0));
        assert!(font(2.0) > font(1.5));
        // A small view keeps room for its rays.
        assert!(label_size(200) * text_scale(200, 2.0) <= 11.0 + 1e-9);
    }
}
