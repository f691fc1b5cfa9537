//! The render plan: what a scene needs, decided from the scene alone (never from timings), and
//! printable (`prism plan SCENE [--json]`) with a hash that goes into stats and image metadata.
//!
//! For every (material term, light spectrum shape) pair, from the terms the BRDFs declare:
//! * **separable** (a spectrum of λ alone × a geometric factor): the XYZ of spectrum × S_norm is
//!   precomputed once (the 1 nm sum); a pixel multiplies it by the geometric factor and the
//!   light's scale — no per-λ work per pixel;
//! * **spectral in one scalar** (conductor Fresnel of cosθ_d, …): a table of XYZ(x) per light
//!   shape, refined toward the fast end, |ΔXYZ| ≤ 1e-5·Y_light at every interval midpoint;
//! * **λ inside the lobe**: K-node quadrature against CMF × light SPD, K chosen per material
//!   from a sweep of its own angular range for a target ΔE00 (default 0.01).
//!
//! A model's mirror delta lobe (HTSG's specular spike) is not a term; the plan lists it with
//! the path it takes ([`delta_plan`]): point lights with a radius show it as a sphere of
//! radiance I/(π r²) in the mirror direction (in `auto` an XYZ(x) table of ρ_s(x, λ) per light
//! shape, like a conductor Fresnel term); under point lights without a radius and directional
//! lights it is not rendered (delta × delta), and `prism render` says so.
//!
//! Lights are deduplicated by spectrum *shape* (two D65 lights share every table). The plan
//! also decides what is left out: shadow rays that nothing can block (`shadows`), the ambient
//! pass without ambient light, the BVH without meshes, metal tables no material uses. In the
//! per-wavelength modes (`grid:Δ`, `hero:N`, …) every term is evaluated per λ, but the same
//! skips apply.

pub mod bins;
pub mod env_basis;
pub mod env_plan;
pub mod hit_needs;
pub mod precompute;
pub mod print;
pub mod rgb;
pub mod shadows;
pub mod sweep;
pub mod table;
pub mod textures;

use std::sync::Arc;

use crate::brdf::{Brdf, SpectralFactor};
use crate::colour::Observer;
use crate::error::InputError;
use crate::scene::{Scene, ShapeDesc, SpectralMode};

pub use precompute::{Precompute, Precomputed};

/// Default |ΔXYZ| bound of the scalar tables, relative to the light's luminance.
pub const TABLE_TOLERANCE: f64 = 1e-5;
/// Default ΔE00 target of λ-inside quadrature.
pub const QUADRATURE_TARGET_DE: f64 = 0.01;

/// How a term's wavelength dependence is integrated.
#[derive(Clone, Debug, PartialEq)]
pub enum TermHow {
    /// XYZ of spectrum × light shape precomputed; per pixel: geometric × constant.
    Separable,
    /// XYZ(x) table per light shape; per pixel: geometric × lookup.
    Table,
    /// K nodes per light shape; per pixel: K evaluations of the term.
    Quadrature {
        /// Nodes per light shape.
        k: usize,
        /// The ΔE00 the node-count sweep reached with `k` nodes.
        sweep_de: f64,
    },
    /// No factorisation: every lane per λ (the per-wavelength modes).
    PerWavelength,
}

/// One term of one material.
#[derive(Clone, Debug)]
pub struct TermPlan {
    /// The term's name (as [`crate::brdf::Term::name`]).
    pub name: &'static str,
    /// How it is evaluated.
    pub how: TermHow,
    /// What the spectral factor is (`ρ(λ)`, `conductor-fresnel(Cu)`, `λ inside the lobe`).
    pub factor: String,
}

/// A material's mirror delta lobe ([`crate::brdf::Brdf::specular_delta`]).
#[derive(Clone, Debug)]
pub struct DeltaPlan {
    /// What its reflectance is (`htsg-specular(…)`).
    pub factor: String,
    /// Whether the renderer shows it (for some light).
    pub rendered: bool,
    /// The lights whose spike is rendered (point lights with a radius, lights with extent).
    pub lights: Vec<usize>,
    /// Those of `lights` that are environment maps: the mirror ray reads the map's spectral
    /// basis tables (`plan::env_basis`), not a table of ρ_s per light shape.
    pub map_lights: Vec<usize>,
    /// Why (not).
    pub reason: String,
}

impl DeltaPlan {
    /// Whether some light's spike is not rendered (what `prism render`'s note reports).
    pub fn some_not_rendered(&self, n_lights: usize) -> bool {
        self.lights.len() < n_lights
    }
}

