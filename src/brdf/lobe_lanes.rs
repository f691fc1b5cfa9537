//! The microfacet lobe of [`CookTorrance::lobe`](super::cook_torrance::CookTorrance::lobe),
//! `s D G / norm` and cosθ_d, for up to eight direction pairs at once.
//!
//! Each f64 step of the scalar lobe (the unit directions of `half_vector_f64`, their half
//! vector, D of `Ndf::d` or `Ndf::d_unnormalized`, G of `Distribution::g`, the normalisation
//! and the guards) is one array operation over the lanes, in the scalar order; the scalar
//! code's early returns become masks, and what has no array form (`exp`, `erfc`, the guards'
//! counter) runs lane by lane through the same scalar functions. So every lane has the bits of
//! `lobe` for its pair (`microfacet_lobe_lanes_have_the_scalar_bits` in `tests/brdf_models.rs`),
//! and the lanes' square roots and divisions overlap instead of forming one dependent chain per
//! pair. Compiled for the SSE2 baseline and, where the CPU has it ([`crate::simd`]), for AVX2,
//! whose copy runs the common configurations in intrinsics (`brdf::lobe_avx2`); none uses FMA.
//! A mixture of slopes has no lane form here: [`lobe_lanes`] returns `None` and the caller runs
//! the scalar lobe.

use std::f64::consts::PI;

use glam::Vec3;

use super::LANES;
use super::cook_torrance::{CookTorrance, MAX_LOBE, Normalization};
use super::guard;
use super::microfacet::{
    Distribution, G1Form, Masking, Ndf, NdfKind, beckmann_g1_rational, beckmann_lambda, ggx_lambda,
};

type F = [f64; LANES];

/// One value per lane from `f(lane)` (each kernel step a whole array).
#[inline(always)]
fn lanes(mut f: impl FnMut(usize) -> f64) -> F {
    let mut a = [0.0; LANES];
    for (i, a) in a.iter_mut().enumerate() {
        *a = f(i);
    }
    a
}

/// One flag per lane from `f(lane)`.
#[inline(always)]
fn mask(mut f: impl FnMut(usize) -> bool) -> [bool; LANES] {
    let mut a = [false; LANES];
    for (i, a) in a.iter_mut().enumerate() {
        *a = f(i);
    }
    a
}

/// Unit f64 vectors by coordinate.
#[derive(Clone, Copy)]
struct V3 {
    x: F,
    y: F,
    z: F,
}

impl V3 {
    #[inline(always)]
    fn dot(&self, o: &V3) -> F {
        lanes(|i| (self.x[i] * o.x[i] + self.y[i] * o.y[i]) + self.z[i] * o.z[i])
    }
}

/// What the lobe's lanes give: per lane `Some((value, cosθ_d))` where `ok`, as `lobe` does.
pub struct LobeLanes {
    /// `s D G / norm`, guarded as `lobe` guards it.
    pub value: F,
    /// cosθ_d = v·h clamped to [0, 1].
    pub cos_d: F,
    /// False where `lobe` returns `None` (a direction at or below the horizon, no half vector).
    pub ok: [bool; LANES],
}

/// The lobe's parameters (those of [`CookTorranceConfig`](super::cook_torrance::CookTorranceConfig)
/// it reads).
#[derive(Clone, Copy, Debug)]
pub struct LobeParams<'a> {
    /// D (only a single distribution has a lane form).
    pub distribution: &'a Distribution,
    /// G.
    pub masking: Masking,
    /// How Smith's G1 is evaluated.
    pub g1: G1Form,
    /// `true`: `D_u G / (π (n·l)(n·v))` (ct1982); `false`: `D G / (4 (n·l)(n·v))` (walter2007).
    pub ct1982: bool,
    /// The specular fraction s.
    pub s: f64,
    /// The saturation the value is guarded to.
    pub max: f64,
}

