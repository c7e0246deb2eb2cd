//! Network kernels: one network step for every lane of a chunk. A chunk's parameters and
//! state live in one flat block of lane vectors whose [`Layout`] depends on the family.

pub mod ctrnn;
pub mod ctrnn_pnn;
pub mod gas;
pub mod gasnet;
pub mod layout;
pub mod plasticity;
pub mod pnn;

use crate::lane::Lane;
use layout::{Family, Layout, Sensor, MAX_NODES};

/// One network step (docs/model.md section 4): sensor inputs from the two contact sensors [left, right]
/// (1.0 touching, 0.0 not), update, and return the four motor outputs [hip l, hip r,
/// knee l, knee r] in the family's output range. Never allocates.
#[inline(never)]
pub fn step<L: Lane>(lay: &Layout, blk: &mut [L], contact: [L; 2]) -> [L; 4] {
    // Scratch arrays sized for the network (every type has 16 or 32 nodes): zeroing 32
    // nodes' worth of them for a 16-node network cost about a tenth of its step.
    if lay.n <= 16 {
        step_sized::<L, 16>(lay, blk, contact)
    } else {
        step_sized::<L, MAX_NODES>(lay, blk, contact)
    }
}

/// [`step`] with per-node scratch arrays of `N` >= `lay.n` entries (`N` a multiple of the
/// lane width: the plastic kernels' lane-major scratch needs it).
#[inline(always)]
fn step_sized<L: Lane, const N: usize>(lay: &Layout, blk: &mut [L], contact: [L; 2]) -> [L; 4] {
    debug_assert!(lay.n <= N && N.is_multiple_of(L::WIDTH));
    let mut input = [L::zero(); N];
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
