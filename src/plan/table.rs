//! Tables of XYZ(x) for a spectral factor of one scalar, e.g. conductor Fresnel F(cosθ_d, λ):
//!
//! `T(x) = Σ_λ f(x, λ) S_norm(λ) cmf(λ) / Σȳ` (the 1 nm sum, f64), tabulated at nodes uniform in
//! `u` with `x = x_fast + (x_slow − x_fast)·u²`, so nodes crowd toward the end where `f` varies
//! fastest (grazing incidence for a Fresnel factor). Linear interpolation in `u`. The node count
//! doubles from 64 until the error at every interval midpoint is below the target
//! (default `|ΔXYZ| ≤ 1e-5 · Y_light`, Y_light = 1 for a unit-luminance light shape).

use std::sync::Arc;

use glam::DVec3;
use rayon::prelude::*;

use crate::brdf::ScalarSpectral;
use crate::colour::Observer;
use crate::spectrum::N_1NM;

/// Largest table the planner builds (2¹⁶ nodes).
pub const MAX_NODES: usize = 1 << 16;

/// A tabulated XYZ(x).
#[derive(Clone, Debug)]
pub struct XyzTable {
    /// `x` at u = 0 (where nodes are densest).
    x_fast: f64,
    /// `x` at u = 1.
    x_slow: f64,
    /// XYZ at u_i = i/(n−1), f32 (what the renderer reads).
    values: Vec<[f32; 3]>,
    /// Largest |ΔXYZ| found at interval midpoints when the table was built.
    pub max_midpoint_error: f64,
}

impl XyzTable {
    /// Tabulate `f` against the light shape values `s_1nm` (471 values of S_norm at 360..=830).
    /// Returns the table and the number of f64 evaluations of `f` it cost.
    pub fn build(
        f: &Arc<dyn ScalarSpectral>,
        s_1nm: &[f64],
        observer: Observer,
        tol: f64,
    ) -> (XyzTable, u64) {
        let (mut tables, evals) = XyzTable::build_for_shapes(f, &[s_1nm], observer, tol);
        (tables.remove(0), evals)
    }

