//! Physics invariants of the biped integrator, as docs/model.md section 1 defines its validation.

use faer::prelude::Solve;
use gaswalk::kernels::biped::model::BipedModel;
use gaswalk::kernels::biped::{self, BipedLanes, Consts, FELL, RUNNING};
use gaswalk::kernels::{Lane, SinCos};
use gaswalk::simulate::{run, Sample, Scenario};
use wide::{f32x16, f32x8};

fn flight_scenario(dt: f64) -> Scenario {
    let mut sc = Scenario {
        duration_s: 1.0,
        ground: false,
        ..Scenario::default()
    };
    sc.model.dt = dt;
    sc.schedule = vec![
        (0.0, [0.5, -0.5, -1.0, -0.2]),
        (0.25, [-0.4, 0.6, -0.3, -1.2]),
        (0.5, [0.8, -0.2, -1.5, 0.0]),
        (0.75, [0.0, 0.0, -0.5, -0.5]),
    ];
    sc
}

const FLIGHT_START: ([f64; 7], [f64; 7]) = (
    [0.0, 2.0, 0.1, 0.3, -0.2, -0.5, -0.1],
    [0.3, 0.0, -0.5, 1.0, -1.0, 0.5, 0.0],
);

/// Hip and both feet, as points in the plane.
fn points(s: &Sample) -> [(f64, f64); 3] {
    [
        (s.q[0], s.q[1]),
        (s.foot[0], s.foot[1]),
        (s.foot[2], s.foot[3]),
    ]
}

/// Largest distance of any of the three points from the reference, over the samples that
/// share a time with the reference (every 25 ms network step).
fn max_position_error(traj: &[Sample], reference: &[Sample]) -> f64 {
    assert_eq!(traj.len(), reference.len());
    let mut worst = 0.0f64;
    for (a, b) in traj.iter().zip(reference) {
        assert!((a.t - b.t).abs() < 1e-9);
        for (p, r) in points(a).iter().zip(points(b)) {
            worst = worst.max(((p.0 - r.0).powi(2) + (p.1 - r.1).powi(2)).sqrt());
        }
    }
    worst
}

#[test]
fn kinetic_energy_is_conserved_without_forces() {
    let mut sc = Scenario {
        duration_s: 2.0,
        ground: false,
        ..Scenario::default()
    };
    for name in [
        "gravity",
        "hip_stiffness",
        "hip_damping",
        "knee_stiffness",
        "knee_damping",
        "stop_stiffness",
        "stop_damping",
    ] {
        sc.model.set(name, 0.0).unwrap();
    }
    sc.model.dt = 1e-4;
    sc.model.network_dt = 1e-4 * 250.0;
    let start = (
        [0.0, 1.0, 0.2, 0.4, -0.3, -0.6, -0.2],
        [0.5, -0.3, 2.0, -3.0, 4.0, 3.5, -2.5],
    );
    let traj = run::<f32>(&sc, &[start], false).remove(0);
    let e0 = traj[0].energy;
    assert!(e0 > 10.0, "the flailing start has kinetic energy ({e0} J)");
    let worst = traj
        .iter()
        .map(|s| ((s.energy - e0) / e0).abs())
        .fold(0.0, f64::max);
    eprintln!("kinetic energy {e0:.3} J; largest relative drift over 2 s: {worst:.2e}");
    assert!(
        worst < 1e-3,
        "kinetic energy drifted by {:.4} % (limit 0.1 %)",
        worst * 100.0
    );
    // The motion is not trivial: the joints really moved.
    let last = traj.last().unwrap();
    assert!((last.q[3] - start.0[3]).abs() > 0.5);
}

#[test]
fn free_fall_matches_g() {
    let mut sc = Scenario {
        duration_s: 0.5,
        ground: false,
        ..Scenario::default()
    };
    sc.initial = Some(([0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 7]));
    let traj = run::<f32>(&sc, &[sc.initial.unwrap()], true).remove(0);
    let dt = sc.model.dt;
    for (n, s) in traj.iter().enumerate() {
        // Semi-implicit Euler under constant g: z_n = z_0 - g dt^2 n (n + 1) / 2.
        let expected = 3.0 - 9.81 * dt * dt * (n * (n + 1)) as f64 / 2.0;
        assert!(
            (s.q[1] - expected).abs() < 2e-5,
            "z at step {n}: {} vs {expected}",
            s.q[1]
        );
        assert_eq!(s.q[0], 0.0);
        assert_eq!(s.q[2], 0.0);
    }
    let last = traj.last().unwrap();
    assert!(
        (last.qd[1] + 9.81 * 0.5).abs() < 1e-4,
        "velocity after 0.5 s: {}",
        last.qd[1]
    );
}

