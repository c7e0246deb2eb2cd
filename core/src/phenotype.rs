//! Decoding (docs/model.md section 3): genome -> phenotype, once per evaluation. The phenotype is both a
//! readable description (for `gaswalk inspect`) and the flat parameter block a kernel lane
//! is loaded from.

use crate::genome::gene::time_constant;
use crate::genome::types::NetType;
use crate::genome::types::{ETAS, GAINS};
use crate::genome::Genome;
use crate::readings::{ArcDirection, PnnPresynaptic, PnnSigns, Readings, RecurrentWeights};
use crate::rng::WeightsKey;
use crate::rng::{Purpose, Stream};
use gaswalk_kernels::nets::layout::{Family, GasNetInput, Layout, NONE};
use glam::DVec2;
use std::f64::consts::TAU;

/// A gas emitter's parameters (docs/model.md section 3).
#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    /// 0 never, 1 electrically, 2 when gas 1 > 0.1, 3 when gas 2 > 0.1.
    pub trigger: usize,
    /// 0: gas 1, 1: gas 2.
    pub gas: usize,
    pub build_up: f64, // s, network steps
    pub radius: f64,   // r, plane units
}

#[derive(Clone, Debug)]
pub struct Phenotype {
    pub net: &'static NetType,
    pub n: usize,
    /// [j*n+i]: weight of the connection j -> i. CTRNN: evolved weight; GasNet: 0 or +-1
    /// (from the arcs, or all +1 when fully recurrent); 5R: sign(w0) * 4.
    pub weights: Vec<f64>,
    pub bias: Vec<f64>,
    pub tau: Vec<f64>,
    /// PNN: sign of node j's outgoing synapses.
    pub sign: Vec<f64>,
    /// Index into RULES.
    pub rule: Vec<usize>,
    pub eta: Vec<f64>,
    /// GasNet: index into the gain set P.
    pub gain_index: Vec<usize>,
    pub positions: Vec<DVec2>,
    pub emitters: Vec<Emitter>,
    /// [j*n+i]: e^(-2 d/r_j) if node i lies within emitter j's radius (j != i), else 0.
    pub falloff: Vec<f64>,
    /// Initial plastic weights: 3R/4R w_ji uniform in [0, 0.1], drawn for the evaluation
    /// (its [`WeightsKey`]); 5R m_ji = |w0_ji| / 4.
    pub plastic0: Vec<f64>,
}

/// The kernel layout of a network type under the given readings.
pub fn layout_for(net: &NetType, input: GasNetInput, readings: &Readings) -> Layout {
    Layout::new(net.family, net.cells, net.layout.sensors(), input)
        .with_raw_presynaptic(readings.pnn_presynaptic == PnnPresynaptic::Raw)
}

/// Is the bearing from i to j (rad, in [0, 2 pi)) inside the arc [o, o + e] (mod 2 pi)?
fn in_arc(bearing: f64, orientation: f64, extent: f64) -> bool {
    (bearing - orientation).rem_euclid(TAU) <= extent.clamp(0.0, TAU)
}

/// Connections from the arcs (docs/model.md section 3): j (j != i) is an input of i with +1 inside i's
/// excitatory arc, -1 inside its inhibitory arc (both: 0); the self-connection from rec.
pub fn arc_connections(positions: &[DVec2], arcs: &[[f64; 6]], rec: &[usize]) -> Vec<f64> {
    let n = positions.len();
    let mut w = vec![0.0; n * n];
    arc_connections_into(positions, |i| arcs[i], |i| rec[i], &mut w);
    w
}

/// [`arc_connections`] into `w` ([j*n+i], zeroed by the caller), with node i's arcs and rec
/// gene read by `arcs(i)` and `rec(i)`: no allocation (once per evaluation).
fn arc_connections_into(
    positions: &[DVec2],
    arcs: impl Fn(usize) -> [f64; 6],
    rec: impl Fn(usize) -> usize,
    w: &mut [f64],
) {
    let n = positions.len();
    for i in 0..n {
        let [er, ee, eo, ir, ie, io] = arcs(i);
        for j in 0..n {
            if j == i {
                continue;
            }
            let d = positions[j] - positions[i];
            let dist = d.length();
            if dist <= 0.0 {
                continue;
            }
            if dist > er && dist > ir {
                continue; // out of both arcs' reach: no connection, and no bearing needed
            }
            // libm's atan2, not the platform's: the same bearing bits on every platform
            let bearing = libm::atan2(d.y, d.x).rem_euclid(TAU);
            let mut v = 0.0;
            if dist <= er && in_arc(bearing, eo, ee) {
                v += 1.0;
            }
            if dist <= ir && in_arc(bearing, io, ie) {
                v -= 1.0;
            }
            w[j * n + i] = v;
        }
        w[i * n + i] = match rec(i) {
            1 => 1.0,
            2 => -1.0,
            _ => 0.0,
        };
    }
}

