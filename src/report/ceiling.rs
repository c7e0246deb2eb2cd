//! The two ranges reported beside our Spearman correlations with the paper (docs/model.md
//! section 11): the replication ceiling, what an exact replication of the paper would be
//! expected to give (a parametric bootstrap of the paper's own tables), and our own sampling
//! range (a bootstrap of our study's runs).
//!
//! The replication ceiling:
//! Model, per type t with the paper's Table 2 peak P_t and SD S_t and Table 3 mean M_t:
//! - each of 10 runs has a final best F ~ Normal(M_t, S_t) and a peak ~ Normal(mu_t, S_t),
//!   with mu_t = P_t - S_t e10, e10 = 1.538753 the expected maximum of 10 standard normals,
//!   so that the expected Table 2 peak (the maximum of the 10 peaks) is P_t;
//! - a replicate's Table 2 peak is the maximum of its 10 peaks, its Table 3 mean the mean of
//!   its 10 final bests;
//! - rho = Spearman of the replicate's 14 values with the paper's 14.
//!
//! 10,000 replicates from a fixed stream; the median and the 5-95 % range are reported.
//!
//! Our own range: per replicate, each type's runs are resampled with replacement (as many
//! draws as it has runs), its Table 2 peak recomputed as the maximum of the drawn runs' peaks
//! and its Table 3 mean as the mean of their final bests; rho against the paper's values.
//! 2,000 replicates from a fixed stream; median and 5-95 %.

use super::stats::spearman;
use crate::rng::{Purpose, Stream};

/// Expected maximum of 10 independent standard normal draws.
pub const E_MAX_10: f64 = 1.538_752_730_1;
pub const REPLICATES: usize = 10_000;
pub const RUNS: usize = 10;
/// Replicates of our own sampling range.
pub const OWN_REPLICATES: usize = 2_000;

/// Median and 5-95 % range of a bootstrapped correlation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ceiling {
    pub median: f64,
    pub p05: f64,
    pub p95: f64,
}

impl Ceiling {
    pub fn text(&self) -> String {
        if !self.median.is_finite() {
            return "not computed".into();
        }
        format!(
            "{:.2} (5-95 %: {:.2} to {:.2})",
            self.median, self.p05, self.p95
        )
    }
}

impl Ceiling {
    /// Do the two 5-95 % ranges overlap?
    pub fn overlaps(&self, other: &Ceiling) -> bool {
        self.p95 >= other.p05 && other.p95 >= self.p05
    }
}

