//! What a command does with a run folder, decided on paper: the folder is read once into a
//! [`Snapshot`] (by `run::RunDir::snapshot`), and [`decide`] turns it, the settings asked
//! for and `--force` into a decision, without touching the filesystem. tests/evolution.rs
//! holds it to a table of every state a folder and its force journal can be in.

use crate::error::{input, Result};
use crate::records::run_settings::{differences, Aside};
use crate::settings::RunSpec;
use std::path::{Path, PathBuf};

/// What a command does with a run folder (decided before anything is written).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Finished with these settings: nothing to do.
    Finished,
    /// Finished with fewer generations: continue from its last checkpoint.
    Extend,
    /// Not finished: resume from the checkpoint, or start.
    StartOrResume,
    /// --force: set the old files aside and start over.
    Replace,
}

/// What an interrupted `--force` (a journal in `.replaced/`) needs before a decision holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Journal {
    /// No journal, or nothing to do with it.
    Keep,
    /// The old command: bring the old run back from `.replaced/` first.
    Restore,
}

/// Which files the decision was made on: the folder's own, or the old run's an
/// interrupted force set aside (as they will be once restored).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Here,
    OldRun,
}

/// One set of a run's files as a decision needs them.
#[derive(Debug)]
pub struct FilesSeen {
    /// final_best.json and generations.csv both exist.
    pub finished: bool,
    /// Why final_best.json is not a result (empty, cut), if it is not.
    pub final_best_broken: Option<String>,
    /// run.json: its settings, typed, or why they cannot be read (read only for a finished
    /// run).
    pub run_json: Option<Result<RunSpec>>,
    /// Why generations.csv is not the complete history of run.json's generation count.
    pub history_broken: Option<String>,
}

/// The force journal in `.replaced/`, as read.
#[derive(Debug)]
pub struct JournalSeen {
    /// The old run's files (from `.replaced/` where moved, else from the folder).
    pub old: FilesSeen,
    /// The old run's run.json, leniently read (None: missing, not JSON or not a record).
    pub old_settings: Option<RunSpec>,
    /// `SET_ASIDE_DONE`: every old file is in `.replaced/`.
    pub done: bool,
    /// `FORCE_TO.json`: the settings the force is to.
    pub intent: Option<RunSpec>,
    /// The settings of the folder's checkpoint (a journal of gaswalk 0.1.0 has no intent).
    pub checkpoint_settings: Option<RunSpec>,
    /// The folder holds a checkpoint (of the forced run, once `done`).
    pub has_checkpoint: bool,
}

/// A run folder read once: what [`decide`] decides on.
#[derive(Debug)]
pub struct Snapshot {
    pub path: PathBuf,
    /// The folder's own files (for a journal: the forced run's).
    pub here: FilesSeen,
    pub journal: Option<JournalSeen>,
}

/// The settings asked for: the command's run.
pub struct Asked<'a> {
    pub spec: &'a RunSpec,
}

/// A decision and the files it was made on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decided {
    pub journal: Journal,
    pub decision: Decision,
    pub view: View,
}

/// The decision for one set of files without a journal (or for the old run's).
fn decide_plain(
    path: &Path,
    files: &FilesSeen,
    asked: &Asked,
    notes: &mut Vec<String>,
) -> Result<Decision> {
    if !files.finished {
        return Ok(Decision::StartOrResume);
    }
    // a final_best.json that is not a result (empty, truncated) does not make the run
    // finished: it resumes from its checkpoint, which rewrites the final files
    if let Some(e) = &files.final_best_broken {
        notes.push(format!(
            "{e}: not a finished result; the run resumes from its checkpoint"
        ));
        return Ok(Decision::StartOrResume);
    }
    let saved = match &files.run_json {
        Some(Ok(j)) => j,
        Some(Err(e)) => return Err(e.clone()),
        None => return input(format!("{}: no run.json", path.display())),
    };
    let diff = differences(saved, asked.spec, Aside::Generations, ("saved", "asked"));
    if !diff.is_empty() {
        return input(format!(
            "{}: this finished run was made with other settings: {}. Use the same settings, another --out folder, or --force to replace it",
            path.display(),
            diff.join("; ")
        ));
    }
    let (had, asked_generations) = (saved.generations, asked.spec.generations);
    // a damaged history (cut, emptied, edited) is not a finished result either: the
    // checkpoint rewrites it
    if had == asked_generations {
        if let Some(why) = &files.history_broken {
            notes.push(format!(
                "{}: {why}; the run resumes from its checkpoint, which rewrites it",
                path.display()
            ));
            return Ok(Decision::StartOrResume);
        }
    }
    match had.cmp(&asked_generations) {
        std::cmp::Ordering::Equal => Ok(Decision::Finished),
        std::cmp::Ordering::Less => Ok(Decision::Extend),
        std::cmp::Ordering::Greater => input(format!(
            "{}: this run is finished with {had} generations; asking for {} would discard results. Ask for --generations {had} (or more, to extend it), or use another --out folder",
            path.display(),
            asked_generations
        )),
    }
}

