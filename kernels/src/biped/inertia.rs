//! How much damping the explicit step can take (docs/model.md sections 1 (the damping bound) and 11).
//!
//! The joint damper -c qd is integrated explicitly: within one step of length h the velocity
//! of a joint whose effective inertia is I changes by a factor 1 - c h / I from damping
//! alone. Past c h = I the update overshoots (the joint rings at the step rate), past 2 I it
//! diverges. The effective inertia a joint drives, with every other coordinate free (the
//! feet off the ground), is I_j = 1 / (M^-1)_jj; its smallest value over the four joints and
//! over postures within the joint ranges, I_min, bounds the damping: c_max = I_min / h,
//! rounded down to [`SIGNIFICANT_DIGITS`] significant digits (70 N m s/rad for the default
//! body; a body of half the size gets a bound of its own scale, not 0).
//!
//! The mass matrix here is assembled independently of the integrator's elimination, from
//! each body's Jacobian: M = sum_b m_b J_b^T J_b + I_b w_b^T w_b (f64, outside the hot loop).

use super::model::BipedModel;

/// The damping bound is I_min / dt rounded down to this many significant digits (version
/// 3.1; version 3 rounded down to a multiple of 5 N m s/rad, which gave a small body 0).
pub const SIGNIFICANT_DIGITS: i32 = 2;

/// `x` (> 0) rounded down to [`SIGNIFICANT_DIGITS`] significant digits.
pub fn round_down_significant(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 0.0;
    }
    // step = 10^(floor(log10 x) - digits + 1), found by decades (no libm, no powi)
    let lo = (1..SIGNIFICANT_DIGITS).fold(1.0, |p, _| p * 10.0);
    let hi = lo * 10.0;
    let mut step = 1.0;
    while x / step >= hi {
        step *= 10.0;
    }
    while x / step < lo {
        step /= 10.0;
    }
    (x / step).floor() * step
}

/// Grid points per joint over its range when searching for I_min (the ranges' ends included).
pub const GRID: usize = 9;

/// M(q) of the 7 generalised coordinates (x, z, pitch, hip l, hip r, knee l, knee r).
pub fn mass_matrix(m: &BipedModel, q: &[f64; 7]) -> [[f64; 7]; 7] {
    let mut mm = [[0.0; 7]; 7];
    // one body: mass, inertia, COM Jacobian rows (d x / d q, d z / d q), angular Jacobian
    let mut add = |mass: f64, inertia: f64, jx: [f64; 7], jz: [f64; 7], jw: [f64; 7]| {
        for i in 0..7 {
            for j in 0..7 {
                mm[i][j] += mass * (jx[i] * jx[j] + jz[i] * jz[j]) + inertia * jw[i] * jw[j];
            }
        }
    };
    let p = q[2];
    // trunk COM = hip + c_t (-sin p, cos p)
    let mut jx = [0.0; 7];
    let mut jz = [0.0; 7];
    let mut jw = [0.0; 7];
    jx[0] = 1.0;
    jz[1] = 1.0;
    jx[2] = -m.trunk_com * libm::cos(p);
    jz[2] = -m.trunk_com * libm::sin(p);
    jw[2] = 1.0;
    add(m.trunk_mass, m.trunk_inertia, jx, jz, jw);
    for leg in 0..2 {
        let (hip, knee) = (3 + leg, 5 + leg);
        let a1 = p + q[hip];
        let a2 = a1 + q[knee];
        // d(a) = (sin a, -cos a) down a segment; d d(a) / da = (cos a, sin a)
        let (e1, e2) = (
            (libm::cos(a1), libm::sin(a1)),
            (libm::cos(a2), libm::sin(a2)),
        );
        // thigh COM = hip + c1 d(a1)
        let (mut jx, mut jz, mut jw) = ([0.0; 7], [0.0; 7], [0.0; 7]);
        jx[0] = 1.0;
        jz[1] = 1.0;
        for k in [2, hip] {
            jx[k] = m.thigh_com * e1.0;
            jz[k] = m.thigh_com * e1.1;
            jw[k] = 1.0;
        }
        add(m.thigh_mass, m.thigh_inertia, jx, jz, jw);
        // shank COM = hip + L1 d(a1) + c2 d(a2)
        let (mut jx, mut jz, mut jw) = ([0.0; 7], [0.0; 7], [0.0; 7]);
        jx[0] = 1.0;
        jz[1] = 1.0;
        for k in [2, hip] {
            jx[k] = m.thigh_length * e1.0 + m.shank_com * e2.0;
            jz[k] = m.thigh_length * e1.1 + m.shank_com * e2.1;
            jw[k] = 1.0;
        }
        jx[knee] = m.shank_com * e2.0;
        jz[knee] = m.shank_com * e2.1;
        jw[knee] = 1.0;
        add(m.shank_mass, m.shank_inertia, jx, jz, jw);
    }
    mm
}

