//! `minnaert`: normalised Minnaert 1941 (`src/brdf/minnaert.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use prism::brdf::ParamValue;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

use crate::harness::*;

pub static ROW: Row = Row {
    id: "minnaert",
    families: &[
        &[("albedo", Draw::Spectrum(0.0, 1.0)), ("k", Draw::Uniform(0.0, 3.0))],
        &[("albedo", Draw::Uniform(0.0, 1.0)), ("k", Draw::LogUniform(1e-3, 100.0))],
    ],
    extremes: &[
        &[("albedo", Val::F(1.0)), ("k", Val::F(0.0))],
        &[("albedo", Val::F(1.0)), ("k", Val::F(100.0))],
        &[("albedo", Val::F(1.0)), ("k", Val::F(1.0))],
        &[("albedo", Val::F(0.0)), ("k", Val::F(0.5))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Depends,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_minnaert.json", rel_tol: 2e-6 },
    limits: &[
        ("k = 1 equals Lambert ρ/π", minnaert_lambert),
        ("albedo = ρ cos^(k−1)θ_i (1.4142ρ at 60° for k = 0.5, 0.7071ρ for k = 1.5)", minnaert_albedo),
        ("claims energy conservation exactly for k ≥ 1", minnaert_claim),
    ],
};

model_tests!();

fn spectrum() -> Spectrum {
    Spectrum::tabulated(Tabulated::new(vec![400.0, 700.0], vec![0.9, 0.15], OutOfRange::Clamp).unwrap())
}

fn minnaert_lambert() -> R {
    let s = spectrum();
    let b = build("minnaert", &[("albedo", ParamValue::Spectrum(s.clone())), ("k", f(1.0))]);
    for (wi, wo) in upper_pairs(2000, 51) {
        for l in [420.0f32, 550.0, 690.0] {
            let (got, want) = (b.eval_one(wi, wo, l) as f64, s.eval(l as f64) / PI);
            ensure(rel(got, want) < 1e-6, || format!("k = 1 at ({wi}, {wo}): {got} vs ρ/π {want}"))?;
        }
    }
    Ok(())
}

fn minnaert_albedo() -> R {
    let s = spectrum();
    let lambda = [420.0f32, 690.0];
    for k in [0.5, 1.0, 1.5, 3.0, 20.0] {
        let b = build("minnaert", &[("albedo", ParamValue::Spectrum(s.clone())), ("k", f(k))]);
        for th in [0.0f64, 30.0, 60.0, 80.0] {
            let e = albedo_at(b.as_ref(), th, &lambda);
            for (j, &l) in lambda.iter().enumerate() {
                let want = s.eval(l as f64) * th.to_radians().cos().powf(k - 1.0);
                close(&e, j, want, 1e-4, &format!("minnaert k = {k} at {th}°, {l} nm"))?;
            }
        }
    }
    // the note's values, ρ = 1: 1.4142 = √2 (k = 0.5) and 0.7071 = 1/√2 (k = 1.5)
    for (k, want) in [(0.5, std::f64::consts::SQRT_2), (1.5, std::f64::consts::FRAC_1_SQRT_2)] {
        let b = build("minnaert", &[("albedo", f(1.0)), ("k", f(k))]);
        let e = albedo_at(b.as_ref(), 60.0, &[550.0]);
        ensure((e.value[0] - want).abs() < 1e-4, || format!("k = {k} at 60°: {}", e.value[0]))?;
    }
    Ok(())
}

fn minnaert_claim() -> R {
    for (k, claim) in [(0.0, false), (0.999, false), (1.0, true), (1.001, true), (100.0, true)] {
        let b = build("minnaert", &[("albedo", f(1.0)), ("k", f(k))]);
        ensure(b.claims_energy_conservation() == claim, || format!("k = {k}: claim {}", !claim))?;
    }
    // and k < 1 does exceed the albedo at oblique incidence
    let b = build("minnaert", &[("albedo", f(1.0)), ("k", f(0.9))]);
    let e = albedo_at(b.as_ref(), 80.0, &[550.0]);
    ensure(e.value[0] > 1.0 + e.error, || format!("k = 0.9 at 80°: {e:?}"))
}
