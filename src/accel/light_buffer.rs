//! The light buffer of Haines and Greenberg (1986): for a point light, a cube of directions
//! around the light, each of its cells listing the primitives whose bounding box meets
//! some direction of the cell. A shadow ray towards the light lies, seen from the light, in
//! one direction, so only the primitives of that direction's cell can block it.
//!
//! On a scene of many small objects a shadow query then tests a handful of primitives and
//! no boxes at all, where a hierarchy walks several levels first. The answer is exact: the
//! lists are conservative (a margin far above every rounding error of the query), the
//! primitive tests are the scene's own, and a ray the buffer cannot vouch for (one that does
//! not end at the light, or starts too near it or too far) is left to the hierarchy.

use super::cells::{BufferSize, CellLists, Extent, scene_size, widen};
use super::{Cost, first_hit};
use crate::geometry::{Aabb, Ray};
use glam::DVec3;

/// One point light's buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct LightBuffer {
    light: DVec3,
    /// The six faces' cells, their coordinates in `[−1, 1]²`; tested on every ray, the
    /// primitives within `2·near` of the light and the unbounded ones.
    cells: CellLists,
    /// A ray must end within this of the light (per axis), and start at least this far
    /// from it: `1e-4` of the scene's size.
    near: f64,
    /// A ray starting farther than this from the light (per axis) is left to the hierarchy.
    far: f64,
}

/// The face a direction `w` (from the light) falls on, and its two coordinates scaled by
/// the major component: `(face, u, v, |major|)`. Faces 0–5 are +x, −x, +y, −y, +z, −z; the
/// coordinates are the components after the major one, in the order y z, z x, x y.
#[inline(always)]
fn face_of(w: DVec3) -> (usize, f64, f64, f64) {
    let a = w.abs();
    if a.x >= a.y && a.x >= a.z {
        (usize::from(w.x < 0.0), w.y, w.z, a.x)
    } else if a.y >= a.z {
        (2 + usize::from(w.y < 0.0), w.z, w.x, a.y)
    } else {
        (4 + usize::from(w.z < 0.0), w.x, w.y, a.z)
    }
}

/// The extents on each face of primitive `index`, whose box is `(lo, hi)` relative to the
/// light and at least `near` from it.
/// `None` if a face's list cannot grow (out of memory: no buffer is made).
fn extents(index: u32, lo: DVec3, hi: DVec3, near: f64, faces: &mut [Vec<Extent>]) -> Option<()> {
    for (axis, p, q) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        for negative in [false, true] {
            // Depth along the face's axis, as the query's `|major|`.
            let (z0, z1) = if negative { (-hi[axis], -lo[axis]) } else { (lo[axis], hi[axis]) };
            if z1 < near {
                continue; // no point of the box lies on this side far enough out
            }
            let z0 = z0.max(near);
            // `x / z` over a box is extreme at its corners.
            let range = |a: f64, b: f64| {
                let c = [a / z0, a / z1, b / z0, b / z1];
                widen(
                    c.into_iter().fold(f64::INFINITY, f64::min),
                    c.into_iter().fold(f64::NEG_INFINITY, f64::max),
                )
            };
            let (u0, u1) = range(lo[p], hi[p]);
            let (v0, v1) = range(lo[q], hi[q]);
            if u0 <= 1.0 && u1 >= -1.0 && v0 <= 1.0 && v1 >= -1.0 {
                let face = &mut faces[2 * axis + usize::from(negative)];
                face.try_reserve(1).ok()?;
                face.push((index, [u0, u1, v0, v1]));
            }
        }
    }
    Some(())
}

