//! The spectral estimator: one value per render, one variant per spectral mode, answering for a
//! shading point the XYZ one light contributes (with unit geometric factor: the caller
//! multiplies by `scale · cosθ_i · f_att`) and the ambient XYZ. It is built from the scene and
//! its [`Plan`]; the integrator and the flat/Gouraud caches only call it.
//!
//! * [`Estimator::Exact`] (`auto`): per declared term the plan's precomputed XYZ constant,
//!   XYZ(x) table or K-node rule (`docs/architecture.md`, "The plan"); exact with respect to
//!   `grid:1` up to the plan's stated tolerances, and no spectral noise;
//! * [`Estimator::PerWavelength`] (`grid:Δ`, `quadrature:K`, `hero:N`, `visible:N`): the BRDF at
//!   every node of the mode's rule, or at the sample's Monte Carlo wavelengths;
//! * [`Estimator::Rgb`] (`rgb`, `rgb:point`): three lanes in Mitsuba 3 `scalar_rgb` conventions,
//!   for comparison ([`super::rgb`]).
//!
//! Adding a spectral mode is a variant here with its impl, and its description in the plan.

use glam::{DVec3, Vec3};

use super::integrator::LitLight;
use super::rgb::RgbData;
use super::sampler::{dim, hash, uniform};
use super::spectral::{LambdaRules, McLambdas, Scratch};
use super::stats::{Counters, Stats};
use std::sync::Arc;

use crate::brdf::{Brdf, ScalarSpectral};
use crate::error::{Error, InputError};
use crate::plan::precompute::TermData;
use crate::plan::table::XyzTable;
use crate::plan::{Plan, Precompute, Precomputed};
use crate::scene::{Scene, SpectralMode};
use crate::spectrum::sampling::stratified_u;
use crate::spectrum::{QuadratureRule, Spectrum};

/// One (shading point, light) pair to estimate: the material, the lit light (its index and ω_i
/// in the shading frame) and ω_o in the same frame.
#[derive(Clone, Copy, Debug)]
pub struct LightQuery<'a> {
    /// Index of the material at the shading point.
    pub material: usize,
    /// Its BRDF (the plan's instance).
    pub brdf: &'a dyn Brdf,
    /// The light, with ω_i in the shading frame.
    pub light: &'a LitLight,
    /// ω_o in the shading frame.
    pub wo: Vec3,
    /// The texture lookups at the shading point (`None`: an untextured material).
    pub texture: Option<&'a super::texturing::TexturePoint>,
}

/// The wavelengths one pixel sample carries. Built once per sample on the stack and passed by
/// reference (boxing the large variant would allocate per sample).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum Wavelengths {
    /// The estimator integrates wavelength deterministically (precomputed data or fixed rules).
    Fixed,
    /// Monte Carlo wavelengths drawn for this sample.
    Sampled(McLambdas),
}

/// `auto`: the plan's precomputed data.
#[derive(Debug)]
pub struct Exact {
    /// Light index → the plan's light-shape index.
    light_shape: Vec<usize>,
    pre: Precomputed,
    /// Per material with textures: the per-texel XYZ of its textured term spectra.
    texels: Vec<Option<crate::texture::exact::TexelXyz>>,
    /// The rgb → XYZ tables, one per light shape (option (b) of `docs/textures.md`; `None`:
    /// option (a)).
    luts: Option<Arc<Vec<crate::texture::lut::RgbXyzLut>>>,
}

/// The per-wavelength modes.
#[derive(Debug)]
pub struct PerWavelength {
    rules: LambdaRules,
    /// Per material: the ambient XYZ `Σ k_a L_a cmf / Σȳ` under a deterministic rule.
    ambient_xyz: Vec<Option<DVec3>>,
    /// Per material: k_a·L_a as one spectrum (Monte Carlo ambient).
    ambient_spectrum: Vec<Option<Spectrum>>,
    /// Per material: ρ_s(x, λ) of its mirror delta lobe, if it has one.
    deltas: Vec<Option<Arc<dyn ScalarSpectral>>>,
}