/// e^(-2 d / r_j) for d < r_j (eq. 16), j != i, into `f` ([j*n+i], zeroed by the caller).
fn gas_falloff_into(positions: &[DVec2], emitters: &[Emitter], f: &mut [f64]) {
    let n = positions.len();
    for j in 0..n {
        for i in 0..n {
            let d = positions[i].distance(positions[j]);
            if i != j && d < emitters[j].radius {
                f[j * n + i] = libm::exp(-2.0 * d / emitters[j].radius); // pinned libm
            }
        }
    }
}

/// `v` as `len` copies of `x`, in its own memory (no allocation once it has grown).
fn refill<T: Clone>(v: &mut Vec<T>, len: usize, x: T) {
    v.clear();
    v.resize(len, x);
}

/// Decode a genome for one evaluation: `readings` decide the contested details, `key` the
/// fresh PNN weights (ignored by the other families).
pub fn decode(g: &Genome, readings: &Readings, key: WeightsKey) -> Phenotype {
    let mut p = Phenotype::empty(g.net);
    decode_into(g, readings, key, &mut p);
    p
}

/// [`decode`] into `p`, whose vectors are reused: once they have grown to the type's size,
/// decoding allocates nothing (the lane pool decodes every child into one scratch
/// phenotype).
pub fn decode_into(g: &Genome, readings: &Readings, key: WeightsKey, p: &mut Phenotype) {
    let net = g.net;
    let n = net.cells;
    // Genes by where they sit in a node's numbers, looked up by name once per genome.
    let at = |name: &str| net.gene_index(name).map(|k| net.gene_offset(k));
    // a gene the type must have, given the others it has (eta with rule, y with x, ...)
    let need = |name: &str| at(name).unwrap_or_else(|| panic!("{} has no gene {name}", net.id));
    let (numbers, width) = (g.numbers(), net.node_width());
    let real = |i: usize, at: usize| numbers[i * width + at];
    let index = |i: usize, at: usize| numbers[i * width + at] as usize;
    let [bias, tau, rule, sign, k, x, te] = ["bias", "tau", "rule", "sign", "k", "x", "te"].map(at);
    let eta = rule.map(|_| need("eta"));
    let y = x.map(|_| need("y"));
    let emitter = te.map(|te| (te, need("ce"), need("s"), need("emission_radius")));
    p.net = net;
    p.n = n;
    refill(&mut p.weights, n * n, 0.0);
    refill(&mut p.bias, n, 0.0);
    refill(&mut p.tau, n, 1.0);
    refill(&mut p.sign, n, 1.0);
    refill(&mut p.rule, n, 0);
    refill(&mut p.eta, n, 0.0);
    refill(&mut p.gain_index, n, 6);
    refill(&mut p.positions, n, DVec2::ZERO);
    p.emitters.clear();
    refill(&mut p.falloff, n * n, 0.0);
    refill(&mut p.plastic0, n * n, 0.0);
    for i in 0..n {
        if let Some(b) = bias {
            p.bias[i] = real(i, b);
        }
        if let Some(t) = tau {
            // eq. 1: tau = 1 + r 10^f, the gene's numbers f then r
            p.tau[i] = time_constant(real(i, t) as i32, real(i, t + 1));
        }
        if let (Some(r), Some(e)) = (rule, eta) {
            p.rule[i] = index(i, r);
            p.eta[i] = ETAS[index(i, e)];
        }
        if let Some(sg) = sign.filter(|_| readings.pnn_signs == PnnSigns::Outgoing) {
            p.sign[i] = if index(i, sg) == 0 { 1.0 } else { -1.0 };
        }
        if let Some(kk) = k {
            p.gain_index[i] = index(i, kk);
        }
        if let (Some(px), Some(py)) = (x, y) {
            p.positions[i] = DVec2::new(real(i, px), real(i, py));
        }
        if let Some((te, ce, s, radius)) = emitter {
            p.emitters.push(Emitter {
                trigger: index(i, te),
                gas: index(i, ce),
                build_up: real(i, s),
                radius: real(i, radius),
            });
        }
    }
    match net.family {
        Family::Ctrnn | Family::CtrnnPnn => {
            let weights = need("weights");
            for i in 0..n {
                let w = &numbers[i * width + weights..][..n]; // node i's incoming weights w_ji
                for j in 0..n {
                    if net.family == Family::Ctrnn {
                        p.weights[j * n + i] = w[j];
                    } else {
                        p.weights[j * n + i] = if w[j] < 0.0 { -4.0 } else { 4.0 };
                        p.plastic0[j * n + i] = w[j].abs() / 4.0;
                    }
                }
            }
        }
        Family::Pnn { .. } => {
            let mut rng = Stream::new(net.id, key.seed, Purpose::PnnWeights, key.evaluation);
            for v in p.plastic0.iter_mut() {
                *v = 0.1 * rng.uniform();
            }
        }
        Family::GasNet { .. } => {
            let arc_genes = [
                "exc_radius",
                "exc_extent",
                "exc_orientation",
                "inh_radius",
                "inh_extent",
                "inh_orientation",
            ]
            .map(need);
            let rec_gene = need("rec");
            let w = &mut p.weights;
            arc_connections_into(
                &p.positions,
                |i| arc_genes.map(|k| real(i, k)),
                |i| index(i, rec_gene),
                w,
            );
            gasnet_readings_into(w, n, net.fully_recurrent, readings);
        }
    }
    if !p.emitters.is_empty() {
        gas_falloff_into(&p.positions, &p.emitters, &mut p.falloff);
    }
}

