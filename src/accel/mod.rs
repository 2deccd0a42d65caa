//! Acceleration structures: which primitives a ray is tested against.
//!
//! The lecture's remedies for "every ray is tested against every object", each a variant
//! of [`Accel`]: test everything ([`AccelKind::None`]), test each object's bounding box
//! first ([`AccelKind::Boxes`]), a hierarchy of boxes ([`AccelKind::Bvh`]) and uniform
//! spatial subdivision walked cell by cell ([`AccelKind::Grid`]). [`AccelKind::Auto`], the
//! default, takes what the scene needs: the plain loop for a few objects, the hierarchy
//! for many.
//!
//! The seam: a structure is built from the primitives' bounds only
//! ([`Shape::bounds`](crate::geometry::Shape::bounds); `None` for an infinite plane, which
//! every structure tests on every ray) and queried with the primitive test as a closure,
//! so this module knows nothing of scenes. Every structure returns exactly the hit the
//! plain loop returns (the nearest `t`, the lower index on a tie), so images and ray
//! trees do not depend on the choice. Each query reports its work to a [`Cost`]: the
//! no-op `()` when rendering, a [`RayCost`] when the debugger records a tree.
//!
//! With [`AccelKind::Wide`] the scene also builds a [`CameraBuffer`] and a [`LightBuffer`]
//! for each point light: lists of primitives over cells of directions, which answer a
//! camera ray or a shadow ray with a few primitive tests and no boxes. Their answers are
//! exact too (whether a shadow ray is blocked, and a camera ray's nearest hit), and a ray
//! they cannot vouch for goes to the hierarchy.

mod bvh;
pub mod camera_buffer;
mod cells;
pub mod grid;
pub mod light_buffer;
mod list;
mod wide;

pub use bvh::Bvh;
pub use camera_buffer::CameraBuffer;
pub use cells::BufferSize;
pub use grid::Grid;
pub use light_buffer::LightBuffer;
pub use list::BoxList;
pub use wide::WideBvh;

use crate::geometry::{Aabb, Ray};
use serde::{Deserialize, Serialize};

/// From this many bounded primitives on, [`AccelKind::Auto`] builds a hierarchy; below it
/// the plain loop is faster (and models no more than the scene needs).
pub const BVH_THRESHOLD: usize = 12;

/// Which structure a scene uses (`settings.accel`, `--accel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AccelKind {
    /// Every primitive is tested: the lecture's baseline.
    None,
    /// Each primitive's bounding box is tested first, the primitive only if its box is hit.
    Boxes,
    /// A bounding volume hierarchy (binary, surface area heuristic).
    Bvh,
    /// A uniform grid walked with a 3D DDA (Amanatides and Woo).
    Grid,
    /// The hierarchy collapsed to four children per node, with `f32` boxes rounded
    /// outward, and buffers that answer camera rays and shadow rays to point lights from
    /// lists: the fast one.
    Wide,
    /// What the scene needs: `none` below [`BVH_THRESHOLD`] bounded primitives, else `wide`.
    #[default]
    Auto,
}

impl AccelKind {
    /// Every choice, in the order benchmarks list them.
    pub const ALL: [AccelKind; 6] = [
        AccelKind::None,
        AccelKind::Boxes,
        AccelKind::Bvh,
        AccelKind::Grid,
        AccelKind::Wide,
        AccelKind::Auto,
    ];

    /// The name as written in scene files and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            AccelKind::None => "none",
            AccelKind::Boxes => "boxes",
            AccelKind::Bvh => "bvh",
            AccelKind::Grid => "grid",
            AccelKind::Wide => "wide",
            AccelKind::Auto => "auto",
        }
    }
}

/// What one ray's queries cost.
pub trait Cost {
    /// Whether [`Cost::visit_box`] records anything: structures skip making the boxes
    /// otherwise (known at compile time, so rendering pays nothing for it).
    const RECORDS_BOXES: bool = false;

    /// `n` bounding boxes were tested.
    #[inline(always)]
    fn boxes(&mut self, n: u32) {
        let _ = n;
    }
    /// A primitive was tested.
    #[inline(always)]
    fn primitive(&mut self) {}
    /// A node of a hierarchy was visited.
    #[inline(always)]
    fn node(&mut self) {}
    /// A cell of a grid was visited.
    #[inline(always)]
    fn cell(&mut self) {}
    /// The box of the node or cell just visited, for drawing what a query walked through.
    #[inline(always)]
    fn visit_box(&mut self, bounds: &Aabb) {
        let _ = bounds;
    }
}

/// Records the boxes a query visits, in order: a hierarchy's nodes or a grid's cells.
/// What the cross-section draws for the selected ray.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BoxLog {
    /// The boxes, in visiting order.
    pub boxes: Vec<Aabb>,
}

impl Cost for BoxLog {
    const RECORDS_BOXES: bool = true;

    fn visit_box(&mut self, bounds: &Aabb) {
        // A pathological walk stops being recorded, not the query.
        if self.boxes.len() < 100_000 {
            self.boxes.push(*bounds);
        }
    }
}

