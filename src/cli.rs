//! The command line: clap parses raw arguments into a typed input, each command builds its
//! plan from it (`commands`: every check, nothing written), runs it, and prints what it
//! returns. Every user error is an `Error::Input` (exit code 2).

use crate::commands::archive;
use crate::commands::genome_tools::{inspect, random_genome, DrawPlan, GenomeGiven};
use crate::commands::listing::{model_listing, print_types};
use crate::commands::replay::{ReplayInput, ReplayPlan};
use crate::commands::report::ReportPlan;
use crate::commands::simulate::SimulatePlan;
use crate::commands::study::{SettingsGiven, StudyPlan};
use crate::commands::sweep::SweepPlan;
use crate::environment::slurm_array_variable;
use crate::error::{Error, Result};
use crate::files::print_stdout;
use crate::genome::types;
use crate::settings::{shard_of, Grid};
use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::path::PathBuf;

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
    Simulate(SimulateArgs),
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
    Inspect(GenomeArgs),
    /// One evolutionary run of one network type and seed.
    #[command(
        after_help = "Example: gaswalk evolve --type 6R --seed 0 --generations 50 --out runs/6R/seed0   # runs/<type>/seed<k>: the layout `gaswalk report runs` reads"
    )]
    Evolve(EvolveArgs),
    /// Many runs (types x seeds) advancing together; resumable and shardable.
    #[command(
        after_help = "Examples:\n  gaswalk study --out results\n  gaswalk study --types 6R,10I --seeds 0-4 --generations 100 --out gasnets\n  gaswalk study --shard 3/14 --out shared-results"
    )]
    Study(StudyArgs),
    /// Tables 1-3 beside the paper's, curves, tests, gaits, figures, principal results.
    #[command(
        after_help = "Examples:\n  gaswalk report results\n  gaswalk report cal          # a sweep folder: every variant and sweep.md"
    )]
    Report(ReportArgs),
    /// Re-simulate a genome: trajectory CSV, Figure 1, Figure 2 and an animated SVG.
    #[command(
        after_help = "Example: gaswalk replay docs/results/runs/6R/seed0/peak.json --frames 1,1.5,2 --out replay-6R"
    )]
    Replay(ReplayArgs),
    /// One study per variant of a sweep file (e.g. docs/calibration/sweep.toml), into
    /// <out>/<variant>/; resumable and shardable like `study`. Then `gaswalk report <out>`.
    #[command(
        after_help = "Example: gaswalk sweep docs/calibration/sweep.toml --out cal && gaswalk report cal"
    )]
    Sweep(SweepArgs),
    /// Draw a genome's network as SVG + PNG: a GasNet on its plane (connections, emission
    /// radii, sensors, motors), the fully connected types as a matrix of what evolved per
    /// connection; beside either a table of every node's other genes.
    #[command(
        after_help = "Example: gaswalk draw docs/results/runs/6R/seed0/peak.json --out net-6R"
    )]
    Draw(DrawArgs),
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

/// A genome file and what may be given beside it (inspect, draw, replay).
#[derive(clap::Args, Debug)]
struct GenomeArgs {
    /// A genome file: a peak.json / final_best.json (which carries its settings and weights
    /// key; an older one reads the run.json beside it), or a bare genome (random-genome).
    genome: PathBuf,
    /// Settings file (its readings decide the connections); default: the record's own
    /// settings (or the run.json beside an older record), else the defaults for a bare
    /// genome. A replay prints the recorded fitness beside.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Key SEED:EVALUATION of the fresh initial PNN weights (3R, 4R). Default: the key
    /// recorded in a peak.json / final_best.json, else 0:0 for a bare genome.
    #[arg(long)]
    weights_key: Option<String>,
}

impl GenomeArgs {
    fn given(self) -> GenomeGiven {
        GenomeGiven {
            path: self.genome,
            config: self.config,
            weights_key: self.weights_key,
        }
    }
}

