//! One evolutionary run's state between batches (population, fitness, counters, history,
//! peak), how it advances batch by batch, and when it is written. Pure: the run folder that
//! holds it is [`super::run`].

use super::trial::{Ending, Outcome};
use crate::error::{Error, Result};
use crate::ga::{self, Offspring};
use crate::genome::Genome;
use crate::records::champion::Champion;
use crate::records::checkpoint::Checkpoint;
use crate::records::generations::GenerationRecord;
use crate::records::run_record::{self};
use crate::rng::WeightsKey;
use crate::settings::RunSpec;
use serde_json::Value as Json;

/// Generations between checkpoints, at least.
pub(crate) const CHECKPOINT_EVERY: u64 = 5;
/// Seconds between checkpoints of one run, at least.
pub(crate) const CHECKPOINT_SECONDS: f64 = 10.0;

/// Whether a run's files and checkpoint are written after this generation: at its end, and
/// every [`CHECKPOINT_EVERY`] generations once [`CHECKPOINT_SECONDS`] have passed since the
/// last write (`None`: never written by this process). A killed run redoes at most about that
/// much work, with the same results. (Writing three fsynced files every generation cost about
/// 6 % of a study; a 370 kB checkpoint every 5 generations, about 3 %.)
pub(crate) fn checkpoint_due(state: &RunState, last_written: Option<std::time::Instant>) -> bool {
    state.finished()
        || (state.generations_done().is_multiple_of(CHECKPOINT_EVERY)
            && last_written.is_none_or(|t| t.elapsed().as_secs_f64() >= CHECKPOINT_SECONDS))
}

impl RunSpec {
    /// run.json: every setting that decides the results, and the build (records::run_record).
    pub fn to_json(&self) -> Json {
        run_record::run_json(self)
    }
    /// The settings object alone (run.json without provenance), as champion records embed it.
    pub fn settings_json(&self) -> Json {
        run_record::settings_json(self)
    }
}

/// The whole state of a run between batches.
#[derive(Clone, Debug)]
pub struct RunState {
    pub spec: RunSpec,
    pub population: Vec<Genome>,
    pub fitness: Vec<f64>,
    /// Evaluation index that produced each cell's genome.
    pub born: Vec<u64>,
    pub evaluations: u64,
    pub history: Vec<GenerationRecord>,
    pub peak: Option<Champion>,
    pub warnings: u64,
}

/// Genomes waiting for evaluation: the initial population, or a batch of offspring.
pub enum Pending {
    Initial(Vec<Genome>),
    Offspring(Vec<Offspring>),
}

impl Pending {
    pub fn genomes(&self) -> Vec<&Genome> {
        match self {
            Pending::Initial(g) => g.iter().collect(),
            Pending::Offspring(o) => o.iter().map(|o| &o.child).collect(),
        }
    }
}

impl RunState {
    pub fn new(spec: RunSpec) -> RunState {
        let population = ga::initial_population(spec.net, spec.seed, &spec.eval.readings, &spec.ga);
        let size = population.len();
        RunState {
            spec,
            population,
            fitness: vec![f64::NEG_INFINITY; size],
            born: (0..size as u64).collect(),
            evaluations: 0,
            history: Vec::new(),
            peak: None,
            warnings: 0,
        }
    }

    /// Evaluations per generation: the population (paper: 100).
    pub(crate) fn per_generation(&self) -> u64 {
        self.spec.ga.population() as u64
    }

    /// Generations completed (generation 0 = the initial population evaluated).
    pub(crate) fn generations_done(&self) -> u64 {
        self.evaluations / self.per_generation()
    }

    pub fn finished(&self) -> bool {
        self.generations_done() > self.spec.generations
    }

    /// Total evaluations of the run: the initial population plus one population per
    /// generation.
    pub(crate) fn total_evaluations(&self) -> u64 {
        (self.spec.generations + 1) * self.per_generation()
    }

    pub fn pending(&self) -> Pending {
        if self.evaluations == 0 {
            return Pending::Initial(self.population.clone());
        }
        let per = self.per_generation();
        let n = self.evaluations - per; // next tournament
        let left_in_generation = per - n % per;
        Pending::Offspring(ga::next_batch(
            &self.spec,
            n,
            left_in_generation,
            &self.population,
            &self.fitness,
        ))
    }

