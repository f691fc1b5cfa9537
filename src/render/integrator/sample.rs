//! A camera sample's way through the integrator: its ray, its closest hit made visible with
//! its shading frame ([`Context::prepare`]), the lights that reach it with their shadow rays
//! ([`Context::light_phase`]), and its shading ([`Context::shade_phase`]). The pixel loop
//! (`render::film`, either filter) runs each phase for a packet of samples before the next, so
//! that their dependency chains overlap; [`Context::sample`] runs them for one sample. Either
//! way a sample's value has the same bits.

use glam::{DVec3, Vec3};

use super::{Context, LitLight, SampleValue, Shadows};
use crate::geometry::{Frame, Hit, Ray};
use crate::render::estimator::LightQuery;
use crate::render::sampler::PixelPattern;
use crate::render::shading::Surface;
use crate::render::spectral::Scratch;
use crate::render::stats::Counters;

/// A camera sample before its ray is traced ([`Context::camera_ray`]): film position, ray,
/// pixel key and sample index.
#[derive(Clone, Copy, Debug)]
pub(in crate::render) struct CameraSample {
    pub film: (f64, f64),
    pub ray: Ray,
    pub key: u64,
    pub s: u32,
}

/// A camera ray's closest hit as [`Context::prepare`] leaves it for shading.
#[derive(Clone, Copy, Debug, Default)]
pub(in crate::render) struct Seen {
    /// The hit's distance (`None`: the ray missed).
    t: Option<f32>,
    /// The visible hit; `Err(())` for the unseen back of a one-sided surface.
    view: Option<Result<View, ()>>,
}

impl Seen {
    /// The visible hit, its shading frame and ω_o in it (`None`: a miss or an unseen back).
    #[inline(always)]
    pub(in crate::render) fn view(&self) -> Option<(&Hit, &Frame, Vec3)> {
        match &self.view {
            Some(Ok(v)) => Some((&v.hit, &v.frame, v.wo_l)),
            _ => None,
        }
    }

    /// ω_o in the visible hit's shading frame (zero when nothing visible was hit).
    #[inline(always)]
    pub(in crate::render) fn wo_l(&self) -> Vec3 {
        match &self.view {
            Some(Ok(v)) => v.wo_l,
            _ => Vec3::ZERO,
        }
    }
}

/// Where a sample stands after [`Context::light_phase`].
#[derive(Clone, Copy, Debug)]
pub(in crate::render) enum Stage {
    /// Its value.
    Done(SampleValue),
    /// A Phong-shaded hit on `material` whose lit lights are gathered, for
    /// [`Context::shade_phase`].
    Lit {
        /// The hit's material.
        material: usize,
    },
}

impl Default for Stage {
    fn default() -> Stage {
        Stage::Done(SampleValue::default())
    }
}

/// A visible camera hit: normals on the viewer's side, the shading frame, ω_o in it.
#[derive(Clone, Copy, Debug)]
struct View {
    hit: Hit,
    frame: Frame,
    wo_l: Vec3,
}

