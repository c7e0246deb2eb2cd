//! The GA of docs/model.md section 5 and the run files of `gaswalk evolve`: operators, the sequential
//! algorithm under exact batching, determinism across threads and lane widths, resume.

use crate::common;

use gaswalk::evaluate::evaluate_genomes;
use gaswalk::evolution::state::RunState;
use gaswalk::evolution::trial::Ending;
use gaswalk::ga;
use gaswalk::genome::{types, Genome};
use gaswalk::readings::Readings;
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use gaswalk::settings::RunSpec;
use gaswalk::settings::{Batching, POPULATION};
use std::path::Path;

fn short_eval(width: usize) -> EvalSettings {
    EvalSettings {
        steps: 120,
        lane_width: width,
        ..EvalSettings::default()
    }
}

#[test]
fn tournament_members_are_distinct_and_within_four_moves() {
    let mut far = 0;
    for n in 0..20_000 {
        let m = ga::draw_members(
            &gaswalk::settings::GaParams::default(),
            &mut ga::tournament_stream(types::by_id("1R").unwrap(), 5, n),
        );
        let [a, b] = m.others;
        assert!(
            a != m.principal && b != m.principal && a != b,
            "tournament {n}: {m:?}"
        );
        for c in [a, b] {
            let d = ga::torus_moves(m.principal, c, 10);
            assert!((1..=4).contains(&d), "tournament {n}: {d} moves");
            far = far.max(d);
        }
    }
    assert_eq!(far, 4, "walks of length 4 do reach 4 moves away");
    // the torus wraps: cell 0's neighbours include 9, 90 and 99
    assert_eq!(ga::torus_moves(0, 99, 10), 1);
    assert_eq!(ga::torus_moves(0, 55, 10), 5);
}

#[test]
fn principal_fittest_rule_and_weakest_replacement() {
    let net = types::by_id("6R").unwrap();
    let pop = ga::initial_population(
        net,
        1,
        &Readings::default(),
        &gaswalk::settings::GaParams::default(),
    );
    // fitness with many ties, so both branches and the tie rules are exercised
    let fitness: Vec<f64> = (0..POPULATION).map(|i| ((i * 37) % 7) as f64).collect();
    let (mut copies, mut crosses) = (0, 0);
    for n in 0..2000 {
        let o = ga::tournament(
            1,
            n,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
            &pop,
            &fitness,
        );
        let order = [
            o.members.principal,
            o.members.others[0],
            o.members.others[1],
        ];
        let f = order.map(|c| fitness[c]);
        let principal_fittest = f[0] >= f[1] && f[0] >= f[2];
        assert_eq!(o.from_principal, principal_fittest, "tournament {n}");
        let min = f.iter().cloned().fold(f64::INFINITY, f64::min);
        let weakest = (0..3).rev().find(|&k| f[k] == min).unwrap(); // ties: the later-drawn
        assert_eq!(o.target, order[weakest], "tournament {n}");
        if o.from_principal {
            copies += 1;
            assert_ne!(o.target, o.members.principal);
            // a mutated copy: differs from the principal in at most round(0.2 N) nodes
            let diff = (0..16)
                .filter(|&i| o.child.node(i) != pop[o.members.principal].node(i))
                .count();
            assert!(diff <= gaswalk::settings::GaParams::default().mutated_nodes(net.cells));
        } else {
            crosses += 1;
        }
    }
    assert!(
        copies > 100 && crosses > 100,
        "both branches happen ({copies}, {crosses})"
    );
}

#[test]
fn mutation_touches_exactly_round_of_a_fifth_of_the_nodes_and_stays_in_range() {
    for net in types::all() {
        let mut rng = Stream::new(net.id, 9, Purpose::Tournament, 0);
        let mut g = Genome::random(net, &Readings::default(), &mut rng);
        let k = (0.2 * net.cells as f64).round() as usize;
        assert_eq!(k, if net.cells == 32 { 6 } else { 3 });
        for _ in 0..200 {
            let before = g.clone();
            let touched = ga::mutate(
                &mut g,
                net,
                &Readings::default(),
                &gaswalk::settings::GaParams::default(),
                &mut rng,
            );
            assert_eq!(touched.len(), k, "{}", net.id);
            let mut sorted = touched.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(sorted.len(), k, "{}: distinct nodes", net.id);
            for i in 0..net.cells {
                if !touched.contains(&i) {
                    assert_eq!(g.node(i), before.node(i), "{}: node {i} untouched", net.id);
                }
            }
            assert!(g.validate().is_ok(), "{}: {:?}", net.id, g.validate());
        }
    }
}

