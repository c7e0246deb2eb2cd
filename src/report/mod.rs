//! `gaswalk report`: reads every finished run of a results folder and writes Tables 1-3 with
//! the paper's values beside ours, fitness curves, Mann-Whitney U tests, Spearman rank
//! correlations with the paper, gait analysis, Figures 1-2 and the judgement of the paper's
//! eleven principal results (docs/model.md sections 6, 10).

pub(crate) mod calibration;
pub(crate) mod ceiling;
pub mod census;
pub(crate) mod censuses;
mod compare;
pub mod cyclic;
pub(crate) mod figures;
pub(crate) mod findings;
mod gaits;
mod lead;
pub mod load;
mod mann_whitney;
pub(crate) mod network;
pub(crate) mod numbers;
pub(crate) mod output;
pub(crate) mod paper;
pub(crate) mod peaks;
pub mod plots;
pub(crate) mod principal;
mod protocols;
pub(crate) mod robustness;
pub mod stats;
pub(crate) mod summary;
pub(crate) mod sweep;
mod tables;
mod verdicts;

use crate::error::Result;
use crate::files::write_atomic;
use crate::genome::types;
use crate::report::findings::{analyse, Findings, Other};
use crate::report::output::Output;
use crate::report::summary::Summary;
use std::path::{Path, PathBuf};

/// A section of report.md: renders its part of the findings into the text and its files.
type Section = fn(&Findings, &mut String, &mut Output);

/// report.md, section by section, in the order it reads (a new section: one function in its
/// own file and one line here).
const SECTIONS: &[Section] = &[
    |f, md, _| {
        // the opening, with "What evolved" after its first part (before the settings per
        // type and the runs not included)
        let mut opening = String::new();
        let at = lead::header(
            &mut opening,
            &f.results_dir,
            &f.runs,
            &f.complaints,
            f.pooled,
        );
        let rest = opening.split_off(at);
        let rho_words =
            (f.tables.correlation.enough_types).then_some(&f.tables.correlation.rho_words);
        md.push_str(&opening);
        md.push_str(&lead::what_evolved(
            &f.runs,
            &f.principal,
            &f.support,
            rho_words,
        ));
        md.push_str(&rest);
    },
    |f, md, out| tables::render(md, out, &f.runs, &f.tables),
    |f, md, out| mann_whitney::render(md, out, &f.runs, &f.mann_whitney),
    |f, md, out| {
        let trial_s = &f.robustness.names.trial_s;
        gaits::census_section(md, out, &f.runs, &f.gaits, trial_s)
    },
    |f, md, out| {
        if let Some(v) = &f.varied {
            protocols::varied_section(md, out, &f.runs, v);
        }
    },
    |f, md, out| gaits::robustness_section(md, out, &f.runs, &f.robustness),
    |f, md, out| verdicts::render(md, out, &f.principal, &f.support),
    |f, md, out| match &f.other {
        Some(Other::Protocols(c)) => {
            let this = protocols::ThisStudy {
                gaits: &f.gaits,
                robustness: &f.robustness,
                principal: &f.principal,
                support: &f.support,
            };
            protocols::protocols_section(md, out, c, this)
        }
        Some(Other::Folders(c)) => compare::render(md, out, c),
        None => {}
    },
];

/// The figures section, last (drawn only when asked).
fn figures(f: &Findings, md: &mut String, out: &mut Output) -> Result<()> {
    figures::figures_section(md, out, &f.runs)
}

/// The whole report in memory: report.md's text and every other file it makes.
pub(crate) fn render(f: &Findings, with_figures: bool) -> Result<(String, Output)> {
    let (mut md, mut out) = (String::new(), Output::new());
    for section in SECTIONS {
        section(f, &mut md, &mut out);
    }
    if with_figures {
        figures(f, &mut md, &mut out)?;
    }
    Ok((md, out))
}

/// Whether `name` (below a report's folder) is a file a report makes and may remove when a
/// later report does not make it again: its figures (a type id, `gallery_` or
/// `best_gasnet_` first; PNG or SVG) and its optional tables.
fn owned_by_a_report(name: &Path) -> bool {
    let text = name.to_string_lossy();
    if let Some(figure) = text.strip_prefix("figures/") {
        return !figure.contains('/')
            && (figure.ends_with(".png") || figure.ends_with(".svg"))
            && (figure.starts_with("gallery_")
                || figure.starts_with("best_gasnet_")
                || figure
                    .split_once('_')
                    .is_some_and(|(id, _)| types::find(id).is_ok()));
    }
    ["comparison.csv", "protocols.csv", "varied_trials.csv"].contains(&text.as_ref())
}

/// The files of an earlier report in `dir` that a report owns.
fn earlier_report_files(dir: &Path) -> Vec<PathBuf> {
    let figures = std::fs::read_dir(dir.join("figures"))
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .map(|e| Path::new("figures").join(e.file_name()));
    let top = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .map(|e| PathBuf::from(e.file_name()));
    figures
        .chain(top)
        .filter(|name| owned_by_a_report(name))
        .filter(|name| std::fs::symlink_metadata(dir.join(name)).is_ok_and(|m| m.is_file()))
        .collect()
}

/// Write a rendered report into `out`: every file, then report.md last (its presence says
/// the report is whole), then the earlier report's own files this one did not make again
/// (a type no longer present, no --compare), so that the folder holds one report.
fn write(out: &Path, md: &str, files: &Output, with_figures: bool) -> Result<PathBuf> {
    crate::files::create_dir(out)?;
    // what a killed report left half-written (every file is renamed into place when complete)
    crate::files::remove_temporaries(out);
    crate::files::remove_temporaries(&out.join("figures"));
    // a report without figures leaves an earlier report's figures alone
    let earlier: Vec<PathBuf> = earlier_report_files(out)
        .into_iter()
        .filter(|n| with_figures || !n.starts_with("figures"))
        .collect();
    files.write_into(out)?;
    let path = out.join("report.md");
    write_atomic(&path, md.as_bytes())?;
    for name in earlier.iter().filter(|n| !files.has(n)) {
        let _ = std::fs::remove_file(out.join(name));
    }
    Ok(path)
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
pub(crate) fn write_report_summary(
    results_dir: &Path,
    out: &Path,
    figures: bool,
    compare: Option<&Path>,
    allow_mixed: bool,
) -> Result<(PathBuf, Summary)> {
    let findings = analyse(results_dir, compare, allow_mixed)?;
    let (md, files) = render(&findings, figures)?;
    let path = write(out, &md, &files, figures)?;
    Ok((path, Summary::of(&findings)))
}
