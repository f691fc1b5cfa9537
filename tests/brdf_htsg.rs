//! HTSG against its independent oracle (`tools/oracles/htsg_oracle.py`: mpmath at 34 digits,
//! the paper's equations, direct summation of Eq. 78 from m = 1) → `tests/fixtures/brdf/oracle_htsg.json`.
//!
//! Bound: |f − f_ref| ≤ 1e-4 · max(f_ref, 1e-6 · f_peak(θ_i, λ)), f_peak the oracle's maximum of
//! ρ_dd over the plane of incidence for the case's (θ_i, λ, parameters). The sweep covers
//! σ0 ∈ [0.001, 1] µm, τ ∈ [0.1, 20] µm, λ ∈ [360, 830] nm, θ up to 89.9°, φ over the circle,
//! Al and Cu, and every decade of g from 1e-6 to 1e3. `cargo test --release --test brdf_htsg
//! -- --nocapture` prints the worst lobe-relative error per decade of g for production and for
//! a fixed 64-term series.

use std::sync::Arc;

use glam::Vec3;
use prism::brdf::htsg::{self, Htsg, SeriesMode};
use prism::brdf::{Brdf, ParamValue, Params, metal_params};
use prism::spectrum::metals::Library;
use serde_json::Value;

fn fixture() -> Value {
    let path = format!("{}/tests/fixtures/brdf/oracle_htsg.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn vec3(v: &Value) -> Vec3 {
    let a: Vec<f32> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect();
    Vec3::new(a[0], a[1], a[2])
}

fn build(p: &Value, lib: &Library, mode: SeriesMode) -> Arc<dyn Brdf> {
    let given = vec![
        ("sigma0_um".to_string(), ParamValue::Float(p["sigma0_um"].as_f64().unwrap())),
        ("tau_um".to_string(), ParamValue::Float(p["tau_um"].as_f64().unwrap())),
        ("diffuse_albedo".to_string(), ParamValue::Float(p["diffuse_albedo"].as_f64().unwrap())),
        ("metal".to_string(), ParamValue::Text(p["metal"].as_str().unwrap().to_string())),
    ];
    let given = metal_params::resolve_params(&htsg::INFO, given, lib, None).unwrap();
    let params = Params::resolve(&htsg::INFO, given).unwrap();
    Arc::new(Htsg::from_params(&params).unwrap().with_series(mode))
}

/// Per decade of g (index: decade + 9, decades −9..3): worst lobe-relative error, case count,
/// worst plain relative error |f − f_ref|/f_ref over the cases with f_ref > 1e-30.
fn errors(mode: SeriesMode) -> (Vec<(f64, usize, f64)>, Vec<String>) {
    let fx = fixture();
    let lib = Library::new();
    let mut per = vec![(0.0f64, 0usize, 0.0f64); 13];
    let mut bad = Vec::new();
    for c in fx["cases"].as_array().unwrap() {
        assert_eq!(c["model"], "htsg");
        let b = build(&c["params"], &lib, mode);
        let (wi, wo) = (vec3(&c["wi"]), vec3(&c["wo"]));
        let l = c["lambda_nm"].as_f64().unwrap();
        let f_ref = c["f"].as_f64().unwrap();
        let scale = f_ref.max(1e-6 * c["f_peak"].as_f64().unwrap());
        let f = b.eval_one(wi, wo, l as f32) as f64;
        let e = (f - f_ref).abs() / scale;
        let g = c["g"].as_f64().unwrap();
        let d = ((g.log10().floor() as i64).clamp(-9, 3) + 9) as usize;
        per[d].0 = per[d].0.max(e);
        per[d].1 += 1;
        if f_ref > 1e-30 {
            per[d].2 = per[d].2.max((f - f_ref).abs() / f_ref);
        }
        if !(e <= 1e-4) {
            bad.push(format!("{c}: prism {f:e}, error {e:e}"));
        }
    }
    (per, bad)
}

fn table(name: &str, per: &[(f64, usize, f64)]) {
    println!("{name}: per decade of g, worst |f - f_ref| / max(f_ref, 1e-6 f_peak) (lobe-relative)");
    println!("  and worst |f - f_ref| / f_ref over cases with f_ref > 1e-30 (relative)");
    for (i, (e, n, r)) in per.iter().enumerate() {
        if *n > 0 {
            println!(
                "  g in [1e{:>2}, 1e{:>2}): {n:3} cases, lobe-relative {e:.2e}, relative {r:.2e}",
                i as i64 - 9,
                i as i64 - 8
            );
        }
    }
}

#[test]
fn production_meets_the_oracle_bound_in_every_decade_of_g() {
    let (per, bad) = errors(SeriesMode::Adaptive);
    table("production (outward log-space series)", &per);
    // the sweep must keep covering 1e-6 ≤ g < 1e3
    for d in -6..3 {
        assert!(per[(d + 9) as usize].1 >= 10, "decade 1e{d} has {} cases", per[(d + 9) as usize].1);
    }
    assert!(bad.is_empty(), "{} cases over the bound:\n{}", bad.len(), bad.join("\n"));
}

#[test]
fn a_fixed_64_term_series_misses_the_bound() {
    let (per, bad) = errors(SeriesMode::Fixed(64));
    table("fixed 64 terms (m = 1..64, each term exact)", &per);
    // at large g the series peaks beyond m = 64: the truncation loses most of D
    assert!(per[9 + 2].0 > 0.5, "{:?}", per[9 + 2]);
    assert!(!bad.is_empty());
}

#[test]
fn specular_delta_reflectance_matches_the_oracle() {
    let fx = fixture();
    let lib = Library::new();
    let mut worst: f64 = 0.0;
    for c in fx["cases"].as_array().unwrap() {
        let b = build(&c["params"], &lib, SeriesMode::Adaptive);
        let spec = b.specular_delta().expect("htsg has a delta lobe");
        let wi = vec3(&c["wi"]).as_dvec3();
        let cos_i = wi.z / wi.length();
        let l = c["lambda_nm"].as_f64().unwrap();
        let want = c["rho_s"].as_f64().unwrap();
        let got = spec.eval(cos_i, l);
        let e = (got - want).abs() / want.max(1e-30);
        worst = worst.max(e);
        assert!(e < 1e-9 || (got - want).abs() < 1e-30, "{c}: {got:e}");
    }
    println!("specular delta ρ_s: worst relative error {worst:.2e}");
}
