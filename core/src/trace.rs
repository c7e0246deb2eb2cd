//! What the network did during a replay (`gaswalk replay --trace`, Python's
//! `replay(trace=True)`): after every network step, each node's output, and where the type
//! has them the gas concentrations at each node, its emission, its modulated gain (GasNets,
//! eq. 19) and a summary of the plastic weights (PNNs). Read from the kernel's own block
//! while the replay runs, so every number is the one the trial used. Nodes are numbered
//! from 1, as `gaswalk inspect` and the network figures number them. Columns: docs/outputs.md.

use crate::error::{Error, Result};
use crate::genome::Genome;
use crate::records::genome_file::Evaluation;
use crate::replay::{replay_observed, trial_settings, AfterStep, FileReplay, Replay};
use crate::rng::WeightsKey;
use crate::settings::EvalSettings;
use gaswalk_kernels::math::logistic;
use gaswalk_kernels::nets::gasnet::{gain_from_index, modulated_index};
use gaswalk_kernels::nets::layout::{Family, Layout};

/// Which quantities a family's trace has (an exhaustive match: a new family must say).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Traced {
    /// The output is sigma(y_i + theta_i) of a state y_i, which is traced too (CTRNNs).
    pub state: bool,
    /// Gas concentrations and emission (eqs. 16-18).
    pub gas: bool,
    /// The gain k_i = P\[p_i\] modulated by the gases (eq. 19).
    pub gain: bool,
    /// Adaptive weights (eqs. 5-14).
    pub plastic: bool,
}

impl Traced {
    pub fn of(family: Family) -> Traced {
        match family {
            Family::Ctrnn => Traced {
                state: true,
                gas: false,
                gain: false,
                plastic: false,
            },
            Family::CtrnnPnn => Traced {
                state: true,
                gas: false,
                gain: false,
                plastic: true,
            },
            Family::Pnn { gas } => Traced {
                state: false,
                gas,
                gain: false,
                plastic: true,
            },
            Family::GasNet { gas, .. } => Traced {
                state: false,
                gas,
                gain: gas,
                plastic: false,
            },
        }
    }
}

/// One network step, after it.
#[derive(Clone, Debug)]
pub struct TraceStep {
    /// Network step (1 = the first) and its time (s).
    pub step: usize,
    pub t: f64,
    /// 0 or 1: the contact sensors the network read at this step (left, right foot).
    pub contact: [f32; 2],
    /// Per node: its output (CTRNNs sigma(y_i + theta_i), in [0, 1]; PNNs y_i; GasNets
    /// y_i in [-1, 1]), and the state y_i where it differs (CTRNNs; else empty).
    pub output: Vec<f32>,
    pub state: Vec<f32>,
    /// Per node, in [0, 1]: gas 1 and gas 2 at the node this step (eq. 16); 1 while the
    /// node emits (after this step's switch). Empty without gas.
    pub gas1: Vec<f32>,
    pub gas2: Vec<f32>,
    pub emitting: Vec<f32>,
    /// Per node: the gain k_i = P\[p_i\] this step (eq. 19); empty without gas modulation.
    pub gain: Vec<f32>,
    /// Mean, minimum and maximum of the n x n adaptive weights (3R, 4R: w_ji; 5R: m_ji);
    /// `None` for a type without plasticity.
    pub plastic: Option<[f32; 3]>,
}

/// A replay with its trace.
pub struct Trace {
    pub nodes: usize,
    pub traced: Traced,
    pub steps: Vec<TraceStep>,
}

/// Replay `g` for `steps` network steps (the trial's own evaluation, as [`crate::replay::replay`])
/// and trace every step.
pub(crate) fn traced_replay(
    g: &Genome,
    key: WeightsKey,
    s: &EvalSettings,
    steps: usize,
) -> (Replay, Trace) {
    let traced = Traced::of(g.net.family);
    let mut rows = Vec::with_capacity(steps);
    let rep = replay_observed(g, key, s, steps, &mut |after: AfterStep| {
        if after.step <= steps {
            rows.push(read_step(&after, traced, s.model.network_dt));
        }
    });
    let trace = Trace {
        nodes: g.net.cells,
        traced,
        steps: rows,
    };
    (rep, trace)
}

/// The trace of the trial a replay shows, to the sample it shows last; the traced replay
/// must give the replay's fitness bit for bit (it is the same code with an observer).
pub fn trace_of(ev: &Evaluation, played: &FileReplay) -> Result<Trace> {
    let e = trial_settings(&ev.eval, played.shown)?;
    let simulated = played.replay.samples.len() - 1;
    let (rep, mut trace) = traced_replay(&ev.genome, ev.key, &e, simulated);
    if rep.fitness.to_bits() != played.replay.fitness.to_bits() {
        return Err(Error::Run(format!(
            "the traced replay gave {} m, the replay {} m: a bug (please report it)",
            rep.fitness, played.replay.fitness
        )));
    }
    trace.steps.truncate(played.samples().len() - 1);
    Ok(trace)
}

