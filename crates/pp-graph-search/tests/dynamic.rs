//! Incremental planners against a fresh search: after every random batch of changes (block,
//! free, new cost) and robot moves, D*, D* Lite and LPA* return a path whose cost equals a
//! fresh Dijkstra / A* on the changed map, and no path exactly when it finds none.

use pp_graph_search::dynamic::{
    CellChange, DStar, DStarLite, DynamicError, DynamicGraph, DynamicGrid2, DynamicGrid3, LpaStar,
};
use pp_graph_search::{GridGraph2, GridGraph3, GridHeuristic, NoTrace, NodePath, Octile, SearchState, astar, dijkstra};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridError, Movement2, Movement3};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
}

/// A random grid, its movement model, start, goal and a list of change batches.
#[derive(Debug, Clone)]
struct Scenario2 {
    grid: Grid2,
    movement: Movement2,
    start: Cell2,
    goal: Cell2,
    batches: Vec<Vec<(Cell2, CellChange)>>,
    moves: Vec<bool>,
}

fn change_strategy() -> impl Strategy<Value = CellChange> {
    prop_oneof![
        4 => Just(CellChange::Block),
        3 => Just(CellChange::Free),
        2 => (1u8..=5).prop_map(CellChange::Cost),
    ]
}

fn scenario2() -> impl Strategy<Value = Scenario2> {
    (3u32..10, 3u32..10, 0usize..3, any::<bool>()).prop_flat_map(|(w, h, m, costs)| {
        let n = (w * h) as usize;
        (
            proptest::collection::vec(0u8..10, n),
            0..n,
            0..n,
            proptest::collection::vec(proptest::collection::vec((0..n, change_strategy()), 1..6), 1..7),
            proptest::collection::vec(any::<bool>(), 7),
        )
            .prop_map(move |(cells, s, g, batches, moves)| {
                let mut grid = Grid2::new(w, h).unwrap();
                for (i, &v) in cells.iter().enumerate() {
                    let c = grid.cell(i);
                    if v < 3 {
                        grid.set_blocked(c, true);
                    } else if costs && v < 6 {
                        grid.set_cost(c, v).unwrap();
                    }
                }
                let (start, goal) = (grid.cell(s), grid.cell(g));
                grid.set_blocked(start, false);
                grid.set_blocked(goal, false);
                let movement = [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING][m];
                let batches = batches
                    .into_iter()
                    .map(|b| {
                        b.into_iter()
                            .map(|(i, ch)| (grid.cell(i), ch))
                            .filter(|&(c, _)| c != start && c != goal)
                            .collect()
                    })
                    .collect();
                Scenario2 { grid, movement, start, goal, batches, moves }
            })
    })
}

/// Checks that a path is contiguous under the graph's edges and its cost is their sum.
fn check_path<G: DynamicGraph>(graph: &G, path: &NodePath, start: usize, goal: usize) {
    assert_eq!(path.nodes.first(), Some(&start));
    assert_eq!(path.nodes.last(), Some(&goal));
    let sum: f64 = path.nodes.windows(2).map(|w| graph.edge_cost(w[0], w[1])).sum();
    assert!(sum.is_finite(), "path uses a missing edge: {:?}", path.nodes);
    assert!((sum - path.cost).abs() < 1e-9, "path cost {} but edges sum to {sum}", path.cost);
}

fn same_cost(what: &str, got: &Option<NodePath>, want: &Option<NodePath>) {
    match (got, want) {
        (Some(a), Some(b)) => assert!((a.cost - b.cost).abs() < 1e-9, "{what}: cost {} but optimal {}", a.cost, b.cost),
        (None, None) => {}
        _ => panic!("{what}: found {:?}, oracle {:?}", got.as_ref().map(|p| p.cost), want.as_ref().map(|p| p.cost)),
    }
}

