//! The GA's own parameters as settings (`[ga]`, docs/model.md section 5): the paper's values
//! are the default and leave every record as it was; other values are written into run.json,
//! decide the run (each one), keep every promise of determinism, resumption and extension,
//! and are named where a report lists how the design is not the paper's.

use crate::common::{files_under, gw};
use std::path::{Path, PathBuf};

/// The result files of every run under `dir`, by path below it (timing and machine aside).
fn results(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<(PathBuf, Vec<u8>)> = files_under(dir)
        .into_iter()
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            [
                "run.json",
                "peak.json",
                "final_best.json",
                "generations.csv",
            ]
            .contains(&name.as_str())
        })
        .map(|p| {
            (
                p.strip_prefix(dir).unwrap().to_path_buf(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn study(
    dir: &Path,
    name: &str,
    config: &str,
    generations: u32,
    extra: &str,
    threads: usize,
) -> PathBuf {
    let cfg = dir.join(format!("{name}.toml"));
    std::fs::write(&cfg, config).unwrap();
    let out = dir.join(name);
    gw(
        &format!("study --types 6R,3R --seeds 0-1 --generations {generations} --config {{}} --out {{}} {extra}"),
        &[&cfg, &out],
    )
    .env("RAYON_NUM_THREADS", threads.to_string())
    .ok();
    out
}

const OURS: &str = "trial_steps = 60\n[ga]\ngrid = 6\nwalk_max = 2\nmutated_fraction = 0.25\nlarge_step = 0.1\nlarge_step_chance = 0.5\nsmall_step = 0.02\nneighbour_chance = 0.5\ntau_exponent_chance = 0.5\ncrossover_chance = 0.5\n";

#[test]
fn the_papers_values_spelled_out_change_no_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = study(tmp.path(), "plain", "trial_steps = 60\n", 2, "", 2);
    let spelled = study(
        tmp.path(),
        "spelled",
        "trial_steps = 60\n[ga]\ngrid = 10\nwalk_max = 4\nmutated_fraction = 0.2\nlarge_step = 0.04\nlarge_step_chance = 0.2\nsmall_step = 0.01\nneighbour_chance = 0.8\ntau_exponent_chance = 0.2\ncrossover_chance = 1\n",
        2,
        "",
        2,
    );
    let (a, b) = (results(&plain), results(&spelled));
    assert_eq!(a.len(), 16);
    assert!(
        a == b,
        "the paper's GA written out is the default GA, byte for byte"
    );
    let run = std::fs::read_to_string(spelled.join("6R/seed0/run.json")).unwrap();
    assert!(!run.contains("\"ga\""), "{run}");
}

#[test]
fn other_ga_parameters_are_recorded_deterministic_resumable_and_named_by_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let ours = study(tmp.path(), "ours", OURS, 3, "", 2);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ours.join("6R/seed0/run.json")).unwrap())
            .unwrap();
    assert_eq!(run["population"], 36);
    assert_eq!(run["ga"]["grid"], 6);
    assert_eq!(run["ga"]["crossover_chance"], 0.5);
    assert_eq!(run["ga"].as_object().unwrap().len(), 9, "every key of [ga]");
    // generations of 36 evaluations; the champions' generation counted in them
    let history = std::fs::read_to_string(ours.join("6R/seed0/generations.csv")).unwrap();
    let evaluations: Vec<&str> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(evaluations, ["36", "72", "108", "144"]);
    let peak: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ours.join("6R/seed0/peak.json")).unwrap())
            .unwrap();
    assert_eq!(
        peak["generation"].as_u64().unwrap(),
        peak["evaluation"].as_u64().unwrap() / 36
    );
    // the same files at other lane widths and thread counts
    for (name, extra, threads) in [("w1", "--lane-width 1", 2), ("w16", "--lane-width 16", 1)] {
        let other = study(tmp.path(), name, OURS, 3, extra, threads);
        assert!(results(&other) == results(&ours), "{name}");
    }
    // extended from 2 generations: the fresh 3-generation run's files
    study(tmp.path(), "extended", OURS, 2, "", 2);
    let extended = study(tmp.path(), "extended", OURS, 3, "", 2);
    assert!(results(&extended) == results(&ours), "extension");
    // the default GA is another experiment: other results, and refused as one
    let paper = study(tmp.path(), "paper", "trial_steps = 60\n", 3, "", 2);
    assert!(results(&paper) != results(&ours));
    let e = gw(
        "study --types 6R,3R --seeds 0-1 --generations 3 --config {} --out {}",
        &[&tmp.path().join("paper.toml"), &ours],
    )
    .refused();
    // every GA key that differs, with both values (compared as typed settings)
    assert!(e.contains("ga.grid (saved: 6, asked: 10)"), "{e}");
    assert!(
        e.contains("ga.crossover_chance (saved: 0.5, asked: 1.0)"),
        "{e}"
    );
    // a champion replays to its recorded fitness (a replay refuses any other under the
    // record's own settings; the GA does not enter a trial)
    let r = tmp.path().join("r");
    gw(
        "replay {} --no-figures --out {}",
        &[&ours.join("6R/seed0/peak.json"), &r],
    )
    .ok();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(r.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["fitness"], summary["recorded_fitness"]);
    // the report names every parameter that is not the paper's
    gw("report {} --no-figures", &[&ours]).ok();
    let md = std::fs::read_to_string(ours.join("report/report.md")).unwrap();
    assert!(
        md.contains("**Settings other than the defaults**")
            && md.contains("ga.grid (this study: 6, default: 10)")
            && md.contains("ga.crossover_chance (this study: 0.5, default: 1.0)"),
        "{md}"
    );
    assert!(
        md.contains("the GA's parameters not the paper's (ga.grid = 6, ga.walk_max = 2, ga.mutated_fraction = 0.25"),
        "{md}"
    );
}

