//! Moving Target D* Lite against a fresh search after every hunter move, target move and
//! batch of cell changes; the chase; trajectory errors.

use pp_graph_search::dynamic::{
    CellChange, ChaseConfig, ChasePlanner, DynamicError, DynamicGrid2, LpaStar, MovingTargetDStarLite, chase,
    random_trajectory,
};
use pp_graph_search::{GridGraph2, NoTrace, Octile, SearchState, dijkstra};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
}

#[derive(Debug, Clone)]
enum Event {
    Hunter(usize),
    Target(usize),
    Change(usize, CellChange),
}

fn event() -> impl Strategy<Value = Event> {
    prop_oneof![
        3 => (0usize..8).prop_map(Event::Hunter),
        3 => (0usize..8).prop_map(Event::Target),
        2 => (0usize..400, prop_oneof![Just(CellChange::Block), Just(CellChange::Free), (1u8..4).prop_map(CellChange::Cost)])
            .prop_map(|(i, c)| Event::Change(i, c)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// After every move of either end and every change, the path equals a fresh Dijkstra.
    #[test]
    fn moving_target_equals_fresh_search(
        w in 3u32..12, h in 3u32..12, m in 0usize..3,
        cells in proptest::collection::vec(0u8..10, 144),
        events in proptest::collection::vec(event(), 1..25),
    ) {
        let movement = [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING][m];
        let mut grid = Grid2::new(w, h).unwrap();
        for i in 0..grid.n_cells() {
            if cells[i % cells.len()] < 3 {
                grid.set_blocked_index(i, true);
            }
        }
        let (mut hunter, mut target) = (Cell2::new(0, 0), Cell2::new(w - 1, h - 1));
        grid.set_blocked(hunter, false);
        grid.set_blocked(target, false);
        let mut p = MovingTargetDStarLite::new(DynamicGrid2::new(grid, movement, Octile).unwrap(), hunter, target).unwrap();
        let mut state = SearchState::new();
        for e in std::iter::once(Event::Hunter(99)).chain(events) {
            let now = p.graph().grid().clone();
            // A legal neighbour of a cell, picked by `k`, or the cell itself.
            let step = |c: Cell2, k: usize| {
                let moves: Vec<_> = movement.steps().iter().filter(|s| now.can_step(c, s.0, s.1, movement)).collect();
                if moves.is_empty() {
                    return c;
                }
                let s = moves[k % moves.len()];
                Cell2::new((i64::from(c.x) + i64::from(s.0)) as u32, (i64::from(c.y) + i64::from(s.1)) as u32)
            };
            match e {
                Event::Hunter(k) => {
                    hunter = step(hunter, k);
                    p.set_hunter(hunter).unwrap();
                }
                Event::Target(k) => {
                    target = step(target, k);
                    p.set_target(target).unwrap();
                }
                Event::Change(i, c) => {
                    let cell = now.cell(i % now.n_cells());
                    if cell != hunter && cell != target {
                        p.update_cells(&[(cell, c)]).unwrap();
                    }
                }
            }
            let now = p.graph().grid().clone();
            let g = GridGraph2::new(&now, movement);
            let (want, _) = dijkstra(&g, now.index(hunter), &now.index(target), &mut state, &mut NoTrace);
            let (got, _) = p.compute_path();
            match (&got, &want) {
                (Some(a), Some(b)) => {
                    prop_assert!((a.cost - b.cost).abs() < 1e-9, "cost {} optimal {}", a.cost, b.cost);
                    prop_assert_eq!(a.nodes.first(), Some(&now.index(hunter)));
                    prop_assert_eq!(a.nodes.last(), Some(&now.index(target)));
                }
                (None, None) => {}
                _ => prop_assert!(false, "found {:?}, oracle {:?}", got.map(|p| p.cost), want.map(|p| p.cost)),
            }
        }
    }
}

/// Both chase planners catch a slower target, along legal moves, in the same number of
/// steps up to ties (both step along optimal paths); prints the expansion counts.
#[test]
fn chase_catches_a_slower_target() {
    let mut grid = Grid2::new(40, 40).unwrap();
    for y in 0..30 {
        grid.set_blocked(Cell2::new(20, y), true);
    }
    let mut x = 12345u64;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let traj = random_trajectory(&grid, Movement2::EIGHT, Cell2::new(35, 5), 400, &mut rnd).unwrap();
    let cfg = ChaseConfig::default();
    let mt = chase(&grid, Cell2::new(2, 2), &traj, ChasePlanner::MtDStarLite, &cfg).unwrap();
    let astar = chase(&grid, Cell2::new(2, 2), &traj, ChasePlanner::AstarReplan, &cfg).unwrap();
    assert!(mt.caught && astar.caught);
    for w in mt.hunter_path.windows(2) {
        let (dx, dy) = (i64::from(w[1].x) - i64::from(w[0].x), i64::from(w[1].y) - i64::from(w[0].y));
        assert!(grid.can_step(w[0], dx as i32, dy as i32, Movement2::EIGHT));
    }
    assert_eq!(mt.searches, mt.steps);
    eprintln!(
        "chase: mt-dstar-lite {} steps {} expanded; astar-replan {} steps {} expanded",
        mt.steps, mt.expanded_total, astar.steps, astar.expanded_total
    );
    assert!(mt.steps.abs_diff(astar.steps) <= mt.steps / 10 + 2);
}

#[test]
fn bad_trajectories_are_typed_errors() {
    let grid = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
    let cfg = ChaseConfig::default();
    let h = Cell2::new(0, 0);
    let leaves = chase(&grid, h, &[[2, 0], [3, 0]], ChasePlanner::MtDStarLite, &cfg);
    assert_eq!(
        leaves.unwrap_err(),
        DynamicError::TrajectoryOutOfBounds { step: 1, cell: vec![3, 0], dims: vec![3, 3] }
    );
    let negative = chase(&grid, h, &[[0, 2], [-1, 2]], ChasePlanner::AstarReplan, &cfg);
    assert!(matches!(negative, Err(DynamicError::TrajectoryOutOfBounds { step: 1, .. })));
    let blocked = chase(&grid, h, &[[1, 0], [1, 1]], ChasePlanner::AstarReplan, &cfg);
    assert_eq!(blocked.unwrap_err(), DynamicError::TrajectoryBlocked { step: 1, cell: vec![1, 1] });
    let corner = chase(&grid, h, &[[1, 0], [2, 1]], ChasePlanner::AstarReplan, &cfg);
    assert!(matches!(corner, Err(DynamicError::TrajectoryJump { step: 1, .. })), "cuts the corner of (1, 1)");
    let empty = chase(&grid, h, &[], ChasePlanner::AstarReplan, &cfg);
    assert!(matches!(empty, Err(DynamicError::Grid(GridError::BadParameter { name: "trajectory", .. }))));
    let hunter_blocked = chase(&grid, Cell2::new(1, 1), &[[0, 0]], ChasePlanner::MtDStarLite, &cfg);
    assert!(matches!(hunter_blocked, Err(DynamicError::Grid(GridError::Blocked { what: "hunter", .. }))));
    let still = ChaseConfig { target_period: 0, ..cfg };
    assert!(chase(&grid, h, &[[0, 0]], ChasePlanner::MtDStarLite, &still).is_err());
}

/// LPA*'s first search is an A* with ties toward the goal: on an open octile map it expands
/// about one band along the path, not the whole parallelogram of cells whose `k1` ties with
/// the goal's (the paper's loop, ties toward smaller g, expanded 435 cells here).
#[test]
fn first_search_expands_a_band_not_the_tie_parallelogram() {
    let g = DynamicGrid2::new(Grid2::new(40, 40).unwrap(), Movement2::EIGHT, Octile).unwrap();
    let mut p = LpaStar::new(g, Cell2::new(0, 0), Cell2::new(39, 20)).unwrap();
    let (path, stats) = p.compute_path();
    let path = path.unwrap();
    assert!((path.cost - (19.0 + 20.0 * std::f64::consts::SQRT_2)).abs() < 1e-9);
    assert!(
        stats.expanded <= 2 * path.nodes.len(),
        "expanded {} for a path of {} nodes",
        stats.expanded,
        path.nodes.len()
    );
}

/// A chase on an open map, the target walking away along a row: MT-D* Lite keeps its search
/// across moves and expands in total no more than A* from scratch at every step (the
/// repairs stop at overconsistent k1 ties with the target instead of expanding them).
#[test]
fn open_map_chase_expands_no_more_than_repeated_astar() {
    let grid = Grid2::new(60, 30).unwrap();
    let run_away: Vec<[i64; 2]> = (20..60).map(|x| [x, 12]).collect();
    let cfg = ChaseConfig::default();
    let mt = chase(&grid, Cell2::new(0, 25), &run_away, ChasePlanner::MtDStarLite, &cfg).unwrap();
    let astar = chase(&grid, Cell2::new(0, 25), &run_away, ChasePlanner::AstarReplan, &cfg).unwrap();
    assert!(mt.caught && astar.caught);
    assert_eq!(mt.steps, astar.steps);
    assert!(
        mt.expanded_total <= astar.expanded_total,
        "MT-D* Lite {} vs A* {}",
        mt.expanded_total,
        astar.expanded_total
    );
}

/// Issue 17: a huge or zero step count for the random walk is refused before anything is
/// allocated (it once overflowed the capacity or asked for 16 GB), and a blocked start too.
#[test]
fn random_trajectory_refuses_zero_huge_and_blocked() {
    let mut grid = Grid2::new(4, 4).unwrap();
    grid.set_blocked(Cell2::new(3, 3), true);
    let mut rnd = || 7u64;
    for len in [0, pp_graph_search::dynamic::MAX_TRAJECTORY_STEPS + 1, usize::MAX / 2, usize::MAX] {
        let e = random_trajectory(&grid, Movement2::EIGHT, Cell2::new(0, 0), len, &mut rnd).unwrap_err();
        assert!(e.to_string().contains("random trajectory steps"), "{e}");
    }
    assert!(random_trajectory(&grid, Movement2::EIGHT, Cell2::new(3, 3), 5, &mut rnd).is_err());
    assert_eq!(random_trajectory(&grid, Movement2::EIGHT, Cell2::new(0, 0), 1, &mut rnd).unwrap(), vec![[0, 0]]);
}
