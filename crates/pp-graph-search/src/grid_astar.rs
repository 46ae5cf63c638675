//! A* and Dijkstra specialised to 2D grids: the fast path for grid queries.
//!
//! ```text
//! map    GridAstarMap: one byte per cell of a copy with a blocked border, 0 = blocked,
//!        else the cost multiplier; successors need no bounds checks (built once per grid);
//!        and one byte per cell naming its free neighbours
//! moves  one table lookup per expansion, by arrival move and free neighbours, gives the
//!        moves to relax (legal, and not skipped, see below): no branch per neighbour test
//! costs  exact integers in fixed point: orthogonal S = 2^k, diagonal D = round(√2 · 2^k),
//!        times the entered cell's multiplier (k ≤ 32, see below)
//! h      octile (or Manhattan for 4-connected) in the same fixed point, times the least
//!        multiplier: consistent, so f never decreases along pops and ties are exact
//! open   Dial's bucket queue on a ring over f in quanta of 1/64 step, with a sorted stack
//!        for the current quantum (ties toward larger g exactly), see `bucket_queue`
//! skip   successors the parent or its neighbours provably reach more cheaply (see
//!        `SKIP_ORTH_FROM_PARENT` and `DOMINATED`): exactly plain A*'s expansions and parents
//! state  GridSearchState: 8 bytes per cell (generation stamp, g, arrival move in one word),
//!        O(1) reset
//! ```
//! Costs are the same as [`crate::GridGraph2`]'s (`|step| · multiplier`), and the returned
//! [`NodePath::cost`] is summed in `f64` along the path exactly as the generic searches sum it, so
//! results agree with [`crate::astar()`] on a [`crate::GridGraph2`] (the proptests check it).
//! Fixed point orders two path costs correctly unless they differ by less than about
//! `steps · 2^-k`. `k` is the largest (up to 32) for which no g can reach 2⁵⁰, the room a
//! cell's word has for it: `k = min(32, 50 − bits(2 · cells · max multiplier))`, so 32 up to
//! 2¹⁷ cells without costs, 31 on a 512 × 512 map, 28 on a 1024 × 1024 one (there two costs
//! are ordered right unless they differ by less than steps / 2²⁸ of a step).

use crate::bucket_queue::BucketQueue;
use crate::{NodePath, SearchError, SearchStats, Trace};
use pp_grid::{Cell2, Connectivity2, Grid2, GridError, Movement2};
use std::cell::RefCell;
use std::rc::Rc;

/// A [`Grid2`] prepared for [`grid_astar`] and [`grid_dijkstra`]: its cells with a blocked
/// border, one byte each (0 = blocked, else the cost multiplier), a byte per cell of which
/// neighbours are free, and the fixed-point step costs. Built in O(cells); after the grid
/// changes, [`GridAstarMap::update`] brings it up to date in O(changes).
///
/// ```
/// use pp_graph_search::GridAstarMap;
/// use pp_grid::{Grid2, Movement2};
/// let grid = Grid2::from_ascii("..#\n...\n").unwrap();
/// let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
/// assert_eq!((map.width(), map.height()), (3, 2));
/// assert_eq!(map.movement(), Movement2::EIGHT);
/// assert!(map.heap_bytes() >= 5 * 4);
/// assert_eq!(map.grid(), &grid);
/// ```
#[derive(Debug, Clone)]
pub struct GridAstarMap {
    /// The grid it was built from (to recognise it again, see `search_cached`).
    grid: Grid2,
    /// Padded row length: `width + 2`.
    stride: usize,
    cells: Vec<u8>,
    /// Per padded cell, which of its eight neighbours are free, as move bits (`R` … `UL`).
    neighbours: Vec<u8>,
    movement: Movement2,
    /// The largest cost multiplier.
    max_cost: u64,
    /// Fixed-point orthogonal and diagonal step lengths.
    orth: u64,
    diag: u64,
    /// Heuristic step lengths: the above times the least multiplier.
    h_orth: u64,
    h_diag: u64,
    /// `⌈2⁶⁴ / stride⌉`: row of a padded index by a multiply.
    row_magic: u64,
    /// Once the grid has costs (and `update` ran): per multiplier, how many cells have it
    /// (`[0]`) and how many free cells (`[1]`), for the least and largest in O(256).
    counts: Option<Box<[[u32; 256]; 2]>>,
}

