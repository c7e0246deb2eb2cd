//! Every command's plan is built by the library, without the CLI, and building it checks
//! everything and writes nothing (ARCHITECTURE.md: `Plan::new` checks, `run` writes). Each
//! plan here is made over a temporary folder that must hold exactly what it held before.

use crate::common::{files_under, gw, repo};
use gaswalk::commands::genome_tools::{DrawPlan, GenomeGiven};
use gaswalk::commands::replay::{ReplayInput, ReplayPlan};
use gaswalk::commands::report::{ReportKind, ReportPlan};
use gaswalk::commands::simulate::SimulatePlan;
use gaswalk::commands::study::StudyPlan;
use gaswalk::commands::sweep::SweepPlan;
use gaswalk::settings::{Grid, Settings};
use std::path::{Path, PathBuf};

/// Every file under `dir` (the folders a plan might make are checked by name below).
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut v = files_under(dir);
    v.sort();
    v
}

#[test]
fn every_plan_is_built_and_checked_writing_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    // a tiny finished study and a sweep file, made by the CLI, to plan over
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    gw(
        "study --types 6R --seeds 0 --generations 1 --config {} --out {}",
        &[&t.join("c.toml"), &t.join("done")],
    )
    .ok();
    std::fs::write(
        t.join("s.toml"),
        "types = \"6R,1R\"\nseeds = \"0-2\"\n[base]\ngenerations = 1\ntrial_steps = 40\n[[variant]]\nname = \"a\"\n[[variant]]\nname = \"b\"\n[variant.model]\nfriction_mu = 0.7\n",
    )
    .unwrap();
    let before = tree(t);

    // study: types x seeds into out/<type>/seed<k>
    let grid = Grid::parse("6R,1R", "0-2").unwrap();
    let study = StudyPlan::new(&grid, None, &Settings::default(), &t.join("s"), false);
    assert_eq!(study.runs.len(), 6);
    assert_eq!(study.runs[4].dir, t.join("s/1R/seed1"));
    let shard = StudyPlan::new(
        &grid,
        Some((2, 3)),
        &Settings::default(),
        &t.join("s"),
        false,
    );
    assert_eq!(shard.runs.len(), 2);
    // evolve: one run, by default where `gaswalk report runs` finds it
    let one = StudyPlan::single(
        gaswalk::genome::types::find("6R").unwrap(),
        3,
        &Settings::default(),
        None,
        false,
    );
    assert_eq!(one.out, Path::new("runs/6R/seed3"));
    // sweep: variants x grid, its variants' own settings applied
    let sweep = SweepPlan::new(&t.join("s.toml"), &t.join("sw"), None, Some(1), false).unwrap();
    assert_eq!(sweep.runs.len(), 12);
    assert!(SweepPlan::new(&t.join("s.toml"), &t.join("sw"), None, Some(3), false).is_err());
    // report: a study folder (default out beside it) or refused
    let report = ReportPlan::new(&t.join("done"), None, false, None, false).unwrap();
    assert_eq!(report.out, t.join("done/report"));
    assert!(matches!(report.kind, ReportKind::Study { .. }));
    assert!(ReportPlan::new(&t.join("nothing"), None, false, None, false).is_err());
    // replay: simulated and checked against its record, nothing written yet
    let peak = t.join("done/6R/seed0/peak.json");
    let given = GenomeGiven {
        path: peak.clone(),
        ..GenomeGiven::default()
    };
    let replay = ReplayPlan::new(ReplayInput {
        genome: given.clone(),
        out: Some(t.join("r")),
        figures: true,
        trace: true,
        ..ReplayInput::default()
    });
    assert!(replay.is_ok(), "{:?}", replay.err());
    let refused = ReplayPlan::new(ReplayInput {
        genome: given.clone(),
        out: Some(t.join("r")),
        seconds: Some(-1.0),
        ..ReplayInput::default()
    });
    assert!(refused.is_err());
    // draw: the figure's stem checked against the inputs
    assert!(DrawPlan::new(&given, Some(t.join("net"))).is_ok());
    // simulate: a scenario parsed and sized
    assert!(SimulatePlan::new(
        &repo("docs/examples/flight.toml"),
        Some(t.join("f.csv")),
        false
    )
    .is_ok());

    assert_eq!(tree(t), before, "building the plans wrote nothing");
    for p in ["s", "sw", "done/report", "r", "net.png", "f.csv"] {
        assert!(!t.join(p).exists(), "{p}");
    }
}
