//! The grid's cells: one small in-process render per (row, column) of a sphere under one point
//! light. Rows are metals and, for each, "plastic of the same colour" (a rough plastic whose
//! diffuse base is the metal's R0(λ)); columns are the models of [`Column`], parameterised by
//! [`super::mapping`].

use std::sync::Arc;
use std::time::Instant;

use glam::{DMat4, DVec3};

use super::mapping;
use crate::brdf::{self, ParamValue, registry};
use crate::error::{Error, InputError};
use crate::render::{self, RenderOptions};
use crate::scene::{
    Attenuation, Camera, Filter, Light, LightKind, Material, Object, Projection, RenderSettings, Scene,
    ShapeDesc, SpectralMode,
    camera::FovAxis,
    light::LightUnit,
    spectrum_spec::{Role, rgb_spectrum},
};
use crate::spectrum::{ComplexIor, Spectrum};

/// A column of the grid: one model and how its colour is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Energy-normalised Phong with an RGB k_s (rendered in three lanes).
    Phong,
    /// Exactly normalised Blinn-Phong with an RGB k_s (three lanes).
    BlinnPhong,
    /// Cook-Torrance (Beckmann, Smith) with Schlick's Fresnel of an RGB F0 (three lanes).
    CtSchlickRgb,
    /// Cook-Torrance with the exact conductor Fresnel of n(λ) + ik(λ): the reference.
    CtSpectral,
    /// He-Torrance-Sillion-Greenberg 1991, spectral.
    Htsg,
}

/// Every column, in the grid's order.
pub const ALL_COLUMNS: [Column; 5] =
    [Column::Phong, Column::BlinnPhong, Column::CtSchlickRgb, Column::CtSpectral, Column::Htsg];

impl Column {
    /// Short id (`--models`, file names).
    pub fn id(self) -> &'static str {
        match self {
            Column::Phong => "phong",
            Column::BlinnPhong => "blinn-phong",
            Column::CtSchlickRgb => "ct-schlick-rgb",
            Column::CtSpectral => "ct-spectral",
            Column::Htsg => "htsg",
        }
    }

    /// Column heading.
    pub fn label(self) -> &'static str {
        match self {
            Column::Phong => "Phong, RGB k_s",
            Column::BlinnPhong => "Blinn-Phong, RGB k_s",
            Column::CtSchlickRgb => "Cook-Torrance, Schlick RGB F0",
            Column::CtSpectral => "Cook-Torrance, spectral complex Fresnel",
            Column::Htsg => "HTSG, spectral",
        }
    }

    /// Whether the column is rendered in three RGB lanes (`rgb` mode) rather than spectrally.
    pub fn is_rgb(self) -> bool {
        matches!(self, Column::Phong | Column::BlinnPhong | Column::CtSchlickRgb)
    }

    /// Parse a comma-separated list of ids; the reference column is always included.
    pub fn parse_list(s: &str) -> Result<Vec<Column>, InputError> {
        let mut out = Vec::new();
        for t in s.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            let c = ALL_COLUMNS.iter().copied().find(|c| c.id() == t).ok_or_else(|| {
                let ids: Vec<&str> = ALL_COLUMNS.iter().map(|c| c.id()).collect();
                InputError::msg(format!("unknown model `{t}`")).with_hint(format!("use {}", ids.join(", ")))
            })?;
            if !out.contains(&c) {
                out.push(c);
            }
        }
        if !out.contains(&Column::CtSpectral) {
            out.push(Column::CtSpectral);
        }
        out.sort_by_key(|c| ALL_COLUMNS.iter().position(|a| a == c));
        Ok(out)
    }
}

/// A row: a metal, or the plastic of its colour.
#[derive(Clone, Debug)]
pub struct Row {
    /// File-name id: `Cu` or `Cu-plastic`.
    pub id: String,
    /// Heading.
    pub label: String,
    /// The metal (for a plastic row: the metal whose colour it takes).
    pub ior: Arc<ComplexIor>,
    /// R0(λ) of the metal.
    pub r0: Spectrum,
    /// The RGB coefficient of R0 under the light ([`mapping::rgb_coefficient`]).
    pub rgb: DVec3,
    /// A plastic row.
    pub plastic: bool,
}

