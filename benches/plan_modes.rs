//! Spectral modes against the `rgb` baseline, on one thread:
//!
//! ```sh
//! cargo bench --bench plan_modes
//! ```
//!
//! * **per sample**: ns per camera sample of the whole direct-lighting path (`Context::sample`:
//!   camera ray, intersection, shadow rays, shading, ambient) over a pixel grid of the scene at
//!   4 spp: what a render costs per sample, without threads, tiles or the film;
//! * **shading**: ns per (shading point, light) of the shading alone, per material: the spectral
//!   estimator's `light_xyz` in each mode (`auto`'s precomputed terms, `rgb`'s three lanes, the
//!   per-wavelength rules; Monte Carlo modes draw their wavelengths per call, as a render does
//!   per sample), at 4096 random direction pairs in the upper hemisphere, light 0.
//!
//! Times are this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, so time the scheduler gives to
//! other processes on a shared machine does not count), best of 9 repetitions. `x rgb` is the
//! ratio to the `rgb` column of the same row. End-to-end render seconds (all threads, median of 5)
//! and Mitsuba's times come from `tools/bench/plan_vs_rgb.py`.

use std::hint::black_box;
use std::path::Path;

use glam::{DVec3, Vec3};
use prism::plan::Plan;
use prism::render::estimator::{Estimator, LightQuery};
use prism::render::integrator::{Context, LitLight};
use prism::render::spectral::Scratch;
use prism::render::stats::Counters;
use prism::scene::{self, Scene, SpectralMode};

const MODES: &[&str] = &["auto", "rgb", "grid:1", "grid:5", "hero:4", "visible:4"];
const REPS: usize = 9;
const PAIRS: usize = 4096;

/// This thread's CPU time, seconds.
fn thread_cpu_s() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

fn best_ns(reps: usize, per: usize, mut f: impl FnMut() -> f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    for _ in 0..reps {
        let t = thread_cpu_s();
        sink += f();
        best = best.min(thread_cpu_s() - t);
    }
    black_box(sink);
    best * 1e9 / per as f64
}

fn with_mode(base: &Scene, mode: &str) -> Scene {
    let mut sc = base.clone();
    sc.settings.spectral = SpectralMode::parse(mode).unwrap();
    sc
}

/// ns per camera sample through `Context::sample`.
fn per_sample(sc: &Scene) -> f64 {
    let world = prism::render::world::build(sc).unwrap();
    let plan = Plan::build(sc).unwrap();
    let ctx = Context::new(sc, &world, &plan).unwrap();
    let (w, h, spp) = (sc.camera.width, sc.camera.height, 4);
    best_ns(REPS, (w * h * spp) as usize, || {
        let mut scratch = ctx.scratch();
        let mut counters = Counters::default();
        let mut acc = DVec3::ZERO;
        for y in 0..h {
            for x in 0..w {
                for s in 0..spp {
                    acc += ctx.sample(x, y, s, &mut scratch, &mut counters).xyz;
                }
            }
        }
        acc.x
    })
}

fn pairs() -> Vec<(Vec3, Vec3)> {
    let mut u = 0.123_456_789f64;
    let mut next = || {
        u = (u * 997.0 + 0.618_033_988_75).fract();
        u
    };
    let mut dir = || {
        let (z, p) = (next().max(1e-3), next() * std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        Vec3::new((r * p.cos()) as f32, (r * p.sin()) as f32, z as f32)
    };
    (0..PAIRS).map(|_| (dir(), dir())).collect()
}

/// ns per (shading point, light) of material `m` under `sc`'s mode: the estimator's
/// `light_xyz` (Monte Carlo modes draw their wavelengths per call, as a render does per sample).
fn shading(sc: &Scene, m: usize, dirs: &[(Vec3, Vec3)]) -> f64 {
    let plan = Plan::build(sc).unwrap();
    let est = Estimator::new(sc, &plan).unwrap();
    let mut counters = Counters::default();
    let mut scratch = Scratch::default();
    best_ns(REPS, dirs.len(), || {
        dirs.iter()
            .enumerate()
            .map(|(k, &(wi, wo))| {
                let wl = est.wavelengths(sc, k as u64, 0, 1);
                let l = LitLight { light: 0, wi_l: wi, g: 1.0, distance: 1.0 };
                est.light_xyz(
                    sc,
                    LightQuery { material: m, brdf: plan.brdfs[m].as_ref(), light: &l, wo, texture: None },
                    &wl,
                    &mut scratch,
                    &mut counters,
                )
                .y
            })
            .sum()
    })
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenes = [
        ("lecture", root.join("scenes/lecture.toml"), (320, 180)),
        ("copper", root.join("tests/fixtures/mitsuba/rgb_copper.toml"), (256, 256)),
    ];
    let dirs = pairs();
    println!(
        "spectral modes vs rgb, one thread, CPU time, best of {REPS} (ns; x rgb = ratio to the rgb column)\n"
    );
    for (name, path, (w, h)) in &scenes {
        let mut base = scene::load(path).unwrap();
        base.camera.width = *w;
        base.camera.height = *h;
        println!("{name} ({}), {w}×{h} × 4 spp", path.strip_prefix(root).unwrap().display());
        let full: Vec<f64> = MODES.iter().map(|m| per_sample(&with_mode(&base, m))).collect();
        println!("  {:<28}{}", "", MODES.iter().map(|m| format!("{m:>16}")).collect::<String>());
        let row = |label: &str, v: &[f64]| {
            let r = v[1];
            let cells: String = v.iter().map(|x| format!("{:>9.1} {:>5.2}x", x, x / r)).collect();
            println!("  {label:<28}{cells}");
        };
        row("per sample (ns, x rgb)", &full);
        for (m, mat) in base.materials.iter().enumerate() {
            let v: Vec<f64> = MODES.iter().map(|mode| shading(&with_mode(&base, mode), m, &dirs)).collect();
            row(&format!("shade {} ({})", mat.name, mat.recipe.model.id), &v);
        }
        println!();
    }
}
