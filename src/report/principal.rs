//! The paper's eleven principal results (its section 5.1) as testable statements on our data,
//! judged by the criteria of docs/model.md section 10. "Holds" needs every part true; a statement about a type
//! with no finished runs "cannot be judged".

use super::load::TypeResult;
use super::stats::mann_whitney;
use crate::genome::types::NetType;
use crate::rng::{Purpose, Stream};
use rayon::prelude::*;
use std::fmt::Write;

/// Bootstrap replicates of a verdict's support (docs/model.md section 10, "Support"): the
/// resampling of our own rho range, with its count.
pub const SUPPORT_REPLICATES: usize = super::ceiling::OWN_REPLICATES;
/// A result "holds firmly" when it holds in at least this fraction of the replicates.
pub const FIRM: f64 = 0.8;

/// What a verdict reads of one run: its peak, its final best, whether its peak gait is
/// cyclic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOutcome {
    pub seed: u64,
    pub peak: f64,
    pub final_best: f64,
    pub cyclic: bool,
}

/// The runs of one type as the verdicts read them (cheap to resample).
#[derive(Clone, Debug)]
pub struct TypeOutcomes {
    pub net: &'static NetType,
    pub runs: Vec<RunOutcome>,
}

impl TypeOutcomes {
    pub fn of(t: &TypeResult) -> TypeOutcomes {
        TypeOutcomes {
            net: t.net,
            runs: t
                .runs
                .iter()
                .map(|r| RunOutcome {
                    seed: r.seed,
                    peak: r.peak.fitness,
                    final_best: r.final_best.fitness,
                    cyclic: r.gait.as_ref().is_some_and(|g| g.cyclic),
                })
                .collect(),
        }
    }
    fn peaks(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.peak).collect()
    }
    fn finals(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.final_best).collect()
    }
    /// Table 2 peak: the maximum of the runs' peaks.
    fn peak(&self) -> f64 {
        self.peaks().into_iter().fold(f64::NEG_INFINITY, f64::max)
    }
    fn sd(&self) -> f64 {
        super::stats::sd(&self.peaks())
    }
    /// Table 3 mean of the final bests.
    fn mean(&self) -> f64 {
        super::stats::mean(&self.finals())
    }
    fn cyclic_runs(&self) -> usize {
        self.runs.iter().filter(|r| r.cyclic).count()
    }
}

/// How firmly a verdict holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// Fraction of the bootstrap replicates in which the result holds.
    pub holds: f64,
    /// The runs ("2R seed 9") whose removal alone changes the verdict.
    pub flips: Vec<String>,
}

impl Support {
    pub fn text(&self) -> String {
        format!(
            "{:.2} (holds in {:.0} % of {} bootstrap replicates); {}",
            self.holds,
            100.0 * self.holds,
            SUPPORT_REPLICATES,
            if self.flips.is_empty() {
                "no single run's removal changes the verdict".to_string()
            } else {
                format!("the verdict changes without {}", self.flips.join(", "))
            }
        )
    }
}

/// The support of every result (docs/model.md section 10): each type's runs resampled with
/// replacement ([`SUPPORT_REPLICATES`] replicates, fixed streams), and every run left out
/// once.
/// The paper's results are about its 14 types: a type it does not have takes no part.
fn paper_types(types: &[TypeResult]) -> impl Iterator<Item = &TypeResult> {
    types.iter().filter(|t| t.net.paper_genes.is_some())
}

pub fn support(types: &[TypeResult]) -> Vec<Support> {
    support_of(paper_types(types).map(TypeOutcomes::of).collect())
}

