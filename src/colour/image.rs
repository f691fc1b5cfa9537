//! The one image comparison every report and benchmark uses (conventions §5).
//!
//! For each pixel: linear sRGB (render convention) → XYZ with the IEC 61966-2-1 matrix
//! ([`crate::colour::srgb::SRGB_TO_XYZ`]) → CIELAB against the D65 white xy (0.3127, 0.3290) with
//! Y_w = 1, no exposure change → CIEDE2000 (k_L = k_C = k_H = 1). A pixel is *lit* when the
//! reference's Y > 1e-3. Reported:
//!
//! * `mean`, `p99`, `max`: ΔE00 over lit pixels. The percentile is the nearest-rank one: the
//!   ⌈0.99·n⌉-th smallest of the n lit values (so p99 is an observed value, never interpolated).
//! * `rmse`: `√(Σ_pixels Σ_channels (test − ref)² / (3·W·H))` over *all* pixels, linear sRGB.
//! * `rel_rmse = rmse / mean(ref)`, mean(ref) over all pixels and the three channels.
//!
//! With no lit pixels the ΔE statistics are 0 (and `lit = 0` says so); with mean(ref) = 0,
//! `rel_rmse` is 0 when rmse is 0 and +∞ otherwise. Inputs are f32 triples, computed in f64.

use std::fmt;

use glam::DVec3;

use super::delta_e::delta_e_2000;
use super::lab::xyz_to_lab_d65;
use super::srgb::linear_srgb_to_xyz;
use crate::error::InputError;

/// Reference luminance above which a pixel counts as lit.
pub const LIT_Y: f64 = 1e-3;

/// A borrowed linear-sRGB image: `pixels[y * width + x]`.
#[derive(Clone, Copy, Debug)]
pub struct RgbImageView<'a> {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major linear sRGB pixels, top row first.
    pub pixels: &'a [[f32; 3]],
}

impl<'a> RgbImageView<'a> {
    /// A view of `pixels` as a `width` × `height` image.
    pub fn new(width: usize, height: usize, pixels: &'a [[f32; 3]]) -> Self {
        RgbImageView { width, height, pixels }
    }
}

/// The statistics of conventions §5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaEStats {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Number of lit pixels (reference Y > 1e-3).
    pub lit: usize,
    /// Mean ΔE00 over lit pixels.
    pub mean: f64,
    /// Nearest-rank 99th percentile of ΔE00 over lit pixels.
    pub p99: f64,
    /// Largest ΔE00 over lit pixels.
    pub max: f64,
    /// RMSE over all pixels and channels (linear sRGB).
    pub rmse: f64,
    /// rmse / mean(reference).
    pub rel_rmse: f64,
}

impl fmt::Display for DeltaEStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "ΔE00 lit mean {:.4} p99 {:.4} max {:.4} ({} of {} pixels lit) | RMSE {:.4e} rel {:.4e}",
            self.mean,
            self.p99,
            self.max,
            self.lit,
            self.width * self.height,
            self.rmse,
            self.rel_rmse
        )
    }
}

/// ΔE00 of one pixel pair (linear sRGB, conventions §5).
pub fn pixel_delta_e(reference: super::LinearRgb, test: super::LinearRgb) -> f64 {
    delta_e_2000(xyz_to_lab_d65(linear_srgb_to_xyz(reference)), xyz_to_lab_d65(linear_srgb_to_xyz(test)))
}

fn check(name: &str, img: &RgbImageView) -> Result<(), InputError> {
    if img.pixels.len() != img.width * img.height {
        return Err(InputError::msg(format!(
            "the {name} image is {}×{} but holds {} pixels",
            img.width,
            img.height,
            img.pixels.len()
        )));
    }
    if let Some(i) = img.pixels.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        let w = img.width.max(1);
        return Err(InputError::msg(format!(
            "the {name} image has a non-finite value at pixel ({}, {}): {:?}",
            i % w,
            i / w,
            img.pixels[i]
        )));
    }
    Ok(())
}

/// Compare `test` against `reference` (conventions §5). Errors on mismatched sizes or
/// non-finite pixels.
pub fn image_delta_e(reference: RgbImageView, test: RgbImageView) -> Result<DeltaEStats, InputError> {
    check("reference", &reference)?;
    check("test", &test)?;
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(InputError::msg(format!(
            "image sizes differ: reference {}×{}, test {}×{}",
            reference.width, reference.height, test.width, test.height
        )));
    }
    let mut de = Vec::new();
    let (mut se, mut sum_ref) = (0.0f64, 0.0f64);
    for (r, t) in reference.pixels.iter().zip(test.pixels) {
        let r = DVec3::new(r[0] as f64, r[1] as f64, r[2] as f64);
        let t = DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64);
        let d = t - r;
        se += d.dot(d);
        sum_ref += r.x + r.y + r.z;
        if linear_srgb_to_xyz(r).y > LIT_Y {
            de.push(pixel_delta_e(r, t));
        }
    }
    let n = reference.pixels.len();
    let rmse = if n == 0 { 0.0 } else { (se / (3 * n) as f64).sqrt() };
    let mean_ref = if n == 0 { 0.0 } else { sum_ref / (3 * n) as f64 };
    let rel_rmse = if rmse == 0.0 {
        0.0
    } else if mean_ref > 0.0 {
        rmse / mean_ref
    } else {
        f64::INFINITY
    };
    let lit = de.len();
    let (mean, p99, max) = if lit == 0 {
        (0.0, 0.0, 0.0)
    } else {
        let mean = de.iter().sum::<f64>() / lit as f64;
        de.sort_by(f64::total_cmp);
        // nearest rank: the ⌈0.99 n⌉-th smallest (1-based)
        let rank = (99 * lit).div_ceil(100).max(1);
        (mean, de[rank - 1], de[lit - 1])
    };
    Ok(DeltaEStats { width: reference.width, height: reference.height, lit, mean, p99, max, rmse, rel_rmse })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_zero_error() {
        let px = vec![[0.2f32, 0.4, 0.6]; 6];
        let s = image_delta_e(RgbImageView::new(3, 2, &px), RgbImageView::new(3, 2, &px)).unwrap();
        assert_eq!((s.lit, s.mean, s.p99, s.rmse, s.rel_rmse), (6, 0.0, 0.0, 0.0, 0.0));
        assert!(s.to_string().contains("6 of 6 pixels lit"), "{s}");
    }

    #[test]
    fn sizes_and_values_are_checked() {
        let a = vec![[0.5f32; 3]; 4];
        let b = vec![[0.5f32; 3]; 6];
        assert!(image_delta_e(RgbImageView::new(2, 2, &a), RgbImageView::new(3, 2, &b)).is_err());
        assert!(image_delta_e(RgbImageView::new(2, 3, &a), RgbImageView::new(2, 2, &a)).is_err());
        let mut c = a.clone();
        c[3][1] = f32::NAN;
        let e = image_delta_e(RgbImageView::new(2, 2, &a), RgbImageView::new(2, 2, &c)).unwrap_err();
        assert!(e.to_string().contains("pixel (1, 1)"), "{e}");
    }
}
