//! `gaswalk._gaswalk`: the compiled half of the Python package `gaswalk` (python/gaswalk).
//!
//! A thin layer over the `gaswalk` crate: the same genome files, the same model constants
//! and readings (validated by the same code, so errors carry the CLI's messages), and the
//! same lane pool as a study, so an evaluation from Python gives the bits of the CLI's trial
//! of the same genome and PNN weights key. Every error is a Python exception; the work runs
//! with the GIL released.

use gaswalk::commands::report::ReportPlan;
use gaswalk::commands::study::{SettingsGiven, StudyPlan};
use gaswalk::config::{ModelInput, SettingValue};
use gaswalk::encoding::Encoding;
use gaswalk::evaluate::evaluate;
use gaswalk::evolution::trial::Ending;
use gaswalk::genome::gene::Kind;
use gaswalk::genome::types::NetType;
use gaswalk::genome::{types, Genome};
use gaswalk::kernels::biped::model::{PARAMS, PRESETS};
use gaswalk::phenotype::{decode, Phenotype};
use gaswalk::readings::{Readings, KEYS as READING_KEYS};
use gaswalk::records::genome_file::{open_genome, parse_genome_file, GenomeFile, Given};
use gaswalk::replay::FileReplay;
use gaswalk::rng::WeightsKey;
use gaswalk::settings::EvalSettings;
use gaswalk::settings::{Grid, SettingsInput};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeWarning, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// The study-config keys an evaluation takes besides the model: the fall height, the GasNet
/// input reading, the evaluation protocol ("paper" or "varied") and the nine readings of
/// `gaswalk::readings`.
fn is_reading_key(k: &str) -> bool {
    k == "gasnet_input" || k == "fall" || k == "evaluation" || READING_KEYS.contains(&k)
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn net_type(id: &str) -> PyResult<&'static NetType> {
    types::find(id).map_err(value_error)
}

/// A Python scalar as a setting's value (the library checks it as it checks a config's).
fn setting_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<SettingValue> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Ok(SettingValue::Bool(v.extract()?));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(SettingValue::Int(i));
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(SettingValue::Float(f));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(SettingValue::Text(s.extract::<String>()?));
    }
    Err(PyTypeError::new_err(format!(
        "{key}: expected a number or a string, got {}",
        v.get_type().name()?
    )))
}

/// The `model` argument: None (the default body), a preset's name, or a dict of constants
/// (with an optional "preset" key), as the `[model]` table of a config file.
fn model_input(model: Option<&Bound<'_, PyAny>>) -> PyResult<Option<ModelInput>> {
    let Some(m) = model else { return Ok(None) };
    if m.is_none() {
        return Ok(None);
    }
    if let Ok(s) = m.cast::<PyString>() {
        return Ok(Some(ModelInput {
            preset: Some(SettingValue::Text(s.extract::<String>()?)),
            constants: Vec::new(),
        }));
    }
    if let Ok(d) = m.cast::<PyDict>() {
        let mut input = ModelInput::default();
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err("model: keys must be strings"))?;
            let x = setting_value(&x, &k)?;
            if k == "preset" {
                input.preset = Some(x);
            } else {
                input.constants.push((k, x));
            }
        }
        return Ok(Some(input));
    }
    Err(PyTypeError::new_err(format!(
        "model: expected None, a preset name or a dict of constants, got {}",
        m.get_type().name()?
    )))
}

/// Evaluation settings from the Python arguments, through the library's settings builder
/// (`gaswalk::settings::SettingsInput`): the CLI's checks and messages (prefixed `ctx`).
fn eval_settings(
    ctx: &str,
    model: Option<&Bound<'_, PyAny>>,
    trial_steps: Option<u64>,
    lane_width: Option<u64>,
    readings: Option<&Bound<'_, PyDict>>,
) -> PyResult<EvalSettings> {
    let mut input = SettingsInput {
        model: model_input(model)?,
        trial_steps,
        lane_width,
        ..SettingsInput::default()
    };
    if let Some(kw) = readings {
        for (k, v) in kw.iter() {
            let k: String = k.extract()?;
            if !is_reading_key(&k) {
                return Err(PyTypeError::new_err(format!(
                    "{ctx}: unexpected keyword argument `{k}` (the readings are gasnet_input, fall, evaluation, {})",
                    READING_KEYS.join(", ")
                )));
            }
            let text = match setting_value(&v, &k)? {
                SettingValue::Text(t) => t,
                other => {
                    return Err(value_error(format!(
                        "{ctx}: {k} must be a string, got {other}"
                    )))
                }
            };
            match k.as_str() {
                "gasnet_input" => input.gasnet_input = Some(text),
                "fall" => input.fall = Some(text),
                "evaluation" => input.evaluation = Some(text),
                _ => input.readings.push((k, text)),
            }
        }
    }
    Ok(input.build(ctx).map_err(value_error)?.eval)
}

