//! JPS, block JPS, JPS+ and their pruned forms (jps2, jps2-plus) against Dijkstra (the
//! oracle) on random grids and on a sample of the Moving AI benchmark rows.
//!
//! `PROPTEST_CASES` sets the number of random grids (default 64).

use pp_graph_search::{GridGraph2, JpsBlockMap, JpsPlusMap, jps_block, jps_plus, jps2, jps2_plus};
use pp_graph_search::{NoTrace, NodePath, RecordTrace, SearchError, SearchState, SearchStats, dijkstra, jps};
use pp_grid::{Cell2, Grid2, Movement2};
use proptest::prelude::*;

type Outcome = Result<(Option<NodePath>, SearchStats), SearchError>;

/// Every JPS variant on one query, by name. The preprocessed maps are built per call.
fn all_variants(grid: &Grid2, s: Cell2, t: Cell2, state: &mut SearchState) -> Vec<(&'static str, Outcome)> {
    let block = JpsBlockMap::new(grid).expect("unit-cost grid");
    let plus = JpsPlusMap::new(grid).expect("unit-cost grid");
    vec![
        ("jps", jps(grid, s, t, state, &mut NoTrace)),
        ("jps-block", jps_block(&block, s, t, state, &mut NoTrace)),
        ("jps-plus", jps_plus(&plus, s, t, state, &mut NoTrace)),
        ("jps2", jps2(&block, s, t, state, &mut NoTrace)),
        ("jps2-plus", jps2_plus(&plus, s, t, state, &mut NoTrace)),
    ]
}

fn dijkstra_cost(grid: &Grid2, s: Cell2, t: Cell2) -> Option<f64> {
    let g = GridGraph2::new(grid, Movement2::EIGHT);
    dijkstra(&g, grid.index(s), &grid.index(t), &mut SearchState::new(), &mut NoTrace).0.map(|p| p.cost)
}