impl GridAstarMap {
    /// Prepares `grid` for searches under `movement`.
    ///
    /// # Errors
    /// [`SearchError::TooManyNodes`] when the padded grid has more cells than a `u32` index
    /// can address.
    ///
    /// ```
    /// use pp_graph_search::GridAstarMap;
    /// use pp_grid::{Grid2, Movement2};
    /// assert!(GridAstarMap::new(&Grid2::new(10, 10).unwrap(), Movement2::FOUR).is_ok());
    /// ```
    pub fn new(grid: &Grid2, movement: Movement2) -> Result<Self, SearchError> {
        let (width, height) = (grid.width(), grid.height());
        let stride = width as usize + 2;
        let n = stride * (height as usize + 2);
        if crate::state::MAX_NODES < n {
            return Err(SearchError::TooManyNodes { n_nodes: n, limit: crate::state::MAX_NODES });
        }
        let mut cells = vec![0u8; n];
        for y in 0..height as usize {
            let row = &mut cells[(y + 1) * stride + 1..(y + 1) * stride + 1 + width as usize];
            for (x, c) in row.iter_mut().enumerate() {
                let i = y * width as usize + x;
                if !grid.is_blocked_index(i) {
                    *c = grid.cost_index(i);
                }
            }
        }
        let mut neighbours = vec![0u8; n];
        for y in 1..=height as usize {
            let row = |dy: usize| &cells[(y + dy - 1) * stride..(y + dy) * stride];
            let (up, mid, down) = (row(0), row(1), row(2));
            let out = &mut neighbours[y * stride..(y + 1) * stride];
            for x in 1..=width as usize {
                // Bits in move order: R, L, D, U, DR, DL, UR, UL (`MOVE_DX`, `MOVE_DY`).
                let free = |row: &[u8], dx: usize| u8::from(row[x + dx - 1] != 0);
                out[x] = free(mid, 2)
                    | free(mid, 0) << 1
                    | free(down, 1) << 2
                    | free(up, 1) << 3
                    | free(down, 2) << 4
                    | free(down, 0) << 5
                    | free(up, 2) << 6
                    | free(up, 0) << 7;
            }
        }
        let max_cost = cells.iter().copied().max().unwrap_or(1).max(1);
        let mut map = GridAstarMap {
            grid: grid.clone(),
            stride,
            cells,
            neighbours,
            movement,
            max_cost: 0,
            orth: 0,
            diag: 0,
            h_orth: 0,
            h_diag: 0,
            row_magic: u64::MAX / stride as u64 + 1,
            counts: None,
        };
        map.set_scale(max_cost, grid.min_cost().max(1));
        Ok(map)
    }

    /// The fixed-point step lengths for the largest and least multipliers.
    fn set_scale(&mut self, max_cost: u8, min_cost: u8) {
        let n = self.cells.len();
        // Largest possible g or h: every cell entered diagonally at the largest multiplier
        // (< 2 · cells · max_cost in units of S); keep it below 2^G_BITS so g fits a cell's
        // word in `GridSearchState` (and g + h fits 64 bits).
        let bound = 2 * n as u128 * u128::from(max_cost);
        let bits = 128 - bound.leading_zeros();
        let k = 32.min(G_BITS.saturating_sub(bits));
        self.max_cost = u64::from(max_cost);
        self.orth = 1u64 << k;
        self.diag = (std::f64::consts::SQRT_2 * self.orth as f64).round() as u64;
        self.h_orth = self.orth * u64::from(min_cost);
        self.h_diag = self.diag * u64::from(min_cost);
    }

    /// Applies changed cells, as if the map were rebuilt from the changed grid (the same
    /// cells, neighbour bytes, step lengths and heuristic scale, so the same searches), in
    /// O(changes): each change rewrites its cell and the neighbour bytes around it. The
    /// fixed-point scale follows the largest multiplier and the heuristic's the least, kept
    /// exact by per-multiplier counts once the grid has costs (counted once, O(cells), when
    /// the first cost change meets a grid without costs). Returns the number of changes.
    ///
    /// # Errors
    /// [`SearchError::Grid`] with [`GridError::OutOfBounds`] for a cell outside the map or
    /// [`GridError::BadCost`] for `CellChange::Cost(0)`; nothing is applied then.
    ///
    /// ```
    /// use pp_graph_search::dynamic::CellChange;
    /// use pp_graph_search::{GridAstarMap, GridSearchState, NoTrace, grid_astar};
    /// use pp_grid::{Cell2, Grid2, Movement2};
    /// let mut grid = Grid2::from_ascii(".....\n.....\n").unwrap();
    /// let mut map = GridAstarMap::new(&grid, Movement2::FOUR).unwrap();
    /// let changes = [(Cell2::new(2, 0), CellChange::Block), (Cell2::new(2, 1), CellChange::Cost(4))];
    /// map.update(&changes).unwrap();
    /// grid.set_blocked(Cell2::new(2, 0), true);
    /// grid.set_cost(Cell2::new(2, 1), 4).unwrap();
    /// assert_eq!(map.grid(), &grid);
    /// let (path, _) = grid_astar(&map, Cell2::new(0, 0), Cell2::new(4, 0), &mut GridSearchState::new(), &mut NoTrace).unwrap();
    /// assert_eq!(path.unwrap().cost, 1.0 + 1.0 + 4.0 + 1.0 + 1.0 + 1.0);
    /// ```
    pub fn update(&mut self, changes: &[(Cell2, crate::dynamic::CellChange)]) -> Result<usize, SearchError> {
        use crate::dynamic::CellChange;
        for &(c, ch) in changes {
            if self.width() <= c.x || self.height() <= c.y {
                return Err(GridError::OutOfBounds {
                    what: "changed cell",
                    cell: vec![i64::from(c.x), i64::from(c.y)],
                    dims: vec![u64::from(self.width()), u64::from(self.height())],
                }
                .into());
            }
            if ch == CellChange::Cost(0) {
                return Err(GridError::BadCost { cost: 0.0 }.into());
            }
        }
        if self.grid.has_costs() && self.counts.is_none() {
            self.count_costs();
        }
        for &(c, ch) in changes {
            let i = self.grid.index(c);
            let (was_blocked, was_cost) = (self.grid.is_blocked_index(i), self.grid.cost_index(i));
            match ch {
                CellChange::Block => self.grid.set_blocked(c, true),
                CellChange::Free => self.grid.set_blocked(c, false),
                // Checked above: 1..=255.
                CellChange::Cost(v) => {
                    let _ = self.grid.set_cost(c, v);
                }
            }
            let (blocked, cost) = (self.grid.is_blocked_index(i), self.grid.cost_index(i));
            if self.grid.has_costs() && self.counts.is_none() {
                // Counted after this change: nothing to move.
                self.count_costs();
            } else if let Some(counts) = &mut self.counts
                && (blocked, cost) != (was_blocked, was_cost)
            {
                counts[0][usize::from(was_cost)] -= 1;
                counts[0][usize::from(cost)] += 1;
                counts[1][usize::from(was_cost)] -= u32::from(!was_blocked);
                counts[1][usize::from(cost)] += u32::from(!blocked);
            }
            let p = (c.y as usize + 1) * self.stride + c.x as usize + 1;
            self.cells[p] = if blocked { 0 } else { cost };
        }
        for &(c, _) in changes {
            let p = (c.y as usize + 1) * self.stride + c.x as usize + 1;
            for q in [p - self.stride - 1, p - 1, p + self.stride - 1] {
                for q in q..q + 3 {
                    self.neighbours[q] = self.neighbour_bits(q);
                }
            }
        }
        let (max_cost, min_cost) = match &self.counts {
            // As `new`: the largest free multiplier (1 when none), the least of all cells'.
            Some(counts) => (
                (1..256).rev().find(|&m| counts[1][m] != 0).unwrap_or(1) as u8,
                (1..256).find(|&m| counts[0][m] != 0).unwrap_or(1) as u8,
            ),
            None => (1, 1),
        };
        self.set_scale(max_cost, min_cost);
        Ok(changes.len())
    }

