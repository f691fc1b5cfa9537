//! Environment maps in direct lighting ([`super::direct`]): one light sample per map drawn from
//! its luminance distribution ([`super::env_distribution`]) and the BRDF sample that escapes
//! the scene, combined with the power heuristic exactly as the other lights with extent:
//!
//! `w_l = p_l²/(p_l² + p_b²)` on the light sample, `w_b = p_b²/(p_b² + p_l²)` on the BRDF sample,
//! with `p_l` the map's solid-angle pdf `p(u, v)/(2π² sinθ)` and `p_b` the BRDF sampler's pdf
//! (0 for a model without a sampler: light sampling alone).

use glam::{DVec3, Vec3};

use super::direct::{Direct, ShadingPoint, power_heuristic};
use super::env_light::EnvLight;
use super::integrator::Context;
use super::sampler::dim;
use super::spectral::Scratch;
use super::stats::{Counters, Stats};
use crate::error::Error;
use crate::plan::Plan;
use crate::scene::{LightKind, Scene};

impl Direct {
    /// `self` with the render-time data of the scene's environment maps for `plan`'s mode.
    pub fn with_envmaps(mut self, scene: &Scene, plan: &Plan) -> Result<Direct, Error> {
        self.env = Vec::new();
        if !scene.lights.iter().any(|l| matches!(l.kind, LightKind::EnvMap)) {
            return Ok(self);
        }
        for (li, l) in scene.lights.iter().enumerate() {
            self.env.push(match l.kind {
                LightKind::EnvMap => Some(EnvLight::new(scene, li, plan)?),
                _ => None,
            });
        }
        Ok(self)
    }

    /// The map of light `li`, if it is one.
    #[inline]
    pub(super) fn env_of(&self, li: usize) -> Option<&EnvLight> {
        self.env.get(li).and_then(|e| e.as_ref())
    }

    /// What a camera ray along unit `d` sees of the maps.
    pub(super) fn env_emission(&self, d: DVec3) -> DVec3 {
        self.env.iter().flatten().map(|e| e.emission(d)).sum()
    }

    /// The maps' precomputation, into `stats`.
    pub fn add_env_stats(&self, stats: &mut Stats) {
        for e in self.env.iter().flatten() {
            stats.precompute += e.stats;
        }
    }

    /// The light sample of map `li` (the `k`-th sampled light) at `pt`, MIS-weighted against
    /// the material's BRDF sampler.
    pub(super) fn env_light_sample(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        (li, k): (usize, usize),
        (key, s): (u64, u32),
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let Some(env) = self.env_of(li) else { return DVec3::ZERO };
        let sc = ctx.scene;
        let u = scratch.patterns.stratified_2d(sc.settings.seed, key, s, ctx.spp(), dim::LIGHT + k as u32);
        let Some((wi, pdf)) = env.sample(u) else { return DVec3::ZERO };
        let wi_f = wi.as_vec3();
        if pt.hit.ng.dot(wi_f) <= 0.0 {
            return DVec3::ZERO;
        }
        let wi_l = pt.frame.to_local(wi_f);
        if wi_l.z <= 0.0 {
            return DVec3::ZERO;
        }
        counters.shadow_rays += 1;
        // geometry, or the surface of an area or mesh light, in the way
        if ctx.world.occluded_dir(pt.hit, wi_f)
            || super::emitter_hits::emitters_block(sc, &self.occluders, &pt.hit.spawn_ray(wi_f))
        {
            return DVec3::ZERO;
        }
        let pb =
            self.samplers[pt.material].as_ref().map_or(0.0, |b| b.pdf(pt.wo_l.as_dvec3(), wi_l.as_dvec3()));
        let g = wi_l.z as f64 * power_heuristic(pdf, pb) / pdf;
        if !(g > 0.0 && g.is_finite()) {
            return DVec3::ZERO;
        }
        g * env.xyz(ctx.estimator(), pt, (wi, wi_l), scratch, counters)
    }

    /// A BRDF sample (world `wi`, local `wi_l`, pdf `pb`) that left the scene: what every map
    /// gives it, MIS-weighted against the maps' own sampling.
    pub(super) fn env_escaped(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        (wi, wi_l): (DVec3, Vec3),
        pb: f64,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let mut xyz = DVec3::ZERO;
        for env in self.env.iter().flatten() {
            let pl = env.pdf(wi);
            let g = wi_l.z as f64 * power_heuristic(pb, pl) / pb;
            if g > 0.0 && g.is_finite() {
                xyz += g * env.xyz(ctx.estimator(), pt, (wi, wi_l), scratch, counters);
            }
        }
        xyz
    }
}
