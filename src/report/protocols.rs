//! Evaluation under variation in the report (docs/model.md section 13): the section of a
//! varied study (every champion's five trials, the census of the nominal and of the worst
//! trial), and the two protocols side by side when the report of one study is given the
//! other protocol's study of the same experiment (`--compare`): held-out robustness, ranks,
//! the rank correlation between the protocols with its bootstrap range, the eleven verdicts
//! with support, walkers and the continuation statement (docs/varied/README.md's questions).

use super::ceiling::{summarise, Ceiling, OWN_REPLICATES};
use super::census;
use super::censuses::{
    is_varied, with_trials, Classes, GaitCensus, RobustnessCensus, VariedCensus,
};
use super::load::{RunResult, TypeResult};
use super::{principal, stats};
use crate::files::CsvFile;
use crate::readings::VARIED_TRIALS;
use crate::records::run_settings::{differences, Aside};
use crate::report::output::Output;
use crate::rng::{Purpose, Stream};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Class counts as a cell of this section's table, "-" for none.
fn classes_text(c: &Classes) -> String {
    match c.is_empty() {
        true => "-".into(),
        false => census::classes_text(c),
    }
}

/// The section of a varied study, and varied_trials.csv (every run's peak: each trial).
pub(super) fn varied_section(
    md: &mut String,
    out: &mut Output,
    types_res: &[TypeResult],
    v: &VariedCensus,
) {
    let names: Vec<&str> = VARIED_TRIALS.iter().map(|t| t.name).collect();
    let _ = writeln!(
        md,
        "## Evaluation under variation\n\nEvery evaluation of this study is five trials of the genome (docs/model.md section 13): in the run's own simulation (nominal) and in four that differ from it in one constant each ({}). The evaluation's fitness, which the GA used and Tables 2 and 3 show, is the worst of the five. Per type, the runs' peak genomes: the median of that fitness and of the nominal trial's, how often each trial was the worst, and the gait census classes of the nominal and of the worst trial (`varied_trials.csv` has every number).\n\n| type | runs | median fitness | median nominal | worst trial ({}) | nominal trial's classes | worst trial's classes |\n|---|---|---|---|---|---|---|",
        names[1..].join(", "),
        names.join(" / ")
    );
    let mut header = vec!["type", "seed", "fitness_m"];
    let cols: Vec<String> = names
        .iter()
        .map(|n| format!("{}_m", n.replace(' ', "_").replace('/', "div")))
        .collect();
    header.extend(cols.iter().map(String::as_str));
    header.extend([
        "worst_trial",
        "nominal_class",
        "worst_class",
        "nominal_upright",
    ]);
    let mut csv = CsvFile::new(&header);
    for t in types_res {
        for (r, v, nominal) in with_trials(t) {
            let mut row = vec![
                t.net.id.to_string(),
                r.seed.to_string(),
                v.peak.fitness().to_string(),
            ];
            row.extend(v.peak.each.iter().map(|(_, f)| f.to_string()));
            row.push(v.peak.each[v.peak.worst].0.to_string());
            row.push(nominal.class.to_string());
            row.push(v.worst_census.class.to_string());
            row.push(nominal.upright.to_string());
            csv.row(row);
        }
    }
    for row in &v.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} | {:.2} | {} | {} | {} |",
            row.id,
            row.runs,
            row.median_fitness,
            row.median_nominal,
            row.worst_counts
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(" / "),
            classes_text(&row.nominal_classes),
            classes_text(&row.worst_classes),
        );
    }
    let _ = writeln!(
        md,
        "\nAll champions, nominal trial: {}; worst trial: {}. The gait census above and the robustness census below are of the nominal trial.\n",
        classes_text(&v.nominal_classes),
        classes_text(&v.worst_classes)
    );
    out.csv("varied_trials.csv", csv);
}

/// Whether two studies are one experiment under the two protocols: they differ in the
/// evaluation and in nothing else (type and seed aside).
pub(super) fn protocols_differ_only(a: &[TypeResult], b: &[TypeResult]) -> bool {
    let (Some(ra), Some(rb)) = (
        a.first().and_then(|t| t.runs.first()),
        b.first().and_then(|t| t.runs.first()),
    ) else {
        return false;
    };
    let diff = differences(&ra.spec, &rb.spec, Aside::TypeAndSeed, ("this", "other"));
    !diff.is_empty() && diff.iter().all(|d| d.starts_with("evaluation"))
}

/// Kept values of a type's champions, a champion without one counted as 0 (the
/// pre-registered rule of docs/varied/README.md, question 1).
fn kept_values(t: &TypeResult) -> Vec<f64> {
    t.runs
        .iter()
        .map(|r| r.robustness.as_ref().and_then(|k| k.kept).unwrap_or(0.0))
        .collect()
}

