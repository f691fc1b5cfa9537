//! The microfacet lobe of [`super::lobe_lanes`] in AVX2 intrinsics, four lanes to a 256-bit
//! register, for the configurations most scenes use: one distribution (Beckmann or GGX,
//! isotropic or not) with Smith's separable G (Beckmann's G1 by Mitsuba's rational fit, GGX's in
//! closed form) under either normalisation; the others take the generic lane code.
//!
//! Every step is the scalar code's IEEE operation in its order (`CookTorrance::lobe` and
//! `brdf::microfacet`): the same products, sums, quotients and square roots, no FMA; Rust's
//! ordered comparisons as `_OQ` predicates; its `if`s as blends of both sides; `clamp` as two
//! blends (so `−0.0` stays `−0.0`); negation as the sign bit. `exp` and the guards run lane by
//! lane through the scalar functions. So every lane has the bits of the scalar lobe
//! (`tests/brdf_models.rs`, `microfacet_lobe_lanes_have_the_scalar_bits`, every model's `::lanes`).

use std::arch::x86_64::*;
use std::f64::consts::PI;

use glam::Vec3;

use super::LANES;
use super::guard;
use super::lobe_lanes::{LobeLanes, LobeParams};
use super::microfacet::{G1Form, Masking, Ndf, NdfKind};

/// Four f64 lanes.
type D4 = __m256d;

/// [`LobeLanes`] of the pairs, or `None` for a configuration without an intrinsics form.
///
/// # Safety
/// The CPU must have AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn lobe(p: &LobeParams, ndf: &Ndf, wi: &[Vec3], wo: &[Vec3]) -> Option<LobeLanes> {
    let rational = match (ndf.kind, p.g1) {
        (NdfKind::Beckmann, G1Form::MitsubaRational) => true,
        (NdfKind::Ggx, _) => false,
        _ => return None,
    };
    if p.masking != Masking::SmithSeparable {
        return None;
    }
    let n = wi.len().min(wo.len()).min(LANES);
    let mut f = [[0.0f32; LANES]; 6];
    let mut ok = [false; LANES];
    for i in 0..n {
        let (a, b) = (wi[i], wo[i]);
        (f[0][i], f[1][i], f[2][i], f[3][i], f[4][i], f[5][i]) = (a.x, a.y, a.z, b.x, b.y, b.z);
        ok[i] = (a.z > 0.0) & (b.z > 0.0);
    }
    for i in n..LANES {
        (f[2][i], f[5][i]) = (1.0, 1.0);
    }
    let mut out = LobeLanes { value: [0.0; LANES], cos_d: [0.0; LANES], ok };
    for half in 0..2 {
        let at = 4 * half;
        // SAFETY: AVX2 is enabled for this function; every load and store stays in its array
        let (value, cos_d, n2) = unsafe {
            let load = |k: usize| _mm256_cvtps_pd(_mm_loadu_ps(f[k].as_ptr().add(at)));
            let l = unit([load(0), load(1), load(2)]);
            let v = unit([load(3), load(4), load(5)]);
            lanes(p, ndf, rational, l, v)
        };
        for i in 0..4 {
            let k = at + i;
            // `n2 > 0.0 && n2.is_finite()`
            out.ok[k] &= (n2[i] > 0.0) & (n2[i] < f64::INFINITY);
            out.cos_d[k] = cos_d[i];
            if out.ok[k] {
                out.value[k] = guard::at_most(guard::finite_or(value[i], 0.0), p.max);
            }
        }
    }
    Some(out)
}

