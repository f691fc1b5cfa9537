//! Monte Carlo wavelength strategies: which N wavelengths a ray carries, and their pdfs.
//!
//! Every strategy fills a [`SampledWavelengths<N>`] from one uniform number `u ∈ [0, 1)`; the
//! Monte Carlo estimate of `∫₃₆₀⁸³⁰ f(λ) dλ` from it is `(1/N) Σ_j f(λ_j) / pdf_j`
//! ([`SampledWavelengths::weights`]), and [`estimate_xyz`] turns lane values into XYZ with the
//! render convention (`/Σȳ`, conventions §1). What the estimate converges to is the *continuous*
//! integral of the piecewise-linear product (the CMF interpolated linearly between its 1 nm rows,
//! [`crate::spectrum::grid::continuous_xyz`]), not the 1 nm sum; the gap between the two is
//! measured in `tests/spectral_sampling.rs`.
//!
//! * [`McStrategy::UniformHero`]: hero wavelength sampling (Wilkie, Nawaz, Droske, Weidlich,
//!   Hanika, "Hero Wavelength Spectral Sampling", CGF 33(4), 2014): `λ_0 = 360 + 470 u`,
//!   `λ_j = 360 + ((λ_0 − 360 + j·470/N) mod 470)`, pdf `1/470` nm⁻¹ for every lane.
//! * [`McStrategy::Visible`]: the visible-wavelength importance pdf of Radziszewski, Boryczko and
//!   Alda ("An Improved Technique for Full Spectral Rendering", JWSCG 2009), as pbrt-v4
//!   (`SampleVisibleWavelengths`) and Mitsuba 3 (`sample_rgb_spectrum`) use it:
//!   `p(λ) = a / (cosh²(a(λ − 538)) (t₁ − t₀))` on [360, 830] with a = 0.0072 nm⁻¹,
//!   t₀ = tanh(a(360 − 538)), t₁ = tanh(a(830 − 538)); sampled by inverting its CDF,
//!   `λ = 538 + atanh(t₀ + u (t₁ − t₀))/a`, with the N lanes at `u + j/N (mod 1)` (stratified in
//!   CDF space). Here the normalisation is exact (pbrt's printed constants 0.0039398042,
//!   0.85691062, 1.82750197 are these to 8 digits; see the tests).
//! * Stratification of λ across the samples of a pixel: [`stratified_u`].

use glam::DVec3;

use super::{LAMBDA_MAX, LAMBDA_MIN, SampledSpectrum, SampledWavelengths};
use crate::spectrum::observer::Cmf;

/// Width of the visible range, nm.
pub const LAMBDA_RANGE: f64 = LAMBDA_MAX - LAMBDA_MIN;

/// Radziszewski et al.'s constant a, nm⁻¹.
pub const VISIBLE_A: f64 = 0.0072;
/// Centre of the visible pdf, nm.
pub const VISIBLE_CENTER: f64 = 538.0;
/// tanh(a (360 − 538)).
pub const VISIBLE_T0: f64 = -0.856_910_625_469_828;
/// tanh(a (830 − 538)).
pub const VISIBLE_T1: f64 = 0.970_591_346_940_269_8;

/// The visible pdf p(λ) in nm⁻¹ (0 outside 360–830). Integrates to 1 exactly.
#[inline]
pub fn visible_pdf(lambda: f64) -> f64 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let c = (VISIBLE_A * (lambda - VISIBLE_CENTER)).cosh();
    VISIBLE_A / ((VISIBLE_T1 - VISIBLE_T0) * c * c)
}

/// The CDF of [`visible_pdf`].
#[inline]
pub fn visible_cdf(lambda: f64) -> f64 {
    let l = lambda.clamp(LAMBDA_MIN, LAMBDA_MAX);
    ((VISIBLE_A * (l - VISIBLE_CENTER)).tanh() - VISIBLE_T0) / (VISIBLE_T1 - VISIBLE_T0)
}

/// Inverse CDF of [`visible_pdf`]: u ∈ [0, 1] → λ ∈ [360, 830] nm.
#[inline]
pub fn visible_sample(u: f64) -> f64 {
    let l = VISIBLE_CENTER + (VISIBLE_T0 + u * (VISIBLE_T1 - VISIBLE_T0)).atanh() / VISIBLE_A;
    l.clamp(LAMBDA_MIN, LAMBDA_MAX)
}

/// `x mod 1` in [0, 1) (robust to x slightly below 0 or at 1).
#[inline]
fn frac(x: f64) -> f64 {
    let f = x - x.floor();
    if f >= 1.0 { 0.0 } else { f }
}

