//! "What evolved", the lead of report.md: what the runs' champions do, in words.
use crate::readings::Evaluation;
use crate::records::run_settings::{differences, differences_named, rows, Aside};
use crate::report::census::Census;
use crate::report::load::RunResult;
use crate::report::load::TypeResult;
use crate::report::principal;
use crate::report::robustness;
use crate::report::stats;
use crate::settings::RunSpec;
use std::fmt::Write;
use std::path::Path;

/// The report's first section: what evolved, in a few lines (the census classes, how many
/// champions stand at the end, when the others fell, how robust they are, how firmly the
/// verdicts hold, and our rho against the replication ceiling in words).
pub(super) fn what_evolved(
    types_res: &[TypeResult],
    pr: &[principal::Judgement],
    support: &[principal::Support],
    rho_words: Option<&(String, String)>,
) -> String {
    let runs: Vec<&RunResult> = types_res.iter().flat_map(|t| &t.runs).collect();
    let censuses: Vec<&Census> = runs.iter().filter_map(|r| r.census.as_ref()).collect();
    let mut classes: Vec<(&str, usize)> = Vec::new();
    for c in &censuses {
        match classes.iter_mut().find(|(k, _)| *k == c.class) {
            Some((_, n)) => *n += 1,
            None => classes.push((c.class, 1)),
        }
    }
    classes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    let upright = censuses.iter().filter(|c| c.upright).count();
    let falls: Vec<f64> = censuses
        .iter()
        .filter(|c| !c.upright)
        .map(|c| c.duration)
        .collect();
    let robust = runs
        .iter()
        .filter(|r| r.robustness.as_ref().is_some_and(|x| x.robust()))
        .count();
    let (held, firm) = (
        principal::count_holding(pr),
        principal::count_firm(pr, support),
    );
    let mut s = String::from("## What evolved\n\n");
    let walk = classes
        .iter()
        .find(|(k, _)| *k == "walk")
        .map_or(0, |c| c.1);
    let _ = writeln!(
        s,
        "- {}",
        if walk == 0 {
            format!(
                "**No evolved biped walks**: no champion's gait is classed `walk` ({}).",
                super::census::walk_meaning()
            )
        } else {
            format!(
                "{walk} of {} champions walk (class `walk`: {}).",
                censuses.len(),
                super::census::walk_meaning()
            )
        }
    );
    let _ = writeln!(
        s,
        "- Gaits of the {} champions (each run's peak genome; docs/model.md section 10): {}.",
        censuses.len(),
        classes
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "- {upright} of {} stand at the end of the trial; the others fell after a median {:.2} s.",
        censuses.len(),
        stats::median(&falls)
    );
    let _ = writeln!(
        s,
        "- {robust} of {} keep at least {:.0} % of their fitness under every small change of the simulation (robustness census below).",
        runs.len(),
        100.0 * robustness::ROBUST
    );
    let gaps = design_gaps(types_res);
    let cannot = pr
        .iter()
        .filter(|j| j.verdict == principal::Verdict::CannotBeJudged)
        .count();
    if !gaps.is_empty() {
        let _ = writeln!(
            s,
            "- The paper's {} principal results and the rank correlations against the replication ceiling **cannot be judged** on this design (not the paper's: {}); `principal_results.md` shows what each criterion gives on these runs, to check the pipeline, not as a finding.",
            pr.len(),
            gaps.join("; ")
        );
    } else {
        // a result that cannot be judged is counted apart, never as failing
        let _ = writeln!(
            s,
            "- {held} of the paper's {} principal results hold on our data, {firm} of them with bootstrap support >= {}{}.",
            pr.len(),
            principal::FIRM,
            if cannot > 0 {
                format!("; {cannot} cannot be judged (too few runs of a type they name), counted neither way")
            } else {
                String::new()
            }
        );
        if let Some((p, m)) = rho_words {
            let _ = writeln!(s, "- Rank correlation with the paper: {p}; {m}.");
        }
    }
    s.push('\n');
    s
}

/// The ways the runs fall short of the paper's design (14 types, 10 runs each, 200
/// generations, 20 s trials), in words; empty when they meet it. The comparisons with the
/// paper's results (the eleven, rho against the ceiling) cannot be judged on a design that
/// does not meet it (docs/model.md section 10).
pub(super) fn design_gaps(types_res: &[TypeResult]) -> Vec<String> {
    let mut gaps = Vec::new();
    let paper_types: Vec<&TypeResult> = types_res
        .iter()
        .filter(|t| t.net.paper_genes.is_some())
        .collect();
    if paper_types.len() < 14 {
        gaps.push(format!("{} of the paper's 14 types", paper_types.len()));
    }
    let runs: Vec<usize> = paper_types.iter().map(|t| t.runs.len()).collect();
    let (lo, hi) = (
        runs.iter().copied().min().unwrap_or(0),
        runs.iter().copied().max().unwrap_or(0),
    );
    if lo < 10 {
        gaps.push(if lo == hi {
            format!("{lo} runs per type (the paper: 10)")
        } else {
            format!("{lo} to {hi} runs per type (the paper: 10)")
        });
    }
    let all: Vec<&RunResult> = types_res.iter().flat_map(|t| &t.runs).collect();
    let generations: std::collections::BTreeSet<u64> =
        all.iter().map(|r| r.spec.generations).collect();
    if generations.iter().any(|g| *g < 200) {
        let g: Vec<String> = generations.iter().map(|g| g.to_string()).collect();
        let unit = if g == ["1"] {
            "generation"
        } else {
            "generations"
        };
        gaps.push(format!("{} {unit} (the paper: 200)", g.join(" / ")));
    }
    let steps: std::collections::BTreeSet<usize> = all.iter().map(|r| r.spec.eval.steps).collect();
    if steps.iter().any(|s| *s != 800) {
        let dt = all[0].spec.eval.model.network_dt;
        let t: Vec<String> = steps
            .iter()
            .map(|s| format!("{} s", super::numbers::plain_number(*s as f64 * dt)))
            .collect();
        gaps.push(format!("{} trials (the paper: 20 s)", t.join(" / ")));
    }
    // the GA's parameters are the paper's unless run.json names them (docs/model.md section 5)
    let paper_ga = crate::settings::GaParams::default();
    if let Some(r) = all.iter().find(|r| r.spec.ga != paper_ga) {
        let paper = RunSpec {
            ga: paper_ga,
            ..r.spec.clone()
        };
        let named: Vec<String> = rows(&r.spec)
            .into_iter()
            .zip(rows(&paper))
            .filter(|((k, x), (_, y))| k.starts_with("ga.") && x != y)
            .map(|((k, x), _)| format!("{k} = {x}"))
            .collect();
        gaps.push(format!(
            "the GA's parameters not the paper's ({})",
            named.join(", ")
        ));
    }
    gaps
}

