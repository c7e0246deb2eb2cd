//! checkpoint.json: a run's whole state between generations (not a result: a run resumes
//! from it and gives byte-identical result files). Compact JSON, ~370 kB for 100 genomes.

use super::champion::Champion;
use super::generations::GenerationRecord;
use super::{format_of, FORMAT};
use crate::error::{Error, Result};
use serde_json::{json, Value as Json};

/// What a checkpoint holds.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Checkpoint {
    /// The run's settings object (run.json without provenance).
    pub settings: Json,
    pub evaluations: u64,
    pub warnings: u64,
    /// m: fitness of each cell.
    pub fitness: Vec<f64>,
    /// Evaluation index that produced each cell's genome.
    pub born: Vec<u64>,
    /// Each cell's genome as its flat numbers (`Genome::to_flat`).
    pub population: Vec<Vec<f64>>,
    pub peak: Option<Champion>,
    pub history: Vec<GenerationRecord>,
}

impl Checkpoint {
    pub fn to_text(&self) -> String {
        json!({
            "format": FORMAT,
            "settings": self.settings,
            "evaluations": self.evaluations,
            "warnings": self.warnings,
            "fitness": self.fitness,
            "born": self.born,
            "population": self.population,
            "peak": self.peak.as_ref().map(Champion::to_json),
            "history": self.history.iter().map(|h| h.to_numbers().to_vec()).collect::<Vec<_>>(),
        })
        .to_string()
    }

    /// Parse a checkpoint's text; every error says how to get out (delete it).
    pub fn parse(text: &str, ctx: &str) -> Result<Checkpoint> {
        let bad = |what: &str| {
            Error::Input(format!(
                "{ctx}: malformed checkpoint ({what}); delete it to start the run afresh"
            ))
        };
        let j: Json = serde_json::from_str(text).map_err(|e| {
            Error::Input(format!(
                "{ctx}: not valid JSON ({e}); delete it to start the run afresh"
            ))
        })?;
        format_of(&j, ctx)?;
        let numbers =
            |v: &Json| -> Option<Vec<f64>> { v.as_array()?.iter().map(Json::as_f64).collect() };
        let list = |key: &str| j.get(key).and_then(numbers).ok_or_else(|| bad(key));
        let population = j
            .get("population")
            .and_then(Json::as_array)
            .ok_or_else(|| bad("population"))?
            .iter()
            .map(|g| numbers(g).ok_or_else(|| bad("population")))
            .collect::<Result<Vec<_>>>()?;
        let history = j
            .get("history")
            .and_then(Json::as_array)
            .ok_or_else(|| bad("history"))?
            .iter()
            .map(|h| {
                // a NaN peak (none yet) is written as null
                let a: Option<Vec<f64>> = h
                    .as_array()
                    .map(|a| a.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect());
                a.and_then(|a| <[f64; 7]>::try_from(a).ok())
                    .map(GenerationRecord::from_numbers)
                    .ok_or_else(|| bad("history"))
            })
            .collect::<Result<Vec<_>>>()?;
        let peak = match j.get("peak") {
            Some(Json::Null) | None => None,
            Some(p) => Some(Champion::from_json(p, ctx)?),
        };
        let count = |key: &str| j.get(key).and_then(Json::as_u64).ok_or_else(|| bad(key));
        Ok(Checkpoint {
            settings: j.get("settings").cloned().unwrap_or(Json::Null),
            evaluations: count("evaluations")?,
            warnings: count("warnings")?,
            fitness: list("fitness")?,
            born: list("born")?.into_iter().map(|v| v as u64).collect(),
            population,
            peak,
            history,
        })
    }
}
