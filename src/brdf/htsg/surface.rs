//! The λ-independent parts of HTSG (He et al. 1991): shadowing S (Eqs. 24–25 with the
//! erratum's e^{−c²}), the effective roughness σ (Eqs. 80–83) and the geometrical factor G
//! (Eq. 76). All f64, from unit vectors.

use glam::DVec3;

const SQRT_PI: f64 = 1.772_453_850_905_516;

/// sinθ and cosθ of a unit local-frame vector (sinθ from x, y: no cancellation near the pole).
#[inline]
pub fn sin_cos(w: DVec3) -> (f64, f64) {
    (w.x.hypot(w.y), w.z)
}

/// One-direction shadowing `S(θ) = (1 − ½ erfc c) / (Λ(c) + 1)`,
/// `Λ(c) = ½ (e^{−c²}/(√π c) − erfc c)`, `c = τ cotθ / (2σ0)` (Eqs. 24–25; the e^{−c²} is the
/// erratum's: the printed paper omits it). S = 1 at normal incidence or σ0 = 0 (c = ∞),
/// S = 0 at grazing (c = 0). Λ loses relative accuracy for large c, but it is then below
/// 1e-300 next to 1: S keeps full accuracy.
pub fn shadow_one(sin_t: f64, cos_t: f64, sigma0: f64, tau: f64) -> f64 {
    if !(cos_t > 0.0) {
        return 0.0;
    }
    if sigma0 <= 0.0 || sin_t <= 0.0 {
        return 1.0;
    }
    let c = tau * cos_t / (2.0 * sigma0 * sin_t);
    if !c.is_finite() {
        return 1.0;
    }
    let erfc = libm::erfc(c);
    let lambda = 0.5 * ((-c * c).exp() / (SQRT_PI * c) - erfc);
    (1.0 - 0.5 * erfc) / (lambda + 1.0)
}

/// `K = tanθ · erfc(τ / (2σ0 tanθ))` (Eq. 83), 0 at normal incidence.
fn k_of(sin_t: f64, cos_t: f64, sigma0: f64, tau: f64) -> f64 {
    if sin_t <= 0.0 || sigma0 <= 0.0 {
        return 0.0;
    }
    if cos_t <= 0.0 {
        return f64::INFINITY;
    }
    let tan = sin_t / cos_t;
    tan * libm::erfc(tau / (2.0 * sigma0 * tan))
}

/// The root x ≥ 0 of `x e^{x²/2} = f0`, i.e. of `q(x) = ln x + x²/2 − ln f0`, by Newton
/// safeguarded with bisection on the bracket `[0, min(f0, max(1, √(2 ln f0)))]` (x ≤ f0 since
/// e^{x²/2} ≥ 1; x > 1 implies e^{x²/2} < f0). Started at f0 for f0 ≤ 1 and at √(2 ln f0)
/// above (Westin's start; from x = f0 Newton on x e^{x²/2} would take ~f0 steps).
/// Converges to 1e-15 relative; at most 100 iterations.
pub fn solve_x(f0: f64) -> f64 {
    if !(f0 > 0.0) {
        return 0.0;
    }
    if f0.is_infinite() {
        return f64::INFINITY;
    }
    let ln_f0 = f0.ln();
    let big = (2.0 * ln_f0).max(0.0).sqrt();
    let (mut lo, mut hi) = (0.0, f0.min(big.max(1.0)));
    let mut x = if f0 <= 1.0 { f0 } else { big.min(hi) };
    for _ in 0..100 {
        let q = x.ln() + 0.5 * x * x - ln_f0;
        if q > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let mut next = x - q / (1.0 / x + x);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 1e-15 * x {
            return next;
        }
        x = next;
    }
    x
}

/// Effective roughness `σ = σ0 / √(1 + z0²/σ0²)` (Eq. 80), where `x = z0/σ0` solves
/// `x e^{x²/2} = (K_i + K_r)/√(8π)` (Eqs. 81–83: `√(π/2) z0 = (σ0/4)(K_i + K_r) e^{−z0²/2σ0²}`).
pub fn effective_sigma(wi: DVec3, wo: DVec3, sigma0: f64, tau: f64) -> f64 {
    if sigma0 <= 0.0 {
        return 0.0;
    }
    let (si, ci) = sin_cos(wi);
    let (so, co) = sin_cos(wo);
    let f0 = (k_of(si, ci, sigma0, tau) + k_of(so, co, sigma0, tau)) / (8.0 * std::f64::consts::PI).sqrt();
    let x = solve_x(f0);
    if x.is_infinite() { 0.0 } else { sigma0 / (1.0 + x * x).sqrt() }
}

