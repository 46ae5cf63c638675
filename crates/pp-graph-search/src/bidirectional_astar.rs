//! Bidirectional A*.

use crate::{NodeHeuristic, NodePath, ReverseGraph, SearchState, SearchStats, Trace};

/// Bidirectional A* (Pohl 1971, front-to-end): two A* searches, forward from `start` with
/// `to_goal` and backward from every goal (over [`ReverseGraph`] edges) with `to_start`,
/// expanding on each step the side with fewer open nodes.
///
/// ```text
/// μ = the cheapest start→goal path seen through a node labelled by both searches
/// stop when min f_forward ≥ μ or min f_backward ≥ μ (or either open list is empty)
/// ```
/// Each minimum f is a lower bound on every path not yet seen (closed nodes hold optimal
/// g for consistent heuristics), so the stop rule returns an optimal path (to 2⁻³¹ relative:
/// the open list orders priorities to 2⁻³², see [`SearchState`]).
///
/// Input contract: edge costs finite and ≥ 0; `to_goal` consistent toward the goals
/// (`h(u) ≤ c(u, v) + h(v)`), `to_start` consistent toward `start` on reversed edges
/// (`h(v) ≤ c(u, v) + h(u)`); both finite and ≥ 0. With several goals the backward search
/// starts from all of them (a virtual super-goal).
///
/// No path (`None`) from a start that fails [`crate::Graph::is_valid_node`] (a blocked grid
/// cell); goals that fail it are never reached.
///
/// Memory: uses a second direction inside `state` (allocated on first use).
///
/// # Complexity
/// O((V + E) log V) worst case.
///
/// # Panics
/// If `start` or a goal is `>= graph.n_nodes()`, or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{bidirectional_astar, GridGraph2, GridHeuristic, NoTrace, Octile, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .....
/// ").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let (start, goal) = (Cell2::new(0, 1), Cell2::new(4, 1));
/// let to_goal = GridHeuristic::new(&g, Octile, std::slice::from_ref(&goal));
/// let to_start = GridHeuristic::new(&g, Octile, std::slice::from_ref(&start));
/// let (path, _) = bidirectional_astar(&g, grid.index(start), &[grid.index(goal)], &to_goal, &to_start,
///     &mut SearchState::new(), &mut NoTrace);
/// let path = path.unwrap();
/// assert_eq!(path.cost, 6.0); // around the wall, no corner cutting
/// assert_eq!(path.nodes.first(), Some(&grid.index(start)));
/// assert_eq!(path.nodes.last(), Some(&grid.index(goal)));
/// // From inside the wall, or to it: no path (issue 17).
/// let wall = grid.index(Cell2::new(2, 1));
/// let search = |s, t| bidirectional_astar(&g, s, &[t], &to_goal, &to_start, &mut SearchState::new(), &mut NoTrace).0;
/// assert!(search(wall, grid.index(goal)).is_none() && search(wall, wall).is_none());
/// assert!(search(grid.index(start), wall).is_none());
/// ```
pub fn bidirectional_astar<G, HF, HB, T>(
    graph: &G,
    start: usize,
    goals: &[usize],
    to_goal: &HF,
    to_start: &HB,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: ReverseGraph + ?Sized,
    HF: NodeHeuristic + ?Sized,
    HB: NodeHeuristic + ?Sized,
    T: Trace,
{
    let n = graph.n_nodes();
    assert!(start < n, "start node {start} is out of range for a graph of {n} nodes");
    let mut bwd = std::mem::take(state.backward_mut());
    let fwd = state;
    fwd.begin(n);
    bwd.begin(n);
    let mut stats = SearchStats::default();
    let mut best = Meeting { cost: f64::INFINITY, node: usize::MAX };
    for &t in goals {
        assert!(t < n, "goal node {t} is out of range for a graph of {n} nodes");
    }
    // A blocked start has no path, even to itself, and a blocked goal is never reached:
    // their neighbours are free, so either search would walk out of the wall.
    if !graph.is_valid_node(start) {
        *fwd.backward_mut() = bwd;
        return (None, stats);
    }

    fwd.set(start, 0.0, None);
    fwd.push(start, to_goal.estimate(start), 0.0);
    stats.generated += 1;
    trace.generated(start);
    for &t in goals.iter().filter(|&&t| graph.is_valid_node(t)) {
        if !bwd.is_reached(t) {
            bwd.set(t, 0.0, None);
            bwd.push(t, to_start.estimate(t), 0.0);
            stats.generated += 1;
            trace.generated(t);
        }
    }
    if bwd.is_reached(start) {
        best = Meeting { cost: 0.0, node: start };
    }
    let mut max_open = fwd.open_count() + bwd.open_count();

    while let (Some(ff), Some(fb)) = (fwd.min_open_priority(), bwd.min_open_priority()) {
        // The open priorities are rounded down to 2⁻³² relative (see `SearchState`): stop
        // when μ is within that rounding of a bound, or equal paths would keep the search going.
        if best.cost <= ff * PRIORITY_SLACK || best.cost <= fb * PRIORITY_SLACK {
            break;
        }
        if fwd.open_count() <= bwd.open_count() {
            stats.generated += expand::<Forward, _, _, _>(graph, fwd, &bwd, to_goal, &mut best, trace);
        } else {
            stats.generated += expand::<Backward, _, _, _>(graph, &mut bwd, fwd, to_start, &mut best, trace);
        }
        stats.expanded += 1;
        max_open = max_open.max(fwd.open_count() + bwd.open_count());
    }
    stats.max_open = max_open;

    let path = best.cost.is_finite().then(|| best.path(fwd.path_to(best.node), |v| bwd.parent(v)));
    stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
    *fwd.backward_mut() = bwd;
    (path, stats)
}

/// 1 + the relative rounding of open-list priorities (plus one more unit for safety).
const PRIORITY_SLACK: f64 = 1.0 + 1.0 / (1u64 << 31) as f64;

/// The best meeting point so far (shared with [`crate::nbs`]).
pub(crate) struct Meeting {
    pub(crate) cost: f64,
    pub(crate) node: usize,
}

impl Meeting {
    /// The path through the meeting node: `to_meeting` (start … meeting node, from the forward
    /// half), then the backward half's parents up to the goal.
    pub(crate) fn path(
        &self,
        mut to_meeting: Vec<usize>,
        backward_parent: impl Fn(usize) -> Option<usize>,
    ) -> NodePath {
        let mut at = self.node;
        while let Some(next) = backward_parent(at) {
            to_meeting.push(next);
            at = next;
        }
        NodePath { nodes: to_meeting, cost: self.cost }
    }
}

/// Which edges a half of the search follows (shared with [`crate::nbs`]).
pub(crate) trait Direction {
    fn each_edge<G: ReverseGraph + ?Sized>(graph: &G, node: usize, f: impl FnMut(usize, f64));
    fn report<T: Trace>(trace: &mut T, node: usize);
}

pub(crate) struct Forward;
pub(crate) struct Backward;

impl Direction for Forward {
    #[inline]
    fn each_edge<G: ReverseGraph + ?Sized>(graph: &G, node: usize, f: impl FnMut(usize, f64)) {
        graph.for_each_successor(node, f);
    }
    #[inline]
    fn report<T: Trace>(trace: &mut T, node: usize) {
        trace.expanded(node);
    }
}

impl Direction for Backward {
    #[inline]
    fn each_edge<G: ReverseGraph + ?Sized>(graph: &G, node: usize, f: impl FnMut(usize, f64)) {
        graph.for_each_predecessor(node, f);
    }
    #[inline]
    fn report<T: Trace>(trace: &mut T, node: usize) {
        trace.expanded_backward(node);
    }
}

/// Expands the best open node of `this` side; returns the number of nodes generated.
#[inline]
fn expand<D, G, H, T>(
    graph: &G,
    this: &mut SearchState,
    other: &SearchState,
    h: &H,
    best: &mut Meeting,
    trace: &mut T,
) -> usize
where
    D: Direction,
    G: ReverseGraph + ?Sized,
    H: NodeHeuristic + ?Sized,
    T: Trace,
{
    // Cannot fail: the caller saw a non-empty open list.
    let u = this.pop_open().expect("open list is non-empty");
    this.close(u);
    D::report(trace, u);
    let gu = this.g(u);
    let mut generated = 0;
    D::each_edge(graph, u, |v, c| {
        if this.is_closed(v) {
            return;
        }
        let gv = gu + c;
        if gv < this.g(v) {
            this.set(v, gv, Some(u));
            this.push(v, gv + h.estimate(v), gv);
            generated += 1;
            trace.generated(v);
            let through = gv + other.g(v);
            if through < best.cost {
                *best = Meeting { cost: through, node: v };
            }
        }
    });
    generated
}
