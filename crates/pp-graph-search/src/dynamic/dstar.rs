//! D* (Stentz 1994), the original dynamic A* with RAISE and LOWER states.

use super::{
    CellChange, DynamicError, DynamicGraph, IncrementalTotals, KEY_TOLERANCE, KeyQueue, apply_changes, follow,
    free_node,
};
use crate::{NodePath, SearchStats};

/// The tag `t(X)` of a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tag {
    New,
    Open,
    Closed,
}

const NO_BACKPOINTER: u32 = u32::MAX;

/// D*: Stentz's incremental planner with a moving start (the robot) and a fixed goal.
///
/// Every state `X` has a path cost `h(X)` to the goal, a backpointer `b(X)` (the next state
/// toward the goal) and, while OPEN, a key `k(X)`: the smallest `h(X)` since it was last
/// put on the OPEN list. An OPEN state with `k(X) = h(X)` is a LOWER state (it propagates
/// cost reductions), with `k(X) < h(X)` a RAISE state (it propagates cost increases, or
/// first tries to lower `h(X)` through neighbours whose cost is known optimal, `h(Y) ≤
/// k_old`). `PROCESS-STATE` expands the state of least `k`; `MODIFY-COST` puts the head of
/// a changed arc back on OPEN. This is the paper's pseudo-code, without the focussing
/// heuristic of Focussed D* (1995).
///
/// ```text
/// c(X → Y): cost of moving from X to Y (the paper's c(Y, X))
/// LOWER (k_old = h(X)): for each neighbour Y:
///     t(Y) = NEW, or b(Y) = X and h(Y) ≠ h(X) + c(Y → X), or b(Y) ≠ X and h(Y) > h(X) + c(Y → X)
///         → b(Y) = X, INSERT(Y, h(X) + c(Y → X))
/// RAISE (k_old < h(X)): first b(X) = Y, h(X) = h(Y) + c(X → Y) for Y with h(Y) ≤ k_old that improve,
///     then propagate as the paper's lines L15–L23
/// INSERT(X, h_new): k = h_new if NEW, min(k, h_new) if OPEN, min(h, h_new) if CLOSED; h = h_new
/// compute_path processes states until k_min ≥ h(start) (start not NEW) or OPEN is empty
/// ```
///
/// Unreachable states carry `h = ∞`; states whose key is ∞ are never processed (they can
/// only propagate ∞, which every neighbour already has), and NEW states are not inserted
/// with an infinite cost.
///
/// Source: A. Stentz, "Optimal and Efficient Path Planning for Partially-Known
/// Environments", ICRA 1994.
///
/// Input contract: edge costs ≥ 0. No heuristic is used.
///
/// # Complexity
/// The first `compute_path` is a Dijkstra search from the goal until the start is settled,
/// O((V + E) log V); later calls process the states whose cost changed. Memory: about 30
/// bytes per node plus the OPEN list.
///
/// # Errors
/// Construction and `set_start` refuse cells outside the map or blocked; `update_cells`
/// refuses cells outside the map or a cost of 0 (and then applies nothing).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{CellChange, DStar, DynamicGrid2};
/// use pp_graph_search::Octile;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ....
/// ....
/// ....
/// ").unwrap();
/// let graph = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
/// let mut p = DStar::new(graph, Cell2::new(0, 1), Cell2::new(3, 1)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 3.0);
/// p.update_cells(&[(Cell2::new(1, 1), CellChange::Block), (Cell2::new(1, 0), CellChange::Block)]).unwrap();
/// let path = p.compute_path().0.unwrap();
/// // around the wall, no corner cutting: down, right, right, then diagonally up
/// assert!((path.cost - (3.0 + 2f64.sqrt())).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct DStar<G: DynamicGraph> {
    graph: G,
    start: usize,
    goal: usize,
    tag: Vec<Tag>,
    h: Vec<f64>,
    back: Vec<u32>,
    open: KeyQueue,
    totals: IncrementalTotals,
    scratch: Vec<usize>,
    generated: usize,
}

