//! The `rgb` comparison mode: Mitsuba 3 `scalar_rgb`'s reductions of spectral
//! inputs, closed-form Lambert renders in `rgb` and `rgb:point`, the RGB-vs-spectral gap on the
//! default scene, and a copper scene against Mitsuba 3.9.1 `scalar_rgb` itself
//! (`tests/fixtures/mitsuba/rgb_copper.*`, made by `tools/mitsuba/rgb_copper.py`).

use std::f64::consts::PI;
use std::path::Path;

use glam::{DVec3, Vec3};
use prism::brdf::ParamValue;
use prism::colour::image::{DeltaEStats, RgbImageView, image_delta_e};
use prism::render::rgb::{LANES, Reduction, RgbData, RgbPlan, reduce};
use prism::render::{self, RenderOptions, RenderOutput};
use prism::scene::{self, Scene, SpectralMode};
use prism::spectrum::metals::Library;
use prism::spectrum::{ComplexIor, Spectrum};
use serde_json::Value;

const DIR: &str = "tests/fixtures/mitsuba";

fn mitsuba_values() -> Value {
    let text = std::fs::read_to_string(Path::new(DIR).join("rgb_reductions.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["mitsuba"], "3.9.1");
    assert_eq!(v["variant"], "scalar_rgb");
    v["values"].clone()
}

fn rgb_of(v: &Value) -> DVec3 {
    let a: Vec<f64> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(a.len(), 3, "{v}");
    DVec3::new(a[0], a[1], a[2])
}

/// |a − b| ≤ tol · max(|b|, 10⁻³) per channel.
fn assert_close(what: &str, got: DVec3, want: DVec3, tol: f64) {
    let err = ((got - want).abs() / want.abs().max(DVec3::splat(1e-3))).max_element();
    assert!(err <= tol, "{what}: prism {got:?}, expected {want:?} (relative error {err:.2e} > {tol:.0e})");
}

fn pairs(p: &[(f64, f64)]) -> Spectrum {
    scene::spectrum_spec::pairs_to_spectrum(p, prism::spectrum::OutOfRange::Clamp).unwrap()
}

const FLOOR: &[(f64, f64)] =
    &[(360.0, 0.35), (400.0, 0.35), (500.0, 0.42), (600.0, 0.45), (700.0, 0.47), (830.0, 0.47)];
const LIGHT: &[(f64, f64)] =
    &[(360.0, 30.0), (450.0, 34.0), (550.0, 40.0), (650.0, 46.0), (750.0, 50.0), (830.0, 52.0)];

#[test]
fn reductions_are_mitsubas_own_values() {
    let mi = mitsuba_values();
    let lib = Library::new();
    // Mitsuba's values are f32; prism's f64 reduction of the same data agrees to their precision
    let tol = 3e-6;
    for (name, id) in [("Cu", "Cu:mitsuba"), ("Cu_palik", "Cu:palik"), ("Ni_palik", "Ni:palik")] {
        let ior = lib.metal(id).unwrap();
        let m = &mi[format!("material:{name}")];
        assert_close(&format!("{id} η"), reduce(&ior.n, Reduction::Ior, false).rgb, rgb_of(&m["eta"]), tol);
        assert_close(&format!("{id} k"), reduce(&ior.k, Reduction::Ior, false).rgb, rgb_of(&m["k"]), tol);
    }
    // explicit η, k spectra take Mitsuba's <spectrum> rule (D65-weighted), not material='s
    let cu = lib.metal("Cu:mitsuba").unwrap();
    let file = &mi["spectrum-file:Cu"];
    let unbounded = Reduction::Reflectance { bounded: false };
    assert_close("Cu η as <spectrum>", reduce(&cu.n, unbounded, false).rgb, rgb_of(&file["eta"]), tol);
    assert_close("Cu k as <spectrum>", reduce(&cu.k, unbounded, false).rgb, rgb_of(&file["k"]), tol);
    let bounded = Reduction::Reflectance { bounded: true };
    let floor = reduce(&pairs(FLOOR), bounded, false);
    assert_close("floor reflectance", floor.rgb, rgb_of(&mi["reflectance:floor"]), tol);
    assert!(!floor.clamped);
    let over = reduce(&pairs(&[(360.0, 0.0), (500.0, 0.0), (600.0, 1.5), (830.0, 1.5)]), bounded, false);
    assert_close("out-of-gamut reflectance", over.rgb, rgb_of(&mi["reflectance:clamped"]), tol);
    assert!(over.clamped);
    let light = reduce(&pairs(LIGHT), Reduction::Emitter, false);
    assert_close("emitter spectrum", light.rgb, rgb_of(&mi["emitter:light"]), tol);
    let e = reduce(&Spectrum::Constant(3.0), Reduction::Emitter, false);
    assert_close("constant emitter (E white)", e.rgb, rgb_of(&mi["emitter:constant3"]), tol);
    // a reflectance constant is used as is, and D65 emitters are white × luminance
    assert_eq!(reduce(&Spectrum::Constant(0.3), bounded, false).rgb, DVec3::splat(0.3));
    let d65 = prism::spectrum::data::illuminant_spectrum("D65").unwrap();
    let y = scene::light::luminance(&d65);
    assert_close("D65 emitter", reduce(&d65, Reduction::Emitter, false).rgb, DVec3::splat(y), 1e-12);
    // the Mitsuba reader's D65 (Mitsuba's table: the CIE values beyond 780 nm) is white too
    let mi_d65 = scene::mitsuba::spectra::mitsuba_d65().scaled(7.0);
    let y = scene::light::luminance(&mi_d65);
    assert_close(
        "Mitsuba D65 emitter",
        reduce(&mi_d65, Reduction::Emitter, false).rgb,
        DVec3::splat(y),
        1e-12,
    );
}

fn parse(text: &str) -> Scene {
    scene::toml_format::parse("t.toml", text, Path::new(".")).unwrap()
}

fn render_mode(sc: &Scene, mode: SpectralMode) -> RenderOutput {
    let mut sc = sc.clone();
    sc.settings.spectral = mode;
    render::render(&sc, &RenderOptions::default()).unwrap()
}

fn rgb_image(out: &RenderOutput) -> Vec<[f32; 3]> {
    out.film.to_image(false, false, vec![]).rgb
}

/// A plane y = 0 seen from above at pixel centres, two point lights and ambient light.
fn lambert_scene(material: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 4, 4]
look_at = [0, 0, 0]
fov = 50
resolution = [16, 12]
[render]
spp = 1
[[lights]]
type = "point"
position = [1, 3, 1]
spectrum = "D65"
luminous_scale = 20
[[lights]]
type = "point"
position = [-2, 2, 1]
spectrum = "360:30, 450:34, 550:40, 650:46, 750:50, 830:52"
intensity_scale = 1
[ambient]
spectrum = "D65"
luminous_scale = 0.02
[materials.m]
{material}
[[objects]]
shape = "plane"
point = [0, 0, 0]
normal = [0, 1, 0]
material = "m"
"#
    )
}

