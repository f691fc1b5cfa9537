//! Poulin–Fournier 1990: anisotropic reflection from a surface covered with parallel cylinders.
//!
//! P. Poulin, A. Fournier, "A model for anisotropic reflection", Computer Graphics 24(4)
//! (SIGGRAPH '90), 273–282, 1990. The surface carries parallel cylinders; its reflection is the
//! cylinders' own reflection model integrated over the part of each cross-section that is both
//! illuminated and visible, neighbouring cylinders shadowing and masking one another. The paper's
//! interval formulas were not available: the intervals below are derived from the geometry, and
//! the model is checked against a separately written Monte Carlo ray trace of the same height
//! field (`tests/poulin_fournier_mc.rs`).
//!
//! # Geometry (what is implemented)
//! Cylinders ("bumps"; the paper's subtracted cylinders, grooves, are not implemented) of radius
//! r = 1, axes along the direction at `axis_deg` from the tangent x (default 0: along x), centre
//! spacing `spacing` = d, rising `height` = h ∈ (0, 1] above a flat floor (all lengths in units of
//! r). The centre sits at z_c = h − 1 ≤ 0, so the profile is a height field: a circular arc
//! ψ ∈ [−ψ_m, ψ_m], cosψ_m = 1 − h, of chord half-width a = sinψ_m, and a flat floor of width
//! d − 2a between cylinders (d ≥ 2a is required). ψ is the angle of the arc's normal
//! n(ψ) = (0, sinψ, cosψ) from the macro normal in the cross-section (y, z), y ⊥ the axis.
//!
//! # The macro BRDF
//! The BRDF of a patch is radiance per projected macro area. A beam of normal irradiance E⊥ puts
//! E⊥ (n·ω_i) dA on a lit element dA, which reflects L = f_b E⊥ (n·ω_i) toward ω_o and, if
//! visible, the flux L (n·ω_o) dA dω. Dividing the sum by the patch's projected area
//! A cosθ_o dω and by its irradiance E⊥ cosθ_i,
//!
//! ```text
//! f_r(ω_i, ω_o) = 1/(A μ_i μ_o) ∫_{lit ∩ visible} f_b(n; ω_i, ω_o) (n·ω_i)(n·ω_o) dA
//! ```
//!
//! with A = d per unit length of cylinder (one period), dA = dψ on the arc, dy on the floor.
//! f_b is the cylinders' (and floor's) own reflectance, the energy-normalised Phong of
//! [`super::phong`] about the local normal: `f_b = ρ_d/π + k_s (α+2)/(2π) max(0, r·ω_o)^α`,
//! r = 2(n·ω_i)n − ω_i (`albedo`, `ks`, `alpha`). Single scattering: no interreflection between
//! cylinders.
//!
//! # Shadowing and masking intervals (derived)
//! The geometry does not vary along the axis, so a 3D ray meets the profile where its projection
//! onto the cross-section does: ω projects to ρ(sinβ, cosβ), ρ = √(ω_y² + ω_z²),
//! β = atan2(ω_y, ω_z) ∈ (−π/2, π/2) (frame rotated so x is the axis). A point P is lit (visible)
//! when the 2D ray P + t(sinβ, cosβ), t > 0, leaves the profile. That ray rises, so it can only
//! meet the nearest cylinder on the side it travels to, centre C = (s d, z_c), s = sign β (a
//! farther one is the same shape, d cotβ lower under the ray). P is outside that circle, so the
//! ray meets it iff the distance from C to the line is below 1 and C lies ahead:
//! `|(C−P) × u| < 1` and `(C−P)·u > 0`, u = (sinβ, cosβ). With P = (sinψ, z_c + cosψ) on the arc
//! of the cylinder at 0 (and s d the neighbour):
//!
//! ```text
//! (C−P) × u = s d cosβ − sin(ψ − β),      (C−P)·u = s d sinβ − cos(ψ − β),
//! ```
//!
//! so the arc's interval ends are ψ = β + asin(s d cosβ ∓ 1) and ψ = β ± acos(s d sinβ), plus the
//! self-shadowing terminator ψ = β ± π/2 (n·ω > 0); on the floor, P = (y, 0) between the
//! cylinders at 0 and d, the ends are y = c − (±1 + z_c sinβ)/cosβ for the occluder at c = d
//! (β > 0) or c = 0 (β < 0) (the centre-ahead end y = c + z_c cotβ falls on the floor only when
//! |β| < π/2 − ψ_m, where there is no shadow at all). Lit ∩ visible is found by sorting the ends of
//! ω_i's and ω_o's conditions and testing each piece at its midpoint (the conditions are constant
//! between ends), so the intervals are exact.
//!
//! # Evaluation
//! Diffuse: `∫ (n·ω_i)(n·ω_o) dψ` over each arc interval in closed form
//! (n·ω = ω_y sinψ + ω_z cosψ, products of sin and cos); floor: the lit-and-visible length.
//! Specular: Gauss–Legendre (8 nodes per piece) over each interval, split at the highlight's
//! centre ψ* = (β_i + β_o)/2 and at ψ* ± 2ᵏσ, σ = (1 + 2α ρ_i ρ_o)^{-1/2} the highlight's width in
//! ψ (r·ω_o ≈ peak − 2ρ_iρ_o(ψ−ψ*)² near ψ*), so exponents up to α = 10⁴ are resolved (checked
//! against a fine midpoint rule in the unit tests); the floor's highlight is the base Phong's.
//!
//! Limits: h → 0 or d → ∞ give the base model f_b about the macro normal. Light or view along the
//! axis (β = 0) casts no shadow across it.
//!
//! Claims: reciprocal (the integrand and lit ∩ visible are symmetric in ω_i ↔ ω_o). Energy: every
//! ray of the beam lights exactly one point, so ∫_lit (n·ω_i) dA = A μ_i, and the base albedo is
//! ≤ ρ_d + k_s, hence the macro albedo is ≤ max_λ(ρ_d + k_s): claimed when that is ≤ 1.
//!
//! Numerics: f64 inside. Directions closer than 10⁻⁶ to the horizon are evaluated at
//! cosθ = 10⁻⁶ (the ratio (∫…)/(μ_i μ_o) is 0/0 at the horizon).
//!
//! Declared terms: `diffuse` = ρ_d(λ) × G_d, `specular` = k_s(λ) × G_s, with G_d, G_s the
//! geometric integrals above (λ-independent): separable.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use glam::{DVec3, Vec3};

