//! Analytic shapes: sphere, infinite plane, rectangle and disk, each a canonical object-space
//! surface placed by a [`Transform`] (Mitsuba 3's definitions).
//!
//! | shape | object space | front normal |
//! |---|---|---|
//! | sphere | unit sphere at the origin | outward |
//! | rectangle | `[-1, 1]² × {0}` | +z |
//! | disk | unit disk in `z = 0` | +z |
//! | plane | `z = 0`, unbounded | +z |
//!
//! # Intersection and its error bound
//! The ray is taken to object space and the surface solved there **in f64**; the hit point is
//! then projected exactly back onto the surface (`p/|p|` on the sphere, `z = 0` on the flat
//! shapes), mapped to world space in f64, and rounded once to f32. The bound `p_error` is that
//! last rounding, `2⁻²⁴|p|`, plus a generous `10⁻¹⁴` relative allowance for everything done in f64
//! (projection, transform; a few f64 ulps). This is tighter than pbrt-v4's all-f32 interval
//! analysis (§6.8.5) and just as rigorous for the one rounding that matters. The sphere's
//! quadratic uses the cancellation-free discriminant `a (1 − |l|)(1 + |l|)`, `l` the closest
//! approach to the centre (Haines et al., *Ray Tracing Gems* ch. 7), and `q`-form roots, so
//! grazing rays and distant origins stay accurate.

use std::f64::consts::{PI, TAU};

use glam::{DMat4, DVec3, Vec2, Vec3};

use super::bound::{Pretest, WorldBound};
use super::hit::{Hit, HitNeeds};
use super::ray::Ray;
use super::transform::Transform;
use crate::error::InputError;

/// Which canonical surface an [`AnalyticShape`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    /// Unit sphere at the origin.
    Sphere,
    /// The square [−1, 1]² in z = 0, normal +z.
    Rectangle,
    /// The unit disk in z = 0, normal +z.
    Disk,
    /// The plane z = 0, normal +z (infinite).
    Plane,
}

/// An analytic surface with its object-to-world transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalyticShape {
    /// Which canonical surface.
    pub kind: ShapeKind,
    to_world: Transform,
    flip: bool,
    /// A world-space sphere around a finite shape ([`WorldBound`]); `None` for the plane.
    bound: Option<WorldBound>,
}

impl AnalyticShape {
    /// Sphere of `radius` around `centre`.
    pub fn sphere(centre: Vec3, radius: f32) -> Result<Self, InputError> {
        if !(radius > 0.0) || !radius.is_finite() {
            return Err(InputError::msg(format!("sphere radius must be > 0 and finite, got {radius}")));
        }
        let t =
            Transform::scale(DVec3::splat(radius as f64))?.then(&Transform::translate(centre.as_dvec3())?);
        Ok(Self::transformed(ShapeKind::Sphere, t))
    }

    /// The canonical shape `kind` placed by `to_world` (for a sphere, an ellipsoid in general).
    pub fn transformed(kind: ShapeKind, to_world: Transform) -> Self {
        let r0 = match kind {
            ShapeKind::Sphere | ShapeKind::Disk => Some(1.0),
            ShapeKind::Rectangle => Some(std::f64::consts::SQRT_2),
            ShapeKind::Plane => None,
        };
        let bound = r0.and_then(|r0| WorldBound::new(r0, to_world.matrix(), to_world.inverse_matrix()));
        AnalyticShape { kind, to_world, flip: false, bound }
    }

    /// Infinite plane through `point` with front normal `normal` (any length but zero).
    pub fn plane(point: Vec3, normal: Vec3) -> Result<Self, InputError> {
        let n = normal.as_dvec3();
        if !point.is_finite() || !n.is_finite() || !(n.length() > 0.0) {
            return Err(InputError::msg(format!(
                "plane needs a finite point and non-zero normal, got {normal}"
            )));
        }
        let n = n.normalize();
        let (x, y) = onb64(n);
        let m = DMat4::from_cols(x.extend(0.0), y.extend(0.0), n.extend(0.0), point.as_dvec3().extend(1.0));
        Ok(Self::transformed(ShapeKind::Plane, Transform::from_dmat4(m)?))
    }

    /// Turn the front side around (Mitsuba's `flip_normals`).
    pub fn flipped(mut self, flip: bool) -> Self {
        self.flip = flip;
        self
    }

