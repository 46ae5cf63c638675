//! Theta*, Lazy Theta* and line-of-sight smoothing: valid under line of sight (checked by
//! an independent exact sampler, not pp-grid's traversal), right endpoints, cost equal to
//! the polyline length, never longer than the grid-optimal path (Theta*, smoothing), and
//! reachability equal to Dijkstra's.
//!
//! `PROPTEST_CASES` sets the number of random grids (default 64).

use pp_graph_search::{
    GridGraph2, NoTrace, NodePath, SearchError, SearchState, SearchStats, dijkstra, lazy_theta_star, smooth_path,
    theta_star,
};
use pp_grid::{Cell2, Grid2, Movement2};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// Whether the closed segment between the centres of `a` and `b` meets only free cells,
/// checked by sampling it at parameters `m / M`, `M = 8·max(1,|dx|)·max(1,|dy|)`, in exact
/// integer arithmetic. Every grid-line crossing happens at `t = (2k + 1) / (2|dx|)` or
/// `(2j + 1) / (2|dy|)`, a multiple of `1 / M`, so the sample points include every crossing
/// and corner and at least one point inside every cell piece between them. A sample on a
/// cell boundary belongs to every cell whose closed square contains it.
fn sampled_clear(grid: &Grid2, a: Cell2, b: Cell2) -> bool {
    let (ax, ay) = (i64::from(a.x), i64::from(a.y));
    let (dx, dy) = (i64::from(b.x) - ax, i64::from(b.y) - ay);
    let m_total = 8 * dx.abs().max(1) * dy.abs().max(1);
    // Coordinates scaled by 2M: the centre of cell x is (2x + 1)·M; cell x spans [2Mx, 2M(x+1)].
    let cells_of = |scaled: i64| -> Vec<i64> {
        let lo = scaled.div_euclid(2 * m_total);
        if scaled.rem_euclid(2 * m_total) == 0 { vec![lo - 1, lo] } else { vec![lo] }
    };
    (0..=m_total).all(|m| {
        let sx = (2 * ax + 1) * m_total + 2 * m * dx;
        let sy = (2 * ay + 1) * m_total + 2 * m * dy;
        cells_of(sx).iter().all(|&x| cells_of(sy).iter().all(|&y| grid.is_free_at(x, y)))
    })
}

fn check_polyline(grid: &Grid2, path: &NodePath, s: Cell2, t: Cell2) -> Result<(), String> {
    let cells: Vec<Cell2> = path.nodes.iter().map(|&n| grid.cell(n)).collect();
    if cells.first() != Some(&s) || cells.last() != Some(&t) {
        return Err(format!("endpoints {:?} .. {:?}, expected {s} .. {t}", cells.first(), cells.last()));
    }
    let mut length = 0.0;
    for w in cells.windows(2) {
        if !sampled_clear(grid, w[0], w[1]) {
            return Err(format!("segment {} -> {} is not clear", w[0], w[1]));
        }
        length += (f64::from(w[1].x) - f64::from(w[0].x)).hypot(f64::from(w[1].y) - f64::from(w[0].y));
    }
    if (length - path.cost).abs() > 1e-9 * length.max(1.0) {
        return Err(format!("reported cost {} but the segments add up to {length}", path.cost));
    }
    Ok(())
}

fn grid_optimal(grid: &Grid2, s: Cell2, t: Cell2) -> Option<NodePath> {
    let g = GridGraph2::new(grid, Movement2::EIGHT);
    dijkstra(&g, grid.index(s), &grid.index(t), &mut SearchState::new(), &mut NoTrace).0
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
}

