//! Strauss 1990: smoothness, metalness and transparency for animators.
//!
//! P. S. Strauss, "A realistic lighting model for computer animators", IEEE Computer Graphics
//! and Applications 10(6), 56–64, 1990. Inputs: colour C(λ), smoothness s, metalness m and
//! transparency t, all in [0, 1]. With x_i = θ_i/(π/2) and x_o = θ_o/(π/2) the **normalised
//! angles** (not cosines) and r̂ the mirror direction of ω_i:
//!
//! ```text
//! Q_d = (n·ω_i) d r_d C          d = 1 − m s,  r_d = (1 − s³)(1 − t)
//! Q_s = (r̂·ω_o)^h r_j C_s        h = 3/(1 − s)
//! r_n = (1 − t) − r_d,  j = F(x_i) G(x_i) G(x_o),  r_j = min(1, r_n + (r_n + k_j) j)
//! C_s = C_w + m (1 − F(x_i)) (C − C_w),  C_w = 1 (white)
//! F(x) = [1/(x − k_f)² − 1/k_f²] / [1/(1 − k_f)² − 1/k_f²]
//! G(x) = [1/(1 − k_g)² − 1/(x − k_g)²] / [1/(1 − k_g)² − 1/k_g²]
//! k_f = 1.12, k_g = 1.01, k_j = 0.1
//! ```
//!
//! F rises from F(0) = 0 to F(1) = 1 (a Fresnel-like grazing boost), G falls from G(0) = 1 to
//! G(1) = 0 (shadowing). Metalness tints the highlight with the surface colour except near
//! grazing incidence, where F → 1 turns it white. Q_s carries no (n·ω_i), as in the paper and
//! 3ds Max's Strauss shader (shrimp multiplies it in).
//!
//! **As a BRDF** (conventions §3, L_o = f_r E, E = I cosθ_i): Q is the reflected fraction of
//! the light's intensity, and prism takes `f_r = Q / (π n·ω_i)`. The π makes C a reflectance:
//! the diffuse part is `d r_d C/π`, a Lambertian of albedo d r_d C ≤ 1. The specular part is
//! `(r̂·ω_o)^h r_j C_s / (π n·ω_i)`.
//!
//! Claims: Strauss's is an intensity model, not a physical BRDF. The 1/(n·ω_i) of the specular
//! part and j's dependence on x_i and x_o make it **non-reciprocal**, and its directional albedo
//! is unbounded as θ_i → 90°, so it makes **no energy-conservation claim** (like the lecture's
//! Phong).
//!
//! Transparency only reduces the reflected parts here (through r_d and r_n); Strauss's
//! transmitted term is not a reflection. At s = 1 the exponent is infinite (a mirror, invisible
//! to point lights): prism caps h at 10⁷ (h = 3/max(1 − s, 3·10⁻⁷); 3ds Max caps it at 600).
//! `(r̂·ω_o)^h` is [`cos_pow_between`] (no cancellation near the peak) and n·ω_i is floored at
//! [`MIN_COS_LECTURE`] so f_r stays finite at grazing.
//!
//! Declared terms: `diffuse` = C(λ) × d r_d/π (omitted when d r_d = 0), `specular-white` =
//! 1 × S (1 − m (1 − F(x_i))), `specular-colour` = C(λ) × S m (1 − F(x_i)) (omitted when m = 0),
//! S = (r̂·ω_o)^h r_j/(π n·ω_i). Separable.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use glam::Vec3;

use super::phong::{MIN_COS_LECTURE, cos_pow_between};
use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above, reflect};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Strauss's constants.
pub const K_F: f64 = 1.12;
/// Strauss's k_g (Fresnel-like curve).
pub const K_G: f64 = 1.01;
/// Strauss's k_j (the off-specular peak).
pub const K_J: f64 = 0.1;
/// Largest highlight exponent h (reached for s ≥ 1 − 3·10⁻⁷).
pub const H_MAX: f64 = 1e7;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "strauss",
    name: "Strauss 1990",
    citation: "P. S. Strauss, A realistic lighting model for computer animators, IEEE Computer Graphics and \
               Applications 10(6), 56-64, 1990",
    summary: "animator's model: colour, smoothness, metalness, transparency with Strauss's F, G, j; \
              f = Q/(pi n.l); non-reciprocal, no energy claim",
    params: &[
        ParamSpec::spectrum(
            "color",
            0.7,
            (0.0, 1.0),
            "C, surface colour (diffuse colour, metal highlight colour)",
        ),
        ParamSpec::float(
            "smoothness",
            0.5,
            "1",
            (0.0, 1.0),
            "s: 0 dull, 1 mirror; highlight exponent h = 3/(1 − s)",
        ),
        ParamSpec::float(
            "metalness",
            0.0,
            "1",
            (0.0, 1.0),
            "m: tints the highlight with C; the diffuse part scales with d = 1 − m s",
        ),
        ParamSpec::float(
            "transparency",
            0.0,
            "1",
            (0.0, 1.0),
            "t: r_d and r_n scale with (1 − t) (no transmitted term)",
        ),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(Strauss::new(
        p.spectrum("color"),
        p.float("smoothness"),
        p.float("metalness"),
        p.float("transparency"),
    )))
}

