//! Drawing one step of the diagram.

use super::canvas::{Canvas, Rgba, TextBox};
use super::caption::caption;
use super::frame::Frame;
use super::legend::{Legend, scale_bar};
use super::plane::CrossSection;
use super::section::{Section, section};
use super::{DiagramOptions, Drawing, DrawnRay, Framing};
use crate::geometry::RayKind;
use crate::image::linear_to_srgb8;
use crate::light::LightArea;
use crate::raytree::{Event, PixelTrace, RayRecord, RayTree};
use crate::{Color, Scene};
use glam::{DVec2, DVec3};

pub(super) const BACKGROUND: Rgba = [252, 252, 250, 255];
pub(super) const INK: Rgba = [40, 40, 48, 255];
pub(super) const FAINT: Rgba = [150, 150, 160, 255];
const HIGHLIGHT: Rgba = [255, 214, 64, 170];
/// The halo of the ray selected in the app.
const SELECTED: Rgba = [80, 200, 255, 150];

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

/// Angles and Fresnel weights.
const ANGLE: Rgba = [120, 40, 160, 255];

/// Blocked shadow rays are drawn in red, dashed.
pub(super) const BLOCKED: Rgba = [205, 40, 40, 255];

fn srgb(c: Color) -> Rgba {
    [linear_to_srgb8(c.x), linear_to_srgb8(c.y), linear_to_srgb8(c.z), 255]
}