use super::phong::{Diffuse, max_albedo_sum};
use super::{Brdf, ModelInfo, ParamSpec, Params, Term, TermWeight, both_above};
use crate::error::InputError;
use crate::spectrum::Spectrum;

/// Smallest cosθ a direction is evaluated at.
pub const MIN_COS: f64 = 1e-6;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "poulin-fournier",
    name: "Poulin-Fournier (parallel cylinders)",
    citation: "P. Poulin, A. Fournier, A model for anisotropic reflection, Computer Graphics 24(4) (SIGGRAPH '90), 273-282, 1990",
    summary: "parallel cylinders of a normalised-Phong material integrated over the lit and visible arc, with derived \
              shadowing/masking intervals; anisotropic, reciprocal",
    params: &[
        ParamSpec::float(
            "height",
            1.0,
            "r",
            (1e-3, 1.0),
            "h, height of the cylinders above the floor, in radii (≤ 1: a height field)",
        ),
        ParamSpec::float(
            "spacing",
            2.0,
            "r",
            (0.0, f64::INFINITY),
            "d, distance between cylinder axes, in radii (≥ the chord 2√(2h − h²))",
        )
        .positive(),
        ParamSpec::float(
            "axis_deg",
            0.0,
            "deg",
            (-360.0, 360.0),
            "direction of the cylinder axes from the tangent x",
        ),
        ParamSpec::spectrum("albedo", 0.5, (0.0, 1.0), "ρ_d, diffuse albedo of the cylinders and floor"),
        ParamSpec::spectrum("ks", 0.3, (0.0, 1.0), "k_s, specular coefficient of the normalised Phong lobe"),
        ParamSpec::float(
            "alpha",
            20.0,
            "1",
            (0.0, 1e7),
            "α, Phong exponent of the cylinders' own highlight (≤ 1e7: a narrower highlight, ~α^-½ rad, is below \
             the arc quadrature's f64 resolution)",
        ),
    ],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let (h, d) = (p.float("height"), p.float("spacing"));
    let chord = 2.0 * (2.0 * h - h * h).sqrt();
    if d < chord * (1.0 - 1e-12) {
        return Err(InputError::msg(format!(
            "`spacing` {d} is less than the cylinders' chord 2√(2h − h²) = {chord:.6} at height {h}: they would overlap"
        ))
        .with_hint("increase spacing or lower height"));
    }
    let axis = p.float("axis_deg").to_radians();
    Ok(Arc::new(PoulinFournier::new(
        h,
        d.max(chord),
        axis,
        p.spectrum("albedo"),
        p.spectrum("ks"),
        p.float("alpha"),
    )))
}

