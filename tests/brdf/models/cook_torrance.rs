//! `cook-torrance`: Cook-Torrance 1982 and its Walter 2007 form (`src/brdf/cook_torrance.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use crate::harness::*;

pub static ROW: Row = Row {
        id: "cook-torrance",
        families: &[
            &[
                ("preset", Draw::Text("paper")),
                ("distribution", Draw::Choice(&["beckmann", "ggx"])),
                ("masking", Draw::Choice(&["v-cavity", "smith-separable", "smith-correlated"])),
                ("normalization", Draw::Choice(&["ct1982", "walter2007"])),
                ("alpha", Draw::LogUniform(1e-2, 1.0)),
                ("eta", Draw::Uniform(1.01, 3.0)),
                ("s", Draw::Uniform(0.0, 1.0)),
                ("d", Draw::Uniform(0.0, 1.0)),
                ("rd", Draw::Spectrum(0.0, 1.0)),
            ],
            &[
                ("preset", Draw::Text("mitsuba")),
                ("distribution", Draw::Choice(&["beckmann", "ggx"])),
                ("fresnel", Draw::Text("conductor")),
                ("metal", Draw::Metal(&["Cu", "Au", "Ag", "Al", "Ni", "Cr"])),
                ("alpha", Draw::LogUniform(1e-2, 1.0)),
            ],
            // conductor from n(λ), k(λ) spectra, the paper's normalisation too
            &[
                ("fresnel", Draw::Text("conductor")),
                ("distribution", Draw::Choice(&["beckmann", "ggx"])),
                ("normalization", Draw::Choice(&["ct1982", "walter2007"])),
                ("eta", Draw::Spectrum(0.01, 5.0)),
                ("k", Draw::Spectrum(0.0, 20.0)),
                ("alpha", Draw::LogUniform(1e-2, 1.0)),
            ],
            &[
                ("preset", Draw::Text("mitsuba")),
                ("distribution", Draw::Choice(&["beckmann", "ggx"])),
                ("fresnel", Draw::Text("schlick")),
                ("f0", Draw::Spectrum(0.0, 0.9999)),
                ("alpha", Draw::LogUniform(1e-2, 1.0)),
                ("s", Draw::Fixed(1.0)),
                ("d", Draw::Fixed(0.0)),
            ],
        ],
        extremes: &[
            &[
                ("distribution", Val::T("ggx")),
                ("alpha", Val::F(1e-4)),
                ("normalization", Val::T("walter2007")),
            ],
            // conductor extremes: n < 1 with k = 0 (total reflection below the critical angle),
            // a near-vacuum index, and k at the top of its range
            &[("fresnel", Val::T("conductor")), ("eta", Val::F(0.5)), ("k", Val::F(0.0))],
            &[("fresnel", Val::T("conductor")), ("eta", Val::F(1.0)), ("k", Val::F(1e-6))],
            &[("fresnel", Val::T("conductor")), ("eta", Val::F(0.01)), ("k", Val::F(1000.0))],
        ],
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        // GGX α = 1e-4 at θ_i = 89.9°: the lobe is a few f32 ulps wide out of the plane of
        // incidence, so the f32 evaluations are noisy at the 1e-1 level there (estimate 2e-3)
        albedo_accuracy: 1e-2,
        oracle: Oracle::TestFile("tests/brdf_oracles_microfacet.rs"),
        limits: &[("ct1982 = 4 × walter2007", ct_normalizations)],
};

model_tests!();

fn ct_normalizations() -> R {
    for d in ["beckmann", "ggx"] {
        let mk = |n: &str| {
            build(
                "cook-torrance",
                &[
                    ("distribution", t(d)),
                    ("masking", t("smith-separable")),
                    ("normalization", t(n)),
                    ("alpha", f(0.3)),
                    ("s", f(1.0)),
                    ("d", f(0.0)),
                ],
            )
        };
        let (a, b) = (mk("ct1982"), mk("walter2007"));
        for (wi, wo) in upper_pairs(1000, 14) {
            let (x, y) = (a.eval_one(wi, wo, 550.0) as f64, b.eval_one(wi, wo, 550.0) as f64);
            ensure(rel(x, 4.0 * y) < 1e-5 || (x < 1e-30 && y < 1e-30), || {
                format!("{d}: ct1982 {x} vs 4 × walter2007 {} at ({wi}, {wo})", 4.0 * y)
            })?;
        }
    }
    Ok(())
}
