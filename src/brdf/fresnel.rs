//! Fresnel reflectance for microfacet models: the exact unpolarised dielectric formula, Cook &
//! Torrance's printed form of it, Schlick's approximation, and spectral wrappers
//! ([`ScalarSpectral`] of x = cosθ_d) for a dispersive η. The exact conductor Fresnel is `brdf::conductor`.
//!
//! Exact dielectric (Born & Wolf, *Principles of Optics*, §1.5), relative index η = n_t/n_i,
//! c = cosθ_i, Snell sin²θ_t = (1 − c²)/η²:
//! `r_s = (c − η cosθ_t)/(c + η cosθ_t)`, `r_p = (η c − cosθ_t)/(η c + cosθ_t)`,
//! `F = (r_s² + r_p²)/2`, and F = 1 beyond the critical angle when η < 1 (total internal
//! reflection). Cook & Torrance 1982 eq. (7) write the same function as
//! `F = ½ (g−c)²/(g+c)² [1 + (c(g+c)−1)²/(c(g−c)+1)²]`, g² = η² + c² − 1.

use std::sync::Arc;

use super::ScalarSpectral;
use crate::spectrum::Spectrum;

/// Exact unpolarised Fresnel reflectance of a dielectric interface.
///
/// `cos_i` is the cosine between the incident direction and the normal on the incident side;
/// a negative value means the light arrives from the other side (η is then inverted, as in
/// Mitsuba 3's `fresnel`). `eta` = n_transmitted / n_incident for `cos_i ≥ 0`.
pub fn dielectric(cos_i: f64, eta: f64) -> f64 {
    let (c, eta) = if cos_i < 0.0 { (-cos_i, 1.0 / eta) } else { (cos_i, eta) };
    let c = c.min(1.0);
    if eta == 1.0 {
        return 0.0;
    }
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0; // total internal reflection
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Cook & Torrance 1982 eq. (7) (η relative, c = cosθ_d ≥ 0). Identical to [`dielectric`].
pub fn dielectric_cook_torrance(c: f64, eta: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    let g2 = eta * eta + c * c - 1.0;
    if g2 <= 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let (a, b) = (g - c, g + c);
    if b == 0.0 {
        return 1.0;
    }
    let t = (c * b - 1.0) / (c * a + 1.0);
    0.5 * (a * a) / (b * b) * (1.0 + t * t)
}

/// Normal-incidence reflectance of a dielectric: ((η−1)/(η+1))².
pub fn f0_of_eta(eta: f64) -> f64 {
    ((eta - 1.0) / (eta + 1.0)).powi(2)
}

/// Cook & Torrance's inversion of [`f0_of_eta`]: η = (1 + √F0)/(1 − √F0) (F0 < 1).
pub fn eta_of_f0(f0: f64) -> f64 {
    let s = f0.clamp(0.0, 0.999_999_9).sqrt();
    (1.0 + s) / (1.0 - s)
}

/// Schlick's approximation (Schlick 1994 eq. 15) lives with his BRDF in [`super::schlick`].
pub use super::schlick::{fresnel_schlick as schlick, schlick_weight};

/// `f = F(cosθ_d, η(λ))·spec + rd(λ)/π`, the shared shape of Torrance–Sparrow 1967 and
/// Blinn 1977: `lobe` is the model's `(spec, cosθ_d)` (None below either horizon).
pub(super) fn fresnel_lobe_eval(
    lobe: Option<(f64, f64)>,
    eta: &Spectrum,
    rd: &Spectrum,
    lambda: &[f32],
    out: &mut [f32],
) {
    let Some((spec, cos_d)) = lobe else {
        out.fill(0.0);
        return;
    };
    for (o, &l) in out.iter_mut().zip(lambda) {
        let f = dielectric(cos_d, eta.eval(l as f64));
        *o = (f * spec + rd.eval(l as f64) / std::f64::consts::PI) as f32;
    }
}

/// The declared terms of [`fresnel_lobe_eval`]: the specular term (F folded into its weight for
/// a constant η, else an `OfScalar` of x = cosθ_d) and, when present, the diffuse `rd/π`.
pub(super) fn fresnel_lobe_weights(
    lobe: Option<(f64, f64)>,
    eta: &Spectrum,
    diffuse: bool,
    out: &mut [super::TermWeight],
) {
    use super::TermWeight;
    out.fill(TermWeight::default());
    let Some((spec, cos_d)) = lobe else { return };
    let x = cos_d as f32;
    out[0] = match eta.as_constant() {
        Some(e) => TermWeight { geometric: (spec * dielectric(cos_d, e)) as f32, x },
        None => TermWeight { geometric: spec as f32, x },
    };
    if diffuse {
        out[1] = TermWeight { geometric: std::f32::consts::FRAC_1_PI, x: 0.0 };
    }
}

/// Dielectric Fresnel with a wavelength-dependent η(λ), as a function of x = cosθ_d.
#[derive(Clone, Debug)]
pub struct DielectricFresnel {
    /// Relative index of refraction η(λ).
    pub eta: Spectrum,
}

impl ScalarSpectral for DielectricFresnel {
    fn describe(&self) -> String {
        match self.eta.as_constant() {
            Some(e) => format!("dielectric-fresnel(eta={e})"),
            None => "dielectric-fresnel(eta(λ))".to_string(),
        }
    }

    fn eval(&self, x: f64, lambda_nm: f64) -> f64 {
        dielectric(x, self.eta.eval(lambda_nm))
    }
}

/// Cook & Torrance's metal recipe: η(λ) derived from a normal-incidence reflectance F0(λ)
/// (the extinction coefficient is ignored), then the exact dielectric formula.
#[derive(Clone, Debug)]
pub struct DielectricFresnelFromF0 {
    /// Normal-incidence reflectance F0(λ) in [0, 1).
    pub f0: Spectrum,
}

impl ScalarSpectral for DielectricFresnelFromF0 {
    fn describe(&self) -> String {
        "dielectric-fresnel(eta from f0(λ))".to_string()
    }

    fn eval(&self, x: f64, lambda_nm: f64) -> f64 {
        dielectric_cook_torrance(x, eta_of_f0(self.f0.eval(lambda_nm)))
    }
}

/// Convenience constructor for a spectral dielectric factor.
pub fn dielectric_spectral(eta: Spectrum) -> Arc<dyn ScalarSpectral> {
    Arc::new(DielectricFresnel { eta })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_and_grazing() {
        for eta in [1.1, 1.5, 2.4, 0.6] {
            assert!((dielectric(1.0, eta) - f0_of_eta(eta)).abs() < 1e-15);
            assert!((dielectric(0.0, eta) - 1.0).abs() < 1e-15);
        }
        assert_eq!(dielectric(0.7, 1.0), 0.0);
    }

    #[test]
    fn total_internal_reflection_beyond_the_critical_angle() {
        let eta: f64 = 1.0 / 1.5;
        let crit = eta.asin(); // sinθ_c = η
        assert_eq!(dielectric((crit + 1e-6).cos(), eta), 1.0);
        assert!(dielectric((crit - 1e-3).cos(), eta) < 1.0);
        // from inside with a negative cosine = 1/η from outside
        assert_eq!(dielectric(-0.3, 1.5), dielectric(0.3, 1.0 / 1.5));
    }

    #[test]
    fn cook_torrance_form_equals_exact_form() {
        for eta in [1.2, 1.5, 3.0, 0.8] {
            for i in 0..=100 {
                let c = (i as f64 + 0.37) / 100.37; // off the critical angle's rounding edge
                let (a, b) = (dielectric(c, eta), dielectric_cook_torrance(c, eta));
                assert!((a - b).abs() < 1e-12, "eta={eta} c={c}: {a} {b}");
            }
        }
    }

    #[test]
    fn stokes_relation_and_monotone_for_eta_above_one() {
        // Transmittance through an interface is the same both ways: 1 − F(θ_i, η) = 1 − F(θ_t, 1/η)
        let eta: f64 = 1.5;
        for i in 1..100 {
            let ci = i as f64 / 100.0;
            let st2 = (1.0 - ci * ci) / (eta * eta);
            let ct = (1.0 - st2).sqrt();
            assert!((dielectric(ci, eta) - dielectric(ct, 1.0 / eta)).abs() < 1e-12);
        }
        let mut prev = 1.0;
        for i in 0..=100 {
            let f = dielectric(i as f64 / 100.0, eta);
            assert!(f <= prev + 1e-15);
            prev = f;
        }
    }

    #[test]
    fn f0_roundtrip_and_schlick_limits() {
        for f0 in [0.0, 0.04, 0.5, 0.95] {
            assert!((f0_of_eta(eta_of_f0(f0)) - f0).abs() < 1e-9);
            assert!((schlick(f0, 1.0) - f0).abs() < 1e-15);
            assert_eq!(schlick(f0, 0.0), 1.0);
        }
        assert!((schlick_weight(0.5) - 0.03125).abs() < 1e-15);
    }
}
