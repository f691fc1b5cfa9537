//! Counters and timings of one render: the `--stats FILE.json` schema of conventions §6
//! (extend, never rename; counters that do not apply are 0, never absent).

use serde::Serialize;

/// Per-pixel-sample work, summed over threads (integer sums: deterministic).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Shading {
    /// Calls of a BRDF evaluation (one per shading point × light, or per vertex × light).
    pub brdf_evaluations: u64,
    /// Wavelength lanes evaluated in those calls (0 when the plan factors every term).
    pub per_wavelength_evaluations: u64,
    /// Full evaluations at mesh vertices (Gouraud).
    pub vertex_evaluations: u64,
    /// Mirror delta lobes rendered: camera hits whose mirror ray meets the sphere of a lit
    /// point light with a radius (`scene::light`), one per (sample, light).
    pub specular_spikes: u64,
}

pub use crate::plan::precompute::Precompute;

/// Work the render left out, by reason.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Skipped {
    /// Shadow rays not traced because nothing can occlude.
    pub shadow_rays: u64,
    /// Ambient evaluations not done (no ambient light, or k_a = 0).
    pub ambient: u64,
    /// 1 when the scene has no meshes and so no BVH.
    pub bvh: u64,
    /// HTSG series evaluations skipped (g below threshold).
    pub htsg_series: u64,
    /// Mirror delta lobes (HTSG's specular spike) that would need a radius: one per (camera
    /// hit on a material with a delta lobe, lit light without a radius).
    pub htsg_spike: u64,
    /// Analytic shapes left out of traced shadow rays because the plan proves they cannot
    /// block them: one per (shadow ray, shape not tested).
    pub shadow_tests: u64,
}

/// Texture work (all 0 for a scene without textures: `render::texturing`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TextureStats {
    /// Texture lookups: one per (camera hit, textured parameter).
    pub lookups: u64,
    /// BRDF instances built per hit from the lookups.
    pub instances: u64,
    /// Texels whose XYZ per light shape was precomputed (`auto`, `texture::exact`).
    pub texels_precomputed: u64,
    /// Bytes of those per-texel XYZ.
    pub bytes: u64,
    /// rgb → XYZ tables built (option (b) of `docs/textures.md`: one per light shape; 0 under
    /// option (a)).
    pub lut_tables: u64,
    /// Bytes option (b) holds: the tables and the linear sRGB of the texels that read them.
    pub lut_bytes: u64,
}

/// Wall-clock seconds per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Seconds {
    /// Reading the scene.
    pub load: f64,
    /// Building the plan.
    pub plan: f64,
    /// Precomputing tables and nodes.
    pub precompute: f64,
    /// Building the BVH.
    pub bvh: f64,
    /// The pixel loop.
    pub render: f64,
    /// Writing the image.
    pub write: f64,
}

/// Everything `--stats` writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Camera rays traced.
    pub camera_rays: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Shading work (BRDF, per-λ and vertex evaluations).
    pub shading: Shading,
    /// Precomputation (tables, nodes, bytes).
    pub precompute: Precompute,
    /// Work the plan skipped.
    pub skipped: Skipped,
    /// Mesh triangles dropped as degenerate.
    pub degenerate_primitives_skipped: u64,
    /// Whether a BVH was built (the scene has meshes).
    pub bvh_built: bool,
    /// Spectral tables parsed on first use, by id.
    pub tables_loaded: Vec<String>,
    /// The plan's hash (also in the image metadata).
    pub plan_hash: String,
    /// Wall-clock seconds per phase.
    pub seconds: Seconds,
    // ---- extensions ----
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// The spectral mode, as `--spectral` writes it.
    pub spectral_mode: String,
    /// Worker threads used.
    pub threads: usize,
    /// Segments used to tessellate analytic spheres for flat/Gouraud shading (0 if none).
    pub sphere_tessellation_segments: u32,
    /// Of `degenerate_primitives_skipped`, triangles dropped for a zero or NaN vertex normal.
    pub bad_normal_primitives_skipped: u64,
    /// Camera samples that hit a surface (either side).
    pub camera_hits: u64,
    /// Of `camera_hits`, samples that saw the back of a one-sided surface (rendered black).
    pub back_facing_hits: u64,
    /// Texture lookups and precomputation.
    pub texture: TextureStats,
    /// The instructions the lane kernels ran with ([`crate::simd::Level::name`]).
    pub simd: String,
}

/// Counters one worker accumulates (merged with `+=`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Camera rays traced.
    pub camera_rays: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Shadow rays the plan skipped.
    pub skipped_shadow_rays: u64,
    /// Ambient terms skipped (no ambient light or k_a = 0).
    pub skipped_ambient: u64,
    /// Specular spikes not rendered (lights without a radius).
    pub skipped_spikes: u64,
    /// Analytic shapes left out of traced shadow rays (`skipped.shadow_tests`).
    pub skipped_shadow_tests: u64,
    /// Camera samples that hit a surface.
    pub camera_hits: u64,
    /// Camera samples that hit the back of a one-sided surface.
    pub back_facing_hits: u64,
    /// Shading work.
    pub shading: Shading,
    /// Texture lookups (one per camera hit and textured parameter).
    pub texture_lookups: u64,
    /// BRDF instances built per hit from texture lookups.
    pub texture_instances: u64,
}

impl std::ops::AddAssign for Counters {
    fn add_assign(&mut self, o: Self) {
        self.camera_rays += o.camera_rays;
        self.shadow_rays += o.shadow_rays;
        self.skipped_shadow_rays += o.skipped_shadow_rays;
        self.skipped_ambient += o.skipped_ambient;
        self.skipped_spikes += o.skipped_spikes;
        self.skipped_shadow_tests += o.skipped_shadow_tests;
        self.camera_hits += o.camera_hits;
        self.back_facing_hits += o.back_facing_hits;
        self.shading.specular_spikes += o.shading.specular_spikes;
        self.shading.brdf_evaluations += o.shading.brdf_evaluations;
        self.shading.per_wavelength_evaluations += o.shading.per_wavelength_evaluations;
        self.shading.vertex_evaluations += o.shading.vertex_evaluations;
        self.texture_lookups += o.texture_lookups;
        self.texture_instances += o.texture_instances;
    }
}

impl Stats {
    /// The `--stats` JSON (docs/conventions.md, the schema).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("stats serialise")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_has_every_field_of_conventions_6() {
        let v: serde_json::Value = serde_json::from_str(&Stats::default().to_json()).unwrap();
        for path in [
            "camera_rays",
            "shadow_rays",
            "shading.brdf_evaluations",
            "shading.per_wavelength_evaluations",
            "shading.vertex_evaluations",
            "shading.specular_spikes",
            "precompute.tables",
            "precompute.nodes",
            "precompute.bytes",
            "precompute.per_wavelength_evaluations",
            "skipped.shadow_rays",
            "skipped.ambient",
            "skipped.bvh",
            "skipped.htsg_series",
            "skipped.htsg_spike",
            "skipped.shadow_tests",
            "degenerate_primitives_skipped",
            "bvh_built",
            "tables_loaded",
            "plan_hash",
            "seconds.load",
            "seconds.plan",
            "seconds.precompute",
            "seconds.bvh",
            "seconds.render",
            "seconds.write",
        ] {
            let mut cur = &v;
            for part in path.split('.') {
                cur = cur.get(part).unwrap_or_else(|| panic!("missing {path}"));
            }
        }
    }
}
