//! Deterministic random numbers and the pixel samplers.
//!
//! Every random number is a pure function of (pixel, sample, dimension): a hash, not a
//! stream, so images and ray trees are the same for any thread count and tile order, and a
//! pixel can be re-traced alone. Dimensions 0–1 place the sample in the pixel, 2–3 on the
//! lens, 4 in the shutter interval; later ones are handed out in the order the tracer asks
//! for them (area-light points, glossy directions), which is itself deterministic. All of
//! them come from one [`SampleSource`] per camera sample, shaped by the scene's
//! [`Sampler`].

pub mod adaptive;
pub mod sobol;
mod source;

pub use adaptive::{Adaptive, SampleStop};
pub use source::SampleSource;

use serde::{Deserialize, Serialize};

/// Where and when one camera sample of a pixel looks from: what the ray tree of a sample
/// records as its sample values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CameraSample {
    /// Index of the sample in its pixel.
    pub index: u32,
    /// Position inside the pixel, in `[0, 1)²` from its top-left corner.
    pub position: [f64; 2],
    /// Point on the lens, in the unit disk (`None` for a pinhole camera).
    pub lens: Option<[f64; 2]>,
    /// Time in the shutter interval (`None` for an instantaneous shutter).
    pub time: Option<f64>,
}

/// How the samples of a pixel are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sampler {
    /// A regular √N × √N grid: the same as rendering larger and scaling down.
    Regular,
    /// Uniformly random positions.
    Random,
    /// Jittered: one random position in each cell of the grid.
    Stratified,
    /// Owen-scrambled Sobol points: a low-discrepancy (0, 2)-net in every pair of
    /// dimensions for power-of-two sample counts (see [`sobol`]).
    Sobol,
}

impl Sampler {
    /// The name used in scene files and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Sampler::Regular => "regular",
            Sampler::Random => "random",
            Sampler::Stratified => "stratified",
            Sampler::Sobol => "sobol",
        }
    }

    /// Every sampler, in the order the documentation lists them.
    pub const ALL: [Sampler; 4] = [Sampler::Regular, Sampler::Random, Sampler::Stratified, Sampler::Sobol];

    /// The sampler called `name` in scene files and on the command line.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Sampler> {
        Sampler::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The grid for `count` samples: the most nearly square `cols × rows` with exactly `count`
/// cells (32 is 8 × 4), or, when only a thin strip would do (a prime count), the square
/// grid `⌈√count⌉` wide with its last row short. [`cell_point`] then makes the rows of
/// such a grid unequal in height, so that every cell still has area `1/count`.
#[must_use]
pub fn grid(count: u32) -> (u32, u32) {
    let count = count.max(1);
    let root = f64::from(count).sqrt();
    let rows = (1..=root as u32).rev().find(|r| count.is_multiple_of(*r)).unwrap_or(1);
    let cols = count / rows;
    if f64::from(cols) <= 2.0 * root || count <= 3 {
        (cols, rows)
    } else {
        let cols = root.ceil() as u32;
        (cols, count.div_ceil(cols))
    }
}

/// The point at `(jx, jy) ∈ [0, 1)²` inside cell `cell` of the `count` strata of the unit
/// square: `cols × rows` equal cells of [`grid`], or, when `count` does not fill that grid,
/// full rows of `cols` cells and a last row of the remaining `k`, each row as tall as its
/// share of the cells (`cols / count`, `k / count`), so that every cell has area
/// `1 / count` and together they cover the square. (Leaving the unused cells of the last
/// row empty would never sample that corner: a biased estimate that does not converge.)
#[must_use]
pub fn cell_point(cell: u32, count: u32, jx: f64, jy: f64) -> [f64; 2] {
    let count = count.max(1);
    if count.is_power_of_two() {
        // `grid` of 2^k is 2^⌈k/2⌉ × 2^⌊k/2⌋, and dividing by a power of two is multiplying
        // by its reciprocal, the same bits: no square root, no divisor search and no
        // division on the path of every camera ray.
        let k = count.trailing_zeros();
        let (col_bits, row_bits) = (k - k / 2, k / 2);
        let (cx, cy) = (cell & ((1 << col_bits) - 1), cell >> col_bits);
        let scale = |bits: u32| f64::from_bits((1023 - u64::from(bits)) << 52);
        return [(f64::from(cx) + jx) * scale(col_bits), (f64::from(cy) + jy) * scale(row_bits)];
    }
    cell_point_in_grid(cell, count, jx, jy)
}

