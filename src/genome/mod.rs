//! Genomes: a network type plus, per node, its genes by name (docs/model.md section 3). Random genomes,
//! validation, the JSON file format and the genome hash that keys the PNN weights.

pub mod gene;
pub mod types;

pub use gene::{GeneSpec, Kind, Value};
pub use types::{NetType, SensorLayout};

use crate::error::{input, Error, Result};
use crate::readings::{CenterCrossing, Readings};
use crate::rng::Stream;
use serde_json::{json, Map, Value as Json};
use std::f64::consts::TAU;

#[derive(Clone, Debug, PartialEq)]
pub struct Genome {
    pub net: &'static NetType,
    /// `nodes[i][g]`: gene g (in the type's gene order) of node i (0-based; the paper's i+1).
    pub nodes: Vec<Vec<Value>>,
}

/// A uniformly random value of a gene kind (docs/model.md section 5, initial population).
pub fn random_value(kind: &Kind, n: usize, tau_exponents: &[i32], rng: &mut Stream) -> Value {
    match kind {
        Kind::Real { lo, hi, .. } => Value::Real(rng.range(*lo, *hi)),
        Kind::Angle => Value::Real(rng.uniform() * TAU),
        Kind::Ordered { values } => Value::Index(rng.below(values.len())),
        Kind::Nominal { labels } => Value::Index(rng.below(labels.len())),
        Kind::TimeConstant => {
            let f = tau_exponents[rng.below(tau_exponents.len())];
            Value::Tau {
                f,
                r: rng.uniform(),
            }
        }
        Kind::Weights { lo, hi } => Value::Weights((0..n).map(|_| rng.range(*lo, *hi)).collect()),
    }
}

impl Genome {
    /// Every gene uniform in its range; for center-crossing types, biases by eq. 4 after the
    /// weights are drawn. `readings` decide the exponent set of eq. 1 and the clipping of
    /// eq. 4.
    pub fn random(net: &'static NetType, readings: &Readings, rng: &mut Stream) -> Genome {
        let n = net.cells;
        let exponents = readings.tau_exponent_set();
        let mut nodes: Vec<Vec<Value>> = (0..n)
            .map(|_| {
                net.genes
                    .iter()
                    .map(|g| random_value(&g.kind, n, exponents, rng))
                    .collect()
            })
            .collect();
        if net.center_crossing {
            let (w, b) = (
                net.gene_index("weights").unwrap(),
                net.gene_index("bias").unwrap(),
            );
            for node in nodes.iter_mut() {
                // eq. 4: theta_i = -(sum_j w_ji) / 2, over node i's incoming weights
                let sum: f64 = node[w].weights().iter().sum();
                let theta = -sum / 2.0;
                node[b] = Value::Real(match readings.center_crossing {
                    CenterCrossing::Unclipped => theta,
                    CenterCrossing::Clipped => theta.clamp(-2.0, 2.0),
                });
            }
        }
        Genome { net, nodes }
    }

    pub fn gene(&self, node: usize, name: &str) -> &Value {
        &self.nodes[node][self
            .net
            .gene_index(name)
            .unwrap_or_else(|| panic!("{} has no gene {name}", self.net.id))]
    }

    /// Every gene within its kind's range; Err names the first that is not.
    pub fn validate(&self) -> std::result::Result<(), String> {
        if self.nodes.len() != self.net.cells {
            return Err(format!(
                "type {} has {} nodes, the genome has {}",
                self.net.id,
                self.net.cells,
                self.nodes.len()
            ));
        }
        for (i, node) in self.nodes.iter().enumerate() {
            if node.len() != self.net.genes.len() {
                return Err(format!(
                    "node {} has {} genes, type {} needs {}",
                    i + 1,
                    node.len(),
                    self.net.id,
                    self.net.genes.len()
                ));
            }
            for (spec, v) in self.net.genes.iter().zip(node) {
                spec.kind
                    .check(v, self.net.cells)
                    .map_err(|e| format!("node {}, gene `{}`: {e}", i + 1, spec.name))?;
            }
        }
        Ok(())
    }

