//! GasNets (docs/model.md section 3): 6R, 7R, 10I, 11I, 12I (gas, no leak); 8R, 13I (leak, no gas,
//! eq. 21); 9R, 14I (leak and gas, eq. 22). Update order of one network step:
//! 1. gas concentrations (eqs. 16-18); 2. gain k_i = P\[p_i\] (index form of eq. 19);
//! 3. outputs from the previous step (eq. 15); 4. emission switches.

use super::gas;
use super::layout::{GasNetInput, Layout, Sensor};
use crate::lane::Lane;
use crate::math::{floor, logistic, tanh};

/// P\[p\] for p in 0..=12, P = {-4, -2, -1, -1/2, -1/4, -1/8, 0, 1/8, 1/4, 1/2, 1, 2, 4}:
/// sign(p - 6) 2^(|p - 6| - 4), and 0 at p = 6.
#[inline(always)]
pub fn gain_from_index<L: Lane>(p: L) -> L {
    let m = p - L::splat(6.0);
    let magnitude = L::pow2i(m.abs() - L::splat(4.0));
    L::select(
        m.gt(L::splat(0.5)),
        magnitude,
        L::select(m.lt(L::splat(-0.5)), -magnitude, L::zero()),
    )
}

/// p = floor(p0 + c1 (12 - p0) - c2 p0), clamped to 0..=12: full gas 1 drives k to 4,
/// full gas 2 to -4.
#[inline(always)]
pub fn modulated_index<L: Lane>(p0: L, c1: L, c2: L) -> L {
    floor(p0 + c1 * (L::splat(12.0) - p0) - c2 * p0).clamp(L::zero(), L::splat(12.0))
}

#[inline(always)]
pub fn step<L: Lane, const N: usize>(
    lay: &Layout,
    blk: &mut [L],
    input: &[L; N],
    leaky: bool,
    gas_on: bool,
) -> [L; 4] {
    let n = lay.n;
    if gas_on {
        gas::concentrations::<L, N>(lay, blk);
    }
    let mut gain = [L::zero(); N];
    for i in 0..n {
        let p0 = blk[lay.gain0 + i];
        let p = if gas_on {
            modulated_index(p0, blk[lay.c1 + i], blk[lay.c2 + i])
        } else {
            p0
        };
        gain[i] = gain_from_index(p);
    }
    let mut acc = [L::zero(); N];
    let mut acc_sensed = [L::zero(); N]; // sensor nodes: sum with sigma(y_j + 1)
    match lay.gasnet_input {
        GasNetInput::Paper => {
            let mut rate = [L::zero(); N];
            let mut rate_sensed = [L::zero(); N];
            for j in 0..n {
                rate[j] = logistic(blk[lay.y + j]);
                rate_sensed[j] = logistic(blk[lay.y + j] + L::one());
            }
            for j in 0..n {
                let row = &blk[lay.w + j * n..lay.w + (j + 1) * n];
                for i in 0..n {
                    acc[i] += row[i] * rate[j];
                    if lay.sensor[i] != Sensor::None {
                        acc_sensed[i] += row[i] * rate_sensed[j];
                    }
                }
            }
        }
        GasNetInput::SourceInput => {
            let mut rate = [L::zero(); N];
            for j in 0..n {
                rate[j] = logistic(blk[lay.y + j] + input[j]);
            }
            for j in 0..n {
                let row = &blk[lay.w + j * n..lay.w + (j + 1) * n];
                for i in 0..n {
                    acc[i] += row[i] * rate[j];
                }
            }
        }
        GasNetInput::Original => {
            for j in 0..n {
                let y = blk[lay.y + j];
                let row = &blk[lay.w + j * n..lay.w + (j + 1) * n];
                for i in 0..n {
                    acc[i] += row[i] * y;
                }
            }
        }
    }
    let mut y_new = [L::zero(); N];
    for i in 0..n {
        let activation = match lay.gasnet_input {
            // eq. 15 as printed: the input I_i (0 or 1) sits inside sigma(y_j + I_i)
            GasNetInput::Paper => {
                let sum = if lay.sensor[i] != Sensor::None {
                    L::select(input[i].gt(L::splat(0.5)), acc_sensed[i], acc[i])
                } else {
                    acc[i]
                };
                tanh(gain[i] * sum + blk[lay.theta + i])
            }
            // eq. 15 with the input of the sending node: tanh(k_i sum_j w_ji sigma(y_j + I_j) + b_i)
            GasNetInput::SourceInput => tanh(gain[i] * acc[i] + blk[lay.theta + i]),
            // Husbands et al. 1998: tanh(k_i (sum_j w_ji y_j + I_i) + b_i)
            GasNetInput::Original => tanh(gain[i] * (acc[i] + input[i]) + blk[lay.theta + i]),
        };
        y_new[i] = if leaky {
            let y = blk[lay.y + i];
            y + blk[lay.inv_tau + i] * (activation - y) // eqs. 21-22
        } else {
            activation
        };
        blk[lay.y + i] = y_new[i];
    }
    if gas_on {
        gas::update_emission(lay, blk, &y_new);
    }
    lay.motor_nodes.map(|i| y_new[i].clamp(-L::one(), L::one()))
}
