//! Directional albedo `ρ(ω_i, λ) = ∫_{H²} f_r(ω_i, ω_o, λ) cosθ_o dω_o` with an error estimate.
//!
//! The integral is taken in spherical coordinates (θ', φ') about a **lobe centre** (for
//! [`directional_albedo`] the mirror direction of ω_i, where every specular lobe of the Phong and
//! microfacet families peaks), so a lobe of any width sits at the θ' = 0 edge of the domain
//! instead of somewhere inside a cell of a fixed grid:
//!
//! * outer: adaptive Gauss–Kronrod (G7/K15) in θ' over `[0, π/2 + θ_c]`, starting from a
//!   geometric ladder of breakpoints 10⁻⁴, 3·10⁻⁴, …, 0.3 rad (so lobes as narrow as 10⁻⁴ rad,
//!   α ≈ 10⁸, are seen by the first pass) and the kink at `π/2 − θ_c` where the circle of
//!   constant θ' first touches the horizon;
//! * inner: adaptive G7/K15 in φ' over the arc of that circle above the horizon, computed in
//!   closed form (the frame's second axis is horizontal, so the arc is `|φ'| < φ_max(θ')`):
//!   the integrand never jumps inside an interval.
//!
//! Every interval's error is `|K15 − G7|` (not QUADPACK's optimistic rescaling: for smooth
//! integrands the true error of K15 is far smaller), plus the inner errors weighted by the
//! outer rule. Intervals are bisected worst-first until the summed error is below
//! `max(abs_tol, rel_tol·|ρ|)` in every lane (default: relative 10⁻⁴, absolute 10⁻⁷), or the
//! budget runs out (`converged = false`; the error estimate is still reported). Each inner
//! integral has a budget of its own and reports its error rather than failing, so the outer
//! rule decides.
//!
//! Accuracy (measured in `tests/brdf_models.rs`): on lobes with known albedo (normalised
//! Phong, α = 1…10⁵, θ_i = 0/30/60°; normalised Blinn-Phong at 0°; Lambert) the true error is
//! ≤ 2·10⁻⁷, the f32 evaluation error of the BRDF itself, and always below the estimate
//! (10⁻⁸…5·10⁻⁵). The floor of the method is the f32 resolution of directions: a lobe a few
//! ulps wide (GGX α = 10⁻⁴ at θ_i = 89.9°, where the half vector of nearly opposite f32
//! directions is uncertain by 10⁻⁵ rad) makes the evaluations noisy and the estimate stops near
//! 2·10⁻³ — honestly reported, not converged. A lobe-blind parametrisation (polar about the
//! normal) integrates the α = 10⁵ Phong lobe at 60° to 6·10⁻¹⁸ with an estimate of 10⁻¹⁷: the
//! lobe-centred frame is what makes the estimate trustworthy.
use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use super::Brdf;

/// Most wavelengths integrated at once.
pub const MAX_LANES: usize = 16;

/// Budget of one inner (φ') integral.
const INNER_EVALS: usize = 3000;

/// Tolerances and budget.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Relative error target (per lane, against |ρ|).
    pub rel_tol: f64,
    /// Absolute error target.
    pub abs_tol: f64,
    /// Most BRDF evaluations.
    pub max_evals: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options { rel_tol: 1e-4, abs_tol: 1e-7, max_evals: 2_000_000 }
    }
}

/// An integral with its error estimate.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// One value per lane.
    pub value: Vec<f64>,
    /// Estimated absolute error (the largest over lanes).
    pub error: f64,
    /// Integrand evaluations used.
    pub evals: usize,
    /// Whether the target was met within the budget.
    pub converged: bool,
}

/// Directional albedo of `brdf` for light from `wi` at each wavelength of `lambda`
/// (`lambda.len() ≤ MAX_LANES`). Zero below the horizon.
pub fn directional_albedo(brdf: &dyn Brdf, wi: Vec3, lambda: &[f32], opts: &Options) -> Estimate {
    assert!(lambda.len() <= MAX_LANES && !lambda.is_empty());
    if !(wi.z > 0.0) {
        return Estimate { value: vec![0.0; lambda.len()], error: 0.0, evals: 0, converged: true };
    }
    let w = wi.as_dvec3().normalize();
    let mirror = DVec3::new(-w.x, -w.y, w.z);
    let mut buf = [0.0f32; MAX_LANES];
    let n = lambda.len();
    integrate_hemisphere(mirror, n, opts, |wo, out| {
        brdf.eval_lanes(wi, wo.as_vec3(), lambda, &mut buf[..n]);
        for (o, v) in out.iter_mut().zip(&buf[..n]) {
            *o = *v as f64 * wo.z;
        }
    })
}

