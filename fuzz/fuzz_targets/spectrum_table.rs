//! cargo-fuzz target `spectrum_table`: the raw input through `harness::spectrum_table` (see `fuzz/README.md`).
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::spectrum_table(data));
