//! `simulate`: the biped alone under a scenario's schedule of rest angles, as CSV.

use crate::error::Result;
use crate::files;
use crate::simulate::{initial_states, run, to_csv, Scenario};
use gaswalk_kernels::Widest;
use std::path::{Path, PathBuf};

/// A scenario parsed and checked.
pub struct SimulatePlan {
    scenario: Scenario,
    every_substep: bool,
    /// The CSV file (None: the caller prints the CSV).
    pub out: Option<PathBuf>,
}

impl SimulatePlan {
    pub fn new(path: &Path, out: Option<PathBuf>, every_substep: bool) -> Result<SimulatePlan> {
        if let Some(p) = &out {
            files::refuse_overwriting_input(p, &[path])?;
        }
        let text = files::read_to_string(path)?;
        let scenario = Scenario::parse(&text, &path.display().to_string())?;
        scenario.check_size(every_substep, &path.display().to_string())?;
        Ok(SimulatePlan {
            scenario,
            every_substep,
            out,
        })
    }

    /// The trajectory as CSV, written to `out` when given; returns the CSV otherwise.
    pub fn run(&self) -> Result<Option<String>> {
        let sc = &self.scenario;
        let traj = run::<Widest>(sc, &initial_states(sc), self.every_substep);
        let csv = to_csv(&traj);
        match &self.out {
            Some(p) => files::write_atomic(p, csv.as_bytes()).map(|_| None),
            None => Ok(Some(csv)),
        }
    }
}
