//! One trial's terms (docs/model.md section 4): the settings that decide its result, how it ended, and the
//! lane accounting. Below both the lane pool ([`super::engine`]) and the evaluation entry
//! points ([`super::evaluate`]), which both use them.

use crate::readings::MAX_TRIALS;
use gaswalk_kernels::biped::{BipedLanes, EXPLODED, FELL};
use gaswalk_kernels::Lane;

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// Ran the full trial.
    Completed,
    /// The centre of mass fell below fall_fraction h0.
    Fell,
    /// Non-finite or exploding state: fitness 0 and a warning (docs/model.md section 4).
    Exploded,
}

impl Ending {
    /// The ending's name in summary.json and in Python's results.
    pub fn name(self) -> &'static str {
        match self {
            Ending::Completed => "completed",
            Ending::Fell => "fell",
            Ending::Exploded => "exploded",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// m: min forward displacement of the feet and the hip (docs/model.md section 4). Always finite.
    pub fitness: f64,
    pub ending: Ending,
    /// s: when the trial ended.
    pub t_end: f64,
    /// Network steps the trial ran (the step in which it ended, or its full length).
    pub steps: usize,
    /// Every trial of the evaluation (one, or five under `evaluation = "varied"`): their
    /// fitnesses and which was the worst, whose ending, time and steps the fields above hold.
    pub trials: Trials,
}

/// The trials behind one evaluation's outcome (docs/model.md section 13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trials {
    /// How many trials the evaluation ran.
    pub count: usize,
    /// m: each trial's fitness, in trial order (`readings::VARIED_TRIALS`); 0 past `count`.
    pub fitness: [f64; MAX_TRIALS],
    /// The trial whose fitness is the evaluation's: the smallest, the earliest of equals.
    pub worst: usize,
}

impl Outcome {
    /// The outcome held by sub-lane `i` of a chunk whose trial has ended (or run its length)
    /// after `steps` network steps: exploded trials and non-finite values get fitness 0
    /// (docs/model.md section 4).
    pub(crate) fn of_lane<L: Lane>(b: &BipedLanes<L>, i: usize, steps: usize) -> Outcome {
        let status = b.status.extract(i);
        let ending = if status == EXPLODED {
            Ending::Exploded
        } else if status == FELL {
            Ending::Fell
        } else {
            Ending::Completed
        };
        let fitness = b.progress.extract(i);
        let fitness = if fitness.is_finite() && ending != Ending::Exploded {
            fitness
        } else {
            0.0
        };
        let mut per_trial = [0.0; MAX_TRIALS];
        per_trial[0] = fitness;
        Outcome {
            fitness,
            ending,
            t_end: b.t_end.extract(i),
            steps,
            trials: Trials {
                count: 1,
                fitness: per_trial,
                worst: 0,
            },
        }
    }

    /// The outcome of an evaluation of several trials (their single-trial outcomes, in trial
    /// order): the worst trial's, with every trial's fitness beside it (docs/model.md section
    /// 13). The earliest of equal fitnesses is the worst, so the choice depends on the
    /// fitnesses alone, never on which trial finished first.
    pub(crate) fn worst_of(trials: &[Outcome]) -> Outcome {
        let mut worst = 0;
        let mut per_trial = [0.0; MAX_TRIALS];
        for (k, o) in trials.iter().enumerate() {
            per_trial[k] = o.fitness;
            if o.fitness < trials[worst].fitness {
                worst = k;
            }
        }
        Outcome {
            trials: Trials {
                count: trials.len(),
                fitness: per_trial,
                worst,
            },
            ..trials[worst]
        }
    }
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
    pub(crate) fn utilisation(&self) -> f64 {
        if self.computed_lane_steps == 0 {
            0.0
        } else {
            self.useful_lane_steps as f64 / self.computed_lane_steps as f64
        }
    }
}
