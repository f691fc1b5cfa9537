//! The spectral film: N bins of mean spectral radiance per pixel ([`crate::plan::bins`]),
//! rendered in a pass of its own after the XYZ film, through the same camera rays, hits, shadow
//! rays and lights (so the XYZ film, its counters and its hash are those of a render without
//! bins).
//!
//! * deterministic modes (`auto`, `grid:Δ`, `quadrature:K`): the per-bin precomputed data of
//!   [`BinPrecomputed`] (bin means for separable terms, bin tables for one-scalar terms, the
//!   1 nm bin quadrature for λ-inside terms); exact per bin with respect to the 1 nm grid;
//! * Monte Carlo modes (`hero:N`, `visible:N`): the sample's own wavelengths, each splatted into
//!   its bin as `L(λ_j) / (N · p(λ_j) · w)` (w the bin width): an unbiased estimate of the
//!   continuous bin mean `∫_b L dλ / w`.
//!
//! Supported: point and directional lights, ambient, mirror spikes of lights with a radius,
//! `phong`-shaded objects, the box filter. Area and environment lights, flat/Gouraud shading,
//! the Gaussian filter and the `rgb` modes are refused by [`check`] (exit 2).

use glam::Vec3;
use rayon::prelude::*;

use super::estimator::Wavelengths;
use super::integrator::{Context, Shadows, mirror_meets_sphere};
use super::shading::Surface;
use super::spectral::Scratch;
use super::stats::Counters;
use crate::error::{Error, InputError};
use crate::plan::bins::{BinGrid, BinPrecomputed, BinTerm};
use crate::scene::{Filter, Scene, SpectralMode};
use crate::spectrum::LAMBDA_MIN;

/// Per pixel N bins of mean spectral radiance [W m⁻² sr⁻¹ nm⁻¹].
#[derive(Clone, Debug)]
pub struct SpectralFilm {
    /// The bins.
    pub grid: BinGrid,
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major, pixel × bin.
    pub values: Vec<f64>,
}

impl SpectralFilm {
    /// The bins of pixel (x, y).
    pub fn at(&self, x: usize, y: usize) -> &[f64] {
        let i = (y * self.width + x) * self.grid.n;
        &self.values[i..i + self.grid.n]
    }
}

fn refuse(what: &str) -> Error {
    Error::Input(
        InputError::msg(format!("the spectral EXR does not support {what} yet"))
            .in_file("--spectral-exr")
            .with_hint("docs/output.md lists what the spectral EXR renders"),
    )
}

/// Whether the scene can be rendered to bins (see the module doc); checked before the render.
pub fn check(scene: &Scene, grid: &BinGrid) -> Result<(), Error> {
    if matches!(scene.settings.spectral, SpectralMode::Rgb { .. }) {
        return Err(refuse("the rgb comparison modes (three lanes have no spectrum)"));
    }
    if scene.lights.iter().any(|l| l.kind.is_sampled()) {
        return Err(refuse("area and environment lights"));
    }
    if scene
        .objects
        .iter()
        .any(|o| o.shading.unwrap_or(scene.settings.shading) != crate::scene::ShadingMode::Phong)
    {
        return Err(refuse("flat or Gouraud shading"));
    }
    if scene.settings.filter != Filter::Box {
        return Err(refuse("the Gaussian pixel filter"));
    }
    let px = scene.camera.width as u64 * scene.camera.height as u64;
    let need = super::memory_estimate(scene.camera.width, scene.camera.height) + px * grid.n as u64 * 12;
    if need > super::memory_available() {
        return Err(Error::Input(
            InputError::msg(format!("{} bins of a {px}-pixel image need about {need} bytes", grid.n))
                .in_file("--bins")
                .with_hint("fewer bins or a lower resolution"),
        ));
    }
    Ok(())
}

/// How the bins of one sample are estimated.
enum Binner {
    Exact(BinPrecomputed),
    /// Monte Carlo: the mode's wavelength strategy (its pdf weighs each splat).
    MonteCarlo {
        strategy: crate::spectrum::McStrategy,
    },
}

