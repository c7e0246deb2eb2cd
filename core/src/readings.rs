//! The contested readings of the paper (docs/model.md, "Readings"): every place where the
//! paper is silent or garbled and gaswalk had to choose, as a setting with a documented
//! default. Each is a key of the study config and of run.json; the decision-ablation study
//! (docs/ablation/) changes one at a time.
//!
//! Two more readings live where they act: `gasnet_input` (eq. 15's input term, in
//! [`crate::settings::EvalSettings`]) and `fall` (the fall height, in the biped model).

use crate::error::{input, Result};

/// The exponents f of eq. 1 drawn at initialisation (the paper's list, as printed).
pub(crate) const TAU_EXPONENTS: [i32; 10] = [-10, -8, -6, -4, -2, 0, 2, 4, 8, 10];
/// The same list with the 6 it lacks (the reading `tau_exponents = "with_6"`).
pub(crate) const TAU_EXPONENTS_WITH_6: [i32; 11] = [-10, -8, -6, -4, -2, 0, 2, 4, 6, 8, 10];

macro_rules! reading {
    ($(#[$doc:meta])* $name:ident { $( $(#[$vdoc:meta])* $variant:ident = $text:literal ),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name { $( $(#[$vdoc])* $variant ),+ }
        impl $name {
            /// Every value as written in a config file, the default first.
            pub(crate) const VALUES: &'static [&'static str] = &[$($text),+];
            pub fn name(self) -> &'static str {
                match self { $( $name::$variant => $text ),+ }
            }
            pub fn parse(s: &str) -> Option<$name> {
                match s { $( $text => Some($name::$variant), )+ _ => None }
            }
        }
    };
}

reading!(
    /// PNN synapse signs, 3R and 4R (eq. 11).
    PnnSigns {
        /// Every synapse excitatory, as eq. 11 prints it (the sign gene carried, not expressed).
        None = "none",
        /// Node j's sign gene on its outgoing synapses, s_j w_ji y_j (Urzelai & Floreano).
        Outgoing = "outgoing",
    }
);

reading!(
    /// PNN presynaptic activity x in the Hebbian rules (eqs. 6-10).
    PnnPresynaptic {
        /// x = min(1, y_j): the rules' domain [0, 1].
        Clamped = "clamped",
        /// x = y_j as computed (a sensor node reaches 2).
        Raw = "raw",
    }
);

reading!(
    /// The weights of the fully recurrent GasNets 7R and 12I (eq. 20).
    RecurrentWeights {
        /// Every j -> i weight +1.
        PlusOne = "plus_one",
        /// Every pair connected, with the sign the arcs would give (-1 inside only the
        /// inhibitory arc, else +1).
        ArcSign = "arc_sign",
    }
);

reading!(
    /// What a GasNet node's arcs select.
    ArcDirection {
        /// The node's inputs (the paper's wording; gasnet_matlab).
        Inputs = "inputs",
        /// The node's outputs (Top-Ranger/qnn).
        Outputs = "outputs",
    }
);

reading!(
    /// The center-crossing biases of 2R at initialisation (eq. 4).
    CenterCrossing {
        /// theta_i = -(sum_j w_ji) / 2 as it comes (within the widened range [-32, 32]).
        Unclipped = "unclipped",
        /// Clipped to 1R's bias range [-2, 2].
        Clipped = "clipped",
    }
);

reading!(
    /// Weight mutation of the types with evolved weights (1R, 2R, 5R).
    WeightMutation {
        /// Every weight of each chosen node moves, besides its one other gene.
        AllWeights = "all_weights",
        /// The weight vector is one more gene in the uniform pick of the node's gene.
        OneGene = "one_gene",
    }
);

reading!(
    /// The step of a real-valued mutation.
    RealMutation {
        /// +/- 4 % of the range with probability 0.2, else +/- 1 %.
        Fixed = "fixed",
        /// Gaussian with standard deviation 4 % of the range with probability 0.2, else 1 %.
        Gaussian = "gaussian",
    }
);

reading!(
    /// The time-constant exponents f of eq. 1 drawn at initialisation.
    TauExponents {
        /// The paper's list as printed: -10, -8, -6, -4, -2, 0, 2, 4, 8, 10.
        Printed = "printed",
        /// With the 6 the printed list lacks: -10, -8, ..., 8, 10 (11 values).
        With6 = "with_6",
    }
);

reading!(
    /// The genes of the CTRNN/GasNet hybrids without gas, 8R and 13I (the paper's Table 1
    /// gives 5, which cannot hold arc connectivity).
    HybridGenes {
        /// 12 genes: x, y, the six arc genes, rec, k, bias, tau.
        Compact = "compact",
        /// The full 15-gene GasNet block (its gas genes inert) plus tau: 16 genes.
        GasnetBlock = "gasnet_block",
    }
);

/// The table of readings, one line each: its config / run.json key and its type (a
/// [`reading!`] enum, whose first value is the default). Everything that lists the readings
/// is generated from this one list: [`Readings`] and its default, [`KEYS`],
/// [`Readings::set`], [`Readings::entries`], [`Readings::values_of`] and the study config's
/// keys (`settings::StudyFile`), hence TOML, run.json, Python and the ablation's variants.
/// A new reading is one `reading!` enum, one line here, one row in docs/model.md section 8
/// (a test checks the rows) and the code that acts on it.
macro_rules! each_reading {
    ($then:ident) => {
        $then! {
            pnn_signs: PnnSigns,
            pnn_presynaptic: PnnPresynaptic,
            recurrent_weights: RecurrentWeights,
            arc_direction: ArcDirection,
            center_crossing: CenterCrossing,
            weight_mutation: WeightMutation,
            real_mutation: RealMutation,
            tau_exponents: TauExponents,
            hybrid_genes: HybridGenes,
        }
    };
}
pub(crate) use each_reading;

