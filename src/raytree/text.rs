//! The indented, human-readable form of a ray tree (`rayscope trace --format text`).

use super::{Event, RayRecord, RayTree};
use crate::Color;
use crate::geometry::RayKind;
use std::fmt::Write;

fn rgb(c: Color) -> String {
    format!("({:.4}, {:.4}, {:.4})", c.x, c.y, c.z)
}

fn object_name(r: &RayRecord) -> String {
    match &r.hit {
        Some(h) => match &h.object.name {
            Some(n) => format!("'{n}'"),
            None => format!("object #{}", h.object.index),
        },
        None => String::new(),
    }
}

impl RayTree {
    /// The tree as indented text: one line per ray with its kind, t, object, weight and
    /// returned colour, a line for each Fresnel split and one for each light its hit faces
    /// away from.
    #[must_use]
    pub fn to_text(&self) -> String {
        self.to_text_headed("")
    }

    /// [`RayTree::to_text`] with `prefix` before its first line's `pixel (x, y)`: a tree of
    /// one sample of several is headed `sample k of pixel (x, y)`, since its colour is the
    /// sample's, not the pixel's.
    #[must_use]
    pub fn to_text_headed(&self, prefix: &str) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{prefix}pixel ({}, {}) of '{}': color {}   [{}, {}]",
            self.pixel[0],
            self.pixel[1],
            self.scene,
            rgb(self.color),
            crate::limits::counted(self.rays.len() as u64, "ray"),
            crate::limits::counted(self.events.len() as u64, "event")
        );
        // The lights each ray's hit faces away from, which get no shadow ray.
        let mut behind = vec![Vec::new(); self.rays.len()];
        for (ray, light, n_dot_l) in self.events.iter().filter_map(Event::light_behind) {
            if let Some(list) = behind.get_mut(ray) {
                list.push((light, n_dot_l));
            }
        }
        if let Some(root) = self.rays.first() {
            self.write_ray(&mut out, root, "", "", &behind);
        }
        if self.truncated {
            let _ = writeln!(
                out,
                "(recording stopped at the cap of {} rays; {} more rays were traced but not kept)",
                self.ray_cap, self.unrecorded_rays
            );
        }
        out
    }

    fn write_ray(
        &self,
        out: &mut String,
        r: &RayRecord,
        lead: &str,
        child_lead: &str,
        behind: &[Vec<(usize, f64)>],
    ) {
        let _ = write!(out, "{lead}#{} {}", r.id, r.kind.name());
        if r.kind == RayKind::Shadow {
            let light = r.light.map_or("?".into(), |l| l.to_string());
            match &r.hit {
                Some(h) => {
                    let _ =
                        write!(out, " -> light {light}: blocked by {} at t={}", object_name(r), t_text(h.t));
                }
                None => {
                    let _ = write!(out, " -> light {light}: reached, returns {}", rgb(r.color));
                }
            }
            let _ = writeln!(out, "  cost: {}", r.cost.describe());
            return;
        }
        match &r.hit {
            Some(h) => {
                let side = if h.front_face { "outside" } else { "inside" };
                let _ = write!(out, "  t={}  hit {} ({side})", t_text(h.t), object_name(r));
            }
            None => out.push_str("  miss (background)"),
        }
        let _ = write!(out, "  weight {:.4}", r.weight);
        if let Some(local) = r.local {
            let _ = write!(out, "  local {}", rgb(local));
        }
        let _ = write!(out, "  returns {}", rgb(r.color));
        if let Some(stop) = r.stop {
            let _ = write!(out, "  [{}]", stop.name());
        }
        let _ = writeln!(out, "  cost: {}", r.cost.describe());
        if let Some(f) = &r.fresnel {
            let cos_t = f.cos_t.map_or("-".into(), |c| format!("{c:.4}"));
            let tir = if f.total_internal_reflection { "  total internal reflection" } else { "" };
            let _ = writeln!(
                out,
                "{child_lead}   fresnel: n1={} n2={} cos_i={:.4} cos_t={cos_t} R={:.4} T={:.4}{tir}",
                f.n1, f.n2, f.cos_i, f.reflectance, f.transmittance
            );
        }
        for (light, n_dot_l) in behind.get(r.id).into_iter().flatten() {
            let _ = writeln!(
                out,
                "{child_lead}   light {light}: behind the surface (n·l={n_dot_l:.4}), no shadow ray"
            );
        }
        let children: Vec<_> = self.children(r.id).collect();
        for (i, child) in children.iter().enumerate() {
            let last = i + 1 == children.len();
            let (l, c) = if last { ("└─ ", "   ") } else { ("├─ ", "│  ") };
            self.write_ray(out, child, &format!("{child_lead}{l}"), &format!("{child_lead}{c}"), behind);
        }
    }
}

/// A ray parameter to four decimals, or in scientific notation when it is so small that
/// four decimals would show 0 (a self-intersection's t of 1e-16 must not read as 0).
fn t_text(t: f64) -> String {
    if t != 0.0 && t.abs() < 1e-3 { format!("{t:.2e}") } else { format!("{t:.4}") }
}