/// Counting nothing: what rendering passes, so counting costs nothing there.
impl Cost for () {}

/// The counts of one ray's queries, as ray trees record them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, schemars::JsonSchema)]
pub struct RayCost {
    /// Bounding boxes tested (for a hierarchy, every slab test: the node's own box and the
    /// two children's entry points used to order them).
    pub boxes_tested: u32,
    /// Primitive intersection tests.
    pub primitives_tested: u32,
    /// Hierarchy nodes visited.
    pub nodes_visited: u32,
    /// Grid cells visited, or 1 for a query a camera or light buffer answered.
    pub cells_visited: u32,
}

impl RayCost {
    /// Box and primitive tests together: the ray's total intersection tests.
    #[must_use]
    pub fn tests(&self) -> u32 {
        self.boxes_tested.saturating_add(self.primitives_tested)
    }

    /// In words, zero counts left out: `12 boxes, 3 primitives, 6 nodes`.
    #[must_use]
    pub fn describe(&self) -> String {
        let parts: Vec<String> = [
            (self.boxes_tested, "box", "boxes"),
            (self.primitives_tested, "primitive", "primitives"),
            (self.nodes_visited, "node", "nodes"),
            (self.cells_visited, "cell", "cells"),
        ]
        .iter()
        .filter(|(n, _, _)| *n > 0)
        .map(|(n, one, many)| format!("{n} {}", if *n == 1 { one } else { many }))
        .collect();
        if parts.is_empty() { "no tests".into() } else { parts.join(", ") }
    }

    /// The sum of two costs.
    #[must_use]
    pub fn plus(self, o: RayCost) -> RayCost {
        RayCost {
            boxes_tested: self.boxes_tested.saturating_add(o.boxes_tested),
            primitives_tested: self.primitives_tested.saturating_add(o.primitives_tested),
            nodes_visited: self.nodes_visited.saturating_add(o.nodes_visited),
            cells_visited: self.cells_visited.saturating_add(o.cells_visited),
        }
    }
}

impl Cost for RayCost {
    #[inline(always)]
    fn boxes(&mut self, n: u32) {
        self.boxes_tested = self.boxes_tested.saturating_add(n);
    }
    #[inline(always)]
    fn primitive(&mut self) {
        self.primitives_tested = self.primitives_tested.saturating_add(1);
    }
    #[inline(always)]
    fn node(&mut self) {
        self.nodes_visited = self.nodes_visited.saturating_add(1);
    }
    #[inline(always)]
    fn cell(&mut self) {
        self.cells_visited = self.cells_visited.saturating_add(1);
    }
}

/// The nearest hit of one query so far, kept as the plain loop keeps it: the smallest `t`,
/// the lower index on a tie. Every structure's nearest-hit query goes through it.
pub(crate) struct Nearest {
    probe: Ray,
    t_max: f64,
    best: Option<(usize, f64)>,
}

impl Nearest {
    /// No hit yet along `ray`.
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> Nearest {
        Nearest { probe: *ray, t_max: ray.t_max, best: None }
    }

    /// Tests primitive `i` and keeps its hit if it is the nearest so far; returns the new
    /// limit on `t`.
    #[inline(always)]
    pub(crate) fn consider<C: Cost>(
        &mut self,
        i: u32,
        cost: &mut C,
        test: &mut impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> f64 {
        let i = i as usize;
        cost.primitive();
        if let Some(t) = test(i, &self.probe)
            && self.best.is_none_or(|(bi, bt)| t < bt || (t == bt && i < bi))
        {
            self.best = Some((i, t));
            // Ties are still tested, so that the lower index wins above.
            self.probe.t_max = t.next_up();
        }
        self.limit()
    }

    /// How far a nearer hit can still be.
    #[inline(always)]
    pub(crate) fn limit(&self) -> f64 {
        self.best.map_or(self.t_max, |(_, t)| t)
    }

    /// The hit found, if any.
    #[inline(always)]
    pub(crate) fn hit(&self) -> Option<(usize, f64)> {
        self.best
    }
}

/// The first of `items` that `ray` hits, testing them in order: an any-hit query.
#[inline(always)]
pub(crate) fn first_hit<C: Cost>(
    items: impl IntoIterator<Item = u32>,
    ray: &Ray,
    cost: &mut C,
    test: &mut impl FnMut(usize, &Ray) -> Option<f64>,
) -> Option<(usize, f64)> {
    items.into_iter().find_map(|i| {
        cost.primitive();
        test(i as usize, ray).map(|t| (i as usize, t))
    })
}

/// A built structure: the closed set of the lecture's methods.
#[derive(Debug, Clone, PartialEq)]
pub enum Accel {
    /// Every primitive, in order.
    List {
        /// How many.
        count: usize,
    },
    /// Each bounded primitive's box first.
    Boxes(BoxList),
    /// A bounding volume hierarchy.
    Bvh(Bvh),
    /// A uniform grid.
    Grid(Grid),
    /// A 4-wide hierarchy.
    Wide(WideBvh),
}

/// An acceleration structure that does not fit in memory.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "cannot build the `{}` acceleration structure over {}: {cause}",
    structure.name(),
    crate::limits::counted(*objects as u64, "object")
)]
pub struct BuildError {
    /// The structure (never `auto`: the one it chose).
    pub structure: AccelKind,
    /// The objects it was built over (a mesh counts as its triangles).
    pub objects: usize,
    /// The request that failed.
    pub cause: crate::memory::OutOfMemory,
}

