//! The command line: clap parses raw arguments, each command validates them into one
//! immutable plan, then runs it. Every user error is an `Error::Input` (exit code 2).

use crate::error::{io_err, Error, Result};
use crate::files;
use crate::simulate;
use clap::{Parser, Subcommand};
use gaswalk_kernels::Widest;
use std::ffi::OsString;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(name = "gaswalk", version, about = "Evolve neural controllers for a planar biped (McHale & Husbands reproduction)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate the biped alone under a schedule of rest angles; write its trajectory as CSV.
    Simulate {
        /// Scenario TOML file (every key optional; see README).
        scenario: PathBuf,
        /// Output CSV file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// A row for every physics substep instead of every network step.
        #[arg(long)]
        every_substep: bool,
    },
}

pub fn main(args: Vec<OsString>) -> Result<()> {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::*;
            if matches!(e.kind(), DisplayHelp | DisplayVersion | DisplayHelpOnMissingArgumentOrSubcommand) {
                let _ = e.print();
                return Ok(());
            }
            return Err(Error::Input(e.render().to_string().trim_start_matches("error: ").trim_end().to_string()));
        }
    };
    match cli.command {
        Command::Simulate { scenario, out, every_substep } => {
            let text = files::read_to_string(&scenario)?;
            let sc = simulate::Scenario::parse(&text, &scenario.display().to_string())?;
            let traj = simulate::run::<Widest>(&sc, &simulate::initial_states(&sc), every_substep);
            let csv = simulate::to_csv(&traj);
            match out {
                Some(p) => files::write_atomic(&p, csv.as_bytes()),
                None => {
                    use std::io::Write;
                    std::io::stdout().write_all(csv.as_bytes()).map_err(|e| io_err(std::path::Path::new("<stdout>"), e))
                }
            }
        }
    }
}
