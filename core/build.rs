//! Build identity for the records (docs/model.md section 12, "Provenance"): the source commit
//! this crate was built from, so that every run.json and champion record names the code that
//! made it. Outside a git checkout (a crates.io package) the commit is "unknown".
//!
//! The code watched is the code that computes a result from the settings run.json holds:
//! this crate and the kernels (and the manifests). The `gaswalk` crate above it (report,
//! archives, commands, CLI) only reads and writes results, so an edit there does not
//! rebuild this crate or mark its records "-modified".

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The code that computes results, from this crate's folder (core/) in the workspace's
/// checkout: its edits make a build "-modified".
const CODE: [&str; 6] = [
    "src",
    "Cargo.toml",
    "../kernels/src",
    "../kernels/Cargo.toml",
    "../Cargo.toml",
    "../Cargo.lock",
];

fn main() {
    // rerun when the checked-out commit, the index or the code change
    for p in ["../.git/HEAD", "../.git/index"].iter().chain(&CODE) {
        println!("cargo:rerun-if-changed={p}");
    }
    if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
        println!("cargo:rerun-if-changed=../.git/{head}");
    }
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    // uncommitted changes to the code (not to docs or results) make the build "-modified"
    let status = ["status", "--porcelain", "--untracked-files=no", "--"];
    let modified = git(&[&status[..], &CODE[..]].concat()).is_some_and(|s| !s.is_empty());
    let id = if modified && commit != "unknown" {
        format!("{commit}-modified")
    } else {
        commit
    };
    println!("cargo:rustc-env=GASWALK_COMMIT={id}");
}
