//! Fixed wavelength grids (`grid:Δ`) and the exact continuous integral of piecewise-linear
//! products (the target of the Monte Carlo strategies).
//!
//! **`grid:Δ`** evaluates f at the nodes 360, 360 + Δ, …, the last multiple below 830, and 830
//! (appended when 470/Δ is not an integer, e.g. Δ = 20 ends …, 800, 820, 830). The rule is the
//! 1 nm sum of the piecewise-linear interpolant `I_Δ f` through those nodes:
//!
//! ```text
//! XYZ_Δ = Σ_{λ=360}^{830} (I_Δ f)(λ) S(λ) c̄(λ)/Σȳ = Σ_k f(ν_k) W_k,
//! W_k = Σ_λ h_k(λ) S(λ) c̄(λ)/Σȳ
//! ```
//!
//! with h_k the hat function of node k. So `grid:1` is exactly the 1 nm sum (h_k(λ) = δ), and
//! every grid is exact for spectra that are linear between its nodes.
//!
//! **Continuous integral** ([`continuous_xyz`]): `∫₃₆₀⁸³⁰ Π_i f_i(λ) c̄(λ) dλ / Σȳ` with the CMF
//! linear between its 1 nm rows. When every factor is piecewise linear (tabulated or constant) the
//! integrand is a polynomial of degree ≤ (number of factors + 1) between merged breakpoints, and
//! 3-point Gauss–Legendre per interval (exact to degree 5, interior nodes so jumps at table ends
//! never straddle a node) integrates it exactly, up to 4 factors.

use glam::DVec3;

use super::quadrature::{QuadratureRule, RuleKind, channel_measure};
use super::{LAMBDA_MAX, LAMBDA_MIN, N_1NM, Spectrum};
use crate::error::InputError;
use crate::spectrum::observer::{Cmf, Observer};

/// The grid steps prism offers by name (`grid:1`, …, `grid:20`).
pub const GRID_STEPS: [u32; 5] = [1, 2, 5, 10, 20];

/// Nodes of `grid:step`: 360, 360 + step, …, and 830 as the last node.
pub fn grid_nodes(step: u32) -> Vec<f64> {
    let step = step.max(1) as usize;
    let mut n: Vec<f64> = (0..N_1NM).step_by(step).map(|i| LAMBDA_MIN + i as f64).collect();
    if *n.last().unwrap() < LAMBDA_MAX {
        n.push(LAMBDA_MAX);
    }
    n
}

impl QuadratureRule {
    /// `grid:step` against `observer` × `light` (see the module docs). `step` in 1..=470 nm.
    pub fn grid(step: u32, observer: Observer, light: &Spectrum) -> Result<QuadratureRule, InputError> {
        if !(1..=470).contains(&step) {
            return Err(InputError::msg(format!("grid:{step}: the step must be 1 to 470 nm"))
                .with_hint("e.g. grid:1, grid:2, grid:5, grid:10, grid:20"));
        }
        let mu = channel_measure(observer, light)?;
        let nodes = grid_nodes(step);
        let mut weights = vec![DVec3::ZERO; nodes.len()];
        let s = step as usize;
        for (i, c) in mu.iter().enumerate() {
            let k = i / s;
            let lo = nodes[k];
            let l = Cmf::lambda(i);
            if l == lo {
                weights[k] += *c;
            } else {
                let hi = nodes[k + 1];
                let t = (l - lo) / (hi - lo);
                weights[k] += *c * (1.0 - t);
                weights[k + 1] += *c * t;
            }
        }
        Ok(QuadratureRule { nodes, weights, kind: RuleKind::Grid(step) })
    }
}

/// Breakpoints of a piecewise-linear spectrum inside (360, 830); `None` if it is not piecewise
/// linear (blackbody, RGB sigmoid).
fn breakpoints(s: &Spectrum, out: &mut Vec<f64>) -> bool {
    match s {
        Spectrum::Constant(_) => true,
        Spectrum::Tabulated(t) => {
            out.extend(t.lambda().iter().copied().filter(|&l| l > LAMBDA_MIN && l < LAMBDA_MAX));
            true
        }
        Spectrum::Scaled(_, inner) => breakpoints(inner, out),
        _ => false,
    }
}

