//! Unit tests of the HTSG model (values by hand, limits, guards).

use super::*;
use crate::brdf::direction_deg;
use crate::spectrum::metals::Library;

fn al(sigma0: f64, tau: f64) -> Htsg {
    let lib = Library::new();
    let f = Arc::new(ConductorFresnel::new(lib.metal("Al").unwrap()));
    Htsg::new(sigma0, tau, Spectrum::Constant(0.0), f)
}

#[test]
fn specular_attenuation_at_normal_incidence_is_exp_minus_g() {
    // σ = σ0 at normal incidence (K = 0) and S = 1: ρ_s/F = e^{−(4πσ0/λ)²}
    let h = al(0.05, 2.0);
    for l in [400.0, 700.0] {
        let want = (-(4.0 * PI * 0.05 / (l * 1e-3)).powi(2)).exp();
        let got = h.specular().attenuation(1.0, l);
        assert!((got / want - 1.0).abs() < 1e-14, "{l}: {got} {want}");
    }
    // the intended colour shift: 8 % of the blue, 45 % of the red survives in the spike
    assert!((h.specular().attenuation(1.0, 400.0) - 0.0848).abs() < 1e-3);
    assert!((h.specular().attenuation(1.0, 700.0) - 0.447).abs() < 1e-3);
}

#[test]
fn value_at_normal_incidence_and_reflection_by_hand() {
    // θ_i = θ_r = 0: σ = σ0, S = 1, G = (4/2)² = 4, v_xy = 0, cosθ' = 1, so
    // ρ_dd = F(1) · 4 · (πτ/2λ)² Σ g^m e^{−g}/(m!·m) / π with g = (4πσ0/λ)².
    let h = al(0.1, 1.5);
    let (l, n) = (550.0, Vec3::Z);
    let lu = l * 1e-3;
    let g = (4.0 * PI * 0.1 / lu).powi(2);
    let mut sum = 0.0;
    let mut t = (-g).exp();
    for m in 1..400 {
        t *= g / m as f64;
        sum += t / m as f64;
    }
    let want = h.fresnel.eval(1.0, l) * 4.0 * (PI * 1.5 / (2.0 * lu)).powi(2) * sum / PI;
    let (got, terms) = h.rho_dd(n, n, l);
    assert!((got / want - 1.0).abs() < 1e-12, "{got} {want}");
    assert!(terms > 10 && terms < 200, "{terms}");
}

#[test]
fn smooth_surface_is_a_mirror_and_nothing_else() {
    let h = al(0.0, 3.0);
    let (wi, wo) = (direction_deg(30.0, 0.0), direction_deg(30.0, 180.0));
    assert_eq!(h.rho_dd(wi, wo, 550.0).0, 0.0);
    let c = 30f64.to_radians().cos();
    assert_eq!(h.specular().eval(c, 550.0), h.fresnel.eval(c, 550.0));
}

#[test]
fn reciprocal_and_one_sided() {
    let h = al(0.2, 2.0);
    for (ti, pi, to, po) in [(10.0, 0.0, 60.0, 150.0), (80.0, 20.0, 30.0, 250.0), (89.9, 0.0, 89.9, 180.0)] {
        let (wi, wo) = (direction_deg(ti, pi), direction_deg(to, po));
        let (a, b) = (h.rho_dd(wi, wo, 500.0).0, h.rho_dd(wo, wi, 500.0).0);
        assert!(a > 0.0 && (a - b).abs() <= 1e-12 * a, "{a} {b}");
    }
    assert_eq!(h.rho_dd(direction_deg(100.0, 0.0), Vec3::Z, 500.0).0, 0.0);
}

#[test]
fn far_off_specular_values_do_not_underflow() {
    // σ0 = 2 µm, τ = 30 µm at 400 nm, backscatter at 40°: a = (πτ/λ)² |v_xy|² ≈ 9e4, g ≈ 2300.
    // e^{−g − a/m} underflows for every m ≤ 64; the true value is ~1e-18 (series peak m ≈ 2350).
    let h = al(2.0, 30.0);
    let (wi, wo) = (direction_deg(40.0, 0.0), direction_deg(40.0, 0.0));
    let (v, terms) = h.rho_dd(wi, wo, 400.0);
    assert!(v > 1e-22 && v < 1e-14, "{v}");
    assert!(terms > 500, "{terms}");
    // naive linear-space summation of 64 terms underflows to exactly 0 here
    let pg = h.pair(wi, wo).unwrap();
    let lu = 0.4;
    let g = (2.0 * PI * pg.sigma / lu * pg.cos_sum).powi(2);
    let a = (PI * 30.0 / lu).powi(2) * pg.vxy2;
    let mut naive = 0.0;
    let mut gm = 1.0;
    for m in 1..=64 {
        gm *= g / m as f64;
        naive += (-g - a / m as f64).exp() * gm / m as f64;
    }
    assert_eq!(naive, 0.0);
}

#[test]
fn declared_terms_rebuild_eval() {
    let lib = Library::new();
    let f = Arc::new(ConductorFresnel::new(lib.metal("Cu").unwrap()));
    let h: Arc<dyn Brdf> = Arc::new(Htsg::new(0.15, 2.5, Spectrum::Constant(0.3), f));
    let (wi, wo) = (direction_deg(35.0, 10.0), direction_deg(50.0, 200.0));
    let lambda = [400.0f32, 550.0, 700.0];
    let (mut a, mut b) = ([0.0f32; 3], [0.0f32; 3]);
    h.eval_lanes(wi, wo, &lambda, &mut a);
    h.eval_from_terms(wi, wo, &lambda, &mut b);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-6 * x, "{x} {y}");
    }
    assert!(h.terms()[0].is_lambda_inside() && !h.terms()[1].is_lambda_inside());
    assert!(h.specular_delta().is_some());
}

#[test]
fn registry_builds_it_and_rejects_bad_fresnel_combinations() {
    let lib = Library::new();
    let b = crate::brdf::metal_params::instantiate(&INFO, vec![], &lib, None).unwrap();
    assert_eq!(b.id(), "htsg");
    assert_eq!(lib.tables_loaded(), vec!["Al"]);
    use crate::brdf::ParamValue;
    let e = INFO.instantiate(vec![("eta".into(), ParamValue::Float(1.5))]).unwrap_err();
    assert!(e.to_string().contains("dielectric"), "{e}");
    let d = INFO
        .instantiate(vec![
            ("fresnel".into(), ParamValue::Text("dielectric".into())),
            ("eta".into(), ParamValue::Float(1.5)),
        ])
        .unwrap();
    let (wi, wo) = (direction_deg(20.0, 0.0), direction_deg(20.0, 180.0));
    assert!(d.eval_one(wi, wo, 550.0) > 0.0);
}
