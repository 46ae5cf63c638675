//! 2D and 3D grids as [`Graph`]s: node index = the grid's cell index.
//!
//! ```text
//! cost(u → v) = |v − u|₂ · cost(v)        (pp-grid's rule: the entered cell's multiplier)
//! ```
//! With per-cell costs the graph is directed (`cost(u → v) ≠ cost(v → u)`), so
//! [`ReverseGraph::for_each_predecessor`] charges the node's own multiplier.

use crate::{Graph, Heuristic, NodePath, ReverseGraph, SearchError};
use pp_grid::{Cell2, Cell3, Grid2, Grid3, Movement2, Movement3};

/// What heuristics need from a grid graph: node ↔ cell and metric distances.
///
/// ```
/// use pp_graph_search::{GridCoords, GridGraph2, Manhattan};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::new(4, 4).unwrap();
/// let g = GridGraph2::new(&grid, Movement2::FOUR);
/// let n = g.node_of(Cell2::new(1, 2));
/// assert_eq!(g.cell_of(n), Cell2::new(1, 2));
/// assert_eq!(g.distance(&Manhattan, n, Cell2::new(3, 3)), 3.0);
/// assert_eq!(g.min_cost_multiplier(), 1.0);
/// ```
pub trait GridCoords: Graph {
    /// The cell type ([`Cell2`] or [`Cell3`]).
    type Cell: Copy + std::fmt::Debug;

    /// The cell of a node index.
    fn cell_of(&self, node: usize) -> Self::Cell;

    /// The node index of a cell (in bounds).
    fn node_of(&self, cell: Self::Cell) -> usize;

    /// The metric's distance (unscaled, in cells) from `node` to `target`.
    fn distance<H: Heuristic>(&self, metric: &H, node: usize, target: Self::Cell) -> f64;

    /// The smallest cost multiplier of any cell (1 without costs): heuristics are scaled by
    /// it to stay admissible.
    fn min_cost_multiplier(&self) -> f64;
}

/// A [`Grid2`] under a [`Movement2`] as a graph. Blocked cells have no successors reachable
/// from free ones; node indices are row-major cell indices.
///
/// Construction scans the cost layer once for its minimum (O(cells) when the grid has costs,
/// O(1) otherwise): build one per grid and reuse it across queries.
///
/// ```
/// use pp_graph_search::{Graph, GridGraph2};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let mut n = 0;
/// g.for_each_successor(grid.index(Cell2::new(0, 0)), |_, _| n += 1);
/// assert_eq!(n, 2);
/// assert_eq!(g.n_nodes(), 9);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GridGraph2<'a> {
    grid: &'a Grid2,
    movement: Movement2,
    min_cost: f64,
    /// `⌈2⁶⁴ / width⌉` for width ≥ 2 (0 for width 1): row of a node by a multiply, not a division.
    row_magic: u64,
}

impl<'a> GridGraph2<'a> {
    /// The graph of `grid` under `movement`.
    #[must_use]
    pub fn new(grid: &'a Grid2, movement: Movement2) -> Self {
        let w = u64::from(grid.width());
        let row_magic = if w < 2 { 0 } else { u64::MAX / w + 1 };
        GridGraph2 { grid, movement, min_cost: f64::from(grid.min_cost()), row_magic }
    }

