//! Runs many evolutionary runs together (docs/model.md section 6). Runs of one type share a lane pool
//! ([`Engine`]): each run keeps in the pool every evaluation the sequential order already
//! allows ([`Pipeline`]), and commits its outcomes in that order as they come back, so the
//! lanes stay busy while each run follows its own sequential GA exactly. Groups of runs go
//! to the rayon workers. A run's results are the same as when it runs alone.

use super::trial::Usage;
use crate::engine::Engine;
use crate::error::Result;
use crate::evolution::decision::{Decision, Journal};
use crate::evolution::state::RunState;
use crate::phenotype::{decode_into, Phenotype};
use crate::pipeline::Pipeline;
use crate::rng::WeightsKey;
use crate::run::{RunDir, Verdict};
use crate::settings::RunSpec;
use gaswalk_kernels::SinCos;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One run to do: what and where.
#[derive(Clone, Debug)]
pub struct RunPlan {
    pub spec: RunSpec,
    pub dir: PathBuf,
    /// What progress lines name the run by besides type and seed (a sweep's variant).
    pub label: Option<String>,
}

/// How to report progress.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verbosity {
    /// A line per generation of every run (used by `evolve`).
    EveryGeneration,
    /// A bar on a terminal, else a line every few seconds and one per finished run.
    Summary,
    Quiet,
}

#[derive(Clone, Debug, Default)]
pub struct StudySummary {
    pub runs_done: usize,
    pub runs_skipped: usize,
    pub evaluations: u64,
    /// Trials run: the evaluations, or five times as many under `evaluation = "varied"`.
    pub trials: u64,
    pub seconds: f64,
    /// s: from the first worker finding no group left to the end (the other workers' pools
    /// spread over it only while they hold two chunks or more).
    pub tail_seconds: f64,
    pub usage: Usage,
    pub warnings: u64,
}

impl StudySummary {
    pub fn closing_line(&self) -> String {
        format!(
            "{} run(s) done, {} already finished; {} evaluations ({} trials) in {:.1} s = {:.0} evaluations/s; {:.1} M trial steps = {:.2} M/s; lane utilisation {:.1} % (useful / computed lane-steps); {:.1} s after the first worker ran out of groups; {} physics warning(s)",
            self.runs_done,
            self.runs_skipped,
            self.evaluations,
            self.trials,
            self.seconds,
            self.evaluations as f64 / self.seconds.max(1e-9),
            self.usage.useful_lane_steps as f64 * 1e-6,
            self.usage.useful_lane_steps as f64 * 1e-6 / self.seconds.max(1e-9),
            100.0 * self.usage.utilisation(),
            self.tail_seconds,
            self.warnings
        )
    }
}

struct Active {
    plan: RunPlan,
    dir: RunDir,
    /// Held while this process works on the run folder.
    state: RunState,
    timing: Vec<(u64, f64)>,
    generation_started: Instant,
    /// When this process last wrote the run's files.
    last_written: Option<Instant>,
}

impl Active {
    /// After a generation closed: its files, its log line, and the run's end.
    fn generation_closed(&mut self, progress: &Progress, summary: &mut GroupSummary) -> Result<()> {
        let g = self.state.generations_done() - 1;
        self.timing
            .push((g, self.generation_started.elapsed().as_secs_f64()));
        self.generation_started = Instant::now();
        if crate::evolution::state::checkpoint_due(&self.state, self.last_written) {
            self.dir.write_generation(&self.state, &self.timing)?;
            self.last_written = Some(Instant::now());
        }
        let h = self.state.history.last().expect("a generation ended");
        let spec = &self.plan.spec;
        if progress.verbosity == Verbosity::EveryGeneration {
            progress.line(format!(
                "{} seed {}: generation {:>3}/{} best {:.4} mean {:.4} median {:.4} peak {:.4} m",
                spec.net.id,
                spec.seed,
                g,
                spec.generations,
                h.stats.best,
                h.stats.mean,
                h.stats.median,
                h.peak
            ));
        }
        if self.state.finished() {
            summary.runs_done += 1;
            summary.warnings += self.state.warnings;
            let n = progress.runs_done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(b) = &progress.bar {
                b.set_message(format!("{n}/{} runs done", progress.runs_total));
            }
            progress.line(format!(
                "finished {}{} seed {} ({n}/{} runs): peak {:.4} m, final best {:.4} m",
                self.plan
                    .label
                    .as_ref()
                    .map_or(String::new(), |l| format!("{l} ")),
                spec.net.id,
                spec.seed,
                progress.runs_total,
                self.state.peak.as_ref().map_or(0.0, |p| p.fitness),
                self.state.final_best().fitness
            ));
        }
        Ok(())
    }
}

