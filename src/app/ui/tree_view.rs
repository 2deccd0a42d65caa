//! The ray tree panel: a collapsible tree of rays and every number of the selected one.

use crate::app::state::{AppState, Command};
use crate::diagram::kind_color;
use crate::raytree::{RayRecord, RayTree};
use crate::{Color, Scene};

/// The diagram's colour of a ray kind, with the primary ray's near-black lifted so that it
/// reads on a dark panel.
fn color32(kind: crate::geometry::RayKind, dark: bool) -> egui::Color32 {
    let [r, g, b, _] = kind_color(kind);
    if dark && kind == crate::geometry::RayKind::Primary {
        return egui::Color32::from_gray(225);
    }
    egui::Color32::from_rgb(r, g, b)
}

/// The one-line title of a ray in the tree.
pub fn ray_title(scene: &Scene, r: &RayRecord) -> String {
    let what = match (&r.hit, r.kind) {
        (Some(h), crate::geometry::RayKind::Shadow) => {
            format!("blocked by {} t={:.3}", scene.object_label(h.object.index), h.t)
        }
        (None, crate::geometry::RayKind::Shadow) => {
            format!("reaches {}", scene.light_label(r.light.unwrap_or(0)))
        }
        (Some(h), _) => format!("t={:.3} {}", h.t, scene.object_label(h.object.index)),
        (None, _) => "miss".into(),
    };
    format!("#{} {} {what}", r.id, r.kind.name())
}

pub(super) fn show(state: &AppState, ui: &mut egui::Ui) -> Option<Command> {
    ui.heading("Ray tree");
    decisions(state, ui);
    let Some(pick) = &state.pick else {
        ui.label("Click a pixel of the render to see its rays.");
        return None;
    };
    let tree = pick.tree();
    ui.label(format!("pixel ({}, {}): color {}", pick.pixel.0, pick.pixel.1, rgb(pick.trace.color)));
    let mut command = None;
    let count = pick.trace.samples.len();
    if count > 1 {
        ui.label(format!("the average of {count} {} samples", pick.trace.sampler.name()));
        let mut k = pick.sample;
        if ui.add(egui::Slider::new(&mut k, 0..=count - 1).text("sample")).changed() {
            command = Some(Command::SelectSample(k));
        }
        let v = &tree.sample.camera;
        let mut values = format!("at ({:.3}, {:.3}) in the pixel", v.position[0], v.position[1]);
        if let Some(l) = v.lens {
            values.push_str(&format!(", lens ({:.3}, {:.3})", l[0], l[1]));
        }
        if let Some(t) = v.time {
            values.push_str(&format!(", time {t:.3}"));
        }
        if !tree.sample.light_points.is_empty() {
            values.push_str(&format!(", {} light point(s)", tree.sample.light_points.len()));
        }
        ui.label(format!("{values}: color {}", rgb(tree.color)));
    }
    if let Some(a) = &pick.trace.sampling {
        let error = a.std_error.map_or("not estimated".to_string(), |e| format!("{e:.4}"));
        ui.label(format!(
            "adaptive: {} of at most {} samples; stopped: {} (standard error {error}, tolerance {})",
            a.samples,
            a.limit,
            a.stop.name().replace('_', " "),
            crate::limits::fmt_number(a.tolerance)
        ));
    }
    if tree.truncated {
        ui.colored_label(
            egui::Color32::RED,
            format!("{} rays were not recorded (cap {})", tree.unrecorded_rays, tree.ray_cap),
        );
    }
    let height = ui.available_height();
    // Both ways: a deep tree's titles scroll sideways rather than widen the panel, which
    // would move the render under the pointer.
    let scroll = || egui::ScrollArea::both().auto_shrink([false, true]);
    let known = Known::of(state, tree);
    if known.is_some() {
        ui.label(egui::RichText::new("Predict first: the rays still to come are hidden.").italics());
    }
    scroll().id_salt("tree-scroll").max_height(height * 0.55).show(ui, |ui| {
        if let Some(root) = tree.rays.first() {
            node(state, tree, known.as_ref(), root, ui, &mut command);
        }
    });
    ui.separator();
    scroll().id_salt("details-scroll").show(ui, |ui| {
        if let Some(r) = state.selected.and_then(|id| tree.rays.get(id)) {
            details(&state.scene, tree, r, ui);
        }
    });
    command
}

/// While a prediction waits for its guess, what the tree may show without giving the
/// answer away: the rays the log has reached by the current step, and the hits and misses
/// known by then.
struct Known {
    reached: Vec<bool>,
    resolved: Vec<bool>,
}

impl Known {
    fn of(state: &AppState, tree: &RayTree) -> Option<Known> {
        state.prediction.as_ref().filter(|p| p.guess.is_none())?;
        let mut known =
            Known { reached: vec![false; tree.rays.len()], resolved: vec![false; tree.rays.len()] };
        for e in tree.events.iter().take(state.step) {
            let id = e.ray();
            if let Some(r) = known.reached.get_mut(id) {
                *r = true;
            }
            if matches!(e, crate::Event::Hit { .. } | crate::Event::Miss { .. })
                && let Some(r) = known.resolved.get_mut(id)
            {
                *r = true;
            }
        }
        Some(known)
    }
}

