//! Records that stay true when they move (docs/model.md section 12): a champion record carries
//! its settings and replays to its recorded fitness wherever it is copied; an older record
//! away from its run is refused; inspect, draw and replay open a genome the same way; the
//! report tabulates only runs whose records it has checked.

use crate::common::{gaswalk_in, ok, refused};
use std::path::{Path, PathBuf};

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A short 6R run under non-default readings and body: GasNet arcs on the outputs,
/// friction 0.7, 120-step trials.
fn odd_run(tmp: &Path) -> PathBuf {
    let cfg = tmp.join("odd.toml");
    std::fs::write(
        &cfg,
        "trial_steps = 120\narc_direction = \"outputs\"\n[model]\nfriction_mu = 0.7\n",
    )
    .unwrap();
    let run = tmp.join("run6R");
    ok(&gaswalk_in(
        tmp,
        &[
            "evolve",
            "--type",
            "6R",
            "--seed",
            "2",
            "--generations",
            "2",
            "--config",
            "odd.toml",
            "--out",
            run.to_str().unwrap(),
        ],
    ));
    run
}

#[test]
fn a_record_copied_out_of_its_folder_replays_to_its_fitness_or_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let run = odd_run(t);
    let away = t.join("away");
    std::fs::create_dir(&away).unwrap();
    std::fs::copy(run.join("peak.json"), away.join("peak.json")).unwrap();
    let recorded = json(&away.join("peak.json"))["fitness"].as_f64().unwrap();
    // the record carries its settings: the copy replays to the recorded bits
    ok(&gaswalk_in(
        t,
        &["replay", "away/peak.json", "--no-figures", "--out", "r1"],
    ));
    let s = json(&t.join("r1/summary.json"));
    assert_eq!(s["fitness"].as_f64().unwrap().to_bits(), recorded.to_bits());
    assert_eq!(s["settings_from"], "the record's own settings");
    // an edited fitness is an error naming both numbers, and writes nothing
    let mut edited = json(&away.join("peak.json"));
    edited["fitness"] = serde_json::json!(recorded + 8.0);
    std::fs::write(away.join("edited.json"), edited.to_string()).unwrap();
    let e = refused(&gaswalk_in(
        t,
        &["replay", "away/edited.json", "--no-figures", "--out", "r2"],
    ));
    assert!(
        e.contains(&format!("{recorded}")) && e.contains(&format!("{}", recorded + 8.0)),
        "{e}"
    );
    assert!(!t.join("r2").exists());
    // the same record as gaswalk 0.1.0 wrote it (no settings): refused away from its run.json
    let mut old = json(&away.join("peak.json"));
    for k in ["format", "record", "type", "seed", "settings", "made_by"] {
        old.as_object_mut().unwrap().remove(k);
    }
    std::fs::write(away.join("old.json"), old.to_string()).unwrap();
    let e = refused(&gaswalk_in(t, &["replay", "away/old.json", "--no-figures"]));
    assert!(e.contains("run.json") && e.contains("--config"), "{e}");
    // ... and from Python's path alike (inspect and draw as well)
    refused(&gaswalk_in(t, &["inspect", "away/old.json"]));
    refused(&gaswalk_in(t, &["draw", "away/old.json"]));
    // beside its run.json it replays to the recorded bits
    std::fs::copy(run.join("run.json"), away.join("run.json")).unwrap();
    ok(&gaswalk_in(
        t,
        &["replay", "away/old.json", "--no-figures", "--out", "r3"],
    ));
    let s = json(&t.join("r3/summary.json"));
    assert_eq!(s["fitness"].as_f64().unwrap().to_bits(), recorded.to_bits());
    assert!(s["settings_from"]
        .as_str()
        .unwrap()
        .contains("run.json beside it"));
    // under settings the user gives, both numbers are printed (and no error)
    std::fs::write(t.join("default.toml"), "").unwrap();
    let o = ok(&gaswalk_in(
        t,
        &[
            "replay",
            "away/peak.json",
            "--no-figures",
            "--config",
            "default.toml",
            "--out",
            "r4",
        ],
    ));
    assert!(
        o.contains(&format!("recorded fitness {recorded} m"))
            && o.contains("--config default.toml"),
        "{o}"
    );
}

