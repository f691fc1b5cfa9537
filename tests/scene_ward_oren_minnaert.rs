//! `ward`, `oren-nayar` and `minnaert` from TOML scenes: the reader builds them with their
//! variants and spectral parameters, the plan takes the separable path for every declared term
//! (the Oren–Nayar ρ² interreflection term included), `prism plan` says so, and `auto` renders
//! equal same-samples `grid:1` to the plan's bound.

use std::process::Command;

use prism::colour::image::{RgbImageView, image_delta_e};
use prism::plan::{Plan, TermHow};
use prism::render::{self, RenderOptions};
use prism::scene::{self, SpectralMode};

const MATERIALS: &[(&str, &str, &[&str])] = &[
    (
        "ward",
        "model = \"ward\"\nvariant = \"gmd2010\"\nrho_d = \"400:0.1, 700:0.4\"\nrho_s = \"400:0.5, 700:0.2\"\nalpha_x = 0.08\nalpha_y = 0.3",
        &["diffuse", "specular"],
    ),
    (
        "ward-dur",
        "model = \"ward\"\nvariant = \"dur2006\"\nalpha_x = 0.2\nalpha_y = 0.2",
        &["diffuse", "specular"],
    ),
    (
        "oren-nayar",
        "model = \"oren-nayar\"\nvariant = \"full\"\nalbedo = \"400:0.2, 550:0.9, 700:0.5\"\nsigma_deg = 35",
        &["diffuse", "interreflection"],
    ),
    ("oren-nayar-q", "model = \"oren-nayar\"\nsigma_deg = 25", &["diffuse"]),
    ("minnaert", "model = \"minnaert\"\nalbedo = \"400:0.7, 700:0.3\"\nk = 1.4", &["diffuse"]),
];

fn scene_text(material: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 1.2, 5]
look_at = [0, 0.7, 0]
fov = 35
resolution = [40, 28]
[render]
spp = 2
[[lights]]
type = "point"
position = [3, 4, 3]
spectrum = "D65"
luminous_scale = 40
[[lights]]
type = "point"
position = [-3, 2, 3]
spectrum = "blackbody:3000"
luminous_scale = 10
[materials.floor]
model = "lambert"
albedo = 0.3
[materials.ball]
{material}
[[objects]]
shape = "plane"
material = "floor"
[[objects]]
shape = "sphere"
center = [0, 0.8, 0]
radius = 0.8
material = "ball"
"#
    )
}

#[test]
fn scenes_build_the_models_and_plan_every_term_separable() {
    for (name, mat, terms) in MATERIALS {
        let sc = scene::toml_format::parse("t.toml", &scene_text(mat), std::path::Path::new("."))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let plan = Plan::build(&sc).unwrap();
        let ball = plan.materials.iter().find(|m| m.name == "ball").unwrap();
        let got: Vec<&str> = ball.terms.iter().map(|t| t.name).collect();
        assert_eq!(&got, terms, "{name}");
        assert!(ball.terms.iter().all(|t| t.how == TermHow::Separable), "{name}: {:?}", ball.terms);
        let mut sc = sc;
        sc.settings.spectral = SpectralMode::Auto;
        let auto = render::render(&sc, &RenderOptions::default()).unwrap();
        assert_eq!(auto.stats.shading.per_wavelength_evaluations, 0, "{name}");
        sc.settings.spectral = SpectralMode::Grid { step: 1 };
        let grid = render::render(&sc, &RenderOptions::default()).unwrap();
        let (a, g) = (auto.film.to_image(false, false, vec![]), grid.film.to_image(false, false, vec![]));
        let d = image_delta_e(
            RgbImageView::new(g.width, g.height, &g.rgb),
            RgbImageView::new(a.width, a.height, &a.rgb),
        )
        .unwrap();
        println!("{name}: auto vs grid:1 {d}");
        assert!(d.max <= prism::plan::QUADRATURE_TARGET_DE, "{name}: {d}");
    }
}

#[test]
fn prism_plan_prints_the_separable_path_of_the_interreflection_term() {
    let dir = std::env::temp_dir().join(format!("prism-scene-won-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("on.toml");
    std::fs::write(&path, scene_text(MATERIALS[2].1)).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(["plan", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = v.to_string();
    assert!(text.contains("\"interreflection\""), "{text}");
    let mats = v["materials"].as_array().unwrap();
    let ball = mats.iter().find(|m| m["name"] == "ball").unwrap();
    for t in ball["terms"].as_array().unwrap() {
        assert!(t["how"].to_string().contains("separable"), "{t}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