/// Ranks 1 = highest.
fn descending_ranks(v: &[f64]) -> Vec<f64> {
    let neg: Vec<f64> = v.iter().map(|x| -x).collect();
    stats::ranks(&neg)
}

/// Spearman's rho between two studies' Table 2 peaks and Table 3 means over the types both
/// have, and its bootstrap range: each replicate redraws every type's runs with replacement
/// in both studies (2,000 replicates, the fixed stream "protocol-rank-range").
fn rank_correlation(pairs: &[(&TypeResult, &TypeResult)]) -> ((f64, Ceiling), (f64, Ceiling)) {
    let peaks_a: Vec<f64> = pairs.iter().map(|(a, _)| a.peak()).collect();
    let peaks_b: Vec<f64> = pairs.iter().map(|(_, b)| b.peak()).collect();
    let means_a: Vec<f64> = pairs.iter().map(|(a, _)| a.mean()).collect();
    let means_b: Vec<f64> = pairs.iter().map(|(_, b)| b.mean()).collect();
    let (mut rp, mut rm) = (Vec::new(), Vec::new());
    for k in 0..OWN_REPLICATES {
        let mut rng = Stream::new("protocol-rank-range", 0, Purpose::Tournament, k as u64);
        let mut draw = |t: &TypeResult| -> (f64, f64) {
            let n = t.runs.len();
            let picks: Vec<&RunResult> = (0..n).map(|_| &t.runs[rng.below(n)]).collect();
            let peak = picks
                .iter()
                .map(|r| r.peak.fitness)
                .fold(f64::NEG_INFINITY, f64::max);
            let mean = picks.iter().map(|r| r.final_best.fitness).sum::<f64>() / n as f64;
            (peak, mean)
        };
        let (mut pa, mut pb, mut ma, mut mb) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (a, b) in pairs {
            let (p, m) = draw(a);
            pa.push(p);
            ma.push(m);
            let (p, m) = draw(b);
            pb.push(p);
            mb.push(m);
        }
        rp.push(stats::spearman(&pa, &pb));
        rm.push(stats::spearman(&ma, &mb));
    }
    (
        (stats::spearman(&peaks_a, &peaks_b), summarise(rp)),
        (stats::spearman(&means_a, &means_b), summarise(rm)),
    )
}

/// The pre-registered words for a rank correlation (docs/varied/README.md, question 2).
fn order_words(rho: f64) -> &'static str {
    if !rho.is_finite() {
        "cannot be judged (too few types)"
    } else if rho >= 0.8 {
        "kept"
    } else if rho < 0.5 {
        "changed"
    } else {
        "partly changed"
    }
}

fn statement_text(s: &(Option<bool>, String), trial_s: &str) -> String {
    format!(
        "**{}.** {}",
        match s.0 {
            Some(true) => "holds".to_string(),
            Some(false) => "does not hold".to_string(),
            None => format!("cannot be judged (no GasNet champion is upright at {trial_s} s)"),
        },
        s.1
    )
}

/// One type under the two protocols.
pub(super) struct ProtocolRow {
    id: &'static str,
    /// Median kept and robust champions, this study's and the other's.
    kept: (f64, f64),
    robust: (usize, usize),
    /// Two-sided Mann-Whitney U between the two sets of kept values, and its effect size
    /// (rank-biserial r = 2U/(n1 n2) - 1: +1 when every kept value of this study is above
    /// every one of the other's).
    p: f64,
    effect_r: f64,
    /// m: Table 2 peak and Table 3 mean, this and the other.
    peak: (f64, f64),
    mean: (f64, f64),
    /// Ranks (1 = highest) among the types both have.
    rank2: (f64, f64),
    rank3: (f64, f64),
}

/// The same experiment under the two protocols, as found (docs/varied/README.md's
/// questions): this study beside the --compare folder's, both analysed.
pub(super) struct ProtocolComparison {
    dir: PathBuf,
    protocols: (&'static str, &'static str),
    rows: Vec<ProtocolRow>,
    /// Types whose median kept is higher in this study.
    rising: usize,
    /// Types whose rank moves by 4 or more, in words.
    moved: Vec<String>,
    /// The other study's gait and robustness censuses (this study's are its findings').
    other_censuses: (GaitCensus, RobustnessCensus),
    /// Spearman rho between the protocols of the Table 2 peaks and the Table 3 means, each
    /// with its bootstrap range.
    rho: ((f64, Ceiling), (f64, Ceiling)),
    /// The eleven under each protocol, with their support.
    /// The eleven under the other protocol, with their support (this study's are its
    /// findings').
    other_verdicts: (Vec<principal::Judgement>, Vec<principal::Support>),
}

