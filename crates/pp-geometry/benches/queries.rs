//! Query cost against many obstacles: World2 (BVH broad phase + exact narrow phase) versus a
//! brute-force loop over every obstacle with the same narrow phase (the peer a user would write
//! first), on a 200-circle + 100-rect forest; plus visibility-graph construction.
//!
//! Run: `cargo bench -p pp-geometry --bench queries`.

use pp_geometry::{VisibilityConfig, VisibilityGraph, World2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    divan::main();
}

fn forest() -> World2 {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut b = World2::builder([0.0, 0.0, 100.0, 100.0]);
    for _ in 0..200 {
        b = b.circle([rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)], rng.random_range(0.3..1.5));
    }
    for _ in 0..100 {
        let (x, y) = (rng.random_range(0.0..98.0), rng.random_range(0.0..98.0));
        b = b.rect([x, y], [x + rng.random_range(0.2..2.0), y + rng.random_range(0.2..2.0)]);
    }
    b.build().unwrap()
}

fn segments(max_len: f64) -> Vec<([f64; 2], [f64; 2])> {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    (0..1000)
        .map(|_| {
            let a = [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)];
            let ang: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let l = rng.random_range(0.0..max_len);
            let b = [(a[0] + l * ang.cos()).clamp(0.0, 100.0), (a[1] + l * ang.sin()).clamp(0.0, 100.0)];
            (a, b)
        })
        .collect()
}

/// 1000 segment checks per iteration.
#[divan::bench(args = [5.0, 150.0])]
fn segment_valid_bvh(bencher: divan::Bencher, max_len: f64) {
    let w = forest();
    let segs = segments(max_len);
    bencher.bench(|| segs.iter().filter(|(a, b)| w.segment_valid(*a, *b, 0.3)).count());
}

/// The same 1000 checks by a loop over all obstacles (same exact narrow phase, no broad phase).
#[divan::bench(args = [5.0, 150.0])]
fn segment_valid_brute_force(bencher: divan::Bencher, max_len: f64) {
    let w = forest();
    let segs = segments(max_len);
    bencher.bench(|| segs.iter().filter(|(a, b)| w.obstacles().iter().all(|o| !o.segment_within(*a, *b, 0.3))).count());
}

/// 1000 clearance queries per iteration.
#[divan::bench]
fn clearance_bvh(bencher: divan::Bencher) {
    let w = forest();
    let segs = segments(1.0);
    bencher.bench(|| segs.iter().map(|(a, _)| w.clearance(*a).distance).sum::<f64>());
}

/// Visibility graph of the forest for a disc of radius 0.3 (16-gon growth).
#[divan::bench(sample_count = 3)]
fn visibility_graph_forest(bencher: divan::Bencher) {
    let w = forest();
    let cfg = VisibilityConfig { circle_segments: 16, margin: 1e-6 };
    bencher.bench(|| VisibilityGraph::from_world(&w, 0.3, &cfg).unwrap().n_edges());
}