    /// Counts the grid's cells by cost multiplier (all, and the free ones), O(cells).
    fn count_costs(&mut self) {
        let mut counts = Box::new([[0u32; 256]; 2]);
        for i in 0..self.grid.n_cells() {
            let c = usize::from(self.grid.cost_index(i));
            counts[0][c] += 1;
            counts[1][c] += u32::from(!self.grid.is_blocked_index(i));
        }
        self.counts = Some(counts);
    }

    /// The neighbour byte of padded cell `p` (as `new` builds it; 0 for the padding, whose
    /// byte no search reads, as `new` leaves it).
    fn neighbour_bits(&self, p: usize) -> u8 {
        let (x, y) = (p % self.stride, p / self.stride);
        if x == 0 || x == self.stride - 1 || y == 0 || y == self.height() as usize + 1 {
            return 0;
        }
        let mut bits = 0;
        for k in 0..8 {
            let q = (p + MOVE_DX[k] + MOVE_DY[k] * self.stride) - self.stride - 1;
            bits |= u8::from(self.cells[q] != 0) << k;
        }
        bits
    }

    /// Columns of the grid.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.grid.width()
    }

    /// Rows of the grid.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.grid.height()
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement2 {
        self.movement
    }

    /// The grid the map was built from.
    #[must_use]
    pub fn grid(&self) -> &Grid2 {
        &self.grid
    }

    /// Bytes of heap memory held (two per padded cell, and the grid's copy).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.cells.capacity() + self.neighbours.capacity() + self.grid.heap_bytes()
    }

    /// Padded index of an in-bounds free cell, or the error naming it.
    fn node(&self, what: &'static str, c: Cell2) -> Result<usize, SearchError> {
        if self.width() <= c.x || self.height() <= c.y {
            return Err(GridError::OutOfBounds {
                what,
                cell: vec![i64::from(c.x), i64::from(c.y)],
                dims: vec![u64::from(self.width()), u64::from(self.height())],
            }
            .into());
        }
        let i = (c.y as usize + 1) * self.stride + c.x as usize + 1;
        if self.cells[i] == 0 {
            return Err(GridError::Blocked { what, cell: vec![i64::from(c.x), i64::from(c.y)] }.into());
        }
        Ok(i)
    }

    /// `(x, y)` in padded coordinates.
    #[inline(always)]
    fn xy(&self, p: usize) -> (usize, usize) {
        let y = ((u128::from(self.row_magic) * p as u128) >> 64) as usize;
        (p - y * self.stride, y)
    }

    /// The grid's row-major cell index of a padded index.
    #[inline(always)]
    fn grid_index(&self, p: usize) -> usize {
        let (x, y) = self.xy(p);
        (y - 1) * (self.stride - 2) + (x - 1)
    }

    /// Step cost in `f64`, as [`crate::GridGraph2`] charges it.
    fn step_cost(&self, from: usize, to: usize) -> f64 {
        let m = f64::from(self.cells[to]);
        let d = from.abs_diff(to);
        if d == 1 || d == self.stride { m } else { std::f64::consts::SQRT_2 * m }
    }
}

/// Moves by bit: right, left, down, up, down-right, down-left, up-right, up-left, as
/// `(dx + 1, dy + 1)`; a cell's mark holds the index of the move that reached it.
const MOVE_DX: [usize; 8] = [2, 0, 1, 1, 2, 0, 2, 0];
const MOVE_DY: [usize; 8] = [1, 1, 2, 0, 2, 2, 0, 0];
/// The move of the start's mark: none.
const NO_MOVE: u8 = 8;
const R: u32 = 1;
const L: u32 = 2;
const D: u32 = 4;
const U: u32 = 8;
const DR: u32 = 16;
const DL: u32 = 32;
const UR: u32 = 64;
const UL: u32 = 128;
/// Per arrival move: the parent and the successors the parent reached by an orthogonal step.
/// Relaxing them again through this cell cannot lower their cost (a step into `v` costs
/// `len · m(v)`, and `m(u) + … ≥ 0`), so they are skipped: the expansions, costs and parents
/// are exactly those of plain A*, with three fewer moves relaxed per expansion (folded into
/// `RELAX`).
const SKIP_ORTH_FROM_PARENT: [u32; 9] = [
    L | DL | UL, // arrived moving right: parent on the left
    R | DR | UR, // moving left
    U | UR | UL, // moving down
    D | DR | DL, // moving up
    UL | L | U,  // moving down-right: parent up-left
    UR | R | U,  // moving down-left
    DL | L | D,  // moving up-right
    DR | R | D,  // moving up-left
    0,           // the start
];

