//! The shapes an area light emits from, and how a shading point samples them (solid-angle pdfs).
//!
//! * **Sphere** (centre c, radius r): uniform in the cone it subtends from the reference point
//!   p, `pdf_ω = 1/(2π(1 − cosθ_max))`, `sinθ_max = r/|c − p|`; the point on the sphere follows
//!   from the central angle `cos α = sin²θ/sinθ_max + cosθ √(1 − sin²θ/sin²θ_max)` (pbrt-v4
//!   `Sphere::Sample`, shapes.h; Mitsuba 3 sphere.cpp). Below 1.5° the cone uses
//!   `sin²θ = ξ sin²θ_max` and `1 − cosθ_max ≈ sin²θ_max/2` (no cancellation). A point inside
//!   the sphere gets no sample (the sphere emits outward).
//! * **Disk** (Mitsuba's unit disk in z = 0, normal +z, placed by an affine `to_world`):
//!   area sampling, `p_A = 1/A`, converted to solid angle `pdf_ω = p_A · |x − p|² / |n_x · ω|`
//!   (pbrt-v4 shapes.cpp; Mitsuba 3 shape.cpp), by Shirley–Chiu's concentric map. The normal is
//!   Mitsuba's: `normalize(to_world⁻ᵀ · +z)`.
//! * **Rectangle** (`[−1, 1]²` in z = 0): uniform in the solid angle it subtends, `pdf_ω = 1/S`
//!   (Ureña, Fajardo, King 2013: [`super::spherical_rect`]), where its edges are orthogonal and
//!   S ≥ 10⁻⁴ sr; area sampling as for the disk otherwise (a sheared parallelogram, a light seen
//!   nearly edge-on or from far away). Mitsuba 3 samples rectangles by area; both are unbiased,
//!   the spherical one has less variance near the light ([`EmitterShape::sample_by_area`] keeps
//!   the other for comparison).
//!
//! Every shape also answers ray intersection (for BRDF-sampled rays and camera rays) and the
//! solid-angle pdf of a direction that hit it, the pdf MIS needs.

use std::f64::consts::PI;

use glam::{DMat4, DVec3};

use super::spherical_rect::SphericalRect;
use crate::error::InputError;

/// sin²(1.5°): below it the cone sample uses its small-angle form.
const SIN2_SMALL_CONE: f64 = 0.000_685_230_65;

/// Where an area light emits from (world space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmitterShape {
    /// A sphere, emitting along its outward normal.
    Sphere {
        /// Centre (m).
        center: DVec3,
        /// Radius (m).
        radius: f64,
    },
    /// An affine image of the unit disk in z = 0: centre `c`, axis vectors `ex`, `ey` (images of
    /// +x, +y), unit normal `n`.
    Disk {
        /// Centre (m).
        c: DVec3,
        /// Image of +x (m).
        ex: DVec3,
        /// Image of +y (m).
        ey: DVec3,
        /// Unit normal, the emitting side.
        n: DVec3,
    },
    /// An affine image of `[−1, 1]²` in z = 0 (a parallelogram): centre `c`, half-edge vectors
    /// `ex`, `ey`, unit normal `n`.
    Rectangle {
        /// Centre (m).
        c: DVec3,
        /// Image of +x (m).
        ex: DVec3,
        /// Image of +y (m).
        ey: DVec3,
        /// Unit normal, the emitting side.
        n: DVec3,
    },
}

/// A point sampled on an emitter, seen from a reference point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeSample {
    /// Unit direction from the reference point toward the sampled point.
    pub wi: DVec3,
    /// The sampled point.
    pub p: DVec3,
    /// The emitter's unit normal there.
    pub n: DVec3,
    /// Distance from the reference point.
    pub distance: f64,
    /// Solid-angle pdf at the reference point [sr⁻¹].
    pub pdf: f64,
}

/// Where a ray meets an emitter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter (in units of the ray's direction).
    pub t: f64,
    /// The point.
    pub p: DVec3,
    /// The emitter's unit normal there.
    pub n: DVec3,
}

impl EmitterShape {
    /// A sphere of radius `radius` > 0 about `center`.
    pub fn sphere(center: DVec3, radius: f64) -> Result<EmitterShape, InputError> {
        if !(radius > 0.0 && radius.is_finite() && center.is_finite()) {
            return Err(InputError::msg(format!("an area sphere needs a finite radius > 0, found {radius}")));
        }
        Ok(EmitterShape::Sphere { center, radius })
    }

