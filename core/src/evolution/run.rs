//! One run's folder as a transaction: its result files and checkpoint, locks, the decision
//! (start, resume, extend, finished, replace) and `--force`'s journal. The state it holds is
//! [`super::state`].

use crate::error::io_err;
use crate::error::{input, Error, Result};
use crate::files::{read_to_string, write_atomic, FolderLock};
use crate::records::champion::read_champion;
use crate::records::champion::Which;
use crate::records::checkpoint::Checkpoint;
use crate::records::pretty;
use crate::records::run_record::spec_of;
use crate::records::run_settings::{differences, Aside};
use crate::settings::RunSpec;
use serde_json::Value as Json;
use std::path::{Path, PathBuf};

use super::decision::{self, Asked, Decision, FilesSeen, Journal, JournalSeen, Snapshot, View};
use super::state::RunState;

/// The result files of a run (the rest of its folder is bookkeeping).
pub const RESULT_FILES: [&str; 4] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
];
use crate::records::force_journal::{FOLDER as REPLACED, FORCE_INTENT, SET_ASIDE_DONE};
/// Files a force moves aside (and a restore brings back), the checkpoint last.
const SET_ASIDE_FILES: [&str; 6] = [
    "run.json",
    "generations.csv",
    "peak.json",
    "final_best.json",
    crate::records::timing::FILE,
    "checkpoint.json",
];

/// A run's folder and its files.
#[derive(Clone, Debug)]
pub struct RunDir {
    pub path: PathBuf,
    /// Read the files of the old run an interrupted force set aside (in `.replaced/`), as the
    /// folder will hold them once restored: `complete` when every old file is there
    /// (`SET_ASIDE_DONE`), else each file from `.replaced/` if moved, from the folder if not.
    old_run: Option<(PathBuf, bool)>,
}

/// A run folder's decision and where its state is read from.
#[derive(Clone, Debug)]
pub struct Verdict {
    pub journal: Journal,
    pub decision: Decision,
    /// The folder as the decision sees it (the old run's files for a restore).
    pub view: RunDir,
}

/// Remove a file that may not exist.
fn remove_if_there(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io_err(path, e)),
        _ => Ok(()),
    }
}

impl RunDir {
    pub fn new(path: impl Into<PathBuf>) -> RunDir {
        RunDir {
            path: path.into(),
            old_run: None,
        }
    }
    fn file(&self, name: &str) -> PathBuf {
        match &self.old_run {
            Some((aside, complete)) if *complete || aside.join(name).exists() => aside.join(name),
            _ => self.path.join(name),
        }
    }
    /// The folder as it will be once the old run is restored from `.replaced/`.
    fn old_run_view(&self) -> RunDir {
        let aside = self.path.join(REPLACED);
        let complete = aside.join(SET_ASIDE_DONE).exists();
        RunDir {
            path: self.path.clone(),
            old_run: Some((aside, complete)),
        }
    }
    pub(crate) fn checkpoint_path(&self) -> PathBuf {
        self.file("checkpoint.json")
    }
    /// A run is finished when its final results are written.
    pub(crate) fn is_finished(&self) -> bool {
        self.file("final_best.json").exists() && self.file("generations.csv").exists()
    }

    /// Take this run folder's lock (a second process writing it is refused, exit 2).
    pub fn lock(&self) -> Result<FolderLock> {
        FolderLock::take(&self.path, false, "a second run on this folder")
    }

    /// Remove temporary files left by a command killed in the middle of a write (call with
    /// the lock held: they are nobody else's).
    pub fn remove_temporaries(&self) {
        crate::files::remove_temporaries(&self.path);
    }

    /// What to do with this folder (its files and any force journal, read once into a
    /// [`Snapshot`] and decided by [`decision::decide`]), printing what the decision says.
    pub fn decide(&self, spec: &RunSpec, force: bool) -> Result<Verdict> {
        self.check_obstacles()?;
        self.check_journal()?;
        let asked = Asked { spec };
        let mut notes = Vec::new();
        let decided = decision::decide(&self.snapshot(), &asked, force, &mut notes);
        for n in &notes {
            crate::say!("{n}");
        }
        let d = decided?;
        Ok(Verdict {
            journal: d.journal,
            decision: d.decision,
            view: match d.view {
                View::Here => self.clone(),
                View::OldRun => self.old_run_view(),
            },
        })
    }

