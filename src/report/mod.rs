//! `gaswalk report`: reads every finished run of a results folder and writes Tables 1-3 with
//! the paper's values beside ours, fitness curves, Mann-Whitney U tests, Spearman rank
//! correlations with the paper, gait analysis, Figures 1-2 and the judgement of the paper's
//! eleven principal results (docs/model.md sections 6, 10).

pub mod calibration;
pub mod ceiling;
pub mod census;
mod compare;
pub mod cyclic;
mod figures;
mod gaits;
mod lead;
mod load;
mod mann_whitney;
pub mod network;
mod paper;
pub mod plots;
pub mod principal;
mod protocols;
pub mod robustness;
pub mod stats;
pub mod sweep;
mod tables;
mod verdicts;

use crate::error::{Error, Result};
use crate::files::{read_to_string, write_atomic, CsvFile};
use crate::genome::{types, NetType};
use crate::records::generations::{check_complete, parse_csv};
use crate::records::run_record::{differing_settings, read_run_record};
use crate::replay::replay;
use crate::run::{read_champion, Champion};
use crate::settings::EvalSettings;
use census::Census;
use compare::*;
use cyclic::Gait;
pub use figures::*;
use gaits::*;
use lead::*;
pub use load::*;
use mann_whitney::*;
pub use paper::*;
use rayon::prelude::*;
use serde_json::Value as Json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use tables::*;
use verdicts::*;

pub use crate::records::run_record::eval_from_run_json;

/// A constant as a person writes it: at most 9 decimals, no trailing zeros.
pub fn plain_number(v: f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    if r.is_finite() && r.abs() < 1e15 {
        format!("{r}")
    } else {
        format!("{v:e}")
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

/// The figure files of an earlier report in `dir` (names the report gives its figures: a
/// type id, `gallery_` or `best_gasnet_` first; PNG or SVG), each with its file identity.
fn own_figures(dir: &Path) -> Vec<(PathBuf, (u64, u64))> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let ours = |name: &str| {
        (name.ends_with(".png") || name.ends_with(".svg"))
            && (name.starts_with("gallery_")
                || name.starts_with("best_gasnet_")
                || name
                    .split_once('_')
                    .is_some_and(|(id, _)| types::find(id).is_ok()))
    };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| ours(&e.file_name().to_string_lossy()))
        .filter_map(|e| file_identity(&e.path()).map(|id| (e.path(), id)))
        .collect()
}

