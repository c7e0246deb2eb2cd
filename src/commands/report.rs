//! `report`: a study folder's report, or a sweep folder's (every variant and sweep.md),
//! chosen by the sweep file a sweep leaves in its folder.

use crate::error::{Error, Result};
use crate::files::FolderLock;
use crate::records::archived::{unpacked_runs_missing, SWEEP_FILE};
use crate::report::{sweep::write_sweep_report, write_report};
use std::path::{Path, PathBuf};

/// Which report a folder gets.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportKind {
    /// A study folder, optionally compared with another.
    Study {
        compare: Option<PathBuf>,
        allow_mixed: bool,
    },
    /// A sweep folder (it holds sweep.toml).
    Sweep,
}

/// A report checked and ready to write.
#[derive(Clone, Debug)]
pub struct ReportPlan {
    pub results: PathBuf,
    pub out: PathBuf,
    pub figures: bool,
    pub kind: ReportKind,
}

impl ReportPlan {
    /// `out` defaults to `<results>/report` for a study, `<results>` for a sweep.
    pub fn new(
        results: &Path,
        out: Option<PathBuf>,
        figures: bool,
        compare: Option<PathBuf>,
        allow_mixed: bool,
    ) -> Result<ReportPlan> {
        if let Some(m) = unpacked_runs_missing(results) {
            return Err(Error::Input(format!(
                "{}: no such results folder; its runs are kept in an archive: `gaswalk archive unpack {}` writes them",
                results.display(),
                m.display()
            )));
        }
        if !results.is_dir() {
            return Err(Error::Input(format!(
                "{}: no such results folder (run `gaswalk study` or `gaswalk sweep` first)",
                results.display()
            )));
        }
        let (kind, default_out) = if results.join(SWEEP_FILE).is_file() {
            if compare.is_some() {
                return Err(Error::Input(
                    "--compare is for a study folder; a sweep report compares its variants itself"
                        .into(),
                ));
            }
            (ReportKind::Sweep, results.to_path_buf())
        } else {
            let kind = ReportKind::Study {
                compare,
                allow_mixed,
            };
            (kind, results.join("report"))
        };
        Ok(ReportPlan {
            results: results.to_path_buf(),
            out: out.unwrap_or(default_out),
            figures,
            kind,
        })
    }

    /// Write the report under the folder's lock (no study or sweep may be writing it);
    /// returns the path of report.md (or sweep.md).
    pub fn run(&self) -> Result<PathBuf> {
        let results = &self.results;
        let lock_was_there = results.join(".lock").exists();
        let _hold = FolderLock::take_for_reading(results, "a report")?;
        let written = match &self.kind {
            ReportKind::Sweep => write_sweep_report(results, &self.out, self.figures),
            ReportKind::Study {
                compare,
                allow_mixed,
            } => write_report(
                results,
                &self.out,
                self.figures,
                compare.as_deref(),
                *allow_mixed,
            ),
        };
        if written.is_err() && !lock_was_there {
            // a refused report leaves the folder as it found it: the lock file it made
            // goes again, while it is still held
            let _ = std::fs::remove_file(results.join(".lock"));
        }
        written
    }
}