#[test]
fn a_flat_genome_round_trips_and_refuses_a_fractional_index() {
    let r = Readings::default();
    for net in types::all() {
        let g = Genome::random(
            net,
            &r,
            &mut Stream::new(net.id, 3, Purpose::InitialPopulation, 0),
        );
        let flat = g.to_flat();
        assert_eq!(flat.len(), net.cells * net.node_width(), "{}", net.id);
        assert_eq!(Genome::from_flat(net, &flat).unwrap(), g, "{}", net.id);
        // node by node, through the values of the JSON file's form, the same numbers
        assert_eq!(
            Genome::from_values(net, &g.values()).unwrap(),
            g,
            "{}",
            net.id
        );
        let discrete = net.genes.iter().position(|s| {
            matches!(
                s.kind,
                gaswalk::genome::gene::Kind::Nominal { .. }
                    | gaswalk::genome::gene::Kind::Ordered { .. }
            )
        });
        if let Some(k) = discrete {
            let mut bad = flat.clone();
            bad[net.node_width() + net.gene_offset(k)] += 0.5; // node 2's index
            let e = Genome::from_flat(net, &bad).unwrap_err();
            assert!(
                e.contains("node 2") && e.contains("not a whole number"),
                "{}: {e}",
                net.id
            );
        }
        assert!(Genome::from_flat(net, &flat[1..]).is_err());
    }
}

#[test]
fn crossover_cuts_between_nodes() {
    let net = types::by_id("1R").unwrap();
    let a = Genome::random(
        net,
        &Readings::default(),
        &mut Stream::new(net.id, 1, Purpose::InitialPopulation, 0),
    );
    let b = Genome::random(
        net,
        &Readings::default(),
        &mut Stream::new(net.id, 1, Purpose::InitialPopulation, 1),
    );
    let mut cuts = std::collections::HashSet::new();
    let mut rng = Stream::new(net.id, 2, Purpose::Tournament, 0);
    for _ in 0..2000 {
        let c = ga::crossover(&a, &b, &mut rng);
        let from_a: Vec<bool> = (0..16).map(|i| c.node(i) == a.node(i)).collect();
        for i in 0..16 {
            assert!(
                c.node(i) == a.node(i) || c.node(i) == b.node(i),
                "node {i} comes whole from a parent"
            );
        }
        let cut = (1..16)
            .find(|&i| from_a[i] != from_a[0])
            .expect("both parents contribute");
        assert!(
            from_a[cut..].iter().all(|&x| x == from_a[cut]),
            "one cut point"
        );
        cuts.insert((cut, from_a[0]));
    }
    assert_eq!(
        cuts.len(),
        30,
        "all 15 inner cut points, either parent first"
    );
}

/// The paper's algorithm, one child at a time: play a tournament, evaluate, insert.
fn sequential_reference(
    net: &'static gaswalk::genome::types::NetType,
    seed: u64,
    generations: u64,
    eval: &EvalSettings,
) -> (Vec<f64>, Vec<Genome>) {
    let mut pop = ga::initial_population(
        net,
        seed,
        &Readings::default(),
        &gaswalk::settings::GaParams::default(),
    );
    let (o, _) = evaluate_genomes(&pop, seed, 0, eval);
    let mut fitness: Vec<f64> = o.iter().map(|x| x.fitness).collect();
    for n in 0..generations * POPULATION as u64 {
        let off = ga::tournament(
            seed,
            n,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
            &pop,
            &fitness,
        );
        let evaluation = POPULATION as u64 + n;
        let (o, _) = evaluate_genomes(std::slice::from_ref(&off.child), seed, evaluation, eval);
        pop[off.target] = off.child;
        fitness[off.target] = o[0].fitness;
    }
    (fitness, pop)
}

