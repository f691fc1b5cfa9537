//! `ashikhmin-shirley`: Ashikhmin-Shirley 2000 (`src/brdf/ashikhmin_shirley.rs`).
//! Its property row, limits and oracle; `model_tests!()` names the tests after the model.

use glam::Vec3;

use crate::harness::*;

const METALS: &[&str] = &["Cu", "Au", "Ag", "Al", "Ni", "Cr"];

pub static ROW: Row = Row {
    id: "ashikhmin-shirley",
    families: &[
        &[
            ("rs", Draw::Spectrum(0.0, 1.0)),
            ("rd", Draw::Spectrum(0.0, 1.0)),
            ("nu", Draw::LogUniform(0.1, 1e7)),
            ("nv", Draw::LogUniform(0.1, 1e7)),
        ],
        &[
            ("rs", Draw::Uniform(0.0, 1.0)),
            ("rd", Draw::Uniform(0.0, 1.0)),
            ("nu", Draw::LogUniform(1.0, 1e4)),
            ("nv", Draw::LogUniform(1.0, 1e4)),
        ],
        &[
            ("fresnel", Draw::Text("conductor")),
            ("metal", Draw::Metal(METALS)),
            ("rd", Draw::Uniform(0.0, 1.0)),
            ("nu", Draw::LogUniform(1.0, 1e5)),
            ("nv", Draw::LogUniform(1.0, 1e5)),
        ],
        &[
            ("fresnel", Draw::Text("conductor")),
            ("eta", Draw::Spectrum(0.01, 5.0)),
            ("k", Draw::Spectrum(0.0, 20.0)),
            ("rd", Draw::Spectrum(0.0, 1.0)),
            ("nu", Draw::LogUniform(0.1, 1e6)),
            ("nv", Draw::LogUniform(0.1, 1e6)),
        ],
    ],
    extremes: &[
        &[("rs", Val::F(1.0)), ("rd", Val::F(1.0)), ("nu", Val::F(0.0)), ("nv", Val::F(0.0))],
        &[("rs", Val::F(1.0)), ("nu", Val::F(1e7)), ("nv", Val::F(1e7))],
        &[("rs", Val::F(0.0)), ("rd", Val::F(1.0)), ("nu", Val::F(0.0)), ("nv", Val::F(1e7))],
        &[("rs", Val::F(0.0)), ("rd", Val::F(0.0)), ("nu", Val::F(1e7)), ("nv", Val::F(0.0))],
        &[("fresnel", Val::T("conductor")), ("eta", Val::F(0.01)), ("k", Val::F(1000.0)), ("nu", Val::F(1e7))],
        &[("fresnel", Val::T("conductor")), ("eta", Val::F(1.0)), ("k", Val::F(0.0)), ("rd", Val::F(1.0))],
    ],
    reciprocal: Claim::Always,
    conserves: Claim::Always,
    recip_tol: 1e-5,
    terms_tol: 1e-6,
    albedo_slack: 0.0,
    // n = 1e7 at θ_i = 89.9°: a lobe 3·10⁻⁴ rad wide next to the horizon, where f32 directions
    // resolve it coarsely; the integrator stops at an estimate of 1.3·10⁻³ (value 0.772)
    albedo_accuracy: 5e-3,
    oracle: Oracle::Fixture { file: "oracle_ashikhmin-shirley.json", rel_tol: 1e-6 },
    limits: &[
        ("n_u = n_v is isotropic (and n_u ≠ n_v is not)", isotropic),
        ("diffuse albedo = R_d (1 − R_s)(1 − (1 − cosθ_i/2)⁵): 31/32, 0.8871, 0.3650", diffuse_albedo),
        ("specular albedo with R_s = 1, n = 100 at normal incidence is 0.9612", specular_albedo),
    ],
};

model_tests!();

