//! One sample source for every random dimension of a camera sample.
//!
//! A pixel's sample asks its [`SampleSource`] for numbers in the shape of pbrt-v4's
//! `Get1D` / `Get2D`: the position in the pixel (dimensions 0–1), the lens point (2–3), the
//! shutter time (4), then, in the order the tracer asks, a 2D number for each area-light
//! point and each glossy direction. The pixel's [`Sampler`] decides how each dimension's
//! `N` values are spread over the pixel's `N` samples:
//!
//! - `random`: independent uniform numbers;
//! - `regular`: the centres of `N` strata;
//! - `stratified`: one jittered value in each of `N` strata (a √N × √N grid for a 2D
//!   number), the strata of each dimension shuffled independently ("padded"), so that the
//!   lens point of the sample in the top-left cell is not always in the lens's top-left;
//! - `sobol`: Owen-scrambled Sobol points, a (0, 2)-net in every pair of dimensions when
//!   `N` is a power of two, each pair shuffled and scrambled independently; the shuffle
//!   keeps every power-of-two prefix of the samples a net too.
//!
//! Every value is a pure function of (pixel, sample, dimension), so images and ray trees
//! do not depend on the thread count, and a pixel can be traced alone.

use super::sobol::{owen_scramble, permutation_element, sobol0, sobol1, to_unit};
use super::{FIRST_FREE_DIMENSION, SampleRng, Sampler, cell_point, mix64};

/// The random numbers of one camera sample of one pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleSource {
    sampler: Sampler,
    pixel: u64,
    index: u32,
    count: u32,
    rng: SampleRng,
    /// The next dimension [`SampleSource::get_1d`] / [`SampleSource::get_2d`] hand out.
    next: u32,
}

impl SampleSource {
    /// The numbers of sample `index` of `count` of the pixel with linear index `pixel`.
    #[must_use]
    pub fn new(sampler: Sampler, pixel: u64, index: u32, count: u32) -> SampleSource {
        let count = count.max(1);
        SampleSource {
            sampler,
            pixel,
            index: index.min(count - 1),
            count,
            rng: SampleRng::new(pixel, index),
            next: FIRST_FREE_DIMENSION,
        }
    }

    /// The sampler the numbers come from.
    #[must_use]
    pub fn sampler(&self) -> Sampler {
        self.sampler
    }

    /// Position inside the pixel, in `[0, 1)²` (dimensions 0–1). The strata of the pixel
    /// are taken in sample order (row by row), not shuffled: `regular` is the grid of cell
    /// centres, exactly, and one sample is the pixel centre.
    #[must_use]
    pub fn pixel_position(&self) -> [f64; 2] {
        match self.sampler {
            Sampler::Regular => cell_point(self.index, self.count, 0.5, 0.5),
            Sampler::Random => [self.rng.get(0), self.rng.get(1)],
            Sampler::Stratified => cell_point(self.index, self.count, self.rng.get(0), self.rng.get(1)),
            Sampler::Sobol => self.sobol_2d(0),
        }
    }

    /// The lens sample, in `[0, 1)²` (dimensions 2–3).
    #[must_use]
    pub fn lens(&self) -> [f64; 2] {
        self.at_2d(2)
    }

