//! Visibility graph: optimality on the Iron Harvest mesh benchmark (every Kth row here; the
//! full set runs in pp-graph-search's conformance test), and properties on random worlds:
//! cost ≥ straight-line distance, equal when the segment is free, and every returned path
//! valid for the disc robot by an independent dense-sampling check.

use std::collections::BinaryHeap;
use std::path::Path;

use pp_geometry::{VisibilityConfig, VisibilityGraph, World2, read_mesh_scenarios};
use proptest::prelude::*;

/// Tiny Dijkstra (test-only oracle search): cost and node path.
fn dijkstra(g: &VisibilityGraph, s: usize, t: usize) -> Option<(f64, Vec<usize>)> {
    #[derive(PartialEq)]
    struct Item(f64, usize);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let n = g.n_nodes();
    let mut dist = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut heap = BinaryHeap::new();
    dist[s] = 0.0;
    heap.push(Item(0.0, s));
    while let Some(Item(d, u)) = heap.pop() {
        if d > dist[u] {
            continue;
        }
        if u == t {
            let mut path = vec![t];
            while *path.last().unwrap() != s {
                path.push(parent[*path.last().unwrap()]);
            }
            path.reverse();
            return Some((d, path));
        }
        for &(v, w) in g.neighbors(u) {
            if d + w < dist[v] {
                dist[v] = d + w;
                parent[v] = u;
                heap.push(Item(d + w, v));
            }
        }
    }
    None
}

fn data_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/iron-harvest-mesh")
}

#[test]
fn iron_harvest_every_50th_row_matches_reference_costs() {
    let dir = data_dir();
    let mesh_path = dir.join("scene_mp_2p_01.mesh");
    if !mesh_path.exists() {
        eprintln!("skipping: {} not found", mesh_path.display());
        return;
    }
    let mesh = pp_geometry::NavMesh::read(&mesh_path).unwrap();
    let scens = read_mesh_scenarios(dir.join("scene_mp_2p_01.mesh.scen")).unwrap();
    assert_eq!(scens.len(), 2000);
    let mut g = VisibilityGraph::from_navmesh(&mesh);
    let mut checked = 0;
    for sc in scens.iter().step_by(50) {
        g.clear_inserted();
        assert!(g.is_free(sc.start) && g.is_free(sc.goal), "{sc:?}");
        let s = g.insert_point(sc.start);
        let t = g.insert_point(sc.goal);
        let (cost, _) = dijkstra(&g, s, t).expect("co-feasible instance must have a path");
        let rel = (cost - sc.optimal_cost).abs() / sc.optimal_cost.max(1e-12);
        assert!(
            rel <= 1e-6,
            "bucket {} {:?} -> {:?}: cost {cost} vs reference {}",
            sc.bucket,
            sc.start,
            sc.goal,
            sc.optimal_cost
        );
        checked += 1;
    }
    assert_eq!(checked, 40);
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(32)
}

/// Independent disc-robot check of a segment: dense samples against the obstacles with own math.
fn dense_segment_ok(w: &World2, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let n = (len / 0.005).ceil().max(1.0) as usize;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let bd = w.bounds();
        p[0] >= bd[0]
            && p[0] <= bd[2]
            && p[1] >= bd[1]
            && p[1] <= bd[3]
            && w.obstacles().iter().all(|o| o.distance(p) > r)
    })
}

#[derive(Debug, Clone)]
enum Spec {
    Rect([f64; 2], [f64; 2]),
    Circle([f64; 2], f64),
    Star([f64; 2], Vec<f64>, f64),
}

fn spec() -> impl Strategy<Value = Spec> {
    let c = (0.0..50.0f64, 0.0..50.0f64);
    prop_oneof![
        (c.clone(), 1.0..10.0f64, 1.0..10.0f64).prop_map(|((x, y), w, h)| Spec::Rect([x, y], [x + w, y + h])),
        (c.clone(), 0.5..5.0f64).prop_map(|((x, y), r)| Spec::Circle([x, y], r)),
        (c, prop::collection::vec(1.0..6.0f64, 3..9), 0.0..6.3f64).prop_map(|((x, y), r, ph)| Spec::Star(
            [x, y],
            r,
            ph
        )),
    ]
}

