//! Rays, rounding-error bounds and robust spawning of secondary rays.
//!
//! Every intersection routine in this module returns, with its hit point `p`, a per-component
//! bound `p_error` such that a point exactly on the surface lies in the box `p ± p_error`
//! (Pharr, Jakob, Humphreys, *Physically Based Rendering* 4th ed., §6.8 "Managing Rounding
//! Error"). A secondary ray then starts at [`offset_ray_origin`]: `p` pushed along the geometric
//! normal just past that box, to the side the ray leaves toward, and rounded away from `p`. Such
//! a ray cannot re-hit the surface it leaves (no "shadow acne") without any scene-dependent
//! epsilon.

use glam::Vec3;

/// Unit roundoff of f32 (half an ulp of 1): 2⁻²⁴.
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// The classic bound on `n` chained f32 roundings, γ_n = n·u / (1 − n·u) (Higham 2002, §3.1).
#[inline]
pub const fn gamma(n: i32) -> f32 {
    (n as f32 * MACHINE_EPSILON) / (1.0 - n as f32 * MACHINE_EPSILON)
}

/// A shadow ray toward a point stops at `t_max = 1 − SHADOW_EPSILON` (its direction is the
/// whole segment), so an occluder within 10⁻⁴ of the segment's length of the light does not
/// count (pbrt-v4's `ShadowEpsilon`).
pub const SHADOW_EPSILON: f32 = 1e-4;

/// A ray `o + t·d` for `t_min < t < t_max`. `d` need not be unit length: `t` is measured in
/// units of `d` (a shadow ray toward a point uses the whole segment as `d`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (not necessarily unit).
    pub d: Vec3,
    /// Smallest ray parameter that counts as a hit.
    pub t_min: f32,
    /// Largest ray parameter that counts as a hit.
    pub t_max: f32,
}

impl Ray {
    /// A ray over `0 < t < ∞`.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray { o, d, t_min: 0.0, t_max: f32::INFINITY }
    }

    /// A ray over `t_min < t < t_max`.
    #[inline]
    pub fn with_range(o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Self {
        Ray { o, d, t_min, t_max }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }

    /// True when origin and direction are finite, the direction is not zero and the range is
    /// not NaN. Intersection routines treat an invalid ray as a miss.
    #[inline]
    pub fn is_valid(&self) -> bool {
        self.o.is_finite()
            && self.d.is_finite()
            && self.d != Vec3::ZERO
            && !(self.t_min.is_nan())
            && !(self.t_max.is_nan())
    }
}

/// pbrt-v4's `OffsetRayOrigin`: move `p` along the geometric normal `n` (unit or not) by the
/// projection of its error box onto `n`, to the side of `w`, then round each coordinate one
/// more ulp away from `p` so that the rounding of `p + offset` cannot bring it back into the box.
///
/// Always inlined: called out of line, its vectors go through the stack, and the callee's
/// 8-byte load of a vector's `y, z` waits on the caller's separate 4-byte stores (no
/// store-to-load forwarding): about 5 % of a point-lit render's time (docs/throughput.md item 12).
#[inline(always)]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let mut offset = n * d;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = po[i].next_up();
        } else if offset[i] < 0.0 {
            po[i] = po[i].next_down();
        }
    }
    po
}

/// A ray leaving the surface point (`p`, `p_error`, geometric normal `n`) in direction `d`.
#[inline]
pub fn spawn_ray(p: Vec3, p_error: Vec3, n: Vec3, d: Vec3) -> Ray {
    Ray::new(offset_ray_origin(p, p_error, n, d), d)
}

/// A shadow ray from the surface point (`p`, `p_error`, `n`) toward the point `to`: direction
/// `to − origin`, so `t ∈ (0, 1 − SHADOW_EPSILON)` covers the open segment.
#[inline]
pub fn spawn_ray_to(p: Vec3, p_error: Vec3, n: Vec3, to: Vec3) -> Ray {
    let o = offset_ray_origin(p, p_error, n, to - p);
    Ray::with_range(o, to - o, 0.0, 1.0 - SHADOW_EPSILON)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_matches_definition() {
        let u = 2f64.powi(-24);
        let g3 = 3.0 * u / (1.0 - 3.0 * u);
        assert!(((gamma(3) as f64) - g3).abs() < 1e-6 * g3);
        assert!(gamma(1) > MACHINE_EPSILON);
    }

    #[test]
    fn offset_leaves_the_error_box_on_the_side_of_w() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let err = Vec3::splat(1e-6);
        let n = Vec3::new(0.0, 0.0, 1.0);
        let up = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, 1.0));
        assert!(up.z > p.z + 1e-6 && up.x == p.x && up.y == p.y);
        let down = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, -1.0));
        assert!(down.z < p.z - 1e-6);
        // a zero error box still moves nothing (an exact vertex is its own origin)
        assert_eq!(offset_ray_origin(p, Vec3::ZERO, n, n), p);
    }

    #[test]
    fn spawn_ray_to_ends_before_the_target() {
        let r = spawn_ray_to(Vec3::ZERO, Vec3::splat(1e-7), Vec3::Z, Vec3::new(0.0, 0.0, 5.0));
        assert!(r.at(r.t_max).z < 5.0 && r.at(r.t_max).z > 4.99);
        assert!(r.o.z > 0.0);
    }

    #[test]
    fn invalid_rays_are_detected() {
        assert!(Ray::new(Vec3::ZERO, Vec3::X).is_valid());
        assert!(!Ray::new(Vec3::ZERO, Vec3::ZERO).is_valid());
        assert!(!Ray::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::X).is_valid());
    }
}