/// One value per spectral mode (see the module doc).
#[derive(Debug)]
pub enum Estimator {
    /// `auto`: the plan's precomputed data.
    Exact(Exact),
    /// The grid, quadrature and Monte Carlo modes: every lane per wavelength.
    PerWavelength(PerWavelength),
    /// The `rgb` comparison modes.
    Rgb(RgbData),
}

impl Estimator {
    /// The estimator of `plan`'s mode for `scene`.
    pub fn new(scene: &Scene, plan: &Plan) -> Result<Estimator, Error> {
        if let Some(rgb) = &plan.rgb {
            return Ok(Estimator::Rgb(RgbData::new(scene, rgb).map_err(|e| input(scene, e))?));
        }
        Ok(match plan.mode {
            SpectralMode::Auto => {
                let (texels, luts) = texel_xyz(scene, plan);
                Estimator::Exact(Exact {
                    light_shape: plan.light_shape.clone(),
                    pre: Precomputed::new(plan, scene)?,
                    texels,
                    luts,
                })
            }
            mode => {
                Estimator::PerWavelength(PerWavelength::new(scene, plan, mode).map_err(|e| input(scene, e))?)
            }
        })
    }

    /// The exact (`auto`) estimator of `scene`, with its own plan: what flat faces and Gouraud
    /// vertices use under a Monte Carlo mode (their cached values must not carry noise).
    /// `plan` is the scene's own plan, whose BRDF instances it shares.
    pub fn exact_for(scene: &Scene, plan: &Plan) -> Result<Estimator, Error> {
        Estimator::new(scene, &Plan::with_brdfs(scene, SpectralMode::Auto, plan.brdfs.clone()))
    }

    /// The exact (`auto`) estimator, which shades a packet's lit lights together
    /// ([`Exact::shade_lanes`]); `None` in the other modes.
    #[inline]
    pub(super) fn exact(&self) -> Option<&Exact> {
        match self {
            Estimator::Exact(e) => Some(e),
            _ => None,
        }
    }

    /// Whether the estimator draws wavelengths per sample.
    #[inline]
    pub fn is_monte_carlo(&self) -> bool {
        matches!(self, Estimator::PerWavelength(PerWavelength { rules: LambdaRules::MonteCarlo { .. }, .. }))
    }

    /// The wavelengths of sample `s` of the pixel keyed `key`: one CDF-space point per cell of
    /// width 1/(N·spp) over the pixel's samples (`spectrum::sampling::stratified_u`).
    #[inline]
    pub fn wavelengths(&self, scene: &Scene, key: u64, s: u32, spp: u32) -> Wavelengths {
        if !self.is_monte_carlo() {
            return Wavelengths::Fixed;
        }
        self.drawn_wavelengths(scene, key, s, spp)
    }

    /// [`Estimator::wavelengths`] of a Monte Carlo mode.
    fn drawn_wavelengths(&self, scene: &Scene, key: u64, s: u32, spp: u32) -> Wavelengths {
        let Estimator::PerWavelength(PerWavelength {
            rules: LambdaRules::MonteCarlo { strategy, n, .. },
            ..
        }) = self
        else {
            return Wavelengths::Fixed;
        };
        let seed = scene.settings.seed;
        let perm_key = hash(seed, key, 0, dim::WAVELENGTH);
        let xi = uniform(seed, key, s, dim::WAVELENGTH_JITTER);
        let u = stratified_u(s, spp, *n, perm_key, xi);
        Wavelengths::Sampled(McLambdas::new(*strategy, *n, u, scene.settings.observer))
    }

    /// XYZ of one lit light with unit geometric factor.
    pub fn light_xyz(
        &self,
        scene: &Scene,
        q: LightQuery,
        wl: &Wavelengths,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let mat = &scene.materials[q.material];
        let brdf = match q.texture.and_then(|t| t.brdf.as_deref()) {
            Some(b) => b,
            None => q.brdf,
        };
        let textures = mat.textures.as_deref();
        match self {
            // a textured scalar: its texel instances' values, blended
            Estimator::Exact(e) if q.texture.is_some_and(|t| !t.parts.is_empty()) => {
                let parts = &q.texture.unwrap().parts;
                let f = &mut scratch.f;
                parts.iter().map(|(w, b)| e.shade(b.as_ref(), q, textures, f, counters) * *w as f64).sum()
            }
            Estimator::Exact(e) => e.shade(brdf, q, textures, &mut scratch.f, counters),
            Estimator::PerWavelength(p) => {
                let mc = match wl {
                    Wavelengths::Sampled(mc) => Some(mc),
                    Wavelengths::Fixed => None,
                };
                p.rules.shade(brdf, q.light, q.wo, mc, scratch, counters)
            }
            Estimator::Rgb(rgb) => rgb.to_film(rgb.light(q.material, q.light, q.wo, counters)),
        }
    }

