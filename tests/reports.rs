//! The committed report is what the code makes of the committed runs: `gaswalk report` on a
//! copy of docs/results/runs gives every file of docs/results byte for byte (tables, text,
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
    let committed = repo("docs/results");
    // the report names its runs folder: keep its path relative to the working folder
    let tmp = tempfile::tempdir().unwrap();
    copy_tree(
        &committed.join("runs"),
        &tmp.path().join("docs/results/runs"),
    );
    gw("report docs/results/runs --out made", &[])
        .current_dir(tmp.path())
        .ok();
    let made = tmp.path().join("made");

    let expected: Vec<String> = relative(files_under(&committed), &committed)
        .into_iter()
        .filter(|r| !NOT_THE_REPORTS.iter().any(|n| r.starts_with(n)))
        .collect();
    let written = relative(files_under(&made), &made);
    assert_eq!(
        written, expected,
        "the report writes other files than are committed"
    );

    let differ: Vec<&String> = expected
        .iter()
        .filter(|r| {
            std::fs::read(committed.join(r)).unwrap() != std::fs::read(made.join(r)).unwrap()
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} committed report files differ from what `gaswalk report docs/results/runs` \
         makes today (make them again: gaswalk report docs/results/runs --out docs/results): \
         {differ:?}",
        differ.len(),
        expected.len()
    );
}
