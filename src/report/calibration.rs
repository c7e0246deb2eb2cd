//! The calibration's losses and choice rules (docs/model.md section 11): version 2's loss on
//! three scale figures, and version 3's loss L3 on every published walking figure (the
//! sorted Table 2 peaks and Table 3 means, the steps of the ~1 m runs, how long the two best
//! runs stayed up). Fixed before any study of the calibration they judge was run.

use super::peaks::{counted_near_1m, steps_near_1m, PeakRun};
use super::summary::Summary;
use crate::sweep::Variant;

/// Values below this count as this in both losses (m).
pub const LOSS_FLOOR: f64 = 0.01;
/// Losses within this of the lowest are a tie, won by the stronger actuator.
pub const LOSS_TIE: f64 = 0.05;

// ---- version 2 ----

/// Version 2's scale figures of the paper: best Table 2 peak, median Table 2 peak, median
/// Table 3 mean (m).
pub const PAPER_SCALE: [f64; 3] = [2.63, 1.23, 0.91];

/// Version 2's three terms |ln(ours / paper's)|.
pub fn loss_terms(s: &Summary) -> [f64; 3] {
    let ours = [s.peak_max, s.peak_median, s.mean_median];
    std::array::from_fn(|k| (ours[k].max(LOSS_FLOOR) / PAPER_SCALE[k]).ln().abs())
}

/// Version 2's loss L.
pub fn loss(s: &Summary) -> f64 {
    loss_terms(s).iter().sum()
}

/// The actuator of a variant: (torque limit, stiffness, damping) of the hips (the knees are
/// set alike in every calibration).
pub fn actuator(v: &Variant) -> (f64, f64, f64) {
    let m = &v.settings.eval.model;
    (m.hip_torque_limit, m.hip_stiffness, m.hip_damping)
}

/// Among the candidates within [`LOSS_TIE`] of the lowest loss, the greatest by `order`.
fn within_tie_best<'a>(
    rows: &[(&'a Variant, f64)],
    order: impl Fn(&Variant, &Variant) -> std::cmp::Ordering,
) -> Option<&'a Variant> {
    let best = rows.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    rows.iter()
        .filter(|r| r.1 <= best + LOSS_TIE)
        .max_by(|a, b| order(a.0, b.0))
        .map(|r| r.0)
}

/// Version 2's rule among the candidates with complete studies: the lowest loss; within
/// [`LOSS_TIE`] of it, the stronger actuator (higher torque limit, then higher stiffness).
pub fn choose<'a>(rows: &[(&'a Variant, f64)]) -> Option<&'a Variant> {
    within_tie_best(rows, |a, b| {
        let (sa, sb) = (actuator(a), actuator(b));
        sa.0.total_cmp(&sb.0).then(sa.1.total_cmp(&sb.1))
    })
}

// ---- version 3 ----

/// The paper's Table 2 peaks, sorted from the highest (m).
pub const PAPER_PEAKS_SORTED: [f64; 14] = [
    2.63, 2.62, 1.63, 1.31, 1.27, 1.25, 1.24, 1.22, 1.18, 1.06, 0.98, 0.72, 0.53, 0.24,
];
/// The paper's Table 3 means, sorted from the highest (m).
pub const PAPER_MEANS_SORTED: [f64; 14] = [
    1.13, 1.11, 0.97, 0.95, 0.94, 0.92, 0.92, 0.90, 0.90, 0.61, 0.57, 0.47, 0.35, 0.23,
];
/// "bipeds that have traveled around 1 meter have typically taken around two steps".
pub const PAPER_STEPS_AT_1M: f64 = 2.0;
/// s: the paper's two best walkers walked for about 20 and 10 s.
pub const PAPER_BEST_DURATION: f64 = 15.0;
/// L3 and its terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct L3 {
    /// (1/14) sum |ln(P_(i) / P*_(i))|.
    pub peaks: f64,
    /// (1/14) sum |ln(M_(i) / M*_(i))|.
    pub means: f64,
    /// |ln(S / 2)|.
    pub steps: f64,
    /// |ln(D / 15)|.
    pub duration: f64,
    /// S: median steps of the peak genomes near 1 m, and how many runs it is over.
    pub s: f64,
    pub s_runs: usize,
    /// D: mean duration (s) of the best runs of the two types with the highest peaks.
    pub d: f64,
    /// S counted by foot movements instead of touchdowns (`Census::foot_moves`), and its
    /// runs: a reading reported beside the frozen one, never used to choose.
    pub s_moves: f64,
    pub s_moves_runs: usize,
}

