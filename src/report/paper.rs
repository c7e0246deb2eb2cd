//! The paper's Tables 1-3 (assets/paper/*.csv), by type.

/// The paper's values for one type.
#[derive(Clone, Debug, Default)]
pub struct PaperRow {
    pub genes: usize,
    pub peak: f64,
    pub sd: f64,
    pub mean: f64,
    pub median: f64,
}

impl PaperRow {
    /// The row of a type the paper does not have: every value NaN.
    pub fn absent() -> PaperRow {
        PaperRow {
            genes: 0,
            peak: f64::NAN,
            sd: f64::NAN,
            mean: f64::NAN,
            median: f64::NAN,
        }
    }
}

pub fn paper_rows() -> std::collections::HashMap<String, PaperRow> {
    let mut rows: std::collections::HashMap<String, PaperRow> = std::collections::HashMap::new();
    let tables = [
        include_str!("../../assets/paper/table1_network_types.csv"),
        include_str!("../../assets/paper/table2_peak_fitness.csv"),
        include_str!("../../assets/paper/table3_final_best_fitness.csv"),
    ];
    for (k, t) in tables.iter().enumerate() {
        for line in t.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            let f: Vec<&str> = line.split(',').collect();
            let r = rows.entry(f[0].to_string()).or_default();
            let num = |i: usize| f[i].trim().parse::<f64>().unwrap_or(f64::NAN);
            match k {
                0 => r.genes = num(4) as usize,
                1 => (r.peak, r.sd) = (num(2), num(3)),
                _ => (r.mean, r.median) = (num(2), num(3)),
            }
        }
    }
    rows
}

/// The paper's (Table 2 peak, Table 2 SD, Table 3 mean) of the types given.
pub fn paper_triples(ids: &[&str]) -> Vec<(f64, f64, f64)> {
    let paper = paper_rows();
    ids.iter()
        .map(|id| {
            let p = paper.get(*id).cloned().unwrap_or_default();
            (p.peak, p.sd, p.mean)
        })
        .collect()
}
