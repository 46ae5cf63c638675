//! Breadth-first search.

use crate::{Goal, Graph, NodePath, SearchState, SearchStats, Trace};

/// Breadth-first search (Moore 1959): a path from `start` to a goal with the fewest edges,
/// ignoring edge costs. Nodes are expanded in FIFO order; the search stops when a goal is
/// expanded. The returned `cost` is the sum of the edge costs along the returned path.
///
/// On a graph whose edges all cost the same (a 4-connected grid without costs) the
/// fewest-edges path is also a cheapest one.
///
/// # Complexity
/// O(V + E) time; O(V) state in `state`.
///
/// No path (`None`) from a start that fails [`Graph::is_valid_node`], such as a blocked
/// cell of a [`crate::GridGraph2`].
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{bfs, GridGraph2, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// .#.
/// .#.
/// ...
/// ").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::FOUR);
/// let (path, stats) = bfs(&g, 0, &grid.index(Cell2::new(2, 0)), &mut SearchState::new(), &mut NoTrace);
/// assert_eq!(path.unwrap().nodes.len(), 7);
/// assert_eq!(stats.path_nodes, 7);
/// // From inside the wall: no path (issue 17).
/// let wall = grid.index(Cell2::new(1, 0));
/// assert!(bfs(&g, wall, &grid.index(Cell2::new(2, 0)), &mut SearchState::new(), &mut NoTrace).0.is_none());
/// assert!(bfs(&g, wall, &wall, &mut SearchState::new(), &mut NoTrace).0.is_none());
/// ```
pub fn bfs<G, Q, T>(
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
    let n = graph.n_nodes();
    assert!(start < n, "start node {start} is out of range for a graph of {n} nodes");
    // A blocked start (a grid cell that is not free) has no path, even to itself: its
    // successors are its free neighbours, so the search would walk out of the wall.
    if !graph.is_valid_node(start) {
        state.begin(n);
        return (None, SearchStats::default());
    }
    state.begin(n);
    let mut stats = SearchStats { generated: 1, ..SearchStats::default() };
    let mut fifo = std::mem::take(&mut state.fifo);
    state.set(start, 0.0, None);
    trace.generated(start);
    fifo.push(start as u32);
    let mut head = 0;
    let mut found = None;
    while head < fifo.len() {
        let u = fifo[head] as usize;
        head += 1;
        state.close(u);
        stats.expanded += 1;
        trace.expanded(u);
        if goal.is_goal(u) {
            found = Some(u);
            break;
        }
        let gu = state.g(u);
        graph.for_each_successor(u, |v, c| {
            if !state.is_reached(v) {
                state.set(v, gu + c, Some(u));
                fifo.push(v as u32);
                stats.generated += 1;
                trace.generated(v);
            }
        });
    }
    state.fifo = fifo;
    stats.max_open = state.max_open();
    let path = found.map(|u| NodePath { nodes: state.path_to(u), cost: state.g(u) });
    stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
    (path, stats)
}
