//! He, Torrance, Sillion & Greenberg 1991: the physically based reflectance model with
//! λ-dependent lobes.
//!
//! X. D. He, K. E. Torrance, F. X. Sillion, D. P. Greenberg, "A comprehensive physical model
//! for light reflection", SIGGRAPH '91, Computer Graphics 25(4), 175–186, 1991; with the
//! erratum's e^{−c²} in the shadowing function (Pacanowski & Holzschuch, "Demystifying the He,
//! Torrance, Sillion and Greenberg BRDF", errata). Equation numbers are the paper's.
//!
//! `ρ_bd = ρ_sp + ρ_dd + ρ_ud` (Eq. 69), with k̂_i = −ω_i, k̂_r = ω_o, λ, σ0, τ in µm:
//! * **specular** (a delta lobe about the mirror direction, Eqs. 70, 73–74):
//!   `ρ_s(θ_i, λ) = |F(θ_i)|² e^{−g(θ_i, θ_i)} S(θ_i)²`, exposed through
//!   [`Brdf::specular_delta`] as a spectral function of x = cosθ_i ([`Specular`]);
//! * **directional diffuse** (Eq. 71): `ρ_dd = |F(θ')|² G S D / (π cosθ_i cosθ_r)` with F at
//!   `cosθ' = |ω_i + ω_o|/2`, G from Eq. 76 (see [`surface::geometric`]: (v·v/v_z)²),
//!   `S = S(θ_i) S(θ_r)` (Eqs. 24–25), and
//!   `D = (π²τ²/4λ²) Σ_{m≥1} g^m e^{−g}/(m!·m) · exp(−τ² v_xy²/(4m))` (Eq. 78) where
//!   v = k_r − k_i are *wave vectors*, |k| = 2π/λ (so `τ² v_xy²/4 = (πτ/λ)² |ω_i + ω_o|²_xy`,
//!   as in Westin's reference code), `g = [(2πσ/λ)(cosθ_i + cosθ_r)]²` (Eq. 79) with the
//!   effective roughness σ(σ0, τ, θ_i, θ_r) of Eqs. 80–83 ([`surface::effective_sigma`]);
//! * **uniform diffuse**: `ρ_ud = a(λ)/π` (`diffuse_albedo`).
//!
//! F is the exact unpolarised Fresnel reflectance: of a conductor (`metal = ID`, or `eta` +
//! `k`; [`super::conductor`]) or of a dielectric (`fresnel = dielectric`, `eta`).
//!
//! Numerics: everything in f64 from the f32 directions renormalised. The series is summed in
//! log space outward from its largest term ([`series`]): no term count to choose, no asymptotic
//! switch, no underflow off the specular direction; ρ_dd is assembled as
//! `exp(ln D + ln(F G S/(π cosθ_i cosθ_r)))`, so it is 0 only where the true value is below
//! ~1e-300. Lanes are written as f32 (whose range holds every value above 1e-38).
//!
//! Declared terms: `directional-diffuse` is λ inside the lobe (g and the Gaussian width
//! depend on σ/λ and τ/λ), `uniform-diffuse` is `a(λ) × 1/π`. The specular delta is not a
//! term (it has no finite value); [`Brdf::specular_delta`] declares it. Reciprocal (every
//! factor is symmetric in ω_i, ω_o). No energy claim: the Kirchhoff-approximation model is not
//! normalised.

pub mod series;
pub mod surface;

use std::f64::consts::PI;
use std::sync::Arc;

use glam::{DVec3, Vec3};

use super::conductor::ConductorFresnel;
use super::fresnel::DielectricFresnel;
use super::{Brdf, MetalUse, ModelInfo, ParamSpec, Params, ScalarSpectral, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::{ComplexIor, Spectrum};

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "htsg",
    name: "He-Torrance-Sillion-Greenberg",
    citation: "X. D. He, K. E. Torrance, F. X. Sillion, D. P. Greenberg, A comprehensive physical model for \
               light reflection, SIGGRAPH 1991, Computer Graphics 25(4), 175-186 (with the errata's exp(-c^2) in S)",
    summary: "physical optics (Kirchhoff): specular delta |F|^2 e^-g S, directional diffuse |F|^2 G S D/(pi cos cos) \
              with the wavelength-dependent series D, uniform diffuse a/pi",
    params: &[
        ParamSpec::float(
            "sigma0_um",
            0.18,
            "µm",
            (0.0, 100.0),
            "σ0, rms surface height (≤ 100 µm: beyond, the series needs g > 10⁷ terms; geometric optics holds there)",
        ),
        ParamSpec::float(
            "tau_um",
            3.0,
            "µm",
            (0.0, f64::INFINITY),
            "τ, autocorrelation length of the surface",
        )
        .positive(),
        ParamSpec::spectrum("diffuse_albedo", 0.0, (0.0, 1.0), "a(λ), uniform diffuse albedo: ρ_ud = a/π"),
        ParamSpec::choice(
            "fresnel",
            &["conductor", "dielectric"],
            "conductor",
            "F: exact conductor Fresnel (metal, or eta + k) or exact dielectric Fresnel (eta)",
        ),
        ParamSpec::metal(
            "metal",
            "Al",
            // the exact conductor Fresnel only, and not when n, k are given as spectra
            MetalUse { when: Some(("fresnel", "conductor")), unless_given: Some("k") },
            "conductor n(λ) + ik(λ) by metal id (Al, Cu, Ni, Au, ...) or file",
        ),
        ParamSpec::spectrum(
            "eta",
            1.5,
            (0.0, f64::INFINITY),
            "n(λ): the dielectric's η, or a conductor's n with k",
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
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Htsg::from_params(p)?))
}

