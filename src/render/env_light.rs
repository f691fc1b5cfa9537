//! An environment map at render time: what the camera sees of it, its direction sampler
//! ([`super::env_distribution`]) and the XYZ a sampled direction contributes, in every spectral
//! mode, with `L(λ, ω) = scale × S_norm(λ) × S̄(λ, ω) f̄(ω)` ([`crate::scene::envmap`]):
//!
//! * `auto`, per declared BRDF term (`docs/scene-format.md`, "Environment maps"):
//!   - **separable** `ρ(λ) × g`: per texel the 1 nm sum `X_k = Σ ρ S_k S_norm c̄/Σȳ`; a sample
//!     reads `g · f̄ · Σ_k w_k X_k` over its four corners, exact;
//!   - **one scalar** `F(x, λ) × g` (conductor Fresnel): the map's reduced spectral basis and one
//!     XYZ(x) table per basis vector ([`crate::plan::env_basis`]), exact to a stated bound;
//!   - **λ inside the lobe**: the plan's K-node rule for `S_norm`, the term evaluated at its
//!     nodes times `S̄(λ_j) f̄` there (deterministic; the sigmoid S̄ is smooth in λ);
//! * `grid:Δ`, `quadrature:K`: the mode's rule for `S_norm`, times `S̄ f̄` at its nodes;
//! * `hero:N`, `visible:N`: the sample's wavelengths, times `S̄ f̄` there;
//! * `rgb`, `rgb:point`: Mitsuba 3's RGB variants: the bilinear blend of the texels' linear sRGB
//!   times the map's `scale` (no spectrum, no white point), times the BRDF's three lanes.
//!
//! What the camera sees is the exact XYZ of the radiance (`f̄ Σ_k w_k XYZ[S_k S_norm]` × scale)
//! in the spectral modes, the blended RGB in the rgb modes.
//!
//! A material's mirror delta lobe ρ_s(x, λ) (a smooth conductor's Fresnel term, x = cosθ_o)
//! that reflects the map along m sees `ρ_s(x, λ) L(λ, m)` (`render::mirror`), integrated over λ
//! as a one-scalar term is: `auto` reads one XYZ(x) table per basis vector of ρ_s
//! ([`crate::plan::env_basis`], the same basis and bound as the Fresnel terms), the other modes
//! evaluate ρ_s at their nodes or wavelengths, the rgb modes at their three lanes × the blended
//! texel RGB. The lookup at m is the same bilinear lattice lookup as the light samples'.

use std::sync::Arc;

use glam::{DMat3, DVec3, Vec3};

use super::direct::ShadingPoint;
use super::env_distribution::EnvDistribution;
use super::estimator::{Estimator, Wavelengths};
use super::spectral::Scratch;
use super::stats::Counters;
use crate::brdf::{Brdf, ScalarSpectral, SpectralFactor};
use crate::colour::Observer;
use crate::error::{Error, InputError};
use crate::plan::env_basis::{BasisTables, MAX_BASIS, SpectralBasis};
use crate::plan::{Plan, Precompute, TermHow};
use crate::scene::envmap::{EnvLookup, EnvMap};
use crate::scene::{Scene, SpectralMode};
use crate::spectrum::quadrature::QuadratureRule;
use crate::spectrum::{LAMBDA_MIN, N_1NM};

/// How one term of one material is integrated over λ under the map (`auto`).
#[derive(Debug)]
enum EnvTerm {
    /// Per-texel XYZ of the separable spectrum × S_k × S_norm.
    Texel(Vec<DVec3>),
    /// The basis tables of the term's scalar factor.
    Basis(BasisTables),
    /// The plan's rule for S_norm, with its nodes as f32 lanes.
    Rule(Arc<QuadratureRule>, Vec<f32>),
}

/// The wavelength integral of the render's mode.
#[derive(Debug)]
enum EnvShade {
    /// `auto`: per material, per term, and per material the basis tables of its mirror delta
    /// lobe (`None`: it has none).
    Exact { terms: Vec<Vec<EnvTerm>>, basis: Option<Arc<SpectralBasis>>, mirrors: Vec<Option<BasisTables>> },
    /// `grid:Δ` and `quadrature:K`.
    Rule(Arc<QuadratureRule>, Vec<f32>),
    /// `hero:N` and `visible:N`.
    MonteCarlo,
    /// `rgb`, `rgb:point`.
    Rgb,
}

