//! World2 against an independent checker: its own point-in-shape math and dense sampling of
//! every segment, on random worlds with rects, circles, convex and concave (star) polygons.

use pp_geometry::{GeometryError, Obstacle2, World2};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(48)
}

/// Independent distance from a point to a solid obstacle (winding number + edge distance).
fn oracle_distance(o: &Obstacle2, p: [f64; 2]) -> f64 {
    let seg = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 == 0.0 { 0.0 } else { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) };
        ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
    };
    let poly_dist = |v: &[[f64; 2]]| {
        let n = v.len();
        let mut winding = 0i32;
        let mut d = f64::INFINITY;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            d = d.min(seg(a, b));
            let cross = (b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1]);
            if a[1] <= p[1] {
                if b[1] > p[1] && cross > 0.0 {
                    winding += 1;
                }
            } else if b[1] <= p[1] && cross < 0.0 {
                winding -= 1;
            }
        }
        if winding != 0 { 0.0 } else { d }
    };
    match o {
        Obstacle2::Rect { min, max } => {
            poly_dist(&[[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]])
        }
        Obstacle2::Circle { center, radius } => {
            (((p[0] - center[0]).powi(2) + (p[1] - center[1]).powi(2)).sqrt() - radius).max(0.0)
        }
        Obstacle2::Polygon(poly) => poly_dist(&poly.vertices()),
    }
}

fn oracle_point_free(w: &World2, p: [f64; 2], r: f64) -> bool {
    let b = w.bounds();
    p[0] >= b[0]
        && p[0] <= b[2]
        && p[1] >= b[1]
        && p[1] <= b[3]
        && w.obstacles().iter().all(|o| oracle_distance(o, p) > r)
}

/// Samples spaced at most `h` apart along a–b.
fn samples(a: [f64; 2], b: [f64; 2], h: f64) -> impl Iterator<Item = [f64; 2]> {
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let n = (len / h).ceil().max(1.0) as usize;
    (0..=n).map(move |k| {
        let t = k as f64 / n as f64;
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    })
}

fn star(center: [f64; 2], radii: &[f64], phase: f64) -> Vec<[f64; 2]> {
    let n = radii.len();
    (0..n)
        .map(|k| {
            let ang = phase + std::f64::consts::TAU * k as f64 / n as f64;
            [center[0] + radii[k] * ang.cos(), center[1] + radii[k] * ang.sin()]
        })
        .collect()
}

#[derive(Debug, Clone)]
enum Spec {
    Rect([f64; 2], [f64; 2]),
    Circle([f64; 2], f64),
    Star([f64; 2], Vec<f64>, f64),
}

fn spec() -> impl Strategy<Value = Spec> {
    let c = (-10.0..110.0f64, -10.0..110.0f64);
    prop_oneof![
        (c.clone(), 0.5..20.0f64, 0.5..20.0f64).prop_map(|((x, y), w, h)| Spec::Rect([x, y], [x + w, y + h])),
        (c.clone(), 0.0..12.0f64).prop_map(|((x, y), r)| Spec::Circle([x, y], r)),
        (c, prop::collection::vec(2.0..12.0f64, 3..12), 0.0..6.3f64).prop_map(|((x, y), radii, ph)| Spec::Star(
            [x, y],
            radii,
            ph
        )),
    ]
}

fn world(specs: &[Spec]) -> World2 {
    specs
        .iter()
        .fold(World2::builder([0.0, 0.0, 100.0, 100.0]), |b, s| match s {
            Spec::Rect(lo, hi) => b.rect(*lo, *hi),
            Spec::Circle(c, r) => b.circle(*c, *r),
            Spec::Star(c, radii, ph) => b.polygon(&star(*c, radii, *ph)),
        })
        .build()
        .expect("star polygons with sorted angles are simple")
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    (-5.0..105.0f64, -5.0..105.0f64).prop_map(|(x, y)| [x, y])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn point_valid_matches_oracle(specs in prop::collection::vec(spec(), 0..30), ps in prop::collection::vec(point(), 40), r in 0.0..3.0f64) {
        let w = world(&specs);
        for p in ps {
            prop_assert_eq!(w.point_valid(p, r), oracle_point_free(&w, p, r), "p = {:?}", p);
            // Clearance agrees with the brute-force minimum.
            let c = w.clearance(p);
            let brute = w.obstacles().iter().map(|o| oracle_distance(o, p)).fold(f64::INFINITY, f64::min);
            if brute.is_finite() {
                prop_assert!((c.distance - brute).abs() < 1e-9, "clearance {} vs {}", c.distance, brute);
                if c.distance > 0.0 {
                    let back = [c.point[0] + c.distance * c.normal[0], c.point[1] + c.distance * c.normal[1]];
                    prop_assert!((back[0] - p[0]).abs() < 1e-9 && (back[1] - p[1]).abs() < 1e-9);
                }
            } else {
                prop_assert_eq!(c.obstacle, None);
            }
        }
    }

    #[test]
    fn segment_valid_matches_dense_sampling(specs in prop::collection::vec(spec(), 0..30), ends in prop::collection::vec((point(), point()), 20), r in 0.0..3.0f64) {
        let w = world(&specs);
        let h = 0.01;
        for (a, b) in ends {
            let exact = w.segment_valid(a, b, r);
            // Sound: a sampled collision means the exact check rejects the segment.
            let dense_hit = samples(a, b, h).any(|p| !oracle_point_free(&w, p, r));
            if dense_hit {
                prop_assert!(!exact, "dense sampling hit but segment_valid({:?}, {:?}, {}) = true", a, b, r);
            }
            // Tight: if the exact check rejects, some sample is within r + h/2 (+ rounding).
            if !exact {
                let near = samples(a, b, h).any(|p| !oracle_point_free(&w, p, r + h / 2.0 + 1e-9));
                prop_assert!(near, "segment_valid({:?}, {:?}, {}) = false but no sample near an obstacle", a, b, r);
            }
        }
    }
}

