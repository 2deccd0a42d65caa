//! Light sources: point lights, and area lights for soft shadows.
//!
//! ```json
//! "lights": [
//!   { "position": [5, 10, 5], "color": [1, 0.9, 0.8], "intensity": 1, "name": "key" },
//!   { "type": "rect", "position": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 1], "name": "panel" },
//!   { "type": "sphere", "position": [-3, 3, 2], "radius": 0.5 }
//! ]
//! ```
//!
//! A point light has one position. A `rect` light is the parallelogram centred on `position`
//! with edges `u` and `v` (its size is their lengths); a `sphere` light is a ball of
//! `radius`. Each shadow ray to an area light goes to a point sampled uniformly on it, so a
//! pixel's samples together see how much of the light a point sees: a soft shadow.

use crate::Color;
use glam::DVec3;

/// The extent of a light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightArea {
    /// A point.
    Point,
    /// A parallelogram `position + (a − ½)·u + (b − ½)·v`, `a, b ∈ [0, 1]`.
    Rect {
        /// First edge.
        u: DVec3,
        /// Second edge.
        v: DVec3,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
}

/// A light: position, colour and brightness, as in the lecture, and an extent.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// Name shown by the debugger.
    pub name: Option<String>,
    /// Where the light is (its centre for area lights).
    pub position: DVec3,
    /// Linear RGB colour.
    pub color: Color,
    /// Brightness, multiplying `color`.
    pub intensity: f64,
    /// Point or area.
    pub area: LightArea,
}

impl Light {
    /// A point light.
    #[must_use]
    pub fn point(position: DVec3, color: Color, intensity: f64) -> Light {
        Light { name: None, position, color, intensity, area: LightArea::Point }
    }

    /// `color × intensity`: the radiance factor used in shading.
    #[must_use]
    pub fn radiance(&self) -> Color {
        self.color * self.intensity
    }

    /// Whether shadow rays sample points on the light.
    #[must_use]
    pub fn is_area(&self) -> bool {
        !matches!(self.area, LightArea::Point)
    }

    /// The point a shadow ray aims at, for two uniform numbers `u` (ignored by point lights).
    #[must_use]
    pub fn sample_point(&self, u: [f64; 2]) -> DVec3 {
        match self.area {
            LightArea::Point => self.position,
            LightArea::Rect { u: eu, v: ev } => self.position + eu * (u[0] - 0.5) + ev * (u[1] - 0.5),
            LightArea::Sphere { radius } => {
                // Uniform on the sphere: z uniform in [-1, 1], longitude uniform.
                let z = 1.0 - 2.0 * u[0];
                let r = (1.0 - z * z).max(0.0).sqrt();
                let phi = std::f64::consts::TAU * u[1];
                self.position + DVec3::new(r * phi.cos(), r * phi.sin(), z) * radius
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_samples_cover_the_rectangle_and_stay_on_it() {
        let l = Light {
            area: LightArea::Rect { u: DVec3::new(2.0, 0.0, 0.0), v: DVec3::new(0.0, 0.0, 1.0) },
            ..Light::point(DVec3::new(0.0, 4.0, 0.0), Color::ONE, 1.0)
        };
        assert_eq!(l.sample_point([0.5, 0.5]), l.position);
        assert_eq!(l.sample_point([0.0, 0.0]), DVec3::new(-1.0, 4.0, -0.5));
        assert_eq!(l.sample_point([1.0, 1.0]), DVec3::new(1.0, 4.0, 0.5));
    }

    #[test]
    fn sphere_samples_lie_on_the_sphere() {
        let l =
            Light { area: LightArea::Sphere { radius: 0.5 }, ..Light::point(DVec3::ONE, Color::ONE, 1.0) };
        for i in 0..50 {
            let p = l.sample_point([f64::from(i) / 50.0, f64::from(i * 7 % 50) / 50.0]);
            assert!(((p - l.position).length() - 0.5).abs() < 1e-12);
        }
    }
}
