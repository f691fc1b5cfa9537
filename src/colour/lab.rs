//! CIE 1976 L*a*b* (CIE 015:2018 §8.2.1), with the exact rational constants
//! ε = 216/24389 and κ = 24389/27 (as colour-science).

use glam::DVec3;

use super::Xyz;
use super::srgb::D65_XY;
use super::xyz::xy_to_xyz;

/// A CIELAB colour (L*, a*, b*) against some white: its own type, so a Lab value cannot be
/// passed where XYZ or linear RGB (both `DVec3`) is expected, nor the other way round.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lab {
    /// Lightness L* (0 black, 100 the white).
    pub l: f64,
    /// a* (green − / red +).
    pub a: f64,
    /// b* (blue − / yellow +).
    pub b: f64,
}

impl Lab {
    /// (L*, a*, b*).
    pub const fn new(l: f64, a: f64, b: f64) -> Lab {
        Lab { l, a, b }
    }

    /// From `[L*, a*, b*]`.
    pub const fn from_array([l, a, b]: [f64; 3]) -> Lab {
        Lab { l, a, b }
    }

    /// `[L*, a*, b*]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.l, self.a, self.b]
    }

    /// The largest |difference| of the three coordinates (a tolerance check, not a colour
    /// difference: that is [`super::delta_e_2000`]).
    pub fn max_abs_diff(self, other: Lab) -> f64 {
        (self.l - other.l).abs().max((self.a - other.a).abs()).max((self.b - other.b).abs())
    }
}

const EPSILON: f64 = 216.0 / 24389.0;
const KAPPA: f64 = 24389.0 / 27.0;

#[inline]
fn f(t: f64) -> f64 {
    if t > EPSILON { t.cbrt() } else { (KAPPA * t + 16.0) / 116.0 }
}

/// XYZ → L*a*b* against the white `white` (same scale as `xyz`, e.g. Y_w = 1).
pub fn xyz_to_lab(xyz: Xyz, white: Xyz) -> Lab {
    let fx = f(xyz.x / white.x);
    let fy = f(xyz.y / white.y);
    let fz = f(xyz.z / white.z);
    Lab::new(116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz))
}

/// The D65 white of conventions §5: xy (0.3127, 0.3290), Y_w = 1.
pub fn d65_white() -> Xyz {
    xy_to_xyz(D65_XY, 1.0)
}

/// XYZ (Y_w = 1) → L*a*b* with the D65 white of conventions §5.
pub fn xyz_to_lab_d65(xyz: Xyz) -> Lab {
    xyz_to_lab(xyz, d65_white())
}

/// L*a*b* → XYZ (inverse of [`xyz_to_lab`]).
pub fn lab_to_xyz(lab: Lab, white: Xyz) -> Xyz {
    let fy = (lab.l + 16.0) / 116.0;
    let fx = fy + lab.a / 500.0;
    let fz = fy - lab.b / 200.0;
    let inv = |t: f64| {
        let t3 = t * t * t;
        if t3 > EPSILON { t3 } else { (116.0 * t - 16.0) / KAPPA }
    };
    let yr = if lab.l > KAPPA * EPSILON { fy * fy * fy } else { lab.l / KAPPA };
    DVec3::new(inv(fx) * white.x, yr * white.y, inv(fz) * white.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_is_l100_and_round_trip() {
        let w = d65_white();
        let lab = xyz_to_lab_d65(w);
        assert!(lab.max_abs_diff(Lab::new(100.0, 0.0, 0.0)) < 1e-12);
        for xyz in [DVec3::new(0.2, 0.3, 0.1), DVec3::new(0.001, 0.002, 0.003), DVec3::new(0.9, 0.5, 1.2)] {
            let back = lab_to_xyz(xyz_to_lab(xyz, w), w);
            assert!((back - xyz).abs().max_element() < 1e-12, "{xyz:?} -> {back:?}");
        }
    }
}
