//! `prism xyz FILE [--emissive | --reflectance] [--illuminant ID|FILE] [--observer ID] [--json]`
//!
//! Colorimetry of every spectrum column in a CSV (`wavelength_nm,<name>,...`) or Mitsuba `.spd`
//! file, as colour-science's `sd_to_XYZ(method="Integration")` with the full 360–830 nm 1 nm CMF
//! table passed as `cmfs`: the input is resampled linearly to 1 nm (end values held outside its
//! range, like colour's constant extrapolation), emissive `k = 100/Σȳ`, reflectance
//! `k = 100/Σ(ȳ S)`. sRGB comes from XYZ/100 through the IEC matrix (no clipping), CIELAB is
//! against the D65 xy white (0.3127, 0.3290).

use std::path::{Path, PathBuf};

use clap::Args;
use glam::DVec3;
use serde_json::json;

use prism::colour::{self, Observer, srgb};
use prism::error::{Error, InputError, Location};
use prism::spectrum::table::{Table, parse_csv, parse_spd};
use prism::spectrum::{OutOfRange, Spectrum, Tabulated, data};

#[derive(Args, Debug)]
pub struct XyzArgs {
    /// CSV file (first column `wavelength_nm`, one column per spectrum) or Mitsuba `.spd` file.
    pub file: PathBuf,
    /// Treat spectra as emission (k = 100/Σȳ; equal energy → Y = 100). The default.
    #[arg(long, conflicts_with = "reflectance")]
    pub emissive: bool,
    /// Treat spectra as reflectances under --illuminant (perfect white → Y = 100).
    #[arg(long)]
    pub reflectance: bool,
    /// Illuminant for --reflectance: D65, D50, A, E, FL2, FL11 or a CSV/.spd file.
    #[arg(long, default_value = "D65")]
    pub illuminant: String,
    /// Observer: cie1931-2 or cie1964-10.
    #[arg(long, default_value = "cie1931-2")]
    pub observer: String,
    /// Print a JSON array of {"name", "XYZ", "xy", "srgb_linear", "srgb", "lab"}.
    #[arg(long)]
    pub json: bool,
}

/// Read a spectrum file into named spectra (clamped outside their range).
pub fn read_spectra(path: &Path) -> Result<Vec<(String, Spectrum)>, Error> {
    let text = prism::limits::read_input(path)?;
    let name = path.display().to_string();
    let table: Table = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("spd")) {
        parse_spd(&name, &text)?
    } else {
        parse_csv(&name, &text)?
    };
    if let Some(w) =
        prism::spectrum::table::visible_coverage(&name, &table.lambda).map_err(|e| e.in_file(&name))?
    {
        eprintln!("warning: {w}");
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    let mut out = Vec::new();
    for (j, col) in table.names.iter().enumerate() {
        let t = Tabulated::new(table.lambda.clone(), table.columns[j].clone(), OutOfRange::Clamp)
            .map_err(|e| e.in_file(name.clone()))?;
        let label = if table.names.len() == 1 && col == "value" { stem.clone() } else { col.clone() };
        out.push((label, Spectrum::tabulated(t)));
    }
    Ok(out)
}

/// Resample to the 1 nm grid (linear; end values held outside the data).
fn resample_1nm(s: &Spectrum) -> Spectrum {
    let lambda: Vec<f64> = (0..prism::spectrum::N_1NM).map(|i| 360.0 + i as f64).collect();
    let v = lambda.iter().map(|&l| s.eval(l)).collect();
    Spectrum::tabulated(Tabulated::new(lambda, v, OutOfRange::Clamp).expect("1 nm grid is valid"))
}

pub fn run(a: XyzArgs) -> Result<(), Error> {
    let observer = Observer::parse(&a.observer).map_err(|e| Error::Input(e.in_file("--observer")))?;
    let spectra = read_spectra(&a.file)?;
    let illuminant = if a.reflectance {
        Some(match data::illuminant_spectrum(&a.illuminant) {
            Ok(s) => s,
            Err(e) => {
                let p = Path::new(&a.illuminant);
                if !p.exists() {
                    return Err(Error::Input(
                        InputError::new(Location::file("--illuminant"), e.message).with_hint(
                            "give an illuminant id (D65, D50, A, E, FL2, FL11) or an existing CSV/.spd file",
                        ),
                    ));
                }
                let mut s = read_spectra(p)?;
                if s.len() != 1 {
                    return Err(Error::input(
                        Location::path(p),
                        format!("an illuminant file must hold one spectrum, found {}", s.len()),
                    ));
                }
                s.remove(0).1
            }
        })
    } else {
        None
    };
    let white = colour::lab::d65_white();
    let mut rows = Vec::new();
    for (name, s) in &spectra {
        let s = resample_1nm(s);
        let xyz = match &illuminant {
            Some(ill) => colour::reflectance_xyz(observer, &s, ill),
            None => colour::emissive_xyz(observer, &s),
        };
        if !xyz.is_finite() {
            return Err(Error::input(
                Location::path(&a.file),
                format!("spectrum `{name}` gives a non-finite XYZ"),
            ));
        }
        let lin = srgb::xyz_to_linear_srgb(xyz / 100.0);
        let enc = srgb::encode_rgb(lin);
        // CIELAB is relative to a white of Y = 100; for an emissive spectrum brighter than
        // that, L* > 100 is the formula's extrapolation (colour-science computes the same), and
        // a large one usually means an un-normalised spectrum: said on stderr
        let lab = colour::xyz_to_lab(xyz / 100.0, white);
        if illuminant.is_none() && xyz.y > 100.0 * (1.0 + 1e-9) {
            eprintln!(
                "warning: {}: spectrum `{name}` has Y = {:.6} > 100, so L* = {:.3} > 100 is extrapolated past the white (emissive XYZ is absolute: equal energy of 1 gives Y = 100; scale the spectrum for Y ≤ 100)",
                a.file.display(),
                xyz.y,
                lab.l
            );
        }
        rows.push((name.clone(), xyz, colour::xyz_to_xy(xyz), lin, enc, lab));
    }
    if a.json {
        let arr: Vec<_> = rows.iter().map(|(n, xyz, xy, lin, enc, lab)| json!({
            "name": n, "XYZ": v3(*xyz), "xy": xy, "srgb_linear": v3(*lin), "srgb": v3(*enc), "lab": lab.to_array(),
        })).collect();
        super::out(&format!("{}\n", serde_json::to_string_pretty(&arr).expect("json")));
    } else {
        let mut s = format!(
            "{:<16} {:>10} {:>10} {:>10}  {:>8} {:>8}  {:>8} {:>8} {:>8}  {:>7} {:>7} {:>7}\n",
            "name", "X", "Y", "Z", "x", "y", "R", "G", "B", "L*", "a*", "b*"
        );
        for (n, xyz, xy, _lin, enc, lab) in &rows {
            s += &format!(
                "{:<16} {:>10.5} {:>10.5} {:>10.5}  {:>8.5} {:>8.5}  {:>8.5} {:>8.5} {:>8.5}  {:>7.3} {:>7.3} {:>7.3}\n",
                n, xyz.x, xyz.y, xyz.z, xy[0], xy[1], enc.x, enc.y, enc.z, lab.l, lab.a, lab.b
            );
        }
        super::out(&s);
    }
    Ok(())
}

fn v3(v: DVec3) -> [f64; 3] {
    v.to_array()
}
