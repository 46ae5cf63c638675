//! Lifelong Planning A* (Koenig, Likhachev and Furcy 2004).

use super::{
    CellChange, DynamicError, DynamicGraph, IncrementalTotals, KEY_TOLERANCE, Key, KeyQueue, apply_changes,
    first_search_key, first_search_node, follow, free_node, key_less, key_not_past, over_key_of, requeue, round_key,
};
use crate::{NodePath, SearchStats};

/// LPA*: an incremental A* between a fixed start and a fixed goal while edge costs change.
///
/// It searches forward (`g(s)` = cost from the start, `rhs(s)` = `min over predecessors s'`
/// of `g(s') + c(s', s)`) and after changes re-expands only the nodes whose start distance
/// changed and that matter for the goal. `rhs` is maintained with the same O(1) updates as
/// the optimised D* Lite (lowered directly, recomputed only when its supporting edge got
/// dearer or its supporting node was raised).
///
/// ```text
/// key(s) = [min(g, rhs)(s) + h(s, goal) + km,  min(g, rhs)(s)]
/// the paper's compute_path expands while top key < key(goal) or rhs(goal) ≠ g(goal)
/// ```
///
/// Two departures from the paper, both to expand fewer nodes on k1 ties (on octile grids
/// every cell of the parallelogram between start and goal ties), both keeping its
/// invariants and argued in [`LpaStar::compute_path`]: the first search is a forward A*
/// with ties toward the goal, and later searches keep under- and overconsistent nodes in
/// two queues and stop at an overconsistent k1 tie with the goal (the same two changes as
/// [`super::DStarLite`]'s, mirrored: LPA* searches forward).
///
/// The start is part of the search's root: [`LpaStar::set_start`] discards the search and
/// starts over from the new start (this is the "restart from the current position" form of
/// LPA* for a moving robot; D* Lite is the form that keeps the search).
///
/// Source: S. Koenig, M. Likhachev and D. Furcy, "Lifelong Planning A*", Artificial
/// Intelligence 155 (2004).
///
/// Input contract: edge costs > 0 (the stopping rule's argument needs g to rise strictly
/// along a path; grid costs are ≥ 1), [`DynamicGraph::estimate`] consistent.
///
/// # Complexity
/// The first search is A*-like, O((V + E) log V); later ones expand the changed part.
/// Memory: about 50 bytes per node plus the queues.
///
/// # Errors
/// Construction and `set_start` refuse cells outside the map or blocked; `update_cells`
/// refuses cells outside the map or a cost of 0 (and then applies nothing).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{CellChange, DynamicGrid2, LpaStar};
/// use pp_graph_search::Octile;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .....
/// ").unwrap();
/// let graph = DynamicGrid2::new(grid, Movement2::FOUR, Octile).unwrap();
/// let mut p = LpaStar::new(graph, Cell2::new(0, 1), Cell2::new(4, 1)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 6.0);
/// p.update_cells(&[(Cell2::new(2, 0), CellChange::Block), (Cell2::new(2, 2), CellChange::Block)]).unwrap();
/// assert_eq!(p.compute_path().0, None);
/// let wall: Vec<_> = (1..4).map(|x| (Cell2::new(x, 1), CellChange::Free)).collect();
/// p.update_cells(&wall).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 4.0);
/// ```
#[derive(Debug, Clone)]
pub struct LpaStar<G: DynamicGraph> {
    graph: G,
    start: usize,
    goal: usize,
    /// Key modifier for a moving goal (0 for plain LPA*; see `moving_target`).
    km: f64,
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// The overconsistent nodes (rhs < g), keyed by [`LpaStar::over_key`].
    over: KeyQueue,
    /// The underconsistent nodes (g < rhs), keyed by [`LpaStar::key`].
    under: KeyQueue,
    totals: IncrementalTotals,
    scratch: Vec<(usize, f64)>,
    generated: usize,
    /// Whether the first search (the forward A*, see [`LpaStar::compute_path`]) has run
    /// since the last reset.
    searched: bool,
    /// Every node whose `g` or `rhs` may be finite, once each (flagged in `marked`): what
    /// [`LpaStar::set_start`] has to clear, so a restart costs what the last search touched,
    /// not the map's size.
    touched: Vec<usize>,
    marked: Vec<bool>,
}

