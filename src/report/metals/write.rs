//! The steps of [`super::build`]: render the cells, expose, score, plot, write.

use std::path::Path;

use super::grid::{self, Cell, Column, Row};
use super::{
    ErrorRow, Options, PEAK_Y, Summary, TRACK_ANGLES, TrackError, cell_stem, chroma, errors, images,
};
use super::{fresnel_plots, html, lobes};
use crate::error::{Error, InputError};
use crate::output::atomic_write;
use crate::report::convergence;
use crate::report::svg::nice_ceil;
use crate::scene::SpectralMode;
use crate::spectrum::metals::Library;

fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    atomic_write(path, |tmp| std::fs::write(tmp, text.as_bytes()).map_err(|e| Error::write(path, e)))
}

fn mkdir(path: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(path).map_err(|e| Error::write(path, e))
}

/// Counts the steps for the progress callback.
struct Steps<'a> {
    done: usize,
    total: usize,
    f: &'a mut dyn FnMut(usize, usize, &str),
}

impl Steps<'_> {
    fn step(&mut self, what: &str) {
        self.done += 1;
        (self.f)(self.done, self.total, what);
    }
}

fn rows(opts: &Options) -> Result<Vec<Row>, Error> {
    let lib = Library::new();
    let mut rows = Vec::new();
    for id in &opts.metals {
        let ior = lib.metal(id).map_err(|e| Error::Input(e.in_file("--metals")))?;
        rows.extend(grid::rows_for(ior, &opts.setup.light)?);
    }
    if rows.is_empty() {
        return Err(Error::Input(InputError::msg("no metals given").in_file("--metals")));
    }
    Ok(rows)
}

fn luminance(p: &[f32; 3]) -> f64 {
    crate::colour::srgb::linear_srgb_to_xyz(glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).y
}

/// Render every cell, then scale them all so that the first metal's reference peaks at Y = 0.9.
fn render_cells(rows: &[Row], opts: &Options, steps: &mut Steps) -> Result<(Vec<Cell>, f64), Error> {
    let mut cells = Vec::new();
    for r in 0..rows.len() {
        for &c in &opts.columns {
            cells.push(grid::render_cell(rows, r, c, &opts.setup)?);
            steps.step(&format!("rendered {} {}", rows[r].id, c.id()));
        }
    }
    let reference =
        cells.iter().find(|c| c.row == 0 && c.col == Column::CtSpectral).expect("reference column");
    let peak = reference.rgb.iter().map(luminance).fold(0.0, f64::max);
    if !(peak > 0.0) {
        return Err(Error::Internal(format!("the reference cell of {} is black", rows[0].id)));
    }
    let k = PEAK_Y / peak;
    for cell in &mut cells {
        cell.rgb.iter_mut().flatten().for_each(|v| *v = (*v as f64 * k) as f32);
    }
    Ok((cells, k))
}

fn reference(cells: &[Cell], row: usize) -> &Cell {
    cells.iter().find(|c| c.row == row && c.col == Column::CtSpectral).expect("reference column")
}

fn write_cells(dir: &Path, rows: &[Row], cells: &[Cell], opts: &Options, k: f64) -> Result<(), Error> {
    let size = opts.setup.size;
    let crop = (size / 4).max(4).min(size);
    for cell in cells {
        let row = &rows[cell.row];
        let stem = cell_stem(row, cell.col);
        let meta = vec![
            ("prism:report".to_string(), "metals".to_string()),
            ("prism:cell".to_string(), stem.clone()),
            ("prism:exposure".to_string(), format!("{k:.9e}")),
            ("prism:spectral".to_string(), cell.scene.settings.spectral.to_string()),
        ];
        let img = images::linear(size, cell.rgb.clone(), meta);
        images::write(&img, &dir.join(format!("cells/{stem}.exr")))?;
        images::write(&img, &dir.join(format!("cells/{stem}.png")))?;
        // plastic rows: the highlight where their metal's is (the same geometry)
        let metal = rows.iter().position(|r| !r.plastic && r.ior.id == row.ior.id).unwrap_or(cell.row);
        let centre = images::brightest(&reference(cells, metal).rgb, size);
        let close = images::close_up(&cell.rgb, size, centre, crop, (2 * size).div_ceil(crop).max(1));
        images::write(&close, &dir.join(format!("closeups/{stem}.png")))?;
    }
    Ok(())
}

