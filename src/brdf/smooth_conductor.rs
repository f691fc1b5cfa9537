//! A smooth conductor: a perfect mirror whose reflectance is the exact conductor Fresnel of the
//! metal's measured n(λ), k(λ) (Mitsuba 3's `conductor` plugin).
//!
//! ```text
//! f_r(ω_i, ω_o, λ) = R(cosθ_i; n(λ), k(λ)) · δ(ω_o − mirror(ω_i)) / cosθ_i
//! ```
//!
//! with R the unpolarised Fresnel reflectance of [`super::conductor`] (Born & Wolf, *Principles
//! of Optics*, §14.2). The lobe is a Dirac delta: it has no finite value, so `eval` is 0 for
//! every pair of directions and the model declares **no terms**; the lobe is declared as
//! [`Brdf::specular_delta`], the spectral function R(cosθ_i, λ), which the plan names. Under
//! point and directional lights (deltas in direction) a delta lobe is never seen: the surface is
//! black, as in Mitsuba; a light with a size would show the mirror image.
//!
//! Terms: none (the delta lobe is not a term). Reciprocal; its finite part has albedo 0.

use std::sync::Arc;

use glam::Vec3;

use super::conductor::ConductorFresnel;
use super::{Brdf, MetalUse, ModelInfo, ParamSpec, Params, ScalarSpectral, Term, TermWeight};
use crate::error::InputError;
use crate::spectrum::ComplexIor;

/// The model's registry entry: id, parameters, citation.
pub const INFO: ModelInfo = ModelInfo {
    id: "smooth-conductor",
    name: "Smooth conductor (mirror)",
    citation: "M. Born & E. Wolf, Principles of Optics, 7th ed., §14.2 (1999); Mitsuba 3 `conductor` plugin",
    summary: "a perfect mirror with the exact conductor Fresnel of measured n, k: a delta lobe only",
    params: &[ParamSpec::metal(
        "metal",
        "Cu",
        MetalUse::ALWAYS,
        "conductor n(λ) + ik(λ) by metal id (Cu, Cu:mitsuba, Ni, Au, ...) or file",
    )],
    build,
};

fn build(p: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    let ior = p.metal("metal").ok_or_else(|| {
        InputError::msg("`smooth-conductor` needs a metal: `metal = ID` (default Cu)").with_hint(
            "metal parameters are resolved by prism::brdf::metal_params::instantiate with the scene's metal library",
        )
    })?;
    Ok(Arc::new(SmoothConductor::new(ior)))
}

/// A perfect conductor mirror.
#[derive(Debug)]
pub struct SmoothConductor {
    fresnel: Arc<ConductorFresnel>,
}

impl SmoothConductor {
    /// A perfectly smooth conductor of index `ior`.
    pub fn new(ior: Arc<ComplexIor>) -> Self {
        SmoothConductor { fresnel: Arc::new(ConductorFresnel::new(ior)) }
    }
}

impl Brdf for SmoothConductor {
    fn id(&self) -> &'static str {
        "smooth-conductor"
    }

    fn eval_lanes(&self, _wi: Vec3, _wo: Vec3, _lambda: &[f32], out: &mut [f32]) {
        out.fill(0.0); // a delta lobe has no finite value
    }

    fn terms(&self) -> &[Term] {
        &[]
    }

    fn term_weights(&self, _wi: Vec3, _wo: Vec3, _out: &mut [TermWeight]) {}

    fn claims_energy_conservation(&self) -> bool {
        true
    }

    fn is_reciprocal(&self) -> bool {
        true
    }

    fn specular_delta(&self) -> Option<Arc<dyn ScalarSpectral>> {
        Some(self.fresnel.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::conductor::conductor_f64;
    use crate::brdf::direction_deg;
    use crate::spectrum::metals::Library;

    #[test]
    fn black_everywhere_and_a_conductor_fresnel_delta() {
        let cu = Library::new().metal("Cu").unwrap();
        let b: Arc<dyn Brdf> = Arc::new(SmoothConductor::new(cu.clone()));
        let wi = direction_deg(30.0, 0.0);
        assert_eq!(b.eval_one(wi, crate::brdf::reflect(wi), 600.0), 0.0);
        assert!(b.terms().is_empty());
        let d = b.specular_delta().unwrap();
        for (c, l) in [(1.0, 450.0), (0.5, 600.0), (0.01, 700.0)] {
            let want = conductor_f64(c, cu.n.eval(l), cu.k.eval(l));
            assert_eq!(d.eval(c, l), want);
        }
        assert!(d.describe().contains("conductor-fresnel(Cu)"), "{}", d.describe());
    }
}
