//! `prism metals [--json]`: the bundled metal ids `--metal` accepts (and scenes' metal
//! parameters), each with its dataset, the Mitsuba 3 name it reproduces, its tabulated
//! wavelength range and the source and licence from the table's provenance header
//! (`spectra/metals/*.csv`).

use clap::Args;
use serde_json::json;

use prism::error::Error;
use prism::spectrum::metals::{METALS, MetalData};

#[derive(Args, Debug)]
pub struct MetalsArgs {
    /// Print a JSON array of {"id", "reference", "doi", "source", "licence", "mitsuba", "file",
    /// "wavelength_nm": [min, max], "points"}.
    #[arg(long)]
    pub json: bool,
}

/// A provenance header field (`# Key: value`), if present.
fn header<'a>(m: &'a MetalData, key: &str) -> Option<&'a str> {
    m.text.lines().take_while(|l| l.starts_with('#')).find_map(|l| {
        let rest = l.trim_start_matches('#').trim_start();
        rest.strip_prefix(key).and_then(|r| r.strip_prefix(':')).map(str::trim)
    })
}

/// The tabulated wavelength range (nm) and number of rows.
fn range(m: &MetalData) -> (f64, f64, usize) {
    let nm: Vec<f64> = m
        .text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split(',').next()?.trim().parse::<f64>().ok())
        .collect();
    let min = nm.iter().copied().fold(f64::INFINITY, f64::min);
    let max = nm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (min, max, nm.len())
}

/// The licence line of the provenance header (the table shows its first clause).
fn licence(m: &MetalData) -> String {
    header(m, "License").or_else(|| header(m, "Licence")).unwrap_or("not stated").to_string()
}

pub fn run(a: MetalsArgs) -> Result<(), Error> {
    if a.json {
        let v: Vec<_> = METALS
            .iter()
            .map(|m| {
                let (lo, hi, n) = range(m);
                json!({
                    "id": m.id, "reference": m.reference, "doi": header(m, "DOI"),
                    "source": header(m, "Read from"), "licence": licence(m), "mitsuba": m.mitsuba,
                    "file": format!("spectra/{}", m.path), "wavelength_nm": [lo, hi], "points": n,
                })
            })
            .collect();
        super::out(&format!("{}\n", serde_json::to_string_pretty(&v).expect("json")));
        return Ok(());
    }
    let mut s = format!(
        "{:<11} {:>17} {:>6}  {:<10} {:<38} reference\n",
        "id", "wavelength nm", "points", "Mitsuba", "licence"
    );
    for m in METALS {
        let (lo, hi, n) = range(m);
        let lic = licence(m);
        let short = lic.split([';', '(']).next().unwrap_or(&lic).trim();
        s += &format!(
            "{:<11} {:>8.2}–{:<8.2} {:>6}  {:<10} {:<38} {}\n",
            m.id,
            lo,
            hi,
            n,
            m.mitsuba.unwrap_or("-"),
            short,
            m.reference
        );
    }
    s += "`--metal` (brdf eval, fresnel) and scene metal parameters take these ids, or a CSV `wavelength_nm,n,k` or a Mitsuba .spd pair.\n";
    s += "Full provenance (source repository and commit, DOI, licence): `prism metals --json` or the header of each file in spectra/metals/.\n";
    super::out(&s);
    Ok(())
}
