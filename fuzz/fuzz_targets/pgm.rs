#![no_main]
//! Fuzz target `pgm`: see `pp_fuzz::bodies::pgm`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::pgm(data));
