//! Area and environment lights against closed forms (conventions §2; `render::direct`):
//!
//! * a white Lambertian (albedo 1) under a constant environment of radiance L reflects exactly
//!   L (the furnace test), and albedo ρ reflects ρL;
//! * a uniform sphere light of radiance L subtending the half-angle α gives, at normal
//!   incidence, E = π L sin²α (Lambert's law integrated over the cone);
//! * a uniform disk of radius r at distance d on its axis gives E = π L r²/(r² + d²);
//! * a square [−a, a]² at distance d on its axis gives E = 4 L [X/√(1+X²)·atan(X/√(1+X²))]·2/2
//!   with X = a/d (the differential-area-to-parallel-rectangle configuration factor, four
//!   corner rectangles; Howell's catalogue C-11); 1.740840 for a = d = 1;
//!
//! each seen on a Lambertian plane as `L_o = ρ/π·E`, with MIS (Lambert has a cosine sampler)
//! and with light sampling alone (Minnaert k = 1 is Lambert without a sampler). One pixel of
//! an orthographic camera looks at the point from 58° off the normal; its footprint is 10⁻⁴ wide.

use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};

/// The scene: an E-spectrum plane y = 0 of albedo `rho` seen at the origin, `light` above it.
fn scene(light: &str, material: &str, spp: u32) -> Scene {
    let text = format!(
        r#"
[camera]
type = "orthographic"
position = [0, 5, 8]
look_at = [0, 0, 0]
view_width = 0.0001
resolution = [1, 1]

[render]
spp = {spp}

[materials.m]
{material}

[[objects]]
shape = "plane"
material = "m"

[[lights]]
{light}
"#
    );
    scene::toml_format::parse("area.toml", &text, std::path::Path::new(".")).unwrap()
}

const LAMBERT: &str = "model = \"lambert\"\nalbedo = 0.8";
const MINNAERT: &str = "model = \"minnaert\"\nalbedo = 0.8\nk = 1.0";

/// Y of the one pixel.
fn y(sc: &Scene) -> f64 {
    render::render(sc, &RenderOptions::default()).unwrap().film.at(0, 0).y
}

fn check(light: &str, e: f64, spp: u32, tol: f64) {
    for (name, m) in [("lambert (MIS)", LAMBERT), ("minnaert k=1 (light sampling)", MINNAERT)] {
        let got = y(&scene(light, m, spp));
        let want = 0.8 / std::f64::consts::PI * e;
        eprintln!("{name}: L_o {got:.6} vs ρE/π {want:.6}: rel {:+.2e} at {spp} spp", got / want - 1.0);
        assert!((got / want - 1.0).abs() < tol, "{name}: L_o {got} vs ρE/π {want} ({light})");
    }
}

#[test]
fn sphere_light_gives_pi_l_sin2_alpha() {
    // centre 2 above the point, radius 0.5: sin α = 1/4; L = 3 (E spectrum: Y = 3)
    let light = "type = \"area\"\nshape = \"sphere\"\ncenter = [0, 2, 0]\nradius = 0.5\nspectrum = \"E\"\nluminous_scale = 3.0";
    check(light, std::f64::consts::PI * 3.0 / 16.0, 4096, 1e-4);
    // a small, far sphere (the cone's small-angle branch): sin α = 0.01
    let light = "type = \"area\"\nshape = \"sphere\"\ncenter = [0, 10, 0]\nradius = 0.1\nspectrum = \"E\"\nluminous_scale = 3.0";
    check(light, std::f64::consts::PI * 3.0 * 1e-4, 256, 1e-4);
}

#[test]
fn disk_light_gives_pi_l_r2_over_r2_plus_d2() {
    // unit disk rotated to face −y, scaled to r = 0.7, 1.5 above the point
    let light = "type = \"area\"\nshape = \"disk\"\nspectrum = \"E\"\nluminous_scale = 2.0\n\
        transform = [{ scale = 0.7 }, { rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [0, 1.5, 0] }]";
    let (r, d) = (0.7f64, 1.5f64);
    check(light, std::f64::consts::PI * 2.0 * r * r / (r * r + d * d), 16384, 5e-4);
}

#[test]
fn rectangle_light_gives_the_configuration_factor() {
    let x: f64 = 1.0;
    let q = 1.0 / (1.0 + x * x).sqrt();
    let e = 4.0 * 2.0 * x * q * (x * q).atan() / 2.0 * 1.0;
    assert!((e - 1.740840).abs() < 1e-6, "{e}");
    let light = "type = \"area\"\nshape = \"rectangle\"\nspectrum = \"E\"\nluminous_scale = 1.0\n\
        transform = [{ rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [0, 1, 0] }]";
    check(light, e, 16384, 5e-4);
    // facing up, the one-sided rectangle lights nothing below it; two-sided it does
    let up = "type = \"area\"\nshape = \"rectangle\"\nspectrum = \"E\"\nluminous_scale = 1.0\n\
        transform = [{ rotate = { axis = [1, 0, 0], angle = -90 } }, { translate = [0, 1, 0] }]";
    assert_eq!(y(&scene(up, LAMBERT, 64)), 0.0);
    check(&format!("{up}\ntwosided = true"), e, 16384, 5e-4);
}

