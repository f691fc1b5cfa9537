//! The render progress bar (stderr, only on a terminal): tiles done, samples per second and
//! the estimated time left.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};

use prism::scene::Scene;

/// A bar over the render's tiles. Workers call `inc(1)` per finished tile; the samples-per-
/// second figure is tiles per second × the mean samples per tile (pixels × spp / tiles).
pub fn bar(sc: &Scene, tile: u32) -> ProgressBar {
    let (w, h) = (sc.camera.width, sc.camera.height);
    let tile = tile.max(1);
    let tiles = u64::from(w.div_ceil(tile)) * u64::from(h.div_ceil(tile));
    let samples_per_tile = (f64::from(w) * f64::from(h) * f64::from(sc.settings.spp)) / tiles.max(1) as f64;
    let style = ProgressStyle::with_template(
        "{spinner} rendering [{bar:40}] {pos}/{len} tiles, {samples_per_s}, ETA {eta} ({elapsed})",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .with_key("samples_per_s", move |s: &ProgressState, out: &mut dyn std::fmt::Write| {
        let _ = write!(out, "{}", samples_per_second(s.per_sec() * samples_per_tile));
    });
    let b = ProgressBar::new(tiles);
    b.set_style(style);
    b
}

/// "12.3 M samples/s" (k, M or G).
pub fn samples_per_second(rate: f64) -> String {
    let (v, unit) = match rate {
        r if r >= 1e9 => (r / 1e9, "G "),
        r if r >= 1e6 => (r / 1e6, "M "),
        r if r >= 1e3 => (r / 1e3, "k "),
        r => (r, ""),
    };
    format!("{v:.1} {unit}samples/s")
}
