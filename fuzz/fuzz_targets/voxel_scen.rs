#![no_main]
//! Fuzz target `voxel_scen`: see `pp_fuzz::bodies::voxel_scen`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| pp_fuzz::bodies::voxel_scen(data));
