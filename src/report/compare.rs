//! The report's comparison with another results folder (`--compare`).
use crate::error::Result;
use crate::files::CsvFile;
use crate::records::run_record::differing_settings;
use crate::report::load::experiment_of;
use crate::report::load::TypeResult;
use crate::report::stats;
use crate::report::tables::f2;
use std::fmt::Write;
use std::path::Path;

/// Per type, peak and mean of two results folders side by side (typically the `exact` and
/// `generation` batching modes), with a Mann-Whitney U test between their final bests.
pub(super) fn compare_section(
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
    // every setting in which the two differ (type and seed aside), so that two experiments
    // are never read as one
    let differ = match (
        a.first().and_then(|t| t.runs.first()),
        b.first().and_then(|t| t.runs.first()),
    ) {
        (Some(x), Some(y)) => differing_settings(
            &experiment_of(&x.settings),
            &experiment_of(&y.settings),
            (la.as_str(), lb.as_str()),
        ),
        _ => Vec::new(),
    };
    let settings = if differ.is_empty() {
        "The two folders have the same settings (type and seed aside).".to_string()
    } else {
        format!(
            "**The two folders differ in {} setting(s)**: {}. They are two experiments; read each difference below as the effect of all of these together.",
            differ.len(),
            differ.join("; ")
        )
    };
    let _ = writeln!(
        md,
        "\n## Comparison with `{}` (batching `{mb}`)\n\nOurs (`{}`, batching `{ma}`) beside the other folder's. {settings} p: two-sided Mann-Whitney U between the two sets of final bests; r: its effect size (rank-biserial, 2U/(n1 n2) - 1: +1 when every final best of ours is above every one of the other's, -1 the reverse).\n\n| type | peak ({la}) | peak ({lb}) | mean ({la}) | mean ({lb}) | p | r |\n|---|---|---|---|---|---|---|",
        b_dir.display(),
        a_dir.display()
    );
    let mut csv = CsvFile::new(&[
        "type", "peak_a", "peak_b", "mean_a", "mean_b", "p", "effect_r",
    ]);
    for t in a {
        let Some(u) = b.iter().find(|u| u.net == t.net) else {
            continue;
        };
        let (fa, fb) = (t.finals(), u.finals());
        let mw = stats::mann_whitney(&fa, &fb);
        let p = mw.p;
        let r = 2.0 * mw.u / (fa.len() * fb.len()) as f64 - 1.0;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:+.2} |",
            t.net.id,
            f2(t.peak()),
            f2(u.peak()),
            f2(t.mean()),
            f2(u.mean()),
            stats::p_text(p),
            r
        );
        csv.row([
            t.net.id.to_string(),
            t.peak().to_string(),
            u.peak().to_string(),
            t.mean().to_string(),
            u.mean().to_string(),
            p.to_string(),
            r.to_string(),
        ]);
    }
    csv.write(path)
}

pub(super) fn batching_of(t: &[TypeResult]) -> String {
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
