//! The gait census (docs/model.md section 6, gait census): what a fitness was earned by. Every run's
//! peak genome (and final best) is replayed and its trial classified from the network-step
//! samples 0..=end: `no step`, `steps`, `walk`, `step-to`, `shuffle`, `hop/run`, `slide/skip` or
//! `other`. Descriptive only: no principal result's verdict reads it.
//!
//! Definitions, on the samples (one per 25 ms network step):
//! - an off-run is a maximal run of samples without contact; a touchdown is the first
//!   contact sample after an off-run of at least [`MIN_OFF_RUN`] samples;
//! - touchdowns of the two feet at most [`MERGE_SAMPLES`] apart merge into the earlier one
//!   (a two-footed landing is one touchdown; a merged touchdown absorbs no third);
//! - a step is a touchdown at least [`STEP_MIN_M`] ahead of the foot's liftoff x (its last
//!   contact sample before the off-run); its length is touchdown x - liftoff x;
//! - the leader is the foot ahead by [`LEAD_M`] or more, kept until the other leads by as
//!   much; a step passes when the leader at its touchdown differs from the leader at the
//!   previous step's (before the first step: no leader, the feet start side by side);
//! - a flight is at least [`FLIGHT_SAMPLES`] consecutive samples with both feet off.

use crate::simulate::Sample;

/// Samples without contact before a contact counts as a touchdown.
pub const MIN_OFF_RUN: usize = 2;
/// Touchdowns of the two feet this many samples apart or less are one (75 ms).
pub const MERGE_SAMPLES: usize = 3;
/// m: how far ahead of its liftoff a touchdown must land to be a step.
pub const STEP_MIN_M: f64 = 0.1;
/// m: how far one foot must be ahead of the other to lead.
pub const LEAD_M: f64 = 0.05;
/// Consecutive samples with both feet off that make a flight.
pub const FLIGHT_SAMPLES: usize = 3;
/// m: travel from which a run that moves mostly without steps is `slide/skip` (the
/// specification's `scoot`: its feet travel mostly by sliding or by hops shorter than a step).
pub const SCOOT_TRAVEL_M: f64 = 0.5;
/// Fraction of successive steps by alternate feet needed for `walk` or `step-to`.
pub const ALTERNATION: f64 = 0.8;
/// Steps needed before a gait is more than `steps`.
pub const GAIT_STEPS: usize = 4;

/// The classes, in the order the classifier tries them.
pub const CLASSES: [&str; 8] = [
    "other",
    "slide/skip",
    "no step",
    "steps",
    "hop/run",
    "walk",
    "step-to",
    "shuffle",
];

/// What class `walk` means, in the words the reports use (docs/model.md section 6): not a
/// gait kept to the trial's end, which is why the sweep report says when each walker fell.
pub fn walk_meaning() -> String {
    format!(
        "{GAIT_STEPS} or more steps, most without a flight between them, at least {:.0} % by alternate feet and at least half passing the other foot",
        100.0 * ALTERNATION
    )
}

/// One foot's landing (merged ones excluded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touchdown {
    pub sample: usize,
    pub foot: usize,
    /// m: x of the foot at its liftoff and at this touchdown.
    pub liftoff_x: f64,
    pub x: f64,
}

impl Touchdown {
    pub fn length(&self) -> f64 {
        self.x - self.liftoff_x
    }
    pub fn is_step(&self) -> bool {
        self.length() >= STEP_MIN_M
    }
}

/// The census of one trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Census {
    /// m: the replayed trial's fitness (the report holds each record to it).
    pub fitness: f64,
    pub class: &'static str,
    /// Why the class is `other` (empty otherwise).
    pub reason: String,
    pub steps: usize,
    /// Forward movements of each foot of at least [`STEP_MIN_M`] from a liftoff, at its next
    /// touchdown or, still in the air, at the trial's end: the steps a person sees (the
    /// paper's "around two steps" at 1 m), beside `steps`, which counts touchdowns only.
    pub foot_moves: usize,
    pub passes: usize,
    /// m: both feet's contact (sliding) and air travel added up.
    pub travel: f64,
    /// m: the sum of the step lengths.
    pub step_travel: f64,
    /// m: the contact (sliding) part of `travel`.
    pub slide_travel: f64,
    /// s: substeps x dt until the trial ended (the full trial length when it did not).
    pub duration: f64,
    /// Whether the trial ran its full length (the biped was upright at its end).
    pub upright: bool,
    /// m/s: fitness / duration.
    pub speed: f64,
    /// m: mean step length (0 without steps).
    pub mean_step: f64,
    /// Fraction of samples 1..=end with a foot on the ground.
    pub duty_factor: f64,
}

