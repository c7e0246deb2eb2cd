//! Run archives (docs/model.md section 12, "Run archives"): the committed archives give back
//! the files their manifests list, byte for byte; a rerun by a later build checks against a
//! manifest by its results; pack, unpack and verify refuse what they must.

use crate::common;
use crate::common::{copy_tree, gaswalk_in, ok, refused, repo};
use std::path::Path;

/// The manifest's entries: path -> (bytes sha256, results sha256).
fn entries(manifest: &Path) -> std::collections::BTreeMap<String, (String, String)> {
    std::fs::read_to_string(manifest)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.splitn(3, ' ').collect();
            (w.len() == 3 && w[0].len() == 64 && w[1].len() == 64)
                .then(|| (w[2].to_string(), (w[0].to_string(), w[1].to_string())))
        })
        .collect()
}

fn sha256(path: &Path) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(std::fs::read(path).unwrap())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn the_calibration_archive_gives_back_every_file_of_its_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let manifest = repo("docs/calibration/runs.manifest");
    ok(&gaswalk_in(
        tmp.path(),
        &[
            "archive",
            "unpack",
            manifest.to_str().unwrap(),
            "--to",
            "docs/calibration/runs",
        ],
    ));
    let to = tmp.path().join("docs/calibration/runs");
    let listed = entries(&manifest);
    let files = common::files_under(&to);
    assert_eq!(files.len(), listed.len(), "one file per manifest line");
    assert_eq!(
        listed.len(),
        20 * 14 * 10 * 4 + 1,
        "20 variants x 14 types x 10 seeds x 4 files, and the sweep file"
    );
    for f in &files {
        let rel = f.strip_prefix(&to).unwrap().to_string_lossy().into_owned();
        assert_eq!(sha256(f), listed[&rel].0, "{rel}");
    }
    // verify agrees, and a second unpack keeps every file
    let said = ok(&gaswalk_in(
        tmp.path(),
        &[
            "archive",
            "verify",
            manifest.to_str().unwrap(),
            "docs/calibration/runs",
        ],
    ));
    assert!(
        said.contains("11201 identical, 0 with the same results"),
        "{said}"
    );
    let again = ok(&gaswalk_in(
        tmp.path(),
        &[
            "archive",
            "unpack",
            manifest.to_str().unwrap(),
            "--to",
            "docs/calibration/runs",
        ],
    ));
    assert!(
        again.contains("0 run files written, 11201 already there"),
        "{again}"
    );
    report_is_the_committed_one(
        tmp.path(),
        "docs/calibration/runs",
        "docs/calibration/report",
    );
}

/// `gaswalk report FOLDER --out OUT`, run where the archive was unpacked (so that every path
/// a report names reads as in the committed one), gives the committed report's text files
/// (every .md and .csv) byte for byte: a committed sweep report cannot go stale silently.
fn report_is_the_committed_one(dir: &Path, folder: &str, out: &str) {
    ok(&gaswalk_in(dir, &["report", folder, "--out", out]));
    let text = |root: &Path| -> std::collections::BTreeMap<String, Vec<u8>> {
        common::files_under(root)
            .into_iter()
            .filter(|f| f.extension().is_some_and(|x| x == "md" || x == "csv"))
            .map(|f| {
                let rel = f.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                (rel, std::fs::read(&f).unwrap())
            })
            .collect()
    };
    let (made, committed) = (text(&dir.join(out)), text(&repo(out)));
    assert_eq!(
        made.keys().collect::<Vec<_>>(),
        committed.keys().collect::<Vec<_>>(),
        "{out}: the same text files"
    );
    let differ: Vec<&String> = made.keys().filter(|k| made[*k] != committed[*k]).collect();
    assert!(
        differ.is_empty(),
        "{out}: differ from what `gaswalk report {folder} --out {out}` makes now: {differ:?}"
    );
}