/// A weights key from "SEED:EVALUATION" or a (seed, evaluation) pair.
fn weights_key(v: &Bound<'_, PyAny>) -> PyResult<WeightsKey> {
    if let Ok(s) = v.cast::<PyString>() {
        let s: String = s.extract()?;
        let s = s.as_str();
        return WeightsKey::parse(s).ok_or_else(|| {
            value_error(format!(
                "weights key must be SEED:EVALUATION (two whole numbers), got `{s}`"
            ))
        });
    }
    match v.extract::<Vec<u64>>() {
        Ok(p) if p.len() == 2 => Ok(WeightsKey {
            seed: p[0],
            evaluation: p[1],
        }),
        _ => Err(PyTypeError::new_err(format!(
            "weights key must be \"SEED:EVALUATION\" or a (seed, evaluation) pair of non-negative integers, got {}",
            v.repr()?
        ))),
    }
}

/// A genome: a network type and its genes, as the CLI's genome files hold them.
#[pyclass(name = "Genome", module = "gaswalk", frozen)]
#[derive(Clone)]
struct PyGenome {
    genome: Genome,
    /// The file it came from, with its record (fitness, weights key, settings) if any: the
    /// library's one reading of genome files (gaswalk::records::genome_file).
    file: GenomeFile,
}

impl PyGenome {
    fn of(file: GenomeFile) -> PyGenome {
        PyGenome {
            genome: file.genome.clone(),
            file,
        }
    }
    fn bare(genome: Genome) -> PyGenome {
        PyGenome::of(GenomeFile::bare(genome))
    }
}

#[pymethods]
impl PyGenome {
    /// Parse a genome file's text (a bare genome, or a result record such as peak.json with
    /// its weights key), or the same as a dict.
    #[staticmethod]
    fn from_json(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<PyGenome> {
        let text: String = if let Ok(s) = source.cast::<PyString>() {
            s.extract::<String>()?
        } else if source.is_instance_of::<PyDict>() {
            py.import("json")?
                .call_method1("dumps", (source,))?
                .extract()?
        } else {
            return Err(PyTypeError::new_err(
                "Genome.from_json takes the JSON text (str) or a dict",
            ));
        };
        Ok(PyGenome::of(
            parse_genome_file(&text, "genome", None).map_err(value_error)?,
        ))
    }

    /// Read a genome file (a bare genome, peak.json or final_best.json).
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<PyGenome> {
        Ok(PyGenome::of(open_genome(&path).map_err(value_error)?))
    }

    /// The genome as the CLI writes it (`gaswalk random-genome`), JSON text.
    fn to_json(&self) -> String {
        gaswalk::records::pretty(&self.genome.to_json())
    }

    /// Write the genome file atomically (a temporary file renamed into place).
    fn save(&self, path: std::path::PathBuf) -> PyResult<()> {
        gaswalk::files::write_atomic(&path, self.to_json().as_bytes()).map_err(value_error)
    }

    /// The network type's id, e.g. "6R".
    #[getter(r#type)]
    fn type_id(&self) -> &'static str {
        self.genome.net.id
    }

    /// The (seed, evaluation) key recorded with the genome, or None.
    #[getter]
    fn weights_key(&self) -> Option<(u64, u64)> {
        self.file
            .record
            .as_ref()
            .map(|r| (r.champion.seed, r.champion.evaluation))
    }

    /// The fitness recorded with it (a peak.json / final_best.json), or None.
    #[getter]
    fn recorded_fitness(&self) -> Option<f64> {
        self.file.record.as_ref().map(|r| r.champion.fitness)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyGenome>()
            .is_ok_and(|o| o.get().genome == self.genome)
    }

    fn __repr__(&self) -> String {
        format!(
            "<gaswalk.Genome {} ({} nodes, hash {:016x})>",
            self.genome.net.id,
            self.genome.net.cells,
            self.genome.hash()
        )
    }
}

/// The most genomes one call of `random_genomes` draws (the 32-cell types' genomes take a few
/// kB each: ten million is tens of GB).
const MAX_RANDOM_GENOMES: usize = 10_000_000;

