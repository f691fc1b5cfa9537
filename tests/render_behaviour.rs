//! Orientation, determinism and shadow robustness of `prism render`.

use glam::DVec3;
use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};

fn parse(text: &str) -> Scene {
    scene::toml_format::parse("t.toml", text, std::path::Path::new(".")).unwrap()
}

const ASYM: &str = r#"
[camera]
position = [0, 0, 6]
look_at = [0, 0, 0]
fov = 50
resolution = [64, 48]

[render]
spp = 4
spectral = "hero:4"
filter = "gaussian"
seed = 7

[[lights]]
type = "point"
position = [4, 3, 2]
spectrum = "blackbody:4000"
luminous_scale = 30

[materials.white]
model = "lambert"
albedo = 0.8

[[objects]]
shape = "sphere"
center = [1.2, 0.4, 0]
radius = 1
material = "white"

[[objects]]
shape = "plane"
point = [0, -1, 0]
normal = [0, 1, 0]
material = "white"
"#;

#[test]
fn off_centre_light_and_asymmetric_scene_render_unmirrored() {
    let sc = parse(ASYM);
    let film = render::render(&sc, &RenderOptions::default()).unwrap().film;
    // the sphere sits at world +x, +y: its projected centre must be right of and above the middle
    let (cx, cy) = sc.camera.project(DVec3::new(1.2, 0.4, 0.0)).unwrap();
    assert!(cx > 32.0 && cy < 24.0, "projection ({cx}, {cy})");
    // the brightest pixel is on the sphere's side facing the light: right of and above its centre
    let (mut best, mut bx, mut by) = (0.0, 0, 0);
    for y in 0..48 {
        for x in 0..64 {
            let v = film.at(x, y).y;
            if v > best {
                (best, bx, by) = (v, x, y);
            }
        }
    }
    assert!(
        (bx as f64) > cx && (by as f64) < cy,
        "brightest pixel at ({bx}, {by}), sphere centre ({cx:.1}, {cy:.1})"
    );
    // the pixel at the sphere's projected centre is covered; the top-left corner sees only background
    assert_eq!(film.alpha[(cy as usize) * 64 + cx as usize], 1.0);
    assert_eq!(film.at(0, 0), DVec3::ZERO);
}

#[test]
fn same_seed_same_bits_for_threads_and_tiles() {
    let sc = parse(ASYM);
    let base =
        render::render(&sc, &RenderOptions { threads: Some(1), tile: 32, progress: None }).unwrap().film;
    for (threads, tile) in [(2, 32), (2, 7), (1, 5)] {
        let f = render::render(&sc, &RenderOptions { threads: Some(threads), tile, progress: None })
            .unwrap()
            .film;
        let same = base
            .xyz
            .iter()
            .zip(&f.xyz)
            .all(|(a, b)| a.to_array().map(f64::to_bits) == b.to_array().map(f64::to_bits));
        assert!(same, "threads {threads}, tile {tile} changed the image");
        assert_eq!(base.alpha, f.alpha);
    }
    // and a different seed changes it (the test can fail)
    let mut other = sc.clone();
    other.settings.seed = 8;
    let f = render::render(&other, &RenderOptions::default()).unwrap().film;
    assert!(base.xyz != f.xyz);
}

/// A box-filtered `auto` scene with a BVH (a cube mesh that shadows the floor) and 3 spp, so
/// that every sample position comes from the multi-jittered pattern, not the pixel centre.
const BOX_MESH: &str = r#"
[camera]
position = [1.5, 2.5, 6]
look_at = [0, 0, 0]
fov = 45
resolution = [37, 29]

[render]
spp = 3
filter = "box"

[[lights]]
type = "point"
position = [3, 5, 2]
spectrum = "D65"
luminous_scale = 40

[materials.cu]
model = "cook-torrance"
preset = "mitsuba"
fresnel = "conductor"
metal = "Cu:mitsuba"
distribution = "beckmann"
alpha = 0.2

[materials.white]
model = "lambert"
albedo = 0.8

[[objects]]
shape = "cube"
material = "cu"
transform = [{ scale = 0.7 }, { rotate = { axis = [0, 1, 0], angle = 30 } }]

[[objects]]
shape = "sphere"
center = [-1.4, 0, 0.5]
radius = 0.6
material = "cu"

[[objects]]
shape = "plane"
point = [0, -0.7, 0]
normal = [0, 1, 0]
material = "white"
"#;

#[test]
fn box_filter_mesh_scene_same_bits_for_threads_and_tiles() {
    let sc = parse(BOX_MESH);
    let run = |threads, tile| {
        render::render(&sc, &RenderOptions { threads: Some(threads), tile, progress: None }).unwrap()
    };
    let base = run(1, 32);
    assert!(base.stats.bvh_built && base.stats.shadow_rays > 0);
    let bits =
        |f: &render::Film| f.xyz.iter().flat_map(|p| p.to_array().map(f64::to_bits)).collect::<Vec<_>>();
    for (threads, tile) in [(2, 32), (2, 1), (2, 5), (1, 13), (2, 64)] {
        let out = run(threads, tile);
        assert!(bits(&base.film) == bits(&out.film), "threads {threads}, tile {tile} changed the image");
        assert_eq!(base.film.alpha, out.film.alpha);
        assert_eq!(base.stats.shadow_rays, out.stats.shadow_rays);
        assert_eq!(base.stats.camera_rays, out.stats.camera_rays);
    }
}

