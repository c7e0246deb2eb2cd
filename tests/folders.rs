//! Run folders that cannot be corrupted: a lock per run folder, settings checked for finished
//! runs, extension, atomic --force, no temporary file left behind, bad input refused.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common;
use crate::common::{argv, gw, temporaries, Gw};

const RESULTS: [&str; 4] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
];

/// The bytes of a run folder's result files, in [`RESULTS`] order.
fn result_bytes(dir: &Path) -> Vec<Vec<u8>> {
    RESULTS
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect()
}

fn fast_config(dir: &Path) -> String {
    let p = dir.join("fast.toml");
    std::fs::write(&p, "trial_steps = 120\n").unwrap();
    p.display().to_string()
}

fn evolve_args(out: &Path, cfg: &str, generations: u32) -> Vec<String> {
    let g = generations.to_string();
    argv(
        "evolve --type 1R --seed 3 --generations {} --config {} --out {}",
        &[&g, &cfg, &out],
    )
}

/// A finished 2-generation run in `<tmp>/r` and the command line that made it.
fn finished_run(tmp: &Path) -> (PathBuf, Vec<String>) {
    let cfg = fast_config(tmp);
    let dir = tmp.join("r");
    let args = evolve_args(&dir, &cfg, 2);
    Gw::new(&args).ok();
    (dir, args)
}

fn same_results(a: &Path, b: &Path) {
    for f in RESULTS {
        let x = std::fs::read(a.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", a.display()));
        let y = std::fs::read(b.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", b.display()));
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

fn wait_for_generations(dir: &Path, n: usize, child: &mut std::process::Child) {
    let started = Instant::now();
    loop {
        let lines = std::fs::read_to_string(dir.join("generations.csv"))
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if lines > n || started.elapsed() > Duration::from_secs(120) {
            return;
        }
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn a_second_run_on_a_folder_in_use_is_refused_and_the_first_is_undisturbed() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let (busy, alone) = (tmp.path().join("busy"), tmp.path().join("alone"));
    let mut first = Gw::new(evolve_args(&busy, &cfg, 60)).spawn_quiet();
    wait_for_generations(&busy, 2, &mut first);
    let second = Gw::new(evolve_args(&busy, &cfg, 60)).output();
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains("in use by gaswalk process"), "{err}");
    assert!(
        err.contains(&first.id().to_string()),
        "names the process: {err}"
    );
    // a different seed into the same folder is refused too
    let mut other = evolve_args(&busy, &cfg, 60);
    other[4] = "4".into();
    assert_eq!(Gw::new(&other).output().status.code(), Some(2));
    assert!(first.wait().unwrap().success());
    Gw::new(evolve_args(&alone, &cfg, 60)).ok();
    same_results(&busy, &alone);
    assert!(temporaries(tmp.path()).is_empty());
}

#[test]
fn concurrent_study_shards_into_one_folder_equal_one_study() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let (shared, one) = (tmp.path().join("shared"), tmp.path().join("one"));
    let study = |out: &Path, shard: Option<&str>| {
        let mut a: Vec<String> = argv(
            "study --types 1R,6R --seeds 0-2 --generations 3 --config {} --out {}",
            &[&cfg, &out],
        );
        if let Some(s) = shard {
            a.push("--shard".into());
            a.push(s.into());
        }
        Gw::new(a).spawn()
    };
    let children: Vec<_> = ["1/2", "2/2"]
        .iter()
        .map(|s| study(&shared, Some(s)))
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(study(&one, None)
        .wait_with_output()
        .unwrap()
        .status
        .success());
    for t in ["1R", "6R"] {
        for s in 0..3 {
            same_results(
                &shared.join(t).join(format!("seed{s}")),
                &one.join(t).join(format!("seed{s}")),
            );
        }
    }
    // a report refuses a folder a study is writing; afterwards it works
    let cfg_long = tmp.path().join("long.toml");
    std::fs::write(&cfg_long, "trial_steps = 400\n").unwrap();
    let mut busy = gw(
        "study --types 5R --seeds 0 --generations 30 --config {} --out {}",
        &[&cfg_long, &shared],
    )
    .spawn_quiet();
    wait_for_generations(&shared.join("5R/seed0"), 1, &mut busy);
    let rep = gw("report {} --no-figures", &[&shared]).output();
    let still_running = busy.try_wait().unwrap().is_none();
    busy.kill().ok();
    busy.wait().ok();
    if still_running {
        assert_eq!(
            rep.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&rep.stderr)
        );
        assert!(String::from_utf8_lossy(&rep.stderr).contains("in use"));
    }
}

#[test]
fn a_finished_run_with_other_settings_is_refused_naming_the_setting() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let res = tmp.path().join("res");
    let dir = res.join("1R").join("seed3");
    Gw::new(evolve_args(&dir, &cfg, 2)).ok();
    let before: Vec<Vec<u8>> = RESULTS
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let other_cfg = tmp.path().join("other.toml");
    std::fs::write(&other_cfg, "trial_steps = 120\n[model]\ntrunk_mass = 50\n").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            evolve_args(&dir, other_cfg.to_str().unwrap(), 2),
            "model.trunk_mass",
        ),
        (
            {
                let mut a = evolve_args(&dir, &cfg, 2);
                a[4] = "7".into();
                a
            },
            "seed",
        ),
        (evolve_args(&dir, &cfg, 1), "finished with 2 generations"),
        (
            {
                let mut a = evolve_args(&dir, &cfg, 2);
                a.extend(["--batching".into(), "generation".into()]);
                a
            },
            "batching",
        ),
    ];
    for (args, needle) in cases {
        let err = Gw::new(&args).exits(2);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let after: Vec<Vec<u8>> = RESULTS
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    assert!(before == after, "refusals touched nothing");
    // a study counts it as finished only with its own settings
    let err = gw(
        "study --types 1R --seeds 3 --generations 2 --config {} --out {}",
        &[&other_cfg, &res],
    )
    .exits(2);
    assert!(err.contains("trunk_mass"), "{err}");
    // and a report refuses to pool runs of one type made with different settings
    let pool = tmp.path().join("pool");
    let mk = |seed: &str, c: &str| {
        let o = gw(
            "evolve --type 1R --seed {} --generations 1 --config {} --out {}",
            &[
                &seed,
                &c,
                &pool
                    .join("1R")
                    .join(format!("seed{seed}"))
                    .to_str()
                    .unwrap(),
            ],
        )
        .output();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    mk("0", &cfg);
    mk("1", other_cfg.to_str().unwrap());
    let err = gw("report {} --no-figures", &[&pool]).exits(2);
    assert!(err.contains("trunk_mass") && err.contains("seed1"), "{err}");
}

#[test]
fn extending_a_finished_run_equals_a_fresh_longer_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let (ext, fresh) = (tmp.path().join("ext"), tmp.path().join("fresh"));
    Gw::new(evolve_args(&ext, &cfg, 6)).ok();
    Gw::new(evolve_args(&ext, &cfg, 9)).ok();
    Gw::new(evolve_args(&fresh, &cfg, 9)).ok();
    same_results(&ext, &fresh);
    // and an extension killed midway is not finished; the next command completes it
    let twice = tmp.path().join("twice");
    Gw::new(evolve_args(&twice, &cfg, 6)).ok();
    let mut child = Gw::new(evolve_args(&twice, &cfg, 30)).spawn_quiet();
    wait_for_generations(&twice, 9, &mut child);
    child.kill().ok();
    child.wait().ok();
    if !twice.join("final_best.json").exists() {
        let said = Gw::new(evolve_args(&twice, &cfg, 30)).ok();
        assert!(said.contains("1 run(s) done"));
    }
}

