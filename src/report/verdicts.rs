//! The report's section on the paper's principal results: each verdict with its support
//! (docs/model.md section 10), into report.md and principal_results.md.
use crate::report::output::Output;
use crate::report::principal;
use std::fmt::Write;

/// The eleven results with their support: the section into `md`, the details into
/// principal_results.md.
pub(super) fn render(
    md: &mut String,
    out: &mut Output,
    pr: &[principal::Judgement],
    support: &[principal::Support],
) {
    out.add(
        "principal_results.md",
        principal::markdown(pr, support).into_bytes(),
    );
    let (held, firm) = (
        principal::count_holding(pr),
        principal::count_firm(pr, support),
    );
    let _ = writeln!(md, "## The paper's principal results on our data\n\n{held} of {} hold, {firm} of them with support >= {} (the fraction of {} bootstrap replicates of the runs in which a result holds). Details: `principal_results.md`.\n\n| # | result | verdict | support | changes without |\n|---|---|---|---|---|", pr.len(), principal::FIRM, principal::SUPPORT_REPLICATES);
    for (r, s) in pr.iter().zip(support) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {} |",
            r.number,
            r.statement,
            r.verdict.text(),
            s.holds,
            if s.flips.is_empty() {
                "-".to_string()
            } else {
                s.flips.join(", ")
            }
        );
    }
    if let Some((v, _)) = pr.iter().find_map(|r| r.second.as_ref()) {
        let _ = writeln!(
            md,
            "\nResult 4 with the paper's word \"marginally\" read as {} (not counted): {}.\n",
            principal::MARGINALLY,
            v.text()
        );
    }
}
