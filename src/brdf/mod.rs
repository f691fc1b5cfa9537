//! BRDFs: one file per model, one interface, and the declared spectral terms the render plan
//! uses to leave out per-wavelength work.
//!
//! # Conventions (conventions §3)
//! * Directions are unit vectors in the **local shading frame**: `z` is the normal, `x` the
//!   tangent (φ = 0), `y = z × x`. ω_i points toward the light, ω_o toward the viewer; both
//!   point away from the surface.
//! * `f_r(ω_i, ω_o, λ)` is in sr⁻¹ and contains **no cosine**. The rendering equation for a
//!   point light is `L_o = f_r · E`, `E = I cosθ_i f_att(d)`.
//! * Surfaces are one-sided: every model returns 0 when `cosθ_i ≤ 0` or `cosθ_o ≤ 0`.
//!
//! # Declared terms
//! Each model lists its [`Term`]s. A term is one of
//! * a spectrum of λ alone times a λ-independent geometric factor ([`SpectralFactor::Spectrum`]),
//! * a spectral function of one scalar per direction pair, such as conductor Fresnel of cosθ_d,
//!   times a geometric factor ([`SpectralFactor::OfScalar`]),
//! * or *λ inside the lobe* ([`SpectralFactor::LambdaInside`]): no factorisation.
//!
//! The identity `eval = Σ_t factor_t(x_t, λ) · geometric_t (+ λ-inside terms)` is a contract:
//! `tests/brdf_models.rs` rebuilds `eval` from the declaration for random inputs, so a
//! model cannot claim to be separable and be wrong. `eval_lanes` is written from the paper's
//! formula, independently of `term_weights`.
//!
//! # Delta lobes
//! A model with an ideal specular (mirror) component, such as HTSG's ρ_sp, declares it with
//! [`Brdf::specular_delta`]: a [`ScalarSpectral`] of x = cosθ_i giving the lobe's reflectance
//! ρ_s(θ_i, λ). It is not a term (a delta has no finite f_r) and `eval` never includes it.

pub mod albedo;
pub mod ashikhmin_shirley;
pub mod blinn;
pub mod blinn_phong;
pub mod conductor;
pub mod cook_torrance;
pub mod fresnel;
pub mod guard;
pub mod hapke;
pub mod htsg;
pub mod lafortune;
pub mod lambert;
#[cfg(target_arch = "x86_64")]
mod lobe_avx2;
pub mod lobe_lanes;
pub mod lommel_seeliger;
pub mod metal_params;
pub mod microfacet;
pub mod minnaert;
pub mod oren_nayar;
pub mod phong;
pub mod plastic;
pub mod poulin_fournier;
pub mod recipe;
pub mod registry;
pub mod roughplastic;
pub mod sampling;
pub mod schlick;
pub mod smooth_conductor;
pub mod strauss;
pub mod torrance_sparrow;
pub mod ward;

use std::fmt::Debug;
use std::sync::Arc;

use glam::Vec3;

use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};

pub use recipe::{Recipe, SpectrumRole};
pub use registry::{
    MetalUse, ModelInfo, ParamDefault, ParamKind, ParamSpec, ParamValue, Params, lookup, models,
};

/// A spectral function of one scalar `x` (for example conductor Fresnel `F(cosθ_d, λ)`).
pub trait ScalarSpectral: Send + Sync + Debug {
    /// Short description for `prism plan`, e.g. `conductor-fresnel(Cu)`.
    fn describe(&self) -> String;
    /// f64 reference value (the plan's tables are built from it).
    fn eval(&self, x: f64, lambda_nm: f64) -> f64;
    /// Production value at `x` for each wavelength.
    fn eval_lanes(&self, x: f32, lambda: &[f32], out: &mut [f32]) {
        for (o, &l) in out.iter_mut().zip(lambda) {
            *o = self.eval(x as f64, l as f64) as f32;
        }
    }
    /// [`eval`](Self::eval) at `x` for every 1 nm wavelength 360, 361, …, 830 nm (`out` holds
    /// `N_1NM` values): the same numbers, so a table built from it is the same table; a factor
    /// whose λ-dependence is a lookup (measured n, k) overrides it to look up once per λ, not
    /// once per (x, λ).
    fn eval_1nm(&self, x: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.eval(x, crate::spectrum::LAMBDA_MIN + i as f64);
        }
    }
    /// Domain of `x` (default [0, 1], i.e. a cosine).
    fn domain(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    /// The end of the domain where the function varies fastest and a table must be refined
    /// (default: x → 0, grazing incidence).
    fn refine_toward(&self) -> f64 {
        self.domain().0
    }
}

