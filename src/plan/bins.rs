//! Spectral bins for the spectral EXR output (`docs/output.md`, "Spectral EXR"): N equal bins
//! over `[lo, hi]` nm and what `auto` precomputes per bin.
//!
//! **What a bin holds.** Bin b covers `[lo + b·w, lo + (b+1)·w)` (the last one closed), w =
//! (hi − lo)/N ≥ 1 nm. Its value is the mean spectral radiance over the bin in W m⁻² sr⁻¹ nm⁻¹,
//! taken on the same 1 nm grid as the exact target (conventions §1): `L̄_b = Σ_{λ_i ∈ b} L(λ_i)
//! / n_b` over the n_b integer wavelengths λ_i of the bin. So the bins give back the exact XYZ
//! up to the in-bin covariance of L and the CMFs:
//! `XYZ = Σ_b L̄_b C_b / Σȳ + Σ_b Σ_{λ_i∈b} (L_i − L̄_b)(cmf_i − C_b/n_b) / Σȳ`,
//! with `C_b = Σ_{λ_i ∈ b} cmf(λ_i)` ([`BinGrid::cmf_sums`]).
//!
//! **What `auto` precomputes per bin** (per material term and light shape, like the XYZ plan):
//! * separable terms s(λ)·g: the N means of s·S_norm ([`BinTerm::Const`]);
//! * one-scalar terms f(x, λ) (conductor Fresnel): a table of the N means over x, with the XYZ
//!   tables' node placement and refinement ([`BinTable`]);
//! * λ-inside terms: the bin quadrature, the 1 nm nodes of each bin with weights S_norm/n_b
//!   (deterministic; one evaluation per 1 nm node per shading point, [`BinTerm::Rule`]);
//! * the ambient k_a·L_a per material, N means.

use std::sync::Arc;

use super::{Plan, TermHow};
use crate::brdf::{ScalarSpectral, SpectralFactor};
use crate::colour::Observer;
use crate::error::InputError;
use crate::scene::Scene;
use crate::spectrum::{LAMBDA_MAX, LAMBDA_MIN, N_1NM, Spectrum};

use super::precompute::Precompute;
use super::table::MAX_NODES;

/// N equal bins over `[lo, hi]` nm (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct BinGrid {
    /// Lower edge, nm.
    pub lo: f64,
    /// Upper edge, nm.
    pub hi: f64,
    /// Number of bins.
    pub n: usize,
    /// Per 1 nm node i (λ = 360 + i): its bin, if inside `[lo, hi]`.
    node_bin: Vec<Option<usize>>,
    /// Per bin: how many 1 nm nodes it holds.
    counts: Vec<usize>,
}

