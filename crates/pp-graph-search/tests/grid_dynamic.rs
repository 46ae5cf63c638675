//! The grid D* Lite and LPA* against a fresh Dijkstra and against the generic planners:
//! after every random batch of changes (block, free, new cost) and robot moves, the path
//! costs equal a fresh Dijkstra's on the changed map and the generic planner's, every path
//! is valid on the current map by an independent check, and on 4-connected grids the
//! expansions are exactly the generic planner's (on 8-connected ones `f64` sums of √2 may
//! break ties differently; there the totals are compared against a loose bound).

use pp_graph_search::dynamic::{
    CellChange, DStarLite, DynamicError, DynamicGrid2, GridDStarLite, GridLpaStar, LpaStar,
};
use pp_graph_search::{GridGraph2, Heuristic, Manhattan, NoTrace, NodePath, Octile, SearchState, dijkstra};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(96)
}

/// A random grid, its movement model, start, goal, change batches and robot steps.
#[derive(Debug, Clone)]
struct Scenario {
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

/// Open maps (few obstacles) give many k1 ties, the case the planners order most carefully.
fn scenario() -> impl Strategy<Value = Scenario> {
    (2u32..13, 2u32..13, 0usize..3, any::<bool>(), 0u8..4).prop_flat_map(|(w, h, m, costs, density)| {
        let n = (w * h) as usize;
        (
            proptest::collection::vec(0u8..12, n),
            0..n,
            0..n,
            proptest::collection::vec(proptest::collection::vec((0..n, change_strategy()), 1..6), 1..9),
            proptest::collection::vec(any::<bool>(), 9),
        )
            .prop_map(move |(cells, s, g, batches, moves)| {
                let mut grid = Grid2::new(w, h).unwrap();
                for (i, &v) in cells.iter().enumerate() {
                    let c = grid.cell(i);
                    if v < density {
                        grid.set_blocked(c, true);
                    } else if costs && v < 7 {
                        grid.set_cost(c, v.max(2)).unwrap();
                    }
                }
                let (start, goal) = (grid.cell(s), grid.cell(g));
                grid.set_blocked(start, false);
                grid.set_blocked(goal, false);
                let movement = [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING][m];
                let batches = batches
                    .into_iter()
                    .map(|b| b.into_iter().map(|(i, ch)| (grid.cell(i), ch)).filter(|&(c, _)| c != goal).collect())
                    .collect();
                Scenario { grid, movement, start, goal, batches, moves }
            })
    })
}

/// Checks a path on `grid` independently of the planners: from `start` to `goal`, every
/// step legal under `movement`, its cost the sum of step length times entered cost.
fn check_path(grid: &Grid2, movement: Movement2, path: &NodePath, start: Cell2, goal: Cell2) {
    assert_eq!(path.nodes.first(), Some(&grid.index(start)));
    assert_eq!(path.nodes.last(), Some(&grid.index(goal)));
    let mut sum = 0.0;
    for w in path.nodes.windows(2) {
        let (a, b) = (grid.cell(w[0]), grid.cell(w[1]));
        let (dx, dy) = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y));
        assert!(dx.abs() <= 1 && dy.abs() <= 1, "jump {a:?} -> {b:?}");
        assert!(grid.can_step(a, dx as i32, dy as i32, movement), "illegal step {a:?} -> {b:?}");
        let len = if dx == 0 || dy == 0 { 1.0 } else { std::f64::consts::SQRT_2 };
        sum += len * f64::from(grid.cost(b));
    }
    assert!((sum - path.cost).abs() < 1e-9, "path cost {} but its steps sum to {sum}", path.cost);
}

fn same_cost(what: &str, got: Option<&NodePath>, want: Option<f64>) {
    match (got, want) {
        (Some(a), Some(b)) => assert!((a.cost - b).abs() < 1e-9, "{what}: cost {} but optimal {b}", a.cost),
        (None, None) => {}
        _ => panic!("{what}: found {:?}, oracle {want:?}", got.map(|p| p.cost)),
    }
}

fn oracle(grid: &Grid2, movement: Movement2, start: Cell2, goal: Cell2) -> Option<f64> {
    let g = GridGraph2::new(grid, movement);
    dijkstra(&g, grid.index(start), &grid.index(goal), &mut SearchState::new(), &mut NoTrace).0.map(|p| p.cost)
}

