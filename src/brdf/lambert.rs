//! Lambert's diffuse reflector.
//!
//! `f_r = ρ(λ) / π` with albedo ρ ∈ [0, 1] (energy conserving, reciprocal), or the lecture's raw
//! form `I_d = k_d (n·l) L_d`, i.e. `f_r = k_d(λ)` (conventions §3): the same lobe with the 1/π
//! folded into k_d, so directional albedo is π k_d and energy is conserved only for k_d ≤ 1/π.
//!
//! J. H. Lambert, *Photometria, sive de mensura et gradibus luminis, colorum et umbrae*, 1760.
//!
//! Terms: one, `diffuse` = ρ(λ) × 1/π (or k_d(λ) × 1): separable.

use std::f32::consts::FRAC_1_PI;
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "lambert",
    name: "Lambert",
    citation: "J. H. Lambert, Photometria, sive de mensura et gradibus luminis, colorum et umbrae, 1760",
    summary: "ideal diffuse reflection: f = albedo/pi, or the lecture's raw f = kd",
    params: &[
        ParamSpec::spectrum("albedo", 0.5, (0.0, 1.0), "ρ, diffuse albedo: f = ρ/π (default form)"),
        ParamSpec::spectrum(
            "kd",
            0.0,
            (0.0, f64::INFINITY),
            "k_d, the lecture's raw coefficient: f = k_d (no 1/π); exclusive with albedo",
        )
        .non_negative()
        .optional(),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    if p.is_given("kd") && p.is_given("albedo") {
        return Err(InputError::msg("`lambert` takes either `albedo` (f = ρ/π) or `kd` (f = k_d), not both"));
    }
    Ok(Arc::new(match p.spectrum_opt("kd") {
        Some(kd) => Lambert::raw(kd),
        None => Lambert::new(p.spectrum("albedo")),
    }))
}

/// Lambertian reflector: `f = scale · ρ(λ)` with scale 1/π (albedo form) or 1 (raw k_d form).
#[derive(Clone, Debug)]
pub struct Lambert {
    rho: Spectrum,
    raw: bool,
    terms: [Term; 1],
}

impl Lambert {
    /// `f = ρ/π`.
    pub fn new(albedo: Spectrum) -> Self {
        Lambert { terms: [Term::spectrum("diffuse", albedo.clone())], rho: albedo, raw: false }
    }

    /// The lecture's `f = k_d`.
    pub fn raw(kd: Spectrum) -> Self {
        Lambert { terms: [Term::spectrum("diffuse", kd.clone())], rho: kd, raw: true }
    }

    fn scale(&self) -> f32 {
        if self.raw { 1.0 } else { FRAC_1_PI }
    }
}

impl Brdf for Lambert {
    fn id(&self) -> &'static str {
        "lambert"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        self.rho.eval_lanes(lambda, out);
        let s = self.scale();
        for v in out.iter_mut() {
            *v *= s;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        out[0] = TermWeight { geometric: if both_above(wi, wo) { self.scale() } else { 0.0 }, x: 0.0 };
    }

    fn term_weights_lanes(&self, wi: &[Vec3], wo: &[Vec3], out: &mut [[TermWeight; super::LANES]]) {
        let scale = self.scale();
        for (i, (a, b)) in wi.iter().zip(wo).enumerate().take(super::LANES) {
            out[0][i] = TermWeight { geometric: if both_above(*a, *b) { scale } else { 0.0 }, x: 0.0 };
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        !self.raw
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn sampler(&self) -> Option<super::sampling::BrdfSampler> {
        Some(super::sampling::BrdfSampler::single(super::sampling::Lobe::Cosine))
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        Some(if self.raw { self.rho.scaled(std::f64::consts::PI) } else { self.rho.clone() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::direction_deg;

    #[test]
    fn value_is_albedo_over_pi_and_raw_kd() {
        let b: Arc<dyn Brdf> = INFO.with_defaults().unwrap();
        let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(60.0, 120.0));
        assert!((b.eval_one(wi, wo, 550.0) - 0.5 / std::f32::consts::PI).abs() < 1e-7);
        let raw = Lambert::raw(Spectrum::Constant(0.2));
        assert_eq!((&raw as &dyn Brdf).eval_one(wi, wo, 550.0), 0.2);
        assert_eq!(b.eval_one(direction_deg(100.0, 0.0), wo, 550.0), 0.0);
    }

    #[test]
    fn kd_form_does_not_claim_conservation() {
        let b = INFO.instantiate(vec![("kd".into(), super::super::ParamValue::Float(0.9))]).unwrap();
        assert!(!b.claims_energy_conservation());
        assert!(INFO.with_defaults().unwrap().claims_energy_conservation());
    }
}
