//! `prism report metals`: how the lecture's models render a metal's highlight, side by side,
//! and how far each is from the spectral answer (docs/report-metals.md).
//!
//! Everything is rendered in-process ([`grid`]), scored with conventions §5 ([`errors`]) and
//! written as a self-contained folder: `index.html` ([`html`]) with relative links to the cell
//! EXRs and PNGs, close-ups, error maps and SVG plots beside it.

pub mod chroma;
pub mod errors;
pub mod fresnel_plots;
pub mod grid;
pub mod html;
pub mod images;
pub mod lobes;
pub mod mapping;
mod write;

use std::path::Path;

pub use grid::{ALL_COLUMNS, Column, Row, Setup};

use crate::error::Error;
use crate::report::convergence;

/// What to build.
#[derive(Clone, Debug)]
pub struct Options {
    /// Metal ids (conventions §7).
    pub metals: Vec<String>,
    /// Columns (the spectral Cook-Torrance reference always among them).
    pub columns: Vec<Column>,
    /// The cells' shared settings.
    pub setup: Setup,
    /// rms heights σ0 \[µm\] of the two HTSG lobe plots.
    pub lobe_sigmas_um: [f64; 2],
    /// Measure the reference cell's error against run time (`prism convergence`'s code).
    pub convergence: bool,
}

/// Luminance the reference cell's brightest pixel is exposed to.
pub const PEAK_Y: f64 = 0.9;

/// Angles \[deg\] of the chromaticity-track ΔE00 table.
pub const TRACK_ANGLES: [usize; 2] = [0, 80];

/// One row of the ΔE00 table: a cell against its row's reference.
#[derive(Clone, Debug)]
pub struct ErrorRow {
    /// Row index.
    pub row: usize,
    /// The cell's column.
    pub col: Column,
    /// Statistics over the reference's lit pixels.
    pub stats: errors::Stats,
}

/// ΔE00 at equal luminance of a model's track against the spectral Cook-Torrance track.
#[derive(Clone, Debug)]
pub struct TrackError {
    /// Metal id.
    pub metal: String,
    /// The model.
    pub col: Column,
    /// ΔE00 at each of [`TRACK_ANGLES`].
    pub delta_e: Vec<f64>,
}

/// What was measured, for the page.
#[derive(Clone, Debug)]
pub struct Summary {
    /// Rows in order (each metal, then its plastic).
    pub rows: Vec<Row>,
    /// Columns in order.
    pub columns: Vec<Column>,
    /// The shared settings.
    pub setup: Setup,
    /// Index of the row whose reference cell set the exposure.
    pub exposure_row: usize,
    /// The factor every cell's linear sRGB was multiplied by.
    pub exposure: f64,
    /// Render seconds per cell, `[row][column]`.
    pub seconds: Vec<Vec<f64>>,
    /// ΔE00 statistics of every non-reference cell.
    pub errors: Vec<ErrorRow>,
    /// Top of the false-colour scale.
    pub error_top: f64,
    /// Track errors per metal and RGB-or-HTSG model.
    pub track_errors: Vec<TrackError>,
    /// HTSG lobe plots: (σ0 \[µm\], file).
    pub lobes: Vec<(f64, String)>,
    /// The reference cell's error against run time, if measured.
    pub convergence: Option<convergence::Report>,
    /// CPU model and cores.
    pub machine: String,
}

/// The file stem of a cell.
pub fn cell_stem(row: &Row, col: Column) -> String {
    format!("{}_{}", row.id.replace(':', "-"), col.id())
}

/// Build the report into `dir` (created). `progress(done, total, what)` after each step.
pub fn build(
    opts: &Options,
    dir: &Path,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Summary, Error> {
    write::build(opts, dir, progress)
}
