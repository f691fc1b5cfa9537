//! Each Monte Carlo wavelength strategy is unbiased for the continuous integral of the
//! piecewise-linear product (spectrum × light × CMF, computed exactly by `continuous_xyz`):
//! |estimate − target| ≤ 4σ̂/√n per XYZ channel with n ≥ 10⁶ samples, on a smooth spectrum, a
//! 2 nm spike and a step. The gap between that integral and the 1 nm sum (the exact target of
//! the deterministic rules) is printed and bounded just above its measured value.

use glam::DVec3;
use prism::colour::Observer;
use prism::spectrum::{
    McStrategy, OutOfRange, SampledSpectrum, Spectrum, Tabulated, continuous_xyz, data, estimate_xyz,
    stratified_u, sum_1nm_xyz,
};

const N_SAMPLES: usize = 1 << 20;

/// SplitMix64: a tiny deterministic generator for the tests.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

fn tab(l: Vec<f64>, v: Vec<f64>) -> Spectrum {
    Spectrum::tabulated(Tabulated::new(l, v, OutOfRange::Clamp).unwrap())
}

fn test_spectra() -> Vec<(&'static str, Spectrum)> {
    // smooth: a sum of two bumps on an irregular 7 nm grid (piecewise linear between its points)
    let l: Vec<f64> = (0..70).map(|i| 358.0 + 7.0 * i as f64).collect();
    let v = l
        .iter()
        .map(|x| {
            0.2 + 0.6 * (-((x - 600.0) / 50.0).powi(2)).exp() + 0.3 * (-((x - 450.0) / 30.0).powi(2)).exp()
        })
        .collect();
    let smooth = tab(l, v);
    // a 2 nm wide spike (triangle, base 2 nm) centred off the 1 nm grid
    let spike = tab(vec![549.3, 550.3, 551.3], vec![0.0, 1.0, 0.0]);
    // a step from 0.1 to 0.9 between 579.6 and 579.7 nm
    let step = tab(vec![579.6, 579.7], vec![0.1, 0.9]);
    vec![("smooth", smooth), ("spike 2 nm", spike), ("step", step)]
}

/// Mean and standard error of the per-unit XYZ estimates.
fn mean_se(sum: DVec3, sum2: DVec3, n: usize) -> (DVec3, DVec3) {
    let nf = n as f64;
    let mean = sum / nf;
    let var = (sum2 / nf - mean * mean).max(DVec3::ZERO) * (nf / (nf - 1.0));
    (mean, (var / nf).map(f64::sqrt))
}

/// iid samples (`spp = None`) or pixels of `spp` stratified samples (the unit is a pixel).
/// All spectra share the wavelengths (and the light's values) of each sample; per spectrum:
/// (mean, standard error, number of samples).
fn estimate<const N: usize>(
    strategy: McStrategy,
    fs: &[Spectrum],
    light: &Spectrum,
    spp: Option<u32>,
) -> Vec<(DVec3, DVec3, usize)> {
    let cmf = Observer::Cie1931_2.cmf();
    let mut rng = Rng(0x5EED ^ N as u64 ^ (strategy as u64) << 8);
    let spp_n = spp.unwrap_or(1);
    let units = N_SAMPLES / spp_n as usize;
    let mut s1 = vec![DVec3::ZERO; fs.len()];
    let mut s2 = vec![DVec3::ZERO; fs.len()];
    let mut acc = vec![DVec3::ZERO; fs.len()];
    for p in 0..units {
        acc.fill(DVec3::ZERO);
        for s in 0..spp_n {
            let xi = rng.uniform();
            let u = match spp {
                None => xi,
                Some(spp) => stratified_u(s, spp, N, p as u64 * 0x9E37_79B9 + 17, xi),
            };
            let wl = strategy.sample::<N>(u);
            let l = light.sample(&wl);
            for (a, f) in acc.iter_mut().zip(fs) {
                let v: SampledSpectrum<N> = f.sample(&wl) * l;
                *a += estimate_xyz(&wl, &v, cmf);
            }
        }
        for i in 0..fs.len() {
            let e = acc[i] / spp_n as f64;
            s1[i] += e;
            s2[i] += e * e;
        }
    }
    (0..fs.len())
        .map(|i| {
            let (m, se) = mean_se(s1[i], s2[i], units);
            (m, se, units * spp_n as usize)
        })
        .collect()
}

