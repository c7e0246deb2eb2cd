//! Every contested reading of the paper (docs/model.md, section 8) on a case worked by hand,
//! its place in run.json, and the refusal of an unknown value. (The fall reading is tested
//! in tests/trials.rs.)

use crate::common;

use gaswalk::ga;
use gaswalk::genome::gene::{Kind, Value};
use gaswalk::genome::{types, Genome};
use gaswalk::kernels::nets;
use gaswalk::kernels::nets::layout::{Family, GasNetInput, Layout};
use gaswalk::phenotype::decode;
use gaswalk::readings::*;
use gaswalk::rng::WeightsKey;
use gaswalk::rng::{Purpose, Stream};

const KEY: WeightsKey = WeightsKey {
    seed: 0,
    evaluation: 0,
};

fn sigma(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

fn close(a: f32, b: f64) -> bool {
    (a as f64 - b).abs() < 2e-6
}

/// A 16-node PNN block (R layout) whose only non-zero synapse is node 2 -> node 1.
fn two_node_pnn(sign2: f32, y2: f32) -> (Layout, Vec<f32>) {
    let lay = Layout::new(
        Family::Pnn { gas: false },
        16,
        types::SensorLayout::R.sensors(),
        GasNetInput::Paper,
    );
    let mut blk = vec![0.0f32; lay.stride];
    for j in 0..16 {
        blk[lay.sign + j] = 1.0;
    }
    blk[lay.sign + 1] = sign2;
    blk[lay.plastic + 16] = 0.1; // w_21: node 2 -> node 1
    blk[lay.y + 1] = y2;
    (lay, blk)
}

#[test]
fn pnn_signs_two_nodes_by_hand() {
    // eq. 11: y_1 = sigma(w_21 y_2) (+ I_1 = 0: node 1 is a motor, not a sensor)
    let (lay, mut blk) = two_node_pnn(1.0, 0.8);
    nets::step::<f32>(&lay, &mut blk, [0.0, 0.0]);
    assert!(close(blk[lay.y], sigma(0.1 * 0.8)), "{}", blk[lay.y]);
    // the signed reading: node 2's sign -1 on its outgoing synapse
    let (lay, mut blk) = two_node_pnn(-1.0, 0.8);
    nets::step::<f32>(&lay, &mut blk, [0.0, 0.0]);
    assert!(close(blk[lay.y], sigma(-0.08)), "{}", blk[lay.y]);
    // and decoding puts the sign there only under `outgoing`
    let net = types::by_id("3R").unwrap();
    let r = Readings::default();
    let mut g = Genome::random(
        net,
        &r,
        &mut Stream::new("3R", 0, Purpose::InitialPopulation, 0),
    );
    let sign = net.gene_index("sign").unwrap();
    g.set(1, sign, &Value::Index(1)).unwrap(); // "-1"
    assert_eq!(decode(&g, &r, KEY).sign[1], 1.0);
    let signed = Readings {
        pnn_signs: PnnSigns::Outgoing,
        ..r
    };
    assert_eq!(decode(&g, &signed, KEY).sign[1], -1.0);
}

#[test]
fn pnn_presynaptic_activity_raw_or_clamped_by_hand() {
    // node 2 is a right-foot sensor in the R layout: y_2 = 1.6 > 1 from the last step.
    // Plain Hebb at node 1, eta 0.9: w' = w + 0.9 (1 - w) x y with y = min(1, y_1 new).
    for (raw, x) in [(false, 1.0), (true, 1.6)] {
        let (lay, mut blk) = two_node_pnn(1.0, 1.6);
        let lay = lay.with_raw_presynaptic(raw);
        blk[lay.eta] = 0.9;
        nets::step::<f32>(&lay, &mut blk, [0.0, 0.0]);
        let y1 = sigma(0.1 * 1.6);
        let w = 0.1 + 0.9 * (1.0 - 0.1) * x * y1;
        assert!(
            close(blk[lay.plastic + 16], w.min(1.0)),
            "raw {raw}: {} vs {w}",
            blk[lay.plastic + 16]
        );
    }
    let net = types::by_id("3R").unwrap();
    let r = Readings {
        pnn_presynaptic: PnnPresynaptic::Raw,
        ..Readings::default()
    };
    assert!(gaswalk::phenotype::layout_for(net, GasNetInput::Paper, &r).raw_presynaptic);
}

#[test]
fn gasnet_input_three_forms_by_hand() {
    // One connection, node 5 -> node 2 (weight +1), y_5 = 0.2; node 2 is a right-foot sensor
    // (I_2 = 1), node 5 is not (I_5 = 0); k_2 = 1 (index 10), bias 0.
    let run = |form: GasNetInput, right: f32| -> f32 {
        let lay = Layout::new(
            Family::GasNet {
                leaky: false,
                gas: false,
            },
            16,
            types::SensorLayout::R.sensors(),
            form,
        );
        let mut blk = vec![0.0f32; lay.stride];
        for i in 0..16 {
            blk[lay.gain0 + i] = 6.0;
        }
        blk[lay.gain0 + 1] = 10.0;
        blk[lay.w + 4 * 16 + 1] = 1.0;
        blk[lay.y + 4] = 0.2;
        nets::step::<f32>(&lay, &mut blk, [0.0, right]);
        blk[lay.y + 1]
    };
    // paper: tanh(k sigma(y_5 + I_2))
    assert!(close(run(GasNetInput::Paper, 1.0), (sigma(1.2)).tanh()));
    // source input: tanh(k sigma(y_5 + I_5)), I_5 = 0
    assert!(close(
        run(GasNetInput::SourceInput, 1.0),
        (sigma(0.2)).tanh()
    ));
    // original: tanh(k (y_5 + I_2))
    assert!(close(run(GasNetInput::Original, 1.0), (1.2f64).tanh()));
    // the source form reads the sender's input: node 6 is a right-foot sensor
    let lay = Layout::new(
        Family::GasNet {
            leaky: false,
            gas: false,
        },
        16,
        types::SensorLayout::R.sensors(),
        GasNetInput::SourceInput,
    );
    let mut blk = vec![0.0f32; lay.stride];
    for i in 0..16 {
        blk[lay.gain0 + i] = 10.0;
    }
    blk[lay.w + 5 * 16] = 1.0; // node 6 -> node 1
    nets::step::<f32>(&lay, &mut blk, [0.0, 1.0]);
    assert!(close(blk[lay.y], sigma(1.0).tanh()), "{}", blk[lay.y]);
}

/// A GasNet genome of `id` with every arc empty, node 2 at (0.5, 0.5) and node 1 at
/// (0.6, 0.5), due east of it; node 2's inhibitory arc covers the east.
fn pair(id: &str) -> Genome {
    let net = types::by_id(id).unwrap();
    let r = Readings::default();
    let mut g = Genome::random(
        net,
        &r,
        &mut Stream::new(id, 0, Purpose::InitialPopulation, 0),
    );
    let set = |g: &mut Genome, node: usize, name: &str, v: f64| {
        let k = net.gene_index(name).unwrap();
        g.set(node, k, &Value::Real(v)).unwrap();
    };
    for i in 0..16 {
        set(&mut g, i, "exc_radius", 0.0);
        set(&mut g, i, "inh_radius", 0.0);
        set(&mut g, i, "x", 0.05 * i as f64);
        set(&mut g, i, "y", 0.9);
    }
    set(&mut g, 1, "x", 0.5);
    set(&mut g, 1, "y", 0.5);
    set(&mut g, 0, "x", 0.6);
    set(&mut g, 0, "y", 0.5);
    set(&mut g, 1, "inh_radius", 0.2);
    set(&mut g, 1, "inh_orientation", 6.0); // [6.0, 6.0 + 1.0] wraps through bearing 0 (east)
    set(&mut g, 1, "inh_extent", 1.0);
    g
}

#[test]
fn arc_direction_inputs_or_outputs_by_hand() {
    let g = pair("6R");
    let r = Readings::default();
    let n = 16;
    // inputs: node 1 (east of node 2) lies in node 2's inhibitory arc: 1 -> 2 with -1
    let w = decode(&g, &r, KEY).weights;
    assert_eq!(w[1], -1.0, "node 1 is an inhibitory input of node 2");
    assert_eq!(w[n], 0.0, "node 2 is not an input of node 1");
    // outputs: node 2's arc selects its outputs: 2 -> 1 with -1
    let out = Readings {
        arc_direction: ArcDirection::Outputs,
        ..r
    };
    let w = decode(&g, &out, KEY).weights;
    assert_eq!(w[n], -1.0, "node 1 is an inhibitory output of node 2");
    assert_eq!(w[1], 0.0);
}

#[test]
fn recurrent_weights_plus_one_or_arc_sign_by_hand() {
    let g = pair("7R");
    let r = Readings::default();
    let n = 16;
    let w = decode(&g, &r, KEY).weights;
    assert!(
        (0..n * n).filter(|k| k / n != k % n).all(|k| w[k] == 1.0),
        "every pair +1"
    );
    let signed = Readings {
        recurrent_weights: RecurrentWeights::ArcSign,
        ..r
    };
    let w = decode(&g, &signed, KEY).weights;
    assert_eq!(w[1], -1.0, "1 -> 2 inside 2's inhibitory arc only");
    let negatives = (0..n * n).filter(|k| k / n != k % n && w[*k] < 0.0).count();
    assert_eq!(negatives, 1);
    assert!((0..n * n)
        .filter(|k| k / n != k % n && *k != 1)
        .all(|k| w[k] == 1.0));
}

#[test]
fn center_crossing_clipped_or_not() {
    let net = types::by_id("2R").unwrap();
    let clipped = Readings {
        center_crossing: CenterCrossing::Clipped,
        ..Readings::default()
    };
    let (w, b) = (
        net.gene_index("weights").unwrap(),
        net.gene_index("bias").unwrap(),
    );
    let mut outside = 0;
    for k in 0..20 {
        let a = Genome::random(
            net,
            &Readings::default(),
            &mut Stream::new("2R", 1, Purpose::InitialPopulation, k),
        );
        let c = Genome::random(
            net,
            &clipped,
            &mut Stream::new("2R", 1, Purpose::InitialPopulation, k),
        );
        for (na, nc) in a.values().iter().zip(&c.values()) {
            let theta = -na[w].weights().iter().sum::<f64>() / 2.0;
            assert_eq!(na[b].real(), theta);
            assert_eq!(nc[b].real(), theta.clamp(-2.0, 2.0));
            outside += (theta.abs() > 2.0) as usize;
        }
    }
    assert!(
        outside > 20,
        "eq. 4 often leaves [-2, 2] ({outside} biases)"
    );
}

/// How many nodes had their weight vector changed and how many another gene, per mutation.
fn mutation_shape(readings: &Readings) -> (usize, usize, usize) {
    let net = types::by_id("1R").unwrap();
    let wi = net.gene_index("weights").unwrap();
    let (mut weights_only, mut other_only, mut both) = (0, 0, 0);
    for k in 0..300 {
        let g = Genome::random(
            net,
            readings,
            &mut Stream::new("1R", 2, Purpose::InitialPopulation, k),
        );
        let mut h = g.clone();
        let mut rng = Stream::new("1R", 2, Purpose::Tournament, k);
        let nodes = ga::mutate(
            &mut h,
            net,
            readings,
            &gaswalk::settings::GaParams::default(),
            &mut rng,
        );
        for i in nodes {
            let w = g.value(i, wi) != h.value(i, wi);
            let other = (0..net.genes.len()).any(|x| x != wi && g.value(i, x) != h.value(i, x));
            match (w, other) {
                (true, false) => weights_only += 1,
                (false, true) => other_only += 1,
                (true, true) => both += 1,
                _ => {}
            }
        }
    }
    (weights_only, other_only, both)
}

#[test]
fn weight_mutation_all_weights_or_one_gene() {
    // 1R nodes: weights, tau, bias. all_weights: the weights always move, plus one of tau or
    // bias; one_gene: one of the three, so the weights move in about a third of the nodes.
    let (w, o, b) = mutation_shape(&Readings::default());
    // (a tau exponent at its clamp can leave the other gene unchanged, hence a few w-only)
    assert_eq!(o, 0, "the weights always move");
    assert!(
        w * 50 < b,
        "weights and one other gene: {b} nodes, weights only {w}"
    );
    let one = Readings {
        weight_mutation: WeightMutation::OneGene,
        ..Readings::default()
    };
    let (w, o, b) = mutation_shape(&one);
    assert_eq!(b, 0, "never both");
    let share = w as f64 / (w + o) as f64;
    assert!(
        (share - 1.0 / 3.0).abs() < 0.06,
        "weights picked in {share:.2} of the nodes"
    );
}

#[test]
fn real_mutation_fixed_steps_or_gaussian() {
    let kind = Kind::Real {
        lo: -100.0,
        hi: 100.0,
        step_range: 10.0,
    };
    let mut steps = Vec::new();
    for how in [RealMutation::Fixed, RealMutation::Gaussian] {
        let mut rng = Stream::new("test", 0, Purpose::Tournament, 0);
        let mut s = Vec::new();
        for _ in 0..20_000 {
            let mut v = [0.0];
            ga::mutate_gene(
                &kind,
                &mut v,
                how,
                &gaswalk::settings::GaParams::default(),
                &mut rng,
            );
            s.push(v[0]);
        }
        steps.push(s);
    }
    // fixed: exactly +-0.1 (1 %) or +-0.4 (4 %) of the step range 10, 0.4 with probability 0.2
    assert!(steps[0]
        .iter()
        .all(|x| [0.1, 0.4].contains(&((x.abs() * 1e6).round() / 1e6))));
    let large = steps[0].iter().filter(|x| x.abs() > 0.2).count() as f64 / 20_000.0;
    assert!((large - 0.2).abs() < 0.02, "{large}");
    // gaussian: a mixture of N(0, 0.1) and N(0, 0.4): variance 0.8 * 0.01 + 0.2 * 0.16 = 0.04
    let var = steps[1].iter().map(|x| x * x).sum::<f64>() / 20_000.0;
    assert!((var - 0.04).abs() < 0.004, "variance {var}");
    assert!(
        steps[1].iter().filter(|x| x.abs() < 0.05).count() > 3000,
        "small steps occur"
    );
}

#[test]
fn tau_exponent_sets_printed_or_with_6() {
    let net = types::by_id("1R").unwrap();
    let ti = net.gene_index("tau").unwrap();
    let exps = |r: &Readings| -> std::collections::BTreeSet<i32> {
        (0..200)
            .flat_map(|k| {
                Genome::random(
                    net,
                    r,
                    &mut Stream::new("1R", 4, Purpose::InitialPopulation, k),
                )
                .values()
            })
            .map(|n| match n[ti] {
                Value::Tau { f, .. } => f,
                _ => unreachable!(),
            })
            .collect()
    };
    let printed: Vec<i32> = exps(&Readings::default()).into_iter().collect();
    assert_eq!(printed, vec![-10, -8, -6, -4, -2, 0, 2, 4, 8, 10]);
    let with6 = Readings {
        tau_exponents: TauExponents::With6,
        ..Readings::default()
    };
    let all: Vec<i32> = exps(&with6).into_iter().collect();
    assert_eq!(all, vec![-10, -8, -6, -4, -2, 0, 2, 4, 6, 8, 10]);
}

#[test]
fn hybrid_genes_compact_or_the_gasnet_block() {
    let block = Readings {
        hybrid_genes: HybridGenes::GasnetBlock,
        ..Readings::default()
    };
    for id in ["8R", "13I"] {
        let net = types::by_id(id).unwrap();
        assert_eq!(net.genes.len(), 12);
        let wide = types::under(net, &block);
        assert_eq!(wide.genes.len(), 16, "{id}");
        for g in ["te", "ce", "s", "emission_radius"] {
            assert!(
                !wide.genes[wide.gene_index(g).unwrap()].expressed,
                "{id} {g} inert"
            );
        }
        // the same network from both: the 12 shared genes decode identically
        let g16 = Genome::random(
            wide,
            &block,
            &mut Stream::new(id, 0, Purpose::InitialPopulation, 0),
        );
        let nodes12: Vec<Vec<Value>> = g16
            .values()
            .iter()
            .map(|n| {
                net.genes
                    .iter()
                    .map(|s| n[wide.gene_index(s.name).unwrap()].clone())
                    .collect()
            })
            .collect();
        let g12 = Genome::from_values(net, &nodes12).unwrap();
        let (p16, p12) = (
            decode(&g16, &block, KEY),
            decode(&g12, &Readings::default(), KEY),
        );
        assert_eq!(p16.weights, p12.weights);
        let lay = gaswalk::phenotype::layout_for(net, GasNetInput::Paper, &block);
        assert_eq!(
            p16.params(&lay),
            p12.params(&lay),
            "{id}: the gas genes are inert"
        );
        // a genome file of the 16-gene form is read as that form
        let back = Genome::from_json(&g16.to_json(), "test").unwrap();
        assert_eq!(back, g16);
        assert_eq!(back.net.genes.len(), 16);
    }
    assert_eq!(
        types::under(types::by_id("9R").unwrap(), &block)
            .genes
            .len(),
        16,
        "9R is already the block"
    );
}

#[test]
fn readings_are_recorded_and_unknown_values_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(
        &cfg,
        "arc_direction = \"outputs\"\nfall = \"hip\"\ngasnet_input = \"source_input\"\n",
    )
    .unwrap();
    let out = dir.path().join("r");
    let o = common::command()
        .args([
            "evolve",
            "--type",
            "6R",
            "--generations",
            "1",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["readings"]["arc_direction"], "outputs");
    assert_eq!(run["readings"]["pnn_signs"], "none");
    assert_eq!(run["fall"], "hip");
    assert_eq!(run["gasnet_input"], "source_input");
    assert_eq!(run["readings"].as_object().unwrap().len(), KEYS.len());
    for (key, bad) in [
        ("arc_direction", "sideways"),
        ("real_mutation", "cauchy"),
        ("fall", "knee"),
        ("hybrid_genes", "5"),
    ] {
        std::fs::write(&cfg, format!("{key} = \"{bad}\"\n")).unwrap();
        let o = common::command()
            .args([
                "study",
                "--config",
                cfg.to_str().unwrap(),
                "--out",
                dir.path().join("x").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{key}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(key) && err.contains(bad), "{err}");
        let allowed =
            Readings::values_of(key).unwrap_or(if key == "fall" { &["com", "hip"] } else { &[] });
        assert!(allowed.iter().all(|v| err.contains(v)), "{err}");
        assert!(!dir.path().join("x").exists(), "nothing written");
    }
}

/// The table of readings is what the documentation shows: every reading (the nine of
/// `readings::KEYS`, `gasnet_input` and `fall`) is a row of docs/model.md section 8 that
/// names its default first and every other value, and a line of README's configuration
/// with its default.
#[test]
fn every_reading_of_the_table_is_documented_with_its_values() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = std::fs::read_to_string(root.join("docs/model.md")).unwrap();
    let section = model
        .split("## 8. Readings")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("docs/model.md has section 8, Readings");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let mut all: Vec<(&str, &[&str])> = KEYS
        .iter()
        .map(|k| (*k, Readings::values_of(k).unwrap()))
        .collect();
    all.push(("gasnet_input", &gaswalk::settings::GASNET_INPUTS));
    all.push(("fall", &gaswalk::settings::FALLS));
    assert_eq!(all.len(), 11);
    for (key, values) in all {
        let row = section
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}` |")))
            .unwrap_or_else(|| panic!("docs/model.md section 8 has no row for `{key}`"));
        let cells: Vec<&str> = row.split(" | ").collect();
        assert!(
            cells[1].starts_with(&format!("`{}`", values[0])),
            "{key}: the default `{}` first: {row}",
            values[0]
        );
        for v in &values[1..] {
            assert!(
                cells[2].contains(&format!("`{v}`")),
                "{key}: value `{v}` in {row}"
            );
        }
        assert!(
            readme
                .lines()
                .any(|l| l.starts_with(&format!("{key} = \"{}\"", values[0]))),
            "README's configuration shows `{key} = \"{}\"`",
            values[0]
        );
    }
}