#[test]
fn inspect_and_draw_decode_under_the_records_readings() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let run = odd_run(t);
    let peak = run.join("peak.json");
    let p = peak.to_str().unwrap();
    let own = ok(&gaswalk_in(t, &["inspect", p]));
    let given = ok(&gaswalk_in(t, &["inspect", p, "--config", "odd.toml"]));
    std::fs::write(t.join("default.toml"), "").unwrap();
    let default = ok(&gaswalk_in(t, &["inspect", p, "--config", "default.toml"]));
    let body = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert!(own.contains("the record's own settings"), "{own}");
    assert_eq!(
        body(&own),
        body(&given),
        "the record's readings are odd.toml's"
    );
    assert_ne!(
        body(&own),
        body(&default),
        "arcs on the outputs connect other nodes than the default reading"
    );
    // draw keeps the name it is given, dots and all
    ok(&gaswalk_in(t, &["draw", p, "--out", "net.1"]));
    ok(&gaswalk_in(t, &["draw", p, "--out", "net.2"]));
    for f in ["net.1.png", "net.1.svg", "net.2.png", "net.2.svg"] {
        assert!(t.join(f).is_file(), "{f}");
    }
    assert!(!t.join("net.png").exists());
    // a 3R record: today's words, not version 1's
    let cfg = t.join("short.toml");
    std::fs::write(&cfg, "trial_steps = 40\n").unwrap();
    ok(&gaswalk_in(
        t,
        &[
            "evolve",
            "--type",
            "3R",
            "--generations",
            "1",
            "--config",
            "short.toml",
            "--out",
            "run3R",
        ],
    ));
    let s = ok(&gaswalk_in(t, &["inspect", "run3R/peak.json"]));
    assert!(
        !s.contains("genome-keyed") && !s.contains("outgoing sign"),
        "{s}"
    );
    assert!(
        s.contains("drawn fresh") && s.contains("pnn_signs = none"),
        "{s}"
    );
}

#[test]
fn default_outputs_of_two_records_never_share_a_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("short.toml"), "trial_steps = 40\n").unwrap();
    ok(&gaswalk_in(
        t,
        &[
            "study",
            "--types",
            "1R,6R",
            "--seeds",
            "0",
            "--generations",
            "1",
            "--config",
            "short.toml",
            "--out",
            "S",
        ],
    ));
    ok(&gaswalk_in(t, &["replay", "S/6R/seed0/peak.json"]));
    ok(&gaswalk_in(
        t,
        &["replay", "S/1R/seed0/peak.json", "--no-figures"],
    ));
    assert!(t
        .join("replay-6R-seed0-peak/figure1_joint_angles.png")
        .is_file());
    assert!(t.join("replay-1R-seed0-peak/trajectory.csv").is_file());
    assert!(!t
        .join("replay-1R-seed0-peak/figure1_joint_angles.png")
        .exists());
    ok(&gaswalk_in(t, &["draw", "S/6R/seed0/final_best.json"]));
    assert!(t.join("6R-seed0-final_best-network.png").is_file());
    // a folder that holds another genome's replay is refused
    let e = refused(&gaswalk_in(
        t,
        &[
            "replay",
            "S/1R/seed0/peak.json",
            "--out",
            "replay-6R-seed0-peak",
        ],
    ));
    assert!(e.contains("another genome"), "{e}");
}

