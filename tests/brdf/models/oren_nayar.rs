//! `oren-nayar`: Oren–Nayar 1994, qualitative and full (`src/brdf/oren_nayar.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use std::f64::consts::PI;

use prism::brdf::{ParamValue, direction_deg};
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

use crate::harness::*;

const VARIANTS: &[&str] = &["qualitative", "full"];

pub static ROW: Row = Row {
    id: "oren-nayar",
    families: &[
        &[
            ("albedo", Draw::Spectrum(0.0, 1.0)),
            ("sigma_deg", Draw::Uniform(0.0, 90.0)),
            ("variant", Draw::Choice(VARIANTS)),
        ],
        &[
            ("albedo", Draw::Uniform(0.0, 1.0)),
            ("sigma_deg", Draw::LogUniform(1e-3, 90.0)),
            ("variant", Draw::Text("qualitative")),
        ],
    ],
    extremes: &[
        &[("albedo", Val::F(1.0)), ("sigma_deg", Val::F(90.0)), ("variant", Val::T("full"))],
        &[("albedo", Val::F(1.0)), ("sigma_deg", Val::F(90.0)), ("variant", Val::T("qualitative"))],
        &[("albedo", Val::F(1.0)), ("sigma_deg", Val::F(0.0)), ("variant", Val::T("full"))],
        &[("albedo", Val::F(0.0)), ("sigma_deg", Val::F(45.0)), ("variant", Val::T("full"))],
        // just over / under the qualitative claim bound A + B/2 = 1 (σ = 0.3261 rad)
        &[("albedo", Val::F(1.0)), ("sigma_deg", Val::F(18.0)), ("variant", Val::T("qualitative"))],
        &[("albedo", Val::F(1.0)), ("sigma_deg", Val::F(19.0)), ("variant", Val::T("qualitative"))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Depends,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    // brdf::albedo under-estimates its error on this integrand near grazing (a steep ramp in the
    // band θ_i < θ_o < 90°, which its lobe-centred breakpoints do not see): qualitative, ρ = 1,
    // θ_i = 89.9°: σ = 0.1 rad gives 1.007949 ± 7e-6 (split Gauss–Legendre: 1.007769),
    // σ = 1 rad 0.831905 ± 7e-5 (bound A + B/2 = 0.830520)
    albedo_slack: 2e-3,
    albedo_accuracy: 1e-3,
    oracle: Oracle::Fixture { file: "oracle_oren-nayar.json", rel_tol: 2e-6 },
    limits: &[
        ("σ = 0 equals Lambert ρ/π (both variants)", on_sigma_zero),
        ("albedo at θ_i = 0: ρA (qualitative), ρC₁ + 0.17ρ² s/(s+0.13) per λ (full)", on_normal_albedo),
        ("full model at θ_i = θ_o = 60°, Δφ = 0, σ = 0.5 rad, ρ = 1: π f = 1.34294", on_full_60),
        ("qualitative albedo rises to ρ(A + B/2) at grazing: the claim bound is tight", on_grazing_bound),
        ("full model: albedo above 1 near grazing for small σ (no claim)", on_full_excess),
    ],
};

model_tests!();

fn spectrum() -> Spectrum {
    Spectrum::tabulated(Tabulated::new(vec![400.0, 550.0, 700.0], vec![0.2, 0.95, 0.5], OutOfRange::Clamp).unwrap())
}

fn on(variant: &str, sigma_deg: f64, albedo: ParamValue) -> std::sync::Arc<dyn prism::brdf::Brdf> {
    build("oren-nayar", &[("albedo", albedo), ("sigma_deg", f(sigma_deg)), ("variant", t(variant))])
}

fn on_sigma_zero() -> R {
    let s = spectrum();
    for v in VARIANTS {
        let b = on(v, 0.0, ParamValue::Spectrum(s.clone()));
        for (wi, wo) in upper_pairs(2000, 41) {
            for l in [420.0f32, 550.0, 690.0] {
                let (got, want) = (b.eval_one(wi, wo, l) as f64, s.eval(l as f64) / PI);
                ensure(rel(got, want) < 1e-6, || format!("{v} σ = 0 at ({wi}, {wo}): {got} vs ρ/π {want}"))?;
            }
        }
    }
    Ok(())
}

fn on_normal_albedo() -> R {
    let sig = 0.5f64;
    let s2 = sig * sig;
    let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    close(&albedo_at(on("qualitative", sig.to_degrees(), f(1.0)).as_ref(), 0.0, &[550.0]), 0, a, 1e-5, "ρA")?;
    ensure((a - 0.7845).abs() < 5e-5, || format!("A = {a}"))?;
    let full_white = a + 0.17 * s2 / (s2 + 0.13);
    ensure((full_white - 0.8963).abs() < 5e-5, || format!("ρC₁ + … = {full_white}"))?;
    let spec = spectrum();
    let lambda = [420.0f32, 550.0, 690.0];
    let e = albedo_at(on("full", sig.to_degrees(), ParamValue::Spectrum(spec.clone())).as_ref(), 0.0, &lambda);
    for (j, &l) in lambda.iter().enumerate() {
        let r = spec.eval(l as f64);
        let want = r * a + 0.17 * r * r * s2 / (s2 + 0.13);
        close(&e, j, want, 1e-5, &format!("full albedo at 0°, {l} nm"))?;
    }
    Ok(())
}

fn on_full_60() -> R {
    let b = on("full", 0.5f64.to_degrees(), f(1.0));
    let w = direction_deg(60.0, 25.0);
    let v = PI * b.eval_one(w, w, 550.0) as f64;
    // 1.342940790956431 from tools/oracles/ward_oren_minnaert_oracle.py (note: 1.34294)
    ensure(rel(v, 1.342940790956431) < 1e-6, || format!("π f = {v}"))
}

/// Directional albedo by a product Gauss–Legendre rule split where the integrand has kinks
/// (θ_o = θ_i and Δφ = ±90°), so each panel is smooth: accurate to ~1e-9 here, unlike the
/// lobe-centred `brdf::albedo` (see ROW).
fn albedo_split(b: &dyn prism::brdf::Brdf, theta_i: f64) -> f64 {
    let (x, w) = prism::brdf::microfacet::gauss_legendre(48);
    let wi = glam::Vec3::new(theta_i.sin() as f32, 0.0, theta_i.cos() as f32);
    let ti = (wi.x as f64).atan2(wi.z as f64);
    let mut sum = 0.0;
    for (t0, t1) in [(0.0, ti), (ti, PI / 2.0)] {
        for (p0, p1) in [(-PI / 2.0, PI / 2.0), (PI / 2.0, 1.5 * PI)] {
            for (xt, wt) in x.iter().zip(&w) {
                let th = t0 + (t1 - t0) * (xt + 1.0) / 2.0;
                for (xp, wp) in x.iter().zip(&w) {
                    let ph = p0 + (p1 - p0) * (xp + 1.0) / 2.0;
                    let wo = glam::Vec3::new((th.sin() * ph.cos()) as f32, (th.sin() * ph.sin()) as f32, th.cos() as f32);
                    let jac = (t1 - t0) * (p1 - p0) / 4.0 * wt * wp;
                    sum += b.eval_one(wi, wo, 550.0) as f64 * th.cos() * th.sin() * jac;
                }
            }
        }
    }
    sum
}

fn on_grazing_bound() -> R {
    for sig in [0.1f64, 0.2, 0.3261, 0.5, 1.0] {
        let s2 = sig * sig;
        let bound = 1.0 - 0.5 * s2 / (s2 + 0.33) + 0.5 * 0.45 * s2 / (s2 + 0.09);
        let b = on("qualitative", sig.to_degrees(), f(1.0));
        let mut prev = 0.0;
        for th in [0.0f64, 30.0, 60.0, 80.0, 89.0, 89.9, 89.99] {
            let a = albedo_split(b.as_ref(), th.to_radians());
            ensure(a <= bound + 1e-6 && a >= prev - 1e-6, || {
                format!("σ = {sig}: albedo {a} at {th}° (previous {prev}, bound {bound})")
            })?;
            prev = a;
        }
        ensure(bound - prev < 1e-4, || format!("σ = {sig}: albedo {prev} at 89.99° far below {bound}"))?;
        ensure(b.claims_energy_conservation() == (bound <= 1.0), || format!("σ = {sig}: claim vs bound {bound}"))?;
    }
    Ok(())
}

fn on_full_excess() -> R {
    let mut lines = Vec::new();
    for sig in [0.1f64, 0.2, 0.5, 0.7, 1.0] {
        let b = on("full", sig.to_degrees(), f(1.0));
        let e = albedo_at(b.as_ref(), 89.9, &[550.0]);
        lines.push(format!("oren-nayar full ρ = 1 σ = {sig} rad: albedo at 89.9° {:.4} ± {:.0e}", e.value[0], e.error));
        ensure(!b.claims_energy_conservation(), || "full claims conservation".into())?;
        if sig <= 0.2 {
            ensure(e.value[0] > 1.0 + e.error, || format!("σ = {sig}: {e:?}"))?;
        }
    }
    println!("{}", lines.join("\n"));
    Ok(())
}
