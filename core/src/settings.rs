//! Study settings from a TOML config file (every key optional) and the command line; the
//! command line wins. See README.md "Configuration" for a commented example.

use crate::error::{input, Error, Result};
use crate::genome::types::NetType;
use crate::readings::{self, Evaluation, Readings};
use gaswalk_kernels::biped::model::BipedModel;
use gaswalk_kernels::biped::model::FallHeight;
use gaswalk_kernels::nets::layout::GasNetInput;

/// The paper's grid side and population (the defaults of [`GaParams`]).
pub(crate) const GRID: usize = 10;
pub const POPULATION: usize = GRID * GRID;

/// The GA's own parameters (docs/model.md section 5; a config's `[ga]` table). The paper's
/// values are the default, and a run.json names them (as `"ga"`) only when one differs, so
/// every record of the paper's GA is unchanged. The tournament of three (a principal and two
/// co-competitors) is the algorithm itself and not a parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct GaParams {
    /// Cells per side of the toroidal grid; the population is grid x grid. Paper: 10.
    pub grid: usize,
    /// A co-competitor is reached by a random walk of uniform length 1..=walk_max king
    /// moves from the principal. Paper: 4.
    pub walk_max: usize,
    /// round(mutated_fraction x N) distinct nodes are mutated in every child. Paper: 0.2.
    pub mutated_fraction: f64,
    /// A real gene moves by large_step x its range with probability large_step_chance,
    /// else by small_step x its range. Paper: 0.04, 0.2, 0.01.
    pub large_step: f64,
    pub large_step_chance: f64,
    pub small_step: f64,
    /// An ordered or nominal gene moves to a neighbouring value with this probability, else
    /// it is redrawn among the others. Paper: 0.8.
    pub neighbour_chance: f64,
    /// A time constant's exponent moves by one with this probability, else its fraction is
    /// redrawn. Paper: 0.2.
    pub tau_exponent_chance: f64,
    /// When the principal is not the fittest member: the two fittest are crossed with this
    /// probability, else the fitter is copied (then mutated). Paper: 1 (always crossed).
    pub crossover_chance: f64,
}

impl Default for GaParams {
    fn default() -> Self {
        GaParams {
            grid: GRID,
            walk_max: 4,
            mutated_fraction: 0.2,
            large_step: 0.04,
            large_step_chance: 0.2,
            small_step: 0.01,
            neighbour_chance: 0.8,
            tau_exponent_chance: 0.2,
            crossover_chance: 1.0,
        }
    }
}

/// The keys of `[ga]`, in record order, with what each allows.
pub(crate) const GA_KEYS: [(&str, &str); 9] = [
    ("grid", "an integer in 3..=100"),
    ("walk_max", "an integer in 1..=20"),
    ("mutated_fraction", "a number in [0, 1]"),
    ("large_step", "a number in (0, 1]"),
    ("large_step_chance", "a number in [0, 1]"),
    ("small_step", "a number in (0, 1]"),
    ("neighbour_chance", "a number in [0, 1]"),
    ("tau_exponent_chance", "a number in [0, 1]"),
    ("crossover_chance", "a number in [0, 1]"),
];

impl GaParams {
    /// grid x grid.
    pub fn population(&self) -> usize {
        self.grid * self.grid
    }

    /// Nodes mutated per child of an N-node network: round(mutated_fraction x N).
    pub fn mutated_nodes(&self, cells: usize) -> usize {
        (self.mutated_fraction * cells as f64).round() as usize
    }

    /// The parameters as run.json's `"ga"` object (every key), or `None` for the paper's.
    pub fn to_json(&self) -> Option<serde_json::Value> {
        (*self != GaParams::default()).then(|| {
            let mut o = serde_json::Map::new();
            for (k, _) in GA_KEYS {
                o.insert(k.into(), self.value(k).expect("a key of GA_KEYS"));
            }
            serde_json::Value::Object(o)
        })
    }

