//! The report's section on the paper's principal results: each verdict with its support
//! (docs/model.md section 10), into report.md and principal_results.md.
use crate::error::Result;
use crate::files::write_atomic;
use crate::report::load::TypeResult;
use crate::report::principal;
use std::fmt::Write;
use std::path::Path;

/// Judge the eleven results and their support; the section into `md`, the details into
/// principal_results.md.
pub(super) fn principal_section(
    md: &mut String,
    out: &Path,
    types_res: &[TypeResult],
) -> Result<(Vec<principal::Judgement>, Vec<principal::Support>)> {
    let pr = principal::judge(types_res);
    let support = principal::support(types_res);
    write_atomic(
        &out.join("principal_results.md"),
        principal::markdown(&pr, &support).as_bytes(),
    )?;
    let (held, firm) = (
        principal::count_holding(&pr),
        principal::count_firm(&pr, &support),
    );
    let _ = writeln!(md, "## The paper's principal results on our data\n\n{held} of {} hold, {firm} of them with support >= {} (the fraction of {} bootstrap replicates of the runs in which a result holds). Details: `principal_results.md`.\n\n| # | result | verdict | support | changes without |\n|---|---|---|---|---|", pr.len(), principal::FIRM, principal::SUPPORT_REPLICATES);
    for (r, s) in pr.iter().zip(&support) {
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
    Ok((pr, support))
}
