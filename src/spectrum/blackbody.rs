//! Planck's law: spectral radiance of a black body at temperature T.
//!
//! `B(λ, T) = 2hc² / λ⁵ · 1 / (exp(hc / (λ k_B T)) − 1)` in W m⁻² sr⁻¹ m⁻¹; prism returns it
//! per nanometre (× 1e-9), as Mitsuba 3's `blackbody` plugin does. Constants are the exact SI
//! (2019) values.

/// Planck constant h [J s] (exact).
pub const PLANCK_H: f64 = 6.626_070_15e-34;
/// Speed of light c [m/s] (exact).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;
/// Boltzmann constant k_B [J/K] (exact).
pub const BOLTZMANN_K: f64 = 1.380_649e-23;

/// A black body at `kelvin`; `eval` is spectral radiance in W m⁻² sr⁻¹ nm⁻¹.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blackbody {
    /// Temperature in kelvin.
    pub kelvin: f64,
}

impl Blackbody {
    /// A black body at `kelvin` (None unless finite and positive).
    pub fn new(kelvin: f64) -> Option<Self> {
        (kelvin.is_finite() && kelvin > 0.0).then_some(Blackbody { kelvin })
    }

    /// Spectral radiance at `lambda_nm` [W m⁻² sr⁻¹ nm⁻¹].
    #[inline]
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        planck(lambda_nm, self.kelvin)
    }

    /// Wien's displacement: wavelength of the maximum, nm.
    pub fn peak_nm(&self) -> f64 {
        2.897_771_955e6 / self.kelvin
    }
}

/// Planck's law per nm. `expm1` keeps the Rayleigh–Jeans end accurate.
#[inline]
pub fn planck(lambda_nm: f64, kelvin: f64) -> f64 {
    if !(lambda_nm > 0.0) {
        return 0.0;
    }
    let l = lambda_nm * 1e-9;
    let c1 = 2.0 * PLANCK_H * SPEED_OF_LIGHT * SPEED_OF_LIGHT;
    let x = PLANCK_H * SPEED_OF_LIGHT / (l * BOLTZMANN_K * kelvin);
    c1 / (l.powi(5) * x.exp_m1()) * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planck_reference_value() {
        // 6500 K at 500 nm: 2hc²/λ⁵/(e^x − 1) computed by hand in f64 (x = 4.42680...).
        let v = planck(500.0, 6500.0);
        let x: f64 = 6.62607015e-34 * 299792458.0 / (500e-9 * 1.380649e-23 * 6500.0);
        let expect =
            2.0 * 6.62607015e-34 * 299792458.0f64.powi(2) / (500e-9f64).powi(5) / (x.exp() - 1.0) * 1e-9;
        assert!((v / expect - 1.0).abs() < 1e-14);
        // Stefan–Boltzmann: π ∫ B dλ = σ T⁴ (σ = 5.670374419e-8), checked numerically.
        let t = 3000.0;
        let mut s = 0.0;
        let mut l = 10.0;
        while l < 200_000.0 {
            s += planck(l + 0.25, t) * 0.5;
            l += 0.5;
        }
        let sigma = 5.670374419e-8;
        assert!((std::f64::consts::PI * s / (sigma * t.powi(4)) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn wien_peak() {
        let b = Blackbody::new(5000.0).unwrap();
        let p = b.peak_nm();
        assert!(b.eval(p) > b.eval(p - 2.0) && b.eval(p) > b.eval(p + 2.0));
        assert!(Blackbody::new(0.0).is_none() && Blackbody::new(f64::NAN).is_none());
    }
}
