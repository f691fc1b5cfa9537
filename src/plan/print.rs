//! The plan as text (`prism plan SCENE`) and JSON (`--json`; also what the hash covers).

use std::fmt::Write;

use serde_json::{Value, json};

use super::{Plan, TermHow};
use crate::scene::Integration;

fn how_json(h: &TermHow) -> Value {
    match h {
        TermHow::Separable => json!({"kind": "separable"}),
        TermHow::Table => json!({"kind": "table"}),
        TermHow::Quadrature { k, sweep_de } => {
            json!({"kind": "quadrature", "nodes": k, "sweep_delta_e00": sweep_de})
        }
        TermHow::PerWavelength => json!({"kind": "per-wavelength"}),
    }
}

/// The plan as JSON. `with_hash` adds the hash (the hash itself is computed without it).
pub fn to_json(p: &Plan, with_hash: bool) -> Value {
    let shadow_pairs = p.shadows.iter().flatten().count();
    let shadow_needed = p.shadows.iter().flatten().filter(|b| **b).count();
    let mut v = json!({
        "scene": p.source,
        "spectral_mode": p.mode.to_string(),
        "observer": p.observer.id(),
        "light_shapes": p.shapes.iter().map(|s| json!({"name": s.name, "key": format!("{:016x}", s.key), "lights": s.lights})).collect::<Vec<_>>(),
        "materials": p.materials.iter().map(|m| json!({
            "name": m.name,
            "model": m.model,
            "ambient": m.ambient,
            "terms": m.terms.iter().map(|t| json!({"name": t.name, "factor": t.factor, "how": how_json(&t.how)})).collect::<Vec<_>>(),
            "specular_delta": m.delta.as_ref().map(|d| json!({"factor": d.factor, "rendered": d.rendered, "lights": d.lights, "map_lights": d.map_lights, "reason": d.reason})),
        })).collect::<Vec<_>>(),
        "shadow_rays": {
            "pairs": shadow_pairs,
            "needed": shadow_needed,
            "needed_by_object": p.shadows,
            "occluders_by_object": p.occluders,
        },
        "ambient_light": p.ambient_light,
        "bvh": p.bvh,
        "sphere_tessellation_segments": p.sphere_segments,
        "hit_needs": {"uv": p.hit_needs.uv},
        "shading": p.shading.iter().map(|m| format!("{m:?}").to_lowercase()).collect::<Vec<_>>(),
        "tables_loaded": p.tables_loaded,
        "table_tolerance_xyz": p.table_tolerance,
        "quadrature_target_delta_e00": p.quadrature_target_de,
    });
    if !p.sampled_lights.is_empty() {
        v["sampled_lights"] = json!(
            p.sampled_lights
                .iter()
                .map(|l| {
                    let mut v = json!({"light": l.light, "kind": l.kind, "strategy": l.strategy});
                    if let Some(pre) = &l.precomputed {
                        v["precomputed"] = json!(pre);
                    }
                    v
                })
                .collect::<Vec<_>>()
        );
        v["brdf_sampling"] = json!(p.brdf_sampling);
    }
    if let Some(r) = &p.rgb {
        v["rgb"] = json!({"mode": p.mode.describe(), "reductions": r.notes});
    }
    if !p.textures.is_empty() {
        v["textures"] = json!(p.textures.iter().map(|t| json!({
            "material": t.material,
            "params": t.params.iter().map(|q| json!({"param": q.param, "texture": q.texture, "texels": q.texels, "values": q.values})).collect::<Vec<_>>(),
            "terms": t.terms,
            "exact": if p.texture_lut.is_some() { "rgb → XYZ table (option b) for image textures" } else { "per-texel XYZ (option a)" },
            "bytes": t.bytes,
        })).collect::<Vec<_>>());
        if let Some(l) = &p.texture_lut {
            for (v, t) in v["textures"].as_array_mut().expect("array").iter_mut().zip(&p.textures) {
                v["lut_texel_bytes"] = json!(t.lut_texel_bytes);
            }
            v["texture_lut"] = json!({"layout": l.layout, "tables": l.tables, "table_bytes": l.table_bytes,
                "texel_bytes": l.texel_bytes, "bound_xyz_over_y_white": l.bound,
                "per_texel_bytes": l.per_texel_bytes, "budget": l.budget});
        }
    }
    if with_hash {
        v["hash"] = json!(p.hash);
    }
    v
}

