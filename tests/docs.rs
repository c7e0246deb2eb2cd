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
