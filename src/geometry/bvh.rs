//! The triangle BVH: obvhs's compressed wide BVH (CWBVH, Ylitie et al. 2017, built by PLOC and
//! reinsertion) traversed with our own node and triangle tests.
//!
//! * Triangles are copied into BVH order once, so a leaf indexes them directly.
//! * The triangle test is the watertight one of [`super::triangle`] (obvhs's Möller–Trumbore is,
//!   in its own words, "not very water tight").
//! * The node test is ours too, because obvhs's clamps every box's entry at `t ≥ 1e-4` in ray
//!   units (an occluder closer than that to a shadow ray's origin would be missed) and is not
//!   conservative under rounding. Ours honours `ray.t_min`, widens each quantised child box by one
//!   quantisation step on every side and scales the exit distance by `1 + 2γ₅` (pbrt-v4's
//!   `Bounds3::IntersectP` argument), so rounding can never cull a box the ray touches.
//! * Shadow rays stop at the first hit (`break` out of obvhs's `traverse!`), the same early exit
//!   as `ray_traverse_miss`.

use std::time::{Duration, Instant};

use glam::{UVec2, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::node::{CwBvhNode, extract_byte64};
use obvhs::triangle::Triangle;

mod packet;

pub use packet::PACKET;

use super::mesh::TriangleMesh;
use super::ray::{Ray, gamma};
use super::triangle::{self, TriangleHit, TriangleSoa, WatertightRay};

/// The smallest |direction component| the node test divides by, so the inverse stays finite.
const MIN_DIR: f32 = 1e-20;

/// A BVH over the triangles of several meshes.
#[derive(Clone, Debug)]
pub struct MeshBvh {
    cw: CwBvh,
    /// Triangle vertices in BVH order, by coordinate (for [`triangle::intersect_soa`]).
    tris: Vec<TriangleSoa>,
    /// Where each BVH slot's triangle came from.
    slots: Vec<Slot>,
    /// Levels from the root (1) to the deepest node (read where packets are traced: x86_64).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    depth: u32,
}

/// A BVH slot's origin: the object, the triangle's index in that mesh and its vertex indices
/// (kept here so that building a hit touches one cache line, not the mesh's index list).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot {
    pub object: u32,
    pub primitive: u32,
    pub vertices: [u32; 3],
}

/// A closest hit: the slot's origin, its vertex positions as intersected, and the hit.
#[derive(Clone, Copy, Debug)]
pub struct BvhHit {
    pub slot: Slot,
    pub positions: [Vec3A; 3],
    pub hit: TriangleHit,
}

/// The ray as the node test wants it.
struct NodeRay {
    o: Vec3A,
    inv: Vec3A,
    /// −1 on axes where the ray goes up (the near plane is the box's min), +1 where it goes down.
    near_pad: Vec3A,
    #[cfg(not(target_arch = "x86_64"))]
    neg: [bool; 3],
    /// All ones on the axes where `neg` holds: swaps a child's (min, max) bytes to (near, far).
    #[cfg(target_arch = "x86_64")]
    swap: [std::arch::x86_64::__m128i; 3],
    t_min: f32,
}

impl NodeRay {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let d = Vec3A::from(ray.d);
        let dc = d.abs().max(Vec3A::splat(MIN_DIR)).copysign(d);
        let inv = dc.recip();
        let neg = [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0];
        let near_pad = Vec3A::new(
            if neg[0] { 1.0 } else { -1.0 },
            if neg[1] { 1.0 } else { -1.0 },
            if neg[2] { 1.0 } else { -1.0 },
        );
        #[cfg(target_arch = "x86_64")]
        // SAFETY: SSE2 is part of the x86_64 baseline.
        let swap = neg.map(|n| unsafe { std::arch::x86_64::_mm_set1_epi32(-(n as i32)) });
        NodeRay {
            o: Vec3A::from(ray.o),
            inv,
            near_pad,
            #[cfg(not(target_arch = "x86_64"))]
            neg,
            #[cfg(target_arch = "x86_64")]
            swap,
            t_min: ray.t_min,
        }
    }
}

