//! Cameras: perspective (field of view with an axis, as Mitsuba) and orthographic.
//!
//! Image conventions (conventions §4): pixel (x, y) covers [x, x+1) × [y, y+1), y points down,
//! so film position (0, 0) is the top-left corner and the image is never mirrored: world
//! `right = forward × up` appears on the right of the picture.

use glam::DVec3;

use crate::error::InputError;
use crate::geometry::divisor::ExactDivisor;

/// Which image extent `fov` spans (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FovAxis {
    /// The horizontal extent (default).
    X,
    /// The vertical extent.
    Y,
    /// The diagonal.
    Diagonal,
    /// The smaller of width and height.
    Smaller,
    /// The larger of width and height.
    Larger,
}

impl FovAxis {
    /// Parse `x`, `y`, `diagonal`, `smaller` or `larger`.
    pub fn parse(s: &str) -> Result<Self, InputError> {
        match s {
            "x" => Ok(FovAxis::X),
            "y" => Ok(FovAxis::Y),
            "diagonal" => Ok(FovAxis::Diagonal),
            "smaller" => Ok(FovAxis::Smaller),
            "larger" => Ok(FovAxis::Larger),
            _ => Err(InputError::msg(format!("unknown fov axis `{s}`"))
                .with_hint("use x, y, diagonal, smaller or larger")),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
/// How the camera projects.
pub enum Projection {
    /// `fov` in degrees along `axis`.
    Perspective {
        /// Field of view in degrees, in (0, 180).
        fov_deg: f64,
        /// The image extent the field of view spans.
        axis: FovAxis,
    },
    /// The view spans `width` world units horizontally (height follows the aspect ratio).
    Orthographic {
        /// Width of the view in world units.
        width: f64,
    },
}

/// A pinhole or orthographic camera.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Centre of projection (world space).
    pub position: DVec3,
    /// Unit viewing direction.
    pub forward: DVec3,
    /// Unit up direction orthogonal to `forward`.
    pub up: DVec3,
    /// Unit `forward × up`: the image's +x.
    pub right: DVec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl Camera {
    /// A camera at `position` looking at `look_at` with approximate `up`.
    pub fn look_at(
        position: DVec3,
        look_at: DVec3,
        up: DVec3,
        projection: Projection,
        width: u32,
        height: u32,
    ) -> Result<Camera, InputError> {
        let f = look_at - position;
        if !(f.length() > 0.0) || !f.is_finite() {
            return Err(InputError::msg("camera `look_at` must differ from `position`"));
        }
        let forward = f.normalize();
        let right = forward.cross(up);
        if !(right.length() > 1e-9 * up.length()) {
            return Err(InputError::msg("camera `up` is parallel to the viewing direction")
                .with_hint("choose an `up` that is not along look_at − position"));
        }
        let right = right.normalize();
        let up = right.cross(forward);
        Self::from_frame(position, forward, up, right, projection, width, height)
    }

    /// A camera from an explicit orthonormal frame.
    pub fn from_frame(
        position: DVec3,
        forward: DVec3,
        up: DVec3,
        right: DVec3,
        projection: Projection,
        width: u32,
        height: u32,
    ) -> Result<Camera, InputError> {
        if width == 0 || height == 0 {
            return Err(InputError::msg(format!("image resolution {width}×{height} must be positive")));
        }
        match projection {
            Projection::Perspective { fov_deg, .. } if !(fov_deg > 0.0 && fov_deg < 180.0) => {
                return Err(InputError::msg(format!("fov {fov_deg}° must lie in (0, 180)")));
            }
            Projection::Orthographic { width } if !(width > 0.0 && width.is_finite()) => {
                return Err(InputError::msg(format!("orthographic width {width} must be positive")));
            }
            _ => {}
        }
        Ok(Camera { position, forward, up, right, projection, width, height })
    }

    /// Half extents (tan of half angles for perspective, world half sizes for orthographic)
    /// of the image plane along right and up.
    fn half_extent(&self) -> (f64, f64) {
        let (w, h) = (self.width as f64, self.height as f64);
        let aspect = w / h;
        match self.projection {
            Projection::Perspective { fov_deg, axis } => {
                let t = (0.5 * fov_deg.to_radians()).tan();
                match axis {
                    FovAxis::X => (t, t / aspect),
                    FovAxis::Y => (t * aspect, t),
                    FovAxis::Diagonal => {
                        let d = (aspect * aspect + 1.0).sqrt();
                        (t * aspect / d, t / d)
                    }
                    FovAxis::Smaller => {
                        if w <= h {
                            (t, t / aspect)
                        } else {
                            (t * aspect, t)
                        }
                    }
                    FovAxis::Larger => {
                        if w >= h {
                            (t, t / aspect)
                        } else {
                            (t * aspect, t)
                        }
                    }
                }
            }
            Projection::Orthographic { width } => (0.5 * width, 0.5 * width / aspect),
        }
    }

    /// The primary ray through film position (fx, fy) in pixels (0..width, 0..height, y down):
    /// (origin, unit direction).
    pub fn ray(&self, fx: f64, fy: f64) -> (DVec3, DVec3) {
        self.rays().ray(fx, fy)
    }

    /// The camera's per-ray constants (tan of the half angles, the image size) computed once,
    /// for the pixel loop; [`RayGenerator::ray`] gives exactly the bits of [`Camera::ray`].
    pub fn rays(&self) -> RayGenerator {
        let (hx, hy) = self.half_extent();
        RayGenerator {
            position: self.position,
            forward: self.forward,
            up: self.up,
            right: self.right,
            hx,
            hy,
            size: [ExactDivisor::new(self.width), ExactDivisor::new(self.height)],
            perspective: matches!(self.projection, Projection::Perspective { .. }),
        }
    }

    /// Film position (pixels) where a world point projects, if it is in front of the camera.
    pub fn project(&self, p: DVec3) -> Option<(f64, f64)> {
        let (hx, hy) = self.half_extent();
        let v = p - self.position;
        let z = v.dot(self.forward);
        let (sx, sy) = match self.projection {
            Projection::Perspective { .. } => {
                if z <= 0.0 {
                    return None;
                }
                (v.dot(self.right) / (z * hx), v.dot(self.up) / (z * hy))
            }
            Projection::Orthographic { .. } => (v.dot(self.right) / hx, v.dot(self.up) / hy),
        };
        Some(((sx + 1.0) * 0.5 * self.width as f64, (1.0 - sy) * 0.5 * self.height as f64))
    }
}

/// Primary rays of a [`Camera`] with its constants precomputed ([`Camera::rays`]).
#[derive(Clone, Copy, Debug)]
pub struct RayGenerator {
    position: DVec3,
    forward: DVec3,
    up: DVec3,
    right: DVec3,
    hx: f64,
    hy: f64,
    /// Width and height as divisors (`x / width` without a division for a power of two).
    size: [ExactDivisor; 2],
    perspective: bool,
}

impl RayGenerator {
    /// The primary ray through film position (fx, fy) in pixels: (origin, unit direction).
    /// Image plane coordinates `sx = 2fx/W − 1`, `sy = 1 − 2fy/H` scaled by the half extents.
    #[inline]
    pub fn ray(&self, fx: f64, fy: f64) -> (DVec3, DVec3) {
        let sx = self.size[0].div(2.0 * fx) - 1.0;
        let sy = 1.0 - self.size[1].div(2.0 * fy);
        if self.perspective {
            let d = self.forward + self.right * (sx * self.hx) + self.up * (sy * self.hy);
            (self.position, d.normalize())
        } else {
            let o = self.position + self.right * (sx * self.hx) + self.up * (sy * self.hy);
            (o, self.forward)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(p: Projection) -> Camera {
        Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y, p, 200, 100).unwrap()
    }

    #[test]
    fn centre_ray_looks_forward_and_right_is_right() {
        let c = cam(Projection::Perspective { fov_deg: 40.0, axis: FovAxis::X });
        let (o, d) = c.ray(100.0, 50.0);
        assert_eq!(o, DVec3::new(0.0, 0.0, 5.0));
        assert!((d - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
        // looking down −z with up +y, the picture's right is world +x
        let (_, d) = c.ray(199.0, 50.0);
        assert!(d.x > 0.0);
        let (_, d) = c.ray(100.0, 0.0);
        assert!(d.y > 0.0, "top row looks up");
        // the left edge is at half the fov along x
        let (_, d) = c.ray(0.0, 50.0);
        assert!((d.x.atan2(-d.z).to_degrees() + 20.0).abs() < 1e-9);
    }

    #[test]
    fn power_of_two_sizes_give_the_bits_of_the_division() {
        // x/W as x·(1/W) where 1/W is exact: the formula with divisions is the oracle
        for (w, h) in [(256, 128), (200, 100), (64, 48)] {
            let c = Camera::look_at(
                DVec3::new(0.3, 2.5, 5.0),
                DVec3::new(0.0, 0.2, 0.0),
                DVec3::Y,
                Projection::Perspective { fov_deg: 35.0, axis: FovAxis::X },
                w,
                h,
            )
            .unwrap();
            let (hx, hy) = c.half_extent();
            for i in 0..1000 {
                let (fx, fy) = (i as f64 * 0.2571 % w as f64, i as f64 * 0.1913 % h as f64);
                let sx = 2.0 * fx / w as f64 - 1.0;
                let sy = 1.0 - 2.0 * fy / h as f64;
                let d = (c.forward + c.right * (sx * hx) + c.up * (sy * hy)).normalize();
                assert_eq!(c.ray(fx, fy), (c.position, d), "{w}x{h} at ({fx}, {fy})");
            }
        }
    }

    #[test]
    fn project_inverts_ray() {
        for p in [
            Projection::Perspective { fov_deg: 50.0, axis: FovAxis::Y },
            Projection::Perspective { fov_deg: 50.0, axis: FovAxis::Diagonal },
            Projection::Orthographic { width: 3.0 },
        ] {
            let c = cam(p);
            let (o, d) = c.ray(37.25, 81.5);
            let (x, y) = c.project(o + d * 3.7).unwrap();
            assert!((x - 37.25).abs() < 1e-9 && (y - 81.5).abs() < 1e-9, "{p:?}: {x} {y}");
        }
    }

    #[test]
    fn bad_cameras_are_rejected() {
        let p = Projection::Perspective { fov_deg: 40.0, axis: FovAxis::X };
        assert!(Camera::look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y, p, 10, 10).is_err());
        assert!(Camera::look_at(DVec3::ZERO, DVec3::Y, DVec3::Y, p, 10, 10).is_err());
        assert!(Camera::look_at(DVec3::Z, DVec3::ZERO, DVec3::Y, p, 0, 10).is_err());
        let p = Projection::Perspective { fov_deg: 180.0, axis: FovAxis::X };
        assert!(Camera::look_at(DVec3::Z, DVec3::ZERO, DVec3::Y, p, 10, 10).is_err());
    }
}
