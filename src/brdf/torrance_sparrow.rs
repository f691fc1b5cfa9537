//! Torrance–Sparrow 1967: off-specular reflection from a surface of V-groove mirror facets.
//!
//! K. E. Torrance, E. M. Sparrow, "Theory for off-specular reflection from roughened
//! surfaces", JOSA 57(9), 1105–1114, 1967. Facets are mirrors whose normals have the Gaussian
//! distribution `P(α) = b exp(−c² α²)` (α = angle between facet normal and mean normal, in
//! **degrees**, c in deg⁻¹: the paper's fits are c ≈ 0.035–0.05 deg⁻¹ for ground glass); facets
//! are symmetric V-grooves whose masking/shadowing the paper derives in the plane of the groove
//! (here Blinn's 1977 vector form `G = min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h))`); F is the
//! unpolarised Fresnel reflectance at the local incidence angle θ_d (h·ω). The specular BRDF is
//!
//! `f = k_s F(θ_d, η) G P(α) / (4 cosθ_i cosθ_o) + rd/π`
//!
//! (their radiance `L_r ∝ F G P(α) / cosθ_r` per unit incident irradiance, the 1/4 from the
//! solid-angle Jacobian of the half vector). The paper leaves b free (its plots are relative);
//! prism fixes b so the facet distribution is normalised, `∫ P(α) cosα dω = 1`, i.e.
//! `b = 1 / (2π ∫₀^{π/2} e^{−c²α²} cosα sinα dα)` (α converted to degrees inside the
//! exponent), integrated numerically once. The Lambertian `rd/π` is the paper's diffuse
//! component. Reciprocal; energy conserving for k_s + max(rd) ≤ 1.
//!
//! Terms: `specular` = 1 × k_s F G P/(4 cos cos) (λ-independent η) or an `OfScalar` dielectric
//! factor of cosθ_d (dispersive η); `diffuse` = rd(λ) × 1/π when rd is not zero.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::fresnel::{self, DielectricFresnel};
use super::microfacet::{gauss_legendre, half_vector_f64, v_cavity};
use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "torrance-sparrow",
    name: "Torrance-Sparrow",
    citation: "K. E. Torrance, E. M. Sparrow, Theory for off-specular reflection from roughened surfaces, \
               JOSA 57(9), 1105-1114, 1967",
    summary: "V-groove mirror facets with a Gaussian distribution of facet angles exp(-c^2 alpha^2), Fresnel, \
              V-groove masking; facet distribution normalised",
    params: &[
        ParamSpec::float(
            "c",
            0.05,
            "deg^-1",
            (0.0, f64::INFINITY),
            "c, width of P(α) = b exp(−c²α²), α in degrees",
        )
        .positive(),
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
    Ok(Arc::new(TorranceSparrow::new(p.float("c"), p.spectrum("eta"), p.float("ks"), p.spectrum("rd"))))
}

/// The Torrance–Sparrow BRDF.
#[derive(Clone, Debug)]
pub struct TorranceSparrow {
    c: f64,
    b: f64,
    eta: Spectrum,
    ks: f64,
    rd: Spectrum,
    terms: Vec<Term>,
}

/// Largest width parameter c [deg⁻¹] the model uses: a lobe of 1/c = 10⁻⁷ degrees is already
/// narrower than the f32 resolution of directions.
pub const C_MAX: f64 = 1e7;

/// `1 / (2π ∫₀^{π/2} exp(−c² α_deg²) cosα sinα dα)`.
pub fn normalisation(c: f64) -> f64 {
    let deg = 180.0 / PI;
    // the Gaussian is negligible (< e^{−64}) beyond α_deg = 8/c
    let top = (8.0 / c / deg).min(PI / 2.0);
    let (x, w) = gauss_legendre(96);
    let mut s = 0.0;
    for (lo, hi) in [(0.0, top / 4.0), (top / 4.0, top)] {
        for (x, w) in x.iter().zip(&w) {
            let a = lo + 0.5 * (x + 1.0) * (hi - lo);
            s += 0.5 * w * (hi - lo) * (-(c * a * deg).powi(2)).exp() * a.cos() * a.sin();
        }
    }
    1.0 / (2.0 * PI * s)
}