    /// The value of `key` as run.json writes it (`None`: not a key of `[ga]`).
    pub fn value(&self, key: &str) -> Option<serde_json::Value> {
        Some(match key {
            "grid" => self.grid.into(),
            "walk_max" => self.walk_max.into(),
            "mutated_fraction" => self.mutated_fraction.into(),
            "large_step" => self.large_step.into(),
            "large_step_chance" => self.large_step_chance.into(),
            "small_step" => self.small_step.into(),
            "neighbour_chance" => self.neighbour_chance.into(),
            "tau_exponent_chance" => self.tau_exponent_chance.into(),
            "crossover_chance" => self.crossover_chance.into(),
            _ => return None,
        })
    }

    /// Set `key` to `v` (a config's or a run.json's number; `None`: the value given is not
    /// a number); errors say what the key allows.
    pub fn set(&mut self, key: &str, v: Option<f64>, ctx: &str) -> Result<()> {
        let Some((_, allows)) = GA_KEYS.iter().find(|(k, _)| *k == key) else {
            let keys: Vec<&str> = GA_KEYS.iter().map(|(k, _)| *k).collect();
            return input(format!(
                "{ctx}: unknown key `ga.{key}` (the keys of [ga]: {})",
                keys.join(", ")
            ));
        };
        let Some(v) = v.filter(|v| v.is_finite()) else {
            return input(format!(
                "{ctx}: ga.{key} must be {allows}, got a value that is not a number"
            ));
        };
        let bad = || input(format!("{ctx}: ga.{key} must be {allows}, got {v}"));
        let whole = |lo: f64, hi: f64| v.fract() == 0.0 && (lo..=hi).contains(&v);
        let unit = (0.0..=1.0).contains(&v);
        match key {
            "grid" if whole(3.0, 100.0) => self.grid = v as usize,
            "walk_max" if whole(1.0, 20.0) => self.walk_max = v as usize,
            "mutated_fraction" if unit => self.mutated_fraction = v,
            "large_step" if unit && v > 0.0 => self.large_step = v,
            "large_step_chance" if unit => self.large_step_chance = v,
            "small_step" if unit && v > 0.0 => self.small_step = v,
            "neighbour_chance" if unit => self.neighbour_chance = v,
            "tau_exponent_chance" if unit => self.tau_exponent_chance = v,
            "crossover_chance" if unit => self.crossover_chance = v,
            _ => return bad(),
        }
        Ok(())
    }

    /// A `[ga]` table (or a run.json's `"ga"` object) applied over the paper's values.
    pub(crate) fn from_pairs<'a>(
        pairs: impl IntoIterator<Item = (&'a str, Option<f64>)>,
        ctx: &str,
    ) -> Result<GaParams> {
        let mut g = GaParams::default();
        for (k, v) in pairs {
            g.set(k, v, ctx)?;
        }
        Ok(g)
    }
}

/// How tournaments are grouped into evaluation batches (docs/model.md section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Batching {
    /// Bit-identical to the sequential algorithm.
    Exact,
    /// All 100 tournaments of a pseudo-generation drawn against its starting population.
    Generation,
}

impl Batching {
    pub fn name(self) -> &'static str {
        match self {
            Batching::Exact => "exact",
            Batching::Generation => "generation",
        }
    }
    pub fn parse(s: &str) -> Option<Batching> {
        match s {
            "exact" => Some(Batching::Exact),
            "generation" => Some(Batching::Generation),
            _ => None,
        }
    }
}

/// Settings that decide an evaluation's result.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSettings {
    pub model: BipedModel,
    pub gasnet_input: GasNetInput,
    /// The other contested readings of the paper (the fall height is in `model`).
    pub readings: Readings,
    /// Network steps per trial (800 = 20 s).
    pub steps: usize,
    /// SIMD lane width: 1, 8 or 16 (results are identical; only speed differs).
    pub lane_width: usize,
    /// One trial per evaluation (the paper's protocol) or five under variation.
    pub evaluation: Evaluation,
}

impl Default for EvalSettings {
    fn default() -> Self {
        EvalSettings {
            model: BipedModel::default(),
            gasnet_input: GasNetInput::Paper,
            readings: Readings::default(),
            steps: 800,
            lane_width: if cfg!(target_feature = "avx512f") {
                16
            } else {
                8
            },
            evaluation: Evaluation::Paper,
        }
    }
}

