//! The acceleration structure as the selected ray met it: the hierarchy's boxes or the
//! grid's cells that its query visited, cut by the cross-section plane, shaded from light
//! (visited first) to dark (visited last) and numbered in visiting order.

use super::layer::{Context, Layer};
use super::plane::CrossSection;
use crate::accel::BoxLog;
use crate::geometry::{Aabb, Ray, RayKind};
use glam::DVec2;

/// Draws the boxes or cells the selected ray visited, when
/// [`DiagramOptions::structure`](super::DiagramOptions::structure) asks for them.
pub(super) struct Structure;

/// At most this many boxes are drawn (the first ones visited).
const MAX_DRAWN: usize = 400;
/// The first boxes get their visit number written beside them.
const NUMBERED: usize = 24;

/// The legend swatch of the visited boxes: their middle shade.
pub(super) const STRUCTURE: [u8; 4] = [60, 145, 155, 255];

impl Layer for Structure {
    fn draw(&self, ctx: &mut Context<'_>) {
        if !ctx.options.structure {
            return;
        }
        let Some(id) = ctx.options.selected else { return };
        let Some(r) = ctx.tree.rays.get(id) else { return };
        // The ray as it was queried: a shadow ray ends where `shadow_ray` ends it, just
        // short of its light.
        let mut ray = Ray::new(r.origin, r.direction);
        if r.kind == RayKind::Shadow {
            let target =
                r.light_point.or_else(|| r.light.and_then(|l| ctx.scene.lights.get(l)).map(|l| l.position));
            if let Some(p) = target {
                ray.t_max = crate::geometry::shadow_ray(r.origin, p, r.direction).t_max;
            }
        }
        if let Some(t) = ctx.tree.sample.camera.time {
            ray = ray.at_time(t);
        }
        // The query the tree's cost came from: a camera ray's goes to the camera buffer
        // where there is one, which visits no boxes at all.
        let mut log = BoxLog::default();
        if r.kind == RayKind::Primary {
            let _ = ctx.scene.primary_counted(&ray, &mut log);
        } else {
            let _ = ctx.scene.intersect_counted(&ray, &mut log);
        }
        let n = log.boxes.len().min(MAX_DRAWN);
        for (k, b) in log.boxes.iter().take(n).enumerate() {
            let Some(poly) = cut(b, ctx.plane) else { continue };
            let pts: Vec<DVec2> = poly.iter().map(|p| ctx.frame.pixel_of(*p)).collect();
            // Visit order as shade: 0 light teal, last dark teal.
            let f = if n > 1 { k as f64 / (n - 1) as f64 } else { 1.0 };
            let shade = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
            let line = [shade(120.0, 0.0), shade(200.0, 90.0), shade(200.0, 110.0), 255];
            ctx.canvas.polygon(&pts, [line[0], line[1], line[2], 18], (line, 1.4));
            if k < NUMBERED {
                let corner = pts.iter().copied().fold(DVec2::splat(f64::INFINITY), DVec2::min);
                ctx.canvas.queue_label(
                    corner + DVec2::splat(4.0),
                    &format!("{}", k + 1),
                    ctx.font * 0.75,
                    line,
                    6,
                );
            }
        }
    }
}

/// What the legend says the structure overlay shows for ray `id` of `tree`.
pub(super) fn legend_note(scene: &crate::Scene, tree: &crate::RayTree, id: usize) -> String {
    use crate::accel::AccelKind;
    let by_camera_buffer = tree
        .rays
        .get(id)
        .is_some_and(|r| r.kind == RayKind::Primary && r.cost.cells_visited > 0 && r.cost.boxes_tested == 0);
    match scene.acceleration.kind() {
        AccelKind::None => format!("no structure here (accel none): ray #{id} tests every object"),
        AccelKind::Grid => format!("teal: the grid cells ray #{id} walked, numbered in order"),
        AccelKind::Boxes => format!("teal: the object boxes ray #{id} tested, numbered in order"),
        _ if by_camera_buffer => {
            format!("no boxes: the camera buffer answered ray #{id} from one cell (--accel bvh shows a walk)")
        }
        _ => format!("teal: the hierarchy's boxes ray #{id} entered, numbered in order"),
    }
}

/// The polygon where the plane cuts box `b`, in plane coordinates (counter-clockwise), or
/// `None` if it misses the box or only touches it.
fn cut(b: &Aabb, plane: &CrossSection) -> Option<Vec<DVec2>> {
    if !(b.min.is_finite() && b.max.is_finite()) {
        return None;
    }
    let corner = b.corners();
    let d = corner.map(|c| plane.distance(c));
    let mut pts = Vec::new();
    for i in 0..8 {
        for bit in [1, 2, 4] {
            let j = i | bit;
            if j == i {
                continue;
            }
            let (da, db) = (d[i], d[j]);
            if da == 0.0 {
                pts.push(plane.project(corner[i]));
            }
            if (da < 0.0) != (db < 0.0) && da != 0.0 && db != 0.0 {
                let t = da / (da - db);
                pts.push(plane.project(corner[i] + (corner[j] - corner[i]) * t));
            }
        }
    }
    if pts.len() < 3 {
        return None;
    }
    let centre = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
    pts.sort_by(|a, b| (*a - centre).to_angle().total_cmp(&(*b - centre).to_angle()));
    pts.dedup_by(|a, b| (*a - *b).length() < 1e-12);
    (pts.len() >= 3).then_some(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagram::PlaneChoice;
    use glam::DVec3;

    #[test]
    fn the_legend_says_when_the_camera_buffer_answered_the_ray() {
        let scene =
            crate::Scene::from_json_file(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/rtiow-final.json"))
                .unwrap()
                .with_image_size(64, 36);
        let wide = crate::trace_pixel(&scene, 32, 20).unwrap();
        assert!(legend_note(&scene, wide.tree(), 0).contains("camera buffer answered ray #0"));
        let bvh_scene = scene.with_accel(crate::accel::AccelKind::Bvh);
        let bvh = crate::trace_pixel(&bvh_scene, 32, 20).unwrap();
        assert!(legend_note(&bvh_scene, bvh.tree(), 0).contains("hierarchy's boxes ray #0 entered"));
    }

    #[test]
    fn a_box_cut_through_its_middle_gives_its_cross_section() {
        let scene = crate::Scene::builtin_default();
        let trace = crate::trace_pixel(&scene, 320, 240).unwrap();
        let plane = CrossSection::choose(&scene, trace.tree(), PlaneChoice::Horizontal);
        // A cube of side 2 centred on a point of the plane: the cut is a convex polygon
        // whose area is at least the cube's smallest cross-section (4) and at most its
        // largest diagonal section (4·√2·√(3)/√2 ≈ 6.93 for a plane through the centre).
        let c = plane.origin + plane.u * 3.0;
        let b = Aabb { min: c - DVec3::ONE, max: c + DVec3::ONE };
        let poly = cut(&b, &plane).unwrap();
        let area =
            poly.iter().zip(poly.iter().cycle().skip(1)).map(|(a, b)| a.perp_dot(*b)).sum::<f64>() / 2.0;
        assert!((4.0 - 1e-9..=7.0).contains(&area), "{area}");
        // A box far from the plane is not cut.
        let far = plane.origin + plane.normal * 10.0;
        assert!(cut(&Aabb { min: far - DVec3::ONE, max: far + DVec3::ONE }, &plane).is_none());
    }
}