/// [`support`] of runs given as outcomes.
pub fn support_of(base: Vec<TypeOutcomes>) -> Vec<Support> {
    let verdicts = |t: &[TypeOutcomes]| -> Vec<Verdict> {
        judge_outcomes(t).into_iter().map(|j| j.verdict).collect()
    };
    let original = verdicts(&base);
    let counts = (0..SUPPORT_REPLICATES)
        .into_par_iter()
        .map(|k| {
            let mut rng = Stream::new("verdict-support", 0, Purpose::Tournament, k as u64);
            let sample: Vec<TypeOutcomes> = base
                .iter()
                .map(|t| TypeOutcomes {
                    net: t.net,
                    runs: (0..t.runs.len())
                        .map(|_| t.runs[rng.below(t.runs.len())])
                        .collect(),
                })
                .collect();
            verdicts(&sample)
                .into_iter()
                .map(|v| usize::from(v == Verdict::Holds))
                .collect::<Vec<_>>()
        })
        .reduce(
            || vec![0; original.len()],
            |a, b| a.iter().zip(&b).map(|(x, y)| x + y).collect(),
        );
    let mut flips = vec![Vec::new(); original.len()];
    for (ti, t) in base.iter().enumerate() {
        for ri in 0..t.runs.len() {
            let mut without = base.clone();
            without[ti].runs.remove(ri);
            for (k, v) in verdicts(&without).into_iter().enumerate() {
                if v != original[k] {
                    flips[k].push(format!("{} seed {}", t.net.id, t.runs[ri].seed));
                }
            }
        }
    }
    counts
        .into_iter()
        .zip(flips)
        .map(|(c, flips)| Support {
            holds: c as f64 / SUPPORT_REPLICATES as f64,
            flips,
        })
        .collect()
}

/// How many of the judged results hold.
pub fn count_holding(j: &[Judgement]) -> usize {
    j.iter().filter(|r| r.verdict == Verdict::Holds).count()
}

/// How many hold with bootstrap support of at least [`FIRM`].
pub fn count_firm(j: &[Judgement], support: &[Support]) -> usize {
    j.iter()
        .zip(support)
        .filter(|(r, s)| r.verdict == Verdict::Holds && s.holds >= FIRM)
        .count()
}

/// Finished runs a type needs before a statement about it is judged.
pub const MIN_RUNS: usize = 5;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Holds,
    DoesNotHold,
    CannotBeJudged,
}

impl Verdict {
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does not hold",
            Verdict::CannotBeJudged => "cannot be judged",
        }
    }
}

pub struct Judgement {
    pub number: usize,
    pub statement: &'static str,
    pub verdict: Verdict,
    /// The numbers on our data that bear on it, and the reason.
    pub evidence: String,
    /// A second reading of the paper's words, reported beside the frozen criterion and not
    /// counted (result 4's "marginally"): its verdict and evidence.
    pub second: Option<(Verdict, String)>,
}

/// Result 4's second reading of "marginally" (docs/model.md section 10), written down before
/// its outcome on any study was computed.
pub const MARGINALLY: &str = "2R's peak and mean both exceed 1R's, 2R's peak is less than 1.5 times 1R's, and MWU finds no significant difference between their final bests";

struct Data<'a> {
    types: &'a [TypeOutcomes],
}

impl Data<'_> {
    fn get(&self, id: &str) -> Option<&TypeOutcomes> {
        self.types.iter().find(|t| t.net.id == id)
    }
    fn all_present(&self) -> bool {
        self.types.len() == 14
    }
}

fn verdict(ok: bool) -> Verdict {
    if ok {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    }
}

/// Judge the eleven results on a study's runs.
pub fn judge(types: &[TypeResult]) -> Vec<Judgement> {
    let outcomes: Vec<TypeOutcomes> = paper_types(types).map(TypeOutcomes::of).collect();
    judge_outcomes(&outcomes)
}

/// One of the paper's principal results: what it says, the types it needs runs of (`needs_all`:
/// every type), and its test on the data (whether it holds, and the numbers that bear on it).
struct PrincipalResult {
    number: usize,
    statement: &'static str,
    needs: &'static [&'static str],
    needs_all: bool,
    test: fn(&Data) -> (bool, String),
}

