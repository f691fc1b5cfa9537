//! A packet's lit lights under the exact (`auto`) estimator, shaded together: after the light
//! phase every (sample, lit light) pair of the packet's Phong hits is grouped by material and
//! goes through [`Exact::shade_lanes`](crate::render::estimator::Exact::shade_lanes) up to
//! eight at a time, so that a model whose lobe runs as array operations
//! ([`Brdf::term_weights_lanes`](crate::brdf::Brdf::term_weights_lanes)) evaluates eight pairs
//! per call. Each pair's XYZ has the bits of `Estimator::light_xyz` for it, and the shade phase
//! sums them in the order of the lit lights, so the image has the bits of one sample at a time.

use glam::{DVec3, Vec3};

use super::{Context, LitLight, Seen, Stage};
use crate::brdf::LANES;
use crate::render::spectral::Scratch;
use crate::render::stats::Counters;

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
