//! Measured optical constants of metals, η(λ) = n(λ) + i k(λ), by id (conventions §7).
//!
//! The tables live in `spectra/metals/` (one CSV `wavelength_nm,n,k` per dataset, each with its
//! provenance header: reference, DOI, the repository and commit it was read from, licence) and
//! are embedded in the binary. A table is parsed only when a [`Library`] is first asked for it;
//! the library records which tables it parsed (`tables_loaded` in `--stats`, conventions §6), so
//! a scene without metals parses none. There is no global cache: each scene owns its library.
//!
//! **Interpolation**: n and k are interpolated *linearly in wavelength* between the tabulated
//! points, each on its own (not |η|, not in photon energy). **Out of range**: prism's own tables
//! hold their end values (none of the primaries needs it: all cover 360–830 nm; `Cu:palik` stops
//! at 826.53 nm). Spectra read from Mitsuba `.spd` files are zero outside their range, as in
//! Mitsuba 3 (n = k = 0 there is a perfect mirror). Each spectrum carries its rule.
//!
//! | id | dataset |
//! |---|---|
//! | `Cu` | Johnson & Christy 1972 (default copper) |
//! | `Cu:mcpeak` | McPeak et al. 2015 |
//! | `Cu:babar` | Babar & Weaver 2015 |
//! | `Cu:mitsuba` | luxpop/Palik regridded: Mitsuba 3 `Cu` = pbrt-v4 `metal-Cu-eta/k` |
//! | `Cu:palik` | Palik 1985 as Mitsuba 3 `Cu_palik` |
//! | `Ni` | Johnson & Christy 1974 |
//! | `Ni:rakic` | Rakić et al. 1998, Lorentz-Drude fit |
//! | `Ni:palik` | Palik 1985 as Mitsuba 3 `Ni_palik` |
//! | `Au`, `Ag` | Johnson & Christy 1972 |
//! | `Al` | Rakić 1995 |
//! | `Cr`, `Fe`, `Ti` | Johnson & Christy 1974 |
//! | `Pt` | Tselin et al. 2024 |

use std::path::Path;
use std::sync::{Arc, Mutex};

use super::table::{Table, parse_csv, parse_spd};
use super::{ComplexIor, OutOfRange, Spectrum, Tabulated};
use crate::error::{Error, InputError, Location, did_you_mean};

/// One bundled dataset.
#[derive(Clone, Copy, Debug)]
pub struct MetalData {
    /// Data id (conventions §7).
    pub id: &'static str,
    /// File below `spectra/`.
    pub path: &'static str,
    /// Short citation.
    pub reference: &'static str,
    /// The Mitsuba 3 `material` name this table reproduces, if any.
    pub mitsuba: Option<&'static str>,
    /// The file text, provenance header included.
    pub text: &'static str,
}

macro_rules! metal {
    ($id:expr, $file:expr, $reference:expr, $mitsuba:expr) => {
        MetalData {
            id: $id,
            path: concat!("metals/", $file),
            reference: $reference,
            mitsuba: $mitsuba,
            text: include_str!(concat!("../../spectra/metals/", $file)),
        }
    };
}