/// Which of the node's 8 children the ray may enter before `t_max`, as obvhs's hit mask.
///
/// Child box planes are `p + q·e` (q the 8-bit quantised coordinate), so a slab distance is
/// `t = q·a + b` with `a = e/d`, `b = (p − o)/d`. Widening the box by one step on each side is
/// free: the near plane uses `b_n = b + pad·a`, the far one `b_f = b − pad·a`. All 8 children
/// with SSE2 (the x86_64 baseline): each axis's 16 bytes (8 minima, then 8 maxima) are loaded at
/// once, swapped to (near, far) order by the ray's precomputed sign mask and widened to f32
/// (exact: the bytes are integers below 256), and the hit mask is assembled without branches.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn node_hits(node: &CwBvhNode, r: &NodeRay, t_max: f32, oct_inv4: u32) -> u32 {
    use std::arch::x86_64::*;
    let base = (node as *const CwBvhNode).cast::<u8>();
    // SAFETY: SSE2 is part of the x86_64 baseline; the 4-byte read at `e` stays in the node.
    // The extent `2^(e−127)` per axis is `f32::from_bits(e << 23)` as in `compute_extent`,
    // for the three exponent bytes at once (the fourth lane, `imask`, is cleared).
    let extent = unsafe {
        let e = _mm_cvtsi32_si128(base.add(EXP).cast::<i32>().read_unaligned() & 0x00ff_ffff);
        let zero = _mm_setzero_si128();
        _mm_castsi128_ps(_mm_slli_epi32(_mm_unpacklo_epi16(_mm_unpacklo_epi8(e, zero), zero), 23))
    };
    let a = Vec3A::from(extent) * r.inv;
    let b = (Vec3A::from(node.p) - r.o) * r.inv;
    let (bn, bf) = (b + r.near_pad * a, b - r.near_pad * a);
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
    // SAFETY: SSE2 is part of the x86_64 baseline. Each unaligned 16-byte load reads one axis's
    // `child_min` and `child_max` arrays, which are adjacent inside the `#[repr(C)]` node
    // (checked at compile time next to `MIN_X`), through a pointer that covers the whole node.
    unsafe {
        let zero = _mm_setzero_si128();
        // (near q, far q) of children 0–3 and 4–7 on one axis
        let axis = |offset: usize, swap: __m128i| {
            let v = _mm_loadu_si128(base.add(offset).cast::<__m128i>());
            let v = _mm_xor_si128(v, _mm_and_si128(_mm_xor_si128(v, _mm_shuffle_epi32(v, 0x4e)), swap));
            let (n, f) = (_mm_unpacklo_epi8(v, zero), _mm_unpackhi_epi8(v, zero));
            let cvt = |x| _mm_cvtepi32_ps(x);
            (
                [cvt(_mm_unpacklo_epi16(n, zero)), cvt(_mm_unpackhi_epi16(n, zero))],
                [cvt(_mm_unpacklo_epi16(f, zero)), cvt(_mm_unpackhi_epi16(f, zero))],
            )
        };
        let (nx, fx) = axis(MIN_X, r.swap[0]);
        let (ny, fy) = axis(MIN_Y, r.swap[1]);
        let (nz, fz) = axis(MIN_Z, r.swap[2]);
        let (ax, ay, az) = (_mm_set1_ps(a.x), _mm_set1_ps(a.y), _mm_set1_ps(a.z));
        let (bnx, bny, bnz) = (_mm_set1_ps(bn.x), _mm_set1_ps(bn.y), _mm_set1_ps(bn.z));
        let (bfx, bfy, bfz) = (_mm_set1_ps(bf.x), _mm_set1_ps(bf.y), _mm_set1_ps(bf.z));
        let (lo, hi, scale) = (_mm_set1_ps(r.t_min), _mm_set1_ps(t_max), _mm_set1_ps(FAR_SCALE));
        let t = |q, a, b| _mm_add_ps(_mm_mul_ps(q, a), b);
        let hit = |i: usize| {
            let (tnx, tny, tnz) = (t(nx[i], ax, bnx), t(ny[i], ay, bny), t(nz[i], az, bnz));
            let (tfx, tfy, tfz) = (t(fx[i], ax, bfx), t(fy[i], ay, bfy), t(fz[i], az, bfz));
            let near = _mm_max_ps(_mm_max_ps(tnx, tny), _mm_max_ps(tnz, lo));
            let far = _mm_min_ps(_mm_mul_ps(_mm_min_ps(_mm_min_ps(tfx, tfy), tfz), scale), hi);
            _mm_castps_si128(_mm_cmple_ps(near, far))
        };
        // one byte per child: 0xff where it is hit
        let bytes = _mm_packs_epi16(_mm_packs_epi32(hit(0), hit(1)), zero);
        let hit_bits8 = child_bits8 & _mm_cvtsi128_si64(bytes) as u64;
        let mut hit_mask = 0u32;
        for k in 0..8 {
            hit_mask |= extract_byte64(hit_bits8, k) << extract_byte64(bit_index8, k);
        }
        hit_mask
    }
}