/// Run (or resume) every plan; finished runs are skipped unless `force`.
pub fn run_all(plans: &[RunPlan], force: bool, verbosity: Verbosity) -> Result<StudySummary> {
    prepare(plans, force)?.run(verbosity)
}

/// Every run folder of a study locked and checked, nothing written yet: what
/// [`prepare`] returns and [`Prepared::run`] carries out. A command that has more to write
/// (a sweep's copy of its file) writes it between the two, so that a refusal changes nothing.
pub struct Prepared {
    checked: Vec<CheckedRun>,
    /// The folders [`prepare`] made for its locks (topmost new folder, run folder).
    made: Vec<(PathBuf, PathBuf)>,
}

/// One run folder after the checks: its plan, folder, lock, decision and starting state
/// (None: finished, nothing to do).
type CheckedRun = (
    RunPlan,
    RunDir,
    crate::files::FolderLock,
    Verdict,
    Option<RunState>,
);

/// A refusal while runs of the same command hold an interrupted `--force` to these very
/// settings (a force killed before it had written its journal in every run folder): the
/// refusal names the force and what finishes it, instead of reading as a plain mismatch.
fn naming_an_interrupted_force(e: crate::error::Error, plans: &[RunPlan]) -> crate::error::Error {
    let forced: Vec<String> = plans
        .iter()
        .filter(|p| RunDir::new(&p.dir).holds_interrupted_force_to(&p.spec))
        .map(|p| p.dir.display().to_string())
        .collect();
    match e {
        crate::error::Error::Input(m) if !forced.is_empty() => crate::error::Error::Input(format!(
            "{m}. Note: a --force to exactly these settings was interrupted before it had reached every run ({} of this command's runs hold its journal: {}); rerun this command with --force to finish it (old runs it already set aside stay in .replaced/), or the old command to restore them",
            forced.len(),
            forced.join(", ")
        )),
        other => other,
    }
}