/// What the comparison reads of this study's own findings.
pub(super) struct ThisStudy<'a> {
    pub gaits: &'a GaitCensus,
    pub robustness: &'a RobustnessCensus,
    pub principal: &'a [principal::Judgement],
    pub support: &'a [principal::Support],
}

/// Compare `this` study (its runs and its robustness census) with `other`, the same
/// experiment under the other protocol.
pub(super) fn compare_protocols(
    this: &[TypeResult],
    this_robustness: &RobustnessCensus,
    other_dir: &Path,
    other: &[TypeResult],
) -> ProtocolComparison {
    let other_censuses = (GaitCensus::of(other), RobustnessCensus::of(other));
    let protocol = |t: &[TypeResult]| {
        if is_varied(t) {
            "varied"
        } else {
            "paper"
        }
    };
    let pairs: Vec<(&TypeResult, &TypeResult)> = this
        .iter()
        .filter_map(|a| other.iter().find(|b| b.net == a.net).map(|b| (a, b)))
        .collect();
    let col = |f: &dyn Fn(&TypeResult) -> f64, side: usize| -> Vec<f64> {
        pairs
            .iter()
            .map(|(a, b)| f(if side == 0 { a } else { b }))
            .collect()
    };
    let (r2a, r2b) = (
        descending_ranks(&col(&|t| t.peak(), 0)),
        descending_ranks(&col(&|t| t.peak(), 1)),
    );
    let (r3a, r3b) = (
        descending_ranks(&col(&|t| t.mean(), 0)),
        descending_ranks(&col(&|t| t.mean(), 1)),
    );
    // a type's row of a robustness census (every analysed type has one)
    let row = |c: &'_ RobustnessCensus, t: &TypeResult| -> (f64, usize) {
        let r = c
            .rows
            .iter()
            .find(|r| r.id == t.net.id)
            .expect("a row per type");
        (r.median_kept, r.robust)
    };
    let mut rising = 0;
    let mut moved = Vec::new();
    let mut rows = Vec::new();
    for (i, (a, b)) in pairs.iter().enumerate() {
        let ((ma, robust_a), (mb, robust_b)) = (row(this_robustness, a), row(&other_censuses.1, b));
        if ma > mb {
            rising += 1;
        }
        for (table, ra, rb) in [("Table 2", &r2a, &r2b), ("Table 3", &r3a, &r3b)] {
            if (ra[i] - rb[i]).abs() >= 4.0 {
                moved.push(format!("{} ({table}: {} -> {})", a.net.id, rb[i], ra[i]));
            }
        }
        let mw = stats::mann_whitney(&kept_values(a), &kept_values(b));
        rows.push(ProtocolRow {
            id: a.net.id,
            kept: (ma, mb),
            robust: (robust_a, robust_b),
            p: mw.p,
            effect_r: mw.effect_r,
            peak: (a.peak(), b.peak()),
            mean: (a.mean(), b.mean()),
            rank2: (r2a[i], r2b[i]),
            rank3: (r3a[i], r3b[i]),
        });
    }
    ProtocolComparison {
        dir: other_dir.to_path_buf(),
        protocols: (protocol(this), protocol(other)),
        rows,
        rising,
        moved,
        other_censuses,
        rho: rank_correlation(&pairs),
        other_verdicts: (principal::judge(other), principal::support(other)),
    }
}

