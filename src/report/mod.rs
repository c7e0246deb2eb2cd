//! `gaswalk report`: reads every finished run of a results folder and writes Tables 1-3 with
//! the paper's values beside ours, fitness curves, Mann-Whitney U tests, Spearman rank
//! correlations with the paper, gait analysis, Figures 1-2 and the judgement of the paper's
//! eleven principal results (docs/model.md sections 6, 10).

pub mod calibration;
pub mod ceiling;
pub mod census;
pub mod cyclic;
pub mod network;
pub mod plots;
pub mod principal;
pub mod robustness;
pub mod stats;
pub mod sweep;

use crate::error::{Error, Result};
use crate::files::{read_to_string, write_atomic, CsvFile};
use crate::genome::{types, NetType};
use crate::records::generations::{check_complete, parse_csv};
use crate::records::run_record::{differing_settings, read_run_record};
use crate::replay::replay;
use crate::run::{read_champion, Champion};
use crate::settings::EvalSettings;
use census::Census;
use cyclic::Gait;
use rayon::prelude::*;
use serde_json::Value as Json;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One finished run, as read from its folder.
pub struct RunResult {
    pub seed: u64,
    pub dir: PathBuf,
    /// Per generation: (generation, peak so far).
    pub curve: Vec<(f64, f64)>,
    pub peak: Champion,
    pub final_best: Champion,
    pub settings: Json,
    pub eval: EvalSettings,
    /// The cyclic detector and the gait census of the peak genome's trial.
    pub gait: Option<Gait>,
    pub census: Option<Census>,
    /// The gait census of the final best's trial.
    pub final_census: Option<Census>,
    /// The peak genome under small changes of the simulation (docs/model.md section 10).
    pub robustness: Option<robustness::Robustness>,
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

/// The paper's values for one type.
#[derive(Clone, Debug, Default)]
pub struct PaperRow {
    pub genes: usize,
    pub peak: f64,
    pub sd: f64,
    pub mean: f64,
    pub median: f64,
}

impl PaperRow {
    /// The row of a type the paper does not have: every value NaN.
    pub fn absent() -> PaperRow {
        PaperRow {
            genes: 0,
            peak: f64::NAN,
            sd: f64::NAN,
            mean: f64::NAN,
            median: f64::NAN,
        }
    }
}

pub fn paper_rows() -> std::collections::HashMap<String, PaperRow> {
    let mut rows: std::collections::HashMap<String, PaperRow> = std::collections::HashMap::new();
    let tables = [
        include_str!("../../assets/paper/table1_network_types.csv"),
        include_str!("../../assets/paper/table2_peak_fitness.csv"),
        include_str!("../../assets/paper/table3_final_best_fitness.csv"),
    ];
    for (k, t) in tables.iter().enumerate() {
        for line in t.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            let f: Vec<&str> = line.split(',').collect();
            let r = rows.entry(f[0].to_string()).or_default();
            let num = |i: usize| f[i].trim().parse::<f64>().unwrap_or(f64::NAN);
            match k {
                0 => r.genes = num(4) as usize,
                1 => (r.peak, r.sd) = (num(2), num(3)),
                _ => (r.mean, r.median) = (num(2), num(3)),
            }
        }
    }
    rows
}

pub use crate::records::run_record::eval_from_run_json;