/// An extension refused for a damaged checkpoint touches nothing: the finished run and the
/// command that made it still work (it used to delete final_best.json before the refusal).
#[test]
fn an_extension_refused_for_a_damaged_checkpoint_keeps_the_finished_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let dir = tmp.path().join("r");
    Gw::new(evolve_args(&dir, &cfg, 4)).ok();
    let old: Vec<Vec<u8>> = RESULTS
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let cp = dir.join("checkpoint.json");
    let text = std::fs::read(&cp).unwrap();
    std::fs::write(&cp, &text[..text.len() / 2]).unwrap();
    let err = Gw::new(evolve_args(&dir, &cfg, 6)).exits(2);
    assert!(err.contains("checkpoint.json"));
    for (f, bytes) in RESULTS.iter().zip(&old) {
        assert_eq!(&std::fs::read(dir.join(f)).unwrap(), bytes, "{f} unchanged");
    }
    // the original command still sees a finished run
    Gw::new(evolve_args(&dir, &cfg, 4)).ok();
}

#[test]
fn a_forced_run_killed_midway_is_never_taken_for_a_finished_one() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let dir = tmp.path().join("r");
    Gw::new(evolve_args(&dir, &cfg, 8)).ok();
    let old: Vec<Vec<u8>> = RESULTS
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    for delay_ms in [30u64, 150, 400] {
        let mut args = evolve_args(&dir, &cfg, 8);
        args.push("--force".into());
        let mut child = Gw::new(&args).spawn_quiet();
        std::thread::sleep(Duration::from_millis(delay_ms));
        child.kill().ok();
        let finished_by_then = child.wait().map(|s| s.success()).unwrap_or(false);
        if finished_by_then {
            continue;
        }
        if dir.join("final_best.json").exists() {
            // killed before it set the old files aside: the old finished run, intact
            let now: Vec<Vec<u8>> = RESULTS
                .iter()
                .map(|f| std::fs::read(dir.join(f)).unwrap())
                .collect();
            assert!(
                now == old,
                "after {delay_ms} ms: a finished-looking folder holds the old run"
            );
            continue;
        }
        // the next plain command never takes it for finished: it completes the forced run
        // or (the same settings) restores the run set aside; either way the old bytes
        let o = Gw::new(evolve_args(&dir, &cfg, 8)).output();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        assert!(
            err.contains("1 run(s) done") || err.contains("restoring it"),
            "{err}"
        );
        assert!(!dir.join(".replaced").exists());
        let now: Vec<Vec<u8>> = RESULTS
            .iter()
            .map(|f| std::fs::read(dir.join(f)).unwrap())
            .collect();
        assert!(
            now == old,
            "after {delay_ms} ms: the rerun's files are the run's"
        );
    }
    let fresh = tmp.path().join("fresh");
    Gw::new(evolve_args(&fresh, &cfg, 8)).ok();
    same_results(&dir, &fresh);
}