    /// `(x, y)` of a node: `y = ⌊n·⌈2⁶⁴/w⌉ / 2⁶⁴⌋` is exact for every `n, w < 2³²` (Lemire,
    /// Kaser and Kurz 2019, "Faster remainder by direct computation"), a multiply instead of a
    /// division in the successor and heuristic loops.
    #[inline(always)]
    fn xy(&self, node: usize) -> (u32, u32) {
        let n = node as u32;
        let y = if self.row_magic == 0 { n } else { ((u128::from(self.row_magic) * u128::from(n)) >> 64) as u32 };
        (n - y * self.grid.width(), y)
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &'a Grid2 {
        self.grid
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement2 {
        self.movement
    }

    /// Checks that `cell` is inside the grid and free (pp-grid's `check_free`) and returns
    /// its node index. `what` names it in the error ("start", "goal").
    ///
    /// # Errors
    /// [`SearchError::Grid`] with `OutOfBounds` or `Blocked`.
    ///
    /// ```
    /// use pp_graph_search::GridGraph2;
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let grid = Grid2::from_ascii(".#\n").unwrap();
    /// let g = GridGraph2::new(&grid, Movement2::EIGHT);
    /// assert_eq!(g.free_node("start", Cell2::new(0, 0)), Ok(0));
    /// assert!(g.free_node("goal", Cell2::new(1, 0)).is_err());
    /// assert!(g.free_node("goal", Cell2::new(5, 0)).is_err());
    /// ```
    pub fn free_node(&self, what: &'static str, cell: Cell2) -> Result<usize, SearchError> {
        let c = self.grid.check_free(what, i64::from(cell.x), i64::from(cell.y))?;
        Ok(self.grid.index(c))
    }

    /// The cells of a path's nodes.
    ///
    /// ```
    /// use pp_graph_search::{GridGraph2, NodePath};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let grid = Grid2::new(3, 3).unwrap();
    /// let g = GridGraph2::new(&grid, Movement2::EIGHT);
    /// let p = NodePath { nodes: vec![0, 4], cost: 2f64.sqrt() };
    /// assert_eq!(g.path_cells(&p), vec![Cell2::new(0, 0), Cell2::new(1, 1)]);
    /// ```
    #[must_use]
    pub fn path_cells(&self, path: &NodePath) -> Vec<Cell2> {
        path.nodes.iter().map(|&n| self.grid.cell(n)).collect()
    }
}

impl GridGraph2<'_> {
    /// The legal moves out of `node` as a bit mask over [`STEPS2`] (same rule and order as
    /// `Grid2::for_each_neighbor`: orthogonal moves first, then diagonals).
    #[inline(always)]
    fn move_mask(&self, node: usize) -> u32 {
        let grid = self.grid;
        let w = grid.width() as usize;
        let (x, y) = self.xy(node);
        let (x, y) = (x as usize, y as usize);
        let free = |i: usize| !grid.is_blocked_index(i);
        let has_right = x + 1 < w;
        let has_left = 0 < x;
        let has_down = y + 1 < grid.height() as usize;
        let has_up = 0 < y;
        let r = has_right && free(node + 1);
        let l = has_left && free(node - 1);
        let d = has_down && free(node + w);
        let u = has_up && free(node - w);
        let mut mask = u32::from(r) | u32::from(l) << 1 | u32::from(d) << 2 | u32::from(u) << 3;
        if self.movement.connectivity == pp_grid::Connectivity2::Eight {
            let ok = |a: bool, b: bool| if self.movement.corner_cutting { a || b } else { a && b };
            let rd = has_right && has_down && ok(r, d) && free(node + w + 1);
            let ld = has_left && has_down && ok(l, d) && free(node + w - 1);
            let ru = has_right && has_up && ok(r, u) && free(node - w + 1);
            let lu = has_left && has_up && ok(l, u) && free(node - w - 1);
            mask |= u32::from(rd) << 4 | u32::from(ld) << 5 | u32::from(ru) << 6 | u32::from(lu) << 7;
        }
        mask
    }

    /// Calls `f(neighbour, length)` for every legal move out of `node` (one call site, so
    /// the search's closure is inlined into this loop).
    #[inline(always)]
    fn for_each_move(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        let w = self.grid.width() as isize;
        let mut mask = self.move_mask(node);
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let (dx, dy, len) = STEPS2[k];
            f(node.wrapping_add_signed(dy * w + dx), len);
        }
    }
}