#[test]
fn point_valid_counts_checks_and_rejects_bad_radius() {
    let w = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
    assert!(!w.point_valid([1.0, 1.0], -0.1));
    assert!(!w.point_valid([1.0, 1.0], f64::NAN));
    assert!(!w.point_valid([f64::NAN, 1.0], 0.0));
    assert!(!w.segment_valid([1.0, 1.0], [2.0, 2.0], -1.0));
    assert!(w.segment_valid([1.0, 1.0], [2.0, 2.0], 0.0));
    assert_eq!(w.collision_checks(), 5);
    w.reset_collision_checks();
    assert_eq!(w.collision_checks(), 0);
}

#[test]
fn concave_polygon_interior_and_notch() {
    // A U shape: the notch is free, the arms are solid, and a segment inside an arm collides.
    let w = World2::builder([0.0, 0.0, 10.0, 10.0])
        .polygon(&[[2.0, 2.0], [8.0, 2.0], [8.0, 8.0], [6.0, 8.0], [6.0, 4.0], [4.0, 4.0], [4.0, 8.0], [2.0, 8.0]])
        .build()
        .unwrap();
    assert!(w.point_valid([5.0, 6.0], 0.9));
    assert!(!w.point_valid([5.0, 6.0], 1.0));
    assert!(!w.point_valid([3.0, 6.0], 0.0));
    assert!(!w.segment_valid([2.5, 3.0], [2.5, 7.0], 0.0)); // entirely inside the left arm
    assert!(w.segment_valid([5.0, 9.0], [5.0, 4.5], 0.4)); // down into the notch
    assert!(!w.segment_valid([5.0, 9.0], [5.0, 4.5], 0.5));
    assert!(!w.segment_valid([3.0, 9.0], [7.0, 9.0], 1.0)); // touches both arm tops
}

#[test]
fn obstacles_may_stick_out_of_bounds_and_overlap() {
    let w = World2::builder([0.0, 0.0, 10.0, 10.0])
        .rect([-5.0, -5.0], [1.0, 20.0])
        .circle([1.0, 5.0], 2.0)
        .build()
        .unwrap();
    assert!(!w.point_valid([2.5, 5.0], 0.0));
    assert!(w.point_valid([3.5, 5.0], 0.4));
    assert!(w.point_valid([1.5, 9.0], 0.4));
    assert_eq!(w.clearance([5.0, 5.0]).obstacle, Some(1));
}

#[test]
fn builder_errors_name_the_value() {
    let e = World2::builder([0.0, 0.0, 0.0, 1.0]).build().unwrap_err();
    assert_eq!(e, GeometryError::EmptyBounds { bounds: vec![0.0, 0.0, 0.0, 1.0] });
    let e = World2::builder([0.0, 0.0, 1.0, f64::NAN]).build().unwrap_err();
    assert!(matches!(e, GeometryError::NonFinite { .. }));
    let e = World2::builder([0.0, 0.0, 1.0, 1.0]).rect([0.0, 0.0], [1.0, 1.0]).circle([0.5, 0.5], -1.0).build();
    assert_eq!(e.unwrap_err(), GeometryError::NegativeRadius { what: "obstacle 1 (circle)".into(), value: -1.0 });
    let e = World2::builder([0.0, 0.0, 1.0, 1.0]).circle([f64::NAN, 0.5], 1.0).build().unwrap_err();
    assert!(matches!(e, GeometryError::NonFinite { ref what, .. } if what.contains("obstacle 0")), "{e}");
    let e = World2::builder([0.0, 0.0, 1.0, 1.0]).rect([1.0, 0.0], [0.0, 1.0]).build().unwrap_err();
    assert!(matches!(e, GeometryError::InvertedBox { index: 0, .. }));
    let e = World2::builder([0.0, 0.0, 1.0, 1.0]).polygon(&[[0.0, 0.0], [1.0, 0.0]]).build().unwrap_err();
    assert!(matches!(e, GeometryError::DegeneratePolygon { index: 0, .. }));
    let e = World2::builder([0.0, 0.0, 1.0, 1.0])
        .rect([0.0, 0.0], [1.0, 1.0])
        .polygon(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]])
        .build()
        .unwrap_err();
    assert_eq!(e, GeometryError::SelfIntersectingPolygon { index: 1, edge_a: 0, edge_b: 2 });
}

#[test]
fn distance_agrees_with_parry() {
    let w = World2::builder([0.0, 0.0, 20.0, 20.0])
        .rect([1.0, 1.0], [3.0, 4.0])
        .circle([10.0, 10.0], 2.0)
        .polygon(&[[12.0, 2.0], [18.0, 2.0], [18.0, 8.0], [15.0, 5.0], [12.0, 8.0]])
        .build()
        .unwrap();
    for k in 0..400 {
        let p = [(k % 20) as f64 + 0.37, (k / 20) as f64 + 0.61];
        for o in w.obstacles() {
            let (pose, shape) = o.to_parry();
            let parry = shape.distance_to_point(&pose, glam::DVec2::from_array(p), true);
            assert!((o.distance(p) - parry).abs() < 1e-9, "{o:?} at {p:?}: {} vs {parry}", o.distance(p));
        }
    }
}