/// Per arrival move, for 8-connected moves without costs: two more moves that cannot improve
/// their cell, each as `(neighbour, move)`: the move is dominated when that neighbour of this
/// cell is free. A step into `v` then costs only `|step|`, so strict triangle inequalities
/// decide:
/// - arrived orthogonally (moving right, say): the parent reached the cells beside this one
///   (down, up) by a diagonal, cost √2 < 1 + 1, when that diagonal was legal: always with
///   corner cutting, else when the cell beside the parent (down-left, up-left) is free;
/// - arrived diagonally (moving down-right, say): the parent reached left and up of this cell
///   by an orthogonal step, and from each the cell one further (down-left, up-right) costs
///   2 < √2 + 1 through here. Without corner cutting that diagonal is legal only when that
///   orthogonal cell is free, so it is always skipped; with it, only when that cell is free.
///
/// Their cost through this cell is strictly above what the parent's side gives, so skipping
/// them changes no expansion, cost or parent of plain A*: it only drops entries that would
/// have gone stale.
const DOMINATED: [[(u32, u32); 2]; 9] = [
    [(DL, D), (UL, U)], // moving right
    [(DR, D), (UR, U)], // moving left
    [(UR, R), (UL, L)], // moving down
    [(DR, R), (DL, L)], // moving up
    [(L, DL), (U, UR)], // moving down-right: via left, via up
    [(R, DR), (U, UL)], // moving down-left: via right, via up
    [(L, UL), (D, DR)], // moving up-right: via left, via down
    [(R, UR), (D, DL)], // moving up-left: via right, via down
    [(0, 0), (0, 0)],   // the start
];

/// The moves to relax from a cell reached by move `arrived` whose free neighbours are `free`
/// (move bits): a move is tried when its cell is free, a diagonal also needs its orthogonal
/// cells (both, or with corner cutting either), and it is not one the parent or its
/// neighbours already reach as cheaply (`SKIP_ORTH_FROM_PARENT`, and `DOMINATED` for
/// 8-connected moves without costs).
const fn moves_to_relax(moves: u8, costs: bool, arrived: usize, free: u32) -> u8 {
    let mut skip = SKIP_ORTH_FROM_PARENT[arrived];
    if moves != FOUR && !costs {
        let always = if arrived < 4 { moves == EIGHT_CUTTING } else { moves == EIGHT };
        let [(ca, a), (cb, b)] = DOMINATED[arrived];
        if always || free & ca != 0 {
            skip |= a;
        }
        if always || free & cb != 0 {
            skip |= b;
        }
    }
    let mut try_ = free & (R | L | D | U);
    if moves != FOUR {
        let diagonals = [(DR, R, D), (DL, L, D), (UR, R, U), (UL, L, U)];
        let mut k = 0;
        while k < 4 {
            let (m, a, b) = diagonals[k];
            let (a, b) = (free & a != 0, free & b != 0);
            if free & m != 0 && (if moves == EIGHT_CUTTING { a || b } else { a && b }) {
                try_ |= m;
            }
            k += 1;
        }
    }
    (try_ & !skip) as u8
}

/// [`moves_to_relax`] for every arrival (rows past the start's are unused) and neighbour set.
const fn relax_table(moves: u8, costs: bool) -> [[u8; 256]; 16] {
    let mut table = [[0u8; 256]; 16];
    let mut arrived = 0;
    while arrived <= NO_MOVE as usize {
        let mut free = 0;
        while free < 256 {
            table[arrived][free] = moves_to_relax(moves, costs, arrived, free as u32);
            free += 1;
        }
        arrived += 1;
    }
    table
}

/// The tables of the six variants of `run`, indexed by `variant(MOVES, COSTS)`.
static RELAX: [[[u8; 256]; 16]; 6] = [
    relax_table(FOUR, false),
    relax_table(FOUR, true),
    relax_table(EIGHT, false),
    relax_table(EIGHT, true),
    relax_table(EIGHT_CUTTING, false),
    relax_table(EIGHT_CUTTING, true),
];

const fn variant(moves: u8, costs: bool) -> usize {
    moves as usize * 2 + costs as usize
}

/// The relax table (`RELAX`) of `movement`, with (`costs`) or without cost multipliers other
/// than 1: by arrival move (8 for the start) and free-neighbour bits, the moves to relax.
/// Shared with LPA*'s first search on grids (`dynamic::grid_incremental`).
pub(crate) fn relax_table_of(movement: Movement2, costs: bool) -> &'static [[u8; 256]; 16] {
    let moves = match (movement.connectivity, movement.corner_cutting) {
        (Connectivity2::Four, _) => FOUR,
        (Connectivity2::Eight, false) => EIGHT,
        (Connectivity2::Eight, true) => EIGHT_CUTTING,
    };
    &RELAX[variant(moves, costs)]
}

