//! The planar biped (docs/model.md section 1): a 7-DOF floating-base tree (trunk; two thighs; two shanks with
//! point feet), torsional-spring joints with one-sided stops, penalty contacts with anchored
//! Coulomb friction, semi-implicit Euler at a fixed step.
//!
//! Dynamics are exact for the tree: M(q) qdd = Q(q, qd), with M assembled from the bodies'
//! Jacobians and solved by eliminating each leg (a 2x2 block) into the base (a 3x3 Schur
//! complement solved by LDL^T). Because every absolute angle is linear in q, the Jacobian of
//! each body's angle is constant and the only velocity-product terms are the centripetal
//! accelerations of the centres of mass.
//!
//! Notation: `d(a) = (sin a, -cos a)` is the unit vector down a segment whose absolute angle
//! is `a` (a = 0 hangs straight down); `e(a) = (cos a, sin a) = d'(a)`; `e'(a) = -d(a)`.

pub mod inertia;
pub mod model;
pub mod validate;

use crate::lane::Lane;
use crate::math::{sin_cos, SinCos};
use model::{BipedModel, FallHeight};

/// Index of each generalised coordinate in `q` / `qd`.
pub const X: usize = 0;
pub const Z: usize = 1;
pub const PITCH: usize = 2;
pub const HIP_L: usize = 3;
pub const HIP_R: usize = 4;
pub const KNEE_L: usize = 5;
pub const KNEE_R: usize = 6;
pub const COORD_NAMES: [&str; 7] = ["x", "z", "pitch", "hip_l", "hip_r", "knee_l", "knee_r"];

/// Lane status values stored in [`BipedLanes::status`].
pub const RUNNING: f64 = 0.0;
pub const FELL: f64 = 1.0;
pub const EXPLODED: f64 = 2.0;

/// The model constants splatted into lanes, plus derived quantities; built once per batch.
#[derive(Clone, Copy, Debug)]
pub struct Consts<L> {
    pub m_trunk: L,    // kg
    pub c_trunk: L,    // m, trunk COM above hip
    pub i_trunk: L,    // kg m^2
    pub len_thigh: L,  // m
    pub m_thigh: L,    // kg
    pub c_thigh: L,    // m
    pub i_thigh: L,    // kg m^2
    pub len_shank: L,  // m
    pub m_shank: L,    // kg
    pub c_shank: L,    // m
    pub i_shank: L,    // kg m^2
    pub m_total: L,    // kg
    pub k_hip: L,      // N m/rad
    pub b_hip: L,      // N m s/rad
    pub k_knee: L,     // N m/rad
    pub hip_limit: L,  // N m, saturation of the hip spring-damper torque
    pub knee_limit: L, // N m, saturation of the knee spring-damper torque
    pub b_knee: L,     // N m s/rad
    pub k_stop: L,     // N m/rad
    pub b_stop: L,     // N m s/rad
    pub hip_min: L,    // rad
    pub hip_max: L,    // rad
    pub knee_min: L,   // rad
    pub knee_max: L,   // rad
    pub b_ground: L,   // N s/m
    pub k_fric: L,     // N/m
    pub b_fric: L,     // N s/m
    pub inv_k_fric: L, // m/N
    pub gravity: L,    // m/s^2
    pub dt: L,         // s
    pub max_speed: L,  // m/s or rad/s
    /// Constant parts of the leg blocks of M: m1 c1^2 + I1 + I2 + m2 (L1^2 + c2^2), etc.
    pub leg_hh_const: L, // kg m^2
    pub m2_l1_c2: L,   // kg m^2 (m2 L1 c2)
    pub leg_kk: L,     // kg m^2 (m2 c2^2 + I2)
    pub trunk_pp: L,   // kg m^2 (mt ct^2 + It)
    /// false: no contact forces at all (flight tests).
    pub ground: bool,
}

