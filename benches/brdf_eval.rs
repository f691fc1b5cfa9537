//! `cargo bench --bench brdf_eval`: evaluations per second of every registered BRDF model (with
//! its default parameters; `cook-torrance` also as a conductor (Cu), in Mitsuba's preset, with
//! Walter's GGX and with the paper's slope mixture + Schlick; `hapke` with the 1981 H-function and the
//! two-term phase function; `poulin-fournier` with α = 10⁴ and with a floor between the cylinders) for N = 4, 8 and 16 wavelengths per
//! call, and the construction time of `roughplastic` (its coating tables). One "evaluation" is one `eval_lanes` call (one direction pair, N
//! wavelengths); the λ-rate is N times it. Median of 7 timed passes over 4096 random direction
//! pairs in the upper hemisphere after a warm-up pass, one thread. New models appear here
//! automatically.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use prism::brdf::{Brdf, ParamValue, lookup, metal_params, models};
use prism::spectrum::metals::Library;

fn pairs(n: usize) -> Vec<(Vec3, Vec3)> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut d = || {
        let ct = u().max(1e-4);
        let st = (1.0 - ct * ct).sqrt();
        let p = 2.0 * std::f64::consts::PI * u();
        Vec3::new((st * p.cos()) as f32, (st * p.sin()) as f32, ct as f32)
    };
    (0..n).map(|_| (d(), d())).collect()
}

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
    // non-default variants of the planetary and cylinder models (floats and names)
    let mixed = |kv: &[(&str, &str)]| -> Vec<(String, ParamValue)> {
        kv.iter()
            .map(|(k, v)| {
                let val = v
                    .parse::<f64>()
                    .map(ParamValue::Float)
                    .unwrap_or_else(|_| ParamValue::Text(v.to_string()));
                (k.to_string(), val)
            })
            .collect()
    };
    for (id, name, kv) in [
        ("hapke", "hapke h_function=hapke1981", &[("h_function", "hapke1981")][..]),
        ("hapke", "hapke phase=hg2", &[("phase", "hg2"), ("b", "0.3"), ("c", "0.5")][..]),
        ("poulin-fournier", "poulin-fournier alpha=1e4", &[("alpha", "1e4")][..]),
        ("poulin-fournier", "poulin-fournier h=0.5 d=3 (floor)", &[("height", "0.5"), ("spacing", "3")][..]),
    ] {
        list.push((name.into(), lookup(id).unwrap().instantiate(mixed(kv)).expect("variant builds")));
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
