//! The f64 conductor reference at every 1 nm wavelength for one cosθ: the table precompute of
//! the `auto` mode (`plan::table`, `plan::env_basis`) evaluates it once per node, 471 values.
//!
//! It is [`conductor_f64`] at each wavelength, bit for bit, rearranged so that the wavelengths
//! fill SIMD lanes:
//! * what depends on (n, k) alone is formed once per material (the power-of-two scale 1/s, the
//!   scaled n', k', the vacuum wavelengths n = ±1, k = 0 where R = 0);
//! * the loop body is the same `t1_f64` and `reflectances` as the scalar reference, whose
//!   selects compile to lane blends; √(t1² + p²) is the plain root in every lane, and a call
//!   where any lane lies outside the range where the plain root is exact (see
//!   `sum_of_squares_root`) is computed again wavelength by wavelength with the scalar reference;
//! * on x86-64 the loop is compiled twice, for the SSE2 baseline and for AVX2 (4 f64 lanes), and
//!   the AVX2 copy runs where the CPU has it ([`crate::simd`]). Neither uses FMA:
//!   every operation is the correctly rounded IEEE one of the scalar code, in the same order, so
//!   both copies give the scalar reference's bits (tests below).

use super::{PLAIN_ROOT_HI, PLAIN_ROOT_LO, SCALE_ABOVE_F64, clamp_cos, conductor_f64, reflectances, t1_f64};

/// Per-wavelength inputs of [`Nk1nm::eval`], formed once per material.
#[derive(Clone, Debug)]
pub(super) struct Nk1nm {
    /// The unscaled (n, k) (for the scalar fallback).
    nk: Vec<(f64, f64)>,
    /// n' = n/s.
    n: Vec<f64>,
    /// k' = k/s.
    k: Vec<f64>,
    /// 1/s: 1, or a power of two below 2⁻²⁵⁶ for |η| > 2²⁵⁶.
    inv_s: Vec<f64>,
    /// Wavelengths of vacuum (n = ±1, k = 0), where R = 0 at every angle.
    vacuum: Vec<usize>,
    /// 1 where the wavelength is not vacuum: only those lanes' roots must be in range (a
    /// vacuum lane's answer is replaced by 0 whatever it computed).
    checked: Vec<u32>,
}

/// n = ±1, k = 0: `conductor_polarized_f64`'s vacuum, R = 0.
fn is_vacuum((n, k): (f64, f64)) -> bool {
    k == 0.0 && n.abs() == 1.0
}

impl Nk1nm {
    /// The inputs for the (n, k) pairs `nk`, one per wavelength.
    pub(super) fn new(nk: Vec<(f64, f64)>) -> Nk1nm {
        let inv_s: Vec<f64> =
            nk.iter().map(|&(n, k)| inv_scale!(n.abs().max(k.abs()), f64, SCALE_ABOVE_F64)).collect();
        Nk1nm {
            n: nk.iter().zip(&inv_s).map(|(&(n, _), &s)| n * s).collect(),
            k: nk.iter().zip(&inv_s).map(|(&(_, k), &s)| k * s).collect(),
            vacuum: (0..nk.len()).filter(|&i| is_vacuum(nk[i])).collect(),
            checked: nk.iter().map(|&p| u32::from(!is_vacuum(p))).collect(),
            inv_s,
            nk,
        }
    }

    /// The (n, k) pairs, one per wavelength.
    #[cfg(test)]
    pub(super) fn pairs(&self) -> &[(f64, f64)] {
        &self.nk
    }

    /// `out[i] = conductor_f64(cos_theta, n_i, k_i)` for every wavelength (as many as both
    /// `out` and the pairs have; the rest of a longer `out` is left as it is).
    pub(super) fn eval(&self, cos_theta: f64, out: &mut [f64]) {
        let len = out.len().min(self.nk.len());
        let out = &mut out[..len];
        let c = clamp_cos(cos_theta);
        let outside = self.fill_best(c, out);
        if outside > 0 {
            for (o, &(n, k)) in out.iter_mut().zip(&self.nk) {
                *o = conductor_f64(cos_theta, n, k);
            }
            return;
        }
        for &i in self.vacuum.iter().take_while(|&&i| i < len) {
            out[i] = 0.0;
        }
    }

