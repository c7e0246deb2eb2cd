//! docs/model.md stays true to the code where the code can say it: the gene table.

use crate::common;
#[test]
fn the_gene_table_of_the_docs_is_the_codes() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/model.md")).unwrap();
    let table = gaswalk::genome::types::gene_table_markdown();
    if std::env::var_os("GASWALK_PRINT_GENE_TABLE").is_some() {
        println!("{table}");
    }
    assert!(
        doc.contains(&table),
        "docs/model.md section 3 must hold, verbatim:\n{table}"
    );
}

/// The help a newcomer meets: `reproduce` first, examples, `help --help` works, each value
/// of `--batching` listed once.
#[test]
fn the_help_leads_with_the_main_job() {
    let run = |args: &[&str]| {
        let o = common::command().args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let top = run(&["--help"]);
    let first = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .nth(1)
        .unwrap();
    assert!(first.trim_start().starts_with("reproduce"), "{first}");
    assert!(top.contains("Examples:"));
    assert_eq!(run(&["help", "--help"]), top);
    let evolve = run(&["evolve", "--help"]);
    assert_eq!(evolve.matches("possible values").count(), 1, "{evolve}");
    assert!(run(&["types", "--help"]).contains("Example: gaswalk types"));
}

/// docs/outputs.md documents every column of every CSV the tool writes: the trajectory's
/// and generations.csv's headers from the code, the report's and the sweep's from the
/// committed reports (a new column fails this test until the page names it).
#[test]
fn every_csv_column_the_tool_writes_is_documented() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/outputs.md")).unwrap();
    let mut headers: Vec<(String, String)> = vec![
        (
            "trajectory.csv".into(),
            gaswalk::simulate::CSV_HEADER.into(),
        ),
        (
            "generations.csv".into(),
            gaswalk::records::generations::HEADER.into(),
        ),
        ("timing.csv".into(), "generation,seconds".into()),
    ];
    // replay --trace: the columns of every network type
    for net in gaswalk::genome::types::all() {
        let trace = gaswalk::trace::Trace {
            nodes: net.cells,
            traced: gaswalk::trace::Traced::of(net.family),
            steps: Vec::new(),
        };
        headers.push((
            format!("trace.csv of {}", net.id),
            trace.columns().join(","),
        ));
    }
    for dir in [
        "docs/results",
        "docs/varied/report",
        "docs/calibration/report",
    ] {
        for f in std::fs::read_dir(root.join(dir)).unwrap().flatten() {
            let path = f.path();
            if path.extension().is_some_and(|x| x == "csv") {
                let text = std::fs::read_to_string(&path).unwrap();
                let header = text.lines().next().unwrap_or("").to_string();
                headers.push((path.display().to_string(), header));
            }
        }
    }
    assert!(headers.len() >= 12, "{headers:?}");
    let documented = |col: &str| {
        let named = |c: &str| doc.contains(&format!("`{c}`"));
        named(col)
            // gaits.csv: the census of the peak genome and of the final best, as `_steps` ...
            || ["peak_", "final_"]
                .iter()
                .any(|p| col.strip_prefix(p).is_some_and(|rest| named(&format!("_{rest}"))))
            // trace.csv: `out_<i>` ... for node i
            || col
                .rsplit_once('_')
                .is_some_and(|(name, i)| i.parse::<u32>().is_ok() && named(&format!("{name}_<i>")))
            // sweep.csv: `result_1` ... `result_11`
            || col
                .strip_prefix("result_")
                .is_some_and(|k| k.parse::<u32>().is_ok() && named("result_1") && named("result_11"))
    };
    let missing: Vec<String> = headers
        .iter()
        .flat_map(|(file, header)| {
            header
                .split(',')
                .filter(|c| !documented(c))
                .map(move |c| format!("{file}: {c}"))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "columns docs/outputs.md does not name:\n{}",
        missing.join("\n")
    );
}

/// docs/guide.md's "From Rust" example is tests/library.rs's, line for line (that test runs
/// it), so the guide's code compiles and does what it says.
#[test]
fn the_guides_rust_example_is_the_tested_one() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).unwrap();
    let block = guide
        .split("## From Rust")
        .nth(1)
        .and_then(|s| s.split("```rust\n").nth(1))
        .and_then(|s| s.split("\n```").next())
        .expect("docs/guide.md has a Rust block under \"From Rust\"");
    let test = std::fs::read_to_string(root.join("tests/library.rs")).unwrap();
    let tested: Vec<&str> = test
        .split("// guide: begin\n")
        .nth(1)
        .and_then(|s| s.split("    // guide: end").next())
        .expect("tests/library.rs marks the guide's lines")
        .lines()
        .map(|l| l.strip_prefix("    ").unwrap_or(l))
        .collect();
    assert_eq!(block.lines().collect::<Vec<_>>(), tested);
}