#[test]
fn bad_inputs_exit_2_without_a_panic_or_a_file_left_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let p = |name: &str, text: &str| {
        let f = tmp.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.display().to_string()
    };
    let good = String::from_utf8(gw("random-genome --type 6R", &[]).output().stdout).unwrap();
    let genome: serde_json::Value = serde_json::from_str(&good).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut g = genome.clone();
        f(&mut g);
        g.to_string()
    };
    let tau = String::from_utf8(gw("random-genome --type 1R", &[]).output().stdout).unwrap();
    let mut tau_bad: serde_json::Value = serde_json::from_str(&tau).unwrap();
    tau_bad["nodes"][0]["tau"]["f"] = serde_json::json!(99999999999i64);
    let a_file = p("plain.txt", "x");
    let out = work.display().to_string();
    let run_out = work.join("run").display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            argv("inspect {}", &[&p("g1.json", "{not json")]),
            "not valid JSON",
        ),
        (
            argv(
                "inspect {}",
                &[&p("g2.json", &edit(&|g| g["type"] = "99X".into()))],
            ),
            "unknown network type",
        ),
        (
            argv(
                "inspect {}",
                &[&p(
                    "g3.json",
                    &edit(&|g| g["nodes"][3]["bias"] = 7.5.into()),
                )],
            ),
            "node 4, gene `bias`",
        ),
        (
            argv(
                "inspect {}",
                &[&p(
                    "g4.json",
                    &edit(&|g| {
                        g["nodes"].as_array_mut().unwrap().pop();
                    }),
                )],
            ),
            "has 16 nodes",
        ),
        (
            argv(
                "inspect {}",
                &[&p("g5.json", &edit(&|g| g["nodes"][2]["node"] = 9.into()))],
            ),
            "numbered 9",
        ),
        (
            argv(
                "inspect {}",
                &[&p(
                    "g6.json",
                    &edit(&|g| g["nodes"][0]["colour"] = 1.into()),
                )],
            ),
            "unknown gene",
        ),
        (
            argv("inspect {}", &[&p("g7.json", &tau_bad.to_string())]),
            "f = 99999999999",
        ),
        (
            argv("inspect {}", &[&tmp.path().join("absent.json")]),
            "cannot read",
        ),
        (
            argv("evolve --type 17Q --out {}", &[&run_out]),
            "unknown network type",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c1.toml", "trial_steps = -3\n")],
            ),
            "trial_steps",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c2.toml", "[model]\nthigh_mass = -1.0\n")],
            ),
            "thigh_mass",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c3.toml", "[model]\ntrunk_mass = 1e300\n")],
            ),
            "outside its range",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c4.toml", "colour = 3\n")],
            ),
            "unknown key",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c5.toml", "pnn_signs = \"maybe\"\n")],
            ),
            "pnn_signs",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c6.toml", "[model]\npreset = \"feeble\"\n")],
            ),
            "preset",
        ),
        (
            argv(
                "evolve --type 1R --out {} --config {}",
                &[&run_out, &p("c7.toml", "generations = [\n")],
            ),
            "not valid TOML",
        ),
        (
            argv("evolve --type 1R --out {} --lane-width 5", &[&run_out]),
            "lane width",
        ),
        (argv("evolve --type 1R --out {}", &[&a_file]), "plain.txt"),
        (argv("study --seeds 3-1 --out {}", &[&out]), "seed list"),
        (argv("study --shard 4/3 --out {}", &[&out]), "shard"),
        (
            argv("study --types 1R,zz --out {}", &[&out]),
            "unknown network type",
        ),
        (
            argv(
                "simulate {}",
                &[&p("s1.toml", "[initial]\nq = [1.0, 2.0]\n")],
            ),
            "initial.q",
        ),
        (
            argv(
                "simulate {}",
                &[&p("s2.toml", "[model]\nshank_mass = nan\n")],
            ),
            "shank_mass",
        ),
        (
            argv("simulate {}", &[&p("s3.toml", "speed = 1\n")]),
            "unknown key",
        ),
        (
            argv(
                "simulate {}",
                &[&p(
                    "s4.toml",
                    "[initial]\nqdot = [1e300, 0, 0, 0, 0, 0, 0]\n",
                )],
            ),
            "max_speed",
        ),
        (
            argv(
                "simulate {}",
                &[&p("s5.toml", "[[schedule]]\nt = 0\nrest = [99, 0, 0, 0]\n")],
            ),
            "rest angles",
        ),
        (
            argv(
                "simulate {} --out {}",
                &[&p("s6.toml", "duration_s = 0.1\n"), &work],
            ),
            "is a folder",
        ),
        (
            argv(
                "replay {} --frames 0.5,100 --out {}",
                &[&p("g8.json", &good), &work.join("rp")],
            ),
            "--frames",
        ),
        (
            argv(
                "replay {} --weights-key 1-2 --out {}",
                &[&p("g9.json", &good), &work.join("rp")],
            ),
            "weights-key",
        ),
        (
            argv("report {}", &[&tmp.path().join("nothing")]),
            "no such results folder",
        ),
        (
            argv(
                "sweep {} --out {}",
                &[
                    &p("w1.toml", "[[variant]]\nname = \"a/b\"\n"),
                    &work.join("sw"),
                ],
            ),
            "name",
        ),
        (
            argv(
                "sweep {} --out {}",
                &[&p("w2.toml", "types = \"all\"\n"), &work.join("sw")],
            ),
            "no variants",
        ),
        (argv("model --preset feeble", &[]), "unknown preset"),
    ];
    assert!(cases.len() >= 25);
    for (args, needle) in &cases {
        let err = Gw::new(args).exits(2);
        assert!(
            err.contains(needle),
            "{args:?}: message `{err}` should mention `{needle}`"
        );
        assert!(!err.contains("panicked"), "{args:?}");
        let mut left: Vec<PathBuf> = temporaries(tmp.path());
        left.extend(
            std::fs::read_dir(&work)
                .unwrap()
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.file_name().unwrap() != ".lock"),
        );
        assert!(left.is_empty(), "{args:?} left {left:?}");
        assert!(!Path::new("/.s6.tmp").exists());
    }
}

