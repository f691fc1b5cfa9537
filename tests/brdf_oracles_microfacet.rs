//! Independent oracles for the microfacet models:
//! * Mitsuba 3 itself (`tools/mitsuba/brdf_values.py` → `tests/fixtures/brdf/mitsuba_microfacet.json`):
//!   `roughconductor` (= `cook-torrance` preset=mitsuba), `roughplastic`, `plastic` (its diffuse part);
//! * separately written Python f64 implementations (`tools/oracles/*.py` →
//!   `tests/fixtures/brdf/oracle_*.json`) for every model and variant.
//!
//! Tolerance: |prism − oracle| ≤ REL·|oracle| + ABS, with REL = 1e-4 (Mitsuba: float32 throughout)
//! or 2e-6 (Python f64 vs prism's f32 output), ABS = 1e-9 sr⁻¹ for values that underflow
//! differently (Mitsuba zeroes D below 1e-20).

use std::sync::Arc;

use glam::Vec3;
use prism::brdf::cook_torrance::{self, CtFresnel};
use prism::brdf::{Brdf, ParamValue, Params, ScalarSpectral, lookup};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = format!("{}/tests/fixtures/brdf/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))).unwrap()
}

fn vec3(v: &Value) -> Vec3 {
    let a: Vec<f32> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect();
    Vec3::new(a[0], a[1], a[2])
}

fn param_list(params: &Value, skip: &[&str]) -> Vec<(String, ParamValue)> {
    params
        .as_object()
        .unwrap()
        .iter()
        .filter(|(k, _)| !skip.contains(&k.as_str()))
        .map(|(k, v)| {
            let pv = match v {
                Value::String(s) => ParamValue::Text(s.clone()),
                Value::Bool(b) => ParamValue::Bool(*b),
                Value::Number(n) => ParamValue::Float(n.as_f64().unwrap()),
                other => panic!("parameter {k}: {other}"),
            };
            (k.clone(), pv)
        })
        .collect()
}

/// A conductor Fresnel with constant n, k written for this test (Born & Wolf, complex Snell):
/// `brdf::conductor` supplies the production one; this shows the `OfScalar` hook is all it needs.
#[derive(Debug)]
struct TestConductor {
    n: f64,
    k: f64,
}

impl ScalarSpectral for TestConductor {
    fn describe(&self) -> String {
        format!("test-conductor({}, {})", self.n, self.k)
    }
    fn eval(&self, c: f64, _lambda: f64) -> f64 {
        // r_s, r_p with η = n + ik, cosθ_t = sqrt(1 − sin²θ/η²) (principal branch)
        let (n, k) = (self.n, self.k);
        let s2 = 1.0 - c * c;
        // η² = (n² − k²) + 2nk i ; sin²/η² = s2 · conj(η²)/|η²|²
        let (er, ei) = (n * n - k * k, 2.0 * n * k);
        let m2 = er * er + ei * ei;
        let (qr, qi) = (1.0 - s2 * er / m2, s2 * ei / m2); // 1 − sin²/η²
        let r = (qr * qr + qi * qi).sqrt();
        let (tr, ti) = (((r + qr) / 2.0).sqrt(), (((r - qr) / 2.0).sqrt()).copysign(qi)); // cosθ_t
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let abs2 = |a: (f64, f64)| a.0 * a.0 + a.1 * a.1;
        let eta = (n, k);
        let ect = mul(eta, (tr, ti)); // η cosθ_t
        let rs = abs2((c - ect.0, -ect.1)) / abs2((c + ect.0, ect.1));
        let ec = (n * c, k * c);
        let rp = abs2((ec.0 - tr, ec.1 - ti)) / abs2((ec.0 + tr, ec.1 + ti));
        0.5 * (rs + rp)
    }
}

