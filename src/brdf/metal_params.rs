//! Resolving metal parameters ([`ParamKind::Metal`]) through a scene's metal [`Library`].
//!
//! Scenes and the CLI give a metal as text (`metal = "Cu"`, a CSV file, a Mitsuba `.spd`
//! pair); [`instantiate`] turns it into `ParamValue::Metal(Arc<ComplexIor>)` and fills in a
//! metal parameter's default (`ParamDefault::Metal(id)`) **only when the model will use it**:
//! each metal parameter declares when its model uses it ([`super::MetalUse`]: e.g. Cook-Torrance
//! only for `fresnel = conductor`, so a plastic Cook-Torrance parses no metal table, and not when
//! the conductor's `k` is given with `eta`). Every table parsed is recorded
//! in the library (`tables_loaded`).

use std::path::Path;
use std::sync::Arc;

use super::{Brdf, ModelInfo, ParamDefault, ParamKind, ParamValue};
use crate::error::{Error, InputError};
use crate::spectrum::metals::Library;

/// Whether the model, with these given parameters, uses any of its metal parameters (each
/// declares when: [`super::MetalUse`]).
pub fn uses_metal(info: &ModelInfo, given: &[(String, ParamValue)]) -> bool {
    info.params.iter().any(|p| matches!(p.kind, ParamKind::Metal(u) if u.applies(info.params, given)))
}

/// Resolve metal-valued parameters given as text, then add the metal defaults the model uses.
/// `base` is the folder relative metal file names are read from (the scene's folder).
pub fn resolve_params(
    info: &ModelInfo,
    given: Vec<(String, ParamValue)>,
    lib: &Library,
    base: Option<&Path>,
) -> Result<Vec<(String, ParamValue)>, Error> {
    let mut out = Vec::with_capacity(given.len() + 1);
    for (name, value) in given {
        let is_metal = info.params.iter().any(|p| p.name == name && matches!(p.kind, ParamKind::Metal(_)));
        let value = match value {
            ParamValue::Text(t) if is_metal => {
                ParamValue::Metal(lib.resolve(&t, base).map_err(|e| match e {
                    Error::Input(ie) => Error::Input(InputError {
                        message: format!("`{name}` of model `{}`: {}", info.id, ie.message),
                        ..ie
                    }),
                    other => other,
                })?)
            }
            v => v,
        };
        out.push((name, value));
    }
    for spec in info.params {
        if let (ParamKind::Metal(used), ParamDefault::Metal(id)) = (spec.kind, spec.default)
            && used.applies(info.params, &out)
            && !out.iter().any(|(n, _)| n == spec.name)
        {
            out.push((spec.name.to_string(), ParamValue::Metal(lib.metal(id)?)));
        }
    }
    Ok(out)
}

/// Validate, resolve metals through `lib`, and build the model.
pub fn instantiate(
    info: &ModelInfo,
    given: Vec<(String, ParamValue)>,
    lib: &Library,
    base: Option<&Path>,
) -> Result<Arc<dyn Brdf>, Error> {
    let given = resolve_params(info, given, lib, base)?;
    Ok(info.instantiate(given)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{MetalUse, ParamSpec, Params};

    fn build(_: &Params) -> Result<Arc<dyn Brdf>, InputError> {
        crate::brdf::lambert::INFO.with_defaults()
    }

    const METAL: ParamSpec = ParamSpec::metal(
        "metal",
        "Cu",
        MetalUse { when: Some(("fresnel", "conductor")), unless_given: None },
        "metal",
    );
    const TEST: ModelInfo = ModelInfo {
        id: "test",
        name: "test",
        citation: "-",
        summary: "-",
        params: &[ParamSpec::choice("fresnel", &["conductor", "schlick"], "conductor", "F"), METAL],
        build,
    };

    #[test]
    fn defaults_load_only_when_used_and_text_resolves() {
        let lib = Library::new();
        let p =
            resolve_params(&TEST, vec![("fresnel".into(), ParamValue::Text("schlick".into()))], &lib, None)
                .unwrap();
        assert_eq!(p.len(), 1);
        assert!(lib.tables_loaded().is_empty());
        let p = resolve_params(&TEST, vec![], &lib, None).unwrap();
        assert!(matches!(&p[0], (n, ParamValue::Metal(m)) if n == "metal" && m.id == "Cu"));
        assert_eq!(lib.tables_loaded(), vec!["Cu"]);
        let p =
            resolve_params(&TEST, vec![("metal".into(), ParamValue::Text("Ni:palik".into()))], &lib, None)
                .unwrap();
        assert!(matches!(&p[0], (_, ParamValue::Metal(m)) if m.id == "Ni:palik"));
        assert_eq!(lib.tables_loaded(), vec!["Cu", "Ni:palik"]);
        let e = resolve_params(&TEST, vec![("metal".into(), ParamValue::Text("Nickel".into()))], &lib, None)
            .unwrap_err();
        assert!(e.to_string().starts_with("`metal` of model `test`: unknown metal `Nickel`"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}
