//! Deterministic random numbers and sample patterns, keyed by (seed, pixel, sample index,
//! dimension) so a pixel's value never depends on thread count, tile size or visiting order
//! (conventions §4).
//!
//! * [`hash`]: a counter-based generator (SplitMix64 finaliser over a combined key).
//! * [`pixel_position`]: 1 spp is the pixel centre; N spp are Kensler's correlated multi-jittered
//!   samples (A. Kensler, "Correlated Multi-Jittered Sampling", Pixar TM 13-01, 2013): jittered
//!   in 2D and stratified in each 1D projection, for any N.
//! * the hero wavelength is stratified across a pixel's samples by
//!   [`crate::spectrum::sampling::stratified_u`] (one CDF-space point per cell of 1/(N·spp)).

use crate::geometry::divisor::ExactDivisor;

/// Dimensions of the per-sample random stream.
pub mod dim {
    /// The pixel position (2D).
    pub const PIXEL: u32 = 0;
    /// The key of the permutation that stratifies the wavelengths across a pixel's samples.
    pub const WAVELENGTH: u32 = 1;
    /// The jitter inside a wavelength stratum.
    pub const WAVELENGTH_JITTER: u32 = 2;
    /// BRDF sampling for lights with extent: the lobe choice, then a 2D pattern at +1.
    pub const BRDF: u32 = 8;
    /// Light sampling: sampled light k uses the 2D pattern at `LIGHT + k`.
    pub const LIGHT: u32 = 16;
}

#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A 64-bit hash of the key (seed, pixel, sample, dimension).
#[inline]
pub fn hash(seed: u64, pixel: u64, sample: u32, dimension: u32) -> u64 {
    let a = splitmix64(seed ^ 0x5851_F42D_4C95_7F2D);
    let b = splitmix64(a ^ pixel);
    splitmix64(b ^ (((sample as u64) << 32) | dimension as u64))
}

