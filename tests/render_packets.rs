//! A packet's samples against the same samples one `Context::sample` at a time: the pixel loop
//! gathers and shades a packet's point and directional lights together (`render::integrator::
//! lanes`: a light at a time over the lanes, the lit lights a material at a time through
//! `Brdf::term_weights_lanes`), and every pixel must keep the bits, every counter its count.

use std::path::Path;

use glam::DVec3;
use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};

/// `sc` rendered in `tile`-px tiles on one thread against its samples one at a time: the same
/// bits in every pixel and the same counters; the number of lit pixels.
fn same_as_one_sample_at_a_time(sc: &Scene, tile: u32, what: &str) -> usize {
    let opts = RenderOptions { tile, threads: Some(1), ..RenderOptions::default() };
    let out = render::render(sc, &opts).unwrap();
    let world = render::world::build(sc).unwrap();
    let plan = prism::plan::Plan::build(sc).unwrap();
    let ctx = render::integrator::Context::new(sc, &world, &plan).unwrap();
    let (mut scratch, mut c) = (ctx.scratch(), prism::render::stats::Counters::default());
    let spp = sc.settings.spp;
    let mut lit = 0;
    for y in 0..sc.camera.height {
        for x in 0..sc.camera.width {
            let mut acc = DVec3::ZERO;
            for s in 0..spp {
                acc += ctx.sample(x, y, s, &mut scratch, &mut c).xyz;
            }
            let want = acc / spp as f64;
            let got = out.film.at(x as usize, y as usize);
            let bits = |v: DVec3| v.to_array().map(f64::to_bits);
            assert_eq!(bits(got), bits(want), "{what}: pixel ({x}, {y})");
            lit += usize::from(want.y > 0.0);
        }
    }
    let st = &out.stats;
    assert_eq!(st.shading, c.shading, "{what}");
    assert_eq!(st.shadow_rays, c.shadow_rays, "{what}");
    assert_eq!(st.camera_rays, c.camera_rays, "{what}");
    assert_eq!(st.camera_hits, c.camera_hits, "{what}");
    assert_eq!(st.back_facing_hits, c.back_facing_hits, "{what}");
    assert_eq!(st.skipped.shadow_rays, c.skipped_shadow_rays, "{what}");
    assert_eq!(st.skipped.htsg_spike, c.skipped_spikes, "{what}");
    assert_eq!(st.skipped.shadow_tests, c.skipped_shadow_tests, "{what}");
    lit
}

/// The bundled scene of eighteen models under two point lights (separable, table and
/// per-wavelength terms, the microfacet lobes in lanes): 5 spp, so that full packets of eight
/// span two pixels and partial ones end the tiles (its plan takes seconds: one render).
#[test]
fn every_model_keeps_its_bits_in_packets() {
    let mut sc = scene::load(Path::new("scenes/models.toml")).unwrap();
    (sc.camera.width, sc.camera.height, sc.settings.spp) = (60, 30, 5);
    let lit = same_as_one_sample_at_a_time(&sc, 7, "models.toml");
    assert!(lit > 600, "only {lit} lit pixels");
}

/// Thirteen lights (eleven point lights, one with a radius for the mirror spike, one
/// directional): more lit lights per sample than a packet has lanes; Cook–Torrance anisotropic
/// with the V-cavity, the mixture, GGX copper near the α clamp, rough plastic, HTSG; a twosided
/// plane and rectangle, meshes whose shadow rays wait for the BVH, the terminator fix on
/// tessellated spheres, Gouraud and flat objects beside Phong ones; `auto`, a Monte Carlo mode
/// and `rgb`.
#[test]
fn many_lights_and_every_surface_keep_their_bits_in_packets() {
    let text = SCENE.replace("# more lights\n", LIGHTS);
    for (spp, mode) in [(5, "auto"), (3, "hero:4"), (3, "rgb")] {
        let mut sc = scene::toml_format::parse("t.toml", &text, Path::new(".")).unwrap();
        sc.settings.spp = spp;
        sc.settings.spectral = prism::scene::SpectralMode::parse(mode).unwrap();
        let lit = same_as_one_sample_at_a_time(&sc, 5, mode);
        assert!(lit > 100, "{mode}: only {lit} lit pixels");
    }
}

