//! The HTSG distribution series (He et al. 1991, Eq. 78) in log space.
//!
//! `Σ(g, a) = Σ_{m≥1} t_m`, `t_m = g^m e^{−g} / (m!·m) · e^{−a/m}`, with `a = τ² v_xy²/4` (wave
//! vectors). The summand is log-concave in m (its second difference is negative for every
//! a ≥ 0), so it has one maximum m*, and on either side of it the ratio of successive terms
//! falls monotonically. [`ln_sum`] therefore
//! 1. estimates m* from the stationarity condition `ln(g/m) + a/m² = 0` (Newton in u = ln m;
//!    the function is convex and decreasing in u, so Newton from the left converges
//!    monotonically), then walks to the exact integer maximum with the sign of
//!    `ln(t_{m+1}/t_m) = ln g + ln m − 2 ln(m+1) + a/(m(m+1))`;
//! 2. evaluates `ln t_{m*}` directly (`ln m!` from a table or Stirling's series);
//! 3. sums `t_m / t_{m*}` outward in both directions by the log-ratio recurrence, stopping on
//!    each side when the term is below 1e-17 of the running sum **and** the geometric bound
//!    of the remaining tail `t·r/(1 − r)` (valid because the ratios r fall monotonically) is too.
//!
//! The result is `ln Σ = ln t_{m*} + ln Σ_m t_m/t_{m*}`: nothing underflows however far off the
//! specular direction (a ≫ g) or however small g is. There is no asymptotic formula: the
//! number of terms grows like ~17√g (about 600 at g = 10³), which within the model's parameter
//! ranges (g ≲ 1.3·10⁴ at 360 nm) stays cheap. [`ln_sum_fixed`] is the fixed-term truncation
//! of the published implementations (for tests and benches only).

use std::sync::LazyLock;

/// Relative size of the last term kept (and of the tail bound).
pub const REL_EPS: f64 = 1e-17;

const TABLE: usize = 4096;

/// `ln m` and `ln m!` for m < TABLE.
static LN: LazyLock<(Vec<f64>, Vec<f64>)> = LazyLock::new(|| {
    let ln: Vec<f64> = (0..TABLE).map(|m| if m == 0 { f64::NEG_INFINITY } else { (m as f64).ln() }).collect();
    let mut lf = vec![0.0; TABLE];
    for m in 2..TABLE {
        lf[m] = lf[m - 1] + ln[m];
    }
    (ln, lf)
});

#[inline]
fn ln_m(m: usize) -> f64 {
    if m < TABLE { LN.0[m] } else { (m as f64).ln() }
}

/// ln m! (exact sum below 4096, Stirling's series with four corrections above: error < 1e-20).
pub fn ln_factorial(m: usize) -> f64 {
    if m < TABLE {
        return LN.1[m];
    }
    let x = m as f64 + 1.0; // lnΓ(x)
    let r = 1.0 / x;
    let r2 = r * r;
    (x - 0.5) * x.ln() - x
        + 0.5 * (2.0 * std::f64::consts::PI).ln()
        + r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 - r2 / 1680.0)))
}

/// `ln t_m` evaluated directly.
#[inline]
pub fn ln_term(m: usize, ln_g: f64, g: f64, a: f64) -> f64 {
    m as f64 * ln_g - g - ln_factorial(m) - ln_m(m) - a / m as f64
}

/// `ln(t_{m+1}/t_m)`.
#[inline]
fn ln_ratio(m: usize, ln_g: f64, a: f64) -> f64 {
    let mf = m as f64;
    ln_g + ln_m(m) - 2.0 * ln_m(m + 1) + a / (mf * (mf + 1.0))
}

/// The integer m ≥ 1 where t_m is largest.
pub fn peak(ln_g: f64, a: f64) -> usize {
    // h(u) = ln g − u + a e^{−2u}: convex, decreasing; root ≈ ln m*
    let h = |u: f64| ln_g - u + a * (-2.0 * u).exp();
    let mut u = ln_g.max(0.0);
    if h(u) > 0.0 {
        for _ in 0..60 {
            let e = a * (-2.0 * u).exp();
            let step = (ln_g - u + e) / (1.0 + 2.0 * e);
            u += step;
            if step.abs() < 1e-3 {
                break;
            }
        }
    }
    let mut m = u.exp().round().clamp(1.0, 1e15) as usize;
    while ln_ratio(m, ln_g, a) > 0.0 {
        m += 1;
    }
    while m > 1 && ln_ratio(m - 1, ln_g, a) < 0.0 {
        m -= 1;
    }
    m
}

/// The sum and how many terms it took.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesValue {
    /// ln Σ_m t_m (−∞ when g = 0).
    pub ln_sum: f64,
    /// Terms evaluated.
    pub terms: usize,
}

