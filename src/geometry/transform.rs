//! Affine transforms: a 4×4 matrix kept in f64 together with its inverse.
//!
//! # Composition order
//! `A * B` is the matrix product: applied to a point it is `A(B(p))`, B first. `a.then(b)` is
//! `b * a`: "apply `a`, then `b`", which is the order of a Mitsuba `<transform>` element's children
//! (each new operation is applied after the ones above it). So
//! `Transform::scale(s)?.then(&Transform::rotate(axis, deg)?).then(&Transform::translate(t)?)`
//! scales, then rotates, then translates.
//!
//! Points, vectors and normals are f32 on the outside ([`Transform::point`] …) and transformed in
//! f64, so the only error of a transformed f32 point is its final rounding to f32. Normals use the
//! inverse transpose. Matrices are given row-major, as Mitsuba's `<matrix value="…">` is.

use std::ops::Mul;

use glam::{DMat3, DMat4, DVec3, DVec4, Vec3};

use crate::error::InputError;

/// An invertible affine transform (bottom row `0 0 0 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    m: DMat4,
    m_inv: DMat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

fn finite3(v: DVec3, what: &str) -> Result<(), InputError> {
    if v.is_finite() { Ok(()) } else { Err(InputError::msg(format!("{what} must be finite, got {v}"))) }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform { m: DMat4::IDENTITY, m_inv: DMat4::IDENTITY };

    /// From a matrix and its inverse, checking that the matrix is affine, finite and invertible
    /// (|det| of the linear part > 1e-12 relative to its scale).
    pub fn from_dmat4(m: DMat4) -> Result<Self, InputError> {
        if !m.is_finite() {
            return Err(InputError::msg("transform matrix has a non-finite entry"));
        }
        if m.row(3) != DVec4::new(0.0, 0.0, 0.0, 1.0) {
            return Err(InputError::msg(format!(
                "transform matrix must be affine (last row 0 0 0 1), got last row {}",
                m.row(3)
            ))
            .with_hint("projective transforms are only meaningful for cameras"));
        }
        let lin = DMat3::from_mat4(m);
        let scale = lin.x_axis.length() * lin.y_axis.length() * lin.z_axis.length();
        let det = lin.determinant();
        if !(det.abs() > 1e-12 * scale) || scale == 0.0 {
            return Err(InputError::msg("transform matrix is singular (determinant 0)")
                .with_hint("a scale of 0 or two parallel axes flattens the shape"));
        }
        Ok(Transform { m, m_inv: m.inverse() })
    }

    /// From 16 numbers, row-major (`rows[i][j]` is row i, column j).
    pub fn from_rows(rows: [[f64; 4]; 4]) -> Result<Self, InputError> {
        Self::from_dmat4(DMat4::from_cols_array_2d(&rows).transpose())
    }

    /// Translation by `t` (finite).
    pub fn translate(t: DVec3) -> Result<Self, InputError> {
        finite3(t, "translation")?;
        Ok(Transform { m: DMat4::from_translation(t), m_inv: DMat4::from_translation(-t) })
    }

    /// Scale by `s` along x, y, z (negative values mirror; 0 is an error).
    pub fn scale(s: DVec3) -> Result<Self, InputError> {
        finite3(s, "scale")?;
        if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 {
            return Err(InputError::msg(format!("scale must not be 0 on any axis, got {s}")));
        }
        Ok(Transform { m: DMat4::from_scale(s), m_inv: DMat4::from_scale(s.recip()) })
    }

    /// Rotation by `degrees` about `axis` (any length but zero), counter-clockwise looking down
    /// the axis toward the origin (right-handed, as pbrt's `Rotate` and Mitsuba's `rotate`).
    pub fn rotate(axis: DVec3, degrees: f64) -> Result<Self, InputError> {
        finite3(axis, "rotation axis")?;
        if !degrees.is_finite() {
            return Err(InputError::msg("rotation angle must be finite"));
        }
        let len = axis.length();
        if !(len > 0.0) {
            return Err(InputError::msg("rotation axis must not be zero"));
        }
        let r = DMat4::from_axis_angle(axis / len, degrees.to_radians());
        Ok(Transform { m: r, m_inv: r.transpose() })
    }

    /// Camera-to-world (object-to-world) frame at `origin` whose +z looks at `target`, +y is
    /// as close to `up` as possible and +x = normalize(up × z). This is Mitsuba's `look_at` and
    /// the inverse of pbrt-v4's `LookAt`.
    pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Result<Self, InputError> {
        finite3(origin, "look_at origin")?;
        finite3(target, "look_at target")?;
        finite3(up, "look_at up")?;
        let dir = (target - origin)
            .try_normalize()
            .ok_or_else(|| InputError::msg("look_at: origin and target are the same point"))?;
        let x = up.cross(dir).try_normalize().ok_or_else(|| {
            InputError::msg("look_at: `up` is zero or parallel to the viewing direction")
                .with_hint("pick an up vector that is not along target - origin")
        })?;
        let y = dir.cross(x);
        Self::from_dmat4(DMat4::from_cols(x.extend(0.0), y.extend(0.0), dir.extend(0.0), origin.extend(1.0)))
    }

    /// Apply `self`, then `next` (i.e. `next * self`).
    pub fn then(&self, next: &Transform) -> Transform {
        *next * *self
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        Transform { m: self.m_inv, m_inv: self.m }
    }

    /// The matrix (object → world).
    pub fn matrix(&self) -> &DMat4 {
        &self.m
    }

    /// The inverse matrix (world → object).
    pub fn inverse_matrix(&self) -> &DMat4 {
        &self.m_inv
    }

    /// Is this exactly the identity?
    pub fn is_identity(&self) -> bool {
        self.m == DMat4::IDENTITY
    }

    /// True when the transform mirrors (det < 0): a triangle's winding then flips.
    pub fn swaps_handedness(&self) -> bool {
        DMat3::from_mat4(self.m).determinant() < 0.0
    }

    #[inline]
    /// Transform a point (f64).
    pub fn point_f64(&self, p: DVec3) -> DVec3 {
        self.m.transform_point3(p)
    }

    #[inline]
    /// Transform a direction (f64; no translation).
    pub fn vector_f64(&self, v: DVec3) -> DVec3 {
        self.m.transform_vector3(v)
    }

    /// The inverse transpose applied to `n` (not normalised).
    #[inline]
    pub fn normal_f64(&self, n: DVec3) -> DVec3 {
        // (M⁻¹)ᵀ n: row i of M⁻¹ dotted... i.e. column i of (M⁻¹)ᵀ; done as n ⋅ columns of M⁻¹.
        let a = &self.m_inv;
        DVec3::new(a.x_axis.truncate().dot(n), a.y_axis.truncate().dot(n), a.z_axis.truncate().dot(n))
    }

    #[inline]
    /// Transform a point.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.point_f64(p.as_dvec3()).as_vec3()
    }

    #[inline]
    /// Transform a direction (no translation).
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.vector_f64(v.as_dvec3()).as_vec3()
    }

    /// The transformed normal, normalised (zero stays zero).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.normal_f64(n.as_dvec3()).normalize_or_zero().as_vec3()
    }
}

