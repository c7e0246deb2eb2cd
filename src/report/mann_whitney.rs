//! The report's Mann-Whitney U tests of the final bests, every pair of types, with Holm's
//! correction over the family (docs/model.md section 10).
use crate::files::CsvFile;
use crate::report::load::TypeResult;
use crate::report::output::Output;
use crate::report::stats;
use std::fmt::Write;

/// Every ordered pair's test (a, b) with the Holm-adjusted p of its unordered pair; `None`
/// on the diagonal. Indices are the positions of the types in the runs.
pub(super) struct PairTests {
    pub tests: Vec<Vec<Option<(stats::MannWhitney, f64)>>>,
    /// How many unordered pairs the correction is over.
    pub family: usize,
}

/// Every unordered pair once, Holm's correction over that family.
pub(super) fn pair_tests(types_res: &[TypeResult]) -> PairTests {
    let n_types = types_res.len();
    let mut tests = vec![vec![None; n_types]; n_types];
    let mut family = Vec::new();
    for i in 0..n_types {
        for j in i + 1..n_types {
            let r = stats::mann_whitney(&types_res[i].finals(), &types_res[j].finals());
            family.push((i, j, r));
        }
    }
    let adjusted = stats::holm(&family.iter().map(|f| f.2.p).collect::<Vec<_>>());
    for ((i, j, r), h) in family.iter().zip(&adjusted) {
        tests[*i][*j] = Some((*r, *h));
        let mirrored = stats::mann_whitney(&types_res[*j].finals(), &types_res[*i].finals());
        tests[*j][*i] = Some((mirrored, *h));
    }
    PairTests {
        tests,
        family: family.len(),
    }
}

/// The table of p values into `md`, every test into mann_whitney.csv.
pub(super) fn render(md: &mut String, out: &mut Output, types_res: &[TypeResult], t: &PairTests) {
    let mut mw = CsvFile::new(&["type_a", "type_b", "u", "p", "p_holm", "exact"]);
    let _ = write!(
        md,
        "## Mann-Whitney U tests of the final bests (two-sided p)\n\n| |"
    );
    for t in types_res {
        let _ = write!(md, " {} |", t.net.id);
    }
    let _ = write!(md, "\n|---|");
    for _ in types_res {
        let _ = write!(md, "---|");
    }
    let _ = writeln!(md);
    for (i, a) in types_res.iter().enumerate() {
        let _ = write!(md, "| **{}** |", a.net.id);
        for (j, b) in types_res.iter().enumerate() {
            let Some((r, h)) = t.tests[i][j] else {
                let _ = write!(md, " |");
                continue;
            };
            let p = stats::p_text(r.p);
            if h < 0.05 {
                let _ = write!(md, " **{p}** |");
            } else {
                let _ = write!(md, " {p} |");
            }
            mw.row([
                a.net.id.to_string(),
                b.net.id.to_string(),
                r.u.to_string(),
                r.p.to_string(),
                h.to_string(),
                r.exact.to_string(),
            ]);
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "\nThe unadjusted p of each pair. Bold: significant after Holm's correction over all {} pairs (family-wise alpha 0.05; `p_holm` in mann_whitney.csv). The principal results use the unadjusted test of the one pair each names, alpha 0.05 (docs/model.md section 10).\n", t.family);
    out.csv("mann_whitney.csv", mw);
}