impl<G: DynamicGraph> LpaStar<G> {
    /// A planner from `start` to `goal` on `graph`; nothing is searched until
    /// [`LpaStar::compute_path`].
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] for the start or
    /// goal (wrapped in [`DynamicError::Grid`]).
    pub fn new(graph: G, start: G::Cell, goal: G::Cell) -> Result<Self, DynamicError> {
        let start = free_node(&graph, "start", start)?;
        let goal = free_node(&graph, "goal", goal)?;
        let n = graph.n_nodes();
        let mut p = LpaStar {
            graph,
            start,
            goal,
            km: 0.0,
            g: Vec::new(),
            rhs: Vec::new(),
            over: KeyQueue::new(0),
            under: KeyQueue::new(0),
            totals: IncrementalTotals::default(),
            scratch: Vec::new(),
            generated: 0,
            searched: false,
            touched: Vec::new(),
            marked: Vec::new(),
        };
        p.reset(n);
        Ok(p)
    }

    /// Moves the root of the search to `new` and keeps the search (Basic Moving Target D*
    /// Lite): the old root loses its 0 lookahead, the new one gets it, and
    /// `compute_path` repairs the values as after an edge change (a virtual source joined to
    /// the root by a 0-cost edge moved from one node to another).
    pub(crate) fn move_root(&mut self, new: usize) {
        if new == self.start {
            return;
        }
        let old = self.start;
        self.start = new;
        self.rhs[new] = 0.0;
        self.update_vertex(new);
        self.rhs[old] = self.best_predecessor(old);
        self.update_vertex(old);
    }

    /// Moves the goal and keeps the search: `km += h(old goal, new goal)` keeps every queued
    /// key a lower bound of its key under the new heuristic (triangle inequality of the
    /// consistent, symmetric estimate), as D* Lite does for its moving start.
    pub(crate) fn move_goal(&mut self, new: usize) {
        if new != self.goal {
            self.km += self.graph.estimate(self.goal, new);
            self.goal = new;
        }
    }

    /// The node of a cell, checked in bounds and free.
    pub(crate) fn free_node_of(&self, what: &'static str, cell: G::Cell) -> Result<usize, DynamicError> {
        free_node(&self.graph, what, cell)
    }

    fn reset(&mut self, n: usize) {
        if self.g.len() == n {
            for &s in &self.touched {
                self.g[s] = f64::INFINITY;
                self.rhs[s] = f64::INFINITY;
                self.marked[s] = false;
            }
            self.over.clear();
            self.under.clear();
        } else {
            self.g = vec![f64::INFINITY; n];
            self.rhs = vec![f64::INFINITY; n];
            self.marked = vec![false; n];
            self.over = KeyQueue::new(n);
            self.under = KeyQueue::new(n);
        }
        self.touched.clear();
        self.km = 0.0;
        self.searched = false;
        self.rhs[self.start] = 0.0;
        self.update_vertex(self.start);
    }

    /// The graph as the planner knows it (every reported change applied).
    #[must_use]
    pub fn graph(&self) -> &G {
        &self.graph
    }

    /// The start cell.
    #[must_use]
    pub fn start(&self) -> G::Cell {
        self.graph.cell(self.start)
    }

    /// The goal cell.
    #[must_use]
    pub fn goal(&self) -> G::Cell {
        self.graph.cell(self.goal)
    }

    /// Totals over the planner's lifetime (kept across [`LpaStar::set_start`]).
    #[must_use]
    pub fn totals(&self) -> IncrementalTotals {
        self.totals
    }

    /// Moves the start and discards the search (LPA*'s start is fixed; the next
    /// [`LpaStar::compute_path`] searches from scratch). A no-op when the start is unchanged.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`].
    pub fn set_start(&mut self, start: G::Cell) -> Result<(), DynamicError> {
        let s = free_node(&self.graph, "start", start)?;
        if s != self.start {
            self.start = s;
            self.reset(self.graph.n_nodes());
        }
        Ok(())
    }

    /// Reports changed cells: applies them and updates the nodes whose incoming edges
    /// changed (no search yet). Returns the number of directed edges whose cost changed.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map,
    /// [`pp_grid::GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    pub fn update_cells(&mut self, changes: &[(G::Cell, CellChange)]) -> Result<usize, DynamicError> {
        let edges = apply_changes(&mut self.graph, changes)?;
        self.totals.cell_changes += changes.len();
        self.totals.edge_changes += edges.len();
        for &(u, v, c_old, c_new) in &edges {
            if c_new < c_old {
                if v != self.start {
                    self.rhs[v] = self.rhs[v].min(self.g[u] + c_new);
                }
            } else if self.rhs[v] == self.g[u] + c_old && v != self.start {
                self.rhs[v] = self.best_predecessor(v);
            }
            self.update_vertex(v);
        }
        Ok(edges.len())
    }

    /// Repairs the search and returns a cheapest path from the start to the goal (`None`
    /// when there is none), with the stats of this call.
    ///
    /// The first call (and the first after [`LpaStar::set_start`]) runs a forward A* from
    /// the start (`first_search`); later calls repair with the paper's loop, the
    /// inconsistent nodes split into two queues so that the loop can stop at `k1` ties with
    /// the goal:
    ///
    /// ```text
    /// under = nodes with g < rhs, by [k1, k2] (the paper's key)
    /// over  = nodes with rhs < g, by [k1 rounded down to 2⁻⁴⁰ relative, −k2] (ties toward
    ///         the goal, as A*)
    /// expand the least of the two tops (on equal rounded k1 the underconsistent one)
    /// while  g(goal) ≠ rhs(goal)
    ///    or  the least underconsistent k1 ≤ k1(goal)            (with KEY_TOLERANCE)
    ///    or  the least overconsistent rounded k1 < k1(goal) rounded
    /// ```
    ///
    /// Why the path read off `g` is then a cheapest one (all costs > 0, h consistent; the
    /// mirror image of [`super::DStarLite::compute_path`]'s argument, with the root's
    /// `rhs` fixed at 0, so the root is never below its true cost):
    /// ```text
    /// call s stale when g(s) < g*(s) (g* the cost from the root). A stale s of least g is
    ///   underconsistent: were it consistent or overconsistent, its best predecessor p
    ///   would satisfy g(p) = rhs(s) − c(p, s) < g*(s) − c(p, s) ≤ g*(p), stale with a
    ///   smaller g. Following best predecessors from any stale s reaches an
    ///   underconsistent w with k1(w) ≤ g(s) + h(s, goal) + km (consistency of h).
    /// the goal and each node y of the read-off path have g(y) ≤ g*(y) (by induction from
    ///   the goal) and k1 ≤ k1(goal), so were any stale, some underconsistent w would
    ///   have k1(w) ≤ k1(goal): excluded by the second test. So g = g* along the path.
    /// g(goal) > g*(goal) would leave, on a cheapest path, the node p nearest the root
    ///   with a wrong g inconsistent (or stale) with k1(p) ≤ g*(goal) + km < k1(goal):
    ///   excluded by the second and third tests (up to the 2⁻⁴⁰ rounding of the third).
    /// ```
    /// The paper's single queue instead stops only past the goal's key, so it expands every
    /// node whose `k1` ties with the goal's and whose `g` is smaller: in open octile areas
    /// the whole parallelogram between start and goal, at every repair.
    ///
    /// Overconsistent expansions skip a successor's offer that is lower than its `rhs` only
    /// by rounding (`KEY_TOLERANCE`, 1e-10 relative: the same steps summed in another order), as
    /// the first search does, unless the expanded node was the one supporting that `rhs`.
    /// Taking such offers re-expanded whole subtrees for a few ulps (on a 238-step city250
    /// chase, about 1,800 nodes twice at every hunter step). `rhs` stays one predecessor's
    /// exact cost and the lookahead minimum up to that tolerance, so the argument above
    /// holds up to rounding.
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.over.reset_max();
        self.under.reset_max();
        let mut stats = SearchStats::default();
        self.generated = 0;
        // The first search ends with the goal expanded and nothing underconsistent: the
        // path can be read off at once.
        if self.searched {
            self.repair(&mut stats);
        } else {
            self.searched = true;
            self.first_search(&mut stats);
        }
        stats.generated = self.generated;
        stats.max_open = stats.max_open.max(self.over.max_len() + self.under.max_len());
        let path = if self.g[self.goal].is_finite() {
            // Walk back from the goal along predecessors that realise g, then reverse.
            let back = follow_back(self);
            back.map(|mut nodes| {
                nodes.reverse();
                let cost = nodes.windows(2).map(|w| self.graph.edge_cost(w[0], w[1])).sum();
                NodePath { nodes, cost }
            })
        } else if self.start == self.goal {
            follow(&self.graph, self.start, self.goal, |_| None)
        } else {
            None
        };
        stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
        self.totals.computes += 1;
        self.totals.expanded += stats.expanded;
        self.totals.generated += stats.generated;
        (path, stats)
    }

    /// LPA*'s loop with the two queues (see [`LpaStar::compute_path`]).
    fn repair(&mut self, stats: &mut SearchStats) {
        loop {
            let k_goal = self.key(self.goal);
            let (top_u, top_o) = (self.under.top(), self.over.top());
            let need_u = top_u.is_some_and(|(_, k)| key_not_past(k, k_goal));
            let need_o = top_o.is_some_and(|(_, k)| k[0] < round_key(k_goal[0]));
            if !(need_u || need_o || self.g[self.goal] != self.rhs[self.goal]) {
                break;
            }
            let (u, k_old, from_under) = match (top_u, top_o) {
                (Some((u, ku)), Some((_, ko))) if round_key(ku[0]) <= ko[0] => (u, ku, true),
                (_, Some((o, ko))) => (o, ko, false),
                (Some((u, ku)), None) => (u, ku, true),
                (None, None) => break,
            };
            // Keys go stale only when the goal moved (km > 0): re-key lazily, as D* Lite.
            let k_new = if from_under { self.key(u) } else { self.over_key(u) };
            if key_less(k_old, k_new) {
                if from_under {
                    self.under.upsert(u, k_new);
                } else {
                    self.over.upsert(u, k_new);
                }
            } else if self.rhs[u] < self.g[u] {
                stats.expanded += 1;
                let g_old = self.g[u];
                self.g[u] = self.rhs[u];
                self.over.remove(u);
                let gu = self.g[u];
                let mut succs = std::mem::take(&mut self.scratch);
                succs.clear();
                self.graph.for_each_successor(u, |s, c| succs.push((s, c)));
                for &(s, c) in &succs {
                    // An offer lower only by rounding (the same steps summed in another
                    // order) is skipped, as the first search skips it: taking it would
                    // re-expand s and then its whole subtree for a few ulps. Unless u
                    // supported rhs(s): rhs must stay one predecessor's exact cost.
                    let v = gu + c;
                    let lower = KEY_TOLERANCE * v.max(1.0) < self.rhs[s] - v || self.rhs[s] == g_old + c;
                    if s != self.start && v < self.rhs[s] && lower {
                        self.rhs[s] = v;
                        self.update_vertex(s);
                    }
                }
                self.scratch = succs;
            } else {
                stats.expanded += 1;
                let g_old = self.g[u];
                self.g[u] = f64::INFINITY;
                let mut succs = std::mem::take(&mut self.scratch);
                succs.clear();
                self.graph.for_each_successor(u, |s, c| succs.push((s, c)));
                for &(s, c) in &succs {
                    if self.rhs[s] == g_old + c && s != self.start {
                        self.rhs[s] = self.best_predecessor(s);
                    }
                    self.update_vertex(s);
                }
                self.scratch = succs;
                if u != self.start {
                    self.rhs[u] = self.best_predecessor(u);
                }
                self.update_vertex(u);
            }
        }
    }

    /// The first search: a forward A* from the start to the goal on LPA*'s own `g` and
    /// `rhs`, leaving a state from which LPA*'s loop repairs as usual.
    ///
    /// ```text
    /// before: g = ∞ everywhere, rhs(start) = 0 (nothing else can have changed: with every
    ///   g infinite, update_cells and move_root leave every other rhs infinite)
    /// A*: open = nodes with rhs < g, ordered by f = rhs + h(·, goal) rounded down to
    ///   2⁻⁴⁰ relative, then LARGER rhs first (toward the goal), then node index;
    ///   pop u: g(u) = rhs(u); for every successor s not yet expanded (so s ≠ start):
    ///   rhs(s) = min(rhs(s), g(u) + c(u, s)), pushed when it got lower;
    ///   stop after the goal is expanded (or open is empty)
    /// invariants kept at every step, so LPA*'s loop may take over:
    ///   rhs(s) = g(p) + c(p, s) exactly for the expanded predecessor p that set it, and
    ///     = min over predecessors s' of g(s') + c(s', s)   (every expansion is pushed to
    ///     all its successors; an expanded g never changes again)
    ///   the inconsistent nodes (rhs < g) are exactly the live entries of open
    /// hand-over: every live open node goes into the overconsistent queue
    /// ```
    ///
    /// Expanded nodes are not reopened, as in A*: with a consistent heuristic their `g` is
    /// already optimal, and a later, lower offer can only come from rounding; skipping it
    /// leaves the min in the second invariant exact up to that rounding, while the first,
    /// which the optimised update rules test with `==`, stays exact.
    fn first_search(&mut self, stats: &mut SearchStats) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut open: BinaryHeap<Reverse<u128>> = BinaryHeap::new();
        self.over.remove(self.start);
        self.under.remove(self.start);
        open.push(Reverse(first_search_key(self.graph.estimate(self.start, self.goal), 0.0, self.start)));
        let (graph, g, rhs) = (&self.graph, &mut self.g, &mut self.rhs);
        let (touched, marked) = (&mut self.touched, &mut self.marked);
        let goal = self.goal;
        let (mut max_open, mut generated) = (1, 0);
        while let Some(Reverse(k)) = open.pop() {
            let u = first_search_node(k);
            // Stale: the node was expanded since (with its current, least value).
            if rhs[u] == g[u] {
                continue;
            }
            stats.expanded += 1;
            let gu = rhs[u];
            g[u] = gu;
            graph.for_each_successor(u, |s, c| {
                let v = gu + c;
                // Not yet expanded (the start is expanded first) and improved.
                if g[s] == f64::INFINITY && v < rhs[s] {
                    generated += usize::from(rhs[s] == f64::INFINITY);
                    if !marked[s] {
                        marked[s] = true;
                        touched.push(s);
                    }
                    rhs[s] = v;
                    open.push(Reverse(first_search_key(v + graph.estimate(s, goal), v, s)));
                }
            });
            max_open = max_open.max(open.len());
            if u == goal {
                break;
            }
        }
        self.generated += generated;
        for Reverse(k) in open.into_vec() {
            let s = first_search_node(k);
            if self.g[s] != self.rhs[s] {
                let key = self.over_key(s);
                self.over.upsert(s, key);
            }
        }
        stats.max_open = max_open;
    }

    #[inline]
    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        [m + self.graph.estimate(s, self.goal) + self.km, m]
    }

    /// The key of an overconsistent node: `k1` rounded down (so ties of equal sums added in
    /// another order are exact), then larger `g` first (toward the goal).
    #[inline]
    fn over_key(&self, s: usize) -> Key {
        over_key_of(self.key(s))
    }

    #[inline]
    fn update_vertex(&mut self, u: usize) {
        // Every write of g or rhs is followed by this call (or is in the first search).
        if !self.marked[u] {
            self.marked[u] = true;
            self.touched.push(u);
        }
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.generated += requeue(&mut self.over, &mut self.under, u, self.g[u], self.rhs[u], k);
        } else {
            self.over.remove(u);
            self.under.remove(u);
        }
    }

    /// `min over predecessors s'` of `g(s') + c(s', s)`.
    fn best_predecessor(&self, s: usize) -> f64 {
        let mut best = f64::INFINITY;
        let g = &self.g;
        self.graph.for_each_predecessor(s, |p, c| best = best.min(g[p] + c));
        best
    }
}

