//! The direct-lighting renderer: camera rays, point/directional lights with shadow rays, the
//! lecture's attenuation and ambient terms, spectral integration per the scene's mode, a
//! stratified film with box or Gaussian reconstruction, parallel over tiles.
//!
//! Determinism (conventions §4): every random number is keyed by (seed, pixel, sample,
//! dimension) and every pixel is reduced in a fixed order, so the image does not depend on the
//! thread count or the tile size.

pub mod direct;
pub mod direct_env;
pub mod emitter_hits;
pub mod env_distribution;
pub mod env_light;
pub mod estimator;
pub mod film;
pub mod integrator;
pub mod mirror;
pub mod pattern_cache;
pub mod rgb;
pub mod sampler;
pub mod shading;
pub mod spectral;
pub mod spectral_film;
pub mod stats;
pub mod texturing;
pub mod warnings;
pub mod world;

use std::time::Instant;

use glam::DVec3;
use rayon::prelude::*;

pub use film::Film;
pub use stats::Stats;

use crate::error::{Error, InputError};
use crate::scene::{Filter, Scene};

/// How to run a render (not part of the scene).
#[derive(Clone, Copy)]
pub struct RenderOptions<'a> {
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Tile edge in pixels.
    pub tile: u32,
    /// Called after each finished tile with (done, total).
    pub progress: Option<&'a (dyn Fn(usize, usize) + Sync)>,
}

impl Default for RenderOptions<'_> {
    fn default() -> Self {
        RenderOptions { threads: None, tile: 32, progress: None }
    }
}

/// A finished render.
#[derive(Debug)]
pub struct RenderOutput {
    /// The image (XYZ and coverage).
    pub film: Film,
    /// Counters and timings (`--stats`).
    pub stats: Stats,
    /// The spectral bins, when asked for ([`render_with_bins`]).
    pub spectral: Option<spectral_film::SpectralFilm>,
    /// What the plan shows that the image may not ([`warnings::plan_notes`]).
    pub notes: Vec<String>,
}

/// Bytes per pixel a render holds at its peak: the larger of
/// * during the render: the film (XYZ f64 × 3 + coverage f64 = 32 B; each finished tile is put
///   on it at once, so only one tile per worker is held besides) = 32 B;
/// * while writing an EXR with `--xyz --alpha`: the film (32 B), the output image (RGB, XYZ
///   and alpha f32 = 28 B) and the writer's per-channel planes (7 × f32 = 28 B) = 88 B.
///
/// Measured peak RSS (`/usr/bin/time -f %M`, 1000² and 2000² px, the slope between them):
/// 88.1 B/px for `.exr --xyz --alpha`; for a plain `.exr` 64.3 B/px while finished tiles were
/// collected before being put on the film, 55.8 B/px since each goes onto it at once (the peak
/// is now the write: film 32 B + image 12 B + planes 12 B).
pub const PEAK_BYTES_PER_PIXEL: u64 = 88;

/// Bytes the process holds besides the image buffers (binary, tables, BVH of a small scene):
/// the measured intercept is about 14 MiB.
pub const BASE_BYTES: u64 = 16 << 20;

/// Bytes a render of `w × h` pixels holds at its peak, for the memory check (see
/// [`PEAK_BYTES_PER_PIXEL`]). The estimate is printed when a render is refused.
pub fn memory_estimate(width: u32, height: u32) -> u64 {
    BASE_BYTES + width as u64 * height as u64 * PEAK_BYTES_PER_PIXEL
}

/// Memory the system can give us (Linux `MemAvailable`; 8 GiB if unknown).
pub fn memory_available() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(8 << 30, |kb| kb * 1024)
}

fn gib(b: u64) -> f64 {
    b as f64 / (1u64 << 30) as f64
}

/// Render `scene` to an XYZ film in memory (with `--stats`'s counters and timings).
///
/// A scene lit only by ambient light renders k_a·L_a exactly: a sphere of albedo 0.4 (k_a
/// defaults to it) under `luminous_scale = 0.5` of D65 has Y = 0.2, the black background 0.
///
/// ```
/// use prism::render::{render, RenderOptions};
///
/// let text = r#"
/// [camera]
/// position = [0, 0, 5]
/// look_at = [0, 0, 0]
/// resolution = [9, 9]
///
/// [ambient]
/// luminous_scale = 0.5
///
/// [materials.grey]
/// model = "lambert"
/// albedo = 0.4
///
/// [[objects]]
/// shape = "sphere"
/// radius = 1
/// material = "grey"
/// "#;
/// let scene = prism::scene::toml_format::parse("doc.toml", text, std::path::Path::new(".")).unwrap();
/// let out = render(&scene, &RenderOptions::default()).unwrap();
/// assert!((out.film.at(4, 4).y - 0.2).abs() < 1e-9);
/// assert_eq!(out.film.at(0, 0).y, 0.0);
/// ```
pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<RenderOutput, Error> {
    render_with_bins(scene, opts, None)
}