/// Expansions of the grid planner and the generic one, summed over a scenario.
#[derive(Debug, Default)]
struct Counts {
    grid: usize,
    generic: usize,
}

/// D* Lite: the grid planner and the generic one (metric `H`) walk the same walk (the robot
/// steps along the grid planner's path); returns their expansions.
fn run_dstar_lite<H: Heuristic>(s: &Scenario, metric: H, km_limit: Option<u64>) -> Counts {
    let generic_graph = DynamicGrid2::new(s.grid.clone(), s.movement, metric).unwrap();
    let mut generic = DStarLite::new(generic_graph, s.start, s.goal).unwrap();
    let mut fast = GridDStarLite::new(s.grid.clone(), s.movement, s.start, s.goal).unwrap();
    if let Some(limit) = km_limit {
        fast.set_km_limit(limit);
    }
    let exact = s.movement == Movement2::FOUR;
    let mut counts = Counts::default();
    let mut start = s.start;
    for (round, batch) in std::iter::once(&Vec::new()).chain(&s.batches).enumerate() {
        // The robot's cell is never reported blocked (it stands there).
        let batch: Vec<_> = batch.iter().copied().filter(|&(c, _)| c != start).collect();
        let n_fast = fast.update_cells(&batch).unwrap();
        let n_generic = generic.update_cells(&batch).unwrap();
        assert_eq!(n_fast, n_generic, "round {round}: changed edges");
        assert_eq!(fast.grid(), generic.graph().grid());
        let (got, stats) = fast.compute_path();
        let (want, want_stats) = generic.compute_path();
        let best = oracle(fast.grid(), s.movement, start, s.goal);
        if let Some(p) = &got {
            check_path(fast.grid(), s.movement, p, start, s.goal);
        }
        same_cost(&format!("grid D* Lite round {round} vs Dijkstra"), got.as_ref(), best);
        same_cost(&format!("grid D* Lite round {round} vs generic"), got.as_ref(), want.as_ref().map(|p| p.cost));
        if exact {
            assert_eq!(stats.expanded, want_stats.expanded, "round {round}: expansions");
            assert_eq!(got, want, "round {round}: the same path");
        }
        counts.grid += stats.expanded;
        counts.generic += want_stats.expanded;
        if s.moves.get(round).copied().unwrap_or(false)
            && let Some(p) = &got
            && 1 < p.nodes.len()
        {
            start = fast.grid().cell(p.nodes[1]);
            fast.set_start(start).unwrap();
            generic.set_start(start).unwrap();
            assert_eq!(fast.start(), start);
        }
    }
    counts
}

/// LPA*: repairs at a fixed start, and restarts (`set_start`) along the grid planner's path.
fn run_lpa_star<H: Heuristic>(s: &Scenario, metric: H) -> Counts {
    let generic_graph = DynamicGrid2::new(s.grid.clone(), s.movement, metric).unwrap();
    let mut generic = LpaStar::new(generic_graph, s.start, s.goal).unwrap();
    let mut fast = GridLpaStar::new(s.grid.clone(), s.movement, s.start, s.goal).unwrap();
    let exact = s.movement == Movement2::FOUR;
    let mut counts = Counts::default();
    let mut start = s.start;
    for (round, batch) in std::iter::once(&Vec::new()).chain(&s.batches).enumerate() {
        let batch: Vec<_> = batch.iter().copied().filter(|&(c, _)| c != start).collect();
        // In two reports (the simulation reports every step's cells, replanning less often):
        // the grid planner holds the changed nodes back while its first search is pending.
        let (a, b) = batch.split_at(batch.len() / 2);
        for half in [a, b] {
            assert_eq!(fast.update_cells(half).unwrap(), generic.update_cells(half).unwrap(), "round {round}");
        }
        let (got, stats) = fast.compute_path();
        let (want, want_stats) = generic.compute_path();
        let best = oracle(fast.grid(), s.movement, start, s.goal);
        if let Some(p) = &got {
            check_path(fast.grid(), s.movement, p, start, s.goal);
        }
        same_cost(&format!("grid LPA* round {round} vs Dijkstra"), got.as_ref(), best);
        same_cost(&format!("grid LPA* round {round} vs generic"), got.as_ref(), want.as_ref().map(|p| p.cost));
        if exact {
            assert_eq!(stats.expanded, want_stats.expanded, "round {round}: expansions");
            assert_eq!(got, want, "round {round}: the same path");
        }
        counts.grid += stats.expanded;
        counts.generic += want_stats.expanded;
        if s.moves.get(round).copied().unwrap_or(false)
            && let Some(p) = &got
            && 1 < p.nodes.len()
        {
            start = fast.grid().cell(p.nodes[1]);
            fast.set_start(start).unwrap();
            generic.set_start(start).unwrap();
            assert_eq!(fast.start(), start);
        }
    }
    counts
}