#[test]
fn flight_converges_at_first_order_to_an_f64_reference() {
    let reference = run::<f64>(&flight_scenario(1e-5), &[FLIGHT_START], false).remove(0);
    let err = |dt: f64| {
        max_position_error(
            &run::<f32>(&flight_scenario(dt), &[FLIGHT_START], false)[0],
            &reference,
        )
    };
    // Steps that divide the 25 ms network step, so every run samples the same times.
    let (e1, e05, e025) = (err(0.001), err(0.0005), err(0.00025));
    let (r1, r2) = (e1 / e05, e05 / e025);
    eprintln!("position error: 1 ms {e1:.3e} m, 0.5 ms {e05:.3e} m, 0.25 ms {e025:.3e} m; ratios {r1:.2}, {r2:.2}");
    assert!(
        (1.6..=2.5).contains(&r1),
        "halving 1 ms -> 0.5 ms: ratio {r1}"
    );
    assert!(
        (1.6..=2.5).contains(&r2),
        "halving 0.5 ms -> 0.25 ms: ratio {r2}"
    );
    assert!(
        e1 < 0.01,
        "error at the default 1 ms step: {e1} m (limit 1 cm)"
    );
    // The flight really moves the legs (the reference is not trivially still).
    let last = reference.last().unwrap();
    assert!(last.q[1] < 0.0, "fell under gravity");
    let moved = (3..7)
        .map(|i| (last.q[i] - FLIGHT_START.0[i]).abs())
        .fold(0.0, f64::max);
    assert!(
        moved > 0.2,
        "joints followed the schedule (largest change {moved} rad)"
    );
}

#[test]
fn standing_state_is_an_equilibrium() {
    let sc = Scenario {
        duration_s: 2.0,
        ..Scenario::default()
    };
    let traj = run::<f32>(&sc, &gaswalk::simulate::initial_states(&sc), true).remove(0);
    let s0 = points(&traj[0]);
    for s in &traj {
        for (p, r) in points(s).iter().zip(s0) {
            let d = ((p.0 - r.0).powi(2) + (p.1 - r.1).powi(2)).sqrt();
            assert!(d < 1e-3, "moved {d} m by t = {}", s.t);
        }
        assert_eq!(s.contact, [1.0, 1.0]);
        assert_eq!(s.status, RUNNING);
    }
}

#[test]
fn tilted_biped_falls_and_is_flagged() {
    let model = BipedModel::default();
    let mut sc = Scenario {
        duration_s: 5.0,
        ..Scenario::default()
    };
    let mut q = BipedLanes::<f64>::standing(&model).q;
    q[2] = 0.01; // the whole body tilted backwards about the feet, joints at their rest angles
    sc.initial = Some((q, [0.0; 7]));
    let traj = run::<f32>(&sc, &[sc.initial.unwrap()], false).remove(0);
    let fell_at = traj.iter().find(|s| s.status == FELL).map(|s| s.t);
    let t = fell_at.expect("the tilted biped never fell in 5 s");
    assert!(t > 0.5 && t < 4.0, "fell at {t} s");
    // Before that, it was running and upright enough.
    assert!(traj
        .iter()
        .take_while(|s| s.t < t - 0.3)
        .all(|s| s.status == RUNNING));
}

/// Distinct start states for 16 lanes.
fn varied_starts() -> Vec<([f64; 7], [f64; 7])> {
    let standing = BipedLanes::<f64>::standing(&BipedModel::default()).q;
    (0..16)
        .map(|i| {
            let f = i as f64;
            let mut q = standing;
            q[2] = 0.02 * (f - 8.0) / 8.0;
            q[3] = 0.1 * (f * 0.7).sin();
            q[4] = -0.1 * (f * 0.3).cos();
            q[5] = -0.05 * f / 16.0;
            let qd = [
                0.1 * (f * 1.3).sin(),
                0.0,
                0.2 * (f * 0.9).cos(),
                0.5,
                -0.5,
                0.3 * f / 16.0,
                0.0,
            ];
            (q, qd)
        })
        .collect()
}

#[test]
fn lane_widths_give_bit_identical_trajectories() {
    let mut sc = Scenario {
        duration_s: 1.5,
        ..Scenario::default()
    };
    sc.schedule = vec![
        (0.0, [0.4, -0.3, -0.8, -0.1]),
        (0.6, [-0.3, 0.5, -0.1, -0.9]),
    ];
    let starts = varied_starts();
    let scalar = run::<f32>(&sc, &starts, false);
    let w8 = run::<f32x8>(&sc, &starts, false);
    let w16 = run::<f32x16>(&sc, &starts, false);
    assert_eq!(scalar, w8, "f32 vs f32x8");
    assert_eq!(scalar, w16, "f32 vs f32x16");
    // Lane placement does not matter either: lane 5 alone equals lane 5 in the batch.
    let alone = run::<f32x16>(&sc, &starts[5..6], false);
    let mut expected = scalar[5].clone();
    for s in &mut expected {
        s.lane = 0;
    }
    assert_eq!(alone[0], expected);
    // and the scenario is not trivial: the feet touched down and lifted off.
    assert!(scalar.iter().any(|t| t.iter().any(|s| s.contact[0] == 0.0)));
}

