//! Incremental replanning on graphs whose edge costs change: LPA*, D* Lite and D*, a
//! moving-target planner, and the sense–walk–replan simulation that compares them with
//! repeated A*.
//!
//! Incremental planners are the one place in this crate that keeps state between queries
//! (the search tree is what they repair), so they are objects: build one on a
//! [`DynamicGraph`], report changed cells with `update_cells`, move the robot with
//! `set_start` (D* Lite, D*), and call `compute_path` to repair the previous search.
//!
//! ```text
//! a change of cell c on a grid (block, free, new cost) changes exactly the edges whose
//! endpoints both lie in the 3×3 (3×3×3) block around c:
//!   edges into / out of c,
//!   and, without corner cutting, the diagonal edges between c's neighbours that pass c
//! planners diff the out-edges of every node of that block before and after the change
//! and hand each changed edge (u → v, c_old, c_new) to their update rule (∞ = no edge)
//! ```
//!
//! ```
//! use pp_graph_search::dynamic::{CellChange, DStarLite, DynamicGrid2};
//! use pp_graph_search::Octile;
//! use pp_grid::{Cell2, Grid2, Movement2};
//! let grid = Grid2::from_ascii("\
//! .....
//! .....
//! .....
//! ").unwrap();
//! let graph = DynamicGrid2::new(grid, Movement2::EIGHT, Octile).unwrap();
//! let mut planner = DStarLite::new(graph, Cell2::new(0, 1), Cell2::new(4, 1)).unwrap();
//! let (path, _) = planner.compute_path();
//! assert_eq!(path.unwrap().cost, 4.0);
//! planner.update_cells(&[(Cell2::new(2, 1), CellChange::Block)]).unwrap();
//! let (path, stats) = planner.compute_path();
//! assert!((path.unwrap().cost - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-9);
//! assert!(stats.expanded > 0);
//! ```

pub mod dstar;
pub mod dstar_lite;
pub mod grid_dstar_lite;
mod grid_incremental;
pub mod grid_lpa_star;
mod lazy_radix;
pub mod lpa_star;
pub mod moving_target;
pub mod simulate;
pub mod survey;

pub use dstar::DStar;
pub use dstar_lite::DStarLite;
pub use grid_dstar_lite::GridDStarLite;
pub use grid_lpa_star::GridLpaStar;
pub use lpa_star::LpaStar;
pub use moving_target::{
    ChaseConfig, ChaseOutcome, ChasePlanner, MAX_TRAJECTORY_STEPS, MovingTargetDStarLite, chase, random_trajectory,
    validate_trajectory,
};
pub use simulate::{
    ReplanPolicy, Replanner, SimulationConfig, SimulationOutcome, WalkPlanners, WalkRecord, WalkStep, hide_obstacles,
    simulate, simulate_reusing,
};
pub use survey::{
    MapSummary, Problem, ReplanTotals, WalkRow, connected, differences, map_scen_pairs, read_believed, row_problems,
    scenario_problems, simulate_problems, sum_maps, survey, with_suffix,
};

