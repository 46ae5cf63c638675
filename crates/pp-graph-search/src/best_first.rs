//! The best-first search loop shared by Dijkstra, A*, weighted A* and greedy best-first:
//! they differ only in the priority `f(node, g)`.

use crate::{Goal, Graph, NodePath, SearchState, SearchStats, Trace};

/// The priority of a node reached with cost `g`.
pub(crate) trait Priority {
    /// `f(node, g)`: finite and ≥ 0.
    fn priority(&self, node: usize, g: f64) -> f64;
}

/// Best-first search from `start` until a goal is expanded. Closed nodes are never reopened
/// (optimal for consistent priorities; for weighted A* the w-bound still holds). No path
/// from a start that fails `Graph::is_valid_node` (a blocked grid cell).
///
/// # Panics
/// If `start` or a successor index is `>= graph.n_nodes()`.
#[inline]
pub(crate) fn best_first<G, Q, P, T>(
    graph: &G,
    start: usize,
    goal: &Q,
    priority: &P,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: Graph + ?Sized,
    Q: Goal + ?Sized,
    P: Priority,
    T: Trace,
{
    let n = graph.n_nodes();
    assert!(start < n, "start node {start} is out of range for a graph of {n} nodes");
    state.begin(n);
    let mut stats = SearchStats::default();
    // A blocked start (a grid cell that is not free) has no path, even to itself: its
    // successors are the free neighbours, which used to make a path out of a wall.
    if !graph.is_valid_node(start) {
        return (None, stats);
    }
    state.set(start, 0.0, None);
    state.push(start, priority.priority(start, 0.0), 0.0);
    stats.generated = 1;
    trace.generated(start);
    while let Some(u) = state.pop_open() {
        state.close(u);
        stats.expanded += 1;
        trace.expanded(u);
        if goal.is_goal(u) {
            let nodes = state.path_to(u);
            stats.path_nodes = nodes.len();
            stats.max_open = state.max_open();
            return (Some(NodePath { nodes, cost: state.g(u) }), stats);
        }
        let gu = state.g(u);
        let mut generated = 0;
        graph.for_each_successor(u, |v, c| {
            debug_assert!(c >= 0.0, "edge cost {c} from {u} to {v} is negative");
            let gv = gu + c;
            if state.relax(v, gv, u) {
                state.push(v, priority.priority(v, gv), gv);
                generated += 1;
                trace.generated(v);
            }
        });
        stats.generated += generated;
    }
    stats.max_open = state.max_open();
    (None, stats)
}
