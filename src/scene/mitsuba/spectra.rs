//! Mitsuba 3's spectral-variant meaning of every way a scene writes a spectrum.
//!
//! Checked against Mitsuba 3.9.1 (`scalar_spectral` and `llvm_ad_spectral`, evaluating the
//! textures the parser builds) and its documented rule (`include/mitsuba/core/properties.h`,
//! `Properties::get_texture_impl`):
//!
//! | written as | emitter (`intensity`, `irradiance`) | reflectance | unbounded (`eta`, `k`) |
//! |---|---|---|---|
//! | `<float value="c"/>`, `<integer>` | c × D65 (Mitsuba's table, unit luminance) | c | c |
//! | `<rgb value="c"/>` (grey) | c × D65 | c (must lie in [0, 1]) | c |
//! | `<rgb value="r, g, b"/>` | D65 × unbounded sRGB upsampling | Jakob–Hanika upsampled, [0, 1] | unbounded upsampling |
//! | `<spectrum value="c"/>` | c at every λ (equal energy E) | c | c |
//! | `<spectrum value="λ:v, …"/>`, `filename=` | piecewise linear, **zero** outside | same | same |
//! | `<spectrum type="d65">` (`scale`, grey `color`) | scale × D65 | same | same |
//! | `<spectrum type="uniform">` (`value`) | value | same | same |
//! | `<spectrum type="blackbody">` (`temperature`) | Planck radiance, W m⁻² sr⁻¹ nm⁻¹ | same | same |
//! | `<spectrum type="regular">` / `"irregular"` | piecewise linear, zero outside | same | same |
//!
//! "D65" is Mitsuba's own 5 nm CIE D65 table (`d65_table` in `include/mitsuba/core/spectrum.h`),
//! linearly interpolated, zero outside 360–830 nm, times `MI_CIE_D65_NORMALIZATION` =
//! 1/98.99741751876255, which gives it unit luminance under Mitsuba's 5 nm CIE tables (prism's
//! 1 nm sum puts it at [`D65_PRISM_LUMINANCE`]). The grey `<rgb>` reflectance is exactly constant
//! because the Jakob–Hanika sigmoid of a constant polynomial is constant. Coloured `<rgb>` uses
//! prism's own Jakob–Hanika table (`spectrum::rgb2spec`), not Mitsuba's `srgb.coeff`: the same
//! model and target, a different fit (the difference is measured in `tests/mitsuba_scenes.rs`).
//! Mitsuba upsamples an `<rgb>` η or k like a colour (mitsuba3 #208); prism does the same, but
//! measured `<spectrum>` values are what a conductor should be given. The black body is zero
//! outside its `wavelength_min`/`wavelength_max` (360/830 nm by default). Mitsuba 3.9.1 refuses
//! `scale` on `blackbody`; prism accepts it (a multiplier) as an extension.

use std::sync::{Arc, OnceLock};

use super::props::Obj;
use super::text::spectrum_text;
use super::xml::{Prop, SpectrumText, Value};
use crate::error::InputError;
use crate::spectrum::{Blackbody, OutOfRange, Spectrum, Tabulated};

/// What a spectrum feeds (Mitsuba's `get_emissive_texture` / `get_texture` /
/// `get_unbounded_texture`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// An emitter's radiance or intensity (unbounded, times D65 for RGB).
    Emission,
    /// A BSDF reflectance (bounded to [0, 1]).
    Reflectance,
    /// A BSDF parameter that may exceed 1 (an index of refraction).
    Unbounded,
}

/// Mitsuba's `d65_table`: CIE D65 at 360, 365, …, 830 nm, relative to 100 at 560 nm.
const D65_TABLE: [f64; 95] = [
    46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118, 54.6482, 68.7015, 82.7549, 87.1204, 91.486,
    92.4589, 93.4318, 90.057, 86.6823, 95.7736, 104.865, 110.936, 117.008, 117.41, 117.812, 116.336, 114.861,
    115.392, 115.923, 112.367, 108.811, 109.082, 109.354, 108.578, 107.802, 106.296, 104.79, 106.239,
    107.689, 106.047, 104.405, 104.225, 104.046, 102.023, 100.0, 98.1671, 96.3342, 96.0611, 95.788, 92.2368,
    88.6856, 89.3459, 90.0062, 89.8026, 89.5991, 88.6489, 87.6987, 85.4936, 83.2886, 83.4939, 83.6992,
    81.863, 80.0268, 80.1207, 80.2146, 81.2462, 82.2778, 80.281, 78.2842, 74.0027, 69.7213, 70.6652, 71.6091,
    72.979, 74.349, 67.9765, 61.604, 65.7448, 69.8856, 72.4863, 75.087, 69.3398, 63.5927, 55.0054, 46.4182,
    56.6118, 66.8054, 65.0941, 63.3828, 63.8434, 64.304, 61.8779, 59.4519, 55.7054, 51.959, 54.6998, 57.4406,
    58.8765, 60.3125,
];

