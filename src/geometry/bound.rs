//! A world-space bounding sphere of a finite analytic shape, for a sure-miss test that needs no
//! transform into object space ([`WorldBound::test`]).
//!
//! The canonical shape lies within radius `R₀` of its object-space origin (unit sphere and unit
//! disk `R₀ = 1`, the square [−1, 1]² `R₀ = √2`). Its world image under `y ↦ A·y + c` lies within
//! `‖A‖₂·R₀` of `c`: `s·R₀` when `A` is a rotation times a uniform scale `s`, else at most
//! `√(‖A‖₁‖A‖_∞)·R₀`. The exact test in object space works on the ray transformed by
//! the rounded inverse, so a root it accepts can lie a little outside that radius: the rounding
//! of the products `A⁻¹(o − c)` (Higham, *Accuracy and Stability of Numerical Algorithms*,
//! §3.5) and of the solve are a few ulps of the object-space magnitudes, and the stored inverse's
//! own error is taken as `κ·ε` with `κ = ‖A‖_F·‖A⁻¹‖_F` (an estimate, not a proof): in all, of
//! the order `κ·ε·(|o| + |c|)` in world units. The test widens the radius by a million times
//! that and by a relative 10⁻⁶, so a ray it calls missed is one the exact test rejects too; it
//! can only save the work, never change a hit. (A fuzz of 10⁸ adversarial rays, scales 10⁻¹⁵⁰
//! to 10¹⁵⁰, still passes with the million cut to one; with no widening at all it fails.) Below
//! `r²·|d|² = 10⁻²⁹⁰` the products underflow toward the denormals and the test gives up.

use glam::{DMat4, DVec3};

use super::ray::Ray;

/// How far the radius is widened (see the module doc): ε = 2⁻⁵³ times a million.
const SLACK: f64 = 1e6 * f64::EPSILON / 2.0;

/// A sphere around a shape's world-space image (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldBound {
    /// The centre: the object-space origin's image.
    c: DVec3,
    /// The widened radius of the shape's image.
    r: f64,
    /// Added to the radius per unit of `|o|₁ + |c|₁` for a ray from `o`: `SLACK·κ` (the 1-norm
    /// bounds the Euclidean one without a square root).
    k: f64,
    /// `|c|₁`.
    c1: f64,
    /// Whether `A` is a rotation times a uniform scale (its columns orthogonal and of one
    /// length, to 10⁻¹²): then the bound is as tight as the object-space sure-miss test of a
    /// sphere, which a ray that passed this one need not take.
    pub tight: bool,
}

impl WorldBound {
    /// The bound of the canonical shape of object-space radius `r0` placed by `m` (inverse
    /// `m_inv`); `None` when the numbers do not make a finite bound.
    pub fn new(r0: f64, m: &DMat4, m_inv: &DMat4) -> Option<WorldBound> {
        let axes = |m: &DMat4| [m.x_axis.truncate(), m.y_axis.truncate(), m.z_axis.truncate()];
        let frob = |a: [DVec3; 3]| a.iter().map(|v| v.length_squared()).sum::<f64>().sqrt();
        let [x, y, z] = axes(m);
        let c = m.w_axis.truncate();
        let k = SLACK * frob([x, y, z]) * frob(axes(m_inv));
        let c1 = c.abs().element_sum();
        let s2 = x.length_squared();
        let near = |v: f64, want: f64| (v - want).abs() <= 1e-12 * s2;
        let tight = near(y.length_squared(), s2)
            && near(z.length_squared(), s2)
            && near(x.dot(y), 0.0)
            && near(y.dot(z), 0.0)
            && near(z.dot(x), 0.0);
        // ‖A‖₂: the columns' common length, else the bound by the largest column and row sums
        let norm2 = if tight {
            [x, y, z].iter().map(|v| v.length()).fold(0.0, f64::max)
        } else {
            let cols = [x, y, z].map(|v| v.abs().element_sum());
            let rows = [0, 1, 2].map(|i| x[i].abs() + y[i].abs() + z[i].abs());
            (cols.iter().fold(0.0f64, |a, &b| a.max(b)) * rows.iter().fold(0.0f64, |a, &b| a.max(b))).sqrt()
        };
        let r = r0 * norm2 * (1.0 + 1e-6);
        (c.is_finite() && r.is_finite() && k.is_finite() && k < 1e-3).then_some(WorldBound {
            c,
            r,
            k,
            c1,
            tight,
        })
    }

