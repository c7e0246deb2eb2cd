//! Gene kinds (docs/model.md section 3, "Gene kinds"): the GA's mutation and crossover act on kinds, never on
//! network types.

use std::f64::consts::TAU;

/// The exponent f of a time constant tau = 1 + r 10^f (eq. 1): mutation moves it by one
/// within these integers; the initial draw takes only the paper's list (readings).
pub(crate) const TAU_EXPONENT_RANGE: std::ops::RangeInclusive<i32> = -10..=10;

/// The kinds of gene a node can carry.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A real number in [lo, hi]; mutation steps are fractions of `step_range` (usually
    /// hi - lo; docs/model.md section 3 keeps 1R's step width for 2R's widened bias range).
    Real { lo: f64, hi: f64, step_range: f64 },
    /// An angle in [0, 2 pi), wrapped modulo 2 pi.
    Angle,
    /// An index into an ordered list of `values` (e.g. learning rates, gain set).
    Ordered { values: &'static [f64] },
    /// One of a few unordered labels.
    Nominal { labels: &'static [&'static str] },
    /// The (f, r) pair of eq. 1: tau = 1 + r 10^f.
    TimeConstant,
    /// The node's incoming weight vector (one per node of the network), each in [lo, hi].
    Weights { lo: f64, hi: f64 },
}

/// A gene's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Index(usize),
    Tau { f: i32, r: f64 },
    Weights(Vec<f64>),
}

/// A named gene of a node description.
#[derive(Clone, Debug)]
pub struct GeneSpec {
    pub name: &'static str,
    pub kind: Kind,
    /// False for genes carried for the count of Table 1 but without effect (docs/model.md section 3).
    pub expressed: bool,
    pub doc: &'static str,
}

impl Value {
    /// The value's numbers in a flat genome (docs/model.md section 3, "Flat genomes"),
    /// appended to `out`; [`Kind::check`] it first.
    pub(crate) fn append_numbers(&self, out: &mut Vec<f64>) {
        match self {
            Value::Real(x) => out.push(*x),
            Value::Index(i) => out.push(*i as f64),
            Value::Tau { f, r } => out.extend([*f as f64, *r]),
            Value::Weights(w) => out.extend_from_slice(w),
        }
    }
    pub fn real(&self) -> f64 {
        match self {
            Value::Real(v) => *v,
            other => panic!("gene is not real: {other:?}"),
        }
    }
    pub fn index(&self) -> usize {
        match self {
            Value::Index(v) => *v,
            other => panic!("gene is not an index: {other:?}"),
        }
    }
    pub fn weights(&self) -> &[f64] {
        match self {
            Value::Weights(w) => w,
            other => panic!("gene is not a weight vector: {other:?}"),
        }
    }
    /// tau = 1 + r 10^f (eq. 1), with 10^f by exact repeated multiplication.
    pub fn tau(&self) -> f64 {
        match self {
            Value::Tau { f, r } => time_constant(*f, *r),
            other => panic!("gene is not a time constant: {other:?}"),
        }
    }
}

/// tau = 1 + r 10^f (eq. 1).
pub fn time_constant(f: i32, r: f64) -> f64 {
    1.0 + r * pow10(f)
}

/// 10^f for integer f, the same bits on every platform (no libm).
pub(crate) fn pow10(f: i32) -> f64 {
    let mut p = 1.0f64;
    for _ in 0..f.unsigned_abs() {
        p *= 10.0;
    }
    if f < 0 {
        1.0 / p
    } else {
        p
    }
}

impl Kind {
    /// Numbers the gene takes in a flat genome of `n` nodes (docs/model.md section 3, "Flat
    /// genomes"): a time constant f then r, a weight vector its n weights, the rest one.
    pub fn width(&self, n: usize) -> usize {
        match self {
            Kind::TimeConstant => 2,
            Kind::Weights { .. } => n,
            _ => 1,
        }
    }

    /// The value a gene's numbers hold (`flat.len()` is [`Kind::width`]).
    pub fn read(&self, flat: &[f64]) -> Value {
        match self {
            Kind::Real { .. } | Kind::Angle => Value::Real(flat[0]),
            Kind::Ordered { .. } | Kind::Nominal { .. } => Value::Index(flat[0] as usize),
            Kind::TimeConstant => Value::Tau {
                f: flat[0] as i32,
                r: flat[1],
            },
            Kind::Weights { .. } => Value::Weights(flat.to_vec()),
        }
    }

    /// Is `v` a legal value of this kind, for a network of `n` nodes? Err says why not.
    pub fn check(&self, v: &Value, n: usize) -> Result<(), String> {
        match (self, v) {
            (Kind::Real { lo, hi, .. }, Value::Real(x)) => {
                if x.is_finite() && *x >= *lo && *x <= *hi {
                    Ok(())
                } else {
                    Err(format!("{x} is outside [{lo}, {hi}]"))
                }
            }
            (Kind::Angle, Value::Real(x)) => {
                if x.is_finite() && *x >= 0.0 && *x < TAU {
                    Ok(())
                } else {
                    Err(format!("{x} is outside [0, 2 pi)"))
                }
            }
            (Kind::Ordered { values }, Value::Index(i)) => {
                if *i < values.len() {
                    Ok(())
                } else {
                    Err(format!("index {i} is outside 0..={}", values.len() - 1))
                }
            }
            (Kind::Nominal { labels }, Value::Index(i)) => {
                if *i < labels.len() {
                    Ok(())
                } else {
                    Err(format!("{i} is not one of {labels:?}"))
                }
            }
            (Kind::TimeConstant, Value::Tau { f, r }) => {
                if !TAU_EXPONENT_RANGE.contains(f) {
                    Err(format!(
                        "exponent f = {f} is outside [{}, {}]",
                        TAU_EXPONENT_RANGE.start(),
                        TAU_EXPONENT_RANGE.end()
                    ))
                } else if !(r.is_finite() && *r >= 0.0 && *r <= 1.0) {
                    Err(format!("r = {r} is outside [0, 1]"))
                } else {
                    Ok(())
                }
            }
            (Kind::Weights { lo, hi }, Value::Weights(w)) => {
                if w.len() != n {
                    return Err(format!(
                        "has {} weights, the network has {n} nodes",
                        w.len()
                    ));
                }
                match w
                    .iter()
                    .position(|x| !(x.is_finite() && x >= lo && x <= hi))
                {
                    Some(k) => Err(format!(
                        "weight {} = {} is outside [{lo}, {hi}]",
                        k + 1,
                        w[k]
                    )),
                    None => Ok(()),
                }
            }
            (kind, v) => Err(format!("value {v:?} does not fit a gene of kind {kind:?}")),
        }
    }
}
