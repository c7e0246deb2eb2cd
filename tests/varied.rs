//! Evaluation under variation (docs/model.md section 13): a varied fitness is the minimum of
//! five single trials, each in the run's model with one constant changed, bit for bit, for
//! every type; a varied study gives the same files at every lane width, thread count and
//! batching; a varied record replays to its fitness away from its folder; bad input is
//! refused with exit 2 and nothing written.

use crate::common::{self, gw};
use gaswalk::evaluate::evaluate;
use gaswalk::genome::{types, Genome};
use gaswalk::phenotype::{decode, Phenotype};
use gaswalk::readings::{Evaluation, VARIED_TRIALS};
use gaswalk::records::genome_file::{open_genome, Given};
use gaswalk::rng::WeightsKey;
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use std::path::Path;

const VARIED: &str = "evaluation = \"varied\"\n";

/// The genomes of the parity test: every committed champion of the type (long trials that
/// move) and a few random genomes (short ones), with their weights keys.
fn genomes_of(id: &str) -> Vec<(Genome, WeightsKey)> {
    let net = types::by_id(id).unwrap();
    let mut out = Vec::new();
    for seed in 0..10 {
        let path = common::repo(&format!("docs/results/runs/{id}/seed{seed}/peak.json"));
        let f = open_genome(&path).unwrap();
        let ev = f.evaluation(Given::default()).unwrap();
        out.push((ev.genome, ev.key));
    }
    for i in 0..6 {
        let r = gaswalk::readings::Readings::default();
        let mut rng = Stream::new(id, 11, Purpose::InitialPopulation, i);
        let key = WeightsKey {
            seed: 11,
            evaluation: i,
        };
        out.push((Genome::random(net, &r, &mut rng), key));
    }
    out
}

/// The one constant of trial `k` changed in the model by hand, as a user would write it.
fn changed_by_hand(s: &EvalSettings, k: usize) -> EvalSettings {
    let mut e = EvalSettings {
        evaluation: Evaluation::Paper,
        ..s.clone()
    };
    match k {
        0 => {}
        1 => e.model.friction_mu *= 0.9375,
        2 => e.model.friction_mu *= 1.0625,
        3 => e.model.ground_stiffness *= 1.4,
        4 => e.model.ground_stiffness /= 1.4,
        _ => unreachable!(),
    }
    e
}

#[test]
fn a_varied_fitness_is_the_minimum_of_five_paper_trials_bit_for_bit_for_every_type() {
    assert_eq!(VARIED_TRIALS.len(), 5);
    let native = EvalSettings::default().lane_width;
    for net in types::all() {
        let items = genomes_of(net.id);
        let phenotypes: Vec<Phenotype> = items
            .iter()
            .map(|(g, k)| decode(g, &Default::default(), *k))
            .collect();
        let varied = EvalSettings {
            evaluation: Evaluation::Varied,
            lane_width: native,
            ..EvalSettings::default()
        };
        let (got, usage) = evaluate(net, &phenotypes, &varied);
        assert!(usage.useful_lane_steps > 0);
        let singles: Vec<Vec<f64>> = (0..5)
            .map(|k| {
                let e = changed_by_hand(&varied, k);
                evaluate(net, &phenotypes, &e)
                    .0
                    .iter()
                    .map(|o| o.fitness)
                    .collect()
            })
            .collect();
        let mut moved = 0;
        for (i, o) in got.iter().enumerate() {
            let each: Vec<f64> = (0..5).map(|k| singles[k][i]).collect();
            let min = each.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(
                o.fitness.to_bits(),
                min.to_bits(),
                "{} genome {i}: varied {} against the minimum of {each:?}",
                net.id,
                o.fitness
            );
            assert_eq!(o.trials.count, 5);
            for (k, f) in each.iter().enumerate() {
                assert_eq!(
                    o.trials.fitness[k].to_bits(),
                    f.to_bits(),
                    "{} {i} trial {k}",
                    net.id
                );
            }
            let first_min = each
                .iter()
                .position(|f| f.to_bits() == min.to_bits())
                .unwrap();
            assert_eq!(o.trials.worst, first_min, "{} {i}", net.id);
            if each.iter().any(|f| f.to_bits() != each[0].to_bits()) {
                moved += 1;
            }
        }
        // the trials differ (else the test would hold for any aggregation)
        assert!(
            moved >= 5,
            "{}: only {moved} genomes whose trials differ",
            net.id
        );
        // the same outcomes at a scalar lane
        let scalar = EvalSettings {
            lane_width: 1,
            ..varied.clone()
        };
        let again = evaluate(net, &phenotypes, &scalar).0;
        assert_eq!(got, again, "{}: lane width 1 against {native}", net.id);
    }
}

