//! `roughplastic`: Mitsuba's rough plastic (`src/brdf/roughplastic.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use crate::harness::*;

pub static ROW: Row = Row {
        id: "roughplastic",
        families: &[&[
            ("distribution", Draw::Choice(&["beckmann", "ggx"])),
            ("alpha", Draw::LogUniform(1e-2, 1.0)),
            ("int_ior", Draw::Uniform(1.05, 2.5)),
            ("diffuse_reflectance", Draw::Spectrum(0.0, 1.0)),
            ("specular_reflectance", Draw::Uniform(0.0, 1.0)),
            ("nonlinear", Draw::Bool),
        ]],
        extremes: &[&[
            ("distribution", Val::T("ggx")),
            ("alpha", Val::F(1e-3)),
            ("diffuse_reflectance", Val::F(1.0)),
        ]],
        reciprocal: Claim::Always,
        conserves: Claim::Always,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-2,
        oracle: Oracle::TestFile("tests/brdf_oracles_microfacet.rs"),
        limits: &[(
            "zero diffuse = the rough dielectric coating alone (cook-torrance preset=mitsuba)",
            roughplastic_no_diffuse,
        )],
};

model_tests!();

fn roughplastic_no_diffuse() -> R {
    for (dist, alpha) in [("beckmann", 0.05), ("ggx", 0.5)] {
        let rp = build(
            "roughplastic",
            &[
                ("distribution", t(dist)),
                ("alpha", f(alpha)),
                ("diffuse_reflectance", f(0.0)),
                ("int_ior", f(1.7)),
            ],
        );
        let ct = build(
            "cook-torrance",
            &[
                ("preset", t("mitsuba")),
                ("distribution", t(dist)),
                ("alpha", f(alpha)),
                ("eta", f(1.7 / 1.000277)),
            ],
        );
        for (wi, wo) in upper_pairs(1000, 20) {
            let (x, y) = (rp.eval_one(wi, wo, 550.0) as f64, ct.eval_one(wi, wo, 550.0) as f64);
            ensure(rel(x, y) < 1e-5 || (x < 1e-30 && y < 1e-30), || {
                format!("{dist}: roughplastic {x} vs coating {y}")
            })?;
        }
    }
    Ok(())
}
