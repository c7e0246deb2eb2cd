//! Genomes: a network type plus, per node, its genes by name (docs/model.md section 3). Random genomes,
//! validation, the JSON file format and the genome hash that keys the PNN weights.

pub mod gene;
pub mod types;

use crate::error::{input, Error, Result};
use crate::genome::gene::Kind;
use crate::genome::gene::Value;
use crate::genome::types::NetType;
use crate::readings::{CenterCrossing, Readings};
use crate::rng::Stream;
use serde_json::{json, Map, Value as Json};
use std::f64::consts::TAU;

#[derive(Clone, Debug, PartialEq)]
pub struct Genome {
    pub net: &'static NetType,
    /// Every gene's numbers, node after node, each node's genes in the type's order
    /// (docs/model.md section 3, "Flat genomes"): one allocation per genome, so that a
    /// child is one copy. [cells * net.node_width()]
    values: Vec<f64>,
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
    /// Genome `i` of the initial population of run `seed` (docs/model.md section 5): drawn
    /// from its own stream (type, seed, initial population, i), the GA's and random-genome's.
    pub fn initial(net: &'static NetType, seed: u64, i: u64, readings: &Readings) -> Genome {
        let mut rng = Stream::new(net.id, seed, crate::rng::Purpose::InitialPopulation, i);
        Genome::random(net, readings, &mut rng)
    }

    pub fn random(net: &'static NetType, readings: &Readings, rng: &mut Stream) -> Genome {
        let n = net.cells;
        let exponents = readings.tau_exponent_set();
        let mut values = Vec::with_capacity(n * net.node_width());
        for _ in 0..n {
            for g in &net.genes {
                let v = random_value(&g.kind, n, exponents, rng);
                v.append_numbers(&mut values);
            }
        }
        let mut g = Genome { net, values };
        if net.center_crossing {
            let (w, b) = (
                net.gene_index("weights").unwrap(),
                net.gene_index("bias").unwrap(),
            );
            for i in 0..n {
                // eq. 4: theta_i = -(sum_j w_ji) / 2, over node i's incoming weights
                let sum: f64 = g.weights(i, w).iter().sum();
                let theta = -sum / 2.0;
                g.gene_mut(i, b)[0] = match readings.center_crossing {
                    CenterCrossing::Unclipped => theta,
                    CenterCrossing::Clipped => theta.clamp(-2.0, 2.0),
                };
            }
        }
        g
    }

    /// A genome from its values, node by node (`nodes[i][k]`: gene k of node i), validated.
    pub fn from_values(
        net: &'static NetType,
        nodes: &[Vec<Value>],
    ) -> std::result::Result<Genome, String> {
        if nodes.len() != net.cells {
            return Err(format!(
                "type {} has {} nodes, the genome has {}",
                net.id,
                net.cells,
                nodes.len()
            ));
        }
        let mut values = Vec::with_capacity(net.cells * net.node_width());
        for (i, node) in nodes.iter().enumerate() {
            if node.len() != net.genes.len() {
                return Err(format!(
                    "node {} has {} genes, type {} needs {}",
                    i + 1,
                    node.len(),
                    net.id,
                    net.genes.len()
                ));
            }
            for (spec, v) in net.genes.iter().zip(node) {
                spec.kind
                    .check(v, net.cells)
                    .map_err(|e| format!("node {}, gene `{}`: {e}", i + 1, spec.name))?;
                v.append_numbers(&mut values);
            }
        }
        Ok(Genome { net, values })
    }

    /// Every gene's numbers, node after node (node i's start at `i * net.node_width()`, gene
    /// k's `net.gene_offset(k)` further on).
    pub fn numbers(&self) -> &[f64] {
        &self.values
    }

    /// Node `i`'s numbers (0-based; the paper's i+1): its genes in the type's order.
    pub fn node(&self, i: usize) -> &[f64] {
        let w = self.net.node_width();
        &self.values[i * w..(i + 1) * w]
    }

    /// The numbers of gene `k` (in the type's gene order) of node `i`.
    pub(crate) fn gene_numbers(&self, i: usize, k: usize) -> &[f64] {
        let start = i * self.net.node_width() + self.net.gene_offset(k);
        &self.values[start..start + self.net.genes[k].kind.width(self.net.cells)]
    }

    /// The same, to change in place (mutation keeps every number in its kind's range).
    pub(crate) fn gene_mut(&mut self, i: usize, k: usize) -> &mut [f64] {
        let start = i * self.net.node_width() + self.net.gene_offset(k);
        let width = self.net.genes[k].kind.width(self.net.cells);
        &mut self.values[start..start + width]
    }

    /// Gene `k` of node `i` as a value.
    pub fn value(&self, i: usize, k: usize) -> Value {
        self.net.genes[k].kind.read(self.gene_numbers(i, k))
    }

    /// Set gene `k` of node `i`; Err if the value is not of the gene's kind or range.
    pub fn set(&mut self, i: usize, k: usize, v: &Value) -> std::result::Result<(), String> {
        let kind = &self.net.genes[k].kind;
        let mut numbers = Vec::with_capacity(kind.width(self.net.cells));
        kind.check(v, self.net.cells)?;
        v.append_numbers(&mut numbers);
        self.gene_mut(i, k).copy_from_slice(&numbers);
        Ok(())
    }

