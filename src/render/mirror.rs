//! A mirror delta lobe under lights with extent: what the mirror ray of ω_o sees.
//!
//! A material's specular delta ([`crate::brdf::Brdf::specular_delta`]: a smooth conductor, HTSG's
//! spike) reflects only the mirror direction m = (−ω_o,x, −ω_o,y, ω_o,z). Its contribution is
//! `ρ_s(cosθ_o, λ) · L_e(m, λ)` (the delta's integral against the incident radiance; Pharr,
//! Jakob, Humphreys, PBR 4th ed. §9.2.3), where L_e is the radiance the mirror ray meets: an
//! area or mesh light's `scale × S_norm(λ)` on its emitting side, or, where the ray escapes the
//! scene, the constant environment's and every environment map's `L(λ, m)`; geometry in the way
//! gives 0 (one bounce, no interreflection). For area, mesh and constant lights the spectrum
//! factors out as for a point light with a radius, so the XYZ is the plan's spike table of
//! `ρ_s · S_norm` ([`super::estimator::Estimator::spike_xyz`]) times `scale`; a map's texel
//! spectra do not, and it reads its own tables at the bilinear lookup of m
//! ([`super::env_light::EnvLight::mirror_xyz`]). It is
//! deterministic (one ray, no pdf), so no MIS applies: neither light sampling nor BRDF sampling
//! can produce a delta direction.

use glam::{DVec3, Vec3};

use super::direct::{Direct, ShadingPoint};
use super::integrator::Context;
use super::spectral::Scratch;
use super::stats::Counters;
use crate::scene::LightKind;

impl Direct {
    /// XYZ of `ρ_s(cosθ_o, λ)·L_e(m, λ)` for the delta lobe of `pt`'s material at its hit
    /// (module doc); 0 without lights with extent.
    pub(super) fn mirror(
        &self,
        ctx: &Context,
        pt: &ShadingPoint,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let ShadingPoint { hit, frame, wo_l, material, wl, .. } = *pt;
        if !self.active() || wo_l.z <= 0.0 {
            return DVec3::ZERO;
        }
        let m = frame.to_world(Vec3::new(-wo_l.x, -wo_l.y, wo_l.z)).normalize();
        if hit.ng.dot(m) <= 0.0 {
            return DVec3::ZERO;
        }
        let sc = ctx.scene;
        counters.shadow_rays += 1;
        let ray = hit.spawn_ray(m);
        let t_geo = ctx.world.intersect(&ray).map_or(f64::INFINITY, |h| h.t as f64);
        let est = ctx.estimator();
        match self.nearest_emitter(sc, ray.o.as_dvec3(), ray.d.as_dvec3(), t_geo) {
            Some(Ok((li, _))) => {
                sc.lights[li].scale * est.spike_xyz(material, li, wo_l.z, wl, scratch, counters)
            }
            Some(Err(())) => DVec3::ZERO,
            None if t_geo.is_infinite() => {
                let mut xyz = DVec3::ZERO;
                for &li in &self.lights {
                    let light = &sc.lights[li];
                    if matches!(light.kind, LightKind::Environment) {
                        xyz += light.scale * est.spike_xyz(material, li, wo_l.z, wl, scratch, counters);
                    } else if let Some(env) = self.env_of(li) {
                        xyz += env.mirror_xyz(est, (material, m.as_dvec3(), wo_l.z), wl, scratch, counters);
                    }
                }
                xyz
            }
            None => DVec3::ZERO,
        }
    }
}
