//! Lists of primitives over windows of planes of directions: what the light buffer and the
//! camera buffer share. Each primitive has an extent on a plane (a rectangle of
//! coordinates, found by the buffer); a window of the plane is cut into cells, each listing
//! the primitives whose extent meets it; two more lists hold those that reach the rest of
//! the rectangle where rays are expected (a reference: the image, a cube's face), and those
//! that reach beyond it, for the coordinates that fall there.

use crate::geometry::Aabb;

/// The widening of every extent: `MARGIN · (1 + |x|)` on each side. The buffers' queries
/// are off by about 1e-15 of that, and at worst (see their `occluded` and `nearest`) by
/// 1e-8, so it is loose by orders of magnitude, and it costs nothing: cells are far wider.
pub(super) const MARGIN: f64 = 1e-6;

/// Most cells along a side of a window.
pub const MAX_RESOLUTION: u32 = 1024;

/// Most (cell, primitive) entries of one buffer: past this the cells are made larger until
/// it fits. The limit is also at most [`ENTRIES_PER_PRIMITIVE`] per primitive, so a
/// buffer never holds much more than the scene does.
pub const MAX_ENTRIES: u64 = 1 << 23;

/// Most entries per primitive (with at least 65,536 allowed).
pub const ENTRIES_PER_PRIMITIVE: u64 = 64;

/// Most cells of one buffer.
pub const MAX_CELLS: u32 = 1 << 21;

/// The longest mean list a buffer is built with.
const MAX_MEAN_LIST: f64 = 16.0;

/// The mean list length cells are made smaller for (while that shortens the lists).
const TARGET_LIST: f64 = 2.0;

/// A primitive and its extent `[u0, u1, v0, v1]` on a plane, widened by [`MARGIN`].
pub(super) type Extent = (u32, [f64; 4]);

/// `[lo, hi]` widened by the margin.
#[inline]
pub(super) fn widen(lo: f64, hi: f64) -> (f64, f64) {
    (lo - MARGIN * (1.0 + lo.abs()), hi + MARGIN * (1.0 + hi.abs()))
}

/// A window of one plane, cut into `ru × rv` cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Window {
    /// The window's lower corner.
    u0: f64,
    v0: f64,
    /// Cells per unit of the coordinates.
    su: f64,
    sv: f64,
    /// Cells along each side (0: no window).
    ru: u32,
    rv: u32,
    /// The window's first cell.
    first: u32,
    /// The cell for coordinates in `reference` but not in the window: it lists the
    /// primitives whose extent meets that part.
    rest: u32,
    /// The cell for coordinates outside `reference`.
    outside: u32,
    /// The rectangle the plane's rays are expected in.
    reference: [f64; 4],
}

impl Window {
    /// The cell of coordinates `(u, v)`.
    #[inline(always)]
    fn cell(&self, u: f64, v: f64) -> u32 {
        let x = (u - self.u0) * self.su;
        let y = (v - self.v0) * self.sv;
        let [r0, r1, s0, s1] = self.reference;
        // The reference first: a window stretched to a minimum width may reach past it, and
        // the cells list only the parts of extents inside it.
        if !(u >= r0 && u <= r1 && v >= s0 && v <= s1) {
            self.outside
        } else if x >= 0.0 && y >= 0.0 && x < f64::from(self.ru) && y < f64::from(self.rv) {
            self.first + (y as u32) * self.ru + x as u32
        } else {
            self.rest
        }
    }
}

/// How big a camera or light buffer is, as `check` reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferSize {
    /// Cells in all.
    pub cells: usize,
    /// (cell, primitive) entries in all.
    pub entries: usize,
    /// Primitives tested on every ray, whatever its cell.
    pub always: usize,
    /// Bytes held.
    pub bytes: usize,
}

