//! prism's colorimetry against colour-science fixtures (tools/fixtures/colour_fixtures.py →
//! tests/fixtures/colour/). Tolerances: XYZ ≤ 1e-6 absolute (0–100 scale), linear sRGB ≤ 1e-7,
//! ΔE00 ≤ 1e-4 against the published Sharma et al. 2005 values.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DVec3;
use prism::colour::{self, Cat, Observer, RgbImageView, RgbSpace, image_delta_e, srgb};
use prism::spectrum::table::{Table, parse_csv, parse_spd};
use prism::spectrum::{Blackbody, OutOfRange, Spectrum, Tabulated, data};
use serde_json::Value;

const XYZ_TOL: f64 = 1e-6;
const RGB_TOL: f64 = 1e-7;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixtures() -> Value {
    let p = root().join("tests/fixtures/colour/colour_fixtures.json");
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn v3(v: &Value) -> DVec3 {
    let a = v.as_array().unwrap();
    DVec3::new(a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap())
}

fn read_table(path: &Path) -> Table {
    let text = std::fs::read_to_string(path).unwrap();
    let name = path.display().to_string();
    if path.extension().is_some_and(|e| e == "spd") {
        parse_spd(&name, &text)
    } else {
        parse_csv(&name, &text)
    }
    .unwrap()
}

/// Every spectrum of a fixture file, piecewise linear, held at the ends (as `prism xyz` reads them).
fn spectra(file: &str) -> HashMap<String, Spectrum> {
    let t = read_table(&root().join("tests/fixtures/colour").join(file));
    let mut out = HashMap::new();
    for (j, n) in t.names.iter().enumerate() {
        let s = Tabulated::new(t.lambda.clone(), t.columns[j].clone(), OutOfRange::Clamp).unwrap();
        let name = if file.ends_with(".spd") { "spike".to_string() } else { n.clone() };
        out.insert(name, Spectrum::tabulated(s));
    }
    out
}

fn observer(v: &Value) -> Observer {
    Observer::parse(v.as_str().unwrap()).unwrap()
}

fn max_abs(a: DVec3, b: DVec3) -> f64 {
    (a - b).abs().max_element()
}

#[test]
fn xyz_srgb_lab_match_colour_science() {
    let fx = fixtures();
    let mut files: HashMap<String, HashMap<String, Spectrum>> = HashMap::new();
    let (mut worst_xyz, mut worst_rgb, mut worst_lab, mut n) = (0.0f64, 0.0f64, 0.0f64, 0);
    for case in fx["cases"].as_array().unwrap() {
        let file = case["file"].as_str().unwrap().to_string();
        let name = case["name"].as_str().unwrap();
        let sp = files.entry(file.clone()).or_insert_with(|| spectra(&file));
        let s = &sp[name];
        let obs = observer(&case["observer"]);
        let xyz = match case["illuminant"].as_str() {
            None => colour::emissive_xyz(obs, s),
            Some(id) => colour::reflectance_xyz(obs, s, &data::illuminant_spectrum(id).unwrap()),
        };
        let lin = srgb::xyz_to_linear_srgb(xyz / 100.0);
        let enc = srgb::encode_rgb(lin);
        let lab = colour::xyz_to_lab_d65(xyz / 100.0);
        let xy = colour::xyz_to_xy(xyz);
        let what = format!("{file}:{name} {} {:?} {}", case["mode"], case["illuminant"], obs.id());
        let (ex, el, er) = (
            max_abs(xyz, v3(&case["XYZ"])),
            max_abs(lin, v3(&case["srgb_linear"])),
            lab.max_abs_diff(colour::Lab::from_array(v3(&case["lab"]).to_array())),
        );
        assert!(ex <= XYZ_TOL, "{what}: XYZ {xyz:?} vs {}", case["XYZ"]);
        assert!(el <= RGB_TOL, "{what}: linear sRGB {lin:?} vs {}", case["srgb_linear"]);
        assert!(max_abs(enc, v3(&case["srgb"])) <= RGB_TOL, "{what}: sRGB {enc:?} vs {}", case["srgb"]);
        assert!(er <= 1e-6, "{what}: Lab {lab:?} vs {}", case["lab"]);
        let fxy = case["xy"].as_array().unwrap();
        assert!(
            (xy[0] - fxy[0].as_f64().unwrap()).abs() <= 1e-9
                && (xy[1] - fxy[1].as_f64().unwrap()).abs() <= 1e-9
        );
        worst_xyz = worst_xyz.max(ex);
        worst_rgb = worst_rgb.max(el);
        worst_lab = worst_lab.max(er);
        n += 1;
    }
    assert!(n >= 300);
    println!(
        "{n} cases: max |ΔXYZ| {worst_xyz:.1e} (0-100), max |Δ linear sRGB| {worst_rgb:.1e}, max |ΔLab| {worst_lab:.1e}"
    );
}

/// R0 from the raw n,k tables, computed by prism: must give the fixture's XYZ.
#[test]
fn metal_reflectances_from_raw_nk() {
    let fx = fixtures();
    let d65 = data::illuminant_spectrum("D65").unwrap();
    let mut checked = 0;
    for case in fx["cases"].as_array().unwrap() {
        if case["file"] != "metals_R0_1nm.csv" || case["illuminant"] != "D65" {
            continue;
        }
        let id = case["name"].as_str().unwrap();
        let t = read_table(&root().join("spectra/metals").join(format!("{id}.csv")));
        let n = Tabulated::new(t.lambda.clone(), t.column("n").unwrap().to_vec(), OutOfRange::Clamp).unwrap();
        let k = Tabulated::new(t.lambda.clone(), t.column("k").unwrap().to_vec(), OutOfRange::Clamp).unwrap();
        let lambda: Vec<f64> = (360..=830).map(f64::from).collect();
        let r0: Vec<f64> = lambda
            .iter()
            .map(|&l| {
                let (n, k) = (n.eval(l), k.eval(l));
                ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
            })
            .collect();
        let r = Spectrum::tabulated(Tabulated::new(lambda, r0, OutOfRange::Clamp).unwrap());
        let xyz = colour::reflectance_xyz(observer(&case["observer"]), &r, &d65);
        assert!(max_abs(xyz, v3(&case["XYZ"])) <= XYZ_TOL, "{id}: {xyz:?} vs {}", case["XYZ"]);
        checked += 1;
    }
    assert_eq!(checked, 2 * 15, "15 metal tables × 2 observers");
}

#[test]
fn planck_matches_colour_with_exact_constants() {
    for b in fixtures()["blackbody"].as_array().unwrap() {
        let (t, l, v) = (
            b["kelvin"].as_f64().unwrap(),
            b["lambda_nm"].as_f64().unwrap(),
            b["radiance"].as_f64().unwrap(),
        );
        let ours = Blackbody::new(t).unwrap().eval(l);
        assert!((ours / v - 1.0).abs() < 1e-12, "{t} K {l} nm: {ours} vs {v}");
    }
}

#[test]
fn rgb_spaces_match_colour_xyz_to_rgb() {
    let mut worst = 0.0f64;
    for c in fixtures()["rgb_spaces"].as_array().unwrap() {
        let space = RgbSpace::parse(c["space"].as_str().unwrap()).unwrap();
        let cat = Cat::parse(c["cat"].as_str().unwrap()).unwrap();
        let rgb = space.from_xyz(v3(&c["XYZ"]), cat);
        let e = max_abs(rgb, v3(&c["rgb"]));
        assert!(e <= 1e-12, "{space:?} {cat:?}: {rgb:?} vs {}", c["rgb"]);
        worst = worst.max(e);
        let back = space.to_xyz(rgb, cat);
        assert!(max_abs(back, v3(&c["XYZ"])) <= 1e-12);
    }
    println!("RGB spaces: max |Δ| {worst:.1e}");
}

#[test]
fn ciede2000_sharma_2005_all_34_pairs() {
    let pairs = fixtures()["sharma2005"].as_array().unwrap().clone();
    assert_eq!(pairs.len(), 34);
    let mut worst = 0.0f64;
    for (i, p) in pairs.iter().enumerate() {
        let lab = |v: &Value| colour::Lab::from_array(v3(v).to_array());
        let (a, b) = (lab(&p["lab1"]), lab(&p["lab2"]));
        let d = colour::delta_e_2000(a, b);
        let published = p["published"].as_f64().unwrap();
        assert!((d - published).abs() <= 1e-4, "pair {}: {d} vs published {published}", i + 1);
        assert!(
            (d - p["colour"].as_f64().unwrap()).abs() <= 1e-10,
            "pair {}: {d} vs colour {}",
            i + 1,
            p["colour"]
        );
        assert!((colour::delta_e_2000(b, a) - d).abs() <= 1e-12, "pair {} is symmetric", i + 1);
        worst = worst.max((d - published).abs());
    }
    println!("Sharma 2005: max |ΔE00 − published| = {worst:.1e}");
}

#[test]
fn image_delta_e_follows_conventions_section_5() {
    let f = &fixtures()["image_delta_e"];
    let (w, h) = (f["width"].as_u64().unwrap() as usize, f["height"].as_u64().unwrap() as usize);
    let px = |v: &Value| -> Vec<[f32; 3]> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let p = v3(p);
                [p.x as f32, p.y as f32, p.z as f32]
            })
            .collect()
    };
    let (r, t) = (px(&f["reference"]), px(&f["test"]));
    let s = image_delta_e(RgbImageView::new(w, h, &r), RgbImageView::new(w, h, &t)).unwrap();
    println!("{s}");
    assert_eq!(s.lit, f["lit"].as_u64().unwrap() as usize);
    for (ours, key) in
        [(s.mean, "mean"), (s.p99, "p99"), (s.max, "max"), (s.rmse, "rmse"), (s.rel_rmse, "rel_rmse")]
    {
        let exp = f[key].as_f64().unwrap();
        assert!((ours - exp).abs() <= 1e-9 * exp.abs().max(1.0), "{key}: {ours} vs {exp}");
    }
    assert!(image_delta_e(RgbImageView::new(w, h, &r), RgbImageView::new(h, w, &t)).is_err());
}

