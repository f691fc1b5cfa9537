//! Mitsuba BSDFs → prism materials, through the BRDF registry.
//!
//! | Mitsuba | prism model | notes |
//! |---|---|---|
//! | `diffuse` (`reflectance`, default 0.5) | `lambert` (albedo) | |
//! | `roughconductor` | `cook-torrance`, `preset = mitsuba`, `fresnel = conductor` | `distribution` beckmann (default) / ggx; `alpha` (0.1) or `alpha_u` + `alpha_v` along Mitsuba's tangent frame; `material` (default `none`) mapped to prism's metal ids, or `eta` / `k` spectra (defaults 0 and 1); a uniform `specular_reflectance` is the lobe's `s` |
//! | `conductor` (smooth) | `smooth-conductor` (`metal`): its delta lobe, the exact conductor Fresnel | a point or directional light never reaches the viewer through a delta lobe: black (a note says so; the plan names the lobe) |
//! | `plastic` | `plastic` | the delta coating is invisible to point lights; the diffuse base shows |
//! | `roughplastic` | `roughplastic` | `distribution`, `alpha` (isotropic, as Mitsuba) |
//! | `twosided` | the nested BSDF with `twosided = true` | one nested BSDF (or two identical references) |
//!
//! `int_ior` / `ext_ior` take a number or one of Mitsuba's named media (`bk7`, `water`, …).
//! Mitsuba material names map to conventions §7: `Cu` → `Cu:mitsuba`, `Cu_palik` →
//! `Cu:palik`, `Ni_palik` → `Ni:palik`, `none` → η = 0 + 1i; their n, k are read as zero
//! outside the table, as Mitsuba reads its `.spd` files. Other Mitsuba presets are not bundled
//! (prism's `Au`, `Ag`, … are other measurements) and are an error.

use std::sync::Arc;

use super::build::Notes;
use super::props::Obj;
use super::spectra::{self, Role};
use super::textures::{self, Kind};
use super::xml::{Doc, Value};
use crate::brdf::{self, ParamValue};
use crate::error::{InputError, Location};
use crate::scene::Material;
use crate::spectrum::{ComplexIor, OutOfRange, Spectrum, Tabulated, metals};
use crate::texture::{MaterialTextures, TexturedParam};

/// Mitsuba's named indices of refraction (`include/mitsuba/render/ior.h`).
const IOR: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// Mitsuba's `diffuse` default: reflectance 0.5.
pub fn default_diffuse() -> Result<Material, InputError> {
    lambert("default diffuse".into(), 0.5)
}

/// A Lambertian material of constant albedo.
fn lambert(name: String, albedo: f64) -> Result<Material, InputError> {
    build(name, "lambert", vec![("albedo".into(), ParamValue::Spectrum(Spectrum::Constant(albedo)))])
}

/// A material from a registry row and its parameters.
fn build(name: String, model: &str, params: Vec<(String, ParamValue)>) -> Result<Material, InputError> {
    let info = brdf::lookup(model)?;
    let recipe = brdf::Recipe::new(info, params, Location::default())?;
    Ok(Material { name, recipe, ka: None, twosided: false, textures: None })
}

/// [`build`] with textured parameters (their entries in `params` hold the textures' means).
fn build_textured(
    name: String,
    model: &str,
    params: Vec<(String, ParamValue)>,
    textured: Vec<TexturedParam>,
) -> Result<Material, InputError> {
    let mut m = build(name, model, params.clone())?;
    if !textured.is_empty() {
        let resolved = brdf::Params::resolve(m.recipe.model, params)?;
        m.textures = Some(Arc::new(MaterialTextures::new(m.recipe.model, resolved, textured)?));
    }
    Ok(m)
}

/// Mitsuba's roughness floor for textured roughness texels.
const ALPHA: Kind = Kind::Scalar { min: MITSUBA_ALPHA_MIN };

/// A texture on `key` feeding prism's `param`: its mean joins `g`, the texture `tex`.
fn take_texture(
    o: &mut Obj,
    key: &str,
    param: &'static str,
    kind: Kind,
    g: &mut Vec<(String, ParamValue)>,
    tex: &mut Vec<TexturedParam>,
) -> Result<bool, InputError> {
    let Some(t) = textures::read(o, key, param, kind)? else { return Ok(false) };
    g.push((param.to_string(), t.mean_value()));
    tex.push(t);
    Ok(true)
}

