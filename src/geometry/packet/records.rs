//! The hit records of a packet's analytic hits, eight at a time:
//! [`AnalyticShape::hit_object`] for every lane whose closest hit is an analytic shape.
//!
//! Each of the scalar record's f64 steps (the point `o + t·d`, its projection onto the sphere
//! `p/|p|`, the transform to world space as glam's `DMat4::transform_point3` forms it, the
//! error bound of `geometry::shape`, the normal through the inverse transpose and its
//! normalisation `n · (1/|n|)`, the tangent `dp/du` through the matrix) is one array
//! operation over the lanes, in the scalar order, with the shape's matrices shared by every
//! lane; only the f32 roundings, `next_up` and the disk's `hypot` and the optional (u, v) stay
//! per lane. So a lane's record has the bits of `hit_object`, and the lanes' square roots and
//! divisions overlap instead of forming one dependent chain per hit.

use std::f64::consts::TAU;

use glam::{DVec3, Vec2, Vec3};

use super::{F, LANES, Picked, lanes};
use crate::geometry::hit::Hit;
use crate::geometry::shape::{AnalyticShape, MACHINE_EPSILON_F64_TO_F32, ShapeKind, object_uv};

/// The lanes' object-space points and their normals and tangents there, by coordinate.
struct Points {
    p: [F; 3],
    n: [F; 3],
    dpdu: [F; 3],
}

/// Per lane `i` with `p.pick[i]`, `out[i]` = the record `shapes[k].1.hit_object(origins[k], d,
/// t, object, needs)` of its closest root `p.best[i] = Some((t, k, d))`; other lanes are left
/// as they are.
///
/// `WIDE` takes the AVX2 intrinsics: only from `packet::records_avx2`, whose CPU has AVX2.
#[inline(always)]
pub(super) fn records_lanes<const WIDE: bool>(p: &Picked, out: &mut [Option<Hit>]) {
    let Picked { shapes, origins, best, pick, needs } = *p;
    let mut left: [Option<usize>; LANES] = [None; LANES];
    for i in 0..LANES.min(out.len()) {
        if pick[i] {
            left[i] = best[i].map(|b| b.1);
        }
    }
    // shape by shape (a packet's lanes mostly see one), each pass over all lanes
    while let Some(k) = left.iter().find_map(|&k| k) {
        let (object, shape) = &shapes[k];
        let (mut t, mut d) = ([0.0; LANES], [[0.0; LANES]; 3]);
        for i in 0..LANES {
            if left[i] == Some(k)
                && let Some((ti, _, di)) = best[i]
            {
                t[i] = ti;
                (d[0][i], d[1][i], d[2][i]) = (di.x, di.y, di.z);
            }
        }
        let pts = points(shape.kind, origins[k], &t, &d);
        #[cfg(target_arch = "x86_64")]
        // SAFETY: WIDE is true only in `packet::records_avx2`, whose CPU has AVX2
        let w = if WIDE { unsafe { world_records_avx2(shape, &pts) } } else { world_records(shape, &pts) };
        #[cfg(not(target_arch = "x86_64"))]
        let w = world_records(shape, &pts);
        for i in 0..LANES {
            if left[i] == Some(k) {
                let mut h = record(&w, i, t[i], *object);
                if needs.uv {
                    let (u, v) = object_uv(shape.kind, DVec3::new(pts.p[0][i], pts.p[1][i], pts.p[2][i]));
                    h.uv = Vec2::new(u as f32, v as f32);
                }
                out[i] = Some(h);
                left[i] = None;
            }
        }
    }
}

