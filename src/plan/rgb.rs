//! What the `rgb` and `rgb:point` comparison modes do to a scene: every spectral input reduced
//! once, before the first pixel, to linear sRGB, as Mitsuba 3 `scalar_rgb` does when it loads a
//! spectral scene. The plan holds the reductions (and prints them); the three-lane kernel that
//! renders with them is `render::rgb`.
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

use std::cell::RefCell;
use std::sync::Arc;

use glam::{DMat3, DVec3};

use crate::brdf::{Brdf, Recipe};
use crate::colour::Observer;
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
    Reflectance {
        /// Clamp the result to [0, 1].
        bounded: bool,
    },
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
    /// Linear sRGB.
    pub rgb: DVec3,
    /// Whether clamping to [0, 1] changed it.
    pub clamped: bool,
    /// How it was obtained (for the notes).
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

/// The rgb modes' reductions of one scene (see the module doc).
#[derive(Clone, Debug)]
pub struct RgbPlan {
    /// `rgb:point` (sample at 650/550/450 nm) rather than `rgb`.
    pub point: bool,
    /// Per material: its recipe with every spectrum and metal reduced to lane spectra.
    pub materials: Vec<Recipe>,
    /// Linear sRGB of each light's normalised shape (× `scale` = I_rgb or E_rgb).
    pub lights: Vec<DVec3>,
    /// k_a ⊙ L_a per material (`None`: no ambient contribution).
    pub ambient: Vec<Option<DVec3>>,
    /// One line per reduction.
    pub notes: Vec<String>,
    /// Spectra reduced and the spectral evaluations that cost.
    pub reductions: u64,
    /// Spectral evaluations those reductions cost.
    pub reduction_evaluations: u64,
}

impl RgbPlan {
    /// Reduce every spectral input of `scene`.
    /// `brdfs` are the materials' spectral instances (their diffuse albedo is the default k_a).
    pub fn new(scene: &Scene, brdfs: &[Arc<dyn Brdf>], point: bool) -> RgbPlan {
        let mut plan = RgbPlan {
            point,
            materials: Vec::new(),
            lights: Vec::new(),
            ambient: Vec::new(),
            notes: Vec::new(),
            reductions: 0,
            reduction_evaluations: 0,
        };
        for m in &scene.materials {
            let recipe = plan.reduce_recipe(m);
            plan.materials.push(recipe);
        }
        for (i, l) in scene.lights.iter().enumerate() {
            let r = reduce(&l.shape.spectrum, Reduction::Emitter, point);
            plan.note(format!("light {i} `{}` (per unit luminance)", l.shape.name), &r);
            plan.lights.push(r.rgb);
        }
        let la = scene.ambient.as_ref().map(|a| {
            let r = reduce(&a.radiance, Reduction::Emitter, point);
            plan.note("ambient radiance L_a".to_string(), &r);
            r.rgb
        });
        for (m, brdf) in scene.materials.iter().zip(brdfs) {
            let a = match (la, m.ambient_coefficient(brdf.as_ref())) {
                (Some(la), Some(ka)) => {
                    let r = reduce(&ka, Reduction::Reflectance { bounded: true }, point);
                    plan.note(format!("{}.k_a", m.name), &r);
                    let c = la * r.rgb;
                    (c != DVec3::ZERO).then_some(c)
                }
                _ => None,
            };
            plan.ambient.push(a);
        }
        plan
    }

    fn note(&mut self, what: String, r: &Reduced) {
        self.reductions += 1;
        self.reduction_evaluations += if self.point { 3 } else { MITSUBA_STEPS as u64 };
        self.notes.push(format!(
            "{what} → {} linear sRGB ({}{})",
            fmt_rgb(r.rgb),
            r.how,
            if r.clamped { "; clamped" } else { "" }
        ));
    }

    /// Material `m`'s recipe with every spectrum reduced by its role (bounded when the
    /// parameter's range lies in [0, 1], then clamped into the range) and every metal's η and k
    /// reduced as Mitsuba reduces a conductor by name.
    fn reduce_recipe(&mut self, m: &Material) -> Recipe {
        let point = self.point;
        let notes = RefCell::new(Vec::new());
        let recipe = m.recipe.map_spectra(
            |role, s| {
                let r = reduce(s, Reduction::Reflectance { bounded: role.bounded }, point);
                let (lo, hi) = role.range;
                let lanes = lane_spectrum(r.rgb.clamp(DVec3::splat(lo), DVec3::splat(hi)));
                if s.as_constant().is_none() || point {
                    notes.borrow_mut().push((format!("{}.{}", m.name, role.name), r));
                }
                lanes
            },
            |name, ior| {
                let n = reduce(&ior.n, Reduction::Ior, point);
                let k = reduce(&ior.k, Reduction::Ior, point);
                let reduced = ComplexIor {
                    id: format!("{} as rgb", ior.id),
                    n: lane_spectrum(n.rgb),
                    k: lane_spectrum(k.rgb),
                };
                let mut notes = notes.borrow_mut();
                notes.push((format!("{}.{name} `{}` η", m.name, ior.id), n));
                notes.push((format!("{}.{name} `{}` k", m.name, ior.id), k));
                reduced
            },
        );
        for (what, r) in notes.into_inner() {
            self.note(what, &r);
        }
        recipe
    }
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
