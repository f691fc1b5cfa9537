//! Fresnel reflectance of a conductor, η = n + ik, seen from vacuum (or air, n = 1).
//!
//! # The formula (Born & Wolf, *Principles of Optics*, §14.2; the "a² + b²" real form of
//! Moeller, *Optics*, as in Mitsuba 3's `fresnel_conductor`)
//!
//! With c = cosθ, s² = sin²θ = (1 − c)(1 + c):
//! ```text
//!   t1      = n² − k² − s²  =  (n − 1)(n + 1) − k² + c²
//!   a² + b² = √(t1² + 4n²k²)         (a sum of squares, never a difference)
//!   a²      = ½(a² + b² + t1),  b² = ½(a² + b² − t1)
//!   R_s     = ((a − c)² + b²) / ((a + c)² + b²)
//!   R_p     = R_s · ((a c − s²)² + b² c²) / ((a c + s²)² + b² c²)
//!   R       = (R_s + R_p) / 2
//! ```
//! Conditioning:
//! * t1 takes whichever of its two forms has the smaller terms: `(n − 1)(n + 1) + c² − k²` near
//!   n = 1 and at grazing angles (where n² − s² cancels), `n² − (1 − c)(1 + c) − k²` near normal
//!   incidence with small n (where (n − 1)(n + 1) + c² cancels).
//! * Of a² and b² only the larger is formed as a sum, ½(a² + b² + |t1|); the smaller is
//!   `p²/(2(a² + b² + |t1|))` with p = 2nk (from a²b² = n²k²): never a difference.
//! * The numerators are sums of squares, `(a − c)² + b²`, never `a² + b² + c² − 2ac`.
//! * In the f32 path t1 is formed in f64 from the f32 inputs (every product is exact there).
//!   Near total reflection (k ≪ n < 1, c ≈ cosθ_c = √(1 − n²)) t1 is a difference of squares of
//!   size c²; formed in f32 it would cost ~2·10⁻⁵ in R at the edge of that band. Everything after
//!   t1 is f32, branch-free so loops over lanes vectorise.
//! * Inputs beyond 2¹⁶ (f32) / 2²⁵⁶ (f64) are scaled by a power of two, so no square overflows:
//!   every finite input gives a finite R in [0, 1].
//!
//! Rules: cosθ is clamped to [0, 1] (NaN → 0); R(cosθ = 0) = 1 except for vacuum
//! (n = ±1, k = 0), where R = 0 at every angle; k = 0 is a dielectric (including n < 1 with
//! total reflection, R = 1 below the critical angle). R depends on n² and k² only, so the sign
//! convention n + ik vs n − ik does not matter (mitsuba3 #1113).
//!
//! Also here, for cross-checks and comparison: the complex-arithmetic form (pbrt-v4's
//! `FrComplex`: Snell's law with a complex cosθ_t), the Lazányi & Szirmay-Kalos 2005
//! approximation and Schlick's 1994 approximation with the exact F0. [`ConductorFresnel`] is the
//! [`ScalarSpectral`] factor `F(cosθ_d, λ)` that Cook-Torrance declares.

use std::sync::Arc;

use super::ScalarSpectral;
use crate::spectrum::{ComplexIor, LAMBDA_MIN, N_1NM, OutOfRange, SampledSpectrum, Spectrum};

/// s- and p-polarised reflectance; [`Polarized::unpolarized`] is their mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polarized<T> {
    /// Perpendicular (s, TE) polarisation.
    pub rs: T,
    /// Parallel (p, TM) polarisation.
    pub rp: T,
}

impl Polarized<f64> {
    /// The unpolarised reflectance (R_s + R_p) / 2.
    pub fn unpolarized(self) -> f64 {
        0.5 * (self.rs + self.rp)
    }
}

impl Polarized<f32> {
    /// The unpolarised reflectance (R_s + R_p) / 2.
    pub fn unpolarized(self) -> f32 {
        0.5 * (self.rs + self.rp)
    }
}

/// cosθ clamped to [0, 1], NaN → 0.
#[inline]
fn clamp_cos(c: f64) -> f64 {
    if c > 0.0 { c.min(1.0) } else { 0.0 }
}

/// Normal-incidence reflectance `((n − 1)² + k²) / ((n + 1)² + k²)`, f64.
pub fn normal_incidence(n: f64, k: f64) -> f64 {
    let den = (n + 1.0) * (n + 1.0) + k * k;
    if den > 0.0 { ((n - 1.0) * (n - 1.0) + k * k) / den } else { 1.0 }
}