fn run_in_memory(
    net: &'static gaswalk::genome::types::NetType,
    seed: u64,
    generations: u64,
    batching: Batching,
    eval: &EvalSettings,
) -> RunState {
    let mut st = RunState::new(RunSpec {
        net,
        seed,
        generations,
        batching,
        eval: eval.clone(),
        ga: gaswalk::settings::GaParams::default(),
    });
    let mut batch_sizes = Vec::new();
    while !st.finished() {
        let p = st.pending();
        let genomes: Vec<Genome> = p.genomes().into_iter().cloned().collect();
        batch_sizes.push(genomes.len());
        let (o, _) = evaluate_genomes(&genomes, seed, st.evaluations, eval);
        st.complete(p, &o);
    }
    if batching == Batching::Exact {
        let mean = batch_sizes[1..].iter().sum::<usize>() as f64 / (batch_sizes.len() - 1) as f64;
        assert!(
            mean > 3.0 && mean < 20.0,
            "exact batches hold several tournaments ({mean:.1})"
        );
    }
    st
}

#[test]
fn exact_batching_reproduces_the_sequential_algorithm() {
    let eval = short_eval(16);
    for id in ["1R", "6R"] {
        let net = types::by_id(id).unwrap();
        let (fit, pop) = sequential_reference(net, 4, 3, &eval);
        let st = run_in_memory(net, 4, 3, Batching::Exact, &eval);
        assert_eq!(st.fitness, fit, "{id}: fitness of every cell");
        assert_eq!(st.population, pop, "{id}: every genome");
        // generation batching is a different algorithm: it does not match
        let g = run_in_memory(net, 4, 3, Batching::Generation, &eval);
        assert_ne!(g.population, pop, "{id}: generation batching differs");
    }
}

/// The out-of-order pipeline of `study`, in memory: outcomes come back in a scrambled order
/// (a fixed pseudo-random pick among the evaluations in flight).
fn run_pipelined(
    net: &'static gaswalk::genome::types::NetType,
    seed: u64,
    generations: u64,
    eval: &EvalSettings,
) -> (RunState, usize) {
    use gaswalk::pipeline::Pipeline;
    let mut st = RunState::new(RunSpec {
        net,
        seed,
        generations,
        batching: Batching::Exact,
        eval: eval.clone(),
        ga: gaswalk::settings::GaParams::default(),
    });
    let mut pipe = Pipeline::default();
    let mut flying: Vec<(u64, Genome)> = Vec::new();
    let mut pick = Stream::new("test", seed, Purpose::Tournament, 0);
    let mut most_in_flight = 0;
    let mut overlapped_generation_0 = false;
    let mut issued = Vec::new();
    while !st.finished() {
        pipe.issue(&st, &mut issued);
        for &e in &issued {
            flying.push((e, pipe.genome(e).clone()));
        }
        if st.evaluations >= POPULATION as u64 {
            most_in_flight = most_in_flight.max(pipe.in_flight());
        } else if flying.iter().any(|(e, _)| *e >= POPULATION as u64) {
            overlapped_generation_0 = true;
        }
        assert!(!flying.is_empty(), "the pipeline never stalls");
        let k = pick.below(flying.len());
        let (e, g) = flying.swap_remove(k);
        let (o, _) = evaluate_genomes(std::slice::from_ref(&g), seed, e, eval);
        pipe.deliver(e, o[0]);
        while pipe.commit(&mut st).1 {}
    }
    assert!(flying.is_empty());
    assert!(
        overlapped_generation_0,
        "tournaments start while generation 0 is out"
    );
    (st, most_in_flight)
}

