//! Which shadow rays a scene needs: a conservative rule, decided per (object, light) pair.
//!
//! A shadow ray from a lit point p of object A toward light L is left out when nothing can lie
//! on the segment [p, L] (or the ray p + t·ω_i for a directional light):
//!
//! 1. **A cannot shadow itself**: it is flat (plane, rectangle, disk) or a convex closed surface
//!    seen from outside (an unflipped sphere or cube). A lit point has ω_i·n_g > 0, so its shadow
//!    ray leaves the convex body and cannot re-enter it. Meshes and flipped shapes may.
//! 2. **No other object B can reach the segment**. With A inside a bounding sphere (c_A, r_A),
//!    every segment [p, L] lies in the capsule of radius r_A around [c_A, L] (the point of
//!    [p, L] at parameter t is within (1 − t)|p − c_A| ≤ r_A of the point of [c_A, L] at t).
//!    A bounded B (c_B, r_B) can block only if dist(c_B, [c_A, L]) ≤ r_A + r_B. An infinite
//!    plane B can block only if the capsule reaches it or crosses to its other side. An
//!    unbounded A (an infinite plane) can be blocked by any B that is not strictly on the far
//!    side of A's plane from the light. A flat bounded shape (rectangle, disk) is both: inside
//!    its bounding sphere and in its plane, so B blocks only if both tests say it may (a ball
//!    above a floor rectangle is not shadowed by the floor, as by an infinite floor plane).
//!
//! Every test errs toward tracing: a pair is skipped only when the geometry proves no hit.
//!
//! What the rule needs of a light, the end of its shadow rays (a point, a direction, or always
//! traced), is the light's [`crate::scene::Light::shadow_source`]; nothing here depends on the
//! kind of light.

use glam::{DMat4, DVec3};

use crate::geometry::canonical::{CUBE_CORNERS, RECTANGLE_CORNERS, disk_polygon};
use crate::scene::{Scene, ShadowSource, ShapeDesc};

/// World-space extent of an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bounds {
    /// A sphere of centre `c` and radius `r`.
    Sphere {
        /// Centre.
        c: DVec3,
        /// Radius.
        r: f64,
    },
    /// An infinite plane through `p` with unit normal `n`.
    Plane {
        /// A point on the plane.
        p: DVec3,
        /// Unit normal.
        n: DVec3,
    },
    /// A flat bounded shape (rectangle, disk): inside the sphere (`c`, `r`) and in the plane
    /// through `p` with unit normal `n`.
    Flat {
        /// Centre of the bounding sphere.
        c: DVec3,
        /// Its radius.
        r: f64,
        /// A point of the plane.
        p: DVec3,
        /// The plane's unit normal.
        n: DVec3,
    },
    /// Unknown extent (always may block, may be blocked).
    Unbounded,
}

/// The bounds of a flat shape whose object-space points `pts` lie in z = 0, under `m`.
fn flat(m: &DMat4, pts: &[DVec3]) -> Bounds {
    let Bounds::Sphere { c, r } = transformed_points(m, pts) else { return Bounds::Unbounded };
    let p = m.transform_point3(DVec3::ZERO);
    let n = m.inverse().transpose().transform_vector3(DVec3::Z).normalize();
    if n.is_finite() { Bounds::Flat { c, r, p, n } } else { Bounds::Sphere { c, r } }
}

fn transformed_points(m: &DMat4, pts: &[DVec3]) -> Bounds {
    let c = m.transform_point3(DVec3::ZERO);
    let r = pts.iter().map(|p| (m.transform_point3(*p) - c).length()).fold(0.0, f64::max);
    Bounds::Sphere { c, r: r * (1.0 + 1e-9) + 1e-9 }
}

/// Bounding volume of object `i`, and whether it can shadow itself.
pub fn object_bounds(scene: &Scene, i: usize) -> (Bounds, bool) {
    let o = &scene.objects[i];
    let m = &o.transform;
    match &o.shape {
        ShapeDesc::Sphere { center, radius } => {
            let c = m.transform_point3(*center);
            // the largest stretch (spectral norm) of the linear part bounds the image of the
            // sphere; Gershgorin on MᵀM bounds its largest eigenvalue from above (exact for
            // rotations and uniform scales)
            let lin = glam::DMat3::from_mat4(*m);
            let g = lin.transpose() * lin;
            let rows = [g.row(0), g.row(1), g.row(2)];
            let lmax = rows.iter().map(|r| r.abs().element_sum()).fold(0.0, f64::max);
            let stretch = lmax.sqrt();
            (Bounds::Sphere { c, r: radius * stretch * (1.0 + 1e-9) + 1e-9 }, o.flip_normals)
        }
        ShapeDesc::Plane { point, normal } => {
            let p = m.transform_point3(*point);
            let n = m.inverse().transpose().transform_vector3(*normal).normalize();
            (Bounds::Plane { p, n }, false)
        }
        ShapeDesc::Rectangle => (flat(m, &RECTANGLE_CORNERS), false),
        ShapeDesc::Disk => (flat(m, &disk_polygon(64)), false),
        ShapeDesc::Cube => (transformed_points(m, &CUBE_CORNERS), o.flip_normals),
        ShapeDesc::MeshFile { .. } => (Bounds::Unbounded, true),
    }
}