impl BinGrid {
    /// `n` bins over `[lo, hi]`: lo < hi inside the data range 360–830 nm and bins at least
    /// 1 nm wide (so each holds a 1 nm node). Errors name what is wrong.
    pub fn new(n: usize, lo: f64, hi: f64) -> Result<BinGrid, InputError> {
        if n == 0 {
            return Err(InputError::msg("--bins 0: at least one bin is needed"));
        }
        if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
            return Err(InputError::msg(format!("--range {lo}:{hi}: the lower end must be below the upper"))
                .with_hint("e.g. --range 380:780"));
        }
        if lo < LAMBDA_MIN || hi > LAMBDA_MAX {
            return Err(InputError::msg(format!(
                "--range {lo}:{hi} leaves the spectral data range {LAMBDA_MIN}–{LAMBDA_MAX} nm"
            )));
        }
        if (n as f64) > hi - lo {
            return Err(InputError::msg(format!(
                "--bins {n} over {lo}–{hi} nm makes bins narrower than the 1 nm grid of the exact target"
            ))
            .with_hint(format!("use at most {} bins", (hi - lo).floor() as usize)));
        }
        let w = (hi - lo) / n as f64;
        let mut node_bin = vec![None; N_1NM];
        let mut counts = vec![0usize; n];
        for (i, slot) in node_bin.iter_mut().enumerate() {
            let l = LAMBDA_MIN + i as f64;
            if l < lo || l > hi {
                continue;
            }
            let b = (((l - lo) / w).floor() as usize).min(n - 1);
            *slot = Some(b);
            counts[b] += 1;
        }
        debug_assert!(counts.iter().all(|&c| c > 0));
        Ok(BinGrid { lo, hi, n, node_bin, counts })
    }

    /// Parse `--range LO:HI` (nm).
    pub fn parse_range(s: &str) -> Result<(f64, f64), InputError> {
        let bad =
            || InputError::msg(format!("--range `{s}` is not LO:HI in nm")).with_hint("e.g. --range 360:830");
        let (a, b) = s.split_once(':').ok_or_else(bad)?;
        let lo: f64 = a.trim().parse().map_err(|_| bad())?;
        let hi: f64 = b.trim().parse().map_err(|_| bad())?;
        Ok((lo, hi))
    }

    /// Bin width, nm.
    pub fn width(&self) -> f64 {
        (self.hi - self.lo) / self.n as f64
    }

    /// Centre of bin `b`, nm: the wavelength its channel is named by.
    pub fn centre(&self, b: usize) -> f64 {
        self.lo + (b as f64 + 0.5) * self.width()
    }

    /// The bin of a wavelength (None outside `[lo, hi]`).
    #[inline]
    pub fn bin_of(&self, lambda: f64) -> Option<usize> {
        if !(self.lo..=self.hi).contains(&lambda) {
            return None;
        }
        Some((((lambda - self.lo) / self.width()).floor() as usize).min(self.n - 1))
    }

    /// Per 1 nm node (λ = 360 + i): its bin and weight 1/n_b, for nodes inside the range.
    pub fn nodes(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.node_bin.iter().enumerate().filter_map(|(i, b)| b.map(|b| (i, b, 1.0 / self.counts[b] as f64)))
    }

    /// The N bin means of `f(λ_i)` over the 1 nm nodes.
    pub fn means(&self, mut f: impl FnMut(f64) -> f64) -> Vec<f64> {
        let mut out = vec![0.0; self.n];
        for (i, b, w) in self.nodes() {
            out[b] += w * f(LAMBDA_MIN + i as f64);
        }
        out
    }

    /// `C_b = Σ_{λ_i ∈ b} cmf(λ_i)` per bin and Σȳ: `XYZ ≈ Σ_b L̄_b C_b / Σȳ`.
    pub fn cmf_sums(&self, observer: Observer) -> (Vec<[f64; 3]>, f64) {
        let cmf = observer.cmf();
        let mut c = vec![[0.0; 3]; self.n];
        for (i, b, _) in self.nodes() {
            let v = cmf.xyz[i];
            c[b][0] += v.x;
            c[b][1] += v.y;
            c[b][2] += v.z;
        }
        (c, cmf.y_sum)
    }

    /// XYZ of one pixel's bins (`Σ_b L̄_b C_b / Σȳ`).
    pub fn to_xyz(&self, bins: &[f64], sums: &(Vec<[f64; 3]>, f64)) -> [f64; 3] {
        let mut xyz = [0.0; 3];
        for (b, v) in bins.iter().enumerate() {
            for c in 0..3 {
                xyz[c] += v * sums.0[b][c];
            }
        }
        xyz.map(|v| v / sums.1)
    }

    /// The 1 nm nodes inside the range as f32 lanes, and per lane its bin.
    pub fn lanes(&self) -> (Vec<f32>, Vec<usize>) {
        self.nodes().map(|(i, b, _)| ((LAMBDA_MIN + i as f64) as f32, b)).unzip()
    }

    /// The Fichet et al. 2021 channel name of bin `b`: `S0.<centre>nm` with ',' as the decimal
    /// separator (a '.' is OpenEXR's layer separator), e.g. `S0.412,5nm`, `S0.550nm`.
    pub fn channel_name(&self, b: usize) -> String {
        let s = format!("{:.6}", self.centre(b));
        let s = s.trim_end_matches('0').trim_end_matches('.');
        format!("S0.{}nm", s.replace('.', ","))
    }
}

