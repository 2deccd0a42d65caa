//! Uniform spatial subdivision: the bounds of the scene cut into equal cells, each listing
//! the primitives whose boxes overlap it, walked along the ray one cell at a time with the
//! 3D digital differential analyser of Amanatides and Woo (1987).
//!
//! The walk stops at the first cell that ends beyond the nearest hit found so far, so the
//! hit is the one the plain loop finds. A primitive spanning several cells is tested in
//! each (no mailboxing): the test counts show what that costs.

use super::{Cost, Nearest, first_hit};
use crate::geometry::{Aabb, Ray};
use crate::memory::{self, Needed, OutOfMemory};
use glam::DVec3;

/// Most cells along one axis.
pub const MAX_RESOLUTION: u32 = 256;
/// Most cells in all.
pub const MAX_CELLS: u64 = 1 << 22;
/// Most (cell, primitive) entries: past this the resolution is halved until it fits.
pub const MAX_ENTRIES: u64 = 1 << 26;

/// A uniform grid over the bounded primitives; the unbounded ones are tested on every ray.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    bounds: Aabb,
    resolution: [u32; 3],
    cell: DVec3,
    /// Cell `c`'s primitives are `items[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
    unbounded: Vec<u32>,
}

impl Grid {
    /// Builds the grid. Without `resolution`, the cells per axis follow the primitive count
    /// as pbrt's first grid had it: about 3·∛N cells along the longest side, cubes as near
    /// as the bounds allow, at most [`MAX_RESOLUTION`] per axis. Its arrays are allocated
    /// fallibly ([`OutOfMemory`]).
    pub fn build(bounds: &[Option<Aabb>], resolution: Option<[u32; 3]>) -> Result<Grid, OutOfMemory> {
        let count = bounds.iter().filter(|b| b.is_some()).count();
        let mut unbounded = memory::vec_with_capacity(bounds.len() - count, Needed::Order)?;
        let mut bounded: Vec<(u32, Aabb)> = memory::vec_with_capacity(count, Needed::BuildList)?;
        for (i, b) in bounds.iter().enumerate() {
            match b {
                Some(b) => bounded.push((i as u32, *b)),
                None => unbounded.push(i as u32),
            }
        }
        let world = bounded.iter().fold(Aabb::EMPTY, |w, (_, b)| w.union(b));
        if bounded.is_empty() {
            return Ok(Grid {
                bounds: Aabb::EMPTY,
                resolution: [0; 3],
                cell: DVec3::ONE,
                starts: vec![0],
                items: Vec::new(),
                unbounded,
            });
        }
        // A flat scene still gets cells of some thickness.
        let extent =
            (world.max - world.min).max(DVec3::splat((world.max - world.min).max_element() * 1e-6 + 1e-12));
        let world = Aabb { min: world.min, max: world.min + extent };
        let mut res = resolution.map_or_else(
            || {
                let per_unit = 3.0 * (bounded.len() as f64).cbrt() / extent.max_element();
                [0, 1, 2].map(|a| ((extent[a] * per_unit).round() as u32).clamp(1, MAX_RESOLUTION))
            },
            |r| r.map(|n| n.clamp(1, MAX_RESOLUTION)),
        );
        loop {
            let cells = res.iter().map(|&n| u64::from(n)).product::<u64>();
            let entries = entries_for(&bounded, &world, res);
            if (cells <= MAX_CELLS && entries <= MAX_ENTRIES) || res == [1, 1, 1] {
                break;
            }
            res = res.map(|n| (n / 2).max(1));
        }
        let cell = extent / DVec3::new(f64::from(res[0]), f64::from(res[1]), f64::from(res[2]));
        let mut grid =
            Grid { bounds: world, resolution: res, cell, starts: Vec::new(), items: Vec::new(), unbounded };
        let cells = res.iter().map(|&n| n as usize).product::<usize>();
        let mut counts = memory::vec_filled(cells + 1, 0u32, Needed::Cells)?;
        for (_, b) in &bounded {
            grid.for_cells(b, |c| counts[c + 1] += 1);
        }
        for c in 0..cells {
            counts[c + 1] += counts[c];
        }
        let mut fill = memory::copied(&counts, Needed::Cells)?;
        grid.items = memory::vec_filled(counts[cells] as usize, 0, Needed::Cells)?;
        for (i, b) in &bounded {
            let (items, fill) = (&mut grid.items, &mut fill);
            grid_cells(&grid.bounds, grid.cell, grid.resolution, b, |c| {
                items[fill[c] as usize] = *i;
                fill[c] += 1;
            });
        }
        grid.starts = counts;
        Ok(grid)
    }

    /// Cells per axis.
    #[must_use]
    pub fn resolution(&self) -> [u32; 3] {
        self.resolution
    }

    /// Bytes it holds.
    #[must_use]
    pub fn memory(&self) -> usize {
        (self.starts.len() + self.items.len() + self.unbounded.len()) * 4
    }

    fn for_cells(&self, b: &Aabb, f: impl FnMut(usize)) {
        grid_cells(&self.bounds, self.cell, self.resolution, b, f);
    }

    fn cell_index(&self, c: [u32; 3]) -> usize {
        let [nx, ny, _] = self.resolution.map(|n| n as usize);
        (c[2] as usize * ny + c[1] as usize) * nx + c[0] as usize
    }

