//! A run's settings as typed rows, and the settings in which two runs differ: what
//! resumption, extension, `--force`'s journal, the archive's check of a record and the
//! report's "one experiment" compare (docs/model.md section 12).
//!
//! The rows are generated from the tables that define the settings: the body's constants
//! from `PARAMS`, the readings from `each_reading!` (`Readings::entries`), the GA from
//! `GaParams`'s keys; each row is a typed value (a name, a count, a number) under its
//! run.json key, and two runs are compared row by row as values, so a record of an older
//! format (a key it lacks reads as this build reads it) compares as what it means, never as
//! JSON text. A value prints as run.json writes it.

use crate::genome::types::NetType;
use crate::settings::{fall_name, gasnet_input_name, RunSpec, GA_KEYS};
use gaswalk_kernels::biped::model::PARAMS;
use serde_json::Value as Json;
use std::fmt;

/// One setting's value, typed.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A name out of a closed list (a network type, a reading, the batching mode).
    Name(&'static str),
    Count(u64),
    Number(f64),
}

impl fmt::Display for Value {
    /// As run.json writes it: a name quoted, a number as serde_json writes an f64.
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Value::Name(s) => write!(f, "{}", Json::from(*s)),
            Value::Count(n) => write!(f, "{n}"),
            Value::Number(x) => write!(f, "{}", Json::from(*x)),
        }
    }
}

/// One row: run.json's key (`model.friction_mu`, `readings.sensor_layout`, `ga.grid`) and
/// its value.
pub type Row = (String, Value);

/// Every setting of `spec` that decides its results, in run.json's order. (`population`
/// is left out: it is `ga.grid` squared.)
pub fn rows(spec: &RunSpec) -> Vec<Row> {
    let name = |k: &str, v: &'static str| (k.to_string(), Value::Name(v));
    let net: &'static NetType = spec.net;
    let mut out = vec![
        name("type", net.id),
        ("seed".into(), Value::Count(spec.seed)),
        ("generations".into(), Value::Count(spec.generations)),
        name("batching", spec.batching.name()),
        name("gasnet_input", gasnet_input_name(spec.eval.gasnet_input)),
        name("fall", fall_name(spec.eval.model.fall_height)),
        name("evaluation", spec.eval.evaluation.name()),
    ];
    for (k, v) in spec.eval.readings.entries() {
        out.push((format!("readings.{k}"), Value::Name(v)));
    }
    out.push(("trial_steps".into(), Value::Count(spec.eval.steps as u64)));
    for (k, _) in GA_KEYS {
        let v = spec.ga.value(k).expect("a key of GA_KEYS");
        let v = match v.as_u64() {
            Some(n) if !v.is_f64() => Value::Count(n),
            _ => Value::Number(v.as_f64().expect("a number")),
        };
        out.push((format!("ga.{k}"), v));
    }
    for p in PARAMS {
        let v = spec.eval.model.get(p.name).expect("a listed parameter");
        out.push((format!("model.{}", p.name), Value::Number(v)));
    }
    out
}

/// Rows a comparison leaves out: none, the type and the seed (one experiment of many runs),
/// or the generation count (an extension changes only that).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aside {
    Nothing,
    TypeAndSeed,
    Generations,
}

impl Aside {
    fn leaves_out(self, key: &str) -> bool {
        match self {
            Aside::Nothing => false,
            Aside::TypeAndSeed => key == "type" || key == "seed",
            Aside::Generations => key == "generations",
        }
    }
}

/// The settings in which `a` and `b` differ (`aside` left out), each as
/// "key (first: x, second: y)" with the words given for the two sides, in run.json's order.
pub fn differences(a: &RunSpec, b: &RunSpec, aside: Aside, words: (&str, &str)) -> Vec<String> {
    differences_named(a, b, |k| (!aside.leaves_out(k)).then_some(k), words)
}

/// The differing rows that `name` names (`None`: left out), each under the name it gives,
/// e.g. `|k| k.strip_prefix("model.")` for the body's constants by their own names.
pub fn differences_named(
    a: &RunSpec,
    b: &RunSpec,
    name: impl for<'k> Fn(&'k str) -> Option<&'k str>,
    words: (&str, &str),
) -> Vec<String> {
    rows(a)
        .iter()
        .zip(rows(b).iter())
        .filter_map(|((k, x), (_, y))| {
            let shown = name(k)?;
            (x != y).then(|| format!("{shown} ({}: {x}, {}: {y})", words.0, words.1))
        })
        .collect()
}
