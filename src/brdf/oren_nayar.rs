//! Oren–Nayar 1994: diffuse reflection from a surface of V-cavities with Gaussian slopes.
//!
//! M. Oren, S. K. Nayar, "Generalization of Lambert's reflectance model", SIGGRAPH '94,
//! 239–246, 1994 (the functional approximation, eqs. 30–31 and the qualitative model of §5).
//! σ is the standard deviation of the facet slope angle (**radians** in the formulas; the
//! parameter `sigma_deg` is in degrees), s = σ², α = max(θ_i, θ_o), β = min(θ_i, θ_o),
//! Δφ = φ_o − φ_i:
//!
//! ```text
//! qualitative  f = ρ/π [A + B max(0, cosΔφ) sinα tanβ]
//!              A = 1 − 0.5 s/(s + 0.33),  B = 0.45 s/(s + 0.09)
//!
//! full         f = ρ/π [C₁ + cosΔφ C₂ tanβ + (1 − |cosΔφ|) C₃ tan((α+β)/2)]        (L₁, direct)
//!                + 0.17 ρ²/π · s/(s + 0.13) · [1 − cosΔφ (2β/π)²]                   (L₂, interreflection)
//!              C₁ = 1 − 0.5 s/(s + 0.33)
//!              C₂ = 0.45 s/(s + 0.09) sinα                   if cosΔφ ≥ 0
//!                   0.45 s/(s + 0.09) (sinα − (2β/π)³)       otherwise
//!              C₃ = 0.125 s/(s + 0.09) (4αβ/π²)²
//! ```
//!
//! σ = 0 is Lambert (A = C₁ = 1, every other coefficient 0). The interreflection term is
//! quadratic in the albedo, so spectrally it is ρ(λ)² — a spectrum of its own.
//!
//! Parameters: `albedo` ρ(λ) ∈ [0, 1], `sigma_deg` σ ∈ [0°, 90°], `variant = qualitative | full`.
//!
//! Numerics: sinθ is `hypot(x, y)` and θ = atan2(sinθ, cosθ) (no `acos` near the pole);
//! `cosΔφ · sinθ_i sinθ_o = x_i x_o + y_i y_o` exactly, so cosΔφ is the clamped ratio, and 0
//! where sinθ_i sinθ_o = 0 (Δφ undefined on the normal; every term it multiplies vanishes
//! there: tanβ → 0 and C₃ ∝ β²). `tan((α+β)/2) = (sinα + sinβ)/(cosα + cosβ)` and
//! `tanβ = sinβ/cosβ` with cosβ = max(μ_i, μ_o) > 0: finite at grazing; the geometric factors
//! are saturated at [`MAX_FACTOR`] sr⁻¹ (reached only for cosθ ≲ 10⁻³⁰ on both sides).
//!
//! One deviation from the paper: the full model's L₁ bracket goes **negative** for rough
//! surfaces viewed in back-scatter near grazing (cosΔφ < 0, β → 90°, where `C₂ tanβ` tends to
//! `(6/π) 0.45 s/(s+0.09)` while C₁ → 0.5; measured −0.02 at σ = 0.7 rad, −0.27 at σ = π/2,
//! θ_i = 89.9°). A BRDF cannot be negative: prism clamps the bracket at 0 (the ρ² bracket is
//! ≥ 0 everywhere since 2β/π ≤ 1). The clamp is λ-independent, so the model stays separable.
//!
//! Claims: reciprocal (α, β, |cosΔφ| are symmetric). Energy: the qualitative model's albedo is
//! `ρ (A + B I(θ_i))` with `I(θ_i) = (2/π)∫ sinα tanβ μ_o sinθ_o dθ_o` increasing in θ_i to
//! I(90°) = 1/2, so it claims conservation exactly when `max_λ ρ · (A + B/2) ≤ 1` (false for
//! ρ = 1 and 0 < σ ≲ 19°: A + B/2 = 1.0151 at σ = 0.2 rad). The full model makes no claim: with
//! ρ = 1 its albedo exceeds 1 near grazing for σ up to about 0.6 rad (1.04 at σ = 0.2 rad,
//! θ_i = 89.9°; values in `docs/models.md`).
//!
//! Declared terms: qualitative `diffuse` = ρ(λ) × [A + …]/π; full `diffuse` = ρ(λ) × L₁/ρ and
//! `interreflection` = ρ(λ)² × L₂/ρ². Separable.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Saturation of the geometric factors [sr⁻¹].
pub const MAX_FACTOR: f64 = 1e30;

