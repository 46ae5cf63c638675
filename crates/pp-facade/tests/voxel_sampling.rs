//! The sampling planners on a voxel scenario (a point robot among the occupied voxels of
//! `fixtures/scenarios/voxel.toml`): every path starts and ends at the query's voxel centres,
//! and every segment is checked free by an independent test: the segment clipped against each
//! occupied voxel's closed cube (Liang–Barsky slabs) and against the map's box, read from the
//! `.3dmap` text itself, not through pp-grid or pp-geometry. Path lengths are in voxels, the
//! unit of the grid planners' costs (the Euclidean start–goal distance bounds them from below).

use pp_facade::{RunOptions, Scenario, Space};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name)
}

/// Whether the segment `a`–`b` meets the closed cube `[lo, lo + 1]³` (slab clipping).
fn meets_cube(a: &[f64], b: &[f64], lo: [i64; 3]) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..3 {
        let (min, max) = (lo[k] as f64, lo[k] as f64 + 1.0);
        let d = b[k] - a[k];
        if d == 0.0 {
            if a[k] < min || max < a[k] {
                return false;
            }
            continue;
        }
        let (mut e0, mut e1) = ((min - a[k]) / d, (max - a[k]) / d);
        if e1 < e0 {
            std::mem::swap(&mut e0, &mut e1);
        }
        t0 = t0.max(e0);
        t1 = t1.min(e1);
        if t1 < t0 {
            return false;
        }
    }
    true
}

#[test]
fn sampling_planners_return_free_paths_on_a_voxel_map() {
    let s = Scenario::load(&fixture("scenarios/voxel.toml")).unwrap();
    let Space::Voxel(v) = &s.space else { panic!("a voxel scenario") };
    assert_eq!(v.radius, 0.0, "a point robot by default");
    let text = std::fs::read_to_string(fixture("scenarios/wall_hole.3dmap")).unwrap();
    let mut lines = text.lines();
    let dims: Vec<f64> = lines.next().unwrap().split_whitespace().skip(1).map(|f| f.parse().unwrap()).collect();
    let blocked: HashSet<[i64; 3]> = lines
        .map(|l| {
            let c: Vec<i64> = l.split_whitespace().map(|f| f.parse().unwrap()).collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    let names = ["rrt", "rrt-connect", "rrt-star", "informed-rrt-star", "bit-star", "abit-star"];
    let mut options = RunOptions::default();
    for name in names {
        let text = if name.contains("bit-star") { "max_batches = 20\n" } else { "max_iterations = 4000\n" };
        let table: toml::Table = toml::from_str(text).unwrap();
        options.params.insert(name.to_owned(), table);
    }
    for name in names {
        assert!(pp_facade::planner(name).unwrap().applies(&s.space), "{name}");
        for (q, &(start, goal)) in v.queries.iter().enumerate() {
            let optimal = pp_facade::run(&s, q, "astar", &RunOptions::default()).unwrap().path_length;
            let r = pp_facade::run(&s, q, name, &options).unwrap();
            assert!(r.solved, "{name} query {q}");
            let centre = |c: pp_grid::Cell3| vec![c.x as f64 + 0.5, c.y as f64 + 0.5, c.z as f64 + 0.5];
            assert_eq!(r.path.first(), Some(&centre(start)), "{name} query {q}");
            assert_eq!(r.path.last(), Some(&centre(goal)), "{name} query {q}");
            let mut length = 0.0;
            for w in r.path.windows(2) {
                for p in [&w[0], &w[1]] {
                    assert!((0..3).all(|k| 0.0 < p[k] && p[k] < dims[k]), "{name}: {p:?} outside the map");
                }
                for c in &blocked {
                    assert!(
                        !meets_cube(&w[0], &w[1], *c),
                        "{name} query {q}: {:?} -> {:?} meets voxel {c:?}",
                        w[0],
                        w[1]
                    );
                }
                length += w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt();
            }
            assert!((length - r.path_length).abs() < 1e-9, "{name}: the reported length is the path's");
            let straight = centre(start).iter().zip(&centre(goal)).map(|(a, b)| (b - a).powi(2)).sum::<f64>().sqrt();
            assert!(straight - 1e-9 <= r.path_length, "{name} query {q}: {} below the straight line", r.path_length);
            // Beside the grid's optimum (any-angle paths may be shorter): no longer than
            // twice it on this small map.
            assert!(r.path_length <= 2.0 * optimal, "{name} query {q}: {} against {optimal}", r.path_length);
        }
    }
}

/// The robot radius is read for voxel maps and must fit one voxel.
#[test]
fn voxel_robot_radius_must_fit_a_voxel() {
    let map = fixture("scenarios/wall_hole.3dmap");
    let text = |r: f64| {
        format!(
            "[map]\nvoxel = \"{}\"\n[robot]\nradius = {r}\n[[query]]\nstart = [1, 1, 1]\ngoal = [10, 1, 1]\n",
            map.display()
        )
    };
    let s = Scenario::parse(&text(0.3), Path::new("ok.toml")).unwrap();
    let Space::Voxel(v) = &s.space else { panic!("a voxel scenario") };
    assert_eq!(v.radius, 0.3);
    let r = pp_facade::run(&s, 0, "rrt-connect", &RunOptions::default()).unwrap();
    assert!(r.solved);
    let e = Scenario::parse(&text(0.5), Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.starts_with("bad.toml:4:") && e.contains("radius below 0.5 voxels"), "{e}");
}
