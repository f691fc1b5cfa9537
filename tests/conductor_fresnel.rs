//! Conductor Fresnel accuracy:
//! * f64: the complex-arithmetic form and the real a²+b² form agree to 1e-12·R + 1e-15, and
//!   normal incidence is ((n−1)² + k²)/((n+1)² + k²);
//! * f32 vs f64: |ΔR| ≤ 1e-5·R + 2e-7 over n ∈ [0.01, 100], k ∈ [0, 1000], cosθ from 0 to 1
//!   (f32-representable inputs, log-spaced dense grid). Inside the ill-conditioned band near total
//!   reflection (k < 1e-4·n, |cosθ − cosθ_c| < 1e-4) the error is printed, not bounded.
//!
//! Run with `--nocapture` to see the measured maxima.

use prism::brdf::conductor::{
    conductor_complex, conductor_f32, conductor_f64, conductor_polarized_complex, conductor_polarized_f32,
    conductor_polarized_f64, normal_incidence,
};

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| (a.ln() + (b.ln() - a.ln()) * i as f64 / (n - 1) as f64).exp()).collect()
}

/// f32-representable values, as f64.
fn f32s(v: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.into_iter().map(|x| x as f32 as f64).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn n_grid() -> Vec<f64> {
    let one_ulp = f32::EPSILON as f64;
    f32s(logspace(0.01, 100.0, 161).into_iter().chain([
        1.0 - one_ulp / 2.0,
        1.0,
        1.0 + one_ulp,
        0.999,
        1.001,
        0.5,
        0.9999,
    ]))
}

fn k_grid() -> Vec<f64> {
    f32s([0.0, 1e-12, 1e-9].into_iter().chain(logspace(1e-7, 1000.0, 141)))
}

/// The fixed cosines plus, for n < 1, points around the critical angle (inside and outside the
/// band |cosθ − cosθ_c| < 1e-4).
fn cos_grid(n: f64) -> Vec<f64> {
    let mut c = vec![0.0, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2, 0.03, 0.05];
    c.extend((1..20).map(|i| i as f64 * 0.05));
    c.extend([0.99, 0.999, 0.9999, 1.0 - 1e-6, 1.0 - 1e-7, 1.0]);
    if n < 1.0 {
        let cc = critical_cos(n);
        for d in [0.0, 1e-7, 1e-6, 1e-5, 5e-5, 9.9e-5, 1.01e-4, 1.5e-4, 3e-4, 1e-3, 1e-2] {
            c.push(cc + d);
            c.push(cc - d);
        }
    }
    f32s(c.into_iter().filter(|c| (0.0..=1.0).contains(c)))
}

fn critical_cos(n: f64) -> f64 {
    ((1.0 - n) * (1.0 + n)).sqrt()
}

fn in_band(n: f64, k: f64, c: f64) -> bool {
    n < 1.0 && k < 1e-4 * n && (c - critical_cos(n)).abs() < 1e-4
}

#[derive(Default, Debug)]
struct Worst {
    excess: f64,
    abs: f64,
    at: (f64, f64, f64, f64, f64),
    count: usize,
}

impl Worst {
    fn add(&mut self, n: f64, k: f64, c: f64, reference: f64, got: f64, rel: f64, abs: f64) {
        self.count += 1;
        let err = (got - reference).abs();
        let excess = err / (rel * reference + abs);
        if excess > self.excess {
            *self =
                Worst { excess, abs: self.abs.max(err), at: (n, k, c, reference, got), count: self.count };
        }
        self.abs = self.abs.max(err);
    }
}

#[test]
fn f64_complex_and_real_forms_agree() {
    let (mut out_band, mut band) = (Worst::default(), Worst::default());
    let (mut out_s, mut out_p) = (Worst::default(), Worst::default());
    for &n in &n_grid() {
        for &k in &k_grid() {
            for c in cos_grid(n) {
                let real = conductor_polarized_f64(c, n, k);
                let cplx = conductor_polarized_complex(c, n, k);
                let (r, rc) = (real.unpolarized(), cplx.unpolarized());
                if in_band(n, k, c) {
                    band.add(n, k, c, r, rc, 1e-12, 1e-15);
                } else {
                    out_band.add(n, k, c, r, rc, 1e-12, 1e-15);
                    out_s.add(n, k, c, real.rs, cplx.rs, 1e-12, 1e-15);
                    out_p.add(n, k, c, real.rp, cplx.rp, 1e-12, 1e-15);
                }
            }
        }
    }
    println!("f64 complex vs real, outside the band: {out_band:?}");
    println!("  R_s: {out_s:?}\n  R_p: {out_p:?}");
    println!("f64 complex vs real, inside the band (reported, not bounded): max |ΔR| = {:.3e}", band.abs);
    assert!(out_band.count > 500_000, "grid too small: {}", out_band.count);
    assert!(out_band.excess <= 1.0, "complex and real forms disagree: {out_band:?}");
    assert!(out_s.excess <= 1.0 && out_p.excess <= 1.0, "{out_s:?} {out_p:?}");
}

#[test]
fn normal_incidence_closed_form() {
    let mut worst = 0.0f64;
    for &n in &n_grid() {
        for &k in &k_grid() {
            let r0 = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
            assert_eq!(normal_incidence(n, k), r0);
            for r in [conductor_f64(1.0, n, k), conductor_complex(1.0, n, k)] {
                let e = (r - r0).abs() / (1e-12 * r0 + 1e-15);
                worst = worst.max(e);
                assert!(e <= 1.0, "n {n} k {k}: {r} vs {r0}");
            }
            let p = conductor_polarized_f64(1.0, n, k);
            assert!((p.rs - p.rp).abs() <= 1e-15 * r0.max(1e-300) + 1e-300, "R_s ≠ R_p at normal incidence");
        }
    }
    println!("normal incidence: worst error / (1e-12 R + 1e-15) = {worst:.3e}");
}

#[test]
fn f32_matches_f64_reference() {
    let (mut out_band, mut band) = (Worst::default(), Worst::default());
    let (mut out_s, mut out_p) = (Worst::default(), Worst::default());
    for &n in &n_grid() {
        for &k in &k_grid() {
            for c in cos_grid(n) {
                let reference = conductor_polarized_f64(c, n, k);
                let got = conductor_polarized_f32(c as f32, n as f32, k as f32);
                assert_eq!(got.unpolarized(), conductor_f32(c as f32, n as f32, k as f32));
                let (r, g) = (reference.unpolarized(), got.unpolarized() as f64);
                assert!(g.is_finite() && (0.0..=1.0).contains(&g), "n {n} k {k} c {c}: {g}");
                if in_band(n, k, c) {
                    band.add(n, k, c, r, g, 1e-5, 2e-7);
                } else {
                    out_band.add(n, k, c, r, g, 1e-5, 2e-7);
                    out_s.add(n, k, c, reference.rs, got.rs as f64, 1e-5, 2e-7);
                    out_p.add(n, k, c, reference.rp, got.rp as f64, 1e-5, 2e-7);
                }
            }
        }
    }
    println!("f32 vs f64, outside the band: {out_band:?}");
    println!("  R_s: {out_s:?}\n  R_p: {out_p:?}");
    println!(
        "f32 vs f64, inside the band k < 1e-4 n, |cosθ − cosθ_c| < 1e-4 ({} points, reported, not bounded): \
         max |ΔR| = {:.3e} at (n, k, cosθ, R64, R32) = {:?}",
        band.count, band.abs, band.at
    );
    assert!(
        out_band.count > 500_000 && band.count > 1000,
        "grid too small: {} {}",
        out_band.count,
        band.count
    );
    assert!(out_band.excess <= 1.0, "f32 error above 1e-5 R + 2e-7: {out_band:?}");
    assert!(out_s.excess <= 1.0 && out_p.excess <= 1.0, "{out_s:?} {out_p:?}");
}

/// The approximations against the exact value on measured metals (printed for the record):
/// max |ΔR| over 360–830 nm × cosθ ∈ [0, 1] (step 0.01), and ΔE00 of the reflectance colour (D65) at 60° and 80°.
#[test]
fn approximations_on_measured_metals() {
    use prism::brdf::conductor::{lazanyi_szirmay_kalos, schlick_conductor};
    use prism::colour::{self, Observer};
    use prism::spectrum::metals::Library;
    use prism::spectrum::{OutOfRange, Spectrum, Tabulated, data};
    let lib = Library::new();
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let lab = |f: &dyn Fn(f64) -> f64| {
        let l: Vec<f64> = (0..471).map(|i| 360.0 + i as f64).collect();
        let r = l.iter().map(|&x| f(x)).collect();
        let s = Spectrum::tabulated(Tabulated::new(l, r, OutOfRange::Clamp).unwrap());
        colour::xyz_to_lab_d65(colour::reflectance_xyz(Observer::Cie1931_2, &s, &d65) / 100.0)
    };
    println!(
        "{:<11} {:>14} {:>14}   ΔE00 Schlick / LSK at 60°, 80°",
        "metal", "max|ΔR| Schlick", "max|ΔR| LSK"
    );
    for id in ["Cu", "Cu:mitsuba", "Ni", "Au", "Ag", "Al"] {
        let m = lib.metal(id).unwrap();
        let (mut es, mut el) = (0.0f64, 0.0f64);
        for i in 0..471 {
            let l = 360.0 + i as f64;
            let (n, k) = (m.n.eval(l), m.k.eval(l));
            for j in 0..=100 {
                let c = j as f64 / 100.0;
                let e = conductor_f64(c, n, k);
                es = es.max((schlick_conductor(c, n, k) - e).abs());
                el = el.max((lazanyi_szirmay_kalos(c, n, k) - e).abs());
            }
        }
        let mut de = Vec::new();
        for deg in [60.0f64, 80.0] {
            let c = deg.to_radians().cos();
            let at = |f: fn(f64, f64, f64) -> f64| lab(&|l| f(c, m.n.eval(l), m.k.eval(l)));
            let exact = at(conductor_f64);
            de.push(colour::delta_e_2000(exact, at(schlick_conductor)));
            de.push(colour::delta_e_2000(exact, at(lazanyi_szirmay_kalos)));
        }
        println!("{id:<11} {es:>14.4} {el:>14.4}   {:.3} / {:.3}, {:.3} / {:.3}", de[0], de[1], de[2], de[3]);
        // the compensated LSK is the better approximation on every measured metal
        assert!(el < 0.05 && el < es, "{id}: Schlick {es}, LSK {el}");
    }
}
