//! `strauss`: Strauss 1990 (`src/brdf/strauss.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use glam::Vec3;

use crate::harness::*;

pub static ROW: Row = Row {
    id: "strauss",
    families: &[
        &[
            ("color", Draw::Spectrum(0.0, 1.0)),
            ("smoothness", Draw::Uniform(0.0, 1.0)),
            ("metalness", Draw::Uniform(0.0, 1.0)),
            ("transparency", Draw::Uniform(0.0, 1.0)),
        ],
        &[
            ("color", Draw::Uniform(0.0, 1.0)),
            ("smoothness", Draw::Uniform(0.99, 1.0)),
            ("metalness", Draw::Uniform(0.0, 1.0)),
            ("transparency", Draw::Fixed(0.0)),
        ],
    ],
    extremes: &[
        &[("smoothness", Val::F(1.0)), ("metalness", Val::F(1.0)), ("color", Val::F(1.0))],
        &[("smoothness", Val::F(0.0)), ("metalness", Val::F(0.0)), ("transparency", Val::F(1.0))],
        &[("smoothness", Val::F(1.0)), ("transparency", Val::F(1.0)), ("color", Val::F(0.0))],
        &[("smoothness", Val::F(0.0)), ("metalness", Val::F(1.0)), ("color", Val::F(0.0))],
    ],
    reciprocal: Claim::Never,
    conserves: Claim::Never,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_strauss.json", rel_tol: 1e-6 },
    limits: &[
        ("off the highlight (r̂·ω_o ≤ 0) f = (1 − m s)(1 − s³)(1 − t) C/π", diffuse_only),
        ("a metal's highlight takes C at normal incidence and turns white at grazing", metal_highlight),
    ],
};

model_tests!();

fn diffuse_only() -> R {
    let mut rng = Rng::new(51);
    let mut seen = 0;
    for _ in 0..200 {
        let (c, s, m, tr) = (rng.f64(), rng.f64(), rng.f64(), rng.f64());
        let b = build(
            "strauss",
            &[("color", f(c)), ("smoothness", f(s)), ("metalness", f(m)), ("transparency", f(tr))],
        );
        let wi = rng.hemisphere();
        let wo = rng.hemisphere();
        if Vec3::new(-wi.x, -wi.y, wi.z).dot(wo) >= 0.0 {
            continue;
        }
        seen += 1;
        let want = (1.0 - m * s) * (1.0 - s * s * s) * (1.0 - tr) * c / PI;
        let got = b.eval_one(wi, wo, 500.0) as f64;
        ensure((got - want).abs() <= 1e-6 * want + 1e-12, || format!("c {c} s {s} m {m} t {tr}: {got} vs {want}"))?;
    }
    ensure(seen > 30, || format!("only {seen} pairs off the highlight"))
}

/// m = 1, C(450) = 0.2, C(650) = 0.9: the highlight (f minus its diffuse part) has C's ratio 4.5
/// at normal incidence (F(0) = 0) and → 1 as θ_i → 90° (F → 1).
fn metal_highlight() -> R {
    let c = prism::spectrum::Spectrum::tabulated(
        prism::spectrum::Tabulated::new(vec![450.0, 650.0], vec![0.2, 0.9], prism::spectrum::OutOfRange::Clamp)
            .unwrap(),
    );
    let b = build(
        "strauss",
        &[("color", prism::brdf::ParamValue::Spectrum(c)), ("smoothness", f(0.8)), ("metalness", f(1.0))],
    );
    let ratio = |th: f64| {
        let wi = dir(th.to_radians().cos(), 0.0);
        let wo = Vec3::new(-wi.x, -wi.y, wi.z);
        // d r_d C/π with d = 1 − 0.8, r_d = 1 − 0.8³
        let diffuse = |l: f32| 0.2 * 0.488 * if l < 500.0 { 0.2 } else { 0.9 } / PI;
        let spec = |l: f32| b.eval_one(wi, wo, l) as f64 - diffuse(l);
        spec(650.0) / spec(450.0)
    };
    let (r0, r89) = (ratio(0.0), ratio(89.99));
    ensure((r0 - 4.5).abs() < 1e-4, || format!("normal incidence: highlight ratio {r0}, want 4.5"))?;
    ensure((r89 - 1.0).abs() < 0.01, || format!("θ_i = 89.99°: highlight ratio {r89}, want → 1"))
}
