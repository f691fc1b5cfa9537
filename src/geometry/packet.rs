//! Rays eight at a time: [`AnalyticShape::intersect_object`] for up to [`LANES`] object-space rays
//! that share their origin (a pinhole camera's), one ray per SIMD lane.
//!
//! Every lane computes what the scalar code computes, in the same order, as IEEE operations
//! that are correctly rounded in any lane: the sure-miss test and the solver of
//! `geometry::shape` (sphere: the cancellation-free discriminant `a (1 − |l|)(1 + |l|)` of
//! Haines et al., *Ray Tracing Gems* ch. 7; flat shapes: `t = −o_z / d_z`), the object-space
//! direction as glam's `DMat4::transform_vector3` forms it. The scalar code's early returns
//! become lane masks, so a lane's `t` and verdict carry the scalar answer's bits (tests below).
//! The loop over lanes is compiled for the SSE2 baseline and, where the CPU has it (checked at
//! run time, [`crate::simd`]), for AVX2 (no FMA: fused products would round differently). The
//! kernels are written element by element, which LLVM's SLP vectorizer packs two f64 lanes to
//! an instruction in both copies (its default limit is 128-bit vectors); the AVX2 copy's sphere
//! is written in intrinsics instead, four lanes to an instruction (`sphere_lanes_avx2`). The
//! gain is that the lanes' square roots and divisions overlap instead of forming one dependent
//! chain.

use glam::{DMat4, DVec3};

use super::hit::{Hit, HitNeeds};
use super::shape::{AnalyticShape, ShapeKind};

mod records;

/// Rays per packet: eight, so that a packet's samples give the out-of-order core enough independent
/// work in each phase of their shading (`render::integrator::sample`; four measured about 6 %
/// slower on the copper sphere).
pub const LANES: usize = 8;

type F = [f64; LANES];

/// Object-space directions and ray ranges of a packet, by coordinate.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Lanes {
    pub dx: F,
    pub dy: F,
    pub dz: F,
    pub t_min: F,
    pub t_max: F,
}

impl Lanes {
    /// The directions `d` (world space, f32) carried to object space by `inverse` exactly as
    /// `DMat4::transform_vector3` does, with the ranges `(t_min, t_max)` widened to f64.
    #[inline(always)]
    pub(super) fn new(
        inverse: &DMat4,
        d: &[[f32; 3]; LANES],
        t_min: &[f32; LANES],
        t_max: &[f32; LANES],
    ) -> Lanes {
        let (x, y, z) = (inverse.x_axis, inverse.y_axis, inverse.z_axis);
        let mut l = Lanes::default();
        for i in 0..LANES {
            let [vx, vy, vz] = d[i].map(f64::from);
            l.dx[i] = (x.x * vx + y.x * vy) + z.x * vz;
            l.dy[i] = (x.y * vx + y.y * vy) + z.y * vz;
            l.dz[i] = (x.z * vx + y.z * vy) + z.z * vz;
            l.t_min[i] = t_min[i] as f64;
            l.t_max[i] = t_max[i] as f64;
        }
        l
    }

    /// Lane `i`'s object-space direction.
    #[inline(always)]
    pub(super) fn d(&self, i: usize) -> DVec3 {
        DVec3::new(self.dx[i], self.dy[i], self.dz[i])
    }
}

/// Per lane, [`AnalyticShape::intersect_object`] of `o + t·d` over the lane's range: the root
/// and whether there is one (the root of a lane without one is meaningless).
#[cfg(test)]
fn intersect_lanes(kind: ShapeKind, o: DVec3, l: &Lanes) -> (F, [bool; LANES]) {
    intersect_lanes_in::<false>(kind, o, l)
}

