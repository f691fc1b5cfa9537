//! ΔE00 of a cell against its row's spectral reference, per pixel (conventions §5:
//! [`pixel_delta_e`], lit where the reference's Y > [`LIT_Y`]), its statistics and the
//! false-colour map.

use crate::colour::image::{LIT_Y, pixel_delta_e};
use crate::colour::srgb::linear_srgb_to_xyz;

/// Per-pixel ΔE00; `None` where the reference is not lit.
pub fn delta_e_map(reference: &[[f32; 3]], test: &[[f32; 3]]) -> Vec<Option<f64>> {
    let v = |p: &[f32; 3]| glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
    reference
        .iter()
        .zip(test)
        .map(|(r, t)| (linear_srgb_to_xyz(v(r)).y > LIT_Y).then(|| pixel_delta_e(v(r), v(t))))
        .collect()
}

/// Mean, nearest-rank 95th percentile (the ⌈0.95·n⌉-th smallest) and maximum over lit pixels,
/// and their count. All 0 without lit pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Lit pixels.
    pub lit: usize,
    /// Mean ΔE00.
    pub mean: f64,
    /// Nearest-rank p95 ΔE00.
    pub p95: f64,
    /// Largest ΔE00.
    pub max: f64,
}

/// The [`Stats`] of a map.
pub fn stats(map: &[Option<f64>]) -> Stats {
    let mut v: Vec<f64> = map.iter().flatten().copied().collect();
    if v.is_empty() {
        return Stats::default();
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let rank = ((0.95 * n as f64).ceil() as usize).clamp(1, n);
    Stats { lit: n, mean: v.iter().sum::<f64>() / n as f64, p95: v[rank - 1], max: v[n - 1] }
}

/// Stops of the false-colour scale (viridis, sampled at 0, ¼, ½, ¾, 1; matplotlib's `_cm`
/// data): dark violet for 0, yellow at the top of the scale.
pub const STOPS: [[u8; 3]; 5] = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

/// Colour of ΔE00 `v` on a scale of 0…`top` (clamped), linear between [`STOPS`].
pub fn false_colour(v: f64, top: f64) -> [u8; 3] {
    let t = if top > 0.0 { (v / top).clamp(0.0, 1.0) } else { 0.0 } * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let u = t - i as f64;
    let mix = |c: usize| (STOPS[i][c] as f64 * (1.0 - u) + STOPS[i + 1][c] as f64 * u).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// Not lit: mid grey.
pub const UNLIT: [u8; 3] = [128, 128, 128];

/// The map as 8-bit sRGB pixels.
pub fn map_pixels(map: &[Option<f64>], top: f64) -> Vec<[u8; 3]> {
    map.iter().map(|d| d.map_or(UNLIT, |v| false_colour(v, top))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_is_nearest_rank_over_lit_pixels() {
        let mut m: Vec<Option<f64>> = (1..=20).map(|i| Some(i as f64)).collect();
        m.push(None);
        let s = stats(&m);
        assert_eq!((s.lit, s.p95, s.max), (20, 19.0, 20.0));
        assert!((s.mean - 10.5).abs() < 1e-12);
        assert_eq!(stats(&[None, None]), Stats::default());
        assert_eq!(stats(&[Some(3.0)]).p95, 3.0);
        // 21 values: ⌈0.95·21⌉ = ⌈19.95⌉ = 20, the 20th smallest
        let m: Vec<Option<f64>> = (1..=21).map(|i| Some(i as f64)).collect();
        assert_eq!(stats(&m).p95, 20.0);
    }

    #[test]
    fn map_is_lit_by_the_reference_and_zero_for_equal_pixels() {
        let r = [[0.5f32, 0.4, 0.3], [0.0, 0.0, 0.0]];
        let t = [[0.5f32, 0.4, 0.3], [1.0, 1.0, 1.0]];
        assert_eq!(delta_e_map(&r, &t), vec![Some(0.0), None]);
        let t2 = [[0.3f32, 0.4, 0.5], [0.0, 0.0, 0.0]];
        assert!(delta_e_map(&r, &t2)[0].unwrap() > 5.0);
    }

    #[test]
    fn scale_ends_and_clamps() {
        assert_eq!(false_colour(0.0, 10.0), STOPS[0]);
        assert_eq!(false_colour(10.0, 10.0), STOPS[4]);
        assert_eq!(false_colour(99.0, 10.0), STOPS[4]);
        assert_eq!(false_colour(5.0, 10.0), STOPS[2]);
    }
}