fn read_step(after: &AfterStep, traced: Traced, network_dt: f64) -> TraceStep {
    let (lay, blk): (&Layout, &[f32]) = (after.layout, after.block);
    let n = lay.n;
    let node = |offset: usize| blk[offset..offset + n].to_vec();
    let y = node(lay.y);
    let output = if traced.state {
        (0..n)
            .map(|i| logistic(y[i] + blk[lay.theta + i]))
            .collect()
    } else {
        y.clone()
    };
    let (gas1, gas2, emitting) = if traced.gas {
        (node(lay.c1), node(lay.c2), node(lay.emitting))
    } else {
        Default::default()
    };
    let gain = if traced.gain {
        (0..n)
            .map(|i| gain_from_index(modulated_index(blk[lay.gain0 + i], gas1[i], gas2[i])))
            .collect()
    } else {
        Vec::new()
    };
    let plastic = traced.plastic.then(|| {
        let w = &blk[lay.plastic..lay.plastic + n * n];
        let mean = (w.iter().map(|&x| x as f64).sum::<f64>() / w.len() as f64) as f32;
        let min = w.iter().copied().fold(f32::INFINITY, f32::min);
        let max = w.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        [mean, min, max]
    });
    TraceStep {
        step: after.step,
        t: after.step as f64 * network_dt,
        contact: after.contact,
        output,
        state: if traced.state { y } else { Vec::new() },
        gas1,
        gas2,
        emitting,
        gain,
        plastic,
    }
}

impl Trace {
    /// The CSV's columns: step, t_s, contact_left, contact_right, then per node
    /// `out_<i>` (and `y_<i>`, `gas1_<i>`, `gas2_<i>`, `emitting_<i>`, `gain_<i>` where traced), then
    /// plastic_mean, plastic_min, plastic_max (PNNs).
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = ["step", "t_s", "contact_left", "contact_right"]
            .map(String::from)
            .to_vec();
        let per_node = |c: &mut Vec<String>, name: &str| {
            c.extend((1..=self.nodes).map(|i| format!("{name}_{i}")));
        };
        per_node(&mut c, "out");
        let t = self.traced;
        if t.state {
            per_node(&mut c, "y");
        }
        if t.gas {
            per_node(&mut c, "gas1");
            per_node(&mut c, "gas2");
            per_node(&mut c, "emitting");
        }
        if t.gain {
            per_node(&mut c, "gain");
        }
        if t.plastic {
            c.extend(["plastic_mean", "plastic_min", "plastic_max"].map(String::from));
        }
        c
    }

    /// Each column's values, in the order of [`Trace::columns`].
    pub fn column_values(&self) -> Vec<(String, Vec<f64>)> {
        let names = self.columns();
        let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(self.steps.len()); names.len()];
        for s in &self.steps {
            for (k, v) in Trace::row(s).into_iter().enumerate() {
                values[k].push(v);
            }
        }
        names.into_iter().zip(values).collect()
    }

    /// One step's values, in the order of [`Trace::columns`].
    fn row(s: &TraceStep) -> Vec<f64> {
        let mut row = vec![s.step as f64, s.t, s.contact[0] as f64, s.contact[1] as f64];
        for v in [&s.output, &s.state, &s.gas1, &s.gas2, &s.emitting, &s.gain] {
            row.extend(v.iter().map(|&x| x as f64));
        }
        if let Some(p) = s.plastic {
            row.extend(p.iter().map(|&x| x as f64));
        }
        row
    }

    /// trace.csv: one row per network step, numbers in Rust's shortest form (f32 values
    /// exactly as the kernel held them).
    pub fn to_csv(&self) -> String {
        let mut text = self.columns().join(",");
        text.push('\n');
        for s in &self.steps {
            let mut row: Vec<String> = vec![
                s.step.to_string(),
                s.t.to_string(),
                s.contact[0].to_string(),
                s.contact[1].to_string(),
            ];
            for v in [&s.output, &s.state, &s.gas1, &s.gas2, &s.emitting, &s.gain] {
                row.extend(v.iter().map(|x| x.to_string()));
            }
            if let Some(p) = s.plastic {
                row.extend(p.iter().map(|x| x.to_string()));
            }
            text.push_str(&row.join(","));
            text.push('\n');
        }
        text
    }
}
