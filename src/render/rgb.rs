//! The `rgb` and `rgb:point` spectral modes: a three-lane renderer in Mitsuba 3 `scalar_rgb`'s
//! conventions. **For comparison only**: it is the speed baseline the `auto` plan is measured
//! against and the way to show what RGB rendering costs in colour accuracy (measured metals:
//! 0.4–5 ΔE00, references §8). prism's answer is the spectral one.
//!
//! Every spectral input is reduced once, before the first pixel, to linear sRGB; a BRDF is then
//! rebuilt from its model and parameters (`scene::Material::{model, params}`) with each spectrum
//! replaced by a piecewise-linear spectrum through (450 nm, B), (550 nm, G), (650 nm, R): the
//! three lanes λ = (650, 550, 450) nm. A model whose lobe depends on λ (λ-inside terms) sees
//! those three wavelengths.
//!
//! Per (shading point, light) the rebuilt BRDF is evaluated as an RGB renderer does it (Mitsuba's
//! `roughconductor` in an RGB variant: D and G once, the Fresnel factor per channel): one
//! `term_weights` call gives each declared term's geometric weight and scalar argument; a term
//! whose factor is a spectrum contributes its three lane values, read once at set-up, × the
//! weight (no spectrum lookup per pixel); a factor of one scalar (conductor Fresnel of cosθ_d)
//! is evaluated at the three lanes with the reduced n, k; a λ-inside term is evaluated at the
//! three lanes. This is `eval_lanes` at the lanes by the terms contract every model is tested
//! against (`tests/brdf_models.rs`; here `term_path_equals_eval_lanes`), and it is the same
//! work as `auto` with a three-lane evaluation in place of each precomputed XYZ table, so
//! `auto`/`rgb` timings compare exactly the cost of spectral integration.
//!
//! The film stores XYZ, so the linear sRGB result goes in through the exact inverse of
//! [`crate::colour::srgb::XYZ_TO_SRGB`] and comes out of the writers unchanged.
//!
//! # `rgb`: the reductions Mitsuba 3.9.1 makes when it loads spectral data in an RGB variant
//! Mitsuba's `spectrum_list_to_srgb(λ, v, bounded, d65)` (core/spectrum.cpp) samples the
//! piecewise-linear list at 1000 wavelengths `w_i = 360 + 470·i/999` nm (zero outside the list),
//! sums `v(w_i)·cmf(w_i)·[D65(w_i)/98.9974…]` with its 5 nm CIE 1931 table (linear between rows),
//! multiplies by `470/1000 · 1/106.7502…` (so a constant 1 has Y = 1 exactly), converts with its
//! 6-digit `xyz_to_srgb` matrix (3.240479, −1.537150, …) and clamps: to [0, 1] when bounded,
//! negatives to 0 otherwise. Where Mitsuba calls it, and what prism does alike:
//! * **conductor η, k by name** (`roughconductor material="Cu"`, `ior.h` `ior_from_file`):
//!   equal-energy weighting (no D65), unbounded. prism: every `metal` parameter (`Cu:mitsuba` is
//!   Mitsuba's `Cu`; measured to agree with Mitsuba's own values to 1e-6, `tests/rgb_mode.rs`).
//! * **BSDF spectra** (`<spectrum name="reflectance" value="400:0.2, …"/>`, `.spd` files,
//!   explicit `eta`/`k` spectra): D65 weighting; bounded for reflectances, unbounded for η and k.
//!   prism: every spectrum parameter, bounded when its range lies in [0, 1]; then clamped into
//!   the parameter's range (e.g. f0 ≤ 0.9999).
//! * **emitter spectra** (`<spectrum name="intensity" value="…"/>`): equal-energy, unbounded;
//!   a constant emitter spectrum c is the E white XYZ = (c, c, c) through the same matrix
//!   (≈ c·(1.2048, 0.9483, 0.9089), pinkish), without the 1000-sample sum.
//!   prism: light shapes other than D65 (blackbody and the other illuminants included; Mitsuba's
//!   `blackbody` is "not implemented for non-spectral modes") and the ambient radiance.
//! * **`d65`** (Mitsuba's default emitter spectrum; `<rgb>` emitters): the colour itself, so a
//!   D65 light of unit luminance is (1, 1, 1). prism: a light or ambient shape proportional to
//!   D65 on 360–780 nm (prism's table or the Mitsuba reader's), white × its luminance.
//! * **constant spectra** of BSDFs (`<spectrum value="0.5"/>`, `<float>`): used as they are.
//! * **`<rgb>` values** are used as they are. prism holds them as Jakob–Hanika spectra
//!   (`RgbAlbedo`, `RgbUnbounded`, `RgbIlluminant`); their colour is recovered through prism's
//!   own colorimetry (1 nm CIE 1931, the IEC matrix), which the fit was made to reproduce.
//!
//! prism evaluates the reductions in f64 on its own CIE 1931 table sampled every 5 nm (the
//! 1 nm table's rows at 360, 365, …, which are Mitsuba's 5 nm table) and its D65 table (which
//! holds the 780 nm value beyond 780 nm where Mitsuba's continues: a < 1e-6 effect).
//! Mitsuba renders RGB variants with CIE 1931 only, so the scene's observer is ignored here.
//!
//! # `rgb:point`
//! Every spectrum (η, k, albedos, lights, ambient) is sampled at 650, 550 and 450 nm: the naive
//! reduction, for comparison with the CIE-projected one above.

