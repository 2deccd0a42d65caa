//! Predict steps: the class guesses where a ray will go by pointing at the cross-section,
//! and the guess is scored against the ray the tracer spawned.

use crate::diagram::CrossSection;
use crate::raytree::RayRecord;
use glam::DVec2;

/// How far a guess was from the true ray, in the cross-section plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Angle between the guessed direction (from the ray's start to the guess) and the
    /// ray's direction as drawn, in degrees (0 to 180).
    pub angle_degrees: f64,
    /// Distance from the guess to the ray (the half-line from its start), in world units.
    pub distance: f64,
}

impl Score {
    /// The score in words, for the class.
    #[must_use]
    pub fn describe(&self) -> String {
        let verdict = match self.angle_degrees {
            a if a < 3.0 => "spot on",
            a if a < 10.0 => "close",
            a if a < 30.0 => "roughly right",
            _ => "off",
        };
        format!(
            "{verdict}: the guess was {:.1}° from the true direction and {:.2} units from the ray",
            self.angle_degrees, self.distance
        )
    }
}

/// Scores `guess` (a point of `plane`) against `ray`: the angle at the ray's start
/// between guess and direction, and the distance from the guess to the half-line.
#[must_use]
pub fn score(plane: &CrossSection, ray: &RayRecord, guess: DVec2) -> Score {
    let start = plane.project(ray.origin);
    let dir = DVec2::new(ray.direction.dot(plane.u), ray.direction.dot(plane.v)).normalize_or_zero();
    let to_guess = guess - start;
    let angle_degrees = match (to_guess.try_normalize(), dir == DVec2::ZERO) {
        (Some(g), false) => g.dot(dir).clamp(-1.0, 1.0).acos().to_degrees(),
        // A guess on the start itself, or a ray seen end-on: no direction to compare.
        _ => 0.0,
    };
    let along = to_guess.dot(dir).max(0.0);
    let distance = (start + dir * along - guess).length();
    Score { angle_degrees, distance }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;
    use crate::diagram::PlaneChoice;
    use crate::render::trace_pixel;

    #[test]
    fn a_guess_on_the_ray_scores_zero_and_one_beside_it_scores_its_offset() {
        let scene = Scene::builtin_default();
        let (w, h) = (scene.camera.width, scene.camera.height);
        let trace = trace_pixel(&scene, w / 2, h / 2).unwrap();
        let tree = &trace.samples[0];
        let plane = CrossSection::choose(&scene, tree, PlaneChoice::Incidence);
        let ray = &tree.rays[0];
        let start = plane.project(ray.origin);
        let dir = DVec2::new(ray.direction.dot(plane.u), ray.direction.dot(plane.v)).normalize();
        let on = score(&plane, ray, start + dir * 3.0);
        assert!(on.angle_degrees < 1e-6 && on.distance < 1e-9, "{on:?}");
        // Three units along, one unit to the side: atan(1/3) and a distance of one.
        let side = dir.perp();
        let off = score(&plane, ray, start + dir * 3.0 + side);
        assert!((off.angle_degrees - (1.0f64 / 3.0).atan().to_degrees()).abs() < 1e-9, "{off:?}");
        assert!((off.distance - 1.0).abs() < 1e-9, "{off:?}");
        // Behind the start: the distance is to the start itself.
        let back = score(&plane, ray, start - dir * 2.0);
        assert!((back.angle_degrees - 180.0).abs() < 1e-6 && (back.distance - 2.0).abs() < 1e-9);
        assert!(off.describe().contains("18.4°"), "{}", off.describe());
    }
}
