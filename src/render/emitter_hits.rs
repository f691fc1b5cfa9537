//! What rays meet of the lights with extent: the emitting surface a ray hits (area shapes and
//! emitting meshes), its light-sampling pdf, and whether emitters block a shadow ray.
//!
//! **Emitters occlude.** An area light's surface is opaque: a shadow ray toward any light
//! (point, directional, another area light, the environment) that crosses an emitter's surface
//! is blocked, whichever side of it faces the ray. Without this, light sampling would see an
//! environment or a second area light *through* an emitter while the BRDF sample along the same
//! direction stops at the emitter's surface ([`super::direct`]): the two MIS strategies would
//! estimate different integrals. Camera and BRDF rays already stop at the nearest emitter.
//! An emitter lying exactly at a shadow ray's end (the sampled point itself) is outside the
//! ray's range `(0, 1 − ε)` (pbrt-v4's `ShadowEpsilon`, [`crate::geometry::SHADOW_EPSILON`]).

use glam::DVec3;

use crate::geometry::Ray;
use crate::scene::emitter::ShapeHit;
use crate::scene::{Light, LightKind, Scene};

/// Where the ray `o + t·d` (`t_min < t < t_max`, f64) meets light `light`'s surface, for area
/// and mesh lights (`None` for every other kind).
#[inline]
pub fn intersect_light(light: &Light, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<ShapeHit> {
    match light.kind {
        LightKind::Area { shape, .. } => shape.intersect(o, d, t_min, t_max),
        LightKind::Mesh { .. } => light.mesh.as_ref()?.intersect(o, d, t_min, t_max),
        _ => None,
    }
}

/// The light-sampling solid-angle pdf, at `p`, of the direction `wi` that met light `light`'s
/// surface at `hit` (area and mesh lights; 0 otherwise).
#[inline]
pub fn light_pdf(light: &Light, p: DVec3, wi: DVec3, hit: &ShapeHit) -> f64 {
    match light.kind {
        LightKind::Area { shape, .. } => shape.pdf(p, wi, hit),
        LightKind::Mesh { .. } => light.mesh.as_ref().map_or(0.0, |m| m.pdf(p, wi, hit)),
        _ => 0.0,
    }
}

/// Whether the surface of any area or mesh light in `lights` (indices into `scene.lights`) lies
/// on the shadow ray `ray` within its range.
pub fn emitters_block(scene: &Scene, lights: &[usize], ray: &Ray) -> bool {
    if lights.is_empty() || !ray.is_valid() {
        return false;
    }
    let (o, d) = (ray.o.as_dvec3(), ray.d.as_dvec3());
    let (t_min, t_max) = (ray.t_min as f64, ray.t_max as f64);
    lights.iter().any(|&li| {
        let l = &scene.lights[li];
        match l.kind {
            LightKind::Area { shape, .. } => shape.intersect(o, d, t_min, t_max).is_some(),
            LightKind::Mesh { .. } => {
                l.mesh.as_ref().is_some_and(|m| m.occludes(ray.o, ray.d, ray.t_min, ray.t_max))
            }
            _ => false,
        }
    })
}

/// Indices of the lights of `scene` whose surfaces block light (area and mesh lights).
pub fn occluding_lights(scene: &Scene) -> Vec<usize> {
    scene
        .lights
        .iter()
        .enumerate()
        .filter(|(_, l)| matches!(l.kind, LightKind::Area { .. } | LightKind::Mesh { .. }))
        .map(|(i, _)| i)
        .collect()
}
