//! What a report found, in the few numbers a sweep compares across its variants
//! (`sweep.md`, the calibration's losses).

use crate::report::ceiling;
use crate::report::findings::Findings;
use crate::report::peaks::{peak_runs, PeakRun};
use crate::report::principal;
use crate::report::stats;

/// What a report found, for the sweep table (`sweep.md`).
pub struct Summary {
    pub runs: usize,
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
    pub peak_runs: Vec<PeakRun>,
    /// How the study is not the paper's design (empty: it is); then the comparisons with the
    /// paper cannot be judged on it.
    pub design_gaps: Vec<String>,
}

impl Summary {
    /// What a report found, from its parts.
    pub(super) fn of(f: &Findings) -> Summary {
        let (types_res, c) = (&f.runs, &f.tables);
        let (pr, support) = (&f.principal, &f.support);
        let total_runs: usize = types_res.iter().map(|t| t.runs.len()).sum();
        let best = types_res
            .iter()
            .map(|t| t.best_run())
            .max_by(|a, b| a.peak.fitness.total_cmp(&b.peak.fitness))
            .expect("a run");
        let cyclic: usize = types_res.iter().map(|t| t.cyclic_runs()).sum();
        Summary {
            runs: total_runs,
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
            robust: f.robustness.robust,
            median_kept: f.robustness.median_kept,
            best_speed: best.census.as_ref().map_or(f64::NAN, |c| c.speed),
            best_stride: best.gait.as_ref().map_or(f64::NAN, |g| g.mean_stride_m),
            cyclic_fraction: cyclic as f64 / total_runs as f64,
            peak_runs: peak_runs(types_res),
            design_gaps: super::lead::design_gaps(types_res),
        }
    }
}
