//! Whether the lights with extent block a shadow ray (each light's surface, its pdf and its
//! sampling are `scene::light_surface`).
//!
//! **Emitters occlude.** An area light's surface is opaque: a shadow ray toward any light
//! (point, directional, another area light, the environment) that crosses an emitter's surface
//! is blocked, whichever side of it faces the ray. Without this, light sampling would see an
//! environment or a second area light *through* an emitter while the BRDF sample along the same
//! direction stops at the emitter's surface ([`super::direct`]): the two MIS strategies would
//! estimate different integrals. Camera and BRDF rays already stop at the nearest emitter.
//! An emitter lying exactly at a shadow ray's end (the sampled point itself) is outside the
//! ray's range `(0, 1 − ε)` (pbrt-v4's `ShadowEpsilon`, [`crate::geometry::SHADOW_EPSILON`]);
//! rounded to f32 far from the origin, a ray toward a light's own sample can appear to cross
//! the light before its end, so a flat light is not tested at all for the shadow rays toward
//! its own samples and a mesh light is tested short of the end by that rounding
//! ([`emitters_block_toward`]).

use crate::geometry::Ray;
use crate::scene::Scene;

/// Whether the surface of any area or mesh light in `lights` (indices into `scene.lights`) lies
/// on the shadow ray `ray` within its range.
pub fn emitters_block(scene: &Scene, lights: &[usize], ray: &Ray) -> bool {
    if lights.is_empty() || !ray.is_valid() {
        return false;
    }
    lights.iter().any(|&li| scene.lights[li].surface_blocks(ray))
}

/// [`emitters_block`] for a shadow ray toward a point sampled on light `target` (an index into
/// `scene.lights`): that light's own surface is tested by
/// [`Light::surface_blocks_own_sample`](crate::scene::Light::surface_blocks_own_sample) (a
/// flat light cannot block a segment that ends on it; a mesh light's test stops short of the
/// end by the f32 rounding).
pub fn emitters_block_toward(scene: &Scene, lights: &[usize], ray: &Ray, target: usize) -> bool {
    if lights.is_empty() || !ray.is_valid() {
        return false;
    }
    lights.iter().any(|&li| {
        let l = &scene.lights[li];
        if li == target { l.surface_blocks_own_sample(ray) } else { l.surface_blocks(ray) }
    })
}

/// Indices of the lights of `scene` whose surfaces block light (area and mesh lights).
pub fn occluding_lights(scene: &Scene) -> Vec<usize> {
    scene.lights.iter().enumerate().filter(|(_, l)| l.has_surface()).map(|(i, _)| i).collect()
}
