//! Bounding boxes one by one: each primitive's box is tested before the primitive, the
//! lecture's first step beyond testing every object.

use super::Cost;
use crate::geometry::{Aabb, Ray};

/// Every primitive with its box (`None`: unbounded, always tested).
#[derive(Debug, Clone, PartialEq)]
pub struct BoxList {
    boxes: Vec<Option<Aabb>>,
}

impl BoxList {
    /// The list over these bounds (a copy, allocated fallibly).
    pub fn build(bounds: &[Option<Aabb>]) -> Result<BoxList, crate::memory::OutOfMemory> {
        Ok(BoxList { boxes: crate::memory::copied(bounds, crate::memory::Needed::Boxes)? })
    }

    /// Bytes it holds.
    #[must_use]
    pub fn memory(&self) -> usize {
        self.boxes.len() * std::mem::size_of::<Option<Aabb>>()
    }

    /// The nearest hit, as the plain loop finds it.
    pub fn intersect<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        let inv = ray.direction.recip();
        let mut best: Option<(usize, f64)> = None;
        let mut probe = *ray;
        for (i, b) in self.boxes.iter().enumerate() {
            if let Some(b) = b {
                cost.boxes(1);
                if !b.hit(ray, inv, probe.t_max) {
                    continue;
                }
            }
            cost.primitive();
            if let Some(t) = test(i, &probe) {
                probe.t_max = t;
                best = Some((i, t));
            }
        }
        best
    }

    /// Some hit before `ray.t_max`.
    pub fn occluded<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        let inv = ray.direction.recip();
        for (i, b) in self.boxes.iter().enumerate() {
            if let Some(b) = b {
                cost.boxes(1);
                if !b.hit(ray, inv, ray.t_max) {
                    continue;
                }
            }
            cost.primitive();
            if let Some(t) = test(i, ray) {
                return Some((i, t));
            }
        }
        None
    }
}
