//! Shadow rays: which light samples trace one, and a packet's mesh tests run together.
//!
//! A shadow ray is blocked when an analytic shape or a mesh triangle the plan lists
//! (`plan::shadows`) lies on it, or the surface of an area or mesh light does
//! (`render::emitter_hits`). Alone, a ray runs those tests at once ([`Context::blocked`]). In a
//! packet's light phase the analytic shapes are still tested at once, but a ray that must
//! also go through the BVH waits ([`Deferred`]); once every sample of the packet has gathered
//! its lights, the waiting rays go through the BVH together, eight at a time and grouped by
//! light, so that each group converges on one point (`MeshBvh::occluded_packet`: every ray's
//! answer is its own traversal's). The verdicts are the single-ray ones and the order of the
//! lit lights is kept, so the image has the same bits.

use super::{Context, LitLight};
use crate::geometry::{Hit, Ray};
use crate::render::emitter_hits::emitters_block;
use crate::render::stats::Counters;
use crate::scene::LightSample;

/// Whether [`Context::gather_lights`] tests its lights' shadow rays (a packet's samples gather
/// theirs in `Context::gather_packet`, which queues the BVH's for [`Context::test_deferred`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shadows {
    /// Not at all (Gouraud with per-pixel shadows tests them later).
    Skip,
    /// Each at once ([`Context::blocked`]).
    Now,
}

/// Shadow rays of a packet's samples waiting for their mesh test, with the lit light each
/// one decides.
#[derive(Debug, Default)]
pub struct Deferred {
    rays: Vec<Ray>,
    /// Per ray: (light, sample, index of its entry in the sample's lit lights).
    owners: Vec<(usize, usize, usize)>,
    /// Scratch: the rays by light, their answers, and each ray's verdict.
    order: Vec<usize>,
    sorted: Vec<Ray>,
    answers: Vec<bool>,
    blocked: Vec<bool>,
}

impl Context<'_> {
    /// The shadow ray toward light `li`, sampled at `hit` as `ls`, if the plan traces one
    /// (counting the ray, or its skip, and the objects its test leaves out).
    fn shadow_ray(&self, hit: &Hit, li: usize, ls: &LightSample, counters: &mut Counters) -> Option<Ray> {
        if !self.plan.shadows[hit.object as usize][li] {
            if self.scene.settings.shadows {
                counters.skipped_shadow_rays += 1;
            }
            return None;
        }
        counters.shadow_rays += 1;
        counters.skipped_shadow_tests += self.occluders[hit.object as usize][li].left_out() as u64;
        let moved;
        let from = match self.terminator_fix(hit).then(|| self.world.terminator_origin(hit)).flatten() {
            Some(p) => {
                // Hanika 2021: only the origin moves, above the facet on the implied smooth
                // surface; its error bound grows by the f32 rounding of the offset point, and
                // the epsilon step follows the shading normal (the side the light is on)
                let p_error = hit.p_error + p.abs() * crate::geometry::gamma(4);
                moved = Hit { p, p_error, ng: hit.ns, ..*hit };
                &moved
            }
            None => hit,
        };
        Some(match ls.p_light {
            Some(p) => from.spawn_ray_to(p.as_vec3()),
            None => from.spawn_ray(ls.wi.as_vec3()),
        })
    }

    /// Whether light `li`, sampled at `hit` as `ls`, is blocked (counting the ray, or its skip).
    pub(in crate::render) fn blocked(
        &self,
        hit: &Hit,
        li: usize,
        ls: &LightSample,
        counters: &mut Counters,
    ) -> bool {
        self.blocked_or_deferred(hit, li, ls, 0, None, counters)
    }

    /// [`Context::blocked`], except that with `defer` (the queue, the packet's sample) a ray
    /// that must go through the BVH and is not blocked by an analytic shape is queued (for the
    /// light that will be entry `entry` of the sample's lit lights) and counts as not blocked
    /// until [`Context::test_deferred`].
    pub(super) fn blocked_or_deferred(
        &self,
        hit: &Hit,
        li: usize,
        ls: &LightSample,
        entry: usize,
        defer: Option<(&mut Deferred, usize)>,
        counters: &mut Counters,
    ) -> bool {
        let Some(ray) = self.shadow_ray(hit, li, ls, counters) else {
            return false;
        };
        // only what the plan says may block; the surfaces of area lights are opaque too
        let among = &self.occluders[hit.object as usize][li];
        match defer {
            Some((d, sample)) if among.meshes() && ray.is_valid() => {
                if self.world.occluded_by_shapes(&ray, among) {
                    return true;
                }
                d.owners.push((li, sample, entry));
                d.rays.push(ray);
                false
            }
            _ => {
                self.world.occluded_among(&ray, among)
                    || emitters_block(self.scene, &self.direct.occluders, &ray)
            }
        }
    }

    /// The queued rays' mesh tests, a packet at a time (grouped by light), then the light
    /// surfaces of those that pass; each blocked ray's light leaves its sample's lit lights.
    pub(in crate::render) fn test_deferred(&self, d: &mut Deferred, lits: &mut [Vec<LitLight>]) {
        let n = d.rays.len();
        if n == 0 {
            return;
        }
        d.order.clear();
        d.order.extend(0..n);
        d.order.sort_by_key(|&i| d.owners[i].0);
        d.sorted.clear();
        d.sorted.extend(d.order.iter().map(|&i| d.rays[i]));
        d.answers.clear();
        d.answers.resize(n, false);
        self.world.occluded_by_meshes(&d.sorted, &mut d.answers);
        d.blocked.clear();
        d.blocked.resize(n, false);
        for (&i, &meshes) in d.order.iter().zip(&d.answers) {
            d.blocked[i] = meshes || emitters_block(self.scene, &self.direct.occluders, &d.rays[i]);
        }
        // last queued first: a sample's entries were queued in increasing order
        for i in (0..n).rev() {
            if d.blocked[i] {
                let (light, sample, entry) = d.owners[i];
                debug_assert_eq!(lits[sample][entry].light, light, "the lit lights changed while queued");
                lits[sample].remove(entry);
            }
        }
        d.rays.clear();
        d.owners.clear();
    }
}
