//! CTRNN, types 1R and 2R (docs/model.md section 3): Euler step of eq. 2 with T = 1,
//! y_i <- y_i + (1/tau_i)(-y_i + sum_j w_ji sigma(y_j + theta_j) + I_i).

use super::layout::Layout;
use crate::lane::Lane;
use crate::math::logistic;

/// Firing rates sigma(y_j + theta_j) from the previous state (synchronous update); shared
/// with the CTRNN/PNN hybrid.
#[inline(always)]
pub fn firing_rates<L: Lane, const N: usize>(lay: &Layout, blk: &[L]) -> [L; N] {
    let mut rate = [L::zero(); N];
    for j in 0..lay.n {
        rate[j] = logistic(blk[lay.y + j] + blk[lay.theta + j]);
    }
    rate
}

#[inline(always)]
pub fn step<L: Lane, const N: usize>(lay: &Layout, blk: &mut [L], input: &[L; N]) -> [L; 4] {
    let n = lay.n;
    let rate = firing_rates::<L, N>(lay, blk);
    let mut acc = [L::zero(); N];
    for j in 0..n {
        let row = &blk[lay.w + j * n..lay.w + (j + 1) * n];
        for i in 0..n {
            acc[i] += row[i] * rate[j];
        }
    }
    for i in 0..n {
        let y = blk[lay.y + i];
        blk[lay.y + i] = y + blk[lay.inv_tau + i] * (acc[i] - y + input[i]); // eq. 2
    }
    // motor output sigma(y_i + theta_i) in [0, 1]
    lay.motor_nodes
        .map(|i| logistic(blk[lay.y + i] + blk[lay.theta + i]))
}