// ---- independent formulation: Lagrangian mass matrix by numerical Jacobians, solved by faer ----

struct Bodies {
    m: [f64; 5],
    inertia: [f64; 5],
}

/// COM positions of trunk, thigh l, shank l, thigh r, shank r, written from the geometry.
fn com_positions(md: &BipedModel, q: &[f64; 7]) -> [(f64, f64); 5] {
    let (x, z, p) = (q[0], q[1], q[2]);
    let leg = |h: f64, k: f64| {
        let a1 = p + h;
        let a2 = a1 + k;
        (
            (x + md.thigh_com * a1.sin(), z - md.thigh_com * a1.cos()),
            (
                x + md.thigh_length * a1.sin() + md.shank_com * a2.sin(),
                z - md.thigh_length * a1.cos() - md.shank_com * a2.cos(),
            ),
        )
    };
    let (tl, sl) = leg(q[3], q[5]);
    let (tr, sr) = leg(q[4], q[6]);
    [
        (x - md.trunk_com * p.sin(), z + md.trunk_com * p.cos()),
        tl,
        sl,
        tr,
        sr,
    ]
}

/// d(angle_b)/dq: constant.
const ANGLE_JAC: [[f64; 7]; 5] = [
    [0., 0., 1., 0., 0., 0., 0.],
    [0., 0., 1., 1., 0., 0., 0.],
    [0., 0., 1., 1., 0., 1., 0.],
    [0., 0., 1., 0., 1., 0., 0.],
    [0., 0., 1., 0., 1., 0., 1.],
];

fn mass_matrix(md: &BipedModel, b: &Bodies, q: &[f64; 7]) -> [[f64; 7]; 7] {
    let h = 1e-5;
    let mut jac = [[[0.0; 7]; 2]; 5];
    for k in 0..7 {
        let (mut qp, mut qm) = (*q, *q);
        qp[k] += h;
        qm[k] -= h;
        let (pp, pm) = (com_positions(md, &qp), com_positions(md, &qm));
        for body in 0..5 {
            jac[body][0][k] = (pp[body].0 - pm[body].0) / (2.0 * h);
            jac[body][1][k] = (pp[body].1 - pm[body].1) / (2.0 * h);
        }
    }
    let mut m = [[0.0; 7]; 7];
    for i in 0..7 {
        for j in 0..7 {
            for body in 0..5 {
                m[i][j] += b.m[body]
                    * (jac[body][0][i] * jac[body][0][j] + jac[body][1][i] * jac[body][1][j])
                    + b.inertia[body] * ANGLE_JAC[body][i] * ANGLE_JAC[body][j];
            }
        }
    }
    m
}

fn independent_accelerations(
    md: &BipedModel,
    q: &[f64; 7],
    qd: &[f64; 7],
    rest: &[f64; 4],
) -> [f64; 7] {
    let b = Bodies {
        m: [
            md.trunk_mass,
            md.thigh_mass,
            md.shank_mass,
            md.thigh_mass,
            md.shank_mass,
        ],
        inertia: [
            md.trunk_inertia,
            md.thigh_inertia,
            md.shank_inertia,
            md.thigh_inertia,
            md.shank_inertia,
        ],
    };
    let m = mass_matrix(md, &b, q);
    // dM/dq_k by central differences (a wider step than M's own: M carries rounding noise)
    let h = 1e-3;
    let mut dm = [[[0.0; 7]; 7]; 7];
    for k in 0..7 {
        let (mut qp, mut qm) = (*q, *q);
        qp[k] += h;
        qm[k] -= h;
        let (mp, mm) = (mass_matrix(md, &b, &qp), mass_matrix(md, &b, &qm));
        for i in 0..7 {
            for j in 0..7 {
                dm[k][i][j] = (mp[i][j] - mm[i][j]) / (2.0 * h);
            }
        }
    }
    let potential = |q: &[f64; 7]| -> f64 {
        com_positions(md, q)
            .iter()
            .zip(b.m)
            .map(|(p, m)| m * md.gravity * p.1)
            .sum()
    };
    let mut rhs = [0.0; 7];
    for i in 0..7 {
        // Lagrange: M qdd + sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k + dV/dq_i = tau_i
        let mut coriolis = 0.0;
        for j in 0..7 {
            for k in 0..7 {
                coriolis += (dm[k][i][j] - 0.5 * dm[i][j][k]) * qd[j] * qd[k];
            }
        }
        let (mut qp, mut qm) = (*q, *q);
        qp[i] += h;
        qm[i] -= h;
        let grav = (potential(&qp) - potential(&qm)) / (2.0 * h);
        rhs[i] = -coriolis - grav;
    }
    // Joint torques (docs/model.md section 1): spring-damper plus one-sided stops.
    let stop = |th: f64, thd: f64, lo: f64, hi: f64| {
        let mut t = 0.0;
        if th < lo {
            t += (md.stop_stiffness * (lo - th) - md.stop_damping * thd).max(0.0);
        }
        if th > hi {
            t -= (md.stop_stiffness * (th - hi) + md.stop_damping * thd).max(0.0);
        }
        t
    };
    for (j, coord) in [3usize, 4, 5, 6].iter().enumerate() {
        let (k, c, lo, hi, limit) = if j < 2 {
            (
                md.hip_stiffness,
                md.hip_damping,
                md.hip_min,
                md.hip_max,
                md.hip_torque_limit,
            )
        } else {
            (
                md.knee_stiffness,
                md.knee_damping,
                md.knee_min,
                md.knee_max,
                md.knee_torque_limit,
            )
        };
        let actuated = (k * (rest[j] - q[*coord]) - c * qd[*coord]).clamp(-limit, limit);
        rhs[*coord] += actuated + stop(q[*coord], qd[*coord], lo, hi);
    }
    let mat = faer::Mat::<f64>::from_fn(7, 7, |i, j| m[i][j]);
    let col = faer::Mat::<f64>::from_fn(7, 1, |i, _| rhs[i]);
    let sol = mat
        .llt(faer::Side::Lower)
        .expect("M is positive definite")
        .solve(&col);
    std::array::from_fn(|i| sol[(i, 0)])
}

