//! The lecture's shading modes for triangle meshes (and spheres tessellated for them):
//!
//! * **flat**: one full evaluation per triangle at its centroid with the face normal, viewed
//!   from the camera position; every pixel of the face shows that value (constant per face);
//! * **Gouraud**: full evaluations at the vertices (vertex normals; area-weighted face normals
//!   when the mesh has none), interpolated in XYZ with the hit's barycentrics. The hit's
//!   barycentrics are those of the 3D surface point, i.e. already perspective-correct.
//!   Shadows are per vertex (the classic look, default) or per pixel (`gouraud_shadows =
//!   "pixel"`: vertices store each light unshadowed; the pixel tests each light's shadow ray);
//! * **Phong**: per-pixel evaluation with interpolated normals (in `integrator`).
//!
//! Face and vertex values are computed lazily the first time a camera ray hits their triangle
//! and cached for the frame (`OnceLock`: whichever thread comes first computes the same value,
//! so images stay deterministic). They always use a deterministic spectral rule: the scene's
//! own for `auto`, `grid:Δ` and `quadrature:K`, and `auto` (the plan) when pixels use Monte
//! Carlo wavelengths. Planes, rectangles and disks have no facets or vertices and are shaded
//! per pixel in every mode.

use std::sync::OnceLock;

use glam::{DVec3, Vec2, Vec3};

use super::estimator::{LightQuery, Wavelengths};
use super::integrator::{Context, Shadows};
use super::spectral::Scratch;
use super::stats::Counters;
use crate::geometry::{Frame, Hit, TriangleMesh, World};
use crate::scene::{GouraudShadows, Scene, ShadingMode};

/// How one object's surface is shaded, with its caches.
#[derive(Debug)]
pub enum Surface {
    /// Per-pixel evaluation with the interpolated (or analytic) normal.
    Phong,
    /// One evaluation per triangle, at its centroid with the face normal.
    Flat {
        /// Per triangle: its XYZ, computed on first use.
        faces: Vec<OnceLock<DVec3>>,
    },
    /// Evaluations at the vertices, interpolated with the hit's barycentrics.
    Gouraud {
        /// Per vertex: XYZ per light, then the ambient XYZ.
        vertices: Vec<OnceLock<Box<[DVec3]>>>,
        /// Per vertex: the normal the vertex is evaluated with.
        normals: Vec<Vec3>,
        /// Shadows at the vertices or per pixel.
        shadows: GouraudShadows,
    },
}

/// Area-weighted vertex normals of a mesh without its own.
fn vertex_normals(m: &TriangleMesh) -> Vec<Vec3> {
    if let Some(n) = &m.normals {
        return n.clone();
    }
    let mut acc = vec![DVec3::ZERO; m.positions.len()];
    for tri in &m.indices {
        let [a, b, c] = tri.map(|i| m.positions[i as usize].as_dvec3());
        let n = (b - a).cross(c - a); // length = 2 × area
        for &i in tri {
            acc[i as usize] += n;
        }
    }
    acc.into_iter().map(|n| n.normalize_or_zero().as_vec3()).collect()
}

impl Surface {
    /// One entry per scene object.
    pub fn for_scene(scene: &Scene, world: &World) -> Vec<Surface> {
        (0..scene.objects.len())
            .map(|i| {
                let Some(mesh) = world.mesh(i as u32) else { return Surface::Phong };
                match scene.objects[i].shading_mode(&scene.settings) {
                    ShadingMode::Phong => Surface::Phong,
                    ShadingMode::Flat => {
                        Surface::Flat { faces: (0..mesh.indices.len()).map(|_| OnceLock::new()).collect() }
                    }
                    ShadingMode::Gouraud => Surface::Gouraud {
                        vertices: (0..mesh.positions.len()).map(|_| OnceLock::new()).collect(),
                        normals: vertex_normals(mesh),
                        shadows: scene.settings.gouraud_shadows,
                    },
                }
            })
            .collect()
    }
}