/// Every parameter reaches the GA: each one alone at another value changes the run.
#[test]
fn each_ga_parameter_decides_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let base = results(&study(tmp.path(), "base", "trial_steps = 40\n", 2, "", 2));
    for (k, (key, value)) in [
        ("grid", "7"),
        ("walk_max", "2"),
        ("mutated_fraction", "0.5"),
        ("large_step", "0.2"),
        ("large_step_chance", "0.9"),
        ("small_step", "0.05"),
        ("neighbour_chance", "0.1"),
        ("tau_exponent_chance", "0.9"),
        ("crossover_chance", "0"),
    ]
    .iter()
    .enumerate()
    {
        let out = study(
            tmp.path(),
            &format!("v{k}"),
            &format!("trial_steps = 40\n[ga]\n{key} = {value}\n"),
            2,
            "",
            2,
        );
        let ours = results(&out);
        let same_but_run_json = ours
            .iter()
            .zip(&base)
            .filter(|(a, _)| !a.0.ends_with("run.json"))
            .all(|(a, b)| a == b);
        assert!(!same_but_run_json, "ga.{key} = {value} changed no result");
    }
}

#[test]
fn bad_ga_settings_exit_2_naming_the_key_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    for (text, says) in [
        (
            "[ga]\ngrid = 2\n",
            "ga.grid must be an integer in 3..=100, got 2",
        ),
        ("[ga]\ngrid = 4.5\n", "ga.grid must be an integer"),
        (
            "[ga]\nwalk_max = 0\n",
            "ga.walk_max must be an integer in 1..=20",
        ),
        (
            "[ga]\ncrossover_chance = 1.5\n",
            "ga.crossover_chance must be a number in [0, 1]",
        ),
        (
            "[ga]\nsmall_step = 0\n",
            "ga.small_step must be a number in (0, 1]",
        ),
        ("[ga]\ngrid = \"ten\"\n", "not a number"),
        (
            "[ga]\ngrids = 4\n",
            "unknown key `ga.grids` (the keys of [ga]: grid, walk_max",
        ),
    ] {
        let cfg = tmp.path().join("bad.toml");
        std::fs::write(&cfg, text).unwrap();
        let e = gw(
            "study --types 6R --seeds 0 --generations 1 --config {} --out {}",
            &[&cfg, &out],
        )
        .refused();
        assert!(e.contains(says), "{text}: {e}");
        assert!(!out.exists(), "{text}: nothing written");
    }
}