/// t1 = n² − k² − sin²θ of the (scaled) inputs n' = n/s, k' = k/s, with 1/s = `inv_s`:
/// `n'² − k'² − (1 − c)(1 + c)/s²` or `(n' − 1/s)(n' + 1/s) − k'² + (c/s)²`, whichever has the
/// smaller terms (the first near normal incidence with small n, the second near n = 1 and at
/// grazing angles), so its rounding error is that of the smaller terms. Branch-free.
#[inline(always)]
fn t1_f64(n: f64, k: f64, c: f64, inv_s: f64) -> f64 {
    let s2 = (1.0 - c) * (1.0 + c) * inv_s * inv_s;
    let nn = n * n;
    let nm1 = (n - inv_s) * (n + inv_s);
    let cs = c * inv_s;
    let cc = cs * cs;
    let a = (nn - s2) - k * k;
    let b = (nm1 + cc) - k * k;
    if nn.max(s2) <= nm1.abs().max(cc) { a } else { b }
}

/// 1/s for the power of two s = 2^⌊log₂ m⌋ when m > `big`, else 1 (exact scaling).
macro_rules! inv_scale {
    ($m:expr, $t:ty, $big:expr) => {{
        let m: $t = $m;
        let pow2 = <$t>::from_bits(m.to_bits() & <$t>::INFINITY.to_bits());
        if m > $big { 1.0 / pow2 } else { 1.0 }
    }};
}

/// The arithmetic both precisions share.
trait Real:
    Copy
    + PartialOrd
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
{
    const ZERO: Self;
    const HALF: Self;
    const ONE: Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    fn min(self, o: Self) -> Self;
}

macro_rules! real {
    ($t:ty) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const HALF: Self = 0.5;
            const ONE: Self = 1.0;
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
        }
    };
}
real!(f32);
real!(f64);

/// R_s and R_p from the scaled inputs, in either precision: the formula once, the precision's
/// own conditioning (how t1 and h = a² + b² = √(t1² + p²) were formed) left to the caller. Of a²
/// and b² only the larger is a sum, ½(h + |t1|); the smaller is p²/(2(h + |t1|)) (a²b² = p²/4).
#[inline(always)]
fn reflectances<T: Real>(c: T, cs: T, inv_s: T, t1: T, h: T, p: T) -> (T, T) {
    let d = h + t1.abs(); // the larger of 2a², 2b²
    let small = if d > T::ZERO { T::HALF * p * (p / d) } else { T::ZERO };
    let (a2, b2) = if t1 >= T::ZERO { (T::HALF * d, small) } else { (small, T::HALF * d) };
    let a = a2.sqrt();
    let den_s = (a + cs) * (a + cs) + b2;
    let rs = if den_s > T::ZERO { ((a - cs) * (a - cs) + b2) / den_s } else { T::ONE };
    let s2 = (T::ONE - c) * (T::ONE + c) * inv_s;
    let (ac, bc2) = (a * c, b2 * c * c);
    let den_p = (ac + s2) * (ac + s2) + bc2;
    let ratio = if den_p > T::ZERO { ((ac - s2) * (ac - s2) + bc2) / den_p } else { T::ONE };
    (rs.min(T::ONE), (rs * ratio).min(T::ONE))
}

/// R_s and R_p, f64 reference (real form, a² + b² without overflow), for light from vacuum at cosθ onto
/// η = n + ik.
///
/// At normal incidence both are ((n − 1)² + k²) / ((n + 1)² + k²); at grazing incidence both
/// reach 1:
///
/// ```
/// use prism::brdf::conductor::conductor_polarized_f64;
///
/// let (n, k) = (0.27, 2.78); // gold near 600 nm
/// let f0 = ((n - 1.0f64).powi(2) + k * k) / ((n + 1.0f64).powi(2) + k * k);
/// let p = conductor_polarized_f64(1.0, n, k);
/// assert!((p.rs - f0).abs() < 1e-14 && (p.rp - f0).abs() < 1e-14);
/// assert!((conductor_polarized_f64(0.0, n, k).unpolarized() - 1.0).abs() < 1e-12);
/// // R_p dips below R_s in between (the principal angle)
/// let p = conductor_polarized_f64(0.3, n, k);
/// assert!(p.rp < p.rs);
/// ```
pub fn conductor_polarized_f64(cos_theta: f64, n: f64, k: f64) -> Polarized<f64> {
    let c = clamp_cos(cos_theta);
    if k == 0.0 && n.abs() == 1.0 {
        return Polarized { rs: 0.0, rp: 0.0 };
    }
    // scale huge |η| by a power of two so that no square overflows
    let inv_s = inv_scale!(n.abs().max(k.abs()), f64, SCALE_ABOVE_F64);
    let (n, k, cs) = (n * inv_s, k * inv_s, c * inv_s);
    let t1 = t1_f64(n, k, c, inv_s);
    let p = 2.0 * (n * k).abs();
    let h = sum_of_squares_root(t1, p); // a² + b²
    let (rs, rp) = reflectances(c, cs, inv_s, t1, h, p);
    Polarized { rs, rp }
}

