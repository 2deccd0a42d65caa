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
use crate::memory::{self, Needed, OutOfMemory};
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

impl Node {
    /// A node with no children, filled in by [`WideBvh::collapse`].
    const EMPTY: Node = Node { min: [[0.0; 4]; 3], max: [[0.0; 4]; 3], child: [EMPTY; 4], count: [0; 4] };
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
    /// Builds the binary hierarchy and collapses it (fallibly, as [`Bvh::build`]).
    pub fn build(bounds: &[Option<Aabb>]) -> Result<WideBvh, OutOfMemory> {
        let Bvh { nodes: binary, order, unbounded } = Bvh::build(bounds)?;
        let mut wide = WideBvh {
            nodes: Vec::new(),
            order,
            unbounded,
            root: binary.first().map(|n| n.bounds),
            single_leaf: binary.first().is_some_and(|n| n.count > 0),
        };
        if !binary.is_empty() && !wide.single_leaf {
            // A wide node stands for at least one binary inner node: this is room enough.
            let inner = binary.iter().filter(|n| n.count == 0).count();
            wide.nodes = memory::vec_with_capacity(inner, Needed::Nodes)?;
            wide.nodes.push(Node::EMPTY);
            wide.collapse(&binary, 0, 0);
        }
        Ok(wide)
    }

