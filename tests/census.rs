//! The gait census (docs/model.md section 6, gait census) on hand-labelled trajectories: synthetic
//! ones built sample by sample, and peak genomes of version 2's committed runs (its default
//! study, docs/calibration/runs/t80-c20, and docs/ablation; copies of their run.json and
//! peak.json under tests/data/runs), each labelled by eye from the gait diagram in
//! tests/data/census_cases.md (contacts per 25 ms sample, the feet's x every 0.2 s) and its
//! Figure 2 (`gaswalk replay <run>/peak.json`).

use gaswalk::records::champion::read_champion;
use gaswalk::records::run_record::eval_from_run_json;
use gaswalk::report::census::{classify, touchdowns, Census};
use gaswalk::report::load::analyse_trial;
use gaswalk::simulate::Sample;
use std::path::Path;

/// A synthetic trajectory: per sample (left on the ground, left x, right on the ground, right x).
fn trajectory(feet: &[(bool, f64, bool, f64)]) -> Vec<Sample> {
    feet.iter()
        .enumerate()
        .map(|(i, &(l, lx, r, rx))| Sample {
            lane: 0,
            t: i as f64 * 0.025,
            q: [0.5 * (lx + rx), 0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
            qd: [0.0; 7],
            foot: [
                lx,
                if l { -0.001 } else { 0.05 },
                rx,
                if r { -0.001 } else { 0.05 },
            ],
            contact: [l as u8 as f64, r as u8 as f64],
            rest: [0.0; 4],
            energy: 0.0,
            status: 0.0,
        })
        .collect()
}

/// Feet that alternate: each foot in turn lifts for `off` samples and lands `stride` m ahead
/// of where it was (the first step half a stride, so that the feet pass), the other
/// standing; `both_off`: samples of flight with both feet off before each landing.
fn alternating(
    n_steps: usize,
    stride: f64,
    off: usize,
    both_off: usize,
    same_foot: bool,
) -> Vec<(bool, f64, bool, f64)> {
    let mut x = [0.0f64, 0.0];
    let mut out = vec![(true, 0.0, true, 0.0); 4];
    for k in 0..n_steps {
        let foot = if same_foot { 0 } else { k % 2 };
        for _ in 0..both_off {
            out.push((false, x[0], false, x[1]));
        }
        let length = if k == 0 && !same_foot {
            0.5 * stride
        } else {
            stride
        };
        for s in 0..off {
            let mut p = x;
            p[foot] += length * (s + 1) as f64 / (off + 1) as f64;
            out.push((foot != 0, p[0], foot != 1, p[1]));
        }
        x[foot] += length;
        for _ in 0..4 {
            out.push((true, x[0], true, x[1]));
        }
    }
    out
}

fn census(feet: &[(bool, f64, bool, f64)]) -> Census {
    let s = trajectory(feet);
    let end = s.len() - 1;
    classify(&s, end, false, 1.0, end as f64 * 0.025, false)
}

#[test]
fn synthetic_walk_step_to_shuffle_hop_and_standing() {
    // a walk: feet alternate and pass each other (stride 0.5 m: each lands 0.25 m ahead of the other)
    let walk = census(&alternating(8, 0.5, 8, 0, false));
    assert_eq!((walk.class, walk.steps), ("walk", 8), "{walk:?}");
    assert!(walk.passes >= 7, "{walk:?}");
    assert!((walk.step_travel - 3.75).abs() < 1e-9, "{walk:?}");
    // step-to: one foot steps ahead, the other is brought up beside it (never passes)
    let mut feet = vec![(true, 0.0, true, 0.0); 4];
    let mut x = 0.0;
    for _ in 0..4 {
        for s in 1..=6 {
            feet.push((false, x + 0.3 * s as f64 / 7.0, true, x));
        }
        feet.extend([(true, x + 0.3, true, x); 4]);
        for s in 1..=6 {
            feet.push((true, x + 0.3, false, x + 0.28 * s as f64 / 7.0));
        }
        x += 0.3;
        feet.extend([(true, x, true, x - 0.02); 4]);
    }
    let step_to = census(&feet);
    assert_eq!(step_to.class, "step-to", "{step_to:?}");
    // one foot only, no flights: a shuffle (steps not by alternate feet)
    let shuffle = census(&alternating(5, 0.2, 4, 0, true));
    assert_eq!(shuffle.class, "shuffle", "{shuffle:?}");
    // the same foot with both feet off between landings: a hop
    let hop = census(&alternating(5, 0.3, 4, 3, true));
    assert_eq!(hop.class, "hop/run", "{hop:?}");
    // a run: alternate feet, a flight before every landing
    let run = census(&alternating(6, 0.6, 4, 4, false));
    assert_eq!(run.class, "hop/run", "{run:?}");
    // standing: nothing
    let stand = census(&[(true, 0.0, true, 0.0); 40]);
    assert_eq!(
        (stand.class, stand.steps, stand.duty_factor),
        ("no step", 0, 1.0)
    );
    // two steps, then stop
    let two = census(&alternating(2, 0.5, 8, 0, false));
    assert_eq!((two.class, two.steps), ("steps", 2));
    // short touchdowns under 0.1 m: no steps
    let tiny = census(&alternating(6, 0.08, 4, 0, false));
    assert_eq!((tiny.class, tiny.steps), ("no step", 0), "{tiny:?}");
}

#[test]
fn synthetic_scoot_and_explosion() {
    // both feet on the ground, sliding forward 1 m together: travel without steps
    let slide: Vec<(bool, f64, bool, f64)> = (0..80)
        .map(|i| (true, i as f64 * 0.0125, true, i as f64 * 0.0125))
        .collect();
    let scoot = census(&slide);
    assert_eq!(scoot.class, "slide/skip", "{scoot:?}");
    assert!((scoot.slide_travel - 2.0 * 79.0 * 0.0125).abs() < 1e-9);
    // an explosion is `other` with its reason, whatever the trajectory
    let s = trajectory(&alternating(8, 0.5, 8, 0, false));
    let c = classify(&s, s.len() - 1, true, 0.0, 1.0, false);
    assert_eq!(c.class, "other");
    assert!(c.reason.contains("blew up"), "{}", c.reason);
    let mut bad = s.clone();
    bad[10].foot[0] = f64::NAN;
    let c = classify(&bad, bad.len() - 1, false, 0.0, 1.0, false);
    assert_eq!(c.class, "other");
    assert!(c.reason.contains("non-finite"), "{}", c.reason);
}

#[test]
fn two_footed_landings_merge_without_chaining() {
    // both feet leave together and land 2 samples apart: one touchdown (the earlier foot's)
    let mut feet = vec![(true, 0.0, true, 0.0); 3];
    feet.extend([(false, 0.1, false, 0.1); 4]);
    feet.push((true, 0.3, false, 0.3));
    feet.push((true, 0.3, false, 0.3));
    feet.extend([(true, 0.3, true, 0.3); 4]);
    let s = trajectory(&feet);
    let t = touchdowns(&s);
    assert_eq!(t.len(), 1, "{t:?}");
    assert_eq!((t[0].foot, t[0].sample), (0, 7));
    // 4 samples apart: two touchdowns
    let mut feet = vec![(true, 0.0, true, 0.0); 3];
    feet.extend([(false, 0.1, false, 0.1); 4]);
    feet.extend([(true, 0.3, false, 0.3); 4]);
    feet.extend([(true, 0.3, true, 0.3); 4]);
    assert_eq!(touchdowns(&trajectory(&feet)).len(), 2);
    // no chaining: L lands, R 2 samples later (merged), L again 2 samples after R: kept
    let mut feet = vec![(true, 0.0, true, 0.0); 3];
    feet.extend([(false, 0.1, false, 0.1); 3]);
    feet.push((true, 0.2, false, 0.2)); // 6: L lands
    feet.push((false, 0.2, false, 0.2)); // 7
    feet.push((false, 0.2, true, 0.2)); // 8: R lands (merged into 6)
    feet.push((false, 0.4, true, 0.2)); // 9
    feet.push((true, 0.4, true, 0.2)); // 10: L again, after 2 samples off
    feet.extend([(true, 0.4, true, 0.2); 3]);
    let t = touchdowns(&trajectory(&feet));
    assert_eq!(
        t.iter().map(|t| (t.sample, t.foot)).collect::<Vec<_>>(),
        vec![(6, 0), (10, 0)],
        "{t:?}"
    );
}

/// The census of a committed run's peak genome.
fn committed(dir: &str) -> Census {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    let eval = eval_from_run_json(&run, "test").unwrap();
    let peak = read_champion(&dir.join("peak.json")).unwrap();
    analyse_trial(&peak, &eval).1
}

/// (run folder, the class judged by eye, what the diagram shows)
const LABELLED: [(&str, &str, &str); 12] = [
    ("tests/data/runs/calibration/t80-c20/2R/seed9", "no step", "the left leg swings forward and never lands; falls at 0.68 s"),
    ("tests/data/runs/calibration/t80-c20/6R/seed3", "steps", "one long step of the right foot (1.1 m split), a short second one, the left never lands"),
    ("tests/data/runs/calibration/t80-c20/1R/seed0", "steps", "left, right, left: three lunging steps, then the fall"),
    ("tests/data/runs/calibration/t80-c20/2R/seed7", "steps", "one long left step, then the right foot taps in place (touchdowns under 0.1 m) for 3 s"),
    ("tests/data/runs/calibration/t80-c20/2R/seed8", "shuffle", "a long right step, then the left foot drags up in several short touchdowns"),
    ("tests/data/runs/calibration/t80-c20/7R/seed7", "hop/run", "a long left step, then the right foot hops forward with both feet off between its landings"),
    ("tests/data/runs/ablation/pnn_signs-outgoing/4R/seed0", "hop/run", "crouched bounding: both feet off between landings, the right foot always ahead"),
    ("tests/data/runs/ablation/pnn_signs-outgoing/4R/seed1", "hop/run", "two-footed hops: both feet leave and land together, flights of 0.3 s"),
    ("tests/data/runs/ablation/fall-hip/7R/seed8", "walk", "right, left, right, left: four alternating steps, the feet passing, then a collapse into a crouch (trunk tipped back)"),
    ("tests/data/runs/ablation/fall-hip/1R/seed6", "slide/skip", "one right step, then the body slides forward on both feet (the left slides 1 m)"),
    ("tests/data/runs/ablation/fall-hip/5R/seed9", "slide/skip", "one right step, then the left foot slides up 1 m without lifting"),
    ("tests/data/runs/ablation/fall-hip/5R/seed8", "shuffle", "a long right step, then the left foot comes up in small touchdowns, never passing"),
];

#[test]
fn version_2_runs_labelled_by_eye() {
    let mut wrong = Vec::new();
    for (dir, label, why) in LABELLED {
        let c = committed(dir);
        if c.class != label {
            wrong.push(format!(
                "{dir}: judged `{label}` ({why}), classified `{}` ({c:?})",
                c.class
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn foot_movements_count_what_a_person_sees_including_a_foot_still_in_the_air() {
    use gaswalk::report::census::foot_moves;
    // one step by touchdown (left: 0 -> 0.3 m), then the right foot swings 0.25 m forward and
    // is still in the air when the trial ends: one step, two foot movements
    let mut f = vec![(true, 0.0, true, 0.0); 3];
    for k in 1..=4 {
        f.push((false, 0.075 * k as f64, true, 0.0));
    }
    f.extend([(true, 0.3, true, 0.0); 3]);
    for k in 1..=5 {
        f.push((true, 0.3, false, 0.05 * k as f64));
    }
    let s = trajectory(&f);
    let c = classify(&s, s.len() - 1, false, 0.25, 1.0, false);
    assert_eq!(c.steps, 1);
    assert_eq!(c.foot_moves, 2);
    assert_eq!(foot_moves(&s), 2);
    // a shuffle of 5 cm does not count; a lift of one sample is not a flight
    let small = trajectory(&[
        (true, 0.0, true, 0.0),
        (false, 0.02, true, 0.0),
        (false, 0.04, true, 0.0),
        (true, 0.05, true, 0.0),
        (true, 0.05, false, 0.2),
        (true, 0.05, true, 0.2),
    ]);
    assert_eq!(foot_moves(&small), 0);
}