/// [`cell_point`] by way of [`grid`], for any count.
fn cell_point_in_grid(cell: u32, count: u32, jx: f64, jy: f64) -> [f64; 2] {
    let (cols, rows) = grid(count);
    let (cx, cy) = (cell % cols, cell / cols);
    if cols * rows == count {
        return [(f64::from(cx) + jx) / f64::from(cols), (f64::from(cy) + jy) / f64::from(rows)];
    }
    let n = f64::from(count);
    if cy + 1 < rows {
        [(f64::from(cx) + jx) / f64::from(cols), (f64::from(cy * cols) + jy * f64::from(cols)) / n]
    } else {
        let last = count - cols * (rows - 1);
        let k = f64::from(last);
        [(f64::from(cx) + jx) / k, (f64::from(cy * cols) + jy * k) / n]
    }
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash.
#[inline]
#[must_use]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The random numbers of one sample of one pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleRng {
    key: u64,
}

/// The first dimension handed out by [`DimensionCounter`] (0–4 are fixed, see the module docs).
pub const FIRST_FREE_DIMENSION: u32 = 5;

impl SampleRng {
    /// The numbers of sample `sample` of the pixel with linear index `pixel`.
    #[must_use]
    pub fn new(pixel: u64, sample: u32) -> SampleRng {
        SampleRng {
            key: mix64(
                pixel.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ mix64(u64::from(sample) + 0x632b_e59b_d9b4_e019),
            ),
        }
    }

