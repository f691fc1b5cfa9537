//! The specular spike of a mirror delta lobe under a point light with a radius, against its
//! closed form on a plane: an HTSG copper plane (σ0 = 0.01 µm, τ = 1 µm: e^{−g} ≈ 0.95 of the
//! Fresnel reflectance stays in the spike) under a D65 point light of intensity I = s·D65(λ)
//! and radius r at height h, seen by an orthographic camera whose view direction makes angle θ
//! with the normal. Every mirror ray is parallel, so the pixels that see the light are those
//! whose mirror ray passes within r of the light's centre: a disc of radius r (world) in the
//! image for every θ, and they carry exactly L(λ) = ρ_s(cosθ, λ)·I(λ)/(π r²) on top of what the
//! same scene with radius 0 renders (the directional-diffuse and uniform-diffuse terms, which
//! treat the light as a point either way). Pixel centres (1 spp).

use glam::DVec3;
use prism::colour::Observer;
use prism::render::{self, RenderOptions, integrator::Context};
use prism::scene::{self, Scene};
use prism::spectrum::data::illuminant_spectrum;
use prism::spectrum::{LAMBDA_MIN, N_1NM};

const W: u32 = 64;
const VIEW_WIDTH: f64 = 4.0;
const I0: f64 = 40.0;

/// The plane scene: camera at angle `theta_deg` from the normal looking at the point whose
/// mirror ray hits the light's centre (0, h, 0) straight on.
fn spike_scene(theta_deg: f64, h: f64, r: f64, mode: &str) -> Scene {
    spike_scene_with(
        theta_deg,
        h,
        r,
        mode,
        "model = \"htsg\"\nmetal = \"Cu\"\nsigma0_um = 0.01\ntau_um = 1.0",
    )
}

/// [`spike_scene`] with another material (TOML lines of `[materials.cu]`).
fn spike_scene_with(theta_deg: f64, h: f64, r: f64, mode: &str, material: &str) -> Scene {
    let t = theta_deg.to_radians();
    let target = DVec3::new(-h * t.tan(), 0.0, 0.0);
    let v = DVec3::new(t.sin(), -t.cos(), 0.0);
    let p = target - 5.0 * v;
    let text = format!(
        r#"
[camera]
type = "orthographic"
position = [{}, {}, {}]
look_at = [{}, 0, 0]
up = [0, 0, -1]
view_width = {VIEW_WIDTH}
resolution = [{W}, {W}]

[render]
spp = 1
spectral = "{mode}"

[[lights]]
type = "point"
position = [0, {h}, 0]
spectrum = "D65"
intensity_scale = {I0}
radius_m = {r}

[materials.cu]
{material}

[[objects]]
shape = "plane"
material = "cu"
"#,
        p.x, p.y, p.z, target.x
    );
    scene::toml_format::parse("spike.toml", &text, std::path::Path::new(".")).unwrap()
}

/// Per pixel: the signed distance (world) by which its mirror ray misses the light's sphere
/// (≤ 0: it hits), from the camera ray alone, in f64.
fn mirror_miss(sc: &Scene, h: f64, r: f64) -> Vec<f64> {
    let c = DVec3::new(0.0, h, 0.0);
    let mut out = Vec::new();
    for py in 0..W {
        for px in 0..W {
            let (o, d) = sc.camera.ray(px as f64 + 0.5, py as f64 + 0.5);
            let d = d.normalize();
            let p = o + d * (-o.y / d.y);
            let m = DVec3::new(d.x, -d.y, d.z);
            let v = c - p;
            let along = v.dot(m);
            let miss = (v - along * m).length() - r;
            out.push(if along > 0.0 { miss } else { f64::INFINITY });
        }
    }
    out
}