/// A table of the N bin means of `f(x, λ)·S_norm(λ)` over x (the [`super::table::XyzTable`]
/// parametrisation `x = x_fast + (x_slow − x_fast)·u²`, linear in u, doubled from 64 nodes until
/// every interval midpoint is within the tolerance in every bin).
#[derive(Clone, Debug)]
pub struct BinTable {
    x_fast: f64,
    x_slow: f64,
    n_bins: usize,
    /// Row-major: node × bin.
    values: Vec<f32>,
    /// Largest |Δ| at interval midpoints when built.
    pub max_midpoint_error: f64,
}

impl BinTable {
    /// Tabulate `f` against the light shape's 1 nm values `s_1nm`; returns the table and the
    /// number of evaluations of `f` it cost.
    pub fn build(f: &Arc<dyn ScalarSpectral>, s_1nm: &[f64], grid: &BinGrid, tol: f64) -> (BinTable, u64) {
        let (lo, hi) = f.domain();
        let fast = f.refine_toward();
        let slow = if fast == lo { hi } else { lo };
        let nodes: Vec<(usize, usize, f64)> = grid.nodes().collect();
        let mut evals = 0u64;
        let mut exact = |x: f64| -> Vec<f64> {
            evals += nodes.len() as u64;
            let mut out = vec![0.0; grid.n];
            for &(i, b, w) in &nodes {
                out[b] += w * f.eval(x, LAMBDA_MIN + i as f64) * s_1nm[i];
            }
            out
        };
        let x_of = |u: f64| fast + (slow - fast) * u * u;
        let mut n = 64usize;
        let mut rows: Vec<Vec<f64>> = (0..n).map(|i| exact(x_of(i as f64 / (n - 1) as f64))).collect();
        loop {
            let m = 2 * n - 1;
            let mids: Vec<Vec<f64>> =
                (0..n - 1).map(|i| exact(x_of((2 * i + 1) as f64 / (m - 1) as f64))).collect();
            let mut err = 0.0f64;
            for (i, mid) in mids.iter().enumerate() {
                for b in 0..grid.n {
                    err = err.max((mid[b] - 0.5 * (rows[i][b] + rows[i + 1][b])).abs());
                }
            }
            if err <= tol || m > MAX_NODES {
                let values = rows.iter().flat_map(|r| r.iter().map(|&v| v as f32)).collect();
                let t =
                    BinTable { x_fast: fast, x_slow: slow, n_bins: grid.n, values, max_midpoint_error: err };
                return (t, evals);
            }
            let mut next = Vec::with_capacity(m);
            for (i, mid) in mids.into_iter().enumerate() {
                next.push(std::mem::take(&mut rows[i]));
                next.push(mid);
            }
            next.push(std::mem::take(&mut rows[n - 1]));
            rows = next;
            n = m;
        }
    }

    /// Number of x nodes.
    pub fn len(&self) -> usize {
        self.values.len() / self.n_bins
    }

    /// Has the table no nodes?
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.values.len() * 4
    }

    /// Add `scale ×` the interpolated bin means at `x` (clamped to the domain) to `out`.
    #[inline]
    pub fn add_at(&self, x: f32, scale: f64, out: &mut [f64]) {
        let n = self.len();
        let t = ((x as f64 - self.x_fast) / (self.x_slow - self.x_fast)).clamp(0.0, 1.0);
        let u = t.sqrt() * (n - 1) as f64;
        let i = (u as usize).min(n - 2);
        let f = u - i as f64;
        let (a, b) = (&self.values[i * self.n_bins..], &self.values[(i + 1) * self.n_bins..]);
        for (k, o) in out.iter_mut().enumerate() {
            *o += scale * (a[k] as f64 + (b[k] as f64 - a[k] as f64) * f);
        }
    }
}

