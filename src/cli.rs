//! The command line: clap parses raw arguments, each command validates them into one
//! immutable plan, then runs it. Every user error is an `Error::Input` (exit code 2).

use crate::error::{io_err, Error, Result};
use crate::files;
use crate::ga::Batching;
use crate::genome::{types, Genome, NetType};
use crate::phenotype::{decode, WeightsKey};
use crate::readings::Readings;
use crate::records::genome_file::{open_genome, Evaluation, GenomeFile, Given};
use crate::records::summary::ReplaySummary;

use crate::settings::{self, Settings};
use crate::simulate;
use crate::study::{self, RunPlan, Verbosity};
use clap::{Parser, Subcommand};
use gaswalk_kernels::Widest;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(
    name = "gaswalk",
    version = crate::records::version_line(),
    about = "Evolve neural controllers for a planar biped (McHale & Husbands reproduction)",
    after_help = "Examples:\n  gaswalk reproduce                         # the whole study and its report (the main job)\n  gaswalk evolve --type 6R --seed 0         # one run\n  gaswalk report results                    # the report of a results folder\n  gaswalk help <COMMAND>                    # a command's options and examples"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The whole study then the report, into results/ (the main job).
    #[command(
        after_help = "Examples:\n  gaswalk reproduce\n  gaswalk reproduce --seeds 0-1 --generations 3 --out quick   # a quick check of the pipeline"
    )]
    Reproduce(StudyArgs),
    /// Simulate the biped alone under a schedule of rest angles; write its trajectory as CSV.
    #[command(
        after_help = "Example: gaswalk simulate docs/examples/flight.toml --out flight.csv\n\nThe scenario format (every key optional): duration_s, lanes, ground, gravity, [model] (any model constant), [initial] q and qdot (7 numbers each: x, z, pitch, hip_l, hip_r, knee_l, knee_r), [[schedule]] t and rest (4 rest angles in rad: hip_l, hip_r, knee_l, knee_r). docs/examples/flight.toml is a commented example; docs/model.md gives the ranges."
    )]
    Simulate {
        /// Scenario TOML file (format below; docs/examples/flight.toml is an example).
        scenario: PathBuf,
        /// Output CSV file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A row for every physics substep instead of every network step.
        #[arg(long)]
        every_substep: bool,
    },
    /// Print Table 1 as gaswalk implements it (genes per node, ours and the paper's).
    #[command(after_help = "Example: gaswalk types")]
    Types,
    /// Write a random genome of a type as JSON to standard output.
    #[command(after_help = "Example: gaswalk random-genome --type 6R --seed 3 > g.json")]
    RandomGenome {
        /// Network type id (1R ... 14I; `gaswalk types` lists them).
        #[arg(long = "type")]
        net_type: String,
        /// Seed of the genome's random stream.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
        seed: u64,
    },
    /// Print a genome file's decoded network: connections, time constants, emitters, rules.
    #[command(after_help = "Example: gaswalk inspect docs/results/runs/6R/seed0/peak.json")]
    Inspect {
        /// A genome file: a peak.json / final_best.json, or a bare genome (random-genome).
        genome: PathBuf,
        /// Settings file (its readings decide the connections); default: the record's own
        /// settings (or its run.json), else the defaults for a bare genome.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Key SEED:EVALUATION of the 3R/4R initial weights (default: the recorded key, else 0:0).
        #[arg(long)]
        weights_key: Option<String>,
    },
    /// One evolutionary run of one network type and seed.
    #[command(
        after_help = "Example: gaswalk evolve --type 6R --seed 0 --generations 50 --out runs/6R/seed0   # runs/<type>/seed<k>: the layout `gaswalk report runs` reads"
    )]
    Evolve {
        /// Network type id (1R ... 14I; `gaswalk types` lists them).
        #[arg(long = "type")]
        net_type: String,
        /// Seed of the run (every random stream is keyed by type and seed).
        #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
        seed: u64,
        #[command(flatten)]
        common: CommonArgs,
        /// Output folder (default runs/<type>/seed<seed>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Many runs (types x seeds) advancing together; resumable and shardable.
    #[command(
        after_help = "Examples:\n  gaswalk study --out results\n  gaswalk study --types 6R,10I --seeds 0-4 --generations 100 --out gasnets\n  gaswalk study --shard 3/14 --out shared-results"
    )]
    Study(StudyArgs),
    /// Tables 1-3 beside the paper's, curves, tests, gaits, figures, principal results.
    #[command(
        after_help = "Examples:\n  gaswalk report results\n  gaswalk report cal          # a sweep folder: every variant and sweep.md"
    )]
    Report {
        /// Results folder written by `study` / `reproduce`.
        results: PathBuf,
        /// Output folder (default <results>/report).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Tables and statistics only, no figures.
        #[arg(long)]
        no_figures: bool,
        /// Another results folder (e.g. a `--batching generation` study) to compare with.
        #[arg(long)]
        compare: Option<PathBuf>,
        /// Pool runs made with different settings (refused otherwise); the report then lists
        /// each type's settings.
        #[arg(long)]
        allow_mixed: bool,
    },
    /// Re-simulate a genome: trajectory CSV, Figure 1, Figure 2 and an animated SVG.
    #[command(
        after_help = "Example: gaswalk replay docs/results/runs/6R/seed0/peak.json --frames 1,1.5,2 --out replay-6R"
    )]
    Replay {
        /// A genome file: a peak.json / final_best.json (which carries its settings and
        /// weights key; an older one reads the run.json beside it), or a bare genome.
        genome: PathBuf,
        /// Seconds to simulate (default: until the trial ends, by a fall or after 20 s). Past a
        /// fall the biped is simulated on and every output marks where the trial ended.
        #[arg(long, allow_negative_numbers = true)]
        seconds: Option<f64>,
        /// Output folder (default: replay-<type>-seed<seed>-<record> for a record,
        /// replay-<file stem> for a bare genome).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Settings file; default: the record's own settings (or the run.json beside an older
        /// record), else the defaults for a bare genome. The recorded fitness is printed beside.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Times (s) of the Figure 2 frames, e.g. 0.5,1,1.5 (default: 8 frames spread over the
        /// replay, to the trial's end or fall).
        #[arg(long, value_delimiter = ',')]
        frames: Option<Vec<f64>>,
        /// Key SEED:EVALUATION of the fresh initial PNN weights (3R, 4R). Default: the key
        /// recorded in a peak.json / final_best.json, else 0:0 for a bare genome.
        #[arg(long)]
        weights_key: Option<String>,
        /// Write only trajectory.csv and summary.json (no figures, no animation).
        #[arg(long)]
        no_figures: bool,
        /// The trial shown, for a record made with `evaluation = "varied"` (every trial is
        /// replayed and its fitness printed): "nominal" (the default), "friction x0.9375",
        /// "friction x1.0625", "ground x1.4" or "ground /1.4".
        #[arg(long)]
        trial: Option<String>,
    },
    /// One study per variant of a sweep file (e.g. docs/calibration/sweep.toml), into
    /// <out>/<variant>/; resumable and shardable like `study`. Then `gaswalk report <out>`.
    #[command(
        after_help = "Example: gaswalk sweep docs/calibration/sweep.toml --out cal && gaswalk report cal"
    )]
    Sweep {
        /// Sweep TOML file: types, seeds, [base] settings and [[variant]] tables.
        sweep: PathBuf,
        /// Sweep folder: one study folder per variant.
        #[arg(long)]
        out: PathBuf,
        /// Take shard K of N of the runs, across variants (default: from SLURM_ARRAY_TASK_*).
        #[arg(long)]
        shard: Option<String>,
        /// SIMD lane width 1, 8 or 16 for every variant (results do not depend on it).
        #[arg(long, allow_negative_numbers = true)]
        lane_width: Option<usize>,
        /// Start over even where runs are finished or have a checkpoint.
        #[arg(long)]
        force: bool,
    },
    /// Draw a genome's network as SVG + PNG: a GasNet on its plane (connections, emission
    /// radii, sensors, motors), the fully connected types as a matrix of what evolved per
    /// connection; beside either a table of every node's other genes.
    #[command(
        after_help = "Example: gaswalk draw docs/results/runs/6R/seed0/peak.json --out net-6R"
    )]
    Draw {
        /// A genome file (peak.json, final_best.json, or a bare genome).
        genome: PathBuf,
        /// Output path without extension; the name is kept as given, dots and all (default:
        /// <type>-seed<seed>-<record>-network for a record, <file stem>-network otherwise).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Settings file (its readings decide the connections); default: the record's own.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Key SEED:EVALUATION of the 3R/4R initial weights shown (default: the recorded key, else 0:0).
        #[arg(long)]
        weights_key: Option<String>,
    },
    /// Keep a folder of runs as a verified archive (a tarball and a manifest of SHA-256
    /// hashes): pack it, unpack it, or check a folder (a rerun, too) against the manifest.
    #[command(subcommand)]
    Archive(ArchiveCommand),
    /// List the model presets, or the constants of one (`[model] preset = "..."` in a config).
    #[command(after_help = "Example: gaswalk model --preset strong")]
    Model {
        /// A preset's name; without it, every preset is listed.
        #[arg(long)]
        preset: Option<String>,
    },
}