    /// [`XyzTable::build`] for several light shapes at once: every shape's table has the nodes
    /// of the same dyadic sequence, so `f(x, λ)` is evaluated once per node (471 values) and
    /// weighted by each shape still refining; a shape stops where its own midpoint error meets
    /// `tol`. Each table has the bits [`XyzTable::build`] gives it alone; the count returned is
    /// of the evaluations of `f` made (one per node and nanometre, whatever the shape count).
    pub fn build_for_shapes(
        f: &Arc<dyn ScalarSpectral>,
        shapes: &[&[f64]],
        observer: Observer,
        tol: f64,
    ) -> (Vec<XyzTable>, u64) {
        if shapes.is_empty() {
            return (Vec::new(), 0);
        }
        let (lo, hi) = f.domain();
        let fast = f.refine_toward();
        let slow = if fast == lo { hi } else { lo };
        let cmf = observer.cmf();
        // the weights S·cmf/Σȳ of every 1 nm wavelength, per shape
        let w: Vec<Vec<DVec3>> =
            shapes.iter().map(|s| (0..N_1NM).map(|i| cmf.xyz[i] * (s[i] / cmf.y_sum)).collect()).collect();
        // Each node's 1 nm sums are independent of the others, so a batch of nodes is shared out
        // over the current rayon pool (the render's, when the plan is built inside it); every
        // node is the same f64 sum whichever thread computes it, so the tables have the same bits.
        let exact_all = |xs: Vec<f64>, active: &[usize]| -> Vec<Vec<DVec3>> {
            xs.into_par_iter()
                .with_min_len(8)
                .map_init(
                    || vec![0.0; N_1NM],
                    |values, x| {
                        f.eval_1nm(x, values);
                        active
                            .iter()
                            .map(|&s| {
                                let mut acc = DVec3::ZERO;
                                for (wi, v) in w[s].iter().zip(values.iter()) {
                                    acc += *wi * *v;
                                }
                                acc
                            })
                            .collect()
                    },
                )
                .collect()
        };
        let x_of = |u: f64| fast + (slow - fast) * u * u;
        let mut n = 64usize;
        let mut active: Vec<usize> = (0..shapes.len()).collect();
        let first = exact_all((0..n).map(|i| x_of(i as f64 / (n - 1) as f64)).collect(), &active);
        // nodes[s]: shape s's current nodes
        let mut nodes: Vec<Vec<DVec3>> =
            (0..shapes.len()).map(|s| first.iter().map(|v| v[s]).collect()).collect();
        let mut evals = (n * N_1NM) as u64;
        let mut done: Vec<Option<XyzTable>> = vec![None; shapes.len()];
        while !active.is_empty() {
            // midpoints of the current tables are the odd nodes of the doubled ones
            let m = 2 * n - 1;
            let mids =
                exact_all((0..n - 1).map(|i| x_of((2 * i + 1) as f64 / (m - 1) as f64)).collect(), &active);
            evals += ((n - 1) * N_1NM) as u64;
            let mut still = Vec::new();
            for (j, &s) in active.iter().enumerate() {
                let ns = &nodes[s];
                let err = mids
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v[j] - 0.5 * (ns[i] + ns[i + 1])).abs().max_element())
                    .fold(0.0, f64::max);
                if err <= tol || m > MAX_NODES {
                    let values = ns.iter().map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect();
                    done[s] = Some(XyzTable { x_fast: fast, x_slow: slow, values, max_midpoint_error: err });
                    continue;
                }
                let mut next = Vec::with_capacity(m);
                for i in 0..n - 1 {
                    next.push(ns[i]);
                    next.push(mids[i][j]);
                }
                next.push(ns[n - 1]);
                nodes[s] = next;
                still.push(s);
            }
            active = still;
            n = m;
        }
        (done.into_iter().map(|t| t.expect("every shape's table is finished")).collect(), evals)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Has the table no samples?
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.values.len() * 12
    }

    /// XYZ at `x` (clamped to the domain).
    #[inline]
    pub fn lookup(&self, x: f32) -> [f32; 3] {
        let t = ((x as f64 - self.x_fast) / (self.x_slow - self.x_fast)).clamp(0.0, 1.0);
        let u = t.sqrt() * (self.values.len() - 1) as f64;
        let i = (u as usize).min(self.values.len() - 2);
        let f = (u - i as f64) as f32;
        let (a, b) = (self.values[i], self.values[i + 1]);
        [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Edge;
    impl ScalarSpectral for Edge {
        fn describe(&self) -> String {
            "edge".into()
        }
        fn eval(&self, x: f64, l: f64) -> f64 {
            // Schlick-like: steep toward x = 0, λ-dependent F0
            let f0 = 0.3 + 0.5 * ((l - 360.0) / 470.0);
            f0 + (1.0 - f0) * (1.0 - x).powi(5)
        }
    }

    #[test]
    fn meets_its_tolerance_at_random_points() {
        let f: Arc<dyn ScalarSpectral> = Arc::new(Edge);
        let s = vec![1.0; N_1NM];
        let (t, evals) = XyzTable::build(&f, &s, Observer::Cie1931_2, 1e-5);
        assert!(evals > 0 && t.len() >= 64);
        let cmf = Observer::Cie1931_2.cmf();
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let x = (k as f64 * 0.618_033_988_75).fract();
            let mut want = DVec3::ZERO;
            for i in 0..N_1NM {
                want += cmf.xyz[i] * f.eval(x, 360.0 + i as f64) / cmf.y_sum;
            }
            let got = t.lookup(x as f32);
            worst = worst
                .max((DVec3::new(got[0] as f64, got[1] as f64, got[2] as f64) - want).abs().max_element());
        }
        assert!(worst <= 1e-5, "worst {worst:e} with {} nodes", t.len());
        assert_eq!(t.lookup(-1.0), t.lookup(0.0));
    }

    /// Shared nodes change no bit: each shape's table from one joint build equals its table
    /// built alone, and the joint build costs the evaluations of the longest single one.
    #[test]
    fn shapes_built_together_have_the_bits_of_each_built_alone() {
        let f: Arc<dyn ScalarSpectral> = Arc::new(Edge);
        // flat, a blue ramp, a red spike: different spectra, different refinement depths
        let flat = vec![1.0; N_1NM];
        let ramp: Vec<f64> = (0..N_1NM).map(|i| 2.0 - i as f64 / N_1NM as f64).collect();
        let spike: Vec<f64> = (0..N_1NM).map(|i| if (280..300).contains(&i) { 40.0 } else { 0.01 }).collect();
        let shapes: Vec<&[f64]> = vec![&flat, &ramp, &spike];
        for tol in [1e-3, 1e-5, 1e-7] {
            let (joint, evals) = XyzTable::build_for_shapes(&f, &shapes, Observer::Cie1931_2, tol);
            let mut most = 0;
            for (s, t) in shapes.iter().zip(&joint) {
                let (alone, e) = XyzTable::build(&f, s, Observer::Cie1931_2, tol);
                most = most.max(e);
                assert_eq!(alone.values, t.values, "tol {tol}");
                assert_eq!(alone.max_midpoint_error.to_bits(), t.max_midpoint_error.to_bits());
            }
            assert_eq!(evals, most, "tol {tol}");
        }
        assert!(XyzTable::build_for_shapes(&f, &[], Observer::Cie1931_2, 1e-5).0.is_empty());
    }
}
