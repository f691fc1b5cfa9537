//! Colour against angle of incidence: a flat patch in the mirror configuration
//! θ_i = θ_o = θ (ω_i = (sin θ, 0, cos θ), ω_o = (−sin θ, 0, cos θ)), θ = 0…89°, lit by the
//! report's light of unit luminance. Spectral models: XYZ = Σ_λ f_r(λ) cosθ S(λ)(x̄,ȳ,z̄)/Σȳ
//! (1 nm, conventions §1). RGB models: what the `rgb` mode computes, the rebuilt BRDF at its
//! three lanes ⊙ the light's reduced colour, × cosθ. Plotted on the CIE 1931 xy diagram with
//! the spectral locus (380–700 nm, closed by the line of purples) and the sRGB triangle.

use std::fmt::Write;

use glam::{DVec3, Vec3};

use super::grid::Column;
use crate::colour::srgb::{SRGB_TO_XYZ, linear_srgb_to_xyz};
use crate::colour::{Observer, xyz_to_lab_d65};
use crate::error::Error;
use crate::plan::rgb::RgbPlan;
use crate::render::rgb::RgbData;
use crate::report::svg::{esc, fmt_num, nice_ticks};
use crate::scene::Scene;
use crate::spectrum::{LAMBDA_MIN, N_1NM};

/// Angles of a track \[deg\].
pub fn angles() -> Vec<f64> {
    (0..90).map(|t| t as f64).collect()
}

fn mirror(theta_deg: f64) -> (Vec3, Vec3) {
    let (s, c) = theta_deg.to_radians().sin_cos();
    (Vec3::new(s as f32, 0.0, c as f32), Vec3::new(-s as f32, 0.0, c as f32))
}

/// XYZ of the patch at each of [`angles`] for the single material of a cell scene.
pub fn track(scene: &Scene, col: Column) -> Result<Vec<DVec3>, Error> {
    let light = &scene.lights[0];
    let brdf = scene.materials[0].recipe.create()?;
    if col.is_rgb() {
        let plan = RgbPlan::new(scene, std::slice::from_ref(&brdf), false);
        let data = RgbData::new(scene, &plan)?;
        let (_, f) = data.material_brdf(0);
        let c = plan.lights[0];
        return Ok(angles()
            .into_iter()
            .map(|t| {
                let (wi, wo) = mirror(t);
                let v = f(wi, wo);
                let cos = t.to_radians().cos();
                linear_srgb_to_xyz(DVec3::new(v[0] as f64 * c.x, v[1] as f64 * c.y, v[2] as f64 * c.z) * cos)
            })
            .collect());
    }
    let cmf = Observer::Cie1931_2.cmf();
    let lambda: Vec<f32> = (0..N_1NM).map(|i| (LAMBDA_MIN + i as f64) as f32).collect();
    let mut out = vec![0.0f32; N_1NM];
    Ok(angles()
        .into_iter()
        .map(|t| {
            let (wi, wo) = mirror(t);
            brdf.eval_lanes(wi, wo, &lambda, &mut out);
            let mut xyz = DVec3::ZERO;
            for i in 0..N_1NM {
                xyz += cmf.xyz[i] * (out[i] as f64 * light.shape.values_1nm[i]);
            }
            xyz * (t.to_radians().cos() / cmf.y_sum)
        })
        .collect())
}

/// xy of XYZ; `None` for black.
pub fn xy(xyz: DVec3) -> Option<(f64, f64)> {
    let s = xyz.x + xyz.y + xyz.z;
    (s > 0.0 && s.is_finite()).then(|| (xyz.x / s, xyz.y / s))
}

/// ΔE00 of two colours brought to the same luminance Y = 0.5 (a chromaticity difference that
/// ignores the lobes' different heights; conventions §5 Lab, D65 white, Y_w = 1).
pub fn equal_luminance_delta_e(reference: DVec3, test: DVec3) -> f64 {
    let norm = |c: DVec3| if c.y > 0.0 { c * (0.5 / c.y) } else { DVec3::ZERO };
    crate::colour::delta_e_2000(xyz_to_lab_d65(norm(reference)), xyz_to_lab_d65(norm(test)))
}

/// The spectral locus, 380…700 nm every nm, as xy.
pub fn spectral_locus() -> Vec<(f64, f64)> {
    let cmf = Observer::Cie1931_2.cmf();
    (380..=700).filter_map(|nm| xy(cmf.at(nm as f64))).collect()
}

