//! cargo-fuzz target `mitsuba_xml`: the raw input through `harness::mitsuba_xml` (see `fuzz/README.md`).
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::mitsuba_xml(data));
