//! Phong's specular highlight, in the lecture's form and energy-normalised.
//!
//! B. T. Phong, "Illumination for computer generated pictures", Communications of the ACM
//! 18(6), 311–317, 1975. Phong's illumination model is
//! `I = k_a L_a + k_d (n·l) L_d + k_s (r·v)^α L_s` (Phong writes the exponent n and takes the
//! specular reflectance W(i) constant), with `r = 2(n·l)n − l` the mirror direction of the
//! light direction `l = ω_i` and `v = ω_o` the direction to the viewer. As a BRDF
//! (conventions §3, `L_o = f_r E`, `E = I (n·l)`):
//!
//! * `phong` (the lecture's form): `f_r = d + k_s (r·v)^α / (n·l)`. The `1/(n·l)` makes
//!   `f_r E = k_s (r·v)^α I` exactly as on the slide; it also makes the model
//!   **non-reciprocal** and its directional albedo unbounded at grazing incidence, so it makes no
//!   energy claim.
//! * `phong-normalized`: `f_r = d + k_s (α+2)/(2π) (r·v)^α` (the "modified Phong" of
//!   R. R. Lewis, "Making shaders more physically plausible", CGF 13(2), 1994, and
//!   E. Lafortune, Y. Willems, "Using the modified Phong reflectance model for physically based
//!   rendering", KU Leuven CW 197, 1994): reciprocal; its specular albedo is exactly k_s at normal
//!   incidence and smaller elsewhere (the lobe leans past the horizon), so it claims energy
//!   conservation when `max_λ (ρ_d(λ) + k_s(λ)) ≤ 1`.
//!
//! The diffuse part `d` is Lambert's, in either of its two forms (conventions §3): `albedo` ρ_d
//! gives `d = ρ_d/π` (the default, ρ_d = 0.5), the lecture's raw `kd` gives `d = k_d`. Give
//! `albedo = 0` for the specular lobe alone. Ambient (k_a) is the renderer's: it defaults to the
//! diffuse albedo (conventions §2).
//!
//! Parameters: `ks` k_s(λ) specular coefficient (a spectrum: the highlight's colour), `alpha` α
//! (Phong's n) specular exponent ∈ [0, 10⁶], `albedo` ρ_d(λ) or `kd` k_d(λ).
//!
//! Declared terms: `diffuse` = ρ_d(λ) × 1/π (or k_d(λ) × 1), omitted when ρ_d ≡ 0; `specular` =
//! k_s(λ) × N (r·v)^α [/(n·l)]. Both separable: no λ inside the lobe.
//!
//! Numerics: `(r·v)^α` is `exp(α ln(1 − s))` with `s = 1 − r·v = |r − v|²/2` computed from the
//! difference vector, so the peak of a lobe with α = 10⁵ keeps f32 relative accuracy (the naive
//! `1 − r·v` has an absolute error of 6·10⁻⁸, a 0.6 % error in the value at α = 10⁵). The
//! lecture form floors `n·l` at 10⁻³⁰ so `f_r` stays finite for any direction above the horizon.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above, reflect};
use crate::error::InputError;
use crate::spectrum::{LAMBDA_MIN, N_1NM, Spectrum};

/// Floor of `n·l` in the lecture forms' `1/(n·l)`.
pub const MIN_COS_LECTURE: f32 = 1e-30;

/// The Phong family's diffuse parameters: `albedo` ρ_d (term ρ_d/π) or the raw `kd` (term k_d).
pub const DIFFUSE_ALBEDO: ParamSpec = ParamSpec::spectrum(
    "albedo",
    0.5,
    (0.0, 1.0),
    "ρ_d, diffuse albedo: diffuse term ρ_d/π (0: specular only)",
);
/// See [`DIFFUSE_ALBEDO`].
pub const DIFFUSE_KD: ParamSpec = ParamSpec::spectrum(
    "kd",
    0.0,
    (0.0, f64::INFINITY),
    "k_d, the lecture's raw diffuse coefficient: term k_d (no 1/π); exclusive with albedo",
)
.non_negative()
.optional();

const PARAMS: &[ParamSpec] = &[
    ParamSpec::spectrum(
        "ks",
        0.5,
        (0.0, f64::INFINITY),
        "k_s, specular coefficient (Phong's W, taken constant in angle)",
    )
    .non_negative(),
    ParamSpec::float("alpha", 32.0, "1", (0.0, f64::INFINITY), "α (Phong's n), specular exponent of (r·v)^α")
        .non_negative(),
    DIFFUSE_ALBEDO,
    DIFFUSE_KD,
];

/// The registry entry of the lecture's form (`phong`).
pub const INFO: ModelInfo = ModelInfo {
    id: "phong",
    name: "Phong (lecture form)",
    citation: "B. T. Phong, Illumination for computer generated pictures, Communications of the ACM 18(6), 311-317, 1975",
    summary: "the lecture's Phong: f = kd-or-albedo/pi + ks (r.v)^alpha / (n.l); non-reciprocal, no energy claim",
    params: PARAMS,
    build: build_lecture,
};