/// How the series of Eq. 78 is summed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesMode {
    /// Production: outward from the largest term to 1e-17 ([`series::ln_sum`]).
    Adaptive,
    /// The first n terms (the published implementations' truncation; tests and benches only).
    Fixed(usize),
}

/// The specular delta lobe's reflectance `ρ_s(x = cosθ_i, λ) = |F(θ_i)|² e^{−g(θ_i,θ_i)} S(θ_i)²`.
#[derive(Clone, Debug)]
pub struct Specular {
    sigma0: f64,
    tau: f64,
    fresnel: Arc<dyn ScalarSpectral>,
}

impl Specular {
    /// e^{−g} S² at cosθ_i (λ in nm): the non-Fresnel part.
    pub fn attenuation(&self, cos_i: f64, lambda_nm: f64) -> f64 {
        let c = cos_i.clamp(0.0, 1.0);
        if c <= 0.0 {
            return 0.0;
        }
        let s = ((1.0 - c) * (1.0 + c)).sqrt();
        let (wi, wo) = (DVec3::new(-s, 0.0, c), DVec3::new(s, 0.0, c));
        let sigma = surface::effective_sigma(wi, wo, self.sigma0, self.tau);
        let sh = surface::shadow_one(s, c, self.sigma0, self.tau);
        let l = lambda_nm * 1e-3;
        let g = (2.0 * PI * sigma / l * 2.0 * c).powi(2);
        (-g).exp() * sh * sh
    }
}

impl ScalarSpectral for Specular {
    fn describe(&self) -> String {
        format!("htsg-specular(σ0={}µm, τ={}µm, {})", self.sigma0, self.tau, self.fresnel.describe())
    }

    fn eval(&self, x: f64, lambda_nm: f64) -> f64 {
        self.fresnel.eval(x.clamp(0.0, 1.0), lambda_nm) * self.attenuation(x, lambda_nm)
    }
}

/// The HTSG BRDF.
#[derive(Clone, Debug)]
pub struct Htsg {
    sigma0: f64,
    tau: f64,
    albedo: Spectrum,
    fresnel: Arc<dyn ScalarSpectral>,
    specular: Arc<Specular>,
    series: SeriesMode,
    terms: Vec<Term>,
}

/// The λ-independent part of ρ_dd at one direction pair.
#[derive(Clone, Copy, Debug)]
pub struct PairGeometry {
    /// cosθ_i + cosθ_r.
    pub cos_sum: f64,
    /// |(ω_i + ω_o)_xy|².
    pub vxy2: f64,
    /// cosθ' = |ω_i + ω_o|/2, the Fresnel angle.
    pub cos_half: f64,
    /// G S / (π cosθ_i cosθ_r).
    pub weight: f64,
    /// Effective roughness σ \[µm\].
    pub sigma: f64,
}

fn unit(w: Vec3) -> DVec3 {
    let d = w.as_dvec3();
    d / d.length()
}

impl Htsg {
    /// Build from validated parameters (metals already resolved).
    pub fn from_params(p: &Params) -> Result<Htsg, InputError> {
        let fresnel: Arc<dyn ScalarSpectral> = if p.choice("fresnel") == "dielectric" {
            if p.is_given("k") || p.has("metal") {
                return Err(InputError::msg("`fresnel = dielectric` takes `eta` only, not `metal` or `k`"));
            }
            Arc::new(DielectricFresnel { eta: p.spectrum("eta") })
        } else {
            Arc::new(ConductorFresnel::new(conductor_ior(p)?))
        };
        Ok(Htsg::new(p.float("sigma0_um"), p.float("tau_um"), p.spectrum("diffuse_albedo"), fresnel))
    }

    /// σ0 and τ in µm, a(λ), and the Fresnel reflectance F(cosθ, λ).
    pub fn new(sigma0_um: f64, tau_um: f64, albedo: Spectrum, fresnel: Arc<dyn ScalarSpectral>) -> Htsg {
        let specular = Arc::new(Specular { sigma0: sigma0_um, tau: tau_um, fresnel: fresnel.clone() });
        let terms = vec![
            Term::lambda_inside("directional-diffuse"),
            Term::spectrum("uniform-diffuse", albedo.clone()),
        ];
        Htsg {
            sigma0: sigma0_um,
            tau: tau_um,
            albedo,
            fresnel,
            specular,
            series: SeriesMode::Adaptive,
            terms,
        }
    }

    /// The same model with another series summation (tests and benches only).
    pub fn with_series(mut self, mode: SeriesMode) -> Htsg {
        self.series = mode;
        self
    }