/// The 2D moves in `Grid2::for_each_neighbor`'s order: `(dx, dy, length)`.
const STEPS2: [(isize, isize, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

impl Graph for GridGraph2<'_> {
    #[inline]
    fn n_nodes(&self) -> usize {
        self.grid.n_cells()
    }

    /// A node is valid when it is a free cell (issue 17: A* from a blocked start found a path).
    #[inline]
    fn is_valid_node(&self, node: usize) -> bool {
        node < self.grid.n_cells() && !self.grid.is_blocked_index(node)
    }

    /// Same moves, order and costs as `Grid2::for_each_neighbor` (checked by the tests).
    #[inline]
    fn for_each_successor(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        // One call of `f` (a predictable branch inside), so the search's closure is inlined.
        let grid = self.grid;
        let costs = grid.has_costs();
        self.for_each_move(node, |v, len| f(v, if costs { len * f64::from(grid.cost_index(v)) } else { len }));
    }
}

impl ReverseGraph for GridGraph2<'_> {
    /// The legality of a step is symmetric (same target-free and corner rules both ways), so
    /// the predecessors of a free cell are its neighbours; the cost charges `node`'s multiplier.
    #[inline]
    fn for_each_predecessor(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        if self.grid.has_costs() {
            let own = f64::from(self.grid.cost_index(node));
            self.for_each_move(node, |u, len| f(u, len * own));
        } else {
            self.for_each_move(node, f);
        }
    }
}

impl GridCoords for GridGraph2<'_> {
    type Cell = Cell2;

    #[inline]
    fn cell_of(&self, node: usize) -> Cell2 {
        self.grid.cell(node)
    }

    #[inline]
    fn node_of(&self, cell: Cell2) -> usize {
        self.grid.index(cell)
    }

    #[inline]
    fn distance<H: Heuristic>(&self, metric: &H, node: usize, target: Cell2) -> f64 {
        // Cell counts are below 2³² (GridLimits), so node indices fit a u32.
        let (x, y) = self.xy(node);
        metric.distance2(f64::from(x.abs_diff(target.x)), f64::from(y.abs_diff(target.y)))
    }

    #[inline]
    fn min_cost_multiplier(&self) -> f64 {
        self.min_cost
    }
}

/// A [`Grid3`] under a [`Movement3`] as a graph; node indices are the grid's voxel indices.
///
/// ```
/// use pp_graph_search::{Graph, GridGraph3};
/// use pp_grid::{Grid3, Movement3};
/// let grid = Grid3::new(3, 3, 3).unwrap();
/// let g = GridGraph3::new(&grid, Movement3::SIX);
/// let mut n = 0;
/// g.for_each_successor(13, |_, _| n += 1);
/// assert_eq!(n, 6);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GridGraph3<'a> {
    grid: &'a Grid3,
    movement: Movement3,
    min_cost: f64,
}

