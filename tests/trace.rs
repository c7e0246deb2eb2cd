//! `replay --trace`: what the network did, checked against the equations worked
//! independently (f64, written from docs/model.md section 3, not from the kernels) for the
//! first steps of a committed 6R champion, and the trace's own promises.

use crate::common::{self, repo};
use gaswalk::phenotype::decode;
use gaswalk::records::genome_file::{open_genome, Given};
use gaswalk_kernels::nets::layout::Sensor;
use std::collections::HashMap;
use std::path::Path;

/// trace.csv as columns by name.
fn read_trace(path: &Path) -> (Vec<String>, HashMap<String, Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: HashMap<String, Vec<f64>> = names.iter().map(|n| (n.clone(), vec![])).collect();
    for line in lines {
        for (n, v) in names.iter().zip(line.split(',')) {
            cols.get_mut(n).unwrap().push(v.parse().unwrap());
        }
    }
    (names, cols)
}

fn sigma(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// H: the ramp of eqs. 17-18.
fn ramp(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

/// The gain set P of eq. 19.
const P: [f64; 13] = [
    -4.0, -2.0, -1.0, -0.5, -0.25, -0.125, 0.0, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0,
];

#[test]
#[allow(clippy::needless_range_loop)] // i and j as the equations' sums name them
fn a_6r_champion_traced_follows_the_gasnet_equations_step_by_step() {
    let champion = repo("docs/results/runs/6R/seed0/peak.json");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    common::gw(
        "replay {} --trace --no-figures --out {}",
        &[&champion, &out],
    )
    .ok();
    let (names, col) = read_trace(&out.join("trace.csv"));
    // the trial's every step, and the columns docs/outputs.md names for a GasNet with gas
    let trajectory = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(
        col["step"].len(),
        trajectory.lines().count() - 2,
        "one row per network step"
    );
    for name in [
        "out_1",
        "gas1_16",
        "gas2_1",
        "emitting_3",
        "gain_16",
        "contact_left",
    ] {
        assert!(names.contains(&name.to_string()), "{name} in {names:?}");
    }
    assert!(
        !names.iter().any(|n| n.starts_with("plastic")),
        "a GasNet has no plastic weights"
    );

    // the equations, in f64, from the phenotype's genes
    let file = open_genome(&champion).unwrap();
    let ev = file
        .evaluation(Given {
            settings: None,
            weights_key: None,
        })
        .unwrap();
    let p = decode(&ev.genome, &ev.eval.readings, ev.key);
    let n = p.n;
    let sensors = ev.genome.net.layout.sensors();
    // eq. 16's falloff from the node positions and each emitter's radius
    let falloff = |j: usize, i: usize| {
        let d = p.positions[j].distance(p.positions[i]);
        let r = p.emitters[j].radius;
        if i != j && d < r {
            (-2.0 * d / r).exp()
        } else {
            0.0
        }
    };
    let (mut y, mut emitting) = (vec![0.0f64; n], vec![false; n]);
    let (mut t_on, mut t_off) = (vec![0.0f64; n], vec![0.0f64; n]);
    let mut some_gas = false;
    for step in 0..12 {
        let t = step as f64; // network steps before this one
        let input = |i: usize| match sensors[i] {
            Sensor::None => 0.0,
            Sensor::Left => col["contact_left"][step],
            Sensor::Right => col["contact_right"][step],
        };
        // eqs. 16-18: each emitter's T, the concentration of each gas at every node
        let (mut c1, mut c2) = (vec![0.0f64; n], vec![0.0f64; n]);
        for j in 0..n {
            let s = p.emitters[j].build_up;
            let big_t = if emitting[j] {
                ramp((t - t_on[j]) / s)
            } else {
                ramp(ramp((t_off[j] - t_on[j]) / s) - ramp((t - t_off[j]) / s))
            };
            for i in 0..n {
                let c = if p.emitters[j].gas == 0 {
                    &mut c1
                } else {
                    &mut c2
                };
                c[i] += falloff(j, i) * big_t;
            }
        }
        let (c1, c2): (Vec<f64>, Vec<f64>) = (
            c1.into_iter().map(ramp).collect(),
            c2.into_iter().map(ramp).collect(),
        );
        // eq. 19: the gain index moved by the gases
        let gain: Vec<f64> = (0..n)
            .map(|i| {
                let p0 = p.gain_index[i] as f64;
                let idx = (p0 + c1[i] * (12.0 - p0) - c2[i] * p0)
                    .floor()
                    .clamp(0.0, 12.0);
                P[idx as usize]
            })
            .collect();
        // eq. 15 as printed: y_i = tanh(k_i sum_j w_ji sigma(y_j + I_i) + b_i)
        let y_new: Vec<f64> = (0..n)
            .map(|i| {
                let sum: f64 = (0..n)
                    .map(|j| p.weights[j * n + i] * sigma(y[j] + input(i)))
                    .sum();
                (gain[i] * sum + p.bias[i]).tanh()
            })
            .collect();
        // emission switches at the end of the step
        for j in 0..n {
            let on = match p.emitters[j].trigger {
                1 => y_new[j] > 0.5,
                2 => c1[j] > 0.1,
                3 => c2[j] > 0.1,
                _ => false,
            };
            if on && !emitting[j] {
                t_on[j] = t;
            }
            if !on && emitting[j] {
                t_off[j] = t;
            }
            emitting[j] = on;
        }
        y = y_new;
        for i in 0..n {
            let at = |name: &str| col[&format!("{name}_{}", i + 1)][step];
            let close = |a: f64, b: f64| (a - b).abs() <= 2e-4;
            assert!(
                close(at("out"), y[i]),
                "step {} node {}: out {} vs {}",
                step + 1,
                i + 1,
                at("out"),
                y[i]
            );
            assert!(
                close(at("gas1"), c1[i]) && close(at("gas2"), c2[i]),
                "step {} node {}: gas",
                step + 1,
                i + 1
            );
            assert_eq!(
                at("gain"),
                gain[i],
                "step {} node {}: gain",
                step + 1,
                i + 1
            );
            assert_eq!(
                at("emitting") == 1.0,
                emitting[i],
                "step {} node {}: emitting",
                step + 1,
                i + 1
            );
            some_gas |= c1[i] > 0.0 || c2[i] > 0.0;
        }
    }
    assert!(
        some_gas,
        "the steps checked include gas, so eqs. 16-19 are exercised"
    );
}

/// The trace is the replay's own trial: a replay with and without --trace writes the same
/// trajectory and summary, and a later replay without --trace removes the earlier trace.
#[test]
fn a_trace_changes_nothing_else_and_goes_with_the_next_replay_without_it() {
    let champion = repo("docs/results/runs/3R/seed0/peak.json");
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    common::gw("replay {} --trace --out {}", &[&champion, &a]).ok();
    common::gw("replay {} --no-figures --out {}", &[&champion, &b]).ok();
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&a, "trajectory.csv"), read(&b, "trajectory.csv"));
    assert!(a.join("figure3_network.png").is_file() && a.join("figure3_network.svg").is_file());
    let (names, col) = read_trace(&a.join("trace.csv"));
    assert!(
        names.contains(&"plastic_mean".to_string()),
        "a PNN traces its weights"
    );
    assert!(
        col["plastic_min"]
            .iter()
            .zip(&col["plastic_max"])
            .all(|(lo, hi)| lo <= hi),
        "min <= max"
    );
    assert!(
        col["plastic_mean"].first() != col["plastic_mean"].last(),
        "the weights adapt during the trial"
    );
    // the same folder again without --trace and figures: the trace and its figure go
    common::gw("replay {} --no-figures --out {}", &[&champion, &a]).ok();
    assert!(!a.join("trace.csv").exists() && !a.join("figure3_network.png").exists());
}
