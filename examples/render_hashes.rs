//! Renders scenes in every spectral mode and prints a hash of each image's pixels (the film's
//! f64 XYZ and coverage bits, no file metadata), one line per (scene, mode): the evidence that a
//! refactoring leaves every render bit-identical (`tools/refactor/render_hashes.sh`).
//!
//! `cargo run --release --example render_hashes -- [--width W] [--spp N] [--simd-baseline] SCENE...`
//!
//! `--simd-baseline` renders with the lane kernels' baseline copies (`prism::simd`): its lines
//! must equal the default's.

use std::hash::Hasher;

use prism::render::{RenderOptions, render};
use prism::scene::SpectralMode;

const MODES: &[&str] =
    &["auto", "grid:1", "grid:5", "hero:4", "visible:8", "quadrature:6", "rgb", "rgb:point"];

/// FNV-1a over 64-bit words: stable across Rust versions (unlike `DefaultHasher`).
struct Fnv(u64);

impl Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ *b as u64).wrapping_mul(0x0000_0100_0000_01B3);
        }
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut take = |flag: &str, default: u32| -> u32 {
        match args.iter().position(|a| a == flag) {
            Some(i) => {
                let v = args[i + 1].parse().expect("a number");
                args.drain(i..=i + 1);
                v
            }
            None => default,
        }
    };
    let (width, spp) = (take("--width", 48), take("--spp", 4));
    if let Some(i) = args.iter().position(|a| a == "--simd-baseline") {
        args.remove(i);
        prism::simd::set_baseline_only(true);
    }
    for path in &args {
        for mode in MODES {
            let line = match hash_one(path, mode, width, spp) {
                Ok(h) => format!("{h:016x}"),
                Err(e) => format!("error: {e}"),
            };
            println!("{path} {mode} {line}");
        }
    }
}

fn hash_one(path: &str, mode: &str, width: u32, spp: u32) -> Result<u64, String> {
    let (mut sc, _) = prism::scene::mitsuba::load_any(path.as_ref(), &[]).map_err(|e| e.to_string())?;
    sc.settings.spectral = SpectralMode::parse(mode).map_err(|e| e.to_string())?;
    sc.settings.spp = spp;
    let h = ((width as f64) * sc.camera.height as f64 / sc.camera.width as f64).round().max(1.0) as u32;
    sc.camera.width = width;
    sc.camera.height = h;
    let out = render(&sc, &RenderOptions::default()).map_err(|e| e.to_string())?;
    let mut fnv = Fnv(0xCBF2_9CE4_8422_2325);
    for (v, a) in out.film.xyz.iter().zip(&out.film.alpha) {
        for w in [v.x, v.y, v.z, *a] {
            fnv.write_u64(w.to_bits());
        }
    }
    Ok(fnv.finish())
}
