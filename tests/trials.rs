//! Version 2's trials: unexpressed genes are inert, PNN weights belong to the
//! evaluation, streams are keyed by type, a knee or the hip on the ground is a fall, torque
//! limits hold, every saved peak replays to its fitness, a sweep's variant is its study.

use crate::common;

use gaswalk::evaluate::evaluate;
use gaswalk::ga;
use gaswalk::genome::gene::{Kind, Value};
use gaswalk::genome::{types, Genome};
use gaswalk::kernels::biped::model::BipedModel;
use gaswalk::kernels::biped::{self, BipedLanes, Consts, FELL, RUNNING};
use gaswalk::phenotype::decode;
use gaswalk::readings::Readings;
use gaswalk::rng::WeightsKey;
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use std::path::Path;

fn gaswalk(args: &[&str]) -> std::process::Output {
    common::command().args(args).output().expect("gaswalk runs")
}

fn short(width: usize) -> EvalSettings {
    EvalSettings {
        steps: 200,
        lane_width: width,
        ..EvalSettings::default()
    }
}

/// Every unexpressed gene of every node moved to another value (the sign genes of 3R and
/// 4R are unexpressed too under the default reading).
fn scramble_unexpressed(g: &Genome, rng: &mut Stream) -> (Genome, usize) {
    let mut nodes = g.values();
    let mut changed = 0;
    for node in nodes.iter_mut() {
        for (spec, v) in g.net.genes.iter().zip(node.iter_mut()) {
            if spec.expressed && spec.name != "sign" {
                continue;
            }
            let before = v.clone();
            while *v == before {
                *v = gaswalk::genome::random_value(&spec.kind, g.net.cells, &[0], rng);
                if let (Kind::Nominal { labels }, Value::Index(i)) = (&spec.kind, &*v) {
                    if labels.len() < 2 && *i == 0 {
                        break;
                    }
                }
            }
            changed += 1;
        }
    }
    (Genome::from_values(g.net, &nodes).unwrap(), changed)
}

#[test]
fn unexpressed_genes_do_not_change_the_fitness() {
    let r = Readings::default();
    for id in ["3R", "4R", "7R", "12I"] {
        let net = types::by_id(id).unwrap();
        let mut rng = Stream::new("test", 5, Purpose::InitialPopulation, 0);
        let genomes: Vec<Genome> = (0..16)
            .map(|i| {
                Genome::random(
                    net,
                    &r,
                    &mut Stream::new(id, 5, Purpose::InitialPopulation, i),
                )
            })
            .collect();
        let key = |i: usize| WeightsKey {
            seed: 5,
            evaluation: 300 + i as u64,
        };
        let original: Vec<_> = genomes
            .iter()
            .enumerate()
            .map(|(i, g)| decode(g, &r, key(i)))
            .collect();
        let mut changed_total = 0;
        let scrambled: Vec<_> = genomes
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let (h, changed) = scramble_unexpressed(g, &mut rng);
                assert_ne!(&h, g, "{id}: the genome did change");
                changed_total += changed;
                decode(&h, &r, key(i))
            })
            .collect();
        assert!(changed_total > 16, "{id}: {changed_total} genes changed");
        let (a, _) = evaluate(net, &original, &short(16));
        let (b, _) = evaluate(net, &scrambled, &short(16));
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.fitness.to_bits(), y.fitness.to_bits(), "{id}");
        }
        assert!(
            a.iter().any(|o| o.fitness != a[0].fitness),
            "{id}: the trials differ"
        );
    }
}