/// The calls [`drive`] makes, on either grid planner.
trait Planner {
    fn update(&mut self, changes: &[(Cell2, CellChange)]);
    fn compute(&mut self) -> (Option<NodePath>, pp_graph_search::SearchStats);
    fn start_at(&mut self, c: Cell2);
}

/// The same three calls on each grid planner.
macro_rules! planner {
    ($t:ty) => {
        impl Planner for $t {
            fn update(&mut self, changes: &[(Cell2, CellChange)]) {
                self.update_cells(changes).unwrap();
            }
            fn compute(&mut self) -> (Option<NodePath>, pp_graph_search::SearchStats) {
                self.compute_path()
            }
            fn start_at(&mut self, c: Cell2) {
                self.set_start(c).unwrap();
            }
        }
    };
}
planner!(GridLpaStar);
planner!(GridDStarLite);

/// Runs a scenario's batches and moves on one planner, returning every answer.
fn drive(s: &Scenario, p: &mut impl Planner) -> Vec<(Option<NodePath>, pp_graph_search::SearchStats)> {
    let mut out = Vec::new();
    let mut start = s.start;
    for (round, batch) in std::iter::once(&Vec::new()).chain(&s.batches).enumerate() {
        let batch: Vec<_> = batch.iter().copied().filter(|&(c, _)| c != start).collect();
        p.update(&batch);
        let (path, stats) = p.compute();
        if s.moves.get(round).copied().unwrap_or(false)
            && let Some(path) = &path
            && 1 < path.nodes.len()
        {
            start = s.grid.cell(path.nodes[1]);
            p.start_at(start);
        }
        out.push((path, stats));
    }
    out
}

/// On 8-connected grids the expansions may differ by ties: the totals stay close.
fn close(what: &str, c: &Counts) {
    assert!(c.grid <= 2 * c.generic + 8 && c.generic <= 2 * c.grid + 8, "{what}: expansions {c:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn grid_dstar_lite_equals_dijkstra_and_the_generic_planner(s in scenario()) {
        let c = if s.movement == Movement2::FOUR {
            run_dstar_lite(&s, Manhattan, None)
        } else {
            run_dstar_lite(&s, Octile, None)
        };
        close("D* Lite", &c);
    }

    #[test]
    fn grid_lpa_star_equals_dijkstra_and_the_generic_planner(s in scenario()) {
        let c = if s.movement == Movement2::FOUR { run_lpa_star(&s, Manhattan) } else { run_lpa_star(&s, Octile) };
        close("LPA*", &c);
    }

    /// A planner renewed for another problem (after a scenario's changes, moves and
    /// repairs) is the planner `new` makes: the same paths, stats and totals through the
    /// same scenario again, for both grid planners.
    #[test]
    fn a_renewed_planner_is_a_new_one(s in scenario(), other in 0usize..169) {
        let cells = s.grid.n_cells();
        // The second problem: the scenario's first grid, the goal and another start.
        let start = s.grid.cell(other % cells);
        let mut grid = s.grid.clone();
        grid.set_blocked(start, false);
        let mut lpa = GridLpaStar::new(s.grid.clone(), s.movement, s.start, s.goal).unwrap();
        let mut lite = GridDStarLite::new(s.grid.clone(), s.movement, s.start, s.goal).unwrap();
        drive(&s, &mut lpa);
        drive(&s, &mut lite);
        lpa.renew(&grid, start, s.goal).unwrap();
        lite.renew(&grid, start, s.goal).unwrap();
        prop_assert_eq!(lpa.grid(), &grid);
        prop_assert_eq!(lite.grid(), &grid);
        let mut fresh_lpa = GridLpaStar::new(grid.clone(), s.movement, start, s.goal).unwrap();
        let mut fresh_lite = GridDStarLite::new(grid.clone(), s.movement, start, s.goal).unwrap();
        let s2 = Scenario { grid, start, ..s };
        let got = drive(&s2, &mut lpa);
        let want = drive(&s2, &mut fresh_lpa);
        prop_assert_eq!(got, want);
        prop_assert_eq!(lpa.totals(), fresh_lpa.totals());
        let got = drive(&s2, &mut lite);
        let want = drive(&s2, &mut fresh_lite);
        prop_assert_eq!(got, want);
        prop_assert_eq!(lite.totals(), fresh_lite.totals());
    }

    /// With a km limit of one step every robot move re-keys the whole queue: the answers
    /// (and on 4-connected grids the expansions) stay those of the generic planner.
    #[test]
    fn rekeying_the_queue_keeps_the_answers(s in scenario()) {
        if s.movement == Movement2::FOUR {
            run_dstar_lite(&s, Manhattan, Some(1));
        } else {
            run_dstar_lite(&s, Octile, Some(1));
        }
    }
}