/// [`intersect_lanes`]; `WIDE`: the sphere in AVX2 intrinsics (only from [`closest_avx2`]).
#[inline(always)]
fn intersect_lanes_in<const WIDE: bool>(kind: ShapeKind, o: DVec3, l: &Lanes) -> (F, [bool; LANES]) {
    let mut t = [0.0; LANES];
    let mut ok = [false; LANES];
    match kind {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: WIDE is true only in `closest_avx2`, whose CPU has AVX2
        ShapeKind::Sphere if WIDE => unsafe { sphere_lanes_avx2(o, l, &mut t, &mut ok) },
        ShapeKind::Sphere => sphere_lanes(o, l, &mut t, &mut ok),
        ShapeKind::Rectangle => flat_lanes(o, l, &mut t, &mut ok, |x, y| (x.abs() <= 1.0) & (y.abs() <= 1.0)),
        ShapeKind::Disk => flat_lanes(o, l, &mut t, &mut ok, |x, y| x * x + y * y <= 1.0),
        ShapeKind::Plane => flat_lanes(o, l, &mut t, &mut ok, |x, y| x.is_finite() & y.is_finite()),
    }
    (t, ok)
}

/// One value per lane from `f(lane)`: each step of a kernel a whole array, which the compiler
/// turns into one SIMD instruction per operation.
#[inline(always)]
fn lanes(f: impl FnMut(usize) -> f64) -> F {
    std::array::from_fn(f)
}

/// The sphere's lanes: `sphere_surely_missed`, then `AnalyticShape::solve`.
#[inline(always)]
fn sphere_lanes(o: DVec3, l: &Lanes, t: &mut F, ok: &mut [bool; LANES]) {
    let (dx, dy, dz) = (&l.dx, &l.dy, &l.dz);
    let oo = (o.x * o.x + o.y * o.y) + o.z * o.z;
    let c = oo - 1.0;
    let a = lanes(|i| (dx[i] * dx[i] + dy[i] * dy[i]) + dz[i] * dz[i]);
    let b = lanes(|i| (o.x * dx[i] + o.y * dy[i]) + o.z * dz[i]);
    let ba = lanes(|i| b[i] / a[i]);
    let (lx, ly, lz) =
        (lanes(|i| o.x - dx[i] * ba[i]), lanes(|i| o.y - dy[i] * ba[i]), lanes(|i| o.z - dz[i] * ba[i]));
    let ll = lanes(|i| ((lx[i] * lx[i] + ly[i] * ly[i]) + lz[i] * lz[i]).sqrt());
    let disc = lanes(|i| a[i] * (1.0 - ll[i]) * (1.0 + ll[i]));
    let q = lanes(|i| -(b[i] + disc[i].sqrt().copysign(b[i])));
    let (r0, r1) = (lanes(|i| q[i] / a[i]), lanes(|i| c / q[i]));
    for i in 0..LANES {
        // `&` and `|`, not `&&` and `||`: every lane computes every test, without branches
        let missed = (a[i] >= 1e-150)
            & ((l.t_min[i] >= 0.0) & (c > 0.0) & (b[i] > 0.0)
                | (b[i] * b[i] - a[i] * c < -1e-9 * (b[i] * b[i] + a[i] * (oo + 1.0))));
        let (t0, t1) = if r0[i] <= r1[i] { (r0[i], r1[i]) } else { (r1[i], r0[i]) };
        let in0 = (t0 > l.t_min[i]) & (t0 < l.t_max[i]);
        let in1 = (t1 > l.t_min[i]) & (t1 < l.t_max[i]);
        t[i] = if in0 { t0 } else { t1 };
        ok[i] = !missed & (disc[i] >= 0.0) & (q[i] != 0.0) & (in0 | in1);
    }
}

/// The flat shapes' lanes: `t = −o_z / d_z` in range with the point `(x, y)` on the shape.
#[inline(always)]
fn flat_lanes(o: DVec3, l: &Lanes, t: &mut F, ok: &mut [bool; LANES], on: impl Fn(f64, f64) -> bool) {
    for i in 0..LANES {
        let (dx, dy, dz) = (l.dx[i], l.dy[i], l.dz[i]);
        let missed = (l.t_min[i] >= 0.0) & (o.z * dz > 0.0);
        let ti = -o.z / dz;
        let (x, y) = (o.x + ti * dx, o.y + ti * dy);
        t[i] = ti;
        ok[i] = !missed & (dz != 0.0) & (ti > l.t_min[i]) & (ti < l.t_max[i]) & on(x, y);
    }
}

