//! `blinn-phong-normalized`: Normalised Blinn-Phong (`src/brdf/blinn_phong.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use crate::harness::*;

pub static ROW: Row = Row {
        id: "blinn-phong-normalized",
        families: crate::phong::FAMILIES,
        extremes: crate::phong::EXTREMES,
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_blinn-phong-normalized.json", rel_tol: 1e-5 },
        limits: &[
            ("albedo → 1 at normal incidence with k_s = 1 as α grows (α = 0 … 10⁵)", blinn_albedo),
            ("α = 0 is Lambert k_s/π", blinn_alpha_zero),
        ],
};

model_tests!();

/// Normalised Blinn-Phong with k_s = 1 at normal incidence: exactly 1 for every α (the factor
/// is exact), so in particular → 1 as α grows.
fn blinn_albedo() -> R {
    for alpha in [0.0, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
        let b = build("blinn-phong-normalized", &[("ks", f(1.0)), ("alpha", f(alpha)), ("albedo", f(0.0))]);
        close(
            &albedo_at(b.as_ref(), 0.0, &[550.0]),
            0,
            1.0,
            2e-5,
            &format!("blinn-phong-normalized α = {alpha}"),
        )?;
    }
    Ok(())
}

fn blinn_alpha_zero() -> R {
    let b = build("blinn-phong-normalized", &[("ks", f(0.8)), ("alpha", f(0.0)), ("albedo", f(0.0))]);
    for (wi, wo) in upper_pairs(1000, 13) {
        let v = b.eval_one(wi, wo, 450.0) as f64;
        ensure(rel(v, 0.8 / PI) < 1e-6, || format!("α = 0: {v} at ({wi}, {wo}), not 0.8/π"))?;
    }
    Ok(())
}