/// A run folder's files copied to another folder.
fn copy_run(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn the_report_tabulates_only_runs_whose_records_it_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("short.toml"), "trial_steps = 60\n").unwrap();
    ok(&gaswalk_in(
        t,
        &[
            "study",
            "--types",
            "1R,3R,6R",
            "--seeds",
            "0-2",
            "--generations",
            "1",
            "--config",
            "short.toml",
            "--out",
            "S",
        ],
    ));
    let s = t.join("S");
    // an edited fitness (the report's census replays the genome)
    let peak = s.join("6R/seed1/peak.json");
    let mut j = json(&peak);
    let real = j["fitness"].as_f64().unwrap();
    j["fitness"] = serde_json::json!(real + 9.0);
    std::fs::write(&peak, j.to_string()).unwrap();
    // a final best edited down (still below the peak, the history untouched): only its
    // replay can tell
    let fin = s.join("3R/seed1/final_best.json");
    let mut j = json(&fin);
    j["fitness"] = serde_json::json!(j["fitness"].as_f64().unwrap() - 0.01);
    std::fs::write(&fin, j.to_string()).unwrap();
    // a truncated history
    let gens = s.join("1R/seed0/generations.csv");
    let text = std::fs::read_to_string(&gens).unwrap();
    std::fs::write(
        &gens,
        text.lines().take(2).collect::<Vec<_>>().join("\n") + "\n",
    )
    .unwrap();
    // a 3R run under another type's folder, and a copy of a seed under another name
    copy_run(&s.join("3R/seed2"), &s.join("6R/seed7"));
    copy_run(&s.join("6R/seed0"), &s.join("6R/seed0-backup"));
    let o = ok(&gaswalk_in(t, &["report", "S", "--no-figures"]));
    let md = std::fs::read_to_string(s.join("report/report.md")).unwrap();
    let t2 = std::fs::read_to_string(s.join("report/table2.csv")).unwrap();
    let runs = |id: &str| -> String {
        t2.lines()
            .find(|l| l.starts_with(&format!("{id},")))
            .map(|l| l.split(',').nth(2).unwrap().to_string())
            .unwrap_or_default()
    };
    assert_eq!(runs("6R"), "2", "6R seeds 0 and 2 pass: {t2}");
    assert_eq!(runs("1R"), "2", "{t2}");
    assert_eq!(runs("3R"), "2", "{t2}");
    for why in [
        "6R/seed1: generations.csv ends with peak",
        "3R/seed1/final_best.json: records fitness",
        "1R/seed0: generations.csv has 1 generations",
        "6R/seed7: its run.json is type 3R seed 2",
        "6R/seed0-backup: its run.json is type 6R seed 0",
    ] {
        assert!(md.contains(why), "Not included: {why}\n{md}");
        assert!(o.contains(why), "warned: {why}");
    }
    // the opening reads: the folder, "What evolved", then the runs not included
    let (evolved, left_out) = (
        md.find("## What evolved").expect("What evolved"),
        md.find("**Not included**").expect("Not included"),
    );
    assert!(evolved < left_out, "{md}");
    let gaits = std::fs::read_to_string(s.join("report/gaits.csv")).unwrap();
    assert_eq!(gaits.lines().filter(|l| l.starts_with("6R,0,")).count(), 1);
    // rerunning the study mends the damaged history from the checkpoint, byte for byte
    std::fs::remove_dir_all(s.join("6R/seed7")).unwrap();
    std::fs::remove_dir_all(s.join("6R/seed0-backup")).unwrap();
    let o = ok(&gaswalk_in(
        t,
        &[
            "study",
            "--types",
            "1R",
            "--seeds",
            "0-2",
            "--generations",
            "1",
            "--config",
            "short.toml",
            "--out",
            "S",
        ],
    ));
    assert!(o.contains("generations.csv has 1 generations"), "{o}");
    assert_eq!(std::fs::read_to_string(&gens).unwrap(), text);
}

#[test]
fn a_record_whose_type_contradicts_its_genome_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let src = crate::common::repo("docs/results/runs/6R/seed0/peak.json");
    let mut j = json(&src);
    j["type"] = serde_json::Value::from("1R");
    let edited = tmp.path().join("edited.json");
    std::fs::write(&edited, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let out = tmp.path().join("rep");
    let m = crate::common::gw("replay {} --out {} --no-figures", &[&edited, &out]).refused();
    assert!(
        m.contains("says type \"1R\"") && m.contains("type 6R"),
        "{m}"
    );
    assert!(!out.exists());
}