/// Lock and check every run folder of `plans` (see [`run_all`]).
pub fn prepare(plans: &[RunPlan], force: bool) -> Result<Prepared> {
    // First every folder is locked and checked, and every checkpoint that a resumption or
    // an extension needs is read and checked, so that a refusal (a damaged checkpoint, other
    // settings, another seed) leaves every folder as it was; only then is anything written.
    let mut checked = Vec::new();
    // run folders this call made (the topmost new folder, the run folder), so that a
    // refusal leaves no empty folders holding only a lock file
    let mut made: Vec<(PathBuf, PathBuf)> = Vec::new();
    let mut held = Vec::new();
    let refused = (|| {
        for plan in plans {
            let dir = RunDir::new(&plan.dir);
            let new_top = crate::files::first_missing(&plan.dir);
            let lock = dir.lock()?;
            if let Some(top) = new_top {
                made.push((top, plan.dir.clone()));
            }
            let verdict = match dir.decide(&plan.spec, force) {
                Ok(v) => v,
                Err(e) => {
                    held.push(lock);
                    return Err(naming_an_interrupted_force(e, plans));
                }
            };
            let decision = verdict.decision;
            let state = match decision {
                Decision::Finished => None,
                Decision::Replace => Some(RunState::new(plan.spec.clone())),
                Decision::Extend | Decision::StartOrResume => {
                    if decision == Decision::Extend && !dir.checkpoint_path().exists() {
                        crate::say!(
                            "{}: finished without a checkpoint; extending it recomputes every generation from 0 (the same results, more time)",
                            plan.dir.display()
                        );
                    }
                    // the state as the decision saw it (the old run's, for a restore)
                    match verdict.view.load_or_start(plan.spec.clone(), false) {
                        Ok(s) => Some(s),
                        Err(e) => {
                            held.push(lock);
                            return Err(e);
                        }
                    }
                }
            };
            // a folder this command will change must take new files (an extension met a
            // read-only folder after rewriting others): checked before any is changed
            if state.is_some() || verdict.journal == Journal::Restore {
                if let Err(e) = crate::files::check_writable(&plan.dir) {
                    held.push(lock);
                    return Err(e);
                }
            }
            checked.push((plan.clone(), dir, lock, verdict, state));
        }
        Ok(())
    })();
    if let Err(e) = refused {
        // still holding every lock taken: nobody else can be using these folders
        for (top, leaf) in made.iter().rev() {
            crate::files::remove_made_folders(leaf, top);
        }
        drop(held);
        drop(checked);
        return Err(e);
    }
    Ok(Prepared { checked, made })
}

impl Prepared {
    /// Give the plans up (a later check refused them): the folders made for the locks go
    /// again, while the locks are still held; nothing else was written.
    pub fn abandon(self) {
        for (top, leaf) in self.made.iter().rev() {
            crate::files::remove_made_folders(leaf, top);
        }
    }

    /// Carry out the checked plans.
    pub fn run(self, verbosity: Verbosity) -> Result<StudySummary> {
        run_checked(self.checked, verbosity)
    }
}

fn run_checked(checked: Vec<CheckedRun>, verbosity: Verbosity) -> Result<StudySummary> {
    let started = Instant::now();
    let mut summary = StudySummary::default();
    let folders: Vec<RunDir> = checked.iter().map(|c| c.1.clone()).collect();
    // every run folder stays locked until the end, when the set-aside runs are cleared
    let (active, locks) = open_runs(checked, &mut summary, verbosity)?;
    let progress = Progress::new(&active, verbosity, started);
    let (outcomes, first_idle) = run_groups(active, &progress);
    if let Some(b) = &progress.bar {
        b.finish_and_clear();
    }
    for o in outcomes {
        let g = o?;
        summary.runs_done += g.runs_done;
        summary.evaluations += g.evaluations;
        summary.trials += g.trials;
        summary.warnings += g.warnings;
        summary.usage.add(g.usage);
    }
    // every run of the command finished: the runs a force replaced are no longer needed
    for dir in &folders {
        dir.clear_replaced();
    }
    drop(locks);
    summary.seconds = started.elapsed().as_secs_f64();
    summary.tail_seconds = first_idle.map_or(0.0, |t| t.elapsed().as_secs_f64());
    Ok(summary)
}

