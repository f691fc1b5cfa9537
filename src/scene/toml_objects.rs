//! Materials (through the BRDF registry) and objects (shapes, transforms) of a TOML scene.

use std::collections::BTreeMap;

use glam::{DMat4, DVec3};
use toml::Spanned;

use super::spectrum_spec::SpectrumContext;
use super::toml_format::{ObjectToml, TransformToml, Value, loc};
use super::{Material, Object, ShadingMode, ShapeDesc};
use crate::brdf::{self, ParamKind, ParamSpec, ParamValue, Params};
use crate::error::{InputError, did_you_mean};

use super::toml_items::{At, spectrum};

const MATERIAL_KEYS: &[&str] = &["model", "ka", "twosided"];

pub(super) fn material(
    at: &At,
    name: &str,
    m: &Spanned<BTreeMap<String, Spanned<Value>>>,
    ctx: &mut SpectrumContext,
) -> Result<Material, InputError> {
    let t = m.get_ref();
    let Some(model) = t.get("model") else {
        return at.err(m.span(), format!("material `{name}` needs `model` (see `prism brdf list`)"));
    };
    let Value::String(model_id) = model.get_ref() else {
        return at.err(model.span(), "`model` must be a string");
    };
    let info = brdf::lookup(model_id).map_err(at.locate(model.span()))?;
    let mut given = Vec::new();
    let mut ka = None;
    let mut twosided = false;
    let mut textured = Vec::new();
    for (key, v) in t {
        match key.as_str() {
            "model" => {}
            "ka" => ka = Some(spectrum(at, v, ctx)?.0),
            "twosided" => match v.get_ref() {
                Value::Boolean(b) => twosided = *b,
                _ => return at.err(v.span(), "`twosided` must be true or false"),
            },
            _ => {
                let Some(spec) = info.params.iter().find(|p| p.name == key) else {
                    let mut names: Vec<&str> = info.params.iter().map(|p| p.name).collect();
                    names.extend_from_slice(MATERIAL_KEYS);
                    return Err(InputError::new(
                        loc(at.file, at.text, v.span()),
                        format!("model `{}` has no parameter `{key}`", info.id),
                    )
                    .with_hint(did_you_mean(key, &names)));
                };
                if super::toml_textures::is_texture(v.get_ref()) {
                    let tp = super::toml_textures::textured_param(at, spec, v, ctx)?;
                    given.push((key.clone(), tp.mean_value()));
                    textured.push(tp);
                    continue;
                }
                let value = param_value(at, spec, v, ctx)?;
                if !matches!(spec.kind, ParamKind::Metal(_)) {
                    // validate alone first so the error points at this value
                    Params::resolve(info, vec![(key.clone(), value.clone())]).map_err(at.locate(v.span()))?;
                } else {
                    brdf::metal_params::resolve_params(
                        info,
                        vec![(key.clone(), value.clone())],
                        &ctx.metals,
                        Some(&ctx.base_dir),
                    )
                    .map_err(|e| match e {
                        crate::error::Error::Input(ie) => at.locate(v.span())(ie),
                        other => InputError::msg(other.to_string()),
                    })?;
                }
                given.push((key.clone(), value));
            }
        }
    }
    let locate = |e: crate::error::Error| match e {
        crate::error::Error::Input(ie) => at.locate(m.span())(ie),
        other => InputError::msg(other.to_string()),
    };
    let params =
        brdf::metal_params::resolve_params(info, given, &ctx.metals, Some(&ctx.base_dir)).map_err(locate)?;
    let origin = loc(at.file, at.text, m.span());
    let recipe = brdf::Recipe::new(info, params, origin).map_err(at.locate(m.span()))?;
    let textures = if textured.is_empty() {
        None
    } else {
        let resolved = Params::resolve(info, recipe.params.clone()).map_err(at.locate(m.span()))?;
        let mt =
            crate::texture::MaterialTextures::new(info, resolved, textured).map_err(at.locate(m.span()))?;
        Some(std::sync::Arc::new(mt))
    };
    Ok(Material { name: name.to_string(), recipe, ka, twosided, textures })
}

