//! Every run's peak genome with its census (what the calibration's L3 and the census
//! fractions read), and the paper's "bipeds that have traveled around 1 meter have typically
//! taken around two steps" counted on them (S, docs/model.md section 11).

use crate::genome::types;
use crate::report::census::Census;
use crate::report::load::TypeResult;

/// m: the closed band of peaks whose steps S counts, and the wider band used when fewer
/// than [`S_MIN_RUNS`] runs lie in the first.
pub const S_BAND: (f64, f64) = (0.75, 1.25);
pub const S_WIDE_BAND: (f64, f64) = (0.5, 1.5);
pub const S_MIN_RUNS: usize = 10;
/// S below this counts as this (and S is this when no run lies in the wider band).
pub const S_FLOOR: f64 = 0.5;

/// One run's peak genome as L3 reads it.
#[derive(Clone, Debug)]
pub struct PeakRun {
    /// Position of the run's type in Table 1 (0 = 1R).
    pub type_order: usize,
    pub type_id: &'static str,
    pub seed: u64,
    /// m: the run's peak fitness.
    pub peak: f64,
    /// The census of the peak genome's trial.
    pub census: Census,
}

/// Every run's peak genome with its census, as the calibration's terms read them.
pub fn peak_runs(types_res: &[TypeResult]) -> Vec<PeakRun> {
    types_res
        .iter()
        .flat_map(|t| {
            let order = types::all()
                .iter()
                .position(|n| n.id == t.net.id)
                .unwrap_or(0);
            t.runs.iter().map(move |r| PeakRun {
                type_order: order,
                type_id: t.net.id,
                seed: r.seed,
                peak: r.peak.fitness,
                census: r.census.clone().expect("analysed"),
            })
        })
        .collect()
}

/// S: the median number of steps of the peak genomes whose peak lies in [`S_BAND`] (in
/// [`S_WIDE_BAND`] if fewer than [`S_MIN_RUNS`] lie there), floored at [`S_FLOOR`].
pub fn steps_near_1m(runs: &[PeakRun]) -> (f64, usize) {
    counted_near_1m(runs, |c| c.steps)
}

/// [`steps_near_1m`] with each run's steps counted by `count`.
pub fn counted_near_1m(runs: &[PeakRun], count: impl Fn(&Census) -> usize) -> (f64, usize) {
    let within = |band: (f64, f64)| -> Vec<f64> {
        runs.iter()
            .filter(|r| r.peak >= band.0 && r.peak <= band.1)
            .map(|r| count(&r.census) as f64)
            .collect()
    };
    let mut steps = within(S_BAND);
    if steps.len() < S_MIN_RUNS {
        steps = within(S_WIDE_BAND);
    }
    if steps.is_empty() {
        return (S_FLOOR, 0);
    }
    (
        crate::report::stats::median(&steps).max(S_FLOOR),
        steps.len(),
    )
}
