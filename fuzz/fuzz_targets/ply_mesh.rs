//! cargo-fuzz target `ply_mesh`: the raw input through `harness::ply_mesh` (see `fuzz/README.md`).
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::ply_mesh(data));