/// A sweep refused because another process holds one of its runs leaves the folder's
/// sweep.toml as it was (it used to be replaced before the refusal).
#[test]
fn a_refused_sweep_leaves_the_sweep_file_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let one = "types = \"1R\"\nseeds = \"0\"\n[base]\ngenerations = 1\ntrial_steps = 40\n[[variant]]\nname = \"a\"\n";
    let two = format!("{one}[[variant]]\nname = \"b\"\n[variant.model]\nhip_torque_limit = 50\n");
    let (f1, f2) = (tmp.path().join("one.toml"), tmp.path().join("two.toml"));
    std::fs::write(&f1, one).unwrap();
    std::fs::write(&f2, two).unwrap();
    let out = tmp.path().join("sw");
    gw("sweep {} --out {}", &[&f1, &out]).ok();
    let before = std::fs::read(out.join("sweep.toml")).unwrap();
    // another writer holds variant a's run
    let _held =
        gaswalk::files::FolderLock::take(&out.join("a").join("1R").join("seed0"), false, "a test")
            .unwrap();
    gw("sweep {} --out {}", &[&f2, &out]).exits(2);
    assert_eq!(
        std::fs::read(out.join("sweep.toml")).unwrap(),
        before,
        "sweep.toml unchanged"
    );
}

/// A 3R result record whose `weights_key` was removed is refused by `replay` (it used to
/// replay silently with key 0:0 and report another fitness); `--weights-key` is accepted.
#[test]
fn a_pnn_record_without_its_weights_key_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let peak = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/runs/calibration/t80-c20/3R/seed0/peak.json"
    );
    let mut j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(peak).unwrap()).unwrap();
    j.as_object_mut().unwrap().remove("weights_key");
    let f = tmp.path().join("peak.json");
    std::fs::write(&f, j.to_string()).unwrap();
    let out = tmp.path().join("r");
    let err = gw("replay {} --out {}", &[&f, &out]).exits(2);
    assert!(
        err.contains("weights_key") && err.contains("--weights-key"),
        "{err}"
    );
    assert!(!out.exists());
    gw("replay {} --weights-key 0:5 --out {}", &[&f, &out]).ok();
}

/// An output path under a regular file is a bad path (exit 2, said so), for `draw` and
/// `report --out` as for the other commands (it was exit 1, "File exists").
#[test]
fn an_output_under_a_regular_file_exits_2() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let peak = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/results/runs/6R/seed0/peak.json"
    );
    let results = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/results/runs");
    let under = file.join("out");
    for args in [
        argv("draw {} --out {}", &[&peak, &under]),
        argv("report {} --no-figures --out {}", &[&results, &under]),
    ] {
        let err = Gw::new(&args).exits(2);
        assert!(err.contains("cannot write there"), "{err}");
    }
}

