//! One shape for every grid planner: `planner(&grid, start, goal, &options)` returns
//! `Ok(Some(route))` with the path as cells, its cost and the search's counters, `Ok(None)`
//! when no path exists, and `Err` for bad input (a start or goal outside the grid or
//! blocked, a bad weight, a JPS planner on a grid it does not take).
//!
//! These are thin entry points over [`search_grid2`] / [`search_grid3`] for one query; the
//! index-based generic forms ([`crate::astar()`] and the others on a [`crate::Graph`]) stay for
//! user graphs, and `search_grid2` with a reused [`SearchState`] is the form for many
//! queries on one grid (these functions allocate a fresh state per call).
//!
//! | family | 2D grids ([`Grid2`]) | voxel grids ([`Grid3`]) |
//! |---|---|---|
//! | uninformed | [`bfs`], [`dfs`], [`dijkstra`] | the same |
//! | heuristic | [`astar`], [`weighted_astar`], [`bidirectional_astar`], [`greedy`] | the same |
//! | jump point search | [`jps`], [`jps_block`], [`jps_plus`] | — |
//! | any-angle | [`theta_star`], [`lazy_theta_star`] | — |
//!
//! ```
//! use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
//! let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
//! let route = grid_plan::astar(&grid, Cell2::new(0, 0), Cell2::new(3, 2), &GridOptions::default()).unwrap().unwrap();
//! assert_eq!(route.cells.first(), Some(&Cell2::new(0, 0)));
//! assert_eq!(route.cost, 5.0); // no diagonal may cut the wall's corners
//! assert!(0 < route.stats.expanded);
//! ```

use pp_grid::{Cell2, Cell3, Grid2, Grid3, Movement2, Movement3};

use crate::{Algorithm, GridSearchParams, HeuristicKind, NoTrace, SearchError, SearchState, SearchStats};

/// Options of the grid entry points: the movement model, and the heuristic and weight of
/// the planners that use them.
///
/// ```
/// use pp_graph_search::{GridOptions, HeuristicKind, Movement2, Movement3};
/// let o = GridOptions::<Movement2>::default();
/// assert_eq!((o.movement, o.heuristic, o.weight), (Movement2::EIGHT, HeuristicKind::Auto, 1.5));
/// assert_eq!(GridOptions::<Movement3>::default().movement, Movement3::TWENTY_SIX);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridOptions<M> {
    /// How the robot moves. Default: [`Movement2::EIGHT`] (eight neighbours, no corner
    /// cutting) on 2D grids, [`Movement3::TWENTY_SIX`] on voxel grids. The JPS and Theta*
    /// planners take only `Movement2::EIGHT`.
    pub movement: M,
    /// Heuristic of A*, weighted A*, bidirectional A* and greedy. Default
    /// [`HeuristicKind::Auto`] (the tightest admissible one for the movement).
    pub heuristic: HeuristicKind,
    /// Weight `w ≥ 1` of weighted A* (f = g + w·h; cost ≤ w · optimal). Default 1.5.
    pub weight: f64,
}

impl Default for GridOptions<Movement2> {
    fn default() -> Self {
        let p = GridSearchParams::default();
        GridOptions { movement: Movement2::EIGHT, heuristic: p.heuristic, weight: p.weight }
    }
}

impl Default for GridOptions<Movement3> {
    fn default() -> Self {
        let p = GridSearchParams::default();
        GridOptions { movement: Movement3::TWENTY_SIX, heuristic: p.heuristic, weight: p.weight }
    }
}

/// A path found on a grid: its cells from start to goal, its cost and the search's counters.
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("...\n").unwrap();
/// let r = grid_plan::bfs(&grid, Cell2::new(0, 0), Cell2::new(2, 0), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!((r.cells.len(), r.cost, r.stats.path_nodes), (3, 2.0, 3));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GridRoute<C> {
    /// The cells, start first and goal last; consecutive cells are one move apart (or, for
    /// the any-angle planners, in line of sight).
    pub cells: Vec<C>,
    /// Cost: length in cells times the cost multipliers of the cells entered.
    pub cost: f64,
    /// Nodes expanded, generated, the largest open list, path nodes.
    pub stats: SearchStats,
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for pp_grid::Grid2 {}
    impl Sealed for pp_grid::Grid3 {}
}

/// A grid the planners of this module search: [`Grid2`] or [`Grid3`].
///
/// ```
/// use pp_graph_search::{Cell3, Grid3, GridOptions, grid_plan};
/// let grid = Grid3::new(3, 3, 3).unwrap();
/// let r = grid_plan::dijkstra(&grid, Cell3::new(0, 0, 0), Cell3::new(2, 2, 2), &GridOptions::default()).unwrap().unwrap();
/// assert!((r.cost - 2.0 * 3f64.sqrt()).abs() < 1e-9);
/// ```
pub trait SearchGrid: sealed::Sealed {
    /// The cell type (`Cell2`, `Cell3`).
    type Cell: Copy;
    /// The movement model (`Movement2`, `Movement3`).
    type Movement: Copy;

