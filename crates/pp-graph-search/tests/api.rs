//! Bad input is a typed error naming the value; state reuse across queries and graphs
//! gives the same answers as a fresh state.

use pp_graph_search::{
    AdjacencyGraph, Algorithm, GridSearchParams, HeuristicKind, NoTrace, SearchError, SearchState, dijkstra,
    search_grid2, search_grid3,
};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridError, Movement2, Movement3};

fn run(grid: &Grid2, start: Cell2, goals: &[Cell2], algorithm: Algorithm, weight: f64) -> Result<(), SearchError> {
    let params = GridSearchParams { weight, ..GridSearchParams::default() };
    search_grid2(grid, Movement2::EIGHT, start, goals, algorithm, &params, &mut SearchState::new(), &mut NoTrace)
        .map(|_| ())
}

#[test]
fn bad_grid_input_is_a_typed_error() {
    let grid = Grid2::from_ascii("..#\n...\n").unwrap();
    let ok = Cell2::new(0, 0);
    assert!(matches!(
        run(&grid, Cell2::new(3, 0), &[ok], Algorithm::Astar, 1.5),
        Err(SearchError::Grid(GridError::OutOfBounds { what: "start", .. }))
    ));
    assert!(matches!(
        run(&grid, ok, &[Cell2::new(1, 1), Cell2::new(2, 0)], Algorithm::Dijkstra, 1.5),
        Err(SearchError::Grid(GridError::Blocked { what: "goal", .. }))
    ));
    assert_eq!(run(&grid, ok, &[], Algorithm::Bfs, 1.5), Err(SearchError::NoGoal));
    let e = run(&grid, ok, &[Cell2::new(1, 1)], Algorithm::WeightedAstar, 0.5).unwrap_err();
    assert_eq!(e.to_string(), "parameter `weight` = 0.5 is invalid: a finite number >= 1");
    // The weight is only checked where it is used.
    assert_eq!(run(&grid, ok, &[Cell2::new(1, 1)], Algorithm::Astar, 0.5), Ok(()));
}

#[test]
fn bad_3d_input_is_a_typed_error() {
    let mut grid = Grid3::new(2, 2, 2).unwrap();
    grid.set_blocked(Cell3::new(1, 1, 1), true);
    let mut s = SearchState::new();
    let p = GridSearchParams::default();
    let r = search_grid3(
        &grid,
        Movement3::SIX,
        Cell3::new(0, 0, 0),
        &[Cell3::new(1, 1, 1)],
        Algorithm::Astar,
        &p,
        &mut s,
        &mut NoTrace,
    );
    assert!(matches!(r, Err(SearchError::Grid(GridError::Blocked { what: "goal", .. }))));
    let r = search_grid3(
        &grid,
        Movement3::SIX,
        Cell3::new(0, 0, 9),
        &[Cell3::new(1, 0, 0)],
        Algorithm::Astar,
        &p,
        &mut s,
        &mut NoTrace,
    );
    assert!(matches!(r, Err(SearchError::Grid(GridError::OutOfBounds { what: "start", .. }))));
}

#[test]
fn unknown_names_list_the_accepted_ones() {
    let e = "a*".parse::<Algorithm>().unwrap_err();
    let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.name()).collect();
    assert!(e.to_string().starts_with(&format!("unknown algorithm `a*`, expected one of: {}", names.join(", "))));
    for name in ["bfs", "dfs", "dijkstra", "astar", "weighted-astar", "bidirectional-astar", "greedy"] {
        assert!(names.contains(&name), "{name} missing");
    }
    for a in Algorithm::ALL {
        assert_eq!(a.name().parse::<Algorithm>(), Ok(a));
        assert_eq!(a.to_string(), a.name());
    }
    for k in HeuristicKind::ALL {
        assert_eq!(k.name().parse::<HeuristicKind>(), Ok(k));
    }
    assert!("octagonal".parse::<HeuristicKind>().is_err());
}

#[test]
fn bad_edges_are_typed_errors() {
    for cost in [-1.0, f64::NAN, f64::INFINITY] {
        let e = AdjacencyGraph::from_edges(2, &[(0, 1, cost)]).unwrap_err();
        assert!(matches!(e, SearchError::BadEdgeCost { from: 0, to: 1, .. }), "{e}");
    }
    let e = AdjacencyGraph::from_edges(2, &[(2, 1, 1.0)]).unwrap_err();
    assert_eq!(e.to_string(), "edge source node 2 is out of range for a graph of 2 nodes");
}

/// One state reused over grids of different sizes and many queries answers exactly as a
/// fresh state per query (the O(1) generation reset leaves nothing behind).
#[test]
fn reused_state_equals_fresh_state() {
    let big = Grid2::from_ascii("........\n.######.\n.#....#.\n.#.##.#.\n.#.#..#.\n.#.#.##.\n...#....\n").unwrap();
    let small = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
    let mut shared = SearchState::new();
    for round in 0..3 {
        for grid in [&big, &small, &big] {
            for algorithm in Algorithm::ALL {
                for (i, goal) in (0..grid.n_cells()).map(|i| grid.cell(i)).enumerate() {
                    if grid.is_blocked(goal) || (i + round) % 3 != 0 {
                        continue;
                    }
                    let p = GridSearchParams::default();
                    let start = Cell2::new(0, 0);
                    let a =
                        search_grid2(grid, Movement2::EIGHT, start, &[goal], algorithm, &p, &mut shared, &mut NoTrace);
                    let b = search_grid2(
                        grid,
                        Movement2::EIGHT,
                        start,
                        &[goal],
                        algorithm,
                        &p,
                        &mut SearchState::new(),
                        &mut NoTrace,
                    );
                    assert_eq!(a, b, "{algorithm} to {goal}");
                }
            }
        }
    }
}

#[test]
fn state_holds_sixteen_bytes_per_node() {
    assert_eq!(SearchState::BYTES_PER_NODE, 16);
    let g = AdjacencyGraph::from_edges(1000, &[(0, 999, 1.0)]).unwrap();
    let mut s = SearchState::new();
    let (p, _) = dijkstra(&g, 0, &999, &mut s, &mut NoTrace);
    assert_eq!(p.unwrap().nodes, vec![0, 999]);
    assert!(s.heap_bytes() < 1000 * 16 + 4096);
}