impl LightBuffer {
    /// The buffer of a point light at `light` over primitives with these bounds (`None`:
    /// unbounded); `None` if no buffer can help (no bounded primitive, bounds that are not
    /// finite, or lists too long to hold).
    #[must_use]
    pub fn build(light: DVec3, bounds: &[Option<Aabb>]) -> Option<LightBuffer> {
        let scale = scene_size(light.abs().max_element(), bounds)?;
        let near = scale * 1e-4;
        let far = scale * 1e3;
        let mut always = Vec::new();
        let mut on: [Vec<Extent>; 6] = Default::default();
        for (i, b) in bounds.iter().enumerate() {
            let Some(b) = b else {
                always.push(i as u32);
                continue;
            };
            let (lo, hi) = (b.min - light, b.max - light);
            if DVec3::ZERO.max(lo).max(-hi).max_element() < 2.0 * near {
                always.push(i as u32);
                continue;
            }
            extents(i as u32, lo, hi, near, &mut on)?;
        }
        let cells = CellLists::build(&on, [-1.0, 1.0, -1.0, 1.0], always)?;
        Some(LightBuffer { light, cells, near, far })
    }

    /// Its cells (over the six faces), entries and bytes.
    #[must_use]
    pub fn size(&self) -> BufferSize {
        self.cells.size(std::mem::size_of::<Self>())
    }

    /// Some hit of the shadow ray `ray` before `ray.t_max`, if the buffer can answer:
    /// `None` when it cannot (the ray does not end within `near` of the light, or starts
    /// nearer than that or farther than `far`), and the caller asks the hierarchy.
    ///
    /// Why the lists suffice: a point `q` the ray could hit lies on the segment from the
    /// ray's origin `o` to (within rounding of) the light `L`, so its direction from `L` is
    /// that of `o − L`, up to an angle of about `1e-16·|o − L| / |q − L|`. Primitives
    /// within `2·near` of the light are tested anyway, so `|q − L| ≥ near` and, with
    /// `|o − L| ≤ √3·far`, the angle is below `2e-8`, far inside the lists' margin.
    #[inline]
    pub fn occluded<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<Option<(usize, f64)>> {
        let end = ray.origin + ray.direction * ray.t_max;
        let (face, u, v, m) = face_of(ray.origin - self.light);
        if !((end - self.light).abs().max_element() <= self.near && m >= self.near && m <= self.far) {
            return None;
        }
        cost.cell();
        if let Some(hit) = first_hit(self.cells.always().iter().copied(), ray, cost, &mut test) {
            return Some(Some(hit));
        }
        // One division for both coordinates: the reciprocal's rounding is far inside the margin.
        let inv = 1.0 / m;
        Some(first_hit(self.cells.list(face, u * inv, v * inv).iter().copied(), ray, cost, &mut test))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Shape, Sphere};
    use crate::sampling::SampleRng;

    /// Spheres scattered in a cube, of sizes from tiny to large.
    fn cloud(n: u64, seed: u32) -> Vec<Sphere> {
        let u = |i: u64, d: u32| SampleRng::new(i, seed).get(d);
        (0..n)
            .map(|i| Sphere {
                center: DVec3::new(u(i, 0) * 20.0 - 10.0, u(i, 1) * 20.0 - 10.0, u(i, 2) * 20.0 - 10.0),
                radius: 0.01 + u(i, 3).powi(3) * 2.0,
            })
            .collect()
    }

    /// The shadow ray from `from` to `light`, as `spawn_ray_to` makes it.
    fn shadow(from: DVec3, light: DVec3) -> Ray {
        crate::geometry::shadow_ray(from, light, DVec3::Y)
    }

    /// Whether the plain loop finds something between `ray`'s origin and its end.
    fn blocked(spheres: &[Sphere], ray: &Ray) -> bool {
        spheres.iter().any(|s| s.intersect(ray).is_some())
    }