use crate::{Graph, Heuristic, ReverseGraph, SearchError};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridError, Movement2, Movement3};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Everything that can be wrong with the input of an incremental planner, a simulation or
/// a chase.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum DynamicError {
    /// A cell (start, goal, changed cell) is outside the grid, blocked where it must be free,
    /// or a cost is outside 1..=255.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A node index or parameter is invalid for the underlying search.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// The heuristic could overestimate under the movement model, which would break the
    /// optimality of the planners.
    #[error("heuristic `{heuristic}` is not admissible under the movement model {movement}")]
    InadmissibleHeuristic {
        /// The heuristic's name.
        heuristic: &'static str,
        /// The movement model, debug-printed.
        movement: String,
    },
    /// Two grids that must have the same size (true and believed map) differ.
    #[error("grid sizes differ: {first:?} and {second:?}")]
    SizeMismatch {
        /// Dimensions of the first grid.
        first: Vec<u64>,
        /// Dimensions of the second grid.
        second: Vec<u64>,
    },
    /// A target trajectory leaves the map.
    #[error("target trajectory step {step}: cell {cell:?} is outside the grid of size {dims:?}")]
    TrajectoryOutOfBounds {
        /// 0-based index of the offending trajectory entry.
        step: usize,
        /// Its coordinates.
        cell: Vec<i64>,
        /// The grid's dimensions.
        dims: Vec<u64>,
    },
    /// A target trajectory enters a blocked cell.
    #[error("target trajectory step {step}: cell {cell:?} is blocked")]
    TrajectoryBlocked {
        /// 0-based index of the offending trajectory entry.
        step: usize,
        /// Its coordinates.
        cell: Vec<i64>,
    },
    /// A believed map's size differs from the true map's.
    #[error(
        "believed map {}: {}x{} cells, but the true map {} has {}x{}",
        file.display(), believed.0, believed.1, truth_file.display(), truth.0, truth.1
    )]
    BelievedSizeMismatch {
        /// The believed map's file.
        file: std::path::PathBuf,
        /// Its `(width, height)`.
        believed: (u32, u32),
        /// The true map's file.
        truth_file: std::path::PathBuf,
        /// Its `(width, height)`.
        truth: (u32, u32),
    },
    /// A folder given to a survey holds no `NAME.map` with a `NAME.map.scen`.
    #[error("{}: no NAME.map with a NAME.map.scen under it", dir.display())]
    NoMapPairs {
        /// The folder.
        dir: std::path::PathBuf,
    },
    /// An error while running one problem (scenario row) of a survey.
    #[error("problem {row}: {from} -> {to}: {source}")]
    Problem {
        /// The scenario row.
        row: usize,
        /// Its start.
        from: Cell2,
        /// Its goal.
        to: Cell2,
        /// What went wrong.
        source: Box<DynamicError>,
    },
    /// An error while loading or running one map of a survey.
    #[error("map {}: {source}", map.display())]
    InMap {
        /// The map file.
        map: std::path::PathBuf,
        /// What went wrong.
        source: Box<DynamicError>,
    },
    /// Two consecutive trajectory entries are not one legal move (or a wait) apart.
    #[error("target trajectory step {step}: {from:?} -> {to:?} is not a single legal move")]
    TrajectoryJump {
        /// 0-based index of the second entry of the pair.
        step: usize,
        /// The cell before.
        from: Vec<i64>,
        /// The cell after.
        to: Vec<i64>,
    },
}

/// How a cell changes.
///
/// ```
/// use pp_graph_search::dynamic::CellChange;
/// assert_ne!(CellChange::Block, CellChange::Free);
/// assert_eq!(CellChange::Cost(3), CellChange::Cost(3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellChange {
    /// The cell becomes blocked (its cost multiplier is kept).
    Block,
    /// The cell becomes free (its cost multiplier is kept).
    Free,
    /// The cell's traversal cost multiplier becomes this value (1..=255); occupancy is kept.
    Cost(u8),
}

/// A graph whose edges change when cells change, with a consistent heuristic between any
/// two nodes: what the incremental planners run on. [`DynamicGrid2`] and [`DynamicGrid3`]
/// implement it.
///
/// Contract (besides [`ReverseGraph`]'s):
/// ```text
/// estimate(a, b) ≥ 0, estimate(a, a) = 0, estimate(a, b) = estimate(b, a),
/// estimate(a, c) ≤ cost(a → b) + estimate(b, c)      (consistent, for every edge a → b)
/// edge_cost(a, b) = the cost of edge a → b, ∞ when there is none
/// for_each_adjacent(a) lists every node that is, or after some change may become, a
///   successor or predecessor of a
/// apply_change(cell, ·): every edge whose cost changes has both endpoints among the nodes
///   for_each_affected(cell) lists
/// ```
pub trait DynamicGraph: ReverseGraph {
    /// A cell of the map (what changes are reported on).
    type Cell: Copy + std::fmt::Debug + PartialEq;