/// Checks that a path is a legal 8-connected walk without corner cutting from `s` to `t`
/// whose step lengths add up to its reported cost; returns a message on failure.
fn check_walk(grid: &Grid2, path: &NodePath, s: Cell2, t: Cell2) -> Result<(), String> {
    let cells: Vec<Cell2> = path.nodes.iter().map(|&n| grid.cell(n)).collect();
    if cells.first() != Some(&s) || cells.last() != Some(&t) {
        return Err(format!("endpoints {:?} .. {:?}, expected {s} .. {t}", cells.first(), cells.last()));
    }
    let mut length = 0.0;
    for w in cells.windows(2) {
        let (dx, dy) = (i64::from(w[1].x) - i64::from(w[0].x), i64::from(w[1].y) - i64::from(w[0].y));
        if dx.abs() > 1 || dy.abs() > 1 || !grid.can_step(w[0], dx as i32, dy as i32, Movement2::EIGHT) {
            return Err(format!("illegal step {} -> {}", w[0], w[1]));
        }
        length += if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
    }
    if (length - path.cost).abs() > 1e-9 * length.max(1.0) {
        return Err(format!("reported cost {} but the cells add up to {length}", path.cost));
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
}

/// A random grid (1..=40 × 1..=40, obstacle density up to 45 %) and two free cells.
fn grid_and_query() -> impl Strategy<Value = (Grid2, Cell2, Cell2)> {
    sized_grid_and_query(1..=40, 1..=40)
}

/// A random grid with sides in the given ranges and two free cells.
fn sized_grid_and_query(
    widths: std::ops::RangeInclusive<u32>,
    heights: std::ops::RangeInclusive<u32>,
) -> impl Strategy<Value = (Grid2, Cell2, Cell2)> {
    (widths, heights, 0.0f64..0.45)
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

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn jps_variants_match_dijkstra((grid, s, t) in grid_and_query()) {
        let oracle = dijkstra_cost(&grid, s, t);
        let mut state = SearchState::new();
        for (name, outcome) in all_variants(&grid, s, t, &mut state) {
            let (path, stats) = outcome.unwrap();
            match (&path, oracle) {
                (None, None) => prop_assert_eq!(stats.path_nodes, 0, "{}", name),
                (Some(p), Some(c)) => {
                    prop_assert!((p.cost - c).abs() <= 1e-9 * c.max(1.0), "{}: cost {} vs Dijkstra {}\n{}", name, p.cost, c, grid.to_ascii());
                    if let Err(e) = check_walk(&grid, p, s, t) {
                        prop_assert!(false, "{}: {}\n{}", name, e, grid.to_ascii());
                    }
                    prop_assert_eq!(stats.path_nodes, p.nodes.len());
                }
                _ => prop_assert!(false, "{}: found {:?}, Dijkstra {:?}\n{}", name, path.map(|p| p.cost), oracle, grid.to_ascii()),
            }
        }
    }

    /// Long rows and columns (past one and two 64-bit words) exercise the word-crossing
    /// windows of block JPS and long JPS+ distances.
    #[test]
    fn long_lines_match_dijkstra((grid, s, t) in prop_oneof![sized_grid_and_query(60..=200, 1..=6), sized_grid_and_query(1..=6, 60..=200)]) {
        let oracle = dijkstra_cost(&grid, s, t);
        for (name, outcome) in all_variants(&grid, s, t, &mut SearchState::new()) {
            let cost = outcome.unwrap().0.map(|p| p.cost);
            prop_assert_eq!(cost.is_some(), oracle.is_some(), "{}", name);
            if let (Some(c), Some(o)) = (cost, oracle) {
                prop_assert!((c - o).abs() <= 1e-9 * o.max(1.0), "{}: {} vs {}\n{}", name, c, o, grid.to_ascii());
            }
        }
    }

    /// Plain and block JPS are one search with two ways of scanning a straight run (cell
    /// by cell, 64 cells per word): the same jump points in the same order, so the same
    /// expansions and the same path. Short and long lines both.
    #[test]
    fn plain_and_block_jps_expand_the_same_jump_points((grid, s, t) in prop_oneof![grid_and_query(), sized_grid_and_query(60..=150, 1..=8), sized_grid_and_query(1..=8, 60..=150)]) {
        let mut state = SearchState::new();
        let mut plain_trace = RecordTrace::default();
        let plain = jps(&grid, s, t, &mut state, &mut plain_trace).unwrap();
        let mut block_trace = RecordTrace::default();
        let block = jps_block(&JpsBlockMap::new(&grid).unwrap(), s, t, &mut state, &mut block_trace).unwrap();
        prop_assert_eq!(&plain, &block, "\n{}", grid.to_ascii());
        prop_assert_eq!(plain_trace.expanded, block_trace.expanded);
    }

    /// The pruned search scans online (jps2) or reads precomputed distances (jps2-plus):
    /// the same successors with the same costs, so the same expansions and the same path.
    #[test]
    fn online_and_precomputed_pruned_jps_expand_the_same_nodes((grid, s, t) in prop_oneof![grid_and_query(), sized_grid_and_query(60..=150, 1..=8), sized_grid_and_query(1..=8, 60..=150)]) {
        let mut state = SearchState::new();
        let mut online_trace = RecordTrace::default();
        let online = jps2(&JpsBlockMap::new(&grid).unwrap(), s, t, &mut state, &mut online_trace).unwrap();
        let mut plus_trace = RecordTrace::default();
        let plus = jps2_plus(&JpsPlusMap::new(&grid).unwrap(), s, t, &mut state, &mut plus_trace).unwrap();
        prop_assert_eq!(&online, &plus, "\n{}", grid.to_ascii());
        prop_assert_eq!(online_trace.expanded, plus_trace.expanded);
    }

    #[test]
    fn state_reuse_does_not_change_results((grid, s, t) in grid_and_query(), (grid2, s2, t2) in grid_and_query()) {
        // A query on one grid must not leak into the next query on another grid.
        let mut shared = SearchState::new();
        let _ = all_variants(&grid, s, t, &mut shared);
        let reused = all_variants(&grid2, s2, t2, &mut shared);
        let fresh = all_variants(&grid2, s2, t2, &mut SearchState::new());
        for ((name, a), (_, b)) in reused.into_iter().zip(fresh) {
            prop_assert_eq!(a.unwrap(), b.unwrap(), "{}", name);
        }
    }
}

#[test]
fn trace_records_exactly_the_expanded_jump_points() {
    let grid = Grid2::from_ascii("........\n..####..\n........\n.#....#.\n........\n").unwrap();
    let (s, t) = (Cell2::new(0, 0), Cell2::new(7, 4));
    let mut trace = RecordTrace::default();
    let (path, stats) = jps(&grid, s, t, &mut SearchState::new(), &mut trace).unwrap();
    assert_eq!(trace.expanded.len(), stats.expanded);
    assert_eq!(trace.generated.len(), stats.generated);
    assert_eq!(trace.expanded.first(), Some(&grid.index(s)));
    assert_eq!(trace.expanded.last(), Some(&grid.index(t)));
    assert!((path.unwrap().cost - dijkstra_cost(&grid, s, t).unwrap()).abs() < 1e-9);
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut grid = Grid2::from_ascii("..#\n...\n").unwrap();
    let mut state = SearchState::new();
    let blocked = jps(&grid, Cell2::new(0, 0), Cell2::new(2, 0), &mut state, &mut NoTrace);
    assert!(matches!(blocked, Err(SearchError::Grid(pp_grid::GridError::Blocked { what: "goal", .. }))));
    let outside = jps(&grid, Cell2::new(5, 0), Cell2::new(0, 0), &mut state, &mut NoTrace);
    assert!(matches!(outside, Err(SearchError::Grid(pp_grid::GridError::OutOfBounds { what: "start", .. }))));
    grid.set_cost(Cell2::new(1, 1), 3).unwrap();
    let costs = jps(&grid, Cell2::new(0, 0), Cell2::new(1, 0), &mut state, &mut NoTrace);
    assert!(matches!(costs, Err(SearchError::BadParameter { .. })));
    assert!(JpsBlockMap::new(&grid).is_err());
    assert!(JpsPlusMap::new(&grid).is_err());
}

#[test]
fn start_equal_to_goal_is_a_one_cell_path() {
    let grid = Grid2::from_ascii("...\n.#.\n").unwrap();
    let c = Cell2::new(2, 1);
    for (name, outcome) in all_variants(&grid, c, c, &mut SearchState::new()) {
        let (path, stats) = outcome.unwrap();
        let path = path.unwrap();
        assert_eq!((path.nodes.clone(), path.cost, stats.path_nodes), (vec![grid.index(c)], 0.0, 1), "{name}");
    }
}

/// Every 50th row of a few Moving AI maps of different families (skipped when the data is
/// absent): every variant must reproduce the published optimal length.
#[test]
fn movingai_sample_matches_published_lengths() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai");
    if !dir.is_dir() {
        eprintln!("skipped: {} not found", dir.display());
        return;
    }
    let maps = [
        "dao/arena2",
        "dao/den520d",
        "street/Berlin_0_256",
        "mazes/maze512-32-0",
        "random/random512-40-0",
        "rooms/8room_000",
    ];
    let mut state = SearchState::new();
    let mut checked = 0;
    for name in maps {
        let grid = pp_grid::movingai::read_map(&dir.join(format!("{name}.map"))).unwrap();
        let rows = pp_grid::movingai::read_scen(&dir.join(format!("{name}.map.scen"))).unwrap();
        let block = JpsBlockMap::new(&grid).unwrap();
        let plus = JpsPlusMap::new(&grid).unwrap();
        for row in rows.iter().step_by(50) {
            let outcomes = [
                ("jps", jps(&grid, row.start, row.goal, &mut state, &mut NoTrace)),
                ("jps-block", jps_block(&block, row.start, row.goal, &mut state, &mut NoTrace)),
                ("jps-plus", jps_plus(&plus, row.start, row.goal, &mut state, &mut NoTrace)),
                ("jps2", jps2(&block, row.start, row.goal, &mut state, &mut NoTrace)),
                ("jps2-plus", jps2_plus(&plus, row.start, row.goal, &mut state, &mut NoTrace)),
            ];
            for (algo, outcome) in outcomes {
                let cost = outcome.unwrap().0.map(|p| p.cost);
                assert!(
                    cost.is_some_and(|c| row.matches_optimal(c)),
                    "{name} line {}: {algo} found {cost:?}, optimal {}",
                    row.line,
                    row.optimal
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 100, "only {checked} rows checked");
}

/// The command-line entry point runs the same planners: same costs as the direct calls on
/// random grids (also for a second grid, which replaces the cached preprocessed maps), and
/// typed errors for inputs they do not support.
#[test]
fn search_grid2_runs_the_unit_grid_planners_by_name() {
    use pp_graph_search::{Algorithm, GridSearchParams, search_grid2, search_grid3};
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut state = SearchState::new();
    let params = GridSearchParams::default();
    for _ in 0..30 {
        let (grid, s, t) = proptest::strategy::ValueTree::current(&grid_and_query().new_tree(&mut runner).unwrap());
        let oracle = dijkstra_cost(&grid, s, t);
        for algorithm in Algorithm::UNIT_GRID2 {
            assert_eq!(algorithm.name().parse::<Algorithm>(), Ok(algorithm));
            let (path, _) =
                search_grid2(&grid, Movement2::EIGHT, s, &[t], algorithm, &params, &mut state, &mut NoTrace).unwrap();
            let cost = path.map(|p| p.cost);
            assert_eq!(cost.is_some(), oracle.is_some(), "{algorithm}");
            if let (Some(c), Some(o)) = (cost, oracle) {
                if algorithm.is_optimal() {
                    assert!((c - o).abs() <= 1e-9 * o.max(1.0), "{algorithm}: {c} vs {o}");
                } else {
                    assert!(c <= o + 1e-9 || algorithm == Algorithm::LazyThetaStar, "{algorithm}: {c} vs {o}");
                }
            }
        }
    }
    let grid = Grid2::new(4, 4).unwrap();
    let (a, b) = (Cell2::new(0, 0), Cell2::new(3, 3));
    let run = |algorithm, movement, goals: &[Cell2], state: &mut SearchState| {
        search_grid2(&grid, movement, a, goals, algorithm, &params, state, &mut NoTrace)
    };
    for algorithm in Algorithm::UNIT_GRID2 {
        assert!(matches!(run(algorithm, Movement2::FOUR, &[b], &mut state), Err(SearchError::UnknownName { .. })));
        assert!(matches!(run(algorithm, Movement2::EIGHT, &[a, b], &mut state), Err(SearchError::BadParameter { .. })));
        assert!(matches!(run(algorithm, Movement2::EIGHT, &[], &mut state), Err(SearchError::NoGoal)));
        let voxels = pp_grid::Grid3::new(2, 2, 2).unwrap();
        let (c0, c1) = (pp_grid::Cell3::new(0, 0, 0), pp_grid::Cell3::new(1, 1, 1));
        let r = search_grid3(
            &voxels,
            pp_grid::Movement3::TWENTY_SIX,
            c0,
            &[c1],
            algorithm,
            &params,
            &mut state,
            &mut NoTrace,
        );
        assert!(matches!(r, Err(SearchError::UnknownName { .. })), "{algorithm}");
    }
}

/// Lines longer than 32767 cells: JPS+ stores such distances as chained 16-bit entries, so
/// a far jump point, a far dead end and a far goal must come out as with the online scans
/// (rows and, transposed, columns).
#[test]
fn jump_distances_past_the_16_bit_range_chain() {
    let n = 40_000u32;
    let turn = 39_000u32;
    for transposed in [false, true] {
        let (w, h) = if transposed { (3, n) } else { (n, 3) };
        let cell =
            |along: u32, across: u32| if transposed { Cell2::new(across, along) } else { Cell2::new(along, across) };
        let mut grid = Grid2::new(w, h).unwrap();
        // Line 2 is blocked before `turn`: a forced neighbour on line 1 at `turn`.
        for a in 0..turn {
            grid.set_blocked(cell(a, 2), true);
        }
        let mut state = SearchState::new();
        for (s, t) in [(cell(0, 1), cell(n - 1, 2)), (cell(0, 0), cell(n - 1, 0)), (cell(5, 1), cell(n - 2, 1))] {
            let oracle = dijkstra_cost(&grid, s, t).unwrap();
            for (name, outcome) in all_variants(&grid, s, t, &mut state) {
                let path = outcome.unwrap().0.unwrap();
                assert!((path.cost - oracle).abs() < 1e-6, "{name} {s} -> {t}: {} vs {oracle}", path.cost);
                check_walk(&grid, &path, s, t).unwrap();
            }
        }
    }
}
