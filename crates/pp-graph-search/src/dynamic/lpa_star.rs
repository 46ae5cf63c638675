//! Lifelong Planning A* (Koenig, Likhachev and Furcy 2004).

use super::{
    CellChange, DynamicError, DynamicGraph, IncrementalTotals, Key, KeyQueue, apply_changes, follow, free_node,
    key_less, key_not_past,
};
use crate::{Path, SearchStats};

/// LPA*: an incremental A* between a fixed start and a fixed goal while edge costs change.
///
/// It searches forward (`g(s)` = cost from the start, `rhs(s)` = `min over predecessors s'`
/// of `g(s') + c(s', s)`) and after changes re-expands only the nodes whose start distance
/// changed and that matter for the goal. `rhs` is maintained with the same O(1) updates as
/// the optimised D* Lite (lowered directly, recomputed only when its supporting edge got
/// dearer or its supporting node was raised).
///
/// ```text
/// key(s) = [min(g, rhs)(s) + h(s, goal),  min(g, rhs)(s)]
/// compute_path expands while top key < key(goal) or rhs(goal) ≠ g(goal)
/// ```
///
/// The start is part of the search's root: [`LpaStar::set_start`] discards the search and
/// starts over from the new start (this is the "restart from the current position" form of
/// LPA* for a moving robot; D* Lite is the form that keeps the search).
///
/// Source: S. Koenig, M. Likhachev and D. Furcy, "Lifelong Planning A*", Artificial
/// Intelligence 155 (2004).
///
/// Input contract: edge costs ≥ 0, [`DynamicGraph::estimate`] consistent.
///
/// # Complexity
/// The first search is A*-like, O((V + E) log V); later ones expand the changed part.
/// Memory: about 40 bytes per node plus the queue.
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
    queue: KeyQueue,
    totals: IncrementalTotals,
    scratch: Vec<(usize, f64)>,
    generated: usize,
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
            queue: KeyQueue::new(0),
            totals: IncrementalTotals::default(),
            scratch: Vec::new(),
            generated: 0,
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
        self.g.clear();
        self.g.resize(n, f64::INFINITY);
        self.rhs.clear();
        self.rhs.resize(n, f64::INFINITY);
        self.queue = KeyQueue::new(n);
        self.km = 0.0;
        self.rhs[self.start] = 0.0;
        let k = self.key(self.start);
        self.queue.upsert(self.start, k);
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
    pub fn compute_path(&mut self) -> (Option<Path>, SearchStats) {
        self.queue.reset_max();
        let mut stats = SearchStats::default();
        self.generated = 0;
        while let Some((u, k_top)) = self.queue.top() {
            let k_goal = self.key(self.goal);
            if !(key_not_past(k_top, k_goal) || self.rhs[self.goal] != self.g[self.goal]) {
                break;
            }
            // Keys go stale only when the goal moved (km > 0): re-key lazily, as D* Lite.
            let k_new = self.key(u);
            if key_less(k_top, k_new) {
                self.queue.upsert(u, k_new);
                continue;
            }
            self.queue.remove(u);
            stats.expanded += 1;
            let mut succs = std::mem::take(&mut self.scratch);
            succs.clear();
            self.graph.for_each_successor(u, |s, c| succs.push((s, c)));
            if self.rhs[u] < self.g[u] {
                self.g[u] = self.rhs[u];
                let gu = self.g[u];
                for &(s, c) in &succs {
                    if s != self.start {
                        self.rhs[s] = self.rhs[s].min(gu + c);
                    }
                    self.update_vertex(s);
                }
            } else {
                let g_old = self.g[u];
                self.g[u] = f64::INFINITY;
                for &(s, c) in &succs {
                    if self.rhs[s] == g_old + c && s != self.start {
                        self.rhs[s] = self.best_predecessor(s);
                    }
                    self.update_vertex(s);
                }
                if u != self.start {
                    self.rhs[u] = self.best_predecessor(u);
                }
                self.update_vertex(u);
            }
            self.scratch = succs;
        }
        stats.generated = self.generated;
        stats.max_open = self.queue.max_len();
        let path = if self.g[self.goal].is_finite() {
            // Walk back from the goal along predecessors that realise g, then reverse.
            let back = follow_back(self);
            back.map(|mut nodes| {
                nodes.reverse();
                let cost = nodes.windows(2).map(|w| self.graph.edge_cost(w[0], w[1])).sum();
                Path { nodes, cost }
            })
        } else if self.start == self.goal {
            follow(&self.graph, self.start, self.goal, |_| None)
        } else {
            None
        };
        stats.path_nodes = path.as_ref().map_or(0, Path::len);
        self.totals.computes += 1;
        self.totals.expanded += stats.expanded;
        self.totals.generated += stats.generated;
        (path, stats)
    }

    #[inline]
    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        [m + self.graph.estimate(s, self.goal) + self.km, m]
    }

    #[inline]
    fn update_vertex(&mut self, u: usize) {
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            if self.queue.upsert(u, k) {
                self.generated += 1;
            }
        } else if self.queue.contains(u) {
            self.queue.remove(u);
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