#[derive(Subcommand, Debug)]
enum ArchiveCommand {
    /// Archive the run files under a folder (run.json, peak.json, final_best.json,
    /// generations.csv of every seed<k> folder) into <FOLDER>.tar.xz and list them with their
    /// hashes in <FOLDER>.manifest. The folder is only read.
    #[command(after_help = "Example: gaswalk archive pack docs/calibration/runs")]
    Pack {
        /// The folder of runs (a study or a sweep).
        folder: PathBuf,
        /// The archive to write (default: <FOLDER>.tar.xz).
        #[arg(long)]
        archive: Option<PathBuf>,
        /// The manifest to write (default: <FOLDER>.manifest); the folder and the archive
        /// must lie in its folder or below.
        #[arg(long)]
        manifest: Option<PathBuf>,
        /// PREFIX=MANIFEST:OTHER: the study PREFIX of the folder equals the study OTHER that
        /// MANIFEST (relative to the manifest written) lists; it is checked, recorded as equal
        /// and not stored again (e.g. default=../calibration/runs.manifest:t80-c20).
        #[arg(long = "equal")]
        equal: Vec<String>,
    },
    /// Extract the archive a manifest names, checking the archive and every file against the
    /// manifest; files already there with the right bytes are kept, others are refused.
    #[command(
        after_help = "Example: gaswalk archive unpack docs/calibration/runs.manifest
         gaswalk archive unpack docs/calibration/runs.manifest --to cal"
    )]
    Unpack {
        manifest: PathBuf,
        /// Where to extract (default: the folder the manifest names, beside it).
        #[arg(long)]
        to: Option<PathBuf>,
    },
    /// Check the run files under a folder against a manifest, without the archive: each is
    /// identical, has the same results in other bytes (made by another build or record
    /// format), or differs. Exit 0 when none differs and none is missing.
    #[command(
        after_help = "Example: gaswalk sweep docs/calibration/sweep.toml --out cal && gaswalk archive verify docs/calibration/runs.manifest cal"
    )]
    Verify {
        manifest: PathBuf,
        /// The folder of runs to check.
        folder: PathBuf,
        /// Check only the runs the folder holds: a missing file is counted, not an error
        /// (for a rerun of part of a sweep).
        #[arg(long)]
        partial: bool,
    },
}