/// The Poulin–Fournier cylinder model.
#[derive(Clone, Debug)]
pub struct PoulinFournier {
    profile: Profile,
    /// (cos, sin) of the axis angle from x.
    axis: (f64, f64),
    alpha: f64,
    albedo: Spectrum,
    ks: Spectrum,
    terms: [Term; 2],
    conserves: bool,
}

/// The cross-section: arc ψ ∈ [−ψ_m, ψ_m] of the unit circle centred at (0, z_c), floor
/// y ∈ [a, d − a], period d.
#[derive(Clone, Copy, Debug)]
struct Profile {
    d: f64,
    zc: f64,
    psi_m: f64,
    a: f64,
}

/// A direction projected onto the cross-section: ω (cylinder frame), β.
#[derive(Clone, Copy, Debug)]
struct Proj {
    w: DVec3,
    beta: f64,
}

impl Proj {
    fn new(w: DVec3) -> Self {
        Proj { w, beta: w.y.atan2(w.z) }
    }

    /// n(ψ)·ω.
    #[inline]
    fn dot_n(&self, psi: f64) -> f64 {
        self.w.y * psi.sin() + self.w.z * psi.cos()
    }

    /// The centre of the cylinder this direction's rays can meet, relative to the one at 0.
    fn occluder(&self, d: f64) -> f64 {
        if self.beta >= 0.0 { d } else { -d }
    }
}

/// Whether the 2D ray p + t(sinβ, cosβ) meets the unit circle centred at c.
#[inline]
fn ray_meets_circle(p: (f64, f64), beta: f64, c: (f64, f64)) -> bool {
    let (dy, dz) = (c.0 - p.0, c.1 - p.1);
    let (s, co) = beta.sin_cos();
    (dy * co - dz * s).abs() < 1.0 && dy * s + dz * co > 0.0
}

/// asin/acos of an argument, when it has one.
fn asin_in(x: f64) -> Option<f64> {
    (x.abs() <= 1.0).then(|| x.asin())
}

fn acos_in(x: f64) -> Option<f64> {
    (x.abs() <= 1.0).then(|| x.acos())
}

impl Profile {
    fn new(h: f64, d: f64) -> Self {
        let psi_m = (1.0 - h).clamp(-1.0, 1.0).acos();
        Profile { d, zc: h - 1.0, psi_m, a: psi_m.sin() }
    }

    /// The arc point at ψ is lit from (visible toward) the projected direction.
    fn arc_clear(&self, psi: f64, w: &Proj) -> bool {
        if w.dot_n(psi) <= 0.0 {
            return false;
        }
        let p = (psi.sin(), self.zc + psi.cos());
        !ray_meets_circle(p, w.beta, (w.occluder(self.d), self.zc))
    }

    /// The floor point at y ∈ [a, d − a] is lit from (visible toward) the direction.
    fn floor_clear(&self, y: f64, w: &Proj) -> bool {
        let c = if w.beta >= 0.0 { self.d } else { 0.0 };
        !ray_meets_circle((y, 0.0), w.beta, (c, self.zc))
    }

    /// Ends of the arc's lit intervals for one direction (see the module doc).
    fn arc_ends(&self, w: &Proj, out: &mut Vec<f64>) {
        let (b, c) = (w.beta, w.occluder(self.d));
        out.extend([b - FRAC_PI_2, b + FRAC_PI_2]);
        for x in [c * b.cos() - 1.0, c * b.cos() + 1.0] {
            out.extend(asin_in(x).map(|t| b + t));
        }
        if let Some(t) = acos_in(c * b.sin()) {
            out.extend([b + t, b - t]);
        }
    }