/// [`LobeLanes`] of the pairs `(wi[i], wo[i])` (at most [`LANES`]); `None` for a mixture of
/// slopes (no lane form).
pub fn lobe_lanes(p: &LobeParams, wi: &[Vec3], wo: &[Vec3]) -> Option<LobeLanes> {
    let Distribution::Single(ndf) = p.distribution else { return None };
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time)
        return Some(unsafe { lobe_avx2(p, ndf, wi, wo) });
    }
    Some(lobe_in(p, ndf, wi, wo))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lobe_avx2(p: &LobeParams, ndf: &Ndf, wi: &[Vec3], wo: &[Vec3]) -> LobeLanes {
    // SAFETY: this copy runs only where the CPU has AVX2
    match unsafe { super::lobe_avx2::lobe(p, ndf, wi, wo) } {
        Some(l) => l,
        None => lobe_in(p, ndf, wi, wo),
    }
}

/// `half_vector_f64`'s `normalize_or_zero` of the f32 directions `w`, by coordinate.
#[inline(always)]
fn unit(w: &[Vec3]) -> V3 {
    let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [1.0; LANES]);
    for (i, w) in w.iter().enumerate().take(LANES) {
        (x[i], y[i], z[i]) = (w.x as f64, w.y as f64, w.z as f64);
    }
    let rcp = lanes(|i| 1.0 / ((x[i] * x[i] + y[i] * y[i]) + z[i] * z[i]).sqrt());
    // `rcp.is_finite() && rcp > 0.0` without the branch
    let good = |i: usize| (rcp[i] > 0.0) & (rcp[i] < f64::INFINITY);
    V3 {
        x: lanes(|i| if good(i) { x[i] * rcp[i] } else { 0.0 }),
        y: lanes(|i| if good(i) { y[i] * rcp[i] } else { 0.0 }),
        z: lanes(|i| if good(i) { z[i] * rcp[i] } else { 0.0 }),
    }
}

#[inline(always)]
fn lobe_in(p: &LobeParams, ndf: &Ndf, wi: &[Vec3], wo: &[Vec3]) -> LobeLanes {
    let n = wi.len().min(wo.len()).min(LANES);
    let mut ok = mask(|i| (i < n) && (wi[i].z > 0.0) & (wo[i].z > 0.0));
    let (l, v) = (unit(wi), unit(wo));
    let (sx, sy, sz) = (lanes(|i| l.x[i] + v.x[i]), lanes(|i| l.y[i] + v.y[i]), lanes(|i| l.z[i] + v.z[i]));
    let n2 = lanes(|i| (sx[i] * sx[i] + sy[i] * sy[i]) + sz[i] * sz[i]);
    for i in 0..LANES {
        // `n2 > 0.0 && n2.is_finite()`
        ok[i] &= (n2[i] > 0.0) & (n2[i] < f64::INFINITY);
    }
    let r = lanes(|i| n2[i].sqrt());
    let h = V3 { x: lanes(|i| sx[i] / r[i]), y: lanes(|i| sy[i] / r[i]), z: lanes(|i| sz[i] / r[i]) };
    let d = if p.ct1982 { d_unnormalized(ndf, &h) } else { d_normalized(ndf, &h) };
    let g = g_lanes(ndf, p.masking, p.g1, &l, &v, &h, &ok);
    let value = if p.ct1982 {
        lanes(|i| d[i] * g[i] / (PI * l.z[i] * v.z[i]))
    } else {
        lanes(|i| d[i] * g[i] / (4.0 * l.z[i] * v.z[i]))
    };
    let mut value = lanes(|i| p.s * value[i]);
    for i in 0..LANES {
        if ok[i] {
            value[i] = guard::at_most(guard::finite_or(value[i], 0.0), p.max);
        }
    }
    let vh = v.dot(&h);
    LobeLanes { value, cos_d: lanes(|i| vh[i].clamp(0.0, 1.0)), ok }
}