/// The closed form: XYZ of ρ_s(x, λ)·I0·D65(λ)/(π r²) on the 1 nm grid (Σ L cmf / Σȳ).
fn spike_closed_form(sc: &Scene, x: f64, r: f64) -> DVec3 {
    let d65 = illuminant_spectrum("D65").unwrap();
    let rho = sc.materials[0].recipe.create().unwrap().specular_delta().unwrap();
    let cmf = Observer::Cie1931_2.cmf();
    let mut acc = DVec3::ZERO;
    for i in 0..N_1NM {
        let l = LAMBDA_MIN + i as f64;
        acc += cmf.xyz[i] * (rho.eval(x, l) * I0 * d65.eval(l) / (std::f64::consts::PI * r * r));
    }
    acc / cmf.y_sum
}

fn film(sc: &Scene) -> (Vec<DVec3>, prism::render::stats::Stats) {
    let out = render::render(sc, &RenderOptions::default()).unwrap();
    (out.film.xyz, out.stats)
}

/// Pixels whose spike (film with radius r − film with radius 0) is positive, and those the
/// geometry says must see the sphere (pixels within 1e-4 of the rim are left out of both).
fn footprints(spike: &[DVec3], miss: &[f64]) -> (usize, usize, usize) {
    let (mut seen, mut want, mut wrong) = (0, 0, 0);
    for (s, m) in spike.iter().zip(miss) {
        if m.abs() < 1e-4 {
            continue;
        }
        let lit = s.y > 0.0;
        seen += lit as usize;
        want += (*m <= 0.0) as usize;
        wrong += (lit != (*m <= 0.0)) as usize;
    }
    (seen, want, wrong)
}

#[test]
fn spike_is_rho_s_times_i_over_pi_r2_on_the_disc_the_sphere_subtends() {
    let (h, r) = (2.0, 0.5);
    for theta in [0.0, 35.0] {
        let with = spike_scene(theta, h, r, "auto");
        let (a, stats) = film(&with);
        let (b, stats0) = film(&spike_scene(theta, h, 0.0, "auto"));
        let spike: Vec<DVec3> = a.iter().zip(&b).map(|(a, b)| *a - *b).collect();
        let miss = mirror_miss(&with, h, r);
        let (seen, want, wrong) = footprints(&spike, &miss);
        // the disc of radius r = 8 px: π·64 ≈ 201 pixel centres
        let disc = std::f64::consts::PI * (r / VIEW_WIDTH * W as f64).powi(2);
        assert!((want as f64 - disc).abs() < 0.05 * disc, "θ {theta}: {want} vs {disc}");
        assert_eq!((wrong, seen), (0, want), "θ {theta}");
        let x = theta.to_radians().cos();
        let expect = spike_closed_form(&with, x, r);
        for (s, m) in spike.iter().zip(&miss) {
            if *m < -1e-4 {
                let e = (*s - expect).abs().max_element() / expect.y;
                assert!(e < 2e-5, "θ {theta}: {s} vs {expect} ({e:e})");
            } else if *m > 1e-4 {
                assert_eq!(*s, DVec3::ZERO, "θ {theta}: spike outside the disc");
            }
        }
        // the spike's share of the pixel: the haze of σ0 = 0.01 µm is ≈ 10× fainter
        let centre = (W / 2 * W + W / 2) as usize;
        assert!(spike[centre].y > 5.0 * b[centre].y, "{} vs {}", spike[centre].y, b[centre].y);
        // counters: one rendered spike per disc pixel; with radius 0, one skipped per hit
        let inside = miss.iter().filter(|m| **m <= 0.0).count() as u64;
        assert_eq!((stats.shading.specular_spikes, stats.skipped.htsg_spike), (inside, 0));
        assert_eq!((stats0.shading.specular_spikes, stats0.skipped.htsg_spike), (0, (W * W) as u64));
    }
}