/// Genomes of `type` as the GA draws its initial population: genome i of run `seed` from
/// its own random stream, for i = first, first + 1, ... (first = 0, n = 100: the initial
/// population of GA run `seed`). Readings (e.g. tau_exponents="with_6") as keywords.
#[pyfunction]
#[pyo3(signature = (r#type, n, seed, first = 0, **readings))]
fn random_genomes(
    r#type: &str,
    n: usize,
    seed: u64,
    first: u64,
    readings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<PyGenome>> {
    let eval = eval_settings("gaswalk.random_genomes", None, None, None, readings)?;
    let net = types::under(net_type(r#type)?, &eval.readings);
    // a count that cannot be held raises instead of aborting the interpreter on allocation
    if n > MAX_RANDOM_GENOMES {
        return Err(value_error(format!(
            "gaswalk.random_genomes: n must be at most {MAX_RANDOM_GENOMES}, got {n}"
        )));
    }
    if first.checked_add(n as u64).is_none() {
        return Err(value_error(format!(
            "gaswalk.random_genomes: first + n must be below 2^64, got first {first} and n {n}"
        )));
    }
    Ok((first..first + n as u64)
        .map(|i| PyGenome::bare(Genome::initial(net, seed, i, &eval.readings)))
        .collect())
}

/// The flat encoding of one network type on the box of its genes' ranges (docs/model.md
/// section 3, "Flat encoding"): `decode(encode(g)) == g` exactly; discrete genes are bins
/// of width 1.
#[pyclass(name = "Encoding", module = "gaswalk", frozen)]
struct PyEncoding {
    enc: Encoding,
}

impl PyEncoding {
    fn decode_row(&self, x: &[f64]) -> PyResult<Genome> {
        self.enc.decode(x).map_err(value_error)
    }
}

#[pymethods]
impl PyEncoding {
    #[new]
    #[pyo3(signature = (r#type, hybrid_genes = "compact"))]
    fn new(r#type: &str, hybrid_genes: &str) -> PyResult<PyEncoding> {
        let mut readings = Readings::default();
        readings
            .set("hybrid_genes", hybrid_genes, "gaswalk.Encoding")
            .map_err(value_error)?;
        Ok(PyEncoding {
            enc: Encoding::new(types::under(net_type(r#type)?, &readings)),
        })
    }
    #[getter(r#type)]
    fn type_id(&self) -> &'static str {
        self.enc.net.id
    }
    /// Number of coordinates.
    #[getter]
    fn dim(&self) -> usize {
        self.enc.dim()
    }
    /// Lower end of each coordinate.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.enc.coordinates.iter().map(|c| c.lower))
    }
    /// Upper end of each coordinate.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.enc.coordinates.iter().map(|c| c.upper))
    }
    /// Each coordinate's name, e.g. "node3.weights[5]".
    #[getter]
    fn names(&self) -> Vec<String> {
        self.enc
            .coordinates
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }
    /// True where a coordinate is a discrete gene's bins.
    #[getter]
    fn discrete<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_iter(py, self.enc.coordinates.iter().map(|c| c.bins.is_some()))
    }
    /// False where a coordinate's gene has no effect on the network.
    #[getter]
    fn expressed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_iter(py, self.enc.coordinates.iter().map(|c| c.expressed))
    }
    /// The genome as a point of the box.
    fn encode<'py>(
        &self,
        py: Python<'py>,
        genome: &Bound<'py, PyGenome>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.enc.encode(&genome.get().genome).map_err(value_error)?;
        Ok(PyArray1::from_vec(py, x))
    }
    /// The genome at point x (any finite point: clamped, wrapped, binned).
    fn decode(&self, x: PyReadonlyArray1<'_, f64>) -> PyResult<PyGenome> {
        let x = x.as_array();
        let v: Vec<f64> = x.iter().copied().collect();
        Ok(PyGenome::bare(self.decode_row(&v)?))
    }
    /// One genome per row of an (n, dim) array.
    fn decode_many(&self, x: PyReadonlyArray2<'_, f64>) -> PyResult<Vec<PyGenome>> {
        rows(&x)
            .iter()
            .map(|r| Ok(PyGenome::bare(self.decode_row(r)?)))
            .collect()
    }
    fn __repr__(&self) -> String {
        format!(
            "<gaswalk.Encoding {} ({} coordinates)>",
            self.enc.net.id,
            self.enc.dim()
        )
    }
}