fn build_case(c: &Value) -> Arc<dyn Brdf> {
    let model = c["model"].as_str().unwrap();
    let info = lookup(model).unwrap();
    let params = &c["params"];
    if let Some(n) = params.get("conductor_eta") {
        let given = param_list(params, &["conductor_eta", "conductor_k"]);
        let p = Params::resolve(info, given).unwrap();
        let f = TestConductor { n: n.as_f64().unwrap(), k: params["conductor_k"].as_f64().unwrap() };
        return cook_torrance::build_with_fresnel(&p, CtFresnel::Spectral(Arc::new(f))).unwrap();
    }
    info.instantiate(param_list(params, &["part"])).unwrap_or_else(|e| panic!("{}: {e}", c["name"]))
}

/// Compare every pair of every case whose model is in `models` (and whose `part`, if any, is
/// `part`); returns the worst relative error and the number of values.
fn compare(file: &str, models: &[&str], rel: f64, abs: f64) -> (f64, usize) {
    compare_part(file, models, None, rel, abs)
}

fn compare_part(file: &str, models: &[&str], part: Option<&str>, rel: f64, abs: f64) -> (f64, usize) {
    let doc = load(file);
    let mut worst = 0.0f64;
    let mut n = 0;
    let mut failures = Vec::new();
    for c in doc["cases"].as_array().unwrap() {
        if !models.contains(&c["model"].as_str().unwrap()) {
            continue;
        }
        if part.is_some_and(|p| c["params"].get("part").and_then(Value::as_str) != Some(p)) {
            continue;
        }
        let b = build_case(c);
        let lambda = c.get("wavelength_nm").and_then(Value::as_f64).unwrap_or(550.0) as f32;
        for p in c["pairs"].as_array().unwrap() {
            let (wi, wo) = (vec3(&p["wi"]), vec3(&p["wo"]));
            let want = p["f"].as_f64().unwrap();
            let got = b.eval_one(wi, wo, lambda) as f64;
            let err = (got - want).abs();
            if want.abs() > 1e-6 {
                worst = worst.max(err / want.abs());
            }
            n += 1;
            if !(err <= rel * want.abs() + abs) {
                failures
                    .push(format!("{} {:?}: prism {got:.9e} oracle {want:.9e}", c["name"], p["angles_deg"]));
            }
        }
    }
    assert!(failures.is_empty(), "{} of {n} values off:\n{}", failures.len(), failures.join("\n"));
    assert!(n > 0, "no cases for {models:?} in {file}");
    (worst, n)
}

#[test]
fn cook_torrance_mitsuba_preset_matches_mitsuba_roughconductor() {
    let (worst, n) = compare("mitsuba_microfacet.json", &["cook-torrance"], 1e-4, 1e-9);
    eprintln!("cook-torrance vs Mitsuba roughconductor: {n} values, worst relative error {worst:.2e}");
}

#[test]
fn cook_torrance_variants_match_the_python_f64_oracle() {
    let (worst, n) = compare("oracle_microfacet.json", &["cook-torrance"], 2e-6, 1e-9);
    eprintln!("cook-torrance vs Python f64 oracle: {n} values, worst relative error {worst:.2e}");
}

// ---------------------------------------------------------------- properties (until the shared
// harness `tests/brdf_models.rs` carries rows for these models, and afterwards as a
// variant-by-variant sweep it does not do)

/// Small deterministic generator (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A direction in the upper hemisphere, biased toward grazing and normal incidence.
    fn dir(&mut self) -> Vec3 {
        let u = self.next();
        let ct = match (u * 10.0) as u32 {
            0 => 1e-4 * self.next(),
            1 => 1.0 - 1e-6 * self.next(),
            _ => self.next(),
        };
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        let p = 2.0 * std::f64::consts::PI * self.next();
        Vec3::new((st * p.cos()) as f32, (st * p.sin()) as f32, ct as f32)
    }
}

fn instantiate(model: &str, params: &[(&str, ParamValue)]) -> Arc<dyn Brdf> {
    lookup(model)
        .unwrap()
        .instantiate(params.iter().map(|(k, v)| (k.to_string(), v.clone())).collect())
        .unwrap_or_else(|e| panic!("{model} {params:?}: {e}"))
}

fn text(s: &str) -> ParamValue {
    ParamValue::Text(s.into())
}
fn num(x: f64) -> ParamValue {
    ParamValue::Float(x)
}