/// A sphere holding the surface of an area or mesh light (`None` for other lights).
pub fn emitter_bounds(l: &crate::scene::Light) -> Option<Bounds> {
    match l.shadow_source() {
        ShadowSource::Extent { center: c, radius: r } => {
            Some(Bounds::Sphere { c, r: r * (1.0 + 1e-9) + 1e-9 })
        }
        _ => None,
    }
}

/// Distance from `q` to the segment [a, b] (b = None: the ray a + t·dir, t ≥ 0).
fn dist_to_segment(q: DVec3, a: DVec3, b: Option<DVec3>, dir: DVec3) -> f64 {
    let d = match b {
        Some(b) => b - a,
        None => dir,
    };
    let l2 = d.length_squared();
    if l2 == 0.0 {
        return (q - a).length();
    }
    let mut t = (q - a).dot(d) / l2;
    t = if b.is_some() { t.clamp(0.0, 1.0) } else { t.max(0.0) };
    (q - (a + d * t)).length()
}

/// Whether object `b` may block shadow rays from object `a` toward a light whose shadow rays
/// end at `light`.
fn may_block(b: Bounds, a: Bounds, light: ShadowSource) -> bool {
    let (target, dir) = match light {
        ShadowSource::Point(position) => (Some(position), DVec3::ZERO),
        ShadowSource::Direction(wi) => (None, wi),
        ShadowSource::Extent { .. } | ShadowSource::Everywhere => return true,
    };
    match (b, a) {
        (Bounds::Unbounded, _) | (_, Bounds::Unbounded) => true,
        // both are necessary for a hit: B inside its ball, and B in its plane (and so for A)
        (Bounds::Flat { c, r, p, n }, a) => {
            may_block(Bounds::Sphere { c, r }, a, light) && may_block(Bounds::Plane { p, n }, a, light)
        }
        (b, Bounds::Flat { c, r, p, n }) => {
            may_block(b, Bounds::Sphere { c, r }, light) && may_block(b, Bounds::Plane { p, n }, light)
        }
        (Bounds::Sphere { c: cb, r: rb }, Bounds::Sphere { c: ca, r: ra }) => {
            dist_to_segment(cb, ca, target, dir) <= ra + rb
        }
        (Bounds::Plane { p, n }, Bounds::Sphere { c, r }) => {
            // the light's side of the plane; A entirely on that (closed) side means every
            // segment from A to the light stays strictly inside it. A bounding sphere that only
            // touches the plane (a ball resting on a floor) still counts: its lit points are
            // far from the contact, whose normal faces away from the light's side.
            let side = match target {
                Some(l) => (l - p).dot(n),
                None => dir.dot(n),
            };
            let dc = (c - p).dot(n);
            !(side != 0.0 && side.signum() * dc >= r * (1.0 - 1e-6))
        }
        (Bounds::Sphere { c, r }, Bounds::Plane { p, n }) => {
            // the segment from any point of plane A to the light stays on the light's side
            let dc = (c - p).dot(n);
            match target {
                Some(l) => {
                    let dl = (l - p).dot(n);
                    !(dc.abs() > r && dl != 0.0 && dl.signum() != dc.signum())
                }
                None => !(dc.abs() > r && dc.signum() * dir.dot(n) < 0.0),
            }
        }
        (Bounds::Plane { .. }, Bounds::Plane { .. }) => true,
    }
}

/// The longest occluder list kept for one (object, light) pair; a pair with more blockers tests
/// every object (the lists would otherwise grow with the square of a large scene's objects).
pub const MAX_LISTED_OCCLUDERS: usize = 64;

/// The shadow rays of a scene: per (object, light) pair whether they are traced, and which
/// objects they are tested against.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowRays {
    /// `needed[object][light]`: shadow rays must be traced.
    pub needed: Vec<Vec<bool>>,
    /// `occluders[object][light]`: the objects a traced shadow ray is tested against, in scene
    /// order, when the rule leaves some out and at most [`MAX_LISTED_OCCLUDERS`] remain; `None`
    /// tests every object (and is what an untraced pair holds, so that forcing `needed` traces a
    /// complete test).
    pub occluders: Vec<Vec<Option<Vec<u32>>>>,
}

impl ShadowRays {
    /// No shadow rays at all (shadows off).
    pub fn none(objects: usize, lights: usize) -> ShadowRays {
        ShadowRays {
            needed: vec![vec![false; lights]; objects],
            occluders: vec![vec![None; lights]; objects],
        }
    }
}

