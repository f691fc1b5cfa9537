//! A packet's point and directional lights, gathered and shaded together.
//!
//! * Gathering ([`Context::gather_packet`]): a light at a time for every Phong hit of the
//!   packet, the point light's f64 steps of `Light::sample` (the direction `p_light − p`, its
//!   length, the unit direction, the attenuation) as one array operation over the lanes in the
//!   scalar order, then per lane the tests and the shadow ray of `Context::gather_lights`. The
//!   lanes' square roots and divisions overlap instead of forming one chain per sample, and
//!   each lane's lit lights are the ones `gather_lights` finds, in its order (the shadow rays
//!   that wait for the BVH are queued per light, which `Context::test_deferred` sorts by light
//!   anyway).
//! * Shading, under the exact (`auto`) estimator: after the light phase every (sample, lit
//!   light) pair of the packet's Phong hits is grouped by material and goes through
//!   [`Exact::shade_lanes`](crate::render::estimator::Exact::shade_lanes) up to eight at a
//!   time, so that a model whose lobe runs as array operations
//!   ([`Brdf::term_weights_lanes`](crate::brdf::Brdf::term_weights_lanes)) evaluates eight
//!   pairs per call. Each pair's XYZ has the bits of `Estimator::light_xyz` for it, and the
//!   shade phase sums them in the order of the lit lights.
//!
//! So the image has the bits of one sample at a time (`tests/render_packets.rs`).

use glam::{DVec3, Vec3};

use super::{Context, Deferred, LitLight, Seen, Stage};
use crate::brdf::LANES;
use crate::render::spectral::Scratch;
use crate::render::stats::Counters;
use crate::scene::{LightKind, LightSample};

// the pixel loop's packets (`geometry::packet::LANES` samples) are gathered and shaded here
const _: () = assert!(crate::geometry::packet::LANES == LANES);

/// The lit lights' XYZ of a packet's samples (with unit geometric factor): sample k's lit
/// light j at `xyz[start[k] + j]`.
#[derive(Debug, Default)]
pub(in crate::render) struct LightValues {
    xyz: Vec<DVec3>,
    start: [usize; LANES + 1],
}

impl LightValues {
    /// Sample `k`'s values, one per lit light.
    #[inline(always)]
    pub(in crate::render) fn of(&self, k: usize) -> &[DVec3] {
        &self.xyz[self.start[k]..self.start[k + 1]]
    }
}

/// Up to [`LANES`] queries of one material on their way to `Exact::shade_lanes`, with the slot
/// of `LightValues::xyz` each answer goes to.
struct Chunk {
    wi: [Vec3; LANES],
    wo: [Vec3; LANES],
    light: [usize; LANES],
    slot: [usize; LANES],
    len: usize,
}

