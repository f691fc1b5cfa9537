//! Spectra as scenes and the CLI name them.
//!
//! * a number: a constant spectrum;
//! * an illuminant id: `D65`, `D50`, `A`, `E`, `FL2`, `FL11` (prism data: clamped outside);
//! * `blackbody:T` (T in kelvin; Planck radiance, W m⁻² sr⁻¹ nm⁻¹);
//! * inline pairs `"400:0.1, 550:0.5, 700:0.9"` (linear between points, clamped outside);
//! * a file path ending in `.csv` (one spectrum column, or `file.csv#column`) or `.spd`,
//!   relative to the scene file (clamped outside its range);
//! * in TOML also a table: `{ file = "x.csv", column = "name" }`, `{ blackbody = 5000 }`,
//!   `{ pairs = [[400, 0.1], [700, 0.9]] }`.

use std::path::{Path, PathBuf};

use crate::error::InputError;
use crate::spectrum::table::{parse_csv, parse_spd};
use crate::spectrum::{Blackbody, OutOfRange, Spectrum, Tabulated, data};

/// What a spectrum describes, which decides how an RGB triple becomes a spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A reflectance-like parameter: linear sRGB in [0, 1] → Jakob–Hanika bounded spectrum
    /// (`RgbAlbedo`); a component above 1 → the unbounded fit (`RgbUnbounded`).
    Reflectance,
    /// A light or ambient spectrum: linear sRGB → the unbounded fit × D65 (`RgbIlluminant`,
    /// pbrt-v4's RGBIlluminantSpectrum), so (1, 1, 1) is D65 with Y = 1.
    Illuminant,
}

/// An RGB triple (linear sRGB) as a spectrum for `role`.
pub fn rgb_spectrum(rgb: [f64; 3], role: Role) -> Result<Spectrum, InputError> {
    if rgb.iter().any(|c| !c.is_finite() || *c < 0.0) {
        return Err(InputError::msg(format!("rgb {rgb:?} must be finite and ≥ 0 (linear sRGB)")));
    }
    match role {
        Role::Illuminant => Spectrum::rgb_illuminant(rgb),
        Role::Reflectance if rgb.iter().all(|c| *c <= 1.0) => Spectrum::rgb_albedo(rgb),
        Role::Reflectance => Spectrum::rgb_unbounded(rgb),
    }
}

/// Where relative file names are resolved, and a record of tables read.
#[derive(Debug, Default)]
pub struct SpectrumContext {
    /// Directory that relative spectrum files are resolved from.
    pub base_dir: PathBuf,
    /// Ids / files of spectral tables parsed while loading (conventions §6 `tables_loaded`).
    pub loaded: Vec<String>,
    /// The scene's metals, parsed on first use.
    pub metals: crate::spectrum::metals::Library,
    /// Warnings for the CLI (a spectrum file that covers only part of 360–830 nm).
    pub warnings: Vec<String>,
}

impl SpectrumContext {
    /// A context resolving files from `base_dir`, nothing loaded yet.
    pub fn new(base_dir: impl Into<PathBuf>) -> Self {
        SpectrumContext {
            base_dir: base_dir.into(),
            loaded: Vec::new(),
            metals: Default::default(),
            warnings: Vec::new(),
        }
    }

    /// Every table parsed so far: spectra, then metals.
    pub fn tables_loaded(&self) -> Vec<String> {
        let mut v = self.loaded.clone();
        v.extend(self.metals.tables_loaded());
        v
    }

    fn record(&mut self, id: String) {
        if !self.loaded.contains(&id) {
            self.loaded.push(id);
        }
    }

    /// Parse a spectrum written as a string (see the module doc). Returns it and its name.
    pub fn parse_str(&mut self, s: &str) -> Result<(Spectrum, String), InputError> {
        let t = s.trim();
        if let Ok(v) = t.parse::<f64>() {
            if !v.is_finite() {
                return Err(InputError::msg(format!("spectrum value `{t}` is not finite")));
            }
            return Ok((Spectrum::Constant(v), t.to_string()));
        }
        if let Some(k) = t.strip_prefix("blackbody:") {
            let kelvin: f64 = k.trim().parse().map_err(|_| {
                InputError::msg(format!("`{t}`: the temperature is not a number"))
                    .with_hint("e.g. blackbody:3000")
            })?;
            return blackbody(kelvin).map(|b| (b, t.to_string()));
        }
        if data::ILLUMINANT_IDS.iter().any(|id| id.eq_ignore_ascii_case(t)) {
            let s = data::illuminant_spectrum(t)?;
            self.record(t.to_ascii_uppercase());
            return Ok((s, t.to_ascii_uppercase()));
        }
        if t.contains(':') && t.chars().next().is_some_and(|c| c.is_ascii_digit()) {
            return parse_pairs_str(t).map(|s| (s, "inline".to_string()));
        }
        let (file, column) = match t.split_once('#') {
            Some((f, c)) => (f, Some(c)),
            None => (t, None),
        };
        let lower = file.to_ascii_lowercase();
        if lower.ends_with(".csv") || lower.ends_with(".spd") {
            return self.load_file(file, column).map(|s| (s, t.to_string()));
        }
        Err(InputError::msg(format!("`{t}` is not a spectrum"))
            .with_hint("use a number, an illuminant id (D65, D50, A, E, FL2, FL11), blackbody:T, \"λ:v, λ:v\" pairs or a .csv/.spd file"))
    }

