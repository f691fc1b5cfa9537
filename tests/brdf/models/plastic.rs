//! `plastic`: Mitsuba's smooth plastic (`src/brdf/plastic.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use crate::harness::*;

pub static ROW: Row = Row {
        id: "plastic",
        families: &[&[
            ("int_ior", Draw::Uniform(1.05, 2.5)),
            ("diffuse_reflectance", Draw::Spectrum(0.0, 1.0)),
            ("specular_reflectance", Draw::Uniform(0.0, 1.0)),
            ("nonlinear", Draw::Bool),
            ("internal_reflectance", Draw::Choice(&["mitsuba-fit", "exact"])),
        ]],
        extremes: &[&[("int_ior", Val::F(100.0)), ("diffuse_reflectance", Val::F(1.0))]],
        reciprocal: Claim::Always,
        conserves: Claim::Always,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::TestFile("tests/brdf_oracles_microfacet.rs"),
        limits: &[(
            "zero diffuse = the smooth coating alone (a δ eval never sees): f ≡ 0",
            plastic_no_diffuse,
        )],
};

model_tests!();

fn plastic_no_diffuse() -> R {
    let b = build("plastic", &[("diffuse_reflectance", f(0.0))]);
    for (wi, wo) in upper_pairs(1000, 19) {
        let v = b.eval_one(wi, wo, 550.0);
        ensure(v == 0.0, || format!("f = {v} at ({wi}, {wo})"))?;
    }
    Ok(())
}
