//! `lambert`: Lambert's diffuse reflector (`src/brdf/lambert.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use prism::brdf::ParamValue;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

use crate::harness::*;

pub static ROW: Row = Row {
        id: "lambert",
        families: &[&[("albedo", Draw::Spectrum(0.0, 1.0))], &[("kd", Draw::LogUniform(1e-3, 1e3))]],
        extremes: &[&[("albedo", Val::F(1.0))], &[("albedo", Val::F(0.0))], &[("kd", Val::F(1e3))]],
        reciprocal: Claim::Always,
        conserves: Claim::Depends,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_lambert.json", rel_tol: 1e-6 },
        limits: &[("albedo equals ρ at every incidence; raw kd gives π kd", lambert_albedo)],
};

model_tests!();

fn lambert_albedo() -> R {
    let s =
        Spectrum::tabulated(Tabulated::new(vec![400.0, 700.0], vec![0.2, 0.9], OutOfRange::Clamp).unwrap());
    let b = build("lambert", &[("albedo", ParamValue::Spectrum(s.clone()))]);
    let raw = build("lambert", &[("kd", f(0.2))]);
    let l = [400.0f32, 550.0, 700.0];
    for th in [0.0, 45.0, 85.0] {
        let e = albedo_at(b.as_ref(), th, &l);
        for j in 0..3 {
            close(&e, j, s.eval(l[j] as f64), 1e-5, &format!("lambert albedo at {th}°"))?;
        }
        close(&albedo_at(raw.as_ref(), th, &l), 0, 0.2 * PI, 1e-5, "lambert kd = 0.2")?;
    }
    Ok(())
}