impl EvalSettings {
    /// The model of trial `k` of an evaluation ([`Evaluation::trials`]): the run's own model
    /// with the trial's one constant changed; an error names the trial if the body refuses it.
    pub fn trial_model(&self, k: usize) -> Result<BipedModel> {
        let t = self.evaluation.trials()[k];
        let mut m = self.model.clone();
        if let Some(name) = t.constant {
            let own = m.get(name).expect("a trial varies a listed constant");
            let v = if t.divide {
                own / t.factor
            } else {
                own * t.factor
            };
            m.set(name, v).and_then(|_| m.validate()).map_err(|e| {
                Error::Input(format!(
                    "the trial \"{}\" of evaluation \"varied\": {e}",
                    t.name
                ))
            })?;
        }
        Ok(m)
    }

    /// The models of every trial of one evaluation, in trial order.
    pub fn trial_models(&self) -> Result<Vec<BipedModel>> {
        (0..self.evaluation.trials().len())
            .map(|k| self.trial_model(k))
            .collect()
    }

    /// Trials per evaluation.
    pub fn trials_per_evaluation(&self) -> usize {
        self.evaluation.trials().len()
    }
}

/// Everything that decides a run's results.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub net: &'static NetType,
    pub seed: u64,
    pub generations: u64,
    pub batching: Batching,
    pub eval: EvalSettings,
    /// The GA's parameters (the paper's by default).
    pub ga: GaParams,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub generations: u64,
    pub batching: Batching,
    pub eval: EvalSettings,
    pub ga: GaParams,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            generations: 200,
            batching: Batching::Exact,
            eval: EvalSettings::default(),
            ga: GaParams::default(),
        }
    }
}

macro_rules! define_study_file {
    ($($key:ident: $ty:ident),+ $(,)?) => {
        /// A study config file as written: every key optional, unknown keys rejected by
        /// serde. Values stay raw here (strings, integers, the `[model]` table) so that
        /// [`Settings::from_toml`] can check each one with a message naming the key and what
        /// it allows. The readings' keys come from the table `readings::each_reading`.
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct StudyFile {
            generations: Option<u64>,
            batching: Option<String>,
            gasnet_input: Option<String>,
            fall: Option<String>,
            evaluation: Option<String>,
            trial_steps: Option<u64>,
            lane_width: Option<u64>,
            model: Option<toml::Table>,
            ga: Option<toml::Table>,
            $($key: Option<String>,)+
        }

        impl StudyFile {
            /// The readings given, as (key, value), in [`crate::readings::KEYS`] order.
            fn readings(&self) -> [(&'static str, &Option<String>); crate::readings::KEYS.len()] {
                [$((stringify!($key), &self.$key)),+]
            }
        }
    };
}
crate::readings::each_reading!(define_study_file);

/// A TOML document into a derived struct; errors say where, in the words of the other
/// parsers ("unknown key", the keys allowed).
pub(crate) fn from_toml_text<T: serde::de::DeserializeOwned>(text: &str, ctx: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map(|sp| {
                let line = text[..sp.start.min(text.len())].matches('\n').count() + 1;
                let content = text.lines().nth(line - 1).unwrap_or("").trim();
                format!(" (line {line}: `{content}`)")
            })
            .unwrap_or_default();
        let msg = e.message().trim().replace("unknown field", "unknown key");
        let kind = if msg.starts_with("unknown key")
            || msg.starts_with("invalid type")
            || msg.starts_with("invalid value")
        {
            ""
        } else {
            "not valid TOML: "
        };
        Error::Input(format!("{ctx}{at}: {kind}{msg}"))
    })
}

/// The values of `gasnet_input`, the default first.
pub const GASNET_INPUTS: [&str; 3] = ["paper", "source_input", "original"];
/// The values of `fall`, the default first.
pub const FALLS: [&str; 2] = ["com", "hip"];

pub fn gasnet_input_name(g: GasNetInput) -> &'static str {
    match g {
        GasNetInput::Paper => "paper",
        GasNetInput::SourceInput => "source_input",
        GasNetInput::Original => "original",
    }
}

pub(crate) fn fall_name(f: FallHeight) -> &'static str {
    match f {
        FallHeight::Com => "com",
        FallHeight::Hip => "hip",
    }
}

