//! Statistics for the report: ranks, Spearman's rank correlation, and the two-sided
//! Mann-Whitney U test (exact distribution without ties, normal approximation with tie
//! correction otherwise).

/// Ranks 1..=n, ties given their average rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for k in i..=j {
            r[idx[k]] = avg;
        }
        i = j + 1;
    }
    r
}

/// Pearson correlation.
pub fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Spearman's rho: the Pearson correlation of the ranks.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    pearson(&ranks(a), &ranks(b))
}

/// Result of a Mann-Whitney U test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MannWhitney {
    /// U of the first sample (number of pairs where it is larger; ties count 1/2).
    pub u: f64,
    /// Two-sided p-value.
    pub p: f64,
    pub exact: bool,
    /// The rank-biserial effect size r = 2U/(n1 n2) - 1: +1 when every value of the first
    /// sample is above every one of the second, -1 the reverse.
    pub effect_r: f64,
}

/// Two-sided Mann-Whitney U test of samples a and b.
pub fn mann_whitney(a: &[f64], b: &[f64]) -> MannWhitney {
    let (n1, n2) = (a.len(), b.len());
    let mut all: Vec<f64> = a.to_vec();
    all.extend_from_slice(b);
    let r = ranks(&all);
    let r1: f64 = r[..n1].iter().sum();
    let u = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let effect_r = 2.0 * u / (n1 * n2) as f64 - 1.0;
    let has_ties = {
        let mut s = all.clone();
        s.sort_by(f64::total_cmp);
        s.windows(2).any(|w| w[0] == w[1])
    };
    if !has_ties && n1 <= 50 && n2 <= 50 {
        // Exact null distribution of U: counts of U = k among C(n1 + n2, n1) arrangements.
        let dist = u_distribution(n1, n2);
        let total: f64 = dist.iter().sum();
        let k = u.round() as usize;
        let lower: f64 = dist[..=k].iter().sum::<f64>() / total;
        let upper: f64 = dist[k..].iter().sum::<f64>() / total;
        return MannWhitney {
            u,
            p: (2.0 * lower.min(upper)).min(1.0),
            exact: true,
            effect_r,
        };
    }
    // Normal approximation with tie correction and continuity correction.
    let n = (n1 + n2) as f64;
    let mut s = all.clone();
    s.sort_by(f64::total_cmp);
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < s.len() {
        let mut j = i;
        while j + 1 < s.len() && s[j + 1] == s[i] {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        tie_term += t * t * t - t;
        i = j + 1;
    }
    let mean = (n1 * n2) as f64 / 2.0;
    let var = (n1 * n2) as f64 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
    if var <= 0.0 {
        return MannWhitney {
            u,
            p: 1.0,
            exact: false,
            effect_r,
        };
    }
    let z = ((u - mean).abs() - 0.5).max(0.0) / var.sqrt();
    MannWhitney {
        u,
        p: (2.0 * normal_tail(z)).min(1.0),
        exact: false,
        effect_r,
    }
}

/// Number of arrangements with each U value, for sample sizes n1, n2 (no ties).
fn u_distribution(n1: usize, n2: usize) -> Vec<f64> {
    // f[i][j][k]: arrangements of i items of sample 1 and j of sample 2 with U = k.
    let max_u = n1 * n2;
    let mut f = vec![vec![vec![0.0f64; max_u + 1]; n2 + 1]; n1 + 1];
    for j in 0..=n2 {
        f[0][j][0] = 1.0;
    }
    for i in 1..=n1 {
        f[i][0][0] = 1.0;
        for j in 1..=n2 {
            for k in 0..=i * j {
                // the largest item is from sample 1 (beats all j of sample 2) or from sample 2
                let from1 = if k >= j { f[i - 1][j][k - j] } else { 0.0 };
                let from2 = f[i][j - 1][k];
                f[i][j][k] = from1 + from2;
            }
        }
    }
    f[n1][n2].clone()
}

/// erf(x), from libm (a port of musl's; accurate to about 1 ulp).
pub fn erf(x: f64) -> f64 {
    libm::erf(x)
}

/// The upper tail of the standard normal, 1 - Phi(z) = erfc(z / sqrt 2) / 2, precise far
/// into the tail (no 1 - cdf cancellation).
pub fn normal_tail(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Standard normal CDF, 0.5 (1 + erf(z / sqrt 2)); exactly 0.5 at 0.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * (1.0 + erf(z / std::f64::consts::SQRT_2))
}

/// Sample standard deviation (n - 1).
pub fn sd(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return f64::NAN;
    }
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

pub fn median(x: &[f64]) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n.is_multiple_of(2) {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    } else {
        s[n / 2]
    }
}

/// Holm's step-down adjustment of a family of p-values (family-wise error): the i-th
/// smallest of m becomes max over j <= i of min(1, (m - j + 1) p_(j)); returned in input order.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut out = vec![0.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        out[i] = running;
    }
    out
}

/// A p-value as a table shows it: "< 0.001" below a thousandth, else three decimals.
pub fn p_text(p: f64) -> String {
    if !p.is_finite() {
        "-".into()
    } else if p < 0.001 {
        "< 0.001".into()
    } else {
        format!("{:.3}", p.min(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_and_the_normal_cdf_against_tabulated_values() {
        assert_eq!(erf(0.0), 0.0);
        assert_eq!(normal_cdf(0.0), 0.5);
        for (x, v) in [
            (0.1, 0.112_462_916_018_284_9),
            (1.0, 0.842_700_792_949_714_9),
            (2.5, 0.999_593_047_982_555),
            (3.5, 0.999_999_256_901_627_7),
        ] {
            assert!((erf(x) - v).abs() < 1e-9, "erf({x}) = {}", erf(x));
            assert!((erf(-x) + v).abs() < 1e-9);
        }
        assert!((normal_cdf(1.959_963_984_540_054) - 0.975).abs() < 1e-9);
        // the tail at z = 6: 9.8658764503769e-10 (Abramowitz & Stegun 26.2; R's pnorm(-6))
        assert!(
            (normal_tail(6.0) / 9.865_876_450_376_98e-10 - 1.0).abs() < 1e-12,
            "{}",
            normal_tail(6.0)
        );
        assert!((normal_tail(-1.0) - (1.0 - normal_cdf(-1.0))).abs() < 1e-15);
        assert_eq!(p_text(1.1e-5), "< 0.001");
        // Holm on a worked case: 0.01, 0.04, 0.03 (m = 3) -> 0.03, 0.06, 0.06
        let h = holm(&[0.01, 0.04, 0.03]);
        assert!(
            (h[0] - 0.03).abs() < 1e-15
                && (h[1] - 0.06).abs() < 1e-15
                && (h[2] - 0.06).abs() < 1e-15,
            "{h:?}"
        );
        assert_eq!(p_text(0.0123), "0.012");
    }
}