/// The test fixtures are the archived files: each one's bytes are its manifest line's.
#[test]
fn the_fixtures_are_copies_of_archived_runs() {
    for (fixtures, manifest) in [
        (
            "tests/data/runs/calibration",
            "docs/calibration/runs.manifest",
        ),
        ("tests/data/runs/ablation", "docs/ablation/runs.manifest"),
    ] {
        let listed = entries(&repo(manifest));
        let root = repo(fixtures);
        let files = common::files_under(&root);
        assert!(files.len() >= 14);
        for f in files {
            let rel = f
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            assert_eq!(Some(&sha256(&f)), listed.get(&rel).map(|e| &e.0), "{rel}");
        }
    }
}

/// An ablation archive gives back its 12 variants from itself and its `default` variant (a
/// calibration body, recorded as equal, stored once) from the calibration's archive.
fn check_ablation_archive(manifest: &str, calibration_body: &str, folder: &str, report: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let manifest = repo(manifest);
    let m = manifest.to_str().unwrap();
    let equal = format!("\nequal default ../calibration/runs.manifest {calibration_body}\n");
    assert!(std::fs::read_to_string(&manifest).unwrap().contains(&equal));
    let said = ok(&gaswalk_in(
        tmp.path(),
        &["archive", "unpack", m, "--to", folder],
    ));
    assert!(said.contains("7281 run files written"), "{said}");
    let calibration = entries(&repo("docs/calibration/runs.manifest"));
    for file in ["1R/seed0/peak.json", "14I/seed9/generations.csv"] {
        let default = tmp.path().join(folder).join("default").join(file);
        assert_eq!(
            sha256(&default),
            calibration[&format!("{calibration_body}/{file}")].0,
            "{file}"
        );
    }
    let said = ok(&gaswalk_in(tmp.path(), &["archive", "verify", m, folder]));
    assert!(
        said.contains(
            "7281 identical, 0 with the same results in other bytes, 0 differ, 0 missing"
        ),
        "{said}"
    );
    report_is_the_committed_one(tmp.path(), folder, report);
}

/// Version 2's ablation: its default is the calibration's t80-c20.
#[test]
fn the_version_2_ablation_archive_gives_back_its_variants_and_its_default() {
    check_ablation_archive(
        "docs/ablation/runs.manifest",
        "t80-c20",
        "abl",
        "docs/ablation/report-v2",
    );
}

/// Version 3's ablation: its default is the calibration's t120-c45 (the default body).
#[test]
fn the_version_3_ablation_archive_gives_back_its_variants_and_its_default() {
    check_ablation_archive(
        "docs/ablation/runs-v3.manifest",
        "t120-c45",
        "docs/ablation/runs-v3",
        "docs/ablation/report-v3",
    );
}