#[test]
fn sphere_under_grazing_light_has_no_wrongly_shadowed_pixels() {
    // a lone convex sphere cannot shadow itself where it is lit, so shadows on == shadows off
    for dir in [[1.0, 0.0, 0.02], [1.0, 1e-3, -0.5], [0.3, -1.0, 0.001]] {
        let text = format!(
            r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
fov = 35
resolution = [160, 160]
[render]
spectral = "grid:20"
[[lights]]
type = "directional"
direction = [{}, {}, {}]
irradiance_scale = 1
[materials.m]
model = "lambert"
[[objects]]
shape = "sphere"
radius = 1
material = "m"
"#,
            -dir[0], -dir[1], -dir[2]
        );
        // the plan would skip shadow rays for a lone convex sphere; force them to test the
        // geometric offset itself
        let mut sc = parse(&text);
        sc.settings.shadows = false;
        let off = render::render(&sc, &RenderOptions::default()).unwrap();
        sc.settings.shadows = true;
        let world = render::world::build(&sc).unwrap();
        let mut plan = prism::plan::Plan::build(&sc).unwrap();
        plan.shadows.iter_mut().for_each(|r| r.iter_mut().for_each(|b| *b = true));
        let ctx = render::integrator::Context::new(&sc, &world, &plan).unwrap();
        let (mut scratch, mut counters) = (ctx.scratch(), Default::default());
        let mut wrong = 0;
        let mut lit = 0;
        for y in 0..sc.camera.height {
            for x in 0..sc.camera.width {
                let on = ctx.sample(x, y, 0, &mut scratch, &mut counters).xyz;
                let o = off.film.at(x as usize, y as usize);
                lit += usize::from(o.y > 0.0);
                wrong += usize::from(on != o);
            }
        }
        let counters: prism::render::stats::Counters = counters;
        assert!(lit > 1000, "too few lit pixels ({lit}) for the test to mean anything");
        assert_eq!(wrong, 0, "light direction {dir:?}: {wrong} of {lit} lit pixels wrongly shadowed");
        assert!(counters.shadow_rays as usize >= lit);
    }
}

/// `text` at `spp` in spectral mode `mode`, rendered in 5-px tiles on one thread, with what a
/// `Context` of it needs (to compute its samples one at a time).
fn packet_render(
    text: &str,
    spp: u32,
    mode: &str,
) -> (prism::scene::Scene, render::RenderOutput, prism::geometry::World, prism::plan::Plan) {
    let mut sc = parse(text);
    sc.settings.spp = spp;
    sc.settings.spectral = prism::scene::SpectralMode::parse(mode).unwrap();
    let opts = RenderOptions { tile: 5, threads: Some(1), ..RenderOptions::default() };
    let out = render::render(&sc, &opts).unwrap();
    let world = render::world::build(&sc).unwrap();
    let plan = prism::plan::Plan::build(&sc).unwrap();
    (sc, out, world, plan)
}