/// Every Cook–Torrance variant combination with random roughness.
fn cook_torrance_variants(rng: &mut Rng) -> Vec<Arc<dyn Brdf>> {
    let mut out = Vec::new();
    for dist in ["beckmann", "ggx", "mixture"] {
        for masking in ["v-cavity", "smith-separable", "smith-correlated"] {
            for g1 in ["exact", "mitsuba-rational"] {
                for norm in ["ct1982", "walter2007"] {
                    for fr in ["dielectric", "schlick"] {
                        let a = 10f64.powf(-4.0 + 4.5 * rng.next()).min(3.0);
                        let mut p = vec![
                            ("distribution", text(dist)),
                            ("masking", text(masking)),
                            ("g1", text(g1)),
                            ("normalization", text(norm)),
                            ("fresnel", text(fr)),
                            ("d", num(0.3 * rng.next())),
                        ];
                        if dist != "mixture" {
                            if rng.next() < 0.5 {
                                p.push(("alpha", num(a)));
                            } else {
                                p.push(("alpha_u", num(a)));
                                p.push(("alpha_v", num((a * (0.2 + 3.0 * rng.next())).clamp(1e-4, 3.0))));
                            }
                        }
                        if fr == "dielectric" {
                            p.push(("eta", num(0.5 + 2.5 * rng.next())));
                        } else {
                            p.push(("f0", num(rng.next() * 0.99)));
                        }
                        out.push(instantiate("cook-torrance", &p));
                    }
                }
            }
        }
    }
    out
}

fn check_properties(models: &[Arc<dyn Brdf>], pairs_each: usize, rng: &mut Rng) {
    let lambda = [380.0f32, 450.0, 550.0, 700.0];
    let (mut a, mut b) = ([0.0f32; 4], [0.0f32; 4]);
    for m in models {
        for _ in 0..pairs_each {
            let (wi, wo) = (rng.dir(), rng.dir());
            m.eval_lanes(wi, wo, &lambda, &mut a);
            for &v in &a {
                assert!(v.is_finite() && v >= 0.0, "{m:?} {wi} {wo}: {v}");
            }
            m.eval_from_terms(wi, wo, &lambda, &mut b);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-6 * x.abs().max(1e-3), "terms: {m:?} {wi} {wo}: {x} vs {y}");
            }
            if m.is_reciprocal() {
                m.eval_lanes(wo, wi, &lambda, &mut b);
                for (x, y) in a.iter().zip(&b) {
                    assert!(
                        (x - y).abs() <= 1e-5 * x.abs().max(1e-6),
                        "reciprocity: {m:?} {wi} {wo}: {x} vs {y}"
                    );
                }
            }
        }
    }
}

#[test]
fn cook_torrance_variants_are_finite_nonnegative_decomposable_and_reciprocal() {
    let mut rng = Rng(1);
    let models = cook_torrance_variants(&mut rng);
    assert_eq!(models.len(), 3 * 3 * 2 * 2 * 2);
    check_properties(&models, 2000, &mut rng);
}

/// Directional albedo ∫ f cosθ_i dω_i at `wo`, importance-sampled through a GGX half-vector
/// proposal of roughness `alpha_p` (heavier-tailed than every target, so the variance is finite),
/// stratified n × n.
fn albedo(m: &Arc<dyn Brdf>, wo: Vec3, alpha_p: f64, n: usize) -> f64 {
    let v = wo.as_dvec3();
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (u1, u2) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            let tan2 = alpha_p * alpha_p * u1 / (1.0 - u1);
            let ct = 1.0 / (1.0 + tan2).sqrt();
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            let phi = 2.0 * std::f64::consts::PI * u2;
            let h = glam::DVec3::new(st * phi.cos(), st * phi.sin(), ct);
            let vh = v.dot(h);
            if vh <= 0.0 {
                continue;
            }
            let l = 2.0 * vh * h - v;
            if l.z <= 0.0 {
                continue;
            }
            let d = 1.0
                / (std::f64::consts::PI
                    * alpha_p
                    * alpha_p
                    * ct.powi(4)
                    * (1.0 + tan2 / (alpha_p * alpha_p)).powi(2));
            let pdf = d * ct / (4.0 * vh);
            let f = m.eval_one(l.as_vec3(), wo, 550.0) as f64;
            sum += f * l.z / pdf;
        }
    }
    sum / (n * n) as f64
}

