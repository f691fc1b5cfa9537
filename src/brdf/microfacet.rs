//! Microfacet building blocks shared by `cook-torrance`, `roughplastic`, `blinn` and
//! `torrance-sparrow`: normal distributions D and masking-shadowing G, in f64.
//!
//! All directions are unit vectors in the local shading frame (z = normal, x = tangent: the
//! `alpha_u` axis of Mitsuba 3's anisotropic frame, y = bitangent: `alpha_v`). `h` is the
//! microfacet normal (for reflection, the half vector of ω_i and ω_o).
//!
//! # Distributions (normalised: ∫ D(h) cosθ_h dω_h = 1)
//! * Beckmann (Beckmann & Spizzichino 1963; Walter et al. 2007 eq. 25, anisotropic form):
//!   `D(h) = exp(−(h_x²/α_u² + h_y²/α_v²)/h_z²) / (π α_u α_v h_z⁴)`.
//!   Cook & Torrance 1982 print it without the 1/π: `D = exp(−(tanα/m)²)/(m² cos⁴α)` with
//!   m the rms slope; [`Ndf::d_unnormalized`] is that form (π × the normalised one).
//! * GGX / Trowbridge–Reitz (Trowbridge & Reitz 1975, Walter et al. 2007 eq. 33):
//!   `D(h) = 1 / (π α_u α_v (h_x²/α_u² + h_y²/α_v² + h_z²)²)`.
//! * Cook & Torrance's weighted mixture of slopes `D = Σ_j w_j D(m_j)` (Beckmann components,
//!   Σ w_j = 1), [`Distribution::Mixture`].
//!
//! # Masking-shadowing
//! * V-cavity (Torrance & Sparrow 1967 in Blinn's 1977 vector form, used by Cook & Torrance):
//!   `G = min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h))`.
//! * Smith separable `G = G1(l) G1(v)` and height-correlated `G = 1/(1 + Λ(l) + Λ(v))`
//!   (Heitz 2014, "Understanding the masking-shadowing function", eqs. 43 and 99), with
//!   `G1 = 1/(1 + Λ)` and the sidedness factor χ⁺((v·h)/(v·n)).
//! * Λ with `a = 1/(α_o tanθ) = v_z / √(α_u² v_x² + α_v² v_y²)`:
//!   Beckmann exact `Λ = (e^{−a²}/(a√π) − erfc a)/2`; GGX exact `Λ = (√(1 + 1/a²) − 1)/2`;
//!   Mitsuba 3's rational Beckmann fit `G1 ≈ (3.535a + 2.181a²)/(1 + 2.276a + 2.577a²)`
//!   (1 for a ≥ 1.6, < 0.35 % error; Walter et al. 2007 eq. 27). For GGX the rational option
//!   is the exact closed form (Mitsuba uses the exact one there too). A mixture's Λ is the
//!   weighted sum of its components' Λ (Λ is linear in the slope distribution).
//!
//! Numerics: everything is f64; α is clamped to [`ALPHA_MIN`] = 1e-7 (the f32 resolution of
//! directions; Mitsuba clamps at 1e-4, and prism's Mitsuba reader with it); Λ is
//! computed from `a` (never from tanθ), so grazing directions give G1 → 0 without Inf/NaN.

use std::f64::consts::PI;

use glam::DVec3;

/// Smallest roughness the distributions use: below it a lobe is narrower than an f32 direction
/// resolves (6·10⁻⁸ rad), and D's peak 1/(π α²) stays far inside f32 (3·10¹³ sr⁻¹). Mitsuba 3
/// clamps at 10⁻⁴ (`microfacet.h`); prism's Mitsuba reader does the same, with a note.
pub const ALPHA_MIN: f64 = 1e-7;

/// Shape of a microfacet normal distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NdfKind {
    /// Beckmann (1963): D ∝ exp(−tan²θ_h / α²).
    Beckmann,
    /// GGX / Trowbridge–Reitz (Walter et al. 2007).
    Ggx,
}

/// How Λ (and so G1) is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum G1Form {
    /// Closed form (Beckmann through erfc, GGX algebraic).
    Exact,
    /// Mitsuba 3's rational fit for Beckmann; exact for GGX.
    MitsubaRational,
}

/// Masking-shadowing function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Masking {
    /// The V-cavity masking of Torrance & Sparrow and Cook & Torrance: min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h)).
    VCavity,
    /// Smith, separable: G1(l) G1(v).
    SmithSeparable,
    /// Smith, height-correlated: 1 / (1 + Λ(l) + Λ(v)).
    SmithCorrelated,
}