/// Every bundled metal, in the order of conventions §7.
pub const METALS: &[MetalData] = &[
    metal!(
        "Cu",
        "Cu_JohnsonChristy1972.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 6, 4370 (1972)",
        None
    ),
    metal!("Cu:mcpeak", "Cu_McPeak2015.csv", "K. M. McPeak et al., ACS Photonics 2, 326 (2015)", None),
    metal!("Cu:babar", "Cu_BabarWeaver2015.csv", "S. Babar, J. H. Weaver, Appl. Opt. 54, 477 (2015)", None),
    metal!(
        "Cu:mitsuba",
        "Cu_pbrt-v4.csv",
        "luxpop/Palik regridded, as Mitsuba 3 `Cu` and pbrt-v4 `metal-Cu-eta`/`metal-Cu-k`",
        Some("Cu")
    ),
    metal!(
        "Cu:palik",
        "Cu_Palik1985-mitsuba.csv",
        "E. D. Palik (ed.), Handbook of Optical Constants of Solids (1985), as Mitsuba 3 `Cu_palik`",
        Some("Cu_palik")
    ),
    metal!(
        "Ni",
        "Ni_JohnsonChristy1974.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 9, 5056 (1974)",
        None
    ),
    metal!(
        "Ni:rakic",
        "Ni_Rakic1998-LD.csv",
        "A. D. Rakić et al., Appl. Opt. 37, 5271 (1998), Lorentz-Drude fit",
        None
    ),
    metal!(
        "Ni:palik",
        "Ni_Palik1985-mitsuba.csv",
        "E. D. Palik (ed.), Handbook of Optical Constants of Solids (1985), as Mitsuba 3 `Ni_palik`",
        Some("Ni_palik")
    ),
    metal!(
        "Au",
        "Au_JohnsonChristy1972.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 6, 4370 (1972)",
        None
    ),
    metal!(
        "Ag",
        "Ag_JohnsonChristy1972.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 6, 4370 (1972)",
        None
    ),
    metal!("Al", "Al_Rakic1995.csv", "A. D. Rakić, Appl. Opt. 34, 4755 (1995)", None),
    metal!(
        "Cr",
        "Cr_JohnsonChristy1974.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 9, 5056 (1974)",
        None
    ),
    metal!(
        "Fe",
        "Fe_JohnsonChristy1974.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 9, 5056 (1974)",
        None
    ),
    metal!(
        "Ti",
        "Ti_JohnsonChristy1974.csv",
        "P. B. Johnson, R. W. Christy, Phys. Rev. B 9, 5056 (1974)",
        None
    ),
    metal!("Pt", "Pt_Tselin2024.csv", "A. Tselin et al., Phys. Rev. B 110, 195130 (2024)", None),
];

/// The bundled ids, in the order of [`METALS`].
pub fn ids() -> Vec<&'static str> {
    METALS.iter().map(|m| m.id).collect()
}

/// A bundled dataset by id (exact, case-sensitive), with a "did you mean" hint.
pub fn data(id: &str) -> Result<&'static MetalData, InputError> {
    METALS.iter().find(|m| m.id == id).ok_or_else(|| {
        let ids = ids();
        let hint = match METALS.iter().find(|m| m.id.eq_ignore_ascii_case(id)) {
            Some(m) => format!("did you mean `{}`?", m.id),
            None => did_you_mean(id, &ids),
        };
        InputError::msg(format!("unknown metal `{id}`")).with_hint(hint)
    })
}

/// The prism id of a Mitsuba 3 conductor `material` name. Mitsuba's `Cu`, `Cu_palik` and
/// `Ni_palik` are bundled; `none` (η = 0 + 1i, a perfect mirror) is built in; other Mitsuba
/// presets (its luxpop `Au`, `Ag`, `Al`, …) are not bundled and are an error.
pub fn mitsuba_id(name: &str) -> Result<&'static str, InputError> {
    if name == "none" {
        return Ok("none");
    }
    if let Some(m) = METALS.iter().find(|m| m.mitsuba == Some(name)) {
        return Ok(m.id);
    }
    Err(InputError::msg(format!("Mitsuba conductor material `{name}` is not bundled with prism")).with_hint(
        "prism bundles Mitsuba's `Cu`, `Cu_palik`, `Ni_palik` and `none`; give `eta` and `k` spectra \
         (.spd files) instead",
    ))
}

/// Mitsuba's `material="none"`: η = 0 + 1i at every wavelength (R = 1).
pub fn perfect_mirror() -> Arc<ComplexIor> {
    Arc::new(ComplexIor { id: "none".into(), n: Spectrum::Constant(0.0), k: Spectrum::Constant(1.0) })
}

