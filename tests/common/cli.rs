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
