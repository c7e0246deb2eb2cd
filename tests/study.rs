//! The study and its report: shards, batched runs equal runs alone, the report's tables on a
//! real small study checked against numbers recomputed from its folders, statistics and the cyclic-gait detector.

use crate::common;

use gaswalk::genome::types;
use gaswalk::report::cyclic::analyse;
use gaswalk::report::stats::{mann_whitney, ranks, spearman};
use gaswalk::settings::{shard_from_slurm, Settings};
use gaswalk::simulate::Sample;
use std::path::Path;
use std::process::Command;

fn gaswalk(args: &[&str]) -> std::process::Output {
    common::command().args(args).output().expect("gaswalk runs")
}

#[test]
fn shards_partition_the_runs_exactly_once() {
    let s = Settings::default();
    let grid = gaswalk::settings::Grid::parse("all", "0-9").unwrap();
    let all = gaswalk::study::plans(&grid, None, &s, Path::new("r"));
    assert_eq!(all.len(), 140);
    for n in [1, 2, 3, 7, 140, 200] {
        let mut seen = std::collections::HashMap::new();
        for k in 1..=n {
            for p in gaswalk::study::plans(&grid, Some((k, n)), &s, Path::new("r")) {
                *seen.entry(p.dir.clone()).or_insert(0) += 1;
            }
        }
        assert_eq!(seen.len(), 140, "{n} shards cover every run");
        assert!(seen.values().all(|&c| c == 1), "{n} shards: every run once");
    }
    let env = |vars: &[(&str, &str)]| {
        let v: Vec<(String, String)> = vars
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        move |k: &str| v.iter().find(|(a, _)| a == k).map(|(_, b)| b.clone())
    };
    assert_eq!(shard_from_slurm(env(&[])).unwrap(), None);
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "7"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];
    assert_eq!(shard_from_slurm(env(&slurm)).unwrap(), Some((3, 4)));
    let bad = [
        ("SLURM_ARRAY_TASK_ID", "9"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];
    assert!(shard_from_slurm(env(&bad)).is_err());
    // half an array job's variables: refused, never the whole study in every task
    for half in [
        [("SLURM_ARRAY_TASK_ID", "3")],
        [("SLURM_ARRAY_TASK_COUNT", "4")],
    ] {
        let m = shard_from_slurm(env(&half)).unwrap_err().to_string();
        assert!(m.contains("set both") && m.contains("--shard"), "{m}");
    }
}

#[test]
fn seed_and_type_lists_name_what_is_wrong() {
    use gaswalk::settings::{parse_seeds, parse_types};
    let m = parse_seeds("0-4294967295").unwrap_err().to_string();
    assert!(
        m.contains("4294967296 seeds") && m.contains("at most 100001"),
        "{m}"
    );
    let m = parse_seeds("5-2").unwrap_err().to_string();
    assert!(m.contains("backwards"), "{m}");
    let m = parse_seeds("0,,2").unwrap_err().to_string();
    assert!(m.contains("empty item"), "{m}");
    let m = parse_types("6R,,1R").unwrap_err().to_string();
    assert!(m.contains("empty item"), "{m}");
    assert_eq!(parse_seeds("0-2,7").unwrap(), vec![0, 1, 2, 7]);
    assert_eq!(parse_types("6R, 1R").unwrap().len(), 2);
}

const RESULT_FILES: [&str; 4] = [
    "run.json",
    "generations.csv",
    "final_best.json",
    "peak.json",
];

