//! The scene: plain data (camera, settings, lights, materials, objects) that every reader
//! (TOML, Mitsuba XML) produces and the planner and renderer consume.
//!
//! Radiometric units are those of conventions §1–§2: spectra per nm over 360–830 nm, point
//! lights in W sr⁻¹ nm⁻¹, directional lights in W m⁻² nm⁻¹ at normal incidence, ambient
//! radiance in W m⁻² sr⁻¹ nm⁻¹.

pub mod camera;
pub mod emitter;
pub mod envmap;
pub mod light;
pub mod light_surface;
pub mod mesh_emitter;
pub mod mitsuba;
pub mod spectral_mode;
pub mod spectrum_spec;
pub mod spherical_rect;
mod toml_emitters;
pub mod toml_format;
mod toml_items;
mod toml_objects;
mod toml_textures;

use std::sync::Arc;

use glam::DVec3;

pub use camera::{Camera, Projection};
pub use emitter::EmitterShape;
pub use light::{Attenuation, Light, LightKind, LightSample, LightShape, LightUnit, ShadowSource};
pub use spectral_mode::{Integration, SpectralMode};

use crate::colour::Observer;
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Pixel reconstruction filter (conventions §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// Pixel-area average: each sample counts for its own pixel only.
    Box,
    /// Mitsuba 3's `gaussian`: σ = 0.5 px, radius 2 px (4σ), weights shifted to 0 at the radius.
    Gaussian,
}

/// The lecture's shading modes (per scene, overridable per object).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShadingMode {
    /// One evaluation per triangle at its centroid with the face normal.
    Flat,
    /// Full evaluation at the vertices, interpolated in XYZ.
    Gouraud,
    /// Per-pixel evaluation with interpolated normals (the default).
    Phong,
}

impl ShadingMode {
    /// Parse `flat`, `gouraud` or `phong`.
    pub fn parse(s: &str) -> Result<Self, InputError> {
        match s {
            "flat" => Ok(ShadingMode::Flat),
            "gouraud" => Ok(ShadingMode::Gouraud),
            "phong" => Ok(ShadingMode::Phong),
            _ => Err(InputError::msg(format!("unknown shading mode `{s}`"))
                .with_hint("use flat, gouraud or phong")),
        }
    }
}

/// Where Gouraud shading tests shadows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GouraudShadows {
    /// At the vertices, interpolated with the colour (the classic look: soft, blocky edges).
    Vertex,
    /// At each pixel, per light (sharp shadow edges on Gouraud-shaded surfaces).
    Pixel,
}

/// Render settings a scene carries; the CLI may override them.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Samples per pixel.
    pub spp: u32,
    /// The pixel filter (box or gaussian).
    pub filter: Filter,
    /// How wavelength is integrated.
    pub spectral: SpectralMode,
    /// The shading mode of objects that do not set their own.
    pub shading: ShadingMode,
    /// Gouraud: shadows per vertex (default) or per pixel.
    pub gouraud_shadows: GouraudShadows,
    /// Segments in φ of the UV sphere that stands in for an analytic sphere under flat or
    /// Gouraud shading (default 32: 32 × 16 quads, 960 triangles).
    pub sphere_segments: u32,
    /// Trace shadow rays.
    pub shadows: bool,
    /// Random seed.
    pub seed: u64,
    /// The colour-matching functions.
    pub observer: Observer,
    /// Shadow rays of Phong-shaded meshes start from Hanika 2021's offset point
    /// ([`crate::geometry::hanika_shadow_origin`]): smooth shadow terminators on low-polygon
    /// meshes (default on for prism scenes, off for Mitsuba scenes, as Mitsuba 3 has no such fix).
    pub terminator_offset: bool,
    /// `auto` with textures: the most bytes of per-texel XYZ (option (a) of
    /// `docs/textures.md`) before image textures read an rgb → XYZ table instead (option (b));
    /// default 64 MiB.
    pub texture_budget_bytes: u64,
}

/// The default [`RenderSettings::texture_budget_bytes`]: 64 MiB.
pub const TEXTURE_BUDGET_BYTES: u64 = 64 << 20;

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            spp: 1,
            filter: Filter::Box,
            spectral: SpectralMode::Auto,
            shading: ShadingMode::Phong,
            gouraud_shadows: GouraudShadows::Vertex,
            sphere_segments: 32,
            shadows: true,
            seed: 0,
            observer: Observer::Cie1931_2,
            terminator_offset: true,
            texture_budget_bytes: TEXTURE_BUDGET_BYTES,
        }
    }
}

/// Ambient light: `L_o += k_a(λ) L_a(λ)` (conventions §2).
#[derive(Clone, Debug)]
pub struct Ambient {
    /// L_a(λ) [W m⁻² sr⁻¹ nm⁻¹].
    pub radiance: Spectrum,
}

/// A material: a BRDF instance plus what the lighting model needs around it.
#[derive(Clone, Debug)]
pub struct Material {
    /// The material's name in the scene.
    pub name: String,
    /// The BRDF's recipe: its model and parameters as given (metals resolved). Instances are
    /// created from it by the plan (`Plan::brdfs`).
    pub recipe: crate::brdf::Recipe,
    /// k_a(λ); `None` means the BRDF's diffuse albedo (0 for bare metals).
    pub ka: Option<Spectrum>,
    /// Evaluate on both sides (Mitsuba's `twosided`): the frame flips to the viewer's side.
    pub twosided: bool,
    /// Textured parameters (`None`: none, and the renderer does no texture work for it); the
    /// textured values in the recipe's parameters are the textures' means.
    pub textures: Option<Arc<crate::texture::MaterialTextures>>,
}