#[test]
fn replaying_a_run_json_says_which_file_to_give() {
    let tmp = tempfile::tempdir().unwrap();
    let run = crate::common::repo("docs/results/runs/6R/seed0/run.json");
    let out = tmp.path().join("rep");
    let m = crate::common::gw("replay {} --out {}", &[&run, &out]).refused();
    assert!(
        m.contains("a run.json") && m.contains("peak.json or final_best.json"),
        "{m}"
    );
    assert!(!out.exists());
}

/// `report` of a single `evolve` folder says what layout it reads; a run folder outside the
/// layout beside others is named under "Not included", never dropped silently (issue 38).
#[test]
fn report_names_runs_outside_its_layout() {
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("runs/6R-0");
    crate::common::gw(
        "evolve --type 6R --seed 0 --generations 1 --out {}",
        &[&one],
    )
    .ok();
    let m = crate::common::gw("report {}", &[&one]).refused();
    assert!(
        m.contains("a single run's folder") && m.contains("<type>/seed<k>"),
        "{m}"
    );
    let runs = tmp.path().join("runs");
    crate::common::gw(
        "evolve --type 6R --seed 1 --generations 1 --out {}",
        &[&runs.join("6R/seed1")],
    )
    .ok();
    let out = tmp.path().join("rep");
    crate::common::gw("report {} --out {} --no-figures", &[&runs, &out]).ok();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("6R-0: runs outside the layout"), "{md}");
}

/// A replay owns its folder: a second replay without figures removes the first one's
/// figures instead of leaving them beside its own trajectory (issue 39).
#[test]
fn a_replay_without_figures_removes_an_earlier_replays_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let peak = crate::common::repo("docs/results/runs/1R/seed0/peak.json");
    let out = tmp.path().join("rep");
    crate::common::gw("replay {} --out {}", &[&peak, &out]).ok();
    assert!(out.join("figure1_joint_angles.png").is_file() && out.join("animation.svg").is_file());
    crate::common::gw(
        "replay {} --out {} --no-figures --seconds 5",
        &[&peak, &out],
    )
    .ok();
    for f in [
        "figure1_joint_angles.png",
        "figure2_stick_frames.svg",
        "animation.svg",
    ] {
        assert!(!out.join(f).exists(), "{f} of the first replay left behind");
    }
    assert!(out.join("trajectory.csv").is_file() && out.join("summary.json").is_file());
}

/// A report owns its folder: figures and optional tables of an earlier report that this one
/// does not make (a type no longer present, no --compare) are removed (issue 39).
#[test]
fn a_report_removes_what_its_earlier_report_made_and_it_does_not() {
    let tmp = tempfile::tempdir().unwrap();
    let (runs, other) = (tmp.path().join("runs"), tmp.path().join("other"));
    crate::common::gw(
        "study --types 6R,1R --seeds 0 --generations 1 --out {}",
        &[&runs],
    )
    .ok();
    crate::common::gw(
        "study --types 6R --seeds 0 --generations 2 --out {}",
        &[&other],
    )
    .ok();
    let out = tmp.path().join("rep");
    // two experiments (1 and 2 generations): refused without --allow-mixed, nothing written
    let refused =
        crate::common::gw("report {} --out {} --compare {}", &[&runs, &out, &other]).refused();
    assert!(
        refused.contains("two experiments")
            && refused.contains("generations")
            && refused.contains("--allow-mixed"),
        "{refused}"
    );
    assert!(!out.exists(), "a refused comparison writes nothing");
    crate::common::gw(
        "report {} --out {} --compare {} --allow-mixed",
        &[&runs, &out, &other],
    )
    .ok();
    assert!(out.join("figures/1R_figure1.png").is_file() && out.join("comparison.csv").is_file());
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("**The two folders differ in 1 setting(s)**: generations"),
        "{md}"
    );
    std::fs::remove_dir_all(runs.join("1R")).unwrap();
    std::fs::write(out.join("figures/notes.txt"), "mine\n").unwrap();
    crate::common::gw("report {} --out {}", &[&runs, &out]).ok();
    assert!(
        !out.join("figures/1R_figure1.png").exists(),
        "the gone type's figure"
    );
    assert!(
        !out.join("comparison.csv").exists(),
        "the earlier --compare's table"
    );
    assert!(out.join("figures/6R_figure1.png").is_file());
    assert!(
        out.join("figures/notes.txt").is_file(),
        "a file it does not own stays"
    );
}