#[test]
fn claimed_energy_conservation_holds_for_cook_torrance() {
    let mut worst = 0.0f64;
    let mut checked = 0;
    for dist in ["beckmann", "ggx"] {
        for masking in ["v-cavity", "smith-separable", "smith-correlated"] {
            for alpha in [0.02, 0.2, 0.8, 2.0] {
                // total reflection (η < 1 beyond the critical angle) is the most energetic Fresnel
                let m = instantiate(
                    "cook-torrance",
                    &[
                        ("preset", text("mitsuba")),
                        ("distribution", text(dist)),
                        ("masking", text(masking)),
                        ("alpha", num(alpha)),
                        ("eta", num(0.01)),
                    ],
                );
                assert!(m.claims_energy_conservation());
                for theta in [0.0f64, 40.0, 75.0, 89.0] {
                    let wo = prism::brdf::direction_deg(theta, 30.0);
                    let a = albedo(&m, wo, alpha * 1.5, 160);
                    assert!(a <= 1.0 + 2e-3, "{dist} {masking} α={alpha} θ={theta}: albedo {a}");
                    worst = worst.max(a);
                    checked += 1;
                }
            }
        }
    }
    eprintln!("cook-torrance walter2007 (η = 0.01, F ≈ 1): {checked} albedos, largest {worst:.6}");
    // and ct1982 does not claim it, rightly: its albedo is ~4× larger
    let ct = instantiate("cook-torrance", &[("alpha", num(0.2)), ("eta", num(0.01))]);
    assert!(!ct.claims_energy_conservation());
    assert!(albedo(&ct, Vec3::Z, 0.3, 160) > 2.0);
}

#[test]
fn plastic_diffuse_part_matches_mitsuba_plastic() {
    let (worst, n) = compare("mitsuba_microfacet.json", &["plastic"], 1e-4, 1e-9);
    eprintln!("plastic vs Mitsuba plastic: {n} values, worst relative error {worst:.2e}");
}

#[test]
fn roughplastic_coating_matches_mitsuba_roughplastic() {
    // zero diffuse: the rough dielectric coating alone (F D G/(4 cos cos)), float32 in Mitsuba
    let (worst, n) = compare_part("mitsuba_microfacet.json", &["roughplastic"], Some("specular"), 1e-4, 1e-9);
    eprintln!("roughplastic coating vs Mitsuba: {n} values, worst relative error {worst:.2e}");
}

#[test]
fn roughplastic_diffuse_matches_mitsuba_within_its_quadrature_error() {
    // Mitsuba integrates the coating's transmittance table with 32² (internal reflectance 128²)
    // Gauss–Legendre nodes over its visible-normal sampling map (3 Newton steps for Beckmann);
    // prism's integrals are converged (see the Python oracle test). The gap is Mitsuba's
    // quadrature error: ≤ 7e-3 relative here (largest for Beckmann α = 0.6, where the rational
    // G1 clamp at a = 1.6 puts a kink inside the integrand), mostly ≤ 1e-3.
    for part in ["diffuse", "both"] {
        let (worst, n) = compare_part("mitsuba_microfacet.json", &["roughplastic"], Some(part), 7e-3, 1e-9);
        eprintln!("roughplastic {part} vs Mitsuba: {n} values, worst relative error {worst:.2e}");
    }
}

