//! `prism stability [--points N] [-o DIR] [--threads T]`: sweep every registered model, the
//! Fresnel functions and the point light over their parameter domain and the extreme
//! directions (`prism::stability`, docs/stability.md). Prints the table; with `-o`, writes
//! DIR/stability.csv and DIR/index.html, each atomically. Exit 0 even when a row fails: the
//! table is the result (the tests assert on it).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use prism::error::{Error, InputError};
use prism::output::atomic_write;
use prism::stability::{self, report};

#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// Points in all (parameter sets × direction pairs × wavelengths, spread over the rows).
    #[arg(long, default_value_t = 1_200_000)]
    pub points: u64,
    /// Output directory for stability.csv and index.html (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    atomic_write(path, |tmp| std::fs::write(tmp, text.as_bytes()).map_err(|e| Error::write(path, e)))
}

pub fn run(a: StabilityArgs) -> Result<(), Error> {
    if a.points == 0 {
        return Err(Error::Input(InputError::msg("--points must be at least 1").in_file("--points")));
    }
    if a.threads == Some(0) {
        return Err(Error::Input(InputError::msg("--threads must be at least 1").in_file("--threads")));
    }
    if let Some(dir) = &a.output {
        prism::output::paths::check_output_dir("--output", dir)?;
        std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
    }
    let bar = (!a.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(a.points);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} sweeping [{bar:40}] {pos}/{len} points {elapsed_precise}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let progress = |done: u64| {
        if let Some(b) = &bar {
            b.set_position(done.min(a.points));
        }
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = a.threads {
        builder = builder.num_threads(t);
    }
    let pool = builder.build().map_err(|e| Error::Internal(format!("thread pool: {e}")))?;
    let threads = pool.current_num_threads();
    let t0 = Instant::now();
    let rows = pool.install(|| stability::run(a.points, &progress));
    let seconds = t0.elapsed().as_secs_f64();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    print!("{}", report::table(&rows));
    let total: u64 = rows.iter().map(|r| r.points).sum();
    eprintln!("{total} points in {seconds:.1} s on {threads} threads");
    if let Some(dir) = &a.output {
        write(&dir.join("stability.csv"), &report::csv(&rows))?;
        write(&dir.join("index.html"), &report::html(&rows, a.points, seconds, threads))?;
    }
    Ok(())
}