fn rows(x: &PyReadonlyArray2<'_, f64>) -> Vec<Vec<f64>> {
    x.as_array()
        .rows()
        .into_iter()
        .map(|r| r.iter().copied().collect())
        .collect()
}

/// Batched evaluation of one network type's genomes: the study's lane pool (SIMD lanes,
/// both cores), the same bits as the CLI's trial of each genome.
#[pyclass(name = "Evaluator", module = "gaswalk", frozen)]
struct PyEvaluator {
    net: &'static NetType,
    eval: EvalSettings,
    enc: Encoding,
    pool: Option<Arc<rayon::ThreadPool>>,
}

#[pymethods]
impl PyEvaluator {
    /// `model`: None, a preset name or a dict of constants (as `[model]` in a config);
    /// `threads`: worker threads (default: rayon's, one per core); `**readings`: the
    /// study config's reading keys (fall, gasnet_input, pnn_signs, ...).
    #[new]
    #[pyo3(signature = (r#type, model = None, trial_steps = 800, lane_width = None, threads = None, **readings))]
    fn new(
        r#type: &str,
        model: Option<&Bound<'_, PyAny>>,
        trial_steps: u64,
        lane_width: Option<u64>,
        threads: Option<usize>,
        readings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyEvaluator> {
        let eval = eval_settings(
            "gaswalk.Evaluator",
            model,
            Some(trial_steps),
            lane_width,
            readings,
        )?;
        let net = types::under(net_type(r#type)?, &eval.readings);
        let pool = match threads {
            None => None,
            Some(0) => return Err(value_error("threads must be at least 1")),
            Some(n) => Some(Arc::new(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(value_error)?,
            )),
        };
        Ok(PyEvaluator {
            net,
            eval,
            enc: Encoding::new(net),
            pool,
        })
    }

    #[getter(r#type)]
    fn type_id(&self) -> &'static str {
        self.net.id
    }
    #[getter]
    fn trial_steps(&self) -> usize {
        self.eval.steps
    }
    #[getter]
    fn lane_width(&self) -> usize {
        self.eval.lane_width
    }
    /// The flat encoding of this evaluator's type (what an array passed to evaluate means).
    #[getter]
    fn encoding(&self) -> PyEncoding {
        PyEncoding {
            enc: self.enc.clone(),
        }
    }
    /// The model constants the trials use, by name (as `gaswalk.model()`).
    #[getter]
    fn model<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        model_dict(py, &self.eval.model)
    }

    /// Fitness (m) of each genome: a list of Genome or an (n, dim) array of the flat
    /// encoding. `weights_keys` (3R, 4R): one key for all, or one per genome; default: the
    /// key recorded with a genome, else 0:0, as `gaswalk replay`. With `details=True` a
    /// dict of arrays: fitness, t_end (s), steps (network steps run), ending (of the worst
    /// trial), trials (an (n, trials) array of every trial's fitness: one column, or five
    /// under evaluation="varied", in the order of `trial_names`) and worst_trial.
    #[pyo3(signature = (genomes, weights_keys = None, details = false))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        genomes: &Bound<'py, PyAny>,
        weights_keys: Option<&Bound<'py, PyAny>>,
        details: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let batch = self.batch_of(genomes)?;
        let keys = self.keys_for(batch.len(), || batch.recorded(), weights_keys)?;
        let (net, eval, enc) = (self.net, &self.eval, &self.enc);
        // decoding, too, runs without the GIL and on every core: the genomes are borrowed
        // from frozen Python objects (immutable; `batch` holds a reference to each until the
        // call returns) or copied rows of the array
        let (genomes, rows): (Vec<&Genome>, &[Vec<f64>]) = match &batch {
            Batch::Genomes(list) => (list.iter().map(|g| &g.get().genome).collect(), &[]),
            Batch::Rows(r) => (Vec::new(), r),
        };
        let run = || -> Result<Vec<gaswalk::evolution::trial::Outcome>, String> {
            let phenotypes: Vec<Phenotype> = if rows.is_empty() {
                genomes
                    .par_iter()
                    .zip(&keys)
                    .map(|(g, k)| decode(g, &eval.readings, *k))
                    .collect()
            } else {
                // one pass per row: the flat point to its genome to its phenotype
                let results: Vec<Result<Phenotype, String>> = rows
                    .par_iter()
                    .zip(&keys)
                    .map(|(r, k)| enc.decode(r).map(|g| decode(&g, &eval.readings, *k)))
                    .collect();
                // the first bad row in order, whatever the threads did
                results
                    .into_iter()
                    .enumerate()
                    .map(|(i, r)| r.map_err(|e| format!("row {i}: {e}")))
                    .collect::<Result<_, _>>()?
            };
            Ok(evaluate(net, &phenotypes, eval).0)
        };
        let outcomes = py
            .detach(|| match &self.pool {
                Some(p) => p.install(run),
                None => run(),
            })
            .map_err(value_error)?;
        let exploded = outcomes
            .iter()
            .filter(|o| o.ending == Ending::Exploded)
            .count();
        if exploded > 0 {
            let msg = format!(
                "{exploded} of {} trials blew up (non-finite or exploding physics): fitness 0 (docs/model.md section 4)",
                outcomes.len()
            );
            let category = py.get_type::<PyRuntimeWarning>();
            PyErr::warn(py, &category, &std::ffi::CString::new(msg).unwrap(), 1)?;
        }
        let fitness = PyArray1::from_iter(py, outcomes.iter().map(|o| o.fitness as f32));
        if !details {
            return Ok(fitness.into_any());
        }
        let d = PyDict::new(py);
        d.set_item("fitness", fitness)?;
        d.set_item(
            "t_end",
            PyArray1::from_iter(py, outcomes.iter().map(|o| o.t_end)),
        )?;
        d.set_item(
            "steps",
            PyArray1::from_iter(py, outcomes.iter().map(|o| o.steps as i64)),
        )?;
        let endings: Vec<&str> = outcomes.iter().map(|o| o.ending.name()).collect();
        d.set_item("ending", endings)?;
        let per_trial = eval.trials_per_evaluation();
        let trials: Vec<Vec<f64>> = outcomes
            .iter()
            .map(|o| o.trials.fitness[..per_trial].to_vec())
            .collect();
        d.set_item(
            "trials",
            numpy::PyArray2::from_vec2(py, &trials).map_err(value_error)?,
        )?;
        d.set_item(
            "worst_trial",
            PyArray1::from_iter(py, outcomes.iter().map(|o| o.trials.worst as i64)),
        )?;
        let names: Vec<&str> = eval.evaluation.trials().iter().map(|t| t.name).collect();
        d.set_item("trial_names", names)?;
        Ok(d.into_any())
    }