/// A generic D* Lite walled in at the start, searched (no path), the wall freed, searched.
fn generic_unwalled<H: Heuristic>(
    walled: &Grid2,
    movement: Movement2,
    metric: H,
    ends: (Cell2, Cell2),
    gone: &[(Cell2, CellChange)],
) -> Option<NodePath> {
    let mut p = DStarLite::new(DynamicGrid2::new(walled.clone(), movement, metric).unwrap(), ends.0, ends.1).unwrap();
    assert_eq!(p.compute_path().0, None);
    p.update_cells(gone).unwrap();
    p.compute_path().0
}

/// D* Lite's path heads for the goal among equally cheap ones (each step the move pointing
/// most directly at it), 4-connected in both planners alike: 8-connected across open ground every node
/// lies within one cell of the straight line from the start to the goal, 4-connected the
/// path goes right until the offsets to the goal balance, then alternates (the first listed
/// successor would go all the way right, then down); the cost stays Dijkstra's. The start is
/// walled in at first, so the first search computes g everywhere (alone it would expand
/// little more than one path, leaving no ties to break); then the wall goes.
#[test]
fn dstar_lite_paths_head_for_the_goal() {
    let (start, goal) = (Cell2::new(0, 0), Cell2::new(12, 5));
    let grid = Grid2::new(13, 8).unwrap();
    let mut walled = grid.clone();
    let wall = [Cell2::new(1, 0), Cell2::new(0, 1), Cell2::new(1, 1)];
    for &c in &wall {
        walled.set_blocked(c, true);
    }
    let gone: Vec<_> = wall.iter().map(|&c| (c, CellChange::Free)).collect();
    for movement in [Movement2::FOUR, Movement2::EIGHT] {
        let mut fast = GridDStarLite::new(walled.clone(), movement, start, goal).unwrap();
        assert_eq!(fast.compute_path().0, None);
        fast.update_cells(&gone).unwrap();
        let got = fast.compute_path().0.unwrap();
        check_path(&grid, movement, &got, start, goal);
        same_cost("open ground", Some(&got), oracle(&grid, movement, start, goal));
        let cells: Vec<Cell2> = got.nodes.iter().map(|&i| grid.cell(i)).collect();
        let generic = if movement == Movement2::FOUR {
            let moves: String = cells.windows(2).map(|w| if w[1].x == w[0].x + 1 { 'R' } else { 'D' }).collect();
            assert_eq!(moves, "RRRRRRRRDRDRDRDRD");
            generic_unwalled(&walled, movement, Manhattan, (start, goal), &gone)
        } else {
            for c in &cells {
                // 13 · the distance to the line through the start and the goal (length 13).
                let cross = (i64::from(c.x) * 5 - i64::from(c.y) * 12).abs();
                assert!(cross <= 13, "{c:?} is {} cells off the line", cross as f64 / 13.0);
            }
            generic_unwalled(&walled, movement, Octile, (start, goal), &gone)
        };
        if movement == Movement2::FOUR {
            assert_eq!(generic, Some(got), "the generic planner's path");
        } else {
            // Its f64 sums of √2 in another order tie less often: the cost alone.
            same_cost("the generic planner", generic.as_ref(), Some(got.cost));
        }
    }
}

