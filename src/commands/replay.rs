//! `replay`: one genome's trial again, its trajectory, summary, Figures 1 and 2 and an
//! animation, into a folder of its own.

use crate::commands::genome_tools::{open_for_evaluation, GenomeGiven};
use crate::error::{Error, Result};
use crate::files;
use crate::records::genome_file::{Evaluation, GenomeFile};
use crate::records::summary::{ReplaySummary, TrialsSummary};
use crate::replay::FileReplay;
use crate::report::output::Output;
use crate::report::{figures, plots};
use crate::settings::EvalSettings;
use crate::simulate;
use crate::trace::{trace_of, Trace};
use std::path::{Path, PathBuf};

/// The options of `replay`, as given.
#[derive(Clone, Debug, Default)]
pub struct ReplayInput {
    pub genome: GenomeGiven,
    pub seconds: Option<f64>,
    pub out: Option<PathBuf>,
    /// Times (s) of the Figure 2 frames.
    pub frame_times: Option<Vec<f64>>,
    pub figures: bool,
    /// The trial shown, of a varied record.
    pub trial: Option<String>,
    /// Write trace.csv (and with figures figure3_network.png/.svg).
    pub trace: bool,
}

/// The files a replay writes only when asked (figures unless --no-figures, the trace with
/// --trace): an earlier replay's that this one does not write are removed, so that nothing
/// beside the new trajectory belongs to another replay.
pub const OPTIONAL_FILES: [&str; 8] = [
    "figure1_joint_angles.png",
    "figure1_joint_angles.svg",
    "figure2_stick_frames.png",
    "figure2_stick_frames.svg",
    "animation.svg",
    "trace.csv",
    "figure3_network.png",
    "figure3_network.svg",
];

/// A replay simulated and checked, nothing written yet.
pub struct ReplayPlan {
    file: GenomeFile,
    ev: Evaluation,
    played: FileReplay,
    out: PathBuf,
    hash: String,
    frames: Option<Vec<usize>>,
    figures: bool,
    trace: Option<Trace>,
}

/// What a replay wrote and found, for the caller to print.
pub struct ReplayDone {
    /// The record's fitness beside this replay's, when they differ in settings or bits.
    pub compared: Option<String>,
    /// Each trial's fitness, for a varied record.
    pub trials_line: Option<String>,
    pub title: String,
    pub out: PathBuf,
    pub files: &'static str,
}

impl ReplayDone {
    /// What a replay prints: the record's fitness beside this one's, each trial's, the
    /// title, the files written.
    pub fn lines(&self) -> Vec<String> {
        let mut lines: Vec<String> = self
            .compared
            .iter()
            .chain(&self.trials_line)
            .cloned()
            .collect();
        lines.push(self.title.clone());
        lines.push(format!("wrote {}/{}", self.out.display(), self.files));
        lines
    }
}

/// `--out` of a replay: a folder (or nothing yet) that holds no other genome's replay (its
/// figures would sit beside this one's trajectory).
fn check_replay_folder(out: &Path, hash: &str) -> Result<()> {
    if out.is_file() {
        return Err(Error::Input(format!(
            "--out {}: is a file; give a folder for the replay's files",
            out.display()
        )));
    }
    if let Some(other) = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .and_then(|t| crate::records::summary::genome_hash_of(&t))
        .filter(|h| h != hash)
    {
        return Err(Error::Input(format!(
            "--out {}: holds the replay of another genome (hash {other}); give another --out folder",
            out.display()
        )));
    }
    Ok(())
}

/// Write a replay's files; the optional files of an earlier replay that this one did not
/// make are removed first.
fn write_replay(out: &Path, made: &Output) -> Result<()> {
    for f in OPTIONAL_FILES.iter().filter(|f| !made.has(Path::new(f))) {
        let p = out.join(f);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
            std::fs::remove_file(&p)
                .map_err(|e| Error::Input(format!("{}: cannot remove ({e})", p.display())))?;
        }
    }
    made.write_into(out)
}

/// `--frames`: the network steps of the times asked for, each within what is drawn (the
/// trial up to its end, or all that was simulated with --seconds past a fall).
fn frame_steps(times: &[f64], played: &FileReplay, eval: &EvalSettings) -> Result<Vec<usize>> {
    let (rep, past_end, samples) = (&played.replay, played.past_end, played.samples());
    let last = samples.last().map_or(0.0, |s| s.t);
    if let Some(t) = times.iter().find(|t| !(**t >= 0.0 && **t <= last + 1e-9)) {
        let why = match rep.ended_at {
            Some(_) if !past_end => format!(
                "the trial fell at {:.2} s; pass --seconds to simulate on past the fall",
                rep.duration(eval)
            ),
            _ => "the replay's length".into(),
        };
        return Err(Error::Input(format!(
            "--frames: time {t} s is outside the replay (0 to {last:.3} s: {why})"
        )));
    }
    if times.is_empty() || times.len() > 24 {
        return Err(Error::Input("--frames: give 1 to 24 times".into()));
    }
    Ok(times
        .iter()
        .map(|t| (t / eval.model.network_dt).round() as usize)
        .collect())
}

