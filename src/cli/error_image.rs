//! `prism diff --error-image FILE`: per-pixel CIEDE2000 in false colour (viridis, 0 → dark
//! violet, the scale's top → yellow) with a scale bar under the image: the colour ramp and its
//! two end values drawn in a 3×5 pixel font. The scale's top is also stored as the PNG text
//! `prism:error_scale_max` (with `prism:error_metric` = `deltaE00`).

use std::path::Path;

use prism::error::Error;
use prism::output::{self, LinearImage, WriteOptions};

/// viridis (matplotlib, van der Walt & Smith 2015) at 0, 1/8, …, 1, sRGB-encoded 8-bit.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// The colour of `t` in [0, 1] (clamped), sRGB-encoded 8-bit, linear between the samples.
pub fn viridis(t: f64) -> [u8; 3] {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 1.0 } * 8.0;
    let i = (t.floor() as usize).min(7);
    let f = t - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [0, 1, 2].map(|c| (a[c] as f64 + f * (b[c] as f64 - a[c] as f64)).round() as u8)
}

/// 3×5 glyphs, rows top to bottom, 3 bits each (left bit first).
fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        'e' => [0, 3, 7, 4, 3],
        '-' => [0, 0, 7, 0, 0],
        '+' => [0, 2, 7, 2, 0],
        _ => [0; 5],
    }
}

/// A short label for a scale value: 3 significant digits, e-notation below 0.01.
pub fn label(v: f64) -> String {
    match v {
        0.0 => "0".to_string(),
        v if v < 0.01 => format!("{v:.1e}"),
        v if v < 1.0 => format!("{v:.3}"),
        v if v < 10.0 => format!("{v:.2}"),
        v if v < 100.0 => format!("{v:.1}"),
        v => format!("{v:.0}"),
    }
}

/// An 8-bit sRGB canvas.
struct Canvas {
    w: usize,
    h: usize,
    px: Vec<[u8; 3]>,
}

impl Canvas {
    fn text(&mut self, s: &str, x0: usize, y0: usize, scale: usize) {
        for (k, c) in s.chars().enumerate() {
            for (row, bits) in glyph(c).iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) == 0 {
                        continue;
                    }
                    for dy in 0..scale {
                        for dx in 0..scale {
                            let (x, y) = (x0 + (k * 4 + col) * scale + dx, y0 + row * scale + dy);
                            if x < self.w && y < self.h {
                                self.px[y * self.w + x] = [255, 255, 255];
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Height in pixels of the scale bar strip for an image `w` pixels wide, and the font scale.
pub fn bar_height(w: usize) -> (usize, usize) {
    let scale = if w >= 160 { 2 } else { 1 };
    (3 + 8 * scale + 2 + 5 * scale + 2, scale)
}

/// Write the ΔE00 map `de` (w × h) to `path` (PNG) with the scale 0..`max`.
pub fn write(path: &Path, w: usize, h: usize, de: &[f64], max: f64) -> Result<(), Error> {
    let (bar, scale) = bar_height(w);
    let mut c = Canvas { w, h: h + bar, px: vec![[0, 0, 0]; w * (h + bar)] };
    for (i, &d) in de.iter().enumerate() {
        c.px[i] = viridis(d / max);
    }
    let (ramp0, ramp1) = (h + 3, h + 3 + 8 * scale);
    for y in ramp0..ramp1 {
        for x in 0..w {
            c.px[y * w + x] = viridis(x as f64 / (w.max(2) - 1) as f64);
        }
    }
    let text_y = ramp1 + 2;
    c.text("0", 1, text_y, scale);
    let top = label(max);
    let text_w = (top.chars().count() * 4) * scale;
    c.text(&top, w.saturating_sub(text_w), text_y, scale);
    let img = LinearImage {
        width: w,
        height: h + bar,
        rgb: c.px.iter().map(|p| p.map(|v| prism::colour::srgb::decode(v as f64 / 255.0) as f32)).collect(),
        alpha: None,
        xyz: None,
        metadata: vec![
            ("prism:error_metric".into(), "deltaE00".into()),
            ("prism:error_scale_max".into(), max.to_string()),
        ],
    };
    output::write(&img, path, &WriteOptions::default())?;
    Ok(())
}
