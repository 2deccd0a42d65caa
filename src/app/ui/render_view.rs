//! The render: progressive passes, zoom and pan with crisp pixels, hover read-out, and the
//! picked pixel and the selected ray's hit marked on it.

use crate::app::state::{AppState, Command};
use crate::app::worker::Pass;
use crate::{Color, Image};
use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};

/// A drawn heatmap, the top of its scale, and the costs it shows (for the hover read-out).
type HeatImage = (egui::ColorImage, u32, crate::heatmap::CostMap);

/// The heatmap of one scene version, ready to show.
struct Heat {
    version: u64,
    texture: egui::TextureHandle,
    /// The top of its scale (tests per pixel).
    scale: u32,
    /// The costs it shows, for the hover read-out.
    costs: crate::heatmap::CostMap,
}

pub(super) struct RenderView {
    texture: Option<egui::TextureHandle>,
    version: Option<u64>,
    divisor: u32,
    image: Option<Image>,
    /// Magnification (1: the whole image fits).
    zoom: f32,
    /// Centre of the view in texture coordinates.
    center: Vec2,
    /// Milliseconds of each pass of the current version, coarse first.
    pass_ms: Vec<f64>,
    /// The heatmap of a scene version, once computed.
    heat: Option<Heat>,
    /// A heatmap being computed on a thread of its own.
    heat_job: Option<(u64, std::sync::mpsc::Receiver<Option<HeatImage>>)>,
}

impl Default for RenderView {
    fn default() -> Self {
        RenderView {
            texture: None,
            version: None,
            divisor: 0,
            image: None,
            zoom: 1.0,
            center: Vec2::splat(0.5),
            pass_ms: Vec::new(),
            heat: None,
            heat_job: None,
        }
    }
}

/// The render as egui shows it: the same sRGB bytes the PNG export writes.
pub(super) fn to_color_image(image: &Image) -> egui::ColorImage {
    match image.to_pixmap() {
        // Opaque, so premultiplied and straight alpha coincide.
        Some(p) => {
            egui::ColorImage::from_rgba_premultiplied([p.width() as usize, p.height() as usize], p.data())
        }
        None => egui::ColorImage::new([1, 1], vec![egui::Color32::BLACK]),
    }
}

impl RenderView {
    /// Takes a finished pass of the current scene.
    pub(super) fn accept(&mut self, ctx: &egui::Context, pass: Pass) {
        if self.version != Some(pass.version) {
            self.pass_ms.clear();
        }
        self.pass_ms.push(pass.elapsed.as_secs_f64() * 1e3);
        let image = to_color_image(&pass.image);
        // Crisp pixels when magnified; smoothed, not dropped, when the view is smaller.
        let filter = egui::TextureOptions {
            magnification: egui::TextureFilter::Nearest,
            minification: egui::TextureFilter::Linear,
            ..egui::TextureOptions::NEAREST
        };
        match &mut self.texture {
            Some(t) => t.set(image, filter),
            None => self.texture = Some(ctx.load_texture("render", image, filter)),
        }
        self.version = Some(pass.version);
        self.divisor = pass.divisor;
        self.image = Some(pass.image);
    }

    pub(super) fn heatmap_ready(&self, version: u64) -> bool {
        self.heat.as_ref().is_some_and(|h| h.version == version)
    }

    /// The heatmap to show instead of the render: asked for, and of the scene as it is.
    fn shown_heat(&self, state: &AppState) -> Option<&Heat> {
        self.heat.as_ref().filter(|h| state.show_heatmap && h.version == state.scene_version)
    }

    pub(super) fn is_complete(&self, version: u64) -> bool {
        self.version == Some(version) && self.divisor == 1
    }

    /// The full-resolution render of scene version `version`, once its last pass is in.
    pub(super) fn full_image(&self, version: u64) -> Option<&Image> {
        self.image.as_ref().filter(|_| self.is_complete(version))
    }

    fn view_uv(&self) -> Rect {
        let half = Vec2::splat(0.5 / self.zoom);
        Rect::from_min_max((self.center - half).to_pos2(), (self.center + half).to_pos2())
    }

