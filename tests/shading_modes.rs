//! The lecture's shading modes: Gouraud converges to Phong as the tessellation
//! is refined, flat shading is constant per face, Gouraud equals the vertex values at vertices.

use std::collections::HashMap;

use glam::{DVec3, Vec3};
use prism::colour::image::{RgbImageView, image_delta_e};
use prism::geometry::Ray;
use prism::plan::Plan;
use prism::render::{self, RenderOptions, integrator::Context, shading};
use prism::scene::{self, Scene, ShadingMode};

fn sphere_scene(extra_object: &str, render_extra: &str) -> Scene {
    let text = format!(
        r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
fov = 36
resolution = [96, 96]
[render]
spp = 4
{render_extra}
[[lights]]
type = "point"
position = [2.5, 2.0, 3.0]
spectrum = "D65"
luminous_scale = 12
[[lights]]
type = "point"
position = [-3, 0.5, 2]
spectrum = "blackbody:3000"
luminous_scale = 4
[materials.m]
model = "cook-torrance"
fresnel = "dielectric"
normalization = "walter2007"
distribution = "ggx"
masking = "smith-correlated"
alpha = 0.35
d = 1.0
rd = "400:0.2, 550:0.55, 700:0.7"
[[objects]]
shape = "sphere"
radius = 1
material = "m"
{extra_object}
"#
    );
    scene::toml_format::parse("s.toml", &text, std::path::Path::new(".")).unwrap()
}

fn image(sc: &Scene) -> (Vec<[f32; 3]>, Vec<f64>) {
    let out = render::render(sc, &RenderOptions::default()).unwrap();
    let img = out.film.to_image(false, false, vec![]);
    (img.rgb, out.film.alpha)
}

#[test]
fn gouraud_converges_to_phong_at_least_3x_per_4x_refinement() {
    let (phong, phong_alpha) = image(&sphere_scene("", ""));
    let mut errs = Vec::new();
    for seg in [8, 32, 128] {
        let sc = sphere_scene(&format!("segments = {seg}\nshading = \"gouraud\""), "");
        let (g, alpha) = image(&sc);
        // compare where both images are fully covered (the tessellated silhouette is inscribed)
        let keep: Vec<bool> = phong_alpha.iter().zip(&alpha).map(|(a, b)| *a == 1.0 && *b == 1.0).collect();
        let r: Vec<[f32; 3]> = phong.iter().zip(&keep).map(|(p, k)| if *k { *p } else { [0.0; 3] }).collect();
        let t: Vec<[f32; 3]> = g.iter().zip(&keep).map(|(p, k)| if *k { *p } else { [0.0; 3] }).collect();
        let d = image_delta_e(RgbImageView::new(96, 96, &r), RgbImageView::new(96, 96, &t)).unwrap();
        println!("gouraud {seg:>3} segments vs phong: {d}");
        errs.push(d.mean);
    }
    for w in errs.windows(2) {
        assert!(w[0] >= 3.0 * w[1], "mean ΔE00 {errs:?} does not fall 3× per 4× refinement");
    }
}

#[test]
fn flat_shading_is_constant_per_face() {
    let sc = sphere_scene("segments = 10\nshading = \"flat\"", "");
    let world = render::world::build(&sc).unwrap();
    let plan = Plan::build(&sc).unwrap();
    let ctx = Context::new(&sc, &world, &plan).unwrap();
    let (mut scratch, mut c) = (ctx.scratch(), Default::default());
    let mut faces: HashMap<u32, DVec3> = HashMap::new();
    let mut checked = 0;
    for y in 0..96 {
        for x in 0..96 {
            for s in 0..4 {
                let v = ctx.sample(x, y, s, &mut scratch, &mut c);
                let (o, d) = sc.camera.ray(v.film.0, v.film.1);
                let Some(hit) = world.intersect(&Ray::new(o.as_vec3(), d.as_vec3())) else { continue };
                let prev = *faces.entry(hit.primitive).or_insert(v.xyz);
                assert_eq!(prev, v.xyz, "face {} is not constant", hit.primitive);
                checked += 1;
            }
        }
    }
    assert!(faces.len() > 25 && checked > 10_000, "{} faces, {checked} samples", faces.len());
    // and neighbouring faces differ (the test would pass trivially on a constant image)
    let distinct: std::collections::HashSet<[u64; 3]> =
        faces.values().map(|v| v.to_array().map(f64::to_bits)).collect();
    assert!(distinct.len() > faces.len() / 2);
}

