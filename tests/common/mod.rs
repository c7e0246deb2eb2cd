//! Helpers shared by the tests that run the binary: one way to run it ([`command`]: Slurm
//! variables cleared, two threads) and to hold it to its exit code.

// tests/extension.rs uses a subset
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The Slurm array variables gaswalk reads (core/src/environment.rs): cleared for every command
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
    ok_named(o, "")
}

/// [`ok`], naming the command line (`what`, may be empty) when it fails.
fn ok_named(o: &Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what}exit {:?}: {}",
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

/// A path in the repository (`p` relative to its top folder).
pub fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Copy every file under `from` to the same relative path under `to`.
pub fn copy_tree(from: &Path, to: &Path) {
    for f in files_under(from) {
        let rel = f.strip_prefix(from).unwrap();
        std::fs::create_dir_all(to.join(rel).parent().unwrap()).unwrap();
        std::fs::copy(&f, to.join(rel)).unwrap();
    }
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

/// A command line from a template: its words split on spaces, each `{}` word replaced by
/// the next of `values` whole (so a path with spaces stays one argument).
pub fn argv(template: &str, values: &[&dyn AsRef<std::ffi::OsStr>]) -> Vec<String> {
    let mut values = values.iter();
    let line: Vec<String> = template
        .split_whitespace()
        .map(|w| match w {
            "{}" => values
                .next()
                .expect("a value for every {}")
                .as_ref()
                .to_str()
                .expect("test paths are UTF-8")
                .to_string(),
            w => w.to_string(),
        })
        .collect();
    assert!(
        values.next().is_none(),
        "a {{}} for every value: {template}"
    );
    line
}

/// A gaswalk command to run, as ripgrep's tests build theirs: [`command`]'s environment,
/// the arguments of [`argv`], and an exit code it is held to.
pub struct Gw {
    cmd: Command,
    line: Vec<String>,
}

/// `gaswalk` with the command line of `template` and `values` ([`argv`]).
pub fn gw(template: &str, values: &[&dyn AsRef<std::ffi::OsStr>]) -> Gw {
    Gw::new(argv(template, values))
}

impl Gw {
    /// `gaswalk ARGS`.
    pub fn new<S: AsRef<str>>(args: impl IntoIterator<Item = S>) -> Gw {
        let line: Vec<String> = args.into_iter().map(|a| a.as_ref().to_string()).collect();
        let mut cmd = command();
        cmd.args(&line);
        Gw { cmd, line }
    }
    pub fn env(mut self, key: &str, value: impl AsRef<std::ffi::OsStr>) -> Gw {
        self.cmd.env(key, value);
        self
    }
    pub fn current_dir(mut self, dir: &Path) -> Gw {
        self.cmd.current_dir(dir);
        self
    }
    /// Run it to the end.
    pub fn output(mut self) -> Output {
        self.cmd.output().expect("gaswalk runs")
    }
    /// Start it, its standard error discarded (a process to race or to kill).
    pub fn spawn_quiet(mut self) -> std::process::Child {
        self.cmd
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("gaswalk starts")
    }
    /// Start it, its output captured.
    pub fn spawn(mut self) -> std::process::Child {
        self.cmd
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("gaswalk starts")
    }
    /// Run it; it must succeed. Its stdout and stderr.
    pub fn ok(self) -> String {
        let line = format!("gaswalk {}: ", self.line.join(" "));
        ok_named(&self.output(), &line)
    }
    /// Run it; it must exit with `code`. Its stderr.
    pub fn exits(self, code: i32) -> String {
        let line = self.line.join(" ");
        let o = self.output();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(code), "gaswalk {line}: {err}");
        err
    }
    /// Run it; it must be refused as bad input (exit 2, one error line). Its message.
    pub fn refused(self) -> String {
        refused(&self.output())
    }
}
