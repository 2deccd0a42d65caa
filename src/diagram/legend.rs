//! The legend (ray colours, plane, pixel, step) and the scale bar, placed in the corner
//! where they hide least of the drawing.

use super::LegendMode;
use super::behind::{NOT_CAST, NOT_CAST_DASH};
use super::canvas::{Canvas, Rgba, TextBox};
use super::draw::{BLOCKED, FAINT, INK, kind_color};
use super::frame::Frame;
use super::plane::CrossSection;
use super::rays::{BLOCKED_DASH, OFF_PLANE_DASH, SHADOW_DASH};
use super::structure::STRUCTURE;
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
    keep: Keep<'_>,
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
            let inside = |pts: &[DVec2]| {
                pts.iter()
                    .filter(|p| p.x >= r.0 && p.x <= r.0 + r.2 && p.y >= r.1 && p.y <= r.1 + r.3)
                    .count()
            };
            // The eye, lights and hits first; then as little of the rays, and then of the
            // objects' outlines, as can be.
            (inside(keep.points), inside(keep.along), inside(keep.outlines))
        })
        .unwrap_or((x0 + m, y0 + m, w, h))
}

/// What a box placed in a corner should not hide: first `points` (the eye, the lights, the
/// hits), then as few as it can of `along` (points spaced along the drawn rays), then of
/// `outlines` (points spaced along the objects' cuts).
#[derive(Clone, Copy)]
pub(super) struct Keep<'a> {
    pub points: &'a [DVec2],
    pub along: &'a [DVec2],
    pub outlines: &'a [DVec2],
}

