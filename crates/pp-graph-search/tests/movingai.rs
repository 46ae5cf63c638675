//! Moving AI conformance on `../shared/movingai/dao/arena.map` (skipped with a message when
//! the benchmark data is absent): Dijkstra, A* and bidirectional A* must reproduce every
//! optimal length of its scenario file within the tolerance the file's precision allows.

use pp_graph_search::{Algorithm, GridSearchParams, NoTrace, SearchState, search_grid2};
use pp_grid::Movement2;
use pp_grid::movingai::{read_map, read_scen};
use std::path::Path;

#[test]
fn arena_scenarios_are_reproduced_by_optimal_planners() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/movingai/dao");
    let (map, scen) = (dir.join("arena.map"), dir.join("arena.map.scen"));
    if !map.exists() || !scen.exists() {
        eprintln!("skipped: {} not present", map.display());
        return;
    }
    let grid = read_map(&map).unwrap();
    let rows = read_scen(&scen).unwrap();
    assert!(100 < rows.len());
    let mut state = SearchState::new();
    let mut mismatches = Vec::new();
    for algorithm in [Algorithm::Dijkstra, Algorithm::Astar, Algorithm::BidirectionalAstar] {
        for (id, row) in rows.iter().enumerate() {
            let (path, _) = search_grid2(
                &grid,
                Movement2::EIGHT,
                row.start,
                &[row.goal],
                algorithm,
                &GridSearchParams::default(),
                &mut state,
                &mut NoTrace,
            )
            .unwrap();
            let cost = path.map(|p| p.cost);
            if !cost.is_some_and(|c| row.matches_optimal(c)) {
                mismatches.push((algorithm, id, cost, row.optimal));
            }
        }
    }
    assert!(
        mismatches.is_empty(),
        "{} mismatches, first: {:?}",
        mismatches.len(),
        &mismatches[..mismatches.len().min(5)]
    );
}
