//! gaswalk as a Rust library: the example of docs/guide.md, "From Rust", run as a test. The
//! lines between the `guide:` markers are the guide's code block (tests/docs.rs holds the
//! two to each other, so the guide's example always compiles and runs).

use gaswalk::error::Result;

fn the_guides_example(out: &std::path::Path) -> Result<Vec<f64>> {
    // guide: begin
    use gaswalk::commands::report::ReportPlan;
    use gaswalk::commands::study::StudyPlan;
    use gaswalk::evaluate::evaluate_genomes;
    use gaswalk::genome::{types, Genome};
    use gaswalk::rng::{Purpose, Stream};
    use gaswalk::settings::{Grid, Settings};

    // Evaluate genomes: twenty random 6R networks, each one trial of the default body.
    let net = types::find("6R")?;
    let mut settings = Settings::default();
    let genomes: Vec<Genome> = (0..20)
        .map(|i| {
            let mut rng = Stream::new(net.id, 0, Purpose::InitialPopulation, i);
            Genome::random(net, &settings.eval.readings, &mut rng)
        })
        .collect();
    let (outcomes, _usage) = evaluate_genomes(&genomes, 0, 0, &settings.eval);
    for o in &outcomes {
        println!("{:.3} m, {:?} after {:.2} s", o.fitness, o.ending, o.t_end);
    }

    // Run a small study (two types, two seeds, 3 generations) and write its report: the
    // same files as `gaswalk study --types 1R,6R --seeds 0-1 --generations 3 --out <out>`
    // and `gaswalk report <out>`.
    settings.generations = 3;
    let grid = Grid::parse("1R,6R", "0-1")?;
    StudyPlan::new(&grid, None, &settings, out, false).run()?;
    let report = ReportPlan::new(out, None, true, None, false)?.run()?;
    println!("report: {}", report.display());
    // guide: end
    Ok(outcomes.iter().map(|o| o.fitness).collect())
}

#[test]
fn the_guides_rust_example_evaluates_runs_a_study_and_reports_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("results");
    let fitness = the_guides_example(&out).unwrap();
    assert_eq!(fitness.len(), 20);
    assert!(fitness.iter().all(|f| f.is_finite()), "{fitness:?}");
    // the same genomes give the same fitnesses (a second study folder: the first is done)
    let again = the_guides_example(&tmp.path().join("again")).unwrap();
    assert!(again == fitness, "deterministic");
    for t in ["1R", "6R"] {
        for seed in 0..2 {
            let run = out.join(t).join(format!("seed{seed}"));
            assert!(run.join("final_best.json").is_file(), "{}", run.display());
        }
    }
    let md = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    assert!(
        md.contains("| 1R |") && md.contains("| 6R |"),
        "both types tabulated"
    );
    // the library's files are the CLI's, byte for byte
    let cli = tmp.path().join("cli");
    crate::common::gw(
        "study --types 1R,6R --seeds 0-1 --generations 3 --out {}",
        &[&cli],
    )
    .ok();
    for t in ["1R", "6R"] {
        for seed in 0..2 {
            for f in ["peak.json", "final_best.json", "generations.csv"] {
                let rel = std::path::Path::new(t).join(format!("seed{seed}")).join(f);
                assert!(
                    std::fs::read(out.join(&rel)).unwrap()
                        == std::fs::read(cli.join(&rel)).unwrap(),
                    "{}",
                    rel.display()
                );
            }
        }
    }
}
