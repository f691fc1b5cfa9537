//! An orthonormal shading frame: `z` the normal, `x` the tangent (φ = 0), `y = z × x`
//! (right-handed), the local frame the [`crate::brdf`] interface expects.

use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq)]
/// An orthonormal frame (x = tangent, y = bitangent, z = normal); `to_local` and `to_world` convert directions.
pub struct Frame {
    /// Tangent.
    pub x: Vec3,
    /// Bitangent.
    pub y: Vec3,
    /// Normal.
    pub z: Vec3,
}

impl Frame {
    /// A frame around the unit normal `n` with an arbitrary but continuous-almost-everywhere
    /// tangent (Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017).
    pub fn from_normal(n: Vec3) -> Frame {
        let sign = 1f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let x = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let y = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Frame { x, y, z: n }
    }

    /// A frame around the unit normal `n` whose `x` is the tangent `t` made perpendicular to `n`
    /// (Gram–Schmidt). `t` need not be unit or perpendicular; when it is (nearly) parallel to `n`,
    /// zero or not finite, the frame falls back to [`Frame::from_normal`].
    pub fn from_normal_tangent(n: Vec3, t: Vec3) -> Frame {
        let tp = t - n * n.dot(t);
        let len2 = tp.length_squared();
        if !(len2 > 1e-12 * t.length_squared().max(f32::MIN_POSITIVE)) || !len2.is_finite() {
            return Frame::from_normal(n);
        }
        let x = tp / len2.sqrt();
        Frame { x, y: n.cross(x), z: n }
    }

    /// World → local: `(v·x, v·y, v·z)`.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.x), v.dot(self.y), v.dot(self.z))
    }

    /// Local → world.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.x * v.x + self.y * v.y + self.z * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_orthonormal(f: &Frame) {
        for (a, b) in [(f.x, f.y), (f.y, f.z), (f.z, f.x)] {
            assert!(a.dot(b).abs() < 1e-6, "{f:?}");
        }
        for v in [f.x, f.y, f.z] {
            assert!((v.length() - 1.0).abs() < 1e-6, "{f:?}");
        }
        // right-handed: y = z × x
        assert!((f.z.cross(f.x) - f.y).length() < 1e-6, "{f:?}");
    }

    #[test]
    fn frames_are_orthonormal_and_right_handed() {
        for i in 0..200 {
            let a = i as f32 * 0.61;
            let b = (i as f32 * 0.37).sin() * 1.5;
            let n = Vec3::new(b.cos() * a.cos(), b.cos() * a.sin(), b.sin()).normalize();
            check_orthonormal(&Frame::from_normal(n));
            check_orthonormal(&Frame::from_normal_tangent(n, Vec3::new(1.0, 0.2, -0.3)));
        }
        check_orthonormal(&Frame::from_normal(-Vec3::Z));
        check_orthonormal(&Frame::from_normal(Vec3::Z));
    }

    #[test]
    fn tangent_is_kept_and_roundtrip_is_identity() {
        let n = Vec3::new(0.0, 0.6, 0.8);
        let f = Frame::from_normal_tangent(n, Vec3::new(3.0, 0.0, 0.0));
        assert!((f.x - Vec3::X).length() < 1e-6);
        let v = Vec3::new(0.3, -0.4, 0.5);
        assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
        assert!((f.to_local(n) - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn degenerate_tangent_falls_back() {
        let n = Vec3::Z;
        for t in [Vec3::ZERO, Vec3::Z * 2.0, Vec3::new(f32::NAN, 0.0, 0.0)] {
            check_orthonormal(&Frame::from_normal_tangent(n, t));
        }
    }
}
