//! One trial's terms (docs/model.md section 4): the settings that decide its result, how it ended, and the
//! lane accounting. Below both the lane pool ([`super::engine`]) and the evaluation entry
//! points ([`super::evaluate`]), which both use them.

use crate::readings::Readings;
use gaswalk_kernels::biped::{BipedLanes, BipedModel, EXPLODED, FELL};
use gaswalk_kernels::nets::GasNetInput;
use gaswalk_kernels::Lane;

/// Settings that decide an evaluation's result.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSettings {
    pub model: BipedModel,
    pub gasnet_input: GasNetInput,
    /// The other contested readings of the paper (the fall height is in `model`).
    pub readings: Readings,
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
            readings: Readings::default(),
            steps: 800,
            lane_width: if cfg!(target_feature = "avx512f") {
                16
            } else {
                8
            },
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
    /// Non-finite or exploding state: fitness 0 and a warning (docs/model.md section 4).
    Exploded,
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
}

impl Outcome {
    /// The outcome held by sub-lane `i` of a chunk whose trial has ended (or run its length)
    /// after `steps` network steps: exploded trials and non-finite values get fitness 0
    /// (docs/model.md section 4).
    pub fn of_lane<L: Lane>(b: &BipedLanes<L>, i: usize, steps: usize) -> Outcome {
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
        Outcome {
            fitness,
            ending,
            t_end: b.t_end.extract(i),
            steps,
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
    pub fn utilisation(&self) -> f64 {
        if self.computed_lane_steps == 0 {
            0.0
        } else {
            self.useful_lane_steps as f64 / self.computed_lane_steps as f64
        }
    }
}