/// The registry entry of the energy-normalised form (`phong-normalized`).
pub const INFO_NORMALIZED: ModelInfo = ModelInfo {
    id: "phong-normalized",
    name: "Phong (energy-normalised)",
    citation: "B. T. Phong, Illumination for computer generated pictures, CACM 18(6), 311-317, 1975; \
               normalisation (alpha+2)/(2 pi): R. R. Lewis, Making shaders more physically plausible, CGF 13(2), 1994",
    summary: "modified Phong: f = albedo/pi + ks (alpha+2)/(2 pi) (r.v)^alpha; reciprocal, conserves energy if albedo + ks <= 1",
    params: PARAMS,
    build: build_normalized,
};

fn build_lecture(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Phong::from_params("phong", p, false)?))
}

fn build_normalized(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Phong::from_params("phong-normalized", p, true)?))
}

/// Lambert's diffuse part of the Phong-family models: `ρ(λ) × scale`, scale 1/π (albedo form)
/// or 1 (the lecture's raw k_d).
#[derive(Clone, Debug)]
pub struct Diffuse {
    /// The diffuse reflectance ρ(λ).
    pub rho: Spectrum,
    /// 1/π for the albedo form, 1 for raw k_d.
    pub scale: f32,
}

impl Diffuse {
    /// From the `albedo` / `kd` parameters; `None` when the diffuse part is identically zero.
    pub fn from_params(id: &str, p: &Params) -> Result<Option<Diffuse>, InputError> {
        if p.is_given("kd") && p.is_given("albedo") {
            return Err(InputError::msg(format!(
                "`{id}` takes either `albedo` (diffuse ρ_d/π) or `kd` (the lecture's raw k_d), not both"
            )));
        }
        let d = match p.spectrum_opt("kd") {
            Some(kd) => Diffuse { rho: kd, scale: 1.0 },
            None => Diffuse { rho: p.spectrum("albedo"), scale: std::f32::consts::FRAC_1_PI },
        };
        Ok((d.rho.as_constant() != Some(0.0)).then_some(d))
    }

    /// The diffuse albedo ρ_d(λ) (π k_d for the raw form).
    pub fn albedo(&self) -> Spectrum {
        if self.scale == 1.0 { self.rho.scaled(PI) } else { self.rho.clone() }
    }

    /// `out[j] += scale ρ(λ_j)`.
    pub fn add_lanes(&self, lambda: &[f32], out: &mut [f32]) {
        let mut tmp = [0.0f32; 16];
        for (lc, oc) in lambda.chunks(16).zip(out.chunks_mut(16)) {
            let t = &mut tmp[..lc.len()];
            self.rho.eval_lanes(lc, t);
            for (o, v) in oc.iter_mut().zip(t.iter()) {
                *o += v * self.scale;
            }
        }
    }
}

