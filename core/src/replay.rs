//! Re-simulate one genome and record its trajectory (`replay`): the same trial as the
//! evaluator computes (a scalar lane gives identical bits), sampled every network step.

use crate::error::{Error, Result};
use crate::evolution::trial::{Ending, Outcome};
use crate::genome::Genome;
use crate::phenotype::{decode, layout_for};
use crate::records::genome_file::Evaluation;
use crate::rng::WeightsKey;
use crate::settings::EvalSettings;
use crate::simulate::{sample, Sample};
use gaswalk_kernels::biped::{self, BipedLanes, EXPLODED, RUNNING};
use gaswalk_kernels::nets::layout::Layout;
use gaswalk_kernels::trial::{contact_sensors, network_step, TrialModel};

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
pub(crate) const MAX_SECONDS: f64 = 3600.0;

/// Every trial of one evaluation replayed (one, or five under `evaluation = "varied"`,
/// docs/model.md section 13): each trial's fitness and the evaluation's, the worst.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialFitnesses {
    /// (trial name, m) in trial order.
    pub each: Vec<(&'static str, f64)>,
    /// The trial whose fitness is the evaluation's: the smallest, the earliest of equals.
    pub worst: usize,
}

impl TrialFitnesses {
    /// m: the evaluation's fitness.
    pub fn fitness(&self) -> f64 {
        self.each[self.worst].1
    }
}

/// The settings of trial `k` of `s`'s evaluation, as a single trial of the paper's protocol.
pub(crate) fn trial_settings(s: &EvalSettings, k: usize) -> Result<EvalSettings> {
    let model = s.trial_model(k)?;
    Ok(EvalSettings {
        model,
        evaluation: crate::readings::Evaluation::Paper,
        ..s.clone()
    })
}

/// Replay every trial of `g`'s evaluation under `s` and find the worst; with each trial's
/// replay, in trial order (trial `long.0` simulated for `long.1` network steps, at least its
/// length; the others for their length).
pub fn replay_trials(
    g: &Genome,
    key: WeightsKey,
    s: &EvalSettings,
    long: (usize, usize),
) -> Result<(TrialFitnesses, Vec<Replay>)> {
    let mut replays = Vec::new();
    for k in 0..s.trials_per_evaluation() {
        let e = trial_settings(s, k)?;
        let steps = if k == long.0 { long.1 } else { e.steps };
        replays.push(replay(g, key, &e, steps));
    }
    let names = s.evaluation.trials();
    let mut worst = 0;
    for (k, r) in replays.iter().enumerate() {
        if r.fitness < replays[worst].fitness {
            worst = k;
        }
    }
    let each = replays
        .iter()
        .enumerate()
        .map(|(k, r)| (names[k].name, r.fitness))
        .collect();
    Ok((TrialFitnesses { each, worst }, replays))
}

/// A genome file's replay as `gaswalk replay` and `gaswalk.replay` both give it: the trial
/// of an [`Evaluation`] re-simulated for `seconds` (default: the trial's length), its
/// fitness checked against the record's, and the samples every output shows. Under
/// variation every trial is replayed, the smallest fitness is checked, and the samples are
/// those of the trial asked for (the nominal one by default).
pub struct FileReplay {
    pub replay: Replay,
    /// The line that compares the fitness with a record made under other settings, if any.
    pub compared: Option<String>,
    /// Whether the biped was simulated on past a fall (seconds asked for beyond it).
    pub past_end: bool,
    /// Every trial's fitness (one for the paper's protocol).
    pub trials: TrialFitnesses,
    /// The trial shown (index into `trials.each`).
    pub shown: usize,
}

impl FileReplay {
    /// Replay `ev` (read from `source`) for `seconds`; `seconds_name` is how the surface
    /// spells the parameter in its refusal (`--seconds`, `seconds`); `trial` names the trial
    /// shown (default: the nominal one). Under the record's own settings a different fitness
    /// is refused, naming both numbers.
    pub fn run(
        ev: &Evaluation,
        source: &str,
        seconds: Option<f64>,
        seconds_name: &str,
        trial: Option<&str>,
    ) -> Result<FileReplay> {
        let eval = &ev.eval;
        let shown = match trial {
            Some(name) => eval.evaluation.trial_named(name)?,
            None => 0,
        };
        let secs = seconds.unwrap_or(eval.steps as f64 * eval.model.network_dt);
        if !(secs > 0.0 && secs <= MAX_SECONDS) {
            return Err(Error::Input(format!(
                "{seconds_name} must be in (0, {MAX_SECONDS}], got {secs}"
            )));
        }
        let steps = (secs / eval.model.network_dt).round() as usize;
        let (trials, mut replays) = replay_trials(&ev.genome, ev.key, eval, (shown, steps))?;
        let compared = ev.check_fitness(source, trials.fitness())?;
        let replay = replays.swap_remove(shown);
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
            trials,
            shown,
        })
    }

    /// The evaluation's fitness: the shown trial's under the paper's protocol, the smallest
    /// of the trials' under variation.
    pub fn fitness(&self) -> f64 {
        self.trials.fitness()
    }

    /// One line naming every trial's fitness and the worst (`None` for a single trial).
    pub fn trials_line(&self) -> Option<String> {
        (self.trials.each.len() > 1).then(|| {
            let each: Vec<String> = self
                .trials
                .each
                .iter()
                .map(|(n, f)| format!("{n} {f:.3} m"))
                .collect();
            format!(
                "trials: {}; the worst, {}, gives the evaluation's fitness {:.3} m; shown: {}",
                each.join(", "),
                self.trials.each[self.trials.worst].0,
                self.fitness(),
                self.trials.each[self.shown].0
            )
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
    replay_with(g, key, s, steps, None)
}

/// What an observer of a replay sees after each network step: the step (1-based), the
/// network's layout and block (one scalar lane) after it, and the contact sensors it read.
pub(crate) struct AfterStep<'a> {
    pub step: usize,
    pub layout: &'a Layout,
    pub block: &'a [f32],
    /// 0 or 1: the left and right foot's contact sensor as the network read it this step.
    pub contact: [f32; 2],
}

/// [`replay`], calling `observe` after every network step; the observer only reads, so the
/// trial is bit for bit the same.
pub(crate) fn replay_observed(
    g: &Genome,
    key: WeightsKey,
    s: &EvalSettings,
    steps: usize,
    observe: &mut dyn FnMut(AfterStep),
) -> Replay {
    replay_with(g, key, s, steps, Some(observe))
}

/// The one replay loop; the contact sensors are read for an observer only (the network
/// step reads its own).
fn replay_with(
    g: &Genome,
    key: WeightsKey,
    s: &EvalSettings,
    steps: usize,
    mut observe: Option<&mut dyn FnMut(AfterStep)>,
) -> Replay {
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
        let contact = observe.is_some().then(|| contact_sensors(&m, &body));
        network_step(&m, &lay, &mut body, &mut blk);
        if let (Some(observe), Some(contact)) = (observe.as_mut(), contact) {
            observe(AfterStep {
                step,
                layout: &lay,
                block: &blk,
                contact,
            });
        }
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