/// What to do with the folder `s` describes, asked for `asked`, with or without `--force`;
/// `notes` gets the lines the command prints (a restore, a finished force, a damaged result
/// resumed), also when the decision is a refusal.
pub fn decide(
    s: &Snapshot,
    asked: &Asked,
    force: bool,
    notes: &mut Vec<String>,
) -> Result<Decided> {
    let done = |journal, decision, view| Decided {
        journal,
        decision,
        view,
    };
    if force {
        return Ok(done(Journal::Keep, Decision::Replace, View::Here));
    }
    let Some(j) = &s.journal else {
        let d = decide_plain(&s.path, &s.here, asked, notes)?;
        return Ok(done(Journal::Keep, d, View::Here));
    };
    let aside = s.path.join(crate::records::force_journal::FOLDER);
    // the settings the force was to: its intent, else (a journal of gaswalk 0.1.0) the
    // checkpoint it had made
    let legacy = j.intent.is_none();
    let forced = j
        .intent
        .clone()
        .or_else(|| j.done.then(|| j.checkpoint_settings.clone()).flatten());
    // the forced command: exactly its settings, or its settings with another generation
    // count once the forced run has a checkpoint to resume or extend (before that, a
    // third generation count is neither command: refused)
    let has_checkpoint = j.done && j.has_checkpoint;
    let same = |f: &RunSpec, aside| differences(f, asked.spec, aside, ("", "")).is_empty();
    let is_forced = |f: &RunSpec| {
        same(f, Aside::Nothing) || ((legacy || has_checkpoint) && same(f, Aside::Generations))
    };
    let restore = |notes: &mut Vec<String>| -> Result<Decided> {
        let d = decide_plain(&s.path, &j.old, asked, notes)?;
        Ok(done(Journal::Restore, d, View::OldRun))
    };
    if let Some(old) = &j.old_settings {
        if same(old, Aside::Nothing) {
            notes.push(format!(
                "{}: an interrupted --force left the old run in .replaced/; restoring it",
                s.path.display()
            ));
            return restore(notes);
        }
    }
    match &forced {
        Some(f) if is_forced(f) => {
            if j.done {
                // the forced run's own files: resume it, or it is finished
                let d = decide_plain(&s.path, &s.here, asked, notes)?;
                Ok(done(Journal::Keep, d, View::Here))
            } else {
                // killed before every old file was set aside: finish the set-aside
                notes.push(format!(
                    "{}: finishing an interrupted --force (the old run stays in .replaced/ until the study finishes)",
                    s.path.display()
                ));
                Ok(done(Journal::Keep, Decision::Replace, View::Here))
            }
        }
        // a journal of 0.1.0 killed while setting aside: nothing of the forced run exists
        None if !j.done => restore(notes),
        _ => {
            let words = |other: &Option<RunSpec>, what: &str| match other {
                Some(o) => format!(
                    "{what} differs from what was asked in: {}",
                    differences(o, asked.spec, Aside::Nothing, (what, "asked")).join("; ")
                ),
                None => format!("{what}: unknown"),
            };
            input(format!(
                "{}: a --force of this run was interrupted; the old run is kept in {}/ ({}), the forced run is in the folder ({}). Rerun the old command to restore the old run, the forced command without --force to finish the force, or add --force to start over",
                s.path.display(),
                aside.display(),
                words(&j.old_settings, "the old run"),
                words(&forced, "the forced run"),
            ))
        }
    }
}
