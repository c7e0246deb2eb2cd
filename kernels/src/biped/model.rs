//! The biped's constants (docs/model.md section 1): one struct, in SI units, apart from any per-step state
//! (MuJoCo's mjModel). Every field has a documented name by which a config file overrides it.

/// Every constant of the biped model. Angles are stored in radians; their config names
/// say `_deg` and are given in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct BipedModel {
    pub trunk_mass: f64,         // kg
    pub trunk_com: f64,          // m above the hip joint
    pub trunk_inertia: f64,      // kg m^2 about its centre of mass
    pub thigh_length: f64,       // m
    pub thigh_mass: f64,         // kg
    pub thigh_com: f64,          // m below the hip
    pub thigh_inertia: f64,      // kg m^2
    pub shank_length: f64,       // m, hip... knee to point foot
    pub shank_mass: f64,         // kg (foot included)
    pub shank_com: f64,          // m below the knee
    pub shank_inertia: f64,      // kg m^2
    pub hip_stiffness: f64,      // N m / rad
    pub hip_damping: f64,        // N m s / rad
    pub knee_stiffness: f64,     // N m / rad
    pub knee_damping: f64,       // N m s / rad
    pub hip_torque_limit: f64,   // N m, saturation of the hip spring-damper (1e9: none)
    pub knee_torque_limit: f64,  // N m, saturation of the knee spring-damper (1e9: none)
    pub stop_stiffness: f64,     // N m / rad
    pub stop_damping: f64,       // N m s / rad
    pub hip_min: f64,            // rad
    pub hip_max: f64,            // rad
    pub knee_min: f64,           // rad (full flexion)
    pub knee_max: f64,           // rad (no hyperextension)
    pub ground_stiffness: f64,   // N / m
    pub ground_damping: f64,     // N s / m
    pub friction_stiffness: f64, // N / m
    pub friction_damping: f64,   // N s / m
    pub friction_mu: f64,        // 1
    pub gravity: f64,            // m / s^2, along -z
    pub dt: f64,                 // s, physics substep
    pub network_dt: f64,         // s, one network update
    pub fall_fraction: f64,      // 1, trial ends when COM z < fall_fraction * h0
    pub max_speed: f64,          // m/s or rad/s, any velocity above it = exploded
    pub hip_motor_min: f64,      // rad, rest angle at the bottom of the motor output range
    pub hip_motor_max: f64,      // rad, at the top
    pub knee_motor_min: f64,     // rad
    pub knee_motor_max: f64,     // rad
    /// Which height the fall test of `fall_fraction` watches (a reading, not a number).
    pub fall_height: FallHeight,
}

/// The fall of the paper's 3.1 ("below 50 % of its original height"): which height.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FallHeight {
    /// The whole body's centre of mass below fall_fraction h0 (the default reading).
    Com,
    /// The hip joint below fall_fraction times its standing height.
    Hip,
}

impl Default for BipedModel {
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        BipedModel {
            trunk_mass: 48.0,
            trunk_com: 0.30,
            trunk_inertia: 3.0,
            thigh_length: 0.43,
            thigh_mass: 7.0,
            thigh_com: 0.19,
            thigh_inertia: 0.13,
            shank_length: 0.43,
            shank_mass: 4.0,
            shank_com: 0.24,
            shank_inertia: 0.07,
            hip_stiffness: 300.0,
            hip_damping: 45.0,
            knee_stiffness: 300.0,
            knee_damping: 45.0,
            hip_torque_limit: 120.0,
            knee_torque_limit: 120.0,
            stop_stiffness: 2000.0,
            stop_damping: 50.0,
            hip_min: -120.0 * deg,
            hip_max: 120.0 * deg,
            knee_min: -100.0 * deg,
            knee_max: 0.0,
            ground_stiffness: 2e5,
            ground_damping: 2e3,
            friction_stiffness: 1e5,
            friction_damping: 1e3,
            friction_mu: 0.8,
            gravity: 9.81,
            dt: 0.001,
            network_dt: 0.025,
            fall_fraction: 0.5,
            max_speed: 100.0,
            hip_motor_min: -94.0 * deg,
            hip_motor_max: 101.0 * deg,
            knee_motor_min: 0.0,
            knee_motor_max: -89.0 * deg,
            fall_height: FallHeight::Com,
        }
    }
}

/// How a parameter is written in a config file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Stored as given; must be > 0.
    Positive,
    /// Stored as given; must be >= 0.
    NonNegative,
    /// Given in degrees, stored in radians; any finite value.
    Degrees,
}

/// One documented, overridable constant: config name, unit text, description, accessor.
pub struct Param {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: Unit,
    pub doc: &'static str,
    /// The physical range accepted, in the unit of the table (`Positive`: the low end excluded).
    pub range: (f64, f64),
    pub field: fn(&mut BipedModel) -> &mut f64,
}