    /// The node of an in-bounds cell. `what` names the cell in the error.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] (wrapped in [`DynamicError::Grid`]).
    fn node(&self, what: &'static str, cell: Self::Cell) -> Result<usize, DynamicError>;

    /// The cell of a node.
    fn cell(&self, node: usize) -> Self::Cell;

    /// A cell's coordinates, for error messages.
    fn coords(cell: Self::Cell) -> Vec<i64>;

    /// Whether the node's cell is blocked.
    fn is_blocked(&self, node: usize) -> bool;

    /// A consistent, symmetric lower bound on the cost between two nodes.
    fn estimate(&self, a: usize, b: usize) -> f64;

    /// The cost of the edge `from → to`, `f64::INFINITY` when there is none.
    fn edge_cost(&self, from: usize, to: usize) -> f64;

    /// Calls `f` for every node that may ever be a neighbour of `node`.
    fn for_each_adjacent(&self, node: usize, f: impl FnMut(usize));

    /// Checks a change without applying it.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] for a cell outside the map, [`GridError::BadCost`] for a
    /// cost of 0.
    fn check_change(&self, cell: Self::Cell, change: CellChange) -> Result<(), DynamicError>;

    /// Calls `f` for every node an edge of which (in or out) may change when `cell` changes.
    fn for_each_affected(&self, cell: Self::Cell, f: impl FnMut(usize));

    /// Applies a checked change.
    fn apply_change(&mut self, cell: Self::Cell, change: CellChange);
}

/// A [`Grid2`] owned by an incremental planner, with its movement model and a distance
/// metric (one of the crate's [`Heuristic`] unit types) used between any two cells.
///
/// The metric is not scaled by the grid's smallest cost: costs can change, and every cost
/// is at least 1, so the unscaled metric stays admissible whatever changes come.
///
/// ```
/// use pp_graph_search::dynamic::{DynamicError, DynamicGrid2, DynamicGraph};
/// use pp_graph_search::{Graph, Manhattan, Octile};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let g = DynamicGrid2::new(Grid2::new(3, 3).unwrap(), Movement2::EIGHT, Octile).unwrap();
/// assert_eq!(g.n_nodes(), 9);
/// assert_eq!(g.edge_cost(0, 4), 2f64.sqrt());
/// assert_eq!(g.edge_cost(0, 8), f64::INFINITY);
/// assert!(matches!(
///     DynamicGrid2::new(Grid2::new(3, 3).unwrap(), Movement2::EIGHT, Manhattan),
///     Err(DynamicError::InadmissibleHeuristic { .. })
/// ));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicGrid2<H: Heuristic> {
    grid: Grid2,
    movement: Movement2,
    metric: H,
}

impl<H: Heuristic> DynamicGrid2<H> {
    /// Wraps a grid.
    ///
    /// # Errors
    /// [`DynamicError::InadmissibleHeuristic`] when `metric` can overestimate under
    /// `movement` (Manhattan with diagonal moves).
    pub fn new(grid: Grid2, movement: Movement2, metric: H) -> Result<Self, DynamicError> {
        if !metric.is_admissible2(movement) {
            return Err(DynamicError::InadmissibleHeuristic { heuristic: H::NAME, movement: format!("{movement:?}") });
        }
        Ok(DynamicGrid2 { grid, movement, metric })
    }

    /// The grid as it is now (after every applied change).
    #[must_use]
    pub fn grid(&self) -> &Grid2 {
        &self.grid
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement2 {
        self.movement
    }

    /// Whether `(dx, dy)` is a step of the movement model, and its length.
    fn step_length(&self, dx: i64, dy: i64) -> Option<f64> {
        self.movement.steps().iter().find(|s| i64::from(s.0) == dx && i64::from(s.1) == dy).map(|s| s.2)
    }
}

impl<H: Heuristic> Graph for DynamicGrid2<H> {
    #[inline]
    fn n_nodes(&self) -> usize {
        self.grid.n_cells()
    }

    /// A blocked cell has no successors (pp-grid lists a blocked cell's free neighbours).
    #[inline]
    fn for_each_successor(&self, node: usize, f: impl FnMut(usize, f64)) {
        if !self.grid.is_blocked_index(node) {
            self.grid.for_each_neighbor(node, self.movement, f);
        }
    }
}

impl<H: Heuristic> ReverseGraph for DynamicGrid2<H> {
    #[inline]
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64)) {
        if self.grid.is_blocked_index(node) {
            return;
        }
        self.grid.for_each_predecessor(node, self.movement, f);
    }
}