/// Settle each checked run folder (journals, force, set-aside) and open the runs that have
/// work left; finished and skipped runs are counted in `summary`. Returns the runs to
/// compute and the folder locks, held until the command ends.
fn open_runs(
    checked: Vec<CheckedRun>,
    summary: &mut StudySummary,
    verbosity: Verbosity,
) -> Result<(Vec<Active>, Vec<crate::files::FolderLock>)> {
    // A force is old-or-new across the command: first every forced run records what it is
    // forced to, then journals are settled (restores, set-asides), and the old runs stay in
    // `.replaced/` until every run of the command has finished.
    for (plan, dir, _, verdict, _) in &checked {
        if verdict.decision == Decision::Replace {
            dir.write_force_intent(&plan.spec)?;
        }
    }
    let mut active: Vec<Active> = Vec::new();
    let mut locks = Vec::new();
    for (plan, dir, lock, verdict, state) in checked {
        locks.push(lock);
        dir.remove_temporaries();
        if verdict.journal == Journal::Restore {
            dir.restore_set_aside()?;
        }
        let Some(state) = state else {
            summary.runs_skipped += 1;
            continue;
        };
        match verdict.decision {
            Decision::Replace => dir.set_aside()?,
            Decision::Extend => dir.reopen()?,
            _ => {}
        }
        if state.finished() {
            // checkpoint complete but final files missing: rewrite them, run.json first (an
            // extension killed early left its own length there; this run is the checkpoint's)
            dir.write_run_json(&state)?;
            dir.write_generation(&state, &dir.read_timing(state.generations_done()))?;
            summary.runs_done += 1;
            continue;
        }
        dir.write_start(&state, rayon::current_num_threads())?;
        let timing = dir.read_timing(state.generations_done());
        if verbosity == Verbosity::EveryGeneration && state.evaluations > 0 {
            crate::say!(
                "{} seed {}: resuming after generation {}",
                plan.spec.net.id,
                plan.spec.seed,
                state.generations_done() - 1
            );
        }
        active.push(Active {
            plan: plan.clone(),
            dir,
            state,
            timing,
            generation_started: Instant::now(),
            last_written: None,
        });
    }
    Ok((active, locks))
}

/// Compute the runs on every worker: the runs are partitioned into lane-pool groups, which
/// workers take in plan order (so a long sweep finishes its variants in order, and an
/// interrupted one leaves whole variants done; results do not depend on it). Returns each
/// group's outcome and when the first worker found the queue empty.
fn run_groups(
    active: Vec<Active>,
    progress: &Progress,
) -> (Vec<Result<GroupSummary>>, Option<Instant>) {
    let workers = rayon::current_num_threads();
    let queue = Mutex::new(
        partition(active, workers)
            .into_iter()
            .collect::<std::collections::VecDeque<_>>(),
    );
    let outcomes = Mutex::new(Vec::new());
    // Workers that found the queue empty; the pools still running then spread their steps
    // over them, so the study's last groups do not run on one core.
    let idle = AtomicUsize::new(0);
    let first_idle: Mutex<Option<Instant>> = Mutex::new(None);
    rayon::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|_| {
                loop {
                    let next = queue.lock().expect("queue lock").pop_front();
                    let Some(group) = next else { break };
                    let result = run_group(group, progress, &idle);
                    outcomes.lock().expect("outcome lock").push(result);
                }
                idle.fetch_add(1, Ordering::Relaxed);
                first_idle
                    .lock()
                    .expect("idle lock")
                    .get_or_insert_with(Instant::now);
            });
        }
    });
    (
        outcomes.into_inner().expect("outcome lock"),
        first_idle.into_inner().expect("idle lock"),
    )
}

/// Shared progress reporting of all groups.
struct Progress {
    bar: Option<ProgressBar>,
    verbosity: Verbosity,
    total: u64,
    runs_total: usize,
    started: Instant,
    done: AtomicU64,
    runs_done: AtomicUsize,
    last_line: Mutex<Instant>,
}

impl Progress {
    /// Progress of the evaluations the `active` runs have left: a bar on a terminal at the
    /// summary verbosity, plain lines otherwise.
    fn new(active: &[Active], verbosity: Verbosity, started: Instant) -> Progress {
        // trials, not evaluations: an evaluation under variation is five trials' work
        let total: u64 = active
            .iter()
            .map(|a| {
                (a.state.total_evaluations() - a.state.evaluations)
                    * a.plan.spec.eval.trials_per_evaluation() as u64
            })
            .sum();
        let bar = (verbosity == Verbosity::Summary && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent}% {human_pos}/{human_len} trials, {per_sec}, ETA {eta} {msg}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            b
        });
        Progress {
            bar,
            verbosity,
            total,
            runs_total: active.len(),
            started,
            done: AtomicU64::new(0),
            runs_done: AtomicUsize::new(0),
            last_line: Mutex::new(Instant::now()),
        }
    }
}

