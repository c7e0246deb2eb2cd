//! Every file gaswalk writes and reads back, one owner each (docs/model.md section 12,
//! "Records"): run.json ([`run_record`]), the champion records peak.json and
//! final_best.json ([`champion`]), generations.csv ([`generations`]), the checkpoint
//! ([`checkpoint`]), the replay's summary.json ([`summary`]), and the one way to open any
//! genome file with the settings it was evaluated under ([`genome_file`]).
//!
//! Every record written from now on carries [`FORMAT`] and [`MadeBy`] (crate version, model
//! version, source commit). Resuming and extending a run are keyed on the settings (and a
//! format this build can read), never on the crate version. Records of format 1 (gaswalk
//! 0.1.0, without a format number) still read.

pub mod archived;
pub mod champion;
pub mod checkpoint;
pub mod force_journal;
pub mod generations;
pub mod genome_file;
pub mod machine;
pub mod run_record;
pub mod run_settings;
pub mod summary;
pub mod timing;

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value as Json;
use std::path::Path;

/// The crate's version (Cargo.toml).
pub(crate) const CRATE_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The model's version (CHANGELOG.md): what a study computes. Bumped whenever a result of
/// the same settings would change.
pub const MODEL_VERSION: u32 = 3;
/// The source commit this build was made from (build.rs); "-modified" when the code had
/// uncommitted changes, "unknown" outside a git checkout.
pub(crate) const COMMIT: &str = env!("GASWALK_COMMIT");
/// The format of the records this build writes. Format 1: gaswalk 0.1.0's files, which name
/// no format (and whose champion records carry no settings).
pub const FORMAT: u64 = 2;

/// The build that made a record.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MadeBy {
    pub gaswalk: String,
    pub model_version: u32,
    pub commit: String,
}

impl MadeBy {
    pub fn this_build() -> MadeBy {
        MadeBy {
            gaswalk: CRATE_VERSION.into(),
            model_version: MODEL_VERSION,
            commit: COMMIT.into(),
        }
    }
    /// "gaswalk 0.3.0 (model 3, commit 0123abcd4567)".
    pub fn describe(&self) -> String {
        format!(
            "gaswalk {} (model {}, commit {})",
            self.gaswalk, self.model_version, self.commit
        )
    }
}

/// `gaswalk --version`: "0.3.0 (model 3, commit 0123abcd4567, record format 2)".
pub fn version_line() -> &'static str {
    static LINE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    LINE.get_or_init(|| {
        format!("{CRATE_VERSION} (model {MODEL_VERSION}, commit {COMMIT}, record format {FORMAT})")
    })
}

/// Keys that say who wrote a record, not what it holds: never compared as settings.
pub const PROVENANCE_KEYS: [&str; 3] = ["format", "gaswalk_version", "made_by"];

/// A record's format: 1 when it names none; a newer format than this build writes is refused.
pub(crate) fn format_of(j: &Json, ctx: &str) -> Result<u64> {
    match j.get("format") {
        None => Ok(1),
        Some(v) => match v.as_u64() {
            Some(f) if (1..=FORMAT).contains(&f) => Ok(f),
            Some(f) => Err(Error::Input(format!(
                "{ctx}: record format {f} is newer than this build reads (format {FORMAT}, gaswalk {CRATE_VERSION}); use a newer gaswalk"
            ))),
            None => Err(Error::Input(format!(
                "{ctx}: `format` must be a whole number, got {v}"
            ))),
        },
    }
}

/// Who made a record: its `made_by`, else the `gaswalk_version` of a format-1 file.
pub fn made_by_text(j: &Json) -> String {
    if let Some(m) = j
        .get("made_by")
        .and_then(|m| serde_json::from_value::<MadeBy>(m.clone()).ok())
    {
        return m.describe();
    }
    match j.get("gaswalk_version").and_then(Json::as_str) {
        // format 1 (no model version or commit): the words reports have always printed
        Some(v) => format!("gaswalk {v}"),
        None => "an unknown build".into(),
    }
}

/// JSON text as gaswalk writes it: pretty, with a final newline.
pub fn pretty(j: &Json) -> String {
    let mut s = serde_json::to_string_pretty(j).expect("JSON values serialise");
    s.push('\n');
    s
}

/// Parse JSON text; the error names `ctx`.
pub(crate) fn parse_json(text: &str, ctx: &str) -> Result<Json> {
    serde_json::from_str(text).map_err(|e| Error::Input(format!("{ctx}: not valid JSON: {e}")))
}

/// Read and parse a JSON file.
pub(crate) fn read_json(path: &Path) -> Result<Json> {
    parse_json(
        &crate::files::read_to_string(path)?,
        &path.display().to_string(),
    )
}
