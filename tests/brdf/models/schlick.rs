//! `schlick`: Schlick 1994 (`src/brdf/schlick.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use glam::DVec3;
use prism::brdf::albedo::{Options, integrate_hemisphere};
use prism::brdf::schlick::schlick_weight;

use crate::harness::*;

pub static ROW: Row = Row {
        id: "schlick",
        families: &[
            &[
                ("C", Draw::Spectrum(0.0, 1.0)),
                ("r", Draw::LogUniform(1e-4, 1.0)),
                ("p", Draw::LogUniform(1e-4, 1.0)),
            ],
            &[
                ("C", Draw::Uniform(0.0, 1.0)),
                ("r", Draw::Uniform(0.2, 1.0)),
                ("p", Draw::Uniform(0.0001, 1.0)),
            ],
        ],
        extremes: &[
            &[("C", Val::F(1.0)), ("r", Val::F(1e-4)), ("p", Val::F(1e-4))],
            &[("C", Val::F(1.0)), ("r", Val::F(0.2)), ("p", Val::F(1.0))],
            // just below the claim threshold: no claim (the albedo exceeds 1 at grazing)
            &[("C", Val::F(1.0)), ("r", Val::F(0.16)), ("p", Val::F(1.0))],
            &[("C", Val::F(1.0)), ("r", Val::F(0.1)), ("p", Val::F(1.0))],
            &[("C", Val::F(0.0)), ("r", Val::F(1.0)), ("p", Val::F(1.0))],
        ],
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_schlick.json", rel_tol: 1e-5 },
        limits: &[
            ("r = 1 is S_λ(u)/(4π)", schlick_rough),
            ("Z(t)/π is a normalised half-vector distribution", schlick_ndf),
            ("Fresnel: F(1) = F0, F(0) = 1; C = 1 removes the u dependence", schlick_fresnel),
            (
                "albedo exceeds 1 at grazing for r = 0.1 (no claim), not for r = 0.2",
                schlick_grazing_excess,
            ),
        ],
};

model_tests!();

fn schlick_rough() -> R {
    let b = build("schlick", &[("C", f(0.3)), ("r", f(1.0)), ("p", f(1.0))]);
    for (wi, wo) in upper_pairs(1000, 15) {
        let u = wo.as_dvec3().dot((wi + wo).as_dvec3().normalize());
        let expect = (0.3 + 0.7 * (1.0 - u).powi(5)) / (4.0 * PI);
        let v = b.eval_one(wi, wo, 550.0) as f64;
        ensure(rel(v, expect) < 1e-5, || format!("r = 1: {v} vs S(u)/(4π) = {expect}"))?;
    }
    Ok(())
}

/// `Z(t) A(w) = f(ω, ω) 4π (r + (1−r)t)² / C` from the model at retro-reflection (H = ω, u = 1);
/// `∫ Z A / π (n·H) dω_H = 1` for p = 1 and = the mean of A over φ for p < 1.
fn schlick_ndf() -> R {
    for (r, p) in [(1e-3, 1.0), (0.1, 1.0), (1.0, 1.0), (0.05, 0.5), (0.3, 0.1)] {
        let b = build("schlick", &[("C", f(1.0)), ("r", f(r)), ("p", f(p))]);
        let e = integrate_hemisphere(DVec3::Z, 1, &Options::default(), |h, out| {
            let w = h.as_vec3();
            let g = r + (1.0 - r) * h.z;
            out[0] = b.eval_one(w, w, 550.0) as f64 * 4.0 * PI * g * g / PI * h.z;
        });
        // mean of A(cos φ) by the midpoint rule (smooth and periodic: spectrally accurate)
        let n = 20000;
        let mean_a = (0..n)
            .map(|i| {
                let w = (2.0 * PI * (i as f64 + 0.5) / n as f64).cos();
                (p / (p * p - p * p * w * w + w * w)).sqrt()
            })
            .sum::<f64>()
            / n as f64;
        close(&e, 0, mean_a, 1e-4, &format!("schlick NDF normalisation r = {r}, p = {p}"))?;
    }
    Ok(())
}

fn schlick_fresnel() -> R {
    for (c0, cos) in [(0.04, 1.0), (0.5, 1.0), (0.04, 0.0), (1.0, 0.3)] {
        let v = prism::brdf::schlick::fresnel_schlick(c0, cos);
        // F(1) = F0; F(0) = 1; and F ≡ 1 for F0 = 1
        let expect = if cos == 1.0 { c0 } else { 1.0 };
        ensure((v - expect).abs() < 1e-15, || format!("F({c0}, {cos}) = {v}"))?;
    }
    let one = build("schlick", &[("C", f(1.0)), ("r", f(0.05)), ("p", f(0.7))]);
    let zero = build("schlick", &[("C", f(0.0)), ("r", f(0.05)), ("p", f(0.7))]);
    for (wi, wo) in upper_pairs(1000, 16) {
        let u = wo.as_dvec3().dot((wi + wo).as_dvec3().normalize());
        let (a, z) = (one.eval_one(wi, wo, 500.0) as f64, zero.eval_one(wi, wo, 500.0) as f64);
        let expect = a * schlick_weight(u);
        ensure((z - expect).abs() <= 1e-5 * a + 1e-30, || format!("C = 0: {z} vs C=1 × (1−u)⁵ = {expect}"))?;
    }
    Ok(())
}

/// The paper's G lets the albedo exceed 1 at grazing for small r (why prism claims
/// conservation only for r ≥ 0.2): printed, and checked at two points.
fn schlick_grazing_excess() -> R {
    let mut lines = Vec::new();
    for r in [0.01, 0.1, 0.16, 0.17, 0.2] {
        let b = build("schlick", &[("C", f(1.0)), ("r", f(r)), ("p", f(1.0))]);
        let a: Vec<String> = [0.0, 60.0, 89.0, 89.9]
            .iter()
            .map(|&th| {
                let e = albedo_at(b.as_ref(), th, &[550.0]);
                format!("{th}°: {:.4} ± {:.0e}", e.value[0], e.error)
            })
            .collect();
        lines.push(format!("schlick C=1 p=1 r={r}: {}", a.join(", ")));
        let e = albedo_at(b.as_ref(), 89.0, &[550.0]);
        if r == 0.1 {
            ensure(e.value[0] > 1.2 && !b.claims_energy_conservation(), || format!("r = 0.1, 89°: {e:?}"))?;
        }
        if r == 0.2 {
            ensure(e.value[0] < 1.0 && b.claims_energy_conservation(), || format!("r = 0.2, 89°: {e:?}"))?;
        }
    }
    println!("{}", lines.join("\n"));
    Ok(())
}
