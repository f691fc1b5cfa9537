//! Mitsuba 3's (smooth) `plastic`: a diffuse base under a smooth dielectric coating.
//!
//! W. Jakob et al., Mitsuba 3 renderer, `src/bsdfs/plastic.cpp` (2022); the layering follows
//! Weidlich & Wilkie 2007. With η = int_ior/ext_ior and F the exact dielectric Fresnel:
//!
//! `f = ρ'(λ) · (1/π) · (1/η²) · (1 − F(cosθ_i, η)) · (1 − F(cosθ_o, η))`
//!
//! with ρ' = ρ/(1 − F_dr) (`nonlinear = false`, the texture colour is preserved) or
//! ρ/(1 − ρ F_dr) (`nonlinear = true`, internal scattering darkens and saturates), F_dr the
//! coating's internal diffuse reflectance. `internal_reflectance = mitsuba-fit` uses Mitsuba's
//! fit (Egan & Hilgeman 1973 for η < 1, d'Eon & Irving 2011 otherwise, evaluated at 1/η);
//! `exact` integrates F_dr = 2∫₀¹ F(μ, 1/η) μ dμ.
//!
//! **The coating's specular reflection `specular_reflectance(λ) · F(cosθ_i, η)` is a Dirac delta
//! in the mirror direction.** f_r has no finite value for it, so `eval` (like Mitsuba's
//! `eval`) returns only the diffuse part: a point or directional light never produces a
//! highlight on `plastic`; use `roughplastic` for one. The delta's weight is available as
//! [`Plastic::specular_delta`] for mirror rays.
//!
//! Terms: one, `diffuse` = ρ(λ) × (1−F_i)(1−F_o)/(π η² (1 − F_dr)) (linear) or an `OfScalar`
//! factor ρ/(1 − ρ F_dr) × (1−F_i)(1−F_o)/(π η²) (nonlinear, constant in x). Reciprocal; the
//! directional albedo including the delta is (1 − F_o) ρ_eff + F_o ≤ 1.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::fresnel;
use super::microfacet::gauss_legendre;
use super::{
    Brdf, ModelInfo, ParamDefault, ParamKind, ParamSpec, Params, ScalarSpectral, Term, TermWeight, both_above,
};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Parameters shared by `plastic` and `roughplastic` (Mitsuba's names and defaults).
pub mod coating_params {
    use super::*;
    /// `int_ior`: the coating's interior index of refraction.
    pub const INT_IOR: ParamSpec = ParamSpec::float(
        "int_ior",
        1.49,
        "1",
        (0.0, f64::INFINITY),
        "interior index of refraction (polypropylene 1.49)",
    )
    .positive();
    /// `ext_ior`: the exterior index of refraction.
    pub const EXT_IOR: ParamSpec = ParamSpec::float(
        "ext_ior",
        1.000277,
        "1",
        (0.0, f64::INFINITY),
        "exterior index of refraction (air 1.000277)",
    )
    .positive();
    /// `diffuse_reflectance`: ρ of the diffuse base.
    pub const DIFFUSE: ParamSpec =
        ParamSpec::spectrum("diffuse_reflectance", 0.5, (0.0, 1.0), "ρ, reflectance of the diffuse base");
    /// `specular_reflectance`: the factor on the coating's specular reflection.
    pub const SPECULAR: ParamSpec = ParamSpec::spectrum(
        "specular_reflectance",
        1.0,
        (0.0, 1.0),
        "k_s, factor on the coating's specular reflection (1 for physical realism)",
    );
    /// `nonlinear`: account for the colour shift of internal scattering (Mitsuba's `nonlinear`).
    pub const NONLINEAR: ParamSpec = ParamSpec {
        name: "nonlinear",
        kind: ParamKind::Bool,
        default: ParamDefault::Bool(false),
        unit: "",
        range: (0.0, 0.0),
        open_low: false,
        doc: "account for the colour shift of internal scattering: ρ/(1 − ρ F_dr) instead of ρ/(1 − F_dr)",
    };
}

/// η = int_ior / ext_ior (they must differ).
pub fn eta_from(p: &Params) -> Result<f64, InputError> {
    let (int, ext) = (p.float("int_ior"), p.float("ext_ior"));
    if int == ext {
        return Err(InputError::msg("`int_ior` and `ext_ior` must differ (an index-matched coating)")
            .with_hint("use `lambert` for a bare diffuse surface"));
    }
    Ok(int / ext)
}

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "plastic",
    name: "Smooth plastic (Mitsuba 3)",
    citation: "W. Jakob et al., Mitsuba 3, src/bsdfs/plastic.cpp, 2022; A. Weidlich, A. Wilkie, \
               Arbitrarily layered micro-facet surfaces, GRAPHITE 2007",
    summary: "diffuse base under a smooth dielectric coating; the coating's mirror reflection is a delta \
              that eval (and so a point light) never sees",
    params: &[
        coating_params::INT_IOR,
        coating_params::EXT_IOR,
        coating_params::DIFFUSE,
        coating_params::SPECULAR,
        coating_params::NONLINEAR,
        ParamSpec::choice(
            "internal_reflectance",
            &["mitsuba-fit", "exact"],
            "mitsuba-fit",
            "F_dr: Mitsuba's fit (Egan-Hilgeman / d'Eon-Irving) or the integral 2∫F(μ,1/η)μ dμ",
        ),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let eta = eta_from(p)?;
    let fdr = if p.choice("internal_reflectance") == "exact" {
        diffuse_fresnel_exact(1.0 / eta)
    } else {
        // (h2) the fit leaves [0, 1) for int_ior/ext_ior ≳ 3.9 (7.04 at η = 100: f < 0); use the integral there
        Some(diffuse_fresnel_fit(1.0 / eta))
            .filter(|f| (0.0..1.0).contains(f))
            .unwrap_or_else(|| diffuse_fresnel_exact(1.0 / eta))
    };
    Ok(Arc::new(Plastic::new(
        eta,
        p.spectrum("diffuse_reflectance"),
        p.spectrum("specular_reflectance"),
        p.bool("nonlinear"),
        fdr,
    )))
}

/// Mitsuba's fit of the hemispherical Fresnel reflectance 2∫F(μ, η)μ dμ: Egan & Hilgeman 1973
/// for η < 1, d'Eon & Irving 2011 (a quintic in 1/η) otherwise.
pub fn diffuse_fresnel_fit(eta: f64) -> f64 {
    let inv = 1.0 / eta;
    if eta < 1.0 {
        0.0636 * inv + eta * (eta * -1.4399 + 0.7099) + 0.6681
    } else {
        let c = [0.919317, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881];
        c.iter().rev().fold(0.0, |acc, &k| acc * inv + k)
    }
}

/// 2∫₀¹ F(μ, η) μ dμ, split at the critical angle (F = 1 below μ_c when η < 1).
pub fn diffuse_fresnel_exact(eta: f64) -> f64 {
    let mu_c = if eta < 1.0 { (1.0 - eta * eta).sqrt() } else { 0.0 };
    let (x, w) = gauss_legendre(64);
    // μ = μ_c + (1 − μ_c) s², s ∈ [0, 1]: removes the √ singularity of F at μ_c
    let tail: f64 = x
        .iter()
        .zip(&w)
        .map(|(x, w)| {
            let s = 0.5 * (x + 1.0);
            let mu = mu_c + (1.0 - mu_c) * s * s;
            0.5 * w * fresnel::dielectric(mu, eta) * mu * 2.0 * (1.0 - mu_c) * s
        })
        .sum();
    mu_c * mu_c + 2.0 * tail
}

/// The nonlinear diffuse factor ρ(λ)/(1 − ρ(λ) F_dr) (a function of λ alone, declared as an
/// `OfScalar` factor that ignores x because it is not a stored spectrum).
#[derive(Clone, Debug)]
pub struct NonlinearDiffuse {
    /// The diffuse base's reflectance ρ(λ).
    pub rho: Spectrum,
    /// F_dr, the coating's internal diffuse Fresnel reflectance.
    pub r_int: f64,
}

impl ScalarSpectral for NonlinearDiffuse {
    fn describe(&self) -> String {
        format!("rho/(1 - rho*{:.6})", self.r_int)
    }
    fn eval(&self, _x: f64, lambda_nm: f64) -> f64 {
        let r = self.rho.eval(lambda_nm);
        r / (1.0 - r * self.r_int)
    }
}

/// Mitsuba 3's smooth plastic (its non-delta part).
#[derive(Clone, Debug)]
pub struct Plastic {
    eta: f64,
    rho: Spectrum,
    ks: Spectrum,
    nonlinear: bool,
    fdr: f64,
    terms: [Term; 1],
}

impl Plastic {
    /// The model with relative index `eta`, diffuse base `rho`, specular factor `ks`, the `nonlinear` option and internal diffuse reflectance `fdr`.
    pub fn new(eta: f64, rho: Spectrum, ks: Spectrum, nonlinear: bool, fdr: f64) -> Self {
        let term = if nonlinear {
            Term::of_scalar("diffuse", Arc::new(NonlinearDiffuse { rho: rho.clone(), r_int: fdr }))
        } else {
            Term::spectrum("diffuse", rho.clone())
        };
        Plastic { eta, rho, ks, nonlinear, fdr, terms: [term] }
    }

    /// F_dr, the coating's internal diffuse reflectance.
    pub fn internal_reflectance(&self) -> f64 {
        self.fdr
    }

    /// Weight of the delta lobe in the mirror direction: k_s(λ) F(cosθ, η).
    pub fn specular_delta(&self, cos_theta: f64, lambda_nm: f64) -> f64 {
        if cos_theta <= 0.0 {
            0.0
        } else {
            self.ks.eval(lambda_nm) * fresnel::dielectric(cos_theta, self.eta)
        }
    }

    fn geometric(&self, wi: Vec3, wo: Vec3) -> f64 {
        let fi = fresnel::dielectric(wi.z as f64, self.eta);
        let fo = fresnel::dielectric(wo.z as f64, self.eta);
        (1.0 - fi) * (1.0 - fo) / (PI * self.eta * self.eta)
    }
}

impl Brdf for Plastic {
    fn id(&self) -> &'static str {
        "plastic"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let g = self.geometric(wi, wo);
        for (o, &l) in out.iter_mut().zip(lambda) {
            let rho = self.rho.eval(l as f64);
            let denom = 1.0 - if self.nonlinear { rho * self.fdr } else { self.fdr };
            *o = (rho / denom * g) as f32;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let g = if both_above(wi, wo) { self.geometric(wi, wo) } else { 0.0 };
        let g = if self.nonlinear { g } else { g / (1.0 - self.fdr) };
        out[0] = TermWeight { geometric: g as f32, x: 0.0 };
    }

    fn claims_energy_conservation(&self) -> bool {
        self.rho.max_visible() <= 1.0 && self.ks.max_visible() <= 1.0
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
    use crate::brdf::{ParamValue, direction_deg};

    #[test]
    fn fit_is_close_to_the_integral() {
        for eta in [1.2, 1.33, 1.49, 1.7, 2.0] {
            let (fit, exact) = (diffuse_fresnel_fit(1.0 / eta), diffuse_fresnel_exact(1.0 / eta));
            assert!((fit - exact).abs() / exact < 0.002, "η={eta}: fit {fit} exact {exact}");
            let (fit, exact) = (diffuse_fresnel_fit(eta), diffuse_fresnel_exact(eta));
            assert!((fit - exact).abs() / exact < 0.002, "η={eta} ext: fit {fit} exact {exact}");
        }
        // the reciprocity relation of the two hemispherical reflectances: 1 − F_int = (1 − F_ext)/η²
        let eta: f64 = 1.49;
        let (i, e) = (diffuse_fresnel_exact(1.0 / eta), diffuse_fresnel_exact(eta));
        assert!(((1.0 - i) - (1.0 - e) / (eta * eta)).abs() < 1e-10, "{i} {e}");
    }

    #[test]
    fn zero_diffuse_leaves_only_the_coating_delta() {
        let b = INFO.instantiate(vec![("diffuse_reflectance".into(), ParamValue::Float(0.0))]).unwrap();
        let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(30.0, 180.0));
        assert_eq!(b.eval_one(wi, wo, 550.0), 0.0);
        let p = Plastic::new(1.49 / 1.000277, Spectrum::Constant(0.0), Spectrum::Constant(1.0), false, 0.6);
        let c = 30f64.to_radians().cos();
        assert_eq!(p.specular_delta(c, 550.0), fresnel::dielectric(c, 1.49 / 1.000277));
    }

    #[test]
    fn nonlinear_darkens() {
        let mk = |nl: bool| {
            INFO.instantiate(vec![
                ("diffuse_reflectance".into(), ParamValue::Float(0.5)),
                ("nonlinear".into(), ParamValue::Bool(nl)),
            ])
            .unwrap()
        };
        let (wi, wo) = (direction_deg(20.0, 0.0), direction_deg(50.0, 90.0));
        assert!(mk(true).eval_one(wi, wo, 550.0) < mk(false).eval_one(wi, wo, 550.0));
    }
}
