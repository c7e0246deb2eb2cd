//! The committed reports are what the code makes of the committed runs: `gaswalk report` on a
//! copy of docs/results/runs gives every file of docs/results byte for byte, and on a copy of
//! docs/varied/runs (with docs/results/runs to compare) every file of docs/varied/report (tables, text,
//! CSVs, SVG and PNG figures). A change to the model, the report or the plots that moves one
//! number or one pixel fails here until docs/results is made again (`gaswalk report
//! docs/results/runs --out docs/results`, as docs/results/STUDY.md says): the tables a reader
//! copies out of docs/results are this build's, not an older one's.
//!
//! Left out: the runs themselves (the input), and what other commands wrote into the folder:
//! STUDY.md and machine.json (the study's account of its own run: time, machine) and
//! replay_best_gasnet/ (a `gaswalk replay`, whose files name the commit that made them).

use crate::common::{copy_tree, files_under, gw, repo};
use std::path::Path;

/// Paths under docs/results the report command does not write.
const NOT_THE_REPORTS: [&str; 4] = ["runs/", "replay_best_gasnet/", "STUDY.md", "machine.json"];

fn relative(files: Vec<std::path::PathBuf>, root: &Path) -> Vec<String> {
    files
        .iter()
        .map(|f| {
            f.strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/")
        })
        .filter(|r| !r.ends_with(".lock"))
        .collect()
}

#[test]
fn the_committed_report_is_what_the_report_command_makes_of_the_committed_runs() {
    check_committed_report(
        "docs/results",
        &["docs/results/runs"],
        "report docs/results/runs --out made",
    );
}

/// The varied study's report (docs/varied/report), made with the paper study beside it.
#[test]
fn the_committed_varied_report_is_what_the_report_command_makes_of_its_runs() {
    check_committed_report(
        "docs/varied/report",
        &["docs/varied/runs", "docs/results/runs"],
        "report docs/varied/runs --out made --compare docs/results/runs",
    );
}

/// `command` run in a copy of the `runs` folders (at their relative paths: the report
/// names its folders) writes exactly the report files committed under `report`.
fn check_committed_report(report: &str, runs: &[&str], command: &str) {
    let committed = repo(report);
    let tmp = tempfile::tempdir().unwrap();
    for r in runs {
        copy_tree(&repo(r), &tmp.path().join(r));
    }
    gw(command, &[]).current_dir(tmp.path()).ok();
    let made = tmp.path().join("made");

    let expected: Vec<String> = relative(files_under(&committed), &committed)
        .into_iter()
        .filter(|r| !NOT_THE_REPORTS.iter().any(|n| r.starts_with(n)))
        .collect();
    let written = relative(files_under(&made), &made);
    assert_eq!(
        written, expected,
        "the report writes other files than are committed in {report}"
    );

    let differ: Vec<&String> = expected
        .iter()
        .filter(|r| {
            std::fs::read(committed.join(r)).unwrap() != std::fs::read(made.join(r)).unwrap()
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} committed report files differ from what `gaswalk {command}` makes today \
         (make them again, --out {report}): {differ:?}",
        differ.len(),
        expected.len()
    );
}