#[test]
fn runs_batched_together_equal_runs_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("fast.toml");
    std::fs::write(&cfg, "trial_steps = 160\ngenerations = 3\n").unwrap();
    let cfg = cfg.to_str().unwrap();
    let study = tmp.path().join("study");
    let study_args = [
        "study",
        "--types",
        "6R,3R,11I",
        "--seeds",
        "0-3",
        "--config",
        cfg,
        "--out",
        study.to_str().unwrap(),
    ];
    let out = gaswalk(&study_args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (id, seed) in [("6R", 2), ("3R", 0), ("11I", 3)] {
        let alone = tmp.path().join(format!("alone-{id}"));
        let out = gaswalk(&[
            "evolve",
            "--type",
            id,
            "--seed",
            &seed.to_string(),
            "--config",
            cfg,
            "--out",
            alone.to_str().unwrap(),
        ]);
        assert!(out.status.success());
        for f in RESULT_FILES {
            let a = std::fs::read(alone.join(f)).unwrap();
            let b = std::fs::read(study.join(id).join(format!("seed{seed}")).join(f)).unwrap();
            assert_eq!(a, b, "{id} seed {seed}: {f}");
        }
    }
    // Running the study again does nothing: every run is finished.
    let again = gaswalk(&study_args);
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("0 run(s) done, 12 already finished"),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
}