    /// The heatmap's scale if it is ready for the current scene; starts computing it (on a
    /// thread of its own, so the UI never waits) when it is asked for and missing.
    fn heatmap(&mut self, state: &AppState, ctx: &egui::Context) -> Option<u32> {
        let version = state.scene_version;
        if let Some((v, rx)) = &self.heat_job
            && let Ok(done) = rx.try_recv()
        {
            let v = *v;
            self.heat_job = None;
            if let Some((image, scale, costs)) = done {
                let texture = ctx.load_texture("heatmap", image, egui::TextureOptions::NEAREST);
                self.heat = Some(Heat { version: v, texture, scale, costs });
            }
        }
        let ready = self.heat.as_ref().filter(|h| h.version == version).map(|h| h.scale);
        let running = self.heat_job.as_ref().is_some_and(|(v, _)| *v == version);
        if state.show_heatmap && ready.is_none() && !running {
            let (tx, rx) = std::sync::mpsc::channel();
            let scene = state.scene.clone();
            let ctx = ctx.clone();
            std::thread::spawn(move || {
                let metric = crate::heatmap::Metric::Tests;
                let done = crate::heatmap::CostMap::try_of(&scene).ok().and_then(|map| {
                    let p = map.draw_map(metric)?;
                    let image = egui::ColorImage::from_rgba_premultiplied(
                        [p.width() as usize, p.height() as usize],
                        p.data(),
                    );
                    let scale = map.scale(metric);
                    Some((image, scale, map))
                });
                let _ = tx.send(done);
                ctx.request_repaint();
            });
            self.heat_job = Some((version, rx));
        }
        if state.show_heatmap && ready.is_none() {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        ready
    }

    pub(super) fn show(&mut self, state: &AppState, ui: &mut egui::Ui, presenting: bool) -> Option<Command> {
        let mut command_out = None;
        let (w, h) = (state.scene.camera.width, state.scene.camera.height);
        let status = match (self.version == Some(state.scene_version), self.divisor) {
            (true, 1) => format!("Render {w}×{h}: done in {:.0} ms", self.pass_ms.iter().sum::<f64>()),
            (true, d) => format!("Render {w}×{h}: pass 1/{d}…"),
            (false, _) => format!("Render {w}×{h}: rendering…"),
        };
        let heat_ready = self.heatmap(state, ui.ctx());
        let status = match (state.show_heatmap, heat_ready) {
            (true, Some(scale)) => {
                format!("Heatmap: box + primitive tests per pixel, 0 (dark) to {scale} (light)")
            }
            (true, None) => "Heatmap: counting every pixel's tests…".to_owned(),
            (false, _) => status,
        };
        // One line, always: the image must not move when the status text changes.
        if !presenting {
            ui.horizontal(|ui| {
                let mut on = state.show_heatmap;
                if ui
                    .checkbox(&mut on, "heatmap")
                    .on_hover_text("What each pixel's rays cost in the acceleration structure")
                    .changed()
                {
                    command_out = Some(Command::ShowHeatmap(on));
                }
                ui.add(egui::Label::new(status).truncate());
            });
        }
        let avail = ui.available_size() - Vec2::new(0.0, if presenting { 0.0 } else { 24.0 });
        let aspect = w as f32 / h as f32;
        let size = if avail.x / avail.y.max(1.0) > aspect {
            Vec2::new(avail.y * aspect, avail.y)
        } else {
            Vec2::new(avail.x, avail.x / aspect)
        };
        let (rect, response) = ui.allocate_exact_size(size.max(Vec2::splat(16.0)), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Render"));
        let uv = self.view_uv();
        let painter = ui.painter_at(rect);
        let heat = self.shown_heat(state).map(|h| &h.texture);
        match heat.or(self.texture.as_ref()) {
            Some(t) => {
                painter.image(t.id(), rect, uv, Color32::WHITE);
            }
            None => {
                painter.rect_filled(rect, 0.0, Color32::from_gray(40));
            }
        }
        // Screen position of an image point (in pixels of the full image).
        let to_screen = |px: f32, py: f32| {
            let t = Vec2::new(px / w as f32, py / h as f32);
            rect.min + (t - uv.min.to_vec2()) / uv.size() * rect.size()
        };
        let to_pixel = |p: Pos2| {
            let t = uv.min.to_vec2() + (p - rect.min) / rect.size() * uv.size();
            (t.x * w as f32, t.y * h as f32)
        };
        if let Some(pick) = &state.pick {
            let (x, y) = (pick.pixel.0 as f32, pick.pixel.1 as f32);
            let cell = Rect::from_min_max(to_screen(x, y), to_screen(x + 1.0, y + 1.0)).expand(2.0);
            painter.rect_stroke(
                cell.expand(1.0),
                0.0,
                Stroke::new(2.0, Color32::WHITE),
                egui::StrokeKind::Outside,
            );
            painter.rect_stroke(
                cell,
                0.0,
                Stroke::new(2.0, Color32::from_rgb(220, 40, 140)),
                egui::StrokeKind::Outside,
            );
            let hit = state.selected.and_then(|id| pick.tree().rays.get(id)).and_then(|r| r.hit.as_ref());
            if let Some((px, py)) = hit.and_then(|h| state.scene.camera.project(h.point)) {
                let at = to_screen(px as f32, py as f32);
                painter.circle_stroke(at, 6.0, Stroke::new(2.0, Color32::from_rgb(80, 200, 255)));
                painter.line_segment(
                    [at - Vec2::new(9.0, 0.0), at + Vec2::new(9.0, 0.0)],
                    Stroke::new(1.0, Color32::WHITE),
                );
                painter.line_segment(
                    [at - Vec2::new(0.0, 9.0), at + Vec2::new(0.0, 9.0)],
                    Stroke::new(1.0, Color32::WHITE),
                );
            }
        }

        // Zoom about the pointer, pan by dragging, pick by clicking.
        let mut command = command_out;
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0
                && let Some(p) = response.hover_pos()
            {
                let before = uv.min.to_vec2() + (p - rect.min) / rect.size() * uv.size();
                self.zoom = (self.zoom * (scroll * 0.004).exp()).clamp(1.0, 64.0);
                let after_size = Vec2::splat(1.0 / self.zoom);
                self.center = before - ((p - rect.min) / rect.size() - Vec2::splat(0.5)) * after_size;
            }
        }
        if response.dragged() {
            self.center -= response.drag_delta() / rect.size() * uv.size();
        }
        if response.double_clicked() {
            self.zoom = 1.0;
            self.center = Vec2::splat(0.5);
        }
        let half = 0.5 / self.zoom;
        self.center = self.center.clamp(Vec2::splat(half), Vec2::splat(1.0 - half));
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let (px, py) = to_pixel(p);
            if px >= 0.0 && py >= 0.0 && (px as u32) < w && (py as u32) < h {
                command = Some(Command::PickPixel(px as u32, py as u32));
            }
        }
        let hover = response
            .hover_pos()
            .map(to_pixel)
            .filter(|(x, y)| *x >= 0.0 && *y >= 0.0 && *x < w as f32 && *y < h as f32);
        let readout = match (hover, &self.image) {
            (Some((x, y)), Some(img)) => {
                let d = self.divisor.max(1);
                let c = img
                    .get((x as u32 / d).min(img.width - 1), (y as u32 / d).min(img.height - 1))
                    .unwrap_or(Color::ZERO);
                // Over the heatmap, what it shows: the pixel's tests.
                match self.shown_heat(state).and_then(|h| h.costs.get(x as u32, y as u32)) {
                    Some(cost) => format!(
                        "pixel ({}, {}): {} tests ({} boxes, {} primitives)   zoom {:.1}×",
                        x as u32,
                        y as u32,
                        cost.tests(),
                        cost.boxes_tested,
                        cost.primitives_tested,
                        self.zoom
                    ),
                    None => format!(
                        "pixel ({}, {}): ({:.3}, {:.3}, {:.3})   zoom {:.1}×",
                        x as u32, y as u32, c.x, c.y, c.z, self.zoom
                    ),
                }
            }
            _ => format!(
                "zoom {:.1}× (scroll to zoom, drag to pan, double-click to reset, click to trace)",
                self.zoom
            ),
        };
        if !presenting {
            ui.add(egui::Label::new(egui::RichText::new(readout).monospace()).truncate());
        }
        command
    }
}
