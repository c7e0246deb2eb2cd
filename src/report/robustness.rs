//! The robustness census (docs/model.md section 10, "Robustness"): every run's champion (its
//! peak genome) replayed under small changes of the simulation, one at a time, and the
//! extended trial behind the paper's claim that "the evolved GasNets discovered more stable
//! gaits (that continued if the trial period was extended)".

use crate::records::champion::Champion;
use crate::replay::replay;
use crate::settings::EvalSettings;

/// The changes, in order, each relative to the run's own settings (docs/model.md section
/// 10): the first five are small changes of the physics (the fraction kept is the worst of
/// them); the last doubles the trial. At the default body: dt 0.5 ms, friction 0.7 and 0.9,
/// ground x2 and x0.5, a 40 s trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    /// The physics step times this factor.
    Dt(f64),
    /// The friction coefficient times this factor.
    Friction(f64),
    /// The ground stiffness times this factor.
    Ground(f64),
    /// The trial's length times this factor.
    Trial(f64),
}

/// The census's changes (docs/model.md section 10): dt x 0.5, friction x 0.875 and x 1.125,
/// ground x 2 and x 0.5, trial x 2.
pub const CHANGES: [Change; 6] = [
    Change::Dt(0.5),
    Change::Friction(0.875),
    Change::Friction(1.125),
    Change::Ground(2.0),
    Change::Ground(0.5),
    Change::Trial(2.0),
];

/// The changes as a report names them, from a run's own settings: the label of each
/// ("friction 0.7"), its robustness.csv column ("friction_0.7_m"), and the trial's length
/// before and after (s).
pub struct ChangeNames {
    pub labels: [String; 6],
    pub columns: [String; 6],
    pub trial_s: String,
    pub extended_s: String,
    /// The run's own friction coefficient, as the sentences quote it.
    pub friction: String,
}

impl ChangeNames {
    pub fn of(eval: &EvalSettings) -> ChangeNames {
        let n = crate::report::numbers::plain_number;
        let trial = eval.steps as f64 * eval.model.network_dt;
        let label = |c: Change| match c {
            Change::Dt(f) => format!("dt {} ms", n(eval.model.dt * f * 1000.0)),
            Change::Friction(f) => format!("friction {}", n(eval.model.friction_mu * f)),
            Change::Ground(f) => format!("ground x{}", n(f)),
            Change::Trial(f) => format!("trial {} s", n(trial * f)),
        };
        let column = |c: Change| match c {
            Change::Dt(f) => format!("dt_{}ms_m", n(eval.model.dt * f * 1000.0)),
            Change::Friction(f) => format!("friction_{}_m", n(eval.model.friction_mu * f)),
            Change::Ground(f) => format!("ground_x{}_m", n(f)),
            Change::Trial(f) => format!("trial_{}s_m", n(trial * f)),
        };
        let extend = match CHANGES[5] {
            Change::Trial(f) => f,
            _ => unreachable!("the last change extends the trial"),
        };
        ChangeNames {
            labels: CHANGES.map(label),
            columns: CHANGES.map(column),
            trial_s: n(trial),
            extended_s: n(trial * extend),
            friction: n(eval.model.friction_mu),
        }
    }
}
/// A champion is robust when it keeps at least this fraction of its fitness under every
/// small change.
pub const ROBUST: f64 = 0.8;
/// Whether `id` is one of the GasNet types of the extended-trial statement: the types Table 1
/// names GasNets (`NetType::is_gasnet`: 6R, 7R, 10I, 11I, 12I).
fn is_gasnet(id: &str) -> bool {
    crate::genome::types::find(id).is_ok_and(|t| t.is_gasnet())
}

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
    /// Upright at the end of its own trial, and of the trial twice as long.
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
    let mut scale = |name: &str, f: f64| {
        let v = eval.model.get(name)? * f;
        e.model.set(name, v).ok()
    };
    match CHANGES[k] {
        Change::Dt(f) => scale("dt", f)?,
        Change::Friction(f) => scale("friction_mu", f)?,
        Change::Ground(f) => scale("ground_stiffness", f)?,
        Change::Trial(f) => e.steps = (eval.steps as f64 * f).round() as usize,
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
pub fn extended_statement(
    runs: &[(&str, &Robustness)],
    names: &ChangeNames,
) -> (Option<bool>, String) {
    let upright = |gas: bool| -> (usize, usize) {
        let up: Vec<&&Robustness> = runs
            .iter()
            .filter(|(id, r)| is_gasnet(id) == gas && r.upright)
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
    let (t, x) = (&names.trial_s, &names.extended_s);
    let evidence = format!(
        "GasNet champions (6R, 7R, 10I, 11I, 12I) upright at {t} s: {g20}, of which upright at {x} s: {g40}; other types' champions upright at {t} s: {o20}, of which upright at {x} s: {o40}"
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
