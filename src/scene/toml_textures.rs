//! Textured material parameters in TOML (`docs/scene-format.md`, "Textures"):
//!
//! ```toml
//! albedo = { texture = "wood.png" }                 # sRGB decoded, upsampled per texel
//! albedo = { texture = "wood.png", filter = "bilinear", wrap = "clamp", to_uv = { scale = [4, 4] } }
//! alpha  = { texture = "rough.png", scale = 0.5, offset = 0.01 }   # scalars: read raw
//! albedo = { checkerboard = { color0 = 0.1, color1 = { rgb = [0.8, 0.2, 0.1] } }, to_uv = { scale = [8, 8] } }
//! ```

use std::sync::Arc;

use toml::Spanned;

use super::spectrum_spec::SpectrumContext;
use super::toml_format::Value;
use super::toml_items::{At, spectrum};
use crate::brdf::{ParamKind, ParamSpec};
use crate::error::{InputError, did_you_mean};
use crate::spectrum::Spectrum;
use crate::texture::values::TexelRgb;
use crate::texture::{
    FilterMode, Pyramid, TexelValues, Texture, TextureKind, TexturedParam, UvTransform, WrapMode, image_file,
};

const KEYS: &[&str] = &["texture", "checkerboard", "raw", "filter", "wrap", "to_uv", "scale", "offset"];

/// Whether a parameter's value is a texture: a table with `texture` or `checkerboard`.
pub(super) fn is_texture(v: &Value) -> bool {
    matches!(v, Value::Table(t) if t.contains_key("texture") || t.contains_key("checkerboard"))
}

/// The texture a parameter's table describes, with its per-texel values for `spec`.
pub(super) fn textured_param(
    at: &At,
    spec: &ParamSpec,
    v: &Spanned<Value>,
    ctx: &mut SpectrumContext,
) -> Result<TexturedParam, InputError> {
    let Value::Table(t) = v.get_ref() else { unreachable!("is_texture checked a table") };
    let tt = TextureTable { at, spec, v, t };
    for k in t.keys() {
        if !KEYS.contains(&k.as_str()) {
            return tt
                .err::<TexturedParam>(format!("a texture has no key `{k}`"))
                .map_err(|e| e.with_hint(did_you_mean(k, KEYS)));
        }
    }
    let scalar = match spec.kind {
        ParamKind::Float => true,
        ParamKind::Spectrum => false,
        _ => return tt.err("only spectra and numbers take a texture".into()),
    };
    let is_image = t.contains_key("texture");
    if is_image == t.contains_key("checkerboard") {
        return tt.err("give exactly one of `texture = \"FILE\"` and `checkerboard = { … }`".into());
    }
    let filter =
        tt.mode("filter", FilterMode::Trilinear, FilterMode::parse, "use nearest, bilinear or trilinear")?;
    let wrap = tt.mode("wrap", WrapMode::Repeat, WrapMode::parse, "use repeat, mirror or clamp")?;
    let to_uv = match t.get("to_uv") {
        None => UvTransform::IDENTITY,
        Some(u) => uv_table(at, v.span(), u, &format!("`{}`: `to_uv`", spec.name))?,
    };
    let map = Scalar { scale: tt.number("scale", 1.0)?, offset: tt.number("offset", 0.0)? };
    if !scalar && (t.contains_key("scale") || t.contains_key("offset")) {
        return tt
            .err("`scale` and `offset` map scalar textures; a reflectance texture takes neither".into());
    }
    let scalar = scalar.then_some(map);
    let (kind, values, rgb) =
        if is_image { tt.image(scalar, filter, ctx)? } else { tt.checkerboard(scalar, ctx)? };
    let texture = Texture { kind, to_uv, filter, wrap };
    Ok(TexturedParam { name: spec.name, texture: Arc::new(texture), values: Arc::new(values), rgb })
}

/// A scalar texture's map of its texels: `offset + scale × texel`.
#[derive(Clone, Copy)]
struct Scalar {
    scale: f64,
    offset: f64,
}

/// What a texture table describes: its kind, its per-texel values and, for a spectral image, its
/// texels' RGB.
type TextureParts = (TextureKind, TexelValues, Option<TexelRgb>);

/// The table `t` of a textured parameter (`v`, of `spec`), read with located messages.
struct TextureTable<'a> {
    at: &'a At<'a>,
    spec: &'a ParamSpec,
    v: &'a Spanned<Value>,
    t: &'a toml::Table,
}

impl<'a> TextureTable<'a> {
    /// An error at the parameter, naming it.
    fn err<T>(&self, msg: String) -> Result<T, InputError> {
        self.at.err(self.v.span(), format!("`{}`: {msg}", self.spec.name))
    }

