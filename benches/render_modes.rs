//! Render time of the default scene at 512² per spectral mode, with the error of
//! each mode against same-samples `grid:1` (conventions §5). Prints a table.
//!
//! `cargo bench --bench render_modes [-- --size 512 --spp 4 --runs 3]`

use std::time::Instant;

use prism::colour::image::{RgbImageView, image_delta_e};
use prism::render::{self, RenderOptions};
use prism::scene::{self, SpectralMode};

fn arg(name: &str, default: u32) -> u32 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let size = arg("--size", 512);
    let spp = arg("--spp", 4);
    let runs = arg("--runs", 3).max(1);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/default.toml");
    let mut sc = scene::load(&path).expect("default scene");
    sc.camera.width = size;
    sc.camera.height = size;
    sc.settings.spp = spp;
    let modes = [
        "grid:1",
        "auto",
        "grid:5",
        "grid:10",
        "quadrature:16",
        "hero:4",
        "hero:8",
        "visible:4",
        "visible:8",
    ];
    println!(
        "default scene {size}x{size}, {spp} spp, {} threads, median of {runs} (seconds.render)",
        rayon::current_num_threads()
    );
    println!(
        "{:<14} {:>10} {:>16} {:>12} {:>10} {:>10}",
        "mode", "seconds", "per-λ evals", "ΔE00 mean", "p99", "max"
    );
    let mut reference = None;
    for m in modes {
        sc.settings.spectral = SpectralMode::parse(m).unwrap();
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..runs {
            let t = Instant::now();
            let out = render::render(&sc, &RenderOptions::default()).expect("render");
            let wall = t.elapsed().as_secs_f64();
            times.push(out.stats.seconds.render.min(wall));
            last = Some(out);
        }
        times.sort_by(f64::total_cmp);
        let out = last.unwrap();
        let img = out.film.to_image(false, false, vec![]);
        if reference.is_none() {
            reference = Some(img.clone());
        }
        let r = reference.as_ref().unwrap();
        let d = image_delta_e(
            RgbImageView::new(r.width, r.height, &r.rgb),
            RgbImageView::new(img.width, img.height, &img.rgb),
        )
        .expect("same size");
        println!(
            "{:<14} {:>10.3} {:>16} {:>12.5} {:>10.5} {:>10.5}",
            m,
            times[times.len() / 2],
            out.stats.shading.per_wavelength_evaluations,
            d.mean,
            d.p99,
            d.max
        );
    }
}