    /// Fills wide node `at` from binary inner node `b`: its children, with the largest inner
    /// ones opened until there are four.
    fn collapse(&mut self, binary: &[super::bvh::Node], b: usize, at: usize) {
        let first = binary[b].first as usize;
        let mut kids = vec![first, first + 1];
        while kids.len() < 4 {
            let open = kids
                .iter()
                .enumerate()
                .filter(|(_, k)| binary[**k].count == 0)
                .max_by(|a, b| binary[*a.1].bounds.area().total_cmp(&binary[*b.1].bounds.area()))
                .map(|(i, _)| i);
            let Some(i) = open else { break };
            let k = kids.remove(i);
            let f = binary[k].first as usize;
            kids.extend([f, f + 1]);
        }
        let mut node = Node::EMPTY;
        let mut inner = Vec::new();
        for (slot, &k) in kids.iter().enumerate() {
            let n = &binary[k];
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
        // Within the capacity `build` reserved: each new node is a distinct binary inner node.
        for _ in &inner {
            self.nodes.push(Node::EMPTY);
        }
        self.nodes[at] = node;
        for (k, index) in inner {
            self.collapse(binary, k, index);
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
        self.run(ray, true, cost, limit, |i, cost: &mut C| Some(nearest.consider(i, cost, &mut test)));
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
        self.run(ray, false, cost, ray.t_max, |i, cost: &mut C| {
            found = first_hit([i], ray, cost, &mut test);
            if found.is_some() { None } else { Some(ray.t_max) }
        });
        found
    }

    /// Offers the primitives of every leaf whose box the ray enters before `limit` to
    /// `visit`, which returns the new limit or `None` to stop; with `nearest_first`,
    /// children are taken nearest first.
    #[inline(always)]
    fn traverse<C: Cost, const AVX2: bool>(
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
        let entries = &self.order[..];
        if self.single_leaf {
            leaf(entries, 0, entries.len() as u32, &mut limit, cost, &mut visit);
            return;
        }
        let rc = RayConsts::new(ray.origin, inv);
        let mut stack = Stack::new();
        let mut node = 0u32;
        loop {
            cost.node();
            let n = &self.nodes[node as usize];
            let (near, hits) = if AVX2 {
                // SAFETY: `AVX2` is only true in `traverse_avx2`, which runs only where the
                // processor has been seen to support AVX2.
                #[cfg(target_arch = "x86_64")]
                unsafe {
                    avx2::slabs(n, &rc, limit)
                }
                #[cfg(not(target_arch = "x86_64"))]
                slabs(n, &rc, limit)
            } else {
                slabs(n, &rc, limit)
            };
            cost.boxes(n.child.iter().filter(|&&c| c != EMPTY).count() as u32);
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
                if hits & (1 << i) != 0 {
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
                if !leaf(entries, child, count, &mut limit, cost, &mut visit) {
                    return;
                }
            }
        }
    }

    /// [`WideBvh::traverse`] with AVX2 where the processor has it, else the portable one.
    #[inline(always)]
    fn run<C: Cost>(
        &self,
        ray: &Ray,
        nearest_first: bool,
        cost: &mut C,
        limit: f64,
        visit: impl FnMut(u32, &mut C) -> Option<f64>,
    ) {
        #[cfg(target_arch = "x86_64")]
        if avx2::available() {
            // SAFETY: the processor supports AVX2.
            unsafe { self.traverse_avx2(ray, nearest_first, cost, limit, visit) };
            return;
        }
        self.traverse::<C, false>(ray, nearest_first, cost, limit, visit);
    }

    /// [`WideBvh::traverse`] compiled for AVX2, the four slab tests of a node in one pass.
    ///
    /// # Safety
    /// The processor must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn traverse_avx2<C: Cost>(
        &self,
        ray: &Ray,
        nearest_first: bool,
        cost: &mut C,
        limit: f64,
        visit: impl FnMut(u32, &mut C) -> Option<f64>,
    ) {
        self.traverse::<C, true>(ray, nearest_first, cost, limit, visit);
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

/// Offers the primitives of a leaf (entries `first..first + count` of `order`) to `visit`,
/// keeping the limit it returns; `false` once it says stop. Generic rather than through a
/// `dyn` closure, so that the primitive test is compiled into the walk.
#[inline(always)]
fn leaf<C>(
    order: &[u32],
    first: u32,
    count: u32,
    limit: &mut f64,
    cost: &mut C,
    visit: &mut impl FnMut(u32, &mut C) -> Option<f64>,
) -> bool {
    for k in first..first + count {
        match visit(order[k as usize], cost) {
            Some(l) => *limit = l,
            None => return false,
        }
    }
    true
}

/// A ray's origin and reciprocal direction, as the slab tests take them.
#[derive(Clone, Copy)]
struct RayConsts {
    origin: [f64; 3],
    inv: [f64; 3],
}

impl RayConsts {
    #[inline(always)]
    fn new(origin: DVec3, inv: DVec3) -> RayConsts {
        RayConsts { origin: origin.to_array(), inv: inv.to_array() }
    }
}

/// `a < b ? a : b`, which is what the processor's vector minimum computes (the second
/// operand when either is NaN), so that the scalar and the vector tests agree bit for bit.
#[inline(always)]
fn min_sel(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `a > b ? a : b`, the vector maximum's rule.
#[inline(always)]
fn max_sel(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// The slab tests of a node's four children: where the ray enters each box, and a bit for
/// each (non-empty) child it enters before `limit`. In `f64` on the widened `f32` corners.
#[inline(always)]
fn slabs(n: &Node, rc: &RayConsts, limit: f64) -> ([f64; 4], u32) {
    let mut near = [0.0; 4];
    let mut hits = 0;
    for (i, entry) in near.iter_mut().enumerate() {
        let mut lo = [0.0; 3];
        let mut hi = [0.0; 3];
        for k in 0..3 {
            let t0 = (f64::from(n.min[k][i]) - rc.origin[k]) * rc.inv[k];
            let t1 = (f64::from(n.max[k][i]) - rc.origin[k]) * rc.inv[k];
            lo[k] = min_sel(t0, t1);
            hi[k] = max_sel(t0, t1);
        }
        let tn = max_sel(max_sel(lo[0], lo[1]), lo[2]);
        let tf = min_sel(min_sel(hi[0], hi[1]), hi[2]);
        *entry = tn;
        if n.child[i] != EMPTY && tn <= tf && tf >= 0.0 && tn <= limit {
            hits |= 1 << i;
        }
    }
    (near, hits)
}

/// The same slab tests, four children per instruction.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{EMPTY, Node, RayConsts};
    use std::arch::x86_64::*;

    /// Whether this processor has AVX2 (detected once, then a cached load).
    #[inline(always)]
    pub(super) fn available() -> bool {
        std::is_x86_feature_detected!("avx2")
    }

    /// [`super::slabs`], bit for bit: the same operations in the same order, with the
    /// vector minimum and maximum whose NaN rule `min_sel` and `max_sel` copy.
    ///
    /// # Safety
    /// The processor must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) unsafe fn slabs(n: &Node, rc: &RayConsts, limit: f64) -> ([f64; 4], u32) {
        let mut lo = [_mm256_setzero_pd(); 3];
        let mut hi = [_mm256_setzero_pd(); 3];
        for k in 0..3 {
            // SAFETY: each row is four `f32`s.
            let (bmin, bmax) = unsafe {
                (
                    _mm256_cvtps_pd(_mm_loadu_ps(n.min[k].as_ptr())),
                    _mm256_cvtps_pd(_mm_loadu_ps(n.max[k].as_ptr())),
                )
            };
            let o = _mm256_set1_pd(rc.origin[k]);
            let inv = _mm256_set1_pd(rc.inv[k]);
            let t0 = _mm256_mul_pd(_mm256_sub_pd(bmin, o), inv);
            let t1 = _mm256_mul_pd(_mm256_sub_pd(bmax, o), inv);
            lo[k] = _mm256_min_pd(t0, t1);
            hi[k] = _mm256_max_pd(t0, t1);
        }
        let tn = _mm256_max_pd(_mm256_max_pd(lo[0], lo[1]), lo[2]);
        let tf = _mm256_min_pd(_mm256_min_pd(hi[0], hi[1]), hi[2]);
        let inside = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_LE_OQ>(tn, tf),
            _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GE_OQ>(tf, _mm256_setzero_pd()),
                _mm256_cmp_pd::<_CMP_LE_OQ>(tn, _mm256_set1_pd(limit)),
            ),
        );
        let mut near = [0.0; 4];
        // SAFETY: `near` holds four `f64`s.
        unsafe { _mm256_storeu_pd(near.as_mut_ptr(), tn) };
        let mut valid = 0;
        for i in 0..4 {
            if n.child[i] != EMPTY {
                valid |= 1 << i;
            }
        }
        (near, _mm256_movemask_pd(inside) as u32 & valid)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::sampling::SampleRng;

    /// `n` small spheres scattered in a cube, and some rays, all from the hash-based numbers.
    fn cloud(n: u64) -> (Vec<Sphere>, Vec<Ray>) {
        let u = |i: u64, d: u32| SampleRng::new(i, 7).get(d);
        let spheres = (0..n)
            .map(|i| Sphere {
                center: DVec3::new(u(i, 0) * 20.0 - 10.0, u(i, 1) * 20.0 - 10.0, u(i, 2) * 20.0 - 10.0),
                radius: 0.05 + u(i, 3) * 0.6,
            })
            .collect();
        let mut rays: Vec<Ray> = (0..3000)
            .map(|i| {
                let o = DVec3::new(u(i, 10) * 30.0 - 15.0, u(i, 11) * 30.0 - 15.0, u(i, 12) * 30.0 - 15.0);
                let d = DVec3::new(u(i, 13) - 0.5, u(i, 14) - 0.5, u(i, 15) - 0.5).normalize();
                Ray::new(o, d)
            })
            .collect();
        // Axis-parallel rays (zero direction components: infinite reciprocals) and rays
        // starting exactly on box planes, where the slab arithmetic meets NaN.
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut d = DVec3::ZERO;
                d[axis] = sign;
                rays.push(Ray::new(DVec3::new(0.25, -0.5, 1.0), d));
                rays.push(Ray::new(DVec3::ZERO, d));
            }
        }
        (spheres, rays)
    }