    /// The PNN weights key of pending genome `i` (it will be evaluation `evaluations + i`).
    pub fn weights_key(&self, i: usize) -> WeightsKey {
        WeightsKey {
            seed: self.spec.seed,
            evaluation: self.evaluations + i as u64,
        }
    }

    /// Insert one evaluated genome, the next in evaluation order, into `cell` (docs/model.md section 5: the
    /// initial population fills cell i with evaluation i; a child replaces its tournament's
    /// weakest). Counts it, keeps the peak, and closes a generation every 100 evaluations;
    /// returns true if it closed one.
    pub fn commit(&mut self, genome: Genome, cell: usize, o: &Outcome) -> bool {
        let e = self.evaluations;
        if o.ending == Ending::Exploded {
            self.warnings += 1;
        }
        if self.peak.as_ref().is_none_or(|p| o.fitness > p.fitness) {
            self.peak = Some(Champion {
                fitness: o.fitness,
                genome: genome.clone(),
                seed: self.spec.seed,
                evaluation: e,
                generation: e / self.per_generation(),
            });
        }
        self.evaluations += 1;
        self.population[cell] = genome;
        self.fitness[cell] = o.fitness;
        self.born[cell] = e;
        if !self.evaluations.is_multiple_of(self.per_generation()) {
            return false;
        }
        self.history.push(GenerationRecord {
            generation: self.generations_done() - 1,
            evaluations: self.evaluations,
            stats: ga::stats(&self.fitness),
            peak: self.peak.as_ref().map_or(f64::NAN, |p| p.fitness),
            warnings: self.warnings,
        });
        true
    }

    /// Insert evaluated genomes (in tournament order); returns true if a generation ended.
    pub fn complete(&mut self, pending: Pending, outcomes: &[Outcome]) -> bool {
        let mut ended = false;
        match pending {
            Pending::Initial(genomes) => {
                for (i, (g, o)) in genomes.into_iter().zip(outcomes).enumerate() {
                    ended |= self.commit(g, i, o);
                }
            }
            Pending::Offspring(batch) => {
                for (off, o) in batch.into_iter().zip(outcomes) {
                    ended |= self.commit(off.child, off.target, o);
                }
            }
        }
        ended
    }

    /// The fittest genome of the current population (lowest cell on ties).
    pub fn final_best(&self) -> Champion {
        let mut best = 0;
        for i in 1..self.population.len() {
            if self.fitness[i] > self.fitness[best] {
                best = i;
            }
        }
        Champion {
            fitness: self.fitness[best],
            genome: self.population[best].clone(),
            seed: self.spec.seed,
            evaluation: self.born[best],
            generation: self.born[best] / self.per_generation(),
        }
    }

    pub(super) fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            settings: self.spec.settings_json(),
            evaluations: self.evaluations,
            warnings: self.warnings,
            fitness: self.fitness.clone(),
            born: self.born.clone(),
            population: self.population.iter().map(Genome::to_flat).collect(),
            peak: self.peak.clone(),
            history: self.history.clone(),
        }
    }

    pub(super) fn from_checkpoint(spec: RunSpec, cp: Checkpoint, ctx: &str) -> Result<RunState> {
        let bad = |what: &str| {
            Error::Input(format!(
                "{ctx}: malformed checkpoint ({what}); delete it to start the run afresh"
            ))
        };
        let population = cp
            .population
            .iter()
            .map(|flat| {
                Genome::from_flat(spec.net, flat).map_err(|e| bad(&format!("population: {e}")))
            })
            .collect::<Result<Vec<_>>>()?;
        let size = spec.ga.population();
        if population.len() != size || cp.fitness.len() != size || cp.born.len() != size {
            return Err(bad("population size"));
        }
        Ok(RunState {
            spec,
            population,
            fitness: cp.fitness,
            born: cp.born,
            evaluations: cp.evaluations,
            history: cp.history,
            peak: cp.peak,
            warnings: cp.warnings,
        })
    }
}