/// What the first `step` events have revealed about each ray.
pub(super) struct Progress {
    spawned: Vec<bool>,
    resolved: Vec<bool>,
    tested: Vec<bool>,
    split: Vec<bool>,
    shaded: Vec<bool>,
    returned: Vec<bool>,
    current: Option<usize>,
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
    let own = end_of(r, 0.12 * extent, 0.5 * extent);
    let length = (own - p(r.origin)).length();
    // Context around the current ray: a little of where it came from and of what it spawned,
    // in proportion to its own length.
    let context = (2.0 * length).max(0.1 * extent);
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
fn ray_end(scene: &Scene, r: &RayRecord) -> Option<DVec3> {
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
    let font = ((h / 50.0).clamp(11.0, 18.0) * text_scale) as f32;
    let caption_h = f64::from(font) * 2.6;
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
    let legend = Legend::new(&c, w, tree, plane, step, font, &missed, options.legend, &progress.spawned);
    // A legend too wide to sit in a corner gets a band of its own above the drawing.
    let banner = legend.width > 0.45 * w;
    let view = if banner { (0.0, legend.height + 16.0, w, area.3 - legend.height - 16.0) } else { area };
    let frame = Frame::fit(&pts, view).zoomed(options.zoom, DVec2::from_array(options.pan));
    let px = |p: DVec3| frame.pixel_of(plane.project(p));

    // Objects.
    for (i, (s, o)) in sections.iter().zip(&scene.objects).enumerate() {
        let m = &scene.materials[o.material];
        let tint = srgb(m.color * 0.5 + Color::splat(0.45));
        let fill = [tint[0], tint[1], tint[2], if m.transparency > 0.0 { 90 } else { 200 }];
        let outline =
            if m.reflective > 0.0 && m.transparency == 0.0 { ([90, 90, 110, 255], 3.0) } else { (INK, 1.5) };
        let label_at = match s {
            Section::Circle { center, radius } => {
                let c0 = frame.pixel_of(*center);
                c.circle(c0, radius * frame.scale, Some(fill), Some(outline));
                Some(c0 + DVec2::new(0.0, -radius * frame.scale * 0.75))
            }
            Section::Line { point, direction } => {
                // Drawn from its point both ways to the edge (so not at all if the point is
                // out of view), and only if it crosses the view: a line far away has no label.
                let ends = (frame.exit(*point, *direction), frame.exit(*point, -*direction));
                let crosses = frame.chord(*point, *direction).is_some();
                if let (Some(a), Some(b), true) = (ends.0, ends.1, crosses) {
                    c.line(frame.pixel_of(a), frame.pixel_of(b), outline.0, 2.0, None);
                    Some(frame.pixel_of((a * 0.15 + b * 0.85).clamp(frame.min, frame.max)))
                } else {
                    None
                }
            }
            Section::Segment(a, b) => {
                c.line(frame.pixel_of(*a), frame.pixel_of(*b), outline.0, 3.0, None);
                Some(frame.pixel_of((*a + *b) * 0.5))
            }
            Section::Polygon(p) => {
                let q: Vec<DVec2> = p.iter().map(|x| frame.pixel_of(*x)).collect();
                c.polygon(&q, fill, outline);
                Some(q.iter().copied().sum::<DVec2>() / q.len() as f64)
            }
            Section::Missed { .. } => None,
        };
        if let Some(at) = label_at {
            c.queue_label(at, &scene.object_label(i).replace('\'', ""), font, FAINT, 5);
        }
    }

    // Overlays of their own (see `layer.rs`).
    if options.structure {
        use super::layer::{Context, Layer};
        let mut ctx = Context { canvas: &mut c, frame: &frame, plane, scene, tree, options, font };
        super::structure::Structure.draw(&mut ctx);
    }

    // Eye, image plane and the pixel.
    let eye = frame.pixel_of(plane.project(plane.origin));
    let cam = &scene.camera;
    let screen_dist = 0.09 * (frame.max.x - frame.min.x);
    let centre = plane.origin + cam.forward * screen_dist;
    let across = plane.v - plane.v.dot(cam.forward) * cam.forward;
    let half = screen_dist * (cam.fov_degrees.to_radians() * 0.5).tan();
    if let Some(across) = across.try_normalize() {
        c.line(px(centre - across * half), px(centre + across * half), [120, 120, 140, 255], 3.0, None);
    }
    if let Some(r0) = tree.rays.first() {
        let along = r0.direction.dot(cam.forward);
        if along > 0.0 {
            let at = px(r0.origin + r0.direction * (screen_dist / along));
            c.rect(at.x as f32 - 4.0, at.y as f32 - 4.0, 8.0, 8.0, [220, 40, 140, 255]);
            c.queue_label(
                at,
                &format!("pixel ({}, {})", tree.pixel[0], tree.pixel[1]),
                font,
                [180, 30, 110, 255],
                0,
            );
        }
    }
    c.circle(eye, 7.0, Some(INK), None);
    c.queue_label(eye, "eye", font, INK, 0);

    // Lights; an area light's outline is projected too.
    for (i, l) in scene.lights.iter().enumerate() {
        let at = px(l.position);
        let d = plane.distance(l.position);
        let col = srgb(l.color.clamp(Color::ZERO, Color::ONE) * 0.6 + Color::splat(0.4));
        match l.area {
            LightArea::Rect { u, v } => {
                let corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
                    .map(|(a, b)| px(l.position + u * a + v * b));
                c.polygon(&corners, [255, 236, 140, 200], (col, 2.0));
            }
            LightArea::Sphere { radius } => {
                c.circle(at, radius * frame.scale, Some([255, 236, 140, 200]), Some((col, 2.0)))
            }
            LightArea::Point => {}
        }
        c.circle(at, 9.0, Some([255, 220, 60, 255]), Some((col, 3.0)));
        let off = if d.abs() > tolerance { format!(" ({:.2} off plane)", d.abs()) } else { String::new() };
        let name = l.name.as_deref().map_or(format!("light {i}"), |n| format!("light {i} '{n}'"));
        c.queue_label(at, &format!("{name}{off}"), font, INK, 1);
    }

    // What the pixel's other samples did, faintly: their primary rays and shadow-ray spread.
    if let Some(trace) = pixel.filter(|t| t.samples.len() > 1) {
        super::insets::other_samples(&mut c, trace, tree, &|p| px(p), &|o, d| {
            frame
                .exit(plane.project(o), DVec2::new(d.dot(plane.u), d.dot(plane.v)))
                .map(|e| frame.pixel_of(e))
        });
    }

    // Rays, in spawn order, as far as the step has revealed them.
    let mut drawn = Vec::new();
    // Shadow rays to one light all leave the plane by about as much: the note is given
    // once per light (and for the ray being worked on).
    let mut noted_lights = Vec::new();
    for r in &tree.rays {
        if progress.spawned[r.id] {
            let (start, end) = draw_ray(
                &mut c,
                scene,
                tree,
                plane,
                &frame,
                &progress,
                r,
                options.selected == Some(r.id),
                tolerance,
                font,
                &mut noted_lights,
            );
            drawn.push(DrawnRay { id: r.id, start, end });
        }
    }

    // What the legend and the scale bar should not hide: the eye, lights and hits.
    let mut keep = vec![eye];
    keep.extend(scene.lights.iter().map(|l| px(l.position)));
    keep.extend(tree.rays.iter().filter_map(|r| r.hit.as_ref().map(|h| px(h.point))));
    let taken = legend.draw(&mut c, if banner { (0.0, 0.0, w, legend.height + 16.0) } else { area }, &keep);
    let taken = match pixel.filter(|t| t.samples.len() > 1) {
        Some(trace) => super::insets::sample_insets(&mut c, trace, tree, view, &keep, taken, font),
        None => taken,
    };
    scale_bar(&mut c, &frame, view, &keep, taken, font);
    c.place_labels();
    // Caption strip.
    c.rect(0.0, (h - caption_h) as f32, w as f32, caption_h as f32, [236, 238, 244, 255]);
    let words = caption(scene, tree, step);
    let words = c.fit(&format!("Step {step}/{}: {words}", tree.events.len()), font * 1.1, w as f32 - 24.0);
    c.text(12.0, (h - caption_h * 0.72) as f32, &words, font * 1.1, INK);
    Some(Drawing { pixmap: c.pixmap, rays: drawn, content, scale: frame.scale, frame })
}

#[allow(clippy::too_many_arguments)]
fn draw_ray(
    c: &mut Canvas,
    scene: &Scene,
    tree: &RayTree,
    plane: &CrossSection,
    frame: &Frame,
    progress: &Progress,
    r: &RayRecord,
    selected: bool,
    tolerance: f64,
    font: f32,
    noted_lights: &mut Vec<usize>,
) -> (DVec2, DVec2) {
    let start = frame.pixel_of(plane.project(r.origin));
    let dir2 = DVec2::new(r.direction.dot(plane.u), r.direction.dot(plane.v));
    let end3 = ray_end(scene, r);
    let full_end = match end3 {
        Some(e) => frame.pixel_of(plane.project(e)),
        None => frame.exit(plane.project(r.origin), dir2).map_or(start, |e| frame.pixel_of(e)),
    };
    let resolved = progress.resolved[r.id];
    // Before its hit is known, a ray is drawn as a short arrow in its direction.
    let end = if resolved { full_end } else { start + (full_end - start).clamp_length_max(60.0) };
    let off_plane = [Some(r.origin), end3]
        .iter()
        .flatten()
        .map(|p| plane.distance(*p).abs())
        .fold(plane.normal.dot(r.direction).abs() * if end3.is_none() { 1.0 } else { 0.0 }, f64::max);
    let leaves = off_plane > tolerance;
    let blocked = r.kind == RayKind::Shadow && progress.tested[r.id] && r.hit.is_some();
    let color = if blocked { BLOCKED } else { kind_color(r.kind) };
    let width = if r.kind == RayKind::Shadow { 1.6 } else { 2.4 };
    if selected {
        c.line(start, end, SELECTED, width + 12.0, None);
    }
    if progress.current == Some(r.id) {
        c.line(start, end, HIGHLIGHT, width + 8.0, None);
    }
    let dash: Option<&[f32]> = match (blocked, leaves, r.kind) {
        (true, _, _) => Some(&[3.0, 4.0]),
        (_, true, _) => Some(&[10.0, 5.0]),
        (_, _, RayKind::Shadow) => Some(&[7.0, 4.0]),
        _ => None,
    };
    if dash.is_some() || !resolved {
        c.line(start, end, color, width, dash);
        if !resolved {
            c.arrow(start, end, color, width, 12.0);
        }
    } else {
        c.arrow(start, end, color, width, 11.0);
    }
    if !resolved {
        return (start, end);
    }
    let mid = start + (end - start) * 0.5;
    // The labels of the ray being worked on come first; the rest as room allows.
    // The ray being worked on comes first, then Fresnel weights and angles, then t values,
    // then notes on projections.
    let current = progress.current == Some(r.id);
    let rank = |base: u8| if current { 2 } else { base };
    let repeated = r.kind == RayKind::Shadow
        && !current
        && r.light.is_some_and(|l| {
            let seen = noted_lights.contains(&l);
            noted_lights.push(l);
            seen
        });
    if leaves && !repeated {
        c.queue_label(
            mid,
            &format!("#{} (projected, {:.2} off plane)", r.id, off_plane),
            font * 0.9,
            color,
            rank(7),
        );
    }
    if let Some(hit) = &r.hit {
        c.circle(end, 4.0, Some(color), None);
        if r.kind != RayKind::Shadow {
            let n2 = DVec2::new(hit.normal.dot(plane.u), -hit.normal.dot(plane.v));
            if n2.length() > 0.2 {
                c.arrow(end, end + n2.normalize() * 34.0, [110, 110, 120, 255], 1.4, 8.0);
            }
            c.queue_label(mid, &format!("#{} t={:.2}", r.id, hit.t), font * 0.9, color, rank(5));
        } else if blocked {
            c.queue_label(end, &format!("blocked, t={:.2}", hit.t), font * 0.9, BLOCKED, rank(5));
        }
    }
    // (Arcs of a degree or two are invisible: the label with the numbers says it all.)
    let visible_angle = r.fresnel.is_some_and(|f| f.cos_i < 2f64.to_radians().cos());
    if let (Some(_), Some(hit), false, true) =
        (r.fresnel.filter(|_| progress.split[r.id]), &r.hit, leaves, visible_angle)
    {
        // The angles of Snell's law, seen true because the ray lies in the plane.
        let flat = |v: DVec3| DVec2::new(v.dot(plane.u), -v.dot(plane.v));
        let n = flat(hit.normal).normalize_or_zero();
        if n != DVec2::ZERO {
            c.line(end - n * 48.0, end + n * 48.0, FAINT, 1.2, Some(&[3.0, 3.0]));
            let incoming = flat(-r.direction).normalize_or_zero();
            c.arc(end, 30.0, n, incoming, ANGLE, 1.6);
            c.queue_label(end + (n + incoming).normalize_or_zero() * 40.0, "θi", font * 0.9, ANGLE, rank(3));
            let refracted =
                tree.children(r.id).find(|k| k.kind == RayKind::Refracted && progress.spawned[k.id]);
            if let Some(k) = refracted.filter(|k| plane.normal.dot(k.direction).abs() < 1e-6) {
                let t = flat(k.direction).normalize_or_zero();
                c.arc(end, 30.0, -n, t, ANGLE, 1.6);
                c.queue_label(end + (t - n).normalize_or_zero() * 40.0, "θt", font * 0.9, ANGLE, rank(3));
            }
        }
    }
    if let Some(f) = r.fresnel.filter(|_| progress.split[r.id]) {
        let theta = |cos: f64| cos.clamp(-1.0, 1.0).acos().to_degrees();
        let text = if f.total_internal_reflection {
            format!("θi={:.1}° TIR: R=1", theta(f.cos_i))
        } else {
            format!(
                "θi={:.1}° θt={:.1}° R={:.3} T={:.3}",
                theta(f.cos_i),
                theta(f.cos_t.unwrap_or(1.0)),
                f.reflectance,
                f.transmittance
            )
        };
        c.queue_label(end, &text, font * 0.9, ANGLE, rank(3));
    }
    if progress.returned[r.id] && r.kind != RayKind::Shadow {
        // A swatch of the returned colour at the ray's start.
        let at = start + (end - start).normalize_or_zero() * 30.0;
        c.rect(at.x as f32 - 7.0, at.y as f32 - 7.0, 14.0, 14.0, INK);
        c.rect(at.x as f32 - 6.0, at.y as f32 - 6.0, 12.0, 12.0, srgb(r.color));
        c.reserve(TextBox { x: at.x as f32 - 7.0, y: at.y as f32 - 7.0, w: 14.0, h: 14.0 });
    }
    (start, end)
}