/// The GasNet readings applied to the arcs' connections `w` (n x n, w[j * n + i] = j -> i):
/// `arc_direction` and, for the fully recurrent types, eq. 20's every pair connected with
/// `recurrent_weights`' sign.
fn gasnet_readings_into(w: &mut [f64], n: usize, fully_recurrent: bool, readings: &Readings) {
    if readings.arc_direction == ArcDirection::Outputs {
        // node j's arcs select its outputs: the connection i -> j of the input reading
        for j in 0..n {
            for i in 0..j {
                w.swap(j * n + i, i * n + j);
            }
        }
    }
    if fully_recurrent {
        // eq. 20: every pair connected; the arcs give at most the sign
        for j in 0..n {
            for i in 0..n {
                if i != j {
                    w[j * n + i] = match readings.recurrent_weights {
                        RecurrentWeights::PlusOne => 1.0,
                        RecurrentWeights::ArcSign if w[j * n + i] < 0.0 => -1.0,
                        RecurrentWeights::ArcSign => 1.0,
                    };
                }
            }
        }
    }
}

impl Phenotype {
    /// The flat parameter block of one lane, in the layout's order (length `state_start`).
    pub fn params(&self, lay: &Layout) -> Vec<f32> {
        let mut out = vec![0.0f32; lay.state_start];
        self.params_into(lay, &mut out);
        out
    }

    /// [`Phenotype::params`] into `out` (length `state_start`; every slot written).
    pub(crate) fn params_into(&self, lay: &Layout, out: &mut [f32]) {
        out.fill(0.0);
        let mut put = |offset: usize, values: &mut dyn Iterator<Item = f64>| {
            if offset != NONE {
                for (k, v) in values.enumerate() {
                    out[offset + k] = v as f32;
                }
            }
        };
        put(lay.w, &mut self.weights.iter().copied());
        put(lay.theta, &mut self.bias.iter().copied());
        put(lay.inv_tau, &mut self.tau.iter().map(|t| 1.0 / t));
        put(lay.sign, &mut self.sign.iter().copied());
        put(
            lay.rule_post,
            &mut self.rule.iter().map(|&r| (r == 1) as u8 as f64),
        );
        put(
            lay.rule_pre,
            &mut self.rule.iter().map(|&r| (r == 2) as u8 as f64),
        );
        put(
            lay.rule_cov,
            &mut self.rule.iter().map(|&r| (r == 3) as u8 as f64),
        );
        put(lay.eta, &mut self.eta.iter().copied());
        put(lay.gain0, &mut self.gain_index.iter().map(|&k| k as f64));
        put(lay.falloff, &mut self.falloff.iter().copied());
        put(
            lay.gas1,
            &mut self.emitters.iter().map(|e| (e.gas == 0) as u8 as f64),
        );
        put(
            lay.trig_elec,
            &mut self.emitters.iter().map(|e| (e.trigger == 1) as u8 as f64),
        );
        put(
            lay.trig_gas1,
            &mut self.emitters.iter().map(|e| (e.trigger == 2) as u8 as f64),
        );
        put(
            lay.trig_gas2,
            &mut self.emitters.iter().map(|e| (e.trigger == 3) as u8 as f64),
        );
        put(
            lay.inv_s,
            &mut self.emitters.iter().map(|e| 1.0 / e.build_up),
        );
        put(lay.plastic0, &mut self.plastic0.iter().copied());
    }

    /// A whole lane block at the start of a trial: the parameters, then every state at 0
    /// and the plastic weights at their initial values.
    pub fn trial_block(&self, lay: &Layout) -> Vec<f32> {
        let mut block = vec![0.0; lay.stride];
        self.trial_block_into(lay, &mut block);
        block
    }

    /// [`Phenotype::trial_block`] into `block` (length `stride`; every slot written).
    pub(crate) fn trial_block_into(&self, lay: &Layout, block: &mut [f32]) {
        self.params_into(lay, &mut block[..lay.state_start]);
        lay.reset(block);
    }