fn kernel_accelerations(md: &BipedModel, q: &[f64; 7], qd: &[f64; 7], rest: &[f64; 4]) -> [f64; 7] {
    let mut m1 = md.clone();
    m1.dt = 1.0; // one step of length 1: qd_new - qd = qdd exactly (up to rounding)
    let c = Consts::<f64>::new(&m1, false);
    let mut b = BipedLanes::<f64>::standing(md);
    b.q = *q;
    b.qd = *qd;
    b.rest = *rest;
    biped::substep(&c, &mut b);
    std::array::from_fn(|i| b.qd[i] - qd[i])
}

#[test]
fn accelerations_agree_with_an_independent_lagrangian_formulation() {
    let unlimited = BipedModel::default();
    let mut limited = BipedModel::default();
    limited.set("hip_torque_limit", 60.0).unwrap();
    limited.set("knee_torque_limit", 40.0).unwrap();
    for md in [unlimited, limited] {
        agree_on_random_states(&md);
    }
}

fn agree_on_random_states(md: &BipedModel) {
    let md = md.clone();
    let mut rng = 0x1234_5678_9abc_def0u64;
    let mut uniform = |lo: f64, hi: f64| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        lo + (hi - lo) * ((rng >> 11) as f64 / (1u64 << 53) as f64)
    };
    for case in 0..50 {
        // Some states beyond the joint stops, to exercise them too.
        let q = [
            uniform(-1., 1.),
            uniform(0.5, 2.),
            uniform(-1., 1.),
            uniform(-2.3, 2.3),
            uniform(-2.3, 2.3),
            uniform(-2.0, 0.3),
            uniform(-2.0, 0.3),
        ];
        let qd: [f64; 7] = std::array::from_fn(|_| uniform(-3., 3.));
        let rest: [f64; 4] = std::array::from_fn(|_| uniform(-1.5, 1.5));
        let a = kernel_accelerations(&md, &q, &qd, &rest);
        let b = independent_accelerations(&md, &q, &qd, &rest);
        let scale = b.iter().map(|v| v.abs()).fold(1.0, f64::max);
        for i in 0..7 {
            assert!(
                (a[i] - b[i]).abs() < 1e-6 * scale,
                "case {case}, coordinate {i}: kernel {} vs Lagrangian {}",
                a[i],
                b[i]
            );
        }
    }
}

#[test]
fn f32_lanes_implement_sincos_consistently() {
    // The lanes' own sin/cos agree with the standard library to f32 accuracy.
    for i in -2000..2000 {
        let x = i as f32 * 0.0137;
        let (s, c) = <f32 as SinCos>::sin_cos(x);
        assert!((s as f64 - (x as f64).sin()).abs() < 3e-7, "sin {x}");
        assert!((c as f64 - (x as f64).cos()).abs() < 3e-7, "cos {x}");
        let v = f32x16::splat(x);
        let (sv, cv) = <f32x16 as SinCos>::sin_cos(v);
        assert_eq!(sv.extract(3) as f32, s);
        assert_eq!(cv.extract(7) as f32, c);
    }
}