#[test]
fn furnace_white_lambert_reflects_the_environment() {
    for (albedo, l) in [(1.0, 1.0), (1.0, 2.5), (0.5, 1.0)] {
        let text = format!(
            r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
fov = 30
resolution = [16, 16]

[render]
spp = 1024

[materials.white]
model = "lambert"
albedo = {albedo}

[[objects]]
shape = "sphere"
center = [0, 0, 0]
radius = 1
material = "white"

[[lights]]
type = "environment"
spectrum = "E"
luminous_scale = {l}
"#
        );
        let sc = scene::toml_format::parse("furnace.toml", &text, std::path::Path::new(".")).unwrap();
        let out = render::render(&sc, &RenderOptions::default()).unwrap();
        let mut covered = 0;
        let mut worst: f64 = 0.0;
        for (k, p) in out.film.xyz.iter().enumerate() {
            if out.film.alpha[k] == 1.0 {
                covered += 1;
                worst = worst.max((p.y - albedo * l).abs() / l);
                assert!((p.y - albedo * l).abs() < 1e-3 * l, "pixel {k}: Y {} vs ρL {}", p.y, albedo * l);
            } else if out.film.alpha[k] == 0.0 {
                assert!((p.y - l).abs() < 1e-6, "background {k}: Y {} vs L {l}", p.y);
            }
        }
        assert!(covered > 50, "{covered}");
        eprintln!("furnace ρ = {albedo}, L = {l}: worst |Y − ρL|/L = {worst:e} over {covered} pixels");
    }
}

/// Spectrally exact: with the same directional samples, `auto` (the light's spectrum factored
/// out: the plan's XYZ constants and conductor-Fresnel tables) equals the `grid:1` target (every
/// 1 nm wavelength per sample) to the tables' tolerance, under an area light and an environment.
#[test]
fn auto_equals_grid_1_under_lights_with_extent() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/area.toml");
    let mut sc = scene::toml_format::load(&path).unwrap();
    sc.camera.width = 32;
    sc.camera.height = 18;
    sc.settings.spp = 4;
    let run = |mode: &str| {
        let mut s = sc.clone();
        s.settings.spectral = prism::scene::SpectralMode::parse(mode).unwrap();
        render::render(&s, &RenderOptions::default()).unwrap().film
    };
    let (a, g) = (run("auto"), run("grid:1"));
    let peak = g.xyz.iter().map(|p| p.y).fold(0.0, f64::max);
    let worst = a.xyz.iter().zip(&g.xyz).map(|(x, y)| (*x - *y).abs().max_element()).fold(0.0, f64::max);
    eprintln!("auto vs grid:1: max |ΔXYZ| {worst:e} (peak Y {peak})");
    assert!(peak > 0.1 && worst <= 1e-5 * peak.max(1.0), "max |ΔXYZ| {worst} vs peak Y {peak}");
}

/// Bad area and environment lights are one located error each.
#[test]
fn bad_lights_with_extent_are_located_errors() {
    let base = "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nresolution = [4, 4]\n\n[materials.m]\nmodel = \"lambert\"\n\n[[lights]]\n";
    for (light, want) in [
        ("type = \"area\"\nluminous_scale = 1", "an area light needs `shape`"),
        (
            "type = \"area\"\nshape = \"disc\"\nluminous_scale = 1",
            "unknown area light shape `disc` (did you mean `disk`?)",
        ),
        (
            "type = \"area\"\nshape = \"sphere\"\ncenter = [0, 0, 0]\nluminous_scale = 1",
            "an area sphere needs `center` and `radius`",
        ),
        (
            "type = \"area\"\nshape = \"sphere\"\ncenter = [0, 0, 0]\nradius = 0\nluminous_scale = 1",
            "finite radius > 0",
        ),
        ("type = \"area\"\nshape = \"disk\"\nradius = 1\nluminous_scale = 1", "`radius` is for area spheres"),
        (
            "type = \"area\"\nshape = \"rectangle\"\nintensity_scale = 1",
            "an area light takes `radiance_scale`, `power_w` or `luminous_scale`",
        ),
        (
            "type = \"area\"\nshape = \"rectangle\"\ntransform = [{ scale = [1, 0, 1] }]\nluminous_scale = 1",
            "transform `scale` has a non-finite or invalid value",
        ),
        (
            "type = \"area\"\nshape = \"rectangle\"\nposition = [0, 1, 0]\nluminous_scale = 1",
            "`position` is for point and directional lights",
        ),
        (
            "type = \"environment\"\npower_w = 1",
            "an environment light takes `radiance_scale` or `luminous_scale`",
        ),
        ("type = \"environment\"\nshape = \"sphere\"\nluminous_scale = 1", "`shape` is for area lights"),
        (
            "type = \"point\"\nposition = [0, 1, 0]\ntwosided = true\nintensity_scale = 1",
            "`twosided` is for area lights",
        ),
        ("type = \"point\"\nposition = [0, 1, 0]\nradiance_scale = 1", "a point light takes"),
    ] {
        let e = scene::toml_format::parse("l.toml", &format!("{base}{light}\n"), std::path::Path::new("."))
            .expect_err(light)
            .to_string();
        assert!(e.contains(want) && e.starts_with("l.toml:"), "{light}:\n got {e}\nwant {want}");
    }
}