    fn __repr__(&self) -> String {
        format!(
            "<gaswalk.Evaluator {} ({} steps, lane width {})>",
            self.net.id, self.eval.steps, self.eval.lane_width
        )
    }
}

impl PyEvaluator {
    /// The genomes of an evaluate call: borrowed Genome objects, or the rows of an array.
    fn batch_of<'py>(&self, genomes: &Bound<'py, PyAny>) -> PyResult<Batch<'py>> {
        if let Ok(x) = genomes.extract::<PyReadonlyArray2<'_, f64>>() {
            let rows = rows(&x);
            if let Some(r) = rows.first().filter(|r| r.len() != self.enc.dim()) {
                return Err(value_error(format!(
                    "type {} has {} coordinates, got an array of {} columns",
                    self.net.id,
                    self.enc.dim(),
                    r.len()
                )));
            }
            return Ok(Batch::Rows(rows));
        }
        let Ok(seq) = genomes.cast::<PyList>() else {
            return Err(PyTypeError::new_err(format!(
                "evaluate takes a list of gaswalk.Genome or a 2-D float64 array of shape (n, {}), got {}",
                self.enc.dim(),
                genomes.get_type().name()?
            )));
        };
        let mut list = Vec::with_capacity(seq.len());
        for (i, item) in seq.iter().enumerate() {
            let g = item
                .cast_into::<PyGenome>()
                .map_err(|_| PyTypeError::new_err(format!("genome {i}: not a gaswalk.Genome")))?;
            let net = g.get().genome.net;
            if net != self.net {
                return Err(value_error(format!(
                    "genome {i} is of type {}, the evaluator is for {}",
                    net.id, self.net.id
                )));
            }
            list.push(g);
        }
        Ok(Batch::Genomes(list))
    }

    /// One key per genome: as given (one for all, or one each), else recorded, else 0:0.
    fn keys_for(
        &self,
        n: usize,
        recorded: impl FnOnce() -> PyResult<Vec<WeightsKey>>,
        given: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<WeightsKey>> {
        let Some(given) = given.filter(|g| !g.is_none()) else {
            return recorded();
        };
        if let Ok(k) = weights_key(given) {
            return Ok(vec![k; n]);
        }
        let keys: Vec<WeightsKey> = given
            .try_iter()
            .map_err(|_| {
                PyTypeError::new_err("weights_keys: one key, or a sequence of one key per genome")
            })?
            .map(|k| weights_key(&k?))
            .collect::<PyResult<_>>()?;
        if keys.len() != n {
            return Err(value_error(format!(
                "weights_keys: {} keys for {n} genomes",
                keys.len()
            )));
        }
        Ok(keys)
    }
}

