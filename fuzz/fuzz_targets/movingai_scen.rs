#![no_main]
//! Fuzz target `movingai_scen`: see `pp_fuzz::bodies::movingai_scen`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::movingai_scen(data));