/// One (possibly anisotropic) distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ndf {
    /// The distribution's shape.
    pub kind: NdfKind,
    /// Roughness α along the tangent (u).
    pub alpha_u: f64,
    /// Roughness α along the bitangent (v).
    pub alpha_v: f64,
}

impl Ndf {
    /// Anisotropic distribution (α clamped to ≥ [`ALPHA_MIN`]).
    pub fn new(kind: NdfKind, alpha_u: f64, alpha_v: f64) -> Self {
        Ndf { kind, alpha_u: alpha_u.max(ALPHA_MIN), alpha_v: alpha_v.max(ALPHA_MIN) }
    }

    /// Isotropic distribution of roughness `alpha` (clamped to ≥ [`ALPHA_MIN`]).
    pub fn isotropic(kind: NdfKind, alpha: f64) -> Self {
        Self::new(kind, alpha, alpha)
    }

    /// Normalised D(h) [sr⁻¹]; 0 for h below the surface.
    pub fn d(&self, h: DVec3) -> f64 {
        if !(h.z > 0.0) {
            return 0.0;
        }
        let (au, av) = (self.alpha_u, self.alpha_v);
        let z2 = h.z * h.z;
        let s = (h.x / au).powi(2) + (h.y / av).powi(2);
        match self.kind {
            NdfKind::Beckmann => (-s / z2).exp() / (PI * au * av * z2 * z2),
            NdfKind::Ggx => 1.0 / (PI * au * av * (s + z2).powi(2)),
        }
    }

    /// Cook & Torrance's printed form without 1/π: Beckmann `exp(−tan²α/m²)/(m² cos⁴α)`
    /// (with m² → α_u α_v and the anisotropic exponent), GGX `1/(α_u α_v (…)²)`.
    pub fn d_unnormalized(&self, h: DVec3) -> f64 {
        if !(h.z > 0.0) {
            return 0.0;
        }
        let cos2 = h.z * h.z;
        let cos4 = cos2 * cos2;
        let m2 = self.alpha_u * self.alpha_v;
        match self.kind {
            NdfKind::Beckmann => {
                // tan²α/m² with the two axes' slopes: (h_x² / α_u² + h_y² / α_v²) / cos²α
                let t = (h.x * h.x / (self.alpha_u * self.alpha_u)
                    + h.y * h.y / (self.alpha_v * self.alpha_v))
                    / cos2;
                (-t).exp() / (m2 * cos4)
            }
            NdfKind::Ggx => {
                let q = h.x * h.x / (self.alpha_u * self.alpha_u)
                    + h.y * h.y / (self.alpha_v * self.alpha_v)
                    + cos2;
                1.0 / (m2 * q * q)
            }
        }
    }

    /// `a = 1/(α_o tanθ_v)`; +∞ at normal incidence, 0 at grazing.
    fn a(&self, v: DVec3) -> f64 {
        let r = ((self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2)).sqrt();
        if r == 0.0 { f64::INFINITY } else { v.z.max(0.0) / r }
    }

    /// Smith Λ(v) (+∞ for v at or below the horizon).
    pub fn lambda(&self, v: DVec3, form: G1Form) -> f64 {
        if !(v.z > 0.0) {
            return f64::INFINITY;
        }
        let a = self.a(v);
        if a == f64::INFINITY {
            return 0.0;
        }
        match (self.kind, form) {
            (NdfKind::Beckmann, G1Form::Exact) => beckmann_lambda(a),
            (NdfKind::Beckmann, G1Form::MitsubaRational) => {
                let g1 = beckmann_g1_rational(a);
                if g1 > 0.0 { 1.0 / g1 - 1.0 } else { f64::INFINITY }
            }
            (NdfKind::Ggx, _) => ggx_lambda(a),
        }
    }

    /// G1(v) without the sidedness factor, computed directly (not through Λ) where a closed
    /// form exists.
    pub fn g1_of(&self, v: DVec3, form: G1Form) -> f64 {
        if !(v.z > 0.0) {
            return 0.0;
        }
        let a = self.a(v);
        if a == f64::INFINITY {
            return 1.0;
        }
        match (self.kind, form) {
            (NdfKind::Beckmann, G1Form::Exact) => 1.0 / (1.0 + beckmann_lambda(a)),
            (NdfKind::Beckmann, G1Form::MitsubaRational) => beckmann_g1_rational(a),
            // 2/(1 + √(1 + 1/a²)) = 2a/(a + √(a² + 1)): no cancellation at either end
            (NdfKind::Ggx, _) => 2.0 * a / (a + (a * a + 1.0).sqrt()),
        }
    }
}

