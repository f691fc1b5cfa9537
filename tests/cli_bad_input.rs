//! The bad-input catalogue (`tests/bad_input/`, one small file per case): the CLI is run on each
//! and must exit with the code the case's header names, print exactly one line
//! `error: ...` on stderr containing the header's message fragment (file, line:col, field,
//! hint), never panic, and leave no output file or temporary file behind.
//!
//! Header: the first line holding `expect: CODE FRAGMENT` (a `#`, `<!--` or PLY `comment`
//! line). Scenes (`.toml`, `.xml`) are rendered; meshes (`.obj`, `.ply`) are rendered through
//! a one-object scene; spectra (`.csv`, `.spd`) go through `prism xyz`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn expectation(path: &Path) -> (i32, String) {
    let text = std::fs::read_to_string(path).unwrap();
    let line = text
        .lines()
        .find_map(|l| l.split_once("expect: ").map(|(_, r)| r.to_string()))
        .unwrap_or_else(|| panic!("{}: no `expect:` header", path.display()));
    let line = line.trim_end_matches("-->").trim();
    let (code, frag) = line.split_once(' ').unwrap_or_else(|| panic!("{}: header `{line}`", path.display()));
    (code.parse().unwrap(), frag.to_string())
}

fn mesh_scene(dir: &Path, mesh: &Path) -> PathBuf {
    let scene = dir.join("mesh_case.toml");
    let text = format!(
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nresolution = [8, 8]\n\n\
         [[lights]]\ntype = \"point\"\nposition = [2, 2, 3]\npower_w = 100\n\n\
         [materials.m]\nmodel = \"lambert\"\nalbedo = 0.5\n\n\
         [[objects]]\nshape = \"mesh\"\nfile = \"{}\"\nmaterial = \"m\"\n",
        mesh.display()
    );
    std::fs::write(&scene, text).unwrap();
    scene
}

/// Run one case; returns a description of what went wrong, if anything.
fn run_case(rel: &Path, dir: &Path) -> Option<String> {
    // each case starts from an empty folder, so one case's leftovers do not fail the next
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    let (code, frag) = expectation(&root().join(rel));
    let out = dir.join("out.png");
    let ext = rel.extension().and_then(|e| e.to_str()).unwrap_or("");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_prism"));
    cmd.current_dir(root());
    match ext {
        "toml" | "xml" => cmd.arg("render").arg(rel).arg("-o").arg(&out).arg("--quiet"),
        "obj" | "ply" => {
            cmd.arg("render").arg(mesh_scene(dir, &root().join(rel))).arg("-o").arg(&out).arg("--quiet")
        }
        _ => cmd.arg("xyz").arg(rel),
    };
    let o = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
    let got = o.status.code().unwrap_or(-1);
    let name = rel.display();
    if got != code {
        return Some(format!("{name}: exit {got}, expected {code}; stderr: {err}"));
    }
    if err.contains("panicked") || err.contains("internal error") {
        return Some(format!("{name}: {err}"));
    }
    if errors.len() != 1 || !errors[0].contains(&frag) {
        return Some(format!("{name}: expected one `error:` line containing `{frag}`, got: {err}"));
    }
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n != "mesh_case.toml")
        .collect();
    if !left.is_empty() {
        return Some(format!("{name}: left {left:?} behind"));
    }
    None
}

#[test]
fn every_bad_input_case_is_refused_with_its_message() {
    let dir = std::env::temp_dir().join(format!("prism-bad-input-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join("tests/bad_input"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e != "md"))
        .map(|p| p.strip_prefix(root()).unwrap().to_path_buf())
        .collect();
    cases.sort();
    assert!(cases.len() >= 40, "the catalogue has {} cases", cases.len());
    let failures: Vec<String> = cases.iter().filter_map(|c| run_case(c, &dir)).collect();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn the_toml_column_counts_characters() {
    let (_, frag) = expectation(&root().join("tests/bad_input/toml_syntax_column_in_chars.toml"));
    assert!(frag.contains(":19:"), "`x` after four Δ is at column 19 (23 bytes in): {frag}");
}
