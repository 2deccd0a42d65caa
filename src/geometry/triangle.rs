//! Triangles.
//!
//! ```json
//! { "type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "red" }
//! ```
//!
//! The intersection test is watertight: triangles that share an edge or a vertex leave no
//! crack between them that a ray could slip through, at any scale (see
//! [`Triangle::intersect`]).

use super::ray::{Ray, SurfacePoint, gamma};
use glam::DVec3;

/// A triangle; its front face is the side of `(v1 − v0) × (v2 − v0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// The three corners, counter-clockwise seen from the front.
    pub vertices: [DVec3; 3],
}

impl Triangle {
    /// Unit normal of the front face, or `None` for a degenerate (zero-area) triangle.
    #[must_use]
    pub fn normal(&self) -> Option<DVec3> {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a).try_normalize()
    }

    /// The watertight test of Woop, Benthin and Wald (JCGT 2013), in doubles.
    ///
    /// The vertices are translated to the ray origin, the axes are permuted so that the
    /// direction's largest component is z, and a shear turns the ray into the z axis. The
    /// ray then hits the triangle where the origin of the xy plane lies inside the sheared
    /// triangle, which three 2D edge functions decide. Each edge function is computed from
    /// the two transformed vertices of its edge alone, in an order that makes it exactly
    /// antisymmetric, so two triangles sharing an edge (or a vertex) classify the ray
    /// against it with exactly opposite signs: no ray slips between them. An edge function
    /// that rounds to zero is recomputed exactly (from the rounding errors of its two
    /// products), which is still antisymmetric.
    ///
    /// Hits exactly on an edge or a corner count; back faces are hit; degenerate
    /// triangles and rays in the triangle's plane never hit; the hit must lie in
    /// `(0, ray.t_max)`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<f64> {
        let m = ray.direction.abs();
        if m.x > m.y {
            if m.x > m.z { self.intersect_along::<0>(ray) } else { self.intersect_along::<2>(ray) }
        } else if m.y > m.z {
            self.intersect_along::<1>(ray)
        } else {
            self.intersect_along::<2>(ray)
        }
    }

    /// [`Triangle::intersect`] for a ray whose direction is largest along axis `Z`; the
    /// other two axes follow it cyclically. The shear is scaled by the direction's `Z`
    /// component (no division until the end): a vertex `p` relative to the origin maps to
    /// `(d_z·p_x − d_x·p_z, d_z·p_y − d_y·p_z)`, which scales every edge function by
    /// `d_z²` and leaves their signs as they are.
    #[inline(always)]
    fn intersect_along<const Z: usize>(&self, ray: &Ray) -> Option<f64> {
        let (x, y) = ((Z + 1) % 3, (Z + 2) % 3);
        let d = ray.direction;
        let (dx, dy, dz) = (d[x], d[y], d[Z]);
        let shear = |v: DVec3| {
            let p = v - ray.origin;
            (dz * p[x] - dx * p[Z], dz * p[y] - dy * p[Z], p[Z])
        };
        let [v0, v1, v2] = self.vertices;
        let (ax, ay, az) = shear(v0);
        let (bx, by, bz) = shear(v1);
        let (cx, cy, cz) = shear(v2);

        let u = edge(cx, cy, bx, by);
        let v = edge(ax, ay, cx, cy);
        let w = edge(bx, by, ax, ay);
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let t = (u * az + v * bz + w * cz) / (det * dz);
        // Only a hit pays for the check that the triangle has an area at all (a
        // degenerate one may still get a rounded non-zero `det`); it is `normal()`'s test.
        let area2 = (v1 - v0).cross(v2 - v0).length_squared();
        (t > 0.0 && t < ray.t_max && area2 > 0.0 && area2.is_finite()).then_some(t)
    }

    /// Möller and Trumbore's test, for teaching
    /// ([`TriangleTest::MollerTrumbore`](super::TriangleTest::MollerTrumbore)): barycentric
    /// coordinates from a determinant, rejected below a fixed epsilon. Edges shared by two
    /// triangles can let a ray through both (the test is not watertight), and the epsilon
    /// drops hits at grazing angles and on small triangles.
    #[must_use]
    pub fn intersect_moller_trumbore(&self, ray: &Ray) -> Option<f64> {
        const EPSILON: f64 = 1e-8;
        let [v0, v1, v2] = self.vertices;
        let (e1, e2) = (v1 - v0, v2 - v0);
        let p = ray.direction.cross(e2);
        let det = e1.dot(p);
        if det.abs() < EPSILON {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - v0;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = ray.direction.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t > 0.0 && t < ray.t_max).then_some(t)
    }

    /// The hit point at `t`, projected back onto the triangle's plane.
    #[must_use]
    pub fn surface(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let normal = self.normal().unwrap_or(DVec3::Y);
        let raw = ray.at(t);
        let v0 = self.vertices[0];
        let point = raw - normal * (raw - v0).dot(normal);
        let scale = self.vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f64::max)
            + point.abs().max_element();
        SurfacePoint { point, normal, error: gamma(12) * scale }
    }
}