/// Beckmann Λ(a) = (e^{−a²}/(a√π) − erfc a)/2, ≥ 0.
pub fn beckmann_lambda(a: f64) -> f64 {
    if a <= 0.0 {
        return f64::INFINITY;
    }
    if a > 26.0 {
        return 0.0; // both terms underflow below 1e-300
    }
    (0.5 * ((-a * a).exp() / (a * PI.sqrt()) - libm::erfc(a))).max(0.0)
}

/// Mitsuba 3's rational approximation of the Beckmann G1 (Walter et al. 2007 eq. 27).
pub fn beckmann_g1_rational(a: f64) -> f64 {
    if a >= 1.6 { 1.0 } else { (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a) }
}

/// GGX Λ(a) = (√(1 + 1/a²) − 1)/2 written without cancellation.
pub fn ggx_lambda(a: f64) -> f64 {
    if a <= 0.0 {
        return f64::INFINITY;
    }
    let t2 = 1.0 / (a * a);
    if !t2.is_finite() {
        return f64::INFINITY;
    }
    t2 / (2.0 * ((1.0 + t2).sqrt() + 1.0))
}

/// A distribution as the models use it: one lobe or Cook & Torrance's mixture of slopes.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// One distribution.
    Single(Ndf),
    /// `(w_j, D_j)` with Σ w_j = 1 and w_j > 0.
    Mixture(Vec<(f64, Ndf)>),
}

impl Distribution {
    /// D(h), normalised: ∫ D(h) (n·h) dω_h = 1 (the weighted sum for a mixture).
    pub fn d(&self, h: DVec3) -> f64 {
        match self {
            Distribution::Single(n) => n.d(h),
            Distribution::Mixture(c) => c.iter().map(|(w, n)| w * n.d(h)).sum(),
        }
    }

    /// D(h) without its normalisation, as Cook & Torrance 1982 write Beckmann's.
    pub fn d_unnormalized(&self, h: DVec3) -> f64 {
        match self {
            Distribution::Single(n) => n.d_unnormalized(h),
            Distribution::Mixture(c) => c.iter().map(|(w, n)| w * n.d_unnormalized(h)).sum(),
        }
    }

    /// Smith's Λ(v) in the given form (the weighted sum for a mixture).
    pub fn lambda(&self, v: DVec3, form: G1Form) -> f64 {
        match self {
            Distribution::Single(n) => n.lambda(v, form),
            Distribution::Mixture(c) => c.iter().map(|(w, n)| w * n.lambda(v, form)).sum(),
        }
    }

    /// Smith G1(v, h) = χ⁺((v·h)/(v·n)) / (1 + Λ(v)).
    pub fn g1(&self, v: DVec3, h: DVec3, form: G1Form) -> f64 {
        if !(v.dot(h) * v.z > 0.0) {
            return 0.0;
        }
        match self {
            Distribution::Single(n) => n.g1_of(v, form),
            Distribution::Mixture(_) => 1.0 / (1.0 + self.lambda(v, form)),
        }
    }

    /// Masking-shadowing G(l, v, h) for reflection (l, v above the surface, h their half vector).
    pub fn g(&self, masking: Masking, form: G1Form, l: DVec3, v: DVec3, h: DVec3) -> f64 {
        match masking {
            Masking::VCavity => v_cavity(l, v, h),
            Masking::SmithSeparable => self.g1(l, h, form) * self.g1(v, h, form),
            Masking::SmithCorrelated => {
                if !(l.dot(h) * l.z > 0.0 && v.dot(h) * v.z > 0.0) {
                    return 0.0;
                }
                1.0 / (1.0 + self.lambda(l, form) + self.lambda(v, form))
            }
        }
    }
}

/// The V-cavity G of Torrance–Sparrow / Cook–Torrance:
/// `min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h))`, 0 when a factor is not positive.
pub fn v_cavity(l: DVec3, v: DVec3, h: DVec3) -> f64 {
    let (nh, nv, nl, vh) = (h.z, v.z, l.z, v.dot(h));
    if !(nh > 0.0 && nv > 0.0 && nl > 0.0 && vh > 0.0) {
        return 0.0;
    }
    (2.0 * nh * nv / vh).min(2.0 * nh * nl / vh).min(1.0)
}

