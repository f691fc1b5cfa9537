//! Watertight ray–triangle intersection.
//!
//! S. Woop, C. Benthin, I. Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013, with
//! the conservative `t > δt` test and hit-point error bound of pbrt-v4 (§6.5.3, §6.8.4).
//!
//! Per ray: the axis `kz` where |d| is largest becomes z, and the shear
//! `S = (−d_kx/d_kz, −d_ky/d_kz, 1/d_kz)` maps the ray to the +z axis through the origin. Here the
//! permutation and shear are one 3×3 matrix `M` (columns kx → e_x, ky → e_y, kz → S), so a
//! vertex is `v' = M (v − o)`: exactly `x' = (v−o)_kx + S_x (v−o)_kz`, as in the paper (the other
//! products are exact zeros). The edge functions `e_i = x_j y_k − y_j x_k` are computed without
//! FMA, so the two triangles that share an edge compute bit-identical values of opposite sign,
//! and a zero is re-evaluated in f64 (where the products of f32 values are exact). A ray
//! through an edge or a vertex therefore hits at least one of the triangles that share it:
//! nothing leaks.

use glam::{Mat3A, Vec3, Vec3A, Vec3Swizzles};

use super::ray::{Ray, gamma};

/// A ray prepared for [`intersect`]: the shear matrix and the origin.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    m: Mat3A,
    o: Vec3A,
    /// For [`intersect_soa`]: `rows[r][c]` is `m`'s entry (row r, column c) in every lane.
    rows: [[Vec3A; 3]; 3],
    /// For [`intersect_soa`]: each coordinate of `o` in every lane.
    o_splat: [Vec3A; 3],
}

impl WatertightRay {
    #[inline]
    /// Prepare `ray` for watertight intersection (Woop et al. 2013): the dominant axis and shear.
    pub fn new(ray: &Ray) -> Self {
        let d = ray.d;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky); // keep the winding (handedness) of the projection
        }
        let s = Vec3A::new(-d[kx] / d[kz], -d[ky] / d[kz], 1.0 / d[kz]);
        let mut cols = [Vec3A::ZERO; 3];
        cols[kx] = Vec3A::X;
        cols[ky] = Vec3A::Y;
        cols[kz] = s;
        let m = Mat3A::from_cols(cols[0], cols[1], cols[2]);
        let (x, y, z) = (m.x_axis, m.y_axis, m.z_axis);
        let s = Vec3A::splat;
        let rows = [[s(x.x), s(y.x), s(z.x)], [s(x.y), s(y.y), s(z.y)], [s(x.z), s(y.z), s(z.z)]];
        let o = Vec3A::from(ray.o);
        WatertightRay { m, o, rows, o_splat: [s(o.x), s(o.y), s(o.z)] }
    }
}

/// A hit on one triangle: `t` and the barycentric weights of v0, v1, v2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Barycentric weights of v0, v1, v2.
    pub b: [f32; 3],
}

#[inline(always)]
fn edge(ax: f32, ay: f32, bx: f32, by: f32) -> f32 {
    ax * by - ay * bx
}

#[inline(never)]
#[cold]
fn edge64(ax: f32, ay: f32, bx: f32, by: f32) -> f32 {
    (ax as f64 * by as f64 - ay as f64 * bx as f64) as f32
}

/// Intersect the triangle `v` with the prepared ray over `t_min < t < t_max`.
#[inline(always)]
pub fn intersect(wr: &WatertightRay, v: &[Vec3A; 3], t_min: f32, t_max: f32) -> Option<TriangleHit> {
    let p = [wr.m * (v[0] - wr.o), wr.m * (v[1] - wr.o), wr.m * (v[2] - wr.o)];
    intersect_projected(&p, t_min, t_max)
}

/// [`intersect`] from the vertices already mapped to ray space (`M (v − o)`).
#[inline(always)]
fn intersect_projected(p: &[Vec3A; 3], t_min: f32, t_max: f32) -> Option<TriangleHit> {
    let [p0, p1, p2] = *p;
    let mut e0 = edge(p1.x, p1.y, p2.x, p2.y);
    let mut e1 = edge(p2.x, p2.y, p0.x, p0.y);
    let mut e2 = edge(p0.x, p0.y, p1.x, p1.y);
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        e0 = edge64(p1.x, p1.y, p2.x, p2.y);
        e1 = edge64(p2.x, p2.y, p0.x, p0.y);
        e2 = edge64(p0.x, p0.y, p1.x, p1.y);
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    // t scaled by det; reject outside (0, t_max) before dividing
    let ts = e0 * p0.z + e1 * p1.z + e2 * p2.z;
    if det < 0.0 && (ts >= 0.0 || ts < t_max * det) {
        return None;
    }
    if det > 0.0 && (ts <= 0.0 || ts > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = ts * inv_det;
    // pbrt-v4's bound on the error of t: a hit closer than δt may be a rounding artefact
    let max_zt = Vec3::new(p0.z, p1.z, p2.z).abs().max_element();
    let max_xt = Vec3::new(p0.x, p1.x, p2.x).abs().max_element();
    let max_yt = Vec3::new(p0.y, p1.y, p2.y).abs().max_element();
    let delta_z = gamma(3) * max_zt;
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = Vec3::new(e0, e1, e2).abs().max_element();
    let delta_t = 3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
    if !(t > delta_t && t > t_min && t < t_max) {
        return None;
    }
    Some(TriangleHit { t, b: [e0 * inv_det, e1 * inv_det, e2 * inv_det] })
}

/// A triangle stored by coordinate for [`intersect_soa`]: `x` holds the x of v0, v1, v2 in its
/// first three lanes, and so on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleSoa {
    pub x: Vec3A,
    pub y: Vec3A,
    pub z: Vec3A,
}

