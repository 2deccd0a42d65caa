//! A 4-wide bounding volume hierarchy: the binary SAH hierarchy collapsed so that each node
//! holds the boxes of up to four children side by side, as `f32` rounded outward.
//!
//! A node visit tests all its children's boxes in one pass over contiguous memory (half the
//! bytes of `f64` boxes), and a ray visits about half as many nodes. The slab arithmetic is
//! done in `f64` on the widened `f32` corners, so each box still contains its primitive's
//! exact box and no hit the binary hierarchy finds is lost; the primitive tests are the
//! same `f64` tests, so the nearest hit is exactly the plain loop's.

use super::bvh::{Bvh, MAX_DEPTH};
use super::{Cost, Nearest, first_hit};
use crate::geometry::{Aabb, Ray};
use glam::DVec3;
use std::mem::MaybeUninit;

/// A child slot that holds nothing.
const EMPTY: u32 = u32::MAX;

/// Four children: their boxes (structure of arrays) and what each is.
#[derive(Debug, Clone, PartialEq)]
struct Node {
    min: [[f32; 4]; 3],
    max: [[f32; 4]; 3],
    /// An inner child's node index, a leaf's first entry in `order`, or [`EMPTY`].
    child: [u32; 4],
    /// 0 for an inner child, else the leaf's primitive count.
    count: [u32; 4],
}

/// The largest `f32` at most `x`.
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x { f.next_down() } else { f }
}

/// The smallest `f32` at least `x`.
fn up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x { f.next_up() } else { f }
}

/// The 4-wide hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct WideBvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    unbounded: Vec<u32>,
    /// The root's box, tested once per query.
    root: Option<Aabb>,
    /// Whether the whole tree is a single leaf (`order` is then its list).
    single_leaf: bool,
}

impl WideBvh {
    /// Builds the binary hierarchy and collapses it.
    #[must_use]
    pub fn build(bounds: &[Option<Aabb>]) -> WideBvh {
        let bvh = Bvh::build(bounds);
        let mut wide = WideBvh {
            nodes: Vec::new(),
            order: bvh.order.clone(),
            unbounded: bvh.unbounded.clone(),
            root: bvh.nodes.first().map(|n| n.bounds),
            single_leaf: bvh.nodes.first().is_some_and(|n| n.count > 0),
        };
        if !bvh.nodes.is_empty() && !wide.single_leaf {
            wide.nodes.push(Node {
                min: [[0.0; 4]; 3],
                max: [[0.0; 4]; 3],
                child: [EMPTY; 4],
                count: [0; 4],
            });
            wide.collapse(&bvh, 0, 0);
        }
        wide
    }

    /// Fills wide node `at` from binary inner node `b`: its children, with the largest inner
    /// ones opened until there are four.
    fn collapse(&mut self, bvh: &Bvh, b: usize, at: usize) {
        let first = bvh.nodes[b].first as usize;
        let mut kids = vec![first, first + 1];
        while kids.len() < 4 {
            let open = kids
                .iter()
                .enumerate()
                .filter(|(_, k)| bvh.nodes[**k].count == 0)
                .max_by(|a, b| bvh.nodes[*a.1].bounds.area().total_cmp(&bvh.nodes[*b.1].bounds.area()))
                .map(|(i, _)| i);
            let Some(i) = open else { break };
            let k = kids.remove(i);
            let f = bvh.nodes[k].first as usize;
            kids.extend([f, f + 1]);
        }
        let mut node = Node { min: [[0.0; 4]; 3], max: [[0.0; 4]; 3], child: [EMPTY; 4], count: [0; 4] };
        let mut inner = Vec::new();
        for (slot, &k) in kids.iter().enumerate() {
            let n = &bvh.nodes[k];
            for a in 0..3 {
                node.min[a][slot] = down(n.bounds.min[a]);
                node.max[a][slot] = up(n.bounds.max[a]);
            }
            if n.count > 0 {
                node.child[slot] = n.first;
                node.count[slot] = n.count;
            } else {
                let index = self.nodes.len() + inner.len();
                node.child[slot] = index as u32;
                inner.push((k, index));
            }
        }
        for _ in &inner {
            self.nodes.push(Node {
                min: [[0.0; 4]; 3],
                max: [[0.0; 4]; 3],
                child: [EMPTY; 4],
                count: [0; 4],
            });
        }
        self.nodes[at] = node;
        for (k, index) in inner {
            self.collapse(bvh, k, index);
        }
    }

    /// Bytes it holds.
    #[must_use]
    pub fn memory(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + (self.order.len() + self.unbounded.len()) * 4
    }