#[test]
fn gouraud_equals_the_vertex_values_at_vertices() {
    for mode in ["vertex", "pixel"] {
        let sc = sphere_scene(
            "segments = 12\nshading = \"gouraud\"",
            &format!("gouraud_shadows = \"{mode}\"\nspectral = \"hero:4\""),
        );
        assert_eq!(sc.objects[0].shading_mode(&sc.settings), ShadingMode::Gouraud);
        let world = render::world::build(&sc).unwrap();
        let plan = Plan::build(&sc).unwrap();
        let ctx = Context::new(&sc, &world, &plan).unwrap();
        let mesh = world.mesh(0).unwrap();
        let mut nonzero = 0;
        for (prim, tri) in mesh.indices.iter().enumerate().step_by(3) {
            for (k, &v) in tri.iter().enumerate() {
                let mut b = Vec3::ZERO;
                b[k] = 1.0;
                let at = shading::gouraud_at(&ctx, 0, prim as u32, b).unwrap();
                let want = shading::vertex_value(&ctx, 0, v).unwrap();
                let tol = 1e-12 * want.abs().max_element().max(1e-30);
                assert!(
                    (at - want).abs().max_element() <= tol,
                    "{mode}: triangle {prim} vertex {v}: {at:?} vs {want:?}"
                );
                nonzero += usize::from(want.y > 0.0);
            }
        }
        assert!(nonzero > 20);
    }
}

#[test]
fn gouraud_vertices_are_evaluated_lazily_once() {
    let sc = sphere_scene("segments = 16\nshading = \"gouraud\"", "");
    let out = render::render(&sc, &RenderOptions::default()).unwrap();
    let world = render::world::build(&sc).unwrap();
    let verts = world.mesh(0).unwrap().positions.len() as u64;
    let v = out.stats.shading.vertex_evaluations;
    // only vertices of triangles that camera rays hit (roughly the front half), each once
    assert!(v > 0 && v < verts, "{v} vertex evaluations for {verts} vertices");
    assert_eq!(out.stats.sphere_tessellation_segments, 16);
    assert!(out.stats.bvh_built);
}