/// The genomes of one evaluate call.
enum Batch<'py> {
    /// The caller's Genome objects (held, so that none is freed while the GIL is released).
    Genomes(Vec<Bound<'py, PyGenome>>),
    /// Rows of the flat encoding, decoded without the GIL.
    Rows(Vec<Vec<f64>>),
}

impl Batch<'_> {
    fn len(&self) -> usize {
        match self {
            Batch::Genomes(l) => l.len(),
            Batch::Rows(r) => r.len(),
        }
    }
    /// Each genome's own key (recorded, else 0:0); a 3R/4R record without its key raises.
    fn recorded(&self) -> PyResult<Vec<WeightsKey>> {
        match self {
            Batch::Genomes(l) => l
                .iter()
                .map(|g| g.get().file.weights_key(None).map_err(value_error))
                .collect(),
            Batch::Rows(r) => Ok(vec![gaswalk::records::genome_file::NO_KEY; r.len()]),
        }
    }
}

fn model_dict<'py>(
    py: Python<'py>,
    m: &gaswalk::kernels::biped::model::BipedModel,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for p in PARAMS {
        d.set_item(p.name, m.get(p.name))?;
    }
    Ok(d)
}

/// The model constants (in the units of docs/model.md) of a preset (default: the default
/// body) with overrides by keyword, validated as a config's `[model]` table.
#[pyfunction]
#[pyo3(signature = (preset = None, **overrides))]
fn model<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let table = PyDict::new(py);
    if let Some(p) = preset {
        table.set_item("preset", p)?;
    }
    if let Some(o) = overrides {
        table.update(o.as_mapping())?;
    }
    let eval = eval_settings("gaswalk.model", Some(table.as_any()), None, None, None)?;
    model_dict(py, &eval.model)
}

/// The model presets: name, description and the constants each sets.
#[pyfunction]
fn presets<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for p in PRESETS {
        let d = PyDict::new(py);
        d.set_item("name", p.name)?;
        d.set_item("doc", p.doc)?;
        let c = PyDict::new(py);
        for (k, v) in p.constants {
            c.set_item(*k, *v)?;
        }
        d.set_item("constants", c)?;
        out.append(d)?;
    }
    Ok(out)
}

/// The model constants' documentation: name, unit, description, accepted range.
#[pyfunction]
fn model_constants<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for p in PARAMS {
        let d = PyDict::new(py);
        d.set_item("name", p.name)?;
        d.set_item("unit", p.unit)?;
        d.set_item("doc", p.doc)?;
        d.set_item("range", p.range)?;
        out.append(d)?;
    }
    Ok(out)
}

/// The network types in Table 1 order, each with its gene layout.
#[pyfunction]
fn types_<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for t in types::all() {
        let d = PyDict::new(py);
        d.set_item("id", t.id)?;
        d.set_item("name", t.name)?;
        d.set_item("layout", format!("{:?}", t.layout))?;
        d.set_item("cells", t.cells)?;
        d.set_item("genes_per_node", t.genes_per_node())?;
        d.set_item("paper_genes_per_node", t.paper_genes)?; // None: not in the paper
        d.set_item("dim", Encoding::new(t).dim())?;
        d.set_item("note", t.note)?;
        let genes = PyList::empty(py);
        for g in &t.genes {
            let gd = PyDict::new(py);
            gd.set_item("name", g.name)?;
            gd.set_item("expressed", g.expressed)?;
            gd.set_item("doc", g.doc)?;
            match &g.kind {
                Kind::Real { lo, hi, .. } => {
                    gd.set_item("kind", "real")?;
                    gd.set_item("range", (*lo, *hi))?;
                }
                Kind::Angle => {
                    gd.set_item("kind", "angle")?;
                    gd.set_item("range", (0.0, std::f64::consts::TAU))?;
                }
                Kind::Ordered { values } => {
                    gd.set_item("kind", "ordered")?;
                    gd.set_item("values", values.to_vec())?;
                }
                Kind::Nominal { labels } => {
                    gd.set_item("kind", "nominal")?;
                    gd.set_item("labels", labels.to_vec())?;
                }
                Kind::TimeConstant => {
                    gd.set_item("kind", "time_constant")?;
                    gd.set_item("f_range", (-10, 10))?;
                    gd.set_item("r_range", (0.0, 1.0))?;
                }
                Kind::Weights { lo, hi } => {
                    gd.set_item("kind", "weights")?;
                    gd.set_item("range", (*lo, *hi))?;
                    gd.set_item("count", t.cells)?;
                }
            }
            genes.append(gd)?;
        }
        d.set_item("genes", genes)?;
        out.append(d)?;
    }
    Ok(out)
}

