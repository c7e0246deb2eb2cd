//! Out-of-order exact scheduling of one run (docs/model.md section 5, `exact`): evaluations are issued as
//! early as the sequential algorithm allows and committed strictly in its order, so the
//! results are the sequential GA's bit for bit while the lanes stay full.
//!
//! Tournament n's members come from its own stream, so they are known before any earlier
//! tournament is evaluated; only its comparison needs the cells it reads to be final. A cell
//! is final for tournament n once its last writer before n is known: the committed state,
//! or an earlier evaluation already back (its child and fitness are what the cell will hold
//! when n is played in the sequential order, even if an older trial is still running and
//! holds up the commit). Tournament n is played (and its child issued) as soon as none of
//! its three cells can still be written by an earlier tournament: neither the target of an
//! earlier evaluation still out, nor a cell an earlier waiting tournament may write (its
//! unsettled members, and the weakest of its settled ones; it never writes the others).
//! Tournaments of generation 1 start while generation 0 is still being evaluated. Commits
//! apply every outcome in evaluation order, so each cell is written in the sequential
//! order and every tournament reads exactly what the sequential algorithm reads
//! (tests/evolution.rs checks it against the one-child-at-a-time algorithm with outcomes
//! delivered in a scrambled order).
//!
//! `generation` batching keeps its own shape: a whole pseudo-generation at a time.

use super::trial::Outcome;
use crate::evolution::state::{Pending, RunState};
use crate::ga::{self, Members};
use crate::genome::Genome;
use crate::settings::Batching;
use std::collections::{BTreeMap, VecDeque};

/// An issued evaluation, until it is committed.
struct Open {
    genome: Genome,
    cell: usize,
    outcome: Option<Outcome>,
}

/// The in-flight work of one run.
#[derive(Default)]
pub struct Pipeline {
    /// evaluation index -> issued evaluation
    open: BTreeMap<u64, Open>,
    /// Tournaments looked at but not yet playable, in order, with their members.
    waiting: VecDeque<(u64, Members)>,
    /// The next tournament never looked at (0: start from the run's count).
    next_tournament: u64,
    /// Whether the initial population has been issued (a fresh run only).
    initial_issued: bool,
    /// Scratch of [`Pipeline::issue`], kept so that issuing allocates nothing once grown.
    candidates: Vec<(u64, Members)>,
    issued_now: Vec<(u64, ga::Offspring)>,
    /// [cell] the population as the candidate being looked at finds it: fitness, the open
    /// evaluation whose genome now holds the cell (None: the committed one), unsettled.
    seen_fitness: Vec<f64>,
    seen_from: Vec<Option<u64>>,
    unsettled: Vec<bool>,
}

impl Pipeline {
    /// Evaluations issued and not yet committed.
    pub fn in_flight(&self) -> usize {
        self.open.len()
    }

