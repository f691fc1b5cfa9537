//! Scene objects → the geometry room's [`World`] (object `i` of the scene is shape `i`).
//!
//! Meshes are loaded here (OBJ or PLY by extension) and placed in world space; `cube` is
//! Mitsuba's [−1, 1]³ as 12 triangles; an analytic sphere shaded `flat` or `gouraud` is replaced
//! by a UV sphere of `sphere_segments` (the lecture's shading modes need facets and vertices).
//! The BVH is built only when some object is a mesh.

use glam::{DMat4, DQuat, DVec3, Vec3};

use crate::error::{Error, InputError};
use crate::geometry::canonical::cube_mesh;
use crate::geometry::{
    AnalyticShape, Shape, ShapeKind, Transform, TriangleMesh, World, load_obj, load_ply, uv_sphere,
};
use crate::scene::{MeshNormals, Object, Scene, ShapeDesc};

/// The rotation + translation taking the canonical plane (z = 0, normal +z) to the plane
/// through `point` with unit `normal`.
fn plane_frame(point: DVec3, normal: DVec3) -> DMat4 {
    DMat4::from_rotation_translation(DQuat::from_rotation_arc(DVec3::Z, normal.normalize()), point)
}

fn mesh_of(scene: &Scene, o: &Object) -> Result<Option<TriangleMesh>, Error> {
    let input = |e: InputError| Error::Input(e.in_file(scene.source.clone()));
    let to_world = Transform::from_dmat4(o.transform).map_err(input)?;
    let mesh = match &o.shape {
        ShapeDesc::MeshFile { path, normals } => {
            let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
            let m = match ext.as_deref() {
                Some("obj") => load_obj(path)?,
                Some("ply") => load_ply(path)?,
                _ => {
                    return Err(input(InputError::msg(format!(
                        "mesh `{}`: prism reads .obj and .ply",
                        path.display()
                    ))));
                }
            };
            let m = match normals {
                MeshNormals::File => m,
                MeshNormals::Smooth => m.with_angle_weighted_normals(),
                MeshNormals::Face => m.with_face_normals(),
            };
            m.transformed(&to_world).map_err(input)?
        }
        ShapeDesc::Cube => cube_mesh().map_err(input)?.transformed(&to_world).map_err(input)?,
        ShapeDesc::Sphere { center, radius } => match o.tessellation(&scene.settings) {
            // poles along the object's +y (the scene's up), as a globe stands
            Some(seg) => {
                let place =
                    DMat4::from_translation(*center) * DMat4::from_rotation_x(-std::f64::consts::FRAC_PI_2);
                let t = Transform::from_dmat4(o.transform * place).map_err(input)?;
                uv_sphere(Vec3::ZERO, *radius as f32, seg).transformed(&t).map_err(input)?
            }
            None => return Ok(None),
        },
        _ => return Ok(None),
    };
    Ok(Some(if o.flip_normals { mesh.flipped() } else { mesh }))
}

/// Build the geometry of `scene`.
pub fn build(scene: &Scene) -> Result<World, Error> {
    let mut shapes = Vec::with_capacity(scene.objects.len());
    for o in &scene.objects {
        if let Some(m) = mesh_of(scene, o)? {
            shapes.push(Shape::Mesh(m));
            continue;
        }
        let local = match &o.shape {
            ShapeDesc::Sphere { center, radius } => (
                ShapeKind::Sphere,
                DMat4::from_translation(*center) * DMat4::from_scale(DVec3::splat(*radius)),
            ),
            ShapeDesc::Plane { point, normal } => (ShapeKind::Plane, plane_frame(*point, *normal)),
            ShapeDesc::Rectangle => (ShapeKind::Rectangle, DMat4::IDENTITY),
            ShapeDesc::Disk => (ShapeKind::Disk, DMat4::IDENTITY),
            ShapeDesc::Cube | ShapeDesc::MeshFile { .. } => unreachable!("meshes handled above"),
        };
        let t = Transform::from_dmat4(o.transform * local.1)
            .map_err(|e| Error::Input(e.in_file(scene.source.clone())))?;
        shapes.push(Shape::from(AnalyticShape::transformed(local.0, t).flipped(o.flip_normals)));
    }
    Ok(World::new(shapes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_point_outward() {
        let c = cube_mesh().unwrap();
        assert_eq!(c.triangle_count(), 12);
        for i in 0..12 {
            let n = c.face_normal(i);
            let ctr = c.centroid(i);
            assert!(n.dot(ctr) > 0.9, "face {i}: n {n} centroid {ctr}");
        }
    }
}

#[cfg(test)]
mod normal_tests {
    use super::*;

    #[test]
    fn angle_weighted_normals_of_a_cube_corner_are_the_diagonal() {
        // each corner sees three faces with a right angle each, however the quads are split
        let m = cube_mesh().unwrap().with_angle_weighted_normals();
        let ns = m.normals.as_ref().unwrap();
        for (p, n) in m.positions.iter().zip(ns) {
            let want = (*p / 3f32.sqrt()).normalize();
            assert!((*n - want).length() < 1e-6, "corner {p}: {n}");
        }
        // area weighting would tilt the corners whose faces are split differently; angle
        // weighting does not: the cube's two kinds of corners (diagonal endpoint or not) agree
        assert!(cube_mesh().unwrap().with_face_normals().normals.is_none());
    }
}