/// A negative value names its option (it was "unexpected argument '-1'").
#[test]
fn a_negative_option_value_names_the_option() {
    for (args, option) in [
        (argv("evolve --type 1R --seed -1", &[]), "--seed"),
        (argv("study --generations -5", &[]), "--generations"),
        (argv("study --lane-width -8", &[]), "--lane-width"),
    ] {
        let err = Gw::new(&args).exits(2);
        assert!(err.contains(option), "{args:?}: {err}");
    }
}

/// An empty final_best.json is not a finished result: a rerun notices it and rewrites the
/// run's files from its checkpoint, identical to what they were.
#[test]
fn an_empty_final_best_is_rewritten_by_the_rerun() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let dir = tmp.path().join("r");
    Gw::new(evolve_args(&dir, &cfg, 3)).ok();
    let before = std::fs::read(dir.join("final_best.json")).unwrap();
    std::fs::write(dir.join("final_best.json"), b"").unwrap();
    let said = Gw::new(evolve_args(&dir, &cfg, 3)).ok();
    assert!(said.contains("not a finished result"));
    assert_eq!(std::fs::read(dir.join("final_best.json")).unwrap(), before);
}

#[test]
fn a_simulation_too_large_for_memory_is_refused_before_it_runs() {
    // inside each key's own limits, together 100000 lanes x 144001 samples
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("big.toml");
    std::fs::write(&sc, "duration_s = 3600.0\nlanes = 100000\n").unwrap();
    let out = dir.path().join("big.csv");
    let started = Instant::now();
    let err = gw("simulate {} --out {}", &[&sc, &out]).exits(2);
    assert!(
        err.contains("trajectory rows") && err.contains("fewer lanes"),
        "{err}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "refused before running"
    );
    assert!(!out.exists());
    // the same with a size that fits runs
    std::fs::write(&sc, "duration_s = 1.0\nlanes = 3\n").unwrap();
    gw("simulate {} --out {}", &[&sc, &out]).ok();
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count(),
        1 + 3 * 41
    );
}

#[test]
fn a_killed_writers_temporary_is_removed_by_the_next_write_of_that_file() {
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("s.toml");
    std::fs::write(&sc, "duration_s = 0.5\n").unwrap();
    let out = dir.path().join("s.csv");
    // a temporary of a process that cannot exist (above Linux's pid limit), one of a live
    // process (pid 1), and one of another file
    let dead = dir.path().join(".s.csv.tmp4999999");
    let live = dir.path().join(".s.csv.tmp1");
    let other = dir.path().join(".t.csv.tmp4999999");
    for p in [&dead, &live, &other] {
        std::fs::write(p, "partial").unwrap();
    }
    gw("simulate {} --out {}", &[&sc, &out]).ok();
    assert!(out.exists());
    assert!(!dead.exists(), "a dead writer's temporary is removed");
    assert!(live.exists(), "a live writer's temporary is kept");
    assert!(other.exists(), "another file's temporary is kept");
}

#[test]
fn drawing_into_a_folder_that_takes_no_file_exits_2_with_one_line() {
    // /sys takes no new file even for root (a permission test would not bind as root)
    if !Path::new("/sys/kernel").is_dir() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("g.json");
    let o = gw("random-genome --type 6R", &[]).output();
    std::fs::write(&g, &o.stdout).unwrap();
    let err = gw("draw {} --out /sys/gaswalk-network", &[&g]).exits(2);
    assert!(err.contains("/sys: cannot write there"), "{err}");
    assert!(
        !err.contains("Os {") && !err.contains("Error("),
        "no debug dump: {err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

#[test]
fn a_report_reads_a_read_only_results_folder_into_a_writable_out() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "trial_steps = 40\n").unwrap();
    let study = dir.path().join("study");
    let o = gw(
        "study --types 1R --seeds 0 --generations 2 --config {} --out {}",
        &[&cfg, &study],
    )
    .output();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // a read-only copy: a tmpfs remounted read-only (root ignores file modes, not mounts)
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mount = |args: &[&str]| {
        Command::new("mount")
            .args(args)
            .status()
            .is_ok_and(|s| s.success())
    };
    if !mount(&[
        "-t",
        "tmpfs",
        "-o",
        "size=20m",
        "tmpfs",
        ro.to_str().unwrap(),
    ]) {
        eprintln!("skipped: this machine does not let the test mount a tmpfs");
        return;
    }
    let copied = Command::new("cp")
        .args([
            "-r",
            &format!("{}/.", study.display()),
            ro.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(copied.success());
    std::fs::remove_file(ro.join(".lock")).ok();
    let remounted = mount(&["-o", "remount,ro", ro.to_str().unwrap()]);
    let out = dir.path().join("report");
    let o = gw("report {} --out {} --no-figures", &[&ro, &out]).output();
    let _ = Command::new("umount").arg(&ro).status();
    assert!(remounted, "remount read-only");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("report.md").is_file());
}

#[test]
fn a_refused_study_leaves_no_folder_it_made() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = fast_config(dir.path());
    let out = dir.path().join("out");
    // run 3 of the plan has a damaged checkpoint: the study is refused there, after it has
    // locked (and so made) the folders of runs 1 and 2
    std::fs::create_dir_all(out.join("1R/seed2")).unwrap();
    std::fs::write(out.join("1R/seed2/checkpoint.json"), "garbage").unwrap();
    gw(
        "study --types 1R,2R --seeds 0-2 --generations 2 --config {} --out {}",
        &[&cfg, &out],
    )
    .exits(2);
    assert!(!out.join("1R/seed0").exists() && !out.join("1R/seed1").exists());
    assert!(!out.join("2R").exists());
    assert_eq!(
        std::fs::read_to_string(out.join("1R/seed2/checkpoint.json")).unwrap(),
        "garbage",
        "the folder it did not make is untouched"
    );
    // the same through a sweep: its new variant folders go too
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        "types = \"1R\"\nseeds = \"0-2\"\n[base]\ngenerations = 2\ntrial_steps = 120\n[[variant]]\nname = \"a\"\n[[variant]]\nname = \"b\"\n",
    )
    .unwrap();
    let sw = dir.path().join("sw");
    std::fs::create_dir_all(sw.join("b/1R/seed1")).unwrap();
    std::fs::write(sw.join("b/1R/seed1/checkpoint.json"), "garbage").unwrap();
    gw("sweep {} --out {}", &[&sweep, &sw]).exits(2);
    assert!(
        !sw.join("a").exists(),
        "variant a's folder was made by the refused sweep"
    );
    assert!(!sw.join("b/1R/seed0").exists());
    assert!(sw.join("b/1R/seed1/checkpoint.json").exists());
}