/// `∫_{z > 0} g(ω) dω` of a lane-valued integrand, in coordinates about `centre` (a unit vector
/// with `centre.z ≥ 0`; put it where `g` peaks).
pub fn integrate_hemisphere(
    centre: DVec3,
    lanes: usize,
    opts: &Options,
    mut g: impl FnMut(DVec3, &mut [f64]),
) -> Estimate {
    assert!(lanes <= MAX_LANES && lanes > 0);
    let c = centre.normalize();
    let cos_c = c.z.clamp(0.0, 1.0);
    let sin_c = (1.0 - cos_c * cos_c).sqrt();
    // e2 horizontal (⊥ n and c), e1 = c × e2 has e1.z = sin θ_c ≥ 0
    let e2 = if sin_c > 1e-12 { DVec3::Z.cross(c).normalize() } else { DVec3::Y };
    let e1 = c.cross(e2);
    let theta_c = sin_c.atan2(cos_c);
    let theta_max = (PI / 2.0 + theta_c).min(PI);
    let mut breaks: Vec<f64> = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, PI / 2.0 - theta_c]
        .into_iter()
        .filter(|&t| t > 0.0 && t < theta_max * (1.0 - 1e-9))
        .collect();
    breaks.push(0.0);
    breaks.push(theta_max);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();

    let evals = std::cell::Cell::new(0usize);
    // Inner integrals get a share of the target and a small budget each: an inner integral that
    // stops short reports its error, which the outer rule carries, so the outer decides.
    let inner_opts =
        Options { rel_tol: opts.rel_tol * 0.1, abs_tol: opts.abs_tol * 0.1 / PI, max_evals: INNER_EVALS };
    let mut outer = |theta: f64, out: &mut [f64]| -> f64 {
        let (st, ct) = theta.sin_cos();
        // ω.z = cosθ' cosθ_c + sinθ' cosφ' sinθ_c > 0  ⇔  cosφ' > −cosθ' cosθ_c / (sinθ' sinθ_c)
        let phi_max = if st * sin_c <= 0.0 {
            if ct * cos_c > 0.0 { PI } else { 0.0 }
        } else {
            let x = -ct * cos_c / (st * sin_c);
            if x <= -1.0 {
                PI
            } else if x >= 1.0 {
                0.0
            } else {
                x.acos()
            }
        };
        if phi_max <= 0.0 || st <= 0.0 {
            out[..lanes].fill(0.0);
            return 0.0;
        }
        let br = [-phi_max, -0.5 * phi_max, 0.0, 0.5 * phi_max, phi_max];
        let n = std::cell::Cell::new(0usize);
        let (v, e, _) = adaptive(
            &mut |phi: f64, o: &mut [f64]| {
                let (sp, cp) = phi.sin_cos();
                let w = c * ct + (e1 * cp + e2 * sp) * st;
                n.set(n.get() + 1);
                if w.z <= 0.0 {
                    o[..lanes].fill(0.0);
                } else {
                    g(w, &mut o[..lanes]);
                }
                0.0
            },
            &br,
            lanes,
            &inner_opts,
            &|| n.get(),
        );
        evals.set(evals.get() + n.get());
        for (o, x) in out.iter_mut().zip(&v) {
            *o = x * st;
        }
        e * st
    };
    let (value, error, ok) = adaptive(&mut outer, &breaks, lanes, opts, &|| evals.get());
    Estimate { value: value[..lanes].to_vec(), error, evals: evals.get(), converged: ok }
}

// Gauss–Kronrod 7/15 nodes on [−1, 1] (QUADPACK qk15): Kronrod nodes, Kronrod weights,
// and the Gauss weights of the odd-indexed nodes.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

#[derive(Clone, Copy)]
struct Interval {
    a: f64,
    b: f64,
    val: [f64; MAX_LANES],
    err: f64,
}