impl<L: Lane> Consts<L> {
    pub fn new(m: &BipedModel, ground: bool) -> Self {
        let s = L::splat;
        let (l1, c2, m2) = (m.thigh_length, m.shank_com, m.shank_mass);
        Consts {
            m_trunk: s(m.trunk_mass),
            c_trunk: s(m.trunk_com),
            i_trunk: s(m.trunk_inertia),
            len_thigh: s(l1),
            m_thigh: s(m.thigh_mass),
            c_thigh: s(m.thigh_com),
            i_thigh: s(m.thigh_inertia),
            len_shank: s(m.shank_length),
            m_shank: s(m2),
            c_shank: s(c2),
            i_shank: s(m.shank_inertia),
            m_total: s(m.total_mass()),
            k_hip: s(m.hip_stiffness),
            b_hip: s(m.hip_damping),
            k_knee: s(m.knee_stiffness),
            hip_limit: s(m.hip_torque_limit),
            knee_limit: s(m.knee_torque_limit),
            b_knee: s(m.knee_damping),
            k_stop: s(m.stop_stiffness),
            b_stop: s(m.stop_damping),
            hip_min: s(m.hip_min),
            hip_max: s(m.hip_max),
            knee_min: s(m.knee_min),
            knee_max: s(m.knee_max),
            b_ground: s(m.ground_damping),
            k_fric: s(m.friction_stiffness),
            b_fric: s(m.friction_damping),
            inv_k_fric: s(1.0 / m.friction_stiffness),
            gravity: s(m.gravity),
            dt: s(m.dt),
            max_speed: s(m.max_speed),
            leg_hh_const: s(m.thigh_mass * m.thigh_com * m.thigh_com
                + m.thigh_inertia
                + m.shank_inertia
                + m2 * (l1 * l1 + c2 * c2)),
            m2_l1_c2: s(m2 * l1 * c2),
            leg_kk: s(m2 * c2 * c2 + m.shank_inertia),
            trunk_pp: s(m.trunk_mass * m.trunk_com * m.trunk_com + m.trunk_inertia),
            ground,
        }
    }
}

/// The state of `L::WIDTH` bipeds (one chunk of a batch; MuJoCo's mjData). Every field is
/// one lane vector; `#[repr(C)]` and all-`L` fields let a batch move single lanes around.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct BipedLanes<L> {
    pub q: [L; 7],        // [coord]: m (x, z of the hip joint), rad (pitch, hips, knees)
    pub qd: [L; 7],       // [coord]: m/s, rad/s
    pub anchor: [L; 2],   // [foot l, r]: m, x of the friction anchor on the ground
    pub touching: [L; 2], // [foot l, r]: 1 if in contact at the last substep, else 0
    pub rest: [L; 4],     // [hip l, hip r, knee l, knee r]: rad, spring rest angles
    pub origin: [L; 3],   // [hip, foot l, foot r]: m, x at the start of the trial
    pub status: L,        // RUNNING / FELL / EXPLODED, latched at the first end
    pub progress: L, // m, min forward displacement (docs/model.md section 4), frozen once ended
    pub t_end: L,    // s, trial time of the end (or of the last check while running)
    pub clock: L,    // s, trial time of this lane (lanes of a chunk may start at different times)
    /// The lane's own simulation: the constants that evaluation under variation (docs/model.md
    /// section 13) changes from lane to lane, so that the five trials of an evaluation share a
    /// chunk; set by [`BipedLanes::standing`] from the lane's model, never by a step.
    pub sim: LaneSimulation<L>,
}

/// The per-lane constants of [`BipedLanes::sim`]: the ground's stiffness and friction and the
/// fall heights, which follow from the ground's static compression.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct LaneSimulation<L> {
    pub k_ground: L,   // N/m, normal contact spring
    pub mu: L,         // 1, Coulomb friction coefficient
    pub fall_com_z: L, // m, COM height below which the biped has fallen (-inf: not watched)
    pub fall_hip_z: L, // m, hip height below which the biped has fallen (-inf: not watched)
}

impl<L: Lane> LaneSimulation<L> {
    pub fn new(m: &BipedModel) -> Self {
        let s = L::splat;
        LaneSimulation {
            k_ground: s(m.ground_stiffness),
            mu: s(m.friction_mu),
            fall_com_z: match m.fall_height {
                FallHeight::Com => s(m.fall_fraction * m.standing_com_height()),
                FallHeight::Hip => s(f64::NEG_INFINITY),
            },
            fall_hip_z: match m.fall_height {
                FallHeight::Com => s(f64::NEG_INFINITY),
                FallHeight::Hip => s(m.fall_fraction * m.standing_hip_height()),
            },
        }
    }
}

