//! The shadow terminator fix (`[render] terminator_offset`, Hanika 2021) on a low-polygon,
//! Phong-shaded sphere lit from the side (`scenes/terminator.toml`): with the fix the image
//! follows the smooth (analytic) sphere across the terminator; without it the light stops at
//! each facet's edge, a step of many grey levels. Mitsuba scenes keep Mitsuba's behaviour.

use prism::render::{RenderOptions, render};
use prism::scene::toml_format::parse;

fn scene(offset: bool, segments: bool) -> prism::scene::Scene {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/terminator.toml");
    let mut text = std::fs::read_to_string(path).unwrap();
    text = text.replace("terminator_offset = true", &format!("terminator_offset = {offset}"));
    if !segments {
        text = text.replace("segments = 12\n", "");
    }
    text = text.replace("resolution = [320, 240]", "resolution = [160, 120]").replace("spp = 4", "spp = 1");
    parse("terminator.toml", &text, std::path::Path::new(".")).unwrap()
}

/// Y of the row a quarter down the image (it crosses the terminator above the sphere's centre),
/// left to right.
fn row(offset: bool, segments: bool) -> Vec<f64> {
    let sc = scene(offset, segments);
    let out = render(&sc, &RenderOptions::default()).unwrap();
    let (w, h) = (out.film.width, out.film.height);
    (0..w).map(|x| out.film.xyz[(h / 4) * w + x].y).collect()
}

#[test]
fn the_option_parses_defaults_on_and_is_off_for_mitsuba_scenes() {
    assert!(scene(true, true).settings.terminator_offset);
    assert!(!scene(false, true).settings.terminator_offset);
    let plain = parse(
        "s.toml",
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nresolution = [4, 4]\n",
        std::path::Path::new("."),
    )
    .unwrap();
    assert!(plain.settings.terminator_offset, "default on");
    let xml =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mitsuba/obj_mesh_smooth.xml");
    assert!(!prism::scene::load(&xml).unwrap().settings.terminator_offset, "Mitsuba 3 has no such fix");
    let e = parse("s.toml", "[render]\nterminator_offset = 1\n", std::path::Path::new(".")).unwrap_err();
    assert!(e.to_string().contains("s.toml:2:"), "{e}");
}

#[test]
fn with_the_fix_the_terminator_follows_the_smooth_sphere_and_without_it_steps() {
    let smooth = row(true, false);
    let fixed = row(true, true);
    let faceted = row(false, true);
    // pixels on both tessellated and analytic spheres, away from the silhouettes
    let inside: Vec<usize> =
        (0..smooth.len()).filter(|&x| smooth[x] > 0.0 && fixed[x] > 0.0 && x > 40 && x < 120).collect();
    assert!(inside.len() > 60, "{}", inside.len());
    let ambient = inside.iter().map(|&x| smooth[x]).fold(f64::MAX, f64::min);
    let peak = inside.iter().map(|&x| smooth[x]).fold(0.0, f64::max);
    assert!(peak > 3.0 * ambient, "the light does not cross the row: {ambient} .. {peak}");
    // the largest step between neighbouring pixels, relative to the lit range
    let step =
        |row: &[f64]| inside.windows(2).map(|w| (row[w[1]] - row[w[0]]).abs()).fold(0.0, f64::max) / peak;
    let (s_smooth, s_fixed, s_faceted) = (step(&smooth), step(&fixed), step(&faceted));
    assert!(s_faceted > 0.1, "no step without the fix: {s_faceted}");
    assert!(s_fixed < 0.05 && s_fixed < 3.0 * s_smooth.max(0.01), "fixed {s_fixed} vs smooth {s_smooth}");
    // lit where the smooth sphere is lit, to within the facets' normal interpolation
    let lit_smooth = inside.iter().filter(|&&x| smooth[x] > 1.2 * ambient).count() as i64;
    let lit_fixed = inside.iter().filter(|&&x| fixed[x] > 1.2 * ambient).count() as i64;
    let lit_faceted = inside.iter().filter(|&&x| faceted[x] > 1.2 * ambient).count() as i64;
    assert!((lit_fixed - lit_smooth).abs() <= 3, "{lit_fixed} vs {lit_smooth}");
    assert!(lit_faceted < lit_smooth - 3, "{lit_faceted} vs {lit_smooth}");
}
