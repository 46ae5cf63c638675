//! D* Lite specialised to 2D grids: flat per-cell state, exact fixed-point keys.

use super::grid_incremental::Engine;
use super::{CellChange, DynamicError, IncrementalTotals};
use crate::{NodePath, SearchStats};
use pp_grid::{Cell2, Grid2, Movement2};

/// D* Lite on a [`Grid2`]: [`super::DStarLite`] on a [`super::DynamicGrid2`] (with the octile
/// metric, Manhattan when 4-connected) with the grid fast path's ideas, the same answers.
///
/// ```text
/// map     padded copy, one byte per cell (0 = blocked, else the multiplier) and one byte
///         of free neighbours: legal moves by one table lookup, no bounds checks
/// costs   exact fixed point (S = 2^k, D = round(√2 · S)), keys [k1, k2] exact integers:
///         ties are exact, no tolerance, no rounding of keys
/// state   20 bytes per cell (g, rhs, queue stamp), zeroed memory mapped as the
///         search touches it; one queue (a radix heap on k1 with lazy deletion, the
///         current k1's ties in a binary heap: a key change is one push) that pops in the order of
///         the generic planner's two queues; the first search on a bucket queue
/// memory  no hashing; after construction nothing is allocated but the returned path and
///         the amortised growth of the heap and of update_cells' scratch
/// ```
///
/// It keeps the generic planner's algorithm and its two departures from the paper (a first
/// backward A* with ties toward the start; under- and overconsistent nodes ordered apart so
/// the loop stops at an overconsistent `k1` tie with the start), whose proofs
/// [`super::DStarLite::compute_path`] gives. Path costs are summed in `f64` along the path as
/// the generic planner sums them. On 4-connected grids it expands exactly the nodes the
/// generic planner expands (with [`crate::Manhattan`]); on 8-connected ones `f64` sums of √2
/// in another order can break `k1`/`k2` ties differently, so expansions may differ by ties
/// (see `grid_incremental`). Fixed point orders two costs right unless they differ by less
/// than `steps · 2^-k` of a step; `k` is 32 on grids up to about 2²⁶ cells.
///
/// Path nodes are the grid's row-major cell indices. Among equally cheap next cells the path
/// takes the move pointing most directly at the goal (the largest cosine between the move
/// and the direction to the goal, then the first listed), as [`super::DStarLite`] does: a
/// robot walking it heads across open ground for its goal.
///
/// Source: S. Koenig and M. Likhachev, "D* Lite", AAAI 2002 (Figure 4, optimised version).
///
/// # Complexity
/// As [`super::DStarLite`]: the first search is an A*; repairs expand the nodes whose
/// cost-to-goal changed and matter for the start. Memory: 22 bytes per cell (padded), and 24 per queue entry (at most twice the queued
/// nodes plus 4096: stale entries are compacted away).
///
/// # Errors
/// Construction and `set_start` refuse cells outside the map or blocked; `update_cells`
/// refuses cells outside the map or a cost of 0 (and then applies nothing).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{CellChange, GridDStarLite};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ......
/// ......
/// ").unwrap();
/// let mut p = GridDStarLite::new(grid, Movement2::FOUR, Cell2::new(0, 0), Cell2::new(5, 0)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 5.0);
/// p.set_start(Cell2::new(1, 0)).unwrap(); // the robot took a step
/// p.update_cells(&[(Cell2::new(3, 0), CellChange::Block)]).unwrap();
/// let (path, stats) = p.compute_path();
/// assert_eq!(path.unwrap().cost, 6.0);
/// assert!(0 < stats.expanded);
/// assert_eq!(p.totals().computes, 2);
/// ```
#[derive(Debug, Clone)]
pub struct GridDStarLite {
    engine: Engine<false>,
}

