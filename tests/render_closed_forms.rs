//! The renderer against closed forms: a Lambertian plane under one point light
//! gives L(λ) = ρ(λ)/π · I(λ) cosθ f_att(d), per λ and in XYZ to 1e-5 relative, for each light
//! unit and attenuation mode; ambient adds exactly k_a·L_a; a light below the geometric normal
//! adds 0. Pixel centres (1 spp) are compared with the f64 value at the hit point.

use glam::DVec3;
use prism::colour::Observer;
use prism::render::{self, RenderOptions, integrator::Context};
use prism::scene::{self, Scene, light};

use prism::spectrum::data::illuminant_spectrum;
use prism::spectrum::{LAMBDA_MIN, N_1NM, Spectrum};

const RHO: &str = "400:0.2, 550:0.7, 700:0.4";

fn rho() -> Spectrum {
    scene::spectrum_spec::parse_pairs_str(RHO).unwrap()
}

/// An orthographic camera looking straight down at the plane y = 0 (the hit point of pixel
/// (x, y) is known exactly) and one point light.
fn plane_scene(light: &str, extra: &str) -> Scene {
    let text = format!(
        r#"
[camera]
type = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
view_width = 4
resolution = [16, 12]

[render]
spp = 1
spectral = "grid:1"

{extra}

[[lights]]
{light}

[materials.floor]
model = "lambert"
albedo = "{RHO}"

[[objects]]
shape = "plane"
material = "floor"
"#
    );
    scene::toml_format::parse("plane.toml", &text, std::path::Path::new(".")).unwrap()
}

/// How the test's light is specified, evaluated here from the definitions of conventions §2
/// (independently of the renderer's light code).
#[derive(Clone, Copy)]
struct LightSpec {
    position: [f64; 3],
    /// (D65 or blackbody T) raw shape S(λ)
    blackbody: Option<f64>,
    unit: &'static str,
    value: f64,
    /// f_att(d)
    att: fn(f64) -> f64,
    att_toml: &'static str,
}

impl LightSpec {
    fn toml(&self) -> String {
        let [x, y, z] = self.position;
        let spectrum = match self.blackbody {
            Some(t) => format!("blackbody:{t}"),
            None => "D65".into(),
        };
        format!(
            "type = \"point\"\nposition = [{x}, {y}, {z}]\nspectrum = \"{spectrum}\"\n{} = {}\nattenuation = {}",
            self.unit, self.value, self.att_toml
        )
    }

    fn shape(&self, lam: f64) -> f64 {
        match self.blackbody {
            Some(t) => {
                let (h, c, k) = (6.62607015e-34f64, 299792458.0f64, 1.380649e-23f64);
                let l = lam * 1e-9;
                2.0 * h * c * c / l.powi(5) / ((h * c / (l * k * t)).exp() - 1.0) * 1e-9
            }
            None => illuminant_spectrum("D65").unwrap().eval(lam),
        }
    }

    /// I(λ) [W sr⁻¹ nm⁻¹].
    fn intensity(&self, lam: f64) -> f64 {
        let cmf = Observer::Cie1931_2.cmf();
        let grid: Vec<f64> = (0..N_1NM).map(|i| LAMBDA_MIN + i as f64).collect();
        match self.unit {
            "intensity_scale" => self.value * self.shape(lam),
            "luminous_scale" => {
                let y: f64 =
                    grid.iter().zip(&cmf.xyz).map(|(l, c)| self.shape(*l) * c.y).sum::<f64>() / cmf.y_sum;
                self.value * self.shape(lam) / y
            }
            "power_w" => {
                // trapezoid on the 1 nm grid over 360–830
                let s: Vec<f64> = grid.iter().map(|l| self.shape(*l)).collect();
                let integral: f64 = s.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
                self.value * self.shape(lam) / (4.0 * std::f64::consts::PI * integral)
            }
            u => panic!("{u}"),
        }
    }
}

type Falloff = fn(f64) -> f64;

fn inv_sq(d: f64) -> f64 {
    1.0 / (d * d)
}

