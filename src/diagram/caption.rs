//! Each event of the log in words, as the diagram's caption shows it.

use crate::Scene;
use crate::geometry::RayKind;
use crate::raytree::{Event, RayTree};

fn rgb(c: crate::Color) -> String {
    format!("({:.3}, {:.3}, {:.3})", c.x, c.y, c.z)
}

fn capitalised(s: &str) -> String {
    let mut chars = s.chars();
    chars.next().map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

/// What happens at `step` (1-based: the step-th event), or the scene set-up for step 0.
#[must_use]
pub fn caption(scene: &Scene, tree: &RayTree, step: usize) -> String {
    let [x, y] = tree.pixel;
    let Some(event) = step.checked_sub(1).and_then(|i| tree.events.get(i)) else {
        return format!("The eye looks through pixel ({x}, {y}). No ray has been traced yet.");
    };
    let ray = |id: usize| &tree.rays[id];
    let hit_object = |id: usize| {
        ray(id).hit.as_ref().map_or_else(|| "nothing".to_owned(), |h| scene.object_label(h.object.index))
    };
    match *event {
        Event::Spawn { ray: id, kind, parent } => match (kind, parent) {
            (RayKind::Primary, _) => format!("Primary ray #{id} leaves the eye through pixel ({x}, {y})."),
            (RayKind::Shadow, Some(p)) => format!(
                "Shadow ray #{id} leaves the hit of ray #{p} towards {}.",
                scene.light_label(ray(id).light.unwrap_or(0))
            ),
            (kind, Some(p)) => format!(
                "{} ray #{id} leaves {} (weight {:.3}).",
                if kind == RayKind::Reflected { "Reflected" } else { "Refracted" },
                hit_object(p),
                ray(id).weight
            ),
            (_, None) => format!("Ray #{id} is spawned."),
        },
        Event::Hit { ray: id, t, object } => {
            let side = ray(id)
                .hit
                .as_ref()
                .map_or("", |h| if h.front_face { " from outside" } else { " from inside" });
            if ray(id).kind == RayKind::Shadow {
                format!("Shadow ray #{id} meets {} at t = {}.", scene.object_label(object), t_text(t))
            } else {
                format!("Ray #{id} hits {}{side} at t = {}.", scene.object_label(object), t_text(t))
            }
        }
        Event::Miss { ray: id } => {
            if ray(id).kind == RayKind::Shadow {
                format!("Shadow ray #{id} meets no object on its way to the light.")
            } else {
                format!("Ray #{id} hits nothing: it returns the background {}.", rgb(scene.background))
            }
        }
        Event::ShadowTest { ray: id, light, blocked_by } => match blocked_by {
            Some(o) => format!(
                "Shadow ray to {} is blocked by {} at t = {}: only its ambient share is left.",
                scene.light_label(light),
                scene.object_label(o),
                t_text(ray(id).hit.as_ref().map_or(0.0, |h| h.t))
            ),
            None => format!("Shadow ray #{id} reaches {}: it lights the point.", scene.light_label(light)),
        },
        Event::LightBehind { ray: id, light, n_dot_l } => format!(
            "{} is behind the surface ray #{id} hit (n·l = {n_dot_l:.3}): it cannot light that point, so no shadow ray is cast to it.",
            capitalised(&scene.light_label(light))
        ),
        Event::FresnelSplit { ray: id, reflectance, transmittance, total_internal_reflection } => {
            let f = ray(id).fresnel;
            let (n1, n2) = f.map_or((1.0, 1.0), |f| (f.n1, f.n2));
            if total_internal_reflection {
                format!(
                    "Total internal reflection in {} (n1 = {n1} > n2 = {n2}): R = 1, nothing is transmitted.",
                    hit_object(id)
                )
            } else {
                format!(
                    "Fresnel (Schlick) at {}, n1 = {n1} to n2 = {n2}: R = {reflectance:.3} is reflected, T = {transmittance:.3} transmitted.",
                    hit_object(id)
                )
            }
        }
        Event::LocalShade { ray: id, color } => {
            format!("Local colour at the hit of ray #{id} (ambient + diffuse + specular): {}.", rgb(color))
        }
        Event::Return { ray: id, color } => match ray(id).parent {
            None if scene.settings.samples_per_pixel > 1 || scene.settings.tolerance.is_some() => format!(
                "The primary ray returns this sample's colour {}; the pixel is the mean of its samples.",
                rgb(color)
            ),
            None => format!("The primary ray returns the pixel colour {}.", rgb(color)),
            Some(p) => format!("Ray #{id} returns {} to ray #{p}.", rgb(color)),
        },
    }
}

/// A ray parameter to three decimals, or in scientific notation when three decimals would
/// show 0: the caption of a self-intersection must say t = 2.38e-16, not t = 0.000.
fn t_text(t: f64) -> String {
    if t != 0.0 && t.abs() < 5e-4 { format!("{t:.2e}") } else { format!("{t:.3}") }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tiny_t_is_not_written_as_zero() {
        assert_eq!(super::t_text(2.38e-16), "2.38e-16");
        assert_eq!(super::t_text(0.0687), "0.069");
        assert_eq!(super::t_text(0.0), "0.000");
        assert_eq!(super::t_text(10.1255), "10.126");
    }
}
