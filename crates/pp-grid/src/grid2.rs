//! The 2D occupancy grid.

use crate::bits::BitSet;
use crate::{Connectivity2, GridError, GridLimits, Movement2};

/// A cell of a [`Grid2`]: `x` is the column (0 = left), `y` the row (0 = top).
///
/// ```
/// use pp_grid::Cell2;
/// let c = Cell2::new(3, 4);
/// assert_eq!((c.x, c.y), (3, 4));
/// assert_eq!(c.to_string(), "(3, 4)");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Cell2 {
    /// Column, 0 at the left.
    pub x: u32,
    /// Row, 0 at the top.
    pub y: u32,
}

impl Cell2 {
    /// The cell at column `x`, row `y`.
    #[must_use]
    pub const fn new(x: u32, y: u32) -> Self {
        Cell2 { x, y }
    }
}

impl std::fmt::Display for Cell2 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// A 2D occupancy grid with optional per-cell traversal costs.
///
/// Occupancy is one bit per cell; costs, when present, one byte per cell (a multiplier in
/// 1..=255 of a step's length, charged on entering the cell). A 1024×1024 grid with costs
/// takes 1.125 MiB.
///
/// Cells are stored row-major: `index = y · width + x`.
///
/// ```
/// use pp_grid::{Cell2, Grid2};
/// let mut g = Grid2::new(4, 3).unwrap();
/// g.set_blocked(Cell2::new(1, 1), true);
/// assert!(g.is_blocked(Cell2::new(1, 1)));
/// assert_eq!(g.index(Cell2::new(1, 1)), 5);
/// assert_eq!(g.cell(5), Cell2::new(1, 1));
/// assert_eq!(g.n_blocked(), 1);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Grid2 {
    width: u32,
    height: u32,
    blocked: BitSet,
    costs: Option<Vec<u8>>,
}

impl Grid2 {
    /// An all-free grid of `width` columns and `height` rows, under [`GridLimits::DEFAULT`].
    ///
    /// # Errors
    /// [`GridError::ZeroSize`] or [`GridError::TooLarge`]; nothing is allocated then.
    ///
    /// ```
    /// let g = pp_grid::Grid2::new(5, 2).unwrap();
    /// assert_eq!((g.width(), g.height(), g.n_cells()), (5, 2, 10));
    /// ```
    pub fn new(width: u32, height: u32) -> Result<Self, GridError> {
        Self::with_limits(width, height, GridLimits::DEFAULT)
    }

    /// An all-free grid, refused before allocation when it exceeds `limits`.
    ///
    /// # Errors
    /// [`GridError::ZeroSize`] or [`GridError::TooLarge`].
    ///
    /// ```
    /// use pp_grid::{Grid2, GridLimits};
    /// assert!(Grid2::with_limits(1000, 1000, GridLimits { max_cells: 999_999, ..pp_grid::GridLimits::DEFAULT }).is_err());
    /// ```
    pub fn with_limits(width: u32, height: u32, limits: GridLimits) -> Result<Self, GridError> {
        let cells = limits.check(&[u64::from(width), u64::from(height)])?;
        Ok(Grid2 { width, height, blocked: BitSet::new(cells as usize), costs: None })
    }

