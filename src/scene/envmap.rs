//! An environment map: a lat-long image of linear sRGB radiance, each texel upsampled to a
//! spectrum as Mitsuba 3's `envmap` emitter does in its spectral variants
//! (mitsuba3 src/emitters/envmap.cpp, v3.0–v3.9; `docs/scene-format.md`, "Environment maps"):
//!
//! * **Texel spectra**: `f = 2·max(r, g, b)`, a sigmoid polynomial `S(λ)` fitted to
//!   `rgb / max(f, 10⁻⁸)` (largest component ½; Jakob & Hanika 2019, prism's table,
//!   [`RgbSigmoidPolynomial::from_table`]), stored as (S, f).
//! * **Lattice**: column j is centred at `u = (j + ½)/W` and wraps around (a periodic extra
//!   column); row i sits at `v = i/(H − 1)` (align-corners: row 0 is exactly the +Y pole).
//! * **Evaluation** at (u, v): the four surrounding texels' spectra are blended bilinearly, their
//!   factors f separately, and the radiance is `L(λ) = S̄(λ) · f̄ · scale · D65(λ)/N`, the D65
//!   white point as an illuminant (envmap.cpp `eval_spectrum`: `s * f * m_scale * m_d65`). This
//!   is not the upsampling of the bilinearly interpolated RGB. Here the light's normalised
//!   spectrum shape is the D65 part, and [`EnvMap`] answers `S̄(λ)·f̄`.
//! * **Directions** (local frame): `d(u, v) = (sin φ sin θ, cos θ, −cos φ sin θ)` with θ = πv,
//!   φ = 2πu, so +Y is up, u = 0 looks along −Z, u = ¼ along +X, u = ½ along +Z (the image
//!   centre). Inverse `u = atan2(d_x, −d_z)/2π mod 1`, `v = acos(d_y)/π`. World directions are
//!   `to_world · d`; `to_world` must be a rotation (or a mirror).
//!
//! Reading: OpenEXR (R, G, B channels; the `exr` crate) and Radiance `.hdr` (the `image` crate),
//! at least 2 × 3 texels (Mitsuba's minimum), every value finite and ≥ 0.

use std::path::Path;

use glam::{DMat3, DVec3};

use crate::error::{InputError, Location};
use crate::spectrum::RgbSigmoidPolynomial;

/// One texel: its spectrum `f · S(λ)` (before the D65 white point and the light's scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texel {
    /// The linear sRGB value read from the file.
    pub rgb: [f32; 3],
    /// `2·max(rgb)`: the factor on the sigmoid.
    pub f: f64,
    /// The sigmoid polynomial fitted to `rgb / max(f, 10⁻⁸)`.
    pub poly: RgbSigmoidPolynomial,
}

impl Texel {
    /// The texel of a finite, non-negative linear sRGB value (Mitsuba's upsampling).
    pub fn new(rgb: [f32; 3]) -> Texel {
        let f = 2.0 * rgb[0].max(rgb[1]).max(rgb[2]) as f64;
        let norm = rgb.map(|c| c as f64 / f.max(1e-8));
        let poly = if f == 0.0 {
            RgbSigmoidPolynomial::constant(0.0)
        } else {
            RgbSigmoidPolynomial::from_table(norm)
        };
        Texel { rgb, f, poly }
    }
}

/// The four texels around a direction and their bilinear weights (Mitsuba's lattice).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvLookup {
    /// Texel indices (row-major): (j, i), (j+1, i), (j, i+1), (j+1, i+1), columns wrapped.
    pub idx: [u32; 4],
    /// Their weights (≥ 0, sum 1).
    pub w: [f64; 4],
    /// `f̄ = Σ w_k f_k`, the blended factor.
    pub f: f64,
}

/// A lat-long environment map (module doc).
#[derive(Clone, Debug)]
pub struct EnvMap {
    /// The file as the scene names it.
    pub name: String,
    /// Columns W.
    pub width: usize,
    /// Rows H (row 0: +Y).
    pub height: usize,
    /// Row-major texels.
    pub texels: Vec<Texel>,
    /// The user's `scale` (the factor Mitsuba's `scale` and rgb modes use).
    pub scale: f64,
    /// Local → world rotation.
    pub to_world: DMat3,
    /// World → local (the transpose).
    pub to_local: DMat3,
}

