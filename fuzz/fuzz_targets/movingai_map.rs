#![no_main]
//! Fuzz target `movingai_map`: see `pp_fuzz::bodies::movingai_map`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::movingai_map(data));
