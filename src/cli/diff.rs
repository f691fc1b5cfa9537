//! `prism diff REFERENCE TEST [--json] [--threshold T [--metric M]] [--error-image FILE]`: the
//! error of TEST against REFERENCE (linear sRGB → XYZ → CIELAB (D65, Y_w = 1) → CIEDE2000 over
//! lit pixels, RMSE, rel. RMSE; docs/conventions.md). With `--threshold`, exit 3 when the chosen
//! metric exceeds it (like `diff` and pbrt's `imgtool diff`), 0 otherwise. EXR inputs in other
//! primaries are converted to linear sRGB by their `chromaticities` attribute first.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use prism::colour::image::{DeltaEStats, RgbImageView, image_delta_e, pixel_delta_e};
use prism::error::{Error, InputError};
use prism::output::read::read_linear;

/// The exit status of `prism diff --threshold` when the images differ beyond the threshold.
pub const DIFFER_EXIT: i32 = 3;

/// Which number `--threshold` bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Metric {
    /// Mean CIEDE2000 over the lit pixels.
    Mean,
    /// 99th percentile CIEDE2000 over the lit pixels.
    P99,
    /// Largest CIEDE2000 over the lit pixels.
    Max,
    /// RMSE of linear sRGB over all pixels and channels.
    Rmse,
    /// RMSE divided by the reference's mean.
    RelRmse,
}

impl Metric {
    fn of(self, s: &DeltaEStats) -> f64 {
        match self {
            Metric::Mean => s.mean,
            Metric::P99 => s.p99,
            Metric::Max => s.max,
            Metric::Rmse => s.rmse,
            Metric::RelRmse => s.rel_rmse,
        }
    }
}

#[derive(Args, Debug)]
pub struct DiffArgs {
    /// Reference image (.exr or .png).
    pub reference: PathBuf,
    /// Test image (.exr or .png), same size.
    pub test: PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Exit with status 3 when --metric exceeds this value (0 when within it; 1 stays an internal failure, 2 bad input).
    #[arg(long, allow_hyphen_values = true)]
    pub threshold: Option<f64>,
    /// The number --threshold bounds.
    #[arg(long, value_enum, default_value = "mean", requires = "threshold")]
    pub metric: Metric,
    /// Write the per-pixel CIEDE2000 as a false-colour PNG with a scale bar.
    #[arg(long, value_name = "FILE.png")]
    pub error_image: Option<PathBuf>,
    /// Top of the error image's scale (default: the largest per-pixel CIEDE2000).
    #[arg(long, requires = "error_image")]
    pub error_max: Option<f64>,
}

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}

pub fn run(a: DiffArgs) -> Result<(), Error> {
    if let Some(t) = a.threshold.filter(|t| !t.is_finite() || *t < 0.0) {
        return Err(bad("--threshold", format!("threshold {t} must be finite and ≥ 0")));
    }
    if let Some(m) = a.error_max.filter(|m| !m.is_finite() || *m <= 0.0) {
        return Err(bad("--error-max", format!("scale maximum {m} must be finite and > 0")));
    }
    if let Some(p) = a
        .error_image
        .as_ref()
        .filter(|p| prism::output::Format::from_path(p).ok() != Some(prism::output::Format::Png))
    {
        return Err(bad("--error-image", format!("`{}`: the error image is a .png", p.display())));
    }
    let r = read_linear(&a.reference)?;
    let t = read_linear(&a.test)?;
    let s = image_delta_e(
        RgbImageView::new(r.width, r.height, &r.rgb),
        RgbImageView::new(t.width, t.height, &t.rgb),
    )
    .map_err(|e| {
        Error::Input(InputError {
            message: format!("{} vs {}: {}", a.reference.display(), a.test.display(), e.message),
            ..e
        })
    })?;
    if let Some(p) = &a.error_image {
        let f = |p: [f32; 3]| glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        let de: Vec<f64> = r.rgb.iter().zip(&t.rgb).map(|(&x, &y)| pixel_delta_e(f(x), f(y))).collect();
        let max = a.error_max.unwrap_or_else(|| de.iter().copied().fold(0.0, f64::max));
        super::error_image::write(p, r.width, r.height, &de, if max > 0.0 { max } else { 1.0 })?;
    }
    if a.json {
        let v = serde_json::json!({
            "reference": a.reference.display().to_string(), "test": a.test.display().to_string(),
            "lit": s.lit, "mean_delta_e00": s.mean, "p99_delta_e00": s.p99, "max_delta_e00": s.max,
            "rmse": s.rmse, "rel_rmse": s.rel_rmse,
        });
        super::out(&format!("{}\n", serde_json::to_string_pretty(&v).expect("json")));
    } else {
        super::out(&format!("{s}\n"));
    }
    if let Some(limit) = a.threshold {
        let v = a.metric.of(&s);
        if v > limit {
            let name = a.metric.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default();
            eprintln!("images differ: {name} {v:.6} > threshold {limit}");
            // Exit 3 means "differ": diff(1) and `imgtool diff` use 1, but prism's exit codes
            // (docs/conventions.md) reserve 1 for an internal failure and 2 for bad input, and a
            // script must be able to tell a regression from a crash.
            std::process::exit(DIFFER_EXIT);
        }
    }
    Ok(())
}
