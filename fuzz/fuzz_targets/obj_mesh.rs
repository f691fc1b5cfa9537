//! cargo-fuzz target `obj_mesh`: the raw input through `harness::obj_mesh` (see `fuzz/README.md`).
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::obj_mesh(data));