/// A random grid (1..=32 × 1..=32, obstacle density up to 40 %) and two free cells.
fn grid_and_query() -> impl Strategy<Value = (Grid2, Cell2, Cell2)> {
    (1u32..=32, 1u32..=32, 0.0f64..0.4)
        .prop_flat_map(|(w, h, d)| {
            (Just(w), Just(h), prop::collection::vec(prop::bool::weighted(d), (w * h) as usize), 0..w, 0..h, 0..w, 0..h)
        })
        .prop_map(|(w, h, blocked, sx, sy, tx, ty)| {
            let mut grid = Grid2::new(w, h).unwrap();
            for (i, b) in blocked.into_iter().enumerate() {
                grid.set_blocked_index(i, b);
            }
            let (s, t) = (Cell2::new(sx, sy), Cell2::new(tx, ty));
            grid.set_blocked(s, false);
            grid.set_blocked(t, false);
            (grid, s, t)
        })
}

type Outcome = Result<(Option<NodePath>, SearchStats), SearchError>;

fn any_angle(grid: &Grid2, s: Cell2, t: Cell2, state: &mut SearchState) -> [(&'static str, Outcome); 2] {
    [
        ("theta-star", theta_star(grid, s, t, state, &mut NoTrace)),
        ("lazy-theta-star", lazy_theta_star(grid, s, t, state, &mut NoTrace)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn any_angle_paths_are_valid_and_short((grid, s, t) in grid_and_query()) {
        let optimal = grid_optimal(&grid, s, t);
        let straight = (f64::from(t.x) - f64::from(s.x)).hypot(f64::from(t.y) - f64::from(s.y));
        let mut state = SearchState::new();
        for (name, outcome) in any_angle(&grid, s, t, &mut state) {
            let (path, stats) = outcome.unwrap();
            match (&path, &optimal) {
                (None, None) => {}
                (Some(p), Some(o)) => {
                    if let Err(e) = check_polyline(&grid, p, s, t) {
                        prop_assert!(false, "{}: {}\n{}", name, e, grid.to_ascii());
                    }
                    prop_assert!(straight - 1e-9 <= p.cost, "{}: {} below the straight line {}", name, p.cost, straight);
                    if name == "theta-star" {
                        prop_assert!(p.cost <= o.cost + 1e-9, "{}: {} longer than grid-optimal {}\n{}", name, p.cost, o.cost, grid.to_ascii());
                    }
                    prop_assert_eq!(stats.path_nodes, p.nodes.len());
                }
                _ => prop_assert!(false, "{}: found {:?}, Dijkstra {:?}", name, path.map(|p| p.cost), optimal.as_ref().map(|p| p.cost)),
            }
        }
    }

    #[test]
    fn smoothing_keeps_sight_and_never_lengthens((grid, s, t) in grid_and_query()) {
        if let Some(p) = grid_optimal(&grid, s, t) {
            let smooth = smooth_path(&grid, &p).unwrap();
            if let Err(e) = check_polyline(&grid, &smooth, s, t) {
                prop_assert!(false, "{}\n{}", e, grid.to_ascii());
            }
            prop_assert!(smooth.cost <= p.cost + 1e-9);
            // The kept nodes are a subsequence of the input.
            let mut it = p.nodes.iter();
            prop_assert!(smooth.nodes.iter().all(|n| it.any(|m| m == n)));
        }
    }
}

/// The independent sampler agrees with pp-grid's line of sight (which the planners use) on
/// every pair of cells of small random grids: a disagreement would make the test above
/// either vacuous or wrong.
#[test]
fn sampler_agrees_with_pp_grid_line_of_sight() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..40 {
        let (grid, _, _) = grid_and_query().new_tree(&mut runner).unwrap().current();
        let (w, h) = (grid.width().min(8), grid.height().min(8));
        for a in (0..w * h).map(|i| Cell2::new(i % w, i / w)) {
            for b in (0..w * h).map(|i| Cell2::new(i % w, i / w)) {
                let ours = sampled_clear(&grid, a, b);
                assert_eq!(ours, pp_grid::los::line_of_sight(&grid, a, b), "{a} -> {b}\n{}", grid.to_ascii());
            }
        }
    }
}

#[test]
fn lazy_theta_star_length_against_grid_optimal_on_random_grids() {
    // Lazy Theta* has no proven bound by the grid-optimal cost; measure how often and how much
    // it exceeds it, and require that it stays within 1 % in the worst case seen.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut worst, mut above, mut total) = (1.0f64, 0, 0);
    let mut state = SearchState::new();
    for _ in 0..300 {
        let (grid, s, t) = grid_and_query().new_tree(&mut runner).unwrap().current();
        if let (Some(o), (Some(p), _)) =
            (grid_optimal(&grid, s, t), lazy_theta_star(&grid, s, t, &mut state, &mut NoTrace).unwrap())
            && 0.0 < o.cost
        {
            total += 1;
            if o.cost + 1e-9 < p.cost {
                above += 1;
            }
            worst = worst.max(p.cost / o.cost);
        }
    }
    eprintln!("lazy theta*: {above} of {total} paths longer than grid-optimal, worst ratio {worst:.4}");
    assert!(0 < total);
    assert!(worst <= 1.01, "worst ratio {worst}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut grid = Grid2::from_ascii("..#\n...\n").unwrap();
    let mut state = SearchState::new();
    for (name, outcome) in any_angle(&grid, Cell2::new(0, 0), Cell2::new(2, 0), &mut state) {
        assert!(matches!(outcome, Err(SearchError::Grid(pp_grid::GridError::Blocked { what: "goal", .. }))), "{name}");
    }
    for (name, outcome) in any_angle(&grid, Cell2::new(9, 9), Cell2::new(0, 0), &mut state) {
        assert!(
            matches!(outcome, Err(SearchError::Grid(pp_grid::GridError::OutOfBounds { what: "start", .. }))),
            "{name}"
        );
    }
    let bad = NodePath { nodes: vec![0, 99], cost: 1.0 };
    assert!(matches!(smooth_path(&grid, &bad), Err(SearchError::NodeOutOfRange { node: 99, .. })));
    grid.set_cost(Cell2::new(1, 1), 2).unwrap();
    for (name, outcome) in any_angle(&grid, Cell2::new(0, 0), Cell2::new(1, 0), &mut state) {
        assert!(matches!(outcome, Err(SearchError::BadParameter { .. })), "{name}");
    }
    assert!(matches!(
        smooth_path(&grid, &NodePath { nodes: vec![0, 1], cost: 1.0 }),
        Err(SearchError::BadParameter { .. })
    ));
}

/// Every 50th row of two Moving AI maps (skipped when absent): the any-angle paths are
/// valid and Theta*'s never longer than the published grid-optimal length.
#[test]
fn movingai_sample_theta_star_within_grid_optimal() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai");
    if !dir.is_dir() {
        eprintln!("skipped: {} not found", dir.display());
        return;
    }
    let mut state = SearchState::new();
    let mut ratios = Vec::new();
    for name in ["dao/den520d", "street/Berlin_0_256"] {
        let grid = pp_grid::movingai::read_map(&dir.join(format!("{name}.map"))).unwrap();
        let rows = pp_grid::movingai::read_scen(&dir.join(format!("{name}.map.scen"))).unwrap();
        for row in rows.iter().step_by(50).filter(|r| 0.0 < r.optimal) {
            for (algo, outcome) in any_angle(&grid, row.start, row.goal, &mut state) {
                let path =
                    outcome.unwrap().0.unwrap_or_else(|| panic!("{name} line {}: {algo} found no path", row.line));
                check_polyline(&grid, &path, row.start, row.goal).unwrap();
                if algo == "theta-star" {
                    assert!(
                        path.cost <= row.optimal + row.tolerance,
                        "{name} line {}: {} > {}",
                        row.line,
                        path.cost,
                        row.optimal
                    );
                }
                ratios.push((algo, path.cost / row.optimal));
            }
        }
    }
    for algo in ["theta-star", "lazy-theta-star"] {
        let r: Vec<f64> = ratios.iter().filter(|(a, _)| *a == algo).map(|(_, r)| *r).collect();
        eprintln!(
            "{algo}: mean length / grid-optimal = {:.4} over {} rows",
            r.iter().sum::<f64>() / r.len() as f64,
            r.len()
        );
    }
}