/// The material of `<bsdf>` element `idx`.
pub fn material(
    doc: &Doc,
    idx: usize,
    notes: &mut Notes,
    tables: &mut Vec<String>,
) -> Result<Material, InputError> {
    let mut o = Obj::new(doc, idx);
    let name = o.node.id.clone().unwrap_or_else(|| format!("{} at line {}", o.plugin(), o.loc().line));
    if o.plugin() == "twosided" {
        return twosided(doc, o, name, notes, tables);
    }
    let mut tex = Vec::new();
    let (model, given) = match o.plugin() {
        "diffuse" => ("lambert", diffuse(&mut o, &mut tex)?),
        "roughconductor" => ("cook-torrance", rough_conductor(&mut o, notes, tables, &mut tex)?),
        "conductor" => {
            let ior = conductor_ior(&mut o, tables)?;
            let _ = specular_factor(&mut o)?;
            o.finish()?;
            notes.push(format!(
                "{}: a smooth conductor reflects as a mirror (a delta lobe): it shows area, mesh and environment lights \
                 along its mirror rays, but point and directional lights never reach the viewer through it (black under \
                 them, as in Mitsuba). Use roughconductor for a highlight",
                Obj::new(doc, idx).what()
            ));
            return build(name, "smooth-conductor", vec![("metal".into(), ParamValue::Metal(ior))]);
        }
        "plastic" => ("plastic", plastic(&mut o, false, notes, &mut tex)?),
        "roughplastic" => ("roughplastic", plastic(&mut o, true, notes, &mut tex)?),
        other => {
            return Err(o.err(format!("BSDF `{other}` is not supported")).with_hint(
                "prism reads diffuse, roughconductor, conductor, plastic, roughplastic and twosided",
            ));
        }
    };
    o.finish()?;
    let what = Obj::new(doc, idx).what();
    let mut m = build_textured(name, model, given, tex).map_err(|e| {
        let mut err = doc.nodes[idx].loc.err(format!("{what}: {}", e.message));
        err.hint = e.hint;
        err
    })?;
    m.recipe.origin = doc.nodes[idx].loc.location();
    Ok(m)
}

/// `twosided` (object `o`, named `name`): its one nested BSDF, reflecting on both sides.
fn twosided(
    doc: &Doc,
    mut o: Obj,
    name: String,
    notes: &mut Notes,
    tables: &mut Vec<String>,
) -> Result<Material, InputError> {
    let inner = o.children("bsdf");
    let b = match inner.as_slice() {
        [(_, b)] => *b,
        [(_, a), (_, b)] if a == b => *a,
        [] => return Err(o.err("needs a nested one-sided BSDF")),
        _ => return Err(o.err("two different BSDFs for the two sides are not supported")),
    };
    if doc.nodes[b].plugin == "twosided" {
        return Err(o.err("a twosided BSDF inside a twosided BSDF"));
    }
    o.finish()?;
    let mut m = material(doc, b, notes, tables)?;
    m.twosided = true;
    m.name = name;
    Ok(m)
}

/// `diffuse` → `lambert`'s parameters (`reflectance`, default 0.5; a texture joins `tex`).
fn diffuse(o: &mut Obj, tex: &mut Vec<TexturedParam>) -> Result<Vec<(String, ParamValue)>, InputError> {
    let key = if o.node.v1 && o.has("diffuse_reflectance") { "diffuse_reflectance" } else { "reflectance" };
    let mut g = Vec::new();
    if !take_texture(o, key, "albedo", Kind::Reflectance, &mut g, tex)? {
        let r = spectra::read(o, key, Role::Reflectance)?;
        let rho = r.map_or(Spectrum::Constant(0.5), |r| r.spectrum);
        g.push(("albedo".to_string(), ParamValue::Spectrum(rho)));
    }
    Ok(g)
}

