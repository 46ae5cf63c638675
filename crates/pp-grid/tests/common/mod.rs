//! Helpers shared by the property tests.

use pp_grid::{Grid2, Grid3};
use proptest::prelude::*;

/// Proptest case count: `PROPTEST_CASES` when set, else `default` (kept small so
/// `cargo test` stays quick; `cargo xtask proptest` raises it).
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Random grids up to `max_w × max_h` with a random obstacle density.
pub fn grid2(max_w: u32, max_h: u32) -> impl Strategy<Value = Grid2> {
    (1..=max_w, 1..=max_h, 0.0f64..0.6).prop_flat_map(|(w, h, density)| {
        prop::collection::vec(prop::bool::weighted(density), (w * h) as usize).prop_map(move |bits| {
            let mut g = Grid2::new(w, h).unwrap();
            for (i, b) in bits.into_iter().enumerate() {
                g.set_blocked_index(i, b);
            }
            g
        })
    })
}

/// Random voxel grids up to `max`³ with a random obstacle density.
#[allow(dead_code)] // not every test binary uses every helper
pub fn grid3(max: u32) -> impl Strategy<Value = Grid3> {
    (1..=max, 1..=max, 1..=max, 0.0f64..0.4).prop_flat_map(|(x, y, z, density)| {
        prop::collection::vec(prop::bool::weighted(density), (x * y * z) as usize).prop_map(move |bits| {
            let mut g = Grid3::new(x, y, z).unwrap();
            for (i, b) in bits.into_iter().enumerate() {
                g.set_blocked_index(i, b);
            }
            g
        })
    })
}
