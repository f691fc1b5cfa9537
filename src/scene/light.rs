//! Lights and their units (conventions §2).
//!
//! Every light is `scale × S_norm(λ)` where `S_norm` is the light's spectrum *shape* normalised
//! to unit luminance (`Σ S ȳ / Σ ȳ = 1`, CIE 1931 ȳ, 1 nm, 360–830). Lights with the same shape
//! share every precomputed table (the plan deduplicates by [`LightShape::key`]).
//!
//! Point light, exactly one of:
//! * `intensity_scale = s`: `I(λ) = s·S(λ)` [W sr⁻¹ nm⁻¹] (Mitsuba's `intensity`);
//! * `power_w = Φ`: `I(λ) = Φ·S(λ) / (4π ∫₃₆₀⁸³⁰ S dλ)` (the lecture's isotropic point light;
//!   `∫` is the trapezoidal rule on the 1 nm grid, exact for spectra linear between whole nm);
//! * `luminous_scale = s`: `I(λ) = s·S_norm(λ)` (Mitsuba `d65`, pbrt).
//!
//! Directional light (spectral irradiance at normal incidence [W m⁻² nm⁻¹]):
//! `irradiance_scale = s`: `E(λ) = s·S(λ)`, or `luminous_scale = s`: `E(λ) = s·S_norm(λ)`.
//!
//! A point light may carry a radius `radius_m` (metres of the scene, ≥ 0, default 0) used for
//! one thing only: the mirror delta lobe of a material ([`crate::brdf::Brdf::specular_delta`])
//! sees the light as a uniformly emitting sphere of that radius, whose radiance is
//! `L(λ) = I(λ)/(π r²)` from any distance (intensity `I = L π r²`, no 1/d²). Every other term
//! still treats the light as a point (`docs/htsg.md`, "The specular spike").
//!
//! Area light on a sphere, disk, rectangle or triangle mesh (`radiance_scale = s`:
//! `L(λ) = s·S(λ)` [W m⁻² sr⁻¹ nm⁻¹], Mitsuba's `area`
//! `radiance`; `power_w = Φ`: `L(λ) = Φ·S(λ)/(π A ∫S dλ)` per emitting side of area A;
//! `luminous_scale`) and constant environment (`radiance_scale`, `luminous_scale`): conventions
//! §2. They are sampled per pixel sample with MIS (`render::direct`), not through
//! [`Light::sample`].
//!
//! Irradiance at a surface point: `E(λ) = I(λ) cosθ_i f_att(d)`, `f_att` one of
//! `inverse-square` 1/d² (default), `quadratic` 1/(a + b d + c d²) (no min(1, ·) clamp unless
//! `clamp = true`), `none` 1.

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use glam::DVec3;

use super::emitter::EmitterShape;
use crate::colour::Observer;
use crate::error::InputError;
use crate::spectrum::{LAMBDA_MIN, N_1NM, Spectrum};

/// Distance fall-off of a point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attenuation {
    /// 1/d² (physical; the default).
    InverseSquare,
    /// 1/(a + b·d + c·d²), optionally clamped to ≤ 1.
    Quadratic {
        /// Constant term.
        a: f64,
        /// Linear term (per metre).
        b: f64,
        /// Quadratic term (per square metre).
        c: f64,
        /// Clamp the factor to ≤ 1.
        clamp: bool,
    },
    /// 1 (no fall-off).
    None,
}

impl Attenuation {
    /// f_att(d).
    #[inline]
    pub fn factor(&self, d: f64) -> f64 {
        match *self {
            Attenuation::InverseSquare => 1.0 / (d * d),
            Attenuation::Quadratic { a, b, c, clamp } => {
                let f = 1.0 / (a + b * d + c * d * d);
                if clamp { f.min(1.0) } else { f }
            }
            Attenuation::None => 1.0,
        }
    }

    /// Validate the quadratic coefficients: non-negative, not all zero.
    pub fn quadratic(a: f64, b: f64, c: f64, clamp: bool) -> Result<Self, InputError> {
        if !(a >= 0.0 && b >= 0.0 && c >= 0.0 && a.is_finite() && b.is_finite() && c.is_finite()) {
            return Err(InputError::msg(format!(
                "quadratic attenuation [{a}, {b}, {c}] needs finite a, b, c ≥ 0"
            )));
        }
        if a + b + c == 0.0 {
            return Err(InputError::msg("quadratic attenuation [0, 0, 0] divides by zero")
                .with_hint("use a > 0 (e.g. [1, 0, 0.1])"));
        }
        Ok(Attenuation::Quadratic { a, b, c, clamp })
    }