/// Positions of the points a user or a sensor needs, for one chunk.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<L> {
    pub foot_x: [L; 2], // m
    pub foot_z: [L; 2], // m
    pub knee_z: [L; 2], // m
    pub com_z: L,       // m, whole-body centre of mass height
}

/// Sines and cosines of the five absolute segment angles.
#[derive(Clone, Copy)]
struct Trig<L> {
    trunk: (L, L), // (sin, cos) of pitch
    thigh: [(L, L); 2],
    shank: [(L, L); 2],
}

#[inline(always)]
fn trig<L: SinCos>(q: &[L; 7]) -> Trig<L> {
    let thigh_l = q[PITCH] + q[HIP_L];
    let thigh_r = q[PITCH] + q[HIP_R];
    Trig {
        trunk: sin_cos(q[PITCH]),
        thigh: [sin_cos(thigh_l), sin_cos(thigh_r)],
        shank: [sin_cos(thigh_l + q[KNEE_L]), sin_cos(thigh_r + q[KNEE_R])],
    }
}

#[inline(always)]
fn kinematics_from<L: Lane>(c: &Consts<L>, q: &[L; 7], t: &Trig<L>) -> Kinematics<L> {
    let (x, z) = (q[X], q[Z]);
    let mut foot_x = [x; 2];
    let mut foot_z = [z; 2];
    let mut knee_z = [z; 2];
    // COM height: sum of m_b z_b / M (trunk COM at +c_t along the trunk axis).
    let mut mz = c.m_trunk * (z + c.c_trunk * t.trunk.1);
    for leg in 0..2 {
        let (s1, c1) = t.thigh[leg];
        let (s2, c2) = t.shank[leg];
        foot_x[leg] = x + c.len_thigh * s1 + c.len_shank * s2;
        knee_z[leg] = z - c.len_thigh * c1;
        foot_z[leg] = knee_z[leg] - c.len_shank * c2;
        mz +=
            c.m_thigh * (z - c.c_thigh * c1) + c.m_shank * (z - c.len_thigh * c1 - c.c_shank * c2);
    }
    Kinematics {
        foot_x,
        foot_z,
        knee_z,
        com_z: mz / c.m_total,
    }
}

/// Feet and COM of a chunk (outside the hot loop: sensors, output, checks).
pub fn kinematics<L: SinCos>(c: &Consts<L>, b: &BipedLanes<L>) -> Kinematics<L> {
    kinematics_from(c, &b.q, &trig(&b.q))
}

/// The actuator of a joint (docs/model.md section 1): a torsional spring-damper toward `rest`, saturating at
/// +/- `limit` (the passive stops are not limited).
#[inline(always)]
pub fn actuator_torque<L: Lane>(k: L, b: L, limit: L, rest: L, th: L, thd: L) -> L {
    (k * (rest - th) - b * thd).clamp(-limit, limit)
}

/// Spring-damper torque toward `rest`, plus the one-sided stops: tau_stop = max(0, k delta +
/// c d(delta)/dt) with delta the penetration past a stop (docs/model.md section 1).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn joint_torque<L: Lane>(
    c: &Consts<L>,
    k: L,
    b: L,
    limit: L,
    rest: L,
    th: L,
    thd: L,
    lo: L,
    hi: L,
) -> L {
    let spring = actuator_torque(k, b, limit, rest, th, thd);
    let below = (c.k_stop * (lo - th) - c.b_stop * thd).max(L::zero());
    let above = (c.k_stop * (th - hi) + c.b_stop * thd).max(L::zero());
    spring + L::select(th.lt(lo), below, L::zero()) - L::select(th.gt(hi), above, L::zero())
}