    /// Whether the front side is turned around ([`Self::flipped`]).
    pub fn is_flipped(&self) -> bool {
        self.flip
    }

    /// The object-to-world transform.
    pub fn to_world(&self) -> &Transform {
        &self.to_world
    }

    /// Object-space ray (f64); `t` is the same in both spaces.
    #[inline]
    fn object_ray(&self, ray: &Ray) -> (DVec3, DVec3) {
        (self.object_origin(ray.o), self.to_world.inverse_matrix().transform_vector3(ray.d.as_dvec3()))
    }

    /// A ray origin in object space (f64): the origin part of the object-space ray, which rays
    /// sharing an origin (a pinhole camera's) can compute once.
    #[inline]
    pub fn object_origin(&self, o: Vec3) -> DVec3 {
        self.to_world.inverse_matrix().transform_point3(o.as_dvec3())
    }

    /// The nearest `t` in `(ray.t_min, ray.t_max)` where the ray meets the surface.
    #[inline]
    pub fn intersect_t(&self, ray: &Ray) -> Option<f64> {
        self.intersect_t_inlined(ray)
    }

    /// [`Self::intersect_t`] always inlined (for the shadow rays of `World::occluded_among`).
    #[inline(always)]
    pub(crate) fn intersect_t_inlined(&self, ray: &Ray) -> Option<f64> {
        let pre = self.pretest(ray);
        if pre == Pretest::Missed {
            return None;
        }
        let (o, d) = self.object_ray(ray);
        self.intersect_object_after(pre, o, d, ray.t_min, ray.t_max)
    }

    /// What the shape's world-space bound ([`WorldBound::test`]) tells of `ray` before it is
    /// transformed into object space: [`Pretest::Missed`] means [`Self::intersect_t`] finds no
    /// root. A shape without a bound (the plane) leaves everything to the exact test.
    #[inline]
    pub(crate) fn pretest(&self, ray: &Ray) -> Pretest {
        self.bound.map_or(Pretest::Inside, |b| b.test(ray))
    }

    /// [`Self::intersect_object`] of a ray whose [`Self::pretest`] was `pre` (not missed): the
    /// same root, without the object-space sure-miss test where the world bound is as tight
    /// (a sphere under a rotation and uniform scale, the ray from outside the bound).
    #[inline]
    pub(crate) fn intersect_object_after(
        &self,
        pre: Pretest,
        o: DVec3,
        d: DVec3,
        t_min: f32,
        t_max: f32,
    ) -> Option<f64> {
        if pre == Pretest::Outside && self.kind == ShapeKind::Sphere && self.bound.is_some_and(|b| b.tight) {
            return self.solve(o, d, t_min, t_max);
        }
        self.intersect_object(o, d, t_min, t_max)
    }

    /// [`Self::intersect_t`] of the object-space ray `o + t·d` over `(t_min, t_max)`.
    #[inline]
    pub fn intersect_object(&self, o: DVec3, d: DVec3, t_min: f32, t_max: f32) -> Option<f64> {
        if self.surely_missed(o, d, t_min as f64) {
            return None;
        }
        self.solve(o, d, t_min, t_max)
    }

    /// Whether [`Self::solve`] surely returns `None` for the object-space ray, decided without
    /// its divisions and square roots (the same result for every ray, only sooner):
    /// * sphere: [`sphere_surely_missed`];
    /// * flat shapes: `o.z` and `d.z` of one sign put the plane behind the origin (the computed
    ///   `t = −o.z/d.z` is ≤ 0), which `t_min ≥ 0` excludes.
    #[inline]
    fn surely_missed(&self, o: DVec3, d: DVec3, t_min: f64) -> bool {
        match self.kind {
            ShapeKind::Sphere => sphere_surely_missed(o, d.length_squared(), o.dot(d), t_min),
            _ => t_min >= 0.0 && o.z * d.z > 0.0,
        }
    }

