//! ARCHITECTURE.md "Adding a network type", followed: a 15th type ("15I", a CTRNN on the I sensor
//! layout) added as the guide's one entry in `core/src/genome/types.rs` (built with
//! `cargo test --release --features example-type --test extension`; CI runs it), then a short
//! study and its report with it. A type the paper does not have is reported as such and
//! takes no part in the paper ranks, the correlations, the ceiling or the principal results.
#![cfg(feature = "example-type")]

mod common;
use common::{gaswalk_in, ok};

#[test]
fn a_fifteenth_type_runs_in_a_study_and_is_reported_as_not_in_the_paper() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let types = ok(&gaswalk_in(t, &["types"]));
    assert!(
        types
            .lines()
            .any(|l| l.starts_with("15I ") && l.contains("not in the paper")),
        "{types}"
    );
    std::fs::write(t.join("short.toml"), "trial_steps = 40\n").unwrap();
    // every type, 15I among them, two seeds, one generation
    ok(&gaswalk_in(
        t,
        &[
            "study",
            "--seeds",
            "0-1",
            "--generations",
            "1",
            "--config",
            "short.toml",
            "--out",
            "S",
        ],
    ));
    assert!(t.join("S/15I/seed1/peak.json").is_file());
    ok(&gaswalk_in(t, &["report", "S", "--out", "S/report"]));
    let md = std::fs::read_to_string(t.join("S/report/report.md")).unwrap();
    let row = |table: &str| -> String {
        let section = md.split(table).nth(1).unwrap();
        section
            .lines()
            .find(|l| l.starts_with("| 15I |"))
            .unwrap()
            .to_string()
    };
    assert!(
        row("## Table 2").contains("| not in the paper |"),
        "{}",
        row("## Table 2")
    );
    assert!(
        row("## Table 3").contains("| not in the paper |"),
        "{}",
        row("## Table 3")
    );
    assert!(md.contains("Not in the paper: 15I"), "{md}");
    assert!(md.contains("over these 14 types"), "{md}");
    // the same study without 15I: the same comparisons with the paper, word for word
    let without = t.join("W");
    for f in common::files_under(&t.join("S")) {
        let rel = f.strip_prefix(t.join("S")).unwrap();
        if rel.starts_with("15I") || rel.starts_with("report") {
            continue;
        }
        std::fs::create_dir_all(without.join(rel).parent().unwrap()).unwrap();
        std::fs::copy(&f, without.join(rel)).unwrap();
    }
    ok(&gaswalk_in(
        t,
        &["report", "W", "--out", "W/report", "--no-figures"],
    ));
    let read = |p: &str| std::fs::read_to_string(t.join(p)).unwrap();
    assert_eq!(
        read("S/report/principal_results.md"),
        read("W/report/principal_results.md")
    );
    let rho = |md: &str| -> String {
        md.lines()
            .filter(|l| !l.starts_with("Not in the paper"))
            .filter(|l| l.contains("Spearman") || l.contains("ceiling"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(rho(&md), rho(&read("W/report/report.md")));
    // its figures and network diagram are drawn like any type's
    assert!(t.join("S/report/figures/15I_network.png").is_file());
    assert!(t.join("S/report/figures/15I_figure2.png").is_file());
}