/// The 2D edge function `p × q = px·qy − py·qx` of the watertight test: which side of the
/// edge from `p` to `q` the origin lies on. `edge(q, p)` is exactly `−edge(p, q)`: both
/// products round the same either way, and round-to-nearest is symmetric. When the rounded
/// products are equal (the difference rounds to zero), the difference of their rounding
/// errors, which fused multiply-adds compute exactly, is the exact value (rounded once).
#[inline]
fn edge(px: f64, py: f64, qx: f64, qy: f64) -> f64 {
    let (pq, qp) = (px * qy, py * qx);
    let e = pq - qp;
    if e != 0.0 {
        return e;
    }
    px.mul_add(qy, -pq) - py.mul_add(qx, -qp)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Triangle {
        Triangle { vertices: [DVec3::ZERO, DVec3::X, DVec3::Y] }
    }

    #[test]
    fn ray_through_the_inside_hits() {
        let t = tri().intersect(&Ray::new(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z)).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ray_outside_misses() {
        assert_eq!(tri().intersect(&Ray::new(DVec3::new(0.8, 0.8, 1.0), -DVec3::Z)), None);
    }

    #[test]
    fn hits_exactly_on_an_edge_and_a_corner_count() {
        assert!(tri().intersect(&Ray::new(DVec3::new(0.5, 0.0, 1.0), -DVec3::Z)).is_some());
        assert!(tri().intersect(&Ray::new(DVec3::new(0.5, 0.5, 1.0), -DVec3::Z)).is_some());
        assert!(tri().intersect(&Ray::new(DVec3::new(0.0, 0.0, 1.0), -DVec3::Z)).is_some());
    }

    #[test]
    fn degenerate_triangle_is_never_hit_and_gives_no_nan() {
        let line = Triangle { vertices: [DVec3::ZERO, DVec3::X, DVec3::X * 2.0] };
        assert_eq!(line.normal(), None);
        assert_eq!(line.intersect(&Ray::new(DVec3::new(0.5, 0.0, 1.0), -DVec3::Z)), None);
        let point = Triangle { vertices: [DVec3::ONE; 3] };
        assert_eq!(point.intersect(&Ray::new(DVec3::new(1.0, 1.0, 2.0), -DVec3::Z)), None);
    }

    #[test]
    fn ray_in_the_triangle_plane_misses() {
        assert_eq!(tri().intersect(&Ray::new(DVec3::new(-1.0, 0.2, 0.0), DVec3::X)), None);
    }

    #[test]
    fn back_face_is_hit() {
        assert!(tri().intersect(&Ray::new(DVec3::new(0.2, 0.2, -1.0), DVec3::Z)).is_some());
    }
    #[test]
    fn edge_functions_are_exactly_antisymmetric() {
        let values = [0.1, -0.7, 3.3e-5, 1.0 + f64::EPSILON, -2.5e7, 1.0 / 3.0];
        for &px in &values {
            for &py in &values {
                for &(qx, qy) in &[(0.3, -0.2), (px, py), (py * 0.9, px * 1.1), (-1e-9, 7.0)] {
                    assert_eq!(edge(px, py, qx, qy), -edge(qx, qy, px, py), "{px} {py} {qx} {qy}");
                }
            }
        }
    }

    #[test]
    fn an_edge_function_that_rounds_to_zero_is_recomputed_exactly() {
        // (1 + 2⁻⁵²)² = 1 + 2⁻⁵¹ + 2⁻¹⁰⁴ rounds to 1 + 2⁻⁵¹, the other product exactly.
        let e = f64::EPSILON;
        let (px, qy, py, qx) = (1.0 + e, 1.0 + e, 1.0 + 2.0 * e, 1.0);
        assert_eq!(px * qy - py * qx, 0.0, "the naive difference rounds to zero");
        assert_eq!(edge(px, py, qx, qy), e * e);
        assert_eq!(edge(qx, qy, px, py), -e * e);
        // An exact zero stays zero.
        assert_eq!(edge(2.0, 3.0, 4.0, 6.0), 0.0);
    }

    #[test]
    fn a_ray_exactly_through_a_shared_vertex_hits_all_triangles_around_it() {
        let rim = [DVec3::X, DVec3::Y, -DVec3::X, -DVec3::Y];
        let ray = Ray::new(DVec3::new(0.0, 0.0, 2.0), -DVec3::Z);
        for j in 0..4 {
            let t = Triangle { vertices: [DVec3::ZERO, rim[j], rim[(j + 1) % 4]] };
            assert_eq!(t.intersect(&ray), Some(2.0));
        }
    }

    #[test]
    fn a_hit_beyond_t_max_or_behind_the_origin_does_not_count() {
        let mut ray = Ray::new(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z);
        ray.t_max = 1.0;
        assert_eq!(tri().intersect(&ray), None);
        ray.t_max = 1.0f64.next_up();
        assert_eq!(tri().intersect(&ray), Some(1.0));
        assert_eq!(tri().intersect(&Ray::new(DVec3::new(0.2, 0.2, 1.0), DVec3::Z)), None);
    }

    #[test]
    fn every_dominant_axis_and_sign_gives_the_same_hit() {
        let t = Triangle {
            vertices: [DVec3::new(1.0, -1.0, -1.0), DVec3::new(-1.0, 1.0, -1.0), DVec3::new(-1.0, -1.0, 1.0)],
        };
        // The triangle's plane is x + y + z = −1; aim at its centroid from six sides.
        let centroid = DVec3::splat(-1.0 / 3.0);
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut d = DVec3::splat(0.2);
                d[axis] = sign;
                let d = d.normalize();
                let origin = centroid - d * 5.0;
                let hit = t.intersect(&Ray::new(origin, d)).expect("hit");
                assert!((hit - 5.0).abs() < 1e-12, "axis {axis} sign {sign}: {hit}");
            }
        }
    }
}
