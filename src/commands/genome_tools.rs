//! `inspect`, `draw` and `random-genome`: one genome file opened with what the user gave
//! beside it, decoded, described or drawn.

use crate::error::{Error, Result};
use crate::files;
use crate::genome::types::NetType;
use crate::genome::Genome;
use crate::phenotype::decode;
use crate::readings::Readings;
use crate::records::genome_file::{open_genome, Evaluation, GenomeFile, Given};
use crate::report::network::{network_diagram, NetDiagram};
use crate::report::output::Output;
use crate::rng::WeightsKey;
use crate::settings::Settings;
use std::path::{Path, PathBuf};

/// A genome file and what the user gave beside it.
#[derive(Clone, Debug, Default)]
pub struct GenomeGiven {
    pub path: PathBuf,
    /// A settings file in place of the record's own settings.
    pub config: Option<PathBuf>,
    /// `--weights-key SEED:EVALUATION`.
    pub weights_key: Option<String>,
}

/// A genome file opened with what the user gave beside it: the one path by which replay,
/// draw and inspect learn the settings and weights key (records::genome_file).
pub fn open_for_evaluation(given: &GenomeGiven) -> Result<(GenomeFile, Evaluation)> {
    let file = open_genome(&given.path)?;
    let settings = match &given.config {
        Some(c) => Some((
            Settings::from_toml(&files::read_to_string(c)?, &c.display().to_string())?.eval,
            format!("--config {}", c.display()),
        )),
        None => None,
    };
    let weights_key = given
        .weights_key
        .as_deref()
        .map(parse_weights_key)
        .transpose()?;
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

/// `inspect`: the decoded network as text.
pub fn inspect(given: &GenomeGiven) -> Result<String> {
    let (file, ev) = open_for_evaluation(given)?;
    let head = format!(
        "{}: decoded under {}\n",
        file.source,
        ev.settings_from.describe()
    );
    let p = decode(&ev.genome, &ev.eval.readings, ev.key);
    Ok(head + &p.describe(&ev.eval.readings, ev.key))
}

/// `random-genome`: generation 0's genome of a run of `net` with `seed`, as JSON.
pub fn random_genome(net: &'static NetType, seed: u64) -> String {
    let g = Genome::initial(net, seed, 0, &Readings::default());
    crate::records::pretty(&g.to_json())
}

/// `draw`: the network diagram, checked and ready to write.
pub struct DrawPlan {
    ev: Evaluation,
    /// The output path without extension (.png and .svg are added).
    pub stem: PathBuf,
    title: String,
}

impl DrawPlan {
    pub fn new(given: &GenomeGiven, out: Option<PathBuf>) -> Result<DrawPlan> {
        let (file, ev) = open_for_evaluation(given)?;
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
            let mut inputs = vec![given.path.as_path()];
            inputs.extend(given.config.as_deref());
            files::refuse_overwriting_input(Path::new(&name), &inputs)?;
        }
        let title = format!(
            "{} ({}), {}",
            ev.genome.net.id,
            ev.genome.net.name,
            given.path.display()
        );
        Ok(DrawPlan { ev, stem, title })
    }

    pub fn run(&self) -> Result<()> {
        let p = decode(&self.ev.genome, &self.ev.eval.readings, self.ev.key);
        let mut drawn = Output::new();
        network_diagram(
            &mut drawn,
            &self.stem,
            &NetDiagram {
                title: self.title.clone(),
                p: &p,
                readings: &self.ev.eval.readings,
            },
        )?;
        // the stem as given (relative to the working folder, or absolute)
        drawn.write_into(Path::new(""))
    }
}
