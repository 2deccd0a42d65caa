//! Drawing one step of the diagram: the frame and the legend, then the layers (see
//! `layer.rs`) over one shared context, then the legend, the insets, the scale bar, the
//! labels and the caption around what they drew.

use super::canvas::{Canvas, Rgba};
use super::caption::caption;
use super::frame::Frame;
use super::layer::{Context, LAYERS};
use super::legend::{Legend, scale_bar};
use super::plane::CrossSection;
use super::section::{Section, section};
use super::{DiagramOptions, Drawing, Framing};
use crate::geometry::RayKind;
use crate::image::linear_to_srgb8;
use crate::light::LightArea;
use crate::raytree::{Event, PixelTrace, RayRecord, RayTree};
use crate::{Color, Scene};
use glam::{DVec2, DVec3};

pub(super) const BACKGROUND: Rgba = [252, 252, 250, 255];
pub(super) const INK: Rgba = [40, 40, 48, 255];
pub(super) const FAINT: Rgba = [150, 150, 160, 255];

/// The colour of each ray kind, shared with the app.
#[must_use]
pub fn kind_color(kind: RayKind) -> Rgba {
    match kind {
        RayKind::Primary => [30, 30, 36, 255],
        RayKind::Shadow => [222, 150, 0, 255],
        RayKind::Reflected => [30, 100, 220, 255],
        RayKind::Refracted => [20, 150, 80, 255],
    }
}

/// Blocked shadow rays are drawn in red, dashed.
pub(super) const BLOCKED: Rgba = [205, 40, 40, 255];

/// A linear colour as opaque sRGB.
pub(super) fn srgb(c: Color) -> Rgba {
    [linear_to_srgb8(c.x), linear_to_srgb8(c.y), linear_to_srgb8(c.z), 255]
}

/// What the first `step` events have revealed about each ray.
pub(super) struct Progress {
    /// Spawned: drawn at all.
    pub spawned: Vec<bool>,
    /// Its hit or miss is known: drawn to its end.
    pub resolved: Vec<bool>,
    /// A shadow ray whose test is done: blocked or not.
    pub tested: Vec<bool>,
    /// Its Fresnel split is done: angles and weights shown.
    pub split: Vec<bool>,
    /// Its local shading is done.
    pub shaded: Vec<bool>,
    /// Its colour has returned: the swatch shown.
    pub returned: Vec<bool>,
    /// The ray of the last event shown, highlighted.
    pub current: Option<usize>,
}

impl Progress {
    pub(super) fn after(tree: &RayTree, step: usize) -> Progress {
        let n = tree.rays.len();
        let mut p = Progress {
            spawned: vec![false; n],
            resolved: vec![false; n],
            tested: vec![false; n],
            split: vec![false; n],
            shaded: vec![false; n],
            returned: vec![false; n],
            current: None,
        };
        for e in &tree.events[..step] {
            let r = e.ray();
            match e {
                Event::Spawn { .. } => p.spawned[r] = true,
                Event::Hit { .. } | Event::Miss { .. } => p.resolved[r] = true,
                Event::ShadowTest { .. } => p.tested[r] = true,
                // Nothing is drawn for a light behind the surface: the caption says why no
                // shadow ray leaves towards it.
                Event::LightBehind { .. } => {}
                Event::FresnelSplit { .. } => p.split[r] = true,
                Event::LocalShade { .. } => p.shaded[r] = true,
                Event::Return { .. } => p.returned[r] = true,
            }
            p.current = Some(r);
        }
        p
    }
}

