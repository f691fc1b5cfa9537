//! The metal library against colour-science.
//!
//! `tests/fixtures/metals/metal_colour.json` is made by `tools/fixtures/metal_fixtures.py` from the
//! raw n,k CSVs (n and k linear in λ, end values held) with colour-science 0.4.7. Here prism
//! computes the same colours from its embedded tables, its exact Fresnel and its colour module:
//! XYZ (0–100, D65) to 1e-6 absolute for every bundled id, at normal incidence and at 80°.
//! Also: lazy loading (a non-metal material parses no table; `Cu` parses exactly `Cu`).

use std::sync::Arc;

use glam::{DVec3, Vec3};
use prism::brdf::conductor::{ConductorFresnel, conductor_f64};
use prism::brdf::{ParamValue, ScalarSpectral, SpectralFactor, lookup, metal_params, models};
use prism::colour::{self, Observer, srgb};
use prism::spectrum::metals::{self, Library};
use prism::spectrum::{ComplexIor, N_1NM, OutOfRange, Spectrum, Tabulated, data};
use serde_json::Value;

fn fixture() -> Value {
    let text = include_str!("fixtures/metals/metal_colour.json");
    serde_json::from_str(text).expect("fixture parses")
}

fn v3(v: &Value) -> DVec3 {
    DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

/// R(cosθ, λ) on the 1 nm grid as a spectrum, f64.
fn reflectance(ior: &ComplexIor, cos_theta: f64) -> Spectrum {
    let l: Vec<f64> = (0..N_1NM).map(|i| 360.0 + i as f64).collect();
    let r = l.iter().map(|&l| conductor_f64(cos_theta, ior.n.eval(l), ior.k.eval(l))).collect();
    Spectrum::tabulated(Tabulated::new(l, r, OutOfRange::Clamp).unwrap())
}

/// The same through the production f32 path (`ConductorFresnel::eval_lanes`).
fn reflectance_f32(ior: &Arc<ComplexIor>, cos_theta: f32) -> Spectrum {
    let f = ConductorFresnel::new(ior.clone());
    let lf: Vec<f32> = (0..N_1NM).map(|i| 360.0 + i as f32).collect();
    let mut out = vec![0.0f32; N_1NM];
    f.eval_lanes(cos_theta, &lf, &mut out);
    let l = lf.iter().map(|&x| x as f64).collect();
    Spectrum::tabulated(
        Tabulated::new(l, out.iter().map(|&x| x as f64).collect(), OutOfRange::Clamp).unwrap(),
    )
}

struct Colour {
    xyz: DVec3,
    lin: DVec3,
    enc: DVec3,
    lab: colour::Lab,
}

fn colour_of(r: &Spectrum) -> Colour {
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let xyz = colour::reflectance_xyz(Observer::Cie1931_2, r, &d65);
    let lin = srgb::xyz_to_linear_srgb(xyz / 100.0);
    Colour { xyz, lin, enc: srgb::encode_rgb(lin), lab: colour::xyz_to_lab_d65(xyz / 100.0) }
}

/// Returns the XYZ error.
fn check(id: &str, what: &str, got: &Colour, want: &Value) -> f64 {
    let d = |a: DVec3, b: DVec3| (a - b).abs().max_element();
    let e_xyz = d(got.xyz, v3(&want["XYZ"]));
    assert!(e_xyz <= 1e-6, "{id} {what}: XYZ {:?} vs colour {:?} (Δ {e_xyz:.2e})", got.xyz, want["XYZ"]);
    assert!(d(got.lin, v3(&want["srgb_linear"])) <= 1e-8, "{id} {what}: linear sRGB");
    assert!(d(got.enc, v3(&want["srgb"])) <= 1e-8, "{id} {what}: sRGB");
    assert!(
        got.lab.max_abs_diff(colour::Lab::from_array(v3(&want["lab"]).to_array())) <= 1e-6,
        "{id} {what}: Lab"
    );
    e_xyz
}

#[test]
fn every_metal_colour_matches_colour_science() {
    let fx = fixture();
    let rows = fx["metals"].as_array().unwrap();
    let lib = Library::new();
    let cos80 = 80f64.to_radians().cos();
    // every bundled id has a row, and every Cu and Ni id of conventions §7 is bundled
    for id in ["Cu", "Cu:mcpeak", "Cu:babar", "Cu:mitsuba", "Cu:palik", "Ni", "Ni:rakic", "Ni:palik"] {
        assert!(metals::ids().contains(&id), "{id} not bundled");
    }
    assert_eq!(rows.len(), metals::METALS.len());
    let (mut worst, mut worst_xyz) = ((0.0f64, 0.0f64), 0.0f64);
    for row in rows {
        let id = row["id"].as_str().unwrap();
        let m = metals::data(id).unwrap();
        assert_eq!(row["file"].as_str().unwrap(), format!("spectra/{}", m.path), "{id}");
        let ior = lib.metal(id).unwrap();
        let c0 = colour_of(&reflectance(&ior, 1.0));
        let c80 = colour_of(&reflectance(&ior, cos80));
        worst_xyz = worst_xyz.max(check(id, "0°", &c0, &row["normal"]));
        worst_xyz = worst_xyz.max(check(id, "80°", &c80, &row["deg80"]));
        // ΔE00 by our CIEDE2000 against colour.delta_E
        let de = colour::delta_e_2000(c0.lab, c80.lab);
        let de_colour = row["delta_e00_0_80"].as_f64().unwrap();
        assert!((de - de_colour).abs() < 1e-6, "{id}: ΔE00 {de} vs colour {de_colour}");
        println!(
            "{id:11} XYZ(0°) = {:9.5} {:9.5} {:9.5}   ΔE00(0°, 80°) = {de:.4}",
            c0.xyz.x, c0.xyz.y, c0.xyz.z
        );
        // the production f32 path gives the same colour to rounding
        let f0 = colour_of(&reflectance_f32(&ior, 1.0));
        let f80 = colour_of(&reflectance_f32(&ior, cos80 as f32));
        worst.0 = worst.0.max((f0.xyz - c0.xyz).abs().max_element());
        worst.1 = worst.1.max((f80.xyz - c80.xyz).abs().max_element());
        // the interpolation convention itself: n, k linear in λ between table points
        for p in row["probes"].as_array().unwrap() {
            let l = p["wavelength_nm"].as_f64().unwrap();
            let (n, k) = (ior.n.eval(l), ior.k.eval(l));
            assert!((n - p["n"].as_f64().unwrap()).abs() < 1e-12, "{id} n({l})");
            assert!((k - p["k"].as_f64().unwrap()).abs() < 1e-12, "{id} k({l})");
            assert!((conductor_f64(1.0, n, k) - p["R0"].as_f64().unwrap()).abs() < 1e-12, "{id} R0({l})");
            assert!((conductor_f64(cos80, n, k) - p["R80"].as_f64().unwrap()).abs() < 1e-12, "{id} R80({l})");
        }
    }
    println!("f64 vs colour-science: max |ΔXYZ| = {worst_xyz:.2e} (0–100 scale, all ids, 0° and 80°)");
    println!("f32 production path vs f64: max |ΔXYZ| = {:.2e} (0°), {:.2e} (80°)", worst.0, worst.1);
    assert!(worst.0 < 2e-5 && worst.1 < 2e-5, "{worst:?}");
    assert_eq!(lib.tables_loaded().len(), metals::METALS.len());
}

#[test]
fn a_non_metal_material_parses_no_metal_table() {
    let lib = Library::new();
    for info in models() {
        // every registered model whose defaults use no metal: build it through the library
        let uses = metal_params::uses_metal(info, &[]);
        if uses {
            continue;
        }
        metal_params::instantiate(info, vec![], &lib, None).unwrap();
    }
    let lambert = lookup("lambert").unwrap();
    metal_params::instantiate(lambert, vec![("albedo".into(), ParamValue::Float(0.8))], &lib, None).unwrap();
    // a plastic-like Cook-Torrance (dielectric or Schlick Fresnel), and a conductor given by n, k
    let ct = lookup("cook-torrance").unwrap();
    for given in [
        vec![],
        vec![("fresnel", text("dielectric")), ("eta", ParamValue::Float(1.5))],
        vec![("fresnel", text("schlick")), ("f0", ParamValue::Float(0.04))],
        vec![("fresnel", text("conductor")), ("eta", ParamValue::Float(0.2)), ("k", ParamValue::Float(3.0))],
    ] {
        let given = given.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        metal_params::instantiate(ct, given, &lib, None).unwrap();
    }
    assert!(lib.tables_loaded().is_empty(), "{:?}", lib.tables_loaded());
    // requesting Cu parses exactly that table, once
    lib.metal("Cu").unwrap();
    lib.metal("Cu").unwrap();
    assert_eq!(lib.tables_loaded(), vec!["Cu".to_string()]);
    // a conductor Cook-Torrance: the default metal is Cu (already parsed), an explicit id adds one
    metal_params::instantiate(ct, vec![("fresnel".into(), text("conductor"))], &lib, None).unwrap();
    assert_eq!(lib.tables_loaded(), vec!["Cu".to_string()]);
    metal_params::instantiate(ct, vec![("metal".into(), text("Ni"))], &lib, None).unwrap();
    assert_eq!(lib.tables_loaded(), vec!["Cu".to_string(), "Ni".to_string()]);
}

#[test]
fn conductor_cook_torrance_from_a_fresh_library_loads_only_its_metal() {
    let lib = Library::new();
    let ct = lookup("cook-torrance").unwrap();
    let b = metal_params::instantiate(ct, vec![("fresnel".into(), text("conductor"))], &lib, None).unwrap();
    assert_eq!(lib.tables_loaded(), vec!["Cu".to_string()]);
    assert!(
        matches!(&b.terms()[0].factor, SpectralFactor::OfScalar(f) if f.describe() == "conductor-fresnel(Cu)")
    );
    // bad combinations are input errors naming what is wrong
    let bad = |given: Vec<(&str, ParamValue)>| {
        let given = given.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        metal_params::instantiate(ct, given, &lib, None).unwrap_err().to_string()
    };
    assert!(bad(vec![("metal", text("Cux"))]).contains("unknown metal `Cux` (did you mean `Cu`?)"));
    assert!(
        bad(vec![("fresnel", text("schlick")), ("metal", text("Cu"))])
            .contains("apply to fresnel = conductor")
    );
    assert!(
        bad(vec![("metal", text("Cu")), ("eta", ParamValue::Float(0.2)), ("k", ParamValue::Float(3.0))])
            .contains("not both")
    );
    assert!(
        bad(vec![("fresnel", text("conductor")), ("k", ParamValue::Float(3.0))]).contains("`k` needs `eta`")
    );
    assert!(
        bad(vec![("fresnel", text("conductor")), ("eta", ParamValue::Float(0.2))])
            .contains("is a dielectric")
    );
}

fn text(s: &str) -> ParamValue {
    ParamValue::Text(s.into())
}

fn vec3(v: &Value) -> Vec3 {
    let a: Vec<f32> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect();
    Vec3::new(a[0], a[1], a[2])
}

/// Mitsuba 3 `roughconductor` with its measured `material="Cu"` / `"Ni_palik"` in
/// `scalar_spectral`, `mi.BSDF.eval / cosθ_light` at fixed wavelengths
/// (`tools/mitsuba/metal_values.py`), against `cook-torrance preset=mitsuba fresnel=conductor
/// metal=Cu:mitsuba | Ni:palik`: per-λ F(v·h; n(λ), k(λ)) from the same tables.
#[test]
fn spectral_conductor_cook_torrance_matches_mitsuba_roughconductor() {
    let doc: Value =
        serde_json::from_str(include_str!("fixtures/metals/mitsuba_roughconductor.json")).unwrap();
    let lib = Library::new();
    let (mut worst, mut count) = (0.0f64, 0);
    for case in doc["cases"].as_array().unwrap() {
        let info = lookup(case["model"].as_str().unwrap()).unwrap();
        let given = case["params"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, v)| {
                let v = match v {
                    Value::String(s) => text(s),
                    Value::Number(n) => ParamValue::Float(n.as_f64().unwrap()),
                    other => panic!("{k}: {other}"),
                };
                (k.clone(), v)
            })
            .collect();
        let b = metal_params::instantiate(info, given, &lib, None).unwrap();
        for pair in case["pairs"].as_array().unwrap() {
            let (wi, wo) = (vec3(&pair["wi"]), vec3(&pair["wo"]));
            let lambda: Vec<f32> = pair["wavelength_nm"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap() as f32)
                .collect();
            let mut got = vec![0.0f32; lambda.len()];
            b.eval_lanes(wi, wo, &lambda, &mut got);
            let mut from_terms = vec![0.0f32; lambda.len()];
            b.eval_from_terms(wi, wo, &lambda, &mut from_terms);
            for (j, want) in pair["f"].as_array().unwrap().iter().enumerate() {
                let (want, got) = (want.as_f64().unwrap(), got[j] as f64);
                let err = (got - want).abs();
                assert!(
                    err <= 1e-4 * want.abs() + 1e-9,
                    "{} {:?} at {} nm: prism {got:.7e}, Mitsuba {want:.7e}",
                    case["name"],
                    pair["angles_deg"],
                    lambda[j]
                );
                assert!((from_terms[j] as f64 - got).abs() <= 1e-6 * got.abs() + 1e-12, "term identity");
                if want.abs() > 1e-6 {
                    worst = worst.max(err / want.abs());
                }
                count += 1;
            }
        }
    }
    println!(
        "conductor cook-torrance vs Mitsuba roughconductor (Cu, Ni_palik): {count} values, worst rel {worst:.2e}"
    );
    assert!(count >= 300);
    assert_eq!(lib.tables_loaded(), vec!["Cu:mitsuba".to_string(), "Ni:palik".to_string()]);
}

