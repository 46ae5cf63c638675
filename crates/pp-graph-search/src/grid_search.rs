//! One call to run any algorithm of this crate on a grid: [`search_grid2`], [`search_grid3`].

use crate::{
    Algorithm, Chebyshev, Euclidean, GridCoords, GridGraph2, GridGraph3, GridHeuristic, Heuristic, HeuristicKind,
    Manhattan, NodePath, Octile, ReverseGraph, SearchError, SearchState, SearchStats, Trace, Weight, Zero,
};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, Movement2, Movement3};

/// Parameters of [`search_grid2`] / [`search_grid3`].
///
/// ```
/// use pp_graph_search::{GridSearchParams, HeuristicKind};
/// let p = GridSearchParams::default();
/// assert_eq!(p.heuristic, HeuristicKind::Auto);
/// assert_eq!(p.weight, 1.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSearchParams {
    /// Heuristic for `astar`, `weighted-astar`, `bidirectional-astar` and `greedy` (ignored by
    /// the others). Default: [`HeuristicKind::Auto`] (Manhattan on 4-/6-connected grids,
    /// Octile otherwise). Scaled by the grid's smallest cost multiplier.
    pub heuristic: HeuristicKind,
    /// Heuristic weight `w` of `weighted-astar` (dimensionless, `1 ≤ w < ∞`; ignored by the
    /// others). Default: 1.5.
    pub weight: f64,
}

impl Default for GridSearchParams {
    fn default() -> Self {
        GridSearchParams { heuristic: HeuristicKind::Auto, weight: 1.5 }
    }
}

/// Runs `algorithm` on a 2D grid from `start` to the first of `goals` reached.
///
/// Validates the input first: start and goals inside the grid and free, at least one goal,
/// the weight for `weighted-astar`. Path nodes are cell indices (see
/// [`GridGraph2::path_cells`]); cost is in cell lengths times cost multipliers.
///
/// Builds a [`GridGraph2`] per call, which scans the cost layer once when the grid has costs;
/// call the algorithm functions on a reused `GridGraph2` to avoid that.
///
/// `dijkstra`, and `astar` with the movement model's default heuristic
/// ([`HeuristicKind::Auto`]), to one goal run on the grid fast path ([`crate::grid_astar()`],
/// [`crate::grid_dijkstra()`]: exact fixed-point costs, a bucket queue, a padded byte map cached
/// per thread for the last grid and movement seen); the others, and those with several goals
/// or another heuristic, on the generic searches over a [`GridGraph2`].
///
/// # Errors
/// [`SearchError::Grid`] (start or goal out of bounds or blocked), [`SearchError::NoGoal`],
/// [`SearchError::BadParameter`] (weight). For the [`Algorithm::UNIT_GRID2`] planners also
/// [`SearchError::UnknownName`] (a movement other than [`Movement2::EIGHT`]) and
/// [`SearchError::BadParameter`] (a cost layer, or more than one goal); their preprocessed
/// maps (block JPS, JPS+) are cached per thread for the last grid seen.
///
/// # Examples
/// ```
/// use pp_graph_search::{search_grid2, Algorithm, GridSearchParams, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ....
/// .##.
/// ....
/// ").unwrap();
/// let mut state = SearchState::new();
/// for algorithm in Algorithm::ALL {
///     let (path, stats) = search_grid2(&grid, Movement2::EIGHT, Cell2::new(0, 0), &[Cell2::new(3, 2)],
///         algorithm, &GridSearchParams::default(), &mut state, &mut NoTrace).unwrap();
///     assert!(path.is_some() && 0 < stats.expanded);
/// }
/// let bad = search_grid2(&grid, Movement2::EIGHT, Cell2::new(1, 1), &[Cell2::new(3, 2)],
///     Algorithm::Astar, &GridSearchParams::default(), &mut state, &mut NoTrace);
/// assert!(bad.is_err());
/// ```
#[allow(clippy::too_many_arguments)] // the one stable entry point the facade and xtask call
pub fn search_grid2<T: Trace>(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goals: &[Cell2],
    algorithm: Algorithm,
    params: &GridSearchParams,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let kind = params.heuristic.resolve2(movement);
    // The grid fast path (exact fixed-point costs, a bucket queue, a padded byte map cached per
    // thread): A* with the default heuristic of the movement model, and Dijkstra, to one goal.
    // It checks start and goal itself (same errors, same order), so no `GridGraph2` is built.
    let default_kind = HeuristicKind::Auto.resolve2(movement);
    if let [goal] = goals
        && (algorithm == Algorithm::Dijkstra || (algorithm == Algorithm::Astar && kind == default_kind))
    {
        let fast = state.grid.get_or_insert_with(Box::default);
        let heuristic = algorithm == Algorithm::Astar;
        return crate::grid_astar::search_cached(grid, movement, start, *goal, heuristic, fast, trace);
    }
    let graph = GridGraph2::new(grid, movement);
    let start_node = graph.free_node("start", start)?;
    let mut goal_nodes = std::mem::take(&mut state.goal_scratch);
    goal_nodes.clear();
    for &g in goals {
        match graph.free_node("goal", g) {
            Ok(n) => goal_nodes.push(n),
            Err(e) => {
                state.goal_scratch = goal_nodes;
                return Err(e);
            }
        }
    }
    if algorithm.needs_unit_grid2() {
        state.goal_scratch = goal_nodes;
        return crate::jps::search_unit_grid2(grid, movement, start, goals, algorithm, state, trace);
    }
    let result = run(&graph, start, start_node, goals, &goal_nodes, algorithm, kind, params.weight, state, trace);
    state.goal_scratch = goal_nodes;
    result
}