impl Census {
    /// "upright" or the time of the fall, as tables show it.
    pub fn ending_text(&self) -> String {
        if self.upright {
            "upright".into()
        } else {
            format!("{:.2} s", self.duration)
        }
    }
}

fn touching(s: &Sample, foot: usize) -> bool {
    s.contact[foot] > 0.5
}

fn foot_x(s: &Sample, foot: usize) -> f64 {
    s.foot[2 * foot]
}

/// The touchdowns of samples `s` (both feet, in time order), merged as the census merges them.
pub fn touchdowns(s: &[Sample]) -> Vec<Touchdown> {
    let mut all = Vec::new();
    for foot in 0..2 {
        let mut off_run = 0usize;
        // x of the last contact sample (the standing start: the first sample)
        let mut last_contact_x = s.first().map_or(0.0, |x| foot_x(x, foot));
        for (i, x) in s.iter().enumerate() {
            if touching(x, foot) {
                if i > 0 && off_run >= MIN_OFF_RUN {
                    all.push(Touchdown {
                        sample: i,
                        foot,
                        liftoff_x: last_contact_x,
                        x: foot_x(x, foot),
                    });
                }
                off_run = 0;
                last_contact_x = foot_x(x, foot);
            } else {
                off_run += 1;
            }
        }
    }
    all.sort_by_key(|t| (t.sample, t.foot));
    let mut merged: Vec<Touchdown> = Vec::with_capacity(all.len());
    let mut absorbed = false; // whether the last kept touchdown has absorbed one already
    for t in all {
        if let Some(last) = merged.last() {
            if !absorbed && last.foot != t.foot && t.sample - last.sample <= MERGE_SAMPLES {
                absorbed = true;
                continue;
            }
        }
        merged.push(t);
        absorbed = false;
    }
    merged
}

/// The leading foot at each sample (None until one foot has led by [`LEAD_M`]).
fn leaders(s: &[Sample]) -> Vec<Option<usize>> {
    let mut leader = None;
    s.iter()
        .map(|x| {
            let d = foot_x(x, 0) - foot_x(x, 1);
            if d >= LEAD_M {
                leader = Some(0);
            } else if d <= -LEAD_M {
                leader = Some(1);
            }
            leader
        })
        .collect()
}