/// √(x² + y²) for the f64 reference: the plain root of the sum of squares (relative error
/// below 2 ulp, against `hypot`'s 1; no cancellation, both terms are squares) where neither
/// square can overflow nor the larger underflow, `hypot` outside that range (|x|, |y| reach 2⁵¹³
/// for unscaled inputs up to 2²⁵⁶). The table precompute of the `auto` mode evaluates this once
/// per node and nanometre, and glibc's `hypot` was a third of its time.
#[inline(always)]
fn sum_of_squares_root(x: f64, y: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if m > PLAIN_ROOT_LO && m < PLAIN_ROOT_HI { (x * x + y * y).sqrt() } else { x.hypot(y) }
}

/// The f64 reference scales |η| beyond this (2²⁵⁶) by a power of two, so no square overflows.
const SCALE_ABOVE_F64: f64 = 1.157_920_892_373_162e77;

/// [`sum_of_squares_root`] takes the plain root for `PLAIN_ROOT_LO < max(|x|, |y|) < PLAIN_ROOT_HI`.
const PLAIN_ROOT_LO: f64 = 3.054_936_363_499_605e-151; // 2^-500
const PLAIN_ROOT_HI: f64 = 3.273_390_607_896_142e150; // 2^500

/// Unpolarised R, f64 reference.
pub fn conductor_f64(cos_theta: f64, n: f64, k: f64) -> f64 {
    conductor_polarized_f64(cos_theta, n, k).unpolarized()
}

/// R_s and R_p, production f32: the same formula as [`conductor_polarized_f64`], branch-free so
/// that loops over lanes vectorise; t1 is formed in f64 (every product of f32 inputs is exact
/// there, so t1 carries a single rounding), everything else in f32.
#[inline(always)]
pub fn conductor_polarized_f32(cos_theta: f32, n: f32, k: f32) -> Polarized<f32> {
    let c = if cos_theta > 0.0 { cos_theta.min(1.0) } else { 0.0 }; // NaN → 0
    let vacuum = k == 0.0 && n.abs() == 1.0;
    let inv_s = inv_scale!(n.abs().max(k.abs()), f32, 65536.0);
    let (n, k, cs) = (n * inv_s, k * inv_s, c * inv_s);
    let t1 = t1_f64(n as f64, k as f64, c as f64, inv_s as f64) as f32;
    let p = 2.0 * (n * k).abs();
    // |t1|, p ≤ 2^34 after scaling: the squares cannot overflow
    let h = (t1 * t1 + p * p).sqrt();
    let (rs, rp) = reflectances(c, cs, inv_s, t1, h, p);
    if vacuum { Polarized { rs: 0.0, rp: 0.0 } } else { Polarized { rs, rp } }
}

/// Unpolarised R, production f32.
#[inline]
pub fn conductor_f32(cos_theta: f32, n: f32, k: f32) -> f32 {
    conductor_polarized_f32(cos_theta, n, k).unpolarized()
}

/// `out[j] = R(cosθ; n[j], k[j])` for the lanes of a ray (one cosine, per-λ optical constants).
#[inline]
pub fn conductor_lanes(cos_theta: f32, n: &[f32], k: &[f32], out: &mut [f32]) {
    debug_assert!(n.len() == out.len() && k.len() == out.len());
    for ((o, &n), &k) in out.iter_mut().zip(n).zip(k) {
        *o = conductor_f32(cos_theta, n, k);
    }
}

/// [`conductor_lanes`] on `SampledSpectrum`s.
#[inline]
pub fn conductor_sampled<const N: usize>(
    cos_theta: f32,
    n: &SampledSpectrum<N>,
    k: &SampledSpectrum<N>,
) -> SampledSpectrum<N> {
    let mut out = SampledSpectrum::zero();
    conductor_lanes(cos_theta, &n.0, &k.0, &mut out.0);
    out
}

