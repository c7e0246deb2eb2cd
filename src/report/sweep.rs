//! The report of a sweep folder: every variant's own report, then `sweep.md` / `sweep.csv`
//! side by side (the calibration losses of docs/model.md section 11 with their terms, the
//! gait census, speed and stride of the best walker, cyclic gaits, Spearman correlations,
//! principal results as a matrix), the choice of a body when the sweep asks for one,
//! comparisons with a reference variant, and a plot.

use super::calibration::{
    self, choose, choose_v3, loss, loss_terms, midpoints_run, L3, LOSS_FLOOR, LOSS_TIE,
};
use super::census::CLASSES;
use super::principal::Verdict;
use super::stats::mann_whitney;
use super::{write_report_summary, Summary};
use crate::error::{Error, Result};
use crate::files::{read_to_string, write_atomic, CsvFile};
use crate::records::archived::SWEEP_FILE;
use crate::report::output::Output;
use crate::sweep::{Choice, Sweep, Variant};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Version 2's choice: the lowest L, ties to the stronger actuator, midpoints once.
fn choice_v2(md: &mut String, losses: &[(&Variant, f64)]) {
    let _ = writeln!(
        md,
        "\n## The choice (docs/model.md section 11, version 2)\n"
    );
    let Some(c) = choose(losses) else { return };
    let best = losses.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let tied: Vec<String> = losses
        .iter()
        .filter(|r| r.1 <= best + LOSS_TIE)
        .map(|r| format!("{} (L = {:.3})", r.0.name, r.1))
        .collect();
    let _ = writeln!(md, "Lowest loss: {best:.3}. Candidates within {LOSS_TIE} of it: {}. Chosen by the rule (the stronger actuator among them): **{}**.", tied.join(", "), c.name);
    if best > 0.5 {
        match midpoints_run(c, losses) {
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

/// Version 3's choice: candidates within [`LOSS_TIE`] of the lowest L3, then the stronger
/// actuator, then the faster servo; and beside it the same rule on L3 without its D term.
fn choice_v3(md: &mut String, losses: &[(&Variant, L3)], sweep: &Sweep) {
    let _ = writeln!(
        md,
        "\n## The choice (docs/model.md section 11, version 3)\n"
    );
    for (label, value) in [
        ("L3", L3::total as fn(&L3) -> f64),
        ("L3 without its duration term", L3::without_duration),
        (
            "L3 with S counted by foot movements (a reading beside, never the choice)",
            L3::with_foot_moves,
        ),
    ] {
        let rows: Vec<(&Variant, f64)> = losses.iter().map(|(v, x)| (*v, value(x))).collect();
        let Some(c) = choose_v3(&rows) else { continue };
        let best = rows.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        let tied: Vec<String> = rows
            .iter()
            .filter(|r| r.1 <= best + LOSS_TIE)
            .map(|r| format!("{} ({:.3})", r.0.name, r.1))
            .collect();
        let _ = writeln!(md, "By {label}: lowest {best:.3}; within {LOSS_TIE} of it: {}; chosen (the higher torque limit, then the lower damping): **{}**.\n", tied.join(", "), c.name);
    }
    // the damping bound of the bodies of the grid (docs/model.md section 1, the damping bound)
    let mut bounds: Vec<String> = Vec::new();
    for v in &sweep.variants {
        let b = gaswalk_kernels::biped::inertia::inertia_bound(&v.settings.eval.model);
        let text = format!(
            "c_max = {} N m s/rad (I_min = {:.4} kg m^2)",
            super::numbers::plain_number(b.c_max),
            b.i_min
        );
        if !bounds.contains(&text) {
            bounds.push(text);
        }
    }
    let _ = writeln!(md, "Damping bound of the grid's bodies: {}; every grid damping lies within it (a value above would have been refused).\n\nRanks, Spearman correlations, principal results, Mann-Whitney tests and the census classes of particular types did not enter the choice: they are the test.", bounds.join("; "));
}

/// A variant's own settings in one line, `key=value` as the sweep file writes them (`model.`
/// left off, other tables' keys prefixed: `ga.grid=6`).
fn settings_text(v: &Variant) -> String {
    let t = v.own.to_string();
    let mut table = String::new();
    let mut flat: Vec<String> = Vec::new();
    for l in t.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(name) = l.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            table = name.to_string();
            continue;
        }
        let pair = l.replace(" = ", "=");
        flat.push(if table.is_empty() || table == "model" {
            pair
        } else {
            format!("{table}.{pair}")
        });
    }
    if flat.is_empty() {
        "(defaults)".into()
    } else {
        flat.join(", ")
    }
}

/// A variant's own settings as dotted keys and values (`model.` left off), in file order.
fn own_settings(v: &Variant) -> Vec<(String, String)> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut Vec<(String, String)>) {
        for (k, value) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match value {
                toml::Value::Table(inner) => walk(inner, &key, out),
                toml::Value::String(x) => out.push((key, x.clone())),
                other => out.push((key, other.to_string())),
            }
        }
    }
    let mut out = Vec::new();
    walk(&v.own, "", &mut out);
    out.into_iter()
        .map(|(k, x)| {
            (
                k.strip_prefix("model.").map_or(k.clone(), str::to_string),
                x,
            )
        })
        .collect()
}