/// The eleven results in the paper's order; their criteria are [`CRITERIA`].
const RESULTS: [PrincipalResult; 11] = [
    PrincipalResult {
        number: 1,
        statement: "Only conventional GasNets walk cyclically",
        needs: &["6R", "10I", "11I"],
        needs_all: true,
        test: only_gasnets_walk_cyclically,
    },
    PrincipalResult {
        number: 2,
        statement: "2R has the highest peak after the conventional GasNets",
        needs: &["2R", "6R", "10I"],
        needs_all: true,
        test: center_crossing_peaks_after_gasnets,
    },
    PrincipalResult {
        number: 3,
        statement: "2R and 1R have the two highest Table 3 means",
        needs: &["1R", "2R"],
        needs_all: true,
        test: ctrnns_have_the_highest_means,
    },
    PrincipalResult {
        number: 4,
        statement: "2R beats 1R marginally",
        needs: &["1R", "2R"],
        needs_all: false,
        test: center_crossing_beats_ctrnn,
    },
    PrincipalResult {
        number: 5,
        statement: "3R is the worst",
        needs: &["3R"],
        needs_all: true,
        test: basic_pnn_is_the_worst,
    },
    PrincipalResult {
        number: 6,
        statement: "5R and 4R both improve on 3R",
        needs: &["3R", "4R", "5R"],
        needs_all: false,
        test: gas_and_hybrid_improve_on_pnn,
    },
    PrincipalResult {
        number: 7,
        statement: "5R is comparable to 1R",
        needs: &["1R", "5R"],
        needs_all: false,
        test: hybrid_pnn_comparable_to_ctrnn,
    },
    PrincipalResult {
        number: 8,
        statement: "Full connectivity hurts GasNets",
        needs: &["6R", "7R", "10I", "11I", "12I"],
        needs_all: false,
        test: full_connectivity_hurts_gasnets,
    },
    PrincipalResult {
        number: 9,
        statement: "Conventional GasNets vary most",
        needs: &["6R", "10I", "1R"],
        needs_all: true,
        test: gasnets_vary_most,
    },
    PrincipalResult {
        number: 10,
        statement: "Gas helps",
        needs: &["8R", "9R", "13I", "14I"],
        needs_all: false,
        test: gas_helps,
    },
    PrincipalResult {
        number: 11,
        statement: "R vs I barely matters for GasNets",
        needs: &["6R", "10I"],
        needs_all: false,
        test: sensor_layout_barely_matters,
    },
];

fn judge_outcomes(types: &[TypeOutcomes]) -> Vec<Judgement> {
    let d = Data { types };
    let mut out: Vec<Judgement> = RESULTS
        .iter()
        .map(|r| {
            let (verdict_, evidence) = match d.too_few_runs(r) {
                Some(why) => (Verdict::CannotBeJudged, why),
                None => {
                    let (ok, e) = (r.test)(&d);
                    (verdict(ok), e)
                }
            };
            Judgement {
                number: r.number,
                statement: r.statement,
                verdict: verdict_,
                evidence,
                second: None,
            }
        })
        .collect();
    // result 4's second reading, judged when the frozen one can be
    if out[3].verdict != Verdict::CannotBeJudged {
        out[3].second = Some(marginally(&d));
    }
    out
}

impl Data<'_> {
    /// Why `r` cannot be judged on these runs, if it cannot: the power to judge needs
    /// MIN_RUNS finished runs of every type involved (then the smallest two-sided
    /// Mann-Whitney p, 2 / C(10, 5) = 0.008, is below alpha).
    fn too_few_runs(&self, r: &PrincipalResult) -> Option<String> {
        let runs_of = |id: &str| self.get(id).map_or(0, |t| t.runs.len());
        let missing: Vec<String> = r
            .needs
            .iter()
            .filter(|id| runs_of(id) < MIN_RUNS)
            .map(|id| format!("{id} (n = {})", runs_of(id)))
            .collect();
        if !missing.is_empty() {
            return Some(format!(
                "too few finished runs of {} (at least {MIN_RUNS} per type)",
                missing.join(", ")
            ));
        }
        let all_with_runs =
            self.all_present() && self.types.iter().all(|t| t.runs.len() >= MIN_RUNS);
        (r.needs_all && !all_with_runs).then(|| {
            format!(
                "needs all 14 types with at least {MIN_RUNS} runs each; {} types have finished runs, the fewest {}",
                self.types.len(),
                self.types.iter().map(|t| t.runs.len()).min().unwrap_or(0)
            )
        })
    }
    /// m: a type's Table 2 peak (NaN if it has no runs).
    fn pk(&self, id: &str) -> f64 {
        self.get(id).map_or(f64::NAN, |t| t.peak())
    }
    /// m: a type's Table 3 mean (NaN if it has no runs).
    fn mn(&self, id: &str) -> f64 {
        self.get(id).map_or(f64::NAN, |t| t.mean())
    }
    /// Mann-Whitney of two types' final bests.
    fn final_bests_test(&self, a: &str, b: &str) -> super::stats::MannWhitney {
        mann_whitney(
            &self.get(a).unwrap().finals(),
            &self.get(b).unwrap().finals(),
        )
    }
}

