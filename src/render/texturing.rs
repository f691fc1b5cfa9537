//! Texture lookups at camera hits: the uv footprint of the pixel and the [`TexturePoint`] the
//! estimator reads (taps per textured parameter and, where needed, the per-hit BRDF instance).
//!
//! The footprint is a finite-difference ray differential (Igehy 1999, "Tracing Ray
//! Differentials", SIGGRAPH; pbrt-v4 §10.1.1 estimates the same derivatives from the camera's
//! spread): the camera rays through the film point one pixel right and one pixel down are
//! traced, and where they meet the same object, ∂uv/∂x and ∂uv/∂y are their uv minus the
//! hit's (the other neighbour, negated, when the first misses; 0 when both miss, i.e. at a
//! silhouette the lookup is as sharp as level 0). uv components that wrap on the shape (a
//! sphere's u, a disk's v) take the shorter way round. The work is done only for materials
//! with textures: a scene without textures traces no extra ray and looks nothing up.

use std::sync::Arc;

use glam::{DVec2, Vec2};

use super::stats::Counters;
use crate::brdf::Brdf;
use crate::error::{Error, InputError};
use crate::geometry::{Hit, Ray, World};
use crate::plan::Plan;
use crate::scene::{Scene, ShadingMode, ShapeDesc, SpectralMode};
use crate::texture::brdf::TexturedBrdf;
use crate::texture::material::PointTaps;
use crate::texture::{MaterialTextures, UvTransform};

/// What the estimator reads at a textured hit.
#[derive(Clone, Debug)]
pub struct TexturePoint {
    /// Taps of every textured parameter.
    pub taps: PointTaps,
    /// The texel instances of a textured scalar and their weights (empty: the recipe's
    /// instance); `auto` shades each and blends.
    pub parts: Vec<(f32, Arc<dyn Brdf>)>,
    /// The per-wavelength modes: the BRDF at the point ([`TexturedBrdf`]).
    pub brdf: Option<Arc<dyn Brdf>>,
}

/// The scene's textured materials and each object's uv map.
#[derive(Debug, Default)]
pub struct SceneTextures {
    materials: Vec<Option<Arc<MaterialTextures>>>,
    /// Per object: its uv transform and which uv components wrap on its shape.
    objects: Vec<(UvTransform, [bool; 2])>,
    /// Build the per-hit [`TexturedBrdf`] (the per-wavelength modes).
    always_instance: bool,
    /// The plan's BRDF of each material (an untextured part of a per-hit instance).
    brdfs: Vec<Arc<dyn Brdf>>,
}

impl SceneTextures {
    /// The textures of `scene`, or an error for what textured materials do not support yet.
    pub fn new(scene: &Scene, plan: &Plan) -> Result<SceneTextures, Error> {
        let materials: Vec<_> = scene.materials.iter().map(|m| m.textures.clone()).collect();
        if materials.iter().all(Option::is_none) {
            return Ok(SceneTextures::default());
        }
        let refuse = |m: &str, why: &str| {
            Err(Error::Input(
                InputError::msg(format!("textured material `{m}`: {why}")).in_file(scene.source.clone()),
            ))
        };
        for (mi, m) in scene.materials.iter().enumerate() {
            let Some(t) = &m.textures else { continue };
            if matches!(plan.mode, SpectralMode::Rgb { .. }) {
                return refuse(&m.name, "the rgb comparison modes do not read textures");
            }
            if scene.lights.iter().any(|l| l.kind.is_sampled()) {
                return refuse(&m.name, "textured materials are lit by point and directional lights only");
            }
            if t.textured_albedo && scene.ambient.is_some() && m.ka.is_none() {
                return refuse(&m.name, "under ambient light a textured albedo needs an explicit `ka`");
            }
            for o in scene.objects.iter().filter(|o| o.material == mi) {
                if o.shading_mode(&scene.settings) != ShadingMode::Phong {
                    return refuse(&m.name, "textured objects are shaded `phong` (per pixel)");
                }
            }
        }
        let objects = scene
            .objects
            .iter()
            .map(|o| {
                let wraps = match o.shape {
                    ShapeDesc::Sphere { .. } if o.tessellation(&scene.settings).is_none() => [true, false],
                    ShapeDesc::Disk => [false, true],
                    _ => [false, false],
                };
                (o.uv_transform, wraps)
            })
            .collect();
        Ok(SceneTextures {
            materials,
            objects,
            always_instance: plan.mode != SpectralMode::Auto,
            brdfs: plan.brdfs.clone(),
        })
    }

    /// Whether the scene has no textures (then [`SceneTextures::point`] is always `None`, and
    /// the renderer does not call it).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    /// The texture point of `hit` (seen through film position `film`), `None` for an untextured
    /// material; counted in `texture.lookups` / `texture.instances`.
    pub fn point(
        &self,
        scene: &Scene,
        world: &World,
        hit: &Hit,
        film: (f64, f64),
        counters: &mut Counters,
    ) -> Option<TexturePoint> {
        let object = hit.object as usize;
        let mt = self.materials.get(scene.objects[object].material)?.as_ref()?;
        let untextured = &self.brdfs[scene.objects[object].material];
        let (map, wraps) = self.objects[object];
        let uv = map.apply(hit.uv.as_dvec2());
        let duv = [
            self.derivative(scene, world, hit, film, (1.0, 0.0), wraps),
            self.derivative(scene, world, hit, film, (0.0, 1.0), wraps),
        ];
        let duv = [map.apply_linear(duv[0]), map.apply_linear(duv[1])];
        let taps = mt.lookup(uv, duv);
        counters.texture_lookups += mt.textured.len() as u64;
        let parts = mt.parts(&taps);
        let brdf = self.always_instance.then(|| {
            counters.texture_instances += 1;
            let parts = if parts.is_empty() { vec![(1.0, untextured.clone())] } else { parts.clone() };
            Arc::new(TexturedBrdf { parts, spectra: mt.term_spectra(&taps) }) as Arc<dyn Brdf>
        });
        Some(TexturePoint { taps, parts, brdf })
    }

    /// ∂uv along film direction `step` (one pixel), from the neighbouring camera ray.
    fn derivative(
        &self,
        scene: &Scene,
        world: &World,
        hit: &Hit,
        film: (f64, f64),
        step: (f64, f64),
        wraps: [bool; 2],
    ) -> DVec2 {
        for sign in [1.0, -1.0] {
            let (o, d) = scene.camera.ray(film.0 + sign * step.0, film.1 + sign * step.1);
            let Some(h) = world.intersect(&Ray::new(o.as_vec3(), d.as_vec3())) else { continue };
            if h.object != hit.object {
                continue;
            }
            let mut d = (h.uv - hit.uv).as_dvec2() * sign;
            for (c, w) in [&mut d.x, &mut d.y].into_iter().zip(wraps) {
                if w {
                    *c -= c.round();
                }
            }
            return d;
        }
        DVec2::ZERO
    }
}

/// `uv` of a hit as f64 (the texture's coordinates).
pub fn hit_uv(uv: Vec2) -> DVec2 {
    uv.as_dvec2()
}
