//! Packets of up to eight rays through the BVH together (Wald, Slusallek, Benthin, Wagner,
//! "Interactive Rendering with Coherent Ray Tracing", Eurographics 2001): one stack of
//! `(node, rays that entered it)`, and each node's eight child boxes tested against all the
//! packet's rays at once, one ray per SIMD lane. Coherent rays (a camera's neighbouring pixels,
//! shadow rays toward one light) enter mostly the same nodes, so a node's bytes are decoded once
//! for the whole packet instead of once per ray.
//!
//! **Each ray's answer has the bits of its single-ray traversal.** The packet goes depth first
//! in obvhs's order for the rays' common octant (a node's leaf triangles by descending hit-mask
//! bit, then its internal children by descending bit), so every ray meets the nodes and
//! triangles it enters in the order it would meet them alone. By induction its `t_max` is the
//! same at each of them; its box test is the scalar one's IEEE operations in the same order
//! (`mx`, `mn` are `_mm_max_ps` / `_mm_min_ps` exactly, NaN included), so it enters the same
//! children and tests the same triangles, with the same triangle test. A packet whose rays do
//! not share their octant and direction signs goes ray by ray, and so does every packet on other
//! architectures than x86_64 (the lanes are written in its SSE2 and AVX instructions).

// (off x86_64 only the ray-by-ray path is compiled in)
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code, unused_imports))]

use obvhs::cwbvh::node::{CwBvhNode, extract_byte64};

use super::{BvhHit, FAR_SCALE, MIN_DIR, MeshBvh};
use crate::geometry::ray::Ray;
use crate::geometry::triangle::{self, TriangleHit, WatertightRay};

/// Rays per BVH packet.
pub const PACKET: usize = 8;

type F = [f32; PACKET];

/// The deepest BVH (root at depth 1) traversed in packets. A tree of depth D needs D − 1 of the
/// single-ray traversal's stack entries (one group of pending siblings per level) and obvhs's
/// stack keeps 31 (a 32nd push overwrites the last), so up to this depth the single-ray answers
/// the packets reproduce are exact; a deeper tree goes ray by ray.
pub(super) const MAX_PACKET_DEPTH: u32 = 32;

/// The packet stack: a node pops itself and pushes up to eight children, so seven more per
/// level below the root (7D − 6 entries at depth D, 218 at the deepest).
const STACK: usize = 7 * MAX_PACKET_DEPTH as usize + 1;

/// The packet's rays as the node test wants them, by coordinate; the signs are the packet's.
struct Rays {
    o: [F; 3],
    inv: [F; 3],
    t_min: F,
    /// −1 on axes where the rays go up, +1 where they go down (as `NodeRay::near_pad`).
    near_pad: [f32; 3],
    neg: [bool; 3],
    oct_inv4: u32,
}

impl Rays {
    /// `None` unless every ray has the first one's octant and direction signs.
    fn new(rays: &[Ray]) -> Option<Rays> {
        let signs = |r: &Ray| {
            let d = glam::Vec3A::from(r.d);
            let inv = d.abs().max(glam::Vec3A::splat(MIN_DIR)).copysign(d).recip();
            let neg = [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0];
            (inv, neg, super::octant_inv4(d))
        };
        let (_, neg, oct_inv4) = signs(&rays[0]);
        let mut r = Rays {
            o: [[0.0; PACKET]; 3],
            inv: [[0.0; PACKET]; 3],
            t_min: [0.0; PACKET],
            near_pad: neg.map(|n| if n { 1.0 } else { -1.0 }),
            neg,
            oct_inv4,
        };
        for i in 0..PACKET {
            // idle lanes repeat the last ray (their answers are never read)
            let ray = &rays[i.min(rays.len() - 1)];
            let (inv, n, oct) = signs(ray);
            if n != neg || oct != oct_inv4 {
                return None;
            }
            for a in 0..3 {
                r.o[a][i] = ray.o[a];
                r.inv[a][i] = inv[a];
            }
            r.t_min[i] = ray.t_min;
        }
        Some(r)
    }
}