/// M^-1 by Cholesky (M is symmetric positive definite for positive masses and inertias).
pub fn inverse(mm: &[[f64; 7]; 7]) -> [[f64; 7]; 7] {
    let mut l = [[0.0; 7]; 7];
    for i in 0..7 {
        for j in 0..=i {
            let s: f64 = mm[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            l[i][j] = if i == j { s.sqrt() } else { s / l[j][j] };
        }
    }
    let mut inv = [[0.0; 7]; 7];
    for col in 0..7 {
        // solve L y = e_col, then L^T x = y
        let mut y = [0.0; 7];
        for i in 0..7 {
            let e = if i == col { 1.0 } else { 0.0 };
            y[i] = (e - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
        }
        let mut x = [0.0; 7];
        for i in (0..7).rev() {
            x[i] = (y[i] - (i + 1..7).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
        }
        for i in 0..7 {
            inv[i][col] = x[i];
        }
    }
    inv
}

/// The smallest effective joint inertia and where it occurs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaBound {
    /// kg m^2: min over joints j and postures of 1 / (M^-1)_jj.
    pub i_min: f64,
    /// The joint (3..=6: hip l, hip r, knee l, knee r) and posture at which it occurs.
    pub joint: usize,
    pub posture: [f64; 7],
    /// N m s/rad: I_min / dt rounded down to [`SIGNIFICANT_DIGITS`] significant digits.
    pub c_max: f64,
}

/// I_min over a grid of [`GRID`] points per joint across the joint ranges (pitch does not
/// matter: turning the whole body changes no effective inertia).
pub fn inertia_bound(m: &BipedModel) -> InertiaBound {
    inertia_bound_on(m, GRID)
}

/// [`inertia_bound`] on a grid of `n` points per joint.
pub fn inertia_bound_on(m: &BipedModel, n: usize) -> InertiaBound {
    let at = |lo: f64, hi: f64, k: usize| lo + (hi - lo) * k as f64 / (n - 1).max(1) as f64;
    let mut best = InertiaBound {
        i_min: f64::INFINITY,
        joint: 3,
        posture: [0.0; 7],
        c_max: 0.0,
    };
    for a in 0..n {
        for b in 0..n {
            for c in 0..n {
                for d in 0..n {
                    let q = [
                        0.0,
                        1.0,
                        0.0,
                        at(m.hip_min, m.hip_max, a),
                        at(m.hip_min, m.hip_max, b),
                        at(m.knee_min, m.knee_max, c),
                        at(m.knee_min, m.knee_max, d),
                    ];
                    let inv = inverse(&mass_matrix(m, &q));
                    for j in 3..7 {
                        let i_eff = 1.0 / inv[j][j];
                        if i_eff < best.i_min {
                            best = InertiaBound {
                                i_min: i_eff,
                                joint: j,
                                posture: q,
                                c_max: 0.0,
                            };
                        }
                    }
                }
            }
        }
    }
    best.c_max = round_down_significant(best.i_min / m.dt);
    best
}