use std::sync::Arc;

use glam::{DMat3, DVec3, Vec3};

use super::integrator::LitLight;
use super::stats::Counters;
use crate::brdf::{Brdf, MAX_TERMS, ParamKind, ParamValue, ScalarSpectral, SpectralFactor, TermWeight};
use crate::colour::Observer;
use crate::error::InputError;
use crate::scene::{Material, Scene};
use crate::spectrum::{ComplexIor, LAMBDA_MIN, OutOfRange, Spectrum, Tabulated};

/// The three lanes (R, G, B) every rgb-mode BRDF call evaluates, nm.
pub const LANES: [f32; 3] = [650.0, 550.0, 450.0];

/// Mitsuba 3's `xyz_to_srgb` (6-digit Rec. 709 matrix; rows as printed).
pub const MITSUBA_XYZ_TO_SRGB: DMat3 = DMat3::from_cols_array(&[
    3.240479, -0.969256, 0.055648, //
    -1.537150, 1.875991, -0.204043, //
    -0.498535, 0.041556, 1.057311,
]);
/// Mitsuba's `MI_CIE_Y_NORMALIZATION`: 1 / (the 1000-sample sum of ȳ × 0.47 nm).
pub const MITSUBA_CIE_Y_NORMALIZATION: f64 = 1.0 / 106.750_259_399_414_06;
/// Mitsuba's `MI_CIE_D65_NORMALIZATION`.
pub const MITSUBA_D65_NORMALIZATION: f64 = 1.0 / 98.997_417_518_762_55;
/// Samples of Mitsuba's `spectrum_list_to_srgb`.
pub const MITSUBA_STEPS: usize = 1000;

/// How a spectrum is reduced to linear sRGB (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduction {
    /// A BSDF spectrum: D65-weighted; `bounded` clamps to [0, 1].
    Reflectance { bounded: bool },
    /// Conductor η or k by material name: equal-energy, unbounded.
    Ior,
    /// An emitter spectrum: equal-energy, unbounded; a D65 shape is white.
    Emitter,
}

/// Linear sRGB of a spectrum as Mitsuba 3.9.1's `spectrum_list_to_srgb(λ, v, bounded, d65)`
/// computes it (before clamping); `s` is evaluated with its own out-of-range rule.
pub fn mitsuba_list_to_srgb(s: &Spectrum, d65: bool) -> DVec3 {
    let cmf = &Observer::Cie1931_2.cmf().xyz;
    let d65_table = if d65 { crate::spectrum::data::illuminant("D65").ok() } else { None };
    // Mitsuba's tables: 95 rows at 5 nm, linear between rows
    let row = |w: f64| -> (usize, f64) {
        let t = (w - LAMBDA_MIN) / 5.0;
        let i = (t.max(0.0) as usize).min(93);
        (i, t - i as f64)
    };
    let mut xyz = DVec3::ZERO;
    for i in 0..MITSUBA_STEPS {
        let w = LAMBDA_MIN + (i as f64 / (MITSUBA_STEPS - 1) as f64) * 470.0;
        let (r, f) = row(w);
        let c = cmf[5 * r] * (1.0 - f) + cmf[5 * r + 5] * f;
        let mut v = s.eval(w);
        if let Some(t) = &d65_table {
            let l0 = LAMBDA_MIN + 5.0 * r as f64;
            v *= (t.eval(l0) * (1.0 - f) + t.eval(l0 + 5.0) * f) * MITSUBA_D65_NORMALIZATION;
        }
        xyz += c * v;
    }
    xyz *= 470.0 / MITSUBA_STEPS as f64 * MITSUBA_CIE_Y_NORMALIZATION;
    MITSUBA_XYZ_TO_SRGB * xyz
}