/// Geometrical factor (Eq. 76) with k̂_i = −ω_i, k̂_r = ω_o, v = k̂_r − k̂_i = ω_i + ω_o:
/// `G = (v·v/v_z)² · [(ŝ_r·k̂_i)² + (p̂_r·k̂_i)²]·[(ŝ_i·k̂_r)² + (p̂_i·k̂_r)²] / |k̂_i × k̂_r|⁴`.
/// Since (ŝ, p̂, k̂) is an orthonormal frame for each direction, each bracket is the squared
/// component of the other unit vector normal to k̂, `1 − (k̂_i·k̂_r)² = |k̂_i × k̂_r|²`, so
/// `G = (v·v / v_z)²` exactly wherever Eq. 76 is defined. That is also its limit at the points
/// where Eq. 76 is 0/0: retro-reflection (k̂_r = −k̂_i, where G = 4/cos²θ) and normal incidence
/// (ŝ undefined). A unit test checks Eq. 76 written out against it.
pub fn geometric(wi: DVec3, wo: DVec3) -> f64 {
    let v = wi + wo;
    let q = v.length_squared() / v.z;
    q * q
}

/// Eq. 76 written out with ŝ = k̂ × n̂/|k̂ × n̂|, p̂ = ŝ × k̂ (undefined at normal incidence and
/// retro-reflection; for tests).
pub fn geometric_eq76(wi: DVec3, wo: DVec3) -> f64 {
    let n = DVec3::Z;
    let (ki, kr) = (-wi, wo);
    let s_i = ki.cross(n).normalize();
    let p_i = s_i.cross(ki);
    let s_r = kr.cross(n).normalize();
    let p_r = s_r.cross(kr);
    let v = kr - ki;
    let a = (v.dot(v) / v.z).powi(2);
    let b1 = s_r.dot(ki).powi(2) + p_r.dot(ki).powi(2);
    let b2 = s_i.dot(kr).powi(2) + p_i.dot(kr).powi(2);
    a * b1 * b2 / ki.cross(kr).length_squared().powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(t: f64, p: f64) -> DVec3 {
        let (t, p) = (t.to_radians(), p.to_radians());
        DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
    }

    #[test]
    fn g_equals_eq76_and_has_the_retro_limit() {
        for (ti, pi, to, po) in
            [(10.0, 0.0, 50.0, 200.0), (70.0, 30.0, 20.0, 100.0), (85.0, 0.0, 89.0, 179.0)]
        {
            let (a, b) = (geometric(dir(ti, pi), dir(to, po)), geometric_eq76(dir(ti, pi), dir(to, po)));
            assert!((a - b).abs() < 1e-12 * a, "{a} {b}");
        }
        let w = dir(40.0, 10.0);
        let near = geometric_eq76(w, dir(40.0 + 1e-5, 10.0));
        let c = 40f64.to_radians().cos();
        assert!((geometric(w, w) - 4.0 / (c * c)).abs() < 1e-12);
        assert!((near - geometric(w, w)).abs() < 1e-6 * near, "{near}");
    }

    #[test]
    fn x_solves_its_equation_over_the_whole_range() {
        for &f0 in &[1e-12, 1e-3, 0.5, 1.0, 1.7, 10.0, 1e3, 1e6, 1e12, 1e100] {
            let x = solve_x(f0);
            let lhs = x.ln() + 0.5 * x * x;
            assert!((lhs - f0.ln()).abs() < 1e-13 * (1.0 + f0.ln().abs()), "f0={f0} x={x}");
        }
        assert_eq!(solve_x(0.0), 0.0);
    }

    #[test]
    fn shadowing_limits() {
        assert_eq!(shadow_one(0.0, 1.0, 0.1, 1.0), 1.0);
        assert_eq!(shadow_one(1.0, 0.0, 0.1, 1.0), 0.0);
        // c → 0: S ≈ √π c (1 − ½)/(½) · ½ … = √π c
        let c: f64 = 1e-6;
        let (s, co) = (1.0, 2.0 * 0.1 * c / 1.0);
        assert!((shadow_one(s, co, 0.1, 1.0) / (SQRT_PI * c) - 1.0).abs() < 1e-5);
        // large c: S → 1
        assert!((shadow_one(0.1, 0.99, 0.01, 3.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn sigma_is_sigma0_at_normal_incidence_and_falls_toward_grazing() {
        let n = DVec3::Z;
        assert_eq!(effective_sigma(n, n, 0.2, 2.0), 0.2);
        let mut prev = 0.2;
        for t in [30.0, 60.0, 80.0, 89.0, 89.9] {
            let s = effective_sigma(dir(t, 0.0), dir(t, 180.0), 0.2, 2.0);
            assert!(s <= prev && s > 0.0, "{t}: {s}");
            prev = s;
        }
        assert!(prev < 0.1, "{prev}");
    }
}