    /// Whether a `--force` to `spec`'s settings was interrupted here: its journal in
    /// `.replaced/` names exactly these settings, or was cut before it named any.
    pub(crate) fn holds_interrupted_force_to(&self, spec: &RunSpec) -> bool {
        let aside = self.path.join(REPLACED);
        if !aside.is_dir() {
            return false;
        }
        match std::fs::read_to_string(aside.join(FORCE_INTENT)) {
            Ok(text) => crate::records::force_journal::read_intent(&text)
                .and_then(|intent| spec_of(&intent, "FORCE_TO.json").ok())
                .is_some_and(|intent| {
                    differences(&intent, spec, Aside::Nothing, ("", "")).is_empty()
                }),
            Err(_) => !aside.join(SET_ASIDE_DONE).exists(),
        }
    }

    /// The folder read once, as [`decision::decide`] needs it.
    pub fn snapshot(&self) -> Snapshot {
        let aside = self.path.join(REPLACED);
        let read = |p: &Path| -> Option<Json> {
            serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
        };
        // settings read leniently: None when missing, not JSON or not a settings record
        let settings_in = |j: Option<Json>, p: &Path| spec_of(&j?, &p.display().to_string()).ok();
        let journal = aside.is_dir().then(|| {
            let old_view = self.old_run_view();
            JournalSeen {
                old: old_view.files_seen(),
                old_settings: settings_in(
                    read(&old_view.file("run.json")),
                    &old_view.file("run.json"),
                ),
                done: aside.join(SET_ASIDE_DONE).exists(),
                intent: settings_in(read(&aside.join(FORCE_INTENT)), &aside.join(FORCE_INTENT)),
                checkpoint_settings: settings_in(
                    read(&self.path.join("checkpoint.json"))
                        .and_then(|cp| cp.get("settings").cloned()),
                    &self.path.join("checkpoint.json"),
                ),
                has_checkpoint: self.path.join("checkpoint.json").is_file(),
            }
        });
        Snapshot {
            path: self.path.clone(),
            here: self.files_seen(),
            journal,
        }
    }

    /// This view's files as a decision needs them (run.json and the history read only for
    /// a finished run whose final_best.json is a result).
    fn files_seen(&self) -> FilesSeen {
        let finished = self.is_finished();
        let final_best_broken = finished
            .then(|| read_champion(&self.file("final_best.json")).err())
            .flatten()
            .map(|e| e.to_string());
        let run_json = (finished && final_best_broken.is_none()).then(|| {
            let path = self.file("run.json");
            let json = serde_json::from_str::<Json>(&read_to_string(&path)?).map_err(|e| {
                Error::Input(format!(
                    "{}: not valid JSON ({e}); a finished run needs its settings: use --force to run it again",
                    path.display()
                ))
            })?;
            spec_of(&json, &path.display().to_string()).map_err(|e| {
                Error::Input(format!(
                    "{e}; a finished run needs its settings: use --force to run it again"
                ))
            })
        });
        let history_broken = match &run_json {
            Some(Ok(saved)) => self
                .check_history(saved.generations, saved.ga.population() as u64)
                .err(),
            _ => None,
        };
        FilesSeen {
            finished,
            final_best_broken,
            run_json,
            history_broken,
        }
    }

    /// Entries that would make a write or rename of this run fail or go elsewhere: a
    /// `.replaced` that is not a folder (a file, a symlink), a result, checkpoint or mark that
    /// is not a regular file. Checked in [`RunDir::decide`], before a study's first write.
    fn check_obstacles(&self) -> Result<()> {
        let aside = self.path.join(REPLACED);
        crate::files::check_own_folder(&aside)?;
        for name in SET_ASIDE_FILES
            .iter()
            .chain(&[crate::records::machine::FILE])
        {
            crate::files::check_own_file(&self.file(name))?;
            crate::files::check_own_file(&aside.join(name))?;
        }
        crate::files::check_own_file(&aside.join(SET_ASIDE_DONE))
    }

