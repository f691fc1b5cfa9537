//! PNG writer (conventions §4): linear sRGB × 2^EV → clip to [0, 1] → sRGB encode → 8 or 16
//! bits; the sRGB chunk is written and metadata goes into tEXt chunks.

use std::io::BufWriter;
use std::path::Path;

use super::{LinearImage, WriteOptions, WriteReport};
use crate::colour::srgb::encode;
use crate::error::Error;

/// Encode one linear value to [0, 1] display value after exposure and clipping.
#[inline]
pub fn display_value(linear: f32, exposure_scale: f64) -> f64 {
    let v = linear as f64 * exposure_scale;
    if !v.is_finite() || v <= 0.0 { 0.0 } else { encode(v.min(1.0)) }
}

/// The sRGB primaries and D65 white as the PNG `cHRM` chunk stores them (× 100000).
fn srgb_chromaticities() -> png::SourceChromaticities {
    let p = |x: u32, y: u32| (png::ScaledFloat::from_scaled(x), png::ScaledFloat::from_scaled(y));
    png::SourceChromaticities {
        white: p(31270, 32900),
        red: p(64000, 33000),
        green: p(30000, 60000),
        blue: p(15000, 6000),
    }
}

/// Write `img` as PNG to `path` (already a temporary name).
pub fn write(img: &LinearImage, path: &Path, opts: &WriteOptions) -> Result<WriteReport, Error> {
    let mut report = WriteReport::default();
    let scale = 2f64.powf(opts.exposure_ev);
    let file = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), img.width as u32, img.height as u32);
    let has_alpha = img.alpha.is_some();
    enc.set_color(if has_alpha { png::ColorType::Rgba } else { png::ColorType::Rgb });
    enc.set_depth(if opts.png16 { png::BitDepth::Sixteen } else { png::BitDepth::Eight });
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    // gAMA and cHRM beside sRGB, with the values the PNG specification (W3C PNG 2003, §11.3.3.5)
    // gives for sRGB images, for readers that ignore the sRGB chunk.
    enc.set_source_gamma(png::ScaledFloat::from_scaled(45455));
    enc.set_source_chromaticities(srgb_chromaticities());
    enc.set_compression(png::Compression::Fast);
    for (k, v) in &img.metadata {
        enc.add_text_chunk(super::ascii(k), super::ascii(v)).map_err(|e| Error::Internal(e.to_string()))?;
    }
    let channels = if has_alpha { 4 } else { 3 };
    let mut data = Vec::with_capacity(img.rgb.len() * channels * if opts.png16 { 2 } else { 1 });
    for (i, p) in img.rgb.iter().enumerate() {
        let mut px = [0.0f64; 4];
        for c in 0..3 {
            if !p[c].is_finite() {
                report.non_finite_replaced += 1;
            }
            px[c] = display_value(p[c], scale);
        }
        if let Some(a) = &img.alpha {
            px[3] = a[i].clamp(0.0, 1.0) as f64;
        }
        for &v in &px[..channels] {
            if opts.png16 {
                data.extend_from_slice(&((v * 65535.0).round() as u16).to_be_bytes());
            } else {
                data.push((v * 255.0).round() as u8);
            }
        }
    }
    let map = |e: png::EncodingError| Error::write(path, std::io::Error::other(e.to_string()));
    let mut w = enc.write_header().map_err(map)?;
    w.write_image_data(&data).map_err(map)?;
    w.finish().map_err(map)?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_clip_and_encode() {
        assert_eq!(display_value(0.0, 1.0), 0.0);
        assert_eq!(display_value(-1.0, 1.0), 0.0);
        assert!((display_value(1.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((display_value(5.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((display_value(0.25, 2.0) - encode(0.5)).abs() < 1e-12);
        assert_eq!(display_value(f32::NAN, 1.0), 0.0);
    }

    #[test]
    fn writes_a_valid_png_with_srgb_chunk() {
        let img = LinearImage {
            width: 2,
            height: 1,
            rgb: vec![[0.0, 0.5, 1.0], [0.2, 0.2, 0.2]],
            metadata: vec![("prism:seed".into(), "0".into())],
            ..Default::default()
        };
        let p = std::env::temp_dir().join(format!("prism-png-{}.png", std::process::id()));
        write(&img, &p, &WriteOptions::default()).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(bytes.windows(4).any(|w| w == b"sRGB"), "no sRGB chunk");
        assert!(bytes.windows(4).any(|w| w == b"gAMA"), "no gAMA chunk");
        assert!(bytes.windows(4).any(|w| w == b"cHRM"), "no cHRM chunk");
        assert!(bytes.windows(10).any(|w| w == b"prism:seed"), "no metadata");
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        r.next_frame(&mut buf).unwrap();
        assert_eq!(&buf[..3], &[0, (encode(0.5) * 255.0).round() as u8, 255]);
        std::fs::remove_file(&p).unwrap();
    }
}