/// `roughconductor` → `cook-torrance`'s parameters (module doc).
fn rough_conductor(
    o: &mut Obj,
    notes: &mut Notes,
    tables: &mut Vec<String>,
    tex: &mut Vec<TexturedParam>,
) -> Result<Vec<(String, ParamValue)>, InputError> {
    let mut g = vec![
        ("preset".to_string(), ParamValue::Text("mitsuba".into())),
        ("fresnel".to_string(), ParamValue::Text("conductor".into())),
    ];
    let d = o.choice("distribution", &["beckmann", "ggx"], "beckmann")?;
    g.push(("distribution".into(), ParamValue::Text(d.into())));
    let what = o.what();
    let textured = take_texture(o, "alpha", "alpha", ALPHA, &mut g, tex)?;
    let mut floor = |key: &str, a: Option<f64>| a.map(|a| mitsuba_alpha(a, &what, key, notes));
    let alpha = if textured { None } else { floor("alpha", spectra::read_scalar(o, "alpha")?) };
    let au = floor("alpha_u", spectra::read_scalar(o, "alpha_u")?);
    let av = floor("alpha_v", spectra::read_scalar(o, "alpha_v")?);
    match (alpha, au, av) {
        (_, None, None) if textured => {}
        (a, None, None) => g.push(("alpha".into(), ParamValue::Float(a.unwrap_or(0.1)))),
        (None, Some(u), Some(v)) => {
            g.push(("alpha_u".into(), ParamValue::Float(u)));
            g.push(("alpha_v".into(), ParamValue::Float(v)));
        }
        (Some(_), _, _) => {
            return Err(o.err("give either `alpha` or `alpha_u` + `alpha_v`, not both"));
        }
        _ if textured => {
            return Err(o.err("give either `alpha` or `alpha_u` + `alpha_v`, not both"));
        }
        _ => return Err(o.err("`alpha_u` and `alpha_v` must both be given")),
    }
    g.push(("metal".into(), ParamValue::Metal(conductor_ior(o, tables)?)));
    if let Some(s) = specular_factor(o)? {
        g.push(("s".into(), ParamValue::Float(s)));
    }
    o.ignore(&["sample_visible"]);
    Ok(g)
}

/// `plastic` or (`rough`) `roughplastic` → the parameters of prism's model of the same name.
fn plastic(
    o: &mut Obj,
    rough: bool,
    notes: &mut Notes,
    tex: &mut Vec<TexturedParam>,
) -> Result<Vec<(String, ParamValue)>, InputError> {
    let mut g = Vec::new();
    if rough {
        let d = o.choice("distribution", &["beckmann", "ggx"], "beckmann")?;
        g.push(("distribution".to_string(), ParamValue::Text(d.into())));
        if !take_texture(o, "alpha", "alpha", ALPHA, &mut g, tex)?
            && let Some(a) = spectra::read_scalar(o, "alpha")?
        {
            let a = mitsuba_alpha(a, &o.what(), "alpha", notes);
            g.push(("alpha".into(), ParamValue::Float(a)));
        }
        for aniso in ["alpha_u", "alpha_v"] {
            if let Some(p) = o.prop(aniso) {
                return Err(o.err_at(p, "Mitsuba's roughplastic is isotropic: use `alpha`"));
            }
        }
        o.ignore(&["sample_visible"]);
    }
    for (key, default) in [("int_ior", "polypropylene"), ("ext_ior", "air")] {
        g.push((key.to_string(), ParamValue::Float(ior(o, key, default)?)));
    }
    let key = "diffuse_reflectance";
    if !take_texture(o, key, key, Kind::Reflectance, &mut g, tex)?
        && let Some(r) = spectra::read(o, key, Role::Reflectance)?
    {
        g.push((key.into(), ParamValue::Spectrum(r.spectrum)));
    }
    if let Some(s) = specular_factor(o)? {
        g.push(("specular_reflectance".into(), ParamValue::Spectrum(Spectrum::Constant(s))));
    }
    g.push(("nonlinear".into(), ParamValue::Bool(o.bool("nonlinear", false)?)));
    Ok(g)
}

/// `specular_reflectance`: only a constant in [0, 1] (the lobe's weight) is supported.
fn specular_factor(o: &mut Obj) -> Result<Option<f64>, InputError> {
    let Some(r) = spectra::read(o, "specular_reflectance", Role::Reflectance)? else { return Ok(None) };
    match r.spectrum.as_constant() {
        Some(c) if (0.0..=1.0).contains(&c) => Ok(Some(c)),
        _ => Err(o.err(format!("specular_reflectance `{}`: only a constant in [0, 1] is supported", r.name))),
    }
}

