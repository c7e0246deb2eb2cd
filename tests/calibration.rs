//! The committed calibration sweep (docs/calibration/sweep.toml, docs/model.md section 11):
//! version 3's grid, its bodies within the damping bound, and version 2's body among them.

use crate::common;
use gaswalk::kernels::biped::inertia::inertia_bound;
use gaswalk::kernels::biped::model::BipedModel;
use gaswalk::sweep::{Choice, Sweep};

fn committed(path: &str) -> Sweep {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    Sweep::parse(&std::fs::read_to_string(&p).unwrap(), path).unwrap()
}

#[test]
fn version_3_grid_is_torque_limit_by_damping_within_the_bound() {
    let sweep = committed("docs/calibration/sweep.toml");
    assert_eq!(sweep.choose, Some(Choice::V3));
    assert_eq!((sweep.types.as_str(), sweep.seeds.as_str()), ("all", "0-9"));
    let mut grid = Vec::new();
    for v in &sweep.variants {
        let m = &v.settings.eval.model;
        assert!(v.candidate, "{}", v.name);
        assert_eq!(
            (m.hip_stiffness, m.knee_stiffness),
            (300.0, 300.0),
            "{}",
            v.name
        );
        assert_eq!(m.hip_damping, m.knee_damping, "{}", v.name);
        assert_eq!(m.hip_torque_limit, m.knee_torque_limit, "{}", v.name);
        assert!(m.hip_damping <= inertia_bound(m).c_max, "{}", v.name);
        assert_eq!(v.settings.generations, 200);
        assert_eq!(
            v.name,
            format!("t{}-c{}", m.hip_torque_limit, m.hip_damping)
        );
        grid.push((m.hip_torque_limit, m.hip_damping));
    }
    let mut want = Vec::new();
    for t in [80.0, 100.0, 120.0, 150.0, 200.0] {
        for c in [20.0, 30.0, 45.0, 60.0] {
            want.push((t, c));
        }
    }
    assert_eq!(grid, want);
    // the first variant is version 2's body, as its preset gives it
    let v2 = BipedModel::preset("calibrated-v2").unwrap();
    assert_eq!(sweep.variants[0].settings.eval.model, v2);
}

#[test]
fn version_2_sweep_still_parses_with_its_own_rule() {
    let sweep = committed("docs/calibration/v2/sweep.toml");
    assert_eq!(sweep.choose, Some(Choice::V2));
    assert_eq!(sweep.variants.len(), 16);
}

/// The preset `calibrated-v2` is version 2's body constant for constant, so its committed
/// study (docs/calibration/runs/t80-c20) reproduces with it: the model block of a run made
/// with the preset equals the committed run.json's.
#[test]
fn the_version_2_preset_is_the_committed_version_2_body() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("v2.toml");
    std::fs::write(
        &cfg,
        "trial_steps = 40\n[model]\npreset = \"calibrated-v2\"\n",
    )
    .unwrap();
    let out = tmp.path().join("r");
    let o = common::command()
        .args([
            "evolve",
            "--type",
            "1R",
            "--seed",
            "0",
            "--generations",
            "1",
        ])
        .args([
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let ours = read(&out.join("run.json"));
    let committed = read(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/runs/calibration/t80-c20/1R/seed0/run.json"),
    );
    assert_eq!(ours["model"], committed["model"]);
}

/// Version 2's ablation sweep pins version 2's body, so that its committed runs reproduce
/// whatever the default is; the version 3 rerun's file runs on the default body.
#[test]
fn the_ablation_sweeps_pin_their_bodies() {
    let v2 = committed("docs/ablation/sweep.toml");
    let v3 = committed("docs/ablation/sweep-v3.toml");
    assert_eq!(v2.variants.len(), 13);
    assert_eq!(v3.variants.len(), 13);
    let body_v2 = BipedModel::preset("calibrated-v2").unwrap();
    for (a, b) in v2.variants.iter().zip(&v3.variants) {
        assert_eq!(a.name, b.name);
        let mut expect = body_v2.clone();
        expect.fall_height = a.settings.eval.model.fall_height;
        assert_eq!(a.settings.eval.model, expect, "{}", a.name);
        let default = BipedModel {
            fall_height: b.settings.eval.model.fall_height,
            ..BipedModel::default()
        };
        assert_eq!(b.settings.eval.model, default, "{}", b.name);
    }
    // the committed default run of version 2's ablation is version 2's study
    let committed_run: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data/runs/ablation/fall-hip/1R/seed0/run.json"),
        )
        .unwrap(),
    )
    .unwrap();
    assert_eq!(committed_run["model"]["hip_damping"], 20.0);
    assert_eq!(committed_run["model"]["hip_torque_limit"], 80.0);
}

#[test]
fn a_sweep_grid_may_be_written_as_lists() {
    let v = "\n[[variant]]\nname = \"a\"\n";
    let listed = Sweep::parse(
        &format!("types = [\"6R\", \"1R\"]\nseeds = [0, 1]\n{v}"),
        "s",
    )
    .unwrap();
    let text = Sweep::parse(&format!("types = \"6R,1R\"\nseeds = \"0,1\"\n{v}"), "s").unwrap();
    assert_eq!(
        (listed.types.as_str(), listed.seeds.as_str()),
        ("6R,1R", "0,1")
    );
    assert_eq!((text.types, text.seeds), (listed.types, listed.seeds));
    for bad in ["types = [1]", "types = []", "seeds = [-1]", "types = 3"] {
        let m = Sweep::parse(&format!("{bad}\n{v}"), "s")
            .err()
            .unwrap()
            .to_string();
        assert!(m.contains("must be a string or a list"), "{bad}: {m}");
    }
}
