//! The report's gait sections: the census of the runs' peak genomes and their robustness
//! (docs/model.md section 10).
use crate::files::CsvFile;
use crate::report::census::classes_text;
use crate::report::censuses::{GaitCensus, RobustnessCensus};
use crate::report::load::TypeResult;
use crate::report::numbers::plain_number;
use crate::report::output::Output;
use crate::report::tables::f2;
use std::fmt::Write;

/// The gait census per type (classes, median steps, median time up) and `gaits.csv`: every
/// run's peak genome and final best, with the cyclic detector's figures of the peak.
pub(super) fn census_section(
    md: &mut String,
    out: &mut Output,
    types_res: &[TypeResult],
    g: &GaitCensus,
    trial_s: &str,
) {
    let header = census_header();
    let mut csv = CsvFile::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let _ = writeln!(md, "## Gait census of the runs' peak genomes\n\nEach run's peak genome replayed and its trial classified (docs/model.md section 6, gait census: `no step`, `steps` = 1-3 steps, `walk`, `step-to`, `shuffle`, `hop/run`, `slide/skip` = travel mostly without steps (sliding feet, hops shorter than a step), `other` = the physics blew up). Time up: until the fall ({trial_s} s when upright at the end). Cyclic: the detector of the paper's result 1 (docs/model.md section 6). Foot movements: each foot's forward movements of at least 0.1 m from a liftoff, counted at the next touchdown or, still in the air, at the trial's end (steps count touchdowns only). Per run, peak and final best: `gaits.csv`.\n\n| type | runs | classes | median steps | median foot movements | median time up (s) | upright at the end | cyclic runs |\n|---|---|---|---|---|---|---|---|");
    for (t, row) in types_res.iter().zip(&g.rows) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            row.id,
            row.runs,
            classes_text(&row.classes),
            plain_number(row.median_steps),
            plain_number(row.median_foot_moves),
            f2(row.median_time_up),
            row.upright,
            row.cyclic
        );
        for r in &t.runs {
            csv.row(census_csv_row(t, r));
        }
    }
    let _ = writeln!(
        md,
        "\nAll {} runs: {}.\n",
        g.champions,
        classes_text(&g.classes)
    );
    // the paper's "bipeds that have traveled around 1 meter have typically taken around two
    // steps", under both counts (S of the calibration's L3, docs/model.md section 11)
    let ((s, n), (sm, nm)) = (g.near_1m, g.near_1m_by_foot_moves);
    let _ = writeln!(
        md,
        "Near 1 m (the runs whose peak lies in [0.75, 1.25] m, or [0.5, 1.5] m if fewer than 10 do): median steps {} over {n} runs counted by touchdowns, {} over {nm} runs counted by foot movements (the paper: \"bipeds that have traveled around 1 meter have typically taken around two steps\").\n",
        plain_number(s),
        plain_number(sm)
    );
    out.csv("gaits.csv", csv);
}

/// The columns of gaits.csv: the run, each champion's census (peak and final best), the
/// cyclic-gait detector's numbers on the peak genome.
fn census_header() -> Vec<String> {
    let mut header: Vec<String> = ["type", "seed", "peak_m", "final_best_m"]
        .map(String::from)
        .to_vec();
    for who in ["peak", "final"] {
        for col in [
            "class",
            "steps",
            "passes",
            "travel_m",
            "step_travel_m",
            "slide_travel_m",
            "ended",
            "duration_s",
            "speed_m_s",
            "mean_step_m",
            "duty_factor",
        ] {
            header.push(format!("{who}_{col}"));
        }
    }
    for col in [
        "cyclic",
        "touchdowns",
        "alternation",
        "forward_strides",
        "mean_stride_m",
        "stride_cv",
        "hip_autocorrelation",
        "verdict",
        "peak_foot_moves",
        "final_foot_moves",
    ] {
        header.push(col.to_string());
    }
    header
}