/// Classify the trial of samples[0..=end]. `exploded`: the trial ended as a blow-up (the
/// class is then `other`); `fitness` (m) and `duration` (s, substeps x dt) as the trial gave
/// them; `upright`: it ran its full length.
pub fn classify(
    samples: &[Sample],
    end: usize,
    exploded: bool,
    fitness: f64,
    duration: f64,
    upright: bool,
) -> Census {
    let s = &samples[..(end + 1).min(samples.len())];
    let mut c = Census {
        fitness,
        class: "other",
        reason: String::new(),
        steps: 0,
        foot_moves: 0,
        passes: 0,
        travel: 0.0,
        step_travel: 0.0,
        slide_travel: 0.0,
        duration,
        upright,
        speed: if duration > 0.0 {
            fitness / duration
        } else {
            0.0
        },
        mean_step: 0.0,
        duty_factor: 0.0,
    };
    let finite = s
        .iter()
        .all(|x| x.foot.iter().chain(&x.q).all(|v| v.is_finite()));
    if exploded || !finite || s.is_empty() {
        c.reason = if exploded {
            "the physics blew up (docs/model.md section 4)".into()
        } else if s.is_empty() {
            "no samples".into()
        } else {
            "non-finite state in the trajectory".into()
        };
        c.speed = 0.0;
        return c;
    }
    let tds = touchdowns(s);
    let steps: Vec<&Touchdown> = tds.iter().filter(|t| t.is_step()).collect();
    c.foot_moves = foot_moves(s);
    // travel: sliding during contact runs, and every touchdown's flight from its liftoff
    for foot in 0..2 {
        let mut run_start: Option<f64> = None;
        for (i, x) in s.iter().enumerate() {
            if touching(x, foot) {
                run_start.get_or_insert(foot_x(x, foot));
                let last = i + 1 == s.len() || !touching(&s[i + 1], foot);
                if last {
                    c.slide_travel += foot_x(x, foot) - run_start.take().unwrap_or(0.0);
                }
            }
        }
    }
    let air: f64 = tds.iter().map(Touchdown::length).sum();
    c.travel = c.slide_travel + air;
    c.step_travel = steps.iter().map(|t| t.length()).sum();
    c.steps = steps.len();
    if c.steps > 0 {
        c.mean_step = c.step_travel / c.steps as f64;
    }
    let lead = leaders(s);
    let mut previous = None;
    for t in &steps {
        let now = lead[t.sample];
        if now != previous {
            c.passes += 1;
        }
        previous = now;
    }
    let on_ground = s[1..]
        .iter()
        .filter(|x| touching(x, 0) || touching(x, 1))
        .count();
    c.duty_factor = if s.len() > 1 {
        on_ground as f64 / (s.len() - 1) as f64
    } else {
        1.0
    };
    c.class = if c.travel >= SCOOT_TRAVEL_M && c.step_travel < 0.5 * c.travel {
        "slide/skip"
    } else if c.steps == 0 {
        "no step"
    } else if c.steps < GAIT_STEPS {
        "steps"
    } else {
        let pairs = c.steps - 1;
        let flown = steps
            .windows(2)
            .filter(|w| has_flight(&s[w[0].sample..=w[1].sample]))
            .count();
        let alternate = steps.windows(2).filter(|w| w[0].foot != w[1].foot).count();
        if 2 * flown > pairs {
            "hop/run"
        } else if alternate as f64 >= ALTERNATION * pairs as f64 {
            if 2 * c.passes >= c.steps {
                "walk"
            } else {
                "step-to"
            }
        } else {
            "shuffle"
        }
    };
    c
}

/// [`Census::foot_moves`] of samples `s`: per foot (not merged across feet), every flight of
/// at least [`MIN_OFF_RUN`] samples that ends (at a touchdown, or in the air at the last
/// sample) at least [`STEP_MIN_M`] ahead of where the foot left the ground.
pub fn foot_moves(s: &[Sample]) -> usize {
    let mut n = 0;
    for foot in 0..2 {
        let mut off_run = 0usize;
        let mut liftoff_x = s.first().map_or(0.0, |x| foot_x(x, foot));
        for (i, x) in s.iter().enumerate() {
            if touching(x, foot) {
                if i > 0 && off_run >= MIN_OFF_RUN && foot_x(x, foot) - liftoff_x >= STEP_MIN_M {
                    n += 1;
                }
                off_run = 0;
                liftoff_x = foot_x(x, foot);
            } else {
                off_run += 1;
            }
        }
        let last = s.last().map_or(0.0, |x| foot_x(x, foot));
        if off_run >= MIN_OFF_RUN && last - liftoff_x >= STEP_MIN_M {
            n += 1; // still in the air at the end, already this far forward
        }
    }
    n
}

/// Whether samples `s` hold a flight (both feet off for [`FLIGHT_SAMPLES`] samples in a row).
fn has_flight(s: &[Sample]) -> bool {
    let mut run = 0;
    for x in s {
        if touching(x, 0) || touching(x, 1) {
            run = 0;
        } else {
            run += 1;
            if run >= FLIGHT_SAMPLES {
                return true;
            }
        }
    }
    false
}

/// Class counts as text: "steps 6, no step 4" (empty for none).
pub fn classes_text(counts: &[(&str, usize)]) -> String {
    counts
        .iter()
        .map(|(c, n)| format!("{c} {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Counts per class of `classes`, in [`CLASSES`] order, classes that occur only.
pub fn class_counts<'a>(classes: impl IntoIterator<Item = &'a str>) -> Vec<(&'static str, usize)> {
    let mut counts = [0usize; CLASSES.len()];
    for c in classes {
        if let Some(k) = CLASSES.iter().position(|x| *x == c) {
            counts[k] += 1;
        }
    }
    CLASSES
        .iter()
        .zip(counts)
        .filter(|(_, n)| *n > 0)
        .map(|(c, n)| (*c, n))
        .collect()
}
