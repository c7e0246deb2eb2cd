//! Run folders that cannot be turned against their user (ARCHITECTURE.md, "File safety"): a
//! lock file that is a symlink is refused, never followed; an obstacle where gaswalk keeps
//! its own files is found before the first write; no output overwrites an input; an output
//! that cannot be created is exit 2 in one line for every command.

use crate::common;
use crate::common::{gaswalk_in, ok, refused};
use std::path::Path;

/// Every file under `dir` and a digest of its bytes (a symlink: of its target's path).
fn snapshot(dir: &Path) -> Vec<(String, u64)> {
    use std::hash::{Hash, Hasher};
    let digest = |b: &[u8]| {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        b.hash(&mut h);
        h.finish()
    };
    let mut out = Vec::new();
    for p in common::files_under(dir) {
        let m = std::fs::symlink_metadata(&p).unwrap();
        let name = p.strip_prefix(dir).unwrap().display().to_string();
        if name.ends_with(".lock") && m.is_file() {
            continue; // a lock's text names its last holder: bookkeeping, not a result
        }
        if m.file_type().is_symlink() {
            let target = std::fs::read_link(&p).unwrap();
            out.push((name, digest(target.as_os_str().as_encoded_bytes())));
        } else {
            out.push((name, digest(&std::fs::read(&p).unwrap())));
        }
    }
    out.sort();
    out
}

/// The names whose presence or bytes differ between two snapshots.
fn changed(a: &[(String, u64)], b: &[(String, u64)]) -> Vec<String> {
    let mut names: Vec<String> = a
        .iter()
        .filter(|x| !b.contains(x))
        .chain(b.iter().filter(|x| !a.contains(x)))
        .map(|x| x.0.clone())
        .collect();
    names.dedup();
    names
}

#[cfg(unix)]
#[test]
fn a_lock_file_that_is_a_symlink_is_refused_and_its_target_untouched() {
    use std::os::unix::fs::symlink;
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    let study = [
        "study",
        "--types",
        "6R",
        "--seeds",
        "0-1",
        "--generations",
        "1",
        "--config",
        "c.toml",
        "--out",
        "S",
    ];
    ok(&gaswalk_in(t, &study));
    std::fs::write(t.join("precious.txt"), "precious data\n").unwrap();
    let plant = |lock: &str, target: &str| {
        let p = t.join(lock);
        let _ = std::fs::remove_file(&p);
        symlink(target, &p).unwrap();
    };
    // study, through a run folder's lock and through the results folder's
    plant("S/6R/seed1/.lock", "../../../precious.txt");
    let before = snapshot(&t.join("S"));
    let e = refused(&gaswalk_in(
        t,
        &[
            "study",
            "--types",
            "6R",
            "--seeds",
            "0-1",
            "--generations",
            "2",
            "--config",
            "c.toml",
            "--out",
            "S",
        ],
    ));
    assert!(e.contains("S/6R/seed1/.lock"), "{e}");
    let after = snapshot(&t.join("S"));
    assert!(
        changed(&before, &after).is_empty(),
        "a refused study changes nothing: {:?}",
        changed(&before, &after)
    );
    std::fs::remove_file(t.join("S/6R/seed1/.lock")).unwrap();
    plant("S/.lock", "../precious.txt");
    refused(&gaswalk_in(t, &study));
    // report
    refused(&gaswalk_in(t, &["report", "S", "--no-figures"]));
    std::fs::remove_file(t.join("S/.lock")).unwrap();
    // evolve
    ok(&gaswalk_in(
        t,
        &[
            "evolve",
            "--type",
            "1R",
            "--generations",
            "1",
            "--config",
            "c.toml",
            "--out",
            "E",
        ],
    ));
    plant("E/.lock", "../precious.txt");
    refused(&gaswalk_in(
        t,
        &[
            "evolve",
            "--type",
            "1R",
            "--generations",
            "2",
            "--config",
            "c.toml",
            "--out",
            "E",
        ],
    ));
    // sweep: its folder's claim lock and its variant's run locks
    std::fs::write(
        t.join("s.toml"),
        "types = \"1R\"\nseeds = \"0\"\n[base]\ngenerations = 1\ntrial_steps = 40\n[[variant]]\nname = \"a\"\n",
    )
    .unwrap();
    ok(&gaswalk_in(t, &["sweep", "s.toml", "--out", "W"]));
    plant("W/.claim.lock", "../precious.txt");
    refused(&gaswalk_in(t, &["sweep", "s.toml", "--out", "W"]));
    assert_eq!(
        std::fs::read_to_string(t.join("precious.txt")).unwrap(),
        "precious data\n"
    );
}

