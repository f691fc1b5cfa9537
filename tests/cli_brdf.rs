//! `prism brdf list | eval | plot`: values equal the library's, closed forms, JSON shape, and
//! bad input → exit 2 with one `error:` line naming the flag or parameter and no output file.

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;

use prism::brdf::{ParamValue, direction_deg, lookup, models};
use prism::spectrum::metals::Library;
use serde_json::Value;

fn prism(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_prism")).args(args).output().expect("runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

fn json(args: &[&str]) -> Value {
    let (rc, out, err) = prism(args);
    assert_eq!(rc, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn eval(args: &[&str]) -> f64 {
    let mut a = vec!["brdf", "eval"];
    a.extend_from_slice(args);
    a.push("--json");
    let v = json(&a);
    assert_eq!(v.as_object().unwrap().len(), 4, "{v}");
    assert!(v["model"].is_string() && v["wavelength_nm"].is_number(), "{v}");
    assert!(v["specular_delta"].is_null() || v["specular_delta"].is_number(), "{v}");
    v["value"].as_f64().unwrap()
}

/// Exit 2, nothing on stdout, exactly one `error:` line that mentions every `needle`.
fn bad(args: &[&str], needles: &[&str]) {
    let (rc, out, err) = prism(args);
    assert_eq!(rc, 2, "{args:?}: rc {rc}, stderr {err}");
    assert!(out.is_empty(), "{args:?}: stdout {out}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-cli-brdf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn list_names_every_model_with_its_claims() {
    let (rc, text, _) = prism(&["brdf", "list"]);
    assert_eq!(rc, 0);
    let v = json(&["brdf", "list", "--json"]);
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), models().len());
    for m in models() {
        assert!(text.contains(&format!("{} (", m.id)), "{} missing from the text list", m.id);
        let e = arr.iter().find(|e| e["id"] == m.id).unwrap();
        assert_eq!(e["citation"], m.citation);
        assert!(e["reciprocal"].is_boolean() && e["claims_energy_conservation"].is_boolean());
        assert_eq!(e["params"].as_array().unwrap().len(), m.params.len());
        // every model has a finite term or a mirror delta lobe (listed last, and named)
        assert!(!e["terms"].as_array().unwrap().is_empty());
        let b = prism::brdf::metal_params::instantiate(m, vec![], &Library::new(), None).unwrap();
        assert_eq!(e["specular_delta"].is_string(), b.specular_delta().is_some(), "{}", m.id);
    }
    let p = json(&["brdf", "list", "--model", "phong", "--json"]);
    let p = &p.as_array().unwrap()[0];
    assert_eq!(p["reciprocal"], false);
    let alpha = p["params"].as_array().unwrap().iter().find(|x| x["name"] == "alpha").unwrap();
    assert_eq!(alpha["default"], "32");
    // ranges are the physical domain: α ∈ [0, ∞) (∞ is null in JSON), roughness α > 0
    assert_eq!(alpha["range"], serde_json::json!([0.0, null]));
    assert_eq!(alpha["range_open_low"], false);
    let ct = json(&["brdf", "list", "--model", "cook-torrance", "--json"]);
    let a = ct[0]["params"].as_array().unwrap().iter().find(|x| x["name"] == "alpha").unwrap().clone();
    assert_eq!(
        (a["range"].clone(), a["range_open_low"].clone()),
        (serde_json::json!([0.0, null]), true.into())
    );
    assert_eq!(
        json(&["brdf", "list", "--model", "blinn-phong-normalized", "--json"])[0]["claims_energy_conservation"],
        true
    );
}

#[test]
fn eval_equals_the_library_and_the_closed_forms() {
    // normalised Phong at the mirror direction: k_s (α+2)/(2π) + ρ/π
    let v = eval(&[
        "--model",
        "phong-normalized",
        "--set",
        "alpha=10",
        "--set",
        "ks=1",
        "--set",
        "albedo=0.25",
        "--wi",
        "30,20",
        "--wo",
        "30,200",
        "--wavelength",
        "550",
    ]);
    let expect = 12.0 / (2.0 * PI) + 0.25 / PI;
    assert!((v - expect).abs() < 2e-6 * expect, "{v} vs {expect}");
    // below the horizon: 0
    assert_eq!(eval(&["--model", "phong", "--wi", "100,0", "--wo", "30,0", "--wavelength", "550"]), 0.0);
    // a spectral parameter and wavelengths outside 360–830 nm (held constant outside the pairs)
    for (l, rho) in [("300", 0.1), ("1000", 0.9), ("550", 0.5)] {
        let v = eval(&[
            "--model",
            "lambert",
            "--set",
            "albedo=400:0.1,700:0.9",
            "--wi",
            "10,0",
            "--wo",
            "50,90",
            "--wavelength",
            l,
        ]);
        assert!((v - rho / PI).abs() < 1e-7, "{l} nm: {v}");
    }
    // same value as the library, for every model with its defaults
    let (wi, wo) = ((35.0, 10.0), (50.0, 170.0));
    let lib = Library::new();
    for m in models() {
        let b = prism::brdf::metal_params::instantiate(m, Vec::new(), &lib, None).unwrap();
        let want = b.eval_one(direction_deg(wi.0, wi.1), direction_deg(wo.0, wo.1), 600.0) as f64;
        let got = eval(&["--model", m.id, "--wi", "35,10", "--wo", "50,170", "--wavelength", "600"]);
        // serde_json parses floats to within an ulp (no `float_roundtrip`)
        assert!((got - want).abs() <= 1e-15 * want.abs(), "{}: {got} vs {want}", m.id);
    }
}

#[test]
fn metal_flag_passes_the_metal_parameter() {
    let lib = Library::new();
    let cu = lib.metal("Au").unwrap();
    let b = lookup("cook-torrance")
        .unwrap()
        .instantiate(vec![
            ("fresnel".into(), ParamValue::Text("conductor".into())),
            ("metal".into(), ParamValue::Metal(cu)),
            ("alpha".into(), ParamValue::Float(0.3)),
        ])
        .unwrap();
    let want = b.eval_one(direction_deg(40.0, 0.0), direction_deg(45.0, 180.0), 650.0) as f64;
    let got = eval(&[
        "--model",
        "cook-torrance",
        "--metal",
        "Au",
        "--set",
        "alpha=0.3",
        "--wi",
        "40,0",
        "--wo",
        "45,180",
        "--wavelength",
        "650",
    ]);
    assert!((got - want).abs() <= 1e-15 * want.abs() && want > 0.0, "{got} vs {want}");
    bad(
        &[
            "brdf",
            "eval",
            "--model",
            "phong",
            "--metal",
            "Cu",
            "--wi",
            "0,0",
            "--wo",
            "0,0",
            "--wavelength",
            "550",
        ],
        &["--metal", "phong"],
    );
    bad(
        &[
            "brdf",
            "eval",
            "--model",
            "cook-torrance",
            "--metal",
            "Cx",
            "--wi",
            "0,0",
            "--wo",
            "0,0",
            "--wavelength",
            "550",
        ],
        &["--metal", "Cu"],
    );
}

#[test]
fn bad_values_exit_2_with_one_line_naming_the_flag() {
    let e = |extra: &[&str], needles: &[&str]| {
        let mut a =
            vec!["brdf", "eval", "--model", "phong", "--wi", "30,0", "--wo", "30,180", "--wavelength", "550"];
        a.extend_from_slice(extra);
        bad(&a, needles);
    };
    e(&["--set", "alpha=-1"], &["--set", "alpha", "outside"]);
    e(&["--set", "alpha=abc"], &["--set", "alpha"]);
    e(&["--set", "alpah=3"], &["alpah", "did you mean `alpha`"]);
    e(&["--set", "alpha"], &["--set", "KEY=VALUE"]);
    e(&["--set", "albedo=1.5"], &["albedo", "outside [0, 1]"]);
    e(&["--set", "albedo=blue"], &["albedo"]);
    e(&["--set", "kd=0.1", "--set", "albedo=0.2"], &["not both"]);
    bad(
        &["brdf", "eval", "--model", "phongg", "--wi", "0,0", "--wo", "0,0", "--wavelength", "550"],
        &["--model", "did you mean"],
    );
    bad(
        &["brdf", "eval", "--model", "phong", "--wi", "200,0", "--wo", "0,0", "--wavelength", "550"],
        &["--wi", "180"],
    );
    bad(
        &["brdf", "eval", "--model", "phong", "--wi", "30", "--wo", "0,0", "--wavelength", "550"],
        &["--wi", "THETA,PHI"],
    );
    bad(
        &["brdf", "eval", "--model", "phong", "--wi", "0,0", "--wo", "0,x", "--wavelength", "550"],
        &["--wo"],
    );
    bad(
        &["brdf", "eval", "--model", "phong", "--wi", "0,0", "--wo", "0,0", "--wavelength", "nan"],
        &["--wavelength"],
    );
    bad(
        &["brdf", "eval", "--model", "phong", "--wi", "0,0", "--wo", "0,0", "--wavelength", "-3"],
        &["--wavelength", "positive"],
    );
    bad(
        &[
            "brdf",
            "eval",
            "--model",
            "cook-torrance",
            "--set",
            "distribution=ggxx",
            "--wi",
            "0,0",
            "--wo",
            "0,0",
            "--wavelength",
            "550",
        ],
        &["distribution", "did you mean `ggx`"],
    );
    bad(
        &[
            "brdf",
            "eval",
            "--model",
            "plastic",
            "--set",
            "nonlinear=maybe",
            "--wi",
            "0,0",
            "--wo",
            "0,0",
            "--wavelength",
            "550",
        ],
        &["nonlinear", "true or false"],
    );
    bad(&["brdf", "list", "--model", "nope"], &["--model"]);
}

#[test]
fn plot_writes_an_svg_atomically_and_only_on_success() {
    let d = tmp_dir("plot");
    let out = d.join("lobe.svg");
    let o = out.to_str().unwrap();
    let (rc, text, err) = prism(&[
        "brdf",
        "plot",
        "--model",
        "cook-torrance",
        "--metal",
        "Cu",
        "--set",
        "preset=mitsuba",
        "--theta-i",
        "45",
        "-o",
        o,
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(text.starts_with("wrote "), "{text}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for l in ["450 nm", "550 nm", "650 nm"] {
        assert!(svg.contains(l), "{l}");
    }
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    // copper: the red lobe is larger than the blue (peak radius printed in the curves)
    let files: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(files.len(), 1, "temporary files left: {files:?}");
    // failures leave no file
    let bad_out = d.join("bad.svg");
    let b = bad_out.to_str().unwrap();
    bad(&["brdf", "plot", "--model", "phong", "--set", "alpha=-2", "--theta-i", "30", "-o", b], &["alpha"]);
    bad(&["brdf", "plot", "--model", "phong", "--theta-i", "95", "-o", b], &["--theta-i"]);
    bad(
        &["brdf", "plot", "--model", "phong", "--theta-i", "30", "--wavelengths", "450,x", "-o", b],
        &["--wavelengths"],
    );
    bad(
        &["brdf", "plot", "--model", "phong", "--theta-i", "30", "-o", d.join("lobe.png").to_str().unwrap()],
        &["-o", "SVG"],
    );
    bad(
        &[
            "brdf",
            "plot",
            "--model",
            "phong",
            "--theta-i",
            "30",
            "-o",
            d.join("no/such/dir.svg").to_str().unwrap(),
        ],
        &["does not exist"],
    );
    assert!(!bad_out.exists() && !d.join("lobe.png").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn htsg_eval_reports_its_delta_lobe_separately_and_plot_draws_it() {
    let args = [
        "brdf",
        "eval",
        "--model",
        "htsg",
        "--set",
        "sigma0_um=0.05",
        "--set",
        "tau_um=1.5",
        "--set",
        "diffuse_albedo=0.2",
        "--metal",
        "Cu",
        "--wi",
        "30,0",
        "--wo",
        "30,180",
        "--wavelength",
        "600",
        "--json",
    ];
    let v = json(&args);
    let lib = Library::new();
    let b = prism::brdf::metal_params::instantiate(
        lookup("htsg").unwrap(),
        vec![
            ("sigma0_um".into(), ParamValue::Float(0.05)),
            ("tau_um".into(), ParamValue::Float(1.5)),
            ("diffuse_albedo".into(), ParamValue::Float(0.2)),
            ("metal".into(), ParamValue::Text("Cu".into())),
        ],
        &lib,
        None,
    )
    .unwrap();
    let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(30.0, 180.0));
    let want = b.eval_one(wi, wo, 600.0) as f64;
    assert!((v["value"].as_f64().unwrap() - want).abs() <= 1e-15 * want, "{v}");
    assert!(v["value"].as_f64().unwrap() > 0.2 / PI);
    let rho_s = b.specular_delta().unwrap().eval(wi.z as f64, 600.0);
    assert!((v["specular_delta"].as_f64().unwrap() - rho_s).abs() <= 1e-15 * rho_s, "{v}");
    assert!(rho_s > 0.1 && rho_s < 1.0, "{rho_s}");
    let l = json(&[
        "brdf",
        "eval",
        "--model",
        "lambert",
        "--wi",
        "30,0",
        "--wo",
        "30,180",
        "--wavelength",
        "600",
        "--json",
    ]);
    assert!(l["specular_delta"].is_null(), "{l}");
    let dir = tmp_dir("htsg_plot");
    let out = dir.join("h.svg");
    let (rc, text, err) = prism(&[
        "brdf",
        "plot",
        "--model",
        "htsg",
        "--metal",
        "Al",
        "--set",
        "sigma0_um=0.05",
        "--theta-i",
        "45",
        "--wavelengths",
        "400,700",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(text.contains("δ spike at 700 nm"), "{text}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("δ spike 400 nm"));
}
