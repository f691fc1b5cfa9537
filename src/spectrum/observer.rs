//! CIE standard observers: colour-matching functions x̄, ȳ, z̄ at 1 nm over 360–830 nm.

use std::sync::OnceLock;

use glam::DVec3;

use super::data::{CMF_1931_2, CMF_1964_10, Embedded, parse_embedded};
use super::{LAMBDA_MIN, N_1NM};
use crate::error::InputError;

/// CIE XYZ tristimulus values (the scale each function states: Y = 1 for a unit constant
/// radiance in the render convention, 0–100 in colorimetry). A name, not a new type: the
/// arithmetic is `glam`'s.
pub type Xyz = DVec3;

/// A CIE standard observer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Observer {
    /// CIE 1931 2° (the default everywhere in prism).
    #[default]
    Cie1931_2,
    /// CIE 1964 10°.
    Cie1964_10,
}

impl Observer {
    /// CLI / scene id.
    pub fn id(self) -> &'static str {
        match self {
            Observer::Cie1931_2 => "cie1931-2",
            Observer::Cie1964_10 => "cie1964-10",
        }
    }

    /// Parse `cie1931-2` or `cie1964-10`.
    pub fn parse(s: &str) -> Result<Self, InputError> {
        match s {
            "cie1931-2" => Ok(Observer::Cie1931_2),
            "cie1964-10" => Ok(Observer::Cie1964_10),
            _ => {
                Err(InputError::msg(format!("unknown observer `{s}`"))
                    .with_hint("use cie1931-2 or cie1964-10"))
            }
        }
    }

    /// The observer's tables (parsed on first use, then shared).
    pub fn cmf(self) -> &'static Cmf {
        static C1931: OnceLock<Cmf> = OnceLock::new();
        static C1964: OnceLock<Cmf> = OnceLock::new();
        match self {
            Observer::Cie1931_2 => C1931.get_or_init(|| Cmf::from_embedded(&CMF_1931_2)),
            Observer::Cie1964_10 => C1964.get_or_init(|| Cmf::from_embedded(&CMF_1964_10)),
        }
    }
}

/// Colour-matching functions tabulated at 1 nm from 360 to 830 nm (471 rows).
#[derive(Clone, Debug)]
pub struct Cmf {
    /// `xyz[i]` = (x̄, ȳ, z̄) at 360 + i nm.
    pub xyz: Vec<DVec3>,
    /// Σ ȳ over the 471 rows (Δλ = 1 nm): 106.856917… for CIE 1931 2°.
    pub y_sum: f64,
}

impl Cmf {
    fn from_embedded(e: &Embedded) -> Cmf {
        let t = parse_embedded(e);
        assert_eq!(t.lambda.len(), N_1NM, "spectra/{} must have 471 rows", e.path);
        for (i, &l) in t.lambda.iter().enumerate() {
            assert_eq!(l, LAMBDA_MIN + i as f64, "spectra/{} must be at 1 nm from 360", e.path);
        }
        let (x, y, z) = (t.column("x_bar").unwrap(), t.column("y_bar").unwrap(), t.column("z_bar").unwrap());
        let xyz: Vec<DVec3> = (0..N_1NM).map(|i| DVec3::new(x[i], y[i], z[i])).collect();
        let y_sum = y.iter().sum();
        Cmf { xyz, y_sum }
    }

    /// Wavelength of row `i`.
    #[inline]
    pub fn lambda(i: usize) -> f64 {
        LAMBDA_MIN + i as f64
    }

    /// (x̄, ȳ, z̄) at `lambda` nm, linear between the 1 nm rows, zero outside 360–830.
    #[inline]
    pub fn at(&self, lambda: f64) -> DVec3 {
        let t = lambda - LAMBDA_MIN;
        if !(t >= 0.0) || t > (N_1NM - 1) as f64 {
            return DVec3::ZERO;
        }
        let i = (t.floor() as usize).min(N_1NM - 2);
        let f = t - i as f64;
        self.xyz[i] * (1.0 - f) + self.xyz[i + 1] * f
    }
}

/// Σ_λ f(λ)·cmf(λ) over the 1 nm grid 360..=830 (no normalisation).
pub fn cmf_sum(observer: Observer, mut f: impl FnMut(f64) -> f64) -> Xyz {
    let cmf = observer.cmf();
    let mut acc = DVec3::ZERO;
    for (i, c) in cmf.xyz.iter().enumerate() {
        acc += *c * f(Cmf::lambda(i));
    }
    acc
}

/// Radiance → XYZ with Y(constant 1) = 1: the render convention
/// (X = Σ L(λ) x̄(λ) / Σ ȳ(λ) over the 1 nm table, 360–830 nm).
///
/// ```
/// use prism::spectrum::observer::{Observer, radiance_to_xyz};
///
/// let flat = radiance_to_xyz(Observer::Cie1931_2, |_| 1.0);
/// assert!((flat.y - 1.0).abs() < 1e-12);
/// // equal energy is near the E white point: x = y = 1/3 to three decimals
/// let s = flat.x + flat.y + flat.z;
/// assert!((flat.x / s - 1.0 / 3.0).abs() < 1e-3 && (flat.y / s - 1.0 / 3.0).abs() < 1e-3);
/// ```
pub fn radiance_to_xyz(observer: Observer, f: impl FnMut(f64) -> f64) -> Xyz {
    cmf_sum(observer, f) / observer.cmf().y_sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_sum_matches_colour_science() {
        // ../shared/data/cie/README.md: Σȳ = 106.856917101172 for the 1931 2° table.
        assert!((Observer::Cie1931_2.cmf().y_sum - 106.856917101172).abs() < 1e-9);
        let c = Observer::Cie1964_10.cmf();
        assert!(c.y_sum > 100.0 && c.y_sum < 120.0);
    }

    #[test]
    fn interpolation_hits_rows_and_is_zero_outside() {
        let c = Observer::Cie1931_2.cmf();
        assert_eq!(c.at(555.0), c.xyz[195]);
        assert_eq!(c.at(830.0), c.xyz[470]);
        assert_eq!(c.at(359.0), DVec3::ZERO);
        assert_eq!(c.at(831.0), DVec3::ZERO);
        let m = c.at(555.5);
        assert!((m.y - 0.5 * (c.xyz[195].y + c.xyz[196].y)).abs() < 1e-15);
    }
}
