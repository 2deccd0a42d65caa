//! The cross-section view: the diagram module's pixmap for the current step, with the
//! selected ray highlighted; click a ray to select it, scroll to zoom, drag to pan.

use crate::app::state::{AppState, Command};
use crate::diagram::{DiagramOptions, DrawnRay, PlaneChoice, draw_pixel, ray_at};
use egui::{Color32, Sense, Vec2};
use glam::DVec2;
use std::time::Instant;

/// What a drawn texture shows: redraw when any of it changes.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    version: u64,
    pixel: (u32, u32),
    sample: usize,
    options: DiagramOptions,
}

pub(super) struct DiagramView {
    texture: Option<egui::TextureHandle>,
    key: Option<Key>,
    rays: Vec<DrawnRay>,
    zoom: f64,
    pan: [f64; 2],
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
            zoom: 1.0,
            pan: [0.0; 2],
            last_draw_ms: 0.0,
            draws: 0,
        }
    }
}

impl DiagramView {
    pub(super) fn show(&mut self, state: &AppState, ui: &mut egui::Ui) -> Option<Command> {
        let mut command = None;
        ui.horizontal(|ui| {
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
            if self.draws > 0 {
                ui.label(egui::RichText::new(format!("drawn in {:.1} ms", self.last_draw_ms)).weak());
            }
        });
        let Some(pick) = &state.pick else {
            ui.label("Pick a pixel of the render to draw its rays here.");
            return command;
        };
        let size = ui.available_size().max(Vec2::splat(64.0));
        let ppp = ui.ctx().pixels_per_point();
        let (pw, ph) = (((size.x * ppp) as u32).clamp(64, 8192), ((size.y * ppp) as u32).clamp(64, 8192));
        let options = DiagramOptions {
            plane: state.plane,
            step: state.step,
            width: pw,
            height: ph,
            whole_scene: false,
            selected: state.selected,
            zoom: self.zoom,
            pan: self.pan,
        };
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
                self.rays = drawing.rays;
                self.draws += 1;
            }
            self.last_draw_ms = start.elapsed().as_secs_f64() * 1e3;
            self.key = Some(key);
        }
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Cross-section diagram"));
        if let Some(t) = &self.texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter_at(rect).image(t.id(), rect, uv, Color32::WHITE);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.zoom = (self.zoom * f64::from(scroll * 0.004).exp()).clamp(0.2, 50.0);
            }
        }
        if response.dragged() {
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
            if let Some(id) = ray_at(&self.rays, at, 8.0 * f64::from(ppp)) {
                command = Some(Command::SelectRay(id));
            }
        }
        command
    }
}