impl<H: Heuristic> DynamicGraph for DynamicGrid2<H> {
    type Cell = Cell2;

    fn node(&self, what: &'static str, cell: Cell2) -> Result<usize, DynamicError> {
        let c = self.grid.cell_at(i64::from(cell.x), i64::from(cell.y)).ok_or_else(|| GridError::OutOfBounds {
            what,
            cell: vec![i64::from(cell.x), i64::from(cell.y)],
            dims: vec![u64::from(self.grid.width()), u64::from(self.grid.height())],
        })?;
        Ok(self.grid.index(c))
    }

    #[inline]
    fn cell(&self, node: usize) -> Cell2 {
        self.grid.cell(node)
    }

    fn coords(cell: Cell2) -> Vec<i64> {
        vec![i64::from(cell.x), i64::from(cell.y)]
    }

    #[inline]
    fn is_blocked(&self, node: usize) -> bool {
        self.grid.is_blocked_index(node)
    }

    #[inline]
    fn estimate(&self, a: usize, b: usize) -> f64 {
        let w = self.grid.width() as usize;
        let (ax, ay, bx, by) = (a % w, a / w, b % w, b / w);
        self.metric.distance2(ax.abs_diff(bx) as f64, ay.abs_diff(by) as f64)
    }

    fn edge_cost(&self, from: usize, to: usize) -> f64 {
        let (a, b) = (self.grid.cell(from), self.grid.cell(to));
        let (dx, dy) = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y));
        match self.step_length(dx, dy) {
            Some(len) if !self.grid.is_blocked(a) && self.grid.can_step(a, dx as i32, dy as i32, self.movement) => {
                len * f64::from(self.grid.cost_index(to))
            }
            _ => f64::INFINITY,
        }
    }

    fn for_each_adjacent(&self, node: usize, mut f: impl FnMut(usize)) {
        let c = self.grid.cell(node);
        for &(dx, dy, _) in self.movement.steps() {
            if let Some(n) = self.grid.cell_at(i64::from(c.x) + i64::from(dx), i64::from(c.y) + i64::from(dy)) {
                f(self.grid.index(n));
            }
        }
    }

    fn check_change(&self, cell: Cell2, change: CellChange) -> Result<(), DynamicError> {
        self.node("changed cell", cell)?;
        if change == CellChange::Cost(0) {
            return Err(GridError::BadCost { cost: 0.0 }.into());
        }
        Ok(())
    }

    fn apply_change(&mut self, cell: Cell2, change: CellChange) {
        match change {
            CellChange::Block => self.grid.set_blocked(cell, true),
            CellChange::Free => self.grid.set_blocked(cell, false),
            CellChange::Cost(c) => {
                // Checked by check_change: c >= 1.
                let _ = self.grid.set_cost(cell, c);
            }
        }
    }

    fn for_each_affected(&self, cell: Cell2, mut f: impl FnMut(usize)) {
        let (x, y) = (i64::from(cell.x), i64::from(cell.y));
        for dy in -1..=1 {
            for dx in -1..=1 {
                if let Some(n) = self.grid.cell_at(x + dx, y + dy) {
                    f(self.grid.index(n));
                }
            }
        }
    }
}

/// A [`Grid3`] owned by an incremental planner, with its movement model and a distance
/// metric used between any two voxels (unscaled, as [`DynamicGrid2`]).
///
/// ```
/// use pp_graph_search::dynamic::{DynamicGrid3, DynamicGraph};
/// use pp_graph_search::{Graph, Octile};
/// use pp_grid::{Grid3, Movement3};
/// let g = DynamicGrid3::new(Grid3::new(2, 2, 2).unwrap(), Movement3::TWENTY_SIX, Octile).unwrap();
/// assert_eq!(g.n_nodes(), 8);
/// assert!((g.edge_cost(0, 7) - 3f64.sqrt()).abs() < 1e-12);
/// assert!((g.estimate(0, 7) - 3f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicGrid3<H: Heuristic> {
    grid: Grid3,
    movement: Movement3,
    metric: H,
}