    /// Ends of the floor's lit intervals for one direction.
    fn floor_ends(&self, w: &Proj, out: &mut Vec<f64>) {
        let b = w.beta;
        let c = if b >= 0.0 { self.d } else { 0.0 };
        let (s, co) = b.sin_cos();
        // the centre-ahead end y = c + z_c cotβ is never needed: it lies on the floor only for
        // |β| < π/2 − ψ_m, where the tangent condition already leaves no shadow (sin|β| < −z_c)
        for k in [-1.0, 1.0] {
            out.push(c - (k + self.zc * s) / co);
        }
    }

    /// Sub-intervals of [lo, hi] cut at `ends` on which `keep` holds at the midpoint.
    fn pieces(lo: f64, hi: f64, ends: &mut Vec<f64>, keep: impl Fn(f64) -> bool) -> Vec<(f64, f64)> {
        ends.retain(|&e| e > lo && e < hi);
        ends.push(lo);
        ends.push(hi);
        ends.sort_by(f64::total_cmp);
        let mut out: Vec<(f64, f64)> = Vec::new();
        for w in ends.windows(2) {
            if w[1] > w[0] && keep(0.5 * (w[0] + w[1])) {
                match out.last_mut() {
                    Some(last) if last.1 == w[0] => last.1 = w[1],
                    _ => out.push((w[0], w[1])),
                }
            }
        }
        out
    }
}

/// 8-node Gauss–Legendre on [−1, 1]: (node, weight), symmetric pairs.
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

