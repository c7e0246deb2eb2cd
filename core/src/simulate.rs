//! `gaswalk simulate`: the biped alone, driven by a schedule of rest angles (docs/model.md section 1). Used to
//! validate the integrator and to explore the model.

use crate::config::{apply_model_table, number, numbers};
use crate::error::{input, Result};
use gaswalk_kernels::biped::model::BipedModel;
use gaswalk_kernels::biped::COORD_NAMES;
use gaswalk_kernels::biped::{self, BipedLanes, Consts};
use gaswalk_kernels::SinCos;
use std::f64::consts::PI;

/// A parsed, validated scenario file.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub duration_s: f64,
    pub lanes: usize,
    pub ground: bool,
    pub model: BipedModel,
    /// (q, qd) for every lane; `None`: the standing state.
    pub initial: Option<([f64; 7], [f64; 7])>,
    /// (t in s, rest angles hip_l, hip_r, knee_l, knee_r in rad), sorted by t.
    pub schedule: Vec<(f64, [f64; 4])>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            duration_s: 2.0,
            lanes: 1,
            ground: true,
            model: BipedModel::default(),
            initial: None,
            schedule: vec![],
        }
    }
}

const TOP_KEYS: [&str; 7] = [
    "duration_s",
    "lanes",
    "ground",
    "gravity",
    "model",
    "initial",
    "schedule",
];

/// `[initial]`: the coordinates q and rates qdot to start from (default: standing, at rest),
/// each within its physical bounds.
fn parse_initial(
    v: &toml::Value,
    model: &BipedModel,
    context: &str,
) -> Result<([f64; 7], [f64; 7])> {
    let t = v.as_table().ok_or_else(|| {
        crate::error::Error::Input(format!("{context}: [initial] must be a table"))
    })?;
    for key in t.keys() {
        if key != "q" && key != "qdot" {
            return input(format!(
                "{context}: unknown key `initial.{key}` (allowed: q, qdot)"
            ));
        }
    }
    let standing = BipedLanes::<f64>::standing(model);
    let q = match t.get("q") {
        Some(v) => numbers::<7>(v, "initial.q", context)?,
        None => standing.q,
    };
    let qd = match t.get("qdot") {
        Some(v) => numbers::<7>(v, "initial.qdot", context)?,
        None => [0.0; 7],
    };
    // physical bounds: positions within a km, heights within [-1, 100] m, angles
    // within two turns, speeds below the model's blow-up speed
    let limits = [
        1000.0,
        100.0,
        4.0 * PI,
        4.0 * PI,
        4.0 * PI,
        4.0 * PI,
        4.0 * PI,
    ];
    for k in 0..7 {
        if q[k].abs() > limits[k] || (k == 1 && q[k] < -1.0) {
            return input(format!(
                "{context}: initial.q[{k}] ({}) = {} is outside its range (|x| <= 1000 m, z in [-1, 100] m, angles within +-4 pi rad)",
                COORD_NAMES[k], q[k]
            ));
        }
        if qd[k].abs() > model.max_speed {
            return input(format!(
                "{context}: initial.qdot[{k}] ({}) = {} exceeds max_speed ({})",
                COORD_NAMES[k], qd[k], model.max_speed
            ));
        }
    }
    Ok((q, qd))
}

/// `[[schedule]]`: rest angles (rad) taking effect at times t (s), in increasing order.
fn parse_schedule(v: &toml::Value, context: &str) -> Result<Vec<(f64, [f64; 4])>> {
    let mut schedule = Vec::new();
    let arr = v.as_array().ok_or_else(|| {
        crate::error::Error::Input(format!(
            "{context}: `schedule` must be an array of tables ([[schedule]])"
        ))
    })?;
    for (i, e) in arr.iter().enumerate() {
        let e = e.as_table().ok_or_else(|| {
            crate::error::Error::Input(format!("{context}: schedule[{i}] must be a table"))
        })?;
        for key in e.keys() {
            if key != "t" && key != "rest" {
                return input(format!(
                    "{context}: unknown key `schedule[{i}].{key}` (allowed: t, rest)"
                ));
            }
        }
        let t = number(
            e.get("t").ok_or_else(|| {
                crate::error::Error::Input(format!("{context}: schedule[{i}] needs `t`"))
            })?,
            &format!("schedule[{i}].t"),
            context,
        )?;
        let rest = numbers::<4>(
            e.get("rest").ok_or_else(|| {
                crate::error::Error::Input(format!("{context}: schedule[{i}] needs `rest`"))
            })?,
            &format!("schedule[{i}].rest"),
            context,
        )?;
        if t < 0.0 {
            return input(format!("{context}: schedule[{i}].t must be >= 0"));
        }
        if let Some(r) = rest.iter().find(|r| r.abs() > 2.0 * PI) {
            return input(format!(
                "{context}: schedule[{i}].rest has {r} rad; rest angles lie within +-2 pi"
            ));
        }
        schedule.push((t, rest));
    }
    if schedule.windows(2).any(|w| w[1].0 < w[0].0) {
        return input(format!(
            "{context}: schedule entries must be in increasing order of t"
        ));
    }
    Ok(schedule)
}

