//! A light with extent as direct lighting meets it (docs/architecture.md, "What a change
//! touches"): how it is sampled from a shading point, where a ray meets its surface, that
//! surface's pdf and facing, and the plan's words for it. The shapes themselves are
//! [`super::emitter`] (analytic) and [`super::mesh_emitter`] (triangles); an environment map's
//! sampling is `render::env_distribution`. A new light with extent is its [`LightKind`] in
//! `light.rs`, its arms here, and its readers.

use glam::DVec3;

use super::emitter::{EmitterShape, ShapeHit, concentric_disk, orthonormal};
use super::{Light, LightKind};
use crate::geometry::Ray;

/// A direction sampled toward a light.
#[derive(Clone, Copy, Debug)]
pub struct EmitterSample {
    /// Unit direction toward the light.
    pub wi: DVec3,
    /// Solid-angle pdf.
    pub pdf: f64,
    /// The point a shadow ray ends at (`None`: to infinity).
    pub target: Option<DVec3>,
    /// Distance (∞ for the environment).
    pub distance: f64,
}

impl Light {
    /// Sample this light from `p` with shading normal `n` (unit) and uniforms `u`; `None` when
    /// it does not emit toward `p` for this sample (and for lights sampled elsewhere: points,
    /// directions, environment maps).
    pub fn sample_from(&self, p: DVec3, n: DVec3, u: (f64, f64)) -> Option<EmitterSample> {
        let one_sided_back = |twosided: bool, sn: DVec3, wi: DVec3| !twosided && sn.dot(wi) >= 0.0;
        match self.kind {
            LightKind::Area { shape, twosided } => {
                let s = shape.sample(p, u)?;
                if one_sided_back(twosided, s.n, s.wi) {
                    return None;
                }
                Some(EmitterSample { wi: s.wi, pdf: s.pdf, target: Some(s.p), distance: s.distance })
            }
            LightKind::Mesh { twosided, .. } => {
                let s = self.mesh.as_ref()?.sample(p, u)?;
                if one_sided_back(twosided, s.n, s.wi) {
                    return None;
                }
                Some(EmitterSample { wi: s.wi, pdf: s.pdf, target: Some(s.p), distance: s.distance })
            }
            LightKind::Environment => {
                let (x, y) = concentric_disk(u);
                let z = (1.0 - x * x - y * y).max(0.0).sqrt();
                let (t1, t2) = orthonormal(n);
                let wi = t1 * x + t2 * y + n * z;
                (z > 0.0).then_some(EmitterSample {
                    wi,
                    pdf: z / std::f64::consts::PI,
                    target: None,
                    distance: f64::INFINITY,
                })
            }
            _ => None,
        }
    }

    /// Whether the light has a surface that rays meet and that blocks light (area, mesh).
    pub fn has_surface(&self) -> bool {
        matches!(self.kind, LightKind::Area { .. } | LightKind::Mesh { .. })
    }

    /// Where the ray `o + t·d` (`t_min < t < t_max`, f64) meets the light's surface (`None`
    /// for a light without one).
    #[inline]
    pub fn intersect_surface(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        match self.kind {
            LightKind::Area { shape, .. } => shape.intersect(o, d, t_min, t_max),
            LightKind::Mesh { .. } => self.mesh.as_ref()?.intersect(o, d, t_min, t_max),
            _ => None,
        }
    }

    /// Whether the light's surface lies on the shadow ray `ray` within its range.
    #[inline]
    pub fn surface_blocks(&self, ray: &Ray) -> bool {
        match self.kind {
            LightKind::Area { shape, .. } => shape
                .intersect(ray.o.as_dvec3(), ray.d.as_dvec3(), ray.t_min as f64, ray.t_max as f64)
                .is_some(),
            LightKind::Mesh { .. } => {
                self.mesh.as_ref().is_some_and(|m| m.occludes(ray.o, ray.d, ray.t_min, ray.t_max))
            }
            _ => false,
        }
    }

    /// [`Light::surface_blocks`] for a shadow ray aimed at a point sampled on this same light
    /// (the ray ends at `t = 1`): its own test could report a crossing through the rounding of
    /// the point and the ray to f32 alone (a false shadow near a tilted light far from the
    /// origin), so
    /// * a flat light (rectangle, disk) is never tested: a segment that ends on its plane meets
    ///   the plane nowhere else;
    /// * a mesh light is tested short of the end by that rounding, `8·2⁻²⁴·(|o|∞ + |o + d|∞)`
    ///   in world units (a few ulps of the coordinates: the f32 target, the f32 direction and
    ///   the watertight test's own rounding), since the sampled triangle and its coplanar
    ///   neighbours round alike;
    /// * a sphere light is tested as any other.
    #[inline]
    pub fn surface_blocks_own_sample(&self, ray: &Ray) -> bool {
        match self.kind {
            LightKind::Area { shape: EmitterShape::Rectangle { .. } | EmitterShape::Disk { .. }, .. } => {
                false
            }
            LightKind::Mesh { .. } => {
                let end = ray.o + ray.d;
                let slack = 8.0 * f32::EPSILON / 2.0 * (ray.o.abs().max_element() + end.abs().max_element());
                let t_max = ray.t_max.min(1.0 - slack / ray.d.length());
                self.mesh.as_ref().is_some_and(|m| m.occludes(ray.o, ray.d, ray.t_min, t_max))
            }
            _ => self.surface_blocks(ray),
        }
    }