/// ΔE00 of every non-reference cell; writes the maps, the scale bar and `delta_e.csv`.
fn write_errors(dir: &Path, rows: &[Row], cells: &[Cell], size: u32) -> Result<(Vec<ErrorRow>, f64), Error> {
    let mut maps = Vec::new();
    for cell in cells.iter().filter(|c| c.col != Column::CtSpectral) {
        let map = errors::delta_e_map(&reference(cells, cell.row).rgb, &cell.rgb);
        let stats = errors::stats(&map);
        maps.push((ErrorRow { row: cell.row, col: cell.col, stats }, map));
    }
    let top = nice_ceil(maps.iter().map(|(e, _)| e.stats.p95).fold(0.0, f64::max));
    let mut csv =
        String::from("row,model,reference_exr,test_exr,lit_pixels,mean_de2000,p95_de2000,max_de2000\n");
    for (e, map) in &maps {
        let row = &rows[e.row];
        let stem = cell_stem(row, e.col);
        images::write_srgb8(
            &errors::map_pixels(map, top),
            size,
            size,
            &dir.join(format!("errors/{stem}.png")),
        )?;
        let s = e.stats;
        csv.push_str(&format!(
            "{},{},cells/{}.exr,cells/{stem}.exr,{},{:.9e},{:.9e},{:.9e}\n",
            row.id,
            e.col.id(),
            cell_stem(row, Column::CtSpectral),
            s.lit,
            s.mean,
            s.p95,
            s.max
        ));
    }
    write_text(&dir.join("errors/scale.svg"), &images::scale_bar_svg(top, &errors::STOPS))?;
    write_text(&dir.join("delta_e.csv"), &csv)?;
    Ok((maps.into_iter().map(|(e, _)| e).collect(), top))
}

const TRACK_COLOURS: [&str; 5] = ["#1f77b4", "#9467bd", "#ff7f0e", "#d62728", "#2ca02c"];

/// Chromaticity tracks of each metal row; writes `chroma/<metal>.svg` and `.csv`.
fn write_tracks(
    dir: &Path,
    rows: &[Row],
    cells: &[Cell],
    steps: &mut Steps,
) -> Result<Vec<TrackError>, Error> {
    let mut out = Vec::new();
    for (r, row) in rows.iter().enumerate().filter(|(_, r)| !r.plastic) {
        let mut tracks = Vec::new();
        for cell in cells.iter().filter(|c| c.row == r) {
            let colour = TRACK_COLOURS[grid::ALL_COLUMNS.iter().position(|c| *c == cell.col).unwrap_or(0)];
            let xyz = chroma::track(&cell.scene, cell.col)?;
            tracks.push((
                cell.col,
                chroma::Track { label: cell.col.label().into(), colour: colour.into(), xyz },
            ));
        }
        let spectral =
            tracks.iter().find(|t| t.0 == Column::CtSpectral).map(|t| t.1.xyz.clone()).unwrap_or_default();
        let mut csv = String::from("model,theta_deg,X,Y,Z,x,y\n");
        for (col, t) in &tracks {
            for (theta, c) in chroma::angles().iter().zip(&t.xyz) {
                let (x, y) = chroma::xy(*c).unwrap_or((f64::NAN, f64::NAN));
                csv.push_str(&format!(
                    "{},{theta},{:.9e},{:.9e},{:.9e},{x:.6},{y:.6}\n",
                    col.id(),
                    c.x,
                    c.y,
                    c.z
                ));
            }
            if *col != Column::CtSpectral {
                let delta_e = TRACK_ANGLES
                    .iter()
                    .map(|&a| chroma::equal_luminance_delta_e(spectral[a], t.xyz[a]))
                    .collect();
                out.push(TrackError { metal: row.id.clone(), col: *col, delta_e });
            }
        }
        let stem = row.id.replace(':', "-");
        let title = format!("{}: colour of a flat patch in the mirror configuration, θ = 0…89°", row.id);
        let plot: Vec<chroma::Track> = tracks.into_iter().map(|t| t.1).collect();
        write_text(&dir.join(format!("chroma/{stem}.svg")), &chroma::diagram_svg(&title, &plot))?;
        write_text(&dir.join(format!("chroma/{stem}.csv")), &csv)?;
        steps.step(&format!("chromaticity track of {}", row.id));
    }
    Ok(out)
}

