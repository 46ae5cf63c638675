//! NBS against Dijkstra on random grids, its path checked step by step, and its expansion
//! guarantee in the form that is provable (see the docs of `nbs`):
//!
//! ```text
//! expansions while C < C*  ≤ 2 · |{u : d(start, u) + h(u) < C*}|   (A*'s necessary set)
//! all expansions           ≤ 2 · |{u : d(start, u) + h(u) ≤ C*}|   (A*'s set with every tie)
//! ```
//! with `d` from a full Dijkstra written here (not the crate's).
//!
//! Case count: `PROPTEST_CASES` when set, else 64.

use pp_graph_search::nbs::NbsTies;
use pp_graph_search::{
    Algorithm, Graph, GridGraph2, GridHeuristic, GridSearchParams, Manhattan, NbsState, NoTrace, NodeHeuristic,
    NodePath, Octile, SearchState, nbs, search_grid2,
};
use pp_grid::{Cell2, Connectivity2, Grid2, Movement2};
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
    start: Cell2,
    goals: Vec<Cell2>,
}

prop_compose! {
    fn case()(w in 1u32..=24, h in 1u32..=24, density in 0.0f64..0.45, with_costs in any::<bool>(),
              movement in prop_oneof![Just(Movement2::FOUR), Just(Movement2::EIGHT), Just(Movement2::EIGHT_CUTTING)],
              n_goals in 1usize..=3)
             (bits in proptest::collection::vec(0.0f64..1.0, (w * h) as usize),
              costs in proptest::collection::vec(1u8..=9, (w * h) as usize),
              picks in proptest::collection::vec((0..w, 0..h), n_goals + 1),
              w in Just(w), h in Just(h), density in Just(density), with_costs in Just(with_costs),
              movement in Just(movement)) -> Case {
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
        Case { grid, movement, start: cells[0], goals: cells[1..].to_vec() }
    }
}

/// Distances from `from` to every node (∞ where unreachable): a plain Dijkstra on a binary
/// heap, costs in fixed point (1e9 per unit) so that equal sums compare equal.
fn distances(g: &GridGraph2, from: usize) -> Vec<f64> {
    const SCALE: f64 = 1e9;
    let mut d = vec![u64::MAX; g.n_nodes()];
    let mut heap = BinaryHeap::new();
    d[from] = 0;
    heap.push(Reverse((0u64, from)));
    while let Some(Reverse((du, u))) = heap.pop() {
        if du > d[u] {
            continue;
        }
        g.for_each_successor(u, |v, c| {
            let dv = du + (c * SCALE).round() as u64;
            if dv < d[v] {
                d[v] = dv;
                heap.push(Reverse((dv, v)));
            }
        });
    }
    d.iter().map(|&x| if x == u64::MAX { f64::INFINITY } else { x as f64 / SCALE }).collect()
}

/// Every step legal, start and end right, cost recomputed from the cells.
fn check_path(c: &Case, path: &NodePath) -> Result<(), TestCaseError> {
    let cells: Vec<Cell2> = path.nodes.iter().map(|&n| c.grid.cell(n)).collect();
    prop_assert_eq!(cells.first(), Some(&c.start));
    prop_assert!(c.goals.contains(cells.last().unwrap()));
    let mut cost = 0.0;
    for w in cells.windows(2) {
        let (dx, dy) = (w[1].x as i32 - w[0].x as i32, w[1].y as i32 - w[0].y as i32);
        prop_assert!(dx.abs() <= 1 && dy.abs() <= 1, "non-contiguous step {:?}", w);
        prop_assert!(c.grid.can_step(w[0], dx, dy, c.movement), "illegal step {:?}", w);
        let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
        cost += len * f64::from(c.grid.cost(w[1]));
    }
    prop_assert!(close(cost, path.cost), "recomputed {} != reported {}", cost, path.cost);
    Ok(())
}

