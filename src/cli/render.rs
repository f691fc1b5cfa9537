//! `prism render SCENE -o OUT [--width W --height H] [--spp N] [--spectral MODE] [--seed S]
//! [-t T] [--quiet] [--stats FILE.json] [--half] [--exposure EV | --auto-exposure] [--png16]
//! [--xyz] [--alpha] [-D NAME=VALUE]`: the output extension (.exr or .png) picks the format;
//! SCENE `-` reads standard input and `-o -` writes the image to standard output
//! (`--format-out png|exr`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use prism::error::{Error, InputError};
use prism::output::{self, Format, WriteOptions};
use prism::render::{self, RenderOptions};
use prism::scene::SpectralMode;

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub input: super::scene_input::SceneArgs,
    /// Output image (.exr: linear sRGB float; .png: sRGB 8-bit); `-` writes to standard output
    /// in the format --format-out names. May be left out with --spectral-exr.
    #[arg(short = 'o', long = "output", required_unless_present = "spectral_exr")]
    pub output: Option<PathBuf>,
    /// Image format when writing to standard output (`-o -`).
    #[arg(long, value_enum)]
    pub format_out: Option<super::image_out::OutFormat>,
    /// Override the image width (alone: the height follows the scene's aspect ratio).
    #[arg(long)]
    pub width: Option<u32>,
    /// Override the image height (alone: the width follows the scene's aspect ratio).
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel.
    #[arg(long)]
    pub spp: Option<u32>,
    /// Spectral mode: auto (default), grid:Δλ (1, 2, 5, 10, 20), hero:N, visible:N, quadrature:K,
    /// or the comparison modes rgb (RGB rendering as Mitsuba 3's scalar_rgb does it) and rgb:point.
    #[arg(long)]
    pub spectral: Option<String>,
    /// Random seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(short = 't', long)]
    pub threads: Option<usize>,
    /// No progress bar and no summary.
    #[arg(long)]
    pub quiet: bool,
    /// Write counters and timings (rays, BRDF evaluations, seconds per stage) as JSON.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// EXR: half floats (values clamp at 65504).
    #[arg(long)]
    pub half: bool,
    /// PNG only: scale the image by 2^EV before clipping to [0, 1] and sRGB encoding (default 0).
    /// EXR files keep the rendered radiometric values and refuse it; use `prism convert`.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "auto_exposure")]
    pub exposure: Option<f64>,
    /// PNG only: pick the exposure that maps the 99th percentile of the lit pixels' luminance
    /// to white (printed as a note and stored in the metadata as prism:exposure_ev).
    #[arg(long)]
    pub auto_exposure: bool,
    /// PNG: 16 bits per channel.
    #[arg(long)]
    pub png16: bool,
    /// EXR: add an XYZ.X/Y/Z layer.
    #[arg(long)]
    pub xyz: bool,
    /// Add an alpha (coverage) channel.
    #[arg(long)]
    pub alpha: bool,
    /// Tile edge in pixels (does not change the image).
    #[arg(long, default_value_t = 32)]
    pub tile: u32,
    /// Instructions of the lane kernels: `auto` (AVX2 where the CPU has it) or `baseline`
    /// (SSE2 on x86-64). The image has the same bits either way; `--stats` says which ran.
    #[arg(long, value_enum, default_value_t = Simd::Auto)]
    pub simd: Simd,
    #[command(flatten)]
    pub spectral_exr: super::spectral_exr::SpectralExrArgs,
}

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}

/// `-o` and `--stats`, checked before any work: folders, not a folder, distinct from each other
/// and from the scene (the scene's other inputs are compared once it is read).
fn check_outputs(a: &RenderArgs) -> Result<Vec<(&'static str, PathBuf)>, Error> {
    let mut outputs = Vec::new();
    if let Some(o) = a.output.as_ref().filter(|o| o.as_os_str() != "-") {
        outputs.push(("--output", output::paths::check_file("--output", o)?));
    }
    if let Some(p) = &a.spectral_exr.spectral_exr {
        outputs.push(("--spectral-exr", output::paths::check_file("--spectral-exr", p)?));
    }
    if let Some(p) = &a.stats {
        outputs.push(("--stats", output::paths::check_file("--stats", p)?));
    }
    output::paths::check_distinct(&outputs, std::slice::from_ref(&a.input.scene))?;
    Ok(outputs)
}

