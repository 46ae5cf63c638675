//! Many goals: Held-Karp against brute force, the heuristic round against Held-Karp, the
//! stitched path and pairwise costs against independent searches, nearest-goal against a
//! minimum over single-goal searches, and the bad-input errors.

use pp_graph_search::multi_goal::{
    CostMatrix, MultiGoalError, TourConfig, delivery_round_grid2, held_karp, heuristic_tour, nearest_goal_grid2,
    pairwise_costs,
};
use pp_graph_search::{GridGraph2, NoTrace, SearchError, SearchState, dijkstra};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
}

/// Every order, by Heap's algorithm: the oracle.
fn brute_force(m: &CostMatrix, ret: bool) -> f64 {
    let k = m.n_goals();
    let mut order: Vec<usize> = (0..k).collect();
    let mut best = m.route_cost(&order, ret);
    let mut c = vec![0usize; k];
    let mut i = 0;
    while i < k {
        if c[i] < i {
            if i % 2 == 0 {
                order.swap(0, i);
            } else {
                order.swap(c[i], i);
            }
            best = best.min(m.route_cost(&order, ret));
            c[i] += 1;
            i = 0;
        } else {
            c[i] = 0;
            i += 1;
        }
    }
    best
}

fn matrix_strategy() -> impl Strategy<Value = (CostMatrix, bool)> {
    (1usize..=8, any::<bool>(), any::<bool>()).prop_flat_map(|(k, symmetric, ret)| {
        let n = k + 1;
        (proptest::collection::vec((0.0f64..100.0, 0.0f64..100.0), n), proptest::collection::vec(0.0f64..50.0, n * n))
            .prop_map(move |(pts, noise)| {
                let rows = (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| {
                                let (a, b) = (pts[i], pts[j]);
                                let e = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
                                if i == j || symmetric { e } else { e + noise[i * n + j] }
                            })
                            .collect()
                    })
                    .collect();
                (CostMatrix::from_rows(rows).unwrap(), ret)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Held-Karp is optimal: equal to the best of all k! orders (k ≤ 8), symmetric or not,
    /// with or without the return.
    #[test]
    fn held_karp_equals_brute_force((m, ret) in matrix_strategy()) {
        let (order, cost) = held_karp(&m, ret).unwrap().unwrap();
        let mut sorted = order.clone();
        sorted.sort_unstable();
        prop_assert_eq!(sorted, (0..m.n_goals()).collect::<Vec<_>>());
        prop_assert!((m.route_cost(&order, ret) - cost).abs() < 1e-9);
        let best = brute_force(&m, ret);
        prop_assert!((cost - best).abs() < 1e-9, "held-karp {} brute force {}", cost, best);
        // The heuristic is a valid order, never better than optimal.
        let (h_order, h_cost) = heuristic_tour(&m, ret, 1000).unwrap();
        prop_assert!((m.route_cost(&h_order, ret) - h_cost).abs() < 1e-9);
        prop_assert!(best - 1e-9 <= h_cost);
    }

    /// On grids: the matrix entries equal single-pair Dijkstra costs, the stitched path is
    /// contiguous, visits the goals in the reported order and costs what is reported.
    #[test]
    fn grid_round_is_consistent(
        w in 6u32..14, h in 6u32..14, density in 0.0f64..0.3,
        seed in any::<u64>(), k in 1usize..7, ret in any::<bool>(),
    ) {
        let (grid, start, goals) = random_instance(w, h, density, seed, k);
        let cfg = TourConfig { return_to_start: ret, ..TourConfig::default() };
        let g = GridGraph2::new(&grid, Movement2::EIGHT);
        let mut state = SearchState::new();
        let s = grid.index(start);
        let nodes: Vec<usize> = goals.iter().map(|&c| grid.index(c)).collect();
        let m = pairwise_costs(&g, s, &nodes, &mut state).unwrap();
        let entries: Vec<usize> = std::iter::once(s).chain(nodes.iter().copied()).collect();
        for (i, &a) in entries.iter().enumerate() {
            for (j, &b) in entries.iter().enumerate() {
                let (p, _) = dijkstra(&g, a, &b, &mut state, &mut NoTrace);
                let want = p.map_or(f64::INFINITY, |p| p.cost);
                prop_assert!(want == m.cost(i, j) || (want - m.cost(i, j)).abs() < 1e-9);
            }
        }
        let tour = delivery_round_grid2(&grid, Movement2::EIGHT, start, &goals, &cfg).unwrap();
        let reachable = (1..=k).all(|j| m.cost(0, j).is_finite()) && (!ret || (1..=k).all(|j| m.cost(j, 0).is_finite()));
        prop_assert_eq!(tour.is_some(), reachable);
        if let Some(t) = tour {
            prop_assert!(t.exact);
            let best = brute_force(&m, ret);
            prop_assert!((t.cost - best).abs() < 1e-9);
            let path = &t.path.nodes;
            prop_assert_eq!(path[0], s);
            let mut sum = 0.0;
            for wnd in path.windows(2) {
                let mut c = f64::INFINITY;
                pp_graph_search::Graph::for_each_successor(&g, wnd[0], |v, cost| if v == wnd[1] { c = cost });
                prop_assert!(c.is_finite(), "not contiguous at {:?}", wnd);
                sum += c;
            }
            prop_assert!((sum - t.cost).abs() < 1e-9);
            // Goals appear in the reported order.
            let mut from = 0;
            for &gi in &t.order {
                let pos = path[from..].iter().position(|&n| n == nodes[gi]);
                prop_assert!(pos.is_some());
                from += pos.unwrap_or(0);
            }
            if ret {
                prop_assert_eq!(path.last(), Some(&s));
            }
        }
    }

    /// The nearest goal of one search equals the minimum over single-goal searches.
    #[test]
    fn nearest_goal_is_the_minimum(w in 5u32..14, h in 5u32..14, density in 0.0f64..0.35, seed in any::<u64>(), k in 1usize..8) {
        let (grid, start, goals) = random_instance(w, h, density, seed, k);
        let g = GridGraph2::new(&grid, Movement2::EIGHT);
        let mut state = SearchState::new();
        let best = goals
            .iter()
            .filter_map(|&c| dijkstra(&g, grid.index(start), &grid.index(c), &mut state, &mut NoTrace).0.map(|p| p.cost))
            .fold(f64::INFINITY, f64::min);
        let got = nearest_goal_grid2(&grid, Movement2::EIGHT, start, &goals).unwrap();
        match got {
            Some((which, path, _)) => {
                prop_assert!((path.cost - best).abs() < 1e-9);
                prop_assert_eq!(path.goal(), Some(grid.index(goals[which])));
            }
            None => prop_assert!(best.is_infinite()),
        }
    }
}

/// A random grid with a free start and `k` distinct free goals.
fn random_instance(w: u32, h: u32, density: f64, seed: u64, k: usize) -> (Grid2, Cell2, Vec<Cell2>) {
    let mut x = seed | 1;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut grid = Grid2::new(w, h).unwrap();
    for i in 0..grid.n_cells() {
        if ((next() % 1000) as f64) < density * 1000.0 {
            grid.set_blocked_index(i, true);
        }
    }
    let mut cells: Vec<usize> = (0..grid.n_cells()).collect();
    for i in (1..cells.len()).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        cells.swap(i, j);
    }
    let picked: Vec<Cell2> = cells[..=k].iter().map(|&i| grid.cell(i)).collect();
    for &c in &picked {
        grid.set_blocked(c, false);
    }
    (grid, picked[0], picked[1..].to_vec())
}

/// The heuristic round against Held-Karp on 200 fixed random grid instances with 8 to 12
/// goals, with and without return: asserts the bound we measured (worst 1.0446, mean
/// 1.0003 when written; asserted: worst ≤ 1.05) and prints the mean.
#[test]
fn heuristic_round_is_close_to_held_karp() {
    let (mut worst, mut sum, mut n) = (1.0f64, 0.0, 0);
    for seed in 0..200u64 {
        let k = 8 + (seed % 5) as usize;
        let (grid, start, goals) = random_instance(40, 40, 0.25, seed * 7919 + 1, k);
        let g = GridGraph2::new(&grid, Movement2::EIGHT);
        let s = grid.index(start);
        let nodes: Vec<usize> = goals.iter().map(|&c| grid.index(c)).collect();
        let m = pairwise_costs(&g, s, &nodes, &mut SearchState::new()).unwrap();
        for ret in [false, true] {
            let Some((_, exact)) = held_karp(&m, ret).unwrap() else { continue };
            let (_, heur) = heuristic_tour(&m, ret, 1000).unwrap();
            let ratio = heur / exact;
            assert!(1.0 - 1e-9 <= ratio);
            worst = worst.max(ratio);
            sum += ratio;
            n += 1;
        }
    }
    let mean = sum / f64::from(n);
    eprintln!("heuristic / Held-Karp over {n} rounds: mean {mean:.5}, worst {worst:.5}");
    assert!(100 <= n);
    assert!(worst <= 1.05, "worst ratio {worst}");
}

#[test]
fn bad_goal_lists_are_typed_errors() {
    let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
    let cfg = TourConfig::default();
    let s = Cell2::new(0, 0);
    let dup =
        delivery_round_grid2(&grid, Movement2::EIGHT, s, &[Cell2::new(3, 0), Cell2::new(2, 2), Cell2::new(3, 0)], &cfg);
    assert_eq!(dup.unwrap_err(), MultiGoalError::DuplicateGoal { first: 0, second: 2, node: 3 });
    let blocked = delivery_round_grid2(&grid, Movement2::EIGHT, s, &[Cell2::new(1, 1)], &cfg);
    assert_eq!(blocked.unwrap_err(), MultiGoalError::Grid(GridError::Blocked { what: "goal", cell: vec![1, 1] }));
    let outside = delivery_round_grid2(&grid, Movement2::EIGHT, s, &[Cell2::new(9, 1)], &cfg);
    assert!(matches!(outside, Err(MultiGoalError::Grid(GridError::OutOfBounds { what: "goal", .. }))));
    let empty = delivery_round_grid2(&grid, Movement2::EIGHT, s, &[], &cfg);
    assert_eq!(empty.unwrap_err(), MultiGoalError::Search(SearchError::NoGoal));
    let too_exact = TourConfig { exact_max_goals: 17, ..cfg };
    assert!(matches!(
        delivery_round_grid2(&grid, Movement2::EIGHT, s, &[Cell2::new(3, 0)], &too_exact),
        Err(MultiGoalError::TooManyGoals { goals: 17, limit: 16 })
    ));
    let big = CostMatrix::from_rows(vec![vec![0.0; 18]; 18]).unwrap();
    assert!(matches!(held_karp(&big, false), Err(MultiGoalError::TooManyGoals { goals: 17, .. })));
    assert!(CostMatrix::from_rows(vec![vec![0.0, -1.0], vec![0.0, 0.0]]).is_err());
}

/// Beyond the exact limit the heuristic runs; on a line of goals it finds the obvious order.
#[test]
fn many_goals_use_the_heuristic() {
    let grid = Grid2::new(60, 3).unwrap();
    let goals: Vec<Cell2> = (0..30).map(|i| Cell2::new(59 - 2 * i, 1)).collect();
    let t = delivery_round_grid2(&grid, Movement2::EIGHT, Cell2::new(0, 1), &goals, &TourConfig::default())
        .unwrap()
        .unwrap();
    assert!(!t.exact);
    assert_eq!(t.cost, 59.0);
    assert_eq!(t.order, (0..30).rev().collect::<Vec<_>>());
}
