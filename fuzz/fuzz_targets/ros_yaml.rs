#![no_main]
//! Fuzz target `ros_yaml`: see `pp_fuzz::bodies::ros_yaml`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::ros_yaml(data));