/// The same test one child at a time, for other architectures.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn node_hits(node: &CwBvhNode, r: &NodeRay, t_max: f32, oct_inv4: u32) -> u32 {
    let a = node.compute_extent() * r.inv;
    let b = (Vec3A::from(node.p) - r.o) * r.inv;
    let (bn, bf) = (b + r.near_pad * a, b - r.near_pad * a);
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
    let pick = |lo: u8, hi: u8, neg: bool| if neg { (hi as f32, lo as f32) } else { (lo as f32, hi as f32) };
    let mut hit_mask = 0;
    for k in 0..8 {
        let (nx, fx) = pick(node.child_min_x[k], node.child_max_x[k], r.neg[0]);
        let (ny, fy) = pick(node.child_min_y[k], node.child_max_y[k], r.neg[1]);
        let (nz, fz) = pick(node.child_min_z[k], node.child_max_z[k], r.neg[2]);
        let near = (nx * a.x + bn.x).max(ny * a.y + bn.y).max(nz * a.z + bn.z).max(r.t_min);
        let far = ((fx * a.x + bf.x).min(fy * a.y + bf.y).min(fz * a.z + bf.z) * FAR_SCALE).min(t_max);
        if near <= far {
            hit_mask |= extract_byte64(child_bits8, k) << extract_byte64(bit_index8, k);
        }
    }
    hit_mask
}

const FAR_SCALE: f32 = 1.0 + 2.0 * gamma(5);

/// Byte offsets of each axis's quantised child bounds in a node: `child_min_*` then, adjacent,
/// `child_max_*` (read 16 bytes at a time by the SSE2 node test).
const MIN_X: usize = std::mem::offset_of!(CwBvhNode, child_min_x);
/// Byte offset of the node's three exponent bytes `e` (followed by `imask`).
const EXP: usize = std::mem::offset_of!(CwBvhNode, e);
const MIN_Y: usize = std::mem::offset_of!(CwBvhNode, child_min_y);
const MIN_Z: usize = std::mem::offset_of!(CwBvhNode, child_min_z);
const _: () = {
    assert!(std::mem::offset_of!(CwBvhNode, child_max_x) == MIN_X + 8);
    assert!(std::mem::offset_of!(CwBvhNode, child_max_y) == MIN_Y + 8);
    assert!(std::mem::offset_of!(CwBvhNode, child_max_z) == MIN_Z + 8);
    assert!(MIN_Z + 16 <= std::mem::size_of::<CwBvhNode>());
    assert!(std::mem::offset_of!(CwBvhNode, imask) == EXP + 3);
};

