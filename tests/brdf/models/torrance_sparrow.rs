//! `torrance-sparrow`: Torrance-Sparrow 1967 (`src/brdf/torrance_sparrow.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use crate::harness::*;

pub static ROW: Row = Row {
        id: "torrance-sparrow",
        families: &[&[
            ("c", Draw::LogUniform(1e-3, 10.0)),
            ("eta", Draw::Spectrum(1.01, 3.0)),
            ("ks", Draw::Uniform(0.0, 1.0)),
            ("rd", Draw::Spectrum(0.0, 1.0)),
        ]],
        extremes: &[&[("c", Val::F(10.0)), ("ks", Val::F(1.0)), ("rd", Val::F(0.0))], &[("c", Val::F(1e-3))]],
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-2,
        oracle: Oracle::TestFile("tests/brdf_oracles_microfacet.rs"),
        limits: &[("η = 1: no Fresnel reflection, f = rd/π", ts_index_matched)],
};

model_tests!();

fn ts_index_matched() -> R {
    let b = build("torrance-sparrow", &[("c", f(0.05)), ("eta", f(1.0)), ("ks", f(1.0)), ("rd", f(0.3))]);
    for (wi, wo) in upper_pairs(1000, 17) {
        let v = b.eval_one(wi, wo, 550.0) as f64;
        ensure(rel(v, 0.3 / PI) < 1e-6, || format!("η = 1: {v} vs rd/π at ({wi}, {wo})"))?;
    }
    Ok(())
}
