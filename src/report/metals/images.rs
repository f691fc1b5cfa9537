//! The report's raster files: cell EXRs (linear sRGB × the report's exposure) and PNGs,
//! enlarged highlight close-ups, false-colour ΔE00 maps, and the SVG scale bar of the maps.

use std::fmt::Write;
use std::path::Path;

use crate::error::Error;
use crate::output::{self, LinearImage, WriteOptions, atomic_write};
use crate::report::svg::{esc, fmt_num, nice_ticks};

/// A square linear-sRGB image of side `size`.
pub fn linear(size: u32, rgb: Vec<[f32; 3]>, metadata: Vec<(String, String)>) -> LinearImage {
    LinearImage { width: size as usize, height: size as usize, rgb, alpha: None, xyz: None, metadata }
}

/// Write `img` as `path` (.exr or .png by extension; PNGs clip to [0, 1], no further exposure).
pub fn write(img: &LinearImage, path: &Path) -> Result<(), Error> {
    output::write(img, path, &WriteOptions::default()).map(|_| ())
}

/// The brightest pixel (largest Y) of an image of side `size`: (x, y).
pub fn brightest(rgb: &[[f32; 3]], size: u32) -> (u32, u32) {
    let y = |p: &[f32; 3]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let i = rgb.iter().enumerate().fold(0, |best, (i, p)| if y(p) > y(&rgb[best]) { i } else { best });
    (i as u32 % size, i as u32 / size)
}

/// The square of side `crop` centred (as far as the image allows) on `centre`, enlarged
/// `factor` times by pixel replication.
pub fn close_up(rgb: &[[f32; 3]], size: u32, centre: (u32, u32), crop: u32, factor: u32) -> LinearImage {
    let crop = crop.clamp(1, size);
    let start = |c: u32| c.saturating_sub(crop / 2).min(size - crop);
    let (x0, y0) = (start(centre.0), start(centre.1));
    let side = crop * factor;
    let mut out = Vec::with_capacity((side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            out.push(rgb[((y0 + y / factor) * size + x0 + x / factor) as usize]);
        }
    }
    linear(side, out, vec![])
}

/// Write 8-bit sRGB pixels (already encoded) as a PNG.
pub fn write_srgb8(pixels: &[[u8; 3]], width: u32, height: u32, path: &Path) -> Result<(), Error> {
    let data: Vec<u8> = pixels.iter().flatten().copied().collect();
    atomic_write(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            &data,
            width,
            height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| Error::write(path, std::io::Error::other(e.to_string())))
    })
}

/// The false-colour scale 0…`top` ΔE00 as an SVG bar with ticks (`stops` as in
/// [`super::errors::STOPS`]), and a grey swatch for unlit pixels.
pub fn scale_bar_svg(top: f64, stops: &[[u8; 3]]) -> String {
    let (w, h, x0, x1) = (560.0, 70.0, 20.0, 440.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n<defs><linearGradient id=\"g\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">\n"
    );
    for (i, c) in stops.iter().enumerate() {
        let off = i as f64 / (stops.len() - 1) as f64;
        let _ = writeln!(s, "<stop offset=\"{off}\" stop-color=\"rgb({},{},{})\"/>", c[0], c[1], c[2]);
    }
    let _ = writeln!(s, "</linearGradient></defs>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<rect x=\"{x0}\" y=\"10\" width=\"{}\" height=\"20\" fill=\"url(#g)\" stroke=\"black\"/>",
        x1 - x0
    );
    for t in nice_ticks(0.0, top, 5) {
        let x = x0 + (x1 - x0) * t / top;
        let _ = writeln!(s, "<line x1=\"{x:.1}\" y1=\"30\" x2=\"{x:.1}\" y2=\"36\" stroke=\"black\"/>");
        let _ = writeln!(
            s,
            "<text x=\"{x:.1}\" y=\"50\" font-size=\"12\" text-anchor=\"middle\">{}</text>",
            fmt_num(t)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{x1}\" y=\"66\" font-size=\"12\" text-anchor=\"end\">{}</text>",
        esc(&format!("ΔE00 (≥ {} shown as the top colour)", fmt_num(top)))
    );
    let _ = writeln!(
        s,
        "<rect x=\"460\" y=\"10\" width=\"20\" height=\"20\" fill=\"rgb(128,128,128)\" stroke=\"black\"/>"
    );
    let _ = writeln!(s, "<text x=\"486\" y=\"25\" font-size=\"12\">not lit</text>\n</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_up_stays_inside_and_replicates() {
        let size = 8;
        let rgb: Vec<[f32; 3]> = (0..64).map(|i| [i as f32, 0.0, 0.0]).collect();
        assert_eq!(brightest(&rgb, size), (7, 7));
        let c = close_up(&rgb, size, (7, 7), 4, 2);
        assert_eq!((c.width, c.height), (8, 8));
        // the crop is [4, 8)², so its first pixel is (4, 4) = 36, repeated twice
        assert_eq!(c.rgb[0][0], 36.0);
        assert_eq!(c.rgb[1][0], 36.0);
        assert_eq!(c.rgb[2][0], 37.0);
        assert_eq!(c.rgb[63][0], 63.0);
    }
}
