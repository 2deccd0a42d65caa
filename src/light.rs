//! Light sources.
//!
//! ```json
//! "lights": [ { "position": [5, 10, 5], "color": [1, 0.9, 0.8], "intensity": 1, "name": "key" } ]
//! ```

use crate::Color;
use glam::DVec3;

/// A point light: position, colour and brightness, as in the lecture.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLight {
    /// Name shown by the debugger.
    pub name: Option<String>,
    /// Where the light is.
    pub position: DVec3,
    /// Linear RGB colour.
    pub color: Color,
    /// Brightness, multiplying `color`.
    pub intensity: f64,
}

impl PointLight {
    /// `color × intensity`: the radiance factor used in shading.
    #[must_use]
    pub fn radiance(&self) -> Color {
        self.color * self.intensity
    }
}
