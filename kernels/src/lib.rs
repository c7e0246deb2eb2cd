//! gaswalk's hot loops, generic over one lane type ([`lane::Lane`]: f32, f32x8, f32x16):
//! the batched planar biped ([`biped`]), the network kernels ([`nets`]) and the elementary
//! functions they share ([`math`]). Pure compute: no I/O, no allocation inside a step.

// Index loops are kept where they read like the equations' sums over i and j.
#![allow(clippy::needless_range_loop)]

pub mod biped;
pub mod lane;
pub mod math;
pub mod nets;
pub mod soa;
pub mod trial;

pub use lane::{Lane, Widest};
pub use math::SinCos;