    /// XYZ of `ρ_s(x, λ)·S_norm(λ)` for the mirror delta lobe of `material` at x = cosθ_o and
    /// the shape of `light`: the spike's radiance once multiplied by `scale/(π r²)` (the
    /// radiance of a sphere of intensity I = scale·S_norm and radius r). The caller has checked
    /// that the mirror ray meets the light's sphere; counted in `shading.specular_spikes`.
    pub fn spike_xyz(
        &self,
        material: usize,
        light: usize,
        x: f32,
        wl: &Wavelengths,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        counters.shading.specular_spikes += 1;
        match self {
            Estimator::Exact(e) => match &e.pre.spikes[material][e.light_shape[light]] {
                Some(t) => {
                    let v = t.lookup(x);
                    DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)
                }
                None => DVec3::ZERO,
            },
            Estimator::PerWavelength(p) => match &p.deltas[material] {
                Some(d) => {
                    let mc = match wl {
                        Wavelengths::Sampled(mc) => Some(mc),
                        Wavelengths::Fixed => None,
                    };
                    p.rules.spike(d.as_ref(), light, x, mc, scratch, counters)
                }
                None => DVec3::ZERO,
            },
            Estimator::Rgb(rgb) => rgb.to_film(rgb.spike(material, light, x, counters)),
        }
    }

    /// The ambient XYZ k_a·L_a of `material` (0, counted as skipped, when there is none).
    #[inline]
    pub fn ambient(&self, material: usize, wl: &Wavelengths, counters: &mut Counters) -> DVec3 {
        let v = match self {
            Estimator::Exact(e) => e.pre.ambient[material],
            _ => self.ambient_per_mode(material, wl),
        };
        v.unwrap_or_else(|| {
            counters.skipped_ambient += 1;
            DVec3::ZERO
        })
    }

    /// [`Estimator::ambient`] of the per-wavelength and rgb modes (`None`: no ambient term).
    fn ambient_per_mode(&self, material: usize, wl: &Wavelengths) -> Option<DVec3> {
        match self {
            Estimator::Exact(e) => e.pre.ambient[material],
            Estimator::PerWavelength(p) => match (p.ambient_xyz[material], wl, &p.ambient_spectrum[material])
            {
                (Some(a), _, _) => Some(a),
                (None, Wavelengths::Sampled(mc), Some(a)) => Some(mc.integrate(a)),
                _ => None,
            },
            Estimator::Rgb(rgb) => rgb.ambient(material).map(|a| rgb.to_film(a)),
        }
    }

    /// What building the estimator cost (`precompute.*`), and for rgb the mode line and D65.
    pub fn add_precompute_stats(&self, stats: &mut Stats) {
        match self {
            Estimator::Exact(e) => {
                stats.precompute += e.pre.stats;
                for t in e.texels.iter().flatten() {
                    stats.texture.texels_precomputed += t.texels();
                    stats.texture.bytes += t.bytes();
                    stats.texture.lut_bytes += t.lut_texel_bytes();
                }
                for l in e.luts.iter().flat_map(|l| l.iter()) {
                    stats.texture.lut_tables += 1;
                    stats.texture.lut_bytes += l.bytes() as u64;
                }
            }
            Estimator::PerWavelength(p) => {
                let (tables, nodes) = p.rules.precompute_counts();
                stats.precompute +=
                    Precompute { tables, nodes, bytes: nodes * 32, per_wavelength_evaluations: 0 };
            }
            Estimator::Rgb(r) => {
                stats.precompute += Precompute {
                    tables: r.reductions,
                    nodes: 0,
                    bytes: r.reductions * 24,
                    per_wavelength_evaluations: r.reduction_evaluations,
                };
                if !r.point && !stats.tables_loaded.iter().any(|t| t == "D65") {
                    stats.tables_loaded.push("D65".to_string());
                }
            }
        }
    }
}

