//! The report of a sweep folder: every variant's own report, then `sweep.md` / `sweep.csv`
//! side by side (SPEC 11's scale figures and loss, speed and stride of the best walker,
//! cyclic gaits, Spearman correlations, principal results as a matrix), the choice of a body
//! when the sweep asks for SPEC 11's, comparisons with a reference variant, and a plot.

use super::principal::Verdict;
use super::stats::mann_whitney;
use super::{write_report_summary, Summary};
use crate::error::{Error, Result};
use crate::files::{read_to_string, write_atomic, CsvFile};
use crate::sweep::{Sweep, Variant, SWEEP_FILE};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The paper's scale (SPEC 11): best Table 2 peak, median Table 2 peak, median Table 3 mean.
pub const PAPER_SCALE: [f64; 3] = [2.63, 1.23, 0.91];
/// Values below this count as this in the loss (m).
pub const LOSS_FLOOR: f64 = 0.01;
/// Losses closer than this are a tie, won by the stronger actuator.
pub const LOSS_TIE: f64 = 0.05;

/// SPEC 11's three terms |ln(ours / paper's)|.
pub fn loss_terms(s: &Summary) -> [f64; 3] {
    let ours = [s.peak_max, s.peak_median, s.mean_median];
    std::array::from_fn(|k| (ours[k].max(LOSS_FLOOR) / PAPER_SCALE[k]).ln().abs())
}

pub fn loss(s: &Summary) -> f64 {
    loss_terms(s).iter().sum()
}

/// The actuator strength of a variant: (torque limit, stiffness) of the hips.
fn strength(v: &Variant) -> (f64, f64) {
    let m = &v.settings.eval.model;
    (m.hip_torque_limit, m.hip_stiffness)
}

/// SPEC 11's rule among the candidates with complete studies: the lowest loss; within
/// [`LOSS_TIE`] of it, the stronger actuator (higher torque limit, then higher stiffness).
pub fn choose<'a>(rows: &[(&'a Variant, f64)]) -> Option<&'a Variant> {
    let best = rows.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    rows.iter()
        .filter(|r| r.1 <= best + LOSS_TIE)
        .max_by(|a, b| {
            let (sa, sb) = (strength(a.0), strength(b.0));
            sa.0.total_cmp(&sb.0).then(sa.1.total_cmp(&sb.1))
        })
        .map(|r| r.0)
}

/// The midpoint candidates of SPEC 11's second round around `chosen`, with their losses,
/// when that round has been run: the nearest candidate on each side of it (same stiffness)
/// is the midpoint of `chosen` and the next one. Conservative: None (the report then says the
/// round is still asked for) when a side is missing or its neighbour is no such midpoint, and
/// when the best is itself one of the midpoints. With SPEC 11's grid (40, 60, 80, 100, 150,
/// unlimited) no grid point passes before its round has been run.
fn midpoints_run(chosen: &Variant, rows: &[(&Variant, f64)]) -> Option<Vec<String>> {
    let (tau, k) = strength(chosen);
    let mut same_k: Vec<(f64, &Variant, f64)> = rows
        .iter()
        .filter(|r| strength(r.0).1 == k)
        .map(|r| (strength(r.0).0, r.0, r.1))
        .collect();
    same_k.sort_by(|a, b| a.0.total_cmp(&b.0));
    let at = same_k.iter().position(|r| r.0 == tau)?;
    let is_mid = |m: usize, a: usize, b: usize| (same_k[a].0 + same_k[b].0) == 2.0 * same_k[m].0;
    let name = |m: usize| format!("{} (L = {:.3})", same_k[m].1.name, same_k[m].2);
    let below = at >= 2 && is_mid(at - 1, at, at - 2);
    let above = at + 2 < same_k.len() && is_mid(at + 1, at, at + 2);
    // both sides required: at the end of an evenly spaced grid the grid's own next point
    // looks like a midpoint (40, 60, 80: 60 is the midpoint of 40 and 80)
    if below && above {
        return Some(vec![name(at - 1), name(at + 1)]);
    }
    // A best that is itself one of the added midpoints cannot be told from a grid point by
    // the values alone (80 is also the midpoint of the grid's 60 and 100): no claim then.
    None
}

fn settings_text(v: &Variant) -> String {
    let t = v.own.to_string();
    let flat: Vec<String> = t
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('['))
        .map(|l| l.replace(" = ", "="))
        .collect();
    if flat.is_empty() {
        "(defaults)".into()
    } else {
        flat.join(", ")
    }
}

fn f(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "-".into()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.2}"))
}

