//! `prism report metals [--metals Cu,Ni,Au,Ag,Al] [--models LIST] [--light D65|A|FILE]
//! [--size PX] [--spp N] [--alpha A] [--sigma0 UM] [--threads T] [--no-convergence] -o DIR`:
//! the metal-highlight comparison report (`prism::report::metals`, docs/report-metals.md).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Subcommand};

use prism::error::{Error, InputError};
use prism::report::metals::{self, Column, Options, Setup};
use prism::scene::spectrum_spec::SpectrumContext;

/// `prism report …`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    #[command(subcommand)]
    kind: ReportKind,
}

#[derive(Subcommand, Debug)]
enum ReportKind {
    /// Metal highlights: the classic local-illumination models side by side against the spectral answer.
    Metals(MetalsArgs),
}

/// `prism report metals`.
#[derive(Args, Debug)]
pub struct MetalsArgs {
    /// Output directory (created if missing): index.html and its files.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Comma-separated metal ids (see `prism metals`).
    #[arg(long, default_value = "Cu,Ni,Au,Ag,Al")]
    metals: String,
    /// Comma-separated columns: phong, blinn-phong, ct-schlick-rgb, ct-spectral (always
    /// included: the reference), htsg.
    #[arg(long, default_value = "phong,blinn-phong,ct-schlick-rgb,ct-spectral,htsg")]
    models: String,
    /// The light's spectrum: an illuminant id (D65, A, …), blackbody:T or a .csv/.spd file.
    #[arg(long, default_value = "D65")]
    light: String,
    /// Side of each cell in pixels.
    #[arg(long, default_value_t = 96)]
    size: u32,
    /// Samples per pixel of each cell.
    #[arg(long, default_value_t = 4)]
    spp: u32,
    /// Beckmann roughness α of the microfacet models (the other models are mapped from it).
    #[arg(long, default_value_t = 0.25)]
    alpha: f64,
    /// HTSG rms height σ0 in µm (τ = √2·σ0/α).
    #[arg(long = "sigma0", default_value_t = 0.18)]
    sigma0_um: f64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Leave out the reference cell's error-against-run-time curve.
    #[arg(long)]
    no_convergence: bool,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    quiet: bool,
}

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}

fn options(a: &MetalsArgs) -> Result<Options, Error> {
    if a.size < 8 || a.size > 1024 {
        return Err(bad("--size", format!("{} must be in 8..=1024 pixels", a.size)));
    }
    if a.spp == 0 || a.spp > 1024 {
        return Err(bad("--spp", format!("{} must be in 1..=1024", a.spp)));
    }
    if !(a.alpha >= 0.05 && a.alpha <= 1.0) {
        return Err(bad("--alpha", format!("{} must be in [0.05, 1]", a.alpha)));
    }
    if !(a.sigma0_um > 0.0 && a.sigma0_um <= 5.0) {
        return Err(bad("--sigma0", format!("{} µm must be in (0, 5]", a.sigma0_um)));
    }
    if a.threads == Some(0) {
        return Err(bad("--threads", "--threads must be at least 1".into()));
    }
    prism::output::paths::check_output_dir("--output", &a.output)?;
    let metals: Vec<String> =
        a.metals.split(',').map(str::trim).filter(|m| !m.is_empty()).map(String::from).collect();
    let columns = Column::parse_list(&a.models).map_err(|e| Error::Input(e.in_file("--models")))?;
    let mut ctx = SpectrumContext::new(".");
    let (light, name) = ctx.parse_str(&a.light).map_err(|e| Error::Input(e.in_file("--light")))?;
    prism::scene::LightShape::new(name.clone(), &light).map_err(|e| Error::Input(e.in_file("--light")))?;
    Ok(Options {
        metals,
        columns,
        setup: Setup {
            alpha: a.alpha,
            sigma0_um: a.sigma0_um,
            light,
            light_name: name,
            size: a.size,
            spp: a.spp,
            threads: a.threads,
        },
        lobe_sigmas_um: [0.05, 0.18],
        convergence: !a.no_convergence,
    })
}

/// Run `prism report …`.
pub fn run(a: ReportArgs) -> Result<(), Error> {
    let ReportKind::Metals(a) = a.kind;
    let opts = options(&a)?;
    let t = Instant::now();
    let bar = (!a.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} report metals [{bar:40}] {pos}/{len} {elapsed_precise} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let mut progress = |done: usize, total: usize, what: &str| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
            b.set_message(what.to_string());
        }
    };
    let summary = metals::build(&opts, &a.output, &mut progress)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if !a.quiet {
        eprintln!(
            "report metals: {} rows × {} models in {:.1} s → {}",
            summary.rows.len(),
            summary.columns.len(),
            t.elapsed().as_secs_f64(),
            a.output.join("index.html").display()
        );
    }
    Ok(())
}
