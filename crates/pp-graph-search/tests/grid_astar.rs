//! The grid fast path (`grid_astar`, `grid_dijkstra`) against the generic searches on a
//! `GridGraph2`: same costs, same reachability, valid paths, every movement model, with and
//! without cost layers; against a plain A* written here with the same fixed-point costs and
//! tie order, which relaxes every move: the same expansions in the same order and the same
//! path (so the successors the fast path skips never mattered); and its typed errors.
//!
//! Case count: `PROPTEST_CASES` when set, else 64.

use pp_graph_search::{
    GridAstarMap, GridGraph2, GridHeuristic, GridSearchState, Manhattan, NoTrace, Octile, RecordTrace, SearchError,
    SearchState, astar, dijkstra, grid_astar, grid_dijkstra,
};
use pp_grid::{Cell2, Connectivity2, Grid2, GridError, Movement2};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(64)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[derive(Debug, Clone)]
struct Case {
    grid: Grid2,
    movement: Movement2,
    queries: Vec<(Cell2, Cell2)>,
}

prop_compose! {
    fn case()(w in 1u32..=24, h in 1u32..=24, density in 0.0f64..0.45, with_costs in any::<bool>(),
              movement in prop_oneof![Just(Movement2::FOUR), Just(Movement2::EIGHT), Just(Movement2::EIGHT_CUTTING)])
             (bits in proptest::collection::vec(0.0f64..1.0, (w * h) as usize),
              costs in proptest::collection::vec(1u8..=12, (w * h) as usize),
              picks in proptest::collection::vec((0..w, 0..h, 0..w, 0..h), 1..6),
              w in Just(w), h in Just(h), density in Just(density), with_costs in Just(with_costs),
              movement in Just(movement)) -> Case {
        let mut grid = Grid2::new(w, h).unwrap();
        for (i, &b) in bits.iter().enumerate() {
            grid.set_blocked_index(i, b < density);
            if with_costs {
                grid.set_cost(grid.cell(i), costs[i]).unwrap();
            }
        }
        let queries: Vec<(Cell2, Cell2)> =
            picks.iter().map(|&(a, b, c, d)| (Cell2::new(a, b), Cell2::new(c, d))).collect();
        for &(s, t) in &queries {
            grid.set_blocked(s, false);
            grid.set_blocked(t, false);
        }
        Case { grid, movement, queries }
    }
}

/// Every step of `cells` is legal under `movement`, and the recomputed cost equals `cost`.
fn check_path(grid: &Grid2, movement: Movement2, cells: &[Cell2], cost: f64) -> Result<(), TestCaseError> {
    let mut sum = 0.0;
    for w in cells.windows(2) {
        let (dx, dy) = (w[1].x as i32 - w[0].x as i32, w[1].y as i32 - w[0].y as i32);
        prop_assert!(grid.can_step(w[0], dx, dy, movement), "illegal step {:?} -> {:?}", w[0], w[1]);
        let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
        sum += len * f64::from(grid.cost(w[1]));
    }
    prop_assert!(close(sum, cost), "path sums to {sum}, reported {cost}");
    Ok(())
}