/// Reusable state of [`grid_astar`] and [`grid_dijkstra`]: 8 bytes per padded cell, reset in
/// O(1) per query (a generation stamp), and the open list. Keep one per thread and map.
///
/// ```text
/// word    u64 per cell: generation << 54 | (G_MAX − g) << 4 | move
///         generation < open → unseen this query, open → open, open + 1 → closed
///         g      fixed point, < 2⁵⁰ (the map's step length is chosen so), G_MAX = 2⁵⁰ − 1
///         move   the step that reached the cell (its parent is one step back), 8 for the start
/// ```
/// One word answers the successor test with one load and one comparison: the word a
/// successor would get at cost `g` is `open << 54 | (G_MAX − g) << 4`, and it is an
/// improvement exactly when the stored word is below it (an older generation, or open with a
/// larger g; a closed cell's generation is higher). The generation has 10 bits: every 510
/// queries the words are zeroed once.
///
/// ```
/// use pp_graph_search::GridSearchState;
/// assert_eq!(GridSearchState::BYTES_PER_NODE, 8);
/// assert_eq!(GridSearchState::new().heap_bytes(), 0);
/// ```
#[derive(Debug, Clone, Default)]
pub struct GridSearchState {
    words: Vec<u64>,
    /// Open generation of this query; closed is `open + 1`.
    open: u64,
    queue: BucketQueue,
}

/// Bits of the generation, at the top of a cell's word.
const GEN_BITS: u32 = 10;
const GEN_SHIFT: u32 = 64 - GEN_BITS;
/// Bits of g in a cell's word (below the generation, above the move).
const G_BITS: u32 = GEN_SHIFT - 4;
const G_MAX: u64 = (1 << G_BITS) - 1;

impl GridSearchState {
    /// Bytes of per-cell state.
    pub const BYTES_PER_NODE: usize = size_of::<u64>();

    /// An empty state; arrays grow on the first query.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Bytes of heap memory held.
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.words.capacity() * Self::BYTES_PER_NODE + self.queue.heap_bytes()
    }

    fn begin(&mut self, n: usize, shift: u32, span: u64, start: u64) {
        if self.words.len() < n {
            self.words.resize(n, 0);
        }
        if (1 << GEN_BITS) - 4 <= self.open {
            self.words.fill(0);
            self.open = 0;
        }
        self.open += 2;
        self.queue.clear(shift, span, start);
    }
}

/// A* on a prepared grid: a cheapest path from `start` to `goal` under the map's movement
/// (octile heuristic for 8-connected moves, Manhattan for 4-connected, scaled by the least
/// cost multiplier), ties broken toward larger `g`. The same costs and result as
/// [`crate::astar()`] on a [`crate::GridGraph2`] with [`crate::Octile`], two to four times as
/// fast on the Moving AI maps (see `cargo xtask bench`). Path nodes are the grid's row-major
/// cell indices.
///
/// Expansions (their order too) and the path are exactly those of plain A* in the same fixed
/// point and tie order; [`SearchStats::generated`] and [`SearchStats::max_open`] count this
/// search's own insertions, fewer than plain A*'s, as successors that cannot improve are
/// never inserted.
///
/// # Complexity
/// O(cells · log C) worst case for a radix heap over C = the largest cost; with the
/// heuristic far fewer cells are expanded.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is out of bounds or blocked.
///
/// # Examples
/// ```
/// use pp_graph_search::{GridAstarMap, GridSearchState, NoTrace, grid_astar};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
/// let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
/// let mut state = GridSearchState::new();
/// let (path, stats) = grid_astar(&map, Cell2::new(0, 0), Cell2::new(3, 2), &mut state, &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert_eq!(path.cost, 5.0); // no corner cutting past the wall
/// assert_eq!(path.nodes.first(), Some(&grid.index(Cell2::new(0, 0))));
/// assert_eq!(stats.path_nodes, 6);
/// ```
pub fn grid_astar<T: Trace>(
    map: &GridAstarMap,
    start: Cell2,
    goal: Cell2,
    state: &mut GridSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    search::<true, T>(map, start, goal, state, trace)
}

/// Dijkstra on a prepared grid: [`grid_astar`] without a heuristic (ties toward larger `g`),
/// the same costs as [`crate::dijkstra()`] on a [`crate::GridGraph2`].
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is out of bounds or blocked.
///
/// # Examples
/// ```
/// use pp_graph_search::{GridAstarMap, GridSearchState, NoTrace, grid_dijkstra};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let mut grid = Grid2::from_ascii("...\n...\n").unwrap();
/// grid.set_cost(Cell2::new(1, 0), 5).unwrap();
/// let map = GridAstarMap::new(&grid, Movement2::FOUR).unwrap();
/// let (path, _) = grid_dijkstra(&map, Cell2::new(0, 0), Cell2::new(2, 0), &mut GridSearchState::new(), &mut NoTrace).unwrap();
/// assert_eq!(path.unwrap().cost, 4.0); // down, right, right, up: around the cost-5 cell
/// ```
pub fn grid_dijkstra<T: Trace>(
    map: &GridAstarMap,
    start: Cell2,
    goal: Cell2,
    state: &mut GridSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    search::<false, T>(map, start, goal, state, trace)
}

thread_local! {
    /// The map of the last grid and movement seen by [`search_cached`] on this thread.
    static MAP: RefCell<Option<Rc<GridAstarMap>>> = const { RefCell::new(None) };
}

