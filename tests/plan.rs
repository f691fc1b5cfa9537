//! The render plan: what it factors out, what it skips, and that `auto` equals
//! same-samples `grid:1` to the plan's stated bound.

use std::sync::Arc;

use glam::{DVec3, Vec3};
use prism::brdf::{Brdf, ModelInfo, Params, Recipe, Term, TermWeight};
use prism::colour::image::{RgbImageView, image_delta_e};
use prism::error::{InputError, Location};
use prism::plan::{Plan, TermHow};
use prism::render::{self, RenderOptions, RenderOutput};
use prism::scene::{self, Scene, SpectralMode};

fn parse(text: &str) -> Scene {
    scene::toml_format::parse("t.toml", text, std::path::Path::new(".")).unwrap()
}

fn scene_with(material: &str) -> String {
    format!(
        r#"
[camera]
position = [0, 1.2, 5]
look_at = [0, 0.5, 0]
fov = 40
resolution = [48, 32]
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
spectrum = "D65"
luminous_scale = 10
[[lights]]
type = "point"
position = [0, 5, -2]
spectrum = "blackbody:3000"
luminous_scale = 20
[materials.floor]
model = "lambert"
albedo = "400:0.2, 700:0.6"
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

fn render(sc: &Scene) -> RenderOutput {
    render::render(sc, &RenderOptions::default()).unwrap()
}

fn de(a: &RenderOutput, b: &RenderOutput) -> prism::colour::image::DeltaEStats {
    let ia = a.film.to_image(false, false, vec![]);
    let ib = b.film.to_image(false, false, vec![]);
    image_delta_e(
        RgbImageView::new(ia.width, ia.height, &ia.rgb),
        RgbImageView::new(ib.width, ib.height, &ib.rgb),
    )
    .unwrap()
}

#[test]
fn lambert_only_scene_does_no_per_wavelength_work_and_parses_no_metal() {
    let sc = parse(&scene_with("model = \"lambert\"\nalbedo = 0.7"));
    let plan = Plan::build(&sc).unwrap();
    assert!(plan.materials.iter().all(|m| m.terms.iter().all(|t| t.how == TermHow::Separable)));
    let out = render(&sc);
    assert_eq!(out.stats.shading.per_wavelength_evaluations, 0);
    assert!(out.stats.shading.brdf_evaluations > 0);
    assert!(
        !out.stats.tables_loaded.iter().any(|t| t.starts_with("Cu") || t.starts_with("Ni")),
        "{:?}",
        out.stats.tables_loaded
    );
    // two D65 lights share one shape: 2 shapes, so 2 constants per separable term
    assert_eq!(plan.shapes.len(), 2);
    assert_eq!(plan.shapes[0].lights, vec![0, 1]);
    // floor diffuse + ball diffuse, 2 shapes each; no ambient
    assert_eq!(out.stats.precompute.tables, 4);
}

#[test]
fn switching_to_copper_changes_plan_and_counters_as_predicted() {
    let plain = parse(&scene_with("model = \"lambert\"\nalbedo = 0.7"));
    let copper =
        parse(&scene_with("model = \"cook-torrance\"\nfresnel = \"conductor\"\nmetal = \"Cu\"\nalpha = 0.3"));
    let (p0, p1) = (Plan::build(&plain).unwrap(), Plan::build(&copper).unwrap());
    assert_ne!(p0.hash, p1.hash);
    let ball = p1.materials.iter().find(|m| m.name == "ball").unwrap();
    assert_eq!(ball.terms.len(), 1);
    assert_eq!(ball.terms[0].how, TermHow::Table);
    assert_eq!(ball.terms[0].factor, "conductor-fresnel(Cu)");
    let (o0, o1) = (render(&plain), render(&copper));
    // predicted: the ball's separable constants (2) become 2 XYZ(cosθ_d) tables; still no per-λ
    // work per pixel; the Cu table is parsed; rays and BRDF calls are unchanged
    assert_eq!(o1.stats.precompute.tables, o0.stats.precompute.tables);
    assert!(o1.stats.precompute.nodes >= 2 * 64 && o0.stats.precompute.nodes == 0);
    assert_eq!(o1.stats.shading.per_wavelength_evaluations, 0);
    assert!(o1.stats.tables_loaded.iter().any(|t| t == "Cu"));
    assert_eq!(o0.stats.camera_rays, o1.stats.camera_rays);
    assert_eq!(o0.stats.shadow_rays, o1.stats.shadow_rays);
    assert_eq!(o0.stats.shading.brdf_evaluations, o1.stats.shading.brdf_evaluations);
    // and grid:1 evaluates 471 lanes per BRDF call
    let mut g = copper.clone();
    g.settings.spectral = SpectralMode::Grid { step: 1 };
    let og = render(&g);
    assert_eq!(og.stats.shading.per_wavelength_evaluations, 471 * og.stats.shading.brdf_evaluations);
}

#[test]
fn auto_equals_grid1_on_every_bundled_scene() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let mut sc = scene::load(&p).unwrap();
        sc.camera.width = (sc.camera.width / 8).max(8);
        sc.camera.height = (sc.camera.height / 8).max(8);
        sc.settings.spp = 2;
        sc.settings.spectral = SpectralMode::Auto;
        let auto = render(&sc);
        sc.settings.spectral = SpectralMode::Grid { step: 1 };
        let grid = render(&sc);
        let d = de(&grid, &auto);
        println!("{}: auto vs grid:1 {d}", p.display());
        assert!(d.max <= prism::plan::QUADRATURE_TARGET_DE, "{}: {d}", p.display());
        n += 1;
    }
    assert!(n >= 1);
}

