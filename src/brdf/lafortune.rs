//! Lafortune et al. 1997: generalised cosine lobes.
//!
//! E. P. F. Lafortune, S.-C. Foo, K. E. Torrance, D. P. Greenberg, "Non-linear approximation of
//! reflectance functions", SIGGRAPH '97, 117–126, 1997, eq. (4) with a separate lobe albedo as
//! in bsdfbenchmark's port. With u = ω_i and v = ω_o in the local frame:
//!
//! ```text
//! f_r = ρ_d/π + Σ_j ρ_j · max(0, C_{x,j} u_x v_x + C_{y,j} u_y v_y + C_{z,j} u_z v_z)^{n_j}
//! ```
//!
//! −C_x = −C_y = C_z is a Phong lobe about the mirror direction (C = (−1, −1, 1) is exactly
//! Phong's `(r·v)^n`, so ρ_j = k_s (n+2)/(2π) is `phong-normalized`), C_x = C_y > 0 a
//! retro-reflective lobe, C_x = C_y = 0 an off-specular lobe towards the normal, C_x ≠ C_y
//! anisotropy.
//!
//! Parameters (flat, up to three lobes; a lobe with ρ_j ≡ 0 is left out): `rho_d` ρ_d(λ) ∈
//! [0, 1]; for j = 1, 2, 3: `lobe{j}_cx`, `lobe{j}_cy`, `lobe{j}_cz` ∈ [−1, 1] (the lobe's
//! axis weights), `lobe{j}_n` n_j(λ) ∈ [0, 10⁷] (a number, or a spectrum: the paper fits one
//! exponent per colour channel), `lobe{j}_rho` ρ_j(λ) ∈ [0, 10⁷]. Defaults: lobe 1 is the Phong
//! lobe C = (−1, −1, 1), n = 20, ρ = 1; lobes 2 and 3 have ρ = 0. The paper folds ρ_j into C
//! (f = (C·(u⊙v))^n with |C| > 1 possible); such a lobe is `C/c`, ρ = cⁿ with c = max|C_i|,
//! which keeps the base ≤ 1 so that no power overflows.
//!
//! Declared terms: `diffuse` = ρ_d(λ) × 1/π (omitted when ρ_d ≡ 0), and one term per lobe,
//! `lobe1`…`lobe3`: with a **constant** exponent n_j the lobe is separable, ρ_j(λ) × max(0, ·)^n;
//! with an exponent that is a spectrum, λ changes the lobe's shape and the term is
//! [`SpectralFactor::LambdaInside`] (the plan integrates it per wavelength by quadrature).
//!
//! Claims: reciprocal (u ⊙ v is symmetric). Energy: with |C_i| ≤ 1 the base is (C ⊙ u)·v with
//! |C ⊙ u| ≤ 1, so the lobe is at most max(0, ŵ·v)^n for a unit ŵ; by the spherical
//! rearrangement inequality (A. Baernstein, B. A. Taylor, Duke Math. J. 43, 245–268, 1976) its
//! cosine-weighted integral over the hemisphere is largest for ŵ = n, where it is 2π/(n+2).
//! So the model claims energy conservation when `max_λ (ρ_d + Σ_j ρ_j 2π/(n_j + 2)) ≤ 1`
//! (exact for one Phong lobe at normal incidence, conservative otherwise).
//!
//! Numerics: the base is formed in f64 from the normalised inputs and the power is
//! `exp(n ln base)` (0 for base ≤ 0, 1 for n = 0 and base > 0), so n = 10⁷ keeps f64 accuracy
//! near the peak and no input overflows.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::{DVec3, Vec3};