    /// The genome hash that keys the initial PNN weights (docs/model.md section 5): SplitMix64 folded over the
    /// type and every gene's bit pattern in node order.
    pub fn hash(&self) -> u64 {
        let mut words = Vec::with_capacity(self.nodes.len() * 24);
        words.extend(self.net.id.bytes().map(u64::from));
        for node in &self.nodes {
            for v in node {
                match v {
                    Value::Real(x) => words.push(x.to_bits()),
                    Value::Index(i) => words.push(*i as u64),
                    Value::Tau { f, r } => {
                        words.push(*f as i64 as u64);
                        words.push(r.to_bits());
                    }
                    Value::Weights(w) => words.extend(w.iter().map(|x| x.to_bits())),
                }
            }
        }
        crate::rng::fold(words)
    }

    /// Every gene value as one flat list of numbers, in node and gene order (time constants
    /// as f, r; weight vectors expanded). The compact form used in checkpoints.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for node in &self.nodes {
            for v in node {
                match v {
                    Value::Real(x) => out.push(*x),
                    Value::Index(i) => out.push(*i as f64),
                    Value::Tau { f, r } => {
                        out.push(*f as f64);
                        out.push(*r);
                    }
                    Value::Weights(w) => out.extend_from_slice(w),
                }
            }
        }
        out
    }

    /// Inverse of [`Genome::to_flat`], validated.
    pub fn from_flat(net: &'static NetType, flat: &[f64]) -> std::result::Result<Genome, String> {
        let mut it = flat.iter().copied();
        let mut next = || it.next().ok_or_else(|| "too few values".to_string());
        let mut nodes = Vec::with_capacity(net.cells);
        for _ in 0..net.cells {
            let mut node = Vec::with_capacity(net.genes.len());
            for spec in &net.genes {
                node.push(match spec.kind {
                    Kind::Real { .. } | Kind::Angle => Value::Real(next()?),
                    Kind::Ordered { .. } | Kind::Nominal { .. } => Value::Index(next()? as usize),
                    Kind::TimeConstant => Value::Tau {
                        f: next()? as i32,
                        r: next()?,
                    },
                    Kind::Weights { .. } => Value::Weights(
                        (0..net.cells)
                            .map(|_| next())
                            .collect::<std::result::Result<_, _>>()?,
                    ),
                });
            }
            nodes.push(node);
        }
        if it.next().is_some() {
            return Err("too many values".into());
        }
        let g = Genome { net, nodes };
        g.validate()?;
        Ok(g)
    }

    pub fn to_json(&self) -> Json {
        let nodes: Vec<Json> = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, node)| {
                let mut m = Map::new();
                m.insert("node".into(), json!(i + 1));
                for (spec, v) in self.net.genes.iter().zip(node) {
                    let j = match (&spec.kind, v) {
                        (Kind::Nominal { labels }, Value::Index(k)) => json!(labels[*k]),
                        (_, Value::Real(x)) => json!(x),
                        (_, Value::Index(k)) => json!(k),
                        (_, Value::Tau { f, r }) => json!({ "f": f, "r": r }),
                        (_, Value::Weights(w)) => json!(w),
                    };
                    m.insert(spec.name.into(), j);
                }
                Json::Object(m)
            })
            .collect();
        json!({ "type": self.net.id, "name": self.net.name, "nodes": nodes })
    }

    /// Parse and validate a genome object (as written by [`Genome::to_json`]).
    pub fn from_json(j: &Json, context: &str) -> Result<Genome> {
        let bad = |m: String| Error::Input(format!("{context}: {m}"));
        let id = j
            .get("type")
            .and_then(Json::as_str)
            .ok_or_else(|| bad("missing \"type\" (e.g. \"6R\")".into()))?;
        let net = types::by_id(id).ok_or_else(|| {
            bad(format!(
                "unknown network type `{id}` (run `gaswalk types` for the list)"
            ))
        })?;
        let nodes_j = j
            .get("nodes")
            .and_then(Json::as_array)
            .ok_or_else(|| bad("missing \"nodes\" list".into()))?;
        // a file of the other gene reading of the same type (docs/model.md, hybrid_genes)
        let net = match nodes_j.first().and_then(Json::as_object) {
            Some(first) => first
                .keys()
                .filter(|k| k.as_str() != "node")
                .fold(net, |net, k| types::with_gene(net, k)),
            None => net,
        };
        if nodes_j.len() != net.cells {
            return input(format!(
                "{context}: type {} has {} nodes, the file has {}",
                net.id,
                net.cells,
                nodes_j.len()
            ));
        }
        let mut nodes = Vec::with_capacity(net.cells);
        for (i, nj) in nodes_j.iter().enumerate() {
            let obj = nj
                .as_object()
                .ok_or_else(|| bad(format!("node {} is not an object", i + 1)))?;
            if let Some(k) = obj.get("node") {
                if k.as_u64() != Some(i as u64 + 1) {
                    return input(format!(
                        "{context}: node {} is numbered {k}; nodes are numbered 1, 2, ... in order",
                        i + 1
                    ));
                }
            }
            for key in obj.keys() {
                if key != "node" && net.gene_index(key).is_none() {
                    return input(format!(
                        "{context}: node {}: unknown gene `{key}` for type {}",
                        i + 1,
                        net.id
                    ));
                }
            }
            let mut node = Vec::with_capacity(net.genes.len());
            for spec in &net.genes {
                let v = obj
                    .get(spec.name)
                    .ok_or_else(|| bad(format!("node {}: missing gene `{}`", i + 1, spec.name)))?;
                let here = |m: &str| bad(format!("node {}, gene `{}`: {m}", i + 1, spec.name));
                let value = match &spec.kind {
                    Kind::Real { .. } | Kind::Angle => {
                        Value::Real(v.as_f64().ok_or_else(|| here("must be a number"))?)
                    }
                    Kind::Ordered { .. } => Value::Index(
                        v.as_u64()
                            .ok_or_else(|| here("must be a non-negative integer index"))?
                            as usize,
                    ),
                    Kind::Nominal { labels } => {
                        let s = v
                            .as_str()
                            .ok_or_else(|| here(&format!("must be one of {labels:?}")))?;
                        Value::Index(
                            labels
                                .iter()
                                .position(|l| *l == s)
                                .ok_or_else(|| here(&format!("`{s}` is not one of {labels:?}")))?,
                        )
                    }
                    Kind::TimeConstant => {
                        let f = v
                            .get("f")
                            .and_then(Json::as_i64)
                            .ok_or_else(|| here("needs integer \"f\""))?;
                        let r = v
                            .get("r")
                            .and_then(Json::as_f64)
                            .ok_or_else(|| here("needs number \"r\""))?;
                        if !(-10..=10).contains(&f) {
                            return Err(here(&format!("f = {f} is outside -10..=10")));
                        }
                        Value::Tau { f: f as i32, r }
                    }
                    Kind::Weights { .. } => {
                        let arr = v
                            .as_array()
                            .ok_or_else(|| here("must be a list of numbers"))?;
                        let w: Option<Vec<f64>> = arr.iter().map(Json::as_f64).collect();
                        Value::Weights(w.ok_or_else(|| here("must be a list of numbers"))?)
                    }
                };
                node.push(value);
            }
            nodes.push(node);
        }
        let g = Genome { net, nodes };
        g.validate().map_err(bad)?;
        Ok(g)
    }
}

/// A genome file: the genome plus optional provenance (fitness, generation, evaluation).
/// A genome file: a bare genome, or a result record (peak.json, final_best.json) that wraps
/// it under "genome" beside the `weights_key` of its evaluation (returned when present).
pub fn read_genome_file(
    path: &std::path::Path,
) -> Result<(Genome, Option<crate::rng::WeightsKey>)> {
    let text = crate::files::read_to_string(path)?;
    parse_genome_text(&text, &path.display().to_string())
}

/// The text of a genome file (see [`read_genome_file`]); errors start with `ctx`.
pub fn parse_genome_text(
    text: &str,
    ctx: &str,
) -> Result<(Genome, Option<crate::rng::WeightsKey>)> {
    let j: Json = serde_json::from_str(text)
        .map_err(|e| Error::Input(format!("{ctx}: not valid JSON: {e}")))?;
    match j.get("genome") {
        Some(_) if j.get("weights_key").is_some() => {
            let c = crate::run::Champion::from_json(&j, ctx)?;
            let key = c.weights_key();
            Ok((c.genome, Some(key)))
        }
        Some(g) => Ok((Genome::from_json(g, ctx)?, None)),
        None => Ok((Genome::from_json(&j, ctx)?, None)),
    }
}