/// f64 expected radiance spectrum at the hit of pixel (px, py).
fn expected(
    sc: &Scene,
    spec: &LightSpec,
    intensity: &[f64],
    px: u32,
    py: u32,
    with_ambient: bool,
) -> Vec<f64> {
    let (o, d) = sc.camera.ray(px as f64 + 0.5, py as f64 + 0.5);
    let t = -o.y / d.y;
    let p = o + d * t;
    let v = DVec3::from_array(spec.position) - p;
    let dist = v.length();
    let cos = (v / dist).dot(DVec3::Y);
    let rho = rho();
    (0..N_1NM)
        .map(|i| {
            let lam = LAMBDA_MIN + i as f64;
            let direct = if cos > 0.0 {
                rho.eval(lam) / std::f64::consts::PI * intensity[i] * cos * (spec.att)(dist)
            } else {
                0.0
            };
            let amb = if with_ambient {
                rho.eval(lam) * sc.ambient.as_ref().unwrap().radiance.eval(lam)
            } else {
                0.0
            };
            direct + amb
        })
        .collect()
}

fn xyz_of(l: &[f64]) -> DVec3 {
    let cmf = Observer::Cie1931_2.cmf();
    l.iter().zip(&cmf.xyz).map(|(v, c)| *c * *v).sum::<DVec3>() / cmf.y_sum
}

fn check(sc: &Scene, spec: &LightSpec, with_ambient: bool) -> f64 {
    let intensity: Vec<f64> = (0..N_1NM).map(|i| spec.intensity(LAMBDA_MIN + i as f64)).collect();
    let out = render::render(sc, &RenderOptions::default()).unwrap();
    let world = render::world::build(sc).unwrap();
    let plan = prism::plan::Plan::build(sc).unwrap();
    let ctx = Context::new(sc, &world, &plan).unwrap();
    let lambdas: Vec<f32> = (0..N_1NM).map(|i| (LAMBDA_MIN + i as f64) as f32).collect();
    let mut worst: f64 = 0.0;
    for py in 0..sc.camera.height {
        for px in 0..sc.camera.width {
            let want = expected(sc, spec, &intensity, px, py, with_ambient);
            let got = ctx.spectral_radiance(px, py, 0, &lambdas).unwrap();
            let peak = want.iter().cloned().fold(0.0, f64::max);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-5 * peak.max(1e-30), "pixel ({px},{py}) per-λ: {g} vs {w}");
            }
            let xw = xyz_of(&want);
            let xg = out.film.at(px as usize, py as usize);
            let rel = (xg - xw).abs().max_element() / xw.max_element().max(1e-30);
            worst = worst.max(rel);
            assert!(rel <= 1e-5, "pixel ({px},{py}) XYZ {xg:?} vs {xw:?} ({rel:e})");
        }
    }
    worst
}

const BASE: LightSpec = LightSpec {
    position: [0.7, 2.0, -0.4],
    blackbody: None,
    unit: "intensity_scale",
    value: 3.0,
    att: inv_sq,
    att_toml: "\"inverse-square\"",
};

#[test]
fn lambert_plane_each_light_unit() {
    for (unit, value) in [("intensity_scale", 3.0), ("power_w", 250.0), ("luminous_scale", 7.5)] {
        for blackbody in [None, Some(3200.0)] {
            let spec = LightSpec { unit, value, blackbody, ..BASE };
            let worst = check(&plane_scene(&spec.toml(), ""), &spec, false);
            println!("{unit} {blackbody:?}: worst relative XYZ error {worst:.2e}");
        }
    }
}

#[test]
fn lambert_plane_each_attenuation_mode() {
    let cases: [(Falloff, &str); 4] = [
        (inv_sq, "\"inverse-square\""),
        (|_| 1.0, "\"none\""),
        (|d| 1.0 / (1.0 + 0.5 * d + 0.25 * d * d), "{ quadratic = [1.0, 0.5, 0.25] }"),
        (|d| (1.0 / (0.1 + 0.05 * d * d)).min(1.0), "{ quadratic = [0.1, 0, 0.05], clamp = true }"),
    ];
    for (att, att_toml) in cases {
        let spec = LightSpec { position: [-0.5, 1.5, 0.3], att, att_toml, ..BASE };
        check(&plane_scene(&spec.toml(), ""), &spec, false);
    }
}

