//! The Hebbian rules of the plastic networks (docs/model.md section 3, Floreano & Urzelai's forms of the
//! paper's eqs. 6-10), shared by 3R, 4R and 5R. x: presynaptic activity, y: postsynaptic.

use crate::lane::Lane;
use crate::math::tanh;

/// Node i's rule as lane masks (plain Hebb when none is set).
#[derive(Clone, Copy)]
pub struct Rule<L: Lane> {
    pub post: L::Mask,
    pub pre: L::Mask,
    pub cov: L::Mask,
    /// Whether any lane uses the covariance rule (its tanh is skipped otherwise).
    pub any_cov: bool,
}

impl<L: Lane> Rule<L> {
    #[inline(always)]
    pub fn load(post: L, pre: L, cov: L) -> Self {
        let half = L::splat(0.5);
        let cov = cov.gt(half);
        Rule {
            post: post.gt(half),
            pre: pre.gt(half),
            cov,
            any_cov: L::any(cov),
        }
    }
}

/// dw for one synapse of weight w (in [0, 1]).
#[inline(always)]
pub fn delta<L: Lane>(rule: &Rule<L>, w: L, x: L, y: L) -> L {
    let one = L::one();
    let hebb = (one - w) * x * y; // eq. 6: plain Hebb
    let post = w * (x - one) * y + hebb; // eq. 7: postsynaptic
    let pre = w * x * (y - one) + hebb; // eq. 8: presynaptic
    let mut dw = L::select(rule.post, post, L::select(rule.pre, pre, hebb));
    if rule.any_cov {
        // eqs. 9-10: F = tanh(4 (1 - |x - y|) - 2); dw = (1 - w) F if F > 0 else w F
        let f = tanh(L::splat(4.0) * (one - (x - y).abs()) - L::splat(2.0));
        let cov = L::select(f.gt(L::zero()), (one - w) * f, w * f);
        dw = L::select(rule.cov, cov, dw);
    }
    dw
}

/// Weights that decay below 2^-60 (8.7e-19) are set to 0: a weight decaying geometrically
/// would otherwise turn subnormal, and subnormal arithmetic is up to 100 times slower.
pub const WEIGHT_FLOOR: f64 = 8.673_617_379_884_035e-19;

/// w <- clamp01(w + eta dw) (eq. 5), with weights below [`WEIGHT_FLOOR`] flushed to 0.
#[inline(always)]
pub fn adapt<L: Lane>(w: L, eta: L, dw: L) -> L {
    let w = (w + eta * dw).clamp(L::zero(), L::one());
    L::select(w.lt(L::splat(WEIGHT_FLOOR)), L::zero(), w)
}

/// Adapt every synapse j -> i of a chunk: w_ji <- adapt(w_ji, rate_i, dw) with dw by node i's
/// rule (eqs. 5-10), exactly the arithmetic of [`delta`] and [`adapt`] (same operations in the
/// same order, so the same bits) arranged so that each synapse computes one rule:
/// - the three non-covariance rules share one form, dw = hebb + (w (x - p_i)) b_i, with
///   p_i = 1, b_i = y_i for postsynaptic (eq. 7), p_i = 0, b_i = y_i - 1 for presynaptic
///   (eq. 8), and the sum skipped for plain Hebb (eq. 6); p_i, b_i are per node;
/// - the covariance term F_ji = tanh(4 (1 - |x_j - y_i|) - 2) (eq. 9), the costly part, is
///   computed only for the (lane, node) pairs whose node uses that rule, as vectors over j in
///   lane-major order, then scattered back into lanes (about a quarter of the pairs).
///
/// `weights`: \[n*n\] at j*n+i, in \[0, 1\]; `x`: \[n\] presynaptic activity; `y`: \[n\]
/// postsynaptic activity; `rules`, `rate`: \[n\] per postsynaptic node.
#[inline(always)]
pub fn adapt_all<L: Lane, const N: usize>(
    n: usize,
    weights: &mut [L],
    x: &[L; N],
    y: &[L; N],
    rules: &[Rule<L>; N],
    rate: &[L; N],
) {
    let one = L::one();
    let zero = L::zero();
    let w_lanes = L::WIDTH;
    // x in lane-major order: lane l's x_j for j in block b is vector l * blocks + b
    let blocks = n.div_ceil(w_lanes);
    let mut x_by_lane = [zero; N];
    {
        let src: &[L::Elem] = bytemuck::cast_slice(&x[..n]);
        let dst: &mut [L::Elem] = bytemuck::cast_slice_mut(&mut x_by_lane[..]);
        for j in 0..n {
            for l in 0..w_lanes {
                dst[l * blocks * w_lanes + j] = src[j * w_lanes + l];
            }
        }
    }
    // F_ji of node i's covariance lanes, back in lane order: f_col[j] (other lanes: stale, unused)
    let mut f_col = [zero; N];
    // the same, lane-major while computed: f_rows[c * blocks + b] for node i's c-th lane
    let mut f_rows = [zero; N];
    let mut f_lane = [0usize; N];
    for i in 0..n {
        let rule = &rules[i];
        let yi = y[i];
        let plain = L::not(L::or(rule.post, rule.pre));
        let p = L::select(rule.post, one, zero);
        let b = L::select(rule.post, yi, yi - one);
        if rule.any_cov {
            // independent pairs first (they overlap in the pipeline), then the scatter
            let y_elems: &[L::Elem] = bytemuck::cast_slice(core::slice::from_ref(&yi));
            let mut count = 0;
            let mut lanes = L::mask_bits(rule.cov);
            while lanes != 0 {
                let l = lanes.trailing_zeros() as usize;
                lanes &= lanes - 1;
                let yl = L::splat(y_elems[l].into());
                for blk in 0..blocks {
                    let xv = x_by_lane[l * blocks + blk];
                    // eq. 9, as in `delta`
                    f_rows[count * blocks + blk] =
                        tanh(L::splat(4.0) * (one - (xv - yl).abs()) - L::splat(2.0));
                }
                f_lane[count] = l;
                count += 1;
            }
            let rows: &[L::Elem] = bytemuck::cast_slice(&f_rows[..]);
            let cols: &mut [L::Elem] = bytemuck::cast_slice_mut(&mut f_col[..n]);
            for (c, &l) in f_lane[..count].iter().enumerate() {
                let row = &rows[c * blocks * w_lanes..c * blocks * w_lanes + n];
                for (j, &f) in row.iter().enumerate() {
                    cols[j * w_lanes + l] = f;
                }
            }
        }
        for j in 0..n {
            let w = weights[j * n + i];
            let xj = x[j];
            let hebb = (one - w) * xj * yi; // eq. 6
            let mut dw = L::select(plain, hebb, w * (xj - p) * b + hebb); // eqs. 7-8
            if rule.any_cov {
                let f = f_col[j];
                let cov = L::select(f.gt(zero), (one - w) * f, w * f); // eq. 10
                dw = L::select(rule.cov, cov, dw);
            }
            weights[j * n + i] = adapt(w, rate[i], dw);
        }
    }
}
