//! prism's Mitsuba 3 reader, its BSDFs: which prism model and parameters each Mitsuba BSDF
//! becomes, and that the parameters reach the BRDF (against the same material in TOML).

use std::path::Path;

use glam::Vec3;

#[path = "common/mitsuba.rs"]
mod mitsuba_common;

use mitsuba_common::{error, load_ok, wrap};

#[test]
fn roughness_below_mitsubas_floor_is_held_there_with_a_note() {
    let shape = |b: &str| wrap(&format!(r#"<shape type="sphere">{b}</shape>"#));
    // Mitsuba's microfacet.h holds α ≥ 1e-4: D(n) = 1/(π α²) at 1e-4, not at 1e-6
    for (plugin, body) in [
        ("roughconductor", r#"<float name="alpha" value="1e-6"/>"#),
        ("roughconductor", r#"<float name="alpha_u" value="1e-6"/><float name="alpha_v" value="1e-6"/>"#),
        ("roughplastic", r#"<float name="alpha" value="1e-6"/>"#),
    ] {
        let l = load_ok(&shape(&format!(r#"<bsdf type="{plugin}">{body}</bsdf>"#)));
        assert!(
            l.notes.iter().any(|n| n.contains("below Mitsuba's roughness floor") && n.contains("0.0001")),
            "{plugin}: {:?}",
            l.notes
        );
        if plugin == "roughconductor" {
            let f = l.scene.materials[0].recipe.create().unwrap().eval_one(Vec3::Z, Vec3::Z, 550.0);
            let d = 1.0 / (std::f32::consts::PI * 1e-8);
            assert!((f / (d / 4.0) - 1.0).abs() < 1e-4, "{f}");
        }
    }
    // α = 10 is Mitsuba's too, kept, without a note
    let l = load_ok(&shape(r#"<bsdf type="roughconductor"><float name="alpha" value="10"/></bsdf>"#));
    assert!(!l.notes.iter().any(|n| n.contains("roughness")), "{:?}", l.notes);
}

#[test]
fn bsdf_mapping() {
    let shape = |b: &str| wrap(&format!(r#"<shape type="sphere">{b}</shape>"#));
    // Mitsuba material names → conventions §7 ids
    for (name, id) in [("Cu", "Cu:mitsuba"), ("Cu_palik", "Cu:palik"), ("Ni_palik", "Ni:palik")] {
        let l = load_ok(&shape(&format!(
            r#"<bsdf type="roughconductor"><string name="material" value="{name}"/></bsdf>"#
        )));
        assert_eq!(l.scene.tables_loaded, vec![id.to_string()], "{name}");
    }
    let e = error(&shape(r#"<bsdf type="roughconductor"><string name="material" value="Au"/></bsdf>"#));
    assert!(
        e.starts_with(
            "t.xml:6:50: <bsdf type=\"roughconductor\">: Mitsuba conductor material `Au` is not bundled"
        ),
        "{e}"
    );
    let e = error(&shape(
        r#"<bsdf type="roughconductor"><string name="material" value="Cu"/><float name="eta" value="1"/></bsdf>"#,
    ));
    assert!(e.contains("either `material` or `eta`/`k`"), "{e}");
    let e = error(&shape(r#"<bsdf type="roughconductor"><float name="alpha_u" value="0.1"/></bsdf>"#));
    assert!(e.contains("`alpha_u` and `alpha_v` must both be given"), "{e}");
    let e =
        error(&shape(r#"<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>"#));
    assert!(e.contains("`distribution` = `phong` is not supported"), "{e}");
    // the default roughconductor is Mitsuba's: material none (η = 0 + 1i, R = 1), Beckmann 0.1
    let l = load_ok(&shape(r#"<bsdf type="roughconductor"/>"#));
    let f = l.scene.materials[0].recipe.create().unwrap().eval_one(Vec3::Z, Vec3::Z, 550.0);
    let d = 1.0 / (std::f32::consts::PI * 0.01); // Beckmann D(n) = 1/(π α²); G = 1; F = 1
    assert!((f / (d / 4.0) - 1.0).abs() < 1e-4, "{f}");
    // a smooth conductor renders black and says so
    let l = load_ok(&shape(r#"<bsdf type="conductor"><string name="material" value="Cu"/></bsdf>"#));
    assert_eq!(l.scene.materials[0].recipe.create().unwrap().eval_one(Vec3::Z, Vec3::Z, 600.0), 0.0);
    assert_eq!(l.scene.materials[0].recipe.model.id, "smooth-conductor");
    assert!(
        l.scene.materials[0]
            .recipe
            .create()
            .unwrap()
            .specular_delta()
            .is_some_and(|d| d.describe().starts_with("conductor-fresnel(Cu:mitsuba"))
    );
    assert!(l.notes[0].contains("smooth conductor") && l.notes[0].contains("black"), "{:?}", l.notes);
    // twosided wraps one BSDF; named media give the index of refraction
    let l = load_ok(&shape(
        r#"<bsdf type="twosided"><bsdf type="plastic"><string name="int_ior" value="bk7"/></bsdf></bsdf>"#,
    ));
    assert!(l.scene.materials[0].twosided);
    let e = error(&shape(r#"<bsdf type="plastic"><string name="int_ior" value="glas"/></bsdf>"#));
    assert!(e.contains("unknown index of refraction `glas`"), "{e}");
    // no BSDF: Mitsuba's default diffuse 0.5
    let l = load_ok(&wrap(r#"<shape type="sphere"/>"#));
    assert!(
        (l.scene.materials[0].recipe.create().unwrap().eval_one(Vec3::Z, Vec3::Z, 500.0)
            - 0.5 / std::f32::consts::PI)
            .abs()
            < 1e-7
    );
}

/// A Mitsuba `roughplastic`'s `alpha` reaches the BRDF as prism's own `alpha`: its values equal
/// those of the same material written in prism's TOML, for several α and both distributions, at
/// directions from the highlight's core to its tail; and α changes them (so the comparison
/// can fail).
#[test]
fn roughplastic_alpha_reaches_the_brdf() {
    let dirs = [
        (Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, 1.0)),
        (Vec3::new(0.3, 0.0, 0.954), Vec3::new(-0.3, 0.05, 0.952)),
        (Vec3::new(0.6, 0.2, 0.775), Vec3::new(-0.5, -0.3, 0.812)),
        (Vec3::new(0.1, 0.7, 0.707), Vec3::new(0.2, -0.4, 0.894)),
    ];
    let values = |brdf: &dyn prism::brdf::Brdf| -> Vec<f32> {
        dirs.iter()
            .map(|&(wi, wo)| {
                let mut out = [0.0f32];
                brdf.eval_lanes(wi.normalize(), wo.normalize(), &[550.0], &mut out);
                out[0]
            })
            .collect()
    };
    let mut previous: Option<Vec<f32>> = None;
    for dist in ["beckmann", "ggx"] {
        for alpha in [0.05, 0.3, 0.6] {
            let l = load_ok(&wrap(&format!(
                r#"<shape type="sphere"><bsdf type="roughplastic">
        <string name="distribution" value="{dist}"/><float name="alpha" value="{alpha}"/>
        <float name="int_ior" value="1.5"/><float name="ext_ior" value="1.0"/>
        <rgb name="diffuse_reflectance" value="0.5"/></bsdf></shape>
    <emitter type="point"><point name="position" value="0, 0, 5"/></emitter>"#
            )));
            let toml = format!(
                r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
resolution = [8, 8]
[[lights]]
type = "point"
position = [0, 0, 5]
power_w = 1
[materials.m]
model = "roughplastic"
distribution = "{dist}"
alpha = {alpha}
int_ior = 1.5
ext_ior = 1.0
diffuse_reflectance = 0.5
[[objects]]
shape = "sphere"
radius = 1
material = "m"
"#
            );
            let t = prism::scene::toml_format::parse("t.toml", &toml, Path::new(".")).unwrap();
            let (got, want) = (
                values(l.scene.materials[0].recipe.create().unwrap().as_ref()),
                values(t.materials[0].recipe.create().unwrap().as_ref()),
            );
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= 1e-5 * w.abs(),
                    "{dist} α = {alpha}: Mitsuba {got:?} vs TOML {want:?}"
                );
            }
            if let Some(p) = &previous {
                assert!(
                    (p[0] - got[0]).abs() > 0.05 * got[0],
                    "{dist} α = {alpha}: α changes nothing: {got:?}"
                );
            }
            previous = Some(got);
        }
    }
}
