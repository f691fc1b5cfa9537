//! `lafortune`: Lafortune 1997 generalised cosine lobes (`src/brdf/lafortune.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use prism::brdf::ParamValue;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

use crate::harness::*;

pub static ROW: Row = Row {
    id: "lafortune",
    families: &[
        // three arbitrary lobes, scalar exponents (separable)
        &[
            ("rho_d", Draw::Spectrum(0.0, 1.0)),
            ("lobe1_cx", Draw::Uniform(-1.0, 1.0)),
            ("lobe1_cy", Draw::Uniform(-1.0, 1.0)),
            ("lobe1_cz", Draw::Uniform(-1.0, 1.0)),
            ("lobe1_n", Draw::LogUniform(0.1, 1e6)),
            ("lobe1_rho", Draw::LogUniform(1e-3, 1e4)),
            ("lobe2_cx", Draw::Uniform(-1.0, 1.0)),
            ("lobe2_cy", Draw::Uniform(-1.0, 1.0)),
            ("lobe2_cz", Draw::Uniform(-1.0, 1.0)),
            ("lobe2_n", Draw::LogUniform(0.1, 1e4)),
            ("lobe2_rho", Draw::Spectrum(0.0, 10.0)),
            ("lobe3_cx", Draw::Uniform(-1.0, 1.0)),
            ("lobe3_cy", Draw::Uniform(-1.0, 1.0)),
            ("lobe3_cz", Draw::Uniform(-1.0, 1.0)),
            ("lobe3_n", Draw::Uniform(0.0, 5.0)),
            ("lobe3_rho", Draw::Uniform(0.0, 1.0)),
        ],
        // spectral exponents: λ inside the lobe
        &[
            ("rho_d", Draw::Uniform(0.0, 1.0)),
            ("lobe1_n", Draw::Spectrum(0.0, 1e4)),
            ("lobe1_rho", Draw::Spectrum(0.0, 100.0)),
            ("lobe2_cx", Draw::Uniform(0.0, 1.0)),
            ("lobe2_cy", Draw::Uniform(0.0, 1.0)),
            ("lobe2_cz", Draw::Uniform(0.0, 1.0)),
            ("lobe2_n", Draw::Spectrum(0.0, 50.0)),
            ("lobe2_rho", Draw::Uniform(0.0, 2.0)),
        ],
        // Phong-like and retro lobes with albedos that the bound may accept
        &[
            ("rho_d", Draw::Uniform(0.0, 0.5)),
            ("lobe1_n", Draw::LogUniform(1.0, 1e5)),
            ("lobe1_rho", Draw::Uniform(0.0, 1.0)),
            ("lobe2_cx", Draw::Uniform(0.5, 1.0)),
            ("lobe2_cy", Draw::Uniform(0.5, 1.0)),
            ("lobe2_cz", Draw::Uniform(0.5, 1.0)),
            ("lobe2_n", Draw::Spectrum(10.0, 1e3)),
            ("lobe2_rho", Draw::Uniform(0.0, 1.0)),
        ],
    ],
    extremes: &[
        &[("rho_d", Val::F(0.0)), ("lobe1_n", Val::F(1e7)), ("lobe1_rho", Val::F(1e7))],
        &[("rho_d", Val::F(1.0)), ("lobe1_n", Val::F(0.0)), ("lobe1_rho", Val::F(1e7))],
        &[
            ("lobe1_cx", Val::F(1.0)),
            ("lobe1_cy", Val::F(1.0)),
            ("lobe1_cz", Val::F(1.0)),
            ("lobe1_n", Val::F(1e7)),
            ("lobe1_rho", Val::F(1e7)),
        ],
        &[("lobe1_cx", Val::F(0.0)), ("lobe1_cy", Val::F(0.0)), ("lobe1_cz", Val::F(0.0)), ("lobe1_n", Val::F(0.0))],
        &[("rho_d", Val::F(0.0)), ("lobe1_rho", Val::F(0.0))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Depends,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_lafortune.json", rel_tol: 1e-6 },
    limits: &[
        ("one lobe C = (−1, −1, 1), ρ = k_s (n+2)/(2π) equals phong-normalized", equals_normalized_phong),
        ("C = (−1, −1, 1), ρ = 1: albedo 2π/(n+2) at normal incidence (n = 10: 0.5236)", phong_lobe_albedo),
        ("albedo ≤ ρ 2π/(n+2) for any |C_i| ≤ 1 (the bound behind the energy claim)", rearrangement_bound),
        ("a spectral exponent constant in λ (λ inside) equals the scalar exponent (separable)", lambda_inside_path),
    ],
};

model_tests!();

fn equals_normalized_phong() -> R {
    for (n, ks, rho_d) in [(0.0, 0.3, 0.5), (1.0, 1.0, 0.0), (20.0, 0.5, 0.25), (1e3, 0.9, 0.1), (1e5, 0.2, 0.0)] {
        let laf = build(
            "lafortune",
            &[("rho_d", f(rho_d)), ("lobe1_n", f(n)), ("lobe1_rho", f(ks * (n + 2.0) / (2.0 * PI)))],
        );
        let phong = build("phong-normalized", &[("ks", f(ks)), ("alpha", f(n)), ("albedo", f(rho_d))]);
        let mut rng = Rng::new(41);
        for k in 0..2000 {
            let wi = rng.hemisphere();
            let wo = if k % 2 == 0 {
                rng.hemisphere()
            } else {
                perturb(glam::Vec3::new(-wi.x, -wi.y, wi.z), rng.log_range(1e-5, 0.1), &mut rng)
            };
            let (a, b) = (laf.eval_one(wi, wo, 550.0) as f64, phong.eval_one(wi, wo, 550.0) as f64);
            ensure(rel(a, b) < 2e-5 || a.max(b) < 1e-30, || format!("n = {n}: lafortune {a} vs phong {b} at ({wi}, {wo})"))?;
        }
    }
    Ok(())
}

fn phong_lobe_albedo() -> R {
    for n in [0.0, 1.0, 10.0, 100.0, 1e4] {
        let b = build("lafortune", &[("rho_d", f(0.0)), ("lobe1_n", f(n)), ("lobe1_rho", f(1.0))]);
        close(&albedo_at(b.as_ref(), 0.0, &[550.0]), 0, 2.0 * PI / (n + 2.0), 2e-5, &format!("n = {n}"))?;
    }
    Ok(())
}

fn rearrangement_bound() -> R {
    let mut rng = Rng::new(43);
    for _ in 0..12 {
        let c: Vec<f64> = (0..3).map(|_| rng.range(-1.0, 1.0)).collect();
        let n = rng.log_range(0.5, 300.0);
        let b = build(
            "lafortune",
            &[
                ("rho_d", f(0.0)),
                ("lobe1_cx", f(c[0])),
                ("lobe1_cy", f(c[1])),
                ("lobe1_cz", f(c[2])),
                ("lobe1_n", f(n)),
                ("lobe1_rho", f((n + 2.0) / (2.0 * PI))),
            ],
        );
        for th in [0.0, 40.0, 75.0, 89.0] {
            let e = albedo_at(b.as_ref(), th, &[550.0]);
            ensure(e.value[0] <= 1.0 + e.error, || format!("C = {c:?}, n = {n}, θ_i = {th}°: albedo {e:?} > 1"))?;
        }
    }
    Ok(())
}

fn lambda_inside_path() -> R {
    let flat = Spectrum::tabulated(Tabulated::new(vec![400.0, 700.0], vec![35.0, 35.0], OutOfRange::Clamp).unwrap());
    let spectral = build("lafortune", &[("lobe1_n", ParamValue::Spectrum(flat)), ("lobe1_rho", f(2.0))]);
    let scalar = build("lafortune", &[("lobe1_n", f(35.0)), ("lobe1_rho", f(2.0))]);
    ensure(!spectral.is_factorable() && scalar.is_factorable(), || "the spectral exponent must be λ inside".into())?;
    for (wi, wo) in upper_pairs(2000, 44) {
        for l in [380.0f32, 555.0, 812.0] {
            let mut t = [0.0f32];
            spectral.eval_from_terms(wi, wo, &[l], &mut t);
            let (a, b) = (spectral.eval_one(wi, wo, l) as f64, scalar.eval_one(wi, wo, l) as f64);
            ensure(a == b && rel(t[0] as f64, b) < 1e-6, || format!("λ inside {a} (terms {}) vs separable {b}", t[0]))?;
        }
    }
    Ok(())
}