#[test]
fn an_obstacle_in_one_run_stops_a_study_force_before_its_first_write() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    let study = |force: bool| {
        let mut a = vec![
            "study",
            "--types",
            "1R,6R",
            "--seeds",
            "0-1",
            "--generations",
            "1",
            "--config",
            "c.toml",
            "--out",
            "S",
        ];
        if force {
            a.push("--force");
        }
        gaswalk_in(t, &a)
    };
    ok(&study(false));
    // a file named .replaced in the last run of the plan
    std::fs::write(t.join("S/6R/seed1/.replaced"), "in the way\n").unwrap();
    let before = snapshot(&t.join("S"));
    let e = refused(&study(true));
    assert!(
        e.contains("S/6R/seed1/.replaced") && e.contains("not a folder"),
        "{e}"
    );
    let after = snapshot(&t.join("S"));
    assert!(
        changed(&before, &after).is_empty(),
        "no run was set aside: {:?}",
        changed(&before, &after)
    );
    // a folder where a result file belongs
    std::fs::remove_file(t.join("S/6R/seed1/.replaced")).unwrap();
    std::fs::remove_file(t.join("S/6R/seed0/peak.json")).unwrap();
    std::fs::create_dir(t.join("S/6R/seed0/peak.json")).unwrap();
    let before = snapshot(&t.join("S"));
    let e = refused(&study(true));
    assert!(e.contains("S/6R/seed0/peak.json"), "{e}");
    let after = snapshot(&t.join("S"));
    assert!(
        changed(&before, &after).is_empty(),
        "{:?}",
        changed(&before, &after)
    );
}

#[test]
fn no_output_overwrites_an_input() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let scenario = "duration_s = 0.1\nlanes = 1\n";
    std::fs::write(t.join("s.toml"), scenario).unwrap();
    let e = refused(&gaswalk_in(t, &["simulate", "s.toml", "--out", "s.toml"]));
    assert!(e.contains("s.toml"), "{e}");
    assert_eq!(std::fs::read_to_string(t.join("s.toml")).unwrap(), scenario);
    // the same file by another spelling
    refused(&gaswalk_in(t, &["simulate", "s.toml", "--out", "./s.toml"]));
    assert_eq!(std::fs::read_to_string(t.join("s.toml")).unwrap(), scenario);
}

#[test]
fn an_output_that_cannot_be_created_is_exit_2_in_one_line_for_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    ok(&gaswalk_in(
        t,
        &[
            "study",
            "--types",
            "6R",
            "--seeds",
            "0",
            "--generations",
            "1",
            "--config",
            "c.toml",
            "--out",
            "S",
        ],
    ));
    std::fs::write(t.join("s.toml"), "duration_s = 0.1\nlanes = 1\n").unwrap();
    std::fs::write(t.join("file"), "a regular file\n").unwrap();
    for args in [
        vec!["report", "S", "--out", "file/sub"],
        vec!["report", "S", "--out", "/proc/gaswalk-test/sub"],
        vec!["replay", "S/6R/seed0/peak.json", "--out", "file/sub"],
        vec![
            "replay",
            "S/6R/seed0/peak.json",
            "--out",
            "/proc/gaswalk-test/sub",
        ],
        vec!["draw", "S/6R/seed0/peak.json", "--out", "file/sub/net"],
        vec![
            "draw",
            "S/6R/seed0/peak.json",
            "--out",
            "/proc/gaswalk-test/net",
        ],
        vec!["simulate", "s.toml", "--out", "/proc/gaswalk-test/x.csv"],
        vec!["simulate", "s.toml", "--out", "file/sub/x.csv"],
        vec![
            "evolve", "--type", "6R", "--config", "c.toml", "--out", "file/sub",
        ],
    ] {
        let o = gaswalk_in(t, &args);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains("file/sub") || e.contains("/proc/gaswalk-test"),
            "{args:?} names the path: {e}"
        );
        assert_eq!(e.trim().lines().count(), 1, "{args:?}: one line: {e}");
    }
}