/// `hit_object`'s object-space part: `p = o + t·d` put back onto the surface, the normal and
/// `dp/du` there.
#[inline(always)]
fn points(kind: ShapeKind, o: DVec3, t: &F, d: &[F; 3]) -> Points {
    let [dx, dy, dz] = d;
    let (mut px, mut py, mut pz) =
        (lanes(|i| o.x + dx[i] * t[i]), lanes(|i| o.y + dy[i] * t[i]), lanes(|i| o.z + dz[i] * t[i]));
    let (zero, one) = ([0.0; LANES], [1.0; LANES]);
    match kind {
        ShapeKind::Sphere => {
            let len = lanes(|i| ((px[i] * px[i] + py[i] * py[i]) + pz[i] * pz[i]).sqrt());
            (px, py, pz) = (lanes(|i| px[i] / len[i]), lanes(|i| py[i] / len[i]), lanes(|i| pz[i] / len[i]));
            let dpdu = [lanes(|i| -py[i] * TAU), lanes(|i| px[i] * TAU), lanes(|_| 0.0 * TAU)];
            Points { p: [px, py, pz], n: [px, py, pz], dpdu }
        }
        ShapeKind::Rectangle => {
            Points { p: [px, py, zero], n: [zero, zero, one], dpdu: [[2.0; LANES], zero, zero] }
        }
        ShapeKind::Disk => {
            let (mut ux, mut uy) = (one, zero);
            for i in 0..LANES {
                let r = px[i].hypot(py[i]);
                if r > 0.0 {
                    (ux[i], uy[i]) = (px[i] / r, py[i] / r);
                }
            }
            Points { p: [px, py, zero], n: [zero, zero, one], dpdu: [ux, uy, zero] }
        }
        ShapeKind::Plane => {
            pz = zero;
            Points { p: [px, py, pz], n: [zero, zero, one], dpdu: [one, zero, zero] }
        }
    }
}

/// `hit_object`'s world-space part for every lane of `shape`'s points, rounded to f32 as
/// `hit_object` rounds it: the point, its error bound (after `next_up`), the unit normal and
/// `dp/du`, by coordinate.
struct Rounded {
    p: [[f32; LANES]; 3],
    err: [[f32; LANES]; 3],
    ng: [[f32; LANES]; 3],
    dpdu: [[f32; LANES]; 3],
}

impl Rounded {
    const ZERO: Rounded = Rounded {
        p: [[0.0; LANES]; 3],
        err: [[0.0; LANES]; 3],
        ng: [[0.0; LANES]; 3],
        dpdu: [[0.0; LANES]; 3],
    };
}

/// The error bound's factor on `|p|`: the f32 rounding with a sliver of margin.
const ROUNDING: f64 = MACHINE_EPSILON_F64_TO_F32 * (1.0 + 1e-9);

/// [`Rounded`] of `shape`'s points, lane by lane.
#[inline(always)]
fn world_records(shape: &AnalyticShape, pts: &Points) -> Rounded {
    let (m, a) = (shape.to_world().matrix(), shape.to_world().inverse_matrix());
    let [px, py, pz] = &pts.p;
    let cols = [m.x_axis, m.y_axis, m.z_axis, m.w_axis].map(|c| c.truncate().to_array());
    let rows = [a.x_axis, a.y_axis, a.z_axis].map(|r| r.truncate().to_array());
    let flip = shape.is_flipped();
    let mut w = Rounded::ZERO;
    for i in 0..LANES {
        let ([nx, ny, nz], [ux, uy, uz]) = (pts.n.map(|v| v[i]), pts.dpdu.map(|v| v[i]));
        // the inverse transpose: n · (columns of M⁻¹), then n · (1/|n|) (glam's normalize)
        let ng = rows.map(|r| (r[0] * nx + r[1] * ny) + r[2] * nz);
        let recip = 1.0 / ((ng[0] * ng[0] + ng[1] * ng[1]) + ng[2] * ng[2]).sqrt();
        for c in 0..3 {
            let [x, y, z, t] = [cols[0][c], cols[1][c], cols[2][c], cols[3][c]];
            // glam's transform_point3, its operands in its order (NaNs propagate alike):
            // w_axis + (z_axis·p_z + (y_axis·p_y + x_axis·p_x))
            let pw = t + (z * pz[i] + (y * py[i] + x * px[i]));
            // |M| |p| + |translation|, the columns added in order, then the bound
            let scale = ((t.abs() + x.abs() * (px[i].abs() + 1.0)) + y.abs() * (py[i].abs() + 1.0))
                + z.abs() * (pz[i].abs() + 1.0);
            w.p[c][i] = pw as f32;
            w.err[c][i] = ((pw.abs() * ROUNDING + scale * 1e-14) as f32).next_up();
            let n = ng[c] * recip;
            w.ng[c][i] = (if flip { -n } else { n }) as f32;
            // glam's transform_vector3: z_axis·u_z + (y_axis·u_y + x_axis·u_x)
            w.dpdu[c][i] = (z * uz + (y * uy + x * ux)) as f32;
        }
    }
    w
}