    /// The fall-off as scenes write it (`inverse-square`, `quadratic [a, b, c]`, `none`).
    pub fn describe(&self) -> String {
        match self {
            Attenuation::InverseSquare => "inverse-square".into(),
            Attenuation::Quadratic { a, b, c, clamp } => {
                format!("quadratic({a}, {b}, {c}{})", if *clamp { ", clamp" } else { "" })
            }
            Attenuation::None => "none".into(),
        }
    }
}

/// A light's spectrum shape, normalised to unit luminance.
#[derive(Clone, Debug)]
pub struct LightShape {
    /// How the user named it (`D65`, `blackbody:3000`, a file, …).
    pub name: String,
    /// `S_norm(λ)`, luminance 1.
    pub spectrum: Spectrum,
    /// Identity of the shape: a hash of `S_norm` on the 1 nm grid (equal shapes, equal keys).
    pub key: u64,
    /// The 471 values of `S_norm` at 360..=830 nm (what every 1 nm table uses).
    pub values_1nm: Vec<f64>,
}

/// Luminance of S: Σ S ȳ / Σ ȳ on the 1 nm grid (CIE 1931 ȳ, photometric).
pub fn luminance(s: &Spectrum) -> f64 {
    let cmf = Observer::Cie1931_2.cmf();
    let mut acc = 0.0;
    for (i, c) in cmf.xyz.iter().enumerate() {
        acc += s.eval(LAMBDA_MIN + i as f64) * c.y;
    }
    acc / cmf.y_sum
}

/// ∫₃₆₀⁸³⁰ S dλ by the trapezoidal rule on the 1 nm grid.
pub fn integral_360_830(s: &Spectrum) -> f64 {
    let v: Vec<f64> = (0..N_1NM).map(|i| s.eval(LAMBDA_MIN + i as f64)).collect();
    v.iter().sum::<f64>() - 0.5 * (v[0] + v[N_1NM - 1])
}

impl LightShape {
    /// Normalise `s` to unit luminance; returns the shape and the luminance of `s`.
    pub fn new(name: impl Into<String>, s: &Spectrum) -> Result<(Arc<LightShape>, f64), InputError> {
        let name = name.into();
        if s.min_visible() < 0.0 {
            return Err(InputError::msg(format!(
                "light spectrum `{name}` is negative somewhere in 360–830 nm"
            )));
        }
        let y = luminance(s);
        if !(y > 0.0) || !y.is_finite() {
            return Err(InputError::msg(format!(
                "light spectrum `{name}` has zero luminance over 360–830 nm"
            ))
            .with_hint("a light needs some power where ȳ > 0"));
        }
        let spectrum = s.scaled(1.0 / y);
        let values_1nm: Vec<f64> = (0..N_1NM).map(|i| spectrum.eval(LAMBDA_MIN + i as f64)).collect();
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for v in &values_1nm {
            v.to_bits().hash(&mut h);
        }
        Ok((Arc::new(LightShape { name, spectrum, key: h.finish(), values_1nm }), y))
    }
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Isotropic point light (invisible to the camera).
    Point {
        /// World-space position.
        position: DVec3,
    },
    /// Parallel light travelling along unit `direction` (Mitsuba's convention).
    Directional {
        /// Unit direction of travel.
        direction: DVec3,
    },
    /// An area light: uniform radiance `scale × S_norm(λ)` leaving `shape` along its normal
    /// (both sides when `twosided`); seen by camera rays ([`super::emitter`]).
    Area {
        /// The emitting surface.
        shape: EmitterShape,
        /// Whether both sides emit.
        twosided: bool,
    },
    /// A constant environment: radiance `scale × S_norm(λ)` from every direction (Mitsuba's
    /// `constant`); seen by camera rays that miss the scene.
    Environment,
    /// A triangle mesh that emits uniform radiance `scale × S_norm(λ)` along its face normals
    /// (both sides when `twosided`); its triangles are the field `Light::mesh`
    /// ([`super::mesh_emitter`]).
    Mesh {
        /// Whether both sides emit.
        twosided: bool,
        /// Total area of the triangles (one side) [scene units²], for `power_w`.
        area: f64,
    },
    /// An environment map: radiance `scale × S_norm(λ) × S̄(λ, ω) f̄(ω)` from the lat-long
    /// image in [`Light::envmap`] (Mitsuba's `envmap`, [`super::envmap`]); seen by camera rays
    /// that miss the scene.
    EnvMap,
}

