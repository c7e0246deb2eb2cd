//! The lane pool (docs/model.md sections 4, 2): genomes of one network type, queued, are worked through by
//! chunks of SIMD lanes that all advance in lockstep, one network step (and its 25 physics
//! substeps) at a time. A lane whose trial ends (fall, blow-up, or full length) is refilled
//! at once with the next queued genome, from the start of a fresh trial; when the queue runs
//! dry, idle lanes are compacted away so that finished bipeds stop costing time.
//!
//! Lanes never interact, so each genome's trial is computed exactly as it would be alone:
//! its result does not depend on its lane, its chunk, when it entered the pool, or what else
//! is in the pool.
//!
//! An evaluation of several trials (`evaluation = "varied"`, docs/model.md section 13) puts
//! each trial in a lane of its own, with the lane's own simulation constants
//! (`BipedLanes::sim`), so its five trials fill lanes as five genomes would; its outcome is
//! returned once the last of them ends (`Outcome::worst_of`, in trial order).

use super::trial::{Outcome, Usage};
use crate::genome::types::NetType;
use crate::phenotype::{layout_for, Phenotype};
use crate::readings::MAX_TRIALS;
use crate::settings::EvalSettings;
use gaswalk_kernels::biped::{self, BipedLanes, RUNNING};
use gaswalk_kernels::nets::layout::Layout;
use gaswalk_kernels::soa;
use gaswalk_kernels::trial::{network_step, TrialModel};
use gaswalk_kernels::SinCos;
use rayon::prelude::*;
use std::collections::VecDeque;

/// Code generic over the lane type, run at a lane width chosen at run time.
pub(crate) trait AtLaneWidth {
    type Output;
    fn run<L: SinCos>(self) -> Self::Output;
}

/// The one dispatch from a lane width (settings::LANE_WIDTHS: 1, 8, 16; checked where settings
/// are built, `settings::check_lane_width`) to its lane type.
pub(crate) fn at_lane_width<F: AtLaneWidth>(width: usize, f: F) -> F::Output {
    match width {
        1 => f.run::<f32>(),
        8 => f.run::<wide::f32x8>(),
        16 => f.run::<wide::f32x16>(),
        w => {
            panic!("lane width {w} is not one of 1, 8, 16 (settings::check_lane_width refuses it)")
        }
    }
}

/// Lane status of a lane that holds no genome.
const IDLE: f64 = 3.0;
/// The pool never grows beyond this many chunks.
const MAX_CHUNKS: usize = 64;
/// With at least this many chunks, one network step is spread over the rayon workers.
const PARALLEL_CHUNKS: usize = 4;
/// The same once other workers have nothing left to do: they take chunks off this pool.
const PARALLEL_CHUNKS_WHEN_IDLE: usize = 2;

pub struct Engine<L: SinCos, T> {
    lay: Layout,
    model: TrialModel<L>,
    steps: usize,
    fresh_bodies: Vec<Vec<f32>>, // [trial][lanes_per_chunk] the start of each trial of an evaluation, as scalars
    blank: BipedLanes<L>,        // a chunk of standing bipeds, for new chunks
    bodies: Vec<BipedLanes<L>>,  // [chunk] biped state
    nets: Vec<L>,                // [chunk * lay.stride] network parameters and state
    owner: Vec<Option<LaneTrial>>, // [lane] which trial of which open evaluation the lane holds
    steps_done: Vec<usize>,      // [lane] network steps of the lane's current trial
    queue: VecDeque<(T, Vec<f32>)>, // genomes waiting: tag and lane block [lay.stride]
    front_trials_started: usize, // trials of the queue's front genome already in lanes
    front_slot: usize, // the slot of `open` of the queue's front genome, once one of its trials is in a lane
    open: Vec<OpenEvaluation<T>>, // [slot] evaluations with a trial in a lane
    free_slots: Vec<usize>, // slots of `open` not in use
    spare: Vec<Vec<f32>>, // lane blocks already loaded into lanes, for reuse (no allocation)
    pub usage: Usage,
    /// Other rayon workers are idle: spread even a small pool's step over them.
    pub others_idle: bool,
}

/// What a busy lane holds: trial `trial` of the open evaluation in slot `slot`.
#[derive(Clone, Copy, Debug)]
struct LaneTrial {
    slot: usize,
    trial: usize,
}

/// An evaluation whose trials are in lanes: its tag, the trials still running, and the
/// outcomes of those that ended.
struct OpenEvaluation<T> {
    tag: T,
    running: usize,
    outcomes: [Option<Outcome>; MAX_TRIALS],
}