macro_rules! params {
    ($( $name:literal, $field:ident, $kind:expr, $unit:literal, $doc:literal, $lo:literal, $hi:literal; )*) => {
        /// The table of every model constant, in documentation order.
        pub const PARAMS: &[Param] = &[ $( Param { name: $name, unit: $unit, kind: $kind, doc: $doc,
            range: ($lo, $hi), field: |m: &mut BipedModel| &mut m.$field } ),* ];
    };
}
use Unit::*;
params! {
    "trunk_mass", trunk_mass, Positive, "kg", "pelvis, trunk, head and arms (one rigid body)", 0.0, 1000.0;
    "trunk_com", trunk_com, NonNegative, "m", "trunk centre of mass above the hip joint", 0.0, 2.0;
    "trunk_inertia", trunk_inertia, Positive, "kg m^2", "trunk inertia about its centre of mass", 0.0, 100.0;
    "thigh_length", thigh_length, Positive, "m", "hip to knee", 0.0, 2.0;
    "thigh_mass", thigh_mass, Positive, "kg", "one thigh", 0.0, 200.0;
    "thigh_com", thigh_com, NonNegative, "m", "thigh centre of mass below the hip", 0.0, 2.0;
    "thigh_inertia", thigh_inertia, Positive, "kg m^2", "thigh inertia about its centre of mass", 0.0, 10.0;
    "shank_length", shank_length, Positive, "m", "knee to point foot", 0.0, 2.0;
    "shank_mass", shank_mass, Positive, "kg", "one shank, foot included", 0.0, 200.0;
    "shank_com", shank_com, NonNegative, "m", "shank centre of mass below the knee", 0.0, 2.0;
    "shank_inertia", shank_inertia, Positive, "kg m^2", "shank inertia about its centre of mass", 0.0, 10.0;
    "hip_stiffness", hip_stiffness, NonNegative, "N m/rad", "hip torsional spring", 0.0, 100000.0;
    "hip_damping", hip_damping, NonNegative, "N m s/rad", "hip damper", 0.0, 10000.0;
    "knee_stiffness", knee_stiffness, NonNegative, "N m/rad", "knee torsional spring", 0.0, 100000.0;
    "knee_damping", knee_damping, NonNegative, "N m s/rad", "knee damper", 0.0, 10000.0;
    "hip_torque_limit", hip_torque_limit, Positive, "N m", "saturation of the hip spring-damper torque (1e9: none, the strong preset)", 0.0, 1000000000.0;
    "knee_torque_limit", knee_torque_limit, Positive, "N m", "saturation of the knee spring-damper torque (1e9: none, the strong preset)", 0.0, 1000000000.0;
    "stop_stiffness", stop_stiffness, NonNegative, "N m/rad", "joint stop spring (one-sided)", 0.0, 1000000.0;
    "stop_damping", stop_damping, NonNegative, "N m s/rad", "joint stop damper (pushes only)", 0.0, 100000.0;
    "hip_min_deg", hip_min, Degrees, "deg", "hip stop, backwards", -180.0, 180.0;
    "hip_max_deg", hip_max, Degrees, "deg", "hip stop, forwards", -180.0, 180.0;
    "knee_min_deg", knee_min, Degrees, "deg", "knee stop, full flexion", -180.0, 180.0;
    "knee_max_deg", knee_max, Degrees, "deg", "knee stop, no hyperextension", -180.0, 180.0;
    "ground_stiffness", ground_stiffness, NonNegative, "N/m", "normal contact spring k_n", 0.0, 1000000000.0;
    "ground_damping", ground_damping, NonNegative, "N s/m", "normal contact damper c_n", 0.0, 10000000.0;
    "friction_stiffness", friction_stiffness, Positive, "N/m", "tangential anchor spring k_t", 0.0, 1000000000.0;
    "friction_damping", friction_damping, NonNegative, "N s/m", "tangential damper c_t", 0.0, 10000000.0;
    "friction_mu", friction_mu, NonNegative, "1", "Coulomb friction coefficient", 0.0, 10.0;
    "gravity", gravity, NonNegative, "m/s^2", "gravitational acceleration along -z", 0.0, 100.0;
    "dt", dt, Positive, "s", "physics substep (network_dt must be a whole number of them)", 1e-06, 0.1;
    "network_dt", network_dt, Positive, "s", "time between network updates", 0.0001, 1.0;
    "fall_fraction", fall_fraction, NonNegative, "1", "trial ends when COM height < this x h0", 0.0, 1.0;
    "max_speed", max_speed, Positive, "m/s, rad/s", "any speed above it ends the trial as exploded", 0.0, 10000.0;
    "hip_motor_min_deg", hip_motor_min, Degrees, "deg", "hip rest angle at the lowest motor output", -180.0, 180.0;
    "hip_motor_max_deg", hip_motor_max, Degrees, "deg", "hip rest angle at the highest motor output", -180.0, 180.0;
    "knee_motor_min_deg", knee_motor_min, Degrees, "deg", "knee rest angle at the lowest motor output", -180.0, 180.0;
    "knee_motor_max_deg", knee_motor_max, Degrees, "deg", "knee rest angle at the highest motor output", -180.0, 180.0;
}

