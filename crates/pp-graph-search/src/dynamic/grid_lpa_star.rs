//! Lifelong Planning A* specialised to 2D grids: flat per-cell state, exact fixed-point keys.

use super::grid_incremental::Engine;
use super::{CellChange, DynamicError, IncrementalTotals};
use crate::{NodePath, SearchStats};
use pp_grid::{Cell2, Grid2, Movement2};

/// LPA* on a [`Grid2`]: [`super::LpaStar`] on a [`super::DynamicGrid2`] (with the octile
/// metric, Manhattan when 4-connected) with the grid fast path's ideas, the same answers.
///
/// The same engine as [`super::GridDStarLite`] searching forward (see its table): a padded
/// byte map with a free-neighbour byte per cell, exact fixed-point keys, 29 bytes of state
/// per cell (zeroed memory, mapped as the search touches it), one queue (a radix heap on k1
/// with lazy deletion) in the order of the generic planner's two queues,
/// the first search on a bucket queue and one word per cell with the grid fast path's
/// pruned relaxations ([`crate::grid_astar()`]'s cost per expansion; its values become g and
/// rhs only when the search is repaired or changed), no hashing and no allocation after construction but
/// the returned path's and amortised growth. On 4-connected grids it expands exactly what
/// the generic planner (with [`crate::Manhattan`]) expands; on 8-connected ones expansions
/// may differ by `k1`/`k2` ties that `f64` sums break differently; path costs agree.
///
/// As [`super::LpaStar`], [`GridLpaStar::set_start`] discards the search (the "restart from
/// the current position" form for a moving robot), clearing only the cells it touched.
///
/// Source: S. Koenig, M. Likhachev and D. Furcy, "Lifelong Planning A*", Artificial
/// Intelligence 155 (2004).
///
/// # Complexity
/// As [`super::LpaStar`]. Memory: 31 bytes per cell (padded), and 24 per queue entry (at most twice the queued
/// nodes plus 4096).
///
/// # Errors
/// Construction and `set_start` refuse cells outside the map or blocked; `update_cells`
/// refuses cells outside the map or a cost of 0 (and then applies nothing).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{CellChange, GridLpaStar};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .....
/// ").unwrap();
/// let mut p = GridLpaStar::new(grid, Movement2::FOUR, Cell2::new(0, 1), Cell2::new(4, 1)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 6.0);
/// p.update_cells(&[(Cell2::new(2, 0), CellChange::Block), (Cell2::new(2, 2), CellChange::Block)]).unwrap();
/// assert_eq!(p.compute_path().0, None);
/// let wall: Vec<_> = (1..4).map(|x| (Cell2::new(x, 1), CellChange::Free)).collect();
/// p.update_cells(&wall).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 4.0);
/// ```
#[derive(Debug, Clone)]
pub struct GridLpaStar {
    engine: Engine<true>,
}

