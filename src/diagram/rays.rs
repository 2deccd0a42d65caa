//! The rays, in spawn order, as far as the step has revealed them: each as an arrow in its
//! kind's colour (dashed when it is a shadow ray, is blocked or leaves the plane), with its
//! hit, the surface normal there, its `t`, the angles and Fresnel weights of a split and,
//! once it has returned, a swatch of its colour.

use super::DrawnRay;
use super::canvas::{Rgba, TextBox};
use super::draw::{BLOCKED, FAINT, INK, kind_color, ray_end, srgb};
use super::layer::{Context, Layer};
use crate::geometry::RayKind;
use crate::raytree::RayRecord;
use glam::{DVec2, DVec3};

/// The dashes of a shadow ray that reaches its light (the legend draws its swatch alike).
pub(super) const SHADOW_DASH: &[f32] = &[7.0, 4.0];
/// The dots of a blocked shadow ray.
pub(super) const BLOCKED_DASH: &[f32] = &[3.0, 4.0];
/// The long dashes of a ray drawn as its projection because it leaves the plane.
pub(super) const OFF_PLANE_DASH: &[f32] = &[10.0, 5.0];

/// The halo of the ray being worked on at this step.
const HIGHLIGHT: Rgba = [255, 214, 64, 170];
/// The halo of the ray selected in the app.
const SELECTED: Rgba = [80, 200, 255, 150];
/// Angles and Fresnel weights.
const ANGLE: Rgba = [120, 40, 160, 255];

/// Draws every ray the step has spawned, in spawn order, and records where each went in
/// [`Context::drawn`].
pub(super) struct Rays;

impl Layer for Rays {
    fn draw(&self, ctx: &mut Context<'_>) {
        let tree = ctx.tree;
        // Shadow rays to one light all leave the plane by about as much: the note is given
        // once per light (and for the ray being worked on).
        let mut noted_lights = Vec::new();
        for r in &tree.rays {
            if ctx.progress.spawned[r.id] {
                let (start, end) = draw_ray(ctx, r, &mut noted_lights);
                ctx.drawn.push(DrawnRay { id: r.id, start, end });
            }
        }
    }
}

