//! Hapke's bidirectional reflectance of a particulate regolith, in the 2002 "IMSA" form.
//!
//! B. Hapke, "Bidirectional reflectance spectroscopy 5. The coherent backscatter opposition
//! effect and anisotropic scattering", Icarus 157, 523–534, 2002, Eq. 1 (the isotropic
//! multiple-scattering approximation, IMSA), with the shadow-hiding opposition effect of
//! B. Hapke, "Bidirectional reflectance spectroscopy 1. Theory", JGR 86(B4), 3039–3054, 1981
//! and "… 4. The extinction coefficient and the opposition effect", Icarus 67, 264–280, 1986.
//! The bidirectional reflectance is `r = (w/4π) μ₀/(μ₀+μ) [p(g)(1 + B(g)) + H(μ₀)H(μ) − 1]`, and
//! with `r = f μ₀` the BRDF is
//!
//! ```text
//! f_r = w(λ)/(4π) · [p(g) (1 + B(g)) + H(μ₀, w) H(μ, w) − 1] / (μ₀ + μ)
//! ```
//!
//! * μ₀ = cosθ_i, μ = cosθ_o; g is the **phase angle**, the angle between the directions to the
//!   source and to the observer: `cos g = ω_i·ω_o`, so **g = 0 is backscatter** (retro-reflection).
//! * w(λ) ∈ [0, 1]: single-scattering albedo (`albedo`, as for `lommel-seeliger`).
//! * Particle phase function p(g), normalised as Hapke's, `(1/4π) ∫ p dΩ = 1` (isotropic
//!   p ≡ 1; pbrt's HG integrates to 1 instead, a factor 4π). `phase = hg1`, the one-term
//!   Henyey–Greenstein function `p = (1 − ξ²)/(1 + 2ξ cos g + ξ²)^{3/2}` with **ξ > 0 forward
//!   scattering** (ξ = 0 isotropic); `phase = hg2`, the two-term form
//!   `p = (1+c)/2 · (1 − b²)/(1 − 2b cos g + b²)^{3/2} + (1−c)/2 · (1 − b²)/(1 + 2b cos g + b²)^{3/2}`
//!   with b ∈ [0, 1) the lobe width and **c > 0 backscattering** (Hapke 2012, Eq. 6.7b).
//! * Shadow-hiding opposition surge `B(g) = B₀ / (1 + tan(g/2)/h)` (`b0` = B₀, `h` = h, the
//!   angular width; Hapke 1986). `tan(g/2) = |ω_i − ω_o| / |ω_i + ω_o|` exactly, which keeps the
//!   narrow surge accurate near g = 0 (no `acos`).
//! * Ambartsumian–Chandrasekhar H-function of isotropic scatterers, γ = √(1 − w):
//!   `h_function = hapke2002` (default): the improved approximation of Hapke's 1993 book used in
//!   the 2002 paper, `H(x) = [1 − w x (r₀ + (1 − 2r₀x)/2 · ln((1+x)/x))]⁻¹`, r₀ = (1−γ)/(1+γ);
//!   `hapke1981`: `H(x) = (1 + 2x)/(1 + 2γx)`. Against the exact H of Chandrasekhar's integral
//!   equation (solved in `tools/oracles/planetary_oracle.py`; H(1) = 2.90781 for w = 1 as in
//!   Chandrasekhar's 1950 table) on x ∈ {0, 10⁻³, …, 1} × w ∈ {0.1, …, 0.99, 1} the largest
//!   relative errors are 0.96 % (hapke2002, w = 0.99, x = 1) and 3.95 % (hapke1981, w = 0.99,
//!   x = 0.1) — the unit tests hold them to 1.0 % and 4.0 %.
//!
//! What is **not** included: the macroscopic-roughness correction θ̄ of Hapke 1984 (Icarus 59,
//! 41–59: the shadowing factor S and the effective cosines); this model is the smooth-surface
//! (θ̄ = 0) IMSA. The coherent-backscatter opposition term B_C of the 2002 paper and the
//! porosity factor K of Hapke 2008 are not included either (B_C ≡ 0, K = 1).
//!
//! Claims: reciprocal (p, B, H(μ₀)H(μ) and μ₀ + μ are symmetric in the two directions). No
//! energy claim: B₀ > 0 adds reflected energy by construction (the opposition effect is a
//! redistribution Hapke's form does not balance), and with B₀ = 0 the H-function approximations
//! miss the exact albedo `1 − γ H(μ₀)` of an isotropic half-space (see the unit tests: with w = 1,
//! isotropic p and `hapke1981` the directional albedo is above 1).
//!
//! Numerics: the denominator μ₀ + μ is floored at 10⁻³⁰ (the law diverges as both directions
//! reach the horizon); `H(x → 0) = 1` (x ln(1 + 1/x) → 0).
//!
//! Declared terms: `single-scattering` = w(λ) × p(g)(1 + B(g)) / (4π (μ₀ + μ)), separable;
//! `multiple-scattering` = w(λ)(H(μ₀, w)H(μ, w) − 1)/(4π (μ₀ + μ)), **λ inside** (H depends on
//! w(λ) non-linearly).