impl EnvMap {
    /// A map of `width × height` linear sRGB values (row-major, row 0 = +Y); `name` is the file
    /// for messages. Every value must be finite and ≥ 0, the size at least 2 × 3, `to_world` a
    /// rotation or mirror, `scale` finite and ≥ 0.
    pub fn new(
        name: &str,
        width: usize,
        height: usize,
        rgb: &[[f32; 3]],
        scale: f64,
        to_world: DMat3,
    ) -> Result<EnvMap, InputError> {
        let at = |m: String| InputError::new(Location::file(name), m);
        if width < 2 || height < 3 {
            return Err(at(format!(
                "the environment map is {width} × {height} texels; it needs at least 2 × 3 (Mitsuba's minimum)"
            )));
        }
        if rgb.len() != width * height {
            return Err(at(format!("{} texels for a {width} × {height} image", rgb.len())));
        }
        for (k, p) in rgb.iter().enumerate() {
            if let Some(c) = p.iter().position(|v| !v.is_finite() || *v < 0.0) {
                return Err(at(format!(
                    "texel (x {}, y {}) has {} = {}; radiance must be finite and ≥ 0",
                    k % width,
                    k / width,
                    ["red", "green", "blue"][c],
                    p[c]
                ))
                .with_hint("clamp or repair the image (NaN, Inf and negative values have no radiance)"));
            }
        }
        if !(scale >= 0.0 && scale.is_finite()) {
            return Err(InputError::msg(format!(
                "the environment map's scale {scale} must be finite and ≥ 0"
            )));
        }
        let gram = to_world.transpose() * to_world;
        let off = (gram - DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(off < 1e-6) {
            return Err(InputError::msg(
                "an environment map's transform must be a rotation (or a mirror): no scale, shear or projection",
            ));
        }
        let texels = rgb.iter().map(|&p| Texel::new(p)).collect();
        Ok(EnvMap {
            name: name.to_string(),
            width,
            height,
            texels,
            scale,
            to_world,
            to_local: to_world.transpose(),
        })
    }

    /// Read `path` (`.exr` or `.hdr`, by content) as [`EnvMap::new`] does; `name` is how the
    /// scene names it.
    pub fn load(path: &Path, name: &str, scale: f64, to_world: DMat3) -> Result<EnvMap, InputError> {
        let (w, h, rgb) = read_image(path, name)?;
        EnvMap::new(name, w, h, &rgb, scale, to_world)
    }

    /// The local direction of (u, v) (module doc).
    #[inline]
    pub fn uv_to_local(u: f64, v: f64) -> DVec3 {
        let (st, ct) = (std::f64::consts::PI * v).sin_cos();
        let (sp, cp) = (2.0 * std::f64::consts::PI * u).sin_cos();
        DVec3::new(sp * st, ct, -cp * st)
    }

    /// (u, v) ∈ [0, 1)² × [0, 1] of the unit local direction `d`.
    #[inline]
    pub fn local_to_uv(d: DVec3) -> (f64, f64) {
        let u = d.x.atan2(-d.z) / (2.0 * std::f64::consts::PI);
        let u = u - u.floor();
        (if u >= 1.0 { 0.0 } else { u }, d.y.clamp(-1.0, 1.0).acos() / std::f64::consts::PI)
    }

    /// The texels and weights at (u, v), as Mitsuba's `eval_spectrum`: shift u by half a texel,
    /// wrap, scale to the (W + 1) × H lattice, clamp the cell.
    pub fn lookup_uv(&self, u: f64, v: f64) -> EnvLookup {
        let (w, h) = (self.width, self.height);
        let mut x = u - 0.5 / w as f64;
        x -= x.floor();
        let mut y = v - v.floor();
        if v >= 1.0 {
            y = 1.0;
        }
        let (x, y) = (x * w as f64, y * (h - 1) as f64);
        let j = (x as usize).min(w - 1);
        let i = (y as usize).min(h - 2);
        let (fx, fy) = (x - j as f64, y - i as f64);
        let j1 = if j + 1 == w { 0 } else { j + 1 };
        let idx = [i * w + j, i * w + j1, (i + 1) * w + j, (i + 1) * w + j1].map(|k| k as u32);
        let wts = [(1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy];
        let f = (0..4).map(|k| wts[k] * self.texels[idx[k] as usize].f).sum();
        EnvLookup { idx, w: wts, f }
    }

    /// The lookup of the unit world direction `wi` (toward the environment).
    #[inline]
    pub fn lookup(&self, wi: DVec3) -> EnvLookup {
        let (u, v) = Self::local_to_uv((self.to_local * wi).normalize());
        self.lookup_uv(u, v)
    }

    /// `S̄(λ) · f̄` at a lookup: the radiance once multiplied by the light's `scale × S_norm(λ)`.
    #[inline]
    pub fn spectrum(&self, l: &EnvLookup, lambda: f64) -> f64 {
        let s: f64 = (0..4).map(|k| l.w[k] * self.texels[l.idx[k] as usize].poly.eval(lambda)).sum();
        s * l.f
    }

    /// The bilinear blend of the texels' linear sRGB (Mitsuba's RGB variants), unscaled.
    pub fn rgb(&self, l: &EnvLookup) -> DVec3 {
        (0..4)
            .map(|k| {
                let p = self.texels[l.idx[k] as usize].rgb;
                DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * l.w[k]
            })
            .sum()
    }

    /// Texels whose factor f is 0 (black) need no spectrum.
    pub fn is_black(&self, k: usize) -> bool {
        self.texels[k].f == 0.0
    }
}

/// Read an EXR (by its magic number) or a Radiance HDR as linear RGB rows.
fn read_image(path: &Path, name: &str) -> Result<(usize, usize, Vec<[f32; 3]>), InputError> {
    let at = |m: String| InputError::new(Location::file(name), m);
    let bytes = crate::limits::read_bytes(path).map_err(|e| match e {
        crate::limits::ReadFailure::Io(io) if io.kind() == std::io::ErrorKind::NotFound => {
            at("no such file".to_string())
        }
        other => at(format!("cannot read the environment map: {other}")),
    })?;
    if bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        return read_exr(&bytes).map_err(|m| at(format!("cannot read the EXR environment map: {m}")));
    }
    if bytes.starts_with(b"#?") {
        let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Hdr)
            .map_err(|e| at(format!("cannot read the Radiance HDR environment map: {e}")))?
            .into_rgb32f();
        let (w, h) = (img.width() as usize, img.height() as usize);
        return Ok((w, h, img.pixels().map(|p| p.0).collect()));
    }
    Err(at("not an OpenEXR or Radiance HDR image (no magic number)".to_string())
        .with_hint("environment maps are lat-long .exr or .hdr files"))
}