/// [`render`], and with `bins` also the spectral film of those bins (rendered after the XYZ
/// film, which stays what [`render`] gives; `render::spectral_film`).
pub fn render_with_bins(
    scene: &Scene,
    opts: &RenderOptions,
    bins: Option<&crate::plan::bins::BinGrid>,
) -> Result<RenderOutput, Error> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    check_memory(scene)?;
    let mut stats = Stats {
        width: w,
        height: h,
        spp: scene.settings.spp,
        spectral_mode: scene.settings.spectral.describe(),
        tables_loaded: scene.tables_loaded.clone(),
        simd: crate::simd::level().name().into(),
        ..Default::default()
    };

    let t = Instant::now();
    let mut world = world::build(scene)?;
    stats.seconds.bvh = world.stats().bvh_seconds;
    stats.bvh_built = world.stats().bvh_built;
    stats.skipped.bvh = u64::from(!world.stats().bvh_built);
    stats.degenerate_primitives_skipped = world.stats().degenerate_primitives_skipped as u64;
    stats.bad_normal_primitives_skipped = world.stats().bad_normal_primitives_skipped as u64;
    let t_world = t.elapsed().as_secs_f64();

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Internal(format!("thread pool: {e}")))?;
    stats.threads = pool.current_num_threads();

    // planned inside the pool: creating a BRDF may share integrals out over its threads
    let t = Instant::now();
    let plan = pool
        .install(|| crate::plan::Plan::build(scene))
        .map_err(|e| Error::Input(e.in_file(scene.source.clone())))?;
    stats.seconds.plan = t.elapsed().as_secs_f64();
    stats.plan_hash = plan.hash.clone();
    stats.sphere_tessellation_segments = plan.sphere_segments.unwrap_or(0);
    world.set_hit_needs(plan.hit_needs);
    let notes = warnings::plan_notes(scene, &plan);

    // built inside the pool: the precompute's tables share their nodes out over its threads
    let t = Instant::now();
    let ctx = pool.install(|| integrator::Context::new(scene, &world, &plan))?;
    stats.seconds.precompute = t.elapsed().as_secs_f64() + (t_world - stats.seconds.bvh).max(0.0);
    ctx.fill_precompute_stats(&mut stats);

    let t = Instant::now();
    let (film, counters) = render_tiles(&ctx, &pool, opts, w, h);
    stats.seconds.render = t.elapsed().as_secs_f64();
    add_counters(&mut stats, &counters);
    check_range(&film, scene)?;
    let spectral = bins.map(|g| spectral_film::render(&ctx, g, &pool, &mut stats)).transpose()?;
    Ok(RenderOutput { film, stats, spectral, notes })
}

/// Refuses an image whose film would not fit in the memory available (bad input, exit 2).
fn check_memory(scene: &Scene) -> Result<(), Error> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let need = memory_estimate(w, h);
    let avail = memory_available();
    if need > avail {
        return Err(Error::Input(
            InputError::msg(format!(
                "a {w}×{h} image needs about {:.1} GiB, more than the {:.1} GiB of memory available",
                gib(need),
                gib(avail)
            ))
            .in_file(scene.source.clone())
            .with_hint("lower the resolution"),
        ));
    }
    Ok(())
}