use super::{Brdf, ModelInfo, ParamSpec, Params, SpectralFactor, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::{LAMBDA_MIN, N_1NM, Spectrum};

/// Most lobes.
pub const MAX_LOBES: usize = 3;

const LOBE_NAMES: [&str; MAX_LOBES] = ["lobe1", "lobe2", "lobe3"];

/// The five parameters of lobe `j` (names given as literals: the registry holds `&'static str`).
const fn lobe(
    names: [&'static str; 5],
    docs: [&'static str; 5],
    c: [f64; 3],
    n: f64,
    rho: f64,
) -> [ParamSpec; 5] {
    [
        ParamSpec::float(names[0], c[0], "1", (-1.0, 1.0), docs[0]),
        ParamSpec::float(names[1], c[1], "1", (-1.0, 1.0), docs[1]),
        ParamSpec::float(names[2], c[2], "1", (-1.0, 1.0), docs[2]),
        ParamSpec::spectrum(names[3], n, (0.0, f64::INFINITY), docs[3]).non_negative(),
        ParamSpec::spectrum(names[4], rho, (0.0, f64::INFINITY), docs[4]).non_negative(),
    ]
}

const L1: [ParamSpec; 5] = lobe(
    ["lobe1_cx", "lobe1_cy", "lobe1_cz", "lobe1_n", "lobe1_rho"],
    [
        "C_x of lobe 1 (weight of u_x v_x; −1 with C_y = −1, C_z = 1: Phong about the mirror)",
        "C_y of lobe 1 (weight of u_y v_y; C_x ≠ C_y: anisotropic)",
        "C_z of lobe 1 (weight of u_z v_z)",
        "n_1, exponent of lobe 1; a spectrum makes the lobe λ-inside",
        "ρ_1, albedo scale of lobe 1 (ρ = k (n+2)/(2π) normalises a Phong lobe to k); 0: no lobe",
    ],
    [-1.0, -1.0, 1.0],
    20.0,
    1.0,
);
const L2: [ParamSpec; 5] = lobe(
    ["lobe2_cx", "lobe2_cy", "lobe2_cz", "lobe2_n", "lobe2_rho"],
    [
        "C_x of lobe 2 (C_x = C_y > 0: retro-reflection)",
        "C_y of lobe 2",
        "C_z of lobe 2",
        "n_2, exponent of lobe 2; a spectrum makes the lobe λ-inside",
        "ρ_2, albedo scale of lobe 2; 0 (default): no second lobe",
    ],
    [-1.0, -1.0, 1.0],
    20.0,
    0.0,
);
const L3: [ParamSpec; 5] = lobe(
    ["lobe3_cx", "lobe3_cy", "lobe3_cz", "lobe3_n", "lobe3_rho"],
    [
        "C_x of lobe 3 (C_x = C_y = 0: off-specular, towards the normal)",
        "C_y of lobe 3",
        "C_z of lobe 3",
        "n_3, exponent of lobe 3; a spectrum makes the lobe λ-inside",
        "ρ_3, albedo scale of lobe 3; 0 (default): no third lobe",
    ],
    [-1.0, -1.0, 1.0],
    20.0,
    0.0,
);

const PARAMS: [ParamSpec; 16] = [
    ParamSpec::spectrum("rho_d", 0.5, (0.0, 1.0), "ρ_d, diffuse albedo: term ρ_d/π (0: lobes only)"),
    L1[0],
    L1[1],
    L1[2],
    L1[3],
    L1[4],
    L2[0],
    L2[1],
    L2[2],
    L2[3],
    L2[4],
    L3[0],
    L3[1],
    L3[2],
    L3[3],
    L3[4],
];

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "lafortune",
    name: "Lafortune 1997",
    citation: "E. P. F. Lafortune, S.-C. Foo, K. E. Torrance, D. P. Greenberg, Non-linear approximation of \
               reflectance functions, SIGGRAPH 97, 117-126, 1997",
    summary: "rho_d/pi + up to 3 generalised cosine lobes rho_j max(0, Cx ux vx + Cy uy vy + Cz uz vz)^n_j; \
              spectral n_j: lambda inside the lobe; reciprocal",
    params: &PARAMS,
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let mut lobes = Vec::new();
    for (j, name) in LOBE_NAMES.iter().enumerate() {
        let key = |s: &str| format!("{name}_{s}");
        let rho = p.spectrum(&key("rho"));
        if rho.as_constant() == Some(0.0) {
            continue;
        }
        let c = [p.float(&key("cx")), p.float(&key("cy")), p.float(&key("cz"))];
        lobes.push(Lobe::new(j, c, p.spectrum(&key("n")), rho));
    }
    Ok(Arc::new(Lafortune::new(p.spectrum("rho_d"), lobes)))
}

/// One generalised cosine lobe.
#[derive(Clone, Debug)]
pub struct Lobe {
    /// 0-based lobe number (names the term).
    pub index: usize,
    /// The lobe's axis weights (C_x, C_y, C_z): the lobe is (C_x u_x v_x + C_y u_y v_y + C_z u_z v_z)^n.
    pub c: [f64; 3],
    /// The exponent n(λ).
    pub n: Spectrum,
    /// `Some(n)` when the exponent does not depend on λ (a separable lobe).
    pub n_constant: Option<f64>,
    /// The lobe's albedo weight ρ(λ).
    pub rho: Spectrum,
}

impl Lobe {
    /// Lobe number `index` with weights `c`, exponent `n` and albedo `rho`.
    pub fn new(index: usize, c: [f64; 3], n: Spectrum, rho: Spectrum) -> Self {
        Lobe { index, c, n_constant: n.as_constant(), n, rho }
    }

    /// `C_x u_x v_x + C_y u_y v_y + C_z u_z v_z` of unit f64 directions.
    #[inline]
    fn base(&self, u: DVec3, v: DVec3) -> f64 {
        self.c[0] * u.x * v.x + self.c[1] * u.y * v.y + self.c[2] * u.z * v.z
    }
}

/// `max(0, b)^n` as `exp(n ln b)`: 0 for b ≤ 0, 1 for n = 0 and b > 0.
#[inline]
pub fn lobe_power(b: f64, n: f64) -> f64 {
    if !(b > 0.0) {
        0.0
    } else if n == 0.0 {
        1.0
    } else {
        (n * b.ln()).exp()
    }
}

#[derive(Clone, Copy, Debug)]
enum Part {
    Diffuse,
    Lobe(usize),
}

/// The Lafortune BRDF.
#[derive(Clone, Debug)]
pub struct Lafortune {
    rho_d: Option<Spectrum>,
    lobes: Vec<Lobe>,
    parts: Vec<Part>,
    terms: Vec<Term>,
    conserves: bool,
}

impl Lafortune {
    /// The model: a Lambertian base `rho_d` plus the generalised cosine lobes.
    pub fn new(rho_d: Spectrum, lobes: Vec<Lobe>) -> Self {
        let rho_d = (rho_d.as_constant() != Some(0.0)).then_some(rho_d);
        let (mut parts, mut terms) = (Vec::new(), Vec::new());
        if let Some(d) = &rho_d {
            parts.push(Part::Diffuse);
            terms.push(Term::spectrum("diffuse", d.clone()));
        }
        for (i, l) in lobes.iter().enumerate() {
            parts.push(Part::Lobe(i));
            let name = LOBE_NAMES[l.index];
            terms.push(match l.n_constant {
                Some(_) => Term::spectrum(name, l.rho.clone()),
                None => Term::lambda_inside(name),
            });
        }
        // max_λ (ρ_d + Σ ρ_j 2π/(n_j + 2)) on the 1 nm grid (module docs)
        let bound = (0..N_1NM)
            .map(|i| {
                let l = LAMBDA_MIN + i as f64;
                let d = rho_d.as_ref().map_or(0.0, |d| d.eval(l));
                d + lobes.iter().map(|b| b.rho.eval(l) * 2.0 * PI / (b.n.eval(l) + 2.0)).sum::<f64>()
            })
            .fold(0.0f64, f64::max);
        Lafortune { rho_d, lobes, parts, terms, conserves: bound <= 1.0 + 1e-12 }
    }

    /// The model's lobes.
    pub fn lobes(&self) -> &[Lobe] {
        &self.lobes
    }
}

/// Unit f64 versions of the two directions.
#[inline]
fn unit_pair(wi: Vec3, wo: Vec3) -> (DVec3, DVec3) {
    (wi.as_dvec3().normalize(), wo.as_dvec3().normalize())
}

impl Brdf for Lafortune {
    fn id(&self) -> &'static str {
        "lafortune"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let (u, v) = unit_pair(wi, wo);
        // the power once per lobe when its exponent is a number, per wavelength otherwise
        let mut base = [(0.0f64, None::<f64>); MAX_LOBES];
        for (b, lobe) in base.iter_mut().zip(&self.lobes) {
            let x = lobe.base(u, v);
            *b = (x, lobe.n_constant.map(|n| lobe_power(x, n)));
        }
        for (o, &l) in out.iter_mut().zip(lambda) {
            let l = l as f64;
            let mut f = self.rho_d.as_ref().map_or(0.0, |d| d.eval(l) / PI);
            for (lobe, &(x, p)) in self.lobes.iter().zip(&base) {
                let p = p.unwrap_or_else(|| lobe_power(x, lobe.n.eval(l)));
                if p > 0.0 {
                    f += lobe.rho.eval(l) * p;
                }
            }
            *o = f as f32;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        out.fill(TermWeight::default());
        if !both_above(wi, wo) {
            return;
        }
        let (u, v) = unit_pair(wi, wo);
        for (w, part) in out.iter_mut().zip(&self.parts) {
            let g = match *part {
                Part::Diffuse => 1.0 / PI,
                Part::Lobe(i) => match self.lobes[i].n_constant {
                    Some(n) => lobe_power(self.lobes[i].base(u, v), n),
                    None => 0.0, // λ inside: see eval_term_lanes
                },
            };
            *w = TermWeight { geometric: g as f32, x: 0.0 };
        }
    }

    fn eval_term_lanes(&self, term: usize, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        let Part::Lobe(i) = self.parts[term] else {
            out.fill(0.0);
            return;
        };
        let lobe = &self.lobes[i];
        debug_assert!(matches!(self.terms[term].factor, SpectralFactor::LambdaInside));
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let (u, v) = unit_pair(wi, wo);
        let b = lobe.base(u, v);
        for (o, &l) in out.iter_mut().zip(lambda) {
            let l = l as f64;
            *o = (lobe.rho.eval(l) * lobe_power(b, lobe.n.eval(l))) as f32;
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        self.conserves
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        self.rho_d.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ParamValue, direction_deg};
    use crate::spectrum::{OutOfRange, Tabulated};

    fn model(set: &[(&str, ParamValue)]) -> Arc<dyn Brdf> {
        INFO.instantiate(set.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()).unwrap()
    }
    fn f(x: f64) -> ParamValue {
        ParamValue::Float(x)
    }

    #[test]
    fn value_by_hand_with_three_lobes() {
        let b = model(&[
            ("rho_d", f(0.3)),
            ("lobe1_n", f(5.0)),
            ("lobe1_rho", f(2.0)),
            ("lobe2_cx", f(0.8)),
            ("lobe2_cy", f(0.8)),
            ("lobe2_cz", f(0.5)),
            ("lobe2_n", f(3.0)),
            ("lobe2_rho", f(0.7)),
            ("lobe3_cx", f(0.0)),
            ("lobe3_cy", f(0.0)),
            ("lobe3_cz", f(1.0)),
            ("lobe3_n", f(2.0)),
            ("lobe3_rho", f(0.1)),
        ]);
        let (wi, wo) = (direction_deg(30.0, 20.0), direction_deg(50.0, 210.0));
        let (u, v) = (wi.as_dvec3().normalize(), wo.as_dvec3().normalize());
        let l1 = (-u.x * v.x - u.y * v.y + u.z * v.z).max(0.0).powi(5);
        let l2 = (0.8 * u.x * v.x + 0.8 * u.y * v.y + 0.5 * u.z * v.z).max(0.0).powi(3);
        let l3 = (u.z * v.z).powi(2);
        let want = 0.3 / PI + 2.0 * l1 + 0.7 * l2 + 0.1 * l3;
        let got = b.eval_one(wi, wo, 550.0) as f64;
        assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
        assert_eq!(b.terms().len(), 4);
        assert!(b.is_factorable());
    }

    #[test]
    fn spectral_exponent_is_lambda_inside_and_scalar_is_separable() {
        let n = Spectrum::tabulated(
            Tabulated::new(vec![400.0, 700.0], vec![10.0, 100.0], OutOfRange::Clamp).unwrap(),
        );
        let b = model(&[("lobe1_n", ParamValue::Spectrum(n)), ("lobe2_rho", f(0.5)), ("lobe2_n", f(4.0))]);
        let names: Vec<_> = b.terms().iter().map(|t| (t.name, t.is_lambda_inside())).collect();
        assert_eq!(names, vec![("diffuse", false), ("lobe1", true), ("lobe2", false)]);
        assert!(!b.is_factorable());
        // the λ-inside lobe is narrower at 700 nm than at 400 nm
        let wi = direction_deg(30.0, 0.0);
        let wo = direction_deg(40.0, 180.0);
        let (mut a, mut c) = ([0.0f32; 1], [0.0f32; 1]);
        b.eval_term_lanes(1, wi, wo, &[400.0], &mut a);
        b.eval_term_lanes(1, wi, wo, &[700.0], &mut c);
        let base = wi.as_dvec3().normalize().dot(crate::brdf::reflect(wo).as_dvec3().normalize());
        assert!((a[0] as f64 - base.powi(10)).abs() < 1e-6 * a[0] as f64, "{} vs {}", a[0], base.powi(10));
        assert!((c[0] as f64 - base.powi(100)).abs() < 1e-5 * c[0] as f64);
    }

    #[test]
    fn power_is_safe_at_the_extremes() {
        assert_eq!(lobe_power(0.0, 0.0), 0.0);
        assert_eq!(lobe_power(-0.5, 3.0), 0.0);
        assert_eq!(lobe_power(1e-30, 0.0), 1.0);
        assert_eq!(lobe_power(1e-300, 1e7), 0.0);
        assert_eq!(lobe_power(1.0, 1e7), 1.0);
        let b = model(&[("lobe1_n", f(1e7)), ("lobe1_rho", f(1e7))]);
        let wi = Vec3::new(1.0, 0.0, 1e-38);
        let v = b.eval_one(wi, Vec3::new(-1.0, 0.0, 1e-38), 500.0);
        assert!(v.is_finite() && v >= 0.0, "{v}");
        let n = Vec3::Z;
        assert!((b.eval_one(n, n, 500.0) as f64 - 1e7 - 0.5 / PI).abs() < 1.0);
    }

    #[test]
    fn energy_claim_follows_the_bound() {
        // 0.5 + 1·2π/22 = 0.786: claimed; ρ_1 = 4: 0.5 + 1.14 > 1
        assert!(INFO.with_defaults().unwrap().claims_energy_conservation());
        assert!(!model(&[("lobe1_rho", f(4.0))]).claims_energy_conservation());
        assert!(
            model(&[("rho_d", f(0.0)), ("lobe1_rho", f(22.0 / (2.0 * PI)))]).claims_energy_conservation()
        );
    }
}
