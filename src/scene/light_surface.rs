//! A light with extent as direct lighting meets it (docs/architecture.md, "What a change
//! touches"): how it is sampled from a shading point, where a ray meets its surface, that
//! surface's pdf and facing, and the plan's words for it. The shapes themselves are
//! [`super::emitter`] (analytic) and [`super::mesh_emitter`] (triangles); an environment map's
//! sampling is `render::env_distribution`. A new light with extent is its [`LightKind`] in
//! `light.rs`, its arms here, and its readers.

use glam::DVec3;

use super::emitter::{ShapeHit, concentric_disk, orthonormal};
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
