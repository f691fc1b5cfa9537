//! OpenEXR writer: linear sRGB R, G, B (+ A coverage) as f32 or half, the `chromaticities`
//! attribute (sRGB primaries, D65 white), an optional `XYZ.X/Y/Z` layer, text metadata.
//! Non-finite values are never written; `--half` clamps at ±65504 and reports how many.

use std::path::Path;

use exr::image::read::read_all_flat_layers_from_file;
use exr::meta::attribute::Chromaticities;
use exr::prelude::{
    AnyChannel, AnyChannels, AttributeValue, Blocks, Compression, Encoding, FlatSamples, Image, Layer,
    LayerAttributes, LineOrder, SmallVec, Text, Vec2, WritableImage, f16,
};

use super::{LinearImage, WriteOptions, WriteReport, ascii};
use crate::error::Error;
use crate::texture::image_file::{ExrLayer, exr_channel_f32};

const HALF_MAX: f32 = 65504.0;

fn channel(name: &str, values: Vec<f32>, half: bool, report: &mut WriteReport) -> AnyChannel<FlatSamples> {
    let clean: Vec<f32> = values
        .into_iter()
        .map(|v| {
            if !v.is_finite() {
                report.non_finite_replaced += 1;
                0.0
            } else {
                v
            }
        })
        .collect();
    let samples = if half {
        FlatSamples::F16(
            clean
                .into_iter()
                .map(|v| {
                    if v.abs() > HALF_MAX {
                        report.clamped_to_half += 1;
                    }
                    f16::from_f32(v.clamp(-HALF_MAX, HALF_MAX))
                })
                .collect(),
        )
    } else {
        FlatSamples::F32(clean)
    };
    let mut ch = AnyChannel::new(name, samples);
    // pLinear marks perceptually linear channels (chroma); radiometric values are not.
    ch.quantize_linearly = false;
    ch
}

/// Write `img` to `path` (already a temporary name).
pub fn write(img: &LinearImage, path: &Path, opts: &WriteOptions) -> Result<WriteReport, Error> {
    let mut report = WriteReport::default();
    let plane = |c: usize, src: &[[f32; 3]]| src.iter().map(|p| p[c]).collect::<Vec<f32>>();
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    for (c, name) in ["R", "G", "B"].iter().enumerate() {
        list.push(channel(name, plane(c, &img.rgb), opts.half, &mut report));
    }
    if let Some(a) = &img.alpha {
        list.push(channel("A", a.clone(), opts.half, &mut report));
    }
    if let Some(xyz) = &img.xyz {
        for (c, name) in ["XYZ.X", "XYZ.Y", "XYZ.Z"].iter().enumerate() {
            list.push(channel(name, plane(c, xyz), opts.half, &mut report));
        }
    }
    let mut attrs = LayerAttributes::default();
    for (k, v) in &img.metadata {
        attrs
            .other
            .insert(Text::from(ascii(k).as_str()), AttributeValue::Text(Text::from(ascii(v).as_str())));
    }
    write_srgb_layer(path, path, (img.width, img.height), attrs, list)?;
    Ok(report)
}

/// Writes one ZIP-compressed (16 scanlines per zlib block within each tile: lossless, and on
/// prism's images 2–4× faster to write than PIZ at an equal or smaller size, see
/// docs/output.md), 64²-tiled layer of `channels` to `file`, tagged with the sRGB
/// primaries and D65 white (`chromaticities`), its header attributes sorted by name
/// ([`super::exr_header`]); errors name `shown` (the user's path when `file` is its
/// temporary twin).
pub(super) fn write_srgb_layer(
    file: &Path,
    shown: &Path,
    size: (usize, usize),
    attrs: LayerAttributes,
    channels: SmallVec<[AnyChannel<FlatSamples>; 4]>,
) -> Result<(), Error> {
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::Tiles(Vec2(64, 64)),
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new(size, attrs, encoding, AnyChannels::sort(channels));
    let mut image = Image::from_layer(layer);
    image.attributes.chromaticities = Some(Chromaticities {
        red: Vec2(0.64, 0.33),
        green: Vec2(0.30, 0.60),
        blue: Vec2(0.15, 0.06),
        white: Vec2(0.3127, 0.3290),
    });
    image.write().to_file(file).map_err(|e| Error::write(shown, std::io::Error::other(e.to_string())))?;
    // the same bits for the same image: `exr` orders custom attributes by a random hash
    super::exr_header::sort_attributes_in_file(file).map_err(|e| Error::write(shown, e))
}