impl GridDStarLite {
    /// A planner from `start` to `goal` on `grid` under `movement`; nothing is searched
    /// until [`GridDStarLite::compute_path`].
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] for the start or
    /// goal (wrapped in [`DynamicError::Grid`]); [`crate::SearchError::TooManyNodes`] (wrapped)
    /// when the padded grid has more cells than a `u32` can index.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{DynamicError, GridDStarLite};
    /// use pp_grid::{Cell2, Grid2, GridError, Movement2};
    /// let grid = Grid2::from_ascii("#..\n").unwrap();
    /// let e = GridDStarLite::new(grid, Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap_err();
    /// assert_eq!(e, DynamicError::Grid(GridError::Blocked { what: "start", cell: vec![0, 0] }));
    /// ```
    pub fn new(grid: Grid2, movement: Movement2, start: Cell2, goal: Cell2) -> Result<Self, DynamicError> {
        Ok(GridDStarLite { engine: Engine::new(grid, movement, (goal, "goal"), (start, "start"))? })
    }

    /// Makes this planner the one [`GridDStarLite::new`]`(grid.clone(), self.movement(),
    /// start, goal)` would make, reusing its memory (for the next walk on the same map): the
    /// cells where `grid` differs are found a word at a time (cell by cell when either has
    /// costs) and rewritten, and the state is cleared (one pass of stores, no allocation),
    /// instead of `new`'s build.
    ///
    /// # Errors
    /// As [`GridDStarLite::new`] for the start and goal, [`DynamicError::SizeMismatch`] for
    /// a grid of another size; the planner is unchanged then.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{CellChange, GridDStarLite};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
    /// let mut p = GridDStarLite::new(grid.clone(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(3, 2)).unwrap();
    /// p.compute_path();
    /// p.update_cells(&[(Cell2::new(2, 1), CellChange::Block)]).unwrap();
    /// p.renew(&grid, Cell2::new(3, 0), Cell2::new(0, 2)).unwrap();
    /// let mut fresh = GridDStarLite::new(grid.clone(), Movement2::EIGHT, Cell2::new(3, 0), Cell2::new(0, 2)).unwrap();
    /// assert_eq!(p.compute_path(), fresh.compute_path());
    /// ```
    pub fn renew(&mut self, grid: &Grid2, start: Cell2, goal: Cell2) -> Result<(), DynamicError> {
        self.engine.renew(grid, (goal, "goal"), (start, "start"))
    }

    /// The grid as the planner knows it (every reported change applied).
    ///
    /// ```
    /// use pp_graph_search::dynamic::{CellChange, GridDStarLite};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut p = GridDStarLite::new(Grid2::new(3, 1).unwrap(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap();
    /// p.update_cells(&[(Cell2::new(1, 0), CellChange::Block)]).unwrap();
    /// assert!(p.grid().is_blocked(Cell2::new(1, 0)));
    /// assert_eq!(p.movement(), Movement2::EIGHT);
    /// assert_eq!(p.compute_path().0, None);
    /// ```
    #[must_use]
    pub fn grid(&self) -> &Grid2 {
        self.engine.grid()
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement2 {
        self.engine.movement()
    }

    /// The current start (robot) cell.
    ///
    /// ```
    /// use pp_graph_search::dynamic::GridDStarLite;
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut p = GridDStarLite::new(Grid2::new(3, 1).unwrap(), Movement2::FOUR, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap();
    /// p.set_start(Cell2::new(1, 0)).unwrap();
    /// assert_eq!((p.start(), p.goal()), (Cell2::new(1, 0), Cell2::new(2, 0)));
    /// ```
    #[must_use]
    pub fn start(&self) -> Cell2 {
        self.engine.cell_of(self.engine.target)
    }

    /// The goal cell.
    #[must_use]
    pub fn goal(&self) -> Cell2 {
        self.engine.cell_of(self.engine.root)
    }

    /// Totals over the planner's lifetime.
    #[must_use]
    pub fn totals(&self) -> IncrementalTotals {
        self.engine.totals()
    }

    /// Moves the start (the robot's position). The search is kept: the next
    /// [`GridDStarLite::compute_path`] repairs it.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] (wrapped).
    pub fn set_start(&mut self, start: Cell2) -> Result<(), DynamicError> {
        let s = self.engine.free_node("start", start)?;
        self.engine.set_target(s);
        Ok(())
    }

    /// Reports changed cells: applies them to the grid and updates the cells whose edges
    /// changed (no search yet). Returns the number of directed edges whose cost changed.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map,
    /// [`pp_grid::GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{CellChange, GridDStarLite};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut p = GridDStarLite::new(Grid2::new(3, 3).unwrap(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(2, 2)).unwrap();
    /// let bad = [(Cell2::new(1, 1), CellChange::Block), (Cell2::new(3, 0), CellChange::Block)];
    /// assert!(p.update_cells(&bad).is_err());
    /// assert!(!p.grid().is_blocked(Cell2::new(1, 1)));
    /// // The centre cell: its 8 edges in, 8 out, and the 4 diagonals between its orthogonal
    /// // neighbours (both ways) that may not cut its corners.
    /// assert_eq!(p.update_cells(&bad[..1]).unwrap(), 24);
    /// ```
    pub fn update_cells(&mut self, changes: &[(Cell2, CellChange)]) -> Result<usize, DynamicError> {
        self.engine.update_cells(changes)
    }

    /// Repairs the search and returns a cheapest path from the start to the goal (`None`
    /// when there is none), with the stats of this call. The first call runs a backward A*;
    /// later calls run D* Lite's repair loop (see [`super::DStarLite::compute_path`]).
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.engine.compute_path()
    }

    /// Sets the `km` value past which every queued key is recomputed with `km = 0`
    /// (default 2⁶¹ in fixed point, unreachable by any walk of a Moving AI map): for tests
    /// of that path.
    #[doc(hidden)]
    pub fn set_km_limit(&mut self, limit: u64) {
        self.engine.km_limit = limit;
    }
}
