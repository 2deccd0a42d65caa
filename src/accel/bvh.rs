//! A binary bounding volume hierarchy built with the surface area heuristic: the lecture's
//! hierarchical bounding boxes.

use super::{Cost, Nearest, first_hit};
use crate::geometry::{Aabb, Ray};
use crate::memory::{self, Needed, OutOfMemory};

/// Objects per leaf at most.
const LEAF_SIZE: usize = 4;
/// The deepest a node may be: past `MAX_DEPTH - 32` the build splits at the median, which
/// halves the objects at every level, so no tree gets deeper than this.
pub(super) const MAX_DEPTH: usize = 96;
/// Bins per axis for the surface area heuristic.
const BINS: usize = 12;

/// The bin of centroid coordinate `c` in `[lo, hi]`.
fn bin_of(c: f64, lo: f64, hi: f64) -> usize {
    (((c - lo) / (hi - lo)) * BINS as f64).clamp(0.0, BINS as f64 - 1.0) as usize
}

/// What a run of items holds: the union of their boxes, and the box of their centroids.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extent {
    bounds: Aabb,
    centroids: Aabb,
}

impl Extent {
    const EMPTY: Extent = Extent { bounds: Aabb::EMPTY, centroids: Aabb::EMPTY };

    fn add(&mut self, b: &Aabb) {
        self.bounds = self.bounds.union(b);
        self.centroids = self.centroids.grow(b.centre());
    }

    fn of(items: &[(u32, Aabb)]) -> Extent {
        let mut e = Extent::EMPTY;
        for (_, b) in items {
            e.add(b);
        }
        e
    }
}

/// A node's split: where its items divide and what each side holds.
struct Split {
    mid: usize,
    left: Extent,
    right: Extent,
}

/// The cheapest place to cut one axis's bins in two, by the surface-area heuristic.
struct Cut {
    /// Surface area times items, summed over the two sides.
    cost: f64,
    /// Bins on the left of the cut.
    left_bins: usize,
    /// The left side's box.
    left: Aabb,
    /// The right side's box.
    right: Aabb,
}

/// The cheapest [`Cut`] of bins holding `counts` items in `boxes`, the first of equals from
/// the left; `None` if every cut leaves a side empty.
fn cheapest_cut(counts: &[usize; BINS], boxes: &[Aabb; BINS]) -> Option<Cut> {
    let mut best: Option<Cut> = None;
    for left_bins in 1..BINS {
        let nl: usize = counts[..left_bins].iter().sum();
        let nr: usize = counts[left_bins..].iter().sum();
        if nl == 0 || nr == 0 {
            continue;
        }
        let left = boxes[..left_bins].iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        let right = boxes[left_bins..].iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        let cost = left.area() * nl as f64 + right.area() * nr as f64;
        if best.as_ref().is_none_or(|b| cost < b.cost) {
            best = Some(Cut { cost, left_bins, left, right });
        }
    }
    best
}

