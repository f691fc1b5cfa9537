//! Direct lighting from lights with extent (area lights and the constant environment), one
//! bounce, with multiple importance sampling (Veach 1997, ch. 9; Mitsuba 3's `direct` with
//! `emitter_samples = bsdf_samples = 1`):
//!
//! `L_o = Σ_lights w_l · f_r L_e cosθ_i / p_l  +  w_b · f_r L_e cosθ_i / p_b`,
//! `w_l = p_l²/(p_l² + p_b²)`, `w_b = p_b²/(p_b² + p_l²)` (the power heuristic, β = 2), where the
//! light sample is drawn from each sampled light (pdf p_l, `scene::emitter`; the environment by
//! a cosine lobe about the shading normal) and the BRDF sample from the material's
//! [`BrdfSampler`] (pdf p_b). A model without a sampler uses light sampling alone (w_l = 1).
//!
//! **Spectrally exact**: an emitter's radiance is `scale × S_norm(λ)`, the same at every point
//! and direction, so each sample's contribution is `(scale cosθ_i w / p) × XYZ[f_r · S_norm]`:
//! the spatial integral is Monte Carlo, the wavelength integral is the spectral mode's own
//! (`auto`: the plan's precomputed constants and tables, noise-free in λ). The geometric
//! weight goes through [`LitLight::g`] exactly as a point light's `scale cosθ_i / d²` does.
//!
//! What a camera ray sees of an emitter is the exact XYZ of its radiance (the 1 nm sum) in
//! every spectral mode. Emitters are opaque: their surfaces block shadow rays toward every
//! light ([`super::emitter_hits`]); camera rays see an area light's front (both sides when
//! `twosided`) and the environment where they miss. Emitting meshes (`scene::mesh_emitter`)
//! are sampled by area and met through their own BVH.

use glam::{DVec3, Vec3};

use super::estimator::{LightQuery, Wavelengths};
use super::integrator::{Context, LitLight};
use super::sampler::{dim, uniform};
use super::spectral::Scratch;
use super::stats::Counters;
use crate::brdf::sampling::BrdfSampler;
use crate::geometry::{Frame, Hit, Ray};
use crate::plan::Plan;
use crate::scene::emitter::ShapeHit;
use crate::scene::light_surface::environment_pdf;
use crate::scene::{LightKind, Scene};
use crate::spectrum::N_1NM;

/// What direct lighting from sampled lights needs, built once per render.
#[derive(Debug, Default)]
pub struct Direct {
    /// Indices of the lights with extent.
    pub lights: Vec<usize>,
    /// Per material: its BRDF sampler (`None`: light sampling alone).
    pub samplers: Vec<Option<BrdfSampler>>,
    /// Per light: XYZ of `scale × S_norm` (the 1 nm sum), what a camera ray sees.
    pub emission: Vec<DVec3>,
    /// Indices of the lights whose surfaces block shadow rays (area and mesh lights).
    pub occluders: Vec<usize>,
    /// Per light: the environment map's render-time data (empty without maps;
    /// `render::direct_env`).
    pub env: Vec<Option<super::env_light::EnvLight>>,
}

/// Veach's power heuristic w = a²/(a² + b²) (1 when b = 0, 0 when a is not finite).
#[inline]
pub fn power_heuristic(a: f64, b: f64) -> f64 {
    if !a.is_finite() {
        return if b.is_finite() { 1.0 } else { 0.0 };
    }
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 { a2 / (a2 + b2) } else { 0.0 }
}

/// One pixel sample's shading point: what the lights with extent and the mirror lobe need of
/// the surface it sees (pbrt-v4's `SurfaceInteraction` with its `BSDF`, reduced to indices).
#[derive(Clone, Copy)]
pub struct ShadingPoint<'a> {
    /// The surface hit (normals on the viewer's side).
    pub hit: &'a Hit,
    /// Its shading frame.
    pub frame: &'a Frame,
    /// ω_o in the shading frame.
    pub wo_l: Vec3,
    /// The material index.
    pub material: usize,
    /// The material's BRDF (the plan's instance).
    pub brdf: &'a dyn crate::brdf::Brdf,
    /// The sample's wavelengths.
    pub wl: &'a Wavelengths,
}