/// The plan of `brdf`'s mirror delta lobe in `scene` (`None`: the model has none). The spike
/// is rendered for point lights with a radius (`scene::light`, `radius_m`): a view ray whose
/// mirror reflection meets the light's sphere sees ρ_s·I/(π r²); every other light is a delta
/// in direction and the spike has no finite value (delta × delta).
pub fn delta_plan(scene: &Scene, brdf: &dyn crate::brdf::Brdf) -> Option<DeltaPlan> {
    let d = brdf.specular_delta()?;
    let radius: Vec<usize> =
        scene.lights.iter().enumerate().filter(|(_, l)| l.spike_radius().is_some()).map(|(i, _)| i).collect();
    // lights with extent: the mirror ray meets their radiance (`render::mirror`)
    let extent: Vec<usize> =
        scene.lights.iter().enumerate().filter(|(_, l)| l.kind.is_sampled()).map(|(i, _)| i).collect();
    let point_lights = scene.lights.len() - extent.len();
    const SEEN: &str = "spike seen in the mirror direction of lights with a radius (the rest of the model treats them as points)";
    const EXTENT: &str =
        "area, mesh and environment lights: seen along the mirror ray, ρ_s·L_e (render::mirror)";
    const NOT: &str = "spike not rendered (delta × delta): point lights without a radius and directional lights are deltas in direction";
    let reason = if radius.is_empty() {
        NOT.to_string()
    } else if radius.len() == point_lights {
        format!("rendered: {SEEN}")
    } else {
        format!("rendered for lights {radius:?}: {SEEN}; for the others {NOT}")
    };
    let reason = match (point_lights, extent.is_empty()) {
        (_, true) => reason,
        (0, false) => EXTENT.to_string(),
        (_, false) => format!("{reason}; {EXTENT}"),
    };
    let map_lights: Vec<usize> = extent
        .iter()
        .copied()
        .filter(|&i| matches!(scene.lights[i].kind, crate::scene::LightKind::EnvMap))
        .collect();
    let mut lights = radius;
    lights.extend(extent);
    lights.sort_unstable();
    Some(DeltaPlan { factor: d.describe(), rendered: !lights.is_empty(), lights, map_lights, reason })
}

/// A light with extent (area or environment): how direct lighting samples it.
#[derive(Clone, Debug)]
pub struct SampledLightPlan {
    /// Index in the scene's lights.
    pub light: usize,
    /// What it is (`area rectangle, one-sided`, `constant environment`).
    pub kind: String,
    /// The light-sampling strategy and its pdf.
    pub strategy: String,
    /// What is precomputed for it, with its memory, where that is more than the XYZ of its
    /// radiance (environment maps, [`env_plan`]).
    pub precomputed: Option<String>,
}

impl SampledLightPlan {
    /// The lights with extent of `scene`.
    pub fn for_scene(scene: &Scene) -> Vec<SampledLightPlan> {
        let mut out = Vec::new();
        for (i, l) in scene.lights.iter().enumerate() {
            let (kind, strategy) = match (l.sampling_text(), l.kind) {
                (Some(t), _) => t,
                (None, crate::scene::LightKind::EnvMap) => env_plan::kind_and_strategy(l),
                (None, _) => continue,
            };
            out.push(SampledLightPlan { light: i, kind, strategy, precomputed: None });
        }
        out
    }
}

/// One material.
#[derive(Clone, Debug)]
pub struct MaterialPlan {
    /// The material's name in the scene.
    pub name: String,
    /// Its BRDF model id.
    pub model: &'static str,
    /// One plan per additive term of the BRDF.
    pub terms: Vec<TermPlan>,
    /// The mirror delta lobe, if the model has one ([`delta_plan`]): rendered for point lights
    /// with a radius, not rendered (delta × delta) for the others.
    pub delta: Option<DeltaPlan>,
    /// Whether an ambient constant is precomputed (ambient light and k_a ≠ 0).
    pub ambient: bool,
}

/// A distinct light spectrum shape.
#[derive(Clone, Debug)]
pub struct ShapeEntry {
    /// A readable name (`d65×3`: the spectrum and how many lights share it).
    pub name: String,
    /// Hash of the normalised shape (lights with equal keys share precomputed tables).
    pub key: u64,
    /// Indices of the lights of this shape.
    pub lights: Vec<usize>,
}

