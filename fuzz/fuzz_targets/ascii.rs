#![no_main]
//! Fuzz target `ascii`: see `pp_fuzz::bodies::ascii`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::ascii(data));
