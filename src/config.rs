//! Model overrides from TOML: a `[model]` table whose keys are the documented constant names
//! of `gaswalk_kernels::biped::model::PARAMS` (see docs/model.md).

use crate::error::{input, Result};
use gaswalk_kernels::biped::model::PRESETS;
use gaswalk_kernels::biped::BipedModel;

/// Apply every key of a `[model]` table to `model`; unknown keys and bad values are errors
/// naming the field.
pub fn apply_model_table(model: &mut BipedModel, table: &toml::Table, context: &str) -> Result<()> {
    // a preset first, so that the explicit keys beside it override its constants
    if let Some(p) = table.get("preset") {
        let name = p.as_str().unwrap_or("");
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
    for (key, value) in table.iter().filter(|(k, _)| k.as_str() != "preset") {
        let v = match value {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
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