impl<'a> GridGraph3<'a> {
    /// The graph of `grid` under `movement` (scans the cost layer once for its minimum).
    #[must_use]
    pub fn new(grid: &'a Grid3, movement: Movement3) -> Self {
        let min_cost =
            if grid.has_costs() { (0..grid.n_cells()).map(|i| grid.cost_index(i)).min().unwrap_or(1) } else { 1 };
        GridGraph3 { grid, movement, min_cost: f64::from(min_cost) }
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &'a Grid3 {
        self.grid
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement3 {
        self.movement
    }

    /// Checks that `cell` is inside and free and returns its node index.
    ///
    /// # Errors
    /// [`SearchError::Grid`] with `OutOfBounds` or `Blocked`.
    ///
    /// ```
    /// use pp_graph_search::GridGraph3;
    /// use pp_grid::{Cell3, Grid3, Movement3};
    /// let grid = Grid3::new(2, 2, 2).unwrap();
    /// let g = GridGraph3::new(&grid, Movement3::SIX);
    /// assert_eq!(g.free_node("start", Cell3::new(1, 1, 1)), Ok(7));
    /// assert!(g.free_node("goal", Cell3::new(2, 0, 0)).is_err());
    /// ```
    pub fn free_node(&self, what: &'static str, cell: Cell3) -> Result<usize, SearchError> {
        let c = self.grid.check_free(what, i64::from(cell.x), i64::from(cell.y), i64::from(cell.z))?;
        Ok(self.grid.index(c))
    }

    /// The voxels of a path's nodes.
    ///
    /// ```
    /// use pp_graph_search::{GridGraph3, NodePath};
    /// use pp_grid::{Cell3, Grid3, Movement3};
    /// let grid = Grid3::new(2, 2, 2).unwrap();
    /// let g = GridGraph3::new(&grid, Movement3::TWENTY_SIX);
    /// let p = NodePath { nodes: vec![0, 7], cost: 3f64.sqrt() };
    /// assert_eq!(g.path_cells(&p), vec![Cell3::new(0, 0, 0), Cell3::new(1, 1, 1)]);
    /// ```
    #[must_use]
    pub fn path_cells(&self, path: &NodePath) -> Vec<Cell3> {
        path.nodes.iter().map(|&n| self.grid.cell(n)).collect()
    }
}

impl Graph for GridGraph3<'_> {
    #[inline]
    fn n_nodes(&self) -> usize {
        self.grid.n_cells()
    }

    /// A node is valid when it is a free cell (issue 17: A* from a blocked start found a path).
    #[inline]
    fn is_valid_node(&self, node: usize) -> bool {
        node < self.grid.n_cells() && !self.grid.is_blocked_index(node)
    }

    #[inline]
    fn for_each_successor(&self, node: usize, f: impl FnMut(usize, f64)) {
        self.grid.for_each_neighbor(node, self.movement, f);
    }
}

impl ReverseGraph for GridGraph3<'_> {
    /// Step legality is symmetric (bounding-box rule); the cost charges `node`'s multiplier.
    #[inline]
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64)) {
        self.grid.for_each_predecessor(node, self.movement, f);
    }
}

impl GridCoords for GridGraph3<'_> {
    type Cell = Cell3;

    #[inline]
    fn cell_of(&self, node: usize) -> Cell3 {
        self.grid.cell(node)
    }

    #[inline]
    fn node_of(&self, cell: Cell3) -> usize {
        self.grid.index(cell)
    }

    #[inline]
    fn distance<H: Heuristic>(&self, metric: &H, node: usize, target: Cell3) -> f64 {
        let c = self.grid.cell(node);
        metric.distance3(
            f64::from(c.x.abs_diff(target.x)),
            f64::from(c.y.abs_diff(target.y)),
            f64::from(c.z.abs_diff(target.z)),
        )
    }

    #[inline]
    fn min_cost_multiplier(&self) -> f64 {
        self.min_cost
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The multiply-shift row/column equals division and remainder, for widths 1 and up
    /// (powers of two, their neighbours, large odd ones) and indices up to 2³² − 1.
    #[test]
    fn xy_matches_division() {
        let widths = [1u32, 2, 3, 5, 7, 63, 64, 65, 255, 256, 257, 481, 512, 1000, 4095, 4096, 65_535, 65_537];
        for &w in &widths {
            let grid = Grid2::new(w, 1).unwrap();
            let g = GridGraph2::new(&grid, Movement2::EIGHT);
            // Large node indices need no real grid: xy only reads the width.
            let mut n: u64 = 0;
            let check = |n: u32| {
                assert_eq!(g.xy(n as usize), (n % w, n / w), "width {w}, node {n}");
            };
            while n < u64::from(u32::MAX) {
                check(n as u32);
                check((n as u32).wrapping_sub(1));
                n = n * 3 + 1;
            }
            check(u32::MAX);
            check(u32::MAX - 1);
            for i in 0..10_000u32 {
                check(i.wrapping_mul(2_654_435_761));
            }
        }
    }
}