/// A packet's query: the analytic shapes, the shared ray origin in each one's object space
/// (`origins[k]` for `shapes[k]`), and per lane the world-space direction and `t_min`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Query<'a> {
    pub shapes: &'a [(u32, AnalyticShape)],
    pub origins: &'a [DVec3],
    pub d: [[f32; 3]; LANES],
    pub t_min: [f32; LANES],
}

/// Per lane, the closest root, the index of its shape and its object-space direction.
pub(super) type Closest = [Option<(f64, usize, DVec3)>; LANES];

/// [`intersect_lanes`] for every lane of several shapes in turn, as the scalar search does:
/// shape by shape, each lane's range (`t_max`, shrunk in place) shrinking to just above its
/// closest root so far (`(t as f32).next_up()`), a later shape winning only when strictly
/// closer.
#[inline(always)]
fn closest_lanes(q: &Query, t_max: &mut [f32; LANES]) -> Closest {
    closest_lanes_in::<false>(q, t_max)
}

/// [`closest_lanes`]; `WIDE` as in [`intersect_lanes_in`].
#[inline(always)]
fn closest_lanes_in<const WIDE: bool>(q: &Query, t_max: &mut [f32; LANES]) -> Closest {
    let mut best: Closest = [None; LANES];
    for (k, ((_, s), o)) in q.shapes.iter().zip(q.origins).enumerate() {
        let lanes = Lanes::new(s.to_world().inverse_matrix(), &q.d, &q.t_min, t_max);
        let (t, ok) = intersect_lanes_in::<WIDE>(s.kind, *o, &lanes);
        for i in 0..LANES {
            if ok[i] && best[i].is_none_or(|(bt, ..)| t[i] < bt) {
                best[i] = Some((t[i], k, lanes.d(i)));
                t_max[i] = (t[i] as f32).next_up().min(t_max[i]);
            }
        }
    }
    best
}

/// [`closest_lanes`] with the widest instructions this CPU has.
pub(super) fn closest(q: &Query, t_max: &mut [f32; LANES]) -> Closest {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        // SAFETY: `simd::avx2` holds only where the CPU has AVX2, all `closest_avx2` requires.
        return unsafe { closest_avx2(q, t_max) };
    }
    closest_lanes(q, t_max)
}

/// [`closest_lanes`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn closest_avx2(q: &Query, t_max: &mut [f32; LANES]) -> Closest {
    closest_lanes_in::<true>(q, t_max)
}

/// The lanes whose records [`records()`] builds: per lane `i` with `pick[i]`, the closest root
/// `best[i] = Some((t, k, d))` on `shapes[k]` (object-space origin `origins[k]`), with the parts
/// of the record `needs` asks for.
pub(super) struct Picked<'a> {
    pub shapes: &'a [(u32, AnalyticShape)],
    pub origins: &'a [DVec3],
    pub best: &'a Closest,
    pub pick: [bool; LANES],
    pub needs: HitNeeds,
}

/// Each picked lane's record `out[i]`, the one [`AnalyticShape::hit_object`] gives its closest
/// root (`records::records_lanes`), with the widest instructions this CPU has.
pub(super) fn records(p: &Picked, out: &mut [Option<Hit>]) {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        // SAFETY: `simd::avx2` holds only where the CPU has AVX2, all `records_avx2` requires.
        return unsafe { records_avx2(p, out) };
    }
    records::records_lanes::<false>(p, out)
}

/// [`records()`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn records_avx2(p: &Picked, out: &mut [Option<Hit>]) {
    records::records_lanes::<true>(p, out)
}

