//! `prism brdf list | eval | plot`: the model registry from the command line.
//!
//! * `list [--model ID] [--json]`: every model, its parameters (kind, default, unit, range),
//!   citation, declared terms, and whether it claims reciprocity and energy conservation with
//!   its default parameters.
//! * `eval --model ID [--set KEY=VALUE]... [--metal ID] --wi θ,φ --wo θ,φ --wavelength NM|A:B:STEP [--json]`:
//!   f_r in sr⁻¹, no cosine (conventions §3); angles in degrees, φ from the tangent (x) axis.
//!   JSON: `{"model", "value", "wavelength_nm", "specular_delta"}`; `specular_delta` is the
//!   reflectance ρ_s(θ_i, λ) of the model's mirror delta lobe (`L_o = ρ_s · L_i` along the mirror
//!   direction; no finite f_r, so not part of `value`), or null for models without one.
//! * `plot --model ID [--set ...] [--metal ID] --theta-i DEG [--wavelengths 450,550,650] -o F.svg`:
//!   a polar plot of f_r cosθ_o in the plane of incidence, one curve per wavelength (the style of
//!   the He et al. 1991 figures): light from the left at θ_i, the mirror direction on the right.
//!   A model's delta lobe is drawn as a spike per wavelength along the mirror direction, its
//!   length ρ_s × the outer radius (a perfect mirror reaches the outer arc).
//!
//! `--set` values follow the parameter's kind: numbers; spectra as a number, `λ:v, λ:v` pairs,
//! an illuminant id, `blackbody:T` or a `.csv`/`.spd` file; names; `true`/`false`; metals by id
//! or file. Bad values exit 2 with one line naming the flag and the parameter.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::{Args, Subcommand};
use serde_json::json;

use prism::brdf::{
    Brdf, ModelInfo, ParamKind, ParamSpec, ParamValue, direction_deg, lookup, metal_params, models,
};
use prism::error::{Error, InputError};
use prism::report::svg::{PolarPlot, Ray, Series};
use prism::report::wavelength_colour;
use prism::scene::spectrum_spec::SpectrumContext;
use prism::spectrum::metals::Library;

#[derive(Args, Debug)]
pub struct BrdfArgs {
    #[command(subcommand)]
    pub command: BrdfCommand,
}

#[derive(Subcommand, Debug)]
pub enum BrdfCommand {
    /// Every model: parameters (defaults, units, ranges), citation, reciprocity and energy claims.
    List(ListArgs),
    /// f_r(ω_i, ω_o, λ) of one model, in sr⁻¹ (no cosine).
    Eval(EvalArgs),
    /// Polar plot (SVG) of f_r cosθ_o in the plane of incidence, one curve per wavelength.
    Plot(PlotArgs),
}

#[derive(Args, Debug)]
pub struct ListArgs {
    /// Only this model.
    #[arg(long)]
    pub model: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ModelArgs {
    /// Model id (see `prism brdf list`).
    #[arg(long)]
    pub model: String,
    /// A parameter as KEY=VALUE (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The conductor by metal id (Cu, Cu:palik, Ni, Au, ...) or n,k file, for models with a metal parameter.
    #[arg(long, value_name = "ID")]
    pub metal: Option<String>,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Direction to the light: THETA,PHI in degrees (θ from the normal, φ from the tangent).
    #[arg(long, value_name = "THETA,PHI", value_parser = parse_direction, allow_hyphen_values = true)]
    pub wi: (f64, f64),
    /// Direction to the viewer: THETA,PHI in degrees.
    #[arg(long, value_name = "THETA,PHI", value_parser = parse_direction, allow_hyphen_values = true)]
    pub wo: (f64, f64),
    /// Wavelength in nm, or a range START:END:STEP (e.g. 380:780:10) for a table.
    #[arg(long, value_name = "NM|START:END:STEP", value_parser = super::wavelengths::parse, allow_hyphen_values = true)]
    pub wavelength: super::wavelengths::WavelengthSpec,
    /// Print {"model", "value", "wavelength_nm", "specular_delta"} (an array of them for a range).
    #[arg(long)]
    pub json: bool,
}

/// Wavelengths given as a comma list.
#[derive(Clone, Debug)]
pub struct Wavelengths(pub Vec<f64>);

#[derive(Args, Debug)]
pub struct PlotArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Angle of incidence in degrees, [0, 90).
    #[arg(long = "theta-i", value_name = "DEG", value_parser = parse_theta_i, allow_hyphen_values = true)]
    pub theta_i: f64,
    /// One curve per wavelength (nm), comma-separated.
    #[arg(long, value_name = "NM,NM,...", default_value = "450,550,650", value_parser = parse_wavelengths)]
    pub wavelengths: Wavelengths,
    /// Output SVG file (written to a temporary file and renamed).
    #[arg(short = 'o', long = "output", value_name = "FILE.svg")]
    pub output: PathBuf,
}