impl LightKind {
    /// Whether the light has extent (area or environment): sampled per pixel sample with MIS
    /// (`render::direct`) rather than evaluated once like a point or directional light.
    pub fn is_sampled(&self) -> bool {
        matches!(
            self,
            LightKind::Area { .. } | LightKind::Environment | LightKind::Mesh { .. } | LightKind::EnvMap
        )
    }
}

/// Where the shadow rays toward a light end, for the plan's skip rule (`plan::shadows`): the
/// part of that rule that depends on the kind of light ([`Light::shadow_source`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowSource {
    /// A point light: every shadow ray ends at this point (a segment [p, L]).
    Point(DVec3),
    /// A light at infinity in one direction: shadow rays leave along this unit ω_i (toward
    /// the light) to infinity.
    Direction(DVec3),
    /// An area or mesh light: its surface lies in the sphere of `center` and `radius`. Shadow
    /// rays toward it are always traced; its surface may block other lights' shadow rays
    /// (`render::emitter_hits`).
    Extent {
        /// Centre of the bounding sphere.
        center: DVec3,
        /// Radius of the bounding sphere.
        radius: f64,
    },
    /// Light from every direction (environments; a mesh light without its triangles): shadow
    /// rays are always traced.
    Everywhere,
}

/// How the user gave a light's strength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightUnit {
    /// `intensity_scale = s`: I(λ) = s·S(λ), taken as given.
    IntensityScale(f64),
    /// `power_w = Φ`: I(λ) = Φ·S(λ) / (4π ∫S dλ).
    PowerW(f64),
    /// `luminous_scale = s`: S normalised to unit luminance, times s.
    LuminousScale(f64),
    /// `irradiance_scale = s` (directional): E⊥(λ) = s·S(λ).
    IrradianceScale(f64),
    /// Area and environment lights: `L(λ) = s·S(λ)` [W m⁻² sr⁻¹ nm⁻¹] (Mitsuba's `radiance`).
    RadianceScale(f64),
}

impl LightUnit {
    /// The number the user gave.
    fn value(self) -> f64 {
        match self {
            LightUnit::IntensityScale(v)
            | LightUnit::PowerW(v)
            | LightUnit::LuminousScale(v)
            | LightUnit::IrradianceScale(v)
            | LightUnit::RadianceScale(v) => v,
        }
    }

    /// Whether a light of `kind` takes this unit (an error naming the units it takes).
    fn check_for(self, kind: LightKind) -> Result<(), InputError> {
        match (kind, self) {
            (
                LightKind::Directional { .. },
                LightUnit::IntensityScale(_) | LightUnit::PowerW(_) | LightUnit::RadianceScale(_),
            ) => Err(InputError::msg("a directional light takes `irradiance_scale` or `luminous_scale`")),
            (LightKind::Point { .. }, LightUnit::IrradianceScale(_) | LightUnit::RadianceScale(_)) => {
                Err(InputError::msg("a point light takes `intensity_scale`, `power_w` or `luminous_scale`"))
            }
            (
                LightKind::Area { .. } | LightKind::Mesh { .. },
                LightUnit::IntensityScale(_) | LightUnit::IrradianceScale(_),
            ) => Err(InputError::msg("an area light takes `radiance_scale`, `power_w` or `luminous_scale`")),
            (
                LightKind::Environment | LightKind::EnvMap,
                LightUnit::IntensityScale(_) | LightUnit::IrradianceScale(_) | LightUnit::PowerW(_),
            ) => Err(InputError::msg("an environment light takes `radiance_scale` or `luminous_scale`")),
            _ => Ok(()),
        }
    }

    /// The factor on the unit-luminance shape S_norm that this unit gives a light of `kind`
    /// whose `spectrum` has luminance `y`.
    fn scale(self, kind: LightKind, spectrum: &Spectrum, y: f64) -> f64 {
        match self {
            LightUnit::IntensityScale(s) | LightUnit::IrradianceScale(s) | LightUnit::RadianceScale(s) => {
                s * y
            }
            LightUnit::LuminousScale(s) => s,
            LightUnit::PowerW(phi) => {
                let integral = integral_360_830(spectrum);
                match kind {
                    // Φ = π A ∫L dλ per emitting side (a Lambertian emitter's exitance is π L)
                    LightKind::Area { shape, twosided } => {
                        let sides = if twosided { 2.0 } else { 1.0 };
                        phi * y / (sides * std::f64::consts::PI * shape.area() * integral)
                    }
                    LightKind::Mesh { twosided, area } => {
                        let sides = if twosided { 2.0 } else { 1.0 };
                        phi * y / (sides * std::f64::consts::PI * area * integral)
                    }
                    _ => phi * y / (4.0 * std::f64::consts::PI * integral),
                }
            }
        }
    }
}