/// The plan.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scene's file name.
    pub source: String,
    /// The spectral mode the plan is for.
    pub mode: SpectralMode,
    /// The colour-matching functions.
    pub observer: Observer,
    /// The distinct normalised light spectrum shapes.
    pub shapes: Vec<ShapeEntry>,
    /// Light index → index into `shapes`.
    pub light_shape: Vec<usize>,
    /// One plan per material, in scene order.
    pub materials: Vec<MaterialPlan>,
    /// `shadows[object][light]`: shadow rays needed (see [`shadows`]).
    pub shadows: Vec<Vec<bool>>,
    /// `occluders[object][light]`: the objects a traced shadow ray is tested against when the
    /// rule of [`shadows`] leaves some out (`None`: every object).
    pub occluders: Vec<Vec<Option<Vec<u32>>>>,
    /// The scene has ambient light.
    pub ambient_light: bool,
    /// The scene has meshes (a BVH is built).
    pub bvh: bool,
    /// UV-sphere segments of spheres tessellated for flat/Gouraud shading (largest), if any.
    pub sphere_segments: Option<u32>,
    /// The optional hit-record parts shading reads ([`hit_needs::hit_needs`]).
    pub hit_needs: crate::geometry::HitNeeds,
    /// Shading mode of every object.
    pub shading: Vec<crate::scene::ShadingMode>,
    /// Spectral tables parsed while loading (ids or files).
    pub tables_loaded: Vec<String>,
    /// Largest XYZ error allowed of a precomputed XYZ(x) table.
    pub table_tolerance: f64,
    /// Target ΔE00 that chooses quadrature node counts.
    pub quadrature_target_de: f64,
    /// Per-λ evaluations spent choosing quadrature node counts.
    pub sweep_per_wavelength_evaluations: u64,
    /// `rgb`, `rgb:point`: what every spectral input is reduced to, by which of Mitsuba 3's rules.
    pub rgb: Option<rgb::RgbPlan>,
    /// Lights with extent (area, environment): how each is sampled (empty without them).
    pub sampled_lights: Vec<SampledLightPlan>,
    /// Per material, with lights with extent: its BRDF sampler, `None` for light sampling
    /// alone (empty without such lights).
    pub brdf_sampling: Vec<Option<String>>,
    /// Textured materials (empty without textures: no texture work at all).
    pub textures: Vec<textures::TexturePlan>,
    /// `auto` with textures beyond the memory budget: the rgb → XYZ tables (option (b) of
    /// `docs/textures.md`); `None`: per-texel XYZ (option (a)) or no textures.
    pub texture_lut: Option<textures::LutPlan>,
    /// The scene's texture memory budget (`RenderSettings::texture_budget_bytes`).
    pub texture_budget: u64,
    /// FNV-1a 64 of the canonical JSON description (hex).
    pub hash: String,
    /// Each material's BRDF, created once from its recipe (pbrt-v4's `Material::Create`), in
    /// scene order: the plan reads their declared terms, the estimator and the integrator
    /// evaluate them (the rgb modes create their own from the reduced recipes).
    pub brdfs: Vec<Arc<dyn Brdf>>,
}

impl Plan {
    /// Plan `scene` for its spectral mode. Errors are the materials' (checks across a recipe's
    /// parameters, placed where the material was declared).
    pub fn build(scene: &Scene) -> Result<Plan, InputError> {
        Self::build_for(scene, scene.settings.spectral)
    }

    /// Plan `scene` as if its spectral mode were `mode`.
    pub fn build_for(scene: &Scene, mode: SpectralMode) -> Result<Plan, InputError> {
        let brdfs = scene.materials.iter().map(|m| m.recipe.create()).collect::<Result<_, _>>()?;
        Ok(Self::with_brdfs(scene, mode, brdfs))
    }

