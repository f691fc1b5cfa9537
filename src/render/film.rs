//! The film: per-pixel XYZ (f64) and coverage, reconstructed from stratified samples with the
//! box filter (pixel-area average) or Mitsuba's Gaussian (σ = 0.5 px, radius 2 px).
//!
//! A tile renders its own pixels' samples plus, for the Gaussian, those of a 2-pixel apron, and
//! reduces each pixel over its neighbourhood in row-major source order: the result does not
//! depend on where tile boundaries fall.

use glam::DVec3;

use super::integrator::{CameraSample, Context, LitLight, Seen, Stage};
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

/// Render the tile at (x0, y0) of size w × h.
pub fn render_tile(ctx: &Context, x0: u32, y0: u32, w: u32, h: u32) -> (TileResult, Counters) {
    let mut counters = Counters::default();
    let mut scratch = ctx.scratch();
    let spp = ctx.spp();
    let n = (w * h) as usize;
    let mut xyz = vec![DVec3::ZERO; n];
    let mut alpha = vec![0.0; n];
    match ctx.filter() {
        Filter::Box => {
            // The camera samples go in packets of eight, in pixel and sample order (across pixels
            // when spp is not a multiple of eight): their closest hits are solved together
            // (`Context::camera_hits`), then each phase of their shading runs for the whole packet
            // before the next (`Context::prepare`, `light_phase`, `shade_phase`), so that the
            // samples' dependency chains overlap. Each pixel still sums its
            // samples in order from zero, so the film has the bits of one sample at a time.
            // (pixel index, sample) and the sample's ray, per lane
            let mut packet: Vec<(usize, CameraSample)> = Vec::with_capacity(LANES);
            let mut rays: Vec<Ray> = Vec::with_capacity(LANES);
            let mut hits: [Option<Hit>; LANES] = [None; LANES];
            let mut seen: [Seen; LANES] = Default::default();
            let mut stages: [Stage; LANES] = Default::default();
            let mut lits: [Vec<LitLight>; LANES] = Default::default();
            let mut flush = |packet: &mut Vec<(usize, CameraSample)>,
                             rays: &mut Vec<Ray>,
                             xyz: &mut [DVec3],
                             alpha: &mut [f64]| {
                let n = rays.len();
                ctx.camera_hits(rays, &mut hits[..n]);
                // phase by phase for the whole packet: every hit's frame, every sample's lights
                // and shadow rays, then each sample's shading
                for k in 0..n {
                    seen[k] = ctx.prepare(&rays[k], hits[k].take());
                }
                for k in 0..n {
                    stages[k] =
                        ctx.light_phase(&packet[k].1, &seen[k], &mut lits[k], &mut scratch, &mut counters);
                }
                for (k, (i, cs)) in packet.drain(..).enumerate() {
                    let smp = match stages[k] {
                        Stage::Lit { material } => {
                            ctx.shade_phase(&cs, &seen[k], material, &lits[k], &mut scratch, &mut counters)
                        }
                        Stage::Done(v) => v,
                    };
                    xyz[i] += smp.xyz;
                    alpha[i] += smp.coverage;
                }
                rays.clear();
            };
            // a pixel's sample positions, drawn a run at a time in SIMD lanes
            let mut positions = [(0.0, 0.0); 64];
            for y in 0..h {
                for x in 0..w {
                    let (px, py) = (x0 + x, y0 + y);
                    let i = (y * w + x) as usize;
                    let pat = ctx.pixel_pattern(px, py);
                    for s0 in (0..spp).step_by(positions.len()) {
                        let run = &mut positions[..(spp - s0).min(64) as usize];
                        pat.positions(s0, run);
                        for (s, &at) in (s0..).zip(run.iter()) {
                            let cs = ctx.camera_ray_at(px, py, s, at);
                            rays.push(cs.ray);
                            packet.push((i, cs));
                            if packet.len() == LANES {
                                flush(&mut packet, &mut rays, &mut xyz, &mut alpha);
                            }
                        }
                    }
                }
            }
            flush(&mut packet, &mut rays, &mut xyz, &mut alpha);
            for i in 0..n {
                xyz[i] /= spp as f64;
                alpha[i] /= spp as f64;
            }
        }
        Filter::Gaussian => {
            let r = filter_apron(Filter::Gaussian) as i64;
            let (iw, ih) = (ctx.width() as i64, ctx.height() as i64);
            let mut wsum = vec![0.0f64; n];
            let sx0 = (x0 as i64 - r).max(0);
            let sx1 = (x0 as i64 + w as i64 + r).min(iw);
            let sy0 = (y0 as i64 - r).max(0);
            let sy1 = (y0 as i64 + h as i64 + r).min(ih);
            for sy in sy0..sy1 {
                for sx in sx0..sx1 {
                    let (sx, sy) = (sx as u32, sy as u32);
                    let pat = ctx.pixel_pattern(sx, sy);
                    for s in 0..spp {
                        let smp = ctx.sample_in(&pat, sx, sy, s, &mut scratch, &mut counters);
                        let (fx, fy) = smp.film;
                        let tx0 = ((fx - 0.5 - super::GAUSSIAN_RADIUS).ceil() as i64).max(x0 as i64);
                        let tx1 = ((fx - 0.5 + super::GAUSSIAN_RADIUS).floor() as i64)
                            .min(x0 as i64 + w as i64 - 1);
                        let ty0 = ((fy - 0.5 - super::GAUSSIAN_RADIUS).ceil() as i64).max(y0 as i64);
                        let ty1 = ((fy - 0.5 + super::GAUSSIAN_RADIUS).floor() as i64)
                            .min(y0 as i64 + h as i64 - 1);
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
                    }
                }
            }
            for i in 0..n {
                if wsum[i] > 0.0 {
                    xyz[i] /= wsum[i];
                    alpha[i] /= wsum[i];
                }
            }
        }
    }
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