#[test]
fn the_paper_protocol_is_one_nominal_trial() {
    let s = EvalSettings::default();
    assert_eq!(s.evaluation, Evaluation::Paper);
    assert_eq!(s.trials_per_evaluation(), 1);
    assert_eq!(s.trial_model(0).unwrap(), s.model);
    let v = EvalSettings {
        evaluation: Evaluation::Varied,
        ..s.clone()
    };
    let m = v.trial_models().unwrap();
    assert_eq!(m.len(), 5);
    assert_eq!(m[1].friction_mu, 0.75);
    assert_eq!(
        m[2].friction_mu,
        0.8 * 1.0625,
        "the factor times the run's own value"
    );
    assert_eq!(m[3].ground_stiffness, 280000.0);
    assert_eq!(m[4].ground_stiffness, 200000.0 / 1.4);
}

fn study(dir: &Path, name: &str, extra: &[&str], threads: usize) -> std::path::PathBuf {
    let cfg = dir.join("varied.toml");
    std::fs::write(&cfg, VARIED).unwrap();
    let out = dir.join(name);
    let mut args = vec![
        "study".to_string(),
        "--config".into(),
        cfg.display().to_string(),
        "--types".into(),
        "6R,1R".into(),
        "--seeds".into(),
        "0-1".into(),
        "--generations".into(),
        "5".into(),
        "--out".into(),
        out.display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    common::Gw::new(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .ok();
    out
}

fn result_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for id in ["6R", "1R"] {
        for seed in 0..2 {
            for f in gaswalk::run::RESULT_FILES {
                let rel = format!("{id}/seed{seed}/{f}");
                let bytes = std::fs::read(dir.join(&rel)).unwrap();
                let bytes = if f.ends_with(".json") {
                    let mut j: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                    j.as_object_mut().unwrap().remove("made_by");
                    gaswalk::records::pretty(&j).into_bytes()
                } else {
                    bytes
                };
                out.push((rel, bytes));
            }
        }
    }
    out
}

#[test]
fn a_varied_study_gives_the_same_files_at_every_lane_width_thread_count_and_batching() {
    let tmp = tempfile::tempdir().unwrap();
    for batching in ["exact", "generation"] {
        let b = ["--batching", batching];
        let mut runs = Vec::new();
        for (width, threads) in [("8", 2), ("1", 2), ("16", 2), ("8", 1)] {
            let mut extra = b.to_vec();
            extra.extend(["--lane-width", width]);
            let name = format!("{batching}-w{width}-t{threads}");
            runs.push((
                name.clone(),
                result_files(&study(tmp.path(), &name, &extra, threads)),
            ));
        }
        for (name, files) in &runs[1..] {
            for ((f, a), (_, b)) in runs[0].1.iter().zip(files) {
                assert!(
                    a == b,
                    "{batching}: {f} differs between {} and {name}",
                    runs[0].0
                );
            }
        }
        // the record says how it was evaluated
        let run_json = String::from_utf8(
            runs[0]
                .1
                .iter()
                .find(|(f, _)| f == "6R/seed0/run.json")
                .unwrap()
                .1
                .clone(),
        )
        .unwrap();
        assert!(
            run_json.contains("\"evaluation\": \"varied\""),
            "{run_json}"
        );
    }
    // a varied study is another experiment than the paper's: its results differ
    let paper = tmp.path().join("paper");
    gw(
        "study --types 6R,1R --seeds 0-1 --generations 5 --out {}",
        &[&paper],
    )
    .ok();
    let p = result_files(&paper);
    let v = result_files(&tmp.path().join("exact-w8-t2"));
    assert_ne!(p[1].1, v[1].1, "peak.json under both protocols");
}

#[test]
fn a_varied_record_replays_all_five_trials_to_its_fitness_away_from_its_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = study(tmp.path(), "v", &[], 2);
    let moved = tmp.path().join("moved.json");
    std::fs::copy(out.join("6R/seed0/peak.json"), &moved).unwrap();
    let recorded: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&moved).unwrap()).unwrap();
    let recorded = recorded["fitness"].as_f64().unwrap();
    let rep = tmp.path().join("rep");
    let said = gw("replay {} --out {} --no-figures", &[&moved, &rep]).ok();
    assert!(said.contains("trials: nominal"), "{said}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(rep.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["fitness"].as_f64().unwrap().to_bits(),
        recorded.to_bits()
    );
    let each = summary["trials"]["fitness"].as_array().unwrap();
    assert_eq!(each.len(), 5);
    let min = each
        .iter()
        .map(|p| p[1].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(min.to_bits(), recorded.to_bits());
    assert_eq!(summary["trials"]["shown"], "nominal");
    // another trial shown: its samples, the same evaluation's fitness
    let rep2 = tmp.path().join("rep2");
    gw(
        "replay {} --out {} --no-figures --trial {}",
        &[&moved, &rep2, &"ground x1.4"],
    )
    .ok();
    let s2: serde_json::Value =
        serde_json::from_slice(&std::fs::read(rep2.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s2["trials"]["shown"], "ground x1.4");
    assert_eq!(s2["fitness"], summary["fitness"]);
}

#[test]
fn bad_evaluation_input_is_refused_with_exit_2_and_nothing_written() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "evaluation = \"noisy\"\n").unwrap();
    let out = tmp.path().join("never");
    let m = gw(
        "study --config {} --types 6R --seeds 0 --generations 2 --out {}",
        &[&bad, &out],
    )
    .refused();
    assert!(m.contains("evaluation") && m.contains("\"varied\""), "{m}");
    assert!(!out.exists());
    // --trial naming no trial, for a varied record and for a paper one
    let v = study(tmp.path(), "v", &[], 2);
    let rep = tmp.path().join("rep");
    let m = gw(
        "replay {} --out {} --trial {}",
        &[&v.join("6R/seed0/peak.json"), &rep, &"sideways"],
    )
    .refused();
    assert!(
        m.contains("no trial named \"sideways\"") && m.contains("ground /1.4"),
        "{m}"
    );
    assert!(!rep.exists(), "nothing written");
    let paper = common::repo("docs/results/runs/6R/seed0/peak.json");
    let m = gw(
        "replay {} --out {} --trial {}",
        &[&paper, &rep, &"ground x1.4"],
    )
    .refused();
    assert!(m.contains("no trial named"), "{m}");
    assert!(!rep.exists(), "nothing written");
    // a varied record replayed under a config that says paper: both numbers printed
    let paper_cfg = tmp.path().join("paper.toml");
    std::fs::write(&paper_cfg, "evaluation = \"paper\"\n").unwrap();
    let said = gw(
        "replay {} --out {} --no-figures --config {}",
        &[&v.join("6R/seed0/peak.json"), &rep, &paper_cfg],
    )
    .ok();
    assert!(
        said.contains("recorded fitness") && said.contains("replayed"),
        "{said}"
    );
}

