//! The report's comparison with another results folder (`--compare`): one experiment run
//! two ways (the `exact` and `generation` batching modes), or, with `--allow-mixed`, two
//! experiments whose every difference is named.
use crate::error::{Error, Result};
use crate::files::CsvFile;
use crate::records::run_settings::{differences, Aside};
use crate::report::load::TypeResult;
use crate::report::output::Output;
use crate::report::stats;
use crate::report::tables::f2;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the comparison found: per type present in both, ours beside the other folder's.
pub(super) struct FolderComparison {
    pub ours_dir: PathBuf,
    pub other_dir: PathBuf,
    /// The two folders as the columns name them.
    pub labels: (String, String),
    pub batching: (String, String),
    /// Every setting in which the two differ (type and seed aside).
    pub differ: Vec<String>,
    pub rows: Vec<TypeComparison>,
}

pub(super) struct TypeComparison {
    pub id: &'static str,
    /// m: Table 2 peak and Table 3 mean, ours and the other's.
    pub peaks: (f64, f64),
    pub means: (f64, f64),
    /// Two-sided Mann-Whitney U between the two sets of final bests, and its effect size
    /// (rank-biserial r = 2U/(n1 n2) - 1).
    pub p: f64,
    pub effect_r: f64,
}

/// The settings in which two folders' first runs differ (type and seed aside).
pub(super) fn differing(a: &[TypeResult], b: &[TypeResult], words: (&str, &str)) -> Vec<String> {
    match (
        a.first().and_then(|t| t.runs.first()),
        b.first().and_then(|t| t.runs.first()),
    ) {
        (Some(x), Some(y)) => differences(&x.spec, &y.spec, Aside::TypeAndSeed, words),
        _ => Vec::new(),
    }
}

/// Compare two folders; refused, naming every difference, when they are two experiments
/// (they differ in a setting other than the batching mode) and `allow_mixed` is not given.
pub(super) fn compare_folders(
    a_dir: &Path,
    a: &[TypeResult],
    b_dir: &Path,
    b: &[TypeResult],
    allow_mixed: bool,
) -> Result<FolderComparison> {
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
    let differ = differing(a, b, (la.as_str(), lb.as_str()));
    let experiments = differ
        .iter()
        .filter(|d| !d.starts_with("batching "))
        .count();
    if experiments > 0 && !allow_mixed {
        return Err(Error::Input(format!(
            "{} and {}: two experiments, not one run two ways: they differ in {}. `--compare` compares one experiment under the two batching modes (or the two evaluation protocols); to compare these anyway, each difference then read as the effect of all of them together, pass --allow-mixed",
            a_dir.display(),
            b_dir.display(),
            differ.join("; ")
        )));
    }
    let rows = a
        .iter()
        .filter_map(|t| {
            let u = b.iter().find(|u| u.net == t.net)?;
            let (fa, fb) = (t.finals(), u.finals());
            let mw = stats::mann_whitney(&fa, &fb);
            Some(TypeComparison {
                id: t.net.id,
                peaks: (t.peak(), u.peak()),
                means: (t.mean(), u.mean()),
                p: mw.p,
                effect_r: mw.effect_r,
            })
        })
        .collect();
    Ok(FolderComparison {
        ours_dir: a_dir.to_path_buf(),
        other_dir: b_dir.to_path_buf(),
        labels: (la, lb),
        batching: (batching_of(a), batching_of(b)),
        differ,
        rows,
    })
}

/// Per type, peak and mean of the two folders side by side, with the test between their
/// final bests and its effect size, into `md` and comparison.csv.
pub(super) fn render(md: &mut String, out: &mut Output, c: &FolderComparison) {
    let ((la, lb), (ma, mb)) = (&c.labels, &c.batching);
    let settings = if c.differ.is_empty() {
        "The two folders have the same settings (type and seed aside).".to_string()
    } else {
        format!(
            "**The two folders differ in {} setting(s)**: {}. They are two experiments; read each difference below as the effect of all of these together.",
            c.differ.len(),
            c.differ.join("; ")
        )
    };
    let _ = writeln!(
        md,
        "\n## Comparison with `{}` (batching `{mb}`)\n\nOurs (`{}`, batching `{ma}`) beside the other folder's. {settings} p: two-sided Mann-Whitney U between the two sets of final bests; r: its effect size (rank-biserial, 2U/(n1 n2) - 1: +1 when every final best of ours is above every one of the other's, -1 the reverse).\n\n| type | peak ({la}) | peak ({lb}) | mean ({la}) | mean ({lb}) | p | r |\n|---|---|---|---|---|---|---|",
        c.other_dir.display(),
        c.ours_dir.display()
    );
    let mut csv = CsvFile::new(&[
        "type", "peak_a", "peak_b", "mean_a", "mean_b", "p", "effect_r",
    ]);
    for t in &c.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:+.2} |",
            t.id,
            f2(t.peaks.0),
            f2(t.peaks.1),
            f2(t.means.0),
            f2(t.means.1),
            stats::p_text(t.p),
            t.effect_r
        );
        csv.row([
            t.id.to_string(),
            t.peaks.0.to_string(),
            t.peaks.1.to_string(),
            t.means.0.to_string(),
            t.means.1.to_string(),
            t.p.to_string(),
            t.effect_r.to_string(),
        ]);
    }
    out.csv("comparison.csv", csv);
}

pub(super) fn batching_of(t: &[TypeResult]) -> String {
    let modes: std::collections::BTreeSet<&str> = t
        .iter()
        .flat_map(|t| t.runs.iter().map(|r| r.spec.batching.name()))
        .collect();
    modes.into_iter().collect::<Vec<_>>().join("+")
}
