//! `hapke`: Hapke's IMSA (2002, smooth surface, shadow-hiding surge; `src/brdf/hapke.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.
//! The H-functions against the exact Chandrasekhar H and the half-space albedo 1 − γH(μ₀) are
//! checked in the model's own unit tests (they need the exact-H fixture).

use std::f64::consts::PI;

use crate::harness::*;

const H: &[&str] = &["hapke2002", "hapke1981"];

pub static ROW: Row = Row {
    id: "hapke",
    families: &[
        &[
            ("albedo", Draw::Spectrum(0.0, 1.0)),
            ("h_function", Draw::Choice(H)),
            ("b0", Draw::Uniform(0.0, 10.0)),
            ("h", Draw::LogUniform(1e-4, 10.0)),
            ("xi", Draw::Uniform(-0.99, 0.99)),
        ],
        &[
            ("albedo", Draw::Uniform(0.0, 1.0)),
            ("h_function", Draw::Choice(H)),
            ("b0", Draw::Uniform(0.0, 2.0)),
            ("h", Draw::LogUniform(1e-3, 1.0)),
            ("phase", Draw::Text("hg2")),
            ("b", Draw::Uniform(0.0, 0.99)),
            ("c", Draw::Uniform(-1.0, 1.0)),
        ],
    ],
    extremes: &[
        &[("albedo", Val::F(1.0)), ("b0", Val::F(10.0)), ("h", Val::F(1e-4)), ("xi", Val::F(0.99))],
        &[("albedo", Val::F(1.0)), ("h_function", Val::T("hapke1981")), ("xi", Val::F(-0.99))],
        &[("albedo", Val::F(0.0)), ("b0", Val::F(10.0)), ("h", Val::F(10.0))],
        &[("albedo", Val::F(1.0)), ("phase", Val::T("hg2")), ("b", Val::F(0.99)), ("c", Val::F(-1.0))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Never,
    recip_tol: 1e-5,
    terms_tol: 1e-5,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_hapke.json", rel_tol: 1e-5 },
    limits: &[
        ("w → 0, B₀ = 0, p ≡ 1: Lommel-Seeliger (multiple scattering is O(w²))", hapke_to_lommel_seeliger),
        ("the surge adds w p(0) B₀/(8π μ) at retro-reflection and B₀/2 of it at tan(g/2) = h", hapke_surge),
    ],
};

model_tests!();

fn hapke_to_lommel_seeliger() -> R {
    for w in [1e-2, 1e-3] {
        let hp = build("hapke", &[("albedo", f(w)), ("b0", f(0.0)), ("xi", f(0.0))]);
        let ls = build("lommel-seeliger", &[("albedo", f(w))]);
        for (wi, wo) in upper_pairs(500, 12) {
            let (a, b) = (hp.eval_one(wi, wo, 500.0) as f64, ls.eval_one(wi, wo, 500.0) as f64);
            // H(x) − 1 ≤ ~w x ln(1+1/x) + …: the excess over single scattering is below 2 w
            ensure(a >= b * (1.0 - 1e-6) && (a - b) <= 2.0 * w * b, || {
                format!("w = {w}: hapke {a} vs Lommel-Seeliger {b} at ({wi},{wo})")
            })?;
        }
    }
    Ok(())
}

fn hapke_surge() -> R {
    let (w, b0, h, xi) = (0.4, 0.8, 0.03, -0.4);
    let on = build("hapke", &[("albedo", f(w)), ("b0", f(b0)), ("h", f(h)), ("xi", f(xi))]);
    let off = build("hapke", &[("albedo", f(w)), ("b0", f(0.0)), ("h", f(h)), ("xi", f(xi))]);
    let p0 = (1.0 - xi * xi) / (1.0 + 2.0 * xi + xi * xi).powf(1.5);
    for th in [0.0, 30.0, 70.0] {
        let wi = dir(f64::to_radians(th).cos(), 1.0);
        let d = (on.eval_one(wi, wi, 550.0) - off.eval_one(wi, wi, 550.0)) as f64;
        let want = w * p0 * b0 / (8.0 * PI * wi.z as f64);
        ensure(rel(d, want) < 1e-5, || format!("retro surge at {th}°: {d} vs {want}"))?;
    }
    // at tan(g/2) = h, B = B₀/2: rotate ω_o by g about the vertical plane of ω_i
    let g = 2.0 * h.atan();
    let (t_i, t_o) = (40f64.to_radians(), 40f64.to_radians() + g);
    let (wi, wo) = (dir(t_i.cos(), 0.0), dir(t_o.cos(), 0.0));
    let cos_g = wi.dot(wo) as f64;
    let p = (1.0 - xi * xi) / (1.0 + 2.0 * xi * cos_g + xi * xi).powf(1.5);
    let d = (on.eval_one(wi, wo, 550.0) - off.eval_one(wi, wo, 550.0)) as f64;
    let want = w * p * (b0 / 2.0) / (4.0 * PI * (wi.z + wo.z) as f64);
    ensure(rel(d, want) < 2e-3, || format!("half-width surge: {d} vs {want}"))
}
