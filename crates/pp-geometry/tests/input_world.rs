//! Issue 17: world validation refuses numbers the geometry cannot work with (spans that
//! overflow f64, coordinates past `MAX_COORDINATE`), polygons past `MAX_POLYGON_VERTICES`
//! and huge `circle_segments`, each with an error naming the value.

use pp_geometry::visibility::MAX_CIRCLE_SEGMENTS;
use pp_geometry::world2::{MAX_COORDINATE, MAX_POLYGON_VERTICES};
use pp_geometry::{GeometryError, VisibilityConfig, VisibilityGraph, World2, World3};

#[test]
fn bounds_whose_span_overflows_are_refused() {
    // The span of [-1e308, 1e308] is infinite: accepted before, then nothing worked.
    let e = World2::builder([-1e308, -1.0, 1e308, 1.0]).build().unwrap_err();
    assert!(matches!(e, GeometryError::OutOfRange { ref what, .. } if what == "bounds[0]"), "{e}");
    let e = World3::builder([0.0, 0.0, -1e300, 1.0, 1.0, 1e300]).build().unwrap_err();
    assert!(matches!(e, GeometryError::OutOfRange { .. }), "{e}");
    // At the limit everything still works.
    let m = MAX_COORDINATE;
    let w = World2::builder([-m, -m, m, m]).circle([0.0, 0.0], 1.0).build().unwrap();
    assert!(w.segment_valid([-m, -m], [m, -m], 0.5));
    assert!(!w.segment_valid([-m, 0.0], [m, 0.0], 0.5));
}

#[test]
fn obstacle_coordinates_past_the_limit_are_refused_by_index() {
    let e = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([1.0, 1.0], [2.0, 2.0]).circle([5.0, 5.0], 1e200).build();
    let e = e.unwrap_err();
    assert_eq!(e.to_string(), "obstacle 1 (circle) radius is 1e200, beyond the limit of 1000000000000");
    let e = World2::builder([0.0, 0.0, 10.0, 10.0]).polygon(&[[0.0, 0.0], [1e13, 0.0], [0.0, 1.0]]).build();
    assert!(matches!(e, Err(GeometryError::OutOfRange { .. })));
    let e = World3::builder([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).sphere([0.0, 0.0, 2e12], 1.0).build();
    assert!(matches!(e, Err(GeometryError::OutOfRange { .. })));
}

#[test]
fn polygon_vertex_count_is_checked_first() {
    let ring = |k: usize| -> Vec<[f64; 2]> {
        (0..k)
            .map(|j| (std::f64::consts::TAU * j as f64 / k as f64).sin_cos())
            .map(|(s, c)| [5.0 + 4.0 * c, 5.0 + 4.0 * s])
            .collect()
    };
    let ok = World2::builder([0.0, 0.0, 10.0, 10.0]).polygon(&ring(MAX_POLYGON_VERTICES)).build();
    assert!(ok.is_ok());
    let e = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([1.0, 1.0], 0.5).polygon(&ring(100_000)).build();
    assert_eq!(e.unwrap_err().to_string(), "obstacle 1 (polygon) vertex count is 100000, beyond the limit of 4096");
}

#[test]
fn huge_circle_segments_are_refused() {
    let w = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
    for k in [0, 2, MAX_CIRCLE_SEGMENTS + 1, usize::MAX] {
        let cfg = VisibilityConfig { circle_segments: k, ..VisibilityConfig::default() };
        let e = VisibilityGraph::from_world(&w, 0.1, &cfg).unwrap_err();
        assert!(matches!(e, GeometryError::InvalidParameter { what: "VisibilityConfig::circle_segments", .. }));
    }
    let cfg = VisibilityConfig { circle_segments: MAX_CIRCLE_SEGMENTS, ..VisibilityConfig::default() };
    assert!(VisibilityGraph::from_world(&w, 0.1, &cfg).is_ok());
}

#[test]
fn visibility_graph_nodes_never_leave_the_bounds() {
    // A rectangle spanning the whole height, grown by a margin below the segment test's
    // tolerance: its corners lie 1e-9 outside the bounds, and used to become nodes.
    let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 0.0], [6.0, 10.0]).build().unwrap();
    let cfg = VisibilityConfig { margin: 1e-9, ..VisibilityConfig::default() };
    let mut g = VisibilityGraph::from_world(&w, 0.0, &cfg).unwrap();
    assert!(g.nodes().iter().all(|&p| w.in_bounds(p)), "{:?}", g.nodes());
    assert!(!g.is_free([4.0, -1e-10]) && !g.is_free([5.0, 10.0 + 1e-10]));
    let s = g.insert_point([1.0, 5.0]);
    let t = g.insert_point([9.0, 5.0]);
    let mut reached = vec![s];
    let mut k = 0;
    while k < reached.len() {
        for &(j, _) in g.neighbors(reached[k]) {
            if !reached.contains(&j) {
                reached.push(j);
            }
        }
        k += 1;
    }
    assert!(!reached.contains(&t), "the goal behind the wall is reachable on the graph");
}