/// One G7/K15 panel. `f` returns its own error (inner integrals), which is carried with the
/// Kronrod weights.
fn gk15(f: &mut impl FnMut(f64, &mut [f64]) -> f64, a: f64, b: f64, lanes: usize) -> Interval {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut k = [0.0; MAX_LANES];
    let mut gs = [0.0; MAX_LANES];
    let mut carried = 0.0;
    let mut v = [0.0; MAX_LANES];
    for j in 0..8 {
        let xs: &[f64] = if j == 7 { &[0.0] } else { &[-XGK[j], XGK[j]] };
        for &x in xs {
            let e = f(c + h * x, &mut v[..lanes]);
            carried += WGK[j] * e.abs();
            for l in 0..lanes {
                k[l] += WGK[j] * v[l];
                if j % 2 == 1 {
                    gs[l] += WG[j / 2] * v[l];
                }
            }
        }
    }
    let mut err = 0.0f64;
    let mut val = [0.0; MAX_LANES];
    for l in 0..lanes {
        val[l] = k[l] * h;
        err = err.max(((k[l] - gs[l]) * h).abs());
    }
    Interval { a, b, val, err: err + carried * h.abs() }
}

/// Adaptive G7/K15 over the panels between consecutive `breaks`: bisect the worst panel until
/// the summed error meets the target or `spent()` reaches the budget. Returns (values, error, ok).
fn adaptive(
    f: &mut impl FnMut(f64, &mut [f64]) -> f64,
    breaks: &[f64],
    lanes: usize,
    opts: &Options,
    spent: &dyn Fn() -> usize,
) -> ([f64; MAX_LANES], f64, bool) {
    let mut iv: Vec<Interval> =
        breaks.windows(2).filter(|w| w[1] > w[0]).map(|w| gk15(f, w[0], w[1], lanes)).collect();
    loop {
        let mut total = [0.0; MAX_LANES];
        let mut err = 0.0;
        for i in &iv {
            for l in 0..lanes {
                total[l] += i.val[l];
            }
            err += i.err;
        }
        let scale = total[..lanes].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let target = opts.abs_tol.max(opts.rel_tol * scale);
        if err <= target {
            return (total, err, true);
        }
        if spent() >= opts.max_evals || iv.is_empty() {
            return (total, err, false);
        }
        let worst = iv.iter().enumerate().max_by(|x, y| x.1.err.total_cmp(&y.1.err)).map(|(i, _)| i).unwrap();
        let w = iv.swap_remove(worst);
        let m = 0.5 * (w.a + w.b);
        if !(m > w.a && m < w.b) {
            // cannot split further: accept this panel's error
            return (total, err, false);
        }
        iv.push(gk15(f, w.a, m, lanes));
        iv.push(gk15(f, m, w.b, lanes));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_and_cosine_over_the_hemisphere() {
        let o = Options { rel_tol: 1e-6, ..Options::default() };
        for c in [DVec3::Z, DVec3::new(0.6, 0.0, 0.8), DVec3::new(0.0, 0.999, 0.0447).normalize()] {
            let e = integrate_hemisphere(c, 2, &o, |w, out| {
                out[0] = 1.0;
                out[1] = w.z;
            });
            // the true error is below the estimate, and the estimate meets the target
            assert!(e.converged && e.error <= 1e-6 * 2.0 * PI, "{e:?}");
            assert!((e.value[0] - 2.0 * PI).abs() <= e.error, "{e:?}");
            assert!((e.value[1] - PI).abs() <= e.error, "{e:?}");
        }
    }

    #[test]
    fn narrow_gaussian_off_centre_is_found() {
        // a 1 mrad Gaussian bump at the centre direction, tilted 70° from the normal
        let c = DVec3::new(70f64.to_radians().sin(), 0.0, 70f64.to_radians().cos());
        let s = 1e-3;
        let e = integrate_hemisphere(c, 1, &Options::default(), |w, out| {
            let t = w.dot(c).clamp(-1.0, 1.0).acos();
            out[0] = (-(t * t) / (2.0 * s * s)).exp() / (2.0 * PI * s * s);
        });
        assert!(e.converged && (e.value[0] - 1.0).abs() <= e.error && e.error < 2e-5, "{e:?}");
    }
}
