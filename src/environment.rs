//! Environment maps: a latitude–longitude image seen by every ray that hits nothing.
//!
//! ```json
//! "environment": { "image": "sky.png", "intensity": 1, "rotation": 90 }
//! ```
//!
//! `image` is a PNG (sRGB, converted to linear), relative to the scene file. The direction
//! `(x, y, z)` maps to longitude `atan2(x, −z) + rotation` (the image centre is seen looking
//! along −z) and latitude `acos(y)` (the top row is straight up).

use crate::Color;
use glam::DVec3;
use std::path::Path;

/// A decoded latitude–longitude map.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Linear colours, row-major from the top.
    pub texels: Vec<Color>,
    /// Multiplies every texel.
    pub intensity: f64,
    /// Turns the map about the vertical axis, in degrees.
    pub rotation_degrees: f64,
}

fn srgb_to_linear(c: u8) -> f64 {
    let s = f64::from(c) / 255.0;
    if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) }
}

impl Environment {
    /// Reads a PNG; the error says what went wrong with which file.
    pub fn load(path: &Path, intensity: f64, rotation_degrees: f64) -> Result<Environment, String> {
        let pixmap = tiny_skia::Pixmap::load_png(path)
            .map_err(|e| format!("cannot read PNG {}: {e}", path.display()))?;
        let texels = pixmap
            .pixels()
            .iter()
            .map(|p| {
                let c = p.demultiply();
                Color::new(srgb_to_linear(c.red()), srgb_to_linear(c.green()), srgb_to_linear(c.blue()))
            })
            .collect();
        Ok(Environment {
            width: pixmap.width(),
            height: pixmap.height(),
            texels,
            intensity,
            rotation_degrees,
        })
    }

    /// The colour seen along the unit direction `d` (bilinear, wrapping in longitude).
    #[must_use]
    pub fn lookup(&self, d: DVec3) -> Color {
        let lon = d.x.atan2(-d.z) + self.rotation_degrees.to_radians();
        let lat = d.y.clamp(-1.0, 1.0).acos();
        let u = (lon / std::f64::consts::TAU + 0.5).rem_euclid(1.0);
        let v = lat / std::f64::consts::PI;
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let (x, y) = (u * w - 0.5, (v * h - 0.5).clamp(0.0, h - 1.0));
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |xi: f64, yi: f64| {
            let xi = (xi as i64).rem_euclid(i64::from(self.width)) as usize;
            let yi = (yi as i64).clamp(0, i64::from(self.height) - 1) as usize;
            self.texels[yi * self.width as usize + xi]
        };
        let top = texel(x0, y0) * (1.0 - fx) + texel(x0 + 1.0, y0) * fx;
        let bottom = texel(x0, y0 + 1.0) * (1.0 - fx) + texel(x0 + 1.0, y0 + 1.0) * fx;
        (top * (1.0 - fy) + bottom * fy) * self.intensity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_tone() -> Environment {
        // Top half white, bottom half red, 8 × 4.
        let texels = (0..32).map(|i| if i < 16 { Color::ONE } else { Color::new(1.0, 0.0, 0.0) }).collect();
        Environment { width: 8, height: 4, texels, intensity: 2.0, rotation_degrees: 0.0 }
    }

    #[test]
    fn up_is_the_top_row_and_down_the_bottom() {
        let e = two_tone();
        assert_eq!(e.lookup(DVec3::Y), Color::splat(2.0));
        assert_eq!(e.lookup(-DVec3::Y), Color::new(2.0, 0.0, 0.0));
    }

    #[test]
    fn lookups_are_finite_everywhere() {
        let e = two_tone();
        for d in [DVec3::X, -DVec3::X, DVec3::Z, -DVec3::Z, DVec3::new(1e-300, 1.0, 0.0)] {
            assert!(e.lookup(d.normalize()).is_finite());
        }
    }
}
