//! A*.

use crate::best_first::{Priority, best_first};
use crate::{Goal, Graph, NodeHeuristic, NodePath, SearchState, SearchStats, Trace};

struct GPlusH<'h, H: ?Sized>(&'h H);

impl<H: NodeHeuristic + ?Sized> Priority for GPlusH<'_, H> {
    #[inline]
    fn priority(&self, node: usize, g: f64) -> f64 {
        g + self.0.estimate(node)
    }
}

/// A* (Hart, Nilsson and Raphael 1968): a cheapest path from `start` to a goal, guided by
/// `heuristic`, expanding nodes by `f = g + h` with ties broken toward larger `g`.
///
/// Input contract: edge costs finite and ≥ 0; `heuristic` finite, ≥ 0 and consistent
/// (all [`crate::GridHeuristic`]s are, under the movement models listed in
/// [`crate::heuristic`]). Closed nodes are not reopened, so an admissible but inconsistent
/// heuristic may return a suboptimal path.
///
/// # Complexity
/// O((V + E) log V) worst case; with a good heuristic far fewer nodes are expanded.
///
/// On 2D grids [`crate::grid_astar()`] computes the same costs two to four times as fast
/// (exact fixed-point costs and a bucket queue; see `cargo xtask bench`);
/// [`crate::search_grid2`] uses it.
///
/// No path (`None`) from a start that fails [`Graph::is_valid_node`], such as a blocked
/// cell of a [`crate::GridGraph2`]: its successors are its free neighbours, so a search
/// would otherwise leave the wall it starts in.
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{astar, GridGraph2, GridHeuristic, NoTrace, Octile, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ....
/// .##.
/// ....
/// ").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let goal = Cell2::new(3, 2);
/// let h = GridHeuristic::new(&g, Octile, std::slice::from_ref(&goal));
/// let (path, _) = astar(&g, 0, &grid.index(goal), &h, &mut SearchState::new(), &mut NoTrace);
/// let path = path.unwrap();
/// assert_eq!(path.cost, 5.0); // no corner cutting past the wall
/// assert_eq!(path.nodes.len(), 6);
/// // From inside the wall: no path (issue 17).
/// let wall = grid.index(Cell2::new(1, 1));
/// assert!(astar(&g, wall, &grid.index(goal), &h, &mut SearchState::new(), &mut NoTrace).0.is_none());
/// assert!(astar(&g, wall, &wall, &h, &mut SearchState::new(), &mut NoTrace).0.is_none());
/// ```
pub fn astar<G, Q, H, T>(
    graph: &G,
    start: usize,
    goal: &Q,
    heuristic: &H,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: Graph + ?Sized,
    Q: Goal + ?Sized,
    H: NodeHeuristic + ?Sized,
    T: Trace,
{
    best_first(graph, start, goal, &GPlusH(heuristic), state, trace)
}