pub(crate) fn parse_gasnet_input(s: &str) -> Option<GasNetInput> {
    match s {
        "paper" => Some(GasNetInput::Paper),
        "source_input" => Some(GasNetInput::SourceInput),
        "original" => Some(GasNetInput::Original),
        _ => None,
    }
}

pub(crate) fn parse_fall(s: &str) -> Option<FallHeight> {
    match s {
        "com" => Some(FallHeight::Com),
        "hip" => Some(FallHeight::Hip),
        _ => None,
    }
}

/// The SIMD lane widths a study can run at (`evolution::engine::at_lane_width`).
pub(crate) const LANE_WIDTHS: [usize; 3] = [1, 8, 16];

pub fn check_lane_width(w: usize) -> Result<usize> {
    if LANE_WIDTHS.contains(&w) {
        Ok(w)
    } else {
        input(format!("lane width must be 1, 8 or 16, got {w}"))
    }
}

pub fn check_generations(g: u64) -> Result<u64> {
    if (1..=1_000_000).contains(&g) {
        Ok(g)
    } else {
        input(format!("generations must be in 1..=1000000, got {g}"))
    }
}

/// What a surface asks for, before any check, every key optional: a config file's keys
/// ([`Settings::from_toml`]) or the Python module's arguments build one, and
/// [`SettingsInput::build`] checks it, so both surfaces share every check and every message.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SettingsInput {
    pub generations: Option<u64>,
    pub batching: Option<String>,
    pub gasnet_input: Option<String>,
    pub fall: Option<String>,
    pub evaluation: Option<String>,
    pub trial_steps: Option<u64>,
    pub lane_width: Option<u64>,
    pub model: Option<crate::config::ModelInput>,
    /// The readings of docs/model.md section 8 (not gasnet_input or fall), by key.
    pub readings: Vec<(String, String)>,
    /// `[ga]`: (key, number; `None` for a value that is not a number).
    pub ga: Vec<(String, Option<f64>)>,
}

impl SettingsInput {
    /// The checked settings; errors name the key and are prefixed `ctx`.
    pub fn build(&self, ctx: &str) -> Result<Settings> {
        let mut s = Settings::default();
        if let Some(g) = self.generations {
            s.generations =
                check_generations(g).map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        }
        if let Some(b) = &self.batching {
            s.batching = Batching::parse(b).ok_or_else(|| {
                Error::Input(format!(
                    "{ctx}: batching must be \"exact\" or \"generation\", got \"{b}\""
                ))
            })?;
        }
        if let Some(g) = &self.gasnet_input {
            s.eval.gasnet_input =
                readings::parse_value(ctx, "gasnet_input", g, &GASNET_INPUTS, parse_gasnet_input)?;
        }
        for (key, value) in &self.readings {
            s.eval.readings.set(key, value, ctx)?;
        }
        if let Some(n) = self.trial_steps {
            if !(1..=100_000).contains(&n) {
                return input(format!("{ctx}: trial_steps must be in 1..=100000, got {n}"));
            }
            s.eval.steps = n as usize;
        }
        if let Some(w) = self.lane_width {
            s.eval.lane_width =
                check_lane_width(w as usize).map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        }
        if let Some(m) = &self.model {
            crate::config::apply_model(&mut s.eval.model, m, ctx)?;
        }
        // after [model], which may replace the whole model with a preset
        if let Some(fall) = &self.fall {
            s.eval.model.fall_height =
                readings::parse_value(ctx, "fall", fall, &FALLS, parse_fall)?;
        }
        if let Some(e) = &self.evaluation {
            s.eval.evaluation =
                readings::parse_value(ctx, "evaluation", e, Evaluation::VALUES, Evaluation::parse)?;
        }
        s.ga = GaParams::from_pairs(self.ga.iter().map(|(k, v)| (k.as_str(), *v)), ctx)?;
        // every trial's body must be one the model accepts (a varied study of a body at the
        // edge of a bound would otherwise fail in its first evaluation)
        s.eval
            .trial_models()
            .map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        Ok(s)
    }
}

