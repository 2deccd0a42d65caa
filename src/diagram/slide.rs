//! The lecture's slide layout: the render beside the diagram.

use super::canvas::Canvas;
use super::draw::BACKGROUND;
use crate::Image;
use glam::DVec2;
use tiny_skia::Pixmap;

/// The render (scaled to the diagram's height, the pixel marked) to the left of the diagram.
pub(super) fn beside(image: &Image, pixel: [u32; 2], diagram: &Pixmap) -> Option<Pixmap> {
    let scale = f64::from(diagram.height()) / f64::from(image.height.max(1));
    // At least a pixel wide: a render far taller than wide is still shown.
    let rw = ((f64::from(image.width) * scale).round() as u32).max(1);
    let mut out = Canvas::new(rw + diagram.width(), diagram.height(), BACKGROUND)?;
    place_image(&mut out, image, pixel, DVec2::ZERO, scale)?;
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

/// Draws the render `image` as [`place_render`] does. One shrunk to fit (`scale` below 1)
/// is shrunk as it is made a pixmap, so that a large render is never copied whole; `None`
/// if the memory for the pixmap cannot be had.
pub(crate) fn place_image(
    c: &mut Canvas,
    image: &Image,
    pixel: [u32; 2],
    origin: DVec2,
    scale: f64,
) -> Option<()> {
    if scale >= 1.0 {
        place_render(c, &image.to_pixmap()?, pixel, origin, scale);
        return Some(());
    }
    let (w, h) = (f64::from(image.width) * scale, f64::from(image.height) * scale);
    let small = image.to_pixmap_shrunk((w.round() as u32).max(1), (h.round() as u32).max(1))?;
    let at = tiny_skia::Transform::from_translate(origin.x as f32, origin.y as f32);
    c.pixmap.draw_pixmap(0, 0, small.as_ref(), &tiny_skia::PixmapPaint::default(), at, None);
    ring(c, pixel, origin, scale);
    Some(())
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
    ring(c, pixel, origin, scale);
}

/// Rings `pixel` of a render drawn at `origin`, magnified by `scale`.
fn ring(c: &mut Canvas, pixel: [u32; 2], origin: DVec2, scale: f64) {
    let at = origin + DVec2::new((f64::from(pixel[0]) + 0.5) * scale, (f64::from(pixel[1]) + 0.5) * scale);
    let r = (scale * 0.5).max(6.0);
    c.circle(at, r + 6.0, None, Some(([255, 255, 255, 255], 4.0)));
    c.circle(at, r + 6.0, None, Some(([220, 40, 140, 255], 2.0)));
    c.line(at - DVec2::new(r + 16.0, 0.0), at - DVec2::new(r + 8.0, 0.0), [220, 40, 140, 255], 2.0, None);
    c.line(at + DVec2::new(r + 8.0, 0.0), at + DVec2::new(r + 16.0, 0.0), [220, 40, 140, 255], 2.0, None);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_render_far_taller_than_wide_still_has_a_column_beside_the_diagram() {
        let diagram = Pixmap::new(64, 64).expect("a pixmap");
        let slide = beside(&Image::new(1, 200), [0, 0], &diagram).expect("a slide");
        assert_eq!((slide.width(), slide.height()), (65, 64));
        // A large render shown small: the slide is as tall as the diagram, not the render.
        let slide = beside(&Image::new(3000, 2000), [10, 10], &diagram).expect("a slide");
        assert_eq!((slide.width(), slide.height()), (96 + 64, 64));
    }
}