fn run2(s: &Scenario2) {
    let mk = || DynamicGrid2::new(s.grid.clone(), s.movement, Octile).unwrap();
    let mut lite = DStarLite::new(mk(), s.start, s.goal).unwrap();
    let mut dstar = DStar::new(mk(), s.start, s.goal).unwrap();
    let mut lpa = LpaStar::new(mk(), s.start, s.goal).unwrap();
    let mut state = SearchState::new();
    let mut start = s.start;
    for (round, batch) in std::iter::once(&Vec::new()).chain(&s.batches).enumerate() {
        // The robot's cell is never reported blocked (it stands there).
        let batch: Vec<_> = batch.iter().copied().filter(|&(c, _)| c != start).collect();
        lite.update_cells(&batch).unwrap();
        dstar.update_cells(&batch).unwrap();
        lpa.update_cells(&batch).unwrap();
        let grid = lite.graph().grid().clone();
        assert_eq!(&grid, dstar.graph().grid());
        assert_eq!(&grid, lpa.graph().grid());
        let g = GridGraph2::new(&grid, s.movement);
        let (si, gi) = (grid.index(start), grid.index(s.goal));
        let (want, _) = dijkstra(&g, si, &gi, &mut state, &mut NoTrace);
        let targets = [s.goal];
        let (want_astar, _) = astar(&g, si, &gi, &GridHeuristic::new(&g, Octile, &targets), &mut state, &mut NoTrace);
        same_cost("astar vs dijkstra", &want_astar, &want);
        for (name, (got, _)) in
            [("D*", dstar.compute_path()), ("LPA*", lpa.compute_path()), ("D* Lite", lite.compute_path())]
        {
            if let Some(p) = &got {
                check_path(lite.graph(), p, si, gi);
            }
            same_cost(&format!("{name} round {round}"), &got, &want);
        }
        // Sometimes the robot takes the first step of the optimal path.
        if s.moves.get(round).copied().unwrap_or(false)
            && let Some(p) = &want
            && 1 < p.nodes.len()
        {
            start = grid.cell(p.nodes[1]);
            lite.set_start(start).unwrap();
            dstar.set_start(start).unwrap();
            lpa.set_start(start).unwrap();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn incremental_2d_equals_fresh_search(s in scenario2()) {
        run2(&s);
    }

    #[test]
    fn incremental_3d_equals_fresh_search(
        dims in (2u32..5, 2u32..5, 2u32..4),
        m in 0usize..3,
        seed_cells in proptest::collection::vec(0u8..10, 64),
        batches in proptest::collection::vec(proptest::collection::vec((0usize..64, change_strategy()), 1..5), 1..5),
    ) {
        let (x, y, z) = dims;
        let mut grid = Grid3::new(x, y, z).unwrap();
        let n = grid.n_cells();
        for (i, &v) in seed_cells.iter().enumerate().take(n) {
            if v < 3 {
                grid.set_blocked_index(i, true);
            } else if v < 5 {
                grid.set_cost(grid.cell(i), v).unwrap();
            }
        }
        let (start, goal) = (grid.cell(0), grid.cell(n - 1));
        grid.set_blocked(start, false);
        grid.set_blocked(goal, false);
        let movement = [Movement3::SIX, Movement3::EIGHTEEN, Movement3::TWENTY_SIX][m];
        let mk = || DynamicGrid3::new(grid.clone(), movement, Octile).unwrap();
        let mut lite = DStarLite::new(mk(), start, goal).unwrap();
        let mut dstar = DStar::new(mk(), start, goal).unwrap();
        let mut lpa = LpaStar::new(mk(), start, goal).unwrap();
        let mut state = SearchState::new();
        for batch in std::iter::once(Vec::new()).chain(batches) {
            let batch: Vec<(Cell3, CellChange)> = batch
                .into_iter()
                .map(|(i, c)| (grid.cell(i % n), c))
                .filter(|&(c, _)| c != start && c != goal)
                .collect();
            lite.update_cells(&batch).unwrap();
            dstar.update_cells(&batch).unwrap();
            lpa.update_cells(&batch).unwrap();
            let grid_now = lite.graph().grid().clone();
            let g = GridGraph3::new(&grid_now, movement);
            let (want, _) = dijkstra(&g, 0, &(n - 1), &mut state, &mut NoTrace);
            for (name, (got, _)) in [("D*", dstar.compute_path()), ("LPA*", lpa.compute_path()), ("D* Lite", lite.compute_path())] {
                if let Some(p) = &got {
                    check_path(lite.graph(), p, 0, n - 1);
                }
                same_cost(name, &got, &want);
            }
        }
    }
}

#[test]
fn change_outside_the_map_is_a_typed_error_and_applies_nothing() {
    let grid = Grid2::new(4, 4).unwrap();
    let g = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
    let mut p = DStarLite::new(g, Cell2::new(0, 0), Cell2::new(3, 3)).unwrap();
    let e =
        p.update_cells(&[(Cell2::new(1, 1), CellChange::Block), (Cell2::new(4, 0), CellChange::Block)]).unwrap_err();
    assert_eq!(
        e,
        DynamicError::Grid(GridError::OutOfBounds { what: "changed cell", cell: vec![4, 0], dims: vec![4, 4] })
    );
    assert_eq!(p.graph().grid().n_blocked(), 0, "a refused batch must apply nothing");
    let e = p.update_cells(&[(Cell2::new(1, 1), CellChange::Cost(0))]).unwrap_err();
    assert_eq!(e, DynamicError::Grid(GridError::BadCost { cost: 0.0 }));
    let e = DStar::new(
        DynamicGrid2::new(Grid2::new(2, 2).unwrap(), Movement2::FOUR, Octile).unwrap(),
        Cell2::new(0, 0),
        Cell2::new(0, 2),
    )
    .unwrap_err();
    assert!(matches!(e, DynamicError::Grid(GridError::OutOfBounds { what: "goal", .. })));
    let g3 = DynamicGrid3::new(Grid3::new(2, 2, 2).unwrap(), Movement3::SIX, Octile).unwrap();
    let mut p3 = LpaStar::new(g3, Cell3::new(0, 0, 0), Cell3::new(1, 1, 1)).unwrap();
    assert!(matches!(
        p3.update_cells(&[(Cell3::new(0, 0, 2), CellChange::Free)]),
        Err(DynamicError::Grid(GridError::OutOfBounds { .. }))
    ));
}

/// Blocking a cell without corner cutting removes the diagonal between two of its
/// neighbours: the planners must see that edge change although neither endpoint changed.
#[test]
fn blocking_a_cell_removes_diagonals_between_its_neighbours() {
    let grid = Grid2::from_ascii("..\n..\n").unwrap();
    for flavour in 0..3 {
        let g = DynamicGrid2::new(grid.clone(), Movement2::EIGHT, Octile).unwrap();
        let (s, t) = (Cell2::new(0, 0), Cell2::new(1, 1));
        let changes = [(Cell2::new(1, 0), CellChange::Block)];
        let (before, after) = match flavour {
            0 => {
                let mut p = DStarLite::new(g, s, t).unwrap();
                let a = p.compute_path().0.unwrap().cost;
                p.update_cells(&changes).unwrap();
                (a, p.compute_path().0.unwrap().cost)
            }
            1 => {
                let mut p = DStar::new(g, s, t).unwrap();
                let a = p.compute_path().0.unwrap().cost;
                p.update_cells(&changes).unwrap();
                (a, p.compute_path().0.unwrap().cost)
            }
            _ => {
                let mut p = LpaStar::new(g, s, t).unwrap();
                let a = p.compute_path().0.unwrap().cost;
                p.update_cells(&changes).unwrap();
                (a, p.compute_path().0.unwrap().cost)
            }
        };
        assert!((before - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(after, 2.0, "planner {flavour} still cuts the corner");
    }
}

/// The point of incremental search: repairing after a small change expands far fewer
/// nodes than the first search (fixed case, counts not times).
#[test]
fn repair_expands_fewer_nodes_than_the_first_search() {
    let mut grid = Grid2::new(60, 60).unwrap();
    for y in 5..55 {
        grid.set_blocked(Cell2::new(30, y), true);
    }
    let g = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
    let mut p = DStarLite::new(g, Cell2::new(2, 30), Cell2::new(57, 30)).unwrap();
    let (_, first) = p.compute_path();
    p.set_start(Cell2::new(3, 30)).unwrap();
    p.update_cells(&[(Cell2::new(45, 30), CellChange::Block)]).unwrap();
    let (path, repair) = p.compute_path();
    assert!(path.is_some());
    assert!(repair.expanded * 5 < first.expanded, "repair {} vs first {}", repair.expanded, first.expanded);
}

/// Regression (found by the proptest): 26-connected voxels, one voxel blocked after the
/// first search. D* Lite stopped with its overconsistent start on top of the queue while a
/// node of equal k1 in exact arithmetic sorted an ulp behind it, and returned a path through
/// that node's stale cost (7.83 instead of 7.73).
#[test]
fn regression_3d_block_after_first_search() {
    let seed = [0u8, 3, 0, 0, 5, 5, 3, 0, 3, 3, 5, 3, 0, 0, 0, 0, 3, 3, 0, 0, 3, 5, 3, 5];
    let mut grid = Grid3::new(4, 3, 3).unwrap();
    for i in 0..grid.n_cells() {
        let v = seed.get(i).copied().unwrap_or(0);
        if v < 3 {
            grid.set_blocked_index(i, true);
        } else if v < 5 {
            grid.set_cost(grid.cell(i), v).unwrap();
        }
    }
    let n = grid.n_cells();
    let (start, goal) = (grid.cell(0), grid.cell(n - 1));
    grid.set_blocked(start, false);
    grid.set_blocked(goal, false);
    let mk = || DynamicGrid3::new(grid.clone(), Movement3::TWENTY_SIX, Octile).unwrap();
    let mut lite = DStarLite::new(mk(), start, goal).unwrap();
    let mut dstar = DStar::new(mk(), start, goal).unwrap();
    let mut lpa = LpaStar::new(mk(), start, goal).unwrap();
    let _ = (lite.compute_path(), dstar.compute_path(), lpa.compute_path());
    let change = [(grid.cell(11), CellChange::Block)];
    assert_eq!(lite.update_cells(&change).unwrap(), 8, "4 edges in and out of the voxel, 4 diagonals past it");
    dstar.update_cells(&change).unwrap();
    lpa.update_cells(&change).unwrap();
    let now = lite.graph().grid().clone();
    let g = GridGraph3::new(&now, Movement3::TWENTY_SIX);
    let (want, _) = dijkstra(&g, 0, &(n - 1), &mut SearchState::new(), &mut NoTrace);
    for (name, (got, _)) in
        [("D*", dstar.compute_path()), ("LPA*", lpa.compute_path()), ("D* Lite", lite.compute_path())]
    {
        same_cost(name, &got, &want);
    }
}