    /// The nearest root in `(t_min, t_max)` of the object-space ray on the canonical surface.
    #[inline]
    fn solve(&self, o: DVec3, d: DVec3, t_min: f32, t_max: f32) -> Option<f64> {
        let (t_min, t_max) = (t_min as f64, t_max as f64);
        let inside = |t: f64| t > t_min && t < t_max;
        match self.kind {
            ShapeKind::Sphere => {
                let a = d.length_squared();
                let b = o.dot(d); // half the linear coefficient
                let l = o - d * (b / a);
                let ll = l.length();
                let disc = a * (1.0 - ll) * (1.0 + ll);
                if !(disc >= 0.0) {
                    return None;
                }
                let q = -(b + disc.sqrt().copysign(b));
                if q == 0.0 {
                    return None;
                }
                let c = o.length_squared() - 1.0;
                let (t0, t1) = (q / a, c / q);
                let (t0, t1) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
                if inside(t0) {
                    Some(t0)
                } else if inside(t1) {
                    Some(t1)
                } else {
                    None
                }
            }
            ShapeKind::Rectangle | ShapeKind::Disk | ShapeKind::Plane => {
                if d.z == 0.0 {
                    return None;
                }
                let t = -o.z / d.z;
                if !inside(t) {
                    return None;
                }
                let (x, y) = (o.x + t * d.x, o.y + t * d.y);
                let on = match self.kind {
                    ShapeKind::Rectangle => x.abs() <= 1.0 && y.abs() <= 1.0,
                    ShapeKind::Disk => x * x + y * y <= 1.0,
                    _ => x.is_finite() && y.is_finite(),
                };
                on.then_some(t)
            }
        }
    }

    /// The full hit record for a `t` returned by [`Self::intersect_t`] on the same ray.
    pub fn hit(&self, ray: &Ray, t: f64, object: u32) -> Hit {
        self.hit_with(ray, t, object, HitNeeds::ALL)
    }

    /// [`Self::hit`] computing only what `needs` asks for (see [`HitNeeds`]; `uv` is (0, 0)
    /// when not needed); every other field has the bits of [`Self::hit`].
    pub fn hit_with(&self, ray: &Ray, t: f64, object: u32, needs: HitNeeds) -> Hit {
        let (o, d) = self.object_ray(ray);
        self.hit_object(o, d, t, object, needs)
    }

    /// [`Self::hit_with`] of the object-space ray `o + t·d` (the one [`Self::intersect_object`]
    /// solved): the same bits, without transforming the ray again.
    pub fn hit_object(&self, o: DVec3, d: DVec3, t: f64, object: u32, needs: HitNeeds) -> Hit {
        let mut p = o + d * t;
        let (n, dpdu) = match self.kind {
            ShapeKind::Sphere => {
                p /= p.length(); // back onto the surface
                (p, DVec3::new(-p.y, p.x, 0.0) * TAU)
            }
            ShapeKind::Rectangle => {
                p.z = 0.0;
                (DVec3::Z, DVec3::new(2.0, 0.0, 0.0))
            }
            ShapeKind::Disk => {
                p.z = 0.0;
                let r = p.x.hypot(p.y);
                (DVec3::Z, if r > 0.0 { DVec3::new(p.x / r, p.y / r, 0.0) } else { DVec3::X })
            }
            ShapeKind::Plane => {
                p.z = 0.0;
                (DVec3::Z, DVec3::X)
            }
        };
        let uv = if needs.uv { object_uv(self.kind, p) } else { (0.0, 0.0) };
        let m = self.to_world.matrix();
        let pw = m.transform_point3(p);
        // |M| |p| + |translation|: the scale of the f64 work, for the f64 allowance.
        let mut scale = m.w_axis.truncate().abs();
        for (j, col) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
            scale += col.truncate().abs() * (p[j].abs() + 1.0);
        }
        let err64 = pw.abs() * (MACHINE_EPSILON_F64_TO_F32 * (1.0 + 1e-9)) + scale * 1e-14;
        let p_error = err64.as_vec3().map(|e| e.next_up());
        let mut ng = self.to_world.normal_f64(n).normalize();
        if self.flip {
            ng = -ng;
        }
        let ng = ng.as_vec3();
        Hit {
            t: t as f32,
            p: pw.as_vec3(),
            p_error,
            ng,
            ns: ng,
            uv: Vec2::new(uv.0 as f32, uv.1 as f32),
            dpdu: self.to_world.vector_f64(dpdu).as_vec3(),
            object,
            primitive: 0,
            bary: Vec3::X,
        }
    }

    /// Closest hit on this shape alone.
    pub fn intersect(&self, ray: &Ray, object: u32) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        self.intersect_t(ray).map(|t| self.hit(ray, t, object))
    }
}