// ---- the complex-arithmetic form (cross-check) ----

/// A minimal complex number for the cross-check (f64).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// The number `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    fn scale(self, s: f64) -> Self {
        Complex::new(self.re * s, self.im * s)
    }
    /// Smith's division (no overflow of |o|²).
    fn div(self, o: Self) -> Self {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
    /// |z|² = re² + im².
    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    /// Principal square root (Re ≥ 0), computed without cancellation.
    fn sqrt(self) -> Self {
        let r = self.re.hypot(self.im);
        if r == 0.0 {
            return Complex::new(0.0, 0.0);
        }
        if self.re >= 0.0 {
            let t = (0.5 * (r + self.re)).sqrt();
            Complex::new(t, self.im / (2.0 * t))
        } else {
            let t = (0.5 * (r - self.re)).sqrt();
            Complex::new(self.im.abs() / (2.0 * t), t.copysign(self.im))
        }
    }
}

/// R_s, R_p by complex Snell's law (pbrt-v4's `FrComplex`): sin²θ_t = sin²θ_i/η²,
/// cosθ_t = √(1 − sin²θ_t) (principal root),
/// r_s = (c − η cosθ_t)/(c + η cosθ_t), r_p = (η c − cosθ_t)/(η c + cosθ_t), R = |r|².
/// Defined for η ≠ 0; the same clamp and vacuum rule as the real form.
pub fn conductor_polarized_complex(cos_theta: f64, n: f64, k: f64) -> Polarized<f64> {
    let c = clamp_cos(cos_theta);
    if k == 0.0 && n.abs() == 1.0 {
        return Polarized { rs: 0.0, rp: 0.0 };
    }
    let eta = Complex::new(n, k);
    let one = Complex::new(1.0, 0.0);
    let sin2_i = (1.0 - c) * (1.0 + c);
    let eta2 = eta.mul(eta);
    // cos²θ_t = 1 − sin²θ_i/η² = (η² − sin²θ_i)/η², with η² − sin²θ_i formed as η·η − sin²θ_i or
    // as (η − 1)(η + 1) + cos²θ_i, whichever has the smaller terms (1 − sin²θ_t itself loses
    // all digits near n = 1 at grazing incidence)
    let z = if (n * n).max(sin2_i) <= ((n - 1.0) * (n + 1.0)).abs().max(c * c) {
        eta2.sub(Complex::new(sin2_i, 0.0))
    } else {
        eta.sub(one).mul(eta.add(one)).add(Complex::new(c * c, 0.0))
    };
    let cos_t = z.div(eta2).sqrt();
    let ci = Complex::new(c, 0.0);
    let eta_ct = eta.mul(cos_t);
    let r_s = ci.sub(eta_ct).div(ci.add(eta_ct));
    let eta_ci = eta.scale(c);
    let r_p = eta_ci.sub(cos_t).div(eta_ci.add(cos_t));
    Polarized { rs: r_s.norm_sqr(), rp: r_p.norm_sqr() }
}

/// Unpolarised R by complex arithmetic.
pub fn conductor_complex(cos_theta: f64, n: f64, k: f64) -> f64 {
    conductor_polarized_complex(cos_theta, n, k).unpolarized()
}

// ---- approximations, for comparison ----

/// The first term of Lazányi & Szirmay-Kalos, "Fresnel term approximations for metals", WSCG
/// 2005 Short Papers: `((n − 1)² + 4n(1 − c)⁵ + k²) / ((n + 1)² + k²)`. It *is* Schlick's
/// formula with the exact F0, since 1 − F0 = 4n/((n + 1)² + k²) (tested).
pub fn lazanyi_szirmay_kalos_base(cos_theta: f64, n: f64, k: f64) -> f64 {
    let c = clamp_cos(cos_theta);
    let m = (1.0 - c).powi(5);
    let den = (n + 1.0) * (n + 1.0) + k * k;
    if den > 0.0 { ((n - 1.0) * (n - 1.0) + 4.0 * n * m + k * k) / den } else { 1.0 }
}

/// Where the LSK error term c(1 − c)⁶ peaks: c = 1/7 (θ ≈ 81.8°).
const LSK_C: f64 = 1.0 / 7.0;

