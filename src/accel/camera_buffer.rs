//! The camera buffer: the nearest hits of camera rays from lists over the image, in the
//! spirit of the item buffer of Weghorst, Hooper and Greenberg (1984), which found first
//! hits by drawing the scene. Every camera ray leaves the lens and crosses the plane of
//! focus; a cell of that plane lists the primitives whose bounding box some ray from some
//! lens point through the cell could meet. A camera ray then tests the primitives of one
//! cell, with no boxes, where a hierarchy walks several levels first.
//!
//! The answer is the plain loop's, bit for bit: the lists are conservative (their margin
//! is far above every rounding error of the query), the tests are the scene's own, and the
//! nearest hit is kept as every structure keeps it (the smallest `t`, the lower index on a
//! tie). A ray the buffer cannot vouch for (one that does not start on its lens, or runs
//! nearly sideways) is left to the hierarchy.

use super::cells::{BufferSize, CellLists, Extent, scene_size, widen};
use super::{Cost, Nearest};
use crate::Camera;
use crate::geometry::{Aabb, Ray};
use glam::DVec3;

/// The smallest forward component of a ray's unit direction the buffer answers for (89.9°
/// from the view direction): a sideways ray's crossing of the focus plane is far away and
/// ill-conditioned.
const MIN_FORWARD: f64 = 1e-3;

/// One camera's buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraBuffer {
    position: DVec3,
    right: DVec3,
    up: DVec3,
    forward: DVec3,
    /// Half the side of the square around the lens disk (the aperture's radius).
    lens: f64,
    /// One over the focus distance.
    inv_focus: f64,
    /// The cells of the focus plane, in units of the focus distance (the pinhole image
    /// plane's coordinates), each list nearest first; tested on every ray, the primitives
    /// reaching within `near` of the lens plane and the unbounded ones.
    cells: CellLists,
    /// Each primitive's least depth in front of the lens plane (for a listed primitive whose
    /// hits lie in its box; `−∞` for the rest): no ray meets it before that `t`, so a list
    /// stops at the first primitive beyond the nearest hit. The `−∞` ones come first.
    depth: Vec<f64>,
    /// How far in front of the lens plane a listed primitive must lie: `1e-4` of the
    /// scene's size.
    near: f64,
    /// How far off the lens plane (or out of the lens square) a ray may start: `1e-12` of
    /// the scene's size, well above the rounding of a lens point.
    tolerance: f64,
}