/// What every cell shares.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Beckmann roughness α of the microfacet models (the others are mapped from it).
    pub alpha: f64,
    /// HTSG rms height σ0 \[µm\]; τ follows from α.
    pub sigma0_um: f64,
    /// The light's spectrum and its name.
    pub light: Spectrum,
    /// How the light was named (`D65`, `A`, a file).
    pub light_name: String,
    /// Image side \[px\].
    pub size: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Worker threads (None: all).
    pub threads: Option<usize>,
}

/// Wavelength step \[nm\] of the HTSG cells (`grid:10`).
pub const HTSG_GRID_NM: u32 = 10;

/// Index of refraction of the plastic's coating (polypropylene, Mitsuba's default).
pub const PLASTIC_IOR: f64 = 1.49;

/// A metal row and its plastic row.
pub fn rows_for(ior: Arc<ComplexIor>, light: &Spectrum) -> Result<[Row; 2], InputError> {
    let r0 = mapping::r0_spectrum(&ior)?;
    let rgb = mapping::rgb_coefficient(&r0, light);
    let metal = Row {
        id: ior.id.clone(),
        label: ior.id.clone(),
        ior: ior.clone(),
        r0: r0.clone(),
        rgb,
        plastic: false,
    };
    let plastic = Row {
        id: format!("{}-plastic", ior.id),
        label: format!("plastic, {} colour", ior.id),
        plastic: true,
        ..metal.clone()
    };
    Ok([metal, plastic])
}

fn f(v: f64) -> ParamValue {
    ParamValue::Float(v)
}

fn text(v: &str) -> ParamValue {
    ParamValue::Text(v.into())
}

/// An RGB triple as a reflectance spectrum the `rgb` mode reads back as that triple (a
/// Jakob–Hanika fit: bounded, or unbounded where a channel exceeds 1), each channel clamped to
/// [0, `hi`] (`F0` ≤ 0.9999, the parameter's range; `k_s` unclamped above).
fn rgb_param(c: DVec3, hi: f64) -> Result<ParamValue, InputError> {
    let c = c.clamp(DVec3::ZERO, DVec3::splat(hi));
    Ok(ParamValue::Spectrum(rgb_spectrum([c.x, c.y, c.z], Role::Reflectance)?))
}

/// Largest F0 channel (Cook-Torrance's `f0` range).
pub const F0_MAX: f64 = 0.9999;

/// Model parameters by name, as the registry takes them.
pub type Params = Vec<(String, ParamValue)>;

/// The model id and parameters of a cell (see docs/report-metals.md for the mapping).
pub fn cell_params(row: &Row, col: Column, s: &Setup) -> Result<(&'static str, Params), InputError> {
    let p = |v: Vec<(&str, ParamValue)>| v.into_iter().map(|(k, v)| (k.to_string(), v)).collect::<Vec<_>>();
    let f0_plastic = brdf::fresnel::f0_of_eta(PLASTIC_IOR);
    let white = |v: f64| ParamValue::Spectrum(Spectrum::Constant(v));
    let (spec, diffuse) = if row.plastic {
        (white(f0_plastic), rgb_param(row.rgb, 1.0)?)
    } else {
        (rgb_param(row.rgb, f64::INFINITY)?, white(0.0))
    };
    let ct = |fresnel: &str| {
        vec![
            ("fresnel", text(fresnel)),
            ("normalization", text("walter2007")),
            ("distribution", text("beckmann")),
            ("masking", text("smith-correlated")),
            ("alpha", f(s.alpha)),
        ]
    };
    Ok(match col {
        Column::Phong => (
            "phong-normalized",
            p(vec![("ks", spec), ("alpha", f(mapping::phong_exponent(s.alpha))), ("albedo", diffuse)]),
        ),
        Column::BlinnPhong => (
            "blinn-phong-normalized",
            p(vec![("ks", spec), ("alpha", f(mapping::blinn_phong_exponent(s.alpha))), ("albedo", diffuse)]),
        ),
        Column::CtSchlickRgb => {
            let f0 = if row.plastic { white(f0_plastic) } else { rgb_param(row.rgb, F0_MAX)? };
            let mut v = ct("schlick");
            v.push(("f0", f0));
            if row.plastic {
                v.extend([("d", f(1.0)), ("rd", diffuse)]);
            }
            ("cook-torrance", p(v))
        }
        Column::CtSpectral if row.plastic => (
            "roughplastic",
            p(vec![
                ("distribution", text("beckmann")),
                ("alpha", f(s.alpha)),
                ("int_ior", f(PLASTIC_IOR)),
                ("ext_ior", f(1.0)),
                ("diffuse_reflectance", ParamValue::Spectrum(row.r0.clone())),
            ]),
        ),
        Column::CtSpectral => {
            let mut v = ct("conductor");
            v.push(("metal", ParamValue::Metal(row.ior.clone())));
            ("cook-torrance", p(v))
        }
        Column::Htsg => {
            let mut v = vec![
                ("sigma0_um", f(s.sigma0_um)),
                ("tau_um", f(mapping::htsg_tau_um(s.sigma0_um, s.alpha))),
            ];
            if row.plastic {
                v.extend([
                    ("fresnel", text("dielectric")),
                    ("eta", f(PLASTIC_IOR)),
                    ("diffuse_albedo", ParamValue::Spectrum(row.r0.clone())),
                ]);
            } else {
                v.push(("metal", ParamValue::Metal(row.ior.clone())));
            }
            ("htsg", p(v))
        }
    })
}