impl Scenario {
    pub fn parse(text: &str, context: &str) -> Result<Scenario> {
        let table: toml::Table = text
            .parse()
            .or_else(|e| input(format!("{context}: not valid TOML: {e}")))?;
        let mut sc = Scenario::default();
        for key in table.keys() {
            if !TOP_KEYS.contains(&key.as_str()) {
                return input(format!(
                    "{context}: unknown key `{key}` (allowed: {})",
                    TOP_KEYS.join(", ")
                ));
            }
        }
        if let Some(v) = table.get("duration_s") {
            sc.duration_s = number(v, "duration_s", context)?;
            if sc.duration_s <= 0.0 || sc.duration_s > 3600.0 {
                return input(format!(
                    "{context}: `duration_s` must be in (0, 3600], got {}",
                    sc.duration_s
                ));
            }
        }
        if let Some(v) = table.get("lanes") {
            let n = v.as_integer().filter(|n| (1..=100_000).contains(n));
            sc.lanes = n.ok_or_else(|| {
                crate::error::Error::Input(format!(
                    "{context}: `lanes` must be an integer in 1..=100000"
                ))
            })? as usize;
        }
        if let Some(v) = table.get("ground") {
            sc.ground = v.as_bool().ok_or_else(|| {
                crate::error::Error::Input(format!("{context}: `ground` must be true or false"))
            })?;
        }
        if let Some(v) = table.get("model") {
            let t = v.as_table().ok_or_else(|| {
                crate::error::Error::Input(format!("{context}: [model] must be a table"))
            })?;
            apply_model_table(&mut sc.model, t, context)?;
        }
        if let Some(v) = table.get("gravity") {
            let g = number(v, "gravity", context)?;
            sc.model
                .set("gravity", g)
                .or_else(|e| input(format!("{context}: {e}")))?;
        }
        if let Some(v) = table.get("initial") {
            sc.initial = Some(parse_initial(v, &sc.model, context)?);
        }
        if let Some(v) = table.get("schedule") {
            sc.schedule = parse_schedule(v, context)?;
        }
        Ok(sc)
    }

    /// Rest angles in force for a substep that starts at substep index `n`.
    pub(crate) fn rest_at(&self, n: usize) -> [f64; 4] {
        let t = n as f64 * self.model.dt;
        let mut rest = [0.0; 4];
        for (te, r) in &self.schedule {
            // "the first substep whose start time is at or after t" (1e-9 s tolerance).
            if t + 1e-9 >= *te {
                rest = *r;
            }
        }
        rest
    }
}

/// One output row.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub lane: usize,
    pub t: f64,
    pub q: [f64; 7],
    pub qd: [f64; 7],
    pub foot: [f64; 4], // foot_l_x, foot_l_z, foot_r_x, foot_r_z
    pub contact: [f64; 2],
    pub rest: [f64; 4], // rad, spring rest angles [hip l, hip r, knee l, knee r] (not in the CSV)
    pub energy: f64,
    pub status: f64,
}

pub const CSV_HEADER: &str = "lane,t,x,z,pitch,hip_l,hip_r,knee_l,knee_r,x_dot,z_dot,pitch_dot,hip_l_dot,hip_r_dot,knee_l_dot,knee_r_dot,foot_l_x,foot_l_z,foot_r_x,foot_r_z,contact_l,contact_r,energy,status";

/// Read sub-lane `i` of a chunk as a sample.
pub fn sample<L: SinCos>(
    c: &Consts<L>,
    b: &BipedLanes<L>,
    i: usize,
    lane: usize,
    t: f64,
) -> Sample {
    let k = biped::kinematics(c, b);
    let (ke, pe) = biped::energy(c, b);
    let touching = |z: L| {
        if c.ground && z.extract(i) < 0.0 {
            1.0
        } else {
            0.0
        }
    };
    Sample {
        lane,
        t,
        q: b.q.map(|v| v.extract(i)),
        qd: b.qd.map(|v| v.extract(i)),
        foot: [
            k.foot_x[0].extract(i),
            k.foot_z[0].extract(i),
            k.foot_x[1].extract(i),
            k.foot_z[1].extract(i),
        ],
        contact: [touching(k.foot_z[0]), touching(k.foot_z[1])],
        rest: b.rest.map(|v| v.extract(i)),
        energy: ke.extract(i) + pe.extract(i),
        status: b.status.extract(i),
    }
}

