//! Every lane of a packet against its own single-ray traversal.

use glam::Vec3;

use super::*;
use crate::geometry::mesh::TriangleMesh;
use crate::geometry::tessellate::icosphere;

/// A dyadic `n × n` grid of quads on `z = z0` over `[-1, 1]²`, vertices shared: rays aimed at
/// its vertices and edges hit several triangles at the same `t`, so the tests see ties.
fn grid(n: u32, z0: f32) -> TriangleMesh {
    let g = |i: u32| -1.0 + 2.0 * i as f32 / n as f32;
    let at = |i: u32, j: u32| i * (n + 1) + j;
    let positions = (0..=n).flat_map(|i| (0..=n).map(move |j| Vec3::new(g(i), g(j), z0))).collect();
    let mut tris = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            tris.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
        }
    }
    TriangleMesh::new("grid", positions, None, None, tris).unwrap()
}

struct Lcg(u64);
impl Lcg {
    fn f(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn bits(h: &Option<BvhHit>) -> Option<(Slot, [u32; 9], [u32; 4])> {
    h.map(|h| {
        let p = h.positions.map(|v| v.to_array().map(f32::to_bits));
        let hit = [h.hit.t, h.hit.b[0], h.hit.b[1], h.hit.b[2]].map(f32::to_bits);
        (h.slot, std::array::from_fn(|k| p[k / 3][k % 3]), hit)
    })
}

use super::super::Slot;

#[test]
fn every_lane_has_the_bits_of_its_single_ray_traversal() {
    let bumpy = icosphere(Vec3::new(0.0, 0.0, -0.6), 0.5, 4, |d| 1.0 + 0.1 * (9.0 * d.x).sin());
    let (floor, wall) = (grid(16, -1.0), grid(8, -0.2));
    let bvh = MeshBvh::build(&[(0, &bumpy), (1, &floor), (2, &wall)]).0;
    let mut rng = Lcg(7);
    let (mut packed, mut hits, mut pruned, mut blocked, mut packets) = (0, 0, 0, 0, 0);
    for p in 0..3000 {
        let n = 1 + p % PACKET;
        // a pinhole (shared origin), or rays from scattered points toward one (shadow rays)
        let shared = p % 3 != 0;
        let o0 = Vec3::new(rng.f() - 0.5, rng.f() - 0.5, 2.0 + rng.f());
        let aim = Vec3::new(rng.f() * 2.0 - 1.0, rng.f() * 2.0 - 1.0, -1.0);
        // every 5th packet spans the axes' sign changes (ray by ray); some aim at grid vertices
        let spread = if p % 5 == 0 { 1.5 } else { 0.05 };
        let rays: Vec<Ray> = (0..n)
            .map(|i| {
                let o = if shared { o0 } else { o0 + Vec3::new(rng.f(), rng.f(), rng.f()) * 0.3 };
                let target = if p % 4 == 1 {
                    // a dyadic vertex of the floor, straight below a dyadic origin
                    let v = |x: f32| (x * 16.0).round() / 16.0;
                    let top = Vec3::new(v(o0.x) + i as f32 / 16.0, v(o0.y), 3.0);
                    return Ray::with_range(top, Vec3::new(0.0, 0.0, -1.0), 0.0, f32::INFINITY);
                } else {
                    aim + Vec3::new(rng.f() - 0.5, rng.f() - 0.5, 0.0) * spread
                };
                let t_max = if i % 3 == 2 { 1.0 + 2.0 * rng.f() } else { f32::INFINITY };
                Ray::with_range(o, (target - o).normalize(), [0.0, 1e-3][i % 2], t_max)
            })
            .collect();
        let t_max: Vec<f32> = rays.iter().map(|r| r.t_max).collect();
        packed += Rays::new(&rays).is_some() as u32;
        packets += 1;
        let (mut out, mut occ) = ([None; PACKET], [false; PACKET]);
        // the SSE2 copy, then the AVX2 one where the CPU has it
        let wide = [false, crate::simd::avx2()][p % 2];
        // SAFETY: `wide` only where the CPU has AVX2.
        unsafe {
            bvh.intersect_packet_in(&rays, &t_max, &mut out, wide);
            bvh.occluded_packet_in(&rays, &mut occ, wide);
        }
        for (i, r) in rays.iter().enumerate() {
            let single = bvh.intersect(r, r.t_max);
            assert_eq!(bits(&out[i]), bits(&single), "packet {p}, lane {i} of {n}: {r:?}");
            assert_eq!(occ[i], bvh.occluded(r), "packet {p}, lane {i} of {n}: {r:?}");
            hits += single.is_some() as u32;
            pruned += (single.is_none() && bvh.intersect(r, f32::INFINITY).is_some()) as u32;
            blocked += occ[i] as u32;
        }
    }
    // the packets really went together, and the rays met every case
    assert!(packed > packets / 2, "{packed} of {packets} packets traversed together");
    assert!(hits > 5000 && pruned > 300 && blocked > 5000, "{hits} hits, {pruned} pruned, {blocked} blocked");
    assert!(bvh.depth >= 3 && bvh.depth <= MAX_PACKET_DEPTH, "depth {}", bvh.depth);
}

/// Rays with ±0, tiny, infinite and NaN direction components, NaN, empty and inverted
/// ranges, 1 to 8 to a packet (those whose signs agree go together): every lane still has
/// its single-ray answer, in both copies.
#[test]
fn odd_rays_have_their_single_ray_answers() {
    let bumpy = icosphere(Vec3::new(0.0, 0.0, -0.6), 0.5, 3, |d| 1.0 + 0.1 * (9.0 * d.x).sin());
    let bvh = MeshBvh::build(&[(0, &bumpy)]).0;
    let special =
        [0.0f32, -0.0, 1e-30, -1e-30, f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1.0, -1.0, 0.3, -0.3];
    let mut rng = Lcg(12345);
    let mut pick = |k: usize| (rng.f() * k as f32) as usize % k;
    let (mut packed, mut hits) = (0, 0);
    for p in 0..40_000 {
        let n = 1 + p % PACKET;
        let base = [0; 3].map(|_| special[pick(special.len())]);
        let rays: Vec<Ray> = (0..n)
            .map(|_| {
                let mut d = base;
                for c in &mut d {
                    if pick(4) == 0 {
                        *c = special[pick(special.len())];
                    } else if c.is_finite() && *c != 0.0 {
                        *c *= 1.0 + pick(100) as f32 * 1e-3;
                    }
                }
                let scale = if pick(2) == 0 { 1.0 } else { 4.0 };
                let o = Vec3::new(
                    pick(100) as f32 * 0.01 - 0.5,
                    pick(100) as f32 * 0.01 - 0.5,
                    pick(100) as f32 * 0.01 - 0.6,
                );
                let t_min = [0.0f32, -1.0, 0.5, f32::NAN, f32::INFINITY, 2.0][pick(6)];
                let t_max = [f32::INFINITY, 1.0, 0.2, f32::NAN, -1.0, 0.0, 3.0][pick(7)];
                Ray { o: o * scale, d: Vec3::from(d), t_min, t_max }
            })
            .collect();
        let t_max: Vec<f32> = rays.iter().map(|r| r.t_max).collect();
        packed += (n > 1 && Rays::new(&rays).is_some()) as u32;
        for wide in [false, crate::simd::avx2()] {
            let (mut out, mut occ) = ([None; PACKET], [false; PACKET]);
            // SAFETY: `wide` only where the CPU has AVX2.
            unsafe {
                bvh.intersect_packet_in(&rays, &t_max, &mut out, wide);
                bvh.occluded_packet_in(&rays, &mut occ, wide);
            }
            for (i, r) in rays.iter().enumerate() {
                let single = bvh.intersect(r, r.t_max);
                hits += single.is_some() as u32;
                assert_eq!(bits(&out[i]), bits(&single), "packet {p}, lane {i}: {r:?}");
                assert_eq!(occ[i], bvh.occluded(r), "packet {p}, lane {i}: {r:?}");
            }
        }
    }
    assert!(packed > 3_000 && hits > 3_000, "{packed} packed, {hits} hits");
}

/// Empty slices, one ray, more rays than a packet and a shorter `out` are answered
/// without a panic, each ray its own answer.
#[test]
fn any_slice_lengths_are_answered() {
    let bvh = MeshBvh::build(&[(0, &grid(4, 0.0))]).0;
    let r = Ray::with_range(Vec3::new(0.1, 0.2, 5.0), Vec3::new(0.0, 0.0, -1.0), 0.0, f32::INFINITY);
    let mut out = [None; 12];
    bvh.intersect_packet(&[], &[], &mut out);
    assert!(out.iter().all(Option::is_none));
    bvh.intersect_packet(&[r], &[f32::INFINITY], &mut out);
    assert_eq!(bits(&out[0]), bits(&bvh.intersect(&r, f32::INFINITY)));
    bvh.intersect_packet(&[r; 12], &[f32::INFINITY; 12], &mut out);
    assert!(out.iter().all(|h| bits(h) == bits(&bvh.intersect(&r, f32::INFINITY)) && h.is_some()));
    let mut occ = [false; 12];
    bvh.occluded_packet(&[r; 3], &mut occ[..1]);
    assert_eq!(occ, [true, false, false, false, false, false, false, false, false, false, false, false]);
    bvh.occluded_packet(&[r; 12], &mut occ);
    assert!(occ.iter().all(|&o| o));
}
