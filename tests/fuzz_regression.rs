//! Replays the committed fuzz corpus (`tests/fuzz_corpus/<target>/`) through the fuzz
//! harness (`fuzz/harness/mod.rs`, the same functions the cargo-fuzz targets call), without
//! the fuzzer: every input must return (an error is fine), never panic. The corpus holds a few
//! dozen minimised inputs per target, including every input that once crashed or hung.
//!
//! Below the replay, each finding of the fuzz runs (and of the hand-made hostile inputs written
//! beside them) as a test of its fix.

#[path = "../fuzz/harness/mod.rs"]
mod harness;

use std::path::Path;

use glam::Vec3;
use prism::geometry::{MAX_COORDINATE, Ray, Shape, TriangleMesh, World};

fn replay(target: &str) {
    let f = harness::TARGETS.iter().find(|(name, _)| *name == target).expect("a harness target").1;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{}: only {} corpus files", dir.display(), files.len());
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let r = std::panic::catch_unwind(|| f(&data));
        assert!(r.is_ok(), "{target}: {} panicked", p.display());
    }
}

#[test]
fn toml_scene_corpus() {
    replay("toml_scene");
}

#[test]
fn mitsuba_xml_corpus() {
    replay("mitsuba_xml");
}

#[test]
fn obj_mesh_corpus() {
    replay("obj_mesh");
}

#[test]
fn ply_mesh_corpus() {
    replay("ply_mesh");
}

#[test]
fn spectrum_table_corpus() {
    replay("spectrum_table");
}

#[test]
fn every_target_has_a_corpus_test() {
    // a target added to the harness without a replay test above would go unreplayed
    let src = include_str!("fuzz_regression.rs");
    for (name, _) in harness::TARGETS {
        assert!(src.contains(&format!("replay(\"{name}\")")), "no replay test for `{name}`");
    }
}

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

fn mitsuba(text: &str) -> Result<prism::scene::mitsuba::Loaded, prism::InputError> {
    prism::scene::mitsuba::parse("big.xml", text, Path::new("/nonexistent"), &[])
}

/// Hand-made hostile inputs (written beside the fuzz runs) showed the Mitsuba reader O(n²) in the
/// number of elements: every element's line:column was found by rescanning the text from its
/// start, and every property was checked against all earlier ones of its element. 100 000
/// unnamed objects (or properties) took 110 s (144 s); now a fraction of a second, so this
/// test would hang, not pass, if either came back.
#[test]
fn the_mitsuba_reader_is_linear_in_the_number_of_elements() {
    let n = 100_000;
    let objects = "<bsdf type=\"diffuse\"/>".repeat(n);
    let e = mitsuba(&format!("<scene version=\"3.0.0\">{objects}</scene>")).unwrap_err();
    assert!(e.to_string().contains("has no <sensor>"), "{e}");
    let props: String = (0..n).map(|i| format!("<integer name=\"x{i}\" value=\"1\"/>")).collect();
    let text = format!("<scene version=\"3.0.0\"><integrator type=\"direct\">{props}</integrator></scene>");
    assert!(mitsuba(&text).is_err());
    // the "given twice" check still works, and locates both
    let twice = "<scene version=\"3.0.0\">\n<integrator type=\"direct\">\n<integer name=\"a\" value=\"1\"/>\n\
                 <integer name=\"b\" value=\"1\"/>  <integer name=\"a\" value=\"2\"/></integrator></scene>";
    let e = mitsuba(twice).unwrap_err().to_string();
    assert!(e.starts_with("big.xml:4:") && e.contains("`a` is given twice") && e.contains("line 3:1"), "{e}");
}

/// Nesting is bounded: 100 000 nested elements were read by recursion until the stack
/// overflowed (at about 4 000 on a test thread's 2 MiB); now an error at the 101st level.
#[test]
fn deeply_nested_mitsuba_elements_are_an_error_not_a_stack_overflow() {
    let nested = |n: usize| {
        format!(
            "<scene version=\"3.0.0\">{}{}</scene>",
            "<bsdf type=\"twosided\">".repeat(n),
            "</bsdf>".repeat(n)
        )
    };
    let e = mitsuba(&nested(100_000)).unwrap_err().to_string();
    assert_eq!(e, format!("big.xml:1:{}: elements nested deeper than 100 levels", 23 + 22 * 99 + 1));
    // 99 levels inside <scene> are read (and the scene is then refused for what it lacks)
    let e = mitsuba(&nested(99)).unwrap_err().to_string();
    assert!(e.contains("has no <sensor>"), "{e}");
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

/// ply_mesh found `element x 66666666662` with no properties: the reader looped over 6.7e10
/// instances that hold no data (a hang). Such an element is now skipped, in both encodings.
#[test]
fn a_ply_element_without_properties_is_skipped_whatever_its_count() {
    for format in ["ascii", "binary_little_endian"] {
        let mut ply = format!(
            "ply\nformat {format} 1.0\nelement junk 18446744073709551615\nelement vertex 3\n\
             property float x\nproperty float y\nproperty float z\nend_header\n"
        )
        .into_bytes();
        if format == "ascii" {
            ply.extend_from_slice(b"0 0 0\n1 0 0\n0 1 0\n");
        } else {
            for v in [0f32, 0., 0., 1., 0., 0., 0., 1., 0.] {
                ply.extend_from_slice(&v.to_le_bytes());
            }
        }
        let m = prism::geometry::parse_ply("junk.ply", &ply).unwrap();
        assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y], "{format}");
    }
}