impl GridLpaStar {
    /// A planner from `start` to `goal` on `grid` under `movement`; nothing is searched
    /// until [`GridLpaStar::compute_path`].
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] for the start or
    /// goal (wrapped in [`DynamicError::Grid`]); [`crate::SearchError::TooManyNodes`] (wrapped)
    /// when the padded grid has more cells than a `u32` can index.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{DynamicError, GridLpaStar};
    /// use pp_grid::{Cell2, Grid2, GridError, Movement2};
    /// let grid = Grid2::from_ascii("..#\n").unwrap();
    /// let e = GridLpaStar::new(grid, Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap_err();
    /// assert_eq!(e, DynamicError::Grid(GridError::Blocked { what: "goal", cell: vec![2, 0] }));
    /// ```
    pub fn new(grid: Grid2, movement: Movement2, start: Cell2, goal: Cell2) -> Result<Self, DynamicError> {
        Ok(GridLpaStar { engine: Engine::new(grid, movement, (start, "start"), (goal, "goal"))? })
    }

    /// Makes this planner the one [`GridLpaStar::new`]`(grid.clone(), self.movement(), start,
    /// goal)` would make, reusing its memory (for the next walk on the same map): O(cells /
    /// 64) to find the cells where `grid` differs from the planner's (O(cells) when either
    /// has costs), then O(those cells + the cells the last search touched), against `new`'s
    /// O(cells) build.
    ///
    /// # Errors
    /// As [`GridLpaStar::new`] for the start and goal, [`DynamicError::SizeMismatch`] for a
    /// grid of another size; the planner is unchanged then.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{CellChange, GridLpaStar};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let grid = Grid2::from_ascii("....\n.#..\n....\n").unwrap();
    /// let mut p = GridLpaStar::new(grid.clone(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(3, 2)).unwrap();
    /// p.compute_path();
    /// p.update_cells(&[(Cell2::new(2, 1), CellChange::Block)]).unwrap();
    /// p.renew(&grid, Cell2::new(3, 0), Cell2::new(0, 2)).unwrap();
    /// let mut fresh = GridLpaStar::new(grid.clone(), Movement2::EIGHT, Cell2::new(3, 0), Cell2::new(0, 2)).unwrap();
    /// assert_eq!(p.grid(), &grid);
    /// assert_eq!(p.compute_path(), fresh.compute_path());
    /// assert!(p.renew(&Grid2::new(2, 2).unwrap(), Cell2::new(0, 0), Cell2::new(1, 1)).is_err());
    /// ```
    pub fn renew(&mut self, grid: &Grid2, start: Cell2, goal: Cell2) -> Result<(), DynamicError> {
        self.engine.renew(grid, (start, "start"), (goal, "goal"))
    }

    /// The grid as the planner knows it (every reported change applied).
    ///
    /// ```
    /// use pp_graph_search::dynamic::{CellChange, GridLpaStar};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut p = GridLpaStar::new(Grid2::new(3, 1).unwrap(), Movement2::EIGHT, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap();
    /// p.update_cells(&[(Cell2::new(1, 0), CellChange::Cost(3))]).unwrap();
    /// assert_eq!(p.grid().cost(Cell2::new(1, 0)), 3);
    /// assert_eq!(p.movement(), Movement2::EIGHT);
    /// assert_eq!(p.compute_path().0.unwrap().cost, 4.0);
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

    /// The start cell.
    ///
    /// ```
    /// use pp_graph_search::dynamic::GridLpaStar;
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut p = GridLpaStar::new(Grid2::new(3, 1).unwrap(), Movement2::FOUR, Cell2::new(0, 0), Cell2::new(2, 0)).unwrap();
    /// p.set_start(Cell2::new(1, 0)).unwrap();
    /// assert_eq!((p.start(), p.goal()), (Cell2::new(1, 0), Cell2::new(2, 0)));
    /// assert_eq!(p.compute_path().0.unwrap().cost, 1.0);
    /// ```
    #[must_use]
    pub fn start(&self) -> Cell2 {
        self.engine.cell_of(self.engine.root)
    }

    /// The goal cell.
    #[must_use]
    pub fn goal(&self) -> Cell2 {
        self.engine.cell_of(self.engine.target)
    }

    /// Totals over the planner's lifetime (kept across [`GridLpaStar::set_start`]).
    #[must_use]
    pub fn totals(&self) -> IncrementalTotals {
        self.engine.totals()
    }

    /// Moves the start and discards the search (the next [`GridLpaStar::compute_path`]
    /// searches from scratch). A no-op when the start is unchanged.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] or [`pp_grid::GridError::Blocked`] (wrapped).
    pub fn set_start(&mut self, start: Cell2) -> Result<(), DynamicError> {
        let s = self.engine.free_node("start", start)?;
        self.engine.restart_at_root(s);
        Ok(())
    }

    /// Reports changed cells: applies them and updates the cells whose incoming edges
    /// changed (no search yet). Returns the number of directed edges whose cost changed.
    ///
    /// # Errors
    /// [`pp_grid::GridError::OutOfBounds`] for a cell outside the map,
    /// [`pp_grid::GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    pub fn update_cells(&mut self, changes: &[(Cell2, CellChange)]) -> Result<usize, DynamicError> {
        self.engine.update_cells(changes)
    }

    /// Repairs the search and returns a cheapest path from the start to the goal (`None`
    /// when there is none), with the stats of this call. The first call (and the first
    /// after [`GridLpaStar::set_start`]) runs a forward A*; later calls LPA*'s repair loop
    /// (see [`super::LpaStar::compute_path`]).
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.engine.compute_path()
    }
}
