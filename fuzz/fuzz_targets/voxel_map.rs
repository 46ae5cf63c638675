#![no_main]
//! Fuzz target `voxel_map`: see `pp_fuzz::bodies::voxel_map`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::voxel_map(data));