impl Progress {
    /// `n` more trials done.
    fn evaluated(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(b) = &self.bar {
            b.set_position(done);
        } else if self.verbosity == Verbosity::Summary {
            let mut last = self.last_line.lock().expect("progress lock");
            if last.elapsed() > Duration::from_secs(10) {
                *last = Instant::now();
                let rate = done as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
                crate::say!(
                    "progress: {done}/{} trials ({:.1} %), {rate:.0} trials/s, about {:.0} s left, {}/{} runs done",
                    self.total,
                    100.0 * done as f64 / self.total.max(1) as f64,
                    (self.total.saturating_sub(done)) as f64 / rate.max(1e-9),
                    self.runs_done.load(Ordering::Relaxed),
                    self.runs_total
                );
            }
        }
    }
    fn line(&self, msg: String) {
        match (&self.bar, self.verbosity) {
            (Some(b), _) => b.println(msg),
            (None, Verbosity::Quiet) => {}
            (None, _) => crate::say!("{msg}"),
        }
    }
}

#[derive(Default)]
struct GroupSummary {
    runs_done: usize,
    evaluations: u64,
    trials: u64,
    warnings: u64,
    usage: Usage,
}

/// Runs of one type share a lane pool; big groups are split until there are enough groups
/// to keep every worker busy.
fn partition(active: Vec<Active>, want: usize) -> Vec<Vec<Active>> {
    let mut groups: Vec<Vec<Active>> = Vec::new();
    for a in active {
        match groups.iter_mut().find(|g| {
            g[0].plan.spec.net == a.plan.spec.net && g[0].plan.spec.eval == a.plan.spec.eval
        }) {
            Some(g) => g.push(a),
            None => groups.push(vec![a]),
        }
    }
    while groups.len() < want {
        let (k, len) = groups
            .iter()
            .enumerate()
            .map(|(k, g)| (k, g.len()))
            .max_by_key(|x| x.1)
            .unwrap_or((0, 0));
        if len < 2 {
            break;
        }
        let tail = groups[k].split_off(len / 2);
        groups.push(tail);
    }
    longest_first(&mut groups);
    groups
}

/// Within each stretch of groups of the same settings (a study, or one variant of a sweep,
/// whose order is kept), the costliest types first, so that the study ends on short
/// groups and no worker waits long for the last one. Cost: the lane block of the type's
/// network (its parameters and state, growing with the synapses a step updates); the
/// order changes no result.
fn longest_first(groups: &mut [Vec<Active>]) {
    let cost = |g: &Vec<Active>| {
        let spec = &g[0].plan.spec;
        crate::phenotype::layout_for(spec.net, spec.eval.gasnet_input, &spec.eval.readings).stride
    };
    let same_settings = |a: &Vec<Active>, b: &Vec<Active>| {
        let (a, b) = (&a[0].plan.spec, &b[0].plan.spec);
        (
            a.generations,
            a.batching,
            &a.eval.model,
            a.eval.steps,
            a.eval.readings,
        ) == (
            b.generations,
            b.batching,
            &b.eval.model,
            b.eval.steps,
            b.eval.readings,
        ) && a.eval.gasnet_input == b.eval.gasnet_input
            && a.eval.evaluation == b.eval.evaluation
    };
    let mut start = 0;
    while start < groups.len() {
        let mut end = start + 1;
        while end < groups.len() && same_settings(&groups[start], &groups[end]) {
            end += 1;
        }
        groups[start..end].sort_by_key(|g| std::cmp::Reverse(cost(g)));
        start = end;
    }
}