#[test]
fn out_of_order_pipeline_reproduces_the_sequential_algorithm() {
    let eval = short_eval(16);
    for id in ["5R", "6R"] {
        let net = types::by_id(id).unwrap();
        let (fit, pop) = sequential_reference(net, 2, 2, &eval);
        let (st, most) = run_pipelined(net, 2, 2, &eval);
        assert_eq!(st.fitness, fit, "{id}: fitness of every cell");
        assert_eq!(st.population, pop, "{id}: every genome");
        // It really runs ahead: evaluations back but not committed settle the cells they
        // write (90-94 in flight here; 26-27 when only committed cells counted).
        eprintln!("{id}: at most {most} evaluations in flight");
        assert!(most >= 40, "{id}: at most {most} in flight");
    }
}

#[test]
fn initial_population_fitness_is_identical_at_lane_widths_1_8_16() {
    for id in ["2R", "4R", "9R", "11I"] {
        let pop = ga::initial_population(
            types::by_id(id).unwrap(),
            3,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
        );
        let f = |w| {
            evaluate_genomes(&pop, 3, 0, &short_eval(w))
                .0
                .iter()
                .map(|o| o.fitness.to_bits())
                .collect::<Vec<_>>()
        };
        let scalar = f(1);
        assert_eq!(scalar, f(8), "{id}");
        assert_eq!(scalar, f(16), "{id}");
    }
}

#[test]
fn an_exploding_genome_gets_a_finite_fitness_and_a_warning() {
    // A contact spring far too stiff for the 1 ms step: the explicit integrator blows up.
    let mut eval = short_eval(16);
    eval.model.set("ground_stiffness", 5e8).unwrap();
    let pop = ga::initial_population(
        types::by_id("1R").unwrap(),
        0,
        &Readings::default(),
        &gaswalk::settings::GaParams::default(),
    );
    let (o, _) = evaluate_genomes(&pop[..20], 0, 0, &eval);
    assert!(o.iter().any(|x| x.ending == Ending::Exploded), "{o:?}");
    assert!(o.iter().all(|x| x.fitness.is_finite()));
    assert!(o
        .iter()
        .filter(|x| x.ending == Ending::Exploded)
        .all(|x| x.fitness == 0.0));
    let mut st = RunState::new(RunSpec {
        net: pop[0].net,
        seed: 0,
        generations: 1,
        batching: Batching::Exact,
        eval: eval.clone(),
        ga: gaswalk::settings::GaParams::default(),
    });
    let p = st.pending();
    let genomes: Vec<Genome> = p.genomes().into_iter().cloned().collect();
    let (o, _) = evaluate_genomes(&genomes, 0, 0, &eval);
    st.complete(p, &o);
    assert!(st.warnings > 0);
    assert!(st.history[0].stats.mean.is_finite());
}

// ---- the binary: result files, threads, resume ----

const RESULT_FILES: [&str; 4] = [
    "run.json",
    "generations.csv",
    "final_best.json",
    "peak.json",
];

fn gaswalk(args: &[&str], threads: usize) -> std::process::Output {
    common::command()
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("gaswalk runs")
}

fn config(dir: &Path) -> String {
    let p = dir.join("fast.toml");
    std::fs::write(&p, "trial_steps = 160\n").unwrap();
    p.display().to_string()
}

fn read(dir: &Path, f: &str) -> Vec<u8> {
    std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", dir.display()))
}