/// Plain A* (Dijkstra when `heuristic` is false) in the fast path's fixed point, written from
/// its documented rules and nothing else: orthogonal step `2^k`, diagonal `round(√2 · 2^k)`,
/// times the entered cell's multiplier, with `k = min(32, 62 − bits(2 · padded cells · max
/// multiplier))`; octile (Manhattan when 4-connected) heuristic times the least multiplier;
/// pops by smaller f, then larger g, then larger cell index; every legal move is relaxed on
/// every expansion, only strict improvements count, and duplicates go stale.
/// Returns the expansion order and the path (cell indices).
fn plain_astar(
    grid: &Grid2,
    movement: Movement2,
    s: Cell2,
    t: Cell2,
    heuristic: bool,
) -> (Vec<usize>, Option<Vec<usize>>) {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let n = w * h;
    let max_cost =
        (0..n).filter(|&i| !grid.is_blocked_index(i)).map(|i| u64::from(grid.cost_index(i))).max().unwrap_or(1);
    let bound = 2 * ((w + 2) * (h + 2)) as u128 * u128::from(max_cost);
    let k = 32.min(62u32.saturating_sub(128 - bound.leading_zeros()));
    let orth = 1u64 << k;
    let diag = (std::f64::consts::SQRT_2 * orth as f64).round() as u64;
    let min_cost = u64::from(grid.min_cost().max(1));
    let four = movement.connectivity == Connectivity2::Four;
    let h_of = |c: Cell2| -> u64 {
        if !heuristic {
            return 0;
        }
        let (dx, dy) = (u64::from(c.x.abs_diff(t.x)), u64::from(c.y.abs_diff(t.y)));
        min_cost * if four { (dx + dy) * orth } else { dx.abs_diff(dy) * orth + dx.min(dy) * diag }
    };
    let moves: &[(i32, i32)] = if four {
        &[(1, 0), (-1, 0), (0, 1), (0, -1)]
    } else {
        &[(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1)]
    };
    let mut g = vec![u64::MAX; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    let (si, ti) = (grid.index(s), grid.index(t));
    g[si] = 0;
    open.push((Reverse(h_of(s)), 0u64, si));
    let mut expanded = Vec::new();
    while let Some((_, gu, u)) = open.pop() {
        if closed[u] {
            continue;
        }
        closed[u] = true;
        expanded.push(u);
        if u == ti {
            let mut path = vec![u];
            while *path.last().unwrap() != si {
                path.push(parent[*path.last().unwrap()]);
            }
            path.reverse();
            return (expanded, Some(path));
        }
        let c = grid.cell(u);
        for &(dx, dy) in moves {
            if !grid.can_step(c, dx, dy, movement) {
                continue;
            }
            let vc = Cell2::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32);
            let v = grid.index(vc);
            let step = if dx != 0 && dy != 0 { diag } else { orth };
            let gv = gu + step * u64::from(grid.cost_index(v));
            if !closed[v] && gv < g[v] {
                (g[v], parent[v]) = (gv, u);
                open.push((Reverse(gv + h_of(vc)), gv, v));
            }
        }
    }
    (expanded, None)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// One map and one state reused over several queries (the O(1) reset): each answer
    /// equals the generic A* and Dijkstra on a `GridGraph2`.
    #[test]
    fn fast_path_equals_generic_searches(c in case()) {
        let map = GridAstarMap::new(&c.grid, c.movement).unwrap();
        let graph = GridGraph2::new(&c.grid, c.movement);
        let (mut fast, mut generic) = (GridSearchState::new(), SearchState::new());
        for &(s, t) in &c.queries {
            let goal = c.grid.index(t);
            let (want, _) = if c.movement.connectivity == Connectivity2::Four {
                let h = GridHeuristic::new(&graph, Manhattan, std::slice::from_ref(&t));
                astar(&graph, c.grid.index(s), &goal, &h, &mut generic, &mut NoTrace)
            } else {
                let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&t));
                astar(&graph, c.grid.index(s), &goal, &h, &mut generic, &mut NoTrace)
            };
            let (dijkstra_want, _) = dijkstra(&graph, c.grid.index(s), &goal, &mut generic, &mut NoTrace);
            let mut trace = RecordTrace::default();
            let (got, stats) = grid_astar(&map, s, t, &mut fast, &mut trace).unwrap();
            let mut trace_d = RecordTrace::default();
            let (got_d, stats_d) = grid_dijkstra(&map, s, t, &mut fast, &mut trace_d).unwrap();
            // Exactly plain A* and Dijkstra: the expansion order and the path.
            for (heuristic, trace, got) in [(true, &trace, &got), (false, &trace_d, &got_d)] {
                let (order, path) = plain_astar(&c.grid, c.movement, s, t, heuristic);
                prop_assert_eq!(&trace.expanded, &order, "heuristic {}: expansion order", heuristic);
                prop_assert_eq!(got.as_ref().map(|p| p.nodes.clone()), path, "heuristic {}: path", heuristic);
            }
            prop_assert_eq!(got.is_some(), want.is_some());
            prop_assert_eq!(got_d.is_some(), dijkstra_want.is_some());
            prop_assert_eq!(trace.expanded.len(), stats.expanded);
            if let (Some(got), Some(want), Some(got_d)) = (&got, &want, &got_d) {
                prop_assert!(close(got.cost, want.cost), "grid_astar {} vs astar {}", got.cost, want.cost);
                prop_assert!(close(got_d.cost, want.cost), "grid_dijkstra {} vs astar {}", got_d.cost, want.cost);
                for p in [got, got_d] {
                    prop_assert_eq!(p.nodes.first(), Some(&c.grid.index(s)));
                    prop_assert_eq!(p.nodes.last(), Some(&goal));
                    let cells: Vec<Cell2> = p.nodes.iter().map(|&n| c.grid.cell(n)).collect();
                    check_path(&c.grid, c.movement, &cells, p.cost)?;
                }
                prop_assert_eq!(stats.path_nodes, got.nodes.len());
                // A consistent heuristic: A* expands only cells with f ≤ C*, all of which
                // Dijkstra expands too (g < C*, or the goal itself).
                prop_assert!(stats.expanded <= stats_d.expanded, "{} > {}", stats.expanded, stats_d.expanded);
            }
        }
    }
}