/// [`world_records`] four lanes to a 256-bit register: the same IEEE operations in the same
/// order, `as f32` as `cvtpd2ps` (round to nearest, as Rust's cast) and `f32::next_up` as
/// integer steps of the bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn world_records_avx2(shape: &AnalyticShape, pts: &Points) -> Rounded {
    use std::arch::x86_64::*;
    let (m, a) = (shape.to_world().matrix(), shape.to_world().inverse_matrix());
    let cols = [m.x_axis, m.y_axis, m.z_axis, m.w_axis].map(|c| c.truncate().to_array());
    let rows = [a.x_axis, a.y_axis, a.z_axis].map(|r| r.truncate().to_array());
    // the sign bit a flipped shape's normal changes (negation, as the scalar `-ng`)
    let flip = _mm256_set1_pd(if shape.is_flipped() { -0.0 } else { 0.0 });
    let (one, abs_mask) = (_mm256_set1_pd(1.0), _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)));
    let (mul, add) = (|x, y| _mm256_mul_pd(x, y), |x, y| _mm256_add_pd(x, y));
    let abs = |x| _mm256_and_pd(x, abs_mask);
    let splat = |v: f64| _mm256_set1_pd(v);
    let mut w = Rounded::ZERO;
    for g in (0..LANES).step_by(4) {
        // SAFETY: g + 4 ≤ LANES, so every load and store stays inside its array
        unsafe {
            let ld = |v: &F| _mm256_loadu_pd(v.as_ptr().add(g));
            let st =
                |v: &mut [f32; LANES], x: __m256d| _mm_storeu_ps(v.as_mut_ptr().add(g), _mm256_cvtpd_ps(x));
            let [px, py, pz] = pts.p.each_ref().map(ld);
            let [nx, ny, nz] = pts.n.each_ref().map(ld);
            let [ux, uy, uz] = pts.dpdu.each_ref().map(ld);
            let ng = rows.map(|r| add(add(mul(splat(r[0]), nx), mul(splat(r[1]), ny)), mul(splat(r[2]), nz)));
            let len = _mm256_sqrt_pd(add(add(mul(ng[0], ng[0]), mul(ng[1], ng[1])), mul(ng[2], ng[2])));
            let recip = _mm256_div_pd(one, len);
            for c in 0..3 {
                let [x, y, z, t] = [cols[0][c], cols[1][c], cols[2][c], cols[3][c]].map(splat);
                let pw = add(t, add(mul(z, pz), add(mul(y, py), mul(x, px))));
                let scale = add(
                    add(add(abs(t), mul(abs(x), add(abs(px), one))), mul(abs(y), add(abs(py), one))),
                    mul(abs(z), add(abs(pz), one)),
                );
                st(&mut w.p[c], pw);
                let err = _mm256_cvtpd_ps(add(mul(abs(pw), splat(ROUNDING)), mul(scale, splat(1e-14))));
                _mm_storeu_ps(w.err[c].as_mut_ptr().add(g), next_up_avx2(err));
                st(&mut w.ng[c], _mm256_xor_pd(mul(ng[c], recip), flip));
                st(&mut w.dpdu[c], add(mul(z, uz), add(mul(y, uy), mul(x, ux))));
            }
        }
    }
    w
}

/// `f32::next_up` of four lanes: NaN and +∞ stay, ±0 becomes the least subnormal, any other
/// value steps one ulp toward +∞ (its bits plus one, or minus one below zero).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn next_up_avx2(x: std::arch::x86_64::__m128) -> std::arch::x86_64::__m128 {
    use std::arch::x86_64::*;
    let (zero, one) = (_mm_setzero_ps(), _mm_set1_epi32(1));
    let bits = _mm_castps_si128(x);
    let below = _mm_castps_si128(_mm_cmp_ps(x, zero, _CMP_LT_OQ));
    // +1, or −1 (all bits set) below zero
    let stepped = _mm_castsi128_ps(_mm_add_epi32(bits, _mm_or_si128(one, below)));
    let stepped = _mm_blendv_ps(stepped, _mm_castsi128_ps(one), _mm_cmp_ps(x, zero, _CMP_EQ_OQ));
    let keep =
        _mm_or_ps(_mm_cmp_ps(x, x, _CMP_UNORD_Q), _mm_cmp_ps(x, _mm_set1_ps(f32::INFINITY), _CMP_EQ_OQ));
    _mm_blendv_ps(stepped, x, keep)
}

