//! `cargo bench --bench htsg_series`: cost of HTSG's directional-diffuse term per decade of g.
//!
//! * series only: ns per `ln_sum(g, a)` call and the terms it sums, for g = 10^d (d = −6..3) and
//!   a = τ²v_xy²/4 ∈ {0, 1, 10, 10², 10³, 10⁴} (a = 0 is the specular direction, large a far
//!   off it), production (outward from the peak to 1e-17) against a fixed 64 terms;
//! * full ρ_dd: ns per `Htsg::rho_dd` (one direction pair, one wavelength, f64) over 4096 random
//!   upper-hemisphere pairs with σ0 chosen so that g = 10^d at normal incidence (λ = 550 nm,
//!   τ = 3 µm, Al), and the mean series terms.
//!
//! Median of 7 timed passes after a warm-up, one thread.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

mod common;

use common::pairs;
use prism::brdf::conductor::ConductorFresnel;
use prism::brdf::htsg::{Htsg, series};
use prism::spectrum::Spectrum;
use prism::spectrum::metals::Library;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<F: FnMut() -> usize>(reps: usize, mut f: F) -> (f64, usize) {
    let mut runs = Vec::new();
    let mut terms = 0;
    for r in 0..8 {
        let t = Instant::now();
        let mut n = 0;
        for _ in 0..reps {
            n += f();
        }
        if r > 0 {
            runs.push(t.elapsed().as_secs_f64() * 1e9 / reps as f64);
        }
        terms = n / reps;
    }
    (median(runs), terms)
}

fn main() {
    println!("series ln_sum(g, a): ns per call / terms, production vs fixed 64 terms (median of 7)");
    print!("{:>8}", "g");
    for a in [0.0, 1.0, 10.0, 1e2, 1e3, 1e4] {
        print!(" {:>17}", format!("a={a:e}"));
    }
    println!(" {:>17}", "fixed-64 (a=0)");
    for d in -6..=3 {
        let g = 10f64.powi(d);
        print!("{:>8}", format!("1e{d}"));
        for a in [0.0, 1.0, 10.0, 1e2, 1e3, 1e4] {
            let (ns, terms) = time(20000, || series::ln_sum(black_box(g), black_box(a)).terms);
            print!(" {:>17}", format!("{ns:.0} ns / {terms}"));
        }
        let (ns, terms) = time(20000, || series::ln_sum_fixed(black_box(g), 0.0, 64).terms);
        println!(" {:>17}", format!("{ns:.0} ns / {terms}"));
    }
    println!();
    println!("full rho_dd (f64, one pair, one wavelength) over 4096 random pairs, Al, tau = 3 um, 550 nm");
    println!("{:>10} {:>10} {:>12} {:>12}", "g(0°)", "sigma0_um", "ns/eval", "mean terms");
    let lib = Library::new();
    let f = Arc::new(ConductorFresnel::new(lib.metal("Al").unwrap()));
    let p = pairs(4096);
    for d in -6..=3 {
        let g = 10f64.powi(d);
        let sigma0 = g.sqrt() * 0.55 / (4.0 * std::f64::consts::PI);
        let h = Htsg::new(sigma0, 3.0, Spectrum::Constant(0.0), f.clone());
        let mut i = 0;
        let (ns, terms) = time(p.len(), || {
            let (wi, wo) = p[i % p.len()];
            i += 1;
            let (v, t) = h.rho_dd(black_box(wi), black_box(wo), 550.0);
            black_box(v);
            t
        });
        println!("{:>10} {:>10.5} {:>12.0} {:>12}", format!("1e{d}"), sigma0, ns, terms);
    }
}
