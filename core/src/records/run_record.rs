//! run.json: every setting that decides a run's results, and who made it.
//!
//! The settings part (type, seed, generations, batching, the readings, the trial length,
//! the body) is what resumption, extension and the report compare, as typed values
//! ([`RunRecord::spec`], `records::run_settings`); the provenance keys
//! ([`super::PROVENANCE_KEYS`]) are never compared. The same settings object is embedded in
//! every champion record written since format 2, so a record carries its own settings.

use super::{format_of, MadeBy, FORMAT};
use crate::error::{Error, Result};
use crate::genome::types;
use crate::readings::Evaluation;
use crate::settings::{
    fall_name, gasnet_input_name, parse_fall, parse_gasnet_input, Batching, EvalSettings, GaParams,
    RunSpec,
};
use gaswalk_kernels::biped::model::PARAMS;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value as Json};
use std::path::Path;

/// run.json as stored. Format 1 files have `gaswalk_version` and no `format` or `made_by`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RunFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gaswalk_version: Option<String>,
    #[serde(rename = "type")]
    pub net_type: String,
    pub seed: u64,
    pub generations: u64,
    pub batching: String,
    pub gasnet_input: String,
    pub fall: String,
    /// The evaluation protocol (docs/model.md section 13); absent: the paper's, one trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evaluation: Option<String>,
    pub readings: Map<String, Json>,
    pub trial_steps: u64,
    pub population: u64,
    /// The GA's parameters when any is not the paper's (docs/model.md section 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ga: Option<Map<String, Json>>,
    pub model: Map<String, Json>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_by: Option<MadeBy>,
}

/// The settings object of a run (run.json without its provenance), in run.json's key order.
pub fn settings_json(spec: &RunSpec) -> Json {
    let mut j = run_json(spec);
    strip_provenance(&mut j);
    j
}

/// run.json of a run this build makes.
pub fn run_json(spec: &RunSpec) -> Json {
    let mut model = Map::new();
    for p in PARAMS {
        let v = spec.eval.model.get(p.name).expect("listed parameter");
        model.insert(p.name.into(), Json::from(v));
    }
    let mut readings = Map::new();
    for (k, v) in spec.eval.readings.entries() {
        readings.insert(k.into(), Json::from(v));
    }
    let file = RunFile {
        format: Some(FORMAT),
        gaswalk_version: None,
        net_type: spec.net.id.into(),
        seed: spec.seed,
        generations: spec.generations,
        batching: spec.batching.name().into(),
        gasnet_input: gasnet_input_name(spec.eval.gasnet_input).into(),
        fall: fall_name(spec.eval.model.fall_height).into(),
        evaluation: (spec.eval.evaluation != Evaluation::Paper)
            .then(|| spec.eval.evaluation.name().into()),
        readings,
        trial_steps: spec.eval.steps as u64,
        population: spec.ga.population() as u64,
        ga: spec.ga.to_json().and_then(|j| j.as_object().cloned()),
        model,
        made_by: Some(MadeBy::this_build()),
    };
    serde_json::to_value(file).expect("run.json serialises")
}

/// Remove the keys that say who wrote a record.
pub(crate) fn strip_provenance(j: &mut Json) {
    if let Some(o) = j.as_object_mut() {
        for k in super::PROVENANCE_KEYS {
            o.remove(k);
        }
    }
}

/// A run.json object without its provenance: what two runs compare.
pub(crate) fn settings_of(j: &Json) -> Json {
    let mut j = j.clone();
    strip_provenance(&mut j);
    j
}

/// A run.json read back and checked: the file as read and the run's settings, typed.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// The file as read (settings and provenance).
    pub json: Json,
    /// The run's settings: what two runs compare (`records::run_settings`). The lane
    /// width, which decides no result and is not recorded, is the default.
    pub spec: RunSpec,
    pub format: u64,
}

impl RunRecord {
    /// The settings object (without provenance).
    pub fn settings(&self) -> Json {
        settings_of(&self.json)
    }
}

