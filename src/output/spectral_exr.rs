//! The spectral EXR (`--spectral-exr FILE --bins N`), in the layout of Fichet, Pacanowski and
//! Wilkie 2021, "An OpenEXR Layout for Spectral Images" (JCGT 10(3)), as its reference code
//! (afichet/spectral-exr, `EXRSpectralImage`) and colour-science's
//! `colour.io.read_spectral_image_Fichet2021` read it:
//!
//! * one f32 channel per bin named `S0.<λ>nm`: Stokes component 0 (unpolarised emissive
//!   radiance), λ the bin centre in nm with ',' as the decimal separator (a '.' is OpenEXR's
//!   layer separator), matched by the layout's pattern
//!   `^S[0-3]\.(\d*,?\d*([Ee][+-]?\d+)?)(Y|Z|E|P|T|G|M|k|h|da|d|c|m|u|n|p)?(m|Hz)$`;
//! * the string attribute `spectralLayoutVersion = "1.0"`;
//! * the string attribute `emissiveUnits = "W.m^-2.sr^-1"`: the layout names the radiometric
//!   quantity, and its values are densities per unit of the channel's wavelength (nm), as its
//!   reference reader integrates them (linear interpolation against 1 nm CMFs); so a channel
//!   holds the bin's mean spectral radiance in W m⁻² sr⁻¹ nm⁻¹ (conventions §1), not the
//!   bin's integral;
//! * `R`, `G`, `B` preview channels: the linear sRGB of the normal EXR, bit for bit, with its
//!   `chromaticities`; and prism's metadata plus `prism:bins`, `prism:bin_range_nm`,
//!   `prism:bin_value`.
//!
//! Written to a temporary file and renamed (`output::atomic_write`); no Inf or NaN is written
//! (the render refuses values outside the f32 range).

use std::path::Path;

use exr::prelude::{AnyChannel, AttributeValue, FlatSamples, LayerAttributes, SmallVec, Text};

use super::exr_out::{read_first_layer, text_attributes};
use super::{LinearImage, ascii};
use crate::error::{Error, InputError};
use crate::render::spectral_film::SpectralFilm;
use crate::texture::image_file::exr_channel_f32;

/// The value of `emissiveUnits`.
pub const EMISSIVE_UNITS: &str = "W.m^-2.sr^-1";
/// The value of `spectralLayoutVersion`.
pub const LAYOUT_VERSION: &str = "1.0";

fn f32_channel(name: &str, values: Vec<f32>) -> AnyChannel<FlatSamples> {
    let mut ch = AnyChannel::new(name, FlatSamples::F32(values));
    ch.quantize_linearly = false;
    ch
}

/// Write `film`'s bins and `preview`'s R, G, B and metadata to `path`, atomically.
pub fn write(preview: &LinearImage, film: &SpectralFilm, path: &Path) -> Result<(), Error> {
    if preview.width != film.width || preview.height != film.height {
        return Err(Error::Internal("spectral film and preview differ in size".into()));
    }
    let n = film.grid.n;
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    for (c, name) in ["R", "G", "B"].iter().enumerate() {
        list.push(f32_channel(name, preview.rgb.iter().map(|p| p[c]).collect()));
    }
    for b in 0..n {
        let plane: Vec<f32> = film.values.iter().skip(b).step_by(n).map(|&v| v as f32).collect();
        list.push(f32_channel(&film.grid.channel_name(b), plane));
    }
    let mut attrs = LayerAttributes::default();
    let mut text = |k: &str, v: &str| {
        attrs.other.insert(Text::from(k), AttributeValue::Text(Text::from(ascii(v).as_str())));
    };
    text("spectralLayoutVersion", LAYOUT_VERSION);
    text("emissiveUnits", EMISSIVE_UNITS);
    text("prism:bins", &n.to_string());
    text("prism:bin_range_nm", &format!("{}:{}", film.grid.lo, film.grid.hi));
    text(
        "prism:bin_value",
        "mean spectral radiance over the bin (1 nm nodes in deterministic modes), W.m^-2.sr^-1.nm^-1; channel name = bin centre",
    );
    for (k, v) in &preview.metadata {
        text(&ascii(k), v);
    }
    let size = (film.width, film.height);
    super::atomic_write(path, |tmp| super::exr_out::write_srgb_layer(tmp, path, size, attrs, list))
}

/// A spectral EXR read back: the `S0.*nm` channels by wavelength, the preview and attributes.
#[derive(Clone, Debug, Default)]
pub struct SpectralExr {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Channel names of the bins, ascending wavelength.
    pub names: Vec<String>,
    /// Their wavelengths (nm), parsed from the names.
    pub wavelengths: Vec<f64>,
    /// Per bin, the row-major plane.
    pub planes: Vec<Vec<f32>>,
    /// The R, G, B preview.
    pub rgb: Vec<[f32; 3]>,
    /// Text attributes.
    pub text: Vec<(String, String)>,
}

/// The wavelength in nm of an emissive channel name `S0.<number>nm` (',' decimal separator).
pub fn channel_wavelength(name: &str) -> Option<f64> {
    name.strip_prefix("S0.")?.strip_suffix("nm")?.replace(',', ".").parse().ok()
}

/// Read a spectral EXR (tests, tools).
pub fn read(path: &Path) -> Result<SpectralExr, Error> {
    let layer = read_first_layer(path)?;
    let (w, h) = (layer.size.0, layer.size.1);
    let mut bins: Vec<(f64, String, Vec<f32>)> = Vec::new();
    let get = |name: &str| exr_channel_f32(&layer, name);
    let (Some(r), Some(g), Some(b)) = (get("R"), get("G"), get("B")) else {
        return Err(Error::Input(InputError::msg(format!("{}: no R, G, B preview", path.display()))));
    };
    for c in &layer.channel_data.list {
        let name = c.name.to_string();
        if let Some(l) = channel_wavelength(&name) {
            bins.push((l, name, c.sample_data.values_as_f32().collect()));
        }
    }
    bins.sort_by(|a, b| a.0.total_cmp(&b.0));
    let text = text_attributes(&layer);
    Ok(SpectralExr {
        width: w,
        height: h,
        names: bins.iter().map(|b| b.1.clone()).collect(),
        wavelengths: bins.iter().map(|b| b.0).collect(),
        planes: bins.into_iter().map(|b| b.2).collect(),
        rgb: (0..w * h).map(|i| [r[i], g[i], b[i]]).collect(),
        text,
    })
}
