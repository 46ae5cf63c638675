//! `VoxelWorld` against dense oracles: the exact segment-to-cube distance against a dense
//! sampling of the segment (never above it, and below it by at most half the sample
//! spacing, the distance being 1-Lipschitz along the segment); the broad phase against a
//! scan of every occupied voxel with the same exact distance (it drops none).
//!
//! Case count: `PROPTEST_CASES` when set, else 256.

use pp_geometry::VoxelWorld;
use pp_geometry::voxel_world::segment_box_distance_sq;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(256)
}

fn point_box_distance(p: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    (0..3).map(|i| (lo[i] - p[i]).max(0.0).max(p[i] - hi[i]).powi(2)).sum::<f64>().sqrt()
}

/// Every voxel, occupied or not, without a broad phase: the reference for `segment_valid`.
fn brute_force_valid(world: &VoxelWorld, a: [f64; 3], b: [f64; 3], r: f64) -> bool {
    let dims = world.dims();
    let inside = |p: [f64; 3]| (0..3).all(|i| r < p[i] && p[i] < f64::from(dims[i]) - r);
    if !inside(a) || !inside(b) {
        return false;
    }
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                if world.is_occupied(x, y, z) {
                    let lo = [f64::from(x), f64::from(y), f64::from(z)];
                    if segment_box_distance_sq(a, b, lo, lo.map(|c| c + 1.0)) <= r * r {
                        return false;
                    }
                }
            }
        }
    }
    true
}

fn coords() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-3.0f64..9.0)
}

prop_compose! {
    fn world()(x in 1u32..=7, y in 1u32..=7, z in 1u32..=7, density in 0.0f64..0.4)
              (bits in proptest::collection::vec(0.0f64..1.0, (x * y * z) as usize), x in Just(x), y in Just(y),
               z in Just(z), density in Just(density)) -> VoxelWorld {
        VoxelWorld::new([x, y, z], |i, j, k| bits[((k * y + j) * x + i) as usize] < density).unwrap()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// The closed-form distance is the least distance of 4001 points spread along the
    /// segment, up to half their spacing.
    #[test]
    fn distance_matches_dense_sampling(a in coords(), b in coords(), lo in coords(), size in prop::array::uniform3(0.0f64..3.0)) {
        let hi: [f64; 3] = std::array::from_fn(|i| lo[i] + size[i]);
        let exact = segment_box_distance_sq(a, b, lo, hi).sqrt();
        let n = 4000;
        let mut sampled = f64::INFINITY;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p: [f64; 3] = std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t);
            sampled = sampled.min(point_box_distance(p, lo, hi));
        }
        let len = (0..3).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt();
        prop_assert!(exact <= sampled + 1e-9, "exact {exact} above sampled {sampled}");
        prop_assert!(sampled <= exact + len / n as f64 / 2.0 + 1e-9, "exact {exact} far below sampled {sampled}");
    }

    /// The broad phase finds every occupied voxel within reach: `segment_valid` equals the
    /// scan of all voxels, for points, short and long segments, radii from 0 to 1.5 voxels.
    #[test]
    fn segment_valid_matches_brute_force(world in world(), a in coords(), b in coords(), r in 0.0f64..1.5,
                                         short in any::<bool>(), point in any::<bool>()) {
        let b = if point { a } else if short { std::array::from_fn(|i| a[i] + (b[i] - a[i]) * 0.1) } else { b };
        prop_assert_eq!(world.segment_valid(a, b, r), brute_force_valid(&world, a, b, r));
        prop_assert_eq!(world.point_valid(a, r), brute_force_valid(&world, a, a, r));
    }

    /// Segments between voxel centres along a face or in a face plane, where the touching
    /// cases lie: the same verdicts as the scan, radius 0 and 0.5 included.
    #[test]
    fn grid_aligned_segments_match_brute_force(world in world(), a in prop::array::uniform3(0u32..7),
                                               b in prop::array::uniform3(0u32..7), half in prop::array::uniform3(any::<bool>()),
                                               r in prop_oneof![Just(0.0), Just(0.5), Just(0.25), 0.0f64..1.0]) {
        let p = |c: [u32; 3]| -> [f64; 3] { std::array::from_fn(|i| f64::from(c[i]) + if half[i] { 0.5 } else { 0.0 }) };
        let (a, b) = (p(a), p(b));
        prop_assert_eq!(world.segment_valid(a, b, r), brute_force_valid(&world, a, b, r));
    }
}
