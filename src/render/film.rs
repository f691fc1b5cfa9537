//! The film: per-pixel XYZ (f64) and coverage, reconstructed from stratified samples with the
//! box filter (pixel-area average) or Mitsuba's Gaussian (σ = 0.5 px, radius 2 px).
//!
//! A tile renders its own pixels' samples plus, for the Gaussian, those of a 2-pixel apron, and
//! reduces each pixel over its neighbourhood in row-major source order: the result does not
//! depend on where tile boundaries fall.

use glam::DVec3;

use super::integrator::{CameraSample, Context, Deferred, LightValues, LitLight, SampleValue, Seen, Stage};
use super::spectral::Scratch;
use super::stats::Counters;
use super::{filter_apron, gaussian_weight};
use crate::geometry::packet::LANES;
use crate::geometry::{Hit, Ray};
use crate::output::LinearImage;
use crate::scene::Filter;

/// A finished image in XYZ (Y = 1 for a unit constant radiance).
#[derive(Clone, Debug)]
pub struct Film {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major XYZ per pixel, top row first.
    pub xyz: Vec<DVec3>,
    /// Row-major coverage per pixel (the fraction of samples that hit geometry).
    pub alpha: Vec<f64>,
}

/// One tile's pixels.
#[derive(Clone, Debug)]
pub struct TileResult {
    /// Left column of the tile.
    pub x0: u32,
    /// Top row of the tile.
    pub y0: u32,
    /// Width in pixels.
    pub w: u32,
    /// Height in pixels.
    pub h: u32,
    /// Row-major XYZ of the tile's pixels.
    pub xyz: Vec<DVec3>,
    /// Row-major coverage of the tile's pixels.
    pub alpha: Vec<f64>,
}

impl Film {
    /// A black film, no coverage.
    pub fn new(width: usize, height: usize) -> Film {
        Film { width, height, xyz: vec![DVec3::ZERO; width * height], alpha: vec![0.0; width * height] }
    }

    /// Copy a finished tile into place.
    pub fn put_tile(&mut self, t: &TileResult) {
        for y in 0..t.h as usize {
            for x in 0..t.w as usize {
                let dst = (t.y0 as usize + y) * self.width + t.x0 as usize + x;
                self.xyz[dst] = t.xyz[y * t.w as usize + x];
                self.alpha[dst] = t.alpha[y * t.w as usize + x];
            }
        }
    }

    /// The XYZ of pixel (x, y).
    pub fn at(&self, x: usize, y: usize) -> DVec3 {
        self.xyz[y * self.width + x]
    }

    /// Linear sRGB (IEC matrix) image for output, optionally with alpha and the XYZ layer.
    pub fn to_image(&self, alpha: bool, xyz: bool, metadata: Vec<(String, String)>) -> LinearImage {
        let f = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
        LinearImage {
            width: self.width,
            height: self.height,
            rgb: self.xyz.iter().map(|&p| f(super::to_linear_srgb(p))).collect(),
            alpha: alpha.then(|| self.alpha.iter().map(|&a| a as f32).collect()),
            xyz: xyz.then(|| self.xyz.iter().map(|&p| f(p)).collect()),
            metadata,
        }
    }
}

/// Camera samples on their way through the integrator in packets of [`LANES`]: their closest
/// hits are solved together (`Context::camera_hits`), then each phase of their shading runs for
/// the whole packet before the next (`Context::prepare`, `light_phase`, `shade_phase`), so that
/// the samples' dependency chains overlap. Finished samples are handed back in the order they
/// came, each with its tag, so a film that sums or splats them in that order has the bits of
/// one sample at a time.
struct Packets<'c, 'a, T> {
    ctx: &'c Context<'a>,
    packet: Vec<(T, CameraSample)>,
    rays: Vec<Ray>,
    hits: [Option<Hit>; LANES],
    seen: [Seen; LANES],
    stages: [Stage; LANES],
    lits: [Vec<LitLight>; LANES],
    /// The packet's shadow rays that wait for the BVH (tested together after the light phase).
    deferred: Deferred,
    /// Whether the lit lights are shaded for the whole packet at once, and their values.
    lanes: bool,
    values: LightValues,
    scratch: Scratch,
    counters: Counters,
}