    /// The light-sampling solid-angle pdf, at `p`, of the direction `wi` that met the light's
    /// surface at `hit` (0 for a light without one).
    #[inline]
    pub fn surface_pdf(&self, p: DVec3, wi: DVec3, hit: &ShapeHit) -> f64 {
        match self.kind {
            LightKind::Area { shape, .. } => shape.pdf(p, wi, hit),
            LightKind::Mesh { .. } => self.mesh.as_ref().map_or(0.0, |m| m.pdf(p, wi, hit)),
            _ => 0.0,
        }
    }

    /// Whether the surface emits toward the ray that met it at `h` travelling along `d`.
    #[inline]
    pub fn emits_toward(&self, h: &ShapeHit, d: DVec3) -> bool {
        match self.kind {
            LightKind::Area { twosided, .. } | LightKind::Mesh { twosided, .. } => {
                twosided || h.n.dot(d) < 0.0
            }
            _ => false,
        }
    }

    /// The plan's words for a light direct lighting samples: what it is and its strategy with
    /// its pdf (`None` for lights without extent; an environment map is described by the plan's
    /// `env_plan`, which knows its precomputed tables).
    pub fn sampling_text(&self) -> Option<(String, String)> {
        let sides = |twosided: bool| if twosided { "two-sided" } else { "one-sided" };
        match self.kind {
            LightKind::Area { shape, twosided } => {
                Some((format!("area {}, {}", shape.name(), sides(twosided)), shape.strategy().to_string()))
            }
            LightKind::Mesh { twosided, .. } => Some((
                format!(
                    "area mesh `{}`, {}",
                    self.mesh.as_ref().map_or("", |m| m.name.as_str()),
                    sides(twosided)
                ),
                self.mesh.as_ref().map_or_else(String::new, |m| m.strategy()),
            )),
            LightKind::Environment => Some((
                "constant environment".to_string(),
                "cosine lobe about the shading normal, pdf cosθ/π".to_string(),
            )),
            _ => None,
        }
    }
}

/// The constant environment's light-sampling pdf ([`Light::sample_from`]'s cosine lobe) of `wi` at shading normal `n`.
#[inline]
pub fn environment_pdf(n: DVec3, wi: DVec3) -> f64 {
    n.dot(wi).max(0.0) / std::f64::consts::PI
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use crate::geometry::spawn_ray_to;

    /// A tilted rectangle light 3 km from the origin, 0.3 m above a floor: shadow rays from the
    /// floor toward points sampled on it. Rounded to f32 (an ulp is 2.4·10⁻⁴ m there), the
    /// light's own surface test reports some of them crossing it before their end, a false
    /// shadow; a flat light's test of its own samples never does. A sphere light's own test is
    /// the ordinary one (and a ray to its far side crosses it).
    #[test]
    fn a_flat_light_does_not_shadow_its_own_samples() {
        let toml = r#"
[camera]
position = [3000.0, 3.0, 3003.0]
look_at = [3000.0, 0.0, 3000.0]
fov = 40
resolution = [8, 8]

[[lights]]
type = "area"
shape = "rectangle"
spectrum = "D65"
luminous_scale = 5.0
transform = [
    { rotate = { axis = [1, 0, 0], angle = 135 } },
    { translate = [3000.0, 0.3, 3000.0] },
]

[[lights]]
type = "area"
shape = "sphere"
center = [3000.0, 1.0, 2990.0]
radius = 0.5
spectrum = "D65"
luminous_scale = 1.0

[materials.floor]
model = "lambert"
albedo = "400:0.5, 700:0.5"

[[objects]]
shape = "plane"
material = "floor"
"#;
        let scene = crate::scene::toml_format::parse("far.toml", toml, std::path::Path::new(".")).unwrap();
        let (rect, sphere) = (&scene.lights[0], &scene.lights[1]);
        let (mut rays, mut false_shadows) = (0, 0);
        for i in 0..60 {
            for j in 0..40 {
                let p = glam::DVec3::new(2998.5 + 0.05 * i as f64, 0.0, 2999.0 + 0.05 * j as f64);
                for k in 0..4 {
                    let u = ((k as f64 + 0.5) / 4.0, ((k * 7 + i + j) % 4) as f64 / 4.0 + 0.1);
                    for light in [rect, sphere] {
                        let Some(es) = light.sample_from(p, glam::DVec3::Y, u) else { continue };
                        let to = es.target.unwrap().as_vec3();
                        let ray = spawn_ray_to(p.as_vec3(), Vec3::ZERO, Vec3::Y, to);
                        if std::ptr::eq(light, rect) {
                            rays += 1;
                            false_shadows += light.surface_blocks(&ray) as u32;
                            assert!(!light.surface_blocks_own_sample(&ray), "{ray:?}");
                        } else {
                            assert_eq!(light.surface_blocks_own_sample(&ray), light.surface_blocks(&ray));
                        }
                    }
                }
            }
        }
        assert!(
            rays > 1000 && false_shadows > 0,
            "{false_shadows} of {rays} rays: the case shows no rounding"
        );
        // a ray to the far side of the sphere light crosses its near side: blocked, own or not
        let (c, p) = (glam::DVec3::new(3000.0, 1.0, 2990.0), glam::DVec3::new(3000.0, 0.0, 3000.0));
        let far = (c + (c - p).normalize() * 0.45).as_vec3();
        let ray = spawn_ray_to(p.as_vec3(), Vec3::ZERO, Vec3::Y, far);
        assert!(sphere.surface_blocks(&ray) && sphere.surface_blocks_own_sample(&ray));
    }
}