/// One environment map light at render time.
#[derive(Debug)]
pub struct EnvLight {
    /// The map.
    pub map: Arc<EnvMap>,
    /// The light's `scale` (spectral modes) or the map's `scale` (rgb modes).
    scale: f64,
    /// Per texel, `XYZ[S_k S_norm]` (the 1 nm sum, texel factor f = 1).
    xyz1: Vec<DVec3>,
    /// The direction sampler (`None`: a black map, never sampled).
    dist: Option<EnvDistribution>,
    shade: EnvShade,
    /// What building this cost.
    pub stats: Precompute,
    /// XYZ → film for the rgb modes' camera.
    rgb_to_xyz: DMat3,
    /// The light's normalised spectrum shape S_norm (the Monte Carlo modes' mirror).
    shape: Arc<crate::scene::light::LightShape>,
    /// Per material, ρ_s(x, λ) of its mirror delta lobe where the plan renders it.
    deltas: Vec<Option<Arc<dyn ScalarSpectral>>>,
}

/// `Σ_j w_j f_j L(λ_j, l)` over a quadrature rule's nodes: the rule's weights carry the light
/// shape and the observer, `f` holds the BRDF (or mirror reflectance) at each node.
fn rule_sum(rule: &QuadratureRule, f: &[f32], map: &EnvMap, l: &EnvLookup) -> DVec3 {
    debug_assert_eq!(f.len(), rule.nodes.len());
    (0..f.len()).map(|j| rule.weights[j] * (f[j] as f64 * map.spectrum(l, rule.nodes[j]))).sum()
}

/// The Monte Carlo estimate `Σ_j w_j f_j S_norm(λ_j) L(λ_j, l)` over the sampled wavelengths.
fn mc_sum(
    mc: &super::spectral::McLambdas,
    f: &[f32],
    shape: &crate::spectrum::Spectrum,
    map: &EnvMap,
    l: &EnvLookup,
) -> DVec3 {
    (0..mc.n)
        .map(|j| {
            let lam = mc.lambda[j] as f64;
            mc.w[j] * (f[j] as f64 * shape.eval(lam) * map.spectrum(l, lam))
        })
        .sum()
}

/// `Σ_λ g(λ) S_k(λ) S_norm(λ) c̄(λ)/Σȳ` for every texel (`g = 1`: the texel XYZ).
fn texel_xyz(map: &EnvMap, shape: &[f64], observer: Observer, g: &[f64]) -> Vec<DVec3> {
    let cmf = observer.cmf();
    let bw: Vec<DVec3> = (0..N_1NM).map(|i| cmf.xyz[i] * (shape[i] * g[i] / cmf.y_sum)).collect();
    map.texels
        .iter()
        .enumerate()
        .map(|(k, t)| {
            if map.is_black(k) {
                return DVec3::ZERO;
            }
            (0..N_1NM).map(|i| bw[i] * t.poly.eval(LAMBDA_MIN + i as f64)).sum()
        })
        .collect()
}

impl EnvLight {
    /// The map light `li` of `scene` for `plan`'s spectral mode.
    pub fn new(scene: &Scene, li: usize, plan: &Plan) -> Result<EnvLight, Error> {
        let light = &scene.lights[li];
        let map =
            light.envmap.clone().ok_or_else(|| Error::Internal("an envmap light without a map".into()))?;
        let observer = plan.observer;
        let shape = &light.shape.values_1nm;
        let input = |e: InputError| Error::Input(e.in_file(scene.source.clone()));
        let ones = vec![1.0; N_1NM];
        let xyz1 = texel_xyz(&map, shape, observer, &ones);
        let n = map.texels.len() as u64;
        let mut stats =
            Precompute { tables: 1, nodes: 0, bytes: 24 * n, per_wavelength_evaluations: n * N_1NM as u64 };
        let lum: Vec<f64> = (0..map.texels.len()).map(|k| xyz1[k].y * map.texels[k].f).collect();
        let dist = EnvDistribution::new(&map, &lum);
        stats.bytes += dist.as_ref().map_or(0, |d| d.bytes()) as u64;
        let shade = if plan.rgb.is_some() {
            EnvShade::Rgb
        } else {
            match plan.mode {
                SpectralMode::Auto => exact(scene, plan, &map, shape, &mut stats)?,
                mode => match mode.node_rule(observer, &light.shape.spectrum) {
                    Some(r) => {
                        let r = r.map_err(input)?;
                        let lanes = r.nodes.iter().map(|&l| l as f32).collect();
                        EnvShade::Rule(Arc::new(r), lanes)
                    }
                    None => EnvShade::MonteCarlo,
                },
            }
        };
        let scale = if plan.rgb.is_some() { map.scale } else { light.scale };
        let rgb_to_xyz = crate::colour::srgb::XYZ_TO_SRGB.inverse();
        let deltas = mirror_deltas(plan);
        Ok(EnvLight { map, scale, xyz1, dist, shade, stats, rgb_to_xyz, shape: light.shape.clone(), deltas })
    }