    /// Nodes in the hierarchy.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The nearest hit, as the plain loop finds it.
    pub fn intersect<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        let mut nearest = Nearest::new(ray);
        for &i in &self.unbounded {
            nearest.consider(i, cost, &mut test);
        }
        let limit = nearest.limit();
        self.traverse(ray, true, cost, limit, |i, cost| Some(nearest.consider(i, cost, &mut test)));
        nearest.hit()
    }

    /// Some hit before `ray.t_max`.
    pub fn occluded<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        if let Some(hit) = first_hit(self.unbounded.iter().copied(), ray, cost, &mut test) {
            return Some(hit);
        }
        let mut found = None;
        self.traverse(ray, false, cost, ray.t_max, |i, cost| {
            found = first_hit([i], ray, cost, &mut test);
            if found.is_some() { None } else { Some(ray.t_max) }
        });
        found
    }

    /// Offers the primitives of every leaf whose box the ray enters before `limit` to
    /// `visit`, which returns the new limit or `None` to stop; with `nearest_first`,
    /// children are taken nearest first.
    #[inline]
    fn traverse<C: Cost>(
        &self,
        ray: &Ray,
        nearest_first: bool,
        cost: &mut C,
        mut limit: f64,
        mut visit: impl FnMut(u32, &mut C) -> Option<f64>,
    ) {
        let Some(root) = self.root else { return };
        let inv = ray.direction.recip();
        cost.boxes(1);
        cost.visit_box(&root);
        if !root.hit(ray, inv, limit) {
            return;
        }
        let leaf = |first: u32,
                    count: u32,
                    limit: &mut f64,
                    cost: &mut C,
                    visit: &mut dyn FnMut(u32, &mut C) -> Option<f64>| {
            for k in first..first + count {
                match visit(self.order[k as usize], cost) {
                    Some(l) => *limit = l,
                    None => return false,
                }
            }
            true
        };
        if self.single_leaf {
            leaf(0, self.order.len() as u32, &mut limit, cost, &mut visit);
            return;
        }
        let o = ray.origin;
        let mut stack = Stack::new();
        let mut node = 0u32;
        loop {
            cost.node();
            let n = &self.nodes[node as usize];
            // The four slab tests, in f64 on the widened f32 corners.
            let mut near = [f64::INFINITY; 4];
            let mut hits = [false; 4];
            let mut tested = 0;
            for i in 0..4 {
                if n.child[i] == EMPTY {
                    continue;
                }
                tested += 1;
                let lo = DVec3::new(f64::from(n.min[0][i]), f64::from(n.min[1][i]), f64::from(n.min[2][i]));
                let hi = DVec3::new(f64::from(n.max[0][i]), f64::from(n.max[1][i]), f64::from(n.max[2][i]));
                let t0 = (lo - o) * inv;
                let t1 = (hi - o) * inv;
                let a = t0.min(t1);
                let b = t0.max(t1);
                let (tn, tf) = (a.x.max(a.y).max(a.z), b.x.min(b.y).min(b.z));
                near[i] = tn;
                hits[i] = tn <= tf && tf >= 0.0 && tn <= limit;
            }
            cost.boxes(tested);
            // Push the hit children far to near, so that the nearest is popped first.
            let mut order = [0usize, 1, 2, 3];
            if nearest_first {
                // Four elements: an insertion sort by entry point, farthest first.
                for i in 1..4 {
                    let mut j = i;
                    while j > 0 && near[order[j - 1]] < near[order[j]] {
                        order.swap(j - 1, j);
                        j -= 1;
                    }
                }
            }
            for &i in &order {
                if hits[i] {
                    stack.push(n.child[i], n.count[i], near[i]);
                }
            }
            // Next: the nearest pushed entry the limit still reaches.
            loop {
                let Some((child, count, entry)) = stack.pop() else { return };
                if entry > limit {
                    continue;
                }
                if count == 0 {
                    node = child;
                    if C::RECORDS_BOXES
                        && let Some(b) = self.box_of(child)
                    {
                        cost.visit_box(&b);
                    }
                    break;
                }
                if !leaf(child, count, &mut limit, cost, &mut visit) {
                    return;
                }
            }
        }
    }

    /// The box of wide node `index` (the union of its children's), for drawing.
    fn box_of(&self, index: u32) -> Option<Aabb> {
        let n = self.nodes.get(index as usize)?;
        let mut b = Aabb::EMPTY;
        for i in 0..4 {
            if n.child[i] != EMPTY {
                b = b.union(&Aabb {
                    min: DVec3::new(f64::from(n.min[0][i]), f64::from(n.min[1][i]), f64::from(n.min[2][i])),
                    max: DVec3::new(f64::from(n.max[0][i]), f64::from(n.max[1][i]), f64::from(n.max[2][i])),
                });
            }
        }
        Some(b)
    }
}

/// The traversal stack: (child, leaf count or 0, entry point). At most three entries are
/// left on it per level, so `3 · MAX_DEPTH + 4` always suffice. Its slots are not zeroed
/// when a query starts: zeroing some 4.7 KB per ray would cost more than the query saves.
struct Stack {
    items: [MaybeUninit<(u32, u32, f64)>; 3 * MAX_DEPTH + 4],
    len: usize,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        Stack { items: [const { MaybeUninit::uninit() }; 3 * MAX_DEPTH + 4], len: 0 }
    }

    #[inline(always)]
    fn push(&mut self, child: u32, count: u32, entry: f64) {
        // The bound above makes this always fit; `get_mut` keeps it safe if it did not.
        if let Some(slot) = self.items.get_mut(self.len) {
            slot.write((child, count, entry));
            self.len += 1;
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(u32, u32, f64)> {
        self.len = self.len.checked_sub(1)?;
        // SAFETY: every slot below `len` was written by `push` (the value is `Copy`, so
        // reading it leaves the slot as it was).
        Some(unsafe { self.items[self.len].assume_init() })
    }
}