fn world(specs: &[Spec]) -> World2 {
    specs
        .iter()
        .fold(World2::builder([0.0, 0.0, 50.0, 50.0]), |b, s| match s {
            Spec::Rect(lo, hi) => b.rect(*lo, *hi),
            Spec::Circle(c, r) => b.circle(*c, *r),
            Spec::Star(c, radii, ph) => {
                let n = radii.len();
                let v: Vec<[f64; 2]> = (0..n)
                    .map(|k| {
                        let a = ph + std::f64::consts::TAU * k as f64 / n as f64;
                        [c[0] + radii[k] * a.cos(), c[1] + radii[k] * a.sin()]
                    })
                    .collect();
                b.polygon(&v)
            }
        })
        .build()
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn paths_are_valid_and_no_shorter_than_the_straight_line(
        specs in prop::collection::vec(spec(), 0..8),
        s in (1.0..49.0f64, 1.0..49.0f64),
        t in (1.0..49.0f64, 1.0..49.0f64),
        r in prop_oneof![Just(0.0), 0.1..1.5f64],
    ) {
        let w = world(&specs);
        let (s, t) = ([s.0, s.1], [t.0, t.1]);
        let margin = 1e-6;
        prop_assume!(w.point_valid(s, r + 1e-3) && w.point_valid(t, r + 1e-3));
        let cfg = VisibilityConfig { circle_segments: 16, margin };
        let mut g = VisibilityGraph::from_world(&w, r, &cfg).unwrap();
        let si = g.insert_point(s);
        let ti = g.insert_point(t);
        let straight = ((t[0] - s[0]).powi(2) + (t[1] - s[1]).powi(2)).sqrt();
        if let Some((cost, path)) = dijkstra(&g, si, ti) {
            prop_assert!(cost >= straight - 1e-9, "cost {} < straight {}", cost, straight);
            let pts: Vec<[f64; 2]> = path.iter().map(|&i| g.node(i)).collect();
            let mut sum = 0.0;
            for e in pts.windows(2) {
                prop_assert!(dense_segment_ok(&w, e[0], e[1], r), "edge {:?} -> {:?} collides (r = {})", e[0], e[1], r);
                prop_assert!(w.segment_valid(e[0], e[1], r), "segment_valid rejects {:?} -> {:?}", e[0], e[1]);
                sum += ((e[1][0] - e[0][0]).powi(2) + (e[1][1] - e[0][1]).powi(2)).sqrt();
            }
            prop_assert!((sum - cost).abs() < 1e-9);
        }
        // Equal to the straight line exactly when that line is free (of the grown obstacles).
        if g.visible(s, t) {
            let (cost, _) = dijkstra(&g, si, ti).unwrap();
            prop_assert!((cost - straight).abs() < 1e-9);
        }
        // A free straight line for the real disc with room to spare is free in the graph too:
        // a grown polygon reaches at most g / cos(π/16) beyond a polygon (g = r + margin) and
        // (R + g) / cos(π/16) − R beyond a circle of radius R.
        let inv_cos = 1.0 / (std::f64::consts::PI / 16.0).cos();
        let circle_slack = specs.iter().filter_map(|s| if let Spec::Circle(_, rc) = s { Some((rc + r + margin) * inv_cos - rc) } else { None });
        let slack = circle_slack.fold((r + margin) * inv_cos, f64::max) + 1e-6;
        if w.segment_valid(s, t, slack) {
            prop_assert!(g.visible(s, t), "straight line free with slack {} but not visible", slack);
        }
    }
}

#[test]
fn concave_u_path_goes_around_the_arms() {
    // A U-shaped obstacle open at the top; start inside the notch, goal below: the path must
    // climb out of the notch and round the U.
    let w = World2::builder([0.0, 0.0, 20.0, 20.0])
        .polygon(&[
            [5.0, 5.0],
            [15.0, 5.0],
            [15.0, 15.0],
            [12.0, 15.0],
            [12.0, 8.0],
            [8.0, 8.0],
            [8.0, 15.0],
            [5.0, 15.0],
        ])
        .build()
        .unwrap();
    let mut g = VisibilityGraph::from_world(&w, 0.0, &VisibilityConfig::default()).unwrap();
    let s = g.insert_point([10.0, 10.0]);
    let t = g.insert_point([10.0, 2.0]);
    let (cost, path) = dijkstra(&g, s, t).unwrap();
    // Hand-computed: (10,10) -> (8,15) -> (5,15) -> (5,5) -> (10,2), or the mirror image.
    let expect = (4.0f64 + 25.0).sqrt() + 3.0 + 10.0 + (25.0f64 + 9.0).sqrt();
    assert!(
        (cost - expect).abs() < 1e-9,
        "cost {cost} expected {expect}, path {:?}",
        path.iter().map(|&i| g.node(i)).collect::<Vec<_>>()
    );
    g.clear_inserted();
    assert_eq!(g.n_nodes(), g.n_base_nodes());
}

#[test]
fn bad_parameters_are_errors() {
    let w = World2::builder([0.0, 0.0, 1.0, 1.0]).build().unwrap();
    assert!(VisibilityGraph::from_world(&w, -1.0, &VisibilityConfig::default()).is_err());
    assert!(VisibilityGraph::from_world(&w, f64::NAN, &VisibilityConfig::default()).is_err());
    let bad = VisibilityConfig { circle_segments: 2, ..VisibilityConfig::default() };
    assert!(VisibilityGraph::from_world(&w, 0.0, &bad).is_err());
}

/// Regression (found by the Iron Harvest run): two traversable triangles that share only a
/// vertex are not connected; a path must not squeeze through the shared point. Before faces
/// were grouped per vertex, the straight line through (1, 1) was accepted and the mesh run
/// returned costs 1% below the reference.
#[test]
fn mesh_faces_touching_at_a_vertex_are_not_connected() {
    let text = "mesh\n3\n5 4\n0 0\n2 0\n2 2\n0 2\n1 1\n\
        1 3 1 2 5 -4 0 -2\n0 3 2 3 5 -1 0 -3\n1 3 3 4 5 -2 0 -4\n0 3 4 1 5 -3 0 -1\n";
    let mesh = pp_geometry::NavMesh::parse(text, "pinch.mesh").unwrap();
    let mut g = VisibilityGraph::from_navmesh(&mesh);
    let (s, t) = ([1.0, 0.3], [1.0, 1.7]);
    assert!(g.is_free(s) && g.is_free(t));
    assert!(!g.visible(s, t));
    assert!(g.visible(s, [1.0, 1.0])); // reaching the shared vertex from one side is fine
    let si = g.insert_point(s);
    let ti = g.insert_point(t);
    assert_eq!(dijkstra(&g, si, ti), None);
}
