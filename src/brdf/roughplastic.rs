//! Mitsuba 3's `roughplastic`: a diffuse base under a rough dielectric coating.
//!
//! W. Jakob et al., Mitsuba 3 renderer, `src/bsdfs/roughplastic.cpp` (2022), after
//! Weidlich & Wilkie, "Arbitrarily layered micro-facet surfaces", GRAPHITE 2007, and the
//! microfacet model of Walter et al., EGSR 2007. With η = int_ior/ext_ior:
//!
//! `f = k_s(λ) F(cosθ_d, η) D(h) G(ω_i, ω_o) / (4 cosθ_i cosθ_o)`
//! `  + ρ'(λ) · (1/π) · (1/η²) · T(cosθ_i) · T(cosθ_o)`,
//!
//! * D Beckmann or GGX (isotropic α), G Smith separable with Mitsuba's rational Beckmann G1;
//!   k_s = `specular_reflectance` (1 for physical realism);
//! * T(μ) = 1 − (directional albedo of the rough interface seen from outside) is the external
//!   transmittance, tabulated like Mitsuba at 64 nodes μ_k = max(1e-6, k/63) and interpolated
//!   linearly: `T(μ) = ∫ D_μ(m) (1 − F(ω·m, η)) G1(ω_t, m) dm` over the visible normals
//!   `D_μ(m) = G1(ω, m) max(0, ω·m) D(m)/μ`, ω_t the refracted direction;
//! * ρ' = ρ/(1 − R_int) (`nonlinear = false`) or ρ/(1 − ρ R_int) (`nonlinear = true`), with
//!   R_int the coating's internal diffuse reflectance: the same integral from inside (η → 1/η,
//!   reflection, total internal reflection included) averaged over the hemisphere,
//!   `R_int = 2 ∫ R(μ) μ dμ`. `internal_reflectance = mitsuba` uses Mitsuba's rule for it, the
//!   plain mean `2 · mean_k R(μ_k) μ_k` over the 64 table nodes (≈ 1 % lower than the integral);
//!   `exact` integrates it (Gauss–Legendre in μ).
//!
//! prism evaluates the inner integrals over m to convergence (Gauss–Legendre split at the kinks:
//! the visibility cut ω·m = 0, the critical angle, the reflected direction's horizon), not with
//! Mitsuba's 32² / 128² Gauss–Legendre over its visible-normal sampling map; the difference,
//! Mitsuba's quadrature error, is ≤ ~2e-3 relative in the diffuse part (see
//! `tests/brdf_oracles_microfacet.rs`). `specular_sampling_weight` only steers sampling: it has
//! no effect on `eval`. Anisotropic roughness is not supported (as in Mitsuba).
//!
//! Terms: `specular` = k_s(λ) × F D G/(4 cosθ_i cosθ_o); `diffuse` = ρ(λ) × T_i T_o/(π η² (1 − R_int))
//! (linear) or an `OfScalar` factor ρ/(1 − ρ R_int) × T_i T_o/(π η²) (nonlinear). Reciprocal.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::cook_torrance::{CookTorrance, CookTorranceConfig, CtFresnel, Normalization};
use super::fresnel;
use super::microfacet::{Distribution, G1Form, Masking, Ndf, NdfKind, gauss_legendre};
use super::plastic::{NonlinearDiffuse, coating_params, eta_from};
use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Table resolution (Mitsuba's `MI_ROUGH_TRANSMITTANCE_RES`).
pub const TABLE_RES: usize = 64;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "roughplastic",
    name: "Rough plastic (Mitsuba 3)",
    citation: "W. Jakob et al., Mitsuba 3, src/bsdfs/roughplastic.cpp, 2022; A. Weidlich, A. Wilkie, \
               Arbitrarily layered micro-facet surfaces, GRAPHITE 2007; B. Walter et al., EGSR 2007",
    summary: "diffuse base under a rough dielectric coating (Beckmann/GGX), with the coating's tabulated \
              transmittance and internal reflectance",
    params: &[
        ParamSpec::choice("distribution", &["beckmann", "ggx"], "beckmann", "D of the coating"),
        ParamSpec::float(
            "alpha",
            0.1,
            "1",
            (0.0, f64::INFINITY),
            "α, coating roughness (rms slope for Beckmann)",
        )
        .positive(),
        coating_params::INT_IOR,
        coating_params::EXT_IOR,
        coating_params::DIFFUSE,
        coating_params::SPECULAR,
        coating_params::NONLINEAR,
        ParamSpec::choice(
            "internal_reflectance",
            &["mitsuba", "exact"],
            "mitsuba",
            "R_int: Mitsuba's 64-node mean, or the integral 2∫R(μ)μ dμ",
        ),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let eta = eta_from(p)?;
    let kind = if p.choice("distribution") == "ggx" { NdfKind::Ggx } else { NdfKind::Beckmann };
    Ok(Arc::new(RoughPlastic::new(
        Ndf::isotropic(kind, p.float("alpha")),
        eta,
        p.spectrum("diffuse_reflectance"),
        p.spectrum("specular_reflectance"),
        p.bool("nonlinear"),
        p.choice("internal_reflectance") == "exact",
    )))
}

/// Mitsuba 3's rough plastic.
#[derive(Clone, Debug)]
pub struct RoughPlastic {
    coating: CookTorrance,
    eta: f64,
    rho: Spectrum,
    ks: Spectrum,
    nonlinear: bool,
    /// T(μ_k), k = 0..63.
    transmittance: Vec<f64>,
    internal_reflectance: f64,
    terms: [Term; 2],
}

impl RoughPlastic {
    /// The model from its parameters (see [`INFO`]).
    pub fn new(
        ndf: Ndf,
        eta: f64,
        rho: Spectrum,
        ks: Spectrum,
        nonlinear: bool,
        exact_internal: bool,
    ) -> Self {
        let coating = CookTorrance::with_id(
            "roughplastic",
            CookTorranceConfig {
                distribution: Distribution::Single(ndf),
                masking: Masking::SmithSeparable,
                g1: G1Form::MitsubaRational,
                normalization: Normalization::Walter2007,
                fresnel: CtFresnel::Dielectric(eta),
                s: 1.0,
                d: 0.0,
                rd: Spectrum::Constant(0.0),
            },
        );
        // The integrals at the nodes are independent: they run on the current rayon pool (the
        // CLI loads a scene inside one sized by `--threads`), and the sums below add the
        // collected values in node order, so the bits do not depend on the thread count.
        let integrals = |mus: &[f64], eta: f64, reflect: bool| -> Vec<f64> {
            mus.par_iter().map(|&mu| coating_integral(&ndf, mu, eta, reflect)).collect()
        };
        let nodes: Vec<f64> = (0..TABLE_RES).map(|k| (k as f64 / (TABLE_RES - 1) as f64).max(1e-6)).collect();
        let transmittance = integrals(&nodes, eta, false);
        let internal_reflectance = if exact_internal {
            let (x, w) = gauss_legendre(48);
            let mus: Vec<f64> = x.iter().map(|x| 0.5 * (x + 1.0)).collect();
            let r = integrals(&mus, 1.0 / eta, true);
            w.iter().zip(&mus).zip(&r).map(|((w, mu), r)| 0.5 * w * 2.0 * r * mu).sum()
        } else {
            let r = integrals(&nodes, 1.0 / eta, true);
            2.0 * nodes.iter().zip(&r).map(|(mu, r)| r * mu).sum::<f64>() / TABLE_RES as f64
        };
        let diffuse = if nonlinear {
            Term::of_scalar(
                "diffuse",
                Arc::new(NonlinearDiffuse { rho: rho.clone(), r_int: internal_reflectance }),
            )
        } else {
            Term::spectrum("diffuse", rho.clone())
        };
        RoughPlastic {
            coating,
            eta,
            rho,
            terms: [Term::spectrum("specular", ks.clone()), diffuse],
            ks,
            nonlinear,
            transmittance,
            internal_reflectance,
        }
    }

    /// External transmittance T(μ), linearly interpolated in the 64-node table (as Mitsuba).
    pub fn transmittance(&self, mu: f64) -> f64 {
        let x = mu.clamp(0.0, 1.0) * (TABLE_RES - 1) as f64;
        let i = (x as usize).min(TABLE_RES - 2);
        let t = x - i as f64;
        (1.0 - t) * self.transmittance[i] + t * self.transmittance[i + 1]
    }

    /// R_int, the internal diffuse reflectance of the coating.
    pub fn internal_reflectance(&self) -> f64 {
        self.internal_reflectance
    }

    /// (specular geometric weight F D G/(4 cos cos), diffuse geometric weight without ρ').
    fn weights(&self, wi: Vec3, wo: Vec3) -> Option<(f64, f64)> {
        self.weights_of_lobe(self.coating.lobe(wi, wo)?, wi, wo)
    }

    /// [`RoughPlastic::weights`] from the coating's lobe `(D G/(4 cos cos), cosθ_d)` at the pair.
    fn weights_of_lobe(&self, (lobe, cos_d): (f64, f64), wi: Vec3, wo: Vec3) -> Option<(f64, f64)> {
        let spec = lobe * fresnel::dielectric(cos_d, self.eta);
        let t = self.transmittance(wi.z as f64) * self.transmittance(wo.z as f64);
        Some((spec, t / (PI * self.eta * self.eta)))
    }
}

impl RoughPlastic {
    /// The two terms' weights from [`RoughPlastic::weights`] (`None`: both 0).
    fn fill_weights(&self, weights: Option<(f64, f64)>, out: &mut [TermWeight]) {
        out.fill(TermWeight::default());
        if let Some((spec, diff)) = weights {
            out[0].geometric = spec as f32;
            out[1].geometric =
                if self.nonlinear { diff as f32 } else { (diff / (1.0 - self.internal_reflectance)) as f32 };
        }
    }
}

impl Brdf for RoughPlastic {
    fn id(&self) -> &'static str {
        "roughplastic"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        let Some((spec, diff)) = self.weights(wi, wo) else {
            out.fill(0.0);
            return;
        };
        for (o, &l) in out.iter_mut().zip(lambda) {
            let rho = self.rho.eval(l as f64);
            let r = if self.nonlinear { rho * self.internal_reflectance } else { self.internal_reflectance };
            *o = (self.ks.eval(l as f64) * spec + rho / (1.0 - r) * diff) as f32;
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        self.fill_weights(self.weights(wi, wo), out);
    }

    fn term_weights_lanes(&self, wi: &[Vec3], wo: &[Vec3], out: &mut [[TermWeight; super::LANES]]) {
        let lobes = self.coating.lobe_lanes(wi, wo);
        for i in 0..wi.len().min(wo.len()).min(super::LANES) {
            let mut w = [TermWeight::default(); 2];
            self.fill_weights(lobes.at(i).and_then(|l| self.weights_of_lobe(l, wi[i], wo[i])), &mut w);
            (out[0][i], out[1][i]) = (w[0], w[1]);
        }
    }

    /// Not for η < 1: the 64-node transmittance table (Mitsuba's) cannot resolve the narrow
    /// escape cone of a coating less dense than the outside, and its linear interpolation times
    /// the 1/η² of the diffuse term gains energy (`prism stability` measured an albedo of 24.6
    /// at GGX α = 10⁻⁴, η = 0.001). For η ≥ 1 the claim holds (`tests/brdf_models.rs`).
    fn claims_energy_conservation(&self) -> bool {
        self.rho.max_visible() <= 1.0 && self.ks.max_visible() <= 1.0 && self.eta >= 1.0
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    /// The coating's microfacet lobe (weight mean k_s) and a cosine lobe for the base (weight
    /// mean ρ), Mitsuba 3's `roughplastic` specular sampling weight s/(s + d).
    fn sampler(&self) -> Option<super::sampling::BrdfSampler> {
        use super::microfacet::Distribution;
        use super::sampling::{BrdfSampler, Lobe, spectrum_weight};
        let Distribution::Single(n) = &self.coating.config().distribution else { return None };
        BrdfSampler::new(&[
            (spectrum_weight(&self.rho), Lobe::Cosine),
            (spectrum_weight(&self.ks), Lobe::Microfacet(*n)),
        ])
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        Some(self.rho.clone())
    }
}

/// `∫ D_μ(m) X(m) dm` for the rough interface at incidence cosine μ (ω in the xz-plane):
/// X = (1 − F(ω·m, η)) G1(ω_t, m) with ω_t refracted downward (`reflect = false`), or
/// X = F(ω·m, η) G1(ω_r, m) with ω_r reflected upward (`reflect = true`).
/// Isotropic `ndf`, Mitsuba's rational G1; converged Gauss–Legendre split at the kinks.
pub fn coating_integral(ndf: &Ndf, mu: f64, eta: f64, reflect: bool) -> f64 {
    const N: usize = 40;
    let (xg, wg) = gauss_legendre(N);
    let dist = Distribution::Single(*ndf);
    let a = ndf.alpha_u;
    let wi = DVec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let g1_i = dist.g1(wi, DVec3::Z, G1Form::MitsubaRational);
    let mut total = 0.0;
    for (p0, p1) in [(0.0, PI / 2.0), (PI / 2.0, PI)] {
        for (xp, wp) in xg.iter().zip(&wg) {
            let phi = p0 + 0.5 * (xp + 1.0) * (p1 - p0);
            let wphi = 0.5 * wp * (p1 - p0);
            let (sp, cp) = phi.sin_cos();
            let brk = theta_breaks(wi, cp, eta, reflect);
            for win in brk.windows(2) {
                let (t0, t1) = (win[0], win[1]);
                if t1 <= t0 {
                    continue;
                }
                // w = atan(tanθ/α): concentrates nodes on the lobe
                let w0 = (t0.tan() / a).atan();
                let w1 = if t1 >= PI / 2.0 - 1e-15 { PI / 2.0 } else { (t1.tan() / a).atan() };
                for (xt, wt) in xg.iter().zip(&wg) {
                    let w = w0 + 0.5 * (xt + 1.0) * (w1 - w0);
                    let ww = 0.5 * wt * (w1 - w0);
                    let tw = w.tan();
                    let theta = (a * tw).atan();
                    let dtheta = a / (w.cos().powi(2) * (1.0 + a * a * tw * tw));
                    let (st, ct) = theta.sin_cos();
                    let m = DVec3::new(st * cp, st * sp, ct);
                    let wim = wi.dot(m);
                    if wim <= 0.0 {
                        continue;
                    }
                    let vis = ndf.d(m) * g1_i * wim / mu;
                    let x = interface_factor(ndf, &dist, wi, m, wim, eta, reflect);
                    total += 2.0 * wphi * ww * vis * x * st * dtheta;
                }
            }
        }
    }
    total
}

/// The θ (microfacet polar angle) breakpoints of the integrand at azimuth cosφ = `cp`, sorted
/// in [0, θ_max]: where ω·m = 0 (θ_max), where total internal reflection starts (η < 1), and
/// (reflection) where the reflected direction crosses the horizon.
fn theta_breaks(wi: DVec3, cp: f64, eta: f64, reflect: bool) -> Vec<f64> {
    let mu = wi.z;
    let cos_crit = if eta < 1.0 { Some((1.0 - eta * eta).sqrt()) } else { None };
    // ω·m = A sinθ + B cosθ = R cos(θ − θ0)
    let (aa, bb) = (wi.x * cp, mu);
    let r = aa.hypot(bb);
    let th0 = aa.atan2(bb);
    let tmax = (th0 + PI / 2.0).min(PI / 2.0);
    let mut brk = vec![0.0, tmax];
    if let Some(cc) = cos_crit.filter(|&cc| cc < r) {
        for s in [-1.0, 1.0] {
            brk.push(th0 + s * (cc / r).acos());
        }
    }
    if reflect {
        // ω_r.z = 2 (ω·m) cosθ − μ = 0  ⇔  cos(2θ − θ0) = μ/R − cos θ0
        let q = mu / r - th0.cos();
        if q.abs() < 1.0 {
            for s in [-1.0, 1.0] {
                brk.push(0.5 * (th0 + s * q.acos()));
            }
        }
    }
    brk.retain(|&t| (0.0..=tmax).contains(&t));
    brk.sort_by(f64::total_cmp);
    brk.dedup();
    brk
}

/// X(m) of [`coating_integral`]: F G1(ω_r) for reflection, (1 − F) G1(ω_t) for transmission.
fn interface_factor(
    ndf: &Ndf,
    dist: &Distribution,
    wi: DVec3,
    m: DVec3,
    wim: f64,
    eta: f64,
    reflect: bool,
) -> f64 {
    let f = fresnel::dielectric(wim, eta);
    if reflect {
        let wr = 2.0 * wim * m - wi;
        return if wr.z <= 0.0 { 0.0 } else { f * dist.g1(wr, m, G1Form::MitsubaRational) };
    }
    let e = 1.0 / eta;
    let sin2_t = e * e * (1.0 - wim * wim);
    if sin2_t >= 1.0 {
        return 0.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let wt_dir = -e * wi + (e * wim - cos_t) * m;
    if wt_dir.z >= 0.0 {
        return 0.0;
    }
    // G1 of the downward direction depends on |z| only; the sidedness holds by construction
    // (ω_t·m < 0, ω_t.z < 0)
    let up = DVec3::new(wt_dir.x, wt_dir.y, -wt_dir.z);
    (1.0 - f) * ndf.g1_of(up, G1Form::MitsubaRational)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::ParamValue;

    #[test]
    fn no_energy_claim_for_a_coating_less_dense_than_outside() {
        assert!(INFO.with_defaults().unwrap().claims_energy_conservation());
        let thin = INFO.instantiate(vec![("int_ior".into(), ParamValue::Float(0.001))]).unwrap();
        assert!(!thin.claims_energy_conservation());
    }

    /// The coating integrals run on the current pool: the tables and R_int have the same bits
    /// for 1 and 3 threads, and equal the integrals taken one by one in node order.
    #[test]
    fn coating_tables_have_the_same_bits_for_any_thread_count() {
        let ndf = Ndf::isotropic(NdfKind::Ggx, 0.3);
        let build = |threads: usize, exact: bool| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                RoughPlastic::new(ndf, 1.5, Spectrum::Constant(0.5), Spectrum::Constant(1.0), false, exact)
            })
        };
        for exact in [false, true] {
            let (a, b) = (build(1, exact), build(3, exact));
            assert_eq!(a.internal_reflectance().to_bits(), b.internal_reflectance().to_bits());
            for k in 0..=40 {
                let mu = k as f64 / 40.0;
                assert_eq!(a.transmittance(mu).to_bits(), b.transmittance(mu).to_bits(), "{mu}");
            }
        }
        let plain = build(2, false);
        let serial = 2.0
            * (0..TABLE_RES)
                .map(|k| {
                    let mu = (k as f64 / (TABLE_RES - 1) as f64).max(1e-6);
                    coating_integral(&ndf, mu, 1.0 / 1.5, true) * mu
                })
                .sum::<f64>()
            / TABLE_RES as f64;
        assert_eq!(plain.internal_reflectance().to_bits(), serial.to_bits());
    }
}