/// docs/results/runs is the default study made again by 0.3.0 (record format 2, made_by):
/// other bytes than the calibration's t120-c45 of 0.1.0, the same results, so it verifies.
#[test]
fn a_rerun_by_a_later_build_verifies_by_its_results() {
    let tmp = tempfile::tempdir().unwrap();
    copy_tree(
        &repo("docs/results/runs"),
        &tmp.path().join("rerun/t120-c45"),
    );
    let manifest = repo("docs/calibration/runs.manifest");
    let m = manifest.to_str().unwrap();
    let said = ok(&gaswalk_in(
        tmp.path(),
        &["archive", "verify", m, "rerun", "--partial"],
    ));
    // generations.csv is byte-identical; the three JSON records are format 2; the other 19
    // variants and the sweep file are missing
    assert!(
        said.contains(
            "140 identical, 420 with the same results in other bytes, 0 differ, 10641 missing"
        ),
        "{said}"
    );
    // without --partial the missing variants fail the check (exit 1)
    let o = gaswalk_in(tmp.path(), &["archive", "verify", m, "rerun"]);
    assert_eq!(o.status.code(), Some(1));
    // one changed fitness is a difference, named
    let peak = tmp.path().join("rerun/t120-c45/6R/seed0/peak.json");
    let text = std::fs::read_to_string(&peak).unwrap();
    let mut j: serde_json::Value = serde_json::from_str(&text).unwrap();
    j["fitness"] = serde_json::json!(j["fitness"].as_f64().unwrap() + 1e-9);
    std::fs::write(&peak, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let o = gaswalk_in(tmp.path(), &["archive", "verify", m, "rerun", "--partial"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("differs: t120-c45/6R/seed0/peak.json"),
        "{err}"
    );
    // a record whose embedded friction was edited has the same results digest (the digest
    // leaves settings out) but would replay otherwise: it differs, and says why
    let best = tmp.path().join("rerun/t120-c45/1R/seed0/final_best.json");
    let mut j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&best).unwrap()).unwrap();
    j["settings"]["model"]["friction_mu"] = serde_json::json!(0.9);
    std::fs::write(&best, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let o = gaswalk_in(tmp.path(), &["archive", "verify", m, "rerun", "--partial"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("differs: t120-c45/1R/seed0/final_best.json (its settings differ from its run.json's: model.friction_mu (record: 0.9, run.json: 0.8))"),
        "{err}"
    );
}

/// A small study packed, unpacked and checked: duplicate files stored once, a damaged
/// archive and a folder holding other bytes refused with nothing written.
#[test]
fn pack_and_unpack_a_study_and_refuse_what_they_must() {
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
            "0-1",
            "--generations",
            "2",
            "--config",
            "short.toml",
            "--out",
            "S/runs",
        ],
    ));
    // a copy of a run under a second name: the archive holds its files once
    copy_tree(&t.join("S/runs/1R"), &t.join("S/runs/copy/1R"));
    let said = ok(&gaswalk_in(t, &["archive", "pack", "S/runs"]));
    assert!(said.contains("packed 24 run files (16 distinct)"), "{said}");
    let archive = std::fs::read(t.join("S/runs.tar.xz")).unwrap();
    // reproducible: the same folder packs to the same bytes
    ok(&gaswalk_in(
        t,
        &[
            "archive",
            "pack",
            "S/runs",
            "--archive",
            "S/again.tar.xz",
            "--manifest",
            "S/again.manifest",
        ],
    ));
    assert_eq!(archive, std::fs::read(t.join("S/again.tar.xz")).unwrap());
    ok(&gaswalk_in(
        t,
        &["archive", "unpack", "S/runs.manifest", "--to", "back"],
    ));
    for f in common::files_under(&t.join("back")) {
        let rel = f.strip_prefix(t.join("back")).unwrap();
        assert_eq!(
            std::fs::read(&f).unwrap(),
            std::fs::read(t.join("S/runs").join(rel)).unwrap()
        );
    }
    ok(&gaswalk_in(
        t,
        &["archive", "verify", "S/runs.manifest", "back"],
    ));
    // a study equal to one another manifest lists: recorded as equal, stored there only
    copy_tree(&t.join("S/runs/copy"), &t.join("T/runs/v"));
    copy_tree(&t.join("S/runs/6R"), &t.join("T/runs/w/6R"));
    let said = ok(&gaswalk_in(
        t,
        &[
            "archive",
            "pack",
            "T/runs",
            "--equal",
            "v=../S/runs.manifest:copy",
        ],
    ));
    assert!(
        said.contains("packed 8 run files"),
        "only w is stored: {said}"
    );
    ok(&gaswalk_in(
        t,
        &["archive", "unpack", "T/runs.manifest", "--to", "T2"],
    ));
    assert_eq!(
        std::fs::read(t.join("T2/v/1R/seed1/peak.json")).unwrap(),
        std::fs::read(t.join("S/runs/1R/seed1/peak.json")).unwrap()
    );
    ok(&gaswalk_in(
        t,
        &["archive", "verify", "T/runs.manifest", "T2"],
    ));
    // a study that is not equal is refused, naming the file
    std::fs::write(t.join("T/runs/v/1R/seed0/generations.csv"), "edited").unwrap();
    let e = refused(&gaswalk_in(
        t,
        &[
            "archive",
            "pack",
            "T/runs",
            "--equal",
            "v=../S/runs.manifest:copy",
        ],
    ));
    assert!(
        e.contains("v/1R/seed0/generations.csv") && e.contains("not equal"),
        "{e}"
    );
    // a folder holding other bytes under a listed path: refused, nothing written
    let other = t.join("other");
    std::fs::create_dir_all(other.join("1R/seed0")).unwrap();
    std::fs::write(other.join("1R/seed0/peak.json"), "{}").unwrap();
    let e = refused(&gaswalk_in(
        t,
        &["archive", "unpack", "S/runs.manifest", "--to", "other"],
    ));
    assert!(
        e.contains("other bytes") && e.contains("nothing was written"),
        "{e}"
    );
    assert_eq!(common::files_under(&other).len(), 1);
    assert_eq!(
        std::fs::read_to_string(other.join("1R/seed0/peak.json")).unwrap(),
        "{}"
    );
    // a damaged archive: refused before anything is extracted
    let mut bad = archive.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 1;
    std::fs::write(t.join("S/runs.tar.xz"), &bad).unwrap();
    let e = refused(&gaswalk_in(
        t,
        &["archive", "unpack", "S/runs.manifest", "--to", "fresh"],
    ));
    assert!(e.contains("SHA-256"), "{e}");
    assert!(!t.join("fresh").exists());
    // a malformed manifest names its line
    std::fs::write(
        t.join("bad.manifest"),
        "# gaswalk run manifest, format 1\nfolder runs\nnonsense\n",
    )
    .unwrap();
    let e = refused(&gaswalk_in(t, &["archive", "unpack", "bad.manifest"]));
    assert!(e.contains("bad.manifest:3"), "{e}");
}

