//! What the samples of a pixel share: insets with the sample positions in the pixel and
//! the lens points, and the other samples' rays drawn faintly behind the shown one (the
//! [`OtherSamples`] layer).

use super::canvas::{Canvas, TextBox};
use super::draw::INK;
use super::layer::{Context, Layer};
use super::legend::{Area, SCALE_CORNERS, corner};
use crate::geometry::RayKind;
use crate::raytree::{PixelTrace, RayTree};
use glam::{DVec2, DVec3};

/// Draws [`other_samples`] when the diagram is of a pixel with several samples.
pub(super) struct OtherSamples;

impl Layer for OtherSamples {
    fn draw(&self, ctx: &mut Context<'_>) {
        let Some(trace) = ctx.pixel.filter(|t| t.samples.len() > 1) else { return };
        let (frame, plane) = (ctx.frame, ctx.plane);
        other_samples(ctx.canvas, trace, ctx.tree, &|p| frame.pixel_of(plane.project(p)), &|o, d| {
            frame
                .exit(plane.project(o), DVec2::new(d.dot(plane.u), d.dot(plane.v)))
                .map(|e| frame.pixel_of(e))
        });
    }
}

/// The other samples' primary rays (to their first hit or the edge) and every sample's
/// shadow rays to area lights, faint, so the spread of soft shadows and of the lens shows.
fn other_samples(
    c: &mut Canvas,
    trace: &PixelTrace,
    shown: &RayTree,
    px: &dyn Fn(DVec3) -> DVec2,
    to_edge: &dyn Fn(DVec3, DVec3) -> Option<DVec2>,
) {
    for t in trace.samples.iter().filter(|t| t.sample.camera.index != shown.sample.camera.index) {
        if let Some(r) = t.rays.first() {
            let end = r.hit.as_ref().map(|h| px(h.point)).or_else(|| to_edge(r.origin, r.direction));
            if let Some(end) = end {
                c.line(px(r.origin), end, [40, 40, 48, 45], 1.0, None);
            }
        }
    }
    for t in &trace.samples {
        for lp in &t.sample.light_points {
            if let Some(r) = t.rays.get(lp.ray).filter(|r| r.kind == RayKind::Shadow) {
                let color = if r.hit.is_some() { [205, 40, 40, 60] } else { [222, 150, 0, 70] };
                c.line(px(r.origin), px(lp.point), color, 1.0, None);
            }
        }
    }
}

/// Insets: the pixel square with every sample's position (the shown one ringed) and, for a
/// lens, the lens disk with every lens point. Returns the area taken.
pub(super) fn sample_insets(
    c: &mut Canvas,
    trace: &PixelTrace,
    shown: &RayTree,
    view: Area,
    keep: super::legend::Keep<'_>,
    taken: Area,
    font: f32,
) -> Area {
    let side = (view.3.min(view.2) * 0.22).clamp(70.0, 170.0);
    let lens = trace.samples.iter().any(|t| t.sample.camera.lens.is_some());
    let title_h = f64::from(font) * 1.6;
    let w = if lens { side * 2.0 + 30.0 } else { side + 20.0 };
    let h = side + title_h + 16.0;
    let (x, y, _, _) = corner(view, w, h, keep, Some(taken), SCALE_CORNERS);
    c.rect(x as f32, y as f32, w as f32, h as f32, [255, 255, 255, 235]);
    c.reserve(TextBox { x: x as f32, y: y as f32, w: w as f32, h: h as f32 });
    let title = format!("{} {} samples", trace.samples.len(), trace.sampler.name());
    c.text(
        (x + 10.0) as f32,
        (y + 4.0) as f32,
        &c.fit(&title, font * 0.9, (w - 20.0) as f32),
        font * 0.9,
        INK,
    );
    let top = y + title_h + 6.0;
    // The pixel, with its samples.
    let (px0, py0) = (x + 10.0, top);
    c.polygon(
        &[
            DVec2::new(px0, py0),
            DVec2::new(px0 + side, py0),
            DVec2::new(px0 + side, py0 + side),
            DVec2::new(px0, py0 + side),
        ],
        [246, 246, 250, 255],
        ([120, 120, 140, 255], 1.5),
    );
    for t in &trace.samples {
        let p = t.sample.camera.position;
        let at = DVec2::new(px0 + p[0] * side, py0 + p[1] * side);
        c.circle(at, 2.5, Some([40, 40, 48, 255]), None);
        if t.sample.camera.index == shown.sample.camera.index {
            c.circle(at, 6.0, None, Some(([220, 40, 140, 255], 2.0)));
        }
    }
    if lens {
        let centre = DVec2::new(x + 20.0 + side * 1.5, top + side / 2.0);
        c.circle(centre, side / 2.0, Some([246, 246, 250, 255]), Some(([120, 120, 140, 255], 1.5)));
        for t in &trace.samples {
            if let Some(l) = t.sample.camera.lens {
                let at = centre + DVec2::new(l[0], -l[1]) * (side / 2.0);
                c.circle(at, 2.5, Some([30, 100, 220, 255]), None);
                if t.sample.camera.index == shown.sample.camera.index {
                    c.circle(at, 6.0, None, Some(([220, 40, 140, 255], 2.0)));
                }
            }
        }
    }
    (x, y, w, h)
}