const VARIANTS: &[&str] = &["qualitative", "full"];

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "oren-nayar",
    name: "Oren-Nayar 1994",
    citation: "M. Oren, S. K. Nayar, Generalization of Lambert's reflectance model, SIGGRAPH '94, 239-246, 1994",
    summary: "rough diffuse (V-cavities, slope-angle deviation sigma): qualitative A + B max(0,cos dphi) sin a tan b, \
              or the full model with C1..C3 and the rho^2 interreflection term",
    params: &[
        ParamSpec::spectrum("albedo", 0.5, (0.0, 1.0), "ρ, albedo of the facets"),
        ParamSpec::float(
            "sigma_deg",
            20.0,
            "deg",
            (0.0, 90.0),
            "σ, standard deviation of the facet slope angle, degrees (0: Lambert)",
        ),
        ParamSpec::choice(
            "variant",
            VARIANTS,
            "qualitative",
            "qualitative (A, B) or full (C1, C2, C3 and the ρ² interreflection term)",
        ),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let full = p.choice("variant") == "full";
    Ok(Arc::new(OrenNayar::new(p.spectrum("albedo"), p.float("sigma_deg").to_radians(), full)))
}

/// `ρ(λ)²` as a spectrum.
fn squared(s: &Spectrum) -> Spectrum {
    match s.as_constant() {
        Some(c) => Spectrum::Constant(c * c),
        None => Spectrum::Product(Arc::new(s.clone()), Arc::new(s.clone())),
    }
}

/// The angles of a direction pair the model needs.
struct Angles {
    alpha: f64,
    beta: f64,
    sin_a: f64,
    sin_b: f64,
    cos_a: f64,
    cos_b: f64,
    /// cosΔφ, 0 where either direction is on the normal.
    cos_phi: f64,
}

fn angles(wi: Vec3, wo: Vec3) -> Angles {
    let (l, v) = (wi.as_dvec3().normalize(), wo.as_dvec3().normalize());
    let (si, so) = (l.x.hypot(l.y), v.x.hypot(v.y));
    let (ti, to) = (si.atan2(l.z), so.atan2(v.z));
    let den = si * so;
    let cos_phi = if den > 0.0 { ((l.x * v.x + l.y * v.y) / den).clamp(-1.0, 1.0) } else { 0.0 };
    let ((alpha, sin_a, cos_a), (beta, sin_b, cos_b)) =
        if ti >= to { ((ti, si, l.z), (to, so, v.z)) } else { ((to, so, v.z), (ti, si, l.z)) };
    Angles { alpha, beta, sin_a, sin_b, cos_a, cos_b, cos_phi }
}

/// Oren–Nayar, qualitative or full.
#[derive(Clone, Debug)]
pub struct OrenNayar {
    rho: Spectrum,
    full: bool,
    /// σ² (radians²).
    s: f64,
    conserves: bool,
    terms: Vec<Term>,
}

impl OrenNayar {
    /// σ in radians.
    pub fn new(rho: Spectrum, sigma_rad: f64, full: bool) -> Self {
        let s = sigma_rad * sigma_rad;
        let mut terms = vec![Term::spectrum("diffuse", rho.clone())];
        if full {
            terms.push(Term::spectrum("interreflection", squared(&rho)));
        }
        let (a, b) = (1.0 - 0.5 * s / (s + 0.33), 0.45 * s / (s + 0.09));
        let conserves = !full && rho.max_visible() * (a + 0.5 * b) <= 1.0;
        OrenNayar { rho, full, s, conserves, terms }
    }

    /// `(L₁/ρ, L₂/ρ²)`: the geometric factors of the two terms (both directions above).
    pub fn factors(&self, wi: Vec3, wo: Vec3) -> (f64, f64) {
        let g = angles(wi, wo);
        let s = self.s;
        let tan_b = g.sin_b / g.cos_b;
        if !self.full {
            let (a, b) = (1.0 - 0.5 * s / (s + 0.33), 0.45 * s / (s + 0.09));
            let l1 = (a + b * g.cos_phi.max(0.0) * g.sin_a * tan_b) / PI;
            return (super::guard::at_most(l1, MAX_FACTOR), 0.0);
        }
        let c1 = 1.0 - 0.5 * s / (s + 0.33);
        let k2 = 0.45 * s / (s + 0.09);
        let b3 = g.beta / FRAC_PI_2; // 2β/π
        let c2 = if g.cos_phi >= 0.0 { k2 * g.sin_a } else { k2 * (g.sin_a - b3 * b3 * b3) };
        let ab = 4.0 * g.alpha * g.beta / (PI * PI);
        let c3 = 0.125 * s / (s + 0.09) * ab * ab;
        let tan_half = (g.sin_a + g.sin_b) / (g.cos_a + g.cos_b);
        let bracket = c1 + g.cos_phi * c2 * tan_b + (1.0 - g.cos_phi.abs()) * c3 * tan_half;
        let l1 = bracket.max(0.0) / PI;
        let l2 = 0.17 / PI * s / (s + 0.13) * (1.0 - g.cos_phi * b3 * b3);
        (super::guard::at_most(l1, MAX_FACTOR), l2)
    }
}

