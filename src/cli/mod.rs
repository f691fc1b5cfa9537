//! Subcommands, one file each, and the mapping of errors to exit codes.

mod brdf;
mod convergence;
mod diff;
mod fresnel;
mod plan;
mod render;
mod stability;
mod xyz;

use clap::{Parser, Subcommand};

use prism::Error;

/// prism: a spectral local-illumination renderer.
#[derive(Parser, Debug)]
#[command(name = "prism", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Error against render time per spectral mode (CSV, SVG plot, HTML report).
    Convergence(convergence::ConvergenceArgs),
    /// Compare two images by conventions §5 (ΔE00 over lit pixels, RMSE).
    Diff(diff::DiffArgs),
    /// Print the render plan of a scene: per-λ work, what is factored out, what is skipped.
    Plan(plan::PlanArgs),
    /// Render a scene to an EXR or PNG image.
    Render(render::RenderArgs),
    /// CIE XYZ, chromaticity, sRGB and CIELAB of spectra in a CSV or Mitsuba .spd file.
    Xyz(xyz::XyzArgs),
    /// BRDF models: list them, evaluate f_r, plot lobes.
    Brdf(brdf::BrdfArgs),
    /// Exact conductor Fresnel reflectance (F, Rs, Rp) of a metal id or of n + ik, in f64.
    Fresnel(fresnel::FresnelArgs),
    /// Sweep every model and the Fresnel functions over extreme inputs (table, CSV, HTML).
    Stability(stability::StabilityArgs),
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Convergence(a) => convergence::run(a),
        Command::Diff(a) => diff::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Render(a) => render::run(a),
        Command::Xyz(a) => xyz::run(a),
        Command::Fresnel(a) => fresnel::run(a),
        Command::Brdf(a) => brdf::run(a),
        Command::Stability(a) => stability::run(a),
    }
}

/// Parse arguments, run, and return the process exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return usage_error(e),
    };
    // A panic is a bug; report it as an internal failure (exit 1), never exit 101.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".to_string());
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error: {msg}{at}");
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => 0,
        Ok(Err(e)) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
        Err(_) => 1,
    }
}

/// clap's errors become one `error:` line and exit 2; `--help`/`--version` print and exit 0.
fn usage_error(e: clap::Error) -> i32 {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand { 2 } else { 0 }
        }
        _ => {
            let text = e.render().to_string();
            let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
            let first = lines.next().unwrap_or("usage error");
            let mut first = first.strip_prefix("error: ").unwrap_or(first).to_string();
            // "the following required arguments were not provided:" lists them on the next lines
            if first.ends_with(':') {
                let items: Vec<&str> = lines.take_while(|l| !l.starts_with("Usage:")).collect();
                first = format!("{} {}", first, items.join(", "));
            }
            eprintln!("error: {first} (see `prism --help`)");
            2
        }
    }
}

/// Print to stdout, ignoring a closed pipe (`prism ... | head`).
/// `--width` / `--height`: set the image size; one of them alone keeps the scene's aspect
/// ratio. Each side must be in 1..=`max_side`.
pub(crate) fn resize(
    sc: &mut prism::scene::Scene,
    width: Option<u32>,
    height: Option<u32>,
    max_side: u32,
) -> Result<(), Error> {
    let (w0, h0) = (sc.camera.width as f64, sc.camera.height as f64);
    let (w, h) = match (width, height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (w, ((w as f64) * h0 / w0).round().max(1.0) as u32),
        (None, Some(h)) => (((h as f64) * w0 / h0).round().max(1.0) as u32, h),
        (None, None) => (sc.camera.width, sc.camera.height),
    };
    if w == 0 || h == 0 || w > max_side || h > max_side {
        return Err(Error::Input(
            prism::error::InputError::msg(format!(
                "resolution {w}×{h} must be positive and at most {max_side} per side"
            ))
            .in_file("--width/--height"),
        ));
    }
    sc.camera.width = w;
    sc.camera.height = h;
    Ok(())
}

pub fn out(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(text.as_bytes());
    let _ = o.flush();
}