    /// The shutter sample, in `[0, 1)` (dimension 4).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.at_1d(4)
    }

    /// The next 1D number.
    pub fn get_1d(&mut self) -> f64 {
        let d = self.next;
        self.next += 1;
        self.at_1d(d)
    }

    /// The next 2D number (two dimensions, stratified together).
    pub fn get_2d(&mut self) -> [f64; 2] {
        let d = self.next;
        self.next += 2;
        self.at_2d(d)
    }

    /// Reserves the next 2D dimension for a number drawn several times per sample (the
    /// shadow rays to one area light from one hit, the glossy rays from one hit): read it
    /// with [`SampleSource::split_2d`].
    pub fn reserve_2d(&mut self) -> u32 {
        let d = self.next;
        self.next += 2;
        d
    }

    /// Draw `k` of `m` of the reserved 2D dimension `d`: the strata of that dimension are
    /// split over all `count × m` draws of the pixel, as if it had `m` times the samples,
    /// so the `m` shadow rays of one camera sample go to different parts of the light (even
    /// with one `regular` sample: then they are the centres of an m-cell grid). With
    /// `m = 1` this is exactly the plain 2D number of that dimension.
    #[must_use]
    pub fn split_2d(&self, d: u32, k: u32, m: u32) -> [f64; 2] {
        if m <= 1 {
            return self.at_2d(d);
        }
        let index = self.index.saturating_mul(m).saturating_add(k);
        let count = self.count.saturating_mul(m);
        let split = SampleSource { index, count, rng: SampleRng::new(self.pixel, index), ..*self };
        split.at_2d(d)
    }

    /// A 32-bit seed for dimension `d` of this pixel (the same for all its samples).
    fn seed(&self, d: u32, salt: u64) -> u32 {
        (mix64(self.pixel.wrapping_mul(0xa076_1d64_78bd_642f) ^ mix64(u64::from(d) << 8 | salt)) >> 32) as u32
    }

    /// Which of the `count` strata this sample takes in dimension `d`. For `sobol`, which
    /// Sobol point: the index shuffled by a nested (Owen) scramble of its bits, which maps
    /// the first 2^m indices onto an aligned block of 2^m Sobol points, itself a (0, m, 2)-net
    /// (Burley 2020). So every power-of-two prefix of a pixel's samples is a net in each
    /// pair of dimensions, which is what lets adaptive sampling stop after 8, 16, 32, …
    /// samples without losing the sequence's quality.
    fn stratum(&self, d: u32) -> u32 {
        match self.sampler {
            Sampler::Sobol => owen_scramble(self.index, self.seed(d, 1)),
            _ => permutation_element(self.index, self.count, self.seed(d, 1)),
        }
    }

    /// The 1D value of dimension `d`.
    fn at_1d(&self, d: u32) -> f64 {
        let n = f64::from(self.count);
        match self.sampler {
            Sampler::Random => self.rng.get(d),
            Sampler::Regular => (f64::from(self.stratum(d)) + 0.5) / n,
            Sampler::Stratified => (f64::from(self.stratum(d)) + self.rng.get(d)) / n,
            Sampler::Sobol => to_unit(owen_scramble(sobol0(self.stratum(d)), self.seed(d, 2))),
        }
    }

    /// The 2D value of dimensions `d` and `d + 1`.
    fn at_2d(&self, d: u32) -> [f64; 2] {
        match self.sampler {
            Sampler::Random => [self.rng.get(d), self.rng.get(d + 1)],
            Sampler::Regular | Sampler::Stratified => {
                let (jx, jy) = if self.sampler == Sampler::Regular {
                    (0.5, 0.5)
                } else {
                    (self.rng.get(d), self.rng.get(d + 1))
                };
                cell_point(self.stratum(d), self.count, jx, jy)
            }
            Sampler::Sobol => self.sobol_2d(d),
        }
    }

    /// The Owen-scrambled Sobol point of this sample for dimensions `d`, `d + 1`.
    fn sobol_2d(&self, d: u32) -> [f64; 2] {
        let i = self.stratum(d);
        [
            to_unit(owen_scramble(sobol0(i), self.seed(d, 2))),
            to_unit(owen_scramble(sobol1(i), self.seed(d, 3))),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(
        sampler: Sampler,
        pixel: u64,
        count: u32,
        f: impl Fn(&mut SampleSource) -> [f64; 2],
    ) -> Vec<[f64; 2]> {
        (0..count).map(|i| f(&mut SampleSource::new(sampler, pixel, i, count))).collect()
    }

    /// How many of the `cols × rows` cells hold exactly one point.
    fn cells_hit_once(points: &[[f64; 2]], cols: u32, rows: u32) -> usize {
        let mut cells = vec![0; (cols * rows) as usize];
        for p in points {
            cells[(p[1] * f64::from(rows)) as usize * cols as usize + (p[0] * f64::from(cols)) as usize] += 1;
        }
        cells.iter().filter(|&&c| c == 1).count()
    }

    #[test]
    fn stratified_strata_hold_one_sample_in_every_dimension() {
        for pixel in [0u64, 17, 123_456] {
            // Pixel position, lens and the first two free 2D dimensions.
            let pos = all(Sampler::Stratified, pixel, 16, |s| s.pixel_position());
            let lens = all(Sampler::Stratified, pixel, 16, |s| s.lens());
            let light = all(Sampler::Stratified, pixel, 16, |s| s.get_2d());
            let glossy = all(Sampler::Stratified, pixel, 16, |s| {
                s.get_2d();
                s.get_2d()
            });
            for set in [&pos, &lens, &light, &glossy] {
                assert_eq!(cells_hit_once(set, 4, 4), 16, "{set:?}");
            }
            let times: Vec<[f64; 2]> = all(Sampler::Stratified, pixel, 16, |s| [s.time(), 0.5]);
            assert_eq!(cells_hit_once(&times, 16, 1), 16);
            let ones: Vec<[f64; 2]> = all(Sampler::Stratified, pixel, 16, |s| [s.get_1d(), 0.5]);
            assert_eq!(cells_hit_once(&ones, 16, 1), 16);
        }
    }

    /// Of 50 pixels, how many put sample 0 (of 16) in the same 4 × 4 cell of the pixel and
    /// of the lens.
    fn same_cell_twice(sampler: Sampler) -> usize {
        let cell = |p: [f64; 2]| ((p[0] * 4.0) as u32, (p[1] * 4.0) as u32);
        (0..50u64)
            .filter(|&p| {
                let s = SampleSource::new(sampler, p, 0, 16);
                cell(s.pixel_position()) == cell(s.lens())
            })
            .count()
    }

    #[test]
    fn dimensions_are_shuffled_independently() {
        // The sample in the first cell of the pixel is not always in the first cell of the lens.
        let same = same_cell_twice(Sampler::Stratified);
        assert!(same < 10, "{same} of 50 pixels put sample 0 in the same cell twice");
    }

    #[test]
    fn sobol_points_form_a_net_in_each_pair_of_dimensions() {
        for pixel in [3u64, 99] {
            for f in [
                (|s: &mut SampleSource| s.pixel_position()) as fn(&mut SampleSource) -> [f64; 2],
                |s| s.lens(),
                |s| s.get_2d(),
            ] {
                let pts = all(Sampler::Sobol, pixel, 16, f);
                // A (0, 4, 2)-net: one point in each cell of 16×1, 8×2, 4×4, 2×8 and 1×16.
                for (c, r) in [(16, 1), (8, 2), (4, 4), (2, 8), (1, 16)] {
                    assert_eq!(cells_hit_once(&pts, c, r), 16, "{c}x{r}: {pts:?}");
                }
            }
        }
    }

    #[test]
    fn split_draws_spread_over_the_light_even_for_one_sample() {
        // One regular sample, four shadow rays: the centres of a 2 × 2 grid, all different.
        let mut s = SampleSource::new(Sampler::Regular, 7, 0, 1);
        let d = s.reserve_2d();
        let mut points: Vec<[f64; 2]> = (0..4).map(|k| s.split_2d(d, k, 4)).collect();
        points.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(points, [[0.25, 0.25], [0.25, 0.75], [0.75, 0.25], [0.75, 0.75]]);
        // Stratified: 4 samples × 4 draws fill the 16 cells of the light once each.
        let all: Vec<[f64; 2]> = (0..4u32)
            .flat_map(|i| {
                let mut s = SampleSource::new(Sampler::Stratified, 7, i, 4);
                let d = s.reserve_2d();
                (0..4).map(move |k| s.split_2d(d, k, 4))
            })
            .collect();
        assert_eq!(cells_hit_once(&all, 4, 4), 16, "{all:?}");
        // One draw is the plain number of the dimension, for every sampler.
        for sampler in Sampler::ALL {
            let mut a = SampleSource::new(sampler, 11, 2, 8);
            let mut b = a;
            let d = a.reserve_2d();
            assert_eq!(a.split_2d(d, 0, 1), b.get_2d(), "{sampler:?}");
        }
    }

    #[test]
    fn every_power_of_two_prefix_of_a_sobol_pixel_is_a_net() {
        // What adaptive sampling relies on: a pixel of 256 samples that stops after 16 or 64
        // has still spread them as a net, in every pair of dimensions.
        for pixel in [3u64, 99, 40_000] {
            for f in [
                (|s: &mut SampleSource| s.pixel_position()) as fn(&mut SampleSource) -> [f64; 2],
                |s| s.lens(),
                |s| s.get_2d(),
            ] {
                let pts = all(Sampler::Sobol, pixel, 256, f);
                for m in [2u32, 4, 6] {
                    let n = 1usize << m;
                    for a in 0..=m {
                        let (c, r) = (1 << a, 1 << (m - a));
                        assert_eq!(cells_hit_once(&pts[..n], c, r), n, "prefix {n}, {c}x{r}");
                    }
                }
            }
        }
        // Padding still holds: the same sample is not in the same cell of two dimensions.
        let same = same_cell_twice(Sampler::Sobol);
        assert!(same < 10, "{same} of 50 pixels put sample 0 in the same cell twice");
    }

    #[test]
    fn random_numbers_are_the_hash_of_pixel_sample_and_dimension() {
        let mut s = SampleSource::new(Sampler::Random, 42, 3, 8);
        let rng = SampleRng::new(42, 3);
        assert_eq!(s.pixel_position(), [rng.get(0), rng.get(1)]);
        assert_eq!(s.lens(), [rng.get(2), rng.get(3)]);
        assert_eq!(s.time(), rng.get(4));
        assert_eq!(s.get_2d(), [rng.get(5), rng.get(6)]);
        assert_eq!(s.get_1d(), rng.get(7));
    }

    #[test]
    fn one_regular_sample_is_the_centre_of_everything() {
        let s = SampleSource::new(Sampler::Regular, 5, 0, 1);
        assert_eq!(s.pixel_position(), [0.5, 0.5]);
        assert_eq!(s.lens(), [0.5, 0.5]);
        assert_eq!(s.time(), 0.5);
    }

    #[test]
    fn every_value_is_in_the_unit_interval_and_repeatable() {
        for sampler in [Sampler::Regular, Sampler::Random, Sampler::Stratified, Sampler::Sobol] {
            for count in [1u32, 3, 16, 64] {
                for i in 0..count {
                    let mut a = SampleSource::new(sampler, 77, i, count);
                    let mut b = SampleSource::new(sampler, 77, i, count);
                    for _ in 0..6 {
                        let (x, y) = (a.get_2d(), b.get_2d());
                        assert_eq!(x, y);
                        assert!(x.iter().all(|v| (0.0..1.0).contains(v)), "{sampler:?} {x:?}");
                    }
                }
            }
        }
    }
}
