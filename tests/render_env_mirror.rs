//! A mirror under an environment map (`render::mirror`, `render::env_light`): a smooth
//! conductor reflects `F(cosθ_o, λ)·L(λ, m)`, with L the map's radiance along the mirror ray m,
//! looked up on Mitsuba's bilinear lattice as the map's light samples are:
//!
//! * a uniform map is the constant environment of the same radiance, pixel for pixel;
//! * closed forms on a plane seen at one pixel: m through a texel's lattice point sees that
//!   texel alone, m through a cell's centre the equal blend of its four corners (spectra and
//!   factors blended separately), times the complex-index Fresnel of the metal's n, k (Born &
//!   Wolf §14.2) and the map's D65 white point, summed on the 1 nm grid;
//! * every spectral mode renders it; `auto` equals `grid:1` with the same samples.

use glam::DVec3;
use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene, SpectralMode};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-envmirror-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_exr(path: &Path, w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3] + Sync) {
    exr::prelude::write_rgb_file(path, w, h, |x, y| {
        let c = f(x, y);
        (c[0], c[1], c[2])
    })
    .unwrap();
}

fn film(sc: &Scene) -> prism::render::film::Film {
    render::render(sc, &RenderOptions { threads: Some(1), ..RenderOptions::default() }).unwrap().film
}

/// A smooth-conductor sphere (24 × 24 px, `spp`) under `light`.
fn sphere_scene(light: &str, metal: &str, mode: &str, spp: u32) -> Scene {
    let text = format!(
        "[camera]\nposition = [0, 0, 4]\nlook_at = [0, 0, 0]\nfov = 35\nresolution = [24, 24]\n\n\
         [render]\nspp = {spp}\nspectral = \"{mode}\"\n\n[materials.m]\nmodel = \"smooth-conductor\"\nmetal = \"{metal}\"\n\n\
         [[objects]]\nshape = \"sphere\"\nradius = 1\nmaterial = \"m\"\n\n[[lights]]\n{light}\n"
    );
    scene::toml_format::parse("mirror.toml", &text, Path::new(".")).unwrap()
}

