//! A tiny-skia pixmap with the drawing helpers the diagram needs: lines, dashes, circles,
//! arrows and text labels that avoid each other.

use super::clip::{self, ClipRect, Disc};
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use glam::DVec2;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform};

/// An RGBA colour for drawing.
pub type Rgba = [u8; 4];

/// One of the embedded typefaces (as shipped with egui).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Face {
    /// Ubuntu Light: labels and prose.
    #[default]
    Sans,
    /// Hack: code and numbers set apart.
    Mono,
}

fn font(face: Face) -> Option<FontRef<'static>> {
    FontRef::try_from_slice(match face {
        Face::Sans => epaint_default_fonts::UBUNTU_LIGHT,
        Face::Mono => epaint_default_fonts::HACK_REGULAR,
    })
    .ok()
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
    mono: Option<FontRef<'static>>,
    placed: Vec<TextBox>,
    queue: Vec<Queued>,
    /// What paths are clipped to: the canvas and a margin.
    clip: ClipRect,
}

/// Labels of this priority or less important are thinned where they crowd.
pub const CROWD_PRIORITY: u8 = 3;
/// How many such labels may sit about one point.
pub const CROWD_LIMIT: usize = 3;

/// How far past the canvas edges paths are kept, in pixels. Ordinary drawings (a sphere
/// partly out of view, a shadow ray from a hit several canvas widths off the edge) lie
/// inside and reach tiny-skia untouched, pixel for pixel; what is left after clipping stays
/// well within the range tiny-skia's `f32` rasterises accurately.
const CLIP_MARGIN: f64 = 16384.0;

/// How far the chords standing for a huge circle's edge may stray from it, in pixels.
const ARC_TOLERANCE: f64 = 0.1;

/// The path through `pts`, closed if `closed`; `None` for fewer than two points.
fn path_of(pts: &[DVec2], closed: bool) -> Option<tiny_skia::Path> {
    let (first, rest) = pts.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x as f32, first.y as f32);
    for p in rest {
        pb.line_to(p.x as f32, p.y as f32);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

fn paint(color: Rgba) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(color[0], color[1], color[2], color[3]);
    p.anti_alias = true;
    p
}