/// Replay one genome's trial, sampled every network step, as `gaswalk replay` does:
/// a dict of numpy arrays (t, the 7 coordinates and their rates, feet, contacts, rest
/// angles, energy, status) and the trial's fitness and ending. Ends where the trial ended
/// unless `seconds` asks for more (then `trial_end` marks the sample where it ended).
/// `trace=True` adds `trace`: after every network step each node's output, gas, gain and
/// adaptive weights where the type has them (trace.csv's columns, docs/outputs.md).
#[pyfunction]
#[pyo3(signature = (genome, model = None, trial_steps = None, weights_key = None, seconds = None, trial = None, trace = false, **readings))]
#[allow(clippy::too_many_arguments)]
fn replay<'py>(
    py: Python<'py>,
    genome: &Bound<'py, PyGenome>,
    model: Option<&Bound<'py, PyAny>>,
    trial_steps: Option<u64>,
    weights_key: Option<&Bound<'py, PyAny>>,
    seconds: Option<f64>,
    trial: Option<String>,
    trace: bool,
    readings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    // the record's own settings unless any are given (as `gaswalk replay` without --config)
    let given_any = model.is_some_and(|m| !m.is_none())
        || trial_steps.is_some()
        || readings.is_some_and(|r| !r.is_empty());
    let settings = if given_any {
        Some((
            eval_settings("gaswalk.replay", model, trial_steps, None, readings)?,
            "the settings given to gaswalk.replay".to_string(),
        ))
    } else {
        None
    };
    let g = genome.get();
    let key = match weights_key.filter(|k| !k.is_none()) {
        Some(k) => Some(self::weights_key(k)?),
        None => None,
    };
    let ev = g
        .file
        .evaluation(Given {
            settings,
            weights_key: key,
        })
        .map_err(value_error)?;
    let (key, eval) = (ev.key, &ev.eval);
    let source = g.file.source.clone();
    let played = py
        .detach(|| FileReplay::run(&ev, &source, seconds, "seconds", trial.as_deref()))
        .map_err(value_error)?;
    let (rep, samples) = (&played.replay, played.samples());
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&gaswalk::simulate::Sample) -> f64| {
        PyArray1::from_iter(py, samples.iter().map(f))
    };
    d.set_item("t", col(&|s| s.t))?;
    let names = gaswalk::simulate::CSV_HEADER.split(',').collect::<Vec<_>>();
    // the CSV's coordinate columns: x, z, pitch, hip_l, hip_r, knee_l, knee_r, then rates
    for (j, name) in names[2..9].iter().enumerate() {
        d.set_item(*name, col(&|s| s.q[j]))?;
    }
    for (j, name) in names[9..16].iter().enumerate() {
        d.set_item(*name, col(&|s| s.qd[j]))?;
    }
    for (j, name) in names[16..20].iter().enumerate() {
        d.set_item(*name, col(&|s| s.foot[j]))?;
    }
    d.set_item("contact_l", col(&|s| s.contact[0]))?;
    d.set_item("contact_r", col(&|s| s.contact[1]))?;
    for (j, name) in ["rest_hip_l", "rest_hip_r", "rest_knee_l", "rest_knee_r"]
        .iter()
        .enumerate()
    {
        d.set_item(*name, col(&|s| s.rest[j]))?;
    }
    d.set_item("energy", col(&|s| s.energy))?;
    d.set_item("status", col(&|s| s.status))?;
    // the evaluation's fitness (under variation the worst trial's); the samples, ending and
    // duration are the shown trial's
    d.set_item("fitness", played.fitness())?;
    d.set_item("trials", played.trials.each.clone())?;
    d.set_item("worst_trial", played.trials.each[played.trials.worst].0)?;
    d.set_item("shown_trial", played.trials.each[played.shown].0)?;
    d.set_item("trial_fitness", rep.fitness)?;
    d.set_item("ending", rep.ending())?;
    d.set_item("duration_s", rep.duration(eval))?;
    d.set_item("settings_from", ev.settings_from.describe())?;
    d.set_item(
        "recorded_fitness",
        g.file.record.as_ref().map(|r| r.champion.fitness),
    )?;
    d.set_item("trial_end", rep.end())?;
    d.set_item("weights_key", (key.seed, key.evaluation))?;
    if trace {
        // what the network did, column by column as `gaswalk replay --trace` writes trace.csv
        let traced = py
            .detach(|| gaswalk::trace::trace_of(&ev, &played))
            .map_err(value_error)?;
        let t = PyDict::new(py);
        for (name, values) in traced.column_values() {
            t.set_item(name, PyArray1::from_vec(py, values))?;
        }
        d.set_item("trace", t)?;
    }
    Ok(d)
}

