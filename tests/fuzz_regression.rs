//! Inputs the fuzz runs (and hand-made hostile inputs written beside them) found to crash or
//! hang a reader, each as a test of its fix.

use glam::Vec3;
use prism::geometry::{MAX_COORDINATE, Ray, Shape, TriangleMesh, World};

/// ply_mesh found a binary PLY with vertices near 1e31: the BVH build (obvhs) overflowed its
/// f32 surface areas and indexed out of bounds. Such triangles are now skipped and counted as
/// degenerate, and the rest of the mesh builds and is hit.
#[test]
fn triangles_beyond_the_coordinate_limit_are_skipped_and_the_bvh_builds() {
    for far in [1e20f32, 7.7e31, 3e38] {
        let positions = vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(-far, -far, -far),
            Vec3::new(far, -far, far),
            Vec3::new(0.0, far, -far),
        ];
        let m = TriangleMesh::new("far", positions, None, None, vec![[0, 1, 2], [3, 4, 5]]).unwrap();
        assert_eq!((m.triangle_count(), m.degenerate_skipped), (1, 1), "far {far}");
        let w = World::new(vec![Shape::Mesh(m)]);
        assert!(w.intersect(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z)).is_some());
    }
    // the limit itself is kept
    let l = MAX_COORDINATE;
    let positions = vec![Vec3::new(-l, -l, 0.0), Vec3::new(l, -l, 0.0), Vec3::new(0.0, l, 0.0)];
    let m = TriangleMesh::new("edge", positions, None, None, vec![[0, 1, 2]]).unwrap();
    assert_eq!((m.triangle_count(), m.degenerate_skipped), (1, 0));
    let w = World::new(vec![Shape::Mesh(m)]);
    assert!(w.intersect(&Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z)).is_some());
}

/// ply_mesh found a header with two `vertex` elements, the first with normals and the second
/// without: reading the second vertex's normal unwrapped a missing property index (a panic).
/// A second `vertex` element is now an error.
#[test]
fn a_ply_with_two_vertex_elements_is_an_error() {
    let ply =
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
                property float nx\nproperty float ny\nproperty float nz\nelement vertex 1\nproperty float x\n\
                property float y\nproperty float z\nend_header\n0 0 0 0 0 1\n1 0 0\n";
    let e = prism::geometry::parse_ply("two.ply", ply).unwrap_err().to_string();
    assert_eq!(e, "two.ply: the header declares `element vertex` twice");
}