impl<H: Heuristic> DynamicGrid3<H> {
    /// Wraps a voxel grid.
    ///
    /// # Errors
    /// [`DynamicError::InadmissibleHeuristic`] when `metric` can overestimate under
    /// `movement`.
    pub fn new(grid: Grid3, movement: Movement3, metric: H) -> Result<Self, DynamicError> {
        if !metric.is_admissible3(movement) {
            return Err(DynamicError::InadmissibleHeuristic { heuristic: H::NAME, movement: format!("{movement:?}") });
        }
        Ok(DynamicGrid3 { grid, movement, metric })
    }

    /// The grid as it is now.
    #[must_use]
    pub fn grid(&self) -> &Grid3 {
        &self.grid
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement3 {
        self.movement
    }

    fn dims_i64(&self) -> Vec<i64> {
        self.grid.dims().iter().map(|&d| i64::from(d)).collect()
    }
}

impl<H: Heuristic> Graph for DynamicGrid3<H> {
    #[inline]
    fn n_nodes(&self) -> usize {
        self.grid.n_cells()
    }

    /// A blocked cell has no successors (pp-grid lists a blocked cell's free neighbours).
    #[inline]
    fn for_each_successor(&self, node: usize, f: impl FnMut(usize, f64)) {
        if !self.grid.is_blocked_index(node) {
            self.grid.for_each_neighbor(node, self.movement, f);
        }
    }
}

impl<H: Heuristic> ReverseGraph for DynamicGrid3<H> {
    #[inline]
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64)) {
        if self.grid.is_blocked_index(node) {
            return;
        }
        self.grid.for_each_predecessor(node, self.movement, f);
    }
}

impl<H: Heuristic> DynamicGraph for DynamicGrid3<H> {
    type Cell = Cell3;

    fn node(&self, what: &'static str, cell: Cell3) -> Result<usize, DynamicError> {
        let (x, y, z) = (i64::from(cell.x), i64::from(cell.y), i64::from(cell.z));
        let c = self.grid.cell_at(x, y, z).ok_or_else(|| GridError::OutOfBounds {
            what,
            cell: vec![x, y, z],
            dims: self.dims_i64().iter().map(|&d| d as u64).collect(),
        })?;
        Ok(self.grid.index(c))
    }

    #[inline]
    fn cell(&self, node: usize) -> Cell3 {
        self.grid.cell(node)
    }

    fn coords(cell: Cell3) -> Vec<i64> {
        vec![i64::from(cell.x), i64::from(cell.y), i64::from(cell.z)]
    }

    #[inline]
    fn is_blocked(&self, node: usize) -> bool {
        self.grid.is_blocked_index(node)
    }

    #[inline]
    fn estimate(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (self.grid.cell(a), self.grid.cell(b));
        self.metric.distance3(f64::from(a.x.abs_diff(b.x)), f64::from(a.y.abs_diff(b.y)), f64::from(a.z.abs_diff(b.z)))
    }

