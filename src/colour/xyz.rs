//! Spectrum → CIE XYZ.
//!
//! prism's radiometric convention (conventions §1): the exact target is the 1 nm sum
//! `XYZ = Σ_λ L(λ)(x̄, ȳ, z̄)(λ) / Σ_λ ȳ(λ)` over 360–830, so a constant radiance of 1 has Y = 1.
//! The colorimetric convention of `prism xyz` follows colour-science's
//! `sd_to_XYZ(method="Integration")` with the full CMF table: emissive `k = 100/Σȳ`,
//! reflectance `k = 100/Σ(ȳ S)`.

use glam::DVec3;

use super::Xyz;
use crate::spectrum::Spectrum;
pub use crate::spectrum::observer::{Observer, cmf_sum, radiance_to_xyz};

/// Emissive colorimetry on the 0–100 scale: `k = 100/Σȳ` (equal energy → Y = 100).
pub fn emissive_xyz(observer: Observer, s: &Spectrum) -> Xyz {
    radiance_to_xyz(observer, |l| s.eval(l)) * 100.0
}

/// Reflectance colorimetry under an illuminant on the 0–100 scale: `k = 100/Σ(ȳ S)`
/// (a perfect white → Y = 100).
pub fn reflectance_xyz(observer: Observer, r: &Spectrum, illuminant: &Spectrum) -> Xyz {
    let num = cmf_sum(observer, |l| r.eval(l) * illuminant.eval(l));
    let den = cmf_sum(observer, |l| illuminant.eval(l)).y;
    num * (100.0 / den)
}

/// Chromaticity (x, y) of an XYZ triple; (0, 0) for black.
pub fn xyz_to_xy(xyz: Xyz) -> [f64; 2] {
    let s = xyz.x + xyz.y + xyz.z;
    if s == 0.0 { [0.0, 0.0] } else { [xyz.x / s, xyz.y / s] }
}

/// XYZ (Y = 1 scale) of chromaticity (x, y) with luminance `y_lum`.
pub fn xy_to_xyz(xy: [f64; 2], y_lum: f64) -> Xyz {
    DVec3::new(xy[0] * y_lum / xy[1], y_lum, (1.0 - xy[0] - xy[1]) * y_lum / xy[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::data::illuminant_spectrum;

    #[test]
    fn unit_radiance_has_unit_luminance() {
        let xyz = radiance_to_xyz(Observer::Cie1931_2, |_| 1.0);
        assert!((xyz.y - 1.0).abs() < 1e-15);
        assert!((emissive_xyz(Observer::Cie1931_2, &Spectrum::Constant(1.0)).y - 100.0).abs() < 1e-12);
    }

    #[test]
    fn perfect_white_under_d65() {
        // ../shared/data/cie/srgb_colour.txt: (95.04707649452452, 100, 108.88284224364946)
        let d65 = illuminant_spectrum("D65").unwrap();
        let w = reflectance_xyz(Observer::Cie1931_2, &Spectrum::Constant(1.0), &d65);
        assert!((w - DVec3::new(95.04707649452452, 100.0, 108.88284224364946)).abs().max_element() < 1e-9);
        let xy = xyz_to_xy(w);
        assert!((xy[0] - 0.3127269499795595).abs() < 1e-12 && (xy[1] - 0.32902321829706677).abs() < 1e-12);
    }
}