/// End-of-trial checks on the current state (docs/model.md section 4): latch status, progress and t_end.
#[inline(always)]
fn check<L: Lane>(c: &Consts<L>, b: &mut BipedLanes<L>, k: &Kinematics<L>) {
    let mut sum = L::zero();
    let mut fast = b.qd[0].abs().gt(c.max_speed);
    for i in 0..7 {
        sum += b.q[i] + b.qd[i];
        fast = L::or(fast, b.qd[i].abs().gt(c.max_speed));
    }
    let exploded = L::or(L::not(sum.is_finite()), fast);
    // docs/model.md section 4: below the fall height, or a knee or the hip joint on the ground (only the feet
    // are contact points, so a knee would otherwise sink through the ground)
    let zero = L::zero();
    let low = L::or(k.com_z.lt(b.sim.fall_com_z), b.q[Z].lt(b.sim.fall_hip_z));
    let grounded = L::or(
        L::not(b.q[Z].gt(zero)),
        L::or(L::not(k.knee_z[0].gt(zero)), L::not(k.knee_z[1].gt(zero))),
    );
    let fell = L::or(low, grounded);
    let progress = (k.foot_x[0] - b.origin[1])
        .min(k.foot_x[1] - b.origin[2])
        .min(b.q[X] - b.origin[0]);
    let running = b.status.lt(L::splat(0.5));
    b.progress = L::select(
        running,
        L::select(exploded, L::zero(), progress),
        b.progress,
    );
    b.t_end = L::select(running, b.clock, b.t_end);
    let new_status = L::select(
        exploded,
        L::splat(EXPLODED),
        L::select(fell, L::splat(FELL), L::zero()),
    );
    b.status = L::select(running, new_status, b.status);
}

/// Check the current state without stepping (call once after the last substep of a trial).
pub fn observe<L: SinCos>(c: &Consts<L>, b: &mut BipedLanes<L>) {
    let k = kinematics(c, b);
    check(c, b, &k);
}

/// One leg's share of the equations of motion at a substep (docs/model.md section 1): its
/// generalised forces and its blocks of the mass matrix.
struct LegTerms<L> {
    /// Force on the base (x, z) and the leg's pitch torque, from its bodies and its foot.
    base_force: (L, L),
    q_pitch: L,
    /// Q_h, Q_k: the generalised forces of the hip and knee coordinates.
    q: [L; 2],
    /// B_xh, B_zh, B_ph (= D_hh), B_xk, B_zk, B_pk (= D_hk): the base-leg coupling block.
    b: [L; 6],
    /// D_hh, D_hk, D_kk: the leg's own 2x2 block.
    d: [L; 3],
}

/// The base's equations after eliminating both legs (the Schur complement S = A - sum B
/// D^-1 B^T, symmetric, and r = Q_base - sum B D^-1 Q_leg), accumulated leg by leg.
struct Reduced<L> {
    s_xx: L,
    s_zz: L,
    s_xz: L,
    s_xp: L,
    s_zp: L,
    s_pp: L,
    r: [L; 3],
}

/// Stage 1, the foot (docs/model.md section 1, point-foot penalty contact): the normal
/// spring-damper and the anchored tangential spring capped by friction. Updates the leg's
/// anchor and touching flag; returns the ground's force on the foot.
#[inline(always)]
fn contact_force<L: SinCos>(
    c: &Consts<L>,
    b: &mut BipedLanes<L>,
    leg: usize,
    foot: (L, L),
    foot_velocity: (L, L),
) -> (L, L) {
    let zero = L::zero();
    if !c.ground {
        return (zero, zero);
    }
    let ((fx, fz), (fvx, fvz)) = (foot, foot_velocity);
    let pen = -fz;
    let touching = pen.gt(zero);
    let was = b.touching[leg].gt(L::splat(0.5));
    // Anchor placed where the foot touched down; reset (re-placed) on a new contact.
    let anchor = L::select(L::and(touching, L::not(was)), fx, b.anchor[leg]);
    let normal = (b.sim.k_ground * pen - c.b_ground * fvz).max(zero);
    let trial = -(c.k_fric * (fx - anchor)) - c.b_fric * fvx;
    let cap = b.sim.mu * normal;
    let tangential = trial.clamp(-cap, cap);
    // When capped, the anchor slides so the spring alone gives the capped force.
    let slid = L::select(trial.abs().gt(cap), fx + tangential * c.inv_k_fric, anchor);
    b.anchor[leg] = L::select(touching, slid, fx);
    b.touching[leg] = L::from_mask(touching);
    (
        L::select(touching, tangential, zero),
        L::select(touching, normal, zero),
    )
}

