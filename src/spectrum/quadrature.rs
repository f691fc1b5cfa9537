//! Deterministic spectral integration rules: K nodes with XYZ weights precomputed against
//! CMF × light SPD on the discrete 1 nm measure.
//!
//! A [`QuadratureRule`] approximates the exact target (conventions §1)
//!
//! ```text
//! Σ_k weights[k] · f(nodes[k])  ≈  Σ_{λ=360}^{830} f(λ) S(λ) (x̄, ȳ, z̄)(λ) / Σȳ
//! ```
//!
//! for a light SPD `S` (pass `Spectrum::Constant(1.0)` for plain radiance). Two families:
//!
//! * **Gauss rules** ([`QuadratureRule::build`]): the nodes are *shared* by x̄, ȳ and z̄. They are
//!   the K Gauss nodes of the summed measure `μ = Σ_c μ_c`, `μ_c(λ_i) = S(λ_i) c̄(λ_i)/Σȳ` on the
//!   471 points λ_i = 360..830. The Jacobi matrix of μ comes from Lanczos on `diag(t_i)`
//!   (t = (λ − 595)/235 ∈ [−1, 1]) started at `√μ`, with full reorthogonalisation, all in f64;
//!   Golub–Welsch (symmetric tridiagonal QL) gives nodes and eigenvectors. Per-channel weights
//!   are `w_{k,c} = ∫ ℓ_k dμ_c` for the Lagrange basis ℓ_k of the nodes, computed from modified
//!   moments in the *orthonormal basis of μ* (never monomials):
//!   `ℓ_k = W_k Σ_{j<K} p_j(x_k) p_j`, so `w_{k,c} = √μ₀ v_k[0] Σ_j v_k[j] m_{j,c}` with
//!   `m_{j,c} = Σ_i μ_c(λ_i) p_j(t_i)` and v_k the normalised eigenvectors. Consequences:
//!   `Σ_c w_{k,c} = W_k` (the Gauss weights), so x̄ + ȳ + z̄ is integrated exactly to degree 2K − 1,
//!   and each channel exactly to degree K − 1 (the rule interpolates f at the nodes). Sharing the
//!   nodes costs K evaluations instead of 3K for per-channel Gauss rules.
//! * **Fixed grids** ([`QuadratureRule::grid`], `src/spectrum/grid.rs`): the 1 nm sum of the
//!   piecewise-linear interpolant through Δ-spaced nodes.

use glam::DVec3;

use super::{LAMBDA_MIN, N_1NM, SampledWavelengths, Spectrum};
use crate::error::InputError;
use crate::spectrum::observer::{Cmf, Observer};

/// Centre of the normalised variable t = (λ − T_CENTER)/T_HALF, nm.
pub const T_CENTER: f64 = 595.0;
/// Half-width of the normalised variable, nm.
pub const T_HALF: f64 = 235.0;

/// Which family a rule belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RuleKind {
    /// K shared Gauss nodes of (x̄+ȳ+z̄)·S (`quadrature:K`).
    Gauss(usize),
    /// Piecewise-linear interpolation through nodes every Δ nm (`grid:Δ`).
    Grid(u32),
}

impl std::fmt::Display for RuleKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RuleKind::Gauss(k) => write!(f, "quadrature:{k}"),
            RuleKind::Grid(d) => write!(f, "grid:{d}"),
        }
    }
}

/// A deterministic rule: nodes (nm, ascending) and one XYZ weight per node.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadratureRule {
    /// Wavelengths, nm, strictly increasing, inside 360–830.
    pub nodes: Vec<f64>,
    /// XYZ weight of each node (render convention: divided by Σȳ; the light SPD folded in).
    pub weights: Vec<DVec3>,
    /// How the rule was built.
    pub kind: RuleKind,
}

/// The per-channel measure `S(λ_i)·cmf(λ_i)/Σȳ` on the 1 nm grid, after checking the light.
pub(crate) fn channel_measure(observer: Observer, light: &Spectrum) -> Result<Vec<DVec3>, InputError> {
    let cmf = observer.cmf();
    let mut out = Vec::with_capacity(N_1NM);
    for (i, c) in cmf.xyz.iter().enumerate() {
        let l = Cmf::lambda(i);
        let s = light.eval(l);
        if !s.is_finite() || s < 0.0 {
            return Err(InputError::msg(format!("the light spectrum is {s} at {l} nm"))
                .with_hint("a light SPD must be finite and non-negative over 360-830 nm"));
        }
        out.push(*c * (s / cmf.y_sum));
    }
    Ok(out)
}