    /// A phenotype of no genome yet, for [`decode_into`] to fill.
    pub fn empty(net: &'static NetType) -> Phenotype {
        Phenotype {
            net,
            n: 0,
            weights: Vec::new(),
            bias: Vec::new(),
            tau: Vec::new(),
            sign: Vec::new(),
            rule: Vec::new(),
            eta: Vec::new(),
            gain_index: Vec::new(),
            positions: Vec::new(),
            emitters: Vec::new(),
            falloff: Vec::new(),
            plastic0: Vec::new(),
        }
    }

    /// A person-readable account of the decoded network, decoded under `readings` as the
    /// evaluation `key` (docs/model.md section 5: the fresh PNN weights it draws).
    pub fn describe(&self, readings: &Readings, key: WeightsKey) -> String {
        use crate::genome::types::{CE, RULES, TE};
        use std::fmt::Write;
        let n = self.n;
        let net = self.net;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "type {} ({}), {} nodes, sensor layout {:?}",
            net.id, net.name, n, net.layout
        );
        let sensors = net.layout.sensors();
        let role = |i: usize| -> String {
            let mut r = Vec::new();
            match i {
                0 => r.push("motor: left hip"),
                4 => r.push("motor: right hip"),
                8 => r.push("motor: left knee"),
                12 => r.push("motor: right knee"),
                _ => {}
            }
            match sensors[i] {
                gaswalk_kernels::nets::layout::Sensor::Left => r.push("sensor: left foot"),
                gaswalk_kernels::nets::layout::Sensor::Right => r.push("sensor: right foot"),
                _ => {}
            }
            r.join(", ")
        };
        let gasnet = net.family.is_gasnet_family();
        for i in 0..n {
            let _ = write!(s, "\nnode {:>2}  {}\n", i + 1, role(i));
            if net.family.has_tau() {
                let _ = writeln!(
                    s,
                    "  tau = {:.6e}, bias = {:+.4}",
                    self.tau[i], self.bias[i]
                );
            } else if gasnet {
                let _ = writeln!(s, "  bias = {:+.4}", self.bias[i]);
            }
            if gasnet {
                let _ = writeln!(
                    s,
                    "  position ({:.3}, {:.3}), gain k0 = {} (index {})",
                    self.positions[i].x,
                    self.positions[i].y,
                    GAINS[self.gain_index[i]],
                    self.gain_index[i]
                );
            }
            if net.family.is_plastic() {
                let _ = writeln!(
                    s,
                    "  incoming synapses: rule {}, eta {}",
                    RULES[self.rule[i]], self.eta[i]
                );
            }
            if net.family.is_pnn() {
                let _ = match readings.pnn_signs {
                    PnnSigns::Outgoing => {
                        writeln!(s, "  outgoing sign {:+} (pnn_signs = outgoing)", self.sign[i])
                    }
                    PnnSigns::None => writeln!(
                        s,
                        "  every synapse excitatory (pnn_signs = none: the sign gene is carried, not expressed)"
                    ),
                };
            }
            let inputs: Vec<String> = (0..n)
                .filter(|&j| self.weights[j * n + i] != 0.0)
                .map(|j| {
                    let w = self.weights[j * n + i];
                    match net.family {
                        Family::CtrnnPnn => format!(
                            "{}({:+}, m0 {:.3})",
                            j + 1,
                            w.signum(),
                            self.plastic0[j * n + i]
                        ),
                        Family::Ctrnn | Family::Pnn { .. } | Family::GasNet { .. } => {
                            format!("{}({:+.3})", j + 1, w)
                        }
                    }
                })
                .collect();
            if !net.family.is_pnn() {
                let _ = writeln!(
                    s,
                    "  inputs from {}: {}",
                    inputs.len(),
                    if inputs.is_empty() {
                        "none".into()
                    } else {
                        inputs.join(" ")
                    }
                );
            } else {
                let _ = writeln!(
                    s,
                    "  fully connected; initial incoming weights drawn fresh in [0, 0.1] for each evaluation (this one: weights key {key}); the rules below change them during the trial"
                );
            }
            if let Some(e) = self.emitters.get(i) {
                if e.trigger == 0 {
                    let _ = writeln!(s, "  emits no gas");
                } else {
                    let reached = (0..n).filter(|&k| self.falloff[i * n + k] > 0.0).count();
                    let when = match e.trigger {
                        1 => "while its output > 0.5".to_string(),
                        t => format!("while {} at the node > 0.1", TE[t]),
                    };
                    let _ = writeln!(
                        s,
                        "  emits {} {when}; radius {:.3} reaching {} nodes; build-up {:.2} steps",
                        CE[e.gas], e.radius, reached, e.build_up
                    );
                }
            }
        }
        s
    }
}