#[test]
fn ambient_adds_exactly_ka_la() {
    let amb = "[ambient]\nspectrum = \"A\"\nradiance_scale = 0.003";
    let with = plane_scene(&BASE.toml(), amb);
    check(&with, &BASE, true);
    // and the difference between the two films is exactly XYZ(k_a L_a) in every pixel
    let without = plane_scene(&BASE.toml(), "");
    let a = render::render(&with, &RenderOptions::default()).unwrap().film;
    let b = render::render(&without, &RenderOptions::default()).unwrap().film;
    let ka_la: Vec<f64> = (0..N_1NM)
        .map(|i| {
            let l = LAMBDA_MIN + i as f64;
            rho().eval(l) * illuminant_spectrum("A").unwrap().eval(l) * 0.003
        })
        .collect();
    let want = xyz_of(&ka_la);
    for (pa, pb) in a.xyz.iter().zip(&b.xyz) {
        assert!(
            ((*pa - *pb) - want).abs().max_element() <= 1e-12 * want.max_element().max(1.0),
            "{:?}",
            *pa - *pb
        );
    }
}

#[test]
fn light_below_the_geometric_normal_adds_nothing() {
    let spec = LightSpec { position: [0.2, -1.0, 0.1], ..BASE };
    let sc = plane_scene(&spec.toml(), "");
    let out = render::render(&sc, &RenderOptions::default()).unwrap();
    assert!(out.film.xyz.iter().all(|p| *p == DVec3::ZERO));
    assert_eq!(out.stats.shading.brdf_evaluations, 0);
}

#[test]
fn luminance_normalisation_is_the_one_the_plan_uses() {
    // a luminous_scale = 1 light has unit luminance: Σ S_norm ȳ / Σ ȳ = 1
    let (shape, _) = light::LightShape::new("D65", &illuminant_spectrum("D65").unwrap()).unwrap();
    assert!((light::luminance(&shape.spectrum) - 1.0).abs() < 1e-12);
}

#[test]
fn rgb_albedo_and_rgb_light_render_their_colour() {
    // a white-lit rgb albedo gives that albedo's colour; an rgb(1,1,1) light is D65 with Y = 1
    let text = |albedo: &str, light: &str| {
        format!(
            "[camera]\ntype = \"orthographic\"\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\nview_width = 1\nresolution = [2, 2]\n[render]\nspectral = \"grid:1\"\n[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nspectrum = {light}\nirradiance_scale = 1\n[materials.m]\nmodel = \"lambert\"\nalbedo = {albedo}\n[[objects]]\nshape = \"plane\"\nmaterial = \"m\"\n"
        )
    };
    let white =
        scene::toml_format::parse("a.toml", &text("1.0", "{ rgb = [1, 1, 1] }"), std::path::Path::new("."))
            .unwrap();
    let w = render::render(&white, &RenderOptions::default()).unwrap().film.at(0, 0) * std::f64::consts::PI;
    assert!((w.y - 1.0).abs() < 1e-4, "rgb(1,1,1) light: Y = {}", w.y);
    let sc = scene::toml_format::parse(
        "a.toml",
        &text("{ rgb = [0.6, 0.3, 0.1] }", "{ rgb = [1, 1, 1] }"),
        std::path::Path::new("."),
    )
    .unwrap();
    let xyz = render::render(&sc, &RenderOptions::default()).unwrap().film.at(0, 0) * std::f64::consts::PI;
    let rgb = prism::colour::srgb::xyz_to_linear_srgb(xyz);
    // the polished Jakob–Hanika fit reproduces the colour under D65 (up to the light's 1e-4)
    assert!((rgb - DVec3::new(0.6, 0.3, 0.1)).abs().max_element() < 1e-3, "{rgb:?}");
}
