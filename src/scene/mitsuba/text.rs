//! Attribute text → values, as Mitsuba 3.9's parser reads it (`src/core/parser.cpp`):
//! parameter substitution, numbers (`tokenize` on commas and whitespace), `x`/`y`/`z` triples,
//! the transform steps (Dr.Jit's `rotate` and Mitsuba's `look_at` / `coordinate_system`), and
//! `<spectrum value=…>` / `.spd` text.

use std::path::Path;

use glam::{DMat4, DVec3, DVec4};

use super::xml::{Loc, SpectrumText};
use crate::error::InputError;

/// `-D name=value` parameters and `<default>`s, longest key first.
pub(super) struct Params {
    pub(super) list: Vec<Param>,
}

pub(super) struct Param {
    pub(super) key: String,
    pub(super) value: String,
    pub(super) from_cli: bool,
    pub(super) used: bool,
}

impl Params {
    pub(super) fn insert(&mut self, name: &str, value: &str, from_cli: bool) {
        if self.list.iter().any(|p| p.key[1..] == *name) {
            if !from_cli {
                // a <default> for a -D parameter counts as using it
                if let Some(p) = self.list.iter_mut().find(|p| p.key[1..] == *name) {
                    p.used = true;
                }
            }
            return;
        }
        let key = format!("${name}");
        let at = self.list.iter().position(|p| p.key.len() < key.len()).unwrap_or(self.list.len());
        self.list.insert(at, Param { key, value: value.to_string(), from_cli, used: !from_cli });
    }

    /// Mitsuba's substitution: every `$key` (not preceded by `\`), longest keys first; then any
    /// unescaped `$` left is an undefined parameter; then `\$` becomes `$`.
    pub(super) fn substitute(&mut self, s: &str, loc: &Loc) -> Result<String, InputError> {
        if !s.contains('$') {
            return Ok(s.to_string());
        }
        let mut v = s.to_string();
        for p in &mut self.list {
            let mut pos = 0;
            while let Some(i) = v[pos..].find(&p.key).map(|i| i + pos) {
                if i > 0 && v.as_bytes()[i - 1] == b'\\' {
                    pos = i + p.key.len();
                } else {
                    v.replace_range(i..i + p.key.len(), &p.value);
                    p.used = true;
                    pos = i + p.value.len();
                }
            }
        }
        let b = v.as_bytes();
        for i in 0..b.len() {
            if b[i] == b'$' && !(i > 0 && b[i - 1] == b'\\') {
                let name: String =
                    v[i + 1..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                return Err(loc.err(format!("undefined parameter `${name}`")).with_hint(format!(
                    "define it with <default name=\"{name}\" value=\"…\"/> or on the command line with -D {name}=VALUE"
                )));
            }
        }
        Ok(v.replace("\\$", "$"))
    }
}

/// An element's substituted attributes, each with its location.
pub(super) struct Attrs {
    pub(super) list: Vec<(String, String, Loc)>,
    pub(super) loc: Loc,
    pub(super) tag: String,
}

impl Attrs {
    pub(super) fn get(&self, name: &str) -> Option<&str> {
        self.list.iter().find(|a| a.0 == name).map(|a| a.1.as_str())
    }

    pub(super) fn at(&self, name: &str) -> &Loc {
        self.list.iter().find(|a| a.0 == name).map_or(&self.loc, |a| &a.2)
    }

    pub(super) fn req(&self, name: &str) -> Result<&str, InputError> {
        self.get(name).ok_or_else(|| self.loc.err(format!("<{}> needs a `{name}` attribute", self.tag)))
    }

    /// Mitsuba's `check_attributes`: only `allowed` may appear.
    pub(super) fn only(&self, allowed: &[&str]) -> Result<(), InputError> {
        for (n, _, l) in &self.list {
            if !allowed.contains(&n.as_str()) {
                return Err(l
                    .err(format!("unexpected attribute `{n}` in <{}>", self.tag))
                    .with_hint(crate::error::did_you_mean(n, allowed)));
            }
        }
        Ok(())
    }
}

/// Major version of `a.b.c`.
pub(super) fn parse_version(s: &str) -> Option<u32> {
    let parts: Vec<&str> = s.trim().split('.').collect();
    if parts.is_empty() || parts.len() > 3 || parts.iter().any(|p| p.parse::<u32>().is_err()) {
        return None;
    }
    parts[0].parse().ok()
}

/// Mitsuba's `camel_to_underscore_case` for version-1 files.
pub(super) fn camel_to_underscore(s: &str) -> String {
    let c: Vec<char> = s.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < c.len() {
        if i > 0 && c[i - 1].is_ascii_lowercase() && c[i].is_ascii_uppercase() {
            out.push('_');
            out.push(c[i].to_ascii_lowercase());
            while i + 1 < c.len() && c[i + 1].is_ascii_uppercase() {
                i += 1;
                out.push(c[i].to_ascii_lowercase());
            }
        } else {
            out.push(c[i]);
        }
        i += 1;
    }
    out
}

/// A finite number in Mitsuba's float syntax.
pub fn parse_f64(s: &str, loc: &Loc) -> Result<f64, InputError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(loc.err(format!("`{s}` is {v}, not a finite number"))),
        Err(_) => Err(loc.err(format!("could not parse `{s}` as a number"))),
    }
}