/// Renders every tile of a `w`×`h` image on `pool` and gathers them into one film.
fn render_tiles(
    ctx: &integrator::Context,
    pool: &rayon::ThreadPool,
    opts: &RenderOptions,
    w: u32,
    h: u32,
) -> (Film, stats::Counters) {
    let tile = opts.tile.max(1);
    let tiles: Vec<(u32, u32)> = (0..h.div_ceil(tile))
        .flat_map(|ty| (0..w.div_ceil(tile)).map(move |tx| (tx * tile, ty * tile)))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // Tiles are handed out one at a time (`with_max_len(1)`: an idle worker steals single tiles,
    // so no thread waits on a fixed half of the image), and each finished tile goes straight
    // onto the film: the image is held once, plus one tile per worker. Tiles are disjoint and
    // the counters are integers, so the order they finish in changes no bit.
    let sink = std::sync::Mutex::new((Film::new(w as usize, h as usize), stats::Counters::default()));
    pool.install(|| {
        tiles.par_iter().with_max_len(1).for_each(|&(x0, y0)| {
            let (tr, c) = film::render_tile(ctx, x0, y0, tile.min(w - x0), tile.min(h - y0));
            {
                let mut g = sink.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                g.0.put_tile(&tr);
                g.1 += c;
            }
            if let Some(p) = opts.progress {
                p(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, tiles.len());
            }
        })
    });
    sink.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The pixel loop's counters, into the `--stats` record.
fn add_counters(stats: &mut Stats, counters: &stats::Counters) {
    stats.camera_rays = counters.camera_rays;
    stats.shadow_rays = counters.shadow_rays;
    stats.skipped.shadow_rays = counters.skipped_shadow_rays;
    stats.skipped.ambient = counters.skipped_ambient;
    stats.skipped.htsg_spike = counters.skipped_spikes;
    stats.skipped.shadow_tests = counters.skipped_shadow_tests;
    stats.shading = counters.shading;
    stats.camera_hits = counters.camera_hits;
    stats.back_facing_hits = counters.back_facing_hits;
    stats.texture.lookups = counters.texture_lookups;
    stats.texture.instances = counters.texture_instances;
}

/// Largest |XYZ| component a pixel may have: f32's maximum over 8, the margin for the XYZ → RGB
/// matrices of every output space (row sums ≤ 5.3), so that no written value overflows f32.
pub const MAX_PIXEL: f64 = f32::MAX as f64 / 8.0;

/// The overflow policy (docs/stability.md, conventions §4: no Inf or NaN is ever written):
/// a render whose pixels leave the f32 range is refused as bad input (exit 2) with the largest
/// value and the strongest light named, never written black or as Inf. A NaN in a render
/// that did not overflow is a bug (an internal error).
fn check_range(film: &Film, scene: &Scene) -> Result<(), Error> {
    let (mut largest, mut nan) = (0.0f64, false);
    for p in &film.xyz {
        nan |= p.is_nan();
        largest = largest.max(p.abs().max_element());
    }
    if !(largest > MAX_PIXEL) {
        if nan {
            return Err(Error::Internal("the render produced a non-finite pixel".into()));
        }
        return Ok(());
    }
    let strongest = scene.lights.iter().enumerate().max_by(|a, b| a.1.scale.total_cmp(&b.1.scale));
    let light = strongest.map_or(String::new(), |(i, l)| {
        format!("; the strongest is light {} at scale {:.3e}", i + 1, l.scale)
    });
    Err(Error::Input(
        InputError::msg(format!(
            "the image overflows 32-bit floats: a pixel reaches {largest:.3e} (the limit is {MAX_PIXEL:.3e}){light}"
        ))
        .with_hint("lower the lights' intensity; prism never writes Inf or clips silently"),
    ))
}

/// Gaussian filter radius in pixels (Mitsuba: 4σ with σ = 0.5).
pub const GAUSSIAN_RADIUS: f64 = 2.0;
/// Gaussian σ in pixels.
pub const GAUSSIAN_SIGMA: f64 = 0.5;

/// Mitsuba 3's `gaussian` weight at offset `d` (pixels) from a pixel centre, per axis:
/// `exp(−d²/(2σ²)) − exp(−r²/(2σ²))`, clamped at 0.
pub fn gaussian_weight(d: f64) -> f64 {
    let s2 = 2.0 * GAUSSIAN_SIGMA * GAUSSIAN_SIGMA;
    ((-d * d / s2).exp() - (-GAUSSIAN_RADIUS * GAUSSIAN_RADIUS / s2).exp()).max(0.0)
}

/// The filter's reach beyond a pixel, in whole pixels.
pub fn filter_apron(f: Filter) -> u32 {
    match f {
        Filter::Box => 0,
        Filter::Gaussian => GAUSSIAN_RADIUS.ceil() as u32,
    }
}

/// XYZ → linear sRGB for a film value.
pub fn to_linear_srgb(xyz: DVec3) -> DVec3 {
    crate::colour::srgb::xyz_to_linear_srgb(xyz)
}
