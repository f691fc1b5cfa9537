//! The renderer's own Monte Carlo wavelengths (`hero:N`, `visible:N`: `render::spectral`
//! computes their weights itself, apart from `spectrum::sampling`) against the exact 1 nm
//! answer `grid:1`, per pixel and over an image; and the pixel jitter's 2-D distribution.

use std::path::Path;

use glam::DVec3;
use prism::colour::image::{DeltaEStats, RgbImageView, image_delta_e};
use prism::plan::Plan;
use prism::render::{self, RenderOptions, integrator::Context};
use prism::scene::{self, Scene, SpectralMode};

fn default_scene(w: u32, h: u32) -> Scene {
    let mut sc = scene::load(Path::new("scenes/lecture.toml")).unwrap();
    sc.camera.width = w;
    sc.camera.height = h;
    sc
}

/// Pixel `(px, py)` averaged over its samples (the box filter's value).
fn pixel(ctx: &Context, px: u32, py: u32) -> DVec3 {
    let (mut scratch, mut c) = (ctx.scratch(), Default::default());
    let spp = ctx.spp();
    (0..spp).map(|s| ctx.sample(px, py, s, &mut scratch, &mut c).xyz).sum::<DVec3>() / spp as f64
}

/// For each mode, `runs` renders (seeds) of fixed pixels of the default scene: on each sphere
/// towards its lit side and on the floor. Each run's pixel minus `grid:1` at the same seed (the
/// same pixel positions, so the difference is the wavelength error alone) is one iid draw;
/// its mean must be within 4σ̂ of 0 in each XYZ channel.
fn check_pixels(modes: &[(SpectralMode, u32, u64)]) {
    let base = default_scene(160, 90);
    let world = render::world::build(&base).unwrap();
    let points = [
        DVec3::new(-2.7, 1.0, 0.5),
        DVec3::new(-0.9, 1.1, 0.6),
        DVec3::new(0.9, 1.1, 0.6),
        DVec3::new(2.7, 1.0, 0.5),
        DVec3::new(0.0, 0.0, 2.5),
        DVec3::new(1.5, 0.0, -2.0),
    ];
    let pixels: Vec<(u32, u32)> = points
        .iter()
        .map(|&p| {
            let (x, y) = base.camera.project(p).unwrap();
            (x as u32, y as u32)
        })
        .collect();
    for &(mode, spp, runs) in modes {
        let mut sc = base.clone();
        sc.settings.spp = spp;
        sc.settings.spectral = mode;
        let plan = Plan::build(&sc).unwrap();
        let mut exact_sc = sc.clone();
        exact_sc.settings.spectral = SpectralMode::Grid { step: 1 };
        let exact_plan = Plan::build(&exact_sc).unwrap();
        let (mut s1, mut s2) = (vec![DVec3::ZERO; pixels.len()], vec![DVec3::ZERO; pixels.len()]);
        let mut exact = vec![DVec3::ZERO; pixels.len()];
        for r in 0..runs {
            sc.settings.seed = 1000 + r;
            exact_sc.settings.seed = 1000 + r;
            let ctx = Context::new(&sc, &world, &plan).unwrap();
            // one sample per pixel sits at the pixel centre whatever the seed
            let exact_ctx =
                (spp > 1 || r == 0).then(|| Context::new(&exact_sc, &world, &exact_plan).unwrap());
            for (i, &(px, py)) in pixels.iter().enumerate() {
                if let Some(e) = &exact_ctx {
                    exact[i] = pixel(e, px, py);
                }
                let d = pixel(&ctx, px, py) - exact[i];
                s1[i] += d;
                s2[i] += d * d;
            }
        }
        let n = runs as f64;
        for (i, p) in pixels.iter().enumerate() {
            let mean = s1[i] / n;
            let se = ((s2[i] / n - mean * mean) / (n - 1.0)).max(DVec3::ZERO).map(f64::sqrt);
            let z = mean.abs() / se;
            println!(
                "{mode} spp {spp}, {runs} runs, pixel {p:?}: grid:1 Y {:.5}, bias/Y {:+.1e}, |bias|/σ̂ ({:.2}, {:.2}, {:.2})",
                exact[i].y,
                mean.y / exact[i].y,
                z.x,
                z.y,
                z.z
            );
            assert!(exact[i].min_element() > 1e-3, "pixel {p:?} is not lit: {:?}", exact[i]);
            for c in 0..3 {
                assert!(
                    se[c] > 0.0 && mean[c].abs() <= 4.0 * se[c],
                    "{mode} spp {spp} pixel {p:?} channel {c}: mean − grid:1 = {mean:?}, σ̂ {se:?}"
                );
            }
        }
    }
}

#[test]
fn monte_carlo_modes_meet_grid_1_per_pixel() {
    // one sample per pixel: the hero wavelength is uniform on its 1/N cell, independent per run
    check_pixels(&[
        (SpectralMode::Hero { n: 4 }, 1, 40_000),
        (SpectralMode::Visible { n: 4 }, 1, 40_000),
        (SpectralMode::Hero { n: 16 }, 1, 10_000),
        (SpectralMode::Visible { n: 1 }, 1, 40_000),
    ]);
}

#[test]
fn stratified_monte_carlo_modes_meet_grid_1_per_pixel() {
    // several samples per pixel: the hero wavelength is stratified across them
    check_pixels(&[(SpectralMode::Hero { n: 4 }, 4, 1500), (SpectralMode::Visible { n: 3 }, 8, 800)]);
}

