//! timing.csv: the wall-clock seconds of each generation of a run. Not a result (it differs
//! between machines and runs); kept on resume for the generations already done.

/// The file's name in a run folder.
pub(crate) const FILE: &str = "timing.csv";

/// The file's text: `generation,seconds`, one line per generation, seconds to 0.1 ms.
pub fn to_csv(timing: &[(u64, f64)]) -> String {
    let mut t = String::from("generation,seconds\n");
    for (g, s) in timing {
        t.push_str(&format!("{g},{s:.4}\n"));
    }
    t
}

/// The lines of generations before `done` (a damaged line is skipped: timing decides nothing).
pub fn parse(text: &str, done: u64) -> Vec<(u64, f64)> {
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let (g, s) = l.split_once(',')?;
            Some((g.parse().ok()?, s.parse().ok()?))
        })
        .filter(|(g, _)| *g < done)
        .collect()
}