/// Gouraud with per-pixel shadows under two lights, one of them blocked by a small sphere
/// outside the view that shadows the top of a Gouraud-shaded sphere. Where the segment from
/// the surface point to the blocked light crosses the blocker (f64 closed form, away from the
/// penumbra's rim), a pixel is bit-for-bit the unblocked light's interpolated term plus ambient
/// (the render with that light alone), and the blocked light alone leaves ambient only; where
/// the segment clearly misses, the pixel is both lights' terms plus ambient. Both light orders,
/// so the blocked light is the first and the last.
#[test]
fn gouraud_pixel_shadows_drop_exactly_the_blocked_light() {
    let key =
        "[[lights]]\ntype = \"point\"\nposition = [3.0, 0.5, 3.0]\nspectrum = \"D65\"\nluminous_scale = 10\n";
    let fill = "[[lights]]\ntype = \"point\"\nposition = [0.0, 5.0, 3.0]\nspectrum = \"blackbody:3000\"\nluminous_scale = 30\n";
    let (light_b, blocker, radius) = (DVec3::new(0.0, 5.0, 3.0), DVec3::new(0.0, 2.27, 1.44), 0.4);
    let scene_at = |lights: &str, blocker: DVec3| {
        let text = format!(
            r#"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
fov = 36
resolution = [96, 96]
[render]
gouraud_shadows = "pixel"
{lights}
[ambient]
spectrum = "D65"
luminous_scale = 0.05
[materials.m]
model = "lambert"
albedo = "400:0.2, 550:0.5, 700:0.8"
[[objects]]
shape = "sphere"
radius = 1
segments = 24
shading = "gouraud"
material = "m"
[[objects]]
shape = "sphere"
center = [{}, {}, {}]
radius = {radius}
material = "m"
"#,
            blocker.x, blocker.y, blocker.z
        );
        scene::toml_format::parse("s.toml", &text, std::path::Path::new(".")).unwrap()
    };
    let scene_with = |lights: &str| scene_at(lights, blocker);
    // pixel-centre values of the camera rays that hit the Gouraud sphere (object 0)
    let values = |sc: &Scene| -> Vec<Option<(DVec3, DVec3)>> {
        let world = render::world::build(sc).unwrap();
        let plan = Plan::build(sc).unwrap();
        let ctx = Context::new(sc, &world, &plan).unwrap();
        let (mut scratch, mut c) = (ctx.scratch(), Default::default());
        let mut out = Vec::new();
        for y in 0..96 {
            for x in 0..96 {
                let v = ctx.sample(x, y, 0, &mut scratch, &mut c);
                let (o, d) = sc.camera.ray(v.film.0, v.film.1);
                let hit = world.intersect(&Ray::new(o.as_vec3(), d.as_vec3())).filter(|h| h.object == 0);
                out.push(hit.map(|h| (v.xyz, h.p.as_dvec3())));
            }
        }
        out
    };
    let alone_a = values(&scene_with(key));
    let alone_b = values(&scene_with(fill));
    // in the fill light's shadow (true) or not (false), away from the shadow's rim
    let shadow: Vec<Option<bool>> = alone_b
        .iter()
        .map(|h| {
            let (_, p) = (*h)?;
            let d = light_b - p;
            let t = ((blocker - p).dot(d) / d.length_squared()).clamp(0.0, 1.0);
            let miss = (p + d * t - blocker).length() - radius;
            (miss.abs() > 0.03).then_some(miss < 0.0)
        })
        .collect();
    // the ambient term alone (no lights)
    let ambient = values(&scene_with(""));
    // and the fill light unblocked (the blocker moved far off): what its shadow takes away
    let free_b = values(&scene_at(fill, DVec3::new(50.0, 0.0, 0.0)));
    for (name, lights) in [("key, fill", format!("{key}{fill}")), ("fill, key", format!("{fill}{key}"))] {
        let both = values(&scene_with(&lights));
        let (mut shadowed, mut dark, mut lit) = (0, 0, 0);
        for i in 0..both.len() {
            let (Some((v, _)), Some((va, _)), Some((vb, _))) = (both[i], alone_a[i], alone_b[i]) else {
                continue;
            };
            match shadow[i] {
                Some(true) => {
                    shadowed += 1;
                    assert_eq!(
                        v, va,
                        "{name}: pixel {i} in the fill light's shadow: want the key light's term + ambient"
                    );
                    let (amb, free) = (ambient[i].unwrap().0, free_b[i].unwrap().0);
                    assert_eq!(vb, amb, "pixel {i}: the fill light alone, blocked, leaves ambient only");
                    // pixels where the shadow takes away a good part of the value
                    dark += usize::from((free - amb).y > 0.2 * v.y);
                }
                Some(false) => {
                    lit += 1;
                    let amb = ambient[i].unwrap().0;
                    let want = va + vb - amb;
                    assert!(
                        (v - want).abs().max_element() <= 1e-6 * v.y,
                        "{name}: pixel {i} lit by both: {v} vs {want}"
                    );
                }
                None => {}
            }
        }
        println!(
            "{name}: {shadowed} pixels in the fill light's shadow ({dark} lose over 20 % of Y), {lit} lit by both"
        );
        assert!(
            shadowed > 500 && dark > 300 && lit > 1000,
            "{name}: {shadowed} ({dark}) shadowed, {lit} lit"
        );
    }
}
