//! Warnings that explain a black or surprising image (`docs/limits.md`): one line each, for
//! the CLI to print on stderr. [`before`] needs only the scene; [`plan_notes`] reads the plan;
//! [`after`] reads the render's counters (which surfaces the camera saw, which triangles the
//! loader dropped).

use super::Stats;
use crate::plan::Plan;
use crate::scene::Scene;

/// What can be said before rendering: the reader's warnings, no lights, no objects.
pub fn before(sc: &Scene) -> Vec<String> {
    let mut w = sc.warnings.clone();
    if sc.lights.is_empty() && sc.ambient.is_none() {
        w.push(format!("{}: the scene has no lights and no ambient term: the image is black", sc.source));
    }
    if sc.objects.is_empty() {
        w.push(format!("{}: the scene has no objects: the image is the black background", sc.source));
    }
    w
}

/// What the plan shows: a note per material whose specular delta lobe some light cannot show.
pub fn plan_notes(sc: &Scene, plan: &Plan) -> Vec<String> {
    let mut n = Vec::new();
    for (m, mp) in sc.materials.iter().zip(&plan.materials) {
        let Some(d) = &mp.delta else { continue };
        if d.some_not_rendered(sc.lights.len()) {
            n.push(format!(
                "material `{}` ({}): its specular delta lobe is not rendered for lights without a radius (delta × delta; give a point light `radius_m` to see the spike)",
                m.name, mp.model
            ));
        }
    }
    n
}

/// What the render's counters show: every surface sample back-facing, dropped triangles.
pub fn after(sc: &Scene, stats: &Stats) -> Vec<String> {
    let mut w = Vec::new();
    if stats.camera_hits > 0 && stats.back_facing_hits == stats.camera_hits {
        w.push(format!(
            "{}: every surface the camera sees is back-facing (one-sided, seen from behind: a mesh wound inward?): the image is black (hint: `flip_normals = true`, or a two-sided material)",
            sc.source
        ));
    }
    let dropped = stats.degenerate_primitives_skipped;
    if dropped > 0 {
        let normals = stats.bad_normal_primitives_skipped;
        w.push(format!(
            "{}: {dropped} mesh triangle{} dropped ({} with zero area or a non-finite vertex, {normals} with a zero or NaN vertex normal)",
            sc.source,
            if dropped == 1 { "" } else { "s" },
            dropped - normals
        ));
    }
    w
}
