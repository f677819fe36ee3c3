//! Fuzz target: `vantage_scene::fuzzing::houseexpo` (see that function for the input layout and the
//! invariants checked).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| vantage_scene::fuzzing::houseexpo(data));