/// The first layer's R, G, B channels of an EXR in memory.
fn read_exr(bytes: &[u8]) -> Result<(usize, usize, Vec<[f32; 3]>), String> {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| e.to_string())?;
    let layer = &img.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let get = |n: &str| crate::texture::image_file::exr_channel_f32(layer, n);
    let (Some(r), Some(g), Some(b)) = (get("R"), get("G"), get("B")) else {
        return Err("it has no R, G, B channels".into());
    };
    Ok((w, h, (0..w * h).map(|i| [r[i], g[i], b[i]]).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mitsubas_axes() {
        // +Y up; u = 0 → −Z, ¼ → +X, ½ → +Z, ¾ → −X (envmap.cpp uv_to_direction)
        let near = |a: DVec3, b: DVec3| (a - b).length() < 1e-12;
        assert!(near(EnvMap::uv_to_local(0.3, 0.0), DVec3::Y));
        assert!(near(EnvMap::uv_to_local(0.0, 0.5), DVec3::NEG_Z));
        assert!(near(EnvMap::uv_to_local(0.25, 0.5), DVec3::X));
        assert!(near(EnvMap::uv_to_local(0.5, 0.5), DVec3::Z));
        assert!(near(EnvMap::uv_to_local(0.75, 0.5), DVec3::NEG_X));
        for k in 0..200 {
            let (u, v) = ((k as f64 * 0.618_034).fract(), 0.01 + 0.98 * (k as f64 * 0.414_214).fract());
            let (u2, v2) = EnvMap::local_to_uv(EnvMap::uv_to_local(u, v));
            assert!((u - u2).abs() < 1e-12 && (v - v2).abs() < 1e-12, "{u} {v} → {u2} {v2}");
        }
    }

    #[test]
    fn the_lattice_is_mitsubas() {
        // 4 × 3: a lookup at a texel's own (u, v) returns that texel alone
        let rgb: Vec<[f32; 3]> = (0..12).map(|k| [k as f32, 1.0, 0.5]).collect();
        let m = EnvMap::new("t", 4, 3, &rgb, 1.0, DMat3::IDENTITY).unwrap();
        for i in 0..3 {
            for j in 0..4 {
                let l = m.lookup_uv((j as f64 + 0.5) / 4.0, i as f64 / 2.0);
                let k = l.w.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
                assert_eq!((l.idx[k] as usize, l.w[k]), (i * 4 + j, 1.0), "texel ({j}, {i}): {l:?}");
            }
        }
        // u = 0 lies half-way between the last column and the first (periodic)
        let l = m.lookup_uv(0.0, 0.5);
        assert_eq!((l.idx[0], l.idx[1]), (4 + 3, 4));
        assert!((l.w[0] - 0.5).abs() < 1e-12 && (l.w[1] - 0.5).abs() < 1e-12);
        let bad = [[f32::NAN, 0.0, 0.0]; 12];
        assert!(EnvMap::new("t", 4, 3, &bad, 1.0, DMat3::IDENTITY).is_err());
        assert!(EnvMap::new("t", 4, 2, &rgb[..8], 1.0, DMat3::IDENTITY).is_err());
        assert!(EnvMap::new("t", 4, 3, &rgb, 1.0, DMat3::from_diagonal(DVec3::splat(2.0))).is_err());
    }
}