impl<L: SinCos, T: Copy + Send + Sync> Engine<L, T> {
    pub fn new(net: &NetType, s: &EvalSettings) -> Self {
        let fresh_bodies = s
            .trial_models()
            .expect("every trial's model is checked where settings are built")
            .iter()
            .map(|m| {
                let c = biped::Consts::<f32>::new(m, true);
                let mut b = BipedLanes::<f32>::standing(m);
                b.start_trial(&c);
                b.as_lanes().to_vec()
            })
            .collect();
        let model = TrialModel::<L>::new(&s.model, net.output_range());
        let mut blank = BipedLanes::<L>::standing(&s.model);
        blank.start_trial(&model.body);
        blank.status = L::splat(IDLE);
        Engine {
            blank,
            lay: layout_for(net, s.gasnet_input, &s.readings),
            model,
            steps: s.steps,
            fresh_bodies,
            bodies: Vec::new(),
            nets: Vec::new(),
            owner: Vec::new(),
            steps_done: Vec::new(),
            queue: VecDeque::new(),
            front_trials_started: 0,
            front_slot: usize::MAX,
            open: Vec::new(),
            free_slots: Vec::new(),
            spare: Vec::new(),
            usage: Usage::default(),
            others_idle: false,
        }
    }

    /// Trials per evaluation.
    fn trials(&self) -> usize {
        self.fresh_bodies.len()
    }

    /// Trials waiting for a lane.
    fn queued_trials(&self) -> usize {
        self.queue.len() * self.trials() - self.front_trials_started
    }

    pub fn submit(&mut self, tag: T, p: &Phenotype) {
        let mut block = self
            .spare
            .pop()
            .unwrap_or_else(|| vec![0.0; self.lay.stride]);
        p.trial_block_into(&self.lay, &mut block);
        self.queue.push_back((tag, block));
    }

    /// Evaluations queued or with a trial in a lane.
    pub fn in_flight(&self) -> usize {
        let front_open = usize::from(self.front_trials_started > 0);
        self.queue.len() - front_open + (self.open.len() - self.free_slots.len())
    }

    fn lanes(&self) -> usize {
        self.bodies.len() * L::WIDTH
    }

    /// Put the next queued trial into lane `l`, or mark it idle.
    fn refill(&mut self, l: usize) {
        let w = L::WIDTH;
        if self.queue.is_empty() {
            self.owner[l] = None;
            let c = &mut self.bodies[l / w];
            c.status = c.status.replace(l % w, IDLE);
            return;
        }
        let trial = self.front_trials_started;
        let (tag, block) = self.queue.front().expect("checked");
        if trial == 0 {
            let opened = OpenEvaluation {
                tag: *tag,
                running: self.fresh_bodies.len(),
                outcomes: [None; MAX_TRIALS],
            };
            let slot = match self.free_slots.pop() {
                Some(slot) => {
                    self.open[slot] = opened;
                    slot
                }
                None => {
                    self.open.push(opened);
                    self.open.len() - 1
                }
            };
            self.owner[l] = Some(LaneTrial { slot, trial });
        } else {
            let slot = self.front_slot;
            self.owner[l] = Some(LaneTrial { slot, trial });
        }
        soa::write_lane(&mut self.nets, self.lay.stride, l, block);
        soa::write_lane(
            biped::flat_mut(&mut self.bodies),
            biped::lanes_per_chunk::<L>(),
            l,
            &self.fresh_bodies[trial],
        );
        self.steps_done[l] = 0;
        self.front_trials_started += 1;
        if self.front_trials_started == self.trials() {
            let (_, block) = self.queue.pop_front().expect("checked");
            self.spare.push(block);
            self.front_trials_started = 0;
            self.front_slot = usize::MAX;
        } else {
            self.front_slot = self.owner[l].expect("just set").slot;
        }
    }

    /// Record the outcome of the trial in lane `l`; `finished` receives its evaluation's
    /// outcome when it was the evaluation's last trial still running.
    fn trial_ended(&mut self, lane: LaneTrial, o: Outcome, finished: &mut Vec<(T, Outcome)>) {
        let open = &mut self.open[lane.slot];
        open.outcomes[lane.trial] = Some(o);
        open.running -= 1;
        if open.running > 0 {
            return;
        }
        let n = self.fresh_bodies.len();
        let outcome = if n == 1 {
            o
        } else {
            let mut each = [o; MAX_TRIALS];
            for (k, slot) in each[..n].iter_mut().enumerate() {
                *slot = open.outcomes[k].expect("every trial ended");
            }
            Outcome::worst_of(&each[..n])
        };
        finished.push((open.tag, outcome));
        self.free_slots.push(lane.slot);
    }

    /// Grow the pool while more genomes wait than lanes are idle.
    fn grow(&mut self) {
        let w = L::WIDTH;
        let idle = self.owner.iter().filter(|o| o.is_none()).count();
        let mut waiting = self.queued_trials().saturating_sub(idle);
        // fill idle lanes first
        for l in 0..self.lanes() {
            if self.owner[l].is_none() && !self.queue.is_empty() {
                self.refill(l);
            }
        }
        while waiting > 0 && self.bodies.len() < MAX_CHUNKS {
            self.bodies.push(self.blank);
            self.nets
                .extend(std::iter::repeat_n(L::zero(), self.lay.stride));
            self.owner.extend(std::iter::repeat_n(None, w));
            self.steps_done.extend(std::iter::repeat_n(0, w));
            let c = self.bodies.len() - 1;
            for i in 0..w {
                self.refill(c * w + i);
            }
            waiting = waiting.saturating_sub(w);
        }
    }