impl<'c, 'a, T: Copy> Packets<'c, 'a, T> {
    fn new(ctx: &'c Context<'a>) -> Self {
        Packets {
            ctx,
            packet: Vec::with_capacity(LANES),
            rays: Vec::with_capacity(LANES),
            hits: [None; LANES],
            seen: Default::default(),
            stages: Default::default(),
            lits: Default::default(),
            deferred: Deferred::default(),
            lanes: ctx.shades_lights_in_lanes(),
            values: LightValues::default(),
            scratch: ctx.scratch(),
            counters: Counters::default(),
        }
    }

    /// Queue camera sample `cs` with `tag`; a full packet is traced and shaded, its samples
    /// handed to `done`.
    #[inline(always)]
    fn push(&mut self, tag: T, cs: CameraSample, done: &mut impl FnMut(T, SampleValue)) {
        self.rays.push(cs.ray);
        self.packet.push((tag, cs));
        if self.packet.len() == LANES {
            self.flush(done);
        }
    }

    /// Trace and shade the queued samples, handing each to `done` in queue order.
    fn flush(&mut self, done: &mut impl FnMut(T, SampleValue)) {
        let (ctx, n) = (self.ctx, self.rays.len());
        ctx.camera_hits(&self.rays, &mut self.hits[..n]);
        for k in 0..n {
            self.seen[k] = ctx.prepare(&self.rays[k], self.hits[k].take());
        }
        for k in 0..n {
            let (cs, lit) = (&self.packet[k].1, &mut self.lits[k]);
            let (seen, scratch, counters) = (&self.seen[k], &mut self.scratch, &mut self.counters);
            self.stages[k] = ctx.light_phase(cs, seen, lit, false, scratch, counters);
        }
        let (stages, seen, lits) = (&self.stages[..n], &self.seen[..n], &mut self.lits[..n]);
        ctx.gather_packet(stages, seen, lits, &mut self.deferred, &mut self.counters);
        ctx.test_deferred(&mut self.deferred, &mut self.lits[..n]);
        if self.lanes {
            let (stages, seen, lits) = (&self.stages[..n], &self.seen[..n], &self.lits[..n]);
            ctx.packet_light_values(
                stages,
                seen,
                lits,
                &mut self.values,
                &mut self.scratch,
                &mut self.counters,
            );
        }
        for (k, (tag, cs)) in self.packet.drain(..).enumerate() {
            let smp = match self.stages[k] {
                Stage::Lit { material } => {
                    let (seen, lit) = (&self.seen[k], &self.lits[k]);
                    let values = self.lanes.then(|| self.values.of(k));
                    ctx.shade_phase(&cs, seen, material, lit, values, &mut self.scratch, &mut self.counters)
                }
                Stage::Done(v) => v,
            };
            done(tag, smp);
        }
        self.rays.clear();
    }
}