    /// The unit disk or the rectangle `[−1, 1]²` (z = 0, normal +z) placed by `to_world`.
    pub fn planar(rectangle: bool, to_world: DMat4) -> Result<EmitterShape, InputError> {
        let c = to_world.transform_point3(DVec3::ZERO);
        let ex = to_world.transform_vector3(DVec3::X);
        let ey = to_world.transform_vector3(DVec3::Y);
        let n = to_world.inverse().transpose().transform_vector3(DVec3::Z).normalize();
        let area2 = ex.cross(ey).length();
        if !(area2 > 0.0 && area2.is_finite() && n.is_finite() && c.is_finite()) {
            let what = if rectangle { "rectangle" } else { "disk" };
            return Err(InputError::msg(format!("the area {what}'s transform is degenerate (zero area)")));
        }
        Ok(if rectangle {
            EmitterShape::Rectangle { c, ex, ey, n }
        } else {
            EmitterShape::Disk { c, ex, ey, n }
        })
    }

    /// Surface area [scene units²].
    pub fn area(&self) -> f64 {
        match *self {
            EmitterShape::Sphere { radius, .. } => 4.0 * PI * radius * radius,
            EmitterShape::Disk { ex, ey, .. } => PI * ex.cross(ey).length(),
            EmitterShape::Rectangle { ex, ey, .. } => 4.0 * ex.cross(ey).length(),
        }
    }

