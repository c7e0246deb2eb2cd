//! The kernels' own elementary functions, built only from IEEE-exact operations in a fixed
//! order (no FMA, no library calls), so that every lane width and every build gives the same
//! bits (docs/model.md section 2). Accuracy is that of f32 (about 1-2 ulp on the ranges used); coefficients are
//! the Cephes single-precision minimax polynomials.
//!
//! These are written for f32-based lanes. The f64 lane (used only as a high-precision
//! reference in tests) overrides `sin_cos` with the standard library.

use crate::lane::Lane;

/// 1.5 * 2^23: adding and subtracting it rounds an f32 of magnitude < 2^22 to the nearest
/// integer (ties to even), exactly.
const ROUND_MAGIC: f64 = 12_582_912.0;

/// Nearest integer (ties to even) for |x| < 2^22.
#[inline(always)]
pub fn round<L: Lane>(x: L) -> L {
    let m = L::splat(ROUND_MAGIC);
    (x + m) - m
}

/// Largest integer <= x, for |x| < 2^22.
#[inline(always)]
pub fn floor<L: Lane>(x: L) -> L {
    let r = round(x);
    r - L::select(r.gt(x), L::one(), L::zero())
}

/// (sin x, cos x) for |x| < about 1e4 (three-part Cody-Waite reduction by pi/2).
#[inline(always)]
pub fn sin_cos<L: SinCos>(x: L) -> (L, L) {
    L::sin_cos(x)
}

/// Lane types that can compute sine and cosine together.
pub trait SinCos: Lane {
    fn sin_cos(x: Self) -> (Self, Self);
}
impl SinCos for f32 {
    #[inline(always)]
    fn sin_cos(x: Self) -> (Self, Self) {
        poly_sin_cos(x)
    }
}
impl SinCos for wide::f32x8 {
    #[inline(always)]
    fn sin_cos(x: Self) -> (Self, Self) {
        poly_sin_cos(x)
    }
}
impl SinCos for wide::f32x16 {
    #[inline(always)]
    fn sin_cos(x: Self) -> (Self, Self) {
        poly_sin_cos(x)
    }
}
impl SinCos for f64 {
    #[inline(always)]
    fn sin_cos(x: Self) -> (Self, Self) {
        x.sin_cos()
    }
}

#[inline(always)]
fn poly_sin_cos<L: Lane>(x: L) -> (L, L) {
    // Quadrant k = round(x / (pi/2)); r = x - k pi/2 in three parts (Cephes DP1..DP3).
    let k = round(x * L::splat(std::f64::consts::FRAC_2_PI));
    let r = x
        - k * L::splat(1.570_312_5)
        - k * L::splat(4.837_512_969_970_703e-4)
        - k * L::splat(7.549_789_948_768_648e-8);
    let z = r * r;
    // sin r = r + r^3 (s1 + z (s2 + z s3)) on [-pi/4, pi/4]
    let s = r + r
        * z
        * (L::splat(-1.666_665_461_1e-1)
            + z * (L::splat(8.332_160_873_6e-3) + z * L::splat(-1.951_529_589_1e-4)));
    // cos r = 1 - z/2 + z^2 (c1 + z (c2 + z c3))
    let c = L::one() - z * L::splat(0.5)
        + z * z
            * (L::splat(4.166_664_568_298_827e-2)
                + z * (L::splat(-1.388_731_625_493_765e-3)
                    + z * L::splat(2.443_315_711_809_948e-5)));
    // quadrant q = k mod 4 in {0,1,2,3}: (sin, cos) = (s,c), (c,-s), (-s,-c), (-c,s)
    let q = k - L::splat(4.0) * floor(k * L::splat(0.25));
    let odd = L::gt(q - L::splat(2.0) * floor(q * L::splat(0.5)), L::splat(0.5));
    let (s1, c1) = (L::select(odd, c, s), L::select(odd, s, c));
    let sin_neg = q.gt(L::splat(1.5));
    let cos_neg = L::and(q.gt(L::splat(0.5)), q.lt(L::splat(2.5)));
    (L::select(sin_neg, -s1, s1), L::select(cos_neg, -c1, c1))
}

/// e^x for f32 lanes; x is clamped to [-87, 88] (results stay normal and finite).
#[inline(always)]
pub fn exp<L: Lane>(x: L) -> L {
    let x = x.clamp(L::splat(-87.0), L::splat(88.0));
    let k = round(x * L::splat(std::f64::consts::LOG2_E));
    let r = x - k * L::splat(0.693_359_375) - k * L::splat(-2.121_944_400_546_905_8e-4);
    let z = r * r;
    let p = ((((L::splat(1.987_569_150_0e-4) * r + L::splat(1.398_199_950_7e-3)) * r
        + L::splat(8.333_451_907_3e-3))
        * r
        + L::splat(4.166_579_589_4e-2))
        * r
        + L::splat(1.666_666_545_9e-1))
        * r
        + L::splat(5.000_000_120_1e-1);
    let y = p * z + r + L::one();
    y * L::pow2i(k)
}

/// Below this input the logistic is held at sigma(-40) = 4.2e-18, so that it and the
/// products the plastic rules form from it never become subnormal (subnormal arithmetic is
/// up to 100 times slower on x86); the change is below 4.3e-18 in absolute value.
pub const LOGISTIC_FLOOR: f64 = -40.0;

/// The logistic function sigma(x) = 1 / (1 + e^-x) (the paper's eq. 3), for x >= -40.
#[inline(always)]
pub fn logistic<L: Lane>(x: L) -> L {
    L::one() / (L::one() + exp(-x.max(L::splat(LOGISTIC_FLOOR))))
}

/// tanh x = 1 - 2 / (e^{2x} + 1); saturates exactly to +/-1 for |x| > 44.
#[inline(always)]
pub fn tanh<L: Lane>(x: L) -> L {
    L::one() - L::splat(2.0) / (exp(x + x) + L::one())
}
