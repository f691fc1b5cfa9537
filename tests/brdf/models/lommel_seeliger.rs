//! `lommel-seeliger`: single isotropic scattering, f = w/(4π(μ₀+μ)) (`src/brdf/lommel_seeliger.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use prism::brdf::ParamValue;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

use crate::harness::*;

pub static ROW: Row = Row {
    id: "lommel-seeliger",
    families: &[&[("albedo", Draw::Spectrum(0.0, 1.0))], &[("albedo", Draw::Uniform(0.0, 1.0))]],
    extremes: &[&[("albedo", Val::F(1.0))], &[("albedo", Val::F(0.0))]],
    reciprocal: Claim::Always,
    conserves: Claim::Always,
    recip_tol: 1e-6,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_lommel-seeliger.json", rel_tol: 1e-6 },
    limits: &[
        ("albedo is the closed form (w/2)[1 − μ₀ ln(1 + 1/μ₀)] at every incidence", ls_closed_form_albedo),
        ("f (μ₀ + μ) = w/(4π) for every pair", ls_product),
    ],
};

model_tests!();

/// `(1/2)[1 − μ₀ ln(1 + 1/μ₀)]`, written here from the closed form (not the crate's helper).
fn a_per_w(mu0: f64) -> f64 {
    0.5 * (1.0 - mu0 * (1.0 + 1.0 / mu0).ln())
}

fn ls_closed_form_albedo() -> R {
    let s = Spectrum::tabulated(Tabulated::new(vec![400.0, 700.0], vec![0.2, 1.0], OutOfRange::Clamp).unwrap());
    let b = build("lommel-seeliger", &[("albedo", ParamValue::Spectrum(s.clone()))]);
    let l = [400.0f32, 550.0, 700.0];
    for th in [0.0, 30.0, 60.0, 80.0, 89.0] {
        let e = albedo_at(b.as_ref(), th, &l);
        // albedo_at puts ω_i at the f32 direction of cos θ: use that cosine
        let mu0 = f64::to_radians(th).cos() as f32 as f64;
        for j in 0..3 {
            let exact = s.eval(l[j] as f64) * a_per_w(mu0);
            close(&e, j, exact, 1e-4 * exact, &format!("Lommel-Seeliger albedo at {th}°"))?;
        }
    }
    // sanity values of the closed form: 0.1534 w at 0°, 0.2253 w at 60°, → w/2 at grazing
    ensure((a_per_w(1.0) - 0.1534).abs() < 1e-4 && (a_per_w(0.5) - 0.2253).abs() < 1e-4, || {
        "closed form".into()
    })?;
    ensure((a_per_w(1e-6) - 0.5).abs() < 1e-4, || "grazing limit".into())
}

fn ls_product() -> R {
    let b = build("lommel-seeliger", &[("albedo", f(0.7))]);
    for (wi, wo) in upper_pairs(2000, 11) {
        let v = b.eval_one(wi, wo, 550.0) as f64 * (wi.z as f64 + wo.z as f64);
        let want = 0.7 / (4.0 * std::f64::consts::PI);
        ensure(rel(v, want) < 1e-6, || format!("f(μ₀+μ) = {v} at ({wi},{wo}), want {want}"))?;
    }
    Ok(())
}
