#![no_main]
//! Fuzz target `grid_planning`: see `pp_fuzz::bodies::grid_planning`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::grid_planning(data));