impl ArchiveCommand {
    fn run(self) -> Result<()> {
        use crate::archive;
        match self {
            ArchiveCommand::Pack {
                folder,
                archive: a,
                manifest,
                equal,
            } => {
                let with = |ext: &str| {
                    let mut name = folder.as_os_str().to_owned();
                    name.push(ext);
                    PathBuf::from(name)
                };
                let a = a.unwrap_or_else(|| with(".tar.xz"));
                let m = manifest.unwrap_or_else(|| with(".manifest"));
                let equal = equal
                    .iter()
                    .map(|x| parse_equal(x))
                    .collect::<Result<Vec<_>>>()?;
                let p = archive::pack(&folder, &a, &m, &equal)?;
                crate::say!(
                    "packed {} run files ({} distinct) into {} ({:.1} MB); manifest {}",
                    p.files,
                    p.distinct,
                    a.display(),
                    p.archive_bytes as f64 / 1e6,
                    m.display()
                );
                Ok(())
            }
            ArchiveCommand::Unpack { manifest, to } => {
                let u = archive::unpack(&manifest, to.as_deref())?;
                crate::say!(
                    "{}: {} run files written, {} already there; every file has the bytes {} records",
                    u.folder.display(),
                    u.written,
                    u.already,
                    manifest.display()
                );
                Ok(())
            }
            ArchiveCommand::Verify {
                manifest,
                folder,
                partial,
            } => {
                let v = archive::verify(&manifest, &folder)?;
                let show = |what: &str, paths: &[String]| {
                    for p in paths.iter().take(20) {
                        crate::say!("  {what}: {p}");
                    }
                    if paths.len() > 20 {
                        crate::say!("  ... and {} more", paths.len() - 20);
                    }
                };
                show("differs", &v.differ);
                show("missing", &v.missing);
                show("not in the manifest", &v.extra);
                crate::say!(
                    "{}: {} identical, {} with the same results in other bytes, {} differ, {} missing, {} not in the manifest",
                    folder.display(),
                    v.identical,
                    v.same_results,
                    v.differ.len(),
                    v.missing.len(),
                    v.extra.len()
                );
                if !v.differ.is_empty() || (!partial && !v.missing.is_empty()) {
                    return Err(Error::Run(format!(
                        "{} does not match {}{}",
                        folder.display(),
                        manifest.display(),
                        if v.differ.is_empty() {
                            " (files missing; --partial checks only those there)"
                        } else {
                            ""
                        }
                    )));
                }
                Ok(())
            }
        }
    }
}

