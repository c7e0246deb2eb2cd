//! Re-simulate one genome and record its trajectory (`replay`): the same trial as the
//! evaluator computes (a scalar lane gives identical bits), sampled every network step.

use crate::error::{Error, Result};
use crate::evolution::trial::{Ending, EvalSettings, Outcome};
use crate::genome::Genome;
use crate::phenotype::{decode, layout_for, WeightsKey};
use crate::records::genome_file::Evaluation;
use crate::simulate::{sample, Sample};
use gaswalk_kernels::biped::{self, BipedLanes, EXPLODED, RUNNING};
use gaswalk_kernels::trial::{network_step, TrialModel};

/// A recorded trial.
pub struct Replay {
    /// t = 0, then one sample after every network step, for `steps` steps (the biped is
    /// simulated on after a fall, for the figures; the fitness is taken at the end).
    pub samples: Vec<Sample>,
    /// Network step at which the trial ended by a fall or blow-up, if it did.
    pub ended_at: Option<usize>,
    /// The trial's fitness (docs/model.md section 4), as the evaluator computes it.
    pub fitness: f64,
    /// Physics substeps until the trial ended (all of them when it ran its full length).
    pub substeps: usize,
    /// Whether it ended as a blow-up (fitness 0, a warning).
    pub exploded: bool,
}

impl Replay {
    /// s: how long the trial lasted (substeps x dt).
    pub fn duration(&self, s: &EvalSettings) -> f64 {
        self.substeps as f64 * s.model.dt
    }
    /// The sample at which the trial ended (its last sample if it ran its length).
    pub fn end(&self) -> usize {
        self.ended_at.unwrap_or(self.samples.len() - 1)
    }
    /// How the trial ended, as summary.json and Python name it.
    pub fn ending(&self) -> &'static str {
        match self.ended_at {
            None => Ending::Completed,
            Some(_) if self.exploded => Ending::Exploded,
            Some(_) => Ending::Fell,
        }
        .name()
    }
}

/// The longest replay either surface simulates, in seconds.
pub const MAX_SECONDS: f64 = 3600.0;

/// A genome file's replay as `gaswalk replay` and `gaswalk.replay` both give it: the trial
/// of an [`Evaluation`] re-simulated for `seconds` (default: the trial's length), its
/// fitness checked against the record's, and the samples every output shows.
pub struct FileReplay {
    pub replay: Replay,
    /// The line that compares the fitness with a record made under other settings, if any.
    pub compared: Option<String>,
    /// Whether the biped was simulated on past a fall (seconds asked for beyond it).
    pub past_end: bool,
}

impl FileReplay {
    /// Replay `ev` (read from `source`) for `seconds`; `seconds_name` is how the surface
    /// spells the parameter in its refusal (`--seconds`, `seconds`). Under the record's own
    /// settings a different fitness is refused, naming both numbers.
    pub fn run(
        ev: &Evaluation,
        source: &str,
        seconds: Option<f64>,
        seconds_name: &str,
    ) -> Result<FileReplay> {
        let eval = &ev.eval;
        let secs = seconds.unwrap_or(eval.steps as f64 * eval.model.network_dt);
        if !(secs > 0.0 && secs <= MAX_SECONDS) {
            return Err(Error::Input(format!(
                "{seconds_name} must be in (0, {MAX_SECONDS}], got {secs}"
            )));
        }
        let steps = (secs / eval.model.network_dt).round() as usize;
        let replay = self::replay(&ev.genome, ev.key, eval, steps);
        let compared = ev.check_fitness(source, replay.fitness)?;
        // by default every output stops where the trial ended; with seconds past a fall
        // the biped is simulated on, and every output says where the trial ended
        let past_end = seconds.is_some()
            && replay
                .ended_at
                .is_some_and(|e| e + 1 < replay.samples.len());
        Ok(FileReplay {
            replay,
            compared,
            past_end,
        })
    }

    /// The samples the outputs show: up to the trial's end, or all simulated past it.
    pub fn samples(&self) -> &[Sample] {
        let s = &self.replay.samples;
        if self.past_end {
            s
        } else {
            &s[..=self.replay.end().min(s.len() - 1)]
        }
    }
}

/// Replay `g` as the evaluation `key` (which draws the PNN weights; other types ignore it).
pub fn replay(g: &Genome, key: WeightsKey, s: &EvalSettings, steps: usize) -> Replay {
    let lay = layout_for(g.net, s.gasnet_input, &s.readings);
    let m = TrialModel::<f32>::new(&s.model, g.net.output_range());
    let mut body = BipedLanes::<f32>::standing(&s.model);
    body.start_trial(&m.body);
    let mut blk = decode(g, &s.readings, key).trial_block(&lay);
    let mut samples = vec![sample(&m.body, &body, 0, 0, 0.0)];
    let mut ended_at = None;
    let mut fitness = None;
    let per_step = s.model.substeps();
    let mut substeps = s.steps * per_step;
    let mut exploded = false;
    for step in 1..=steps.max(s.steps) {
        let clock = body.clock;
        network_step(&m, &lay, &mut body, &mut blk);
        if step == s.steps {
            biped::observe(&m.body, &mut body);
        }
        if ended_at.is_none() && body.status != RUNNING as f32 {
            ended_at = Some(step);
            exploded = body.status == EXPLODED as f32;
            // the end was latched at the check of a state within this step: count its
            // substeps exactly (the f32 clock drifts over 20,000 additions, not over 25)
            let within = ((body.t_end - clock) as f64 / s.model.dt).round() as usize;
            substeps = (step - 1) * per_step + within.min(per_step);
        }
        if fitness.is_none() && (ended_at.is_some() || step == s.steps) {
            fitness = Some(Outcome::of_lane(&body, 0, step).fitness);
        }
        if step <= steps {
            samples.push(sample(
                &m.body,
                &body,
                0,
                0,
                step as f64 * s.model.network_dt,
            ));
        }
    }
    Replay {
        samples,
        ended_at,
        fitness: fitness.unwrap_or(0.0),
        substeps,
        exploded,
    }
}