/// Read back the R, G, B (and A, XYZ) channels and the text attributes of an EXR written by
/// [`write()`] (used by tests and `prism diff`).
pub fn read(path: &Path) -> Result<LinearImage, Error> {
    let layer = read_first_layer(path)?;
    let (w, h) = (layer.size.0, layer.size.1);
    let get = |name: &str| exr_channel_f32(&layer, name);
    let (Some(r), Some(g), Some(b)) = (get("R"), get("G"), get("B")) else {
        return Err(Error::Input(crate::error::InputError::msg(format!(
            "{}: EXR has no R, G, B channels",
            path.display()
        ))));
    };
    let rgb = (0..w * h).map(|i| [r[i], g[i], b[i]]).collect();
    let xyz = match (get("XYZ.X"), get("XYZ.Y"), get("XYZ.Z")) {
        (Some(x), Some(y), Some(z)) => Some((0..w * h).map(|i| [x[i], y[i], z[i]]).collect()),
        _ => None,
    };
    let metadata = text_attributes(&layer);
    Ok(LinearImage { width: w, height: h, rgb, alpha: get("A"), xyz, metadata })
}

/// The first layer of the EXR file `path` (what prism writes: one layer).
pub(super) fn read_first_layer(path: &Path) -> Result<ExrLayer, Error> {
    let img = read_all_flat_layers_from_file(path).map_err(|e| {
        Error::Input(crate::error::InputError::msg(format!("{}: cannot read EXR: {e}", path.display())))
    })?;
    img.layer_data.into_iter().next().ok_or_else(|| Error::Internal("EXR has no layer".into()))
}

/// `layer`'s text attributes, as (name, text) pairs in the file's order.
pub(super) fn text_attributes(layer: &ExrLayer) -> Vec<(String, String)> {
    layer
        .attributes
        .other
        .iter()
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_f32_with_metadata_and_xyz() {
        let img = LinearImage {
            width: 3,
            height: 2,
            rgb: (0..6).map(|i| [i as f32, 0.5, f32::NAN]).collect(),
            alpha: Some(vec![1.0; 6]),
            xyz: Some(vec![[0.1, 0.2, 0.3]; 6]),
            metadata: vec![("prism:seed".into(), "7".into())],
        };
        let p = std::env::temp_dir().join(format!("prism-exr-{}.exr", std::process::id()));
        let rep = write(&img, &p, &WriteOptions::default()).unwrap();
        assert_eq!(rep.non_finite_replaced, 6);
        let back = read(&p).unwrap();
        assert_eq!(back.rgb[5], [5.0, 0.5, 0.0]);
        assert_eq!(back.xyz.unwrap()[0], [0.1, 0.2, 0.3]);
        assert!(back.metadata.iter().any(|(k, v)| k == "prism:seed" && v == "7"));
        std::fs::remove_file(&p).unwrap();
    }

    #[test]
    fn half_clamps_and_reports() {
        let img = LinearImage { width: 1, height: 1, rgb: vec![[1e6, 1.0, -1e6]], ..Default::default() };
        let p = std::env::temp_dir().join(format!("prism-exr-half-{}.exr", std::process::id()));
        let rep = write(&img, &p, &WriteOptions { half: true, ..Default::default() }).unwrap();
        assert_eq!(rep.clamped_to_half, 2);
        let back = read(&p).unwrap();
        assert_eq!(back.rgb[0], [65504.0, 1.0, -65504.0]);
        std::fs::remove_file(&p).unwrap();
    }
}