/// `--equal PREFIX=MANIFEST:OTHER` of `archive pack`.
fn parse_equal(x: &str) -> Result<crate::records::manifest::Equal> {
    let bad = || {
        Error::Input(format!(
            "--equal {x}: use PREFIX=MANIFEST:OTHER, e.g. default=../calibration/runs.manifest:t80-c20"
        ))
    };
    let (prefix, rest) = x.split_once('=').ok_or_else(bad)?;
    let (manifest, other) = rest.rsplit_once(':').ok_or_else(bad)?;
    let plain = |c: &str| !c.is_empty() && c != "." && c != ".." && !c.contains('/');
    if !plain(prefix) || !plain(other) || manifest.is_empty() {
        return Err(bad());
    }
    Ok(crate::records::manifest::Equal {
        prefix: prefix.into(),
        manifest: manifest.into(),
        other_prefix: other.into(),
    })
}

/// The shard `--shard K/N` asks for, else the one of a Slurm job array, else none: resolved
/// once, here, into the plan the library runs.
fn shard_of(flag: Option<&str>) -> Result<Option<(usize, usize)>> {
    match flag {
        Some(x) => settings::parse_shard(x).map(Some),
        None => settings::shard_from_slurm(crate::environment::slurm_array_variable),
    }
}

/// The arguments of `study` and `reproduce`.
#[derive(clap::Args, Debug)]
struct StudyArgs {
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    common: CommonArgs,
    /// Results folder: one sub-folder per run, <out>/<type>/seed<seed>.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

impl StudyArgs {
    /// Validate into the list of runs, then run them all.
    fn run(&self) -> Result<()> {
        let s = self.common.settings()?;
        let shard = shard_of(self.grid.shard.as_deref())?;
        let plans = study::plans(&self.grid.types, &self.grid.seeds, shard, &s, &self.out)?;
        // studies may share a results folder (shards, Slurm array tasks); a report may not
        let _hold = files::FolderLock::take(&self.out, true, "a study")?;
        if let Some((k, n)) = shard {
            let owned: Vec<String> = plans
                .iter()
                .map(|p| format!("{} seed {}", p.spec.net.id, p.spec.seed))
                .collect();
            crate::say!(
                "shard {k}/{n} owns {} run(s): {}",
                owned.len(),
                owned.join(", ")
            );
        }
        crate::say!(
            "{} runs into {} (finished runs are kept; interrupted ones resume)",
            plans.len(),
            self.out.display()
        );
        let summary = study::run_all(&plans, self.common.force, Verbosity::Summary)?;
        crate::say!("{}", summary.closing_line());
        crate::say!("results in {}", self.out.display());
        Ok(())
    }
}

/// The study grid: which types, which seeds, which shard.
#[derive(clap::Args, Debug)]
struct GridArgs {
    /// Network types, comma-separated ids or "all".
    #[arg(long, default_value = "all")]
    types: String,
    /// Seeds: inclusive ranges and commas, e.g. 0-4,7.
    #[arg(long, allow_negative_numbers = true, default_value = "0-9")]
    seeds: String,
    /// Take shard K of N of the runs (default: from SLURM_ARRAY_TASK_* when set).
    #[arg(long)]
    shard: Option<String>,
}

/// Settings shared by evolve, study and reproduce; they override the config file.
#[derive(clap::Args, Debug)]
struct CommonArgs {
    /// Generations after generation 0 (default 200).
    #[arg(long, allow_negative_numbers = true)]
    generations: Option<u64>,
    /// How tournaments are grouped for evaluation: `exact` (the default: bit-identical to
    /// the paper's sequential GA) or `generation` (all 100 of a pseudo-generation at once,
    /// a different GA).
    #[arg(long, value_parser = ["exact", "generation"])]
    batching: Option<String>,
    /// TOML config file (see README "Configuration").
    #[arg(long)]
    config: Option<PathBuf>,
    /// SIMD lane width 1, 8 or 16 (results do not depend on it).
    #[arg(long, allow_negative_numbers = true)]
    lane_width: Option<usize>,
    /// Start over even if the run is finished or has a checkpoint.
    #[arg(long)]
    force: bool,
}

impl CommonArgs {
    fn settings(&self) -> Result<Settings> {
        let mut s = match &self.config {
            Some(p) => Settings::from_toml(&files::read_to_string(p)?, &p.display().to_string())?,
            None => Settings::default(),
        };
        if let Some(g) = self.generations {
            s.generations = settings::check_generations(g)?;
        }
        if let Some(b) = &self.batching {
            s.batching = Batching::parse(b).ok_or_else(|| {
                Error::Input(format!("--batching must be exact or generation, got `{b}`"))
            })?;
        }
        if let Some(w) = self.lane_width {
            s.eval.lane_width = settings::check_lane_width(w)?;
        }
        Ok(s)
    }
}

fn net_type(id: &str) -> Result<&'static NetType> {
    types::find(id)
}

