//! Linear RGB spaces besides sRGB: ITU-R BT.2020, Display P3 and ACEScg (AP1).
//!
//! `XYZ → RGB = M_space · M_CAT · XYZ`, as colour-science's
//! `colour.XYZ_to_RGB(XYZ, space, illuminant=D65 xy (0.3127, 0.3290), chromatic_adaptation_transform=CAT)`:
//!
//! * `M_space` is the inverse of the normalised primary matrix (SMPTE RP 177) from the space's
//!   primaries and white point; for sRGB prism keeps the IEC 61966-2-1 4-digit matrix
//!   ([`crate::colour::srgb::XYZ_TO_SRGB`]).
//! * `M_CAT` is the von Kries adaptation `M⁻¹ diag(ρ_dst/ρ_src) M` in the cone space M of
//!   [`Cat::Bradford`] (prism's default) or [`Cat::Cat02`], from the D65 xy (0.3127, 0.3290) of
//!   prism's XYZ to the space's white (both Y = 1). Rec.2020 and Display P3 are D65 spaces, so the
//!   adaptation is the identity up to rounding; ACEScg's white is the ACES white
//!   (0.32168, 0.33767), so it matters there.

use glam::DMat3;

use super::srgb::{D65_XY, XYZ_TO_SRGB};
use super::xyz::xy_to_xyz;
use super::{LinearRgb, Xyz};
use crate::error::InputError;

/// A chromatic adaptation transform (the cone-response matrix of a von Kries adaptation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Cat {
    /// Lam 1985 / ICC (colour's `"Bradford"`). prism's default.
    #[default]
    Bradford,
    /// CIECAM02 (colour's `"CAT02"`).
    Cat02,
}

impl Cat {
    /// The cone-response matrix (rows as published).
    pub fn matrix(self) -> DMat3 {
        let r = match self {
            Cat::Bradford => {
                [[0.8951, 0.2664, -0.1614], [-0.7502, 1.7135, 0.0367], [0.0389, -0.0685, 1.0296]]
            }
            Cat::Cat02 => [[0.7328, 0.4296, -0.1624], [-0.7036, 1.6975, 0.0061], [0.0030, 0.0136, 0.9834]],
        };
        DMat3::from_cols_array_2d(&r).transpose()
    }

    /// The name `parse` accepts.
    pub fn id(self) -> &'static str {
        match self {
            Cat::Bradford => "bradford",
            Cat::Cat02 => "cat02",
        }
    }

    /// Parse `bradford` or `cat02` (any case).
    pub fn parse(s: &str) -> Result<Self, InputError> {
        match s.to_ascii_lowercase().as_str() {
            "bradford" => Ok(Cat::Bradford),
            "cat02" => Ok(Cat::Cat02),
            _ => Err(InputError::msg(format!("unknown chromatic adaptation `{s}`"))
                .with_hint("use bradford or cat02")),
        }
    }
}

/// Von Kries adaptation matrix from white `src_xy` to `dst_xy` (both Y = 1).
pub fn adaptation_matrix(src_xy: [f64; 2], dst_xy: [f64; 2], cat: Cat) -> DMat3 {
    let m = cat.matrix();
    let rho_src = m * xy_to_xyz(src_xy, 1.0);
    let rho_dst = m * xy_to_xyz(dst_xy, 1.0);
    m.inverse() * DMat3::from_diagonal(rho_dst / rho_src) * m
}

/// The normalised primary matrix (RGB → XYZ) of primaries `p` (xy of R, G, B) and white `w`.
pub fn normalised_primary_matrix(p: [[f64; 2]; 3], w: [f64; 2]) -> DMat3 {
    let prim = DMat3::from_cols(xy_to_xyz(p[0], 1.0), xy_to_xyz(p[1], 1.0), xy_to_xyz(p[2], 1.0));
    let s = prim.inverse() * xy_to_xyz(w, 1.0);
    prim * DMat3::from_diagonal(s)
}

/// A linear RGB space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RgbSpace {
    /// IEC 61966-2-1 (the render convention; 4-digit matrix).
    Srgb,
    /// ITU-R BT.2020, D65.
    Rec2020,
    /// Display P3 (DCI-P3 primaries, D65 white).
    DisplayP3,
    /// ACEScg (AP1 primaries, ACES white ≈ D60).
    AcesCg,
}