/// A uniform float in [0, 1) from the key.
#[inline]
pub fn uniform(seed: u64, pixel: u64, sample: u32, dimension: u32) -> f64 {
    (hash(seed, pixel, sample, dimension) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Kensler's permute(i, l, p): a bijection of [0, l) selected by p.
pub fn permute(i: u32, l: u32, p: u32) -> u32 {
    debug_assert!(l > 0 && i < l);
    permute_masked(i, Len::new(l), p)
}

/// A permutation length `l` with what Kensler's loop derives from it alone: the mask `w` of
/// all bits below l's highest (`l − 1` with every lower bit set), and, when l is a power of
/// two, `l − 1` for the final reduction (`x % l = x & (l − 1)`, the same bits without a
/// division).
#[derive(Clone, Copy, Debug)]
struct Len {
    l: u32,
    w: u32,
    /// `l − 1` when l is a power of two, else 0 (then `% l` divides).
    pow2_mask: u32,
}

impl Len {
    fn new(l: u32) -> Len {
        let mut w = l.wrapping_sub(1);
        w |= w >> 1;
        w |= w >> 2;
        w |= w >> 4;
        w |= w >> 8;
        w |= w >> 16;
        let pow2_mask = if l.is_power_of_two() { l - 1 } else { 0 };
        Len { l, w, pow2_mask }
    }

    /// `x % l`.
    #[inline]
    fn reduce(&self, x: u32) -> u32 {
        if self.pow2_mask != 0 { x & self.pow2_mask } else { x % self.l }
    }
}

/// [`permute`] with the length's constants computed once ([`Len`]).
#[inline]
fn permute_masked(mut i: u32, len: Len, p: u32) -> u32 {
    let (l, w) = (len.l, len.w);
    if l == 1 {
        return 0;
    }
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dcb303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e501cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    len.reduce(i.wrapping_add(p))
}

/// Position of sample `s` of `n` inside its pixel, in [0, 1)²; (0.5, 0.5) when n = 1.
pub fn pixel_position(seed: u64, pixel: u64, s: u32, n: u32) -> (f64, f64) {
    PixelPattern::new(seed, pixel, n, dim::PIXEL).position(s)
}

/// Sample `s` of `n` of a correlated multi-jittered 2D pattern in [0, 1)² for `dimension`
/// (each dimension scrambled by its own permutation); uniform random when n = 1.
pub fn stratified_2d(seed: u64, pixel: u64, s: u32, n: u32, dimension: u32) -> (f64, f64) {
    if n <= 1 {
        return (uniform(seed, pixel, s, dimension), uniform(seed, pixel, s, dimension + 100));
    }
    PixelPattern::new(seed, pixel, n, dimension).position(s)
}

/// One pixel's correlated multi-jittered pattern of `n` samples for one dimension, with what
/// every sample of the pixel shares computed once: the m × k grid (m = ⌊√n⌋, k = ⌈n/m⌉), the
/// permutation key `p` and the (seed, pixel) part of the counter hash. [`PixelPattern::position`]
/// gives exactly the bits of Kensler's per-sample `cmj` (the same operations in the same order;
/// only the shared ones are hoisted), so batching a pixel's samples changes no image.
#[derive(Clone, Copy, Debug)]
pub struct PixelPattern {
    n: Len,
    m: Len,
    k: Len,
    /// log2 m when m is a power of two (`s / m = s >> shift`), else `u32::MAX` (divide).
    m_shift: u32,
    /// `p·0x51633e2d`, `p·0xa511e9b3`, `p·0x63d83595`: the keys of the three permutations.
    keys: [u32; 3],
    m_div: ExactDivisor,
    k_div: ExactDivisor,
    dimension: u32,
    /// `splitmix64(splitmix64(seed ^ C) ^ pixel)`: the first two rounds of [`hash`].
    key: u64,
}

impl PixelPattern {
    /// The pattern of `n` samples of pixel `pixel` for `dimension` (n ≤ 1: the pixel centre).
    pub fn new(seed: u64, pixel: u64, n: u32, dimension: u32) -> PixelPattern {
        let key = splitmix64(splitmix64(seed ^ 0x5851_F42D_4C95_7F2D) ^ pixel);
        // m × k grid with m·k ≥ n, as square as possible (Kensler's cmj with a = 1)
        let (m, k, p) = if n <= 1 {
            (1, 1, 0)
        } else {
            let m = (n as f64).sqrt().floor().max(1.0) as u32;
            (m, n.div_ceil(m), (splitmix64(key ^ dimension as u64) >> 32) as u32)
        };
        PixelPattern {
            n: Len::new(n),
            m: Len::new(m),
            k: Len::new(k),
            m_shift: if m.is_power_of_two() { m.trailing_zeros() } else { u32::MAX },
            keys: [p.wrapping_mul(0x51633e2d), p.wrapping_mul(0xa511e9b3), p.wrapping_mul(0x63d83595)],
            m_div: ExactDivisor::new(m),
            k_div: ExactDivisor::new(k),
            dimension,
            key,
        }
    }

    /// A uniform float in [0, 1) for (sample, dimension): [`uniform`] with the pixel's key.
    #[inline]
    fn uniform(&self, sample: u32, dimension: u32) -> f64 {
        let h = splitmix64(self.key ^ (((sample as u64) << 32) | dimension as u64));
        (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Position of sample `s` in [0, 1)²; (0.5, 0.5) when n ≤ 1.
    #[inline]
    pub fn position(&self, s: u32) -> (f64, f64) {
        if self.n.l <= 1 {
            return (0.5, 0.5);
        }
        let s = permute_masked(s, self.n, self.keys[0]);
        let (col, row) = if self.m_shift != u32::MAX {
            (s & self.m.pow2_mask, s >> self.m_shift)
        } else {
            (s % self.m.l, s / self.m.l)
        };
        let sx = permute_masked(col, self.m, self.keys[1]);
        let sy = permute_masked(row, self.k, self.keys[2]);
        let jx = self.uniform(s, self.dimension);
        let jy = self.uniform(s, self.dimension + 100);
        let x = col as f64 + self.k_div.div(sy as f64 + jx);
        let y = row as f64 + self.m_div.div(sx as f64 + jy);
        (self.m_div.div(x).min(1.0 - f64::EPSILON), self.k_div.div(y).min(1.0 - f64::EPSILON))
    }
}

/// Samples per batch of [`PixelPattern::positions`]: eight u32 lanes fill one AVX2 register.
const BATCH: usize = 8;

impl PixelPattern {
    /// [`PixelPattern::position`] of samples `first, first + 1, …` into `out`, bit for bit,
    /// computed eight at a time in SIMD lanes: Kensler's permutations (whose rejection loop
    /// runs until every lane has its value), the counter hashes and the jittered grid are the
    /// same operations per lane. Compiled for the SSE2 baseline and, where the CPU has it, AVX2
    /// ([`crate::simd`]). The samples must be the pattern's: `first + out.len() ≤ n` (a
    /// permutation's rejection loop need not end for an index outside its range).
    pub fn positions(&self, first: u32, out: &mut [(f64, f64)]) {
        if self.n.l <= 1 {
            out.fill((0.5, 0.5));
            return;
        }
        assert!(first as u64 + out.len() as u64 <= self.n.l as u64, "samples beyond the pattern's");
        for (c, chunk) in out.chunks_mut(BATCH).enumerate() {
            let s0 = first + (c * BATCH) as u32;
            let mut lanes = [(0.0, 0.0); BATCH];
            #[cfg(target_arch = "x86_64")]
            if crate::simd::avx2() {
                // SAFETY: `simd::avx2` holds only where the CPU has AVX2, all `batch_avx2` requires.
                unsafe { batch_avx2(self, s0, chunk.len(), &mut lanes) };
                chunk.copy_from_slice(&lanes[..chunk.len()]);
                continue;
            }
            batch(self, s0, chunk.len(), &mut lanes);
            chunk.copy_from_slice(&lanes[..chunk.len()]);
        }
    }
}

/// [`permute_masked`] of every lane of `i`.
#[inline(always)]
fn permute_lanes(i: &mut [u32; BATCH], len: Len, p: u32) {
    let (l, w) = (len.l, len.w);
    if l == 1 {
        *i = [0; BATCH];
        return;
    }
    let mut done = [false; BATCH];
    loop {
        for k in 0..BATCH {
            let mut x = i[k];
            x ^= p;
            x = x.wrapping_mul(0xe170893d);
            x ^= p >> 16;
            x ^= (x & w) >> 4;
            x ^= p >> 8;
            x = x.wrapping_mul(0x0929eb3f);
            x ^= p >> 23;
            x ^= (x & w) >> 1;
            x = x.wrapping_mul(1 | (p >> 27));
            x = x.wrapping_mul(0x6935fa69);
            x ^= (x & w) >> 11;
            x = x.wrapping_mul(0x74dcb303);
            x ^= (x & w) >> 2;
            x = x.wrapping_mul(0x9e501cc3);
            x ^= (x & w) >> 2;
            x = x.wrapping_mul(0xc860a3df);
            x &= w;
            x ^= x >> 5;
            // a lane keeps its first value below l, as the scalar loop stops there
            i[k] = if done[k] { i[k] } else { x };
            done[k] |= x < l;
        }
        if done.iter().all(|&d| d) {
            break;
        }
    }
    if len.pow2_mask != 0 {
        i.iter_mut().for_each(|x| *x = x.wrapping_add(p) & len.pow2_mask);
    } else {
        i.iter_mut().for_each(|x| *x = x.wrapping_add(p) % l);
    }
}

/// `x / d` of every lane ([`ExactDivisor::div`]: the exact reciprocal's product when d is a
/// power of two, else the division; both the correctly rounded quotient).
#[inline(always)]
fn div_lanes(x: &mut [f64; BATCH], d: &Len) {
    if d.pow2_mask != 0 || d.l == 1 {
        let inv = 1.0 / d.l as f64;
        x.iter_mut().for_each(|v| *v *= inv);
    } else {
        let d = d.l as f64;
        x.iter_mut().for_each(|v| *v /= d);
    }
}

/// [`PixelPattern::uniform`] of samples `s` in `dimension` (`key` the pattern's).
#[inline(always)]
fn uniform_lanes(key: u64, s: &[u32; BATCH], dimension: u32) -> [f64; BATCH] {
    let mut u = [0.0; BATCH];
    for k in 0..BATCH {
        let h = splitmix64(key ^ (((s[k] as u64) << 32) | dimension as u64));
        u[k] = (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    }
    u
}

/// Samples `s0 … s0 + count − 1` of `pat` (n > 1, all below n) into the first `count` lanes:
/// [`PixelPattern::position`] per lane (the other lanes repeat sample `s0`).
#[inline(always)]
fn batch(pat: &PixelPattern, s0: u32, count: usize, out: &mut [(f64, f64); BATCH]) {
    // plain loops, not `std::array::from_fn`: LLVM may leave a `from_fn` out of line, and then
    // as baseline code outside the AVX2 copy
    let mut s = [s0; BATCH];
    for (k, s) in s.iter_mut().enumerate().take(count) {
        *s = s0 + k as u32;
    }
    permute_lanes(&mut s, pat.n, pat.keys[0]);
    let (mut col, mut row) = ([0u32; BATCH], [0u32; BATCH]);
    for k in 0..BATCH {
        (col[k], row[k]) = if pat.m_shift != u32::MAX {
            (s[k] & pat.m.pow2_mask, s[k] >> pat.m_shift)
        } else {
            (s[k] % pat.m.l, s[k] / pat.m.l)
        };
    }
    let (mut sx, mut sy) = (col, row);
    permute_lanes(&mut sx, pat.m, pat.keys[1]);
    permute_lanes(&mut sy, pat.k, pat.keys[2]);
    let (jx, jy) =
        (uniform_lanes(pat.key, &s, pat.dimension), uniform_lanes(pat.key, &s, pat.dimension + 100));
    let (mut fx, mut fy) = ([0.0f64; BATCH], [0.0f64; BATCH]);
    for k in 0..BATCH {
        fx[k] = sy[k] as f64 + jx[k];
        fy[k] = sx[k] as f64 + jy[k];
    }
    div_lanes(&mut fx, &pat.k);
    div_lanes(&mut fy, &pat.m);
    let (mut x, mut y) = ([0.0f64; BATCH], [0.0f64; BATCH]);
    for k in 0..BATCH {
        x[k] = col[k] as f64 + fx[k];
        y[k] = row[k] as f64 + fy[k];
    }
    div_lanes(&mut x, &pat.m);
    div_lanes(&mut y, &pat.k);
    for k in 0..BATCH {
        out[k] = (x[k].min(1.0 - f64::EPSILON), y[k].min(1.0 - f64::EPSILON));
    }
}

/// [`batch`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn batch_avx2(pat: &PixelPattern, s0: u32, count: usize, out: &mut [(f64, f64); BATCH]) {
    batch(pat, s0, count, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Kensler's per-sample cmj written out with [`hash`] and [`uniform`], as it stood before
    /// the per-pixel constants were hoisted into [`PixelPattern`]: the oracle of its bits.
    fn cmj_reference(seed: u64, pixel: u64, s: u32, n: u32, dimension: u32) -> (f64, f64) {
        let m = (n as f64).sqrt().floor().max(1.0) as u32;
        let k = n.div_ceil(m);
        let p = (hash(seed, pixel, 0, dimension) >> 32) as u32;
        let s = permute(s, n, p.wrapping_mul(0x51633e2d));
        let sx = permute(s % m, m, p.wrapping_mul(0xa511e9b3));
        let sy = permute(s / m, k, p.wrapping_mul(0x63d83595));
        let jx = uniform(seed, pixel, s, dimension);
        let jy = uniform(seed, pixel, s, dimension + 100);
        let x = (s % m) as f64 + (sy as f64 + jx) / k as f64;
        let y = (s / m) as f64 + (sx as f64 + jy) / m as f64;
        ((x / m as f64).min(1.0 - f64::EPSILON), (y / k as f64).min(1.0 - f64::EPSILON))
    }

    #[test]
    fn pixel_pattern_has_the_bits_of_per_sample_cmj() {
        for (seed, pixel) in [(0u64, 0u64), (7, 123_456), (u64::MAX, 99)] {
            for n in [2u32, 3, 4, 7, 8, 16, 32, 64, 100, 256, 1024] {
                for d in [dim::PIXEL, dim::LIGHT + 3] {
                    let pat = PixelPattern::new(seed, pixel, n, d);
                    for s in 0..n {
                        let (a, b) = (pat.position(s), cmj_reference(seed, pixel, s, n, d));
                        assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()));
                    }
                }
            }
        }
        assert_eq!(PixelPattern::new(3, 4, 1, dim::PIXEL).position(0), (0.5, 0.5));
    }

    /// The lane batches (the baseline copy, and the AVX2 copy where the CPU has it) and
    /// `positions` over any run of samples have the bits of `position`, for square, non-square,
    /// power-of-two and prime counts (whose permutations reject and loop per lane).
    #[test]
    fn batched_positions_have_the_bits_of_position() {
        let bits = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
        for (seed, pixel) in [(0u64, 0u64), (7, 123_456), (u64::MAX, 99)] {
            for n in [1u32, 2, 3, 4, 5, 7, 8, 12, 16, 17, 31, 64, 100, 257, 1024] {
                for d in [dim::PIXEL, dim::LIGHT + 3] {
                    let pat = PixelPattern::new(seed, pixel, n, d);
                    let want: Vec<_> = (0..n).map(|s| bits(pat.position(s))).collect();
                    if n > 1 {
                        for s0 in (0..n).step_by(BATCH) {
                            let count = (n - s0).min(BATCH as u32) as usize;
                            let mut lanes = [(0.0, 0.0); BATCH];
                            batch(&pat, s0, count, &mut lanes);
                            #[cfg(target_arch = "x86_64")]
                            if crate::simd::avx2() {
                                let mut wide = [(0.0, 0.0); BATCH];
                                // SAFETY: the CPU has AVX2 (checked just above)
                                unsafe { batch_avx2(&pat, s0, count, &mut wide) };
                                assert_eq!(lanes.map(bits), wide.map(bits), "avx2 n={n} s0={s0}");
                            }
                            for (k, l) in lanes.iter().enumerate().take(count) {
                                assert_eq!(bits(*l), want[s0 as usize + k], "n={n} s={}", s0 as usize + k);
                            }
                        }
                    }
                    // runs of any length from any first sample
                    let runs = [(0, n as usize), (1, 3), (n / 2, (n - n / 2) as usize), (n - 1, 1)];
                    for (first, len) in runs.into_iter().filter(|&(f, l)| f as usize + l <= n as usize) {
                        let mut out = vec![(0.0, 0.0); len];
                        pat.positions(first, &mut out);
                        let got: Vec<_> = out.into_iter().map(bits).collect();
                        assert_eq!(got, want[first as usize..first as usize + len], "n={n} first={first}");
                    }
                }
            }
        }
    }

    #[test]
    fn permute_is_a_bijection() {
        for l in [1, 2, 3, 7, 16, 100, 257] {
            for p in [0, 1, 0xdeadbeef] {
                let mut seen = vec![false; l as usize];
                for i in 0..l {
                    let j = permute(i, l, p) as usize;
                    assert!(!seen[j]);
                    seen[j] = true;
                }
            }
        }
    }

    #[test]
    fn cmj_is_stratified_in_both_projections() {
        for n in [4u32, 9, 16, 12, 7] {
            let pts: Vec<(f64, f64)> = (0..n).map(|s| pixel_position(3, 42, s, n)).collect();
            for (x, y) in &pts {
                assert!((0.0..1.0).contains(x) && (0.0..1.0).contains(y));
            }
            // each of the n 1D strata of x holds at most one sample when n is a perfect square
            if (n as f64).sqrt().fract() == 0.0 {
                for axis in 0..2 {
                    let mut hit = vec![0; n as usize];
                    for p in &pts {
                        let v = if axis == 0 { p.0 } else { p.1 };
                        hit[(v * n as f64) as usize] += 1;
                    }
                    assert!(hit.iter().all(|&h| h == 1), "n={n} axis={axis} {hit:?}");
                }
            }
        }
        assert_eq!(pixel_position(0, 0, 0, 1), (0.5, 0.5));
    }

    #[test]
    fn deterministic_and_key_sensitive() {
        assert_eq!(hash(1, 2, 3, 4), hash(1, 2, 3, 4));
        assert_ne!(hash(1, 2, 3, 4), hash(1, 2, 3, 5));
        assert_ne!(hash(1, 2, 3, 4), hash(2, 2, 3, 4));
        let mean: f64 = (0..100_000).map(|i| uniform(7, i, 0, 0)).sum::<f64>() / 1e5;
        assert!((mean - 0.5).abs() < 0.005);
    }
}
