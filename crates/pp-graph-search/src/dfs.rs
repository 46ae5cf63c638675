//! Depth-first search.

use crate::{Goal, Graph, NodePath, SearchState, SearchStats, Trace};

/// Depth-first search (Tarjan 1972, iterative form): some path from `start` to a goal,
/// found by always expanding the most recently generated node (the last successor a node
/// lists is explored first). Complete on finite graphs; neither shortest nor cheapest.
///
/// `max_open` reports the largest stack size; `generated` counts stack pushes (a node can be
/// pushed once per edge into it before it is expanded). The returned `cost` is the sum of
/// edge costs along the returned path.
///
/// # Complexity
/// O(V + E) time; O(V) state plus a stack of at most E + 1 entries (16 bytes each).
///
/// No path (`None`) from a start that fails [`Graph::is_valid_node`], such as a blocked
/// cell of a [`crate::GridGraph2`].
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{dfs, AdjacencyGraph, NoTrace, SearchState};
/// let g = AdjacencyGraph::from_edges(4, &[(0, 1, 1.0), (0, 2, 1.0), (2, 3, 2.0), (1, 3, 1.0)]).unwrap();
/// let (path, stats) = dfs(&g, 0, &3, &mut SearchState::new(), &mut NoTrace);
/// let path = path.unwrap();
/// assert_eq!(path.nodes, vec![0, 2, 3]); // the last-listed successor (2) goes first
/// assert_eq!(path.cost, 3.0);
/// assert_eq!(stats.expanded, 3);
/// ```
pub fn dfs<G, Q, T>(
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
    const NO_PARENT: u32 = u32::MAX;
    let n = graph.n_nodes();
    assert!(start < n, "start node {start} is out of range for a graph of {n} nodes");
    state.begin(n);
    // A blocked start (a grid cell that is not free) has no path, even to itself: its
    // successors are its free neighbours, so the search would walk out of the wall.
    if !graph.is_valid_node(start) {
        return (None, SearchStats::default());
    }
    let mut stats = SearchStats { generated: 1, ..SearchStats::default() };
    let mut stack = std::mem::take(&mut state.stack);
    stack.push((start as u32, NO_PARENT, 0.0));
    trace.generated(start);
    let mut max_stack = 1;
    let mut found = None;
    while let Some((u, parent, gu)) = stack.pop() {
        let u = u as usize;
        if state.is_closed(u) {
            continue;
        }
        state.set(u, gu, (parent != NO_PARENT).then_some(parent as usize));
        state.close(u);
        stats.expanded += 1;
        trace.expanded(u);
        if goal.is_goal(u) {
            found = Some(u);
            break;
        }
        graph.for_each_successor(u, |v, c| {
            if !state.is_closed(v) {
                stack.push((v as u32, u as u32, gu + c));
                stats.generated += 1;
                trace.generated(v);
            }
        });
        max_stack = max_stack.max(stack.len());
    }
    stack.clear();
    state.stack = stack;
    stats.max_open = max_stack;
    let path = found.map(|u| NodePath { nodes: state.path_to(u), cost: state.g(u) });
    stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
    (path, stats)
}
