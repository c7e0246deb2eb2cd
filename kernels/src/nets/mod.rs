//! Network kernels: one network step for every lane of a chunk. A chunk's parameters and
//! state live in one flat block of lane vectors whose [`Layout`] depends on the family.

pub mod ctrnn;
pub mod ctrnn_pnn;
pub mod gas;
pub mod gasnet;
pub mod layout;
pub mod plasticity;
pub mod pnn;

pub use layout::{Family, GasNetInput, Layout, Sensor, MAX_NODES, NONE};

use crate::lane::Lane;

/// One network step (SPEC 3): sensor inputs from the two contact sensors [left, right]
/// (1.0 touching, 0.0 not), update, and return the four motor outputs [hip l, hip r,
/// knee l, knee r] in the family's output range. Never allocates.
#[inline(never)]
pub fn step<L: Lane>(lay: &Layout, blk: &mut [L], contact: [L; 2]) -> [L; 4] {
    let mut input = [L::zero(); MAX_NODES];
    for i in 0..lay.n {
        input[i] = match lay.sensor[i] {
            Sensor::None => L::zero(),
            Sensor::Left => contact[0],
            Sensor::Right => contact[1],
        };
    }
    let out = match lay.family {
        Family::Ctrnn => ctrnn::step(lay, blk, &input),
        Family::Pnn { gas } => pnn::step(lay, blk, &input, gas),
        Family::CtrnnPnn => ctrnn_pnn::step(lay, blk, &input),
        Family::GasNet { leaky, gas } => gasnet::step(lay, blk, &input, leaky, gas),
    };
    blk[lay.time] += L::one();
    out
}