/// Full evaluation at a surface point `p` with normal `n` (viewed from the camera): XYZ per
/// light, then ambient. Shadows are traced when `shadows` is set.
fn evaluate_point(
    ctx: &Context,
    object: u32,
    p: Vec3,
    n: Vec3,
    shadows: bool,
    scratch: &mut Scratch,
    counters: &mut Counters,
) -> Box<[DVec3]> {
    let sc = ctx.scene;
    let nl = sc.lights.len();
    let mut out = vec![DVec3::ZERO; nl + 1].into_boxed_slice();
    let cam = &sc.camera;
    let wo = match cam.projection {
        crate::scene::Projection::Perspective { .. } => (cam.position.as_vec3() - p).normalize_or_zero(),
        crate::scene::Projection::Orthographic { .. } => -cam.forward.as_vec3(),
    };
    let material = sc.objects[object as usize].material;
    let mut n = n;
    if n.dot(wo) <= 0.0 {
        if !sc.materials[material].twosided {
            return out;
        }
        n = -n;
    }
    let frame = Frame::from_normal(n);
    // a vertex or centroid lies on the mesh; its rounding error is that of one f32 transform
    let p_error = p.abs() * (4.0 * f32::EPSILON) + Vec3::splat(1e-7);
    let hit = Hit {
        t: 0.0,
        p,
        p_error,
        ng: n,
        ns: n,
        uv: Vec2::ZERO,
        dpdu: frame.x,
        object,
        primitive: 0,
        bary: Vec3::X,
    };
    let wo_l = frame.to_local(wo);
    let est = ctx.vertex_estimator();
    let mut lit = std::mem::take(&mut scratch.lit);
    let shadows = if shadows { Shadows::Now } else { Shadows::Skip };
    ctx.gather_lights(&hit, &frame, wo_l, shadows, &mut lit, counters);
    for l in &lit {
        out[l.light] = l.g
            * est.light_xyz(
                ctx.scene,
                LightQuery {
                    material,
                    brdf: ctx.plan.brdfs[material].as_ref(),
                    light: l,
                    wo: wo_l,
                    texture: None,
                },
                &Wavelengths::Fixed,
                scratch,
                counters,
            );
    }
    scratch.lit = lit;
    out[nl] = est.ambient(material, &Wavelengths::Fixed, counters);
    counters.shading.vertex_evaluations += 1;
    out
}

/// XYZ at a camera hit on a flat- or Gouraud-shaded mesh.
pub fn shade(ctx: &Context, hit: &Hit, scratch: &mut Scratch, counters: &mut Counters) -> DVec3 {
    let mesh = ctx.world.mesh(hit.object).expect("flat/Gouraud surfaces are meshes");
    let tri = mesh.indices[hit.primitive as usize];
    match ctx.surface(hit.object as usize) {
        Surface::Phong => unreachable!("phong surfaces are shaded per pixel"),
        Surface::Flat { faces } => *faces[hit.primitive as usize].get_or_init(|| {
            let i = hit.primitive as usize;
            let v = evaluate_point(
                ctx,
                hit.object,
                mesh.centroid(i),
                mesh.face_normal(i),
                true,
                scratch,
                counters,
            );
            v.iter().sum()
        }),
        Surface::Gouraud { vertices, normals, shadows } => {
            let per_pixel = *shadows == GouraudShadows::Pixel;
            let vals: [&[DVec3]; 3] = tri.map(|v| {
                &**vertices[v as usize].get_or_init(|| {
                    let (p, n) = (mesh.positions[v as usize], normals[v as usize]);
                    evaluate_point(ctx, hit.object, p, n, !per_pixel, scratch, counters)
                })
            });
            let b = hit.bary;
            let nl = ctx.scene.lights.len();
            let mut xyz = DVec3::ZERO;
            for l in 0..=nl {
                let v = vals[0][l] * b.x as f64 + vals[1][l] * b.y as f64 + vals[2][l] * b.z as f64;
                if v == DVec3::ZERO {
                    continue;
                }
                if per_pixel && l < nl {
                    let ls = ctx.scene.lights[l].sample(hit.p.as_dvec3());
                    if ctx.blocked(hit, l, &ls, counters) {
                        continue;
                    }
                }
                xyz += v;
            }
            xyz
        }
    }
}

/// The Gouraud value at barycentrics `b` of triangle `prim` of `object` (for tests: at a
/// vertex it equals that vertex's full evaluation).
pub fn gouraud_at(ctx: &Context, object: u32, prim: u32, b: Vec3) -> Option<DVec3> {
    let mesh = ctx.world.mesh(object)?;
    let [a, bb, c] = mesh.indices[prim as usize].map(|i| mesh.positions[i as usize]);
    let p = a * b.x + bb * b.y + c * b.z;
    let hit = Hit {
        t: 0.0,
        p,
        p_error: Vec3::ZERO,
        ng: mesh.face_normal(prim as usize),
        ns: mesh.face_normal(prim as usize),
        uv: Vec2::ZERO,
        dpdu: Vec3::X,
        object,
        primitive: prim,
        bary: b,
    };
    let mut scratch = ctx.scratch();
    let mut counters = Counters::default();
    Some(shade(ctx, &hit, &mut scratch, &mut counters))
}

/// The full evaluation at vertex `v` of `object` (uncached), per light summed with ambient.
pub fn vertex_value(ctx: &Context, object: u32, v: u32) -> Option<DVec3> {
    let mesh = ctx.world.mesh(object)?;
    let Surface::Gouraud { normals, shadows, .. } = ctx.surface(object as usize) else { return None };
    let mut scratch = ctx.scratch();
    let mut counters = Counters::default();
    let vals = evaluate_point(
        ctx,
        object,
        mesh.positions[v as usize],
        normals[v as usize],
        *shadows == GouraudShadows::Vertex,
        &mut scratch,
        &mut counters,
    );
    Some(vals.iter().sum())
}