/// The arguments of `simulate`.
#[derive(clap::Args, Debug)]
struct SimulateArgs {
    /// Scenario TOML file (format below; docs/examples/flight.toml is an example).
    scenario: PathBuf,
    /// Output CSV file (default: standard output).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A row for every physics substep instead of every network step.
    #[arg(long)]
    every_substep: bool,
}

/// The arguments of `evolve`.
#[derive(clap::Args, Debug)]
struct EvolveArgs {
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
}

/// The arguments of `report`.
#[derive(clap::Args, Debug)]
struct ReportArgs {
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
}

/// The arguments of `replay`.
#[derive(clap::Args, Debug)]
struct ReplayArgs {
    #[command(flatten)]
    genome: GenomeArgs,
    /// Seconds to simulate (default: until the trial ends, by a fall or after 20 s). Past a
    /// fall the biped is simulated on and every output marks where the trial ended.
    #[arg(long, allow_negative_numbers = true)]
    seconds: Option<f64>,
    /// Output folder (default: replay-<type>-seed<seed>-<record> for a record,
    /// replay-<file stem> for a bare genome).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Times (s) of the Figure 2 frames, e.g. 0.5,1,1.5 (default: 8 frames spread over the
    /// replay, to the trial's end or fall).
    #[arg(long, value_delimiter = ',')]
    frames: Option<Vec<f64>>,
    /// Write only trajectory.csv and summary.json (no figures, no animation).
    #[arg(long)]
    no_figures: bool,
    /// The trial shown, for a record made with `evaluation = "varied"` (every trial is
    /// replayed and its fitness printed): "nominal" (the default), "friction x0.9375",
    /// "friction x1.0625", "ground x1.4" or "ground /1.4".
    #[arg(long)]
    trial: Option<String>,
    /// Also write trace.csv: after every network step each node's output, and where the
    /// type has them the gas at each node, its emission and modulated gain, and the
    /// adaptive weights' mean and range (docs/outputs.md); with figures, figure3_network.
    #[arg(long)]
    trace: bool,
}

/// The arguments of `sweep`.
#[derive(clap::Args, Debug)]
struct SweepArgs {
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
}

/// The arguments of `draw`.
#[derive(clap::Args, Debug)]
struct DrawArgs {
    #[command(flatten)]
    genome: GenomeArgs,
    /// Output path without extension; the name is kept as given, dots and all (default:
    /// <type>-seed<seed>-<record>-network for a record, <file stem>-network otherwise).
    #[arg(long)]
    out: Option<PathBuf>,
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
        let s = self.common.given().settings()?;
        let shard = shard_of(self.grid.shard.as_deref(), slurm_array_variable)?;
        let grid = Grid::parse(&self.grid.types, &self.grid.seeds)?;
        let plan = StudyPlan::new(&grid, shard, &s, &self.out, self.common.force);
        plan.opening_lines().iter().for_each(|l| crate::say!("{l}"));
        crate::say!("{}", plan.closing(&plan.run()?));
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
    /// TOML config file (see README "Your own settings").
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
    fn given(&self) -> SettingsGiven {
        SettingsGiven {
            config: self.config.clone(),
            generations: self.generations,
            batching: self.batching.clone(),
            lane_width: self.lane_width,
        }
    }
}

/// `gaswalk ARGS`: parse, then run the one command.
pub fn main(args: Vec<OsString>) -> Result<()> {
    match parse(args)? {
        Some(cli) => cli.command.run(),
        None => Ok(()), // the help or the version, printed
    }
}