#[test]
fn user_files_csv_and_mitsuba_spd_pair() {
    let dir = std::env::temp_dir().join(format!("prism-metals-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.csv"), "# mine\nwavelength_nm,n,k\n400,0.5,2\n700,0.3,4\n").unwrap();
    std::fs::write(dir.join("X.eta.spd"), "# Lambda (A) eta\n400 0.5\n700 0.3\n").unwrap();
    std::fs::write(dir.join("X.k.spd"), "400 2\n700 4\n").unwrap();
    let lib = Library::new();
    let a = lib.resolve("m.csv", Some(&dir)).unwrap();
    let b = lib.resolve("X.eta.spd", Some(&dir)).unwrap();
    let c = lib.resolve("X.eta.spd,X.k.spd", Some(&dir)).unwrap();
    assert_eq!((a.n.eval(550.0), a.k.eval(550.0)), (b.n.eval(550.0), b.k.eval(550.0)));
    assert_eq!(b.n, c.n);
    // the rules: prism CSV holds its end values, Mitsuba .spd is zero outside
    assert_eq!(a.n.eval(800.0), 0.3);
    assert_eq!(b.n.eval(800.0), 0.0);
    assert_eq!(lib.tables_loaded().len(), 3); // m.csv, X.eta.spd, X.k.spd (the pair is cached)
    let e = lib.resolve("missing.csv", Some(&dir)).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let e = lib.resolve("Y.spd", Some(&dir)).unwrap_err();
    assert!(e.to_string().contains("needs two .spd files"), "{e}");
    let e = lib.resolve("Coper", None).unwrap_err();
    assert!(e.to_string().contains("unknown metal `Coper`"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
