//! The pieces of an Owen-scrambled Sobol sampler, after pbrt-v4's `PaddedSobolSampler`:
//! the first two dimensions of the Sobol sequence (a (0, 2)-sequence), hash-based Owen
//! scrambling, and a hash-seeded permutation of the sample indices.
//!
//! Only the first two Sobol dimensions are used: every pair of dimensions a pixel asks for
//! gets its own scramble and its own shuffle of the sample indices ("padding"), so no table
//! of direction numbers is needed and every value stays a pure function of
//! (pixel, sample, dimension).

/// Sample `index` of the first Sobol dimension (the van der Corput sequence in base 2),
/// as 32 bits of a fraction.
#[inline]
#[must_use]
pub fn sobol0(index: u32) -> u32 {
    index.reverse_bits()
}

/// Sample `index` of the second Sobol dimension, whose direction numbers are
/// `v₀ = 2³¹, vᵢ = vᵢ₋₁ ⊕ (vᵢ₋₁ >> 1)` (the primitive polynomial `x + 1`).
#[inline]
#[must_use]
pub fn sobol1(mut index: u32) -> u32 {
    let mut v = 1u32 << 31;
    let mut r = 0;
    while index != 0 {
        if index & 1 != 0 {
            r ^= v;
        }
        index >>= 1;
        v ^= v >> 1;
    }
    r
}

/// Owen scrambling of a 32-bit fraction by a hash that only lets each bit depend on the
/// bits above it (Laine and Karras's construction, with pbrt-v4's constants): every
/// elementary interval is shuffled, so a (0, 2)-net stays a net.
#[inline]
#[must_use]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    let mut v = v.reverse_bits();
    v ^= v.wrapping_mul(0x3d20_adea);
    v = v.wrapping_add(seed);
    v = v.wrapping_mul((seed >> 16) | 1);
    v ^= v.wrapping_mul(0x0552_6c56);
    v ^= v.wrapping_mul(0x53a2_2864);
    v.reverse_bits()
}

/// Element `i` of a random permutation of `0..n` chosen by `seed` (Kensler's hash-based
/// permutation, cycle-walking to stay below `n`).
#[must_use]
pub fn permutation_element(mut i: u32, n: u32, seed: u32) -> u32 {
    if n <= 1 {
        return 0;
    }
    let l = n - 1;
    let mut w = l;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= seed;
        i = i.wrapping_mul(0xe170_893d);
        i ^= seed >> 16;
        i ^= (i & w) >> 4;
        i ^= seed >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= seed >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | seed >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i <= l {
            break;
        }
    }
    // In 64 bits: `i + seed` wrapping at 2³² before the `% n` would map two indices to one
    // stratum for the `n − 1` seeds nearest 2³² (Kensler's and pbrt-v4's code do so).
    shifted(i, seed, n)
}

/// `(i + seed) mod n`, in 64 bits; for a power of two `n` by a mask, the same remainder
/// without a 64-bit division (tens of cycles, on every sample of every pixel).
#[inline]
fn shifted(i: u32, seed: u32, n: u32) -> u32 {
    let sum = u64::from(i) + u64::from(seed);
    if n.is_power_of_two() {
        return (sum & u64::from(n - 1)) as u32;
    }
    (sum % u64::from(n)) as u32
}