/// Our range beside the ceiling, in words: whether it reaches it, and what that means.
pub fn in_words(table: &str, ours: &Ceiling, ceiling: &Ceiling) -> String {
    if !ours.median.is_finite() || !ceiling.median.is_finite() {
        return format!("{table}: not computed");
    }
    if ours.overlaps(ceiling) {
        format!(
            "{table}: our range ({:.2} to {:.2}) reaches the ceiling's ({:.2} to {:.2}), so an exact replication could have given our ranks",
            ours.p05, ours.p95, ceiling.p05, ceiling.p95
        )
    } else {
        format!(
            "{table}: our range ({:.2} to {:.2}) does not reach the ceiling's ({:.2} to {:.2}), so our study and an exact replication of the paper are unlikely to be the same experiment",
            ours.p05, ours.p95, ceiling.p05, ceiling.p95
        )
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

pub fn summarise(mut v: Vec<f64>) -> Ceiling {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        // too few types for a rank correlation (or every replicate tied): nothing to report
        return Ceiling {
            median: f64::NAN,
            p05: f64::NAN,
            p95: f64::NAN,
        };
    }
    Ceiling {
        median: quantile(&v, 0.5),
        p05: quantile(&v, 0.05),
        p95: quantile(&v, 0.95),
    }
}

/// The ceiling for Table 2 peaks and Table 3 means, given the paper's (peak, SD, mean) of
/// the types compared (in any order).
pub fn replication_ceiling(paper: &[(f64, f64, f64)]) -> (Ceiling, Ceiling) {
    let peaks: Vec<f64> = paper.iter().map(|p| p.0).collect();
    let means: Vec<f64> = paper.iter().map(|p| p.2).collect();
    let mut rho_peak = Vec::with_capacity(REPLICATES);
    let mut rho_mean = Vec::with_capacity(REPLICATES);
    for k in 0..REPLICATES {
        let mut rng = Stream::new("replication-ceiling", 0, Purpose::Tournament, k as u64);
        let mut rep_peak = Vec::with_capacity(paper.len());
        let mut rep_mean = Vec::with_capacity(paper.len());
        for &(peak, sd, mean) in paper {
            let mu = peak - sd * E_MAX_10;
            let best = (0..RUNS)
                .map(|_| mu + sd * rng.normal())
                .fold(f64::NEG_INFINITY, f64::max);
            let avg = (0..RUNS).map(|_| mean + sd * rng.normal()).sum::<f64>() / RUNS as f64;
            rep_peak.push(best);
            rep_mean.push(avg);
        }
        rho_peak.push(spearman(&rep_peak, &peaks));
        rho_mean.push(spearman(&rep_mean, &means));
    }
    (summarise(rho_peak), summarise(rho_mean))
}

/// Our own sampling range of the two correlations: per type, the (peak, final best) of each
/// of its runs, and the paper's (Table 2 peak, Table 3 mean) of the same types.
pub fn own_range(runs: &[Vec<(f64, f64)>], paper: &[(f64, f64)]) -> (Ceiling, Ceiling) {
    let peaks: Vec<f64> = paper.iter().map(|p| p.0).collect();
    let means: Vec<f64> = paper.iter().map(|p| p.1).collect();
    let mut rho_peak = Vec::with_capacity(OWN_REPLICATES);
    let mut rho_mean = Vec::with_capacity(OWN_REPLICATES);
    for k in 0..OWN_REPLICATES {
        let mut rng = Stream::new("own-sampling-range", 0, Purpose::Tournament, k as u64);
        let mut rep_peak = Vec::with_capacity(runs.len());
        let mut rep_mean = Vec::with_capacity(runs.len());
        for t in runs {
            let draws: Vec<&(f64, f64)> = (0..t.len()).map(|_| &t[rng.below(t.len())]).collect();
            rep_peak.push(draws.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max));
            rep_mean.push(draws.iter().map(|r| r.1).sum::<f64>() / draws.len() as f64);
        }
        rho_peak.push(spearman(&rep_peak, &peaks));
        rho_mean.push(spearman(&rep_mean, &means));
    }
    (summarise(rho_peak), summarise(rho_mean))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expected_maximum_of_ten_normals() {
        let mut rng = Stream::new("test", 1, Purpose::Tournament, 0);
        let n = 200_000;
        let mean = (0..n)
            .map(|_| {
                (0..10)
                    .map(|_| rng.normal())
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - E_MAX_10).abs() < 0.01, "{mean}");
    }

    #[test]
    fn noiseless_tables_replicate_perfectly_and_noise_lowers_the_ceiling() {
        let exact: Vec<(f64, f64, f64)> = (0..14).map(|i| (i as f64, 0.0, i as f64)).collect();
        let (p, m) = replication_ceiling(&exact);
        assert_eq!((p.median, m.median), (1.0, 1.0));
        let noisy: Vec<(f64, f64, f64)> = (0..14)
            .map(|i| (i as f64 * 0.1, 1.0, i as f64 * 0.1))
            .collect();
        let (p, m) = replication_ceiling(&noisy);
        assert!(p.median < 0.9 && m.median < 0.9, "{p:?} {m:?}");
        assert!(p.p05 < p.median && p.median < p.p95);
    }

    #[test]
    fn own_range_is_a_point_without_spread_and_widens_with_it() {
        let paper: Vec<(f64, f64)> = (0..14).map(|i| (i as f64, i as f64)).collect();
        let same: Vec<Vec<(f64, f64)>> = (0..14).map(|i| vec![(i as f64, i as f64); 10]).collect();
        let (p, m) = own_range(&same, &paper);
        assert_eq!((p.p05, p.p95, m.p05, m.p95), (1.0, 1.0, 1.0, 1.0));
        let spread: Vec<Vec<(f64, f64)>> = (0..14)
            .map(|i| {
                (0..10)
                    .map(|k| {
                        (
                            0.1 * i as f64 + k as f64 * 0.3,
                            0.1 * i as f64 + k as f64 * 0.3,
                        )
                    })
                    .collect()
            })
            .collect();
        let (p, m) = own_range(&spread, &paper);
        assert!(
            p.p05 < p.p95 && m.p05 < m.p95 && m.p95 <= 1.0,
            "{p:?} {m:?}"
        );
    }

    #[test]
    fn one_type_gives_no_range_and_no_panic() {
        let (p, m) = replication_ceiling(&[(1.0, 0.1, 0.5)]);
        assert_eq!(
            (p.text(), m.text()),
            ("not computed".to_string(), "not computed".to_string())
        );
        let (p, _) = own_range(&[vec![(1.0, 0.5); 3]], &[(1.0, 0.5)]);
        assert_eq!(p.text(), "not computed");
    }
}