#[test]
fn a_varied_report_has_its_trials_and_puts_the_two_protocols_side_by_side() {
    let tmp = tempfile::tempdir().unwrap();
    let varied = study(tmp.path(), "varied", &[], 2);
    let paper = tmp.path().join("paper");
    gw(
        "study --types 6R,1R --seeds 0-1 --generations 5 --out {}",
        &[&paper],
    )
    .ok();
    let out = tmp.path().join("report");
    gw(
        "report {} --out {} --no-figures --compare {}",
        &[&varied, &out, &paper],
    )
    .ok();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("evaluation `varied`"),
        "the header names the protocol"
    );
    assert!(md.contains("## Evaluation under variation"), "{md}");
    assert!(md.contains("## The two protocols side by side"), "{md}");
    assert!(md.contains("Spearman rho of the Table 2 peaks"), "{md}");
    assert!(
        !md.contains("## Comparison with"),
        "not the plain comparison"
    );
    let trials = std::fs::read_to_string(out.join("varied_trials.csv")).unwrap();
    assert_eq!(
        trials.lines().count(),
        5,
        "a header and the 4 runs: {trials}"
    );
    assert!(trials.lines().next().unwrap().contains("ground_x1.4_m"));
    // each run's five trials: the worst is the recorded peak
    for line in trials.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let fitness: f64 = f[2].parse().unwrap();
        let min = f[3..8]
            .iter()
            .map(|x| x.parse::<f64>().unwrap())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(fitness.to_bits(), min.to_bits(), "{line}");
    }
    let protocols = std::fs::read_to_string(out.join("protocols.csv")).unwrap();
    assert_eq!(protocols.lines().count(), 3, "{protocols}");
    // an effect size beside each p: the rank-biserial r of the kept values, in [-1, 1]
    let head: Vec<&str> = protocols.lines().next().unwrap().split(',').collect();
    let k = head
        .iter()
        .position(|c| *c == "kept_effect_r")
        .expect("kept_effect_r");
    for line in protocols.lines().skip(1) {
        let r: f64 = line.split(',').nth(k).unwrap().parse().unwrap();
        assert!((-1.0..=1.0).contains(&r), "{line}");
    }
    let side_by_side = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        side_by_side.contains("| p | r | Table 2 rank"),
        "{side_by_side}"
    );
    // the paper study's report is as before: no varied section, and a comparison with a
    // folder of another experiment is the plain one
    let out2 = tmp.path().join("report2");
    let other = tmp.path().join("other");
    gw(
        "study --types 6R,1R --seeds 0-1 --generations 4 --out {}",
        &[&other],
    )
    .ok();
    // two experiments: refused unless --allow-mixed says they are compared knowingly
    let e = gw(
        "report {} --out {} --no-figures --compare {}",
        &[&paper, &out2, &other],
    )
    .refused();
    assert!(
        e.contains("two experiments") && e.contains("generations (paper: 5, other: 4)"),
        "{e}"
    );
    gw(
        "report {} --out {} --no-figures --compare {} --allow-mixed",
        &[&paper, &out2, &other],
    )
    .ok();
    let md = std::fs::read_to_string(out2.join("report.md")).unwrap();
    assert!(!md.contains("Evaluation under variation") && !md.contains("evaluation `"));
    assert!(md.contains("## Comparison with"), "{md}");
    // it names the setting in which the two differ, and gives an effect size beside p
    assert!(
        md.contains("**The two folders differ in 1 setting(s)**: generations"),
        "{md}"
    );
    assert!(md.contains("| p | r |"), "{md}");
    assert!(!out2.join("varied_trials.csv").exists());
}

