//! Discoverability: `prism metals`, `prism completions`, `prism man`, and wavelength ranges in
//! `prism brdf eval` and `prism fresnel`. The completion scripts and the man pages are generated
//! here, so `cargo test --release` (CI) generates and checks them on every run.

use std::path::Path;
use std::process::{Command, Output};

fn prism() -> Command {
    Command::new(env!("CARGO_BIN_EXE_prism"))
}

fn run(args: &[&str]) -> Output {
    prism().args(args).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

fn assert_usage_error(o: &Output, want: &str) {
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: ") && e.contains(want), "want {want:?} in {e}");
}

/// The top-level subcommands, from `prism --help`.
fn subcommands() -> Vec<String> {
    let help = ok(&["--help"]);
    let start = help.find("Commands:\n").unwrap() + 10;
    help[start..]
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .filter(|n| n != "help")
        .collect()
}

/// Wavelength range (nm) and row count of a CSV in spectra/, read here independently.
fn csv_range(path: &str) -> (f64, f64, usize) {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("spectra").join(path)).unwrap();
    let nm: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split(',').next()?.parse().ok())
        .collect();
    (nm.iter().copied().fold(f64::MAX, f64::min), nm.iter().copied().fold(f64::MIN, f64::max), nm.len())
}

#[test]
fn metals_lists_every_bundled_id_with_range_source_and_licence() {
    let v: serde_json::Value = serde_json::from_str(&ok(&["metals", "--json"])).unwrap();
    let list = v.as_array().unwrap();
    let ids: Vec<&str> = list.iter().map(|m| m["id"].as_str().unwrap()).collect();
    assert_eq!(ids, prism::spectrum::metals::ids());
    for want in [
        "Cu",
        "Cu:mcpeak",
        "Cu:babar",
        "Cu:mitsuba",
        "Cu:palik",
        "Ni",
        "Ni:rakic",
        "Ni:palik",
        "Au",
        "Ag",
        "Al",
        "Cr",
        "Fe",
        "Ti",
        "Pt",
    ] {
        assert!(ids.contains(&want), "{want} missing");
    }
    for m in list {
        let id = m["id"].as_str().unwrap();
        let file = m["file"].as_str().unwrap().strip_prefix("spectra/").unwrap();
        let (lo, hi, n) = csv_range(file);
        assert_eq!(m["wavelength_nm"], serde_json::json!([lo, hi]), "{id}");
        assert_eq!(m["points"].as_u64(), Some(n as u64), "{id}");
        assert!(!m["licence"].as_str().unwrap().is_empty() && m["licence"] != "not stated", "{id}: {m}");
        assert!(m["source"].as_str().is_some_and(|s| !s.is_empty()), "{id}: no source");
        // what `--metal` accepts: every listed id works in `prism fresnel`
        ok(&["fresnel", "--metal", id, "--cos", "1"]);
    }
    let cu = &list[0];
    assert_eq!(cu["licence"].as_str().unwrap().split(" (").next(), Some("CC0 1.0"));
    assert_eq!(cu["doi"], "10.1103/PhysRevB.6.4370");
    let palik = list.iter().find(|m| m["id"] == "Cu:palik").unwrap();
    assert_eq!(palik["mitsuba"], "Cu_palik");
    // the table names each id once, at the start of its line
    let text = ok(&["metals"]);
    for id in &ids {
        assert_eq!(
            text.lines().filter(|l| l.split_whitespace().next() == Some(id)).count(),
            1,
            "{id}\n{text}"
        );
    }
    assert!(text.contains("CC0 1.0") && text.contains("Cu_palik"), "{text}");
}

#[test]
fn completions_for_every_shell_name_every_subcommand() {
    let subs = subcommands();
    for want in
        ["render", "plan", "diff", "info", "convert", "metals", "completions", "man", "brdf", "fresnel"]
    {
        assert!(subs.iter().any(|s| s == want), "{want} not in prism --help: {subs:?}");
    }
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = ok(&["completions", shell]);
        assert!(script.len() > 1000, "{shell}: {} bytes", script.len());
        for s in &subs {
            assert!(script.contains(s.as_str()), "{shell} completion lacks {s}");
        }
        assert!(script.contains("threads") && script.contains("format-out"), "{shell}: render's flags");
    }
    assert_usage_error(&run(&["completions", "tcsh"]), "invalid value 'tcsh'");
    assert_usage_error(&run(&["completions"]), "<SHELL>");
}

