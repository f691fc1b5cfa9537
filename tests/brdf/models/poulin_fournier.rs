//! `poulin-fournier`: parallel cylinders of a normalised-Phong material
//! (`src/brdf/poulin_fournier.rs`). Its property row, limits and oracle; `model_tests!()` names
//! the tests after the model. The oracle is the separately written ray trace of the cylinder
//! field in `tests/poulin_fournier_mc.rs` (8 configurations, 10⁶ rays each, within 2 %).

use std::f64::consts::PI;

use crate::harness::*;

pub static ROW: Row = Row {
    id: "poulin-fournier",
    families: &[
        &[
            ("height", Draw::Uniform(0.01, 1.0)),
            ("spacing", Draw::Uniform(2.0, 8.0)),
            ("axis_deg", Draw::Uniform(-180.0, 180.0)),
            ("albedo", Draw::Spectrum(0.0, 1.0)),
            ("ks", Draw::Spectrum(0.0, 1.0)),
            ("alpha", Draw::LogUniform(0.1, 1e4)),
        ],
        &[
            ("height", Draw::Uniform(0.5, 1.0)),
            ("spacing", Draw::Uniform(2.0, 3.0)),
            ("axis_deg", Draw::Uniform(0.0, 90.0)),
            ("albedo", Draw::Uniform(0.0, 0.5)),
            ("ks", Draw::Uniform(0.0, 0.5)),
            ("alpha", Draw::LogUniform(1.0, 300.0)),
        ],
    ],
    extremes: &[
        &[("height", Val::F(1.0)), ("spacing", Val::F(2.0)), ("albedo", Val::F(0.0)), ("ks", Val::F(1.0)), ("alpha", Val::F(1e4))],
        &[("height", Val::F(1e-3)), ("spacing", Val::F(2.0)), ("albedo", Val::F(1.0)), ("ks", Val::F(0.0))],
        &[("height", Val::F(1.0)), ("spacing", Val::F(1000.0)), ("alpha", Val::F(0.0))],
        &[("height", Val::F(1.0)), ("spacing", Val::F(2.0)), ("albedo", Val::F(1.0)), ("ks", Val::F(0.0))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Depends,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    albedo_accuracy: 1e-3,
    oracle: Oracle::TestFile("tests/poulin_fournier_mc.rs"),
    limits: &[
        (
            "normal light and view: (ψ_m + sinψ_m cosψ_m + d − 2a)/(π d); light along the axes casts no shadow",
            pf_normal_closed_form,
        ),
        ("white Lambertian: albedo 1 when flat; touching half-cylinders at 0°: 2D view-factor integral (0.8020)", pf_albedo_below_base),
    ],
};

model_tests!();

fn pf_normal_closed_form() -> R {
    for (h, d) in [(1.0, 2.0), (0.5, 2.5), (0.2, 4.0), (1.0, 3.0)] {
        let b = build("poulin-fournier", &[("height", f(h)), ("spacing", f(d)), ("albedo", f(1.0)), ("ks", f(0.0))]);
        let psi_m = f64::acos(1.0 - h);
        let a = psi_m.sin();
        let want = (psi_m + psi_m.sin() * psi_m.cos() + d - 2.0 * a) / (PI * d);
        let n = dir(1.0, 0.0);
        let got = b.eval_one(n, n, 550.0) as f64;
        ensure(rel(got, want) < 1e-6, || format!("h={h} d={d}: {got} vs {want}"))?;
        // light along the axes (φ = 0): n·ω_i = cosθ_i cosψ, no shadow across: the same value
        for th in [30.0f64, 70.0, 85.0] {
            let wi = dir(th.to_radians().cos(), 0.0);
            let g = b.eval_one(wi, n, 550.0) as f64;
            ensure(rel(g, want) < 1e-5, || format!("h={h} d={d}, light along the axes at {th}°: {g} vs {want}"))?;
        }
    }
    Ok(())
}

fn pf_albedo_below_base() -> R {
    // white Lambertian touching half-cylinders (h = 1, d = 2) at normal incidence: every arc
    // point is lit with weight cosψ; a fraction (1 − sin γ₁)/2 of its Lambertian reflection
    // escapes, γ₁ the angle from its normal to the upper tangent toward the neighbour at (2, 0)
    // (2D view factor of an infinitely long geometry). Albedo = ∫₀^{π/2} cosψ (1 − sin γ₁)/2 dψ.
    let escape = |psi: f64| {
        let (py, pz) = (psi.sin(), psi.cos());
        let (dy, dz) = (2.0 - py, -pz);
        let tangent = dz.atan2(dy) + (1.0 / dy.hypot(dz)).asin();
        let g1 = (tangent - (PI / 2.0 - psi)).max(-PI / 2.0);
        0.5 * (1.0 - g1.sin())
    };
    let n = 100_000;
    let want: f64 = (0..n)
        .map(|k| {
            let psi = (k as f64 + 0.5) / n as f64 * PI / 2.0;
            psi.cos() * escape(psi)
        })
        .sum::<f64>()
        * PI
        / 2.0
        / n as f64;
    let b = build("poulin-fournier", &[("height", f(1.0)), ("spacing", f(2.0)), ("albedo", f(1.0)), ("ks", f(0.0))]);
    close(&albedo_at(b.as_ref(), 0.0, &[550.0]), 0, want, 2e-4, "touching half-cylinders at normal incidence")?;
    let flat = build("poulin-fournier", &[("height", f(1e-3)), ("spacing", f(100.0)), ("albedo", f(1.0)), ("ks", f(0.0))]);
    let e = albedo_at(flat.as_ref(), 30.0, &[550.0]);
    ensure((e.value[0] - 1.0).abs() < 1e-3, || format!("flat albedo {}", e.value[0]))
}