/// xy of the sRGB primaries R, G, B and the white (1, 1, 1), from the IEC matrix.
pub fn srgb_triangle() -> [(f64, f64); 4] {
    let p = |c: DVec3| xy(SRGB_TO_XYZ * c).unwrap_or_default();
    [p(DVec3::X), p(DVec3::Y), p(DVec3::Z), p(DVec3::ONE)]
}

/// One model's track on the diagram.
#[derive(Clone, Debug)]
pub struct Track {
    /// Legend text.
    pub label: String,
    /// Stroke colour.
    pub colour: String,
    /// XYZ at each angle of [`angles`].
    pub xyz: Vec<DVec3>,
}

type Range = (f64, f64, f64, f64);

struct Panel {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
    r: Range,
}

impl Panel {
    fn at(&self, (u, v): (f64, f64)) -> (f64, f64) {
        let (x0, x1, y0, y1) = self.r;
        (self.x + (u - x0) / (x1 - x0) * self.w, self.y + self.h - (v - y0) / (y1 - y0) * self.h)
    }

    fn polyline(&self, s: &mut String, pts: &[(f64, f64)], style: &str) {
        let d: Vec<String> = pts
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                let (a, b) = self.at(p);
                format!("{}{a:.2},{b:.2}", if i == 0 { "M" } else { "L" })
            })
            .collect();
        if !d.is_empty() {
            let _ = writeln!(s, "<path d=\"{}\" fill=\"none\" {style}/>", d.join(" "));
        }
    }

    fn frame(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
            self.x, self.y, self.w, self.h
        );
        let (x0, x1, y0, y1) = self.r;
        for t in nice_ticks(x0, x1, 4) {
            let (px, py) = self.at((t, y0));
            let _ = writeln!(
                s,
                "<text x=\"{px:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                py + 14.0,
                fmt_num(t)
            );
        }
        for t in nice_ticks(y0, y1, 4) {
            let (px, py) = self.at((x0, t));
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{}</text>",
                px - 4.0,
                py + 4.0,
                fmt_num(t)
            );
        }
        let (cx, by) = (self.x + self.w / 2.0, self.y + self.h + 30.0);
        let _ =
            writeln!(s, "<text x=\"{cx:.1}\" y=\"{by:.1}\" font-size=\"12\" text-anchor=\"middle\">x</text>");
        let (lx, cy) = (self.x - 34.0, self.y + self.h / 2.0);
        let _ =
            writeln!(s, "<text x=\"{lx:.1}\" y=\"{cy:.1}\" font-size=\"12\" text-anchor=\"middle\">y</text>");
    }

    /// Tracks drawn last first, so the first ones (the RGB models, which may sit on one point)
    /// stay on top; their markers are rings that grow towards the first track, so tracks that
    /// coincide stay visible.
    fn tracks(&self, s: &mut String, tracks: &[Track], marker: f64) {
        let n = tracks.len();
        for (j, t) in tracks.iter().enumerate().rev() {
            let pts: Vec<(f64, f64)> = t.xyz.iter().filter_map(|&c| xy(c)).collect();
            self.polyline(s, &pts, &format!("stroke=\"{}\" stroke-width=\"2\"", esc(&t.colour)));
            let r = marker * (1.0 + 0.6 * (n - 1 - j) as f64);
            // a marker every 10° (so a model that stays put is still visible)
            for &p in pts.iter().step_by(10) {
                let (a, b) = self.at(p);
                let _ = writeln!(
                    s,
                    "<circle cx=\"{a:.2}\" cy=\"{b:.2}\" r=\"{r:.1}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>",
                    esc(&t.colour)
                );
            }
        }
    }
}

