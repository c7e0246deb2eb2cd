//! The misuse suite: a command killed at every point where it makes a write take effect
//! (each rename; `GASWALK_ABORT_AT_RENAME=N` aborts the process just before its N-th), then
//! the folder checked: the next command gives either the old result byte for byte or the
//! new one, never neither (ARCHITECTURE.md, "File safety").

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::temporaries;

const RESULTS: [&str; 4] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
];

fn gaswalk(args: &[String], abort_at: Option<u64>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gaswalk"));
    c.args(args).env("RAYON_NUM_THREADS", "2");
    if let Some(n) = abort_at {
        c.env("GASWALK_ABORT_AT_RENAME", n.to_string());
    }
    c.output().expect("gaswalk runs")
}

fn evolve(out: &Path, cfg: &Path, generations: u32, force: bool) -> Vec<String> {
    let mut a: Vec<String> = [
        "evolve",
        "--type",
        "1R",
        "--seed",
        "3",
        "--generations",
        &generations.to_string(),
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if force {
        a.push("--force".into());
    }
    a
}

fn results(dir: &Path) -> Vec<Vec<u8>> {
    RESULTS
        .iter()
        .map(|f| {
            std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", dir.display()))
        })
        .collect()
}

fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    assert!(Command::new("cp")
        .args(["-r", from.to_str().unwrap(), to.to_str().unwrap()])
        .status()
        .unwrap()
        .success());
}

struct Setup {
    _tmp: tempfile::TempDir,
    root: PathBuf,
    cfg_old: PathBuf,
    cfg_new: PathBuf,
}

fn setup() -> Setup {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().to_path_buf();
    let (cfg_old, cfg_new) = (root.join("old.toml"), root.join("new.toml"));
    std::fs::write(&cfg_old, "trial_steps = 120\n").unwrap();
    std::fs::write(&cfg_new, "trial_steps = 100\n").unwrap();
    Setup {
        _tmp: tmp,
        root,
        cfg_old,
        cfg_new,
    }
}

/// Run `args` aborting at rename 1, 2, ... until a run gets through; `check` gets the
/// folder after each abort.
fn at_every_rename(
    args: &dyn Fn(&Path) -> Vec<String>,
    pristine: &Path,
    work: &Path,
    check: &mut dyn FnMut(u64, &Path),
) -> u64 {
    for n in 1..200 {
        copy_dir(pristine, work);
        let o = gaswalk(&args(work), Some(n));
        if o.status.success() {
            return n - 1;
        }
        assert!(
            o.status.code().is_none(),
            "abort {n}: killed by the abort, not refused: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        check(n, work);
    }
    panic!("the command never got through")
}

#[test]
fn a_force_killed_at_any_rename_leaves_the_old_run_or_gives_the_new_one() {
    let s = setup();
    let pristine = s.root.join("pristine");
    assert!(gaswalk(&evolve(&pristine, &s.cfg_old, 6, false), None)
        .status
        .success());
    let old = results(&pristine);
    let fresh_new = s.root.join("fresh-new");
    assert!(gaswalk(&evolve(&fresh_new, &s.cfg_new, 6, false), None)
        .status
        .success());
    let new = results(&fresh_new);
    let work = s.root.join("work");
    let aside = s.root.join("aside");
    let cfg_old = s.cfg_old.clone();
    let cfg_new = s.cfg_new.clone();
    let renames = at_every_rename(
        &|w: &Path| evolve(w, &cfg_new, 6, true),
        &pristine,
        &work,
        &mut |n, w| {
            copy_dir(w, &aside);
            // the old command: the old run, byte for byte
            let o = gaswalk(&evolve(w, &cfg_old, 6, false), None);
            assert!(
                o.status.success(),
                "abort {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(results(w) == old, "abort {n}: the old run is back");
            assert!(!w.join(".replaced").exists(), "abort {n}");
            // or the force again: the new run
            let o = gaswalk(&evolve(&aside, &cfg_new, 6, true), None);
            assert!(
                o.status.success(),
                "abort {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(results(&aside) == new, "abort {n}: the new run");
            assert!(!aside.join(".replaced").exists(), "abort {n}");
            assert!(temporaries(&aside).is_empty(), "abort {n}");
        },
    );
    assert!(
        renames >= 10,
        "the force renames its files ({renames} renames)"
    );
}

#[test]
fn an_extension_killed_at_any_rename_completes_to_the_longer_run() {
    let s = setup();
    let pristine = s.root.join("pristine");
    assert!(gaswalk(&evolve(&pristine, &s.cfg_old, 6, false), None)
        .status
        .success());
    let fresh_long = s.root.join("fresh-long");
    assert!(gaswalk(&evolve(&fresh_long, &s.cfg_old, 11, false), None)
        .status
        .success());
    let long = results(&fresh_long);
    let work = s.root.join("work");
    let cfg = s.cfg_old.clone();
    let renames = at_every_rename(
        &|w: &Path| evolve(w, &cfg, 11, false),
        &pristine,
        &work,
        &mut |n, w| {
            let o = gaswalk(&evolve(w, &cfg, 11, false), None);
            assert!(
                o.status.success(),
                "abort {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(
                results(w) == long,
                "abort {n}: the extended run equals a fresh 11-generation run"
            );
            assert!(temporaries(w).is_empty(), "abort {n}");
        },
    );
    assert!(renames >= 4, "{renames} renames");
}

#[test]
fn a_run_killed_at_any_rename_resumes_to_the_same_bytes() {
    let s = setup();
    let empty = s.root.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let fresh = s.root.join("fresh");
    assert!(gaswalk(&evolve(&fresh, &s.cfg_old, 6, false), None)
        .status
        .success());
    let want = results(&fresh);
    let work = s.root.join("work");
    let cfg = s.cfg_old.clone();
    at_every_rename(
        &|w: &Path| evolve(w, &cfg, 6, false),
        &empty,
        &work,
        &mut |n, w| {
            let o = gaswalk(&evolve(w, &cfg, 6, false), None);
            assert!(
                o.status.success(),
                "abort {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(results(w) == want, "abort {n}");
            assert!(temporaries(w).is_empty(), "abort {n}");
        },
    );
}

#[test]
fn a_report_killed_at_any_rename_is_completed_by_the_next_report() {
    let s = setup();
    let study = s.root.join("study");
    let args: Vec<String> = [
        "study",
        "--types",
        "1R,6R",
        "--seeds",
        "0",
        "--generations",
        "2",
        "--config",
        s.cfg_old.to_str().unwrap(),
        "--out",
        study.to_str().unwrap(),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    assert!(gaswalk(&args, None).status.success());
    let report = |out: &Path| -> Vec<String> {
        [
            "report",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]
        .iter()
        .map(|x| x.to_string())
        .collect()
    };
    let clean = s.root.join("clean");
    assert!(gaswalk(&report(&clean), None).status.success());
    let listing = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let empty = s.root.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let work = s.root.join("work");
    let renames = at_every_rename(&|w: &Path| report(w), &empty, &work, &mut |n, w| {
        let o = gaswalk(&report(w), None);
        assert!(
            o.status.success(),
            "abort {n}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            listing(w),
            listing(&clean),
            "abort {n}: the same files, no leftovers"
        );
        for f in ["report.md", "table2.csv", "gaits.csv"] {
            assert_eq!(
                std::fs::read(w.join(f)).unwrap(),
                std::fs::read(clean.join(f)).unwrap(),
                "abort {n}: {f}"
            );
        }
    });
    assert!(renames >= 8, "{renames} renames");
}
