//! One test per bug found, each shown to fail before its fix.

use pp_graph_search::{Algorithm, GridSearchParams, NoTrace, SearchState, search_grid2};
use pp_grid::{Cell2, Grid2, Movement2};

/// Bidirectional A* on a 2-wide grid with a cost layer: the backward search took the
/// diagonal (1,0)→(0,1), whose indices differ by 1, for an orthogonal step and reported 1
/// instead of √2.
#[test]
fn backward_diagonal_on_two_wide_grid_costs_sqrt2() {
    let mut grid = Grid2::new(2, 2).unwrap();
    grid.set_cost(Cell2::new(0, 0), 1).unwrap();
    let (path, _) = search_grid2(
        &grid,
        Movement2::EIGHT,
        Cell2::new(1, 0),
        &[Cell2::new(0, 1)],
        Algorithm::BidirectionalAstar,
        &GridSearchParams::default(),
        &mut SearchState::new(),
        &mut NoTrace,
    )
    .unwrap();
    assert_eq!(path.unwrap().cost, std::f64::consts::SQRT_2);
}