/// The settings a study, a run or a sweep is given from Python: a config file and the
/// command line's overrides, checked as `gaswalk study` checks them.
fn settings_given(
    config: Option<PathBuf>,
    generations: Option<u64>,
    batching: Option<String>,
    lane_width: Option<usize>,
) -> SettingsGiven {
    SettingsGiven {
        config,
        generations,
        batching,
        lane_width,
    }
}

/// Run a study (types x seeds) into `out`, as `gaswalk study` does: the same plan, the same
/// files byte for byte; finished runs are kept, interrupted ones resume. Returns the
/// closing line. `shard=(k, n)` takes shard k of n.
#[pyfunction]
#[pyo3(signature = (out, types = "all".to_string(), seeds = "0-9".to_string(), config = None, generations = None, batching = None, lane_width = None, force = false, shard = None))]
#[allow(clippy::too_many_arguments)]
fn study(
    py: Python<'_>,
    out: PathBuf,
    types: String,
    seeds: String,
    config: Option<PathBuf>,
    generations: Option<u64>,
    batching: Option<String>,
    lane_width: Option<usize>,
    force: bool,
    shard: Option<(usize, usize)>,
) -> PyResult<String> {
    let s = settings_given(config, generations, batching, lane_width)
        .settings()
        .map_err(value_error)?;
    if let Some((k, n)) = shard {
        gaswalk::settings::parse_shard(&format!("{k}/{n}")).map_err(value_error)?;
    }
    let grid = Grid::parse(&types, &seeds).map_err(value_error)?;
    let plan = StudyPlan::new(&grid, shard, &s, &out, force);
    let summary = py.detach(|| plan.run()).map_err(value_error)?;
    Ok(plan.closing(&summary))
}

/// One evolutionary run, as `gaswalk evolve` does (default folder runs/<type>/seed<seed>).
#[pyfunction]
#[pyo3(signature = (net_type, seed = 0, out = None, config = None, generations = None, batching = None, lane_width = None, force = false))]
#[allow(clippy::too_many_arguments)]
fn evolve(
    py: Python<'_>,
    net_type: &str,
    seed: u64,
    out: Option<PathBuf>,
    config: Option<PathBuf>,
    generations: Option<u64>,
    batching: Option<String>,
    lane_width: Option<usize>,
    force: bool,
) -> PyResult<String> {
    let net = crate::net_type(net_type)?;
    let s = settings_given(config, generations, batching, lane_width)
        .settings()
        .map_err(value_error)?;
    let plan = StudyPlan::single(net, seed, &s, out, force);
    let summary = py.detach(|| plan.run()).map_err(value_error)?;
    Ok(plan.closing(&summary))
}

/// The report of a results folder (a study's, or a sweep's), as `gaswalk report` does;
/// returns the path of report.md (sweep.md for a sweep).
#[pyfunction]
#[pyo3(signature = (results, out = None, figures = true, compare = None, allow_mixed = false))]
fn report(
    py: Python<'_>,
    results: PathBuf,
    out: Option<PathBuf>,
    figures: bool,
    compare: Option<PathBuf>,
    allow_mixed: bool,
) -> PyResult<PathBuf> {
    let plan =
        ReportPlan::new(&results, out, figures, compare, allow_mixed).map_err(value_error)?;
    py.detach(|| plan.run()).map_err(value_error)
}

#[pymodule]
fn _gaswalk(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGenome>()?;
    m.add_class::<PyEncoding>()?;
    m.add_class::<PyEvaluator>()?;
    m.add_function(wrap_pyfunction!(types_, m)?)?;
    m.add_function(wrap_pyfunction!(model, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(model_constants, m)?)?;
    m.add_function(wrap_pyfunction!(random_genomes, m)?)?;
    m.add_function(wrap_pyfunction!(replay, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(evolve, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