impl Accel {
    /// Builds the structure `kind` asks for over primitives with these bounds (`None`:
    /// unbounded); `grid_resolution` overrides the grid's cells per axis. A structure too
    /// large for memory is a [`BuildError`], not an abort.
    pub fn build(
        kind: AccelKind,
        bounds: &[Option<Aabb>],
        grid_resolution: Option<[u32; 3]>,
    ) -> Result<Accel, BuildError> {
        let structure = match kind {
            AccelKind::Auto => Accel::chosen_for(bounds.iter().filter(|b| b.is_some()).count()),
            kind => kind,
        };
        Accel::build_exactly(kind, bounds, grid_resolution).map_err(|cause| BuildError {
            structure,
            objects: bounds.len(),
            cause,
        })
    }

    fn build_exactly(
        kind: AccelKind,
        bounds: &[Option<Aabb>],
        grid_resolution: Option<[u32; 3]>,
    ) -> Result<Accel, crate::memory::OutOfMemory> {
        Ok(match kind {
            AccelKind::None => Accel::List { count: bounds.len() },
            AccelKind::Boxes => Accel::Boxes(BoxList::build(bounds)?),
            AccelKind::Bvh => Accel::Bvh(Bvh::build(bounds)?),
            AccelKind::Grid => Accel::Grid(Grid::build(bounds, grid_resolution)?),
            AccelKind::Wide => Accel::Wide(WideBvh::build(bounds)?),
            AccelKind::Auto => {
                let bounded = bounds.iter().filter(|b| b.is_some()).count();
                match Accel::chosen_for(bounded) {
                    AccelKind::Wide => Accel::Wide(WideBvh::build(bounds)?),
                    _ => Accel::List { count: bounds.len() },
                }
            }
        })
    }

    /// The structure `auto` chooses for this many bounded primitives (`wide` from
    /// [`BVH_THRESHOLD`] on, else `none`).
    #[must_use]
    pub fn chosen_for(bounded: usize) -> AccelKind {
        if bounded >= BVH_THRESHOLD { AccelKind::Wide } else { AccelKind::None }
    }

    /// Which structure this is (never `Auto`).
    #[must_use]
    pub fn kind(&self) -> AccelKind {
        match self {
            Accel::List { .. } => AccelKind::None,
            Accel::Boxes(_) => AccelKind::Boxes,
            Accel::Bvh(_) => AccelKind::Bvh,
            Accel::Grid(_) => AccelKind::Grid,
            Accel::Wide(_) => AccelKind::Wide,
        }
    }

    /// Bytes the structure holds beyond the primitives.
    #[must_use]
    pub fn memory(&self) -> usize {
        match self {
            Accel::List { .. } => 0,
            Accel::Boxes(b) => b.memory(),
            Accel::Bvh(b) => b.memory(),
            Accel::Grid(g) => g.memory(),
            Accel::Wide(w) => w.memory(),
        }
    }

    /// The nearest hit `(primitive, t)` in `(0, ray.t_max)`: the smallest `t`, the lower
    /// index on a tie. `test(i, ray)` is primitive `i`'s intersection test.
    #[inline]
    pub fn intersect<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        match self {
            Accel::List { count } => {
                let mut nearest = Nearest::new(ray);
                for i in 0..*count as u32 {
                    nearest.consider(i, cost, &mut test);
                }
                nearest.hit()
            }
            Accel::Boxes(b) => b.intersect(ray, cost, test),
            Accel::Bvh(b) => b.intersect(ray, cost, test),
            Accel::Grid(g) => g.intersect(ray, cost, test),
            Accel::Wide(w) => w.intersect(ray, cost, test),
        }
    }

    /// Some hit in `(0, ray.t_max)`, if there is one (which one depends on the structure;
    /// only whether there is one is the same for all).
    #[inline]
    pub fn occluded<C: Cost>(
        &self,
        ray: &Ray,
        cost: &mut C,
        mut test: impl FnMut(usize, &Ray) -> Option<f64>,
    ) -> Option<(usize, f64)> {
        match self {
            Accel::List { count } => first_hit(0..*count as u32, ray, cost, &mut test),
            Accel::Boxes(b) => b.occluded(ray, cost, test),
            Accel::Bvh(b) => b.occluded(ray, cost, test),
            Accel::Grid(g) => g.occluded(ray, cost, test),
            Accel::Wide(w) => w.occluded(ray, cost, test),
        }
    }
}
