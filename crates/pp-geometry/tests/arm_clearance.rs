//! Capsule (arm link) clearance: `World2::segment_distance` against two oracles, on random
//! worlds of rectangles, circles, convex and concave polygons:
//! - the brute-force minimum of `Obstacle2::segment_distance` over every obstacle (the BVH
//!   descent must return exactly that, or the cap);
//! - an independent dense one: the segment sampled every 1e-3 of its length, each sample's
//!   distance to each obstacle by own math (point–box, point–disc, point in polygon and
//!   point–edge), so `exact ≤ dense ≤ exact + spacing`.

use pp_geometry::{Obstacle2, World2};
use proptest::prelude::*;

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 == 0.0 { 0.0 } else { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

fn point_distance(o: &Obstacle2, p: [f64; 2]) -> f64 {
    match o {
        Obstacle2::Rect { min, max } => {
            let dx = (min[0] - p[0]).max(0.0).max(p[0] - max[0]);
            let dy = (min[1] - p[1]).max(0.0).max(p[1] - max[1]);
            dx.hypot(dy)
        }
        Obstacle2::Circle { center, radius } => ((p[0] - center[0]).hypot(p[1] - center[1]) - radius).max(0.0),
        Obstacle2::Polygon(poly) => {
            let v = poly.vertices();
            let n = v.len();
            let mut inside = false;
            let mut j = n - 1;
            for i in 0..n {
                let (a, b) = (v[j], v[i]);
                if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
                    inside = !inside;
                }
                j = i;
            }
            if inside {
                0.0
            } else {
                (0..n).map(|k| point_segment(p, v[k], v[(k + 1) % n])).fold(f64::INFINITY, f64::min)
            }
        }
    }
}

fn dense(world: &World2, a: [f64; 2], b: [f64; 2], samples: usize) -> f64 {
    (0..=samples)
        .map(|k| {
            let t = k as f64 / samples as f64;
            let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            world.obstacles().iter().map(|o| point_distance(o, p)).fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min)
}

fn world(items: &[(u8, [f64; 2], f64, f64)]) -> World2 {
    let mut b = World2::builder([-10.0, -10.0, 10.0, 10.0]);
    for &(kind, [x, y], s, t) in items {
        b = match kind % 4 {
            0 => b.rect([x - s, y - t], [x + s, y + t]),
            1 => b.circle([x, y], s),
            2 => b.polygon(&[[x - s, y - t], [x + s, y - t], [x, y + t]]),
            _ => b.polygon(&[[x - s, y - s], [x + s, y - s], [x + s, y], [x, y], [x, y + s], [x - s, y + s]]),
        };
    }
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(64)))]

    #[test]
    fn segment_distance_is_exact(
        items in prop::collection::vec((any::<u8>(), [-6.0..6.0f64, -6.0..6.0f64], 0.1..1.5f64, 0.1..1.5f64), 1..12),
        a in [-8.0..8.0f64, -8.0..8.0f64],
        d in [-4.0..4.0f64, -4.0..4.0f64],
        cap in 0.0..3.0f64,
    ) {
        let w = world(&items);
        let b = [a[0] + d[0], a[1] + d[1]];
        let exact = w.segment_distance(a, b, f64::INFINITY);
        let brute = w.obstacles().iter().map(|o| o.segment_distance(a, b)).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(exact, brute);
        prop_assert_eq!(w.segment_distance(a, b, cap), exact.min(cap));
        let len = d[0].hypot(d[1]);
        let sampled = dense(&w, a, b, 1000);
        prop_assert!(exact <= sampled + 1e-12, "exact {} above a sample {}", exact, sampled);
        prop_assert!(sampled - exact <= len / 1000.0 + 1e-12, "exact {} but samples only reach {}", exact, sampled);
    }
}

#[test]
fn every_kind_by_hand() {
    let w = World2::builder([0.0, 0.0, 1.0, 1.0])
        .rect([2.0, 0.0], [3.0, 1.0])
        .circle([10.0, 0.0], 1.0)
        .polygon(&[[20.0, 0.0], [22.0, 0.0], [22.0, 1.0], [21.0, 1.0], [21.0, 2.0], [20.0, 2.0]])
        .build()
        .unwrap();
    let d = |a: [f64; 2], b: [f64; 2]| w.segment_distance(a, b, f64::INFINITY);
    assert_eq!(d([2.5, 3.0], [2.5, 5.0]), 2.0); // above the rect
    assert_eq!(d([10.0, 4.0], [10.0, 3.0]), 2.0); // above the circle
    assert_eq!(d([21.5, 1.5], [21.6, 1.6]), 0.5); // in the L's notch: 0.5 to two edges
    assert_eq!(d([20.5, 0.5], [20.6, 0.6]), 0.0); // inside the L
    assert_eq!(d([19.0, 1.0], [23.0, 1.0]), 0.0); // through it
    // Bounds are not obstacles for links: far outside them, still measured.
    assert!((d([-50.0, 0.5], [-40.0, 0.5]) - 42.0).abs() < 1e-12);
}