/// An interrupted `--force` with other settings: the original command gets its finished
/// run back, byte for byte; a second interrupted force does not mix its files with the
/// first's; the forced command resumes the forced run from its checkpoint; other settings
/// are refused.
#[test]
fn an_interrupted_force_leaves_the_old_run_restorable() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let other = tmp.path().join("other.toml");
    std::fs::write(&other, "trial_steps = 100\n").unwrap();
    let dir = tmp.path().join("r");
    let original = evolve_args(&dir, &cfg, 6);
    Gw::new(&original).ok();
    let read_results = || result_bytes(&dir);
    let old = read_results();
    let mut forced = evolve_args(&dir, other.to_str().unwrap(), 400);
    forced.push("--force".into());
    // a force killed once it has set the old run aside and started its own
    let kill_started = |args: &[String]| {
        let mut child = Gw::new(args).spawn_quiet();
        let started = Instant::now();
        while !(dir.join(".replaced/SET_ASIDE_DONE").exists() && dir.join("run.json").exists())
            && started.elapsed() < Duration::from_secs(60)
        {
            std::thread::sleep(Duration::from_millis(1));
        }
        std::thread::sleep(Duration::from_millis(50));
        child.kill().ok();
        assert!(
            !child.wait().unwrap().success(),
            "killed before it finished"
        );
    };
    kill_started(&forced);
    assert!(dir.join(".replaced/final_best.json").exists());
    assert!(
        !dir.join("final_best.json").exists(),
        "never taken for finished"
    );
    kill_started(&forced);
    // a third setting without --force: refused, naming where the old run is
    let third = tmp.path().join("third.toml");
    std::fs::write(&third, "trial_steps = 90\n").unwrap();
    let err = Gw::new(evolve_args(&dir, third.to_str().unwrap(), 6)).exits(2);
    assert!(
        err.contains(".replaced") && err.contains("--force"),
        "{err}"
    );
    // the original command restores the finished run
    let o = Gw::new(&original).output();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("restoring it"), "{err}");
    assert!(
        read_results() == old,
        "the restored run is the original, byte for byte"
    );
    assert!(!dir.join(".replaced").exists());
    // a force killed after its checkpoint of generation 3 (the checkpoint of the same
    // settings' 3-generation run, put in place): the forced command without --force
    // resumes it, and the result is the forced settings' own run
    let part = tmp.path().join("part");
    assert!(Gw::new(evolve_args(&part, other.to_str().unwrap(), 3))
        .output()
        .status
        .success());
    kill_started(&forced);
    std::fs::copy(part.join("checkpoint.json"), dir.join("checkpoint.json")).unwrap();
    let mut resumed = evolve_args(&dir, other.to_str().unwrap(), 12);
    Gw::new(&resumed).ok();
    assert!(!dir.join(".replaced").exists());
    let fresh = tmp.path().join("fresh");
    resumed = evolve_args(&fresh, other.to_str().unwrap(), 12);
    Gw::new(&resumed).ok();
    same_results(&dir, &fresh);
}

