//! The shadow terminator fix of Hanika 2021 ("Hacking the shadow terminator", Ray Tracing Gems
//! II, ch. 4): on a low-polygon mesh shaded with interpolated vertex normals, shadow rays from
//! the flat triangle see the neighbouring facets as occluders near the terminator, so shadows
//! follow the polygon edges (a staircase). The fix moves only the shadow ray's origin onto an
//! implied smooth surface:
//!
//! ```text
//! q_k = p − min(0, (p − p_k)·n_k) n_k,     p′ = Σ_k b_k q_k
//! ```
//!
//! for the hit p = Σ b_k p_k with vertex positions p_k, unit vertex normals n_k and barycentrics
//! b_k: p is projected onto each vertex's tangent plane when it lies below it, and the
//! projections are interpolated. The offset is zero at the vertices, on flat triangles (all
//! n_k equal the face normal) and where the surface is concave.

use glam::{DVec3, Vec3};

/// The offset shadow-ray origin p′ of Hanika 2021 for the point with barycentrics `bary` on the
/// triangle `positions` with unit vertex normals `normals` (computed in f64).
pub fn hanika_shadow_origin(positions: [Vec3; 3], normals: [Vec3; 3], bary: Vec3) -> Vec3 {
    let b = [bary.x as f64, bary.y as f64, bary.z as f64];
    let pk = positions.map(|v| v.as_dvec3());
    let p: DVec3 = (0..3).map(|k| b[k] * pk[k]).sum();
    let mut out = DVec3::ZERO;
    for k in 0..3 {
        let n = normals[k].as_dvec3();
        let q = p - (p - pk[k]).dot(n).min(0.0) * n;
        out += b[k] * q;
    }
    out.as_vec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [Vec3; 3] = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];

    #[test]
    fn flat_normals_and_vertices_give_no_offset() {
        let b = Vec3::new(0.2, 0.3, 0.5);
        let p = 0.2 * TRI[0] + 0.3 * TRI[1] + 0.5 * TRI[2];
        assert!((hanika_shadow_origin(TRI, [Vec3::Z; 3], b) - p).length() < 1e-7);
        // outward-bent normals, but at a vertex: the offset vanishes
        let bent = [
            Vec3::new(-1.0, -1.0, 2.0).normalize(),
            Vec3::new(1.0, -0.2, 2.0).normalize(),
            Vec3::new(-0.2, 1.0, 2.0).normalize(),
        ];
        assert!((hanika_shadow_origin(TRI, bent, Vec3::X) - TRI[0]).length() < 1e-7);
    }

    #[test]
    fn convex_bulge_lifts_the_origin_and_concave_does_not() {
        // the normals of a sphere-like bulge (pointing away from the centroid, up +z)
        let c = (TRI[0] + TRI[1] + TRI[2]) / 3.0;
        let out = TRI.map(|v| ((v - c) * 0.8 + Vec3::Z).normalize());
        let b = Vec3::splat(1.0 / 3.0);
        let lifted = hanika_shadow_origin(TRI, out, b);
        // by hand: with n'_k = 0.8(p_k − c) + z and n_k = n'_k/|n'_k|, (c − p_k)·n_k =
        // −0.8|c − p_k|²/|n'_k| < 0, so q_k = c + 0.8|c − p_k|²/|n'_k|² n'_k and p′ = Σ q_k / 3
        let want: Vec3 = TRI
            .iter()
            .map(|&v| {
                let n = (v - c) * 0.8 + Vec3::Z;
                c / 3.0 + n * ((1.0 / 3.0) * 0.8 * (c - v).length_squared() / n.length_squared())
            })
            .sum();
        assert!((lifted - want).length() < 1e-6, "{lifted} vs {want}");
        assert!(lifted.z > 0.1, "not lifted above the triangle: {lifted}");
        // the mirrored (concave) normals leave p where it is
        let inward = TRI.map(|v| (-(v - c) * 0.8 + Vec3::Z).normalize());
        assert!((hanika_shadow_origin(TRI, inward, b) - c).length() < 1e-7);
    }
}