/// The correction coefficient `a` of [`lazanyi_szirmay_kalos`] for η = n + ik.
pub fn lazanyi_szirmay_kalos_a(n: f64, k: f64) -> f64 {
    let w = LSK_C * (1.0 - LSK_C).powi(6);
    (lazanyi_szirmay_kalos_base(LSK_C, n, k) - conductor_f64(LSK_C, n, k)) / w
}

/// Lazányi & Szirmay-Kalos 2005 with its error compensation:
/// `F ≈ ((n − 1)² + 4n(1 − c)⁵ + k²) / ((n + 1)² + k²) − a c (1 − c)^α`.
/// The paper fits a and α per material; here α = 6 and a makes the formula exact at c = 1/7,
/// where c(1 − c)⁶ peaks (the parameterisation of N. Hoffman, "Fresnel equations considered
/// harmful", 2019). Exact at c = 1 and c = 0 (F = 1). For comparison only: it costs one exact
/// evaluation per call here (a renderer would precompute a(λ)).
pub fn lazanyi_szirmay_kalos(cos_theta: f64, n: f64, k: f64) -> f64 {
    lazanyi_szirmay_kalos_with(cos_theta, n, k, lazanyi_szirmay_kalos_a(n, k))
}

/// [`lazanyi_szirmay_kalos`] with a precomputed `a` (see [`lazanyi_szirmay_kalos_a`]).
pub fn lazanyi_szirmay_kalos_with(cos_theta: f64, n: f64, k: f64, a: f64) -> f64 {
    let c = clamp_cos(cos_theta);
    lazanyi_szirmay_kalos_base(c, n, k) - a * c * (1.0 - c).powi(6)
}

/// Schlick, "An inexpensive BRDF model for physically-based rendering", CGF 13(3) 1994:
/// `F ≈ F0 + (1 − F0)(1 − c)⁵` with the exact normal-incidence F0 of n + ik.
pub fn schlick_conductor(cos_theta: f64, n: f64, k: f64) -> f64 {
    let c = clamp_cos(cos_theta);
    let f0 = normal_incidence(n, k);
    f0 + (1.0 - f0) * (1.0 - c).powi(5)
}

// ---- the declared spectral factor ----

/// n(λ), k(λ) merged onto one f32 knot list for the per-lane path (piecewise-linear on the union
/// of both grids, so the values are those of the f64 spectra up to f32 rounding).
#[derive(Clone, Debug)]
struct NkTable {
    lambda: Vec<f32>,
    n: Vec<f32>,
    k: Vec<f32>,
    rule: OutOfRange,
    /// `start[b]`: the last knot ≤ 360 + b nm (b = 0..470), so a lookup in 360–830 nm starts
    /// at most a few knots before its interval instead of bisecting.
    start: Vec<u32>,
}

impl NkTable {
    fn knots(s: &Spectrum) -> Option<(Vec<f64>, OutOfRange)> {
        match s {
            Spectrum::Constant(_) => Some((Vec::new(), OutOfRange::Clamp)),
            Spectrum::Tabulated(t) => Some((t.lambda().to_vec(), t.rule())),
            Spectrum::Scaled(_, inner) => Self::knots(inner),
            Spectrum::Blackbody(_)
            | Spectrum::Product(..)
            | Spectrum::RgbAlbedo(_)
            | Spectrum::RgbUnbounded(_)
            | Spectrum::RgbIlluminant(_)
            | Spectrum::Mix(_) => None,
        }
    }

    fn new(ior: &ComplexIor) -> Option<Self> {
        let (mut kn, rn) = Self::knots(&ior.n)?;
        let (kk, rk) = Self::knots(&ior.k)?;
        let rule = match (kn.is_empty(), kk.is_empty()) {
            (true, true) => OutOfRange::Clamp,
            (false, true) => rn,
            (true, false) => rk,
            (false, false) if rn == rk => rn,
            _ => return None,
        };
        kn.extend(kk);
        kn.sort_by(f64::total_cmp);
        kn.dedup();
        if kn.is_empty() {
            kn = vec![0.0, 1.0]; // two knots of a constant
        }
        let lambda: Vec<f32> = kn.iter().map(|&l| l as f32).collect();
        if lambda.windows(2).any(|w| !(w[1] > w[0])) {
            return None; // knots closer than f32 resolves
        }
        let start = (0..N_1NM)
            .map(|b| {
                let l = (LAMBDA_MIN as f32) + b as f32;
                lambda.partition_point(|&x| x <= l).saturating_sub(1) as u32
            })
            .collect();
        Some(NkTable {
            n: kn.iter().map(|&l| ior.n.eval(l) as f32).collect(),
            k: kn.iter().map(|&l| ior.k.eval(l) as f32).collect(),
            lambda,
            rule,
            start,
        })
    }

