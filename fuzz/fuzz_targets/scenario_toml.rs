#![no_main]
//! Fuzz target `scenario_toml`: see `pp_fuzz::bodies::scenario_toml`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::scenario_toml(data));