/// The textured materials (a line saying there are none otherwise).
fn textures_text(p: &Plan, s: &mut String) {
    if p.textures.is_empty() {
        let _ = writeln!(
            s,
            "textures: none (no texture work: no lookups, no footprint rays, nothing precomputed)"
        );
        return;
    }
    let bytes: usize = p.textures.iter().map(|t| t.bytes).sum();
    match &p.texture_lut {
        None => {
            let _ = writeln!(
                s,
                "textures: exactness by per-texel XYZ (option a; filtering = weighted sum of texel spectra: exact), {bytes} B in all, within the budget of {} B (beyond it: rgb → XYZ tables)",
                p.texture_budget
            );
        }
        Some(l) => {
            let _ = writeln!(
                s,
                "textures: exactness by rgb → XYZ tables (option b; per-texel XYZ would take {} B, over the budget of {} B): {} table(s), {}, {} B + texel rgb {} B; per tap: lookup, then the filter's weights; |ΔXYZ| ≤ {:.0e}·Y_white (interpolation only); checkerboards per-texel XYZ {bytes} B",
                l.per_texel_bytes, l.budget, l.tables, l.layout, l.table_bytes, l.texel_bytes, l.bound
            );
        }
    }
    for t in &p.textures {
        let _ = writeln!(s, "  {}", p.materials[t.material].name);
        for q in &t.params {
            let _ = writeln!(s, "    `{}` ← {} ({} texels): {}", q.param, q.texture, q.texels, q.values);
        }
        for term in &t.terms {
            let _ = writeln!(s, "    term {term}");
        }
    }
}

/// The plan as readable text.
pub fn to_text(p: &Plan) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "plan for {} (hash {})", p.source, p.hash);
    let _ = writeln!(s, "spectral mode: {} (observer {})", p.mode, p.observer.id());
    let _ = writeln!(s, "light shapes: {} (lights of equal shape share every table)", p.shapes.len());
    for (i, sh) in p.shapes.iter().enumerate() {
        let _ = writeln!(s, "  [{i}] {:<20} lights {:?}", sh.name, sh.lights);
    }
    materials_text(p, &mut s);
    if !p.ambient_light {
        let _ = writeln!(s, "ambient: none (the ambient pass is skipped)");
    }
    sampled_text(p, &mut s);
    textures_text(p, &mut s);
    shadows_text(p, &mut s);
    let _ = writeln!(s, "hit record: {}", super::hit_needs::describe(p.hit_needs));
    let _ =
        writeln!(s, "BVH: {}", if p.bvh { "built (the scene has meshes)" } else { "not built (no meshes)" });
    let modes: Vec<String> = p.shading.iter().map(|m| format!("{m:?}").to_lowercase()).collect();
    let _ = writeln!(s, "shading per object: {}", modes.join(", "));
    if let Some(seg) = p.sphere_segments {
        let tris = 2 * seg * (seg / 2).max(2).saturating_sub(1);
        let _ =
            writeln!(s, "spheres tessellated for flat/Gouraud: {seg} segments (UV sphere, {tris} triangles)");
    }
    let _ = writeln!(
        s,
        "tables loaded: {}",
        if p.tables_loaded.is_empty() { "none".to_string() } else { p.tables_loaded.join(", ") }
    );
    let per_lambda: usize = (0..p.materials.len()).map(|m| p.lanes_per_evaluation(m)).max().unwrap_or(0);
    let _ = writeln!(
        s,
        "per-λ lanes per shading point and light: {}",
        match p.mode.integration() {
            Integration::Planned => per_lambda.to_string(),
            Integration::Rgb => "3 (R, G, B)".to_string(),
            Integration::Nodes | Integration::MonteCarlo => format!("all ({})", p.mode),
        }
    );
    if let Some(r) = &p.rgb {
        let _ = writeln!(s, "rgb: {}", p.mode.describe());
        for n in &r.notes {
            let _ = writeln!(s, "  {n}");
        }
    }
    s
}

/// Each material's terms, delta lobe and ambient part.
fn materials_text(p: &Plan, s: &mut String) {
    let _ = writeln!(*s, "materials:");
    for m in &p.materials {
        let _ = writeln!(*s, "  {} ({})", m.name, m.model);
        for t in &m.terms {
            let how = term_text(p, &t.how);
            let _ = writeln!(*s, "    {:<12} [{}] {}", t.name, t.factor, how);
        }
        if let Some(d) = &m.delta {
            let how = if d.rendered {
                let eval = match p.mode.integration() {
                    Integration::Planned => auto_delta_text(d),
                    Integration::Rgb => "ρ_s at the three lanes".to_string(),
                    Integration::Nodes | Integration::MonteCarlo => {
                        format!("ρ_s per wavelength ({})", p.mode)
                    }
                };
                format!("{}; per pixel and light: a mirror-ray test, then {eval}", d.reason)
            } else {
                d.reason.clone()
            };
            let _ = writeln!(*s, "    {:<12} [{}] delta lobe: {how}", "specular", d.factor);
        }
        if m.ambient {
            let what = if p.mode.is_rgb() { "linear sRGB" } else { "XYZ" };
            let _ = writeln!(*s, "    {:<12} {what} of k_a·L_a precomputed", "ambient");
        }
    }
}