    /// The number for `dimension`, uniform in `[0, 1)`.
    #[inline]
    #[must_use]
    pub fn get(&self, dimension: u32) -> f64 {
        let bits = mix64(self.key ^ mix64(u64::from(dimension).wrapping_add(0xd1b5_4a32_d192_ed03)));
        (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// A point on the unit disk from two uniform numbers (Shirley's concentric map, which keeps
/// strata intact).
#[must_use]
pub fn concentric_disk(u: [f64; 2]) -> [f64; 2] {
    let (a, b) = (2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0);
    if a == 0.0 && b == 0.0 {
        return [0.0, 0.0];
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, std::f64::consts::FRAC_PI_4 * (b / a))
    } else {
        (b, std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4 * (a / b))
    };
    [r * phi.cos(), r * phi.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_power_of_two_shortcut_gives_the_grids_points_bit_for_bit() {
        let rng = SampleRng::new(3, 9);
        for k in 0..=20 {
            let count = 1u32 << k;
            for cell in (0..count).step_by((count as usize / 64).max(1)).chain([count - 1]) {
                for d in 0..4 {
                    let (jx, jy) = (rng.get(2 * d + cell % 7), rng.get(2 * d + 1));
                    for (jx, jy) in [(jx, jy), (0.0, 0.0), (0.5, 0.5), (1.0 - f64::EPSILON / 2.0, 1e-300)] {
                        let fast = cell_point(cell, count, jx, jy);
                        let slow = cell_point_in_grid(cell, count, jx, jy);
                        assert_eq!(
                            fast.map(f64::to_bits),
                            slow.map(f64::to_bits),
                            "count {count}, cell {cell}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn numbers_are_uniform_and_depend_on_every_key_part() {
        let r = SampleRng::new(12345, 3);
        let mean: f64 = (0..10_000).map(|d| r.get(d)).sum::<f64>() / 10_000.0;
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
        assert_ne!(r.get(7), SampleRng::new(12346, 3).get(7));
        assert_ne!(r.get(7), SampleRng::new(12345, 4).get(7));
        assert_ne!(r.get(7), r.get(8));
        assert_eq!(r.get(7), SampleRng::new(12345, 3).get(7), "a pure function");
        assert!((0..1000).all(|d| (0.0..1.0).contains(&r.get(d))));
    }

    #[test]
    fn stratified_samples_fill_every_cell_once() {
        let (cols, rows) = grid(16);
        assert_eq!((cols, rows), (4, 4));
        let mut cells = vec![0; 16];
        for i in 0..16 {
            let p = SampleSource::new(Sampler::Stratified, 7, i, 16).pixel_position();
            cells[(p[1] * 4.0) as usize * 4 + (p[0] * 4.0) as usize] += 1;
        }
        assert!(cells.iter().all(|&c| c == 1), "{cells:?}");
    }

    /// The rectangle of cell `c` of `n`: its lower and upper corners.
    fn cell(c: u32, n: u32) -> ([f64; 2], [f64; 2]) {
        (cell_point(c, n, 0.0, 0.0), cell_point(c, n, 1.0, 1.0))
    }

    #[test]
    fn the_strata_of_any_count_tile_the_square_in_equal_areas() {
        for n in 1..=70 {
            let cells: Vec<_> = (0..n).map(|c| cell(c, n)).collect();
            for (c, (lo, hi)) in cells.iter().enumerate() {
                let area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
                assert!((area - 1.0 / f64::from(n)).abs() < 1e-12, "{n} strata: cell {c} has area {area}");
                assert!(lo[0] >= 0.0 && lo[1] >= 0.0 && hi[0] <= 1.0 + 1e-12 && hi[1] <= 1.0 + 1e-12);
            }
            // Equal areas adding up to 1 tile the square if no two overlap.
            for (a, (lo_a, hi_a)) in cells.iter().enumerate() {
                for (lo_b, hi_b) in &cells[a + 1..] {
                    let overlap = (hi_a[0].min(hi_b[0]) - lo_a[0].max(lo_b[0])).max(0.0)
                        * (hi_a[1].min(hi_b[1]) - lo_a[1].max(lo_b[1])).max(0.0);
                    assert!(overlap < 1e-12, "{n} strata overlap");
                }
            }
        }
    }

    #[test]
    fn regular_and_stratified_samples_of_any_count_are_centred_on_the_pixel() {
        // Equal-area cells have their centres' mean at the centre of the square: with a
        // corner left unsampled (5 samples in 5 of 6 cells), it was at (0.43, 0.45).
        for n in 1..=64 {
            for sampler in [Sampler::Regular, Sampler::Stratified] {
                let pixels: u32 = if sampler == Sampler::Regular { 2 } else { 200 };
                let mut mean = [0.0; 2];
                for pixel in 0..u64::from(pixels) {
                    for i in 0..n {
                        let s = SampleSource::new(sampler, pixel, i, n);
                        for p in [s.pixel_position(), s.lens()] {
                            mean[0] += p[0];
                            mean[1] += p[1];
                        }
                    }
                }
                let draws = f64::from(2 * pixels * n);
                // Stratified: four standard errors of a mean of uniform numbers (it is less,
                // stratified); the five-sample layout above was off by 0.067.
                let tolerance = if sampler == Sampler::Regular {
                    1e-12
                } else {
                    4.0 * (1.0f64 / 12.0).sqrt() / draws.sqrt()
                };
                for m in mean {
                    assert!(
                        (m / draws - 0.5).abs() < tolerance,
                        "{sampler:?}, {n} samples: mean {}",
                        m / draws
                    );
                }
            }
        }
    }

    #[test]
    fn grids_are_as_square_as_the_count_allows() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(16), (4, 4));
        assert_eq!(grid(32), (8, 4));
        assert_eq!(grid(12), (4, 3));
        assert_eq!(grid(2), (2, 1));
        assert_eq!(grid(13), (4, 4), "a prime count falls back to a square grid");
    }

    #[test]
    fn one_regular_sample_is_the_pixel_centre() {
        assert_eq!(SampleSource::new(Sampler::Regular, 1, 0, 1).pixel_position(), [0.5, 0.5]);
    }

    #[test]
    fn the_concentric_map_stays_in_the_disk() {
        for i in 0..100 {
            let p = concentric_disk([f64::from(i % 10) / 9.0, f64::from(i / 10) / 9.0]);
            assert!(p[0].hypot(p[1]) <= 1.0 + 1e-12);
        }
    }
}
