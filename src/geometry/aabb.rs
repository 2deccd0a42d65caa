//! Axis-aligned bounding boxes and the slab test.

use super::{Ray, Shape};
use glam::DVec3;

/// A box `min ≤ p ≤ max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Aabb {
    /// The eight corners; bit 0 of the index picks `max.x` over `min.x`, bit 1 `y`, bit 2 `z`.
    #[must_use]
    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { a.x } else { b.x },
                if i & 2 == 0 { a.y } else { b.y },
                if i & 4 == 0 { a.z } else { b.z },
            )
        })
    }

    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    /// The bounds of a shape over the time interval `time`, padded so that rounding in the
    /// slab test can never cull a ray the exact shape test would hit; `None` for planes.
    /// (What [`Shape::bounds`] gives.)
    #[must_use]
    pub fn of(shape: &Shape, time: [f64; 2]) -> Option<Aabb> {
        let b = match shape {
            Shape::Sphere(s) => Aabb { min: s.center - s.radius, max: s.center + s.radius },
            Shape::MovingSphere(m) => {
                let (a, b) = (m.at(time[0]), m.at(time[1]));
                Aabb { min: a.center - a.radius, max: a.center + a.radius }
                    .union(&Aabb { min: b.center - b.radius, max: b.center + b.radius })
            }
            Shape::Triangle(t) => {
                let [a, b, c] = t.vertices;
                Aabb { min: a.min(b).min(c), max: a.max(b).max(c) }
            }
            Shape::Box(b) => Aabb { min: b.min, max: b.max },
            Shape::Plane(_) => return None,
        };
        let pad = (b.max - b.min).max_element().max(b.min.abs().max(b.max.abs()).max_element()) * 1e-9;
        Some(Aabb { min: b.min - pad, max: b.max + pad })
    }

    /// The smallest box holding both.
    #[must_use]
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// The smallest box holding this one and `p`.
    #[must_use]
    pub fn grow(&self, p: DVec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    /// Surface area (0 for the empty box).
    #[must_use]
    pub fn area(&self) -> f64 {
        let e = (self.max - self.min).max(DVec3::ZERO);
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// The centre.
    #[must_use]
    pub fn centre(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// 0, 1 or 2: the axis along which the box is longest.
    #[must_use]
    pub fn widest_axis(&self) -> usize {
        let e = self.max - self.min;
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    /// The slab interval of the ray; NaN slabs (a zero direction component with the origin
    /// on a face) are ignored by `min`/`max`, which keeps the test conservative.
    #[inline]
    fn interval(&self, ray: &Ray, inv: DVec3) -> (f64, f64) {
        let t0 = (self.min - ray.origin) * inv;
        let t1 = (self.max - ray.origin) * inv;
        let near = t0.min(t1);
        let far = t0.max(t1);
        (near.x.max(near.y).max(near.z), far.x.min(far.y).min(far.z))
    }

    /// Whether the ray meets the box at some `t` in `[0, limit]`.
    #[inline]
    #[must_use]
    pub fn hit(&self, ray: &Ray, inv: DVec3, limit: f64) -> bool {
        let (near, far) = self.interval(ray, inv);
        near <= far && far >= 0.0 && near <= limit
    }

    /// The parameter interval `(near, far)` over which the ray is inside the box (empty
    /// when `near > far`).
    #[inline]
    #[must_use]
    pub fn span(&self, ray: &Ray, inv: DVec3) -> (f64, f64) {
        self.interval(ray, inv)
    }

    /// Whether the box holds nothing.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// Where the ray enters the box (for ordering children; may be negative or infinite).
    #[inline]
    #[must_use]
    pub fn entry(&self, ray: &Ray, inv: DVec3) -> f64 {
        self.interval(ray, inv).0
    }
}
