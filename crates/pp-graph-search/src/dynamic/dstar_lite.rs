//! D* Lite (Koenig and Likhachev 2002), the optimised version with the key modifier `km`.

use super::{
    CellChange, DynamicError, DynamicGraph, IncrementalTotals, Key, KeyQueue, apply_changes, first_search_key,
    first_search_node, follow, free_node, key_less, key_not_past, over_key_of, requeue, round_key,
};
use crate::{NodePath, SearchStats};

/// D* Lite: an incremental planner that keeps a cheapest path from a moving start (the
/// robot) to a fixed goal while edge costs change.
///
/// It searches backward from the goal (`g(s)` = cost from `s` to the goal, `rhs(s)` the
/// one-step lookahead `min over successors s'` of `c(s, s') + g(s')`), so a moving start
/// only changes the heuristic; the key modifier `km` keeps queued keys valid lower bounds
/// instead of re-keying the queue. This is the optimised version of the paper (Figure 4):
/// `rhs` is lowered in O(1) on overconsistent expansions and on cheaper edges, recomputed
/// only when the edge that supported it got dearer.
///
/// ```text
/// key(s) = [min(g, rhs)(s) + h(s_start, s) + km,  min(g, rhs)(s)]
/// after the robot moved from s_last to s_start and costs changed: km += h(s_last, s_start)
/// the paper's compute_path expands while top key < key(s_start) or rhs(s_start) ≠ g(s_start)
/// ```
///
/// Two departures from the paper, both to expand fewer nodes on k1 ties (on octile grids
/// every cell of the parallelogram between start and goal ties), both keeping its
/// invariants and proven in [`DStarLite::compute_path`]: the first search is a backward A*
/// with ties toward the start, and later searches keep under- and overconsistent nodes in
/// two queues and stop at an overconsistent k1 tie with the start.
///
/// Source: S. Koenig and M. Likhachev, "D* Lite", AAAI 2002 (Figure 4, optimised version).
///
/// Input contract: edge costs > 0 (the stopping rule's proof needs g to fall strictly along
/// a path; grid costs are ≥ 1); the graph's [`DynamicGraph::estimate`] consistent and
/// symmetric ([`super::DynamicGrid2`] / [`super::DynamicGrid3`] ensure it).
///
/// # Complexity
/// The first `compute_path` is an A*-like search, O((V + E) log V); later calls expand only
/// nodes whose cost-to-goal changed (and were relevant to the start). Memory: about 50
/// bytes per node plus the queues.
///
/// # Errors
/// Construction and `set_start` refuse cells outside the map or blocked; `update_cells`
/// refuses cells outside the map or a cost of 0 (and then applies nothing).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{CellChange, DStarLite, DynamicGrid2};
/// use pp_graph_search::Octile;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ......
/// ......
/// ").unwrap();
/// let graph = DynamicGrid2::new(grid, Movement2::FOUR, pp_graph_search::Manhattan).unwrap();
/// let mut p = DStarLite::new(graph, Cell2::new(0, 0), Cell2::new(5, 0)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 5.0);
/// p.set_start(Cell2::new(1, 0)).unwrap(); // the robot took a step
/// p.update_cells(&[(Cell2::new(3, 0), CellChange::Block)]).unwrap();
/// let (path, _) = p.compute_path();
/// assert_eq!(path.unwrap().cost, 6.0);
/// assert_eq!(p.totals().computes, 2);
/// ```
#[derive(Debug, Clone)]
pub struct DStarLite<G: DynamicGraph> {
    graph: G,
    start: usize,
    last: usize,
    goal: usize,
    km: f64,
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// The overconsistent nodes (rhs < g), keyed by [`DStarLite::over_key`].
    over: KeyQueue,
    /// The underconsistent nodes (g < rhs), keyed by [`DStarLite::key`].
    under: KeyQueue,
    totals: IncrementalTotals,
    scratch: Vec<(usize, f64)>,
    generated: usize,
    /// Whether the first search (the backward A*, see [`DStarLite::compute_path`]) has run.
    searched: bool,
}