impl TriangleSoa {
    /// The triangle `v0, v1, v2` by coordinate.
    #[inline]
    pub fn new(v: &[Vec3A; 3]) -> Self {
        let c = |k: usize| Vec3A::new(v[0][k], v[1][k], v[2][k]);
        TriangleSoa { x: c(0), y: c(1), z: c(2) }
    }

    /// The vertices back (exactly).
    #[inline]
    pub fn vertices(&self) -> [Vec3A; 3] {
        [0, 1, 2].map(|i| Vec3A::new(self.x[i], self.y[i], self.z[i]))
    }
}

/// [`intersect`] with the three vertices in the lanes of one vector per coordinate: the same
/// operations in the same order on every value, so the result has the same bits.
///
/// Lane i of `px` is `(m (v_i − o)).x` summed as `glam::Mat3A * Vec3A` does
/// (`(m_x0 d_x + m_x1 d_y) + m_x2 d_z`), and lane i of `e` is `edge(p_{i+1}, p_{i+2})`, from
/// the lanes rotated by one and by two. The sums over the lanes (`det`, `t·det`) keep the order
/// of [`intersect`]; a hit goes on to [`intersect`]'s own tail.
#[inline(always)]
pub fn intersect_soa(wr: &WatertightRay, v: &TriangleSoa, t_min: f32, t_max: f32) -> Option<TriangleHit> {
    let d = [v.x - wr.o_splat[0], v.y - wr.o_splat[1], v.z - wr.o_splat[2]];
    let row = |r: [Vec3A; 3]| r[0] * d[0] + r[1] * d[1] + r[2] * d[2];
    let (px, py, pz) = (row(wr.rows[0]), row(wr.rows[1]), row(wr.rows[2]));
    let e = px.yzx() * py.zxy() - py.yzx() * px.zxy();
    let zero = Vec3A::ZERO;
    if e.cmpeq(zero).any() {
        return intersect_lanes(px, py, pz, t_min, t_max);
    }
    if e.cmplt(zero).any() && e.cmpgt(zero).any() {
        return None;
    }
    let det = e.x + e.y + e.z;
    let ez = e * pz;
    let ts = ez.x + ez.y + ez.z;
    if det < 0.0 && (ts >= 0.0 || ts < t_max * det) {
        return None;
    }
    if det > 0.0 && (ts <= 0.0 || ts > t_max * det) {
        return None;
    }
    intersect_lanes(px, py, pz, t_min, t_max)
}

/// [`intersect`] from the projected vertices in lanes (the rare paths of [`intersect_soa`]).
#[inline(never)]
fn intersect_lanes(px: Vec3A, py: Vec3A, pz: Vec3A, t_min: f32, t_max: f32) -> Option<TriangleHit> {
    let p = [0, 1, 2].map(|i| Vec3A::new(px[i], py[i], pz[i]));
    intersect_projected(&p, t_min, t_max)
}