/// What one term needs per light shape, per bin.
#[derive(Clone, Debug)]
pub enum BinTerm {
    /// Separable: per shape the N means of s·S_norm.
    Const(Vec<Vec<f64>>),
    /// One scalar: per shape a [`BinTable`].
    Table(Vec<Arc<BinTable>>),
    /// λ inside: per shape the lane weights S_norm(λ_i)/n_b (lanes: [`BinGrid::lanes`]).
    Rule(Vec<Vec<f64>>),
}

/// Everything `auto` precomputes for the bins.
#[derive(Clone, Debug)]
pub struct BinPrecomputed {
    /// `terms[material][term]`.
    pub terms: Vec<Vec<BinTerm>>,
    /// Per material: the N means of k_a·L_a (None: no ambient).
    pub ambient: Vec<Option<Vec<f64>>>,
    /// The 1 nm lanes of the bin quadrature and each lane's bin.
    pub lanes: (Vec<f32>, Vec<usize>),
    /// What it cost (added to `precompute.*`).
    pub stats: Precompute,
}

impl BinPrecomputed {
    /// Build the per-bin data for `scene` under `plan`'s light shapes. Each material term is
    /// treated by what its model declares (the same split as `auto`'s XYZ plan).
    pub fn new(plan: &Plan, scene: &Scene, grid: &BinGrid) -> BinPrecomputed {
        let shapes: Vec<&[f64]> =
            plan.shapes.iter().map(|s| scene.lights[s.lights[0]].shape.values_1nm.as_slice()).collect();
        let mut st = Precompute::default();
        let per_shape = grid.n as u64 * 8;
        let nodes_in = grid.nodes().count() as u64;
        let mut terms = Vec::new();
        for brdf in &plan.brdfs {
            let mut mt = Vec::new();
            for term in brdf.terms() {
                mt.push(match &term.factor {
                    SpectralFactor::Spectrum(s) => {
                        st.tables += shapes.len() as u64;
                        st.bytes += per_shape * shapes.len() as u64;
                        st.per_wavelength_evaluations += nodes_in * shapes.len() as u64;
                        BinTerm::Const(shapes.iter().map(|v| bin_means(grid, s, v)).collect())
                    }
                    SpectralFactor::OfScalar(f) => BinTerm::Table(
                        shapes
                            .iter()
                            .map(|v| {
                                let (t, evals) = BinTable::build(f, v, grid, plan.table_tolerance);
                                st.tables += 1;
                                st.nodes += t.len() as u64;
                                st.bytes += t.bytes() as u64;
                                st.per_wavelength_evaluations += evals;
                                Arc::new(t)
                            })
                            .collect(),
                    ),
                    SpectralFactor::LambdaInside => {
                        st.tables += shapes.len() as u64;
                        st.nodes += nodes_in * shapes.len() as u64;
                        st.bytes += nodes_in * 8 * shapes.len() as u64;
                        BinTerm::Rule(
                            shapes.iter().map(|v| grid.nodes().map(|(i, _, w)| v[i] * w).collect()).collect(),
                        )
                    }
                });
            }
            terms.push(mt);
        }
        let mut ambient = Vec::new();
        for (mi, m) in scene.materials.iter().enumerate() {
            ambient.push(match (&scene.ambient, m.ambient_coefficient(plan.brdfs[mi].as_ref())) {
                (Some(a), Some(ka)) if plan.materials[mi].ambient => {
                    st.tables += 1;
                    st.bytes += per_shape;
                    st.per_wavelength_evaluations += nodes_in;
                    Some(grid.means(|l| ka.eval(l) * a.radiance.eval(l)))
                }
                _ => None,
            });
        }
        BinPrecomputed { terms, ambient, lanes: grid.lanes(), stats: st }
    }
}