#[test]
fn a_report_with_a_missing_compare_folder_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = fast_config(dir.path());
    let study = dir.path().join("study");
    let o = gw(
        "study --types 1R --seeds 0 --generations 2 --config {} --out {}",
        &[&cfg, &study],
    )
    .output();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.path().join("report");
    let missing = dir.path().join("missing");
    let o = gw(
        "report {} --out {} --no-figures --compare {}",
        &[&study, &out, &missing],
    )
    .output();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("missing"), "{err}");
    assert!(!out.exists(), "no report file written before the refusal");
}

/// Two sweep files that differ only in trial_steps, started at once on one folder as
/// shards (so that neither meets the other's runs): one claims the folder, the other is
/// refused and leaves no run of its own; the winner's file then completes the folder.
#[test]
fn two_sweeps_racing_on_one_folder_leave_it_to_the_winner() {
    let dir = tempfile::tempdir().unwrap();
    let sweep_text = |steps: u32| {
        format!("types = \"1R\"\nseeds = \"0-3\"\n[base]\ngenerations = 1\ntrial_steps = {steps}\n[[variant]]\nname = \"v\"\n")
    };
    let (a, b) = (dir.path().join("a.toml"), dir.path().join("b.toml"));
    std::fs::write(&a, sweep_text(40)).unwrap();
    std::fs::write(&b, sweep_text(60)).unwrap();
    for race in 0..6 {
        let out = dir.path().join(format!("race{race}"));
        let spawn = |file: &Path, shard: &str| {
            gw("sweep {} --out {} --shard {}", &[&file, &out, &shard]).spawn()
        };
        let (pa, pb) = (spawn(&a, "1/2"), spawn(&b, "2/2"));
        let (oa, ob) = (
            pa.wait_with_output().unwrap(),
            pb.wait_with_output().unwrap(),
        );
        let (ca, cb) = (oa.status.code(), ob.status.code());
        assert!(
            (ca == Some(0) && cb == Some(2)) || (ca == Some(2) && cb == Some(0)),
            "race {race}: exactly one wins ({ca:?}, {cb:?}): {} {}",
            String::from_utf8_lossy(&oa.stderr),
            String::from_utf8_lossy(&ob.stderr)
        );
        let (winner, steps, other_shard) = if ca == Some(0) {
            (&a, 40, "2/2")
        } else {
            (&b, 60, "1/2")
        };
        assert_eq!(
            std::fs::read_to_string(out.join("sweep.toml")).unwrap(),
            std::fs::read_to_string(winner).unwrap(),
            "race {race}: sweep.toml is the winner's"
        );
        // every run folder there is the winner's
        for e in std::fs::read_dir(out.join("v/1R")).unwrap().flatten() {
            let run = std::fs::read_to_string(e.path().join("run.json"))
                .unwrap_or_else(|_| panic!("race {race}: {} holds no run", e.path().display()));
            assert!(
                run.contains(&format!("\"trial_steps\": {steps}")),
                "race {race}: {run}"
            );
        }
        // and the winner's file completes the folder
        let o = gw(
            "sweep {} --out {} --shard {}",
            &[&winner, &out, &other_shard],
        )
        .output();
        assert!(
            o.status.success(),
            "race {race}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(std::fs::read_dir(out.join("v/1R")).unwrap().count(), 4);
    }
}

#[test]
fn a_figure_that_hits_a_file_size_limit_leaves_nothing_and_says_so_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("g.json");
    std::fs::write(&g, gw("random-genome --type 6R", &[]).output().stdout).unwrap();
    let out = dir.path().join("fig");
    std::fs::create_dir(&out).unwrap();
    // what a killed draw left: removed by the next draw of that figure
    let stale = out.join(".net.png.tmp4999999.png");
    std::fs::write(&stale, "partial").unwrap();
    // 20 kB for any file; SIGXFSZ ignored, so the write fails with EFBIG instead
    let script = format!(
        "trap '' XFSZ; ulimit -f 20; exec \"$GASWALK\" draw {} --out {}",
        g.display(),
        out.join("net").display()
    );
    let o = common::shell(&script).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("could not write the figure (File too large"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "no figure, no temporary: {left:?}");
}

#[test]
fn a_refused_report_leaves_no_lock_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("not-results");
    std::fs::create_dir(&empty).unwrap();
    std::fs::write(empty.join("notes.txt"), "mine").unwrap();
    let out = dir.path().join("rep");
    gw("report {} --out {} --no-figures", &[&empty, &out]).exits(2);
    let left: Vec<_> = std::fs::read_dir(&empty)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("notes.txt")],
        "the folder as it was"
    );
}