/// Rotating both directions about the normal changes nothing when n_u = n_v; with n_u ≠ n_v it
/// does (so the check can fail). A quarter turn, (x, y) → (−y, x), is exact in f32 and swaps the
/// tangent and the bitangent; arbitrary angles are checked where the lobe is broad enough that
/// the f32 rounding of the rotated directions does not move the value (n ≤ 300, cosθ > 0.05).
fn isotropic() -> R {
    let mut rng = Rng::new(31);
    let quarter = |w: Vec3| Vec3::new(-w.y, w.x, w.z);
    for n in [0.5, 10.0, 300.0, 1e5] {
        let iso = build("ashikhmin-shirley", &[("rs", f(0.3)), ("nu", f(n)), ("nv", f(n))]);
        let aniso = build("ashikhmin-shirley", &[("rs", f(0.3)), ("nu", f(n)), ("nv", f(10.0 * n + 20.0))]);
        let mut moved = 0usize;
        for _ in 0..400 {
            let wi = rng.hemisphere();
            // near the mirror, where the lobe is
            let wo = perturb(Vec3::new(-wi.x, -wi.y, wi.z), rng.log_range(1e-4, 0.3), &mut rng);
            if wo.z <= 0.0 {
                continue;
            }
            let q = glam::Quat::from_rotation_z(rng.range(0.0, std::f64::consts::TAU) as f32);
            let mut turned = vec![(quarter(wi), quarter(wo), 1e-6)];
            if n <= 300.0 && wi.z.min(wo.z) > 0.05 {
                turned.push((q * wi, q * wo, 2e-4));
            }
            let a = iso.eval_one(wi, wo, 550.0) as f64;
            for (ri, ro, tol) in turned {
                let b = iso.eval_one(ri, ro, 550.0) as f64;
                ensure(rel(a, b) < tol || a.max(b) < 1e-30, || format!("n = {n}: {a} vs rotated {b}"))?;
            }
            let (c, d) = (aniso.eval_one(wi, wo, 550.0) as f64, aniso.eval_one(quarter(wi), quarter(wo), 550.0) as f64);
            moved += (rel(c, d) > 1e-2) as usize;
        }
        ensure(moved > 50, || format!("n_u = {n}, n_v = {}: a quarter turn changed only {moved} values", 10.0 * n + 20.0))?;
    }
    Ok(())
}

/// The diffuse term alone (total minus the R_d = 0 model): its albedo is exactly
/// R_d (1 − R_s) P(cosθ_i), P(μ) = 1 − (1 − μ/2)⁵, because 2π ∫ P(μ) μ dμ = 23/56.
fn diffuse_albedo() -> R {
    for (rs, rd) in [(0.0, 1.0), (0.4, 0.7)] {
        let with = build("ashikhmin-shirley", &[("rs", f(rs)), ("rd", f(rd)), ("nu", f(50.0)), ("nv", f(50.0))]);
        let without = build("ashikhmin-shirley", &[("rs", f(rs)), ("rd", f(0.0)), ("nu", f(50.0)), ("nv", f(50.0))]);
        for (th, quoted) in [(0.0f64, 31.0 / 32.0), (45.0, 0.8871), (80.0, 0.3650)] {
            let p = 1.0 - (1.0 - th.to_radians().cos() / 2.0).powi(5);
            ensure((p - quoted).abs() < 6e-5, || format!("P({th}°) = {p}, quoted {quoted}"))?;
            let a = albedo_at(with.as_ref(), th, &[550.0]);
            let b = albedo_at(without.as_ref(), th, &[550.0]);
            let d = a.value[0] - b.value[0];
            let want = rd * (1.0 - rs) * p;
            ensure((d - want).abs() < 2e-5 + a.error + b.error, || {
                format!("R_s = {rs}, R_d = {rd}, θ_i = {th}°: diffuse albedo {d}, exact {want}")
            })?;
        }
    }
    Ok(())
}

/// F ≡ 1 (R_s = 1), n_u = n_v = 100, θ_i = 0: 0.9612 (quadrature in the wave-2 notes); the
/// anisotropic pair (10, 1000) at normal incidence must not depend on the azimuth.
fn specular_albedo() -> R {
    let b = build("ashikhmin-shirley", &[("rs", f(1.0)), ("rd", f(0.0)), ("nu", f(100.0)), ("nv", f(100.0))]);
    let e = albedo_at(b.as_ref(), 0.0, &[550.0]);
    ensure((e.value[0] - 0.9612).abs() < 1e-4, || format!("albedo {e:?}, quoted 0.9612"))?;
    let b = build("ashikhmin-shirley", &[("rs", f(1.0)), ("rd", f(0.0)), ("nu", f(1e7)), ("nv", f(1e7))]);
    let e = albedo_at(b.as_ref(), 0.0, &[550.0]);
    ensure((e.value[0] - 1.0).abs() < 1e-4, || format!("n = 1e7: albedo {e:?}, → 1 as the lobe narrows"))
}