/// A node's quantised child planes as f32, per axis: `[near, far]` of each of the 8 children
/// (the bytes swapped where the packet's rays go down that axis, as the scalar test's mask does).
#[inline(always)]
fn planes(node: &CwBvhNode, neg: &[bool; 3]) -> [[F; 2]; 3] {
    let axes = [
        (&node.child_min_x, &node.child_max_x),
        (&node.child_min_y, &node.child_max_y),
        (&node.child_min_z, &node.child_max_z),
    ];
    std::array::from_fn(|k| {
        let (lo, hi) = if neg[k] { (axes[k].1, axes[k].0) } else { (axes[k].0, axes[k].1) };
        [lo.map(f32::from), hi.map(f32::from)]
    })
}

/// One vector of node-test lanes: the IEEE operations the scalar test (`super::node_hits`)
/// uses, as its SSE2 instructions perform them (`max`, `min` are `_mm_max_ps` / `_mm_min_ps`:
/// the second operand unless the first is greater / smaller, so NaNs resolve alike).
#[cfg(target_arch = "x86_64")]
trait Lane: Copy {
    unsafe fn splat(x: f32) -> Self;
    unsafe fn load(x: &F) -> Self;
    unsafe fn add(self, o: Self) -> Self;
    unsafe fn sub(self, o: Self) -> Self;
    unsafe fn mul(self, o: Self) -> Self;
    unsafe fn max(self, o: Self) -> Self;
    unsafe fn min(self, o: Self) -> Self;
    /// Bit i set where lane i of `self <= o`.
    unsafe fn le_bits(self, o: Self) -> u8;
}

/// The [`Lane`] methods that are one SSE2 instruction per half: `$name(self, o)` is
/// `$op` on both vectors.
#[cfg(target_arch = "x86_64")]
macro_rules! sse_binary {
    ($($name:ident => $op:ident),*) => {$(
        #[inline(always)]
        unsafe fn $name(self, o: Self) -> Self {
            use std::arch::x86_64::*;
            // SAFETY: SSE2 is part of the x86_64 baseline.
            unsafe { Sse([$op(self.0[0], o.0[0]), $op(self.0[1], o.0[1])]) }
        }
    )*};
}

/// The [`Lane`] methods that are one AVX instruction: `$name(self, o)` is `$op`.
#[cfg(target_arch = "x86_64")]
macro_rules! avx_binary {
    ($($name:ident => $op:ident),*) => {$(
        #[inline(always)]
        unsafe fn $name(self, o: Self) -> Self {
            // SAFETY (caller): the CPU has AVX2.
            unsafe { Avx(std::arch::x86_64::$op(self.0, o.0)) }
        }
    )*};
}

/// Eight lanes as two SSE2 vectors (the x86_64 baseline).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Sse([std::arch::x86_64::__m128; 2]);

#[cfg(target_arch = "x86_64")]
impl Lane for Sse {
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86_64 baseline.
        unsafe { Sse([_mm_set1_ps(x); 2]) }
    }
    #[inline(always)]
    unsafe fn load(x: &F) -> Self {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is the x86_64 baseline; both 4-lane reads stay inside `x`.
        unsafe { Sse([_mm_loadu_ps(x.as_ptr()), _mm_loadu_ps(x.as_ptr().add(4))]) }
    }
    sse_binary!(add => _mm_add_ps, sub => _mm_sub_ps, mul => _mm_mul_ps, max => _mm_max_ps, min => _mm_min_ps);
    #[inline(always)]
    unsafe fn le_bits(self, o: Self) -> u8 {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86_64 baseline.
        let m = |a, b| unsafe { _mm_movemask_ps(_mm_cmple_ps(a, b)) as u8 };
        m(self.0[0], o.0[0]) | m(self.0[1], o.0[1]) << 4
    }
}

/// Eight lanes in one AVX vector (used only from the traversal's AVX2 copy).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Avx(std::arch::x86_64::__m256);

