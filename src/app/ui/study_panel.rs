//! The Study panel: the study's fields and its Run button, the progress of a running study,
//! the chart of error against time (log–log, one series per method with its fitted slope,
//! the Pareto front marked), and the picked configuration's render beside its error image,
//! whose pixels tell their error under the pointer.

use super::RayscopeUi;
use crate::app::state::Command;
use crate::app::study::{StudyCommand, StudyResults, StudyStatus, chart};
use egui::{Color32, Pos2, Rect, RichText, Sense, Stroke, Vec2};
use egui_plot::{GridInput, GridMark, Line, LineStyle, MarkerShape, Plot, PlotPoint, Points};

/// Pointer distance (points) within which a click picks a chart point.
const PICK_RADIUS: f64 = 14.0;

/// One colour per method, in the order the methods are listed.
const PALETTE: [Color32; 6] = [
    Color32::from_rgb(220, 80, 60),
    Color32::from_rgb(60, 130, 220),
    Color32::from_rgb(40, 170, 90),
    Color32::from_rgb(200, 140, 20),
    Color32::from_rgb(150, 80, 200),
    Color32::from_rgb(20, 170, 180),
];

/// The picked configuration's two images, as textures.
struct Picked {
    /// The study version they were made for.
    version: u64,
    render: egui::TextureHandle,
    error: egui::TextureHandle,
}

/// What the panel keeps between frames besides the state: textures and where the chart
/// put its points.
#[derive(Default)]
pub(super) struct StudyView {
    picked: Option<Picked>,
    /// Where each row's point was drawn on screen in the last frame.
    pub(super) points_on_screen: Vec<Option<Pos2>>,
}

/// The panel.
pub(super) fn show(app: &mut RayscopeUi, ui: &mut egui::Ui) {
    let mut commands = Vec::new();
    // Rows wrap and fields narrow: in a small window the panel is narrow, and what is
    // wider than it would be hidden under the render.
    ui.horizontal_wrapped(|ui| {
        ui.heading("Study: speed against accuracy");
        if ui.small_button("Close").clicked() {
            commands.push(StudyCommand::Show(false));
        }
    });
    egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
        form(app, ui, &mut commands);
        status(app, ui);
        let study = &app.state.study;
        if let Some(results) = &study.results {
            if results.rows.is_empty() {
                ui.label(RichText::new("The chart fills in as configurations finish.").weak());
            } else {
                if let Some(i) = chart_ui(&mut app.study_view, results, study.selected, ui) {
                    commands.push(StudyCommand::Select(Some(i)));
                }
                picked_ui(&mut app.study_view, results, study.selected, study.version, ui);
                table(results, study.selected, ui, &mut commands);
            }
        }
    });
    for c in commands {
        app.dispatch(Command::Study(c));
    }
}

/// The fields, Run and Cancel.
fn form(app: &mut RayscopeUi, ui: &mut egui::Ui, commands: &mut Vec<StudyCommand>) {
    let running = app.state.study.is_running();
    let form = &mut app.state.study.form;
    // The field's width: what is left of the panel beside the labels, at most 300.
    let field = (ui.available_width() - 60.0).clamp(80.0, 300.0);
    egui::Grid::new("study-form").num_columns(2).spacing([8.0, 4.0]).show(ui, |ui| {
        let l = ui.label("vary");
        ui.add(egui::TextEdit::singleline(&mut form.vary).desired_width(field))
            .labelled_by(l.id)
            .on_hover_text(
                "AXIS=V1,V2,…: sampler (regular, random, stratified, sobol), accel (none, boxes, \
                 bvh, grid, wide, auto), max_depth (0 to 64) or cutoff (0 to 1)",
            );
        ui.end_row();
        let l = ui.label("spp");
        ui.add(egui::TextEdit::singleline(&mut form.spp).desired_width(field))
            .labelled_by(l.id)
            .on_hover_text("Samples per pixel to measure each method at, comma-separated");
        ui.end_row();
        ui.label("size");
        ui.horizontal_wrapped(|ui| {
            ui.set_max_width(field);
            ui.add(egui::DragValue::new(&mut form.width).range(1..=4096).suffix(" w"));
            ui.add(egui::DragValue::new(&mut form.height).range(1..=4096).suffix(" h"));
            ui.separator();
            let l = ui.label("runs");
            ui.add(egui::DragValue::new(&mut form.runs).range(1..=100))
                .labelled_by(l.id)
                .on_hover_text("Timed renders per configuration; the median time is kept");
            ui.separator();
            let l = ui.label("reference spp");
            let auto = crate::app::study::parse_spp(&form.spp)
                .map(|s| crate::app::study::default_reference_spp(&s))
                .unwrap_or(1024);
            ui.add(
                egui::TextEdit::singleline(&mut form.reference_spp)
                    .hint_text(format!("auto ({auto})"))
                    .desired_width(90.0),
            )
            .labelled_by(l.id)
            .on_hover_text("Stratified samples per pixel of the image every configuration is compared with");
        });
        ui.end_row();
    });
    ui.horizontal(|ui| {
        if ui.add_enabled(!running, egui::Button::new("Run study")).clicked() {
            commands.push(StudyCommand::Run);
        }
        let cancelling = app.state.study.status == StudyStatus::Cancelling;
        if ui
            .add_enabled(running && !cancelling, egui::Button::new("Cancel"))
            .on_hover_text("Stops after the render under way")
            .clicked()
        {
            commands.push(StudyCommand::Cancel);
        }
    });
}