#[test]
fn an_area_light_is_opaque_to_the_shadow_rays_of_other_lights() {
    // a point light 3 above the point, hidden behind a small emitting sphere 1 above it: the
    // point light adds nothing (its shadow ray meets the sphere light's surface), while on
    // its own it lights the point (render::emitter_hits)
    let sphere = "type = \"area\"\nshape = \"sphere\"\ncenter = [0, 1, 0]\nradius = 0.25\nspectrum = \"E\"\nluminous_scale = 1.0";
    let point = "type = \"point\"\nposition = [0, 3, 0]\nintensity_scale = 1";
    let alone = y(&scene(sphere, LAMBERT, 16));
    let point_alone = y(&scene(point, LAMBERT, 16));
    let both = y(&scene(&format!("{sphere}\n\n[[lights]]\n{point}"), LAMBERT, 16));
    assert!(point_alone > 0.0 && alone > 0.0, "{point_alone} {alone}");
    assert!(
        (both - alone).abs() < 1e-3 * point_alone,
        "both {both}, sphere alone {alone}, point {point_alone}"
    );
}

/// A tilted rectangle light, and a mesh light of the same square, over a floor 3 km from the
/// origin (where an f32 ulp is 2.4·10⁻⁴ m) and at the origin: the same picture (light
/// transport does not depend on where the scene sits). Rounded to f32, the shadow rays toward
/// the light's own samples used to cross its surface before their end in a few percent of the
/// pixels near it, speckling the brightest floor with false shadows; a flat light never blocks
/// its own samples now, and a mesh light's own test stops short of the end by that rounding.
#[test]
fn an_area_light_far_from_the_origin_lights_as_at_the_origin() {
    let at = |x: f64, z: f64, shape: &str| {
        let text = format!(
            r#"
[camera]
position = [{x}, 3.0, {z3}]
look_at = [{x}, 0.0, {z}]
fov = 40
resolution = [24, 24]

[render]
spp = 16

[[lights]]
type = "area"
{shape}
spectrum = "D65"
luminous_scale = 5.0
twosided = true
transform = [
    {{ rotate = {{ axis = [1, 0, 0], angle = 135 }} }},
    {{ translate = [{x}, 0.3, {z}] }},
]

[materials.floor]
model = "lambert"
albedo = 0.5

[[objects]]
shape = "plane"
material = "floor"
"#,
            z3 = z + 3.0
        );
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/emitters");
        let sc =
            scene::toml_format::parse(&format!("{dir}/far.toml"), &text, std::path::Path::new(dir)).unwrap();
        let film = render::render(&sc, &RenderOptions::default()).unwrap().film;
        (0..24).flat_map(|y| (0..24).map(move |x| (x, y))).map(|(x, y)| film.at(x, y).y).collect::<Vec<f64>>()
    };
    for shape in ["shape = \"rectangle\"", "shape = \"mesh\"\nfile = \"square_fan.obj\""] {
        let (near, far) = (at(0.0, 0.0, shape), at(3000.0, 3000.0, shape));
        // relative RMS difference: the pixels that graze the light's plane amplify the
        // geometry's f32 rounding into noise, but the false shadows were a few percent of all
        let (d2, n2): (f64, f64) = near
            .iter()
            .zip(&far)
            .map(|(n, f)| ((f - n) * (f - n), n * n))
            .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
        let rel = (d2 / n2).sqrt();
        eprintln!("{shape}: relative RMS difference {rel:.2e}");
        assert!(
            n2 > 0.0 && rel < 5e-3,
            "{shape}: 3 km out differs from its twin at the origin by {rel:.2e} RMS"
        );
    }
}
