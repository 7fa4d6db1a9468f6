//! Seeded randomness: every random choice in the project comes from here.
//!
//! A run is a function of its instance, settings and seed. Every generator is a
//! Xoshiro256++ whose state is derived by SplitMix64 from the master seed and the coordinates
//! of what it serves (an instance's grid size, agent count and index; a restart's number), so
//! no result depends on time, thread order or the process.

use rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The project's random number generator.
pub type Rng = Xoshiro256PlusPlus;

/// One SplitMix64 step: a strong 64-bit mixer for deriving seeds.
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A generator for the stream named by `coords` under the master `seed`: the same arguments
/// always give the same sequence, and different coordinates give independent ones.
pub fn rng_for(seed: u64, coords: &[u64]) -> Rng {
    let mut h = splitmix64(seed);
    for &c in coords {
        h = splitmix64(h ^ splitmix64(c.wrapping_add(0x632B_E59B_D9B4_E019)));
    }
    Rng::seed_from_u64(h)
}

/// A uniform integer in `0..n` (`n > 0`), without modulo bias (Lemire's method).
#[inline]
pub fn below(rng: &mut Rng, n: u64) -> u64 {
    debug_assert!(n > 0);
    loop {
        let m = (rng.next_u64() as u128) * (n as u128);
        let lo = m as u64;
        if lo >= n.wrapping_neg() % n {
            return (m >> 64) as u64;
        }
    }
}

/// Fisher–Yates shuffle with the project's generator.
pub fn shuffle<T>(items: &mut [T], rng: &mut Rng) {
    for i in (1..items.len()).rev() {
        let j = below(rng, i as u64 + 1) as usize;
        items.swap(i, j);
    }
}

/// A uniform float in `[0, 1)` with 53 random bits.
#[inline]
pub fn unit_f64(rng: &mut Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// True with probability `p`.
#[inline]
pub fn chance(rng: &mut Rng, p: f64) -> bool {
    unit_f64(rng) < p
}

/// A pair of independent standard normal deviates (Box–Muller).
pub fn gaussian_pair(rng: &mut Rng) -> (f64, f64) {
    let u1 = 1.0 - unit_f64(rng); // (0, 1], so ln is finite
    let u2 = unit_f64(rng);
    let r = (-2.0 * u1.ln()).sqrt();
    let a = std::f64::consts::TAU * u2;
    (r * a.cos(), r * a.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4)
            .map({
                let mut r = rng_for(7, &[30, 5, 17]);
                move |_| r.next_u64()
            })
            .collect();
        let b: Vec<u64> = (0..4)
            .map({
                let mut r = rng_for(7, &[30, 5, 17]);
                move |_| r.next_u64()
            })
            .collect();
        let c = rng_for(7, &[30, 5, 18]).next_u64();
        assert_eq!(a, b);
        assert_ne!(a[0], c);
    }

    /// The streams are part of every seeded result: a dependency update that changed them
    /// would change every randomised solver's answers, so their first values are pinned.
    #[test]
    fn the_streams_are_the_same_in_every_build() {
        let mut r = rng_for(7, &[30, 5, 17]);
        let first: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(
            first,
            [
                14541001772875862865,
                542095465727296203,
                12020408765101786819
            ]
        );
        let mut r = rng_for(1, &[]);
        assert_eq!(below(&mut r, 1000), 438);
        assert_eq!(unit_f64(&mut r), 0.3083429344519919);
    }

    #[test]
    fn below_stays_in_range_and_covers_it() {
        let mut r = rng_for(1, &[]);
        let mut seen = [false; 7];
        for _ in 0..1000 {
            let v = below(&mut r, 7);
            seen[v as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}