/// Strauss's Fresnel-like F of the normalised angle x ∈ [0, 1].
pub fn fresnel_f(x: f64) -> f64 {
    let d = x - K_F;
    (1.0 / (d * d) - 1.0 / (K_F * K_F)) / (1.0 / ((1.0 - K_F) * (1.0 - K_F)) - 1.0 / (K_F * K_F))
}

/// Strauss's shadowing G of the normalised angle x ∈ [0, 1].
pub fn shadow_g(x: f64) -> f64 {
    let d = x - K_G;
    let a = 1.0 / ((1.0 - K_G) * (1.0 - K_G));
    (a - 1.0 / (d * d)) / (a - 1.0 / (K_G * K_G))
}

/// The normalised angle θ/(π/2) of a direction with cosθ = `c` (clamped to [0, 1]).
#[inline]
pub fn normalised_angle(c: f64) -> f64 {
    c.clamp(0.0, 1.0).acos() / FRAC_PI_2
}

/// The Strauss model.
#[derive(Clone, Debug)]
pub struct Strauss {
    color: Spectrum,
    m: f64,
    h: f32,
    /// d r_d / π.
    diffuse: f64,
    /// r_n.
    rn: f64,
    terms: Vec<Term>,
}

impl Strauss {
    /// The model with `color`, smoothness `s`, metalness `m` and transparency `t`.
    pub fn new(color: Spectrum, s: f64, m: f64, t: f64) -> Self {
        let rd = (1.0 - s * s * s) * (1.0 - t);
        let d = 1.0 - m * s;
        let rn = (1.0 - t) - rd;
        let h = (3.0 / (1.0 - s).max(3.0 / H_MAX)) as f32;
        let diffuse = d * rd / PI;
        let mut terms = Vec::new();
        if diffuse > 0.0 {
            terms.push(Term::spectrum("diffuse", color.clone()));
        }
        terms.push(Term::spectrum("specular-white", Spectrum::Constant(1.0)));
        if m > 0.0 {
            terms.push(Term::spectrum("specular-colour", color.clone()));
        }
        Strauss { color, m, h, diffuse, rn, terms }
    }

    /// `(S, m (1 − F(x_i)))`: the specular term's λ-independent factor and the colour weight of
    /// C_s = 1 + m (1 − F(x_i)) (C − 1) (both directions above).
    #[inline]
    fn specular(&self, wi: Vec3, wo: Vec3) -> (f64, f64) {
        let li = wi.as_dvec3().length();
        let lo = wo.as_dvec3().length();
        let (xi, xo) = (normalised_angle(wi.z as f64 / li), normalised_angle(wo.z as f64 / lo));
        let fi = fresnel_f(xi);
        let j = fi * shadow_g(xi) * shadow_g(xo);
        let rj = (self.rn + (self.rn + K_J) * j).min(1.0);
        let lobe = cos_pow_between(reflect(wi), wo, self.h) as f64;
        let cos_i = ((wi.z as f64) / li).max(MIN_COS_LECTURE as f64);
        (lobe * rj / (PI * cos_i), self.m * (1.0 - fi))
    }
}

impl Brdf for Strauss {
    fn id(&self) -> &'static str {
        "strauss"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let (s, tint) = self.specular(wi, wo);
        for (o, &l) in out.iter_mut().zip(lambda) {
            let c = self.color.eval(l as f64);
            let cs = 1.0 + tint * (c - 1.0);
            *o = (self.diffuse * c + s * cs) as f32;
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
        let (s, tint) = self.specular(wi, wo);
        let mut k = 0;
        if self.diffuse > 0.0 {
            out[0].geometric = self.diffuse as f32;
            k = 1;
        }
        out[k].geometric = (s * (1.0 - tint)) as f32;
        if self.m > 0.0 {
            out[k + 1].geometric = (s * tint) as f32;
        }
    }

    fn claims_energy_conservation(&self) -> bool {
        false
    }

    fn is_reciprocal(&self) -> bool {
        false
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        (self.diffuse > 0.0).then(|| self.color.scaled(self.diffuse * PI))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ParamValue, direction_deg};

