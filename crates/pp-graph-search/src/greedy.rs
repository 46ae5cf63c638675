//! Greedy best-first search.

use crate::best_first::{Priority, best_first};
use crate::{Goal, Graph, NodeHeuristic, NodePath, SearchState, SearchStats, Trace};

struct HOnly<'h, H: ?Sized>(&'h H);

impl<H: NodeHeuristic + ?Sized> Priority for HOnly<'_, H> {
    #[inline]
    fn priority(&self, node: usize, _g: f64) -> f64 {
        self.0.estimate(node)
    }
}

/// Greedy best-first search (Doran and Michie 1966; Pearl 1984): expands the node that
/// looks closest to a goal by `heuristic` alone (`f = h`, ties toward larger `g`), ignoring
/// the cost so far. Fast, complete on finite graphs, not optimal.
///
/// The returned cost is the true cost of the returned path. Input contract as [`crate::astar()`].
///
/// # Complexity
/// O((V + E) log V) worst case; usually far fewer expansions than A*.
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{greedy, GridGraph2, GridHeuristic, NoTrace, Octile, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::new(8, 8).unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let goal = Cell2::new(7, 7);
/// let h = GridHeuristic::new(&g, Octile, std::slice::from_ref(&goal));
/// let (path, stats) = greedy(&g, 0, &grid.index(goal), &h, &mut SearchState::new(), &mut NoTrace);
/// assert_eq!(path.unwrap().nodes.len(), 8);
/// assert_eq!(stats.expanded, 8); // straight down the diagonal
/// ```
pub fn greedy<G, Q, H, T>(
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
    best_first(graph, start, goal, &HOnly(heuristic), state, trace)
}
