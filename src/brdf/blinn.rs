//! Blinn 1977: Torrance–Sparrow highlights with ellipsoidal (Trowbridge–Reitz) microfacets.
//!
//! J. F. Blinn, "Models of light reflection for computer synthesized pictures", SIGGRAPH 1977
//! (Computer Graphics 11(2), 192–198). Blinn's third distribution, the Trowbridge–Reitz
//! ellipsoids of revolution with eccentricity c₃ (0 < c₃ ≤ 1; small = shiny):
//!
//! `D₃ = (c₃² / (cos²α (c₃² − 1) + 1))²`   (α = angle between N and H; D₃(0) = 1),
//!
//! with the Torrance–Sparrow masking in Blinn's vector form
//! `G = min(1, 2(N·H)(N·E)/(E·H), 2(N·H)(N·L)/(E·H))` and Fresnel F(E·H). Blinn's specular
//! intensity is `k_s D G F / (N·E)` per unit incident irradiance, i.e.
//!
//! * `normalization = blinn1977`: `f = k_s D₃ G F / ((N·L)(N·E))` (peak-1 D₃: not energy
//!   conserving, the lecture's form);
//! * `normalization = normalized`: D₃ replaced by the normalised Trowbridge–Reitz (GGX) lobe,
//!   which is exactly `D₃ / (π c₃²)` with α = c₃, and the microfacet 1/4:
//!   `f = k_s D₃ G F / (4π c₃² (N·L)(N·E))`.
//!
//! plus an optional Lambertian `rd/π`. F: exact dielectric with η (λ-dependent η → `OfScalar`).
//! Reciprocal; claims energy conservation for `normalized` with k_s + max(rd) ≤ 1.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::fresnel::{self, DielectricFresnel};
use super::microfacet::{half_vector_f64, v_cavity};
use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "blinn",
    name: "Blinn (Trowbridge-Reitz microfacets)",
    citation: "J. F. Blinn, Models of light reflection for computer synthesized pictures, SIGGRAPH 1977; \
               T. S. Trowbridge, K. P. Reitz, JOSA 65(5), 1975",
    summary: "ellipsoidal microfacets D3 = (c3^2/(cos^2 a (c3^2-1)+1))^2 with V-groove G and Fresnel",
    params: &[
        ParamSpec::float("c3", 0.3, "1", (0.0, f64::INFINITY), "c₃, eccentricity of the ellipsoidal facets")
            .positive_up_to(1.0),
        ParamSpec::choice(
            "normalization",
            &["blinn1977", "normalized"],
            "blinn1977",
            "blinn1977: k_s D₃ G F/((N·L)(N·E)); normalized: D₃/(π c₃²) and the 1/4 (GGX, α = c₃)",
        ),
        ParamSpec::spectrum(
            "eta",
            1.5,
            (0.0, f64::INFINITY),
            "η, relative index of refraction of the facets",
        )
        .positive(),
        ParamSpec::float("ks", 1.0, "1", (0.0, 1.0), "k_s, scale of the specular component"),
        ParamSpec::spectrum("rd", 0.0, (0.0, 1.0), "rd, albedo of the Lambertian component: rd/π"),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Blinn::new(
        p.float("c3"),
        p.choice("normalization") == "normalized",
        p.spectrum("eta"),
        p.float("ks"),
        p.spectrum("rd"),
    )))
}

/// Blinn's 1977 microfacet BRDF.
#[derive(Clone, Debug)]
pub struct Blinn {
    c3: f64,
    normalized: bool,
    eta: Spectrum,
    ks: f64,
    rd: Spectrum,
    terms: Vec<Term>,
}

/// Blinn's D₃ (peak 1 at α = 0).
pub fn d3(cos_alpha: f64, c3: f64) -> f64 {
    let c2 = c3 * c3;
    (c2 / (cos_alpha * cos_alpha * (c2 - 1.0) + 1.0)).powi(2)
}

impl Blinn {
    /// The model with distribution constant `c3`, `normalized` distribution or not, index η(λ), specular weight `ks` and diffuse reflectance `rd`.
    pub fn new(c3: f64, normalized: bool, eta: Spectrum, ks: f64, rd: Spectrum) -> Self {
        let mut terms = vec![match eta.as_constant() {
            Some(_) => Term::spectrum("specular", Spectrum::Constant(1.0)),
            None => Term::of_scalar("specular", Arc::new(DielectricFresnel { eta: eta.clone() })),
        }];
        if rd.as_constant() != Some(0.0) {
            terms.push(Term::spectrum("diffuse", rd.clone()));
        }
        Blinn { c3, normalized, eta, ks, rd, terms }
    }

    /// `k_s D₃ G / norm` and cosθ_d.
    fn lobe(&self, wi: Vec3, wo: Vec3) -> Option<(f64, f64)> {
        if !both_above(wi, wo) {
            return None;
        }
        let (l, v, h) = half_vector_f64(wi, wo)?;
        let d = d3(h.z, self.c3);
        let norm = if self.normalized { 4.0 * PI * self.c3 * self.c3 } else { 1.0 };
        let value = self.ks * d * v_cavity(l, v, h) / (norm * l.z * v.z);
        Some((
            super::guard::at_most(super::guard::finite_or(value, 0.0), super::cook_torrance::MAX_LOBE),
            v.dot(h).clamp(0.0, 1.0),
        ))
    }
}

impl Brdf for Blinn {
    fn id(&self) -> &'static str {
        "blinn"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        fresnel::fresnel_lobe_eval(self.lobe(wi, wo), &self.eta, &self.rd, lambda, out);
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        fresnel::fresnel_lobe_weights(self.lobe(wi, wo), &self.eta, self.terms.len() > 1, out);
    }

    fn claims_energy_conservation(&self) -> bool {
        self.normalized && self.ks + self.rd.max_visible().max(0.0) <= 1.0
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        (self.terms.len() > 1).then(|| self.rd.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::direction_deg;
    use crate::brdf::microfacet::{Ndf, NdfKind};

    #[test]
    fn d3_is_the_trowbridge_reitz_lobe_scaled() {
        for c3 in [0.05, 0.3, 0.9] {
            let ndf = Ndf::isotropic(NdfKind::Ggx, c3);
            for i in 0..20 {
                let t = i as f64 * 0.07;
                let h = glam::DVec3::new(t.sin(), 0.0, t.cos());
                let r = d3(h.z, c3) / (PI * c3 * c3) / ndf.d(h);
                assert!((r - 1.0).abs() < 1e-9, "c3={c3} θ={t}: {r}");
            }
        }
        assert_eq!(d3(1.0, 0.4), 1.0);
    }

    #[test]
    fn normalized_is_blinn1977_over_four_pi_c3_squared() {
        let eta = Spectrum::Constant(1.5);
        let zero = Spectrum::Constant(0.0);
        let a: Arc<dyn Brdf> = Arc::new(Blinn::new(0.3, false, eta.clone(), 1.0, zero.clone()));
        let b: Arc<dyn Brdf> = Arc::new(Blinn::new(0.3, true, eta, 1.0, zero));
        let (wi, wo) = (direction_deg(35.0, 0.0), direction_deg(50.0, 170.0));
        let r = a.eval_one(wi, wo, 550.0) as f64 / b.eval_one(wi, wo, 550.0) as f64;
        assert!((r / (4.0 * PI * 0.09) - 1.0).abs() < 1e-6, "{r}");
    }
}
