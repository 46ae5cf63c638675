//! Dijkstra's algorithm.

use crate::best_first::{Priority, best_first};
use crate::{Goal, Graph, NodePath, SearchState, SearchStats, Trace};

struct ByCost;

impl Priority for ByCost {
    #[inline]
    fn priority(&self, _node: usize, g: f64) -> f64 {
        g
    }
}

/// Dijkstra's algorithm (Dijkstra 1959): a cheapest path from `start` to the nearest goal.
///
/// Expands nodes in order of their cost from `start` (ties: node index) and stops when the
/// first goal is expanded, so with several goals it returns a cheapest path to the closest.
///
/// Input contract: edge costs finite and ≥ 0 (see [`Graph`]).
///
/// # Complexity
/// O((V + E) log V) time, O(V) state in `state` (reused, no allocation after the first
/// query on the largest graph except the returned path).
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{dijkstra, GridGraph2, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("...\n##.\n...\n").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::FOUR);
/// let goal = grid.index(Cell2::new(0, 2));
/// let (path, stats) = dijkstra(&g, 0, &goal, &mut SearchState::new(), &mut NoTrace);
/// assert_eq!(path.unwrap().cost, 6.0);
/// assert_eq!(stats.path_nodes, 7);
/// ```
pub fn dijkstra<G, Q, T>(
    graph: &G,
    start: usize,
    goal: &Q,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: Graph + ?Sized,
    Q: Goal + ?Sized,
    T: Trace,
{
    best_first(graph, start, goal, &ByCost, state, trace)
}