    /// What a camera ray travelling along unit `d` sees (film XYZ).
    pub fn emission(&self, d: DVec3) -> DVec3 {
        let l = self.map.lookup(d);
        match self.shade {
            EnvShade::Rgb => self.rgb_to_xyz * (self.map.rgb(&l) * self.scale),
            _ => self.corner_sum(&self.xyz1, &l) * (l.f * self.scale),
        }
    }

    /// `Σ_k w_k v_k` over the lookup's corners.
    #[inline]
    fn corner_sum(&self, v: &[DVec3], l: &EnvLookup) -> DVec3 {
        (0..4).map(|k| v[l.idx[k] as usize] * l.w[k]).sum()
    }

    /// A direction toward the map and its solid-angle pdf (`None`: black map, or a pole).
    pub fn sample(&self, xi: (f64, f64)) -> Option<(DVec3, f64)> {
        self.dist.as_ref()?.sample(&self.map, xi)
    }

    /// The solid-angle pdf [`Self::sample`] has at unit `wi`.
    pub fn pdf(&self, wi: DVec3) -> f64 {
        self.dist.as_ref().map_or(0.0, |d| d.pdf(&self.map, wi))
    }

    /// XYZ of `f_r(ω_i, ω_o) L(λ, ω_i)` at `pt`, ω_i = `wi_l` (shading frame) with world
    /// direction `wi`: the contribution once multiplied by `cosθ_i × MIS weight / pdf`.
    pub fn xyz(
        &self,
        estimator: &Estimator,
        pt: &ShadingPoint,
        (wi, wi_l): (DVec3, Vec3),
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let ShadingPoint { wo_l, material, brdf, wl, .. } = *pt;
        let l = self.map.lookup(wi);
        if !(l.f > 0.0) {
            return DVec3::ZERO;
        }
        counters.shading.brdf_evaluations += 1;
        let map = &self.map;
        let xyz = match (&self.shade, wl) {
            (EnvShade::Exact { terms, basis, .. }, _) => {
                let f = BrdfAt { brdf, wi_l, wo_l };
                self.exact_xyz(&terms[material], basis.as_deref(), &l, f, scratch, counters)
            }
            (EnvShade::Rule(rule, lanes), _) => {
                scratch.f.resize(lanes.len(), 0.0);
                brdf.eval_lanes(wi_l, wo_l, lanes, &mut scratch.f);
                counters.shading.per_wavelength_evaluations += lanes.len() as u64;
                rule_sum(rule, &scratch.f, map, &l)
            }
            (EnvShade::MonteCarlo, Wavelengths::Sampled(mc)) => {
                let n = mc.n;
                scratch.f.resize(n, 0.0);
                brdf.eval_lanes(wi_l, wo_l, &mc.lambda[..n], &mut scratch.f);
                counters.shading.per_wavelength_evaluations += n as u64;
                mc_sum(mc, &scratch.f, &self.shape.spectrum, map, &l)
            }
            (EnvShade::MonteCarlo, Wavelengths::Fixed) => DVec3::ZERO,
            (EnvShade::Rgb, _) => {
                let Estimator::Rgb(rgb) = estimator else { return DVec3::ZERO };
                let (_, eval) = rgb.material_brdf(material);
                let f = eval(wi_l, wo_l);
                counters.shading.per_wavelength_evaluations += 3;
                let c = map.rgb(&l);
                return rgb.to_film(
                    DVec3::new(f[0] as f64 * c.x, f[1] as f64 * c.y, f[2] as f64 * c.z) * self.scale,
                );
            }
        };
        xyz * self.scale
    }
}