/// Stage 2, one leg: the foot's contact, the joint torques (torsional springs toward the
/// rest angles, plus stops), gravity minus the centripetal accelerations of the thigh and
/// shank, their Jacobians, and so the leg's generalised forces and mass-matrix blocks.
#[inline(always)]
fn leg_terms<L: SinCos>(
    c: &Consts<L>,
    b: &mut BipedLanes<L>,
    t: &Trig<L>,
    kin: &Kinematics<L>,
    leg: usize,
) -> LegTerms<L> {
    let g = c.gravity;
    let wp = b.qd[PITCH];
    let (hip, knee) = (HIP_L + leg, KNEE_L + leg);
    let (s1, c1) = t.thigh[leg];
    let (s2, c2) = t.shank[leg];
    let w1 = wp + b.qd[hip];
    let w2 = w1 + b.qd[knee];
    let (e1, e2) = ((c1, s1), (c2, s2)); // e(a) of thigh and shank
    let (d1, d2) = ((s1, -c1), (s2, -c2)); // d(a)

    let fvx = b.qd[X] + c.len_thigh * e1.0 * w1 + c.len_shank * e2.0 * w2;
    let fvz = b.qd[Z] + c.len_thigh * e1.1 * w1 + c.len_shank * e2.1 * w2;
    let (f_fx, f_fz) = contact_force(c, b, leg, (kin.foot_x[leg], kin.foot_z[leg]), (fvx, fvz));

    let tau_hip = joint_torque(
        c,
        c.k_hip,
        c.b_hip,
        c.hip_limit,
        b.rest[leg],
        b.q[hip],
        b.qd[hip],
        c.hip_min,
        c.hip_max,
    );
    let tau_knee = joint_torque(
        c,
        c.k_knee,
        c.b_knee,
        c.knee_limit,
        b.rest[2 + leg],
        b.q[knee],
        b.qd[knee],
        c.knee_min,
        c.knee_max,
    );

    // body forces: gravity minus the centripetal (velocity-product) accelerations
    // thigh COM = hip + c1 d1: a0 = -c1 d1 w1^2
    let cen1 = c.c_thigh * w1 * w1;
    let f1 = (c.m_thigh * (cen1 * d1.0), c.m_thigh * (cen1 * d1.1 - g));
    // shank COM = hip + L1 d1 + c2 d2: a0 = -L1 d1 w1^2 - c2 d2 w2^2
    let cen_l1 = c.len_thigh * w1 * w1;
    let cen2 = c.c_shank * w2 * w2;
    let f2 = (
        c.m_shank * (cen_l1 * d1.0 + cen2 * d2.0),
        c.m_shank * (cen_l1 * d1.1 + cen2 * d2.1 - g),
    );

    // Jacobians: d(point)/d(pitch) = d(point)/d(hip); d/d(knee)
    let j1 = (c.c_thigh * e1.0, c.c_thigh * e1.1); // thigh COM
    let u = (
        c.len_thigh * e1.0 + c.c_shank * e2.0,
        c.len_thigh * e1.1 + c.c_shank * e2.1,
    ); // shank COM
    let w = (c.c_shank * e2.0, c.c_shank * e2.1); // shank COM, knee
    let uf = (
        c.len_thigh * e1.0 + c.len_shank * e2.0,
        c.len_thigh * e1.1 + c.len_shank * e2.1,
    ); // foot
    let wf = (c.len_shank * e2.0, c.len_shank * e2.1); // foot, knee

    // generalised forces Q = sum_b J_b^T F_b + joint torques
    let base_force = (f1.0 + f2.0 + f_fx, f1.1 + f2.1 + f_fz);
    let q_pitch = j1.0 * f1.0 + j1.1 * f1.1 + u.0 * f2.0 + u.1 * f2.1 + uf.0 * f_fx + uf.1 * f_fz;
    let q_h = q_pitch + tau_hip; // hip torque is internal to pitch (acts on trunk and thigh)
    let q_k = w.0 * f2.0 + w.1 * f2.1 + wf.0 * f_fx + wf.1 * f_fz + tau_knee;

    // mass-matrix blocks
    let cos_knee = e1.0 * e2.0 + e1.1 * e2.1;
    let d_hh = c.leg_hh_const + L::splat(2.0) * c.m2_l1_c2 * cos_knee;
    let d_hk = c.leg_kk + c.m2_l1_c2 * cos_knee;
    let d_kk = c.leg_kk;
    let b_xh = c.m_thigh * j1.0 + c.m_shank * u.0;
    let b_zh = c.m_thigh * j1.1 + c.m_shank * u.1;
    let b_xk = c.m_shank * w.0;
    let b_zk = c.m_shank * w.1;
    LegTerms {
        base_force,
        q_pitch,
        q: [q_h, q_k],
        b: [b_xh, b_zh, d_hh, b_xk, b_zk, d_hk],
        d: [d_hh, d_hk, d_kk],
    }
}

