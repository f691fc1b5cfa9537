//! `prism render` from the outside: outputs, stats, and bad scenes (conventions §6: exit 2 and
//! one line `error: FILE:LINE:COL: what (hint)`, never a panic or a partial output file).

use std::path::{Path, PathBuf};

#[path = "common/cli.rs"]
mod cli;
use cli::{SPHERE_100W, prism};

fn tmpdir(name: &str) -> PathBuf {
    cli::scratch("cli-render", name)
}

fn run_scene(dir: &Path, text: &str, extra: &[&str]) -> (i32, String, PathBuf) {
    let scene = dir.join("s.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("o.png");
    let o =
        prism().arg("render").arg(&scene).arg("-o").arg(&out).arg("--quiet").args(extra).output().unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).to_string(), out)
}

#[test]
fn renders_png_and_exr_with_stats() {
    let d = tmpdir("good");
    let (code, err, png) = run_scene(&d, SPHERE_100W, &["--stats", d.join("s.json").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(png.exists());
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["camera_rays"], 24 * 16);
    assert_eq!(stats["bvh_built"], false);
    assert_eq!(stats["skipped"]["bvh"], 1);
    let exr = d.join("o.exr");
    let o = prism()
        .args(["render"])
        .arg(d.join("s.toml"))
        .arg("-o")
        .arg(&exr)
        .args(["--quiet", "--half", "--xyz"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = prism::output::exr_out::read(&exr).unwrap();
    assert_eq!((img.width, img.height), (24, 16));
    let xyz = img.xyz.as_ref().unwrap();
    // the PNG again, 11 EV brighter so the dark sphere's pixels span the 8-bit range
    let bright = d.join("bright.png");
    let o = prism()
        .args(["render"])
        .arg(d.join("s.toml"))
        .arg("-o")
        .arg(&bright)
        .args(["--quiet", "--exposure", "11"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = prism::output::read::read_linear(&bright).unwrap();
    // pixel values against the closed form of the lit Lambertian sphere (one sample per pixel,
    // at its centre): L = (ρ/π) I cosθ / d² with I(λ) = Φ S(λ) / (4π ∫S), S = D65 (the default)
    let sc = prism::scene::load(&d.join("s.toml")).unwrap();
    let d65 = prism::spectrum::data::illuminant_spectrum("D65").unwrap();
    let s_xyz = prism::spectrum::sum_1nm_xyz(prism::colour::Observer::Cie1931_2, &[&d65]);
    let s_int: f64 =
        (0..=470).map(|i| d65.eval(360.0 + i as f64) * if i == 0 || i == 470 { 0.5 } else { 1.0 }).sum();
    let light = glam::DVec3::new(2.0, 2.0, 3.0);
    let mut checked = 0;
    for (px, py) in [(12, 8), (13, 7), (10, 9), (14, 6)] {
        let (o, dir) = sc.camera.ray(px as f64 + 0.5, py as f64 + 0.5);
        let dir = dir.normalize();
        let b = o.dot(dir);
        let t = -b - (b * b - o.length_squared() + 1.0).sqrt();
        let p = o + dir * t;
        let (l, dist2) = ((light - p).normalize(), (light - p).length_squared());
        let want = s_xyz
            * (0.5 / std::f64::consts::PI * 100.0 / (4.0 * std::f64::consts::PI * s_int) * p.dot(l) / dist2);
        let i = py * 24 + px;
        let got = glam::DVec3::from(xyz[i].map(f64::from));
        // the EXR is half precision (11-bit mantissa): measured ≤ 3.8e-4 of the largest channel
        assert!(
            (got - want).abs().max_element() <= 5e-4 * want.max_element(),
            "EXR XYZ pixel ({px}, {py}): {got} vs {want}"
        );
        // within the PNG's 8-bit rounding, unclipped
        let rgb = prism::colour::srgb::xyz_to_linear_srgb(want) * 2048.0;
        assert!(rgb.max_element() < 0.95 && rgb.min_element() > 0.05, "{rgb}");
        for c in 0..3 {
            let (e, g) = (
                prism::colour::srgb::encode(rgb[c].clamp(0.0, 1.0)),
                prism::colour::srgb::encode(png.rgb[i][c] as f64),
            );
            assert!((e - g).abs() <= 0.5 / 255.0 + 1e-6, "PNG pixel ({px}, {py}) channel {c}: {g} vs {e}");
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
    assert!(img.metadata.iter().any(|(k, _)| k == "prism:plan_hash"));
    // no temporary file is left beside the outputs
    for e in std::fs::read_dir(&d).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!n.contains("prism-tmp"), "left {n}");
    }
}

#[test]
fn bad_scenes_exit_2_with_located_messages() {
    let d = tmpdir("bad");
    let cases: Vec<(String, &str)> = vec![
        (SPHERE_100W.replace("[camera]", "[camera"), "s.toml:2:"),
        (
            SPHERE_100W.replace("model = \"lambert\"", "model = \"lamberr\""),
            "unknown BRDF model `lamberr` (did you mean `lambert`?)",
        ),
        (SPHERE_100W.replace("radius = 1", "radus = 1"), "unknown field `radus` (did you mean `radius`?)"),
        (SPHERE_100W.replace("radius = 1", "radius = -1"), "`radius` must be positive, found -1"),
        (SPHERE_100W.replace("power_w = 100", "power_w = -5"), "`power_w` must be ≥ 0, found -5"),
        (SPHERE_100W.replace("[24, 16]", "[-24, 16]"), "resolution -24×16 must be positive"),
        (SPHERE_100W.replace("radius = 1", "radius = nan"), "`radius` is NaN, not a finite number"),
        (SPHERE_100W.replace("albedo = 0.5", "albedo = 1.5"), "outside [0, 1]"),
        (SPHERE_100W.replace("albedo = 0.5", "albdo = 0.5"), "did you mean `albedo`?"),
        (SPHERE_100W.replace("[24, 16]", "[65536, 65536]"), "needs about"),
        (SPHERE_100W.replace("material = \"m\"", "material = \"n\""), "unknown material `n`"),
        (
            SPHERE_100W.replace("power_w = 100", "power_w = 100\nradius_m = -0.1"),
            "s.toml:11:12: `radius_m` is -0.1; it must be finite and ≥ 0 (metres)",
        ),
        (
            SPHERE_100W.replace("power_w = 100", "power_w = 100\nradius_m = nan"),
            "s.toml:11:12: `radius_m` is NaN; it must be finite and ≥ 0",
        ),
        (
            SPHERE_100W.replace(
                "type = \"point\"\nposition = [2, 2, 3]\npower_w = 100",
                "type = \"directional\"\ndirection = [0, 0, -1]\nirradiance_scale = 1\nradius_m = 0.1",
            ),
            "s.toml:11:12: `radius_m` is for point lights",
        ),
    ];
    for (text, want) in cases {
        let (code, err, out) = run_scene(&d, &text, &[]);
        assert_eq!(code, 2, "expected exit 2 for `{want}`, got {code}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "one line expected: {err}");
        assert!(lines[0].starts_with("error: "), "{err}");
        assert!(err.contains(want), "expected `{want}` in: {err}");
        assert!(!out.exists(), "a failed render wrote {}", out.display());
    }
    // positions point at the offending value
    let (_, err, _) = run_scene(&d, &SPHERE_100W.replace("radius = 1", "radius = -1"), &[]);
    assert!(err.contains("s.toml:18:10:"), "{err}");
}

#[test]
fn bad_flags_exit_2() {
    let d = tmpdir("flags");
    for (args, want) in [
        (vec!["--spp", "0"], "--spp"),
        (vec!["--spectral", "grid:3"], "grid step 3 nm is not supported"),
        (vec!["--spectral", "magic"], "unknown spectral mode"),
        (vec!["--threads", "0"], "--threads"),
    ] {
        let (code, err, _) = run_scene(&d, SPHERE_100W, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let o = prism().args(["render", "missing.toml", "-o", "x.png"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = prism().args(["render"]).arg(d.join("s.toml")).args(["-o", "x.jpg"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".exr or .png"));
}

#[test]
fn render_notes_the_spike_only_when_some_light_has_no_radius() {
    let d = tmpdir("spike-note");
    let htsg = SPHERE_100W.replace(
        "model = \"lambert\"\nalbedo = 0.5",
        "model = \"htsg\"\nmetal = \"Al\"\nsigma0_um = 0.05\ntau_um = 1.0",
    );
    let note = |text: &str| {
        let scene = d.join("s.toml");
        std::fs::write(&scene, text).unwrap();
        let o = prism().arg("render").arg(&scene).arg("-o").arg(d.join("o.png")).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).lines().filter(|l| l.contains("delta lobe")).count()
    };
    assert_eq!(note(&htsg), 1, "radius 0: a note");
    let with = htsg.replace("power_w = 100", "power_w = 100\nradius_m = 0.2");
    assert_eq!(note(&with), 0, "every light has a radius: no note");
    let two = format!("{with}\n[[lights]]\ntype = \"point\"\nposition = [-2, 2, 3]\npower_w = 50\n");
    assert_eq!(note(&two), 1, "one light without a radius: a note");
}

/// `--simd baseline` and the default (AVX2 where the CPU has it) write the same bytes: the lane
/// kernels (camera-ray packets over every analytic kind, the conductor tables of `auto`) give
/// the scalar code's bits in either copy. Copper spheres (Mitsuba fixture), the lecture scene
/// and an area-lit copper sphere, in `auto` and a Monte Carlo mode, at spp 3 (partial packets).
/// `--stats` names the copy that ran; an unknown value is a usage error (exit 2).
#[test]
fn simd_copies_write_the_same_bytes() {
    let d = tmpdir("simd");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenes = [
        "tests/fixtures/mitsuba/cu_spheres.xml",
        "scenes/lecture.toml",
        "tests/fixtures/mitsuba/area_copper.xml",
    ];
    let render = |scene: &str, mode: &str, simd: &str| {
        let out = d.join(format!("{}_{mode}_{simd}.exr", scene.replace('/', "_")));
        let stats = out.with_extension("json");
        let o = prism()
            .arg("render")
            .arg(root.join(scene))
            .arg("-o")
            .arg(&out)
            .args(["--quiet", "--width", "40", "--height", "24", "--spp", "3", "--spectral", mode])
            .args(["--simd", simd, "--stats"])
            .arg(&stats)
            .output()
            .unwrap();
        assert!(o.status.success(), "{scene} {mode} {simd}: {}", String::from_utf8_lossy(&o.stderr));
        let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        (std::fs::read(&out).unwrap(), s["simd"].as_str().unwrap().to_string())
    };
    for scene in scenes {
        for mode in ["auto", "hero:4"] {
            let (auto, ran) = render(scene, mode, "auto");
            let (base, ran_base) = render(scene, mode, "baseline");
            assert!(auto == base, "{scene} {mode}: the {ran} and baseline images differ");
            assert_eq!(ran_base, "baseline");
            assert_eq!(ran, prism::simd::level().name(), "the default is the widest copy");
        }
    }
    let o = prism()
        .args(["render", "scenes/lecture.toml", "-o"])
        .arg(d.join("x.png"))
        .args(["--simd", "avx9"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!d.join("x.png").exists());
}