/// Mitsuba 3's (u, v) of the point `p` on `kind`'s canonical surface (already projected onto it):
/// sphere `(φ/2π, θ/π)`, rectangle `((x+1)/2, (y+1)/2)`, disk `(r, φ/2π)`, plane `(x, y)`.
pub(super) fn object_uv(kind: ShapeKind, p: DVec3) -> (f64, f64) {
    let phi = || {
        let phi = p.y.atan2(p.x);
        (if phi < 0.0 { phi + TAU } else { phi }) / TAU
    };
    match kind {
        ShapeKind::Sphere => (phi(), p.z.clamp(-1.0, 1.0).acos() / PI),
        ShapeKind::Rectangle => (0.5 * p.x + 0.5, 0.5 * p.y + 0.5),
        ShapeKind::Disk => (p.x.hypot(p.y), phi()),
        ShapeKind::Plane => (p.x, p.y),
    }
}

/// Whether the unit-sphere quadratic of `o + t·d` (`a = |d|²`, `b = o·d`) surely has no root in
/// `t > t_min`, decided without the division and square roots of its solution, so that
/// [`AnalyticShape::intersect_object`] would return `None` for it anyway (the same result for
/// every ray):
/// * the plain discriminant `b² − a c` (`c = |o|² − 1`; the same value as the cancellation-free
///   `a (1 − |l|)(1 + |l|)` in exact arithmetic) is below `−10⁻⁹ (b² + a (|o|² + 1))`. Both forms
///   are within a few dozen f64 ulps of that scale of their exact value (`|l| ≤ |o|`; Haines
///   et al., *Ray Tracing Gems* ch. 7), far inside the margin, so the solver's discriminant is
///   negative too. `a ≥ 10⁻¹⁵⁰` keeps the products clear of underflow; an overflow makes the
///   bound infinite and the test false;
/// * the origin is outside (`c > 0`) and the ray points away (`b > 0`): both computed roots
///   `q/a` and `c/q` then have `q < 0` and are ≤ 0, which `t_min ≥ 0` excludes.
#[inline]
fn sphere_surely_missed(o: DVec3, a: f64, b: f64, t_min: f64) -> bool {
    if !(a >= 1e-150) {
        return false;
    }
    let oo = o.length_squared();
    let c = oo - 1.0;
    if t_min >= 0.0 && c > 0.0 && b > 0.0 {
        return true;
    }
    b * b - a * c < -1e-9 * (b * b + a * (oo + 1.0))
}

/// Rounding an f64 to f32: relative error at most 2⁻²⁴.
pub(super) const MACHINE_EPSILON_F64_TO_F32: f64 = 1.0 / 16_777_216.0;

