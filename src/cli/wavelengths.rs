//! `--wavelength NM` or `--wavelength START:END:STEP` (nm): one wavelength or an inclusive
//! range, for `prism brdf eval` and `prism fresnel`.

/// The wavelengths asked for, and whether they were given as a range (which prints a table
/// or a JSON array rather than one value).
#[derive(Clone, Debug, PartialEq)]
pub struct WavelengthSpec {
    /// Wavelengths in nm, ascending.
    pub nm: Vec<f64>,
    /// Given as START:END:STEP.
    pub range: bool,
}

/// Most wavelengths a range may hold.
pub const MAX_WAVELENGTHS: usize = 100_000;

fn positive(s: &str, what: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("{what} `{s}` is not a number"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("{what} {v} nm must be positive"));
    }
    Ok(v)
}

/// Parse `NM` or `START:END:STEP` (START ≤ END, STEP > 0; END is included when it lies on the
/// grid, to 1e-9 of a step).
pub fn parse(s: &str) -> Result<WavelengthSpec, String> {
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [one] => Ok(WavelengthSpec { nm: vec![positive(one, "wavelength")?], range: false }),
        [a, b, step] => {
            let (a, b, step) = (positive(a, "start")?, positive(b, "end")?, positive(step, "step")?);
            if b < a {
                return Err(format!("range {a}:{b}: the end is below the start"));
            }
            let n = ((b - a) / step + 1e-9).floor() as usize + 1;
            if n > MAX_WAVELENGTHS {
                return Err(format!(
                    "range {a}:{b}:{step} holds {n} wavelengths, more than {MAX_WAVELENGTHS}"
                ));
            }
            Ok(WavelengthSpec { nm: (0..n).map(|i| a + i as f64 * step).collect(), range: true })
        }
        _ => Err(format!("`{s}`: give NM or START:END:STEP, e.g. 380:780:10")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_and_ranges() {
        assert_eq!(parse("550").unwrap(), WavelengthSpec { nm: vec![550.0], range: false });
        let r = parse("380:780:10").unwrap();
        assert_eq!((r.nm.len(), r.nm[0], r.nm[40], r.range), (41, 380.0, 780.0, true));
        assert_eq!(parse("400:405:2").unwrap().nm, vec![400.0, 402.0, 404.0]);
        assert_eq!(parse("500:500:1").unwrap().nm, vec![500.0]);
        assert_eq!(parse("0.1:0.3:0.1").unwrap().nm.len(), 3);
        for bad in ["", "x", "-5", "0", "400:380:10", "380:780:0", "380:780", "1:2:3:4", "1:1e9:1e-3"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }
}