#[test]
fn a_sweep_variant_may_be_varied_and_equals_its_study() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = tmp.path().join("s.toml");
    std::fs::write(
        &sweep,
        "types = [\"6R\", \"1R\"]\nseeds = \"0-1\"\n[base]\ngenerations = 5\n[[variant]]\nname = \"paper\"\n[[variant]]\nname = \"varied\"\nevaluation = \"varied\"\n",
    )
    .unwrap();
    let sw = tmp.path().join("sw");
    let said = gw("sweep {} --out {}", &[&sweep, &sw]).ok();
    // progress names the variant of each run it reports
    assert!(said.contains("finished variant varied: 6R seed"), "{said}");
    let alone = study(tmp.path(), "alone", &[], 2);
    let (a, b) = (result_files(&sw.join("varied")), result_files(&alone));
    for ((f, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{f}: the sweep's varied variant against the varied study"
        );
    }
    assert_ne!(result_files(&sw.join("paper"))[1].1, a[1].1);
}

/// The robustness census changes each run relative to its own settings and names the
/// changes in the run's numbers (issue 38): friction 0.5 is changed to 0.4375 and 0.5625,
/// a 5 s trial is extended to 10 s, and every sentence and column says so.
#[test]
fn the_robustness_census_is_relative_to_the_runs_own_settings() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("own.toml");
    std::fs::write(&cfg, "trial_steps = 200\n[model]\nfriction_mu = 0.5\n").unwrap();
    let runs = tmp.path().join("runs");
    gw(
        "study --config {} --types 6R,1R --seeds 0-1 --generations 3 --out {}",
        &[&cfg, &runs],
    )
    .ok();
    let out = tmp.path().join("rep");
    gw("report {} --out {} --no-figures", &[&runs, &out]).ok();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("the friction coefficient 0.4375 and 0.5625 (0.5 in the run)"),
        "{md}"
    );
    assert!(md.contains("upright at 5 s | of those, at 10 s"), "{md}");
    assert!(!md.contains("at 20 s") && !md.contains("40 s"), "{md}");
    assert!(
        md.contains("5 s trials (the paper: 20 s)"),
        "the design says so: {md}"
    );
    let csv = std::fs::read_to_string(out.join("robustness.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "type,seed,peak_m,dt_0.5ms_m,friction_0.4375_m,friction_0.5625_m,ground_x2_m,ground_x0.5_m,trial_10s_m,kept,robust,upright_5s,upright_10s"
    );
}