/// `Ndf::d`: normalised D(h), 0 for h below the surface.
#[inline(always)]
fn d_normalized(ndf: &Ndf, h: &V3) -> F {
    let (au, av) = (ndf.alpha_u, ndf.alpha_v);
    let z2 = lanes(|i| h.z[i] * h.z[i]);
    let s = lanes(|i| {
        let (a, b) = (h.x[i] / au, h.y[i] / av);
        a * a + b * b
    });
    let d = match ndf.kind {
        NdfKind::Beckmann => {
            let arg = lanes(|i| -s[i] / z2[i]);
            let mut e = [0.0; LANES];
            for i in 0..LANES {
                e[i] = arg[i].exp();
            }
            lanes(|i| e[i] / (PI * au * av * z2[i] * z2[i]))
        }
        NdfKind::Ggx => lanes(|i| {
            let q = s[i] + z2[i];
            1.0 / (PI * au * av * (q * q))
        }),
    };
    lanes(|i| if h.z[i] > 0.0 { d[i] } else { 0.0 })
}

/// `Ndf::d_unnormalized`: Cook & Torrance's D without 1/π, 0 for h below the surface.
#[inline(always)]
fn d_unnormalized(ndf: &Ndf, h: &V3) -> F {
    let (au, av) = (ndf.alpha_u, ndf.alpha_v);
    let cos2 = lanes(|i| h.z[i] * h.z[i]);
    let m2 = au * av;
    let q = lanes(|i| h.x[i] * h.x[i] / (au * au) + h.y[i] * h.y[i] / (av * av));
    let d = match ndf.kind {
        NdfKind::Beckmann => {
            let t = lanes(|i| q[i] / cos2[i]);
            let mut e = [0.0; LANES];
            for i in 0..LANES {
                e[i] = (-t[i]).exp();
            }
            lanes(|i| e[i] / (m2 * (cos2[i] * cos2[i])))
        }
        NdfKind::Ggx => lanes(|i| {
            let q = q[i] + cos2[i];
            1.0 / (m2 * q * q)
        }),
    };
    lanes(|i| if h.z[i] > 0.0 { d[i] } else { 0.0 })
}

/// `Ndf::a` of the unit directions `w`: `1/(α_o tanθ)` (+∞ where the projected slope is 0).
#[inline(always)]
fn a_of(ndf: &Ndf, w: &V3) -> F {
    let (au, av) = (ndf.alpha_u, ndf.alpha_v);
    lanes(|i| {
        let (x, y) = (au * w.x[i], av * w.y[i]);
        let r = (x * x + y * y).sqrt();
        if r == 0.0 { f64::INFINITY } else { w.z[i].max(0.0) / r }
    })
}

/// `Ndf::g1_of` at the lanes' `a` (`up`: `w.z > 0`).
#[inline(always)]
fn g1_of(ndf: &Ndf, form: G1Form, a: &F, up: &[bool; LANES]) -> F {
    let g = match (ndf.kind, form) {
        (NdfKind::Beckmann, G1Form::MitsubaRational) => lanes(|i| beckmann_g1_rational(a[i])),
        (NdfKind::Ggx, _) => lanes(|i| 2.0 * a[i] / (a[i] + (a[i] * a[i] + 1.0).sqrt())),
        (NdfKind::Beckmann, G1Form::Exact) => {
            let mut g = [0.0; LANES];
            for i in 0..LANES {
                if up[i] && a[i] != f64::INFINITY {
                    g[i] = 1.0 / (1.0 + beckmann_lambda(a[i]));
                }
            }
            g
        }
    };
    lanes(|i| {
        if !up[i] {
            0.0
        } else if a[i] == f64::INFINITY {
            1.0
        } else {
            g[i]
        }
    })
}

/// `Ndf::lambda` at the lanes' `a` (`up`: `w.z > 0`).
#[inline(always)]
fn lambda_of(ndf: &Ndf, form: G1Form, a: &F, up: &[bool; LANES]) -> F {
    let mut lam = [0.0; LANES];
    for i in 0..LANES {
        lam[i] = if !up[i] {
            f64::INFINITY
        } else if a[i] == f64::INFINITY {
            0.0
        } else {
            match (ndf.kind, form) {
                (NdfKind::Beckmann, G1Form::Exact) => beckmann_lambda(a[i]),
                (NdfKind::Beckmann, G1Form::MitsubaRational) => {
                    let g1 = beckmann_g1_rational(a[i]);
                    if g1 > 0.0 { 1.0 / g1 - 1.0 } else { f64::INFINITY }
                }
                (NdfKind::Ggx, _) => ggx_lambda(a[i]),
            }
        };
    }
    lam
}

