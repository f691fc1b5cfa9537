//! The wavelengths a ray carries and the spectral values at them.
//!
//! `SampledWavelengths<N>` holds N wavelengths (nm, f32) and their sampling pdfs (nm⁻¹): a
//! Monte Carlo estimate of `∫ f(λ) dλ` from one set is `(1/N) Σ_j f(λ_j) / pdf_j`. Deterministic
//! rules (grids, quadrature) store `pdf_j = 1 / (N w_j)` so the same formula applies with the
//! rule's weights `w_j`. `SampledSpectrum<N>` is the value of a spectral quantity at those
//! wavelengths. Both are plain arrays (N = 4, 8, 16, … is a const generic) so loops over lanes
//! vectorise.

use std::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, MulAssign, Sub};

/// N wavelengths and their pdfs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths<const N: usize> {
    /// Wavelengths in nm.
    pub lambda: [f32; N],
    /// Sampling density of each wavelength, nm⁻¹ (0 marks a lane that does not contribute).
    pub pdf: [f32; N],
}

impl<const N: usize> SampledWavelengths<N> {
    /// Wavelengths with explicit pdfs.
    pub fn new(lambda: [f32; N], pdf: [f32; N]) -> Self {
        SampledWavelengths { lambda, pdf }
    }

    /// The same wavelength in every lane (pdf 1): for point evaluations such as `prism brdf eval`.
    pub fn constant(lambda_nm: f32) -> Self {
        SampledWavelengths { lambda: [lambda_nm; N], pdf: [1.0; N] }
    }

    /// Monte Carlo integration weight of each lane: `1 / (N pdf)` (0 where pdf = 0).
    pub fn weights(&self) -> [f32; N] {
        let mut w = [0.0; N];
        for i in 0..N {
            w[i] = if self.pdf[i] > 0.0 { 1.0 / (N as f32 * self.pdf[i]) } else { 0.0 };
        }
        w
    }
}

/// A spectral quantity at N wavelengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledSpectrum<const N: usize>(pub [f32; N]);

impl<const N: usize> Default for SampledSpectrum<N> {
    fn default() -> Self {
        SampledSpectrum([0.0; N])
    }
}

impl<const N: usize> SampledSpectrum<N> {
    /// Every lane `v`.
    pub const fn splat(v: f32) -> Self {
        SampledSpectrum([v; N])
    }

    /// Every lane 0.
    pub const fn zero() -> Self {
        SampledSpectrum([0.0; N])
    }

    /// Lane i is `f(i)`.
    pub fn from_fn(f: impl FnMut(usize) -> f32) -> Self {
        SampledSpectrum(std::array::from_fn(f))
    }

    #[inline]
    /// `f` on every lane.
    pub fn map(self, mut f: impl FnMut(f32) -> f32) -> Self {
        let mut o = self.0;
        for v in &mut o {
            *v = f(*v);
        }
        SampledSpectrum(o)
    }

    /// The largest lane.
    pub fn max_value(&self) -> f32 {
        self.0.iter().copied().fold(f32::NEG_INFINITY, f32::max)
    }

    /// The smallest lane.
    pub fn min_value(&self) -> f32 {
        self.0.iter().copied().fold(f32::INFINITY, f32::min)
    }

    /// Are all lanes finite?
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }

    /// Are all lanes 0?
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&v| v == 0.0)
    }

    /// Square root per lane.
    pub fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }

    /// exp per lane.
    pub fn exp(self) -> Self {
        self.map(f32::exp)
    }

    /// Clamp every lane to [lo, hi].
    pub fn clamp(self, lo: f32, hi: f32) -> Self {
        self.map(|v| v.clamp(lo, hi))
    }

    /// Division that maps x/0 to 0 (lanes with zero pdf).
    pub fn safe_div(self, d: Self) -> Self {
        SampledSpectrum(std::array::from_fn(|i| if d.0[i] != 0.0 { self.0[i] / d.0[i] } else { 0.0 }))
    }

    /// The lanes.
    pub fn as_slice(&self) -> &[f32] {
        &self.0
    }

    /// The lanes, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f32] {
        &mut self.0
    }
}

impl<const N: usize> Index<usize> for SampledSpectrum<N> {
    type Output = f32;
    fn index(&self, i: usize) -> &f32 {
        &self.0[i]
    }
}

impl<const N: usize> IndexMut<usize> for SampledSpectrum<N> {
    fn index_mut(&mut self, i: usize) -> &mut f32 {
        &mut self.0[i]
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for SampledSpectrum<N> {
            type Output = Self;
            #[inline]
            fn $f(self, r: Self) -> Self {
                SampledSpectrum(std::array::from_fn(|i| self.0[i] $op r.0[i]))
            }
        }
        impl<const N: usize> $tr<f32> for SampledSpectrum<N> {
            type Output = Self;
            #[inline]
            fn $f(self, r: f32) -> Self {
                SampledSpectrum(std::array::from_fn(|i| self.0[i] $op r))
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl<const N: usize> Mul<SampledSpectrum<N>> for f32 {
    type Output = SampledSpectrum<N>;
    fn mul(self, r: SampledSpectrum<N>) -> SampledSpectrum<N> {
        r * self
    }
}

impl<const N: usize> AddAssign for SampledSpectrum<N> {
    #[inline]
    fn add_assign(&mut self, r: Self) {
        for i in 0..N {
            self.0[i] += r.0[i];
        }
    }
}

impl<const N: usize> MulAssign<f32> for SampledSpectrum<N> {
    #[inline]
    fn mul_assign(&mut self, r: f32) {
        for v in &mut self.0 {
            *v *= r;
        }
    }
}

impl<const N: usize> MulAssign for SampledSpectrum<N> {
    #[inline]
    fn mul_assign(&mut self, r: Self) {
        for i in 0..N {
            self.0[i] *= r.0[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanewise_arithmetic() {
        let a = SampledSpectrum::<4>([1.0, 2.0, 3.0, 4.0]);
        let b = SampledSpectrum::<4>::splat(2.0);
        assert_eq!((a * b).0, [2.0, 4.0, 6.0, 8.0]);
        assert_eq!((a + 1.0).0, [2.0, 3.0, 4.0, 5.0]);
        assert_eq!((a / b).0, [0.5, 1.0, 1.5, 2.0]);
        assert_eq!(a.safe_div(SampledSpectrum([0.0, 1.0, 0.0, 2.0])).0, [0.0, 2.0, 0.0, 2.0]);
        assert_eq!(a.max_value(), 4.0);
        assert_eq!(a.min_value(), 1.0);
    }

    #[test]
    fn weights_are_one_over_n_pdf() {
        let w = SampledWavelengths::<4>::new([400.0, 500.0, 600.0, 700.0], [0.5, 0.25, 0.0, 1.0]);
        assert_eq!(w.weights(), [0.5, 1.0, 0.0, 0.25]);
    }
}
