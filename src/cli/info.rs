//! `prism info IMAGE [--json]`: what an EXR or PNG holds: size, channels (with their sample
//! type), chromaticities, per-channel min / max / mean with NaN and Inf counts, the colour
//! chunks of a PNG, and text metadata (prism's `prism:*` keys among them). Statistics are of the
//! stored values (a PNG's sRGB-encoded code values scaled to [0, 1]); NaN and Inf are left out
//! of min / max / mean and counted.

use std::path::{Path, PathBuf};

use clap::Args;

use prism::error::{Error, InputError, Location};
use prism::output::chromaticities::{Chromaticities, read_exr_chromaticities};

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Image file (.exr or .png).
    pub image: PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// One channel's statistics.
#[derive(Debug, Default)]
pub struct ChannelStats {
    name: String,
    kind: String,
    min: f64,
    max: f64,
    mean: f64,
    nan: usize,
    inf: usize,
}

fn stats(name: &str, kind: &str, values: impl Iterator<Item = f64>) -> ChannelStats {
    let mut s = ChannelStats {
        name: name.into(),
        kind: kind.into(),
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        ..Default::default()
    };
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values {
        if v.is_nan() {
            s.nan += 1;
        } else if v.is_infinite() {
            s.inf += 1;
        } else {
            s.min = s.min.min(v);
            s.max = s.max.max(v);
            sum += v;
            n += 1;
        }
    }
    s.mean = if n > 0 { sum / n as f64 } else { f64::NAN };
    if n == 0 {
        (s.min, s.max) = (f64::NAN, f64::NAN);
    }
    s
}

/// What `prism info` reports.
#[derive(Debug, Default)]
struct Info {
    format: String,
    width: usize,
    height: usize,
    channels: Vec<ChannelStats>,
    chromaticities: Option<Chromaticities>,
    colour: Vec<String>,
    metadata: Vec<(String, String)>,
}

fn bad(path: &Path, msg: String) -> Error {
    Error::Input(InputError::new(Location::path(path), msg))
}

fn read_exr(path: &Path) -> Result<Info, Error> {
    use exr::prelude::{AttributeValue, FlatSamples};
    let img = exr::image::read::read_all_flat_layers_from_file(path)
        .map_err(|e| bad(path, format!("cannot read EXR: {e}")))?;
    let layer = img.layer_data.first().ok_or_else(|| bad(path, "EXR has no layer".into()))?;
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| {
            let kind = match c.sample_data {
                FlatSamples::F16(_) => "half",
                FlatSamples::F32(_) => "float",
                FlatSamples::U32(_) => "uint",
            };
            stats(&c.name.to_string(), kind, c.sample_data.values_as_f32().map(f64::from))
        })
        .collect();
    let mut metadata: Vec<(String, String)> = layer
        .attributes
        .other
        .iter()
        .chain(img.attributes.other.iter())
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect();
    metadata.sort();
    Ok(Info {
        format: "OpenEXR".into(),
        width: layer.size.0,
        height: layer.size.1,
        channels,
        chromaticities: read_exr_chromaticities(path)?,
        colour: Vec::new(),
        metadata,
    })
}