/// A settings object (run.json, the settings a champion record or a checkpoint embeds,
/// FORCE_TO.json) as typed settings, checked as [`parse_run_record`] checks run.json.
pub fn spec_of(json: &Json, ctx: &str) -> Result<RunSpec> {
    Ok(parse_run_record(json.clone(), ctx)?.spec)
}

/// Read run.json (any format this build knows).
pub fn read_run_record(path: &Path) -> Result<RunRecord> {
    let ctx = path.display().to_string();
    parse_run_record(super::read_json(path)?, &ctx)
}

/// A run.json object (or the settings embedded in a champion record) checked and typed.
pub fn parse_run_record(json: Json, ctx: &str) -> Result<RunRecord> {
    let format = format_of(&json, ctx)?;
    let file: RunFile = serde_json::from_value(json.clone())
        .map_err(|e| Error::Input(format!("{ctx}: not a run.json record: {e}")))?;
    let net = types::find(&file.net_type).map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
    let batching = Batching::parse(&file.batching)
        .ok_or_else(|| Error::Input(format!("{ctx}: run.json has no valid `batching`")))?;
    let eval = eval_of(&file, ctx)?;
    let ga = ga_of(&file, ctx)?;
    Ok(RunRecord {
        json,
        spec: RunSpec {
            net,
            seed: file.seed,
            generations: file.generations,
            batching,
            eval,
            ga,
        },
        format,
    })
}

/// The GA's parameters of a run.json (the paper's when it names none; written only when not
/// the paper's, so a `"ga"` object equal to them is not a record of this build); its
/// population must be theirs.
fn ga_of(file: &RunFile, ctx: &str) -> Result<GaParams> {
    let ga = match &file.ga {
        None => GaParams::default(),
        Some(o) => {
            let g = GaParams::from_pairs(o.iter().map(|(k, v)| (k.as_str(), v.as_f64())), ctx)?;
            if g == GaParams::default() {
                return Err(Error::Input(format!(
                    "{ctx}: run.json's `ga` names the paper's values; it is written only when one differs"
                )));
            }
            g
        }
    };
    if file.population != ga.population() as u64 {
        return Err(Error::Input(format!(
            "{ctx}: run.json's population {} is not the grid's {} x {}",
            file.population, ga.grid, ga.grid
        )));
    }
    Ok(ga)
}

/// Evaluation settings of a run from its run.json object.
pub fn eval_from_run_json(j: &Json, ctx: &str) -> Result<EvalSettings> {
    let file: RunFile = serde_json::from_value(j.clone())
        .map_err(|e| Error::Input(format!("{ctx}: not a run.json record: {e}")))?;
    eval_of(&file, ctx)
}

fn eval_of(file: &RunFile, ctx: &str) -> Result<EvalSettings> {
    let bad = |what: &str| Error::Input(format!("{ctx}: run.json has no valid `{what}`"));
    let mut s = EvalSettings {
        steps: file.trial_steps as usize,
        ..EvalSettings::default()
    };
    s.gasnet_input = parse_gasnet_input(&file.gasnet_input).ok_or_else(|| bad("gasnet_input"))?;
    for (k, v) in &file.model {
        let v = v.as_f64().ok_or_else(|| bad(k))?;
        s.model
            .set(k, v)
            .map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
    }
    s.model.fall_height = parse_fall(&file.fall).ok_or_else(|| bad("fall"))?;
    if let Some(e) = &file.evaluation {
        // written only when not the paper's: "paper" spelled out is not a record of this build
        s.evaluation = Evaluation::parse(e)
            .filter(|e| *e != Evaluation::Paper)
            .ok_or_else(|| bad("evaluation"))?;
    }
    for (k, v) in &file.readings {
        let v = v.as_str().ok_or_else(|| bad(k))?;
        if !s.readings.set(k, v, ctx)? {
            return Err(bad(k));
        }
    }
    s.trial_models()
        .map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
    Ok(s)
}
