//! Model overrides: a `[model]` table of a config (or the `model` argument of Python) whose
//! keys are the documented constant names of `gaswalk_kernels::biped::model::PARAMS` (see
//! docs/model.md), as one typed [`ModelInput`] whichever surface gave it.

use crate::error::{input, Result};
use gaswalk_kernels::biped::model::BipedModel;
use gaswalk_kernels::biped::model::PRESETS;

/// A value a surface gave for a setting (a TOML value, a Python object), before any check.
#[derive(Clone, Debug, PartialEq)]
pub enum SettingValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    Text(String),
    /// Anything else (a list, a table), as the surface writes it: always refused.
    Other(String),
}

impl SettingValue {
    pub(crate) fn of_toml(v: &toml::Value) -> SettingValue {
        match v {
            toml::Value::Boolean(b) => SettingValue::Bool(*b),
            toml::Value::Integer(i) => SettingValue::Int(*i),
            toml::Value::Float(f) => SettingValue::Float(*f),
            toml::Value::String(s) => SettingValue::Text(s.clone()),
            other => SettingValue::Other(other.to_string()),
        }
    }
}

impl std::fmt::Display for SettingValue {
    /// As TOML writes the value (the messages quote what the user gave).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SettingValue::Bool(b) => write!(f, "{b}"),
            SettingValue::Int(i) => write!(f, "{i}"),
            SettingValue::Float(x) => write!(f, "{}", toml::Value::Float(*x)),
            SettingValue::Text(s) => write!(f, "{}", toml::Value::String(s.clone())),
            SettingValue::Other(t) => f.write_str(t),
        }
    }
}

/// The `[model]` table of a config, or the `model` argument of Python: a preset (applied
/// first) and constants by their documented names, in the order given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelInput {
    pub preset: Option<SettingValue>,
    pub constants: Vec<(String, SettingValue)>,
}

impl ModelInput {
    pub(crate) fn of_table(table: &toml::Table) -> ModelInput {
        ModelInput {
            preset: table.get("preset").map(SettingValue::of_toml),
            constants: table
                .iter()
                .filter(|(k, _)| k.as_str() != "preset")
                .map(|(k, v)| (k.clone(), SettingValue::of_toml(v)))
                .collect(),
        }
    }
}

/// Apply a model input to `model`: the preset, then every constant; unknown names and bad
/// values are errors naming the field, then the whole body is validated.
pub(crate) fn apply_model(model: &mut BipedModel, m: &ModelInput, context: &str) -> Result<()> {
    // a preset first, so that the explicit keys beside it override its constants
    if let Some(p) = &m.preset {
        let name = match p {
            SettingValue::Text(s) => s.as_str(),
            _ => "",
        };
        *model = BipedModel::preset(name).ok_or_else(|| {
            crate::error::Error::Input(format!(
                "{context}: [model].preset must be one of {}, got {p}",
                PRESETS
                    .iter()
                    .map(|p| format!("\"{}\"", p.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
    }
    for (key, value) in &m.constants {
        let v = match value {
            SettingValue::Float(f) => *f,
            SettingValue::Int(i) => *i as f64,
            other => {
                return input(format!(
                    "{context}: [model].{key} must be a number, got {other}"
                ))
            }
        };
        if let Err(e) = model.set(key, v) {
            return input(format!("{context}: [model].{key}: {e}"));
        }
    }
    model
        .validate()
        .or_else(|e| input(format!("{context}: [model]: {e}")))
}

/// [`apply_model`] of a `[model]` TOML table.
pub(crate) fn apply_model_table(
    model: &mut BipedModel,
    table: &toml::Table,
    context: &str,
) -> Result<()> {
    apply_model(model, &ModelInput::of_table(table), context)
}

/// A number from a TOML value, or an error naming the field.
pub fn number(v: &toml::Value, field: &str, context: &str) -> Result<f64> {
    let x = match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return input(format!(
                "{context}: `{field}` must be a number, got {other}"
            ))
        }
    };
    if !x.is_finite() {
        return input(format!("{context}: `{field}` must be finite, got {x}"));
    }
    Ok(x)
}

/// A fixed-length list of numbers, or an error naming the field.
pub fn numbers<const N: usize>(v: &toml::Value, field: &str, context: &str) -> Result<[f64; N]> {
    let arr = v.as_array().ok_or_else(|| {
        crate::error::Error::Input(format!(
            "{context}: `{field}` must be a list of {N} numbers"
        ))
    })?;
    if arr.len() != N {
        return input(format!(
            "{context}: `{field}` must have {N} entries, got {}",
            arr.len()
        ));
    }
    let mut out = [0.0; N];
    for (i, x) in arr.iter().enumerate() {
        out[i] = number(x, &format!("{field}[{i}]"), context)?;
    }
    Ok(out)
}