/// The sRGB matrices against their definition (IEC 61966-2-1, ITU-R BT.709 primaries): the
/// columns of RGB → XYZ are the primaries' XYZ, scaled so that RGB (1, 1, 1) is the D65 white
/// (x, y) = (0.3127, 0.3290) with Y = 1 (SMPTE RP 177's derivation, done here in f64). The
/// standard prints 4 digits: measured |printed − derived| ≤ 3.9e-5 for RGB → XYZ and ≤ 3.7e-4
/// for its inverse (3.2406 printed, 3.24097 derived); RGB (1, 1, 1) is D65 within 5.8e-5 and
/// the printed matrices' product is I within 4.0e-5.
#[test]
fn srgb_matrices_follow_from_the_primaries_and_white() {
    use glam::DMat3;
    let xyz_of = |x: f64, y: f64| DVec3::new(x / y, 1.0, (1.0 - x - y) / y);
    let p = DMat3::from_cols(xyz_of(0.64, 0.33), xyz_of(0.30, 0.60), xyz_of(0.15, 0.06));
    let white = xyz_of(0.3127, 0.3290);
    let s = p.inverse() * white;
    let derived = DMat3::from_cols(p.x_axis * s.x, p.y_axis * s.y, p.z_axis * s.z);
    let diff =
        |a: DMat3, b: DMat3| (0..3).map(|c| (a.col(c) - b.col(c)).abs().max_element()).fold(0.0, f64::max);
    let (e_fwd, e_inv) = (diff(srgb::SRGB_TO_XYZ, derived), diff(srgb::XYZ_TO_SRGB, derived.inverse()));
    println!("sRGB → XYZ: printed − derived ≤ {e_fwd:.1e}; XYZ → sRGB: ≤ {e_inv:.1e}");
    assert!(e_fwd <= 4e-5, "RGB → XYZ {:?} vs derived {derived:?}", srgb::SRGB_TO_XYZ);
    assert!(e_inv <= 4e-4, "XYZ → RGB {:?} vs derived {:?}", srgb::XYZ_TO_SRGB, derived.inverse());
    let w = srgb::linear_srgb_to_xyz(DVec3::ONE);
    assert!((w - white).abs().max_element() <= 7e-5, "RGB (1, 1, 1) → {w} vs D65 {white}");
    let e_id = diff(srgb::XYZ_TO_SRGB * srgb::SRGB_TO_XYZ, DMat3::IDENTITY);
    println!("white {:.1e}, product − I {e_id:.1e}", (w - white).abs().max_element());
    assert!(e_id <= 5e-5, "XYZ → RGB × RGB → XYZ − I: {e_id:e}");
}