impl<G: DynamicGraph> DStar<G> {
    /// A planner from `start` to `goal`; only the goal is on the OPEN list until
    /// [`DStar::compute_path`].
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] for the start or
    /// goal (wrapped in [`DynamicError::Grid`]).
    pub fn new(graph: G, start: G::Cell, goal: G::Cell) -> Result<Self, DynamicError> {
        let start = free_node(&graph, "start", start)?;
        let goal = free_node(&graph, "goal", goal)?;
        let n = graph.n_nodes();
        let mut p = DStar {
            graph,
            start,
            goal,
            tag: vec![Tag::New; n],
            h: vec![f64::INFINITY; n],
            back: vec![NO_BACKPOINTER; n],
            open: KeyQueue::new(n),
            totals: IncrementalTotals::default(),
            scratch: Vec::new(),
            generated: 0,
        };
        p.insert(goal, 0.0);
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

    /// Moves the start (the robot's position); the search is kept.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`].
    pub fn set_start(&mut self, start: G::Cell) -> Result<(), DynamicError> {
        self.start = free_node(&self.graph, "start", start)?;
        Ok(())
    }

    /// Reports changed cells: applies them and calls `MODIFY-COST` for every directed arc
    /// whose cost changed (the arc's head goes back on OPEN when CLOSED). Returns the number
    /// of changed arcs.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map,
    /// [`pp_grid::GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    pub fn update_cells(&mut self, changes: &[(G::Cell, CellChange)]) -> Result<usize, DynamicError> {
        let edges = apply_changes(&mut self.graph, changes)?;
        self.totals.cell_changes += changes.len();
        self.totals.edge_changes += edges.len();
        self.generated = 0;
        for &(_, v, _, _) in &edges {
            if self.tag[v] == Tag::Closed {
                self.insert(v, self.h[v]);
            }
        }
        self.totals.generated += self.generated;
        Ok(edges.len())
    }

    /// Processes states until the start's cost is settled and returns the backpointer path
    /// from the start to the goal (`None` when there is none), with the stats of this call.
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.open.reset_max();
        self.generated = 0;
        let mut stats = SearchStats::default();
        while let Some((_, k_min)) = self.open.top() {
            // Stop at k_min ≥ h(start); within KEY_TOLERANCE keep going (ties in exact
            // arithmetic may be off by an ulp, and processing more is always safe).
            let h_start = self.h[self.start];
            let settled = h_start.is_finite() && h_start + KEY_TOLERANCE * h_start.abs().max(1.0) <= k_min[0];
            if !k_min[0].is_finite() || (self.tag[self.start] != Tag::New && settled) {
                break;
            }
            self.process_state();
            stats.expanded += 1;
        }
        stats.generated = self.generated;
        stats.max_open = self.open.max_len();
        let path = if self.tag[self.start] != Tag::New && self.h[self.start].is_finite() {
            follow(&self.graph, self.start, self.goal, |x| {
                let b = self.back[x];
                (b != NO_BACKPOINTER).then_some(b as usize)
            })
        } else {
            None
        };
        stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
        self.totals.computes += 1;
        self.totals.expanded += stats.expanded;
        self.totals.generated += stats.generated;
        (path, stats)
    }

    /// `INSERT(X, h_new)`.
    fn insert(&mut self, x: usize, h_new: f64) {
        let k = match self.tag[x] {
            Tag::New => h_new,
            Tag::Open => self.open_key(x).min(h_new),
            Tag::Closed => self.h[x].min(h_new),
        };
        self.h[x] = h_new;
        self.tag[x] = Tag::Open;
        if self.open.upsert(x, [k, 0.0]) {
            self.generated += 1;
        }
    }

    fn open_key(&mut self, x: usize) -> f64 {
        // An OPEN state is always queued; its key is its queue key.
        self.open.key_of(x)[0]
    }

    /// `PROCESS-STATE`: expands the OPEN state of least `k`.
    fn process_state(&mut self) {
        let Some((x, k)) = self.open.top() else { return };
        let k_old = k[0];
        self.open.remove(x);
        self.tag[x] = Tag::Closed;
        let mut nbrs = std::mem::take(&mut self.scratch);
        nbrs.clear();
        self.graph.for_each_adjacent(x, |y| nbrs.push(y));
        let xb = x as u32;
        if k_old < self.h[x] {
            // RAISE: try to lower h(X) through neighbours whose cost is already optimal.
            for &y in &nbrs {
                let c_xy = self.graph.edge_cost(x, y);
                if self.tag[y] != Tag::New && self.h[y] <= k_old && self.h[y] + c_xy < self.h[x] {
                    self.back[x] = y as u32;
                    self.h[x] = self.h[y] + c_xy;
                }
            }
        }
        if k_old == self.h[x] {
            // LOWER.
            for &y in &nbrs {
                let via_x = self.h[x] + self.graph.edge_cost(y, x);
                let new = self.tag[y] == Tag::New;
                let lower = if new {
                    via_x.is_finite()
                } else if self.back[y] == xb {
                    self.h[y] != via_x
                } else {
                    via_x < self.h[y]
                };
                if lower {
                    self.back[y] = xb;
                    self.insert(y, via_x);
                }
            }
        } else {
            // RAISE: propagate the increase, or re-open states that can lower others.
            for &y in &nbrs {
                let via_x = self.h[x] + self.graph.edge_cost(y, x);
                let new = self.tag[y] == Tag::New;
                if (new && via_x.is_finite()) || (!new && self.back[y] == xb && self.h[y] != via_x) {
                    self.back[y] = xb;
                    self.insert(y, via_x);
                } else if !new && self.back[y] != xb && via_x < self.h[y] {
                    self.insert(x, self.h[x]);
                } else if !new
                    && self.back[y] != xb
                    && self.h[y] + self.graph.edge_cost(x, y) < self.h[x]
                    && self.tag[y] == Tag::Closed
                    && k_old < self.h[y]
                {
                    self.insert(y, self.h[y]);
                }
            }
        }
        self.scratch = nbrs;
    }
}
