//! The champion records, peak.json and final_best.json: a genome, the fitness its evaluation
//! gave, the key of that evaluation's fresh PNN weights (docs/model.md section 5) and, since
//! format 2, the run's settings and the build that made it, so that the file replays to its
//! recorded fitness wherever it is copied.

use super::{format_of, MadeBy, FORMAT};
use crate::error::{input, Error, Result};
use crate::genome::Genome;
use crate::rng::WeightsKey;
use serde_json::{json, Value as Json};
use std::path::Path;

/// A genome with where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Champion {
    pub fitness: f64,
    pub genome: Genome,
    /// The run's seed.
    pub seed: u64,
    /// Evaluation index (0-based) that produced it.
    pub evaluation: u64,
    /// The generation it was made in: evaluation / population (paper: / 100).
    pub generation: u64,
}

/// Which of a run's two champions a record is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The best evaluation of the whole run (Table 2).
    Peak,
    /// The fittest member of the last population (Table 3).
    FinalBest,
}

impl Which {
    pub fn name(self) -> &'static str {
        match self {
            Which::Peak => "peak",
            Which::FinalBest => "final_best",
        }
    }
    /// The record's file name in a run folder.
    pub fn file_name(self) -> &'static str {
        match self {
            Which::Peak => "peak.json",
            Which::FinalBest => "final_best.json",
        }
    }
    pub fn parse(s: &str) -> Option<Which> {
        [Which::Peak, Which::FinalBest]
            .into_iter()
            .find(|w| w.name() == s)
    }
}

impl Champion {
    /// The key of the evaluation's fresh PNN weights: replaying with it gives the recorded
    /// fitness.
    pub fn weights_key(&self) -> WeightsKey {
        WeightsKey {
            seed: self.seed,
            evaluation: self.evaluation,
        }
    }

    /// The champion alone (the checkpoint's form, and the core of a record).
    pub fn to_json(&self) -> Json {
        json!({
            "fitness": self.fitness,
            "generation": self.generation,
            "evaluation": self.evaluation,
            "weights_key": {"type": self.genome.net.id, "seed": self.seed, "evaluation": self.evaluation},
            "genome": self.genome.to_json(),
        })
    }

    /// The self-contained record written into a run folder: the champion, which one it is,
    /// the run's settings object (run.json without provenance) and the build.
    pub(crate) fn to_record(&self, which: Which, settings: &Json) -> Json {
        let mut j = json!({
            "format": FORMAT,
            "record": which.name(),
            "type": self.genome.net.id,
            "seed": self.seed,
        });
        let o = j.as_object_mut().expect("an object");
        if let Json::Object(core) = self.to_json() {
            o.extend(core);
        }
        o.insert("settings".into(), settings.clone());
        o.insert(
            "made_by".into(),
            serde_json::to_value(MadeBy::this_build()).expect("serialises"),
        );
        j
    }

    /// Parse a champion (either form).
    pub fn from_json(j: &Json, ctx: &str) -> Result<Champion> {
        format_of(j, ctx)?;
        let bad = || Error::Input(format!("{ctx}: malformed champion record"));
        let genome = Genome::from_json(j.get("genome").ok_or_else(bad)?, ctx)?;
        let evaluation = j.get("evaluation").and_then(Json::as_u64).ok_or_else(bad)?;
        let key = j.get("weights_key").ok_or_else(|| {
            Error::Input(format!(
                "{ctx}: no `weights_key` (a file of gaswalk before version 2 of the model); replay the bare genome with --weights-key SEED:EVALUATION"
            ))
        })?;
        let seed = key.get("seed").and_then(Json::as_u64).ok_or_else(bad)?;
        if key.get("evaluation").and_then(Json::as_u64) != Some(evaluation)
            || key.get("type").and_then(Json::as_str) != Some(genome.net.id)
        {
            return input(format!(
                "{ctx}: `weights_key` disagrees with the record's evaluation or genome type"
            ));
        }
        // a record's top-level type (format 2) must be its genome's: a record edited to say
        // another type would otherwise replay silently as the genome's
        if let Some(t) = j.get("type") {
            if t.as_str() != Some(genome.net.id) {
                return input(format!(
                    "{ctx}: the record says type {t}, its genome is of type {}: an edited or damaged record",
                    genome.net.id
                ));
            }
        }
        let fitness = j.get("fitness").and_then(Json::as_f64).ok_or_else(bad)?;
        if !fitness.is_finite() {
            return input(format!(
                "{ctx}: the recorded fitness is not a finite number"
            ));
        }
        // records before the GA's parameters were settings have a population of 100
        let generation = j
            .get("generation")
            .and_then(Json::as_u64)
            .unwrap_or(evaluation / crate::settings::POPULATION as u64);
        Ok(Champion {
            fitness,
            seed,
            evaluation,
            generation,
            genome,
        })
    }
}

/// Read a champion record (peak.json, final_best.json) of any format.
pub fn read_champion(path: &Path) -> Result<Champion> {
    let ctx = path.display().to_string();
    Champion::from_json(&super::read_json(path)?, &ctx)
}