#[test]
fn pnn_sign_genes_act_only_under_the_signed_reading() {
    let net = types::by_id("3R").unwrap();
    let r = Readings::default();
    let g = Genome::random(
        net,
        &r,
        &mut Stream::new("3R", 1, Purpose::InitialPopulation, 0),
    );
    let key = WeightsKey {
        seed: 1,
        evaluation: 0,
    };
    assert!(
        decode(&g, &r, key).sign.iter().all(|s| *s == 1.0),
        "eq. 11 as printed"
    );
    let signed = Readings {
        pnn_signs: gaswalk::readings::PnnSigns::Outgoing,
        ..r
    };
    let s = decode(&g, &signed, key).sign;
    let sign_gene = net.gene_index("sign").unwrap();
    for (i, node) in g.values().iter().enumerate() {
        let expected = if node[sign_gene].index() == 0 {
            1.0
        } else {
            -1.0
        };
        assert_eq!(s[i], expected);
    }
    assert!(s.iter().any(|x| *x < 0.0));
}

#[test]
fn streams_are_keyed_by_type_so_6r_and_7r_start_apart() {
    let r = Readings::default();
    let a = ga::initial_population(
        types::by_id("6R").unwrap(),
        0,
        &r,
        &gaswalk::settings::GaParams::default(),
    );
    let b = ga::initial_population(
        types::by_id("7R").unwrap(),
        0,
        &r,
        &gaswalk::settings::GaParams::default(),
    );
    // the two types have the same genes; only the stream key tells them apart
    assert_eq!(a[0].net.genes.len(), b[0].net.genes.len());
    let x = a[0].real(0, 0);
    assert_ne!(x, b[0].real(0, 0));
    assert!(a.iter().zip(&b).all(|(g, h)| g.to_flat() != h.to_flat()));
    // and the same type and seed always gives the same population
    assert_eq!(
        a,
        ga::initial_population(
            types::by_id("6R").unwrap(),
            0,
            &r,
            &gaswalk::settings::GaParams::default()
        )
    );
}

/// A crouch with the hip at `hip_z` and the left thigh tilted so that the knee is at `knee_z`.
fn crouch(model: &BipedModel, hip_z: f64, knee_z: f64) -> BipedLanes<f64> {
    let mut b = BipedLanes::<f64>::standing(model);
    let tilt = ((hip_z - knee_z) / model.thigh_length).acos();
    b.q[biped::Z] = hip_z;
    b.q[biped::HIP_L] = tilt; // thigh swung forward until the knee is at knee_z
    b.q[biped::KNEE_L] = -100f64.to_radians();
    b.q[biped::HIP_R] = -tilt;
    b.q[biped::KNEE_R] = 0.0;
    b
}

#[test]
fn a_knee_on_the_ground_ends_the_trial_as_a_fall_at_that_substep() {
    let model = BipedModel::default();
    let c = Consts::<f64>::new(&model, true);
    for (knee_z, expected) in [(-0.002, FELL), (0.002, RUNNING)] {
        let mut b = crouch(&model, 0.42, knee_z);
        let k = biped::kinematics(&c, &b);
        assert!(
            k.com_z > model.fall_fraction * model.standing_com_height(),
            "the centre of mass alone would not call it a fall"
        );
        b.start_trial(&c);
        biped::substep(&c, &mut b);
        assert_eq!(b.status, expected, "knee at {knee_z} m");
        if expected == FELL {
            assert_eq!(b.t_end, 0.0, "ended at the substep that saw it");
        }
    }
    // the hip joint itself at the ground
    let mut b = crouch(&model, 0.0, -0.3);
    b.start_trial(&c);
    biped::substep(&c, &mut b);
    assert_eq!(b.status, FELL);
}

#[test]
fn the_hip_fall_reading_watches_the_hip_height() {
    let model = BipedModel {
        fall_height: biped::model::FallHeight::Hip,
        ..BipedModel::default()
    };
    let c = Consts::<f64>::new(&model, true);
    let threshold = model.fall_fraction * model.standing_hip_height();
    for (hip_z, expected) in [(threshold - 0.01, FELL), (threshold + 0.01, RUNNING)] {
        let mut b = crouch(&model, hip_z, 0.05);
        b.start_trial(&c);
        biped::substep(&c, &mut b);
        assert_eq!(b.status, expected, "hip at {hip_z} m");
    }
}

