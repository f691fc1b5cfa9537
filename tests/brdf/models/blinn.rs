//! `blinn`: Blinn 1977 (`src/brdf/blinn.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use crate::harness::*;

pub static ROW: Row = Row {
        id: "blinn",
        families: &[&[
            ("c3", Draw::LogUniform(1e-3, 1.0)),
            ("normalization", Draw::Choice(&["blinn1977", "normalized"])),
            ("eta", Draw::Spectrum(1.01, 3.0)),
            ("ks", Draw::Uniform(0.0, 1.0)),
            ("rd", Draw::Spectrum(0.0, 1.0)),
        ]],
        extremes: &[
            &[("c3", Val::F(1e-4)), ("normalization", Val::T("normalized")), ("rd", Val::F(0.0))],
            &[("c3", Val::F(1.0)), ("normalization", Val::T("blinn1977"))],
        ],
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-2,
        oracle: Oracle::TestFile("tests/brdf_oracles_microfacet.rs"),
        limits: &[("normalized = cook-torrance GGX α = c₃, walter2007, V-cavity", blinn_is_ggx)],
};

model_tests!();

fn blinn_is_ggx() -> R {
    for c3 in [0.05, 0.3, 1.0] {
        let b = build(
            "blinn",
            &[
                ("c3", f(c3)),
                ("normalization", t("normalized")),
                ("eta", f(1.5)),
                ("ks", f(0.7)),
                ("rd", f(0.2)),
            ],
        );
        let ct = build(
            "cook-torrance",
            &[
                ("distribution", t("ggx")),
                ("alpha", f(c3)),
                ("normalization", t("walter2007")),
                ("masking", t("v-cavity")),
                ("fresnel", t("dielectric")),
                ("eta", f(1.5)),
                ("s", f(0.7)),
                ("d", f(1.0)),
                ("rd", f(0.2)),
            ],
        );
        for (wi, wo) in upper_pairs(1000, 18) {
            let (x, y) = (b.eval_one(wi, wo, 550.0) as f64, ct.eval_one(wi, wo, 550.0) as f64);
            ensure(rel(x, y) < 1e-5, || {
                format!("c₃ = {c3}: blinn {x} vs cook-torrance {y} at ({wi}, {wo})")
            })?;
        }
    }
    Ok(())
}