impl Mul for Transform {
    type Output = Transform;
    /// `(a * b)(p) = a(b(p))`.
    fn mul(self, rhs: Transform) -> Transform {
        Transform { m: self.m * rhs.m, m_inv: rhs.m_inv * self.m_inv }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn constructors_do_what_they_say() {
        let p = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(
            Transform::translate(DVec3::new(1.0, 0.0, -1.0)).unwrap().point_f64(p),
            DVec3::new(2.0, 2.0, 2.0)
        );
        assert_eq!(
            Transform::scale(DVec3::new(2.0, 3.0, -1.0)).unwrap().point_f64(p),
            DVec3::new(2.0, 6.0, -3.0)
        );
        // 90° about z takes x to y (right-handed)
        let r = Transform::rotate(DVec3::Z, 90.0).unwrap();
        assert!(close(r.vector_f64(DVec3::X), DVec3::Y, 1e-15));
        assert!(close(r.vector_f64(DVec3::Y), -DVec3::X, 1e-15));
        // the axis need not be unit length
        let r2 = Transform::rotate(DVec3::new(0.0, 0.0, 7.0), 90.0).unwrap();
        assert!(close(r2.vector_f64(DVec3::X), DVec3::Y, 1e-15));
    }

    #[test]
    fn composition_order_is_documented_order() {
        let s = Transform::scale(DVec3::splat(2.0)).unwrap();
        let t = Transform::translate(DVec3::X).unwrap();
        // scale then translate: (1,0,0) -> (2,0,0) -> (3,0,0)
        assert_eq!(s.then(&t).point_f64(DVec3::X), DVec3::new(3.0, 0.0, 0.0));
        assert_eq!((t * s).point_f64(DVec3::X), DVec3::new(3.0, 0.0, 0.0));
        // translate then scale: (1,0,0) -> (2,0,0) -> (4,0,0)
        assert_eq!(t.then(&s).point_f64(DVec3::X), DVec3::new(4.0, 0.0, 0.0));
    }

    #[test]
    fn inverse_undoes_the_transform() {
        let a = Transform::scale(DVec3::new(0.5, 3.0, -2.0))
            .unwrap()
            .then(&Transform::rotate(DVec3::new(1.0, 2.0, 3.0), 37.0).unwrap())
            .then(&Transform::translate(DVec3::new(-4.0, 5.0, 6.0)).unwrap());
        let p = DVec3::new(0.3, -0.7, 1.9);
        assert!(close(a.inverse().point_f64(a.point_f64(p)), p, 1e-14));
        assert!(close(a.point_f64(a.inverse().point_f64(p)), p, 1e-14));
        let id = a * a.inverse();
        assert!((*id.matrix() - DMat4::IDENTITY).to_cols_array().iter().all(|x| x.abs() < 1e-14));
        // the stored inverse is the real inverse
        assert!((*a.inverse_matrix() - a.matrix().inverse()).to_cols_array().iter().all(|x| x.abs() < 1e-14));
        assert!(a.swaps_handedness());
    }

    #[test]
    fn normals_stay_perpendicular_under_nonuniform_scale() {
        let a = Transform::scale(DVec3::new(1.0, 4.0, 0.25))
            .unwrap()
            .then(&Transform::rotate(DVec3::new(1.0, -1.0, 0.5), 60.0).unwrap());
        let (t1, t2) = (DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.0, 1.0, -1.0));
        let n = t1.cross(t2);
        let nw = a.normal_f64(n);
        assert!(nw.dot(a.vector_f64(t1)).abs() < 1e-13);
        assert!(nw.dot(a.vector_f64(t2)).abs() < 1e-13);
    }

