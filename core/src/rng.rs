//! The one pseudo-random generator of the engine: xoshiro256++ seeded by splitmix64.
//!
//! Both algorithms are fixed integer recipes (Blackman and Vigna), so a seed gives
//! the same stream on x86_64 and wasm32. Every draw from a distribution is built
//! from [`Rng::next_f64`] with `vmath` and `libm`, never from a platform generator.

/// xoshiro256++ state. Cheap to clone; `Clone` gives an identical, independent copy.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    s: [u64; 4],
}

/// One step of splitmix64: the recommended way to expand a 64-bit seed.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator whose whole stream is fixed by `seed`.
    pub fn seed_from_u64(seed: u64) -> Rng {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Rng { s }
    }

    /// A new generator for a sub-task, seeded from this one's next output, so
    /// that adding draws inside one sub-task does not shift the others' streams.
    pub fn fork(&mut self) -> Rng {
        Rng::seed_from_u64(self.next_u64())
    }

    /// The next 64 random bits (xoshiro256++).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Uniform index in `0..n` (Lemire's multiply-shift with rejection, unbiased).
    /// Returns 0 when `n == 0`.
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            return 0;
        }
        let n = n as u64;
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as usize;
            }
        }
    }

    /// Standard normal draw (Box-Muller, one value per call: vmath's log, libm's sqrt and
    /// cos).
    pub fn normal(&mut self) -> f64 {
        // 1 - U lies in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.next_f64();
        let u2 = self.next_f64();
        libm::sqrt(-2.0 * crate::vmath::log(u1)) * libm::cos(core::f64::consts::TAU * u2)
    }

    /// Normal draw with mean `mean` and standard deviation `sd`.
    pub fn gaussian(&mut self, mean: f64, sd: f64) -> f64 {
        mean + sd * self.normal()
    }

    /// Exponential draw with rate `rate` (mean 1/rate).
    pub fn exponential(&mut self, rate: f64) -> f64 {
        -crate::vmath::log(1.0 - self.next_f64()) / rate
    }
}

/// `Rng` as a `rand_core` generator (feature `rand`): the same stream through rand's API,
/// so rand's distributions and shuffles draw from the engine's one PRNG.
#[cfg(feature = "rand")]
mod rand_traits {
    use core::convert::Infallible;

    use super::Rng;

    impl rand_core::TryRng for Rng {
        type Error = Infallible;

        /// The high half of the next 64 bits (xoshiro's low bits are its weakest).
        fn try_next_u32(&mut self) -> Result<u32, Infallible> {
            Ok((self.next_u64() >> 32) as u32)
        }

        fn try_next_u64(&mut self) -> Result<u64, Infallible> {
            Ok(self.next_u64())
        }

        /// Little-endian bytes of successive `next_u64` words.
        fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
            for chunk in dst.chunks_mut(8) {
                let word = self.next_u64().to_le_bytes();
                chunk.copy_from_slice(&word[..chunk.len()]);
            }
            Ok(())
        }
    }

    impl rand_core::SeedableRng for Rng {
        type Seed = [u8; 32];

        /// The four state words, little-endian; an all-zero seed (xoshiro's one fixed
        /// point) is replaced by `seed_from_u64(0)`'s state.
        fn from_seed(seed: [u8; 32]) -> Rng {
            let mut s = [0u64; 4];
            for (word, bytes) in s.iter_mut().zip(seed.chunks_exact(8)) {
                let mut b = [0u8; 8];
                b.copy_from_slice(bytes);
                *word = u64::from_le_bytes(b);
            }
            if s == [0; 4] {
                Rng::seed_from_u64(0)
            } else {
                Rng { s }
            }
        }

        /// The engine's own seeding (splitmix64), so `SeedableRng::seed_from_u64(k)` and
        /// `Rng::seed_from_u64(k)` are the same generator.
        fn seed_from_u64(seed: u64) -> Rng {
            Rng::seed_from_u64(seed)
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// splitmix64 from seed 0 must give the reference outputs of Vigna's C code
    /// (`splitmix64.c`): the first is 0xe220a8397b1dcdaf.
    #[test]
    fn splitmix64_matches_reference() {
        let mut state = 0u64;
        assert_eq!(splitmix64(&mut state), 0xe220_a839_7b1d_cdaf);
        assert_eq!(splitmix64(&mut state), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(splitmix64(&mut state), 0x06c4_5d18_8009_454f);
    }

    /// xoshiro256++ from the state {1, 2, 3, 4} gives the reference outputs of
    /// `xoshiro256plusplus.c` (the first is 41943041 = (1 + 4) rotl 23 + 1).
    #[test]
    fn xoshiro_matches_reference() {
        let mut rng = Rng { s: [1, 2, 3, 4] };
        assert_eq!(rng.next_u64(), 41_943_041);
        assert_eq!(rng.next_u64(), 58_720_359);
        assert_eq!(rng.next_u64(), 3_588_806_011_781_223);
    }

    #[cfg(feature = "rand")]
    #[test]
    fn rand_traits_give_the_same_stream() {
        use rand_core::{Rng as _, SeedableRng};
        let mut ours = Rng::seed_from_u64(9);
        let mut theirs = <Rng as SeedableRng>::seed_from_u64(9);
        assert_eq!(ours, theirs);
        for _ in 0..100 {
            assert_eq!(theirs.next_u64(), ours.next_u64());
        }
        assert_eq!(theirs.next_u32(), (ours.next_u64() >> 32) as u32);
        let mut bytes = [0u8; 13];
        theirs.fill_bytes(&mut bytes);
        let (a, b) = (ours.next_u64().to_le_bytes(), ours.next_u64().to_le_bytes());
        assert_eq!(&bytes[..8], &a);
        assert_eq!(&bytes[8..], &b[..5]);
        assert_eq!(
            <Rng as SeedableRng>::from_seed([0; 32]),
            Rng::seed_from_u64(0)
        );
    }

    #[test]
    fn draws_have_the_right_moments() {
        let mut rng = Rng::seed_from_u64(7);
        let n = 200_000;
        let (mut s1, mut s2, mut e1) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let z = rng.normal();
            s1 += z;
            s2 += z * z;
            e1 += rng.exponential(2.0);
        }
        let n = n as f64;
        assert!((s1 / n).abs() < 0.01);
        assert!((s2 / n - 1.0).abs() < 0.015);
        assert!((e1 / n - 0.5).abs() < 0.005);
        for _ in 0..1000 {
            assert!(rng.below(7) < 7);
            let u = rng.next_f64();
            assert!((0.0..1.0).contains(&u));
        }
    }
}