/// A 32-bit fraction as an `f64` in `[0, 1)` (exactly).
#[inline]
#[must_use]
pub fn to_unit(v: u32) -> f64 {
    f64::from(v) * (1.0 / 4_294_967_296.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_permutation_is_one_for_every_count_and_seed_even_next_to_2_to_the_32() {
        // The seeds nearest 2³² are the ones where `i + seed` wraps: with the wrap taken
        // before `% n`, two indices met in one stratum.
        let seeds = [0, 1, 0x9e37_79b9, u32::MAX / 2, u32::MAX - 300, u32::MAX - 2, u32::MAX - 1, u32::MAX];
        for n in 1..=300 {
            for seed in seeds {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permutation_element(i, n, seed) as usize;
                    assert!(p < n as usize && !seen[p], "{n} strata, seed {seed:#x}: {p} twice");
                    seen[p] = true;
                }
            }
        }
    }

    /// Whether the points form a (0, m, 2)-net in base 2: every elementary interval of area
    /// 1/n (2^a × 2^b cells with a + b = m) holds exactly one point.
    fn is_net(points: &[(u32, u32)]) -> bool {
        let n = points.len();
        let m = n.trailing_zeros();
        (0..=m).all(|a| {
            let b = m - a;
            let mut seen = vec![false; n];
            points.iter().all(|&(x, y)| {
                let cx = if a == 0 { 0 } else { (x >> (32 - a)) as usize };
                let cy = if b == 0 { 0 } else { (y >> (32 - b)) as usize };
                let cell = (cx << b) | cy;
                !std::mem::replace(&mut seen[cell], true)
            })
        })
    }

    #[test]
    fn the_first_sobol_points_are_the_known_ones() {
        // The (0, 2)-sequence: 0, 1/2, 1/4, 3/4, ... and 0, 1/2, 3/4, 1/4, ...
        let x: Vec<f64> = (0..4).map(|i| to_unit(sobol0(i))).collect();
        let y: Vec<f64> = (0..4).map(|i| to_unit(sobol1(i))).collect();
        assert_eq!(x, [0.0, 0.5, 0.25, 0.75]);
        assert_eq!(y, [0.0, 0.5, 0.75, 0.25]);
    }

    #[test]
    fn every_power_of_two_prefix_is_a_net_before_and_after_scrambling() {
        for m in 1..=8 {
            let n = 1u32 << m;
            let plain: Vec<(u32, u32)> = (0..n).map(|i| (sobol0(i), sobol1(i))).collect();
            assert!(is_net(&plain), "{n} points");
            for seed in [1u32, 0x9e37_79b9, 0xdead_beef] {
                let s: Vec<(u32, u32)> = plain
                    .iter()
                    .map(|&(x, y)| (owen_scramble(x, seed), owen_scramble(y, seed ^ 0x5555_5555)))
                    .collect();
                assert!(is_net(&s), "{n} points, seed {seed:#x}");
                assert_ne!(s, plain, "scrambling moves the points");
            }
        }
    }

    #[test]
    fn a_scrambled_point_set_is_uniform_on_average() {
        let mut mean = 0.0;
        for seed in 0..2000u32 {
            mean += to_unit(owen_scramble(sobol0(0), seed.wrapping_mul(0x9e37_79b9)));
        }
        mean /= 2000.0;
        assert!((mean - 0.5).abs() < 0.03, "{mean}");
    }

    #[test]
    fn permutations_are_permutations() {
        for n in [1u32, 2, 3, 7, 16, 100] {
            for seed in [0u32, 1, 0xabcd_1234] {
                let mut p: Vec<u32> = (0..n).map(|i| permutation_element(i, n, seed)).collect();
                p.sort_unstable();
                assert_eq!(p, (0..n).collect::<Vec<_>>(), "n {n} seed {seed}");
            }
        }
        let a: Vec<u32> = (0..16).map(|i| permutation_element(i, 16, 1)).collect();
        let b: Vec<u32> = (0..16).map(|i| permutation_element(i, 16, 2)).collect();
        assert_ne!(a, b, "the seed chooses the permutation");
    }

    #[test]
    fn a_power_of_two_count_takes_the_remainder_by_mask_as_the_division_gives_it() {
        // Seeds near 2³² included, where `i + seed` passes 32 bits.
        let mut seen = 0;
        for n in (0..=20).map(|k| 1u32 << k).chain([3, 5, 12, 100]) {
            for seed in [0u32, 1, 0x9e37_79b9, u32::MAX - 3, u32::MAX] {
                for i in (0..n).step_by((n as usize / 64).max(1)).chain([n - 1]) {
                    let division = ((u64::from(i) + u64::from(seed)) % u64::from(n)) as u32;
                    assert_eq!(shifted(i, seed, n), division, "n {n}, seed {seed}, i {i}");
                    seen += 1;
                }
            }
        }
        assert!(seen > 5000, "{seen}");
    }
}