/// The bounding rectangle of the finite `pts`, `[min x, min y, max x, max y]`.
pub(super) fn bounds(pts: &[DVec2]) -> [f64; 4] {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in pts.iter().filter(|p| p.is_finite()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if lo.is_finite() { [lo.x, lo.y, hi.x, hi.y] } else { [-1.0, -1.0, 1.0, 1.0] }
}

/// The points a step is about, in plane coordinates: the current ray from its start to
/// its end (or a stub before its hit is known), where its parent started, the rays it has
/// spawned so far and the cut of the object it meets. Kept at least a fifth of the tree's
/// extent across, so that a tiny ray does not fill the view. `None` at step 0.
fn step_focus(
    scene: &Scene,
    tree: &RayTree,
    plane: &CrossSection,
    progress: &Progress,
    sections: &[Section],
    tree_pts: &[DVec2],
) -> Option<Vec<DVec2>> {
    let r = &tree.rays[progress.current?];
    // The primary ray before its hit is known: what it is about is the whole scene ahead.
    if r.parent.is_none() && !progress.resolved[r.id] {
        return None;
    }
    let [x0, y0, x1, y1] = bounds(tree_pts);
    let extent = (x1 - x0).max(y1 - y0).max(1e-9);
    let p = |q: DVec3| plane.project(q);
    // A ray's end as the step knows it: its hit, at most `cap` from its start, or for a
    // miss or a ray not yet resolved a stub `reach` long.
    let end_of = |ray: &RayRecord, reach: f64, cap: f64| {
        let start = p(ray.origin);
        let dir = DVec2::new(ray.direction.dot(plane.u), ray.direction.dot(plane.v));
        match ray_end(scene, ray).filter(|_| progress.resolved[ray.id]) {
            Some(e) => {
                let e = p(e);
                start + (e - start).clamp_length_max(cap)
            }
            None => start + dir.normalize_or_zero() * reach,
        }
    };
    // The ray whole, up to what it meets: the step is about that hit (a floor far ahead
    // included).
    let own = end_of(r, 0.12 * extent, f64::INFINITY);
    let length = (own - p(r.origin)).length();
    // Context around the current ray: a little of where it came from and of what it spawned,
    // in proportion to its own length.
    let context = (2.0 * length).max(0.1 * extent).min(extent);
    let mut pts = vec![p(r.origin), own];
    if let Some(parent) = r.parent.and_then(|i| tree.rays.get(i)) {
        let back = p(parent.origin) - p(r.origin);
        pts.push(p(r.origin) + back.clamp_length_max(context));
    }
    for k in tree.children(r.id).filter(|k| progress.spawned[k.id]) {
        // Shadow rays run to their lights, which may be far: their starts are enough.
        if k.kind != RayKind::Shadow {
            pts.push(end_of(k, context, context));
        }
    }
    // The cut of the object the ray meets, when it is no larger than the tree.
    if let Some(hit) = r.hit.as_ref().filter(|_| progress.resolved[r.id]) {
        match sections.get(hit.object.index) {
            Some(Section::Circle { center, radius }) if *radius < 0.5 * extent => {
                pts.push(*center - DVec2::splat(*radius));
                pts.push(*center + DVec2::splat(*radius));
            }
            Some(Section::Polygon(q)) if bounds(q)[2] - bounds(q)[0] < 0.5 * extent => {
                pts.extend(q.iter().copied())
            }
            _ => {}
        }
    }
    // At least a fifth of the tree across, about the focus's centre.
    let [a, b, c, d] = bounds(&pts);
    let centre = DVec2::new(a + c, b + d) * 0.5;
    let half = (0.1 * extent).max((c - a).max(d - b) * 0.5);
    pts.push(centre - DVec2::splat(half));
    pts.push(centre + DVec2::splat(half));
    Some(pts)
}

/// The 3D end of a ray as drawn: its hit, its light, or `None` for a miss (drawn to the edge).
pub(super) fn ray_end(scene: &Scene, r: &RayRecord) -> Option<DVec3> {
    match (&r.hit, r.kind, r.light) {
        (Some(h), _, _) => Some(h.point),
        (None, RayKind::Shadow, Some(l)) => scene.lights.get(l).map(|l| l.position),
        _ => None,
    }
}

fn scene_size(scene: &Scene, tree: &RayTree) -> f64 {
    let mut lo = scene.camera.position;
    let mut hi = lo;
    for p in tree
        .rays
        .iter()
        .filter_map(|r| r.hit.as_ref().map(|h| h.point))
        .chain(scene.lights.iter().map(|l| l.position))
    {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (hi - lo).length().max(1e-12)
}

/// Each object's cut by the plane, at the sample's time.
pub(super) fn sections_of(scene: &Scene, tree: &RayTree, plane: &CrossSection) -> Vec<Section> {
    let time = tree.sample.camera.time.unwrap_or(scene.camera.shutter[0]);
    scene.objects.iter().map(|o| section(&o.shape, plane, time)).collect()
}

/// The plane points the automatic framing fits for `options` (before the view override).
pub(super) fn framing_points(
    scene: &Scene,
    tree: &RayTree,
    plane: &CrossSection,
    options: &DiagramOptions,
    progress: &Progress,
    sections: &[Section],
) -> Vec<DVec2> {
    let hit_objects: Vec<usize> =
        tree.rays.iter().filter_map(|r| r.hit.as_ref().map(|h| h.object.index)).collect();
    // Framing: the eye, every hit and light, and the cuts of the objects the rays meet.
    let mut pts = vec![plane.project(plane.origin)];
    for r in &tree.rays {
        pts.push(plane.project(r.origin));
        if let Some(e) = ray_end(scene, r) {
            pts.push(plane.project(e));
        }
    }
    for l in &scene.lights {
        pts.push(plane.project(l.position));
        if let LightArea::Rect { u, v } = l.area {
            pts.extend(
                [(-0.5, -0.5), (0.5, 0.5), (0.5, -0.5), (-0.5, 0.5)]
                    .map(|(a, b)| plane.project(l.position + u * a + v * b)),
            );
        }
    }
    for (i, s) in sections.iter().enumerate() {
        if !options.whole_scene && !hit_objects.contains(&i) {
            continue;
        }
        match s {
            Section::Circle { center, radius } => {
                pts.push(*center - DVec2::splat(*radius));
                pts.push(*center + DVec2::splat(*radius));
            }
            Section::Segment(a, b) => pts.extend([*a, *b]),
            Section::Polygon(p) => pts.extend(p.iter().copied()),
            Section::Line { .. } | Section::Missed { .. } => {}
        }
    }
    // Far-away hits (a floor 30 units behind) would shrink what matters to a dot: keep the
    // view within a few primary-ray lengths of the eye; rays beyond run off the edge.
    let eye2 = plane.project(plane.origin);
    let reach = tree.rays.first().and_then(|r| r.hit.as_ref()).map_or(f64::INFINITY, |h| 2.5 * h.t);
    pts.retain(|p| (*p - eye2).length() <= reach);
    if options.framing == Framing::Step
        && !options.whole_scene
        && let Some(focus) = step_focus(scene, tree, plane, progress, sections, &pts)
    {
        pts = focus;
        pts.retain(|p| (*p - eye2).length() <= reach);
    }
    pts
}

/// Points every 12 pixels along each drawn ray (at most 400 a ray), for the legend and the
/// insets to hide as little of the rays as they can.
fn points_along(drawn: &[super::DrawnRay]) -> Vec<DVec2> {
    let mut out = Vec::new();
    for r in drawn {
        let length = (r.end - r.start).length();
        if !length.is_finite() {
            continue;
        }
        let n = ((length / 12.0).ceil() as usize).clamp(1, 400);
        out.extend((0..=n).map(|i| r.start.lerp(r.end, i as f64 / n as f64)));
    }
    out
}

/// Points every 12 pixels along the cut of each object (circles, segments and polygons; an
/// infinite plane's line crosses every corner, so it is left out).
fn outline_points(sections: &[Section], frame: &Frame) -> Vec<DVec2> {
    let mut out = Vec::new();
    let edge = |out: &mut Vec<DVec2>, a: DVec2, b: DVec2| {
        let (a, b) = (frame.pixel_of(a), frame.pixel_of(b));
        let n = (((b - a).length() / 12.0).ceil() as usize).clamp(1, 400);
        if (b - a).is_finite() {
            out.extend((0..n).map(|i| a.lerp(b, i as f64 / n as f64)));
        }
    };
    for s in sections {
        match s {
            Section::Circle { center, radius } => {
                let r_px = radius * frame.scale;
                let n = ((std::f64::consts::TAU * r_px / 12.0).ceil() as usize).clamp(8, 400);
                let c = frame.pixel_of(*center);
                if c.is_finite() && r_px.is_finite() {
                    out.extend((0..n).map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / n as f64;
                        c + DVec2::new(a.cos(), a.sin()) * r_px
                    }));
                }
            }
            Section::Segment(a, b) => edge(&mut out, *a, *b),
            Section::Polygon(p) => {
                for (i, a) in p.iter().enumerate() {
                    edge(&mut out, *a, p[(i + 1) % p.len()]);
                }
            }
            _ => {}
        }
    }
    out
}

