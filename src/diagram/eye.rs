//! The camera as the plane sees it: the eye, the image plane in front of it and the
//! traced pixel on the image plane.

use super::draw::INK;
use super::layer::{Context, Layer};

/// Draws the image plane (a bar across the view a little in front of the eye, as wide as
/// the field of view there), the pixel where the primary ray crosses it, and the eye.
pub(super) struct Eye;

impl Layer for Eye {
    fn draw(&self, ctx: &mut Context<'_>) {
        let (frame, plane, tree, font) = (ctx.frame, ctx.plane, ctx.tree, ctx.font);
        let eye = ctx.px(plane.origin);
        let cam = &ctx.scene.camera;
        let screen_dist = 0.09 * (frame.max.x - frame.min.x);
        let centre = plane.origin + cam.forward * screen_dist;
        let across = plane.v - plane.v.dot(cam.forward) * cam.forward;
        let half = screen_dist * (cam.fov_degrees.to_radians() * 0.5).tan();
        if let Some(across) = across.try_normalize() {
            let (a, b) = (ctx.px(centre - across * half), ctx.px(centre + across * half));
            ctx.canvas.line(a, b, [120, 120, 140, 255], 3.0, None);
        }
        if let Some(r0) = tree.rays.first() {
            let along = r0.direction.dot(cam.forward);
            if along > 0.0 {
                let at = ctx.px(r0.origin + r0.direction * (screen_dist / along));
                ctx.canvas.rect(at.x as f32 - 4.0, at.y as f32 - 4.0, 8.0, 8.0, [220, 40, 140, 255]);
                ctx.canvas.queue_label(
                    at,
                    &format!("pixel ({}, {})", tree.pixel[0], tree.pixel[1]),
                    font,
                    [180, 30, 110, 255],
                    0,
                );
            }
        }
        ctx.canvas.circle(eye, 7.0, Some(INK), None);
        ctx.canvas.queue_label(eye, "eye", font, INK, 0);
    }
}