    /// The box of cell `c`.
    fn cell_box(&self, c: [u32; 3]) -> Aabb {
        let lo = self.bounds.min + self.cell * DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2]));
        Aabb { min: lo, max: lo + self.cell }
    }

    /// Walks the cells the ray crosses within `(0, limit)`, nearest first, offering each
    /// cell (its coordinates, its primitives and where the ray leaves it) to `visit`, which
    /// returns the new limit (a hit found shortens the walk) or `None` to stop.
    fn walk<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut limit: f64,
        mut visit: impl FnMut([u32; 3], &[u32], f64, &mut C) -> Option<f64>,
    ) {
        if self.items.is_empty() {
            return;
        }
        let inv = ray.direction.recip();
        let (near, far) = self.bounds.span(ray, inv);
        let t0 = near.max(0.0);
        // (NaN bounds compare false: nothing to walk.)
        if t0.partial_cmp(&far.min(limit)).is_none_or(|o| o == std::cmp::Ordering::Greater) {
            return;
        }
        let p = ray.origin + ray.direction * t0;
        let mut c = [0u32; 3];
        let mut next = [f64::INFINITY; 3];
        let mut delta = [f64::INFINITY; 3];
        let mut step = [0i64; 3];
        for a in 0..3 {
            let n = self.resolution[a];
            let k = ((p[a] - self.bounds.min[a]) / self.cell[a]).floor();
            c[a] = if k.is_finite() { (k.max(0.0) as u32).min(n - 1) } else { 0 };
            let d = ray.direction[a];
            if d > 0.0 {
                step[a] = 1;
                let edge = self.bounds.min[a] + f64::from(c[a] + 1) * self.cell[a];
                next[a] = (edge - ray.origin[a]) * inv[a];
                delta[a] = self.cell[a] * inv[a];
            } else if d < 0.0 {
                step[a] = -1;
                let edge = self.bounds.min[a] + f64::from(c[a]) * self.cell[a];
                next[a] = (edge - ray.origin[a]) * inv[a];
                delta[a] = -self.cell[a] * inv[a];
            }
        }
        loop {
            cost.cell();
            if C::RECORDS_BOXES {
                cost.visit_box(&self.cell_box(c));
            }
            let idx = self.cell_index(c);
            let items = &self.items[self.starts[idx] as usize..self.starts[idx + 1] as usize];
            let exit = next[0].min(next[1]).min(next[2]);
            match visit(c, items, exit, cost) {
                Some(l) => limit = l,
                None => return,
            }
            if exit > limit {
                return;
            }
            let a = if next[0] <= next[1] && next[0] <= next[2] {
                0
            } else if next[1] <= next[2] {
                1
            } else {
                2
            };
            let k = i64::from(c[a]) + step[a];
            if k < 0 || k >= i64::from(self.resolution[a]) {
                return;
            }
            c[a] = k as u32;
            next[a] += delta[a];
        }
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
        self.walk(ray, cost, limit, |_, items, exit, cost| {
            for &i in items {
                nearest.consider(i, cost, &mut test);
            }
            // A hit before this cell's far side is final: every later cell lies beyond it.
            // (Strictly before, so that a tie on the boundary still meets the next cell.)
            nearest.hit().is_none_or(|(_, t)| t >= exit).then(|| nearest.limit())
        });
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
        self.walk(ray, cost, ray.t_max, |_, items, _, cost| {
            found = first_hit(items.iter().copied(), ray, cost, &mut test);
            found.is_none().then_some(ray.t_max)
        });
        found
    }
}

/// Calls `f` with the index of every cell `b` overlaps.
fn grid_cells(world: &Aabb, cell: DVec3, res: [u32; 3], b: &Aabb, mut f: impl FnMut(usize)) {
    let range = |a: usize| {
        let lo = ((b.min[a] - world.min[a]) / cell[a]).floor().max(0.0) as u32;
        let hi = ((b.max[a] - world.min[a]) / cell[a]).floor().max(0.0) as u32;
        (lo.min(res[a] - 1), hi.min(res[a] - 1))
    };
    let (x, y, z) = (range(0), range(1), range(2));
    let (nx, ny) = (res[0] as usize, res[1] as usize);
    for k in z.0..=z.1 {
        for j in y.0..=y.1 {
            for i in x.0..=x.1 {
                f((k as usize * ny + j as usize) * nx + i as usize);
            }
        }
    }
}

/// How many (cell, primitive) entries a grid of resolution `res` would hold.
fn entries_for(bounded: &[(u32, Aabb)], world: &Aabb, res: [u32; 3]) -> u64 {
    let cell = (world.max - world.min) / DVec3::new(f64::from(res[0]), f64::from(res[1]), f64::from(res[2]));
    bounded
        .iter()
        .map(|(_, b)| {
            let span = |a: usize| {
                let lo = ((b.min[a] - world.min[a]) / cell[a]).floor().max(0.0).min(f64::from(res[a] - 1));
                let hi = ((b.max[a] - world.min[a]) / cell[a]).floor().max(0.0).min(f64::from(res[a] - 1));
                (hi - lo) as u64 + 1
            };
            span(0) * span(1) * span(2)
        })
        .sum()
}