const LIGHTS: [DVec3; 2] = [DVec3::new(1.0, 3.0, 1.0), DVec3::new(-2.0, 2.0, 1.0)];

/// One pixel centre's hit on y = 0, ω_o, and per light (ω_i, cosθ_i / d²).
type PlaneHit = (DVec3, DVec3, [(DVec3, f64); 2]);

/// Every pixel centre's [`PlaneHit`].
fn plane_geometry(sc: &Scene) -> Vec<PlaneHit> {
    let (w, h) = (sc.camera.width, sc.camera.height);
    let mut out = Vec::new();
    for py in 0..h {
        for px in 0..w {
            let (o, d) = sc.camera.ray(px as f64 + 0.5, py as f64 + 0.5);
            let p = o + d * (-o.y / d.y);
            let wo = (o - p).normalize();
            let l = LIGHTS.map(|q| {
                let v = q - p;
                (v.normalize(), v.y / v.length() / v.length_squared())
            });
            out.push((p, wo, l));
        }
    }
    out
}

#[test]
fn lambert_rgb_render_is_the_closed_form_in_mitsubas_colours() {
    let mi = mitsuba_values();
    let sc = parse(&lambert_scene(
        "model = \"lambert\"\nalbedo = \"360:0.35, 400:0.35, 500:0.42, 600:0.45, 700:0.47, 830:0.47\"",
    ));
    let out = render_mode(&sc, SpectralMode::Rgb { point_samples: false });
    let img = rgb_image(&out);
    // the colours as Mitsuba 3.9.1 scalar_rgb makes them: ρ by its <spectrum> rule, the D65
    // light white × luminance, the tabulated light by its emitter rule
    let rho = rgb_of(&mi["reflectance:floor"]);
    let i_rgb = [DVec3::splat(20.0), rgb_of(&mi["emitter:light"])];
    let ambient = DVec3::splat(0.02);
    for (i, (_, _, l)) in plane_geometry(&sc).iter().enumerate() {
        let e: DVec3 = (0..2).map(|k| i_rgb[k] * l[k].1).sum();
        let want = rho / PI * e + rho * ambient;
        let got = DVec3::new(img[i][0] as f64, img[i][1] as f64, img[i][2] as f64);
        assert_close(&format!("pixel {i}"), got, want, 5e-6);
    }
    let s = &out.stats;
    assert!(s.spectral_mode.contains("Mitsuba 3 scalar_rgb"), "{}", s.spectral_mode);
    assert_eq!(s.shading.brdf_evaluations, 2 * 16 * 12);
    assert_eq!(s.shading.per_wavelength_evaluations, 3 * s.shading.brdf_evaluations);
    assert!(s.tables_loaded.contains(&"D65".to_string()));
}

