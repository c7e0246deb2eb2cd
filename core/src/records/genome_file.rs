//! Opening a genome file with the settings it was evaluated under: the one path by which
//! replay, draw, inspect, the report and the Python module learn what a genome is, which
//! weights key and which settings reproduce its recorded fitness (docs/model.md section 12,
//! "Provenance").
//!
//! A genome file is a bare genome (`gaswalk random-genome`, an Encoding's decode: no fitness,
//! no settings, evaluated under the defaults or what the user gives) or a champion record.
//! A record's settings come from the record itself (format 2), else from the run.json beside
//! it (format 1, in its run folder); a format-1 record moved away from its run.json is
//! refused unless the user gives settings, never evaluated under silent defaults.

use super::champion::{Champion, Which};
use super::run_record::{parse_run_record, read_run_record, RunRecord};
use crate::error::{Error, Result};
use crate::genome::Genome;
use crate::rng::WeightsKey;
use crate::settings::EvalSettings;
use serde_json::Value as Json;
use std::path::{Path, PathBuf};

/// Where the settings of an evaluation came from.
#[derive(Clone, Debug, PartialEq)]
pub enum SettingsFrom {
    /// Embedded in the champion record (format 2).
    Record,
    /// The run.json beside a format-1 record.
    RunJsonBeside(PathBuf),
    /// Given by the user (`--config FILE`, Python keywords): named so.
    Given(String),
    /// A bare genome with nothing given: the built-in defaults.
    Defaults,
}

impl SettingsFrom {
    pub fn describe(&self) -> String {
        match self {
            SettingsFrom::Record => "the record's own settings".into(),
            SettingsFrom::RunJsonBeside(p) => format!("the run.json beside it ({})", p.display()),
            SettingsFrom::Given(s) => s.clone(),
            SettingsFrom::Defaults => "the default settings".into(),
        }
    }
}

/// A champion record as opened.
#[derive(Clone, Debug)]
pub struct Record {
    pub champion: Champion,
    pub which: Option<Which>,
    /// The run's settings, from the record or the run.json beside it; `None` for a
    /// format-1 record away from its run folder.
    pub run: Option<(RunRecord, SettingsFrom)>,
}

/// A genome file as opened.
#[derive(Clone, Debug)]
pub struct GenomeFile {
    /// The path given, or a label ("genome") for text.
    pub source: String,
    pub genome: Genome,
    /// `None` for a bare genome.
    pub record: Option<Record>,
    /// A result record wrapped without its weights key (before model version 2).
    pub keyless_record: bool,
}

/// Read a genome file: a bare genome or a champion record, with its settings.
pub fn open_genome(path: &Path) -> Result<GenomeFile> {
    if let Some(m) = super::archived::archived_in(path) {
        return Err(Error::Input(format!(
            "{}: no such file; it is kept in an archive: `gaswalk archive unpack {}` writes it",
            path.display(),
            m.display()
        )));
    }
    let text = crate::files::read_to_string(path)?;
    let beside = path
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .map(|p| p.join("run.json"));
    parse_genome_file(&text, &path.display().to_string(), beside.as_deref())
}

/// The text of a genome file; `run_json_beside` is where a format-1 record's run.json would
/// be (none for text that came from elsewhere).
pub fn parse_genome_file(
    text: &str,
    ctx: &str,
    run_json_beside: Option<&Path>,
) -> Result<GenomeFile> {
    let j = super::parse_json(text, ctx)?;
    // a run's other files are not genomes: say which file to give instead
    if j.get("genome").is_none() && j.get("nodes").is_none() {
        let what = if j.get("trial_steps").is_some() && j.get("model").is_some() {
            Some("a run.json (a run's settings)")
        } else if j.get("population").is_some() && j.get("evaluations").is_some() {
            Some("a checkpoint")
        } else {
            None
        };
        if let Some(what) = what {
            return Err(Error::Input(format!(
                "{ctx}: {what}, not a genome file; give the peak.json or final_best.json beside it"
            )));
        }
    }
    let Some(inner) = j.get("genome") else {
        return Ok(GenomeFile {
            source: ctx.into(),
            genome: Genome::from_json(&j, ctx)?,
            record: None,
            keyless_record: false,
        });
    };
    if j.get("weights_key").is_none() {
        return Ok(GenomeFile {
            source: ctx.into(),
            genome: Genome::from_json(inner, ctx)?,
            record: None,
            keyless_record: true,
        });
    }
    let champion = Champion::from_json(&j, ctx)?;
    // format 2 names the record; a format-1 file is known by its name in the run folder
    let which = j
        .get("record")
        .and_then(Json::as_str)
        .and_then(Which::parse)
        .or_else(|| {
            Path::new(ctx)
                .file_stem()
                .and_then(|s| s.to_str())
                .and_then(Which::parse)
        });
    let run = match j.get("settings") {
        Some(s) => Some((
            parse_run_record(s.clone(), &format!("{ctx}, its `settings`"))?,
            SettingsFrom::Record,
        )),
        None => match run_json_beside.filter(|p| p.is_file()) {
            Some(p) => Some((read_run_record(p)?, SettingsFrom::RunJsonBeside(p.into()))),
            None => None,
        },
    };
    if let Some((r, from)) = &run {
        if r.spec.net.id != champion.genome.net.id || r.spec.seed != champion.seed {
            return Err(Error::Input(format!(
                "{ctx}: a {} record of seed {}, but {} says type {} seed {}: it is not this record's run. Give its settings with --config FILE",
                champion.genome.net.id,
                champion.seed,
                from.describe(),
                r.spec.net.id,
                r.spec.seed
            )));
        }
    }
    Ok(GenomeFile {
        source: ctx.into(),
        genome: champion.genome.clone(),
        record: Some(Record {
            champion,
            which,
            run,
        }),
        keyless_record: false,
    })
}