#[test]
fn same_seed_same_files_whatever_the_thread_count_and_lane_width() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path());
    let dirs: Vec<_> = ["a", "b", "c", "d"]
        .iter()
        .map(|d| tmp.path().join(d))
        .collect();
    let runs = [
        (&dirs[0], 1, "16"),
        (&dirs[1], 2, "16"),
        (&dirs[2], 2, "16"),
        (&dirs[3], 2, "8"),
    ];
    for (dir, threads, width) in runs {
        let out = gaswalk(
            &[
                "evolve",
                "--type",
                "9R",
                "--seed",
                "2",
                "--generations",
                "3",
                "--config",
                &cfg,
                "--lane-width",
                width,
                "--out",
                dir.to_str().unwrap(),
            ],
            threads,
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for f in RESULT_FILES {
        let a = read(&dirs[0], f);
        for d in &dirs[1..] {
            assert_eq!(a, read(d, f), "{f} differs in {}", d.display());
        }
    }
    let csv = String::from_utf8(read(&dirs[0], "generations.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "header and generations 0..=3");
}

#[test]
fn a_killed_run_resumes_to_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = config(tmp.path());
    let whole = tmp.path().join("whole");
    let cut = tmp.path().join("cut");
    let args = |d: &Path| -> Vec<String> {
        [
            "evolve",
            "--type",
            "1R",
            "--seed",
            "5",
            "--generations",
            "12",
            "--config",
            &cfg,
            "--out",
            d.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let out = gaswalk(
        &args(&whole).iter().map(String::as_str).collect::<Vec<_>>(),
        2,
    );
    assert!(out.status.success());
    // Start the same run, kill it once a few generations are checkpointed, then resume.
    let mut child = common::command()
        .args(args(&cut))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    loop {
        let lines = std::fs::read_to_string(cut.join("generations.csv"))
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if lines >= 4 || started.elapsed().as_secs() > 60 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let killed_early = !cut.join("final_best.json").exists();
    let out = gaswalk(
        &args(&cut).iter().map(String::as_str).collect::<Vec<_>>(),
        2,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in RESULT_FILES {
        assert_eq!(read(&whole, f), read(&cut, f), "{f} after resume");
    }
    assert!(
        killed_early,
        "the run was killed before it finished (make it longer if this fails)"
    );
    // A finished run is not rerun; other settings are refused with the setting named.
    let again = gaswalk(
        &args(&cut).iter().map(String::as_str).collect::<Vec<_>>(),
        2,
    );
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("already finished"));
    // (fewer generations than the run has would discard results)
    std::fs::remove_file(cut.join("final_best.json")).unwrap();
    let mut other = args(&cut);
    other[6] = "11".into();
    let refused = gaswalk(&other.iter().map(String::as_str).collect::<Vec<_>>(), 2);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("generations"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
}

#[test]
fn bad_input_is_rejected_with_exit_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let p = |name: &str, text: &str| {
        let f = tmp.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.display().to_string()
    };
    let good =
        String::from_utf8(gaswalk(&["random-genome", "--type", "6R", "--seed", "1"], 1).stdout)
            .unwrap();
    let mut wrong_range: serde_json::Value = serde_json::from_str(&good).unwrap();
    wrong_range["nodes"][3]["bias"] = serde_json::json!(7.5);
    let mut short: serde_json::Value = serde_json::from_str(&good).unwrap();
    short["nodes"].as_array_mut().unwrap().pop();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["inspect".into(), p("g1.json", "{not json")],
            "not valid JSON",
        ),
        (
            vec![
                "inspect".into(),
                p("g2.json", &good.replace("\"6R\"", "\"99X\"")),
            ],
            "unknown network type",
        ),
        (
            vec!["inspect".into(), p("g3.json", &wrong_range.to_string())],
            "node 4, gene `bias`",
        ),
        (
            vec!["inspect".into(), p("g4.json", &short.to_string())],
            "has 16 nodes",
        ),
        (
            vec!["evolve".into(), "--type".into(), "17Q".into()],
            "unknown network type",
        ),
        (
            vec![
                "evolve".into(),
                "--type".into(),
                "1R".into(),
                "--config".into(),
                p("c1.toml", "trial_steps = -3\n"),
            ],
            "trial_steps",
        ),
        (
            vec![
                "evolve".into(),
                "--type".into(),
                "1R".into(),
                "--config".into(),
                p("c2.toml", "[model]\nthigh_mass = -1.0\n"),
            ],
            "thigh_mass",
        ),
        (
            vec![
                "evolve".into(),
                "--type".into(),
                "1R".into(),
                "--config".into(),
                p("c3.toml", "colour = 3\n"),
            ],
            "unknown key",
        ),
        (
            vec![
                "evolve".into(),
                "--type".into(),
                "1R".into(),
                "--lane-width".into(),
                "5".into(),
            ],
            "lane width",
        ),
        (
            vec!["study".into(), "--seeds".into(), "3-1".into()],
            "seed list",
        ),
        (
            vec!["study".into(), "--shard".into(), "4/3".into()],
            "shard",
        ),
        (
            vec![
                "simulate".into(),
                p("s1.toml", "[initial]\nq = [1.0, 2.0]\n"),
            ],
            "initial.q",
        ),
        (
            vec![
                "simulate".into(),
                p("s2.toml", "[model]\nshank_mass = nan\n"),
            ],
            "shank_mass",
        ),
        (
            vec!["simulate".into(), p("s3.toml", "speed = 1\n")],
            "unknown key",
        ),
    ];
    for (args, needle) in cases {
        let out = gaswalk(&args.iter().map(String::as_str).collect::<Vec<_>>(), 1);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: message `{err}` should mention `{needle}`"
        );
        assert!(!err.contains("panicked"), "{args:?}");
    }
}

#[test]
fn replay_reproduces_the_evaluators_fitness() {
    let eval = short_eval(16);
    for id in ["1R", "4R", "6R", "13I"] {
        let pop = ga::initial_population(
            types::by_id(id).unwrap(),
            11,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
        );
        let (o, _) = evaluate_genomes(&pop[..12], 11, 0, &eval);
        for (i, (g, out)) in pop[..12].iter().zip(&o).enumerate() {
            let key = gaswalk::rng::WeightsKey {
                seed: 11,
                evaluation: i as u64,
            };
            let r = gaswalk::replay::replay(g, key, &eval, eval.steps);
            assert_eq!(r.fitness.to_bits(), out.fitness.to_bits(), "{id}");
            assert_eq!(
                r.ended_at.is_some(),
                out.ending != Ending::Completed,
                "{id}"
            );
            assert_eq!(r.samples.len(), eval.steps + 1);
        }
    }
}

/// `decision::decide` over every state a run folder and its force journal can be in, on
/// snapshots written by hand (no filesystem): the decision, the files it reads, what it says,
/// or the refusal. One row per state.
#[test]
fn the_decision_of_every_folder_state_is_the_table_s() {
    use gaswalk::error::Error;
    use gaswalk::evolution::decision::{
        decide, Asked, Decided, Decision::*, FilesSeen, Journal::*, JournalSeen, Snapshot, View::*,
    };
    use gaswalk::settings::{RunSpec, Settings};
    // a run's settings, typed: 1R seed 0 with the defaults but these two
    let settings = |generations: u64, steps: usize| {
        let net = gaswalk::genome::types::find("1R").unwrap();
        let mut spec = gaswalk::study::run_spec(net, 0, &Settings::default());
        spec.generations = generations;
        spec.eval.steps = steps;
        spec
    };
    let asked_spec = settings(6, 800);
    let asked = Asked { spec: &asked_spec };
    let unfinished = || FilesSeen {
        finished: false,
        final_best_broken: None,
        run_json: None,
        history_broken: None,
    };
    let finished = |generations: u64, steps: usize| FilesSeen {
        finished: true,
        final_best_broken: None,
        run_json: Some(Ok(settings(generations, steps))),
        history_broken: None,
    };
    let journal = |old: FilesSeen, intent: Option<RunSpec>, done: bool| {
        let old_settings = old.run_json.as_ref().and_then(|r| r.as_ref().ok().cloned());
        Some(JournalSeen {
            old,
            old_settings,
            done,
            intent,
            checkpoint_settings: None,
            has_checkpoint: false,
        })
    };
    let folder = |here: FilesSeen, journal: Option<JournalSeen>| Snapshot {
        path: "r".into(),
        here,
        journal,
    };
    let ok = |journal, decision, view| {
        Ok::<Decided, String>(Decided {
            journal,
            decision,
            view,
        })
    };
    let refused = |words: &str| Err::<Decided, String>(words.to_string());
    // (state, force, what it gives, a word of what it says); a journal of 0.1.0 killed while
    // setting aside is restored: here the old run it restores has other settings
    let other = settings(6, 400);
    type Row<'a> = (
        &'a str,
        Snapshot,
        bool,
        std::result::Result<Decided, String>,
        &'a str,
    );
    let rows: Vec<Row> = vec![
        (
            "empty folder",
            folder(unfinished(), None),
            false,
            ok(Keep, StartOrResume, Here),
            "",
        ),
        (
            "finished, same settings",
            folder(finished(6, 800), None),
            false,
            ok(Keep, Finished, Here),
            "",
        ),
        (
            "finished, fewer generations",
            folder(finished(4, 800), None),
            false,
            ok(Keep, Extend, Here),
            "",
        ),
        (
            "finished, more generations",
            folder(finished(9, 800), None),
            false,
            refused("finished with 9 generations"),
            "",
        ),
        (
            "finished, other settings",
            folder(finished(6, 400), None),
            false,
            refused("other settings: trial_steps"),
            "",
        ),
        (
            "finished, other settings, --force",
            folder(finished(6, 400), None),
            true,
            ok(Keep, Replace, Here),
            "",
        ),
        (
            "final_best.json not a result",
            folder(
                FilesSeen {
                    final_best_broken: Some("final_best.json: cut".into()),
                    run_json: None,
                    ..finished(6, 800)
                },
                None,
            ),
            false,
            ok(Keep, StartOrResume, Here),
            "not a finished result",
        ),
        (
            "history damaged",
            folder(
                FilesSeen {
                    history_broken: Some("generations.csv: 3 rows".into()),
                    ..finished(6, 800)
                },
                None,
            ),
            false,
            ok(Keep, StartOrResume, Here),
            "rewrites it",
        ),
        (
            "run.json not JSON",
            folder(
                FilesSeen {
                    run_json: Some(Err(Error::Input("r/run.json: not valid JSON".into()))),
                    ..finished(6, 800)
                },
                None,
            ),
            false,
            refused("not valid JSON"),
            "",
        ),
        (
            "force journal, the old command",
            folder(
                unfinished(),
                journal(finished(6, 800), Some(other.clone()), true),
            ),
            false,
            ok(Restore, Finished, OldRun),
            "restoring it",
        ),
        (
            "force journal killed before set-aside was done, the forced command",
            folder(
                unfinished(),
                journal(finished(6, 400), Some(asked_spec.clone()), false),
            ),
            false,
            ok(Keep, Replace, Here),
            "finishing an interrupted --force",
        ),
        (
            "force journal after set-aside, the forced command",
            folder(
                unfinished(),
                journal(finished(6, 400), Some(asked_spec.clone()), true),
            ),
            false,
            ok(Keep, StartOrResume, Here),
            "",
        ),
        (
            "force journal, a third command",
            folder(
                unfinished(),
                journal(finished(6, 400), Some(settings(6, 300)), true),
            ),
            false,
            refused("a --force of this run was interrupted"),
            "",
        ),
        (
            "force journal, a third generation count before the forced run's checkpoint",
            folder(
                unfinished(),
                journal(finished(6, 400), Some(settings(8, 800)), true),
            ),
            false,
            refused("a --force of this run was interrupted"),
            "",
        ),
        (
            "force journal, --force again",
            folder(
                unfinished(),
                journal(finished(6, 400), Some(settings(6, 300)), true),
            ),
            true,
            ok(Keep, Replace, Here),
            "",
        ),
        (
            "journal of 0.1.0 killed while setting aside (no intent, no mark)",
            folder(unfinished(), journal(finished(6, 400), None, false)),
            false,
            refused("this finished run was made with other settings"),
            "",
        ),
    ];
    for (state, snapshot, force, want, says) in rows {
        let mut notes = Vec::new();
        let got = decide(&snapshot, &asked, force, &mut notes);
        match (&got, &want) {
            (Ok(g), Ok(w)) => assert_eq!(g, w, "{state}"),
            (Err(e), Err(words)) => assert!(e.to_string().contains(words.as_str()), "{state}: {e}"),
            _ => panic!("{state}: got {got:?}, want {want:?}"),
        }
        assert!(notes.join("\n").contains(says), "{state}: says {notes:?}");
        assert!(says.is_empty() || !notes.is_empty(), "{state}");
    }
}
