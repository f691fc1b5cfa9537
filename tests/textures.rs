//! Textures: per-texel values of a textured plane against their closed form, `auto` against
//! `grid:1` with textures, MIP level selection on a minified checkerboard, and a scene without
//! textures doing no texture work (plan and `--stats` counters).

use std::path::Path;

use prism::render::{RenderOptions, RenderOutput, render};
use prism::scene::{Scene, toml_format};

fn scene(text: &str) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/textures");
    toml_format::parse("textures_test.toml", text, &dir).unwrap()
}

fn run(s: &Scene) -> RenderOutput {
    render(s, &RenderOptions { threads: Some(2), ..Default::default() }).unwrap()
}

/// A 64 × 64 view straight down onto Mitsuba's rectangle ([−1, 1]² in z = 0, uv = ((x+1)/2,
/// (y+1)/2)) under a D65 directional light at normal incidence (E⊥ Y = 1), `albedo` given.
fn flat(albedo: &str, spectral: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 20
resolution = [64, 64]
[render]
spectral = "{spectral}"
[[lights]]
type = "directional"
direction = [0, 0, -1]
spectrum = "D65"
luminous_scale = 1.0
[materials.m]
model = "lambert"
albedo = {albedo}
[[objects]]
shape = "rectangle"
material = "m"
"#
    )
}