    fn edge_cost(&self, from: usize, to: usize) -> f64 {
        let (a, b) = (self.grid.cell(from), self.grid.cell(to));
        let d = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y), i64::from(b.z) - i64::from(a.z));
        let step = self.movement.steps().iter().find(|s| (i64::from(s.0), i64::from(s.1), i64::from(s.2)) == d);
        match step {
            Some(&(dx, dy, dz, len))
                if !self.grid.is_blocked(a) && self.grid.can_step(a, dx, dy, dz, self.movement) =>
            {
                len * f64::from(self.grid.cost_index(to))
            }
            _ => f64::INFINITY,
        }
    }

    fn for_each_adjacent(&self, node: usize, mut f: impl FnMut(usize)) {
        let c = self.grid.cell(node);
        for &(dx, dy, dz, _) in self.movement.steps() {
            let (x, y, z) =
                (i64::from(c.x) + i64::from(dx), i64::from(c.y) + i64::from(dy), i64::from(c.z) + i64::from(dz));
            if let Some(n) = self.grid.cell_at(x, y, z) {
                f(self.grid.index(n));
            }
        }
    }

    fn check_change(&self, cell: Cell3, change: CellChange) -> Result<(), DynamicError> {
        self.node("changed cell", cell)?;
        if change == CellChange::Cost(0) {
            return Err(GridError::BadCost { cost: 0.0 }.into());
        }
        Ok(())
    }

    fn apply_change(&mut self, cell: Cell3, change: CellChange) {
        match change {
            CellChange::Block => self.grid.set_blocked(cell, true),
            CellChange::Free => self.grid.set_blocked(cell, false),
            CellChange::Cost(c) => {
                // Checked by check_change: c >= 1.
                let _ = self.grid.set_cost(cell, c);
            }
        }
    }

    fn for_each_affected(&self, cell: Cell3, mut f: impl FnMut(usize)) {
        let (x, y, z) = (i64::from(cell.x), i64::from(cell.y), i64::from(cell.z));
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(n) = self.grid.cell_at(x + dx, y + dy, z + dz) {
                        f(self.grid.index(n));
                    }
                }
            }
        }
    }
}

/// Running totals of an incremental planner over its lifetime.
///
/// ```
/// let t = pp_graph_search::dynamic::IncrementalTotals::default();
/// assert_eq!((t.computes, t.expanded, t.edge_changes), (0, 0, 0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IncrementalTotals {
    /// Calls of `compute_path`.
    pub computes: usize,
    /// Nodes expanded over all calls (the sum of the per-call `SearchStats::expanded`).
    pub expanded: usize,
    /// Queue insertions over all calls and updates.
    pub generated: usize,
    /// Cell changes reported with `update_cells`.
    pub cell_changes: usize,
    /// Directed edges whose cost those changes actually altered.
    pub edge_changes: usize,
}

/// A changed directed edge: `(from, to, old cost, new cost)`, ∞ for a missing edge.
pub(crate) type EdgeChange = (usize, usize, f64, f64);

/// Validates and applies a batch of changes to `graph` and returns the directed edges whose
/// cost changed. Nothing is applied when any change is invalid.
pub(crate) fn apply_changes<G: DynamicGraph>(
    graph: &mut G,
    changes: &[(G::Cell, CellChange)],
) -> Result<Vec<EdgeChange>, DynamicError> {
    for &(cell, change) in changes {
        graph.check_change(cell, change)?;
    }
    // Snapshot the old out-edges of every node of every affected block, apply, compare.
    let mut probe = Vec::new();
    for &(cell, _) in changes {
        graph.for_each_affected(cell, |m| probe.push(m));
    }
    probe.sort_unstable();
    probe.dedup();
    let mut before: Vec<(usize, usize, f64)> = Vec::new();
    for &u in &probe {
        graph.for_each_successor(u, |v, c| before.push((u, v, c)));
    }
    for &(cell, change) in changes {
        graph.apply_change(cell, change);
    }
    let mut after: Vec<(usize, usize, f64)> = Vec::new();
    for &u in &probe {
        graph.for_each_successor(u, |v, c| after.push((u, v, c)));
    }
    Ok(diff_edges(&before, &after))
}

/// Edges present in `before` or `after` (both sorted by source, as produced) whose cost
/// differs; a missing edge costs ∞.
fn diff_edges(before: &[(usize, usize, f64)], after: &[(usize, usize, f64)]) -> Vec<EdgeChange> {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < before.len() || j < after.len() {
        let u = match (before.get(i), after.get(j)) {
            (Some(a), Some(b)) => a.0.min(b.0),
            (Some(a), None) => a.0,
            (None, Some(b)) => b.0,
            (None, None) => break,
        };
        let i_end = i + before[i..].iter().take_while(|e| e.0 == u).count();
        let j_end = j + after[j..].iter().take_while(|e| e.0 == u).count();
        let (old, new) = (&before[i..i_end], &after[j..j_end]);
        for &(_, v, c_old) in old {
            let c_new = new.iter().find(|e| e.1 == v).map_or(f64::INFINITY, |e| e.2);
            if c_old != c_new {
                out.push((u, v, c_old, c_new));
            }
        }
        for &(_, v, c_new) in new {
            if !old.iter().any(|e| e.1 == v) {
                out.push((u, v, f64::INFINITY, c_new));
            }
        }
        i = i_end;
        j = j_end;
    }
    out
}

