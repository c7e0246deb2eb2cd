//! The Hebbian rules of the plastic networks (SPEC 6.3, Floreano & Urzelai's forms of the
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
