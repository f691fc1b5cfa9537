//! Cook–Torrance 1982 and its modern microfacet variants.
//!
//! R. L. Cook, K. E. Torrance, "A reflectance model for computer graphics", ACM TOG 1(1),
//! 7–24, 1982. The paper's bidirectional reflectance is `R = s R_s + d R_d` (s + d = 1) with
//! `R_s = F D G / (π (N·L)(N·V))`, `D = exp(−(tanα/m)²)/(m² cos⁴α)` (Beckmann **without** 1/π),
//! optionally a weighted mixture of slopes `D = Σ_j w_j D(m_j)`, the V-cavity
//! `G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))` and the unpolarised Fresnel F at
//! `c = V·H = cosθ_d`. R_d is Lambertian: here `R_d = rd/π`.
//!
//! Variant parameters (conventions §3):
//! * `normalization = ct1982`: `F D_u G/(π (n·l)(n·v))` with the paper's unnormalised D_u
//!   (= π × the normalised D for every distribution); `walter2007`: `F D G/(4 (n·l)(n·v))`
//!   with normalised D (Walter et al. 2007). So ct1982 = 4 × walter2007 exactly.
//! * `distribution = beckmann | ggx | mixture` (mixture: Beckmann slopes `m1..m3`, weights
//!   `w1..w3`, Σw = 1); `alpha` or `alpha_u`/`alpha_v` (Mitsuba's tangent frame).
//! * `masking = v-cavity | smith-separable | smith-correlated`, `g1 = exact | mitsuba-rational`
//!   (see [`super::microfacet`]).
//! * `fresnel = dielectric` (`eta`, possibly λ-dependent; or η(λ) from `f0` by the paper's
//!   `n = (1+√F0)/(1−√F0)`), `schlick` (`f0`), `conductor`: the exact conductor Fresnel
//!   F(cosθ_d; n(λ), k(λ)) of [`super::conductor`], per wavelength, with `metal = ID` (a
//!   measured table of conventions §7, default `Cu`; resolved through the scene's metal library
//!   by [`super::metal_params::instantiate`]) or `eta` = n(λ) and `k` = k(λ) spectra. Giving
//!   `metal` or `k` without `fresnel` selects `conductor`.
//! * `preset = mitsuba` defaults normalization = walter2007, masking = smith-separable,
//!   g1 = mitsuba-rational and α = 0.1: with `distribution = beckmann | ggx` this is
//!   Mitsuba 3's `roughconductor` / the specular lobe of `roughplastic` (validated against
//!   Mitsuba in `tests/brdf_oracles_microfacet.rs`).
//!
//! Declared terms: the specular lobe is `factor(λ) × s D G / norm` where factor is a constant
//! spectrum with geometric weight F (λ-independent η), two spectrum terms for Schlick
//! (`F0(λ)·(1−w)` and `1·w`, w = (1−cosθ_d)⁵), or an [`SpectralFactor::OfScalar`](super::SpectralFactor::OfScalar) of
//! x = cosθ_d (dispersive dielectric, conductor). The diffuse term is `rd(λ) × d/π`.
//! Reciprocal (F at θ_d, D and G are symmetric). Claims energy conservation for
//! walter2007 with `s + d·max(rd) ≤ 1` (single-scattering microfacet albedo ≤ 1).

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::conductor::ConductorFresnel;
use super::fresnel::{self, DielectricFresnel, DielectricFresnelFromF0};
use super::microfacet::{Distribution, G1Form, Masking, Ndf, NdfKind, half_vector_f64};
use super::{
    Brdf, LANES, MAX_TERMS, MetalUse, ModelInfo, ParamSpec, Params, ScalarSpectral, Term, TermWeight,
    both_above,
};
use crate::error::InputError;
use crate::spectrum::{ComplexIor, Spectrum};

/// Which normalisation of the specular lobe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normalization {
    /// `F D_u G / (π (n·l)(n·v))`, D_u unnormalised (the paper).
    Ct1982,
    /// `F D G / (4 (n·l)(n·v))`, D normalised (Walter et al. 2007).
    Walter2007,
}

