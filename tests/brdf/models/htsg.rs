//! `htsg`: He, Torrance, Sillion & Greenberg 1991 (`src/brdf/htsg/`). Its property row, limits
//! and oracle hookup (the mpmath oracle is checked in `tests/brdf_htsg.rs`); `model_tests!()`
//! names the tests after the model.

use crate::harness::*;
use prism::brdf::ParamValue;
use prism::spectrum::metals::Library;

pub static ROW: Row = Row {
    id: "htsg",
    families: &[
        &[
            ("metal", Draw::Metal(&["Al", "Cu", "Au", "Ag", "Ni"])),
            ("sigma0_um", Draw::LogUniform(1e-3, 1.0)),
            ("tau_um", Draw::LogUniform(0.1, 20.0)),
            ("diffuse_albedo", Draw::Spectrum(0.0, 1.0)),
        ],
        // conductor from n(λ), k(λ) spectra
        &[
            ("eta", Draw::Spectrum(0.05, 5.0)),
            ("k", Draw::Spectrum(0.0, 20.0)),
            ("sigma0_um", Draw::LogUniform(1e-3, 2.0)),
            ("tau_um", Draw::LogUniform(0.05, 50.0)),
        ],
        &[
            ("fresnel", Draw::Text("dielectric")),
            ("eta", Draw::Uniform(1.01, 3.0)),
            ("sigma0_um", Draw::LogUniform(1e-3, 1.0)),
            ("tau_um", Draw::LogUniform(0.1, 20.0)),
            ("diffuse_albedo", Draw::Uniform(0.0, 1.0)),
        ],
    ],
    extremes: &[
        // smooth; very rough and steep (σ0/τ = 500, g ~ 4e4 at 300 nm); very long τ
        &[("fresnel", Val::T("dielectric")), ("sigma0_um", Val::F(0.0)), ("diffuse_albedo", Val::F(1.0))],
        &[("fresnel", Val::T("dielectric")), ("sigma0_um", Val::F(5.0)), ("tau_um", Val::F(0.01))],
        &[("fresnel", Val::T("dielectric")), ("sigma0_um", Val::F(1e-3)), ("tau_um", Val::F(100.0))],
        &[("eta", Val::F(0.01)), ("k", Val::F(1000.0)), ("sigma0_um", Val::F(0.5)), ("tau_um", Val::F(2.0))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Never,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::TestFile("tests/brdf_htsg.rs"),
    limits: &[
        ("σ0 → 0 leaves the mirror delta (ρ_s = F) and a/π only", smooth_limit),
        ("ρ_s + ∫ρ_dd cos dω = F(0°) at normal incidence for τ ≫ λ (total integrated scatter)", kirchhoff_total),
        ("scaling σ0, τ and λ together leaves f unchanged (constant η)", similarity),
        ("g ≫ 1: ρ_dd → Cook-Torrance walter2007, Beckmann α = 2σ0/τ, Smith separable", geometric_optics),
    ],
};

model_tests!();

fn metal_htsg(sigma0: f64, tau: f64, albedo: f64) -> std::sync::Arc<dyn prism::brdf::Brdf> {
    let lib = Library::new();
    build(
        "htsg",
        &[
            ("metal", ParamValue::Metal(lib.metal("Al").unwrap())),
            ("sigma0_um", f(sigma0)),
            ("tau_um", f(tau)),
            ("diffuse_albedo", f(albedo)),
        ],
    )
}

fn smooth_limit() -> R {
    let b = metal_htsg(1e-7, 3.0, 0.3);
    let lib = Library::new();
    let al = lib.metal("Al").unwrap();
    for (wi, wo) in upper_pairs(500, 31) {
        for l in [380.0f32, 550.0, 800.0] {
            let v = b.eval_one(wi, wo, l) as f64;
            let want = 0.3 / std::f64::consts::PI;
            ensure(rel(v, want) < 1e-6, || format!("f = {v} at ({wi}, {wo}, {l} nm), want a/π = {want}"))?;
            let c = wi.z as f64;
            let rs = b.specular_delta().unwrap().eval(c, l as f64);
            let fr = prism::brdf::conductor::conductor_f64(c, al.n.eval(l as f64), al.k.eval(l as f64));
            ensure(rel(rs, fr) < 1e-9, || format!("ρ_s = {rs}, F = {fr} at cosθ = {c}"))?;
        }
    }
    Ok(())
}

/// At normal incidence with τ ≫ λ and small slopes the lobe is narrow: in q = ω_o,xy,
/// ∫ρ_dd cosθ_o dω = ∫ρ_dd d²q = 2π∫ρ_dd q dq, and the Kirchhoff normalisation of Eq. 78 gives
/// F(1 − e^{−g}), so with ρ_s = F e^{−g} the total is F.
fn kirchhoff_total() -> R {
    for (sigma0, l) in [(0.05, 500.0), (0.03, 700.0), (0.1, 450.0)] {
        let b = metal_htsg(sigma0, 20.0, 0.0);
        let wi = glam::Vec3::Z;
        let (n, qmax) = (20000, 0.25f64);
        let h = qmax / n as f64;
        let mut s = 0.0;
        for i in 0..=n {
            let q = i as f64 * h;
            let wo = glam::DVec3::new(q, 0.0, (1.0 - q * q).sqrt()).as_vec3();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            s += w * b.eval_one(wi, wo, l as f32) as f64 * q;
        }
        let dd = 2.0 * std::f64::consts::PI * s * h;
        let rs = b.specular_delta().unwrap().eval(1.0, l);
        let lib = Library::new();
        let al = lib.metal("Al").unwrap();
        let fr = prism::brdf::conductor::conductor_f64(1.0, al.n.eval(l), al.k.eval(l));
        ensure(rel(dd + rs, fr) < 2e-3, || format!("σ0 {sigma0}, {l} nm: ρ_s {rs} + ∫ρ_dd {dd} vs F {fr}"))?;
        ensure(dd > 0.1 * fr, || format!("σ0 {sigma0}: the lobe carries only {dd}"))?;
    }
    Ok(())
}

fn similarity() -> R {
    let mk = |s: f64| {
        build(
            "htsg",
            &[("fresnel", t("dielectric")), ("eta", f(1.6)), ("sigma0_um", f(0.12 * s)), ("tau_um", f(1.7 * s))],
        )
    };
    let (a, b) = (mk(1.0), mk(1.5));
    for (wi, wo) in upper_pairs(500, 32) {
        let (x, y) = (a.eval_one(wi, wo, 420.0) as f64, b.eval_one(wi, wo, 630.0) as f64);
        ensure(rel(x, y) < 1e-5 || (x < 1e-30 && y < 1e-30), || format!("{x} vs {y} at ({wi}, {wo})"))?;
    }
    Ok(())
}

/// For g ≫ 1 the series tends to e^{−a/g}/g, D to Beckmann's distribution with m = 2σ/τ, and
/// ρ_dd to `F S D_Beckmann/(4 cosθ_i cosθ_r)`; away from grazing σ = σ0, and S is Smith's
/// Beckmann shadowing times (1 − erfc(c)/2) ≈ 1.
fn geometric_optics() -> R {
    let lib = Library::new();
    let cu = || ParamValue::Metal(lib.metal("Cu").unwrap());
    let h = build("htsg", &[("metal", cu()), ("sigma0_um", f(1.0)), ("tau_um", f(10.0))]);
    let ct = build(
        "cook-torrance",
        &[
            ("fresnel", t("conductor")),
            ("metal", cu()),
            ("normalization", t("walter2007")),
            ("masking", t("smith-separable")),
            ("g1", t("exact")),
            ("alpha", f(0.2)),
        ],
    );
    let mut rng = Rng::new(33);
    let mut n = 0;
    for _ in 0..400 {
        let wi = dir(rng.range(0.5, 1.0), rng.range(0.0, 6.3));
        // near the mirror direction, where the lobe has its weight (g ≈ 250–2500 at 400 nm;
        // toward grazing g falls and the O(1/g) terms of the limit reach 1 %)
        let m = glam::Vec3::new(-wi.x, -wi.y, wi.z);
        let wo = perturb(m, rng.range(0.0, 0.35), &mut rng);
        if wo.z < 0.5 {
            continue;
        }
        let (a, b) = (h.eval_one(wi, wo, 400.0) as f64, ct.eval_one(wi, wo, 400.0) as f64);
        let peak = ct.eval_one(wi, m, 400.0) as f64;
        if b < 1e-3 * peak {
            continue;
        }
        n += 1;
        ensure(rel(a, b) < 0.01, || format!("htsg {a} vs cook-torrance {b} at ({wi}, {wo})"))?;
    }
    ensure(n > 100, || format!("only {n} pairs compared"))
}