/// Render the bins of `ctx`'s scene on `pool`; adds the bins' precomputation to `stats`.
pub fn render(
    ctx: &Context,
    grid: &BinGrid,
    pool: &rayon::ThreadPool,
    stats: &mut super::Stats,
) -> Result<SpectralFilm, Error> {
    check(ctx.scene, grid)?;
    let binner = match ctx.scene.settings.spectral.monte_carlo() {
        Some((strategy, _)) => Binner::MonteCarlo { strategy },
        None => Binner::Exact(BinPrecomputed::new(ctx.plan, ctx.scene, grid)),
    };
    if let Binner::Exact(p) = &binner {
        stats.precompute += p.stats;
    }
    let (w, h, n) = (ctx.width() as usize, ctx.height() as usize, grid.n);
    let spp = ctx.spp();
    let rows: Vec<Vec<f64>> = pool.install(|| {
        (0..h)
            .into_par_iter()
            .map(|y| {
                let mut st = SampleState::default();
                let mut row = vec![0.0; w * n];
                let mut acc = vec![0.0; n];
                for x in 0..w {
                    acc.fill(0.0);
                    for s in 0..spp {
                        sample_bins(ctx, grid, &binner, (x as u32, y as u32, s), &mut st, &mut acc);
                    }
                    for (o, a) in row[x * n..(x + 1) * n].iter_mut().zip(&acc) {
                        *o = a / spp as f64;
                    }
                }
                row
            })
            .collect()
    });
    let values: Vec<f64> = rows.into_iter().flatten().collect();
    if values.iter().any(|v| !v.is_finite() || v.abs() > super::MAX_PIXEL) {
        return Err(Error::Input(
            InputError::msg("a spectral bin leaves the 32-bit float range".to_string())
                .with_hint("lower the lights' intensity"),
        ));
    }
    Ok(SpectralFilm { grid: grid.clone(), width: w, height: h, values })
}

/// Per-worker buffers of the bin pass.
#[derive(Default)]
struct SampleState {
    scratch: Scratch,
    counters: Counters,
    f: Vec<f32>,
}

/// Add sample `s` of pixel (px, py)'s bins to `out` (nothing when the ray misses or sees a
/// back face, as [`Context::sample`]).
fn sample_bins(
    ctx: &Context,
    grid: &BinGrid,
    binner: &Binner,
    (px, py, s): (u32, u32, u32),
    st: &mut SampleState,
    out: &mut [f64],
) {
    let super::integrator::CameraSample { ray, key, .. } =
        ctx.camera_ray(&ctx.pixel_pattern(px, py), px, py, s);
    let Some(Ok((hit, wo))) = ctx.visible_hit(&ray) else { return };
    debug_assert!(matches!(ctx.surface(hit.object as usize), Surface::Phong));
    let sc = ctx.scene;
    let material = sc.objects[hit.object as usize].material;
    let frame = hit.shading_frame();
    let wo_l = frame.to_local(wo);
    let mut lit = std::mem::take(&mut st.scratch.lit);
    ctx.gather_lights(&hit, &frame, wo_l, Shadows::Now, &mut lit, &mut st.counters);
    let pt = LitPoint { material, wo: wo_l, lit: &lit };
    match binner {
        Binner::Exact(pre) => exact_bins(ctx, grid, pre, &pt, &mut st.f, out),
        Binner::MonteCarlo { strategy } => {
            if let Wavelengths::Sampled(mc) = ctx.estimator().wavelengths(sc, key, s, ctx.spp()) {
                let lambda = &mc.lambda[..mc.n];
                let pdf = |l: f64| strategy.pdf(l);
                let wts: Vec<f64> =
                    lambda.iter().map(|&l| 1.0 / (mc.n as f64 * pdf(l as f64) * grid.width())).collect();
                mc_bins(ctx, grid, &pt, (lambda, &wts), &mut st.f, out);
            }
        }
    }
    st.scratch.lit = lit;
}

/// One pixel sample's shading point with the point and directional lights that reach it.
struct LitPoint<'a> {
    /// The material index.
    material: usize,
    /// ω_o in the shading frame.
    wo: Vec3,
    /// The lights that reach it, unoccluded.
    lit: &'a [super::integrator::LitLight],
}