#[test]
fn skipped_shadow_rays_change_nothing() {
    // spheres beside each other, a floor, lights on several sides: the rule skips some pairs
    let text = r#"
[camera]
position = [0, 3, 9]
look_at = [0, 0.5, 0]
resolution = [64, 40]
[render]
spectral = "grid:20"
[[lights]]
type = "point"
position = [6, 5, 0]
luminous_scale = 50
[[lights]]
type = "directional"
direction = [0.2, -1, -0.3]
luminous_scale = 1
[[lights]]
type = "point"
position = [-6, 1.2, 0.4]
luminous_scale = 30
[materials.m]
model = "lambert"
[[objects]]
shape = "plane"
material = "m"
[[objects]]
shape = "sphere"
center = [-2, 1, 0]
radius = 1
material = "m"
[[objects]]
shape = "sphere"
center = [0.5, 0.6, 2]
radius = 0.6
material = "m"
[[objects]]
shape = "sphere"
center = [2.5, 1, -1]
radius = 1
material = "m"
"#;
    let sc = parse(text);
    let plan = Plan::build(&sc).unwrap();
    let skipped = plan.shadows.iter().flatten().filter(|b| !**b).count();
    assert!(skipped > 0, "the rule should skip some pairs here: {:?}", plan.shadows);
    let out = render(&sc);
    assert!(out.stats.skipped.shadow_rays > 0);
    // force every shadow ray: same bits
    let world = render::world::build(&sc).unwrap();
    assert!(plan.occluders.iter().flatten().any(Option::is_some), "{:?}", plan.occluders);
    assert!(out.stats.skipped.shadow_tests > 0);
    // force every shadow ray, each tested against every object: same bits
    let mut forced = plan.clone();
    for row in &mut forced.shadows {
        row.iter_mut().for_each(|b| *b = true);
    }
    forced.occluders.iter_mut().for_each(|r| r.iter_mut().for_each(|o| *o = None));
    let ctx = render::integrator::Context::new(&sc, &world, &forced).unwrap();
    let mut scratch = ctx.scratch();
    let mut c = Default::default();
    for y in 0..sc.camera.height {
        for x in 0..sc.camera.width {
            let v = ctx.sample(x, y, 0, &mut scratch, &mut c);
            assert_eq!(v.xyz, out.film.at(x as usize, y as usize), "pixel ({x}, {y})");
        }
    }
}

/// A lobe whose exponent depends on wavelength: λ is inside the lobe, nothing factors.
#[derive(Debug)]
struct DispersiveLobe {
    terms: [Term; 1],
}

impl DispersiveLobe {
    fn value(wi: Vec3, wo: Vec3, l: f32) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        let n = 20.0 + 200.0 * ((l - 360.0) / 470.0).powi(2);
        (n + 2.0) / std::f32::consts::TAU * h.z.powf(n) * (0.5 + 0.4 * ((l - 360.0) * 0.02).sin())
    }
}