#[test]
fn a_mirror_under_a_uniform_map_is_the_mirror_under_the_constant_environment() {
    let d = dir("uniform");
    let grey = d.join("grey.exr");
    write_exr(&grey, 16, 8, |_, _| [0.4, 0.4, 0.4]);
    let map = format!("type = \"envmap\"\nfile = \"{}\"\nradiance_scale = 0.6", grey.display());
    let rotated = format!("{map}\ntransform = [{{ rotate = {{ axis = [1, 1, 0], angle = 50 }} }}]");
    let constant = "type = \"environment\"\nluminous_scale = 0.24";
    // the rgb modes: the constant environment's colour is its spectrum's reduction to linear
    // sRGB, the map's its texels' rgb × scale; the two greys differ by 1.5e-4 (relative)
    for (mode, tol) in [("auto", 1e-6), ("grid:1", 1e-6), ("quadrature:6", 1e-6), ("rgb", 2e-4 * 0.24)] {
        let want = film(&sphere_scene(constant, "Ni", mode, 1));
        for (name, light) in [("map", &map), ("rotated map", &rotated)] {
            let got = film(&sphere_scene(light, "Ni", mode, 1));
            let (mut worst, mut peak, mut sphere_px) = (0.0f64, 0.0f64, 0);
            for py in 0..24 {
                for px in 0..24 {
                    let (a, b) = (got.at(px, py), want.at(px, py));
                    worst = worst.max((a - b).abs().max_element());
                    peak = peak.max(b.y);
                    sphere_px += usize::from((b.y - 0.24).abs() > 1e-3);
                }
            }
            eprintln!("{mode}, {name}: max |ΔXYZ| {worst:.2e} (peak Y {peak:.4}, {sphere_px} mirror pixels)");
            // the sphere's pixels differ from the background's 0.24 (Ni reflects 60–70 %)
            assert!(sphere_px > 100, "{mode}, {name}: only {sphere_px} pixels see the mirror");
            assert!(worst <= tol, "{mode}, {name}: max |ΔXYZ| {worst:e}");
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// Unpolarised Fresnel reflectance of a conductor of index n + ik at cosθ = c (complex Snell).
fn conductor_fresnel(n: f64, k: f64, c: f64) -> f64 {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let sqrt = |a: C| {
        let r = (a.0 * a.0 + a.1 * a.1).sqrt();
        (((r + a.0) / 2.0).sqrt(), ((r - a.0) / 2.0).sqrt().copysign(a.1))
    };
    let eta = (n, k);
    let q = div((1.0 - c * c, 0.0), mul(eta, eta));
    let ct = sqrt((1.0 - q.0, -q.1));
    let ect = mul(eta, ct);
    let rs = div((c - ect.0, -ect.1), (c + ect.0, ect.1));
    let ec = (n * c, k * c);
    let rp = div((ec.0 - ct.0, ec.1 - ct.1), (ec.0 + ct.0, ec.1 + ct.1));
    ((rs.0 * rs.0 + rs.1 * rs.1) + (rp.0 * rp.0 + rp.1 * rp.1)) / 2.0
}

/// The 8 × 5 test map: every texel different.
fn texel(x: usize, y: usize) -> [f32; 3] {
    [0.1 + 0.3 * x as f32, 0.2 + 0.45 * y as f32, 1.5 - 0.15 * x as f32 + 0.05 * (x * y) as f32]
}

/// XYZ of `F(c, λ) · scale · (Σ w S_k)(λ) · (Σ w f_k) · D65(λ)/Y` (the 1 nm sum) over `corners`
/// (texel x, y and bilinear weight).
fn closed_form(metal: &str, c: f64, scale: f64, corners: &[(usize, usize, f64)]) -> DVec3 {
    let ior = prism::spectrum::metals::Library::new().metal(metal).unwrap();
    let d65 = prism::spectrum::data::illuminant_spectrum("D65").unwrap();
    let y_d65 = prism::scene::light::luminance(&d65);
    let texels: Vec<_> =
        corners.iter().map(|&(x, y, w)| (prism::scene::envmap::Texel::new(texel(x, y)), w)).collect();
    let f_bar: f64 = texels.iter().map(|(t, w)| w * t.f).sum();
    let cmf = prism::colour::Observer::Cie1931_2.cmf();
    let sum: DVec3 = (0..471)
        .map(|i| {
            let lam = 360.0 + i as f64;
            let s_bar: f64 = texels.iter().map(|(t, w)| w * t.poly.eval(lam)).sum();
            let l = s_bar * d65.eval(lam) / y_d65;
            cmf.xyz[i] * (conductor_fresnel(ior.n.eval(lam), ior.k.eval(lam), c) * l)
        })
        .sum();
    sum * (scale * f_bar / cmf.y_sum)
}

/// The plane y = 0 seen at one pixel at the origin by an orthographic camera placed so that the
/// mirror ray leaves along the map's (u, v) (identity transform: world = local).
fn plane_scene(map: &Path, (u, v): (f64, f64), metal: &str, mode: &str) -> (Scene, f64) {
    let (st, ct) = (PI * v).sin_cos();
    let (sp, cp) = (2.0 * PI * u).sin_cos();
    let m = DVec3::new(sp * st, ct, -cp * st);
    let wo = DVec3::new(-m.x, m.y, -m.z) * 8.0;
    let text = format!(
        "[camera]\ntype = \"orthographic\"\nposition = [{:.17}, {:.17}, {:.17}]\nlook_at = [0, 0, 0]\nview_width = 0.0001\n\
         resolution = [1, 1]\n\n[render]\nspp = 1\nspectral = \"{mode}\"\n\n[materials.m]\nmodel = \"smooth-conductor\"\n\
         metal = \"{metal}\"\n\n[[objects]]\nshape = \"plane\"\nmaterial = \"m\"\n\n\
         [[lights]]\ntype = \"envmap\"\nfile = \"{}\"\nradiance_scale = 0.7\n",
        wo.x,
        wo.y,
        wo.z,
        map.display()
    );
    (scene::toml_format::parse("plane.toml", &text, Path::new(".")).unwrap(), m.y)
}

/// A closed-form case: its name, the mirror ray's (u, v), the texels it blends (x, y, weight).
type Case = (&'static str, (f64, f64), Vec<(usize, usize, f64)>);

#[test]
fn a_mirror_sees_f_times_the_texels_on_its_mirror_ray() {
    let d = dir("texel");
    let map = d.join("m.exr");
    write_exr(&map, 8, 5, texel);
    // column j is centred at u = (j + ½)/8, row i sits at v = i/4
    let cases: [Case; 3] = [
        ("texel (2, 1)", (2.5 / 8.0, 0.25), vec![(2, 1, 1.0)]),
        (
            "cell (2..3, 1..2)",
            (3.0 / 8.0, 0.375),
            vec![(2, 1, 0.25), (3, 1, 0.25), (2, 2, 0.25), (3, 2, 0.25)],
        ),
        (
            "wrapped cell (7..0, 0..1)",
            (0.0, 0.125),
            vec![(7, 0, 0.25), (0, 0, 0.25), (7, 1, 0.25), (0, 1, 0.25)],
        ),
    ];
    for metal in ["Cu", "Ni"] {
        for (name, uv, corners) in &cases {
            for mode in ["auto", "grid:1"] {
                let (sc, c) = plane_scene(&map, *uv, metal, mode);
                let got = film(&sc).at(0, 0);
                let want = closed_form(metal, c, 0.7, corners);
                let rel = (got - want).abs().max_element() / want.y;
                eprintln!("{metal} {name} {mode}: XYZ {got:.6} vs F·L {want:.6} (rel {rel:.1e})");
                assert!(rel < 1e-4, "{metal} {name} {mode}: {got} vs {want}");
            }
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn every_mode_renders_the_mirrored_map_and_auto_is_the_1nm_sum() {
    let d = dir("modes");
    let map = d.join("m.exr");
    write_exr(&map, 8, 5, texel);
    let light = format!(
        "type = \"envmap\"\nfile = \"{}\"\ntransform = [{{ rotate = {{ axis = [0, 1, 0], angle = 70 }} }}]",
        map.display()
    );
    let mean_y = |f: &prism::render::film::Film| {
        (0..24).flat_map(|y| (0..24).map(move |x| (x, y))).map(|(x, y)| f.at(x, y).y).sum::<f64>() / 576.0
    };
    let g = film(&sphere_scene(&light, "Cu", "grid:1", 4));
    let a = film(&sphere_scene(&light, "Cu", "auto", 4));
    let mut worst: f64 = 0.0;
    for py in 0..24 {
        for px in 0..24 {
            worst = worst.max((a.at(px, py) - g.at(px, py)).abs().max_element());
        }
    }
    let peak = (0..24).map(|y| g.at(12, y).y).fold(0.0f64, f64::max);
    eprintln!("auto vs grid:1: max |ΔXYZ| {worst:.2e} (peak Y {peak:.3})");
    assert!(worst <= 1e-4 * peak.max(1.0), "auto vs grid:1: {worst:e}");
    // the mirror alone (black background would hide a missing reflection: compare the centre)
    let centre = g.at(12, 12);
    for mode in ["grid:5", "quadrature:6", "hero:4", "visible:8", "rgb"] {
        let mut sc = sphere_scene(&light, "Cu", mode, 64);
        sc.settings.spectral = SpectralMode::parse(mode).unwrap();
        let f = film(&sc);
        let (got, rel) = (f.at(12, 12), mean_y(&f) / mean_y(&g) - 1.0);
        eprintln!("{mode}: centre {got:.4} vs grid:1 {centre:.4}; mean Y rel {rel:+.2e}");
        assert!((got.y / centre.y - 1.0).abs() < 0.03 && rel.abs() < 0.03, "{mode}: {got} vs {centre}");
    }
    // the plan says what the mirror reads
    let plan = prism::plan::Plan::build(&a_scene(&light)).unwrap();
    let text = prism::plan::print::to_text(&plan);
    assert!(text.contains("1 mirror delta lobe(s)"), "{text}");
    std::fs::remove_dir_all(&d).unwrap();
}

fn a_scene(light: &str) -> Scene {
    sphere_scene(light, "Cu", "auto", 1)
}
