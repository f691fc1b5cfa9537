//! `smooth-conductor`: a perfect mirror with the exact conductor Fresnel (`src/brdf/smooth_conductor.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use prism::brdf::ParamValue;
use prism::brdf::conductor::conductor_f64;
use prism::spectrum::metals::Library;

use crate::harness::*;

pub static ROW: Row = Row {
    id: "smooth-conductor",
    families: &[&[("metal", Draw::Metal(&["Cu", "Au", "Ag", "Al", "Ni", "Cr"]))]],
    extremes: &[],
    reciprocal: Claim::Always,
    conserves: Claim::Always,
    recip_tol: 0.0,
    terms_tol: 0.0,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-9,
    // the Mitsuba reader's `conductor` is this model, checked there against Mitsuba's semantics
    oracle: Oracle::TestFile("tests/mitsuba_bsdfs.rs"),
    limits: &[(
        "f_r is 0 for every pair; the delta lobe's reflectance is the exact conductor Fresnel",
        black_with_a_fresnel_delta,
    )],
};

model_tests!();

fn black_with_a_fresnel_delta() -> R {
    let lib = Library::new();
    for id in ["Cu", "Au", "Al"] {
        let ior = lib.metal(id).map_err(|e| e.to_string())?;
        let b = build("smooth-conductor", &[("metal", ParamValue::Metal(ior.clone()))]);
        for (wi, wo) in upper_pairs(500, 31) {
            let v = b.eval_one(wi, wo, 550.0);
            ensure(v == 0.0, || format!("{id}: f_r = {v} at ({wi}, {wo})"))?;
        }
        let d = b.specular_delta().ok_or_else(|| format!("{id}: no delta lobe declared"))?;
        for (c, l) in [(1.0, 400.0), (0.7, 550.0), (0.1, 650.0), (1e-3, 800.0)] {
            let (got, want) = (d.eval(c, l), conductor_f64(c, ior.n.eval(l), ior.k.eval(l)));
            ensure(got == want, || format!("{id}: ρ_s({c}, {l} nm) = {got}, Fresnel {want}"))?;
        }
    }
    Ok(())
}
