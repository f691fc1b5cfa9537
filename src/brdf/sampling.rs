//! Importance sampling of BRDF lobes: a λ-independent mixture of lobes whose density only has to
//! be positive where the model's lobes are and known exactly (MIS needs the pdf of any
//! direction, not only of its own samples). Directions are in the local shading frame (z the
//! normal); `ω_o` points to the viewer, the sampled `ω_i` toward the light.
//!
//! * [`Lobe::Cosine`]: `p(ω_i) = cosθ_i/π` (Malley's method: the concentric disk lifted to the
//!   hemisphere; Pharr, Jakob, Humphreys, PBR 4th ed. §A.5.3);
//! * [`Lobe::Microfacet`]: the normal h drawn from `D(h) cosθ_h` (Beckmann or GGX, anisotropic
//!   α_u, α_v: Walter et al. 2007 Eqs. 28, 35; the anisotropic φ of pbrt-v3 microfacet.cpp),
//!   `ω_i` the mirror of `ω_o` about h: `p(ω_i) = D(h) cosθ_h / (4 |ω_o·h|)` (Walter et al.
//!   2007, Eqs. 14, 38);
//! * [`Lobe::Phong`]: `cos^n` about the mirror direction r of `ω_o`,
//!   `p = (n+1)/(2π) max(0, r·ω_i)^n` (Lafortune & Willems 1994, "Using the modified Phong
//!   reflectance model for physically based rendering");
//! * [`Lobe::BlinnPhong`]: h drawn from `(n+1)/(2π) cos^n θ_h`, `p = (n+1)/(2π) cos^n θ_h /
//!   (4 ω_o·h)` (the same change of variables as the microfacet lobe).
//!
//! A [`BrdfSampler`] picks lobe k with probability w_k and its pdf is `Σ_k w_k p_k(ω_i)` (the
//! one-sample mixture; Veach 1997 §9.2.2). Sampled directions below the surface are returned
//! as `None` (they carry no light on a one-sided surface), but the pdf still counts them, so
//! the density integrates to 1 over the sphere.

use std::f64::consts::PI;

use glam::DVec3;

use super::microfacet::{Ndf, NdfKind};
use crate::scene::emitter::{concentric_disk, orthonormal};

/// One samplable lobe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lobe {
    /// Cosine-weighted hemisphere about the normal.
    Cosine,
    /// Microfacet normals from `D(h) cosθ_h`.
    Microfacet(Ndf),
    /// `cos^n` about the mirror direction of ω_o.
    Phong {
        /// The lobe's exponent n.
        exponent: f64,
    },
    /// `cos^n θ_h` of the half vector.
    BlinnPhong {
        /// The lobe's exponent n.
        exponent: f64,
    },
}

impl Lobe {
    fn describe(&self) -> String {
        match self {
            Lobe::Cosine => "cosine".into(),
            Lobe::Microfacet(n) => {
                let k = match n.kind {
                    NdfKind::Beckmann => "beckmann",
                    NdfKind::Ggx => "ggx",
                };
                if n.alpha_u == n.alpha_v {
                    format!("{k} D·cos (α {})", n.alpha_u)
                } else {
                    format!("{k} D·cos (α {}, {})", n.alpha_u, n.alpha_v)
                }
            }
            Lobe::Phong { exponent } => format!("phong cos^{exponent} about the mirror direction"),
            Lobe::BlinnPhong { exponent } => format!("blinn-phong cos^{exponent} of the half vector"),
        }
    }