/// `MI_CIE_D65_NORMALIZATION`.
pub const D65_NORMALIZATION: f64 = 1.0 / 98.99741751876255;

/// Luminance of Mitsuba's normalised D65 under prism's 1 nm CIE 1931 sum (measured by
/// `tests::mitsuba_d65_luminance`): 0.11 % below Mitsuba's own 1, because Mitsuba divides by
/// `1/MI_CIE_Y_NORMALIZATION` = 106.75026, while its 5 nm ȳ table integrates to ≈ 106.857.
pub const D65_PRISM_LUMINANCE: f64 = 0.998_915;

/// Mitsuba's unit-luminance D65 (linear between the 5 nm points, zero outside 360–830 nm).
pub fn mitsuba_d65() -> Spectrum {
    static D65: OnceLock<Arc<Tabulated>> = OnceLock::new();
    let t = D65.get_or_init(|| {
        let l: Vec<f64> = (0..95).map(|i| 360.0 + 5.0 * i as f64).collect();
        let v: Vec<f64> = D65_TABLE.iter().map(|x| x * D65_NORMALIZATION).collect();
        Arc::new(Tabulated::new(l, v, OutOfRange::Zero).expect("the D65 table is valid"))
    });
    Spectrum::Tabulated(t.clone())
}

/// A spectrum read from the scene, with a short description for messages and metadata.
#[derive(Clone, Debug)]
pub struct Read {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// How it was written, for messages and metadata.
    pub name: String,
}

fn d65_times(c: f64) -> Read {
    Read { spectrum: mitsuba_d65().scaled(c), name: format!("d65×{c}") }
}

fn pairs(p: &[(f64, f64)], source: &str) -> Result<Read, InputError> {
    let (l, v): (Vec<f64>, Vec<f64>) = p.iter().copied().unzip();
    Ok(Read {
        spectrum: Spectrum::tabulated(Tabulated::new(l, v, OutOfRange::Zero)?),
        name: source.to_string(),
    })
}

fn rgb(obj: &Obj, p: &Prop, c: glam::DVec3, role: Role) -> Result<Read, InputError> {
    if c.x == c.y && c.y == c.z {
        let g = c.x;
        return match role {
            Role::Emission => Ok(d65_times(g)),
            Role::Reflectance if !(0.0..=1.0).contains(&g) => Err(obj.err_at(
                p,
                format!(
                    "`{}`: invalid RGB reflectance {g}, it must lie in [0, 1] (Mitsuba refuses it too)",
                    p.name
                ),
            )),
            _ => Ok(Read { spectrum: Spectrum::Constant(g), name: format!("rgb {g}") }),
        };
    }
    let v = [c.x, c.y, c.z];
    let fail = |e: InputError| {
        obj.err_at(p, format!("`{}` = rgb({}, {}, {}): {}", p.name, c.x, c.y, c.z, e.message))
    };
    match role {
        // Mitsuba's `d65` texture with a colour: D65 × the unbounded upsampled colour
        Role::Emission => {
            let u = Spectrum::rgb_unbounded(v).map_err(fail)?;
            Ok(Read {
                spectrum: Spectrum::Product(Arc::new(mitsuba_d65()), Arc::new(u)),
                name: format!("d65×rgb({}, {}, {})", c.x, c.y, c.z),
            })
        }
        // Mitsuba's `srgb` texture: a bounded Jakob–Hanika reflectance, [0, 1] only
        Role::Reflectance => {
            if v.iter().any(|x| !(0.0..=1.0).contains(x)) {
                return Err(obj.err_at(
                    p,
                    format!("`{}`: invalid RGB reflectance ({}, {}, {}), it must lie in [0, 1] (Mitsuba refuses it too)", p.name, c.x, c.y, c.z),
                ));
            }
            Ok(Read {
                spectrum: Spectrum::rgb_albedo(v).map_err(fail)?,
                name: format!("rgb({}, {}, {})", c.x, c.y, c.z),
            })
        }
        // `srgb` with `unbounded`: Mitsuba upsamples RGB η/k as if they were colours (#208)
        Role::Unbounded => Ok(Read {
            spectrum: Spectrum::rgb_unbounded(v).map_err(fail)?,
            name: format!("rgb({}, {}, {}) unbounded", c.x, c.y, c.z),
        }),
    }
}