fn write_fresnel(dir: &Path, rows: &[Row], steps: &mut Steps) -> Result<(), Error> {
    for row in rows.iter().filter(|r| !r.plastic) {
        let stem = row.id.replace(':', "-");
        write_text(&dir.join(format!("fresnel/{stem}_theta.svg")), &fresnel_plots::f_of_theta_svg(&row.ior))?;
        write_text(
            &dir.join(format!("fresnel/{stem}_lambda.svg")),
            &fresnel_plots::f_of_lambda_svg(&row.ior),
        )?;
        write_text(&dir.join(format!("fresnel/{stem}_error.svg")), &fresnel_plots::error_svg(&row.ior))?;
        steps.step(&format!("Fresnel curves of {}", row.id));
    }
    Ok(())
}

fn write_lobes(
    dir: &Path,
    rows: &[Row],
    opts: &Options,
    steps: &mut Steps,
) -> Result<Vec<(f64, String)>, Error> {
    let mut out = Vec::new();
    for sigma in opts.lobe_sigmas_um {
        let name = format!("lobes/htsg_{}_sigma{sigma}.svg", rows[0].id.replace(':', "-"));
        write_text(&dir.join(&name), &lobes::lobe_svg(&rows[0].ior, sigma, opts.setup.alpha)?)?;
        out.push((sigma, name));
        steps.step(&format!("HTSG lobes at σ0 = {sigma} µm"));
    }
    Ok(out)
}

/// The first metal's reference cell: error against run time, its light scaled by the exposure.
fn write_convergence(
    dir: &Path,
    cells: &[Cell],
    opts: &Options,
    k: f64,
    steps: &mut Steps,
) -> Result<convergence::Report, Error> {
    let mut scene = reference(cells, 0).scene.clone();
    scene.lights[0].scale *= k;
    let copts = convergence::Options {
        sweeps: vec![
            convergence::Sweep::Spp(SpectralMode::Auto),
            convergence::Sweep::Spp(SpectralMode::Hero { n: 4 }),
            convergence::Sweep::Spp(SpectralMode::Rgb { point_samples: false }),
        ],
        max_seconds: 1.0,
        max_spp: 8,
        fixed_spp: 4,
        ref_spp: 64,
        threads: opts.setup.threads,
        reference: None,
    };
    let mut report = convergence::measure(&scene, &copts, &mut |_| {})?;
    report.scene = format!("{} cell", scene.source);
    write_text(&dir.join("cost/error_vs_time.csv"), &report.csv())?;
    write_text(&dir.join("cost/error_vs_time.svg"), &report.svg())?;
    steps.step("error against run time of the reference cell");
    Ok(report)
}

/// See [`super::build`].
pub fn build(
    opts: &Options,
    dir: &Path,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Summary, Error> {
    let rows = rows(opts)?;
    for sub in ["", "cells", "closeups", "errors", "chroma", "fresnel", "lobes", "cost"] {
        mkdir(&dir.join(sub))?;
    }
    let metals = rows.iter().filter(|r| !r.plastic).count();
    let total = rows.len() * opts.columns.len() + 2 * metals + 2 + opts.convergence as usize + 1;
    let mut steps = Steps { done: 0, total, f: progress };
    let (cells, k) = render_cells(&rows, opts, &mut steps)?;
    write_cells(dir, &rows, &cells, opts, k)?;
    let (errs, top) = write_errors(dir, &rows, &cells, opts.setup.size)?;
    let track_errors = write_tracks(dir, &rows, &cells, &mut steps)?;
    write_fresnel(dir, &rows, &mut steps)?;
    let lobes = write_lobes(dir, &rows, opts, &mut steps)?;
    let conv =
        if opts.convergence { Some(write_convergence(dir, &cells, opts, k, &mut steps)?) } else { None };
    let seconds = (0..rows.len())
        .map(|r| {
            opts.columns
                .iter()
                .map(|c| cells.iter().find(|x| x.row == r && x.col == *c).map_or(0.0, |x| x.seconds))
                .collect()
        })
        .collect();
    let summary = Summary {
        rows,
        columns: opts.columns.clone(),
        setup: opts.setup.clone(),
        exposure_row: 0,
        exposure: k,
        seconds,
        errors: errs,
        error_top: top,
        track_errors,
        lobes,
        convergence: conv,
        machine: convergence::machine(),
    };
    write_text(&dir.join("index.html"), &html::page(&summary))?;
    steps.step("index.html");
    Ok(summary)
}
