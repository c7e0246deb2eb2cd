//! The censuses of a study's champions as typed values, per type and over every champion:
//! the gait census of the peak genomes (docs/model.md section 6), their robustness census
//! (section 10) and, for a varied study, their five trials (section 13). Computed once, in
//! `findings::analyse`; the gait sections, the protocols comparison and the sweep's summary
//! read them.

use crate::readings::Evaluation;
use crate::report::census::{class_counts, Census};
use crate::report::load::{RunResult, TypeResult, VariedTrials};
use crate::report::peaks::{counted_near_1m, peak_runs, steps_near_1m};
use crate::report::robustness::{self, ChangeNames, Robustness};
use crate::report::stats;

/// Whether the runs were evaluated under variation.
pub(crate) fn is_varied(types_res: &[TypeResult]) -> bool {
    types_res
        .iter()
        .flat_map(|t| &t.runs)
        .any(|r| r.spec.eval.evaluation == Evaluation::Varied)
}

/// Gait classes and how many of each, in the census's order (classes with none left out).
pub(crate) type Classes = Vec<(&'static str, usize)>;

/// The gait census of one type's peak genomes.
pub(crate) struct GaitRow {
    pub id: &'static str,
    pub runs: usize,
    pub classes: Classes,
    pub median_steps: f64,
    pub median_foot_moves: f64,
    /// s: the median time until the fall (the trial's length when upright at the end).
    pub median_time_up: f64,
    pub upright: usize,
    pub cyclic: usize,
}

/// The gait census of every run's peak genome.
pub(crate) struct GaitCensus {
    pub rows: Vec<GaitRow>,
    /// Over every champion.
    pub classes: Classes,
    pub champions: usize,
    pub walkers: usize,
    pub walkers_upright: usize,
    pub upright: usize,
    /// S (median steps of the runs near 1 m, and how many) by touchdowns and by foot
    /// movements (`peaks.rs`).
    pub near_1m: (f64, usize),
    pub near_1m_by_foot_moves: (f64, usize),
}

impl GaitCensus {
    pub(crate) fn of(types_res: &[TypeResult]) -> GaitCensus {
        let rows = types_res
            .iter()
            .map(|t| {
                let cs: Vec<&Census> = t.runs.iter().filter_map(|r| r.census.as_ref()).collect();
                let median = |f: &dyn Fn(&Census) -> f64| {
                    stats::median(&cs.iter().map(|c| f(c)).collect::<Vec<_>>())
                };
                GaitRow {
                    id: t.net.id,
                    runs: t.runs.len(),
                    classes: class_counts(cs.iter().map(|c| c.class)),
                    median_steps: median(&|c| c.steps as f64),
                    median_foot_moves: median(&|c| c.foot_moves as f64),
                    median_time_up: median(&|c| c.duration),
                    upright: cs.iter().filter(|c| c.upright).count(),
                    cyclic: t.cyclic_runs(),
                }
            })
            .collect();
        let all: Vec<&Census> = types_res
            .iter()
            .flat_map(|t| t.runs.iter().filter_map(|r| r.census.as_ref()))
            .collect();
        let runs = peak_runs(types_res);
        GaitCensus {
            rows,
            classes: class_counts(all.iter().map(|c| c.class)),
            champions: all.len(),
            walkers: all.iter().filter(|c| c.class == "walk").count(),
            walkers_upright: all
                .iter()
                .filter(|c| c.class == "walk" && c.upright)
                .count(),
            upright: all.iter().filter(|c| c.upright).count(),
            near_1m: steps_near_1m(&runs),
            near_1m_by_foot_moves: counted_near_1m(&runs, |c| c.foot_moves),
        }
    }
}

/// The robustness census of one type's peak genomes.
pub(crate) struct RobustnessRow {
    pub id: &'static str,
    pub runs: usize,
    /// The median fraction kept (NaN: no champion has one).
    pub median_kept: f64,
    pub robust: usize,
    pub upright: usize,
    /// Of those upright at the trial's end, still upright in the extended trial.
    pub upright_extended: usize,
}

/// The robustness census of every run's peak genome.
pub(crate) struct RobustnessCensus {
    /// Every change's name and the trial's lengths, from the first run's settings.
    pub names: ChangeNames,
    pub rows: Vec<RobustnessRow>,
    pub champions: usize,
    pub robust: usize,
    pub median_kept: f64,
    /// "GasNets' gaits continue when the trial is extended": holds (None: cannot be
    /// judged), and its evidence.
    pub extended: (Option<bool>, String),
    /// The study was evaluated under variation (the section says what its ratios are).
    pub varied: bool,
}

/// A type's peak genomes under the changes (those with a robustness census).
fn of_type(t: &TypeResult) -> Vec<&Robustness> {
    t.runs
        .iter()
        .filter_map(|r| r.robustness.as_ref())
        .collect()
}

impl RobustnessCensus {
    pub(crate) fn of(types_res: &[TypeResult]) -> RobustnessCensus {
        let names = ChangeNames::of(&types_res[0].runs[0].spec.eval);
        let rows = types_res
            .iter()
            .map(|t| {
                let rs = of_type(t);
                let up: Vec<&&Robustness> = rs.iter().filter(|r| r.upright).collect();
                RobustnessRow {
                    id: t.net.id,
                    runs: rs.len(),
                    median_kept: robustness::median(rs.iter().filter_map(|r| r.kept).collect()),
                    robust: rs.iter().filter(|r| r.robust()).count(),
                    upright: up.len(),
                    upright_extended: up.iter().filter(|r| r.upright_extended).count(),
                }
            })
            .collect();
        let all: Vec<(&str, &Robustness)> = types_res
            .iter()
            .flat_map(|t| of_type(t).into_iter().map(|r| (t.net.id, r)))
            .collect();
        RobustnessCensus {
            rows,
            champions: all.len(),
            robust: all.iter().filter(|(_, r)| r.robust()).count(),
            median_kept: robustness::median(all.iter().filter_map(|(_, r)| r.kept).collect()),
            extended: robustness::extended_statement(&all, &names),
            names,
            varied: is_varied(types_res),
        }
    }
}

/// One type's peak genomes under a varied study's five trials.
pub(crate) struct VariedRow {
    pub id: &'static str,
    pub runs: usize,
    pub median_fitness: f64,
    pub median_nominal: f64,
    /// How often each trial (in `VARIED_TRIALS`' order) was the worst.
    pub worst_counts: Vec<usize>,
    pub nominal_classes: Classes,
    pub worst_classes: Classes,
}

/// A varied study's peak genomes under their five trials (types without trials left out).
pub(crate) struct VariedCensus {
    pub rows: Vec<VariedRow>,
    /// Over every champion: the nominal trial's classes and the worst trial's.
    pub nominal_classes: Classes,
    pub worst_classes: Classes,
}

/// A run's peak genome with its trials and the census of its nominal trial.
pub(crate) fn with_trials(t: &TypeResult) -> Vec<(&RunResult, &VariedTrials, &Census)> {
    t.runs
        .iter()
        .filter_map(|r| Some((r, r.trials.as_ref()?, r.census.as_ref()?)))
        .collect()
}

impl VariedCensus {
    /// None unless the study was evaluated under variation.
    pub(crate) fn of(types_res: &[TypeResult]) -> Option<VariedCensus> {
        if !is_varied(types_res) {
            return None;
        }
        let trials = crate::readings::VARIED_TRIALS.len();
        let rows: Vec<VariedRow> = types_res
            .iter()
            .map(|t| (t.net.id, with_trials(t)))
            .filter(|(_, runs)| !runs.is_empty())
            .map(|(id, runs)| {
                let mut worst_counts = vec![0usize; trials];
                for (_, v, _) in &runs {
                    worst_counts[v.peak.worst] += 1;
                }
                let fit: Vec<f64> = runs.iter().map(|(_, v, _)| v.peak.fitness()).collect();
                let nom: Vec<f64> = runs.iter().map(|(_, v, _)| v.peak.each[0].1).collect();
                VariedRow {
                    id,
                    runs: runs.len(),
                    median_fitness: stats::median(&fit),
                    median_nominal: stats::median(&nom),
                    worst_counts,
                    nominal_classes: class_counts(runs.iter().map(|(_, _, c)| c.class)),
                    worst_classes: class_counts(runs.iter().map(|(_, v, _)| v.worst_census.class)),
                }
            })
            .collect();
        let all: Vec<(&RunResult, &VariedTrials, &Census)> =
            types_res.iter().flat_map(with_trials).collect();
        Some(VariedCensus {
            rows,
            nominal_classes: class_counts(all.iter().map(|(_, _, c)| c.class)),
            worst_classes: class_counts(all.iter().map(|(_, v, _)| v.worst_census.class)),
        })
    }
}
