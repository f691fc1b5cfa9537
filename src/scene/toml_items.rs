//! Turning the parsed TOML items into scene values, with located errors.

use glam::DVec3;
use toml::Spanned;

use super::camera::{Camera, FovAxis, Projection};
use super::light::{Attenuation, Light, LightKind, LightUnit};
use super::spectrum_spec::{Role, SpectrumContext, pairs_to_spectrum, rgb_spectrum};
use super::toml_format::{AmbientToml, CameraToml, LightToml, RenderToml, SceneToml, Value, loc};
use super::{Ambient, Filter, RenderSettings, Scene, ShadingMode, SpectralMode};
use crate::colour::Observer;
use crate::error::{InputError, did_you_mean};
use crate::spectrum::{OutOfRange, Spectrum};

/// The text being parsed, for turning spans into locations.
pub(super) struct At<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl At<'_> {
    pub(super) fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        msg: impl Into<String>,
    ) -> Result<T, InputError> {
        Err(InputError::new(loc(self.file, self.text, span), msg))
    }

    /// Attach the location of `span` to an error that has none.
    pub(super) fn locate(&self, span: std::ops::Range<usize>) -> impl Fn(InputError) -> InputError + '_ {
        move |mut e: InputError| {
            if e.location.file.is_none() {
                e.location = loc(self.file, self.text, span.clone());
            }
            e
        }
    }

    pub(super) fn finite(&self, v: &Spanned<f64>, what: &str) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            self.err(v.span(), format!("`{what}` is {x}, not a finite number"))
        }
    }

    pub(super) fn vec3(&self, v: &Spanned<[f64; 3]>, what: &str) -> Result<DVec3, InputError> {
        let a = *v.get_ref();
        if a.iter().all(|x| x.is_finite()) {
            Ok(DVec3::from_array(a))
        } else {
            self.err(v.span(), format!("`{what}` = {a:?} has a non-finite component"))
        }
    }

    pub(super) fn positive(&self, v: &Spanned<f64>, what: &str) -> Result<f64, InputError> {
        let x = self.finite(v, what)?;
        if x > 0.0 { Ok(x) } else { self.err(v.span(), format!("`{what}` must be positive, found {x}")) }
    }
}

pub(super) fn build_scene(at: &At, doc: SceneToml, ctx: &mut SpectrumContext) -> Result<Scene, InputError> {
    let camera = camera(at, &doc.camera)?;
    let settings = match &doc.render {
        Some(r) => settings(at, r.get_ref())?,
        None => RenderSettings::default(),
    };
    let ambient = match &doc.ambient {
        Some(a) => Some(ambient(at, a, ctx)?),
        None => None,
    };
    let mut lights = Vec::new();
    for l in &doc.lights {
        lights.push(light(at, l, ctx)?);
    }
    let mut names = Vec::new();
    let mut materials = Vec::new();
    for (name, m) in &doc.materials {
        materials.push(super::toml_objects::material(at, name, m, ctx)?);
        names.push(name.as_str());
    }
    let mut objects = Vec::new();
    for o in &doc.objects {
        objects.push(super::toml_objects::object(at, o.get_ref(), &names)?);
    }
    Ok(Scene {
        source: at.file.to_string(),
        camera,
        settings,
        lights,
        ambient,
        materials,
        objects,
        tables_loaded: ctx.tables_loaded(),
        warnings: std::mem::take(&mut ctx.warnings),
    })
}

fn camera(at: &At, c: &Spanned<CameraToml>) -> Result<Camera, InputError> {
    let t = c.get_ref();
    let [w, h] = *t.resolution.get_ref();
    if !(1..=1 << 16).contains(&w) || !(1..=1 << 16).contains(&h) {
        return at.err(
            t.resolution.span(),
            format!("resolution {w}×{h} must be positive and at most 65536 per side"),
        );
    }
    let kind = t.kind.as_ref().map_or("perspective", |k| k.get_ref().as_str());
    let projection = match kind {
        "perspective" => {
            if let Some(v) = &t.view_width {
                return at.err(v.span(), "`view_width` is for orthographic cameras");
            }
            let fov = t.fov.as_ref().map_or(Ok(40.0), |f| at.finite(f, "fov"))?;
            let axis = match &t.fov_axis {
                Some(a) => FovAxis::parse(a.get_ref()).map_err(at.locate(a.span()))?,
                None => FovAxis::X,
            };
            Projection::Perspective { fov_deg: fov, axis }
        }
        "orthographic" => {
            if let Some(f) = &t.fov {
                return at.err(f.span(), "`fov` is for perspective cameras (orthographic uses `view_width`)");
            }
            let w = match &t.view_width {
                Some(v) => at.positive(v, "view_width")?,
                None => return at.err(c.span(), "an orthographic camera needs `view_width` (world units)"),
            };
            Projection::Orthographic { width: w }
        }
        other => {
            let span = t.kind.as_ref().unwrap().span();
            return Err(InputError::new(
                loc(at.file, at.text, span),
                format!("unknown camera type `{other}`"),
            )
            .with_hint(did_you_mean(other, &["perspective", "orthographic"])));
        }
    };
    let up = t.up.as_ref().map_or(Ok(DVec3::Y), |u| at.vec3(u, "up"))?;
    Camera::look_at(
        at.vec3(&t.position, "position")?,
        at.vec3(&t.look_at, "look_at")?,
        up,
        projection,
        w as u32,
        h as u32,
    )
    .map_err(at.locate(c.span()))
}