/// The goal-to-start node sequence following, from each node, the predecessor `p`
/// minimising `g(p) + c(p, s)` (ties: first listed); `None` if it does not reach the start.
fn follow_back<G: DynamicGraph>(p: &LpaStar<G>) -> Option<Vec<usize>> {
    let mut nodes = vec![p.goal];
    let mut at = p.goal;
    while at != p.start {
        if p.graph.n_nodes() < nodes.len() {
            return None;
        }
        let mut best = (usize::MAX, f64::INFINITY);
        p.graph.for_each_predecessor(at, |q, c| {
            let v = p.g[q] + c;
            if v < best.1 {
                best = (q, v);
            }
        });
        if !best.1.is_finite() {
            return None;
        }
        nodes.push(best.0);
        at = best.0;
    }
    Some(nodes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamic::{DynamicGrid2, KEY_TOLERANCE};
    use crate::{GridGraph2, NoTrace, Octile, SearchState, dijkstra};
    use pp_grid::{Cell2, Grid2, Movement2};
    use proptest::prelude::*;

    impl<G: DynamicGraph> LpaStar<G> {
        /// Panics unless the state is one LPA*'s loop may start from: `rhs` is the cost
        /// through one predecessor exactly and the one-step lookahead of `g` up to rounding
        /// (0 at the root), the queues hold exactly the over- and underconsistent nodes, and
        /// every queued key's first component is a lower bound of the node's current one.
        fn check_invariants(&self) {
            for s in 0..self.graph.n_nodes() {
                if s == self.start {
                    assert_eq!(self.rhs[s], 0.0, "rhs of the start");
                } else {
                    let min = self.best_predecessor(s);
                    let mut supported = !self.rhs[s].is_finite();
                    self.graph.for_each_predecessor(s, |p, c| supported |= self.g[p] + c == self.rhs[s]);
                    assert!(supported, "rhs of node {s} is no predecessor's cost");
                    assert!(min <= self.rhs[s], "rhs of node {s} below its lookahead");
                    let slack = KEY_TOLERANCE * min.abs().max(1.0);
                    assert!(self.rhs[s] <= min + slack, "rhs of node {s}: {} but lookahead {min}", self.rhs[s]);
                }
                if self.g[s].is_finite() || self.rhs[s].is_finite() {
                    assert!(self.marked[s], "node {s} has a finite g or rhs but is not marked for the reset");
                }
                assert_eq!(self.over.contains(s), self.rhs[s] < self.g[s], "over queue membership of node {s}");
                assert_eq!(self.under.contains(s), self.g[s] < self.rhs[s], "under queue membership of node {s}");
                if self.g[s] != self.rhs[s] {
                    let queued = if self.over.contains(s) { self.over.key_of(s) } else { self.under.key_of(s) };
                    let now = if self.over.contains(s) { self.over_key(s) } else { self.key(s) };
                    // A lower bound up to rounding (km and h summed in another order).
                    let slack = KEY_TOLERANCE * now[0].abs().max(1.0);
                    assert!(queued[0] <= now[0] + slack, "node {s}: queued key {queued:?} above its key {now:?}");
                }
            }
        }
    }

    fn cases() -> u32 {
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
    }

    fn oracle(grid: &Grid2, movement: Movement2, start: Cell2, goal: Cell2) -> Option<f64> {
        let g = GridGraph2::new(grid, movement);
        dijkstra(&g, grid.index(start), &grid.index(goal), &mut SearchState::new(), &mut NoTrace).0.map(|p| p.cost)
    }

    type Batch = (Vec<(usize, u8)>, bool, usize);

    /// The body of [`first_search_hands_over_a_repairable_state`], shared with its
    /// regression cases.
    fn check_case(
        (w, h, m, moving): (u32, u32, usize, bool),
        cells: &[u8],
        ends: (usize, usize),
        batches: &[Batch],
    ) -> Result<(), TestCaseError> {
        let movement = crate::grid_astar::MOVEMENTS[m];
        let n = (w * h) as usize;
        let mut grid = Grid2::new(w, h).unwrap();
        for (i, &v) in cells.iter().enumerate().take(n) {
            match v {
                0..=2 => grid.set_blocked(grid.cell(i), true),
                3 => grid.set_cost(grid.cell(i), 3).unwrap(),
                _ => {}
            }
        }
        let (mut start, mut goal) = (grid.cell(ends.0 % n), grid.cell(ends.1 % n));
        grid.set_blocked(start, false);
        grid.set_blocked(goal, false);
        let graph = DynamicGrid2::new(grid, movement, Octile).unwrap();
        let mut p = LpaStar::new(graph, start, goal).unwrap();
        let (path, _) = p.compute_path();
        p.check_invariants();
        prop_assert_eq!(p.g[p.goal], p.rhs[p.goal]);
        let want = oracle(p.graph().grid(), movement, start, goal);
        prop_assert_eq!(path.is_some(), want.is_some());
        if let (Some(a), Some(b)) = (&path, want) {
            prop_assert!((a.cost - b).abs() < 1e-9, "first search: {} vs {}", a.cost, b);
        }
        for (round, (batch, step, dir)) in batches.iter().enumerate() {
            if !moving
                && *step
                && let Some(path) = p.compute_path().0
                && 1 < path.nodes.len()
            {
                // LPA*'s own restart: the search is discarded and searched afresh.
                start = p.graph().cell(path.nodes[1]);
                p.set_start(start).unwrap();
                p.check_invariants();
            }
            if moving {
                if *step
                    && let Some(path) = p.compute_path().0
                    && 1 < path.nodes.len()
                {
                    start = p.graph().cell(path.nodes[1]);
                    p.move_root(path.nodes[1]);
                }
                let mut next = Vec::new();
                crate::Graph::for_each_successor(p.graph(), p.goal, |s, _| next.push(s));
                if let Some(&t) = next.get(*dir % next.len().max(1)) {
                    goal = p.graph().cell(t);
                    p.move_goal(t);
                }
            }
            let changes: Vec<_> = batch
                .iter()
                .map(|&(i, k)| {
                    let ch =
                        [CellChange::Block, CellChange::Free, CellChange::Cost(1), CellChange::Cost(4)][usize::from(k)];
                    (p.graph().grid().cell(i % n), ch)
                })
                .filter(|&(c, _)| c != start && c != goal)
                .collect();
            p.update_cells(&changes).unwrap();
            let (path, _) = p.compute_path();
            p.check_invariants();
            prop_assert_eq!(p.g[p.goal], p.rhs[p.goal], "round {}", round);
            let want = oracle(p.graph().grid(), movement, start, goal);
            prop_assert_eq!(path.is_some(), want.is_some(), "round {}", round);
            if let (Some(a), Some(b)) = (&path, want) {
                prop_assert!((a.cost - b).abs() < 1e-9, "round {}: {} vs {}", round, a.cost, b);
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        /// The first search (a forward A*) leaves a state LPA*'s loop can repair from:
        /// checked right after it and after every later batch of changes, with the path cost
        /// against Dijkstra each time. With `moving`, every round also moves the root one
        /// step along the path and the goal to a neighbour, as Moving Target D* Lite does
        /// (the rhs = 0 root change and km); without it, some rounds restart LPA* from the
        /// path's next cell ([`LpaStar::set_start`], which clears only what was touched).
        /// Open maps with few obstacles give many k1 ties,
        /// the case the first search and the two queues treat differently from the paper.
        #[test]
        fn first_search_hands_over_a_repairable_state(
            w in 2u32..12,
            h in 2u32..12,
            m in 0usize..3,
            moving in any::<bool>(),
            cells in proptest::collection::vec(0u8..20, 144),
            ends in (0usize..144, 0usize..144),
            batches in proptest::collection::vec(
                (proptest::collection::vec((0usize..144, 0u8..4), 0..5), any::<bool>(), 0usize..8), 0..8),
        ) {
            check_case((w, h, m, moving), &cells, ends, &batches)?;
        }
    }

    /// Regression (found by the proptest): a repair that lowered a node's g by a few ulps
    /// must still move the rhs it supported, or that rhs is no predecessor's cost.
    #[test]
    fn rounding_skip_keeps_rhs_supported() {
        let mut cells = vec![0u8; 144];
        for (i, v) in [(9, 3), (19, 3), (20, 4), (21, 4), (28, 4), (30, 4), (31, 4), (40, 4)] {
            cells[i] = v;
        }
        check_case((9, 6, 2, false), &cells, (95, 9), &[(vec![(31, 3)], false, 0)]).unwrap();
    }

    #[test]
    fn blocked_goal_is_an_error() {
        let grid = Grid2::from_ascii("..#\n").unwrap();
        let g = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
        let e = LpaStar::new(g, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap_err();
        assert_eq!(e, DynamicError::Grid(pp_grid::GridError::Blocked { what: "goal", cell: vec![2, 0] }));
    }
}