impl Brdf for DispersiveLobe {
    fn id(&self) -> &'static str {
        "test-dispersive"
    }
    fn eval_lanes(&self, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        for (o, &l) in out.iter_mut().zip(lambda) {
            *o = Self::value(wi, wo, l);
        }
    }
    fn terms(&self) -> &[Term] {
        &self.terms
    }
    fn term_weights(&self, _: Vec3, _: Vec3, out: &mut [TermWeight]) {
        out[0] = TermWeight::default();
    }
    fn eval_term_lanes(&self, _: usize, wi: Vec3, wo: Vec3, lambda: &[f32], out: &mut [f32]) {
        self.eval_lanes(wi, wo, lambda, out);
    }
    fn claims_energy_conservation(&self) -> bool {
        false
    }
    fn is_reciprocal(&self) -> bool {
        true
    }
}

/// A registry row of the test's own, outside `prism::brdf::models()`.
static DISPERSIVE: ModelInfo = ModelInfo {
    id: "test-dispersive",
    name: "dispersive test lobe",
    citation: "this test",
    summary: "a Phong-like lobe whose exponent's weight varies with λ",
    params: &[],
    build: dispersive,
};

fn dispersive(_: &Params) -> Result<Arc<dyn Brdf>, InputError> {
    Ok(Arc::new(DispersiveLobe { terms: [Term::lambda_inside("lobe")] }))
}

#[test]
fn lambda_inside_terms_get_a_swept_node_count_meeting_the_target() {
    let mut sc = parse(&scene_with("model = \"lambert\""));
    let i = sc.materials.iter().position(|m| m.name == "ball").unwrap();
    sc.materials[i].recipe = Recipe::new(&DISPERSIVE, Vec::new(), Location::default()).unwrap();
    let plan = Plan::build(&sc).unwrap();
    let TermHow::Quadrature { k, sweep_de } = plan.materials[i].terms[0].how else {
        panic!("{:?}", plan.materials[i].terms[0].how)
    };
    println!("dispersive lobe: K = {k}, sweep ΔE00 {sweep_de:.5}");
    assert!(k > 1 && sweep_de <= prism::plan::QUADRATURE_TARGET_DE);
    let auto = render(&sc);
    assert!(auto.stats.shading.per_wavelength_evaluations > 0);
    let mut g = sc.clone();
    g.settings.spectral = SpectralMode::Grid { step: 1 };
    let d = de(&render(&g), &auto);
    println!("dispersive lobe: auto vs grid:1 {d}");
    assert!(d.max <= prism::plan::QUADRATURE_TARGET_DE, "{d}");
    let _ = DVec3::ZERO;
}

#[test]
fn plan_is_a_pure_function_of_the_scene() {
    let a = parse(&scene_with("model = \"lambert\""));
    let b = parse(&scene_with("model = \"lambert\""));
    assert_eq!(Plan::build(&a).unwrap().hash, Plan::build(&b).unwrap().hash);
    let mut c = parse(&scene_with("model = \"lambert\""));
    c.settings.spectral = SpectralMode::Grid { step: 5 };
    assert_ne!(Plan::build(&a).unwrap().hash, Plan::build(&c).unwrap().hash);
}

/// Tiny deterministic generator for the randomised tests.
struct Lcg(u64);
impl Lcg {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
}

