//! A tiny-skia pixmap with the drawing helpers the diagram needs: lines, dashes, circles,
//! arrows and text labels that avoid each other.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use glam::DVec2;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform};

/// An RGBA colour for drawing.
pub type Rgba = [u8; 4];

/// The embedded label font (Ubuntu Light, as shipped with egui).
fn font() -> Option<FontRef<'static>> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).ok()
}

/// Where text goes relative to its anchor.
#[derive(Debug, Clone, Copy)]
pub struct TextBox {
    /// Top-left corner.
    pub x: f32,
    /// Top edge.
    pub y: f32,
    /// Width.
    pub w: f32,
    /// Height.
    pub h: f32,
}

impl TextBox {
    fn overlaps(&self, o: &TextBox) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }
}

/// A label waiting to be placed.
struct Queued {
    anchor: DVec2,
    text: String,
    size: f32,
    color: Rgba,
    priority: u8,
}

/// The drawing surface.
pub struct Canvas {
    /// The pixels.
    pub pixmap: Pixmap,
    font: Option<FontRef<'static>>,
    placed: Vec<TextBox>,
    queue: Vec<Queued>,
}

fn paint(color: Rgba) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(color[0], color[1], color[2], color[3]);
    p.anti_alias = true;
    p
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgba) -> Option<Canvas> {
        let mut pixmap = Pixmap::new(width, height)?;
        pixmap.fill(tiny_skia::Color::from_rgba8(background[0], background[1], background[2], background[3]));
        Some(Canvas { pixmap, font: font(), placed: Vec::new(), queue: Vec::new() })
    }

    /// A polyline; `dash` is an on/off pattern in pixels.
    pub fn polyline(&mut self, pts: &[DVec2], color: Rgba, width: f32, dash: Option<&[f32]>) {
        let mut pb = PathBuilder::new();
        let Some(first) = pts.first() else { return };
        pb.move_to(first.x as f32, first.y as f32);
        for p in &pts[1..] {
            pb.line_to(p.x as f32, p.y as f32);
        }
        let Some(path) = pb.finish() else { return };
        let mut stroke = Stroke { width, ..Stroke::default() };
        stroke.line_cap = tiny_skia::LineCap::Round;
        if let Some(d) = dash {
            stroke.dash = StrokeDash::new(d.to_vec(), 0.0);
        }
        self.pixmap.stroke_path(&path, &paint(color), &stroke, Transform::identity(), None);
    }

    /// A straight line.
    pub fn line(&mut self, a: DVec2, b: DVec2, color: Rgba, width: f32, dash: Option<&[f32]>) {
        self.polyline(&[a, b], color, width, dash);
    }

    /// A circle, filled and/or stroked.
    pub fn circle(&mut self, c: DVec2, r: f64, fill: Option<Rgba>, stroke: Option<(Rgba, f32)>) {
        let Some(path) = PathBuilder::from_circle(c.x as f32, c.y as f32, r.max(0.5) as f32) else { return };
        if let Some(f) = fill {
            self.pixmap.fill_path(&path, &paint(f), FillRule::Winding, Transform::identity(), None);
        }
        if let Some((s, w)) = stroke {
            self.pixmap.stroke_path(
                &path,
                &paint(s),
                &Stroke { width: w, ..Stroke::default() },
                Transform::identity(),
                None,
            );
        }
    }

    /// A closed polygon.
    pub fn polygon(&mut self, pts: &[DVec2], fill: Rgba, stroke: (Rgba, f32)) {
        let mut pb = PathBuilder::new();
        let Some(first) = pts.first() else { return };
        pb.move_to(first.x as f32, first.y as f32);
        for p in &pts[1..] {
            pb.line_to(p.x as f32, p.y as f32);
        }
        pb.close();
        let Some(path) = pb.finish() else { return };
        self.pixmap.fill_path(&path, &paint(fill), FillRule::Winding, Transform::identity(), None);
        self.pixmap.stroke_path(
            &path,
            &paint(stroke.0),
            &Stroke { width: stroke.1, ..Stroke::default() },
            Transform::identity(),
            None,
        );
    }

    /// A filled rectangle.
    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, fill: Rgba) {
        if let Some(r) = Rect::from_xywh(x, y, w.max(0.5), h.max(0.5)) {
            self.pixmap.fill_rect(r, &paint(fill), Transform::identity(), None);
        }
    }

    /// An arrow from `a` to `b` with a head of `head` pixels.
    pub fn arrow(&mut self, a: DVec2, b: DVec2, color: Rgba, width: f32, head: f64) {
        self.line(a, b, color, width, None);
        let d = (b - a).normalize_or_zero();
        if d == DVec2::ZERO {
            return;
        }
        let side = d.perp() * head * 0.45;
        let base = b - d * head;
        self.polygon(&[b, base + side, base - side], color, (color, 1.0));
    }

    /// The arc of radius `r` around `c` from direction `a` to direction `b` (pixel space),
    /// the short way round.
    pub fn arc(&mut self, c: DVec2, r: f64, a: DVec2, b: DVec2, color: Rgba, width: f32) {
        let (a0, b0) = (a.to_angle(), b.to_angle());
        let mut sweep = b0 - a0;
        if sweep > std::f64::consts::PI {
            sweep -= std::f64::consts::TAU;
        } else if sweep < -std::f64::consts::PI {
            sweep += std::f64::consts::TAU;
        }
        let pts: Vec<DVec2> =
            (0..=24).map(|i| c + DVec2::from_angle(a0 + sweep * f64::from(i) / 24.0) * r).collect();
        self.polyline(&pts, color, width, None);
    }

    /// Width and height of `text` at `size` pixels.
    pub fn measure(&self, text: &str, size: f32) -> (f32, f32) {
        let Some(font) = &self.font else { return (0.0, 0.0) };
        let f = font.as_scaled(PxScale::from(size));
        let mut w = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                w += f.kern(p, id);
            }
            w += f.h_advance(id);
            prev = Some(id);
        }
        (w, f.ascent() - f.descent())
    }

    /// `text` cut short with an ellipsis so that it is at most `max` pixels wide.
    pub fn fit(&self, text: &str, size: f32, max: f32) -> String {
        if self.measure(text, size).0 <= max {
            return text.to_owned();
        }
        let mut cut = text.to_owned();
        while !cut.is_empty() && self.measure(&format!("{cut}…"), size).0 > max {
            cut.pop();
        }
        cut.push('…');
        cut
    }

    /// Draws `text` with its top-left corner at `(x, y)`.
    pub fn text(&mut self, x: f32, y: f32, text: &str, size: f32, color: Rgba) {
        let Some(font) = self.font.clone() else { return };
        let f = font.as_scaled(PxScale::from(size));
        let (width, height) = (self.pixmap.width() as i32, self.pixmap.height() as i32);
        let mut caret = x;
        let mut prev = None;
        let baseline = y + f.ascent();
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                caret += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(PxScale::from(size), point(caret, baseline));
            caret += f.h_advance(id);
            prev = Some(id);
            let Some(outline) = font.outline_glyph(glyph) else { continue };
            let bounds = outline.px_bounds();
            let pixels = self.pixmap.pixels_mut();
            outline.draw(|gx, gy, coverage| {
                let px = bounds.min.x as i32 + gx as i32;
                let py = bounds.min.y as i32 + gy as i32;
                if px < 0 || py < 0 || px >= width || py >= height {
                    return;
                }
                let a = coverage.clamp(0.0, 1.0) * f32::from(color[3]) / 255.0;
                let dst = &mut pixels[(py * width + px) as usize];
                let mix = |d: u8, s: u8| (f32::from(d) * (1.0 - a) + f32::from(s) * a).round() as u8;
                // The canvas is opaque, so premultiplied and straight colours coincide.
                if let Some(c) = tiny_skia::PremultipliedColorU8::from_rgba(
                    mix(dst.red(), color[0]),
                    mix(dst.green(), color[1]),
                    mix(dst.blue(), color[2]),
                    255,
                ) {
                    *dst = c;
                }
            });
        }
    }

    /// Queues a label, to be placed by [`Canvas::place_labels`] after all geometry is drawn so
    /// that no line crosses a label; lower `priority` values are placed first.
    pub fn queue_label(&mut self, anchor: DVec2, text: &str, size: f32, color: Rgba, priority: u8) {
        self.queue.push(Queued { anchor, text: text.to_owned(), size, color, priority });
    }

    /// Places the queued labels, most important first; a label with no free spot is left out
    /// rather than drawn over another.
    pub fn place_labels(&mut self) {
        let mut queue = std::mem::take(&mut self.queue);
        queue.sort_by_key(|q| q.priority); // stable: equal priorities keep their order
        for q in queue {
            self.label(q.anchor, &q.text, q.size, q.color);
        }
    }

    /// Reserves a box so that later labels avoid it.
    pub fn reserve(&mut self, b: TextBox) {
        self.placed.push(b);
    }

    /// Places a label near `anchor`, trying eight positions around it and taking the first
    /// that overlaps no earlier label; drawn on a pale plate so it stays legible over rays.
    /// Returns false (and draws nothing) if every position is taken.
    pub fn label(&mut self, anchor: DVec2, text: &str, size: f32, color: Rgba) -> bool {
        let (w, h) = self.measure(text, size);
        let (ax, ay) = (anchor.x as f32, anchor.y as f32);
        let gap = 6.0;
        // Eight spots around the anchor, then the same eight twice and four times as far.
        let ring = |gap: f32| {
            [
                (ax + gap, ay - h - gap),
                (ax + gap, ay + gap),
                (ax - w - gap, ay - h - gap),
                (ax - w - gap, ay + gap),
                (ax - w / 2.0, ay - h - 2.0 * gap),
                (ax - w / 2.0, ay + 2.0 * gap),
                (ax + 2.0 * gap, ay - h / 2.0),
                (ax - w - 2.0 * gap, ay - h / 2.0),
            ]
        };
        let candidates: Vec<(f32, f32)> = [gap, 2.0 * gap, 4.0 * gap].into_iter().flat_map(ring).collect();
        let (cw, ch) = (self.pixmap.width() as f32, self.pixmap.height() as f32);
        for (x, y) in candidates {
            let b = TextBox { x: x - 2.0, y: y - 1.0, w: w + 4.0, h: h + 2.0 };
            if b.x < 0.0 || b.y < 0.0 || b.x + b.w > cw || b.y + b.h > ch {
                continue;
            }
            if self.placed.iter().any(|p| p.overlaps(&b)) {
                continue;
            }
            self.rect(b.x, b.y, b.w, b.h, [255, 255, 255, 200]);
            self.text(x, y, text, size, color);
            self.placed.push(b);
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_label_never_lands_on_another() {
        let mut c = Canvas::new(300, 200, [255; 4]).unwrap();
        let anchor = DVec2::new(150.0, 100.0);
        let mut placed = 0;
        for i in 0..30 {
            if c.label(anchor, &format!("label number {i}"), 14.0, [0, 0, 0, 255]) {
                placed += 1;
            }
        }
        // Twenty-four candidate spots around one anchor: some labels must be refused.
        assert!((1..=24).contains(&placed), "{placed}");
        for (i, a) in c.placed.iter().enumerate() {
            for b in &c.placed[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
            }
        }
    }

    #[test]
    fn text_is_drawn_with_the_embedded_font() {
        let mut c = Canvas::new(120, 40, [255; 4]).unwrap();
        let (w, h) = c.measure("θi = 12°", 16.0);
        assert!(w > 30.0 && h > 10.0, "{w} x {h}");
        c.text(4.0, 4.0, "θi = 12°", 16.0, [0, 0, 0, 255]);
        let dark = c.pixmap.pixels().iter().filter(|p| p.red() < 128).count();
        assert!(dark > 20, "only {dark} dark pixels");
    }
}