/// The size of a scene for a buffer's tolerances: the largest coordinate of `start` and of
/// the bounded primitives' boxes. `None` if a box is not finite, no primitive is bounded,
/// or the size is not a positive finite number.
pub(super) fn scene_size(start: f64, bounds: &[Option<Aabb>]) -> Option<f64> {
    let mut size = start;
    for b in bounds.iter().flatten() {
        if !(b.min.is_finite() && b.max.is_finite()) {
            return None;
        }
        size = size.max(b.min.abs().max_element()).max(b.max.abs().max_element());
    }
    (size > 0.0 && size.is_finite() && bounds.iter().any(Option::is_some)).then_some(size)
}

/// The cells of some planes and their lists, and the primitives tested on every ray.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct CellLists {
    windows: Vec<Window>,
    /// Cell `c`'s primitives are `items[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Primitives every query tests, whatever its cell (unbounded ones, say).
    always: Vec<u32>,
}

impl CellLists {
    /// The lists of extents `on[p]` of each plane `p`, whose rays fall in the rectangle
    /// `reference` (`[u0, u1, v0, v1]`), beside the primitives `always` tested: each plane's
    /// window is the part of `reference` its small primitives (less than a quarter of it)
    /// cover, cut into about eight cells per primitive, finer where lists are long. `None`
    /// if even coarse cells would hold more entries than the limits allow ([`MAX_ENTRIES`],
    /// [`ENTRIES_PER_PRIMITIVE`]), or the lists would be too long to pay.
    pub(super) fn build(on: &[Vec<Extent>], reference: [f64; 4], always: Vec<u32>) -> Option<CellLists> {
        let primitives: u64 = on.iter().map(|l| l.len() as u64).sum();
        let max_entries = (primitives * ENTRIES_PER_PRIMITIVE).clamp(1 << 16, MAX_ENTRIES);
        let max_cells = u32::try_from(max_entries).unwrap_or(u32::MAX).min(MAX_CELLS);
        // Lists this long everywhere (many objects each covering much of the view) would
        // cost more than the hierarchy's walk: no buffer.
        let worth =
            |best: Option<(CellLists, f64)>| best.filter(|(_, mean)| *mean <= MAX_MEAN_LIST).map(|b| b.0);
        let mut density = 8.0;
        // The finest layout seen that fits, and its mean list length.
        let mut best: Option<(CellLists, f64)> = None;
        loop {
            let (windows, cells) = layout(on, reference, density);
            let (entries, per_window) = count_entries(on, &windows);
            if entries > max_entries || cells > max_cells {
                if best.is_some() || density < 1e-3 {
                    return worth(best);
                }
                density /= 4.0;
                continue;
            }
            let mean = mean_list(&windows, &per_window);
            if best.as_ref().is_some_and(|b| mean * 1.25 > b.1) {
                return worth(best); // smaller cells did not pay: keep the larger ones
            }
            // Lists too large for memory are not made: the coarser lists found so far are
            // kept, or there is no buffer and the rays walk the hierarchy instead.
            let cells_of = |n: usize| crate::memory::vec_filled(n, 0u32, crate::memory::Needed::Cells);
            let Ok(mut starts) = cells_of(cells as usize + 1) else { return worth(best) };
            each_entry(on, &windows, |c, _| starts[c as usize + 1] += 1);
            for c in 0..cells as usize {
                starts[c + 1] += starts[c];
            }
            let (Ok(mut fill), Ok(mut items)) = (cells_of(starts.len()), cells_of(entries as usize)) else {
                return worth(best);
            };
            fill.copy_from_slice(&starts);
            each_entry(on, &windows, |c, index| {
                items[fill[c as usize] as usize] = index;
                fill[c as usize] += 1;
            });
            best = Some((CellLists { windows, starts, items, always: always.clone() }, mean));
            // Long lists where many primitives overlap (a scene seen at a grazing angle):
            // smaller cells, while they pay.
            if mean <= TARGET_LIST || density >= 4096.0 {
                return worth(best);
            }
            density *= 4.0;
        }
    }

    /// The primitives every query tests.
    #[inline(always)]
    pub(super) fn always(&self) -> &[u32] {
        &self.always
    }

    /// The primitives listed where coordinates `(u, v)` of plane `plane` fall.
    #[inline(always)]
    pub(super) fn list(&self, plane: usize, u: f64, v: f64) -> &[u32] {
        let c = self.windows[plane].cell(u, v) as usize;
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }

