//! Monte Carlo ray trace of the Poulin–Fournier cylinder surface, written separately from
//! `src/brdf/poulin_fournier.rs` (no shared code: its own ray–cylinder intersection in 3D, its
//! own Phong, no interval formulas), compared with the model `"poulin-fournier"`.
//!
//! The surface: infinite cylinders of radius 1 with horizontal axes along `a` (at `axis_deg`
//! from x), spaced d apart along e = z × a, centres at height z_c = h − 1, over the floor z = 0;
//! only the parts above the floor exist.
//!
//! Estimator (derived for a fixed pair ω_i, ω_o). A beam of normal irradiance E⊥ arrives along
//! −ω_i. Start N rays on the horizontal line segment of one period (length d along e) at a height
//! above every cylinder, uniformly: each carries the same beam cross-section d μ_i / N. A ray's
//! first hit x (normal n) is the surface element it lights, of area dA = (d μ_i/N)/(n·ω_i); it
//! reflects radiance f_b E⊥ (n·ω_i) toward ω_o, and if the ray from x along ω_o leaves the
//! surface, the flux f_b E⊥ (n·ω_i)(n·ω_o) dA dω = f_b E⊥ (n·ω_o)(d μ_i/N) dω. Dividing the sum by
//! the projected macro area d μ_o dω and the macro irradiance E⊥ μ_i:
//!
//! ```text
//! f̂ = (1/N) Σ_rays f_b(n; ω_i, ω_o) (n·ω_o) V_o(x) / μ_o
//! ```
//!
//! an unbiased estimate of the macro BRDF (shadowing is the first-hit search, masking V_o the
//! visibility trace). Its standard error is reported with the comparison. 10⁶ rays per
//! configuration; the model must be within 2 %.

use glam::DVec3;
use prism::brdf::{ParamValue, lookup};

/// The cylinders and floor.
struct Field {
    h: f64,
    d: f64,
    axis: DVec3,
    across: DVec3,
}

impl Field {
    fn new(h: f64, d: f64, axis_deg: f64) -> Self {
        let t = axis_deg.to_radians();
        let axis = DVec3::new(t.cos(), t.sin(), 0.0);
        Field { h, d, axis, across: DVec3::Z.cross(axis) }
    }

    /// Point on the axis of cylinder k.
    fn centre(&self, k: i64) -> DVec3 {
        self.across * (k as f64 * self.d) + DVec3::Z * (self.h - 1.0)
    }

    /// Nearest hit with t > t_min: (t, point, outward normal).
    fn hit(&self, o: DVec3, u: DVec3, t_min: f64) -> Option<(f64, DVec3, DVec3)> {
        // the ray can only meet the surface while 0 ≤ z ≤ h: its extent across the cylinders
        let t_end = if u.z < 0.0 { -o.z / u.z } else { (self.h - o.z).max(0.0) / u.z };
        let (s0, s1) = (o.dot(self.across), (o + u * t_end).dot(self.across));
        let (k0, k1) = ((s0.min(s1) - 1.0) / self.d, (s0.max(s1) + 1.0) / self.d);
        let mut best: Option<(f64, DVec3, DVec3)> = None;
        for k in (k0.floor() as i64)..=(k1.ceil() as i64) {
            let c = self.centre(k);
            // |(o + t u − c)⊥|² = 1, ⊥ removing the axis component
            let w = o - c;
            let (wp, up) = (w - self.axis * w.dot(self.axis), u - self.axis * u.dot(self.axis));
            let (qa, qb, qc) = (up.dot(up), 2.0 * wp.dot(up), wp.dot(wp) - 1.0);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 || qa == 0.0 {
                continue;
            }
            for t in [(-qb - disc.sqrt()) / (2.0 * qa), (-qb + disc.sqrt()) / (2.0 * qa)] {
                let p = o + u * t;
                if t > t_min && p.z >= 0.0 && best.is_none_or(|b| t < b.0) {
                    let r = p - c;
                    best = Some((t, p, (r - self.axis * r.dot(self.axis)).normalize()));
                }
            }
        }
        if u.z < 0.0 {
            let t = -o.z / u.z;
            if t > t_min && best.is_none_or(|b| t < b.0) {
                best = Some((t, o + u * t, DVec3::Z));
            }
        }
        best
    }
}

/// Energy-normalised Phong about n: ρ_d/π + k_s (α+2)/(2π) max(0, r·ω_o)^α.
fn phong(n: DVec3, wi: DVec3, wo: DVec3, rho_d: f64, ks: f64, alpha: f64) -> f64 {
    let r = n * (2.0 * n.dot(wi)) - wi;
    let c = r.dot(wo).max(0.0);
    rho_d / std::f64::consts::PI + ks * (alpha + 2.0) / (2.0 * std::f64::consts::PI) * c.powf(alpha)
}

fn unit(theta_deg: f64, phi_deg: f64) -> DVec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

struct Config {
    h: f64,
    d: f64,
    axis_deg: f64,
    rho_d: f64,
    ks: f64,
    alpha: f64,
    wi: (f64, f64),
    wo: (f64, f64),
}

