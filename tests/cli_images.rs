//! The image tools: `prism diff` (exit 3 past `--threshold`, `--error-image`, EXR
//! chromaticities), `prism info` and `prism convert`.

use std::path::{Path, PathBuf};
use std::process::Output;

use exr::prelude::*;
use prism::output::LinearImage;

#[path = "common/cli.rs"]
mod cli;
use cli::prism;

fn tmpdir(name: &str) -> PathBuf {
    cli::scratch("cli-images", name)
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn assert_usage_error(o: &Output, want: &str) {
    let e = err(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: ") && e.contains(want), "want {want:?} in {e}");
}

/// A w × h image of constant colour `c`, with pixel (0, 0) set to `first`.
fn image(w: usize, h: usize, c: [f32; 3], first: [f32; 3]) -> LinearImage {
    let mut rgb = vec![c; w * h];
    rgb[0] = first;
    LinearImage { width: w, height: h, rgb, ..Default::default() }
}

fn write(img: &LinearImage, p: &Path) {
    prism::output::write(img, p, &Default::default()).unwrap();
}

/// An EXR of R, G, B planes (and the given extra channel values) with chromaticities `c`
/// (red, green, blue, white xy), written with the exr crate, not prism.
fn write_exr_with(p: &Path, w: usize, h: usize, rgb: [f32; 3], c: [[f32; 2]; 4], r_values: Option<Vec<f32>>) {
    let n = w * h;
    let r = r_values.unwrap_or_else(|| vec![rgb[0]; n]);
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> =
        [("R", r), ("G", vec![rgb[1]; n]), ("B", vec![rgb[2]; n])]
            .into_iter()
            .map(|(name, v)| AnyChannel::new(name, FlatSamples::F32(v)))
            .collect();
    let layer =
        Layer::new((w, h), LayerAttributes::default(), Encoding::UNCOMPRESSED, AnyChannels::sort(list));
    let mut img = Image::from_layer(layer);
    let v = |a: [f32; 2]| Vec2(a[0], a[1]);
    img.attributes.chromaticities = Some(exr::meta::attribute::Chromaticities {
        red: v(c[0]),
        green: v(c[1]),
        blue: v(c[2]),
        white: v(c[3]),
    });
    img.write().to_file(p).unwrap();
}

fn diff_json(a: &Path, b: &Path) -> serde_json::Value {
    let o = prism().arg("diff").arg(a).arg(b).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn diff_exits_3_past_the_threshold_and_0_within_it() {
    let d = tmpdir("threshold");
    let (a, b) = (d.join("a.exr"), d.join("b.exr"));
    write(&image(8, 4, [0.5, 0.5, 0.5], [0.5, 0.5, 0.5]), &a);
    write(&image(8, 4, [0.5, 0.5, 0.55], [0.5, 0.5, 0.55]), &b);
    let j = diff_json(&a, &b);
    let mean = j["mean_delta_e00"].as_f64().unwrap();
    assert!(mean > 1.0, "{j}");
    // RMSE over all channels: one channel of three is off by 0.05
    let rmse = (0.05f64 * 0.05 / 3.0).sqrt();
    assert!((j["rmse"].as_f64().unwrap() - rmse).abs() < 1e-7, "{j}");
    let run = |args: &[&str]| prism().arg("diff").arg(&a).arg(&b).args(args).output().unwrap();
    for (args, code) in [
        (vec!["--threshold".to_string(), format!("{}", mean * 1.01)], 0),
        (vec!["--threshold".to_string(), format!("{}", mean * 0.99)], 3),
        (vec!["--threshold".into(), format!("{}", rmse * 1.01), "--metric".into(), "rmse".into()], 0),
        (vec!["--threshold".into(), format!("{}", rmse * 0.99), "--metric".into(), "rmse".into()], 3),
        (vec!["--threshold".into(), "0".into(), "--metric".into(), "max".into()], 3),
    ] {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&refs);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", err(&o));
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("ΔE00 lit mean"),
            "the report is printed either way"
        );
        if code == 3 {
            assert!(err(&o).starts_with("images differ: "), "{}", err(&o));
        }
    }
    // identical images are within a zero threshold
    let o = prism().arg("diff").arg(&a).arg(&a).args(["--threshold", "0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_usage_error(&run(&["--threshold", "-1"]), "--threshold: threshold -1 must be finite and ≥ 0");
    assert_usage_error(&run(&["--metric", "p99"]), "--threshold <THRESHOLD>");
    assert_usage_error(&run(&["--threshold", "1", "--metric", "psnr"]), "invalid value 'psnr'");
}

/// Width, height, pixels and tEXt chunks of an 8-bit RGB PNG.
type Png8 = (usize, usize, Vec<[u8; 3]>, Vec<(String, String)>);

fn read_png8(p: &Path) -> Png8 {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let f = r.next_frame(&mut buf).unwrap();
    assert_eq!((f.color_type, f.bit_depth), (png::ColorType::Rgb, png::BitDepth::Eight));
    let px = buf[..f.buffer_size()].chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let text =
        r.info().uncompressed_latin1_text.iter().map(|t| (t.keyword.clone(), t.text.clone())).collect();
    (f.width as usize, f.height as usize, px, text)
}

#[test]
fn the_error_image_is_false_colour_with_a_scale_bar() {
    let d = tmpdir("error-image");
    let (a, b, e) = (d.join("a.exr"), d.join("b.exr"), d.join("err.png"));
    // 40 × 10, one pixel differs: it is the scale's top (yellow), the others 0 (dark violet)
    write(&image(40, 10, [0.3, 0.3, 0.3], [0.3, 0.3, 0.3]), &a);
    write(&image(40, 10, [0.3, 0.3, 0.3], [0.6, 0.2, 0.2]), &b);
    let max = diff_json(&a, &b)["max_delta_e00"].as_f64().unwrap();
    let o = prism().arg("diff").arg(&a).arg(&b).arg("--error-image").arg(&e).output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let (w, h, px, text) = read_png8(&e);
    assert_eq!(w, 40);
    assert!(h > 10 + 10, "no room for the scale bar: {h}");
    assert_eq!(px[0], [253, 231, 37]);
    assert_eq!(px[1], [68, 1, 84]);
    assert_eq!(px[9 * 40 + 39], [68, 1, 84]);
    // the ramp: a row under the image runs from violet to yellow, left to right
    let ramp = (10..h)
        .find(|&y| px[y * 40] == [68, 1, 84] && px[y * 40 + 39] == [253, 231, 37])
        .expect("no ramp row");
    let green: Vec<u8> = (0..40).map(|x| px[ramp * 40 + x][1]).collect();
    assert!(green.windows(2).all(|g| g[0] <= g[1]), "{green:?}");
    // the labels: white pixels under the ramp, at both ends
    let white = |x0: usize, x1: usize| (ramp..h).any(|y| (x0..x1).any(|x| px[y * 40 + x] == [255, 255, 255]));
    assert!(white(0, 6) && white(30, 40), "no scale labels");
    let scale: f64 = text.iter().find(|(k, _)| k == "prism:error_scale_max").unwrap().1.parse().unwrap();
    assert!((scale - max).abs() < 1e-9 * max, "{scale} vs {max}");
    // --error-max fixes the scale: the differing pixel is then half way (viridis at 0.5)
    let o = prism()
        .arg("diff")
        .arg(&a)
        .arg(&b)
        .arg("--error-image")
        .arg(&e)
        .arg("--error-max")
        .arg(format!("{}", 2.0 * max))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(read_png8(&e).2[0], [33, 144, 141]);
    let o = prism().arg("diff").arg(&a).arg(&b).arg("--error-image").arg(d.join("e.exr")).output().unwrap();
    assert_usage_error(&o, "the error image is a .png");
    let o = prism()
        .arg("diff")
        .arg(&a)
        .arg(&b)
        .args(["--error-max", "0"])
        .arg("--error-image")
        .arg(&e)
        .output()
        .unwrap();
    assert_usage_error(&o, "--error-max: scale maximum 0 must be finite and > 0");
}

const REC2020: [[f32; 2]; 4] = [[0.708, 0.292], [0.170, 0.797], [0.131, 0.046], [0.3127, 0.3290]];
const SRGB: [[f32; 2]; 4] = [[0.64, 0.33], [0.30, 0.60], [0.15, 0.06], [0.3127, 0.3290]];

#[test]
fn diff_and_info_read_an_exr_in_rec2020_primaries() {
    let d = tmpdir("chroma");
    let v = [0.4f32, 0.3, 0.2];
    // ITU-R BT.2087: BT.2020 → BT.709 linear RGB (both D65)
    let m = [[1.6605, -0.5876, -0.0728], [-0.1246, 1.1329, -0.0083], [-0.0182, -0.1006, 1.1187]];
    let srgb: [f32; 3] = [0, 1, 2].map(|r| (0..3).map(|c| m[r][c] * v[c]).sum::<f32>());
    write_exr_with(&d.join("wide.exr"), 4, 4, v, REC2020, None);
    write_exr_with(&d.join("same.exr"), 4, 4, srgb, SRGB, None);
    write_exr_with(&d.join("untagged_as_srgb.exr"), 4, 4, v, SRGB, None);
    let de = diff_json(&d.join("same.exr"), &d.join("wide.exr"))["mean_delta_e00"].as_f64().unwrap();
    assert!(de < 0.05, "converted Rec.2020 vs BT.2087 sRGB: ΔE00 {de}");
    let de =
        diff_json(&d.join("untagged_as_srgb.exr"), &d.join("wide.exr"))["mean_delta_e00"].as_f64().unwrap();
    assert!(de > 3.0, "the primaries were not converted: ΔE00 {de}");
    let o = prism().arg("info").arg(d.join("wide.exr")).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["chromaticities"]["srgb"], false);
    assert!((j["chromaticities"]["red"][0].as_f64().unwrap() - 0.708).abs() < 1e-6);
}

#[test]
fn info_reports_size_channels_statistics_non_finite_counts_and_metadata() {
    let d = tmpdir("info");
    let r = vec![1.0, f32::NAN, f32::INFINITY, -2.0, 0.5, 0.5];
    write_exr_with(&d.join("nan.exr"), 3, 2, [0.0, 0.25, 0.0], SRGB, Some(r));
    let o = prism().arg("info").arg(d.join("nan.exr")).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((j["width"].as_u64(), j["height"].as_u64()), (Some(3), Some(2)));
    let ch = |n: &str| j["channels"].as_array().unwrap().iter().find(|c| c["name"] == n).unwrap().clone();
    let r = ch("R");
    assert_eq!((r["nan"].as_u64(), r["inf"].as_u64()), (Some(1), Some(1)), "{r}");
    assert_eq!(
        (r["min"].as_f64(), r["max"].as_f64(), r["mean"].as_f64()),
        (Some(-2.0), Some(1.0), Some(0.0)),
        "{r}"
    );
    assert_eq!((ch("G")["mean"].as_f64(), ch("G")["type"].as_str()), (Some(0.25), Some("float")));
    assert_eq!(j["chromaticities"]["srgb"], true);
    // a render's PNG: colour chunks and prism's metadata; the text form names them too
    let scene = d.join("s.toml");
    std::fs::write(&scene, "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nresolution = [6, 4]\n")
        .unwrap();
    let o = prism()
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(d.join("r.png"))
        .args(["--quiet", "--seed", "7"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let o = prism().arg("info").arg(d.join("r.png")).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{}", err(&o));
    for want in [
        "PNG 8-bit 6×4",
        "colour chunks: sRGB (Perceptual), gAMA 0.45455, cHRM",
        "prism:seed: 7",
        "prism:plan_hash: ",
        "(sRGB)",
    ] {
        assert!(text.contains(want), "no {want:?} in\n{text}");
    }
    assert_usage_error(
        &prism().arg("info").arg(d.join("missing.exr")).output().unwrap(),
        "missing.exr: no such file",
    );
    std::fs::write(d.join("junk.exr"), b"not an exr").unwrap();
    assert_usage_error(
        &prism().arg("info").arg(d.join("junk.exr")).output().unwrap(),
        "junk.exr: cannot read EXR",
    );
    assert_usage_error(&prism().arg("info").arg(&scene).output().unwrap(), "cannot tell the image format");
}

#[test]
fn convert_goes_exr_to_png_and_back_with_exposure_and_the_srgb_curve() {
    let d = tmpdir("convert");
    let mut img = image(5, 1, [0.0; 3], [0.0; 3]);
    img.rgb =
        vec![[0.0, 0.001, 0.01], [0.05, 0.1, 0.2], [0.3, 0.45, 0.6], [0.9, 1.5, 3.0], [0.25, 0.25, 0.25]];
    img.metadata = vec![("prism:seed".into(), "3".into())];
    write(&img, &d.join("in.exr"));
    let o = prism()
        .arg("convert")
        .arg(d.join("in.exr"))
        .arg(d.join("out.png"))
        .args(["--exposure", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let (_, _, px, text) = read_png8(&d.join("out.png"));
    // IEC 61966-2-1 encoding of min(1, 2 v), written out here rather than taken from prism
    let enc = |l: f64| if l <= 0.0031308 { 12.92 * l } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 };
    for (i, p) in img.rgb.iter().enumerate() {
        for c in 0..3 {
            let want = (enc((2.0 * p[c] as f64).min(1.0)) * 255.0).round() as u8;
            assert_eq!(px[i][c], want, "pixel {i} channel {c}");
        }
    }
    assert!(text.contains(&("prism:seed".into(), "3".into())), "{text:?}");
    assert!(text.iter().any(|(k, v)| k == "prism:converted_from" && v.ends_with("in.exr")), "{text:?}");
    // PNG → EXR decodes the curve (and applies the exposure): within 8-bit rounding of 2^-1 × 2 v
    let o = prism()
        .arg("convert")
        .arg(d.join("out.png"))
        .arg(d.join("back.exr"))
        .args(["--exposure", "-1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let back = prism::output::exr_out::read(&d.join("back.exr")).unwrap();
    for (i, (p, q)) in img.rgb.iter().zip(&back.rgb).enumerate() {
        for c in 0..3 {
            let want = (2.0 * p[c]).min(1.0) / 2.0;
            assert!(
                (q[c] - want).abs() <= 0.5 * 0.0052 + 1e-4 * want.max(0.1),
                "pixel {i} channel {c}: {} vs {want}",
                q[c]
            );
        }
    }
    let run = |out: &str, args: &[&str]| {
        prism().arg("convert").arg(d.join("in.exr")).arg(d.join(out)).args(args).output().unwrap()
    };
    assert_usage_error(&run("x.jpg", &[]), "cannot tell the image format of");
    assert_usage_error(&run("x.exr", &["--png16"]), "--png16 applies to .png outputs");
    assert_usage_error(&run("x.png", &["--half"]), "--half applies to .exr outputs");
    assert_usage_error(&run("x.png", &["--exposure", "nan"]), "must be finite");
    assert_usage_error(&run("x.png", &["--exposure", "1", "--auto-exposure"]), "cannot be used with");
    let o = prism().arg("convert").arg(d.join("missing.exr")).arg(d.join("x.png")).output().unwrap();
    assert_usage_error(&o, "missing.exr: no such file");
    for out in ["x.jpg", "x.exr", "x.png"] {
        assert!(!d.join(out).exists(), "{out} written");
    }
}
