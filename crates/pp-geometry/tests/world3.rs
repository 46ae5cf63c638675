//! World3 against an independent checker (own point–box / point–sphere math, dense sampling).

use pp_geometry::{GeometryError, Obstacle3, World3};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(48)
}

fn oracle_distance(o: &Obstacle3, p: [f64; 3]) -> f64 {
    match o {
        Obstacle3::Box { min, max } => {
            (0..3).map(|k| (min[k] - p[k]).max(p[k] - max[k]).max(0.0).powi(2)).sum::<f64>().sqrt()
        }
        Obstacle3::Sphere { center, radius } => {
            ((0..3).map(|k| (p[k] - center[k]).powi(2)).sum::<f64>().sqrt() - radius).max(0.0)
        }
    }
}

fn oracle_free(w: &World3, p: [f64; 3], r: f64) -> bool {
    let b = w.bounds();
    (0..3).all(|k| p[k] >= b[k] && p[k] <= b[k + 3]) && w.obstacles().iter().all(|o| oracle_distance(o, p) > r)
}

fn samples(a: [f64; 3], b: [f64; 3], h: f64) -> impl Iterator<Item = [f64; 3]> {
    let len = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
    let n = (len / h).ceil().max(1.0) as usize;
    (0..=n).map(move |i| {
        let t = i as f64 / n as f64;
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])]
    })
}

fn obstacle() -> impl Strategy<Value = Obstacle3> {
    let c = (-5.0..55.0f64, -5.0..55.0f64, -5.0..55.0f64);
    prop_oneof![
        (c.clone(), (0.5..15.0f64, 0.5..15.0f64, 0.5..15.0f64))
            .prop_map(|((x, y, z), (a, b, d))| Obstacle3::Box { min: [x, y, z], max: [x + a, y + b, z + d] }),
        (c, 0.0..8.0f64).prop_map(|((x, y, z), r)| Obstacle3::Sphere { center: [x, y, z], radius: r }),
    ]
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    (-2.0..52.0f64, -2.0..52.0f64, -2.0..52.0f64).prop_map(|(x, y, z)| [x, y, z])
}

fn world(obs: &[Obstacle3]) -> World3 {
    obs.iter().cloned().fold(World3::builder([0.0, 0.0, 0.0, 50.0, 50.0, 50.0]), |b, o| b.obstacle(o)).build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn point_and_clearance_match_oracle(obs in prop::collection::vec(obstacle(), 0..25), ps in prop::collection::vec(point(), 30), r in 0.0..3.0f64) {
        let w = world(&obs);
        for p in ps {
            prop_assert_eq!(w.point_valid(p, r), oracle_free(&w, p, r));
            let brute = w.obstacles().iter().map(|o| oracle_distance(o, p)).fold(f64::INFINITY, f64::min);
            let c = w.clearance(p);
            if brute.is_finite() {
                prop_assert!((c.distance - brute).abs() < 1e-9, "{} vs {}", c.distance, brute);
                if c.distance > 0.0 {
                    for ((q, n), x) in c.point.iter().zip(c.normal).zip(p) {
                        prop_assert!((q + c.distance * n - x).abs() < 1e-9);
                    }
                }
            } else {
                prop_assert_eq!(c.obstacle, None);
            }
        }
    }

    #[test]
    fn segment_valid_matches_dense_sampling(obs in prop::collection::vec(obstacle(), 0..25), ends in prop::collection::vec((point(), point()), 15), r in 0.0..3.0f64) {
        let w = world(&obs);
        let h = 0.02;
        for (a, b) in ends {
            let exact = w.segment_valid(a, b, r);
            if samples(a, b, h).any(|p| !oracle_free(&w, p, r)) {
                prop_assert!(!exact, "dense hit but segment_valid true: {:?} {:?} {}", a, b, r);
            }
            if !exact {
                prop_assert!(samples(a, b, h).any(|p| !oracle_free(&w, p, r + h / 2.0 + 1e-9)), "{:?} {:?} {}", a, b, r);
            }
        }
    }
}

#[test]
fn builder_errors() {
    let b = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
    assert!(matches!(World3::builder([0.0, 0.0, 0.0, 1.0, 0.0, 1.0]).build(), Err(GeometryError::EmptyBounds { .. })));
    assert!(matches!(World3::builder(b).sphere([0.5; 3], -0.1).build(), Err(GeometryError::NegativeRadius { .. })));
    assert!(matches!(
        World3::builder(b).sphere([f64::NAN, 0.0, 0.0], 0.1).build(),
        Err(GeometryError::NonFinite { .. })
    ));
    assert!(matches!(
        World3::builder(b).cuboid([0.0; 3], [1.0; 3]).cuboid([1.0, 0.0, 0.0], [0.0, 1.0, 1.0]).build(),
        Err(GeometryError::InvertedBox { index: 1, .. })
    ));
    let w = World3::builder(b).build().unwrap();
    assert!(!w.point_valid([0.5; 3], -1.0));
    assert!(!w.segment_valid([0.5; 3], [2.0, 0.5, 0.5], 0.0)); // leaves the bounds
    assert_eq!(w.collision_checks(), 2);
}