impl Command {
    /// The dispatch: each command's input to its plan, run, and what it returned printed.
    fn run(self) -> Result<()> {
        match self {
            Command::Reproduce(args) => {
                args.run()?;
                let plan = ReportPlan::new(&args.out, None, true, None, false)?;
                crate::say!("report: {}", plan.run()?.display());
                Ok(())
            }
            Command::Study(args) => args.run(),
            Command::Simulate(a) => {
                match SimulatePlan::new(&a.scenario, a.out, a.every_substep)?.run()? {
                    Some(csv) => print_stdout(&csv),
                    None => Ok(()),
                }
            }
            Command::Types => print_stdout(&print_types()),
            Command::RandomGenome { net_type, seed } => {
                print_stdout(&random_genome(types::find(&net_type)?, seed))
            }
            Command::Inspect(a) => print_stdout(&inspect(&a.given())?),
            Command::Evolve(a) => {
                let (net, s) = (types::find(&a.net_type)?, a.common.given().settings()?);
                let plan = StudyPlan::single(net, a.seed, &s, a.out, a.common.force);
                crate::say!("{}", plan.closing(&plan.run()?));
                Ok(())
            }
            Command::Report(a) => {
                let plan =
                    ReportPlan::new(&a.results, a.out, !a.no_figures, a.compare, a.allow_mixed)?;
                crate::say!("report written to {}", plan.run()?.display());
                Ok(())
            }
            Command::Replay(a) => {
                let done = ReplayPlan::new(ReplayInput {
                    genome: a.genome.given(),
                    seconds: a.seconds,
                    out: a.out,
                    frame_times: a.frames,
                    figures: !a.no_figures,
                    trial: a.trial,
                    trace: a.trace,
                })?
                .run()?;
                done.lines().iter().for_each(|l| crate::say!("{l}"));
                Ok(())
            }
            Command::Sweep(a) => {
                let shard = shard_of(a.shard.as_deref(), slurm_array_variable)?;
                let plan = SweepPlan::new(&a.sweep, &a.out, shard, a.lane_width, a.force)?;
                let summary = plan.run(|p| crate::say!("{}", p.opening_line()))?;
                crate::say!("{}", summary.closing_line());
                let out = a.out.display();
                crate::say!("results in {out}; next: gaswalk report {out}");
                Ok(())
            }
            Command::Model { preset } => print_stdout(&model_listing(preset.as_deref())?),
            Command::Archive(command) => command.run(),
            Command::Draw(a) => {
                let plan = DrawPlan::new(&a.genome.given(), a.out)?;
                plan.run()?;
                crate::say!("wrote {}.png and .svg", plan.stem.display());
                Ok(())
            }
        }
    }
}

impl ArchiveCommand {
    fn run(self) -> Result<()> {
        let (lines, outcome) = match self {
            ArchiveCommand::Pack {
                folder,
                archive: a,
                manifest,
                equal,
            } => (vec![archive::pack(&folder, a, manifest, &equal)?], Ok(())),
            ArchiveCommand::Unpack { manifest, to } => {
                (vec![archive::unpack(&manifest, to.as_deref())?], Ok(()))
            }
            ArchiveCommand::Verify {
                manifest,
                folder,
                partial,
            } => archive::verify(&manifest, &folder, partial)?,
        };
        lines.iter().for_each(|l| crate::say!("{l}"));
        outcome
    }
}

/// The command line -> its command, or None when clap printed the help or the version.
fn parse(args: Vec<OsString>) -> Result<Option<Cli>> {
    use clap::error::ErrorKind::*;
    // `gaswalk help --help` (or -h): the top-level help, as `gaswalk help` gives it
    let help_of_help =
        args.len() == 3 && args[1] == "help" && (args[2] == "--help" || args[2] == "-h");
    let args = match help_of_help {
        true => vec![args[0].clone(), "--help".into()],
        false => args,
    };
    let e = match Cli::try_parse_from(args) {
        Ok(cli) => return Ok(Some(cli)),
        Err(e) => e,
    };
    match e.kind() {
        DisplayHelp | DisplayVersion => e.print().map(|_| None).or(Ok(None)),
        // clap's convention: the usage, and exit code 2
        DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            let what =
                "no command given: choose one of the commands above (e.g. gaswalk reproduce)";
            Err(Error::Input(what.into()))
        }
        _ => {
            let message = e.render().to_string();
            Err(Error::Input(
                message.trim_start_matches("error: ").trim_end().into(),
            ))
        }
    }
}