/// `Distribution::g` of one distribution (lanes where `ok` is false are left meaningless).
#[inline(always)]
fn g_lanes(ndf: &Ndf, masking: Masking, form: G1Form, l: &V3, v: &V3, h: &V3, ok: &[bool; LANES]) -> F {
    let vh = v.dot(h);
    match masking {
        Masking::VCavity => lanes(|i| {
            let (nh, nv, nl, vh) = (h.z[i], v.z[i], l.z[i], vh[i]);
            if !(nh > 0.0 && nv > 0.0 && nl > 0.0 && vh > 0.0) {
                0.0
            } else {
                (2.0 * nh * nv / vh).min(2.0 * nh * nl / vh).min(1.0)
            }
        }),
        Masking::SmithSeparable => {
            let lh = l.dot(h);
            let g1 = |w: &V3, wh: &F| {
                let up = mask(|i| ok[i] & (w.z[i] > 0.0));
                let g = g1_of(ndf, form, &a_of(ndf, w), &up);
                lanes(|i| if !(wh[i] * w.z[i] > 0.0) { 0.0 } else { g[i] })
            };
            let (gl, gv) = (g1(l, &lh), g1(v, &vh));
            lanes(|i| gl[i] * gv[i])
        }
        Masking::SmithCorrelated => {
            let lh = l.dot(h);
            let up = |w: &V3| mask(|i| ok[i] & (w.z[i] > 0.0));
            let (ul, uv) = (up(l), up(v));
            let (ll, lv) =
                (lambda_of(ndf, form, &a_of(ndf, l), &ul), lambda_of(ndf, form, &a_of(ndf, v), &uv));
            lanes(|i| {
                if !(lh[i] * l.z[i] > 0.0 && vh[i] * v.z[i] > 0.0) {
                    0.0
                } else {
                    1.0 / (1.0 + ll[i] + lv[i])
                }
            })
        }
    }
}

impl CookTorrance {
    /// [`CookTorrance::lobe`] of up to [`LANES`] pairs `(wi[i], wo[i])`, each with its bits:
    /// as array operations for a single distribution (`brdf::lobe_lanes`), pair by pair for a
    /// mixture.
    pub fn lobe_lanes<'a>(&'a self, wi: &'a [Vec3], wo: &'a [Vec3]) -> Lobes<'a> {
        let c = self.config();
        let p = LobeParams {
            distribution: &c.distribution,
            masking: c.masking,
            g1: c.g1,
            ct1982: c.normalization == Normalization::Ct1982,
            s: c.s,
            max: MAX_LOBE,
        };
        Lobes { lanes: lobe_lanes(&p, wi, wo), ct: self, wi, wo }
    }
}

/// [`CookTorrance::lobe_lanes`]: the lanes' lobes, or the pairs for the scalar lobe.
pub struct Lobes<'a> {
    lanes: Option<LobeLanes>,
    ct: &'a CookTorrance,
    wi: &'a [Vec3],
    wo: &'a [Vec3],
}

impl Lobes<'_> {
    /// The lanes' lobes (`None`: a mixture, evaluated pair by pair in [`Lobes::at`]).
    #[inline(always)]
    pub fn lanes(&self) -> Option<&LobeLanes> {
        self.lanes.as_ref()
    }

    /// Pair `i`'s `lobe` (`None` below the horizon).
    #[inline(always)]
    pub fn at(&self, i: usize) -> Option<(f64, f64)> {
        match &self.lanes {
            Some(l) => l.ok[i].then(|| (l.value[i], l.cos_d[i])),
            None => self.ct.lobe(self.wi[i], self.wo[i]),
        }
    }
}