fn param_value(
    at: &At,
    spec: &ParamSpec,
    v: &Spanned<Value>,
    ctx: &mut SpectrumContext,
) -> Result<ParamValue, InputError> {
    let key = spec.name;
    Ok(match (spec.kind, v.get_ref()) {
        (ParamKind::Float, Value::Integer(i)) => ParamValue::Float(*i as f64),
        (ParamKind::Float, Value::Float(f)) => {
            if !f.is_finite() {
                return at.err(v.span(), format!("`{key}` is {f}, not a finite number"));
            }
            ParamValue::Float(*f)
        }
        (ParamKind::Spectrum, _) => ParamValue::Spectrum(spectrum(at, v, ctx)?.0),
        (ParamKind::Bool, Value::Boolean(b)) => ParamValue::Bool(*b),
        // a string is the parameter's text form, read by the one text parser of the registry
        (
            ParamKind::Float | ParamKind::Choice(_) | ParamKind::Bool | ParamKind::Metal(_),
            Value::String(s),
        ) => ParamValue::parse(spec, s, &mut |t| ctx.parse_str(t).map(|(s, _)| s))
            .map_err(at.locate(v.span()))?,
        (kind, other) => {
            let want = match kind {
                ParamKind::Float => "a number",
                ParamKind::Spectrum => "a spectrum",
                ParamKind::Choice(_) => "a string",
                ParamKind::Bool => "true or false",
                ParamKind::Metal(_) => "a metal id string",
            };
            return at.err(v.span(), format!("`{key}` must be {want}, not a {}", other.type_str()));
        }
    })
}

pub(super) fn object(at: &At, o: &ObjectToml, materials: &[&str]) -> Result<Object, InputError> {
    let material = materials.iter().position(|m| *m == o.material.get_ref()).ok_or_else(|| {
        InputError::new(
            loc(at.file, at.text, o.material.span()),
            format!("unknown material `{}`", o.material.get_ref()),
        )
        .with_hint(did_you_mean(o.material.get_ref(), materials))
    })?;
    let kind = o.shape.get_ref().as_str();
    check_fields(at, o, kind)?;
    let shape = shape_desc(at, o, kind)?;
    let mut m = DMat4::IDENTITY;
    for step in o.transform.iter().flatten() {
        m = transform_step(at, step)? * m;
    }
    let shading = match &o.shading {
        Some(s) => Some(ShadingMode::parse(s.get_ref()).map_err(at.locate(s.span()))?),
        None => None,
    };
    let segments = match &o.segments {
        Some(n) if !matches!(shape, ShapeDesc::Sphere { .. }) => {
            return at.err(n.span(), "`segments` applies to spheres");
        }
        Some(n) => Some(segments(at, n)?),
        None => None,
    };
    Ok(Object {
        shape,
        transform: m,
        material,
        shading,
        segments,
        flip_normals: o.flip_normals.unwrap_or(false),
        uv_transform: match &o.uv_transform {
            Some(u) => super::toml_textures::uv_table(at, u.span(), u.get_ref(), "`uv_transform`")?,
            None => Default::default(),
        },
    })
}

/// The shape's name known and every geometric field present one that applies to it.
fn check_fields(at: &At, o: &ObjectToml, kind: &str) -> Result<(), InputError> {
    let allowed: &[&str] = match kind {
        "sphere" => &["center", "radius"],
        "plane" => &["point", "normal"],
        "rectangle" | "disk" | "cube" => &[],
        "mesh" => &["file", "normals"],
        other => {
            return Err(InputError::new(
                loc(at.file, at.text, o.shape.span()),
                format!("unknown shape `{other}`"),
            )
            .with_hint(did_you_mean(other, &["sphere", "plane", "rectangle", "disk", "cube", "mesh"])));
        }
    };
    let present = [
        ("center", o.center.as_ref().map(|s| s.span())),
        ("radius", o.radius.as_ref().map(|s| s.span())),
        ("point", o.point.as_ref().map(|s| s.span())),
        ("normal", o.normal.as_ref().map(|s| s.span())),
        ("file", o.file.as_ref().map(|s| s.span())),
        ("normals", o.normals.as_ref().map(|s| s.span())),
    ];
    for (field, span) in present {
        if let Some(span) = span
            && !allowed.contains(&field)
        {
            return at.err(span, format!("`{field}` does not apply to a {kind}"));
        }
    }
    Ok(())
}