    /// A direction for `u` ∈ [0, 1)² (possibly below the surface); `None` when degenerate.
    fn sample(&self, wo: DVec3, u: (f64, f64)) -> Option<DVec3> {
        match *self {
            Lobe::Cosine => {
                let (x, y) = concentric_disk(u);
                Some(DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt()))
            }
            Lobe::Microfacet(ndf) => {
                let h = sample_ndf(&ndf, u);
                reflect_about(wo, h)
            }
            Lobe::Phong { exponent } => {
                let r = DVec3::new(-wo.x, -wo.y, wo.z);
                Some(around(r, power_cosine(exponent, u)))
            }
            Lobe::BlinnPhong { exponent } => reflect_about(wo, power_cosine(exponent, u)),
        }
    }

    /// The lobe's solid-angle density of `wi` given `wo`.
    fn pdf(&self, wo: DVec3, wi: DVec3) -> f64 {
        match *self {
            Lobe::Cosine => wi.z.max(0.0) / PI,
            Lobe::Microfacet(ndf) => half_pdf(wo, wi, |h| ndf.d(h) * h.z),
            Lobe::Phong { exponent } => {
                let r = DVec3::new(-wo.x, -wo.y, wo.z);
                let c = r.dot(wi);
                if c > 0.0 { (exponent + 1.0) / (2.0 * PI) * c.powf(exponent) } else { 0.0 }
            }
            Lobe::BlinnPhong { exponent } => {
                half_pdf(wo, wi, |h| (exponent + 1.0) / (2.0 * PI) * h.z.max(0.0).powf(exponent))
            }
        }
    }
}

/// A λ-independent mixture of lobes (weights > 0, summing to 1).
#[derive(Clone, Debug, PartialEq)]
pub struct BrdfSampler {
    lobes: Vec<(f64, Lobe)>,
}

impl BrdfSampler {
    /// The mixture of the lobes with positive finite weight, weights normalised; `None` when
    /// none is left.
    pub fn new(lobes: &[(f64, Lobe)]) -> Option<BrdfSampler> {
        let kept: Vec<(f64, Lobe)> =
            lobes.iter().copied().filter(|(w, _)| *w > 0.0 && w.is_finite()).collect();
        let total: f64 = kept.iter().map(|(w, _)| w).sum();
        (total > 0.0).then(|| BrdfSampler { lobes: kept.into_iter().map(|(w, l)| (w / total, l)).collect() })
    }

    /// One lobe.
    pub fn single(lobe: Lobe) -> BrdfSampler {
        BrdfSampler { lobes: vec![(1.0, lobe)] }
    }

    /// The lobes and their probabilities.
    pub fn lobes(&self) -> &[(f64, Lobe)] {
        &self.lobes
    }

    /// What `prism plan` prints, e.g. `0.5 cosine + 0.5 beckmann D·cos (α 0.2)`.
    pub fn describe(&self) -> String {
        if self.lobes.len() == 1 {
            return self.lobes[0].1.describe();
        }
        let parts: Vec<String> = self.lobes.iter().map(|(w, l)| format!("{w:.3} {}", l.describe())).collect();
        parts.join(" + ")
    }

    /// A direction for `u` ∈ [0, 1)³ (`u.0` picks the lobe) with the mixture pdf; `None` when
    /// it falls below the surface or the pdf is 0.
    pub fn sample(&self, wo: DVec3, u: (f64, f64, f64)) -> Option<(DVec3, f64)> {
        let mut acc = 0.0;
        let mut pick = self.lobes.len() - 1;
        for (k, (w, _)) in self.lobes.iter().enumerate() {
            acc += w;
            if u.0 < acc {
                pick = k;
                break;
            }
        }
        let wi = self.lobes[pick].1.sample(wo, (u.1, u.2))?;
        if !(wi.z > 0.0) {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0 && pdf.is_finite()).then_some((wi, pdf))
    }

    /// The mixture's solid-angle density of `wi` given `wo`.
    pub fn pdf(&self, wo: DVec3, wi: DVec3) -> f64 {
        self.lobes.iter().map(|(w, l)| w * l.pdf(wo, wi)).sum()
    }
}