    /// Advance every busy lane by one network step; `finished` (cleared first) receives the
    /// genomes whose evaluations ended (their last trial). Allocates nothing once the pool and its spare blocks have
    /// grown to their size (tests/allocations.rs).
    pub fn step(&mut self, finished: &mut Vec<(T, Outcome)>) {
        finished.clear();
        self.grow();
        finished.reserve(self.lanes()); // at most every lane ends: no growth mid-step
        let w = L::WIDTH;
        let busy = self.owner.iter().filter(|o| o.is_some()).count();
        if busy == 0 {
            return;
        }
        self.usage.useful_lane_steps += busy as u64;
        self.usage.computed_lane_steps += self.lanes() as u64;
        let (lay, model) = (&self.lay, &self.model);
        let spread_from = if self.others_idle {
            PARALLEL_CHUNKS_WHEN_IDLE
        } else {
            PARALLEL_CHUNKS
        };
        if self.bodies.len() >= spread_from {
            self.bodies
                .par_iter_mut()
                .zip(self.nets.par_chunks_mut(lay.stride))
                .for_each(|(b, n)| network_step(model, lay, b, n));
        } else {
            for (b, n) in self.bodies.iter_mut().zip(self.nets.chunks_mut(lay.stride)) {
                network_step(model, lay, b, n);
            }
        }
        for c in 0..self.bodies.len() {
            // A lane that ran its full length gets its last check (idempotent for the others).
            let full = (0..w).any(|i| {
                self.owner[c * w + i].is_some() && self.steps_done[c * w + i] + 1 == self.steps
            });
            if full {
                biped::observe(&self.model.body, &mut self.bodies[c]);
            }
            for i in 0..w {
                let l = c * w + i;
                let Some(lane) = self.owner[l] else { continue };
                self.steps_done[l] += 1;
                if self.bodies[c].status.extract(i) != RUNNING || self.steps_done[l] == self.steps {
                    let o = Outcome::of_lane(&self.bodies[c], i, self.steps_done[l]);
                    self.trial_ended(lane, o, finished);
                    self.refill(l);
                }
            }
        }
        if self.queue.is_empty() {
            let idle = self.owner.iter().filter(|o| o.is_none()).count();
            if idle >= w {
                self.compact();
            }
        }
    }

    /// Drop the empty chunks at the end: the busy lanes beyond the chunks still needed move
    /// into the idle lanes before them (the fewest lane moves; a lane's trial does not
    /// depend on where it runs).
    fn compact(&mut self) {
        let w = L::WIDTH;
        let body_stride = biped::lanes_per_chunk::<L>();
        let kept = self.owner.iter().filter(|o| o.is_some()).count();
        let keep_lanes = kept.div_ceil(w) * w;
        let mut next_hole = 0; // idle lanes below keep_lanes are found in order
        for l in keep_lanes..self.lanes() {
            if self.owner[l].is_none() {
                continue;
            }
            while self.owner[next_hole].is_some() {
                next_hole += 1;
            }
            let to = next_hole;
            debug_assert!(to < keep_lanes, "as many holes below as busy lanes above");
            soa::move_lane(biped::flat_mut(&mut self.bodies), body_stride, l, to);
            soa::move_lane(&mut self.nets, self.lay.stride, l, to);
            self.owner[to] = self.owner[l].take();
            self.steps_done[to] = self.steps_done[l];
        }
        let chunks = kept.div_ceil(w);
        self.bodies.truncate(chunks);
        self.nets.truncate(chunks * self.lay.stride);
        self.owner.truncate(chunks * w);
        self.steps_done.truncate(chunks * w);
    }
}

#[cfg(test)]
mod lane_width_table {
    use super::{at_lane_width, AtLaneWidth};
    use gaswalk_kernels::SinCos;

    struct Width;
    impl AtLaneWidth for Width {
        type Output = usize;
        fn run<L: SinCos>(self) -> usize {
            L::WIDTH
        }
    }

    /// The widths settings accept are exactly the ones the dispatch runs, each at its own
    /// lane type.
    #[test]
    fn every_accepted_lane_width_dispatches_to_a_lane_of_that_width() {
        for w in crate::settings::LANE_WIDTHS {
            assert!(crate::settings::check_lane_width(w).is_ok());
            assert_eq!(at_lane_width(w, Width), w);
        }
        for w in [0, 2, 4, 32] {
            assert!(crate::settings::check_lane_width(w).is_err(), "{w}");
        }
    }
}