impl ReplayPlan {
    /// Open the genome, simulate it and check every argument (the frames once the trial's
    /// end is known); nothing is written.
    pub fn new(input: ReplayInput) -> Result<ReplayPlan> {
        let (file, ev) = open_for_evaluation(&input.genome)?;
        let out = input
            .out
            .unwrap_or_else(|| PathBuf::from(format!("replay-{}", file.output_stem())));
        let hash = format!("{:016x}", ev.genome.hash());
        check_replay_folder(&out, &hash)?;
        let played = FileReplay::run(
            &ev,
            &file.source,
            input.seconds,
            "--seconds",
            input.trial.as_deref(),
        )?;
        let frames = input
            .frame_times
            .as_deref()
            .map(|times| frame_steps(times, &played, &ev.eval))
            .transpose()?;
        let trace = input.trace.then(|| trace_of(&ev, &played)).transpose()?;
        Ok(ReplayPlan {
            file,
            ev,
            played,
            out,
            hash,
            frames,
            figures: input.figures,
            trace,
        })
    }

    /// The plot title: the type, the fitness, how the trial ended (and for a varied record
    /// the trial shown and the evaluation's worst).
    fn title(&self) -> String {
        let (g, eval, played) = (&self.ev.genome, &self.ev.eval, &self.played);
        let (rep, past_end, samples) = (&played.replay, played.past_end, played.samples());
        let ending = match rep.ended_at {
            Some(_) if past_end => format!(
                ", fell at {:.2} s; simulated on to {:.2} s (after the trial: marked)",
                rep.duration(eval),
                samples.last().map_or(0.0, |s| s.t)
            ),
            Some(_) => format!(", fell at {:.2} s", rep.duration(eval)),
            None => ", upright at the end".into(),
        };
        match played.trials.each.len() {
            1 => format!(
                "{} ({}): fitness {:.3} m{ending}",
                g.net.id, g.net.name, rep.fitness
            ),
            n => format!(
                "{} ({}), trial {}: {:.3} m{ending} (evaluation: the worst of {n} trials, {:.3} m)",
                g.net.id,
                g.net.name,
                played.trials.each[played.shown].0,
                rep.fitness,
                played.fitness()
            ),
        }
    }

    /// Write the replay's files into its folder, under the folder's lock.
    pub fn run(self) -> Result<ReplayDone> {
        let (g, eval, played, out) = (&self.ev.genome, &self.ev.eval, &self.played, &self.out);
        let (rep, samples) = (&played.replay, played.samples());
        // one replay writes a folder at a time (two into one --out would mix their files); the
        // folder is checked again under the lock
        let _lock = files::FolderLock::take(out, false, "replay")?;
        check_replay_folder(out, &self.hash)?;
        let mut made = Output::new();
        made.add(
            "trajectory.csv",
            simulate::to_csv(&[samples.to_vec()]).into_bytes(),
        );
        let title = self.title();
        // the trial's result in full precision, for scripts (the title rounds it)
        let summary = ReplaySummary {
            format: crate::records::FORMAT,
            genome_file: self.file.source.clone(),
            genome_hash: self.hash.clone(),
            net_type: g.net.id.into(),
            weights_key: self.ev.key.to_string(),
            settings_from: self.ev.settings_from.describe(),
            fitness: played.fitness(),
            recorded_fitness: self.file.record.as_ref().map(|r| r.champion.fitness),
            trials: TrialsSummary::of(&played.trials.each, played.trials.worst, played.shown),
            ending: rep.ending(),
            duration_s: rep.duration(eval),
            network_steps: rep.ended_at.unwrap_or(eval.steps),
            substeps: rep.substeps,
            made_by: crate::records::MadeBy::this_build(),
        };
        made.add("summary.json", summary.to_text().into_bytes());
        let done = |files| ReplayDone {
            compared: played.compared.clone(),
            trials_line: played.trials_line(),
            title: title.clone(),
            out: out.clone(),
            files,
        };
        if let Some(trace) = &self.trace {
            made.add("trace.csv", trace.to_csv().into_bytes());
        }
        if !self.figures {
            write_replay(out, &made)?;
            return Ok(done(if self.trace.is_some() {
                "trajectory.csv, summary.json, trace.csv"
            } else {
                "trajectory.csv, summary.json"
            }));
        }
        let frames = self
            .frames
            .clone()
            .unwrap_or_else(|| figures::frame_indices(samples.len(), 8));
        plots::joint_angles(
            &mut made,
            Path::new("figure1_joint_angles"),
            samples,
            &format!("Joint angles, {title}"),
            figures::figure_window(&frames, eval.model.network_dt),
        )?;
        plots::stick_frames(
            &mut made,
            Path::new("figure2_stick_frames"),
            samples,
            &frames,
            &eval.model,
            &format!("Stick figures, {title}"),
        )?;
        made.add(
            "animation.svg",
            plots::animation_svg(samples, &eval.model, 2, &title).into_bytes(),
        );
        if let Some(trace) = &self.trace {
            plots::network_trace(
                &mut made,
                Path::new("figure3_network"),
                trace,
                &format!("What the network did, {title}"),
            )?;
            write_replay(out, &made)?;
            return Ok(done("trajectory.csv, summary.json, trace.csv, figure1_joint_angles.png/.svg, figure2_stick_frames.png/.svg, animation.svg, figure3_network.png/.svg"));
        }
        write_replay(out, &made)?;
        Ok(done("trajectory.csv, summary.json, figure1_joint_angles.png/.svg, figure2_stick_frames.png/.svg, animation.svg"))
    }
}