/// A start or goal outside the grid or on a blocked cell is a typed error naming it.
#[test]
fn bad_endpoints_are_typed_errors() {
    let grid = Grid2::from_ascii("..#\n...\n").unwrap();
    let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
    let mut state = GridSearchState::new();
    let blocked = grid_astar(&map, Cell2::new(2, 0), Cell2::new(0, 0), &mut state, &mut NoTrace);
    assert!(matches!(blocked, Err(SearchError::Grid(GridError::Blocked { what: "start", .. }))), "{blocked:?}");
    let outside = grid_dijkstra(&map, Cell2::new(0, 0), Cell2::new(3, 1), &mut state, &mut NoTrace);
    assert!(matches!(outside, Err(SearchError::Grid(GridError::OutOfBounds { what: "goal", .. }))), "{outside:?}");
    // The state is still usable after an error.
    let (path, _) = grid_astar(&map, Cell2::new(0, 0), Cell2::new(2, 1), &mut state, &mut NoTrace).unwrap();
    assert_eq!(path.unwrap().cost, 1.0 + std::f64::consts::SQRT_2);
}

/// Walled-off goal: no path, and the whole reachable region was expanded.
#[test]
fn unreachable_goal_is_none_after_exhausting_the_region() {
    let grid = Grid2::from_ascii("...#.\n...#.\n...#.\n").unwrap();
    let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
    let (path, stats) =
        grid_astar(&map, Cell2::new(0, 0), Cell2::new(4, 2), &mut GridSearchState::new(), &mut NoTrace).unwrap();
    assert!(path.is_none());
    assert_eq!(stats.expanded, 9);
}

/// Moving AI's arena map (when `../shared/movingai` is present): every 5th scenario row
/// reproduces the published optimal length, with A* and Dijkstra on one reused state.
#[test]
fn arena_reproduces_published_lengths() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai/dao");
    let (map_file, scen_file) = (root.join("arena.map"), root.join("arena.map.scen"));
    if !map_file.exists() || !scen_file.exists() {
        eprintln!("skipped: {} not present", map_file.display());
        return;
    }
    let grid = pp_grid::movingai::read_map(&map_file).unwrap();
    let rows = pp_grid::movingai::read_scen(&scen_file).unwrap();
    let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
    let mut state = GridSearchState::new();
    let mut checked = 0;
    for row in rows.iter().step_by(5) {
        for fast in [grid_astar::<NoTrace>, grid_dijkstra::<NoTrace>] {
            let (path, _) = fast(&map, row.start, row.goal, &mut state, &mut NoTrace).unwrap();
            let cost = path.map_or(f64::NAN, |p| p.cost);
            assert!(row.matches_optimal(cost), "line {}: {cost} vs optimal {}", row.line, row.optimal);
            checked += 1;
        }
    }
    assert!(20 < checked);
}