impl Settings {
    /// The settings of a config file's text (every key optional).
    pub fn from_toml(text: &str, ctx: &str) -> Result<Settings> {
        let f: StudyFile = from_toml_text(text, ctx)?;
        SettingsInput {
            generations: f.generations,
            batching: f.batching.clone(),
            gasnet_input: f.gasnet_input.clone(),
            fall: f.fall.clone(),
            evaluation: f.evaluation.clone(),
            trial_steps: f.trial_steps,
            lane_width: f.lane_width,
            model: f.model.as_ref().map(crate::config::ModelInput::of_table),
            ga: f
                .ga
                .iter()
                .flatten()
                .map(|(k, v)| {
                    let number = v.as_integer().map(|i| i as f64).or_else(|| v.as_float());
                    (k.clone(), number)
                })
                .collect(),
            readings: f
                .readings()
                .into_iter()
                .filter_map(|(k, v)| v.clone().map(|v| (k.to_string(), v)))
                .collect(),
        }
        .build(ctx)
    }
}

/// The most seeds one range of a seed list holds.
pub(crate) const MAX_SEED_RANGE: u64 = 100_001;

/// Parse a seed list: inclusive ranges and commas, e.g. "0-4,7".
pub fn parse_seeds(s: &str) -> Result<Vec<u64>> {
    let mut out = Vec::new();
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() > 1 && parts.iter().any(|p| p.is_empty()) {
        return input(format!(
            "bad seed list `{s}`: an empty item between commas; use numbers, inclusive ranges and commas, e.g. 0-4,7"
        ));
    }
    for part in parts.into_iter().filter(|p| !p.is_empty()) {
        let bad = || {
            Error::Input(format!(
                "bad seed list `{s}`: use numbers, inclusive ranges and commas, e.g. 0-4,7"
            ))
        };
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b): (u64, u64) = (
                    a.trim().parse().map_err(|_| bad())?,
                    b.trim().parse().map_err(|_| bad())?,
                );
                if a > b {
                    return input(format!(
                        "bad seed list `{s}`: the range {a}-{b} runs backwards; write it {b}-{a}"
                    ));
                }
                if b - a >= MAX_SEED_RANGE {
                    return input(format!(
                        "bad seed list `{s}`: the range {a}-{b} holds {} seeds; one range holds at most {MAX_SEED_RANGE}",
                        (b - a).saturating_add(1)
                    ));
                }
                out.extend(a..=b);
            }
            None => out.push(part.parse().map_err(|_| bad())?),
        }
    }
    if out.is_empty() {
        return input(format!("empty seed list `{s}`"));
    }
    let mut seen = std::collections::HashSet::new();
    out.retain(|x| seen.insert(*x));
    Ok(out)
}

/// The grid of a study: which network types, which seeds; parsed once, from the list texts
/// a user writes (`--types 1R,6R`, `--seeds 0-4,7`, a sweep file's `types` and `seeds`).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Each type once, in the order given ("all": Table 1's order).
    pub types: Vec<&'static crate::genome::types::NetType>,
    /// Each seed once, in the order given.
    pub seeds: Vec<u64>,
}

impl Grid {
    pub fn parse(types: &str, seeds: &str) -> Result<Grid> {
        Ok(Grid {
            types: parse_types(types)?,
            seeds: parse_seeds(seeds)?,
        })
    }
}

/// Parse a type list: "all" or comma-separated ids.
pub fn parse_types(s: &str) -> Result<Vec<&'static crate::genome::types::NetType>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(crate::genome::types::all().iter().collect());
    }
    let mut out = Vec::new();
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() > 1 && parts.iter().any(|p| p.is_empty()) {
        return input(format!(
            "bad type list `{s}`: an empty item between commas; give ids separated by commas, e.g. 1R,6R (`gaswalk types` lists them), or all"
        ));
    }
    for id in parts.into_iter().filter(|p| !p.is_empty()) {
        let t = crate::genome::types::find(id)?;
        if !out.contains(&t) {
            out.push(t);
        }
    }
    if out.is_empty() {
        return input("empty type list");
    }
    Ok(out)
}