    /// Its size, with `own` bytes of the buffer that holds it.
    pub(super) fn size(&self, own: usize) -> BufferSize {
        BufferSize {
            cells: self.starts.len() - 1,
            entries: self.items.len(),
            always: self.always.len(),
            bytes: own
                + (self.starts.len() + self.items.len() + self.always.len()) * 4
                + self.windows.len() * std::mem::size_of::<Window>(),
        }
    }
}

/// The windows and cells for about `density` cells per primitive, and the number of cells
/// in all.
fn layout(on: &[Vec<Extent>], reference: [f64; 4], density: f64) -> (Vec<Window>, u32) {
    let [r0, r1, s0, s1] = reference;
    let quarter = (r1 - r0) * (s1 - s0) / 4.0;
    let mut windows = Vec::with_capacity(on.len());
    let mut cells = 0u32;
    for list in on {
        let mut window = Window {
            u0: 0.0,
            v0: 0.0,
            su: 0.0,
            sv: 0.0,
            ru: 0,
            rv: 0,
            first: cells,
            rest: 0,
            outside: 0,
            reference,
        };
        // The part of `reference` the small extents cover.
        let (mut w, mut n) = ([f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY], 0usize);
        for (_, [u0, u1, v0, v1]) in list {
            let (u0, u1, v0, v1) = (u0.max(r0), u1.min(r1), v0.max(s0), v1.min(s1));
            if u0 <= u1 && v0 <= v1 && (u1 - u0) * (v1 - v0) < quarter {
                w = [w[0].min(u0), w[1].max(u1), w[2].min(v0), w[3].max(v1)];
                n += 1;
            }
        }
        if n > 0 {
            // Square cells, about `density · n` of them, at most `MAX_RESOLUTION` a side.
            let wu = (w[1] - w[0]).max((r1 - r0) * 1e-9);
            let wv = (w[3] - w[2]).max((s1 - s0) * 1e-9);
            let side = (wu * wv / (density * n as f64)).sqrt();
            let cap = f64::from(MAX_RESOLUTION);
            window.ru = (wu / side).ceil().clamp(1.0, cap) as u32;
            window.rv = (wv / side).ceil().clamp(1.0, cap) as u32;
            window.u0 = w[0];
            window.v0 = w[2];
            window.su = f64::from(window.ru) / wu;
            window.sv = f64::from(window.rv) / wv;
            cells += window.ru * window.rv;
        }
        window.rest = cells;
        window.outside = cells + 1;
        cells += 2;
        windows.push(window);
    }
    (windows, cells)
}

/// Which of a window's lists an extent enters: the outside one, the rest one, and a
/// rectangle of cells `[i0, i1] × [j0, j1]`.
struct Cover {
    outside: bool,
    rest: bool,
    cells: Option<[u32; 4]>,
}

impl Cover {
    /// The entries it makes.
    fn entries(&self) -> u64 {
        let rect = self.cells.map_or(0, |[i0, i1, j0, j1]| u64::from(i1 - i0 + 1) * u64::from(j1 - j0 + 1));
        u64::from(self.outside) + u64::from(self.rest) + rect
    }
}