macro_rules! define_readings {
    ($($key:ident: $ty:ident),+ $(,)?) => {
        /// Every reading that is neither the GasNet input term nor the fall (see the module doc).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct Readings {
            $(pub $key: $ty,)+
        }

        impl Default for Readings {
            /// Each reading's first value: the one this project takes.
            fn default() -> Self {
                Readings {
                    $($key: $ty::parse($ty::VALUES[0]).expect("a reading's first value parses"),)+
                }
            }
        }

        /// The config / run.json keys of [`Readings`], in the table's order.
        pub const KEYS: [&str; [$(stringify!($key)),+].len()] = [$(stringify!($key)),+];

        impl Readings {
            /// Set one reading by its key; `Ok(false)` if the key is not a reading.
            pub fn set(&mut self, key: &str, value: &str, ctx: &str) -> Result<bool> {
                match key {
                    $(stringify!($key) => {
                        self.$key = parse_value(ctx, key, value, $ty::VALUES, $ty::parse)?
                    })+
                    _ => return Ok(false),
                }
                Ok(true)
            }

            /// (key, value) of every reading, in [`KEYS`] order.
            pub fn entries(&self) -> [(&'static str, &'static str); KEYS.len()] {
                [$((stringify!($key), self.$key.name())),+]
            }

            /// The values allowed for a reading key, the default first.
            pub fn values_of(key: &str) -> Option<&'static [&'static str]> {
                match key {
                    $(stringify!($key) => Some($ty::VALUES),)+
                    _ => None,
                }
            }
        }
    };
}
each_reading!(define_readings);

/// "unknown value" message: the key, the value and the values allowed.
fn unknown(ctx: &str, key: &str, value: &str, allowed: &[&str]) -> String {
    format!(
        "{ctx}: `{key}` must be one of {}, got \"{value}\"",
        allowed
            .iter()
            .map(|v| format!("\"{v}\""))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Parse one value of an enumerated setting, naming the key and the values allowed.
pub(crate) fn parse_value<T>(
    ctx: &str,
    key: &str,
    value: &str,
    allowed: &[&str],
    parse: fn(&str) -> Option<T>,
) -> Result<T> {
    match parse(value) {
        Some(v) => Ok(v),
        None => input(unknown(ctx, key, value, allowed)),
    }
}

impl Readings {
    /// The exponents f of eq. 1 drawn at initialisation.
    pub(crate) fn tau_exponent_set(&self) -> &'static [i32] {
        match self.tau_exponents {
            TauExponents::Printed => &TAU_EXPONENTS,
            TauExponents::With6 => &TAU_EXPONENTS_WITH_6,
        }
    }
}

reading!(
    /// How an evaluation scores a genome (docs/model.md section 13). Not one of the paper's
    /// readings: the paper's protocol is the default, and a run.json names the reading only
    /// when it is not the default (so records of the paper's protocol are unchanged).
    Evaluation {
        /// One trial in the nominal simulation (the paper's protocol).
        Paper = "paper",
        /// Five trials of the same genome in the simulations of [`VARIED_TRIALS`]; the
        /// fitness is the smallest of their fitnesses.
        Varied = "varied",
    }
);

/// A constant of the biped model that a trial of a varied evaluation changes, and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialVariation {
    /// The trial's name in records, replays and reports.
    pub name: &'static str,
    /// The model constant changed (a name of `gaswalk_kernels::biped::model::PARAMS`), or
    /// `None` for the nominal trial.
    pub constant: Option<&'static str>,
    /// The run's own value is multiplied by this factor (divided, where `divide`).
    pub factor: f64,
    pub divide: bool,
}

/// The training set of `evaluation = "varied"` (docs/model.md section 13): the nominal
/// simulation and four others, each differing from the run's own model in one constant.
/// It lies strictly inside the held-out changes of the robustness census (friction x 0.875 /
/// x 1.125, ground x 2 / x 0.5, and dt halved, which is never trained on).
pub const VARIED_TRIALS: [TrialVariation; 5] = [
    TrialVariation {
        name: "nominal",
        constant: None,
        factor: 1.0,
        divide: false,
    },
    TrialVariation {
        name: "friction x0.9375",
        constant: Some("friction_mu"),
        factor: 0.9375,
        divide: false,
    },
    TrialVariation {
        name: "friction x1.0625",
        constant: Some("friction_mu"),
        factor: 1.0625,
        divide: false,
    },
    TrialVariation {
        name: "ground x1.4",
        constant: Some("ground_stiffness"),
        factor: 1.4,
        divide: false,
    },
    TrialVariation {
        name: "ground /1.4",
        constant: Some("ground_stiffness"),
        factor: 1.4,
        divide: true,
    },
];

/// The most trials one evaluation runs (`varied`).
pub(crate) const MAX_TRIALS: usize = VARIED_TRIALS.len();

impl Evaluation {
    /// The trials of one evaluation: the nominal one alone, or the five of [`VARIED_TRIALS`].
    pub fn trials(self) -> &'static [TrialVariation] {
        match self {
            Evaluation::Paper => &VARIED_TRIALS[..1],
            Evaluation::Varied => &VARIED_TRIALS,
        }
    }

    /// The trial named `name` (a replay's `--trial`), or an error listing the names.
    pub(crate) fn trial_named(self, name: &str) -> Result<usize> {
        let trials = self.trials();
        trials.iter().position(|t| t.name == name).map_or_else(
            || {
                input(format!(
                    "no trial named \"{name}\": an evaluation `{}` has the trials {}",
                    self.name(),
                    trials
                        .iter()
                        .map(|t| format!("\"{}\"", t.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            },
            Ok,
        )
    }
}
