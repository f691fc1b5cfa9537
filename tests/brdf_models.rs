//! The per-model BRDF tests: one unit per registered model in `tests/brdf/models/<model>.rs`
//! (its property row, limits and oracle hookup) over the shared harness `tests/brdf/harness.rs`;
//! `tests/brdf/README.md` explains how to add one. Each unit's tests are named after it
//! (`blinn_phong::reciprocity`), so `cargo test --release --test brdf_models blinn` runs Blinn's
//! and Blinn-Phong's checks, and one failing model does not hide another.
//!
//! This file holds the checks over the whole registry and the proof of the albedo integrator the
//! units' `albedo` tests rely on.

mod common;
#[macro_use]
#[path = "brdf/harness.rs"]
mod harness;

include!(concat!(env!("OUT_DIR"), "/brdf_model_units.rs"));

use std::f64::consts::PI;

use glam::Vec3;
use std::sync::Arc;

use harness::*;
use prism::brdf::albedo::{Options, directional_albedo};
use prism::brdf::{Brdf, lookup, models};

#[test]
fn every_registered_model_has_a_unit() {
    let missing: Vec<&str> =
        models().iter().map(|m| m.id).filter(|id| !UNITS.iter().any(|(_, r)| r.id == *id)).collect();
    assert!(missing.is_empty(), "registered models without a unit in tests/brdf/models/: {missing:?}");
    for (i, (module, r)) in UNITS.iter().enumerate() {
        assert!(lookup(r.id).is_ok(), "tests/brdf/models/{module}.rs names no registered model `{}`", r.id);
        assert_eq!(*module, r.id.replace('-', "_"), "the unit of `{}` must be named after it", r.id);
        assert!(UNITS[i + 1..].iter().all(|(_, s)| s.id != r.id), "two units for `{}`", r.id);
        assert!(!r.limits.is_empty(), "`{}` has no limit", r.id);
        assert!(!r.families.is_empty(), "`{}` draws nothing", r.id);
    }
}

#[test]
fn albedo_integrator_on_known_lobes() {
    integrator_known_lobes().unwrap();
}

/// The albedo integrator on lobes with known albedo, printed as a table; a uniform 64 × 128
/// midpoint grid over (θ_o, φ_o) is shown beside it to make the point of the lobe-centred
/// parametrisation (it misses the α = 10⁴ lobe at 60°).
fn integrator_known_lobes() -> R {
    let mut lines = vec![format!(
        "{:<32} {:>6} {:>14} {:>10} {:>10} {:>8}",
        "lobe", "θ_i", "albedo", "|Δ|", "estimate", "evals"
    )];
    let mut cases: Vec<(String, Arc<dyn Brdf>, f64, f64)> = Vec::new();
    for alpha in [1.0, 100.0, 1e4, 1e5] {
        let set = [("ks", f(1.0)), ("alpha", f(alpha)), ("albedo", f(0.0))];
        cases.push((format!("phong-normalized α={alpha}"), build("phong-normalized", &set), 0.0, 1.0));
        cases.push((
            format!("blinn-phong-normalized α={alpha}"),
            build("blinn-phong-normalized", &set),
            0.0,
            1.0,
        ));
        if alpha >= 100.0 {
            cases.push((format!("phong-normalized α={alpha}"), build("phong-normalized", &set), 60.0, 0.5));
            cases.push((
                format!("phong-normalized α={alpha}"),
                build("phong-normalized", &set),
                30.0,
                30f32.to_radians().cos() as f64,
            ));
        }
    }
    cases.push(("lambert ρ=1".into(), build("lambert", &[("albedo", f(1.0))]), 75.0, 1.0));
    for (name, b, th, exact) in &cases {
        let wi = dir(th.to_radians().cos(), 0.3);
        // the exact value refers to the f32 direction actually used
        let exact = if *th == 0.0 || name.starts_with("lambert") { *exact } else { wi.z as f64 };
        let e = directional_albedo(b.as_ref(), wi, &[550.0], &Options::default());
        let d = (e.value[0] - exact).abs();
        lines.push(format!(
            "{name:<32} {th:>6} {:>14.9} {d:>10.2e} {:>10.2e} {:>8}",
            e.value[0], e.error, e.evals
        ));
        close(&e, 0, exact, 2e-5, name)?;
    }
    // the naive grid on the α = 10⁴ lobe at 60°
    let b = build("phong-normalized", &[("ks", f(1.0)), ("alpha", f(1e4)), ("albedo", f(0.0))]);
    let wi = dir(0.5, 0.3);
    let (nt, np) = (64, 128);
    let mut naive = 0.0;
    for i in 0..nt {
        let th = (i as f64 + 0.5) * PI / 2.0 / nt as f64;
        for j in 0..np {
            let ph = (j as f64 + 0.5) * 2.0 * PI / np as f64;
            let wo = dir(th.cos(), ph);
            naive += b.eval_one(wi, wo, 550.0) as f64
                * th.cos()
                * th.sin()
                * (PI / 2.0 / nt as f64)
                * (2.0 * PI / np as f64);
        }
    }
    lines.push(format!("uniform 64×128 grid, phong-normalized α=1e4 at 60°: {naive:.6} (exact 0.5)"));
    println!("{}", lines.join("\n"));
    ensure((naive - 0.5).abs() > 0.01, || "the naive grid unexpectedly resolved the lobe".into())
}

