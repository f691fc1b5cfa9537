//! The `rgb` and `rgb:point` spectral modes: a three-lane renderer in Mitsuba 3 `scalar_rgb`'s
//! conventions. **For comparison only**: it is the speed baseline the `auto` plan is measured
//! against and the way to show what RGB rendering costs in colour accuracy (measured metals:
//! 0.4–5 ΔE00, references §8). prism's answer is the spectral one.
//!
//! Every spectral input is reduced once, before the first pixel, to linear sRGB; a BRDF is then
//! created from its recipe (`scene::Material::recipe`, by `Recipe::map_spectra`) with each
//! spectrum replaced by a piecewise-linear spectrum through (450 nm, B), (550 nm, G), (650 nm, R): the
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
//!
//! The reductions themselves (what each spectrum becomes, by Mitsuba's rules) are the plan's:
//! [`crate::plan::rgb`].

use std::sync::Arc;

use glam::{DMat3, DVec3, Vec3};

use super::integrator::LitLight;
use super::stats::Counters;
use crate::brdf::{Brdf, ScalarSpectral, SpectralFactor};
use crate::error::InputError;
pub use crate::plan::rgb::{
    LANES, MITSUBA_CIE_Y_NORMALIZATION, MITSUBA_D65_NORMALIZATION, MITSUBA_STEPS, MITSUBA_XYZ_TO_SRGB,
    Reduced, Reduction, RgbPlan, lane_spectrum, mitsuba_list_to_srgb, reduce,
};
use crate::scene::Scene;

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
    /// ρ_s(x, λ) of the rebuilt model's mirror delta lobe, if it has one.
    delta: Option<Arc<dyn ScalarSpectral>>,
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
        let delta = brdf.specular_delta();
        RgbMaterial { brdf, terms, delta }
    }

    /// f_r at the three lanes, from the declared terms.
    #[inline]
    fn eval(&self, wi: Vec3, wo: Vec3) -> [f32; 3] {
        let mut f = [0.0f32; 3];
        let mut tmp = [0.0f32; 3];
        self.brdf.walk_terms(wi, wo, |t, _, w| {
            let g = w.geometric;
            match &self.terms[t] {
                LaneTerm::Spectrum(v) => {
                    for c in 0..3 {
                        f[c] += v[c] * g;
                    }
                }
                LaneTerm::Scalar(s) => {
                    if g != 0.0 {
                        s.eval_lanes(w.x, &LANES, &mut tmp);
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
        });
        f
    }
}

/// Everything an rgb-mode render reads: per material the rebuilt BRDF and the ambient colour,
/// per light its colour per unit `scale` (from the plan's [`RgbPlan`]).
#[derive(Debug)]
pub struct RgbData {
    /// `rgb:point`: every spectrum sampled at 650/550/450 nm instead of reduced.
    pub point: bool,
    materials: Vec<RgbMaterial>,
    /// k_a ⊙ L_a per material (`None`: no ambient contribution).
    ambient: Vec<Option<DVec3>>,
    /// Linear sRGB of each light's normalised shape (× `scale` = I_rgb or E_rgb).
    lights: Vec<DVec3>,
    /// Exact inverse of the film's XYZ → linear sRGB matrix.
    to_xyz: DMat3,
    /// Spectra reduced and the spectral evaluations that cost.
    pub reductions: u64,
    /// Spectral evaluations those reductions cost.
    pub reduction_evaluations: u64,
}

impl RgbData {
    /// Create every material of `scene` from the plan's reduced recipes.
    pub fn new(scene: &Scene, plan: &RgbPlan) -> Result<RgbData, InputError> {
        let mut materials = Vec::new();
        for (m, recipe) in scene.materials.iter().zip(&plan.materials) {
            let brdf: Arc<dyn Brdf> = recipe.create().map_err(|e| InputError {
                message: format!("rgb mode: rebuilding material `{}`: {}", m.name, e.message),
                ..e
            })?;
            materials.push(RgbMaterial::new(brdf));
        }
        Ok(RgbData {
            point: plan.point,
            materials,
            ambient: plan.ambient.clone(),
            lights: plan.lights.clone(),
            to_xyz: crate::colour::srgb::XYZ_TO_SRGB.inverse(),
            reductions: plan.reductions,
            reduction_evaluations: plan.reduction_evaluations,
        })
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

    /// Linear sRGB of `ρ_s(x) · I / scale` for the mirror delta lobe of `material` under `light`:
    /// the rebuilt model's ρ_s at the three lanes × the light's colour (the caller multiplies
    /// by `scale/(π r²)`).
    #[inline]
    pub fn spike(&self, material: usize, light: usize, x: f32, counters: &mut Counters) -> DVec3 {
        self.delta_lanes(material, x, counters) * self.lights[light]
    }

    /// ρ_s(x) of `material`'s mirror delta lobe at the three lanes (0 without one).
    #[inline]
    pub fn delta_lanes(&self, material: usize, x: f32, counters: &mut Counters) -> DVec3 {
        let Some(d) = &self.materials[material].delta else { return DVec3::ZERO };
        let mut f = [0.0f32; 3];
        d.eval_lanes(x, &LANES, &mut f);
        counters.shading.per_wavelength_evaluations += 3;
        DVec3::new(f[0] as f64, f[1] as f64, f[2] as f64)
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
