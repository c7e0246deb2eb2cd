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
//! Optional: top-level `choose = "calibration-v3"` (or version 2's `"spec11"`) makes the
//! report choose a body by that calibration's loss and rule among the variants (docs/model.md
//! section 11; those with `candidate = false` are shown, never chosen); top-level
//! `reference = "<variant>"` makes it compare every variant with that one.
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
    /// The variant's own settings as written (without `[base]`), for sweep.md.
    pub own: toml::Table,
    /// Whether the calibration's choice may pick it.
    pub candidate: bool,
}

#[derive(Clone, Debug)]
pub struct Sweep {
    /// The grid every variant runs, and its two lists as the file writes them (for sweep.md).
    pub grid: settings::Grid,
    pub types: String,
    pub seeds: String,
    /// Choose a body by a calibration's loss and rule (`choose = ...`).
    pub choose: Option<Choice>,
    /// The variant the others are compared with.
    pub reference: Option<String>,
    pub variants: Vec<Variant>,
}

/// Which calibration chooses the body (docs/model.md section 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// Version 2: loss L on three scale figures, torque limit x stiffness (`"spec11"`).
    V2,
    /// Version 3: loss L3 on every published walking figure, torque limit x damping
    /// (`"calibration-v3"`).
    V3,
}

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

/// A sweep file as written (serde rejects unknown keys); each variant stays a raw table, the
/// study-config keys of which [`Settings::from_toml`] checks after merging it over `[base]`.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    types: Option<toml::Value>,
    seeds: Option<toml::Value>,
    choose: Option<String>,
    reference: Option<String>,
    base: Option<toml::Table>,
    variant: Option<Vec<toml::Table>>,
}

/// A grid key (`types`, `seeds`) as the list text the study's parsers read: a string as
/// written, or a list joined by commas (of ids for `types`; of whole numbers or ranges for
/// `seeds`).
fn grid_list(
    v: Option<&toml::Value>,
    key: &str,
    example: &str,
    ctx: &str,
) -> Result<Option<String>> {
    let numbers = key == "seeds";
    let bad = || {
        Error::Input(format!(
            "{ctx}: `{key}` must be a string or a list, e.g. {example}"
        ))
    };
    match v {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s.clone())),
        Some(toml::Value::Array(items)) => {
            let parts: Vec<String> = items
                .iter()
                .map(|x| match x {
                    toml::Value::String(s) if !s.trim().is_empty() => Ok(s.clone()),
                    toml::Value::Integer(i) if numbers && *i >= 0 => Ok(i.to_string()),
                    _ => Err(bad()),
                })
                .collect::<Result<_>>()?;
            if parts.is_empty() {
                return Err(bad());
            }
            Ok(Some(parts.join(",")))
        }
        Some(_) => Err(bad()),
    }
}