/// The shape a (checked) object table describes.
fn shape_desc(at: &At, o: &ObjectToml, kind: &str) -> Result<ShapeDesc, InputError> {
    Ok(match kind {
        "sphere" => {
            let center = o.center.as_ref().map_or(Ok(DVec3::ZERO), |c| at.vec3(c, "center"))?;
            let Some(r) = &o.radius else { return at.err(o.shape.span(), "a sphere needs `radius`") };
            ShapeDesc::Sphere { center, radius: at.positive(r, "radius")? }
        }
        "plane" => {
            let point = o.point.as_ref().map_or(Ok(DVec3::ZERO), |c| at.vec3(c, "point"))?;
            let normal = o.normal.as_ref().map_or(Ok(DVec3::Y), |c| at.vec3(c, "normal"))?;
            if !(normal.length() > 0.0) {
                return at.err(o.normal.as_ref().unwrap().span(), "plane `normal` must be non-zero");
            }
            ShapeDesc::Plane { point, normal: normal.normalize() }
        }
        "rectangle" => ShapeDesc::Rectangle,
        "disk" => ShapeDesc::Disk,
        "cube" => ShapeDesc::Cube,
        _ => {
            let Some(f) = &o.file else {
                return at.err(o.shape.span(), "a mesh needs `file` (.obj or .ply)");
            };
            let base = std::path::Path::new(at.file).parent().unwrap_or(std::path::Path::new(""));
            let normals = match &o.normals {
                Some(n) => super::MeshNormals::parse(n.get_ref()).map_err(at.locate(n.span()))?,
                None => super::MeshNormals::File,
            };
            let path = super::spectrum_spec::resolve(base, f.get_ref());
            if !path.exists() {
                // said here, with the scene's line, rather than when the renderer loads meshes
                return at.err(f.span(), format!("mesh file `{}` not found", path.display()));
            }
            ShapeDesc::MeshFile { path, normals }
        }
    })
}

pub(super) fn segments(at: &At, n: &Spanned<i64>) -> Result<u32, InputError> {
    let v = *n.get_ref();
    if (3..=4096).contains(&v) {
        Ok(v as u32)
    } else {
        at.err(n.span(), format!("sphere segments must be in 3..=4096, found {v}"))
    }
}

pub(super) fn transform_step(at: &At, s: &Spanned<TransformToml>) -> Result<DMat4, InputError> {
    let t = s.get_ref();
    let n = [t.translate.is_some(), t.rotate.is_some(), t.scale.is_some(), t.matrix.is_some()]
        .iter()
        .filter(|b| **b)
        .count();
    if n != 1 {
        return at.err(
            s.span(),
            "each transform step has exactly one of `translate`, `rotate`, `scale`, `matrix`",
        );
    }
    let bad = |what: &str| at.err(s.span(), format!("transform `{what}` has a non-finite or invalid value"));
    let m = if let Some(v) = t.translate {
        DMat4::from_translation(DVec3::from_array(v))
    } else if let Some(r) = &t.rotate {
        let axis = DVec3::from_array(r.axis);
        if !(axis.length() > 0.0) || !r.angle.is_finite() {
            return bad("rotate");
        }
        DMat4::from_axis_angle(axis.normalize(), r.angle.to_radians())
    } else if let Some(v) = &t.scale {
        let num = |x: &Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
        let sv = match v {
            Value::Array(a) if a.len() == 3 => {
                a.iter().map(num).collect::<Option<Vec<f64>>>().map(|a| DVec3::new(a[0], a[1], a[2]))
            }
            other => num(other).map(DVec3::splat),
        };
        match sv {
            Some(sv) if sv.is_finite() && sv.x * sv.y * sv.z != 0.0 => DMat4::from_scale(sv),
            _ => return bad("scale"),
        }
    } else {
        let a = t.matrix.as_ref().unwrap();
        if a.len() != 16 || !a.iter().all(|x| x.is_finite()) {
            return at.err(s.span(), "`matrix` needs 16 finite numbers (row-major)");
        }
        let m = DMat4::from_cols_array(&std::array::from_fn(|i| a[(i % 4) * 4 + i / 4]));
        if m.determinant().abs() < 1e-300 {
            return at.err(s.span(), "`matrix` is singular");
        }
        m
    };
    if !m.is_finite() {
        return bad("step");
    }
    Ok(m)
}
