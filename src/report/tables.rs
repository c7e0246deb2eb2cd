//! Tables 1-3 of the report beside the paper's, and the rank correlations with it.
use crate::files::CsvFile;
use crate::genome::types;
use crate::report::ceiling;
use crate::report::load::RunResult;
use crate::report::load::TypeResult;
use crate::report::output::Output;
use crate::report::paper::paper_rows;
use crate::report::paper::paper_triples;
use crate::report::paper::PaperRow;
use crate::report::stats;
use std::fmt::Write;

/// Ranks, 1 = highest, ties sharing their average (fractional) rank.
pub(super) fn rank_desc(values: &[f64]) -> Vec<f64> {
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
pub(super) fn rank_text(r: f64) -> String {
    if !r.is_finite() {
        "not in the paper".into()
    } else if r.fract() == 0.0 {
        format!("{r:.0}")
    } else {
        format!("{r:.1}")
    }
}

pub(super) fn f2(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "-".into()
    }
}

/// A table of two columns per type, ours beside the paper's, sorted by our first column
/// (rank 1 = highest), as Markdown into `md` and as CSV into `out` at `file`.
#[allow(clippy::too_many_arguments)]
pub(super) fn ranked_table(
    md: &mut String,
    out: &mut Output,
    file: &str,
    heading: &str,
    cols: [&str; 2],
    types_res: &[TypeResult],
    ours: [&[f64]; 2],
    paper: [&[f64]; 2],
) {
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
    out.csv(file, csv);
}

/// What Tables 2-3 found: per type (in the order of the runs), ours and the paper's.
pub(super) struct Comparison {
    /// m: the Table 2 peak, its SD over the runs' peaks, the Table 3 mean and median.
    pub peaks: Vec<f64>,
    pub sds: Vec<f64>,
    pub means: Vec<f64>,
    pub medians: Vec<f64>,
    /// m: the paper's values of the same four (NaN for a type the paper does not have).
    pub paper_peaks: Vec<f64>,
    pub paper_sds: Vec<f64>,
    pub paper_means: Vec<f64>,
    pub paper_medians: Vec<f64>,
    /// Runs whose final best has the peak's fitness (bit for bit), and its genome.
    pub same_fitness: usize,
    pub same_genome: usize,
    pub runs: usize,
    pub correlation: Correlation,
}

/// The rank correlations with the paper, over the types it has.
pub(super) struct Correlation {
    /// How many types the paper has values for, and the ids of those it does not.
    pub compared: usize,
    pub not_in_paper: Vec<&'static str>,
    pub rho_peak: Option<f64>,
    pub rho_mean: Option<f64>,
    pub ceiling: (ceiling::Ceiling, ceiling::Ceiling),
    pub own_range: (ceiling::Ceiling, ceiling::Ceiling),
    /// Our range against the ceiling in words, and the words the report prints (which say
    /// "cannot be judged" when the design is not the paper's).
    pub rho_words: (String, String),
    pub printed_words: (String, String),
    pub enough_types: bool,
}

/// Tables 2 and 3 and the Spearman correlations with the replication ceiling and our own
/// range, from the analysed runs.
pub(super) fn compare_with_paper(types_res: &[TypeResult]) -> Comparison {
    let paper = paper_rows();
    // a type the paper does not have (a new one) has no paper values: NaN, shown as "-"
    let p = |t: &TypeResult| {
        paper
            .get(t.net.id)
            .cloned()
            .unwrap_or_else(PaperRow::absent)
    };
    let column = |f: &dyn Fn(&TypeResult) -> f64| types_res.iter().map(f).collect::<Vec<f64>>();
    let (peaks, means) = (column(&|t| t.peak()), column(&|t| t.mean()));
    let (paper_peaks, paper_means) = (column(&|t| p(t).peak), column(&|t| p(t).mean));
    // the GA never loses its best: count the runs where the two tables describe one champion
    let runs: Vec<&RunResult> = types_res.iter().flat_map(|t| &t.runs).collect();
    let correlation = correlations(types_res, &peaks, &means, &paper_peaks, &paper_means);
    Comparison {
        sds: column(&|t| t.sd()),
        medians: column(&|t| t.median()),
        paper_sds: column(&|t| p(t).sd),
        paper_medians: column(&|t| p(t).median),
        same_fitness: runs
            .iter()
            .filter(|r| r.final_best.fitness.to_bits() == r.peak.fitness.to_bits())
            .count(),
        same_genome: runs
            .iter()
            .filter(|r| r.final_best.genome == r.peak.genome)
            .count(),
        runs: runs.len(),
        peaks,
        means,
        paper_peaks,
        paper_means,
        correlation,
    }
}