/// Runs `algorithm` on a 3D voxel grid from `start` to the first of `goals` reached.
///
/// As [`search_grid2`]; path nodes are voxel indices (see [`GridGraph3::path_cells`]).
/// `dijkstra`, and `astar` with the movement model's default heuristic, to one goal run on
/// the voxel fast path ([`crate::voxel_astar()`], [`crate::voxel_dijkstra()`]: exact
/// fixed-point costs, a bucket queue, a padded byte map cached per thread for the last grid
/// and movement seen); the others on the generic searches over a [`GridGraph3`].
///
/// # Errors
/// [`SearchError::Grid`], [`SearchError::NoGoal`], [`SearchError::BadParameter`];
/// [`SearchError::UnknownName`] for the 2D-only [`Algorithm::UNIT_GRID2`] planners.
///
/// # Examples
/// ```
/// use pp_graph_search::{search_grid3, Algorithm, GridSearchParams, NoTrace, SearchState};
/// use pp_grid::{Cell3, Grid3, Movement3};
/// let grid = Grid3::new(4, 4, 4).unwrap();
/// let (path, _) = search_grid3(&grid, Movement3::TWENTY_SIX, Cell3::new(0, 0, 0), &[Cell3::new(3, 3, 3)],
///     Algorithm::Astar, &GridSearchParams::default(), &mut SearchState::new(), &mut NoTrace).unwrap();
/// assert!((path.unwrap().cost - 3.0 * 3f64.sqrt()).abs() < 1e-9);
/// ```
#[allow(clippy::too_many_arguments)] // the one stable entry point the facade and xtask call
pub fn search_grid3<T: Trace>(
    grid: &Grid3,
    movement: Movement3,
    start: Cell3,
    goals: &[Cell3],
    algorithm: Algorithm,
    params: &GridSearchParams,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    if algorithm.needs_unit_grid2() {
        return Err(SearchError::UnknownName {
            what: "algorithm for 3D grids",
            name: algorithm.name().to_string(),
            expected: Algorithm::ALL.map(Algorithm::name).join(", "),
        });
    }
    // The voxel fast path (exact fixed-point costs, a bucket queue, a padded byte map cached
    // per thread): A* with the default heuristic of the movement model, and Dijkstra, to one
    // goal. It checks start and goal itself (same errors, same order).
    let kind = params.heuristic.resolve3(movement);
    if let [goal] = goals
        && (algorithm == Algorithm::Dijkstra
            || (algorithm == Algorithm::Astar && kind == HeuristicKind::Auto.resolve3(movement)))
    {
        let fast = state.voxel.get_or_insert_with(Box::default);
        let heuristic = algorithm == Algorithm::Astar;
        return crate::voxel_astar::search_cached(grid, movement, start, *goal, heuristic, fast, trace);
    }
    let graph = GridGraph3::new(grid, movement);
    let start_node = graph.free_node("start", start)?;
    let mut goal_nodes = std::mem::take(&mut state.goal_scratch);
    goal_nodes.clear();
    for &g in goals {
        match graph.free_node("goal", g) {
            Ok(n) => goal_nodes.push(n),
            Err(e) => {
                state.goal_scratch = goal_nodes;
                return Err(e);
            }
        }
    }
    let result = run(&graph, start, start_node, goals, &goal_nodes, algorithm, kind, params.weight, state, trace);
    state.goal_scratch = goal_nodes;
    result
}

