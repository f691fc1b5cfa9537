//! The rows that are functions rather than registered models: the exact conductor Fresnel
//! (f32 production path against the f64 path of the same `reflectances<T: Real>` formula),
//! Schlick's approximation (f32 against f64), the exact dielectric Fresnel (against Cook &
//! Torrance's independent form, [`super::reference::dielectric_ct`]), and the point light's
//! irradiance scale `I·f_att(d)·cosθ` as the renderer forms it ([`crate::scene::Light::sample`]),
//! over distances 10⁻⁹…10⁹ m, at shading points up to 10⁹ m from the origin.

use glam::DVec3;

use super::reference::dielectric_ct;
use super::sweep::{RowStats, condition};
use crate::brdf::conductor::{conductor_f32, conductor_f64};
use crate::brdf::fresnel::dielectric;
use crate::brdf::guard;
use crate::brdf::schlick::{fresnel_schlick, fresnel_schlick_f32};
use crate::scene::light::{Attenuation, Light, LightKind, LightUnit};
use crate::spectrum::Spectrum;

/// Points one slice of the Fresnel rows evaluates (a point-light slice: 224, one attenuation
/// mode and intensity over every origin, distance and cosine).
pub const POINTS_PER_SLICE: usize = 64 * COS_FINE.len();

/// cosθ of the function rows: the model grid's cosines and more toward both ends.
pub const COS_FINE: [f64; 30] = [
    1.0,
    1.0 - 1e-7,
    0.999,
    0.99,
    0.95,
    0.9,
    0.8,
    0.7,
    0.6,
    0.5,
    0.4,
    0.3,
    0.2,
    0.15,
    0.1,
    0.05,
    0.02,
    0.01,
    5e-3,
    1e-3,
    1e-4,
    1e-5,
    1e-6,
    1e-7,
    1e-9,
    1e-20,
    1e-38,
    0.0,
    -1e-7,
    -0.5,
];

/// A function row: `eval(slice, count, stats)` evaluates slice `slice` of `count`.
pub struct FunctionRow {
    /// Row label.
    pub label: &'static str,
    /// The evaluation of one slice.
    pub eval: fn(usize, usize, &mut RowStats),
}

/// Every function row.
pub fn rows() -> Vec<FunctionRow> {
    vec![
        FunctionRow { label: "fresnel-conductor", eval: conductor },
        FunctionRow { label: "fresnel-schlick", eval: schlick },
        FunctionRow { label: "fresnel-dielectric", eval: dielectric_row },
        FunctionRow { label: "point-light", eval: point_light },
    ]
}

/// `i`-th of `n` values log-spaced over [lo, hi], with `specials` placed at the start.
pub fn log_value(i: usize, n: usize, lo: f64, hi: f64, specials: &[f64]) -> f64 {
    if i < specials.len() {
        return specials[i];
    }
    let (i, n) = (i - specials.len(), n.saturating_sub(specials.len()).max(2));
    let t = i as f64 / (n - 1) as f64;
    (lo.ln() + t * (hi.ln() - lo.ln())).exp()
}

fn conductor(slice: usize, count: usize, s: &mut RowStats) {
    let n = log_value(slice, count, 1e-3, 100.0, &[1e-3, 100.0, 1.0, 0.1, 1.5, 10.0]) as f32;
    for kk in 0..64 {
        let k = log_value(kk, 64, 1e-3, 1000.0, &[0.0, 1000.0, 1e-3, 1.0, 10.0]) as f32;
        for &c in &COS_FINE {
            let c = c as f32;
            let v = conductor_f32(c, n, k);
            let r = conductor_f64(c as f64, n as f64, k as f64);
            let p = [
                conductor_f32(c.next_up(), n, k),
                conductor_f32(c, n.next_up(), k),
                conductor_f32(c, n, k.next_up()),
            ];
            s.record(v, false, Some(r), condition(v, &p), &|| format!("cosθ={c} n={n} k={k}"));
        }
    }
}

fn schlick(slice: usize, count: usize, s: &mut RowStats) {
    for kk in 0..64 {
        let f0 =
            if kk + slice == 0 { 0.0 } else { ((slice * 64 + kk) as f64 / (count * 64 - 1) as f64) as f32 };
        for &c in &COS_FINE {
            let c = c as f32;
            let v = fresnel_schlick_f32(f0, c);
            let r = fresnel_schlick(f0 as f64, c as f64);
            let p = [fresnel_schlick_f32(f0, c.next_up()), fresnel_schlick_f32(f0.next_up(), c)];
            s.record(v, false, Some(r), condition(v, &p), &|| format!("cosθ={c} f0={f0}"));
        }
    }
}