/// How a term depends on wavelength.
#[derive(Clone, Debug)]
pub enum SpectralFactor {
    /// A spectrum of λ alone (albedo, specular colour, a constant 1 for white).
    Spectrum(Spectrum),
    /// A spectral function of the term's scalar `x` (see [`TermWeight::x`]).
    OfScalar(Arc<dyn ScalarSpectral>),
    /// λ changes the lobe's shape: evaluate per wavelength with [`Brdf::eval_term_lanes`].
    LambdaInside,
}

/// One additive term of a BRDF.
#[derive(Clone, Debug)]
pub struct Term {
    /// Name as in the paper or the model's doc comment (`diffuse`, `specular`, `coating`, …).
    pub name: &'static str,
    /// How the term depends on wavelength.
    pub factor: SpectralFactor,
}

impl Term {
    /// A term whose spectral factor is the spectrum `s`.
    pub fn spectrum(name: &'static str, s: Spectrum) -> Self {
        Term { name, factor: SpectralFactor::Spectrum(s) }
    }

    /// A term whose spectral factor is the scalar function `f(x, λ)`.
    pub fn of_scalar(name: &'static str, f: Arc<dyn ScalarSpectral>) -> Self {
        Term { name, factor: SpectralFactor::OfScalar(f) }
    }

    /// A term whose wavelength dependence cannot be factored out (evaluated per λ).
    pub fn lambda_inside(name: &'static str) -> Self {
        Term { name, factor: SpectralFactor::LambdaInside }
    }

    /// Is the wavelength inside the term, so it must be evaluated per wavelength?
    pub fn is_lambda_inside(&self) -> bool {
        matches!(self.factor, SpectralFactor::LambdaInside)
    }
}

/// A term's λ-independent part at one direction pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TermWeight {
    /// The geometric factor [sr⁻¹] multiplying the term's spectral factor.
    pub geometric: f32,
    /// The scalar argument of an [`SpectralFactor::OfScalar`] factor (unused otherwise).
    pub x: f32,
}

/// The most terms any model declares (lets callers use a stack array).
pub const MAX_TERMS: usize = 8;

/// Direction pairs per call of [`Brdf::term_weights_lanes`] (a packet of camera samples).
pub const LANES: usize = 8;

/// The interface every model implements.
pub trait Brdf: Send + Sync + Debug {
    /// Registry id (kebab-case), e.g. `blinn-phong-normalized`.
    fn id(&self) -> &'static str;

    /// `out[j] = f_r(ω_i, ω_o, lambda[j])` [sr⁻¹], no cosine; 0 below either horizon.
    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]);

    /// The model's additive terms (fixed per instance).
    fn terms(&self) -> &[Term];

    /// Geometric weight and scalar argument of every term at (ω_i, ω_o);
    /// `out.len() == self.terms().len()`. λ-inside terms leave their entry at zero.
    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]);

    /// [`term_weights`](Self::term_weights) of up to [`LANES`] direction pairs at once:
    /// `out[t][i]` is term `t`'s weight at `(wi[i], wo[i])`, with the bits `term_weights` gives
    /// it (every model's `::lanes` test, `tests/brdf/harness.rs`); lanes past `wi.len()` are
    /// left as they are. The default calls `term_weights` pair by pair; a model overrides it
    /// where its lobe runs as array operations over the lanes (the exact estimator shades a
    /// packet's lights through it).
    fn term_weights_lanes(&self, wi: &[Vec3], wo: &[Vec3], out: &mut [[TermWeight; LANES]]) {
        let n = self.terms().len();
        for (i, (&a, &b)) in wi.iter().zip(wo).enumerate().take(LANES) {
            let mut w = [TermWeight::default(); MAX_TERMS];
            self.term_weights(a, b, &mut w[..n]);
            for (o, w) in out.iter_mut().zip(&w[..n]) {
                o[i] = *w;
            }
        }
    }

    /// Per-wavelength value of a λ-inside term. Only models that declare one override it.
    fn eval_term_lanes(&self, term: usize, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        let _ = (wi, wo, lambda);
        out.fill(0.0);
        debug_assert!(
            !self.terms()[term].is_lambda_inside(),
            "{} declares λ-inside term {} but does not evaluate it",
            self.id(),
            self.terms()[term].name
        );
    }

    /// Whether the model, with these parameters, claims directional albedo ≤ 1.
    fn claims_energy_conservation(&self) -> bool;

    /// Whether `f_r(ω_i, ω_o) = f_r(ω_o, ω_i)`.
    fn is_reciprocal(&self) -> bool;

    /// The diffuse albedo, the default ambient coefficient k_a (conventions §2); `None` for
    /// models without a diffuse part (bare metals: k_a = 0).
    fn diffuse_albedo(&self) -> Option<Spectrum> {
        None
    }

    /// A delta lobe about the mirror direction, if the model has one: its reflectance
    /// `ρ_s(x = cosθ_i, λ)`, so that the radiance reflected toward ω_o is
    /// `L_o(ω_o) = ρ_s(cosθ_o, λ) · L_i(reflect(ω_o))` (θ_i = θ_o on the mirror direction). The
    /// lobe has no finite value and is never part of `eval_lanes` or the terms: under a point
    /// light (a delta in direction too) it is not rendered unless the light has a radius.
    /// Default: none.
    fn specular_delta(&self) -> Option<Arc<dyn ScalarSpectral>> {
        None
    }

    /// How to importance-sample directions ω_i for this model (a λ-independent mixture of
    /// lobes with an exact pdf, [`sampling`]); `None`: the model is not sampled and lights with
    /// extent use light sampling alone (the plan says so). Default: none.
    fn sampler(&self) -> Option<sampling::BrdfSampler> {
        None
    }
}