impl TorranceSparrow {
    /// The model with facet slope constant `c`, index η(λ), specular weight `ks` and diffuse reflectance `rd`.
    pub fn new(c: f64, eta: Spectrum, ks: f64, rd: Spectrum) -> Self {
        let mut terms = vec![match eta.as_constant() {
            Some(_) => Term::spectrum("specular", Spectrum::Constant(1.0)),
            None => Term::of_scalar("specular", Arc::new(DielectricFresnel { eta: eta.clone() })),
        }];
        if rd.as_constant() != Some(0.0) {
            terms.push(Term::spectrum("diffuse", rd.clone()));
        }
        // a facet distribution narrower than an f32 direction resolves (1/c < 3·10⁻⁶ degrees)
        // is held there: its normalisation ∝ c² would overflow f64 at c = 1e300
        let c = c.min(C_MAX);
        TorranceSparrow { c, b: normalisation(c), eta, ks, rd, terms }
    }

    /// `k_s G P(α) / (4 cosθ_i cosθ_o)` and cosθ_d.
    fn lobe(&self, wi: Vec3, wo: Vec3) -> Option<(f64, f64)> {
        if !both_above(wi, wo) {
            return None;
        }
        let (l, v, h) = half_vector_f64(wi, wo)?;
        let alpha_deg = h.z.clamp(-1.0, 1.0).acos().to_degrees();
        let p = self.b * (-(self.c * alpha_deg).powi(2)).exp();
        let g = v_cavity(l, v, h);
        let value =
            super::guard::at_most(self.ks * g * p / (4.0 * l.z * v.z), super::cook_torrance::MAX_LOBE);
        Some((value, v.dot(h).clamp(0.0, 1.0)))
    }
}

impl Brdf for TorranceSparrow {
    fn id(&self) -> &'static str {
        "torrance-sparrow"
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
        self.ks + self.rd.max_visible().max(0.0) <= 1.0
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

    #[test]
    fn an_extremely_narrow_distribution_stays_finite() {
        // c = 1e300 made the normalisation ∝ c² infinite: f = ∞ at the mirror direction
        let ts = TorranceSparrow::new(1e300, Spectrum::Constant(1.5), 1.0, Spectrum::Constant(0.0));
        let b: &dyn Brdf = &ts;
        for (i, o) in [(30.0, 30.0), (30.0, 31.0), (89.9, 89.9)] {
            let v = b.eval_one(direction_deg(i, 0.0), direction_deg(o, 180.0), 550.0);
            assert!(v.is_finite() && v >= 0.0, "{i} {o}: {v}");
        }
        // half a degree off the mirror the lobe (1e-7° wide) is exactly 0, not ∞·0 saturated
        assert_eq!(b.eval_one(direction_deg(30.0, 0.0), direction_deg(31.0, 180.0), 550.0), 0.0);
    }

    #[test]
    fn facet_distribution_is_normalised_and_narrow_limit_is_gaussian() {
        // c large: ∫ b e^{−c²α²} α dα · 2π ≈ 1 with α in radians → b ≈ c_rad²/π
        let c = 2.0;
        let c_rad = c * 180.0 / PI;
        assert!((normalisation(c) / (c_rad * c_rad / PI) - 1.0).abs() < 1e-3);
        // mirror configuration at normal incidence: f = F(1) G P(0)/4, P(0) = b
        let ts = TorranceSparrow::new(0.05, Spectrum::Constant(1.5), 1.0, Spectrum::Constant(0.0));
        let b: Arc<dyn Brdf> = Arc::new(ts.clone());
        let got = b.eval_one(Vec3::Z, Vec3::Z, 550.0) as f64;
        let want = fresnel::f0_of_eta(1.5) * ts.b / 4.0;
        assert!((got - want).abs() / want < 1e-6, "{got} {want}");
        assert_eq!(b.eval_one(direction_deg(30.0, 0.0), direction_deg(95.0, 0.0), 550.0), 0.0);
    }
}
