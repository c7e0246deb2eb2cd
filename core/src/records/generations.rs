//! generations.csv: one line per generation (generation 0 = the initial population), the
//! population's best, mean and median, the run's peak so far and the warnings so far.

use crate::error::{Error, Result};

/// The header line, the columns in order.
pub const HEADER: &str = "generation,evaluations,best,mean,median,peak,warnings";

/// Per-generation statistics of a population.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    pub best: f64,
    pub mean: f64,
    pub median: f64,
}

/// One line of generations.csv.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenerationRecord {
    pub generation: u64,
    pub evaluations: u64,
    pub stats: Stats,
    pub peak: f64,
    /// Evaluations so far whose physics blew up (fitness 0).
    pub warnings: u64,
}

impl GenerationRecord {
    /// The line's values in column order (the checkpoint's form as well).
    pub(crate) fn to_numbers(self) -> [f64; 7] {
        [
            self.generation as f64,
            self.evaluations as f64,
            self.stats.best,
            self.stats.mean,
            self.stats.median,
            self.peak,
            self.warnings as f64,
        ]
    }
    pub(crate) fn from_numbers(a: [f64; 7]) -> GenerationRecord {
        GenerationRecord {
            generation: a[0] as u64,
            evaluations: a[1] as u64,
            stats: Stats {
                best: a[2],
                mean: a[3],
                median: a[4],
            },
            peak: a[5],
            warnings: a[6] as u64,
        }
    }
}

/// The whole file.
pub fn to_csv(history: &[GenerationRecord]) -> String {
    let mut csv = format!("{HEADER}\n");
    for h in history {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            h.generation,
            h.evaluations,
            h.stats.best,
            h.stats.mean,
            h.stats.median,
            h.peak,
            h.warnings
        ));
    }
    csv
}

/// Parse the file; a wrong header or a malformed line is an error naming `ctx`.
pub fn parse_csv(text: &str, ctx: &str) -> Result<Vec<GenerationRecord>> {
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err(Error::Input(format!(
            "{ctx}: not a generations.csv (its first line must be `{HEADER}`)"
        )));
    }
    lines
        .map(|line| {
            let nums: Option<Vec<f64>> = line.split(',').map(|v| v.parse().ok()).collect();
            match nums.and_then(|v| <[f64; 7]>::try_from(v).ok()) {
                Some(a) => Ok(GenerationRecord::from_numbers(a)),
                None => Err(Error::Input(format!("{ctx}: malformed line `{line}`"))),
            }
        })
        .collect()
}

/// Why a finished run's history is not complete or disagrees with its peak record, if it
/// does: one line per generation 0..=`generations`, in order, evaluations 100 per
/// generation, the peak never falling, and the last peak equal to the recorded one.
pub fn check_complete(
    history: &[GenerationRecord],
    generations: u64,
    population: u64,
    recorded_peak: f64,
) -> std::result::Result<(), String> {
    let want = generations + 1;
    if history.len() as u64 != want {
        return Err(format!(
            "generations.csv has {} generations, the run has {want} (0 to {generations})",
            history.len()
        ));
    }
    let pop = population;
    for (i, h) in history.iter().enumerate() {
        let g = i as u64;
        if h.generation != g || h.evaluations != (g + 1) * pop {
            return Err(format!(
                "generations.csv line {} is generation {} with {} evaluations, expected generation {g} with {}",
                i + 2,
                h.generation,
                h.evaluations,
                (g + 1) * pop
            ));
        }
        if i > 0 && h.peak < history[i - 1].peak {
            return Err(format!(
                "generations.csv: the peak falls at generation {g} ({} after {})",
                h.peak,
                history[i - 1].peak
            ));
        }
    }
    let last = history.last().map_or(f64::NAN, |h| h.peak);
    if last != recorded_peak {
        return Err(format!(
            "generations.csv ends with peak {last}, peak.json records {recorded_peak}"
        ));
    }
    Ok(())
}