/// Render the tile at (x0, y0) of size w × h.
pub fn render_tile(ctx: &Context, x0: u32, y0: u32, w: u32, h: u32) -> (TileResult, Counters) {
    let spp = ctx.spp();
    let n = (w * h) as usize;
    let mut xyz = vec![DVec3::ZERO; n];
    let mut alpha = vec![0.0; n];
    // a pixel's sample positions, drawn a run at a time in SIMD lanes
    let mut positions = [(0.0, 0.0); 64];
    let counters = match ctx.filter() {
        Filter::Box => {
            // in pixel and sample order (a packet spans pixels when spp is not a multiple of
            // LANES); each pixel sums its samples in order from zero
            let mut packets = Packets::new(ctx);
            let mut add = |i: usize, smp: SampleValue| {
                xyz[i] += smp.xyz;
                alpha[i] += smp.coverage;
            };
            for y in 0..h {
                for x in 0..w {
                    let (px, py) = (x0 + x, y0 + y);
                    let pat = ctx.pixel_pattern(px, py);
                    for s0 in (0..spp).step_by(positions.len()) {
                        let run = &mut positions[..(spp - s0).min(64) as usize];
                        pat.positions(s0, run);
                        for (s, &at) in (s0..).zip(run.iter()) {
                            packets.push((y * w + x) as usize, ctx.camera_ray_at(px, py, s, at), &mut add);
                        }
                    }
                }
            }
            packets.flush(&mut add);
            for i in 0..n {
                xyz[i] /= spp as f64;
                alpha[i] /= spp as f64;
            }
            packets.counters
        }
        Filter::Gaussian => {
            let r = filter_apron(Filter::Gaussian) as i64;
            let (iw, ih) = (ctx.width() as i64, ctx.height() as i64);
            let mut wsum = vec![0.0f64; n];
            let sx0 = (x0 as i64 - r).max(0);
            let sx1 = (x0 as i64 + w as i64 + r).min(iw);
            let sy0 = (y0 as i64 - r).max(0);
            let sy1 = (y0 as i64 + h as i64 + r).min(ih);
            // every sample of the apron splats into the tile's pixels it reaches, in source order
            let mut splat = |(), smp: SampleValue| {
                let (fx, fy) = smp.film;
                let tx0 = ((fx - 0.5 - super::GAUSSIAN_RADIUS).ceil() as i64).max(x0 as i64);
                let tx1 = ((fx - 0.5 + super::GAUSSIAN_RADIUS).floor() as i64).min(x0 as i64 + w as i64 - 1);
                let ty0 = ((fy - 0.5 - super::GAUSSIAN_RADIUS).ceil() as i64).max(y0 as i64);
                let ty1 = ((fy - 0.5 + super::GAUSSIAN_RADIUS).floor() as i64).min(y0 as i64 + h as i64 - 1);
                for ty in ty0..=ty1 {
                    let wy = gaussian_weight(fy - (ty as f64 + 0.5));
                    for tx in tx0..=tx1 {
                        let wt = wy * gaussian_weight(fx - (tx as f64 + 0.5));
                        if wt > 0.0 {
                            let i = ((ty - y0 as i64) * w as i64 + (tx - x0 as i64)) as usize;
                            xyz[i] += smp.xyz * wt;
                            alpha[i] += smp.coverage * wt;
                            wsum[i] += wt;
                        }
                    }
                }
            };
            let mut packets = Packets::new(ctx);
            for sy in sy0..sy1 {
                for sx in sx0..sx1 {
                    let (sx, sy) = (sx as u32, sy as u32);
                    let pat = ctx.pixel_pattern(sx, sy);
                    for s0 in (0..spp).step_by(positions.len()) {
                        let run = &mut positions[..(spp - s0).min(64) as usize];
                        pat.positions(s0, run);
                        for (s, &at) in (s0..).zip(run.iter()) {
                            packets.push((), ctx.camera_ray_at(sx, sy, s, at), &mut splat);
                        }
                    }
                }
            }
            packets.flush(&mut splat);
            for i in 0..n {
                if wsum[i] > 0.0 {
                    xyz[i] /= wsum[i];
                    alpha[i] /= wsum[i];
                }
            }
            packets.counters
        }
    };
    (TileResult { x0, y0, w, h, xyz, alpha }, counters)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_is_mitsubas_shifted_form() {
        assert!((gaussian_weight(0.0) - (1.0 - (-8.0f64).exp())).abs() < 1e-15);
        assert_eq!(gaussian_weight(2.0), 0.0);
        assert_eq!(gaussian_weight(2.5), 0.0);
        assert!(gaussian_weight(1.0) > 0.0 && gaussian_weight(1.0) < gaussian_weight(0.5));
    }
}