/// Partitions `items` (which hold `extent`) by the best binned surface-area-heuristic split
/// over the three axes, or returns `None` if every centroid falls into one place or a leaf
/// is cheaper. `scratch` holds the smaller side while the other is moved into place; it
/// needs room for half of `items`.
///
/// Each pass over the items does all it can, because at the top of a large tree they do not
/// fit in any cache: one pass bins them on all three axes, and one moves them to their side
/// while it finds each side's centroids. Each side's box is the union of its bins' boxes.
fn sah_split(items: &mut [(u32, Aabb)], extent: &Extent, scratch: &mut Vec<(u32, Aabb)>) -> Option<Split> {
    let c = &extent.centroids;
    let open = [0, 1, 2].map(|axis| c.max[axis] - c.min[axis] > 0.0);
    let mut counts = [[0usize; BINS]; 3];
    let mut boxes = [[Aabb::EMPTY; BINS]; 3];
    for (_, b) in items.iter() {
        let centre = b.centre();
        for axis in 0..3 {
            if open[axis] {
                let k = bin_of(centre[axis], c.min[axis], c.max[axis]);
                counts[axis][k] += 1;
                boxes[axis][k] = boxes[axis][k].union(b);
            }
        }
    }
    // (cost, axis, bins on the left, the two sides' boxes)
    let mut best: Option<(f64, usize, usize, Aabb, Aabb)> = None;
    for axis in (0..3).filter(|a| open[*a]) {
        if let Some(cut) = cheapest_cut(&counts[axis], &boxes[axis])
            && best.as_ref().is_none_or(|b| cut.cost < b.0)
        {
            best = Some((cut.cost, axis, cut.left_bins, cut.left, cut.right));
        }
    }
    let (cost, axis, left_bins, bl, br) = best?;
    if cost >= extent.bounds.area() * items.len() as f64 && items.len() <= 2 * LEAF_SIZE {
        return None;
    }
    let (lo, hi) = (c.min[axis], c.max[axis]);
    let mid = counts[axis][..left_bins].iter().sum();
    let left = |b: &Aabb| bin_of(b.centre()[axis], lo, hi) < left_bins;
    let [lc, rc] = stable_partition(items, mid, left, scratch);
    Some(Split {
        mid,
        left: Extent { bounds: bl, centroids: lc },
        right: Extent { bounds: br, centroids: rc },
    })
}

/// Moves the `mid` items whose box is `left` before the others, keeping the order within
/// each side (so the build is the same on every run), and returns the box of each side's
/// centroids. The smaller side waits in `scratch` (at most half of `items`) while the
/// larger one moves towards its end of the slice.
fn stable_partition(
    items: &mut [(u32, Aabb)],
    mid: usize,
    left: impl Fn(&Aabb) -> bool,
    scratch: &mut Vec<(u32, Aabb)>,
) -> [Aabb; 2] {
    let mut centroids = [Aabb::EMPTY; 2];
    let mut side = |item: &(u32, Aabb)| {
        let is_left = left(&item.1);
        let c = &mut centroids[usize::from(!is_left)];
        *c = c.grow(item.1.centre());
        is_left
    };
    scratch.clear();
    if mid <= items.len() - mid {
        // The left side waits; the right side slides to the end, read from the back so that
        // no item is overwritten before it is read.
        let mut write = items.len();
        for read in (0..items.len()).rev() {
            let item = items[read];
            if side(&item) {
                scratch.push(item);
            } else {
                write -= 1;
                items[write] = item;
            }
        }
        scratch.reverse();
        items[..mid].copy_from_slice(scratch);
    } else {
        let mut write = 0;
        for read in 0..items.len() {
            let item = items[read];
            if side(&item) {
                items[write] = item;
                write += 1;
            } else {
                scratch.push(item);
            }
        }
        items[mid..].copy_from_slice(scratch);
    }
    centroids
}

/// A node: a box and either two children or a run of objects.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Node {
    pub(super) bounds: Aabb,
    /// Leaf: `first..first + count` in `order`; inner: `count == 0`, children at `first`
    /// and `first + 1`.
    pub(super) first: u32,
    pub(super) count: u32,
}

/// A bounding volume hierarchy (median split on the widest axis of the centroids).
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    pub(super) nodes: Vec<Node>,
    /// Object indices, in leaf order.
    pub(super) order: Vec<u32>,
    /// Objects without bounds (planes), tested on every ray.
    pub(super) unbounded: Vec<u32>,
}

impl Bvh {
    /// Builds the hierarchy over primitives with these bounds (`None`: unbounded, tested
    /// on every ray); primitives are referred to by their index in `bounds`. Its arrays are
    /// allocated fallibly: a scene too large for memory is an [`OutOfMemory`], not an abort.
    pub fn build(bounds: &[Option<Aabb>]) -> Result<Bvh, OutOfMemory> {
        let bounded = bounds.iter().filter(|b| b.is_some()).count();
        let mut items: Vec<(u32, Aabb)> = memory::vec_with_capacity(bounded, Needed::BuildList)?;
        let mut unbounded = memory::vec_with_capacity(bounds.len() - bounded, Needed::Order)?;
        for (i, b) in bounds.iter().enumerate() {
            match b {
                Some(b) => items.push((i as u32, *b)),
                None => unbounded.push(i as u32),
            }
        }
        let order = memory::vec_with_capacity(bounded, Needed::Order)?;
        let mut bvh = Bvh { nodes: Vec::new(), order, unbounded };
        if !items.is_empty() {
            let mut scratch = memory::vec_with_capacity(bounded / 2 + 1, Needed::BuildList)?;
            memory::push(&mut bvh.nodes, Node { bounds: Aabb::EMPTY, first: 0, count: 0 }, Needed::Nodes)?;
            let extent = Extent::of(&items);
            bvh.split(0, &mut items, extent, 0, &mut scratch)?;
        }
        Ok(bvh)
    }

