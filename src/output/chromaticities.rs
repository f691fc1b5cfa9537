//! The RGB primaries and white point an image's values refer to (the OpenEXR
//! `chromaticities` attribute), and the conversion of other primaries to prism's linear sRGB.
//!
//! RGB in primaries P with white W → XYZ by the normalised primary matrix (SMPTE RP 177) of
//! (P, W) → von Kries adaptation from W to D65 (Bradford, [`crate::colour::rgb_spaces::Cat`]) →
//! linear sRGB by the IEC 61966-2-1 4-digit matrix. An image whose chromaticities are sRGB's
//! (within 1e-4, the precision files store them with) is left as it is.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::LinearImage;
use crate::colour::rgb_spaces::{Cat, adaptation_matrix, normalised_primary_matrix};
use crate::colour::srgb::{D65_XY, XYZ_TO_SRGB};
use crate::error::{Error, InputError, Location};

/// CIE xy of the red, green and blue primaries and of the white point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chromaticities {
    /// Red primary (x, y).
    pub red: [f64; 2],
    /// Green primary (x, y).
    pub green: [f64; 2],
    /// Blue primary (x, y).
    pub blue: [f64; 2],
    /// White point (x, y).
    pub white: [f64; 2],
}

/// IEC 61966-2-1 sRGB / ITU-R BT.709 primaries with the D65 white (what prism writes).
pub const SRGB: Chromaticities =
    Chromaticities { red: [0.64, 0.33], green: [0.30, 0.60], blue: [0.15, 0.06], white: D65_XY };

impl Chromaticities {
    /// Are these sRGB's chromaticities, within 1e-4 in x and y?
    pub fn is_srgb(&self) -> bool {
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() <= 1e-4 && (a[1] - b[1]).abs() <= 1e-4;
        close(self.red, SRGB.red)
            && close(self.green, SRGB.green)
            && close(self.blue, SRGB.blue)
            && close(self.white, SRGB.white)
    }

    /// The matrix from RGB in these primaries to prism's linear sRGB (identity for sRGB).
    pub fn to_srgb_matrix(&self) -> DMat3 {
        if self.is_srgb() {
            return DMat3::IDENTITY;
        }
        let npm = normalised_primary_matrix([self.red, self.green, self.blue], self.white);
        XYZ_TO_SRGB * adaptation_matrix(self.white, D65_XY, Cat::Bradford) * npm
    }
}

/// The `chromaticities` attribute of an OpenEXR file, if it has one.
pub fn read_exr_chromaticities(path: &Path) -> Result<Option<Chromaticities>, Error> {
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| {
        Error::Input(InputError::new(Location::path(path), format!("cannot read EXR header: {e}")))
    })?;
    let c = meta.headers.first().and_then(|h| h.shared_attributes.chromaticities);
    let xy = |v: exr::math::Vec2<f32>| [v.0 as f64, v.1 as f64];
    Ok(c.map(|c| Chromaticities { red: xy(c.red), green: xy(c.green), blue: xy(c.blue), white: xy(c.white) }))
}

/// Convert `img` from RGB in `c` to linear sRGB, in place.
pub fn convert_to_srgb(img: &mut LinearImage, c: &Chromaticities) {
    if c.is_srgb() {
        return;
    }
    let m = c.to_srgb_matrix();
    for p in &mut img.rgb {
        let v = m * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        *p = [v.x as f32, v.y as f32, v.z as f32];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rec2020_to_srgb_matches_bt2087() {
        // ITU-R BT.2087-0, the BT.2020 → BT.709 matrix (both D65), 4 decimals
        let want = [[1.6605, -0.5876, -0.0728], [-0.1246, 1.1329, -0.0083], [-0.0182, -0.1006, 1.1187]];
        let c = Chromaticities {
            red: [0.708, 0.292],
            green: [0.170, 0.797],
            blue: [0.131, 0.046],
            white: D65_XY,
        };
        let m = c.to_srgb_matrix();
        for (r, row) in want.iter().enumerate() {
            for (col, w) in row.iter().enumerate() {
                assert!((m.col(col)[r] - w).abs() < 1.5e-3, "({r}, {col}): {} vs {w}", m.col(col)[r]);
            }
        }
        assert!(!c.is_srgb() && SRGB.is_srgb());
        assert_eq!(SRGB.to_srgb_matrix(), DMat3::IDENTITY);
    }
}