    /// A `.replaced/` is acted on only as the journal a force of gaswalk wrote: it holds the
    /// intent (written before anything is moved) or the set-aside mark, or nothing but a
    /// killed write of the intent. Anything else (a folder a person made, a backup) would be
    /// restored over the run or deleted with the journal: refused, naming it, nothing changed.
    fn check_journal(&self) -> Result<()> {
        let aside = self.path.join(REPLACED);
        let intent = aside.join(FORCE_INTENT);
        if aside.is_dir() && intent.exists() {
            // written whole (atomically) by a force: a file that is not the settings of a
            // run is another build's (a newer record format) or edited, never this build's
            // journal of 0.1.0 (which has none)
            let text = read_to_string(&intent)?;
            let ctx = intent.display().to_string();
            let read = crate::records::force_journal::read_intent(&text)
                .ok_or_else(|| Error::Input(format!("{ctx}: not JSON")))
                .and_then(|j| spec_of(&j, &ctx));
            if let Err(e) = read {
                return input(format!(
                    "{e}: the settings of an interrupted --force that this build cannot read, so the run folder is neither restored nor replaced. Finish or undo that force with the gaswalk that made it, or move {} out of the run folder",
                    aside.display()
                ));
            }
        }
        if !aside.is_dir() || intent.exists() || aside.join(SET_ASIDE_DONE).exists() {
            return Ok(());
        }
        let intent_temp = format!(".{FORCE_INTENT}.tmp");
        let foreign: Vec<String> = std::fs::read_dir(&aside)
            .map_err(|e| io_err(&aside, e))?
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with(&intent_temp))
            .collect();
        if foreign.is_empty() {
            return Ok(());
        }
        input(format!(
            "{}: not a journal of gaswalk's --force (no {FORCE_INTENT} or {SET_ASIDE_DONE} in it; it holds {}), so it is neither restored nor deleted. Move it out of the run folder, then rerun",
            aside.display(),
            foreign.join(", ")
        ))
    }

    /// Remove the journal: the files a force wrote or set aside (and killed writes of
    /// them), then the folder if nothing else is in it. Anything a person put there stays,
    /// and is named.
    fn remove_journal(&self) -> Result<()> {
        let aside = self.path.join(REPLACED);
        let own = SET_ASIDE_FILES.iter().chain(&[
            crate::records::machine::FILE,
            SET_ASIDE_DONE,
            FORCE_INTENT,
        ]);
        for name in own {
            remove_if_there(&aside.join(name))?;
            let temp = format!(".{name}.tmp");
            for e in std::fs::read_dir(&aside)
                .map_err(|e| io_err(&aside, e))?
                .flatten()
            {
                if e.file_name().to_string_lossy().starts_with(&temp) {
                    remove_if_there(&e.path())?;
                }
            }
        }
        if std::fs::remove_dir(&aside).is_err() && aside.is_dir() {
            crate::say!(
                "warning: {} kept: it holds files gaswalk did not write",
                aside.display()
            );
        }
        Ok(())
    }

    /// --force: move the old results and checkpoint into `.replaced/` (removed when the new
    /// run finishes), so a forced run killed midway is never taken for a finished one, and
    /// the old run can be restored until then. A force after an interrupted one keeps the
    /// finished run already set aside and drops the interrupted force's partial files.
    pub(crate) fn set_aside(&self) -> Result<()> {
        let aside = self.path.join(REPLACED);
        if aside.join(SET_ASIDE_DONE).exists() {
            for name in SET_ASIDE_FILES {
                remove_if_there(&self.file(name))?;
            }
            return Ok(());
        }
        for name in SET_ASIDE_FILES {
            let from = self.path.join(name);
            if from.exists() {
                std::fs::create_dir_all(&aside).map_err(|e| io_err(&aside, e))?;
                crate::files::rename(&from, &aside.join(name)).map_err(|e| io_err(&from, e))?;
            }
        }
        write_atomic(
            &aside.join(SET_ASIDE_DONE),
            crate::records::force_journal::SET_ASIDE_DONE_TEXT,
        )
    }

    /// The first step of a force, before any run of the command is set aside: record in
    /// `.replaced/` the settings the force is to.
    pub(crate) fn write_force_intent(&self, spec: &RunSpec) -> Result<()> {
        let aside = self.path.join(REPLACED);
        crate::files::create_dir(&aside)?;
        write_atomic(
            &aside.join(FORCE_INTENT),
            crate::records::force_journal::intent_text(spec).as_bytes(),
        )
    }

    /// Bring the set-aside run back: the partial files of the interrupted force go, the old
    /// files return (the checkpoint last), `.replaced/` goes.
    pub(crate) fn restore_set_aside(&self) -> Result<()> {
        let aside = self.path.join(REPLACED);
        // after the set-aside finished, every such file here is the interrupted force's;
        // before, the ones here are the old run's own, not yet moved
        let partial_here = aside.join(SET_ASIDE_DONE).exists();
        for name in SET_ASIDE_FILES {
            if partial_here || aside.join(name).exists() {
                remove_if_there(&self.path.join(name))?;
            }
        }
        for name in SET_ASIDE_FILES {
            let from = aside.join(name);
            if from.exists() {
                crate::files::rename(&from, &self.path.join(name)).map_err(|e| io_err(&from, e))?;
            }
        }
        // what is left is the journal's own: the mark, or a killed write of it
        self.remove_journal()
    }

    /// Why a finished run's generations.csv is not its complete history, if it is not.
    fn check_history(&self, generations: u64, population: u64) -> std::result::Result<(), String> {
        let path = self.file("generations.csv");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("generations.csv: {e}"))?;
        let history = crate::records::generations::parse_csv(&text, "generations.csv")
            .map_err(|e| e.to_string())?;
        let peak = read_champion(&self.file("peak.json")).map_err(|e| e.to_string())?;
        crate::records::generations::check_complete(&history, generations, population, peak.fitness)
    }

    /// Extension: the run is no longer finished until its new last generation.
    pub(crate) fn reopen(&self) -> Result<()> {
        let f = self.file("final_best.json");
        std::fs::remove_file(&f).map_err(|e| io_err(&f, e))
    }

    /// After every run of a command finished: what --force set aside is no longer needed
    /// (kept until then, so that the old command can restore the whole study).
    pub(crate) fn clear_replaced(&self) {
        if self.path.join(REPLACED).is_dir() {
            let _ = self.remove_journal();
        }
    }

    /// Resume from the checkpoint if there is one (refusing other settings; a checkpoint of
    /// fewer generations than asked is extended), else start.
    pub(crate) fn load_or_start(&self, spec: RunSpec, force: bool) -> Result<RunState> {
        let cp = self.checkpoint_path();
        if force || !cp.exists() {
            return Ok(RunState::new(spec));
        }
        let ctx = cp.display().to_string();
        let checkpoint = Checkpoint::parse(&read_to_string(&cp)?, &ctx)?;
        let saved = spec_of(&checkpoint.settings, &format!("{ctx}: its settings"))?;
        let diff = differences(&saved, &spec, Aside::Generations, ("saved", "asked"));
        if !diff.is_empty() {
            return input(format!(
                "{}: the checkpoint was made with other settings: {}. Use the same settings, another --out folder, or --force to start over",
                self.path.display(),
                diff.join("; ")
            ));
        }
        let state = RunState::from_checkpoint(spec, checkpoint, &ctx)?;
        if state.evaluations > state.total_evaluations() {
            return input(format!(
                "{}: the checkpoint is past generation {} already; ask for at least --generations {}",
                self.path.display(),
                state.spec.generations,
                state.generations_done() - 1
            ));
        }
        Ok(state)
    }

    /// run.json: the settings of the run the folder now holds.
    pub(crate) fn write_run_json(&self, state: &RunState) -> Result<()> {
        write_atomic(
            &self.file("run.json"),
            pretty(&state.spec.to_json()).as_bytes(),
        )
    }

    /// Write run.json and machine.json at the start (or restart) of a run.
    pub(crate) fn write_start(&self, state: &RunState, threads: usize) -> Result<()> {
        self.write_run_json(state)?;
        write_atomic(
            &self.file(crate::records::machine::FILE),
            pretty(&crate::records::machine::machine_json(
                threads,
                state.spec.eval.lane_width,
            ))
            .as_bytes(),
        )
    }

    /// The results so far and the checkpoint, each atomically (when: [`checkpoint_due`]). The
    /// checkpoint follows the history and the peak, so a run killed in between redoes at most
    /// the generations since it, with the same results; the files on disk never list a
    /// generation the checkpoint does not hold. final_best.json, the mark of a finished run,
    /// comes last.
    pub(crate) fn write_generation(&self, state: &RunState, timing: &[(u64, f64)]) -> Result<()> {
        let csv = crate::records::generations::to_csv(&state.history);
        write_atomic(&self.file("generations.csv"), csv.as_bytes())?;
        write_atomic(
            &self.file(crate::records::timing::FILE),
            crate::records::timing::to_csv(timing).as_bytes(),
        )?;
        if let Some(p) = &state.peak {
            let record = p.to_record(Which::Peak, &state.spec.settings_json());
            write_atomic(&self.file("peak.json"), pretty(&record).as_bytes())?;
        }
        // The checkpoint (the whole population, ~370 kB of JSON): writing it every generation
        // cost about a tenth of a study's time. It goes before final_best.json, which makes
        // the run finished: a run killed between the two is not finished and resumes from
        // the current checkpoint, never counted finished beside a stale one.
        write_atomic(
            &self.checkpoint_path(),
            state.checkpoint().to_text().as_bytes(),
        )?;
        if state.finished() {
            write_atomic(
                &self.file("final_best.json"),
                pretty(
                    &state
                        .final_best()
                        .to_record(Which::FinalBest, &state.spec.settings_json()),
                )
                .as_bytes(),
            )?;
        }
        Ok(())
    }

    /// timing.csv lines of generations up to `done` (kept on resume).
    pub(crate) fn read_timing(&self, done: u64) -> Vec<(u64, f64)> {
        let Ok(text) = std::fs::read_to_string(self.file(crate::records::timing::FILE)) else {
            return Vec::new();
        };
        crate::records::timing::parse(&text, done)
    }
}