/// Progress while running; what was measured once done; the error, in words.
fn status(app: &RayscopeUi, ui: &mut egui::Ui) {
    let study = &app.state.study;
    if let Some(p) = study.progress() {
        let text = format!("{}/{} configurations · {}", p.done, p.total, p.doing);
        ui.add(egui::ProgressBar::new(p.fraction).text(text));
    }
    if let Some(r) = &study.results {
        let plan = &r.plan;
        let what = match &study.status {
            StudyStatus::Finished => "done".to_string(),
            StudyStatus::Cancelled => "cancelled".to_string(),
            StudyStatus::Cancelling => "cancelling after the render under way…".to_string(),
            StudyStatus::Failed(_) => "stopped by an error".to_string(),
            StudyStatus::Running | StudyStatus::Idle => "running".to_string(),
        };
        ui.label(
            RichText::new(format!(
                "{} at {}×{}, varying {}: {} of {} configurations, reference {} spp ({what})",
                r.scene,
                plan.width,
                plan.height,
                r.axis.name(),
                r.rows.len(),
                plan.configurations(),
                plan.reference_spp
            ))
            .weak(),
        )
        .on_hover_text("Times are measured while the app runs: other work on the machine adds to them.");
    }
    if let Some(e) = &study.error {
        ui.colored_label(Color32::from_rgb(190, 30, 30), e);
    }
}

/// The grid spacer of a log axis (see [`chart::log_ticks`]).
fn log_spacer(input: GridInput) -> Vec<GridMark> {
    chart::log_ticks(input.bounds.0, input.bounds.1)
        .into_iter()
        .map(|t| GridMark { value: t.at, step_size: t.step })
        .collect()
}

/// The chart; returns the row a click picked.
fn chart_ui(
    view: &mut StudyView,
    results: &StudyResults,
    selected: Option<usize>,
    ui: &mut egui::Ui,
) -> Option<usize> {
    let rows = &results.rows;
    let methods: Vec<String> = results.plan.vary.values.iter().map(|v| v.label()).collect();
    let height = (ui.available_width() * 0.45).clamp(200.0, 300.0);
    let plot = Plot::new("study-chart")
        .height(height)
        .x_axis_label("time per render")
        .y_axis_label("RMSE against the reference")
        .x_grid_spacer(log_spacer)
        .y_grid_spacer(log_spacer)
        .x_axis_formatter(|m, _| chart::seconds(10f64.powf(m.value)))
        .y_axis_formatter(|m, _| chart::number(10f64.powf(m.value)))
        .label_formatter(|pos| {
            let (name, p) = match pos {
                egui_plot::HoverPosition::NearDataPoint { plot_name, position, .. } => (*plot_name, position),
                egui_plot::HoverPosition::Elsewhere { position } => ("", position),
            };
            let at = format!("{}, RMSE {}", chart::seconds(10f64.powf(p.x)), chart::number(10f64.powf(p.y)));
            // A configuration's own point says which it is.
            let row = rows.iter().find(|r| chart::point(r) == Some([p.x, p.y]));
            Some(match row {
                Some(r) if !name.is_empty() => format!("{} at {} spp: {at}", r.method, r.spp),
                _ => at,
            })
        });
    let response = plot.show(ui, |plot_ui| {
        for (i, method) in methods.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let fit = results.fits.iter().find(|f| &f.method == method);
            let points = chart::series(rows, method);
            if points.is_empty() {
                continue;
            }
            if let Some([a, b]) = fit.and_then(|f| chart::fit_line(rows, f)) {
                plot_ui.line(
                    Line::new(method.clone(), vec![a, b])
                        .id(("fit", i))
                        .color(color)
                        .width(1.5)
                        .style(LineStyle::dashed_loose()),
                );
            }
            plot_ui.points(Points::new(method.clone(), points).id(("points", i)).color(color).radius(4.5));
        }
        let front = chart::pareto_front(rows);
        if !front.is_empty() {
            let grey = Color32::from_gray(150);
            plot_ui.line(
                Line::new("Pareto front", front.clone())
                    .id("pareto-line")
                    .color(grey)
                    .width(1.0)
                    .allow_hover(false),
            );
            plot_ui.points(
                Points::new("Pareto front", front)
                    .id("pareto-points")
                    .allow_hover(false)
                    .color(grey)
                    .filled(false)
                    .radius(8.0)
                    .shape(MarkerShape::Circle),
            );
        }
        if let Some(p) = selected.and_then(|i| rows.get(i)).and_then(chart::point) {
            plot_ui.points(
                Points::new("", vec![p])
                    .id("picked")
                    .allow_hover(false)
                    .color(Color32::from_rgb(230, 40, 150))
                    .filled(false)
                    .radius(11.0)
                    .shape(MarkerShape::Square),
            );
        }
    });
    legend(ui, &methods, results);
    response.response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Study chart"));
    view.points_on_screen = results
        .chart_points()
        .into_iter()
        .map(|p| p.map(|[x, y]| response.transform.position_from_point(&PlotPoint::new(x, y))))
        .collect();
    if response.response.clicked()
        && let Some(at) = response.response.interact_pointer_pos()
    {
        let on_screen: Vec<Option<[f64; 2]>> =
            view.points_on_screen.iter().map(|p| p.map(|p| [f64::from(p.x), f64::from(p.y)])).collect();
        return chart::nearest(&on_screen, [f64::from(at.x), f64::from(at.y)], PICK_RADIUS);
    }
    None
}

