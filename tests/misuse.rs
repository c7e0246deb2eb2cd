//! The misuse suite: a command killed at every point where it makes a write take effect
//! (each rename; `GASWALK_ABORT_AT_RENAME=N` aborts the process just before its N-th), then
//! the folder checked: the next command gives either the old result byte for byte or the
//! new one, never neither (ARCHITECTURE.md, "File safety").

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common;
use crate::common::{argv, temporaries, Gw};

const RESULTS: [&str; 4] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
];

/// `gaswalk ARGS`, aborted just before its `n`-th rename (core/src/environment.rs's test hook).
fn aborted_at(args: &[String], n: u64) -> Output {
    Gw::new(args)
        .env("GASWALK_ABORT_AT_RENAME", n.to_string())
        .output()
}

fn evolve(out: &Path, cfg: &Path, generations: u32, force: bool) -> Vec<String> {
    let mut a: Vec<String> = argv(
        "evolve --type 1R --seed 3 --generations {} --config {} --out {}",
        &[&generations.to_string(), &cfg, &out],
    );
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

/// An exact replica of an interrupted folder, replacing `to` (`cp -r`: empty folders and
/// symlinks as they are, which `common::copy_tree`, a copy of the files only, would lose).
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
        let o = aborted_at(&args(work), n);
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
    Gw::new(evolve(&pristine, &s.cfg_old, 6, false)).ok();
    let old = results(&pristine);
    let fresh_new = s.root.join("fresh-new");
    Gw::new(evolve(&fresh_new, &s.cfg_new, 6, false)).ok();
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
            let o = Gw::new(evolve(w, &cfg_old, 6, false)).output();
            assert!(
                o.status.success(),
                "abort {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(results(w) == old, "abort {n}: the old run is back");
            assert!(!w.join(".replaced").exists(), "abort {n}");
            // or the force again: the new run
            let o = Gw::new(evolve(&aside, &cfg_new, 6, true)).output();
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
    Gw::new(evolve(&pristine, &s.cfg_old, 6, false)).ok();
    let fresh_long = s.root.join("fresh-long");
    Gw::new(evolve(&fresh_long, &s.cfg_old, 11, false)).ok();
    let long = results(&fresh_long);
    let work = s.root.join("work");
    let cfg = s.cfg_old.clone();
    let old = results(&pristine);
    let aside = s.root.join("aside");
    let mut refused = 0;
    let renames = at_every_rename(
        &|w: &Path| evolve(w, &cfg, 11, false),
        &pristine,
        &work,
        &mut |n, w| {
            // the old 6-generation command on a copy: the old run byte for byte (run.json
            // included), or a refusal that says where the extension got to and changes nothing
            copy_dir(w, &aside);
            // every file but the lock, which holds the PID of its last holder
            let files = |d: &Path| {
                common::files_under(d)
                    .into_iter()
                    .filter(|f| !f.ends_with(".lock"))
                    .map(|f| (f.clone(), std::fs::read(&f).unwrap()))
                    .collect::<Vec<_>>()
            };
            let before = files(&aside);
            let o = Gw::new(evolve(&aside, &cfg, 6, false)).output();
            let err = String::from_utf8_lossy(&o.stderr);
            match o.status.code() {
                Some(0) => assert!(results(&aside) == old, "abort {n}: the old run, {err}"),
                Some(2) => {
                    refused += 1;
                    assert!(err.contains("past generation"), "abort {n}: {err}");
                    assert!(
                        before == files(&aside),
                        "abort {n}: a refusal changes nothing"
                    );
                }
                other => panic!("abort {n}: exit {other:?}: {err}"),
            }
            let o = Gw::new(evolve(w, &cfg, 11, false)).output();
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
    assert!(
        refused < renames as usize,
        "the old command restores at some kill points"
    );
}

#[test]
fn a_run_killed_at_any_rename_resumes_to_the_same_bytes() {
    let s = setup();
    let empty = s.root.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let fresh = s.root.join("fresh");
    Gw::new(evolve(&fresh, &s.cfg_old, 6, false)).ok();
    let want = results(&fresh);
    let work = s.root.join("work");
    let cfg = s.cfg_old.clone();
    at_every_rename(
        &|w: &Path| evolve(w, &cfg, 6, false),
        &empty,
        &work,
        &mut |n, w| {
            let o = Gw::new(evolve(w, &cfg, 6, false)).output();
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
    let args = argv(
        "study --types 1R,6R --seeds 0 --generations 2 --config {} --out {}",
        &[&s.cfg_old, &study],
    );
    Gw::new(&args).ok();
    let report = |out: &Path| argv("report {} --out {}", &[&study, &out]);
    let clean = s.root.join("clean");
    Gw::new(report(&clean)).ok();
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
        let o = Gw::new(report(w)).output();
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

/// `study` over three types and two seeds, into `out`.
fn study(out: &Path, cfg: &Path, generations: u32, force: bool) -> Vec<String> {
    let mut a: Vec<String> = argv(
        "study --types 1R,6R,12I --seeds 0-1 --generations {} --config {} --out {}",
        &[&generations.to_string(), &cfg, &out],
    );
    if force {
        a.push("--force".into());
    }
    a
}

/// The result files of every run of [`study`], in plan order.
fn study_results(out: &Path) -> Vec<Vec<u8>> {
    ["1R", "6R", "12I"]
        .iter()
        .flat_map(|t| (0..2).map(move |s| out.join(t).join(format!("seed{s}"))))
        .flat_map(|d| results(&d))
        .collect()
}

/// No run folder of [`study`] holds a journal of a force.
fn no_journal(out: &Path) -> bool {
    ["1R", "6R", "12I"]
        .iter()
        .all(|t| (0..2).all(|s| !out.join(t).join(format!("seed{s}/.replaced")).exists()))
}

#[test]
fn a_study_force_killed_anywhere_is_finished_by_its_command_or_undone_by_the_old_one() {
    let s = setup();
    let pristine = s.root.join("pristine");
    Gw::new(study(&pristine, &s.cfg_old, 3, false)).ok();
    let old = study_results(&pristine);
    let fresh_new = s.root.join("fresh-new");
    Gw::new(study(&fresh_new, &s.cfg_new, 5, false)).ok();
    let new = study_results(&fresh_new);
    let other = s.root.join("other.toml");
    std::fs::write(&other, "trial_steps = 90\n").unwrap();
    let (work, aside, third) = (
        s.root.join("work"),
        s.root.join("aside"),
        s.root.join("third"),
    );
    // 20 kill points spread over the force's ~130 renames (its intents, set-asides, the
    // runs' checkpoints and results, the clearing)
    let mut journals = 0;
    for k in 0..20u64 {
        let n = 1 + (k * 53 + 7) % 130;
        copy_dir(&pristine, &work);
        let o = aborted_at(&study(&work, &s.cfg_new, 5, true), n);
        if o.status.success() {
            assert!(
                study_results(&work) == new,
                "abort {n}: the force ran through"
            );
            continue;
        }
        assert!(
            o.status.code().is_none(),
            "abort {n}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        journals += usize::from(!no_journal(&work));
        copy_dir(&work, &aside);
        copy_dir(&work, &third);
        // a third command is refused and changes nothing, or (no journal yet) is refused as
        // finished runs of other settings
        let before = snapshot_bytes(&third);
        let o = Gw::new(study(&third, &other, 5, false)).output();
        assert_eq!(
            o.status.code(),
            Some(2),
            "abort {n}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            snapshot_bytes(&third) == before,
            "abort {n}: a refused command changes nothing"
        );
        // the old command: the old study, byte for byte
        let o = Gw::new(study(&work, &s.cfg_old, 3, false)).output();
        assert!(
            o.status.success(),
            "abort {n}: old: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            study_results(&work) == old,
            "abort {n}: the old study is back"
        );
        assert!(no_journal(&work), "abort {n}");
        // the forced command, without --force: the new study, byte for byte
        let o = Gw::new(study(&aside, &s.cfg_new, 5, false)).output();
        assert!(
            o.status.success(),
            "abort {n}: new: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            study_results(&aside) == new,
            "abort {n}: the force is finished"
        );
        assert!(no_journal(&aside), "abort {n}");
        assert!(temporaries(&aside).is_empty(), "abort {n}");
    }
    assert!(
        journals >= 10,
        "most kills leave a journal to settle ({journals})"
    );
}

/// A study force killed in its first renames, before its journal is in every run folder:
/// the forced command without --force is refused naming the interrupted force and what
/// finishes it (not as a plain "other settings"); with --force it finishes to the forced
/// study byte for byte, and the old command gives the old study back (issue 39).
#[test]
fn a_study_force_killed_in_its_first_renames_is_named_by_the_forced_command() {
    let s = setup();
    let pristine = s.root.join("pristine");
    Gw::new(study(&pristine, &s.cfg_old, 2, false)).ok();
    let old = study_results(&pristine);
    let fresh_new = s.root.join("fresh-new");
    Gw::new(study(&fresh_new, &s.cfg_new, 2, false)).ok();
    let new = study_results(&fresh_new);
    let (work, back) = (s.root.join("work"), s.root.join("back"));
    for n in 1..=4u64 {
        copy_dir(&pristine, &work);
        let o = aborted_at(&study(&work, &s.cfg_new, 2, true), n);
        assert!(o.status.code().is_none(), "abort {n}: killed");
        assert!(!no_journal(&work), "abort {n}: some run holds the journal");
        copy_dir(&work, &back);
        let before = snapshot_bytes(&work);
        let e = Gw::new(study(&work, &s.cfg_new, 2, false)).refused();
        assert!(
            e.contains("a --force to exactly these settings was interrupted")
                && e.contains("with --force to finish it"),
            "abort {n}: {e}"
        );
        assert!(
            snapshot_bytes(&work) == before,
            "abort {n}: the refusal changes nothing"
        );
        Gw::new(study(&work, &s.cfg_new, 2, true)).ok();
        assert!(
            study_results(&work) == new,
            "abort {n}: the force is finished"
        );
        Gw::new(study(&back, &s.cfg_old, 2, false)).ok();
        assert!(
            study_results(&back) == old,
            "abort {n}: the old study is back"
        );
        assert!(no_journal(&back), "abort {n}");
    }
}

/// Every file under `dir` but lock files, with its bytes.
fn snapshot_bytes(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    common::files_under(dir)
        .into_iter()
        .filter(|p| !p.to_string_lossy().ends_with(".lock"))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect()
}