#[cfg(target_arch = "x86_64")]
impl Lane for Avx {
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self {
        // SAFETY (caller): the CPU has AVX2.
        unsafe { Avx(std::arch::x86_64::_mm256_set1_ps(x)) }
    }
    #[inline(always)]
    unsafe fn load(x: &F) -> Self {
        // SAFETY (caller): the CPU has AVX2; the read is `x` itself.
        unsafe { Avx(std::arch::x86_64::_mm256_loadu_ps(x.as_ptr())) }
    }
    avx_binary!(add => _mm256_add_ps, sub => _mm256_sub_ps, mul => _mm256_mul_ps, max => _mm256_max_ps, min => _mm256_min_ps);
    #[inline(always)]
    unsafe fn le_bits(self, o: Self) -> u8 {
        use std::arch::x86_64::*;
        // `_CMP_LE_OQ`: `_mm_cmple_ps`'s predicate (they differ only in signalling)
        unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0)) as u8 }
    }
}

/// Axis `k`'s `a = e/d` and the widened near and far offsets `b ± pad·a`, `b = (p − o)/d`, in
/// every lane.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn axis<V: Lane>(r: &Rays, extent: [f32; 3], p: [f32; 3], k: usize) -> (V, V, V) {
    // SAFETY (caller): the CPU has `V`'s instructions.
    unsafe {
        let inv = V::load(&r.inv[k]);
        let a = V::splat(extent[k]).mul(inv);
        let b = V::splat(p[k]).sub(V::load(&r.o[k])).mul(inv);
        let pad = V::splat(r.near_pad[k]).mul(a);
        (a, b.add(pad), b.sub(pad))
    }
}

/// For each of the node's 8 children, which of the lanes in `active` enter it before their
/// `t_max`: the scalar node test of every lane, in vectors of type `V`.
///
/// Child box planes are `p + q·e`, so a slab distance is `t = q·a + b` with `a = e/d`,
/// `b = (p − o)/d`; the box is widened by one step on each side (`b ± pad·a`) and the exit
/// distance scaled by `1 + 2γ₅`, exactly as `super::node_hits` does.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn node_lanes<V: Lane>(
    node: &CwBvhNode,
    r: &Rays,
    t_max: &F,
    active: u8,
    child_bits8: u64,
) -> [u8; 8] {
    let extent = node.e.map(|e| f32::from_bits((e as u32) << 23));
    let p = node.p.to_array();
    let q = planes(node, &r.neg);
    let mut out = [0u8; 8];
    // SAFETY (caller): the CPU has `V`'s instructions.
    unsafe {
        let (x, y, z) = (axis::<V>(r, extent, p, 0), axis::<V>(r, extent, p, 1), axis::<V>(r, extent, p, 2));
        let (lo, hi, scale) = (V::load(&r.t_min), V::load(t_max), V::splat(FAR_SCALE));
        for (c, lanes) in out.iter_mut().enumerate() {
            if extract_byte64(child_bits8, c) == 0 {
                continue; // an empty slot
            }
            let t = |q: f32, a: V, b: V| V::splat(q).mul(a).add(b);
            let (tnx, tny, tnz) = (t(q[0][0][c], x.0, x.1), t(q[1][0][c], y.0, y.1), t(q[2][0][c], z.0, z.1));
            let (tfx, tfy, tfz) = (t(q[0][1][c], x.0, x.2), t(q[1][1][c], y.0, y.2), t(q[2][1][c], z.0, z.2));
            let near = tnx.max(tny).max(tnz.max(lo));
            let far = tfx.min(tfy).min(tfz).mul(scale).min(hi);
            *lanes = near.le_bits(far) & active;
        }
    }
    out
}

/// The mask of the first `n` lanes.
fn lanes(n: usize) -> u8 {
    (u16::MAX >> (16 - n)) as u8
}

/// What a packet looks for: every ray's closest hit, or whether anything blocks it.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Query {
    Closest,
    Any,
}

