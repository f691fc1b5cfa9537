//! The Lommel–Seeliger law: single isotropic scattering in a semi-infinite particulate medium.
//!
//! E. Lommel, "Die Photometrie der diffusen Zurückwerfung", Annalen der Physik 272(2), 473–502,
//! 1889; H. Seeliger, "Zur Photometrie zerstreut reflectirender Substanzen", Sitzungsberichte
//! der Bayerischen Akademie der Wissenschaften 18, 201–248, 1888. In the notation of B. Hapke,
//! *Theory of Reflectance and Emittance Spectroscopy* (Cambridge, 1993/2012), the
//! bidirectional reflectance of a half-space of isotropic scatterers with single-scattering
//! albedo w, counting single scattering only, is `r = (w/4π) μ₀/(μ₀ + μ)`, so the BRDF
//! (`r = f μ₀`) is
//!
//! ```text
//! f_r = w(λ) / (4π (μ₀ + μ)),     μ₀ = cosθ_i, μ = cosθ_o.
//! ```
//!
//! Parameter: `albedo` = w(λ) ∈ [0, 1], the single-scattering albedo (conventions §3).
//!
//! Directional albedo (closed form, `∫ f μ dω` in polar coordinates about the normal):
//! `A(μ₀) = (w/2) [1 − μ₀ ln(1 + 1/μ₀)]`, 0.1534 w at normal incidence, rising to w/2 at grazing
//! incidence. It is ≤ w/2 ≤ 1: the model claims energy conservation. It is reciprocal.
//! The bihemispherical (spherical) albedo `2 ∫ A(μ₀) μ₀ dμ₀ = (2/3)(1 − ln 2) w = 0.2046 w` is
//! the model's [`Brdf::diffuse_albedo`], the default ambient coefficient (conventions §2).
//!
//! Numerics: f diverges as both directions approach the horizon; the denominator is floored at
//! [`MIN_COS_SUM`] so f stays finite (≤ 8·10²⁸ sr⁻¹) for any pair of directions above it.
//!
//! Declared terms: one, `single-scattering` = w(λ) × 1/(4π (μ₀ + μ)): separable.

use std::f64::consts::{LN_2, PI};
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Floor of `μ₀ + μ`.
pub const MIN_COS_SUM: f32 = 1e-30;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "lommel-seeliger",
    name: "Lommel-Seeliger",
    citation: "E. Lommel, Die Photometrie der diffusen Zurueckwerfung, Annalen der Physik 272(2), 473-502, 1889; \
               H. Seeliger, Zur Photometrie zerstreut reflectirender Substanzen, Sitzungsber. Bayer. Akad. Wiss. 18, 201-248, 1888",
    summary: "single isotropic scattering in a particulate half-space: f = w/(4 pi (cos i + cos o)); reciprocal, albedo <= w/2",
    params: &[ParamSpec::spectrum(
        "albedo",
        0.5,
        (0.0, 1.0),
        "w, single-scattering albedo of the particles: f = w/(4π(μ₀ + μ))",
    )],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(LommelSeeliger::new(p.spectrum("albedo"))))
}

/// Directional albedo of the law for w = 1: `(1/2) [1 − μ₀ ln(1 + 1/μ₀)]` (μ₀ ∈ (0, 1]).
pub fn albedo_per_w(mu0: f64) -> f64 {
    if mu0 <= 0.0 {
        return 0.5;
    }
    0.5 * (1.0 - mu0 * (1.0 / mu0).ln_1p())
}

/// The Lommel–Seeliger BRDF.
#[derive(Clone, Debug)]
pub struct LommelSeeliger {
    w: Spectrum,
    terms: [Term; 1],
}

impl LommelSeeliger {
    /// With single-scattering albedo w(λ).
    pub fn new(w: Spectrum) -> Self {
        LommelSeeliger { terms: [Term::spectrum("single-scattering", w.clone())], w }
    }

    /// `1/(4π (μ₀ + μ))` (both directions above the surface).
    #[inline]
    fn geometric(wi: Vec3, wo: Vec3) -> f32 {
        let inv_4pi = (0.25 / PI) as f32;
        inv_4pi / (wi.z + wo.z).max(MIN_COS_SUM)
    }
}

impl Brdf for LommelSeeliger {
    fn id(&self) -> &'static str {
        "lommel-seeliger"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        self.w.eval_lanes(lambda, out);
        let g = Self::geometric(wi, wo);
        for v in out.iter_mut() {
            *v *= g;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let g = if both_above(wi, wo) { Self::geometric(wi, wo) } else { 0.0 };
        out[0] = TermWeight { geometric: g, x: 0.0 };
    }

    fn claims_energy_conservation(&self) -> bool {
        true
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        Some(self.w.scaled(2.0 / 3.0 * (1.0 - LN_2)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::albedo::{Options, directional_albedo};
    use crate::brdf::{ParamValue, direction_deg};

    fn model(w: f64) -> Arc<dyn Brdf> {
        INFO.instantiate(vec![("albedo".into(), ParamValue::Float(w))]).unwrap()
    }

    #[test]
    fn value_is_w_over_4pi_sum_of_cosines() {
        let b = model(0.8);
        let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(70.0, 123.0));
        let expect = 0.8 / (4.0 * std::f32::consts::PI * (wi.z + wo.z));
        assert!((b.eval_one(wi, wo, 550.0) - expect).abs() < 1e-7 * expect);
        assert_eq!(b.eval_one(direction_deg(95.0, 0.0), wo, 550.0), 0.0);
        assert!(b.eval_one(Vec3::new(1.0, 0.0, 1e-38), Vec3::new(0.0, 1.0, 1e-40), 500.0).is_finite());
    }

    #[test]
    fn closed_form_albedo_matches_quadrature() {
        // A(μ₀) = (w/2)[1 − μ₀ ln(1 + 1/μ₀)]: 0.1534 w at 0°, 0.2253 w at 60° (notes §3)
        assert!((albedo_per_w(1.0) - 0.153426).abs() < 1e-6);
        assert!((albedo_per_w(0.5) - 0.225347).abs() < 1e-6);
        let w = 0.9;
        let b = model(w);
        for th in [0.0, 30.0, 60.0, 80.0, 89.0] {
            let wi = direction_deg(th, 40.0);
            let est = directional_albedo(b.as_ref(), wi, &[550.0], &Options::default());
            let exact = w * albedo_per_w(wi.z as f64);
            assert!(
                (est.value[0] - exact).abs() < 2e-4 * exact + est.error,
                "θ_i = {th}: {} vs {exact}",
                est.value[0]
            );
        }
    }

    #[test]
    fn spherical_albedo_is_two_thirds_one_minus_ln2() {
        // 2 ∫ A(μ₀) μ₀ dμ₀ by the midpoint rule on the closed form
        let n = 200_000;
        let s: f64 = (0..n)
            .map(|k| {
                let m = (k as f64 + 0.5) / n as f64;
                2.0 * albedo_per_w(m) * m / n as f64
            })
            .sum();
        let ka = model(1.0).diffuse_albedo().unwrap().eval(550.0);
        assert!((s - ka).abs() < 1e-6, "{s} vs {ka}");
    }
}