    fn model(c: f64, s: f64, m: f64, t: f64) -> Arc<dyn Brdf> {
        INFO.instantiate(
            [("color", c), ("smoothness", s), ("metalness", m), ("transparency", t)]
                .iter()
                .map(|(k, v)| (k.to_string(), ParamValue::Float(*v)))
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn f_and_g_end_points() {
        assert!(fresnel_f(0.0).abs() < 1e-15 && (fresnel_f(1.0) - 1.0).abs() < 1e-12);
        assert!((shadow_g(0.0) - 1.0).abs() < 1e-12 && shadow_g(1.0).abs() < 1e-12);
        // the angle, not the cosine: normal incidence is x = 0
        assert_eq!(normalised_angle(1.0), 0.0);
        assert!((normalised_angle(0.0) - 1.0).abs() < 1e-15);
        assert!((normalised_angle(0.5) - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn worked_configuration_by_hand() {
        // C = 0.8, s = 0.5, m = 0.5, t = 0; θ_i = 60° (x_i = 2/3), ω_o the mirror direction
        // (r̂·ω_o = 1, x_o = 2/3). By hand (docs/models.md, `strauss`):
        //   r_d = (1 − 0.125)(1 − 0) = 0.875, d = 1 − 0.25 = 0.75, r_n = 1 − 0.875 = 0.125, h = 6
        //   F(2/3) = (1/0.453333² − 1/1.12²)/(1/0.12² − 1/1.12²) = (4.865917 − 0.797194)/68.647251
        //          = 0.0592700
        //   G(2/3) = (1/0.01² − 1/0.343333²)/(1/0.01² − 1/1.01²) = (10000 − 8.483503)/9999.019704
        //          = 0.9992497
        //   j = F G G = 0.0591811,  r_j = 0.125 + 0.225 j = 0.1383158
        //   C_s = 1 + 0.5 (1 − F)(0.8 − 1) = 0.9059270
        //   Q_s = 1⁶ · r_j · C_s = 0.1253040,  Q_d = cos60° · 0.75 · 0.875 · 0.8 = 0.2625
        //   f_r = (Q_d + Q_s)/(π cos60°) = 0.3878040/1.5707963 = 0.2468837
        //   (tools/oracles/strauss_oracle.py, 30 digits: 0.24688367)
        let b = model(0.8, 0.5, 0.5, 0.0);
        let wi = direction_deg(60.0, 0.0);
        let wo = reflect(wi);
        let got = b.eval_one(wi, wo, 550.0) as f64;
        assert!((got - 0.2468837).abs() < 1e-6, "{got}");
        // 10° off the mirror: the lobe (cos 10°)^6 scales Q_s only (x_o = 70/90 changes G a little)
        let wo = direction_deg(70.0, 180.0);
        let xo = 70.0 / 90.0;
        let fi = fresnel_f(2.0 / 3.0);
        let rj = 0.125 + 0.225 * fi * shadow_g(2.0 / 3.0) * shadow_g(xo);
        let want = (0.2625 + 10f64.to_radians().cos().powi(6) * rj * (1.0 - 0.1 * (1.0 - fi))) / (PI * 0.5);
        let got = b.eval_one(wi, wo, 550.0) as f64;
        assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
    }

    #[test]
    fn metal_highlight_takes_the_colour_plastic_stays_white() {
        let c = crate::spectrum::Spectrum::tabulated(
            crate::spectrum::Tabulated::new(
                vec![450.0, 650.0],
                vec![0.2, 0.9],
                crate::spectrum::OutOfRange::Clamp,
            )
            .unwrap(),
        );
        let mk = |m: f64| {
            INFO.instantiate(vec![
                ("color".into(), ParamValue::Spectrum(c.clone())),
                ("smoothness".into(), ParamValue::Float(0.9)),
                ("metalness".into(), ParamValue::Float(m)),
            ])
            .unwrap()
        };
        let wi = direction_deg(30.0, 0.0);
        let (metal, plastic) = (mk(1.0), mk(0.0));
        // the highlight alone: f at the mirror minus f far off the lobe (the diffuse part is
        // the same in every direction)
        let off = direction_deg(80.0, 90.0);
        let spec = |b: &Arc<dyn Brdf>, l: f32| b.eval_one(wi, reflect(wi), l) - b.eval_one(wi, off, l);
        let ratio = |b: &Arc<dyn Brdf>| spec(b, 650.0) / spec(b, 450.0);
        // metal at 30°: C_s = F + (1 − F) C with F(1/3) = 0.0145: nearly C's 4.5× ratio;
        // plastic: C_s = 1, a white highlight
        assert!(ratio(&metal) > 4.0, "{}", ratio(&metal));
        assert!((ratio(&plastic) - 1.0).abs() < 1e-5, "{}", ratio(&plastic));
        assert!(metal.terms().len() == 3 && plastic.terms().len() == 2);
    }

    #[test]
    fn finite_at_grazing_and_at_s_one() {
        let b = model(1.0, 1.0, 0.0, 0.0);
        let g = Vec3::new(1.0, 0.0, 1e-38);
        let v = b.eval_one(g, reflect(g), 500.0);
        assert!(v.is_finite() && v >= 0.0, "{v}");
        assert!(!b.is_reciprocal() && !b.claims_energy_conservation());
    }
}
