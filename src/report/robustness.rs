//! The robustness census (docs/model.md section 10, "Robustness"): every run's champion (its
//! peak genome) replayed under small changes of the simulation, one at a time, and the
//! extended trial behind the paper's claim that "the evolved GasNets discovered more stable
//! gaits (that continued if the trial period was extended)".

use crate::records::champion::Champion;
use crate::replay::replay;
use crate::settings::EvalSettings;

/// The changes, in order: the first five are small changes of the physics (the fraction kept
/// is the worst of them); the last extends the trial to 40 s.
pub const CHANGES: [&str; 6] = [
    "dt 0.5 ms",
    "friction 0.7",
    "friction 0.9",
    "ground x2",
    "ground x0.5",
    "trial 40 s",
];
/// Column names of robustness.csv, one per change.
pub const COLUMNS: [&str; 6] = [
    "dt_0.5ms_m",
    "friction_0.7_m",
    "friction_0.9_m",
    "ground_x2_m",
    "ground_x0.5_m",
    "trial_40s_m",
];
/// A champion is robust when it keeps at least this fraction of its fitness under every
/// small change.
pub const ROBUST: f64 = 0.8;
/// The GasNet types of the extended-trial statement: the types Table 1 names GasNets (the
/// conventional and the fully recurrent ones; the CTRNN/GasNet hybrids are not).
pub const GASNETS: [&str; 5] = ["6R", "7R", "10I", "11I", "12I"];

/// One champion under the changes.
#[derive(Clone, Debug, PartialEq)]
pub struct Robustness {
    /// m: its fitness in the run's own trial.
    pub fitness: f64,
    /// m: its fitness under each change of [`CHANGES`] (NaN where the body refuses the change).
    pub changed: [f64; 6],
    /// The worst of the first five ratios changed / fitness, floored at 0; `None` when the
    /// fitness is not positive (a fraction of nothing).
    pub kept: Option<f64>,
    /// Upright at the end of its own trial, and of the 40 s trial.
    pub upright: bool,
    pub upright_extended: bool,
}

impl Robustness {
    pub fn robust(&self) -> bool {
        self.kept.is_some_and(|k| k >= ROBUST)
    }
}

/// The settings of change `k` of [`CHANGES`] applied to `eval`, or `None` where the body
/// refuses it (a damping above the bound of the new step, say).
fn changed(eval: &EvalSettings, k: usize) -> Option<EvalSettings> {
    let mut e = eval.clone();
    let mut set = |name: &str, v: f64| e.model.set(name, v).ok();
    let ground = eval.model.get("ground_stiffness")?;
    match k {
        0 => set("dt", 0.0005)?,
        1 => set("friction_mu", 0.7)?,
        2 => set("friction_mu", 0.9)?,
        3 => set("ground_stiffness", 2.0 * ground)?,
        4 => set("ground_stiffness", 0.5 * ground)?,
        _ => e.steps = 2 * eval.steps,
    }
    e.model.validate().ok()?;
    Some(e)
}

/// Replay `c` under every change (the run's own trial's fitness and ending given).
pub fn census(c: &Champion, eval: &EvalSettings, fitness: f64, upright: bool) -> Robustness {
    let mut out = [f64::NAN; 6];
    let mut upright_extended = false;
    for (k, slot) in out.iter_mut().enumerate() {
        let Some(e) = changed(eval, k) else { continue };
        let rep = replay(&c.genome, c.weights_key(), &e, e.steps);
        *slot = rep.fitness;
        if k == 5 {
            upright_extended = rep.ended_at.is_none();
        }
    }
    let kept = (fitness > 0.0).then(|| {
        out[..5]
            .iter()
            .map(|f| {
                if f.is_finite() {
                    (f / fitness).max(0.0)
                } else {
                    0.0
                }
            })
            .fold(f64::INFINITY, f64::min)
    });
    Robustness {
        fitness,
        changed: out,
        kept,
        upright,
        upright_extended,
    }
}

/// The extended-trial statement's verdict and evidence (criterion: docs/model.md section 10):
/// `runs` gives (type id, robustness) of every run.
pub fn extended_statement(runs: &[(&str, &Robustness)]) -> (Option<bool>, String) {
    let upright = |gas: bool| -> (usize, usize) {
        let up: Vec<&&Robustness> = runs
            .iter()
            .filter(|(id, r)| GASNETS.contains(id) == gas && r.upright)
            .map(|(_, r)| r)
            .collect();
        (up.len(), up.iter().filter(|r| r.upright_extended).count())
    };
    let (g20, g40) = upright(true);
    let (o20, o40) = upright(false);
    let frac = |a: usize, b: usize| {
        if b == 0 {
            f64::NAN
        } else {
            a as f64 / b as f64
        }
    };
    let evidence = format!(
        "GasNet champions (6R, 7R, 10I, 11I, 12I) upright at 20 s: {g20}, of which upright at 40 s: {g40}; other types' champions upright at 20 s: {o20}, of which upright at 40 s: {o40}"
    );
    if g20 == 0 {
        return (None, evidence);
    }
    let (fg, fo) = (frac(g40, g20), frac(o40, o20));
    let holds = fg >= 0.5 && (o20 == 0 || fg >= fo);
    (Some(holds), evidence)
}

/// Median of some values (NaN for none).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
