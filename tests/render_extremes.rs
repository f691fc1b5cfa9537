//! Extreme but valid scenes: each renders finite, non-negative pixels, or is refused with a
//! clear message (docs/stability.md). 32×32 pixels, 1–2 spp, so the file runs in seconds.

use std::path::{Path, PathBuf};
use std::process::Command;

use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};

#[path = "common/cli.rs"]
mod cli;

fn tmpdir(name: &str) -> PathBuf {
    cli::scratch("extremes", name)
}

/// A 32×32 scene: camera, one point light, `materials` and `objects` (TOML fragments).
fn scene_text(camera: &str, light: &str, materials: &str, objects: &str) -> String {
    format!(
        "[camera]\n{camera}\nresolution = [32, 32]\n\n[render]\nspp = 2\n\n[[lights]]\ntype = \"point\"\n\
         spectrum = \"D65\"\n{light}\n\n{materials}\n\n{objects}\n"
    )
}

const CAMERA: &str = "position = [0, 0, 4]\nlook_at = [0, 0, 0]\nfov = 40";
const LIGHT: &str = "position = [2, 3, 4]\nintensity_scale = 10";
const SPHERE: &str = "[[objects]]\nshape = \"sphere\"\nradius = 1\nmaterial = \"m\"";

fn parse_in(dir: &Path, text: &str) -> Scene {
    scene::toml_format::parse("t.toml", text, dir).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Render and check every pixel: finite and non-negative. Returns (largest Y, lit pixels).
fn render_checked(sc: &Scene, what: &str) -> (f64, usize) {
    let out = render::render(sc, &RenderOptions::default()).unwrap_or_else(|e| panic!("{what}: {e}"));
    let (mut max_y, mut lit) = (0.0f64, 0);
    for p in &out.film.xyz {
        assert!(p.is_finite() && p.min_element() >= 0.0, "{what}: pixel {p:?}");
        max_y = max_y.max(p.y);
        lit += usize::from(p.y > 0.0);
    }
    (max_y, lit)
}

fn material(model: &str) -> String {
    format!("[materials.m]\n{model}")
}

#[test]
fn extreme_roughness_and_index_conductors_render() {
    let dir = tmpdir("conductors");
    for (what, m, must_light) in [
        (
            "Beckmann α = 1e-6",
            "model = \"cook-torrance\"\npreset = \"mitsuba\"\nfresnel = \"conductor\"\nmetal = \"Au\"\n\
             distribution = \"beckmann\"\nalpha = 1e-6",
            false,
        ),
        (
            "GGX α = 10",
            "model = \"cook-torrance\"\npreset = \"mitsuba\"\nfresnel = \"conductor\"\nmetal = \"Au\"\n\
             distribution = \"ggx\"\nalpha = 10",
            true,
        ),
        (
            "n = 0.001, k = 1000",
            "model = \"cook-torrance\"\npreset = \"mitsuba\"\nfresnel = \"conductor\"\neta = 0.001\nk = 1000\n\
             distribution = \"ggx\"\nalpha = 0.3",
            true,
        ),
        ("Ward α = 1e-6", "model = \"ward\"\nalpha_x = 1e-6\nalpha_y = 1e-6\nrho_d = 0", false),
        ("Phong α = 1e7", "model = \"phong-normalized\"\nalpha = 1e7\nalbedo = 0.2", true),
        ("HTSG τ = 1e-3 µm", "model = \"htsg\"\nsigma0_um = 1e-3\ntau_um = 1e-3", false),
    ] {
        let sc = parse_in(&dir, &scene_text(CAMERA, LIGHT, &material(m), SPHERE));
        let (max_y, lit) = render_checked(&sc, what);
        if must_light {
            assert!(max_y > 0.0 && lit > 50, "{what}: black ({lit} lit, max Y {max_y})");
        }
    }
}

#[test]
fn lights_touching_and_inside_geometry_render() {
    let dir = tmpdir("lights");
    let lambert = material("model = \"lambert\"\nalbedo = 0.5");
    let plane = "[[objects]]\nshape = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\nmaterial = \"m\"";
    let above = "position = [0, 1e-6, 0]\nintensity_scale = 1";
    let cam = "position = [0, 2, 2]\nlook_at = [0, 0, 0]\nfov = 40";
    let (max_y, _) =
        render_checked(&parse_in(&dir, &scene_text(cam, above, &lambert, plane)), "light 1e-6 above");
    // E = I/d² = 1e12 at the foot of the light: large, finite
    assert!(max_y.is_finite());
    let inside = "position = [0, 0, 0]\nintensity_scale = 1";
    let (max_y, _) =
        render_checked(&parse_in(&dir, &scene_text(CAMERA, inside, &lambert, SPHERE)), "light inside");
    assert_eq!(max_y, 0.0, "a light inside an opaque sphere lights nothing outside");
    // a light exactly on a surface point
    let on = "position = [0, 0, 1]\nintensity_scale = 1";
    render_checked(&parse_in(&dir, &scene_text(CAMERA, on, &lambert, SPHERE)), "light on the surface");
}

#[test]
fn cameras_inside_and_grazing_render() {
    let dir = tmpdir("cameras");
    let two = material("model = \"lambert\"\nalbedo = 0.5\ntwosided = true");
    let cam_in = "position = [0, 0, 0.5]\nlook_at = [0, 0, -1]\nfov = 90";
    let light_in = "position = [0, 0.5, 0]\nintensity_scale = 1";
    let big = "[[objects]]\nshape = \"sphere\"\nradius = 2\nmaterial = \"m\"";
    let (_, lit) = render_checked(&parse_in(&dir, &scene_text(cam_in, light_in, &two, big)), "camera inside");
    assert_eq!(lit, 32 * 32, "a two-sided sphere seen and lit from inside fills the image");
    let one = material("model = \"lambert\"\nalbedo = 0.5");
    render_checked(&parse_in(&dir, &scene_text(cam_in, light_in, &one, big)), "camera inside, one-sided");
    let graze = "position = [0, 1e-6, 0]\nlook_at = [0, 1e-6, -1]\nfov = 60";
    let plane = "[[objects]]\nshape = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\nmaterial = \"m\"";
    let light = "position = [0, 5, -5]\nintensity_scale = 10";
    let (_, lit) = render_checked(&parse_in(&dir, &scene_text(graze, light, &one, plane)), "grazing camera");
    assert!(lit > 0, "the plane below the horizon line is seen");
}

#[test]
fn degenerate_and_nan_normal_triangles_render() {
    let dir = tmpdir("triangles");
    // a good triangle, a zero-area one (collinear), a sliver 1e-7 wide, and a triangle whose
    // vertex normals are NaN or zero
    let obj = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nv 0 0 0\nv 1 1 0\nv 2 2 0\nv 0 0 0.1\nv 1 0 0.1\nv 0.5 1e-7 0.1\n\
               v -1 0 0.2\nv 0 0 0.2\nv -0.5 1 0.2\nvn 0 0 1\nvn nan nan nan\nvn 0 0 0\n\
               f 1//1 2//1 3//1\nf 4//1 5//1 6//1\nf 7//1 8//1 9//1\nf 10//2 11//3 12//2\n";
    std::fs::write(dir.join("t.obj"), obj).unwrap();
    let mesh = "[[objects]]\nshape = \"mesh\"\nfile = \"t.obj\"\nmaterial = \"m\"";
    let lambert = material("model = \"lambert\"\nalbedo = 0.5");
    std::fs::write(dir.join("t.toml"), scene_text(CAMERA, LIGHT, &lambert, mesh)).unwrap();
    match scene::load(&dir.join("t.toml")) {
        Ok(sc) => {
            let (_, lit) = render_checked(&sc, "degenerate triangles");
            assert!(lit > 0, "the good triangle renders");
        }
        Err(e) => {
            let m = e.to_string();
            assert!(
                m.contains("t.obj") && m.contains("normal"),
                "a refusal names the file and the normal: {m}"
            );
        }
    }
}

#[test]
fn strong_lights_render_or_are_refused_with_exit_2() {
    let dir = tmpdir("strong");
    let lambert = material("model = \"lambert\"\nalbedo = 0.5");
    let light = |s: &str| format!("position = [2, 3, 4]\nintensity_scale = {s}");
    let (y1, _) = render_checked(&parse_in(&dir, &scene_text(CAMERA, &light("1"), &lambert, SPHERE)), "1 W");
    let (y30, _) =
        render_checked(&parse_in(&dir, &scene_text(CAMERA, &light("1e30"), &lambert, SPHERE)), "1e30");
    assert!((y30 / (1e30 * y1) - 1.0).abs() < 1e-9, "linear in the intensity: {y30} vs {y1}");
    // 1e100 and 1e308 overflow f32 output: refused, exit 2, one line, no image written
    for s in ["1e100", "1e308"] {
        let path = dir.join(format!("s{s}.toml"));
        std::fs::write(&path, scene_text(CAMERA, &light(s), &lambert, SPHERE)).unwrap();
        let img = dir.join(format!("s{s}.exr"));
        let o = Command::new(env!("CARGO_BIN_EXE_prism"))
            .arg("render")
            .arg(&path)
            .arg("-o")
            .arg(&img)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{s}: {err}");
        assert!(err.starts_with("error: ") && err.contains("overflow"), "{s}: {err}");
        assert_eq!(err.lines().filter(|l| l.starts_with("error")).count(), 1, "{err}");
        assert!(!img.exists(), "{s}: no image is written");
    }
}
