//! Indexed triangle meshes, their validation and the per-triangle helpers shading needs.
//!
//! A mesh is stored in world space (loaders apply the object's transform once, as pbrt and
//! Mitsuba do), so the BVH and every hit are in world space. Winding defines the front side:
//! `ng = normalize((p1 − p0) × (p2 − p0))` (counter-clockwise seen from the front, Mitsuba's
//! rule). A transform that mirrors (det < 0) reverses the winding so that the front stays the
//! side the untransformed normals pointed to (pbrt's `transformSwapsHandedness`).
//!
//! # Degenerate triangles
//! [`TriangleMesh::new`] **skips and counts** triangles that cannot be shaded: zero area, a vertex
//! that is not finite or lies beyond [`MAX_COORDINATE`], or (when the mesh has vertex normals) a
//! vertex normal that is NaN, infinite or zero. An index past the end of the vertex list is an
//! **error** naming the triangle.

use glam::{DVec3, Vec2, Vec3};

use super::transform::Transform;
use crate::error::InputError;

/// An indexed triangle mesh in world space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Where the mesh came from (file name or a label), for messages.
    pub name: String,
    /// Vertex positions (world space).
    pub positions: Vec<Vec3>,
    /// Unit per-vertex normals, when the source had them.
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex texture coordinates, when the source had them.
    pub uvs: Option<Vec<Vec2>>,
    /// Vertex indices of each kept triangle (a hit's `primitive` indexes this list).
    pub indices: Vec<[u32; 3]>,
    /// Triangles dropped by validation (see the module docs).
    pub degenerate_skipped: usize,
    /// Of `degenerate_skipped`, those dropped for a zero or non-finite vertex normal (the rest
    /// have no area or a non-finite vertex).
    pub bad_normals_skipped: usize,
}

/// Unit normal of the triangle `(p0, p1, p2)` by its winding, computed in f64; `None` when the
/// triangle has no area in f32 terms (the normal would be zero or not finite).
#[inline]
pub fn face_normal(p0: Vec3, p1: Vec3, p2: Vec3) -> Option<Vec3> {
    let (a, b, c) = (p0.as_dvec3(), p1.as_dvec3(), p2.as_dvec3());
    let n = (b - a).cross(c - a);
    let len = n.length();
    if !(len > 0.0) || !len.is_finite() {
        return None;
    }
    let n = (n / len).as_vec3();
    (n.is_finite() && n != Vec3::ZERO).then_some(n)
}

/// Centroid `(p0 + p1 + p2) / 3`, the flat-shading evaluation point.
#[inline]
pub fn centroid(p0: Vec3, p1: Vec3, p2: Vec3) -> Vec3 {
    ((p0.as_dvec3() + p1.as_dvec3() + p2.as_dvec3()) / 3.0).as_vec3()
}

/// The largest |x|, |y| or |z| a kept vertex may have (world units). Beyond it f32 arithmetic
/// on the triangle overflows: the BVH's surface areas are products of two extents (the obvhs
/// build indexes out of bounds once they reach f32::MAX ≈ 3.4e38, i.e. extents ≈ 1e19), and the
/// watertight ray–triangle test (Woop, Benthin & Wald 2013) multiplies three coordinates
/// (∛3.4e38 ≈ 7e12). At 1e12 an f32 coordinate's spacing is already 2¹⁶ units.
pub const MAX_COORDINATE: f32 = 1e12;

fn good_position(p: Vec3) -> bool {
    p.is_finite() && p.abs().max_element() <= MAX_COORDINATE
}

fn good_normal(n: Vec3) -> bool {
    n.is_finite() && n.length_squared() > 0.0
}