/// A light: `scale × shape.spectrum(λ)` is I(λ) (point) or E⊥(λ) (directional).
#[derive(Clone, Debug)]
pub struct Light {
    /// Where the light is.
    pub kind: LightKind,
    /// The normalised spectrum shape S(λ) (shared between lights of equal shape).
    pub shape: Arc<LightShape>,
    /// The factor on the shape: I(λ) = scale·S(λ) or E⊥(λ) = scale·S(λ).
    pub scale: f64,
    /// The fall-off with distance (point lights).
    pub attenuation: Attenuation,
    /// Radius \[m\] of the sphere the mirror delta lobe sees (point lights; 0: a point).
    pub radius_m: f64,
    /// The triangles of a [`LightKind::Mesh`] light (`None` for every other kind).
    pub mesh: Option<Arc<super::mesh_emitter::MeshEmitter>>,
    /// The image of an environment map ([`LightKind::EnvMap`]; `None` for every other light).
    pub envmap: Option<Arc<super::envmap::EnvMap>>,
}

impl Light {
    /// A light from a spectrum and a unit rule.
    pub fn new(
        kind: LightKind,
        name: &str,
        spectrum: &Spectrum,
        unit: LightUnit,
        attenuation: Attenuation,
    ) -> Result<Light, InputError> {
        let value = unit.value();
        if !(value >= 0.0) || !value.is_finite() {
            return Err(InputError::msg(format!("light strength {value} must be finite and ≥ 0")));
        }
        unit.check_for(kind)?;
        if let LightKind::Directional { direction } = kind
            && !(direction.length() > 0.0 && direction.is_finite())
        {
            return Err(InputError::msg("a directional light needs a non-zero finite `direction`"));
        }
        let (shape, y) = LightShape::new(name, spectrum)?;
        let scale = unit.scale(kind, spectrum, y);
        if !scale.is_finite() {
            return Err(InputError::msg(format!(
                "light strength {value:e} overflows with this spectrum (its scale is {scale:e}); lower it"
            )));
        }
        let kind = match kind {
            LightKind::Directional { direction } => {
                LightKind::Directional { direction: direction.normalize() }
            }
            k => k,
        };
        Ok(Light { kind, shape, scale, attenuation, radius_m: 0.0, mesh: None, envmap: None })
    }

    /// An environment map light: the texels' spectra `f·S(λ)` times the white point `spectrum`
    /// and `map.scale`, i.e. `L(λ, ω) = scale × S_norm(λ) × S̄(λ, ω) f̄(ω)` ([`super::envmap`]).
    /// `normalise`: the white point is scaled to unit luminance first (TOML scenes:
    /// `scale = map.scale`); otherwise it is taken as given (Mitsuba's D65 over 98.997:
    /// `scale = map.scale × luminance(spectrum)`).
    pub fn envmap(
        name: &str,
        spectrum: &Spectrum,
        map: super::envmap::EnvMap,
        normalise: bool,
    ) -> Result<Light, InputError> {
        let unit =
            if normalise { LightUnit::LuminousScale(map.scale) } else { LightUnit::RadianceScale(map.scale) };
        let l = Light::new(LightKind::EnvMap, name, spectrum, unit, Attenuation::InverseSquare)?;
        Ok(Light { envmap: Some(Arc::new(map)), ..l })
    }

    /// The light with radius `r` \[m\] for the mirror delta lobe: finite and ≥ 0, point lights
    /// only.
    pub fn with_radius(self, r: f64) -> Result<Light, InputError> {
        if !(r >= 0.0 && r.is_finite()) {
            return Err(InputError::msg(format!("`radius_m` is {r}; it must be finite and ≥ 0 (metres)")));
        }
        if r > 0.0 && !matches!(self.kind, LightKind::Point { .. }) {
            return Err(InputError::msg("`radius_m` is for point lights"));
        }
        Ok(Light { radius_m: r, ..self })
    }