/// A lobe's mixture weight from its spectral factor: the mean over 360–830 nm (1 nm grid).
pub fn spectrum_weight(s: &crate::spectrum::Spectrum) -> f64 {
    use crate::spectrum::{LAMBDA_MIN, N_1NM};
    (0..N_1NM).map(|i| s.eval(LAMBDA_MIN + i as f64).max(0.0)).sum::<f64>() / N_1NM as f64
}

/// The mirror of `wo` about unit `h`; `None` when `wo` is on h's back side.
fn reflect_about(wo: DVec3, h: DVec3) -> Option<DVec3> {
    let c = wo.dot(h);
    (c > 0.0).then(|| 2.0 * c * h - wo)
}

/// `p_h(h) / (4 ω_o·h)` for the half vector of (ω_o, ω_i): the density of ω_i when h is drawn
/// with density `p_h` and reflected (Walter et al. 2007, Eq. 14).
fn half_pdf(wo: DVec3, wi: DVec3, p_h: impl Fn(DVec3) -> f64) -> f64 {
    let h = wo + wi;
    let l2 = h.length_squared();
    if !(l2 > 1e-24) {
        return 0.0;
    }
    let h = h / l2.sqrt();
    let c = wo.dot(h);
    if !(c > 0.0) || !(h.z > 0.0) {
        return 0.0;
    }
    p_h(h) / (4.0 * c)
}

/// A unit vector about +z with density `(n+1)/(2π) cos^n θ`.
fn power_cosine(n: f64, u: (f64, f64)) -> DVec3 {
    let cos = (1.0 - u.0).powf(1.0 / (n + 1.0));
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * u.1;
    DVec3::new(sin * phi.cos(), sin * phi.sin(), cos)
}

/// `local` (about +z) expressed about unit `axis`.
fn around(axis: DVec3, local: DVec3) -> DVec3 {
    let (t1, t2) = orthonormal(axis);
    t1 * local.x + t2 * local.y + axis * local.z
}