fn none_or(list: &[String]) -> String {
    if list.is_empty() {
        "none".to_string()
    } else {
        list.join(", ")
    }
}

/// Result 1.
fn only_gasnets_walk_cyclically(d: &Data) -> (bool, String) {
    // the conventional GasNets (6R, 10I, 11I), as the paper's result names them
    let gas: usize = d
        .types
        .iter()
        .filter(|t| t.net.is_conventional_gasnet())
        .map(|t| t.cyclic_runs())
        .sum();
    let others: Vec<String> = d
        .types
        .iter()
        .filter(|t| !t.net.is_conventional_gasnet() && t.cyclic_runs() > 0)
        .map(|t| format!("{} ({} of {})", t.net.id, t.cyclic_runs(), t.runs.len()))
        .collect();
    (
        gas > 0 && others.is_empty(),
        format!(
            "cyclic peak gaits: {gas} run(s) among 6R, 10I, 11I; other types with cyclic runs: {}",
            none_or(&others)
        ),
    )
}

/// Result 2.
fn center_crossing_peaks_after_gasnets(d: &Data) -> (bool, String) {
    let beats: Vec<String> = d
        .types
        .iter()
        .filter(|t| !["2R", "6R", "10I"].contains(&t.net.id) && t.peak() >= d.pk("2R"))
        .map(|t| t.net.id.to_string())
        .collect();
    let best_gasnet = d.pk("6R").max(d.pk("10I"));
    (
        beats.is_empty() && d.pk("2R") < best_gasnet,
        format!(
            "2R peak {:.2} m; types other than 6R, 10I at or above it: {}; max(6R, 10I) = {best_gasnet:.2} m",
            d.pk("2R"),
            none_or(&beats),
        ),
    )
}

/// Result 3.
fn ctrnns_have_the_highest_means(d: &Data) -> (bool, String) {
    let mut order: Vec<(&str, f64)> = d.types.iter().map(|t| (t.net.id, t.mean())).collect();
    order.sort_by(|a, b| b.1.total_cmp(&a.1));
    let top: Vec<&str> = order.iter().take(2).map(|x| x.0).collect();
    (
        top.contains(&"1R") && top.contains(&"2R"),
        format!(
            "highest means: {} ({:.2} m), {} ({:.2} m)",
            order[0].0, order[0].1, order[1].0, order[1].1
        ),
    )
}

/// Result 4, the frozen criterion.
fn center_crossing_beats_ctrnn(d: &Data) -> (bool, String) {
    (
        d.pk("2R") > d.pk("1R") && d.mn("2R") > d.mn("1R"),
        format!(
            "peak 2R {:.2} vs 1R {:.2} m; mean 2R {:.2} vs 1R {:.2} m",
            d.pk("2R"),
            d.pk("1R"),
            d.mn("2R"),
            d.mn("1R")
        ),
    )
}

/// Result 4's second reading, [`MARGINALLY`] (reported, not counted).
fn marginally(d: &Data) -> (Verdict, String) {
    let r = d.final_bests_test("2R", "1R");
    let ratio = d.pk("2R") / d.pk("1R");
    let ok = d.pk("2R") > d.pk("1R") && d.mn("2R") > d.mn("1R") && ratio < 1.5 && r.p >= 0.05;
    (
        verdict(ok),
        format!(
            "2R's peak is {ratio:.2} times 1R's; Mann-Whitney p = {} (final bests)",
            super::stats::p_text(r.p)
        ),
    )
}

/// Result 5.
fn basic_pnn_is_the_worst(d: &Data) -> (bool, String) {
    let lowest_peak = d
        .types
        .iter()
        .min_by(|a, b| a.peak().total_cmp(&b.peak()))
        .unwrap();
    let lowest_mean = d
        .types
        .iter()
        .min_by(|a, b| a.mean().total_cmp(&b.mean()))
        .unwrap();
    (
        lowest_peak.net.id == "3R" && lowest_mean.net.id == "3R",
        format!(
            "lowest peak: {} ({:.2} m); lowest mean: {} ({:.2} m); 3R peak {:.2}, mean {:.2} m",
            lowest_peak.net.id,
            lowest_peak.peak(),
            lowest_mean.net.id,
            lowest_mean.mean(),
            d.pk("3R"),
            d.mn("3R")
        ),
    )
}

