//! How one pixel sample integrates over wavelength, for the per-wavelength modes:
//!
//! * deterministic rules (`grid:Δ`, `quadrature:K`): per light *shape* a [`QuadratureRule`]
//!   whose XYZ weights already contain `S_norm(λ) cmf(λ) / Σȳ`, so a light's contribution is
//!   `scale · geometry · Σ_k w_k f(λ_k)`; `grid:1` reproduces the exact 1 nm target;
//! * Monte Carlo (`hero:N`, `visible:N`): N wavelengths per sample, the first stratified across
//!   the pixel's samples; weights `cmf(λ_j) / (Σȳ N pdf_j)` and the light evaluated at λ_j.
//!
//! The `auto` mode (the plan) factors separable terms out and is implemented in `render::plan`.

use glam::{DVec3, Vec3};

use super::stats::Counters;
use crate::brdf::{Brdf, ScalarSpectral};
use crate::colour::Observer;
use crate::scene::{Integration, Light, SpectralMode};
use crate::spectrum::quadrature::QuadratureRule;
use crate::spectrum::{McStrategy, Spectrum};

/// Most wavelengths a Monte Carlo sample carries.
pub const MAX_MC_LANES: usize = 64;

/// The wavelengths of one Monte Carlo pixel sample.
#[derive(Clone, Debug)]
pub struct McLambdas {
    /// Number of lanes in use.
    pub n: usize,
    /// The wavelengths (nm).
    pub lambda: [f32; MAX_MC_LANES],
    /// `cmf(λ_j) / (Σȳ · N · pdf_j)`.
    pub w: [DVec3; MAX_MC_LANES],
}

impl McLambdas {
    /// Wavelengths for stratified primary value `u` ∈ [0, 1).
    pub fn new(strategy: McStrategy, n: usize, u: f64, observer: Observer) -> McLambdas {
        let cmf = observer.cmf();
        let mut out = McLambdas { n, lambda: [0.0; MAX_MC_LANES], w: [DVec3::ZERO; MAX_MC_LANES] };
        for j in 0..n {
            let (l, pdf) = strategy.lane(u, j, n);
            out.lambda[j] = l as f32;
            out.w[j] = if pdf > 0.0 { cmf.at(l) / (cmf.y_sum * n as f64 * pdf) } else { DVec3::ZERO };
        }
        out
    }

    /// `Σ_j s(λ_j) w_j`: a λ-only spectrum integrated with these wavelengths.
    pub fn integrate(&self, s: &Spectrum) -> DVec3 {
        (0..self.n).map(|j| self.w[j] * s.eval(self.lambda[j] as f64)).sum()
    }
}

/// How the render integrates wavelength per shading point and light.
#[derive(Debug)]
pub enum LambdaRules {
    /// One rule per light (`rules[light]`; lights of equal shape share one rule's contents).
    Deterministic {
        /// Per light: its rule (nodes and weights).
        rules: Vec<std::sync::Arc<QuadratureRule>>,
        /// Per light: the rule's wavelengths as f32 lanes.
        lanes: Vec<Vec<f32>>,
    },
    /// Monte Carlo wavelengths per pixel sample.
    MonteCarlo {
        /// Hero or visible-pdf sampling.
        strategy: McStrategy,
        /// Wavelengths per sample.
        n: usize,
        /// Each light's spectrum shape (the Monte Carlo weights carry no light).
        shapes: Vec<std::sync::Arc<crate::scene::LightShape>>,
    },
}

impl LambdaRules {
    /// Build for a per-wavelength mode.
    pub fn new(
        mode: SpectralMode,
        lights: &[Light],
        observer: Observer,
    ) -> Result<LambdaRules, crate::error::InputError> {
        let mut cache: Vec<(u64, std::sync::Arc<QuadratureRule>)> = Vec::new();
        let mut rule_for =
            |light: &Light, build: &dyn Fn(&Spectrum) -> Result<QuadratureRule, crate::error::InputError>| {
                if let Some((_, r)) = cache.iter().find(|(k, _)| *k == light.shape.key) {
                    return Ok::<_, crate::error::InputError>(r.clone());
                }
                let r = std::sync::Arc::new(build(&light.shape.spectrum)?);
                cache.push((light.shape.key, r.clone()));
                Ok(r)
            };
        let det = |rules: Vec<std::sync::Arc<QuadratureRule>>| {
            let lanes = rules.iter().map(|r| r.nodes.iter().map(|&l| l as f32).collect()).collect();
            LambdaRules::Deterministic { rules, lanes }
        };
        let shapes = lights.iter().map(|l| l.shape.clone()).collect();
        if let Some((strategy, n)) = mode.monte_carlo() {
            return Ok(LambdaRules::MonteCarlo { strategy, n: n as usize, shapes });
        }
        let not_per_wavelength =
            || crate::error::InputError::msg(format!("spectral mode {mode} is not a per-wavelength mode"));
        if mode.integration() != Integration::Nodes {
            return Err(not_per_wavelength());
        }
        let rules = lights
            .iter()
            .map(|l| {
                rule_for(l, &|s| mode.node_rule(observer, s).unwrap_or_else(|| Err(not_per_wavelength())))
            })
            .collect::<Result<_, _>>()?;
        Ok(det(rules))
    }

