//! Fresnel curves of one metal: F(θ) at 450/550/650 nm and F(λ) at 0/60/80/85°, the exact
//! conductor Fresnel (Born & Wolf §14.2, [`conductor_f64`]) solid and Schlick 1994 with the exact
//! F0 dashed; and the errors of Schlick (dashed) and of Lazányi & Szirmay-Kalos 2005 (solid,
//! [`lazanyi_szirmay_kalos`]) against the exact value at the same wavelengths.

use crate::brdf::conductor::{conductor_f64, lazanyi_szirmay_kalos, schlick_conductor};
use crate::report::svg::{LinePlot, Series};
use crate::report::wavelength_colour;
use crate::spectrum::ComplexIor;

/// Wavelengths of the F(θ) curves \[nm\].
pub const WAVELENGTHS: [f64; 3] = [450.0, 550.0, 650.0];
/// Angles of the F(λ) curves \[deg\].
pub const ANGLES: [f64; 4] = [0.0, 60.0, 80.0, 85.0];
const ANGLE_COLOURS: [&str; 4] = ["#1f77b4", "#2ca02c", "#ff7f0e", "#d62728"];

fn series(label: String, colour: &str, dashed: bool, points: Vec<(f64, f64)>) -> Series {
    Series { label, colour: colour.into(), points, dashed }
}

fn theta_points(f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=180).map(|i| i as f64 * 0.5).map(|t| (t, f(t.to_radians().cos()))).collect()
}

/// F(θ): exact and Schlick at [`WAVELENGTHS`].
pub fn f_of_theta_svg(ior: &ComplexIor) -> String {
    let mut series_v = Vec::new();
    for nm in WAVELENGTHS {
        let (n, k) = (ior.n.eval(nm), ior.k.eval(nm));
        let c = wavelength_colour(nm);
        series_v.push(series(format!("{nm} nm exact"), &c, false, theta_points(|x| conductor_f64(x, n, k))));
        series_v.push(series(
            format!("{nm} nm Schlick"),
            &c,
            true,
            theta_points(|x| schlick_conductor(x, n, k)),
        ));
    }
    LinePlot {
        title: format!("{}: F(θ), exact (solid) and Schlick with the exact F0 (dashed)", ior.id),
        x_label: "angle of incidence θ [deg]".into(),
        y_label: "unpolarised reflectance F".into(),
        series: series_v,
        ..Default::default()
    }
    .to_svg()
}

/// F(λ) over 380–780 nm: exact and Schlick at [`ANGLES`].
pub fn f_of_lambda_svg(ior: &ComplexIor) -> String {
    let mut series_v = Vec::new();
    for (deg, colour) in ANGLES.iter().zip(ANGLE_COLOURS) {
        let x = deg.to_radians().cos();
        let pts = |f: &dyn Fn(f64, f64) -> f64| -> Vec<(f64, f64)> {
            (380..=780).step_by(2).map(|l| l as f64).map(|l| (l, f(ior.n.eval(l), ior.k.eval(l)))).collect()
        };
        series_v.push(series(format!("{deg}° exact"), colour, false, pts(&|n, k| conductor_f64(x, n, k))));
        series_v.push(series(
            format!("{deg}° Schlick"),
            colour,
            true,
            pts(&|n, k| schlick_conductor(x, n, k)),
        ));
    }
    LinePlot {
        title: format!("{}: F(λ), exact (solid) and Schlick (dashed)", ior.id),
        x_label: "wavelength λ [nm]".into(),
        y_label: "unpolarised reflectance F".into(),
        series: series_v,
        ..Default::default()
    }
    .to_svg()
}

/// Approximation minus exact against θ at [`WAVELENGTHS`]: Lazányi–Szirmay-Kalos solid,
/// Schlick dashed.
pub fn error_svg(ior: &ComplexIor) -> String {
    let mut series_v = Vec::new();
    for nm in WAVELENGTHS {
        let (n, k) = (ior.n.eval(nm), ior.k.eval(nm));
        let c = wavelength_colour(nm);
        let lsk = theta_points(|x| lazanyi_szirmay_kalos(x, n, k) - conductor_f64(x, n, k));
        let sch = theta_points(|x| schlick_conductor(x, n, k) - conductor_f64(x, n, k));
        series_v.push(series(format!("{nm} nm Lazányi–Szirmay-Kalos"), &c, false, lsk));
        series_v.push(series(format!("{nm} nm Schlick"), &c, true, sch));
    }
    LinePlot {
        title: format!("{}: approximation − exact", ior.id),
        x_label: "angle of incidence θ [deg]".into(),
        y_label: "F_approx − F_exact".into(),
        series: series_v,
        ..Default::default()
    }
    .to_svg()
}
