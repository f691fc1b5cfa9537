//! The exact CIE XYZ of copper (Johnson & Christy 1972) under D65 at a chosen angle of
//! incidence, as another renderer's test would use it as the expected value.
//!
//! X = Σ F(θ, λ) S(λ) x̄(λ) / Σ S(λ) ȳ(λ) over 360–830 nm at 1 nm (a perfect white has Y = 1),
//! with F the exact unpolarised conductor Fresnel reflectance of η(λ) = n(λ) + i k(λ) and S the
//! CIE D65 table; then xy, linear sRGB (IEC 61966-2-1) and CIELAB (D65 white).
//!
//! `cargo run --release --example copper_xyz -- [THETA_DEG] [METAL_ID]` (default 45, Cu).

use prism::brdf::conductor::conductor_polarized_f64;
use prism::colour::{lab::xyz_to_lab_d65, srgb::xyz_to_linear_srgb};
use prism::spectrum::metals::Library;
use prism::spectrum::observer::{Observer, radiance_to_xyz};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let theta: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(45.0);
    let id = args.get(2).map(String::as_str).unwrap_or("Cu");
    if !(0.0..=90.0).contains(&theta) {
        return Err(format!("θ = {theta}° is outside [0, 90]").into());
    }
    let metal = Library::new().metal(id)?;
    let d65 = prism::spectrum::data::illuminant_spectrum("D65")?;
    let cos = theta.to_radians().cos();
    let fresnel = |l: f64| conductor_polarized_f64(cos, metal.n.eval(l), metal.k.eval(l)).unpolarized();
    let white = radiance_to_xyz(Observer::Cie1931_2, |l| d65.eval(l)).y;
    let xyz = radiance_to_xyz(Observer::Cie1931_2, |l| fresnel(l) * d65.eval(l)) / white;
    let sum = xyz.x + xyz.y + xyz.z;
    let rgb = xyz_to_linear_srgb(xyz);
    let lab = xyz_to_lab_d65(xyz);
    println!("{id} at θ = {theta}° under D65 (CIE 1931 2°, 1 nm sums over 360–830 nm)");
    println!("XYZ        {:.9} {:.9} {:.9}", xyz.x, xyz.y, xyz.z);
    println!("xy         {:.6} {:.6}", xyz.x / sum, xyz.y / sum);
    println!("sRGB lin.  {:.6} {:.6} {:.6}", rgb.x, rgb.y, rgb.z);
    println!("CIELAB     {:.4} {:.4} {:.4}", lab.l, lab.a, lab.b);
    Ok(())
}