/// The Fresnel factor of the specular lobe.
#[derive(Clone, Debug)]
pub enum CtFresnel {
    /// Exact dielectric with a λ-independent η: a constant spectrum term of weight F.
    Dielectric(f64),
    /// Schlick with a (spectral) F0: two spectrum terms.
    Schlick(Spectrum),
    /// Any spectral function of cosθ_d (dispersive dielectric, the exact conductor Fresnel of `brdf::conductor`).
    Spectral(Arc<dyn ScalarSpectral>),
}

/// Everything a Cook–Torrance instance needs.
#[derive(Clone, Debug)]
pub struct CookTorranceConfig {
    /// The microfacet distribution D (one lobe or a mixture).
    pub distribution: Distribution,
    /// The masking-shadowing function G.
    pub masking: Masking,
    /// How Λ, and so G1, is evaluated.
    pub g1: G1Form,
    /// The normalisation: `ct1982` (F D G / (π (n·l)(n·v))) or `walter2007` (F D G / (4 (n·l)(n·v))).
    pub normalization: Normalization,
    /// The Fresnel factor F.
    pub fresnel: CtFresnel,
    /// s, the specular fraction.
    pub s: f64,
    /// d, the diffuse fraction.
    pub d: f64,
    /// rd(λ), diffuse albedo: R_d = rd/π.
    pub rd: Spectrum,
}

/// The Cook–Torrance BRDF (any variant).
#[derive(Clone, Debug)]
pub struct CookTorrance {
    cfg: CookTorranceConfig,
    terms: Vec<Term>,
    id: &'static str,
}

/// Saturation of the specular lobe [sr⁻¹], far above any physical value, so that the f32 lanes
/// stay finite where 1/(4 cosθ_i cosθ_o) of two f32 grazing directions (cosθ down to 10⁻⁴⁵)
/// would overflow them (counted by [`super::guard`]).
pub const MAX_LOBE: f64 = 1e30;