/// Build n, k spectra from a parsed table with columns `n` and `k`.
fn from_table(id: &str, file: &str, t: &Table, rule: OutOfRange) -> Result<ComplexIor, InputError> {
    let col = |name: &str| {
        t.column(name).ok_or_else(|| {
            InputError::new(Location::file(file), format!("no column `{name}`"))
                .with_hint("a metal CSV has the header `wavelength_nm,n,k`")
        })
    };
    let (n, k) = (col("n")?, col("k")?);
    for (i, (&nv, &kv)) in n.iter().zip(k).enumerate() {
        if nv < 0.0 || kv < 0.0 {
            let what = if nv < 0.0 { format!("n = {nv}") } else { format!("k = {kv}") };
            return Err(InputError::new(
                Location::line(file, t.lines[i]),
                format!("{what} at {} nm is negative", t.lambda[i]),
            )
            .with_hint("η = n + ik with n ≥ 0 and k ≥ 0"));
        }
    }
    let spectrum = |v: &[f64]| -> Result<Spectrum, InputError> {
        Tabulated::new(t.lambda.clone(), v.to_vec(), rule)
            .map(Spectrum::tabulated)
            .map_err(|e| e.in_file(file))
    };
    Ok(ComplexIor { id: id.to_string(), n: spectrum(n)?, k: spectrum(k)? })
}

/// A metal from CSV text `wavelength_nm,n,k` (prism's format: held constant outside its range).
pub fn from_csv_text(id: &str, file: &str, text: &str) -> Result<ComplexIor, InputError> {
    from_table(id, file, &parse_csv(file, text)?, OutOfRange::Clamp)
}

/// A metal from a pair of Mitsuba `.spd` texts (η and k): zero outside each file's range, as in
/// Mitsuba 3. The two files may use different wavelengths.
pub fn from_spd_texts(
    id: &str,
    eta_file: &str,
    eta_text: &str,
    k_file: &str,
    k_text: &str,
) -> Result<ComplexIor, InputError> {
    let one = |file: &str, text: &str| -> Result<Spectrum, InputError> {
        let t = parse_spd(file, text)?;
        if let Some(i) = t.columns[0].iter().position(|&v| v < 0.0) {
            return Err(InputError::new(
                Location::line(file, t.lines[i]),
                format!("value {} at {} nm is negative", t.columns[0][i], t.lambda[i]),
            )
            .with_hint("η = n + ik with n ≥ 0 and k ≥ 0"));
        }
        Tabulated::new(t.lambda, t.columns[0].clone(), OutOfRange::Zero)
            .map(Spectrum::tabulated)
            .map_err(|e| e.in_file(file))
    };
    Ok(ComplexIor { id: id.to_string(), n: one(eta_file, eta_text)?, k: one(k_file, k_text)? })
}

fn parse_bundled(m: &MetalData) -> Arc<ComplexIor> {
    match from_csv_text(m.id, m.path, m.text) {
        Ok(ior) => Arc::new(ior),
        Err(e) => panic!("embedded table spectra/{} is malformed: {e}", m.path),
    }
}

#[derive(Debug, Default)]
struct State {
    /// Parsed metals by id (bundled) or by file name (user files).
    metals: Vec<(String, Arc<ComplexIor>)>,
    /// Every table parsed, in order (ids, or file paths for user files).
    loaded: Vec<String>,
}

/// The metals one scene uses: parses each table on first request and remembers what it parsed.
/// Cheap to create; share it by reference (it is `Sync`).
#[derive(Debug, Default)]
pub struct Library {
    state: Mutex<State>,
}

impl Library {
    /// An empty library: no table parsed yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        // a panic while holding the lock cannot leave State inconsistent (pushes only)
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn cached(&self, key: &str) -> Option<Arc<ComplexIor>> {
        self.state().metals.iter().find(|(k, _)| k == key).map(|(_, m)| m.clone())
    }

    fn insert(&self, key: String, loaded: Vec<String>, m: Arc<ComplexIor>) -> Arc<ComplexIor> {
        let mut s = self.state();
        if let Some((_, existing)) = s.metals.iter().find(|(k, _)| *k == key) {
            return existing.clone(); // another thread won the race
        }
        s.metals.push((key, m.clone()));
        s.loaded.extend(loaded);
        m
    }