/// The legend, under the chart rather than on it, where it would hide points: each
/// method's colour and fitted slopes, and the Pareto front's mark.
fn legend(ui: &mut egui::Ui, methods: &[String], results: &StudyResults) {
    let swatch = |ui: &mut egui::Ui, color: Color32, filled: bool| {
        let (rect, _) = ui.allocate_exact_size(Vec2::splat(14.0), Sense::hover());
        if filled {
            ui.painter().circle_filled(rect.center(), 4.5, color);
        } else {
            ui.painter().circle_stroke(rect.center(), 6.0, Stroke::new(1.0, color));
        }
    };
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("Log–log slopes of RMSE; dashed: the least-squares fit;").weak());
        swatch(ui, Color32::from_gray(150), false);
        ui.label(RichText::new("the Pareto front").weak());
    });
    for (i, method) in methods.iter().enumerate() {
        let Some(fit) = results.fits.iter().find(|f| &f.method == method) else { continue };
        ui.horizontal_wrapped(|ui| {
            swatch(ui, PALETTE[i % PALETTE.len()], true);
            ui.label(chart::legend(fit));
        });
    }
}

/// The picked configuration: its numbers, its render and its error image, side by side.
fn picked_ui(
    view: &mut StudyView,
    results: &StudyResults,
    selected: Option<usize>,
    version: u64,
    ui: &mut egui::Ui,
) {
    let picked = selected.and_then(|i| Some((i, results.measured.get(i)?, results.errors.get(i)?)));
    let Some((index, m, errors)) = picked else {
        ui.label(
            RichText::new("Click a point of the chart to see that configuration's render and error image.")
                .weak(),
        );
        return;
    };
    let row = &results.rows[index];
    ui.label(
        RichText::new(format!(
            "{} at {} spp: {}, RMSE {}, {} rays{}",
            row.method,
            row.spp,
            chart::seconds(row.time_s),
            chart::number(row.rmse),
            row.rays,
            if row.pareto { " · on the Pareto front" } else { "" }
        ))
        .strong(),
    );
    if view.picked.as_ref().is_none_or(|p| p.version != version) {
        let options = egui::TextureOptions::NEAREST;
        let render =
            ui.ctx().load_texture("study-render", super::render_view::to_color_image(&m.image), options);
        let error = ui.ctx().load_texture(
            "study-error",
            error_image(m.image.width, m.image.height, errors, results.error_scale),
            options,
        );
        view.picked = Some(Picked { version, render, error });
    }
    let Some(picked) = &view.picked else { return };
    let (w, h) = (results.plan.width, results.plan.height);
    // Side by side, and short enough to leave the chart in view.
    let aspect = w as f32 / h.max(1) as f32;
    let side = ((ui.available_width() - 12.0) / 2.0).min(180.0 * aspect).max(32.0);
    let size = Vec2::new(side, side / aspect);
    let mut hovered = None;
    let mut rects = Vec::new();
    ui.horizontal_top(|ui| {
        for (texture, label) in [(&picked.render, "Study render"), (&picked.error, "Study error image")] {
            ui.vertical(|ui| {
                let image = egui::Image::from_texture(egui::load::SizedTexture::from_handle(texture))
                    .fit_to_exact_size(size)
                    .sense(Sense::hover())
                    .alt_text(label);
                let response = ui.add(image);
                rects.push(response.rect);
                if let Some(p) = response.hover_pos() {
                    let t = (p - response.rect.min) / response.rect.size();
                    let (x, y) = ((t.x * w as f32).floor(), (t.y * h as f32).floor());
                    if x >= 0.0 && y >= 0.0 && (x as u32) < w && (y as u32) < h {
                        hovered = Some((x as u32, y as u32));
                    }
                }
                if label == "Study error image" {
                    colour_bar(ui, side, results.error_scale);
                }
            });
        }
    });
    if let Some((x, y)) = hovered {
        // The hovered pixel, marked on both images.
        for rect in &rects {
            let cell = rect.size() / Vec2::new(w as f32, h as f32);
            let min = rect.min + Vec2::new(x as f32, y as f32) * cell;
            let marked = Rect::from_min_size(min, cell).expand(1.0);
            ui.painter().rect_stroke(
                marked,
                0.0,
                Stroke::new(1.5, Color32::WHITE),
                egui::StrokeKind::Outside,
            );
        }
        let text = match results.pixel(index, x, y) {
            Some(p) => format!(
                "pixel ({x}, {y}): error {:.4} · render ({:.3}, {:.3}, {:.3}) · reference ({:.3}, {:.3}, {:.3})",
                p.error, p.render.x, p.render.y, p.render.z, p.reference.x, p.reference.y, p.reference.z
            ),
            None => format!("pixel ({x}, {y})"),
        };
        ui.label(RichText::new(text));
    } else {
        ui.label(RichText::new("Hover a pixel of either image to read its error.").weak());
    }
}