/// A shard "K/N" (1 <= K <= N).
pub fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let bad = || {
        Error::Input(format!(
            "bad shard `{s}`: use K/N with 1 <= K <= N, e.g. 2/8"
        ))
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The shard `--shard K/N` asks for, else the one of a Slurm job array (its variables read
/// by `env`), else none.
pub fn shard_of(
    flag: Option<&str>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<Option<(usize, usize)>> {
    match flag {
        Some(x) => parse_shard(x).map(Some),
        None => shard_from_slurm(env),
    }
}

/// The shard from Slurm's job-array variables, when present.
pub fn shard_from_slurm(env: impl Fn(&str) -> Option<String>) -> Result<Option<(usize, usize)>> {
    let (id, count) = match (env("SLURM_ARRAY_TASK_ID"), env("SLURM_ARRAY_TASK_COUNT")) {
        (Some(id), Some(count)) => (id, count),
        (None, None) => return Ok(None),
        // half an array job would otherwise run the whole study in every task
        (Some(_), None) => {
            return input(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not: set both (a Slurm job array sets both), or pass --shard K/N",
            )
        }
        (None, Some(_)) => {
            return input(
                "SLURM_ARRAY_TASK_COUNT is set but SLURM_ARRAY_TASK_ID is not: set both (a Slurm job array sets both), or pass --shard K/N",
            )
        }
    };
    let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
    let p = |v: &str, name: &str| {
        v.trim()
            .parse::<usize>()
            .map_err(|_| Error::Input(format!("{name}={v} is not a number")))
    };
    let (id, count, min) = (
        p(&id, "SLURM_ARRAY_TASK_ID")?,
        p(&count, "SLURM_ARRAY_TASK_COUNT")?,
        p(&min, "SLURM_ARRAY_TASK_MIN")?,
    );
    if id < min || id - min + 1 > count {
        return input(format!(
            "Slurm array task {id} is outside min {min}, count {count}"
        ));
    }
    Ok(Some((id - min + 1, count)))
}

/// The runs of shard k of n: run i (in type-major, seed-minor order) goes to shard i mod n.
pub(crate) fn shard_select<T: Clone>(items: &[T], shard: Option<(usize, usize)>) -> Vec<T> {
    match shard {
        None => items.to_vec(),
        Some((k, n)) => items
            .iter()
            .enumerate()
            .filter(|(i, _)| i % n == k - 1)
            .map(|(_, x)| x.clone())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{ModelInput, SettingValue};

    /// The config file and the Python module build settings through the same builder: the
    /// same inputs give the same settings, and the same refusal in the same words.
    #[test]
    fn a_config_file_and_the_builder_agree_value_for_value_and_word_for_word() {
        let toml = "trial_steps = 40\narc_direction = \"outputs\"\nfall = \"hip\"\n[model]\npreset = \"calibrated-v2\"\nfriction_mu = 0.7\n";
        let built = SettingsInput {
            trial_steps: Some(40),
            fall: Some("hip".into()),
            readings: vec![("arc_direction".into(), "outputs".into())],
            model: Some(ModelInput {
                preset: Some(SettingValue::Text("calibrated-v2".into())),
                constants: vec![("friction_mu".into(), SettingValue::Float(0.7))],
            }),
            ..SettingsInput::default()
        }
        .build("x")
        .unwrap();
        let parsed = Settings::from_toml(toml, "x").unwrap();
        assert_eq!(built, parsed);
        assert_ne!(parsed, Settings::default());
        assert_eq!(parsed.eval.model.friction_mu, 0.7);
        assert_eq!(parsed.eval.model.hip_torque_limit, 80.0, "the preset's");
        let refused = |input: SettingsInput, toml: &str| {
            let a = input.build("x").unwrap_err().to_string();
            assert_eq!(a, Settings::from_toml(toml, "x").unwrap_err().to_string());
            a
        };
        let m = refused(
            SettingsInput {
                readings: vec![("pnn_signs".into(), "maybe".into())],
                ..SettingsInput::default()
            },
            "pnn_signs = \"maybe\"\n",
        );
        assert!(m.contains("pnn_signs"), "{m}");
        let m = refused(
            SettingsInput {
                model: Some(ModelInput {
                    preset: None,
                    constants: vec![("gravity".into(), SettingValue::Text("x".into()))],
                }),
                ..SettingsInput::default()
            },
            "[model]\ngravity = \"x\"\n",
        );
        assert!(
            m.contains("[model].gravity must be a number, got \"x\""),
            "{m}"
        );
    }
}