/// The lobe of four lanes from their unit directions: (value before the guards, cosθ_d, |l + v|²).
#[inline(always)]
unsafe fn lanes(
    p: &LobeParams,
    ndf: &Ndf,
    rational: bool,
    l: [D4; 3],
    v: [D4; 3],
) -> ([f64; 4], [f64; 4], [f64; 4]) {
    // SAFETY (the whole body): the caller has AVX2
    unsafe {
        let s = [_mm256_add_pd(l[0], v[0]), _mm256_add_pd(l[1], v[1]), _mm256_add_pd(l[2], v[2])];
        let n2 = dot(s, s);
        let r = _mm256_sqrt_pd(n2);
        let h = [_mm256_div_pd(s[0], r), _mm256_div_pd(s[1], r), _mm256_div_pd(s[2], r)];
        let d = if p.ct1982 { d_unnormalized(ndf, h) } else { d_normalized(ndf, h) };
        let vh = dot(v, h);
        let g = _mm256_mul_pd(g1(ndf, rational, l, dot(l, h)), g1(ndf, rational, v, vh));
        let k = _mm256_set1_pd(if p.ct1982 { PI } else { 4.0 });
        let value = _mm256_div_pd(_mm256_mul_pd(d, g), _mm256_mul_pd(_mm256_mul_pd(k, l[2]), v[2]));
        let value = _mm256_mul_pd(_mm256_set1_pd(p.s), value);
        // `vh.clamp(0.0, 1.0)`: below 0 → 0, above 1 → 1, anything else (−0.0, NaN) as it is
        let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
        let c = _mm256_blendv_pd(vh, zero, _mm256_cmp_pd::<_CMP_LT_OQ>(vh, zero));
        let c = _mm256_blendv_pd(c, one, _mm256_cmp_pd::<_CMP_GT_OQ>(c, one));
        (store(value), store(c), store(n2))
    }
}

#[inline(always)]
unsafe fn store(x: D4) -> [f64; 4] {
    let mut a = [0.0; 4];
    // SAFETY: the caller has AVX2; `a` holds four f64
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), x) };
    a
}

/// `(a·b)` as glam forms it: `(x·x' + y·y') + z·z'`.
#[inline(always)]
unsafe fn dot(a: [D4; 3], b: [D4; 3]) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe {
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(a[0], b[0]), _mm256_mul_pd(a[1], b[1])),
            _mm256_mul_pd(a[2], b[2]),
        )
    }
}

/// glam's `normalize_or_zero`: `w · (1/|w|)` where `1/|w|` is finite and positive, else zero.
#[inline(always)]
unsafe fn unit(w: [D4; 3]) -> [D4; 3] {
    // SAFETY: the caller has AVX2
    unsafe {
        let rcp = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_sqrt_pd(dot(w, w)));
        let good = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GT_OQ>(rcp, _mm256_setzero_pd()),
            _mm256_cmp_pd::<_CMP_LT_OQ>(rcp, _mm256_set1_pd(f64::INFINITY)),
        );
        w.map(|c| _mm256_and_pd(_mm256_mul_pd(c, rcp), good))
    }
}

/// `exp` of each lane through the scalar function.
#[inline(always)]
unsafe fn exp(x: D4) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe {
        let a = store(x).map(f64::exp);
        _mm256_loadu_pd(a.as_ptr())
    }
}

/// The sign bit flipped (Rust's unary minus).
#[inline(always)]
unsafe fn neg(x: D4) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe { _mm256_xor_pd(x, _mm256_set1_pd(-0.0)) }
}

/// `x` where `h_z > 0`, else 0 (the distributions' `if !(h.z > 0.0) { return 0.0 }`).
#[inline(always)]
unsafe fn above(hz: D4, x: D4) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe { _mm256_and_pd(x, _mm256_cmp_pd::<_CMP_GT_OQ>(hz, _mm256_setzero_pd())) }
}

/// `Ndf::d`.
#[inline(always)]
unsafe fn d_normalized(ndf: &Ndf, h: [D4; 3]) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe {
        let (au, av) = (_mm256_set1_pd(ndf.alpha_u), _mm256_set1_pd(ndf.alpha_v));
        let z2 = _mm256_mul_pd(h[2], h[2]);
        let (a, b) = (_mm256_div_pd(h[0], au), _mm256_div_pd(h[1], av));
        let s = _mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b));
        let c = _mm256_set1_pd(PI * ndf.alpha_u * ndf.alpha_v);
        let d = match ndf.kind {
            NdfKind::Beckmann => {
                let e = exp(_mm256_div_pd(neg(s), z2));
                _mm256_div_pd(e, _mm256_mul_pd(_mm256_mul_pd(c, z2), z2))
            }
            NdfKind::Ggx => {
                let q = _mm256_add_pd(s, z2);
                _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(c, _mm256_mul_pd(q, q)))
            }
        };
        above(h[2], d)
    }
}

