//! A results folder read for the report: every run's records, checked (docs/model.md
//! section 12, what the report checks), grouped by type, and each champion's trial analysed.

use crate::error::Error;
use crate::error::Result;
use crate::files::read_to_string;
use crate::genome::types;
use crate::genome::types::NetType;
use crate::readings::Evaluation;
use crate::records::champion::read_champion;
use crate::records::champion::Champion;
use crate::records::generations::check_complete;
use crate::records::generations::parse_csv;
use crate::records::run_record::read_run_record;
use crate::records::run_settings::{differences, Aside};
use crate::replay::replay;
use crate::replay::{replay_trials, Replay, TrialFitnesses};
use crate::report::census::Census;
use crate::report::cyclic;
use crate::report::cyclic::Gait;
use crate::report::robustness;
use crate::report::stats;
use crate::settings::{EvalSettings, RunSpec};
use rayon::prelude::*;
use serde_json::Value as Json;
use std::path::Path;
use std::path::PathBuf;

/// One finished run, as read from its folder.
pub struct RunResult {
    pub seed: u64,
    pub dir: PathBuf,
    /// Per generation: (generation, peak so far).
    pub curve: Vec<(f64, f64)>,
    pub peak: Champion,
    pub final_best: Champion,
    pub settings: Json,
    /// The settings, typed: what the report compares between runs and folders.
    pub spec: RunSpec,
    /// The cyclic detector and the gait census of the peak genome's trial.
    pub gait: Option<Gait>,
    pub census: Option<Census>,
    /// The gait census of the final best's trial.
    pub final_census: Option<Census>,
    /// The peak genome under small changes of the simulation (docs/model.md section 10).
    pub robustness: Option<robustness::Robustness>,
    /// Under `evaluation = "varied"` (docs/model.md section 13): every trial of the peak's
    /// and of the final best's evaluation, and the census of the peak's worst trial. The
    /// census and gait above are then of the nominal trial.
    pub trials: Option<VariedTrials>,
}

/// The trials behind a varied run's champions.
#[derive(Clone, Debug)]
pub struct VariedTrials {
    pub peak: TrialFitnesses,
    pub final_best: TrialFitnesses,
    /// The gait census of the peak genome's worst trial.
    pub worst_census: Census,
}

/// The runs of one type and what the tables need.
pub struct TypeResult {
    pub net: &'static NetType,
    pub runs: Vec<RunResult>,
}

impl TypeResult {
    pub fn peaks(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.peak.fitness).collect()
    }
    pub fn finals(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.final_best.fitness).collect()
    }
    /// Table 2: the maximum over runs of the run's peak.
    pub fn peak(&self) -> f64 {
        self.peaks().into_iter().fold(f64::NEG_INFINITY, f64::max)
    }
    /// Table 2: SD over runs of each run's fittest individual (docs/model.md section 6: its peak individual).
    pub fn sd(&self) -> f64 {
        stats::sd(&self.peaks())
    }
    /// Table 3: mean and median of the final bests.
    pub fn mean(&self) -> f64 {
        stats::mean(&self.finals())
    }
    pub fn median(&self) -> f64 {
        stats::median(&self.finals())
    }
    pub fn cyclic_runs(&self) -> usize {
        self.runs
            .iter()
            .filter(|r| r.gait.as_ref().is_some_and(|g| g.cyclic))
            .count()
    }
    pub fn best_run(&self) -> &RunResult {
        self.runs
            .iter()
            .max_by(|a, b| a.peak.fitness.total_cmp(&b.peak.fitness))
            .expect("a type with runs")
    }
}

