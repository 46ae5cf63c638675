//! Property tests of every search against Dijkstra and against an independent oracle (the
//! `pathfinding` crate's Dijkstra over neighbours from pp-grid's `can_step`, integer costs).
//!
//! Case count: `PROPTEST_CASES` when set, else 64 (`cargo xtask proptest` runs ≥ 2000).

use pp_graph_search::{
    Algorithm, GridSearchParams, HeuristicKind, NoTrace, NodePath, RecordTrace, SearchState, SearchStats, search_grid2,
    search_grid3,
};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, Movement2, Movement3};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(64)
}

/// Relative-and-absolute tolerance for comparing sums of the same step costs in different orders.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Fixed-point scale of the oracle's integer costs.
const SCALE: f64 = 1e9;

#[derive(Debug, Clone)]
struct Case2 {
    grid: Grid2,
    movement: Movement2,
    start: Cell2,
    goals: Vec<Cell2>,
    weight: f64,
}

fn movement2() -> impl Strategy<Value = Movement2> {
    prop_oneof![Just(Movement2::FOUR), Just(Movement2::EIGHT), Just(Movement2::EIGHT_CUTTING)]
}

prop_compose! {
    fn case2()(w in 1u32..=20, h in 1u32..=20, density in 0.0f64..0.45, with_costs in any::<bool>(),
               movement in movement2(), n_goals in 1usize..=3, weight in 1.0f64..4.0)
              (bits in proptest::collection::vec(0.0f64..1.0, (w * h) as usize),
               costs in proptest::collection::vec(1u8..=9, (w * h) as usize),
               picks in proptest::collection::vec((0..w, 0..h), n_goals + 1),
               w in Just(w), h in Just(h), density in Just(density), with_costs in Just(with_costs),
               movement in Just(movement), weight in Just(weight)) -> Case2 {
        let mut grid = Grid2::new(w, h).unwrap();
        for (i, &b) in bits.iter().enumerate() {
            grid.set_blocked_index(i, b < density);
            if with_costs {
                grid.set_cost(grid.cell(i), costs[i]).unwrap();
            }
        }
        let cells: Vec<Cell2> = picks.iter().map(|&(x, y)| Cell2::new(x, y)).collect();
        for &c in &cells {
            grid.set_blocked(c, false);
        }
        Case2 { grid, movement, start: cells[0], goals: cells[1..].to_vec(), weight }
    }
}

/// The oracle: pathfinding's Dijkstra over `can_step` neighbours, costs in fixed point.
fn oracle2(grid: &Grid2, movement: Movement2, start: Cell2, goals: &[Cell2]) -> Option<f64> {
    let succ = |c: &Cell2| {
        let mut out = Vec::new();
        for dy in -1..=1i32 {
            for dx in -1..=1i32 {
                if grid.can_step(*c, dx, dy, movement) {
                    let t = Cell2::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32);
                    let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
                    out.push((t, (len * f64::from(grid.cost(t)) * SCALE).round() as u64));
                }
            }
        }
        out
    };
    pathfinding::prelude::dijkstra(&start, succ, |c| goals.contains(c)).map(|(_, c)| c as f64 / SCALE)
}

/// Checks a grid path independently: starts at `start`, ends at a goal, every step legal by
/// `can_step` (in bounds, free, no cut corners unless allowed), and its cost recomputed from
/// the cells equals the reported cost.
fn check_path2(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goals: &[Cell2],
    path: &NodePath,
) -> Result<(), TestCaseError> {
    let cells: Vec<Cell2> = path.nodes.iter().map(|&n| grid.cell(n)).collect();
    prop_assert!(path.nodes.iter().all(|&n| n < grid.n_cells()));
    prop_assert_eq!(cells.first(), Some(&start));
    prop_assert!(goals.contains(cells.last().unwrap()));
    prop_assert!(cells.iter().all(|&c| !grid.is_blocked(c)));
    let mut cost = 0.0;
    for pair in cells.windows(2) {
        let dx = pair[1].x as i32 - pair[0].x as i32;
        let dy = pair[1].y as i32 - pair[0].y as i32;
        prop_assert!(dx.abs() <= 1 && dy.abs() <= 1, "non-contiguous step {:?}", pair);
        prop_assert!(grid.can_step(pair[0], dx, dy, movement), "illegal step {:?} under {:?}", pair, movement);
        let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
        cost += len * f64::from(grid.cost(pair[1]));
    }
    prop_assert!(close(cost, path.cost), "recomputed {} != reported {}", cost, path.cost);
    Ok(())
}

