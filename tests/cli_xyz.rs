//! `prism xyz` end to end: `--json` on the colour-science fixture files against the fixtures,
//! and bad input → exit 2 with one line `error: FILE:LINE:COL: ...` (conventions §6).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn prism(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism")).args(args).output().expect("run prism")
}

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/colour")
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-cli-xyz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn close(a: &Value, b: &Value, tol: f64, what: &str) {
    let (a, b) = (a.as_array().unwrap(), b.as_array().unwrap());
    assert_eq!(a.len(), b.len(), "{what}");
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!((x - y).abs() <= tol, "{what}: {x} vs {y}");
    }
}

#[test]
fn json_matches_colour_science_fixtures() {
    let fx: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture_dir().join("colour_fixtures.json")).unwrap())
            .unwrap();
    let cases = fx["cases"].as_array().unwrap();
    let mut runs = 0;
    let mut checked = 0;
    for file in ["spectra_1nm.csv", "spectra_irregular.csv", "metals_R0_1nm.csv", "spike.spd"] {
        let path = fixture_dir().join(file);
        let path = path.to_str().unwrap();
        for observer in ["cie1931-2", "cie1964-10"] {
            for ill in [None, Some("D65"), Some("D50"), Some("A"), Some("E")] {
                let mut args = vec!["xyz", path, "--json", "--observer", observer];
                match ill {
                    Some(i) => args.extend(["--reflectance", "--illuminant", i]),
                    None => args.push("--emissive"),
                }
                let out = prism(&args);
                assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
                // only warnings (a spectrum brighter than the white, one that covers part of
                // 360–830 nm; docs/limits.md), never an error
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(err.lines().all(|l| l.starts_with("warning: ")), "{err}");
                let rows: Value = serde_json::from_slice(&out.stdout).unwrap();
                runs += 1;
                for row in rows.as_array().unwrap() {
                    let name = row["name"].as_str().unwrap();
                    let case = cases
                        .iter()
                        .find(|c| {
                            c["file"] == file
                                && c["name"] == name
                                && c["observer"] == observer
                                && c["illuminant"].as_str() == ill
                        })
                        .unwrap_or_else(|| panic!("no fixture for {file}:{name} {observer} {ill:?}"));
                    let what = format!("{file}:{name} {observer} {ill:?}");
                    close(&row["XYZ"], &case["XYZ"], 1e-6, &format!("{what} XYZ"));
                    close(&row["xy"], &case["xy"], 1e-9, &format!("{what} xy"));
                    close(&row["srgb_linear"], &case["srgb_linear"], 1e-7, &format!("{what} linear sRGB"));
                    close(&row["srgb"], &case["srgb"], 1e-7, &format!("{what} sRGB"));
                    close(&row["lab"], &case["lab"], 1e-6, &format!("{what} Lab"));
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, cases.len(), "every fixture case was produced by the CLI");
    println!("{runs} prism xyz runs, {checked} spectra checked against colour-science");
}

#[test]
fn default_mode_and_illuminant_file() {
    let f = fixture_dir().join("spectra_1nm.csv");
    let f = f.to_str().unwrap();
    let a = prism(&["xyz", f, "--json"]);
    let b = prism(&["xyz", f, "--json", "--emissive"]);
    assert_eq!(a.stdout, b.stdout, "emissive is the default");
    let d65 = Path::new(env!("CARGO_MANIFEST_DIR")).join("spectra/illuminants/D65_1nm.csv");
    let c = prism(&["xyz", f, "--json", "--reflectance", "--illuminant", "D65"]);
    let d = prism(&["xyz", f, "--json", "--reflectance", "--illuminant", d65.to_str().unwrap()]);
    assert_eq!(c.status.code(), Some(0));
    assert_eq!(c.stdout, d.stdout, "an illuminant file gives the same numbers as its id");
    let t = prism(&["xyz", f]);
    let text = String::from_utf8(t.stdout).unwrap();
    assert!(text.lines().next().unwrap().contains("L*") && text.contains("blackbody_6500K"), "{text}");
}

/// Exit 2, nothing on stdout, exactly one stderr line, equal to `expect`.
fn bad(args: &[&str], expect: &str) {
    let out = prism(args);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert_eq!(err.trim_end(), expect, "{args:?}");
}

#[test]
fn bad_input_exits_2_with_one_located_line() {
    let p = |name: &str, text: &str| scratch(name, text).to_str().unwrap().to_string();
    let nonnum = p("nonnum.csv", "wavelength_nm,a\n400,1\n500,x\n");
    bad(&["xyz", &nonnum], &format!("error: {nonnum}:3:5: `x` is not a number"));
    let dec = p("dec.csv", "# decreasing\nwavelength_nm,a\n400,1\n500,2\n450,3\n");
    bad(
        &["xyz", &dec],
        &format!(
            "error: {dec}:5:1: wavelength 450 nm is smaller than the previous 500 nm (wavelengths must be strictly increasing)"
        ),
    );
    let rep = p("rep.csv", "wavelength_nm,a\n400,1\n400,2\n");
    bad(
        &["xyz", &rep],
        &format!("error: {rep}:3:1: wavelength 400 nm is repeated (wavelengths must be strictly increasing)"),
    );
    let empty = p("empty.csv", "");
    bad(
        &["xyz", &empty],
        &format!(
            "error: {empty}:1:1: the file is empty (expected a header `wavelength_nm,<name>,...` and at least two rows)"
        ),
    );
    let cell = p("emptycell.csv", "wavelength_nm,a,b\n400,1,0.5\n500,2,\n");
    bad(&["xyz", &cell], &format!("error: {cell}:3:7: empty cell"));
    let col = p("emptycol.csv", "wavelength_nm,a,\n400,1,2\n500,2,3\n");
    bad(&["xyz", &col], &format!("error: {col}:1:17: empty column name in the header"));
    let norows = p("norows.csv", "wavelength_nm,a\n");
    bad(
        &["xyz", &norows],
        &format!(
            "error: {norows}:1:1: a spectrum needs at least two rows, found 0 (a single point does not define a spectrum over wavelength)"
        ),
    );
    let single = p("single.csv", "wavelength_nm,a\n\n500,1\n");
    bad(
        &["xyz", &single],
        &format!(
            "error: {single}:3:1: a spectrum needs at least two rows, found 1 (a single point does not define a spectrum over wavelength)"
        ),
    );
    let spd = p("single.spd", "# one point\n500 1\n");
    bad(&["xyz", &spd], &format!("error: {spd}:2:1: a spectrum needs at least two points, found 1"));
    let spd_bad = p("bad.spd", "400 1\n500 one\n");
    bad(&["xyz", &spd_bad], &format!("error: {spd_bad}:2:5: `one` is not a number"));
    let spd_dec = p("dec.spd", "400 1\n300 2\n");
    bad(
        &["xyz", &spd_dec],
        &format!(
            "error: {spd_dec}:2:1: wavelength 300 nm is not larger than the previous 400 nm (wavelengths must be strictly increasing)"
        ),
    );
    // missing file: no line or column exists, the path and the OS reason are given
    let missing = std::env::temp_dir().join("prism-no-such-file.csv");
    let m = missing.to_str().unwrap();
    bad(&["xyz", m], &format!("error: {m}: No such file or directory (os error 2)"));
    // bad flags
    let ok = fixture_dir().join("spike.spd");
    let ok = ok.to_str().unwrap();
    bad(
        &["xyz", ok, "--observer", "cie2015"],
        "error: --observer: unknown observer `cie2015` (use cie1931-2 or cie1964-10)",
    );
    bad(
        &["xyz", ok, "--reflectance", "--illuminant", "D75"],
        "error: --illuminant: unknown illuminant `D75` (give an illuminant id (D65, D50, A, E, FL2, FL11) or an existing CSV/.spd file)",
    );
    let out = prism(&["xyz", ok, "--emissive", "--reflectance"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1);
}