impl L3 {
    pub fn total(&self) -> f64 {
        self.peaks + self.means + self.steps + self.duration
    }
    /// The loss without its duration term (the choice the sweep report gives beside).
    pub fn without_duration(&self) -> f64 {
        self.peaks + self.means + self.steps
    }
    /// The loss with S counted by foot movements (reported beside, never used to choose).
    pub fn with_foot_moves(&self) -> f64 {
        self.peaks + self.means + (self.s_moves / PAPER_STEPS_AT_1M).ln().abs() + self.duration
    }
}

/// Mean |ln(ours / paper's)| of two lists sorted from the highest (ours floored).
fn sorted_term(ours: &[f64], paper: &[f64; 14]) -> f64 {
    let mut o = ours.to_vec();
    o.sort_by(|a, b| b.total_cmp(a));
    o.iter()
        .zip(paper)
        .map(|(x, p)| (x.max(LOSS_FLOOR) / p).ln().abs())
        .sum::<f64>()
        / paper.len() as f64
}

/// The best run of each type (the highest peak; a tie to the lower seed), then the two
/// types with the highest of those peaks (a tie to the earlier type of Table 1).
pub fn two_best(runs: &[PeakRun]) -> Vec<&PeakRun> {
    let mut best: Vec<&PeakRun> = Vec::new();
    for r in runs {
        match best.iter_mut().find(|b| b.type_order == r.type_order) {
            Some(b) => {
                if r.peak > b.peak || (r.peak == b.peak && r.seed < b.seed) {
                    *b = r;
                }
            }
            None => best.push(r),
        }
    }
    best.sort_by(|a, b| {
        b.peak
            .total_cmp(&a.peak)
            .then(a.type_order.cmp(&b.type_order))
    });
    best.truncate(2);
    best
}

/// L3 of a study: the Table 2 peaks and Table 3 means of its 14 types and every run's peak
/// genome. None unless all 14 types are present.
pub fn l3(peaks: &[f64], means: &[f64], runs: &[PeakRun]) -> Option<L3> {
    if peaks.len() != 14 || means.len() != 14 {
        return None;
    }
    let (s, s_runs) = steps_near_1m(runs);
    let (s_moves, s_moves_runs) = counted_near_1m(runs, |c| c.foot_moves);
    let best = two_best(runs);
    let d = best.iter().map(|r| r.census.duration).sum::<f64>() / best.len().max(1) as f64;
    Some(L3 {
        peaks: sorted_term(peaks, &PAPER_PEAKS_SORTED),
        means: sorted_term(means, &PAPER_MEANS_SORTED),
        steps: (s / PAPER_STEPS_AT_1M).ln().abs(),
        duration: (d.max(1e-9) / PAPER_BEST_DURATION).ln().abs(),
        s,
        s_runs,
        d,
        s_moves,
        s_moves_runs,
    })
}

/// Version 3's rule among the candidates with complete studies: those whose loss is at most
/// the lowest + [`LOSS_TIE`]; among them the stronger actuator (higher torque limit), then
/// the faster servo (lower damping).
pub fn choose_v3<'a>(rows: &[(&'a Variant, f64)]) -> Option<&'a Variant> {
    within_tie_best(rows, |a, b| {
        let (sa, sb) = (actuator(a), actuator(b));
        sa.0.total_cmp(&sb.0).then(sb.2.total_cmp(&sa.2))
    })
}