/// A finished run folder read and checked against itself: its run.json names the type and
/// seed of the folder it is in, and its generations.csv is its complete history ending at
/// the recorded peak. (That the recorded fitnesses are what the genomes give is checked when
/// the census replays them: [`drop_unreproduced`].)
pub(super) fn read_run(dir: &Path) -> Result<RunResult> {
    let ctx = dir.display().to_string();
    let rec = read_run_record(&dir.join("run.json"))?;
    let folder = dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let type_folder = dir
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .unwrap_or("");
    let own = format!("seed{}", rec.spec.seed);
    if folder != own || type_folder != rec.spec.net.id {
        return Err(Error::Input(format!(
            "{ctx}: its run.json is type {} seed {}, which belongs in {}/{own}; a run is tabulated only from its own folder",
            rec.spec.net.id, rec.spec.seed, rec.spec.net.id
        )));
    }
    let history = parse_csv(
        &read_to_string(&dir.join("generations.csv"))?,
        &format!("{ctx}/generations.csv"),
    )?;
    let peak = read_champion(&dir.join("peak.json"))?;
    let final_best = read_champion(&dir.join("final_best.json"))?;
    check_complete(
        &history,
        rec.spec.generations,
        rec.spec.ga.population() as u64,
        peak.fitness,
    )
    .map_err(|why| Error::Input(format!("{ctx}: {why}")))?;
    for (c, name) in [(&peak, "peak.json"), (&final_best, "final_best.json")] {
        if c.genome.net.id != rec.spec.net.id || c.seed != rec.spec.seed {
            return Err(Error::Input(format!(
                "{ctx}/{name}: a genome of type {} seed {}, not of this run (type {} seed {})",
                c.genome.net.id, c.seed, rec.spec.net.id, rec.spec.seed
            )));
        }
    }
    if final_best.fitness > peak.fitness {
        return Err(Error::Input(format!(
            "{ctx}: final_best.json records {} m, above the run's peak {} m",
            final_best.fitness, peak.fitness
        )));
    }
    Ok(RunResult {
        seed: rec.spec.seed,
        dir: dir.to_path_buf(),
        curve: history
            .iter()
            .map(|h| (h.generation as f64, h.peak))
            .collect(),
        peak,
        final_best,
        spec: rec.spec,
        settings: rec.json,
        gait: None,
        census: None,
        final_census: None,
        robustness: None,
        trials: None,
    })
}

/// Every finished run under `root` (`<root>/<type>/seed<k>`), and complaints about the rest:
/// a partial run, a run that fails a check of `read_run`, or a second copy of a (type,
/// seed) is listed under "Not included" with the reason, never tabulated.
pub fn load(root: &Path) -> Result<(Vec<TypeResult>, Vec<String>)> {
    if !root.is_dir() {
        return Err(Error::Input(format!(
            "{}: no such results folder (run `gaswalk study` first)",
            root.display()
        )));
    }
    if root.join("run.json").is_file() {
        return Err(Error::Input(format!(
            "{}: a single run's folder; `gaswalk report` reads a folder of runs laid out as <folder>/<type>/seed<k> (e.g. move it to runs/<type>/seed<seed> and give runs)",
            root.display()
        )));
    }
    let mut out = Vec::new();
    let mut complaints = Vec::new();
    // run folders outside the layout are named, never dropped silently
    if let Ok(entries) = std::fs::read_dir(root) {
        let mut stray: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .filter(|p| {
                let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
                !name.starts_with('.') && types::find(name).is_err()
            })
            .filter(|p| {
                p.join("run.json").is_file()
                    || std::fs::read_dir(p).is_ok_and(|mut d| {
                        d.any(|e| e.is_ok_and(|e| e.path().join("run.json").is_file()))
                    })
            })
            .collect();
        stray.sort();
        for p in stray {
            complaints.push(format!(
                "{}: runs outside the layout <type>/seed<k> this report reads; move each run to {}/<type>/seed<seed>",
                p.display(),
                root.display()
            ));
        }
    }
    let mut seen = std::collections::HashSet::new();
    for net in types::all() {
        let tdir = root.join(net.id);
        let Ok(entries) = std::fs::read_dir(&tdir) else {
            continue;
        };
        let mut dirs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        dirs.sort_by_key(|p| {
            let name = p
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("")
                .to_string();
            let seed = name
                .strip_prefix("seed")
                .and_then(|n| n.parse::<u64>().ok());
            (seed.unwrap_or(u64::MAX), name)
        });
        let mut runs = Vec::new();
        for d in dirs {
            if !d.join("final_best.json").exists() {
                let done = std::fs::read_to_string(d.join("generations.csv"))
                    .map(|s| s.lines().count().saturating_sub(1))
                    .unwrap_or(0);
                complaints.push(format!("{}: partial run ({done} generations done); run `gaswalk study` again to finish it", d.display()));
                continue;
            }
            match read_run(&d) {
                Ok(r) if !seen.insert((net.id, r.seed)) => complaints.push(format!(
                    "{}: a second run of type {} seed {}",
                    d.display(),
                    net.id,
                    r.seed
                )),
                Ok(r) => runs.push(r),
                Err(e) => complaints.push(format!("{e}")),
            }
        }
        if !runs.is_empty() {
            out.push(TypeResult { net, runs });
        }
    }
    if out.is_empty() {
        return Err(Error::Input(format!(
            "{}: no finished runs found{}",
            root.display(),
            if complaints.is_empty() {
                String::new()
            } else {
                format!(" ({})", complaints.join("; "))
            }
        )));
    }
    Ok((out, complaints))
}