impl RgbSpace {
    /// Every space, sRGB first.
    pub const ALL: [RgbSpace; 4] = [RgbSpace::Srgb, RgbSpace::Rec2020, RgbSpace::DisplayP3, RgbSpace::AcesCg];

    /// The name `parse` accepts.
    pub fn id(self) -> &'static str {
        match self {
            RgbSpace::Srgb => "srgb",
            RgbSpace::Rec2020 => "rec2020",
            RgbSpace::DisplayP3 => "display-p3",
            RgbSpace::AcesCg => "acescg",
        }
    }

    /// Parse a space name (`srgb`, `rec2020`, `display-p3`, `acescg`).
    pub fn parse(s: &str) -> Result<Self, InputError> {
        RgbSpace::ALL.iter().copied().find(|r| r.id().eq_ignore_ascii_case(s)).ok_or_else(|| {
            InputError::msg(format!("unknown RGB space `{s}`"))
                .with_hint("use srgb, rec2020, display-p3 or acescg")
        })
    }

    /// xy of the R, G, B primaries.
    pub fn primaries(self) -> [[f64; 2]; 3] {
        match self {
            RgbSpace::Srgb => [[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]],
            RgbSpace::Rec2020 => [[0.708, 0.292], [0.170, 0.797], [0.131, 0.046]],
            RgbSpace::DisplayP3 => [[0.680, 0.320], [0.265, 0.690], [0.150, 0.060]],
            RgbSpace::AcesCg => [[0.713, 0.293], [0.165, 0.830], [0.128, 0.044]],
        }
    }

    /// xy of the space's white.
    pub fn white(self) -> [f64; 2] {
        match self {
            RgbSpace::AcesCg => [0.32168, 0.33767],
            _ => D65_XY,
        }
    }

    /// XYZ (relative to the space's own white) → linear RGB.
    pub fn xyz_to_rgb_matrix(self) -> DMat3 {
        match self {
            RgbSpace::Srgb => XYZ_TO_SRGB,
            s => normalised_primary_matrix(s.primaries(), s.white()).inverse(),
        }
    }

    /// prism XYZ (D65 white xy (0.3127, 0.3290)) → linear RGB in this space, adapting with `cat`.
    pub fn from_xyz_matrix(self, cat: Cat) -> DMat3 {
        self.xyz_to_rgb_matrix() * adaptation_matrix(D65_XY, self.white(), cat)
    }

    /// prism XYZ (Y_white = 1, D65) → linear RGB.
    pub fn from_xyz(self, xyz: Xyz, cat: Cat) -> LinearRgb {
        self.from_xyz_matrix(cat) * xyz
    }

    /// Linear RGB → prism XYZ (the inverse of [`Self::from_xyz`]).
    pub fn to_xyz(self, rgb: LinearRgb, cat: Cat) -> Xyz {
        self.from_xyz_matrix(cat).inverse() * rgb
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;

    #[test]
    fn d65_spaces_map_white_to_one() {
        let w = xy_to_xyz(D65_XY, 1.0);
        for s in [RgbSpace::Rec2020, RgbSpace::DisplayP3] {
            for cat in [Cat::Bradford, Cat::Cat02] {
                let rgb = s.from_xyz(w, cat);
                assert!((rgb - DVec3::ONE).abs().max_element() < 1e-14, "{s:?}: {rgb:?}");
            }
        }
        // ACEScg: D65 white is adapted to the ACES white, then maps to (1, 1, 1)
        let rgb = RgbSpace::AcesCg.from_xyz(w, Cat::Bradford);
        assert!((rgb - DVec3::ONE).abs().max_element() < 1e-14, "{rgb:?}");
        let back = RgbSpace::AcesCg.to_xyz(rgb, Cat::Bradford);
        assert!((back - w).abs().max_element() < 1e-14);
        assert_eq!(RgbSpace::parse("ACEScg").unwrap(), RgbSpace::AcesCg);
        assert!(RgbSpace::parse("prophoto").is_err());
    }
}