/// [`sphere_lanes`] four lanes to a 256-bit register, the same IEEE operations in the same
/// order (Rust's ordered comparisons as `_OQ` predicates, `!=` as `_NEQ_UQ`, negation and
/// `copysign` as sign-bit logic), so every lane has its bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sphere_lanes_avx2(o: DVec3, l: &Lanes, t: &mut F, ok: &mut [bool; LANES]) {
    use std::arch::x86_64::*;
    let oo = (o.x * o.x + o.y * o.y) + o.z * o.z;
    let c = oo - 1.0;
    let (ox, oy, oz, vc) = (_mm256_set1_pd(o.x), _mm256_set1_pd(o.y), _mm256_set1_pd(o.z), _mm256_set1_pd(c));
    let (one, zero, sign) = (_mm256_set1_pd(1.0), _mm256_setzero_pd(), _mm256_set1_pd(-0.0));
    for g in (0..LANES).step_by(4) {
        // SAFETY: g + 4 ≤ LANES, so every load and store stays inside its array
        unsafe {
            let ld = |a: &F| _mm256_loadu_pd(a.as_ptr().add(g));
            let (dx, dy, dz, tmin, tmax) = (ld(&l.dx), ld(&l.dy), ld(&l.dz), ld(&l.t_min), ld(&l.t_max));
            let (mul, add, sub) =
                (|x, y| _mm256_mul_pd(x, y), |x, y| _mm256_add_pd(x, y), |x, y| _mm256_sub_pd(x, y));
            let a = add(add(mul(dx, dx), mul(dy, dy)), mul(dz, dz));
            let b = add(add(mul(ox, dx), mul(oy, dy)), mul(oz, dz));
            let ba = _mm256_div_pd(b, a);
            let (lx, ly, lz) = (sub(ox, mul(dx, ba)), sub(oy, mul(dy, ba)), sub(oz, mul(dz, ba)));
            let ll = _mm256_sqrt_pd(add(add(mul(lx, lx), mul(ly, ly)), mul(lz, lz)));
            let disc = mul(mul(a, sub(one, ll)), add(one, ll));
            let root = _mm256_sqrt_pd(disc);
            // copysign(root, b), then -(b + that)
            let signed = _mm256_or_pd(_mm256_andnot_pd(sign, root), _mm256_and_pd(sign, b));
            let q = _mm256_xor_pd(add(b, signed), sign);
            let (r0, r1) = (_mm256_div_pd(q, a), _mm256_div_pd(vc, q));
            let bb = mul(b, b);
            let far = _mm256_and_pd(
                _mm256_and_pd(_mm256_cmp_pd(tmin, zero, _CMP_GE_OQ), _mm256_cmp_pd(vc, zero, _CMP_GT_OQ)),
                _mm256_cmp_pd(b, zero, _CMP_GT_OQ),
            );
            let bound = mul(_mm256_set1_pd(-1e-9), add(bb, mul(a, _mm256_set1_pd(oo + 1.0))));
            let neg = _mm256_cmp_pd(sub(bb, mul(a, vc)), bound, _CMP_LT_OQ);
            let missed =
                _mm256_and_pd(_mm256_cmp_pd(a, _mm256_set1_pd(1e-150), _CMP_GE_OQ), _mm256_or_pd(far, neg));
            let first = _mm256_cmp_pd(r0, r1, _CMP_LE_OQ);
            let (t0, t1) = (_mm256_blendv_pd(r1, r0, first), _mm256_blendv_pd(r0, r1, first));
            let inside =
                |x| _mm256_and_pd(_mm256_cmp_pd(x, tmin, _CMP_GT_OQ), _mm256_cmp_pd(x, tmax, _CMP_LT_OQ));
            let (in0, in1) = (inside(t0), inside(t1));
            _mm256_storeu_pd(t.as_mut_ptr().add(g), _mm256_blendv_pd(t1, t0, in0));
            let good = _mm256_and_pd(
                _mm256_and_pd(_mm256_cmp_pd(disc, zero, _CMP_GE_OQ), _mm256_cmp_pd(q, zero, _CMP_NEQ_UQ)),
                _mm256_or_pd(in0, in1),
            );
            let bits = _mm256_movemask_pd(_mm256_andnot_pd(missed, good));
            for k in 0..4 {
                ok[g + k] = (bits >> k) & 1 != 0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::geometry::ray::Ray;
    use crate::geometry::shape::tests::unit_stream as stream;
    use crate::geometry::transform::Transform;

    /// Each lane's verdict and root (the baseline copy) have the bits of the scalar
    /// `intersect_object`, for every kind, for rays toward random points around the shape and
    /// in random directions, from outside and inside, with `t_min` 0 and below 0 and finite and
    /// infinite `t_max`.
    #[test]
    fn every_lane_is_the_scalar_intersection() {
        let mut u = stream(11);
        let mut hits = 0;
        for kind in [ShapeKind::Sphere, ShapeKind::Rectangle, ShapeKind::Disk, ShapeKind::Plane] {
            // scaled unevenly and turned, so that every matrix entry enters the directions
            let t = Transform::scale(DVec3::new(1.5, 0.7, 1.1))
                .unwrap()
                .then(&Transform::rotate(DVec3::new(1.0, 2.0, 0.5), 37.0).unwrap())
                .then(&Transform::translate(DVec3::new(0.3, -0.2, 0.5)).unwrap());
            let s = AnalyticShape::transformed(kind, t);
            for i in 0..5000 {
                let o = Vec3::new(u() as f32, u() as f32, u() as f32) * [0.5, 3.0, 40.0][i % 3];
                let mut d = [[0.0f32; 3]; LANES];
                let t_min = [if i % 7 == 0 { -1.0 } else { 0.0 }; LANES];
                let t_max = [if i % 4 == 0 { 2.0 } else { f32::INFINITY }; LANES];
                for dl in d.iter_mut() {
                    let target = Vec3::new(u() as f32, u() as f32, u() as f32) * 1.6;
                    let v = if i % 5 == 0 { Vec3::new(u() as f32, u() as f32, 0.0) } else { target - o };
                    *dl = v.to_array();
                }
                let oo = s.object_origin(o);
                let lanes = Lanes::new(s.to_world().inverse_matrix(), &d, &t_min, &t_max);
                let (tl, ok) = intersect_lanes(kind, oo, &lanes);
                #[cfg(target_arch = "x86_64")]
                if crate::simd::avx2() {
                    // the AVX2 copy (the sphere's intrinsics) finds the same verdicts and roots
                    let (tw, okw) = intersect_lanes_in::<true>(kind, oo, &lanes);
                    assert_eq!(okw, ok, "{kind:?}");
                    for j in (0..LANES).filter(|&j| ok[j]) {
                        assert_eq!(tw[j].to_bits(), tl[j].to_bits(), "{kind:?} lane {j}");
                    }
                }
                for j in 0..LANES {
                    let ray = Ray { o, d: Vec3::from(d[j]), t_min: t_min[j], t_max: t_max[j] };
                    let want = s.intersect_t(&ray);
                    let got = ok[j].then_some(tl[j]);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{kind:?} ray {ray:?}");
                    hits += want.is_some() as u32;
                }
            }
        }
        assert!(hits > 20_000, "{hits} hits: the sweep must hit often");
    }

    /// The copy the dispatch picks (AVX2 on most x86-64 CPUs; the baseline itself elsewhere,
    /// where this cannot fail) finds the baseline's closest hits, ranges and directions.
    #[test]
    fn both_compiled_copies_find_the_same_closest_hits() {
        let mut u = stream(5);
        let shapes: Vec<(u32, AnalyticShape)> = [
            AnalyticShape::sphere(Vec3::new(0.0, 0.0, -3.0), 1.0).unwrap(),
            AnalyticShape::sphere(Vec3::new(0.5, 0.2, -2.0), 0.4).unwrap(),
            AnalyticShape::plane(Vec3::new(0.0, -1.0, 0.0), Vec3::Y).unwrap(),
        ]
        .into_iter()
        .enumerate()
        .map(|(i, s)| (i as u32, s))
        .collect();
        let origins: Vec<DVec3> = shapes.iter().map(|(_, s)| s.object_origin(Vec3::ZERO)).collect();
        for _ in 0..2000 {
            let mut d = [[0.0f32; 3]; LANES];
            for dl in d.iter_mut() {
                *dl = [u() as f32, u() as f32, -1.0];
            }
            let t_min = std::array::from_fn(|i| [0.0, -1.0, 0.0, 2.5][i % 4]);
            let q = Query { shapes: &shapes, origins: &origins, d, t_min };
            let mut tm_a = std::array::from_fn(|i| [f32::INFINITY, 3.0, f32::INFINITY, 2.6][i % 4]);
            let mut tm_b = tm_a;
            let a = closest_lanes(&q, &mut tm_a);
            let b = closest(&q, &mut tm_b);
            assert_eq!(a, b);
            assert_eq!(tm_a, tm_b);
        }
    }
}