impl MeshBvh {
    /// Build over `meshes` (`(object index, mesh)`), returning the BVH and the build time.
    pub fn build(meshes: &[(u32, &TriangleMesh)]) -> (MeshBvh, Duration) {
        let start = Instant::now();
        let mut tris = Vec::new();
        let mut slots = Vec::new();
        for &(obj, m) in meshes {
            for (k, t) in m.indices.iter().enumerate() {
                let [a, b, c] = t.map(|i| Vec3A::from(m.positions[i as usize]));
                tris.push(Triangle { v0: a, v1: b, v2: c });
                slots.push(Slot { object: obj, primitive: k as u32, vertices: *t });
            }
        }
        let mut core_time = Duration::ZERO;
        let cw = build_cwbvh_from_tris(&tris, BvhBuildParams::medium_build(), &mut core_time);
        let order = &cw.primitive_indices;
        let bvh_tris = order.iter().map(|&i| {
            let t = &tris[i as usize];
            TriangleSoa::new(&[t.v0, t.v1, t.v2])
        });
        let bvh = MeshBvh {
            tris: bvh_tris.collect(),
            slots: order.iter().map(|&i| slots[i as usize]).collect(),
            depth: depth(&cw.nodes),
            cw,
        };
        (bvh, start.elapsed())
    }

    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Closest hit in `(ray.t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<BvhHit> {
        if self.tris.is_empty() {
            return None;
        }
        let nr = NodeRay::new(ray);
        let wr = WatertightRay::new(ray);
        let mut t_max = t_max;
        let mut best: Option<(usize, TriangleHit)> = None;
        let mut state = self.cw.new_traversal(Vec3A::from(ray.d));
        let mut node;
        obvhs::traverse!(
            self.cw,
            node,
            state,
            self.prefetched(node, node_hits(node, &nr, t_max, state.oct_inv4)),
            {
                let id = state.primitive_id as usize;
                if let Some(h) = triangle::intersect_soa(&wr, &self.tris[id], ray.t_min, t_max) {
                    t_max = h.t;
                    best = Some((id, h));
                    prefetch(&self.slots[id..], 1);
                }
            }
        );
        best.map(|(id, hit)| BvhHit { slot: self.slots[id], positions: self.tris[id].vertices(), hit })
    }

    /// True when any triangle is hit in `(ray.t_min, ray.t_max)`; stops at the first.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.tris.is_empty() {
            return false;
        }
        let nr = NodeRay::new(ray);
        let wr = WatertightRay::new(ray);
        let mut hit = false;
        let mut state = self.cw.new_traversal(Vec3A::from(ray.d));
        let mut node;
        // (a plain `break` would only leave the macro's inner loop over a leaf's triangles)
        'search: {
            obvhs::traverse!(
                self.cw,
                node,
                state,
                self.prefetched(node, node_hits(node, &nr, ray.t_max, state.oct_inv4)),
                {
                    let tri = &self.tris[state.primitive_id as usize];
                    if triangle::intersect_soa(&wr, tri, ray.t_min, ray.t_max).is_some() {
                        hit = true;
                        break 'search;
                    }
                }
            );
        }
        hit
    }
}

impl MeshBvh {
    /// Starts loading what the traversal reads next after `node` hit the children in
    /// `hit_mask` (obvhs's mask: bits 24–31 internal children, bits 0–23 leaf triangles from
    /// `primitive_base_idx`): all of the node's internal children (stored together) and the
    /// leaf triangles from the first hit one to the last (with any unhit ones between). On a mesh larger than the cache these loads are most of a ray's time, and
    /// they overlap with the node and triangle tests instead of stalling them. A prefetch reads
    /// nothing into the program's state: the hits are the same.
    #[inline(always)]
    fn prefetched(&self, node: &CwBvhNode, hit_mask: u32) -> u32 {
        if hit_mask >> 24 != 0 {
            let base = node.child_base_idx as usize;
            prefetch(self.cw.nodes.get(base..).unwrap_or_default(), node.imask.count_ones() as usize);
        }
        let leaves = hit_mask & 0x00ff_ffff;
        if leaves != 0 {
            let first = node.primitive_base_idx as usize + leaves.trailing_zeros() as usize;
            let count = (32 - leaves.leading_zeros() - leaves.trailing_zeros()) as usize;
            prefetch(self.tris.get(first..).unwrap_or_default(), count);
        }
        hit_mask
    }
}

/// Levels from the root (1) to the deepest node (0 for no nodes); a node's internal children
/// are the `imask.count_ones()` nodes from `child_base_idx`.
fn depth(nodes: &[CwBvhNode]) -> u32 {
    let mut deepest = 0;
    let mut todo = if nodes.is_empty() { vec![] } else { vec![(0u32, 1u32)] };
    while let Some((i, d)) = todo.pop() {
        deepest = deepest.max(d);
        let n = &nodes[i as usize];
        todo.extend((0..n.imask.count_ones()).map(|k| (n.child_base_idx + k, d + 1)));
    }
    deepest
}

/// obvhs's `ray_get_octant_inv4`: the direction's octant, inverted, in each of the four bytes
/// (a negative zero counts as positive).
fn octant_inv4(d: Vec3A) -> u32 {
    (if d.x < 0.0 { 0 } else { 0x0404_0404 })
        | (if d.y < 0.0 { 0 } else { 0x0202_0202 })
        | (if d.z < 0.0 { 0 } else { 0x0101_0101 })
}

/// Asks the CPU to bring the first `count` items of `items` into the cache (every 64-byte line
/// they span); no effect where prefetching is not available.
#[inline(always)]
fn prefetch<T>(items: &[T], count: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        let bytes = std::mem::size_of_val(&items[..count.min(items.len())]);
        if bytes == 0 {
            return;
        }
        let start = items.as_ptr().cast::<i8>();
        // from the line holding the first byte to the line holding the last
        let lines = ((start as usize + bytes - 1) >> 6) - ((start as usize) >> 6);
        for l in 0..=lines {
            // SAFETY: SSE is part of the x86_64 baseline, and a prefetch never faults (the
            // address is only a hint; `wrapping_add` never dereferences it).
            unsafe {
                std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                    start.wrapping_add(64 * l),
                )
            };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (items, count);
}

// `traverse!` names `UVec2` unqualified.
#[allow(dead_code)]
type _UsedByTraverse = UVec2;
