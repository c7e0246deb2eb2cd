//! Sweeps (`gaswalk sweep`): one study per variant, where a variant is a name plus any
//! settings a study config takes. The file format:
//!
//! ```toml
//! types = "all"          # the grid every variant runs (defaults: all types, seeds 0-9)
//! seeds = "0-9"
//! [base]                 # settings shared by every variant (any study config key)
//! generations = 200
//! [[variant]]
//! name = "t80-k300"      # a folder name: letters, digits, '-', '_', '.'
//! [variant.model]        # merged over [base.model]; other keys replace [base]'s
//! hip_torque_limit = 80
//! ```
//!
//! Variant `name` writes its study into `<out>/<name>/<type>/seed<s>`, exactly as
//! `gaswalk study --config <its settings> --out <out>/<name>` would.

use crate::error::{input, Error, Result};
use crate::settings::{self, Settings};
use crate::study::RunPlan;
use std::path::Path;

/// One variant: its name and its study settings.
#[derive(Clone, Debug)]
pub struct Variant {
    pub name: String,
    pub settings: Settings,
    /// The variant's settings as written (base merged), for sweep.md.
    pub table: toml::Table,
}

#[derive(Clone, Debug)]
pub struct Sweep {
    pub types: String,
    pub seeds: String,
    pub variants: Vec<Variant>,
}

/// The name of the copy of the sweep file kept in a sweep folder (marks it as one).
pub const SWEEP_FILE: &str = "sweep.toml";

fn valid_name(n: &str) -> bool {
    !n.is_empty()
        && n.len() <= 64
        && n != "."
        && n != ".."
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// `over` on top of `base`: tables (such as [model]) merge key by key, other values replace.
fn merge(base: &toml::Table, over: &toml::Table) -> toml::Table {
    let mut out = base.clone();
    for (k, v) in over {
        match (out.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => {
                *b = merge(b, o);
            }
            _ => {
                out.insert(k.clone(), v.clone());
            }
        }
    }
    out
}

impl Sweep {
    pub fn parse(text: &str, ctx: &str) -> Result<Sweep> {
        let t: toml::Table = text
            .parse()
            .map_err(|e| Error::Input(format!("{ctx}: not valid TOML: {e}")))?;
        for k in t.keys() {
            if !["types", "seeds", "base", "variant"].contains(&k.as_str()) {
                return input(format!(
                    "{ctx}: unknown key `{k}` (allowed: types, seeds, base, variant)"
                ));
            }
        }
        let text_of = |k: &str, default: &str| -> Result<String> {
            match t.get(k) {
                None => Ok(default.to_string()),
                Some(v) => v
                    .as_str()
                    .map(str::to_string)
                    .ok_or_else(|| Error::Input(format!("{ctx}: `{k}` must be a string"))),
            }
        };
        let types = text_of("types", "all")?;
        let seeds = text_of("seeds", "0-9")?;
        settings::parse_types(&types).map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        settings::parse_seeds(&seeds).map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        let base = match t.get("base") {
            None => toml::Table::new(),
            Some(toml::Value::Table(b)) => b.clone(),
            Some(_) => return input(format!("{ctx}: [base] must be a table")),
        };
        let list = match t.get("variant") {
            Some(toml::Value::Array(a)) if !a.is_empty() => a,
            _ => {
                return input(format!(
                    "{ctx}: no variants: add at least one [[variant]] with a name"
                ))
            }
        };
        let mut variants: Vec<Variant> = Vec::new();
        for (k, v) in list.iter().enumerate() {
            let mut table = v
                .as_table()
                .cloned()
                .ok_or_else(|| Error::Input(format!("{ctx}: variant {} is not a table", k + 1)))?;
            let name = match table.remove("name") {
                Some(toml::Value::String(n)) if valid_name(&n) => n,
                other => return input(format!(
                    "{ctx}: variant {} needs a `name` of letters, digits, '-', '_' or '.' (got {})",
                    k + 1,
                    other.map_or("none".to_string(), |o| o.to_string())
                )),
            };
            if variants.iter().any(|v| v.name == name) {
                return input(format!("{ctx}: two variants are named `{name}`"));
            }
            let table = merge(&base, &table);
            let vctx = format!("{ctx}, variant `{name}`");
            let settings = Settings::from_toml(&table.to_string(), &vctx)?;
            variants.push(Variant {
                name,
                settings,
                table,
            });
        }
        Ok(Sweep {
            types,
            seeds,
            variants,
        })
    }

    /// Every run of the sweep, variant-major, then type, then seed; a shard takes run i if
    /// i mod N = K - 1, across variants.
    pub fn plans(&self, out: &Path, shard: Option<(usize, usize)>) -> Result<Vec<RunPlan>> {
        let mut all = Vec::new();
        for v in &self.variants {
            all.extend(crate::cli::study_plans(
                &self.types,
                &self.seeds,
                Some("1/1"),
                &v.settings,
                &out.join(&v.name),
            )?);
        }
        Ok(settings::shard_select(&all, shard))
    }
}

/// Keep a copy of the sweep file in its folder; refuse a folder that holds another sweep.
pub fn claim_folder(out: &Path, text: &str, force: bool) -> Result<()> {
    let copy = out.join(SWEEP_FILE);
    if let Ok(old) = std::fs::read_to_string(&copy) {
        if old != text && !force {
            return input(format!(
                "{}: this folder holds another sweep (its {SWEEP_FILE} differs from the one given). Use another --out folder, or --force to replace it",
                out.display()
            ));
        }
    }
    crate::files::write_atomic(&copy, text.as_bytes())
}