const FRESNEL: &[&str] = &["dielectric", "schlick", "conductor"];
const NORMALIZATION: &[&str] = &["ct1982", "walter2007"];
const DISTRIBUTION: &[&str] = &["beckmann", "ggx", "mixture"];
const MASKING: &[&str] = &["v-cavity", "smith-separable", "smith-correlated"];
const G1: &[&str] = &["exact", "mitsuba-rational"];

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "cook-torrance",
    name: "Cook-Torrance",
    citation: "R. L. Cook, K. E. Torrance, A reflectance model for computer graphics, ACM TOG 1(1), 7-24, 1982; \
               B. Walter et al., Microfacet models for refraction through rough surfaces, EGSR 2007",
    summary: "microfacet specular F D G / (pi or 4 (n.l)(n.v)) plus s/d Lambertian; paper form by default, \
              preset=mitsuba is Mitsuba 3's roughconductor",
    params: &[
        ParamSpec::choice(
            "preset",
            &["paper", "mitsuba"],
            "paper",
            "paper: ct1982 + v-cavity + α 0.2; mitsuba: walter2007 + smith-separable + mitsuba-rational + α 0.1 (explicit settings win)",
        ),
        ParamSpec::choice(
            "fresnel",
            FRESNEL,
            "dielectric",
            "F: exact dielectric (eta or f0), Schlick (f0), exact conductor (metal, or eta + k)",
        ),
        ParamSpec::choice(
            "normalization",
            NORMALIZATION,
            "ct1982",
            "ct1982: F D G/(π n·l n·v), unnormalised D; walter2007: F D G/(4 n·l n·v)",
        ),
        ParamSpec::choice(
            "distribution",
            DISTRIBUTION,
            "beckmann",
            "D: Beckmann, GGX/Trowbridge-Reitz, or the paper's mixture Σ w_j D(m_j)",
        ),
        ParamSpec::choice(
            "masking",
            MASKING,
            "v-cavity",
            "G: Torrance-Sparrow V-cavity, Smith separable, Smith height-correlated",
        ),
        ParamSpec::choice(
            "g1",
            G1,
            "exact",
            "Smith G1: exact (erfc / closed form) or Mitsuba's rational Beckmann fit",
        ),
        ParamSpec::float(
            "alpha",
            0.2,
            "1",
            (0.0, f64::INFINITY),
            "m / α, rms slope (Beckmann) or GGX roughness",
        )
        .positive(),
        ParamSpec::float("alpha_u", 0.2, "1", (0.0, f64::INFINITY), "α along the tangent (x); needs alpha_v")
            .positive()
            .optional(),
        ParamSpec::float(
            "alpha_v",
            0.2,
            "1",
            (0.0, f64::INFINITY),
            "α along the bitangent (y); needs alpha_u",
        )
        .positive()
        .optional(),
        ParamSpec::float("m1", 0.4, "1", (0.0, f64::INFINITY), "mixture: rms slope m_1").positive(),
        ParamSpec::float("w1", 0.4, "1", (0.0, 1.0), "mixture: weight w_1"),
        ParamSpec::float("m2", 0.2, "1", (0.0, f64::INFINITY), "mixture: rms slope m_2").positive(),
        ParamSpec::float("w2", 0.6, "1", (0.0, 1.0), "mixture: weight w_2"),
        ParamSpec::float("m3", 0.1, "1", (0.0, f64::INFINITY), "mixture: rms slope m_3").positive(),
        ParamSpec::float("w3", 0.0, "1", (0.0, 1.0), "mixture: weight w_3 (Σ w = 1)"),
        ParamSpec::spectrum(
            "eta",
            1.5,
            (0.0, f64::INFINITY),
            "η, relative index of refraction (dielectric Fresnel); n(λ) of a conductor with k",
        )
        .positive(),
        ParamSpec::spectrum(
            "k",
            0.0,
            (0.0, f64::INFINITY),
            "k(λ), extinction coefficient: conductor η = eta + ik",
        )
        .non_negative()
        .optional(),
        ParamSpec::metal(
            "metal",
            "Cu",
            // the exact conductor Fresnel only, and not when n, k are given as spectra
            MetalUse { when: Some(("fresnel", "conductor")), unless_given: Some("k") },
            "conductor n(λ) + ik(λ) by metal id (Cu, Cu:mitsuba, Ni, Au, ...) or file",
        ),
        ParamSpec::spectrum(
            "f0",
            0.04,
            (0.0, 0.9999),
            "F0, normal-incidence reflectance (schlick; dielectric: η from F0)",
        )
        .optional(),
        ParamSpec::float("s", 1.0, "1", (0.0, 1.0), "s, specular fraction"),
        ParamSpec::float("d", 0.0, "1", (0.0, 1.0), "d, diffuse fraction (R = s R_s + d R_d)"),
        ParamSpec::spectrum("rd", 0.5, (0.0, 1.0), "rd, diffuse albedo: R_d = rd/π"),
    ],
    build,
};