    /// The λ-independent factors at (ω_i, ω_o); None below either horizon.
    pub fn pair(&self, wi: Vec3, wo: Vec3) -> Option<PairGeometry> {
        if !both_above(wi, wo) {
            return None;
        }
        let (wi, wo) = (unit(wi), unit(wo));
        let (si, ci) = surface::sin_cos(wi);
        let (so, co) = surface::sin_cos(wo);
        let s = surface::shadow_one(si, ci, self.sigma0, self.tau)
            * surface::shadow_one(so, co, self.sigma0, self.tau);
        let v = wi + wo;
        let weight = surface::geometric(wi, wo) * s / (PI * ci * co);
        Some(PairGeometry {
            cos_sum: ci + co,
            vxy2: v.x * v.x + v.y * v.y,
            cos_half: (0.5 * v.length()).min(1.0),
            weight,
            sigma: surface::effective_sigma(wi, wo, self.sigma0, self.tau),
        })
    }

    /// ln D (D of Eq. 78 in its dimensionless form, λ in nm) and the series terms it took.
    pub fn ln_d(&self, pg: &PairGeometry, lambda_nm: f64) -> (f64, usize) {
        let l = lambda_nm * 1e-3;
        let g = (2.0 * PI * pg.sigma / l * pg.cos_sum).powi(2);
        let a = (PI * self.tau / l).powi(2) * pg.vxy2;
        let s = match self.series {
            SeriesMode::Adaptive => series::ln_sum(g, a),
            SeriesMode::Fixed(n) => series::ln_sum_fixed(g, a, n),
        };
        ((PI * self.tau / (2.0 * l)).powi(2).ln() + s.ln_sum, s.terms)
    }

    /// ρ_dd [sr⁻¹] in f64 and the series terms it took (0 below either horizon).
    pub fn rho_dd(&self, wi: Vec3, wo: Vec3, lambda_nm: f64) -> (f64, usize) {
        match self.pair(wi, wo) {
            Some(pg) => self.rho_dd_at(&pg, lambda_nm),
            None => (0.0, 0),
        }
    }

    fn rho_dd_at(&self, pg: &PairGeometry, lambda_nm: f64) -> (f64, usize) {
        let (ln_d, terms) = self.ln_d(pg, lambda_nm);
        let pre = self.fresnel.eval(pg.cos_half, lambda_nm) * pg.weight;
        if !(pre > 0.0) || ln_d == f64::NEG_INFINITY {
            return (0.0, terms);
        }
        let v = (ln_d + pre.ln()).exp();
        (crate::brdf::guard::finite_or(v, 0.0), terms)
    }

    /// The specular lobe's reflectance as a spectral function of cosθ_i.
    pub fn specular(&self) -> &Arc<Specular> {
        &self.specular
    }

    fn dd_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        match self.pair(wi, wo) {
            Some(pg) => {
                for (o, &l) in out.iter_mut().zip(lambda) {
                    *o = self.rho_dd_at(&pg, l as f64).0 as f32;
                }
            }
            None => out.fill(0.0),
        }
    }
}

/// The conductor's η(λ) = n(λ) + ik(λ): `metal`, or `eta` with `k`.
fn conductor_ior(p: &Params) -> Result<Arc<ComplexIor>, InputError> {
    if p.is_given("k") {
        if p.has("metal") {
            return Err(InputError::msg("give `metal` or `eta` + `k` for the conductor, not both"));
        }
        if !p.is_given("eta") {
            return Err(InputError::msg("`k` needs `eta`: the conductor's η = eta + ik"));
        }
        return Ok(Arc::new(ComplexIor { id: "eta+ik".into(), n: p.spectrum("eta"), k: p.spectrum("k") }));
    }
    if p.is_given("eta") {
        return Err(InputError::msg("`eta` alone is a dielectric")
            .with_hint("set fresnel = dielectric, or add k for a conductor"));
    }
    p.metal("metal").ok_or_else(|| {
        InputError::msg("htsg needs a metal: `metal = ID` (default Al), `eta` + `k`, or fresnel = dielectric")
            .with_hint("metal parameters are resolved by prism::brdf::metal_params::instantiate")
    })
}

impl Brdf for Htsg {
    fn id(&self) -> &'static str {
        "htsg"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        self.dd_lanes(wi, wo, lambda, out);
        if both_above(wi, wo) {
            for (o, &l) in out.iter_mut().zip(lambda) {
                *o = (*o as f64 + self.albedo.eval(l as f64) / PI) as f32;
            }
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        out.fill(TermWeight::default());
        if both_above(wi, wo) {
            out[1] = TermWeight { geometric: std::f32::consts::FRAC_1_PI, x: 0.0 };
        }
    }

    fn eval_term_lanes(&self, term: usize, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if term == 0 {
            self.dd_lanes(wi, wo, lambda, out);
        } else {
            out.fill(0.0);
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        false
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        (self.albedo.max_visible() > 0.0).then(|| self.albedo.clone())
    }

    fn specular_delta(&self) -> Option<Arc<dyn ScalarSpectral>> {
        Some(self.specular.clone())
    }
}

#[cfg(test)]
mod tests;
