//! The shared harness of the per-model BRDF tests (`tests/brdf/README.md`).
//!
//! A model's unit (`tests/brdf/models/<model>.rs`) states one [`Row`]: how its parameters are
//! drawn (random within the declared ranges, plus fixed extreme regimes), which claims the model
//! must make, the accuracy of each check, its independent oracle and at least one limit. Its
//! `model_tests!()` line expands the row into named tests, so `cargo test --test brdf_models
//! blinn` runs Blinn's checks and a failure names its model:
//! * `finite`: finite and ≥ 0, and 0 below either horizon, over ≥ 10⁵ direction pairs (random,
//!   grazing down to cosθ = 10⁻³⁸, near-mirror down to 10⁻⁵ rad, mirror, normal, retro);
//! * `reciprocity`: to `recip_tol` relative where `is_reciprocal()` (and the row's claim holds);
//! * `albedo`: directional albedo ≤ 1 + (integrator error estimate) + `albedo_slack` where
//!   `claims_energy_conservation()`, at θ_i = 0…89.9° with `brdf::albedo` (lobe-centred adaptive
//!   Gauss–Kronrod, relative target 10⁻⁴; the estimate must be below the row's
//!   `albedo_accuracy`; the integrator is proven in `albedo_integrator_on_known_lobes`);
//! * `terms`: the term-decomposition identity `eval_from_terms` = `eval_lanes` to `terms_tol`;
//! * `lanes`: `term_weights_lanes` gives every pair the bits of `term_weights`, in packets of 1 to
//!   8 pairs, and leaves the lanes past a packet untouched;
//! * `limits`: the row's named limits, each reported by name;
//! * `oracle`: the fixture of a separately written Python f64 implementation
//!   (`tools/oracles/*.py`), or the other test file that validates the model.
//!
//! Release builds run the full sample; debug builds a tenth of it.
#![allow(dead_code)]

use std::sync::Arc;

use glam::Vec3;
use prism::brdf::albedo::{Estimate, Options, directional_albedo};
use prism::brdf::{Brdf, ParamValue, lookup};
use prism::spectrum::metals::Library;
use prism::spectrum::{OutOfRange, Spectrum, Tabulated};

pub use crate::common::{Rng, dir, perturb};

pub const FULL: bool = !cfg!(debug_assertions);

/// How one parameter is drawn.
#[derive(Clone, Copy, Debug)]
pub enum Draw {
    Uniform(f64, f64),
    LogUniform(f64, f64),
    /// A random piecewise-linear spectrum over 360–830 nm (5 knots) with values in [lo, hi].
    Spectrum(f64, f64),
    /// One of these names.
    Choice(&'static [&'static str]),
    Fixed(f64),
    Text(&'static str),
    Bool,
    /// A measured metal by id (conventions §7), through the metal library.
    Metal(&'static [&'static str]),
}

/// A fixed parameter value of an extreme regime.
#[derive(Clone, Copy, Debug)]
pub enum Val {
    F(f64),
    T(&'static str),
}

/// What the model must claim for every drawn instance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Claim {
    Always,
    Never,
    /// Depends on the parameters (the check runs where claimed; some draws must claim).
    Depends,
}

/// The independent oracle of a row.
#[derive(Clone, Copy, Debug)]
pub enum Oracle {
    /// `tests/fixtures/brdf/<file>` written by `tools/oracles/*.py`, compared to `rel_tol`.
    Fixture { file: &'static str, rel_tol: f64 },
    /// Validated in another test file (path relative to the crate root).
    TestFile(&'static str),
}

pub type Family = &'static [(&'static str, Draw)];