    /// [`fill`] with the widest instructions this CPU has.
    fn fill_best(&self, c: f64, out: &mut [f64]) -> u32 {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            // SAFETY: `simd::avx2` holds only where the CPU has AVX2, all `fill_avx2` requires.
            return unsafe { self.fill_avx2(c, out) };
        }
        fill(c, self, out)
    }

    /// [`fill`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2(&self, c: f64, out: &mut [f64]) -> u32 {
        fill(c, self, out)
    }

    /// The SSE2 copy, for the tests (the dispatch picks AVX2 where it can).
    #[cfg(test)]
    fn fill_baseline(&self, c: f64, out: &mut [f64]) -> u32 {
        fill(c, self, out)
    }
}

/// The scalar reference's arithmetic after its scaling, at every wavelength, with the plain
/// √(t1² + p²); returns how many wavelengths other than vacuum lie outside the range where that
/// root is the reference's.
#[inline(always)]
fn fill(c: f64, t: &Nk1nm, out: &mut [f64]) -> u32 {
    let len = out.len();
    let (n, k, inv_s, checked) = (&t.n[..len], &t.k[..len], &t.inv_s[..len], &t.checked[..len]);
    let mut outside = 0u32;
    for i in 0..len {
        let (n, k, s) = (n[i], k[i], inv_s[i]);
        let t1 = t1_f64(n, k, c, s);
        let p = 2.0 * (n * k).abs();
        let m = t1.abs().max(p.abs());
        outside += checked[i] & u32::from(!(m > PLAIN_ROOT_LO && m < PLAIN_ROOT_HI));
        let h = (t1 * t1 + p * p).sqrt();
        let (rs, rp) = reflectances(c, c * s, s, t1, h, p);
        out[i] = 0.5 * (rs + rp);
    }
    outside
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (n, k) over the regimes of the reference: metals, dielectrics with and without total
    /// reflection, vacuum, huge |η| (scaled) and tiny values (outside the plain root's range).
    fn pairs(seed: u64, len: usize) -> Vec<(f64, f64)> {
        let mut x = seed;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..len)
            .map(|i| match i % 9 {
                0 => (0.05 + 3.0 * next(), 10.0 * next()),
                1 => (0.2 + 2.0 * next(), 0.0),
                2 => (1.0, 0.0),
                3 => (-1.0, 0.0),
                4 => (10f64.powf(300.0 * next()), 10f64.powf(300.0 * next())),
                5 => (1.0 + 1e-9 * next(), 1e-12 * next()),
                6 => (0.99 + 0.02 * next(), 1e-3 * next()),
                7 => (next(), 40.0 * next()),
                _ if i % 2 == 0 => (1.5, 1e-200),
                _ => (1e-160 * next(), 1e-160),
            })
            .collect()
    }

    fn cosines() -> Vec<f64> {
        let mut c: Vec<f64> = (0..=64).map(|i| i as f64 / 64.0).collect();
        c.extend([1e-300, 1e-12, 0.999_999_999, -0.5, 1.5, f64::NAN, 0.0f64.next_up()]);
        c
    }

    #[test]
    fn every_wavelength_has_the_scalar_references_bits() {
        // the 1 nm length and a length that is no multiple of any lane count
        for (seed, len) in [(1, 471), (2, 471), (3, 37)] {
            let nk = pairs(seed, len);
            let t = Nk1nm::new(nk.clone());
            let mut out = vec![0.0; len];
            for c in cosines() {
                t.eval(c, &mut out);
                for (i, (&o, &(n, k))) in out.iter().zip(&nk).enumerate() {
                    let want = conductor_f64(c, n, k);
                    assert_eq!(o.to_bits(), want.to_bits(), "c {c}, n {n}, k {k} (lane {i}): {o} vs {want}");
                }
            }
        }
    }

    /// Metals alone never leave the plain root's range, so the SIMD copies answer alone; each
    /// copy the dispatch may pick has the reference's bits.
    #[test]
    fn each_compiled_copy_has_the_reference_bits_on_metals() {
        let nk: Vec<(f64, f64)> =
            pairs(7, 471).into_iter().enumerate().filter(|(i, _)| i % 9 == 0).map(|p| p.1).collect();
        let t = Nk1nm::new(nk.clone());
        let mut out = vec![0.0; nk.len()];
        for c in cosines() {
            let cc = clamp_cos(c);
            let mut copies: Vec<(&str, u32, Vec<f64>)> = Vec::new();
            copies.push(("baseline", t.fill_baseline(cc, &mut out), out.clone()));
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                copies.push(("avx2", unsafe { t.fill_avx2(cc, &mut out) }, out.clone()));
            }
            for (name, outside, got) in copies {
                assert_eq!(outside, 0, "{name}: metals stay in range");
                for (&o, &(n, k)) in got.iter().zip(t.pairs()) {
                    assert_eq!(o.to_bits(), conductor_f64(c, n, k).to_bits(), "{name}: c {c}, n {n}, k {k}");
                }
            }
        }
    }

    #[test]
    fn out_of_range_and_vacuum_lanes_are_the_references() {
        let nk = vec![(1.0, 0.0), (1.5, 1e-200), (0.3, 3.0), (-1.0, 0.0)];
        let t = Nk1nm::new(nk.clone());
        let mut out = vec![9.0; 4];
        t.eval(0.5, &mut out);
        assert_eq!(out[0], 0.0);
        assert_eq!(out[3], 0.0);
        // p = 3e-200 is below the plain root's range, but t1 (≈ 1.5) is not, and their larger decides
        assert_eq!(t.fill_baseline(0.5, &mut out.clone()), 0, "max(|t1|, p) is in range");
        // vacuum at grazing incidence has t1 = p = 0 but is not counted: its answer is 0 anyway
        assert_eq!(t.fill_baseline(0.0, &mut out.clone()), 0, "vacuum lanes are not checked");
        let mut short = [9.0; 2];
        t.eval(0.5, &mut short);
        assert_eq!(
            short[1].to_bits(),
            conductor_f64(0.5, 1.5, 1e-200).to_bits(),
            "a short buffer gets its share"
        );
        let tiny = Nk1nm::new(vec![(1e-160, 1e-160), (0.3, 3.0)]);
        let mut o2 = vec![0.0; 2];
        assert_eq!(tiny.fill_baseline(1.0, &mut o2.clone()), 1, "t1 and p below 2^-500 at normal incidence");
        tiny.eval(1.0, &mut o2);
        assert_eq!(o2[0].to_bits(), conductor_f64(1.0, 1e-160, 1e-160).to_bits());
        assert_eq!(o2[1].to_bits(), conductor_f64(1.0, 0.3, 3.0).to_bits());
        // |η| = 2^256 is not scaled, and p = 2nk = 2^513 squares to infinity: only the
        // reference's `hypot` gets R right there
        let huge = Nk1nm::new(vec![(2f64.powi(256), 2f64.powi(256)), (0.3, 3.0)]);
        let mut o3 = vec![0.0; 2];
        assert_eq!(huge.fill_baseline(0.5, &mut o3.clone()), 1, "p above 2^500");
        huge.eval(0.5, &mut o3);
        let want = conductor_f64(0.5, 2f64.powi(256), 2f64.powi(256));
        assert!(want > 0.99, "R of a huge |η| is about 1, got {want}");
        assert_eq!(o3[0].to_bits(), want.to_bits());
    }
}