/// Per-texel XYZ and rgb → XYZ tables of the texture's exactness option.
type TexelData =
    (Vec<Option<crate::texture::exact::TexelXyz>>, Option<Arc<Vec<crate::texture::lut::RgbXyzLut>>>);

/// The per-texel XYZ of every textured material under the plan's light shapes, and the rgb →
/// XYZ tables when the plan chose them (empty without textures: no texture work).
fn texel_xyz(scene: &Scene, plan: &Plan) -> TexelData {
    if scene.materials.iter().all(|m| m.textures.is_none()) {
        return (Vec::new(), None);
    }
    let shapes: Vec<&[f64]> =
        plan.shapes.iter().map(|s| scene.lights[s.lights[0]].shape.values_1nm.as_slice()).collect();
    let luts = plan.texture_lut.as_ref().map(|_| {
        use crate::texture::lut::{LAYOUT, RgbXyzLut};
        Arc::new(shapes.iter().map(|s| RgbXyzLut::new(LAYOUT, s, plan.observer)).collect::<Vec<_>>())
    });
    let texels = scene
        .materials
        .iter()
        .map(|m| {
            m.textures
                .as_ref()
                .map(|t| crate::texture::exact::TexelXyz::new(t, &shapes, plan.observer, luts.as_ref()))
        })
        .collect();
    (texels, luts)
}

/// An input error located in the scene file.
fn input(scene: &Scene, e: InputError) -> Error {
    Error::Input(e.in_file(scene.source.clone()))
}

impl PerWavelength {
    fn new(scene: &Scene, plan: &Plan, mode: SpectralMode) -> Result<PerWavelength, InputError> {
        let observer = scene.settings.observer;
        let rules = LambdaRules::new(mode, &scene.lights, observer)?;
        let amb_rule = match &scene.ambient {
            Some(a) => mode.node_rule(observer, &a.radiance).transpose()?,
            None => None,
        };
        let mut ambient_xyz = Vec::new();
        let mut ambient_spectrum = Vec::new();
        for (m, brdf) in scene.materials.iter().zip(&plan.brdfs) {
            let ka = scene.ambient.as_ref().and(m.ambient_coefficient(brdf.as_ref()));
            ambient_xyz.push(match (&amb_rule, &ka) {
                (Some(r), Some(ka)) => Some(r.apply(|l| ka.eval(l))),
                _ => None,
            });
            ambient_spectrum.push(match (&scene.ambient, ka) {
                (Some(a), Some(ka)) => Some(Spectrum::Product(Arc::new(ka), Arc::new(a.radiance.clone()))),
                _ => None,
            });
        }
        let deltas = plan.brdfs.iter().map(|b| b.specular_delta()).collect();
        Ok(PerWavelength { rules, ambient_xyz, ambient_spectrum, deltas })
    }
}