/// A two-part priority `[k1, k2]`, compared lexicographically.
pub(crate) type Key = [f64; 2];

/// `a < b` lexicographically (exact: for the lazy re-keying test).
#[inline]
pub(crate) fn key_less(a: Key, b: Key) -> bool {
    a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])
}

/// Relative tolerance of [`key_not_past`]: sums of the same costs in another order differ by
/// a few ulps.
pub(crate) const KEY_TOLERANCE: f64 = 1e-10;

/// The termination test of LPA* / D* Lite: whether the least queued key `top` is not
/// past `target` (the goal's, or D* Lite's start's key) in its first component, with
/// [`KEY_TOLERANCE`] (relative).
///
/// ```text
/// the papers stop at top ≥ target lexicographically; we expand the k1 ties too:
///   a tied node s ≠ target would need k2(s) ≥ k2(target) and so h(s, target) = 0, i.e. none,
///   so this costs nothing, but it makes every inconsistent node's k1 exceed target's,
///   which rules out ties between a true optimal predecessor and a stale one (or a node
///   whose value derives from a stale one) when the path is read off the g-values;
///   with floating-point sums a k1 that ties in exact arithmetic may differ in the last bit,
///   hence the tolerance (both once returned wrong paths, see the regression tests)
/// ```
#[inline]
pub(crate) fn key_not_past(top: Key, target: Key) -> bool {
    if target[0].is_finite() {
        top[0] <= target[0] + KEY_TOLERANCE * target[0].abs().max(1.0)
    } else {
        top[0].is_finite()
    }
}

/// A key's first component rounded down to 40 significant bits (2⁻⁴⁰ relative): a lower
/// bound, and sums of the same costs in another order (a few ulps apart) round alike.
#[inline]
pub(crate) fn round_key(k1: f64) -> f64 {
    f64::from_bits(((k1 + 0.0).to_bits() >> 12) << 12)
}

/// The key of an overconsistent node from its key `k`: `k1` rounded down ([`round_key`], so
/// ties of equal sums added in another order are exact), then larger `g` first.
#[inline]
pub(crate) fn over_key_of(k: Key) -> Key {
    [round_key(k[0]), -k[1]]
}

/// Puts the inconsistent node `u` (`g ≠ rhs`) in the queue of its kind with its key `k`:
/// overconsistent (`rhs < g`) into `over` with [`over_key_of`], underconsistent into `under`,
/// and out of the other. Returns 1 when `u` was in neither queue (newly generated), else 0.
#[inline]
pub(crate) fn requeue(over: &mut KeyQueue, under: &mut KeyQueue, u: usize, g: f64, rhs: f64, k: Key) -> usize {
    let fresh = !over.contains(u) && !under.contains(u);
    if rhs < g {
        under.remove(u);
        over.upsert(u, over_key_of(k));
    } else {
        over.remove(u);
        under.upsert(u, k);
    }
    usize::from(fresh)
}

/// The heap key of the A* first searches of LPA* and D* Lite (popped least first, through
/// `Reverse`): `f` rounded down as [`round_key`], then larger `g`, then the node index in the
/// low 32 bits ([`first_search_node`]).
#[inline]
pub(crate) fn first_search_key(f: f64, g: f64, node: usize) -> u128 {
    let fb = u128::from((f + 0.0).to_bits() >> 12);
    let gb = u128::from(!((g + 0.0).to_bits() >> 20) & ((1u64 << 44) - 1));
    fb << 76 | gb << 32 | node as u128
}

/// The node of a [`first_search_key`].
#[inline]
pub(crate) fn first_search_node(k: u128) -> usize {
    (k & u128::from(u32::MAX)) as usize
}

