//! The lockstep evaluator (SPEC 3-4): a batch of genomes of one type is decoded into SoA
//! lanes and advanced together through the trial; lanes whose biped has fallen are
//! compacted away as the trial goes. Work is split over rayon workers in pieces; a genome's
//! result never depends on its piece, lane, batch or the thread count.

use crate::genome::NetType;
use crate::phenotype::{layout_for, Phenotype};
use gaswalk_kernels::biped::{self, BipedLanes, BipedModel, EXPLODED, FELL, RUNNING};
use gaswalk_kernels::nets::{GasNetInput, Layout};
use gaswalk_kernels::soa;
use gaswalk_kernels::trial::{network_step, TrialModel};
use gaswalk_kernels::{Lane, SinCos};
use rayon::prelude::*;
use wide::{f32x16, f32x8};

/// Settings that decide an evaluation's result.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSettings {
    pub model: BipedModel,
    pub gasnet_input: GasNetInput,
    /// Network steps per trial (800 = 20 s).
    pub steps: usize,
    /// SIMD lane width: 1, 8 or 16 (results are identical; only speed differs).
    pub lane_width: usize,
}

impl Default for EvalSettings {
    fn default() -> Self {
        EvalSettings {
            model: BipedModel::default(),
            gasnet_input: GasNetInput::Paper,
            steps: 800,
            lane_width: if cfg!(target_feature = "avx512f") { 16 } else { 8 },
        }
    }
}

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// Ran the full trial.
    Completed,
    /// The centre of mass fell below fall_fraction h0.
    Fell,
    /// Non-finite or exploding state: fitness 0 and a warning (SPEC 4).
    Exploded,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// m: min forward displacement of the feet and the hip (SPEC 4). Always finite.
    pub fitness: f64,
    pub ending: Ending,
    /// s: when the trial ended.
    pub t_end: f64,
}

/// Lane-step accounting for the utilisation figure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Usage {
    /// Network steps of lanes still running (useful work).
    pub useful_lane_steps: u64,
    /// Network steps computed, counting every lane of every chunk stepped.
    pub computed_lane_steps: u64,
}

impl Usage {
    pub fn add(&mut self, o: Usage) {
        self.useful_lane_steps += o.useful_lane_steps;
        self.computed_lane_steps += o.computed_lane_steps;
    }
    pub fn utilisation(&self) -> f64 {
        if self.computed_lane_steps == 0 {
            0.0
        } else {
            self.useful_lane_steps as f64 / self.computed_lane_steps as f64
        }
    }
}

/// Lanes per piece of work handed to one rayon task.
const PIECE_LANES: usize = 64;

/// Evaluate phenotypes of one network type. Results are in input order.
pub fn evaluate(net: &'static NetType, phenotypes: &[Phenotype], s: &EvalSettings) -> (Vec<Outcome>, Usage) {
    match s.lane_width {
        1 => evaluate_with::<f32>(net, phenotypes, s),
        8 => evaluate_with::<f32x8>(net, phenotypes, s),
        16 => evaluate_with::<f32x16>(net, phenotypes, s),
        w => panic!("lane width {w} is not one of 1, 8, 16 (validated at the command line)"),
    }
}

fn evaluate_with<L: SinCos>(net: &'static NetType, phenotypes: &[Phenotype], s: &EvalSettings) -> (Vec<Outcome>, Usage) {
    let lay = layout_for(net, s.gasnet_input);
    let model = TrialModel::<L>::new(&s.model, net.output_range());
    let pieces: Vec<(Vec<Outcome>, Usage)> =
        phenotypes.par_chunks(PIECE_LANES).map(|piece| run_piece(&model, &lay, piece, s)).collect();
    let mut out = Vec::with_capacity(phenotypes.len());
    let mut usage = Usage::default();
    for (o, u) in pieces {
        out.extend(o);
        usage.add(u);
    }
    (out, usage)
}

/// Lane status for padding lanes that hold no genome.
const UNUSED: f64 = 3.0;

