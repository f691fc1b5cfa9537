//! Ashikhmin-Shirley, Lafortune and Strauss outside the library: TOML scenes render them,
//! `prism plan` takes the right path for each declared term (Lafortune's scalar vs spectral
//! exponents especially), and `prism brdf list | eval` report them with the library's values.

use std::path::PathBuf;
use std::process::Command;

use prism::brdf::{ParamValue, direction_deg, lookup, metal_params};
use prism::plan::{Plan, TermHow};
use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};
use prism::spectrum::metals::Library;
use serde_json::Value;

fn scene_text(material: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 1.0, 4]
look_at = [0, 0.6, 0]
fov = 35
resolution = [24, 16]
[[lights]]
type = "point"
position = [2, 4, 3]
spectrum = "D65"
luminous_scale = 30
[[lights]]
type = "point"
position = [-3, 2, 2]
spectrum = "blackbody:3000"
luminous_scale = 10
[materials.ball]
{material}
[[objects]]
shape = "sphere"
center = [0, 0.6, 0]
radius = 0.6
material = "ball"
"#
    )
}

fn parse(material: &str) -> Scene {
    scene::toml_format::parse("t.toml", &scene_text(material), std::path::Path::new(".")).unwrap()
}

fn prism(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_prism")).args(args).output().expect("runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-models-b-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// (term name, how) of the ball's material.
fn ball_terms(sc: &Scene) -> Vec<(String, TermHow)> {
    let plan = Plan::build(sc).unwrap();
    let m = plan.materials.iter().find(|m| m.name == "ball").unwrap();
    m.terms.iter().map(|t| (t.name.to_string(), t.how.clone())).collect()
}

#[test]
fn lafortune_plan_is_separable_with_scalar_exponents_and_quadrature_with_spectral_ones() {
    let lobes = "model = \"lafortune\"\nrho_d = 0.3\nlobe1_n = 40\nlobe1_rho = \"400:2, 700:5\"\n\
                 lobe2_cx = 0.8\nlobe2_cy = 0.8\nlobe2_cz = 0.8\nlobe2_rho = 0.4\nlobe2_n = 6";
    let scalar = parse(lobes);
    let terms = ball_terms(&scalar);
    assert_eq!(terms.iter().map(|t| t.0.as_str()).collect::<Vec<_>>(), ["diffuse", "lobe1", "lobe2"]);
    assert!(terms.iter().all(|t| t.1 == TermHow::Separable), "{terms:?}");
    let out = render::render(&scalar, &RenderOptions::default()).unwrap();
    assert_eq!(out.stats.shading.per_wavelength_evaluations, 0);
    assert!(out.stats.shading.brdf_evaluations > 0);

    let spectral = parse(&lobes.replace("lobe1_n = 40", "lobe1_n = \"400:10, 700:200\""));
    let terms = ball_terms(&spectral);
    assert_eq!(terms[0].1, TermHow::Separable);
    assert!(matches!(terms[1].1, TermHow::Quadrature { k, .. } if k > 1), "{terms:?}");
    assert_eq!(terms[2].1, TermHow::Separable, "lobe2 keeps its scalar exponent");
    let out = render::render(&spectral, &RenderOptions::default()).unwrap();
    assert!(out.stats.shading.per_wavelength_evaluations > 0);
    // the node count follows the lobe's λ dependence: n from 10 to 200 needs the whole 1 nm
    // grid to meet the ΔE target, n from 18 to 22 a handful of nodes
    let mild = parse(&lobes.replace("lobe1_n = 40", "lobe1_n = \"400:18, 700:22\""));
    let (TermHow::Quadrature { k: steep_k, .. }, TermHow::Quadrature { k: mild_k, .. }) =
        (terms[1].1.clone(), ball_terms(&mild)[1].1.clone())
    else {
        panic!("lobe1 is not integrated by quadrature")
    };
    assert!(mild_k < 16 && steep_k > mild_k, "steep {steep_k}, mild {mild_k} nodes");

    // and `prism plan` says so
    let path = tmp("lafortune.toml");
    std::fs::write(&path, scene_text(&lobes.replace("lobe1_n = 40", "lobe1_n = \"400:10, 700:200\"")))
        .unwrap();
    let (rc, text, err) = prism(&["plan", path.to_str().unwrap()]);
    assert_eq!(rc, 0, "{err}");
    let line = |name: &str| text.lines().find(|l| l.trim_start().starts_with(name)).unwrap_or("").to_string();
    assert!(line("lobe1").contains("[λ inside the lobe] quadrature"), "{text}");
    assert!(line("lobe2").contains("separable"), "{text}");
}

#[test]
fn ashikhmin_shirley_and_strauss_plans() {
    let schlick =
        parse("model = \"ashikhmin-shirley\"\nrs = \"400:0.1, 700:0.4\"\nrd = 0.6\nnu = 20\nnv = 400");
    let t = ball_terms(&schlick);
    assert_eq!(
        t.iter().map(|t| t.0.as_str()).collect::<Vec<_>>(),
        ["specular-rs", "specular-grazing", "diffuse"]
    );
    assert!(t.iter().all(|t| t.1 == TermHow::Separable), "{t:?}");
    let metal = parse("model = \"ashikhmin-shirley\"\nfresnel = \"conductor\"\nmetal = \"Au\"\nrd = 0.0");
    assert_eq!(ball_terms(&metal), vec![("specular".to_string(), TermHow::Table)]);
    assert!(metal.tables_loaded.iter().any(|id| id == "Au"), "{:?}", metal.tables_loaded);
    let out = render::render(&metal, &RenderOptions::default()).unwrap();
    assert_eq!(out.stats.shading.per_wavelength_evaluations, 0);
    let strauss = parse("model = \"strauss\"\ncolor = \"450:0.2, 650:0.9\"\nsmoothness = 0.7\nmetalness = 1");
    let t = ball_terms(&strauss);
    assert_eq!(
        t.iter().map(|t| t.0.as_str()).collect::<Vec<_>>(),
        ["diffuse", "specular-white", "specular-colour"]
    );
    assert!(t.iter().all(|t| t.1 == TermHow::Separable), "{t:?}");
    for sc in [schlick, strauss] {
        let out = render::render(&sc, &RenderOptions::default()).unwrap();
        let img = out.film.to_image(false, false, vec![]);
        assert!(img.rgb.iter().any(|v| v.iter().any(|c| *c > 0.01)), "the ball is lit");
    }
}

fn eval_cli(model: &str, sets: &[&str], extra: &[&str], wi: &str, wo: &str, nm: &str) -> f64 {
    let mut a = vec!["brdf", "eval", "--model", model, "--wi", wi, "--wo", wo, "--wavelength", nm, "--json"];
    for s in sets {
        a.push("--set");
        a.push(s);
    }
    a.extend_from_slice(extra);
    let (rc, out, err) = prism(&a);
    assert_eq!(rc, 0, "{a:?}: {err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    v["value"].as_f64().unwrap()
}

/// (model, `--set` values, other flags, the same parameters for the library).
type Case = (&'static str, Vec<&'static str>, Vec<&'static str>, Vec<(&'static str, ParamValue)>);

#[test]
fn cli_lists_and_evaluates_the_three_models() {
    for (id, recip, conserves) in
        [("ashikhmin-shirley", true, true), ("lafortune", true, true), ("strauss", false, false)]
    {
        let (rc, out, err) = prism(&["brdf", "list", "--model", id, "--json"]);
        assert_eq!(rc, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v[0]["id"], id);
        assert_eq!(v[0]["reciprocal"], recip, "{id}");
        assert_eq!(v[0]["claims_energy_conservation"], conserves, "{id}");
    }
    let lib = Library::new();
    let num = |v: f64| ParamValue::Float(v);
    let cases: Vec<Case> = vec![
        (
            "ashikhmin-shirley",
            vec!["rs=0.2", "nu=30", "nv=300"],
            vec![],
            vec![("rs", num(0.2)), ("nu", num(30.0)), ("nv", num(300.0))],
        ),
        (
            "ashikhmin-shirley",
            vec!["fresnel=conductor", "rd=0"],
            vec!["--metal", "Au"],
            vec![
                ("fresnel", ParamValue::Text("conductor".into())),
                ("rd", num(0.0)),
                ("metal", ParamValue::Metal(lib.metal("Au").unwrap())),
            ],
        ),
        (
            "lafortune",
            vec!["lobe1_n=400:10,700:200", "lobe2_rho=0.5", "lobe2_cx=1", "lobe2_cy=1"],
            vec![],
            vec![
                (
                    "lobe1_n",
                    ParamValue::Spectrum(prism::spectrum::Spectrum::tabulated(
                        prism::spectrum::Tabulated::new(
                            vec![400.0, 700.0],
                            vec![10.0, 200.0],
                            prism::spectrum::OutOfRange::Clamp,
                        )
                        .unwrap(),
                    )),
                ),
                ("lobe2_rho", num(0.5)),
                ("lobe2_cx", num(1.0)),
                ("lobe2_cy", num(1.0)),
            ],
        ),
        (
            "strauss",
            vec!["smoothness=0.8", "metalness=1", "color=0.6"],
            vec![],
            vec![("smoothness", num(0.8)), ("metalness", num(1.0)), ("color", num(0.6))],
        ),
    ];
    for (id, sets, extra, params) in cases {
        let params = params.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        let b = metal_params::instantiate(lookup(id).unwrap(), params, &lib, None).unwrap();
        for (wi, wo, nm) in [("30,0", "35,175", "550"), ("60,20", "20,250", "480")] {
            let got = eval_cli(id, &sets, &extra, wi, wo, nm);
            let p = |s: &str| -> (f64, f64) {
                let (a, b) = s.split_once(',').unwrap();
                (a.parse().unwrap(), b.parse().unwrap())
            };
            let ((ti, pi), (to, po)) = (p(wi), p(wo));
            let want = b.eval_one(direction_deg(ti, pi), direction_deg(to, po), nm.parse().unwrap()) as f64;
            assert!(
                want > 0.0 && (got - want).abs() <= 1e-6 * want,
                "{id} {sets:?}: cli {got} vs library {want}"
            );
        }
    }
}

#[test]
fn bad_parameters_exit_2_with_one_line() {
    for (args, needle) in [
        (vec!["--model", "ashikhmin-shirley", "--set", "nu=-1"], "outside [0, ∞)"),
        (
            vec![
                "--model",
                "ashikhmin-shirley",
                "--set",
                "rs=0.5",
                "--metal",
                "Cu",
                "--set",
                "fresnel=conductor",
            ],
            "Schlick R_s",
        ),
        (vec!["--model", "lafortune", "--set", "lobe4_n=3"], "no parameter `lobe4_n`"),
        (vec!["--model", "lafortune", "--set", "lobe1_cx=1.5"], "outside [-1, 1]"),
        (vec!["--model", "strauss", "--set", "smoothness=2"], "outside [0, 1]"),
    ] {
        let mut a = vec!["brdf", "eval", "--wi", "30,0", "--wo", "30,180", "--wavelength", "550"];
        a.extend_from_slice(&args);
        let (rc, out, err) = prism(&a);
        assert_eq!(rc, 2, "{a:?}: {err}");
        assert!(out.is_empty() && err.lines().count() == 1 && err.contains(needle), "{a:?}: {err}");
    }
}