#[test]
fn a_torque_limited_actuator_never_exceeds_its_limit() {
    let mut model = BipedModel::default();
    model.set("hip_torque_limit", 40.0).unwrap();
    model.set("knee_torque_limit", 25.0).unwrap();
    let c = Consts::<f64>::new(&model, true);
    let mut rng = Stream::new("test", 3, Purpose::Tournament, 0);
    let mut saturated = 0;
    for _ in 0..10_000 {
        let rest = rng.range(-2.0, 2.0);
        let (th, thd) = (rng.range(-1.5, 0.0), rng.range(-20.0, 20.0));
        for (k, b, limit) in [(c.k_hip, c.b_hip, 40.0), (c.k_knee, c.b_knee, 25.0)] {
            // inside the stops, the joint torque is the actuator's alone
            let tau = biped::actuator_torque(
                k,
                b,
                if limit == 40.0 {
                    c.hip_limit
                } else {
                    c.knee_limit
                },
                rest,
                th,
                thd,
            );
            assert!(tau.abs() <= limit, "{tau} N m");
            let free = k * (rest - th) - b * thd;
            if free.abs() > limit {
                saturated += 1;
                assert_eq!(tau.abs(), limit);
            } else {
                assert_eq!(tau, free);
            }
        }
    }
    assert!(saturated > 1000, "the limit was reached {saturated} times");
}

fn champion_fitness(path: &Path) -> f64 {
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    j["fitness"].as_f64().unwrap()
}

#[test]
fn replay_of_every_saved_peak_gives_its_recorded_fitness() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let cfg = dir.path().join("c.toml");
    std::fs::write(
        &cfg,
        "trial_steps = 160\n[model]\nhip_torque_limit = 80\nknee_torque_limit = 80\n",
    )
    .unwrap();
    let o = gaswalk(&[
        "study",
        "--seeds",
        "0",
        "--generations",
        "2",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for net in types::all() {
        let run = out.join(net.id).join("seed0");
        for file in ["peak.json", "final_best.json"] {
            // the record's own settings and key, as every surface opens it
            let file_ = gaswalk::records::genome_file::open_genome(&run.join(file)).unwrap();
            let ev = file_.evaluation(Default::default()).unwrap();
            assert_eq!(
                ev.settings_from,
                gaswalk::records::genome_file::SettingsFrom::Record
            );
            let rep = gaswalk::replay::replay(&ev.genome, ev.key, &ev.eval, ev.eval.steps);
            assert_eq!(
                rep.fitness.to_bits(),
                champion_fitness(&run.join(file)).to_bits(),
                "{} {file}",
                net.id
            );
        }
    }
    // a bare genome replays with the key given on the command line
    let peak = out.join("3R/seed0/peak.json");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&peak).unwrap()).unwrap();
    let bare = dir.path().join("bare.json");
    std::fs::write(&bare, j["genome"].to_string()).unwrap();
    let key = format!("0:{}", j["evaluation"]);
    let o = gaswalk(&[
        "replay",
        bare.to_str().unwrap(),
        "--config",
        cfg.to_str().unwrap(),
        "--weights-key",
        &key,
        "--out",
        dir.path().join("rp").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        said.contains(&format!("fitness {:.3} m", champion_fitness(&peak))),
        "{said}"
    );
    let o = gaswalk(&["replay", bare.to_str().unwrap(), "--weights-key", "x:1"]);
    assert_eq!(o.status.code(), Some(2));
}

const RESULTS: [&str; 4] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
];