/// The hit point `Σ b_i v_i` and its error bound `γ7 Σ |b_i v_i|` (pbrt-v4 §6.8.4).
#[inline]
pub fn hit_point(v: &[Vec3; 3], b: [f32; 3]) -> (Vec3, Vec3) {
    let (a, c, e) = (v[0] * b[0], v[1] * b[1], v[2] * b[2]);
    (a + c + e, (a.abs() + c.abs() + e.abs()) * gamma(7))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [Vec3A; 3] {
        [Vec3A::from(a), Vec3A::from(b), Vec3A::from(c)]
    }

    fn hit(o: [f32; 3], d: [f32; 3], v: &[Vec3A; 3]) -> Option<TriangleHit> {
        let r = Ray::new(Vec3::from(o), Vec3::from(d));
        intersect(&WatertightRay::new(&r), v, r.t_min, r.t_max)
    }

    #[test]
    fn hits_with_barycentrics_from_both_sides() {
        let v = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let h = hit([0.2, 0.3, 2.0], [0.0, 0.0, -1.0], &v).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        let [b0, b1, b2] = h.b;
        assert!((b0 - 0.5).abs() < 1e-6 && (b1 - 0.2).abs() < 1e-6 && (b2 - 0.3).abs() < 1e-6);
        // from below (back side) as well: no culling
        let h = hit([0.2, 0.3, -2.0], [0.0, 0.0, 1.0], &v).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        // every dominant axis and sign
        for (o, d) in [([-3.0, 0.2, 0.3], [1.0, 0.0, 0.0]), ([0.2, 5.0, 0.3], [0.0, -1.0, 0.1])] {
            let v = tri([0.0, -1.0, -1.0], [0.0, 2.0, -1.0], [0.0, 0.0, 2.0]);
            let v = if d[1] != 0.0 { tri([-1.0, 0.0, -1.0], [2.0, 0.0, -1.0], [0.0, 0.0, 2.0]) } else { v };
            assert!(hit(o, d, &v).is_some(), "{o:?} {d:?}");
        }
        assert!(hit([1.2, 0.3, 2.0], [0.0, 0.0, -1.0], &v).is_none());
        assert!(hit([0.2, 0.3, 2.0], [0.0, 0.0, 1.0], &v).is_none()); // behind
        assert!(hit([0.2, 0.3, 0.0], [1.0, 0.0, 0.0], &v).is_none()); // in the plane
    }

    #[test]
    fn soa_test_gives_the_same_bits() {
        // random rays at random triangles, rays through their vertices and edges, grid-aligned
        // triangles hit along axes (exact zeros in the edge functions) and rays behind or beyond
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut f = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let (mut cases, mut hits) = (0, 0);
        for i in 0..20_000 {
            let grid = i % 4 == 0;
            let q = |x: f32| if grid { (x * 4.0).round() / 4.0 } else { x };
            let mut p = || Vec3::new(q(f()), q(f()), q(f()));
            let v = [p(), p(), p()];
            let o = Vec3::new(q(f()), q(f()), q(f())) * 3.0;
            let target = match i % 3 {
                0 => v[(i / 3) % 3],
                1 => v[0].lerp(v[1], q(f().abs())),
                _ => v[0] * 0.3 + v[1] * 0.3 + v[2] * 0.4 + Vec3::new(f(), f(), f()) * 0.1,
            };
            let d = if grid && i % 8 == 0 { Vec3::new(0.0, 0.0, 1.0) } else { target - o };
            let va = v.map(Vec3A::from);
            let soa = TriangleSoa::new(&va);
            assert_eq!(soa.vertices(), va);
            let r = Ray::new(o, d);
            let wr = WatertightRay::new(&r);
            for t_max in [f32::INFINITY, 0.7, 1.0] {
                let a = intersect(&wr, &va, r.t_min, t_max);
                let b = intersect_soa(&wr, &soa, r.t_min, t_max);
                let bits = |h: Option<TriangleHit>| h.map(|h| (h.t.to_bits(), h.b.map(f32::to_bits)));
                assert_eq!(bits(a), bits(b), "{v:?} {o:?} {d:?} {t_max}");
                cases += 1;
                hits += a.is_some() as u32;
            }
        }
        assert!(hits > cases / 10, "{hits} hits of {cases}");
    }

    #[test]
    fn shared_edge_is_hit_by_at_least_one_triangle() {
        // two triangles sharing the diagonal of a unit square; rays exactly on the diagonal
        let a = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]);
        let b = tri([0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]);
        for i in 1..1000 {
            let s = i as f32 / 1000.0;
            let target = Vec3::new(s, s, 0.0);
            let o = target + Vec3::new(0.3 * (i % 7) as f32 / 7.0, -0.2 * (i % 5) as f32 / 5.0, 1.0);
            let (o, d) = (o.to_array(), (target - o).to_array());
            assert!(hit(o, d, &a).is_some() || hit(o, d, &b).is_some(), "leak at s = {s}");
        }
    }

    #[test]
    fn hit_point_error_bound_contains_the_plane() {
        let v = [Vec3::new(100.0, 3.0, -7.0), Vec3::new(101.5, 3.2, -7.1), Vec3::new(100.2, 4.9, -6.0)];
        let va = v.map(Vec3A::from);
        let n = (v[1] - v[0]).as_dvec3().cross((v[2] - v[0]).as_dvec3()).normalize();
        for i in 0..200 {
            let u = (i as f32 * 0.618).fract() * 0.5;
            let w = (i as f32 * 0.382).fract() * 0.4;
            let target = v[0] + (v[1] - v[0]) * u + (v[2] - v[0]) * w;
            let o = Vec3::new(90.0, -5.0, 20.0 + i as f32 * 0.1);
            let r = Ray::new(o, target - o);
            let h = intersect(&WatertightRay::new(&r), &va, 0.0, f32::INFINITY).unwrap();
            let (p, err) = hit_point(&v, h.b);
            // distance of p from the triangle's plane is within the error box's projection
            let dist = (p.as_dvec3() - v[0].as_dvec3()).dot(n).abs();
            assert!(dist <= err.as_dvec3().dot(n.abs()), "dist {dist} err {err:?}");
        }
    }
}