/// `text` as one line at most `max` pixels wide, or as two broken at a space (the second
/// cut short with an ellipsis if it still does not fit).
fn caption_lines(c: &Canvas, text: &str, size: f32, max: f32) -> Vec<String> {
    if c.measure(text, size).0 <= max {
        return vec![text.to_owned()];
    }
    // The last space whose prefix fits.
    let split =
        text.match_indices(' ').map(|(i, _)| i).take_while(|&i| c.measure(&text[..i], size).0 <= max).last();
    match split {
        Some(i) => vec![text[..i].to_owned(), c.fit(&text[i + 1..], size, max)],
        None => vec![c.fit(text, size, max)],
    }
}

/// Draws `options.step` (already checked) in `plane`.
pub(super) fn draw(
    scene: &Scene,
    tree: &RayTree,
    pixel: Option<&PixelTrace>,
    plane: &CrossSection,
    options: &DiagramOptions,
) -> Option<Drawing> {
    let (step, width, height) = (options.step, options.width, options.height);
    let mut c = Canvas::new(width, height, BACKGROUND)?;
    let (w, h) = (f64::from(width), f64::from(height));
    let text_scale = if options.text_scale.is_finite() { options.text_scale.clamp(0.5, 4.0) } else { 1.0 };
    let font = (super::label_size(height) * text_scale) as f32;
    // The caption: one line, or two when it is too long for one (the second cut short with
    // an ellipsis only if even two lines cannot hold it).
    let words = format!("Step {step}/{}: {}", tree.events.len(), caption(scene, tree, step));
    let lines = caption_lines(&c, &words, font * 1.1, w as f32 - 24.0);
    let caption_h = f64::from(font) * (2.6 + 1.5 * (lines.len() as f64 - 1.0));
    let area = (0.0, 0.0, w, h - caption_h);
    let sections = sections_of(scene, tree, plane);
    let size = scene_size(scene, tree);
    let tolerance = 1e-5 * size;

    let progress = Progress::after(tree, step);
    let mut pts = framing_points(scene, tree, plane, options, &progress, &sections);
    if let Some([x0, y0, x1, y1]) = options.view.filter(|v| v.iter().all(|x| x.is_finite())) {
        pts = vec![DVec2::new(x0, y0), DVec2::new(x1, y1)];
    }
    let content = bounds(&pts);
    let missed: Vec<(String, f64)> = sections
        .iter()
        .enumerate()
        .filter_map(|(i, s)| match s {
            Section::Missed { distance } => Some((scene.object_label(i), *distance)),
            _ => None,
        })
        .collect();
    let structure = options
        .selected
        .filter(|_| options.structure)
        .map(|id| super::structure::legend_note(scene, tree, id));
    let legend = Legend::new(
        &c,
        w,
        tree,
        plane,
        step,
        font,
        &missed,
        options.legend,
        &progress.spawned,
        structure.as_deref(),
    );
    // A legend too wide to sit in a corner gets a band of its own above the drawing.
    let banner = legend.width > 0.45 * w;
    let view = if banner { (0.0, legend.height + 16.0, w, area.3 - legend.height - 16.0) } else { area };
    let frame = Frame::fit(&pts, view).zoomed(options.zoom, DVec2::from_array(options.pan));
    let px = |p: DVec3| frame.pixel_of(plane.project(p));

    let mut ctx = Context {
        canvas: &mut c,
        frame: &frame,
        plane,
        scene,
        tree,
        pixel,
        options,
        progress: &progress,
        sections: &sections,
        tolerance,
        font,
        drawn: Vec::new(),
    };
    for layer in LAYERS {
        layer.draw(&mut ctx);
    }
    let drawn = ctx.drawn;

    // What the legend and the scale bar should not hide: the eye, lights and hits.
    let mut keep = vec![px(plane.origin)];
    keep.extend(scene.lights.iter().map(|l| px(l.position)));
    keep.extend(tree.rays.iter().filter_map(|r| r.hit.as_ref().map(|h| px(h.point))));
    let along = points_along(&drawn);
    let outlines = outline_points(&sections, &frame);
    let keep = super::legend::Keep { points: &keep, along: &along, outlines: &outlines };
    let taken = legend.draw(&mut c, if banner { (0.0, 0.0, w, legend.height + 16.0) } else { area }, keep);
    let taken = match pixel.filter(|t| t.samples.len() > 1) {
        Some(trace) => super::insets::sample_insets(&mut c, trace, tree, view, keep, taken, font),
        None => taken,
    };
    scale_bar(&mut c, &frame, view, keep, taken, font);
    c.place_labels();
    // Caption strip.
    c.rect(0.0, (h - caption_h) as f32, w as f32, caption_h as f32, [236, 238, 244, 255]);
    let line_h = f64::from(font) * 1.5;
    let first = h - caption_h + f64::from(font) * 0.73;
    for (i, line) in lines.iter().enumerate() {
        c.text(12.0, (first + line_h * i as f64) as f32, line, font * 1.1, INK);
    }
    Some(Drawing { pixmap: c.pixmap, rays: drawn, content, scale: frame.scale, frame })
}