/// A Monte Carlo wavelength strategy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum McStrategy {
    /// Uniform hero wavelength with N equally spaced rotations (Wilkie et al. 2014).
    UniformHero,
    /// The cosh⁻² visible pdf, N lanes shifted by j/N in CDF space (Radziszewski et al. 2009).
    Visible,
}

impl McStrategy {
    /// Name used by the CLI and benchmarks (`hero`, `visible`).
    pub fn id(self) -> &'static str {
        match self {
            McStrategy::UniformHero => "hero",
            McStrategy::Visible => "visible",
        }
    }

    /// pdf of one lane at `lambda`, nm⁻¹.
    pub fn pdf(self, lambda: f64) -> f64 {
        match self {
            McStrategy::UniformHero => {
                if (LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
                    1.0 / LAMBDA_RANGE
                } else {
                    0.0
                }
            }
            McStrategy::Visible => visible_pdf(lambda),
        }
    }

    /// Lane `j` of N in f64 for `u ∈ [0, 1)`: (λ, pdf).
    #[inline]
    pub fn lane(self, u: f64, j: usize, n: usize) -> (f64, f64) {
        let uj = frac(u + j as f64 / n as f64);
        match self {
            McStrategy::UniformHero => (LAMBDA_MIN + LAMBDA_RANGE * uj, 1.0 / LAMBDA_RANGE),
            McStrategy::Visible => {
                let l = visible_sample(uj);
                (l, visible_pdf(l))
            }
        }
    }

    /// The N wavelengths for one uniform number `u ∈ [0, 1)`.
    pub fn sample<const N: usize>(self, u: f64) -> SampledWavelengths<N> {
        let mut lambda = [0.0f32; N];
        let mut pdf = [0.0f32; N];
        for j in 0..N {
            let (l, p) = self.lane(u, j, N);
            lambda[j] = l as f32;
            pdf[j] = p as f32;
        }
        SampledWavelengths::new(lambda, pdf)
    }
}

/// Uniform hero wavelengths (see [`McStrategy::UniformHero`]).
pub fn sample_uniform_hero<const N: usize>(u: f64) -> SampledWavelengths<N> {
    McStrategy::UniformHero.sample(u)
}

/// Visible-pdf wavelengths (see [`McStrategy::Visible`]).
pub fn sample_visible<const N: usize>(u: f64) -> SampledWavelengths<N> {
    McStrategy::Visible.sample(u)
}

/// The wavelength number `u` for sample `s` of a pixel's `spp`, stratified across the pixel.
///
/// The N lanes of one sample sit at `u + j/N (mod 1)` in CDF space, so the set of a sample's
/// wavelengths depends only on `v = N u mod 1`. We stratify `v` across the pixel,
/// `v_s = (π(s) + ξ)/spp` with π a deterministic per-pixel permutation ([`permute`], keyed by
/// `pixel_key`), and return `u_s = (v_s + (s mod N))/N`. The `N·spp` wavelengths of the pixel
/// then put exactly one CDF-space point in each cell `[c/(N spp), (c+1)/(N spp))`; `s mod N`
/// only rotates which lane is the hero. `xi ∈ [0, 1)` is the sample's own random number.
pub fn stratified_u(s: u32, spp: u32, lanes: usize, pixel_key: u64, xi: f64) -> f64 {
    let spp = spp.max(1);
    let p = permute(s % spp, spp, pixel_key);
    let v = (p as f64 + xi.clamp(0.0, 1.0)) / spp as f64;
    let r = (s as usize % lanes.max(1)) as f64;
    frac((v.min(1.0 - f64::EPSILON / 2.0) + r) / lanes.max(1) as f64)
}

/// A deterministic pseudo-random permutation of `0..n`: `i ↦ π(i)`, a bijection for each `key`.
/// Cycle-walks an invertible hash on the next power of two (no tables, O(1) expected).
pub fn permute(i: u32, n: u32, key: u64) -> u32 {
    if n <= 1 {
        return 0;
    }
    let mask = u32::MAX >> (n - 1).leading_zeros();
    let k0 = (key ^ (key >> 32)) as u32;
    let k1 = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as u32;
    let mut x = i;
    loop {
        // each step is a bijection of [0, mask]: xor, odd multiply, xorshift, add (all mod 2^b)
        x ^= k0 & mask;
        x = x.wrapping_mul(0xA511_E9B3 | 1) & mask;
        x ^= x >> 7;
        x = x.wrapping_add(k1) & mask;
        x = x.wrapping_mul(0x63D8_3595 | 1) & mask;
        x ^= x >> 11;
        x ^= (x << 5) & mask;
        x = x.wrapping_mul(0x2C1B_3C6D | 1) & mask;
        x ^= x >> 13;
        if x < n {
            return x;
        }
    }
}