/// The microfacet lobe parameters shared with `roughplastic` and the tests.
pub fn distribution_from(p: &Params, mitsuba: bool) -> Result<Distribution, InputError> {
    let kind = match p.choice("distribution") {
        "beckmann" => NdfKind::Beckmann,
        "ggx" => NdfKind::Ggx,
        _ => {
            if p.is_given("alpha") || p.is_given("alpha_u") || p.is_given("alpha_v") {
                return Err(InputError::msg("`distribution = mixture` takes m1..m3 / w1..w3, not alpha")
                    .with_hint("remove alpha, alpha_u and alpha_v"));
            }
            let comps: Vec<(f64, Ndf)> = [("m1", "w1"), ("m2", "w2"), ("m3", "w3")]
                .iter()
                .filter(|(_, w)| p.float(w) > 0.0)
                .map(|(m, w)| (p.float(w), Ndf::isotropic(NdfKind::Beckmann, p.float(m))))
                .collect();
            let sum: f64 = comps.iter().map(|c| c.0).sum();
            if (sum - 1.0).abs() > 1e-6 {
                return Err(InputError::msg(format!("mixture weights w1 + w2 + w3 sum to {sum}, not 1"))
                    .with_hint("the mixture D = Σ w_j D(m_j) must be a distribution"));
            }
            return Ok(Distribution::Mixture(comps));
        }
    };
    let (gu, gv) = (p.is_given("alpha_u"), p.is_given("alpha_v"));
    if gu != gv {
        return Err(InputError::msg("give both `alpha_u` and `alpha_v`, or `alpha`"));
    }
    if gu && p.is_given("alpha") {
        return Err(InputError::msg("give either `alpha` or `alpha_u`/`alpha_v`, not both"));
    }
    let (au, av) = if gu {
        (p.float("alpha_u"), p.float("alpha_v"))
    } else if mitsuba && !p.is_given("alpha") {
        (0.1, 0.1)
    } else {
        (p.float("alpha"), p.float("alpha"))
    };
    Ok(Distribution::Single(Ndf::new(kind, au, av)))
}

/// Masking and G1 from parameters (with the preset's defaults).
pub fn masking_from(p: &Params, mitsuba: bool) -> (Masking, G1Form) {
    let pick = |name: &str, preset: &'static str| {
        if mitsuba && !p.is_given(name) { preset.to_string() } else { p.choice(name).to_string() }
    };
    let masking = match pick("masking", "smith-separable").as_str() {
        "v-cavity" => Masking::VCavity,
        "smith-separable" => Masking::SmithSeparable,
        _ => Masking::SmithCorrelated,
    };
    let g1 = if pick("g1", "mitsuba-rational") == "exact" { G1Form::Exact } else { G1Form::MitsubaRational };
    (masking, g1)
}

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let conductor_given = p.has("metal") || p.is_given("k");
    let choice = if !p.is_given("fresnel") && conductor_given { "conductor" } else { p.choice("fresnel") };
    if choice != "conductor" && conductor_given {
        return Err(InputError::msg(format!("`metal` and `k` apply to fresnel = conductor, not {choice}"))
            .with_hint("set fresnel = conductor, or remove metal/k"));
    }
    let fresnel = match choice {
        "dielectric" => {
            if p.is_given("f0") && p.is_given("eta") {
                return Err(InputError::msg("dielectric Fresnel takes `eta` or `f0` (η from F0), not both"));
            }
            match p.spectrum_opt("f0").filter(|_| p.is_given("f0")) {
                Some(f0) => CtFresnel::Spectral(Arc::new(DielectricFresnelFromF0 { f0 })),
                None => {
                    let eta = p.spectrum("eta");
                    match eta.as_constant() {
                        Some(e) => CtFresnel::Dielectric(e),
                        None => CtFresnel::Spectral(Arc::new(DielectricFresnel { eta })),
                    }
                }
            }
        }
        "schlick" => CtFresnel::Schlick(p.spectrum_opt("f0").unwrap_or(Spectrum::Constant(0.04))),
        _ => CtFresnel::Spectral(Arc::new(ConductorFresnel::new(conductor_ior(p)?))),
    };
    build_with_fresnel(p, fresnel)
}

/// The conductor's η(λ) = n(λ) + ik(λ): `metal`, or `eta` with `k`.
fn conductor_ior(p: &Params) -> Result<Arc<ComplexIor>, InputError> {
    if p.is_given("k") {
        if p.has("metal") {
            return Err(InputError::msg("give `metal` or `eta` + `k` for the conductor, not both"));
        }
        if !p.is_given("eta") {
            return Err(InputError::msg("`k` needs `eta`: the conductor's η = eta + ik")
                .with_hint("give eta = n(λ) too, or use metal = ID"));
        }
        return Ok(Arc::new(ComplexIor { id: "eta+ik".into(), n: p.spectrum("eta"), k: p.spectrum("k") }));
    }
    if p.is_given("eta") || p.is_given("f0") {
        return Err(InputError::msg(
            "a conductor takes `metal` or `eta` + `k`; `eta` alone or `f0` is a dielectric",
        )
        .with_hint("add k, or use fresnel = dielectric"));
    }
    p.metal("metal").ok_or_else(|| {
        InputError::msg("`fresnel = conductor` needs a metal: `metal = ID` (default Cu) or `eta` + `k`").with_hint(
            "metal parameters are resolved by prism::brdf::metal_params::instantiate with the scene's metal library",
        )
    })
}