/// How `auto` evaluates a rendered delta lobe: a table of ρ_s per light shape, and for an
/// environment map the map's basis tables.
fn auto_delta_text(d: &super::DeltaPlan) -> String {
    const SHAPE: &str = "a lookup in an XYZ(x) table of ρ_s per light shape";
    const MAP: &str = "lookups in an environment map's spectral basis tables (one XYZ(x) table per basis vector, its light line below)";
    match (d.lights.len() > d.map_lights.len(), d.map_lights.is_empty()) {
        (_, true) => SHAPE.to_string(),
        (false, false) => MAP.to_string(),
        (true, false) => format!("{SHAPE}; for maps, {MAP}"),
    }
}

/// How one term is evaluated, in the plan's words.
fn term_text(p: &Plan, how: &TermHow) -> String {
    let n = p.shapes.len();
    match how {
        TermHow::Separable => format!(
            "separable: XYZ of factor × light shape precomputed ({n} constants); per pixel: geometric × constant"
        ),
        TermHow::Table => format!(
            "table: XYZ(x) per light shape ({n} tables, |ΔXYZ| ≤ {:.0e}·Y_light); per pixel: lookup",
            p.table_tolerance
        ),
        TermHow::Quadrature { k, sweep_de } => format!(
            "quadrature: {k} nodes per light shape (sweep ΔE00 ≤ {sweep_de:.4}, target {}); per pixel: {k} evaluations",
            p.quadrature_target_de
        ),
        TermHow::PerWavelength if p.mode.is_rgb() => {
            "three lanes R, G, B at 650/550/450 nm, spectra reduced to linear sRGB (see rgb below)"
                .to_string()
        }
        TermHow::PerWavelength => format!("per wavelength ({})", p.mode),
    }
}

/// Which (object, light) pairs trace shadow rays.
fn shadows_text(p: &Plan, s: &mut String) {
    let pairs = p.shadows.iter().flatten().count();
    let needed = p.shadows.iter().flatten().filter(|b| **b).count();
    let _ = writeln!(
        *s,
        "shadow rays: traced for {needed} of {pairs} (object, light) pairs; the others cannot be blocked (conservative rule, see plan::shadows)"
    );
    for (o, row) in p.shadows.iter().enumerate() {
        let skipped: Vec<usize> = row.iter().enumerate().filter(|(_, b)| !**b).map(|(l, _)| l).collect();
        if !skipped.is_empty() {
            let _ = writeln!(*s, "  object {o}: skipped for lights {skipped:?}");
        }
        for (l, occ) in p.occluders[o].iter().enumerate() {
            if let Some(occ) = occ {
                let _ = writeln!(*s, "  object {o}, light {l}: tested against objects {occ:?} only");
            }
        }
    }
}

/// The lights with extent and the materials' BRDF sampling (nothing without such lights).
fn sampled_text(p: &Plan, s: &mut String) {
    if p.sampled_lights.is_empty() {
        return;
    }
    let spectral = match p.mode.integration() {
        Integration::Planned => "the light's spectrum factors out of the spatial integral: each sample reuses the per-term XYZ constants and tables of its light shape above (noise-free in λ; only directions are Monte Carlo)".to_string(),
        Integration::Rgb => "each sample is shaded at the three lanes".to_string(),
        Integration::Nodes | Integration::MonteCarlo => {
            format!("each sample is shaded per wavelength ({})", p.mode)
        }
    };
    let _ = writeln!(
        s,
        "lights with extent: direct lighting, one bounce, MIS (power heuristic): one light sample per light and one BRDF sample per pixel sample; {spectral}"
    );
    for l in &p.sampled_lights {
        let pre = l.precomputed.as_deref().unwrap_or("the XYZ of its radiance (1 nm sum) for camera rays");
        let _ = writeln!(s, "  light {} ({}): {}; precomputed: {pre}", l.light, l.kind, l.strategy);
    }
    for (m, b) in p.materials.iter().zip(&p.brdf_sampling) {
        match b {
            Some(b) => {
                let _ = writeln!(s, "  {} ({}): BRDF sampling {b}", m.name, m.model);
            }
            None => {
                let _ = writeln!(s, "  {} ({}): no BRDF sampler, light sampling alone", m.name, m.model);
            }
        }
    }
}