    /// The name of the sampling strategy (what `prism plan` prints).
    pub fn strategy(&self) -> &'static str {
        match self {
            EmitterShape::Sphere { .. } => "uniform in the subtended cone (solid angle)",
            EmitterShape::Disk { .. } => "uniform by area (concentric map), pdf → solid angle",
            EmitterShape::Rectangle { .. } => {
                "uniform in solid angle (spherical rectangle, Ureña et al. 2013), pdf 1/S; by area where S < 1e-4 sr or sheared"
            }
        }
    }

    /// A short name (`sphere`, `disk`, `rectangle`).
    pub fn name(&self) -> &'static str {
        match self {
            EmitterShape::Sphere { .. } => "sphere",
            EmitterShape::Disk { .. } => "disk",
            EmitterShape::Rectangle { .. } => "rectangle",
        }
    }

    /// Bounding sphere (centre, radius).
    pub fn bounds(&self) -> (DVec3, f64) {
        match *self {
            EmitterShape::Sphere { center, radius } => (center, radius),
            EmitterShape::Disk { c, ex, ey, .. } => (c, ex.length() + ey.length()),
            EmitterShape::Rectangle { c, ex, ey, .. } => (c, (ex.length() + ey.length()) * 1.000_001),
        }
    }

    /// A point seen from `p` for the uniform numbers `u` ∈ [0, 1)², with its solid-angle pdf;
    /// `None` where `p` sees none of the shape's emitting area (inside a sphere, on the plane).
    pub fn sample(&self, p: DVec3, u: (f64, f64)) -> Option<ShapeSample> {
        match *self {
            EmitterShape::Sphere { center, radius } => sample_sphere_cone(center, radius, p, u),
            EmitterShape::Disk { c, ex, ey, n } => {
                let (dx, dy) = concentric_disk(u);
                self.area_sample(p, c + ex * dx + ey * dy, n)
            }
            EmitterShape::Rectangle { c, ex, ey, n } => match SphericalRect::of_light(p, c, ex, ey) {
                Some(r) => {
                    let x = r.sample(u);
                    let v = x - p;
                    let d = v.length();
                    let pdf = 1.0 / r.solid_angle();
                    (d > 0.0 && n.dot(v) != 0.0).then_some(ShapeSample {
                        wi: v / d,
                        p: x,
                        n,
                        distance: d,
                        pdf,
                    })
                }
                None => self.sample_by_area(p, u),
            },
        }
    }

    /// The area sample of a disk or rectangle (`pdf_ω = |x − p|²/(A |n·ω|)`), what
    /// [`EmitterShape::sample`] uses for disks and for rectangles without a spherical rectangle;
    /// a sphere is sampled as by `sample`.
    pub fn sample_by_area(&self, p: DVec3, u: (f64, f64)) -> Option<ShapeSample> {
        match *self {
            EmitterShape::Rectangle { c, ex, ey, n } => {
                self.area_sample(p, c + ex * (2.0 * u.0 - 1.0) + ey * (2.0 * u.1 - 1.0), n)
            }
            _ => self.sample(p, u),
        }
    }

    /// The area sample at `x` (normal `n`) seen from `p`.
    fn area_sample(&self, p: DVec3, x: DVec3, n: DVec3) -> Option<ShapeSample> {
        let v = x - p;
        let d2 = v.length_squared();
        let d = d2.sqrt();
        let wi = v / d;
        let cos = n.dot(wi).abs();
        let pdf = d2 / (self.area() * cos);
        (cos > 0.0 && pdf.is_finite() && d > 0.0).then_some(ShapeSample { wi, p: x, n, distance: d, pdf })
    }

    /// The solid-angle pdf, at `p`, of the direction toward `hit` (a point of this shape that
    /// the ray from `p` along unit `wi` met), the same density [`EmitterShape::sample`] draws.
    pub fn pdf(&self, p: DVec3, wi: DVec3, hit: &ShapeHit) -> f64 {
        match *self {
            EmitterShape::Sphere { center, radius } => {
                let d2 = (center - p).length_squared();
                if d2 <= radius * radius {
                    return 0.0;
                }
                1.0 / (2.0 * PI * one_minus_cos_max(radius * radius / d2))
            }
            EmitterShape::Rectangle { c, ex, ey, .. } => match SphericalRect::of_light(p, c, ex, ey) {
                Some(r) => 1.0 / r.solid_angle(),
                None => self.pdf_by_area(p, wi, hit),
            },
            EmitterShape::Disk { .. } => self.pdf_by_area(p, wi, hit),
        }
    }

    /// The area-sampling pdf of [`EmitterShape::sample_by_area`] (disks and rectangles).
    pub fn pdf_by_area(&self, p: DVec3, wi: DVec3, hit: &ShapeHit) -> f64 {
        let d2 = (hit.p - p).length_squared();
        let cos = hit.n.dot(wi).abs();
        if cos > 0.0 { d2 / (self.area() * cos) } else { 0.0 }
    }

    /// The nearest intersection of the ray `o + t·d`, `t_min < t < t_max` (f64).
    ///
    /// Always inlined: out of line, `o` and `d` go through the stack, and its 16-byte loads of
    /// them wait on the caller's 8-byte stores (no store-to-load forwarding; docs/throughput.md
    /// item 12).
    #[inline(always)]
    pub fn intersect(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        match *self {
            EmitterShape::Sphere { center, radius } => {
                let oc = o - center;
                let a = d.length_squared();
                let b = oc.dot(d);
                let c = oc.length_squared() - radius * radius;
                // the numerically stable form of the discriminant (pbrt-v4 §6.8.4)
                let f = oc - d * (b / a);
                let disc = radius * radius - f.length_squared();
                if disc < 0.0 {
                    return None;
                }
                let q = -(b + b.signum() * (a * disc).sqrt());
                let (t0, t1) = { if q == 0.0 { (0.0, 0.0) } else { (c / q, q / a) } };
                let (t0, t1) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
                let t = if t0 > t_min { t0 } else { t1 };
                if !(t > t_min && t < t_max) {
                    return None;
                }
                let p = o + d * t;
                Some(ShapeHit { t, p, n: (p - center).normalize() })
            }
            EmitterShape::Disk { c, ex, ey, n } | EmitterShape::Rectangle { c, ex, ey, n } => {
                let denom = n.dot(d);
                if denom == 0.0 {
                    return None;
                }
                let t = n.dot(c - o) / denom;
                if !(t > t_min && t < t_max) {
                    return None;
                }
                let p = o + d * t;
                // local coordinates through the dual basis of (ex, ey) in the plane
                let r = p - c;
                let (g11, g12, g22) = (ex.dot(ex), ex.dot(ey), ey.dot(ey));
                let det = g11 * g22 - g12 * g12;
                let (r1, r2) = (r.dot(ex), r.dot(ey));
                let x = (g22 * r1 - g12 * r2) / det;
                let y = (g11 * r2 - g12 * r1) / det;
                let inside = match self {
                    EmitterShape::Disk { .. } => x * x + y * y <= 1.0,
                    _ => x.abs() <= 1.0 && y.abs() <= 1.0,
                };
                inside.then_some(ShapeHit { t, p, n })
            }
        }
    }
}

/// `1 − cosθ_max` for `sin²θ_max = s2`, without cancellation for small cones.
fn one_minus_cos_max(s2: f64) -> f64 {
    if s2 < SIN2_SMALL_CONE { s2 / 2.0 + s2 * s2 / 8.0 } else { 1.0 - (1.0 - s2).sqrt() }
}