/// The colour an RGB-given spectrum was fitted to, through prism's own colorimetry (1 nm
/// CIE 1931, IEC matrix): reflectances under D65, emitters as radiance. `None` for other spectra.
fn fitted_rgb(s: &Spectrum) -> Option<DVec3> {
    let obs = Observer::Cie1931_2;
    let srgb = crate::colour::srgb::xyz_to_linear_srgb;
    match s {
        Spectrum::RgbAlbedo(_) | Spectrum::RgbUnbounded(_) => {
            let d65 = crate::spectrum::data::illuminant_spectrum("D65").ok()?;
            Some(srgb(crate::colour::reflectance_xyz(obs, s, &d65) / 100.0))
        }
        Spectrum::RgbIlluminant(_) => Some(srgb(crate::colour::radiance_to_xyz(obs, |l| s.eval(l)))),
        Spectrum::Scaled(k, inner) => fitted_rgb(inner).map(|c| c * *k),
        _ => None,
    }
}

/// Whether `s` is a multiple of CIE D65 on 360–780 nm (where prism's table and Mitsuba's
/// `d65_table` are the same CIE 5 nm data, linear between rows; beyond 780 nm prism holds the
/// 780 nm value and Mitsuba continues the CIE table), and its luminance.
fn d65_multiple(s: &Spectrum) -> Option<f64> {
    let d65 = crate::spectrum::data::illuminant_spectrum("D65").ok()?;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=420 {
        let l = LAMBDA_MIN + i as f64;
        let r = s.eval(l) / d65.eval(l);
        lo = lo.min(r);
        hi = hi.max(r);
    }
    let y = crate::scene::light::luminance(s);
    (lo > 0.0 && hi <= lo * (1.0 + 1e-9) && y > 0.0).then_some(y)
}

/// The reduced colour, whether clamping changed it, and how it was obtained.
#[derive(Clone, Debug)]
pub struct Reduced {
    pub rgb: DVec3,
    pub clamped: bool,
    pub how: &'static str,
}

/// Reduce `s` to linear sRGB by `rule` (`point`: sample at 650/550/450 nm instead).
pub fn reduce(s: &Spectrum, rule: Reduction, point: bool) -> Reduced {
    if point {
        let v = |l: f32| s.eval(l as f64);
        return Reduced {
            rgb: DVec3::new(v(LANES[0]), v(LANES[1]), v(LANES[2])),
            clamped: false,
            how: "sampled at 650/550/450 nm",
        };
    }
    let (raw, how) = match (rule, s.as_constant()) {
        (Reduction::Reflectance { .. } | Reduction::Ior, Some(c)) => {
            (DVec3::splat(c), "constant, used as is")
        }
        _ => match (rule, fitted_rgb(s)) {
            (_, Some(c)) => (c, "the RGB it was given (Jakob-Hanika fit inverted)"),
            (Reduction::Emitter, None) if s.as_constant().is_some() => {
                let c = s.as_constant().unwrap_or(0.0);
                (MITSUBA_XYZ_TO_SRGB * DVec3::splat(c), "constant: E white XYZ (c, c, c)")
            }
            (Reduction::Emitter, None) => match d65_multiple(s) {
                Some(y) => (DVec3::splat(y), "D65: white × luminance (Mitsuba `d65`)"),
                None => (mitsuba_list_to_srgb(s, false), "CIE 1931, equal energy, unbounded"),
            },
            (Reduction::Ior, None) => (mitsuba_list_to_srgb(s, false), "CIE 1931, equal energy, unbounded"),
            (Reduction::Reflectance { bounded }, None) => (
                mitsuba_list_to_srgb(s, true),
                if bounded { "CIE 1931 × D65, bounded to [0, 1]" } else { "CIE 1931 × D65, unbounded" },
            ),
        },
    };
    let hi = if matches!(rule, Reduction::Reflectance { bounded: true }) { 1.0 } else { f64::INFINITY };
    let rgb = raw.clamp(DVec3::ZERO, DVec3::splat(hi));
    Reduced { rgb, clamped: rgb != raw, how }
}