    /// Plan `scene` in `mode` with its materials' BRDFs already created (`brdfs`, in scene
    /// order, as another plan of the same scene holds them).
    pub fn with_brdfs(scene: &Scene, mode: SpectralMode, brdfs: Vec<Arc<dyn Brdf>>) -> Plan {
        let (shapes, light_shape) = light_shapes(scene);
        let mut sweep_evals = 0;
        let materials = scene
            .materials
            .iter()
            .zip(&brdfs)
            .map(|(m, b)| material_plan(scene, m, b.as_ref(), mode, &mut sweep_evals))
            .collect();
        let shadow_rays = if scene.settings.shadows {
            shadows::shadow_rays(scene)
        } else {
            shadows::ShadowRays::none(scene.objects.len(), scene.lights.len())
        };
        let mut plan = Plan {
            source: scene.source.clone(),
            mode,
            observer: scene.settings.observer,
            shapes,
            light_shape,
            materials,
            shadows: shadow_rays.needed,
            occluders: shadow_rays.occluders,
            ambient_light: scene.ambient.is_some(),
            bvh: scene.objects.iter().any(|o| {
                matches!(o.shape, ShapeDesc::MeshFile { .. } | ShapeDesc::Cube)
                    || o.tessellation(&scene.settings).is_some()
            }),
            sphere_segments: scene.objects.iter().filter_map(|o| o.tessellation(&scene.settings)).max(),
            hit_needs: hit_needs::hit_needs(scene),
            shading: scene.objects.iter().map(|o| o.shading_mode(&scene.settings)).collect(),
            tables_loaded: scene.tables_loaded.clone(),
            table_tolerance: TABLE_TOLERANCE,
            quadrature_target_de: QUADRATURE_TARGET_DE,
            sweep_per_wavelength_evaluations: sweep_evals,
            rgb: match mode {
                SpectralMode::Rgb { point_samples } => Some(rgb::RgbPlan::new(scene, &brdfs, point_samples)),
                _ => None,
            },
            sampled_lights: SampledLightPlan::for_scene(scene),
            brdf_sampling: Vec::new(),
            textures: Vec::new(),
            texture_lut: None,
            texture_budget: scene.settings.texture_budget_bytes,
            hash: String::new(),
            brdfs,
        };
        env_plan::describe(scene, &mut plan);
        plan.texture_lut = textures::lut_plan(scene, plan.shapes.len(), mode);
        plan.textures =
            textures::for_scene(scene, &plan.materials, plan.shapes.len(), mode, plan.texture_lut.is_some());
        if !plan.sampled_lights.is_empty() {
            plan.brdf_sampling = plan.brdfs.iter().map(|b| b.sampler().map(|s| s.describe())).collect();
        }
        plan.hash = format!("{:016x}", fnv1a(print::to_json(&plan, false).to_string().as_bytes()));
        plan
    }

    /// Whether material `m` reads the hit's uv (and its footprint): it has a texture. The one
    /// question the renderer asks before any texture work.
    pub fn reads_uv(&self, m: usize) -> bool {
        self.textures.iter().any(|t| t.material == m)
    }

    /// Lanes evaluated per λ per (shading point, light) for material `m`.
    pub fn lanes_per_evaluation(&self, m: usize) -> usize {
        self.materials[m]
            .terms
            .iter()
            .map(|t| match t.how {
                TermHow::Quadrature { k, .. } => k,
                _ => 0,
            })
            .sum()
    }
}

/// The distinct light spectrum shapes, and each light's shape index.
fn light_shapes(scene: &Scene) -> (Vec<ShapeEntry>, Vec<usize>) {
    let mut shapes: Vec<ShapeEntry> = Vec::new();
    let mut light_shape = Vec::new();
    for (li, l) in scene.lights.iter().enumerate() {
        let idx = match shapes.iter().position(|s| s.key == l.shape.key) {
            Some(i) => i,
            None => {
                shapes.push(ShapeEntry { name: l.shape.name.clone(), key: l.shape.key, lights: Vec::new() });
                shapes.len() - 1
            }
        };
        shapes[idx].lights.push(li);
        light_shape.push(idx);
    }
    (shapes, light_shape)
}

/// How each declared term of material `m` is integrated over λ in `mode` (`sweep_evals` counts
/// the per-λ evaluations spent choosing quadrature node counts), its ambient and its delta lobe.
fn material_plan(
    scene: &Scene,
    m: &crate::scene::Material,
    brdf: &dyn Brdf,
    mode: SpectralMode,
    sweep_evals: &mut u64,
) -> MaterialPlan {
    let terms = brdf
        .terms()
        .iter()
        .enumerate()
        .map(|(t, term)| {
            let factor = match &term.factor {
                SpectralFactor::Spectrum(s) => match s.as_constant() {
                    Some(c) => format!("constant {c}"),
                    None => "spectrum of λ".to_string(),
                },
                SpectralFactor::OfScalar(f) => f.describe(),
                SpectralFactor::LambdaInside => "λ inside the lobe".to_string(),
            };
            let how = if mode != SpectralMode::Auto {
                TermHow::PerWavelength
            } else {
                match &term.factor {
                    SpectralFactor::Spectrum(_) => TermHow::Separable,
                    SpectralFactor::OfScalar(_) => TermHow::Table,
                    SpectralFactor::LambdaInside => {
                        let (k, de, evals) = sweep::choose_nodes(brdf, t, scene, QUADRATURE_TARGET_DE);
                        *sweep_evals += evals;
                        TermHow::Quadrature { k, sweep_de: de }
                    }
                }
            };
            TermPlan { name: term.name, how, factor }
        })
        .collect();
    let ambient =
        scene.ambient.is_some() && m.ambient_coefficient(brdf).is_some_and(|k| k.max_visible() > 0.0);
    let delta = delta_plan(scene, brdf);
    MaterialPlan { name: m.name.clone(), model: brdf.id(), terms, ambient, delta }
}

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