/// Numbers separated by commas and/or whitespace (Mitsuba's `tokenize`).
pub(super) fn numbers(s: &str, loc: &Loc) -> Result<Vec<f64>, InputError> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| parse_f64(t, loc))
        .collect()
}

/// `value="x, y, z"` (or one value for all) or the `x`/`y`/`z` attributes. `default` is the
/// value of a missing component (`None`: all three are required).
pub(super) fn xyz(a: &Attrs, default: Option<f64>) -> Result<DVec3, InputError> {
    if let Some(v) = a.get("value") {
        if a.get("x").is_some() || a.get("y").is_some() || a.get("z").is_some() {
            return Err(a
                .at("value")
                .err(format!("<{}> takes either `value` or `x`/`y`/`z`, not both", a.tag)));
        }
        let n = numbers(v, a.at("value"))?;
        return match n.as_slice() {
            [s] => Ok(DVec3::splat(*s)),
            [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
            _ => Err(a.at("value").err(format!(
                "`value` of <{}> needs 1 or 3 numbers, found {}",
                a.tag,
                n.len()
            ))),
        };
    }
    let mut out = [0.0; 3];
    for (i, c) in ["x", "y", "z"].iter().enumerate() {
        out[i] = match (a.get(c), default) {
            (Some(s), _) => parse_f64(s, a.at(c))?,
            (None, Some(d)) => d,
            (None, None) => {
                return Err(a.loc.err(format!("<{}> needs `{c}` (or `value=\"x, y, z\"`)", a.tag)));
            }
        };
    }
    Ok(DVec3::from_array(out))
}

fn vec3_attr(a: &Attrs, name: &str) -> Result<DVec3, InputError> {
    let s = a.req(name)?;
    let n = numbers(s, a.at(name))?;
    match n.as_slice() {
        [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
        _ => Err(a.at(name).err(format!("`{name}` needs 3 numbers, found {}", n.len()))),
    }
}

/// One child of `<transform>` as a matrix (column-vector convention).
pub(super) fn transform_step(a: &Attrs) -> Result<DMat4, InputError> {
    let m = match a.tag.as_str() {
        "translate" => {
            a.only(&["value", "x", "y", "z"])?;
            DMat4::from_translation(xyz(a, Some(0.0))?)
        }
        "scale" => {
            a.only(&["value", "x", "y", "z"])?;
            DMat4::from_scale(xyz(a, Some(1.0))?)
        }
        "rotate" => {
            a.only(&["value", "x", "y", "z", "angle"])?;
            let axis = xyz(a, Some(0.0))?;
            if axis == DVec3::ZERO {
                return Err(a
                    .loc
                    .err("<rotate> axis cannot be zero")
                    .with_hint("give x=\"1\", y=\"1\" or z=\"1\""));
            }
            let angle = parse_f64(a.req("angle")?, a.at("angle"))?;
            rotate(axis, angle)
        }
        "matrix" => {
            a.only(&["value"])?;
            let n = numbers(a.req("value")?, a.at("value"))?;
            let k = match n.len() {
                16 => 4,
                9 => 3,
                c => return Err(a.at("value").err(format!("<matrix> needs 9 or 16 values, found {c}"))),
            };
            let mut m = DMat4::IDENTITY;
            for i in 0..k {
                for j in 0..k {
                    // row-major text; glam columns
                    m.col_mut(j)[i] = n[i * k + j];
                }
            }
            m
        }
        "lookat" => {
            a.only(&["origin", "target", "up"])?;
            let origin = vec3_attr(a, "origin")?;
            let target = vec3_attr(a, "target")?;
            let up = if a.get("up").is_some_and(|s| !s.trim().is_empty()) {
                vec3_attr(a, "up")?
            } else {
                DVec3::ZERO
            };
            look_at(origin, target, up).ok_or_else(|| {
                a.loc.err("invalid <lookat>: origin = target, or up is parallel to the view")
            })?
        }
        other => {
            return Err(a
                .loc
                .err(format!("unexpected <{other}> inside <transform>"))
                .with_hint("use translate, rotate, scale, matrix or lookat"));
        }
    };
    if !m.is_finite() {
        return Err(a.loc.err(format!("<{}> gives a non-finite matrix", a.tag)));
    }
    Ok(m)
}

/// Dr.Jit's `rotate(axis, angle)` (`drjit/transform.h`), which Mitsuba's `<rotate>` uses:
/// Rodrigues' formula with the axis **as given** (not normalised, so a non-unit axis also
/// scales and shears, exactly as in Mitsuba 3.9). Angle in degrees.
pub fn rotate(axis: DVec3, degrees: f64) -> DMat4 {
    let (s, c) = degrees.to_radians().sin_cos();
    let m = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    // rows of the rotation
    let r = [
        [x * x * m + c, x * y * m - z * s, x * z * m + y * s],
        [x * y * m + z * s, y * y * m + c, y * z * m - x * s],
        [x * z * m - y * s, y * z * m + x * s, z * z * m + c],
    ];
    DMat4::from_cols(
        DVec4::new(r[0][0], r[1][0], r[2][0], 0.0),
        DVec4::new(r[0][1], r[1][1], r[2][1], 0.0),
        DVec4::new(r[0][2], r[1][2], r[2][2], 0.0),
        DVec4::W,
    )
}

/// Mitsuba's `look_at`: columns (left, up', dir, origin) with dir = normalize(target − origin),
/// left = normalize(up × dir), up' = dir × left. A zero `up` takes `coordinate_system(dir).0`.
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).normalize();
    let up = if up == DVec3::ZERO { coordinate_system(dir).0 } else { up.normalize() };
    let left = up.cross(dir).normalize();
    let new_up = dir.cross(left);
    let m = DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        DVec4::new(origin.x, origin.y, origin.z, 1.0),
    );
    m.is_finite().then_some(m)
}

