//! What a report finds, as typed values: the analysed runs, Tables 2-3 and the correlations,
//! the censuses of the champions (gaits, robustness, a varied study's trials), the
//! Mann-Whitney tests, the eleven verdicts with their support and the comparison with
//! another folder. `analyse` reads the folders and computes; it writes nothing. The
//! renderers (`report::render`) and the sweep's summary (`Summary::of`) read only this.

use crate::error::{Error, Result};
use crate::report::censuses::{GaitCensus, RobustnessCensus, VariedCensus};
use crate::report::compare::{compare_folders, FolderComparison};
use crate::report::load::{analyse_runs, check_one_experiment, drop_unreproduced, TypeResult};
use crate::report::mann_whitney::{pair_tests, PairTests};
use crate::report::principal;
use crate::report::protocols;
use crate::report::tables::{compare_with_paper, Comparison};
use std::path::{Path, PathBuf};

/// Everything a report says, before it is written down.
pub struct Findings {
    pub(super) results_dir: PathBuf,
    /// Per type (Table 1 order), the runs that passed the checks, analysed.
    pub(super) runs: Vec<TypeResult>,
    /// The runs left out, each with its reason ("Not included").
    pub(super) complaints: Vec<String>,
    /// Runs of other settings pooled (`--allow-mixed`).
    pub(super) pooled: bool,
    pub(super) tables: Comparison,
    /// The censuses of the runs' peak genomes: gaits, robustness, a varied study's trials.
    pub(super) gaits: GaitCensus,
    pub(super) robustness: RobustnessCensus,
    pub(super) varied: Option<VariedCensus>,
    pub(super) mann_whitney: PairTests,
    pub(super) principal: Vec<principal::Judgement>,
    pub(super) support: Vec<principal::Support>,
    pub(super) other: Option<Other>,
}

/// The `--compare` folder, and what it is to this one.
pub(super) enum Other {
    /// The same experiment under the other evaluation protocol: analysed in full.
    Protocols(Box<protocols::ProtocolComparison>),
    /// Another folder (the other batching mode, or with --allow-mixed another experiment).
    Folders(FolderComparison),
}

/// Read, check and analyse `results_dir` (and the folder to compare with); every refusal
/// happens here, before the report writes anything.
pub fn analyse(results_dir: &Path, compare: Option<&Path>, allow_mixed: bool) -> Result<Findings> {
    let (mut runs, mut complaints) = crate::report::load::load(results_dir)?;
    if !allow_mixed {
        check_one_experiment(&runs)?;
    }
    // the folder to compare with is read before anything is analysed: a bad --compare is
    // refused at once
    let other = compare
        .map(|d| crate::report::load::load(d).map(|r| (d, r)))
        .transpose()?;
    analyse_runs(&mut runs);
    drop_unreproduced(&mut runs, &mut complaints);
    if runs.is_empty() {
        return Err(Error::Input(format!(
            "{}: no run passed the checks ({})",
            results_dir.display(),
            complaints.join("; ")
        )));
    }
    for c in &complaints {
        crate::say!("warning: {c}");
    }
    let robustness = RobustnessCensus::of(&runs);
    let other = match other {
        None => None,
        Some((dir, (mut other, mut other_complaints))) => {
            let same_experiment = protocols::protocols_differ_only(&runs, &other);
            if same_experiment {
                // the same experiment under the other protocol: both analysed in full
                analyse_runs(&mut other);
                drop_unreproduced(&mut other, &mut other_complaints);
            }
            for c in &other_complaints {
                crate::say!("warning: {c}");
            }
            Some(if same_experiment {
                Other::Protocols(Box::new(protocols::compare_protocols(
                    &runs,
                    &robustness,
                    dir,
                    &other,
                )))
            } else {
                Other::Folders(compare_folders(
                    results_dir,
                    &runs,
                    dir,
                    &other,
                    allow_mixed,
                )?)
            })
        }
    };
    Ok(Findings {
        results_dir: results_dir.to_path_buf(),
        tables: compare_with_paper(&runs),
        gaits: GaitCensus::of(&runs),
        robustness,
        varied: VariedCensus::of(&runs),
        mann_whitney: pair_tests(&runs),
        principal: principal::judge(&runs),
        support: principal::support(&runs),
        runs,
        complaints,
        pooled: allow_mixed,
        other,
    })
}
