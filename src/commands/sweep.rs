//! `sweep`: one study per variant of a sweep file, as one transaction: every folder locked
//! and checked, then the folder's copy of the sweep file claimed, then the runs.

use crate::error::Result;
use crate::files::{self, FolderLock};
use crate::settings;
use crate::study::{self, RunPlan, StudySummary, Verbosity};
use crate::sweep::{claim_folder, Sweep};
use std::path::{Path, PathBuf};

/// A sweep file parsed and its runs planned; nothing written yet.
pub struct SweepPlan {
    pub sweep: Sweep,
    /// The sweep file's text, copied into the folder as sweep.toml.
    text: String,
    pub out: PathBuf,
    pub shard: Option<(usize, usize)>,
    pub runs: Vec<RunPlan>,
    pub force: bool,
}

impl SweepPlan {
    /// `lane_width`: one lane width for every variant (results do not depend on it).
    pub fn new(
        file: &Path,
        out: &Path,
        shard: Option<(usize, usize)>,
        lane_width: Option<usize>,
        force: bool,
    ) -> Result<SweepPlan> {
        let text = files::read_to_string(file)?;
        let mut sweep = Sweep::parse(&text, &file.display().to_string())?;
        if let Some(w) = lane_width {
            let w = settings::check_lane_width(w)?;
            for v in &mut sweep.variants {
                v.settings.eval.lane_width = w;
            }
        }
        let runs = sweep.plans(out, shard);
        Ok(SweepPlan {
            sweep,
            text,
            out: out.to_path_buf(),
            shard,
            runs,
            force,
        })
    }

    /// What a sweep says once its folder is claimed: how many runs of how many variants where.
    pub fn opening_line(&self) -> String {
        format!(
            "sweep of {} variant(s): {} runs into {}{} (finished runs are kept; interrupted ones resume)",
            self.sweep.variants.len(),
            self.runs.len(),
            self.out.display(),
            self.shard.map_or(String::new(), |(k, n)| format!(", shard {k}/{n}"))
        )
    }

    /// Lock the sweep folder and every variant folder, check every run folder, claim the
    /// folder's sweep.toml (sweeps starting at once compare and write it one at a time: the
    /// second sees the first's file, and one that differs is refused), then run. A refusal
    /// before the runs leaves the folder as it was: the variant folders it made go again.
    pub fn run(&self, announce: impl FnOnce(&SweepPlan)) -> Result<StudySummary> {
        let out = &self.out;
        let mut _hold = vec![FolderLock::take(out, true, "a sweep")?];
        // variant folders this sweep makes, removed again if it is refused
        let mut made = Vec::new();
        for v in &self.sweep.variants {
            let folder = out.join(&v.name);
            let top = files::first_missing(&folder);
            _hold.push(FolderLock::take(&folder, true, "a sweep")?);
            if let Some(top) = top {
                made.push((top, folder));
            }
        }
        let undo_variants = || {
            for (top, folder) in made.iter().rev() {
                files::remove_made_folders(folder, top);
            }
        };
        let prepared = match study::prepare(&self.runs, self.force) {
            Ok(p) => p,
            Err(e) => {
                undo_variants();
                return Err(e);
            }
        };
        let claimed = FolderLock::wait_for_claim(out)
            .and_then(|_claim| claim_folder(out, &self.sweep, &self.text, self.force));
        if let Err(e) = claimed {
            prepared.abandon();
            undo_variants();
            return Err(e);
        }
        announce(self);
        prepared.run(Verbosity::Summary)
    }
}