fn settings(at: &At, r: &RenderToml) -> Result<RenderSettings, InputError> {
    let mut s = RenderSettings::default();
    if let Some(spp) = &r.spp {
        let v = *spp.get_ref();
        if !(1..=1 << 20).contains(&v) {
            return at.err(spp.span(), format!("spp must be in 1..=1048576, found {v}"));
        }
        s.spp = v as u32;
    }
    if let Some(f) = &r.filter {
        s.filter = match f.get_ref().as_str() {
            "box" => Filter::Box,
            "gaussian" => Filter::Gaussian,
            other => {
                return Err(InputError::new(
                    loc(at.file, at.text, f.span()),
                    format!("unknown filter `{other}`"),
                )
                .with_hint("use box or gaussian"));
            }
        };
    }
    if let Some(m) = &r.spectral {
        s.spectral = SpectralMode::parse(m.get_ref()).map_err(at.locate(m.span()))?;
    }
    if let Some(m) = &r.shading {
        s.shading = ShadingMode::parse(m.get_ref()).map_err(at.locate(m.span()))?;
    }
    if let Some(g) = &r.gouraud_shadows {
        s.gouraud_shadows = match g.get_ref().as_str() {
            "vertex" => super::GouraudShadows::Vertex,
            "pixel" => super::GouraudShadows::Pixel,
            other => {
                return Err(InputError::new(
                    loc(at.file, at.text, g.span()),
                    format!("unknown gouraud_shadows `{other}`"),
                )
                .with_hint("use vertex or pixel"));
            }
        };
    }
    if let Some(n) = &r.sphere_segments {
        s.sphere_segments = super::toml_objects::segments(at, n)?;
    }
    if let Some(b) = r.shadows {
        s.shadows = b;
    }
    if let Some(b) = r.terminator_offset {
        s.terminator_offset = b;
    }
    if let Some(seed) = &r.seed {
        let v = *seed.get_ref();
        if v < 0 {
            return at.err(seed.span(), format!("seed must be ≥ 0, found {v}"));
        }
        s.seed = v as u64;
    }
    if let Some(o) = &r.observer {
        s.observer = Observer::parse(o.get_ref()).map_err(at.locate(o.span()))?;
    }
    if let Some(b) = &r.texture_budget_mib {
        let v = *b.get_ref();
        if !(v.is_finite() && v >= 0.0) {
            return at.err(b.span(), format!("texture_budget_mib must be a number ≥ 0, found {v}"));
        }
        s.texture_budget_bytes = (v * 1024.0 * 1024.0).round() as u64;
    }
    Ok(s)
}

/// A spectrum written in TOML: number, string (see `spectrum_spec`), or a table; an RGB table
/// is read as a reflectance.
pub(super) fn spectrum(
    at: &At,
    v: &Spanned<Value>,
    ctx: &mut SpectrumContext,
) -> Result<(Spectrum, String), InputError> {
    spectrum_as(at, v, ctx, Role::Reflectance)
}

