//! Geometry: rays, transforms, shapes, meshes, the BVH, intersection and shadow queries.
//! Knows nothing of spectra or BRDFs.
//!
//! * [`Ray`], [`Transform`] (f64 4×4 with inverse; composition order in its docs), [`Frame`]
//!   (the BRDF's local frame);
//! * analytic shapes ([`AnalyticShape`]: sphere, infinite plane, Mitsuba's rectangle and disk),
//!   solved in f64 in object space;
//! * triangle meshes ([`TriangleMesh`]) read from OBJ ([`load_obj`], via tobj) and PLY
//!   ([`load_ply`]: ASCII, binary little/big-endian), or tessellated ([`uv_sphere`] for flat and
//!   Gouraud shading of spheres, [`icosphere`]); degenerate triangles are skipped and counted;
//! * [`World`]: the aggregate the renderer queries: closest hit ([`World::intersect`]) and
//!   shadow rays ([`World::occluded`] toward a point, [`World::occluded_dir`] along a direction).
//!   Mesh triangles share one obvhs CWBVH, built only when the scene has meshes;
//!   [`World::intersect_packet`] answers up to eight rays from one origin at once, the analytic
//!   shapes solved and their hit records built one ray per SIMD lane ([`packet`]), the meshes
//!   through the BVH as one packet, with the bits of one query per ray;
//! * helpers for shading: [`face_normal`], [`centroid`], [`interpolate`],
//!   [`perspective_correct`], [`barycentric`].
//!
//! # Robustness
//! Each [`Hit`] carries a bound on the rounding error of its point; secondary rays leave from
//! [`offset_ray_origin`] (pbrt-v4's scheme), so no query needs a scene-scale epsilon and a
//! surface never shadows itself, even for light at grazing incidence. Triangles use the
//! watertight test of Woop, Benthin and Wald (2013): rays through shared edges and vertices never
//! slip between triangles. The BVH's box test is conservative under rounding.
//!
//! # Units
//! World units are whatever the scene uses; a ray's `t` is in units of its direction's length.

mod bound;
mod bvh;
pub mod canonical;
pub mod divisor;
mod frame;
mod hit;
mod interp;
mod mesh;
mod obj;
pub mod packet;
mod ply;
mod ray;
mod shape;
mod terminator;
mod tessellate;
mod transform;
mod triangle;
mod world;

pub use bvh::PACKET;
pub use frame::Frame;
pub use hit::{Hit, HitNeeds};
pub use interp::{barycentric, interpolate, perspective_correct};
pub use mesh::{MAX_COORDINATE, TriangleMesh, centroid, face_normal};
pub use obj::{load_obj, parse_obj};
pub use ply::{load_ply, parse_ply};
pub use ray::{MACHINE_EPSILON, Ray, SHADOW_EPSILON, gamma, offset_ray_origin, spawn_ray, spawn_ray_to};
pub use shape::{AnalyticShape, ShapeKind};
pub use terminator::hanika_shadow_origin;
pub use tessellate::{icosphere, uv_sphere};
pub use transform::Transform;
pub use triangle::{TriangleHit, WatertightRay, hit_point, intersect as intersect_triangle};
pub use world::{Occluders, Shape, SharedOrigin, World, WorldStats};

/// Read a mesh by its extension (`.obj` or `.ply`, any case).
pub fn load_mesh(path: &std::path::Path) -> crate::Result<TriangleMesh> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("obj") => load_obj(path),
        Some("ply") => load_ply(path),
        _ => Err(crate::error::InputError::new(crate::error::Location::path(path), "unknown mesh format")
            .with_hint("meshes are .obj or .ply files")
            .into()),
    }
}