/// The error map coloured as the cost heatmap is, from 0 to `scale` (above: the top colour).
fn error_image(width: u32, height: u32, errors: &[f64], scale: f64) -> egui::ColorImage {
    let pixels = errors
        .iter()
        .map(|&e| {
            let [r, g, b] = crate::heatmap::colormap(e / scale);
            Color32::from_rgb(r, g, b)
        })
        .collect();
    egui::ColorImage::new([width as usize, height as usize], pixels)
}

/// A horizontal colour bar of the error image, from 0 to `scale`.
fn colour_bar(ui: &mut egui::Ui, width: f32, scale: f64) {
    let (rect, _) = ui.allocate_exact_size(Vec2::new(width, 10.0), Sense::hover());
    let steps = 64;
    for i in 0..steps {
        let t = i as f32 / steps as f32;
        let [r, g, b] = crate::heatmap::colormap(f64::from(t));
        let x0 = rect.left() + t * rect.width();
        let cell = Rect::from_min_max(
            Pos2::new(x0, rect.top()),
            Pos2::new(x0 + rect.width() / steps as f32 + 0.5, rect.bottom()),
        );
        ui.painter().rect_filled(cell, 0.0, Color32::from_rgb(r, g, b));
    }
    ui.painter().rect_stroke(rect, 0.0, Stroke::new(1.0, Color32::from_gray(90)), egui::StrokeKind::Outside);
    ui.horizontal(|ui| {
        ui.set_width(width);
        ui.label(RichText::new("0").small());
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            ui.label(RichText::new(format!("{}+", chart::number(scale))).small());
            ui.label(RichText::new("|error| per pixel (mean over R, G, B)").small().weak());
        });
    });
}

/// The numbers of every configuration; clicking a row picks it, as a click on its point does.
fn table(
    results: &StudyResults,
    selected: Option<usize>,
    ui: &mut egui::Ui,
    commands: &mut Vec<StudyCommand>,
) {
    egui::CollapsingHeader::new("Every configuration").default_open(false).show(ui, |ui| {
        egui::Grid::new("study-table").striped(true).show(ui, |ui| {
            for h in ["method", "spp", "time", "RMSE", "Pareto"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for (i, r) in results.rows.iter().enumerate() {
                if ui.selectable_label(selected == Some(i), r.method.as_str()).clicked() {
                    commands.push(StudyCommand::Select(Some(i)));
                }
                ui.label(r.spp.to_string());
                ui.label(chart::seconds(r.time_s));
                ui.label(chart::number(r.rmse));
                ui.label(if r.pareto { "yes" } else { "" });
                ui.end_row();
            }
        });
    });
}