use std::f32::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Floor of `μ₀ + μ`.
pub const MIN_COS_SUM: f32 = 1e-30;

const H_FUNCTIONS: &[&str] = &["hapke2002", "hapke1981"];
const PHASES: &[&str] = &["hg1", "hg2"];

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "hapke",
    name: "Hapke (IMSA 2002, smooth surface)",
    citation: "B. Hapke, Bidirectional reflectance spectroscopy 5: the coherent backscatter opposition effect and anisotropic \
               scattering, Icarus 157, 523-534, 2002 (Eq. 1); B. Hapke, Bidirectional reflectance spectroscopy 1: theory, \
               JGR 86(B4), 3039-3054, 1981",
    summary: "regolith reflectance: w/(4 pi) [p(g)(1+B(g)) + H H - 1]/(cos i + cos o), shadow-hiding surge, HG phase; \
              no macroscopic roughness",
    params: &[
        ParamSpec::spectrum("albedo", 0.5, (0.0, 1.0), "w, single-scattering albedo of the particles"),
        ParamSpec::choice(
            "h_function",
            H_FUNCTIONS,
            "hapke2002",
            "H(x): hapke2002 = the improved approximation (Hapke 1993/2002, error < 1 %), hapke1981 = (1+2x)/(1+2γx)",
        ),
        ParamSpec::float("b0", 1.0, "1", (0.0, 10.0), "B₀, amplitude of the shadow-hiding opposition surge"),
        ParamSpec::float(
            "h",
            0.06,
            "1",
            (0.0, f64::INFINITY),
            "h, angular width of the surge: B = B₀/(1 + tan(g/2)/h)",
        )
        .positive(),
        ParamSpec::choice(
            "phase",
            PHASES,
            "hg1",
            "p(g): hg1 = one-term Henyey-Greenstein (xi), hg2 = two-term (b, c)",
        ),
        ParamSpec::float(
            "xi",
            -0.3,
            "1",
            (-0.99, 0.99),
            "ξ of hg1: > 0 forward, < 0 backward scattering, 0 isotropic",
        ),
        ParamSpec::float("b", 0.3, "1", (0.0, 0.99), "b of hg2, the width of both lobes (0: isotropic)")
            .optional(),
        ParamSpec::float("c", 0.5, "1", (-1.0, 1.0), "c of hg2: weight (1+c)/2 of the backward lobe")
            .optional(),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let h_function = match p.choice("h_function") {
        "hapke1981" => HFunction::Hapke1981,
        _ => HFunction::Hapke2002,
    };
    let phase = match p.choice("phase") {
        "hg2" => {
            if p.is_given("xi") {
                return Err(InputError::msg("`phase = hg2` takes `b` and `c`, not `xi`"));
            }
            let get = |n: &str, d: f64| if p.has(n) { p.float(n) } else { d };
            Phase::Hg2 { b: get("b", 0.3) as f32, c: get("c", 0.5) as f32 }
        }
        _ => {
            if p.has("b") || p.has("c") {
                return Err(InputError::msg("`b` and `c` belong to `phase = hg2`").with_hint("set phase=hg2"));
            }
            Phase::Hg1 { xi: p.float("xi") as f32 }
        }
    };
    Ok(Arc::new(Hapke::new(p.spectrum("albedo"), h_function, p.float("b0"), p.float("h"), phase)))
}

/// Which approximation of the H-function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HFunction {
    /// `(1 + 2x)/(1 + 2γx)` (Hapke 1981).
    Hapke1981,
    /// The improved form of Hapke 1993/2002.
    Hapke2002,
}

impl HFunction {
    /// H(x) for single-scattering albedo w (x = a cosine in [0, 1]).
    pub fn eval(self, x: f32, w: f32) -> f32 {
        let x = x.max(0.0);
        let gamma = (1.0 - w).max(0.0).sqrt();
        match self {
            HFunction::Hapke1981 => (1.0 + 2.0 * x) / (1.0 + 2.0 * gamma * x),
            HFunction::Hapke2002 => {
                if x == 0.0 {
                    return 1.0;
                }
                let r0 = (1.0 - gamma) / (1.0 + gamma);
                let log = (1.0 / x).ln_1p();
                1.0 / (1.0 - w * x * (r0 + 0.5 * (1.0 - 2.0 * r0 * x) * log))
            }
        }
    }
}

