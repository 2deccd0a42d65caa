//! The lecture's slide layout: the render beside the diagram.

use super::canvas::Canvas;
use super::draw::BACKGROUND;
use crate::Image;
use glam::DVec2;
use tiny_skia::Pixmap;

/// The render (scaled to the diagram's height, the pixel marked) to the left of the diagram.
pub(super) fn beside(image: &Image, pixel: [u32; 2], diagram: &Pixmap) -> Option<Pixmap> {
    let render = image.to_pixmap()?;
    let scale = f64::from(diagram.height()) / f64::from(render.height());
    let rw = (f64::from(render.width()) * scale).round() as u32;
    let mut out = Canvas::new(rw + diagram.width(), diagram.height(), BACKGROUND)?;
    place_render(&mut out, &render, pixel, DVec2::ZERO, scale);
    out.pixmap.draw_pixmap(
        rw as i32,
        0,
        diagram.as_ref(),
        &tiny_skia::PixmapPaint::default(),
        tiny_skia::Transform::identity(),
        None,
    );
    Some(out.pixmap)
}

/// Draws `render` with its top-left corner at `origin`, magnified by `scale` with crisp
/// (nearest) pixels, and rings `pixel` so that a class sees which pixel is explained.
pub(crate) fn place_render(c: &mut Canvas, render: &Pixmap, pixel: [u32; 2], origin: DVec2, scale: f64) {
    let t = tiny_skia::Transform::from_row(
        scale as f32,
        0.0,
        0.0,
        scale as f32,
        origin.x as f32,
        origin.y as f32,
    );
    let paint = tiny_skia::PixmapPaint { quality: tiny_skia::FilterQuality::Nearest, ..Default::default() };
    c.pixmap.draw_pixmap(0, 0, render.as_ref(), &paint, t, None);
    let at = origin + DVec2::new((f64::from(pixel[0]) + 0.5) * scale, (f64::from(pixel[1]) + 0.5) * scale);
    let r = (scale * 0.5).max(6.0);
    c.circle(at, r + 6.0, None, Some(([255, 255, 255, 255], 4.0)));
    c.circle(at, r + 6.0, None, Some(([220, 40, 140, 255], 2.0)));
    c.line(at - DVec2::new(r + 16.0, 0.0), at - DVec2::new(r + 8.0, 0.0), [220, 40, 140, 255], 2.0, None);
    c.line(at + DVec2::new(r + 8.0, 0.0), at + DVec2::new(r + 16.0, 0.0), [220, 40, 140, 255], 2.0, None);
}