fn rgb(sc: &Scene) -> Vec<[f32; 3]> {
    render::render(sc, &RenderOptions::default()).unwrap().film.to_image(false, false, vec![]).rgb
}

fn delta_e(w: u32, h: u32, reference: &[[f32; 3]], test: &[[f32; 3]]) -> DeltaEStats {
    let (w, h) = (w as usize, h as usize);
    image_delta_e(RgbImageView::new(w, h, reference), RgbImageView::new(w, h, test)).unwrap()
}

/// The mean ΔE00 of a small default-scene image against the exact answer falls as 1/√spp (a
/// factor 2 per 4× spp; measured 1.78 to 2.66) down to 1024 spp, where a bias of the size a
/// wavelength error makes (mean ΔE00 0.14 on the full image) would show as a floor. The
/// reference is `auto`, asserted here to be `grid:1` (at 16 spp: rel. RMSE 2e-7).
#[test]
fn monte_carlo_image_error_falls_with_spp() {
    let (w, h) = (24, 14);
    let mut sc = default_scene(w, h);
    sc.settings.spp = 16;
    sc.settings.spectral = SpectralMode::Grid { step: 1 };
    let grid = rgb(&sc);
    sc.settings.spectral = SpectralMode::Auto;
    let auto = delta_e(w, h, &grid, &rgb(&sc));
    assert!(auto.mean < 1e-4 && auto.rel_rmse < 1e-6, "auto vs grid:1: {auto}");
    // (mode, mean ΔE00 allowed at 1024 spp: measured 0.161 and 0.057)
    for (mode, last) in [(SpectralMode::Hero { n: 4 }, 0.2), (SpectralMode::Visible { n: 4 }, 0.075)] {
        let mut means = Vec::new();
        for spp in [16, 64, 256, 1024] {
            sc.settings.spp = spp;
            sc.settings.spectral = mode;
            let mc = rgb(&sc);
            sc.settings.spectral = SpectralMode::Auto;
            let d = delta_e(w, h, &rgb(&sc), &mc);
            println!("{mode} spp {spp:4}: {d}");
            assert!(d.lit > 250, "{d}");
            means.push(d.mean);
        }
        for k in 1..means.len() {
            assert!(
                means[k - 1] >= 1.6 * means[k],
                "{mode}: mean ΔE00 {means:?} at 16, 64, 256, 1024 spp does not fall as 1/√spp"
            );
        }
        assert!(means[3] <= last, "{mode}: mean ΔE00 {:.3} at 1024 spp (allowed {last})", means[3]);
    }
}

/// Kensler's CMJ puts sample s at `x = (i + (σ_y + ξ_x)/k)/m`, `y = (j + (σ_x + ξ_y)/m)/k` on an
/// m × k grid: its in-cell offsets `(ξ_x, ξ_y) = frac(m·k·(x, y))` must be independent
/// uniforms. One stream for both (ξ_x = ξ_y) keeps every 1-D stratification intact and puts all
/// offsets on the diagonal; here, over 10⁴ pixels: Pearson |r| ≤ 4/√N, and the star
/// discrepancy over anchored boxes `[0, a) × [0, b)` on a 1/32 grid ≤ 3/√N (an iid uniform
/// set of N points measures ≈ 1/√N; one on the diagonal 0.25).
#[test]
fn pixel_jitter_offsets_are_independent_in_2d() {
    use prism::render::sampler::pixel_position;
    for n in [16u32, 12, 7] {
        let m = (n as f64).sqrt().floor() as u32;
        let k = n.div_ceil(m);
        let mk = (m * k) as f64;
        let mut pts = Vec::new();
        for pixel in 0..10_000u64 {
            for s in 0..n {
                let (x, y) = pixel_position(11, pixel, s, n);
                pts.push(((x * mk).fract(), (y * mk).fract()));
            }
        }
        let nf = pts.len() as f64;
        let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / nf, pts.iter().map(|p| p.1).sum::<f64>() / nf);
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for &(u, v) in &pts {
            sxy += (u - mx) * (v - my);
            sxx += (u - mx) * (u - mx);
            syy += (v - my) * (v - my);
        }
        let r = sxy / (sxx * syy).sqrt();
        // counts on a 32 × 32 grid, summed into anchored boxes
        const G: usize = 32;
        let mut cells = [[0u32; G]; G];
        for &(u, v) in &pts {
            cells[((u * G as f64) as usize).min(G - 1)][((v * G as f64) as usize).min(G - 1)] += 1;
        }
        let mut disc = 0.0f64;
        let mut col = [0u32; G];
        for a in 0..G {
            let mut acc = 0u32;
            for b in 0..G {
                col[b] += cells[a][b];
                acc += col[b];
                let area = (a + 1) as f64 * (b + 1) as f64 / (G * G) as f64;
                disc = disc.max((acc as f64 / nf - area).abs());
            }
        }
        println!(
            "n = {n}: {} offsets, correlation {r:+.2e}, star discrepancy {disc:.2e} (1/√N = {:.1e})",
            pts.len(),
            1.0 / nf.sqrt()
        );
        assert!(r.abs() <= 4.0 / nf.sqrt(), "n = {n}: in-cell offsets correlate: r = {r}");
        assert!(
            disc <= 3.0 / nf.sqrt(),
            "n = {n}: in-cell offsets are not uniform in 2-D: discrepancy {disc}"
        );
    }
}