#[test]
fn shadow_rule_is_conservative_on_random_scenes() {
    let mut rng = Lcg(12345);
    let (mut skipped_total, mut left_out_tests) = (0, 0);
    for case in 0..24 {
        let mut t = String::from(
            "[camera]\nposition = [0, 4, 12]\nlook_at = [0, 1, 0]\nresolution = [40, 30]\n[render]\nspectral = \"grid:20\"\n[materials.m]\nmodel = \"lambert\"\n[[objects]]\nshape = \"plane\"\nmaterial = \"m\"\n",
        );
        for _ in 0..3 {
            let (x, y, z) = (rng.range(-3.0, 3.0), rng.range(0.5, 4.0), rng.range(-3.0, 3.0));
            t += &format!("[[lights]]\ntype = \"point\"\nposition = [{x}, {y}, {z}]\nluminous_scale = 20\n");
        }
        t += &format!(
            "[[lights]]\ntype = \"directional\"\ndirection = [{}, -1, {}]\nluminous_scale = 1\n",
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0)
        );
        for k in 0..5 {
            let (x, z) = (rng.range(-4.0, 4.0), rng.range(-4.0, 4.0));
            let r = rng.range(0.2, 1.2);
            let shape = ["sphere", "rectangle", "disk"][k % 3];
            if shape == "sphere" {
                t += &format!(
                    "[[objects]]\nshape = \"sphere\"\ncenter = [{x}, {}, {z}]\nradius = {r}\nmaterial = \"m\"\n",
                    rng.range(r, 3.0)
                );
            } else {
                t += &format!(
                    "[[objects]]\nshape = \"{shape}\"\nmaterial = \"m\"\ntransform = [{{ scale = {r} }}, {{ rotate = {{ axis = [{}, {}, {}], angle = {} }} }}, {{ translate = [{x}, {}, {z}] }}]\n",
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(0.1, 1.0),
                    rng.range(0.0, 360.0),
                    rng.range(0.5, 3.0)
                );
            }
        }
        let sc = parse(&t);
        let plan = Plan::build(&sc).unwrap();
        skipped_total += plan.shadows.iter().flatten().filter(|b| !**b).count();
        let out = render(&sc);
        let world = render::world::build(&sc).unwrap();
        left_out_tests += shadow_rays_miss_what_the_plan_leaves_out(&sc, &plan, &world);
        let mut forced = plan.clone();
        forced.shadows.iter_mut().for_each(|r| r.iter_mut().for_each(|b| *b = true));
        forced.occluders.iter_mut().for_each(|r| r.iter_mut().for_each(|o| *o = None));
        let ctx = render::integrator::Context::new(&sc, &world, &forced).unwrap();
        let (mut scratch, mut c) = (ctx.scratch(), Default::default());
        for y in 0..30 {
            for x in 0..40 {
                let v = ctx.sample(x, y, 0, &mut scratch, &mut c);
                assert_eq!(v.xyz, out.film.at(x as usize, y as usize), "case {case} pixel ({x}, {y})\n{t}");
            }
        }
    }
    println!(
        "random scenes: {skipped_total} (object, light) pairs skipped, {left_out_tests} left-out tests checked"
    );
    assert!(skipped_total > 20);
    assert!(left_out_tests > 10_000, "{left_out_tests}");
}

/// The oracle of the plan's occluder lists, by brute force: from every camera hit (four
/// positions per pixel), each shadow ray toward a point light whose pair has a list, built as
/// the renderer builds it, misses every object left out of the list, each tested alone. Returns
/// the number of (ray, left-out object) tests.
fn shadow_rays_miss_what_the_plan_leaves_out(
    sc: &Scene,
    plan: &Plan,
    world: &prism::geometry::World,
) -> usize {
    let rays = sc.camera.rays();
    let mut tests = 0;
    for y in 0..sc.camera.height {
        for x in 0..sc.camera.width {
            for (jx, jy) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                let (o, d) = rays.ray(x as f64 + jx, y as f64 + jy);
                let ray = prism::geometry::Ray::new(o.as_vec3(), d.as_vec3());
                let Some(mut hit) = world.intersect(&ray) else { continue };
                if hit.ng.dot(-ray.d) <= 0.0 {
                    hit.ng = -hit.ng;
                }
                let a = hit.object as usize;
                for (l, light) in sc.lights.iter().enumerate() {
                    let (Some(list), scene::ShadowSource::Point(p)) =
                        (&plan.occluders[a][l], light.shadow_source())
                    else {
                        continue;
                    };
                    let p = p.as_vec3();
                    if hit.ng.dot(p - hit.p) <= 0.0 {
                        continue;
                    }
                    let shadow = hit.spawn_ray_to(p);
                    for b in (0..sc.objects.len() as u32).filter(|b| !list.contains(b)) {
                        let alone = world.occluders(Some(&[b]));
                        assert!(
                            !world.occluded_among(&shadow, &alone),
                            "object {b} blocks a ray from object {a} to light {l} but is left out of {list:?}"
                        );
                        tests += 1;
                    }
                }
            }
        }
    }
    tests
}

