//! prism's Mitsuba 3 reader: the file format (defaults, substitution, transforms, references),
//! the meaning of every spectrum form, cameras and lights (against what Mitsuba 3.9.1 itself
//! makes of the same text: `tests/fixtures/mitsuba/reader_oracle.json`, written by
//! `tools/mitsuba/reader_oracle.py`), the BSDF mapping, and the errors (one line,
//! `FILE:LINE:COL`, exit 2).

use std::path::Path;

use glam::{DMat4, DVec3, Vec3};
use prism::scene::mitsuba::{self, Loaded, xml};
use prism::scene::{LightKind, Projection};
use serde_json::Value as Json;

#[path = "common/mitsuba.rs"]
mod mitsuba_common;

use mitsuba_common::{DIR, error, load_ok, wrap};

fn oracle() -> Json {
    let t = std::fs::read_to_string(Path::new(DIR).join("reader_oracle.json")).unwrap();
    serde_json::from_str(&t).unwrap()
}

fn f(v: &Json) -> f64 {
    v.as_f64().unwrap()
}

fn v3(v: &Json) -> DVec3 {
    DVec3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

#[test]
fn every_fixture_loads_with_its_stated_settings() {
    let spp = [("spp".to_string(), "16".to_string())];
    for (name, lights, objects, w, h) in [
        ("cu_spheres", 1, 6, 120, 80),
        ("ni_spheres", 1, 4, 96, 96),
        ("diffuse_shadow", 1, 2, 96, 72),
        ("obj_mesh", 1, 2, 96, 72),
        ("two_lights", 2, 3, 112, 72),
        ("plastic", 1, 3, 120, 56),
        ("shapes_transforms", 1, 4, 96, 80),
        ("gaussian_include", 2, 3, 72, 64),
    ] {
        let l = mitsuba::load(&Path::new(DIR).join(format!("{name}.xml")), &spp)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = &l.scene;
        assert_eq!((s.lights.len(), s.objects.len()), (lights, objects), "{name}");
        assert_eq!((s.camera.width, s.camera.height), (w, h), "{name}");
        assert_eq!(s.settings.spp, 16, "{name}: -D spp=16 reaches sample_count");
        let filter = if name == "gaussian_include" {
            prism::scene::Filter::Gaussian
        } else {
            prism::scene::Filter::Box
        };
        assert_eq!(s.settings.filter, filter, "{name}");
        assert!(l.notes.is_empty(), "{name}: {:?}", l.notes);
    }
    // the <ref>-shared BSDFs are one material each
    let l = mitsuba::load(&Path::new(DIR).join("shapes_transforms.xml"), &[]).unwrap();
    assert_eq!(l.scene.materials.len(), 3);
    assert_eq!(l.scene.objects[1].material, l.scene.objects[2].material);
    assert!(l.scene.materials[l.scene.objects[3].material].twosided);
    // Mitsuba's own Cu is prism's Cu:mitsuba, parsed once
    let l = mitsuba::load(&Path::new(DIR).join("cu_spheres.xml"), &[]).unwrap();
    assert_eq!(l.scene.tables_loaded, vec!["Cu:mitsuba".to_string()]);
}

#[test]
fn transforms_match_mitsuba() {
    let o = oracle();
    for t in o["transforms"].as_array().unwrap() {
        let body = format!(
            r#"<shape type="sphere"><transform name="to_world">{}</transform></shape>"#,
            t["xml"].as_str().unwrap()
        );
        let doc = xml::parse("t.xml", &wrap(&body), Path::new(DIR), &[]).unwrap();
        let shape = doc.nodes.iter().find(|n| n.class == "shape").unwrap();
        let xml::Value::Transform(m) = shape.props[0].value else { panic!() };
        let want = DMat4::from_cols_array_2d(&std::array::from_fn(|c| {
            std::array::from_fn(|r| f(&t["matrix"][r][c]))
        }));
        let err = (m - want).to_cols_array().iter().fold(0f64, |a, x| a.max(x.abs()));
        assert!(err < 2e-6, "{}: prism {m:?} Mitsuba {want:?}", t["xml"]);
    }
}

#[test]
fn cameras_match_mitsuba() {
    let o = oracle();
    for c in o["cameras"].as_array().unwrap() {
        let text = format!(
            r#"<scene version="3.0.0"><integrator type="direct"/>{}</scene>"#,
            c["xml"].as_str().unwrap()
        );
        let cam = load_ok(&text).scene.camera;
        let (w, h) = (cam.width as f64, cam.height as f64);
        for r in c["rays"].as_array().unwrap() {
            let (u, v) = (f(&r["uv"][0]), f(&r["uv"][1]));
            let (po, pd) = cam.ray(u * w, v * h);
            let (mo, md) = (v3(&r["o"]), v3(&r["d"]));
            assert!((pd - md).length() < 2e-6, "{}: ({u}, {v}) direction prism {pd} Mitsuba {md}", c["xml"]);
            // Mitsuba starts the ray at the near plane: compare the lines
            assert!(
                (mo - po).cross(md).length() < 1e-5,
                "{}: ({u}, {v}) origin prism {po} Mitsuba {mo}",
                c["xml"]
            );
        }
    }
}

#[test]
fn spectra_match_mitsuba_in_emitters_and_reflectances() {
    let o = oracle();
    for s in o["spectra"].as_array().unwrap() {
        let ex = s["emission_xml"].as_str().unwrap();
        let l = load_ok(&wrap(&format!(
            r#"<emitter type="point"><point name="position" value="0, 0, 0"/>{ex}</emitter>"#
        )));
        let light = &l.scene.lights[0];
        for p in s["emission"].as_array().unwrap() {
            let (lambda, want) = (f(&p[0]), f(&p[1]));
            if !(360.0..=830.0).contains(&lambda) {
                continue; // prism integrates over 360–830 nm only
            }
            let got = light.spectral_value(lambda);
            // Planck's law: Mitsuba 3.9 uses the CODATA 2014 h and k, prism the exact SI 2019
            // values (≤ 6e-6 relative over 360–830 nm at 2700 K)
            let tol = if ex.contains("blackbody") { 1e-5 } else { 2e-6 };
            assert!(
                (got - want).abs() <= tol * want.abs().max(1.0),
                "{ex} at {lambda} nm: prism {got} Mitsuba {want}"
            );
        }
        let Some(rx) = s["reflectance_xml"].as_str() else { continue };
        let text = wrap(&format!(r#"<shape type="sphere"><bsdf type="diffuse">{rx}</bsdf></shape>"#));
        if s["reflectance"].as_array().unwrap().iter().any(|p| f(&p[1]) > 1.0) {
            // Mitsuba takes any reflectance; prism's Lambert albedo must lie in [0, 1]
            let e = error(&text);
            assert!(e.contains("outside [0, 1]"), "{rx}: {e}");
            continue;
        }
        let l = load_ok(&text);
        let brdf = &l.scene.materials[0].recipe.create().unwrap();
        for p in s["reflectance"].as_array().unwrap() {
            let (lambda, want) = (f(&p[0]), f(&p[1]));
            if !(360.0..=830.0).contains(&lambda) {
                continue;
            }
            let got = brdf.eval_one(Vec3::Z, Vec3::Z, lambda as f32) as f64 * std::f64::consts::PI;
            assert!(
                (got - want).abs() <= 2e-6 * want.abs().max(1.0),
                "{rx} at {lambda} nm: prism {got} Mitsuba {want}"
            );
        }
    }
}

#[test]
fn emitters_match_mitsuba() {
    for e in oracle()["emitters"].as_array().unwrap() {
        let l = load_ok(&wrap(e["xml"].as_str().unwrap()));
        let light = &l.scene.lights[0];
        let from = v3(&e["from"]);
        let dir = light.sample(from).wi;
        assert!((dir - v3(&e["to_light"])).length() < 2e-6, "{}: {dir}", e["xml"]);
        if let LightKind::Point { position } = light.kind {
            assert!((position - v3(&e["position"])).length() < 1e-9, "{}", e["xml"]);
        }
    }
}

#[test]
fn point_intensity_is_taken_as_given() {
    // I(λ) = the spectrum's value (W sr⁻¹ nm⁻¹): a uniform 70 gives 70 at every wavelength
    let l = load_ok(&wrap(r#"<emitter type="point"><spectrum name="intensity" value="70"/></emitter>"#));
    for lambda in [360.0, 555.0, 830.0] {
        assert!((l.scene.lights[0].spectral_value(lambda) - 70.0).abs() < 1e-9);
    }
    // a blackbody is Planck radiance used as intensity
    let l = load_ok(&wrap(
        r#"<emitter type="point"><spectrum name="intensity" type="blackbody"><float name="temperature" value="3000"/></spectrum></emitter>"#,
    ));
    let want = prism::spectrum::blackbody::planck(560.0, 3000.0);
    assert!((l.scene.lights[0].spectral_value(560.0) / want - 1.0).abs() < 1e-9);
    // no intensity: Mitsuba's default, D65 of unit luminance
    let l = load_ok(&wrap(r#"<emitter type="point"/>"#));
    assert!((l.scene.lights[0].spectral_value(560.0) - 100.0 / 98.99741751876255).abs() < 1e-9);
}

#[test]
fn defaults_and_parameters() {
    let text = wrap(
        r#"<default name="r" value="0.25"/>
    <default name="rr" value="0.75"/>
    <default name="r" value="0.9"/>
    <shape type="sphere"><float name="radius" value="$rr"/></shape>
    <shape type="sphere"><float name="radius" value="$r"/><point name="center" value="\$5, 0, 0"/></shape>"#,
    );
    // `\$` escapes; but `\$5` is no number: the point fails to parse, at its value
    let e = error(&text);
    assert!(e.starts_with("t.xml:10:87: could not parse `$5` as a number"), "{e}");
    let text = text.replace(r"\$5", "1");
    let l = load_ok(&text);
    let radius = |i: usize| match l.scene.objects[i].shape {
        prism::scene::ShapeDesc::Sphere { radius, .. } => radius,
        _ => unreachable!(),
    };
    // longest key first ($rr is not $r + "r"); the first <default> wins
    assert_eq!((radius(0), radius(1)), (0.75, 0.25));
    // -D wins over <default>
    let l = mitsuba::parse("t.xml", &text, Path::new(DIR), &[("r".into(), "2".into())]).unwrap();
    assert!(
        matches!(l.scene.objects[1].shape, prism::scene::ShapeDesc::Sphere { radius, .. } if radius == 2.0)
    );
    // an undefined parameter is an error at its attribute, with the fix in the hint
    let e = error(&wrap(r#"<shape type="sphere"><float name="radius" value="$nope"/></shape>"#));
    assert!(e.starts_with("t.xml:6:50: undefined parameter `$nope`") && e.contains("-D nope=VALUE"), "{e}");
    // a -D nobody uses is a typo
    let e = mitsuba::parse("t.xml", &wrap(""), Path::new(DIR), &[("sp".into(), "4".into())])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("-D sp=4: the scene never uses `$sp`"), "{e}");
    // substitution reaches every attribute, type names included
    let l = load_ok(&wrap(r#"<default name="kind" value="sphere"/><shape type="$kind"/>"#));
    assert_eq!(l.scene.objects.len(), 1);
    assert_eq!(mitsuba::parse_define("spp=16").unwrap(), ("spp".into(), "16".into()));
    assert!(mitsuba::parse_define("spp").is_err());
}

#[test]
fn includes_paths_and_references() {
    let dir = std::env::temp_dir().join(format!("prism_mitsuba_include_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    std::fs::write(
        dir.join("parts/mats.xml"),
        r#"<scene version="3.0.0"><bsdf type="diffuse" id="grey"><float name="reflectance" value="0.2"/></bsdf></scene>"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("main.xml"),
        wrap(
            r#"<include filename="parts/mats.xml"/>
    <shape type="sphere"><ref id="grey"/></shape>
    <shape type="sphere"><ref name="bsdf" id="grey"/></shape>"#,
        ),
    )
    .unwrap();
    let l = mitsuba::load(&dir.join("main.xml"), &[]).unwrap();
    assert_eq!(l.scene.materials.len(), 1, "one <bsdf>, two references");
    assert_eq!(l.scene.objects[0].material, l.scene.objects[1].material);
    assert!(
        (l.scene.materials[0].recipe.create().unwrap().eval_one(Vec3::Z, Vec3::Z, 550.0)
            - 0.2 / std::f32::consts::PI)
            .abs()
            < 1e-7
    );
    std::fs::remove_dir_all(&dir).ok();

    let e = error(&wrap(r#"<bsdf type="diffuse" id="red"/><shape type="sphere"><ref id="rde"/></shape>"#));
    assert!(
        e.starts_with("t.xml:6:53: <ref id=\"rde\">: no object has this id (did you mean `red`?)"),
        "{e}"
    );
    let e = error(&wrap(r#"<bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="a"/>"#));
    assert!(e.starts_with("t.xml:6:55: duplicate id `a` (the first is at t.xml:6:1)"), "{e}");
}

#[test]
fn integrators_direct_or_refused() {
    let with = |i: &str| {
        format!(
            r#"<scene version="3.0.0">{i}<sensor type="perspective"><film type="hdrfilm"/></sensor></scene>"#
        )
    };
    load_ok(&with(r#"<integrator type="path"><integer name="max_depth" value="2"/></integrator>"#));
    load_ok(&with(
        r#"<integrator type="direct"><integer name="emitter_samples" value="4"/><boolean name="hide_emitters" value="true"/></integrator>"#,
    ));
    // path with any other max_depth renders direct lighting, with a note saying so
    for d in ["", r#"<integer name="max_depth" value="1"/>"#, r#"<integer name="max_depth" value="5"/>"#] {
        let l = load_ok(&with(&format!(r#"<integrator type="path">{d}</integrator>"#)));
        assert!(
            l.notes.iter().any(|n| n.contains("is rendered as direct lighting (prism is a local-illumination renderer")),
            "{d}: {:?}",
            l.notes
        );
    }
    let l = load_ok(&with(r#"<integrator type="path"><integer name="max_depth" value="2"/></integrator>"#));
    assert!(!l.notes.iter().any(|n| n.contains("rendered as direct lighting")), "{:?}", l.notes);
    for (i, want) in [
        (r#"<integrator type="volpath"/>"#, "integrator `volpath` is not supported"),
        ("", "the scene has no <integrator>"),
    ] {
        let e = error(&with(i));
        assert!(e.contains(want) && e.starts_with("t.xml:1:"), "{i}: {e}");
    }
}

#[test]
fn ignored_parameters_and_located_errors() {
    // parameters that cannot change a direct-lighting image are accepted
    load_ok(
        r#"<scene version="3.0.0"><integrator type="direct"><integer name="bsdf_samples" value="0"/></integrator>
<sensor type="perspective"><float name="near_clip" value="0.1"/><float name="far_clip" value="100"/>
<sampler type="ldsampler"><integer name="sample_count" value="8"/></sampler>
<film type="hdrfilm"><string name="pixel_format" value="rgba"/><string name="component_format" value="float32"/>
<string name="file_format" value="openexr"/><boolean name="banner" value="false"/></film></sensor>
<emitter type="point"><float name="sampling_weight" value="2"/></emitter></scene>"#,
    );
    for (body, want) in [
        (
            r#"<shape type="sphere"><float name="raduis" value="1"/></shape>"#,
            "t.xml:6:22: <shape type=\"sphere\">: unknown or unsupported parameter <float name=\"raduis\"> (did you mean `radius`?)",
        ),
        (r#"<emitter type="spot"/>"#, "t.xml:6:1: <emitter type=\"spot\">: emitter `spot` is not supported"),
        (
            r#"<shape type="cube"><emitter type="point"/></shape>"#,
            "t.xml:6:20: <emitter type=\"point\">: <shape type=\"cube\">: a shape carries an `area` emitter, not `point`",
        ),
        (
            r#"<emitter type="area"/>"#,
            "t.xml:6:1: <emitter type=\"area\">: an `area` emitter belongs inside a <shape>",
        ),
        (
            r#"<emitter type="envmap"/>"#,
            "t.xml:6:1: <emitter type=\"envmap\">: an `envmap` needs a <string name=\"filename\">",
        ),
        (
            r#"<shape type="cylinder"/>"#,
            "t.xml:6:1: <shape type=\"cylinder\">: shape `cylinder` is not supported",
        ),
        (
            r#"<bsdf type="dielectric"/>"#,
            "t.xml:6:1: <bsdf type=\"dielectric\">: BSDF `dielectric` is not supported",
        ),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><texture name="reflectance" type="mesh_attribute"/></bsdf></shape>"#,
            "t.xml:6:43: <texture type=\"mesh_attribute\">: the `mesh_attribute` texture is not supported",
        ),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 1.2, 0.1"/></bsdf></shape>"#,
            "t.xml:6:43: <bsdf type=\"diffuse\">: `reflectance`: invalid RGB reflectance (0.8, 1.2, 0.1)",
        ),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="1.5"/></bsdf></shape>"#,
            "t.xml:6:43: <bsdf type=\"diffuse\">: `reflectance`: invalid RGB reflectance 1.5",
        ),
        (
            r#"<shape type="sphere"><float name="radius" value="1" unit="m"/></shape>"#,
            "t.xml:6:59: unexpected attribute `unit` in <float>",
        ),
        (
            r#"<shape type="sphere"><float name="radius" value="1"/><float name="radius" value="2"/></shape>"#,
            "t.xml:6:54: property `radius` is given twice (the first is at line 6:22)",
        ),
        (
            r#"<shape type="sphere"><translate x="1"/></shape>"#,
            "t.xml:6:22: unsupported XML element <translate>",
        ),
        (
            r#"<shape type="sphere"><transform name="to_world"><rotate angle="30"/></transform></shape>"#,
            "t.xml:6:49: <rotate> axis cannot be zero",
        ),
        (
            r#"<shape type="sphere"><transform name="to_world"><matrix value="1 0 0 1"/></transform></shape>"#,
            "t.xml:6:64: <matrix> needs 9 or 16 values, found 4",
        ),
        (
            r#"<shape type="sphere"><point name="center" value="1, 2"/></shape>"#,
            "t.xml:6:50: `value` of <point> needs 1 or 3 numbers, found 2",
        ),
        (r#"<shape type="sphere"><point name="center" x="1"/></shape>"#, "t.xml:6:22: <point> needs `y`"),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="500:0.1, 400:0.2"/></bsdf></shape>"#,
            "t.xml:6:79: wavelengths must increase (400 nm follows 500 nm)",
        ),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="400: 0.1, 500:0.2"/></bsdf></shape>"#,
            "t.xml:6:79: invalid spectrum value `400:`",
        ),
        (
            r#"<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" filename="missing.spd"/></bsdf></shape>"#,
            "t.xml:6:82: cannot read spectrum file",
        ),
        (
            r#"<shape type="obj"><string name="filename" value="nope.obj"/></shape>"#,
            "t.xml:6:19: <shape type=\"obj\">: mesh file",
        ),
        (
            r#"<shape type="sphere"><transform name="to_world"><scale x="2"/></transform></shape>"#,
            "t.xml:6:1: <shape type=\"sphere\">: a sphere's to_world must scale uniformly",
        ),
        (
            r#"<emitter type="point"><point name="position" value="0,0,0"/><transform name="to_world"/></emitter>"#,
            "t.xml:6:1: <emitter type=\"point\">: give either `position` or `to_world`",
        ),
        (
            r#"<shape type="sphere"><boolean name="flip_normals" value="yes"/></shape>"#,
            "t.xml:6:58: `yes` is not a boolean",
        ),
        (
            r#"<shape type="sphere"><integer name="radius" value="1.5"/></shape>"#,
            "t.xml:6:52: `1.5` is not an integer",
        ),
    ] {
        let e = error(&wrap(body));
        assert!(e.starts_with(want), "{body}\n got: {e}\nwant: {want}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
    // the file layer
    let e = error(r#"<scene version="3.0.0"><shape type="sphere"></scene>"#);
    assert!(e.starts_with("t.xml:1:") && e.contains("not well-formed XML"), "{e}");
    let e = error(r#"<scene><integrator type="direct"/></scene>"#);
    assert!(e.starts_with("t.xml:1:1: the root element <scene> has no `version` attribute"), "{e}");
    let e = error(&wrap("").replace("<film type=\"hdrfilm\">", "<film type=\"specfilm\">"));
    assert!(e.contains("film `specfilm` is not supported"), "{e}");
    let e = error(r#"<scene version="3.0.0"><integrator type="direct"/></scene>"#);
    assert!(e.contains("the scene has no <sensor>"), "{e}");
}

#[test]
fn sensors_and_films() {
    let sensor = |inner: &str, film: &str| {
        format!(
            r#"<scene version="3.0.0"><integrator type="direct"/><sensor type="perspective">{inner}<film type="hdrfilm">{film}</film></sensor></scene>"#
        )
    };
    // Mitsuba's defaults: fov 50mm-equivalent is not assumed, film 768×576, gaussian, 4 spp
    let s = load_ok(&sensor("", "")).scene;
    assert_eq!((s.camera.width, s.camera.height, s.settings.spp), (768, 576, 4));
    assert_eq!(s.settings.filter, prism::scene::Filter::Gaussian);
    let Projection::Perspective { fov_deg, .. } = s.camera.projection else { panic!() };
    let want = 2.0 * ((0.5 * (36f64.hypot(24.0) / 50.0)).atan()).to_degrees(); // diagonal of 50 mm
    let aspect: f64 = 768.0 / 576.0;
    let half_x = (0.5 * want.to_radians()).tan() / (1.0 + 1.0 / (aspect * aspect)).sqrt();
    assert!((fov_deg - 2.0 * half_x.atan().to_degrees()).abs() < 1e-9, "{fov_deg}");
    let s = load_ok(&sensor(r#"<sampler type="independent"><integer name="sample_count" value="9"/><integer name="seed" value="3"/></sampler>"#, r#"<rfilter type="box"/>"#)).scene;
    assert_eq!((s.settings.spp, s.settings.seed, s.settings.filter), (9, 3, prism::scene::Filter::Box));
    for (inner, film, want) in [
        ("", r#"<rfilter type="tent"/>"#, "reconstruction filter `tent` is not supported"),
        ("", r#"<rfilter type="gaussian"><float name="stddev" value="1"/></rfilter>"#, "stddev = 1"),
        ("", r#"<integer name="crop_width" value="4"/>"#, "crop windows are not supported"),
        (
            r#"<float name="fov" value="30"/><string name="focal_length" value="35mm"/>"#,
            "",
            "either `fov` or `focal_length`",
        ),
        (r#"<float name="fov" value="200"/>"#, "", "must lie in (0, 180)"),
        (r#"<transform name="to_world"><scale value="2"/></transform>"#, "", "has scale or shear"),
    ] {
        let e = error(&sensor(inner, film));
        assert!(e.contains(want), "{inner}{film}: {e}");
    }
}

#[test]
fn cli_renders_xml_with_parameters_and_reports_errors_on_one_line() {
    let exe = env!("CARGO_BIN_EXE_prism");
    let dir = std::env::temp_dir().join(format!("prism_mitsuba_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("ds.exr");
    let run = |args: &[&str]| std::process::Command::new(exe).args(args).output().unwrap();
    let r = run(&[
        "render",
        "tests/fixtures/mitsuba/diffuse_shadow.xml",
        "-D",
        "spp=2",
        "-D",
        "light_y=5",
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.exists());
    let bad = dir.join("bad.xml");
    std::fs::write(&bad, wrap(r#"<shape type="sphere"><float name="radius" value="$r"/></shape>"#)).unwrap();
    for (args, want) in [
        (
            vec!["render", bad.to_str().unwrap(), "-o", out.to_str().unwrap()],
            format!("error: {}:6:50: undefined parameter `$r`", bad.display()),
        ),
        (
            vec!["render", "tests/fixtures/mitsuba/plastic.xml", "-D", "sp=2", "-o", out.to_str().unwrap()],
            "error: -D sp=2: the scene never uses `$sp`".to_string(),
        ),
        (
            vec!["render", "scenes/default.toml", "-D", "spp=2", "-o", out.to_str().unwrap()],
            "error: -D spp=2: parameters apply to Mitsuba .xml scenes only".to_string(),
        ),
    ] {
        let r = run(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(&want), "{args:?}:\n got {err}\nwant {want}");
    }
    // the smooth conductor renders (black) with a note
    let c = dir.join("c.xml");
    std::fs::write(&c, wrap(r#"<emitter type="point"><point name="position" value="0, 0, -3"/></emitter><shape type="sphere"><bsdf type="conductor"/></shape>"#)).unwrap();
    let r = run(&["render", c.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0));
    assert!(
        String::from_utf8_lossy(&r.stderr).starts_with("note: <bsdf type=\"conductor\">: a smooth conductor")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn coloured_rgb_is_upsampled_like_mitsuba() {
    use prism::colour::{Observer, pixel_delta_e, srgb::xyz_to_linear_srgb, xyz::radiance_to_xyz};
    let d65 = prism::scene::mitsuba::spectra::mitsuba_d65();
    // colour of a spectrum on the 1 nm grid, scaled so that Mitsuba's has Y = 0.5
    let colour = |f: &dyn Fn(f64) -> f64| radiance_to_xyz(Observer::Cie1931_2, f);
    let mut worst: f64 = 0.0;
    for c in oracle()["rgb_colours"].as_array().unwrap() {
        let rgb: Vec<f64> = c["rgb"].as_array().unwrap().iter().map(f).collect();
        let v = format!("{}, {}, {}", rgb[0], rgb[1], rgb[2]);
        let em: Vec<f64> = c["emission"].as_array().unwrap().iter().map(f).collect();
        let re: Vec<f64> = c["reflectance"].as_array().unwrap().iter().map(f).collect();
        let at = |t: &[f64], l: f64| t[(l - 360.0).round() as usize];

        let l = load_ok(&wrap(&format!(
            r#"<emitter type="point"><rgb name="intensity" value="{v}"/></emitter>"#
        )));
        let light = &l.scene.lights[0];
        let (m, p) = (colour(&|l| at(&em, l)), colour(&|l| light.spectral_value(l)));
        let de_e = pixel_delta_e(xyz_to_linear_srgb(m * 0.5 / m.y), xyz_to_linear_srgb(p * 0.5 / m.y));

        let l = load_ok(&wrap(&format!(
            r#"<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="{v}"/></bsdf></shape>"#
        )));
        let brdf = &l.scene.materials[0].recipe.create().unwrap();
        let pr = |l: f64| brdf.eval_one(Vec3::Z, Vec3::Z, l as f32) as f64 * std::f64::consts::PI;
        let (m, p) = (colour(&|l| at(&re, l) * d65.eval(l)), colour(&|l| pr(l) * d65.eval(l)));
        let de_r = pixel_delta_e(xyz_to_linear_srgb(m), xyz_to_linear_srgb(p));
        println!("rgb({v}): ΔE00 prism vs Mitsuba upsampling: emitter {de_e:.4}, reflectance {de_r:.4}");
        worst = worst.max(de_e).max(de_r);
    }
    assert!(worst < 0.15, "{worst}");
}

#[test]
fn meshes_without_normals_are_noted() {
    let dir = std::env::temp_dir().join(format!("prism_mitsuba_nn_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("trin.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n").unwrap();
    let scene =
        |f: &str| wrap(&format!(r#"<shape type="obj"><string name="filename" value="{f}"/></shape>"#));
    let normals_notes = |l: &Loaded| l.notes.iter().filter(|n| n.contains("vertex normals")).count();
    let l = mitsuba::parse("t.xml", &scene("tri.obj"), &dir, &[]).unwrap();
    assert_eq!(normals_notes(&l), 1, "{:?}", l.notes);
    assert!(
        l.notes[0].contains("has no vertex normals") && l.notes[0].contains("angle-weighted"),
        "{:?}",
        l.notes
    );
    let l = mitsuba::parse("t.xml", &scene("trin.obj"), &dir, &[]).unwrap();
    assert_eq!(normals_notes(&l), 0, "{:?}", l.notes);
    assert!(l.notes.iter().any(|n| n.contains("the scene has no light")), "{:?}", l.notes);
    std::fs::remove_dir_all(&dir).ok();
}

/// `area` inside a rectangle, disk or sphere becomes an area light placed by the shape's
/// to_world (Mitsuba's normal, one-sided, `flip_normals` reversing it) and is not an object;
/// `constant` becomes the environment; a float radiance is D65 of that luminance.
#[test]
fn area_and_constant_emitters() {
    use prism::scene::{EmitterShape, LightKind};
    let l = load_ok(&wrap(
        r#"<shape type="rectangle"><transform name="to_world"><scale x="0.5" y="2"/><rotate x="1" angle="90"/><translate y="3"/></transform>
<emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>
<shape type="disk"><boolean name="flip_normals" value="true"/><emitter type="area"/></shape>
<shape type="sphere"><point name="center" value="1, 2, 3"/><float name="radius" value="0.5"/><emitter type="area"/></shape>
<emitter type="constant"><float name="radiance" value="2"/></emitter>"#,
    ));
    let sc = &l.scene;
    assert!(sc.objects.is_empty(), "emitting shapes are lights, not objects");
    assert_eq!(sc.lights.len(), 4, "top-level emitters first, then the shapes'");
    let LightKind::Area { shape: EmitterShape::Rectangle { c, n, .. }, twosided: false } = sc.lights[1].kind
    else {
        panic!("{:?}", sc.lights[1].kind)
    };
    assert!(
        (c - glam::DVec3::new(0.0, 3.0, 0.0)).length() < 1e-12 && (n - glam::DVec3::NEG_Y).length() < 1e-12,
        "{c} {n}"
    );
    let LightKind::Area { shape, .. } = sc.lights[1].kind else { unreachable!() };
    assert!((shape.area() - 4.0).abs() < 1e-12);
    assert!(
        (sc.lights[1].scale - 4.0).abs() < 8e-3,
        "rgb 4 is D65 of luminance 4 (Mitsuba's normalisation, to 0.2%): {}",
        sc.lights[1].scale
    );
    let LightKind::Area { shape: EmitterShape::Disk { n, .. }, .. } = sc.lights[2].kind else { panic!() };
    assert!((n - glam::DVec3::NEG_Z).length() < 1e-12, "flip_normals: {n}");
    assert!(
        matches!(sc.lights[3].kind, LightKind::Area { shape: EmitterShape::Sphere { radius, .. }, .. } if radius == 0.5)
    );
    assert!(matches!(sc.lights[0].kind, LightKind::Environment));
    assert!((sc.lights[0].scale - 2.0).abs() < 4e-3);
}