/// A real small study as the report's fixture (every type, 5 seeds, 1 generation of 80-step
/// trials): the report replays every record and refuses numbers its genome does not give, so
/// a fixture's fitnesses must be real. The tables are checked against values recomputed
/// here from the run folders.
fn real_fixture(tmp: &Path) -> std::path::PathBuf {
    let root = tmp.join("results");
    let cfg = tmp.join("fast.toml");
    std::fs::write(&cfg, "trial_steps = 80\n").unwrap();
    let out = gaswalk(&[
        "study",
        "--seeds",
        "0-4",
        "--generations",
        "1",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        root.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    root
}

/// The recorded fitness of a champion record.
fn fitness_of(path: &Path) -> f64 {
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    j["fitness"].as_f64().unwrap()
}

/// A type's id, the recorded peaks and the recorded final bests of its runs.
type Recorded = (&'static str, Vec<f64>, Vec<f64>);

/// Per type (Table 1 order): the recorded peaks and final bests of the seeds present.
fn recorded(root: &Path) -> Vec<Recorded> {
    types::all()
        .iter()
        .map(|net| {
            let seeds: Vec<_> = (0..5)
                .map(|s| root.join(net.id).join(format!("seed{s}")))
                .filter(|d| d.is_dir())
                .collect();
            (
                net.id,
                seeds
                    .iter()
                    .map(|d| fitness_of(&d.join("peak.json")))
                    .collect(),
                seeds
                    .iter()
                    .map(|d| fitness_of(&d.join("final_best.json")))
                    .collect(),
            )
        })
        .collect()
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}
fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The verdict line the report must print for a criterion computed here.
fn verdict(holds: bool) -> &'static str {
    if holds {
        "**holds"
    } else {
        "**does not hold"
    }
}

#[test]
fn report_of_a_fixture_results_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let root = real_fixture(tmp.path());
    // one partial run: must be reported as such, not counted
    let partial = root.join("1R").join("seed7");
    std::fs::create_dir_all(&partial).unwrap();
    std::fs::write(
        partial.join("generations.csv"),
        "generation,evaluations,best,mean,median,peak,warnings\n0,100,1,1,1,1,0\n",
    )
    .unwrap();
    let out = gaswalk(&["report", root.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("partial run"));
    let rep = root.join("report");
    for f in [
        "report.md",
        "table1.csv",
        "table2.csv",
        "table3.csv",
        "mann_whitney.csv",
        "gaits.csv",
        "principal_results.md",
        "fitness_curves.png",
        "fitness_curves.svg",
        "figures/best_gasnet_figure1.png",
        "figures/best_gasnet_figure2.svg",
        "figures/3R_figure1.png",
    ] {
        let len = std::fs::metadata(rep.join(f))
            .unwrap_or_else(|_| panic!("{f} written"))
            .len();
        assert!(len > 100, "{f} is not empty");
    }
    let data = recorded(&root);
    let of = |id: &str| data.iter().find(|d| d.0 == id).unwrap();
    let t2 = std::fs::read_to_string(rep.join("table2.csv")).unwrap();
    let row = |t: &str, id: &str| -> Vec<String> {
        t.lines()
            .find(|l| l.starts_with(&format!("{id},")))
            .unwrap()
            .split(',')
            .map(String::from)
            .collect()
    };
    // Table 2: runs, peak (the max of the recorded peaks), its rank among the 14, the SD
    let (_, peaks14, _) = of("14I");
    let r = row(&t2, "14I");
    assert_eq!(r[2], "5");
    assert_eq!(r[3].parse::<f64>().unwrap(), max(peaks14));
    let m = mean(peaks14);
    let sd = (peaks14.iter().map(|p| (p - m) * (p - m)).sum::<f64>() / 4.0).sqrt();
    assert!(
        (r[7].parse::<f64>().unwrap() - sd).abs() < 1e-9,
        "sample SD"
    );
    let higher = data.iter().filter(|d| max(&d.1) > max(peaks14)).count();
    let ties = data.iter().filter(|d| max(&d.1) == max(peaks14)).count();
    let rank = higher as f64 + (ties as f64 + 1.0) / 2.0;
    assert_eq!(
        r[4].parse::<f64>().unwrap(),
        rank,
        "rank among the 14 peaks"
    );
    // Table 3: mean and median of 1R's final bests
    let t3 = std::fs::read_to_string(rep.join("table3.csv")).unwrap();
    let r1 = row(&t3, "1R");
    let finals = &of("1R").2;
    assert!((r1[3].parse::<f64>().unwrap() - mean(finals)).abs() < 1e-12);
    let mut sorted = finals.clone();
    sorted.sort_by(f64::total_cmp);
    assert_eq!(r1[7].parse::<f64>().unwrap(), sorted[2], "median of five");
    // two principal results, judged here from the same numbers
    let pr = std::fs::read_to_string(rep.join("principal_results.md")).unwrap();
    assert_eq!(pr.matches("\n## ").count(), 11);
    assert_eq!(pr.matches("Criterion: ").count(), 11);
    let lowest = |f: &dyn Fn(&Recorded) -> f64| {
        data.iter()
            .filter(|d| d.0 != "3R")
            .all(|d| f(d) > f(of("3R")))
    };
    let worst = lowest(&|d| max(&d.1)) && lowest(&|d| mean(&d.2));
    let five = "## 5. 3R is the worst\n\nCriterion: 3R has the lowest peak and the lowest mean of all 14.\n\n";
    assert!(pr.contains(&format!("{five}{}", verdict(worst))), "{pr}");
    let mut means: Vec<(f64, &str)> = data.iter().map(|d| (mean(&d.2), d.0)).collect();
    means.sort_by(|a, b| b.0.total_cmp(&a.0));
    let top2 = [means[0].1, means[1].1];
    let three_holds = top2.contains(&"2R") && top2.contains(&"1R");
    let three = "## 3. 2R and 1R have the two highest Table 3 means\n\nCriterion: 2R and 1R have the two highest Table 3 means.\n\n";
    assert!(
        pr.contains(&format!("{three}{}", verdict(three_holds))),
        "{pr}"
    );
    // the robustness census: every run, kept recomputed here from its own columns
    let rb = std::fs::read_to_string(rep.join("robustness.csv")).unwrap();
    let mut lines = rb.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 13, "{header:?}");
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(
        rows.len(),
        70,
        "every run of the study (not the partial one)"
    );
    for row in &rows {
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        let peak = num(2);
        assert_eq!(
            peak,
            fitness_of(
                &root
                    .join(&row[0])
                    .join(format!("seed{}", row[1]))
                    .join("peak.json")
            )
        );
        if peak > 0.0 {
            let kept = (3..8)
                .map(|i| {
                    if num(i).is_finite() {
                        (num(i) / peak).max(0.0)
                    } else {
                        0.0
                    }
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (row[9].parse::<f64>().unwrap() - kept).abs() < 5e-4,
                "{row:?}"
            );
            assert_eq!(row[10], (kept >= 0.8).to_string(), "{row:?}");
        }
    }
    // the report leads with what evolved, and gives every verdict its support
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    let lead = md.find("## What evolved").expect("a first section");
    assert!(lead < md.find("## Table 1").unwrap());
    assert!(md.contains("## Robustness census") && md.contains("GasNets' gaits continue"));
    assert_eq!(pr.matches("\n\nSupport: ").count(), 11, "{pr}");
    assert!(pr.contains("The paper's word \"marginally\""));
    // the Spearman line and the replication ceiling are there
    assert!(md.contains("Spearman rank correlation") && md.contains("Replication ceiling"));
    assert_valid_markdown_tables(&md);
    assert_valid_markdown_tables(&pr);
    assert!(
        !md.contains("0.000 |"),
        "p-values below 0.001 print as < 0.001"
    );
    // with too few runs of a type, the statements about it cannot be judged
    for s in 2..5 {
        std::fs::remove_dir_all(root.join("3R").join(format!("seed{s}"))).unwrap();
    }
    let few = tmp.path().join("few");
    let out = gaswalk(&[
        "report",
        root.to_str().unwrap(),
        "--out",
        few.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let pr = std::fs::read_to_string(few.join("principal_results.md")).unwrap();
    assert!(
        pr.contains(&format!("{five}**cannot be judged.** too few")),
        "{pr}"
    );
    assert!(pr.contains("3R (n = 2)"), "{pr}");
    // a statement over all 14 types cannot be judged either; one about 2R and 1R still can
    assert!(
        pr.contains(&format!("{three}**cannot be judged.**")),
        "{pr}"
    );
    let (p2, p1) = (of("2R"), of("1R"));
    let four_holds = max(&p2.1) > max(&p1.1) && mean(&p2.2) > mean(&p1.2);
    assert!(
        pr.contains(&format!(
            "## 4. 2R beats 1R marginally\n\nCriterion: 2R's peak and mean both exceed 1R's.\n\n{}",
            verdict(four_holds)
        )),
        "{pr}"
    );
}

/// Every Markdown table: a header, a separator of as many columns, rows of as many cells,
/// and bold markers closed within each cell.
fn assert_valid_markdown_tables(md: &str) {
    let lines: Vec<&str> = md.lines().collect();
    let cells = |l: &str| -> Vec<String> {
        let t = l.trim();
        t.trim_start_matches('|')
            .trim_end_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let mut i = 0;
    let mut tables = 0;
    while i < lines.len() {
        if lines[i].trim_start().starts_with('|') {
            let header = cells(lines[i]);
            let sep = cells(lines.get(i + 1).copied().unwrap_or(""));
            assert_eq!(
                header.len(),
                sep.len(),
                "table at line {}: separator",
                i + 1
            );
            assert!(
                sep.iter()
                    .all(|c| c.chars().all(|ch| ch == '-' || ch == ':') && !c.is_empty()),
                "line {}: {:?}",
                i + 2,
                sep
            );
            let mut j = i + 2;
            while j < lines.len() && lines[j].trim_start().starts_with('|') {
                let row = cells(lines[j]);
                assert_eq!(row.len(), header.len(), "line {}: {}", j + 1, lines[j]);
                for c in &row {
                    assert_eq!(
                        c.matches("**").count() % 2,
                        0,
                        "line {}: unclosed bold in `{c}`",
                        j + 1
                    );
                }
                j += 1;
            }
            tables += 1;
            i = j;
        } else {
            i += 1;
        }
    }
    assert!(tables > 0 || !md.contains('|'));
}

/// `gaswalk reproduce` with trials of `steps` network steps and `args`, into `dir/results`.
fn reproduce_small(
    dir: &Path,
    steps: usize,
    args: &[&str],
) -> (std::process::Output, std::path::PathBuf) {
    let cfg = dir.join("ci.toml");
    std::fs::write(&cfg, format!("trial_steps = {steps}\n")).unwrap();
    let out = dir.join("results");
    let mut all = vec!["reproduce"];
    all.extend_from_slice(args);
    all.extend([
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    (gaswalk(&all), out)
}

#[test]
fn reproduce_with_a_reduced_setting_makes_the_whole_report() {
    let tmp = tempfile::tempdir().unwrap();
    let (o, out) = reproduce_small(tmp.path(), 80, &["--seeds", "0-1", "--generations", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report").join("report.md")).unwrap();
    assert!(md.contains("28 finished runs of 14 types"), "{md}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("report:"));
    // the census table, its csv with peak and final best, the gallery, our own range
    assert!(
        md.contains("## Gait census of the runs' peak genomes"),
        "{md}"
    );
    assert!(md.contains("## Gallery of the census classes"), "{md}");
    assert!(md.contains("Our own sampling range"), "{md}");
    // a toy design gets no verdicts against the paper (issue 38): it says so, and why
    assert!(
        md.contains("**Not the paper's design**: 2 runs per type (the paper: 10), 2 generations (the paper: 200)"),
        "{md}"
    );
    assert!(md.contains("**cannot be judged** on this design"), "{md}");
    assert!(!md.contains("principal results hold on our data"), "{md}");
    assert!(
        !md.contains("so our study and an exact replication of the paper are unlikely"),
        "{md}"
    );
    let gaits = std::fs::read_to_string(out.join("report").join("gaits.csv")).unwrap();
    let header = gaits.lines().next().unwrap();
    for col in [
        "peak_class",
        "final_class",
        "peak_duration_s",
        "final_duty_factor",
        "cyclic",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    assert_eq!(gaits.lines().count(), 29);
    // figures are renamed into place when complete: a killed report's leftovers (planted
    // here) are removed by the next report, and no temporary file remains
    let figs = out.join("report").join("figures");
    std::fs::write(figs.join(".1R_figure1.png.tmp999.png"), b"half").unwrap();
    std::fs::write(out.join("report").join(".report.md.tmp999"), b"half").unwrap();
    let o = gaswalk(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for d in [&figs, &out.join("report")] {
        let left: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.contains(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }
}

/// A folder with one type and one seed: every table, "not computed" where a rank
/// correlation needs more types, and no panic.
#[test]
fn report_of_one_type_and_one_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let (o, out) = reproduce_small(
        tmp.path(),
        40,
        &["--types", "6R", "--seeds", "0", "--generations", "1"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report").join("report.md")).unwrap();
    assert!(md.contains("1 finished runs of 1 types"), "{md}");
    assert!(md.contains("not reported for 1 type(s)"), "{md}");
}

#[test]
fn mann_whitney_and_spearman_on_known_cases() {
    let a: Vec<f64> = (1..=10).map(f64::from).collect();
    let b: Vec<f64> = (11..=20).map(f64::from).collect();
    let r = mann_whitney(&a, &b);
    assert_eq!(r.u, 0.0);
    assert!(r.exact);
    assert!(
        (r.p - 2.0 / 184_756.0).abs() < 1e-15,
        "p = 2 / C(20, 10), got {}",
        r.p
    );
    let r = mann_whitney(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]);
    assert!((r.p - 0.1).abs() < 1e-12, "2 / C(6, 3)");
    let r = mann_whitney(&[1.0, 4.0, 5.0], &[2.0, 3.0, 6.0]);
    assert!(r.p > 0.9, "interleaved samples: p = {}", r.p);
    // ties: normal approximation, still sensible
    let r = mann_whitney(&[1.0, 1.0, 2.0, 3.0], &[1.0, 2.0, 2.0, 3.0]);
    assert!(!r.exact && r.p > 0.5);
    assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[10.0, 20.0, 30.0, 45.0]) - 1.0).abs() < 1e-12);
    assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
}

/// A synthetic trial: the feet alternate every `half` samples, the hip swings with the
/// stride, the body advances `speed` m per sample.
fn synthetic(n: usize, half: usize, speed: f64, alternate: bool) -> Vec<Sample> {
    (0..n)
        .map(|i| {
            let phase = (i / half) % 2;
            let left_down = phase == 0;
            let right_down = if alternate { phase == 1 } else { false };
            let mut q = [0.0; 7];
            q[0] = speed * i as f64;
            q[3] = (2.0 * std::f64::consts::PI * i as f64 / (2 * half) as f64).sin();
            Sample {
                lane: 0,
                t: i as f64 * 0.025,
                q,
                qd: [0.0; 7],
                foot: [0.0; 4],
                contact: [left_down as u8 as f64, right_down as u8 as f64],
                rest: [0.0; 4],
                energy: 0.0,
                status: 0.0,
            }
        })
        .collect()
}

#[test]
fn cyclic_gait_detector() {
    let walk = synthetic(400, 10, 0.02, true);
    let g = analyse(&walk, 399);
    assert!(g.cyclic, "{g:?}");
    assert!(
        (g.mean_stride_m - 0.4).abs() < 1e-9,
        "stride = 20 samples x 0.02 m"
    );
    // one foot only: no alternation
    let hop = synthetic(400, 10, 0.02, false);
    assert!(!analyse(&hop, 399).cyclic);
    // walking on the spot: no progress
    let still = synthetic(400, 10, 0.0, true);
    assert!(analyse(&still, 399)
        .verdict
        .contains("strides move forward"));
    // a trial that ends after two steps is not sustained
    assert!(analyse(&walk, 45).verdict.contains("touchdowns"));
    // backwards
    assert!(!analyse(&synthetic(400, 10, -0.02, true), 399).cyclic);
}

#[test]
fn the_slurm_script_is_a_shell_script_and_a_bare_gaswalk_exits_2() {
    let script = std::fs::read_to_string("docs/examples/study.slurm").unwrap();
    assert!(
        script.starts_with("#!/bin/bash\n"),
        "sbatch needs the shebang first"
    );
    assert!(script.contains("#SBATCH --array="));
    let ok = Command::new("bash")
        .args(["-n", "docs/examples/study.slurm"])
        .status()
        .unwrap();
    assert!(ok.success(), "bash -n");
    let bare = gaswalk(&[]);
    assert_eq!(bare.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bare.stderr).contains("Usage"));
    // a shard says which it is and which runs it owns
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, "trial_steps = 40\ngenerations = 1\n").unwrap();
    let o = gaswalk(&[
        "study",
        "--types",
        "1R",
        "--seeds",
        "0-3",
        "--shard",
        "2/2",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        tmp.path().join("r").to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .contains("shard 2/2 owns 2 run(s): 1R seed 1, 1R seed 3"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Two experiments in one folder (other trial lengths per type): the report refuses, naming
/// the setting, unless asked to pool them, and then lists each type's settings.
#[test]
fn a_report_refuses_to_mix_experiments_unless_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("results");
    for (ty, steps) in [("1R", 40), ("6R", 60)] {
        let cfg = tmp.path().join(format!("{ty}.toml"));
        std::fs::write(&cfg, format!("trial_steps = {steps}\n")).unwrap();
        let o = gaswalk(&[
            "study",
            "--types",
            ty,
            "--seeds",
            "0",
            "--generations",
            "1",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let rep = tmp.path().join("rep");
    let o = gaswalk(&[
        "report",
        out.to_str().unwrap(),
        "--no-figures",
        "--out",
        rep.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("trial_steps") && err.contains("--allow-mixed"),
        "{err}"
    );
    assert!(!rep.join("report.md").exists());
    let o = gaswalk(&[
        "report",
        out.to_str().unwrap(),
        "--no-figures",
        "--allow-mixed",
        "--out",
        rep.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    assert!(
        md.contains("--allow-mixed") && md.contains("- 6R: trial_steps"),
        "{md}"
    );
}

/// Numbers in messages are short: 1e308 is printed so, not in 309 digits (issue 39).
#[test]
fn a_huge_number_is_quoted_in_short_form() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("huge.toml");
    std::fs::write(&cfg, "[model]\ngravity = 1e308\n").unwrap();
    let out = tmp.path().join("never");
    let m = crate::common::gw(
        "study --config {} --types 6R --seeds 0 --generations 1 --out {}",
        &[&cfg, &out],
    )
    .refused();
    assert!(
        m.contains("`gravity` = 1e308 is outside its range [0, 100]"),
        "{m}"
    );
    assert!(m.len() < 300, "{m}");
    assert!(!out.exists());
    // a dimensionless constant's range has no unit after it (the table writes it "1")
    std::fs::write(&cfg, "[model]\nfriction_mu = 1e308\n").unwrap();
    let m = crate::common::gw(
        "study --config {} --types 6R --seeds 0 --generations 1 --out {}",
        &[&cfg, &out],
    )
    .refused();
    assert!(
        m.contains("is outside its range [0, 10] (docs/model.md)"),
        "{m}"
    );
}