impl Context<'_> {
    /// The lit lights of the packet's samples whose stage is [`Stage::Lit`] (their entries of
    /// `lits`; the others are left as they are), with their shadow rays tested or, for the BVH,
    /// queued in `deferred`: per sample the lights and order of `Context::gather_lights`.
    pub(in crate::render) fn gather_packet(
        &self,
        stages: &[Stage],
        seen: &[Seen],
        lits: &mut [Vec<LitLight>],
        deferred: &mut Deferred,
        counters: &mut Counters,
    ) {
        let n = stages.len().min(LANES);
        let mut on = [false; LANES];
        let mut p = [[0.0f64; LANES]; 3];
        for k in 0..n {
            if !matches!(stages[k], Stage::Lit { .. }) {
                continue;
            }
            lits[k].clear();
            if let Some((hit, _, wo_l)) = seen[k].view()
                && wo_l.z > 0.0
            {
                on[k] = true;
                let q = hit.p.as_dvec3();
                (p[0][k], p[1][k], p[2][k]) = (q.x, q.y, q.z);
            }
        }
        if !on.contains(&true) {
            return;
        }
        for (li, light) in self.scene.lights.iter().enumerate() {
            if light.kind.is_sampled() {
                continue;
            }
            let samples = light_samples(light, &p);
            for k in 0..n {
                let Some((hit, frame, _)) = seen[k].view().filter(|_| on[k]) else { continue };
                // read in place: a copy's 16-byte stores would stall the unaligned load of
                // `wi.y, wi.z` that `reaching` begins with (no store-to-load forwarding)
                let sampled;
                let ls = match &samples[k] {
                    Some(ls) => ls,
                    None => {
                        sampled = light.sample(hit.p.as_dvec3());
                        &sampled
                    }
                };
                let Some(wi_l) = self.reaching(hit, frame, ls) else { continue };
                let lit = &mut lits[k];
                if self.blocked_or_deferred(hit, li, ls, lit.len(), Some((&mut *deferred, k)), counters) {
                    continue;
                }
                lit.push(LitLight { light: li, wi_l, g: ls.value * wi_l.z as f64, distance: ls.distance });
            }
        }
    }

    /// Whether the packet's lit lights are shaded together ([`Context::packet_light_values`]):
    /// the exact estimator, and no textures (a textured point's BRDF is its texels').
    #[inline]
    pub(in crate::render) fn shades_lights_in_lanes(&self) -> bool {
        self.estimator.exact().is_some() && self.textures.is_empty()
    }

    /// The XYZ of every lit light of the packet's samples whose stage is [`Stage::Lit`], a
    /// material at a time, up to eight queries per [`Exact::shade_lanes`] call; the other
    /// samples have no values.
    ///
    /// [`Exact::shade_lanes`]: crate::render::estimator::Exact::shade_lanes
    pub(in crate::render) fn packet_light_values(
        &self,
        stages: &[Stage],
        seen: &[Seen],
        lits: &[Vec<LitLight>],
        values: &mut LightValues,
        scratch: &mut Scratch,
        counters: &mut Counters,
    ) {
        let Some(exact) = self.estimator.exact() else { return };
        let n = stages.len().min(LANES);
        let mut pending = [None; LANES];
        values.start[0] = 0;
        for k in 0..n {
            let mut len = 0;
            if let Stage::Lit { material } = stages[k] {
                len = lits[k].len();
                pending[k] = Some(material);
            }
            values.start[k + 1] = values.start[k] + len;
        }
        values.xyz.clear();
        values.xyz.resize(values.start[n], DVec3::ZERO);
        let mut c = Chunk {
            wi: [Vec3::ZERO; LANES],
            wo: [Vec3::ZERO; LANES],
            light: [0; LANES],
            slot: [0; LANES],
            len: 0,
        };
        let mut shade = |c: &mut Chunk, material: usize, xyz: &mut [DVec3]| {
            let (m, brdf) = (c.len, self.plan.brdfs[material].as_ref());
            let mut out = [DVec3::ZERO; LANES];
            let f = &mut scratch.f;
            exact.shade_lanes(brdf, material, (&c.wi[..m], &c.wo[..m]), &c.light[..m], &mut out, f, counters);
            for (&slot, v) in c.slot[..m].iter().zip(out) {
                xyz[slot] = v;
            }
            c.len = 0;
        };
        while let Some(material) = pending[..n].iter().find_map(|&m| m) {
            for k in 0..n {
                if pending[k] != Some(material) {
                    continue;
                }
                pending[k] = None;
                let wo = seen[k].wo_l();
                for (j, l) in lits[k].iter().enumerate() {
                    let i = c.len;
                    (c.wi[i], c.wo[i], c.light[i], c.slot[i]) = (l.wi_l, wo, l.light, values.start[k] + j);
                    c.len += 1;
                    if c.len == LANES {
                        shade(&mut c, material, &mut values.xyz);
                    }
                }
            }
            if c.len > 0 {
                shade(&mut c, material, &mut values.xyz);
            }
        }
    }
}

/// `light.sample(p)` of a point light at every lane's point `p` (by coordinate), each lane's
/// bits: the f64 steps as array operations in `Light::sample`'s order. `None` for a lane whose
/// point is on the light (its guard) and for every lane of another kind of light (the caller
/// runs `Light::sample` there).
#[inline]
fn light_samples(light: &crate::scene::Light, p: &[[f64; LANES]; 3]) -> [Option<LightSample>; LANES] {
    let LightKind::Point { position } = light.kind else { return [None; LANES] };
    let lanes = |f: &dyn Fn(usize) -> f64| -> [f64; LANES] {
        let mut a = [0.0; LANES];
        for (i, a) in a.iter_mut().enumerate() {
            *a = f(i);
        }
        a
    };
    let (vx, vy, vz) = (
        lanes(&|i| position.x - p[0][i]),
        lanes(&|i| position.y - p[1][i]),
        lanes(&|i| position.z - p[2][i]),
    );
    let d = lanes(&|i| ((vx[i] * vx[i] + vy[i] * vy[i]) + vz[i] * vz[i]).sqrt());
    let (wx, wy, wz) = (lanes(&|i| vx[i] / d[i]), lanes(&|i| vy[i] / d[i]), lanes(&|i| vz[i] / d[i]));
    let value = lanes(&|i| light.scale * light.attenuation.factor(d[i]));
    let mut out = [None; LANES];
    for i in 0..LANES {
        if d[i] > 0.0 {
            out[i] = Some(LightSample {
                wi: DVec3::new(wx[i], wy[i], wz[i]),
                distance: d[i],
                value: value[i],
                p_light: Some(position),
            });
        }
    }
    out
}