#[test]
fn spike_radiance_does_not_fall_off_with_distance_and_matches_per_wavelength() {
    // I/(π r²) holds from any distance: the light twice as high with twice the radius gives the
    // same radiance × 1/4 (r² in the denominator), the same disc in the image × 2 in radius.
    let (a1, _) = film(&spike_scene(0.0, 2.0, 0.25, "auto"));
    let (a0, _) = film(&spike_scene(0.0, 2.0, 0.0, "auto"));
    let (b1, _) = film(&spike_scene(0.0, 4.0, 0.25, "auto"));
    let (b0, _) = film(&spike_scene(0.0, 4.0, 0.0, "auto"));
    let centre = (W / 2 * W + W / 2) as usize;
    let sa = a1[centre] - a0[centre];
    let sb = b1[centre] - b0[centre];
    assert!(sa.y > 0.0 && ((sb - sa).abs().max_element() / sa.y) < 1e-9, "{sa} vs {sb}");
    // per wavelength, through the validation path: ρ_s(1, λ)·I0·D65(λ)/(π r²)
    let sc = spike_scene(0.0, 2.0, 0.25, "grid:1");
    let sc0 = spike_scene(0.0, 2.0, 0.0, "grid:1");
    let ctx_world = prism::render::world::build(&sc).unwrap();
    let plan = prism::plan::Plan::build(&sc).unwrap();
    let ctx = Context::new(&sc, &ctx_world, &plan).unwrap();
    let w0 = prism::render::world::build(&sc0).unwrap();
    let plan0 = prism::plan::Plan::build(&sc0).unwrap();
    let ctx0 = Context::new(&sc0, &w0, &plan0).unwrap();
    let lambda = [400.0f32, 550.0, 700.0];
    let l1 = ctx.spectral_radiance(W / 2, W / 2, 0, &lambda).unwrap();
    let l0 = ctx0.spectral_radiance(W / 2, W / 2, 0, &lambda).unwrap();
    let d65 = illuminant_spectrum("D65").unwrap();
    let rho = sc.materials[0].recipe.create().unwrap().specular_delta().unwrap();
    for k in 0..3 {
        let l = lambda[k] as f64;
        let want = rho.eval(1.0, l) * I0 * d65.eval(l) / (std::f64::consts::PI * 0.0625);
        assert!(((l1[k] - l0[k]) - want).abs() < 1e-9 * want, "{l}: {} vs {want}", l1[k] - l0[k]);
    }
}

#[test]
fn every_spectral_mode_renders_the_same_spike() {
    let (h, r) = (2.0, 0.5);
    let theta = 35.0;
    let spike_of = |mode: &str| {
        let (a, _) = film(&spike_scene(theta, h, r, mode));
        let (b, _) = film(&spike_scene(theta, h, 0.0, mode));
        a.iter().zip(&b).map(|(a, b)| *a - *b).collect::<Vec<DVec3>>()
    };
    let miss = mirror_miss(&spike_scene(theta, h, r, "auto"), h, r);
    let auto = spike_of("auto");
    let grid = spike_of("grid:1");
    let centre = (W / 2 * W + W / 2) as usize;
    let mut worst = 0.0f64;
    for (a, g) in auto.iter().zip(&grid) {
        // to rounding: the auto table (midpoint error ≤ 1e-5·Y_light, measured 1.5e-8 of the
        // spike's Y) against grid:1's f32 lanes
        worst = worst.max((*a - *g).abs().max_element() / auto[centre].y);
        assert!((*a - *g).abs().max_element() <= 1e-6 * auto[centre].y, "{a} vs {g}");
    }
    eprintln!("auto vs grid:1: max |ΔXYZ| of the spike {worst:.2e} of its Y");
    // Y of the spike summed over the disc, against auto: grid:5 to 1e-3, 8 Gauss nodes to 5e-3 (copper's Fresnel edge near 570 nm), 4 hero
    // wavelengths per pixel over ≈ 200 pixels to 3 %, the rgb modes (a different reduction of
    // n, k and the light) to 5 %
    let disc_y = |s: &[DVec3]| s.iter().zip(&miss).filter(|(_, m)| **m < 0.0).map(|(v, _)| v.y).sum::<f64>();
    let auto_y = disc_y(&auto);
    for (mode, tol) in
        [("grid:5", 1e-3), ("quadrature:8", 5e-3), ("hero:4", 0.03), ("rgb", 0.05), ("rgb:point", 0.05)]
    {
        let s = spike_of(mode);
        let (seen, want, wrong) = footprints(&s, &miss);
        assert_eq!((wrong, seen), (0, want), "{mode}");
        let rel = (disc_y(&s) - auto_y).abs() / auto_y;
        eprintln!("{mode}: disc Y rel. difference to auto {rel:.2e}");
        assert!(rel < tol, "{mode}: disc Y {} vs auto {auto_y} ({rel:e})", disc_y(&s));
    }
}

