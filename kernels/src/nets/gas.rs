//! The GasNet gas machinery shared by 4R, 6R, 7R, 9R, 10I, 11I, 12I and 14I (docs/model.md section 3).

use super::layout::Layout;
use crate::lane::Lane;

/// H(x): the ramp 0 below 0, x on [0, 1], 1 above (eqs. 17-18).
#[inline(always)]
fn ramp<L: Lane>(x: L) -> L {
    x.clamp(L::zero(), L::one())
}

/// Step 1: each emitter's T (eqs. 17-18, nested-H form), then the concentration of each gas
/// at every node (eq. 16, with e^(-2d/r) precomputed in `falloff`), summed over the other
/// emitters and clamped to [0, 1]. Writes `c1`, `c2`.
#[inline(always)]
pub fn concentrations<L: Lane, const N: usize>(lay: &Layout, blk: &mut [L]) {
    let n = lay.n;
    let t = blk[lay.time];
    let mut c1 = [L::zero(); N];
    let mut c2 = [L::zero(); N];
    for j in 0..n {
        let inv_s = blk[lay.inv_s + j];
        let (t_on, t_off) = (blk[lay.t_on + j], blk[lay.t_off + j]);
        let building = ramp((t - t_on) * inv_s);
        let decaying = ramp(ramp((t_off - t_on) * inv_s) - ramp((t - t_off) * inv_s));
        let emitting = blk[lay.emitting + j].gt(L::splat(0.5));
        let big_t = L::select(emitting, building, decaying);
        let g1 = blk[lay.gas1 + j];
        let a1 = big_t * g1;
        let a2 = big_t * (L::one() - g1);
        let row = &blk[lay.falloff + j * n..lay.falloff + (j + 1) * n];
        for i in 0..n {
            c1[i] += row[i] * a1;
            c2[i] += row[i] * a2;
        }
    }
    for i in 0..n {
        blk[lay.c1 + i] = ramp(c1[i]);
        blk[lay.c2 + i] = ramp(c2[i]);
    }
}

/// Step 4: emission switches. Electrical emitters emit while their new output exceeds 0.5,
/// gas-triggered ones while the trigger gas of this step exceeds 0.1 (at the emitter). A
/// switch at the end of step t is recorded as t_on = t or t_off = t.
#[inline(always)]
pub fn update_emission<L: Lane>(lay: &Layout, blk: &mut [L], output: &[L]) {
    let t = blk[lay.time];
    let half = L::splat(0.5);
    let threshold = L::splat(0.1);
    for j in 0..lay.n {
        let elec = L::and(blk[lay.trig_elec + j].gt(half), output[j].gt(half));
        let g1 = L::and(
            blk[lay.trig_gas1 + j].gt(half),
            blk[lay.c1 + j].gt(threshold),
        );
        let g2 = L::and(
            blk[lay.trig_gas2 + j].gt(half),
            blk[lay.c2 + j].gt(threshold),
        );
        let on = L::or(elec, L::or(g1, g2));
        let was = blk[lay.emitting + j].gt(half);
        blk[lay.t_on + j] = L::select(L::and(on, L::not(was)), t, blk[lay.t_on + j]);
        blk[lay.t_off + j] = L::select(L::and(L::not(on), was), t, blk[lay.t_off + j]);
        blk[lay.emitting + j] = L::from_mask(on);
    }
}
