//! cargo-fuzz target `toml_scene`: the raw input through `harness::toml_scene` (see `fuzz/README.md`).
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::toml_scene(data));
