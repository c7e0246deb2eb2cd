//! Plastic networks, types 3R (basic) and 4R (gas-modulated) (docs/model.md section 3).
//! Activation (eq. 11): y_i <- sigma(sum_j s_j w_ji y_j) + I_i; then every weight adapts by
//! its postsynaptic node's rule (eq. 5), with x = min(1, y_j) from the previous step and
//! y = min(1, y_i) from the new one. In 4R, plain-Hebb and postsynaptic nodes scale dw by
//! the local gas ratio (eqs. 12-13).

use super::gas;
use super::layout::Layout;
use super::plasticity::{adapt_all, Rule};
use crate::lane::Lane;
use crate::math::logistic;

/// The gas modulation of eqs. 12-13: plain Hebb scales dw by c1/(c1+c2), postsynaptic by
/// c2/(c1+c2), both 0 when c1 + c2 = 0; the other rules are not modulated.
#[inline(always)]
pub fn gas_factor<L: Lane>(rule: &Rule<L>, c1: L, c2: L) -> L {
    let total = c1 + c2;
    let has_gas = total.gt(L::zero());
    let plain = L::not(L::or(rule.post, L::or(rule.pre, rule.cov)));
    let ratio = L::select(rule.post, c2 / total, c1 / total);
    L::select(
        L::or(plain, rule.post),
        L::select(has_gas, ratio, L::zero()),
        L::one(),
    )
}

#[inline(always)]
pub fn step<L: Lane, const N: usize>(
    lay: &Layout,
    blk: &mut [L],
    input: &[L; N],
    gas_on: bool,
) -> [L; 4] {
    let n = lay.n;
    let one = L::one();
    if gas_on {
        gas::concentrations::<L, N>(lay, blk); // 6.6 step 1: this step's gas
    }
    let mut x = [L::zero(); N]; // presynaptic activity, previous step
    let mut signed = [L::zero(); N]; // s_j y_j
    for j in 0..n {
        let y = blk[lay.y + j];
        x[j] = if lay.raw_presynaptic { y } else { y.min(one) };
        signed[j] = blk[lay.sign + j] * y;
    }
    let mut acc = [L::zero(); N];
    for j in 0..n {
        let row = &blk[lay.plastic + j * n..lay.plastic + (j + 1) * n];
        for i in 0..n {
            acc[i] += row[i] * signed[j];
        }
    }
    let mut y_new = [L::zero(); N];
    let mut post = [L::zero(); N]; // min(1, y_i), new
    let mut rate = [L::zero(); N]; // eta_i times node i's gas factor
    let mut rules = [Rule::<L>::load(L::zero(), L::zero(), L::zero()); N];
    for i in 0..n {
        y_new[i] = logistic(acc[i]) + input[i]; // eq. 11
        post[i] = y_new[i].min(one);
        rules[i] = Rule::load(
            blk[lay.rule_post + i],
            blk[lay.rule_pre + i],
            blk[lay.rule_cov + i],
        );
        let eta = blk[lay.eta + i];
        rate[i] = if gas_on {
            eta * gas_factor(&rules[i], blk[lay.c1 + i], blk[lay.c2 + i])
        } else {
            eta
        };
    }
    // eq. 5 with each node's rule, eqs. 6-10 (and 12-13 through `rate`)
    adapt_all(
        n,
        &mut blk[lay.plastic..lay.plastic + n * n],
        &x,
        &post,
        &rules,
        &rate,
    );
    for i in 0..n {
        blk[lay.y + i] = y_new[i];
    }
    if gas_on {
        gas::update_emission(lay, blk, &y_new); // 6.6 step 4
    }
    lay.motor_nodes.map(|i| post[i]) // min(1, y_i) in [0, 1]
}
