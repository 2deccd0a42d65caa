//! Surface materials: the Phong model plus mirror reflection and transparency.
//!
//! ```json
//! "materials": {
//!   "glass": { "color": [1, 1, 1], "ambient": 0, "diffuse": 0, "specular": 0.5,
//!              "shininess": 200, "reflective": 1, "transparency": 1, "ior": 1.5 }
//! }
//! ```
//!
//! Glossy reflection: a `roughness` above 0 blurs the reflected ray. `"glossy": "square"`
//! (the default) is the lecture's method, a random point in a square of side `roughness`
//! centred on the ideal reflected direction; `"glossy": "phong"` samples a Phong lobe around
//! it, `cos^n` with `n = 2/roughness² − 2`, which has no corners and narrows smoothly.
//!
//! Every field is optional; the defaults give a matte light-grey surface. An object names a
//! material (`"material": "glass"`) or gives one inline (`"material": { "color": [1,0,0] }`).

use crate::Color;

/// A Phong material with Whitted's reflection and transmission coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name (for named materials), shown by the debugger.
    pub name: Option<String>,
    /// Surface colour (linear RGB), scaling ambient and diffuse light.
    pub color: Color,
    /// Ambient coefficient: the share of each light that arrives even in shadow.
    pub ambient: f64,
    /// Lambert diffuse coefficient.
    pub diffuse: f64,
    /// Phong specular coefficient (highlights take the light's colour).
    pub specular: f64,
    /// Phong exponent.
    pub shininess: f64,
    /// Weight of the mirror-reflected ray, in `[0, 1]`.
    pub reflective: f64,
    /// Weight of the refracted ray, in `[0, 1]`.
    pub transparency: f64,
    /// Index of refraction of the material's inside. The outside is the medium the object
    /// sits in: vacuum (1), or the transparent object around it (see
    /// [`tracer::medium`](crate::tracer::medium)).
    pub ior: f64,
    /// Blur of the reflected ray (0: a perfect mirror).
    pub roughness: f64,
    /// How the blurred direction is chosen.
    pub glossy: GlossyLobe,
    /// Where transparent volumes overlap (water filling a glass), the medium of the one
    /// with the higher priority is the one a ray travels in (Schmidt and Budge, 2002); the
    /// surface of a lower-priority object inside it is not there for the ray. Among equal
    /// priorities the object entered last wins. Default 0.
    pub priority: u32,
}

/// The distribution of glossy reflected directions.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum GlossyLobe {
    /// The lecture's: uniform in a square of side `roughness` around the mirror direction.
    #[default]
    Square,
    /// A Phong lobe `cos^n` around the mirror direction, `n = 2/roughness² − 2`.
    Phong,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: None,
            color: Color::splat(0.8),
            ambient: 0.1,
            diffuse: 0.9,
            specular: 0.0,
            shininess: 32.0,
            reflective: 0.0,
            transparency: 0.0,
            ior: 1.5,
            roughness: 0.0,
            glossy: GlossyLobe::Square,
            priority: 0,
        }
    }
}

impl Material {
    /// Whether a hit on this material spawns any secondary ray.
    #[must_use]
    pub fn spawns_secondary(&self) -> bool {
        self.reflective > 0.0 || self.transparency > 0.0
    }
}