/// ln Σ_{m≥1} g^m e^{−g}/(m!·m)·e^{−a/m}, summed outward from the largest term.
pub fn ln_sum(g: f64, a: f64) -> SeriesValue {
    if !(g > 0.0) || !g.is_finite() {
        return SeriesValue { ln_sum: f64::NEG_INFINITY, terms: 0 };
    }
    let a = a.max(0.0);
    let ln_g = g.ln();
    let ms = peak(ln_g, a);
    let ln_peak = ln_term(ms, ln_g, g, a);
    let mut sum = 1.0; // t_{m*}/t_{m*}
    let mut terms = 1;
    // upward
    let (mut lt, mut m) = (0.0, ms);
    loop {
        let lr = ln_ratio(m, ln_g, a);
        lt += lr;
        m += 1;
        let t = lt.exp();
        sum += t;
        terms += 1;
        let r = lr.exp();
        if t < REL_EPS * sum && t * r < REL_EPS * sum * (1.0 - r) {
            break;
        }
    }
    // downward
    let (mut lt, mut m) = (0.0, ms);
    while m > 1 {
        let lr = ln_ratio(m - 1, ln_g, a); // ln(t_m/t_{m−1})
        lt -= lr;
        m -= 1;
        let t = lt.exp();
        sum += t;
        terms += 1;
        let q = (-lr).exp().min(1.0); // t_{m−1}/t_m, falls as m falls
        if t < REL_EPS * sum && t * q < REL_EPS * sum * (1.0 - q) {
            break;
        }
    }
    SeriesValue { ln_sum: ln_peak + sum.ln(), terms }
}

/// The first `n` terms only, m = 1..n (each term exact, in log space): the fixed truncation
/// of the published implementations, for tests and benches.
pub fn ln_sum_fixed(g: f64, a: f64, n: usize) -> SeriesValue {
    if !(g > 0.0) {
        return SeriesValue { ln_sum: f64::NEG_INFINITY, terms: 0 };
    }
    let ln_g = g.ln();
    let l: Vec<f64> = (1..=n).map(|m| ln_term(m, ln_g, g, a)).collect();
    let mx = l.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let s: f64 = l.iter().map(|x| (x - mx).exp()).sum();
    SeriesValue { ln_sum: mx + s.ln(), terms: n }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct summation from m = 1 in plain f64 with a huge term count (reference).
    fn brute(g: f64, a: f64) -> f64 {
        let ln_g = g.ln();
        let n = (g + 40.0 * g.sqrt() + 200.0 + 10.0 * a.sqrt()) as usize;
        let l: Vec<f64> = (1..=n).map(|m| ln_term(m, ln_g, g, a)).collect();
        let mx = l.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        mx + l.iter().map(|x| (x - mx).exp()).sum::<f64>().ln()
    }

    #[test]
    fn stirling_joins_the_table() {
        let direct: f64 = (1..=TABLE).map(|m| (m as f64).ln()).sum();
        let stir = {
            let x = TABLE as f64 + 1.0;
            let r = 1.0 / x;
            (x - 0.5) * x.ln() - x + 0.5 * (2.0 * std::f64::consts::PI).ln() + r / 12.0 - r * r * r / 360.0
        };
        assert!((ln_factorial(TABLE) - stir).abs() < 1e-9);
        assert!((ln_factorial(TABLE) - direct).abs() / direct < 1e-13, "{} {direct}", ln_factorial(TABLE));
        assert!((ln_factorial(5) - 120f64.ln()).abs() < 1e-14);
    }

    #[test]
    fn peak_is_the_integer_maximum() {
        for &g in &[1e-6, 0.01, 0.5, 3.0, 18.5, 100.0, 1e3] {
            for &a in &[0.0, 0.1, 5.0, 100.0, 1e4, 1e5] {
                let ln_g = f64::ln(g);
                let m = peak(ln_g, a);
                let here = ln_term(m, ln_g, g, a);
                assert!(ln_term(m + 1, ln_g, g, a) <= here, "g={g} a={a} m={m}");
                if m > 1 {
                    assert!(ln_term(m - 1, ln_g, g, a) <= here, "g={g} a={a} m={m}");
                }
            }
        }
    }

    #[test]
    fn outward_sum_matches_brute_force() {
        for &g in &[1e-8, 1e-3, 0.3, 2.0, 18.5, 60.0, 400.0, 1300.0] {
            for &a in &[0.0, 0.3, 10.0, 300.0, 3e4, 1.2e5] {
                let s = ln_sum(g, a);
                let b = brute(g, a);
                assert!((s.ln_sum - b).abs() < 1e-12 * (1.0 + b.abs()), "g={g} a={a}: {} {b}", s.ln_sum);
            }
        }
    }

    #[test]
    fn small_g_limit_and_zero() {
        // g → 0: Σ → g e^{−g} e^{−a} (the m = 1 term)
        let s = ln_sum(1e-9, 2.0);
        assert!((s.ln_sum - (1e-9f64.ln() - 1e-9 - 2.0)).abs() < 1e-8);
        assert_eq!(ln_sum(0.0, 1.0).ln_sum, f64::NEG_INFINITY);
    }

    #[test]
    fn sixty_four_terms_fail_off_specular_and_at_large_g() {
        let (exact, fixed) = (ln_sum(200.0, 0.0).ln_sum, ln_sum_fixed(200.0, 0.0, 64).ln_sum);
        assert!(exact - fixed > 10.0, "{exact} {fixed}");
        let (exact, fixed) = (ln_sum(2.0, 0.0).ln_sum, ln_sum_fixed(2.0, 0.0, 64).ln_sum);
        assert!((exact - fixed).abs() < 1e-14);
    }
}