/// Two runs' settings are compared as typed values, row by row, the rows generated from the
/// tables that define the settings (every body constant of `PARAMS`, every reading, every
/// GA key): run.json's every setting is a row and every row a setting of run.json; a number
/// written another way (300 for 300.0) is the same value; a difference names its key and
/// both values as run.json writes them; a record of gaswalk 0.1.0 (format 1) equals the same
/// settings written by this build.
#[test]
fn settings_are_compared_as_typed_values_generated_from_the_tables() {
    use gaswalk::records::run_record::{parse_run_record, settings_json, spec_of};
    use gaswalk::records::run_settings::{differences, rows, Aside, Value};
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/runs/calibration/t80-c20/1R/seed0/run.json");
    let old = json(&path);
    assert!(old.get("gaswalk_version").is_some(), "a format 1 record");
    let spec = spec_of(&old, "old").unwrap();
    // the same settings as this build writes them: the same rows, no difference
    let now = settings_json(&spec);
    assert_eq!(
        differences(
            &spec,
            &spec_of(&now, "now").unwrap(),
            Aside::Nothing,
            ("a", "b")
        ),
        Vec::<String>::new()
    );
    // every setting of run.json is a row, in its order (population aside: grid squared),
    // and back
    let mut keys: Vec<String> = Vec::new();
    for (k, v) in old.as_object().unwrap() {
        if gaswalk::records::PROVENANCE_KEYS.contains(&k.as_str()) {
            continue;
        }
        match v.as_object() {
            Some(o) => keys.extend(o.keys().map(|x| format!("{k}.{x}"))),
            None if k != "population" => keys.push(k.clone()),
            None => {}
        }
    }
    let table: Vec<String> = rows(&spec).into_iter().map(|(k, _)| k).collect();
    let ga_rows: Vec<&String> = table.iter().filter(|k| k.starts_with("ga.")).collect();
    assert_eq!(ga_rows.len(), 9, "the nine GA keys");
    // the paper's GA and protocol are not written into run.json; every other row is a key
    // of it, in its order
    assert!(table.contains(&"evaluation".to_string()));
    let written: Vec<&str> = table
        .iter()
        .filter(|k| !k.starts_with("ga.") && *k != "evaluation")
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        written,
        keys.iter().map(|k| k.as_str()).collect::<Vec<_>>(),
        "rows against run.json's keys"
    );
    assert_eq!(
        table.iter().filter(|k| k.starts_with("model.")).count(),
        gaswalk::kernels::biped::model::PARAMS.len()
    );
    assert_eq!(
        table.iter().filter(|k| k.starts_with("readings.")).count(),
        gaswalk::readings::KEYS.len()
    );
    // an integer written for a float is the same value (compared as JSON, 300 != 300.0)
    let mut edited = old.clone();
    edited["model"]["hip_stiffness"] = serde_json::json!(300);
    assert_ne!(
        edited["model"]["hip_stiffness"],
        old["model"]["hip_stiffness"]
    );
    let same = parse_run_record(edited, "edited").unwrap().spec;
    assert!(differences(&spec, &same, Aside::Nothing, ("a", "b")).is_empty());
    // a difference names the key and both values, as run.json writes them
    let mut other = spec.clone();
    other.eval.model.friction_mu = 0.5;
    other.eval.evaluation = gaswalk::readings::Evaluation::Varied;
    other.seed = 3;
    assert_eq!(
        differences(&spec, &other, Aside::TypeAndSeed, ("saved", "asked")),
        vec![
            "evaluation (saved: \"paper\", asked: \"varied\")".to_string(),
            "model.friction_mu (saved: 0.8, asked: 0.5)".to_string(),
        ]
    );
    assert_eq!(
        differences(&spec, &other, Aside::Nothing, ("saved", "asked"))[0],
        "seed (saved: 0, asked: 3)"
    );
    assert_eq!(Value::Number(300.0).to_string(), "300.0");
    assert_eq!(Value::Count(300).to_string(), "300");
}