    /// Load a spectrum file relative to the scene directory.
    pub fn load_file(&mut self, file: &str, column: Option<&str>) -> Result<Spectrum, InputError> {
        let path = resolve(&self.base_dir, file);
        let name = path.display().to_string();
        let text = crate::limits::read_text(&path)
            .map_err(|e| InputError::msg(format!("cannot read spectrum file `{name}`: {e}")))?;
        let table = if name.to_ascii_lowercase().ends_with(".spd") {
            parse_spd(&name, &text)?
        } else {
            parse_csv(&name, &text)?
        };
        if let Some(w) = crate::spectrum::table::visible_coverage(&name, &table.lambda).map_err(|mut e| {
            // located by the caller at the scene's field; the message names the file
            e.message = format!("spectrum file `{name}`: {}", e.message);
            e
        })? {
            self.warnings.push(w);
        }
        let j = match column {
            Some(c) => table.names.iter().position(|n| n == c).ok_or_else(|| {
                InputError::msg(format!("`{name}` has no column `{c}`"))
                    .with_hint(format!("columns: {}", table.names.join(", ")))
            })?,
            None if table.names.len() == 1 => 0,
            None => {
                return Err(InputError::msg(format!("`{name}` has {} spectrum columns", table.names.len()))
                    .with_hint(format!("pick one with `{file}#{}`", table.names[0])));
            }
        };
        let t = Tabulated::new(table.lambda.clone(), table.columns[j].clone(), OutOfRange::Clamp)
            .map_err(|e| e.in_file(name.clone()))?;
        self.record(name);
        Ok(Spectrum::tabulated(t))
    }
}

/// `blackbody:T` as a spectrum.
pub fn blackbody(kelvin: f64) -> Result<Spectrum, InputError> {
    Blackbody::new(kelvin).map(Spectrum::Blackbody).ok_or_else(|| {
        InputError::msg(format!("blackbody temperature {kelvin} K must be positive and finite"))
    })
}

/// Inline `λ:v, λ:v, …` pairs (whitespace or commas between pairs).
pub fn parse_pairs_str(s: &str) -> Result<Spectrum, InputError> {
    let mut pairs = Vec::new();
    for item in s.split(|c: char| c == ',' || c.is_whitespace()).filter(|x| !x.is_empty()) {
        let (l, v) = item.split_once(':').ok_or_else(|| {
            InputError::msg(format!("`{item}` is not a `wavelength:value` pair"))
                .with_hint("e.g. \"400:0.1, 700:0.9\"")
        })?;
        let num = |x: &str| {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InputError::msg(format!("`{x}` in `{item}` is not a finite number")))
        };
        pairs.push((num(l)?, num(v)?));
    }
    let lambda: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    if lambda.windows(2).all(|w| w[0] < w[1]) {
        crate::spectrum::table::visible_coverage("inline spectrum", &lambda)?;
    }
    pairs_to_spectrum(&pairs, OutOfRange::Clamp)
}

/// A tabulated spectrum from (λ, value) pairs.
pub fn pairs_to_spectrum(pairs: &[(f64, f64)], rule: OutOfRange) -> Result<Spectrum, InputError> {
    let (l, v): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
    Tabulated::new(l, v, rule).map(Spectrum::tabulated)
}

/// A path relative to the scene directory (absolute paths stay).
pub fn resolve(base: &Path, file: &str) -> PathBuf {
    let p = Path::new(file);
    if p.is_absolute() { p.to_path_buf() } else { base.join(p) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_string_form() {
        let mut c = SpectrumContext::new(".");
        assert_eq!(c.parse_str("0.25").unwrap().0, Spectrum::Constant(0.25));
        let (d65, name) = c.parse_str("d65").unwrap();
        assert_eq!(name, "D65");
        assert_eq!(d65.eval(560.0), 100.0);
        assert_eq!(c.loaded, vec!["D65"]);
        let (bb, _) = c.parse_str("blackbody:3000").unwrap();
        assert!(bb.eval(700.0) > bb.eval(400.0));
        let (p, _) = c.parse_str("400:0.1, 500:0.5 600:0.9").unwrap();
        assert!((p.eval(450.0) - 0.3).abs() < 1e-12);
        assert_eq!(p.eval(300.0), 0.1);
    }

    #[test]
    fn bad_strings_say_what_is_expected() {
        let mut c = SpectrumContext::new(".");
        for (s, want) in [
            ("blackbody:hot", "not a number"),
            ("blackbody:-5", "must be positive"),
            ("400:0.1, 400:0.2", "strictly increasing"),
            ("400:x", "not a finite number"),
            ("copper", "is not a spectrum"),
            ("missing.csv", "cannot read spectrum file"),
            ("nan", "not finite"),
        ] {
            let e = c.parse_str(s).unwrap_err().to_string();
            assert!(e.contains(want), "{s}: {e}");
        }
    }
}
