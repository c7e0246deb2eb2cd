//! Where a run archive's files are (docs/model.md section 12, "Run archives"): which files
//! of a folder of runs an archive holds, and the manifest to unpack when a file or a folder
//! is missing because its archive is not unpacked. The manifest's format and digests are the
//! archive's own (`gaswalk::archive::manifest`, above this crate: it needs SHA-256).

use std::path::Path;

/// The files of a run folder (`<...>/seed<k>/`) that an archive holds: its results.
pub const RUN_FILES: [&str; 4] = [
    "run.json",
    "peak.json",
    "final_best.json",
    "generations.csv",
];
/// A sweep's copy of its sweep file, at the top of its folder (`gaswalk sweep` writes it,
/// `gaswalk report` reads it): archived beside the runs, so that an unpacked archive is a
/// sweep folder a report can read.
pub const SWEEP_FILE: &str = "sweep.toml";

/// The manifest of an archive that holds `path` or a folder on its way: the first folder,
/// `path` itself included, with a `<folder>.manifest` beside it (as docs/calibration/runs
/// and docs/calibration/runs.manifest).
fn manifest_on_the_way(path: &Path) -> Option<std::path::PathBuf> {
    path.ancestors().find_map(|folder| {
        let mut manifest = folder.file_name()?.to_owned();
        manifest.push(".manifest");
        let m = folder.with_file_name(manifest);
        m.is_file().then_some(m)
    })
}

/// The manifest to unpack when `path` is missing because its archive is not unpacked.
pub(crate) fn archived_in(path: &Path) -> Option<std::path::PathBuf> {
    match path.exists() {
        true => None,
        false => manifest_on_the_way(path),
    }
}

/// The manifest to unpack when a results folder holds no run (missing, or only the sweep
/// file that stays in the tree) and an archive of it lies on its way.
pub fn unpacked_runs_missing(folder: &Path) -> Option<std::path::PathBuf> {
    fn has_run(dir: &Path, depth: usize) -> bool {
        dir.join("run.json").is_file()
            || (depth > 0
                && std::fs::read_dir(dir).is_ok_and(|entries| {
                    entries
                        .flatten()
                        .any(|e| e.path().is_dir() && has_run(&e.path(), depth - 1))
                }))
    }
    match has_run(folder, 3) {
        true => None,
        false => manifest_on_the_way(folder),
    }
}

/// Is `path` a file an archive holds: a run file, or a sweep folder's [`SWEEP_FILE`]?
pub fn is_archived_file(path: &str) -> bool {
    path == SWEEP_FILE || is_run_file(path)
}

/// Is `path` (relative, `/`-separated) a run file: one of [`RUN_FILES`] in a `seed<k>` folder?
pub fn is_run_file(path: &str) -> bool {
    let mut parts = path.rsplit('/');
    let (Some(name), Some(seed)) = (parts.next(), parts.next()) else {
        return false;
    };
    RUN_FILES.contains(&name)
        && seed
            .strip_prefix("seed")
            .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
}