impl<G: DynamicGraph> DStarLite<G> {
    /// A planner from `start` to `goal` on `graph`; nothing is searched until
    /// [`DStarLite::compute_path`].
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] for the start or
    /// goal (wrapped in [`DynamicError::Grid`]).
    pub fn new(graph: G, start: G::Cell, goal: G::Cell) -> Result<Self, DynamicError> {
        let start = free_node(&graph, "start", start)?;
        let goal = free_node(&graph, "goal", goal)?;
        let n = graph.n_nodes();
        let mut p = DStarLite {
            graph,
            start,
            last: start,
            goal,
            km: 0.0,
            g: vec![f64::INFINITY; n],
            rhs: vec![f64::INFINITY; n],
            over: KeyQueue::new(n),
            under: KeyQueue::new(n),
            totals: IncrementalTotals::default(),
            scratch: Vec::new(),
            generated: 0,
            searched: false,
        };
        p.rhs[goal] = 0.0;
        p.update_vertex(goal);
        Ok(p)
    }

    /// The graph as the planner knows it (every reported change applied).
    #[must_use]
    pub fn graph(&self) -> &G {
        &self.graph
    }

    /// The current start (robot) cell.
    #[must_use]
    pub fn start(&self) -> G::Cell {
        self.graph.cell(self.start)
    }

    /// The goal cell.
    #[must_use]
    pub fn goal(&self) -> G::Cell {
        self.graph.cell(self.goal)
    }

    /// Totals over the planner's lifetime.
    #[must_use]
    pub fn totals(&self) -> IncrementalTotals {
        self.totals
    }

    /// The cost from `cell` to the goal as the last search left it (∞ when unknown or
    /// unreachable); exact for the start and the nodes of the returned path.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map.
    pub fn cost_to_goal(&self, cell: G::Cell) -> Result<f64, DynamicError> {
        let n = self.graph.node("cell", cell)?;
        Ok(self.g[n].min(self.rhs[n]))
    }

    /// Moves the start (the robot's position). The search is kept: the next
    /// [`DStarLite::compute_path`] repairs it.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`].
    pub fn set_start(&mut self, start: G::Cell) -> Result<(), DynamicError> {
        self.start = free_node(&self.graph, "start", start)?;
        Ok(())
    }

    /// Reports changed cells: applies them to the graph and updates the nodes whose edges
    /// changed (no search yet). Returns the number of directed edges whose cost changed.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map,
    /// [`pp_grid::GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    pub fn update_cells(&mut self, changes: &[(G::Cell, CellChange)]) -> Result<usize, DynamicError> {
        let edges = apply_changes(&mut self.graph, changes)?;
        self.totals.cell_changes += changes.len();
        self.totals.edge_changes += edges.len();
        if edges.is_empty() {
            return Ok(0);
        }
        self.sync_start();
        for &(u, v, c_old, c_new) in &edges {
            if c_new < c_old {
                if u != self.goal {
                    self.rhs[u] = self.rhs[u].min(c_new + self.g[v]);
                }
            } else if self.rhs[u] == c_old + self.g[v] && u != self.goal {
                self.rhs[u] = self.best_successor(u).1;
            }
            self.update_vertex(u);
        }
        Ok(edges.len())
    }

    /// Repairs the search and returns a cheapest path from the start to the goal (`None`
    /// when there is none), with the stats of this call.
    ///
    /// The first call runs a backward A* from the goal (`first_search`);
    /// later calls repair with the paper's loop, the inconsistent nodes split into two
    /// queues so that the loop can stop at `k1` ties with the start:
    ///
    /// ```text
    /// under = nodes with g < rhs, by [k1, k2] (the paper's key)
    /// over  = nodes with rhs < g, by [k1 rounded down to 2⁻⁴⁰ relative, −k2] (ties toward
    ///         the start, as A*)
    /// expand the least of the two tops (on equal rounded k1 the underconsistent one)
    /// while  g(start) ≠ rhs(start)
    ///    or  the least underconsistent k1 ≤ k1(start)            (with KEY_TOLERANCE)
    ///    or  the least overconsistent rounded k1 < k1(start) rounded
    /// ```
    ///
    /// Why the path read off `g` (from each node an `argmin` of `c(s, s') + g(s')`,
    /// whichever: the tie rule of [`DStarLite::path_successor`] picks among them) is then a
    /// cheapest one (all costs > 0, h consistent):
    /// ```text
    /// call s stale when g(s) < g*(s). A stale s of least g is underconsistent: were it
    ///   consistent or overconsistent, its best successor t would satisfy
    ///   g(t) = rhs(s) − c(s, t) < g*(s) − c(s, t) ≤ g*(t), stale with a smaller g.
    ///   Following best successors from any stale s reaches an underconsistent w with
    ///   k1(w) ≤ g(s) + h(start, s) + km (consistency of h along the way).
    /// the start and each node y of the read-off path have g(y) ≤ g*(y) (by induction) and
    ///   k1 ≤ k1(start), so were any stale, some underconsistent w would have
    ///   k1(w) ≤ k1(start): excluded by the second test. So g = g* along the path.
    /// g(start) > g*(start) would leave, on a cheapest path, the node p nearest the goal
    ///   with a wrong g inconsistent (or stale) with k1(p) ≤ g*(start) + km < k1(start):
    ///   excluded by the second and third tests (up to the 2⁻⁴⁰ rounding of the third).
    /// ```
    /// The paper's single queue instead stops only past the start's key, so it expands every
    /// node whose `k1` ties with the start's and whose `g` is smaller: in open octile areas
    /// the whole parallelogram between start and goal, at every repair that moved the start.
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.sync_start();
        self.over.reset_max();
        self.under.reset_max();
        let mut stats = SearchStats::default();
        self.generated = 0;
        // The first search ends with the start expanded and nothing underconsistent: the
        // path can be read off at once.
        if self.searched {
            self.repair(&mut stats);
        } else {
            self.searched = true;
            self.first_search(&mut stats);
        }
        stats.generated = self.generated;
        stats.max_open = stats.max_open.max(self.over.max_len() + self.under.max_len());
        let path = if self.rhs[self.start].is_finite() || self.start == self.goal {
            let goal = G::coords(self.graph.cell(self.goal));
            follow(&self.graph, self.start, self.goal, |s| self.path_successor(s, &goal))
        } else {
            None
        };
        stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
        self.totals.computes += 1;
        self.totals.expanded += stats.expanded;
        self.totals.generated += stats.generated;
        (path, stats)
    }

    /// D* Lite's loop with the two queues (see [`DStarLite::compute_path`]).
    fn repair(&mut self, stats: &mut SearchStats) {
        loop {
            let k_start = self.key(self.start);
            let (top_u, top_o) = (self.under.top(), self.over.top());
            let need_u = top_u.is_some_and(|(_, k)| key_not_past(k, k_start));
            let need_o = top_o.is_some_and(|(_, k)| k[0] < round_key(k_start[0]));
            if !(need_u || need_o || self.g[self.start] != self.rhs[self.start]) {
                break;
            }
            let (u, k_old, from_under) = match (top_u, top_o) {
                (Some((u, ku)), Some((_, ko))) if round_key(ku[0]) <= ko[0] => (u, ku, true),
                (_, Some((o, ko))) => (o, ko, false),
                (Some((u, ku)), None) => (u, ku, true),
                (None, None) => break,
            };
            let k_new = if from_under { self.key(u) } else { self.over_key(u) };
            if key_less(k_old, k_new) {
                if from_under {
                    self.under.upsert(u, k_new);
                } else {
                    self.over.upsert(u, k_new);
                }
            } else if self.rhs[u] < self.g[u] {
                stats.expanded += 1;
                self.g[u] = self.rhs[u];
                self.over.remove(u);
                let gu = self.g[u];
                let mut preds = std::mem::take(&mut self.scratch);
                preds.clear();
                self.graph.for_each_predecessor(u, |s, c| preds.push((s, c)));
                for &(s, c) in &preds {
                    if s != self.goal {
                        self.rhs[s] = self.rhs[s].min(c + gu);
                    }
                    self.update_vertex(s);
                }
                self.scratch = preds;
            } else {
                stats.expanded += 1;
                let g_old = self.g[u];
                self.g[u] = f64::INFINITY;
                let mut preds = std::mem::take(&mut self.scratch);
                preds.clear();
                self.graph.for_each_predecessor(u, |s, c| preds.push((s, c)));
                for &(s, c) in &preds {
                    if self.rhs[s] == c + g_old && s != self.goal {
                        self.rhs[s] = self.best_successor(s).1;
                    }
                    self.update_vertex(s);
                }
                self.scratch = preds;
                if u != self.goal {
                    self.rhs[u] = self.best_successor(u).1;
                }
                self.update_vertex(u);
            }
        }
    }

    /// The first search: a backward A* from the goal to the start on D* Lite's own `g` and
    /// `rhs`, leaving a state from which D* Lite's loop repairs as usual.
    ///
    /// ```text
    /// before: g = ∞ everywhere, rhs(goal) = 0 (nothing else can have changed: with every
    ///   g infinite, update_cells leaves every rhs as it was)
    /// A*: open = nodes with rhs < g, ordered by f = rhs + h(start, ·) rounded down to
    ///   2⁻⁴⁰ relative, then LARGER rhs first (toward the start), then node index;
    ///   pop u: g(u) = rhs(u); for every predecessor s ≠ goal not yet expanded:
    ///   rhs(s) = min(rhs(s), c(s, u) + g(u)), pushed when it got lower;
    ///   stop after the start is expanded (or open is empty)
    /// invariants kept at every step, so D* Lite's loop may take over (its correctness
    ///   needs nothing else of the g-values, as after any edge change):
    ///   rhs(s) = c(s, p) + g(p) exactly for the expanded successor p that set it, and
    ///     = min over successors s' of c(s, s') + g(s')   (every expansion is pushed to all
    ///     its predecessors; an expanded g never changes again)
    ///   the inconsistent nodes (rhs < g) are exactly the live entries of open
    /// hand-over: every live open node goes into D* Lite's overconsistent queue
    /// ```
    ///
    /// Expanded nodes are not reopened, as in A*: with a consistent heuristic their `g` is
    /// already optimal, and a later, lower offer can only come from rounding (sums of the
    /// same steps in another order, or the 2⁻⁴⁰ rounding of `f`). Reopening on such offers
    /// cascades (about 15% more expansions on `sc1/AcrosstheCape`); skipping them leaves the
    /// min in the second invariant exact up to that rounding, while the first, which the
    /// optimised update rules test with `==`, stays exact.
    ///
    /// The paper's loop breaks `k1` ties toward smaller `g` (away from the start) and, as we
    /// run it, expands every node whose `k1` ties with the start's: in open octile areas the
    /// whole parallelogram between start and goal. A* with ties toward larger `g` expands
    /// about one optimal path's band. The start is popped with its optimal cost (consistent
    /// heuristic; the rounding of `f` can only make a tie of values within 2⁻⁴⁰ relative),
    /// and the path read off `g` along successors is a cheapest one.
    fn first_search(&mut self, stats: &mut SearchStats) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut open: BinaryHeap<Reverse<u128>> = BinaryHeap::new();
        self.over.remove(self.goal);
        open.push(Reverse(first_search_key(self.graph.estimate(self.start, self.goal), 0.0, self.goal)));
        let (graph, g, rhs) = (&self.graph, &mut self.g, &mut self.rhs);
        let start = self.start;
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
            graph.for_each_predecessor(u, |s, c| {
                let v = c + gu;
                // Not yet expanded (the goal is expanded first) and improved.
                if g[s] == f64::INFINITY && v < rhs[s] {
                    generated += usize::from(rhs[s] == f64::INFINITY);
                    rhs[s] = v;
                    open.push(Reverse(first_search_key(v + graph.estimate(start, s), v, s)));
                }
            });
            max_open = max_open.max(open.len());
            if u == start {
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

    /// Applies the km correction once the robot has moved since the last key computation.
    fn sync_start(&mut self) {
        if self.start != self.last {
            self.km += self.graph.estimate(self.last, self.start);
            self.last = self.start;
        }
    }

    #[inline]
    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        [m + self.graph.estimate(self.start, s) + self.km, m]
    }

    /// The key of an overconsistent node: `k1` rounded down (so ties of equal sums added in
    /// another order are exact), then larger `g` first.
    #[inline]
    fn over_key(&self, s: usize) -> Key {
        over_key_of(self.key(s))
    }

    #[inline]
    fn update_vertex(&mut self, u: usize) {
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.generated += requeue(&mut self.over, &mut self.under, u, self.g[u], self.rhs[u], k);
        } else {
            self.over.remove(u);
            self.under.remove(u);
        }
    }

    /// The node the path takes after `s` (`None` when no successor has a finite
    /// `c(s, s') + g(s')`): an `argmin` of `c(s, s') + g(s')`, ties broken toward the step
    /// pointing most directly at the goal (`goal`: its cell's coordinates), the largest
    /// cosine between the step and the direction from `s` to the goal, then the first
    /// listed. Any `argmin` keeps the path a cheapest one (see [`DStarLite::compute_path`]);
    /// this one makes a walking robot head for its goal across open ground (on a grid
    /// with every cell believed free, fewer of its plans meet the obstacles it discovers,
    /// so it replans less). [`super::GridDStarLite`] reads its path by the same rule.
    ///
    /// Cosines compared exactly: `cos(a) > cos(b)` ⇔ `sign(a·d)(a·d)²|b|² > sign(b·d)(b·d)²|a|²`.
    fn path_successor(&self, s: usize, goal: &[i64]) -> Option<usize> {
        let at = G::coords(self.graph.cell(s));
        let g = &self.g;
        // (node, value, sign(dot) · dot², |step|²)
        let mut best: Option<(usize, f64, i128, i128)> = None;
        self.graph.for_each_successor(s, |t, c| {
            let v = c + g[t];
            if !v.is_finite() {
                return;
            }
            let to = G::coords(self.graph.cell(t));
            let (mut dot, mut len2) = (0i128, 0i128);
            for ((&a, &b), &z) in at.iter().zip(&to).zip(goal) {
                let (step, dir) = (i128::from(b - a), i128::from(z - a));
                dot += step * dir;
                len2 += step * step;
            }
            let cos = dot.signum() * dot * dot;
            let better = best.is_none_or(|(_, bv, bcos, blen2)| v < bv || (v == bv && bcos * len2 < cos * blen2));
            if better {
                best = Some((t, v, cos, len2));
            }
        });
        best.map(|b| b.0)
    }

    /// `argmin` and `min` over successors `s'` of `c(s, s') + g(s')` (ties: first listed).
    fn best_successor(&self, s: usize) -> (usize, f64) {
        let mut best = (usize::MAX, f64::INFINITY);
        let g = &self.g;
        self.graph.for_each_successor(s, |t, c| {
            let v = c + g[t];
            if v < best.1 {
                best = (t, v);
            }
        });
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamic::DynamicGrid2;
    use crate::{GridGraph2, NoTrace, Octile, SearchState, dijkstra};
    use pp_grid::{Cell2, Grid2, Movement2};
    use proptest::prelude::*;

    impl<G: DynamicGraph> DStarLite<G> {
        /// Panics unless the state is one D* Lite's loop may start from: `rhs` is the
        /// cost through one successor exactly and the one-step lookahead of `g` up to
        /// rounding, the queues hold exactly the over- and underconsistent nodes, and every
        /// queued key's first component is a lower bound of the node's current one.
        fn check_invariants(&self) {
            for s in 0..self.graph.n_nodes() {
                if s == self.goal {
                    assert_eq!(self.rhs[s], 0.0, "rhs of the goal");
                } else {
                    let min = self.best_successor(s).1;
                    let mut supported = !self.rhs[s].is_finite();
                    self.graph.for_each_successor(s, |t, c| supported |= c + self.g[t] == self.rhs[s]);
                    assert!(supported, "rhs of node {s} is no successor's cost");
                    assert!(min <= self.rhs[s], "rhs of node {s} below its lookahead");
                    let slack = super::super::KEY_TOLERANCE * min.abs().max(1.0);
                    assert!(self.rhs[s] <= min + slack, "rhs of node {s}: {} but lookahead {min}", self.rhs[s]);
                }
                let inconsistent = self.g[s] != self.rhs[s];
                assert_eq!(self.over.contains(s), self.rhs[s] < self.g[s], "over queue membership of node {s}");
                assert_eq!(self.under.contains(s), self.g[s] < self.rhs[s], "under queue membership of node {s}");
                if inconsistent {
                    let queued = if self.over.contains(s) { self.over.key_of(s) } else { self.under.key_of(s) };
                    let now = if self.over.contains(s) { self.over_key(s) } else { self.key(s) };
                    // A lower bound up to rounding (km and h summed in another order).
                    let slack = super::super::KEY_TOLERANCE * now[0].abs().max(1.0);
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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        /// The first search (a backward A*) leaves a state D* Lite's loop can repair from:
        /// checked right after it and after every later batch of changes and robot moves,
        /// with the path cost against Dijkstra each time. Open maps with few obstacles give
        /// many k1 ties, the case the first search treats differently from the loop.
        #[test]
        fn first_search_hands_over_a_repairable_state(
            w in 2u32..12,
            h in 2u32..12,
            m in 0usize..3,
            cells in proptest::collection::vec(0u8..20, 144),
            ends in (0usize..144, 0usize..144),
            batches in proptest::collection::vec(
                (proptest::collection::vec((0usize..144, 0u8..4), 1..5), any::<bool>()), 0..6),
        ) {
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
            let (mut start, goal) = (grid.cell(ends.0 % n), grid.cell(ends.1 % n));
            grid.set_blocked(start, false);
            grid.set_blocked(goal, false);
            let graph = DynamicGrid2::new(grid, movement, Octile).unwrap();
            let mut p = DStarLite::new(graph, start, goal).unwrap();
            let (path, _) = p.compute_path();
            p.check_invariants();
            prop_assert_eq!(p.g[p.start], p.rhs[p.start]);
            let want = oracle(p.graph().grid(), movement, start, goal);
            prop_assert_eq!(path.is_some(), want.is_some());
            if let (Some(a), Some(b)) = (&path, want) {
                prop_assert!((a.cost - b).abs() < 1e-9, "first search: {} vs {}", a.cost, b);
            }
            for (round, (batch, step)) in batches.iter().enumerate() {
                if *step && let Some(path) = p.compute_path().0 && 1 < path.nodes.len() {
                    start = p.graph().cell(path.nodes[1]);
                    p.set_start(start).unwrap();
                }
                let changes: Vec<_> = batch
                    .iter()
                    .map(|&(i, k)| {
                        let ch = [CellChange::Block, CellChange::Free, CellChange::Cost(1), CellChange::Cost(4)][usize::from(k)];
                        (p.graph().grid().cell(i % n), ch)
                    })
                    .filter(|&(c, _)| c != start && c != goal)
                    .collect();
                p.update_cells(&changes).unwrap();
                let (path, _) = p.compute_path();
                p.check_invariants();
                let want = oracle(p.graph().grid(), movement, start, goal);
                prop_assert_eq!(path.is_some(), want.is_some(), "round {}", round);
                if let (Some(a), Some(b)) = (&path, want) {
                    prop_assert!((a.cost - b).abs() < 1e-9, "round {}: {} vs {}", round, a.cost, b);
                }
            }
        }
    }

    #[test]
    fn blocked_start_is_an_error() {
        let grid = Grid2::from_ascii("#..\n").unwrap();
        let g = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
        let e = DStarLite::new(g, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap_err();
        assert_eq!(e, DynamicError::Grid(pp_grid::GridError::Blocked { what: "start", cell: vec![0, 0] }));
    }
}