/// "The two protocols side by side" into `md`, and protocols.csv, per type.
pub(super) fn protocols_section(
    md: &mut String,
    out: &mut Output,
    c: &ProtocolComparison,
    this: ThisStudy,
) {
    let (ga, ha) = (this.gaits, this.robustness);
    let (pa, pb) = c.protocols;
    let _ = writeln!(
        md,
        "## The two protocols side by side\n\nThis study (evaluation `{pa}`) beside `{}` (evaluation `{pb}`), the same experiment in every other setting (docs/varied/README.md states the questions and their criteria, written before the varied study ran). Held-out robustness: the robustness census of each study (single trials of the paper's protocol under changes evolution never saw; kept over the nominal trial's fitness); p: two-sided Mann-Whitney U between the two sets of ten kept values (a champion without one counted as 0); r: its effect size (rank-biserial, 2U/(n1 n2) - 1: +1 when every kept value under `{pa}` is above every one under `{pb}`). Ranks: 1 = highest.\n\n| type | median kept ({pa}) | median kept ({pb}) | robust ({pa}) | robust ({pb}) | p | r | Table 2 rank ({pa}) | Table 2 rank ({pb}) | Table 3 rank ({pa}) | Table 3 rank ({pb}) |\n|---|---|---|---|---|---|---|---|---|---|---|",
        c.dir.display()
    );
    let mut csv = CsvFile::new(&[
        "type",
        "median_kept_this",
        "median_kept_other",
        "robust_this",
        "robust_other",
        "kept_p",
        "kept_effect_r",
        "peak_this_m",
        "peak_other_m",
        "mean_this_m",
        "mean_other_m",
        "table2_rank_this",
        "table2_rank_other",
        "table3_rank_this",
        "table3_rank_other",
    ]);
    let f = |x: f64| {
        if x.is_finite() {
            format!("{x:.2}")
        } else {
            "-".into()
        }
    };
    for r in &c.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:+.2} | {} | {} | {} | {} |",
            r.id,
            f(r.kept.0),
            f(r.kept.1),
            r.robust.0,
            r.robust.1,
            stats::p_text(r.p),
            r.effect_r,
            r.rank2.0,
            r.rank2.1,
            r.rank3.0,
            r.rank3.1
        );
        csv.row([
            r.id.to_string(),
            r.kept.0.to_string(),
            r.kept.1.to_string(),
            r.robust.0.to_string(),
            r.robust.1.to_string(),
            r.p.to_string(),
            r.effect_r.to_string(),
            r.peak.0.to_string(),
            r.peak.1.to_string(),
            r.mean.0.to_string(),
            r.mean.1.to_string(),
            r.rank2.0.to_string(),
            r.rank2.1.to_string(),
            r.rank3.0.to_string(),
            r.rank3.1.to_string(),
        ]);
    }
    let (gb, hb) = &c.other_censuses;
    let t = ha.names.trial_s.as_str();
    let overall = if ha.median_kept > hb.median_kept && ha.robust > hb.robust {
        "rises"
    } else if ha.median_kept < hb.median_kept && ha.robust < hb.robust {
        "falls"
    } else {
        "is mixed"
    };
    let ((rho2, range2), (rho3, range3)) = &c.rho;
    let (rho2, rho3) = (*rho2, *rho3);
    let _ = writeln!(
        md,
        "\n**Held-out robustness {overall}** from `{pb}` to `{pa}`: median kept {:.2} against {:.2}, robust {} of {} against {} of {}; the median kept rises in {} of {} types.\n\n**Ranks between the protocols**: Spearman rho of the Table 2 peaks {rho2:.3} (bootstrap of both studies' runs: {}), of the Table 3 means {rho3:.3} ({}): the order is {} (Table 2) and {} (Table 3) by the pre-registered rule (kept at rho >= 0.8, changed below 0.5). Types whose rank moves by 4 or more: {}.\n",
        ha.median_kept,
        hb.median_kept,
        ha.robust,
        ha.champions,
        hb.robust,
        hb.champions,
        c.rising,
        c.rows.len(),
        range2.text(),
        range3.text(),
        order_words(rho2),
        order_words(rho3),
        if c.moved.is_empty() {
            "none".to_string()
        } else {
            c.moved.join(", ")
        }
    );
    // the eleven under both
    let ((ja, sa), (jb, sb)) = ((this.principal, this.support), &c.other_verdicts);
    let _ = writeln!(
        md,
        "**The eleven principal results under both protocols** ({} hold under `{pa}`, {} under `{pb}`; support: the fraction of bootstrap replicates in which a result holds):\n\n| # | result | {pa} | support | {pb} | support |\n|---|---|---|---|---|---|",
        principal::count_holding(ja),
        principal::count_holding(jb)
    );
    let mut differ = Vec::new();
    for ((a, s), (b, t)) in ja.iter().zip(sa).zip(jb.iter().zip(sb)) {
        if a.verdict != b.verdict {
            differ.push(a.number.to_string());
        }
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {} | {:.2} |",
            a.number,
            a.statement,
            a.verdict.text(),
            s.holds,
            b.verdict.text(),
            t.holds
        );
    }
    let _ = writeln!(
        md,
        "\nResults whose verdict differs between the protocols: {}.\n\n**Walkers**: champions classed `walk` (nominal trial): {} under `{pa}`, {} under `{pb}`; of those upright at the end of the {t} s trial, i.e. walking by the pre-registered rule: {} and {}; champions upright at {t} s: {} and {}.\n\n**The continuation statement** (GasNets' gaits continue when the trial is extended; nominal trials): under `{pa}` {}; under `{pb}` {}.\n",
        if differ.is_empty() {
            "none".to_string()
        } else {
            differ.join(", ")
        },
        ga.walkers,
        gb.walkers,
        ga.walkers_upright,
        gb.walkers_upright,
        ga.upright,
        gb.upright,
        statement_text(&ha.extended, t),
        statement_text(&hb.extended, t)
    );
    out.csv("protocols.csv", csv);
}