/// [`grid_astar`] (`heuristic`) or [`grid_dijkstra`] behind [`crate::search_grid2`]: on the map
/// cached for this thread when it was built from a grid equal to `grid` under `movement` (an
/// O(cells / 64) comparison without costs), otherwise on a new one, which replaces it.
pub(crate) fn search_cached<T: Trace>(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goal: Cell2,
    heuristic: bool,
    state: &mut GridSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let map =
        crate::jps::cached(&MAP, |m| m.movement == movement && &m.grid == grid, || GridAstarMap::new(grid, movement))?;
    if heuristic { grid_astar(&map, start, goal, state, trace) } else { grid_dijkstra(&map, start, goal, state, trace) }
}

fn search<const HEURISTIC: bool, T: Trace>(
    map: &GridAstarMap,
    start: Cell2,
    goal: Cell2,
    state: &mut GridSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let s = map.node("start", start)?;
    let t = map.node("goal", goal)?;
    let eight = map.movement.connectivity == Connectivity2::Eight;
    Ok(match (eight, map.movement.corner_cutting, map.grid.has_costs()) {
        (false, _, false) => run::<HEURISTIC, FOUR, false, T>(map, s, t, state, trace),
        (false, _, true) => run::<HEURISTIC, FOUR, true, T>(map, s, t, state, trace),
        (true, false, false) => run::<HEURISTIC, EIGHT, false, T>(map, s, t, state, trace),
        (true, false, true) => run::<HEURISTIC, EIGHT, true, T>(map, s, t, state, trace),
        (true, true, false) => run::<HEURISTIC, EIGHT_CUTTING, false, T>(map, s, t, state, trace),
        (true, true, true) => run::<HEURISTIC, EIGHT_CUTTING, true, T>(map, s, t, state, trace),
    })
}

/// Movement kinds as const parameters.
const FOUR: u8 = 0;
const EIGHT: u8 = 1;
const EIGHT_CUTTING: u8 = 2;

// Not inlined: one call per query, and each of the six variants shows by itself in profiles.
#[inline(never)]
fn run<const HEURISTIC: bool, const MOVES: u8, const COSTS: bool, T: Trace>(
    map: &GridAstarMap,
    s: usize,
    t: usize,
    state: &mut GridSearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats) {
    let n = map.cells.len();
    let cells = &map.cells[..n];
    let neighbours = &map.neighbours[..n];
    let table = &RELAX[variant(MOVES, COSTS)];
    let stride = map.stride;
    let (tx, ty) = map.xy(t);
    let (orth, diag, h_orth, h_diag) = (map.orth, map.diag, map.h_orth, map.h_diag);
    let h_at = |x: usize, y: usize| -> u64 {
        if !HEURISTIC {
            return 0;
        }
        let (dx, dy) = (x.abs_diff(tx) as u64, y.abs_diff(ty) as u64);
        if MOVES == FOUR { (dx + dy) * h_orth } else { dx.abs_diff(dy) * h_orth + dx.min(dy) * h_diag }
    };
    let h = |p: usize| -> u64 {
        let (x, y) = map.xy(p);
        h_at(x, y)
    };
    // Quanta of 1/64 of an orthogonal step; open priorities lie within two of the longest
    // steps above the least (f_v = g_u + c + h_v ≤ f_u + 2c, as h changes by at most c).
    state.begin(n, map.orth.trailing_zeros().saturating_sub(6), 2 * map.diag * map.max_cost, h(s));
    let open = state.open;
    // The word of an open cell at g is `base - (g << 4)` plus its move (see `GridSearchState`).
    let base = open << GEN_SHIFT | G_MAX << 4;
    let unseen = open << GEN_SHIFT;
    let GridSearchState { words, queue, .. } = state;
    // Cut to the map's length: with the interior bound below, no neighbour access is checked.
    let words = &mut words[..n];
    let mut stats = SearchStats::default();
    words[s] = base | u64::from(NO_MOVE);
    queue.push(h(s), 0, s as u32);
    stats.generated = 1;
    trace.generated(map.grid_index(s));
    let mut open_count = 1usize;
    let mut max_open = 1usize;
    loop {
        // Duplicates of cells already closed when their quantum comes up are dropped before
        // the quantum is sorted (a third of all entries are stale: a cell reached first by a
        // dearer path is improved later). Checking g as well would also drop duplicates whose
        // better twin is still open; with g in its own array that cost a second load per entry
        // and was slower on the Dragon Age maps (not measured again since g shares the word).
        let Some((u, gu)) = queue.pop_live(|v| words[v as usize] >> GEN_SHIFT == open) else {
            stats.max_open = max_open;
            return (None, stats);
        };
        let u = u as usize;
        let word = words[u];
        if word >> GEN_SHIFT != open {
            continue; // stale: already closed
        }
        words[u] = word + (1 << GEN_SHIFT);
        open_count -= 1;
        stats.expanded += 1;
        trace.expanded(map.grid_index(u));
        if u == t {
            break;
        }
        // Interior cell of the padded map: the compiler drops the checks of the neighbour
        // accesses below.
        assert!(stride < u && u + stride + 1 < n);
        // One lookup gives the moves to relax: free, legal and not dominated (see `RELAX`).
        let moves = u32::from(table[(word & 15) as usize][usize::from(neighbours[u])]);
        let (xu, yu) = map.xy(u);
        let mut generated = 0;
        // A macro, not a closure: the closure was not inlined into the loop.
        macro_rules! relax {
            ($bit:expr, $dir:expr, $v:expr, $step:expr, $x:expr, $y:expr) => {
                if moves & $bit != 0 {
                    let v = $v;
                    let m = if COSTS { u64::from(cells[v]) } else { 1 };
                    let gv = gu + $step * m;
                    let new = base - (gv << 4);
                    let old = words[v];
                    if old < new {
                        open_count += usize::from(old < unseen);
                        words[v] = new | $dir;
                        queue.push(gv + h_at($x, $y), gv, v as u32);
                        generated += 1;
                        trace.generated(map.grid_index(v));
                    }
                }
            };
        }
        relax!(R, 0, u + 1, orth, xu + 1, yu);
        relax!(L, 1, u - 1, orth, xu - 1, yu);
        relax!(D, 2, u + stride, orth, xu, yu + 1);
        relax!(U, 3, u - stride, orth, xu, yu - 1);
        if MOVES != FOUR {
            relax!(DR, 4, u + stride + 1, diag, xu + 1, yu + 1);
            relax!(DL, 5, u + stride - 1, diag, xu - 1, yu + 1);
            relax!(UR, 6, u - stride + 1, diag, xu + 1, yu - 1);
            relax!(UL, 7, u - stride - 1, diag, xu - 1, yu - 1);
        }
        stats.generated += generated;
        max_open = max_open.max(open_count);
    }
    let mut padded = vec![t];
    let mut at = t;
    while words[at] & 15 != u64::from(NO_MOVE) {
        let m = (words[at] & 15) as usize;
        at = (at + stride + 1).wrapping_sub(MOVE_DX[m] + MOVE_DY[m] * stride);
        padded.push(at);
    }
    padded.reverse();
    let cost = padded.windows(2).fold(0.0, |c, w| c + map.step_cost(w[0], w[1]));
    let nodes: Vec<usize> = padded.iter().map(|&p| map.grid_index(p)).collect();
    stats.path_nodes = nodes.len();
    stats.max_open = max_open;
    (Some(NodePath { nodes, cost }), stats)
}