/// The lists of `window` that the extent `[u0, u1] × [v0, v1]` enters.
fn cover(window: &Window, [u0, u1, v0, v1]: [f64; 4]) -> Cover {
    let (ru, rv) = (f64::from(window.ru), f64::from(window.rv));
    let [r0, r1, s0, s1] = window.reference;
    let outside = u0 < r0 || u1 > r1 || v0 < s0 || v1 > s1;
    // The part in `reference`, in cells (the query's arithmetic, so that a coordinate in
    // the extent falls in the cells found here).
    let (u0, u1, v0, v1) = (u0.max(r0), u1.min(r1), v0.max(s0), v1.min(s1));
    if u0 > u1 || v0 > v1 {
        return Cover { outside, rest: false, cells: None };
    }
    let x0 = (u0 - window.u0) * window.su;
    let x1 = (u1 - window.u0) * window.su;
    let y0 = (v0 - window.v0) * window.sv;
    let y1 = (v1 - window.v0) * window.sv;
    // Not `x1 >= ru` alone: a coordinate that rounds to `ru` is outside too.
    let rest = window.ru == 0 || !(x0 >= 0.0 && y0 >= 0.0 && x1 < ru && y1 < rv);
    if window.ru == 0 || !(x1 >= 0.0 && y1 >= 0.0 && x0 < ru && y0 < rv) {
        return Cover { outside, rest, cells: None };
    }
    let cell = |x: f64, r: u32| (x.max(0.0) as u32).min(r - 1);
    let cells = [cell(x0, window.ru), cell(x1, window.ru), cell(y0, window.rv), cell(y1, window.rv)];
    Cover { outside, rest, cells: Some(cells) }
}

/// The number of entries of the lists, and for each window how many are in its cells and
/// in its rest list: found from each extent's rectangle of cells, without visiting them.
fn count_entries(on: &[Vec<Extent>], windows: &[Window]) -> (u64, Vec<(u64, u64)>) {
    let mut all = 0;
    let mut per_window = Vec::with_capacity(windows.len());
    for (window, list) in windows.iter().zip(on) {
        let (mut cells, mut rest) = (0, 0);
        for &(_, extent) in list {
            let c = cover(window, extent);
            all += c.entries();
            cells += c.entries() - u64::from(c.outside) - u64::from(c.rest);
            rest += u64::from(c.rest);
        }
        per_window.push((cells, rest));
    }
    (all, per_window)
}

/// The mean length of the list a ray spread evenly over each window's reference rectangle
/// meets (a cell's, or the rest list where the window does not reach), averaged over the
/// windows.
fn mean_list(windows: &[Window], per_window: &[(u64, u64)]) -> f64 {
    let sum: f64 = windows
        .iter()
        .zip(per_window)
        .map(|(w, &(cells, rest))| {
            let [r0, r1, s0, s1] = w.reference;
            let whole = ((r1 - r0) * (s1 - s0)).max(f64::MIN_POSITIVE);
            let covered =
                if w.ru == 0 { 0.0 } else { (f64::from(w.ru) / w.su) * (f64::from(w.rv) / w.sv) }.min(whole);
            let in_cells = if w.ru == 0 { 0.0 } else { cells as f64 / f64::from(w.ru * w.rv) };
            (in_cells * covered + rest as f64 * (whole - covered)) / whole
        })
        .sum();
    sum / windows.len().max(1) as f64
}