/// The fall rule, model constants, readings and GA parameters of a run's settings that are
/// not the defaults, each as "name (this study: x, default: y)" (the header names the rest).
fn own_settings(spec: &RunSpec) -> Vec<String> {
    let defaults =
        crate::evolution::study::run_spec(spec.net, 0, &crate::settings::Settings::default());
    let words = ("this study", "default");
    let mut out = differences_named(spec, &defaults, |k| (k == "fall").then_some(k), words);
    for group in ["model.", "readings."] {
        out.extend(differences_named(
            spec,
            &defaults,
            |k| k.strip_prefix(group),
            words,
        ));
    }
    out.extend(differences_named(
        spec,
        &defaults,
        |k| k.starts_with("ga.").then_some(k),
        words,
    ));
    out
}

/// report.md's opening: the folder, its settings, the settings per type when pooled and the
/// runs not included; returns where "What evolved" goes.
pub(super) fn header(
    md: &mut String,
    results_dir: &Path,
    types_res: &[TypeResult],
    complaints: &[String],
    allow_mixed: bool,
) -> usize {
    let first = &types_res[0].runs[0];
    let spec = &first.spec;
    let modes: std::collections::BTreeSet<&str> = types_res
        .iter()
        .flat_map(|t| t.runs.iter().map(|r| r.spec.batching.name()))
        .collect();
    let total_runs: usize = types_res.iter().map(|t| t.runs.len()).sum();
    let _ = writeln!(md, "# gaswalk report\n");
    let _ = writeln!(
        md,
        "Results folder `{}`: {} finished runs of {} types, {}: {} generations, batching `{}`, GasNet input `{}`, {} network steps per trial{}, {}. Batching mode(s) present: {}.\n",
        results_dir.display(),
        total_runs,
        types_res.len(),
        if allow_mixed {
            "pooled with --allow-mixed (the settings of each type are listed below); the first run's settings"
        } else {
            "all with the same settings"
        },
        spec.generations,
        spec.batching.name(),
        crate::settings::gasnet_input_name(spec.eval.gasnet_input),
        spec.eval.steps,
        match spec.eval.evaluation {
            // the paper's protocol is not named (its reports read as before)
            Evaluation::Paper => String::new(),
            e => format!(
                ", evaluation `{}` (each evaluation the worst of five trials in slightly different simulations, docs/model.md section 13)",
                e.name()
            ),
        },
        crate::records::made_by_text(&first.settings),
        modes.into_iter().collect::<Vec<_>>().join(", ")
    );
    let own = own_settings(spec);
    if !own.is_empty() {
        let _ = writeln!(
            md,
            "**Settings other than the defaults** (the biped's constants, docs/model.md section 1; the paper's readings, section 8; the GA, section 5): {}.\n",
            own.join("; ")
        );
    }
    let gaps = design_gaps(types_res);
    if !gaps.is_empty() {
        let _ = writeln!(
            md,
            "**Not the paper's design**: {}. The comparisons with the paper's results (the eleven principal results, the rank correlations against the replication ceiling) cannot be judged on it; their numbers below check the pipeline, they are not findings.\n",
            gaps.join(", ")
        );
    }
    // "What evolved" goes here (report::SECTIONS puts it in)
    let lead_at = md.len();
    if allow_mixed {
        let base = spec;
        let _ = writeln!(
            md,
            "**Settings per type** (where they differ from the first run's):\n"
        );
        for t in types_res {
            // every distinct difference among the type's runs (one type may mix as well)
            let mut diff: Vec<String> = Vec::new();
            for r in &t.runs {
                let words = ("first run", "this run");
                for d in differences(base, &r.spec, Aside::TypeAndSeed, words) {
                    let d = format!("{d} in seed {}", r.seed);
                    diff.push(d);
                }
            }
            let _ = writeln!(
                md,
                "- {}: {}",
                t.net.id,
                if diff.is_empty() {
                    "the same".to_string()
                } else {
                    diff.join("; ")
                }
            );
        }
        let _ = writeln!(md);
    }
    if !complaints.is_empty() {
        let _ = writeln!(md, "**Not included** ({}):\n", complaints.len());
        for c in complaints {
            let _ = writeln!(md, "- {c}");
        }
        let _ = writeln!(md);
    }
    lead_at
}
