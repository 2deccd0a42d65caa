//! What rayscope decided for a scene and why: the acceleration structure, the Whitted path
//! or sampling, which random dimensions are sampled, uniform or adaptive sampling, and the
//! numerical methods. `rayscope check` prints these; the app shows them beside the scene.
//!
//! Nothing is paid for a feature a scene does not use: a dimension that is not listed here
//! draws no random number, and with one sample and no sampled dimension every pixel is one
//! primary ray through its centre, exactly the classic recursive tracer.

use super::Scene;
use crate::accel::{AccelKind, BVH_THRESHOLD};
use crate::geometry::Shape;
use crate::limits;

/// One decision: what was chosen, and the reason.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Decision {
    /// What the decision is about (`structure`, `path`, `sampled`, `samples`, `methods`).
    pub topic: &'static str,
    /// What was chosen.
    pub choice: String,
    /// Why.
    pub why: String,
}

impl Scene {
    /// The random dimensions the scene samples, in the order a sample draws them.
    #[must_use]
    pub fn sampled_dimensions(&self) -> Vec<String> {
        let mut dims = Vec::new();
        if self.settings.samples_per_pixel > 1 {
            dims.push("pixel position (anti-aliasing)".to_string());
        }
        if self.camera.has_lens() {
            dims.push(format!("lens point (depth of field, aperture {:.3})", self.camera.aperture));
        }
        let moving = self.objects.iter().filter(|o| matches!(o.shape, Shape::MovingSphere(_))).count();
        if self.camera.has_shutter() && moving > 0 {
            dims.push(format!(
                "shutter time (motion blur of {})",
                limits::counted(moving as u64, "moving sphere")
            ));
        }
        let area: Vec<String> = self
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_area())
            .map(|(i, l)| l.name.clone().map_or(format!("light {i}"), |n| format!("'{n}'")))
            .collect();
        if !area.is_empty() {
            dims.push(format!(
                "points on {} {} (soft shadows)",
                limits::noun_for(area.len() as u64, "area light"),
                area.join(", ")
            ));
        }
        let glossy = self.materials.iter().filter(|m| m.roughness > 0.0 && m.reflective > 0.0).count();
        if glossy > 0 && self.settings.max_depth > 0 {
            dims.push(format!(
                "glossy directions ({})",
                limits::counted(glossy as u64, "rough reflective material")
            ));
        }
        dims
    }

    /// What rayscope decided for this scene, and why.
    #[must_use]
    pub fn decisions(&self) -> Vec<Decision> {
        let mut out = Vec::new();
        let asked = self.settings.accel;
        let used = self.acceleration.kind();
        let bounded = self.objects.iter().filter(|o| o.shape.bounds(self.camera.shutter).is_some()).count();
        let why = if asked == AccelKind::Auto {
            if used == AccelKind::None {
                format!(
                    "auto: {} is under {BVH_THRESHOLD}, so testing each one costs \
                     less than walking a hierarchy",
                    limits::counted(bounded as u64, "bounded object")
                )
            } else {
                format!(
                    "auto: {bounded} bounded objects (at least {BVH_THRESHOLD}): a 4-wide hierarchy tests \
                     a few boxes instead of every object"
                )
            }
        } else {
            format!("settings.accel asks for {}", asked.name())
        };
        let why = match &*self.acceleration {
            crate::accel::Accel::Grid(grid) => {
                let [x, y, z] = grid.resolution();
                let asked = self.settings.grid_resolution;
                match asked.filter(|&r| r != [x, y, z]) {
                    Some([ax, ay, az]) => format!(
                        "{why}; {x}×{y}×{z} cells: settings.grid_resolution {ax}×{ay}×{az} was halved until \
                         it fits the grid's limits ({} cells, {} cell entries)",
                        crate::accel::grid::MAX_CELLS,
                        crate::accel::grid::MAX_ENTRIES
                    ),
                    None if asked.is_some() => {
                        format!("{why}; {x}×{y}×{z} cells, as settings.grid_resolution asks")
                    }
                    None => format!("{why}; {x}×{y}×{z} cells, about 3·∛N along the longest side"),
                }
            }
            _ => why,
        };
        out.push(Decision { topic: "structure", choice: used.name().to_string(), why });
        if let Some(b) = &self.camera_buffer {
            let size = b.size();
            out.push(Decision {
                topic: "camera rays",
                choice: "camera buffer".to_string(),
                why: format!(
                    "each camera ray tests the objects listed for its cell of the focus plane, nearest \
                     first, instead of walking the hierarchy: {} cells, {} entries, {} tested on every ray, {}",
                    size.cells,
                    size.entries,
                    limits::counted(size.always as u64, "object"),
                    limits::fmt_bytes(size.bytes as u128)
                ),
            });
        }
        for (light, b) in self.lights.iter().zip(&self.light_buffers) {
            let Some(b) = b else { continue };
            let size = b.size();
            out.push(Decision {
                topic: "shadow rays",
                choice: format!(
                    "light buffer for {}",
                    light.name.as_deref().map_or("a point light".into(), |n| format!("'{n}'"))
                ),
                why: format!(
                    "each shadow ray to this point light tests only the objects listed for its direction \
                     from the light: {} cells, {} entries, {} tested on every ray, {}",
                    size.cells,
                    size.entries,
                    limits::counted(size.always as u64, "object"),
                    limits::fmt_bytes(size.bytes as u128)
                ),
            });
        }

        let dims = self.sampled_dimensions();
        let spp = self.settings.samples_per_pixel;
        let sampler = self.settings.sampler();
        let (choice, why) = if spp <= 1 && dims.is_empty() {
            (
                "Whitted".to_string(),
                "one sample per pixel and nothing to sample: one primary ray through each pixel's centre"
                    .to_string(),
            )
        } else if spp <= 1 && sampler == crate::sampling::Sampler::Regular {
            (
                "sampled, 1 regular sample per pixel".to_string(),
                "a single regular sample takes each sampled effect at one fixed point (the lens centre, \
                 the middle of the shutter, the centre of each area light): no noise, but no blur or \
                 soft shadow either; raise samples_per_pixel to see them"
                    .to_string(),
            )
        } else if spp <= 1 {
            (
                format!("sampled, 1 {} sample per pixel", sampler.name()),
                "the scene has sampled effects but takes one sample of them: expect noise; raise \
                 samples_per_pixel"
                    .to_string(),
            )
        } else {
            let why = match self.settings.sampler {
                Some(_) => format!("settings.sampler is {}", sampler.name()),
                None => format!("{} is the default for more than one sample", sampler.name()),
            };
            (format!("sampled, {spp} {} samples per pixel", sampler.name()), why)
        };
        out.push(Decision { topic: "path", choice, why });
        if !dims.is_empty() {
            out.push(Decision {
                topic: "sampled",
                choice: dims.join("; "),
                why: "each comes from the pixel's sample source, one dimension per effect".to_string(),
            });
        }
        if spp > 1 {
            let (choice, why) = match self.settings.adaptive() {
                Some(a) => (
                    format!("adaptive, {} to {spp} per pixel", a.min_samples),
                    format!(
                        "settings.tolerance {}: a pixel stops once the standard error of its mean is at most that",
                        limits::fmt_number(a.tolerance)
                    ),
                ),
                None => (format!("uniform, {spp} per pixel"), "no settings.tolerance".to_string()),
            };
            out.push(Decision { topic: "samples", choice, why });
        }
        let m = &self.settings.methods;
        let (choice, why) = if m.is_default() {
            (
                "robust".to_string(),
                "the defaults: error-bounded ray offsets, the stable quadratic, the watertight triangle test"
                    .to_string(),
            )
        } else {
            (
                format!(
                    "offset {}, sphere {}, triangle {}",
                    m.offset.name(),
                    serde_name(&m.sphere),
                    serde_name(&m.triangle)
                ),
                "the scene chose naive methods, for teaching: expect the failures they show".to_string(),
            )
        };
        out.push(Decision { topic: "methods", choice, why });
        out
    }
}

/// The name a value has in scene files.
fn serde_name(v: &impl serde::Serialize) -> String {
    serde_json::to_value(v).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}