fn dielectric_row(slice: usize, count: usize, s: &mut RowStats) {
    let eta = log_value(slice, count, 1e-3, 100.0, &[1e-3, 100.0, 1.0, 1.5, 1.0 / 1.5]) as f32;
    for kk in 0..64 {
        // a second index, so a slice is 64 × cos points like the others: η·(1 + kk·10⁻³)
        let e = eta * (1.0 + kk as f32 * 1e-3);
        for &c in &COS_FINE {
            let c = c as f32;
            let f = |c: f32, e: f32| dielectric(c as f64, e as f64) as f32; // the production cast
            let v = f(c, e);
            let (cc, ee) = if c < 0.0 { (-(c as f64), 1.0 / e as f64) } else { (c as f64, e as f64) };
            let r = if ee == 1.0 { 0.0 } else { dielectric_ct(cc.min(1.0), ee) };
            let p = [f(c.next_up(), e), f(c, e.next_up())];
            s.record(v, false, Some(r), condition(v, &p), &|| format!("cosθ={c} η={e}"));
        }
    }
}

const DIST: [f64; 7] = [1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9];
const ORIGIN: [f64; 4] = [0.0, 1.0, 1e6, 1e9];

fn point_light(slice: usize, _count: usize, s: &mut RowStats) {
    let atts = [
        Attenuation::InverseSquare,
        Attenuation::Quadratic { a: 1.0, b: 0.5, c: 0.25, clamp: false },
        Attenuation::Quadratic { a: 0.0, b: 0.0, c: 1.0, clamp: true },
        Attenuation::None,
    ];
    let att = atts[slice % atts.len()];
    let intensity = [1e-3, 1.0, 1e3][(slice / atts.len()) % 3];
    let shape = Spectrum::Constant(1.0);
    for &o in &ORIGIN {
        let p = DVec3::new(o, -o, 0.5 * o);
        for &d in &DIST {
            for (ci, &c) in super::grid::COS.iter().enumerate() {
                let c = c.clamp(-1.0, 1.0);
                let dir = DVec3::new((1.0 - c * c).max(0.0).sqrt(), 0.0, c);
                let light = Light::new(
                    LightKind::Point { position: p + d * dir },
                    "E",
                    &shape,
                    LightUnit::IntensityScale(intensity),
                    att,
                )
                .expect("a valid light");
                let g0 = guard::count();
                let v = irradiance(&light, p);
                let guarded = guard::count() != g0;
                // the reference is the irradiance of the geometry as represented (f64
                // positions), so the error is the evaluation's; how far the represented
                // geometry is from the intended one is the condition: the change under a 1-ulp
                // move of the light's f64 position, in units of the f64 roundoff (a light 1e-9
                // m from a point 1e6 m out is 1e-9 m only to a few digits)
                let r = (!guarded).then(|| {
                    let q = light_position(&light) - p;
                    let d = q.length();
                    light.scale * att.factor(d) * (q.z / d).max(0.0)
                });
                let position = light_position(&light);
                let moved = |q: DVec3| {
                    let mut l2 = light.clone();
                    l2.kind = LightKind::Point { position: q };
                    irradiance(&l2, p)
                };
                let ulp = |x: f64| x.next_up();
                let pert = [
                    moved(DVec3::new(ulp(position.x), position.y, position.z)),
                    moved(DVec3::new(position.x, position.y, ulp(position.z))),
                ];
                let cond = condition(v, &pert) * super::U32 / (f64::EPSILON / 2.0);
                s.record(v, guarded, r, cond, &|| {
                    format!("I={intensity} {att:?} at |p|≈{o} d={d} cosθ={c} (#{ci})")
                });
            }
        }
    }
}

fn light_position(l: &Light) -> DVec3 {
    // The sweep builds point lights only; the others have no single position.
    let LightKind::Point { position } = l.kind else { return DVec3::ZERO };
    position
}

/// The renderer's g = I·f_att(d)·cosθ_i for a surface with normal +z at `p`
/// (`integrator::gather_lights`), as the f32 the lanes carry; NaN if the sample is not finite.
fn irradiance(light: &Light, p: DVec3) -> f32 {
    let ls = light.sample(p);
    let cos = ls.wi.z;
    let g = if cos > 0.0 { ls.value * cos } else { 0.0 };
    if ls.wi.is_finite() && ls.value.is_finite() { g as f32 } else { f32::NAN }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_values_start_with_the_specials_and_span_the_range() {
        assert_eq!(log_value(0, 10, 1e-3, 100.0, &[5.0]), 5.0);
        assert!((log_value(1, 10, 1e-3, 100.0, &[5.0]) - 1e-3).abs() < 1e-15);
        assert!((log_value(9, 10, 1e-3, 100.0, &[5.0]) - 100.0).abs() < 1e-12);
    }
}