impl Context<'_> {
    /// The camera ray of sample `s` of pixel (px, py) (whose pattern is `pat`) and its film
    /// position.
    #[inline(always)]
    pub(in crate::render) fn camera_ray(&self, pat: &PixelPattern, px: u32, py: u32, s: u32) -> CameraSample {
        self.camera_ray_at(px, py, s, pat.position(s))
    }

    /// [`Context::camera_ray`] with the sample's position in the pixel, `(jx, jy)`, already
    /// drawn (the pixel loop draws a pixel's in batches, [`PixelPattern::positions`]).
    #[inline(always)]
    pub(in crate::render) fn camera_ray_at(
        &self,
        px: u32,
        py: u32,
        s: u32,
        (jx, jy): (f64, f64),
    ) -> CameraSample {
        let key = self.pixel_key(px, py);
        let film = (px as f64 + jx, py as f64 + jy);
        let (o, d) = self.rays.ray(film.0, film.1);
        CameraSample { film, ray: Ray::new(o.as_vec3(), d.as_vec3()), key, s }
    }

    /// The camera hit with normals on the viewer's side; `Err(())` for a covered but unseen
    /// (back-facing, one-sided) surface.
    #[inline(always)]
    pub(in crate::render) fn visible_hit(&self, ray: &Ray) -> Option<Result<(Hit, Vec3), ()>> {
        self.visible(ray, self.world.intersect_from(ray, &self.camera_origin))
    }

    /// [`Context::visible_hit`] of the camera ray `ray` whose closest hit is `hit`.
    #[inline(always)]
    fn visible(&self, ray: &Ray, hit: Option<Hit>) -> Option<Result<(Hit, Vec3), ()>> {
        let mut hit = hit?;
        let mat = &self.scene.materials[self.scene.objects[hit.object as usize].material];
        let wo = -ray.d.normalize();
        if hit.ng.dot(wo) <= 0.0 {
            if !mat.twosided {
                return Some(Err(()));
            }
            hit.ng = -hit.ng;
            hit.ns = -hit.ns;
        }
        Some(Ok((hit, wo)))
    }

    /// Sample `s` of pixel (px, py): XYZ under the scene's spectral mode.
    pub fn sample(
        &self,
        px: u32,
        py: u32,
        s: u32,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        self.sample_in(&self.pixel_pattern(px, py), px, py, s, scratch, counters)
    }

    /// [`Context::sample`] with the pixel's pattern `pat` ([`Context::pixel_pattern`]) already
    /// made: the pixel loop makes it once per pixel. The same bits as [`Context::sample`].
    pub fn sample_in(
        &self,
        pat: &PixelPattern,
        px: u32,
        py: u32,
        s: u32,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        let cs = self.camera_ray(pat, px, py, s);
        let hit = self.world.intersect_from(&cs.ray, &self.camera_origin);
        self.sample_hit(&cs, hit, scratch, counters)
    }

    /// The closest hits of up to [`LANES`](crate::geometry::packet::LANES) camera rays (`out[i]` for `rays[i]`), solved together
    /// ([`World::intersect_packet`]; the bits of one `intersect_from` per ray).
    #[inline(always)]
    pub(in crate::render) fn camera_hits(&self, rays: &[Ray], out: &mut [Option<Hit>]) {
        self.world.intersect_packet(rays, &self.camera_origin, out);
    }

    /// [`Context::sample_in`] after the camera ray of `cs` found `hit`: its value under the
    /// scene's lights.
    #[inline(always)]
    pub(in crate::render) fn sample_hit(
        &self,
        cs: &CameraSample,
        hit: Option<Hit>,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        let seen = self.prepare(&cs.ray, hit);
        self.sample_seen(cs, seen, scratch, counters)
    }

    /// What the shading of camera ray `ray` with closest hit `hit` starts from, before any
    /// light: the hit with its normals on the viewer's side, the shading frame and ω_o in it.
    /// A few dependent square roots and divisions per hit, which the pixel loop computes for a
    /// whole packet before shading its samples one by one, so that the packet's chains overlap.
    #[inline(always)]
    pub(in crate::render) fn prepare(&self, ray: &Ray, hit: Option<Hit>) -> Seen {
        let t = hit.as_ref().map(|h| h.t);
        let view = self.visible(ray, hit).map(|v| {
            v.map(|(hit, wo)| {
                let frame = hit.shading_frame();
                View { hit, frame, wo_l: frame.to_local(wo) }
            })
        });
        Seen { t, view }
    }

    /// [`Context::sample_hit`] from the camera ray's [`Context::prepare`]d hit: its
    /// [`Context::light_phase`], then (Phong surfaces) its [`Context::shade_phase`].
    #[inline(always)]
    pub(in crate::render) fn sample_seen(
        &self,
        cs: &CameraSample,
        seen: Seen,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        let mut lit = std::mem::take(&mut scratch.lit);
        let v = match self.light_phase(cs, &seen, &mut lit, true, scratch, counters) {
            Stage::Done(v) => v,
            Stage::Lit { material } => self.shade_phase(cs, &seen, material, &lit, None, scratch, counters),
        };
        scratch.lit = lit;
        v
    }

    /// The first part of a sample's shading: a camera ray that sees a light with extent, misses,
    /// or sees a one-sided back, or a surface shaded flat or Gouraud, is done; a Phong-shaded
    /// hit gathers the lights that reach it into `lit` (their shadow rays traced; with `gather`
    /// false it leaves that to the packet's [`Context::gather_packet`]) and waits for
    /// [`Context::shade_phase`]. The pixel loop runs this phase for a whole packet before the
    /// next, so that the samples' light sampling and shadow rays overlap.
    #[inline(always)]
    pub(in crate::render) fn light_phase(
        &self,
        cs: &CameraSample,
        seen: &Seen,
        lit: &mut Vec<LitLight>,
        gather: bool,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> Stage {
        let CameraSample { film, ref ray, key, s } = *cs;
        counters.camera_rays += 1;
        if self.direct.active() {
            let t = seen.t;
            if let Some(xyz) = self.direct.camera(self.scene, ray, t) {
                return Stage::Done(SampleValue { film, xyz, coverage: if t.is_some() { 1.0 } else { 0.0 } });
            }
        }
        let view = match &seen.view {
            None => return Stage::Done(SampleValue { film, xyz: DVec3::ZERO, coverage: 0.0 }),
            Some(Err(())) => {
                counters.camera_hits += 1;
                counters.back_facing_hits += 1;
                return Stage::Done(SampleValue { film, xyz: DVec3::ZERO, coverage: 1.0 });
            }
            Some(Ok(v)) => v,
        };
        counters.camera_hits += 1;
        let View { ref hit, ref frame, wo_l } = *view;
        let object = hit.object as usize;
        let material = self.scene.objects[object].material;
        if !matches!(self.surfaces[object], Surface::Phong) {
            return Stage::Done(self.shade_cached(film, (key, s), view, material, lit, scratch, counters));
        }
        if gather {
            self.gather_lights(hit, frame, wo_l, Shadows::Now, lit, counters);
        }
        Stage::Lit { material }
    }

    /// A flat- or Gouraud-shaded hit (`render::shading`), with what of its material and lights
    /// is still shaded per pixel: a mirror delta lobe, lights with extent.
    #[allow(clippy::too_many_arguments)]
    fn shade_cached(
        &self,
        film: (f64, f64),
        (key, s): (u64, u32),
        view: &View,
        material: usize,
        lit: &mut Vec<LitLight>,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        let View { ref hit, ref frame, wo_l } = *view;
        let (sc, est) = (self.scene, &self.estimator);
        let has_delta = self.plan.materials[material].delta.is_some();
        let mut xyz = crate::render::shading::shade(self, hit, scratch, counters);
        if has_delta || self.direct.active() {
            let wl = est.wavelengths(sc, key, s, self.spp());
            let brdf = self.plan.brdfs[material].as_ref();
            let pt = crate::render::direct::ShadingPoint { hit, frame, wo_l, material, brdf, wl: &wl };
            if has_delta {
                self.gather_lights(hit, frame, wo_l, Shadows::Now, lit, counters);
                xyz += self.spikes(material, wo_l, lit, &wl, scratch, counters);
                xyz += self.direct.mirror(self, &pt, scratch, counters);
            }
            if self.direct.active() {
                xyz += self.direct.shade(self, &pt, (key, s), scratch, counters);
            }
        }
        SampleValue { film, xyz, coverage: 1.0 }
    }

    /// The second part of a Phong-shaded sample's shading, after its [`Context::light_phase`]
    /// gathered `lit`: the BRDF under each lit light, the mirror delta lobe, lights with extent
    /// and ambient light. `values`: the lit lights' XYZ already estimated for the packet
    /// ([`Context::packet_light_values`], one per entry of `lit`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::render) fn shade_phase(
        &self,
        cs: &CameraSample,
        seen: &Seen,
        material: usize,
        lit: &[LitLight],
        values: Option<&[DVec3]>,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) -> SampleValue {
        let CameraSample { film, key, s, .. } = *cs;
        let Some(Ok(View { ref hit, ref frame, wo_l })) = seen.view else {
            return SampleValue { film, xyz: DVec3::ZERO, coverage: 0.0 };
        };
        let (sc, est) = (self.scene, &self.estimator);
        let has_delta = self.plan.materials[material].delta.is_some();
        let wl = est.wavelengths(sc, key, s, self.spp());
        let brdf = self.plan.brdfs[material].as_ref();
        let pt = crate::render::direct::ShadingPoint { hit, frame, wo_l, material, brdf, wl: &wl };
        // no call at all in a scene without textures (nor below without lights with extent),
        // and no drop either: the point is held only where it was looked up
        let looked_up;
        let tex = if self.textures.is_empty() {
            None
        } else {
            looked_up = self.textures.point(sc, self.world, hit, film, counters);
            looked_up.as_ref()
        };
        let mut xyz = DVec3::ZERO;
        match values {
            Some(values) => {
                for (l, v) in lit.iter().zip(values) {
                    xyz += l.g * *v;
                }
            }
            None => {
                for l in lit {
                    let q = LightQuery { material, brdf, light: l, wo: wo_l, texture: tex };
                    xyz += l.g * est.light_xyz(sc, q, &wl, scratch, counters);
                }
            }
        }
        if has_delta {
            xyz += self.spikes(material, wo_l, lit, &wl, scratch, counters);
            xyz += self.direct.mirror(self, &pt, scratch, counters);
        }
        if self.direct.active() {
            xyz += self.direct.shade(self, &pt, (key, s), scratch, counters);
        }
        xyz += est.ambient(material, &wl, counters);
        SampleValue { film, xyz, coverage: 1.0 }
    }
}