pub fn run(a: RenderArgs) -> Result<(), Error> {
    let bins = a.spectral_exr.grid()?;
    let dest = Destination::of(&a)?;
    check_flags(&a, dest.format)?;
    let outputs = check_outputs(&a)?;
    let t = Instant::now();
    let (mut sc, notes) = a.input.load()?;
    output::paths::check_distinct(&outputs, &super::inputs_of(&a.input.scene, &sc))?;
    notes.iter().filter(|_| !a.quiet).for_each(|n| eprintln!("note: {n}"));
    prism::render::warnings::before(&sc).iter().for_each(|w| eprintln!("warning: {w}"));
    let load_s = t.elapsed().as_secs_f64();
    apply_overrides(&a, &mut sc)?;
    if let Some(g) = &bins {
        prism::render::spectral_film::check(&sc, g)?;
    }
    let mut out = render_scene(&a, &sc, bins.as_ref())?;
    out.stats.seconds.load = load_s;
    let t = Instant::now();
    write_outputs(&a, &dest, &sc, &out)?;
    out.stats.seconds.write = t.elapsed().as_secs_f64();
    if let Some(p) = &a.stats {
        let json = out.stats.to_json();
        output::atomic_write(p, |tmp| std::fs::write(tmp, json.as_bytes()).map_err(|e| Error::write(p, e)))?;
    }
    if !a.quiet {
        summary(&a, &dest, &sc, &out.stats);
    }
    Ok(())
}

/// Where the image goes: a file (format from its extension), standard output (`-o -`), or
/// nowhere (only `--spectral-exr`).
struct Destination {
    path: PathBuf,
    format: Format,
    to_stdout: bool,
}

impl Destination {
    fn of(a: &RenderArgs) -> Result<Self, Error> {
        let path = a.output.clone().unwrap_or_else(|| PathBuf::from("-"));
        let format = match &a.output {
            Some(o) => super::image_out::out_format(o, a.format_out)?,
            None => Format::Exr,
        };
        let to_stdout = a.output.is_some() && path.as_os_str() == "-";
        if to_stdout && std::io::stdout().is_terminal() {
            return Err(bad(
                "--output",
                "refusing to write an image to a terminal; redirect standard output".into(),
            ));
        }
        Ok(Destination { path, format, to_stdout })
    }
}

/// Flags that only apply to one output format, and the exposure's range.
fn check_flags(a: &RenderArgs, format: Format) -> Result<(), Error> {
    if let Some(ev) = a.exposure.filter(|ev| !ev.is_finite() || ev.abs() > 64.0) {
        return Err(bad("--exposure", format!("exposure {ev} EV must be finite and within ±64")));
    }
    if (a.exposure.is_some() || a.auto_exposure) && format != Format::Png {
        return Err(bad(
            "--exposure",
            "--exposure and --auto-exposure apply to .png outputs (an EXR keeps the rendered values; `prism convert IN.exr OUT.png --exposure EV` makes a display copy)".into(),
        ));
    }
    if (a.half || a.xyz) && format != Format::Exr {
        return Err(bad("--half/--xyz", "--half and --xyz apply to .exr outputs".into()));
    }
    if a.png16 && format != Format::Png {
        return Err(bad("--png16", "--png16 applies to .png outputs".into()));
    }
    Ok(())
}

/// The command line's `--spp`, `--spectral`, `--seed`, size, thread and tile overrides.
fn apply_overrides(a: &RenderArgs, sc: &mut prism::scene::Scene) -> Result<(), Error> {
    if let Some(spp) = a.spp {
        if spp == 0 || spp > 1 << 20 {
            return Err(bad("--spp", format!("spp {spp} must be in 1..=1048576")));
        }
        sc.settings.spp = spp;
    }
    if let Some(m) = &a.spectral {
        sc.settings.spectral = SpectralMode::parse(m).map_err(|e| Error::Input(e.in_file("--spectral")))?;
    }
    if let Some(s) = a.seed {
        sc.settings.seed = s;
    }
    if a.threads == Some(0) {
        return Err(bad("--threads", "--threads must be at least 1".into()));
    }
    if a.tile == 0 {
        return Err(bad("--tile", "--tile must be at least 1".into()));
    }
    super::resize(sc, a.width, a.height, 1 << 16)
}