/// A spectrum exact at the three lanes: (450, b), (550, g), (650, r), held outside.
pub fn lane_spectrum(rgb: DVec3) -> Spectrum {
    if rgb.x == rgb.y && rgb.y == rgb.z {
        return Spectrum::Constant(rgb.x);
    }
    let t = Tabulated::new(
        vec![LANES[2] as f64, LANES[1] as f64, LANES[0] as f64],
        vec![rgb.z, rgb.y, rgb.x],
        OutOfRange::Clamp,
    )
    .expect("three increasing finite knots");
    Spectrum::tabulated(t)
}

fn fmt_rgb(c: DVec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", c.x, c.y, c.z)
}

/// A rebuilt BRDF's term, as the rgb path evaluates it.
#[derive(Clone, Debug)]
enum LaneTerm {
    /// A spectrum factor: its values at the three lanes.
    Spectrum([f32; 3]),
    /// A factor of one scalar, evaluated at the lanes.
    Scalar(Arc<dyn ScalarSpectral>),
    /// λ inside the lobe: the model evaluates the term at the lanes.
    LambdaInside,
}

/// A material rebuilt with reduced parameters.
#[derive(Debug)]
struct RgbMaterial {
    brdf: Arc<dyn Brdf>,
    terms: Vec<LaneTerm>,
}

impl RgbMaterial {
    fn new(brdf: Arc<dyn Brdf>) -> Self {
        let terms = brdf
            .terms()
            .iter()
            .map(|t| match &t.factor {
                SpectralFactor::Spectrum(s) => {
                    let mut v = [0.0f32; 3];
                    s.eval_lanes(&LANES, &mut v);
                    LaneTerm::Spectrum(v)
                }
                SpectralFactor::OfScalar(f) => LaneTerm::Scalar(f.clone()),
                SpectralFactor::LambdaInside => LaneTerm::LambdaInside,
            })
            .collect();
        RgbMaterial { brdf, terms }
    }

    /// f_r at the three lanes, from the declared terms.
    #[inline]
    fn eval(&self, wi: Vec3, wo: Vec3) -> [f32; 3] {
        let mut w = [TermWeight::default(); MAX_TERMS];
        let w = &mut w[..self.terms.len()];
        self.brdf.term_weights(wi, wo, w);
        let mut f = [0.0f32; 3];
        let mut tmp = [0.0f32; 3];
        for (t, term) in self.terms.iter().enumerate() {
            let g = w[t].geometric;
            match term {
                LaneTerm::Spectrum(v) => {
                    for c in 0..3 {
                        f[c] += v[c] * g;
                    }
                }
                LaneTerm::Scalar(s) => {
                    if g != 0.0 {
                        s.eval_lanes(w[t].x, &LANES, &mut tmp);
                        for c in 0..3 {
                            f[c] += tmp[c] * g;
                        }
                    }
                }
                LaneTerm::LambdaInside => {
                    self.brdf.eval_term_lanes(t, wi, wo, &LANES, &mut tmp);
                    for c in 0..3 {
                        f[c] += tmp[c];
                    }
                }
            }
        }
        f
    }
}

/// Everything an rgb-mode render reads: per material the rebuilt BRDF and the ambient colour,
/// per light its colour per unit `scale`, and a description of every reduction.
#[derive(Debug)]
pub struct RgbData {
    pub point: bool,
    materials: Vec<RgbMaterial>,
    /// k_a ⊙ L_a per material (`None`: no ambient contribution).
    ambient: Vec<Option<DVec3>>,
    /// Linear sRGB of each light's normalised shape (× `scale` = I_rgb or E_rgb).
    lights: Vec<DVec3>,
    /// Exact inverse of the film's XYZ → linear sRGB matrix.
    to_xyz: DMat3,
    /// One line per reduction (for `prism plan`).
    pub notes: Vec<String>,
    /// Spectra reduced and the spectral evaluations that cost.
    pub reductions: u64,
    pub reduction_evaluations: u64,
}

