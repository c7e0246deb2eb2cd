//! summary.json, written by `gaswalk replay`: the trial's result in full precision (the
//! printed title rounds it), what was replayed and under which settings.

use super::MadeBy;
use serde::Serialize;

/// One replay's summary.
#[derive(Clone, Debug, Serialize)]
pub struct ReplaySummary {
    pub format: u64,
    /// The genome file replayed, as given.
    pub genome_file: String,
    /// The genome's content hash (`Genome::hash`, hex): outputs of another genome are refused.
    pub genome_hash: String,
    #[serde(rename = "type")]
    pub net_type: String,
    pub weights_key: String,
    /// Where the settings came from ("the record", "run.json beside it", "--config FILE", "defaults").
    pub settings_from: String,
    pub fitness: f64,
    /// The fitness the record holds, when it holds one.
    pub recorded_fitness: Option<f64>,
    /// Under `evaluation = "varied"`: every trial's fitness, the worst and the one shown
    /// (`fitness` is then the evaluation's, the worst trial's; the other fields the shown one's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trials: Option<TrialsSummary>,
    pub ending: &'static str,
    pub duration_s: f64,
    pub network_steps: usize,
    pub substeps: usize,
    pub made_by: MadeBy,
}

/// The trials of a varied replay, as summary.json gives them.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TrialsSummary {
    /// (name, m) in trial order.
    pub fitness: Vec<(&'static str, f64)>,
    pub worst: &'static str,
    pub shown: &'static str,
}

impl TrialsSummary {
    /// The trials `each` (name, m), the worst and the shown one by index; `None` for a single
    /// trial (the paper's protocol: summary.json as before).
    pub fn of(each: &[(&'static str, f64)], worst: usize, shown: usize) -> Option<TrialsSummary> {
        (each.len() > 1).then(|| TrialsSummary {
            fitness: each.to_vec(),
            worst: each[worst].0,
            shown: each[shown].0,
        })
    }
}

impl ReplaySummary {
    pub fn to_text(&self) -> String {
        super::pretty(&serde_json::to_value(self).expect("summary serialises"))
    }
}

/// The `genome_hash` of a summary.json's text, if it is one.
pub fn genome_hash_of(text: &str) -> Option<String> {
    let j: serde_json::Value = serde_json::from_str(text).ok()?;
    j.get("genome_hash")?.as_str().map(String::from)
}