/// The columns that say what each variant is: the calibration's actuator (tau_max, c) for
/// a sweep that chooses a body; otherwise one column per setting the variants set (a
/// variant that leaves one to `[base]` shows "base"), or a single column of each variant's
/// own settings when they set more than four between them.
enum SettingColumns {
    Actuator,
    Keys(Vec<String>),
    Text,
}

impl SettingColumns {
    fn of(sweep: &Sweep) -> SettingColumns {
        if sweep.choose.is_some() {
            return SettingColumns::Actuator;
        }
        let mut keys: Vec<String> = Vec::new();
        for v in &sweep.variants {
            for (k, _) in own_settings(v) {
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
        }
        match keys.len() {
            0 => SettingColumns::Text,
            n if n <= 4 => SettingColumns::Keys(keys),
            _ => SettingColumns::Text,
        }
    }

    fn header(&self) -> Vec<String> {
        match self {
            SettingColumns::Actuator => vec!["tau_max".into(), "c".into()],
            SettingColumns::Keys(keys) => keys.clone(),
            SettingColumns::Text => vec!["settings".into()],
        }
    }

    fn cells(&self, v: &Variant) -> Vec<String> {
        match self {
            SettingColumns::Actuator => {
                let (tau, _, c) = calibration::actuator(v);
                vec![
                    super::numbers::plain_number(tau),
                    super::numbers::plain_number(c),
                ]
            }
            SettingColumns::Keys(keys) => {
                let own = own_settings(v);
                keys.iter()
                    .map(|k| {
                        own.iter()
                            .find(|(key, _)| key == k)
                            .map_or("base".into(), |(_, x)| x.clone())
                    })
                    .collect()
            }
            SettingColumns::Text => vec![settings_text(v)],
        }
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

/// A correlation with our own 5-95 % range beside it.
fn with_range(v: Option<f64>, r: &super::ceiling::Ceiling) -> String {
    // no correlation (below 5 types): no range of it either
    if v.is_some() && r.median.is_finite() {
        format!("{} ({:.2} to {:.2})", opt(v), r.p05, r.p95)
    } else {
        opt(v)
    }
}

/// Write every variant's report under `out/<variant>/` and the sweep's tables in `out`.
pub fn write_sweep_report(dir: &Path, out: &Path, figures: bool) -> Result<PathBuf> {
    let file = dir.join(SWEEP_FILE);
    let sweep = Sweep::parse(&read_to_string(&file)?, &file.display().to_string())?;
    let rows = variant_reports(dir, out, &sweep)?;
    crate::files::create_dir(out)?;
    let mut made = Output::new();
    let expected_runs = sweep.grid.types.len() * sweep.grid.seeds.len();
    let mut md = String::new();
    // the comparisons with the paper need its design (every type, 10 runs, 200 generations,
    // 20 s trials): a sweep whose studies all miss it says so instead of giving numbers
    let none_judged = rows
        .iter()
        .filter_map(|r| r.1.as_ref())
        .all(|s| !s.design_gaps.is_empty());
    let csv_columns = CsvColumns::of(&sweep, !none_judged);
    let header = csv_columns.header();
    let mut csv = CsvFile::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let _ = writeln!(md, "# Sweep report\n\nSweep folder `{}` ({} variants; grid: types `{}`, seeds `{}`). Each variant's report (tables): `<variant>/report/report.md`; its figures: `gaswalk report <folder>/<variant>`.\n", dir.display(), sweep.variants.len(), sweep.types, sweep.seeds);
    if sweep.choose.is_some() {
        let _ = writeln!(md, "Losses (docs/model.md section 11). L3 = (1/14) sum |ln(P_(i)/P*_(i))| + (1/14) sum |ln(M_(i)/M*_(i))| + |ln(S/2)| + |ln(D/15)|: the sorted Table 2 peaks and Table 3 means against the paper's, S the median steps of the peak genomes near 1 m (n: how many runs), D the mean time up (s) of the best runs of the two types with the highest peaks. Version 2's L = |ln(P_max/2.63)| + |ln(P_med/1.23)| + |ln(M_med/0.91)|. Values below 0.01 m count as 0.01 m. Speed and stride: the study's best peak genome (fitness over the time it was up; mean stride of its gait). Spearman rho against the paper's Table 2 peaks and Table 3 means.\n");
    }
    let _ = writeln!(md, "{}\n", walking_line(&rows));
    let ceiling = rows.iter().find_map(|r| r.1.as_ref()).map(|s| s.ceiling);
    let gaps = rows
        .iter()
        .filter_map(|r| r.1.as_ref())
        .map(|s| &s.design_gaps)
        .find(|g| !g.is_empty());
    if let (true, Some(g)) = (none_judged, gaps) {
        let _ = writeln!(md, "**Not the paper's design** ({}): the replication ceiling, the rank correlations against it and the paper's eleven principal results cannot be judged on this sweep; the numbers below compare the variants with each other.\n", g.join(", "));
    } else if let Some((c2, c3)) = ceiling {
        let _ = writeln!(md, "Replication ceiling of the Spearman correlations (an exact replication of the paper, parametric bootstrap of its own tables; see any variant's report for the model): Table 2 {}, Table 3 {}.\n", c2.text(), c3.text());
    }
    let columns = SettingColumns::of(&sweep);
    let mut head = vec!["variant".to_string()];
    head.extend(columns.header());
    head.push("runs".into());
    if sweep.choose.is_some() {
        head.extend(
            [
                "L3 = peaks + means + steps + duration",
                "S (n)",
                "D (s)",
                "L (v2)",
            ]
            .map(String::from),
        );
    }
    head.extend(
        [
            "P_max",
            "speed (m/s)",
            "cyclic",
            "rho T2 (ours 5-95 %)",
            "rho T3 (ours 5-95 %)",
            "results hold",
        ]
        .map(String::from),
    );
    let _ = writeln!(
        md,
        "| {} |\n|{}",
        head.join(" | "),
        "---|".repeat(head.len())
    );
    let mut census_md = census_header(sweep.choose.is_some());
    let mut losses: Vec<(&Variant, f64)> = Vec::new();
    let mut losses_v3: Vec<(&Variant, L3)> = Vec::new();
    for (v, s) in &rows {
        let Some(s) = s else {
            let mut cells = vec![display_name(v)];
            cells.extend(columns.cells(v));
            cells.extend(["0".into(), "not run yet".into()]);
            cells.resize(head.len(), String::new());
            let _ = writeln!(md, "| {} |", cells.join(" | "));
            let mut row = csv_columns.variant_cells(v, 0);
            row.resize(header.len(), String::new());
            csv.row(row);
            continue;
        };
        let peaks: Vec<f64> = s.per_type.iter().map(|t| t.1).collect();
        let means: Vec<f64> = s.per_type.iter().map(|t| t.2).collect();
        let l3 = calibration::l3(&peaks, &means, &s.peak_runs);
        let complete = s.runs == expected_runs;
        if v.candidate && complete {
            losses.push((v, loss(s)));
            if let Some(x) = l3 {
                losses_v3.push((v, x));
            }
        }
        loss_row(
            &mut md,
            &columns.cells(v),
            sweep.choose.is_some(),
            v,
            s,
            l3,
            complete,
        );
        census_row(&mut census_md, v, s);
        let mut row = csv_columns.row(v, s, l3);
        row.resize(header.len(), String::new());
        csv.row(row);
    }
    md.push_str(&census_md);
    verdict_matrix(&mut md, &rows);
    // ---- the calibration's choice ----
    let incomplete: Vec<&str> = rows
        .iter()
        .filter(|(v, s)| v.candidate && s.as_ref().is_none_or(|s| s.runs != expected_runs))
        .map(|(v, _)| v.name.as_str())
        .collect();
    match sweep.choose {
        None => {}
        Some(_) if !incomplete.is_empty() => {
            let _ = writeln!(md, "\n## The choice (docs/model.md section 11)\n\nNot yet: candidate(s) {} have no complete study. The rule chooses only among all candidates complete.\n", incomplete.join(", "));
        }
        Some(Choice::V2) => choice_v2(&mut md, &losses),
        Some(Choice::V3) => choice_v3(&mut md, &losses_v3, &sweep),
    }
    if let Some(reference) = &sweep.reference {
        reference_moves(&mut md, reference, &rows);
    }
    if figures && none_judged {
        let _ = writeln!(md, "\nNo sweep.png: its two panels (the calibration loss against the paper's tables, the paper's principal results that hold) cannot be judged on a design that is not the paper's.");
    } else if figures {
        sweep_plot(
            &mut md,
            &mut made,
            &sweep,
            &rows,
            &losses,
            &losses_v3,
            &incomplete,
        )?;
    }
    made.csv("sweep.csv", csv);
    made.write_into(out)?;
    let path = out.join("sweep.md");
    write_atomic(&path, md.as_bytes())?;
    Ok(path)
}

/// Each variant's report (tables only: a variant's figures come from `gaswalk report
/// <dir>/<variant>`) and its summary; `None` for a variant without finished runs.
fn variant_reports<'a>(
    dir: &Path,
    out: &Path,
    sweep: &'a Sweep,
) -> Result<Vec<(&'a Variant, Option<Summary>)>> {
    let mut rows = Vec::new();
    for v in &sweep.variants {
        let vdir = dir.join(&v.name);
        let has_runs = vdir.is_dir() && super::load::load(&vdir).is_ok();
        if !has_runs {
            crate::say!("{}: no finished runs yet", vdir.display());
            rows.push((v, None));
            continue;
        }
        crate::say!("report of variant {}", v.name);
        let (_, s) =
            write_report_summary(&vdir, &out.join(&v.name).join("report"), false, None, false)?;
        rows.push((v, Some(s)));
    }
    if rows.iter().all(|r| r.1.is_none()) {
        return Err(Error::Input(format!(
            "{}: no variant has finished runs yet (run `gaswalk sweep` first)",
            dir.display()
        )));
    }
    Ok(rows)
}

/// A variant as the tables name it (a robustness variant says so).
fn display_name(v: &Variant) -> String {
    if v.candidate {
        v.name.clone()
    } else {
        format!("{} (robustness)", v.name)
    }
}

/// Which column groups sweep.csv has: the calibration's (candidate, actuator) only for a
/// sweep that chooses a body; the comparisons with the paper (L3, loss v2, rho, the eleven
/// results) only when the studies are the paper's design; the sweep's own settings as
/// columns when the variants set at most four between them (as sweep.md).
struct CsvColumns {
    chooses: bool,
    judged: bool,
    own_keys: Vec<String>,
}

impl CsvColumns {
    fn of(sweep: &Sweep, judged: bool) -> CsvColumns {
        CsvColumns {
            chooses: sweep.choose.is_some(),
            judged,
            own_keys: match SettingColumns::of(sweep) {
                SettingColumns::Keys(keys) => keys,
                _ => Vec::new(),
            },
        }
    }

    fn header(&self) -> Vec<String> {
        let words = |s: &str| s.split(',').map(String::from).collect::<Vec<String>>();
        let mut h = words("variant");
        if self.chooses {
            h.extend(words("candidate"));
        }
        h.extend(words("settings"));
        h.extend(self.own_keys.iter().cloned());
        h.extend(words("runs"));
        if self.chooses {
            h.extend(words(
                "torque_limit_n_m,stiffness_n_m_rad,damping_n_m_s_rad",
            ));
        }
        if self.judged {
            h.extend(words(
                "l3,l3_peaks,l3_means,l3_steps,l3_duration,s_steps,s_runs,d_s,l3_without_duration",
            ));
        }
        h.extend(words("peak_max_m,peak_median_m,mean_median_m"));
        if self.judged {
            h.extend(words(
                "loss_v2,loss_v2_peak_max,loss_v2_peak_median,loss_v2_mean_median",
            ));
        }
        h.extend(words("best_speed_m_s,best_stride_m,cyclic_fraction"));
        if self.judged {
            h.extend(words("rho_table2,rho_table2_own_p05,rho_table2_own_p95,rho_table3,rho_table3_own_p05,rho_table3_own_p95,results_hold"));
        }
        h.extend(
            CLASSES
                .iter()
                .map(|c| format!("fraction_{}", c.replace([' ', '/', '-'], "_"))),
        );
        if self.judged {
            h.extend((1..=11).map(|k| format!("result_{k}")));
        }
        h
    }

    /// The columns that say what the variant is (up to `runs`).
    fn variant_cells(&self, v: &Variant, runs: usize) -> Vec<String> {
        let mut row = vec![v.name.clone()];
        if self.chooses {
            row.push(v.candidate.to_string());
        }
        row.push(settings_text(v));
        let own = own_settings(v);
        row.extend(self.own_keys.iter().map(|k| {
            own.iter()
                .find(|(key, _)| key == k)
                .map_or("base".into(), |(_, x)| x.clone())
        }));
        row.push(runs.to_string());
        row
    }

    /// A variant's row, in [`CsvColumns::header`]'s order.
    fn row(&self, v: &Variant, s: &Summary, l3: Option<L3>) -> Vec<String> {
        let mut row = self.variant_cells(v, s.runs);
        if self.chooses {
            let (tau, k, c) = calibration::actuator(v);
            row.extend([tau, k, c].map(|x| x.to_string()));
        }
        if self.judged {
            row.extend(match l3 {
                Some(x) => [
                    x.total(),
                    x.peaks,
                    x.means,
                    x.steps,
                    x.duration,
                    x.s,
                    x.s_runs as f64,
                    x.d,
                    x.without_duration(),
                ]
                .iter()
                .map(|v| v.to_string())
                .collect(),
                None => vec![String::new(); 9],
            });
        }
        row.extend([s.peak_max, s.peak_median, s.mean_median].map(|x| x.to_string()));
        if self.judged {
            let terms = loss_terms(s);
            row.extend([loss(s), terms[0], terms[1], terms[2]].map(|x| x.to_string()));
        }
        row.extend([s.best_speed, s.best_stride, s.cyclic_fraction].map(|x| x.to_string()));
        if self.judged {
            row.extend([
                s.rho_peak.map_or(String::new(), |x| x.to_string()),
                s.own_range.0.p05.to_string(),
                s.own_range.0.p95.to_string(),
                s.rho_mean.map_or(String::new(), |x| x.to_string()),
                s.own_range.1.p05.to_string(),
                s.own_range.1.p95.to_string(),
                holding(s).to_string(),
            ]);
        }
        row.extend(CLASSES.iter().map(|c| class_fraction(s, c).to_string()));
        if self.judged {
            row.extend(s.verdicts.iter().map(|x| x.text().to_string()));
        }
        row
    }
}

/// The fraction of a variant's peak genomes in a census class.
fn class_fraction(s: &Summary, class: &str) -> f64 {
    let classes = super::census::class_counts(s.peak_runs.iter().map(|r| r.census.class));
    classes.iter().find(|x| x.0 == class).map_or(0, |x| x.1) as f64
        / s.peak_runs.len().max(1) as f64
}

/// The sweep's lead, said plainly: does any variant's champion walk? (Without it the
/// distances and speeds below read as walking; they are mostly lunges, slides and skips.)
fn walking_line(rows: &[(&Variant, Option<Summary>)]) -> String {
    let mut champions = 0;
    let mut walkers = Vec::new();
    let mut upright = 0;
    for (v, s) in rows {
        let Some(s) = s else { continue };
        champions += s.peak_runs.len();
        for r in s.peak_runs.iter().filter(|r| r.census.class == "walk") {
            let c = &r.census;
            let ending = if c.upright {
                upright += 1;
                "upright at the end".to_string()
            } else {
                format!("fell at {:.1} s", c.duration)
            };
            walkers.push(format!(
                "{} {} seed {} ({} steps, {ending})",
                v.name, r.type_id, r.seed, c.steps
            ));
        }
    }
    if walkers.is_empty() {
        return format!("**No evolved biped walks** in any variant: none of the {champions} champions (each run's peak genome) is classed `walk` ({}); the gait census below says what they do instead.", super::census::walk_meaning());
    }
    let (n, verb) = (
        walkers.len(),
        if walkers.len() == 1 { "walks" } else { "walk" },
    );
    let standing = match upright {
        0 if n == 1 => "it falls before the trial ends".to_string(),
        0 => "every one of them falls before the trial ends".to_string(),
        k => format!("{k} of them stand at the end"),
    };
    format!("**{n} of the {champions} champions {verb}** (each run's peak genome; class `walk`: {}, docs/model.md section 6), and {standing}: {}. The gait census below gives every variant's classes.", super::census::walk_meaning(), walkers.join("; "))
}

fn holding(s: &Summary) -> usize {
    s.verdicts.iter().filter(|x| **x == Verdict::Holds).count()
}

/// A variant's row of the losses table.
/// A variant's row of the main table: what it is (`setting_cells`), its runs, the
/// calibration's losses when the sweep chooses a body, its numbers.
fn loss_row(
    md: &mut String,
    setting_cells: &[String],
    calibration_columns: bool,
    v: &Variant,
    s: &Summary,
    l3: Option<L3>,
    complete: bool,
) {
    let mut cells = vec![display_name(v)];
    cells.extend(setting_cells.iter().cloned());
    cells.push(format!(
        "{}{}",
        s.runs,
        if complete { "" } else { " (incomplete)" }
    ));
    if calibration_columns {
        cells.push(l3.map_or("-".into(), |x| {
            format!(
                "{:.3} + {:.3} + {:.3} + {:.3} = **{:.3}**",
                x.peaks,
                x.means,
                x.steps,
                x.duration,
                x.total()
            )
        }));
        cells.push(l3.map_or("-".into(), |x| {
            format!(
                "{} ({}); by foot movements {} ({})",
                super::numbers::plain_number(x.s),
                x.s_runs,
                super::numbers::plain_number(x.s_moves),
                x.s_moves_runs
            )
        }));
        cells.push(l3.map_or("-".into(), |x| f(x.d, 2)));
        cells.push(f(loss(s), 3));
    }
    cells.extend([
        f(s.peak_max, 2),
        f(s.best_speed, 2),
        format!("{:.0} %", 100.0 * s.cyclic_fraction),
        with_range(s.rho_peak, &s.own_range.0),
        with_range(s.rho_mean, &s.own_range.1),
        if s.design_gaps.is_empty() {
            format!("{} of {}", holding(s), s.verdicts.len())
        } else {
            "cannot be judged".into()
        },
    ]);
    let _ = writeln!(md, "| {} |", cells.join(" | "));
}

/// The census table's header.
fn census_header(calibration: bool) -> String {
    let near = if calibration {
        "S of L3 before its floor; n runs"
    } else {
        "n runs"
    };
    let mut md = format!("\n## Gait census by variant\n\nFraction of the runs' peak genomes in each class (docs/model.md section 6, gait census), and the median steps of the runs whose peak lies near 1 m ({near}).\n\n| variant |");
    for c in CLASSES {
        let _ = write!(md, " {c} |");
    }
    md.push_str(" steps near 1 m (n) |\n|---|");
    for _ in 0..=CLASSES.len() {
        md.push_str("---|");
    }
    md.push('\n');
    md
}

/// A variant's row of the census table.
fn census_row(md: &mut String, v: &Variant, s: &Summary) {
    let _ = write!(md, "| {} |", v.name);
    for c in CLASSES {
        let _ = write!(md, " {:.2} |", class_fraction(s, c));
    }
    let near = crate::report::peaks::steps_near_1m(&s.peak_runs);
    let _ = writeln!(
        md,
        " {} ({}) |",
        if near.1 == 0 {
            "-".into()
        } else {
            super::numbers::plain_number(near.0)
        },
        near.1
    );
}

/// The matrix of verdicts: each principal result per variant with its support, and the
/// robust champions per variant.
fn verdict_matrix(md: &mut String, rows: &[(&Variant, Option<Summary>)]) {
    let judged: Vec<&(&Variant, Option<Summary>)> = rows.iter().filter(|r| r.1.is_some()).collect();
    let _ = write!(md, "\n## Principal results by variant\n\nH = holds, - = does not hold, ? = cannot be judged (the criteria of docs/model.md section 10; statements in any variant's `principal_results.md`), each with its bootstrap support (the fraction of 2,000 replicates of the variant's runs in which the result holds). The last two rows: the champions robust under every small change of the simulation, and their median fraction kept (each variant's robustness census).\n\n| result |");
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
            let s = s.as_ref().expect("judged");
            let v = s.verdicts.get(k).copied();
            let _ = write!(
                md,
                " {} {} |",
                match v {
                    Some(Verdict::Holds) => "H",
                    Some(Verdict::DoesNotHold) => "-",
                    _ => "?",
                },
                s.support.get(k).map_or("-".into(), |x| format!("{x:.2}"))
            );
        }
        md.push('\n');
    }
    let _ = write!(md, "| robust |");
    for (_, s) in &judged {
        let s = s.as_ref().expect("judged");
        let _ = write!(md, " {} of {} |", s.robust, s.runs);
    }
    let _ = write!(md, "\n| median kept |");
    for (_, s) in &judged {
        let _ = write!(md, " {} |", f(s.as_ref().expect("judged").median_kept, 2));
    }
    md.push('\n');
}

