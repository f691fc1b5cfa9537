//! Unit tests of the conductor Fresnel forms.

use super::*;
use crate::spectrum::Tabulated;

#[test]
fn normal_incidence_and_grazing() {
    for &(n, k) in &[(0.27, 3.41), (1.5, 0.0), (0.5, 0.0), (2.0, 10.0), (0.01, 0.0)] {
        let r0 = normal_incidence(n, k);
        assert!((conductor_f64(1.0, n, k) - r0).abs() < 1e-15, "{n} {k}");
        assert!((conductor_f32(1.0, n as f32, k as f32) as f64 - r0).abs() < 1e-6);
        assert_eq!(conductor_f64(0.0, n, k), 1.0);
        assert_eq!(conductor_f32(0.0, n as f32, k as f32), 1.0);
    }
}

#[test]
fn vacuum_is_zero_everywhere_and_clamping() {
    for c in [0.0, 1e-7, 0.3, 1.0, -2.0, 5.0, f64::NAN] {
        assert_eq!(conductor_f64(c, 1.0, 0.0), 0.0);
        assert_eq!(conductor_f32(c as f32, 1.0, 0.0), 0.0);
        assert_eq!(conductor_complex(c, 1.0, 0.0), 0.0);
    }
    assert_eq!(conductor_f64(-0.5, 0.2, 3.0), conductor_f64(0.0, 0.2, 3.0));
    assert_eq!(conductor_f64(1.5, 0.2, 3.0), conductor_f64(1.0, 0.2, 3.0));
    assert_eq!(conductor_f64(f64::NAN, 0.2, 3.0), 1.0);
}

#[test]
fn dielectric_total_reflection_and_brewster() {
    // n < 1, k = 0: total reflection below the critical angle cosθ_c = √(1 − n²)
    let n = 0.5f64;
    let cc = (1.0 - n * n).sqrt();
    for c in [0.0, 0.1, 0.5, cc - 1e-6] {
        assert_eq!(conductor_f64(c, n, 0.0), 1.0, "{c}");
        assert_eq!(conductor_f32(c as f32, n as f32, 0.0), 1.0, "{c}");
    }
    assert!(conductor_f64(cc + 1e-3, n, 0.0) < 1.0);
    // n = 1.5: R_p vanishes at Brewster's angle tanθ_B = n
    let cb = 1.0 / (1.0 + 1.5f64 * 1.5).sqrt();
    assert!(conductor_polarized_f64(cb, 1.5, 0.0).rp < 1e-30);
}

#[test]
fn no_nan_for_extreme_finite_inputs() {
    let vals = [0.0, 1e-45, 1e-30, 1e-7, 0.5, 1.0, 1.0 + 1e-7, 3.0, 1e4, 7e4, 1e10, 1e19, 1e30, 3.4e38];
    let cs = [0.0, 1e-38, 1e-7, 0.5, 1.0 - 6e-8, 1.0];
    for &n in &vals {
        for &k in &vals {
            for &c in &cs {
                for (n, k) in [(n, k), (-n, k), (n, -k)] {
                    let p = conductor_polarized_f32(c as f32, n as f32, k as f32);
                    let q = conductor_polarized_f64(c, n, k);
                    for v in [p.rs as f64, p.rp as f64, q.rs, q.rp] {
                        assert!((0.0..=1.0).contains(&v), "n {n} k {k} c {c}: {p:?} {q:?}");
                    }
                    // huge inputs go through the scaled path; it agrees with f64 until
                    // squares of c/|η| underflow f32
                    let (nf, kf) = (n as f32 as f64, k as f32 as f64);
                    if c >= 1e-7 || nf.abs().max(kf.abs()) < 1e10 {
                        let r = conductor_f64(c as f32 as f64, nf, kf);
                        assert!((p.unpolarized() as f64 - r).abs() < 2e-6, "n {n} k {k} c {c}");
                    }
                }
            }
        }
    }
    let big = conductor_polarized_f64(0.0, 1e300, 1e300);
    assert!(big.rs == 1.0 && big.rp == 1.0);
    assert!(conductor_f64(0.5, 1e300, 0.0).is_finite());
}