/// Lane `i`'s record.
#[inline(always)]
fn record(w: &Rounded, i: usize, t: f64, object: u32) -> Hit {
    let v3 = |v: &[[f32; LANES]; 3]| Vec3::new(v[0][i], v[1][i], v[2][i]);
    let ng = v3(&w.ng);
    Hit {
        t: t as f32,
        p: v3(&w.p),
        p_error: v3(&w.err),
        ng,
        ns: ng,
        uv: Vec2::ZERO,
        dpdu: v3(&w.dpdu),
        object,
        primitive: 0,
        bary: Vec3::X,
    }
}

#[cfg(test)]
mod tests {
    use glam::{DVec3, Vec3};

    use super::*;
    use crate::geometry::hit::HitNeeds;
    use crate::geometry::packet::Closest;
    use crate::geometry::shape::tests::unit_stream as stream;
    use crate::geometry::transform::Transform;

    /// Every f32 of a record, as bits (so that −0 and +0, and NaNs, count as different).
    fn bits(h: &Hit) -> Vec<u32> {
        let mut v = vec![h.t.to_bits(), h.object, h.primitive];
        for w in [h.p, h.p_error, h.ng, h.ns, h.dpdu, h.bary] {
            v.extend(w.to_array().map(f32::to_bits));
        }
        v.extend(h.uv.to_array().map(f32::to_bits));
        v
    }

    /// Each picked lane's record has the bits of the scalar `hit_object` (both compiled copies,
    /// with and without (u, v)), for every kind under uneven scales, turns and translations,
    /// turned around or not, several shapes to a packet, points on and off the surface (the
    /// solver's roots, random `t`, the origin itself, zero and huge directions); a lane not
    /// picked keeps what it held.
    #[test]
    fn every_picked_lane_has_the_bits_of_hit_object() {
        let mut u = stream(23);
        let turn = |s: f64, r: f64| {
            Transform::scale(DVec3::new(1.5 * s, 0.7, 1.1))
                .unwrap()
                .then(&Transform::rotate(DVec3::new(1.0, 2.0, 0.5), r).unwrap())
                .then(&Transform::translate(DVec3::new(0.3, -0.2, 0.5 * s)).unwrap())
        };
        let kinds = [ShapeKind::Sphere, ShapeKind::Rectangle, ShapeKind::Disk, ShapeKind::Plane];
        let mut shapes: Vec<(u32, AnalyticShape)> = Vec::new();
        for (j, kind) in kinds.into_iter().enumerate() {
            for (m, flip) in [(0, false), (1, true)] {
                let s =
                    AnalyticShape::transformed(kind, turn(1.0 + j as f64 + 10.0 * m as f64, 37.0 * j as f64));
                shapes.push((shapes.len() as u32 + 3, s.flipped(flip)));
            }
        }
        shapes.push((40, AnalyticShape::sphere(Vec3::new(0.0, 0.0, -3.0), 1.0).unwrap()));
        // the eye at the centre of this one: at t = 0 its point, normal and tangent are NaN
        shapes.push((41, AnalyticShape::sphere(Vec3::new(0.2, 2.0, 6.0), 0.5).unwrap().flipped(true)));
        let origins: Vec<DVec3> =
            shapes.iter().map(|(_, s)| s.object_origin(Vec3::new(0.2, 2.0, 6.0))).collect();
        let sentinel = Some(shapes[0].1.hit_object(DVec3::X, DVec3::Y, 0.5, 99, HitNeeds::ALL));
        let mut checked = 0;
        for n in 0..4000 {
            let mut best: Closest = [None; LANES];
            let mut pick = [false; LANES];
            for i in 0..LANES {
                // one shape for the whole packet, a few, or each lane its own
                let k = match n % 3 {
                    0 => n % shapes.len(),
                    1 => (n + i / 4) % shapes.len(),
                    _ => ((u() + 1.0) * 0.5 * shapes.len() as f64) as usize % shapes.len(),
                };
                let d = match (n + i) % 23 {
                    0 => DVec3::ZERO,
                    1 => DVec3::new(u(), u(), u()) * 1e30,
                    _ => DVec3::new(u(), u(), u()),
                };
                let t = match (n + 2 * i) % 13 {
                    0 => 0.0,
                    1 => {
                        // the root where the ray meets the surface, if it does
                        let (o, s) = (origins[k], &shapes[k].1);
                        s.intersect_object(o, d, 0.0, f32::INFINITY).unwrap_or(1.0)
                    }
                    _ => 4.0 * (u() + 1.0),
                };
                best[i] = (i % 5 != 4).then_some((t, k, d));
                pick[i] = i % 7 != 6;
            }
            for needs in [HitNeeds { uv: false }, HitNeeds::ALL] {
                let want: Vec<Option<Vec<u32>>> = (0..LANES)
                    .map(|i| match (pick[i], best[i]) {
                        (true, Some((t, k, d))) => {
                            let (obj, s) = &shapes[k];
                            Some(bits(&s.hit_object(origins[k], d, t, *obj, needs)))
                        }
                        _ => sentinel.as_ref().map(bits),
                    })
                    .collect();
                let mut out = [sentinel; LANES];
                records_lanes::<false>(
                    &Picked { shapes: &shapes, origins: &origins, best: &best, pick, needs },
                    &mut out,
                );
                let got: Vec<Option<Vec<u32>>> = out.iter().map(|h| h.as_ref().map(bits)).collect();
                assert_eq!(got, want, "packet {n}, baseline copy, {needs:?}");
                #[cfg(target_arch = "x86_64")]
                if crate::simd::avx2() {
                    let mut out = [sentinel; LANES];
                    // SAFETY: the CPU has AVX2
                    unsafe {
                        super::super::records_avx2(
                            &Picked { shapes: &shapes, origins: &origins, best: &best, pick, needs },
                            &mut out,
                        )
                    };
                    let got: Vec<Option<Vec<u32>>> = out.iter().map(|h| h.as_ref().map(bits)).collect();
                    assert_eq!(got, want, "packet {n}, AVX2 copy, {needs:?}");
                }
                checked += (0..LANES).filter(|&i| pick[i] && best[i].is_some()).count();
            }
        }
        assert!(checked > 40_000, "{checked} records checked");
    }