/// Read the spectrum property `name` of `obj` for `role`; `None` when absent.
pub fn read(obj: &mut Obj, name: &str, role: Role) -> Result<Option<Read>, InputError> {
    let Some(p) = obj.prop(name) else { return Ok(None) };
    refuse_texture(obj, p)?;
    let r = match &p.value {
        Value::Float(v) => constant(*v, role),
        Value::Int(i) => constant(*i as f64, role),
        Value::Rgb(c) => rgb(obj, p, *c, role)?,
        Value::Spectrum(SpectrumText::Uniform(c)) => {
            Read { spectrum: Spectrum::Constant(*c), name: format!("uniform {c}") }
        }
        Value::Spectrum(SpectrumText::Pairs { pairs: pp, source }) => {
            pairs(pp, source).map_err(|e| obj.err_at(p, e.message))?
        }
        Value::Object(idx) => plugin(obj, *idx, role)?,
        _ => return Err(obj.err_at(p, format!("`{name}` must be a spectrum, not a <{}>", p.value.tag()))),
    };
    Ok(Some(r))
}

fn constant(v: f64, role: Role) -> Read {
    match role {
        Role::Emission => d65_times(v),
        _ => Read { spectrum: Spectrum::Constant(v), name: format!("{v}") },
    }
}

/// Read a property that must be λ-independent (a float, an integer, a grey rgb or a uniform
/// spectrum): Mitsuba's float textures such as `alpha`.
pub fn read_scalar(obj: &mut Obj, name: &str) -> Result<Option<f64>, InputError> {
    let Some(p) = obj.prop(name) else { return Ok(None) };
    refuse_texture(obj, p)?;
    match &p.value {
        Value::Float(v) => Ok(Some(*v)),
        Value::Int(i) => Ok(Some(*i as f64)),
        Value::Spectrum(SpectrumText::Uniform(c)) => Ok(Some(*c)),
        Value::Rgb(c) if c.x == c.y && c.y == c.z => Ok(Some(c.x)),
        _ => Err(obj.err_at(
            p,
            format!(
                "`{name}` must be a single number (a <float>); textured or spectral values are not supported"
            ),
        )),
    }
}

/// A `bitmap` or `checkerboard` reaches a value reader only where prism does not texture the
/// parameter (the BSDF reader takes textures first: `super::textures`).
fn refuse_texture(obj: &Obj, p: &Prop) -> Result<(), InputError> {
    match p.value {
        Value::Object(c) if super::textures::is_texture_node(obj.doc, c) => {
            Err(super::textures::not_texturable(obj, p, c))
        }
        _ => Ok(()),
    }
}

/// A spectrum plugin (`<spectrum type=…>` or `<texture type=…>`).
fn plugin(parent: &Obj, idx: usize, role: Role) -> Result<Read, InputError> {
    let mut o = Obj::new(parent.doc, idx);
    let class = o.node.class.as_str();
    if class != "spectrum" && class != "texture" {
        return Err(o.err("expected a spectrum here"));
    }
    let r = match o.plugin() {
        "d65" => {
            let scale = o.float("scale", 1.0)?;
            let color = match o.prop("color") {
                None => 1.0,
                Some(p) => match p.value {
                    Value::Rgb(c) if c.x == c.y && c.y == c.z => c.x,
                    Value::Float(v) => v,
                    _ => {
                        return Err(
                            o.err_at(p, "a coloured `color` needs spectral upsampling (not supported)")
                        );
                    }
                },
            };
            d65_times(scale * color)
        }
        "uniform" => {
            let v = o.float("value", 1.0)?;
            Read { spectrum: Spectrum::Constant(v), name: format!("uniform {v}") }
        }
        "blackbody" => blackbody(&mut o)?,
        "regular" => regular(&mut o)?,
        "irregular" => {
            let l = list(&mut o, "wavelengths")?;
            let v = list(&mut o, "values")?;
            if l.len() != v.len() {
                return Err(o.err(format!("{} wavelengths but {} values", l.len(), v.len())));
            }
            let p: Vec<(f64, f64)> = l.into_iter().zip(v).collect();
            pairs(&p, "irregular").map_err(|e| o.err(e.message))?
        }
        "srgb" => {
            let Some(p) = o.prop("color") else { return Err(o.err("needs `color`")) };
            let Value::Rgb(c) = p.value else { return Err(o.err_at(p, "`color` must be an <rgb>")) };
            o.ignore(&["unbounded"]);
            rgb(&o, p, c, role)?
        }
        other => {
            return Err(o.err(format!("the `{other}` texture is not supported")).with_hint(
                "prism reads uniform and spectral values: float, grey rgb, spectrum (value / filename), d65, uniform, blackbody, regular, irregular",
            ));
        }
    };
    o.finish()?;
    Ok(r)
}