/// Build from validated parameters with a given Fresnel factor (the hook for `conductor`).
pub fn build_with_fresnel(p: &Params, fresnel: CtFresnel) -> Result<Arc<dyn Brdf>, InputError> {
    let mitsuba = p.choice("preset") == "mitsuba";
    let distribution = distribution_from(p, mitsuba)?;
    let (masking, g1) = masking_from(p, mitsuba);
    let norm = if mitsuba && !p.is_given("normalization") { "walter2007" } else { p.choice("normalization") };
    let normalization = if norm == "ct1982" { Normalization::Ct1982 } else { Normalization::Walter2007 };
    let cfg = CookTorranceConfig {
        distribution,
        masking,
        g1,
        normalization,
        fresnel,
        s: p.float("s"),
        d: p.float("d"),
        rd: p.spectrum("rd"),
    };
    Ok(Arc::new(CookTorrance::new(cfg)))
}

impl CookTorrance {
    /// The model from a complete configuration.
    pub fn new(cfg: CookTorranceConfig) -> Self {
        Self::with_id("cook-torrance", cfg)
    }

    /// Same lobe under another registry id (used by models built on it).
    pub fn with_id(id: &'static str, cfg: CookTorranceConfig) -> Self {
        let mut terms = match &cfg.fresnel {
            CtFresnel::Dielectric(_) => vec![Term::spectrum("specular", Spectrum::Constant(1.0))],
            CtFresnel::Schlick(f0) => vec![
                Term::spectrum("specular-f0", f0.clone()),
                Term::spectrum("specular-grazing", Spectrum::Constant(1.0)),
            ],
            CtFresnel::Spectral(f) => vec![Term::of_scalar("specular", f.clone())],
        };
        if cfg.d > 0.0 {
            terms.push(Term::spectrum("diffuse", cfg.rd.clone()));
        }
        CookTorrance { cfg, terms, id }
    }

    /// The configuration the model was built from.
    pub fn config(&self) -> &CookTorranceConfig {
        &self.cfg
    }

    /// The terms' weights from the lobe `(s D G / norm, cosθ_d)` at a pair (`None`: below the
    /// horizon, every weight 0), the one place `term_weights` and its lanes fill them.
    fn weights_of_lobe(&self, lobe: Option<(f64, f64)>, out: &mut [TermWeight]) {
        out.fill(TermWeight::default());
        let Some((spec, cos_d)) = lobe else { return };
        let x = cos_d as f32;
        match &self.cfg.fresnel {
            CtFresnel::Dielectric(eta) => {
                out[0] = TermWeight { geometric: (spec * fresnel::dielectric(cos_d, *eta)) as f32, x };
            }
            CtFresnel::Schlick(_) => {
                let w = fresnel::schlick_weight(cos_d);
                out[0] = TermWeight { geometric: (spec * (1.0 - w)) as f32, x };
                out[1] = TermWeight { geometric: (spec * w) as f32, x };
            }
            CtFresnel::Spectral(_) => out[0] = TermWeight { geometric: spec as f32, x },
        }
        if self.cfg.d > 0.0 {
            let i = self.terms.len() - 1;
            out[i] = TermWeight { geometric: (self.cfg.d / PI) as f32, x: 0.0 };
        }
    }