#[test]
fn a_textured_plane_shows_each_texels_closed_form() {
    // nearest filtering: each pixel sees one texel; its Y is E·Y(ρ_texel × D65)/π with ρ the
    // Jakob–Hanika spectrum of the texel's decoded sRGB, summed on the 1 nm grid
    let s = scene(&flat(r#"{ texture = "quad4.png", filter = "nearest" }"#, "auto"));
    let out = run(&s);
    let img = image::open(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/textures/quad4.png"))
        .unwrap()
        .to_rgb8();
    let d65 = prism::spectrum::data::illuminant_spectrum("D65").unwrap();
    let cmf = prism::colour::Observer::Cie1931_2.cmf();
    let d65_y: f64 = (0..471).map(|i| d65.eval(360.0 + i as f64) * cmf.xyz[i].y).sum();
    let mut checked = 0;
    for py in 0..64 {
        for px in 0..64 {
            let (o, d) = s.camera.ray(px as f64 + 0.5, py as f64 + 0.5);
            let t = -o.z / d.z;
            let (x, y) = (o.x + t * d.x, o.y + t * d.y);
            let (u, v) = (0.5 * x + 0.5, 0.5 * y + 0.5);
            let (fu, fv) = (u * 4.0, v * 4.0);
            // away from texel edges and off the rectangle's border
            if !(0.0..1.0).contains(&u)
                || !(0.0..1.0).contains(&v)
                || (fu - fu.round()).abs() < 0.05
                || (fv - fv.round()).abs() < 0.05
            {
                continue;
            }
            let p = img.get_pixel(fu as u32, fv as u32).0;
            let rgb = p.map(|c| prism::colour::srgb::decode(c as f64 / 255.0));
            let rho = prism::spectrum::RgbSigmoidPolynomial::from_table(rgb);
            let y_num: f64 = (0..471)
                .map(|i| rho.eval(360.0 + i as f64) * d65.eval(360.0 + i as f64) * cmf.xyz[i].y)
                .sum();
            let expect = y_num / d65_y / std::f64::consts::PI;
            let got = out.film.at(px, py).y;
            assert!(
                (got - expect).abs() <= 1e-6 * expect,
                "pixel ({px}, {py}) texel ({fu:.0}, {fv:.0}): {got} vs {expect}"
            );
            checked += 1;
        }
    }
    assert!(checked > 1500, "{checked}");
    assert!(out.stats.texture.lookups > 0 && out.stats.texture.texels_precomputed == 16);
}

#[test]
fn auto_equals_grid1_with_textures() {
    for albedo in [
        r#"{ texture = "quad4.png" }"#,
        r#"{ texture = "quad4.png", filter = "bilinear", to_uv = { scale = [3, 2], rotate = 20 } }"#,
        r#"{ checkerboard = { color0 = { rgb = [0.9, 0.2, 0.1] }, color1 = "400:0.2, 700:0.8" }, to_uv = { scale = [5, 5] } }"#,
    ] {
        let a = run(&scene(&flat(albedo, "auto")));
        let g = run(&scene(&flat(albedo, "grid:1")));
        let mut worst = 0.0f64;
        for (pa, pg) in a.film.xyz.iter().zip(&g.film.xyz) {
            worst = worst.max((*pa - *pg).abs().max_element());
        }
        assert!(worst < 1e-6, "{albedo}: auto and grid:1 differ by {worst}");
        assert_eq!(g.stats.texture.texels_precomputed, 0);
        assert!(g.stats.texture.instances > 0);
    }
}

/// A plane seen at a grazing angle to the horizon, a one-texel checkerboard repeated 40 times
/// per unit: far rows cover many texels per pixel.
fn minified(albedo: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 1, 0]
look_at = [0, 0.6, -10]
fov = 40
resolution = [96, 48]
[[lights]]
type = "directional"
direction = [0, -1, 0]
spectrum = "E"
luminous_scale = 3.14159265358979
[materials.m]
model = "lambert"
albedo = {albedo}
[[objects]]
shape = "plane"
normal = [0, 1, 0]
material = "m"
"#
    )
}

/// Mean and coefficient of variation of Y over the far band of rows 20..26, just below the horizon (many texels per
/// pixel there).
fn far_band(out: &RenderOutput) -> (f64, f64) {
    let ys: Vec<f64> =
        (20..26).flat_map(|y| (0..96).map(move |x| (x, y))).map(|(x, y)| out.film.at(x, y).y).collect();
    let mean = ys.iter().sum::<f64>() / ys.len() as f64;
    let var = ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / ys.len() as f64;
    (mean, var.sqrt() / mean)
}

#[test]
fn a_minified_checkerboard_filters_to_grey_without_aliasing() {
    let uv = r#"to_uv = { scale = [40, 40] }"#;
    let tri = run(&scene(&minified(&format!(r#"{{ texture = "checker64.png", {uv} }}"#))));
    let bil =
        run(&scene(&minified(&format!(r#"{{ texture = "checker64.png", filter = "bilinear", {uv} }}"#))));
    let proc_ = run(&scene(&minified(
        r#"{ checkerboard = { color0 = 0.0, color1 = 1.0 }, to_uv = { scale = [1280, 1280] } }"#,
    )));
    let (m_tri, cv_tri) = far_band(&tri);
    let (_, cv_bil) = far_band(&bil);
    let (m_proc, cv_proc) = far_band(&proc_);
    // E/π · ρ with E = π and the mean albedo ½ (the texels are 0 and 1 exactly)
    assert!((m_tri - 0.5).abs() < 0.02, "trilinear mean {m_tri}");
    assert!(cv_tri < 0.02, "trilinear aliases: cv {cv_tri}");
    assert!(cv_bil > 0.1, "bilinear at level 0 should alias here: cv {cv_bil}");
    assert!((m_proc - 0.5).abs() < 0.02 && cv_proc < 0.02, "procedural: mean {m_proc}, cv {cv_proc}");
}

#[test]
fn the_plan_and_counters_change_as_predicted_when_a_texture_is_added() {
    let plain = scene(&flat("0.5", "auto"));
    let plan = prism::plan::Plan::build(&plain).unwrap();
    assert!(plan.textures.is_empty() && !plan.reads_uv(0));
    assert!(prism::plan::print::to_text(&plan).contains("textures: none (no texture work"));
    let out = run(&plain);
    assert_eq!(out.stats.texture, Default::default(), "a scene without textures did texture work");

    let textured = scene(&flat(r#"{ texture = "quad4.png" }"#, "auto"));
    let plan_t = prism::plan::Plan::build(&textured).unwrap();
    assert!(plan_t.reads_uv(0));
    let text = prism::plan::print::to_text(&plan_t);
    // 4×4 + 2×2 + 1×1 texels, one light shape, 24 bytes each
    assert!(
        text.contains("per-texel XYZ of `albedo` (exact): 21 texels × 1 light shapes × 24 B = 504 B"),
        "{text}"
    );
    let out_t = run(&textured);
    assert_eq!(out_t.stats.texture.texels_precomputed, 21);
    assert_eq!(out_t.stats.texture.bytes, 504);
    assert_eq!(out_t.stats.texture.lookups, out_t.stats.camera_hits, "one lookup per camera hit");
    assert_eq!(out_t.stats.texture.instances, 0, "auto needs no per-hit BRDF for a textured albedo");
    assert_eq!(out_t.stats.shading.brdf_evaluations, out.stats.shading.brdf_evaluations);
}

#[test]
fn a_uniform_scalar_texture_reproduces_the_untextured_material() {
    // roughness from an image mapped to a constant (scale 0): the blend of texel instances
    // must be the material with that constant, in auto and per wavelength
    let sphere = |alpha: &str, spectral: &str| {
        format!(
            r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
fov = 40
resolution = [48, 48]
[render]
spectral = "{spectral}"
[[lights]]
type = "point"
position = [2, 2, 4]
spectrum = "D65"
power_w = 500
[materials.m]
model = "roughplastic"
distribution = "ggx"
alpha = {alpha}
[[objects]]
shape = "sphere"
radius = 1
material = "m"
"#
        )
    };
    for mode in ["auto", "grid:5"] {
        let plain = run(&scene(&sphere("0.1", mode)));
        let tex = run(&scene(&sphere(r#"{ texture = "checker64.png", scale = 0.0, offset = 0.1 }"#, mode)));
        let worst = plain
            .film
            .xyz
            .iter()
            .zip(&tex.film.xyz)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0, f64::max);
        let peak = plain.film.xyz.iter().map(|p| p.y).fold(0.0, f64::max);
        assert!(worst <= 1e-6 * peak, "{mode}: {worst} of peak {peak}");
        assert!(tex.stats.texture.lookups > 0);
    }
}