/// Orthonormal x, y around unit `n` (Duff et al. 2017), in f64.
fn onb64(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), DVec3::new(b, sign + n.y * n.y * a, -n.y))
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
        Ray::new(Vec3::from(o), Vec3::from(d))
    }

    /// A deterministic stream of floats in [−1, 1) for the ray sweeps below (and those of
    /// `geometry::packet`).
    pub(in crate::geometry) fn unit_stream(seed: u64) -> impl FnMut() -> f64 {
        let mut k = seed;
        move || {
            k = k.wrapping_add(1);
            2.0 * crate::render::sampler::uniform(seed, k, 0, 0) - 1.0
        }
    }

    #[test]
    fn sure_misses_are_misses_of_the_solver() {
        // rays aimed near the silhouette (grazing, tangent within rounding), away from it and
        // through it, from outside and inside, with t_min 0 and below 0: the early rejection
        // must never change the solver's answer, and must fire on most clear misses
        let mut u = unit_stream(7);
        let (mut rejected, mut clear_misses) = (0, 0);
        for kind in [ShapeKind::Sphere, ShapeKind::Rectangle, ShapeKind::Disk, ShapeKind::Plane] {
            let s = AnalyticShape::transformed(kind, Transform::default());
            for i in 0..20_000 {
                let o = DVec3::new(u(), u(), u()) * [0.5, 3.0, 1e3][i % 3];
                let target = DVec3::new(u(), u(), u()).normalize() * (1.0 + 1e-9 * u());
                let d = if i % 5 == 0 { DVec3::new(u(), u(), u()) } else { target - o };
                let t_min = if i % 7 == 0 { -1.0 } else { 0.0 };
                let solved = s.solve(o, d, t_min, f32::INFINITY);
                let early = s.surely_missed(o, d, t_min as f64);
                assert!(!early || solved.is_none(), "{kind:?} o={o} d={d}: a hit rejected");
                let got = s.intersect_object(o, d, t_min, f32::INFINITY);
                assert_eq!(got.map(f64::to_bits), solved.map(f64::to_bits));
                clear_misses += solved.is_none() as u32;
                rejected += early as u32;
            }
        }
        assert!(rejected * 3 > clear_misses, "{rejected} of {clear_misses} misses rejected early");
    }

    #[test]
    fn sphere_hit_matches_closed_form() {
        let s = AnalyticShape::sphere(Vec3::new(1.0, 2.0, 3.0), 2.0).unwrap();
        let h = s.intersect(&ray([1.0, 2.0, 10.0], [0.0, 0.0, -1.0]), 4).unwrap();
        assert!((h.t - 5.0).abs() < 1e-6 && (h.p - Vec3::new(1.0, 2.0, 5.0)).length() < 1e-6);
        assert!((h.ng - Vec3::Z).length() < 1e-6 && h.object == 4);
        // from inside, the far root; behind the origin, nothing
        let h = s.intersect(&ray([1.0, 2.0, 3.0], [1.0, 0.0, 0.0]), 0).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        assert!(s.intersect(&ray([1.0, 2.0, 10.0], [0.0, 0.0, 1.0]), 0).is_none());
        // t_max cuts it off
        assert!(s.intersect(&Ray::with_range(Vec3::new(1.0, 2.0, 10.0), -Vec3::Z, 0.0, 4.9), 0).is_none());
    }

    #[test]
    fn hit_without_uv_changes_nothing_else() {
        let no_uv = HitNeeds { uv: false };
        let t = Transform::rotate(DVec3::new(1.0, 2.0, 0.5), 33.0).unwrap();
        let shapes = [
            AnalyticShape::sphere(Vec3::new(0.2, -0.1, 0.3), 1.3).unwrap(),
            AnalyticShape::transformed(ShapeKind::Disk, t),
            AnalyticShape::transformed(ShapeKind::Rectangle, t),
            AnalyticShape::transformed(ShapeKind::Plane, t),
        ];
        let mut hits = 0;
        for s in &shapes {
            for k in 0..50 {
                let a = k as f32 * 0.37;
                let r = ray([3.0 * a.cos(), 0.4 * a.sin(), 2.5], [-a.cos() * 0.8, -0.1 * a.sin(), -1.0]);
                let Some(t) = s.intersect_t(&r) else { continue };
                hits += 1;
                let (full, lean) = (s.hit(&r, t, 3), s.hit_with(&r, t, 3, no_uv));
                assert_eq!(lean.uv, Vec2::ZERO);
                assert_eq!(Hit { uv: Vec2::ZERO, ..full }, lean);
            }
        }
        assert!(hits > 80, "{hits} hits");
    }

    #[test]
    fn sphere_uv_and_dpdu_match_mitsuba() {
        // values printed by Mitsuba 3.9.1 (scalar_rgb) for the same ray on its unit sphere
        let s = AnalyticShape::sphere(Vec3::ZERO, 1.0).unwrap();
        let h = s.intersect(&ray([3.0, 1.0, 0.5], [-1.0, -0.3, -0.1]), 0).unwrap();
        assert!((h.t - 2.115_023).abs() < 1e-5);
        assert!((h.p - Vec3::new(0.884977, 0.365493, 0.288498)).length() < 1e-5);
        assert!((h.uv - Vec2::new(0.0623347, 0.406844)).length() < 1e-5);
        assert!((h.dpdu - Vec3::new(-2.29646, 5.56047, 0.0)).length() < 1e-4);
    }

    #[test]
    fn rectangle_and_disk_match_mitsuba() {
        let r = AnalyticShape::transformed(ShapeKind::Rectangle, Transform::IDENTITY);
        let h = r.intersect(&ray([0.3, -0.6, 2.0], [0.0, 0.0, -1.0]), 0).unwrap();
        assert_eq!((h.t, h.ng, h.dpdu), (2.0, Vec3::Z, Vec3::new(2.0, 0.0, 0.0)));
        assert!((h.uv - Vec2::new(0.65, 0.2)).length() < 1e-7);
        assert!(r.intersect(&ray([1.01, 0.0, 2.0], [0.0, 0.0, -1.0]), 0).is_none());
        let k = AnalyticShape::transformed(ShapeKind::Disk, Transform::IDENTITY);
        let h = k.intersect(&ray([0.3, -0.6, 2.0], [0.0, 0.0, -1.0]), 0).unwrap();
        assert!((h.uv - Vec2::new(0.67082, 0.823792)).length() < 1e-5);
        assert!((h.dpdu - Vec3::new(0.447214, -0.894427, 0.0)).length() < 1e-5);
        assert!(k.intersect(&ray([0.8, 0.8, 2.0], [0.0, 0.0, -1.0]), 0).is_none());
        // parallel to the plane: no hit
        assert!(k.intersect(&ray([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]), 0).is_none());
    }

    #[test]
    fn transformed_rectangle_normal_and_flip() {
        // rotate +z to +y (−90° about x), move to y = −1: a floor facing up
        let t = Transform::rotate(DVec3::X, -90.0).unwrap().then(&Transform::translate(-DVec3::Y).unwrap());
        let r = AnalyticShape::transformed(ShapeKind::Rectangle, t);
        let h = r.intersect(&ray([0.5, 3.0, 0.2], [0.0, -1.0, 0.0]), 0).unwrap();
        assert!((h.t - 4.0).abs() < 1e-6 && (h.ng - Vec3::Y).length() < 1e-6);
        assert!(h.front_facing(-Vec3::Y));
        let f = r.flipped(true).intersect(&ray([0.5, 3.0, 0.2], [0.0, -1.0, 0.0]), 0).unwrap();
        assert!((f.ng + Vec3::Y).length() < 1e-6 && !f.front_facing(-Vec3::Y));
    }

    #[test]
    fn ellipsoid_normal_is_the_gradient() {
        let t = Transform::scale(DVec3::new(2.0, 1.0, 0.5)).unwrap();
        let e = AnalyticShape::transformed(ShapeKind::Sphere, t);
        let d = Vec3::new(-1.0, -1.0, -1.0).normalize();
        let h = e.intersect(&ray([3.0, 3.0, 3.0], d.into()), 0).unwrap();
        let p = h.p.as_dvec3();
        assert!(((p.x / 2.0).powi(2) + p.y.powi(2) + (p.z / 0.5).powi(2) - 1.0).abs() < 1e-6);
        let grad = DVec3::new(p.x / 4.0, p.y, p.z / 0.25).normalize().as_vec3();
        assert!((h.ng - grad).length() < 1e-5);
    }

    #[test]
    fn plane_through_point() {
        let pl = AnalyticShape::plane(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -3.0)).unwrap();
        let h = pl.intersect(&ray([1.0, 2.0, 0.0], [0.0, 0.5, 1.0]), 0).unwrap();
        assert!((h.p - Vec3::new(1.0, 4.5, 5.0)).length() < 1e-6 && (h.ng + Vec3::Z).length() < 1e-6);
        assert!(AnalyticShape::plane(Vec3::ZERO, Vec3::ZERO).is_err());
        assert!(AnalyticShape::sphere(Vec3::ZERO, 0.0).is_err());
        assert!(AnalyticShape::sphere(Vec3::ZERO, f32::NAN).is_err());
    }

    #[test]
    fn error_bound_contains_the_exact_surface_point() {
        // far from the origin, where f32 rounding is large: |p|/|c| − r must lie within the box
        let c = Vec3::new(1000.0, -2000.0, 500.0);
        let s = AnalyticShape::sphere(c, 0.75).unwrap();
        for i in 0..500 {
            let a = i as f32 * 0.7;
            let dir = Vec3::new(a.cos(), a.sin(), ((i % 7) as f32 - 3.0) * 0.2).normalize();
            let o = c + dir * 3.0 + Vec3::new(0.01, -0.02, 0.013) * ((i % 5) as f32);
            let h = s.intersect(&ray(o.into(), (c - o).into()), 0).unwrap();
            // distance from the f32 point to the sphere, in f64, against the box's extent
            let dist = ((h.p.as_dvec3() - c.as_dvec3()).length() - 0.75).abs();
            assert!(dist <= h.p_error.as_dvec3().length(), "dist {dist} err {:?}", h.p_error);
            // and the bound is tight: about half an f32 ulp of the coordinates
            assert!(h.p_error.max_element() <= h.p.abs().max_element() * 2f32.powi(-23));
        }
    }
}