/// A range around every track point (and the white point), padded, with equal x and y spans.
fn zoom_range(tracks: &[Track], white: (f64, f64)) -> Range {
    let pts = tracks.iter().flat_map(|t| t.xyz.iter().filter_map(|&c| xy(c))).chain([white]);
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in pts {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let half = 0.5 * (x1 - x0).max(y1 - y0).max(0.02) * 1.15;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (cx - half, cx + half, cy - half, cy + half)
}

/// The diagram for one metal: the whole xy plane on the left, a zoom around the tracks on the
/// right; ring markers every 10° from 0°.
pub fn diagram_svg(title: &str, tracks: &[Track]) -> String {
    let (w, h) = (980.0, 560.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" font-size=\"16\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    let tri = srgb_triangle();
    let mut locus = spectral_locus();
    locus.push(locus[0]);
    let full = Panel { x: 60.0, y: 40.0, w: 400.0, h: 400.0, r: (0.0, 0.8, 0.0, 0.9) };
    let zoom = Panel { x: 540.0, y: 40.0, w: 400.0, h: 400.0, r: zoom_range(tracks, tri[3]) };
    for (p, marker) in [(&full, 2.0), (&zoom, 3.5)] {
        let _ = writeln!(
            s,
            "<svg x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" viewBox=\"{0} {1} {2} {3}\" overflow=\"hidden\">",
            p.x, p.y, p.w, p.h
        );
        p.polyline(&mut s, &locus, "stroke=\"#222\" stroke-width=\"1.5\"");
        p.polyline(
            &mut s,
            &[tri[0], tri[1], tri[2], tri[0]],
            "stroke=\"#888\" stroke-width=\"1\" stroke-dasharray=\"5 3\"",
        );
        let (wx, wy) = p.at(tri[3]);
        let _ = writeln!(
            s,
            "<path d=\"M{:.1},{wy:.1} h10 M{wx:.1},{:.1} v10\" stroke=\"black\"/>",
            wx - 5.0,
            wy - 5.0
        );
        p.tracks(&mut s, tracks, marker);
        s.push_str("</svg>\n");
        p.frame(&mut s);
    }
    let (zx, zy) = (zoom.x + 8.0, zoom.y + 18.0);
    let _ = writeln!(
        s,
        "<text x=\"{zx}\" y=\"{zy}\" font-size=\"11\" fill=\"#444\">zoom; + = D65 white (sRGB 1,1,1)</text>"
    );
    for (i, t) in tracks.iter().enumerate() {
        let (x, y) = (60.0 + 300.0 * (i % 3) as f64, 492.0 + 18.0 * (i / 3) as f64);
        let _ = writeln!(
            s,
            "<line x1=\"{x}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"{}\" stroke-width=\"3\"/>",
            x + 20.0,
            esc(&t.colour)
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"11\">{}</text>",
            x + 24.0,
            y + 4.0,
            esc(&t.label)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#444\" text-anchor=\"end\">black: spectral locus 380–700 nm; dashed: sRGB gamut</text>",
        w - 20.0,
        h - 8.0
    );
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locus_ends_and_srgb_primaries() {
        let l = spectral_locus();
        // CIE 1931 2°: 380 nm (0.1741, 0.0050), 700 nm (0.7347, 0.2653) (CIE 015:2018 Table)
        let (a, b) = (l[0], *l.last().unwrap());
        assert!((a.0 - 0.1741).abs() < 5e-4 && (a.1 - 0.0050).abs() < 5e-4, "{a:?}");
        assert!((b.0 - 0.7347).abs() < 5e-4 && (b.1 - 0.2653).abs() < 5e-4, "{b:?}");
        // 520 nm, the top of the horseshoe: (0.0743, 0.8338)
        let g = l[140];
        assert!((g.0 - 0.0743).abs() < 5e-4 && (g.1 - 0.8338).abs() < 5e-4, "{g:?}");
        // IEC 61966-2-1: R (0.64, 0.33), G (0.30, 0.60), B (0.15, 0.06), white D65 (0.3127, 0.3290)
        let t = srgb_triangle();
        for (p, q) in t.iter().zip([(0.64, 0.33), (0.30, 0.60), (0.15, 0.06), (0.3127, 0.3290)]) {
            assert!((p.0 - q.0).abs() < 2e-4 && (p.1 - q.1).abs() < 2e-4, "{p:?} vs {q:?}");
        }
    }

    #[test]
    fn equal_luminance_difference_ignores_brightness() {
        let c = DVec3::new(0.3, 0.25, 0.1);
        assert!(equal_luminance_delta_e(c, c * 7.0) < 1e-12);
        assert!(equal_luminance_delta_e(c, DVec3::new(0.25, 0.25, 0.25)) > 5.0);
        assert_eq!(xy(DVec3::ZERO), None);
    }
}
