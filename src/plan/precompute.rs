//! The precomputed data an `auto` render reads: per (material term, light shape) an XYZ
//! constant, an XYZ(x) table or a quadrature rule; per material the ambient XYZ and, for a
//! mirror delta lobe under lights with a radius, an XYZ(x) table of ρ_s per light shape.
//! Counted in `precompute.*`, never in `shading.per_wavelength_evaluations`. The per-pixel
//! kernel that reads it is the exact estimator (`render::estimator`).

use std::sync::Arc;

use glam::DVec3;

use super::table::XyzTable;
use super::{Plan, TermHow};
use crate::brdf::{ScalarSpectral, SpectralFactor};
use crate::error::{Error, InputError};
use crate::scene::Scene;
use crate::spectrum::quadrature::QuadratureRule;
use crate::spectrum::{LAMBDA_MIN, N_1NM, Spectrum};

/// Work done once per render, before pixels (the `precompute.*` counters of `--stats`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Precompute {
    /// Precomputed XYZ constants and tables.
    pub tables: u64,
    /// Quadrature nodes built.
    pub nodes: u64,
    /// Bytes held by the precomputed tables.
    pub bytes: u64,
    /// Per-wavelength evaluations spent building them.
    pub per_wavelength_evaluations: u64,
}

impl std::ops::AddAssign for Precompute {
    fn add_assign(&mut self, o: Precompute) {
        self.tables += o.tables;
        self.nodes += o.nodes;
        self.bytes += o.bytes;
        self.per_wavelength_evaluations += o.per_wavelength_evaluations;
    }
}

/// What one term needs per light shape.
#[derive(Clone, Debug)]
pub enum TermData {
    /// XYZ per shape.
    Xyz(Vec<DVec3>),
    /// XYZ(x) table per shape.
    Table(Vec<Arc<XyzTable>>),
    /// Rule per shape, with its nodes as f32 lanes.
    Rule(Vec<(Arc<QuadratureRule>, Vec<f32>)>),
}

/// Everything `auto` precomputes.
#[derive(Clone, Debug)]
pub struct Precomputed {
    /// `terms[material][term]`.
    pub terms: Vec<Vec<TermData>>,
    /// Ambient XYZ per material (`None`: no ambient contribution).
    pub ambient: Vec<Option<DVec3>>,
    /// `spikes[material][shape]`: XYZ(x) of ρ_s(x, λ)·S_norm(λ) for a material's mirror delta
    /// lobe, for the light shapes of lights with a radius (`None` elsewhere).
    pub spikes: Vec<Vec<Option<Arc<XyzTable>>>>,
    /// What the precomputation cost (tables, nodes, bytes, evaluations).
    pub stats: Precompute,
}

/// Σ_λ s(λ)·S(λ)·cmf(λ)/Σȳ on the 1 nm grid.
fn xyz_1nm(s: &Spectrum, shape_1nm: &[f64], observer: crate::colour::Observer) -> DVec3 {
    let cmf = observer.cmf();
    let mut acc = DVec3::ZERO;
    for i in 0..N_1NM {
        acc += cmf.xyz[i] * (s.eval(LAMBDA_MIN + i as f64) * shape_1nm[i]);
    }
    acc / cmf.y_sum
}

