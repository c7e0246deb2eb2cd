//! `evolve`, `study` and `reproduce`: settings with the command line's overrides applied
//! (in this one place), a grid of runs, and the study that runs them.

use crate::error::{Error, Result};
use crate::files;
use crate::genome::types::NetType;
use crate::settings::{self, Batching, Grid, Settings};
use crate::study::{self, RunPlan, StudySummary, Verbosity};
use std::path::{Path, PathBuf};

/// Settings as a command gives them: a config file, then each override on top.
#[derive(Clone, Debug, Default)]
pub struct SettingsGiven {
    pub config: Option<PathBuf>,
    pub generations: Option<u64>,
    /// "exact" or "generation".
    pub batching: Option<String>,
    pub lane_width: Option<usize>,
}

impl SettingsGiven {
    /// The settings, every override checked.
    pub fn settings(&self) -> Result<Settings> {
        let mut s = match &self.config {
            Some(p) => Settings::from_toml(&files::read_to_string(p)?, &p.display().to_string())?,
            None => Settings::default(),
        };
        if let Some(g) = self.generations {
            s.generations = settings::check_generations(g)?;
        }
        if let Some(b) = &self.batching {
            s.batching = Batching::parse(b).ok_or_else(|| {
                Error::Input(format!("--batching must be exact or generation, got `{b}`"))
            })?;
        }
        if let Some(w) = self.lane_width {
            s.eval.lane_width = settings::check_lane_width(w)?;
        }
        Ok(s)
    }
}

/// A study: every run, its folder, and how it reports progress.
#[derive(Debug)]
pub struct StudyPlan {
    pub runs: Vec<RunPlan>,
    /// The results folder (one sub-folder per run), locked while the study runs.
    pub out: PathBuf,
    pub shard: Option<(usize, usize)>,
    pub force: bool,
    pub verbosity: Verbosity,
    /// Whether `out` is a study folder to lock as a whole (not for one run, whose folder
    /// is `out` itself and is locked as a run).
    pub study_folder: bool,
}

impl StudyPlan {
    /// Types x seeds (the shard's part of them) under `settings`, into `out/<type>/seed<k>`.
    pub fn new(
        grid: &Grid,
        shard: Option<(usize, usize)>,
        settings: &Settings,
        out: &Path,
        force: bool,
    ) -> StudyPlan {
        StudyPlan {
            runs: study::plans(grid, shard, settings, out),
            out: out.to_path_buf(),
            shard,
            force,
            verbosity: Verbosity::Summary,
            study_folder: true,
        }
    }

    /// One run (`evolve`), into `out` (default `runs/<type>/seed<seed>`, the layout
    /// `gaswalk report runs` reads), a line per generation.
    pub fn single(
        net: &'static NetType,
        seed: u64,
        settings: &Settings,
        out: Option<PathBuf>,
        force: bool,
    ) -> StudyPlan {
        let dir = out.unwrap_or_else(|| {
            PathBuf::from("runs")
                .join(net.id)
                .join(format!("seed{seed}"))
        });
        StudyPlan {
            runs: vec![RunPlan {
                label: None,
                spec: study::run_spec(net, seed, settings),
                dir: dir.clone(),
            }],
            out: dir,
            shard: None,
            force,
            verbosity: Verbosity::EveryGeneration,
            study_folder: false,
        }
    }

    /// What a study says before it starts: the runs a shard owns, how many runs where.
    pub fn opening_lines(&self) -> Vec<String> {
        let mut lines = Vec::new();
        if let Some((k, n)) = self.shard {
            let owned: Vec<String> = self
                .runs
                .iter()
                .map(|p| format!("{} seed {}", p.spec.net.id, p.spec.seed))
                .collect();
            lines.push(format!(
                "shard {k}/{n} owns {} run(s): {}",
                owned.len(),
                owned.join(", ")
            ));
        }
        lines.push(format!(
            "{} runs into {} (finished runs are kept; interrupted ones resume)",
            self.runs.len(),
            self.out.display()
        ));
        lines
    }

    /// What a study says when it ends: its closing line and where the results are.
    pub fn closing(&self, summary: &StudySummary) -> String {
        format!(
            "{}\nresults in {}",
            summary.closing_line(),
            self.out.display()
        )
    }

    /// Run every run (finished runs are kept, interrupted ones resume). A study folder may
    /// be shared by studies (shards, Slurm array tasks), never by a report.
    pub fn run(&self) -> Result<StudySummary> {
        let _hold = match self.study_folder {
            true => Some(files::FolderLock::take(&self.out, true, "a study")?),
            false => None,
        };
        study::run_all(&self.runs, self.force, self.verbosity)
    }
}