#[test]
fn conductor_tables_meet_their_bound_at_random_points() {
    use prism::brdf::ScalarSpectral;
    use prism::brdf::conductor::ConductorFresnel;
    use prism::plan::table::XyzTable;
    use prism::scene::light::LightShape;
    use prism::spectrum::data::illuminant_spectrum;
    let lib = prism::spectrum::metals::Library::new();
    let cmf = prism::colour::Observer::Cie1931_2.cmf();
    let mut rng = Lcg(7);
    for metal in ["Cu", "Ni", "Au", "Cu:mitsuba"] {
        for light in ["D65", "A"] {
            let (shape, _) = LightShape::new(light, &illuminant_spectrum(light).unwrap()).unwrap();
            let f: Arc<dyn ScalarSpectral> = Arc::new(ConductorFresnel::new(lib.metal(metal).unwrap()));
            let (t, _) = XyzTable::build(&f, &shape.values_1nm, prism::colour::Observer::Cie1931_2, 1e-5);
            let exact = |x: f64| -> DVec3 {
                (0..471)
                    .map(|i| cmf.xyz[i] * (f.eval(x, 360.0 + i as f64) * shape.values_1nm[i]))
                    .sum::<DVec3>()
                    / cmf.y_sum
            };
            let mut worst: f64 = 0.0;
            let n = t.len();
            let mut xs: Vec<f64> = (0..n - 1).map(|i| ((i as f64 + 0.5) / (n - 1) as f64).powi(2)).collect();
            xs.extend((0..10_000).map(|_| rng.f()));
            for x in xs {
                let g = t.lookup(x as f32);
                let e = (DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64) - exact(x)).abs().max_element();
                worst = worst.max(e);
            }
            println!("{metal} under {light}: {n} nodes, worst |ΔXYZ| {worst:.2e}");
            assert!(worst <= 1e-5, "{metal} {light}: {worst:e}");
        }
    }
}

#[test]
fn plan_states_the_tessellation_of_flat_and_gouraud_spheres() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/shading.toml");
    let sc = scene::load(&path).unwrap();
    let plan = Plan::build(&sc).unwrap();
    assert_eq!(plan.sphere_segments, Some(12));
    let text = prism::plan::print::to_text(&plan);
    assert!(text.contains("shading per object: phong, flat, gouraud, phong"), "{text}");
    assert!(text.contains("12 segments (UV sphere, 120 triangles)"), "{text}");
    assert_eq!(prism::plan::print::to_json(&plan, true)["sphere_tessellation_segments"], 12);
}

