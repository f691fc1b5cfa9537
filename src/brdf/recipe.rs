//! A material's recipe: a registered model and its parameters, plain data, as a scene reader
//! leaves it. Instances are created from it where they are used ([`Recipe::create`]), as pbrt-v4
//! separates a material's parameter dictionary from `Material::Create`, and an RGB renderer's
//! reduced instance is the same recipe with its spectra mapped ([`Recipe::map_spectra`]).

use std::sync::Arc;

use super::Brdf;
use super::registry::{ModelInfo, ParamKind, ParamValue, Params};
use crate::error::{InputError, Location};
use crate::spectrum::{ComplexIor, Spectrum};

/// A model id and its parameters as given (metals resolved), with where they were given.
#[derive(Clone, Debug)]
pub struct Recipe {
    /// The registry row.
    pub model: &'static ModelInfo,
    /// The parameters as given, in the order given (defaults are not filled in).
    pub params: Vec<(String, ParamValue)>,
    /// Where the material was declared: an error creating it names this place.
    pub origin: Location,
}

/// What a spectral parameter is, for [`Recipe::map_spectra`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumRole<'a> {
    /// The parameter's name.
    pub name: &'a str,
    /// Its registry range, (0, ∞) for a name the model does not declare.
    pub range: (f64, f64),
    /// A reflectance-like spectrum: declared a spectrum whose range lies in [0, 1].
    pub bounded: bool,
}

impl Recipe {
    /// A recipe whose parameters each pass the registry's checks (names, kinds, ranges: errors
    /// name the parameter). Checks across parameters run when the recipe is created.
    pub fn new(
        model: &'static ModelInfo,
        params: Vec<(String, ParamValue)>,
        origin: Location,
    ) -> Result<Recipe, InputError> {
        let recipe = Recipe { model, params, origin };
        Params::resolve(model, recipe.params.clone()).map_err(|e| recipe.locate(e))?;
        Ok(recipe)
    }

    /// Create the instance: every default filled in, every check across parameters run; an
    /// error without a place of its own is placed at [`origin`](Self::origin).
    pub fn create(&self) -> Result<Arc<dyn Brdf>, InputError> {
        self.model.instantiate(self.params.clone()).map_err(|e| self.locate(e))
    }

    /// The same recipe with every spectrum `s` replaced by `spectrum(role, s)` and every metal
    /// by `metal(name, ior)`; other parameters as they are.
    pub fn map_spectra(
        &self,
        mut spectrum: impl FnMut(SpectrumRole<'_>, &Spectrum) -> Spectrum,
        mut metal: impl FnMut(&str, &ComplexIor) -> ComplexIor,
    ) -> Recipe {
        let params = self
            .params
            .iter()
            .map(|(name, value)| {
                let v = match value {
                    ParamValue::Spectrum(s) => ParamValue::Spectrum(spectrum(self.role(name), s)),
                    ParamValue::Metal(ior) => ParamValue::Metal(Arc::new(metal(name, ior))),
                    other => other.clone(),
                };
                (name.clone(), v)
            })
            .collect();
        Recipe { model: self.model, params, origin: self.origin.clone() }
    }

    /// The role of the spectral parameter `name`.
    fn role<'a>(&self, name: &'a str) -> SpectrumRole<'a> {
        let spec = self.model.params.iter().find(|p| p.name == name);
        SpectrumRole {
            name,
            range: spec.map_or((0.0, f64::INFINITY), |p| p.range),
            bounded: spec.is_some_and(|p| p.kind == ParamKind::Spectrum && p.range.1 <= 1.0),
        }
    }

    fn locate(&self, mut e: InputError) -> InputError {
        if e.location.file.is_none() {
            e.location = self.origin.clone();
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::lookup;

    fn spectrum(v: f64) -> ParamValue {
        ParamValue::Spectrum(Spectrum::Constant(v))
    }

    #[test]
    fn a_bad_parameter_is_refused_when_the_recipe_is_made() {
        let e = Recipe::new(
            lookup("lambert").unwrap(),
            vec![("albedo".into(), spectrum(2.0))],
            Location::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("albedo"), "{e}");
        let e = Recipe::new(
            lookup("lambert").unwrap(),
            vec![("alpha".into(), spectrum(0.5))],
            Location::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("no parameter `alpha`"), "{e}");
    }

    #[test]
    fn an_error_across_parameters_is_placed_at_the_recipes_origin() {
        let given = vec![("alpha_u".into(), ParamValue::Float(0.1))];
        let r = Recipe::new(lookup("cook-torrance").unwrap(), given, Location::at("s.toml", 7, 1)).unwrap();
        let e = r.create().unwrap_err();
        assert_eq!(e.location, Location::at("s.toml", 7, 1));
        assert!(e.to_string().contains("alpha_v"), "{e}");
    }

    #[test]
    fn map_spectra_names_each_spectrums_role_and_keeps_the_rest() {
        let given = vec![("albedo".into(), spectrum(0.25))];
        let r = Recipe::new(lookup("lambert").unwrap(), given, Location::default()).unwrap();
        let mut seen = Vec::new();
        let m = r.map_spectra(
            |role, s| {
                seen.push((role.name.to_string(), role.bounded, role.range));
                Spectrum::Constant(s.as_constant().unwrap() * 2.0)
            },
            |_, ior| ior.clone(),
        );
        assert_eq!(seen, vec![("albedo".to_string(), true, (0.0, 1.0))]);
        let f = m.create().unwrap().eval_one(glam::Vec3::Z, glam::Vec3::Z, 550.0);
        assert!((f - 0.5 / std::f32::consts::PI).abs() < 1e-6, "{f}");
    }
}