/// A `.replaced/` that no force of gaswalk wrote (a person's backup, notes) is neither
/// restored over the run nor deleted, with or without --force (exit 2, nothing changed);
/// a person's file put into a real journal outlives the journal, named in a warning.
#[test]
fn a_replaced_folder_without_a_journal_is_refused_and_a_persons_file_in_one_is_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, args) = finished_run(tmp.path());
    let results = || result_bytes(&dir);
    let before = results();
    let aside = dir.join(".replaced");
    std::fs::create_dir(&aside).unwrap();
    std::fs::write(aside.join("notes.txt"), "mine\n").unwrap();
    std::fs::write(aside.join("peak.json"), "an older peak, kept by hand\n").unwrap();
    for force in [false, true] {
        let mut a = args.clone();
        if force {
            a.push("--force".into());
        }
        let err = Gw::new(&a).exits(2);
        assert!(
            err.contains(".replaced") && err.contains("not a journal"),
            "{err}"
        );
        assert!(results() == before, "the run is unchanged (force {force})");
        assert_eq!(
            std::fs::read_to_string(aside.join("notes.txt")).unwrap(),
            "mine\n"
        );
        assert!(aside.join("peak.json").is_file());
    }
    // a real journal: a force killed before its second rename (the intent written), with a
    // person's file put into it; the forced command finishes, the journal goes, the file stays
    std::fs::remove_dir_all(&aside).unwrap();
    let mut forced = args.clone();
    forced.push("--force".into());
    let o = Gw::new(&forced)
        .env("GASWALK_ABORT_AT_RENAME", "2")
        .output();
    assert!(!o.status.success());
    assert!(
        aside.join("FORCE_TO.json").is_file(),
        "the intent is written first"
    );
    std::fs::write(aside.join("notes.txt"), "mine\n").unwrap();
    let o = Gw::new(&forced).output();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains(".replaced kept"), "{err}");
    assert!(results() == before, "the same settings give the same run");
    let left: Vec<_> = std::fs::read_dir(&aside)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["notes.txt"], "only the person's file is left");
}

/// A study extension that meets a run folder it cannot write changes no run: every folder
/// is probed before any is changed (issue 39). The tests run as root, which permissions do
/// not stop, so the folder is made immutable (`chattr +i`, which stops root too); where the
/// file system refuses chattr the probe cannot be exercised and the test says so.
#[test]
fn an_extension_meeting_an_unwritable_run_folder_changes_no_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fast_config(tmp.path());
    let out = tmp.path().join("s");
    let study = |g: &str| {
        gw(
            "study --types 1R --seeds 0-1 --generations {} --config {} --out {}",
            &[&g, &cfg, &out],
        )
    };
    study("1").ok();
    let seed0: Vec<Vec<u8>> = RESULTS
        .iter()
        .map(|f| std::fs::read(out.join("1R/seed0").join(f)).unwrap())
        .collect();
    let locked = out.join("1R/seed1");
    let chattr = |flag: &str| {
        Command::new("chattr")
            .arg(flag)
            .arg(&locked)
            .status()
            .is_ok_and(|s| s.success())
    };
    if !chattr("+i") {
        eprintln!("chattr +i is refused here: the writability probe is not exercised");
        return;
    }
    let o = study("2").output();
    chattr("-i");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("1R/seed1: cannot write there") && err.contains("nothing was changed"),
        "{err}"
    );
    for (f, before) in RESULTS.iter().zip(&seed0) {
        let now = std::fs::read(out.join("1R/seed0").join(f)).unwrap();
        assert!(now == *before, "seed0's {f} is unchanged");
    }
    // made writable again, the same command extends both
    study("2").ok();
}

/// A force journal whose intent this build cannot read (FORCE_TO.json of a newer record
/// format, or edited) is neither restored, finished nor replaced: every command refuses it,
/// naming the file, and changes nothing; with the intent as the force wrote it, the forced
/// command finishes the force.
#[test]
fn a_force_journal_whose_intent_this_build_cannot_read_is_refused_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, args) = finished_run(tmp.path());
    let before = result_bytes(&dir);
    let mut forced = args.clone();
    forced.push("--force".into());
    let o = Gw::new(&forced)
        .env("GASWALK_ABORT_AT_RENAME", "2")
        .output();
    assert!(!o.status.success());
    let intent = dir.join(".replaced").join("FORCE_TO.json");
    let written = std::fs::read_to_string(&intent).unwrap();
    // every file but the folder's lock (which holds the last command's process id)
    let every_file = || {
        common::files_under(&dir)
            .into_iter()
            .filter(|p| !p.ends_with(".lock"))
            .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
            .collect::<Vec<_>>()
    };
    for unreadable in [
        // a newer record format
        written.replacen('{', "{\"format\": 99,", 1),
        "{\"type\": \"1R\"}".to_string(),
        "not json".to_string(),
    ] {
        std::fs::write(&intent, &unreadable).unwrap();
        let seen = every_file();
        for a in [&args, &forced] {
            let err = Gw::new(a).exits(2);
            assert!(
                err.contains("FORCE_TO.json") && err.contains("cannot read"),
                "{unreadable}: {err}"
            );
            assert!(every_file() == seen, "{unreadable}: nothing changed");
        }
    }
    std::fs::write(&intent, &written).unwrap();
    Gw::new(&forced).ok();
    assert!(
        result_bytes(&dir) == before,
        "the same settings give the same run"
    );
}
