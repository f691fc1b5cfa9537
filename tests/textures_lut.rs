//! Textures' exactness option (b), the rgb → XYZ table per light shape (`texture::lut`,
//! `docs/textures.md`): its stated interpolation bound at 10⁴ fixed-seed colours under every
//! light shape used here, a render forced onto it (a zero memory budget) within that bound of
//! the per-texel XYZ render (option (a)), and the plan and `--stats` counters of each choice.

use std::path::Path;

use prism::colour::Observer;
use prism::render::{RenderOptions, RenderOutput, render};
use prism::scene::spectrum_spec::blackbody;
use prism::scene::{LightShape, Scene, toml_format};
use prism::spectrum::data::illuminant_spectrum;
use prism::texture::lut::{LAYOUT, LUT_BOUND, RgbXyzLut, SEED, max_error, test_colours};

fn scene(text: &str) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/textures");
    toml_format::parse("textures_lut_test.toml", text, &dir).unwrap()
}

fn run(s: &Scene) -> RenderOutput {
    render(s, &RenderOptions { threads: Some(2), ..Default::default() }).unwrap()
}

#[test]
fn the_tables_bound_holds_at_ten_thousand_random_colours() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/textures.md")).unwrap();
    let stated = format!("|ΔXYZ| ≤ {LUT_BOUND:.0e}·Y_white");
    assert!(doc.contains(&stated), "docs/textures.md does not state `{stated}`");
    let colours = test_colours(10_000, SEED);
    let mut shapes: Vec<(String, prism::spectrum::Spectrum)> = ["D65", "A", "E", "FL2", "FL11"]
        .iter()
        .map(|id| (id.to_string(), illuminant_spectrum(id).unwrap()))
        .collect();
    shapes.push(("blackbody:2700".into(), blackbody(2700.0).unwrap()));
    for (name, s) in shapes {
        let (shape, _) = LightShape::new(name.clone(), &s).unwrap();
        let lut = RgbXyzLut::new(LAYOUT, &shape.values_1nm, Observer::Cie1931_2);
        let (e, at) = max_error(&lut, &shape.values_1nm, Observer::Cie1931_2, &colours);
        assert!(e <= LUT_BOUND, "{name}: max |ΔXYZ|/Y_white = {e:.3e} at rgb {at:?} exceeds {LUT_BOUND:.0e}");
        assert!(e > 0.0, "{name}: an interpolating table cannot be exact everywhere");
    }
}

/// A 64 × 64 view straight down onto Mitsuba's rectangle under a D65 directional light at
/// normal incidence (E⊥ Y = 1: a white Lambertian pixel has Y = 1/π), with `render` lines.
fn flat(albedo: &str, render_lines: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 20
resolution = [64, 64]
[render]
{render_lines}
[[lights]]
type = "directional"
direction = [0, 0, -1]
spectrum = "D65"
luminous_scale = 1.0
[[lights]]
type = "directional"
direction = [0.3, 0, -1]
spectrum = "blackbody:2700"
luminous_scale = 0.5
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
fn a_zero_budget_forces_the_table_and_the_render_stays_within_its_bound() {
    for albedo in [
        r#"{ texture = "quad4.png" }"#,
        r#"{ texture = "quad4.png", filter = "bilinear", to_uv = { scale = [3, 2], rotate = 20 } }"#,
    ] {
        let a = run(&scene(&flat(albedo, "")));
        let b = run(&scene(&flat(albedo, "texture_budget_mib = 0")));
        // per pixel: Σ_lights E_l cosθ/π · Σ_k w_k ΔXYZ_k, |ΔXYZ_k| ≤ bound · Y_white,l, and a
        // white Lambertian pixel gives the same sum with Y_white: so |Δ| ≤ bound · Y(white pixel)
        let white = run(&scene(&flat("1.0", "")));
        let mut worst = 0.0f64;
        for ((pa, pb), pw) in a.film.xyz.iter().zip(&b.film.xyz).zip(&white.film.xyz) {
            let d = (*pa - *pb).abs().max_element();
            assert!(d <= LUT_BOUND * pw.y + 1e-12, "{albedo}: |Δ| {d:.3e} > bound × {}", pw.y);
            worst = worst.max(d);
        }
        assert!(worst > 0.0, "{albedo}: the zero budget did not change the path");
        assert_eq!((a.stats.texture.lut_tables, a.stats.texture.lut_bytes), (0, 0));
        assert_eq!(b.stats.texture.lookups, a.stats.texture.lookups);
    }
}

#[test]
fn the_plan_and_counters_follow_the_budget() {
    // quad4.png with MIP levels: 16 + 4 + 1 texels; two light shapes
    let albedo = r#"{ texture = "quad4.png" }"#;
    let a = scene(&flat(albedo, ""));
    let plan_a = prism::plan::Plan::build(&a).unwrap();
    assert!(plan_a.texture_lut.is_none());
    let text = prism::plan::print::to_text(&plan_a);
    assert!(
        text.contains("per-texel XYZ of `albedo` (exact): 21 texels × 2 light shapes × 24 B = 1008 B"),
        "{text}"
    );
    assert!(text.contains("within the budget of 67108864 B"), "{text}");
    let out_a = run(&a);
    assert_eq!((out_a.stats.texture.texels_precomputed, out_a.stats.texture.bytes), (21, 1008));

    // a budget of 996 B, short of the 1008 B of per-texel XYZ: the tables take over
    let b = scene(&flat(albedo, "texture_budget_mib = 0.00095"));
    assert_eq!(b.settings.texture_budget_bytes, 996);
    let plan_b = prism::plan::Plan::build(&b).unwrap();
    let l = plan_b.texture_lut.as_ref().expect("the tables");
    assert_eq!(
        (l.tables, l.table_bytes, l.texel_bytes, l.per_texel_bytes),
        (2, 2 * LAYOUT.bytes(), 21 * 12, 1008)
    );
    let text = prism::plan::print::to_text(&plan_b);
    assert!(
        text.contains("rgb → XYZ table of `albedo` (|ΔXYZ| ≤ 1e-2·Y_white): 21 texels × 12 B rgb = 252 B"),
        "{text}"
    );
    assert!(
        text.contains("exactness by rgb → XYZ tables (option b; per-texel XYZ would take 1008 B"),
        "{text}"
    );
    assert_ne!(plan_a.hash, plan_b.hash);
    let out_b = run(&b);
    assert_eq!(out_b.stats.texture.lut_tables, 2);
    assert_eq!(out_b.stats.texture.lut_bytes, (2 * LAYOUT.bytes() + 21 * 12) as u64);
    assert_eq!((out_b.stats.texture.texels_precomputed, out_b.stats.texture.bytes), (0, 0));

    // a checkerboard keeps per-texel XYZ under any budget; other modes build no table
    let c = scene(&flat(r#"{ checkerboard = { color0 = 0.2, color1 = 0.7 } }"#, "texture_budget_mib = 0"));
    assert!(prism::plan::Plan::build(&c).unwrap().texture_lut.is_none());
    assert_eq!(run(&c).stats.texture.texels_precomputed, 2);
    let g = scene(&flat(albedo, "texture_budget_mib = 0\nspectral = \"grid:5\""));
    assert!(prism::plan::Plan::build(&g).unwrap().texture_lut.is_none());
}