/// A microfacet normal with density `D(h) cosθ_h` (pbrt-v3 `BeckmannSample` /
/// `TrowbridgeReitzSample`, the non-visible variants).
fn sample_ndf(ndf: &Ndf, u: (f64, f64)) -> DVec3 {
    let (au, av) = (ndf.alpha_u, ndf.alpha_v);
    let phi = if au == av {
        2.0 * PI * u.1
    } else {
        let mut p = (av / au * (2.0 * PI * u.1 + 0.5 * PI).tan()).atan();
        if u.1 > 0.5 {
            p += PI;
        }
        p
    };
    let (sp, cp) = phi.sin_cos();
    // 1/α² along φ
    let inv_a2 = cp * cp / (au * au) + sp * sp / (av * av);
    let tan2 = match ndf.kind {
        NdfKind::Beckmann => -(1.0 - u.0).ln() / inv_a2,
        NdfKind::Ggx => u.0 / ((1.0 - u.0) * inv_a2),
    };
    let cos = 1.0 / (1.0 + tan2).sqrt();
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    DVec3::new(sin * cp, sin * sp, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ pdf dω over the sphere by stratified uniform directions.
    fn sphere_integral(s: &BrdfSampler, wo: DVec3) -> f64 {
        let (nu, nv) = (800, 1600);
        let mut acc = 0.0;
        for i in 0..nu {
            for j in 0..nv {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / nu as f64;
                let phi = 2.0 * PI * (j as f64 + 0.5) / nv as f64;
                let r = (1.0 - z * z).sqrt();
                acc += s.pdf(wo, DVec3::new(r * phi.cos(), r * phi.sin(), z));
            }
        }
        acc * 4.0 * PI / (nu * nv) as f64
    }

    /// ∫ pdf dω over the sphere is the probability that a lobe returns a direction at all (1,
    /// less the microfacet normals h with ω_o·h ≤ 0, which reflect nowhere).
    #[test]
    fn every_lobe_integrates_to_the_fraction_it_returns() {
        let wo = DVec3::new(0.4, -0.2, 0.8).normalize();
        for lobe in [
            Lobe::Cosine,
            Lobe::Microfacet(Ndf::isotropic(NdfKind::Beckmann, 0.3)),
            Lobe::Microfacet(Ndf::new(NdfKind::Ggx, 0.2, 0.5)),
            Lobe::Microfacet(Ndf::new(NdfKind::Beckmann, 0.5, 0.25)),
            Lobe::Phong { exponent: 20.0 },
            Lobe::BlinnPhong { exponent: 30.0 },
        ] {
            let v = sphere_integral(&BrdfSampler::single(lobe), wo);
            let n = 400;
            let returned = (0..n * n)
                .filter(|k| {
                    lobe.sample(wo, (((k / n) as f64 + 0.5) / n as f64, ((k % n) as f64 + 0.5) / n as f64))
                        .is_some()
                })
                .count() as f64
                / (n * n) as f64;
            assert!(returned > 0.99, "{lobe:?}: {returned}");
            assert!((v - returned).abs() < 2e-3, "{lobe:?}: ∫pdf = {v}, returned {returned}");
        }
    }

    /// The sampler draws from its own pdf: sample counts in 12 × 24 bins of (cosθ, φ) over
    /// the upper hemisphere match `N ∫_bin pdf dω` within 5 standard deviations.
    #[test]
    fn samples_follow_the_pdf() {
        let wo = DVec3::new(0.4, -0.2, 0.8).normalize();
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut rnd = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mix = BrdfSampler::new(&[
            (0.3, Lobe::Cosine),
            (0.7, Lobe::Microfacet(Ndf::new(NdfKind::Ggx, 0.2, 0.4))),
        ])
        .unwrap();
        let (bz, bp) = (12usize, 24usize);
        let bin = |w: DVec3| {
            let i = ((w.z * bz as f64) as usize).min(bz - 1);
            let phi = w.y.atan2(w.x).rem_euclid(2.0 * PI);
            (i, ((phi / (2.0 * PI) * bp as f64) as usize).min(bp - 1))
        };
        for s in [
            BrdfSampler::single(Lobe::Cosine),
            BrdfSampler::single(Lobe::Microfacet(Ndf::new(NdfKind::Beckmann, 0.5, 0.25))),
            BrdfSampler::single(Lobe::Microfacet(Ndf::isotropic(NdfKind::Ggx, 0.3))),
            BrdfSampler::single(Lobe::Phong { exponent: 20.0 }),
            BrdfSampler::single(Lobe::BlinnPhong { exponent: 30.0 }),
            mix,
        ] {
            let n = 1_000_000;
            let mut count = vec![0.0f64; bz * bp];
            for _ in 0..n {
                if let Some((wi, _)) = s.sample(wo, (rnd(), rnd(), rnd())) {
                    let (i, j) = bin(wi);
                    count[i * bp + j] += 1.0;
                }
            }
            let sub = 24;
            for i in 0..bz {
                for j in 0..bp {
                    let mut e = 0.0;
                    for a in 0..sub {
                        for b in 0..sub {
                            let z = (i as f64 + (a as f64 + 0.5) / sub as f64) / bz as f64;
                            let phi = 2.0 * PI * (j as f64 + (b as f64 + 0.5) / sub as f64) / bp as f64;
                            let r = (1.0 - z * z).sqrt();
                            e += s.pdf(wo, DVec3::new(r * phi.cos(), r * phi.sin(), z));
                        }
                    }
                    let expect = e * 2.0 * PI / (bz * bp * sub * sub) as f64 * n as f64;
                    let got = count[i * bp + j];
                    assert!(
                        (got - expect).abs() <= 5.0 * expect.sqrt() + 2e-4 * n as f64,
                        "{}: bin ({i}, {j}) has {got} samples, the pdf says {expect:.0}",
                        s.describe()
                    );
                }
            }
        }
    }
}