/// Renders with a progress bar on a terminal, then prints the warnings the counters raise.
fn render_scene(
    a: &RenderArgs,
    sc: &prism::scene::Scene,
    bins: Option<&prism::plan::bins::BinGrid>,
) -> Result<render::RenderOutput, Error> {
    let show = !a.quiet && std::io::stderr().is_terminal();
    let bar = show.then(|| super::progress::bar(sc, a.tile));
    // Workers finish tiles in any order: each adds one (`inc`), so the count never goes back.
    let progress = |_done: usize, _total: usize| {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let threads = super::threads(a.threads);
    prism::simd::set_baseline_only(a.simd == Simd::Baseline);
    let opts = RenderOptions { threads, tile: a.tile, progress: Some(&progress) };
    let out = render::render_with_bins(sc, &opts, bins)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if !a.quiet {
        out.notes.iter().for_each(|n| eprintln!("note: {n}"));
    }
    prism::render::warnings::after(sc, &out.stats).iter().for_each(|w| eprintln!("warning: {w}"));
    Ok(out)
}

/// The image (with its metadata and exposure) and the spectral EXR, each written atomically.
fn write_outputs(
    a: &RenderArgs,
    dest: &Destination,
    sc: &prism::scene::Scene,
    out: &render::RenderOutput,
) -> Result<(), Error> {
    let mut metadata = vec![
        ("prism:version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ("prism:scene".to_string(), a.input.display()),
        ("prism:seed".to_string(), sc.settings.seed.to_string()),
        ("prism:spectral".to_string(), sc.settings.spectral.to_string()),
        ("prism:spp".to_string(), sc.settings.spp.to_string()),
        ("prism:plan_hash".to_string(), out.stats.plan_hash.clone()),
    ];
    let mut img = out.film.to_image(a.alpha, a.xyz, Vec::new());
    let exposure_ev = match a.exposure {
        Some(ev) => ev,
        None if a.auto_exposure => output::exposure::auto_exposure_ev(&img),
        None => 0.0,
    };
    if a.auto_exposure && !a.quiet {
        eprintln!("note: auto exposure {exposure_ev:+.2} EV");
    }
    if dest.format == Format::Png {
        metadata.push(("prism:exposure_ev".to_string(), exposure_ev.to_string()));
        dim_warning(sc, &out.stats, &img, exposure_ev, a.png16);
    }
    img.metadata = metadata;
    let wopts = WriteOptions { half: a.half, exposure_ev, png16: a.png16 };
    if let (Some(p), Some(film)) = (&a.spectral_exr.spectral_exr, &out.spectral) {
        let preview = out.film.to_image(false, false, img.metadata.clone());
        output::spectral_exr::write(&preview, film, p)?;
    }
    let rep = if a.output.is_none() {
        output::WriteReport::default()
    } else if dest.to_stdout {
        super::image_out::write_stdout(&img, dest.format, &wopts)?
    } else {
        output::write(&img, &dest.path, &wopts)?
    };
    if rep.clamped_to_half > 0 {
        eprintln!(
            "warning: {} values exceeded the half-float range and were clamped to ±65504",
            rep.clamped_to_half
        );
    }
    Ok(())
}

/// The one-line summary on standard error.
fn summary(a: &RenderArgs, dest: &Destination, sc: &prism::scene::Scene, s: &render::Stats) {
    let name = if dest.to_stdout {
        "<stdout>".to_string()
    } else {
        a.output
            .as_ref()
            .or(a.spectral_exr.spectral_exr.as_ref())
            .map_or(String::new(), |p| p.display().to_string())
    };
    eprintln!(
        "{}: {}×{} {} spp {} in {:.3} s ({} camera rays, {} shadow rays, {} per-λ evaluations)",
        name,
        sc.camera.width,
        sc.camera.height,
        s.spp,
        s.spectral_mode,
        s.seconds.render,
        s.camera_rays,
        s.shadow_rays,
        s.shading.per_wavelength_evaluations
    );
}

/// (`docs/limits.md`): too little light for the exposure, usually a light's power in W.
fn dim_warning(
    sc: &prism::scene::Scene,
    stats: &render::Stats,
    img: &output::LinearImage,
    ev: f64,
    png16: bool,
) {
    if stats.camera_hits == 0 {
        return;
    }
    if let Some(max) = output::exposure::black_in_png(img, ev, png16) {
        eprintln!(
            "warning: {}: every pixel of the PNG is black at {ev:+} EV (the brightest value is {max:.3e}; light power is in W, conventions §2) (hint: --auto-exposure, or more light)",
            sc.source
        );
    }
}

/// `--simd`: which copies of the lane kernels run ([`prism::simd`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Simd {
    /// The widest this CPU has (AVX2 on most x86-64 CPUs).
    Auto,
    /// The target's baseline (SSE2 on x86-64), for comparison.
    Baseline,
}
