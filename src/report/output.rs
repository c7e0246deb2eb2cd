//! What a report (or a replay, or a drawing) makes, held in memory until one writer puts it
//! in its folder: rendering never touches the disk, so a report that fails while it is being
//! made writes nothing, and the writer knows every file it made (an earlier report's files
//! that this one does not make are recognised by name and removed, see `report::write`).

use crate::error::{Error, Result};
use crate::files::{write_atomic, CsvFile};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Files by their path below the output folder, in the order they were made.
#[derive(Default)]
pub struct Output {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Output {
    pub fn new() -> Output {
        Output::default()
    }

    /// A file at `name` (below the folder the writer is given); made twice, the later wins.
    pub fn add(&mut self, name: impl Into<PathBuf>, bytes: Vec<u8>) {
        let name = name.into();
        self.files.retain(|(n, _)| *n != name);
        self.files.push((name, bytes));
    }

    pub fn csv(&mut self, name: impl Into<PathBuf>, table: CsvFile) {
        self.add(name, table.into_bytes());
    }

    /// Another part's files after this one's (figures drawn on other threads).
    pub fn extend(&mut self, other: Output) {
        for (n, b) in other.files {
            self.add(n, b);
        }
    }

    /// Has a file at `name`.
    pub fn has(&self, name: &Path) -> bool {
        self.files.iter().any(|(n, _)| n == name)
    }

    /// The bytes made for `name`, if any.
    pub fn bytes(&self, name: &Path) -> Option<&[u8]> {
        self.files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| b.as_slice())
    }

    /// Write every file into `dir`, each atomically (a temporary beside it, fsynced and
    /// renamed); the first failure in the order the files were made is the one reported.
    pub fn write_into(&self, dir: &Path) -> Result<()> {
        self.files
            .par_iter()
            .map(|(name, bytes)| {
                let path = dir.join(name);
                write_atomic(&path, bytes).map_err(|e| named(&path, e))
            })
            .collect::<Vec<Result<()>>>()
            .into_iter()
            .collect()
    }
}

/// A failed write of a figure says so in its own words, with the system's reason.
fn named(path: &Path, e: Error) -> Error {
    let figure = matches!(
        path.extension().and_then(|x| x.to_str()),
        Some("png" | "svg")
    );
    match e {
        Error::Run(m) if figure => {
            let reason = m.rsplit_once(": ").map_or(m.as_str(), |(_, r)| r);
            Error::Run(format!(
                "{}: could not write the figure ({reason})",
                path.display()
            ))
        }
        other => other,
    }
}
