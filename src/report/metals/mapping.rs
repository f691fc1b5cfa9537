//! How the report's models are given "the same" highlight (docs/report-metals.md, "Mapping").
//!
//! * **Exponents from the microfacet roughness α** (Beckmann rms slope): Walter et al.,
//!   "Microfacet models for refraction through rough surfaces", EGSR 2007, §5.2 eq. 30, relate a
//!   Blinn-Phong distribution of exponent n to Beckmann's by `n = 2/α² − 2`. Phong's lobe is
//!   about the reflection vector, whose angle to the viewer is about twice the half-vector's
//!   angle to the normal, so its exponent is a quarter of that (`n_Phong = n/4`; e.g. Fisher &
//!   Woo, "R·E versus N·H specular highlights", Graphics Gems IV, 1994).
//! * **HTSG's surface statistics**: a Gaussian surface of rms height σ0 and autocorrelation
//!   length τ has rms slope `m = √2·σ0/τ` (He et al. 1991 §3; Beckmann & Spizzichino 1963), so
//!   `τ = √2·σ0/α` for a chosen σ0.
//! * **RGB coefficients**: `k_s` (Phong, Blinn-Phong) and `F0` (Schlick) are the linear sRGB of
//!   the metal's normal-incidence reflectance R0(λ) under the light, relative to the light's own
//!   colour: `k_c = rgb_c(R0·L) / rgb_c(L)`, rgb(S) = IEC sRGB of Σ S(λ)(x̄,ȳ,z̄)/Σȳ (1 nm). So an
//!   RGB renderer multiplying `k ⊙ rgb(L)` gets exactly the colour of R0 under L at normal
//!   incidence. Under D65, rgb(L) is white and k is simply the sRGB colour of R0.

use glam::DVec3;

use crate::brdf::conductor::normal_incidence;
use crate::colour::{Observer, srgb};
use crate::error::InputError;
use crate::spectrum::{ComplexIor, LAMBDA_MIN, N_1NM, OutOfRange, Spectrum, Tabulated};

/// Blinn-Phong exponent of Beckmann roughness α: `n = 2/α² − 2` (Walter et al. 2007, eq. 30),
/// at least 0.
pub fn blinn_phong_exponent(alpha: f64) -> f64 {
    (2.0 / (alpha * alpha) - 2.0).max(0.0)
}

/// Phong exponent of Beckmann roughness α: a quarter of [`blinn_phong_exponent`] (the angle
/// between r and v is about twice the angle between h and n).
pub fn phong_exponent(alpha: f64) -> f64 {
    0.25 * blinn_phong_exponent(alpha)
}

/// HTSG autocorrelation length τ \[µm\] that gives rms slope α with rms height σ0 \[µm\]:
/// `√2·σ0/τ = α`.
pub fn htsg_tau_um(sigma0_um: f64, alpha: f64) -> f64 {
    std::f64::consts::SQRT_2 * sigma0_um / alpha
}

/// The normal-incidence reflectance R0(λ) = |(η − 1)/(η + 1)|² of a metal, η = n + ik, on the
/// 1 nm grid of 360–830 nm (clamped outside).
pub fn r0_spectrum(ior: &ComplexIor) -> Result<Spectrum, InputError> {
    let lambda: Vec<f64> = (0..N_1NM).map(|i| LAMBDA_MIN + i as f64).collect();
    let r0 = lambda.iter().map(|&l| normal_incidence(ior.n.eval(l), ior.k.eval(l))).collect();
    Ok(Spectrum::tabulated(Tabulated::new(lambda, r0, OutOfRange::Clamp)?))
}

/// Linear sRGB (IEC matrix) of the radiance spectrum `s`: Σ s(λ)(x̄,ȳ,z̄)(λ)/Σȳ on the 1 nm grid,
/// CIE 1931 (conventions §1).
pub fn rgb_of(s: impl Fn(f64) -> f64) -> DVec3 {
    let cmf = Observer::Cie1931_2.cmf();
    let mut xyz = DVec3::ZERO;
    for (i, c) in cmf.xyz.iter().enumerate() {
        xyz += *c * s(LAMBDA_MIN + i as f64);
    }
    srgb::xyz_to_linear_srgb(xyz / cmf.y_sum)
}

/// The RGB coefficient of reflectance `r` under `light`: `rgb_c(r·L) / rgb_c(L)` per channel
/// (0 where the light has no such channel).
pub fn rgb_coefficient(r: &Spectrum, light: &Spectrum) -> DVec3 {
    let lit = rgb_of(|l| r.eval(l) * light.eval(l));
    let white = rgb_of(|l| light.eval(l));
    let q = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    DVec3::new(q(lit.x, white.x), q(lit.y, white.y), q(lit.z, white.z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::data::illuminant_spectrum;

    #[test]
    fn exponents_follow_walter_2007() {
        // α = 0.25: 2/0.0625 − 2 = 30; Phong a quarter of it
        assert!((blinn_phong_exponent(0.25) - 30.0).abs() < 1e-12);
        assert!((phong_exponent(0.25) - 7.5).abs() < 1e-12);
        // α = 1: n = 0 (a flat lobe); rougher still clamps at 0
        assert_eq!(blinn_phong_exponent(1.0), 0.0);
        assert_eq!(blinn_phong_exponent(2.0), 0.0);
        // the Beckmann and Blinn-Phong distributions then agree near the normal: both
        // D(h) ∝ 1 − tan²θ_h/α² to first order in θ_h², as (cos θ)^n ≈ 1 − (n+2)/2·θ² … here
        // only the second-order coefficients: (n + 2)/2 = 1/α²
        let a: f64 = 0.3;
        assert!(((blinn_phong_exponent(a) + 2.0) / 2.0 - 1.0 / (a * a)).abs() < 1e-12);
    }

    #[test]
    fn htsg_slope_is_alpha() {
        let tau = htsg_tau_um(0.18, 0.25);
        assert!((std::f64::consts::SQRT_2 * 0.18 / tau - 0.25).abs() < 1e-15);
        assert!((tau - 1.018_233_764_908_628).abs() < 1e-12);
    }

    #[test]
    fn coefficients_are_the_colour_of_r0_under_the_light() {
        let d65 = illuminant_spectrum("D65").unwrap();
        let a = illuminant_spectrum("A").unwrap();
        // a grey reflector is grey under any light
        for light in [&d65, &a] {
            let k = rgb_coefficient(&Spectrum::Constant(0.5), light);
            assert!((k - DVec3::splat(0.5)).abs().max_element() < 1e-12, "{k}");
        }
        // under D65, k is the sRGB colour of the reflectance (D65 is white in sRGB: its linear
        // sRGB at Y = 1 is (1, 1, 1) to the 4-digit matrix's rounding)
        let cu = crate::spectrum::metals::Library::new().metal("Cu").unwrap();
        let r0 = r0_spectrum(&cu).unwrap();
        let k = rgb_coefficient(&r0, &d65);
        let y = crate::scene::light::luminance(&d65);
        let direct = rgb_of(|l| r0.eval(l) * d65.eval(l) / y);
        assert!((k - direct).abs().max_element() < 2e-3, "{k} vs {direct}");
        // copper: red above green above blue, all in (0, 1)
        assert!(k.x > k.y && k.y > k.z && k.z > 0.3 && k.x < 1.0, "{k}");
        // R0 itself against the exact conductor Fresnel at normal incidence
        let (n, kk) = (cu.n.eval(550.0), cu.k.eval(550.0));
        assert!((r0.eval(550.0) - crate::brdf::conductor::conductor_f64(1.0, n, kk)).abs() < 1e-12);
    }
}
