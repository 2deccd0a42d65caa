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
    let t = tiny_skia::Transform::from_scale(scale as f32, scale as f32);
    let paint = tiny_skia::PixmapPaint { quality: tiny_skia::FilterQuality::Nearest, ..Default::default() };
    out.pixmap.draw_pixmap(0, 0, render.as_ref(), &paint, t, None);
    out.pixmap.draw_pixmap(
        rw as i32,
        0,
        diagram.as_ref(),
        &tiny_skia::PixmapPaint::default(),
        tiny_skia::Transform::identity(),
        None,
    );
    let at = DVec2::new((f64::from(pixel[0]) + 0.5) * scale, (f64::from(pixel[1]) + 0.5) * scale);
    let r = (scale * 0.5).max(6.0);
    out.circle(at, r + 6.0, None, Some(([255, 255, 255, 255], 4.0)));
    out.circle(at, r + 6.0, None, Some(([220, 40, 140, 255], 2.0)));
    out.line(at - DVec2::new(r + 16.0, 0.0), at - DVec2::new(r + 8.0, 0.0), [220, 40, 140, 255], 2.0, None);
    out.line(at + DVec2::new(r + 8.0, 0.0), at + DVec2::new(r + 16.0, 0.0), [220, 40, 140, 255], 2.0, None);
    Some(out.pixmap)
}