    /// Number of distinct precomputed rules and their nodes (for `precompute.*`).
    pub fn precompute_counts(&self) -> (u64, u64) {
        match self {
            LambdaRules::Deterministic { rules, .. } => {
                let mut seen: Vec<*const QuadratureRule> = Vec::new();
                let mut nodes = 0;
                for r in rules {
                    let p = std::sync::Arc::as_ptr(r);
                    if !seen.contains(&p) {
                        seen.push(p);
                        nodes += r.nodes.len() as u64;
                    }
                }
                (seen.len() as u64, nodes)
            }
            LambdaRules::MonteCarlo { .. } => (0, 0),
        }
    }
}

/// Scratch buffers one worker reuses (no allocation per sample).
#[derive(Debug, Default)]
pub struct Scratch {
    /// BRDF values per lane.
    pub f: Vec<f32>,
    /// The lights reaching the current shading point.
    pub lit: Vec<super::integrator::LitLight>,
    /// The direct-lighting dimensions' sample patterns of the current pixels.
    pub patterns: super::pattern_cache::PatternCache,
}

impl LambdaRules {
    /// XYZ of `f_r(ω_i, ω_o, λ) × I_norm(λ)` for the lit light `l` with unit geometric factor:
    /// what the light contributes once multiplied by `scale · cosθ_i · f_att`. Monte Carlo rules
    /// read the sample's wavelengths `mc` (a deterministic caller gives none and gets 0).
    pub fn shade(
        &self,
        brdf: &dyn Brdf,
        l: &super::integrator::LitLight,
        wo: Vec3,
        mc: Option<&McLambdas>,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        counters.shading.brdf_evaluations += 1;
        let (wi, li) = (l.wi_l, l.light);
        match self {
            LambdaRules::Deterministic { rules, lanes } => {
                let lanes = &lanes[li];
                scratch.f.resize(lanes.len(), 0.0);
                brdf.eval_lanes(wi, wo, lanes, &mut scratch.f);
                counters.shading.per_wavelength_evaluations += lanes.len() as u64;
                let w = &rules[li].weights;
                let mut acc = DVec3::ZERO;
                for (k, &f) in scratch.f.iter().enumerate() {
                    acc += w[k] * f as f64;
                }
                acc
            }
            LambdaRules::MonteCarlo { shapes, .. } => {
                debug_assert!(mc.is_some(), "a Monte Carlo rule shades with the sample's wavelengths");
                let Some(mc) = mc else { return DVec3::ZERO };
                let n = mc.n;
                scratch.f.resize(n, 0.0);
                brdf.eval_lanes(wi, wo, &mc.lambda[..n], &mut scratch.f);
                counters.shading.per_wavelength_evaluations += n as u64;
                let shape = &shapes[li].spectrum;
                let mut acc = DVec3::ZERO;
                for j in 0..n {
                    acc += mc.w[j] * (scratch.f[j] as f64 * shape.eval(mc.lambda[j] as f64));
                }
                acc
            }
        }
    }

    /// XYZ of `ρ_s(x, λ) × S_norm(λ)` for a mirror delta lobe `delta` under light `li`, with the
    /// rule's wavelengths (the caller multiplies by `scale/(π r²)`).
    pub fn spike(
        &self,
        delta: &dyn ScalarSpectral,
        li: usize,
        x: f32,
        mc: Option<&McLambdas>,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        match self {
            LambdaRules::Deterministic { rules, lanes } => {
                let lanes = &lanes[li];
                scratch.f.resize(lanes.len(), 0.0);
                delta.eval_lanes(x, lanes, &mut scratch.f);
                counters.shading.per_wavelength_evaluations += lanes.len() as u64;
                let w = &rules[li].weights;
                scratch.f.iter().enumerate().map(|(k, &f)| w[k] * f as f64).sum()
            }
            LambdaRules::MonteCarlo { shapes, .. } => {
                let Some(mc) = mc else { return DVec3::ZERO };
                let n = mc.n;
                scratch.f.resize(n, 0.0);
                delta.eval_lanes(x, &mc.lambda[..n], &mut scratch.f);
                counters.shading.per_wavelength_evaluations += n as u64;
                let shape = &shapes[li].spectrum;
                (0..n).map(|j| mc.w[j] * (scratch.f[j] as f64 * shape.eval(mc.lambda[j] as f64))).sum()
            }
        }
    }
}