/// Stage 3, eliminate a leg: X = B D^-1 (D is 2x2, positive definite), S -= X B^T,
/// r -= X Q_leg. Returns D^-1 (hh, hk, kk) for the back substitution.
#[inline(always)]
fn eliminate_leg<L: Lane>(leg: &LegTerms<L>, red: &mut Reduced<L>) -> [L; 3] {
    let zero = L::zero();
    let [d_hh, d_hk, d_kk] = leg.d;
    let inv_det = L::one() / (d_hh * d_kk - d_hk * d_hk);
    let (i_hh, i_hk, i_kk) = (d_kk * inv_det, -(d_hk * inv_det), d_hh * inv_det);
    let bh = [leg.b[0], leg.b[1], leg.b[2]];
    let bk = [leg.b[3], leg.b[4], leg.b[5]];
    let [q_h, q_k] = leg.q;
    let mut x = [zero; 6];
    for r in 0..3 {
        x[r] = bh[r] * i_hh + bk[r] * i_hk;
        x[3 + r] = bh[r] * i_hk + bk[r] * i_kk;
    }
    red.s_xx -= x[0] * bh[0] + x[3] * bk[0];
    red.s_zz -= x[1] * bh[1] + x[4] * bk[1];
    red.s_xz -= x[0] * bh[1] + x[3] * bk[1];
    red.s_xp -= x[0] * bh[2] + x[3] * bk[2];
    red.s_zp -= x[1] * bh[2] + x[4] * bk[2];
    red.s_pp -= x[2] * bh[2] + x[5] * bk[2];
    red.r[0] -= x[0] * q_h + x[3] * q_k;
    red.r[1] -= x[1] * q_h + x[4] * q_k;
    red.r[2] -= x[2] * q_h + x[5] * q_k;
    [i_hh, i_hk, i_kk]
}

/// Stage 4, the base accelerations (x, z, pitch): S a = r by LDL^T (S is 3x3 symmetric
/// positive definite).
#[inline(always)]
fn solve_base<L: Lane>(red: &Reduced<L>) -> [L; 3] {
    let d0 = red.s_xx;
    let inv_d0 = L::one() / d0;
    let l10 = red.s_xz * inv_d0;
    let l20 = red.s_xp * inv_d0;
    let d1 = red.s_zz - l10 * red.s_xz;
    let inv_d1 = L::one() / d1;
    let l21 = (red.s_zp - l20 * red.s_xz) * inv_d1;
    let d2 = red.s_pp - l20 * red.s_xp - l21 * (red.s_zp - l20 * red.s_xz);
    let y0 = red.r[0];
    let y1 = red.r[1] - l10 * y0;
    let y2 = red.r[2] - l20 * y0 - l21 * y1;
    let acc_p = y2 / d2;
    let acc_z = y1 * inv_d1 - l21 * acc_p;
    let acc_x = y0 * inv_d0 - l10 * acc_z - l20 * acc_p;
    [acc_x, acc_z, acc_p]
}

/// Stage 5, a leg's accelerations by back substitution: D qdd_leg = Q_leg - B^T qdd_base.
#[inline(always)]
fn leg_accelerations<L: Lane>(bm: &[L; 6], q: &[L; 2], d_inv: &[L; 3], base: &[L; 3]) -> (L, L) {
    let [acc_x, acc_z, acc_p] = *base;
    let rh = q[0] - (bm[0] * acc_x + bm[1] * acc_z + bm[2] * acc_p);
    let rk = q[1] - (bm[3] * acc_x + bm[4] * acc_z + bm[5] * acc_p);
    (d_inv[0] * rh + d_inv[1] * rk, d_inv[1] * rh + d_inv[2] * rk)
}

