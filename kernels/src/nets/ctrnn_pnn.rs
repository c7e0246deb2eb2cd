//! CTRNN/PNN hybrid, type 5R (docs/model.md section 3, eq. 14): the CTRNN update with adaptive weights
//! w_ji = sign(w0_ji) 4 m_ji; m adapts by node i's rule with x = sigma(y_j + theta_j) from the
//! previous state and y = sigma(y_i + theta_i) from the new one.

use super::layout::Layout;
use super::plasticity::{adapt_all, Rule};
use crate::lane::Lane;
use crate::math::logistic;

#[inline(always)]
pub fn step<L: Lane, const N: usize>(lay: &Layout, blk: &mut [L], input: &[L; N]) -> [L; 4] {
    let n = lay.n;
    let rate = super::ctrnn::firing_rates::<L, N>(lay, blk);
    let mut acc = [L::zero(); N];
    for j in 0..n {
        for i in 0..n {
            // w[j*n+i] holds sign(w0) * 4, so the product is the current weight exactly
            let weight = blk[lay.w + j * n + i] * blk[lay.plastic + j * n + i];
            acc[i] += weight * rate[j];
        }
    }
    let mut post = [L::zero(); N];
    let mut rules = [Rule::<L>::load(L::zero(), L::zero(), L::zero()); N];
    for i in 0..n {
        let y = blk[lay.y + i];
        let y_new = y + blk[lay.inv_tau + i] * (acc[i] - y + input[i]); // eq. 14
        blk[lay.y + i] = y_new;
        post[i] = logistic(y_new + blk[lay.theta + i]);
        rules[i] = Rule::load(
            blk[lay.rule_post + i],
            blk[lay.rule_pre + i],
            blk[lay.rule_cov + i],
        );
    }
    let mut eta = [L::zero(); N];
    eta[..n].copy_from_slice(&blk[lay.eta..lay.eta + n]);
    // m adapts by node i's rule (eqs. 5-10) with x = rate_j, y = post_i
    adapt_all(
        n,
        &mut blk[lay.plastic..lay.plastic + n * n],
        &rate,
        &post,
        &rules,
        &eta,
    );
    lay.motor_nodes.map(|i| post[i])
}