fn run2(
    c: &Case2,
    algorithm: Algorithm,
    heuristic: HeuristicKind,
    state: &mut SearchState,
) -> (Option<NodePath>, SearchStats) {
    let params = GridSearchParams { heuristic, weight: c.weight };
    search_grid2(&c.grid, c.movement, c.start, &c.goals, algorithm, &params, state, &mut NoTrace).unwrap()
}

fn admissible2(movement: Movement2) -> Vec<HeuristicKind> {
    HeuristicKind::ALL.into_iter().filter(|k| k.is_admissible2(movement)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn grid2_dijkstra_matches_independent_oracle(c in case2()) {
        let mut state = SearchState::new();
        let (path, stats) = run2(&c, Algorithm::Dijkstra, HeuristicKind::Zero, &mut state);
        let expected = oracle2(&c.grid, c.movement, c.start, &c.goals);
        prop_assert_eq!(path.is_some(), expected.is_some());
        if let (Some(p), Some(e)) = (&path, expected) {
            prop_assert!((p.cost - e).abs() <= 1e-6, "dijkstra {} vs oracle {}", p.cost, e);
            prop_assert_eq!(stats.path_nodes, p.len());
        }
    }

    #[test]
    fn grid2_every_algorithm_agrees_with_dijkstra(c in case2()) {
        let mut state = SearchState::new();
        let (best, _) = run2(&c, Algorithm::Dijkstra, HeuristicKind::Zero, &mut state);
        for algorithm in Algorithm::ALL {
            let kinds = if algorithm.uses_heuristic() { admissible2(c.movement) } else { vec![HeuristicKind::Auto] };
            for kind in kinds {
                let (path, stats) = run2(&c, algorithm, kind, &mut state);
                // No path exactly when Dijkstra finds none, for every algorithm.
                prop_assert_eq!(path.is_some(), best.is_some(), "{} / {}", algorithm, kind);
                let (Some(p), Some(b)) = (&path, &best) else { continue };
                check_path2(&c.grid, c.movement, c.start, &c.goals, p)?;
                prop_assert_eq!(stats.path_nodes, p.len());
                prop_assert!(stats.expanded <= stats.generated);
                prop_assert!(b.cost <= p.cost + 1e-9, "{} / {} beat Dijkstra: {} < {}", algorithm, kind, p.cost, b.cost);
                if algorithm.is_optimal() {
                    prop_assert!(close(p.cost, b.cost), "{} / {}: {} != {}", algorithm, kind, p.cost, b.cost);
                }
                if algorithm == Algorithm::WeightedAstar {
                    prop_assert!(p.cost <= c.weight * b.cost + 1e-9, "w={}: {} > w·{}", c.weight, p.cost, b.cost);
                }
            }
        }
    }

    #[test]
    fn grid2_bfs_hops_equal_dijkstra_on_unit_four_connected(c in case2()) {
        let mut grid = c.grid.clone();
        grid.clear_costs();
        let c = Case2 { grid, movement: Movement2::FOUR, ..c };
        let mut state = SearchState::new();
        let (bfs, _) = run2(&c, Algorithm::Bfs, HeuristicKind::Auto, &mut state);
        let (dij, _) = run2(&c, Algorithm::Dijkstra, HeuristicKind::Auto, &mut state);
        prop_assert_eq!(bfs.is_some(), dij.is_some());
        if let (Some(b), Some(d)) = (bfs, dij) {
            prop_assert_eq!((b.len() - 1) as f64, d.cost);
            prop_assert_eq!(b.cost, d.cost);
        }
    }

    #[test]
    fn grid2_several_goals_reach_the_nearest(c in case2()) {
        let mut state = SearchState::new();
        let (all, _) = run2(&c, Algorithm::Astar, HeuristicKind::Auto, &mut state);
        let nearest = c.goals.iter().filter_map(|&g| {
            let single = Case2 { goals: vec![g], ..c.clone() };
            run2(&single, Algorithm::Dijkstra, HeuristicKind::Zero, &mut state).0.map(|p| p.cost)
        }).min_by(f64::total_cmp);
        prop_assert_eq!(all.as_ref().map(|p| p.cost).is_some(), nearest.is_some());
        if let (Some(p), Some(n)) = (all, nearest) {
            prop_assert!(close(p.cost, n), "{} != {}", p.cost, n);
        }
    }

    #[test]
    fn grid2_recorded_trace_matches_stats(c in case2()) {
        let mut state = SearchState::new();
        for algorithm in Algorithm::ALL {
            let mut trace = RecordTrace::default();
            let (_, stats) = search_grid2(&c.grid, c.movement, c.start, &c.goals, algorithm,
                &GridSearchParams::default(), &mut state, &mut trace).unwrap();
            prop_assert_eq!(trace.expanded.len(), stats.expanded, "{}", algorithm);
            prop_assert_eq!(trace.generated.len(), stats.generated, "{}", algorithm);
            // Same result with and without the observer.
            let (_, quiet) = search_grid2(&c.grid, c.movement, c.start, &c.goals, algorithm,
                &GridSearchParams::default(), &mut state, &mut NoTrace).unwrap();
            prop_assert_eq!(quiet, stats);
        }
    }
}

// ---------------------------------------------------------------------------------------
// 3D

#[derive(Debug, Clone)]
struct Case3 {
    grid: Grid3,
    movement: Movement3,
    start: Cell3,
    goals: Vec<Cell3>,
}

fn movement3() -> impl Strategy<Value = Movement3> {
    (0usize..3, any::<bool>()).prop_map(|(k, cut)| {
        let m = [Movement3::SIX, Movement3::EIGHTEEN, Movement3::TWENTY_SIX][k];
        Movement3 { corner_cutting: cut, ..m }
    })
}

prop_compose! {
    fn case3()(dx in 1u32..=6, dy in 1u32..=6, dz in 1u32..=6, density in 0.0f64..0.5, with_costs in any::<bool>(),
               movement in movement3(), n_goals in 1usize..=2)
              (bits in proptest::collection::vec(0.0f64..1.0, (dx * dy * dz) as usize),
               costs in proptest::collection::vec(1u8..=5, (dx * dy * dz) as usize),
               picks in proptest::collection::vec((0..dx, 0..dy, 0..dz), n_goals + 1),
               dims in Just([dx, dy, dz]), density in Just(density), with_costs in Just(with_costs),
               movement in Just(movement)) -> Case3 {
        let mut grid = Grid3::new(dims[0], dims[1], dims[2]).unwrap();
        for (i, &b) in bits.iter().enumerate() {
            grid.set_blocked_index(i, b < density);
            if with_costs {
                grid.set_cost(grid.cell(i), costs[i]).unwrap();
            }
        }
        let cells: Vec<Cell3> = picks.iter().map(|&(x, y, z)| Cell3::new(x, y, z)).collect();
        for &c in &cells {
            grid.set_blocked(c, false);
        }
        Case3 { grid, movement, start: cells[0], goals: cells[1..].to_vec() }
    }
}

fn step_len3(dx: i32, dy: i32, dz: i32) -> f64 {
    match (dx != 0) as u8 + (dy != 0) as u8 + (dz != 0) as u8 {
        1 => 1.0,
        2 => std::f64::consts::SQRT_2,
        _ => pp_grid::SQRT_3,
    }
}

fn oracle3(grid: &Grid3, movement: Movement3, start: Cell3, goals: &[Cell3]) -> Option<f64> {
    let succ = |c: &Cell3| {
        let mut out = Vec::new();
        for dz in -1..=1i32 {
            for dy in -1..=1i32 {
                for dx in -1..=1i32 {
                    if grid.can_step(*c, dx, dy, dz, movement) {
                        let t =
                            Cell3::new((c.x as i32 + dx) as u32, (c.y as i32 + dy) as u32, (c.z as i32 + dz) as u32);
                        let cost = step_len3(dx, dy, dz) * f64::from(grid.cost(t));
                        out.push((t, (cost * SCALE).round() as u64));
                    }
                }
            }
        }
        out
    };
    pathfinding::prelude::dijkstra(&start, succ, |c| goals.contains(c)).map(|(_, c)| c as f64 / SCALE)
}

fn check_path3(c: &Case3, path: &NodePath) -> Result<(), TestCaseError> {
    let cells: Vec<Cell3> = path.nodes.iter().map(|&n| c.grid.cell(n)).collect();
    prop_assert_eq!(cells.first(), Some(&c.start));
    prop_assert!(c.goals.contains(cells.last().unwrap()));
    let mut cost = 0.0;
    for pair in cells.windows(2) {
        let (dx, dy, dz) = (
            pair[1].x as i32 - pair[0].x as i32,
            pair[1].y as i32 - pair[0].y as i32,
            pair[1].z as i32 - pair[0].z as i32,
        );
        prop_assert!(dx.abs() <= 1 && dy.abs() <= 1 && dz.abs() <= 1, "non-contiguous step {:?}", pair);
        prop_assert!(c.grid.can_step(pair[0], dx, dy, dz, c.movement), "illegal step {:?}", pair);
        cost += step_len3(dx, dy, dz) * f64::from(c.grid.cost(pair[1]));
    }
    prop_assert!(close(cost, path.cost), "recomputed {} != reported {}", cost, path.cost);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn grid3_every_algorithm_agrees_with_dijkstra_and_oracle(c in case3()) {
        let mut state = SearchState::new();
        let params = |heuristic| GridSearchParams { heuristic, weight: 2.0 };
        let run = |a, k, s: &mut SearchState| {
            search_grid3(&c.grid, c.movement, c.start, &c.goals, a, &params(k), s, &mut NoTrace).unwrap()
        };
        let (best, _) = run(Algorithm::Dijkstra, HeuristicKind::Zero, &mut state);
        let expected = oracle3(&c.grid, c.movement, c.start, &c.goals);
        prop_assert_eq!(best.is_some(), expected.is_some());
        if let (Some(b), Some(e)) = (&best, expected) {
            prop_assert!((b.cost - e).abs() <= 1e-6, "dijkstra {} vs oracle {}", b.cost, e);
        }
        for algorithm in Algorithm::ALL {
            let kinds: Vec<_> = if algorithm.uses_heuristic() {
                HeuristicKind::ALL.into_iter().filter(|k| k.is_admissible3(c.movement)).collect()
            } else {
                vec![HeuristicKind::Auto]
            };
            for kind in kinds {
                let (path, stats) = run(algorithm, kind, &mut state);
                prop_assert_eq!(path.is_some(), best.is_some(), "{} / {}", algorithm, kind);
                let (Some(p), Some(b)) = (&path, &best) else { continue };
                check_path3(&c, p)?;
                prop_assert_eq!(stats.path_nodes, p.len());
                if algorithm.is_optimal() {
                    prop_assert!(close(p.cost, b.cost), "{} / {}: {} != {}", algorithm, kind, p.cost, b.cost);
                }
                if algorithm == Algorithm::WeightedAstar {
                    prop_assert!(p.cost <= 2.0 * b.cost + 1e-9);
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// User-defined graphs

prop_compose! {
    fn random_graph()(n in 1usize..=30)
                     (edges in proptest::collection::vec((0..n, 0..n, 0.0f64..10.0), 0..=(4 * n)),
                      start in 0..n, goal in 0..n, n in Just(n)) -> (usize, Vec<(usize, usize, f64)>, usize, usize) {
        (n, edges, start, goal)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn adjacency_graph_dijkstra_and_bidirectional_match_oracle((n, edges, start, goal) in random_graph()) {
        use pp_graph_search::{AdjacencyGraph, bidirectional_astar, dijkstra, astar};
        let graph = AdjacencyGraph::from_edges(n, &edges).unwrap();
        let mut state = SearchState::new();
        let (path, _) = dijkstra(&graph, start, &goal, &mut state, &mut NoTrace);
        let succ = |&u: &usize| edges.iter().filter(move |e| e.0 == u).map(|e| (e.1, (e.2 * SCALE).round() as u64)).collect::<Vec<_>>();
        let expected = pathfinding::prelude::dijkstra(&start, succ, |&v| v == goal).map(|(_, c)| c as f64 / SCALE);
        prop_assert_eq!(path.is_some(), expected.is_some());
        let zero = |_: usize| 0.0;
        let (bi, _) = bidirectional_astar(&graph, start, &[goal], &zero, &zero, &mut state, &mut NoTrace);
        let (a, _) = astar(&graph, start, &goal, &zero, &mut state, &mut NoTrace);
        prop_assert_eq!(bi.is_some(), expected.is_some());
        if let (Some(p), Some(e), Some(b), Some(a)) = (path, expected, bi, a) {
            prop_assert!((p.cost - e).abs() <= 1e-6, "{} vs {}", p.cost, e);
            prop_assert!(close(b.cost, p.cost), "bidirectional {} vs {}", b.cost, p.cost);
            prop_assert!(close(a.cost, p.cost));
            // Every consecutive pair is an edge, and the costs add up.
            let mut sum = 0.0;
            for w in b.nodes.windows(2) {
                let c = edges.iter().filter(|e| e.0 == w[0] && e.1 == w[1]).map(|e| e.2).fold(f64::INFINITY, f64::min);
                prop_assert!(c.is_finite(), "{:?} is not an edge", w);
                sum += c;
            }
            prop_assert!(close(sum, b.cost));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// GridGraph2's own successor loop lists exactly pp-grid's neighbours, in the same order
    /// and with the same costs; predecessors are the reversed edges.
    #[test]
    fn grid_graph2_successors_equal_pp_grid_neighbours(c in case2()) {
        use pp_graph_search::{Graph, GridGraph2, ReverseGraph};
        let g = GridGraph2::new(&c.grid, c.movement);
        let mut forward = Vec::new();
        for u in 0..c.grid.n_cells() {
            if c.grid.is_blocked_index(u) {
                continue;
            }
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            g.for_each_successor(u, |v, w| ours.push((v, w)));
            c.grid.for_each_neighbor(u, c.movement, |v, w| theirs.push((v, w)));
            prop_assert_eq!(&ours, &theirs);
            forward.extend(ours.into_iter().map(|(v, w)| (u, v, w)));
        }
        let mut backward = Vec::new();
        for v in 0..c.grid.n_cells() {
            if !c.grid.is_blocked_index(v) {
                g.for_each_predecessor(v, |u, w| backward.push((u, v, w)));
            }
        }
        let key = |e: &(usize, usize, f64)| (e.0, e.1);
        forward.sort_by_key(key);
        backward.sort_by_key(key);
        prop_assert_eq!(forward, backward);
    }
}