pub fn print_types() -> String {
    let mut s = format!(
        "{:<5} {:<30} {:<6} {:>5} {:>10} {:>12}  {}\n",
        "type", "name", "layout", "cells", "genes/node", "paper genes", "note"
    );
    for t in types::all() {
        let ours = t.genes_per_node();
        s.push_str(&format!(
            "{:<5} {:<30} {:<6} {:>5} {:>10} {:>12}  {}\n",
            t.id,
            t.name,
            format!("{:?}", t.layout),
            t.cells,
            ours,
            t.paper_genes.map_or("-".into(), |g| g.to_string()),
            t.note
        ));
    }
    s
}

/// The options of `replay`, as given.
struct ReplayOptions {
    seconds: Option<f64>,
    out: Option<PathBuf>,
    config: Option<PathBuf>,
    frame_times: Option<Vec<f64>>,
    weights_key: Option<String>,
    figures: bool,
    trial: Option<String>,
}

/// A genome file opened with what the user gave beside it: the one path by which replay,
/// draw and inspect learn the settings and weights key (records::genome_file).
fn open_for_evaluation(
    genome: &Path,
    config: Option<&Path>,
    weights_key: Option<String>,
) -> Result<(GenomeFile, Evaluation)> {
    let file = open_genome(genome)?;
    let settings = match config {
        Some(c) => Some((
            Settings::from_toml(&files::read_to_string(c)?, &c.display().to_string())?.eval,
            format!("--config {}", c.display()),
        )),
        None => None,
    };
    let weights_key = weights_key.map(|k| parse_weights_key(&k)).transpose()?;
    let ev = file.evaluation(Given {
        settings,
        weights_key,
    })?;
    Ok((file, ev))
}

/// `--weights-key SEED:EVALUATION`.
fn parse_weights_key(k: &str) -> Result<WeightsKey> {
    WeightsKey::parse(k).ok_or_else(|| {
        Error::Input(format!(
            "--weights-key must be SEED:EVALUATION (two whole numbers), got `{k}`"
        ))
    })
}

/// `--out` of a replay: a folder (or nothing yet) that holds no other genome's replay (its
/// figures would sit beside this one's trajectory).
/// The figures a replay draws (absent with --no-figures).
const REPLAY_FIGURES: [&str; 5] = [
    "figure1_joint_angles.png",
    "figure1_joint_angles.svg",
    "figure2_stick_frames.png",
    "figure2_stick_frames.svg",
    "animation.svg",
];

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