fn finite(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{}` is not a finite number", s.trim()))
}

fn parse_direction(s: &str) -> Result<(f64, f64), String> {
    let (t, p) = s.split_once(',').ok_or_else(|| format!("`{s}` is not THETA,PHI (degrees, e.g. 30,0)"))?;
    let (t, p) = (finite(t)?, finite(p)?);
    if !(0.0..=180.0).contains(&t) {
        return Err(format!("θ = {t}° is outside [0, 180]"));
    }
    Ok((t, p))
}

fn parse_wavelength(s: &str) -> Result<f64, String> {
    let l = finite(s)?;
    if l <= 0.0 {
        return Err(format!("wavelength {l} nm must be positive"));
    }
    Ok(l)
}

fn parse_theta_i(s: &str) -> Result<f64, String> {
    let t = finite(s)?;
    if !(0.0..90.0).contains(&t) {
        return Err(format!("θ_i = {t}° is outside [0, 90)"));
    }
    Ok(t)
}

fn parse_wavelengths(s: &str) -> Result<Wavelengths, String> {
    let v = s.split(',').map(parse_wavelength).collect::<Result<Vec<_>, _>>()?;
    if v.is_empty() || v.len() > 16 {
        return Err(format!("give 1 to 16 wavelengths, not {}", v.len()));
    }
    Ok(Wavelengths(v))
}

pub fn run(a: BrdfArgs) -> Result<(), Error> {
    match a.command {
        BrdfCommand::List(l) => list(l),
        BrdfCommand::Eval(e) => eval(e),
        BrdfCommand::Plot(p) => plot(p),
    }
}

fn at(flag: &str, e: InputError) -> Error {
    Error::Input(e.in_file(flag))
}

/// Validate `--model`, `--set` and `--metal` and build the model.
fn build(m: &ModelArgs) -> Result<(&'static ModelInfo, Arc<dyn Brdf>), Error> {
    let info = lookup(&m.model).map_err(|e| at("--model", e))?;
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let mut ctx = SpectrumContext::new(cwd.clone());
    let mut given: Vec<(String, ParamValue)> = Vec::new();
    for s in &m.set {
        let Some((k, v)) = s.split_once('=') else {
            return Err(at(
                "--set",
                InputError::msg(format!("`{s}` is not KEY=VALUE")).with_hint("e.g. --set alpha=100"),
            ));
        };
        let (k, v) = (k.trim(), v.trim());
        let value = match info.params.iter().find(|p| p.name == k) {
            Some(spec) => ParamValue::parse(spec, v, &mut |t| ctx.parse_str(t).map(|(s, _)| s))
                .map_err(|e| at("--set", e))?,
            // unknown names are reported by the registry, with a "did you mean"
            None => ParamValue::Text(v.to_string()),
        };
        given.push((k.to_string(), value));
    }
    let lib = Library::new();
    if let Some(id) = &m.metal {
        let Some(spec) = info.params.iter().find(|p| matches!(p.kind, ParamKind::Metal(_))) else {
            let with: Vec<&str> = models()
                .iter()
                .filter(|i| i.params.iter().any(|p| matches!(p.kind, ParamKind::Metal(_))))
                .map(|i| i.id)
                .collect();
            return Err(at(
                "--metal",
                InputError::msg(format!("model `{}` has no metal parameter", info.id))
                    .with_hint(format!("models with one: {}", with.join(", "))),
            ));
        };
        if given.iter().any(|(k, _)| k == spec.name) {
            return Err(at(
                "--metal",
                InputError::msg(format!("the metal is given twice (--metal and --set {}=)", spec.name)),
            ));
        }
        let metal = lib.resolve(id, Some(&cwd)).map_err(|e| match e {
            Error::Input(ie) => at("--metal", ie),
            other => other,
        })?;
        given.push((spec.name.to_string(), ParamValue::Metal(metal)));
    }
    let b = metal_params::instantiate(info, given, &lib, Some(&cwd)).map_err(|e| match e {
        Error::Input(ie) => at("--set", ie),
        other => other,
    })?;
    Ok((info, b))
}

fn eval(a: EvalArgs) -> Result<(), Error> {
    let (info, b) = build(&a.model)?;
    let (wi, wo) = (direction_deg(a.wi.0, a.wi.1), direction_deg(a.wo.0, a.wo.1));
    let mut rows = Vec::with_capacity(a.wavelength.nm.len());
    for &l in &a.wavelength.nm {
        let v = b.eval_one(wi, wo, l as f32) as f64;
        if !v.is_finite() {
            return Err(Error::Internal(format!("{} returned {v} at {l} nm", info.id)));
        }
        let spec = b.specular_delta().map(|s| s.eval(wi.z.clamp(0.0, 1.0) as f64, l));
        rows.push((l, v, spec));
    }
    let row_json = |&(l, v, spec): &(f64, f64, Option<f64>)| json!({ "model": info.id, "value": v, "wavelength_nm": l, "specular_delta": spec });
    if a.wavelength.range {
        if a.json {
            let arr: Vec<_> = rows.iter().map(row_json).collect();
            super::out(&format!("{}\n", serde_json::Value::Array(arr)));
        } else {
            let mut s = format!(
                "# {}: f_r in sr^-1 (wi θ={}° φ={}°, wo θ={}° φ={}°)\nwavelength_nm  f_r",
                info.id, a.wi.0, a.wi.1, a.wo.0, a.wo.1
            );
            s += if b.specular_delta().is_some() { "  rho_s\n" } else { "\n" };
            for (l, v, spec) in &rows {
                s += &format!("{l:<14} {v:.12e}");
                s += &spec.map(|r| format!("  {r:.12e}\n")).unwrap_or_else(|| "\n".into());
            }
            super::out(&s);
        }
        return Ok(());
    }
    let (l, v, spec) = rows[0];
    if a.json {
        super::out(&format!("{}\n", row_json(&rows[0])));
    } else {
        super::out(&format!(
            "{}: f_r = {v} sr^-1 at {l} nm (wi θ={}° φ={}°, wo θ={}° φ={}°)\n",
            info.id, a.wi.0, a.wi.1, a.wo.0, a.wo.1
        ));
        if let Some(r) = spec {
            super::out(&format!(
                "  plus a specular delta lobe along the mirror direction: rho_s = {r} (L_o = rho_s L_i; not in f_r)\n"
            ));
        }
    }
    Ok(())
}

fn kind_name(k: ParamKind) -> String {
    match k {
        ParamKind::Float => "number".into(),
        ParamKind::Spectrum => "spectrum".into(),
        ParamKind::Choice(o) => format!("one of {}", o.join("|")),
        ParamKind::Bool => "bool".into(),
        ParamKind::Metal(_) => "metal".into(),
    }
}

fn list(a: ListArgs) -> Result<(), Error> {
    let chosen: Vec<&ModelInfo> = match &a.model {
        Some(id) => vec![lookup(id).map_err(|e| at("--model", e))?],
        None => models().iter().collect(),
    };
    let lib = Library::new();
    let mut rows = Vec::new();
    let mut text = String::new();
    for info in chosen {
        let b = metal_params::instantiate(info, Vec::new(), &lib, None)?;
        let mut terms: Vec<String> = b
            .terms()
            .iter()
            .map(|t| format!("{}{}", t.name, if t.is_lambda_inside() { " (λ inside)" } else { "" }))
            .collect();
        let delta = b.specular_delta().map(|d| d.describe());
        if let Some(d) = &delta {
            terms.push(format!("specular delta lobe [{d}]"));
        }
        let range = |p: &ParamSpec| match p.kind {
            ParamKind::Float | ParamKind::Spectrum => Some(p.range),
            _ => None,
        };
        let jnum = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
        rows.push(json!({
            "id": info.id,
            "name": info.name,
            "citation": info.citation,
            "summary": info.summary,
            "reciprocal": b.is_reciprocal(),
            "claims_energy_conservation": b.claims_energy_conservation(),
            "terms": terms,
            "specular_delta": delta,
            "params": info.params.iter().map(|p| json!({
                "name": p.name,
                "kind": kind_name(p.kind),
                "default": p.default_text(),
                "unit": p.unit,
                "range": range(p).map(|(lo, hi)| json!([jnum(lo), jnum(hi)])),
                "range_open_low": range(p).map(|_| p.open_low),
                "doc": p.doc,
            })).collect::<Vec<_>>(),
        }));
        let yes = |b: bool| if b { "yes" } else { "no" };
        text += &format!("{} ({})\n  {}\n  {}\n", info.id, info.name, info.summary, info.citation);
        text += &format!(
            "  with defaults: reciprocal {}, claims energy conservation {}; terms: {}\n",
            yes(b.is_reciprocal()),
            yes(b.claims_energy_conservation()),
            terms.join(", ")
        );
        for p in info.params {
            let r = range(p).map(|_| format!(" {}", p.range_text())).unwrap_or_default();
            let unit =
                if p.unit.is_empty() || p.unit == "1" { String::new() } else { format!(" {}", p.unit) };
            text += &format!(
                "    {:<22} {:<10} default {}{unit}{r}\n        {}\n",
                p.name,
                kind_name(p.kind),
                p.default_text(),
                p.doc
            );
        }
        text += "\n";
    }
    if a.json {
        super::out(&format!("{}\n", serde_json::to_string_pretty(&rows).expect("json")));
    } else {
        super::out(&text);
    }
    Ok(())
}

/// Outgoing angles of the plot, signed from the normal (+: the mirror side): 0.1° steps, and
/// 0.005° steps within ±3° of the mirror direction so narrow lobes are drawn.
fn plot_angles(theta_i: f64) -> Vec<f64> {
    let mut v: Vec<f64> = (0..=1798).map(|i| -89.9 + 0.1 * i as f64).collect();
    v.extend((0..=1200).map(|i| theta_i - 3.0 + 0.005 * i as f64).filter(|t| t.abs() < 90.0));
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    v
}

fn plot(a: PlotArgs) -> Result<(), Error> {
    let ext_ok = a.output.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !ext_ok {
        return Err(at(
            "-o",
            InputError::msg(format!("`{}`: prism brdf plot writes SVG", a.output.display()))
                .with_hint("name the output *.svg (convert it with rsvg-convert or a browser)"),
        ));
    }
    prism::output::paths::check_file("-o", &a.output)?;
    let (info, b) = build(&a.model)?;
    // light from the left (φ = 180°), the mirror direction at +θ_i on the right
    let wi = direction_deg(a.theta_i, 180.0);
    let angles = plot_angles(a.theta_i);
    let mut series = Vec::new();
    let mut peak = (0.0f64, 0.0f64, 0.0f64);
    for &l in &a.wavelengths.0 {
        let pts: Vec<(f64, f64)> = angles
            .iter()
            .map(|&t| {
                let wo = direction_deg(t.abs(), if t >= 0.0 { 0.0 } else { 180.0 });
                let r = b.eval_one(wi, wo, l as f32) as f64 * t.to_radians().cos();
                if r > peak.0 {
                    peak = (r, t, l);
                }
                (t, r)
            })
            .collect();
        series.push(Series {
            label: format!("{l} nm"),
            colour: wavelength_colour(l),
            points: pts,
            dashed: false,
        });
    }
    let spikes = delta_spikes(b.as_ref(), a.theta_i, &a.wavelengths.0, peak.0);
    let r_max = spikes.as_ref().map(|(r, _)| *r);
    let mut spike_text = String::new();
    if let Some((_, sp)) = spikes {
        for (l, rho, s) in sp {
            spike_text += &format!("; δ spike at {l} nm: ρ_s = {rho:.6}");
            series.push(s);
        }
    }
    let mut settings: Vec<String> = a.model.set.clone();
    if let Some(m) = &a.model.metal {
        settings.push(format!("metal={m}"));
    }
    let settings = if settings.is_empty() { "defaults".to_string() } else { settings.join(", ") };
    let grey = series.windows(2).all(|w| w[0].points == w[1].points);
    let note = if grey && series.len() > 1 { " (the curves coincide: no λ dependence)" } else { "" };
    let p = PolarPlot {
        title: format!("{}: {settings}", info.name),
        subtitle: format!("f_r cosθ_o in the plane of incidence, θ_i = {}°{note}", a.theta_i),
        series,
        rays: vec![
            Ray { angle_deg: -a.theta_i, label: "light".into(), incoming: true, dashed: false },
            Ray { angle_deg: a.theta_i, label: "mirror".into(), incoming: false, dashed: true },
        ],
        r_max,
        r_label: "f_r cosθ_o [1/sr]".into(),
    };
    let svg = p.to_svg();
    write_atomic(&a.output, svg.as_bytes())?;
    super::out(&format!(
        "wrote {} ({} curves; peak f_r cosθ_o = {:.6} sr^-1 at θ_o = {:.3}°, {} nm{spike_text})\n",
        a.output.display(),
        a.wavelengths.0.len(),
        peak.0,
        peak.1,
        peak.2
    ));
    Ok(())
}

/// The delta lobe's spikes (one per wavelength, side by side 0.4° apart along the mirror
/// direction, length ρ_s × the outer radius) and that outer radius; None without a delta lobe.
#[allow(clippy::type_complexity)]
fn delta_spikes(
    b: &dyn Brdf,
    theta_i: f64,
    lambdas: &[f64],
    lobe_peak: f64,
) -> Option<(f64, Vec<(f64, f64, Series)>)> {
    let spec = b.specular_delta()?;
    let r_out = prism::report::svg::nice_ceil(if lobe_peak > 0.0 { lobe_peak } else { 1.0 });
    let cos_i = theta_i.to_radians().cos();
    let n = lambdas.len() as f64;
    let sp = lambdas
        .iter()
        .enumerate()
        .map(|(j, &l)| {
            let rho = spec.eval(cos_i, l);
            let ang = (theta_i + 0.4 * (j as f64 - 0.5 * (n - 1.0))).min(89.9);
            let s = Series {
                label: format!("δ spike {l} nm: ρ_s = {rho:.3} (length ρ_s × outer radius)"),
                colour: wavelength_colour(l),
                points: vec![(ang, 0.0), (ang, rho * r_out)],
                dashed: false,
            };
            (l, rho, s)
        })
        .collect();
    Some((r_out, sp))
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    prism::output::atomic_write(path, |tmp| std::fs::write(tmp, bytes).map_err(|e| Error::write(tmp, e)))
}