/// The N bin means of `s(λ)·S(λ)` (S given on the 1 nm grid).
fn bin_means(grid: &BinGrid, s: &Spectrum, shape_1nm: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; grid.n];
    for (i, b, w) in grid.nodes() {
        out[b] += w * s.eval(LAMBDA_MIN + i as f64) * shape_1nm[i];
    }
    out
}

/// What `prism plan --spectral-exr` prints: the bins, what is precomputed per bin for each
/// term (by how the model declares it) and the memory of the tables and the film.
pub fn describe(plan: &Plan, scene: &Scene, grid: &BinGrid) -> String {
    let mut s = format!(
        "spectral EXR: {} bins of {:.4} nm over {}–{} nm (bin value: mean radiance over the bin's 1 nm nodes, W m^-2 sr^-1 nm^-1)\n",
        grid.n,
        grid.width(),
        grid.lo,
        grid.hi
    );
    let deterministic = !plan.mode.is_monte_carlo();
    if deterministic {
        let pre = BinPrecomputed::new(plan, scene, grid);
        for (mi, mp) in plan.materials.iter().enumerate() {
            for (ti, tp) in mp.terms.iter().enumerate() {
                let what = match &pre.terms[mi][ti] {
                    BinTerm::Const(_) => format!("{} means per light shape", grid.n),
                    BinTerm::Table(t) => format!(
                        "bin table, {} nodes × {} bins per light shape",
                        t.first().map_or(0, |t| t.len()),
                        grid.n
                    ),
                    BinTerm::Rule(_) => {
                        format!("bin quadrature, {} 1 nm nodes per evaluation", pre.lanes.0.len())
                    }
                };
                let xyz = if tp.how == TermHow::PerWavelength { " (XYZ path: per λ)" } else { "" };
                s += &format!("  {} / {} [{}]: {what}{xyz}\n", mp.name, tp.name, tp.factor);
            }
        }
        s += &format!(
            "  precompute: {} tables, {} nodes, {} bytes, {} per-λ evaluations\n",
            pre.stats.tables, pre.stats.nodes, pre.stats.bytes, pre.stats.per_wavelength_evaluations
        );
    } else {
        s += "  Monte Carlo mode: each sampled wavelength is splatted into its bin, L/(N·p(λ)·w); nothing precomputed\n";
    }
    let px = scene.camera.width as u64 * scene.camera.height as u64;
    s += &format!(
        "  film: {} bytes ({} px × {} bins × 8 B, f64), written as f32\n",
        px * grid.n as u64 * 8,
        px,
        grid.n
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_partition_the_1nm_nodes() {
        let g = BinGrid::new(95, 360.0, 830.0).unwrap();
        assert_eq!(g.nodes().count(), N_1NM);
        let per_bin: Vec<f64> = (0..g.n).map(|b| g.nodes().filter(|n| n.1 == b).map(|n| n.2).sum()).collect();
        assert!(per_bin.iter().all(|w| (w - 1.0).abs() < 1e-12), "{per_bin:?}");
        assert_eq!(g.bin_of(830.0), Some(94));
        assert_eq!(g.bin_of(359.9), None);
        assert_eq!(BinGrid::new(10, 400.0, 500.0).unwrap().channel_name(0), "S0.405nm");
        assert_eq!(BinGrid::new(4, 400.0, 410.0).unwrap().channel_name(0), "S0.401,25nm");
    }

    #[test]
    fn bad_grids_are_refused() {
        assert!(BinGrid::new(0, 360.0, 830.0).is_err());
        assert!(BinGrid::new(10, 500.0, 400.0).is_err());
        assert!(BinGrid::new(10, 300.0, 830.0).is_err());
        assert!(BinGrid::new(471, 360.0, 830.0).is_err());
        assert!(BinGrid::new(470, 360.0, 830.0).is_ok());
        assert!(BinGrid::parse_range("400-500").is_err());
    }
}
