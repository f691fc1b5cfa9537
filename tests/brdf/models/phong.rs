//! `phong`: The lecture's Phong (`src/brdf/phong.rs`); its parameter draws are shared by the Phong family.
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use glam::Vec3;

use crate::harness::*;

pub const FAMILIES: &[Family] = &[
    &[
        ("ks", Draw::Spectrum(0.0, 1.0)),
        ("alpha", Draw::LogUniform(0.1, 1e5)),
        ("albedo", Draw::Uniform(0.0, 1.0)),
    ],
    &[
        ("ks", Draw::Uniform(0.0, 0.5)),
        ("alpha", Draw::LogUniform(1.0, 1e6)),
        ("albedo", Draw::Spectrum(0.0, 0.5)),
    ],
    &[
        ("ks", Draw::LogUniform(1e-3, 1e3)),
        ("alpha", Draw::Uniform(0.0, 3.0)),
        ("kd", Draw::LogUniform(1e-3, 1e3)),
    ],
];
pub const EXTREMES: &[&[(&str, Val)]] = &[
    &[("ks", Val::F(1.0)), ("alpha", Val::F(1e6)), ("albedo", Val::F(0.0))],
    &[("ks", Val::F(1e3)), ("alpha", Val::F(0.0)), ("kd", Val::F(1e3))],
    &[("ks", Val::F(0.0)), ("alpha", Val::F(1e5)), ("albedo", Val::F(1.0))],
];

pub static ROW: Row = Row {
        id: "phong",
        families: FAMILIES,
        extremes: EXTREMES,
        reciprocal: Claim::Never,
        conserves: Claim::Never,
        recip_tol: 1e-5,
        terms_tol: 1e-6,
        albedo_slack: 0.0,
        albedo_accuracy: 1e-3,
        oracle: Oracle::Fixture { file: "oracle_phong.json", rel_tol: 1e-5 },
        limits: &[
            ("f (n·l) = k_s at the mirror direction for every α", phong_mirror),
            ("lecture = normalised × 2π/((α+2)(n·l))", phong_forms_agree),
        ],
};

model_tests!();

fn phong_mirror() -> R {
    mirror_is_ks("phong")
}

/// Lecture forms: f (n·l) = k_s at the mirror direction, whatever α.
pub fn mirror_is_ks(id: &str) -> R {
    for alpha in [0.0, 1.0, 32.0, 1e3, 1e5, 1e6] {
        let b = build(id, &[("ks", f(0.7)), ("alpha", f(alpha)), ("albedo", f(0.0))]);
        for th in [10.0f64, 60.0, 89.0, 89.9999] {
            let wi = dir(th.to_radians().cos(), 1.0);
            let v = b.eval_one(wi, Vec3::new(-wi.x, -wi.y, wi.z), 550.0) as f64 * wi.z as f64;
            ensure(rel(v, 0.7) < 2e-6, || format!("α = {alpha}, θ = {th}°: f (n·l) = {v}, not 0.7"))?;
        }
    }
    Ok(())
}

fn phong_forms_agree() -> R {
    for alpha in [0.5, 10.0, 1e4] {
        let set = [("ks", f(0.4)), ("alpha", f(alpha)), ("albedo", f(0.0))];
        let (lec, nor) = (build("phong", &set), build("phong-normalized", &set));
        for (wi, wo) in upper_pairs(2000, 11) {
            let (a, b) = (lec.eval_one(wi, wo, 500.0) as f64, nor.eval_one(wi, wo, 500.0) as f64);
            let expect = b * 2.0 * PI / ((alpha + 2.0) * wi.z as f64);
            ensure(rel(a, expect) < 1e-5 || (a < 1e-37 && expect < 1e-37), || {
                format!("α = {alpha}: lecture {a} vs normalised-derived {expect} at ({wi}, {wo})")
            })?;
        }
    }
    Ok(())
}
