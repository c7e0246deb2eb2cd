//! The cyclic-gait detector (the paper's result 1; docs/model.md section 10). A gait is cyclic when, before
//! the trial ends, the feet touch down alternately, each stride carries the body forward,
//! the strides are regular in duration, and the joint pattern repeats at the stride period.
//!
//! Criteria (all must hold), on the samples of every network step until the trial ends:
//! 1. at least 6 touchdowns (a foot's contact going 0 -> 1 after >= 2 samples off; the two
//!    feet's touchdowns 75 ms apart or less count as one, as in the gait census);
//! 2. at least 80 % of consecutive touchdowns are by different feet;
//! 3. at least 80 % of strides (successive touchdowns of one foot) move the hip forward,
//!    and the mean stride is at least 0.1 m;
//! 4. stride durations have a coefficient of variation of at most 0.3;
//! 5. the left hip angle's autocorrelation at the median stride period is at least 0.5.

use crate::simulate::Sample;

#[derive(Clone, Debug, PartialEq)]
pub struct Gait {
    pub cyclic: bool,
    pub touchdowns: usize,
    pub alternation: f64,
    pub forward_strides: f64,
    pub mean_stride_m: f64,
    pub stride_cv: f64,
    pub hip_autocorrelation: f64,
    /// Why it is not cyclic (the first failed criterion), or "cyclic".
    pub verdict: String,
}

/// Analyse samples[0..=end] (end: the sample at which the trial ended).
pub fn analyse(samples: &[Sample], end: usize) -> Gait {
    let s = &samples[..(end + 1).min(samples.len())];
    // touchdowns: (sample index, foot), a two-footed landing merged into one (docs/model.md section 6, gait census)
    let touchdowns: Vec<(usize, usize)> = super::census::touchdowns(s)
        .iter()
        .map(|t| (t.sample, t.foot))
        .collect();
    let n = touchdowns.len();
    let alternation = if n >= 2 {
        touchdowns.windows(2).filter(|w| w[0].1 != w[1].1).count() as f64 / (n - 1) as f64
    } else {
        0.0
    };
    let mut durations = Vec::new();
    let mut lengths = Vec::new();
    for foot in 0..2 {
        let own: Vec<usize> = touchdowns
            .iter()
            .filter(|t| t.1 == foot)
            .map(|t| t.0)
            .collect();
        for w in own.windows(2) {
            durations.push((w[1] - w[0]) as f64);
            lengths.push(s[w[1]].q[0] - s[w[0]].q[0]);
        }
    }
    let forward = if lengths.is_empty() {
        0.0
    } else {
        lengths.iter().filter(|l| **l > 0.0).count() as f64 / lengths.len() as f64
    };
    let mean_stride = if lengths.is_empty() {
        0.0
    } else {
        lengths.iter().sum::<f64>() / lengths.len() as f64
    };
    let cv = if durations.len() < 2 {
        f64::INFINITY
    } else {
        super::stats::sd(&durations) / super::stats::mean(&durations)
    };
    let autocorr = if durations.is_empty() || n < 2 {
        0.0
    } else {
        let lag = super::stats::median(&durations).round() as usize;
        let (a, b) = (touchdowns[0].0, touchdowns[n - 1].0);
        let hip: Vec<f64> = s[a..=b].iter().map(|x| x.q[3]).collect();
        autocorrelation(&hip, lag)
    };
    let checks = [
        (n >= 6, format!("only {n} touchdowns (needs 6)")),
        (
            alternation >= 0.8,
            format!(
                "feet alternate in {:.0} % of touchdowns (needs 80 %)",
                100.0 * alternation
            ),
        ),
        (
            forward >= 0.8,
            format!(
                "{:.0} % of strides move forward (needs 80 %)",
                100.0 * forward
            ),
        ),
        (
            mean_stride >= 0.1,
            format!("mean stride {mean_stride:.3} m (needs 0.1 m)"),
        ),
        (
            cv <= 0.3,
            format!(
                "stride durations vary by {:.0} % (needs at most 30 %)",
                100.0 * cv
            ),
        ),
        (
            autocorr >= 0.5,
            format!("hip pattern autocorrelation {autocorr:.2} at the stride period (needs 0.5)"),
        ),
    ];
    let failed = checks.iter().find(|c| !c.0);
    Gait {
        cyclic: failed.is_none(),
        touchdowns: n,
        alternation,
        forward_strides: forward,
        mean_stride_m: mean_stride,
        stride_cv: cv,
        hip_autocorrelation: autocorr,
        verdict: failed.map_or_else(|| "cyclic".to_string(), |c| c.1.clone()),
    }
}

/// Normalised autocorrelation of x (mean removed) at `lag`.
fn autocorrelation(x: &[f64], lag: usize) -> f64 {
    if lag == 0 || x.len() <= lag + 1 {
        return 0.0;
    }
    let m = super::stats::mean(x);
    let var: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    if var <= 0.0 {
        return 0.0;
    }
    let cov: f64 = x.windows(lag + 1).map(|w| (w[0] - m) * (w[lag] - m)).sum();
    cov / var
}