/// Mitsuba's `coordinate_system(n)` (Duff et al. 2017, "Building an orthonormal basis,
/// revisited"): two unit vectors completing `n` to an orthonormal frame.
pub fn coordinate_system(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (DVec3::new(n.x * n.x * a * sign + 1.0, b * sign, -n.x * sign), DVec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// `<spectrum value=…>`: one number, or `λ:v` pairs (commas or spaces between pairs, no space
/// inside a pair), wavelengths increasing, at least two pairs.
pub fn spectrum_text(s: &str, loc: &Loc) -> Result<SpectrumText, InputError> {
    let tokens: Vec<&str> =
        s.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).collect();
    if tokens.len() == 1 && !tokens[0].contains(':') {
        return Ok(SpectrumText::Uniform(parse_f64(tokens[0], loc)?));
    }
    let mut pairs = Vec::new();
    for t in &tokens {
        let Some((l, v)) = t.split_once(':') else {
            return Err(loc.err(format!("invalid spectrum value `{t}` (expected wavelength:value pairs)")));
        };
        if l.is_empty() || v.is_empty() {
            return Err(loc.err(format!(
                "invalid spectrum value `{t}` (expected wavelength:value pairs, no spaces inside a pair)"
            )));
        }
        pairs.push((parse_f64(l, loc)?, parse_f64(v, loc)?));
    }
    check_pairs(&pairs, loc)?;
    Ok(SpectrumText::Pairs { pairs, source: "inline".into() })
}

fn check_pairs(pairs: &[(f64, f64)], loc: &Loc) -> Result<(), InputError> {
    if pairs.len() < 2 {
        return Err(loc.err("a spectrum needs at least two wavelength:value pairs"));
    }
    if let Some(w) = pairs.windows(2).find(|w| w[1].0 <= w[0].0) {
        return Err(loc.err(format!("wavelengths must increase ({} nm follows {} nm)", w[1].0, w[0].0)));
    }
    Ok(())
}

/// A Mitsuba `.spd` file (`λ value` per line, `#` comments).
pub(super) fn spd_file(path: &Path, loc: &Loc) -> Result<SpectrumText, InputError> {
    let name = path.display().to_string();
    let text = crate::limits::read_text(path)
        .map_err(|e| loc.err(format!("cannot read spectrum file `{name}`: {e}")))?;
    let t = crate::spectrum::table::parse_spd(&name, &text)?;
    let pairs: Vec<(f64, f64)> = t.lambda.iter().copied().zip(t.columns[0].iter().copied()).collect();
    Ok(SpectrumText::Pairs { pairs, source: name })
}