#[derive(Debug, Clone, Copy)]
struct Entry {
    key: Key,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    /// Reversed, so the max-heap pops the least key (then the least node index).
    fn cmp(&self, other: &Self) -> Ordering {
        other.key[0].total_cmp(&self.key[0]).then(other.key[1].total_cmp(&self.key[1])).then(other.node.cmp(&self.node))
    }
}

/// A priority queue of nodes with insert, update (any direction) and remove, by lazy
/// deletion: each node's current key is kept, heap entries that disagree are stale.
#[derive(Debug, Clone, Default)]
pub(crate) struct KeyQueue {
    heap: BinaryHeap<Entry>,
    key: Vec<Key>,
    queued: Vec<bool>,
    len: usize,
    max_len: usize,
}

impl KeyQueue {
    pub(crate) fn new(n_nodes: usize) -> Self {
        KeyQueue {
            heap: BinaryHeap::new(),
            // Meaningful only while queued; zeros let the allocator hand out untouched pages.
            key: vec![[0.0; 2]; n_nodes],
            queued: vec![false; n_nodes],
            len: 0,
            max_len: 0,
        }
    }

    /// Inserts `node` or changes its key. Returns whether it was not queued before.
    #[inline]
    pub(crate) fn upsert(&mut self, node: usize, key: Key) -> bool {
        let fresh = !self.queued[node];
        if fresh {
            self.queued[node] = true;
            self.len += 1;
            self.max_len = self.max_len.max(self.len);
        } else if self.key[node] == key {
            return false;
        }
        self.key[node] = key;
        self.heap.push(Entry { key, node: node as u32 });
        fresh
    }

    #[inline]
    pub(crate) fn remove(&mut self, node: usize) {
        if self.queued[node] {
            self.queued[node] = false;
            self.len -= 1;
        }
    }

    /// Empties the queue in O(heap entries), keeping its allocations.
    pub(crate) fn clear(&mut self) {
        for e in self.heap.drain() {
            self.queued[e.node as usize] = false;
        }
        self.len = 0;
        self.max_len = 0;
    }

    /// The node's current key (meaningful while it is queued).
    #[inline]
    pub(crate) fn key_of(&self, node: usize) -> Key {
        self.key[node]
    }

    #[inline]
    pub(crate) fn contains(&self, node: usize) -> bool {
        self.queued[node]
    }

    /// The queued node of least key, and its key.
    #[inline]
    pub(crate) fn top(&mut self) -> Option<(usize, Key)> {
        while let Some(e) = self.heap.peek() {
            let n = e.node as usize;
            if self.queued[n] && self.key[n] == e.key {
                return Some((n, e.key));
            }
            self.heap.pop();
        }
        None
    }

    /// Largest number of queued nodes since the last `reset_max`.
    pub(crate) fn max_len(&self) -> usize {
        self.max_len
    }

    pub(crate) fn reset_max(&mut self) {
        self.max_len = self.len;
    }
}

/// Follows `next(node)` from `start` to `goal`, summing `graph`'s edge costs; `None` when a
/// step is missing or the walk does not reach the goal within `n_nodes` steps.
pub(crate) fn follow<G: DynamicGraph>(
    graph: &G,
    start: usize,
    goal: usize,
    mut next: impl FnMut(usize) -> Option<usize>,
) -> Option<crate::NodePath> {
    let mut nodes = vec![start];
    let mut cost = 0.0;
    let mut at = start;
    while at != goal {
        if graph.n_nodes() < nodes.len() {
            return None;
        }
        let n = next(at)?;
        let c = graph.edge_cost(at, n);
        if !c.is_finite() {
            return None;
        }
        cost += c;
        nodes.push(n);
        at = n;
    }
    Some(crate::NodePath { nodes, cost })
}

/// The node of a cell that must be in bounds and free.
pub(crate) fn free_node<G: DynamicGraph>(graph: &G, what: &'static str, cell: G::Cell) -> Result<usize, DynamicError> {
    let n = graph.node(what, cell)?;
    if graph.is_blocked(n) {
        return Err(pp_grid::GridError::Blocked { what, cell: G::coords(cell) }.into());
    }
    Ok(n)
}