impl EnvLight {
    /// `auto`'s XYZ of `f_r L` at the lookup `l` (before the light's scale): per declared term
    /// of the material (`terms`), the texel sum, the basis tables (of `basis`) or the rule.
    fn exact_xyz(
        &self,
        terms: &[EnvTerm],
        basis: Option<&SpectralBasis>,
        l: &EnvLookup,
        BrdfAt { brdf, wi_l, wo_l }: BrdfAt,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let mut c = [0.0f64; MAX_BASIS];
        let c = match basis {
            Some(b) => {
                b.coefficients(l, &mut c[..b.len()]);
                &c[..b.len()]
            }
            None => &c[..0],
        };
        let mut acc = DVec3::ZERO;
        brdf.walk_terms(wi_l, wo_l, |t, _, w| match &terms[t] {
            EnvTerm::Texel(x) if w.geometric != 0.0 => {
                acc += self.corner_sum(x, l) * (l.f * w.geometric as f64)
            }
            EnvTerm::Basis(tab) if w.geometric != 0.0 => acc += tab.xyz(w.x, c) * (l.f * w.geometric as f64),
            EnvTerm::Rule(rule, lanes) => {
                scratch.f.resize(lanes.len(), 0.0);
                brdf.eval_term_lanes(t, wi_l, wo_l, lanes, &mut scratch.f);
                counters.shading.per_wavelength_evaluations += lanes.len() as u64;
                for (j, f) in scratch.f.iter().enumerate() {
                    acc += rule.weights[j] * (*f as f64 * self.map.spectrum(l, rule.nodes[j]));
                }
            }
            _ => {}
        });
        acc
    }
}

/// A material's BRDF at one pair of directions (ω_i, ω_o) in the shading frame.
#[derive(Clone, Copy)]
struct BrdfAt<'a> {
    brdf: &'a dyn Brdf,
    wi_l: Vec3,
    wo_l: Vec3,
}

impl EnvLight {
    /// XYZ of `ρ_s(x, λ) L(λ, m)` for the mirror delta lobe of `material` at x = cosθ_o, where
    /// the mirror ray leaves the scene along the unit world direction `m` (module doc). No pdf
    /// and no MIS weight: the delta's integral against the incident radiance.
    pub fn mirror_xyz(
        &self,
        estimator: &Estimator,
        (material, m, x): (usize, DVec3, f32),
        wl: &Wavelengths,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let l = self.map.lookup(m);
        let Some(delta) = self.deltas.get(material).and_then(|d| d.as_ref()) else { return DVec3::ZERO };
        if !(l.f > 0.0) {
            return DVec3::ZERO;
        }
        counters.shading.specular_spikes += 1;
        let map = &self.map;
        let mut lanes_at = |lambda: &[f32], f: &mut Vec<f32>| {
            f.resize(lambda.len(), 0.0);
            delta.eval_lanes(x, lambda, f);
            counters.shading.per_wavelength_evaluations += lambda.len() as u64;
        };
        let xyz = match (&self.shade, wl) {
            (EnvShade::Exact { basis: Some(b), mirrors, .. }, _) => {
                let Some(tab) = &mirrors[material] else { return DVec3::ZERO };
                let mut c = [0.0f64; MAX_BASIS];
                b.coefficients(&l, &mut c[..b.len()]);
                tab.xyz(x, &c[..b.len()]) * l.f
            }
            (EnvShade::Exact { basis: None, .. }, _) => DVec3::ZERO,
            (EnvShade::Rule(rule, lanes), _) => {
                lanes_at(lanes, &mut scratch.f);
                rule_sum(rule, &scratch.f, map, &l)
            }
            (EnvShade::MonteCarlo, Wavelengths::Sampled(mc)) => {
                lanes_at(&mc.lambda[..mc.n], &mut scratch.f);
                mc_sum(mc, &scratch.f, &self.shape.spectrum, map, &l)
            }
            (EnvShade::MonteCarlo, Wavelengths::Fixed) => DVec3::ZERO,
            (EnvShade::Rgb, _) => {
                let Estimator::Rgb(rgb) = estimator else { return DVec3::ZERO };
                let f = rgb.delta_lanes(material, x, counters);
                return rgb.to_film(f * map.rgb(&l) * self.scale);
            }
        };
        xyz * self.scale
    }
}