/// Result 6.
fn gas_and_hybrid_improve_on_pnn(d: &Data) -> (bool, String) {
    let ok = ["4R", "5R"]
        .iter()
        .all(|id| d.pk(id) > d.pk("3R") && d.mn(id) > d.mn("3R"));
    (
        ok,
        format!(
            "peak 3R {:.2}, 4R {:.2}, 5R {:.2} m; mean 3R {:.2}, 4R {:.2}, 5R {:.2} m",
            d.pk("3R"),
            d.pk("4R"),
            d.pk("5R"),
            d.mn("3R"),
            d.mn("4R"),
            d.mn("5R")
        ),
    )
}

/// Result 7.
fn hybrid_pnn_comparable_to_ctrnn(d: &Data) -> (bool, String) {
    let r = d.final_bests_test("5R", "1R");
    (
        r.p >= 0.05,
        format!(
            "Mann-Whitney U = {:.1}, p = {} (final bests, two-sided)",
            r.u,
            super::stats::p_text(r.p)
        ),
    )
}

/// Result 8.
fn full_connectivity_hurts_gasnets(d: &Data) -> (bool, String) {
    let (pk, mn) = (|id| d.pk(id), |id| d.mn(id));
    let ok = pk("7R") < pk("6R")
        && mn("7R") < mn("6R")
        && pk("12I") < pk("10I")
        && mn("12I") < mn("10I")
        && pk("11I") < pk("10I")
        && pk("11I") < pk("6R");
    (
        ok,
        format!(
            "peak 7R {:.2} vs 6R {:.2}, 12I {:.2} vs 10I {:.2}, 11I {:.2}; mean 7R {:.2} vs 6R {:.2}, 12I {:.2} vs 10I {:.2} m",
            pk("7R"),
            pk("6R"),
            pk("12I"),
            pk("10I"),
            pk("11I"),
            mn("7R"),
            mn("6R"),
            mn("12I"),
            mn("10I")
        ),
    )
}

/// Result 9.
fn gasnets_vary_most(d: &Data) -> (bool, String) {
    let mut order: Vec<(&str, f64)> = d.types.iter().map(|t| (t.net.id, t.sd())).collect();
    order.sort_by(|a, b| b.1.total_cmp(&a.1));
    let top: Vec<&str> = order.iter().take(2).map(|x| x.0).collect();
    let rank_1r = order.iter().position(|x| x.0 == "1R").unwrap() + 1;
    (
        top.contains(&"6R") && top.contains(&"10I") && rank_1r > order.len() / 2,
        format!(
            "largest SDs: {} ({:.2}), {} ({:.2}); 1R's SD ({:.2}) ranks {rank_1r} of {}",
            order[0].0,
            order[0].1,
            order[1].0,
            order[1].1,
            d.get("1R").unwrap().sd(),
            order.len()
        ),
    )
}

/// Result 10.
fn gas_helps(d: &Data) -> (bool, String) {
    let (pk, mn) = (|id| d.pk(id), |id| d.mn(id));
    let ok = pk("9R") > pk("8R")
        && mn("9R") > mn("8R")
        && pk("14I") > pk("13I")
        && mn("14I") > mn("13I");
    (
        ok,
        format!(
            "peak 9R {:.2} vs 8R {:.2}, 14I {:.2} vs 13I {:.2}; mean 9R {:.2} vs 8R {:.2}, 14I {:.2} vs 13I {:.2} m",
            pk("9R"),
            pk("8R"),
            pk("14I"),
            pk("13I"),
            mn("9R"),
            mn("8R"),
            mn("14I"),
            mn("13I")
        ),
    )
}

/// Result 11.
fn sensor_layout_barely_matters(d: &Data) -> (bool, String) {
    let r = d.final_bests_test("6R", "10I");
    let (a, b) = (d.pk("6R"), d.pk("10I"));
    let rel = (a - b).abs() / a.max(b);
    (
        r.p >= 0.05 && rel < 0.2,
        format!(
            "Mann-Whitney p = {}; peaks 6R {a:.2}, 10I {b:.2} m differ by {:.0} %",
            super::stats::p_text(r.p),
            100.0 * rel
        ),
    )
}