impl QuadratureRule {
    /// The K-node Gauss rule against `observer` × `light` (see the module docs).
    ///
    /// Errors when `k` is 0, larger than the number of 1 nm points where `(x̄+ȳ+z̄)·S > 0`, or
    /// when the light is negative or not finite somewhere in 360–830 nm.
    pub fn build(k: usize, observer: Observer, light: &Spectrum) -> Result<QuadratureRule, InputError> {
        let mu_c = channel_measure(observer, light)?;
        let mu: Vec<f64> = mu_c.iter().map(|c| c.x + c.y + c.z).collect();
        let support = mu.iter().filter(|&&m| m > 0.0).count();
        if k == 0 || k > support {
            return Err(InputError::msg(format!(
                "quadrature:{k} needs 1 to {support} nodes for this light (its support on the 1 nm grid)"
            )));
        }
        let t: Vec<f64> = (0..N_1NM).map(|i| (Cmf::lambda(i) - T_CENTER) / T_HALF).collect();
        let (alpha, beta) = lanczos(&t, &mu, k).ok_or_else(|| {
            InputError::msg(format!("quadrature:{k}: the measure has fewer than {k} independent points"))
        })?;
        let mu0: f64 = mu.iter().sum();
        let (x, v) = tridiagonal_eigen(&alpha, &beta[..k - 1]);
        // modified moments m_{j,c} = Σ_i μ_c(λ_i) p_j(t_i), p_j orthonormal for μ (recurrence)
        let mut moments = vec![DVec3::ZERO; k];
        for i in 0..N_1NM {
            if mu_c[i] == DVec3::ZERO {
                continue;
            }
            let mut p_prev = 0.0;
            let mut p = 1.0 / mu0.sqrt();
            for j in 0..k {
                moments[j] += mu_c[i] * p;
                if j + 1 < k {
                    let b_prev = if j > 0 { beta[j - 1] } else { 0.0 };
                    let next = ((t[i] - alpha[j]) * p - b_prev * p_prev) / beta[j];
                    p_prev = p;
                    p = next;
                }
            }
        }
        let mut rows: Vec<(f64, DVec3)> = (0..k)
            .map(|m| {
                let mut w = DVec3::ZERO;
                for j in 0..k {
                    w += moments[j] * v[m][j];
                }
                (T_CENTER + T_HALF * x[m], w * (mu0.sqrt() * v[m][0]))
            })
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(QuadratureRule {
            nodes: rows.iter().map(|r| r.0).collect(),
            weights: rows.iter().map(|r| r.1).collect(),
            kind: RuleKind::Gauss(k),
        })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Has the rule no nodes?
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// `Σ_k weights[k] f(nodes[k])` (f64).
    pub fn apply(&self, mut f: impl FnMut(f64) -> f64) -> DVec3 {
        let mut acc = DVec3::ZERO;
        for (l, w) in self.nodes.iter().zip(&self.weights) {
            acc += *w * f(*l);
        }
        acc
    }

    /// The nodes packed N to a ray: each chunk's wavelengths and weights. Lanes past the last
    /// node repeat the last node with weight 0 and pdf 0. `pdf` is 1 on real lanes (the weights
    /// carry the integration; use `Σ_j weights[j] · value_j`).
    pub fn chunks<const N: usize>(&self) -> Vec<(SampledWavelengths<N>, [DVec3; N])> {
        let last = *self.nodes.last().unwrap_or(&LAMBDA_MIN);
        self.nodes
            .chunks(N)
            .zip(self.weights.chunks(N))
            .map(|(l, w)| {
                let mut lambda = [last as f32; N];
                let mut pdf = [0.0f32; N];
                let mut ws = [DVec3::ZERO; N];
                for j in 0..l.len() {
                    lambda[j] = l[j] as f32;
                    pdf[j] = 1.0;
                    ws[j] = w[j];
                }
                (SampledWavelengths::new(lambda, pdf), ws)
            })
            .collect()
    }

    /// Highest polynomial degree (in λ) integrated exactly by every channel: K − 1 for a Gauss
    /// rule (2K − 1 for x̄ + ȳ + z̄, see [`Self::sum_degree`]); 1 for a grid (linear between nodes).
    pub fn channel_degree(&self) -> usize {
        match self.kind {
            RuleKind::Gauss(k) => k - 1,
            RuleKind::Grid(_) => 1,
        }
    }

    /// Highest degree integrated exactly against the summed measure (x̄+ȳ+z̄)·S.
    pub fn sum_degree(&self) -> usize {
        match self.kind {
            RuleKind::Gauss(k) => 2 * k - 1,
            RuleKind::Grid(_) => 1,
        }
    }
}

/// Lanczos on `diag(t)` from `√w/‖√w‖` with full reorthogonalisation: the first `k` recurrence
/// coefficients (α_0..α_{k−1}, β_0..β_{k−1}) of the polynomials orthonormal for `Σ_i w_i δ(t − t_i)`,
/// `β_j p_{j+1} = (t − α_j) p_j − β_{j−1} p_{j−1}`. `None` when the measure runs out of points.
fn lanczos(t: &[f64], w: &[f64], k: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = t.len();
    let norm = w.iter().sum::<f64>().sqrt();
    let mut q: Vec<Vec<f64>> = vec![w.iter().map(|x| x.sqrt() / norm).collect()];
    let mut alpha = Vec::with_capacity(k);
    let mut beta = Vec::with_capacity(k);
    for j in 0..k {
        let mut v: Vec<f64> = (0..n).map(|i| t[i] * q[j][i]).collect();
        let a: f64 = (0..n).map(|i| q[j][i] * v[i]).sum();
        alpha.push(a);
        // full reorthogonalisation, twice ("twice is enough")
        for _ in 0..2 {
            for qi in &q {
                let d: f64 = (0..n).map(|i| qi[i] * v[i]).sum();
                for i in 0..n {
                    v[i] -= d * qi[i];
                }
            }
        }
        let b = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        beta.push(b);
        if j + 1 < k {
            if !(b > 1e-13) {
                return None;
            }
            q.push(v.iter().map(|x| x / b).collect());
        }
    }
    Some((alpha, beta))
}

/// Eigen-decomposition of the symmetric tridiagonal matrix with diagonal `d` and off-diagonal
/// `e` (len d − 1) by implicit QL with Wilkinson shifts. Returns eigenvalues and, for each, its
/// normalised eigenvector (`vecs[m][j]`, component j of eigenvector m).
pub(crate) fn tridiagonal_eigen(d: &[f64], e: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = d.len();
    let mut d = d.to_vec();
    let mut e: Vec<f64> = e.iter().copied().chain(std::iter::once(0.0)).collect();
    // z[i][m]: row i of the accumulated rotations (columns are eigenvectors)
    let mut z: Vec<Vec<f64>> =
        (0..n).map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect()).collect();
    for l in 0..n {
        let mut iter = 0;
        loop {
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iter += 1;
            if iter > 60 {
                break;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = g.hypot(1.0);
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut i = m;
            let mut underflow = false;
            while i > l {
                i -= 1;
                let f = s * e[i];
                let b = c * e[i];
                r = f.hypot(g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    underflow = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
                for row in z.iter_mut() {
                    let fz = row[i + 1];
                    row[i + 1] = s * row[i] + c * fz;
                    row[i] = c * row[i] - s * fz;
                }
            }
            if underflow {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    let vecs = (0..n).map(|m| (0..n).map(|j| z[j][m]).collect()).collect();
    (d, vecs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_a_small_tridiagonal_matrix() {
        // [[2,1,0],[1,2,1],[0,1,2]]: eigenvalues 2 − √2, 2, 2 + √2
        let (mut x, v) = tridiagonal_eigen(&[2.0, 2.0, 2.0], &[1.0, 1.0]);
        for (m, vec) in v.iter().enumerate() {
            let av = [2.0 * vec[0] + vec[1], vec[0] + 2.0 * vec[1] + vec[2], vec[1] + 2.0 * vec[2]];
            for j in 0..3 {
                assert!((av[j] - x[m] * vec[j]).abs() < 1e-14);
            }
            assert!((vec.iter().map(|a| a * a).sum::<f64>() - 1.0).abs() < 1e-14);
        }
        x.sort_by(f64::total_cmp);
        let r = 2f64.sqrt();
        assert!(
            (x[0] - (2.0 - r)).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14 && (x[2] - 2.0 - r).abs() < 1e-14
        );
    }

    #[test]
    fn gauss_weights_sum_to_the_measure_and_one_node_is_the_mean() {
        let e = Spectrum::Constant(1.0);
        let r = QuadratureRule::build(1, Observer::Cie1931_2, &e).unwrap();
        let mu = channel_measure(Observer::Cie1931_2, &e).unwrap();
        let total: DVec3 = mu.iter().copied().sum();
        assert!((r.weights[0] - total).abs().max_element() < 1e-14);
        let mean: f64 = mu.iter().enumerate().map(|(i, c)| Cmf::lambda(i) * (c.x + c.y + c.z)).sum::<f64>()
            / (total.x + total.y + total.z);
        assert!((r.nodes[0] - mean).abs() < 1e-10, "{} vs {mean}", r.nodes[0]);
        assert_eq!(r.kind.to_string(), "quadrature:1");
    }

    #[test]
    fn rejects_bad_node_counts_and_lights() {
        let e = Spectrum::Constant(1.0);
        assert!(QuadratureRule::build(0, Observer::Cie1931_2, &e).is_err());
        assert!(QuadratureRule::build(472, Observer::Cie1931_2, &e).is_err());
        let neg = Spectrum::Constant(-1.0);
        let err = QuadratureRule::build(4, Observer::Cie1931_2, &neg).unwrap_err();
        assert!(err.to_string().contains("non-negative"), "{err}");
    }

    #[test]
    fn chunks_pad_with_zero_weight() {
        let r = QuadratureRule::build(5, Observer::Cie1931_2, &Spectrum::Constant(1.0)).unwrap();
        let c = r.chunks::<4>();
        assert_eq!(c.len(), 2);
        assert_eq!(c[1].0.pdf, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(c[1].1[1], DVec3::ZERO);
        assert_eq!(c[1].0.lambda[0], r.nodes[4] as f32);
    }
}