impl Direct {
    /// For `scene` and its plan (empty when it has no light with extent).
    pub fn new(scene: &Scene, plan: &Plan) -> Direct {
        let lights: Vec<usize> =
            scene.lights.iter().enumerate().filter(|(_, l)| l.kind.is_sampled()).map(|(i, _)| i).collect();
        if lights.is_empty() {
            return Direct::default();
        }
        let cmf = scene.settings.observer.cmf();
        let emission = scene
            .lights
            .iter()
            .map(|l| {
                let xyz: DVec3 = (0..N_1NM).map(|i| cmf.xyz[i] * l.shape.values_1nm[i]).sum();
                xyz * (l.scale / cmf.y_sum)
            })
            .collect();
        let samplers = plan.brdfs.iter().map(|b| b.sampler()).collect();
        let occluders = super::emitter_hits::occluding_lights(scene);
        Direct { lights, samplers, emission, occluders, env: Vec::new() }
    }

    /// Whether the scene has lights with extent.
    #[inline]
    pub fn active(&self) -> bool {
        !self.lights.is_empty()
    }

    /// The nearest area light the ray meets before `t_max` (ray units), if it emits toward the
    /// ray's origin: (light, hit). `Err(())`: the nearest one faces away (black).
    pub(super) fn nearest_emitter(
        &self,
        scene: &Scene,
        o: DVec3,
        d: DVec3,
        t_max: f64,
    ) -> Option<Result<(usize, ShapeHit), ()>> {
        let mut best: Option<(usize, ShapeHit)> = None;
        for &li in &self.occluders {
            let tm = best.map_or(t_max, |(_, h)| h.t);
            if let Some(h) = scene.lights[li].intersect_surface(o, d, 0.0, tm) {
                best = Some((li, h));
            }
        }
        let (li, h) = best?;
        Some(if scene.lights[li].emits_toward(&h, d) { Ok((li, h)) } else { Err(()) })
    }

    /// What a camera ray sees of the emitters: `Some(xyz)` when an area light is nearer than
    /// the scene's geometry (`t_geometry`, ray units; ∞ on a miss) or, on a miss, the
    /// environment; `None`: the geometry (or nothing) is seen.
    pub fn camera(&self, scene: &Scene, ray: &Ray, t_geometry: Option<f32>) -> Option<DVec3> {
        if !self.active() {
            return None;
        }
        let t_max = t_geometry.map_or(f64::INFINITY, |t| t as f64);
        match self.nearest_emitter(scene, ray.o.as_dvec3(), ray.d.as_dvec3(), t_max) {
            Some(Ok((li, _))) => return Some(self.emission[li]),
            Some(Err(())) => return Some(DVec3::ZERO),
            None => {}
        }
        if t_geometry.is_some() {
            return None;
        }
        let env: DVec3 = self
            .lights
            .iter()
            .filter(|&&li| matches!(scene.lights[li].kind, LightKind::Environment))
            .map(|&li| self.emission[li])
            .sum();
        Some(env + self.env_emission(ray.d.as_dvec3().normalize()))
    }

    /// XYZ of the light with extent reflected at `pt` toward its ω_o (module doc): one light
    /// sample per sampled light and one BRDF sample (sample `s` of the pixel keyed `key`),
    /// MIS-weighted.
    pub fn shade(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        (key, s): (u64, u32),
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let ShadingPoint { hit, frame, wo_l, material, .. } = *pt;
        if !self.active() || wo_l.z <= 0.0 {
            return DVec3::ZERO;
        }
        let sc = ctx.scene;
        let (seed, spp) = (sc.settings.seed, ctx.spp());
        let p = hit.p.as_dvec3();
        let n = frame.z.as_dvec3();
        let sampler = self.samplers[material].as_ref();
        let wo_d = wo_l.as_dvec3();
        let mut xyz = DVec3::ZERO;
        for (k, &li) in self.lights.iter().enumerate() {
            let light = &sc.lights[li];
            if self.env_of(li).is_some() {
                xyz += self.env_light_sample(ctx, pt, (li, k), (key, s), scratch, counters);
                continue;
            }
            let u = scratch.patterns.stratified_2d(seed, key, s, spp, dim::LIGHT + k as u32);
            let Some(es) = light.sample_from(p, n, u) else { continue };
            let wi = es.wi.as_vec3();
            if hit.ng.dot(wi) <= 0.0 {
                continue;
            }
            let wi_l = frame.to_local(wi);
            if wi_l.z <= 0.0 {
                continue;
            }
            counters.shadow_rays += 1;
            let ray = match es.target {
                Some(t) => hit.spawn_ray_to(t.as_vec3()),
                None => hit.spawn_ray(wi),
            };
            if ctx.world.occluded_ray(&ray)
                || super::emitter_hits::emitters_block_toward(sc, &self.occluders, &ray, li)
            {
                continue;
            }
            let pb = sampler.map_or(0.0, |b| b.pdf(wo_d, wi_l.as_dvec3()));
            let g = light.scale * wi_l.z as f64 * power_heuristic(es.pdf, pb) / es.pdf;
            let lit = LitLight { light: li, wi_l, g, distance: es.distance };
            xyz += self.contribution(ctx, pt, lit, scratch, counters);
        }
        if let Some(b) = sampler {
            let u0 = uniform(seed, key, s, dim::BRDF);
            let (u1, u2) = scratch.patterns.stratified_2d(seed, key, s, spp, dim::BRDF + 1);
            if let Some((wi_d, pb)) = b.sample(wo_d, (u0, u1, u2)) {
                xyz += self.brdf_sample(ctx, pt, (wi_d, pb), scratch, counters);
            }
        }
        xyz
    }