    /// `s D G / norm` and cosθ_d at a direction pair (None below the horizon).
    pub fn lobe(&self, wi: Vec3, wo: Vec3) -> Option<(f64, f64)> {
        if !both_above(wi, wo) {
            return None;
        }
        let (l, v, h) = half_vector_f64(wi, wo)?;
        let c = &self.cfg;
        let g = c.distribution.g(c.masking, c.g1, l, v, h);
        let value = match c.normalization {
            Normalization::Ct1982 => c.distribution.d_unnormalized(h) * g / (PI * l.z * v.z),
            Normalization::Walter2007 => c.distribution.d(h) * g / (4.0 * l.z * v.z),
        };
        let value = c.s * value;
        Some((super::guard::at_most(super::guard::finite_or(value, 0.0), MAX_LOBE), v.dot(h).clamp(0.0, 1.0)))
    }
}

impl Brdf for CookTorrance {
    fn id(&self) -> &'static str {
        self.id
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        let Some((spec, cos_d)) = self.lobe(wi, wo) else {
            out.fill(0.0);
            return;
        };
        match &self.cfg.fresnel {
            CtFresnel::Dielectric(eta) => {
                out.fill((spec * fresnel::dielectric_cook_torrance(cos_d, *eta)) as f32)
            }
            CtFresnel::Schlick(f0) => {
                f0.eval_lanes(lambda, out);
                for o in out.iter_mut() {
                    *o = (spec * fresnel::schlick(*o as f64, cos_d)) as f32;
                }
            }
            CtFresnel::Spectral(f) => {
                f.eval_lanes(cos_d as f32, lambda, out);
                for o in out.iter_mut() {
                    *o = (spec * *o as f64) as f32;
                }
            }
        }
        if self.cfg.d > 0.0 {
            let k = self.cfg.d / PI;
            for (o, &l) in out.iter_mut().zip(lambda) {
                *o += (k * self.cfg.rd.eval(l as f64)) as f32;
            }
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        self.weights_of_lobe(self.lobe(wi, wo), out);
    }