    /// Number of columns.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of cells, `width · height`.
    #[must_use]
    pub fn n_cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Row-major index of a cell.
    ///
    /// Every accessor that takes a [`Cell2`] or an index (`is_blocked`, `set_blocked`,
    /// `cost`, `set_cost`, their `_index` forms, `cell`, `for_each_neighbor`) has the same
    /// contract: the cell is inside the grid (the index below [`Grid2::n_cells`]), checked
    /// in release builds too, so a cell outside the width never aliases a cell of the next
    /// row. Use [`Grid2::checked_index`], [`Grid2::cell_at`], [`Grid2::is_free_at`] or
    /// [`Grid2::check_free`] for cells that may lie outside.
    ///
    /// # Panics
    /// When the cell lies outside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let g = Grid2::new(10, 10).unwrap();
    /// assert_eq!(g.index(Cell2::new(2, 3)), 32);
    /// // (10, 3) would be index 40 = (0, 4): refused instead of read.
    /// assert!(std::panic::catch_unwind(|| g.index(Cell2::new(10, 3))).is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn index(&self, cell: Cell2) -> usize {
        assert!(
            cell.x < self.width && cell.y < self.height,
            "cell {cell} is outside the {}×{} grid",
            self.width,
            self.height
        );
        cell.y as usize * self.width as usize + cell.x as usize
    }

    /// Row-major index of a cell, `None` when it lies outside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let g = Grid2::new(10, 10).unwrap();
    /// assert_eq!(g.checked_index(Cell2::new(2, 3)), Some(32));
    /// assert_eq!(g.checked_index(Cell2::new(10, 3)), None);
    /// ```
    #[inline]
    #[must_use]
    pub fn checked_index(&self, cell: Cell2) -> Option<usize> {
        (cell.x < self.width && cell.y < self.height).then(|| cell.y as usize * self.width as usize + cell.x as usize)
    }

    /// The cell of a row-major index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// assert_eq!(Grid2::new(10, 10).unwrap().cell(32), Cell2::new(2, 3));
    /// ```
    #[inline]
    #[must_use]
    pub fn cell(&self, index: usize) -> Cell2 {
        self.check_index(index);
        let w = self.width as usize;
        Cell2 { x: (index % w) as u32, y: (index / w) as u32 }
    }

    #[inline]
    fn check_index(&self, index: usize) {
        assert!(index < self.n_cells(), "cell index {index} is outside the {}×{} grid", self.width, self.height);
    }

    /// Whether signed coordinates fall inside the grid.
    ///
    /// ```
    /// let g = pp_grid::Grid2::new(3, 3).unwrap();
    /// assert!(g.contains(2, 0));
    /// assert!(!g.contains(-1, 0) && !g.contains(3, 0));
    /// ```
    #[inline]
    #[must_use]
    pub fn contains(&self, x: i64, y: i64) -> bool {
        0 <= x && x < i64::from(self.width) && 0 <= y && y < i64::from(self.height)
    }

    /// The cell at signed coordinates, if inside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let g = Grid2::new(3, 3).unwrap();
    /// assert_eq!(g.cell_at(1, 2), Some(Cell2::new(1, 2)));
    /// assert_eq!(g.cell_at(1, 3), None);
    /// ```
    #[must_use]
    pub fn cell_at(&self, x: i64, y: i64) -> Option<Cell2> {
        self.contains(x, y).then(|| Cell2::new(x as u32, y as u32))
    }

    /// Whether a cell is blocked.
    ///
    /// # Panics
    /// When the cell lies outside the grid (see [`Grid2::index`]; [`Grid2::is_free_at`]
    /// takes any coordinates).
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let g = Grid2::from_ascii(".#\n..\n").unwrap();
    /// assert!(g.is_blocked(Cell2::new(1, 0)) && !g.is_blocked(Cell2::new(0, 1)));
    /// // Before this check, (2, 0) read the cell (0, 1) in release builds.
    /// assert!(std::panic::catch_unwind(|| g.is_blocked(Cell2::new(2, 0))).is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn is_blocked(&self, cell: Cell2) -> bool {
        self.blocked.get(self.index(cell))
    }

    /// Whether the cell with this index is blocked.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    ///
    /// ```
    /// let mut g = pp_grid::Grid2::new(3, 3).unwrap();
    /// g.set_blocked_index(4, true);
    /// assert!(g.is_blocked_index(4) && !g.is_blocked_index(3));
    /// ```
    #[inline]
    #[must_use]
    pub fn is_blocked_index(&self, index: usize) -> bool {
        self.blocked.get(index)
    }

    /// Whether signed coordinates are inside the grid and free. Outside counts as blocked.
    ///
    /// ```
    /// let g = pp_grid::Grid2::new(3, 3).unwrap();
    /// assert!(g.is_free_at(0, 0));
    /// assert!(!g.is_free_at(-1, 0));
    /// ```
    #[inline]
    #[must_use]
    pub fn is_free_at(&self, x: i64, y: i64) -> bool {
        self.contains(x, y) && !self.blocked.get(y as usize * self.width as usize + x as usize)
    }

    /// Blocks or frees a cell.
    ///
    /// # Panics
    /// When the cell lies outside the grid; [`Grid2::try_set_blocked`] returns an error
    /// instead.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(2, 2).unwrap();
    /// g.set_blocked(Cell2::new(0, 1), true);
    /// g.set_blocked(Cell2::new(0, 1), false);
    /// assert_eq!(g.n_blocked(), 0);
    /// ```
    #[inline]
    pub fn set_blocked(&mut self, cell: Cell2, blocked: bool) {
        let i = self.index(cell);
        self.blocked.set(i, blocked);
    }

    /// Blocks or frees a cell that may lie outside the grid.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] when it does; the grid is unchanged then.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2, GridError};
    /// let mut g = Grid2::new(2, 2).unwrap();
    /// assert!(g.try_set_blocked(Cell2::new(1, 1), true).is_ok());
    /// assert!(matches!(g.try_set_blocked(Cell2::new(2, 0), true), Err(GridError::OutOfBounds { .. })));
    /// assert_eq!(g.n_blocked(), 1);
    /// ```
    pub fn try_set_blocked(&mut self, cell: Cell2, blocked: bool) -> Result<(), GridError> {
        let Some(i) = self.checked_index(cell) else {
            return Err(GridError::OutOfBounds {
                what: "cell",
                cell: vec![i64::from(cell.x), i64::from(cell.y)],
                dims: vec![u64::from(self.width), u64::from(self.height)],
            });
        };
        self.blocked.set(i, blocked);
        Ok(())
    }

    /// Blocks or frees the cell with this index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    pub fn set_blocked_index(&mut self, index: usize, blocked: bool) {
        self.blocked.set(index, blocked);
    }

    /// Number of blocked cells.
    #[must_use]
    pub fn n_blocked(&self) -> usize {
        self.blocked.count_ones()
    }

    /// The occupancy bits, row-major, bit `i % 64` of word `i / 64` for cell index `i`
    /// (1 = blocked). Bits past `n_cells` are 0. For bit-parallel scans (block JPS).
    ///
    /// ```
    /// let mut g = pp_grid::Grid2::new(70, 1).unwrap();
    /// g.set_blocked_index(65, true);
    /// assert_eq!(g.blocked_words()[1], 1 << 1);
    /// ```
    #[must_use]
    pub fn blocked_words(&self) -> &[u64] {
        self.blocked.words()
    }

    /// Whether per-cell costs are stored (otherwise every cost is 1).
    #[must_use]
    pub fn has_costs(&self) -> bool {
        self.costs.is_some()
    }

    /// The traversal cost multiplier of a cell: 1..=255, 1 when the grid has no costs.
    ///
    /// # Panics
    /// When the cell lies outside the grid.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(2, 2).unwrap();
    /// assert_eq!(g.cost(Cell2::new(1, 1)), 1);
    /// g.set_cost(Cell2::new(1, 1), 7).unwrap();
    /// assert_eq!(g.cost(Cell2::new(1, 1)), 7);
    /// assert!(g.set_cost(Cell2::new(0, 0), 0).is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn cost(&self, cell: Cell2) -> u8 {
        self.cost_index(self.index(cell))
    }

    /// The cost multiplier of the cell with this index.
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    #[must_use]
    pub fn cost_index(&self, index: usize) -> u8 {
        match &self.costs {
            Some(c) => c[index],
            None => {
                self.check_index(index);
                1
            }
        }
    }

    /// Sets a cell's cost multiplier; allocates the cost layer (all 1) on first use.
    ///
    /// # Panics
    /// When the cell lies outside the grid.
    ///
    /// # Errors
    /// [`GridError::BadCost`] for 0 (every step must cost at least its length, which keeps
    /// every distance heuristic admissible).
    pub fn set_cost(&mut self, cell: Cell2, cost: u8) -> Result<(), GridError> {
        if cost == 0 {
            return Err(GridError::BadCost { cost: 0.0 });
        }
        let i = self.index(cell);
        let n = self.n_cells();
        self.costs.get_or_insert_with(|| vec![1; n])[i] = cost;
        Ok(())
    }

    /// Removes the cost layer (every cost becomes 1).
    pub fn clear_costs(&mut self) {
        self.costs = None;
    }

    /// The smallest cost multiplier of any cell (1 without costs): scale distance
    /// heuristics by it to stay admissible.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(2, 1).unwrap();
    /// g.set_cost(Cell2::new(0, 0), 3).unwrap();
    /// assert_eq!(g.min_cost(), 1);
    /// ```
    #[must_use]
    pub fn min_cost(&self) -> u8 {
        self.costs.as_ref().map_or(1, |c| c.iter().copied().min().unwrap_or(1))
    }

    /// Bytes of heap memory the grid holds.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(1024, 1024).unwrap();
    /// g.set_cost(Cell2::new(0, 0), 2).unwrap();
    /// assert!(g.heap_bytes() < 3 * 1024 * 1024);
    /// ```
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.blocked.heap_bytes() + self.costs.as_ref().map_or(0, Vec::len)
    }

    /// Checks that a cell given as signed coordinates is inside the grid and free, and
    /// returns it. `what` names the cell in the error ("start", "goal").
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] or [`GridError::Blocked`].
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2, GridError};
    /// let mut g = Grid2::new(3, 3).unwrap();
    /// g.set_blocked(Cell2::new(1, 1), true);
    /// assert_eq!(g.check_free("start", 0, 0), Ok(Cell2::new(0, 0)));
    /// assert!(matches!(g.check_free("goal", 1, 1), Err(GridError::Blocked { what: "goal", .. })));
    /// assert!(matches!(g.check_free("goal", 5, 1), Err(GridError::OutOfBounds { .. })));
    /// ```
    pub fn check_free(&self, what: &'static str, x: i64, y: i64) -> Result<Cell2, GridError> {
        let Some(cell) = self.cell_at(x, y) else {
            return Err(GridError::OutOfBounds {
                what,
                cell: vec![x, y],
                dims: vec![u64::from(self.width), u64::from(self.height)],
            });
        };
        if self.is_blocked(cell) {
            return Err(GridError::Blocked { what, cell: vec![x, y] });
        }
        Ok(cell)
    }

    /// Whether a single step from `from` by `(dx, dy)` (each in -1..=1) is legal under
    /// `movement`: the target is in bounds and free, and a diagonal obeys the corner rule.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let g = Grid2::from_ascii("..\n#.\n").unwrap();
    /// // (0,0) → (1,1) passes the blocked (0,1): illegal without corner cutting.
    /// assert!(!g.can_step(Cell2::new(0, 0), 1, 1, Movement2::EIGHT));
    /// assert!(g.can_step(Cell2::new(0, 0), 1, 1, Movement2::EIGHT_CUTTING));
    /// ```
    #[must_use]
    pub fn can_step(&self, from: Cell2, dx: i32, dy: i32, movement: Movement2) -> bool {
        let (x, y) = (i64::from(from.x), i64::from(from.y));
        let (tx, ty) = (x + i64::from(dx), y + i64::from(dy));
        if !self.is_free_at(tx, ty) || (dx == 0 && dy == 0) {
            return false;
        }
        if dx == 0 || dy == 0 {
            return true;
        }
        if movement.connectivity == Connectivity2::Four {
            return false;
        }
        let a = self.is_free_at(tx, y);
        let b = self.is_free_at(x, ty);
        if movement.corner_cutting { a || b } else { a && b }
    }

    /// Calls `f(predecessor_index, step_cost)` for every legal step *into* the cell with
    /// index `index`: the reverse of [`Grid2::for_each_neighbor`]. Step legality is
    /// symmetric, and the cost charges this cell's multiplier, since a step costs its length
    /// times the cost of the cell it enters.
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut g = Grid2::from_ascii("...\n").unwrap();
    /// g.set_cost(Cell2::new(1, 0), 3).unwrap();
    /// let mut into = Vec::new();
    /// g.for_each_predecessor(1, Movement2::EIGHT, |u, c| into.push((u, c)));
    /// assert_eq!(into, vec![(2, 3.0), (0, 3.0)]);
    /// ```
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    pub fn for_each_predecessor(&self, index: usize, movement: Movement2, mut f: impl FnMut(usize, f64)) {
        if self.costs.is_none() {
            self.for_each_neighbor(index, movement, f);
            return;
        }
        let own = f64::from(self.cost_index(index));
        let c = self.cell(index);
        self.for_each_neighbor(index, movement, |u, _| {
            let d = self.cell(u);
            let len = if d.x == c.x || d.y == c.y { 1.0 } else { std::f64::consts::SQRT_2 };
            f(u, len * own);
        });
    }

    /// Calls `f(neighbour_index, step_cost)` for every legal step out of the cell with
    /// index `index` under `movement`. The cost is the step's length (1 or √2) times the
    /// cost multiplier of the neighbour. Orthogonal neighbours come first.
    ///
    /// ```
    /// use pp_grid::{Grid2, Movement2};
    /// let g = Grid2::from_ascii("...\n...\n...\n").unwrap();
    /// let mut n = Vec::new();
    /// g.for_each_neighbor(4, Movement2::EIGHT, |i, c| n.push((i, c)));
    /// assert_eq!(n.len(), 8);
    /// assert_eq!(n[0], (5, 1.0));
    /// ```
    ///
    /// # Panics
    /// When `index >= n_cells()`.
    #[inline]
    pub fn for_each_neighbor(&self, index: usize, movement: Movement2, mut f: impl FnMut(usize, f64)) {
        self.check_index(index);
        let w = self.width as usize;
        let x = index % w;
        let y = index / w;
        let has_left = x > 0;
        let has_right = x + 1 < w;
        let has_up = y > 0;
        let has_down = y + 1 < self.height as usize;
        let free = |i: usize| !self.blocked.get(i);
        let cost = |i: usize| -> f64 {
            match &self.costs {
                Some(c) => f64::from(c[i]),
                None => 1.0,
            }
        };
        let right = has_right && free(index + 1);
        let left = has_left && free(index - 1);
        let down = has_down && free(index + w);
        let up = has_up && free(index - w);
        if right {
            f(index + 1, cost(index + 1));
        }
        if left {
            f(index - 1, cost(index - 1));
        }
        if down {
            f(index + w, cost(index + w));
        }
        if up {
            f(index - w, cost(index - w));
        }
        if movement.connectivity == Connectivity2::Four {
            return;
        }
        let ok = |a: bool, b: bool| if movement.corner_cutting { a || b } else { a && b };
        let d = std::f64::consts::SQRT_2;
        if has_right && has_down && ok(right, down) && free(index + w + 1) {
            f(index + w + 1, d * cost(index + w + 1));
        }
        if has_left && has_down && ok(left, down) && free(index + w - 1) {
            f(index + w - 1, d * cost(index + w - 1));
        }
        if has_right && has_up && ok(right, up) && free(index - w + 1) {
            f(index - w + 1, d * cost(index - w + 1));
        }
        if has_left && has_up && ok(left, up) && free(index - w - 1) {
            f(index - w - 1, d * cost(index - w - 1));
        }
    }
}