/// A finished run folder read and checked against itself: its run.json names the type and
/// seed of the folder it is in, and its generations.csv is its complete history ending at
/// the recorded peak. (That the recorded fitnesses are what the genomes give is checked when
/// the census replays them: [`drop_unreproduced`].)
fn read_run(dir: &Path) -> Result<RunResult> {
    let ctx = dir.display().to_string();
    let rec = read_run_record(&dir.join("run.json"))?;
    let folder = dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let type_folder = dir
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .unwrap_or("");
    let own = format!("seed{}", rec.seed);
    if folder != own || type_folder != rec.net.id {
        return Err(Error::Input(format!(
            "{ctx}: its run.json is type {} seed {}, which belongs in {}/{own}; a run is tabulated only from its own folder",
            rec.net.id, rec.seed, rec.net.id
        )));
    }
    let history = parse_csv(
        &read_to_string(&dir.join("generations.csv"))?,
        &format!("{ctx}/generations.csv"),
    )?;
    let peak = read_champion(&dir.join("peak.json"))?;
    let final_best = read_champion(&dir.join("final_best.json"))?;
    check_complete(&history, rec.generations, peak.fitness)
        .map_err(|why| Error::Input(format!("{ctx}: {why}")))?;
    for (c, name) in [(&peak, "peak.json"), (&final_best, "final_best.json")] {
        if c.genome.net.id != rec.net.id || c.seed != rec.seed {
            return Err(Error::Input(format!(
                "{ctx}/{name}: a genome of type {} seed {}, not of this run (type {} seed {})",
                c.genome.net.id, c.seed, rec.net.id, rec.seed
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
        seed: rec.seed,
        dir: dir.to_path_buf(),
        curve: history
            .iter()
            .map(|h| (h.generation as f64, h.peak))
            .collect(),
        peak,
        final_best,
        settings: rec.json,
        eval: rec.eval,
        gait: None,
        census: None,
        final_census: None,
        robustness: None,
    })
}

/// Every finished run under `root` (`<root>/<type>/seed<k>`), and complaints about the rest:
/// a partial run, a run that fails a check of [`read_run`], or a second copy of a (type,
/// seed) is listed under "Not included" with the reason, never tabulated.
pub fn load(root: &Path) -> Result<(Vec<TypeResult>, Vec<String>)> {
    if !root.is_dir() {
        return Err(Error::Input(format!(
            "{}: no such results folder (run `gaswalk study` first)",
            root.display()
        )));
    }
    let mut out = Vec::new();
    let mut complaints = Vec::new();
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
fn drop_unreproduced(types_res: &mut Vec<TypeResult>, complaints: &mut Vec<String>) {
    for t in types_res.iter_mut() {
        t.runs.retain(|r| {
            let checks = [
                ("peak.json", r.peak.fitness, r.census.as_ref()),
                ("final_best.json", r.final_best.fitness, r.final_census.as_ref()),
            ];
            for (name, recorded, census) in checks {
                let replayed = census.map_or(f64::NAN, |c| c.fitness);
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

/// Ranks, 1 = highest, ties sharing their average (fractional) rank.
fn rank_desc(values: &[f64]) -> Vec<f64> {
    // ranks among the finite values only (a type not in the paper has none): NaN for the rest
    let finite: Vec<usize> = (0..values.len())
        .filter(|&k| values[k].is_finite())
        .collect();
    let ranks = stats::ranks(&finite.iter().map(|&k| -values[k]).collect::<Vec<_>>());
    let mut out = vec![f64::NAN; values.len()];
    for (&k, r) in finite.iter().zip(ranks) {
        out[k] = r;
    }
    out
}

/// A rank as a table shows it: "3", or "6.5" for a tie; "not in the paper" for none.
fn rank_text(r: f64) -> String {
    if !r.is_finite() {
        "not in the paper".into()
    } else if r.fract() == 0.0 {
        format!("{r:.0}")
    } else {
        format!("{r:.1}")
    }
}

/// A constant as a person writes it: at most 9 decimals, no trailing zeros.
pub fn plain_number(v: f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    if r.is_finite() && r.abs() < 1e15 {
        format!("{r}")
    } else {
        format!("{v:e}")
    }
}

fn f2(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "-".into()
    }
}

/// What a report found, for the sweep table (`sweep.md`).
pub struct Summary {
    pub runs: usize,
    pub types: usize,
    /// The highest Table 2 peak, the median of the Table 2 peaks and of the Table 3 means (m).
    pub peak_max: f64,
    pub peak_median: f64,
    pub mean_median: f64,
    /// Per type (Table 1 order of the types present): id, Table 2 peak, Table 3 mean, final bests.
    pub per_type: Vec<(&'static str, f64, f64, Vec<f64>)>,
    /// Spearman with the paper's Table 2 peaks and Table 3 means (None below 5 types).
    pub rho_peak: Option<f64>,
    pub rho_mean: Option<f64>,
    pub ceiling: (ceiling::Ceiling, ceiling::Ceiling),
    /// Our own sampling range of the two correlations (a bootstrap of our runs).
    pub own_range: (ceiling::Ceiling, ceiling::Ceiling),
    pub verdicts: Vec<principal::Verdict>,
    /// Each result's bootstrap support (docs/model.md section 10).
    pub support: Vec<f64>,
    /// Champions robust under every small change, and the median fraction kept.
    pub robust: usize,
    pub median_kept: f64,
    /// The best peak genome of the study: its mean speed (m/s) and mean stride (m).
    pub best_speed: f64,
    pub best_stride: f64,
    /// Fraction of runs whose peak gait is cyclic.
    pub cyclic_fraction: f64,
    /// Every run's peak genome with its census (for L3 and the census fractions).
    pub peak_runs: Vec<calibration::PeakRun>,
}

/// Write the whole report; returns the path of report.md.
pub fn write_report(
    results_dir: &Path,
    out: &Path,
    figures: bool,
    compare: Option<&Path>,
    allow_mixed: bool,
) -> Result<PathBuf> {
    write_report_summary(results_dir, out, figures, compare, allow_mixed).map(|(p, _)| p)
}

/// Settings other than type and seed, as a run.json holds them.
fn experiment_of(j: &Json) -> Json {
    let mut j = j.clone();
    if let Some(o) = j.as_object_mut() {
        o.remove("seed");
        o.remove("type");
    }
    j
}

/// One report is one experiment: every run made with the settings of the first, the type
/// and the seed aside. Otherwise the differing settings and the two runs are named.
fn check_one_experiment(types_res: &[TypeResult]) -> Result<()> {
    let first = &types_res[0].runs[0];
    let base = experiment_of(&first.settings);
    for r in types_res.iter().flat_map(|t| &t.runs) {
        let diff = differing_settings(&base, &experiment_of(&r.settings), ("first", "this"));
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

/// The paper's (Table 2 peak, Table 2 SD, Table 3 mean) of the types given.
pub fn paper_triples(ids: &[&str]) -> Vec<(f64, f64, f64)> {
    let paper = paper_rows();
    ids.iter()
        .map(|id| {
            let p = paper.get(*id).cloned().unwrap_or_default();
            (p.peak, p.sd, p.mean)
        })
        .collect()
}

/// Write the whole report; returns the path of report.md and what it found.
pub fn write_report_summary(
    results_dir: &Path,
    out: &Path,
    figures: bool,
    compare: Option<&Path>,
    allow_mixed: bool,
) -> Result<(PathBuf, Summary)> {
    let (mut types_res, mut complaints) = load(results_dir)?;
    if !allow_mixed {
        check_one_experiment(&types_res)?;
    }
    // the folder to compare with is read before anything is written: a bad --compare
    // leaves no report behind
    let other = compare.map(|d| load(d).map(|r| (d, r))).transpose()?;
    // Gait analysis of every run's peak genome and final best (the replay is the
    // evaluator's trial, scalar).
    types_res.par_iter_mut().for_each(|t| {
        t.runs.par_iter_mut().for_each(|r| {
            let (gait, census) = analyse_trial(&r.peak, &r.eval);
            // the final best is often the peak's own evaluation: its trial is the same
            r.final_census = Some(if r.final_best.evaluation == r.peak.evaluation {
                census.clone()
            } else {
                analyse_trial(&r.final_best, &r.eval).1
            });
            r.robustness = Some(robustness::census(
                &r.peak,
                &r.eval,
                census.fitness,
                census.upright,
            ));
            r.gait = Some(gait);
            r.census = Some(census);
        })
    });
    drop_unreproduced(&mut types_res, &mut complaints);
    if types_res.is_empty() {
        return Err(Error::Input(format!(
            "{}: no run passed the checks ({})",
            results_dir.display(),
            complaints.join("; ")
        )));
    }
    for c in &complaints {
        crate::say!("warning: {c}");
    }
    let paper = paper_rows();
    crate::files::create_dir(out)?;
    // what a killed report left half-written (figures are renamed into place when complete)
    crate::files::remove_temporaries(out);
    crate::files::remove_temporaries(&out.join("figures"));
    let mut md = String::new();
    let settings = &types_res[0].runs[0].settings;
    let modes: std::collections::BTreeSet<String> = types_res
        .iter()
        .flat_map(|t| {
            t.runs
                .iter()
                .map(|r| r.settings["batching"].as_str().unwrap_or("?").to_string())
        })
        .collect();
    let total_runs: usize = types_res.iter().map(|t| t.runs.len()).sum();
    let _ = writeln!(md, "# gaswalk report\n");
    let _ = writeln!(
        md,
        "Results folder `{}`: {} finished runs of {} types, {}: {} generations, batching `{}`, GasNet input `{}`, {} network steps per trial, {}. Batching mode(s) present: {}.\n",
        results_dir.display(),
        total_runs,
        types_res.len(),
        if allow_mixed {
            "pooled with --allow-mixed (the settings of each type are listed below); the first run's settings"
        } else {
            "all with the same settings"
        },
        settings["generations"],
        settings["batching"].as_str().unwrap_or("?"),
        settings["gasnet_input"].as_str().unwrap_or("?"),
        settings["trial_steps"],
        crate::records::made_by_text(settings),
        modes.into_iter().collect::<Vec<_>>().join(", ")
    );
    // "What evolved" goes here once everything it sums up is computed
    let lead_at = md.len();
    if allow_mixed {
        let base = experiment_of(settings);
        let _ = writeln!(
            md,
            "**Settings per type** (where they differ from the first run's):\n"
        );
        for t in &types_res {
            // every distinct difference among the type's runs (one type may mix as well)
            let mut diff: Vec<String> = Vec::new();
            for r in &t.runs {
                for d in differing_settings(
                    &base,
                    &experiment_of(&r.settings),
                    ("first run", "this run"),
                ) {
                    let d = format!("{d} in seed {}", r.seed);
                    diff.push(d);
                }
            }
            let _ = writeln!(
                md,
                "- {}: {}",
                t.net.id,
                if diff.is_empty() {
                    "the same".to_string()
                } else {
                    diff.join("; ")
                }
            );
        }
        let _ = writeln!(md);
    }
    if !complaints.is_empty() {
        let _ = writeln!(md, "**Not included** ({}):\n", complaints.len());
        for c in &complaints {
            let _ = writeln!(md, "- {c}");
        }
        let _ = writeln!(md);
    }

    // ---- Table 1 ----
    let mut t1 = CsvFile::new(&[
        "type",
        "name",
        "sensor_layout",
        "cells",
        "genes_per_node_ours",
        "genes_per_node_paper",
        "note",
    ]);
    let _ = writeln!(md, "## Table 1: network types\n\n| type | name | layout | cells | genes/node (ours) | genes/node (paper) | note |\n|---|---|---|---|---|---|---|");
    for net in types::all() {
        let ours = net.genes_per_node();
        let _ = writeln!(
            md,
            "| {} | {} | {:?} | {} | {} | {} | {} |",
            net.id,
            net.name,
            net.layout,
            net.cells,
            ours,
            net.paper_genes
                .map_or("not in the paper".into(), |g| g.to_string()),
            net.note
        );
        t1.row([
            net.id.to_string(),
            net.name.to_string(),
            format!("{:?}", net.layout),
            net.cells.to_string(),
            ours.to_string(),
            net.paper_genes.map_or(String::new(), |g| g.to_string()),
            net.note.to_string(),
        ]);
    }
    t1.write(&out.join("table1.csv"))?;

    // ---- Tables 2 and 3 ----
    let peaks: Vec<f64> = types_res.iter().map(|t| t.peak()).collect();
    let sds: Vec<f64> = types_res.iter().map(|t| t.sd()).collect();
    let means: Vec<f64> = types_res.iter().map(|t| t.mean()).collect();
    let medians: Vec<f64> = types_res.iter().map(|t| t.median()).collect();
    // a type the paper does not have (a new one) has no paper values: NaN, shown as "-"
    let p = |t: &TypeResult| {
        paper
            .get(t.net.id)
            .cloned()
            .unwrap_or_else(PaperRow::absent)
    };
    let paper_peaks: Vec<f64> = types_res.iter().map(|t| p(t).peak).collect();
    let paper_means: Vec<f64> = types_res.iter().map(|t| p(t).mean).collect();
    let paper_sds: Vec<f64> = types_res.iter().map(|t| p(t).sd).collect();
    let paper_medians: Vec<f64> = types_res.iter().map(|t| p(t).median).collect();
    ranked_table(
        &mut md,
        &out.join("table2.csv"),
        "Table 2: peak fitness (m) and SD of the runs' peak individuals",
        ["peak", "SD"],
        &types_res,
        [&peaks, &sds],
        [&paper_peaks, &paper_sds],
    )?;
    ranked_table(
        &mut md,
        &out.join("table3.csv"),
        "Table 3: mean and median over runs of the final best (m)",
        ["mean", "median"],
        &types_res,
        [&means, &medians],
        [&paper_means, &paper_medians],
    )?;
    // the comparisons with the paper's ranks take only the types the paper has
    let compared: Vec<usize> = (0..types_res.len())
        .filter(|&k| types_res[k].net.paper_genes.is_some())
        .collect();
    let not_in_paper: Vec<&str> = (0..types_res.len())
        .filter(|k| !compared.contains(k))
        .map(|k| types_res[k].net.id)
        .collect();
    if !not_in_paper.is_empty() {
        let _ = writeln!(
            md,
            "
Not in the paper: {} (no paper values; left out of the paper ranks, the Spearman correlations, the replication ceiling and our sampling range below).",
            not_in_paper.join(", ")
        );
    }
    let pick = |v: &[f64]| compared.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let (peaks_c, means_c) = (pick(&peaks), pick(&means));
    let (paper_peaks_c, paper_means_c) = (pick(&paper_peaks), pick(&paper_means));
    let ids: Vec<&str> = compared.iter().map(|&k| types_res[k].net.id).collect();
    let ceiling = ceiling::replication_ceiling(&paper_triples(&ids));
    let own_range = ceiling::own_range(
        &compared
            .iter()
            .map(|&k| {
                types_res[k]
                    .runs
                    .iter()
                    .map(|r| (r.peak.fitness, r.final_best.fitness))
                    .collect()
            })
            .collect::<Vec<_>>(),
        &paper_peaks_c
            .iter()
            .zip(&paper_means_c)
            .map(|(p, m)| (*p, *m))
            .collect::<Vec<_>>(),
    );
    let enough_types = compared.len() >= 5;
    let rho_words = (
        ceiling::in_words("Table 2 peaks", &own_range.0, &ceiling.0),
        ceiling::in_words("Table 3 means", &own_range.1, &ceiling.1),
    );
    let rho_peak = enough_types.then(|| stats::spearman(&peaks_c, &paper_peaks_c));
    let rho_mean = enough_types.then(|| stats::spearman(&means_c, &paper_means_c));
    match (rho_peak, rho_mean) {
        (Some(rp), Some(rm)) => {
            let _ = writeln!(
                md,
                "\nSpearman rank correlation with the paper over these {} types: Table 2 peaks rho = {:.3}; Table 3 means rho = {:.3}.\n\nReplication ceiling (what an exact replication of the paper would be expected to give; a parametric bootstrap of the paper's own tables, {} replicates: per type, 10 final bests drawn from Normal(Table 3 mean, Table 2 SD) and 10 peaks from Normal(Table 2 peak - 1.539 SD, Table 2 SD), the replicate's Table 2 peak being their maximum and its Table 3 mean their mean): Table 2 peaks rho = {}; Table 3 means rho = {}.\n\nOur own sampling range (how much our rho could move with other draws of our runs; a bootstrap of this study, {} replicates: each type's runs resampled with replacement, its peak and mean recomputed): Table 2 peaks rho = {}; Table 3 means rho = {}. Where our range and the ceiling do not overlap, our study and an exact replication are unlikely to be the same experiment.\n\nIn words: {}. {}.\n",
                compared.len(),
                rp,
                rm,
                ceiling::REPLICATES,
                ceiling.0.text(),
                ceiling.1.text(),
                ceiling::OWN_REPLICATES,
                own_range.0.text(),
                own_range.1.text(),
                ceiling::in_words("Table 2 peaks", &own_range.0, &ceiling.0),
                ceiling::in_words("Table 3 means", &own_range.1, &ceiling.1)
            );
        }
        _ => {
            let _ = writeln!(
                md,
                "\nSpearman rank correlation with the paper: not reported for {} type(s) (at least 5 are needed).\n",
                compared.len()
            );
        }
    }

    // ---- Mann-Whitney U ----
    let mut mw = CsvFile::new(&["type_a", "type_b", "u", "p", "p_holm", "exact"]);
    // every unordered pair once; Holm's correction over that family
    let n_types = types_res.len();
    let mut tests = vec![vec![None; n_types]; n_types];
    let mut family = Vec::new();
    for i in 0..n_types {
        for j in i + 1..n_types {
            let r = stats::mann_whitney(&types_res[i].finals(), &types_res[j].finals());
            family.push((i, j, r));
        }
    }
    let adjusted = stats::holm(&family.iter().map(|f| f.2.p).collect::<Vec<_>>());
    for ((i, j, r), h) in family.iter().zip(&adjusted) {
        tests[*i][*j] = Some((*r, *h));
        let mirrored = stats::mann_whitney(&types_res[*j].finals(), &types_res[*i].finals());
        tests[*j][*i] = Some((mirrored, *h));
    }
    let _ = write!(
        md,
        "## Mann-Whitney U tests of the final bests (two-sided p)\n\n| |"
    );
    for t in &types_res {
        let _ = write!(md, " {} |", t.net.id);
    }
    let _ = write!(md, "\n|---|");
    for _ in &types_res {
        let _ = write!(md, "---|");
    }
    let _ = writeln!(md);
    for (i, a) in types_res.iter().enumerate() {
        let _ = write!(md, "| **{}** |", a.net.id);
        for (j, b) in types_res.iter().enumerate() {
            let Some((r, h)) = tests[i][j] else {
                let _ = write!(md, " |");
                continue;
            };
            let p = stats::p_text(r.p);
            if h < 0.05 {
                let _ = write!(md, " **{p}** |");
            } else {
                let _ = write!(md, " {p} |");
            }
            mw.row([
                a.net.id.to_string(),
                b.net.id.to_string(),
                r.u.to_string(),
                r.p.to_string(),
                h.to_string(),
                r.exact.to_string(),
            ]);
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "\nThe unadjusted p of each pair. Bold: significant after Holm's correction over all {} pairs (family-wise alpha 0.05; `p_holm` in mann_whitney.csv). The principal results use the unadjusted test of the one pair each names, alpha 0.05 (docs/model.md section 10).\n", family.len());
    mw.write(&out.join("mann_whitney.csv"))?;

    // ---- gaits: the census and the cyclic detector ----
    census_section(&mut md, &out.join("gaits.csv"), &types_res)?;
    robustness_section(&mut md, &out.join("robustness.csv"), &types_res)?;

    // ---- principal results ----
    let pr = principal::judge(&types_res);
    let support = principal::support(&types_res);
    write_atomic(
        &out.join("principal_results.md"),
        principal::markdown(&pr, &support).as_bytes(),
    )?;
    let held = pr
        .iter()
        .filter(|r| r.verdict == principal::Verdict::Holds)
        .count();
    let firm = pr
        .iter()
        .zip(&support)
        .filter(|(r, s)| r.verdict == principal::Verdict::Holds && s.holds >= principal::FIRM)
        .count();
    let _ = writeln!(md, "## The paper's principal results on our data\n\n{held} of {} hold, {firm} of them with support >= {} (the fraction of {} bootstrap replicates of the runs in which a result holds). Details: `principal_results.md`.\n\n| # | result | verdict | support | changes without |\n|---|---|---|---|---|", pr.len(), principal::FIRM, principal::SUPPORT_REPLICATES);
    for (r, s) in pr.iter().zip(&support) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {} |",
            r.number,
            r.statement,
            r.verdict.text(),
            s.holds,
            if s.flips.is_empty() {
                "-".to_string()
            } else {
                s.flips.join(", ")
            }
        );
    }
    if let Some((v, _)) = pr.iter().find_map(|r| r.second.as_ref()) {
        let _ = writeln!(
            md,
            "\nResult 4 with the paper's word \"marginally\" read as {} (not counted): {}.\n",
            principal::MARGINALLY,
            v.text()
        );
    }

    // ---- another results folder (e.g. the other batching mode) ----
    if let Some((other_dir, (other, other_complaints))) = other {
        for c in &other_complaints {
            crate::say!("warning: {c}");
        }
        compare_section(
            &mut md,
            &out.join("comparison.csv"),
            results_dir,
            &types_res,
            other_dir,
            &other,
        )?;
    }

    // ---- figures ----
    if figures {
        let curves: Vec<plots::Curve> = types_res.iter().map(curve_of).collect();
        plots::fitness_curves(&out.join("fitness_curves"), &curves)?;
        let _ = writeln!(md, "\n## Figures\n\n![fitness curves](fitness_curves.png)\n\nFitness curves: mean over runs of the best fitness so far (line) and its range over runs (band). The dashed line is the paper's Table 2 peak of the type, a maximum over its runs: compare it with the top of the band, not with the mean.\n");
        let gasnets: Vec<&TypeResult> = types_res
            .iter()
            .filter(|t| ["6R", "10I", "11I"].contains(&t.net.id))
            .collect();
        let mut figure_runs: Vec<(String, &TypeResult)> = Vec::new();
        if let Some(best) = gasnets.iter().max_by(|a, b| a.peak().total_cmp(&b.peak())) {
            figure_runs.push(("best_gasnet".into(), best));
        }
        for t in &types_res {
            figure_runs.push((t.net.id.to_string(), t));
        }
        figure_runs
            .par_iter()
            .map(|(name, t)| figures_for(out, name, t))
            .collect::<Result<Vec<()>>>()?;
        let gallery_md = gallery(out, &types_res)?;
        if figure_runs.first().is_some_and(|f| f.0 == "best_gasnet") {
            let _ = writeln!(md, "Figure 1 (joint angles) and Figure 2 (stick figures) of the best conventional GasNet:\n\n![Figure 1](figures/best_gasnet_figure1.png)\n\n![Figure 2](figures/best_gasnet_figure2.png)\n\nIts network, with every gene that evolved (the plane and its connections; each node's bias, gain, self-connection and emission in the table):\n\n![network](figures/best_gasnet_network.png)\n\nThe same for the best run of every type: `figures/<type>_figure1.png`, `figures/<type>_figure2.png`, `figures/<type>_network.png` (and SVG).\n");
        }
        md.push_str(&gallery_md);
    }
    md.insert_str(
        lead_at,
        &what_evolved(
            &types_res,
            &pr,
            &support,
            enough_types.then_some(&rho_words),
        ),
    );
    let path = out.join("report.md");
    write_atomic(&path, md.as_bytes())?;
    let best = types_res
        .iter()
        .map(|t| t.best_run())
        .max_by(|a, b| a.peak.fitness.total_cmp(&b.peak.fitness))
        .expect("a run");
    let cyclic: usize = types_res.iter().map(|t| t.cyclic_runs()).sum();
    let summary = Summary {
        runs: total_runs,
        types: types_res.len(),
        peak_max: peaks.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        peak_median: stats::median(&peaks),
        mean_median: stats::median(&means),
        per_type: types_res
            .iter()
            .map(|t| (t.net.id, t.peak(), t.mean(), t.finals()))
            .collect(),
        rho_peak,
        rho_mean,
        ceiling,
        own_range,
        verdicts: pr.iter().map(|r| r.verdict).collect(),
        support: support.iter().map(|s| s.holds).collect(),
        robust: types_res
            .iter()
            .flat_map(|t| &t.runs)
            .filter(|r| r.robustness.as_ref().is_some_and(|x| x.robust()))
            .count(),
        median_kept: robustness::median(
            types_res
                .iter()
                .flat_map(|t| &t.runs)
                .filter_map(|r| r.robustness.as_ref().and_then(|x| x.kept))
                .collect(),
        ),
        best_speed: best.census.as_ref().map_or(f64::NAN, |c| c.speed),
        best_stride: best.gait.as_ref().map_or(f64::NAN, |g| g.mean_stride_m),
        cyclic_fraction: cyclic as f64 / total_runs as f64,
        peak_runs: peak_runs(&types_res),
    };
    Ok((path, summary))
}

/// Every run's peak genome with its census, as the calibration's terms read them.
fn peak_runs(types_res: &[TypeResult]) -> Vec<calibration::PeakRun> {
    types_res
        .iter()
        .flat_map(|t| {
            let order = types::all()
                .iter()
                .position(|n| n.id == t.net.id)
                .unwrap_or(0);
            t.runs.iter().map(move |r| calibration::PeakRun {
                type_order: order,
                type_id: t.net.id,
                seed: r.seed,
                peak: r.peak.fitness,
                census: r.census.clone().expect("analysed"),
            })
        })
        .collect()
}

fn batching_of(t: &[TypeResult]) -> String {
    let modes: std::collections::BTreeSet<&str> = t
        .iter()
        .flat_map(|t| {
            t.runs
                .iter()
                .map(|r| r.settings["batching"].as_str().unwrap_or("?"))
        })
        .collect();
    modes.into_iter().collect::<Vec<_>>().join("+")
}

/// Per type, peak and mean of two results folders side by side (typically the `exact` and
/// `generation` batching modes), with a Mann-Whitney U test between their final bests.
fn compare_section(
    md: &mut String,
    path: &Path,
    a_dir: &Path,
    a: &[TypeResult],
    b_dir: &Path,
    b: &[TypeResult],
) -> Result<()> {
    let (ma, mb) = (batching_of(a), batching_of(b));
    // columns named after the folders (their last component, or the whole path where those
    // are the same), so that two folders of one batching mode stay apart
    let label = |d: &Path| {
        d.file_name().map_or(d.display().to_string(), |n| {
            n.to_string_lossy().into_owned()
        })
    };
    let (la, lb) = if label(a_dir) == label(b_dir) {
        (a_dir.display().to_string(), b_dir.display().to_string())
    } else {
        (label(a_dir), label(b_dir))
    };
    let _ = writeln!(
        md,
        "\n## Comparison with `{}` (batching `{mb}`)\n\nOurs (`{}`, batching `{ma}`) beside the other folder's; p: two-sided Mann-Whitney U between the two sets of final bests.\n\n| type | peak ({la}) | peak ({lb}) | mean ({la}) | mean ({lb}) | p |\n|---|---|---|---|---|---|",
        b_dir.display(),
        a_dir.display()
    );
    let mut csv = CsvFile::new(&["type", "peak_a", "peak_b", "mean_a", "mean_b", "p"]);
    for t in a {
        let Some(u) = b.iter().find(|u| u.net == t.net) else {
            continue;
        };
        let p = stats::mann_whitney(&t.finals(), &u.finals()).p;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            t.net.id,
            f2(t.peak()),
            f2(u.peak()),
            f2(t.mean()),
            f2(u.mean()),
            stats::p_text(p)
        );
        csv.row([
            t.net.id.to_string(),
            t.peak().to_string(),
            u.peak().to_string(),
            t.mean().to_string(),
            u.mean().to_string(),
            p.to_string(),
        ]);
    }
    csv.write(path)
}

/// A table of two columns per type, ours beside the paper's, sorted by our first column
/// (rank 1 = highest), as Markdown into `md` and as CSV into `path`.
fn ranked_table(
    md: &mut String,
    path: &Path,
    heading: &str,
    cols: [&str; 2],
    types_res: &[TypeResult],
    ours: [&[f64]; 2],
    paper: [&[f64]; 2],
) -> Result<()> {
    let (rank, paper_rank) = (rank_desc(ours[0]), rank_desc(paper[0]));
    let mut order: Vec<usize> = (0..types_res.len()).collect();
    order.sort_by(|&a, &b| ours[0][b].total_cmp(&ours[0][a]));
    let [c0, c1] = cols;
    let _ = writeln!(
        md,
        "\n## {heading}\n\nOurs sorted by {c0}; rank 1 = highest.\n\n| type | name | runs | {c0} | rank | paper {c0} | paper rank | {c1} | paper {c1} |\n|---|---|---|---|---|---|---|---|---|"
    );
    let header: Vec<String> = [
        "type".to_string(),
        "name".into(),
        "runs".into(),
        format!("{c0}_m"),
        "rank".into(),
        format!("paper_{c0}_m"),
        "paper_rank".into(),
        format!("{c1}_m"),
        format!("paper_{c1}_m"),
    ]
    .iter()
    .map(|h| h.to_lowercase())
    .collect();
    let mut csv = CsvFile::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    for &k in &order {
        let t = &types_res[k];
        let (id, name, runs) = (t.net.id, t.net.name, t.runs.len());
        let _ = writeln!(
            md,
            "| {id} | {name} | {runs} | {} | {} | {} | {} | {} | {} |",
            f2(ours[0][k]),
            rank_text(rank[k]),
            f2(paper[0][k]),
            rank_text(paper_rank[k]),
            f2(ours[1][k]),
            f2(paper[1][k])
        );
        csv.row([
            id.to_string(),
            name.to_string(),
            runs.to_string(),
            ours[0][k].to_string(),
            rank[k].to_string(),
            paper[0][k].to_string(),
            paper_rank[k].to_string(),
            ours[1][k].to_string(),
            paper[1][k].to_string(),
        ]);
    }
    csv.write(path)
}

/// Mean, min and max over runs of the best-so-far, per generation.
fn curve_of(t: &TypeResult) -> plots::Curve {
    let len = t.runs.iter().map(|r| r.curve.len()).min().unwrap_or(0);
    let points = (0..len)
        .map(|g| {
            let v: Vec<f64> = t.runs.iter().map(|r| r.curve[g].1).collect();
            (
                t.runs[0].curve[g].0,
                stats::mean(&v),
                v.iter().cloned().fold(f64::INFINITY, f64::min),
                v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            )
        })
        .collect();
    plots::Curve {
        label: format!("{} {}", t.net.id, t.net.name),
        points,
        paper_peak: paper_rows().get(t.net.id).map(|p| p.peak),
    }
}

/// The gait census per type (classes, median steps, median time up) and `gaits.csv`: every
/// run's peak genome and final best, with the cyclic detector's figures of the peak.
fn census_section(md: &mut String, path: &Path, types_res: &[TypeResult]) -> Result<()> {
    let mut header: Vec<String> = ["type", "seed", "peak_m", "final_best_m"]
        .map(String::from)
        .to_vec();
    for who in ["peak", "final"] {
        for col in [
            "class",
            "steps",
            "passes",
            "travel_m",
            "step_travel_m",
            "slide_travel_m",
            "ended",
            "duration_s",
            "speed_m_s",
            "mean_step_m",
            "duty_factor",
        ] {
            header.push(format!("{who}_{col}"));
        }
    }
    for col in [
        "cyclic",
        "touchdowns",
        "alternation",
        "forward_strides",
        "mean_stride_m",
        "stride_cv",
        "hip_autocorrelation",
        "verdict",
        "peak_foot_moves",
        "final_foot_moves",
    ] {
        header.push(col.to_string());
    }
    let mut csv = CsvFile::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let _ = writeln!(md, "## Gait census of the runs' peak genomes\n\nEach run's peak genome replayed and its trial classified (docs/model.md section 6, gait census: `no step`, `steps` = 1-3 steps, `walk`, `step-to`, `shuffle`, `hop/run`, `slide/skip` = travel mostly without steps (sliding feet, hops shorter than a step), `other` = the physics blew up). Time up: until the fall (20 s when upright at the end). Cyclic: the detector of the paper's result 1 (docs/model.md section 6). Foot movements: each foot's forward movements of at least 0.1 m from a liftoff, counted at the next touchdown or, still in the air, at the trial's end (steps count touchdowns only). Per run, peak and final best: `gaits.csv`.\n\n| type | runs | classes | median steps | median foot movements | median time up (s) | upright at the end | cyclic runs |\n|---|---|---|---|---|---|---|---|");
    for t in types_res {
        let cs: Vec<&Census> = t.runs.iter().filter_map(|r| r.census.as_ref()).collect();
        let classes = census::class_counts(cs.iter().map(|c| c.class))
            .iter()
            .map(|(c, n)| format!("{c} {n}"))
            .collect::<Vec<_>>()
            .join(", ");
        let steps: Vec<f64> = cs.iter().map(|c| c.steps as f64).collect();
        let moves: Vec<f64> = cs.iter().map(|c| c.foot_moves as f64).collect();
        let up: Vec<f64> = cs.iter().map(|c| c.duration).collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            t.net.id,
            t.runs.len(),
            classes,
            plain_number(stats::median(&steps)),
            plain_number(stats::median(&moves)),
            f2(stats::median(&up)),
            cs.iter().filter(|c| c.upright).count(),
            t.cyclic_runs()
        );
        for r in &t.runs {
            let g = r.gait.as_ref().expect("analysed");
            let mut row = vec![
                t.net.id.to_string(),
                r.seed.to_string(),
                r.peak.fitness.to_string(),
                r.final_best.fitness.to_string(),
            ];
            for c in [&r.census, &r.final_census] {
                let c = c.as_ref().expect("analysed");
                let class = if c.reason.is_empty() {
                    c.class.to_string()
                } else {
                    format!("{} ({})", c.class, c.reason)
                };
                row.extend([
                    class,
                    c.steps.to_string(),
                    c.passes.to_string(),
                    format!("{:.3}", c.travel),
                    format!("{:.3}", c.step_travel),
                    format!("{:.3}", c.slide_travel),
                    if c.upright {
                        "upright".into()
                    } else {
                        "fell".into()
                    },
                    format!("{:.3}", c.duration),
                    format!("{:.3}", c.speed),
                    format!("{:.3}", c.mean_step),
                    format!("{:.3}", c.duty_factor),
                ]);
            }
            row.extend([
                g.cyclic.to_string(),
                g.touchdowns.to_string(),
                format!("{:.3}", g.alternation),
                format!("{:.3}", g.forward_strides),
                format!("{:.3}", g.mean_stride_m),
                format!("{:.3}", g.stride_cv),
                format!("{:.3}", g.hip_autocorrelation),
                g.verdict.clone(),
                r.census.as_ref().map_or(0, |c| c.foot_moves).to_string(),
                r.final_census
                    .as_ref()
                    .map_or(0, |c| c.foot_moves)
                    .to_string(),
            ]);
            csv.row(row);
        }
    }
    let all: Vec<&str> = types_res
        .iter()
        .flat_map(|t| {
            t.runs
                .iter()
                .filter_map(|r| r.census.as_ref().map(|c| c.class))
        })
        .collect();
    let totals = census::class_counts(all.iter().copied())
        .iter()
        .map(|(c, n)| format!("{c} {n}"))
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(md, "\nAll {} runs: {totals}.\n", all.len());
    // the paper's "bipeds that have traveled around 1 meter have typically taken around two
    // steps", under both counts (S of the calibration's L3, docs/model.md section 11)
    let runs = peak_runs(types_res);
    let (s, n) = calibration::steps_near_1m(&runs);
    let (sm, nm) = calibration::counted_near_1m(&runs, |c| c.foot_moves);
    let _ = writeln!(
        md,
        "Near 1 m (the runs whose peak lies in [0.75, 1.25] m, or [0.5, 1.5] m if fewer than 10 do): median steps {} over {n} runs counted by touchdowns, {} over {nm} runs counted by foot movements (the paper: \"bipeds that have traveled around 1 meter have typically taken around two steps\").\n",
        plain_number(s),
        plain_number(sm)
    );
    csv.write(path)
}

/// The report's first section: what evolved, in a few lines (the census classes, how many
/// champions stand at the end, when the others fell, how robust they are, how firmly the
/// verdicts hold, and our rho against the replication ceiling in words).
fn what_evolved(
    types_res: &[TypeResult],
    pr: &[principal::Judgement],
    support: &[principal::Support],
    rho_words: Option<&(String, String)>,
) -> String {
    let runs: Vec<&RunResult> = types_res.iter().flat_map(|t| &t.runs).collect();
    let censuses: Vec<&Census> = runs.iter().filter_map(|r| r.census.as_ref()).collect();
    let mut classes: Vec<(&str, usize)> = Vec::new();
    for c in &censuses {
        match classes.iter_mut().find(|(k, _)| *k == c.class) {
            Some((_, n)) => *n += 1,
            None => classes.push((c.class, 1)),
        }
    }
    classes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    let upright = censuses.iter().filter(|c| c.upright).count();
    let falls: Vec<f64> = censuses
        .iter()
        .filter(|c| !c.upright)
        .map(|c| c.duration)
        .collect();
    let robust = runs
        .iter()
        .filter(|r| r.robustness.as_ref().is_some_and(|x| x.robust()))
        .count();
    let held = pr
        .iter()
        .filter(|j| j.verdict == principal::Verdict::Holds)
        .count();
    let firm = pr
        .iter()
        .zip(support)
        .filter(|(j, s)| j.verdict == principal::Verdict::Holds && s.holds >= principal::FIRM)
        .count();
    let mut s = String::from("## What evolved\n\n");
    let walk = classes
        .iter()
        .find(|(k, _)| *k == "walk")
        .map_or(0, |c| c.1);
    let _ = writeln!(
        s,
        "- {}",
        if walk == 0 {
            "**No evolved biped walks**: no champion's gait is classed `walk` (a sustained alternating gait)."
                .to_string()
        } else {
            format!(
                "{walk} of {} champions walk (class `walk`: a sustained alternating gait).",
                censuses.len()
            )
        }
    );
    let _ = writeln!(
        s,
        "- Gaits of the {} champions (each run's peak genome; docs/model.md section 10): {}.",
        censuses.len(),
        classes
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "- {upright} of {} stand at the end of the trial; the others fell after a median {:.2} s.",
        censuses.len(),
        stats::median(&falls)
    );
    let _ = writeln!(
        s,
        "- {robust} of {} keep at least {:.0} % of their fitness under every small change of the simulation (robustness census below).",
        runs.len(),
        100.0 * robustness::ROBUST
    );
    let _ = writeln!(
        s,
        "- {held} of the paper's {} principal results hold on our data, {firm} of them with bootstrap support >= {}.",
        pr.len(),
        principal::FIRM
    );
    if let Some((p, m)) = rho_words {
        let _ = writeln!(s, "- Rank correlation with the paper: {p}; {m}.");
    }
    s.push('\n');
    s
}

/// The robustness census: robustness.csv (every run's peak genome under each change) and a
/// section of report.md (per type the median fraction kept; the extended-trial statement).
fn robustness_section(md: &mut String, path: &Path, types_res: &[TypeResult]) -> Result<()> {
    use robustness::{COLUMNS, ROBUST};
    let mut header = vec!["type", "seed", "peak_m"];
    header.extend(COLUMNS);
    header.extend(["kept", "robust", "upright_20s", "upright_40s"]);
    let mut csv = CsvFile::new(&header);
    let _ = writeln!(
        md,
        "## Robustness census\n\nEvery run's peak genome replayed under small changes of the simulation, one at a time (docs/model.md section 10): the physics step halved (dt 0.5 ms), the friction coefficient 0.7 and 0.9 (0.8 in the run), the ground twice and half as stiff. Kept: the worst of the five ratios changed fitness / fitness, floored at 0; robust: kept >= {ROBUST}. The trial extended to 40 s is reported apart (`robustness.csv` has every number).\n\n| type | runs | median kept | robust | upright at 20 s | of those, at 40 s |\n|---|---|---|---|---|---|"
    );
    let mut all = Vec::new();
    for t in types_res {
        let rs: Vec<&robustness::Robustness> = t
            .runs
            .iter()
            .filter_map(|r| r.robustness.as_ref())
            .collect();
        for (r, rb) in t.runs.iter().zip(&rs) {
            let mut row = vec![
                t.net.id.to_string(),
                r.seed.to_string(),
                rb.fitness.to_string(),
            ];
            row.extend(rb.changed.iter().map(|f| f.to_string()));
            row.push(rb.kept.map_or(String::new(), |k| format!("{k:.3}")));
            row.push(rb.robust().to_string());
            row.push(rb.upright.to_string());
            row.push(rb.upright_extended.to_string());
            csv.row(row);
            all.push((t.net.id, *rb));
        }
        let kept = robustness::median(rs.iter().filter_map(|r| r.kept).collect());
        let up: Vec<&&robustness::Robustness> = rs.iter().filter(|r| r.upright).collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            t.net.id,
            rs.len(),
            if kept.is_finite() {
                format!("{kept:.2}")
            } else {
                "-".into()
            },
            rs.iter().filter(|r| r.robust()).count(),
            up.len(),
            up.iter().filter(|r| r.upright_extended).count()
        );
    }
    let robust = all.iter().filter(|(_, r)| r.robust()).count();
    let kept_all = robustness::median(all.iter().filter_map(|(_, r)| r.kept).collect());
    let _ = writeln!(
        md,
        "\nAll {} champions: median kept {kept_all:.2}; {robust} robust.\n",
        all.len()
    );
    let (holds, evidence) = robustness::extended_statement(&all);
    let _ = writeln!(
        md,
        "**An extra statement, not one of the eleven: \"GasNets' gaits continue when the trial is extended\"** (the paper's conclusion: \"the evolved GasNets discovered more stable gaits (that continued if the trial period was extended)\"). Criterion, written before it was computed (docs/model.md section 10): at least one champion of the GasNet types 6R, 7R, 10I, 11I, 12I is upright at the end of its 20 s trial; at least half of those are still upright at 40 s; and that fraction is at least the other types' (over their champions upright at 20 s, if any). **{}.** {evidence}.\n",
        match holds {
            Some(true) => "holds",
            Some(false) => "does not hold",
            None => "cannot be judged (no GasNet champion is upright at 20 s)",
        }
    );
    csv.write(path)
}

/// The cyclic verdict and the gait census of a champion's trial (docs/model.md section 10).
pub fn analyse_trial(c: &Champion, eval: &EvalSettings) -> (Gait, Census) {
    let rep = replay(&c.genome, c.weights_key(), eval, eval.steps);
    let end = rep.end();
    let gait = cyclic::analyse(&rep.samples, end);
    let census = census::classify(
        &rep.samples,
        end,
        rep.exploded,
        rep.fitness,
        rep.duration(eval),
        rep.ended_at.is_none(),
    );
    (gait, census)
}

/// Figure 1 and Figure 2 of a type's best run (its highest-peak genome), and its network.
fn figures_for(out: &Path, name: &str, t: &TypeResult) -> Result<()> {
    let r = t.best_run();
    let (rep, title) = replay_titled(t, r);
    let samples = &rep.samples[..=rep.end()];
    let frames = frame_indices(samples.len(), 8);
    let p = crate::phenotype::decode(&r.peak.genome, &r.eval.readings, r.peak.weights_key());
    network::network_diagram(
        &out.join("figures").join(format!("{name}_network")),
        &network::NetDiagram {
            title: format!("Network of {title}"),
            p: &p,
            readings: &r.eval.readings,
        },
    )?;
    plots::joint_angles(
        &out.join("figures").join(format!("{name}_figure1")),
        samples,
        &format!("Joint angles, {title}"),
        figure_window(&frames, r.eval.model.network_dt),
    )?;
    stick_figure(out, &format!("{name}_figure2"), &rep, r, &title)
}

/// The peak genome's trial replayed, and the title its figures carry.
fn replay_titled(t: &TypeResult, r: &RunResult) -> (crate::replay::Replay, String) {
    let rep = replay(&r.peak.genome, r.peak.weights_key(), &r.eval, r.eval.steps);
    let ending = if rep.ended_at.is_some() {
        format!(", fell at {:.2} s", rep.duration(&r.eval))
    } else {
        ", upright at the end".to_string()
    };
    let title = format!(
        "{} ({}), seed {}: fitness {:.2} m{ending}",
        t.net.id, t.net.name, r.seed, r.peak.fitness
    );
    (rep, title)
}

/// Figure 2 of a replayed trial: 8 stick frames spread over the trial to its end or fall.
fn stick_figure(
    out: &Path,
    file: &str,
    rep: &crate::replay::Replay,
    r: &RunResult,
    title: &str,
) -> Result<()> {
    let samples = &rep.samples[..=rep.end()];
    let frames = frame_indices(samples.len(), 8);
    plots::stick_frames(
        &out.join("figures").join(file),
        samples,
        &frames,
        &r.eval.model,
        &format!("Stick figures, {title}"),
    )
}

/// The gallery: Figure 2 of the best run (highest peak) of each census class that occurs,
/// as `figures/gallery_<class>_figure2`; returns its Markdown.
fn gallery(out: &Path, types_res: &[TypeResult]) -> Result<String> {
    let mut best: Vec<(&'static str, &TypeResult, &RunResult)> = Vec::new();
    for t in types_res {
        for r in &t.runs {
            let Some(c) = r.census.as_ref() else { continue };
            match best.iter_mut().find(|b| b.0 == c.class) {
                Some(b) if r.peak.fitness > b.2.peak.fitness => *b = (c.class, t, r),
                Some(_) => {}
                None => best.push((c.class, t, r)),
            }
        }
    }
    best.sort_by_key(|b| census::CLASSES.iter().position(|c| *c == b.0));
    let rows = best
        .par_iter()
        .map(|(class, t, r)| {
            let file = format!("gallery_{}_figure2", class.replace([' ', '/'], "_"));
            let (rep, title) = replay_titled(t, r);
            stick_figure(out, &file, &rep, r, &format!("{class}: {title}"))?;
            // the whole trial as an animated SVG (every 4th network step: 10 frames per s)
            let animation = format!("{}_animation.svg", file.trim_end_matches("_figure2"));
            let samples = &rep.samples[..=rep.end()];
            write_atomic(
                &out.join("figures").join(&animation),
                plots::animation_svg(samples, &r.eval.model, 4, &format!("{class}: {title}")).as_bytes(),
            )?;
            let c = r.census.as_ref().expect("classified");
            Ok(format!(
                "### `{class}`: {} seed {}, {:.2} m, {} steps, {}\n\n![{class}](figures/{file}.png)\n\n![{class}, animated](figures/{animation})\n",
                t.net.id,
                r.seed,
                r.peak.fitness,
                c.steps,
                c.ending_text()
            ))
        })
        .collect::<Result<Vec<String>>>()?;
    Ok(format!(
        "## Gallery of the census classes\n\nFigure 2 of the best run (highest peak) of each class that occurs among the runs' peak genomes, and its whole trial animated.\n\n{}",
        rows.join("\n")
    ))
}

/// Figure 1's readable window: 4 s around Figure 2's frames (s).
pub fn figure_window(frames: &[usize], dt: f64) -> (f64, f64) {
    // Figure 1 shows the span of Figure 2's frames (the whole trial by default), at least 1 s
    let first = frames.first().copied().unwrap_or(0) as f64 * dt;
    let last = frames.last().copied().unwrap_or(0) as f64 * dt;
    (first, last.max(first + 1.0))
}

/// `n` frames evenly spread over all `len` samples: the trial to its end or its fall (or
/// the window a replay was asked for), so that a 20 s trial shows its last seconds too.
pub fn frame_indices(len: usize, n: usize) -> Vec<usize> {
    let span = len.max(2) - 1;
    (0..n).map(|k| k * span / (n - 1).max(1)).collect()
}