    /// The BRDF sample ω_i = `wi_d` (local, pdf `pb`) at `pt`: what it reaches, MIS-weighted.
    fn brdf_sample(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        (wi_d, pb): (DVec3, f64),
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let (hit, frame) = (pt.hit, pt.frame);
        let (p, n) = (hit.p.as_dvec3(), frame.z.as_dvec3());
        let sc = ctx.scene;
        let wi_l = wi_d.as_vec3();
        let wi = frame.to_world(wi_l).normalize();
        if hit.ng.dot(wi) <= 0.0 {
            return DVec3::ZERO;
        }
        counters.shadow_rays += 1;
        let ray = hit.spawn_ray(wi);
        let t_geo = ctx.world.intersect(&ray).map_or(f64::INFINITY, |h| h.t as f64);
        let (o, d) = (ray.o.as_dvec3(), ray.d.as_dvec3());
        let mut xyz = DVec3::ZERO;
        match self.nearest_emitter(sc, o, d, t_geo) {
            Some(Ok((li, h))) => {
                let pl = sc.lights[li].surface_pdf(p, (h.p - p).normalize(), &h);
                let g = sc.lights[li].scale * wi_l.z as f64 * power_heuristic(pb, pl) / pb;
                let lit = LitLight { light: li, wi_l, g, distance: h.t };
                xyz += self.contribution(ctx, pt, lit, scratch, counters);
            }
            Some(Err(())) => {}
            None if t_geo.is_infinite() => {
                for &li in &self.lights {
                    if matches!(sc.lights[li].kind, LightKind::Environment) {
                        let pl = environment_pdf(n, wi.as_dvec3());
                        let g = sc.lights[li].scale * wi_l.z as f64 * power_heuristic(pb, pl) / pb;
                        let lit = LitLight { light: li, wi_l, g, distance: f64::INFINITY };
                        xyz += self.contribution(ctx, pt, lit, scratch, counters);
                    }
                }
                xyz += self.env_escaped(ctx, pt, (wi.as_dvec3(), wi_l), pb, scratch, counters);
            }
            None => {}
        }
        xyz
    }

    /// `lit.g × XYZ[f_r(ω_i, ω_o) S_norm]` at `pt` through the render's estimator.
    fn contribution(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        lit: LitLight,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let g = lit.g;
        if !(g > 0.0) || !g.is_finite() {
            return DVec3::ZERO;
        }
        g * ctx.estimator().light_xyz(
            ctx.scene,
            LightQuery { material: pt.material, brdf: pt.brdf, light: &lit, wo: pt.wo_l, texture: None },
            pt.wl,
            scratch,
            counters,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mis_weights_sum_to_one() {
        let mut state = 7u64;
        for _ in 0..10_000 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let a = ((state >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0).exp();
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let b = ((state >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0).exp();
            let s = power_heuristic(a, b) + power_heuristic(b, a);
            assert!((s - 1.0).abs() < 1e-12, "w({a}, {b}) + w({b}, {a}) = {s}");
        }
        assert_eq!(power_heuristic(1.0, 0.0), 1.0);
        assert_eq!(power_heuristic(0.0, 1.0), 0.0);
        assert_eq!(power_heuristic(f64::INFINITY, 1.0) + power_heuristic(1.0, f64::INFINITY), 1.0);
        // the power heuristic, not the balance heuristic
        assert!((power_heuristic(2.0, 1.0) - 0.8).abs() < 1e-15);
    }
}