#[test]
fn bad_changes_are_typed_errors_and_apply_nothing() {
    let grid = Grid2::new(4, 3).unwrap();
    let mut lite = GridDStarLite::new(grid.clone(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(3, 2)).unwrap();
    let mut lpa = GridLpaStar::new(grid.clone(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(3, 2)).unwrap();
    let outside = [(Cell2::new(1, 1), CellChange::Block), (Cell2::new(4, 0), CellChange::Free)];
    let want = DynamicError::Grid(GridError::OutOfBounds { what: "changed cell", cell: vec![4, 0], dims: vec![4, 3] });
    assert_eq!(lite.update_cells(&outside).unwrap_err(), want);
    assert_eq!(lpa.update_cells(&outside).unwrap_err(), want);
    let zero = [(Cell2::new(1, 1), CellChange::Block), (Cell2::new(2, 1), CellChange::Cost(0))];
    assert_eq!(lite.update_cells(&zero).unwrap_err(), DynamicError::Grid(GridError::BadCost { cost: 0.0 }));
    assert_eq!(lpa.update_cells(&zero).unwrap_err(), DynamicError::Grid(GridError::BadCost { cost: 0.0 }));
    assert_eq!(lite.grid(), &grid);
    assert_eq!(lpa.grid(), &grid);
    let cost = lite.compute_path().0.unwrap().cost;
    assert!((cost - (1.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12, "{cost}");
    let blocked = Grid2::from_ascii("..\n.#\n").unwrap();
    assert_eq!(
        GridDStarLite::new(blocked.clone(), Movement2::FOUR, Cell2::new(0, 0), Cell2::new(1, 1)).unwrap_err(),
        DynamicError::Grid(GridError::Blocked { what: "goal", cell: vec![1, 1] })
    );
    assert_eq!(
        GridLpaStar::new(blocked, Movement2::FOUR, Cell2::new(5, 0), Cell2::new(0, 0)).unwrap_err(),
        DynamicError::Grid(GridError::OutOfBounds { what: "start", cell: vec![5, 0], dims: vec![2, 2] })
    );
    assert!(lite.set_start(Cell2::new(0, 9)).is_err());
    assert_eq!(lite.start(), Cell2::new(0, 0));
}

/// A robot walking to its goal on an open map with a wall appearing in front of it, one
/// step per replan, exercises km over many moves: costs against Dijkstra at every step,
/// expansions equal to the generic planner's (4-connected).
#[test]
fn long_walk_with_a_growing_wall() {
    let (w, h) = (30u32, 20u32);
    let grid = Grid2::new(w, h).unwrap();
    let (goal, mut at) = (Cell2::new(29, 10), Cell2::new(0, 10));
    let mut fast = GridDStarLite::new(grid.clone(), Movement2::FOUR, at, goal).unwrap();
    let mut generic = DStarLite::new(DynamicGrid2::new(grid, Movement2::FOUR, Manhattan).unwrap(), at, goal).unwrap();
    let mut total = 0;
    for step in 0..200 {
        if at == goal {
            break;
        }
        let (p, s) = fast.compute_path();
        let (q, t) = generic.compute_path();
        let p = p.unwrap();
        same_cost(&format!("step {step}"), Some(&p), oracle(fast.grid(), Movement2::FOUR, at, goal));
        assert_eq!(Some(&p), q.as_ref());
        assert_eq!(s.expanded, t.expanded, "step {step}");
        total += s.expanded;
        at = fast.grid().cell(p.nodes[1]);
        fast.set_start(at).unwrap();
        generic.set_start(at).unwrap();
        // A wall at x = 20 grows by one cell per step, from the middle outward.
        let y = (10 + if step % 2 == 0 { step / 2 } else { -(step / 2) - 1 }) as u32;
        if step < 19 && y < h {
            let ch = [(Cell2::new(20, y), CellChange::Block)];
            assert_eq!(fast.update_cells(&ch).unwrap(), generic.update_cells(&ch).unwrap());
        }
    }
    assert_eq!(at, goal);
    assert_eq!(fast.totals().expanded, total);
}

/// The Moving AI `dao` folder: `PP_MOVINGAI/dao` when that variable is set, else
/// `../shared/movingai/dao` beside the checkout; `None` when absent.
fn dao() -> Option<std::path::PathBuf> {
    let base = std::env::var_os("PP_MOVINGAI").map_or_else(
        || std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai"),
        std::path::PathBuf::from,
    );
    let d = base.join("dao");
    d.is_dir().then_some(d)
}

/// On a real map in unknown terrain, where octile k1 ties are everywhere: replaying the grid
/// D* Lite's own recorded walks (and LPA*'s restarts and repairs along them), every plan is
/// valid on the robot's belief and exactly as cheap as a fresh grid A* from the robot's cell.
#[test]
fn grid_planners_on_a_dao_map_cost_what_a_fresh_astar_costs() {
    use pp_graph_search::dynamic::{Replanner, SimulationConfig, simulate};
    use pp_graph_search::{GridAstarMap, GridSearchState, grid_astar};
    let Some(dir) = dao() else {
        eprintln!("Moving AI dao maps not present: nothing to check");
        return;
    };
    let truth = pp_grid::movingai::read_map(&dir.join("den520d.map")).unwrap();
    let rows = pp_grid::movingai::read_scen(&dir.join("den520d.map.scen")).unwrap();
    let believed = Grid2::new(truth.width(), truth.height()).unwrap();
    let config = SimulationConfig { record: true, ..SimulationConfig::default() };
    let mut state = GridSearchState::new();
    let mut checked = 0;
    for row in rows.iter().skip(300).step_by(300) {
        let o = simulate(&truth, &believed, row.start, row.goal, Replanner::GridDStarLite, &config).unwrap();
        assert!(o.reached, "line {}", row.line);
        let record = o.record.unwrap();
        let mut belief = believed.clone();
        for &(c, _) in &record.initial_discovered {
            belief.set_blocked(c, true);
        }
        let mut lite = GridDStarLite::new(belief.clone(), Movement2::EIGHT, row.start, row.goal).unwrap();
        let mut lpa = GridLpaStar::new(belief.clone(), Movement2::EIGHT, row.start, row.goal).unwrap();
        let mut at = row.start;
        for (i, s) in std::iter::once(None).chain(record.steps.iter().map(Some)).enumerate() {
            if let Some(s) = s {
                at = s.position;
                lite.set_start(at).unwrap();
                lite.update_cells(&s.discovered).unwrap();
                lpa.update_cells(&s.discovered).unwrap();
                for &(c, _) in &s.discovered {
                    belief.set_blocked(c, true);
                }
                // LPA* restarts every 5th step and repairs in between.
                if i % 5 == 0 {
                    lpa.set_start(at).unwrap();
                }
                if s.plan.is_none() && i % 7 != 0 {
                    continue;
                }
            }
            let map = GridAstarMap::new(&belief, Movement2::EIGHT).unwrap();
            let (want, _) = grid_astar(&map, at, row.goal, &mut state, &mut NoTrace).unwrap();
            let want = want.map(|p| p.cost);
            let (got, _) = lite.compute_path();
            if let Some(p) = &got {
                check_path(&belief, Movement2::EIGHT, p, at, row.goal);
            }
            same_cost(&format!("line {} step {i}: grid D* Lite", row.line), got.as_ref(), want);
            let (got, _) = lpa.compute_path();
            let from = lpa.start();
            let (want, _) = grid_astar(&map, from, row.goal, &mut state, &mut NoTrace).unwrap();
            if let Some(p) = &got {
                check_path(&belief, Movement2::EIGHT, p, from, row.goal);
            }
            same_cost(&format!("line {} step {i}: grid LPA*", row.line), got.as_ref(), want.map(|p| p.cost));
            checked += 1;
        }
    }
    eprintln!("{checked} plans checked");
    assert!(20 < checked, "only {checked} plans checked");
}