/// The midpoint candidates of version 2's second round around `chosen`, with their losses,
/// when that round has been run: the nearest candidate on each side of it (same stiffness)
/// is the midpoint of `chosen` and the next one. Conservative: None (the report then says the
/// round is still asked for) when a side is missing or its neighbour is no such midpoint, and
/// when the best is itself one of the midpoints. With version 2's grid (40, 60, 80, 100, 150,
/// unlimited) no grid point passes before its round has been run.
pub fn midpoints_run(chosen: &Variant, rows: &[(&Variant, f64)]) -> Option<Vec<String>> {
    let (tau, k, _) = actuator(chosen);
    let mut same_k: Vec<(f64, &Variant, f64)> = rows
        .iter()
        .filter(|r| actuator(r.0).1 == k)
        .map(|r| (actuator(r.0).0, r.0, r.1))
        .collect();
    same_k.sort_by(|a, b| a.0.total_cmp(&b.0));
    let at = same_k.iter().position(|r| r.0 == tau)?;
    let is_mid = |m: usize, a: usize, b: usize| (same_k[a].0 + same_k[b].0) == 2.0 * same_k[m].0;
    let name = |m: usize| format!("{} (L = {:.3})", same_k[m].1.name, same_k[m].2);
    let below = at >= 2 && is_mid(at - 1, at, at - 2);
    let above = at + 2 < same_k.len() && is_mid(at + 1, at, at + 2);
    // both sides required: at the end of an evenly spaced grid the grid's own next point
    // looks like a midpoint (40, 60, 80: 60 is the midpoint of 40 and 80)
    if below && above {
        return Some(vec![name(at - 1), name(at + 1)]);
    }
    // A best that is itself one of the added midpoints cannot be told from a grid point by
    // the values alone (80 is also the midpoint of the grid's 60 and 100): no claim then.
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::census::Census;
    use crate::report::peaks::S_FLOOR;
    use crate::settings::Settings;
    use crate::sweep::Variant;

    fn variant(tau: f64, k: f64) -> Variant {
        let mut settings = Settings::default();
        settings.eval.model.hip_torque_limit = tau;
        settings.eval.model.hip_stiffness = k;
        Variant {
            name: format!("t{tau}-k{k}"),
            settings,
            own: toml::Table::new(),
            candidate: true,
        }
    }

    /// The grid 40, 60, 80, 100 at k = 300 with the best at 80: the round counts as run once
    /// both 70 and 90 are in, not with one, and not before (80 is the grid's own midpoint of
    /// 60 and 100); never at the end of a grid or for a best that is itself a midpoint.
    #[test]
    fn the_midpoint_round_is_recognised() {
        let grid: Vec<Variant> = [40.0, 60.0, 80.0, 100.0, 70.0, 90.0]
            .iter()
            .map(|&t| variant(t, 300.0))
            .chain([variant(80.0, 150.0)])
            .collect();
        let rows = |taus: &[f64]| -> Vec<(&Variant, f64)> {
            grid.iter()
                .filter(|v| {
                    v.settings.eval.model.hip_stiffness != 300.0
                        || taus.contains(&v.settings.eval.model.hip_torque_limit)
                })
                .map(|v| (v, 1.0))
                .collect()
        };
        let best80 = &grid[2];
        assert_eq!(
            midpoints_run(best80, &rows(&[40.0, 60.0, 80.0, 100.0])),
            None
        );
        assert_eq!(
            midpoints_run(best80, &rows(&[40.0, 60.0, 70.0, 80.0, 100.0])),
            None
        );
        let both = midpoints_run(best80, &rows(&[40.0, 60.0, 70.0, 80.0, 90.0, 100.0]))
            .expect("round run");
        assert_eq!(both.len(), 2, "{both:?}");
        assert!(both[0].starts_with("t70-k300") && both[1].starts_with("t90-k300"));
        // 70 chosen after the round: not recognised (no claim of finality is made)
        let best70 = &grid[4];
        assert_eq!(
            midpoints_run(best70, &rows(&[40.0, 60.0, 70.0, 80.0, 90.0, 100.0])),
            None
        );
        // the best at the end of the grid: no claim (its grid neighbour looks like a midpoint)
        let best100 = &grid[3];
        assert_eq!(
            midpoints_run(best100, &rows(&[40.0, 60.0, 80.0, 100.0])),
            None
        );
        // version 2's own grid, before any midpoint: no best passes
        let spec = [40.0, 60.0, 80.0, 100.0, 150.0, 1e9];
        let spec_grid: Vec<Variant> = spec.iter().map(|&t| variant(t, 300.0)).collect();
        let spec_rows: Vec<(&Variant, f64)> = spec_grid.iter().map(|v| (v, 1.0)).collect();
        for best in &spec_grid {
            assert_eq!(midpoints_run(best, &spec_rows), None, "{}", best.name);
        }
    }

    fn census(steps: usize, duration: f64) -> Census {
        Census {
            fitness: 0.0,
            foot_moves: steps,
            class: "steps",
            reason: String::new(),
            steps,
            passes: 0,
            travel: 0.0,
            step_travel: 0.0,
            slide_travel: 0.0,
            duration,
            upright: duration >= 20.0,
            speed: 0.0,
            mean_step: 0.0,
            duty_factor: 1.0,
        }
    }

    fn run(type_order: usize, seed: u64, peak: f64, steps: usize, duration: f64) -> PeakRun {
        PeakRun {
            type_order,
            type_id: "x",
            seed,
            peak,
            census: census(steps, duration),
        }
    }

    /// L3 worked by hand: the paper's own tables give 0 + 0; S = 2 and D = 15 give 0.
    #[test]
    fn l3_is_zero_on_the_papers_figures_and_each_term_moves_alone() {
        let mut runs = Vec::new();
        // ten runs near 1 m with 1, 2, 2, 2, 2, 3, 3, 3, 3, 3 steps: median (2 + 3) / 2 = 2.5
        for (k, steps) in [1, 2, 2, 2, 2, 3, 3, 3, 3, 3].into_iter().enumerate() {
            runs.push(run(k, 0, 0.75 + 0.05 * k as f64, steps, 3.0));
        }
        // the two best: types 12 and 13, up 20 s and 10 s
        runs.push(run(12, 0, 2.63, 30, 20.0));
        runs.push(run(13, 0, 2.62, 12, 10.0));
        let x = l3(&PAPER_PEAKS_SORTED, &PAPER_MEANS_SORTED, &runs).unwrap();
        assert_eq!((x.peaks, x.means), (0.0, 0.0));
        assert_eq!((x.s, x.s_runs), (2.5, 10));
        assert!((x.steps - (2.5f64 / 2.0).ln()).abs() < 1e-12);
        assert_eq!(x.d, 15.0);
        assert_eq!(x.duration, 0.0);
        // our peaks twice the paper's, in any order: (1/14) * 14 ln 2
        let mut doubled: Vec<f64> = PAPER_PEAKS_SORTED.iter().map(|p| 2.0 * p).collect();
        doubled.reverse();
        let y = l3(&doubled, &PAPER_MEANS_SORTED, &runs).unwrap();
        assert!((y.peaks - 2f64.ln()).abs() < 1e-12);
        // a value below 0.01 m counts as 0.01 m
        let mut zero = PAPER_MEANS_SORTED.to_vec();
        zero[13] = -0.5;
        let z = l3(&PAPER_PEAKS_SORTED, &zero, &runs).unwrap();
        assert!((z.means - (0.23f64 / 0.01).ln() / 14.0).abs() < 1e-12);
        assert!((x.total() - x.without_duration() - x.duration).abs() < 1e-15);
        // not 14 types: no L3
        assert!(l3(&PAPER_PEAKS_SORTED[..13], &PAPER_MEANS_SORTED, &runs).is_none());
    }

    #[test]
    fn s_widens_its_band_floors_and_d_breaks_ties() {
        // 9 runs in [0.75, 1.25] with 1 step, one at 1.4 m with 7: the wider band holds 10
        let mut runs: Vec<PeakRun> = (0..9).map(|k| run(k, 0, 1.0, 1, 2.0)).collect();
        runs.push(run(9, 0, 1.4, 7, 2.0));
        assert_eq!(steps_near_1m(&runs), (1.0, 10));
        // the bands are closed at both ends
        let edge: Vec<PeakRun> = (0..10)
            .map(|k| run(k, 0, if k % 2 == 0 { 0.75 } else { 1.25 }, 0, 2.0))
            .collect();
        assert_eq!(
            steps_near_1m(&edge),
            (S_FLOOR, 10),
            "0 steps floored at 0.5"
        );
        assert_eq!(
            steps_near_1m(&[run(0, 0, 3.0, 9, 2.0)]),
            (S_FLOOR, 0),
            "nobody near 1 m"
        );
        // D: a tie of peaks between types goes to the earlier type; within a type the lower seed
        let tie = vec![
            run(5, 1, 2.0, 4, 4.0),
            run(5, 0, 2.0, 4, 6.0),
            run(3, 0, 2.0, 4, 8.0),
            run(9, 0, 1.0, 4, 20.0),
        ];
        let best = two_best(&tie);
        assert_eq!(
            best.iter()
                .map(|r| (r.type_order, r.seed))
                .collect::<Vec<_>>(),
            vec![(3, 0), (5, 0)]
        );
    }

    fn actuator_variant(tau: f64, c: f64) -> Variant {
        let mut v = variant(tau, 300.0);
        v.settings.eval.model.hip_damping = c;
        v.name = format!("t{tau}-c{c}");
        v
    }

    /// Version 3's rule: within 0.05 of the lowest, the higher torque limit, then the lower damping.
    #[test]
    fn the_v3_rule_prefers_strength_then_speed_within_the_tie() {
        let vs = [
            actuator_variant(80.0, 20.0),
            actuator_variant(150.0, 45.0),
            actuator_variant(150.0, 30.0),
            actuator_variant(200.0, 20.0),
        ];
        let rows = |l: [f64; 4]| -> Vec<(&Variant, f64)> { vs.iter().zip(l).collect() };
        assert_eq!(
            choose_v3(&rows([1.0, 1.04, 1.05, 1.0500001])).unwrap().name,
            "t150-c30"
        );
        assert_eq!(
            choose_v3(&rows([1.0, 1.06, 1.06, 1.2])).unwrap().name,
            "t80-c20"
        );
        assert_eq!(
            choose_v3(&rows([1.2, 1.0, 1.01, 1.3])).unwrap().name,
            "t150-c30"
        );
        assert!(choose_v3(&[]).is_none());
    }
}
