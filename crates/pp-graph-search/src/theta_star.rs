//! Theta* (Nash, Daniel, Koenig and Felner 2007): any-angle A* on a 2D grid.
//!
//! ```text
//! nodes: cell centres; successors: the 8-connected legal steps (no corner cutting)
//! relax s → s' (p = parent(s)):
//!   line_of_sight(p, s')  →  g' = g(p) + |p s'|,  parent(s') = p        (path 2)
//!   otherwise             →  g' = g(s) + |s s'|,  parent(s') = s        (path 1)
//! h = Euclidean distance to the goal; cost = Euclidean length of the corner polyline
//! ```
//! Line of sight is pp-grid's [`pp_grid::los::line_of_sight`] (the supercover rule: the
//! segment between the two centres meets only free cells; between 8-neighbours it equals a
//! legal step), so every segment of a returned path is collision-free and never squeezes
//! between two blocked cells.
//!
//! Path 2 is never longer than path 1 (triangle inequality), so every relaxation is at most
//! the grid relaxation and the Euclidean heuristic is consistent on the grid edges; the
//! usual A* argument then bounds the result: Theta*'s cost is at most the optimal
//! 8-connected grid cost.

use crate::jps::check_grid;
use crate::{NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::los::line_of_sight;
use pp_grid::{Cell2, Grid2, Movement2};

/// Euclidean distance between the centres of the cells with row-major indices `a`, `b`.
#[inline]
pub(crate) fn centre_distance(width: usize, a: usize, b: usize) -> f64 {
    let dx = (a % width) as f64 - (b % width) as f64;
    let dy = (a / width) as f64 - (b / width) as f64;
    (dx * dx + dy * dy).sqrt()
}

/// Euclidean length of the polyline through the centres of `nodes`.
pub(crate) fn polyline_length(width: usize, nodes: &[usize]) -> f64 {
    nodes.windows(2).map(|w| centre_distance(width, w[0], w[1])).sum()
}

/// Checks the input of the any-angle planners and returns the start and goal cells.
pub(crate) fn check_query(grid: &Grid2, start: Cell2, goal: Cell2) -> Result<(Cell2, Cell2), SearchError> {
    check_grid(grid)?;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    Ok((start, goal))
}

/// Line of sight between the cells with row-major indices `a`, `b`.
#[inline]
pub(crate) fn sight(grid: &Grid2, a: usize, b: usize) -> bool {
    line_of_sight(grid, grid.cell(a), grid.cell(b))
}

/// Theta* (Nash, Daniel, Koenig and Felner, "Theta*: Any-Angle Path Planning on Grids",
/// AAAI 2007): a short any-angle path from `start` to `goal` whose segments join cell centres
/// in line of sight.
///
/// Computes: [`NodePath::nodes`] = the corner cells (row-major indices), start first and goal
/// last, every consecutive pair in line of sight ([`pp_grid::los::line_of_sight`]);
/// [`NodePath::cost`] = the Euclidean length of that polyline in cell widths. The cost is at most
/// the optimal 8-connected grid cost (module docs) and usually a few percent below it; it is
/// not guaranteed to be the shortest any-angle path.
///
/// Input contract: a grid without per-cell costs (Theta* measures Euclidean length only; a
/// cost layer is refused rather than silently ignored). The state is reused across queries.
///
/// # Complexity
/// A* over the cells (O(V log V)), plus one line-of-sight test per generated node, each
/// O(its length).
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked;
/// [`SearchError::BadParameter`] when the grid has a cost layer. No path is `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{theta_star, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// ......
/// ......
/// ......
/// ").unwrap();
/// let (path, _) = theta_star(&grid, Cell2::new(0, 0), Cell2::new(5, 2), &mut SearchState::new(), &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert_eq!(path.nodes, vec![0, grid.index(Cell2::new(5, 2))]); // one straight segment
/// assert!((path.cost - 29f64.sqrt()).abs() < 1e-12);
/// ```
pub fn theta_star<T: Trace>(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let (start, goal) = check_query(grid, start, goal)?;
    let w = grid.width() as usize;
    let (s, t) = (grid.index(start), grid.index(goal));
    state.begin(grid.n_cells());
    let mut stats = SearchStats::default();
    state.set(s, 0.0, None);
    state.push(s, centre_distance(w, s, t), 0.0);
    stats.generated = 1;
    trace.generated(s);
    let mut found = false;
    while let Some(u) = state.pop_open() {
        state.close(u);
        stats.expanded += 1;
        trace.expanded(u);
        if u == t {
            found = true;
            break;
        }
        let gu = state.g(u);
        let pu = state.parent(u);
        grid.for_each_neighbor(u, Movement2::EIGHT, |v, step| {
            if state.is_closed(v) {
                return;
            }
            let (g, parent) = match pu {
                Some(p) => {
                    // Path 2 is never longer than path 1, so when it cannot improve `v`
                    // neither can path 1: skip the line-of-sight test (same decisions).
                    let via_parent = state.g(p) + centre_distance(w, p, v);
                    if state.g(v) <= via_parent {
                        return;
                    }
                    if sight(grid, p, v) { (via_parent, p) } else { (gu + step, u) }
                }
                None => (gu + step, u),
            };
            if g < state.g(v) {
                state.set(v, g, Some(parent));
                state.push(v, g + centre_distance(w, v, t), g);
                stats.generated += 1;
                trace.generated(v);
            }
        });
    }
    stats.max_open = state.max_open();
    Ok((found.then(|| finish(state, t, w, &mut stats)), stats))
}

/// The path to `t` from the parent chain, with its polyline length.
pub(crate) fn finish(state: &SearchState, t: usize, width: usize, stats: &mut SearchStats) -> NodePath {
    let nodes = state.path_to(t);
    stats.path_nodes = nodes.len();
    NodePath { cost: polyline_length(width, &nodes), nodes }
}