impl RgbData {
    /// Reduce every spectral input of `scene` and rebuild its BRDFs.
    pub fn new(scene: &Scene, point: bool) -> Result<RgbData, InputError> {
        let mut notes = Vec::new();
        let mut count = (0u64, 0u64);
        let mut note = |what: String, r: &Reduced, count: &mut (u64, u64)| {
            count.0 += 1;
            count.1 += if point { 3 } else { MITSUBA_STEPS as u64 };
            notes.push(format!(
                "{what} → {} linear sRGB ({}{})",
                fmt_rgb(r.rgb),
                r.how,
                if r.clamped { "; clamped" } else { "" }
            ));
        };
        let mut materials = Vec::new();
        for m in &scene.materials {
            materials.push(RgbMaterial::new(rebuild(m, point, &mut |w, r| note(w, r, &mut count))?));
        }
        let mut lights = Vec::new();
        for (i, l) in scene.lights.iter().enumerate() {
            let r = reduce(&l.shape.spectrum, Reduction::Emitter, point);
            note(format!("light {i} `{}` (per unit luminance)", l.shape.name), &r, &mut count);
            lights.push(r.rgb);
        }
        let la = scene.ambient.as_ref().map(|a| {
            let r = reduce(&a.radiance, Reduction::Emitter, point);
            note("ambient radiance L_a".to_string(), &r, &mut count);
            r.rgb
        });
        let mut ambient = Vec::new();
        for m in &scene.materials {
            ambient.push(match (la, m.ambient_coefficient()) {
                (Some(la), Some(ka)) => {
                    let r = reduce(&ka, Reduction::Reflectance { bounded: true }, point);
                    note(format!("{}.k_a", m.name), &r, &mut count);
                    let c = la * r.rgb;
                    (c != DVec3::ZERO).then_some(c)
                }
                _ => None,
            });
        }
        let to_xyz = crate::colour::srgb::XYZ_TO_SRGB.inverse();
        Ok(RgbData {
            point,
            materials,
            ambient,
            lights,
            to_xyz,
            notes,
            reductions: count.0,
            reduction_evaluations: count.1,
        })
    }

    /// What the mode is, in one line (stats `spectral_mode`, `prism plan`).
    pub fn describe_mode(point: bool) -> &'static str {
        if point {
            "rgb:point — three lanes, every spectrum sampled at 650/550/450 nm (comparison only)"
        } else {
            "rgb — three lanes in Mitsuba 3 scalar_rgb conventions (comparison only)"
        }
    }

    /// Linear sRGB of `f_r · I` for one light that reaches the point, with unit geometric
    /// factor (the caller multiplies by `scale·cosθ_i·f_att` as for every mode): the BRDF at the
    /// three lanes.
    #[inline]
    pub fn light(&self, material: usize, l: &LitLight, wo: Vec3, counters: &mut Counters) -> DVec3 {
        let f = self.materials[material].eval(l.wi_l, wo);
        counters.shading.brdf_evaluations += 1;
        counters.shading.per_wavelength_evaluations += 3;
        let c = self.lights[l.light];
        DVec3::new(f[0] as f64 * c.x, f[1] as f64 * c.y, f[2] as f64 * c.z)
    }

    /// Linear sRGB k_a ⊙ L_a of `material` (`None`: no ambient contribution).
    #[inline]
    pub fn ambient(&self, material: usize) -> Option<DVec3> {
        self.ambient[material]
    }

    /// The film's XYZ of a linear sRGB value (round-trips through the writers' matrix).
    #[inline]
    pub fn to_film(&self, rgb: DVec3) -> DVec3 {
        self.to_xyz * rgb
    }

    /// Material `m`'s rebuilt BRDF and its value at the three lanes by the term path (for
    /// tests: it must equal `eval_lanes` at [`LANES`]).
    pub fn material_brdf(&self, m: usize) -> (&Arc<dyn Brdf>, impl Fn(Vec3, Vec3) -> [f32; 3] + '_) {
        let mat = &self.materials[m];
        (&mat.brdf, move |wi, wo| mat.eval(wi, wo))
    }
}