/// The `auto` data: per material, per term (module doc).
fn exact(
    scene: &Scene,
    plan: &Plan,
    map: &Arc<EnvMap>,
    shape: &[f64],
    stats: &mut Precompute,
) -> Result<EnvShade, Error> {
    let observer = plan.observer;
    let n = map.texels.len() as u64;
    let deltas = mirror_deltas(plan);
    let needs_basis = deltas.iter().any(Option::is_some)
        || plan.materials.iter().any(|m| m.terms.iter().any(|t| t.how == TermHow::Table));
    let basis =
        needs_basis.then(|| Arc::new(SpectralBasis::build(map, shape, observer, plan.table_tolerance)));
    if let Some(b) = &basis {
        stats.tables += 1;
        stats.bytes += b.bytes() as u64;
    }
    let shape_spectrum = scene.lights.iter().find(|l| l.envmap.as_ref().is_some_and(|m| Arc::ptr_eq(m, map)));
    let shape_spectrum =
        &shape_spectrum.ok_or_else(|| Error::Internal("envmap light missing".into()))?.shape.spectrum;
    let mut terms = Vec::new();
    for (mi, mp) in plan.materials.iter().enumerate() {
        let brdf = &plan.brdfs[mi];
        let mut mt = Vec::new();
        for (ti, tp) in mp.terms.iter().enumerate() {
            let data = match (&tp.how, &brdf.terms()[ti].factor) {
                (TermHow::Separable, SpectralFactor::Spectrum(s)) => {
                    let g: Vec<f64> = (0..N_1NM).map(|i| s.eval(LAMBDA_MIN + i as f64)).collect();
                    stats.tables += 1;
                    stats.bytes += 24 * n;
                    stats.per_wavelength_evaluations += n * N_1NM as u64;
                    EnvTerm::Texel(texel_xyz(map, shape, observer, &g))
                }
                (TermHow::Table, SpectralFactor::OfScalar(f)) => {
                    let b = basis.as_ref().ok_or_else(|| Error::Internal("no basis".into()))?;
                    EnvTerm::Basis(basis_tables(f, b, shape, plan, stats))
                }
                (TermHow::Quadrature { k, .. }, SpectralFactor::LambdaInside) => {
                    let r = if *k >= N_1NM {
                        QuadratureRule::grid(1, observer, shape_spectrum)
                    } else {
                        QuadratureRule::build(*k, observer, shape_spectrum)
                    }
                    .map_err(|e| Error::Input(e.in_file(scene.source.clone())))?;
                    stats.tables += 1;
                    stats.nodes += r.nodes.len() as u64;
                    stats.bytes += 32 * r.nodes.len() as u64;
                    let lanes = r.nodes.iter().map(|&l| l as f32).collect();
                    EnvTerm::Rule(Arc::new(r), lanes)
                }
                (how, _) => {
                    return Err(Error::Internal(format!(
                        "plan term {} of {} is {how:?} but the model declares otherwise",
                        tp.name, mp.name
                    )));
                }
            };
            mt.push(data);
        }
        terms.push(mt);
    }
    let mirrors = deltas
        .iter()
        .map(|d| {
            let (d, b) = (d.as_ref()?, basis.as_ref()?);
            Some(basis_tables(d, b, shape, plan, stats))
        })
        .collect();
    Ok(EnvShade::Exact { terms, basis, mirrors })
}

/// The XYZ(x) tables of the scalar spectral function `f` against each vector of `basis` (the
/// map's light shape `shape`; their cost into `stats`).
fn basis_tables(
    f: &Arc<dyn ScalarSpectral>,
    basis: &SpectralBasis,
    shape: &[f64],
    plan: &Plan,
    stats: &mut Precompute,
) -> BasisTables {
    let (t, evals) = BasisTables::build(f, basis, shape, plan.observer, plan.table_tolerance);
    stats.tables += basis.len() as u64;
    stats.nodes += (t.nodes() * basis.len()) as u64;
    stats.bytes += t.bytes() as u64;
    stats.per_wavelength_evaluations += evals;
    t
}

/// Per material, ρ_s of its mirror delta lobe where the plan renders one.
fn mirror_deltas(plan: &Plan) -> Vec<Option<Arc<dyn ScalarSpectral>>> {
    plan.brdfs
        .iter()
        .zip(&plan.materials)
        .map(|(b, mp)| mp.delta.as_ref().filter(|d| d.rendered).and(b.specular_delta()))
        .collect()
}