    /// A bundled metal by id (`Cu`, `Ni:palik`, …; `none` is Mitsuba's perfect mirror).
    pub fn metal(&self, id: &str) -> Result<Arc<ComplexIor>, InputError> {
        if id == "none" {
            return Ok(perfect_mirror());
        }
        if let Some(m) = self.cached(id) {
            return Ok(m);
        }
        let d = data(id)?;
        Ok(self.insert(id.to_string(), vec![id.to_string()], parse_bundled(d)))
    }

    /// A metal from a CSV file `wavelength_nm,n,k` (held constant outside its range).
    pub fn load_csv(&self, path: &Path) -> Result<Arc<ComplexIor>, Error> {
        let key = path.display().to_string();
        if let Some(m) = self.cached(&key) {
            return Ok(m);
        }
        let text = crate::limits::read_input(path)?;
        let m = from_csv_text(&key, &key, &text)?;
        Ok(self.insert(key.clone(), vec![key], Arc::new(m)))
    }

    /// A metal from a pair of Mitsuba `.spd` files (η and k; zero outside their range).
    pub fn load_spd_pair(&self, eta: &Path, k: &Path) -> Result<Arc<ComplexIor>, Error> {
        let (ke, kk) = (eta.display().to_string(), k.display().to_string());
        let key = format!("{ke}+{kk}");
        if let Some(m) = self.cached(&key) {
            return Ok(m);
        }
        let te = crate::limits::read_input(eta)?;
        let tk = crate::limits::read_input(k)?;
        let m = from_spd_texts(&key, &ke, &te, &kk, &tk)?;
        Ok(self.insert(key, vec![ke, kk], Arc::new(m)))
    }

    /// A metal from text a user wrote: a bundled id, a CSV file (`*.csv`), a Mitsuba pair
    /// `X.eta.spd` (its partner `X.k.spd` is found beside it) or `ETA.spd,K.spd`. Relative file
    /// names are taken from `base` (the scene's folder) when given.
    pub fn resolve(&self, text: &str, base: Option<&Path>) -> Result<Arc<ComplexIor>, Error> {
        let t = text.trim();
        if t == "none" || METALS.iter().any(|m| m.id == t) {
            return Ok(self.metal(t)?);
        }
        let path = |p: &str| match base {
            Some(b) if Path::new(p).is_relative() => b.join(p),
            _ => Path::new(p).to_path_buf(),
        };
        let lower = t.to_ascii_lowercase();
        if let Some((a, b)) = t.split_once(',')
            && a.trim().to_ascii_lowercase().ends_with(".spd")
        {
            return self.load_spd_pair(&path(a.trim()), &path(b.trim()));
        }
        if lower.ends_with(".eta.spd") {
            let k = format!("{}.k.spd", &t[..t.len() - ".eta.spd".len()]);
            return self.load_spd_pair(&path(t), &path(&k));
        }
        if lower.ends_with(".spd") {
            return Err(Error::Input(
                InputError::new(Location::file(t), "a Mitsuba metal needs two .spd files (η and k)")
                    .with_hint(
                        "name the η file `X.eta.spd` with `X.k.spd` beside it, or give `ETA.spd,K.spd`",
                    ),
            ));
        }
        if lower.ends_with(".csv") {
            return self.load_csv(&path(t));
        }
        Err(Error::Input(data(t).unwrap_err()))
    }