/// Calls `f(cell, primitive)` for every entry of the lists, primitives in the order of
/// `on` within each cell.
fn each_entry(on: &[Vec<Extent>], windows: &[Window], mut f: impl FnMut(u32, u32)) {
    for (window, list) in windows.iter().zip(on) {
        for &(index, extent) in list {
            let c = cover(window, extent);
            if c.outside {
                f(window.outside, index);
            }
            if c.rest {
                f(window.rest, index);
            }
            if let Some([i0, i1, j0, j1]) = c.cells {
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        f(window.first + j * window.ru + i, index);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    #[test]
    fn every_point_of_an_extent_finds_its_primitive_listed() {
        let u = |i: u64, d: u32| SampleRng::new(i, 77).get(d);
        let reference = [-1.0, 1.0, -0.5, 0.5];
        let mut on = vec![Vec::new(), Vec::new()];
        for i in 0..600u64 {
            // Mostly small extents in a corner of the reference, some large, some reaching
            // beyond it, some wholly outside.
            let size = if i % 10 == 0 { 1.5 * u(i, 0) } else { 0.02 * u(i, 0) };
            let (cu, cv) = (u(i, 1) * 2.6 - 1.6, u(i, 2) * 1.4 - 0.9);
            let (u0, u1) = widen(cu - size, cu + size * u(i, 3));
            let (v0, v1) = widen(cv - size * u(i, 4), cv + size);
            on[(i % 2) as usize].push((i as u32, [u0, u1, v0, v1]));
        }
        let lists = CellLists::build(&on, reference, Vec::new()).expect("it fits");
        assert!(lists.size(0).cells > 100, "{} cells", lists.size(0).cells);
        let mut checked = 0;
        for (plane, extents) in on.iter().enumerate() {
            for (k, &(index, [u0, u1, v0, v1])) in extents.iter().enumerate() {
                let corners = [(u0, v0), (u1, v1), (u0, v1), (u1, v0)];
                let inside = (0..20).map(|j| {
                    let (a, b) = (u(k as u64 * 100 + j, 5), u(k as u64 * 100 + j, 6));
                    (u0 + (u1 - u0) * a, v0 + (v1 - v0) * b)
                });
                for (p, q) in corners.into_iter().chain(inside) {
                    assert!(lists.list(plane, p, q).contains(&index), "plane {plane}, {index} at ({p}, {q})");
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 600 * 24);
        // The cells are worth having: a point's list is far shorter than all 300 of a plane.
        let mean = (0..1000u64)
            .map(|i| lists.list(0, u(i, 8) * 2.0 - 1.0, u(i, 9) - 0.5).len())
            .sum::<usize>() as f64
            / 1000.0;
        assert!(mean < 30.0, "a point's list holds {mean} primitives on average");
    }

    #[test]
    fn a_window_stretched_past_the_reference_still_finds_what_reaches_beyond_it() {
        // One tiny extent right at the reference's right edge makes a window narrower than
        // its minimum width, which is then stretched past the edge; a second extent crosses
        // the edge. Coordinates just beyond the edge must still find the second.
        let reference = [-1.0, 1.0, -1.0, 1.0];
        let edge = 1.0 - 1e-12;
        let on = vec![vec![(0, [edge, edge + 1e-13, 0.0, 1e-13]), (1, [-0.5, 1.5, -1.0, 1.0])]];
        let lists = CellLists::build(&on, reference, Vec::new()).expect("it fits");
        assert!(lists.size(0).cells > 3, "the window has cells");
        for u in [1.0, 1.0 + 1e-12, 1.0 + 5e-10, 1.0 + 1.5e-9, 1.0 + 1.9e-9, 1.2] {
            assert!(lists.list(0, u, 0.0).contains(&1), "u = {u}");
        }
        assert!(lists.list(0, edge, 0.0).contains(&0));
    }

    #[test]
    fn the_entries_counted_without_visiting_are_the_entries_made() {
        let u = |i: u64, d: u32| SampleRng::new(i, 78).get(d);
        let reference = [-2.0, 2.0, -1.0, 1.0];
        let on: Vec<Vec<Extent>> = (0..3)
            .map(|p| {
                (0..400u64)
                    .map(|i| {
                        let size = if i % 7 == 0 { 3.0 * u(i, p) } else { 0.05 * u(i, p) };
                        let (cu, cv) = (u(i, 3 + p) * 5.0 - 2.5, u(i, 6 + p) * 2.6 - 1.3);
                        (i as u32, [cu - size, cu + size, cv - size * 0.5, cv + size])
                    })
                    .collect()
            })
            .collect();
        for density in [0.5, 8.0, 64.0] {
            let (windows, cells) = layout(&on, reference, density);
            let (all, per_window) = count_entries(&on, &windows);
            let (mut made, mut in_cells, mut in_rest) = (0u64, vec![0u64; 3], vec![0u64; 3]);
            each_entry(&on, &windows, |c, _| {
                made += 1;
                assert!(c < cells);
                for (p, w) in windows.iter().enumerate() {
                    if c == w.rest {
                        in_rest[p] += 1;
                    } else if c >= w.first && c < w.first + w.ru * w.rv {
                        in_cells[p] += 1;
                    }
                }
            });
            let made_per_window: Vec<_> = in_cells.into_iter().zip(in_rest).collect();
            assert_eq!((all, per_window.clone()), (made, made_per_window), "density {density}");
            assert!(per_window.iter().all(|&(c, r)| c > 300 && r > 0), "{per_window:?}");
        }
    }
}