    /// The string under `key`, if given.
    fn text(&self, key: &str) -> Result<Option<&'a str>, InputError> {
        match self.t.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(_) => self.err(format!("texture `{key}` must be a string")),
        }
    }

    /// The finite number under `key` (`default` when not given).
    fn number(&self, key: &str, default: f64) -> Result<f64, InputError> {
        match self.t.get(key) {
            None => Ok(default),
            Some(x) => match x.as_float().or_else(|| x.as_integer().map(|i| i as f64)) {
                Some(f) if f.is_finite() => Ok(f),
                _ => self.err(format!("texture `{key}` must be a finite number")),
            },
        }
    }

    /// The mode named under `key` (`parse` reads its names; `default` when not given).
    fn mode<T>(
        &self,
        key: &str,
        default: T,
        parse: fn(&str) -> Option<T>,
        names: &str,
    ) -> Result<T, InputError> {
        let Some(s) = self.text(key)? else { return Ok(default) };
        match parse(s) {
            Some(m) => Ok(m),
            None => self.err(format!("unknown texture {key} `{s}`")).map_err(|e| e.with_hint(names)),
        }
    }

    /// `texture = "FILE"`: the image, its MIP pyramid and its texels (scalars through `scalar`,
    /// else spectra by Jakob–Hanika upsampling).
    fn image(
        &self,
        scalar: Option<Scalar>,
        filter: FilterMode,
        ctx: &SpectrumContext,
    ) -> Result<TextureParts, InputError> {
        let (at, spec, v) = (self.at, self.spec, self.v);
        let Some(file) = self.text("texture")? else { unreachable!() };
        let raw = match self.t.get("raw") {
            None => scalar.is_some(),
            Some(Value::Boolean(b)) => *b,
            Some(_) => return self.err("texture `raw` must be true or false".into()),
        };
        let path = super::spectrum_spec::resolve(&ctx.base_dir, file);
        let fix = |e: InputError| {
            at.locate(v.span())(InputError { message: format!("`{}`: {}", spec.name, e.message), ..e })
        };
        let img = image_file::load(&path, raw).map_err(fix)?;
        let pyramid = Pyramid::new(img.width, img.height, filter == FilterMode::Trilinear);
        let (values, rgb) = match scalar {
            Some(Scalar { scale, offset }) => (TexelValues::scalars(&img, &pyramid, scale, offset), None),
            None => {
                let (v, rgb) = TexelValues::spectra(&img, &pyramid)
                    .map_err(|e| InputError { message: format!("texture `{file}`: {}", e.message), ..e })
                    .map_err(fix)?;
                (v, Some(rgb))
            }
        };
        Ok((TextureKind::Image { file: file.to_string(), pyramid }, values, rgb))
    }

    /// `checkerboard = { color0, color1 }` (Mitsuba 3's defaults 0.4 and 0.2): two texels.
    fn checkerboard(
        &self,
        scalar: Option<Scalar>,
        ctx: &mut SpectrumContext,
    ) -> Result<TextureParts, InputError> {
        if self.t.contains_key("raw") {
            return self.err("`raw` applies to image textures".into());
        }
        let Some(Value::Table(c)) = self.t.get("checkerboard") else {
            return self.err("`checkerboard` must be a table `{ color0 = …, color1 = … }`".into());
        };
        let colour = |key: &str, ctx: &mut SpectrumContext, default: f64| -> Result<Spectrum, InputError> {
            match c.get(key) {
                None => Ok(Spectrum::Constant(default)),
                Some(x) => spectrum(self.at, &Spanned::new(self.v.span(), x.clone()), ctx).map(|s| s.0),
            }
        };
        if let Some(k) = c.keys().find(|k| *k != "color0" && *k != "color1") {
            return self
                .err(format!("a checkerboard has no key `{k}`"))
                .map_err(|e| e.with_hint("use color0 and color1"));
        }
        // Mitsuba 3's defaults: color0 = 0.4, color1 = 0.2
        let (c0, c1) = (colour("color0", ctx, 0.4)?, colour("color1", ctx, 0.2)?);
        let values = match scalar {
            Some(Scalar { scale, offset }) => {
                let num = |s: &Spectrum| s.as_constant().map(|x| offset + scale * x);
                match (num(&c0), num(&c1)) {
                    (Some(a), Some(b)) => TexelValues::Scalars(vec![a, b]),
                    _ => {
                        return self
                            .err("a scalar checkerboard takes numbers for `color0` and `color1`".into());
                    }
                }
            }
            None => TexelValues::Spectra(vec![c0, c1]),
        };
        Ok((TextureKind::Checkerboard, values, None))
    }
}

/// `{ scale = [su, sv] | s, rotate = degrees, offset = [du, dv] }`: scale, then rotate, then
/// offset.
pub(super) fn uv_table(
    at: &At,
    span: std::ops::Range<usize>,
    v: &Value,
    what: &str,
) -> Result<UvTransform, InputError> {
    let Value::Table(t) = v else {
        return at.err(
            span,
            format!("{what} must be a table `{{ scale = [su, sv], rotate = deg, offset = [du, dv] }}`"),
        );
    };
    let num = |x: &Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
    let pair = |key: &str, default: f64| -> Result<[f64; 2], InputError> {
        match t.get(key) {
            None => Ok([default; 2]),
            Some(Value::Array(a)) if a.len() == 2 => match (num(&a[0]), num(&a[1])) {
                (Some(x), Some(y)) => Ok([x, y]),
                _ => at.err(span.clone(), format!("{what}: `{key}` needs two numbers")),
            },
            Some(x) if key == "scale" && num(x).is_some() => Ok([num(x).unwrap(); 2]),
            Some(_) => at.err(span.clone(), format!("{what}: `{key}` needs two numbers")),
        }
    };
    if let Some(k) = t.keys().find(|k| !["scale", "rotate", "offset"].contains(&k.as_str())) {
        return at
            .err(span, format!("{what} has no key `{k}`"))
            .map_err(|e: InputError| e.with_hint("use scale, rotate and offset"));
    }
    let s = pair("scale", 1.0)?;
    let o = pair("offset", 0.0)?;
    let r = match t.get("rotate") {
        None => 0.0,
        Some(x) => match num(x) {
            Some(r) => r,
            None => return at.err(span, format!("{what}: `rotate` must be degrees")),
        },
    };
    let m =
        UvTransform::scale(s[0], s[1]).then(UvTransform::rotate_deg(r)).then(UvTransform::offset(o[0], o[1]));
    if !m.is_valid() {
        return at.err(span, format!("{what} is singular or not finite"));
    }
    Ok(m)
}