impl Precomputed {
    /// Build what `plan` asks for (only meaningful for `auto`).
    pub fn new(plan: &Plan, scene: &Scene) -> Result<Precomputed, Error> {
        let shape_values: Vec<&[f64]> =
            plan.shapes.iter().map(|s| scene.lights[s.lights[0]].shape.values_1nm.as_slice()).collect();
        let mut stats = Precompute {
            per_wavelength_evaluations: plan.sweep_per_wavelength_evaluations,
            ..Default::default()
        };
        let mut terms = Vec::new();
        for (mi, mp) in plan.materials.iter().enumerate() {
            let brdf = &plan.brdfs[mi];
            let mut mt = Vec::new();
            for (ti, tp) in mp.terms.iter().enumerate() {
                let term = &brdf.terms()[ti];
                let data = match (&tp.how, &term.factor) {
                    (TermHow::Separable, SpectralFactor::Spectrum(s)) => {
                        stats.tables += shape_values.len() as u64;
                        stats.bytes += 24 * shape_values.len() as u64;
                        stats.per_wavelength_evaluations += (N_1NM * shape_values.len()) as u64;
                        TermData::Xyz(shape_values.iter().map(|v| xyz_1nm(s, v, plan.observer)).collect())
                    }
                    (TermHow::Table, SpectralFactor::OfScalar(f)) => {
                        TermData::Table(xyz_tables(f, &shape_values, plan, &mut stats))
                    }
                    (TermHow::Quadrature { k, .. }, SpectralFactor::LambdaInside) => {
                        rules(*k, plan, scene, &mut stats)?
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
        let ambient = ambient(plan, scene, &mut stats);
        let spikes = spikes(plan, &shape_values, &mut stats);
        Ok(Precomputed { terms, ambient, spikes, stats })
    }
}

/// The XYZ(x) table of `f` under the light shape `shape_1nm` (its cost into `stats`).
fn xyz_table(
    f: &Arc<dyn ScalarSpectral>,
    shape_1nm: &[f64],
    plan: &Plan,
    stats: &mut Precompute,
) -> Arc<XyzTable> {
    let (t, evals) = XyzTable::build(f, shape_1nm, plan.observer, plan.table_tolerance);
    stats.tables += 1;
    stats.bytes += t.bytes() as u64;
    stats.nodes += t.len() as u64;
    stats.per_wavelength_evaluations += evals;
    Arc::new(t)
}

/// [`xyz_table`] for every light shape at once: one evaluation of `f` per node serves every
/// shape's table ([`XyzTable::build_for_shapes`], the same bits as built one by one).
fn xyz_tables(
    f: &Arc<dyn ScalarSpectral>,
    shape_values: &[&[f64]],
    plan: &Plan,
    stats: &mut Precompute,
) -> Vec<Arc<XyzTable>> {
    let (tabs, evals) = XyzTable::build_for_shapes(f, shape_values, plan.observer, plan.table_tolerance);
    stats.per_wavelength_evaluations += evals;
    for t in &tabs {
        stats.tables += 1;
        stats.bytes += t.bytes() as u64;
        stats.nodes += t.len() as u64;
    }
    tabs.into_iter().map(Arc::new).collect()
}

/// A λ-inside term's K-node rule per light shape, with its nodes as f32 lanes (K ≥ the 1 nm
/// count: the 1 nm grid).
fn rules(k: usize, plan: &Plan, scene: &Scene, stats: &mut Precompute) -> Result<TermData, Error> {
    let input = |e: InputError| Error::Input(e.in_file(scene.source.clone()));
    let mut rules = Vec::new();
    for s in &plan.shapes {
        let shape = &scene.lights[s.lights[0]].shape.spectrum;
        let r = if k >= N_1NM {
            QuadratureRule::grid(1, plan.observer, shape).map_err(input)?
        } else {
            QuadratureRule::build(k, plan.observer, shape).map_err(input)?
        };
        stats.tables += 1;
        stats.nodes += r.nodes.len() as u64;
        stats.bytes += 32 * r.nodes.len() as u64;
        let lanes = r.nodes.iter().map(|&l| l as f32).collect();
        rules.push((Arc::new(r), lanes));
    }
    Ok(TermData::Rule(rules))
}

/// Per material, the XYZ of `k_a(λ) L_a(λ)` where the plan shades ambient light.
fn ambient(plan: &Plan, scene: &Scene, stats: &mut Precompute) -> Vec<Option<DVec3>> {
    let mut ambient = Vec::new();
    for (mi, m) in scene.materials.iter().enumerate() {
        ambient.push(match (&scene.ambient, m.ambient_coefficient(plan.brdfs[mi].as_ref())) {
            (Some(a), Some(ka)) if plan.materials[mi].ambient => {
                let la: Vec<f64> = (0..N_1NM).map(|i| a.radiance.eval(LAMBDA_MIN + i as f64)).collect();
                stats.tables += 1;
                stats.bytes += 24;
                stats.per_wavelength_evaluations += N_1NM as u64;
                Some(xyz_1nm(&ka, &la, plan.observer))
            }
            _ => None,
        });
    }
    ambient
}

/// Per material and light shape, the XYZ(x) table of its mirror delta lobe ρ_s where the plan
/// renders it under a light of that shape.
fn spikes(plan: &Plan, shape_values: &[&[f64]], stats: &mut Precompute) -> Vec<Vec<Option<Arc<XyzTable>>>> {
    let mut spikes = Vec::new();
    for (mi, b) in plan.brdfs.iter().enumerate() {
        let mut per_shape = vec![None; plan.shapes.len()];
        if let (Some(dp), Some(f)) = (&plan.materials[mi].delta, b.specular_delta()) {
            // an environment map's mirror ray reads the map's basis tables (`plan::env_basis`)
            for &li in dp.lights.iter().filter(|li| !dp.map_lights.contains(li)) {
                let si = plan.light_shape[li];
                if per_shape[si].is_none() {
                    per_shape[si] = Some(xyz_table(&f, shape_values[si], plan, stats));
                }
            }
        }
        spikes.push(per_shape);
    }
    spikes
}