/// A manifest is input from someone else: it never chooses where files go, or what is read,
/// outside the folder the user named; a symlink inside the target, a damaged second archive
/// or a cut stream write nothing at all (issue 39's containment and all-or-nothing cases).
#[test]
fn unpack_writes_nothing_outside_the_folder_and_nothing_at_all_when_it_refuses() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    short_1r_study(t, "0");
    ok(&gaswalk_in(t, &["archive", "pack", "S/runs"]));
    let text = std::fs::read_to_string(t.join("S/runs.manifest")).unwrap();
    let edited = |from: &str, to: &str| {
        let m = t.join("S/edited.manifest");
        std::fs::write(&m, text.replace(from, to)).unwrap();
        m
    };
    // folder and archive lines that leave the manifest's folder
    for (from, to) in [
        ("folder runs", "folder ../../outside"),
        ("folder runs", "folder /tmp/gaswalk-outside"),
        ("archive runs.tar.xz", "archive /etc/passwd"),
        ("archive runs.tar.xz", "archive ../runs.tar.xz"),
    ] {
        let m = edited(from, to);
        let e = refused(&gaswalk_in(t, &["archive", "unpack", m.to_str().unwrap()]));
        assert!(e.contains("below the manifest's folder"), "{to}: {e}");
    }
    assert!(!t.join("outside").exists() && !Path::new("/tmp/gaswalk-outside").exists());
    // a symlinked subfolder of the target: refused, nothing written through it
    let elsewhere = t.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::create_dir_all(t.join("U")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, t.join("U/1R")).unwrap();
    let e = refused(&gaswalk_in(
        t,
        &["archive", "unpack", "S/runs.manifest", "--to", "U"],
    ));
    assert!(e.contains("a symlink inside the folder"), "{e}");
    assert!(
        common::files_under(&elsewhere).is_empty(),
        "nothing written through the link"
    );
    // a cut stream whose manifest matches it: exit 2 naming the archive, nothing written
    let data = std::fs::read(t.join("S/runs.tar.xz")).unwrap();
    std::fs::write(t.join("S/cut.tar.xz"), &data[..data.len() / 2]).unwrap();
    use sha2::Digest;
    let cut_hash: String = sha2::Sha256::digest(&data[..data.len() / 2])
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let archive_line = text
        .lines()
        .find(|l| l.starts_with("archive "))
        .unwrap()
        .to_string();
    let m = edited(&archive_line, &format!("archive cut.tar.xz {cut_hash}"));
    let e = refused(&gaswalk_in(
        t,
        &["archive", "unpack", m.to_str().unwrap(), "--to", "C"],
    ));
    assert!(
        e.contains("cut.tar.xz") && e.contains("cut or damaged"),
        "{e}"
    );
    assert!(
        common::files_under(&t.join("C")).is_empty(),
        "all or nothing"
    );
    // the same archive whole: every file, and no staging folder left
    ok(&gaswalk_in(
        t,
        &["archive", "unpack", "S/runs.manifest", "--to", "W"],
    ));
    assert_eq!(common::files_under(&t.join("W")).len(), 4);
    assert!(std::fs::read_dir(t.join("W")).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with(".unpacking")));
}