fn read_png(path: &Path) -> Result<Info, Error> {
    let file = std::fs::File::open(path).map_err(|e| Error::read(path, e))?;
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND);
    let mut r = dec.read_info().map_err(|e| bad(path, format!("cannot read PNG: {e}")))?;
    let mut buf = vec![0; r.output_buffer_size().ok_or_else(|| bad(path, "PNG too large".into()))?];
    let frame = r.next_frame(&mut buf).map_err(|e| bad(path, format!("cannot read PNG: {e}")))?;
    let names: &[&str] = match frame.color_type {
        png::ColorType::Grayscale => &["Y"],
        png::ColorType::GrayscaleAlpha => &["Y", "A"],
        png::ColorType::Rgba => &["R", "G", "B", "A"],
        _ => &["R", "G", "B"],
    };
    let sixteen = frame.bit_depth == png::BitDepth::Sixteen;
    let data = &buf[..frame.buffer_size()];
    let sample = |i: usize| -> f64 {
        if sixteen {
            u16::from_be_bytes([data[2 * i], data[2 * i + 1]]) as f64 / 65535.0
        } else {
            data[i] as f64 / 255.0
        }
    };
    let n = names.len();
    let count = (frame.width * frame.height) as usize;
    let kind = if sixteen { "16-bit" } else { "8-bit" };
    let channels = names
        .iter()
        .enumerate()
        .map(|(c, name)| stats(name, kind, (0..count).map(|p| sample(p * n + c))))
        .collect();
    let info = r.info();
    let mut colour = Vec::new();
    if let Some(i) = info.srgb {
        colour.push(format!("sRGB ({i:?})"));
    }
    if let Some(g) = info.gama_chunk {
        colour.push(format!("gAMA {:.5}", g.into_value()));
    }
    let chromaticities = info.chrm_chunk.map(|c| {
        let xy = |p: (png::ScaledFloat, png::ScaledFloat)| [p.0.into_value() as f64, p.1.into_value() as f64];
        Chromaticities { red: xy(c.red), green: xy(c.green), blue: xy(c.blue), white: xy(c.white) }
    });
    if chromaticities.is_some() {
        colour.push("cHRM".into());
    }
    if info.icc_profile.is_some() {
        colour.push("iCCP".into());
    }
    let mut metadata: Vec<(String, String)> = info
        .uncompressed_latin1_text
        .iter()
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .chain(info.utf8_text.iter().map(|t| (t.keyword.clone(), t.get_text().unwrap_or_default())))
        .collect();
    metadata.sort();
    Ok(Info {
        format: format!("PNG {kind}"),
        width: frame.width as usize,
        height: frame.height as usize,
        channels,
        chromaticities,
        colour,
        metadata,
    })
}

fn xy(p: [f64; 2]) -> String {
    format!("({:.4}, {:.4})", p[0], p[1])
}

fn to_text(path: &Path, i: &Info) -> String {
    let mut s = format!("{}: {} {}×{}\n", path.display(), i.format, i.width, i.height);
    if let Some(c) = &i.chromaticities {
        let tag = if c.is_srgb() { " (sRGB)" } else { "" };
        s += &format!(
            "chromaticities: red {} green {} blue {} white {}{tag}\n",
            xy(c.red),
            xy(c.green),
            xy(c.blue),
            xy(c.white)
        );
    }
    if !i.colour.is_empty() {
        s += &format!("colour chunks: {}\n", i.colour.join(", "));
    }
    s += &format!(
        "{:<10} {:>7} {:>13} {:>13} {:>13} {:>6} {:>6}\n",
        "channel", "type", "min", "max", "mean", "NaN", "Inf"
    );
    for c in &i.channels {
        s += &format!(
            "{:<10} {:>7} {:>13.6e} {:>13.6e} {:>13.6e} {:>6} {:>6}\n",
            c.name, c.kind, c.min, c.max, c.mean, c.nan, c.inf
        );
    }
    for (k, v) in &i.metadata {
        s += &format!("{k}: {v}\n");
    }
    s
}

fn to_json(path: &Path, i: &Info) -> serde_json::Value {
    let num = |v: f64| if v.is_finite() { serde_json::json!(v) } else { serde_json::Value::Null };
    serde_json::json!({
        "file": path.display().to_string(),
        "format": i.format, "width": i.width, "height": i.height,
        "chromaticities": i.chromaticities.map(|c| serde_json::json!({
            "red": c.red, "green": c.green, "blue": c.blue, "white": c.white, "srgb": c.is_srgb()})),
        "colour_chunks": i.colour,
        "channels": i.channels.iter().map(|c| serde_json::json!({
            "name": c.name, "type": c.kind, "min": num(c.min), "max": num(c.max), "mean": num(c.mean),
            "nan": c.nan, "inf": c.inf})).collect::<Vec<_>>(),
        "metadata": i.metadata.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
            .collect::<serde_json::Map<_, _>>(),
    })
}

pub fn run(a: InfoArgs) -> Result<(), Error> {
    if !a.image.exists() {
        return Err(bad(&a.image, "no such file".into()));
    }
    let info = match prism::output::Format::from_path(&a.image)? {
        prism::output::Format::Exr => read_exr(&a.image)?,
        prism::output::Format::Png => read_png(&a.image)?,
    };
    if a.json {
        super::out(&format!("{}\n", serde_json::to_string_pretty(&to_json(&a.image, &info)).expect("json")));
    } else {
        super::out(&to_text(&a.image, &info));
    }
    Ok(())
}