/// (device, inode) of a regular file: a file written again (atomically, a new inode) has
/// another identity.
fn file_identity(p: &Path) -> Option<(u64, u64)> {
    let m = std::fs::symlink_metadata(p).ok().filter(|m| m.is_file())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some((m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = m;
        None
    }
}

/// Remove the earlier report's figures this report did not write again (a type no longer
/// present, a census class no longer in the gallery), so that the folder holds one report.
fn remove_unwritten(earlier: Vec<(PathBuf, (u64, u64))>) {
    for (p, id) in earlier {
        if file_identity(&p) == Some(id) {
            let _ = std::fs::remove_file(&p);
        }
    }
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

/// Write the whole report; returns the path of report.md and what it found.
pub fn write_report_summary(
    results_dir: &Path,
    out: &Path,
    figures: bool,
    compare: Option<&Path>,
    allow_mixed: bool,
) -> Result<(PathBuf, Summary)> {
    // the optional tables of an earlier report, removed below unless written again
    let earlier_tables: Vec<(PathBuf, (u64, u64))> =
        ["comparison.csv", "protocols.csv", "varied_trials.csv"]
            .iter()
            .map(|f| out.join(f))
            .filter_map(|p| file_identity(&p).map(|id| (p, id)))
            .collect();
    let (mut types_res, mut complaints) = load(results_dir)?;
    if !allow_mixed {
        check_one_experiment(&types_res)?;
    }
    // the folder to compare with is read before anything is written: a bad --compare
    // leaves no report behind
    let other = compare.map(|d| load(d).map(|r| (d, r))).transpose()?;
    analyse_runs(&mut types_res);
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
    crate::files::create_dir(out)?;
    // what a killed report left half-written (figures are renamed into place when complete)
    crate::files::remove_temporaries(out);
    crate::files::remove_temporaries(&out.join("figures"));
    let mut md = String::new();
    // "What evolved" goes at lead_at once everything it sums up is computed
    let lead_at = header(&mut md, results_dir, &types_res, &complaints, allow_mixed);
    // ---- Tables 1-3 and the rank correlations with the paper ----
    let comparison = tables_1_to_3(&mut md, out, &types_res)?;

    // ---- Mann-Whitney U ----
    mann_whitney_section(&mut md, out, &types_res)?;

    // ---- gaits: the census and the cyclic detector ----
    census_section(&mut md, &out.join("gaits.csv"), &types_res)?;
    if protocols::is_varied(&types_res) {
        protocols::varied_section(&mut md, &out.join("varied_trials.csv"), &types_res)?;
    }
    robustness_section(&mut md, &out.join("robustness.csv"), &types_res)?;

    // ---- principal results ----
    let (pr, support) = principal_section(&mut md, out, &types_res)?;

    // ---- another results folder (e.g. the other batching mode) ----
    if let Some((other_dir, (mut other, mut other_complaints))) = other {
        if protocols::protocols_differ_only(&types_res, &other) {
            // the same experiment under the other protocol: both analysed in full
            analyse_runs(&mut other);
            drop_unreproduced(&mut other, &mut other_complaints);
        }
        for c in &other_complaints {
            crate::say!("warning: {c}");
        }
        if protocols::protocols_differ_only(&types_res, &other) {
            protocols::protocols_section(
                &mut md,
                &out.join("protocols.csv"),
                &types_res,
                other_dir,
                &other,
            )?;
        } else {
            compare_section(
                &mut md,
                &out.join("comparison.csv"),
                results_dir,
                &types_res,
                other_dir,
                &other,
            )?;
        }
    }

    // ---- figures ----
    if figures {
        let earlier = own_figures(&out.join("figures"));
        figures_section(&mut md, out, &types_res)?;
        remove_unwritten(earlier);
    }
    md.insert_str(
        lead_at,
        &what_evolved(
            &types_res,
            &pr,
            &support,
            comparison
                .correlation
                .enough_types
                .then_some(&comparison.correlation.rho_words),
        ),
    );
    remove_unwritten(earlier_tables);
    let path = out.join("report.md");
    write_atomic(&path, md.as_bytes())?;
    let summary = Summary::of(&types_res, comparison, &pr, &support);
    Ok((path, summary))
}

impl Summary {
    /// What a report found, from its parts.
    fn of(
        types_res: &[TypeResult],
        c: Comparison,
        pr: &[principal::Judgement],
        support: &[principal::Support],
    ) -> Summary {
        let total_runs: usize = types_res.iter().map(|t| t.runs.len()).sum();
        let best = types_res
            .iter()
            .map(|t| t.best_run())
            .max_by(|a, b| a.peak.fitness.total_cmp(&b.peak.fitness))
            .expect("a run");
        let cyclic: usize = types_res.iter().map(|t| t.cyclic_runs()).sum();
        Summary {
            runs: total_runs,
            types: types_res.len(),
            peak_max: c.peaks.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            peak_median: stats::median(&c.peaks),
            mean_median: stats::median(&c.means),
            per_type: types_res
                .iter()
                .map(|t| (t.net.id, t.peak(), t.mean(), t.finals()))
                .collect(),
            rho_peak: c.correlation.rho_peak,
            rho_mean: c.correlation.rho_mean,
            ceiling: c.correlation.ceiling,
            own_range: c.correlation.own_range,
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
            peak_runs: peak_runs(types_res),
        }
    }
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