/// Simulate `initial.len()` lanes (each its own start state) under the scenario's model,
/// ground and schedule. Returns one trajectory per lane: t = 0, then every network step (or
/// every substep).
pub fn run<L: SinCos>(
    sc: &Scenario,
    initial: &[([f64; 7], [f64; 7])],
    every_substep: bool,
) -> Vec<Vec<Sample>> {
    let c = Consts::<L>::new(&sc.model, sc.ground);
    let n_lanes = initial.len();
    let mut chunks: Vec<BipedLanes<L>> = (0..n_lanes.div_ceil(L::WIDTH))
        .map(|ci| {
            let mut b = BipedLanes::<L>::standing(&sc.model);
            for i in 0..L::WIDTH {
                // Lanes past the end repeat the last lane's start (never reported).
                let (q, qd) = initial[(ci * L::WIDTH + i).min(n_lanes - 1)];
                for k in 0..7 {
                    b.q[k] = b.q[k].replace(i, q[k]);
                    b.qd[k] = b.qd[k].replace(i, qd[k]);
                }
            }
            b.start_trial(&c);
            b
        })
        .collect();
    let steps = (sc.duration_s / sc.model.dt).round() as usize;
    let every = if every_substep {
        1
    } else {
        sc.model.substeps()
    };
    let mut out: Vec<Vec<Sample>> = vec![Vec::new(); n_lanes];
    let record = |chunks: &[BipedLanes<L>], out: &mut Vec<Vec<Sample>>, t: f64| {
        for (lane, traj) in out.iter_mut().enumerate() {
            traj.push(sample(
                &c,
                &chunks[lane / L::WIDTH],
                lane % L::WIDTH,
                lane,
                t,
            ));
        }
    };
    record(&chunks, &mut out, 0.0);
    for n in 0..steps {
        let rest = sc.rest_at(n);
        for b in chunks.iter_mut() {
            b.rest = rest.map(L::splat);
            biped::substep(&c, b);
        }
        if (n + 1) % every == 0 || n + 1 == steps {
            record(&chunks, &mut out, (n + 1) as f64 * sc.model.dt);
        }
    }
    out
}

/// The most trajectory rows (lanes x samples) one `simulate` records: each is held in
/// memory as a sample and as a CSV line (about 500 bytes together), so 10 million take
/// about 5 GB.
pub(crate) const MAX_ROWS: u64 = 10_000_000;

impl Scenario {
    /// Rows the scenario records: every lane at t = 0 and after every network step (or
    /// every substep).
    pub fn rows(&self, every_substep: bool) -> u64 {
        let steps = (self.duration_s / self.model.dt).round() as u64;
        let every = if every_substep {
            1
        } else {
            self.model.substeps() as u64
        };
        self.lanes as u64 * (steps.div_ceil(every) + 1)
    }

    /// Refuse a scenario whose trajectory would not fit in memory, before it runs.
    pub fn check_size(&self, every_substep: bool, context: &str) -> crate::error::Result<()> {
        let rows = self.rows(every_substep);
        if rows > MAX_ROWS {
            return input(format!(
                "{context}: {} lanes x {} samples = {rows} trajectory rows, above the {MAX_ROWS} that one simulate records (they are held in memory); use fewer lanes, a shorter duration_s{}",
                self.lanes,
                rows / self.lanes as u64,
                if every_substep { " or no --every-substep" } else { "" }
            ));
        }
        Ok(())
    }
}

/// The scenario's start state for every lane.
pub fn initial_states(sc: &Scenario) -> Vec<([f64; 7], [f64; 7])> {
    let standing = BipedLanes::<f64>::standing(&sc.model);
    vec![sc.initial.unwrap_or((standing.q, [0.0; 7])); sc.lanes]
}

pub fn to_csv(trajectories: &[Vec<Sample>]) -> String {
    use std::fmt::Write;
    let mut s =
        String::with_capacity(64 + trajectories.iter().map(|t| t.len()).sum::<usize>() * 200);
    s.push_str(CSV_HEADER);
    s.push('\n');
    for traj in trajectories {
        for r in traj {
            let _ = write!(s, "{},{:.6}", r.lane, r.t);
            for v in r.q.iter().chain(&r.qd).chain(&r.foot) {
                let _ = write!(s, ",{v:.7e}");
            }
            let _ = writeln!(
                s,
                ",{},{},{:.7e},{}",
                r.contact[0], r.contact[1], r.energy, r.status
            );
        }
    }
    s
}