    /// Makes node `node` of `items`, which hold `extent`, and the nodes below it.
    fn split(
        &mut self,
        node: usize,
        items: &mut [(u32, Aabb)],
        extent: Extent,
        depth: usize,
        scratch: &mut Vec<(u32, Aabb)>,
    ) -> Result<(), OutOfMemory> {
        let bounds = extent.bounds;
        if items.len() <= LEAF_SIZE {
            self.nodes[node] = Node { bounds, first: self.order.len() as u32, count: items.len() as u32 };
            // `order` has room for every item (reserved by `build`).
            self.order.extend(items.iter().map(|(i, _)| *i));
            return Ok(());
        }
        let sah = if depth + 32 < MAX_DEPTH { sah_split(items, &extent, scratch) } else { None };
        let split = match sah {
            Some(split) => split,
            None => {
                // All centroids in one place, or no split pays: split at the median.
                let axis = extent.centroids.widest_axis();
                let mid = items.len() / 2;
                items.select_nth_unstable_by(mid, |a, b| {
                    a.1.centre()[axis].total_cmp(&b.1.centre()[axis]).then(a.0.cmp(&b.0))
                });
                Split { mid, left: Extent::of(&items[..mid]), right: Extent::of(&items[mid..]) }
            }
        };
        let first = self.nodes.len() as u32;
        memory::reserve(&mut self.nodes, 2, Needed::Nodes)?;
        self.nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
        self.nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
        self.nodes[node] = Node { bounds, first, count: 0 };
        let (left, right) = items.split_at_mut(split.mid);
        self.split(first as usize, left, split.left, depth + 1, scratch)?;
        self.split(first as usize + 1, right, split.right, depth + 1, scratch)
    }