/// Runs NBS with the movement's default heuristic; checks cost, path and both bounds.
fn check_case(c: &Case, state: &mut NbsState) -> Result<(), TestCaseError> {
    let g = GridGraph2::new(&c.grid, c.movement);
    let start = c.grid.index(c.start);
    let goals: Vec<usize> = c.goals.iter().map(|&t| c.grid.index(t)).collect();
    let four = c.movement.connectivity == Connectivity2::Four;
    let starts = [c.start];
    let (to_goal, to_start): (Box<dyn NodeHeuristic>, Box<dyn NodeHeuristic>) = if four {
        (Box::new(GridHeuristic::new(&g, Manhattan, &c.goals)), Box::new(GridHeuristic::new(&g, Manhattan, &starts)))
    } else {
        (Box::new(GridHeuristic::new(&g, Octile, &c.goals)), Box::new(GridHeuristic::new(&g, Octile, &starts)))
    };
    let (path, stats) = nbs(&g, start, &goals, to_goal.as_ref(), to_start.as_ref(), state, &mut NoTrace);
    let d = distances(&g, start);
    let best = goals.iter().map(|&t| d[t]).fold(f64::INFINITY, f64::min);
    prop_assert_eq!(path.is_some(), best.is_finite());
    let Some(path) = path else { return Ok(()) };
    prop_assert!(close(path.cost, best), "nbs {} vs dijkstra {}", path.cost, best);
    prop_assert_eq!(stats.path_nodes, path.len());
    check_path(c, &path)?;
    let eps = 1e-9 * (1.0 + best);
    let f = |u: usize| d[u] + to_goal.estimate(u);
    let necessary = (0..g.n_nodes()).filter(|&u| f(u) < best - eps / 2.0).count();
    let with_ties = (0..g.n_nodes()).filter(|&u| f(u) <= best + eps).count();
    let below = state.expansions_below(best - eps);
    prop_assert!(below <= 2 * necessary, "{} expansions below C* > 2 x {} necessary", below, necessary);
    prop_assert!(
        stats.expanded <= 2 * with_ties,
        "{} expansions > 2 x {} nodes with f <= C*",
        stats.expanded,
        with_ties
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Dijkstra's cost, a legal path, and the expansion bounds, under every tie rule; one state
    /// reused across cases of different sizes.
    #[test]
    fn nbs_is_optimal_and_within_twice_the_necessary_expansions(cs in proptest::collection::vec(case(), 1..4)) {
        for ties in [NbsTies::ForwardDive, NbsTies::Dive, NbsTies::LeastG] {
            let mut state = NbsState::with_ties(ties);
            for c in &cs {
                check_case(c, &mut state)?;
            }
        }
    }

    /// Through `search_grid2` (the `nbs` name): the same cost as Dijkstra's.
    #[test]
    fn nbs_by_name_matches_dijkstra(c in case()) {
        let mut state = SearchState::new();
        let params = GridSearchParams::default();
        let run = |a, state: &mut SearchState| {
            search_grid2(&c.grid, c.movement, c.start, &c.goals, a, &params, state, &mut NoTrace).unwrap().0
        };
        let want = run(Algorithm::Dijkstra, &mut state);
        let got = run(Algorithm::Nbs, &mut state);
        prop_assert_eq!(want.is_some(), got.is_some());
        if let (Some(w), Some(g)) = (want, got) {
            prop_assert!(close(w.cost, g.cost), "nbs {} vs dijkstra {}", g.cost, w.cost);
            check_path(&c, &g)?;
        }
    }
}

/// On an open octile map every cell between start and goal ties at f = C*: the tie rule
/// (A*'s order within a layer when it pairs) dives along the tied layer, so NBS expands no
/// more than A* there, where the paper's least-g choice expands about half the parallelogram.
#[test]
fn open_map_ties_do_not_flood() {
    let grid = Grid2::new(60, 40).unwrap();
    let (s, t) = (Cell2::new(2, 3), Cell2::new(57, 30));
    let mut state = SearchState::new();
    let params = GridSearchParams::default();
    let astar =
        search_grid2(&grid, Movement2::EIGHT, s, &[t], Algorithm::Astar, &params, &mut state, &mut NoTrace).unwrap().1;
    let (path, stats) =
        search_grid2(&grid, Movement2::EIGHT, s, &[t], Algorithm::Nbs, &params, &mut state, &mut NoTrace).unwrap();
    assert!(close(path.unwrap().cost, 28.0 + 27.0 * std::f64::consts::SQRT_2));
    eprintln!("open map: nbs {} expansions, astar {}", stats.expanded, astar.expanded);
    assert!(stats.expanded <= astar.expanded, "nbs {} > astar {}", stats.expanded, astar.expanded);
}

/// A goal walled off: no path, and both sides stop.
#[test]
fn unreachable_goal_returns_none() {
    let grid = Grid2::from_ascii("..#..\n..#..\n..#..\n").unwrap();
    let g = GridGraph2::new(&grid, Movement2::EIGHT);
    let (s, t) = (Cell2::new(0, 0), Cell2::new(4, 2));
    let to_goal = GridHeuristic::new(&g, Octile, std::slice::from_ref(&t));
    let to_start = GridHeuristic::new(&g, Octile, std::slice::from_ref(&s));
    let (path, stats) =
        nbs(&g, grid.index(s), &[grid.index(t)], &to_goal, &to_start, &mut NbsState::new(), &mut NoTrace);
    assert!(path.is_none());
    assert!(stats.expanded > 0 && stats.expanded <= 12);
}

/// Start equal to the goal: a one-node path of cost 0, nothing expanded.
#[test]
fn start_is_goal() {
    let grid = Grid2::new(3, 3).unwrap();
    let g = GridGraph2::new(&grid, Movement2::EIGHT);
    let s = Cell2::new(1, 1);
    let h = GridHeuristic::new(&g, Octile, std::slice::from_ref(&s));
    let (path, stats) = nbs(&g, grid.index(s), &[grid.index(s)], &h, &h, &mut NbsState::new(), &mut NoTrace);
    let path = path.unwrap();
    assert_eq!((path.cost, path.nodes.len(), stats.expanded), (0.0, 1, 0));
}