#[test]
fn frames_compare_and_allow_mixed_say_what_they_do() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    std::fs::write(t.join("d.toml"), "trial_steps = 60\n").unwrap();
    let study = |cfg: &str, seeds: &str, out: &str| {
        ok(&gaswalk_in(
            t,
            &[
                "study",
                "--types",
                "1R,6R",
                "--seeds",
                seeds,
                "--generations",
                "1",
                "--config",
                cfg,
                "--out",
                out,
            ],
        ));
    };
    study("c.toml", "0-1", "A");
    study("c.toml", "2-3", "B");
    // --frames past the trial's end: refused with the trial's own range, not 20 s
    let e = refused(&gaswalk_in(
        t,
        &[
            "replay",
            "A/6R/seed0/peak.json",
            "--frames",
            "0.5,30",
            "--out",
            "r",
        ],
    ));
    assert!(
        e.contains("outside the replay (0 to") && !e.contains("0 to 20"),
        "{e}"
    );
    assert!(!t.join("r").exists(), "nothing written");
    // --compare: columns named after the folders, even of one batching mode
    ok(&gaswalk_in(
        t,
        &["report", "A", "--compare", "B", "--no-figures"],
    ));
    let md = std::fs::read_to_string(t.join("A/report/report.md")).unwrap();
    assert!(
        md.contains("| peak (A) | peak (B) | mean (A) | mean (B) |"),
        "{md}"
    );
    // --allow-mixed pools runs of one type with different settings too, naming them
    study("d.toml", "5", "A");
    let e = refused(&gaswalk_in(t, &["report", "A", "--no-figures"]));
    assert!(
        e.contains("trial_steps") && !e.contains("saved") && !e.contains("asked"),
        "{e}"
    );
    ok(&gaswalk_in(
        t,
        &["report", "A", "--no-figures", "--allow-mixed"],
    ));
    let md = std::fs::read_to_string(t.join("A/report/report.md")).unwrap();
    assert!(
        md.contains("trial_steps (first run: 40, this run: 60) in seed 5"),
        "{md}"
    );
}

#[test]
fn a_refusal_after_an_interrupted_force_names_every_difference() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(t.join("c.toml"), "trial_steps = 40\n").unwrap();
    let evolve = |g: &'static str| {
        vec![
            "evolve",
            "--type",
            "1R",
            "--generations",
            g,
            "--config",
            "c.toml",
            "--out",
            "E",
        ]
    };
    ok(&gaswalk_in(t, &evolve("2")));
    // a force that differs only in --generations, killed after its set-aside, before its
    // first checkpoint (rename 1: the intent; 2-7: the six files; 8: the mark)
    let mut args = evolve("4");
    args.push("--force");
    let o = common::command()
        .current_dir(t)
        .env("GASWALK_ABORT_AT_RENAME", "9")
        .args(&args)
        .output()
        .unwrap();
    assert!(
        o.status.code().is_none(),
        "killed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(t.join("E/.replaced/SET_ASIDE_DONE").is_file());
    let e = refused(&gaswalk_in(t, &evolve("3")));
    assert!(
        e.contains("generations (the old run: 2, asked: 3)")
            && e.contains("generations (the forced run: 4, asked: 3)"),
        "{e}"
    );
}

/// A run folder (or a folder on its way) that is a symlink to nothing: exit 2 naming the
/// link, not a bare "File exists", and nothing made at the link's missing target.
#[test]
fn a_dangling_symlink_where_a_folder_belongs_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::create_dir_all(t.join("runs/6R")).unwrap();
    std::os::unix::fs::symlink(t.join("gone"), t.join("runs/6R/seed0")).unwrap();
    std::os::unix::fs::symlink(t.join("gone-too"), t.join("study")).unwrap();
    for line in [
        "evolve --type 6R --generations 1 --out runs/6R/seed0",
        "study --types 6R --seeds 0 --generations 1 --out study",
    ] {
        let e = common::gw(line, &[]).current_dir(t).refused();
        assert!(e.contains("a symlink to nothing"), "{e}");
        assert!(!e.contains("File exists"), "{e}");
    }
    assert!(!t.join("gone").exists() && !t.join("gone-too").exists());
}