    /// Every gene as values, node by node (the form [`Genome::from_values`] takes).
    pub fn values(&self) -> Vec<Vec<Value>> {
        (0..self.net.cells)
            .map(|i| {
                (0..self.net.genes.len())
                    .map(|k| self.value(i, k))
                    .collect()
            })
            .collect()
    }

    /// Gene `name` of node `i` as a value.
    pub fn gene(&self, node: usize, name: &str) -> Value {
        let k = self
            .net
            .gene_index(name)
            .unwrap_or_else(|| panic!("{} has no gene {name}", self.net.id));
        self.value(node, k)
    }

    /// A real or angle gene.
    pub fn real(&self, i: usize, k: usize) -> f64 {
        self.gene_numbers(i, k)[0]
    }

    /// A weight vector gene: node i's incoming weights w_1i..w_Ni.
    pub fn weights(&self, i: usize, k: usize) -> &[f64] {
        self.gene_numbers(i, k)
    }

    /// Crossover's child: nodes `..cut` of `first`, the rest of `second` (one copy).
    pub(crate) fn spliced(first: &Genome, second: &Genome, cut: usize) -> Genome {
        let at = cut * first.net.node_width();
        let mut values = Vec::with_capacity(first.values.len());
        values.extend_from_slice(&first.values[..at]);
        values.extend_from_slice(&second.values[at..]);
        Genome {
            net: first.net,
            values,
        }
    }

    /// Every gene within its kind's range; Err names the first that is not.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let net = self.net;
        if self.values.len() != net.cells * net.node_width() {
            return Err(format!(
                "type {} takes {} numbers, the genome has {}",
                net.id,
                net.cells * net.node_width(),
                self.values.len()
            ));
        }
        for i in 0..net.cells {
            for (k, spec) in net.genes.iter().enumerate() {
                let numbers = self.gene_numbers(i, k);
                // an index, or a time constant's exponent f, is a whole number (an index >= 0)
                let integral = match spec.kind {
                    Kind::Ordered { .. } | Kind::Nominal { .. } => {
                        numbers[0].fract() == 0.0 && numbers[0] >= 0.0
                    }
                    Kind::TimeConstant => numbers[0].fract() == 0.0,
                    _ => true,
                };
                let problem = if integral {
                    spec.kind.check(&spec.kind.read(numbers), net.cells).err()
                } else {
                    Some(format!("{} is not a whole number", numbers[0]))
                };
                if let Some(e) = problem {
                    return Err(format!("node {}, gene `{}`: {e}", i + 1, spec.name));
                }
            }
        }
        Ok(())
    }

    /// The genome hash that keys the initial PNN weights (docs/model.md section 5): SplitMix64 folded over the
    /// type and every gene's bit pattern in node order.
    pub fn hash(&self) -> u64 {
        let mut words = Vec::with_capacity(self.values.len() + self.net.id.len());
        words.extend(self.net.id.bytes().map(u64::from));
        for i in 0..self.net.cells {
            for (k, spec) in self.net.genes.iter().enumerate() {
                let numbers = self.gene_numbers(i, k);
                match spec.kind {
                    Kind::Ordered { .. } | Kind::Nominal { .. } => {
                        words.push(numbers[0] as usize as u64)
                    }
                    Kind::TimeConstant => {
                        words.push(numbers[0] as i32 as i64 as u64);
                        words.push(numbers[1].to_bits());
                    }
                    _ => words.extend(numbers.iter().map(|x| x.to_bits())),
                }
            }
        }
        crate::rng::fold(words)
    }

    /// Every gene value as one flat list of numbers, in node and gene order (time constants
    /// as f, r; weight vectors expanded): the genome's own storage, the compact form used in
    /// checkpoints.
    pub fn to_flat(&self) -> Vec<f64> {
        self.values.clone()
    }

    /// Inverse of [`Genome::to_flat`], validated.
    pub fn from_flat(net: &'static NetType, flat: &[f64]) -> std::result::Result<Genome, String> {
        let want = net.cells * net.node_width();
        if flat.len() < want {
            return Err("too few values".into());
        }
        if flat.len() > want {
            return Err("too many values".into());
        }
        let g = Genome {
            net,
            values: flat.to_vec(),
        };
        g.validate()?;
        Ok(g)
    }

    pub fn to_json(&self) -> Json {
        let nodes: Vec<Json> = (0..self.net.cells)
            .map(|i| {
                let mut m = Map::new();
                m.insert("node".into(), json!(i + 1));
                for (k, spec) in self.net.genes.iter().enumerate() {
                    let j = match (&spec.kind, &self.value(i, k)) {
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
        let net = types::find(id).map_err(|e| bad(e.to_string()))?;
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
                        let range = crate::genome::gene::TAU_EXPONENT_RANGE;
                        if !(*range.start() as i64..=*range.end() as i64).contains(&f) {
                            return Err(here(&format!(
                                "f = {f} is outside {}..={}",
                                range.start(),
                                range.end()
                            )));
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
        Genome::from_values(net, &nodes).map_err(bad)
    }
}