/// One physics substep for one chunk (docs/model.md section 1): checks the state it starts
/// from (the state after the previous substep), then the trunk's terms, each leg's terms
/// eliminated into the base's equations, the base solved, the legs back-substituted, and
/// semi-implicit Euler. Never allocates.
#[inline(always)]
pub fn substep<L: SinCos>(c: &Consts<L>, b: &mut BipedLanes<L>) {
    let t = trig(&b.q);
    let kin = kinematics_from(c, &b.q, &t);
    check(c, b, &kin);

    let zero = L::zero();
    let (sp, cp) = t.trunk;
    let wp = b.qd[PITCH];
    let g = c.gravity;

    // Trunk: COM at hip - c_t d(p); force = m_t (gravity - centripetal c_t d(p) wp^2).
    let trunk_cen = c.c_trunk * wp * wp;
    let f_trunk = (
        c.m_trunk * (-(trunk_cen * sp)),
        c.m_trunk * (trunk_cen * cp - g),
    );
    // Jacobian of the trunk COM w.r.t. pitch: -c_t e(p).
    let jp_trunk = (-(c.c_trunk * cp), -(c.c_trunk * sp));

    let mut q_x = f_trunk.0;
    let mut q_z = f_trunk.1;
    let mut q_p = jp_trunk.0 * f_trunk.0 + jp_trunk.1 * f_trunk.1;
    // Base block A of M (x, z, pitch); A_xx = A_zz = M, A_xz = 0.
    let mut a_xp = c.m_trunk * jp_trunk.0;
    let mut a_zp = c.m_trunk * jp_trunk.1;
    let mut a_pp = c.trunk_pp;
    let mut red = Reduced {
        s_xx: c.m_total,
        s_zz: c.m_total,
        s_xz: zero,
        s_xp: zero,
        s_zp: zero,
        s_pp: zero,
        r: [zero; 3],
    };

    // each leg's terms, eliminated at once (only what the back substitution needs is kept)
    let mut coupling = [[zero; 6]; 2];
    let mut leg_q = [[zero; 2]; 2];
    let mut d_inv = [[zero; 3]; 2];
    for leg in 0..2 {
        let terms = leg_terms(c, b, &t, &kin, leg);
        q_x += terms.base_force.0;
        q_z += terms.base_force.1;
        q_p += terms.q_pitch;
        a_xp += terms.b[0];
        a_zp += terms.b[1];
        a_pp += terms.d[0];
        d_inv[leg] = eliminate_leg(&terms, &mut red);
        coupling[leg] = terms.b;
        leg_q[leg] = terms.q;
    }
    red.s_xp += a_xp;
    red.s_zp += a_zp;
    red.s_pp += a_pp;
    red.r[0] += q_x;
    red.r[1] += q_z;
    red.r[2] += q_p;

    let base = solve_base(&red);
    let mut acc = [base[0], base[1], base[2], zero, zero, zero, zero];
    for leg in 0..2 {
        (acc[HIP_L + leg], acc[KNEE_L + leg]) =
            leg_accelerations(&coupling[leg], &leg_q[leg], &d_inv[leg], &base);
    }

    // semi-implicit Euler: velocities first, then positions with the new velocities
    for i in 0..7 {
        b.qd[i] += c.dt * acc[i];
        b.q[i] += c.dt * b.qd[i];
    }
    b.clock += c.dt;
}

/// Advance a chunk by `n` substeps.
#[inline(never)]
pub fn substeps<L: SinCos>(c: &Consts<L>, b: &mut BipedLanes<L>, n: usize) {
    for _ in 0..n {
        substep(c, b);
    }
}

