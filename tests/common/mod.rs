//! Helpers shared by the folder tests (tests/folders.rs, tests/misuse.rs).

use std::path::{Path, PathBuf};

/// Files a command left under `dir` that are temporary (`.tmp` in their name).
pub fn temporaries(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap().to_string_lossy().contains(".tmp") {
                out.push(p);
            }
        }
    }
    out
}
