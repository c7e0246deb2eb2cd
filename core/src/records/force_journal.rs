//! The journal of a `--force` in a run folder (ARCHITECTURE.md "File safety"): the folder
//! `.replaced/` where the old run waits, the intent written before anything moves and the
//! mark written once every old file is in it. `evolution/run.rs` acts on it; this file says
//! what its files are.

use crate::settings::RunSpec;
use serde_json::Value as Json;

/// Where --force keeps the files it replaces until the new run finishes.
pub const FOLDER: &str = ".replaced";
/// Written into `.replaced/` once every old file is in it: from then on `.replaced/` holds
/// the finished run and the folder itself the forced run's partial files.
pub const SET_ASIDE_DONE: &str = "SET_ASIDE_DONE";
/// Written into `.replaced/` before anything is moved: the settings the force is to (its
/// run.json's settings object), so that an interrupted force is finished by its own command
/// and undone by the old one, whatever the kill point.
pub(crate) const FORCE_INTENT: &str = "FORCE_TO.json";
/// The text of [`SET_ASIDE_DONE`].
pub(crate) const SET_ASIDE_DONE_TEXT: &[u8] = b"the finished run a --force replaces\n";

/// The text of [`FORCE_INTENT`] for a force to `spec`.
pub(crate) fn intent_text(spec: &RunSpec) -> String {
    crate::records::pretty(&crate::records::run_record::settings_json(spec))
}

/// [`FORCE_INTENT`]'s settings, if the text is JSON.
pub(crate) fn read_intent(text: &str) -> Option<Json> {
    serde_json::from_str(text).ok()
}