/// The lane form of the microfacet lobe (`brdf::lobe_lanes`) against the scalar lobe, bit for
/// bit, over every variant it distinguishes: D (Beckmann, GGX; isotropic and anisotropic; the
/// mixture, which goes pair by pair), G (V-cavity, Smith separable and correlated, both G1
/// forms), both normalisations, roughness down to the clamp and up to 10, every Fresnel; and
/// the rough plastic coating built on it. Random, grazing and mirror pairs and directions that
/// are not unit, finite or above the horizon, in packets of every length, through both copies
/// of the lane kernels, which must take the guards the scalar lobe takes.
#[test]
fn microfacet_lobe_lanes_have_the_scalar_bits() {
    let mut sets: Vec<(&str, Vec<(&str, prism::brdf::ParamValue)>)> = Vec::new();
    for d in ["beckmann", "ggx"] {
        for m in ["v-cavity", "smith-separable", "smith-correlated"] {
            for g1 in ["exact", "mitsuba-rational"] {
                for n in ["ct1982", "walter2007"] {
                    for (au, av) in [(1e-4, 1e-4), (0.05, 0.05), (0.3, 0.02), (1.0, 1.0), (10.0, 0.5)] {
                        let set = vec![
                            ("distribution", t(d)),
                            ("masking", t(m)),
                            ("g1", t(g1)),
                            ("normalization", t(n)),
                            ("alpha_u", f(au)),
                            ("alpha_v", f(av)),
                            ("d", f(0.3)),
                        ];
                        sets.push(("cook-torrance", set));
                    }
                }
            }
        }
        sets.push(("cook-torrance", vec![("distribution", t(d)), ("fresnel", t("schlick"))]));
        sets.push((
            "cook-torrance",
            vec![("distribution", t(d)), ("fresnel", t("conductor")), ("eta", f(0.27)), ("k", f(3.4))],
        ));
        for alpha in [1e-4, 0.1, 0.7] {
            sets.push(("roughplastic", vec![("distribution", t(d)), ("alpha", f(alpha))]));
        }
    }
    sets.push(("cook-torrance", vec![("distribution", t("mixture"))]));
    let mut rng = Rng::new(11);
    let mut all = pairs(&mut rng, 1600);
    // and every pair of directions that are not unit, finite or above the horizon
    let (inf, nan, tiny) = (f32::INFINITY, f32::NAN, f32::from_bits(1));
    let odd = [
        Vec3::Z,
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(1.0, 0.0, 1e-38),
        Vec3::new(0.0, 1.0, tiny),
        Vec3::new(inf, 0.0, 1.0),
        Vec3::new(inf, inf, inf),
        Vec3::new(nan, 0.0, 1.0),
        Vec3::splat(f32::MAX),
        Vec3::splat(tiny),
        Vec3::new(0.3, 0.4, -0.5),
        Vec3::ZERO,
        Vec3::new(-0.6, 1e-6, 0.8),
    ];
    all.extend(odd.iter().flat_map(|&a| odd.iter().map(move |&b| (a, b))));
    let bits = |w: &prism::brdf::TermWeight| (w.geometric.to_bits(), w.x.to_bits());
    let mut guards = 0;
    // both copies of the lane kernels (AVX2 where the CPU has it, and the SSE2 baseline)
    for baseline in [false, true] {
        prism::simd::set_baseline_only(baseline);
        for (id, set) in &sets {
            let desc = format!("{id} {set:?}, {}", prism::simd::level().name());
            let b = build(id, set);
            let n = b.terms().len();
            let (mut at, mut len) = (0, 0);
            while at < all.len() {
                // packets of every length, so that each kind of pair meets every lane
                len = len % prism::brdf::LANES + 1;
                let chunk = &all[at..(at + len).min(all.len())];
                at += chunk.len();
                let (wi, wo): (Vec<Vec3>, Vec<Vec3>) = chunk.iter().copied().unzip();
                let mut out =
                    [[prism::brdf::TermWeight::default(); prism::brdf::LANES]; prism::brdf::MAX_TERMS];
                let g0 = prism::brdf::guard::count();
                b.term_weights_lanes(&wi, &wo, &mut out[..n]);
                let (g1, lanes_guards) = (prism::brdf::guard::count(), prism::brdf::guard::count() - g0);
                for (i, &(a, c)) in chunk.iter().enumerate() {
                    let mut one = [prism::brdf::TermWeight::default(); prism::brdf::MAX_TERMS];
                    b.term_weights(a, c, &mut one[..n]);
                    for k in 0..n {
                        let (x, y) = (out[k][i], one[k]);
                        assert_eq!(
                            bits(&x),
                            bits(&y),
                            "{desc}: term {k} at ({a}, {c}): lanes {x:?}, scalar {y:?}"
                        );
                    }
                }
                let scalar_guards = prism::brdf::guard::count() - g1;
                assert_eq!(lanes_guards, scalar_guards, "{desc}: guards taken at {chunk:?}");
                guards += scalar_guards;
            }
        }
    }
    prism::simd::set_baseline_only(false);
    assert!(guards > 0, "the pairs must reach the lobe's guards");
}