/// The rays' states through one traversal.
struct Lanes {
    wr: [WatertightRay; PACKET],
    t_max: F,
    best: [Option<(usize, TriangleHit)>; PACKET],
    /// Rays that found an occluder (`Query::Any`): they stop.
    blocked: u8,
}

impl MeshBvh {
    /// [`MeshBvh::intersect`] of each of up to [`PACKET`] rays (`out[i]`: `rays[i]` over
    /// `(t_min, t_max[i])`), with the same bits, traversed together where their directions share
    /// signs.
    pub fn intersect_packet(&self, rays: &[Ray], t_max: &[f32], out: &mut [Option<BvhHit>]) {
        // SAFETY: `wide` is set only where the CPU has AVX2.
        unsafe { self.intersect_packet_in(rays, t_max, out, crate::simd::avx2()) }
    }

    /// [`MeshBvh::intersect_packet`]; `wide`: the AVX2 copy.
    ///
    /// # Safety
    /// `wide` only where the CPU has AVX2 ([`crate::simd::avx2`]).
    unsafe fn intersect_packet_in(
        &self,
        rays: &[Ray],
        t_max: &[f32],
        out: &mut [Option<BvhHit>],
        wide: bool,
    ) {
        let n = rays.len().min(t_max.len()).min(out.len());
        if n == 0 || self.tris.is_empty() {
            out[..n].fill(None);
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(r) = self.packed(&rays[..n]) {
            let mut l = Lanes::new(&rays[..n], &|i| t_max[i.min(n - 1)]);
            // SAFETY (caller): `wide` only where the CPU has AVX2.
            unsafe { self.traverse(&r, &mut l, lanes(n), Query::Closest, wide) };
            for (o, best) in out[..n].iter_mut().zip(l.best) {
                *o = best.map(|(id, hit)| BvhHit {
                    slot: self.slots[id],
                    positions: self.tris[id].vertices(),
                    hit,
                });
            }
            return;
        }
        let _ = wide;
        for i in 0..n {
            out[i] = self.intersect(&rays[i], t_max[i]);
        }
    }

    /// [`MeshBvh::occluded`] of each of up to [`PACKET`] rays (`out[i]` for `rays[i]`).
    pub fn occluded_packet(&self, rays: &[Ray], out: &mut [bool]) {
        // SAFETY: `wide` is set only where the CPU has AVX2.
        unsafe { self.occluded_packet_in(rays, out, crate::simd::avx2()) }
    }

    /// [`MeshBvh::occluded_packet`]; `wide`: the AVX2 copy.
    ///
    /// # Safety
    /// `wide` only where the CPU has AVX2 ([`crate::simd::avx2`]).
    unsafe fn occluded_packet_in(&self, rays: &[Ray], out: &mut [bool], wide: bool) {
        let n = rays.len().min(out.len());
        if n == 0 || self.tris.is_empty() {
            out[..n].fill(false);
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(r) = self.packed(&rays[..n]) {
            let mut l = Lanes::new(&rays[..n], &|i| rays[i.min(n - 1)].t_max);
            // SAFETY (caller): `wide` only where the CPU has AVX2.
            unsafe { self.traverse(&r, &mut l, lanes(n), Query::Any, wide) };
            for (i, o) in out[..n].iter_mut().enumerate() {
                *o = l.blocked >> i & 1 != 0;
            }
            return;
        }
        let _ = wide;
        for i in 0..n {
            out[i] = self.occluded(&rays[i]);
        }
    }

    /// The packet's rays for the node test where they can go together: two to [`PACKET`] rays
    /// with one octant and sign pattern, through a tree the packet stack holds.
    #[cfg(target_arch = "x86_64")]
    fn packed(&self, rays: &[Ray]) -> Option<Rays> {
        (rays.len() > 1 && rays.len() <= PACKET && self.depth <= MAX_PACKET_DEPTH)
            .then(|| Rays::new(rays))
            .flatten()
    }

    /// The traversal: its AVX2 copy if `wide`, else the SSE2 one.
    ///
    /// # Safety
    /// `wide` only where the CPU has AVX2 ([`crate::simd::avx2`]).
    #[cfg(target_arch = "x86_64")]
    unsafe fn traverse(&self, r: &Rays, l: &mut Lanes, active: u8, query: Query, wide: bool) {
        if wide {
            // SAFETY (caller): the CPU has AVX2.
            unsafe { self.traverse_avx2(r, l, active, query) }
        } else {
            // SAFETY: SSE2 is part of the x86_64 baseline.
            unsafe { self.traverse_in::<Sse>(r, l, active, query) }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn traverse_avx2(&self, r: &Rays, l: &mut Lanes, active: u8, query: Query) {
        // SAFETY: this copy runs only where the CPU has AVX2.
        unsafe { self.traverse_in::<Avx>(r, l, active, query) }
    }

    /// Depth first from the root with a stack of `(node, lanes that entered it)`: at each node
    /// its hit leaf triangles by descending hit-mask bit, then its hit internal children, the
    /// highest bit first (obvhs's `traverse!` order for the octant).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn traverse_in<V: Lane>(&self, r: &Rays, l: &mut Lanes, active: u8, query: Query) {
        // entries `node << 8 | lanes` (one word each: the array is cleared as one block)
        let mut stack = [0u64; STACK];
        stack[0] = active as u64;
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (index, lanes) = ((stack[top] >> 8) as u32, stack[top] as u8);
            let lanes = lanes & !l.blocked;
            if lanes == 0 {
                continue;
            }
            let node = &self.cw.nodes[index as usize];
            let (child_bits8, bit_index8) = node.get_child_and_index_bits(r.oct_inv4);
            // SAFETY (caller): the CPU has `V`'s instructions.
            let hit = unsafe { node_lanes::<V>(node, r, &l.t_max, lanes, child_bits8) };
            // each hit-mask bit's lanes: bits 0–23 leaf triangles, 24–31 internal children
            let mut bit_lanes = [0u8; 32];
            let mut union = 0u32;
            for c in 0..8 {
                if hit[c] != 0 {
                    let (bits, at) = (extract_byte64(child_bits8, c), extract_byte64(bit_index8, c));
                    let mask = bits << at;
                    union |= mask;
                    let mut m = mask;
                    while m != 0 {
                        bit_lanes[m.trailing_zeros() as usize] |= hit[c];
                        m &= m - 1;
                    }
                }
            }
            let union = self.prefetched(node, union);
            let mut tris = union & 0x00ff_ffff;
            while tris != 0 {
                let bit = 31 - tris.leading_zeros();
                tris &= !(1 << bit);
                let id = (node.primitive_base_idx + bit) as usize;
                let mut m = bit_lanes[bit as usize] & !l.blocked;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if let Some(h) = triangle::intersect_soa(&l.wr[i], &self.tris[id], r.t_min[i], l.t_max[i])
                    {
                        match query {
                            Query::Closest => {
                                l.t_max[i] = h.t;
                                l.best[i] = Some((id, h));
                            }
                            Query::Any => l.blocked |= 1 << i,
                        }
                    }
                }
            }
            // internal children, lowest bit pushed first so that the highest is taken next
            let mut inner = union & 0xff00_0000;
            while inner != 0 {
                let bit = inner.trailing_zeros();
                inner &= inner - 1;
                let slot = (bit - 24) ^ (r.oct_inv4 & 0xff);
                let relative = (node.imask as u32 & !(u32::MAX << slot)).count_ones();
                stack[top] = ((node.child_base_idx + relative) as u64) << 8 | bit_lanes[bit as usize] as u64;
                top += 1;
            }
        }
    }
}

impl Lanes {
    fn new(rays: &[Ray], t_max: &dyn Fn(usize) -> f32) -> Lanes {
        let n = rays.len();
        Lanes {
            wr: std::array::from_fn(|i| WatertightRay::new(&rays[i.min(n - 1)])),
            t_max: std::array::from_fn(t_max),
            best: [None; PACKET],
            blocked: 0,
        }
    }
}

#[cfg(test)]
mod tests;