#[allow(clippy::too_many_arguments)]
fn run<G: GridCoords + ReverseGraph, T: Trace>(
    graph: &G,
    start: G::Cell,
    start_node: usize,
    goals: &[G::Cell],
    goal_nodes: &[usize],
    algorithm: Algorithm,
    kind: HeuristicKind,
    weight: f64,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    if goal_nodes.is_empty() {
        return Err(SearchError::NoGoal);
    }
    let weight = if algorithm == Algorithm::WeightedAstar { Weight::new(weight)? } else { Weight::default() };
    let q = Query { graph, start, start_node, goals, goal_nodes, algorithm, weight };
    Ok(match kind {
        HeuristicKind::Manhattan => q.run(Manhattan, state, trace),
        HeuristicKind::Euclidean => q.run(Euclidean, state, trace),
        HeuristicKind::Octile | HeuristicKind::Auto => q.run(Octile, state, trace),
        HeuristicKind::Chebyshev => q.run(Chebyshev, state, trace),
        HeuristicKind::Zero => q.run(Zero, state, trace),
    })
}

struct Query<'a, G: GridCoords> {
    graph: &'a G,
    start: G::Cell,
    start_node: usize,
    goals: &'a [G::Cell],
    goal_nodes: &'a [usize],
    algorithm: Algorithm,
    weight: Weight,
}

impl<G: GridCoords + ReverseGraph> Query<'_, G> {
    fn run<H: Heuristic, T: Trace>(
        &self,
        metric: H,
        state: &mut SearchState,
        trace: &mut T,
    ) -> (Option<NodePath>, SearchStats) {
        if let [goal] = self.goal_nodes {
            self.run_goal(metric, goal, state, trace)
        } else {
            self.run_goal(metric, self.goal_nodes, state, trace)
        }
    }

    fn run_goal<H: Heuristic, Q: crate::Goal + ?Sized, T: Trace>(
        &self,
        metric: H,
        goal: &Q,
        state: &mut SearchState,
        trace: &mut T,
    ) -> (Option<NodePath>, SearchStats) {
        let (g, s) = (self.graph, self.start_node);
        let h = GridHeuristic::new(g, metric, self.goals);
        match self.algorithm {
            Algorithm::Bfs => crate::bfs(g, s, goal, state, trace),
            Algorithm::Dfs => crate::dfs(g, s, goal, state, trace),
            Algorithm::Dijkstra => crate::dijkstra(g, s, goal, state, trace),
            Algorithm::Astar => crate::astar(g, s, goal, &h, state, trace),
            Algorithm::WeightedAstar => crate::weighted_astar(g, s, goal, &h, self.weight, state, trace),
            Algorithm::BidirectionalAstar => {
                let starts = std::slice::from_ref(&self.start);
                let back = GridHeuristic::new(g, metric, starts);
                crate::bidirectional_astar(g, s, self.goal_nodes, &h, &back, state, trace)
            }
            Algorithm::Nbs => {
                let back = GridHeuristic::new(g, metric, std::slice::from_ref(&self.start));
                crate::nbs::search_cached(g, s, self.goal_nodes, &h, &back, trace)
            }
            Algorithm::Greedy => crate::greedy(g, s, goal, &h, state, trace),
            // Dispatched by `search_grid2` before `run` and refused by `search_grid3`.
            Algorithm::Jps
            | Algorithm::JpsBlock
            | Algorithm::JpsPlus
            | Algorithm::Jps2
            | Algorithm::Jps2Plus
            | Algorithm::ThetaStar
            | Algorithm::LazyThetaStar => (None, SearchStats::default()),
        }
    }
}