/// Per variant, the types whose Table 2 peak and Table 3 mean move most against the
/// reference variant's.
fn reference_moves(md: &mut String, reference: &str, rows: &[(&Variant, Option<Summary>)]) {
    let base = rows
        .iter()
        .find(|r| r.0.name == reference)
        .and_then(|r| r.1.as_ref());
    if let Some(base) = base {
        let _ = writeln!(md, "\n## What moves against the reference `{reference}`\n\nPer variant, the three types whose Table 2 peak and the three whose Table 3 mean move most (ratio to the reference's; Mann-Whitney p of the ten final bests against the reference's).\n\n| variant | Table 2 peak: largest moves | Table 3 mean: largest moves |\n|---|---|---|");
        for (v, s) in rows.iter().filter(|r| r.0.name != reference) {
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

/// sweep.png: the loss per variant (the choice and its tie band marked when the sweep
/// chooses) and the results that hold.
fn sweep_plot(
    md: &mut String,
    out: &mut Output,
    sweep: &Sweep,
    rows: &[(&Variant, Option<Summary>)],
    losses: &[(&Variant, f64)],
    losses_v3: &[(&Variant, L3)],
    incomplete: &[&str],
) -> Result<()> {
    // version 3's loss unless the sweep chooses by version 2's
    let v2 = sweep.choose == Some(Choice::V2);
    let bars: Vec<(String, f64, usize)> = rows
        .iter()
        .filter_map(|(v, s)| {
            let s = s.as_ref()?;
            let peaks: Vec<f64> = s.per_type.iter().map(|t| t.1).collect();
            let means: Vec<f64> = s.per_type.iter().map(|t| t.2).collect();
            let l = if v2 {
                loss(s)
            } else {
                calibration::l3(&peaks, &means, &s.peak_runs).map_or(f64::NAN, |x| x.total())
            };
            Some((
                v.name.clone(),
                l,
                s.verdicts.iter().filter(|x| **x == Verdict::Holds).count(),
            ))
        })
        .collect();
    // the choice as the section above makes it: among the complete candidates
    let totals: Vec<(&Variant, f64)> = losses_v3.iter().map(|(v, x)| (*v, x.total())).collect();
    let (pool, chosen) = match sweep.choose {
        _ if !incomplete.is_empty() => (&totals[..0], None),
        Some(Choice::V2) => (losses, choose(losses)),
        Some(Choice::V3) => (&totals[..], choose_v3(&totals)),
        None => (&totals[..0], None),
    };
    let best = pool.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let plot = super::plots::SweepLoss {
        name: if v2 { "L" } else { "L3" },
        chooses: sweep.choose.is_some(),
        chosen: chosen.map(|c| (c.name.as_str(), best, best + LOSS_TIE)),
    };
    super::plots::sweep_bars(out, Path::new("sweep"), &bars, &plot)?;
    let top = match (sweep.choose, chosen) {
        (Some(_), Some(c)) => format!("the calibration loss {} per variant, the chosen body ({}) in orange and the band within {LOSS_TIE} of the lowest loss shaded", plot.name, c.name),
        (Some(_), None) => format!("the calibration loss {} per variant", plot.name),
        (None, _) => "the calibration loss L3 of each variant's study (a figure of closeness; this sweep chooses nothing)".to_string(),
    };
    let _ = writeln!(md, "\n![loss and principal results per variant](sweep.png)\n\nTop: {top} (docs/model.md section 11; lower = closer to the paper). Bottom: how many of the paper's eleven principal results hold.");
    Ok(())
}
