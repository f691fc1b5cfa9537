//! What the plan says of an environment map light ([`crate::scene::envmap`],
//! `render::env_light`): how it is sampled, and per spectral mode how a sample's wavelength
//! integral is done, what is precomputed and its memory. The spectral basis and its tables are
//! built here to be counted (they are deterministic; the render builds the same ones).

use super::env_basis::{BasisTables, SpectralBasis};
use super::{Plan, TermHow};
use crate::brdf::SpectralFactor;
use crate::scene::{Integration, Light, LightKind, Scene};

/// The plan's `kind` and `strategy` of an environment map light.
pub fn kind_and_strategy(l: &Light) -> (String, String) {
    let Some(m) = &l.envmap else { return ("environment map".into(), String::new()) };
    (
        format!("environment map `{}`, {}×{} texels, scale {}", m.name, m.width, m.height, m.scale),
        format!(
            "luminance × sinθ piecewise-constant 2D over {}×{} cells (marginal and conditional CDFs), pdf p(u,v)/(2π² sinθ)",
            m.width,
            m.height - 1
        ),
    )
}

fn kib(b: usize) -> String {
    format!("{:.1} KiB", b as f64 / 1024.0)
}

/// Fill `precomputed` of `plan`'s environment map lights.
pub fn describe(scene: &Scene, plan: &mut Plan) {
    let mut out = Vec::new();
    for (i, sl) in plan.sampled_lights.iter().enumerate() {
        let light = &scene.lights[sl.light];
        let (LightKind::EnvMap, Some(map)) = (light.kind, &light.envmap) else { continue };
        let n = map.texels.len();
        let cdf = 8 * ((map.width + 1) * (map.height - 1) + 2 * map.width * (map.height - 1) + map.height);
        let mut s = format!(
            "per texel XYZ of S_k·S_norm for camera rays and luminance ({}), the sampling CDFs ({})",
            kib(24 * n),
            kib(cdf)
        );
        match plan.mode.integration() {
            Integration::Rgb => {
                s += "; samples use the bilinear texel RGB × scale (Mitsuba's RGB variants)";
            }
            Integration::Planned => s += &auto_text(plan, light, map),
            Integration::Nodes => {
                s += "; samples evaluate the BRDF at the mode's nodes × S̄(λ)·f̄ there";
            }
            Integration::MonteCarlo => {
                s += "; samples evaluate the BRDF at their Monte Carlo wavelengths × S̄(λ)·f̄ there"
            }
        }
        out.push((i, s));
    }
    for (i, s) in out {
        plan.sampled_lights[i].precomputed = Some(s);
    }
}

/// The `auto` part: per term kind, what it uses.
fn auto_text(plan: &Plan, light: &Light, map: &crate::scene::envmap::EnvMap) -> String {
    let shape = &light.shape.values_1nm;
    let n = map.texels.len();
    let mut separable = 0;
    let mut tables = Vec::new();
    let mut rules = Vec::new();
    for (mi, mp) in plan.materials.iter().enumerate() {
        for (ti, tp) in mp.terms.iter().enumerate() {
            match (&tp.how, &plan.brdfs[mi].terms()[ti].factor) {
                (TermHow::Separable, _) => separable += 1,
                (TermHow::Table, SpectralFactor::OfScalar(f)) => tables.push(f.clone()),
                (TermHow::Quadrature { k, .. }, _) => rules.push(*k),
                _ => {}
            }
        }
    }
    let mirrors: Vec<_> = plan
        .brdfs
        .iter()
        .zip(&plan.materials)
        .filter_map(|(b, mp)| mp.delta.as_ref().filter(|d| d.rendered).and(b.specular_delta()))
        .collect();
    let mut s = String::new();
    if separable > 0 {
        s += &format!(
            "; {separable} separable term(s): per-texel XYZ of ρ·S_k·S_norm each ({} per term, exact)",
            kib(24 * n)
        );
    }
    if !tables.is_empty() || !mirrors.is_empty() {
        let b = SpectralBasis::build(map, shape, plan.observer, plan.table_tolerance);
        let bytes = |fs: &[std::sync::Arc<dyn crate::brdf::ScalarSpectral>]| -> usize {
            fs.iter()
                .map(|f| BasisTables::build(f, &b, shape, plan.observer, plan.table_tolerance).0.bytes())
                .sum()
        };
        s += &format!(
            "; a spectral basis of {} vectors (|ΔXYZ| ≤ {:.1e}·F_max·f̄·scale, {})",
            b.len(),
            b.bound,
            kib(b.bytes())
        );
        if !tables.is_empty() {
            s += &format!(
                "; {} one-scalar term(s): one XYZ(x) table per vector per term ({})",
                tables.len(),
                kib(bytes(&tables))
            );
        }
        if !mirrors.is_empty() {
            s += &format!(
                "; {} mirror delta lobe(s) ρ_s·L(m) along the mirror ray: one XYZ(x) table per vector per lobe ({})",
                mirrors.len(),
                kib(bytes(&mirrors))
            );
        }
    }
    if !rules.is_empty() {
        s += &format!(
            "; λ-inside term(s): the plan's K-node rule for S_norm (K = {rules:?}) × S̄(λ)·f̄ at its nodes"
        );
    }
    s
}
