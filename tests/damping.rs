//! The damping bound of the explicit step (docs/model.md section 1, the damping bound): the smallest effective
//! joint inertia I_min, c_max = I_min / dt, and what a damping at and beyond it does.

// Index loops read like the matrix sums they check.
#![allow(clippy::needless_range_loop)]

use crate::common;
use gaswalk::kernels::biped::inertia::{inertia_bound, inertia_bound_on, inverse, mass_matrix};
use gaswalk::kernels::biped::model::BipedModel;
use gaswalk::kernels::biped::KNEE_R;
use gaswalk::simulate::{run, Scenario};

#[test]
fn the_bound_is_the_straight_knee_and_a_finer_grid_agrees() {
    let m = BipedModel::default();
    let b = inertia_bound(&m);
    // worked by hand: the straight leg's shank about its knee, with the thigh and the base
    // free, is far lighter than its 0.07 + 4 * 0.24^2 = 0.30 kg m^2 about a fixed knee
    assert!((0.06..0.08).contains(&b.i_min), "{b:?}");
    assert!(b.joint == 5 || b.joint == 6, "a knee: {b:?}");
    assert_eq!(b.c_max, 70.0, "{b:?}");
    let fine = inertia_bound_on(&m, 17);
    assert!(
        (fine.i_min - b.i_min).abs() <= 0.01 * b.i_min,
        "{fine:?} vs {b:?}"
    );
    // the bound scales with the step: ten times shorter, ten times more damping
    let mut short = m.clone();
    short.dt = 1e-4;
    short.network_dt = 25e-4;
    assert_eq!(inertia_bound(&short).c_max, 700.0);
    // a body of half the size (lengths x0.5, masses x0.125, inertias x1/32): I_min about
    // 0.0022 kg m^2, a bound of 2.2 N m s/rad at 1 ms, not 0 (two significant digits)
    let mut half = m.clone();
    for (name, f) in [
        ("trunk_com", 0.5),
        ("thigh_length", 0.5),
        ("thigh_com", 0.5),
        ("shank_length", 0.5),
        ("shank_com", 0.5),
        ("trunk_mass", 0.125),
        ("thigh_mass", 0.125),
        ("shank_mass", 0.125),
        ("trunk_inertia", 1.0 / 32.0),
        ("thigh_inertia", 1.0 / 32.0),
        ("shank_inertia", 1.0 / 32.0),
    ] {
        half.set(name, m.get(name).unwrap() * f).unwrap();
    }
    let hb = inertia_bound(&half);
    assert!(
        (hb.i_min - b.i_min / 32.0).abs() < 1e-9,
        "I scales as length^5: {hb:?}"
    );
    assert!(hb.c_max > 0.0 && hb.c_max <= hb.i_min / half.dt, "{hb:?}");
    assert_eq!(
        gaswalk_kernels::biped::inertia::round_down_significant(hb.i_min / half.dt),
        hb.c_max
    );
    assert_eq!(hb.c_max, 2.2, "{hb:?}");
    assert_eq!(
        gaswalk_kernels::biped::inertia::round_down_significant(70.4),
        70.0
    );
    assert_eq!(
        gaswalk_kernels::biped::inertia::round_down_significant(0.0499),
        0.049
    );
}

#[test]
fn the_mass_matrix_is_symmetric_and_its_inverse_is_one() {
    let m = BipedModel::default();
    let q = [0.3, 0.9, 0.2, 0.5, -0.7, -0.4, -1.2];
    let mm = mass_matrix(&m, &q);
    let inv = inverse(&mm);
    for i in 0..7 {
        for j in 0..7 {
            assert!((mm[i][j] - mm[j][i]).abs() < 1e-12);
            let e: f64 = (0..7).map(|k| mm[i][k] * inv[k][j]).sum();
            assert!(
                (e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9,
                "({i}, {j}): {e}"
            );
        }
    }
    // the base block: total mass on x and z
    assert!((mm[0][0] - m.total_mass()).abs() < 1e-12 && (mm[1][1] - m.total_mass()).abs() < 1e-12);
}

/// The right knee of a straight, floating body (no gravity, ground or springs) given -1
/// rad/s, every joint damped by `c`: its velocity after each 1 ms step.
fn knee_velocity(c: f64) -> Vec<f64> {
    let mut sc = Scenario {
        duration_s: 0.1,
        ground: false,
        ..Scenario::default()
    };
    for (k, v) in [
        ("gravity", 0.0),
        ("hip_stiffness", 0.0),
        ("knee_stiffness", 0.0),
        ("hip_damping", c),
        ("knee_damping", c),
    ] {
        sc.model.set(k, v).unwrap();
    }
    let mut qd = [0.0; 7];
    qd[KNEE_R] = -1.0;
    let traj = run::<f32>(&sc, &[([0.0, 1.0, 0.0, 0.0, 0.0, -0.05, -0.05], qd)], true);
    traj[0].iter().map(|s| s.qd[KNEE_R]).collect()
}

fn sign_changes(v: &[f64]) -> usize {
    v.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

#[test]
fn a_damping_at_the_bound_decays_without_ringing_and_beyond_it_rings() {
    let c_max = inertia_bound(&BipedModel::default()).c_max;
    let at = knee_velocity(c_max);
    assert_eq!(sign_changes(&at), 0, "{:?}", &at[..10]);
    // (not monotone: the damped hip and thigh hand some motion back to the knee)
    assert!(at.last().unwrap().abs() < 0.2, "it decays: {:?}", at.last());
    // 100 N m s/rad: the update overshoots every step (ringing at 500 Hz)
    let rings = knee_velocity(100.0);
    assert!(sign_changes(&rings[..10]) >= 3, "{:?}", &rings[..10]);
    // 150, beyond 2 I_min / dt: the ringing no longer decays (the damper feeds it)
    let undamped = knee_velocity(150.0);
    let late = undamped[20..30]
        .iter()
        .map(|v| v.abs())
        .fold(f64::INFINITY, f64::min);
    assert!(late > 0.3 || late.is_nan(), "{:?}", &undamped[..30]);
}

#[test]
fn a_damping_above_the_bound_is_refused_naming_key_and_bound() {
    let mut m = BipedModel::default();
    m.set("knee_damping", 75.0).unwrap();
    let e = m.validate().unwrap_err();
    assert!(
        e.contains("knee_damping") && e.contains("c_max = 70"),
        "{e}"
    );
    m.set("knee_damping", 70.0).unwrap();
    assert!(m.validate().is_ok());
    assert!(m.set("hip_damping", -1.0).is_err());
    assert!(m.set("hip_damping", f64::NAN).is_err());
}

fn gaswalk(args: &[&str]) -> std::process::Output {
    common::command().args(args).output().expect("gaswalk runs")
}

/// In a config and in a sweep file alike: exit 2, the key and the bound named, nothing run.
#[test]
fn a_config_or_sweep_with_too_much_damping_exits_2() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, "[model]\nknee_damping = 80\n").unwrap();
    let out = tmp.path().join("r");
    let o = gaswalk(&[
        "evolve",
        "--type",
        "1R",
        "--seed",
        "0",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("knee_damping") && err.contains("c_max = 70"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
    let sweep = tmp.path().join("s.toml");
    std::fs::write(&sweep, "types = \"1R\"\nseeds = \"0\"\n[[variant]]\nname = \"heavy\"\n[variant.model]\nhip_damping = 100\n").unwrap();
    let o = gaswalk(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("hip_damping") && err.contains("c_max = 70") && err.contains("heavy"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
}