impl CameraBuffer {
    /// The buffer of `camera` over primitives with these bounds (`None`: unbounded); `None`
    /// if no buffer can help (no bounded primitive, bounds that are not finite, or lists
    /// too long to hold or to pay).
    ///
    /// `in_box(i)` says whether every hit primitive `i`'s test reports lies in its box (up
    /// to rounding of the scene's size). Only those primitives can end a list early: a test
    /// whose `t` is noise in a degenerate case (the watertight triangle test for a ray in
    /// the triangle's plane puts its hit anywhere along the ray) would otherwise be passed
    /// over for a farther one.
    #[must_use]
    pub fn build(
        camera: &Camera,
        bounds: &[Option<Aabb>],
        in_box: impl Fn(usize) -> bool,
    ) -> Option<CameraBuffer> {
        let lens = if camera.has_lens() { camera.aperture * 0.5 } else { 0.0 };
        let focus = camera.focus_distance;
        if !(focus > 0.0 && focus.is_finite()) {
            return None;
        }
        let scale = scene_size(camera.position.abs().max_element().max(lens).max(focus), bounds)?;
        let (near, tolerance) = (scale * 1e-4, scale * 1e-12);
        let (p, right, up, forward) = (camera.position, camera.right, camera.up, camera.forward);
        let corners: &[(f64, f64)] = if lens > 0.0 {
            &[(-lens, -lens), (-lens, lens), (lens, -lens), (lens, lens)]
        } else {
            &[(0.0, 0.0)]
        };
        // The buffer only saves time: one too large for memory is not built (`None`), and
        // camera rays walk the hierarchy instead.
        let mut always = Vec::new();
        let mut on = vec![crate::memory::vec_with_capacity(bounds.len(), crate::memory::Needed::Cells).ok()?];
        let mut depth =
            crate::memory::vec_filled(bounds.len(), f64::NEG_INFINITY, crate::memory::Needed::Cells).ok()?;
        for (i, b) in bounds.iter().enumerate() {
            let Some(b) = b else {
                always.push(i as u32);
                continue;
            };
            let box_corners = b.corners().map(|c| {
                let c = c - p;
                (c.dot(right), c.dot(up), c.dot(forward))
            });
            let (z0, z1) = box_corners
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.2), hi.max(c.2)));
            if z1 < -2.0 * tolerance {
                continue; // wholly behind the lens: no camera ray goes there
            }
            if z0 < near {
                always.push(i as u32);
                continue;
            }
            // Where the ray from lens point `e` through a box corner `c` crosses the focus
            // plane: `(c − e)/c_z + e/focus`, extreme at the corners of box and lens.
            let mut e = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
            for &(ex, ey) in corners {
                for &(x, y, z) in &box_corners {
                    let (u, v) = ((x - ex) / z + ex / focus, (y - ey) / z + ey / focus);
                    e = [e[0].min(u), e[1].max(u), e[2].min(v), e[3].max(v)];
                }
            }
            let (u0, u1) = widen(e[0], e[1]);
            let (v0, v1) = widen(e[2], e[3]);
            let extent: Extent = (i as u32, [u0, u1, v0, v1]);
            on[0].push(extent);
            if in_box(i) {
                depth[i] = z0;
            }
        }
        // Nearest first (each cell's list keeps this order), equal depths by index: the
        // order a stable sort gives, without the scratch buffer of half the list that a
        // stable sort allocates and cannot fail to get (it aborted a check of 60,000
        // spheres under a 100 MB address-space limit).
        on[0]
            .sort_unstable_by(|a, b| depth[a.0 as usize].total_cmp(&depth[b.0 as usize]).then(a.0.cmp(&b.0)));
        let [hw, hh] = camera.half_extent();
        let cells = CellLists::build(&on, [-hw, hw, -hh, hh], always)?;
        Some(CameraBuffer {
            position: p,
            right,
            up,
            forward,
            lens,
            inv_focus: 1.0 / focus,
            cells,
            depth,
            near,
            tolerance,
        })
    }

    /// Its cells, entries and bytes.
    #[must_use]
    pub fn size(&self) -> BufferSize {
        self.cells.size(std::mem::size_of::<Self>() + self.depth.len() * 8)
    }

    /// The nearest hit of camera ray `ray`, if the buffer can answer: `None` when it cannot
    /// (the ray does not start on the lens, or its direction is within 0.1° of the lens
    /// plane), and the caller asks the hierarchy.
    ///
    /// Why the lists suffice: a ray from lens point `e` crosses the focus plane at
    /// `e/f + d_⊥/d_z` (in the plane's units), and a point `q` it meets, at `(q − e)/q_z + e/f`
    /// exactly for a ray starting on the lens plane. A ray starting off it by `ε` (at most
    /// `tolerance`) differs by `|d_⊥/d_z|·ε/q_z`, and listed primitives have `q_z ≥ near`,
    /// so the two agree to `1e-8` of the coordinate, far inside the lists' margin. Each list
    /// is sorted by depth and left at the first primitive that must lie beyond the nearest
    /// hit found: the hit is the plain loop's, whatever the order of the tests, since
    /// [`Nearest`] breaks ties by index. With `stop_early` false every listed primitive is
    /// tested: for tests whose hits may lie outside the box (the naive sphere test).
    #[inline]
    pub fn nearest<C: Cost>(
        &self,
        ray: &Ray,
        stop_early: bool,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<Option<(usize, f64)>> {
        let v = ray.origin - self.position;
        let (ex, ey, ez) = (v.dot(self.right), v.dot(self.up), v.dot(self.forward));
        let dz = ray.direction.dot(self.forward);
        let reach = self.lens + self.tolerance;
        if !(ez.abs() <= self.tolerance && ex.abs() <= reach && ey.abs() <= reach && dz >= MIN_FORWARD) {
            return None;
        }
        // One division: the reciprocals' rounding is far inside the lists' margin.
        let inv = 1.0 / dz;
        let u = ex * self.inv_focus + ray.direction.dot(self.right) * inv;
        let w = ey * self.inv_focus + ray.direction.dot(self.up) * inv;
        cost.cell();
        let mut nearest = Nearest::new(ray);
        for &i in self.cells.always() {
            nearest.consider(i, cost, &mut test);
        }
        for &i in self.cells.list(0, u, w) {
            // A point at depth `z` along the ray is at `t = (z − e_z)/d_z ≥ z − e_z`, as
            // `d_z ≤ 1`: from the first primitive whose least depth is beyond the nearest
            // hit so far (loosened far beyond rounding), none can be nearer.
            if stop_early && (self.depth[i as usize] - self.tolerance) * (1.0 - 1e-12) > nearest.limit() {
                break;
            }
            nearest.consider(i, cost, &mut test);
        }
        Some(nearest.hit())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Shape, Sphere};
    use crate::sampling::{SampleRng, concentric_disk};

    fn cloud(n: u64, seed: u32) -> Vec<Sphere> {
        let u = |i: u64, d: u32| SampleRng::new(i, seed).get(d);
        (0..n)
            .map(|i| Sphere {
                center: DVec3::new(u(i, 0) * 20.0 - 10.0, u(i, 1) * 20.0 - 10.0, u(i, 2) * 20.0 - 10.0),
                radius: 0.01 + u(i, 3).powi(3) * 1.5,
            })
            .collect()
    }

    /// The plain loop's nearest hit.
    fn plain(spheres: &[Sphere], ray: &Ray) -> Option<(usize, f64)> {
        let mut nearest = Nearest::new(ray);
        for i in 0..spheres.len() {
            nearest.consider(i as u32, &mut (), &mut |i, r| spheres[i].intersect(r));
        }
        nearest.hit()
    }

    #[test]
    fn it_finds_the_plain_loops_nearest_hit_for_pinhole_and_lens_cameras() {
        let mut answered = 0;
        let mut hits = 0;
        for (seed, position, aperture) in [
            (1, DVec3::new(13.0, 2.0, 3.0), 0.0),
            (2, DVec3::new(30.0, 20.0, -25.0), 0.8),
            (3, DVec3::new(0.5, -0.5, 0.25), 0.3),
        ] {
            let spheres = cloud(300, seed);
            let bounds: Vec<_> = spheres.iter().map(|s| Shape::Sphere(*s).bounds([0.0, 0.0])).collect();
            let mut camera = Camera::look_at(position, DVec3::ZERO, DVec3::Y, 40.0, 64, 48).expect("a frame");
            camera.aperture = aperture;
            let buffer = CameraBuffer::build(&camera, &bounds, |_| true).expect("bounded");
            let u = |i: u64, d: u32| SampleRng::new(i, 50 + seed).get(d);
            let mut rays: Vec<Ray> = (0..6000)
                .map(|i| {
                    let lens = (aperture > 0.0).then(|| concentric_disk([u(i, 2), u(i, 3)]));
                    // Pixel positions beyond the image too: the lists hold for any ray.
                    camera.ray_through_lens(u(i, 0) * 80.0 - 8.0, u(i, 1) * 60.0 - 6.0, lens, 0.0)
                })
                .collect();
            // Rays aimed at sphere rims from the lens's edge.
            for (k, s) in spheres.iter().enumerate().take(150) {
                let from =
                    camera.position + camera.right * (aperture * 0.5) * if k % 2 == 0 { 1.0 } else { -1.0 };
                let to = s.center + camera.up * s.radius * [0.999_999_9, 1.0, 1.000_000_1][k % 3];
                rays.push(Ray::new(from, (to - from).normalize()));
            }
            for ray in rays {
                let Some(found) = buffer.nearest(&ray, true, &mut (), |i, r| spheres[i].intersect(r)) else {
                    continue;
                };
                answered += 1;
                let expected = plain(&spheres, &ray);
                assert_eq!(found, expected, "camera at {position}, ray {ray:?}");
                hits += usize::from(expected.is_some());
            }
        }
        assert!(answered > 17_000, "{answered} rays answered");
        assert!(hits > 2000 && hits < answered - 2000, "{hits} of {answered} hit");
    }

    #[test]
    fn rays_off_the_lens_or_sideways_are_left_to_the_hierarchy() {
        let spheres = cloud(40, 5);
        let bounds: Vec<_> = spheres.iter().map(|s| Shape::Sphere(*s).bounds([0.0, 0.0])).collect();
        let mut camera =
            Camera::look_at(DVec3::new(0.0, 0.0, 30.0), DVec3::ZERO, DVec3::Y, 40.0, 64, 48).unwrap();
        camera.aperture = 0.5;
        let buffer = CameraBuffer::build(&camera, &bounds, |_| true).expect("bounded");
        let test = |i: usize, r: &Ray| spheres[i].intersect(r);
        let off_lens = Ray::new(camera.position + camera.right * 0.3, -DVec3::Z);
        assert_eq!(buffer.nearest(&off_lens, true, &mut (), test), None);
        let in_front = Ray::new(camera.position - DVec3::Z * 1e-3, -DVec3::Z);
        assert_eq!(buffer.nearest(&in_front, true, &mut (), test), None);
        let sideways = Ray::new(camera.position, DVec3::X);
        assert_eq!(buffer.nearest(&sideways, true, &mut (), test), None);
        let on_lens = Ray::new(camera.position + camera.right * 0.2, -DVec3::Z);
        assert!(buffer.nearest(&on_lens, true, &mut (), test).is_some());
    }
}