/// One run's row of gaits.csv, in [`census_header`]'s order.
fn census_csv_row(t: &TypeResult, r: &super::load::RunResult) -> Vec<String> {
    let g = r.gait.as_ref().expect("analysed");
    let mut row = vec![
        t.net.id.to_string(),
        r.seed.to_string(),
        r.peak.fitness.to_string(),
        r.final_best.fitness.to_string(),
    ];
    for c in [&r.census, &r.final_census] {
        let c = c.as_ref().expect("analysed");
        let class = if c.reason.is_empty() {
            c.class.to_string()
        } else {
            format!("{} ({})", c.class, c.reason)
        };
        row.extend([
            class,
            c.steps.to_string(),
            c.passes.to_string(),
            format!("{:.3}", c.travel),
            format!("{:.3}", c.step_travel),
            format!("{:.3}", c.slide_travel),
            if c.upright {
                "upright".into()
            } else {
                "fell".into()
            },
            format!("{:.3}", c.duration),
            format!("{:.3}", c.speed),
            format!("{:.3}", c.mean_step),
            format!("{:.3}", c.duty_factor),
        ]);
    }
    row.extend([
        g.cyclic.to_string(),
        g.touchdowns.to_string(),
        format!("{:.3}", g.alternation),
        format!("{:.3}", g.forward_strides),
        format!("{:.3}", g.mean_stride_m),
        format!("{:.3}", g.stride_cv),
        format!("{:.3}", g.hip_autocorrelation),
        g.verdict.clone(),
        r.census.as_ref().map_or(0, |c| c.foot_moves).to_string(),
        r.final_census
            .as_ref()
            .map_or(0, |c| c.foot_moves)
            .to_string(),
    ]);
    row
}

/// The robustness census: robustness.csv (every run's peak genome under each change) and a
/// section of report.md (per type the median fraction kept; the extended-trial statement).
pub(super) fn robustness_section(
    md: &mut String,
    out: &mut Output,
    types_res: &[TypeResult],
    c: &RobustnessCensus,
) {
    use super::robustness::ROBUST;
    // every number and name from the runs' own settings (a report is one experiment; pooled
    // with --allow-mixed, the first run's, and each run is changed relative to its own)
    let names = &c.names;
    let (t, x) = (&names.trial_s, &names.extended_s);
    let (up_t, up_x) = (format!("upright_{t}s"), format!("upright_{x}s"));
    let mut header = vec!["type", "seed", "peak_m"];
    header.extend(names.columns.iter().map(String::as_str));
    header.extend(["kept", "robust", up_t.as_str(), up_x.as_str()]);
    let mut csv = CsvFile::new(&header);
    let _ = writeln!(
        md,
        "## Robustness census\n\nEvery run's peak genome replayed under small changes of the simulation, one at a time (docs/model.md section 10): the physics step halved ({}), the friction coefficient {} and {} ({} in the run), the ground twice and half as stiff. Kept: the worst of the five ratios changed fitness / fitness, floored at 0; robust: kept >= {ROBUST}.{} The trial extended to {x} s is reported apart (`robustness.csv` has every number).\n\n| type | runs | median kept | robust | upright at {t} s | of those, at {x} s |\n|---|---|---|---|---|---|",
        names.labels[0],
        names.labels[1].trim_start_matches("friction "),
        names.labels[2].trim_start_matches("friction "),
        names.friction,
        if c.varied {
            " Under evaluation `varied` each change is a single trial of the paper's protocol and the fitness divided by is the nominal trial's (`peak_m` in robustness.csv), so that these numbers compare with a paper-protocol study's."
        } else {
            ""
        }
    );
    for (t, row) in types_res.iter().zip(&c.rows) {
        let rs = t.runs.iter().filter_map(|r| r.robustness.as_ref());
        for (r, rb) in t.runs.iter().zip(rs) {
            let mut line = vec![
                t.net.id.to_string(),
                r.seed.to_string(),
                rb.fitness.to_string(),
            ];
            line.extend(rb.changed.iter().map(|f| f.to_string()));
            line.push(rb.kept.map_or(String::new(), |k| format!("{k:.3}")));
            line.push(rb.robust().to_string());
            line.push(rb.upright.to_string());
            line.push(rb.upright_extended.to_string());
            csv.row(line);
        }
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            row.id,
            row.runs,
            if row.median_kept.is_finite() {
                format!("{:.2}", row.median_kept)
            } else {
                "-".into()
            },
            row.robust,
            row.upright,
            row.upright_extended
        );
    }
    let _ = writeln!(
        md,
        "\nAll {} champions: median kept {:.2}; {} robust.\n",
        c.champions, c.median_kept, c.robust
    );
    let (holds, evidence) = &c.extended;
    let _ = writeln!(
        md,
        "**An extra statement, not one of the eleven: \"GasNets' gaits continue when the trial is extended\"** (the paper's conclusion: \"the evolved GasNets discovered more stable gaits (that continued if the trial period was extended)\"). Criterion, written before it was computed (docs/model.md section 10): at least one champion of the GasNet types 6R, 7R, 10I, 11I, 12I is upright at the end of its {t} s trial; at least half of those are still upright at {x} s; and that fraction is at least the other types' (over their champions upright at {t} s, if any). **{}.** {evidence}.\n",
        match holds {
            None => format!("cannot be judged (no GasNet champion is upright at {t} s)"),
            Some(true) => "holds".to_string(),
            Some(false) => "does not hold".to_string(),
        }
    );
    out.csv("robustness.csv", csv);
}