impl Sweep {
    pub fn parse(text: &str, ctx: &str) -> Result<Sweep> {
        let file: SweepFile = settings::from_toml_text(text, ctx)?;
        let choose = match file.choose.as_deref() {
            None => None,
            Some("spec11") => Some(Choice::V2),
            Some("calibration-v3") => Some(Choice::V3),
            Some(other) => {
                return input(format!(
                    "{ctx}: `choose` must be \"calibration-v3\" or version 2's \"spec11\" (or absent), got \"{other}\""
                ))
            }
        };
        let reference = file.reference.filter(|r| !r.is_empty());
        let types = grid_list(
            file.types.as_ref(),
            "types",
            "\"1R,6R\" or [\"1R\", \"6R\"]",
            ctx,
        )?
        .unwrap_or_else(|| "all".into());
        let seeds = grid_list(file.seeds.as_ref(), "seeds", "\"0-9\" or [0, 1, 2]", ctx)?
            .unwrap_or_else(|| "0-9".into());
        let grid = settings::Grid::parse(&types, &seeds)
            .map_err(|e| Error::Input(format!("{ctx}: {e}")))?;
        let base = file.base.unwrap_or_default();
        let list = match file.variant {
            Some(a) if !a.is_empty() => a,
            _ => {
                return input(format!(
                    "{ctx}: no variants: add at least one [[variant]] with a name"
                ))
            }
        };
        let mut variants: Vec<Variant> = Vec::new();
        for (k, mut table) in list.into_iter().enumerate() {
            let name = match table.remove("name") {
                Some(toml::Value::String(n)) if valid_name(&n) => n,
                other => {
                    return input(format!(
                    "{ctx}: variant {} needs a `name` of letters, digits, '-', '_' or '.' (got {})",
                    k + 1,
                    other.map_or("none".to_string(), |o| o.to_string())
                ))
                }
            };
            if variants.iter().any(|v| v.name == name) {
                return input(format!("{ctx}: two variants are named `{name}`"));
            }
            let candidate = match table.remove("candidate") {
                None => true,
                Some(toml::Value::Boolean(b)) => b,
                Some(_) => {
                    return input(format!(
                        "{ctx}: variant `{name}`: `candidate` must be true or false"
                    ))
                }
            };
            let own = table.clone();
            let table = merge(&base, &table);
            let vctx = format!("{ctx}, variant `{name}`");
            let settings = Settings::from_toml(&table.to_string(), &vctx)?;
            variants.push(Variant {
                name,
                settings,
                own,
                candidate,
            });
        }
        if let Some(r) = &reference {
            if !variants.iter().any(|v| &v.name == r) {
                return input(format!("{ctx}: `reference = \"{r}\"` names no variant"));
            }
        }
        Ok(Sweep {
            grid,
            types,
            seeds,
            choose,
            reference,
            variants,
        })
    }

    /// Every run of the sweep, variant-major, then type, then seed; a shard takes run i if
    /// i mod N = K - 1, across variants.
    pub fn plans(&self, out: &Path, shard: Option<(usize, usize)>) -> Vec<RunPlan> {
        let mut all = Vec::new();
        for v in &self.variants {
            all.extend(
                crate::study::plans(&self.grid, None, &v.settings, &out.join(&v.name))
                    .into_iter()
                    .map(|p| RunPlan {
                        label: Some(format!("variant {}:", v.name)),
                        ..p
                    }),
            );
        }
        settings::shard_select(&all, shard)
    }
}

/// Settings that give the same results (the lane width never changes them).
fn same_results(a: &Settings, b: &Settings) -> bool {
    let mut b = b.clone();
    b.eval.lane_width = a.eval.lane_width;
    *a == b
}

/// Keep a copy of the sweep file in its folder. A folder that holds a sweep accepts the
/// same sweep, or one with variants added or removed; a variant whose settings changed is
/// refused (its finished runs would not be what the file says), unless `force`.
pub fn claim_folder(out: &Path, sweep: &Sweep, text: &str, force: bool) -> Result<()> {
    let copy = out.join(crate::records::archived::SWEEP_FILE);
    if let Ok(old_text) = std::fs::read_to_string(&copy) {
        if let Ok(old) = Sweep::parse(&old_text, &copy.display().to_string()) {
            let changed: Vec<&str> = sweep
                .variants
                .iter()
                .filter(|v| {
                    old.variants
                        .iter()
                        .any(|o| o.name == v.name && !same_results(&o.settings, &v.settings))
                })
                .map(|v| v.name.as_str())
                .collect();
            let grid_changed = old.grid != sweep.grid;
            if (!changed.is_empty() || grid_changed) && !force {
                return input(format!(
                    "{}: this folder holds a sweep whose {} differ from the file given. Use another --out folder, or --force to run them again",
                    out.display(),
                    if grid_changed {
                        "types or seeds".to_string()
                    } else {
                        format!("variant(s) {}", changed.join(", "))
                    }
                ));
            }
        }
    }
    crate::files::write_atomic(&copy, text.as_bytes())
}