/// The deterministic bins of one shading point: per lit light `g ×` the terms' per-bin data,
/// the mirror spike (1 nm nodes of ρ_s·I/(π r²)), the ambient means.
fn exact_bins(
    ctx: &Context,
    grid: &BinGrid,
    pre: &BinPrecomputed,
    &LitPoint { material, wo, lit }: &LitPoint,
    f: &mut Vec<f32>,
    out: &mut [f64],
) {
    let brdf = ctx.plan.brdfs[material].as_ref();
    let terms = &pre.terms[material];
    let (lanes, lane_bin) = &pre.lanes;
    for l in lit {
        let shape = ctx.plan.light_shape[l.light];
        brdf.walk_terms(l.wi_l, wo, |t, _, w| match &terms[t] {
            BinTerm::Const(c) if w.geometric != 0.0 => {
                let k = l.g * w.geometric as f64;
                out.iter_mut().zip(&c[shape]).for_each(|(o, c)| *o += k * c);
            }
            BinTerm::Table(tabs) if w.geometric != 0.0 => {
                tabs[shape].add_at(w.x, l.g * w.geometric as f64, out)
            }
            BinTerm::Rule(wts) => {
                f.resize(lanes.len(), 0.0);
                brdf.eval_term_lanes(t, l.wi_l, wo, lanes, f);
                for (k, v) in f.iter().enumerate() {
                    out[lane_bin[k]] += l.g * wts[shape][k] * *v as f64;
                }
            }
            _ => {}
        });
        spike(ctx, grid, material, wo, l, out);
    }
    if let Some(a) = &pre.ambient[material] {
        out.iter_mut().zip(a).for_each(|(o, a)| *o += a);
    }
}

/// The mirror spike of light `l` on `material` at the 1 nm nodes of the bins (when the mirror
/// ray meets the light's sphere): `ρ_s(cosθ_o, λ)·I(λ)/(π r²)` averaged per bin.
fn spike(
    ctx: &Context,
    grid: &BinGrid,
    material: usize,
    wo: Vec3,
    l: &super::integrator::LitLight,
    out: &mut [f64],
) {
    let light = &ctx.scene.lights[l.light];
    let (Some(d), Some(r)) = (&ctx.plan.materials[material].delta, light.spike_radius()) else { return };
    if !d.lights.contains(&l.light) || !mirror_meets_sphere(wo, l.wi_l, l.distance, r) {
        return;
    }
    let Some(rho) = ctx.plan.brdfs[material].specular_delta() else { return };
    let k = 1.0 / (std::f64::consts::PI * r * r);
    for (i, b, w) in grid.nodes() {
        let lambda = LAMBDA_MIN + i as f64;
        out[b] += w * k * rho.eval(wo.z as f64, lambda) * light.spectral_value(lambda);
    }
}

/// The Monte Carlo bins of one shading point: the radiance at each sampled λ_j (lights, spike,
/// ambient) times `wts[j] = 1/(N p(λ_j) w)`, added to λ_j's bin.
fn mc_bins(
    ctx: &Context,
    grid: &BinGrid,
    &LitPoint { material, wo, lit }: &LitPoint,
    (lambda, wts): (&[f32], &[f64]),
    f: &mut Vec<f32>,
    out: &mut [f64],
) {
    let sc = ctx.scene;
    let m = &sc.materials[material];
    let brdf = ctx.plan.brdfs[material].as_ref();
    let delta = ctx.plan.materials[material].delta.as_ref().and(brdf.specular_delta());
    let ambient = match (&sc.ambient, m.ambient_coefficient(brdf)) {
        (Some(a), Some(ka)) if ctx.plan.materials[material].ambient => Some((a, ka)),
        _ => None,
    };
    let mut radiance = vec![0.0f64; lambda.len()];
    f.resize(lambda.len(), 0.0);
    for l in lit {
        brdf.eval_lanes(l.wi_l, wo, lambda, f);
        let light = &sc.lights[l.light];
        for (j, r) in radiance.iter_mut().enumerate() {
            *r += l.g * f[j] as f64 * light.shape.spectrum.eval(lambda[j] as f64);
        }
        if let (Some(d), Some(rad)) = (&delta, light.spike_radius())
            && mirror_meets_sphere(wo, l.wi_l, l.distance, rad)
        {
            let k = 1.0 / (std::f64::consts::PI * rad * rad);
            for (j, r) in radiance.iter_mut().enumerate() {
                let lj = lambda[j] as f64;
                *r += k * d.eval(wo.z as f64, lj) * light.spectral_value(lj);
            }
        }
    }
    if let Some((a, ka)) = &ambient {
        for (j, r) in radiance.iter_mut().enumerate() {
            let lj = lambda[j] as f64;
            *r += ka.eval(lj) * a.radiance.eval(lj);
        }
    }
    for (j, r) in radiance.iter().enumerate() {
        if let Some(b) = grid.bin_of(lambda[j] as f64) {
            out[b] += r * wts[j];
        }
    }
}
