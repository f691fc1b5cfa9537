//! Reading texture images: PNG, JPEG, TGA and Radiance HDR through `image`, OpenEXR through
//! `exr`, into linear RGB f32. 8- and 16-bit images are sRGB-encoded unless read `raw`
//! (IEC 61966-2-1 decoding, `colour::srgb`); HDR and EXR hold linear values already.

use std::path::Path;

use crate::error::InputError;

/// A decoded image: rows from the top, linear RGB per pixel (grey images repeat their channel).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Whether the file had one colour channel (grey), so a scalar reads that channel.
    pub grey: bool,
    /// `rgb[y * width + x]`, row 0 at the top.
    pub rgb: Vec<[f32; 3]>,
}

/// The largest side of a texture prism reads (a 16384² RGB texture holds 3 GiB of spectra).
pub const MAX_SIDE: usize = 16384;

/// Read `path`, decoding sRGB unless `raw` (or the format is linear). Errors name the file.
pub fn load(path: &Path, raw: bool) -> Result<LinearImage, InputError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    let name = path.display().to_string();
    if !path.exists() {
        return Err(InputError::msg(format!("texture file `{name}` not found")));
    }
    let img = match ext.as_str() {
        "exr" => load_exr(path)?,
        "png" | "jpg" | "jpeg" | "tga" | "hdr" => load_image(path, raw || ext == "hdr")?,
        _ => {
            return Err(InputError::msg(format!("cannot read texture `{name}`: unknown image format"))
                .with_hint("prism reads .png, .jpg, .tga, .hdr and .exr textures"));
        }
    };
    if img.width == 0 || img.height == 0 || img.width > MAX_SIDE || img.height > MAX_SIDE {
        return Err(InputError::msg(format!(
            "texture `{name}` is {}×{} pixels; prism reads 1 to {MAX_SIDE} pixels a side",
            img.width, img.height
        )));
    }
    if let Some((i, c)) =
        img.rgb.iter().enumerate().find(|(_, c)| c.iter().any(|v| !v.is_finite() || *v < 0.0))
    {
        return Err(InputError::msg(format!(
            "texture `{name}`: pixel ({}, {}) is {c:?}, not finite and ≥ 0",
            i % img.width,
            i / img.width
        )));
    }
    Ok(img)
}

fn load_image(path: &Path, linear: bool) -> Result<LinearImage, InputError> {
    let name = path.display();
    let dynimg = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| InputError::msg(format!("cannot read texture `{name}`: {e}")))?
        .decode()
        .map_err(|e| InputError::msg(format!("cannot decode texture `{name}`: {e}")))?;
    let grey = !dynimg.color().has_color();
    let (width, height) = (dynimg.width() as usize, dynimg.height() as usize);
    let float = matches!(dynimg.color(), image::ColorType::Rgb32F | image::ColorType::Rgba32F);
    let rgb32 = dynimg.into_rgb32f();
    let decode =
        |v: f32| -> f32 { if linear || float { v } else { crate::colour::srgb::decode(v as f64) as f32 } };
    let rgb = rgb32.pixels().map(|p| [decode(p.0[0]), decode(p.0[1]), decode(p.0[2])]).collect();
    Ok(LinearImage { width, height, grey, rgb })
}

/// A layer of an OpenEXR file read with every channel as flat samples.
pub type ExrLayer = exr::prelude::Layer<exr::prelude::AnyChannels<exr::prelude::FlatSamples>>;

/// The samples of `layer`'s channel `name` as f32 (`None`: no such channel).
pub fn exr_channel_f32(layer: &ExrLayer, name: &str) -> Option<Vec<f32>> {
    layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .map(|c| c.sample_data.values_as_f32().collect())
}

fn load_exr(path: &Path) -> Result<LinearImage, InputError> {
    use exr::prelude::*;
    let name = path.display();
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b];
        },
    )
    .map_err(|e| InputError::msg(format!("cannot read EXR texture `{name}`: {e}")))?;
    let size = image.layer_data.size;
    let (_, rgb) = image.layer_data.channel_data.pixels;
    Ok(LinearImage { width: size.width(), height: size.height(), grey: false, rgb })
}
