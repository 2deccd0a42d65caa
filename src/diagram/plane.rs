//! The cross-section plane the 2D view is drawn in.

use crate::raytree::RayTree;
use crate::{Camera, Scene};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// Which plane to cut the scene with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaneChoice {
    /// The plane of incidence at the primary ray's first hit: it holds the eye, the primary
    /// ray and the surface normal, so the first reflected and refracted rays lie in it.
    #[default]
    Incidence,
    /// The camera's horizontal plane through the primary ray.
    Horizontal,
    /// The camera's vertical plane through the primary ray.
    Vertical,
}

impl PlaneChoice {
    /// The name used on the command line and in the legend.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            PlaneChoice::Incidence => "incidence",
            PlaneChoice::Horizontal => "horizontal",
            PlaneChoice::Vertical => "vertical",
        }
    }
}

/// A plane with an orthonormal frame: `u` runs along the primary ray (right in the
/// drawing), `v` is up in the drawing, `normal = u × v`.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSection {
    /// The plane actually used (differs from the request after a fallback).
    pub choice: PlaneChoice,
    /// A point of the plane (the eye).
    pub origin: DVec3,
    /// In-plane x axis.
    pub u: DVec3,
    /// In-plane y axis.
    pub v: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Why this plane, in words, for the legend.
    pub reason: String,
}

impl CrossSection {
    /// The plane for `tree`'s pixel. Falls back to the horizontal plane (then the vertical
    /// one) when the requested one is undefined (a miss, or a normal along the ray).
    #[must_use]
    pub fn choose(scene: &Scene, tree: &RayTree, choice: PlaneChoice) -> CrossSection {
        let cam = &scene.camera;
        let primary = tree.rays.first();
        let d = primary.map_or(cam.forward, |r| r.direction);
        let eye = primary.map_or(cam.position, |r| r.origin);
        let build = |choice, normal: DVec3, reason: String| {
            let normal = normal.try_normalize()?;
            let u = d;
            let mut v = normal.cross(u).normalize();
            // Keep the drawing's up on the camera's up side; in a plane that holds no up
            // (a horizontal one) the camera's left is up, so the drawing is seen from above.
            let up_side = v.dot(cam.up);
            let side = if choice != PlaneChoice::Horizontal && up_side.abs() > 1e-3 {
                up_side
            } else {
                -v.dot(cam.right)
            };
            if side < 0.0 {
                v = -v;
            }
            let normal = u.cross(v);
            Some(CrossSection { choice, origin: eye, u, v, normal, reason })
        };
        let horizontal = |why: &str| {
            build(PlaneChoice::Horizontal, d.cross(cam.right), format!("camera's horizontal plane{why}"))
                .or_else(|| build(PlaneChoice::Vertical, d.cross(cam.up), "camera's vertical plane".into()))
        };
        let plane = match choice {
            PlaneChoice::Incidence => match primary.and_then(|r| r.hit.as_ref()) {
                None => horizontal(" (the primary ray misses: no plane of incidence)"),
                Some(hit) if d.cross(hit.normal).length() < 1e-6 => {
                    horizontal(" (normal incidence: the plane of incidence is undefined)")
                }
                Some(hit) => build(
                    PlaneChoice::Incidence,
                    d.cross(hit.normal),
                    "plane of incidence: eye, primary ray and normal at the first hit".into(),
                ),
            },
            PlaneChoice::Horizontal => horizontal(""),
            PlaneChoice::Vertical => {
                build(PlaneChoice::Vertical, d.cross(cam.up), "camera's vertical plane".into())
            }
        };
        plane.unwrap_or_else(|| fallback(cam, eye))
    }

    /// Signed distance of `p` from the plane.
    #[must_use]
    pub fn distance(&self, p: DVec3) -> f64 {
        (p - self.origin).dot(self.normal)
    }

    /// The orthogonal projection of `p` into plane coordinates.
    #[must_use]
    pub fn project(&self, p: DVec3) -> DVec2 {
        let q = p - self.origin;
        DVec2::new(q.dot(self.u), q.dot(self.v))
    }
}

fn fallback(cam: &Camera, eye: DVec3) -> CrossSection {
    CrossSection {
        choice: PlaneChoice::Horizontal,
        origin: eye,
        u: cam.forward,
        v: cam.right,
        normal: cam.forward.cross(cam.right),
        reason: "camera's horizontal plane".into(),
    }
}
