//! The network equations of docs/model.md section 3 on cases worked by hand, lane-width parity for every
//! type, the genome file format and the totality of decoding.

use gaswalk::readings::Readings;
use gaswalk::rng::WeightsKey;
const KEY0: WeightsKey = WeightsKey {
    seed: 0,
    evaluation: 0,
};
use gaswalk::evaluate::evaluate;
use gaswalk::genome::gene::{Kind, Value};
use gaswalk::genome::types::{self, SensorLayout, GAINS};
use gaswalk::genome::Genome;
use gaswalk::kernels::nets;
use gaswalk::kernels::nets::gasnet::{gain_from_index, modulated_index};
use gaswalk::kernels::nets::layout::{Family, GasNetInput, Layout};
use gaswalk::kernels::nets::plasticity::{delta, Rule};
use gaswalk::kernels::nets::pnn::gas_factor;
use gaswalk::phenotype::{arc_connections, decode};
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use glam::DVec2;
use proptest::prelude::*;
use std::f64::consts::PI;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn sigma(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

#[test]
fn ctrnn_two_nodes_one_step_by_hand() {
    // Nodes 1 and 2 of a 16-node CTRNN; every other weight 0. Node 2 is a right-foot
    // sensor in the R layout, so I_2 = 1 with the right foot down.
    let lay = Layout::new(
        Family::Ctrnn,
        16,
        SensorLayout::R.sensors(),
        GasNetInput::Paper,
    );
    let n = 16;
    let mut blk = vec![0.0f32; lay.stride];
    for i in 0..n {
        blk[lay.inv_tau + i] = 1.0;
    }
    blk[lay.w] = 1.0; // w_11
    blk[lay.w + n] = -2.0; // w_21 (node 2 -> node 1)
    blk[lay.w + 1] = 0.5; // w_12
    blk[lay.w + n + 1] = 1.5; // w_22
    blk[lay.theta] = 0.1;
    blk[lay.theta + 1] = -0.2;
    blk[lay.inv_tau] = 0.5; // tau_1 = 2
    blk[lay.inv_tau + 1] = 0.25; // tau_2 = 4
    blk[lay.y] = 0.5;
    blk[lay.y + 1] = -0.3;
    nets::step::<f32>(&lay, &mut blk, [0.0, 1.0]);
    // By hand: sigma(0.6) = 0.645656, sigma(-0.5) = 0.377541
    // y1 = 0.5 + (1/2)(-0.5 + 1 * 0.645656 - 2 * 0.377541 + 0) = 0.195287
    // y2 = -0.3 + (1/4)(0.3 + 0.5 * 0.645656 + 1.5 * 0.377541 + 1) = 0.247285
    assert!(
        close(blk[lay.y] as f64, 0.195287, 2e-6),
        "y1 = {}",
        blk[lay.y]
    );
    assert!(
        close(blk[lay.y + 1] as f64, 0.247285, 2e-6),
        "y2 = {}",
        blk[lay.y + 1]
    );
    // same by the formula in f64
    let (s1, s2) = (sigma(0.6), sigma(-0.5));
    assert!(close(
        blk[lay.y] as f64,
        0.5 + 0.5 * (-0.5 + s1 - 2.0 * s2),
        1e-6
    ));
    // a node with no inputs decays toward 0 (y = 0 stays 0; node 3 has I = 1 from the left foot)
    assert!(close(blk[lay.y + 2] as f64, 0.0, 0.0));
}

#[test]
fn gas_emitter_builds_up_and_decays_as_eqs_16_to_18() {
    let lay = Layout::new(
        Family::GasNet {
            leaky: false,
            gas: true,
        },
        16,
        SensorLayout::R.sensors(),
        GasNetInput::Paper,
    );
    let n = 16;
    let mut blk = vec![0.0f32; lay.stride];
    for j in 0..n {
        blk[lay.gain0 + j] = 6.0; // k = 0: outputs are tanh(bias)
        blk[lay.inv_s + j] = 1.0;
    }
    // node 1 emits gas 1 electrically, s = 4 steps; node 2 sits where e^(-2d/r) = 0.5
    blk[lay.trig_elec] = 1.0;
    blk[lay.gas1] = 1.0;
    blk[lay.inv_s] = 0.25;
    blk[lay.falloff + 1] = 0.5;
    blk[lay.theta] = 1.0; // tanh(1) = 0.76 > 0.5: emits from the end of step 0
    let mut c = Vec::new();
    for step in 0..8 {
        if step == 3 {
            blk[lay.theta] = -1.0; // output below 0.5 from step 3: emission stops, t_s = 3
        }
        nets::step::<f32>(&lay, &mut blk, [0.0, 0.0]);
        c.push(blk[lay.c1 + 1] as f64);
        assert_eq!(blk[lay.c1] as f64, 0.0, "a node ignores its own gas");
        assert_eq!(blk[lay.c2 + 1] as f64, 0.0, "only gas 1 is emitted");
    }
    // T(t): 0 at t=0; H(t/4) while emitting (t = 1, 2, 3); then H(H(3/4) - H((t-3)/4)).
    let expected = [0.0, 0.125, 0.25, 0.375, 0.25, 0.125, 0.0, 0.0];
    for (t, (got, want)) in c.iter().zip(expected).enumerate() {
        assert!(
            close(*got, want, 1e-7),
            "step {t}: concentration {got}, by hand {want}"
        );
    }
}

#[test]
fn gain_index_at_chosen_concentrations() {
    for (p, k) in GAINS.iter().enumerate() {
        assert_eq!(gain_from_index(p as f32) as f64, *k, "P[{p}]");
    }
    let cases = [
        (6.0, 0.5, 0.0, 9.0),   // floor(6 + 0.5 * 6) = 9 -> 0.5
        (3.0, 0.0, 0.5, 1.0),   // floor(3 - 1.5) = 1 -> -2
        (10.0, 1.0, 0.0, 12.0), // full gas 1 drives the index to 12 (k = 4)
        (2.0, 0.0, 1.0, 0.0),   // full gas 2 to 0 (k = -4)
        (6.0, 0.25, 0.25, 6.0), // floor(6 + 1.5 - 1.5) = 6 -> 0
        (5.0, 0.1, 0.0, 5.0),   // floor(5.7) = 5
        (12.0, 0.0, 0.0, 12.0),
    ];
    for (p0, c1, c2, want) in cases {
        assert_eq!(
            modulated_index(p0 as f32, c1 as f32, c2 as f32) as f64,
            want,
            "p0 {p0}, c1 {c1}, c2 {c2}"
        );
    }
    assert_eq!(gain_from_index(modulated_index(6.0f32, 0.5, 0.0)), 0.5);
}

#[test]
fn hebbian_rules_one_step_by_hand() {
    let rule = |k: usize| {
        Rule::<f32>::load(
            (k == 1) as u8 as f32,
            (k == 2) as u8 as f32,
            (k == 3) as u8 as f32,
        )
    };
    let (w, x, y) = (0.3f32, 0.8f32, 0.6f32);
    // plain Hebb (1-w) x y = 0.7 * 0.48 = 0.336
    assert!(close(delta(&rule(0), w, x, y) as f64, 0.336, 1e-6));
    // postsynaptic w (x-1) y + (1-w) x y = -0.036 + 0.336 = 0.300
    assert!(close(delta(&rule(1), w, x, y) as f64, 0.300, 1e-6));
    // presynaptic w x (y-1) + (1-w) x y = -0.096 + 0.336 = 0.240
    assert!(close(delta(&rule(2), w, x, y) as f64, 0.240, 1e-6));
    // covariance: F = tanh(4 (1 - 0.2) - 2) = tanh(1.2) = 0.833655 > 0: (1-w) F = 0.583559
    assert!(close(delta(&rule(3), w, x, y) as f64, 0.583559, 2e-6));
    // covariance with F < 0: x = 0.9, y = 0.1: F = tanh(-1.2): w F = -0.250097
    assert!(close(delta(&rule(3), w, 0.9, 0.1) as f64, -0.250097, 2e-6));
}

#[test]
fn gas_ratio_factor_of_eqs_12_13() {
    let rule = |k: usize| {
        Rule::<f32>::load(
            (k == 1) as u8 as f32,
            (k == 2) as u8 as f32,
            (k == 3) as u8 as f32,
        )
    };
    assert!(
        close(gas_factor(&rule(0), 0.3, 0.1) as f64, 0.75, 1e-7),
        "plain Hebb: c1/(c1+c2)"
    );
    assert!(
        close(gas_factor(&rule(1), 0.3, 0.1) as f64, 0.25, 1e-7),
        "postsynaptic: c2/(c1+c2)"
    );
    assert_eq!(
        gas_factor(&rule(2), 0.3, 0.1),
        1.0,
        "presynaptic is not modulated"
    );
    assert_eq!(
        gas_factor(&rule(3), 0.3, 0.1),
        1.0,
        "covariance is not modulated"
    );
    assert_eq!(
        gas_factor(&rule(0), 0.0, 0.0),
        0.0,
        "no gas: no plain-Hebb learning"
    );
    assert_eq!(
        gas_factor(&rule(1), 0.0, 0.0),
        0.0,
        "no gas: no postsynaptic learning"
    );
}

#[test]
fn pnn_weights_adapt_without_gas_in_3r_but_not_in_4r() {
    // Every node plain Hebb, eta 0.9, no emitters: 3R learns, 4R (no gas anywhere) does not.
    for (family, learns) in [
        (Family::Pnn { gas: false }, true),
        (Family::Pnn { gas: true }, false),
    ] {
        let lay = Layout::new(family, 16, SensorLayout::R.sensors(), GasNetInput::Paper);
        let mut blk = vec![0.0f32; lay.stride];
        for i in 0..16 {
            blk[lay.sign + i] = 1.0;
            blk[lay.eta + i] = 0.9;
            if lay.inv_s != nets::layout::NONE {
                blk[lay.inv_s + i] = 1.0;
            }
        }
        for k in 0..256 {
            blk[lay.plastic0 + k] = 0.05;
        }
        lay.reset(&mut blk);
        nets::step::<f32>(&lay, &mut blk, [1.0, 1.0]);
        nets::step::<f32>(&lay, &mut blk, [1.0, 1.0]);
        let changed = (0..256).any(|k| blk[lay.plastic + k] != 0.05);
        assert_eq!(changed, learns, "{family:?}");
        // eq. 11: y = sigma(sum) + I: sensor nodes range in [0, 2]
        assert!(blk[lay.y + 1] > 1.0 && blk[lay.y + 1] <= 2.0);
    }
}

#[test]
fn arcs_on_hand_placed_nodes() {
    let pos = [
        DVec2::new(0.5, 0.5),
        DVec2::new(0.7, 0.6),
        DVec2::new(0.3, 0.5),
        DVec2::new(0.5, 0.9),
    ];
    // node 1: excitatory arc r 0.3 over bearings [0, 90 deg]; inhibitory r 0.25 over [90, 270]
    // node 2: no arcs; node 3: excitatory arc wrapping through 0 ([315, 405] deg), radius 0.5
    // node 4: both arcs covering node 1 (distance 0.4, bearing 270 deg): the weights cancel
    let arcs = [
        [0.3, PI / 2.0, 0.0, 0.25, PI, PI / 2.0],
        [0.0; 6],
        [0.5, PI / 2.0, 7.0 * PI / 4.0, 0.0, 0.0, 0.0],
        [
            0.45,
            0.2,
            3.0 * PI / 2.0 - 0.1,
            0.45,
            0.2,
            3.0 * PI / 2.0 - 0.1,
        ],
    ];
    let rec = [1, 0, 2, 0];
    let w = arc_connections(&pos, &arcs, &rec);
    let n = 4;
    let input = |j: usize, i: usize| w[j * n + i];
    assert_eq!(
        input(1, 0),
        1.0,
        "node 2 at bearing 26.6 deg, distance 0.224: excitatory input of node 1"
    );
    assert_eq!(
        input(2, 0),
        -1.0,
        "node 3 at bearing 180 deg, distance 0.2: inhibitory input of node 1"
    );
    assert_eq!(
        input(3, 0),
        0.0,
        "node 4 at distance 0.4: beyond both radii of node 1"
    );
    assert_eq!(input(0, 0), 1.0, "rec = +1");
    assert_eq!(input(2, 2), -1.0, "rec = -1");
    assert_eq!(input(0, 1), 0.0, "node 2 has no arcs");
    assert_eq!(
        input(0, 2),
        1.0,
        "bearing 0 from node 3 to node 1 lies inside a wrapping arc"
    );
    assert_eq!(
        input(1, 2),
        1.0,
        "bearing 14 deg from node 3 to node 2 lies inside it too"
    );
    assert_eq!(input(0, 3), 0.0, "both arcs: +1 - 1 = 0");
}

fn short_settings(width: usize) -> EvalSettings {
    EvalSettings {
        steps: 240,
        lane_width: width,
        ..EvalSettings::default()
    }
}

#[test]
fn every_type_gives_bit_identical_fitness_at_lane_widths_1_8_16() {
    for net in types::all() {
        let genomes: Vec<Genome> = (0..21)
            .map(|i| {
                Genome::random(
                    net,
                    &Readings::default(),
                    &mut Stream::new(net.id, 7, Purpose::InitialPopulation, i),
                )
            })
            .collect();
        let ph: Vec<_> = genomes
            .iter()
            .map(|g| decode(g, &Readings::default(), KEY0))
            .collect();
        let (scalar, _) = evaluate(net, &ph, &short_settings(1));
        let (w8, _) = evaluate(net, &ph, &short_settings(8));
        let (w16, _) = evaluate(net, &ph, &short_settings(16));
        let bits = |o: &[gaswalk::evolution::trial::Outcome]| {
            o.iter()
                .map(|x| (x.fitness.to_bits(), x.t_end.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&scalar), bits(&w8), "{}: f32 vs f32x8", net.id);
        assert_eq!(bits(&scalar), bits(&w16), "{}: f32 vs f32x16", net.id);
        // the trials are not all identical (the networks really act)
        assert!(
            scalar.iter().any(|o| o.fitness != scalar[0].fitness),
            "{}",
            net.id
        );
        // and the outcome of a genome does not depend on the batch it is in
        let (alone, _) = evaluate(net, &ph[5..6], &short_settings(16));
        assert_eq!(
            bits(&alone),
            bits(&scalar[5..6]),
            "{}: alone vs in a batch",
            net.id
        );
    }
}

#[test]
fn genome_json_round_trips_for_every_type() {
    for net in types::all() {
        let g = Genome::random(
            net,
            &Readings::default(),
            &mut Stream::new(net.id, 3, Purpose::InitialPopulation, 1),
        );
        let text = serde_json::to_string_pretty(&g.to_json()).unwrap();
        let back = Genome::from_json(&serde_json::from_str(&text).unwrap(), "test").unwrap();
        assert_eq!(g, back, "{}", net.id);
        assert_eq!(g.hash(), back.hash());
        let flat = Genome::from_flat(net, &g.to_flat()).unwrap();
        assert_eq!(g, flat);
    }
}

#[test]
fn center_crossing_biases_follow_eq_4() {
    let net = types::by_id("2R").unwrap();
    let g = Genome::random(
        net,
        &Readings::default(),
        &mut Stream::new(net.id, 1, Purpose::InitialPopulation, 0),
    );
    for node in &g.values() {
        let w = node[net.gene_index("weights").unwrap()].weights();
        let b = node[net.gene_index("bias").unwrap()].real();
        assert_eq!(b, -w.iter().sum::<f64>() / 2.0);
    }
    assert!(g.validate().is_ok());
}

#[test]
fn pnn_initial_weights_are_drawn_per_evaluation_not_per_genome() {
    // docs/model.md section 5: keyed by (type, seed, evaluation index), never by the genome
    let net = types::by_id("3R").unwrap();
    let r = Readings::default();
    let a = Genome::random(
        net,
        &r,
        &mut Stream::new(net.id, 1, Purpose::InitialPopulation, 0),
    );
    let b = Genome::random(
        net,
        &r,
        &mut Stream::new(net.id, 1, Purpose::InitialPopulation, 1),
    );
    let key = |seed, evaluation| WeightsKey { seed, evaluation };
    let w = |g: &Genome, k| decode(g, &r, k).plastic0;
    assert_eq!(
        w(&a, key(1, 7)),
        w(&a, key(1, 7)),
        "same evaluation, same weights"
    );
    assert_ne!(
        w(&a, key(1, 7)),
        w(&a, key(1, 8)),
        "another evaluation, other weights"
    );
    assert_ne!(
        w(&a, key(1, 7)),
        w(&a, key(2, 7)),
        "another seed, other weights"
    );
    assert_eq!(
        w(&a, key(1, 7)),
        w(&b, key(1, 7)),
        "the genome does not select them"
    );
    assert!(w(&a, key(1, 7)).iter().all(|x| (0.0..=0.1).contains(x)));
    // and 4R draws from its own stream (keyed by the type too)
    let net4 = types::by_id("4R").unwrap();
    let g4 = Genome::random(
        net4,
        &r,
        &mut Stream::new(net4.id, 1, Purpose::InitialPopulation, 0),
    );
    assert_ne!(decode(&g4, &r, key(1, 7)).plastic0, w(&a, key(1, 7)));
}

fn extreme_genome(net: &'static gaswalk::genome::types::NetType, high: bool) -> Genome {
    let nodes: Vec<Vec<Value>> = (0..net.cells)
        .map(|_| {
            net.genes
                .iter()
                .map(|s| match &s.kind {
                    Kind::Real { lo, hi, .. } => Value::Real(if high { *hi } else { *lo }),
                    Kind::Angle => Value::Real(if high {
                        0.9999 * std::f64::consts::TAU
                    } else {
                        0.0
                    }),
                    Kind::Ordered { values } => {
                        Value::Index(if high { values.len() - 1 } else { 0 })
                    }
                    Kind::Nominal { labels } => {
                        Value::Index(if high { labels.len() - 1 } else { 0 })
                    }
                    Kind::TimeConstant => Value::Tau {
                        f: if high { 10 } else { -10 },
                        r: if high { 1.0 } else { 0.0 },
                    },
                    Kind::Weights { lo, hi } => {
                        Value::Weights(vec![if high { *hi } else { *lo }; net.cells])
                    }
                })
                .collect()
        })
        .collect();
    Genome::from_values(net, &nodes).unwrap()
}

#[test]
fn extreme_genomes_decode_and_evaluate_to_finite_fitness() {
    for net in types::all() {
        for high in [false, true] {
            let g = extreme_genome(net, high);
            assert!(
                g.validate().is_ok(),
                "{} at its range ends is valid",
                net.id
            );
            let p = decode(&g, &Readings::default(), KEY0);
            let lay = gaswalk::phenotype::layout_for(net, GasNetInput::Paper, &Readings::default());
            assert!(p.params(&lay).iter().all(|v| v.is_finite()), "{}", net.id);
            let (o, _) = evaluate(net, &[p], &short_settings(16));
            assert!(o[0].fitness.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn decoding_is_total(type_index in 0usize..14, seed in any::<u64>(), mutations in 0usize..20) {
        let net = &types::all()[type_index];
        let mut rng = Stream::new(net.id, seed, Purpose::InitialPopulation, 0);
        let mut g = Genome::random(net, &Readings::default(), &mut rng);
        for _ in 0..mutations {
            gaswalk::ga::mutate(&mut g, net, &Readings::default(), &gaswalk::settings::GaParams::default(), &mut rng);
        }
        prop_assert!(g.validate().is_ok());
        let p = decode(&g, &Readings::default(), KEY0);
        let lay = gaswalk::phenotype::layout_for(net, GasNetInput::Paper, &Readings::default());
        let params = p.params(&lay);
        prop_assert_eq!(params.len(), lay.state_start);
        prop_assert!(params.iter().all(|v| v.is_finite()));
    }
}

/// The one-pass plasticity of 3R/4R/5R (`adapt_all`: one form for the three non-covariance
/// rules, F only for covariance lanes, lane-major) gives the bits of the per-synapse equations
/// (`delta` then `adapt`) at every lane width, for every rule mix and node count.
#[allow(clippy::needless_range_loop)] // lanes and nodes index several arrays at once
fn adapt_all_matches<L: gaswalk::kernels::Lane>(seed: u64) {
    use gaswalk::kernels::nets::layout::MAX_NODES;
    use gaswalk::kernels::nets::plasticity::{adapt, adapt_all};
    let mut rng = Stream::new("3R", seed, Purpose::InitialPopulation, 99);
    let mut u = || rng.uniform();
    for n in [13usize, 16, 21, 32] {
        let w_lanes = L::WIDTH;
        let mut weights = vec![L::zero(); n * n];
        let (mut x, mut y, mut rate) = (
            [L::zero(); MAX_NODES],
            [L::zero(); MAX_NODES],
            [L::zero(); MAX_NODES],
        );
        let mut rule_of = vec![[0usize; 16]; n]; // [node][lane] 0 plain, 1 post, 2 pre, 3 cov
        for l in 0..w_lanes {
            for k in 0..n * n {
                // a few weights at the bounds and below the floor
                let v = match (u() * 20.0) as u32 {
                    0 => 0.0,
                    1 => 1.0,
                    2 => 1e-20,
                    _ => u(),
                };
                weights[k] = weights[k].replace(l, v);
            }
            for j in 0..n {
                x[j] = x[j].replace(l, 2.0 * u()); // raw presynaptic reaches 2
                y[j] = y[j].replace(l, u());
                rate[j] = rate[j].replace(l, u());
                rule_of[j][l] = (u() * 4.0) as usize;
            }
        }
        let mut rules = [Rule::<L>::load(L::zero(), L::zero(), L::zero()); MAX_NODES];
        for i in 0..n {
            let flag = |r: usize| {
                let mut v = L::zero();
                for l in 0..w_lanes {
                    v = v.replace(l, (rule_of[i][l] == r) as u8 as f64);
                }
                v
            };
            rules[i] = Rule::load(flag(1), flag(2), flag(3));
        }
        let before = weights.clone();
        adapt_all(n, &mut weights, &x, &y, &rules, &rate);
        for l in 0..w_lanes {
            for j in 0..n {
                for i in 0..n {
                    let r = rule_of[i][l];
                    let rule = Rule::<f32>::load(
                        (r == 1) as u8 as f32,
                        (r == 2) as u8 as f32,
                        (r == 3) as u8 as f32,
                    );
                    let w = before[j * n + i].extract(l) as f32;
                    let dw = delta(&rule, w, x[j].extract(l) as f32, y[i].extract(l) as f32);
                    let want = adapt(w, rate[i].extract(l) as f32, dw);
                    let got = weights[j * n + i].extract(l) as f32;
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "n {n} lane {l} synapse {j}->{i} rule {r}"
                    );
                }
            }
        }
    }
}

#[test]
fn one_pass_plasticity_gives_the_equations_bits_at_every_width() {
    for seed in 0..3 {
        adapt_all_matches::<f32>(seed);
        adapt_all_matches::<wide::f32x8>(seed);
        adapt_all_matches::<wide::f32x16>(seed);
    }
}

/// The GasNet lists the report uses are derived from the families (`NetType::is_gasnet`,
/// `is_conventional_gasnet`) and are the sets Table 1 and the paper's results name.
#[test]
fn the_gasnet_sets_follow_from_the_families() {
    let ids = |f: fn(&gaswalk::genome::types::NetType) -> bool| -> Vec<&str> {
        gaswalk::genome::types::all()
            .iter()
            .filter(|t| t.paper_genes.is_some() && f(t))
            .map(|t| t.id)
            .collect()
    };
    assert_eq!(ids(|t| t.is_gasnet()), ["6R", "7R", "10I", "11I", "12I"]);
    assert_eq!(ids(|t| t.is_conventional_gasnet()), ["6R", "10I", "11I"]);
    assert_eq!(ids(|t| t.family.draws_fresh_weights()), ["3R", "4R"]);
    assert_eq!(
        ids(|t| t.family.has_gas()),
        ["4R", "6R", "7R", "9R", "10I", "11I", "12I", "14I"]
    );
}
