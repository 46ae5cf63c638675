//! Lazy Theta* (Nash, Koenig and Tovey 2010): Theta* with line-of-sight checks deferred
//! from generation to expansion.
//!
//! ```text
//! generate s' from s:   g' = g(p) + |p s'|, parent(s') = p      (p = parent(s), or s at the start)
//!                       assumed, not checked
//! expand s (SetVertex): if ¬line_of_sight(parent(s), s):
//!                         parent(s) = argmin over closed 8-neighbours n of g(n) + |n s|
//!                         g(s)      = that minimum
//! h = Euclidean distance to the goal; cost = Euclidean length of the corner polyline
//! ```
//! One line-of-sight test per expansion instead of one per generated node (about 8 times
//! fewer). The price: a node's key may be optimistic when it is popped, so unlike Theta*
//! the result is not bounded by the grid-optimal cost in every case (it almost always is;
//! the tests measure it).

use crate::theta_star::{centre_distance, check_query, finish, sight};
use crate::{NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2, Movement2};

/// Lazy Theta* (Nash, Koenig and Tovey, "Lazy Theta*: Any-Angle Path Planning and NodePath
/// Length Analysis in 3D", AAAI 2010), on a 2D grid: a short any-angle path from `start` to
/// `goal` with one line-of-sight test per expanded node.
///
/// Computes: [`NodePath::nodes`] = the corner cells (row-major indices), start first and goal
/// last, every consecutive pair in line of sight ([`pp_grid::los::line_of_sight`], checked
/// before a node is expanded); [`NodePath::cost`] = the Euclidean length of that polyline in
/// cell widths. Usually as short as [`crate::theta_star()`]'s path; neither is guaranteed
/// shortest among any-angle paths.
///
/// Input contract: a grid without per-cell costs (refused rather than ignored). The state
/// is reused across queries.
///
/// # Complexity
/// A* over the cells (O(V log V)), plus one line-of-sight test per expansion, each O(its
/// length).
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked;
/// [`SearchError::BadParameter`] when the grid has a cost layer. No path is `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{lazy_theta_star, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// ........
/// ........
/// ...#....
/// ........
/// ").unwrap();
/// let (s, t) = (Cell2::new(0, 3), Cell2::new(7, 0));
/// let (path, stats) = lazy_theta_star(&grid, s, t, &mut SearchState::new(), &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert_eq!(path.nodes.first(), Some(&grid.index(s)));
/// assert_eq!(path.nodes.last(), Some(&grid.index(t)));
/// assert!(58f64.sqrt() < path.cost); // the straight line crosses the obstacle
/// assert!(path.cost < 4.0 + 3.0 * 2f64.sqrt()); // shorter than the best grid path
/// assert_eq!(stats.path_nodes, path.nodes.len());
/// ```
pub fn lazy_theta_star<T: Trace>(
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
        if let Some(p) = state.parent(u)
            && !sight(grid, p, u)
        {
            let mut best = (f64::INFINITY, u);
            grid.for_each_neighbor(u, Movement2::EIGHT, |n, step| {
                if state.is_closed(n) && state.g(n) + step < best.0 {
                    best = (state.g(n) + step, n);
                }
            });
            // The node that generated `u` is a closed neighbour, so `best` is finite.
            state.set(u, best.0, Some(best.1));
        }
        state.close(u);
        stats.expanded += 1;
        trace.expanded(u);
        if u == t {
            found = true;
            break;
        }
        let p = state.parent(u).unwrap_or(u);
        let gp = state.g(p);
        grid.for_each_neighbor(u, Movement2::EIGHT, |v, _| {
            if state.is_closed(v) {
                return;
            }
            let g = gp + centre_distance(w, p, v);
            if g < state.g(v) {
                state.set(v, g, Some(p));
                state.push(v, g + centre_distance(w, v, t), g);
                stats.generated += 1;
                trace.generated(v);
            }
        });
    }
    stats.max_open = state.max_open();
    Ok((found.then(|| finish(state, t, w, &mut stats)), stats))
}
