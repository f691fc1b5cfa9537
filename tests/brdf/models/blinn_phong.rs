//! `blinn-phong`: The lecture's Blinn-Phong (`src/brdf/blinn_phong.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use prism::brdf::blinn_phong::normalization;

use crate::harness::*;

pub static ROW: Row = Row {
        id: "blinn-phong",
        families: crate::phong::FAMILIES,
        extremes: crate::phong::EXTREMES,
        reciprocal: Claim::Never,
        conserves: Claim::Never,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_blinn-phong.json", rel_tol: 1e-5 },
        limits: &[
            ("f (n·l) = k_s at the mirror direction for every α", blinn_mirror),
            ("lecture = normalised × 1/(N_α (n·l))", blinn_forms_agree),
        ],
};

model_tests!();

fn blinn_mirror() -> R {
    crate::phong::mirror_is_ks("blinn-phong")
}

fn blinn_forms_agree() -> R {
    for alpha in [0.5, 10.0, 1e4] {
        let set = [("ks", f(0.4)), ("alpha", f(alpha)), ("albedo", f(0.0))];
        let (lec, nor) = (build("blinn-phong", &set), build("blinn-phong-normalized", &set));
        for (wi, wo) in upper_pairs(2000, 12) {
            let (a, b) = (lec.eval_one(wi, wo, 500.0) as f64, nor.eval_one(wi, wo, 500.0) as f64);
            let expect = b / (normalization(alpha) * wi.z as f64);
            ensure(rel(a, expect) < 1e-5 || (a < 1e-37 && expect < 1e-37), || {
                format!("α = {alpha}: lecture {a} vs normalised-derived {expect} at ({wi}, {wo})")
            })?;
        }
    }
    Ok(())
}