    #[inline]
    fn eval(&self, l: f32) -> (f32, f32) {
        let last = self.lambda.len() - 1;
        if !(l > self.lambda[0]) || l >= self.lambda[last] {
            let i = if l >= self.lambda[last] { last } else { 0 };
            let at_knot = l == self.lambda[i];
            return match self.rule {
                OutOfRange::Zero if !at_knot => (0.0, 0.0),
                _ => (self.n[i], self.k[i]),
            };
        }
        // first knot > l (l is strictly inside the table here)
        let b = l - LAMBDA_MIN as f32;
        let i = if b >= 0.0 && b < (N_1NM - 1) as f32 {
            let mut i = self.start[b as usize] as usize + 1;
            while self.lambda[i] <= l {
                i += 1;
            }
            i
        } else {
            self.lambda.partition_point(|&x| x <= l)
        };
        let (l0, l1) = (self.lambda[i - 1], self.lambda[i]);
        let t = (l - l0) / (l1 - l0);
        (self.n[i - 1] + (self.n[i] - self.n[i - 1]) * t, self.k[i - 1] + (self.k[i] - self.k[i - 1]) * t)
    }
}

/// Conductor Fresnel as a declared spectral factor: `x = cosθ_d` (the angle between ω and the
/// half vector), `F(x, λ) = R(x; n(λ), k(λ))`. `eval` is the f64 reference on the f64 spectra;
/// `eval_lanes` is the f32 production path.
#[derive(Clone, Debug)]
pub struct ConductorFresnel {
    ior: Arc<ComplexIor>,
    table: Option<NkTable>,
    /// The f64 spectra's (n, k) at every 1 nm wavelength, for `eval_1nm`.
    nk_1nm: Arc<batch::Nk1nm>,
}

impl ConductorFresnel {
    /// The Fresnel factor of `ior` (with its per-wavelength n, k table for the f32 path).
    pub fn new(ior: Arc<ComplexIor>) -> Self {
        let table = NkTable::new(&ior);
        let nk_1nm = (0..N_1NM)
            .map(|i| {
                let l = LAMBDA_MIN + i as f64;
                (ior.n.eval(l), ior.k.eval(l))
            })
            .collect();
        ConductorFresnel { ior, table, nk_1nm: Arc::new(batch::Nk1nm::new(nk_1nm)) }
    }

    /// The conductor's complex index η(λ) = n + ik.
    pub fn ior(&self) -> &Arc<ComplexIor> {
        &self.ior
    }

    /// n(λ), k(λ) at the lanes, f32.
    #[inline]
    pub fn nk_lanes(&self, lambda: &[f32], n: &mut [f32], k: &mut [f32]) {
        match &self.table {
            Some(t) => {
                for ((&l, n), k) in lambda.iter().zip(n.iter_mut()).zip(k.iter_mut()) {
                    (*n, *k) = t.eval(l);
                }
            }
            None => {
                self.ior.n.eval_lanes(lambda, n);
                self.ior.k.eval_lanes(lambda, k);
            }
        }
    }

    /// R_s and R_p at one wavelength, f64.
    pub fn polarized(&self, cos_theta: f64, lambda_nm: f64) -> Polarized<f64> {
        conductor_polarized_f64(cos_theta, self.ior.n.eval(lambda_nm), self.ior.k.eval(lambda_nm))
    }
}

impl ScalarSpectral for ConductorFresnel {
    fn describe(&self) -> String {
        format!("conductor-fresnel({})", self.ior.id)
    }

    fn eval(&self, x: f64, lambda_nm: f64) -> f64 {
        conductor_f64(x, self.ior.n.eval(lambda_nm), self.ior.k.eval(lambda_nm))
    }

    fn eval_1nm(&self, x: f64, out: &mut [f64]) {
        self.nk_1nm.eval(x, out);
    }

    fn eval_lanes(&self, x: f32, lambda: &[f32], out: &mut [f32]) {
        const CHUNK: usize = 16;
        let (mut n, mut k) = ([0.0f32; CHUNK], [0.0f32; CHUNK]);
        for (l, o) in lambda.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            let m = l.len();
            self.nk_lanes(l, &mut n[..m], &mut k[..m]);
            conductor_lanes(x, &n[..m], &k[..m], o);
        }
    }
}

mod batch;
#[cfg(test)]
mod tests;
