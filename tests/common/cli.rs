//! Shared helpers of the tests that run the `prism` binary: the command under test and a scratch
//! folder per test (`prism-<suite>-<name>-<pid>` in the temp dir, so parallel tests and parallel
//! test binaries never share one).
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The `prism` binary Cargo built for this test run.
pub fn prism() -> Command {
    Command::new(env!("CARGO_BIN_EXE_prism"))
}

/// The scratch path of test `name` in `suite`, with anything a previous run left there removed;
/// not created (for an output folder the command under test must create itself).
pub fn scratch_path(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-{suite}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A fresh, empty scratch folder of test `name` in `suite`.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let d = scratch_path(suite, name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A Lambertian sphere (albedo 0.5) under a 100 W radiant point light, 24×16 px: a valid scene to
/// break one field at a time, and very dark at EV 0 (docs/scene-format.md, "Light magnitudes").
pub const SPHERE_100W: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
resolution = [24, 16]

[[lights]]
type = "point"
position = [2, 2, 3]
power_w = 100

[materials.m]
model = "lambert"
albedo = 0.5

[[objects]]
shape = "sphere"
radius = 1
material = "m"
"#;