/// Draws ray `r` with its labels; returns where it starts and ends as drawn, in output
/// pixels. `noted_lights` holds the lights whose shadow rays' off-plane note was given.
fn draw_ray(ctx: &mut Context<'_>, r: &RayRecord, noted_lights: &mut Vec<usize>) -> (DVec2, DVec2) {
    let (scene, tree, plane, frame, progress) = (ctx.scene, ctx.tree, ctx.plane, ctx.frame, ctx.progress);
    let (tolerance, font) = (ctx.tolerance, ctx.font);
    let selected = ctx.options.selected == Some(r.id);
    let c = &mut *ctx.canvas;
    let start = frame.pixel_of(plane.project(r.origin));
    let dir2 = DVec2::new(r.direction.dot(plane.u), r.direction.dot(plane.v));
    let end3 = ray_end(scene, r);
    let full_end = match end3 {
        Some(e) => frame.pixel_of(plane.project(e)),
        None => frame.exit(plane.project(r.origin), dir2).map_or(start, |e| frame.pixel_of(e)),
    };
    let resolved = progress.resolved[r.id];
    // Before its hit is known, a ray is drawn as a short arrow in its direction.
    let end = if resolved { full_end } else { start + (full_end - start).clamp_length_max(60.0) };
    let off_plane = [Some(r.origin), end3]
        .iter()
        .flatten()
        .map(|p| plane.distance(*p).abs())
        .fold(plane.normal.dot(r.direction).abs() * if end3.is_none() { 1.0 } else { 0.0 }, f64::max);
    let leaves = off_plane > tolerance;
    let blocked = r.kind == RayKind::Shadow && progress.tested[r.id] && r.hit.is_some();
    let color = if blocked { BLOCKED } else { kind_color(r.kind) };
    let width = if r.kind == RayKind::Shadow { 1.6 } else { 2.4 };
    if selected {
        c.line(start, end, SELECTED, width + 12.0, None);
    }
    if progress.current == Some(r.id) {
        c.line(start, end, HIGHLIGHT, width + 8.0, None);
    }
    let dash: Option<&[f32]> = match (blocked, leaves, r.kind) {
        (true, _, _) => Some(BLOCKED_DASH),
        (_, true, _) => Some(OFF_PLANE_DASH),
        (_, _, RayKind::Shadow) => Some(SHADOW_DASH),
        _ => None,
    };
    if dash.is_some() || !resolved {
        c.line(start, end, color, width, dash);
        if !resolved {
            c.arrow(start, end, color, width, 12.0);
        }
    } else {
        c.arrow(start, end, color, width, 11.0);
    }
    if !resolved {
        return (start, end);
    }
    let mid = start + (end - start) * 0.5;
    // The labels of the ray being worked on come first; the rest as room allows.
    // The ray being worked on comes first, then Fresnel weights and angles, then t values,
    // then notes on projections.
    let current = progress.current == Some(r.id);
    let rank = |base: u8| if current { 2 } else { base };
    let repeated = r.kind == RayKind::Shadow
        && !current
        && r.light.is_some_and(|l| {
            let seen = noted_lights.contains(&l);
            noted_lights.push(l);
            seen
        });
    if leaves && !repeated {
        c.queue_label(
            mid,
            &format!("#{} (projected, {:.2} off plane)", r.id, off_plane),
            font * 0.9,
            color,
            rank(7),
        );
    }
    if let Some(hit) = &r.hit {
        c.circle(end, 4.0, Some(color), None);
        if r.kind != RayKind::Shadow {
            let n2 = DVec2::new(hit.normal.dot(plane.u), -hit.normal.dot(plane.v));
            if n2.length() > 0.2 {
                c.arrow(end, end + n2.normalize() * 34.0, [110, 110, 120, 255], 1.4, 8.0);
            }
            c.queue_label(mid, &format!("#{} t={:.2}", r.id, hit.t), font * 0.9, color, rank(5));
        } else if blocked {
            c.queue_label(end, &format!("blocked, t={:.2}", hit.t), font * 0.9, BLOCKED, rank(5));
        }
    }
    // (Arcs of a degree or two are invisible: the label with the numbers says it all.)
    let visible_angle = r.fresnel.is_some_and(|f| f.cos_i < 2f64.to_radians().cos());
    if let (Some(_), Some(hit), false, true) =
        (r.fresnel.filter(|_| progress.split[r.id]), &r.hit, leaves, visible_angle)
    {
        // The angles of Snell's law, seen true because the ray lies in the plane.
        let flat = |v: DVec3| DVec2::new(v.dot(plane.u), -v.dot(plane.v));
        let n = flat(hit.normal).normalize_or_zero();
        if n != DVec2::ZERO {
            c.line(end - n * 48.0, end + n * 48.0, FAINT, 1.2, Some(&[3.0, 3.0]));
            let incoming = flat(-r.direction).normalize_or_zero();
            c.arc(end, 30.0, n, incoming, ANGLE, 1.6);
            c.queue_label(end + (n + incoming).normalize_or_zero() * 40.0, "θi", font * 0.9, ANGLE, rank(3));
            let refracted =
                tree.children(r.id).find(|k| k.kind == RayKind::Refracted && progress.spawned[k.id]);
            if let Some(k) = refracted.filter(|k| plane.normal.dot(k.direction).abs() < 1e-6) {
                let t = flat(k.direction).normalize_or_zero();
                c.arc(end, 30.0, -n, t, ANGLE, 1.6);
                c.queue_label(end + (t - n).normalize_or_zero() * 40.0, "θt", font * 0.9, ANGLE, rank(3));
            }
        }
    }
    if let Some(f) = r.fresnel.filter(|_| progress.split[r.id]) {
        let theta = |cos: f64| cos.clamp(-1.0, 1.0).acos().to_degrees();
        let text = if f.total_internal_reflection {
            format!("θi={:.1}° TIR: R=1", theta(f.cos_i))
        } else {
            format!(
                "θi={:.1}° θt={:.1}° R={:.3} T={:.3}",
                theta(f.cos_i),
                theta(f.cos_t.unwrap_or(1.0)),
                f.reflectance,
                f.transmittance
            )
        };
        c.queue_label(end, &text, font * 0.9, ANGLE, rank(3));
    }
    if progress.returned[r.id] && r.kind != RayKind::Shadow {
        // A swatch of the returned colour at the ray's start.
        let at = start + (end - start).normalize_or_zero() * 30.0;
        c.rect(at.x as f32 - 7.0, at.y as f32 - 7.0, 14.0, 14.0, INK);
        c.rect(at.x as f32 - 6.0, at.y as f32 - 6.0, 12.0, 12.0, srgb(r.color));
        c.reserve(TextBox { x: at.x as f32 - 7.0, y: at.y as f32 - 7.0, w: 14.0, h: 14.0 });
    }
    (start, end)
}
