//! Direct lighting for one pixel sample (conventions §2–§3):
//!
//! `L_o = Σ_lights f_r(ω_i, ω_o) · I(λ) cosθ_i f_att(d) · V + k_a(λ) L_a(λ)`
//!
//! * one-sided surfaces: a viewer or light below the *geometric* normal contributes 0 unless the
//!   material is `twosided` (then the frame flips to the viewer's side);
//! * V is a shadow ray from the surface point, offset by pbrt-v4's floating-point error bound,
//!   traced unless the plan proves nothing can block it;
//! * point lights are invisible to the camera; the background is black;
//! * a material's mirror delta lobe ρ_s (HTSG's specular spike) adds, per lit point light of
//!   radius r > 0 whose sphere the mirror ray of ω_o meets, `ρ_s(cosθ_o, λ)·I(λ)/(π r²)`: the
//!   radiance of a uniformly emitting sphere of intensity I, the same from every distance and
//!   under every attenuation mode (attenuation is a point light's fall-off of irradiance; the
//!   sphere's radiance has none). Visibility is the point light's own shadow ray (to the
//!   centre, as the plan rules). The other terms still see a point at distance d, so the spike
//!   and the rest are consistent only to O((r/d)²) (`docs/htsg.md`). Evaluated per pixel
//!   sample for every shading mode (a mirror image is not interpolated); under area, mesh and
//!   environment lights it sees their radiance along the mirror ray ([`super::mirror`]);
//! * objects shaded `flat` or `gouraud` are evaluated at face centroids or vertices
//!   ([`super::shading`]); `phong` (the default) evaluates every pixel sample.

use glam::{DVec3, Vec3};

use super::estimator::Estimator;
use super::sampler::{PixelPattern, dim};
use super::shading::Surface;
use super::spectral::Scratch;
use super::stats::{Counters, Stats};
use crate::error::Error;
use crate::geometry::{Frame, Hit, World};
use crate::plan::Plan;
use crate::scene::{Filter, Scene};

mod lanes;
mod sample;
mod shadows;

pub(super) use lanes::LightValues;
pub(super) use sample::{CameraSample, Seen, Stage};
pub(super) use shadows::{Deferred, Shadows};

/// What one sample returns.
#[derive(Clone, Copy, Debug, Default)]
pub struct SampleValue {
    /// Film position (pixels).
    pub film: (f64, f64),
    /// The sample's XYZ.
    pub xyz: DVec3,
    /// 1 when the camera ray hit geometry.
    pub coverage: f64,
}

/// A light that reaches a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LitLight {
    /// Index of the light in the scene.
    pub light: usize,
    /// ω_i in the shading frame.
    pub wi_l: Vec3,
    /// `scale · cosθ_i · f_att(d)`.
    pub g: f64,
    /// Distance to the light (∞ for a directional light).
    pub distance: f64,
}

/// Everything a worker needs, shared read-only.
pub struct Context<'a> {
    /// The scene being rendered.
    pub scene: &'a Scene,
    /// Its geometry (shapes and BVH).
    pub world: &'a World,
    /// Its render plan.
    pub plan: &'a Plan,
    /// The spectral estimator of the scene's mode.
    estimator: Estimator,
    /// Monte Carlo modes with flat/Gouraud objects: the exact estimator their face and vertex
    /// evaluations use (cached values must not carry spectral noise).
    vertex_estimator: Option<Estimator>,
    /// Per object: how its surface is shaded.
    surfaces: Vec<Surface>,
    /// Direct lighting from area and environment lights (inactive without them).
    direct: super::direct::Direct,
    /// The camera's primary rays with its constants computed once.
    rays: crate::scene::camera::RayGenerator,
    /// The camera position in each analytic shape's object space (the origin of every
    /// perspective camera ray).
    camera_origin: crate::geometry::SharedOrigin,
    /// Textured materials (empty without textures: no texture work).
    textures: super::texturing::SceneTextures,
    /// `occluders[object][light]`: what the plan's shadow rays are tested against.
    occluders: Vec<Vec<crate::geometry::Occluders>>,
}

