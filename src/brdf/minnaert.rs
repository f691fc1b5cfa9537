//! Minnaert 1941: the limb-darkening law of the Moon, as a normalised BRDF.
//!
//! M. Minnaert, "The reciprocity principle in lunar photometry", Astrophysical Journal 93,
//! 403–410, 1941. Minnaert's law is `I ∝ μ_i^k μ_o^{k−1}` (μ = cosθ); as a BRDF
//! (`L_o = f E`, `E ∝ μ_i`) that is `f ∝ (μ_i μ_o)^{k−1}`, and prism uses the form normalised
//! so that the albedo at normal incidence is ρ for every k (the "normalised Minnaert" of the
//! Disney BRDF explorer, wdas/brdf `minnaert.brdf`):
//!
//! ```text
//! f = ρ (k + 1)/(2π) · (μ_i μ_o)^{k−1}
//! ```
//!
//! Its directional albedo is exact: `ρ(θ_i) = ρ (k+1) μ_i^{k−1} ∫₀¹ μ^k dμ = ρ μ_i^{k−1}`. So
//! k = 1 is Lambert, k > 1 darkens towards grazing (the limb of a dusty body) and k < 1
//! brightens there (velvet): for k < 1 the albedo exceeds ρ and diverges as θ_i → 90°.
//!
//! Parameters: `albedo` ρ(λ) ∈ [0, 1], `k` ∈ [0, 100] (Minnaert's exponent; wdas offers
//! 0.5–1, lunar fits give 0.5–1, the classic shading-language form 1–2).
//!
//! Claims: reciprocal; energy conservation only for k ≥ 1 (albedo ρ cos^{k−1}θ_i ≤ ρ ≤ 1).
//!
//! Declared terms: one, `diffuse` = ρ(λ) × (k+1)/(2π) (μ_i μ_o)^{k−1}. Separable.
//!
//! Numerics: `(μ_i μ_o)^{k−1}` in f64 (the product of two f32 cosines ≥ 10⁻⁹⁰ cannot
//! underflow); large k underflows to 0, small k at grazing is saturated at [`MAX_FACTOR`]
//! sr⁻¹ (reached only for k < 1 and μ_i μ_o ≲ 10⁻³⁰/(1−k)).

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Saturation of the geometric factor [sr⁻¹].
pub const MAX_FACTOR: f64 = 1e30;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "minnaert",
    name: "Minnaert 1941 (normalised)",
    citation: "M. Minnaert, The reciprocity principle in lunar photometry, Astrophysical Journal 93, 403-410, 1941",
    summary: "limb darkening / velvet: f = albedo (k+1)/(2 pi) (cos_i cos_o)^(k-1); k = 1 is Lambert; \
              conserves energy only for k >= 1",
    params: &[
        ParamSpec::spectrum("albedo", 0.5, (0.0, 1.0), "ρ, albedo at normal incidence"),
        ParamSpec::float(
            "k",
            0.8,
            "1",
            (0.0, f64::INFINITY),
            "k, Minnaert's exponent: 1 Lambert, > 1 limb darkening, < 1 velvet (no energy claim)",
        )
        .non_negative(),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Minnaert::new(p.spectrum("albedo"), p.float("k"))))
}

/// Normalised Minnaert reflector.
#[derive(Clone, Debug)]
pub struct Minnaert {
    rho: Spectrum,
    k: f64,
    terms: [Term; 1],
}

impl Minnaert {
    /// The model with albedo `rho` and limb-darkening exponent `k`.
    pub fn new(rho: Spectrum, k: f64) -> Self {
        Minnaert { terms: [Term::spectrum("diffuse", rho.clone())], rho, k }
    }

    /// `(k+1)/(2π) (μ_i μ_o)^{k−1}` (both directions above).
    pub fn factor(&self, wi: Vec3, wo: Vec3) -> f64 {
        let mi = wi.z as f64 / wi.as_dvec3().length();
        let mo = wo.z as f64 / wo.as_dvec3().length();
        let k = self.k;
        super::guard::at_most((k + 1.0) / (2.0 * PI) * (mi * mo).powf(k - 1.0), MAX_FACTOR)
    }
}

impl Brdf for Minnaert {
    fn id(&self) -> &'static str {
        "minnaert"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let g = self.factor(wi, wo);
        for (o, &l) in out.iter_mut().zip(lambda) {
            *o = (self.rho.eval(l as f64) * g) as f32;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let g = if both_above(wi, wo) { self.factor(wi, wo) } else { 0.0 };
        out[0] = TermWeight { geometric: g as f32, x: 0.0 };
    }

    fn claims_energy_conservation(&self) -> bool {
        self.k >= 1.0
    }

    fn is_reciprocal(&self) -> bool {
        true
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
    fn k_one_is_lambert_and_normal_incidence_is_k_independent() {
        let (wi, wo) = (direction_deg(70.0, 0.0), direction_deg(20.0, 100.0));
        let lam = Minnaert::new(Spectrum::Constant(0.6), 1.0);
        assert!(((&lam as &dyn Brdf).eval_one(wi, wo, 500.0) - 0.6 / std::f32::consts::PI).abs() < 1e-7);
        for k in [0.0, 0.5, 2.0, 50.0] {
            let b = Minnaert::new(Spectrum::Constant(1.0), k);
            let v = b.factor(Vec3::Z, Vec3::Z);
            assert!((v - (k + 1.0) / (2.0 * PI)).abs() < 1e-14, "{k}: {v}");
        }
    }

    #[test]
    fn power_law_in_the_cosines() {
        let b = Minnaert::new(Spectrum::Constant(1.0), 1.5);
        let (wi, wo) = (direction_deg(60.0, 0.0), direction_deg(60.0, 180.0));
        // (k+1)/(2π) (0.25)^{0.5} = 2.5/(2π) 0.5
        let expect = 2.5 / (2.0 * PI) * 0.5;
        assert!((b.factor(wi, wo) - expect).abs() < 1e-6 * expect);
    }

    #[test]
    fn extremes_stay_finite() {
        let g = Vec3::new(1.0, 0.0, 1e-38);
        let zero = Minnaert::new(Spectrum::Constant(1.0), 0.0);
        assert_eq!(zero.factor(g, g), MAX_FACTOR);
        let huge = Minnaert::new(Spectrum::Constant(1.0), 100.0);
        assert_eq!(huge.factor(g, Vec3::Z), 0.0);
        assert!(!zero.claims_energy_conservation() && huge.claims_energy_conservation());
    }
}