    /// The radius the mirror delta lobe sees: `Some(r)` for a point light with r > 0, `None`
    /// where the spike is delta × delta (radius 0, directional lights).
    #[inline]
    pub fn spike_radius(&self) -> Option<f64> {
        match self.kind {
            LightKind::Point { .. } if self.radius_m > 0.0 => Some(self.radius_m),
            _ => None,
        }
    }

    /// Where shadow rays toward this light end ([`ShadowSource`]).
    pub fn shadow_source(&self) -> ShadowSource {
        let extent = |(center, radius): (DVec3, f64)| ShadowSource::Extent { center, radius };
        match self.kind {
            LightKind::Point { position } => ShadowSource::Point(position),
            LightKind::Directional { direction } => ShadowSource::Direction(-direction),
            LightKind::Area { shape, .. } => extent(shape.bounds()),
            LightKind::Mesh { .. } => {
                self.mesh.as_ref().map_or(ShadowSource::Everywhere, |m| extent(m.bounds()))
            }
            LightKind::Environment | LightKind::EnvMap => ShadowSource::Everywhere,
        }
    }

    /// I(λ) (point) or E⊥(λ) (directional) at one wavelength, f64.
    pub fn spectral_value(&self, lambda: f64) -> f64 {
        self.scale * self.shape.spectrum.eval(lambda)
    }

    /// What the light delivers at `p` (pbrt-v4's `Light::SampleLi`): the direction toward it,
    /// its distance, the λ-independent irradiance scale at normal incidence `scale × f_att(d)`
    /// (× the shape S(λ) = E⊥(λ)) and the point a shadow ray aims at.
    pub fn sample(&self, p: DVec3) -> LightSample {
        match self.kind {
            LightKind::Point { position } => {
                let v = position - p;
                let d = v.length();
                if !(d > 0.0) {
                    // the light sits on the shading point (within the f64 resolution of the
                    // positions): no direction, and its 1/d² has no value; it contributes 0
                    crate::brdf::guard::fired();
                    return LightSample { wi: DVec3::Z, distance: 0.0, value: 0.0, p_light: Some(position) };
                }
                LightSample {
                    wi: v / d,
                    distance: d,
                    value: self.scale * self.attenuation.factor(d),
                    p_light: Some(position),
                }
            }
            LightKind::Directional { direction } => {
                LightSample { wi: -direction, distance: f64::INFINITY, value: self.scale, p_light: None }
            }
            // lights with extent are sampled with MIS (`render::direct`); as a delta they give 0
            LightKind::Area { .. } | LightKind::Environment | LightKind::Mesh { .. } | LightKind::EnvMap => {
                LightSample { wi: DVec3::Z, distance: f64::INFINITY, value: 0.0, p_light: None }
            }
        }
    }
}