/// One entry of the legend: a line swatch (if any: its colour, and its dashes as the rays
/// of its kind are drawn) and its words.
type Item = (Option<(Rgba, Option<&'static [f32]>)>, String);

/// The legend's rows, measured (and cut short to fit a narrow view).
pub(super) struct Legend {
    rows: Vec<Vec<Item>>,
    font: f32,
    /// Width in pixels.
    pub width: f64,
    /// Height in pixels.
    pub height: f64,
}

/// Room a swatch takes before its words.
const SWATCH: f32 = 30.0;
/// Room between the items of a compact row.
const ITEM_GAP: f32 = 14.0;

impl Legend {
    /// The legend of `step` in `mode`; `missed` lists the objects the plane does not cut,
    /// with their distance from it; `spawned` says which rays are drawn (a compact legend
    /// names only their kinds).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        c: &Canvas,
        view_width: f64,
        tree: &RayTree,
        plane: &CrossSection,
        step: usize,
        font: f32,
        missed: &[(String, f64)],
        mode: LegendMode,
        spawned: &[bool],
        structure: Option<&str>,
    ) -> Legend {
        let head =
            format!("pixel ({}, {})   step {step} of {}", tree.pixel[0], tree.pixel[1], tree.events.len());
        let max_text = (view_width as f32 - 60.0).max(40.0);
        let rows: Vec<Vec<Item>> = match mode {
            LegendMode::Hidden => Vec::new(),
            LegendMode::Full => {
                let mut lines: Vec<Item> = vec![
                    (None, head),
                    (Some((kind_color(RayKind::Primary), None)), "primary ray".into()),
                    (
                        Some((kind_color(RayKind::Shadow), Some(SHADOW_DASH))),
                        "shadow ray (dashed), reaches the light".into(),
                    ),
                    (Some((BLOCKED, Some(BLOCKED_DASH))), "shadow ray, blocked (dotted)".into()),
                    (Some((kind_color(RayKind::Reflected), None)), "reflected ray".into()),
                    (Some((kind_color(RayKind::Refracted), None)), "refracted ray".into()),
                    (
                        Some((FAINT, Some(OFF_PLANE_DASH))),
                        "long dashes: projection of a ray leaving the plane".into(),
                    ),
                ];
                if tree.events.iter().any(|e| e.light_behind().is_some()) {
                    lines.push((
                        Some((NOT_CAST, Some(NOT_CAST_DASH))),
                        "dotted, crossed: light behind the surface, no shadow ray".into(),
                    ));
                }
                if let Some(words) = structure {
                    lines.push((Some((STRUCTURE, None)), words.to_owned()));
                }
                lines.push((None, format!("plane: {}", plane.reason)));
                if !missed.is_empty() {
                    let mut names: Vec<String> =
                        missed.iter().take(4).map(|(n, d)| format!("{n} ({d:.2} away)")).collect();
                    if missed.len() > 4 {
                        names.push(format!("{} more", missed.len() - 4));
                    }
                    lines.push((None, format!("not cut by the plane: {}", names.join(", "))));
                }
                // Lines too long for a narrow view are cut short rather than run off the image.
                lines.into_iter().map(|(col, text)| vec![(col, c.fit(&text, font, max_text))]).collect()
            }
            LegendMode::Compact => {
                let drawn = |kind: RayKind| {
                    tree.rays.iter().any(|r| r.kind == kind && spawned.get(r.id) == Some(&true))
                };
                let blocked = tree.rays.iter().any(|r| {
                    r.kind == RayKind::Shadow && r.hit.is_some() && spawned.get(r.id) == Some(&true)
                });
                let behind =
                    tree.events[..step.min(tree.events.len())].iter().any(|e| e.light_behind().is_some());
                let mut items: Vec<Item> = vec![(None, format!("step {step}/{}", tree.events.len()))];
                for (kind, word) in [
                    (RayKind::Primary, "primary"),
                    (RayKind::Shadow, "shadow"),
                    (RayKind::Reflected, "reflected"),
                    (RayKind::Refracted, "refracted"),
                ] {
                    if drawn(kind) {
                        items.push((
                            Some((kind_color(kind), (kind == RayKind::Shadow).then_some(SHADOW_DASH))),
                            word.into(),
                        ));
                    }
                    if kind == RayKind::Shadow && blocked {
                        items.push((Some((BLOCKED, Some(BLOCKED_DASH))), "blocked".into()));
                    }
                }
                if behind {
                    items.push((Some((NOT_CAST, Some(NOT_CAST_DASH))), "light behind".into()));
                }
                if structure.is_some() {
                    items.push((Some((STRUCTURE, None)), "boxes visited".into()));
                }
                // Packed into rows no wider than the view.
                let mut rows: Vec<Vec<Item>> = vec![Vec::new()];
                let mut x = 0.0;
                for (col, text) in items {
                    let w = c.measure(&text, font).0 + if col.is_some() { SWATCH } else { 0.0 } + ITEM_GAP;
                    if x + w > max_text && rows.last().is_some_and(|r| !r.is_empty()) {
                        rows.push(Vec::new());
                        x = 0.0;
                    }
                    x += w;
                    if let Some(row) = rows.last_mut() {
                        row.push((col, text));
                    }
                }
                rows
            }
        };
        let row_width = |row: &Vec<Item>| -> f32 {
            let n = row.len() as f32;
            row.iter()
                .map(|(col, t)| c.measure(t, font).0 + if col.is_some() { SWATCH } else { 0.0 })
                .sum::<f32>()
                + ITEM_GAP * (n - 1.0).max(0.0)
        };
        if rows.is_empty() {
            return Legend { rows, font, width: 0.0, height: 0.0 };
        }
        let width = match mode {
            // Text after the swatch column, whether or not the line has a swatch.
            LegendMode::Full => {
                rows.iter().flatten().map(|(_, t)| c.measure(t, font).0).fold(0.0, f32::max) + 44.0
            }
            _ => rows.iter().map(row_width).fold(0.0, f32::max) + 16.0,
        };
        let height = font * 1.35 * rows.len() as f32 + 12.0;
        Legend { rows, font, width: f64::from(width), height: f64::from(height) }
    }

    /// Draws the legend in the corner of `area` that hides the fewest of `keep`; returns
    /// the rectangle it took (an empty one for a hidden legend).
    pub(super) fn draw(&self, c: &mut Canvas, area: Area, keep: Keep<'_>) -> Area {
        if self.rows.is_empty() {
            return (area.0, area.1, 0.0, 0.0);
        }
        let rect = corner(area, self.width, self.height, keep, None, LEGEND_CORNERS);
        let (x0, y0, width, height) = (rect.0 as f32, rect.1 as f32, self.width as f32, self.height as f32);
        c.rect(x0, y0, width, height, [255, 255, 255, 235]);
        c.reserve(TextBox { x: x0, y: y0, w: width, h: height });
        let line_h = self.font * 1.35;
        for (i, row) in self.rows.iter().enumerate() {
            let y = y0 + 6.0 + line_h * i as f32;
            let mut x = x0 + 8.0;
            for (color, text) in row {
                if let Some((col, dash)) = color {
                    let mid = f64::from(y + line_h / 2.0);
                    c.line(
                        DVec2::new(f64::from(x), mid),
                        DVec2::new(f64::from(x + 22.0), mid),
                        *col,
                        3.0,
                        *dash,
                    );
                    x += SWATCH;
                }
                c.text(x, y, text, self.font, INK);
                x += c.measure(text, self.font).0 + ITEM_GAP;
            }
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
pub(super) fn scale_bar(c: &mut Canvas, frame: &Frame, area: Area, keep: Keep<'_>, legend: Area, font: f32) {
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
    use super::{Keep, LEGEND_CORNERS, corner, nice_length};
    use glam::DVec2;

    /// A 400 × 300 area; a 100 × 80 box; the corners are then at x 8 or 292, y 8 or 212.
    fn place(points: &[DVec2], along: &[DVec2], outlines: &[DVec2]) -> (f64, f64) {
        let r = corner(
            (0.0, 0.0, 400.0, 300.0),
            100.0,
            80.0,
            Keep { points, along, outlines },
            None,
            LEGEND_CORNERS,
        );
        (r.0, r.1)
    }

    #[test]
    fn the_legend_takes_the_first_corner_that_hides_nothing() {
        assert_eq!(place(&[], &[], &[]), (8.0, 8.0));
        // Something in the top-left: the top-right is next.
        assert_eq!(place(&[DVec2::new(50.0, 50.0)], &[], &[]), (292.0, 8.0));
    }

    #[test]
    fn the_legend_hides_rays_before_hits_and_outlines_before_rays() {
        let top_left = DVec2::new(50.0, 50.0);
        let top_right = DVec2::new(350.0, 50.0);
        let bottom_left = DVec2::new(50.0, 250.0);
        let bottom_right = DVec2::new(350.0, 250.0);
        // A hit in every corner but the bottom-right, and a ray through the bottom-right:
        // the ray is covered rather than a hit.
        let hits = [top_left, top_right, bottom_left];
        assert_eq!(place(&hits, &[bottom_right, bottom_right], &[]), (292.0, 212.0));
        // Rays through the top corners, outlines in the bottom-left and ten of them in the
        // bottom-right: the fewest outline points are covered, in the bottom-left.
        let rays = [top_left, top_right];
        assert_eq!(place(&[], &rays, &[bottom_left, bottom_right, bottom_right]), (8.0, 212.0));
        // Outline points never outweigh a ray point: one ray point in the top-left and two
        // in every other corner, so the top-left is taken, fifty outline points and all.
        let along = [top_left, top_right, top_right, bottom_left, bottom_left, bottom_right, bottom_right];
        let outlines = [top_left; 50];
        assert_eq!(place(&[], &along, &outlines), (8.0, 8.0));
    }

    #[test]
    fn a_taken_area_is_never_covered() {
        let taken = Some((0.0, 0.0, 200.0, 150.0));
        let r = corner(
            (0.0, 0.0, 400.0, 300.0),
            100.0,
            80.0,
            Keep { points: &[], along: &[], outlines: &[] },
            taken,
            LEGEND_CORNERS,
        );
        assert_eq!((r.0, r.1), (292.0, 8.0));
    }

    #[test]
    fn scale_bar_lengths_are_round() {
        assert_eq!(nice_length(7.3), 5.0);
        assert_eq!(nice_length(0.31), 0.2);
        assert_eq!(nice_length(1.0), 1.0);
        assert_eq!(nice_length(1999.0), 1000.0);
    }
}
