//! Fuzz target: `vantage_explorer::fuzzing::world_map` (see that function for the input layout
//! and the invariants checked).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| vantage_explorer::fuzzing::world_map(data));