impl Brdf for OrenNayar {
    fn id(&self) -> &'static str {
        "oren-nayar"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let (l1, l2) = self.factors(wi, wo);
        for (o, &l) in out.iter_mut().zip(lambda) {
            let rho = self.rho.eval(l as f64);
            *o = (rho * l1 + rho * rho * l2) as f32;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let (l1, l2) = if both_above(wi, wo) { self.factors(wi, wo) } else { (0.0, 0.0) };
        out[0] = TermWeight { geometric: l1 as f32, x: 0.0 };
        if self.full {
            out[1] = TermWeight { geometric: l2 as f32, x: 0.0 };
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        self.conserves
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn sampler(&self) -> Option<super::sampling::BrdfSampler> {
        Some(super::sampling::BrdfSampler::single(super::sampling::Lobe::Cosine))
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        Some(self.rho.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::direction_deg;

    #[test]
    fn full_model_at_60_60_matches_the_quadrature_note() {
        // π f = 1.34294 at θ_i = θ_o = 60°, Δφ = 0, σ = 0.5 rad, ρ = 1 (references-wave2 §3)
        let b = OrenNayar::new(Spectrum::Constant(1.0), 0.5, true);
        let (wi, wo) = (direction_deg(60.0, 30.0), direction_deg(60.0, 30.0));
        let v = (&b as &dyn Brdf).eval_one(wi, wo, 550.0) as f64 * PI;
        assert!((v - 1.342941).abs() < 2e-6, "{v}");
    }

    #[test]
    fn normal_incidence_has_no_azimuth_and_is_continuous() {
        let b = OrenNayar::new(Spectrum::Constant(0.8), 0.6, true);
        let wo = direction_deg(50.0, 40.0);
        let (at_n, _) = b.factors(Vec3::Z, wo);
        let near = Vec3::new(1e-20, 0.0, 1.0);
        let (at_near, _) = b.factors(near, wo);
        assert!(at_n.is_finite() && (at_n - at_near).abs() < 1e-12, "{at_n} {at_near}");
        // θ_i = 0: β = 0, so f = ρ C₁/π + L₂ with cosΔφ = 0
        let s: f64 = 0.36;
        let c1 = 1.0 - 0.5 * s / (s + 0.33);
        assert!((at_n - c1 / PI).abs() < 1e-12);
    }

    #[test]
    fn back_scatter_bracket_is_clamped_at_zero() {
        // σ = 80°: the raw bracket is negative at θ = 89.9° in back-scatter
        let b = OrenNayar::new(Spectrum::Constant(0.1), 80f64.to_radians(), true);
        let (wi, wo) = (direction_deg(89.9, 0.0), direction_deg(89.9, 180.0));
        let (l1, l2) = b.factors(wi, wo);
        assert_eq!(l1, 0.0);
        assert!(l2 > 0.0);
        assert!((&b as &dyn Brdf).eval_one(wi, wo, 500.0) > 0.0);
    }

    #[test]
    fn qualitative_claim_uses_the_grazing_bound() {
        // σ = 0.2 rad: A + B/2 = 1.0151 > 1
        assert!(!OrenNayar::new(Spectrum::Constant(1.0), 0.2, false).claims_energy_conservation());
        assert!(OrenNayar::new(Spectrum::Constant(0.98), 0.2, false).claims_energy_conservation());
        assert!(OrenNayar::new(Spectrum::Constant(1.0), 0.6, false).claims_energy_conservation());
        assert!(!OrenNayar::new(Spectrum::Constant(0.5), 0.6, true).claims_energy_conservation());
        assert_eq!(OrenNayar::new(Spectrum::Constant(0.5), 0.6, true).terms().len(), 2);
    }
}