    /// Runs `algorithm` from `start` to `goal`.
    ///
    /// # Errors
    /// As [`search_grid2`] / [`search_grid3`].
    fn route(
        &self,
        start: Self::Cell,
        goal: Self::Cell,
        algorithm: Algorithm,
        options: &GridOptions<Self::Movement>,
    ) -> Result<Option<GridRoute<Self::Cell>>, SearchError>;
}

fn params<M>(options: &GridOptions<M>) -> GridSearchParams {
    GridSearchParams { heuristic: options.heuristic, weight: options.weight }
}

impl SearchGrid for Grid2 {
    type Cell = Cell2;
    type Movement = Movement2;

    fn route(
        &self,
        start: Cell2,
        goal: Cell2,
        algorithm: Algorithm,
        options: &GridOptions<Movement2>,
    ) -> Result<Option<GridRoute<Cell2>>, SearchError> {
        let mut state = SearchState::new();
        let p = params(options);
        let (path, stats) =
            crate::search_grid2(self, options.movement, start, &[goal], algorithm, &p, &mut state, &mut NoTrace)?;
        Ok(path.map(|path| GridRoute {
            cells: path.nodes.iter().map(|&n| self.cell(n)).collect(),
            cost: path.cost,
            stats,
        }))
    }
}

impl SearchGrid for Grid3 {
    type Cell = Cell3;
    type Movement = Movement3;

    fn route(
        &self,
        start: Cell3,
        goal: Cell3,
        algorithm: Algorithm,
        options: &GridOptions<Movement3>,
    ) -> Result<Option<GridRoute<Cell3>>, SearchError> {
        let mut state = SearchState::new();
        let p = params(options);
        let (path, stats) =
            crate::search_grid3(self, options.movement, start, &[goal], algorithm, &p, &mut state, &mut NoTrace)?;
        Ok(path.map(|path| GridRoute {
            cells: path.nodes.iter().map(|&n| self.cell(n)).collect(),
            cost: path.cost,
            stats,
        }))
    }
}

/// The result of a grid entry point: a route, no path (`Ok(None)`), or bad input.
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii(".#.\n").unwrap();
/// let r: grid_plan::RouteResult<Cell2> = grid_plan::astar(&grid, Cell2::new(0, 0), Cell2::new(2, 0), &GridOptions::default());
/// assert_eq!(r.unwrap(), None);
/// ```
pub type RouteResult<C> = Result<Option<GridRoute<C>>, SearchError>;

/// Breadth-first search: fewest moves (optimal on unit costs without diagonals).
///
/// # Errors
/// [`SearchError::Grid`] for a start or goal outside the grid or blocked.
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, Movement2, grid_plan};
/// let grid = Grid2::from_ascii(".#.\n...\n").unwrap();
/// let four = GridOptions { movement: Movement2::FOUR, ..GridOptions::default() };
/// let r = grid_plan::bfs(&grid, Cell2::new(0, 0), Cell2::new(2, 0), &four).unwrap().unwrap();
/// assert_eq!(r.cells.len(), 5);
/// assert!(grid_plan::bfs(&grid, Cell2::new(1, 0), Cell2::new(2, 0), &four).is_err()); // start blocked
/// ```
pub fn bfs<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::Bfs, options)
}

/// Depth-first search: some path, not a short one.
///
/// # Errors
/// As [`bfs`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
/// let r = grid_plan::dfs(&grid, Cell2::new(0, 0), Cell2::new(2, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cells.last(), Some(&Cell2::new(2, 2)));
/// ```
pub fn dfs<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::Dfs, options)
}

/// Dijkstra's algorithm: a cheapest path.
///
/// # Errors
/// As [`bfs`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let r = grid_plan::dijkstra(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cost, 8.0);
/// let walled = Grid2::from_ascii(".#.\n").unwrap();
/// assert_eq!(grid_plan::dijkstra(&walled, Cell2::new(0, 0), Cell2::new(2, 0), &GridOptions::default()).unwrap(), None);
/// ```
pub fn dijkstra<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::Dijkstra, options)
}

/// A*: a cheapest path, guided by an admissible heuristic ([`GridOptions::heuristic`]).
///
/// # Errors
/// As [`bfs`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let a = grid_plan::astar(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// let d = grid_plan::dijkstra(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(a.cost, d.cost);
/// ```
pub fn astar<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::Astar, options)
}