fn gl8(lo: f64, hi: f64, g: &impl Fn(f64) -> f64) -> f64 {
    let (m, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    GL8.iter().map(|&(x, w)| w * (g(m - r * x) + g(m + r * x))).sum::<f64>() * r
}

/// `∫ (a1 sinψ + b1 cosψ)(a2 sinψ + b2 cosψ) dψ` over [p, q], in closed form.
fn cos_cos_integral(i: &Proj, o: &Proj, p: f64, q: f64) -> f64 {
    let sin2 = |t: f64| 0.5 * t - 0.25 * (2.0 * t).sin();
    let cos2 = |t: f64| 0.5 * t + 0.25 * (2.0 * t).sin();
    let sc = |t: f64| 0.5 * t.sin() * t.sin();
    let (a1, b1, a2, b2) = (i.w.y, i.w.z, o.w.y, o.w.z);
    a1 * a2 * (sin2(q) - sin2(p)) + b1 * b2 * (cos2(q) - cos2(p)) + (a1 * b2 + a2 * b1) * (sc(q) - sc(p))
}

impl PoulinFournier {
    /// The model with cylinder height `h`, spacing `d`, the cylinders' axis angle, the base albedo, the specular weight `ks` and the Phong exponent `alpha`.
    pub fn new(h: f64, d: f64, axis_rad: f64, albedo: Spectrum, ks: Spectrum, alpha: f64) -> Self {
        let diffuse = Diffuse { rho: albedo.clone(), scale: std::f32::consts::FRAC_1_PI };
        let conserves = max_albedo_sum(Some(&diffuse), &ks) <= 1.0;
        PoulinFournier {
            profile: Profile::new(h, d),
            axis: (axis_rad.cos(), axis_rad.sin()),
            alpha,
            terms: [Term::spectrum("diffuse", albedo.clone()), Term::spectrum("specular", ks.clone())],
            albedo,
            ks,
            conserves,
        }
    }

    /// A local direction in the cylinder frame (x along the axes), lifted to cosθ ≥ 10⁻⁶.
    fn to_frame(&self, w: Vec3) -> DVec3 {
        let w = w.as_dvec3().normalize();
        let (c, s) = self.axis;
        let v = DVec3::new(c * w.x + s * w.y, -s * w.x + c * w.y, w.z.max(MIN_COS));
        v.normalize()
    }

    /// `max(0, r·ω_o)^α` for the normal n, r the mirror of ω_i about n.
    fn phong_pow(&self, n_dot_i: f64, n_dot_o: f64, i_dot_o: f64) -> f64 {
        // r·ω_o ≤ 1; rounding can give 1 + 2·10⁻¹⁶, which α = 10³⁰ raised to ∞
        let rv = (2.0 * n_dot_i * n_dot_o - i_dot_o).min(1.0);
        if rv <= 0.0 {
            return 0.0;
        }
        (self.alpha * rv.ln()).exp()
    }

    /// `∫ (n·ω_i)(n·ω_o)(r·ω_o)^α dψ` over [p, q], split at the highlight's centre and widths.
    fn specular_arc(&self, i: &Proj, o: &Proj, p: f64, q: f64) -> f64 {
        let i_dot_o = i.w.dot(o.w);
        let g = |psi: f64| {
            let (ni, no) = (i.dot_n(psi), o.dot_n(psi));
            ni * no * self.phong_pow(ni, no, i_dot_o)
        };
        let centre = 0.5 * (i.beta + o.beta);
        let rho = (i.w.y.hypot(i.w.z) * o.w.y.hypot(o.w.z)).max(0.0);
        let sigma = 1.0 / (1.0 + 2.0 * self.alpha * rho).sqrt();
        let mut cuts = vec![p, q, centre];
        let mut k = sigma;
        while k < PI {
            cuts.extend([centre - k, centre + k]);
            k *= 2.0;
        }
        cuts.retain(|&c| c >= p && c <= q);
        cuts.sort_by(f64::total_cmp);
        cuts.windows(2).filter(|w| w[1] > w[0]).map(|w| gl8(w[0], w[1], &g)).sum()
    }

    /// (G_d, G_s): the geometric factors of the diffuse and specular terms (both directions
    /// above the surface).
    fn geometric(&self, wi: Vec3, wo: Vec3) -> (f64, f64) {
        let pr = &self.profile;
        let (i, o) = (Proj::new(self.to_frame(wi)), Proj::new(self.to_frame(wo)));
        let mut ends = Vec::with_capacity(24);
        pr.arc_ends(&i, &mut ends);
        pr.arc_ends(&o, &mut ends);
        let arc = Profile::pieces(-pr.psi_m, pr.psi_m, &mut ends, |psi| {
            pr.arc_clear(psi, &i) && pr.arc_clear(psi, &o)
        });
        ends.clear();
        pr.floor_ends(&i, &mut ends);
        pr.floor_ends(&o, &mut ends);
        let floor = if pr.d - pr.a > pr.a {
            Profile::pieces(pr.a, pr.d - pr.a, &mut ends, |y| pr.floor_clear(y, &i) && pr.floor_clear(y, &o))
        } else {
            Vec::new()
        };
        let floor_len: f64 = floor.iter().map(|(p, q)| q - p).sum();
        let (mu_i, mu_o) = (i.w.z, o.w.z);
        let norm = 1.0 / (pr.d * mu_i * mu_o);
        let cc: f64 = arc.iter().map(|&(p, q)| cos_cos_integral(&i, &o, p, q)).sum();
        let g_d = (cc * norm + floor_len / pr.d) / PI;
        let lobe = (self.alpha + 2.0) / (2.0 * PI);
        let spec_arc: f64 = arc.iter().map(|&(p, q)| self.specular_arc(&i, &o, p, q)).sum();
        let spec_floor = self.phong_pow(mu_i, mu_o, i.w.dot(o.w)) * floor_len / pr.d;
        (g_d.max(0.0), (lobe * (spec_arc * norm + spec_floor)).max(0.0))
    }
}

impl Brdf for PoulinFournier {
    fn id(&self) -> &'static str {
        "poulin-fournier"
    }

    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        if !both_above(wi, wo) {
            out.fill(0.0);
            return;
        }
        let (gd, gs) = self.geometric(wi, wo);
        let (gd, gs) = (gd as f32, gs as f32);
        let mut tmp = [0.0f32; 16];
        for (lc, oc) in lambda.chunks(16).zip(out.chunks_mut(16)) {
            let t = &mut tmp[..lc.len()];
            self.albedo.eval_lanes(lc, oc);
            self.ks.eval_lanes(lc, t);
            for (o, s) in oc.iter_mut().zip(t.iter()) {
                *o = *o * gd + s * gs;
            }
        }
    }

    fn terms(&self) -> &[Term] {
        &self.terms
    }

    fn term_weights(&self, wi: Vec3, wo: Vec3, out: &mut [TermWeight]) {
        let (gd, gs) = if both_above(wi, wo) { self.geometric(wi, wo) } else { (0.0, 0.0) };
        out[0] = TermWeight { geometric: gd as f32, x: 0.0 };
        out[1] = TermWeight { geometric: gs as f32, x: 0.0 };
    }

    fn claims_energy_conservation(&self) -> bool {
        self.conserves
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn diffuse_albedo(&self) -> Option<Spectrum> {
        Some(self.albedo.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ParamValue, direction_deg};

    fn model(set: &[(&str, f64)]) -> Arc<dyn Brdf> {
        INFO.instantiate(set.iter().map(|(k, v)| (k.to_string(), ParamValue::Float(*v))).collect()).unwrap()
    }

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn dir(&mut self) -> DVec3 {
            let ct = self.next().max(1e-3);
            let p = 2.0 * PI * self.next();
            let st = (1.0 - ct * ct).sqrt();
            DVec3::new(st * p.cos(), st * p.sin(), ct)
        }
    }

    #[test]
    fn huge_exponents_stay_finite() {
        // α = 1e30 (beyond the parameter's range, as the function is): a mirror cosine rounded
        // to 1 + 2e-16 gave (r·ω_o)^α = ∞
        let (s, k) = (Spectrum::Constant(0.5), Spectrum::Constant(0.3));
        let pf = PoulinFournier::new(1.0, 10.0, std::f64::consts::FRAC_PI_2, s, k, 1e30);
        let b: &dyn Brdf = &pf;
        let wo = Vec3::new((1.0f64 - 0.81).sqrt() as f32, 0.0, 0.9);
        for wi in [Vec3::Z, direction_deg(30.0, 180.0), direction_deg(60.0, 90.0)] {
            let v = b.eval_one(wi, wo, 550.0);
            assert!(v.is_finite() && v >= 0.0, "{wi:?}: {v}");
        }
    }

    #[test]
    fn interval_ends_are_where_shadowing_changes() {
        // between consecutive derived ends the lit/visible predicate must not change
        let mut rng = Lcg(7);
        for _ in 0..300 {
            let h = 0.05 + 0.95 * rng.next();
            let a = (2.0 * h - h * h).sqrt();
            let pr = Profile::new(h, 2.0 * a + 3.0 * rng.next());
            let w = Proj::new(rng.dir());
            let mut ends = Vec::new();
            pr.arc_ends(&w, &mut ends);
            let arc = Profile::pieces(-pr.psi_m, pr.psi_m, &mut ends.clone(), |_| true);
            ends.retain(|&e| e > -pr.psi_m && e < pr.psi_m);
            ends.extend([-pr.psi_m, pr.psi_m]);
            ends.sort_by(f64::total_cmp);
            assert_eq!(arc.len(), 1);
            for seg in ends.windows(2).filter(|s| s[1] - s[0] > 1e-9) {
                let at = |t: f64| pr.arc_clear(seg[0] + t * (seg[1] - seg[0]), &w);
                let first = at(0.5);
                assert!((1..64).all(|k| at(k as f64 / 64.0) == first), "arc {pr:?} {w:?} on {seg:?}");
            }
            let mut ends = Vec::new();
            pr.floor_ends(&w, &mut ends);
            ends.retain(|&e| e > pr.a && e < pr.d - pr.a);
            ends.extend([pr.a, pr.d - pr.a]);
            ends.sort_by(f64::total_cmp);
            for seg in ends.windows(2).filter(|s| s[1] - s[0] > 1e-9) {
                let at = |t: f64| pr.floor_clear(seg[0] + t * (seg[1] - seg[0]), &w);
                let first = at(0.5);
                assert!((1..64).all(|k| at(k as f64 / 64.0) == first), "floor {pr:?} {w:?} on {seg:?}");
            }
        }
    }

    #[test]
    fn highlight_quadrature_resolves_alpha_1e4() {
        let b = PoulinFournier::new(1.0, 2.0, 0.0, Spectrum::Constant(0.0), Spectrum::Constant(1.0), 1e4);
        // ω_o the mirror of ω_i about the arc's normal at ψ = 0.3: the highlight's centre
        let wi = direction_deg(50.0, 80.0);
        let nrm = Vec3::new(0.0, 0.3f32.sin(), 0.3f32.cos());
        let wo = nrm * (2.0 * nrm.dot(wi)) - wi;
        let i = Proj::new(b.to_frame(wi));
        let o = Proj::new(b.to_frame(wo));
        let (p, q) = (-1.2, 1.3);
        let got = b.specular_arc(&i, &o, p, q);
        let n = 2_000_000;
        let io = i.w.dot(o.w);
        let fine: f64 = (0..n)
            .map(|k| {
                let psi = p + (q - p) * (k as f64 + 0.5) / n as f64;
                let (ni, no) = (i.dot_n(psi), o.dot_n(psi));
                ni * no * b.phong_pow(ni, no, io)
            })
            .sum::<f64>()
            * (q - p)
            / n as f64;
        assert!(fine > 1e-4, "the highlight must lie on the arc: {fine}");
        assert!((got - fine).abs() < 1e-6 * fine, "{got} vs {fine}");
    }

    #[test]
    fn flat_limits_are_the_base_phong() {
        let base = crate::brdf::lookup("phong-normalized").unwrap();
        let phong = base
            .instantiate(vec![
                ("albedo".into(), ParamValue::Float(0.4)),
                ("ks".into(), ParamValue::Float(0.5)),
                ("alpha".into(), ParamValue::Float(12.0)),
            ])
            .unwrap();
        for set in [[("height", 1e-3), ("spacing", 2.0)], [("height", 1.0), ("spacing", 1000.0)]] {
            let mut s = set.to_vec();
            s.extend([("albedo", 0.4), ("ks", 0.5), ("alpha", 12.0)]);
            let b = model(&s);
            for (wi, wo) in
                [((30.0, 0.0), (30.0, 180.0)), ((60.0, 90.0), (20.0, 300.0)), ((0.0, 0.0), (45.0, 45.0))]
            {
                let (wi, wo) = (direction_deg(wi.0, wi.1), direction_deg(wo.0, wo.1));
                let (a, e) = (b.eval_one(wi, wo, 550.0), phong.eval_one(wi, wo, 550.0));
                assert!((a - e).abs() < 5e-3 * e, "{set:?}: {a} vs {e}");
            }
        }
    }

    #[test]
    fn anisotropic_with_the_symmetries_of_the_cylinders() {
        let b = model(&[("height", 1.0), ("spacing", 2.2), ("alpha", 30.0)]);
        let f = |ti, pi, to, po| b.eval_one(direction_deg(ti, pi), direction_deg(to, po), 550.0);
        // mirror y → −y and the half turn about z map the surface onto itself
        for (ti, pi, to, po) in [(60.0, 70.0, 40.0, 200.0), (80.0, 95.0, 30.0, 300.0)] {
            let v = f(ti, pi, to, po);
            assert!((v - f(ti, -pi, to, -po)).abs() < 1e-5 * v);
            assert!((v - f(ti, pi + 180.0, to, po + 180.0)).abs() < 1e-5 * v);
        }
        // light at 60° across vs along the axes, mirror view
        let (across, along) = (f(60.0, 90.0, 60.0, 270.0), f(60.0, 0.0, 60.0, 180.0));
        assert!(along > 1.5 * across, "along {along} vs across {across}");
        // rotating the axes rotates the lobe
        let r = model(&[("height", 1.0), ("spacing", 2.2), ("alpha", 30.0), ("axis_deg", 90.0)]);
        let g = r.eval_one(direction_deg(60.0, 90.0), direction_deg(60.0, 270.0), 550.0);
        assert!((g - along).abs() < 1e-5 * along, "{g} vs {along}");
    }

    #[test]
    fn overlapping_cylinders_are_rejected() {
        let e = INFO
            .instantiate(vec![
                ("height".into(), ParamValue::Float(1.0)),
                ("spacing".into(), ParamValue::Float(1.9)),
            ])
            .unwrap_err();
        assert!(e.to_string().contains("overlap"), "{e}");
    }
}