#[test]
fn approximations_meet_the_exact_value_at_the_ends() {
    for &(n, k) in &[(0.27, 3.41), (1.1, 2.5), (0.05, 4.0)] {
        let r0 = normal_incidence(n, k);
        assert!((lazanyi_szirmay_kalos(1.0, n, k) - r0).abs() < 1e-15);
        assert!((schlick_conductor(1.0, n, k) - r0).abs() < 1e-15);
        assert!((lazanyi_szirmay_kalos(0.0, n, k) - 1.0).abs() < 1e-15);
        assert_eq!(schlick_conductor(0.0, n, k), 1.0);
        assert!((lazanyi_szirmay_kalos(1.0 / 7.0, n, k) - conductor_f64(1.0 / 7.0, n, k)).abs() < 1e-15);
        for c in [0.0, 0.1, 0.3, 0.6, 0.9, 1.0] {
            // the LSK base term is Schlick with the exact F0
            assert!((lazanyi_szirmay_kalos_base(c, n, k) - schlick_conductor(c, n, k)).abs() < 1e-15);
            // off at intermediate angles by a few 1e-3 (LSK) and a few 1e-2 (Schlick), LSK
            // never more than Schlick: largest |LSK − exact| measured 7.72e-3 at (0.27, 3.41),
            // c = 0.3; largest |Schlick − exact| 3.37e-2 at (1.1, 2.5), c = 0.1
            let e = conductor_f64(c, n, k);
            let (lsk, schlick) =
                ((lazanyi_szirmay_kalos(c, n, k) - e).abs(), (schlick_conductor(c, n, k) - e).abs());
            assert!(
                lsk < 8e-3 && schlick < 3.5e-2,
                "{n} {k} {c}: LSK error {lsk:e}, Schlick error {schlick:e}"
            );
            assert!(lsk <= schlick, "{n} {k} {c}: LSK error {lsk:e} above Schlick's {schlick:e}");
        }
    }
}

#[test]
fn eval_1nm_is_eval_at_every_nanometre() {
    let t = |v: Vec<f64>| {
        Spectrum::tabulated(Tabulated::new(vec![400.0, 500.0, 700.0], v, OutOfRange::Clamp).unwrap())
    };
    let ior =
        Arc::new(ComplexIor { id: "test".into(), n: t(vec![1.2, 0.9, 0.2]), k: t(vec![2.0, 2.6, 4.0]) });
    let f = ConductorFresnel::new(ior);
    let mut out = vec![0.0; N_1NM];
    for x in [0.0, 1e-9, 0.2, 0.7, 1.0] {
        f.eval_1nm(x, &mut out);
        for (i, o) in out.iter().enumerate() {
            // the same bits: tables built from either are the same tables
            assert_eq!(o.to_bits(), f.eval(x, LAMBDA_MIN + i as f64).to_bits(), "{x} {i}");
        }
    }
}

#[test]
fn scalar_spectral_lanes_match_f64() {
    let t = |v: Vec<f64>| {
        Spectrum::tabulated(Tabulated::new(vec![400.0, 500.0, 700.0], v, OutOfRange::Clamp).unwrap())
    };
    let ior =
        Arc::new(ComplexIor { id: "test".into(), n: t(vec![1.2, 0.9, 0.2]), k: t(vec![2.0, 2.6, 4.0]) });
    let f = ConductorFresnel::new(ior);
    let lambda = [380.0f32, 400.0, 450.0, 555.5, 700.0, 800.0];
    let mut out = [0.0; 6];
    for x in [0.0f32, 0.2, 0.7, 1.0] {
        f.eval_lanes(x, &lambda, &mut out);
        for (o, &l) in out.iter().zip(&lambda) {
            assert!((*o as f64 - f.eval(x as f64, l as f64)).abs() < 1e-6, "{x} {l}");
        }
    }
    assert_eq!(f.describe(), "conductor-fresnel(test)");
    // zero-outside spectra (Mitsuba semantics): n = k = 0 outside, a perfect mirror
    let z =
        |v: Vec<f64>| Spectrum::tabulated(Tabulated::new(vec![400.0, 700.0], v, OutOfRange::Zero).unwrap());
    let f = ConductorFresnel::new(Arc::new(ComplexIor {
        id: "z".into(),
        n: z(vec![1.2, 0.2]),
        k: z(vec![2.0, 4.0]),
    }));
    f.eval_lanes(0.5, &[399.0, 400.0, 700.0, 701.0], &mut out[..4]);
    assert_eq!(out[0], 1.0);
    assert_eq!(out[3], 1.0);
    assert!((out[1] as f64 - conductor_f64(0.5, 1.2, 2.0)).abs() < 1e-6);
}

/// The f64 reference's a² + b² = √(t1² + p²): within 2 ulp of `hypot` at every magnitude,
/// including both sides of the range where it hands over to `hypot`.
#[test]
fn sum_of_squares_root_is_hypot_to_two_ulp() {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..200_000 {
        let ex = (next() * 2100.0 - 1050.0).floor() as i32;
        let x = (1.0 + next()) * 2f64.powi(ex) * if next() < 0.5 { -1.0 } else { 1.0 };
        let y = x * (next() * 2.0) * 2f64.powi((next() * 80.0 - 40.0) as i32);
        let (h, r) = (super::sum_of_squares_root(x, y), x.hypot(y));
        assert!(h.is_finite() == r.is_finite(), "{x:e} {y:e}: {h:e} vs {r:e}");
        if r.is_finite() && r > 0.0 {
            assert!(((h - r) / r).abs() <= 2.0 * f64::EPSILON, "{x:e} {y:e}: {h:e} vs {r:e}");
        }
    }
}