#[cfg(test)]
mod tests {
    use super::{BACKGROUND, Canvas, caption_lines};

    #[test]
    fn a_caption_takes_one_line_when_it_fits_and_breaks_at_a_space_when_not() {
        let c = Canvas::new(200, 100, BACKGROUND).expect("a canvas");
        let short = "Step 1/4: the primary ray";
        let width = c.measure(short, 14.0).0;
        assert_eq!(caption_lines(&c, short, 14.0, width + 1.0), vec![short.to_string()]);
        // Too long for one line: the first line is the longest run of whole words that fits,
        // and the rest is the second.
        let long = "Step 1/4: the primary ray leaves the eye";
        let max = c.measure(short, 14.0).0 + 1.0;
        let lines = caption_lines(&c, long, 14.0, max);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert_eq!(lines[0], short);
        assert!(lines.iter().all(|l| c.measure(l, 14.0).0 <= max), "{lines:?}");
        assert_eq!(format!("{} {}", lines[0], lines[1]), long);
        // Even two lines cannot hold it: the second is cut short with an ellipsis.
        let lines = caption_lines(&c, &format!("{long} {long} {long}"), 14.0, max);
        assert_eq!(lines.len(), 2);
        assert!(lines[1].ends_with('…'), "{lines:?}");
        // No space that fits: one line, cut short.
        let lines = caption_lines(&c, "Supercalifragilisticexpialidocious-and-more", 14.0, 60.0);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].ends_with('…') && c.measure(&lines[0], 14.0).0 <= 60.0, "{lines:?}");
    }
}