#[test]
fn plastic_and_roughplastic_match_the_python_f64_oracle() {
    let (worst, n) = compare("oracle_microfacet.json", &["plastic"], 2e-6, 1e-9);
    eprintln!("plastic vs Python f64 oracle: {n} values, worst relative error {worst:.2e}");
    // the oracle integrates the coating tables independently (72 nodes per piece vs prism's 40);
    // they agree to ≤ 2e-4 (worst: GGX α = 0.02 near grazing), most values to ≤ 1e-5
    let (worst, n) = compare("oracle_microfacet.json", &["roughplastic"], 3e-4, 1e-9);
    eprintln!("roughplastic vs Python f64 oracle: {n} values, worst relative error {worst:.2e}");
}

#[test]
fn plastics_are_finite_nonnegative_decomposable_and_reciprocal() {
    let mut rng = Rng(2);
    let mut models = Vec::new();
    for nl in [false, true] {
        for (ior, rho) in [(1.49, 0.5), (1.9, 0.95), (1.2, 0.0)] {
            let common = [
                ("nonlinear", ParamValue::Bool(nl)),
                ("int_ior", num(ior)),
                ("diffuse_reflectance", num(rho)),
            ];
            models.push(instantiate("plastic", &common));
        }
        for (dist, alpha) in [("beckmann", 0.05), ("ggx", 0.4)] {
            models.push(instantiate(
                "roughplastic",
                &[("distribution", text(dist)), ("alpha", num(alpha)), ("nonlinear", ParamValue::Bool(nl))],
            ));
        }
    }
    check_properties(&models, 5000, &mut rng);
}

#[test]
fn roughplastic_without_diffuse_is_the_rough_dielectric_coating_alone() {
    for (dist, alpha) in [("beckmann", 0.1), ("ggx", 0.3)] {
        let rp = instantiate(
            "roughplastic",
            &[("distribution", text(dist)), ("alpha", num(alpha)), ("diffuse_reflectance", num(0.0))],
        );
        let ct = instantiate(
            "cook-torrance",
            &[
                ("preset", text("mitsuba")),
                ("distribution", text(dist)),
                ("alpha", num(alpha)),
                ("eta", num(1.49 / 1.000277)),
            ],
        );
        let mut rng = Rng(3);
        for _ in 0..2000 {
            let (wi, wo) = (rng.dir(), rng.dir());
            let (a, b) = (rp.eval_one(wi, wo, 550.0), ct.eval_one(wi, wo, 550.0));
            assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-6), "{dist}: {a} vs {b}");
        }
    }
}

#[test]
fn torrance_sparrow_and_blinn_match_the_python_f64_oracle() {
    for model in ["torrance-sparrow", "blinn"] {
        let (worst, n) = compare("oracle_microfacet.json", &[model], 2e-6, 1e-9);
        eprintln!("{model} vs Python f64 oracle: {n} values, worst relative error {worst:.2e}");
    }
}

#[test]
fn torrance_sparrow_and_blinn_properties() {
    let mut rng = Rng(4);
    let mut models = Vec::new();
    for (c, eta, rd) in [(0.05, 1.5, 0.0), (0.01, 0.7, 0.4), (3.0, 2.5, 0.0)] {
        models.push(instantiate("torrance-sparrow", &[("c", num(c)), ("eta", num(eta)), ("rd", num(rd))]));
    }
    for (c3, norm, rd) in [(0.3, "blinn1977", 0.0), (1e-3, "normalized", 0.2), (1.0, "normalized", 0.0)] {
        models.push(instantiate("blinn", &[("c3", num(c3)), ("normalization", text(norm)), ("rd", num(rd))]));
    }
    check_properties(&models, 5000, &mut rng);
    // energy: the normalised facet distributions with F ≈ 1 stay below 1
    for m in [
        instantiate("torrance-sparrow", &[("c", num(0.02)), ("eta", num(0.01))]),
        instantiate("blinn", &[("c3", num(0.3)), ("normalization", text("normalized")), ("eta", num(0.01))]),
    ] {
        assert!(m.claims_energy_conservation());
        for theta in [0.0f64, 45.0, 80.0] {
            let a = albedo(&m, prism::brdf::direction_deg(theta, 0.0), 1.0, 200);
            assert!(a <= 1.0 + 2e-3, "{m:?} θ={theta}: {a}");
        }
    }
}