/// A medium's index: a number, or one of Mitsuba's names.
fn ior(o: &mut Obj, key: &str, default: &str) -> Result<f64, InputError> {
    let by_name = |name: &str| IOR.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, v)| *v);
    let Some(p) = o.prop(key) else { return Ok(by_name(default).unwrap_or(1.0)) };
    match &p.value {
        Value::Float(v) => Ok(*v),
        Value::Int(i) => Ok(*i as f64),
        Value::Str(s) => by_name(s).ok_or_else(|| {
            let names: Vec<&str> = IOR.iter().map(|(n, _)| *n).collect();
            o.err_at(p, format!("unknown index of refraction `{s}`"))
                .with_hint(crate::error::did_you_mean(s, &names))
        }),
        _ => Err(o.err_at(p, format!("`{key}` must be a number or a medium name"))),
    }
}

/// Zero outside the table, as Mitsuba reads its `.spd` files.
fn zero_outside(s: &Spectrum) -> Spectrum {
    match s {
        Spectrum::Tabulated(t) => {
            match Tabulated::new(t.lambda().to_vec(), t.values().to_vec(), OutOfRange::Zero) {
                Ok(z) => Spectrum::tabulated(z),
                Err(_) => s.clone(),
            }
        }
        other => other.clone(),
    }
}

/// The conductor's η = n + ik: `material`, or `eta` / `k` (defaults 0 and 1: Mitsuba's
/// `none`, a perfect mirror).
fn conductor_ior(o: &mut Obj, tables: &mut Vec<String>) -> Result<Arc<ComplexIor>, InputError> {
    let material = o.string_opt("material")?;
    let eta = spectra::read(o, "eta", Role::Unbounded)?;
    let k = spectra::read(o, "k", Role::Unbounded)?;
    if let Some((name, loc)) = material {
        if eta.is_some() || k.is_some() {
            return Err(o.err("give either `material` or `eta`/`k`, not both (Mitsuba refuses both too)"));
        }
        let id = metals::mitsuba_id(name).map_err(|e| {
            let mut err = loc.err(format!("{}: {}", o.what(), e.message));
            err.hint = e.hint;
            err
        })?;
        if id == "none" {
            return Ok(metals::perfect_mirror());
        }
        let lib = metals::Library::new();
        let m = lib.metal(id).map_err(|e| loc.err(e.message))?;
        if !tables.iter().any(|t| t == id) {
            tables.push(id.to_string());
        }
        return Ok(Arc::new(ComplexIor {
            id: format!("{id} (Mitsuba `{name}`)"),
            n: zero_outside(&m.n),
            k: zero_outside(&m.k),
        }));
    }
    let n = eta.map_or(Spectrum::Constant(0.0), |r| r.spectrum);
    let kk = k.map_or(Spectrum::Constant(1.0), |r| r.spectrum);
    if n.min_visible() < 0.0 || kk.min_visible() < 0.0 {
        return Err(o.err("`eta` and `k` must be ≥ 0 over 360–830 nm"));
    }
    Ok(Arc::new(ComplexIor { id: "eta+ik".into(), n, k: kk }))
}

/// Mitsuba 3 holds every microfacet roughness at ≥ 10⁻⁴ (`MicrofacetDistribution::configure`,
/// `include/mitsuba/render/microfacet.h`); prism's models take any α > 0, so the reader applies
/// Mitsuba's floor itself, with a note, to render what Mitsuba renders.
pub const MITSUBA_ALPHA_MIN: f64 = 1e-4;

fn mitsuba_alpha(a: f64, what: &str, key: &str, notes: &mut Notes) -> f64 {
    if a.is_finite() && a < MITSUBA_ALPHA_MIN {
        notes.push(format!(
            "{what}: `{key}` = {a} is below Mitsuba's roughness floor; using {MITSUBA_ALPHA_MIN} as Mitsuba does"
        ));
        return MITSUBA_ALPHA_MIN;
    }
    a
}