    fn term_weights_lanes(&self, wi: &[Vec3], wo: &[Vec3], out: &mut [[TermWeight; LANES]]) {
        let lobes = self.lobe_lanes(wi, wo);
        let n = self.terms.len();
        let m = wi.len().min(wo.len()).min(LANES);
        // a lone spectral-factor lobe (a conductor): `weights_of_lobe`'s one entry, lane by lane
        if let (CtFresnel::Spectral(_), 1, Some(l)) = (&self.cfg.fresnel, n, lobes.lanes()) {
            for i in 0..m {
                out[0][i] = if l.ok[i] {
                    TermWeight { geometric: l.value[i] as f32, x: l.cos_d[i] as f32 }
                } else {
                    TermWeight::default()
                };
            }
            return;
        }
        for i in 0..m {
            let mut w = [TermWeight::default(); MAX_TERMS];
            self.weights_of_lobe(lobes.at(i), &mut w[..n]);
            for (o, w) in out.iter_mut().zip(&w[..n]) {
                o[i] = *w;
            }
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        let fresnel_bounded = match &self.cfg.fresnel {
            CtFresnel::Schlick(f0) => f0.max_visible() <= 1.0,
            _ => true,
        };
        self.cfg.normalization == Normalization::Walter2007
            && fresnel_bounded
            && self.cfg.s + self.cfg.d * self.cfg.rd.max_visible().max(0.0) <= 1.0 + 1e-12
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        (self.cfg.d > 0.0).then(|| self.cfg.rd.scaled(self.cfg.d))
    }

    /// The microfacet lobe `D(h) cosθ_h` of each component of D (weight s·w_j) and a cosine
    /// lobe for the diffuse part (weight d·mean r_d).
    fn sampler(&self) -> Option<super::sampling::BrdfSampler> {
        use super::sampling::{BrdfSampler, Lobe, spectrum_weight};
        let c = &self.cfg;
        let mut lobes = vec![(c.d * spectrum_weight(&c.rd), Lobe::Cosine)];
        match &c.distribution {
            Distribution::Single(n) => lobes.push((c.s, Lobe::Microfacet(*n))),
            Distribution::Mixture(m) => lobes.extend(m.iter().map(|(w, n)| (c.s * w, Lobe::Microfacet(*n)))),
        }
        BrdfSampler::new(&lobes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ParamValue, SpectralFactor, direction_deg};

    fn ct(args: &[(&str, ParamValue)]) -> Arc<dyn Brdf> {
        INFO.instantiate(args.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()).unwrap()
    }
    fn t(s: &str) -> ParamValue {
        ParamValue::Text(s.into())
    }

    #[test]
    fn ct1982_is_four_times_walter2007() {
        for dist in ["beckmann", "ggx", "mixture"] {
            for fr in ["dielectric", "schlick"] {
                let a = ct(&[("distribution", t(dist)), ("fresnel", t(fr)), ("normalization", t("ct1982"))]);
                let b =
                    ct(&[("distribution", t(dist)), ("fresnel", t(fr)), ("normalization", t("walter2007"))]);
                for (ti, pi, to, po) in
                    [(10.0, 0.0, 30.0, 180.0), (45.0, 20.0, 60.0, 250.0), (80.0, 0.0, 5.0, 90.0)]
                {
                    let (wi, wo) = (direction_deg(ti, pi), direction_deg(to, po));
                    let (x, y) = (a.eval_one(wi, wo, 550.0), b.eval_one(wi, wo, 550.0));
                    assert!(y > 0.0 && (x / y - 4.0).abs() < 1e-5, "{dist} {fr}: {x} {y}");
                }
            }
        }
    }

    #[test]
    fn paper_default_value_by_hand() {
        // Beckmann m = 0.2, V-cavity, η = 1.5, θ_i = θ_o = 30° in the plane: h = n, α = 0
        let b = INFO.with_defaults().unwrap();
        let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(30.0, 180.0));
        let c = 30f64.to_radians().cos();
        let d = 1.0 / (0.04 * 1.0); // exp(0)/(m² cos⁴0)
        let g = (2.0 * c / c).min(1.0);
        let want = fresnel::dielectric(c, 1.5) * d * g / (PI * c * c);
        let got = b.eval_one(wi, wo, 550.0) as f64;
        assert!((got - want).abs() / want < 1e-6, "{got} {want}");
    }

    #[test]
    fn bad_parameter_combinations_are_errors() {
        let e = INFO.instantiate(vec![("alpha_u".into(), ParamValue::Float(0.2))]).unwrap_err();
        assert!(e.to_string().contains("alpha_v"), "{e}");
        let e = INFO
            .instantiate(vec![("distribution".into(), t("mixture")), ("w3".into(), ParamValue::Float(0.5))])
            .unwrap_err();
        assert!(e.to_string().contains("sum to"), "{e}");
        // without the metal library the default metal is not resolved
        let e = INFO.instantiate(vec![("fresnel".into(), t("conductor"))]).unwrap_err();
        assert!(e.to_string().contains("needs a metal"), "{e}");
    }

    #[test]
    fn claims_follow_the_normalisation() {
        assert!(!INFO.with_defaults().unwrap().claims_energy_conservation());
        assert!(ct(&[("preset", t("mitsuba"))]).claims_energy_conservation());
        let over =
            ct(&[("preset", t("mitsuba")), ("d", ParamValue::Float(0.5)), ("rd", ParamValue::Float(1.0))]);
        assert!(!over.claims_energy_conservation());
    }

    #[test]
    fn dispersive_eta_is_an_of_scalar_term() {
        let eta = Spectrum::tabulated(
            crate::spectrum::Tabulated::new(
                vec![400.0, 700.0],
                vec![1.6, 1.4],
                crate::spectrum::OutOfRange::Clamp,
            )
            .unwrap(),
        );
        let b = ct(&[("eta", ParamValue::Spectrum(eta))]);
        assert!(matches!(b.terms()[0].factor, SpectralFactor::OfScalar(_)));
        let (wi, wo) = (direction_deg(40.0, 0.0), direction_deg(40.0, 180.0));
        assert!(b.eval_one(wi, wo, 400.0) > b.eval_one(wi, wo, 700.0));
    }
}