/// `--frames`: the network steps of the times asked for, each within what is drawn (the
/// trial up to its end, or all that was simulated with --seconds past a fall).
fn frame_steps(
    times: &[f64],
    played: &crate::replay::FileReplay,
    eval: &crate::evaluate::EvalSettings,
) -> Result<Vec<usize>> {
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

fn replay_command(genome: &std::path::Path, o: ReplayOptions) -> Result<()> {
    let ReplayOptions {
        seconds,
        out,
        config,
        frame_times,
        weights_key,
        figures,
        trial,
    } = o;
    let (file, ev) = open_for_evaluation(genome, config.as_deref(), weights_key)?;
    let (g, key, eval) = (&ev.genome, ev.key, &ev.eval);
    let out = out.unwrap_or_else(|| PathBuf::from(format!("replay-{}", file.output_stem())));
    // every argument checked before anything is written (the frames once the trial's end is known)
    let hash = format!("{:016x}", g.hash());
    check_replay_folder(&out, &hash)?;
    let played =
        crate::replay::FileReplay::run(&ev, &file.source, seconds, "--seconds", trial.as_deref())?;
    let (rep, compared, past_end) = (&played.replay, &played.compared, played.past_end);
    let samples = played.samples();
    let frame_steps = frame_times
        .as_deref()
        .map(|times| frame_steps(times, &played, eval))
        .transpose()?;
    // one replay writes a folder at a time (two into one --out would mix their files); the
    // folder is checked again under the lock
    let _lock = files::FolderLock::take(&out, false, "replay")?;
    check_replay_folder(&out, &hash)?;
    // an earlier replay's figures that this one does not draw would sit beside the new
    // trajectory as if they were its own
    if !figures {
        for f in REPLAY_FIGURES {
            let p = out.join(f);
            if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
                std::fs::remove_file(&p)
                    .map_err(|e| Error::Input(format!("{}: cannot remove ({e})", p.display())))?;
            }
        }
    }
    files::write_atomic(
        &out.join("trajectory.csv"),
        simulate::to_csv(&[samples.to_vec()]).as_bytes(),
    )?;
    let ending = match rep.ended_at {
        Some(_) if past_end => format!(
            ", fell at {:.2} s; simulated on to {:.2} s (after the trial: marked)",
            rep.duration(eval),
            samples.last().map_or(0.0, |s| s.t)
        ),
        Some(_) => format!(", fell at {:.2} s", rep.duration(eval)),
        None => ", upright at the end".into(),
    };
    let title = match played.trials.each.len() {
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
    };
    // the trial's result in full precision, for scripts (the title rounds it)
    let summary = ReplaySummary {
        format: crate::records::FORMAT,
        genome_file: file.source.clone(),
        genome_hash: hash,
        net_type: g.net.id.into(),
        weights_key: key.to_string(),
        settings_from: ev.settings_from.describe(),
        fitness: played.fitness(),
        recorded_fitness: file.record.as_ref().map(|r| r.champion.fitness),
        trials: crate::records::summary::TrialsSummary::of(
            &played.trials.each,
            played.trials.worst,
            played.shown,
        ),
        ending: rep.ending(),
        duration_s: rep.duration(eval),
        network_steps: rep.ended_at.unwrap_or(eval.steps),
        substeps: rep.substeps,
        made_by: crate::records::MadeBy::this_build(),
    };
    files::write_atomic(&out.join("summary.json"), summary.to_text().as_bytes())?;
    if let Some(line) = &compared {
        crate::say!("{line}");
    }
    if let Some(line) = played.trials_line() {
        crate::say!("{line}");
    }
    if !figures {
        crate::say!("{title}");
        crate::say!("wrote {}/trajectory.csv, summary.json", out.display());
        return Ok(());
    }
    use crate::report::plots;
    let frames = frame_steps.unwrap_or_else(|| crate::report::frame_indices(samples.len(), 8));
    plots::joint_angles(
        &out.join("figure1_joint_angles"),
        samples,
        &format!("Joint angles, {title}"),
        crate::report::figure_window(&frames, eval.model.network_dt),
    )?;
    plots::stick_frames(
        &out.join("figure2_stick_frames"),
        samples,
        &frames,
        &eval.model,
        &format!("Stick figures, {title}"),
    )?;
    files::write_atomic(
        &out.join("animation.svg"),
        plots::animation_svg(samples, &eval.model, 2, &title).as_bytes(),
    )?;
    crate::say!("{title}");
    crate::say!("wrote {}/trajectory.csv, summary.json, figure1_joint_angles.png/.svg, figure2_stick_frames.png/.svg, animation.svg", out.display());
    Ok(())
}

fn sweep_command(
    file: &std::path::Path,
    out: &std::path::Path,
    shard: Option<&str>,
    lane_width: Option<usize>,
    force: bool,
) -> Result<()> {
    let text = files::read_to_string(file)?;
    let mut sw = crate::sweep::Sweep::parse(&text, &file.display().to_string())?;
    if let Some(w) = lane_width {
        let w = settings::check_lane_width(w)?;
        for v in &mut sw.variants {
            v.settings.eval.lane_width = w;
        }
    }
    let shard = shard_of(shard)?;
    let plans = sw.plans(out, shard)?;
    let mut _hold = vec![files::FolderLock::take(out, true, "a sweep")?];
    // variant folders this sweep makes, removed again if it is refused
    let mut made = Vec::new();
    for v in &sw.variants {
        let folder = out.join(&v.name);
        let top = files::first_missing(&folder);
        _hold.push(files::FolderLock::take(&folder, true, "a sweep")?);
        if let Some(top) = top {
            made.push((top, folder));
        }
    }
    // every run folder locked and checked first: a sweep refused there (another process
    // holds a run, a damaged checkpoint) leaves the folder's sweep.toml as it was
    let undo_variants = || {
        for (top, folder) in made.iter().rev() {
            files::remove_made_folders(folder, top);
        }
    };
    let prepared = match study::prepare(&plans, force) {
        Ok(p) => p,
        Err(e) => {
            undo_variants();
            return Err(e);
        }
    };
    // sweeps starting at once (shards, or another sweep file) compare and write sweep.toml
    // one at a time: the second sees the first's file, and one that differs is refused
    let claimed = files::FolderLock::wait_for_claim(out)
        .and_then(|_claim| crate::sweep::claim_folder(out, &sw, &text, force));
    if let Err(e) = claimed {
        prepared.abandon();
        undo_variants();
        return Err(e);
    }
    crate::say!(
        "sweep of {} variant(s): {} runs into {}{} (finished runs are kept; interrupted ones resume)",
        sw.variants.len(),
        plans.len(),
        out.display(),
        shard.map_or(String::new(), |(k, n)| format!(", shard {k}/{n}"))
    );
    let summary = prepared.run(Verbosity::Summary)?;
    crate::say!("{}", summary.closing_line());
    crate::say!(
        "results in {}; next: gaswalk report {}",
        out.display(),
        out.display()
    );
    Ok(())
}