/// The box-filtered film is each pixel's samples summed in order from zero and divided by spp,
/// one `Context::sample` at a time, however the pixel loop groups its camera rays: spp 1, 3, 4
/// and 5 (three of them no multiple of the packet width), tiles of 5 px on a 13×7 image
/// (partial packets at tile ends), a sphere, a plane and a disk (every analytic kind's lanes),
/// a Monte Carlo mode beside `auto`, and an area light (the path that asks the direct-lighting
/// integrator about the camera ray first), and meshes that shadow the scene from two lights
/// (the packet's shadow rays through the BVH together). Colour, coverage and the camera- and
/// shadow-ray counters agree.
#[test]
fn box_film_is_the_per_sample_mean_whatever_the_packets() {
    let base = ASYM
        .replace("resolution = [64, 48]", "resolution = [13, 7]")
        .replace("filter = \"gaussian\"", "filter = \"box\"")
        + r#"
[[objects]]
shape = "disk"
transform = [{ scale = [0.6, 0.6, 0.6] }, { rotate = { axis = [1, 1, 0], angle = 20 } }, { translate = [-1.4, -0.2, 0.5] }]
material = "white"
"#;
    let area = base.clone()
        + r#"
[[lights]]
type = "area"
shape = "rectangle"
transform = [{ scale = [0.8, 0.8, 0.8] }, { rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [-0.5, 2.5, 0.5] }]
spectrum = "D65"
radiance_scale = 4
"#;
    // meshes (their shadow rays wait for the packet's BVH test) under two lights; the slab
    // just above the floor hides some of it from both, so that two lights leave one sample's
    // lit lights
    let meshes = base.clone()
        + r#"
[[lights]]
type = "point"
position = [-3, 4, 3]
spectrum = "D65"
luminous_scale = 20

[[objects]]
shape = "cube"
material = "white"
transform = [{ scale = 0.4 }, { rotate = { axis = [0, 1, 1], angle = 30 } }, { translate = [0.2, 0.9, 1.2] }]

[[objects]]
shape = "cube"
material = "white"
transform = [{ scale = 0.3 }, { translate = [-1.0, 0.3, 1.4] }]

[[objects]]
shape = "cube"
material = "white"
transform = [{ scale = [0.8, 0.1, 0.5] }, { translate = [0.3, -0.7, 1.5] }]
"#;
    for (text, spp, mode) in [
        (&base, 1, "auto"),
        (&base, 3, "auto"),
        (&base, 5, "hero:4"),
        (&base, 4, "auto"),
        (&area, 3, "auto"),
        (&meshes, 4, "auto"),
        (&meshes, 3, "hero:4"),
    ] {
        let (sc, out, world, plan) = packet_render(text, spp, mode);
        let ctx = render::integrator::Context::new(&sc, &world, &plan).unwrap();
        let (mut scratch, mut counters) = (ctx.scratch(), prism::render::stats::Counters::default());
        let (w, h) = (sc.camera.width, sc.camera.height);
        let mut alpha = Vec::new();
        let mut covered = 0;
        for y in 0..h {
            for x in 0..w {
                let (mut acc, mut cov) = (DVec3::ZERO, 0.0);
                for s in 0..spp {
                    let v = ctx.sample(x, y, s, &mut scratch, &mut counters);
                    acc += v.xyz;
                    cov += v.coverage;
                }
                let want = acc / spp as f64;
                let got = out.film.at(x as usize, y as usize);
                let bits = |v: DVec3| v.to_array().map(f64::to_bits);
                assert_eq!(bits(got), bits(want), "{mode}, spp {spp}: pixel ({x}, {y})");
                alpha.push((cov / spp as f64) as f32);
                covered += usize::from(want.y > 0.0);
            }
        }
        let image = out.film.to_image(true, false, Vec::new());
        let got_alpha: Vec<f32> = image.alpha.expect("alpha asked for");
        assert_eq!(got_alpha, alpha, "{mode}, spp {spp}: coverage");
        assert_eq!(out.stats.camera_rays, counters.camera_rays, "{mode}, spp {spp}");
        assert_eq!(out.stats.camera_hits, counters.camera_hits, "{mode}, spp {spp}");
        assert_eq!(out.stats.shadow_rays, counters.shadow_rays, "{mode}, spp {spp}");
        assert!(covered > 40, "{mode}, spp {spp}: only {covered} lit pixels");
    }
}

/// The Gaussian-filtered film is every sample's splat, one `Context::sample` at a time, summed
/// per pixel in row-major source order with Mitsuba's weights (σ = 0.5 px, radius 2 px) and
/// divided by the weight sum, however the pixel loop groups its camera rays: spp 1, 3 and 5
/// (no multiple of the packet width), tiles of 5 px on a 13×7 image (aprons across tile
/// edges), `auto` and a Monte Carlo mode.
#[test]
fn gaussian_film_is_the_splat_of_every_sample_whatever_the_packets() {
    let base = ASYM.replace("resolution = [64, 48]", "resolution = [13, 7]");
    assert!(base.contains("filter = \"gaussian\""), "the scene must ask for the Gaussian");
    for (spp, mode) in [(1, "auto"), (3, "auto"), (5, "hero:4")] {
        let (sc, out, world, plan) = packet_render(&base, spp, mode);
        let ctx = render::integrator::Context::new(&sc, &world, &plan).unwrap();
        let (mut scratch, mut counters) = (ctx.scratch(), prism::render::stats::Counters::default());
        let (w, h) = (sc.camera.width, sc.camera.height);
        let mut samples = Vec::new();
        for y in 0..h {
            for x in 0..w {
                for s in 0..spp {
                    samples.push(ctx.sample(x, y, s, &mut scratch, &mut counters));
                }
            }
        }
        let mut lit = 0;
        for ty in 0..h {
            for tx in 0..w {
                let (mut acc, mut wsum) = (DVec3::ZERO, 0.0);
                for v in &samples {
                    let wy = render::gaussian_weight(v.film.1 - (ty as f64 + 0.5));
                    let wt = wy * render::gaussian_weight(v.film.0 - (tx as f64 + 0.5));
                    if wt > 0.0 {
                        acc += v.xyz * wt;
                        wsum += wt;
                    }
                }
                let want = acc / wsum;
                let got = out.film.at(tx as usize, ty as usize);
                let bits = |v: DVec3| v.to_array().map(f64::to_bits);
                assert_eq!(bits(got), bits(want), "{mode}, spp {spp}: pixel ({tx}, {ty})");
                lit += usize::from(want.y > 0.0);
            }
        }
        assert!(lit > 40, "{mode}, spp {spp}: only {lit} lit pixels");
    }
}