/// A named limit check.
pub type Limit = (&'static str, fn() -> Result<(), String>);

pub struct Row {
    pub id: &'static str,
    /// Parameter families; each is drawn `DRAWS` times.
    pub families: &'static [Family],
    /// Fixed extreme regimes.
    pub extremes: &'static [&'static [(&'static str, Val)]],
    pub reciprocal: Claim,
    pub conserves: Claim,
    /// Reciprocity: |f(a,b) − f(b,a)| ≤ tol · max.
    pub recip_tol: f64,
    /// Term identity: |Σ terms − eval| ≤ tol · |eval|.
    pub terms_tol: f64,
    /// Allowed excess of the albedo over 1, on top of the integrator's error estimate.
    pub albedo_slack: f64,
    /// Stated accuracy of the albedo: the integrator's error estimate must be below it.
    pub albedo_accuracy: f64,
    pub oracle: Oracle,
    /// Named limits; at least one.
    pub limits: &'static [Limit],
}

pub fn spectrum_draw(rng: &mut Rng, lo: f64, hi: f64) -> Spectrum {
    let lambda = vec![360.0, 480.0, 590.0, 700.0, 830.0];
    let v = lambda.iter().map(|_| rng.range(lo, hi)).collect();
    Spectrum::tabulated(Tabulated::new(lambda, v, OutOfRange::Clamp).unwrap())
}

/// Every instance of a row: `n` draws of each family, then the extremes. Each comes with a
/// description for failure messages.
pub fn instances(r: &Row, n: usize, seed: u64) -> Vec<(String, Arc<dyn Brdf>)> {
    let info = lookup(r.id).unwrap();
    let mut rng = Rng::new(seed);
    let mut sets: Vec<Vec<(String, ParamValue)>> = Vec::new();
    for fam in r.families {
        for _ in 0..n {
            sets.push(
                fam.iter()
                    .map(|(k, d)| {
                        let v = match *d {
                            Draw::Uniform(a, b) => ParamValue::Float(rng.range(a, b)),
                            Draw::LogUniform(a, b) => ParamValue::Float(rng.log_range(a, b)),
                            Draw::Spectrum(a, b) => ParamValue::Spectrum(spectrum_draw(&mut rng, a, b)),
                            Draw::Choice(c) => ParamValue::Text(c[rng.below(c.len())].to_string()),
                            Draw::Fixed(x) => ParamValue::Float(x),
                            Draw::Text(t) => ParamValue::Text(t.to_string()),
                            Draw::Bool => ParamValue::Bool(rng.f64() < 0.5),
                            Draw::Metal(ids) => ParamValue::Metal(
                                Library::new().metal(ids[rng.below(ids.len())]).expect("bundled metal"),
                            ),
                        };
                        (k.to_string(), v)
                    })
                    .collect(),
            );
        }
    }
    for ex in r.extremes {
        sets.push(
            ex.iter()
                .map(|(k, v)| {
                    let pv = match *v {
                        Val::F(x) => ParamValue::Float(x),
                        Val::T(t) => ParamValue::Text(t.to_string()),
                    };
                    (k.to_string(), pv)
                })
                .collect(),
        );
    }
    sets.into_iter()
        .map(|s| {
            let desc = format!("{} {:?}", r.id, s);
            // a draw outside the declared ranges is a bug in the table, not in the model
            let b = info.instantiate(s).unwrap_or_else(|e| panic!("{desc}: {e}"));
            (desc, b)
        })
        .collect()
}

/// Direction pairs: random sphere (incl. below the horizon), hemisphere, grazing, near-mirror,
/// mirror, normal and retro-reflection.
pub fn pairs(rng: &mut Rng, n: usize) -> Vec<(Vec3, Vec3)> {
    let mut v = Vec::with_capacity(n);
    while v.len() < n {
        let k = v.len() % 8;
        let pair = match k {
            0 => (rng.sphere(), rng.sphere()),
            1 | 2 => (rng.hemisphere(), rng.hemisphere()),
            3 => {
                let c = [1e-7, 1e-20, 1e-30, 1e-38][rng.below(4)];
                (dir(c, rng.range(0.0, 6.3)), if rng.f64() < 0.5 { rng.hemisphere() } else { dir(c, 3.0) })
            }
            4 | 5 => {
                let wi = rng.hemisphere();
                let m = Vec3::new(-wi.x, -wi.y, wi.z);
                (wi, perturb(m, rng.log_range(1e-5, 0.1), rng))
            }
            6 => {
                let wi = rng.hemisphere();
                (wi, Vec3::new(-wi.x, -wi.y, wi.z))
            }
            _ => {
                let wi = rng.hemisphere();
                [(wi, wi), (Vec3::Z, Vec3::Z), (Vec3::Z, wi)][rng.below(3)]
            }
        };
        v.push(pair);
    }
    v
}

pub fn lambdas(rng: &mut Rng) -> [f32; 8] {
    std::array::from_fn(|_| rng.range(300.0, 900.0) as f32)
}

/// Expands the `ROW` of the calling unit into its named tests.
macro_rules! model_tests {
    () => {
        #[test]
        fn finite() {
            $crate::harness::finite_nonnegative_and_one_sided(&ROW);
        }
        #[test]
        fn reciprocity() {
            $crate::harness::reciprocity_where_claimed(&ROW);
        }
        #[test]
        fn terms() {
            $crate::harness::term_decomposition_identity(&ROW);
        }
        #[test]
        fn lanes() {
            $crate::harness::term_weights_lanes_bits(&ROW);
        }
        #[test]
        fn albedo() {
            $crate::harness::energy_conservation_where_claimed(&ROW);
        }
        #[test]
        fn limits() {
            $crate::harness::limits(&ROW);
        }
        #[test]
        fn oracle() {
            $crate::harness::oracle(&ROW);
        }
    };
}

pub fn finite_nonnegative_and_one_sided(r: &Row) {
    let inst = instances(r, if FULL { 12 } else { 2 }, 1);
    let per = (if FULL { 100_000 } else { 10_000 }) / inst.len() + 1;
    let mut rng = Rng::new(2);
    let mut count = 0usize;
    for (desc, b) in &inst {
        for (wi, wo) in pairs(&mut rng, per) {
            let l = lambdas(&mut rng);
            let mut out = [0.0f32; 8];
            b.eval_lanes(wi, wo, &l, &mut out);
            for (j, v) in out.iter().enumerate() {
                assert!(v.is_finite() && *v >= 0.0, "{desc}: f({wi}, {wo}, {} nm) = {v}", l[j]);
                if wi.z <= 0.0 || wo.z <= 0.0 {
                    assert_eq!(*v, 0.0, "{desc}: nonzero below the horizon at ({wi}, {wo})");
                }
            }
            count += 1;
        }
    }
    assert!(count >= if FULL { 100_000 } else { 10_000 }, "{}: {count} pairs", r.id);
}

fn check_claim(r: &Row, what: &str, expect: Claim, claims: &[bool]) {
    match expect {
        Claim::Always => assert!(claims.iter().all(|&c| c), "{}: some instance does not claim {what}", r.id),
        Claim::Never => assert!(claims.iter().all(|&c| !c), "{}: some instance claims {what}", r.id),
        Claim::Depends => assert!(claims.iter().any(|&c| c), "{}: no drawn instance claims {what}", r.id),
    }
}

pub fn reciprocity_where_claimed(r: &Row) {
    let inst = instances(r, if FULL { 12 } else { 2 }, 3);
    check_claim(
        r,
        "reciprocity",
        r.reciprocal,
        &inst.iter().map(|i| i.1.is_reciprocal()).collect::<Vec<_>>(),
    );
    let mut rng = Rng::new(4);
    for (desc, b) in inst.iter().filter(|i| i.1.is_reciprocal()) {
        for (wi, wo) in pairs(&mut rng, if FULL { 2000 } else { 200 }) {
            let l = lambdas(&mut rng);
            let (mut a, mut c) = ([0.0f32; 8], [0.0f32; 8]);
            b.eval_lanes(wi, wo, &l, &mut a);
            b.eval_lanes(wo, wi, &l, &mut c);
            for j in 0..8 {
                let m = a[j].max(c[j]) as f64;
                let d = (a[j] as f64 - c[j] as f64).abs();
                assert!(d <= r.recip_tol * m, "{desc}: f({wi},{wo}) = {} but f({wo},{wi}) = {}", a[j], c[j]);
            }
        }
    }
}

pub fn term_decomposition_identity(r: &Row) {
    let mut rng = Rng::new(5);
    for (desc, b) in instances(r, if FULL { 12 } else { 2 }, 6) {
        assert!(b.terms().len() <= prism::brdf::MAX_TERMS, "{desc}: too many terms");
        for (wi, wo) in pairs(&mut rng, if FULL { 2000 } else { 200 }) {
            let l = lambdas(&mut rng);
            let (mut e, mut t) = ([0.0f32; 8], [0.0f32; 8]);
            b.eval_lanes(wi, wo, &l, &mut e);
            b.eval_from_terms(wi, wo, &l, &mut t);
            for j in 0..8 {
                let d = (e[j] as f64 - t[j] as f64).abs();
                let m = (e[j].abs().max(t[j].abs())) as f64;
                // below f32::MIN_POSITIVE values are subnormal: absolute 1e-37
                assert!(
                    d <= r.terms_tol * m + 1e-37,
                    "{desc}: eval {} vs terms {} at ({wi},{wo},{} nm)",
                    e[j],
                    t[j],
                    l[j]
                );
            }
        }
    }
}

/// `term_weights_lanes` has the bits of `term_weights` pair by pair, in packets of every length
/// from 1 to 8, and leaves the lanes past a packet's length as they were.
pub fn term_weights_lanes_bits(r: &Row) {
    use prism::brdf::{LANES, MAX_TERMS, TermWeight};
    let mut rng = Rng::new(9);
    let bits = |w: &TermWeight| (w.geometric.to_bits(), w.x.to_bits());
    let marker = TermWeight { geometric: -7.0, x: -7.0 };
    for (desc, b) in instances(r, if FULL { 12 } else { 3 }, 10) {
        let n = b.terms().len();
        let all = pairs(&mut rng, if FULL { 2000 } else { 240 });
        let mut len = 0;
        let mut at = 0;
        while at < all.len() {
            len = len % LANES + 1;
            let chunk = &all[at..(at + len).min(all.len())];
            at += chunk.len();
            let (wi, wo): (Vec<Vec3>, Vec<Vec3>) = chunk.iter().copied().unzip();
            let mut out = [[marker; LANES]; MAX_TERMS];
            b.term_weights_lanes(&wi, &wo, &mut out[..n]);
            for (i, &(a, c)) in chunk.iter().enumerate() {
                let mut one = [TermWeight::default(); MAX_TERMS];
                b.term_weights(a, c, &mut one[..n]);
                for t in 0..n {
                    assert_eq!(
                        bits(&out[t][i]),
                        bits(&one[t]),
                        "{desc}: term {t} at ({a},{c}), lane {i} of {}: lanes {:?}, one pair {:?}",
                        chunk.len(),
                        out[t][i],
                        one[t]
                    );
                }
            }
            for row in &out[..n] {
                assert!(
                    row[chunk.len()..].iter().all(|w| bits(w) == bits(&marker)),
                    "{desc}: a lane past the packet was written"
                );
            }
        }
    }
}

pub fn energy_conservation_where_claimed(r: &Row) {
    let thetas = [0.0f64, 30.0, 60.0, 80.0, 89.0, 89.9];
    let lambda = [400.0f32, 500.0, 600.0, 700.0];
    let opts = Options::default();
    let inst = instances(r, if FULL { 8 } else { 1 }, 7);
    check_claim(
        r,
        "energy conservation",
        r.conserves,
        &inst.iter().map(|i| i.1.claims_energy_conservation()).collect::<Vec<_>>(),
    );
    let mut rng = Rng::new(8);
    let mut max = (0.0f64, String::new());
    let mut max_err = 0.0f64;
    for (desc, b) in inst.iter().filter(|i| i.1.claims_energy_conservation()) {
        for &t in &thetas {
            let wi = dir(t.to_radians().cos(), rng.range(0.0, 6.3));
            let e = directional_albedo(b.as_ref(), wi, &lambda, &opts);
            assert!(e.error <= r.albedo_accuracy, "{desc}: albedo at {t}°: error estimate too large: {e:?}");
            max_err = max_err.max(e.error);
            for &a in &e.value {
                assert!(
                    a <= 1.0 + e.error + r.albedo_slack,
                    "{desc}: albedo {a} ± {} at θ_i = {t}°",
                    e.error
                );
                if a > max.0 {
                    max = (a, format!("{t}° {desc}"));
                }
            }
        }
    }
    println!("{:<24} max albedo {:.6} (largest error estimate {max_err:.1e}) at {}", r.id, max.0, max.1);
}

pub fn limits(r: &Row) {
    assert!(!r.limits.is_empty(), "`{}` states no limit", r.id);
    let mut failed = Vec::new();
    for (name, f) in r.limits {
        match f() {
            Ok(()) => println!("{}: {name}: ok", r.id),
            Err(e) => failed.push(format!("{}: {name}: {e}", r.id)),
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

pub fn oracle(r: &Row) {
    let (file, rel_tol) = match r.oracle {
        Oracle::Fixture { file, rel_tol } => (file, rel_tol),
        Oracle::TestFile(f) => {
            let p = format!("{}/{f}", env!("CARGO_MANIFEST_DIR"));
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("`{}`: oracle test {f}: {e}", r.id));
            assert!(text.contains(&format!("\"{}\"", r.id)), "`{}`: {f} never names the model", r.id);
            return;
        }
    };
    let fx = crate::common::load_fixture(file);
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 20, "{file}: only {} cases", cases.len());
    let mut worst = 0.0f64;
    for c in cases {
        assert_eq!(c["model"].as_str(), Some(r.id), "{file}");
        let b = lookup(r.id).unwrap().instantiate(crate::common::params(&c["params"])).unwrap();
        let (wi, wo) = (crate::common::vec3(&c["wi"]), crate::common::vec3(&c["wo"]));
        let l = c["lambda_nm"].as_f64().unwrap() as f32;
        let want = c["f"].as_f64().unwrap();
        let got = b.eval_one(wi, wo, l) as f64;
        let err = (got - want).abs() / want.abs().max(1e-30);
        worst = worst.max(if want == 0.0 { got.abs() } else { err });
        assert!(
            (got - want).abs() <= rel_tol * want.abs() + 1e-30,
            "{file}: {} f({wi}, {wo}, {l}) = {got}, oracle {want}",
            c["params"]
        );
    }
    println!("{:<24} {} oracle cases, worst relative error {worst:.2e}", r.id, cases.len());
}

// ---- helpers for the units' limits ----

pub type R = Result<(), String>;

pub fn build(id: &str, set: &[(&str, ParamValue)]) -> Arc<dyn Brdf> {
    let given = set.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    lookup(id).unwrap().instantiate(given).unwrap_or_else(|e| panic!("{id}: {e}"))
}

pub fn f(x: f64) -> ParamValue {
    ParamValue::Float(x)
}

pub fn t(s: &str) -> ParamValue {
    ParamValue::Text(s.to_string())
}

pub fn ensure(ok: bool, msg: impl FnOnce() -> String) -> R {
    if ok { Ok(()) } else { Err(msg()) }
}

pub fn albedo_at(b: &dyn Brdf, theta_deg: f64, lambda: &[f32]) -> Estimate {
    directional_albedo(b, dir(theta_deg.to_radians().cos(), 0.3), lambda, &Options::default())
}

/// |computed − exact| within the integrator's own estimate (plus the f32 evaluation error of
/// the BRDF, 3·10⁻⁷ relative) and within `tol`.
pub fn close(e: &Estimate, lane: usize, exact: f64, tol: f64, what: &str) -> R {
    let d = (e.value[lane] - exact).abs();
    ensure(e.converged && d <= e.error + 3e-7 * exact.abs() && d <= tol, || {
        format!(
            "{what}: {} vs exact {exact} (|Δ| {d:.2e}, estimate {:.2e}, {} evals)",
            e.value[lane], e.error, e.evals
        )
    })
}

/// Random pairs above the horizon.
pub fn upper_pairs(n: usize, seed: u64) -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::new(seed);
    (0..n).map(|_| (rng.hemisphere(), rng.hemisphere())).collect()
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}