/// Which shadow rays `scene` needs, by the rule of the module doc, and for each traced one the
/// objects that may block it: object B is left out of A's rays toward L when the same rule
/// proves that B alone cannot reach any segment from A to L (A itself stays in when it can
/// shadow itself). Leaving B out changes no answer: a test of B could only miss.
pub fn shadow_rays(scene: &Scene) -> ShadowRays {
    let n = scene.objects.len();
    let bounds: Vec<(Bounds, bool)> = (0..n).map(|i| object_bounds(scene, i)).collect();
    // the surfaces of area lights block shadow rays too (`render::emitter_hits`)
    let emitters: Vec<Bounds> = scene.lights.iter().filter_map(emitter_bounds).collect();
    let mut out = ShadowRays::none(n, scene.lights.len());
    for a in 0..n {
        for (li, l) in scene.lights.iter().enumerate() {
            let source = l.shadow_source();
            // lights with extent: shadow rays are always traced, against everything
            if l.kind.is_sampled() {
                out.needed[a][li] = true;
                continue;
            }
            let blockers: Vec<u32> = (0..n)
                .filter(|&b| if b == a { bounds[a].1 } else { may_block(bounds[b].0, bounds[a].0, source) })
                .map(|b| b as u32)
                .collect();
            let emitter = emitters.iter().any(|&e| may_block(e, bounds[a].0, source));
            out.needed[a][li] = !blockers.is_empty() || emitter;
            if out.needed[a][li] && blockers.len() < n && blockers.len() <= MAX_LISTED_OCCLUDERS {
                out.occluders[a][li] = Some(blockers);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_rule() {
        let a = Bounds::Sphere { c: DVec3::ZERO, r: 1.0 };
        let light = ShadowSource::Point(DVec3::new(0.0, 10.0, 0.0));
        // a sphere on the way to the light blocks, one beside it does not
        assert!(may_block(Bounds::Sphere { c: DVec3::new(0.0, 5.0, 0.0), r: 0.5 }, a, light));
        assert!(!may_block(Bounds::Sphere { c: DVec3::new(4.0, 5.0, 0.0), r: 0.5 }, a, light));
        // a sphere beyond the light cannot block
        assert!(!may_block(Bounds::Sphere { c: DVec3::new(0.0, 13.0, 0.0), r: 1.0 }, a, light));
        // a floor below both cannot block; a ceiling between can
        let floor = Bounds::Plane { p: DVec3::new(0.0, -2.0, 0.0), n: DVec3::Y };
        assert!(!may_block(floor, a, light));
        let ceiling = Bounds::Plane { p: DVec3::new(0.0, 5.0, 0.0), n: DVec3::NEG_Y };
        assert!(may_block(ceiling, a, light));
        // directional light from above (travelling along −y, ω_i = +y): a floor cannot block, a
        // sphere above can
        let sun = ShadowSource::Direction(DVec3::Y);
        assert!(!may_block(floor, a, sun));
        assert!(may_block(Bounds::Sphere { c: DVec3::new(0.5, 100.0, 0.0), r: 1.0 }, a, sun));
        assert!(!may_block(Bounds::Sphere { c: DVec3::new(0.5, -100.0, 0.0), r: 1.0 }, a, sun));
        // for a floor A, a sphere above it can block; one below it cannot
        assert!(may_block(Bounds::Sphere { c: DVec3::new(0.0, 1.0, 0.0), r: 0.5 }, floor, light));
        assert!(!may_block(Bounds::Sphere { c: DVec3::new(0.0, -5.0, 0.0), r: 0.5 }, floor, light));
    }

    #[test]
    fn a_flat_shape_blocks_only_where_its_ball_and_its_plane_both_may() {
        // a 12 × 12 floor rectangle at y = −1 under a unit ball (its ball holds the ball)
        let m = DMat4::from_translation(DVec3::new(0.0, -1.0, 0.0))
            * DMat4::from_rotation_x(-std::f64::consts::FRAC_PI_2)
            * DMat4::from_scale(DVec3::splat(12.0));
        let floor = flat(&m, &RECTANGLE_CORNERS);
        let Bounds::Flat { n, r, .. } = floor else { panic!("{floor:?}") };
        assert!((n - DVec3::Y).length() < 1e-12 && r > 12.0, "{floor:?}");
        let ball = Bounds::Sphere { c: DVec3::ZERO, r: 1.0 };
        let above = ShadowSource::Point(DVec3::new(3.0, 8.0, 2.0));
        // its ball alone would say it may block the ball's shadow rays; its plane says not
        assert!(may_block(Bounds::Sphere { c: DVec3::ZERO, r: 17.0 }, ball, above));
        assert!(!may_block(floor, ball, above));
        // the ball still shadows the floor, and a light under the floor is blocked by it
        assert!(may_block(ball, floor, above));
        assert!(may_block(floor, ball, ShadowSource::Point(DVec3::new(0.0, -6.0, 0.0))));
        // a small rectangle far to the side, even between the plane's sides, cannot block
        let side = flat(&(DMat4::from_translation(DVec3::new(40.0, 4.0, 0.0))), &RECTANGLE_CORNERS);
        assert!(!may_block(side, ball, above));
    }
}