/// The cell's material.
pub fn material(row: &Row, col: Column, s: &Setup) -> Result<Material, InputError> {
    let (id, params) = cell_params(row, col, s)?;
    let info = registry::lookup(id)?;
    Ok(Material {
        name: format!("{}-{}", row.id, col.id()),
        recipe: brdf::Recipe::new(info, params, crate::error::Location::default())?,
        ka: None,
        twosided: false,
        textures: None,
    })
}

/// Where the light is: 60° from the view direction, up and to the left (unit vector).
pub fn light_direction() -> DVec3 {
    let t = 60f64.to_radians();
    DVec3::new(-t.sin() * 0.6, t.sin() * 0.8, t.cos())
}

/// A unit sphere at the origin seen from (0, 0, 4) with a 32° field of view, lit by one point
/// light of unit luminous intensity (`luminous_scale = 1`) 10 m away along [`light_direction`].
pub fn cell_scene(m: Material, col: Column, s: &Setup) -> Result<Scene, InputError> {
    let projection = Projection::Perspective { fov_deg: 32.0, axis: FovAxis::X };
    let camera =
        Camera::look_at(DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO, DVec3::Y, projection, s.size, s.size)?;
    let light = Light::new(
        LightKind::Point { position: light_direction() * 10.0 },
        &s.light_name,
        &s.light,
        LightUnit::LuminousScale(100.0),
        Attenuation::InverseSquare,
    )?;
    let spectral = match col {
        c if c.is_rgb() => SpectralMode::Rgb { point_samples: false },
        // HTSG's directional-diffuse lobe has λ inside, so `auto` sums it on the 1 nm grid (471
        // evaluations of the series per shading point); every 10 nm is 9× cheaper and within
        // 0.013 mean ΔE00 (max 0.021) of `auto` on a gold cell (docs/report-metals.md)
        Column::Htsg => SpectralMode::Grid { step: HTSG_GRID_NM },
        _ => SpectralMode::Auto,
    };
    let settings = RenderSettings { spp: s.spp, filter: Filter::Box, spectral, ..Default::default() };
    Ok(Scene {
        source: m.name.clone(),
        camera,
        settings,
        lights: vec![light],
        ambient: None,
        materials: vec![m],
        objects: vec![Object {
            shape: ShapeDesc::Sphere { center: DVec3::ZERO, radius: 1.0 },
            transform: DMat4::IDENTITY,
            material: 0,
            shading: None,
            segments: None,
            flip_normals: false,
            uv_transform: Default::default(),
        }],
        tables_loaded: Vec::new(),
        warnings: Vec::new(),
    })
}

/// A rendered cell: linear sRGB (before the report's exposure) and its render time.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Row index.
    pub row: usize,
    /// The column.
    pub col: Column,
    /// Pixels, row-major, linear sRGB.
    pub rgb: Vec<[f32; 3]>,
    /// Wall time of `render::render` \[s\].
    pub seconds: f64,
    /// The cell's scene (for the convergence curve).
    pub scene: Scene,
}

/// Render one cell.
pub fn render_cell(rows: &[Row], row: usize, col: Column, s: &Setup) -> Result<Cell, Error> {
    let m = material(&rows[row], col, s)?;
    let scene = cell_scene(m, col, s)?;
    let t = Instant::now();
    let out = render::render(&scene, &RenderOptions { threads: s.threads, ..Default::default() })?;
    let seconds = t.elapsed().as_secs_f64();
    let rgb = out.film.to_image(false, false, vec![]).rgb;
    Ok(Cell { row, col, rgb, seconds, scene })
}
