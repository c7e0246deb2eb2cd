//! `types` and `model`: Table 1 as gaswalk implements it, and the model presets.

use crate::error::{Error, Result};
use crate::genome::types;

/// Table 1 as gaswalk implements it (genes per node, ours and the paper's).
pub fn print_types() -> String {
    let mut s = format!(
        "{:<5} {:<30} {:<6} {:>5} {:>10} {:>12}  {}\n",
        "type", "name", "layout", "cells", "genes/node", "paper genes", "note"
    );
    for t in types::all() {
        let ours = t.genes_per_node();
        s.push_str(&format!(
            "{:<5} {:<30} {:<6} {:>5} {:>10} {:>12}  {}\n",
            t.id,
            t.name,
            format!("{:?}", t.layout),
            t.cells,
            ours,
            t.paper_genes.map_or("-".into(), |g| g.to_string()),
            t.note
        ));
    }
    s
}

/// `gaswalk model`: the presets, or one preset's every constant.
pub fn model_listing(preset: Option<&str>) -> Result<String> {
    use gaswalk_kernels::biped::model::{BipedModel, PARAMS, PRESETS};
    let Some(name) = preset else {
        let mut s = String::from(
            "model presets (`[model] preset = \"NAME\"` in a config; explicit keys override):\n",
        );
        for p in PRESETS {
            s.push_str(&format!("  {:<12} {}\n", p.name, p.doc));
        }
        s.push_str("constants of one: gaswalk model --preset NAME\n");
        return Ok(s);
    };
    let m = BipedModel::preset(name).ok_or_else(|| {
        Error::Input(format!(
            "unknown preset `{name}` (presets: {})",
            PRESETS
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let mut s = format!("# preset \"{name}\"\n[model]\n");
    for p in PARAMS {
        let v = m.get(p.name).expect("listed parameter");
        s.push_str(&format!(
            "{:<20} = {:<12} # {}, {}\n",
            p.name,
            crate::report::numbers::plain_number(v),
            p.unit,
            p.doc
        ));
    }
    Ok(s)
}