    /// The nearest hit `(primitive, t)`, exactly as a plain loop finds it; `test` is the
    /// primitive test.
    pub fn intersect<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        let mut nearest = Nearest::new(ray);
        self.traverse(ray, true, cost, |i, cost| Some(nearest.consider(i, cost, &mut test)));
        nearest.hit()
    }

    /// Any hit before `ray.t_max` (the first found).
    pub fn occluded<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        let mut found = None;
        self.traverse(ray, false, cost, |i, cost| {
            found = first_hit([i], ray, cost, &mut test);
            if found.is_some() { None } else { Some(ray.t_max) }
        });
        found
    }

    /// Offers every object whose boxes the ray meets to `visit`, the unbounded ones first;
    /// `visit` returns the current limit on `t` (boxes entered beyond it are skipped) or
    /// `None` to stop. With `nearest_first` the nearer child of a node is visited first.
    #[inline]
    fn traverse<C: Cost>(
        &self,
        ray: &Ray,
        nearest_first: bool,
        cost: &mut C,
        mut visit: impl FnMut(u32, &mut C) -> Option<f64>,
    ) {
        let mut limit = ray.t_max;
        for &i in &self.unbounded {
            match visit(i, cost) {
                Some(l) => limit = l,
                None => return,
            }
        }
        if self.nodes.is_empty() {
            return;
        }
        let inv = ray.direction.recip();
        // The build keeps the depth below MAX_DEPTH, so two pushes per level always fit.
        let mut stack = [0u32; 2 * MAX_DEPTH + 2];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            cost.node();
            cost.visit_box(&node.bounds);
            cost.boxes(1);
            if !node.bounds.hit(ray, inv, limit) {
                continue;
            }
            if node.count > 0 {
                for k in node.first..node.first + node.count {
                    match visit(self.order[k as usize], cost) {
                        Some(l) => limit = l,
                        None => return,
                    }
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            if nearest_first {
                cost.boxes(2);
            }
            let far_first = nearest_first
                && self.nodes[b as usize].bounds.entry(ray, inv)
                    < self.nodes[a as usize].bounds.entry(ray, inv);
            let (near, far) = if far_first { (b, a) } else { (a, b) };
            stack[top] = far;
            stack[top + 1] = near;
            top += 2;
        }
    }

    /// Nodes in the hierarchy.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes the hierarchy holds.
    #[must_use]
    pub fn memory(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + (self.order.len() + self.unbounded.len()) * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Items `0..n` whose boxes sit at `x = i`, so a predicate on the box is one on `i`.
    fn items(n: u32) -> Vec<(u32, Aabb)> {
        (0..n)
            .map(|i| {
                let p = DVec3::new(f64::from(i), 0.0, 0.0);
                (i, Aabb { min: p, max: p + DVec3::ONE })
            })
            .collect()
    }

    #[test]
    fn the_partition_is_stable_on_both_sides_whichever_side_is_smaller() {
        // Lefts few (they wait in the scratch), lefts many (the rights wait), none, all.
        type Case = (&'static str, fn(u32) -> bool);
        let cases: [Case; 5] = [
            ("every seventh", |i| i % 7 == 0),
            ("all but every seventh", |i| i % 7 != 0),
            ("none", |_| false),
            ("all", |_| true),
            ("a pattern", |i| i.wrapping_mul(2_654_435_761) % 5 < 2),
        ];
        for n in [1, 2, 9, 100, 1001] {
            for (name, left) in cases {
                let mut got = items(n);
                let mut scratch = Vec::with_capacity(n as usize / 2 + 1);
                let capacity = scratch.capacity();
                let on_left = |b: &Aabb| left(b.min.x as u32);
                let (l, r): (Vec<_>, Vec<_>) = items(n).into_iter().partition(|(i, _)| left(*i));
                let centroids = stable_partition(&mut got, l.len(), on_left, &mut scratch);
                assert_eq!(got, [l.clone(), r.clone()].concat(), "{name}, {n}: not the stable partition");
                assert_eq!(centroids, [Extent::of(&l).centroids, Extent::of(&r).centroids], "{name}, {n}");
                assert_eq!(scratch.capacity(), capacity, "{name}, {n}: the scratch grew past half");
            }
        }
    }

    /// The build as first written, kept as the reference: every pass over the items does
    /// one thing (the node's box, its centroids, one axis's bins, the partition into new
    /// vectors).
    fn reference(bounds: &[Aabb]) -> (Vec<Node>, Vec<u32>) {
        fn split(
            nodes: &mut Vec<Node>,
            order: &mut Vec<u32>,
            node: usize,
            items: &mut [(u32, Aabb)],
            depth: usize,
        ) {
            let bounds = items.iter().fold(Aabb::EMPTY, |b, (_, x)| b.union(x));
            if items.len() <= LEAF_SIZE {
                nodes[node] = Node { bounds, first: order.len() as u32, count: items.len() as u32 };
                order.extend(items.iter().map(|(i, _)| *i));
                return;
            }
            let centroids = items.iter().fold(Aabb::EMPTY, |b, (_, x)| b.grow(x.centre()));
            let mut best: Option<(f64, usize, usize)> = None;
            for axis in 0..3 {
                let (lo, hi) = (centroids.min[axis], centroids.max[axis]);
                if hi - lo <= 0.0 {
                    continue;
                }
                let mut counts = [0usize; BINS];
                let mut boxes = [Aabb::EMPTY; BINS];
                for (_, b) in items.iter() {
                    let k = bin_of(b.centre()[axis], lo, hi);
                    counts[k] += 1;
                    boxes[k] = boxes[k].union(b);
                }
                // The cut itself is shared: the one-pass build changed how items are binned
                // and moved, which is what this reference checks.
                if let Some(cut) = cheapest_cut(&counts, &boxes)
                    && best.is_none_or(|(c, _, _)| cut.cost < c)
                {
                    best = Some((cut.cost, axis, cut.left_bins));
                }
            }
            let sah = best.filter(|(cost, ..)| {
                !(*cost >= bounds.area() * items.len() as f64 && items.len() <= 2 * LEAF_SIZE)
            });
            let mid = match sah.filter(|_| depth + 32 < MAX_DEPTH) {
                Some((_, axis, left_bins)) => {
                    let (lo, hi) = (centroids.min[axis], centroids.max[axis]);
                    let (mut left, right): (Vec<_>, Vec<_>) =
                        items.iter().partition(|(_, b)| bin_of(b.centre()[axis], lo, hi) < left_bins);
                    let mid = left.len();
                    left.extend(right);
                    items.copy_from_slice(&left);
                    mid
                }
                None => {
                    let axis = centroids.widest_axis();
                    let mid = items.len() / 2;
                    items.select_nth_unstable_by(mid, |a, b| {
                        a.1.centre()[axis].total_cmp(&b.1.centre()[axis]).then(a.0.cmp(&b.0))
                    });
                    mid
                }
            };
            let first = nodes.len() as u32;
            nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
            nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
            nodes[node] = Node { bounds, first, count: 0 };
            let (left, right) = items.split_at_mut(mid);
            split(nodes, order, first as usize, left, depth + 1);
            split(nodes, order, first as usize + 1, right, depth + 1);
        }
        let mut items: Vec<(u32, Aabb)> =
            bounds.iter().copied().enumerate().map(|(i, b)| (i as u32, b)).collect();
        let (mut nodes, mut order) = (vec![Node { bounds: Aabb::EMPTY, first: 0, count: 0 }], Vec::new());
        split(&mut nodes, &mut order, 0, &mut items, 0);
        (nodes, order)
    }

    /// A deterministic stream of numbers in `[0, 1)`.
    fn numbers(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = crate::sampling::mix64(state.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn the_build_makes_the_reference_tree_node_for_node() {
        let mut next = numbers(7);
        let mut scenes: Vec<(&str, Vec<Aabb>)> = Vec::new();
        // A cloud of boxes of many sizes.
        scenes.push((
            "cloud",
            (0..5000)
                .map(|_| {
                    let p = DVec3::new(next(), next(), next()) * 100.0;
                    Aabb { min: p, max: p + DVec3::new(next(), next(), next()) * 3.0 }
                })
                .collect(),
        ));
        // A flat grid of thin triangles' boxes (one axis closed to every split).
        scenes.push((
            "flat",
            (0..3000)
                .map(|i| {
                    let p = DVec3::new(f64::from(i % 60), 0.0, f64::from(i / 60));
                    Aabb { min: p, max: p + DVec3::new(1.0, 0.0, 1.0) }
                })
                .collect(),
        ));
        // Many boxes with one centroid (the median split), and nested shells (deep trees).
        scenes.push((
            "one centroid",
            (0..200)
                .map(|i| Aabb { min: DVec3::splat(-f64::from(i)), max: DVec3::splat(f64::from(i)) })
                .collect(),
        ));
        scenes.push((
            "shells",
            (0..2000)
                .map(|i| {
                    let r = 1.5f64.powi(i % 60);
                    Aabb {
                        min: DVec3::splat(-r) + DVec3::X * f64::from(i),
                        max: DVec3::splat(r) + DVec3::X * f64::from(i),
                    }
                })
                .collect(),
        ));
        for (name, boxes) in scenes {
            let bounds: Vec<Option<Aabb>> = boxes.iter().copied().map(Some).collect();
            let built = Bvh::build(&bounds).unwrap();
            let (nodes, order) = reference(&boxes);
            assert_eq!(built.nodes, nodes, "{name}: another tree than the reference build's");
            assert_eq!(built.order, order, "{name}: another leaf order than the reference build's");
            assert!(built.nodes.len() > 10, "{name}: a tree worth comparing");
        }
    }
}