impl Exact {
    /// [`Exact::shade`] of up to [`LANES`](crate::brdf::LANES) queries of one material without
    /// texture lookups (ω_i `wi[i]` from light `lights[i]`, ω_o `wo[i]`), their term weights from
    /// one [`Brdf::term_weights_lanes`] call: `out[i]` has the bits `shade` gives query `i`
    /// (the same terms in the same order), and the counters count each query as `shade` does.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn shade_lanes(
        &self,
        brdf: &dyn Brdf,
        material: usize,
        (wi, wo): (&[Vec3], &[Vec3]),
        lights: &[usize],
        out: &mut [DVec3],
        scratch: &mut Vec<f32>,
        counters: &mut Counters,
    ) {
        use crate::brdf::{LANES, MAX_TERMS, TermWeight};
        let terms = &self.pre.terms[material];
        let mut w = [[TermWeight::default(); LANES]; MAX_TERMS];
        let n = wi.len().min(LANES);
        brdf.term_weights_lanes(&wi[..n], &wo[..n], &mut w[..terms.len()]);
        counters.shading.brdf_evaluations += n as u64;
        let mut shape = [0; LANES];
        for i in 0..n {
            shape[i] = self.light_shape[lights[i]];
        }
        let out = &mut out[..n];
        out.fill(DVec3::ZERO);
        // term by term, each pair's sum in the order of `shade`
        for (t, data) in terms.iter().enumerate() {
            let w = &w[t];
            match data {
                TermData::Xyz(v) => {
                    for i in 0..n {
                        if w[i].geometric != 0.0 {
                            out[i] += v[shape[i]] * w[i].geometric as f64;
                        }
                    }
                }
                TermData::Table(tabs) => {
                    for i in 0..n {
                        if w[i].geometric != 0.0 {
                            out[i] += table_xyz(&tabs[shape[i]], w[i]);
                        }
                    }
                }
                TermData::Rule(rules) => {
                    for i in 0..n {
                        let rule = &rules[shape[i]];
                        add_rule(&mut out[i], rule, (brdf, t, wi[i], wo[i]), scratch, counters);
                    }
                }
            }
        }
    }

    /// XYZ of `f_r(ω_i, ω_o) × S_norm` for the query's material and its light's shape with unit
    /// geometric factor, from the declared terms and the plan's precomputed data.
    #[inline]
    fn shade(
        &self,
        brdf: &dyn Brdf,
        q: LightQuery,
        textures: Option<&crate::texture::MaterialTextures>,
        scratch: &mut Vec<f32>,
        counters: &mut Counters,
    ) -> DVec3 {
        let (wi, wo, shape) = (q.light.wi_l, q.wo, self.light_shape[q.light.light]);
        counters.shading.brdf_evaluations += 1;
        let terms = &self.pre.terms[q.material];
        // a term whose spectrum is a texture: Σ_k w_k XYZ_k (`texture::exact`)
        let texel = |t: usize| match (textures, q.texture) {
            (Some(mt), Some(tp)) => match mt.links[t] {
                crate::texture::TermLink::Texel(k) => {
                    self.texels[q.material].as_ref().map(|x| x.blend(k, shape, &tp.taps.taps[k]))
                }
                crate::texture::TermLink::Fixed => None,
            },
            _ => None,
        };
        let mut acc = DVec3::ZERO;
        brdf.walk_terms(wi, wo, |t, _, w| match &terms[t] {
            TermData::Xyz(v) => {
                if w.geometric != 0.0 {
                    acc += texel(t).unwrap_or(v[shape]) * w.geometric as f64;
                }
            }
            TermData::Table(tabs) => {
                if w.geometric != 0.0 {
                    acc += table_xyz(&tabs[shape], w);
                }
            }
            TermData::Rule(rules) => add_rule(&mut acc, &rules[shape], (brdf, t, wi, wo), scratch, counters),
        });
        acc
    }
}

/// An XYZ(x) table term's value at weight `w`: `XYZ(w.x) · w.geometric`.
#[inline(always)]
fn table_xyz(table: &XyzTable, w: crate::brdf::TermWeight) -> DVec3 {
    let x = table.lookup(w.x);
    DVec3::new(x[0] as f64, x[1] as f64, x[2] as f64) * w.geometric as f64
}

/// A λ-inside term under its K-node rule, added node by node to `acc`: the BRDF's term `t` at
/// the rule's wavelengths times the rule's XYZ weights (counted per wavelength).
#[inline(always)]
fn add_rule(
    acc: &mut DVec3,
    (rule, lanes): &(Arc<QuadratureRule>, Vec<f32>),
    (brdf, t, wi, wo): (&dyn Brdf, usize, Vec3, Vec3),
    scratch: &mut Vec<f32>,
    counters: &mut Counters,
) {
    scratch.resize(lanes.len(), 0.0);
    brdf.eval_term_lanes(t, wi, wo, lanes, scratch);
    counters.shading.per_wavelength_evaluations += lanes.len() as u64;
    for (k, f) in scratch.iter().enumerate() {
        *acc += rule.weights[k] * *f as f64;
    }
}