#[test]
fn rgb_point_samples_every_spectrum_at_650_550_450() {
    let lanes = [650.0, 550.0, 450.0];
    // ρ(λ) = 0.002 (λ − 360): 0.58, 0.38, 0.18 at the lanes
    let sc = parse(&lambert_scene("model = \"lambert\"\nalbedo = \"360:0, 830:0.94\""));
    let out = render_mode(&sc, SpectralMode::Rgb { point_samples: true });
    let img = rgb_image(&out);
    let d65 = prism::spectrum::data::illuminant_spectrum("D65").unwrap();
    let y = scene::light::luminance(&d65);
    let at = |f: &dyn Fn(f64) -> f64| DVec3::new(f(lanes[0]), f(lanes[1]), f(lanes[2]));
    let rho = DVec3::new(0.58, 0.38, 0.18);
    let i_rgb = [at(&|l| 20.0 * d65.eval(l) / y), DVec3::new(46.0, 40.0, 34.0)];
    let ambient = at(&|l| 0.02 * d65.eval(l) / y);
    for (i, (_, _, l)) in plane_geometry(&sc).iter().enumerate() {
        let e: DVec3 = (0..2).map(|k| i_rgb[k] * l[k].1).sum();
        let want = rho / PI * e + rho * ambient;
        let got = DVec3::new(img[i][0] as f64, img[i][1] as f64, img[i][2] as f64);
        assert_close(&format!("pixel {i}"), got, want, 5e-6);
    }
    assert!(out.stats.spectral_mode.contains("650/550/450"), "{}", out.stats.spectral_mode);

    // a conductor: η and k sampled at the lanes, each channel an exact Fresnel of its own n, k
    let metal = "model = \"cook-torrance\"\nfresnel = \"conductor\"\nmetal = \"Cu\"\n\
                 normalization = \"walter2007\"\ndistribution = \"ggx\"\nmasking = \"smith-correlated\"\nalpha = 0.3";
    let sc = parse(&lambert_scene(metal));
    let out = render_mode(&sc, SpectralMode::Rgb { point_samples: true });
    let img = rgb_image(&out);
    let cu = Library::new().metal("Cu").unwrap();
    let info = prism::brdf::lookup("cook-torrance").unwrap();
    let channel = |c: usize| {
        let ior = ComplexIor {
            id: "one channel".into(),
            n: Spectrum::Constant(cu.n.eval(lanes[c])),
            k: Spectrum::Constant(cu.k.eval(lanes[c])),
        };
        let given = sc.materials[0]
            .recipe
            .params
            .iter()
            .map(|(n, v)| match v {
                ParamValue::Metal(_) => (n.clone(), ParamValue::Metal(std::sync::Arc::new(ior.clone()))),
                _ => (n.clone(), v.clone()),
            })
            .collect();
        info.instantiate(given).unwrap()
    };
    let brdfs = [channel(0), channel(1), channel(2)];
    // any frame with z = +y (the BRDF is isotropic)
    let local = |v: DVec3| Vec3::new(v.x as f32, -v.z as f32, v.y as f32);
    for (i, (_, wo, l)) in plane_geometry(&sc).iter().enumerate() {
        let mut want = DVec3::ZERO;
        for (k, (wi, g)) in l.iter().enumerate() {
            let f = DVec3::from_array(std::array::from_fn(|c| {
                brdfs[c].eval_one(local(*wi), local(*wo), 550.0) as f64
            }));
            want += f * i_rgb[k] * *g;
        }
        let got = DVec3::new(img[i][0] as f64, img[i][1] as f64, img[i][2] as f64);
        assert_close(&format!("copper pixel {i}"), got, want, 2e-4);
    }
}