/// A spectrum whose RGB form (if any) is read for `role`.
pub(super) fn spectrum_as(
    at: &At,
    v: &Spanned<Value>,
    ctx: &mut SpectrumContext,
    role: Role,
) -> Result<(Spectrum, String), InputError> {
    let fix = at.locate(v.span());
    match v.get_ref() {
        Value::Integer(i) => Ok((Spectrum::Constant(*i as f64), i.to_string())),
        Value::Float(f) if f.is_finite() => Ok((Spectrum::Constant(*f), f.to_string())),
        Value::Float(f) => at.err(v.span(), format!("spectrum value {f} is not finite")),
        Value::String(s) => ctx.parse_str(s).map_err(fix),
        Value::Table(t) => {
            let keys: Vec<&str> = t.keys().map(String::as_str).collect();
            match keys.as_slice() {
                ["blackbody"] => {
                    let k =
                        t["blackbody"].as_float().or_else(|| t["blackbody"].as_integer().map(|i| i as f64));
                    match k {
                        Some(k) => super::spectrum_spec::blackbody(k)
                            .map(|s| (s, format!("blackbody:{k}")))
                            .map_err(fix),
                        None => at.err(v.span(), "`blackbody` must be a temperature in kelvin"),
                    }
                }
                ["rgb"] => {
                    let rgb = t["rgb"].as_array().and_then(|a| {
                        let n: Vec<f64> =
                            a.iter().filter_map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64))).collect();
                        (a.len() == 3 && n.len() == 3).then(|| [n[0], n[1], n[2]])
                    });
                    match rgb {
                        Some(rgb) => rgb_spectrum(rgb, role).map(|s| (s, format!("rgb{rgb:?}"))).map_err(fix),
                        None => at.err(v.span(), "`rgb` must be three numbers (linear sRGB)"),
                    }
                }
                ["pairs"] => {
                    let pairs = t["pairs"].as_array().and_then(|a| {
                        a.iter()
                            .map(|p| {
                                let p = p.as_array()?;
                                let n = |x: &Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
                                (p.len() == 2).then(|| Some((n(&p[0])?, n(&p[1])?)))?
                            })
                            .collect::<Option<Vec<_>>>()
                    });
                    match pairs {
                        Some(p) if p.iter().all(|(a, b)| a.is_finite() && b.is_finite()) => {
                            pairs_to_spectrum(&p, OutOfRange::Clamp)
                                .map(|s| (s, "inline".into()))
                                .map_err(fix)
                        }
                        _ => at
                            .err(v.span(), "`pairs` must be an array of [wavelength_nm, value] number pairs"),
                    }
                }
                _ if t.contains_key("file") && keys.iter().all(|k| *k == "file" || *k == "column") => {
                    let file = t["file"].as_str().unwrap_or_default();
                    let col = t.get("column").and_then(Value::as_str);
                    ctx.load_file(file, col).map(|s| (s, file.to_string())).map_err(fix)
                }
                _ => at.err(
                    v.span(),
                    format!(
                        "a spectrum table takes `rgb`, `blackbody`, `pairs` or `file` (+ `column`), found {keys:?}"
                    ),
                ),
            }
        }
        other => at.err(
            v.span(),
            format!("a spectrum must be a number, string or table, not a {}", other.type_str()),
        ),
    }
}

fn ambient(at: &At, a: &Spanned<AmbientToml>, ctx: &mut SpectrumContext) -> Result<Ambient, InputError> {
    let t = a.get_ref();
    let (s, name) = match &t.spectrum {
        Some(v) => spectrum_as(at, v, ctx, Role::Illuminant)?,
        None => (crate::spectrum::data::illuminant_spectrum("D65")?, "D65".to_string()),
    };
    let radiance = match (&t.radiance_scale, &t.luminous_scale) {
        (Some(r), None) => s.scaled(at.finite(r, "radiance_scale")?.max(0.0)),
        (None, Some(l)) => {
            let y = super::light::luminance(&s);
            if !(y > 0.0) {
                return at.err(a.span(), format!("ambient spectrum `{name}` has zero luminance"));
            }
            s.scaled(at.finite(l, "luminous_scale")?.max(0.0) / y)
        }
        _ => {
            return at.err(a.span(), "`[ambient]` takes exactly one of `radiance_scale` or `luminous_scale`");
        }
    };
    Ok(Ambient { radiance })
}

fn light(at: &At, l: &Spanned<LightToml>, ctx: &mut SpectrumContext) -> Result<Light, InputError> {
    let t = l.get_ref();
    let (s, name) = match &t.spectrum {
        Some(v) => spectrum_as(at, v, ctx, Role::Illuminant)?,
        None => (crate::spectrum::data::illuminant_spectrum("D65")?, "D65".to_string()),
    };
    if t.kind.get_ref() == "envmap" {
        return super::toml_emitters::envmap(at, l, &s, &name);
    }
    if let (Some(f), "point" | "directional" | "environment") = (&t.file, t.kind.get_ref().as_str()) {
        return at.err(
            f.span(),
            "`file` is for area lights (`shape = \"mesh\"`) and environment maps (`type = \"envmap\"`)",
        );
    }
    let unit = light_unit(at, l)?;
    if matches!(t.kind.get_ref().as_str(), "area" | "environment") {
        return super::toml_emitters::light(at, l, &name, &s, unit);
    }
    super::toml_emitters::reject_area_fields(at, t)?;
    let kind = point_or_directional(at, l)?;
    let attenuation = match &t.attenuation {
        None => Attenuation::InverseSquare,
        Some(a) => attenuation(at, a)?,
    };
    if let (LightKind::Directional { .. }, Some(a)) = (kind, &t.attenuation) {
        return at.err(a.span(), "a directional light has no distance fall-off (remove `attenuation`)");
    }
    let light = Light::new(kind, &name, &s, unit, attenuation).map_err(at.locate(l.span()))?;
    match &t.radius_m {
        None => Ok(light),
        Some(r) => {
            if matches!(kind, LightKind::Directional { .. }) {
                return at.err(r.span(), "`radius_m` is for point lights");
            }
            light.with_radius(*r.get_ref()).map_err(at.locate(r.span()))
        }
    }
}