impl<'a> Context<'a> {
    /// Everything the pixel loop needs: the estimator of the scene's mode built from the plan, and each object's shading surface (an error if the plan was built for another mode).
    pub fn new(scene: &'a Scene, world: &'a World, plan: &'a Plan) -> Result<Context<'a>, Error> {
        if plan.mode != scene.settings.spectral {
            return Err(Error::Internal(format!(
                "a plan for spectral mode {} used to render a scene in mode {}",
                plan.mode, scene.settings.spectral
            )));
        }
        let estimator = Estimator::new(scene, plan)?;
        let surfaces = Surface::for_scene(scene, world);
        let needs_exact_vertices =
            estimator.is_monte_carlo() && surfaces.iter().any(|s| !matches!(s, Surface::Phong));
        let vertex_estimator =
            if needs_exact_vertices { Some(Estimator::exact_for(scene, plan)?) } else { None };
        let direct = super::direct::Direct::new(scene, plan).with_envmaps(scene, plan)?;
        let rays = scene.camera.rays();
        let camera_origin = world.shared_origin(scene.camera.position.as_vec3());
        let textures = super::texturing::SceneTextures::new(scene, plan)?;
        let occluders = plan
            .occluders
            .iter()
            .map(|row| row.iter().map(|o| world.occluders(o.as_deref())).collect())
            .collect();
        Ok(Context {
            scene,
            world,
            plan,
            estimator,
            vertex_estimator,
            surfaces,
            direct,
            rays,
            camera_origin,
            textures,
            occluders,
        })
    }

    /// Write the precomputation counters into `stats`.
    pub fn fill_precompute_stats(&self, stats: &mut Stats) {
        self.estimator.add_precompute_stats(stats);
        self.direct.add_env_stats(stats);
        if let Some(v) = &self.vertex_estimator {
            v.add_precompute_stats(stats);
        }
    }

    /// The estimator of pixel samples.
    pub fn estimator(&self) -> &Estimator {
        &self.estimator
    }

    /// The estimator of flat faces and Gouraud vertices: deterministic in every mode.
    pub(super) fn vertex_estimator(&self) -> &Estimator {
        self.vertex_estimator.as_ref().unwrap_or(&self.estimator)
    }

    /// Empty scratch buffers for one worker.
    pub fn scratch(&self) -> Scratch {
        Scratch::default()
    }

    /// Samples per pixel (at least 1).
    pub fn spp(&self) -> u32 {
        self.scene.settings.spp.max(1)
    }

    /// The pixel filter.
    pub fn filter(&self) -> Filter {
        self.scene.settings.filter
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.scene.camera.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.scene.camera.height
    }

    /// How object `object` is shaded, with its caches.
    pub fn surface(&self, object: usize) -> &Surface {
        &self.surfaces[object]
    }

    /// Whether `hit` takes the shadow terminator fix: the scene asks for it and the object is a
    /// Phong-shaded mesh with vertex normals. Such a hit is lit wherever its shading normal
    /// faces the light (not only its facet), and its shadow rays start at Hanika 2021's point.
    pub(super) fn terminator_fix(&self, hit: &Hit) -> bool {
        let phong = self.plan.shading.get(hit.object as usize) == Some(&crate::scene::ShadingMode::Phong);
        self.scene.settings.terminator_offset && phong && self.world.terminator_origin(hit).is_some()
    }

    /// The lights reaching surface point `hit` (normals already on the viewer's side) seen from
    /// `wo`: local directions and `scale·cosθ_i·f_att`. With [`Shadows::Skip`] no shadow rays
    /// are traced (Gouraud with per-pixel shadows tests them later).
    pub(super) fn gather_lights(
        &self,
        hit: &Hit,
        frame: &Frame,
        wo_l: Vec3,
        shadows: Shadows,
        lit: &mut Vec<LitLight>,
        counters: &mut Counters,
    ) {
        lit.clear();
        if wo_l.z <= 0.0 {
            return;
        }
        for (li, light) in self.scene.lights.iter().enumerate() {
            if light.kind.is_sampled() {
                continue;
            }
            let ls = light.sample(hit.p.as_dvec3());
            let Some(wi_l) = self.reaching(hit, frame, &ls) else { continue };
            let blocked = match shadows {
                Shadows::Skip => false,
                Shadows::Now => self.blocked(hit, li, &ls, counters),
            };
            if blocked {
                continue;
            }
            lit.push(LitLight { light: li, wi_l, g: ls.value * wi_l.z as f64, distance: ls.distance });
        }
    }

    /// ω_i in the shading frame of the light sampled at `hit` as `ls`, if the light is above
    /// the facet and the frame's horizon (before any shadow ray).
    #[inline(always)]
    pub(super) fn reaching(&self, hit: &Hit, frame: &Frame, ls: &crate::scene::LightSample) -> Option<Vec3> {
        let wi = ls.wi.as_vec3();
        // a light below the facet is the facets' self-shadowing; with the terminator fix a
        // shadow ray from the smooth surface decides instead
        if hit.ng.dot(wi) <= 0.0 && !self.terminator_fix(hit) {
            return None;
        }
        let wi_l = frame.to_local(wi);
        (wi_l.z > 0.0).then_some(wi_l)
    }

    /// The mirror delta lobe of `material` seen from `wo_l` under the lit lights `lit` (see the
    /// module doc): XYZ of Σ ρ_s(cosθ_o, λ)·I(λ)/(π r²) over the lights with a radius whose
    /// sphere the mirror ray meets; lights without a radius count in `skipped.htsg_spike`.
    fn spikes(
        &self,
        material: usize,
        wo_l: Vec3,
        lit: &[LitLight],
        wl: &super::estimator::Wavelengths,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> DVec3 {
        let mut xyz = DVec3::ZERO;
        for l in lit {
            let light = &self.scene.lights[l.light];
            let Some(r) = light.spike_radius() else {
                counters.skipped_spikes += 1;
                continue;
            };
            if mirror_meets_sphere(wo_l, l.wi_l, l.distance, r) {
                let v = self.estimator.spike_xyz(material, l.light, wo_l.z, wl, scratch, counters);
                xyz += v * (light.scale / (std::f64::consts::PI * r * r));
            }
        }
        xyz
    }

    /// The pixel-position pattern of pixel (px, py): what its samples share, computed once
    /// (pass it to [`Context::sample_in`] for each of the pixel's samples).
    pub fn pixel_pattern(&self, px: u32, py: u32) -> PixelPattern {
        PixelPattern::new(self.scene.settings.seed, self.pixel_key(px, py), self.spp(), dim::PIXEL)
    }

    /// The random-number key of pixel (px, py).
    fn pixel_key(&self, px: u32, py: u32) -> u64 {
        py as u64 * self.scene.camera.width as u64 + px as u64
    }

    /// Spectral radiance L(λ) [W m⁻² sr⁻¹ nm⁻¹] of sample `s` of pixel (px, py) at the given
    /// wavelengths, through the same geometry, shadow and lighting path as [`Context::sample`]
    /// for `phong` surfaces (for validation against closed forms), with point and directional
    /// lights only (lights with extent are Monte Carlo: `render::direct`). `None` when the ray
    /// misses.
    pub fn spectral_radiance(&self, px: u32, py: u32, s: u32, lambda: &[f32]) -> Option<Vec<f64>> {
        let mut counters = Counters::default();
        let ray = self.camera_ray(&self.pixel_pattern(px, py), px, py, s).ray;
        let mut out = vec![0.0; lambda.len()];
        let (hit, wo) = match self.visible_hit(&ray)? {
            Err(()) => return Some(out),
            Ok(h) => h,
        };
        let sc = self.scene;
        let material = sc.objects[hit.object as usize].material;
        let frame = hit.shading_frame();
        let wo_l = frame.to_local(wo);
        let mut lit = Vec::new();
        self.gather_lights(&hit, &frame, wo_l, Shadows::Now, &mut lit, &mut counters);
        let mut f = vec![0.0f32; lambda.len()];
        let brdf = self.plan.brdfs[material].as_ref();
        let delta = brdf.specular_delta();
        for l in &lit {
            brdf.eval_lanes(l.wi_l, wo_l, lambda, &mut f);
            let light = &sc.lights[l.light];
            for (k, o) in out.iter_mut().enumerate() {
                *o += l.g * f[k] as f64 * light.shape.spectrum.eval(lambda[k] as f64);
            }
            if let (Some(d), Some(r)) = (&delta, light.spike_radius())
                && mirror_meets_sphere(wo_l, l.wi_l, l.distance, r)
            {
                for (k, o) in out.iter_mut().enumerate() {
                    let lk = lambda[k] as f64;
                    *o +=
                        d.eval(wo_l.z as f64, lk) * light.spectral_value(lk) / (std::f64::consts::PI * r * r);
                }
            }
        }
        if let (Some(a), Some(ka)) = (&sc.ambient, sc.materials[material].ambient_coefficient(brdf)) {
            for (k, o) in out.iter_mut().enumerate() {
                *o += ka.eval(lambda[k] as f64) * a.radiance.eval(lambda[k] as f64);
            }
        }
        Some(out)
    }
}

/// Whether the mirror reflection of `wo` (shading frame, z the normal) meets the sphere of
/// radius `r` centred at distance `d` along the unit direction `wi`: the angle between the
/// mirror direction and `wi` is at most asin(r/d) (a point inside the sphere always sees it).
#[inline]
pub fn mirror_meets_sphere(wo: Vec3, wi: Vec3, d: f64, r: f64) -> bool {
    if d <= r {
        return true;
    }
    let m = DVec3::new(-wo.x as f64, -wo.y as f64, wo.z as f64).normalize();
    let cos_a = m.dot(wi.as_dvec3().normalize());
    let s = r / d;
    cos_a > 0.0 && cos_a * cos_a >= 1.0 - s * s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_sphere_test_matches_its_angle() {
        // light at 30° from the normal in the x–z plane, distance 4, radius 0.2: half-angle asin(0.05)
        let wi = Vec3::new(0.5, 0.0, 0.75f32.sqrt());
        let half = (0.2f64 / 4.0).asin();
        for (da, inside) in [(0.0, true), (0.98, true), (1.02, false), (-0.98, true), (-1.02, false)] {
            let t = (30.0f64).to_radians() + da * half;
            let wo = Vec3::new(-(t.sin() as f32), 0.0, t.cos() as f32);
            assert_eq!(mirror_meets_sphere(wo, wi, 4.0, 0.2), inside, "{da}");
        }
        // the mirror ray pointing away from the light never meets it
        assert!(!mirror_meets_sphere(Vec3::new(0.5, 0.0, 0.75f32.sqrt()), wi, 4.0, 0.2));
        assert!(mirror_meets_sphere(Vec3::Z, wi, 0.1, 0.2));
    }
}