/// `∫₃₆₀⁸³⁰ Π factors(λ) · (x̄, ȳ, z̄)(λ) dλ / Σȳ`, exact for up to 4 piecewise-linear factors
/// (see the module docs). Errors for a factor that is not piecewise linear or for more factors.
pub fn continuous_xyz(observer: Observer, factors: &[&Spectrum]) -> Result<DVec3, InputError> {
    if factors.len() > 4 {
        return Err(InputError::msg("continuous_xyz is exact for at most 4 piecewise-linear factors"));
    }
    let mut xs: Vec<f64> = (0..N_1NM).map(Cmf::lambda).collect();
    for f in factors {
        if !breakpoints(f, &mut xs) {
            return Err(InputError::msg(format!("{f:?} is not piecewise linear")));
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let cmf = observer.cmf();
    // Gauss–Legendre 3 on [-1, 1]
    let g = (0.6f64).sqrt();
    let gl = [(-g, 5.0 / 9.0), (0.0, 8.0 / 9.0), (g, 5.0 / 9.0)];
    let mut acc = DVec3::ZERO;
    for w in xs.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        for (x, wt) in gl {
            let l = m + h * x;
            let v: f64 = factors.iter().map(|f| f.eval(l)).product();
            acc += cmf.at(l) * (v * wt * h);
        }
    }
    Ok(acc / cmf.y_sum)
}

/// The exact target for the same product: `Σ_{λ=360}^{830} Π factors(λ) c̄(λ) / Σȳ` (`grid:1`).
pub fn sum_1nm_xyz(observer: Observer, factors: &[&Spectrum]) -> DVec3 {
    crate::spectrum::observer::radiance_to_xyz(observer, |l| factors.iter().map(|f| f.eval(l)).product())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::{OutOfRange, Tabulated};

    #[test]
    fn nodes_include_both_ends() {
        assert_eq!(grid_nodes(1).len(), 471);
        assert_eq!(grid_nodes(5).len(), 95);
        let n20 = grid_nodes(20);
        assert_eq!(n20.len(), 25);
        assert_eq!(&n20[22..], &[800.0, 820.0, 830.0]);
        assert_eq!(*grid_nodes(10).last().unwrap(), 830.0);
    }

    #[test]
    fn grid1_is_the_1nm_sum_and_grids_are_exact_for_linear_spectra() {
        let obs = Observer::Cie1931_2;
        let light = crate::spectrum::data::illuminant_spectrum("D65").unwrap();
        let g1 = QuadratureRule::grid(1, obs, &light).unwrap();
        let cmf = obs.cmf();
        for (i, w) in g1.weights.iter().enumerate() {
            assert_eq!(*w, cmf.xyz[i] * (light.eval(Cmf::lambda(i)) / cmf.y_sum));
        }
        // a spectrum linear between the 20 nm nodes is integrated exactly by grid:20
        let nodes = grid_nodes(20);
        let vals: Vec<f64> = nodes.iter().map(|l| 1.0 + ((l - 360.0) / 37.0).sin()).collect();
        let s = Spectrum::tabulated(Tabulated::new(nodes, vals, OutOfRange::Clamp).unwrap());
        let exact = sum_1nm_xyz(obs, &[&s, &light]);
        for step in GRID_STEPS.iter().copied().filter(|s| 20 % s == 0) {
            let g = QuadratureRule::grid(step, obs, &light).unwrap().apply(|l| s.eval(l));
            assert!((g - exact).abs().max_element() < 1e-12 * exact.max_element(), "grid:{step}");
        }
        assert!(QuadratureRule::grid(0, obs, &light).is_err());
    }

    #[test]
    fn continuous_integral_of_a_constant_is_the_cmf_area() {
        // ∫ of the piecewise-linear CMF = trapezoid rule on the 1 nm rows
        let obs = Observer::Cie1931_2;
        let cmf = obs.cmf();
        let trap: DVec3 = cmf.xyz.iter().sum::<DVec3>() - 0.5 * (cmf.xyz[0] + cmf.xyz[N_1NM - 1]);
        let c = continuous_xyz(obs, &[&Spectrum::Constant(2.0)]).unwrap();
        assert!((c - 2.0 * trap / cmf.y_sum).abs().max_element() < 1e-13);
        assert!(
            continuous_xyz(obs, &[&Spectrum::Blackbody(crate::spectrum::Blackbody { kelvin: 5000.0 })])
                .is_err()
        );
    }
}