impl<L: Lane> BipedLanes<L> {
    /// The standing state of docs/model.md section 1 in every lane: at rest, upright, straight vertical legs,
    /// feet on the ground under the hip at the static compression.
    pub fn standing(m: &BipedModel) -> Self {
        let z = L::zero();
        let mut q = [z; 7];
        q[Z] = L::splat(m.standing_hip_height());
        let ground_contact = if m.static_compression() > 0.0 {
            L::one()
        } else {
            z
        };
        BipedLanes {
            q,
            qd: [z; 7],
            anchor: [z; 2],
            touching: [ground_contact; 2],
            rest: [z; 4],
            origin: [z; 3],
            status: L::splat(RUNNING),
            progress: z,
            t_end: z,
            clock: z,
            sim: LaneSimulation::new(m),
        }
    }

    /// Start a trial from the current positions: origins at the current hip and feet, anchors
    /// at the feet, touching flags from the current penetration.
    pub fn start_trial(&mut self, c: &Consts<L>)
    where
        L: SinCos,
    {
        let k = kinematics(c, self);
        self.origin = [self.q[X], k.foot_x[0], k.foot_x[1]];
        self.anchor = k.foot_x;
        for leg in 0..2 {
            let on = L::from_mask(k.foot_z[leg].lt(L::zero()));
            self.touching[leg] = if c.ground { on } else { L::zero() };
        }
        self.status = L::splat(RUNNING);
        self.progress = L::zero();
        self.t_end = L::zero();
        self.clock = L::zero();
    }

    /// All fields as one slice of lane vectors.
    pub fn as_lanes(&self) -> &[L] {
        let n = core::mem::size_of::<Self>() / core::mem::size_of::<L>();
        // SAFETY: #[repr(C)] struct whose fields are all arrays of L or L: no padding.
        unsafe { core::slice::from_raw_parts(self as *const Self as *const L, n) }
    }
}

/// Kinetic and gravitational potential energy (J) of each lane; springs excluded.
pub fn energy<L: SinCos>(c: &Consts<L>, b: &BipedLanes<L>) -> (L, L) {
    let t = trig(&b.q);
    let (xd, zd, wp) = (b.qd[X], b.qd[Z], b.qd[PITCH]);
    let half = L::splat(0.5);
    let (sp, cp) = t.trunk;
    // trunk COM velocity = hip velocity - c_t e(p) wp
    let vtx = xd - c.c_trunk * cp * wp;
    let vtz = zd - c.c_trunk * sp * wp;
    let mut ke = half * (c.m_trunk * (vtx * vtx + vtz * vtz) + c.i_trunk * wp * wp);
    let mut pe = c.m_trunk * c.gravity * (b.q[Z] + c.c_trunk * cp);
    for leg in 0..2 {
        let (s1, c1) = t.thigh[leg];
        let (s2, c2) = t.shank[leg];
        let w1 = wp + b.qd[HIP_L + leg];
        let w2 = w1 + b.qd[KNEE_L + leg];
        let v1x = xd + c.c_thigh * c1 * w1;
        let v1z = zd + c.c_thigh * s1 * w1;
        let v2x = xd + c.len_thigh * c1 * w1 + c.c_shank * c2 * w2;
        let v2z = zd + c.len_thigh * s1 * w1 + c.c_shank * s2 * w2;
        ke += half * (c.m_thigh * (v1x * v1x + v1z * v1z) + c.i_thigh * w1 * w1);
        ke += half * (c.m_shank * (v2x * v2x + v2z * v2z) + c.i_shank * w2 * w2);
        pe += c.gravity
            * (c.m_thigh * (b.q[Z] - c.c_thigh * c1)
                + c.m_shank * (b.q[Z] - c.len_thigh * c1 - c.c_shank * c2));
    }
    (ke, pe)
}

/// A batch of chunks viewed as one flat slice of lane vectors (stride [`lanes_per_chunk`]).
pub fn flat_mut<L: Lane>(chunks: &mut [BipedLanes<L>]) -> &mut [L] {
    let n = chunks.len() * lanes_per_chunk::<L>();
    // SAFETY: BipedLanes<L> is #[repr(C)] of L only, so a slice of them is a slice of L.
    unsafe { core::slice::from_raw_parts_mut(chunks.as_mut_ptr() as *mut L, n) }
}

/// Lane vectors in one [`BipedLanes`].
pub const fn lanes_per_chunk<L>() -> usize {
    core::mem::size_of::<BipedLanes<L>>() / core::mem::size_of::<L>()
}