/// A symlinked run folder is refused by name, never left out of an archive silently; a
/// hard-linked lock file is refused, never truncated (issue 39).
#[test]
fn pack_refuses_a_symlinked_run_folder_and_a_lock_refuses_a_hard_link() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    short_1r_study(t, "0");
    std::fs::rename(t.join("S/runs/1R"), t.join("real-1R")).unwrap();
    std::os::unix::fs::symlink(t.join("real-1R"), t.join("S/runs/1R")).unwrap();
    let e = refused(&gaswalk_in(t, &["archive", "pack", "S/runs"]));
    assert!(e.contains("a symlink to a folder"), "{e}");
    assert!(!t.join("S/runs.tar.xz").exists() && !t.join("S/runs.manifest").exists());
    // a lock hard-linked to a precious file
    std::fs::create_dir_all(t.join("R/1R/seed0")).unwrap();
    std::fs::write(t.join("precious.txt"), "keep me\n").unwrap();
    std::fs::hard_link(t.join("precious.txt"), t.join("R/1R/seed0/.lock")).unwrap();
    let e = common::gw(
        "evolve --type 1R --seed 0 --generations 1 --config short.toml --out R/1R/seed0",
        &[],
    )
    .current_dir(t)
    .refused();
    assert!(e.contains("hard link"), "{e}");
    assert_eq!(
        std::fs::read_to_string(t.join("precious.txt")).unwrap(),
        "keep me\n"
    );
}

/// pack refuses an unfinished run (a killed study's, with no final_best.json) by name and
/// writes nothing (issue 39). (pack also takes the folder's lock as a report does, so a
/// study writing the folder refuses it; that race is not tested here.)
#[test]
fn pack_refuses_unfinished_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    short_1r_study(t, "0-1");
    std::fs::remove_file(t.join("S/runs/1R/seed1/final_best.json")).unwrap();
    let e = refused(&gaswalk_in(t, &["archive", "pack", "S/runs"]));
    assert!(
        e.contains("1 unfinished run(s): 1R/seed1 (no final_best.json)"),
        "{e}"
    );
    assert!(!t.join("S/runs.tar.xz").exists() && !t.join("S/runs.manifest").exists());
}

/// A one-generation 1R study of 2 s trials into `t/S/runs` (its config `t/short.toml`), the
/// folder the archive tests above pack and unpack.
fn short_1r_study(t: &Path, seeds: &str) {
    std::fs::write(t.join("short.toml"), "trial_steps = 40\n").unwrap();
    common::gw(
        "study --types 1R --seeds {} --generations 1 --config short.toml --out S/runs",
        &[&seeds],
    )
    .current_dir(t)
    .ok();
}