/// `max_λ (ρ_d(λ) + k_s(λ))` over the 1 nm grid of 360–830 nm.
pub fn max_albedo_sum(diffuse: Option<&Diffuse>, ks: &Spectrum) -> f64 {
    let rho = diffuse.map(Diffuse::albedo);
    (0..N_1NM)
        .map(|i| {
            let l = LAMBDA_MIN + i as f64;
            ks.eval(l) + rho.as_ref().map_or(0.0, |r| r.eval(l))
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// `cos^α` of the angle between two unit vectors `a`, `b` (0 when the angle exceeds 90°).
/// Near the peak (cos > ½) from `1 − cos = |a − b|²/2`: no cancellation, and first-order
/// insensitive to |a|, |b| differing from 1 by rounding. Far from it the cosine itself, as the
/// f64 dot product of the f32 inputs: there `1 − s` in f32 would keep only the leading digits
/// of a small cosine (cos = 10⁻⁸ rounds to 0, which turned the lecture's k_s c^α/(n·l) = 100
/// into 0 at grazing light).
#[inline]
pub fn cos_pow_between(a: Vec3, b: Vec3, alpha: f32) -> f32 {
    let s = 0.5 * (a - b).length_squared();
    if s < 0.5 {
        return if alpha == 0.0 { 1.0 } else { (alpha * (-s).ln_1p()).exp() };
    }
    let c = a.as_dvec3().dot(b.as_dvec3());
    if !(c > 0.0) {
        return 0.0;
    }
    if alpha == 0.0 {
        return 1.0;
    }
    (alpha as f64 * c.ln()).exp() as f32
}

/// The cosine a Phong-family highlight raises to α: `r·v` (Phong) or `n·h` (Blinn).
pub trait HighlightCosine: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// `c^α` for the two directions (both above the surface).
    fn cos_pow(wi: Vec3, wo: Vec3, alpha: f32) -> f32;
    /// The sampling lobe of `c^α` ([`crate::brdf::sampling`]).
    fn lobe(alpha: f64) -> crate::brdf::sampling::Lobe;
}

/// Phong's mirror cosine `r·v`, `r` the mirror direction of `l`.
#[derive(Clone, Copy, Debug)]
pub struct MirrorCosine;

impl HighlightCosine for MirrorCosine {
    #[inline]
    fn cos_pow(wi: Vec3, wo: Vec3, alpha: f32) -> f32 {
        cos_pow_between(reflect(wi), wo, alpha)
    }

    fn lobe(alpha: f64) -> crate::brdf::sampling::Lobe {
        crate::brdf::sampling::Lobe::Phong { exponent: alpha }
    }
}

/// `f_r = d + k_s N c^α [/(n·l)]`: the shape Phong's and Blinn's highlights share, for a
/// highlight cosine `C`. `N` is the model's normalisation (1 for the lecture's forms).
#[derive(Clone, Debug)]
pub struct PhongFamily<C: HighlightCosine> {
    id: &'static str,
    normalized: bool,
    ks: Spectrum,
    alpha: f32,
    norm: f32,
    diffuse: Option<Diffuse>,
    terms: Vec<Term>,
    conserves: bool,
    cosine: std::marker::PhantomData<C>,
}

impl<C: HighlightCosine> PhongFamily<C> {
    /// The model with exponent α ≥ 0, normalisation `norm` (used when `normalized`) and an
    /// optional diffuse part.
    pub fn with_norm(
        id: &'static str,
        normalized: bool,
        ks: Spectrum,
        alpha: f64,
        norm: f64,
        diffuse: Option<Diffuse>,
    ) -> Self {
        let norm = if normalized { norm as f32 } else { 1.0 };
        let mut terms = Vec::new();
        if let Some(d) = &diffuse {
            terms.push(Term::spectrum("diffuse", d.rho.clone()));
        }
        terms.push(Term::spectrum("specular", ks.clone()));
        let conserves = normalized && max_albedo_sum(diffuse.as_ref(), &ks) <= 1.0;
        PhongFamily {
            id,
            normalized,
            ks,
            alpha: alpha as f32,
            norm,
            diffuse,
            terms,
            conserves,
            cosine: std::marker::PhantomData,
        }
    }

    /// `N c^α [/(n·l)]`, the specular term's geometric factor (both directions above).
    #[inline]
    fn lobe(&self, wi: Vec3, wo: Vec3) -> f32 {
        let lobe = self.norm * C::cos_pow(wi, wo, self.alpha);
        if self.normalized {
            lobe
        } else {
            if wi.z < MIN_COS_LECTURE {
                super::guard::fired();
            }
            lobe / wi.z.max(MIN_COS_LECTURE)
        }
    }
}

/// A Phong model (`phong`, `phong-normalized`).
pub type Phong = PhongFamily<MirrorCosine>;

impl Phong {
    fn from_params(id: &'static str, p: &Params, normalized: bool) -> Result<Self, InputError> {
        let diffuse = Diffuse::from_params(id, p)?;
        Ok(Self::new(id, normalized, p.spectrum("ks"), p.float("alpha"), diffuse))
    }

    /// A Phong model with exponent α ≥ 0 and an optional diffuse part; the normalised form
    /// uses (α+2)/(2π).
    pub fn new(
        id: &'static str,
        normalized: bool,
        ks: Spectrum,
        alpha: f64,
        diffuse: Option<Diffuse>,
    ) -> Self {
        Self::with_norm(id, normalized, ks, alpha, (alpha + 2.0) / (2.0 * PI), diffuse)
    }
}

impl<C: HighlightCosine> Brdf for PhongFamily<C> {
    fn id(&self) -> &'static str {
        self.id
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let lobe = self.lobe(wi, wo);
        self.ks.eval_lanes(lambda, out);
        for o in out.iter_mut() {
            *o *= lobe;
        }
        if let Some(d) = &self.diffuse {
            d.add_lanes(lambda, out);
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let above = both_above(wi, wo);
        let mut k = 0;
        if let Some(d) = &self.diffuse {
            out[0] = TermWeight { geometric: if above { d.scale } else { 0.0 }, x: 0.0 };
            k = 1;
        }
        out[k] = TermWeight { geometric: if above { self.lobe(wi, wo) } else { 0.0 }, x: 0.0 };
    }

    fn claims_energy_conservation(&self) -> bool {
        self.conserves
    }

    fn is_reciprocal(&self) -> bool {
        self.normalized
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        self.diffuse.as_ref().map(Diffuse::albedo)
    }

    /// Cosine for the diffuse part and the highlight's own `c^α` lobe, weighted by the mean
    /// albedo ρ_d and k_s.
    fn sampler(&self) -> Option<crate::brdf::sampling::BrdfSampler> {
        use crate::brdf::sampling::{BrdfSampler, Lobe, spectrum_weight};
        let wd = self.diffuse.as_ref().map_or(0.0, |d| spectrum_weight(&d.albedo()));
        BrdfSampler::new(&[(wd, Lobe::Cosine), (spectrum_weight(&self.ks), C::lobe(self.alpha as f64))])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ParamValue, direction_deg};

    fn model(info: &ModelInfo, set: &[(&str, f64)]) -> Arc<dyn Brdf> {
        info.instantiate(set.iter().map(|(k, v)| (k.to_string(), ParamValue::Float(*v))).collect()).unwrap()
    }

    #[test]
    fn small_mirror_cosines_keep_their_digits() {
        // ω_i at cosθ = 1e-7, ω_o at cosθ = 0.1 across the plane: r·v = cosθ_i cosθ_o = 1e-8,
        // so k_s (r·v)/(n·l) = 1000 · 1e-8 / 1e-7 = 100 (it was 0: 1 − s rounded to 0 in f32)
        let b = model(&INFO, &[("ks", 1000.0), ("alpha", 1.0), ("albedo", 0.0)]);
        let s = |c: f64| (1.0 - c * c).sqrt();
        let wi = Vec3::new(s(1e-7) as f32, 0.0, 1e-7);
        let wo = Vec3::new(0.0, s(0.1) as f32, 0.1);
        let c = crate::brdf::reflect(wi).as_dvec3().dot(wo.as_dvec3());
        let want = 1000.0 * c / wi.z as f64;
        let got = b.eval_one(wi, wo, 550.0) as f64;
        assert!((got - want).abs() < 1e-5 * want && want > 99.0, "{got} vs {want}");
    }

    #[test]
    fn lecture_form_times_cos_is_the_slide_formula() {
        let b = model(&INFO, &[("ks", 0.7), ("alpha", 20.0), ("albedo", 0.0)]);
        let (wi, wo) = (direction_deg(40.0, 0.0), direction_deg(35.0, 175.0));
        let r = Vec3::new(-wi.x, -wi.y, wi.z);
        let expect = 0.7 * r.dot(wo).powf(20.0);
        let got = b.eval_one(wi, wo, 550.0) * wi.z;
        assert!((got - expect).abs() < 2e-6 * expect, "{got} vs {expect}");
        assert!(!b.is_reciprocal() && !b.claims_energy_conservation());
    }

    #[test]
    fn normalized_peak_and_diffuse_forms() {
        let b = model(&INFO_NORMALIZED, &[("ks", 0.5), ("alpha", 1e5), ("albedo", 0.25)]);
        let wi = direction_deg(30.0, 10.0);
        let mirror = Vec3::new(-wi.x, -wi.y, wi.z);
        let peak = b.eval_one(wi, mirror, 500.0);
        let expect = 0.25 / std::f32::consts::PI + 0.5 * (1e5 + 2.0) / (2.0 * std::f32::consts::PI);
        assert!((peak - expect).abs() < 1e-6 * expect, "{peak} vs {expect}");
        assert!(b.claims_energy_conservation() && b.is_reciprocal());
        let raw = model(&INFO_NORMALIZED, &[("kd", 0.1), ("ks", 0.0)]);
        assert!((raw.eval_one(wi, direction_deg(60.0, 0.0), 500.0) - 0.1).abs() < 1e-7);
        assert!(raw.terms().len() == 2);
        let e = INFO.instantiate(vec![
            ("kd".into(), ParamValue::Float(0.1)),
            ("albedo".into(), ParamValue::Float(0.1)),
        ]);
        assert!(e.unwrap_err().to_string().contains("not both"));
    }

    #[test]
    fn stable_power_keeps_relative_accuracy_at_huge_exponents() {
        // 1 − cos θ for θ = 3 mrad, α = 1e5: exact value exp(α ln cos θ) in f64
        let t = 3e-3f64;
        let a = Vec3::new(0.0, 0.0, 1.0);
        let b = Vec3::new(t.sin() as f32, 0.0, t.cos() as f32);
        let bd = glam::DVec3::new(b.x as f64, 0.0, b.z as f64).normalize();
        let exact = (1e5 * bd.z.ln()).exp();
        let got = cos_pow_between(a, b, 1e5) as f64;
        assert!((got - exact).abs() < 1e-5 * exact, "{got} vs {exact}");
        assert_eq!(cos_pow_between(a, Vec3::new(1.0, 0.0, -1e-3).normalize(), 3.0), 0.0);
        assert_eq!(cos_pow_between(a, Vec3::new(1.0, 0.0, 1e-3).normalize(), 0.0), 1.0);
    }
}