/// Write every variant's report under `out/<variant>/` and the sweep's tables in `out`.
pub fn write_sweep_report(dir: &Path, out: &Path, figures: bool) -> Result<PathBuf> {
    let file = dir.join(SWEEP_FILE);
    let sweep = Sweep::parse(&read_to_string(&file)?, &file.display().to_string())?;
    let mut rows: Vec<(&Variant, Option<Summary>)> = Vec::new();
    for v in &sweep.variants {
        let vdir = dir.join(&v.name);
        let has_runs = vdir.is_dir() && super::load(&vdir).is_ok();
        if !has_runs {
            crate::say!("{}: no finished runs yet", vdir.display());
            rows.push((v, None));
            continue;
        }
        crate::say!("report of variant {}", v.name);
        // tables only: a variant's figures come from `gaswalk report <dir>/<variant>`
        let (_, s) = write_report_summary(&vdir, &out.join(&v.name).join("report"), false, None)?;
        rows.push((v, Some(s)));
    }
    if rows.iter().all(|r| r.1.is_none()) {
        return Err(Error::Input(format!(
            "{}: no variant has finished runs yet (run `gaswalk sweep` first)",
            dir.display()
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| crate::error::io_err(out, e))?;
    let expected_runs = crate::settings::parse_types(&sweep.types)?.len()
        * crate::settings::parse_seeds(&sweep.seeds)?.len();
    let mut md = String::new();
    let mut header: Vec<String> = "variant,candidate,settings,runs,peak_max_m,peak_median_m,mean_median_m,loss,loss_peak_max,loss_peak_median,loss_mean_median,best_speed_m_s,best_stride_m,cyclic_fraction,rho_table2,rho_table3,results_hold"
        .split(',')
        .map(String::from)
        .collect();
    header.extend((1..=11).map(|k| format!("result_{k}")));
    let mut csv = CsvFile::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let width = header.len();
    let _ = writeln!(md, "# Sweep report\n\nSweep folder `{}` ({} variants; grid: types `{}`, seeds `{}`). Each variant's report (tables): `<variant>/report/report.md`; its figures: `gaswalk report <folder>/<variant>`.\n", dir.display(), sweep.variants.len(), sweep.types, sweep.seeds);
    let _ = writeln!(md, "Scale figures (docs/model.md section 11): P_max = highest Table 2 peak, P_med = median of the Table 2 peaks, M_med = median of the Table 3 means; the paper's: 2.63, 1.23, 0.91 m. Loss L = |ln(P_max/2.63)| + |ln(P_med/1.23)| + |ln(M_med/0.91)| (values below 0.01 m count as 0.01 m). Speed and stride: the study's best peak genome (fitness over the time it walked; mean stride of its gait). Spearman rho against the paper's Table 2 peaks and Table 3 means.\n");
    let ceiling = rows.iter().find_map(|r| r.1.as_ref()).map(|s| s.ceiling);
    if let Some((c2, c3)) = ceiling {
        let _ = writeln!(md, "Replication ceiling of the Spearman correlations (an exact replication of the paper, parametric bootstrap of its own tables; see any variant's report for the model): Table 2 {}, Table 3 {}.\n", c2.text(), c3.text());
    }
    let _ = writeln!(md, "| variant | settings | runs | P_max | P_med | M_med | L | speed (m/s) | stride (m) | cyclic | rho T2 | rho T3 | results hold |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut losses: Vec<(&Variant, f64)> = Vec::new();
    for (v, s) in &rows {
        let name = if v.candidate {
            v.name.clone()
        } else {
            format!("{} (robustness)", v.name)
        };
        let Some(s) = s else {
            let _ = writeln!(
                md,
                "| {name} | {} | 0 | not run yet | | | | | | | | | |",
                settings_text(v)
            );
            let mut row = vec![
                v.name.clone(),
                v.candidate.to_string(),
                settings_text(v),
                "0".into(),
            ];
            row.resize(width, String::new());
            csv.row(row);
            continue;
        };
        let terms = loss_terms(s);
        let l = loss(s);
        let complete = s.runs == expected_runs;
        if v.candidate && complete {
            losses.push((v, l));
        }
        let holds = s.verdicts.iter().filter(|x| **x == Verdict::Holds).count();
        let _ = writeln!(
            md,
            "| {name} | {} | {}{} | {} | {} | {} | {} | {} | {} | {:.0} % | {} | {} | {} of {} |",
            settings_text(v),
            s.runs,
            if complete { "" } else { " (incomplete)" },
            f(s.peak_max, 2),
            f(s.peak_median, 2),
            f(s.mean_median, 2),
            f(l, 3),
            f(s.best_speed, 2),
            f(s.best_stride, 2),
            100.0 * s.cyclic_fraction,
            opt(s.rho_peak),
            opt(s.rho_mean),
            holds,
            s.verdicts.len()
        );
        let mut row = vec![
            v.name.clone(),
            v.candidate.to_string(),
            settings_text(v),
            s.runs.to_string(),
            s.peak_max.to_string(),
            s.peak_median.to_string(),
            s.mean_median.to_string(),
            l.to_string(),
            terms[0].to_string(),
            terms[1].to_string(),
            terms[2].to_string(),
            s.best_speed.to_string(),
            s.best_stride.to_string(),
            s.cyclic_fraction.to_string(),
            s.rho_peak.map_or(String::new(), |x| x.to_string()),
            s.rho_mean.map_or(String::new(), |x| x.to_string()),
            holds.to_string(),
        ];
        row.extend(s.verdicts.iter().map(|x| x.text().to_string()));
        row.resize(width, String::new());
        csv.row(row);
    }
    // ---- the matrix of verdicts ----
    let judged: Vec<&(&Variant, Option<Summary>)> = rows.iter().filter(|r| r.1.is_some()).collect();
    let _ = write!(md, "\n## Principal results by variant\n\nH = holds, - = does not hold, ? = cannot be judged (the criteria of docs/model.md section 10; statements in any variant's `principal_results.md`).\n\n| result |");
    for (v, _) in &judged {
        let _ = write!(md, " {} |", v.name);
    }
    let _ = write!(md, "\n|---|");
    for _ in &judged {
        let _ = write!(md, "---|");
    }
    md.push('\n');
    for k in 0..11 {
        let _ = write!(md, "| {} |", k + 1);
        for (_, s) in &judged {
            let v = s.as_ref().expect("judged").verdicts.get(k).copied();
            let _ = write!(
                md,
                " {} |",
                match v {
                    Some(Verdict::Holds) => "H",
                    Some(Verdict::DoesNotHold) => "-",
                    _ => "?",
                }
            );
        }
        md.push('\n');
    }
    // ---- SPEC 11's choice ----
    if sweep.choose {
        let _ = writeln!(md, "\n## The choice (docs/model.md section 11)\n");
        let incomplete: Vec<&str> = rows
            .iter()
            .filter(|(v, s)| v.candidate && s.as_ref().is_none_or(|s| s.runs != expected_runs))
            .map(|(v, _)| v.name.as_str())
            .collect();
        if !incomplete.is_empty() {
            let _ = writeln!(md, "Not yet: candidate(s) {} have no complete study. The rule chooses only among all candidates complete.\n", incomplete.join(", "));
        } else if let Some(c) = choose(&losses) {
            let best = losses.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
            let tied: Vec<String> = losses
                .iter()
                .filter(|r| r.1 <= best + LOSS_TIE)
                .map(|r| format!("{} (L = {:.3})", r.0.name, r.1))
                .collect();
            let _ = writeln!(md, "Lowest loss: {best:.3}. Candidates within {LOSS_TIE} of it: {}. Chosen by the rule (the stronger actuator among them): **{}**.", tied.join(", "), c.name);
            if best > 0.5 {
                match midpoints_run(c, &losses) {
                    Some(mids) if !mids.is_empty() => {
                        let _ = writeln!(md, "\nThe lowest L exceeds 0.5, so the rule adds the midpoints of tau_max beside the best (same k) and chooses again among all: they are in, {}; the choice above is made among all {} candidates and is final (the rule adds midpoints once).", mids.join(", "), losses.len());
                    }
                    _ => {
                        let _ = writeln!(md, "\nThe lowest L exceeds 0.5: the calibration rule asks for the two midpoints of tau_max beside the best one (same k) to be run and the choice made again among all.");
                    }
                }
            }
            let _ = writeln!(md, "\nRanks, Spearman correlations and principal results did not enter the choice: they are the test.");
        }
    }
    // ---- comparisons with the reference ----
    if let Some(reference) = &sweep.reference {
        let base = rows
            .iter()
            .find(|r| &r.0.name == reference)
            .and_then(|r| r.1.as_ref());
        if let Some(base) = base {
            let _ = writeln!(md, "\n## What moves against the reference `{reference}`\n\nPer variant, the three types whose Table 2 peak and the three whose Table 3 mean move most (ratio to the reference's; Mann-Whitney p of the ten final bests against the reference's).\n\n| variant | Table 2 peak: largest moves | Table 3 mean: largest moves |\n|---|---|---|");
            for (v, s) in rows.iter().filter(|r| &r.0.name != reference) {
                let Some(s) = s else { continue };
                let moves = |which: usize| -> String {
                    let mut m: Vec<(f64, String)> = s
                        .per_type
                        .iter()
                        .filter_map(|(id, peak, mean, finals)| {
                            let b = base.per_type.iter().find(|b| b.0 == *id)?;
                            let (ours, theirs) = if which == 2 {
                                (*peak, b.1)
                            } else {
                                (*mean, b.2)
                            };
                            let ratio = ours.max(LOSS_FLOOR) / theirs.max(LOSS_FLOOR);
                            let p = mann_whitney(finals, &b.3).p;
                            Some((
                                ratio.ln().abs(),
                                format!("{id} x{ratio:.2} (p {})", super::stats::p_text(p)),
                            ))
                        })
                        .collect();
                    m.sort_by(|a, b| b.0.total_cmp(&a.0));
                    m.into_iter()
                        .take(3)
                        .map(|x| x.1)
                        .collect::<Vec<_>>()
                        .join("; ")
                };
                let _ = writeln!(md, "| {} | {} | {} |", v.name, moves(2), moves(3));
            }
        }
    }
    if figures {
        let bars: Vec<(String, f64, usize)> = rows
            .iter()
            .filter_map(|(v, s)| {
                let s = s.as_ref()?;
                Some((
                    v.name.clone(),
                    loss(s),
                    s.verdicts.iter().filter(|x| **x == Verdict::Holds).count(),
                ))
            })
            .collect();
        super::plots::sweep_bars(&out.join("sweep"), &bars)?;
        let _ = writeln!(md, "\n![loss and principal results per variant](sweep.png)\n\nTop: the calibration loss L per variant (docs/model.md section 11) (lower = closer to the paper's scale). Bottom: how many of the paper's eleven principal results hold.");
    }
    csv.write(&out.join("sweep.csv"))?;
    let path = out.join("sweep.md");
    write_atomic(&path, md.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::midpoints_run;
    use crate::settings::Settings;
    use crate::sweep::Variant;

    fn variant(tau: f64, k: f64) -> Variant {
        let mut settings = Settings::default();
        settings.eval.model.hip_torque_limit = tau;
        settings.eval.model.hip_stiffness = k;
        Variant {
            name: format!("t{tau}-k{k}"),
            settings,
            own: toml::Table::new(),
            candidate: true,
        }
    }

    /// The grid 40, 60, 80, 100 at k = 300 with the best at 80: the round counts as run once
    /// both 70 and 90 are in, not with one, and not before (80 is the grid's own midpoint of
    /// 60 and 100); never at the end of a grid or for a best that is itself a midpoint.
    #[test]
    fn the_midpoint_round_is_recognised() {
        let grid: Vec<Variant> = [40.0, 60.0, 80.0, 100.0, 70.0, 90.0]
            .iter()
            .map(|&t| variant(t, 300.0))
            .chain([variant(80.0, 150.0)])
            .collect();
        let rows = |taus: &[f64]| -> Vec<(&Variant, f64)> {
            grid.iter()
                .filter(|v| {
                    v.settings.eval.model.hip_stiffness != 300.0
                        || taus.contains(&v.settings.eval.model.hip_torque_limit)
                })
                .map(|v| (v, 1.0))
                .collect()
        };
        let best80 = &grid[2];
        assert_eq!(
            midpoints_run(best80, &rows(&[40.0, 60.0, 80.0, 100.0])),
            None
        );
        assert_eq!(
            midpoints_run(best80, &rows(&[40.0, 60.0, 70.0, 80.0, 100.0])),
            None
        );
        let both = midpoints_run(best80, &rows(&[40.0, 60.0, 70.0, 80.0, 90.0, 100.0]))
            .expect("round run");
        assert_eq!(both.len(), 2, "{both:?}");
        assert!(both[0].starts_with("t70-k300") && both[1].starts_with("t90-k300"));
        // 70 chosen after the round: not recognised (no claim of finality is made)
        let best70 = &grid[4];
        assert_eq!(
            midpoints_run(best70, &rows(&[40.0, 60.0, 70.0, 80.0, 90.0, 100.0])),
            None
        );
        // the best at the end of the grid: no claim (its grid neighbour looks like a midpoint)
        let best100 = &grid[3];
        assert_eq!(
            midpoints_run(best100, &rows(&[40.0, 60.0, 80.0, 100.0])),
            None
        );
        // SPEC 11's own grid, before any midpoint: no best passes
        let spec = [40.0, 60.0, 80.0, 100.0, 150.0, 1e9];
        let spec_grid: Vec<Variant> = spec.iter().map(|&t| variant(t, 300.0)).collect();
        let spec_rows: Vec<(&Variant, f64)> = spec_grid.iter().map(|v| (v, 1.0)).collect();
        for best in &spec_grid {
            assert_eq!(midpoints_run(best, &spec_rows), None, "{}", best.name);
        }
    }
}