/// Weighted A*: at most [`GridOptions::weight`] times the optimal cost, usually faster.
///
/// # Errors
/// As [`bfs`], and [`SearchError::BadParameter`] for a weight below 1 or not finite.
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
/// let o = GridOptions { weight: 3.0, ..GridOptions::default() };
/// let r = grid_plan::weighted_astar(&grid, Cell2::new(0, 0), Cell2::new(3, 2), &o).unwrap().unwrap();
/// assert!(r.cost <= 3.0 * 5.0);
/// let bad = GridOptions { weight: 0.5, ..GridOptions::default() };
/// assert!(grid_plan::weighted_astar(&grid, Cell2::new(0, 0), Cell2::new(3, 2), &bad).is_err());
/// ```
pub fn weighted_astar<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::WeightedAstar, options)
}

/// Bidirectional A*: a cheapest path, searching from both ends.
///
/// # Errors
/// As [`bfs`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let r = grid_plan::bidirectional_astar(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!((r.cost, r.cells.len()), (8.0, 9));
/// ```
pub fn bidirectional_astar<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::BidirectionalAstar, options)
}

/// Greedy best-first search: follows the heuristic alone; fast, not optimal.
///
/// # Errors
/// As [`bfs`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let r = grid_plan::greedy(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert!(8.0 <= r.cost);
/// ```
pub fn greedy<G: SearchGrid>(
    grid: &G,
    start: G::Cell,
    goal: G::Cell,
    options: &GridOptions<G::Movement>,
) -> RouteResult<G::Cell> {
    grid.route(start, goal, Algorithm::Greedy, options)
}

/// Jump point search: an optimal path on a unit-cost 8-connected grid without corner
/// cutting, expanding only jump points. `cells` are the jump points (consecutive ones in a
/// straight or diagonal line).
///
/// # Errors
/// As [`bfs`]; [`SearchError::UnknownName`] for another movement, [`SearchError::BadParameter`]
/// for a grid with costs.
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, Movement2, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let r = grid_plan::jps(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cost, 8.0);
/// let four = GridOptions { movement: Movement2::FOUR, ..GridOptions::default() };
/// assert!(grid_plan::jps(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &four).is_err());
/// ```
pub fn jps(grid: &Grid2, start: Cell2, goal: Cell2, options: &GridOptions<Movement2>) -> RouteResult<Cell2> {
    grid.route(start, goal, Algorithm::Jps, options)
}

/// Jump point search scanning 64 cells per step (block JPS): the jump points of [`jps`].
///
/// # Errors
/// As [`jps`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let (a, b) = (Cell2::new(0, 0), Cell2::new(0, 2));
/// let r = grid_plan::jps_block(&grid, a, b, &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cells, grid_plan::jps(&grid, a, b, &GridOptions::default()).unwrap().unwrap().cells);
/// ```
pub fn jps_block(grid: &Grid2, start: Cell2, goal: Cell2, options: &GridOptions<Movement2>) -> RouteResult<Cell2> {
    grid.route(start, goal, Algorithm::JpsBlock, options)
}

/// JPS+: jump point search over precomputed jump distances (built per grid and cached).
///
/// # Errors
/// As [`jps`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
/// let r = grid_plan::jps_plus(&grid, Cell2::new(0, 0), Cell2::new(0, 2), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cost, 8.0);
/// ```
pub fn jps_plus(grid: &Grid2, start: Cell2, goal: Cell2, options: &GridOptions<Movement2>) -> RouteResult<Cell2> {
    grid.route(start, goal, Algorithm::JpsPlus, options)
}

/// Theta*: an any-angle path (segments in line of sight between cell centres), never
/// longer than the grid-optimal one.
///
/// # Errors
/// As [`jps`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii(".....\n.....\n").unwrap();
/// let r = grid_plan::theta_star(&grid, Cell2::new(0, 0), Cell2::new(4, 1), &GridOptions::default()).unwrap().unwrap();
/// assert_eq!(r.cells, [Cell2::new(0, 0), Cell2::new(4, 1)]); // one straight segment
/// assert!((r.cost - 17f64.sqrt()).abs() < 1e-9);
/// ```
pub fn theta_star(grid: &Grid2, start: Cell2, goal: Cell2, options: &GridOptions<Movement2>) -> RouteResult<Cell2> {
    grid.route(start, goal, Algorithm::ThetaStar, options)
}

/// Lazy Theta*: Theta* checking line of sight only when a node is expanded.
///
/// # Errors
/// As [`jps`].
///
/// ```
/// use pp_graph_search::{Cell2, Grid2, GridOptions, grid_plan};
/// let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
/// let (a, b) = (Cell2::new(0, 0), Cell2::new(3, 2));
/// let lazy = grid_plan::lazy_theta_star(&grid, a, b, &GridOptions::default()).unwrap().unwrap();
/// let grid_optimal = grid_plan::astar(&grid, a, b, &GridOptions::default()).unwrap().unwrap();
/// assert!(lazy.cost <= grid_optimal.cost + 1e-9);
/// ```
pub fn lazy_theta_star(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    options: &GridOptions<Movement2>,
) -> RouteResult<Cell2> {
    grid.route(start, goal, Algorithm::LazyThetaStar, options)
}