#[test]
fn the_plan_says_whether_the_spike_is_rendered() {
    let with = prism::plan::Plan::build(&spike_scene(0.0, 2.0, 0.5, "auto")).unwrap();
    let d = with.materials[0].delta.as_ref().unwrap();
    assert!(d.rendered && d.lights == [0], "{d:?}");
    assert!(d.reason.contains("spike seen in the mirror direction of lights with a radius"), "{}", d.reason);
    let text = prism::plan::print::to_text(&with);
    assert!(text.contains("a lookup in an XYZ(x) table of ρ_s per light shape"), "{text}");
    let json = prism::plan::print::to_json(&with, true);
    assert_eq!(json["materials"][0]["specular_delta"]["rendered"], true);
    let without = prism::plan::Plan::build(&spike_scene(0.0, 2.0, 0.0, "auto")).unwrap();
    let d = without.materials[0].delta.as_ref().unwrap();
    assert!(!d.rendered && d.lights.is_empty() && d.reason.starts_with("spike not rendered (delta × delta)"));
    assert_ne!(with.hash, without.hash);
}

/// Mitsuba's smooth conductor (`smooth-conductor`): black under a point light without a radius,
/// and with one exactly the light sphere's radiance I/(π r²) times the exact conductor Fresnel
/// on the disc it subtends (the Fresnel computed here from the metal's n, k, not through the
/// model).
#[test]
fn a_smooth_conductor_mirrors_the_light_sphere_and_is_black_elsewhere() {
    let (h, r) = (2.0, 0.5);
    let au = prism::spectrum::metals::Library::new().metal("Au").unwrap();
    let d65 = illuminant_spectrum("D65").unwrap();
    let cmf = Observer::Cie1931_2.cmf();
    for theta in [0.0, 35.0] {
        let mat = "model = \"smooth-conductor\"\nmetal = \"Au\"";
        let (dark, _) = film(&spike_scene_with(theta, h, 0.0, "auto", mat));
        assert!(dark.iter().all(|v| *v == DVec3::ZERO), "θ {theta}: a mirror under a point light is black");
        let sc = spike_scene_with(theta, h, r, "auto", mat);
        let (img, stats) = film(&sc);
        let x = theta.to_radians().cos();
        let mut expect = DVec3::ZERO;
        for i in 0..N_1NM {
            let l = LAMBDA_MIN + i as f64;
            let f = prism::brdf::conductor::conductor_f64(x, au.n.eval(l), au.k.eval(l));
            expect += cmf.xyz[i] * (f * I0 * d65.eval(l) / (std::f64::consts::PI * r * r));
        }
        expect /= cmf.y_sum;
        let miss = mirror_miss(&sc, h, r);
        let mut inside = 0;
        for (v, m) in img.iter().zip(&miss) {
            if *m < -1e-4 {
                inside += 1;
                let e = (*v - expect).abs().max_element() / expect.y;
                assert!(e < 2e-5, "θ {theta}: {v} vs {expect} ({e:e})");
            } else if *m > 1e-4 {
                assert_eq!(*v, DVec3::ZERO, "θ {theta}: light outside the mirror image");
            }
        }
        assert!(inside > 150 && stats.shading.specular_spikes >= inside as u64, "θ {theta}: {inside}");
    }
}