/// What each result needs to hold on our data (docs/model.md section 10), in order.
pub const CRITERIA: [&str; 11] = [
    "at least one run of 6R, 10I or 11I is cyclic, and no run of any other type is",
    "2R's peak exceeds every type's but 6R's and 10I's (11I included), and is below the larger of those two",
    "2R and 1R have the two highest Table 3 means",
    "2R's peak and mean both exceed 1R's",
    "3R has the lowest peak and the lowest mean of all 14",
    "the peak and the mean of 5R and of 4R each exceed 3R's",
    "MWU finds no significant difference between 5R and 1R",
    "7R below 6R and 12I below 10I in both peak and mean, and 11I's peak below both 10I's and 6R's",
    "the Table 2 SDs of 6R and 10I are the two largest, and 1R's SD lies in the lower half",
    "9R exceeds 8R and 14I exceeds 13I, in both peak and mean",
    "MWU finds no significant difference between 6R and 10I, and their peaks differ by less than 20 %",
];

pub fn markdown(j: &[Judgement], support: &[Support]) -> String {
    let firm = j
        .iter()
        .zip(support)
        .filter(|(r, s)| r.verdict == Verdict::Holds && s.holds >= FIRM)
        .count();
    let held = j.iter().filter(|r| r.verdict == Verdict::Holds).count();
    let mut s = format!("# The paper's principal results, judged on our data\n\nCriteria: docs/model.md section 10 (peak = Table 2 peak; mean = Table 3 mean; MWU = two-sided Mann-Whitney U on the runs' final bests, alpha 0.05; cyclic = the detector of docs/model.md on each run's peak genome). \"Holds\" needs every part true.\n\n{held} of {} hold; {firm} of them with support >= {FIRM} (support: the fraction of {SUPPORT_REPLICATES} bootstrap replicates, each type's runs drawn with replacement, in which the result holds; and the runs whose removal alone changes the verdict).\n\n", j.len());
    for (r, sup) in j.iter().zip(support) {
        let _ = writeln!(
            s,
            "## {}. {}\n\nCriterion: {}.\n\n**{}.** {}\n\nSupport: {}.\n",
            r.number,
            r.statement,
            CRITERIA.get(r.number - 1).copied().unwrap_or("-"),
            r.verdict.text(),
            r.evidence,
            sup.text()
        );
        if let Some((v, e)) = &r.second {
            let _ = writeln!(
                s,
                "The paper's word \"marginally\", read as: {MARGINALLY} (a second reading, not counted above): **{}.** {e}\n",
                v.text()
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(peaks: &[f64], finals: &[f64]) -> Vec<RunOutcome> {
        peaks
            .iter()
            .zip(finals)
            .enumerate()
            .map(|(s, (&peak, &final_best))| RunOutcome {
                seed: s as u64,
                peak,
                final_best,
                cyclic: false,
            })
            .collect()
    }

    #[test]
    fn a_verdict_that_rests_on_one_run_has_that_run_named_and_low_support() {
        let by = |id| crate::genome::types::by_id(id).unwrap();
        // 2R beats 1R only through seed 9 (peak 3.0, final 2.0)
        let mut p2 = vec![0.9; 10];
        let mut f2 = vec![0.45; 10];
        p2[9] = 3.0;
        f2[9] = 2.0;
        let outcomes = vec![
            TypeOutcomes {
                net: by("1R"),
                runs: runs(&[1.0; 10], &[0.5; 10]),
            },
            TypeOutcomes {
                net: by("2R"),
                runs: runs(&p2, &f2),
            },
        ];
        let s = support_of(outcomes);
        // result 4 holds in the replicates that draw seed 9 at least once: 1 - 0.9^10 = 0.65
        assert!((0.6..0.7).contains(&s[3].holds), "{}", s[3].holds);
        assert_eq!(s[3].flips, vec!["2R seed 9".to_string()]);
        // result 5 (needs all 14 types) cannot be judged in any replicate: never holds, no flip
        assert_eq!(s[4].holds, 0.0);
        assert!(s[4].flips.is_empty());
    }
}