#[test]
fn reduced_metal_parameters_are_point_samples_in_rgb_point() {
    let cu = Library::new().metal("Cu").unwrap();
    let r = reduce(&cu.n, Reduction::Ior, true).rgb;
    assert_eq!(r, DVec3::new(cu.n.eval(650.0), cu.n.eval(550.0), cu.n.eval(450.0)));
    let r = reduce(&cu.k, Reduction::Ior, true).rgb;
    assert_eq!(r, DVec3::new(cu.k.eval(650.0), cu.k.eval(550.0), cu.k.eval(450.0)));
}

#[test]
fn term_path_equals_eval_lanes_for_every_rebuilt_brdf() {
    let default = scene::load(Path::new("scenes/lecture.toml")).unwrap();
    let copper = scene::load(Path::new(DIR).join("rgb_copper.toml").as_path()).unwrap();
    let mut checked = 0;
    for sc in [&default, &copper] {
        for point in [false, true] {
            let brdfs: Vec<_> = sc.materials.iter().map(|m| m.recipe.create().unwrap()).collect();
            let data = RgbData::new(sc, &RgbPlan::new(sc, &brdfs, point)).unwrap();
            for m in 0..sc.materials.len() {
                let (brdf, terms) = data.material_brdf(m);
                let mut u = 0.5f64;
                let mut next = || {
                    u = (u * 9301.0 + 0.218_034) % 1.0;
                    u
                };
                for _ in 0..500 {
                    let mut dir = || {
                        let (z, p) = (next() * 1.1 - 0.1, next() * std::f64::consts::TAU);
                        let r = (1.0 - z * z).max(0.0).sqrt();
                        Vec3::new((r * p.cos()) as f32, (r * p.sin()) as f32, z as f32).normalize()
                    };
                    let (wi, wo) = (dir(), dir());
                    let mut want = [0.0f32; 3];
                    brdf.eval_lanes(wi, wo, &LANES, &mut want);
                    let got = terms(wi, wo);
                    for c in 0..3 {
                        let tol = 1e-5 * want[c].abs().max(1.0);
                        assert!(
                            (got[c] - want[c]).abs() <= tol,
                            "{} lane {c}: terms {got:?} vs eval_lanes {want:?} at {wi:?} {wo:?}",
                            sc.materials[m].name
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 2 * 500 * (default.materials.len() + copper.materials.len()));
}

fn delta_e(reference: &[[f32; 3]], test: &[[f32; 3]], w: usize, h: usize) -> DeltaEStats {
    image_delta_e(RgbImageView::new(w, h, reference), RgbImageView::new(w, h, test)).unwrap()
}

#[test]
fn rgb_differs_from_the_spectral_answer_on_the_default_scene() {
    let mut sc = scene::load(Path::new("scenes/lecture.toml")).unwrap();
    sc.camera.width = 320;
    sc.camera.height = 180;
    let (w, h) = (320, 180);
    let auto = rgb_image(&render_mode(&sc, SpectralMode::Auto));
    let rgb = rgb_image(&render_mode(&sc, SpectralMode::Rgb { point_samples: false }));
    let point = rgb_image(&render_mode(&sc, SpectralMode::Rgb { point_samples: true }));
    let whole = delta_e(&auto, &rgb, w, h);
    let whole_point = delta_e(&auto, &point, w, h);
    // the copper sphere's pixels alone (centre (−0.9, 0.8, 0), radius 0.8): where RGB metals err
    let copper: Vec<usize> = (0..w * h)
        .filter(|&i| {
            let (o, d) = sc.camera.ray((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
            let oc = o - DVec3::new(-0.9, 0.8, 0.0);
            let b = oc.dot(d);
            b * b - oc.length_squared() + 0.8 * 0.8 > 0.05 // well inside the silhouette
        })
        .collect();
    let pick = |img: &[[f32; 3]]| copper.iter().map(|&i| img[i]).collect::<Vec<_>>();
    let cu = delta_e(&pick(&auto), &pick(&rgb), copper.len(), 1);
    let cu_point = delta_e(&pick(&auto), &pick(&point), copper.len(), 1);
    println!("default scene {w}×{h}, rgb vs auto: {whole}");
    println!("default scene {w}×{h}, rgb:point vs auto: {whole_point}");
    println!("copper sphere ({} px), rgb vs auto: {cu}", copper.len());
    println!("copper sphere ({} px), rgb:point vs auto: {cu_point}", copper.len());
    // references §8: RGB-mode metals miss the spectral colour by 0.4–5 ΔE00
    assert!((0.4..=5.0).contains(&cu.mean), "copper rgb vs auto mean {}", cu.mean);
    assert!((0.4..=5.0).contains(&cu_point.mean), "copper rgb:point vs auto mean {}", cu_point.mean);
    assert!(whole.mean < cu.mean && whole.p99 <= 10.0, "{whole}");
}

fn read_exr(path: &Path) -> (usize, usize, Vec<[f32; 3]>) {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), res.height(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, _, px), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    img.layer_data.channel_data.pixels
}

#[test]
fn rgb_mode_matches_mitsuba_scalar_rgb_on_the_copper_scene() {
    let (w, h, reference) = read_exr(&Path::new(DIR).join("rgb_copper.exr"));
    let sc = scene::load(Path::new(DIR).join("rgb_copper.toml").as_path()).unwrap();
    assert_eq!((w, h), (sc.camera.width as usize, sc.camera.height as usize));
    let rgb = render_mode(&sc, SpectralMode::Rgb { point_samples: false });
    let s = delta_e(&reference, &rgb_image(&rgb), w, h);
    let spectral = delta_e(&reference, &rgb_image(&render_mode(&sc, SpectralMode::Auto)), w, h);
    println!("rgb_copper {} spp, prism rgb vs Mitsuba scalar_rgb: {s}", sc.settings.spp);
    println!("rgb_copper {} spp, prism auto vs Mitsuba scalar_rgb: {spectral}", sc.settings.spp);
    assert!(s.lit > w * h / 2, "{s}");
    // the issue's bound
    assert!(s.mean <= 0.1, "mean lit ΔE00 {} > 0.1", s.mean);
    // and this test's own: the floor dilutes the mean, so 0.1 still passes a Mitsuba-`<spectrum>`
    // (D65-weighted) reduction of η, k (mean 0.066, p99 1.04) or Johnson & Christy copper for
    // Mitsuba's `Cu` (0.041, p99 0.53); prism measures 0.008 and p99 0.25 (edge pixels, 64 spp)
    assert!(s.mean <= 0.02 && s.p99 <= 0.35, "{s}");
    // the XML itself through prism's Mitsuba reader: the TOML twin is the same scene
    let xml =
        scene::mitsuba::load(&Path::new(DIR).join("rgb_copper.xml"), &[("spp".into(), "64".into())]).unwrap();
    let mut xs = xml.scene;
    xs.settings.spectral = SpectralMode::Rgb { point_samples: false };
    let twin =
        delta_e(&rgb_image(&rgb), &rgb_image(&render::render(&xs, &RenderOptions::default()).unwrap()), w, h);
    println!("rgb_copper: prism rgb of the XML vs of the TOML twin: {twin}");
    assert!(twin.mean <= 1e-3 && twin.p99 <= 1e-2, "{twin}");
    // the spectral render is a different answer, so the comparison can tell the two apart
    assert!(spectral.mean > 3.0 * s.mean.max(0.05), "{spectral}");
}

#[test]
fn prism_plan_and_stats_say_what_rgb_mode_is() {
    let toml = Path::new(DIR).join("rgb_copper.toml");
    let run = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_prism")).args(args).output().expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let text = run(&["plan", toml.to_str().unwrap(), "--spectral", "rgb"]);
    assert!(
        text.contains("rgb — three lanes in Mitsuba 3 scalar_rgb conventions (comparison only)"),
        "{text}"
    );
    assert!(text.contains("copper.metal `Cu:mitsuba` η → (0.201006, 0.923749, 1.102215)"), "{text}");
    assert!(text.contains("per-λ lanes per shading point and light: 3 (R, G, B)"), "{text}");
    let json: Value =
        serde_json::from_str(&run(&["plan", toml.to_str().unwrap(), "--spectral", "rgb:point", "--json"]))
            .unwrap();
    assert_eq!(json["spectral_mode"], "rgb:point");
    let notes = json["rgb"]["reductions"].as_array().unwrap();
    assert!(notes.iter().any(|n| n.as_str().unwrap().contains("sampled at 650/550/450 nm")), "{notes:?}");
    let dir = std::env::temp_dir().join(format!("prism_rgb_mode_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (out, stats) = (dir.join("cu.exr"), dir.join("cu.json"));
    run(&[
        "render",
        toml.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--spectral",
        "rgb",
        "--spp",
        "1",
        "--quiet",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    let s: Value = serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    assert!(s["spectral_mode"].as_str().unwrap().contains("Mitsuba 3 scalar_rgb"), "{s}");
    let sh = &s["shading"];
    assert_eq!(
        sh["per_wavelength_evaluations"].as_u64().unwrap(),
        3 * sh["brdf_evaluations"].as_u64().unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}