    fn bounds(spheres: &[Sphere]) -> Vec<Option<Aabb>> {
        spheres.iter().map(|s| crate::geometry::Shape::Sphere(*s).bounds([0.0, 0.0])).collect()
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_slab_test_is_the_portable_one_bit_for_bit() {
        if !avx2::available() {
            return; // nothing to compare on this processor
        }
        let (spheres, mut rays) = cloud(300);
        let wide = WideBvh::build(&bounds(&spheres)).unwrap();
        // Rays whose origin sits exactly on a stored corner, with a zero component.
        for n in wide.nodes.iter().take(20) {
            let o = DVec3::new(f64::from(n.min[0][0]), f64::from(n.max[1][0]), f64::from(n.min[2][1]));
            rays.push(Ray::new(o, DVec3::X));
            rays.push(Ray::new(o, DVec3::new(0.0, 0.6, 0.8)));
        }
        let mut compared = 0;
        for ray in &rays {
            let rc = RayConsts::new(ray.origin, ray.direction.recip());
            for n in &wide.nodes {
                for limit in [f64::INFINITY, 3.0, 0.0] {
                    let (near_p, hits_p) = slabs(n, &rc, limit);
                    // SAFETY: checked above.
                    let (near_v, hits_v) = unsafe { avx2::slabs(n, &rc, limit) };
                    assert_eq!(hits_p, hits_v, "ray {ray:?}");
                    for i in 0..4 {
                        if n.child[i] != EMPTY {
                            assert_eq!(near_p[i].to_bits(), near_v[i].to_bits(), "ray {ray:?}");
                        }
                    }
                    compared += 1;
                }
            }
        }
        assert!(compared > 100_000);
    }

    #[test]
    fn both_traversals_find_the_plain_loops_nearest_hit() {
        let (spheres, rays) = cloud(500);
        let wide = WideBvh::build(&bounds(&spheres)).unwrap();
        assert!(wide.node_count() > 20);
        let test = |i: usize, r: &Ray| spheres[i].intersect(r);
        let mut hits = 0;
        for ray in &rays {
            let mut plain = Nearest::new(ray);
            for i in 0..spheres.len() {
                plain.consider(i as u32, &mut (), &mut |i, r| test(i, r));
            }
            let expected = plain.hit();
            assert_eq!(wide.intersect(ray, &mut (), test), expected, "ray {ray:?}");
            let mut portable = Nearest::new(ray);
            wide.traverse::<(), false>(ray, true, &mut (), f64::INFINITY, |i, c| {
                Some(portable.consider(i, c, &mut |i, r| test(i, r)))
            });
            assert_eq!(portable.hit(), expected, "ray {ray:?}");
            // Shadow queries: blocked exactly when something lies before the limit.
            let short = Ray { t_max: 4.0, ..*ray };
            let blocked = expected.is_some_and(|(_, t)| t < 4.0);
            assert_eq!(wide.occluded(&short, &mut (), test).is_some(), blocked, "ray {ray:?}");
            let mut found = false;
            wide.traverse::<(), false>(&short, false, &mut (), 4.0, |i, _| {
                found |= test(i as usize, &short).is_some();
                if found { None } else { Some(4.0) }
            });
            assert_eq!(found, blocked, "ray {ray:?}");
            hits += usize::from(expected.is_some());
        }
        assert!(
            hits > 300 && hits < rays.len(),
            "{hits} hits: the cloud should be hit by some rays, not all"
        );
    }
}