    /// The tables parsed so far, in order: bundled ids, or file paths for user files.
    pub fn tables_loaded(&self) -> Vec<String> {
        self.state().loaded.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_table_has_provenance_covers_the_visible_and_parses() {
        for m in METALS {
            for field in ["# Material:", "# Reference:", "# Read from:", "# License:", "# Converted:"] {
                assert!(m.text.contains(field), "spectra/{} lacks `{field}`", m.path);
            }
            let ior = parse_bundled(m);
            let Spectrum::Tabulated(n) = &ior.n else { panic!() };
            let (lo, hi) = n.range();
            assert!(lo <= 360.0, "{}: starts at {lo}", m.id);
            // Cu:palik stops at 826.53 nm (held constant up to 830)
            assert!(hi >= 830.0 || m.id == "Cu:palik", "{}: ends at {hi}", m.id);
            assert!(ior.n.min_visible() > 0.0 && ior.k.min_visible() > 0.0, "{}", m.id);
        }
    }

    #[test]
    fn readme_sanity_values() {
        // ../shared/data/metals/README.md, R at 550 nm
        let lib = Library::new();
        let r = |id: &str, l: f64| {
            let m = lib.metal(id).unwrap();
            let (n, k) = (m.n.eval(l), m.k.eval(l));
            ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
        };
        for (id, r550) in [("Cu", 0.6235), ("Cu:mcpeak", 0.6747), ("Cu:babar", 0.6561), ("Cu:palik", 0.6407)]
        {
            assert!((r(id, 550.0) - r550).abs() < 5e-5, "{id}: {}", r(id, 550.0));
        }
        assert!((r("Cu:mitsuba", 550.0) - 0.6341).abs() < 5e-5);
        for (id, v) in [("Ni", 0.644), ("Au", 0.792), ("Ag", 0.983), ("Al", 0.915), ("Pt", 0.732)] {
            assert!((r(id, 550.0) - v).abs() < 5e-4, "{id}");
        }
    }

    #[test]
    fn lazy_and_recorded_once() {
        let lib = Library::new();
        assert!(lib.tables_loaded().is_empty());
        let a = lib.metal("Cu").unwrap();
        let b = lib.metal("Cu").unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        lib.metal("Ni:palik").unwrap();
        assert_eq!(lib.tables_loaded(), vec!["Cu", "Ni:palik"]);
        assert_eq!(lib.metal("none").unwrap().n, Spectrum::Constant(0.0));
        assert_eq!(lib.tables_loaded().len(), 2);
    }

    #[test]
    fn unknown_ids_get_hints_and_mitsuba_names_map() {
        let e = data("cu").unwrap_err();
        assert!(e.to_string().contains("did you mean `Cu`?"), "{e}");
        let e = data("Cu:mcpaek").unwrap_err();
        assert!(e.to_string().contains("did you mean `Cu:mcpeak`?"), "{e}");
        assert_eq!(mitsuba_id("Cu").unwrap(), "Cu:mitsuba");
        assert_eq!(mitsuba_id("Cu_palik").unwrap(), "Cu:palik");
        assert_eq!(mitsuba_id("Ni_palik").unwrap(), "Ni:palik");
        assert!(mitsuba_id("Au").unwrap_err().to_string().contains("not bundled"));
    }

    #[test]
    fn user_text_formats_and_their_range_rules() {
        let m = from_csv_text("u", "u.csv", "# x\nwavelength_nm,n,k\n400,1,2\n600,3,4\n").unwrap();
        assert_eq!((m.n.eval(500.0), m.k.eval(500.0)), (2.0, 3.0));
        assert_eq!((m.n.eval(300.0), m.k.eval(900.0)), (1.0, 4.0)); // clamped
        let m = from_spd_texts("s", "a.spd", "400 1\n600 3\n", "b.spd", "450 2\n650 4\n").unwrap();
        assert_eq!((m.n.eval(500.0), m.k.eval(550.0)), (2.0, 3.0));
        assert_eq!((m.n.eval(399.0), m.n.eval(601.0), m.k.eval(449.0)), (0.0, 0.0, 0.0)); // zero outside
        let e = from_csv_text("u", "u.csv", "wavelength_nm,n\n400,1\n600,3\n").unwrap_err();
        assert!(e.to_string().contains("u.csv: no column `k`"), "{e}");
        let e = from_csv_text("u", "u.csv", "wavelength_nm,n,k\n400,1,2\n600,-3,4\n").unwrap_err();
        assert_eq!(e.to_string(), "u.csv:3: n = -3 at 600 nm is negative (η = n + ik with n ≥ 0 and k ≥ 0)");
        let e = from_spd_texts("s", "a.spd", "400 1\n600 x\n", "b.spd", "400 1\n500 1\n").unwrap_err();
        assert!(e.to_string().starts_with("a.spd:2:5:"), "{e}");
    }
}
