//! `prism convert IN OUT [--exposure EV | --auto-exposure] [--png16] [--half]`: EXR ↔ PNG (and
//! EXR → EXR, PNG → PNG). A PNG input is sRGB-decoded to linear; an EXR input in other primaries
//! is converted to linear sRGB by its `chromaticities`. The exposure scales the linear values
//! by 2^EV whatever the output (this is an explicit conversion, unlike `render`, whose EXR
//! keeps the rendered values); a PNG output is then clipped to [0, 1] and sRGB-encoded. Text
//! metadata of an EXR input is carried over, with `prism:converted_from` and
//! `prism:exposure_ev` added.

use std::path::PathBuf;

use clap::Args;

use prism::error::{Error, InputError};
use prism::output::{self, Format, WriteOptions, read::read_linear};

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Input image (.exr or .png).
    pub input: PathBuf,
    /// Output image (.exr or .png; the extension names the format).
    pub output: PathBuf,
    /// Scale the linear values by 2^EV (default 0).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "auto_exposure")]
    pub exposure: Option<f64>,
    /// Pick the exposure that maps the 99th percentile of the lit pixels' luminance to 1.
    #[arg(long)]
    pub auto_exposure: bool,
    /// PNG output: 16 bits per channel.
    #[arg(long)]
    pub png16: bool,
    /// EXR output: half floats (values clamp at 65504).
    #[arg(long)]
    pub half: bool,
}

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}

pub fn run(a: ConvertArgs) -> Result<(), Error> {
    let format = Format::from_path(&a.output).map_err(|e| Error::Input(e.in_file("OUT")))?;
    if let Some(ev) = a.exposure.filter(|ev| !ev.is_finite() || ev.abs() > 64.0) {
        return Err(bad("--exposure", format!("exposure {ev} EV must be finite and within ±64")));
    }
    if a.png16 && format != Format::Png {
        return Err(bad("--png16", "--png16 applies to .png outputs".into()));
    }
    if a.half && format != Format::Exr {
        return Err(bad("--half", "--half applies to .exr outputs".into()));
    }
    let mut img = read_linear(&a.input)?;
    let ev = match a.exposure {
        Some(ev) => ev,
        None if a.auto_exposure => output::exposure::auto_exposure_ev(&img),
        None => 0.0,
    };
    if a.auto_exposure {
        eprintln!("note: auto exposure {ev:+.2} EV");
    }
    img.metadata.retain(|(k, _)| k != "prism:exposure_ev" && k != "prism:converted_from");
    img.metadata.push(("prism:converted_from".into(), a.input.display().to_string()));
    img.metadata.push(("prism:exposure_ev".into(), ev.to_string()));
    let mut opts = WriteOptions { half: a.half, exposure_ev: 0.0, png16: a.png16 };
    match format {
        Format::Png => opts.exposure_ev = ev,
        Format::Exr => {
            let s = 2f64.powf(ev);
            for p in &mut img.rgb {
                *p = p.map(|v| (v as f64 * s) as f32);
            }
        }
    }
    let rep = output::write(&img, &a.output, &opts)?;
    if rep.clamped_to_half > 0 {
        eprintln!(
            "warning: {} values exceeded the half-float range and were clamped to ±65504",
            rep.clamped_to_half
        );
    }
    Ok(())
}
