//! Rays through the edge two triangles share (Woop, Benthin, Wald 2013, with the f64
//! re-evaluation of an edge function that cancels to 0 in f32): the triangle that holds the
//! ray's crossing in exact arithmetic reports the hit, the other does not; nothing leaks and
//! nothing is hit twice.
//!
//! For a ray along a coordinate axis from a point on it, the watertight test's projected
//! vertices are the two other coordinates themselves (the shear terms are exact zeros), so the
//! edge function of the shared edge (a, b) is `a_x b_y − a_y b_x` rounded as two f32 products
//! and a difference. The cases below choose `a`, `b` so those products round to the same f32
//! while their exact difference (exact in f64, the products of f32 values having 48 bits) is
//! not 0: only the f64 re-evaluation tells on which side of the edge the ray passes.

use glam::{Vec2, Vec3, Vec3A};
use prism::geometry::{Ray, WatertightRay, intersect_triangle};

/// SplitMix64, so the test needs no dependency.
struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u32 << 24) as f32
    }
}

/// `v` moved by `k` units in the last place.
fn ulps(v: f32, k: i32) -> f32 {
    f32::from_bits((v.to_bits() as i32 + k) as u32)
}

/// A shared edge (a, b) straddling the origin whose edge function at the origin cancels to 0
/// in f32 products; returns it with the exact sign of `a_x b_y − a_y b_x` (0 included).
fn cancelling_edge(rng: &mut Rng) -> Option<(Vec2, Vec2, f64)> {
    let a = Vec2::new(0.5 + 1.5 * rng.f(), 0.5 + 1.5 * rng.f()) * if rng.f() < 0.5 { 1.0 } else { -1.0 };
    let t = 0.5 + 1.5 * rng.f();
    let mut nudge = || (rng.f() * 7.0) as i32 - 3;
    let b = Vec2::new(ulps(-t * a.x, nudge()), ulps(-t * a.y, nudge()));
    let f32_edge = a.x * b.y - a.y * b.x;
    let exact = a.x as f64 * b.y as f64 - a.y as f64 * b.x as f64;
    (f32_edge == 0.0).then_some((a, b, exact.signum() * f64::from(exact != 0.0)))
}

/// 2-D point `p` embedded in the plane through the origin normal to axis `axis`.
fn embed(p: Vec2, axis: usize) -> Vec3A {
    let mut v = [0.0; 3];
    v[(axis + 1) % 3] = p.x;
    v[(axis + 2) % 3] = p.y;
    Vec3A::from(v)
}

fn hits(o: Vec3, d: Vec3, tri: &[Vec3A; 3]) -> bool {
    let r = Ray::new(o, d);
    intersect_triangle(&WatertightRay::new(&r), tri, r.t_min, r.t_max).is_some()
}

#[test]
fn exactly_one_of_two_triangles_reports_a_hit_through_a_cancelling_edge() {
    let mut rng = Rng(22);
    let (mut off_edge, mut on_edge, mut tries) = (0, 0, 0);
    while off_edge < 300 || on_edge < 20 {
        tries += 1;
        assert!(tries < 2_000_000, "only {off_edge} off-edge and {on_edge} on-edge cases found");
        // every few cases an edge through the origin exactly (b = −a): its exact value is 0
        let (a, b, side) = if tries % 50 == 0 {
            let a = Vec2::new(0.5 + rng.f(), 0.25 + rng.f());
            (a, -a, 0.0)
        } else {
            match cancelling_edge(&mut rng) {
                Some(c) => c,
                None => continue,
            }
        };
        // third vertices well to either side: `left` is where a_x b_y − a_y b_x > 0 puts the
        // origin (left of a → b), `right` the other side
        let mid = (a + b) * 0.5;
        let dir = b - a;
        let left = mid + Vec2::new(-dir.y, dir.x) * 0.8;
        let right = mid - Vec2::new(-dir.y, dir.x) * 0.8;
        for axis in 0..3 {
            // the triangles wind like neighbours in a consistently oriented mesh
            let tl = [embed(a, axis), embed(b, axis), embed(left, axis)];
            let tr = [embed(b, axis), embed(a, axis), embed(right, axis)];
            for sign in [1.0f32, -1.0] {
                let mut d = Vec3::ZERO;
                d[axis] = -sign;
                let o = -2.0 * d;
                let (hl, hr) = (hits(o, d, &tl), hits(o, d, &tr));
                let what = format!("edge {a:?} → {b:?} (exact side {side}), ray {o:?} + t {d:?}");
                assert!(hl || hr, "leak through {what}");
                if side > 0.0 {
                    assert!(hl && !hr, "{what}: left hit {hl}, right hit {hr}; want only the left");
                } else if side < 0.0 {
                    assert!(hr && !hl, "{what}: left hit {hl}, right hit {hr}; want only the right");
                }
            }
        }
        if side == 0.0 {
            on_edge += 1;
        } else {
            off_edge += 1;
        }
    }
    println!(
        "{off_edge} edges cancelling in f32 but not exactly, {on_edge} exactly through the origin, {tries} tries"
    );
}

/// Random rays aimed at random points of the diagonal of planar quads in general position: the
/// pair leaks nothing (a ray all but in the quad's plane, |cos| < 1e-5, may miss both), and the
/// shared edge's function being bit-identical with opposite signs in the two triangles
/// (re-evaluated alike in f64 when it cancels), one triangle only reports the hit. Both may
/// where the f64 value is exactly 0 (aims like a + ¼(b − a) do that), which random aims make
/// improbable: measured 0 double hits in 10⁵ rays.
#[test]
fn rays_through_shared_edges_in_general_position_hit_once() {
    let mut rng = Rng(7);
    let p = |rng: &mut Rng| Vec3::new(rng.f(), rng.f(), rng.f()) * 4.0 - 2.0;
    let (mut rays, mut grazing) = (0, 0);
    for _ in 0..2000 {
        // a planar quad split along a → b: c and e on either side of the edge in its plane
        let (a, b, c) = (p(&mut rng), p(&mut rng), p(&mut rng));
        let m = a + (b - a) * (0.2 + 0.6 * (c.x + 2.0) / 4.0);
        let e = m - (c - a - (b - a) * (c - a).dot(b - a) / (b - a).length_squared());
        let n = (b - a).cross(c - a).normalize();
        let tl = [a, b, c].map(Vec3A::from);
        let tr = [b, a, e].map(Vec3A::from);
        for _ in 0..50 {
            let target = a + (b - a) * (0.05 + 0.9 * rng.f());
            let o = p(&mut rng) * 3.0;
            let d = target - o;
            let (hl, hr) = (hits(o, d, &tl), hits(o, d, &tr));
            let cos = n.dot(d.normalize());
            rays += 1;
            assert!(!(hl && hr), "double hit: quad {a:?} {b:?} {c:?} {e:?}, ray {o:?} + t {d:?}");
            if !(hl || hr) {
                assert!(cos.abs() < 1e-5, "leak: quad {a:?} {b:?} {c:?} {e:?}, ray {o:?} + t {d:?}");
                grazing += 1;
            }
        }
    }
    println!("{rays} rays, {grazing} all but in the plane missed both");
}