    /// Whether no point of the ray at `t ≥ t_min` comes within the bound, so the shape's exact
    /// test surely finds no root ([`Pretest::Missed`]): the origin is outside and the ray heads
    /// away from the centre (with `t_min ≥ 0`), or its line passes farther than the radius from
    /// the centre. Otherwise the exact test decides, told whether the origin is outside.
    #[inline]
    pub fn test(&self, ray: &Ray) -> Pretest {
        let (o, d) = (ray.o.as_dvec3(), ray.d.as_dvec3());
        let oc = self.c - o;
        let cc = oc.length_squared();
        let r = self.r + self.k * (o.abs().element_sum() + self.c1);
        let r2 = r * r;
        let dd = d.length_squared();
        // products near the denormals lose the margins below (a shape 10⁻¹²¹ across seen along a
        // direction 10⁻⁴² long): leave such rays to the exact test
        if !(cc > r2) || !dd.is_finite() || !(r2 * dd >= 1e-290) {
            return Pretest::Inside;
        }
        let b = oc.dot(d);
        if b <= 0.0 && ray.t_min >= 0.0 {
            return Pretest::Missed;
        }
        // the line's squared distance from c is cc − b²/dd; cc·dd − b² carries a rounding
        // error of a few ε·cc·dd, far below the 10⁻¹² of it kept as margin
        if cc * dd - b * b - r2 * dd > 1e-12 * cc * dd { Pretest::Missed } else { Pretest::Outside }
    }
}