/// Table 1 (the types), Tables 2 and 3 beside the paper's, and the Spearman correlations
/// with the replication ceiling and our own range, into `md` and the tables' CSV files.
pub(super) fn render(md: &mut String, out: &mut Output, types_res: &[TypeResult], c: &Comparison) {
    table1(md, out);
    ranked_table(
        md,
        out,
        "table2.csv",
        "Table 2: peak fitness (m) and SD of the runs' peak individuals",
        ["peak", "SD"],
        types_res,
        [&c.peaks, &c.sds],
        [&c.paper_peaks, &c.paper_sds],
    );
    ranked_table(
        md,
        out,
        "table3.csv",
        "Table 3: mean and median over runs of the final best (m)",
        ["mean", "median"],
        types_res,
        [&c.means, &c.medians],
        [&c.paper_means, &c.paper_medians],
    );
    let _ = writeln!(
        md,
        "\nIn {} of the {} runs the final best has the run's peak fitness, and in {} it is the peak's genome (the steady-state GA replaces only a tournament's weakest, so it never loses its best; in the other runs a later genome of exactly the same fitness holds the place){}.",
        c.same_fitness,
        c.runs,
        c.same_genome,
        if c.same_fitness == c.runs {
            ": Tables 2 and 3 are computed from the same fitnesses, not from two samples"
        } else {
            ""
        }
    );
    render_correlations(md, &c.correlation);
}

/// Table 1: the network types as implemented, beside the paper's genes per node.
fn table1(md: &mut String, out: &mut Output) {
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
    out.csv("table1.csv", t1);
}

/// The Spearman correlations with the paper over the types it has, the replication ceiling
/// and our own sampling range, in numbers and in words.
fn correlations(
    types_res: &[TypeResult],
    peaks: &[f64],
    means: &[f64],
    paper_peaks: &[f64],
    paper_means: &[f64],
) -> Correlation {
    // the comparisons with the paper's ranks take only the types the paper has
    let compared: Vec<usize> = (0..types_res.len())
        .filter(|&k| types_res[k].net.paper_genes.is_some())
        .collect();
    let not_in_paper: Vec<&'static str> = (0..types_res.len())
        .filter(|k| !compared.contains(k))
        .map(|k| types_res[k].net.id)
        .collect();
    let pick = |v: &[f64]| compared.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let (peaks_c, means_c) = (pick(peaks), pick(means));
    let (paper_peaks_c, paper_means_c) = (pick(paper_peaks), pick(paper_means));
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
    let gaps = super::lead::design_gaps(types_res);
    let printed_words = if gaps.is_empty() {
        rho_words.clone()
    } else {
        (
            format!(
                "Cannot be judged against the ceiling: the design is not the paper's ({})",
                gaps.join("; ")
            ),
            "The numbers above check the pipeline only".to_string(),
        )
    };
    Correlation {
        compared: compared.len(),
        not_in_paper,
        rho_peak,
        rho_mean,
        ceiling,
        own_range,
        rho_words,
        printed_words,
        enough_types,
    }
}

fn render_correlations(md: &mut String, c: &Correlation) {
    if !c.not_in_paper.is_empty() {
        let _ = writeln!(
            md,
            "
Not in the paper: {} (no paper values; left out of the paper ranks, the Spearman correlations, the replication ceiling and our sampling range below).",
            c.not_in_paper.join(", ")
        );
    }
    match (c.rho_peak, c.rho_mean) {
        (Some(rp), Some(rm)) => {
            let _ = writeln!(
                md,
                "\nSpearman rank correlation with the paper over these {} types: Table 2 peaks rho = {:.3}; Table 3 means rho = {:.3}.\n\nReplication ceiling (what an exact replication of the paper would be expected to give; a parametric bootstrap of the paper's own tables, {} replicates: per type, 10 final bests drawn from Normal(Table 3 mean, Table 2 SD) and 10 peaks from Normal(Table 2 peak - 1.539 SD, Table 2 SD), the replicate's Table 2 peak being their maximum and its Table 3 mean their mean): Table 2 peaks rho = {}; Table 3 means rho = {}.\n\nOur own sampling range (how much our rho could move with other draws of our runs; a bootstrap of this study, {} replicates: each type's runs resampled with replacement, its peak and mean recomputed): Table 2 peaks rho = {}; Table 3 means rho = {}. Where our range and the ceiling do not overlap, our study and an exact replication are unlikely to be the same experiment.\n\nIn words: {}. {}.\n",
                c.compared,
                rp,
                rm,
                ceiling::REPLICATES,
                c.ceiling.0.text(),
                c.ceiling.1.text(),
                ceiling::OWN_REPLICATES,
                c.own_range.0.text(),
                c.own_range.1.text(),
                c.printed_words.0,
                c.printed_words.1
            );
        }
        _ => {
            let _ = writeln!(
                md,
                "\nSpearman rank correlation with the paper: not reported for {} type(s) (at least 5 are needed).\n",
                c.compared
            );
        }
    }
}