    /// The lanes' `next_up` is `f32::next_up` on every kind of value.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn next_up_in_lanes_is_f32_next_up() {
        use std::arch::x86_64::*;
        if !crate::simd::avx2() {
            return;
        }
        let odd = [
            0.0,
            -0.0,
            f32::from_bits(1),
            -f32::from_bits(1),
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1.0,
            -1.0,
            f32::MAX,
            -f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            3.0e-39,
            -7.5e12,
        ];
        for x in odd.chunks(4) {
            let mut got = [0f32; 4];
            // SAFETY: the CPU has AVX2; the loads and stores are of four f32
            unsafe { _mm_storeu_ps(got.as_mut_ptr(), next_up_avx2(_mm_loadu_ps(x.as_ptr()))) };
            for (g, &v) in got.iter().zip(x) {
                assert_eq!(g.to_bits(), v.next_up().to_bits(), "next_up({v:e})");
            }
        }
    }

    /// A slice shorter than a packet is written only in its own lanes.
    #[test]
    fn a_short_slice_takes_its_own_lanes() {
        let shapes = [(0u32, AnalyticShape::sphere(Vec3::ZERO, 1.0).unwrap())];
        let origins = [DVec3::new(0.0, 0.0, 5.0)];
        let best: Closest = [Some((4.0, 0, DVec3::new(0.0, 0.0, -1.0))); LANES];
        let mut out = [None; 3];
        records_lanes::<false>(
            &Picked {
                shapes: &shapes,
                origins: &origins,
                best: &best,
                pick: [true; LANES],
                needs: HitNeeds::ALL,
            },
            &mut out,
        );
        let want = shapes[0].1.hit_object(origins[0], DVec3::new(0.0, 0.0, -1.0), 4.0, 0, HitNeeds::ALL);
        assert_eq!(out, [Some(want); 3]);
        assert_eq!(want.p, Vec3::new(0.0, 0.0, 1.0));
    }
}