/// The three movements, for the crate's tests to pick from by index.
#[cfg(test)]
pub(crate) const MOVEMENTS: [Movement2; 3] = [Movement2::FOUR, Movement2::EIGHT, Movement2::EIGHT_CUTTING];

/// A random grid for the crate's tests, and the xorshift stream that drew it (for more
/// draws): cell `i` is blocked when its draw `r` has `r % block == 0`, else, with
/// `Some((every, max))`, gets cost `(r >> 8) % max + 1` when `r % every == 0`.
#[cfg(test)]
pub(crate) fn random_grid(
    width: u32,
    height: u32,
    seed: u64,
    block: u64,
    costs: Option<(u64, u64)>,
) -> (Grid2, impl FnMut() -> u64) {
    let mut x = seed | 1;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut grid = Grid2::new(width, height).unwrap();
    for i in 0..grid.n_cells() {
        let r = next();
        if r % block == 0 {
            grid.set_blocked_index(i, true);
        } else if let Some((every, max)) = costs
            && r % every == 0
        {
            grid.set_cost(grid.cell(i), ((r >> 8) % max + 1) as u8).unwrap();
        }
    }
    (grid, next)
}

/// A cell drawn from `next` (the crate's tests).
#[cfg(test)]
pub(crate) fn random_cell(grid: &Grid2, next: &mut impl FnMut() -> u64) -> Cell2 {
    grid.cell((next() % grid.n_cells() as u64) as usize)
}

/// A random grid for the crate's tests (a quarter blocked; with `costs`, a third of the rest
/// costing 1–6) with two cells drawn from it and freed, in draw order, and the generator for
/// later draws.
#[cfg(test)]
pub(crate) fn random_problem(
    width: u32,
    height: u32,
    seed: u64,
    costs: bool,
) -> (Grid2, Cell2, Cell2, impl FnMut() -> u64) {
    let (mut grid, mut next) = random_grid(width, height, seed, 4, costs.then_some((3, 6)));
    let (a, b) = (random_cell(&grid, &mut next), random_cell(&grid, &mut next));
    grid.set_blocked(a, false);
    grid.set_blocked(b, false);
    (grid, a, b, next)
}

/// The draws the crate's random grid proptests share: a size, the seed of the grid's stream,
/// whether cells get costs, and a movement.
#[cfg(test)]
#[derive(Debug, Clone)]
pub(crate) struct GridCase {
    pub width: u32,
    pub height: u32,
    pub seed: u64,
    pub costs: bool,
    pub movement: Movement2,
}

#[cfg(test)]
impl GridCase {
    /// [`random_problem`] of this case.
    pub(crate) fn problem(&self) -> (Grid2, Cell2, Cell2, impl FnMut() -> u64) {
        random_problem(self.width, self.height, self.seed, self.costs)
    }
}

