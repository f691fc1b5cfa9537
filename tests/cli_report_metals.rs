//! `prism report metals` from the outside on a tiny report (two metals, 16 px cells): every file
//! the page links exists, every SVG is well-formed XML, the ΔE00 table is what the cell EXRs give
//! when recomputed here, and bad arguments exit 2 with one line.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use glam::DVec3;
use prism::colour::image::LIT_Y;
use prism::colour::pixel_delta_e;
use prism::colour::srgb::linear_srgb_to_xyz;

#[path = "common/cli.rs"]
mod cli;
use cli::prism;

fn tmpdir(name: &str) -> PathBuf {
    cli::scratch_path("cli-report-metals", name)
}

/// Build the small report once per test binary run.
fn report() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = tmpdir("small");
        let o = prism()
            .args([
                "report",
                "metals",
                "--metals",
                "Cu,Ni",
                "--size",
                "16",
                "--spp",
                "1",
                "--threads",
                "2",
                "-o",
            ])
            .arg(&d)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{err}");
        d
    })
}

/// Every `src="…"` and `href="…"` of the page.
fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(key) {
            let rest = &html[i + key.len()..];
            out.push(rest[..rest.find('"').unwrap()].to_string());
        }
    }
    out
}

#[test]
fn every_link_resolves_beside_the_page_and_every_svg_parses() {
    let dir = report();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(!html.contains("<script"), "the page needs no script");
    let links = links(&html);
    let files: HashSet<&String> = links.iter().filter(|l| !l.starts_with('#')).collect();
    // 2 metals × 2 rows × 5 models: cells, close-ups; 4 error maps per row; plots
    assert!(files.len() > 60, "{} links", files.len());
    for l in &files {
        assert!(!l.contains("://") && !l.starts_with('/'), "not relative: {l}");
        assert!(dir.join(l).is_file(), "{l} is linked but missing");
    }
    for needed in ["delta_e.csv", "cells/Cu_ct-spectral.png", "chroma/Ni.svg", "cost/error_vs_time.svg"] {
        assert!(files.contains(&needed.to_string()), "{needed} not linked");
    }
    let mut svgs = 0;
    for sub in ["", "chroma", "fresnel", "lobes", "errors", "cost"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "svg") {
                let text = std::fs::read_to_string(&p).unwrap();
                let doc =
                    roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                assert_eq!(doc.root_element().tag_name().name(), "svg", "{}", p.display());
                assert!(!text.contains("NaN") && !text.contains("inf"), "{}", p.display());
                svgs += 1;
            }
        }
    }
    // 2 tracks, 6 Fresnel plots, 2 lobes, the scale bar, the cost curve
    assert_eq!(svgs, 12);
}

fn read_exr(path: &Path) -> Vec<[f32; 3]> {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    img.layer_data.channel_data.pixels.1
}

/// Mean, nearest-rank p95 and max ΔE00 over the reference's lit pixels (conventions §5).
fn recompute(reference: &[[f32; 3]], test: &[[f32; 3]]) -> (usize, f64, f64, f64) {
    let v = |p: &[f32; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
    let mut de: Vec<f64> = reference
        .iter()
        .zip(test)
        .filter(|(r, _)| linear_srgb_to_xyz(v(r)).y > LIT_Y)
        .map(|(r, t)| pixel_delta_e(v(r), v(t)))
        .collect();
    de.sort_by(f64::total_cmp);
    let n = de.len();
    let p95 = de[(0.95 * n as f64).ceil() as usize - 1];
    (n, de.iter().sum::<f64>() / n as f64, p95, de[n - 1])
}

#[test]
fn delta_e_table_is_recomputed_from_the_cell_exrs() {
    let dir = report();
    let csv = std::fs::read_to_string(dir.join("delta_e.csv")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "row,model,reference_exr,test_exr,lit_pixels,mean_de2000,p95_de2000,max_de2000"
    );
    let mut rows = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let (reference, test) = (read_exr(&dir.join(f[2])), read_exr(&dir.join(f[3])));
        assert_eq!(reference.len(), 16 * 16);
        let (lit, mean, p95, max) = recompute(&reference, &test);
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        assert_eq!(lit, f[4].parse::<usize>().unwrap(), "{line}");
        for (got, i) in [(mean, 5), (p95, 6), (max, 7)] {
            assert!(
                (got - num(i)).abs() <= 1e-8 * got.max(1.0),
                "{line}: column {i} is {} but the EXRs give {got}",
                f[i]
            );
        }
        // the page's table shows the same numbers
        let cell = format!(
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{lit}</td><td class=\"n\">{mean:.2}</td><td class=\"n\">{p95:.2}</td><td class=\"n\">{max:.2}</td></tr>",
            f[0], f[1]
        );
        assert!(html.contains(&cell), "the page lacks {cell}");
        rows += 1;
    }
    // 2 metals × (metal, plastic) × 4 models against the spectral reference
    assert_eq!(rows, 16);
}

#[test]
fn bad_arguments_exit_2_with_one_line() {
    let d = tmpdir("bad");
    for (args, needle) in [
        (vec!["--metals", "Cu,Unobtainium"], "unknown metal"),
        (vec!["--models", "phong,warp"], "unknown model `warp`"),
        (vec!["--size", "4"], "--size"),
        (vec!["--light", "Q99"], "--light"),
    ] {
        let o = prism().args(["report", "metals", "-o"]).arg(&d).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{args:?}: {err}");
    }
    assert!(!d.join("index.html").exists());
    // the output folder is checked before any cell renders: a file in its place, a path through
    // a file
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    for (out, needle) in [(file.clone(), "is not a folder"), (file.join("sub"), "is a file, not a folder")] {
        let o = prism().args(["report", "metals", "-o"]).arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", out.display());
        assert!(err.starts_with("error: --output") && err.contains(needle), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "x", "the file in the way is untouched");
    }
}