fn check<const N: usize>(strategy: McStrategy, spp: Option<u32>) {
    let obs = Observer::Cie1931_2;
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let y = sum_1nm_xyz(obs, &[&d65]).y;
    let light = d65.scaled(1.0 / y);
    let spectra = test_spectra();
    let fs: Vec<Spectrum> = spectra.iter().map(|(_, f)| f.clone()).collect();
    let est = estimate::<N>(strategy, &fs, &light, spp);
    for ((name, f), (m, se, n)) in spectra.iter().zip(est) {
        let target = continuous_xyz(obs, &[f, &light]).unwrap();
        assert!(n >= 1_000_000);
        let z = (m - target).abs() / se;
        println!(
            "{:>7} N={N:2} {:>14} {name:>10}: target Y {:.8}, estimate {:.8} ± {:.1e}, |Δ|/σ̂ = ({:.2}, {:.2}, {:.2})",
            strategy.id(),
            spp.map(|s| format!("stratified {s}")).unwrap_or("iid".into()),
            target.y,
            m.y,
            se.y,
            z.x,
            z.y,
            z.z
        );
        for c in 0..3 {
            assert!(
                se[c] > 0.0 && (m[c] - target[c]).abs() <= 4.0 * se[c],
                "{} N={N} {spp:?} {name}: channel {c}: {m:?} vs {target:?} (σ̂ {se:?})",
                strategy.id()
            );
        }
    }
}

#[test]
fn uniform_hero_is_unbiased() {
    check::<4>(McStrategy::UniformHero, None);
    check::<8>(McStrategy::UniformHero, None);
    check::<16>(McStrategy::UniformHero, None);
}

#[test]
fn visible_is_unbiased() {
    check::<4>(McStrategy::Visible, None);
    check::<8>(McStrategy::Visible, None);
    check::<16>(McStrategy::Visible, None);
}

#[test]
fn stratified_across_pixel_samples_is_unbiased() {
    check::<4>(McStrategy::UniformHero, Some(16));
    check::<4>(McStrategy::Visible, Some(24));
    check::<8>(McStrategy::Visible, Some(64));
}

#[test]
fn gap_between_continuous_integral_and_1nm_sum() {
    let obs = Observer::Cie1931_2;
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let light = d65.scaled(1.0 / sum_1nm_xyz(obs, &[&d65]).y);
    // largest |gap|/Y per spectrum allowed, just above the measured (X, Y, Z) gaps/Y:
    // smooth (−6.37e-5, −7.25e-6, −8.94e-5), spike (−7.19e-5, −2.26e-4, +2.03e-6),
    // step (−3.05e-3, −2.87e-3, −9.99e-6)
    let bounds = [1.0e-4, 2.5e-4, 3.3e-3];
    for ((name, f), bound) in test_spectra().into_iter().zip(bounds) {
        let c = continuous_xyz(obs, &[&f, &light]).unwrap();
        let s = sum_1nm_xyz(obs, &[&f, &light]);
        let rel = (c - s) / s.y;
        println!(
            "{name:>10}: 1 nm sum XYZ ({:.7}, {:.7}, {:.7}), continuous ({:.7}, {:.7}, {:.7}), gap/Y ({:+.2e}, {:+.2e}, {:+.2e})",
            s.x, s.y, s.z, c.x, c.y, c.z, rel.x, rel.y, rel.z
        );
        assert!(rel.abs().max_element() < bound, "{name}: gap/Y {rel:?} (allowed {bound:e})");
    }
}

/// `continuous_xyz` (the Monte Carlo target) against composite Simpson on 0.005 nm cells that
/// align with every breakpoint of the test spectra and of the 1 nm CMF (so each cell's
/// integrand is a cubic and Simpson is exact up to rounding).
#[test]
fn continuous_integral_is_exact() {
    let obs = Observer::Cie1931_2;
    let cmf = obs.cmf();
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let light = d65.scaled(1.0 / sum_1nm_xyz(obs, &[&d65]).y);
    for (name, f) in test_spectra() {
        let exact = continuous_xyz(obs, &[&f, &light]).unwrap();
        let h = 0.005;
        let n = (470.0 / h) as usize;
        let g = |l: f64| cmf.at(l) * (f.eval(l) * light.eval(l));
        let mut simpson = DVec3::ZERO;
        for i in 0..n {
            let a = 360.0 + i as f64 * h;
            let b = 360.0 + (i + 1) as f64 * h;
            simpson += (g(a) + 4.0 * g(0.5 * (a + b)) + g(b)) * (h / 6.0);
        }
        simpson /= cmf.y_sum;
        let e = (simpson - exact).abs().max_element() / exact.y;
        println!("{name:>10}: continuous_xyz vs Simpson on 0.005 nm cells: relative {e:.1e}");
        assert!(e < 1e-11, "{name}: {exact:?} vs {simpson:?}");
        let gap = (sum_1nm_xyz(obs, &[&f, &light]) - exact).abs().max_element() / exact.y;
        assert!(gap > 1e-6, "{name}: the 1 nm sum and the continuous integral differ ({gap:e})");
    }
}