/// `Ndf::d_unnormalized`.
#[inline(always)]
unsafe fn d_unnormalized(ndf: &Ndf, h: [D4; 3]) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe {
        let (au, av) = (ndf.alpha_u, ndf.alpha_v);
        let cos2 = _mm256_mul_pd(h[2], h[2]);
        let m2 = _mm256_set1_pd(au * av);
        let qx = _mm256_div_pd(_mm256_mul_pd(h[0], h[0]), _mm256_set1_pd(au * au));
        let qy = _mm256_div_pd(_mm256_mul_pd(h[1], h[1]), _mm256_set1_pd(av * av));
        let q = _mm256_add_pd(qx, qy);
        let d = match ndf.kind {
            NdfKind::Beckmann => {
                let e = exp(neg(_mm256_div_pd(q, cos2)));
                _mm256_div_pd(e, _mm256_mul_pd(m2, _mm256_mul_pd(cos2, cos2)))
            }
            NdfKind::Ggx => {
                let q = _mm256_add_pd(q, cos2);
                _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(_mm256_mul_pd(m2, q), q))
            }
        };
        above(h[2], d)
    }
}

/// `Distribution::g1` of one distribution: 0 unless `(w·h)·w_z > 0`, then `Ndf::g1_of`
/// (0 below the horizon, 1 where `a = ∞`, else Mitsuba's rational Beckmann G1 or GGX's).
#[inline(always)]
unsafe fn g1(ndf: &Ndf, rational: bool, w: [D4; 3], wh: D4) -> D4 {
    // SAFETY: the caller has AVX2
    unsafe {
        let (zero, one, inf) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0), _mm256_set1_pd(f64::INFINITY));
        let x = _mm256_mul_pd(_mm256_set1_pd(ndf.alpha_u), w[0]);
        let y = _mm256_mul_pd(_mm256_set1_pd(ndf.alpha_v), w[1]);
        let r = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)));
        // `if r == 0.0 { ∞ } else { w_z.max(0.0) / r }` (w_z > 0 wherever the result is read)
        let a = _mm256_blendv_pd(
            _mm256_div_pd(_mm256_max_pd(w[2], zero), r),
            inf,
            _mm256_cmp_pd::<_CMP_EQ_OQ>(r, zero),
        );
        let g = if rational {
            // `if a >= 1.6 { 1 } else { (3.535a + 2.181a²) / (1 + 2.276a + 2.577a²) }`
            let c = |k: f64| _mm256_set1_pd(k);
            let num = _mm256_add_pd(_mm256_mul_pd(c(3.535), a), _mm256_mul_pd(_mm256_mul_pd(c(2.181), a), a));
            let den = _mm256_add_pd(
                _mm256_add_pd(one, _mm256_mul_pd(c(2.276), a)),
                _mm256_mul_pd(_mm256_mul_pd(c(2.577), a), a),
            );
            _mm256_blendv_pd(_mm256_div_pd(num, den), one, _mm256_cmp_pd::<_CMP_GE_OQ>(a, c(1.6)))
        } else {
            // `2a / (a + √(a² + 1))`
            let root = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(a, a), one));
            _mm256_div_pd(_mm256_mul_pd(_mm256_set1_pd(2.0), a), _mm256_add_pd(a, root))
        };
        let g = _mm256_blendv_pd(g, one, _mm256_cmp_pd::<_CMP_EQ_OQ>(a, inf));
        let up = _mm256_cmp_pd::<_CMP_GT_OQ>(w[2], zero);
        let facing = _mm256_cmp_pd::<_CMP_GT_OQ>(_mm256_mul_pd(wh, w[2]), zero);
        _mm256_and_pd(g, _mm256_and_pd(up, facing))
    }
}