/// XYZ of one Monte Carlo sample: `(1/N) Σ_j v_j (x̄, ȳ, z̄)(λ_j) / pdf_j / Σȳ`, with the CMF
/// interpolated linearly between its 1 nm rows. Lanes with pdf 0 contribute nothing.
pub fn estimate_xyz<const N: usize>(
    wl: &SampledWavelengths<N>,
    values: &SampledSpectrum<N>,
    cmf: &Cmf,
) -> DVec3 {
    let mut acc = DVec3::ZERO;
    for j in 0..N {
        let p = wl.pdf[j] as f64;
        if p > 0.0 {
            acc += cmf.at(wl.lambda[j] as f64) * (values.0[j] as f64 / p);
        }
    }
    acc / (N as f64 * cmf.y_sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_constants_are_the_tanh_values() {
        assert_eq!(VISIBLE_T0, (VISIBLE_A * (LAMBDA_MIN - VISIBLE_CENTER)).tanh());
        assert_eq!(VISIBLE_T1, (VISIBLE_A * (LAMBDA_MAX - VISIBLE_CENTER)).tanh());
        // pbrt-v4 sampling.h prints 0.0039398042, 0.85691062, 1.82750197
        assert!((VISIBLE_A / (VISIBLE_T1 - VISIBLE_T0) - 0.0039398042).abs() < 1e-10);
        assert!((-VISIBLE_T0 - 0.85691062).abs() < 1e-8);
        assert!((VISIBLE_T1 - VISIBLE_T0 - 1.82750197).abs() < 1e-8);
    }

    #[test]
    fn visible_cdf_inverts_and_pdf_integrates_to_one() {
        assert_eq!(visible_sample(0.0), LAMBDA_MIN);
        assert!((visible_sample(1.0) - LAMBDA_MAX).abs() < 1e-9);
        for i in 0..=100 {
            let u = i as f64 / 100.0;
            assert!((visible_cdf(visible_sample(u)) - u).abs() < 1e-12);
        }
        // midpoint rule on 0.01 nm
        let s: f64 = (0..47000).map(|i| visible_pdf(360.005 + i as f64 * 0.01) * 0.01).sum();
        assert!((s - 1.0).abs() < 1e-8, "{s}");
        // derivative of the CDF is the pdf
        for l in [380.0, 538.0, 700.0] {
            let d = (visible_cdf(l + 1e-4) - visible_cdf(l - 1e-4)) / 2e-4;
            assert!((d / visible_pdf(l) - 1.0).abs() < 1e-7);
        }
    }

    #[test]
    fn hero_lanes_are_equally_spaced() {
        let wl = sample_uniform_hero::<4>(0.9);
        assert!((wl.lambda[0] - 783.0).abs() < 1e-4);
        assert!((wl.lambda[1] as f64 - (360.0 + (423.0 + 117.5) % 470.0)).abs() < 1e-3);
        for j in 0..4 {
            assert_eq!(wl.pdf[j], (1.0 / 470.0) as f32);
        }
        let mut l: Vec<f32> = wl.lambda.to_vec();
        l.sort_by(f32::total_cmp);
        for w in l.windows(2) {
            assert!(((w[1] - w[0]) as f64 - 117.5).abs() < 1e-3);
        }
    }

    #[test]
    fn permute_is_a_bijection() {
        for n in [1u32, 2, 3, 7, 16, 17, 100, 256, 1000] {
            for key in [0u64, 1, 0xDEAD_BEEF, u64::MAX] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permute(i, n, key);
                    assert!(p < n && !seen[p as usize], "n={n} key={key}");
                    seen[p as usize] = true;
                }
            }
        }
        let a: Vec<u32> = (0..64).map(|i| permute(i, 64, 1)).collect();
        let b: Vec<u32> = (0..64).map(|i| permute(i, 64, 2)).collect();
        assert_ne!(a, b, "different pixels get different permutations");
    }

    #[test]
    fn stratified_u_puts_one_point_per_cell() {
        for (spp, n) in [(1u32, 4usize), (16, 4), (13, 8), (64, 16)] {
            let mut cells = vec![0u32; spp as usize * n];
            for s in 0..spp {
                let xi = ((s as f64 * 0.618_034) % 1.0).min(0.999_999);
                let u = stratified_u(s, spp, n, 42, xi);
                for j in 0..n {
                    let uj = frac(u + j as f64 / n as f64);
                    cells[(uj * (spp as usize * n) as f64) as usize] += 1;
                }
            }
            assert!(cells.iter().all(|&c| c == 1), "spp={spp} n={n}: {cells:?}");
        }
    }
}