impl dyn Brdf + '_ {
    /// f_r at the wavelengths a ray carries.
    pub fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        let mut out = [0.0; N];
        self.eval_lanes(wi, wo, &wl.lambda, &mut out);
        SampledSpectrum(out)
    }

    /// f_r at one wavelength.
    pub fn eval_one(&self, wi: Vec3, wo: Vec3, lambda_nm: f32) -> f32 {
        let mut out = [0.0];
        self.eval_lanes(wi, wo, &[lambda_nm], &mut out);
        out[0]
    }

    /// The one walk over the declared terms at (ω_i, ω_o): `visit(t, term, weight)` for each
    /// term in order, with its geometric weight and scalar argument (λ-inside terms get a zero
    /// weight). `eval_from_terms`, the exact (`auto`) estimator and the
    /// rgb estimator are each this walk with their own per-term data.
    #[inline]
    pub fn walk_terms(&self, wi: Vec3, wo: Vec3, mut visit: impl FnMut(usize, &Term, TermWeight)) {
        let terms = self.terms();
        let mut w = [TermWeight::default(); MAX_TERMS];
        let w = &mut w[..terms.len()];
        self.term_weights(wi, wo, w);
        for (t, term) in terms.iter().enumerate() {
            visit(t, term, w[t]);
        }
    }

    /// f_r rebuilt from the declared terms (the contract `eval` must meet).
    pub fn eval_from_terms(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        out.fill(0.0);
        let mut tmp = vec![0.0f32; lambda.len()];
        self.walk_terms(wi, wo, |t, term, tw| match &term.factor {
            SpectralFactor::Spectrum(s) => {
                s.eval_lanes(lambda, &mut tmp);
                for (o, v) in out.iter_mut().zip(&tmp) {
                    *o += v * tw.geometric;
                }
            }
            SpectralFactor::OfScalar(f) => {
                f.eval_lanes(tw.x, lambda, &mut tmp);
                for (o, v) in out.iter_mut().zip(&tmp) {
                    *o += v * tw.geometric;
                }
            }
            SpectralFactor::LambdaInside => {
                self.eval_term_lanes(t, wi, wo, lambda, &mut tmp);
                for (o, v) in out.iter_mut().zip(&tmp) {
                    *o += v;
                }
            }
        });
    }

    /// True when no term needs per-wavelength evaluation of the lobe.
    pub fn is_factorable(&self) -> bool {
        !self.terms().iter().any(Term::is_lambda_inside)
    }
}

// ---- local-frame helpers shared by the models ----

/// cosθ of a local-frame direction.
#[inline]
pub fn cos_theta(w: Vec3) -> f32 {
    w.z
}

/// Mirror direction of `w` about the normal: (−x, −y, z).
#[inline]
pub fn reflect(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// Unit half vector of two directions (None when they are opposite).
#[inline]
pub fn half_vector(wi: Vec3, wo: Vec3) -> Option<Vec3> {
    let h = wi + wo;
    let l2 = h.length_squared();
    (l2 > 1e-20).then(|| h / l2.sqrt())
}

/// Direction from spherical angles in degrees (θ from the normal, φ from the tangent x).
pub fn direction_deg(theta_deg: f64, phi_deg: f64) -> Vec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    Vec3::new((t.sin() * p.cos()) as f32, (t.sin() * p.sin()) as f32, t.cos() as f32)
}

/// True when both directions are above the surface (the one-sided rule).
#[inline]
pub fn both_above(wi: Vec3, wo: Vec3) -> bool {
    wi.z > 0.0 && wo.z > 0.0
}
