//! Random streams (docs/model.md section 5): every consumer draws from its own xoshiro256++ stream, seeded by
//! SplitMix64 over (network type, seed, purpose, index), so no draw depends on how earlier
//! work came out or was batched, and runs of different types are independent samples.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// SplitMix64's finaliser: a good 64-bit mix, written out so it never changes.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Fold a sequence of 64-bit words into one hash (SplitMix64 chained).
pub fn fold(words: impl IntoIterator<Item = u64>) -> u64 {
    let mut h = 0x6761_7377_616c_6b00; // "gaswalk\0"
    for w in words {
        h = splitmix64(h ^ w);
    }
    h
}

/// What a stream is for: its draws never overlap another purpose's.
#[derive(Clone, Copy, Debug)]
#[repr(u64)]
pub enum Purpose {
    InitialPopulation = 1,
    Tournament = 2,
    PnnWeights = 3,
}

pub struct Stream(Xoshiro256PlusPlus);

/// The key of a network type in every stream: its id's bytes folded.
pub fn type_key(type_id: &str) -> u64 {
    fold(type_id.bytes().map(u64::from))
}

impl Stream {
    /// The stream of (network type, seed, purpose, index).
    pub fn new(type_id: &str, seed: u64, purpose: Purpose, index: u64) -> Stream {
        Stream(Xoshiro256PlusPlus::seed_from_u64(fold([
            type_key(type_id),
            seed,
            purpose as u64,
            index,
        ])))
    }
    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [lo, hi].
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    /// Uniform integer in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n - 1)
    }
    /// Standard normal by Box-Muller (one of the pair). ln and cos come from the pinned `libm`
    /// crate, not the platform's libm, so the draws are the same bits on every platform.
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * libm::log(u1)).sqrt() * libm::cos(std::f64::consts::TAU * u2)
    }
    /// True with probability p.
    pub(crate) fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }
}

/// What keys the fresh initial PNN weights of one evaluation (docs/model.md section 5): with the network type,
/// the run's seed and the evaluation's index in the run. Never a function of the genome.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WeightsKey {
    pub seed: u64,
    /// 0-based evaluation index in the run (0..99: the initial population; 100 + n: tournament n).
    pub evaluation: u64,
}

impl WeightsKey {
    /// Parse "SEED:EVALUATION", e.g. "3:12345".
    pub fn parse(s: &str) -> Option<WeightsKey> {
        let (a, b) = s.split_once(':')?;
        Some(WeightsKey {
            seed: a.trim().parse().ok()?,
            evaluation: b.trim().parse().ok()?,
        })
    }
}

impl std::fmt::Display for WeightsKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.seed, self.evaluation)
    }
}