/// What [`WorldBound::test`] knows of a ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pretest {
    /// No root: the exact test would find none.
    Missed,
    /// The origin is outside the bound and the ray's line meets it (or, with `t_min < 0`, the
    /// ray may reach it backwards): the exact test decides.
    Outside,
    /// The origin may be inside the bound (or the ray is not finite, or too small to test):
    /// only the exact test knows.
    Inside,
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::geometry::{AnalyticShape, ShapeKind, Transform};

    /// A deterministic stream of uniforms in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn vec(&mut self, s: f64) -> DVec3 {
            DVec3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * (2.0 * s)
        }
    }

    /// The shape's root without the world-space bound: the object-space ray (the inverse
    /// transform, as `AnalyticShape` computes it) through the object-space tests alone.
    fn exact(s: &AnalyticShape, ray: &Ray) -> Option<f64> {
        let inv = s.to_world().inverse_matrix();
        let (o, d) = (inv.transform_point3(ray.o.as_dvec3()), inv.transform_vector3(ray.d.as_dvec3()));
        s.intersect_object(o, d, ray.t_min, ray.t_max)
    }

    /// Placements: uniform scales with rotations (the tight bound), an ellipsoid, a shear, a
    /// shape a million units out, tiny and huge shapes.
    fn placements() -> Vec<Transform> {
        let t = |s: [f64; 3], axis: [f64; 3], deg: f64, at: [f64; 3]| {
            Transform::scale(DVec3::from(s))
                .unwrap()
                .then(&Transform::rotate(DVec3::from(axis), deg).unwrap())
                .then(&Transform::translate(DVec3::from(at)).unwrap())
        };
        let shear = DMat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.7, 1.0, 0.0, 0.0, 0.0, -0.4, 0.5, 0.0, 0.3, -0.2, 0.1, 1.0,
        ]);
        vec![
            t([1.0; 3], [0.0, 0.0, 1.0], 0.0, [0.0; 3]),
            t([0.7; 3], [1.0, 2.0, 3.0], 37.0, [0.2, -1.0, 3.0]),
            t([1.0, 1.0, 10.0], [0.0, 1.0, 0.0], 20.0, [1.0, 2.0, -3.0]),
            Transform::from_dmat4(shear).unwrap(),
            t([2.5; 3], [1.0, 0.0, 0.0], -90.0, [1e6, -2e6, 5e5]),
            t([1e-4; 3], [0.0, 0.0, 1.0], 10.0, [0.3, 0.3, 0.3]),
            t([3e3, 3e3, 3e3], [0.0, 1.0, 1.0], 45.0, [0.0, 0.0, 5e3]),
        ]
    }

    /// Every ray the bound calls missed is one the exact test finds no root for, and every
    /// root `intersect_t` gives is the exact test's, bit for bit: rays aimed at points just
    /// inside and outside the shape's silhouette and bound, rays whose line comes nearest the
    /// centre at such a point (what an underestimated radius misses), rays from points on and near the
    /// surface (inside and out), rays from far away, segments of every length, for each finite
    /// kind under each placement. The bound rejects a good share of them.
    #[test]
    fn a_missed_bound_is_a_missed_shape() {
        let mut rng = Rng(0x9e37_79b9);
        let (mut missed, mut total) = (0u32, 0u32);
        for tw in placements() {
            let m = *tw.matrix();
            let (c, scale) = (m.w_axis.truncate(), m.x_axis.truncate().length());
            for kind in [ShapeKind::Sphere, ShapeKind::Disk, ShapeKind::Rectangle] {
                let s = AnalyticShape::transformed(kind, tw);
                for _ in 0..4000 {
                    // a point near the shape's image: an object-space point at radius 0.9–1.1
                    // (or exactly on it), mapped to world space
                    let mut y = rng.vec(1.0).normalize_or(DVec3::X);
                    if kind != ShapeKind::Sphere {
                        y.z *= 1e-3 * rng.next();
                    }
                    let rad = match (rng.next() * 4.0) as u32 {
                        0 => 1.0,
                        1 => 1.0 + 1e-7 * (rng.next() - 0.5),
                        _ => 0.9 + 0.2 * rng.next(),
                    };
                    let target =
                        m.transform_point3(y * rad * if kind == ShapeKind::Rectangle { 1.4 } else { 1.0 });
                    let far = scale * (1.0 + 30.0 * rng.next());
                    let o = match (rng.next() * 3.0) as u32 {
                        0 => target + rng.vec(far),
                        1 => m.transform_point3(
                            rng.vec(1.0).normalize_or(DVec3::Y) * (1.0 + 1e-6 * rng.next()),
                        ),
                        _ => c + rng.vec(far * 3.0),
                    };
                    let (o, d) = match (rng.next() * 10.0) as u32 {
                        // tangent to the sphere through the target about c: the line comes
                        // nearest c at the target
                        0..=2 => {
                            let tan = (target - c).cross(rng.vec(1.0)).normalize_or(DVec3::X) * scale;
                            (target - tan * (1.0 + 20.0 * rng.next()), tan)
                        }
                        3..=8 => (o, target - o),
                        _ => (o, rng.vec(1.0)),
                    };
                    let t_max =
                        [f32::INFINITY, 1.0 - 1e-4, (rng.next() * 2.0) as f32][(rng.next() * 3.0) as usize];
                    let ray = Ray::with_range(o.as_vec3(), d.as_vec3(), 0.0, t_max);
                    if ray.d == Vec3::ZERO {
                        continue;
                    }
                    let want = exact(&s, &ray);
                    let pre = s.pretest(&ray);
                    total += 1;
                    if pre == Pretest::Missed {
                        missed += 1;
                        assert_eq!(want, None, "{kind:?} under {m:?}: the bound missed a root of {ray:?}");
                    }
                    assert_eq!(
                        s.intersect_t(&ray).map(f64::to_bits),
                        want.map(f64::to_bits),
                        "{kind:?} {ray:?}"
                    );
                }
            }
        }
        assert!(missed > total / 20, "the bound rejected only {missed} of {total} rays");
    }

    /// The unit sphere seen from (5, 0, 0): a ray heading away or passing at distance 2 is
    /// missed, one toward the centre or grazing inside the radius is not, and one from the
    /// surface or inside is left to the exact test; an ellipsoid's bound is its longest axis;
    /// a ray too small for the test's products is left to the exact test.
    #[test]
    fn the_bound_of_a_sphere() {
        let s = AnalyticShape::sphere(Vec3::ZERO, 1.0).unwrap();
        let from = |o: [f32; 3], d: [f32; 3]| s.pretest(&Ray::new(Vec3::from(o), Vec3::from(d)));
        assert_eq!(from([5.0, 0.0, 0.0], [1.0, 0.0, 0.0]), Pretest::Missed);
        assert_eq!(from([5.0, 0.0, 0.0], [-1.0, 2.0 / 5.0, 0.0]), Pretest::Missed);
        assert_eq!(from([5.0, 0.0, 0.0], [-1.0, 0.0, 0.0]), Pretest::Outside);
        assert_eq!(from([5.0, 0.0, 0.0], [-5.0, 0.999, 0.0]), Pretest::Outside);
        assert_eq!(from([0.0, 1.0, 0.0], [0.0, 1.0, 0.0]), Pretest::Inside);
        assert_eq!(from([0.1, 0.0, 0.0], [1.0, 0.0, 0.0]), Pretest::Inside);
        let e = AnalyticShape::transformed(
            ShapeKind::Sphere,
            Transform::scale(DVec3::new(1.0, 1.0, 3.0)).unwrap(),
        );
        let ray = Ray::new(Vec3::new(5.0, 0.0, 0.0), Vec3::new(-5.0, 0.0, 2.5));
        assert_eq!(e.pretest(&ray), Pretest::Outside);
        // a sphere 10⁻¹²¹ across seen along a direction 10⁻⁴² long: cc·dd is denormal, so the
        // line-distance test would lose its margins (a root the exact test finds)
        let tiny = AnalyticShape::transformed(
            ShapeKind::Sphere,
            Transform::scale(DVec3::splat(1.343411455927401e-121)).unwrap().then(
                &Transform::translate(DVec3::new(
                    1.7475756447529456e-118,
                    9.750987126087924e-119,
                    3.4673322671295014e-118,
                ))
                .unwrap(),
            ),
        );
        let ray = Ray::new(Vec3::ZERO, Vec3::new(9.65e-43, 5.38e-43, 1.914e-42));
        assert!(exact(&tiny, &ray).is_some());
        assert_eq!(tiny.pretest(&ray), Pretest::Inside);
        assert_eq!(tiny.intersect_t(&ray), exact(&tiny, &ray));
        let plane = AnalyticShape::plane(Vec3::ZERO, Vec3::Z).unwrap();
        assert_eq!(plane.pretest(&Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::Z)), Pretest::Inside);
    }
}