fn run_piece<L: SinCos>(m: &TrialModel<L>, lay: &Layout, piece: &[Phenotype], s: &EvalSettings) -> (Vec<Outcome>, Usage) {
    let w = L::WIDTH;
    let n_chunks = soa::chunks_for::<L>(piece.len());
    let body_stride = biped::lanes_per_chunk::<L>();
    let mut bodies = vec![BipedLanes::<L>::standing(&s.model); n_chunks];
    let mut nets = vec![L::zero(); n_chunks * lay.stride];
    // lane -> index in `piece` (None: padding)
    let mut owner: Vec<Option<usize>> = (0..n_chunks * w).map(|l| (l < piece.len()).then_some(l)).collect();
    for (l, slot) in owner.iter().enumerate() {
        let g = slot.unwrap_or(0); // padding lanes copy genome 0 and are marked unused
        let params = piece[g].params(lay);
        let blk = &mut nets[(l / w) * lay.stride..(l / w + 1) * lay.stride];
        for (k, v) in params.iter().enumerate() {
            blk[k] = blk[k].replace(l % w, *v as f64);
        }
    }
    for (c, body) in bodies.iter_mut().enumerate() {
        lay.reset(&mut nets[c * lay.stride..(c + 1) * lay.stride]);
        body.start_trial(&m.body);
        for i in 0..w {
            if owner[c * w + i].is_none() {
                body.status = body.status.replace(i, UNUSED);
            }
        }
    }
    let mut results = vec![Outcome { fitness: 0.0, ending: Ending::Completed, t_end: 0.0 }; piece.len()];
    let mut usage = Usage::default();
    let mut live_chunks = n_chunks;
    let mut t = 0.0;
    for _step in 0..s.steps {
        if live_chunks == 0 {
            break;
        }
        let mut running = 0u64;
        for c in 0..live_chunks {
            running += (0..w).filter(|&i| bodies[c].status.extract(i) == RUNNING).count() as u64;
        }
        usage.useful_lane_steps += running;
        usage.computed_lane_steps += (live_chunks * w) as u64;
        let mut t_next = t;
        for c in 0..live_chunks {
            t_next = network_step(m, lay, &mut bodies[c], &mut nets[c * lay.stride..(c + 1) * lay.stride], t);
        }
        t = t_next;
        // Compact once at least a whole chunk's worth of lanes has ended.
        let ended: usize = (0..live_chunks * w).filter(|&l| bodies[l / w].status.extract(l % w) != RUNNING).count();
        if ended >= w {
            live_chunks = compact(&mut bodies, &mut nets, lay.stride, body_stride, &mut owner, live_chunks, &mut results);
        }
    }
    for c in 0..live_chunks {
        biped::observe(&m.body, &mut bodies[c], L::splat(t));
        for i in 0..w {
            if let Some(g) = owner[c * w + i] {
                results[g] = outcome(&bodies[c], i);
            }
        }
    }
    (results, usage)
}

fn outcome<L: Lane>(b: &BipedLanes<L>, i: usize) -> Outcome {
    let status = b.status.extract(i);
    let ending = if status == EXPLODED {
        Ending::Exploded
    } else if status == FELL {
        Ending::Fell
    } else {
        Ending::Completed
    };
    let fitness = b.progress.extract(i);
    Outcome { fitness: if fitness.is_finite() && ending != Ending::Exploded { fitness } else { 0.0 }, ending, t_end: b.t_end.extract(i) }
}

/// Record the ended lanes, move the running ones to the front (in order), and return the
/// new number of chunks. Padding lanes of the last chunk copy lane 0 and are marked unused.
fn compact<L: Lane>(
    bodies: &mut [BipedLanes<L>],
    nets: &mut [L],
    net_stride: usize,
    body_stride: usize,
    owner: &mut [Option<usize>],
    live_chunks: usize,
    results: &mut [Outcome],
) -> usize {
    let w = L::WIDTH;
    let mut kept = 0usize;
    for l in 0..live_chunks * w {
        let (c, i) = (l / w, l % w);
        let running = bodies[c].status.extract(i) == RUNNING;
        if !running {
            if let Some(g) = owner[l] {
                results[g] = outcome(&bodies[c], i);
            }
            owner[l] = None;
            continue;
        }
        if kept != l {
            soa::move_lane(biped::flat_mut(bodies), body_stride, l, kept);
            soa::move_lane(nets, net_stride, l, kept);
            owner[kept] = owner[l];
            owner[l] = None;
        }
        kept += 1;
    }
    let chunks = kept.div_ceil(w);
    for l in kept..chunks * w {
        soa::move_lane(biped::flat_mut(bodies), body_stride, 0, l);
        soa::move_lane(nets, net_stride, 0, l);
        bodies[l / w].status = bodies[l / w].status.replace(l % w, UNUSED);
        owner[l] = None;
    }
    chunks
}