/// A named model: a description and the constants it sets on top of the defaults.
pub struct Preset {
    pub name: &'static str,
    pub doc: &'static str,
    /// (config name, value in the unit of the table)
    pub constants: &'static [(&'static str, f64)],
}

/// Actuator damping of the calibration family (docs/model.md section 11): c = 20 sqrt(k / 300) N m s/rad,
/// the first version's damping ratio.
pub fn family_damping(stiffness: f64) -> f64 {
    20.0 * (stiffness / 300.0).sqrt()
}

/// The named models, the default first.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "calibrated",
        doc: "the default: the body chosen by version 3's calibration (docs/calibration: t120-c45, 120 N m limit, 300 N m/rad, 45 N m s/rad; the lowest L3 of 20 candidates, 1.200)",
        constants: &[],
    },
    Preset {
        name: "calibrated-v2",
        doc: "version 2's calibrated body (docs/calibration/v2): 80 N m limit, 300 N m/rad, 20 N m s/rad; its committed studies reproduce with it",
        constants: &[
            ("hip_stiffness", 300.0),
            ("knee_stiffness", 300.0),
            ("hip_damping", 20.0),
            ("knee_damping", 20.0),
            ("hip_torque_limit", 80.0),
            ("knee_torque_limit", 80.0),
        ],
    },
    Preset {
        name: "strong",
        doc: "version 1's unlimited stiff servo: 300 N m/rad, 20 N m s/rad, no torque limit",
        constants: &[
            ("hip_stiffness", 300.0),
            ("knee_stiffness", 300.0),
            ("hip_damping", 20.0),
            ("knee_damping", 20.0),
            ("hip_torque_limit", 1e9),
            ("knee_torque_limit", 1e9),
        ],
    },
];

impl BipedModel {
    /// The model of a named preset (the defaults, then the preset's constants).
    pub fn preset(name: &str) -> Option<BipedModel> {
        let p = PRESETS.iter().find(|p| p.name == name)?;
        let mut m = BipedModel::default();
        for (k, v) in p.constants {
            m.set(k, *v).expect("preset constants are valid");
        }
        Some(m)
    }

    /// Override one constant by its documented name. The value is in the unit of the table;
    /// the messages print numbers in short form (1e308, not 309 digits).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        let short = |v: f64| {
            if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        };
        let p = PARAMS.iter().find(|p| p.name == name).ok_or_else(|| {
            format!("unknown model constant `{name}` (see docs/model.md for the list)")
        })?;
        if !value.is_finite() {
            return Err(format!(
                "model constant `{name}` must be finite, got {value}"
            ));
        }
        let (lo, hi) = p.range;
        if value < lo || value > hi {
            return Err(format!(
                "model constant `{name}` = {} is outside its range [{}, {}]{} (docs/model.md)",
                short(value),
                short(lo),
                short(hi),
                // a dimensionless constant's unit is written "1" in the table
                if p.unit == "1" {
                    String::new()
                } else {
                    format!(" {}", p.unit)
                }
            ));
        }
        let stored = match p.kind {
            Positive if value <= 0.0 => {
                return Err(format!(
                    "model constant `{name}` must be > 0, got {}",
                    short(value)
                ))
            }
            NonNegative if value < 0.0 => {
                return Err(format!(
                    "model constant `{name}` must be >= 0, got {}",
                    short(value)
                ))
            }
            Degrees => value.to_radians(),
            _ => value,
        };
        *(p.field)(self) = stored;
        Ok(())
    }

    /// Value of a constant by name, in the unit of the table.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut m = self.clone();
        let p = PARAMS.iter().find(|p| p.name == name)?;
        let v = *(p.field)(&mut m);
        // degrees to 1e-9 deg, so that -120 deg reads back as -120, not -119.99999999999999
        Some(if p.kind == Degrees {
            (v.to_degrees() * 1e9).round() / 1e9
        } else {
            v
        })
    }

    /// Physics substeps per network step (25 at the defaults).
    pub fn substeps(&self) -> usize {
        (self.network_dt / self.dt).round() as usize
    }

    pub fn total_mass(&self) -> f64 {
        self.trunk_mass + 2.0 * (self.thigh_mass + self.shank_mass)
    }

    /// Static compression of each foot's contact spring when standing (half the weight each).
    pub fn static_compression(&self) -> f64 {
        if self.ground_stiffness > 0.0 {
            0.5 * self.total_mass() * self.gravity / self.ground_stiffness
        } else {
            0.0
        }
    }

    /// Hip height of the standing state (docs/model.md section 1): straight legs, feet at static compression.
    pub fn standing_hip_height(&self) -> f64 {
        self.thigh_length + self.shank_length - self.static_compression()
    }

    /// h0: height of the whole body's centre of mass in the standing state.
    pub fn standing_com_height(&self) -> f64 {
        let z = self.standing_hip_height();
        let legs = self.thigh_mass * (z - self.thigh_com)
            + self.shank_mass * (z - self.thigh_length - self.shank_com);
        (self.trunk_mass * (z + self.trunk_com) + 2.0 * legs) / self.total_mass()
    }
}