    #[test]
    fn it_finds_a_blocker_exactly_when_the_plain_loop_does() {
        let mut answered = 0;
        let mut blocked_rays = 0;
        for (seed, light) in [
            (1, DVec3::new(40.0, 60.0, 20.0)),
            (2, DVec3::new(0.5, 0.25, -0.75)),
            (3, DVec3::new(0.0, 12.0, 0.0)),
        ] {
            let spheres = cloud(400, seed);
            let bounds: Vec<_> = spheres.iter().map(|s| Shape::Sphere(*s).bounds([0.0, 0.0])).collect();
            let buffer = LightBuffer::build(light, &bounds).expect("a cloud has bounds");
            let u = |i: u64, d: u32| SampleRng::new(i, 100 + seed).get(d);
            let mut starts: Vec<DVec3> = (0..4000)
                .map(|i| DVec3::new(u(i, 0) * 30.0 - 15.0, u(i, 1) * 30.0 - 15.0, u(i, 2) * 30.0 - 15.0))
                .collect();
            // Rays grazing spheres: from points just off a sphere's rim as seen from the light,
            // and from points on the cube's diagonals and faces as seen from the light.
            for (k, s) in spheres.iter().enumerate().take(200) {
                let axis = (s.center - light).normalize();
                let side = axis.cross(DVec3::Y).normalize_or(DVec3::X);
                for f in [0.999_999_9, 1.0, 1.000_000_1] {
                    let rim = s.center + side * s.radius * f;
                    starts.push(light + (rim - light) * (1.5 + k as f64 * 0.01));
                }
            }
            for d in [DVec3::ONE, DVec3::new(1.0, -1.0, 1.0), DVec3::X, DVec3::new(1.0, 1.0, 0.0)] {
                starts.push(light + d * 7.0);
                starts.push(light - d * 3.0);
            }
            for from in starts {
                let ray = shadow(from, light);
                let Some(found) = buffer.occluded(&ray, &mut (), |i, r| spheres[i].intersect(r)) else {
                    continue;
                };
                answered += 1;
                let expected = blocked(&spheres, &ray);
                assert_eq!(found.is_some(), expected, "light {light}, from {from}");
                if let Some((i, _)) = found {
                    assert!(spheres[i].intersect(&ray).is_some());
                }
                blocked_rays += usize::from(expected);
            }
        }
        assert!(answered > 12_000, "{answered} rays answered");
        assert!(
            blocked_rays > 1000 && blocked_rays < answered - 1000,
            "{blocked_rays} of {answered} blocked"
        );
    }

    #[test]
    fn rays_it_cannot_vouch_for_are_left_to_the_hierarchy() {
        let spheres = cloud(50, 4);
        let bounds: Vec<_> = spheres.iter().map(|s| Shape::Sphere(*s).bounds([0.0, 0.0])).collect();
        let light = DVec3::new(3.0, 30.0, 1.0);
        let buffer = LightBuffer::build(light, &bounds).expect("bounded");
        let test = |i: usize, r: &Ray| spheres[i].intersect(r);
        // Not ending at the light.
        let short = Ray { t_max: 2.0, ..shadow(DVec3::ZERO, light) };
        assert_eq!(buffer.occluded(&short, &mut (), test), None);
        // Starting far beyond the scene.
        assert_eq!(buffer.occluded(&shadow(DVec3::splat(1e7), light), &mut (), test), None);
        // Starting on the light.
        assert_eq!(buffer.occluded(&shadow(light + DVec3::splat(1e-9), light), &mut (), test), None);
        // An ordinary one is answered.
        assert!(buffer.occluded(&shadow(DVec3::ZERO, light), &mut (), test).is_some());
    }

    #[test]
    fn objects_around_the_light_and_unbounded_ones_are_always_tested() {
        let light = DVec3::new(0.0, 5.0, 0.0);
        let bulb = Sphere { center: light, radius: 0.5 };
        let far = Sphere { center: DVec3::new(0.0, -3.0, 8.0), radius: 1.0 };
        let bounds =
            vec![Shape::Sphere(bulb).bounds([0.0, 0.0]), None, Shape::Sphere(far).bounds([0.0, 0.0])];
        let buffer = LightBuffer::build(light, &bounds).expect("bounded");
        assert_eq!(buffer.cells.always(), [0, 1]);
        // The cells list the far sphere only.
        assert_eq!(buffer.size().always, 2);
        assert!(buffer.size().entries > 0);
        for face in 0..6 {
            for u in [-0.9, 0.0, 0.9] {
                assert!(buffer.cells.list(face, u, -u).iter().all(|&i| i == 2));
            }
        }
        // No bounded primitive: no buffer.
        assert_eq!(LightBuffer::build(light, &[None, None]), None);
    }
}