/// (mean, standard error) of the estimator with n rays.
fn trace(c: &Config, wi: DVec3, wo: DVec3, n: usize, seed: u64) -> (f64, f64) {
    let f = Field::new(c.h, c.d, c.axis_deg);
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    let top = c.h + 0.25;
    for _ in 0..n {
        let start = f.across * (next() * c.d) + f.axis * (next() - 0.5) + DVec3::Z * top;
        let Some((_, p, nrm)) = f.hit(start, -wi, 0.0) else { continue };
        let no = nrm.dot(wo);
        if no <= 0.0 || f.hit(p + nrm * 1e-10, wo, 1e-9).is_some() {
            continue;
        }
        let v = phong(nrm, wi, wo, c.rho_d, c.ks, c.alpha) * no / wo.z;
        sum += v;
        sum2 += v * v;
    }
    let mean = sum / n as f64;
    (mean, ((sum2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt())
}

fn model(c: &Config, wi: DVec3, wo: DVec3) -> f64 {
    let set = [
        ("height", c.h),
        ("spacing", c.d),
        ("axis_deg", c.axis_deg),
        ("albedo", c.rho_d),
        ("ks", c.ks),
        ("alpha", c.alpha),
    ];
    let b = lookup("poulin-fournier")
        .unwrap()
        .instantiate(set.iter().map(|(k, v)| (k.to_string(), ParamValue::Float(*v))).collect())
        .unwrap();
    b.eval_one(wi.as_vec3(), wo.as_vec3(), 550.0) as f64
}

const CONFIGS: &[Config] = &[
    // half cylinders touching (no floor), light across the grooves at 60°
    Config {
        h: 1.0,
        d: 2.0,
        axis_deg: 0.0,
        rho_d: 1.0,
        ks: 0.0,
        alpha: 1.0,
        wi: (60.0, 90.0),
        wo: (30.0, 270.0),
    },
    // grazing light across the grooves, view on the lit side and on the dark side
    Config {
        h: 1.0,
        d: 2.0,
        axis_deg: 0.0,
        rho_d: 1.0,
        ks: 0.0,
        alpha: 1.0,
        wi: (85.0, 90.0),
        wo: (20.0, 90.0),
    },
    Config {
        h: 0.6,
        d: 3.0,
        axis_deg: 0.0,
        rho_d: 1.0,
        ks: 0.0,
        alpha: 1.0,
        wi: (80.0, 90.0),
        wo: (50.0, 270.0),
    },
    // grazing light along the grooves (no shadow across), grazing view across
    Config {
        h: 1.0,
        d: 2.0,
        axis_deg: 0.0,
        rho_d: 1.0,
        ks: 0.0,
        alpha: 1.0,
        wi: (85.0, 0.0),
        wo: (70.0, 90.0),
    },
    // specular cylinders, floor between them, oblique light and view
    Config {
        h: 0.5,
        d: 2.5,
        axis_deg: 0.0,
        rho_d: 0.3,
        ks: 0.6,
        alpha: 20.0,
        wi: (70.0, 60.0),
        wo: (50.0, 250.0),
    },
    Config {
        h: 1.0,
        d: 2.5,
        axis_deg: 0.0,
        rho_d: 0.2,
        ks: 0.7,
        alpha: 10.0,
        wi: (75.0, 100.0),
        wo: (65.0, 280.0),
    },
    // grazing along the grooves with the highlight: the cylinders' highlight line
    Config {
        h: 1.0,
        d: 3.0,
        axis_deg: 0.0,
        rho_d: 0.0,
        ks: 1.0,
        alpha: 8.0,
        wi: (80.0, 10.0),
        wo: (60.0, 170.0),
    },
    // rotated axes (30° from x), near-retro view with light across
    Config {
        h: 0.8,
        d: 2.2,
        axis_deg: 30.0,
        rho_d: 0.7,
        ks: 0.3,
        alpha: 5.0,
        wi: (75.0, 130.0),
        wo: (70.0, 125.0),
    },
];

#[test]
fn model_matches_the_ray_trace_within_two_percent() {
    let n = if cfg!(debug_assertions) { 100_000 } else { 1_000_000 };
    let mut worst = 0.0f64;
    for (k, c) in CONFIGS.iter().enumerate() {
        let (wi, wo) = (unit(c.wi.0, c.wi.1), unit(c.wo.0, c.wo.1));
        // the model sees f32 directions: trace the same ones
        let (wi, wo) = (wi.as_vec3().as_dvec3().normalize(), wo.as_vec3().as_dvec3().normalize());
        let (mc, se) = trace(c, wi, wo, n, 1 + k as u64);
        let m = model(c, wi, wo);
        let rel = (m - mc) / mc;
        println!(
            "config {k}: h={} d={} axis={}° θφ_i={:?} θφ_o={:?}: model {m:.6}, ray trace {mc:.6} ± {se:.6} ({:+.3} %, {:.1} σ)",
            c.h,
            c.d,
            c.axis_deg,
            c.wi,
            c.wo,
            100.0 * rel,
            (m - mc) / se
        );
        worst = worst.max(rel.abs());
        assert!(se < 0.005 * mc || cfg!(debug_assertions), "config {k}: the trace is too noisy to test 2 %");
        assert!(rel.abs() < 0.02, "config {k}: model {m} vs ray trace {mc} ± {se}");
    }
    println!("worst relative difference {:.3} %", 100.0 * worst);
}

#[test]
fn ray_trace_reduces_to_phong_on_a_flat_floor() {
    // tiny, far apart cylinders: the trace must give the base model (checks the estimator itself)
    let c = Config {
        h: 0.01,
        d: 200.0,
        axis_deg: 0.0,
        rho_d: 0.4,
        ks: 0.5,
        alpha: 6.0,
        wi: (40.0, 0.0),
        wo: (35.0, 170.0),
    };
    let (wi, wo) = (unit(c.wi.0, c.wi.1), unit(c.wo.0, c.wo.1));
    let (mc, se) = trace(&c, wi, wo, 200_000, 99);
    let flat = phong(DVec3::Z, wi, wo, c.rho_d, c.ks, c.alpha);
    assert!((mc - flat).abs() < 0.01 * flat + 4.0 * se, "{mc} ± {se} vs {flat}");
}