/// Rebuild material `m`'s BRDF with every spectral parameter reduced (`note` hears each one).
fn rebuild(
    m: &Material,
    point: bool,
    note: &mut dyn FnMut(String, &Reduced),
) -> Result<Arc<dyn Brdf>, InputError> {
    let mut params = Vec::with_capacity(m.params.len());
    for (name, value) in &m.params {
        let spec = m.model.params.iter().find(|p| p.name == name);
        let v = match value {
            ParamValue::Spectrum(s) => {
                let (lo, hi) = spec.map_or((0.0, f64::INFINITY), |p| p.range);
                let bounded = spec.is_some_and(|p| p.kind == ParamKind::Spectrum && p.range.1 <= 1.0);
                let r = reduce(s, Reduction::Reflectance { bounded }, point);
                if s.as_constant().is_none() || point {
                    note(format!("{}.{name}", m.name), &r);
                }
                ParamValue::Spectrum(lane_spectrum(r.rgb.clamp(DVec3::splat(lo), DVec3::splat(hi))))
            }
            ParamValue::Metal(ior) => {
                let n = reduce(&ior.n, Reduction::Ior, point);
                let k = reduce(&ior.k, Reduction::Ior, point);
                note(format!("{}.{name} `{}` η", m.name, ior.id), &n);
                note(format!("{}.{name} `{}` k", m.name, ior.id), &k);
                ParamValue::Metal(Arc::new(ComplexIor {
                    id: format!("{} as rgb", ior.id),
                    n: lane_spectrum(n.rgb),
                    k: lane_spectrum(k.rgb),
                }))
            }
            other => other.clone(),
        };
        params.push((name.clone(), v));
    }
    m.model.instantiate(params).map_err(|e| InputError {
        message: format!("rgb mode: rebuilding material `{}`: {}", m.name, e.message),
        ..e
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_one_is_y_one_and_e_white() {
        let c = mitsuba_list_to_srgb(&Spectrum::Constant(1.0), false);
        // Mitsuba 3.9.1: spectrum_list_to_srgb([300, 900], [1, 1], False, False)
        let mi = DVec3::new(1.20488, 0.948229, 0.909267);
        assert!((c - mi).abs().max_element() < 2e-5, "{c:?}");
        let y = 0.212671 * c.x + 0.715160 * c.y + 0.072169 * c.z;
        assert!((y - 1.0).abs() < 1e-5, "{y}");
        let r = reduce(&Spectrum::Constant(0.3), Reduction::Reflectance { bounded: true }, false);
        assert_eq!(r.rgb, DVec3::splat(0.3));
        // Mitsuba 3.9.1: a point light with <spectrum name="intensity" value="3"/>
        let r = reduce(&Spectrum::Constant(3.0), Reduction::Emitter, false);
        assert!((r.rgb - DVec3::new(3.614382, 2.844873, 2.726748)).abs().max_element() < 1e-5, "{r:?}");
    }

    #[test]
    fn lane_spectrum_is_exact_at_the_lanes() {
        let s = lane_spectrum(DVec3::new(0.9, 0.5, 0.1));
        let mut out = [0.0f32; 3];
        s.eval_lanes(&LANES, &mut out);
        assert_eq!(out, [0.9, 0.5, 0.1]);
        assert_eq!(lane_spectrum(DVec3::splat(0.25)), Spectrum::Constant(0.25));
    }

    #[test]
    fn clamping_follows_the_bound() {
        let t = Tabulated::new(vec![360.0, 500.0, 600.0, 830.0], vec![0.0, 0.0, 1.5, 1.5], OutOfRange::Clamp)
            .unwrap();
        let s = Spectrum::tabulated(t);
        let b = reduce(&s, Reduction::Reflectance { bounded: true }, false);
        assert!(b.clamped && b.rgb.max_element() == 1.0 && b.rgb.min_element() == 0.0);
        let u = reduce(&s, Reduction::Reflectance { bounded: false }, false);
        assert!(u.rgb.x > 1.0 && u.rgb.z == 0.0);
        let p = reduce(&s, Reduction::Reflectance { bounded: true }, true);
        assert_eq!(p.rgb, DVec3::new(1.5, 0.75, 0.0));
    }
}
