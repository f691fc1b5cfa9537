//! `cargo bench --bench brdf_eval`: evaluations per second of every registered BRDF model (with
//! its default parameters; `cook-torrance` also as a conductor (Cu), in Mitsuba's preset, with
//! Walter's GGX and with the paper's slope mixture + Schlick; Ashikhmin-Shirley, Lafortune,
//! Strauss, Hapke (1981 H-function, two-term phase function), Poulin-Fournier (α = 10⁴, a floor
//! between the cylinders), Ward (dur2006, gmd2010) and Oren-Nayar (full) in their non-default
//! variants) for N = 4, 8 and 16 wavelengths per
//! call, and the construction time of `roughplastic` (its coating tables). One "evaluation" is one `eval_lanes` call (one direction pair, N
//! wavelengths); the λ-rate is N times it. Median of 7 timed passes over 4096 random direction
//! pairs in the upper hemisphere after a warm-up pass, one thread. New models appear here
//! automatically.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

mod common;

use common::pairs;
use glam::Vec3;
use prism::brdf::{Brdf, ParamValue, lookup, metal_params, models};
use prism::spectrum::metals::Library;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

fn rate<const N: usize>(m: &dyn Brdf, pairs: &[(Vec3, Vec3)]) -> f64 {
    let lambda: [f32; N] = std::array::from_fn(|i| 400.0 + 300.0 * i as f32 / N as f32);
    let mut out = [0.0f32; N];
    let mut runs = Vec::new();
    for r in 0..8 {
        let t = Instant::now();
        for &(wi, wo) in pairs {
            m.eval_lanes(black_box(wi), black_box(wo), &lambda, &mut out);
            black_box(&out);
        }
        if r > 0 {
            runs.push(pairs.len() as f64 / t.elapsed().as_secs_f64());
        }
    }
    runs.sort_by(f64::total_cmp);
    runs[runs.len() / 2]
}

/// (row name, model id, parameters).
type Variant = (&'static str, &'static str, Vec<(&'static str, ParamValue)>);

fn main() {
    let lib = Library::new();
    let p = pairs(4096);
    let mut list: Vec<(String, Arc<dyn Brdf>)> = models()
        .iter()
        .map(|i| {
            (i.id.to_string(), metal_params::instantiate(i, Vec::new(), &lib, None).expect("defaults build"))
        })
        .collect();
    let text = |kv: &[(&str, &str)]| -> Vec<(String, ParamValue)> {
        kv.iter().map(|(k, v)| (k.to_string(), ParamValue::Text(v.to_string()))).collect()
    };
    let ct = lookup("cook-torrance").unwrap();
    for (name, kv) in [
        ("cook-torrance fresnel=conductor(Cu)", &[("fresnel", "conductor")][..]),
        ("cook-torrance preset=mitsuba", &[("preset", "mitsuba")][..]),
        (
            "cook-torrance walter2007 ggx correlated",
            &[("normalization", "walter2007"), ("distribution", "ggx"), ("masking", "smith-correlated")][..],
        ),
        ("cook-torrance mixture schlick", &[("distribution", "mixture"), ("fresnel", "schlick")][..]),
    ] {
        if let Ok(b) = metal_params::instantiate(ct, text(kv), &lib, None) {
            list.push((name.into(), b));
        }
    }
    // non-default variants of Ashikhmin-Shirley, Lafortune, Strauss, Hapke, Poulin-Fournier, Ward
    // and Oren-Nayar
    let num = ParamValue::Float;
    let ramp = |a: f64, b: f64| {
        ParamValue::Spectrum(Spectrum::tabulated(
            Tabulated::new(vec![400.0, 700.0], vec![a, b], OutOfRange::Clamp).expect("two knots"),
        ))
    };
    let retro =
        [("lobe2_cx", num(0.9)), ("lobe2_cy", num(0.9)), ("lobe2_cz", num(0.9)), ("lobe2_rho", num(0.5))];
    let variants: Vec<Variant> = vec![
        (
            "ashikhmin-shirley fresnel=conductor(Cu)",
            "ashikhmin-shirley",
            vec![("fresnel", ParamValue::Text("conductor".into()))],
        ),
        (
            "ashikhmin-shirley nu=10 nv=1000 rs(λ)",
            "ashikhmin-shirley",
            vec![("nu", num(10.0)), ("nv", num(1000.0)), ("rs", ramp(0.05, 0.4))],
        ),
        ("lafortune 2 lobes, scalar n", "lafortune", retro.to_vec()),
        (
            "lafortune 2 lobes, n(λ) (λ inside)",
            "lafortune",
            [retro.to_vec(), vec![("lobe1_n", ramp(10.0, 200.0))]].concat(),
        ),
        ("strauss metal m=1 s=0.8", "strauss", vec![("metalness", num(1.0)), ("smoothness", num(0.8))]),
        ("hapke h_function=hapke1981", "hapke", vec![("h_function", ParamValue::Text("hapke1981".into()))]),
        (
            "hapke phase=hg2",
            "hapke",
            vec![("phase", ParamValue::Text("hg2".into())), ("b", num(0.3)), ("c", num(0.5))],
        ),
        ("poulin-fournier alpha=1e4", "poulin-fournier", vec![("alpha", num(1e4))]),
        (
            "poulin-fournier h=0.5 d=3 (floor)",
            "poulin-fournier",
            vec![("height", num(0.5)), ("spacing", num(3.0))],
        ),
        ("ward variant=dur2006", "ward", vec![("variant", ParamValue::Text("dur2006".into()))]),
        ("ward variant=gmd2010", "ward", vec![("variant", ParamValue::Text("gmd2010".into()))]),
        ("oren-nayar variant=full", "oren-nayar", vec![("variant", ParamValue::Text("full".into()))]),
    ];
    for (name, id, kv) in variants {
        let given = kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        let b = metal_params::instantiate(lookup(id).unwrap(), given, &lib, None).expect("variant builds");
        list.push((name.into(), b));
    }
    println!(
        "evaluations per second (one direction pair, N wavelengths each), median of 7 passes over 4096 pairs"
    );
    println!(
        "{:<38} {:>12} {:>12} {:>12} {:>14}",
        "model (defaults)", "N=4", "N=8", "N=16", "λ-evals/s N=16"
    );
    for (name, b) in &list {
        let (r4, r8, r16) =
            (rate::<4>(b.as_ref(), &p), rate::<8>(b.as_ref(), &p), rate::<16>(b.as_ref(), &p));
        println!("{name:<38} {:>12.3e} {:>12.3e} {:>12.3e} {:>14.3e}", r4, r8, r16, 16.0 * r16);
    }
    let rp = lookup("roughplastic").unwrap();
    let mut t: Vec<f64> = (0..5)
        .map(|_| {
            let s = Instant::now();
            black_box(rp.instantiate(vec![("alpha".into(), ParamValue::Float(0.3))]).unwrap());
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    println!(
        "roughplastic construction (64-node T table + internal reflectance): {:.1} ms (median of 5)",
        t[2]
    );
}