const SCENE: &str = r#"
[camera]
position = [0, 1.5, 7]
look_at = [0, 0.3, 0]
fov = 55
resolution = [23, 13]

[render]
filter = "box"
terminator_offset = true

[[lights]]
type = "directional"
direction = [0.3, -1, -0.4]
luminous_scale = 0.5

[[lights]]
type = "point"
position = [0, -1, 0]
luminous_scale = 5
radius_m = 0.3
# more lights

[materials.floor]
model = "lambert"
albedo = 0.5
twosided = true

[materials.ct]
model = "cook-torrance"
distribution = "beckmann"
masking = "v-cavity"
normalization = "ct1982"
alpha_u = 0.02
alpha_v = 0.3
d = 0.2

[materials.mix]
model = "cook-torrance"
distribution = "mixture"

[materials.cu]
model = "cook-torrance"
fresnel = "conductor"
metal = "Cu"
distribution = "ggx"
masking = "smith-separable"
alpha = 0.001

[materials.plastic]
model = "roughplastic"
distribution = "beckmann"
alpha = 0.05

[materials.htsg]
model = "htsg"
metal = "Al"
sigma0_um = 0.05
tau_um = 1.5

[[objects]]
shape = "plane"
point = [0, -1, 0]
normal = [0, 1, 0]
material = "floor"

[[objects]]
shape = "rectangle"
material = "floor"
transform = [{ rotate = { axis = [0, 1, 0], angle = 160 } }, { translate = [-2.5, 0.5, -1] }]

[[objects]]
shape = "sphere"
center = [-1.2, 0, 0]
radius = 0.7
material = "ct"

[[objects]]
shape = "sphere"
center = [1.2, 0, 0]
radius = 0.7
material = "plastic"
segments = 10

[[objects]]
shape = "sphere"
center = [0, 0.2, 1.2]
radius = 0.5
material = "cu"

[[objects]]
shape = "sphere"
center = [0, 1.4, -0.5]
radius = 0.5
material = "htsg"

[[objects]]
shape = "sphere"
center = [2.2, 1.2, -0.5]
radius = 0.5
material = "mix"
shading = "gouraud"
segments = 8

[[objects]]
shape = "cube"
material = "mix"
transform = [{ scale = 0.3 }, { rotate = { axis = [0, 1, 1], angle = 30 } }, { translate = [0.2, 1.0, 1.0] }]

[[objects]]
shape = "cube"
material = "ct"
shading = "flat"
transform = [{ scale = 0.3 }, { translate = [-2.0, 1.2, 0.4] }]
"#;

/// Eleven more point lights in a rising ring (of one spectrum: one light shape, one set of tables).
const LIGHTS: &str = r#"
[[lights]]
type = "point"
position = [3.000, 2.500, 1.000]
spectrum = "blackbody:4000"
luminous_scale = 3

[[lights]]
type = "point"
position = [2.569, 2.800, 1.549]
spectrum = "blackbody:4000"
luminous_scale = 4

[[lights]]
type = "point"
position = [1.400, 3.100, 2.653]
spectrum = "blackbody:4000"
luminous_scale = 5

[[lights]]
type = "point"
position = [-0.171, 3.400, 2.995]
spectrum = "blackbody:4000"
luminous_scale = 6

[[lights]]
type = "point"
position = [-1.693, 3.700, 2.476]
spectrum = "blackbody:4000"
luminous_scale = 7

[[lights]]
type = "point"
position = [-2.729, 4.000, 1.246]
spectrum = "blackbody:4000"
luminous_scale = 8

[[lights]]
type = "point"
position = [-2.980, 4.300, -0.342]
spectrum = "blackbody:4000"
luminous_scale = 9

[[lights]]
type = "point"
position = [-2.376, 4.600, -1.832]
spectrum = "blackbody:4000"
luminous_scale = 10

[[lights]]
type = "point"
position = [-1.088, 4.900, -2.796]
spectrum = "blackbody:4000"
luminous_scale = 11

[[lights]]
type = "point"
position = [0.512, 5.200, -2.956]
spectrum = "blackbody:4000"
luminous_scale = 12

[[lights]]
type = "point"
position = [1.965, 5.500, -2.267]
spectrum = "blackbody:4000"
luminous_scale = 13
"#;
