//! The canonical object-space shapes of Mitsuba 3 that prism places by a transform, as point
//! sets: the corners of the rectangle `[−1, 1]² × {0}` and the cube `[−1, 1]³`, a polygon around
//! the unit disk, and the cube as a triangle mesh. Whatever bounds these points bounds the
//! transformed shape (`plan::shadows`), and the renderer meshes the cube from the same corners.

use glam::{DVec3, Vec3};

use super::mesh::TriangleMesh;
use crate::error::InputError;

/// The cube's corners: corner `k` has x, y, z = ±1 by bits 0, 1, 2 of `k` (0 → −1).
pub const CUBE_CORNERS: [DVec3; 8] = {
    const fn sign(k: usize, bit: usize) -> f64 {
        if k & bit == 0 { -1.0 } else { 1.0 }
    }
    let mut c = [DVec3::ZERO; 8];
    let mut k = 0;
    while k < 8 {
        c[k] = DVec3::new(sign(k, 1), sign(k, 2), sign(k, 4));
        k += 1;
    }
    c
};

/// The rectangle's corners, counter-clockwise seen from +z.
pub const RECTANGLE_CORNERS: [DVec3; 4] = [
    DVec3::new(-1.0, -1.0, 0.0),
    DVec3::new(1.0, -1.0, 0.0),
    DVec3::new(1.0, 1.0, 0.0),
    DVec3::new(-1.0, 1.0, 0.0),
];

/// A regular `n`-gon circumscribed about the unit disk (its vertices at radius 1/cos(π/n)), so
/// its convex hull contains the disk.
pub fn disk_polygon(n: usize) -> Vec<DVec3> {
    (0..n)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / n as f64;
            DVec3::new(a.cos(), a.sin(), 0.0) / (std::f64::consts::PI / n as f64).cos()
        })
        .collect()
}

/// Mitsuba's `cube`: [−1, 1]³ as 12 triangles wound counter-clockwise seen from outside.
pub fn cube_mesh() -> Result<TriangleMesh, InputError> {
    let p: Vec<Vec3> = CUBE_CORNERS.iter().map(|c| c.as_vec3()).collect();
    // each face as a quad (a, b, c, d) counter-clockwise from outside
    let quads = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
    let tris = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    TriangleMesh::new("cube", p, None, None, tris)
}