/// The particle phase function, normalised to a 4π-mean of 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// One-term Henyey–Greenstein, ξ > 0 forward.
    Hg1 {
        /// Asymmetry ξ in (−1, 1).
        xi: f32,
    },
    /// Two-term Henyey–Greenstein, c > 0 backward.
    Hg2 {
        /// Lobe width b in [0, 1).
        b: f32,
        /// Backward weight: the lobes are (1 + c)/2 backward and (1 − c)/2 forward.
        c: f32,
    },
}

/// `(1 − a²)/(1 + 2a cos g + a²)^{3/2}`: a > 0 peaks at g = π (forward scattering).
#[inline]
fn hg(a: f32, cos_g: f32) -> f32 {
    let d = (1.0 + 2.0 * a * cos_g + a * a).max(1e-30);
    (1.0 - a * a) / (d * d.sqrt())
}

impl Phase {
    /// p(g) from cos g = ω_i·ω_o.
    pub fn eval(self, cos_g: f32) -> f32 {
        match self {
            Phase::Hg1 { xi } => hg(xi, cos_g),
            Phase::Hg2 { b, c } => 0.5 * (1.0 + c) * hg(-b, cos_g) + 0.5 * (1.0 - c) * hg(b, cos_g),
        }
    }
}

/// The Hapke IMSA BRDF (smooth surface).
#[derive(Clone, Debug)]
pub struct Hapke {
    w: Spectrum,
    h_function: HFunction,
    b0: f32,
    h: f32,
    phase: Phase,
    terms: [Term; 2],
}

impl Hapke {
    /// The model with single-scattering albedo `w`, the H-function approximation, the opposition surge amplitude `b0` and width `h`, and the particle phase function.
    pub fn new(w: Spectrum, h_function: HFunction, b0: f64, h: f64, phase: Phase) -> Self {
        Hapke {
            terms: [
                Term::spectrum("single-scattering", w.clone()),
                Term::lambda_inside("multiple-scattering"),
            ],
            w,
            h_function,
            b0: b0 as f32,
            h: h as f32,
            phase,
        }
    }

    /// B(g) = B₀ h / (h + tan(g/2)), tan(g/2) = |ω_i − ω_o|/|ω_i + ω_o|.
    fn surge(&self, wi: Vec3, wo: Vec3) -> f32 {
        if self.b0 == 0.0 {
            return 0.0;
        }
        let (s, d) = ((wi + wo).length(), (wi - wo).length());
        // B₀ h |s| / (h |s| + |d|): 0 at g = π (|s| = 0), B₀ at g = 0
        let b = self.b0 * self.h * s / (self.h * s + d);
        if b.is_finite() {
            return b;
        }
        // h beyond f32 (h = 1e300 is ∞ here): ∞/∞; the limit B₀/(1 + tan(g/2)/h)
        super::guard::fired();
        if !(s > 0.0) {
            0.0
        } else if d == 0.0 {
            self.b0
        } else {
            self.b0 / (1.0 + (d / s) / self.h)
        }
    }

    /// `1/(4π (μ₀ + μ))`.
    #[inline]
    fn norm(wi: Vec3, wo: Vec3) -> f32 {
        0.25 / PI / (wi.z + wo.z).max(MIN_COS_SUM)
    }

    /// The single-scattering term's geometric factor p(g)(1 + B(g))/(4π(μ₀ + μ)).
    fn single(&self, wi: Vec3, wo: Vec3) -> f32 {
        let cos_g = wi.dot(wo).clamp(-1.0, 1.0);
        self.phase.eval(cos_g) * (1.0 + self.surge(wi, wo)) * Self::norm(wi, wo)
    }

    /// `w (H(μ₀) H(μ) − 1)/(4π (μ₀ + μ))` per lane, from w(λ) already in `out`.
    fn multiple_in_place(&self, wi: Vec3, wo: Vec3, out: &mut [f32]) {
        let n = Self::norm(wi, wo);
        for v in out.iter_mut() {
            let w = *v;
            let hh = self.h_function.eval(wi.z, w) * self.h_function.eval(wo.z, w);
            *v = w * (hh - 1.0).max(0.0) * n;
        }
    }
}

