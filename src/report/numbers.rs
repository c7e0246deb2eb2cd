//! How the report writes a number that a person typed (a model constant, a setting).

/// A constant as a person writes it: at most 9 decimals, no trailing zeros.
pub fn plain_number(v: f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    if r.is_finite() && r.abs() < 1e15 {
        format!("{r}")
    } else {
        format!("{v:e}")
    }
}
