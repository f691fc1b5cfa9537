//! The fuzz harness: one function per target, shared by the cargo-fuzz targets
//! (`fuzz/fuzz_targets/*.rs`) and the replay test (`tests/fuzz_regression.rs`), so the corpus
//! the normal tests replay goes through exactly the entry points the fuzzer exercised.
//!
//! Every function takes the raw fuzz input and calls the library the way the CLI does; errors
//! are expected and ignored, a panic (or a hang, or a huge allocation, which libFuzzer reports
//! as a timeout or OOM) is the finding.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glam::{DMat4, Vec3};
use prism::geometry::{Ray, Shape, Transform, TriangleMesh, World};

/// A harness function: one fuzz input, errors ignored.
pub type Harness = fn(&[u8]);

/// The targets and their harness functions, by corpus directory name.
pub const TARGETS: &[(&str, Harness)] = &[
    ("toml_scene", toml_scene),
    ("mitsuba_xml", mitsuba_xml),
    ("obj_mesh", obj_mesh),
    ("ply_mesh", ply_mesh),
    ("spectrum_table", spectrum_table),
];

/// A per-process scratch directory (created once, left for the OS to clean): the base
/// directory scenes resolve relative files against, so that they find only what the harness
/// wrote there.
fn scratch() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("prism-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("create the fuzz scratch directory");
        d
    })
}

/// A TOML scene from text, relative files against an empty directory; a scene that loads
/// also has its geometry built (tessellation, meshes, BVH) as `prism render` does next.
pub fn toml_scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(scene) = prism::scene::toml_format::parse("fuzz.toml", text, scratch()) {
        let _ = prism::render::world::build(&scene);
    }
}

/// The byte that separates the main Mitsuba file from its include in a fuzz input.
pub const XML_SPLIT: u8 = 0;

/// A Mitsuba XML scene with an include: the input up to the first NUL byte is the main file,
/// the rest is written to `inc.xml` beside it (the seeds include it as `inc.xml`).
pub fn mitsuba_xml(data: &[u8]) {
    let (main, inc) = match data.iter().position(|&b| b == XML_SPLIT) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let Ok(text) = std::str::from_utf8(main) else { return };
    let dir = scratch().join("xml");
    std::fs::create_dir_all(&dir).expect("create the include directory");
    std::fs::write(dir.join("inc.xml"), inc).expect("write the include file");
    if let Ok(l) = prism::scene::mitsuba::parse("main.xml", text, &dir, &[]) {
        let _ = prism::render::world::build(&l.scene);
    }
}

/// What the renderer does with a loaded mesh: each normals choice, placement in the world,
/// the BVH and one ray through it.
fn use_mesh(m: TriangleMesh) {
    let _ = m.bounds();
    let _ = m.clone().with_face_normals();
    let m = m.with_angle_weighted_normals();
    let Ok(t) = Transform::from_dmat4(DMat4::from_scale(glam::DVec3::splat(2.0))) else { return };
    let Ok(m) = m.transformed(&t) else { return };
    let world = World::new(vec![Shape::Mesh(m.flipped())]);
    let _ = world.intersect(&Ray::new(Vec3::new(0.1, 0.2, -10.0), Vec3::Z));
}

/// An OBJ mesh from bytes (UTF-8 first, as `load_obj` does).
pub fn obj_mesh(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(m) = prism::geometry::parse_obj("fuzz.obj", text) {
        use_mesh(m);
    }
}

/// A PLY mesh from bytes (ASCII or binary).
pub fn ply_mesh(data: &[u8]) {
    if let Ok(m) = prism::geometry::parse_ply("fuzz.ply", data) {
        use_mesh(m);
    }
}

/// A spectrum table as CSV and as `.spd`, each column made a spectrum as the scene readers
/// and `prism xyz` do (clamped and zero outside), evaluated and integrated; and the metal
/// readers over the same text.
pub fn spectrum_table(data: &[u8]) {
    use prism::spectrum::OutOfRange;
    use prism::spectrum::table::{parse_csv, parse_spd};
    use prism::spectrum::tabulated::Tabulated;
    let Ok(text) = std::str::from_utf8(data) else { return };
    for table in [parse_csv("fuzz.csv", text), parse_spd("fuzz.spd", text)].into_iter().flatten() {
        for col in &table.columns {
            for rule in [OutOfRange::Clamp, OutOfRange::Zero] {
                let Ok(t) = Tabulated::new(table.lambda.clone(), col.clone(), rule) else { continue };
                for l in [300.0, 360.0, 555.5, 830.0, 1e9] {
                    let _ = t.eval(l);
                }
                let _ = t.integral(360.0, 830.0);
                let _ = t.scaled(2.0).integral(-1e300, 1e300);
            }
        }
    }
    let _ = prism::spectrum::metals::from_csv_text("fuzz", "fuzz.csv", text);
    let _ = prism::spectrum::metals::from_spd_texts("fuzz", "eta.spd", text, "k.spd", text);
    let _ = prism::scene::spectrum_spec::parse_pairs_str(text);
}