/// Runs whose recorded peak or final best is not what its genome gives when replayed under
/// the run's settings (an edited or damaged record): moved out of the tables, each with the
/// two numbers, into `complaints`.
pub(super) fn drop_unreproduced(types_res: &mut Vec<TypeResult>, complaints: &mut Vec<String>) {
    for t in types_res.iter_mut() {
        t.runs.retain(|r| {
            // the evaluation's fitness: the one trial's, or under variation the worst trial's
            let (peak, final_best) = match &r.trials {
                Some(t) => (Some(t.peak.fitness()), Some(t.final_best.fitness())),
                None => (
                    r.census.as_ref().map(|c| c.fitness),
                    r.final_census.as_ref().map(|c| c.fitness),
                ),
            };
            let checks = [
                ("peak.json", r.peak.fitness, peak),
                ("final_best.json", r.final_best.fitness, final_best),
            ];
            for (name, recorded, replayed) in checks {
                let replayed = replayed.unwrap_or(f64::NAN);
                if replayed.to_bits() != recorded.to_bits() {
                    complaints.push(format!(
                        "{}/{name}: records fitness {recorded} m, but its genome replays to {replayed} m under the run's settings (an edited or damaged record, or a build whose results differ)",
                        r.dir.display()
                    ));
                    return false;
                }
            }
            true
        });
    }
    types_res.retain(|t| !t.runs.is_empty());
}

/// One report is one experiment: every run made with the settings of the first, the type
/// and the seed aside. Otherwise the differing settings and the two runs are named.
pub(super) fn check_one_experiment(types_res: &[TypeResult]) -> Result<()> {
    let first = &types_res[0].runs[0];
    for r in types_res.iter().flat_map(|t| &t.runs) {
        let diff = differences(&first.spec, &r.spec, Aside::TypeAndSeed, ("first", "this"));
        if !diff.is_empty() {
            return Err(Error::Input(format!(
                "{} and {}: runs made with different settings ({}); one report is one experiment. Report them from separate folders, or pass --allow-mixed to pool them (each type's settings are then listed)",
                first.dir.display(),
                r.dir.display(),
                diff.join("; ")
            )));
        }
    }
    Ok(())
}

/// The cyclic verdict and the gait census of a champion's trial (docs/model.md section 10);
/// under `evaluation = "varied"` its nominal trial.
pub fn analyse_trial(c: &Champion, eval: &EvalSettings) -> (Gait, Census) {
    let rep = replay(&c.genome, c.weights_key(), eval, eval.steps);
    analyse_replay(&rep, eval)
}

/// The cyclic verdict and the gait census of a replayed trial.
pub fn analyse_replay(rep: &Replay, eval: &EvalSettings) -> (Gait, Census) {
    let end = rep.end();
    let gait = cyclic::analyse(&rep.samples, end);
    let census = super::census::classify(
        &rep.samples,
        end,
        rep.exploded,
        rep.fitness,
        rep.duration(eval),
        rep.ended_at.is_none(),
    );
    (gait, census)
}

/// Every trial of a varied champion's evaluation (the records were checked to hold bodies
/// that every trial accepts when they were read).
fn trials_of(c: &Champion, eval: &EvalSettings) -> (TrialFitnesses, Vec<Replay>) {
    replay_trials(&c.genome, c.weights_key(), eval, (0, eval.steps))
        .expect("every trial's body checked when the run.json was read")
}

/// The gait analysis of every run's peak genome and final best (the replay is the
/// evaluator's trial, scalar), and the peak's robustness census; under variation, every
/// trial of both and the census of the peak's worst trial.
pub(super) fn analyse_runs(types_res: &mut [TypeResult]) {
    types_res.par_iter_mut().for_each(|t| {
        t.runs.par_iter_mut().for_each(|r| {
            let same = r.final_best.evaluation == r.peak.evaluation;
            let (gait, census) = if r.spec.eval.evaluation == Evaluation::Paper {
                analyse_trial(&r.peak, &r.spec.eval)
            } else {
                let (peak, replays) = trials_of(&r.peak, &r.spec.eval);
                let nominal = analyse_replay(&replays[0], &r.spec.eval);
                let worst_census = analyse_replay(&replays[peak.worst], &r.spec.eval).1;
                let final_best = if same {
                    peak.clone()
                } else {
                    trials_of(&r.final_best, &r.spec.eval).0
                };
                r.trials = Some(VariedTrials {
                    peak,
                    final_best,
                    worst_census,
                });
                nominal
            };
            // the final best is often the peak's own evaluation: its trial is the same
            r.final_census = Some(if same {
                census.clone()
            } else {
                analyse_trial(&r.final_best, &r.spec.eval).1
            });
            r.robustness = Some(robustness::census(
                &r.peak,
                &r.spec.eval,
                census.fitness,
                census.upright,
            ));
            r.gait = Some(gait);
            r.census = Some(census);
        })
    });
}