/// What a light delivers to one point (pbrt-v4's `LightLiSample`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the point toward the light.
    pub wi: DVec3,
    /// Distance to the light (∞ for a light at infinity).
    pub distance: f64,
    /// λ-independent irradiance scale at normal incidence, `scale × f_att(d)`.
    pub value: f64,
    /// The point on the light a shadow ray ends at; `None`: along `wi` to infinity.
    pub p_light: Option<DVec3>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::data::illuminant_spectrum;

    #[test]
    fn units_give_the_stated_intensity() {
        let d65 = illuminant_spectrum("D65").unwrap();
        let p = LightKind::Point { position: DVec3::ZERO };
        let a = Attenuation::InverseSquare;
        let l = Light::new(p, "D65", &d65, LightUnit::IntensityScale(2.0), a).unwrap();
        assert!((l.spectral_value(555.0) - 2.0 * d65.eval(555.0)).abs() < 1e-9);
        let l = Light::new(p, "D65", &d65, LightUnit::LuminousScale(3.0), a).unwrap();
        assert!((luminance(&l.shape.spectrum.scaled(l.scale)) - 3.0).abs() < 1e-12);
        let l = Light::new(p, "D65", &d65, LightUnit::PowerW(100.0), a).unwrap();
        let total = 4.0 * std::f64::consts::PI * integral_360_830(&l.shape.spectrum.scaled(l.scale));
        assert!((total - 100.0).abs() < 1e-9, "{total}");
    }

    #[test]
    fn same_shape_same_key() {
        let d65 = illuminant_spectrum("D65").unwrap();
        let (a, _) = LightShape::new("a", &d65).unwrap();
        let (b, _) = LightShape::new("b", &d65.scaled(7.0)).unwrap();
        assert_eq!(a.key, b.key);
        let (c, _) = LightShape::new("c", &illuminant_spectrum("A").unwrap()).unwrap();
        assert_ne!(a.key, c.key);
    }

    #[test]
    fn attenuation_modes() {
        assert_eq!(Attenuation::InverseSquare.factor(2.0), 0.25);
        assert_eq!(Attenuation::None.factor(2.0), 1.0);
        let q = Attenuation::quadratic(1.0, 0.5, 0.25, false).unwrap();
        assert_eq!(q.factor(2.0), 1.0 / 3.0);
        let q = Attenuation::quadratic(0.1, 0.0, 0.0, true).unwrap();
        assert_eq!(q.factor(5.0), 1.0);
        assert!(Attenuation::quadratic(0.0, 0.0, 0.0, false).is_err());
        assert!(Attenuation::quadratic(-1.0, 0.0, 1.0, false).is_err());
    }

    #[test]
    fn a_light_on_the_shading_point_gives_nothing_not_nan() {
        let e = Spectrum::Constant(1.0);
        let p = DVec3::new(1e9, -1e9, 5e8);
        // 1e-9 m away is below the f64 resolution of coordinates near 1e9: the same point
        let at = LightKind::Point { position: p + DVec3::new(0.0, 0.0, 1e-9) };
        let l = Light::new(at, "e", &e, LightUnit::IntensityScale(1.0), Attenuation::InverseSquare).unwrap();
        let s = l.sample(p);
        assert!(s.wi.is_finite() && s.value == 0.0, "{s:?}");
        // an overflowing strength is refused, not carried as an infinite scale
        let pl = LightKind::Point { position: DVec3::ZERO };
        let bright = Spectrum::Constant(100.0);
        let err =
            Light::new(pl, "e", &bright, LightUnit::IntensityScale(1e308), Attenuation::None).unwrap_err();
        assert!(err.to_string().contains("overflows"), "{err}");
    }

    #[test]
    fn shadow_sources() {
        let e = Spectrum::Constant(1.0);
        let light = |kind, unit| Light::new(kind, "e", &e, unit, Attenuation::None).unwrap();
        let q = DVec3::new(1.0, 2.0, 3.0);
        let p = light(LightKind::Point { position: q }, LightUnit::IntensityScale(1.0));
        assert_eq!(p.shadow_source(), ShadowSource::Point(q));
        let d =
            light(LightKind::Directional { direction: DVec3::NEG_Y * 2.0 }, LightUnit::IrradianceScale(1.0));
        assert_eq!(d.shadow_source(), ShadowSource::Direction(DVec3::Y));
        let shape = EmitterShape::Sphere { center: q, radius: 0.5 };
        let a = light(LightKind::Area { shape, twosided: false }, LightUnit::RadianceScale(1.0));
        assert_eq!(a.shadow_source(), ShadowSource::Extent { center: q, radius: 0.5 });
        let env = light(LightKind::Environment, LightUnit::RadianceScale(1.0));
        assert_eq!(env.shadow_source(), ShadowSource::Everywhere);
    }

    #[test]
    fn bad_lights() {
        let z = Spectrum::Constant(0.0);
        let p = LightKind::Point { position: DVec3::ZERO };
        assert!(Light::new(p, "z", &z, LightUnit::IntensityScale(1.0), Attenuation::None).is_err());
        let e = Spectrum::Constant(1.0);
        assert!(Light::new(p, "e", &e, LightUnit::IntensityScale(-1.0), Attenuation::None).is_err());
        let d = LightKind::Directional { direction: DVec3::NEG_Y };
        for unit in [LightUnit::IntensityScale(1.0), LightUnit::PowerW(1.0), LightUnit::RadianceScale(1.0)] {
            let err = Light::new(d, "e", &e, unit, Attenuation::None).unwrap_err();
            assert_eq!(
                err.to_string(),
                "a directional light takes `irradiance_scale` or `luminous_scale`",
                "{unit:?}"
            );
        }
        let pl = Light::new(p, "e", &e, LightUnit::IntensityScale(1.0), Attenuation::None).unwrap();
        for r in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(pl.clone().with_radius(r).is_err(), "{r}");
        }
        assert_eq!(pl.clone().spike_radius(), None);
        assert_eq!(pl.with_radius(0.25).unwrap().spike_radius(), Some(0.25));
        let dl = Light::new(d, "e", &e, LightUnit::IrradianceScale(1.0), Attenuation::None).unwrap();
        assert!(dl.clone().with_radius(0.1).is_err());
        assert_eq!(dl.with_radius(0.0).unwrap().spike_radius(), None);
    }
}
