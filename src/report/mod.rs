//! `gaswalk report`: reads every finished run of a results folder and writes Tables 1-3 with
//! the paper's values beside ours, fitness curves, Mann-Whitney U tests, Spearman rank
//! correlations with the paper, gait analysis, Figures 1-2 and the judgement of the paper's
//! eleven principal results (docs/model.md sections 6, 10).

use crate::report::compare::compare_section;
use crate::report::figures::figures_section;
use crate::report::gaits::census_section;
use crate::report::gaits::robustness_section;
use crate::report::lead::header;
use crate::report::lead::what_evolved;
use crate::report::load::analyse_runs;
use crate::report::load::check_one_experiment;
use crate::report::load::drop_unreproduced;
use crate::report::mann_whitney::mann_whitney_section;
use crate::report::summary::Summary;
use crate::report::tables::tables_1_to_3;
use crate::report::verdicts::principal_section;
pub mod calibration;
pub mod ceiling;
pub mod census;
mod compare;
pub mod cyclic;
pub mod figures;
mod gaits;
mod lead;
pub mod load;
mod mann_whitney;
pub mod network;
pub mod numbers;
pub mod paper;
pub mod plots;
pub mod principal;
mod protocols;
pub mod robustness;
pub mod stats;
pub mod summary;
pub mod sweep;
mod tables;
mod verdicts;

use crate::error::{Error, Result};
use crate::files::write_atomic;
use crate::genome::types;
use std::path::{Path, PathBuf};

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
    let (mut types_res, mut complaints) = load::load(results_dir)?;
    if !allow_mixed {
        check_one_experiment(&types_res)?;
    }
    // the folder to compare with is read before anything is written: a bad --compare
    // leaves no report behind
    let other = compare.map(|d| load::load(d).map(|r| (d, r))).transpose()?;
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
