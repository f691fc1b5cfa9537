//! A worker's cache of the 2D sample patterns that direct lighting draws from (one per light
//! and one for BRDF sampling, `sampler::dim`): [`PatternCache::stratified_2d`] gives exactly
//! the bits of [`sampler::stratified_2d`], but a pixel's [`PixelPattern`] for a dimension is
//! made once (its grid, permutation keys and hash prefix) instead of once per draw, and its
//! positions are drawn a run of `RUN` (eight) samples at a time in SIMD lanes
//! ([`PixelPattern::positions`]). The pixel loop visits a pixel's samples in order, so one run
//! serves the next samples of the pixel that reach a surface.
//!
//! A cache only saves work: any order of queries gets the values the uncached function gives
//! (checked in the tests below), so no image depends on it.

use super::sampler::{self, PixelPattern};

/// Samples drawn per run: one batch of [`PixelPattern::positions`] (eight lanes). A longer run
/// wastes more draws where a pixel's later samples miss or see a light.
const RUN: usize = 8;

/// One dimension's pattern for the pixel it last served, and its current run of positions.
#[derive(Clone, Copy, Debug)]
struct Slot {
    seed: u64,
    pixel: u64,
    n: u32,
    pattern: PixelPattern,
    /// The run holds samples `first .. first + len`.
    first: u32,
    len: u32,
    positions: [(f64, f64); RUN],
}

/// The patterns of one worker, indexed by dimension (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct PatternCache {
    slots: Vec<Option<Slot>>,
}

impl PatternCache {
    /// [`sampler::stratified_2d`]`(seed, pixel, s, n, dimension)`, bit for bit.
    pub fn stratified_2d(&mut self, seed: u64, pixel: u64, s: u32, n: u32, dimension: u32) -> (f64, f64) {
        if n <= 1 || s >= n {
            return sampler::stratified_2d(seed, pixel, s, n, dimension);
        }
        let d = dimension as usize;
        if self.slots.len() <= d {
            self.slots.resize(d + 1, None);
        }
        let slot = match &mut self.slots[d] {
            Some(sl) if sl.seed == seed && sl.pixel == pixel && sl.n == n => sl,
            other => other.insert(Slot {
                seed,
                pixel,
                n,
                pattern: PixelPattern::new(seed, pixel, n, dimension),
                first: 0,
                len: 0,
                positions: [(0.0, 0.0); RUN],
            }),
        };
        if s < slot.first || s - slot.first >= slot.len {
            let len = RUN.min((n - s) as usize);
            slot.pattern.positions(s, &mut slot.positions[..len]);
            (slot.first, slot.len) = (s, len as u32);
        }
        slot.positions[(s - slot.first) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Queries in pixel and sample order with gaps (samples that need no draw), revisits of an
    /// earlier sample and pixel, several dimensions interleaved, sample counts that are and are
    /// not perfect squares or powers of two, 1 spp, and two seeds alternating on one pixel: every value has the bits
    /// of the uncached function.
    #[test]
    fn cached_draws_have_the_bits_of_stratified_2d() {
        let mut cache = PatternCache::default();
        let mut queries = Vec::new();
        for (seed, n) in [(7u64, 64u32), (7, 37), (7, 1), (11, 32), (11, 9), (11, 2)] {
            for pixel in [0u64, 1, 1000, 1 << 40] {
                for s in 0..n {
                    if (s * 7 + pixel as u32) % 5 == 3 {
                        continue;
                    }
                    for dim in [sampler::dim::LIGHT, sampler::dim::BRDF + 1, sampler::dim::LIGHT + 3] {
                        queries.push((seed, pixel, s, n, dim));
                    }
                }
                queries.push((seed, pixel, 0, n, sampler::dim::LIGHT));
                queries.push((seed, 0, n / 2, n, sampler::dim::LIGHT + 3));
            }
        }
        // two seeds, the same pixel and count, alternating
        for s in 0..16 {
            queries.push((7, 3, s, 16, sampler::dim::LIGHT));
            queries.push((9, 3, s, 16, sampler::dim::LIGHT));
        }
        assert!(queries.len() > 1000);
        for (seed, pixel, s, n, dim) in queries {
            let got = cache.stratified_2d(seed, pixel, s, n, dim);
            let want = sampler::stratified_2d(seed, pixel, s, n, dim);
            assert_eq!(
                (got.0.to_bits(), got.1.to_bits()),
                (want.0.to_bits(), want.1.to_bits()),
                "seed {seed} pixel {pixel} sample {s} of {n}, dimension {dim}"
            );
        }
    }

    /// A run ends at the pattern's last sample: the draws near the end are the pattern's own.
    #[test]
    fn a_run_stops_at_the_last_sample() {
        let mut cache = PatternCache::default();
        for n in [3u32, 8, 9, 10, 17] {
            for s in (0..n).rev() {
                let got = cache.stratified_2d(5, 42, s, n, sampler::dim::LIGHT);
                assert_eq!(got, sampler::stratified_2d(5, 42, s, n, sampler::dim::LIGHT));
            }
        }
    }
}
