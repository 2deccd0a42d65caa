//! The legend (ray colours, plane, pixel, step) and the scale bar, placed in the corner
//! where they hide least of the drawing.

use super::canvas::{Canvas, Rgba, TextBox};
use super::draw::{BLOCKED, FAINT, INK, kind_color};
use super::frame::Frame;
use super::plane::CrossSection;
use crate::geometry::RayKind;
use crate::raytree::RayTree;
use glam::DVec2;

/// A pixel rectangle: left, top, width, height.
pub(super) type Area = (f64, f64, f64, f64);

/// Corners in order of preference: top-left first, for the legend.
pub(super) const LEGEND_CORNERS: [usize; 4] = [0, 1, 2, 3];
/// Bottom-right first, for the scale bar.
pub(super) const SCALE_CORNERS: [usize; 4] = [3, 2, 1, 0];

/// The corner of `area` for a `w × h` box that covers the fewest of `keep` and does not
/// overlap `taken`; the earliest of `order` on ties.
pub(super) fn corner(
    area: Area,
    w: f64,
    h: f64,
    keep: &[DVec2],
    taken: Option<Area>,
    order: [usize; 4],
) -> Area {
    let m = 8.0;
    let (x0, y0, aw, ah) = area;
    let corners = [
        (x0 + m, y0 + m),
        (x0 + aw - w - m, y0 + m),
        (x0 + m, y0 + ah - h - m),
        (x0 + aw - w - m, y0 + ah - h - m),
    ];
    let overlaps =
        |a: Area, b: Area| a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3;
    order
        .iter()
        .map(|&i| (corners[i].0, corners[i].1, w, h))
        .filter(|r| taken.is_none_or(|t| !overlaps(*r, t)))
        .min_by_key(|r| {
            keep.iter().filter(|p| p.x >= r.0 && p.x <= r.0 + r.2 && p.y >= r.1 && p.y <= r.1 + r.3).count()
        })
        .unwrap_or((x0 + m, y0 + m, w, h))
}

/// The legend's lines, measured (and cut short to fit a narrow view).
pub(super) struct Legend {
    lines: Vec<(Option<Rgba>, String)>,
    font: f32,
    /// Width in pixels.
    pub width: f64,
    /// Height in pixels.
    pub height: f64,
}

impl Legend {
    /// The legend of `step`; `missed` lists the objects the plane does not cut, with their
    /// distance from it.
    pub(super) fn new(
        c: &Canvas,
        view_width: f64,
        tree: &RayTree,
        plane: &CrossSection,
        step: usize,
        font: f32,
        missed: &[(String, f64)],
    ) -> Legend {
        let mut lines: Vec<(Option<Rgba>, String)> = vec![
            (
                None,
                format!(
                    "pixel ({}, {})   step {step} of {}",
                    tree.pixel[0],
                    tree.pixel[1],
                    tree.events.len()
                ),
            ),
            (Some(kind_color(RayKind::Primary)), "primary ray".into()),
            (Some(kind_color(RayKind::Shadow)), "shadow ray, reaches the light".into()),
            (Some(BLOCKED), "shadow ray, blocked".into()),
            (Some(kind_color(RayKind::Reflected)), "reflected ray".into()),
            (Some(kind_color(RayKind::Refracted)), "refracted ray".into()),
            (Some(FAINT), "dashed: projection of a ray leaving the plane".into()),
            (None, format!("plane: {}", plane.reason)),
        ];
        if !missed.is_empty() {
            let mut names: Vec<String> =
                missed.iter().take(4).map(|(n, d)| format!("{n} ({d:.2} away)")).collect();
            if missed.len() > 4 {
                names.push(format!("{} more", missed.len() - 4));
            }
            lines.push((None, format!("not cut by the plane: {}", names.join(", "))));
        }
        // Lines too long for a narrow view are cut short rather than run off the image.
        let max_text = (view_width as f32 - 60.0).max(40.0);
        for (_, text) in &mut lines {
            *text = c.fit(text, font, max_text);
        }
        let width = lines.iter().map(|(_, t)| c.measure(t, font).0).fold(0.0, f32::max) + 44.0;
        let height = font * 1.35 * lines.len() as f32 + 12.0;
        Legend { lines, font, width: f64::from(width), height: f64::from(height) }
    }

    /// Draws the legend in the corner of `area` that hides the fewest of `keep`; returns
    /// the rectangle it took.
    pub(super) fn draw(&self, c: &mut Canvas, area: Area, keep: &[DVec2]) -> Area {
        let rect = corner(area, self.width, self.height, keep, None, LEGEND_CORNERS);
        let (x0, y0, width, height) = (rect.0 as f32, rect.1 as f32, self.width as f32, self.height as f32);
        c.rect(x0, y0, width, height, [255, 255, 255, 235]);
        c.reserve(TextBox { x: x0, y: y0, w: width, h: height });
        let line_h = self.font * 1.35;
        for (i, (color, text)) in self.lines.iter().enumerate() {
            let y = y0 + 6.0 + line_h * i as f32;
            let mut x = x0 + 8.0;
            if let Some(col) = color {
                let mid = f64::from(y + line_h / 2.0);
                c.line(DVec2::new(f64::from(x), mid), DVec2::new(f64::from(x + 22.0), mid), *col, 3.0, None);
                x += 30.0;
            }
            c.text(x, y, text, self.font, INK);
        }
        rect
    }
}

/// The largest of 1, 2 and 5 times a power of ten that is at most `x`.
#[must_use]
pub fn nice_length(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|m| m * p).find(|&l| l <= x).unwrap_or(p)
}

/// A scale bar of a round length, in the free corner nearest the bottom right.
pub(super) fn scale_bar(c: &mut Canvas, frame: &Frame, area: Area, keep: &[DVec2], legend: Area, font: f32) {
    let length = nice_length(area.2 * 0.15 / frame.scale);
    let px = length * frame.scale;
    let text = format!("{} unit{}", trim(length), if (length - 1.0).abs() < 1e-12 { "" } else { "s" });
    let (tw, th) = c.measure(&text, font);
    let w = px.max(f64::from(tw)) + 16.0;
    let h = f64::from(th) + 22.0;
    let (x, y, _, _) = corner(area, w, h, keep, Some(legend), SCALE_CORNERS);
    c.rect(x as f32, y as f32, w as f32, h as f32, [255, 255, 255, 220]);
    c.reserve(TextBox { x: x as f32, y: y as f32, w: w as f32, h: h as f32 });
    let (a, b) = (DVec2::new(x + 8.0, y + h - 8.0), DVec2::new(x + 8.0 + px, y + h - 8.0));
    c.line(a, b, INK, 2.0, None);
    for end in [a, b] {
        c.line(end - DVec2::new(0.0, 5.0), end + DVec2::new(0.0, 1.0), INK, 2.0, None);
    }
    c.text((x + 8.0) as f32, (y + 4.0) as f32, &text, font, INK);
}

fn trim(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::nice_length;

    #[test]
    fn scale_bar_lengths_are_round() {
        assert_eq!(nice_length(7.3), 5.0);
        assert_eq!(nice_length(0.31), 0.2);
        assert_eq!(nice_length(1.0), 1.0);
        assert_eq!(nice_length(1999.0), 1000.0);
    }
}