/// `blackbody`: Planck's law at `temperature` [K], zero outside [`wavelength_min`,
/// `wavelength_max`], times `scale`.
fn blackbody(o: &mut Obj) -> Result<Read, InputError> {
    let t = o.float_opt("temperature")?.ok_or_else(|| o.err("needs `temperature` (kelvin)"))?;
    let lo = o.float("wavelength_min", 360.0)?;
    let hi = o.float("wavelength_max", 830.0)?;
    let scale = o.float("scale", 1.0)?;
    let bb = Blackbody::new(t).ok_or_else(|| o.err(format!("temperature {t} K must be positive")))?;
    if !(lo < hi) {
        return Err(o.err(format!("wavelength_min {lo} must be below wavelength_max {hi}")));
    }
    let mut s = Spectrum::Blackbody(bb);
    if lo > 360.0 || hi < 830.0 {
        s = windowed(bb, lo, hi)?;
    }
    Ok(Read { spectrum: s.scaled(scale), name: format!("blackbody:{t}") })
}

/// `regular`: `values` evenly spaced over [`wavelength_min`, `wavelength_max`].
fn regular(o: &mut Obj) -> Result<Read, InputError> {
    let lo = o.float_opt("wavelength_min")?.or(o.float_opt("lambda_min")?);
    let hi = o.float_opt("wavelength_max")?.or(o.float_opt("lambda_max")?);
    let (Some(lo), Some(hi)) = (lo, hi) else {
        return Err(o.err("needs `wavelength_min`, `wavelength_max` and `values`"));
    };
    let v = list(o, "values")?;
    if v.len() < 2 || !(lo < hi) {
        return Err(o.err("needs at least two `values` over wavelength_min < wavelength_max"));
    }
    let n = v.len() - 1;
    let p: Vec<(f64, f64)> =
        v.iter().enumerate().map(|(i, &y)| (lo + (hi - lo) * i as f64 / n as f64, y)).collect();
    pairs(&p, "regular").map_err(|e| o.err(e.message))
}

/// A black body restricted to [lo, hi] (zero outside), tabulated every nm (linear
/// interpolation of Planck's law over 1 nm is exact to ~1e-6).
fn windowed(bb: Blackbody, lo: f64, hi: f64) -> Result<Spectrum, InputError> {
    let mut l: Vec<f64> = vec![lo];
    let mut x = lo.floor() + 1.0;
    while x < hi {
        l.push(x);
        x += 1.0;
    }
    l.push(hi);
    let v: Vec<f64> = l.iter().map(|&w| bb.eval(w)).collect();
    Ok(Spectrum::tabulated(Tabulated::new(l, v, OutOfRange::Zero)?))
}

/// A comma/space separated list of numbers in a `<string>` (the regular/irregular plugins).
fn list(o: &mut Obj, name: &str) -> Result<Vec<f64>, InputError> {
    let Some((s, loc)) = o.string_opt(name)? else { return Err(o.err(format!("needs `{name}`"))) };
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| super::text::parse_f64(t, loc))
        .collect()
}

/// `<spectrum value=…>` text to a spectrum (for tests and tools).
pub fn from_text(s: &str) -> Result<Spectrum, InputError> {
    let loc = super::xml::Loc { file: "<text>".into(), line: 1, col: 1 };
    match spectrum_text(s, &loc)? {
        SpectrumText::Uniform(c) => Ok(Spectrum::Constant(c)),
        SpectrumText::Pairs { pairs: p, .. } => Ok(pairs(&p, "inline")?.spectrum),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mitsuba_d65_values_and_zero_outside() {
        let d = mitsuba_d65();
        assert!((d.eval(560.0) - 100.0 / 98.99741751876255).abs() < 1e-12);
        assert!((d.eval(362.5) - 0.5 * (46.6383 + 49.3637) * D65_NORMALIZATION).abs() < 1e-12);
        assert_eq!(d.eval(359.0), 0.0);
        assert_eq!(d.eval(831.0), 0.0);
    }

    #[test]
    fn mitsuba_d65_luminance() {
        let y = crate::scene::light::luminance(&mitsuba_d65());
        assert!((y - D65_PRISM_LUMINANCE).abs() < 5e-6, "{y}");
    }

    #[test]
    fn inline_pairs_are_zero_outside() {
        let s = from_text("400:0.2, 500:0.4").unwrap();
        assert!((s.eval(450.0) - 0.3).abs() < 1e-12);
        assert_eq!(s.eval(399.0), 0.0);
        assert_eq!(s.eval(501.0), 0.0);
        assert_eq!(from_text(" 0.25 ").unwrap(), Spectrum::Constant(0.25));
    }
}