#[test]
fn man_pages_are_generated_for_prism_and_each_subcommand() {
    let page = ok(&["man"]);
    assert!(page.starts_with(".ie") || page.contains(".TH prism 1"), "{}", &page[..200.min(page.len())]);
    assert!(page.contains(".TH prism 1"));
    for s in subcommands() {
        assert!(page.contains(&s), "prism.1 does not mention {s}");
    }
    let dir = std::env::temp_dir().join(format!("prism-man-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    ok(&["man", "--out", dir.to_str().unwrap()]);
    for s in subcommands() {
        let p = dir.join(format!("prism-{s}.1"));
        let text = std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("no {}", p.display()));
        assert!(text.contains(&format!(".TH prism-{s} 1")), "{s}");
    }
    let render = std::fs::read_to_string(dir.join("prism-render.1")).unwrap();
    assert!(render.contains("threads") && render.contains("Mitsuba 3 XML"), "prism-render.1");
    assert!(dir.join("prism.1").exists());
    std::fs::remove_dir_all(&dir).unwrap();
    assert_usage_error(
        &run(&["man", "--out", "/nonexistent/dir"]),
        "--out: directory `/nonexistent/dir` does not exist",
    );
}

#[test]
fn fresnel_takes_a_wavelength_range_as_a_table_or_json_array() {
    let v: serde_json::Value = serde_json::from_str(&ok(&[
        "fresnel",
        "--metal",
        "Au",
        "--theta",
        "45",
        "--wavelength",
        "380:780:10",
        "--json",
    ]))
    .unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 41);
    // each row is what a single-wavelength call prints
    for (i, row) in rows.iter().enumerate() {
        let l = 380.0 + 10.0 * i as f64;
        assert_eq!(row["wavelength_nm"].as_f64(), Some(l));
        if i % 10 == 3 {
            let one: serde_json::Value = serde_json::from_str(&ok(&[
                "fresnel",
                "--metal",
                "Au",
                "--theta",
                "45",
                "--wavelength",
                &l.to_string(),
                "--json",
            ]))
            .unwrap();
            assert_eq!(row, &one, "{l} nm");
        }
    }
    let text = ok(&["fresnel", "--metal", "Au", "--cos", "1", "--wavelength", "400:700:100"]);
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with(|c: char| c.is_ascii_digit())).collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[0].starts_with("400 ") && lines[3].starts_with("700 "), "{text}");
    for (args, want) in [
        ("400:300:10", "--wavelength: range 400:300: the end is below the start"),
        ("400:700:0", "step 0 nm must be positive"),
        ("400:700", "give NM or START:END:STEP"),
        ("1:1e9:1e-3", "more than 100000"),
    ] {
        assert_usage_error(&run(&["fresnel", "--metal", "Au", "--cos", "1", "--wavelength", args]), want);
    }
    assert_usage_error(
        &run(&["fresnel", "--n", "1.5", "--cos", "1", "--wavelength", "400:700:10"]),
        "only applies to --metal",
    );
}

#[test]
fn brdf_eval_takes_a_wavelength_range_as_a_table_or_json_array() {
    let base =
        ["brdf", "eval", "--model", "cook-torrance", "--metal", "Cu", "--wi", "30,0", "--wo", "40,180"];
    let mut args = base.to_vec();
    args.extend(["--wavelength", "400:700:50", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ok(&args)).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 7);
    let mut values = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let l = 400 + 50 * i;
        let mut one = base.to_vec();
        let ls = l.to_string();
        one.extend(["--wavelength", &ls, "--json"]);
        let single: serde_json::Value = serde_json::from_str(&ok(&one)).unwrap();
        assert_eq!(row, &single, "{l} nm");
        values.push(row["value"].as_f64().unwrap());
    }
    // copper: redder is brighter
    assert!(values[6] > 1.3 * values[0], "{values:?}");
    let mut args = base.to_vec();
    args.extend(["--wavelength", "400:700:50"]);
    let text = ok(&args);
    assert!(text.contains("wavelength_nm  f_r"), "{text}");
    assert_eq!(text.lines().filter(|l| l.starts_with(|c: char| c.is_ascii_digit())).count(), 7, "{text}");
    let mut args = base.to_vec();
    args.extend(["--wavelength", "700:400:50"]);
    assert_usage_error(&run(&args), "the end is below the start");
}
