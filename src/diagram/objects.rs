//! The objects: each one's cut by the cross-section plane, filled with a tint of its
//! material's colour, and its name.

use super::draw::{FAINT, INK, srgb};
use super::layer::{Context, Layer};
use super::section::Section;
use crate::Color;
use glam::DVec2;

/// Draws each object's cut (a disk, a line across the view, a segment or a polygon) and
/// queues its label; an object the plane misses is left to the legend.
pub(super) struct Objects;

impl Layer for Objects {
    fn draw(&self, ctx: &mut Context<'_>) {
        let (frame, scene, font) = (ctx.frame, ctx.scene, ctx.font);
        let c = &mut *ctx.canvas;
        for (i, (s, o)) in ctx.sections.iter().zip(scene.objects.iter()).enumerate() {
            let m = &scene.materials[o.material];
            let tint = srgb(m.color * 0.5 + Color::splat(0.45));
            let fill = [tint[0], tint[1], tint[2], if m.transparency > 0.0 { 90 } else { 200 }];
            let outline = if m.reflective > 0.0 && m.transparency == 0.0 {
                ([90, 90, 110, 255], 3.0)
            } else {
                (INK, 1.5)
            };
            let label_at = match s {
                Section::Circle { center, radius } => {
                    let c0 = frame.pixel_of(*center);
                    c.circle(c0, radius * frame.scale, Some(fill), Some(outline));
                    Some(c0 + DVec2::new(0.0, -radius * frame.scale * 0.75))
                }
                Section::Line { point, direction } => {
                    // The part of the infinite line inside the view, wherever its anchor
                    // point lies (a floor's nearest point is often off view while the floor
                    // crosses it); a line that misses the view has no label.
                    if let Some((a, b)) = frame.chord(*point, *direction) {
                        c.line(frame.pixel_of(a), frame.pixel_of(b), outline.0, 2.0, None);
                        Some(frame.pixel_of((a * 0.15 + b * 0.85).clamp(frame.min, frame.max)))
                    } else {
                        None
                    }
                }
                Section::Segment(a, b) => {
                    c.line(frame.pixel_of(*a), frame.pixel_of(*b), outline.0, 3.0, None);
                    Some(frame.pixel_of((*a + *b) * 0.5))
                }
                Section::Polygon(p) => {
                    let q: Vec<DVec2> = p.iter().map(|x| frame.pixel_of(*x)).collect();
                    c.polygon(&q, fill, outline);
                    Some(q.iter().copied().sum::<DVec2>() / q.len() as f64)
                }
                Section::Missed { .. } => None,
            };
            if let Some(at) = label_at {
                c.queue_label(at, &scene.object_label(i).replace('\'', ""), font, FAINT, 5);
            }
        }
    }
}