/// Uniform cone sampling of a sphere seen from outside (pbrt-v4 `Sphere::Sample(ctx, u)`).
fn sample_sphere_cone(center: DVec3, radius: f64, p: DVec3, u: (f64, f64)) -> Option<ShapeSample> {
    let axis = center - p;
    let dc2 = axis.length_squared();
    let r2 = radius * radius;
    if dc2 <= r2 {
        return None;
    }
    let dc = dc2.sqrt();
    let w = axis / dc;
    let sin2_max = r2 / dc2;
    let sin_max = sin2_max.sqrt();
    let omc = one_minus_cos_max(sin2_max);
    let (sin2, cos) = if sin2_max < SIN2_SMALL_CONE {
        let s2 = sin2_max * u.0;
        (s2, (1.0 - s2).sqrt())
    } else {
        let cos = 1.0 - u.0 * omc;
        (1.0 - cos * cos, cos)
    };
    // the central angle α of the sampled point, seen from the sphere's centre
    let cos_alpha = sin2 / sin_max + cos * (1.0 - sin2 / sin2_max).max(0.0).sqrt();
    let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
    let phi = 2.0 * PI * u.1;
    let (t1, t2) = orthonormal(w);
    // the point on the sphere: from the centre, at angle α from −w
    let n = -(w * cos_alpha) + (t1 * phi.cos() + t2 * phi.sin()) * sin_alpha;
    let x = center + n * radius;
    let v = x - p;
    let d = v.length();
    let pdf = 1.0 / (2.0 * PI * omc);
    Some(ShapeSample { wi: v / d, p: x, n, distance: d, pdf })
}

/// Shirley & Chiu's concentric map of the unit square onto the unit disk (JGT 2(3), 1997).
pub fn concentric_disk(u: (f64, f64)) -> (f64, f64) {
    let (a, b) = (2.0 * u.0 - 1.0, 2.0 * u.1 - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, theta) =
        if a.abs() > b.abs() { (a, PI / 4.0 * (b / a)) } else { (b, PI / 2.0 - PI / 4.0 * (a / b)) };
    (r * theta.cos(), r * theta.sin())
}

/// Two unit vectors completing unit `w` to an orthonormal basis (Duff et al. 2017).
pub fn orthonormal(w: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(w.z);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    (DVec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x), DVec3::new(b, sign + w.y * w.y * a, -w.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ pdf dω over the directions from `p` that meet the shape (uniform directions, MC) is 1,
    /// and every sample lies on the shape along its direction with the pdf the hit reports.
    fn check(shape: EmitterShape, p: DVec3) {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 2_000_000;
        let mut acc = 0.0;
        for _ in 0..n {
            let z = 1.0 - 2.0 * rnd();
            let phi = 2.0 * PI * rnd();
            let r = (1.0 - z * z).sqrt();
            let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            if let Some(h) = shape.intersect(p, w, 0.0, f64::INFINITY) {
                acc += shape.pdf(p, w, &h);
            }
        }
        let integral = acc * 4.0 * PI / n as f64;
        assert!((integral - 1.0).abs() < 0.01, "{shape:?} from {p}: ∫pdf = {integral}");
        for _ in 0..1000 {
            let s = shape.sample(p, (rnd(), rnd())).expect("p sees the shape");
            let h =
                shape.intersect(p, s.wi, 0.0, f64::INFINITY).expect("the sample direction meets the shape");
            assert!((h.p - s.p).length() < 1e-9 * (1.0 + s.distance), "{:?} vs {:?}", h.p, s.p);
            assert!((shape.pdf(p, s.wi, &h) / s.pdf - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn light_sampling_pdfs_integrate_to_one() {
        check(EmitterShape::sphere(DVec3::new(0.3, 2.0, -0.5), 0.8).unwrap(), DVec3::ZERO);
        let m = DMat4::from_translation(DVec3::new(0.2, 1.0, 0.1))
            * DMat4::from_rotation_x(1.2)
            * DMat4::from_scale(DVec3::new(0.6, 0.9, 1.0));
        check(EmitterShape::planar(false, m).unwrap(), DVec3::ZERO);
        check(EmitterShape::planar(true, m).unwrap(), DVec3::ZERO);
        // a sheared parallelogram
        let shear = DMat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        check(EmitterShape::planar(true, m * shear).unwrap(), DVec3::new(0.1, -0.2, 0.0));
        assert!(
            EmitterShape::sphere(DVec3::ZERO, 1.0)
                .unwrap()
                .sample(DVec3::new(0.1, 0.0, 0.0), (0.5, 0.5))
                .is_none()
        );
        assert!(EmitterShape::planar(true, DMat4::from_scale(DVec3::new(1.0, 0.0, 1.0))).is_err());
    }
}