/// Adds glyph `c` to a line of text `w` pixels wide whose last glyph is `prev`: the kerning
/// between them, then `c`'s advance. `measure` and `fit` both sum widths this way, in this
/// order, so their widths agree to the bit.
fn advance<F: Font, S: ScaleFont<F>>(f: &S, w: &mut f32, prev: &mut Option<ab_glyph::GlyphId>, c: char) {
    let id = f.glyph_id(c);
    if let Some(p) = *prev {
        *w += f.kern(p, id);
    }
    *w += f.h_advance(id);
    *prev = Some(id);
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgba) -> Option<Canvas> {
        let mut pixmap = crate::image::try_pixmap(width, height)?;
        pixmap.fill(tiny_skia::Color::from_rgba8(background[0], background[1], background[2], background[3]));
        let clip = ClipRect::around(f64::from(width), f64::from(height), CLIP_MARGIN);
        Some(Canvas {
            pixmap,
            font: font(Face::Sans),
            mono: font(Face::Mono),
            placed: Vec::new(),
            queue: Vec::new(),
            clip,
        })
    }

    /// A polyline; `dash` is an on/off pattern in pixels. Clipped to the view first, the
    /// dashes keeping their phase.
    pub fn polyline(&mut self, pts: &[DVec2], color: Rgba, width: f32, dash: Option<&[f32]>) {
        for run in clip::polyline(pts, &self.clip) {
            let Some(path) = path_of(&run.points, false) else { continue };
            let mut stroke = Stroke { width, ..Stroke::default() };
            stroke.line_cap = tiny_skia::LineCap::Round;
            if let Some(d) = dash {
                let period = f64::from(d.iter().sum::<f32>());
                let phase = if period > 0.0 { (run.offset % period) as f32 } else { 0.0 };
                stroke.dash = StrokeDash::new(d.to_vec(), phase);
            }
            self.pixmap.stroke_path(&path, &paint(color), &stroke, Transform::identity(), None);
        }
    }

    /// A straight line.
    pub fn line(&mut self, a: DVec2, b: DVec2, color: Rgba, width: f32, dash: Option<&[f32]>) {
        self.polyline(&[a, b], color, width, dash);
    }

    /// A circle, filled and/or stroked; one far larger than the view is drawn as the part of
    /// it inside the view.
    pub fn circle(&mut self, c: DVec2, r: f64, fill: Option<Rgba>, stroke: Option<(Rgba, f32)>) {
        let r = r.max(0.5);
        let path = match clip::circle(c, r, &self.clip, ARC_TOLERANCE) {
            Disc::Whole => PathBuilder::from_circle(c.x as f32, c.y as f32, r as f32),
            Disc::Clipped(outline) => path_of(&outline, true),
        };
        if let Some(path) = path {
            self.fill_and_stroke(&path, fill, stroke);
        }
    }

    /// A closed polygon, clipped to the view.
    pub fn polygon(&mut self, pts: &[DVec2], fill: Rgba, stroke: (Rgba, f32)) {
        if let Some(path) = path_of(&clip::polygon(pts, &self.clip), true) {
            self.fill_and_stroke(&path, Some(fill), Some(stroke));
        }
    }

    fn fill_and_stroke(&mut self, path: &tiny_skia::Path, fill: Option<Rgba>, stroke: Option<(Rgba, f32)>) {
        if let Some(f) = fill {
            self.pixmap.fill_path(path, &paint(f), FillRule::Winding, Transform::identity(), None);
        }
        if let Some((s, w)) = stroke {
            let stroke = Stroke { width: w, ..Stroke::default() };
            self.pixmap.stroke_path(path, &paint(s), &stroke, Transform::identity(), None);
        }
    }

    /// A filled rectangle, clipped to the view.
    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, fill: Rgba) {
        let (w, h) = (w.max(0.5), h.max(0.5));
        if !(x.is_finite() && y.is_finite() && w.is_finite() && h.is_finite()) {
            return;
        }
        let (lo, hi) =
            (DVec2::new(f64::from(x), f64::from(y)), DVec2::new(f64::from(x + w), f64::from(y + h)));
        let r = if self.clip.contains(lo) && self.clip.contains(hi) {
            Rect::from_xywh(x, y, w, h)
        } else {
            let (lo, hi) = (lo.clamp(self.clip.min, self.clip.max), hi.clamp(self.clip.min, self.clip.max));
            Rect::from_ltrb(lo.x as f32, lo.y as f32, hi.x as f32, hi.y as f32)
        };
        if let Some(r) = r.filter(|r| r.width() > 0.0 && r.height() > 0.0) {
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

    /// Width and height of `text` at `size` pixels. Text wider than the canvas is measured
    /// only until it is: the width is then more than the canvas's, not necessarily the text's.
    pub fn measure(&self, text: &str, size: f32) -> (f32, f32) {
        self.measure_in(Face::Sans, text, size)
    }

    fn face(&self, face: Face) -> Option<&FontRef<'static>> {
        match face {
            Face::Sans => self.font.as_ref(),
            Face::Mono => self.mono.as_ref(),
        }
    }

    /// [`Canvas::measure`] in typeface `face`.
    pub fn measure_in(&self, face: Face, text: &str, size: f32) -> (f32, f32) {
        let Some(font) = self.face(face) else { return (0.0, 0.0) };
        let f = font.as_scaled(PxScale::from(size));
        let limit = self.pixmap.width() as f32;
        let mut w = 0.0;
        let mut prev = None;
        for c in text.chars() {
            if w > limit {
                break;
            }
            advance(&f, &mut w, &mut prev, c);
        }
        (w, f.ascent() - f.descent())
    }

    /// `text` cut short with an ellipsis so that it is at most `max` pixels wide: the longest
    /// prefix that fits with the ellipsis, found in one pass over the prefix widths (which
    /// stops once they are well past `max`).
    pub fn fit(&self, text: &str, size: f32, max: f32) -> String {
        self.fit_in(Face::Sans, text, size, max)
    }

    /// [`Canvas::fit`] in typeface `face`.
    pub fn fit_in(&self, face: Face, text: &str, size: f32, max: f32) -> String {
        let Some(font) = self.face(face) else { return text.to_owned() };
        let f = font.as_scaled(PxScale::from(size));
        let ellipsis = f.glyph_id('…');
        // Kerning never takes back this much, so no longer prefix can fit.
        let hopeless = max + 4.0 * size;
        // The prefix `text[..end]` is `w` wide and ends in glyph `prev`.
        let mut w = 0.0;
        let mut prev = None;
        let mut best = 0; // the longest prefix that fits with the ellipsis; "" if none does
        let mut fits = |end: usize, w: f32, prev: Option<ab_glyph::GlyphId>| {
            // Summed in the order `measure` sums, so this is the width of `prefix…`.
            if w + prev.map_or(0.0, |p| f.kern(p, ellipsis)) + f.h_advance(ellipsis) <= max {
                best = end;
            }
        };
        for (i, c) in text.char_indices() {
            fits(i, w, prev);
            if w > hopeless {
                break;
            }
            advance(&f, &mut w, &mut prev, c);
        }
        if w <= max {
            return text.to_owned();
        }
        if w <= hopeless {
            fits(text.len(), w, prev);
        }
        let mut cut = text.get(..best).unwrap_or_default().to_owned();
        cut.push('…');
        cut
    }

    /// Draws `text` with its top-left corner at `(x, y)`; glyphs past the right edge of the
    /// canvas are not even laid out.
    pub fn text(&mut self, x: f32, y: f32, text: &str, size: f32, color: Rgba) {
        self.text_in(Face::Sans, x, y, text, size, color);
    }

    /// [`Canvas::text`] in typeface `face`; returns the caret after the text.
    pub fn text_in(&mut self, face: Face, x: f32, y: f32, text: &str, size: f32, color: Rgba) -> f32 {
        let Some(font) = self.face(face).cloned() else { return x };
        let (width, height) = (self.pixmap.width() as i32, self.pixmap.height() as i32);
        // A glyph reaches at most an em or so beyond its box; allow two.
        let reach = 2.0 * size;
        let visible = x.is_finite() && y + reach > 0.0 && y - reach < height as f32 && size > 0.0;
        if !visible || !size.is_finite() {
            return x;
        }
        let f = font.as_scaled(PxScale::from(size));
        let mut caret = x;
        let mut prev = None;
        let baseline = y + f.ascent();
        for c in text.chars() {
            if caret - reach > width as f32 {
                break;
            }
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                caret += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(PxScale::from(size), point(caret, baseline));
            caret += f.h_advance(id);
            prev = Some(id);
            if caret + reach < 0.0 {
                continue;
            }
            let Some(outline) = font.outline_glyph(glyph) else { continue };
            self.blend_glyph(&outline, color);
        }
        caret
    }

    /// Blends a glyph's coverage into the pixels, in `color`.
    fn blend_glyph(&mut self, outline: &ab_glyph::OutlinedGlyph, color: Rgba) {
        let (width, height) = (self.pixmap.width() as i32, self.pixmap.height() as i32);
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

    /// Queues a label, to be placed by [`Canvas::place_labels`] after all geometry is drawn so
    /// that no line crosses a label; lower `priority` values are placed first.
    pub fn queue_label(&mut self, anchor: DVec2, text: &str, size: f32, color: Rgba, priority: u8) {
        self.queue.push(Queued { anchor, text: text.to_owned(), size, color, priority });
    }

    /// Places the queued labels, most important first; a label with no free spot is left out
    /// rather than drawn over another. Where labels crowd about one point (many rays meeting
    /// at a near-normal hit), at most [`CROWD_LIMIT`] of the less important ones
    /// (priority [`CROWD_PRIORITY`] or more) are placed there, and a faint `+N` says how
    /// many were left out.
    pub fn place_labels(&mut self) {
        let mut queue = std::mem::take(&mut self.queue);
        queue.sort_by_key(|q| q.priority); // stable: equal priorities keep their order
        let mut anchors: Vec<DVec2> = Vec::new();
        // Clusters of left-out labels: where, how many, at what size.
        let mut hidden: Vec<(DVec2, usize, f32)> = Vec::new();
        for q in queue {
            let radius = f64::from(q.size) * 4.0;
            let crowded = q.priority >= CROWD_PRIORITY
                && anchors.iter().filter(|a| (**a - q.anchor).length() < radius).count() >= CROWD_LIMIT;
            if !crowded && self.label(q.anchor, &q.text, q.size, q.color) {
                anchors.push(q.anchor);
            } else if q.priority >= CROWD_PRIORITY && q.anchor.is_finite() {
                match hidden.iter_mut().find(|(at, _, _)| (*at - q.anchor).length() < radius) {
                    Some(cluster) => cluster.1 += 1,
                    None => hidden.push((q.anchor, 1, q.size)),
                }
            }
        }
        for (at, n, size) in hidden {
            self.label(at, &format!("+{n}"), size * 0.85, [130, 130, 140, 255]);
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
        if !(anchor.is_finite() && w.is_finite() && h.is_finite()) {
            return false;
        }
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

    /// The original quadratic `fit`, as the reference for the one-pass one.
    fn fit_by_popping(c: &Canvas, text: &str, size: f32, max: f32) -> String {
        if c.measure(text, size).0 <= max {
            return text.to_owned();
        }
        let mut cut = text.to_owned();
        while !cut.is_empty() && c.measure(&format!("{cut}…"), size).0 > max {
            cut.pop();
        }
        cut.push('…');
        cut
    }

    #[test]
    fn fit_cuts_a_million_characters_short_without_measuring_them_all() {
        let c = Canvas::new(800, 100, [255; 4]).unwrap();
        let long: String = "Wavy ray, AV kerning θ° ".chars().cycle().take(1_000_000).collect();
        let cut = c.fit(&long, 14.0, 300.0);
        assert!(cut.ends_with('…'), "{cut}");
        assert!(c.measure(&cut, 14.0).0 <= 300.0);
        assert!(long.starts_with(cut.trim_end_matches('…')));
        assert!((20..200).contains(&cut.chars().count()), "{cut}");
        assert_eq!(c.fit("short", 14.0, 300.0), "short");
        assert_eq!(c.fit("", 14.0, 300.0), "");
    }

    #[test]
    fn fit_gives_what_the_quadratic_fit_gave() {
        let c = Canvas::new(800, 100, [255; 4]).unwrap();
        let texts = [
            "plane: plane of incidence: eye, primary ray and normal at the first hit",
            "AVAVAV To Ty",
            "…",
            "é",
        ];
        for text in texts {
            for max in [0.0, 5.0, 12.5, 40.0, 100.0, 333.3, 1000.0] {
                for size in [11.0, 18.0] {
                    assert_eq!(
                        c.fit(text, size, max),
                        fit_by_popping(&c, text, size, max),
                        "{text} {max} {size}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_million_character_text_draws_as_its_visible_start_does() {
        let long: String = "label ".chars().cycle().take(1_000_000).collect();
        let mut a = Canvas::new(300, 40, [255; 4]).unwrap();
        a.text(4.0, 4.0, &long, 16.0, [0, 0, 0, 255]);
        let mut b = Canvas::new(300, 40, [255; 4]).unwrap();
        b.text(4.0, 4.0, &long[..200], 16.0, [0, 0, 0, 255]);
        assert!(a.pixmap.data() == b.pixmap.data());
        assert!(a.measure(&long, 16.0).0 > 300.0);
    }

    #[test]
    fn nothing_is_drawn_at_a_non_finite_place() {
        let mut c = Canvas::new(100, 60, [255; 4]).unwrap();
        assert!(!c.label(DVec2::new(f64::NAN, 10.0), "x", 14.0, [0, 0, 0, 255]));
        c.text(f32::NAN, 10.0, "nan", 14.0, [0, 0, 0, 255]);
        c.line(DVec2::new(f64::NAN, 0.0), DVec2::new(50.0, 50.0), [0, 0, 0, 255], 3.0, None);
        c.circle(DVec2::new(50.0, f64::INFINITY), 10.0, Some([0, 0, 0, 255]), None);
        c.polygon(
            &[DVec2::NAN, DVec2::new(1.0, 1.0), DVec2::new(9.0, 1.0)],
            [0, 0, 0, 255],
            ([0, 0, 0, 255], 1.0),
        );
        c.rect(f32::NAN, 0.0, 10.0, 10.0, [0, 0, 0, 255]);
        assert!(c.pixmap.pixels().iter().all(|p| p.red() == 255), "something was drawn");
    }

    #[test]
    fn shapes_far_larger_than_the_canvas_are_drawn_clipped() {
        let mut c = Canvas::new(200, 100, [255; 4]).unwrap();
        // The canvas inside a huge disc, and the edge of another crossing it.
        c.circle(DVec2::new(100.0, 50.0), 3e9, Some([250, 0, 0, 255]), Some(([0; 4], 2.0)));
        assert!(c.pixmap.pixels().iter().all(|p| p.red() == 250 && p.green() == 0));
        c.circle(DVec2::new(100.0, 50.0 + 1e10), 1e10, Some([0, 0, 250, 255]), Some(([0, 0, 0, 255], 2.0)));
        let blue = |p: &&tiny_skia::PremultipliedColorU8| p.blue() == 250 && p.red() == 0;
        let below = c.pixmap.pixels()[200 * 60..].iter().filter(blue).count();
        let above = c.pixmap.pixels()[..200 * 40].iter().filter(blue).count();
        assert!(below == 200 * 40 && above == 0, "{below} {above}");
        // Lines and dashes reaching 1e9 pixels off the canvas, a huge triangle.
        let (far_l, far_r) = (DVec2::new(-1e9, 20.0), DVec2::new(1e9, 25.0));
        c.line(far_l, far_r, [0, 0, 0, 255], 2.0, Some(&[3.0, 4.0]));
        c.arrow(DVec2::new(20.0, 80.0), DVec2::new(3e9, -7e8), [0, 0, 0, 255], 2.0, 10.0);
        c.polygon(&[far_l, far_r, DVec2::new(0.0, 1e12)], [0, 250, 0, 255], ([0, 0, 0, 255], 1.5));
        assert!(
            c.pixmap.pixels()[200 * 99..].iter().all(|p| p.green() == 250),
            "the triangle covers the bottom"
        );
    }
}