/// What the user gave beside the file.
#[derive(Clone, Debug, Default)]
pub struct Given {
    /// Settings given (with a description of where from, e.g. "--config c.toml").
    pub settings: Option<(EvalSettings, String)>,
    pub weights_key: Option<WeightsKey>,
}

/// What a recorded fitness promises about a replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FitnessCheck {
    /// Nothing recorded (a bare genome).
    Nothing,
    /// Under the record's own settings and key: the replay must give these bits.
    Exact(f64),
    /// Under settings or a key the user gave: both numbers are printed.
    Compare(f64),
}

/// One evaluation of a genome file, ready to run.
#[derive(Clone, Debug)]
pub struct Evaluation {
    pub genome: Genome,
    pub key: WeightsKey,
    pub eval: EvalSettings,
    pub settings_from: SettingsFrom,
    pub check: FitnessCheck,
}

/// The key a bare genome is evaluated with when none is given (docs/model.md section 5).
pub const NO_KEY: WeightsKey = WeightsKey {
    seed: 0,
    evaluation: 0,
};

impl GenomeFile {
    /// A genome that came from no file (an Encoding's decode, a random draw).
    pub fn bare(genome: Genome) -> GenomeFile {
        GenomeFile {
            source: "genome".into(),
            genome,
            record: None,
            keyless_record: false,
        }
    }

    /// The weights key to evaluate with: the one given, else the recorded one, else 0:0 for
    /// a bare genome; a 3R/4R record without its key is refused (its trial is unknown).
    pub fn weights_key(&self, given: Option<WeightsKey>) -> Result<WeightsKey> {
        let fresh_weights = self.genome.net.family.draws_fresh_weights();
        if self.keyless_record && fresh_weights && given.is_none() {
            return Err(Error::Input(format!(
                "{}: a {} result record without its `weights_key`: the initial weights of its evaluation cannot be known, so a replay would not give its recorded fitness. Pass --weights-key SEED:EVALUATION",
                self.source, self.genome.net.id
            )));
        }
        let recorded = self.record.as_ref().map(|r| r.champion.weights_key());
        Ok(given.or(recorded).unwrap_or(NO_KEY))
    }

    /// The settings and key to evaluate this genome with: what the user gave, else the
    /// record's; a record whose settings cannot be found, or a 3R/4R record without its
    /// weights key, is refused with what to supply.
    pub fn evaluation(&self, given: Given) -> Result<Evaluation> {
        let key = self.weights_key(given.weights_key)?;
        let recorded_key = self.record.as_ref().map(|r| r.champion.weights_key());
        let same_key = recorded_key == Some(key);
        let (eval, settings_from, check) = match (&given.settings, &self.record) {
            (Some((eval, from)), rec) => (
                eval.clone(),
                SettingsFrom::Given(from.clone()),
                rec.as_ref()
                    .map_or(FitnessCheck::Nothing, |r| FitnessCheck::Compare(r.champion.fitness)),
            ),
            (None, Some(rec)) => match &rec.run {
                Some((run, from)) => (
                    run.spec.eval.clone(),
                    from.clone(),
                    if same_key {
                        FitnessCheck::Exact(rec.champion.fitness)
                    } else {
                        FitnessCheck::Compare(rec.champion.fitness)
                    },
                ),
                None => {
                    return Err(Error::Input(format!(
                        "{}: a champion record of an older gaswalk (record format 1) away from its run folder: the body, readings and trial length it was evaluated under are in the run.json it left behind. Copy that run.json beside it, or give the run's settings with --config FILE",
                        self.source
                    )))
                }
            },
            (None, None) => (
                EvalSettings::default(),
                SettingsFrom::Defaults,
                FitnessCheck::Nothing,
            ),
        };
        Ok(Evaluation {
            genome: self.genome.clone(),
            key,
            eval,
            settings_from,
            check,
        })
    }

    /// A name for this genome's outputs that another genome's cannot take: the record's
    /// type, seed and which record it is ("6R-seed0-peak"), else the file's stem.
    pub fn output_stem(&self) -> String {
        match &self.record {
            Some(r) => format!(
                "{}-seed{}-{}",
                self.genome.net.id,
                r.champion.seed,
                r.which
                    .map(Which::name)
                    .map(String::from)
                    .unwrap_or_else(|| format!("evaluation{}", r.champion.evaluation))
            ),
            None => Path::new(&self.source)
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("genome")
                .to_string(),
        }
    }
}

impl Evaluation {
    /// Hold a replayed fitness to the record: under the record's own settings a different
    /// number is an error naming both; under given settings both are returned as a line.
    pub(crate) fn check_fitness(&self, source: &str, replayed: f64) -> Result<Option<String>> {
        match self.check {
            FitnessCheck::Nothing => Ok(None),
            FitnessCheck::Exact(recorded) if recorded.to_bits() == replayed.to_bits() => Ok(None),
            FitnessCheck::Exact(recorded) => Err(Error::Input(format!(
                "{source}: the replay gives fitness {replayed} m, the record says {recorded} m under {}: the record was edited or damaged, or made by a build whose results differ (see its `made_by`)",
                self.settings_from.describe()
            ))),
            FitnessCheck::Compare(recorded) => Ok(Some(format!(
                "recorded fitness {recorded} m (under the run's own settings); replayed {replayed} m under {}",
                self.settings_from.describe()
            ))),
        }
    }
}