/// Unit f64 half vector of two f32 directions, and both as unit f64 vectors.
pub fn half_vector_f64(wi: glam::Vec3, wo: glam::Vec3) -> Option<(DVec3, DVec3, DVec3)> {
    let l = wi.as_dvec3().normalize_or_zero();
    let v = wo.as_dvec3().normalize_or_zero();
    let s = l + v;
    let n2 = s.length_squared();
    // any non-zero sum has a direction: both directions at cosθ = 1e-30, nearly opposite,
    // have |l + v|² ≈ 1e-32, and their lobe value is large, not 0
    (n2 > 0.0 && n2.is_finite()).then(|| (l, v, s / n2.sqrt()))
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n, f64).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { z } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1, 2, 5, 16, 48] {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let want = if deg % 2 == 1 { 0.0 } else { 2.0 / (deg as f64 + 1.0) };
                assert!((got - want).abs() < 1e-13, "n={n} deg={deg}: {got}");
            }
        }
    }

    use super::*;

    /// ∫ D(h) cosθ_h dω_h in slope space: slope = (α_u r cosφ, α_v r sinφ), r = tan t.
    fn projected_integral(n: &Ndf) -> f64 {
        let (nt, np) = (4000, 64);
        let mut sum = 0.0;
        for j in 0..np {
            let phi = 2.0 * PI * (j as f64 + 0.5) / np as f64;
            let mut acc = 0.0;
            for i in 0..=nt {
                let t = (PI / 2.0) * i as f64 / nt as f64;
                if i == nt {
                    continue; // integrand → 0 at r = ∞
                }
                let r = t.tan();
                let (sx, sy) = (n.alpha_u * r * phi.cos(), n.alpha_v * r * phi.sin());
                let h = DVec3::new(-sx, -sy, 1.0).normalize();
                // P22(slope) = D(h) cos⁴θ_h; d²slope = α_u α_v r dr dφ; dr = sec²t dt
                let f = n.d(h) * h.z.powi(4) * n.alpha_u * n.alpha_v * r / (t.cos() * t.cos());
                let wgt = if i == 0 {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                acc += wgt * f;
            }
            sum += acc * (PI / 2.0) / nt as f64 / 3.0;
        }
        sum * 2.0 * PI / np as f64
    }

    #[test]
    fn distributions_are_normalised() {
        for kind in [NdfKind::Beckmann, NdfKind::Ggx] {
            for (au, av) in [(0.05, 0.05), (0.3, 0.3), (1.0, 1.0), (0.1, 0.6), (1e-4, 1e-4), (2.0, 0.5)] {
                let n = Ndf::new(kind, au, av);
                let i = projected_integral(&n);
                assert!((i - 1.0).abs() < 1e-6, "{kind:?} {au} {av}: {i}");
            }
        }
    }

    #[test]
    fn unnormalised_is_pi_times_normalised() {
        let n = Ndf::new(NdfKind::Beckmann, 0.3, 0.2);
        for h in [DVec3::Z, DVec3::new(0.2, 0.1, 0.9).normalize(), DVec3::new(0.5, -0.4, 0.3).normalize()] {
            let r = n.d_unnormalized(h) / n.d(h);
            assert!((r - PI).abs() < 1e-12, "{r}");
        }
    }

    #[test]
    fn g1_is_one_at_normal_incidence_and_zero_at_grazing() {
        for kind in [NdfKind::Beckmann, NdfKind::Ggx] {
            for form in [G1Form::Exact, G1Form::MitsubaRational] {
                let d = Distribution::Single(Ndf::isotropic(kind, 0.5));
                assert_eq!(d.g1(DVec3::Z, DVec3::Z, form), 1.0);
                let near = DVec3::new(1e-3, 0.0, 1.0).normalize();
                assert!(d.g1(near, DVec3::Z, form) > 0.999999);
                let graze = DVec3::new(1.0, 0.0, 1e-12).normalize();
                let g = d.g1(graze, DVec3::Z, form);
                assert!(g.is_finite() && (0.0..1e-9).contains(&g), "{kind:?} {form:?} {g}");
                let flat = DVec3::X;
                assert_eq!(d.g1(flat, DVec3::Z, form), 0.0);
            }
        }
    }

    #[test]
    fn rational_fit_within_its_stated_error_of_exact() {
        for i in 1..4000 {
            let a = i as f64 * 1e-3;
            let exact = 1.0 / (1.0 + beckmann_lambda(a));
            let fit = beckmann_g1_rational(a);
            assert!((fit - exact).abs() / exact < 0.0036, "a={a}: {fit} vs {exact}");
        }
    }

    #[test]
    fn beckmann_lambda_is_smooth_where_the_terms_cancel() {
        // Λ(a) ≈ e^{−a²}/(4 a³ √π) for large a (asymptotic erfc expansion); check monotone ≥ 0
        let mut prev = f64::INFINITY;
        for i in 1..300 {
            let a = i as f64 * 0.1;
            let l = beckmann_lambda(a);
            assert!(l >= 0.0 && l <= prev, "a={a} {l} {prev}");
            prev = l;
        }
        let a: f64 = 4.0;
        let asym = (-a * a).exp() / (4.0 * a.powi(3) * PI.sqrt()) * (1.0 - 1.5 / (a * a));
        assert!((beckmann_lambda(a) - asym).abs() / asym < 0.02);
    }

    #[test]
    fn smith_forms_order_and_mixture_reduces_to_single() {
        let n = Ndf::isotropic(NdfKind::Beckmann, 0.4);
        let single = Distribution::Single(n);
        let mix = Distribution::Mixture(vec![(0.3, n), (0.7, n)]);
        let l = DVec3::new(0.6, 0.1, 0.5).normalize();
        let v = DVec3::new(-0.7, 0.2, 0.4).normalize();
        let h = (l + v).normalize();
        for form in [G1Form::Exact, G1Form::MitsubaRational] {
            let sep = single.g(Masking::SmithSeparable, form, l, v, h);
            let cor = single.g(Masking::SmithCorrelated, form, l, v, h);
            assert!(cor >= sep && cor <= 1.0, "{sep} {cor}");
            for m in [Masking::SmithSeparable, Masking::SmithCorrelated] {
                let (a, b) = (single.g(m, form, l, v, h), mix.g(m, form, l, v, h));
                assert!((a - b).abs() < 1e-12, "{m:?}: {a} {b}");
            }
            assert!((single.d(h) - mix.d(h)).abs() < 1e-12 * single.d(h));
        }
    }

    #[test]
    fn v_cavity_matches_its_formula() {
        let l = DVec3::new(0.8, 0.0, 0.2).normalize();
        let v = DVec3::new(-0.1, 0.3, 0.9).normalize();
        let h = (l + v).normalize();
        let want = (2.0 * h.z * v.z / v.dot(h)).min(2.0 * h.z * l.z / v.dot(h)).min(1.0);
        assert_eq!(v_cavity(l, v, h), want);
        assert!(want < 1.0);
        assert_eq!(v_cavity(DVec3::Z, DVec3::Z, DVec3::Z), 1.0);
    }

    #[test]
    fn grazing_nearly_opposite_directions_have_a_half_vector() {
        // cosθ = 1e-30 on both sides, 1.2e-16 rad off the mirror plane: |l + v|² ≈ 1.5e-32
        let wi = glam::Vec3::new(1.0, 0.0, 1e-30);
        let wo = glam::Vec3::new(-1.0, 1.2e-16, 1e-30);
        let (_, _, h) = half_vector_f64(wi, wo).expect("a direction");
        assert!((h.length() - 1.0).abs() < 1e-15 && h.z > 0.0 && h.y > 0.99, "{h:?}");
        assert!(half_vector_f64(wi, -wi).is_none());
    }

    #[test]
    fn tiny_alpha_is_finite() {
        for kind in [NdfKind::Beckmann, NdfKind::Ggx] {
            // α = 1e-6 is kept (Mitsuba's 1e-4 floor is its reader's business), 1e-9 is held at
            // the f32 resolution of directions
            let n = Ndf::isotropic(kind, 1e-6);
            assert_eq!(n.alpha_u, 1e-6);
            let peak = n.d(DVec3::Z);
            assert!(peak.is_finite() && (peak - 1.0 / (PI * 1e-12)).abs() < 1e-3 * peak);
            assert_eq!(Ndf::isotropic(kind, 1e-9).alpha_u, ALPHA_MIN);
            let off = n.d(DVec3::new(0.3, 0.0, 0.95).normalize());
            assert!(off.is_finite() && off >= 0.0 && off < 1e-3 * peak);
        }
    }
}
