//! HTSG's wavelength dependence: f_r cosθ_o in the plane of incidence (θ_i = 30°) at 450, 550
//! and 650 nm for one metal and two rms heights σ0 at the same rms slope α (τ = √2·σ0/α). The
//! directional-diffuse lobe depends on λ through g = (2π σ0 (cosθ_i + cosθ_o)/λ)² (He et al.
//! 1991, eq. 78); the mirror delta lobe is not drawn (its weight e^{−g} is given instead).

use crate::brdf::{ParamValue, direction_deg, registry};
use crate::error::InputError;
use crate::report::svg::{PolarPlot, Ray, Series};
use crate::report::wavelength_colour;
use std::sync::Arc;

use super::fresnel_plots::WAVELENGTHS;
use super::mapping::htsg_tau_um;
use crate::spectrum::ComplexIor;

/// Incidence angle of the lobe plots \[deg\].
pub const THETA_I: f64 = 30.0;

/// The polar plot of HTSG for `ior` with rms height `sigma0_um` and slope `alpha`.
pub fn lobe_svg(ior: &Arc<ComplexIor>, sigma0_um: f64, alpha: f64) -> Result<String, InputError> {
    let tau = htsg_tau_um(sigma0_um, alpha);
    let brdf = registry::lookup("htsg")?.instantiate(vec![
        ("sigma0_um".into(), ParamValue::Float(sigma0_um)),
        ("tau_um".into(), ParamValue::Float(tau)),
        ("metal".into(), ParamValue::Metal(ior.clone())),
    ])?;
    let wi = direction_deg(THETA_I, 180.0);
    let mut series = Vec::new();
    let mut spikes = Vec::new();
    for nm in WAVELENGTHS {
        let points = (-89..=89)
            .map(|t| {
                let t = t as f64;
                let wo = direction_deg(t.abs(), if t < 0.0 { 180.0 } else { 0.0 });
                (t, brdf.eval_one(wi, wo, nm as f32) as f64 * t.to_radians().cos())
            })
            .collect();
        series.push(Series {
            label: format!("{nm} nm"),
            colour: wavelength_colour(nm),
            points,
            dashed: false,
        });
        let c = 2.0 * THETA_I.to_radians().cos();
        let g = (2.0 * std::f64::consts::PI * sigma0_um * c / (nm * 1e-3)).powi(2);
        spikes.push(format!("{nm} nm {:.2e}", (-g).exp()));
    }
    Ok(PolarPlot {
        title: format!(
            "HTSG {}: σ0 = {sigma0_um} µm, τ = {tau:.3} µm (slope √2σ0/τ = {alpha}), θ_i = {THETA_I}°",
            ior.id
        ),
        subtitle: format!("directional-diffuse lobe; mirror delta weight e^(−g): {}", spikes.join(", ")),
        series,
        rays: vec![
            Ray { angle_deg: -THETA_I, label: "light".into(), incoming: true, dashed: false },
            Ray { angle_deg: THETA_I, label: "mirror".into(), incoming: false, dashed: true },
        ],
        r_max: None,
        r_label: "f_r cosθ_o [sr⁻¹]".into(),
    }
    .to_svg())
}