    #[test]
    fn look_at_matches_mitsuba() {
        let t = Transform::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        // +z of the frame looks from the origin toward the target
        assert!(close(t.vector_f64(DVec3::Z), -DVec3::Z, 1e-15));
        assert!(close(t.vector_f64(DVec3::Y), DVec3::Y, 1e-15));
        // x = up × dir = y × (−z) = −x
        assert!(close(t.vector_f64(DVec3::X), -DVec3::X, 1e-15));
        assert_eq!(t.point_f64(DVec3::ZERO), DVec3::new(0.0, 0.0, 5.0));
    }

    #[test]
    fn row_major_matrix_and_bad_input() {
        let t = Transform::from_rows([
            [1.0, 0.0, 0.0, 7.0],
            [0.0, 1.0, 0.0, 8.0],
            [0.0, 0.0, 1.0, 9.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
        .unwrap();
        assert_eq!(t.point_f64(DVec3::ZERO), DVec3::new(7.0, 8.0, 9.0));
        assert!(
            Transform::from_rows([
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0]
            ])
            .is_err()
        );
        assert!(
            Transform::from_rows([
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0, 1.0]
            ])
            .is_err()
        );
        assert!(Transform::scale(DVec3::new(1.0, 0.0, 1.0)).is_err());
        assert!(Transform::rotate(DVec3::ZERO, 10.0).is_err());
        assert!(Transform::translate(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
        assert!(Transform::look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_err());
        assert!(Transform::look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_err());
    }
}