/// Cases with sides in `sides`, any seed, costs or not, any of [`MOVEMENTS`].
#[cfg(test)]
pub(crate) fn grid_case(sides: std::ops::Range<u32>) -> impl proptest::strategy::Strategy<Value = GridCase> {
    use proptest::prelude::*;
    (sides.clone(), sides, any::<u64>(), any::<bool>(), 0usize..3)
        .prop_map(|(width, height, seed, costs, m)| GridCase { width, height, seed, costs, movement: MOVEMENTS[m] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoTrace;
    use crate::dynamic::CellChange;
    use proptest::prelude::*;

    proptest! {
        /// A map updated change by change equals one rebuilt from the changed grid (cells,
        /// neighbour bytes, scale, heuristic scale, the grid), and searches on it give the
        /// same path and stats; from grids with and without costs, under every movement.
        #[test]
        fn an_updated_map_equals_a_rebuilt_one(
            case in grid_case(1..20),
            rounds in 1usize..6,
        ) {
            let movement = case.movement;
            let (mut grid, mut next) = random_grid(case.width, case.height, case.seed, 4, case.costs.then_some((3, 9)));
            let mut map = GridAstarMap::new(&grid, movement).unwrap();
            let mut state = GridSearchState::new();
            for _ in 0..rounds {
                let k = next() % 6;
                let changes: Vec<_> = (0..k)
                    .map(|_| {
                        let c = grid.cell((next() % grid.n_cells() as u64) as usize);
                        let ch = match next() % 5 {
                            0 | 1 => CellChange::Block,
                            2 | 3 => CellChange::Free,
                            _ => CellChange::Cost((next() % 7 + 1) as u8),
                        };
                        (c, ch)
                    })
                    .collect();
                prop_assert_eq!(map.update(&changes).unwrap(), changes.len());
                for &(c, ch) in &changes {
                    match ch {
                        CellChange::Block => grid.set_blocked(c, true),
                        CellChange::Free => grid.set_blocked(c, false),
                        CellChange::Cost(v) => grid.set_cost(c, v).unwrap(),
                    }
                }
                let rebuilt = GridAstarMap::new(&grid, movement).unwrap();
                prop_assert_eq!(&map.grid, &rebuilt.grid);
                prop_assert_eq!(&map.cells, &rebuilt.cells);
                prop_assert_eq!(&map.neighbours, &rebuilt.neighbours);
                prop_assert_eq!(
                    (map.max_cost, map.orth, map.diag, map.h_orth, map.h_diag),
                    (rebuilt.max_cost, rebuilt.orth, rebuilt.diag, rebuilt.h_orth, rebuilt.h_diag)
                );
                let (s, t) = (grid.cell((next() % grid.n_cells() as u64) as usize), grid.cell((next() % grid.n_cells() as u64) as usize));
                let got = grid_astar(&map, s, t, &mut state, &mut NoTrace);
                let want = grid_astar(&rebuilt, s, t, &mut state, &mut NoTrace);
                prop_assert_eq!(got, want);
            }
            let bad = [(Cell2::new(case.width, 0), CellChange::Block)];
            prop_assert!(map.update(&bad).is_err());
            prop_assert!(map.update(&[(Cell2::new(0, 0), CellChange::Cost(0))]).is_err());
            prop_assert_eq!(&map.grid, &grid);
        }
    }

    /// One state serves maps of different sizes: after a big map, a small one (its arrays are
    /// then longer than the map) and back.
    #[test]
    fn state_is_shared_across_map_sizes() {
        let big = GridAstarMap::new(&Grid2::new(40, 30).unwrap(), Movement2::EIGHT).unwrap();
        let small = GridAstarMap::new(&Grid2::new(3, 2).unwrap(), Movement2::FOUR).unwrap();
        let mut state = GridSearchState::new();
        for _ in 0..2 {
            let (p, _) = grid_astar(&big, Cell2::new(0, 0), Cell2::new(39, 29), &mut state, &mut NoTrace).unwrap();
            assert!((p.unwrap().cost - (10.0 + 29.0 * std::f64::consts::SQRT_2)).abs() < 1e-9);
            let (p, _) = grid_dijkstra(&small, Cell2::new(0, 0), Cell2::new(2, 1), &mut state, &mut NoTrace).unwrap();
            assert_eq!(p.unwrap().cost, 3.0);
        }
    }

    /// Each cell's neighbour byte has bit `k` set exactly when the cell one move `k` away
    /// is free (blocked cells, the border and the padding are not).
    #[test]
    fn neighbour_bytes_name_the_free_neighbours() {
        let grid = Grid2::from_ascii("..#..\n#...#\n..#.#\n.....\n").unwrap();
        let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
        let stride = map.stride;
        let mut seen = [0usize; 2];
        for y in 1..=grid.height() as usize {
            for x in 1..=grid.width() as usize {
                let i = y * stride + x;
                for k in 0..8 {
                    let (vx, vy) = (x + MOVE_DX[k] - 1, y + MOVE_DY[k] - 1);
                    let inside =
                        (1..=grid.width() as usize).contains(&vx) && (1..=grid.height() as usize).contains(&vy);
                    let free = inside && !grid.is_blocked(Cell2::new(vx as u32 - 1, vy as u32 - 1));
                    assert_eq!(map.neighbours[i] >> k & 1 == 1, free, "cell ({x}, {y}), move {k}");
                    seen[usize::from(free)] += 1;
                }
            }
        }
        assert!(seen[0] > 0 && seen[1] > 0);
    }

    /// When the 10-bit generation wraps, the words are zeroed: cells closed in the query
    /// before the wrap do not look closed after it, and answers stay right across it.
    #[test]
    fn generation_wrap_keeps_answers() {
        let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
        let map = GridAstarMap::new(&grid, Movement2::EIGHT).unwrap();
        let mut state = GridSearchState::new();
        let (s, t) = (Cell2::new(0, 0), Cell2::new(3, 2));
        let want = grid_astar(&map, s, t, &mut state, &mut NoTrace).unwrap().0.unwrap();
        state.open = (1 << GEN_BITS) - 5;
        for _ in 0..4 {
            let got = grid_astar(&map, s, t, &mut state, &mut NoTrace).unwrap().0.unwrap();
            assert_eq!(got, want);
        }
        assert!(state.open < 10, "the generation did not wrap: {}", state.open);
    }
}
