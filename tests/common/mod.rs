//! Helpers shared by the tests that run the binary: one way to run it ([`command`]: Slurm
//! variables cleared, two threads) and to hold it to its exit code.

// each test binary uses its own subset
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The Slurm array variables gaswalk reads (src/environment.rs): cleared for every command
/// a test runs, so that `cargo test` inside a Slurm array job is not silently sharded.
pub const SLURM_VARIABLES: [&str; 3] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MIN",
];

/// The one way the tests run the binary: `gaswalk`, with the Slurm array variables cleared
/// and two worker threads (the machine's cores; results never depend on it).
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gaswalk"));
    for v in SLURM_VARIABLES {
        c.env_remove(v);
    }
    c.env("RAYON_NUM_THREADS", "2");
    c
}

/// A shell to run the binary in (for `ulimit` and signals), with the same environment as
/// [`command`]; the script names the binary as `"$GASWALK"`.
pub fn shell(script: &str) -> Command {
    let mut c = Command::new("bash");
    for v in SLURM_VARIABLES {
        c.env_remove(v);
    }
    c.env("RAYON_NUM_THREADS", "2")
        .env("GASWALK", env!("CARGO_BIN_EXE_gaswalk"))
        .args(["-c", script]);
    c
}

/// `gaswalk ARGS` run in `dir` ([`command`]).
pub fn gaswalk_in(dir: &Path, args: &[&str]) -> Output {
    command()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("gaswalk runs")
}

/// Assert success; the command's stdout and stderr.
pub fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr)
}

/// Assert a refusal: exit 2 and one error line; the message.
pub fn refused(o: &Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(
        e.trim().lines().filter(|l| l.contains("error")).count(),
        1,
        "one line: {e}"
    );
    e
}

/// Files a command left under `dir` that are temporary (`.tmp` in their name).
pub fn temporaries(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains(".tmp"))
        .collect()
}

/// Every file (and symlink, not followed) under `dir`, sorted.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            match std::fs::symlink_metadata(&p) {
                Ok(m) if m.is_dir() => stack.push(p),
                Ok(_) => out.push(p),
                Err(_) => {}
            }
        }
    }
    out.sort();
    out
}