impl Brdf for Hapke {
    fn id(&self) -> &'static str {
        "hapke"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let single = self.single(wi, wo);
        self.w.eval_lanes(lambda, out);
        let n = Self::norm(wi, wo);
        for v in out.iter_mut() {
            let w = *v;
            let hh = self.h_function.eval(wi.z, w) * self.h_function.eval(wo.z, w);
            *v = w * single + w * (hh - 1.0).max(0.0) * n;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let g = if both_above(wi, wo) { self.single(wi, wo) } else { 0.0 };
        out[0] = TermWeight { geometric: g, x: 0.0 };
        out[1] = TermWeight::default();
    }

    fn eval_term_lanes(&self, term: usize, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if term != 1 || !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        self.w.eval_lanes(lambda, out);
        self.multiple_in_place(wi, wo, out);
    }

    fn claims_energy_conservation(&self) -> bool {
        false
    }

    fn is_reciprocal(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::albedo::{Options, directional_albedo};
    use crate::brdf::{ParamValue, direction_deg};

    fn model(set: &[(&str, f64)], text: &[(&str, &str)]) -> Arc<dyn Brdf> {
        let mut v: Vec<(String, ParamValue)> =
            set.iter().map(|(k, x)| (k.to_string(), ParamValue::Float(*x))).collect();
        v.extend(text.iter().map(|(k, t)| (k.to_string(), ParamValue::Text(t.to_string()))));
        INFO.instantiate(v).unwrap()
    }

    #[test]
    fn surge_width_beyond_f32_takes_the_limit() {
        // h = 1e300 is ∞ in f32: B₀ h s/(h s + d) was ∞/∞ = NaN; the limit is B₀
        let wide = model(&[("h", 1e300), ("b0", 1.0)], &[]);
        let finite = model(&[("h", 1e30), ("b0", 1.0)], &[]);
        for (i, o, p) in [(30.0, 30.0, 180.0), (30.0, 40.0, 0.0), (0.0, 0.0, 0.0)] {
            let (wi, wo) = (direction_deg(i, 0.0), direction_deg(o, p));
            let (a, b) = (wide.eval_one(wi, wo, 550.0), finite.eval_one(wi, wo, 550.0));
            assert!(a.is_finite() && (a - b).abs() <= 1e-6 * b, "{i} {o} {p}: {a} vs {b}");
        }
    }

    #[test]
    fn h_functions_against_exact_chandrasekhar_h() {
        // the notes' sanity values for w = 0.9 (H₁₉₈₁, H₂₀₀₂ at x = 0.5 and 1)
        let close = |a: f32, b: f64| (a as f64 - b).abs() < 2e-5;
        assert!(close(HFunction::Hapke1981.eval(0.5, 0.9), 1.51949));
        assert!(close(HFunction::Hapke1981.eval(1.0, 0.9), 1.83772));
        assert!(close(HFunction::Hapke2002.eval(0.5, 0.9), 1.54451));
        assert!(close(HFunction::Hapke2002.eval(1.0, 0.9), 1.83615));
        let fx: serde_json::Value =
            serde_json::from_str(include_str!("../../tests/fixtures/brdf/hapke_h_exact.json")).unwrap();
        let (mut e81, mut e02) = (0.0f64, 0.0f64);
        for row in fx["table"].as_array().unwrap() {
            let w = row["w"].as_f64().unwrap() as f32;
            for (x, h) in row["x"].as_array().unwrap().iter().zip(row["h"].as_array().unwrap()) {
                let (x, h) = (x.as_f64().unwrap() as f32, h.as_f64().unwrap());
                e81 = e81.max((HFunction::Hapke1981.eval(x, w) as f64 - h).abs() / h);
                e02 = e02.max((HFunction::Hapke2002.eval(x, w) as f64 - h).abs() / h);
            }
        }
        assert!(e02 < 0.010 && e81 < 0.040, "max errors: hapke2002 {e02}, hapke1981 {e81}");
        assert!(e02 > 0.009 && e81 > 0.039, "the table should reach the known worst cases: {e02} {e81}");
    }

    #[test]
    fn phase_functions_have_unit_4pi_mean() {
        for p in [
            Phase::Hg1 { xi: 0.0 },
            Phase::Hg1 { xi: -0.6 },
            Phase::Hg1 { xi: 0.8 },
            Phase::Hg2 { b: 0.5, c: 0.7 },
        ] {
            // (1/4π) ∫ p dΩ = (1/2) ∫₋₁¹ p(cos g) d cos g, midpoint rule
            let n = 400_000;
            let m: f64 =
                (0..n).map(|k| p.eval((-1.0 + (2 * k + 1) as f64 / n as f64) as f32) as f64).sum::<f64>()
                    / n as f64;
            assert!((m - 1.0).abs() < 1e-3, "{p:?}: {m}");
        }
        // sign conventions: ξ > 0 forward (g = π), c > 0 backward (g = 0)
        assert!(Phase::Hg1 { xi: 0.5 }.eval(-1.0) > Phase::Hg1 { xi: 0.5 }.eval(1.0));
        assert!(Phase::Hg2 { b: 0.5, c: 0.5 }.eval(1.0) > Phase::Hg2 { b: 0.5, c: 0.5 }.eval(-1.0));
    }

    #[test]
    fn opposition_surge_is_b0_at_retro_and_half_at_tan_g2_equal_h() {
        let (w, b0, h) = (0.6, 1.5, 0.05);
        let with = model(&[("albedo", w), ("b0", b0), ("h", h), ("xi", 0.0)], &[]);
        let without = model(&[("albedo", w), ("b0", 0.0), ("h", h), ("xi", 0.0)], &[]);
        let wi = direction_deg(40.0, 30.0);
        let surge = |wo: Vec3| {
            let d = with.eval_one(wi, wo, 550.0) - without.eval_one(wi, wo, 550.0);
            // isotropic p = 1: the difference is w B(g) / (4π (μ₀ + μ))
            d as f64 * 4.0 * std::f64::consts::PI * (wi.z + wo.z) as f64 / w
        };
        assert!((surge(wi) - b0).abs() < 1e-5 * b0, "{}", surge(wi));
        let g = 2.0 * h.atan(); // tan(g/2) = h
        let wo = direction_deg(40.0 + g.to_degrees(), 30.0);
        assert!((surge(wo) - b0 / 2.0).abs() < 1e-4, "{}", surge(wo));
    }

    #[test]
    fn isotropic_albedo_is_chandrasekhars_one_minus_gamma_h() {
        // with p ≡ 1 and B₀ = 0 the IMSA is the exact half-space solution when H is exact, whose
        // directional albedo is A(μ₀) = 1 − √(1−w) H(μ₀) (Chandrasekhar 1950, ch. V). With the
        // approximate H the integrated albedo misses it by the amounts measured here (largest:
        // hapke2002 −0.0144 at w = 1, hapke1981 +0.040 at w = 1, θ_i = 0).
        let fx: serde_json::Value =
            serde_json::from_str(include_str!("../../tests/fixtures/brdf/hapke_h_exact.json")).unwrap();
        let exact_h = |w: f64, x: f64| -> f64 {
            let row = fx["table"].as_array().unwrap().iter().find(|r| r["w"].as_f64() == Some(w)).unwrap();
            let i = row["x"].as_array().unwrap().iter().position(|v| v.as_f64() == Some(x)).unwrap();
            row["h"][i].as_f64().unwrap()
        };
        let opts = Options::default();
        for (hf, tol) in [("hapke2002", 0.016), ("hapke1981", 0.045)] {
            for w in [0.5, 0.9, 1.0] {
                let b = model(&[("albedo", w), ("b0", 0.0), ("xi", 0.0)], &[("h_function", hf)]);
                for (th, mu0) in [(0.0, 1.0), (60.0, 0.5)] {
                    let a = directional_albedo(b.as_ref(), direction_deg(th, 0.0), &[550.0], &opts).value[0];
                    let expect = 1.0 - (1.0 - w).sqrt() * exact_h(w, mu0);
                    assert!((a - expect).abs() < tol, "{hf} w={w} θ={th}: {a} vs {expect}");
                }
            }
        }
        // why there is no energy claim: w = 1 with H₁₉₈₁ reflects more than it receives
        let b = model(&[("albedo", 1.0), ("b0", 0.0), ("xi", 0.0)], &[("h_function", "hapke1981")]);
        let a = directional_albedo(b.as_ref(), direction_deg(0.0, 0.0), &[550.0], &opts).value[0];
        assert!(a > 1.0, "{a}");
    }

    #[test]
    fn phase_parameters_must_match_the_phase_function() {
        let e = INFO.instantiate(vec![("b".into(), ParamValue::Float(0.3))]).unwrap_err();
        assert!(e.to_string().contains("hg2"), "{e}");
        let e = INFO
            .instantiate(vec![
                ("phase".into(), ParamValue::Text("hg2".into())),
                ("xi".into(), ParamValue::Float(0.1)),
            ])
            .unwrap_err();
        assert!(e.to_string().contains("not `xi`"), "{e}");
    }
}