/// `gaswalk model`: the presets, or one preset's every constant.
fn model_listing(preset: Option<&str>) -> Result<String> {
    use gaswalk_kernels::biped::model::{BipedModel, PARAMS, PRESETS};
    let Some(name) = preset else {
        let mut s = String::from(
            "model presets (`[model] preset = \"NAME\"` in a config; explicit keys override):\n",
        );
        for p in PRESETS {
            s.push_str(&format!("  {:<12} {}\n", p.name, p.doc));
        }
        s.push_str("constants of one: gaswalk model --preset NAME\n");
        return Ok(s);
    };
    let m = BipedModel::preset(name).ok_or_else(|| {
        Error::Input(format!(
            "unknown preset `{name}` (presets: {})",
            PRESETS
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let mut s = format!("# preset \"{name}\"\n[model]\n");
    for p in PARAMS {
        let v = m.get(p.name).expect("listed parameter");
        s.push_str(&format!(
            "{:<20} = {:<12} # {}, {}\n",
            p.name,
            crate::report::plain_number(v),
            p.unit,
            p.doc
        ));
    }
    Ok(s)
}

fn stdout(text: &str) -> Result<()> {
    use std::io::Write;
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|e| io_err(std::path::Path::new("<stdout>"), e))
}

/// `gaswalk ARGS`: parse, then run the one command.
pub fn main(args: Vec<OsString>) -> Result<()> {
    match parse(args)? {
        Some(cli) => cli.command.run(),
        None => Ok(()), // the help or the version, printed
    }
}

impl Command {
    /// The dispatch: each command's plan to the function that carries it out.
    fn run(self) -> Result<()> {
        match self {
            Command::Reproduce(args) => reproduce_command(&args),
            Command::Study(args) => args.run(),
            Command::Simulate {
                scenario,
                out,
                every_substep,
            } => simulate_command(&scenario, out, every_substep),
            Command::Types => stdout(&print_types()),
            Command::RandomGenome { net_type, seed } => random_genome_command(&net_type, seed),
            Command::Inspect {
                genome,
                config,
                weights_key,
            } => inspect_command(&genome, config.as_deref(), weights_key),
            Command::Evolve {
                net_type,
                seed,
                common,
                out,
            } => evolve_command(&net_type, seed, &common, out),
            Command::Report {
                results,
                out,
                no_figures,
                compare,
                allow_mixed,
            } => report_command(&results, out, !no_figures, compare.as_deref(), allow_mixed),
            Command::Replay {
                genome,
                seconds,
                out,
                config,
                frames,
                weights_key,
                no_figures,
                trial,
            } => {
                let figures = !no_figures;
                let frame_times = frames;
                let o = ReplayOptions {
                    seconds,
                    out,
                    config,
                    frame_times,
                    weights_key,
                    figures,
                    trial,
                };
                replay_command(&genome, o)
            }
            Command::Sweep {
                sweep,
                out,
                shard,
                lane_width,
                force,
            } => sweep_command(&sweep, &out, shard.as_deref(), lane_width, force),
            Command::Model { preset } => stdout(&model_listing(preset.as_deref())?),
            Command::Archive(command) => command.run(),
            Command::Draw {
                genome,
                out,
                config,
                weights_key,
            } => draw_command(&genome, out, config.as_deref(), weights_key),
        }
    }
}

/// The command line -> its command, or None when clap printed the help or the version.
fn parse(args: Vec<OsString>) -> Result<Option<Cli>> {
    // `gaswalk help --help` (or -h): the top-level help, as `gaswalk help` gives it
    let args: Vec<OsString> =
        if args.len() == 3 && args[1] == "help" && (args[2] == "--help" || args[2] == "-h") {
            vec![args[0].clone(), "--help".into()]
        } else {
            args
        };
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::*;
            if matches!(e.kind(), DisplayHelp | DisplayVersion) {
                let _ = e.print();
                return Ok(None);
            }
            if e.kind() == DisplayHelpOnMissingArgumentOrSubcommand {
                // clap's convention: the usage, and exit code 2
                let _ = e.print();
                return Err(Error::Input(
                    "no command given: choose one of the commands above (e.g. gaswalk reproduce)"
                        .into(),
                ));
            }
            return Err(Error::Input(
                e.render()
                    .to_string()
                    .trim_start_matches("error: ")
                    .trim_end()
                    .to_string(),
            ));
        }
    };
    Ok(Some(cli))
}

fn simulate_command(scenario: &Path, out: Option<PathBuf>, every_substep: bool) -> Result<()> {
    if let Some(p) = &out {
        files::refuse_overwriting_input(p, &[scenario])?;
    }
    let text = files::read_to_string(scenario)?;
    let sc = simulate::Scenario::parse(&text, &scenario.display().to_string())?;
    sc.check_size(every_substep, &scenario.display().to_string())?;
    let traj = simulate::run::<Widest>(&sc, &simulate::initial_states(&sc), every_substep);
    let csv = simulate::to_csv(&traj);
    match out {
        Some(p) => files::write_atomic(&p, csv.as_bytes()),
        None => stdout(&csv),
    }
}

fn random_genome_command(id: &str, seed: u64) -> Result<()> {
    let net = net_type(id)?;
    let g = Genome::initial(net, seed, 0, &Readings::default());
    stdout(&crate::run::pretty(&g.to_json()))
}

fn inspect_command(
    genome: &Path,
    config: Option<&Path>,
    weights_key: Option<String>,
) -> Result<()> {
    let (file, ev) = open_for_evaluation(genome, config, weights_key)?;
    let head = format!(
        "{}: decoded under {}\n",
        file.source,
        ev.settings_from.describe()
    );
    let p = decode(&ev.genome, &ev.eval.readings, ev.key);
    stdout(&(head + &p.describe(&ev.eval.readings, ev.key)))
}

fn evolve_command(id: &str, seed: u64, common: &CommonArgs, out: Option<PathBuf>) -> Result<()> {
    let net = net_type(id)?;
    let s = common.settings()?;
    let dir = out.unwrap_or_else(|| {
        PathBuf::from("runs")
            .join(net.id)
            .join(format!("seed{seed}"))
    });
    let plan = RunPlan {
        label: None,
        spec: study::run_spec(net, seed, &s),
        dir: dir.clone(),
    };
    let summary = study::run_all(&[plan], common.force, Verbosity::EveryGeneration)?;
    crate::say!("{}", summary.closing_line());
    crate::say!("results in {}", dir.display());
    Ok(())
}

fn report_command(
    results: &Path,
    out: Option<PathBuf>,
    figures: bool,
    compare: Option<&Path>,
    allow_mixed: bool,
) -> Result<()> {
    if !results.is_dir() {
        return Err(Error::Input(format!(
            "{}: no such results folder (run `gaswalk study` or `gaswalk sweep` first)",
            results.display()
        )));
    }
    // a report reads a consistent folder: no study or sweep may be writing it
    let lock_was_there = results.join(".lock").exists();
    let _hold = files::FolderLock::take_for_reading(results, "a report")?;
    let written = (|| {
        if results.join(crate::sweep::SWEEP_FILE).is_file() {
            // a sweep folder: every variant's report and the sweep's tables
            if compare.is_some() {
                return Err(Error::Input(
                    "--compare is for a study folder; a sweep report compares its variants itself"
                        .into(),
                ));
            }
            let out = out.clone().unwrap_or_else(|| results.to_path_buf());
            crate::report::sweep::write_sweep_report(results, &out, figures)
        } else {
            let out = out.clone().unwrap_or_else(|| results.join("report"));
            crate::report::write_report(results, &out, figures, compare, allow_mixed)
        }
    })();
    let path = match written {
        Ok(p) => p,
        Err(e) => {
            // a refused report leaves the folder as it found it: the lock file it
            // made goes again, while it is still held
            if !lock_was_there {
                let _ = std::fs::remove_file(results.join(".lock"));
            }
            return Err(e);
        }
    };
    crate::say!("report written to {}", path.display());
    Ok(())
}

fn reproduce_command(args: &StudyArgs) -> Result<()> {
    args.run()?;
    let path = crate::report::write_report(&args.out, &args.out.join("report"), true, None, false)?;
    crate::say!("report: {}", path.display());
    Ok(())
}

fn draw_command(
    genome: &Path,
    out: Option<PathBuf>,
    config: Option<&Path>,
    weights_key: Option<String>,
) -> Result<()> {
    let (file, ev) = open_for_evaluation(genome, config, weights_key)?;
    let stem = out.unwrap_or_else(|| PathBuf::from(format!("{}-network", file.output_stem())));
    if stem.is_dir() {
        return Err(Error::Input(format!(
            "--out {}: is a folder; give a file path without extension",
            stem.display()
        )));
    }
    for ext in ["png", "svg"] {
        let mut name = stem.as_os_str().to_owned();
        name.push(format!(".{ext}"));
        let mut inputs = vec![genome];
        inputs.extend(config);
        files::refuse_overwriting_input(Path::new(&name), &inputs)?;
    }
    let p = decode(&ev.genome, &ev.eval.readings, ev.key);
    let title = format!(
        "{} ({}), {}",
        ev.genome.net.id,
        ev.genome.net.name,
        genome.display()
    );
    crate::report::network::network_diagram(
        &stem,
        &crate::report::network::NetDiagram {
            title,
            p: &p,
            readings: &ev.eval.readings,
        },
    )?;
    crate::say!("wrote {}.png and .svg", stem.display());
    Ok(())
}