impl TriangleMesh {
    /// Build and validate a mesh. `normals` and `uvs`, when given, have one entry per position.
    /// Normals are normalised here. Returns an error for an out-of-range index or mismatched
    /// attribute lengths; drops and counts degenerate triangles.
    pub fn new(
        name: impl Into<String>,
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Self, InputError> {
        let name = name.into();
        let nv = positions.len();
        if nv > u32::MAX as usize {
            return Err(InputError::msg(format!("{name}: more than 2^32 vertices")));
        }
        for (what, len) in [("normals", normals.as_ref().map(Vec::len)), ("uvs", uvs.as_ref().map(Vec::len))]
        {
            if let Some(len) = len
                && len != nv
            {
                return Err(InputError::msg(format!("{name}: {len} {what} for {nv} vertices")));
            }
        }
        let normals = normals.map(|ns| ns.into_iter().map(|n| n.normalize_or_zero()).collect::<Vec<_>>());
        let mut indices = Vec::with_capacity(triangles.len());
        let (mut skipped, mut bad_normals) = (0, 0);
        for (f, tri) in triangles.into_iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&i| i as usize >= nv) {
                return Err(InputError::msg(format!(
                    "{name}: triangle {f} refers to vertex {bad}, but the mesh has {nv} vertices"
                )));
            }
            let [a, b, c] = tri.map(|i| positions[i as usize]);
            let normals_ok =
                normals.as_ref().is_none_or(|ns| tri.iter().all(|&i| good_normal(ns[i as usize])));
            // A vertex beyond MAX_COORDINATE counts with the zero-area triangles: its geometry,
            // not its normals, is what cannot be used.
            let area_ok = face_normal(a, b, c).is_some() && [a, b, c].into_iter().all(good_position);
            if area_ok && normals_ok {
                indices.push(tri);
            } else {
                skipped += 1;
                bad_normals += usize::from(area_ok);
            }
        }
        Ok(TriangleMesh {
            name,
            positions,
            normals,
            uvs,
            indices,
            degenerate_skipped: skipped,
            bad_normals_skipped: bad_normals,
        })
    }

    /// Give a mesh without vertex normals smooth ones: each vertex normal is the sum of its
    /// triangles' unit normals weighted by the triangle's angle at that vertex (Thürmer &
    /// Wüthrich 1998, "Computing vertex normals from polygonal facets"; what Mitsuba 3 does for
    /// meshes without normals). A mesh that has normals is returned unchanged.
    pub fn with_angle_weighted_normals(mut self) -> Self {
        if self.normals.is_some() {
            return self;
        }
        let mut acc = vec![DVec3::ZERO; self.positions.len()];
        for tri in &self.indices {
            let p = tri.map(|i| self.positions[i as usize].as_dvec3());
            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            for k in 0..3 {
                let (a, b) = (
                    (p[(k + 1) % 3] - p[k]).normalize_or_zero(),
                    (p[(k + 2) % 3] - p[k]).normalize_or_zero(),
                );
                let angle = a.dot(b).clamp(-1.0, 1.0).acos();
                acc[tri[k] as usize] += n * angle;
            }
        }
        let normals: Vec<Vec3> = acc.into_iter().map(|n| n.normalize_or_zero().as_vec3()).collect();
        // a vertex used by no triangle keeps a zero normal; it is never shaded
        self.normals = Some(normals);
        self
    }

    /// Drop the vertex normals: every triangle is shaded with its face normal.
    pub fn with_face_normals(mut self) -> Self {
        self.normals = None;
        self
    }

    /// The mesh placed by `to_world`: positions as points, normals by the inverse transpose, and
    /// the winding reversed when the transform mirrors. Triangles that became degenerate in f32
    /// are dropped and counted too.
    pub fn transformed(mut self, to_world: &Transform) -> Result<Self, InputError> {
        if to_world.is_identity() {
            return Ok(self);
        }
        for p in &mut self.positions {
            *p = to_world.point(*p);
        }
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = to_world.normal(*n);
            }
        }
        if to_world.swaps_handedness() {
            for t in &mut self.indices {
                t.swap(1, 2);
            }
        }
        let (before, before_normals) = (self.degenerate_skipped, self.bad_normals_skipped);
        let mut m = TriangleMesh::new(self.name, self.positions, self.normals, self.uvs, self.indices)?;
        m.degenerate_skipped += before;
        m.bad_normals_skipped += before_normals;
        Ok(m)
    }

    /// Turn the front side around (Mitsuba's `flip_normals`): reverse every triangle's winding
    /// and negate the vertex normals.
    pub fn flipped(mut self) -> Self {
        for t in &mut self.indices {
            t.swap(1, 2);
        }
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = -*n;
            }
        }
        self
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three vertex positions of triangle `i`.
    #[inline]
    pub fn vertices(&self, i: usize) -> [Vec3; 3] {
        self.indices[i].map(|k| self.positions[k as usize])
    }

    /// Unit geometric normal of triangle `i` (always defined: degenerate ones were dropped).
    #[inline]
    pub fn face_normal(&self, i: usize) -> Vec3 {
        let [a, b, c] = self.vertices(i);
        face_normal(a, b, c).unwrap_or(Vec3::Z)
    }

    /// Centroid of triangle `i`.
    #[inline]
    pub fn centroid(&self, i: usize) -> Vec3 {
        let [a, b, c] = self.vertices(i);
        centroid(a, b, c)
    }

    /// Smallest box around all vertices (f64 min/max of the f32 positions).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in &self.positions {
            lo = lo.min(p.as_dvec3());
            hi = hi.max(p.as_dvec3());
        }
        (lo.as_vec3(), hi.as_vec3())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Vec<Vec3> {
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y]
    }

    #[test]
    fn winding_gives_the_front_normal() {
        let m = TriangleMesh::new("q", quad(), None, None, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        assert_eq!(m.face_normal(0), Vec3::Z);
        assert_eq!(m.face_normal(1), Vec3::Z);
        assert!((m.centroid(0) - Vec3::new(2.0 / 3.0, 1.0 / 3.0, 0.0)).length() < 1e-7);
    }

    #[test]
    fn degenerates_are_skipped_and_counted() {
        let mut p = quad();
        p.push(Vec3::new(2.0, 0.0, 0.0)); // 4: collinear with 0 and 1
        p.push(Vec3::new(f32::NAN, 0.0, 0.0)); // 5
        let tris = vec![[0, 1, 2], [0, 1, 4], [0, 0, 3], [0, 5, 2], [0, 2, 3]];
        let m = TriangleMesh::new("d", p.clone(), None, None, tris.clone()).unwrap();
        assert_eq!((m.triangle_count(), m.degenerate_skipped, m.bad_normals_skipped), (2, 3, 0));
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
        // a zero or NaN vertex normal drops the triangles that use it
        let mut n = vec![Vec3::Z; 6];
        n[3] = Vec3::ZERO;
        n[1] = Vec3::new(0.0, f32::NAN, 1.0);
        let m = TriangleMesh::new("d", p, Some(n), None, vec![[0, 1, 2], [0, 2, 3], [0, 2, 4]]).unwrap();
        assert_eq!((m.triangle_count(), m.degenerate_skipped, m.bad_normals_skipped), (1, 2, 2));
        // a tiny but real triangle is kept
        let s = 1e-18;
        let m =
            TriangleMesh::new("t", vec![Vec3::ZERO, Vec3::X * s, Vec3::Y * s], None, None, vec![[0, 1, 2]])
                .unwrap();
        assert_eq!(m.triangle_count(), 1);
    }

    #[test]
    fn flipping_turns_both_normals() {
        let m =
            TriangleMesh::new("q", quad(), Some(vec![Vec3::Z; 4]), None, vec![[0, 1, 2]]).unwrap().flipped();
        assert_eq!(m.face_normal(0), -Vec3::Z);
        assert_eq!(m.normals.unwrap()[0], -Vec3::Z);
    }

    #[test]
    fn out_of_range_index_is_an_error_naming_the_triangle() {
        let e = TriangleMesh::new("bunny.ply", quad(), None, None, vec![[0, 1, 2], [0, 2, 4]]).unwrap_err();
        assert!(e.to_string().contains("bunny.ply: triangle 1 refers to vertex 4"), "{e}");
        assert!(TriangleMesh::new("x", quad(), Some(vec![Vec3::Z; 3]), None, vec![]).is_err());
    }

    #[test]
    fn mirroring_keeps_the_front_side() {
        let m = TriangleMesh::new("q", quad(), Some(vec![Vec3::Z; 4]), None, vec![[0, 1, 2]]).unwrap();
        let mirror = Transform::scale(DVec3::new(1.0, 1.0, -1.0)).unwrap();
        let w = m.clone().transformed(&mirror).unwrap();
        // the vertex normals flip with the mirror; the face normal must agree with them
        assert_eq!(w.normals.as_ref().unwrap()[0], -Vec3::Z);
        assert_eq!(w.face_normal(0), -Vec3::Z);
        let mirror_x = Transform::scale(DVec3::new(-1.0, 1.0, 1.0)).unwrap();
        let w = m.transformed(&mirror_x).unwrap();
        assert_eq!(w.normals.as_ref().unwrap()[0], Vec3::Z);
        assert_eq!(w.face_normal(0), Vec3::Z);
    }
}
