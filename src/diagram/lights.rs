//! The lights: a sun-yellow disk at each light's position, an area light's rectangle or
//! sphere projected onto the plane, and a label saying how far off the plane it is.

use super::draw::{INK, srgb};
use super::layer::{Context, Layer};
use crate::Color;
use crate::light::LightArea;

/// Draws every light of the scene, with its area (if any) and its label.
pub(super) struct Lights;

impl Layer for Lights {
    fn draw(&self, ctx: &mut Context<'_>) {
        let (frame, plane, scene, font) = (ctx.frame, ctx.plane, ctx.scene, ctx.font);
        for (i, l) in scene.lights.iter().enumerate() {
            let at = ctx.px(l.position);
            let d = plane.distance(l.position);
            let col = srgb(l.color.clamp(Color::ZERO, Color::ONE) * 0.6 + Color::splat(0.4));
            match l.area {
                LightArea::Rect { u, v } => {
                    let corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
                        .map(|(a, b)| ctx.px(l.position + u * a + v * b));
                    ctx.canvas.polygon(&corners, [255, 236, 140, 200], (col, 2.0));
                }
                LightArea::Sphere { radius } => {
                    ctx.canvas.circle(at, radius * frame.scale, Some([255, 236, 140, 200]), Some((col, 2.0)))
                }
                LightArea::Point => {}
            }
            ctx.canvas.circle(at, 9.0, Some([255, 220, 60, 255]), Some((col, 3.0)));
            let off =
                if d.abs() > ctx.tolerance { format!(" ({:.2} off plane)", d.abs()) } else { String::new() };
            let name = scene.light_label(i);
            ctx.canvas.queue_label(at, &format!("{name}{off}"), font, INK, 1);
        }
    }
}