/// A researcher's own sweep (friction 0.5 and 1.0 over two types, two seeds, a short trial),
/// packed, unpacked elsewhere and reported: the archive carries sweep.toml, so the unpacked
/// folder is a sweep; sweep.md names friction as its column, leaves out the calibration's
/// losses, says the paper's comparisons cannot be judged and why, and draws no empty
/// sweep.png; each variant's robustness census perturbs its own friction.
#[test]
fn an_own_sweep_archived_and_unpacked_is_reported_in_its_own_terms() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::fs::write(
        t.join("friction.toml"),
        "types = \"6R,1R\"\nseeds = \"0-1\"\n\n[base]\ngenerations = 1\ntrial_steps = 200\n\n[[variant]]\nname = \"mu05\"\n[variant.model]\nfriction_mu = 0.5\n\n[[variant]]\nname = \"mu10\"\n[variant.model]\nfriction_mu = 1.0\n",
    )
    .unwrap();
    ok(&gaswalk_in(t, &["sweep", "friction.toml", "--out", "sw"]));
    ok(&gaswalk_in(t, &["archive", "pack", "sw"]));
    let manifest = std::fs::read_to_string(t.join("sw.manifest")).unwrap();
    assert!(
        manifest.lines().any(|l| l.ends_with(" sweep.toml")),
        "{manifest}"
    );
    ok(&gaswalk_in(
        t,
        &["archive", "unpack", "sw.manifest", "--to", "x"],
    ));
    assert_eq!(
        std::fs::read(t.join("x/sweep.toml")).unwrap(),
        std::fs::read(t.join("sw/sweep.toml")).unwrap()
    );
    ok(&gaswalk_in(t, &["report", "x"]));
    let md = std::fs::read_to_string(t.join("x/sweep.md")).unwrap();
    for want in [
        "| variant | friction_mu | runs | P_max |",
        "| mu05 | 0.5 | 4 |",
        "| mu10 | 1.0 | 4 |",
        "**Not the paper's design** (2 of the paper's 14 types, 2 runs per type (the paper: 10), 1 generation (the paper: 200), 5 s trials (the paper: 20 s))",
        "| cannot be judged |",
        "No sweep.png",
    ] {
        assert!(md.contains(want), "sweep.md lacks `{want}`:\n{md}");
    }
    for unwanted in ["L3", "tau_max", "Replication ceiling", "of 11 |"] {
        assert!(!md.contains(unwanted), "sweep.md has `{unwanted}`:\n{md}");
    }
    assert!(!t.join("x/sweep.png").exists());
    let variant = std::fs::read_to_string(t.join("x/mu05/report/report.md")).unwrap();
    assert!(
        variant.contains("the friction coefficient 0.4375 and 0.5625 (0.5 in the run)"),
        "{variant}"
    );
    // its own settings named at the top
    assert!(
        variant.contains("**Settings other than the defaults**")
            && variant.contains("friction_mu (this study: 0.5, default: 0.8)"),
        "{variant}"
    );
    // the packed folder gone (as a clean clone holds only the archive and the sweep file):
    // a replay of one of its records, and its report, say which manifest to unpack
    std::fs::remove_dir_all(t.join("sw")).unwrap();
    std::fs::create_dir(t.join("sw")).unwrap();
    std::fs::copy(t.join("x/sweep.toml"), t.join("sw/sweep.toml")).unwrap();
    for args in [
        &["replay", "sw/mu05/6R/seed0/peak.json"][..],
        &["report", "sw"][..],
    ] {
        let e = refused(&gaswalk_in(t, args));
        assert!(e.contains("`gaswalk archive unpack sw.manifest`"), "{e}");
    }
    // the archive in place of its manifest, the arguments of verify swapped, no manifest
    for (args, says) in [
        (
            &["archive", "unpack", "sw.tar.xz"][..],
            "not a manifest (not text",
        ),
        (
            &["archive", "verify", "x", "sw.manifest"][..],
            "x: a folder, not a manifest",
        ),
        (
            &["archive", "unpack", "none.manifest"][..],
            "no such manifest",
        ),
    ] {
        let e = refused(&gaswalk_in(t, args));
        assert!(e.contains(says), "{e}");
    }
}