    /// Issue every evaluation that may start now; `out` (cleared first) receives their
    /// evaluation indices (their genomes: [`Pipeline::genome`]).
    pub fn issue(&mut self, state: &RunState, out: &mut Vec<u64>) {
        out.clear();
        if state.finished() {
            return;
        }
        // evaluations per generation; also how many tournaments past the oldest uncommitted
        // one may be looked at
        let p = state.per_generation();
        // generation 0: the whole initial population at once (runs resume only at
        // generation boundaries, so a count below one population means a fresh run)
        if state.evaluations < p && !self.initial_issued {
            self.initial_issued = true;
            for (i, g) in state.population.iter().enumerate() {
                self.open_one(i as u64, g.clone(), i, out);
            }
        }
        if state.spec.batching == Batching::Generation {
            if state.evaluations >= p && self.open.is_empty() {
                if let Pending::Offspring(batch) = state.pending() {
                    for (k, o) in batch.into_iter().enumerate() {
                        self.open_one(state.evaluations + k as u64, o.child, o.target, out);
                    }
                }
            }
            return;
        }
        let total = state.spec.generations * p;
        // the oldest tournament not committed
        let first_open = state.evaluations.saturating_sub(p);
        let limit = (first_open + p).min(total);
        // The population as the candidate being looked at will find it: the committed
        // cells, overwritten in order by every earlier evaluation already back; a cell is
        // unsettled while an earlier writer is still out (issued and not back, or waiting
        // and possibly writing it). Issued evaluations count only for the later candidates:
        // one issued out of order may replace a cell an earlier waiting tournament reads.
        // (scratch kept in the pipeline: issuing allocates nothing once grown)
        let size = state.population.len();
        let mut fitness = std::mem::take(&mut self.seen_fitness);
        fitness.clear();
        fitness.extend_from_slice(&state.fitness);
        let mut from = std::mem::take(&mut self.seen_from);
        from.clear();
        from.resize(size, None);
        let mut unsettled = std::mem::take(&mut self.unsettled);
        unsettled.clear();
        unsettled.resize(size, false);
        let mut issued_before = self.open.iter().peekable();
        let reads = |m: &Members| [m.principal, m.others[0], m.others[1]];
        let net = state.spec.net;
        let seed = state.spec.seed;
        // tournaments still waiting go back into `self.waiting`, in order
        let mut candidates = std::mem::take(&mut self.candidates);
        let mut issued_now = std::mem::take(&mut self.issued_now);
        candidates.extend(self.waiting.drain(..));
        let fresh = (self.next_tournament.max(first_open)..limit).map(|n| {
            (
                n,
                ga::draw_members(&state.spec.ga, &mut ga::tournament_stream(net, seed, n)),
            )
        });
        for (n, m) in candidates.drain(..).chain(fresh) {
            while let Some((&e, o)) = issued_before.next_if(|(&e, _)| e < p + n) {
                match o.outcome {
                    Some(back) => {
                        fitness[o.cell] = back.fitness;
                        from[o.cell] = Some(e);
                        unsettled[o.cell] = false;
                    }
                    None => unsettled[o.cell] = true,
                }
            }
            if reads(&m).iter().any(|&c| unsettled[c]) {
                // It will write its weakest member: one of the unsettled cells, or else
                // the weakest of the settled ones (the tournament's own order: lowest
                // fitness, ties to the later-drawn); the others it leaves alone.
                let settled = reads(&m).into_iter().filter(|&c| !unsettled[c]);
                let weakest_settled = ga::weakest(settled, &fitness);
                if let Some(c) = weakest_settled {
                    unsettled[c] = true;
                }
                self.waiting.push_back((n, m));
                continue;
            }
            let o = ga::tournament_on(
                seed,
                n,
                &state.spec.eval.readings,
                &state.spec.ga,
                |c| match from[c] {
                    Some(e) => &self.open[&e].genome,
                    None => &state.population[c],
                },
                &fitness,
            );
            unsettled[o.target] = true;
            issued_now.push((n, o));
        }
        drop(issued_before);
        for (n, o) in issued_now.drain(..) {
            self.open_one(p + n, o.child, o.target, out);
        }
        self.next_tournament = self.next_tournament.max(limit);
        self.candidates = candidates;
        self.issued_now = issued_now;
        self.seen_fitness = fitness;
        self.seen_from = from;
        self.unsettled = unsettled;
    }

    /// The genome of issued evaluation `e`.
    pub fn genome(&self, e: u64) -> &Genome {
        &self.open[&e].genome
    }

    /// Issue evaluation `e` of `genome`, which will write `cell`.
    fn open_one(&mut self, e: u64, genome: Genome, cell: usize, out: &mut Vec<u64>) {
        out.push(e);
        self.open.insert(
            e,
            Open {
                genome,
                cell,
                outcome: None,
            },
        );
    }

    /// Record the outcome of evaluation `e`.
    pub fn deliver(&mut self, e: u64, o: Outcome) {
        let open = self
            .open
            .get_mut(&e)
            .expect("outcome of an issued evaluation");
        open.outcome = Some(o);
    }

    /// Commit the evaluated prefix in evaluation order, stopping after a generation closes.
    /// Returns (evaluations committed, whether a generation closed).
    pub fn commit(&mut self, state: &mut RunState) -> (u64, bool) {
        let mut committed = 0;
        loop {
            let Some(mut entry) = self.open.first_entry() else {
                return (committed, false);
            };
            // the next evaluation of the sequential order may not even be issued yet
            if *entry.key() != state.evaluations || entry.get().outcome.is_none() {
                return (committed, false);
            }
            let o = entry.get_mut().outcome.take().expect("checked");
            let open = entry.remove();
            committed += 1;
            if state.commit(open.genome, open.cell, &o) {
                return (committed, true);
            }
        }
    }
}
