//! `phong-normalized`: Normalised Phong (`src/brdf/phong.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use crate::harness::*;

pub static ROW: Row = Row {
        id: "phong-normalized",
        families: crate::phong::FAMILIES,
        extremes: crate::phong::EXTREMES,
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_phong-normalized.json", rel_tol: 1e-5 },
        limits: &[(
            "specular albedo = k_s at normal incidence, → k_s cosθ_i for large α",
            phong_albedo,
        )],
};

model_tests!();

/// Normalised Phong with k_s = 1: albedo 1 at normal incidence for every α, and cosθ_i at 60°
/// once the lobe no longer reaches the horizon ((sin 60°)^α < 10⁻¹²).
fn phong_albedo() -> R {
    for alpha in [0.0, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
        let b = build("phong-normalized", &[("ks", f(1.0)), ("alpha", f(alpha)), ("albedo", f(0.0))]);
        close(
            &albedo_at(b.as_ref(), 0.0, &[550.0]),
            0,
            1.0,
            2e-5,
            &format!("phong-normalized α = {alpha}, 0°"),
        )?;
        if alpha >= 1e3 {
            close(
                &albedo_at(b.as_ref(), 60.0, &[550.0]),
                0,
                0.5,
                2e-5,
                &format!("phong-normalized α = {alpha}, 60°"),
            )?;
        }
    }
    Ok(())
}