fn run_group(group: Vec<Active>, progress: &Progress, idle: &AtomicUsize) -> Result<GroupSummary> {
    struct RunGroup<'a>(Vec<Active>, &'a Progress, &'a AtomicUsize);
    impl crate::engine::AtLaneWidth for RunGroup<'_> {
        type Output = Result<GroupSummary>;
        fn run<L: SinCos>(self) -> Self::Output {
            run_group_with::<L>(self.0, self.1, self.2)
        }
    }
    let width = group[0].plan.spec.eval.lane_width;
    crate::engine::at_lane_width(width, RunGroup(group, progress, idle))
}

fn run_group_with<L: SinCos>(
    mut runs: Vec<Active>,
    progress: &Progress,
    idle: &AtomicUsize,
) -> Result<GroupSummary> {
    // timing.csv counts from when the group starts, not from when it was queued
    for a in runs.iter_mut() {
        a.generation_started = Instant::now();
    }
    let spec0 = runs[0].plan.spec.clone();
    let trials_per_evaluation = spec0.eval.trials_per_evaluation() as u64;
    let mut engine = Engine::<L, (usize, u64)>::new(spec0.net, &spec0.eval);
    let mut pipes: Vec<Pipeline> = runs.iter().map(|_| Pipeline::default()).collect();
    let mut summary = GroupSummary::default();
    // runs whose state changed since they last issued work
    let mut dirty: Vec<usize> = (0..runs.len()).collect();
    // every child is decoded into this one phenotype, then into a lane block of the pool
    let mut scratch = Phenotype::empty(spec0.net);
    let mut finished = Vec::new();
    let mut issued = Vec::new();
    loop {
        for &r in &dirty {
            let a = &runs[r];
            pipes[r].issue(&a.state, &mut issued);
            for &e in &issued {
                let key = WeightsKey {
                    seed: a.plan.spec.seed,
                    evaluation: e,
                };
                let g = pipes[r].genome(e);
                decode_into(g, &a.plan.spec.eval.readings, key, &mut scratch);
                engine.submit((r, e), &scratch);
            }
        }
        dirty.clear();
        if engine.in_flight() == 0 {
            break;
        }
        engine.others_idle = idle.load(Ordering::Relaxed) > 0;
        engine.step(&mut finished);
        for &((r, e), o) in &finished {
            pipes[r].deliver(e, o);
            if !dirty.contains(&r) {
                dirty.push(r);
            }
        }
        for &r in &dirty {
            let a = &mut runs[r];
            loop {
                let (n, generation_closed) = pipes[r].commit(&mut a.state);
                summary.evaluations += n;
                summary.trials += n * trials_per_evaluation;
                progress.evaluated(n * trials_per_evaluation);
                if !generation_closed {
                    break;
                }
                a.generation_closed(progress, &mut summary)?;
            }
        }
    }
    summary.usage = engine.usage;
    Ok(summary)
}

/// The spec of one run of a study.
pub fn run_spec(
    net: &'static crate::genome::types::NetType,
    seed: u64,
    s: &crate::settings::Settings,
) -> RunSpec {
    RunSpec {
        net,
        seed,
        generations: s.generations,
        batching: s.batching,
        eval: s.eval.clone(),
        ga: s.ga.clone(),
    }
}

/// The validated plan of a study: every run and its folder.
/// `shard`: (k, n), run i going to shard k when i mod n = k - 1; None: every run.
pub fn plans(
    grid: &crate::settings::Grid,
    shard: Option<(usize, usize)>,
    s: &crate::settings::Settings,
    out: &std::path::Path,
) -> Vec<RunPlan> {
    let (nets, seeds) = (&grid.types, &grid.seeds);
    let all: Vec<RunPlan> = nets
        .iter()
        .flat_map(|net| seeds.iter().map(move |&seed| (*net, seed)))
        .map(|(net, seed)| RunPlan {
            label: None,
            spec: run_spec(crate::genome::types::under(net, &s.eval.readings), seed, s),
            dir: out.join(net.id).join(format!("seed{seed}")),
        })
        .collect();
    crate::settings::shard_select(&all, shard)
}