/// The capsule rule's boundary, from the other side: the plan skips a sphere A's shadow rays
/// toward a light exactly when a sphere B lies outside the capsule of radius r_A + r_B around
/// [c_A, L] (for a directional light, the half-infinite ray from c_A). B is placed 1 % inside or
/// outside that radius beside the segment, beyond the light (the far cap) and behind A (the near
/// cap), in random configurations: traced inside, skipped outside, so the rule is conservative
/// and no looser than it says.
#[test]
fn capsule_rule_skips_exactly_outside_the_capsule() {
    let mut rng = Lcg(977);
    let unit = |rng: &mut Lcg| loop {
        let v = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        if v.length_squared() > 0.05 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    };
    let mut checked = 0;
    for case in 0..150 {
        let ca = DVec3::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let (ra, rb) = (rng.range(0.2, 1.5), rng.range(0.1, 1.0));
        let directional = case % 3 == 2;
        let to_light = unit(&mut rng) * rng.range(4.0, 12.0);
        let light = ca + to_light;
        let axis = to_light.normalize();
        let perp = {
            let u = unit(&mut rng);
            (u - axis * u.dot(axis)).normalize()
        };
        let away = |rng: &mut Lcg, sign: f64| {
            let u = unit(rng);
            let u = if u.dot(axis) * sign < 0.0 { -u } else { u };
            (u + axis * sign * 0.5).normalize()
        };
        let mut places = vec![("beside", ca + to_light * rng.range(0.05, 0.95), perp)];
        places.push(("behind A", ca, away(&mut rng, -1.0)));
        if !directional {
            places.push(("beyond the light", light, away(&mut rng, 1.0)));
        }
        for (what, base, dir) in places {
            for (scale, want) in [(0.99, true), (1.01, false)] {
                let cb = base + dir * (ra + rb) * scale;
                let light_toml = if directional {
                    format!(
                        "type = \"directional\"\ndirection = [{}, {}, {}]\nluminous_scale = 1",
                        -axis.x, -axis.y, -axis.z
                    )
                } else {
                    format!(
                        "type = \"point\"\nposition = [{}, {}, {}]\nluminous_scale = 1",
                        light.x, light.y, light.z
                    )
                };
                let text = format!(
                    "[camera]\nposition = [0, 0, 30]\nlook_at = [0, 0, 0]\nresolution = [4, 4]\n[[lights]]\n{light_toml}\n[materials.m]\nmodel = \"lambert\"\n\
                     [[objects]]\nshape = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {ra}\nmaterial = \"m\"\n\
                     [[objects]]\nshape = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {rb}\nmaterial = \"m\"\n",
                    ca.x, ca.y, ca.z, cb.x, cb.y, cb.z
                );
                let plan = Plan::build(&parse(&text)).unwrap();
                assert_eq!(
                    plan.shadows[0][0],
                    want,
                    "case {case} ({}), B {what} at {scale} × (r_A + r_B): traced {} (want {want})",
                    if directional { "directional" } else { "point" },
                    plan.shadows[0][0]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 700, "{checked}");
}

#[test]
fn htsg_plan_names_the_path_of_each_of_its_three_terms() {
    let sc = parse(&scene_with(
        "model = \"htsg\"\nmetal = \"Cu\"\nsigma0_um = 0.1\ntau_um = 1.0\ndiffuse_albedo = \"400:0.1, 700:0.3\"",
    ));
    let plan = Plan::build(&sc).unwrap();
    let ball = plan.materials.iter().find(|m| m.name == "ball").unwrap();
    assert_eq!(ball.terms.len(), 2);
    assert_eq!(ball.terms[0].name, "directional-diffuse");
    assert!(matches!(ball.terms[0].how, TermHow::Quadrature { k, sweep_de } if k >= 2 && sweep_de <= 0.005));
    assert_eq!((ball.terms[1].name, &ball.terms[1].how), ("uniform-diffuse", &TermHow::Separable));
    let d = ball.delta.as_ref().expect("the specular delta is planned");
    assert!(!d.rendered && d.reason.contains("delta × delta"), "{d:?}");
    assert!(d.factor.starts_with("htsg-specular"), "{}", d.factor);
    let text = prism::plan::print::to_text(&plan);
    assert!(text.contains("spike not rendered (delta × delta)"), "{text}");
    let json = prism::plan::print::to_json(&plan, true);
    let m = json["materials"].as_array().unwrap().iter().find(|m| m["name"] == "ball").unwrap();
    assert_eq!(m["specular_delta"]["rendered"], false);
    assert_eq!(m["terms"][0]["how"]["kind"], "quadrature");
    // a model without a delta lobe plans none
    assert!(plan.materials.iter().find(|m| m.name == "floor").unwrap().delta.is_none());
    // a light with a radius renders the spike, for that light only
    let mut sc2 = sc.clone();
    sc2.lights.push(sc2.lights[0].clone().with_radius(0.1).unwrap());
    let p2 = Plan::build(&sc2).unwrap();
    let d2 = p2.materials.iter().find(|m| m.name == "ball").unwrap().delta.clone().unwrap();
    let n = sc2.lights.len() - 1;
    assert!(d2.rendered && d2.lights == [n], "{d2:?}");
    assert!(
        d2.reason.starts_with(&format!("rendered for lights [{n}]")) && d2.reason.contains("delta × delta")
    );
    assert!(d2.some_not_rendered(sc2.lights.len()) && !d.some_not_rendered(0));
}

/// With lights that have extent the plan names each light's sampling strategy and each
/// material's BRDF sampler, or light sampling alone for a model without one; without them the
/// plan (and its hash) has neither.
#[test]
fn plan_lists_light_sampling_strategies() {
    let text = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0, 0]
resolution = [8, 8]

[materials.cu]
model = "cook-torrance"
fresnel = "conductor"
metal = "Cu"
alpha = 0.2

[materials.w]
model = "ward"

[[objects]]
shape = "sphere"
center = [0, 0, 0]
radius = 1
material = "cu"

[[objects]]
shape = "plane"
point = [0, -1, 0]
material = "w"

[[lights]]
type = "area"
shape = "sphere"
center = [0, 3, 0]
radius = 0.5
luminous_scale = 5

[[lights]]
type = "environment"
luminous_scale = 0.2
"#;
    let sc = scene::toml_format::parse("s.toml", text, std::path::Path::new(".")).unwrap();
    let plan = Plan::build(&sc).unwrap();
    let t = prism::plan::print::to_text(&plan);
    for want in [
        "light 0 (area sphere, one-sided): uniform in the subtended cone (solid angle)",
        "light 1 (constant environment): cosine lobe about the shading normal",
        "cu (cook-torrance): BRDF sampling beckmann D·cos (α 0.2)",
        "w (ward): no BRDF sampler, light sampling alone",
        "the light's spectrum factors out of the spatial integral",
    ] {
        assert!(t.contains(want), "missing `{want}` in\n{t}");
    }
    let j = prism::plan::print::to_json(&plan, false);
    assert_eq!(j["sampled_lights"].as_array().unwrap().len(), 2);
    assert!(j["brdf_sampling"][1].is_null());
    // a point-light scene's plan has no such keys (its hash is unchanged)
    let point = text.split("[[lights]]").next().unwrap().to_string()
        + "[[lights]]\ntype = \"point\"\nposition = [0, 3, 0]\nintensity_scale = 1\n";
    let sc = scene::toml_format::parse("s.toml", &point, std::path::Path::new(".")).unwrap();
    let j = prism::plan::print::to_json(&Plan::build(&sc).unwrap(), false);
    assert!(j.get("sampled_lights").is_none() && j.get("brdf_sampling").is_none());
}

/// Every kind of light with extent states its sampling strategy and what is precomputed for it:
/// rectangle, disk, mesh and environment map (the map also for a mirror's delta lobe).
#[test]
fn plan_states_each_lights_strategy_and_what_is_precomputed() {
    let fx = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/mitsuba");
    let text = format!(
        "[camera]\nposition = [0, 1, 5]\nlook_at = [0, 0, 0]\nresolution = [8, 8]\n\n\
         [materials.cu]\nmodel = \"cook-torrance\"\nfresnel = \"conductor\"\nmetal = \"Cu\"\nalpha = 0.2\n\n\
         [materials.mirror]\nmodel = \"smooth-conductor\"\nmetal = \"Au\"\n\n\
         [[objects]]\nshape = \"sphere\"\nradius = 1\nmaterial = \"cu\"\n\n\
         [[objects]]\nshape = \"sphere\"\ncenter = [2, 0, 0]\nradius = 0.5\nmaterial = \"mirror\"\n\n\
         [[lights]]\ntype = \"area\"\nshape = \"rectangle\"\nluminous_scale = 5\n\
         transform = [{{ rotate = {{ axis = [1, 0, 0], angle = 90 }} }}, {{ translate = [0, 3, 0] }}]\n\n\
         [[lights]]\ntype = \"area\"\nshape = \"disk\"\nluminous_scale = 5\n\
         transform = [{{ rotate = {{ axis = [1, 0, 0], angle = 90 }} }}, {{ translate = [2, 3, 0] }}]\n\n\
         [[lights]]\ntype = \"area\"\nshape = \"mesh\"\nfile = \"{fx}/umbrella.obj\"\nluminous_scale = 5\n\
         transform = [{{ translate = [-2, 3, 0] }}]\n\n\
         [[lights]]\ntype = \"envmap\"\nfile = \"{fx}/sky_sun.exr\"\n"
    );
    let sc = scene::toml_format::parse("s.toml", &text, std::path::Path::new(".")).unwrap();
    let t = prism::plan::print::to_text(&Plan::build(&sc).unwrap());
    let radiance = "precomputed: the XYZ of its radiance (1 nm sum) for camera rays";
    for want in [
        "light 0 (area rectangle, one-sided): uniform in solid angle (spherical rectangle, Ureña et al. 2013), pdf 1/S",
        "light 1 (area disk, one-sided): uniform by area (concentric map), pdf → solid angle",
        "triangle by area (6 triangles, cumulative table), uniform on it; pdf → solid angle",
        "luminance × sinθ piecewise-constant 2D over 128×63 cells (marginal and conditional CDFs), pdf p(u,v)/(2π² sinθ)",
        "precomputed: per texel XYZ of S_k·S_norm for camera rays and luminance (192.0 KiB), the sampling CDFs",
        "a spectral basis of 9 vectors",
        "1 one-scalar term(s): one XYZ(x) table per vector per term",
        "1 mirror delta lobe(s) ρ_s·L(m) along the mirror ray: one XYZ(x) table per vector per lobe",
    ] {
        assert!(t.contains(want), "missing `{want}` in\n{t}");
    }
    assert_eq!(t.matches(radiance).count(), 3, "{t}");
    // the mirror under area lights and a map: a ρ_s table per light shape, and the map's basis
    let mirror = t.lines().find(|l| l.contains("delta lobe:")).expect("the mirror's delta line");
    assert!(
        mirror.contains("a lookup in an XYZ(x) table of ρ_s per light shape; for maps, lookups in an environment map's spectral basis tables"),
        "{mirror}"
    );
    // under the map alone, only the basis tables
    let only_map = text.split("[[lights]]").next().unwrap().to_string()
        + &format!("[[lights]]\ntype = \"envmap\"\nfile = \"{fx}/sky_sun.exr\"\n");
    let sc = scene::toml_format::parse("s.toml", &only_map, std::path::Path::new(".")).unwrap();
    let t = prism::plan::print::to_text(&Plan::build(&sc).unwrap());
    let mirror = t.lines().find(|l| l.contains("delta lobe:")).expect("the mirror's delta line");
    assert!(mirror.contains("then lookups in an environment map's spectral basis tables"), "{mirror}");
    assert!(!mirror.contains("per light shape"), "{mirror}");
}

#[test]
fn no_material_reads_uv_so_the_plan_skips_it() {
    let sc = parse(&scene_with("model = \"lambert\"\nalbedo = 0.5"));
    let p = Plan::build(&sc).unwrap();
    assert_eq!(p.hit_needs, prism::geometry::HitNeeds { uv: false });
    let text = prism::plan::print::to_text(&p);
    assert!(text.contains("hit record: uv skipped"), "{text}");
    let json = prism::plan::print::to_json(&p, false);
    assert_eq!(json["hit_needs"]["uv"], serde_json::json!(false));
}

/// A mirror lit only by an environment map reads the map's basis tables, so `auto` builds no
/// table of ρ_s per light shape for it (lights with a radius get one: `tests/render_spike.rs`).
#[test]
fn no_spike_table_for_a_mirror_under_an_environment_map() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/mirror_envmap.toml");
    let sc = scene::load(std::path::Path::new(path)).unwrap();
    let plan = Plan::build(&sc).unwrap();
    let pre = prism::plan::precompute::Precomputed::new(&plan, &sc).unwrap();
    let mirrors: Vec<usize> =
        (0..sc.materials.len()).filter(|&m| plan.materials[m].delta.is_some()).collect();
    assert_eq!(mirrors.len(), 2, "gold and nickel");
    for &m in &mirrors {
        assert!(plan.materials[m].delta.as_ref().unwrap().rendered);
        assert!(pre.spikes[m].iter().all(Option::is_none), "{}", plan.materials[m].name);
    }
}

/// A pair with more possible blockers than `MAX_LISTED_OCCLUDERS` tests every object (its
/// list would grow with the square of the scene), and no kept list is longer: a floor under a
/// cloud of 80 small balls, every ball between the floor and the light.
#[test]
fn long_occluder_lists_are_not_kept() {
    let mut t = String::from(
        "[camera]\nposition = [0, 4, 12]\nlook_at = [0, 1, 0]\nresolution = [8, 6]\n[materials.m]\nmodel = \"lambert\"\n[[lights]]\ntype = \"point\"\nposition = [0, 30, 0]\nluminous_scale = 20\n[[objects]]\nshape = \"plane\"\nmaterial = \"m\"\n",
    );
    for k in 0..80 {
        let (x, z) = ((k % 9) as f64 - 4.0, (k / 9) as f64 - 4.0);
        t += &format!(
            "[[objects]]\nshape = \"sphere\"\ncenter = [{x}, 2, {z}]\nradius = 0.2\nmaterial = \"m\"\n"
        );
    }
    let plan = Plan::build(&parse(&t)).unwrap();
    assert!(plan.shadows[0][0], "the floor needs its shadow rays");
    assert_eq!(plan.occluders[0][0], None, "80 blockers: the floor's rays test everything");
    let max = prism::plan::shadows::MAX_LISTED_OCCLUDERS;
    assert!(plan.occluders.iter().flatten().flatten().all(|l| l.len() <= max));
    // a ball's rays toward the light straight above it meet no other ball
    assert_eq!(plan.occluders[1][0], None);
    assert!(!plan.shadows[1][0]);
}
