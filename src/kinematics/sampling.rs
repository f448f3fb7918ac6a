//! Reproducible pseudo-random numbers for the searches and samplers of the kinematics core
//! (snap's random starts, the workspace cloud): Marsaglia's xorshift64, seeded explicitly, so
//! the same seed gives the same numbers on every platform.

/// A xorshift64 generator (shifts 13, 7, 17).
#[derive(Debug, Clone)]
pub struct Xorshift64 {
    state: u64,
}

impl Xorshift64 {
    /// A generator from `seed` (zero, which xorshift cannot leave, is replaced by a constant).
    pub fn new(seed: u64) -> Self {
        Self { state: if seed == 0 { 0x9E37_79B9_7F4A_7C15 } else { seed } }
    }

    /// A generator from a user's seed (0, 1, 2, …): the seed is scrambled first (SplitMix64's
    /// finaliser), so that small seeds do not start with small numbers.
    pub fn seeded(seed: u64) -> Self {
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Self::new(z ^ (z >> 31))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state ^= self.state << 13;
        self.state ^= self.state >> 7;
        self.state ^= self.state << 17;
        self.state
    }

    /// A number in `[0, 1)` with 53 random bits.
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A number in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_unit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_reproducible_and_spread_over_the_interval() {
        let mut a = Xorshift64::new(7);
        let mut b = Xorshift64::new(7);
        let xs: Vec<f64> = (0..10_000).map(|_| a.uniform(-2.0, 3.0)).collect();
        assert!(xs.iter().all(|&x| (-2.0..3.0).contains(&x)));
        assert_eq!(xs[..5], (0..5).map(|_| b.uniform(-2.0, 3.0)).collect::<Vec<_>>()[..]);
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((mean - 0.5).abs() < 0.05, "mean {mean}");
        assert_ne!(Xorshift64::new(0).next_u64(), 0);
        // Small seeds do not start near zero.
        let firsts: Vec<f64> = (0..4).map(|s| Xorshift64::seeded(s).next_unit()).collect();
        assert!(firsts.iter().all(|&u| u > 1e-3 && u < 1.0 - 1e-3), "{firsts:?}");
    }
}