impl Material {
    /// Whether shading this material reads the hit's uv (it has a texture).
    pub fn reads_uv(&self) -> bool {
        self.textures.is_some()
    }

    /// The ambient coefficient k_a(λ) (conventions §2), if any, with `brdf` this material's
    /// instance.
    pub fn ambient_coefficient(&self, brdf: &dyn crate::brdf::Brdf) -> Option<Spectrum> {
        self.ka.clone().or_else(|| brdf.diffuse_albedo())
    }
}

/// Geometry of one object, in its own space, placed by the object's transform.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeDesc {
    /// A sphere.
    Sphere {
        /// Centre (object space).
        center: DVec3,
        /// Radius (> 0).
        radius: f64,
    },
    /// Infinite plane through `point` with unit `normal`.
    Plane {
        /// A point on the plane.
        point: DVec3,
        /// Unit normal (the lit side).
        normal: DVec3,
    },
    /// Mitsuba's rectangle: [−1, 1]² in z = 0, normal +z.
    Rectangle,
    /// Mitsuba's disk: unit disk in z = 0, normal +z.
    Disk,
    /// Mitsuba's cube: [−1, 1]³ as 12 triangles.
    Cube,
    /// A triangle mesh file (OBJ or PLY).
    MeshFile {
        /// The file, resolved against the scene's folder.
        path: std::path::PathBuf,
        /// Which normals it is shaded with.
        normals: MeshNormals,
    },
}

/// Which normals a mesh is shaded with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum MeshNormals {
    /// The file's vertex normals; face normals when it has none (pbrt's rule). The TOML default.
    #[default]
    File,
    /// The file's vertex normals; angle-weighted smooth normals when it has none (Mitsuba's rule).
    Smooth,
    /// Face normals, ignoring the file's (Mitsuba's `face_normals = true`).
    Face,
}

impl MeshNormals {
    /// Parse `file`, `smooth` or `face`.
    pub fn parse(s: &str) -> Result<Self, InputError> {
        match s {
            "file" => Ok(MeshNormals::File),
            "smooth" => Ok(MeshNormals::Smooth),
            "face" => Ok(MeshNormals::Face),
            _ => {
                Err(InputError::msg(format!("unknown mesh normals `{s}`"))
                    .with_hint("use file, smooth or face"))
            }
        }
    }
}

/// One object of the scene.
#[derive(Clone, Debug)]
pub struct Object {
    /// The geometry, in object space.
    pub shape: ShapeDesc,
    /// Object-to-world transform (column-vector convention: p_world = M · p_object).
    pub transform: glam::DMat4,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Per-object shading mode override.
    pub shading: Option<ShadingMode>,
    /// Per-object sphere tessellation override (flat/Gouraud).
    pub segments: Option<u32>,
    /// Flip the shape's normals (inside-out).
    pub flip_normals: bool,
    /// The object's uv → uv map, applied before each texture's own `to_uv`.
    pub uv_transform: crate::texture::UvTransform,
}

impl Object {
    /// The shading mode this object is rendered with.
    pub fn shading_mode(&self, settings: &RenderSettings) -> ShadingMode {
        self.shading.unwrap_or(settings.shading)
    }

    /// Segments of the UV sphere standing in for this sphere, if it is tessellated: under flat
    /// or Gouraud shading, or whenever the object gives `segments` (Phong shading of the mesh).
    pub fn tessellation(&self, settings: &RenderSettings) -> Option<u32> {
        let tess = matches!(self.shading_mode(settings), ShadingMode::Flat | ShadingMode::Gouraud)
            || self.segments.is_some();
        (tess && matches!(self.shape, ShapeDesc::Sphere { .. }))
            .then(|| self.segments.unwrap_or(settings.sphere_segments))
    }
}

/// A whole scene, every reference resolved.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Where the scene came from (for messages and metadata).
    pub source: String,
    /// The camera.
    pub camera: Camera,
    /// Render settings (the CLI may override them).
    pub settings: RenderSettings,
    /// The lights.
    pub lights: Vec<Light>,
    /// Ambient light, if any.
    pub ambient: Option<Ambient>,
    /// The materials (objects refer to them by index).
    pub materials: Vec<Material>,
    /// The objects.
    pub objects: Vec<Object>,
    /// Spectral tables parsed while loading, by id (conventions §6 `tables_loaded`).
    pub tables_loaded: Vec<String>,
    /// What the reader noticed that may surprise (a spectrum file covering part of 360–830
    /// nm); the CLI prints each as a `warning:` line. See also `render::warnings`.
    pub warnings: Vec<String>,
}

/// Load a scene file, choosing the reader by extension (`.toml`).
pub fn load(path: &std::path::Path) -> Result<Scene, crate::error::Error> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("toml") => toml_format::load(path),
        Some("xml") => mitsuba::load(path, &[]).map(|l| l.scene),
        _ => Err(crate::error::Error::Input(
            InputError::msg(format!("cannot tell the scene format of `{}`", path.display()))
                .with_hint("prism reads .toml scenes"),
        )),
    }
}