/// A light's strength: exactly one of its unit keys, finite and ≥ 0.
fn light_unit(at: &At, l: &Spanned<LightToml>) -> Result<LightUnit, InputError> {
    let t = l.get_ref();
    let units: Vec<(&str, &Spanned<f64>)> = [
        ("intensity_scale", &t.intensity_scale),
        ("power_w", &t.power_w),
        ("luminous_scale", &t.luminous_scale),
        ("irradiance_scale", &t.irradiance_scale),
        ("radiance_scale", &t.radiance_scale),
    ]
    .into_iter()
    .filter_map(|(n, v)| v.as_ref().map(|v| (n, v)))
    .collect();
    let [(unit_name, value)] = units.as_slice() else {
        return at.err(l.span(), "a light takes exactly one of `intensity_scale`, `power_w`, `luminous_scale` (point), `irradiance_scale`, `luminous_scale` (directional) or `radiance_scale`, `power_w`, `luminous_scale` (area, environment)");
    };
    let v = at.finite(value, unit_name)?;
    if v < 0.0 {
        return at.err(value.span(), format!("`{unit_name}` must be ≥ 0, found {v}"));
    }
    Ok(match *unit_name {
        "intensity_scale" => LightUnit::IntensityScale(v),
        "power_w" => LightUnit::PowerW(v),
        "luminous_scale" => LightUnit::LuminousScale(v),
        "radiance_scale" => LightUnit::RadianceScale(v),
        _ => LightUnit::IrradianceScale(v),
    })
}

/// Where a point or a directional light is (`type` neither: an error).
fn point_or_directional(at: &At, l: &Spanned<LightToml>) -> Result<LightKind, InputError> {
    let t = l.get_ref();
    Ok(match t.kind.get_ref().as_str() {
        "point" => {
            if let Some(d) = &t.direction {
                return at.err(d.span(), "`direction` is for directional lights");
            }
            let Some(p) = &t.position else { return at.err(l.span(), "a point light needs `position`") };
            LightKind::Point { position: at.vec3(p, "position")? }
        }
        "directional" => {
            if let Some(p) = &t.position {
                return at.err(p.span(), "`position` is for point lights");
            }
            let Some(d) = &t.direction else {
                return at.err(l.span(), "a directional light needs `direction`");
            };
            LightKind::Directional { direction: at.vec3(d, "direction")? }
        }
        other => {
            return Err(InputError::new(
                loc(at.file, at.text, t.kind.span()),
                format!("unknown light type `{other}`"),
            )
            .with_hint(did_you_mean(other, &["point", "directional", "area", "environment", "envmap"])));
        }
    })
}

fn attenuation(at: &At, a: &Spanned<Value>) -> Result<Attenuation, InputError> {
    match a.get_ref() {
        Value::String(s) if s == "inverse-square" => Ok(Attenuation::InverseSquare),
        Value::String(s) if s == "none" => Ok(Attenuation::None),
        Value::Table(t)
            if t.contains_key("quadratic") && t.keys().all(|k| k == "quadratic" || k == "clamp") =>
        {
            let coeffs: Option<Vec<f64>> = t["quadratic"].as_array().map(|a| {
                a.iter().filter_map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64))).collect()
            });
            let clamp = t.get("clamp").map(|c| c.as_bool());
            match (coeffs.as_deref(), clamp) {
                (Some([a0, b, c]), None | Some(Some(_))) => {
                    Attenuation::quadratic(*a0, *b, *c, clamp.flatten().unwrap_or(false))
                        .map_err(at.locate(a.span()))
                }
                _ => at.err(a.span(), "quadratic attenuation is `{ quadratic = [a, b, c], clamp = false }`"),
            }
        }
        Value::String(s) => {
            Err(InputError::new(loc(at.file, at.text, a.span()), format!("unknown attenuation `{s}`"))
                .with_hint(did_you_mean(s, &["inverse-square", "none"]) + " or { quadratic = [a, b, c] }"))
        }
        _ => at.err(
            a.span(),
            "attenuation is \"inverse-square\", \"none\" or { quadratic = [a, b, c], clamp = false }",
        ),
    }
}