fn node(
    state: &AppState,
    tree: &RayTree,
    known: Option<&Known>,
    r: &RayRecord,
    ui: &mut egui::Ui,
    command: &mut Option<Command>,
) {
    let dark = ui.visuals().dark_mode;
    let text = match known {
        Some(k) if !k.resolved.get(r.id).copied().unwrap_or(false) => {
            format!("#{} {} …", r.id, r.kind.name())
        }
        _ => ray_title(&state.scene, r),
    };
    let title = egui::RichText::new(text).color(color32(r.kind, dark));
    let selected = state.selected == Some(r.id);
    let children: Vec<&RayRecord> = tree
        .children(r.id)
        .filter(|c| known.is_none_or(|k| k.reached.get(c.id).copied().unwrap_or(false)))
        .collect();
    if children.is_empty() {
        if ui.selectable_label(selected, title).clicked() {
            *command = Some(Command::SelectRay(r.id));
        }
        return;
    }
    let id = ui.make_persistent_id(("ray-node", r.id));
    egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, true)
        .show_header(ui, |ui| {
            if ui.selectable_label(selected, title).clicked() {
                *command = Some(Command::SelectRay(r.id));
            }
        })
        .body(|ui| {
            for child in children {
                node(state, tree, known, child, ui, command);
            }
        });
}

/// A colour as lessons print it: 4 decimals, never `-0.0000`.
fn rgb(c: Color) -> String {
    crate::lesson::placeholder::vector(c)
}

/// A point or direction as lessons print it: 4 decimals, never `-0.0000` (a component of
/// -1e-17 is rounding, not a sign worth showing).
fn vec(v: glam::DVec3) -> String {
    crate::lesson::placeholder::vector(v)
}

fn details(scene: &Scene, tree: &RayTree, r: &RayRecord, ui: &mut egui::Ui) {
    ui.strong(ray_title(scene, r));
    egui::Grid::new("ray-details").num_columns(2).striped(true).show(ui, |ui| {
        let mut row = |k: &str, v: String| {
            ui.label(k);
            ui.label(v);
            ui.end_row();
        };
        row("kind", r.kind.name().into());
        row("depth", r.depth.to_string());
        row("parent", r.parent.map_or("-".into(), |p| format!("#{p}")));
        row("origin", vec(r.origin));
        row("direction", vec(r.direction));
        row("weight", format!("{:.5}", r.weight));
        match &r.hit {
            Some(h) => {
                row("t", format!("{:.5}", h.t));
                row("object", scene.object_label(h.object.index));
                row("hit point", vec(h.point));
                row("normal", vec(h.normal));
                row(
                    "side",
                    if h.front_face { "outside (front face)".into() } else { "inside (back face)".into() },
                );
            }
            None => row("hit", "none".into()),
        }
        if let Some(l) = r.light {
            row("light", scene.light_label(l));
        }
        if let Some(f) = &r.fresnel {
            row("n1 / n2", format!("{} / {}", f.n1, f.n2));
            row(
                "cos θi / cos θt",
                format!("{:.5} / {}", f.cos_i, f.cos_t.map_or("- (TIR)".into(), |c| format!("{c:.5}"))),
            );
            row("R / T", format!("{:.5} / {:.5}", f.reflectance, f.transmittance));
            row("total internal refl.", f.total_internal_reflection.to_string());
        }
        for (_, light, n_dot_l) in
            tree.events.iter().filter_map(crate::raytree::Event::light_behind).filter(|b| b.0 == r.id)
        {
            row("light behind", format!("{} (n·l = {n_dot_l:.4}): no shadow ray", scene.light_label(light)));
        }
        if let Some(local) = r.local {
            row("local colour", rgb(local));
        }
        row("returned colour", rgb(r.color));
        row("stopped", r.stop.map_or("spawned children".into(), |s| s.name().into()));
        row("cost", r.cost.describe());
    });
}

/// "What rayscope decided" for the scene: the structure, the Whitted path or sampling, the
/// sampled dimensions, uniform or adaptive sampling and the methods, each with its reason.
fn decisions(state: &AppState, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("What rayscope decided").id_salt("decisions").default_open(false).show(
        ui,
        |ui| {
            for d in state.scene.decisions() {
                ui.label(egui::RichText::new(format!("{}: {}", d.topic, d.choice)).strong());
                ui.label(egui::RichText::new(d.why).small());
            }
        },
    );
}

#[cfg(test)]
mod tests {
    /// The details print no `-0.0000`: a normal of `(-1, -0, -1e-17)` reads `(-1.0000,
    /// 0.0000, 0.0000)`, as lessons print it.
    #[test]
    fn details_show_no_negative_zero() {
        assert_eq!(super::vec(glam::DVec3::new(-1.0, -0.0, -1e-17)), "(-1.0000, 0.0000, 0.0000)");
        assert_eq!(super::rgb(glam::DVec3::new(0.5, -0.00001, 0.25)), "(0.5000, 0.0000, 0.2500)");
    }
}
