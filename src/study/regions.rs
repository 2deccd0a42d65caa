//! The regions of an image where methods differ most, found from the scene and the
//! reference: edges (where the reference changes sharply), penumbrae (points that see part
//! of an area light), defocus (points whose blur circle is wider than a pixel) and glossy
//! reflections (rough mirrors seen directly).

use crate::geometry::Ray;
use crate::{Image, Scene};

/// A mask per region, one flag per pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Regions {
    /// Where the reference's brightness changes by more than 0.1 to a neighbour.
    pub edges: Vec<bool>,
    /// Where the point seen through the pixel centre sees part, not all or none, of an
    /// area light.
    pub penumbra: Vec<bool>,
    /// Where the point seen is blurred over more than one pixel by the lens.
    pub defocus: Vec<bool>,
    /// Where the object seen is a rough (glossy) reflector.
    pub glossy: Vec<bool>,
}

/// Shadow rays per axis of an area light when looking for penumbrae.
const PROBES: usize = 6;

impl Regions {
    /// The regions of `scene` as `reference` shows it (both at the same size).
    #[must_use]
    pub fn find(scene: &Scene, reference: &Image) -> Regions {
        let (w, h) = (reference.width as usize, reference.height as usize);
        let luma = |i: usize| {
            let p = reference.pixels[i];
            0.2126 * p.x + 0.7152 * p.y + 0.0722 * p.z
        };
        let mut edges = vec![false; w * h];
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                let right = x + 1 < w && (luma(i) - luma(i + 1)).abs() > 0.1;
                let down = y + 1 < h && (luma(i) - luma(i + w)).abs() > 0.1;
                if right {
                    edges[i] = true;
                    edges[i + 1] = true;
                }
                if down {
                    edges[i] = true;
                    edges[i + w] = true;
                }
            }
        }
        let mut penumbra = vec![false; w * h];
        let mut defocus = vec![false; w * h];
        let mut glossy = vec![false; w * h];
        let cam = &scene.camera;
        let [_, half_height] = cam.half_extent();
        // World size of one pixel at unit distance along the view.
        let pixel_angle = 2.0 * half_height / h.max(1) as f64;
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                let ray: Ray = cam.ray(x as f64 + 0.5, y as f64 + 0.5);
                let Some((object, t)) = scene.intersect(&ray) else { continue };
                let surface = scene.objects[object].shape.surface(&ray, t);
                let material = &scene.materials[scene.objects[object].material];
                glossy[i] = material.roughness > 0.0 && material.reflective > 0.0;
                if cam.has_lens() {
                    // Thin lens: a point at depth z is blurred, in the plane of focus at
                    // distance f, over a circle of diameter A·|z − f|/z; compare it with
                    // the size of a pixel there, f times its size at unit distance.
                    let z = (surface.point - cam.position).dot(cam.forward);
                    let f = cam.focus_distance;
                    let blur = cam.aperture * (z - f).abs() / z.max(1e-12);
                    defocus[i] = blur > pixel_angle * f;
                }
                penumbra[i] = scene.lights.iter().filter(|l| l.is_area()).any(|light| {
                    let mut seen = 0;
                    for a in 0..PROBES {
                        for b in 0..PROBES {
                            let u = [(a as f64 + 0.5) / PROBES as f64, (b as f64 + 0.5) / PROBES as f64];
                            let to = crate::geometry::spawn_ray_to(&surface, light.sample_point(u));
                            if scene.occluded(&to).is_none() {
                                seen += 1;
                            }
                        }
                    }
                    seen > 0 && seen < PROBES * PROBES
                });
            }
        }
        Regions { edges, penumbra, defocus, glossy }
    }

    /// The regions with their names.
    pub fn named(&self) -> impl Iterator<Item = (&'static str, &[bool])> {
        [
            ("edges", self.edges.as_slice()),
            ("penumbra", self.penumbra.as_slice()),
            ("defocus", self.defocus.as_slice()),
            ("glossy", self.glossy.as_slice()),
        ]
        .into_iter()
    }
}