#[test]
fn a_sweep_variant_equals_its_study_run_alone() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        "types = \"3R,9R\"\nseeds = \"1-2\"\n[base]\ngenerations = 2\ntrial_steps = 120\n[[variant]]\nname = \"weak\"\n[variant.model]\nhip_torque_limit = 50\nknee_torque_limit = 50\n[[variant]]\nname = \"signed\"\npnn_signs = \"outgoing\"\n",
    )
    .unwrap();
    let sw = dir.path().join("sw");
    let o = gaswalk(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        sw.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cfg = dir.path().join("weak.toml");
    std::fs::write(&cfg, "generations = 2\ntrial_steps = 120\n[model]\nhip_torque_limit = 50\nknee_torque_limit = 50\n").unwrap();
    let alone = dir.path().join("alone");
    let o = gaswalk(&[
        "study",
        "--types",
        "3R,9R",
        "--seeds",
        "1-2",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        alone.to_str().unwrap(),
        "--lane-width",
        "8",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for t in ["3R", "9R"] {
        for s in ["seed1", "seed2"] {
            for f in RESULTS {
                let a = std::fs::read(sw.join("weak").join(t).join(s).join(f)).unwrap();
                let b = std::fs::read(alone.join(t).join(s).join(f)).unwrap();
                assert!(a == b, "{t} {s} {f}");
            }
        }
    }
    // the signed reading did change 3R (and is recorded)
    let a = std::fs::read_to_string(sw.join("weak/3R/seed1/peak.json")).unwrap();
    let b = std::fs::read_to_string(sw.join("signed/3R/seed1/peak.json")).unwrap();
    assert_ne!(a, b);
    assert!(std::fs::read_to_string(sw.join("signed/3R/seed1/run.json"))
        .unwrap()
        .contains("\"pnn_signs\": \"outgoing\""));
    // the sweep report
    let o = gaswalk(&["report", sw.to_str().unwrap(), "--no-figures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(sw.join("sweep.md")).unwrap();
    assert!(md.contains("| weak |") && md.contains("| signed |"), "{md}");
    // and says plainly whether any champion walks (2 variants x 2 types x 2 seeds)
    assert!(
        md.contains("**No evolved biped walks** in any variant: none of the 8 champions"),
        "{md}"
    );
    // a changed variant on the same folder is refused
    std::fs::write(
        &sweep,
        std::fs::read_to_string(&sweep)
            .unwrap()
            .replace("= 50", "= 60"),
    )
    .unwrap();
    let o = gaswalk(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        sw.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("weak"));
}

#[test]
fn model_presets_are_listed_and_explicit_keys_override_them() {
    let o = gaswalk(&["model", "--preset", "strong"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("hip_torque_limit") && text.contains("1000000000"),
        "{text}"
    );
    let o = gaswalk(&["model", "--preset", "feeble"]);
    assert_eq!(o.status.code(), Some(2));
    let s = gaswalk::settings::Settings::from_toml(
        "[model]\npreset = \"strong\"\nhip_stiffness = 100\n",
        "t",
    )
    .unwrap();
    assert_eq!(s.eval.model.hip_stiffness, 100.0);
    assert_eq!(s.eval.model.knee_stiffness, 300.0);
    assert_eq!(s.eval.model.hip_torque_limit, 1e9);
    let e =
        gaswalk::settings::Settings::from_toml("[model]\npreset = \"feeble\"\n", "t").unwrap_err();
    assert!(e.to_string().contains("strong"), "{e}");
}

/// `replay` of a genome that falls stops at the fall by default; `--seconds` past it
/// simulates on and marks the samples after the end (status column, titles).
#[test]
fn replay_ends_where_the_trial_ends() {
    let tmp = tempfile::tempdir().unwrap();
    let genome = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/runs/calibration/t80-c20/6R/seed3/peak.json"
    );
    let run = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec!["replay", genome, "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = common::command().args(&args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let status: Vec<String> = csv
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().to_string())
            .collect();
        (status, String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (status, said) = run(&tmp.path().join("a"), &[]);
    assert!(said.contains("fell at 2.3"), "{said}");
    // samples 0 ..= the network step in which it fell (2.33 s: step 94), the last one fallen
    assert_eq!(status.len(), 94, "{}", status.len());
    assert_eq!(status.last().unwrap(), "1");
    assert!(status[..status.len() - 1].iter().all(|s| s == "0"));
    let (status, said) = run(&tmp.path().join("b"), &["--seconds", "5"]);
    assert_eq!(status.len(), 201);
    assert!(status[94..].iter().all(|s| s == "1"));
    assert!(
        said.contains("simulated on to 5.00 s (after the trial: marked)"),
        "{said}"
    );
}
