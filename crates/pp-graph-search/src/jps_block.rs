//! Block-based Jump Point Search (Harabor and Grastien 2014, "Improving Jump Point
//! Search"): the jumps of [`crate::jps()`] with straight runs scanned 64 cells at a time.
//!
//! ```text
//! layout (rows, and a transposed copy for columns), 1 bit per cell, 1 = blocked:
//!   line l ∈ −1..=n (pad lines −1 and n all blocked)
//!   [ 64 pad bits | data bits (past the line's end: blocked) | 64 pad bits ]
//! forward scan from position p on line l, window bit i ↔ position p0 + i:
//!   U, M, D = windows of lines l−1, l, l+1
//!   forced  = (U << 1) & !U  |  (D << 1) & !D      side cell free, cell behind it blocked
//!   stop    = (forced | M) & !1                    first set bit: jump point or obstacle
//!   no stop → p0 += 63 (bit 63 becomes bit 0 of the next window)
//! backward scans mirror it with >> and leading_zeros
//! ```
//! With the pad bits, scans need no bounds checks. The goal ends a scan when it lies on the
//! line before the first stop. Diagonal jumps step one cell at a time and run the two
//! straight scans at every cell, as in the paper.

use crate::jps::{Jumper, Occupancy, check_grid, jump_with, search};
use crate::{Path, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2};

/// Padded bit lines: the rows of a grid, or its columns.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Lines {
    words: Vec<u64>,
    /// Words per line (2 pad words plus the data words).
    stride: usize,
}

impl Lines {
    /// `n_lines` lines of `len` positions; `blocked(line, pos)` gives the occupancy.
    fn build(n_lines: usize, len: usize, mut blocked: impl FnMut(usize, usize) -> bool) -> Lines {
        let data = len.div_ceil(64);
        let stride = data + 2;
        // Pad lines above and below, and one spare word so unaligned reads stay in bounds.
        let mut words = vec![u64::MAX; (n_lines + 2) * stride + 1];
        for l in 0..n_lines {
            let base = (l + 1) * stride + 1;
            for k in 0..data {
                let mut word = 0u64;
                for bit in 0..64 {
                    let pos = k * 64 + bit;
                    if len <= pos || blocked(l, pos) {
                        word |= 1 << bit;
                    }
                }
                words[base + k] = word;
            }
        }
        Lines { words, stride }
    }

    /// Bits of positions `p .. p + 64` of line `l` (`−1 ≤ l ≤ n_lines`, `−64 ≤ p`).
    #[inline(always)]
    fn window(&self, l: i32, p: i32) -> u64 {
        let q = ((l + 1) as usize * self.stride) * 64 + (p + 64) as usize;
        let (i, s) = (q >> 6, q & 63);
        if s == 0 { self.words[i] } else { (self.words[i] >> s) | (self.words[i + 1] << (64 - s)) }
    }

    /// Scans line `l` from position `p` toward larger positions: the first jump point, or
    /// `goal` (a position on this line) if it comes first; `None` at an obstacle.
    #[inline]
    fn scan_forward(&self, l: i32, p: i32, goal: Option<i32>) -> Option<i32> {
        let mut p0 = p;
        loop {
            let (u, m, d) = (self.window(l - 1, p0), self.window(l, p0), self.window(l + 1, p0));
            let stop = (((u << 1) & !u) | ((d << 1) & !d) | m) & !1;
            if stop != 0 {
                let i = stop.trailing_zeros() as i32;
                let c = p0 + i;
                if let Some(g) = goal
                    && p < g
                    && g <= c
                {
                    return Some(g);
                }
                return if (m >> i) & 1 == 1 { None } else { Some(c) };
            }
            p0 += 63;
        }
    }

    /// As [`Lines::scan_forward`], toward smaller positions.
    #[inline]
    fn scan_backward(&self, l: i32, p: i32, goal: Option<i32>) -> Option<i32> {
        let mut p1 = p;
        loop {
            let base = p1 - 63;
            let (u, m, d) = (self.window(l - 1, base), self.window(l, base), self.window(l + 1, base));
            let stop = (((u >> 1) & !u) | ((d >> 1) & !d) | m) & !(1 << 63);
            if stop != 0 {
                let i = 63 - stop.leading_zeros() as i32;
                let c = base + i;
                if let Some(g) = goal
                    && c <= g
                    && g < p
                {
                    return Some(g);
                }
                return if (m >> i) & 1 == 1 { None } else { Some(c) };
            }
            p1 -= 63;
        }
    }

    /// Whether positions `a ..= b` of line `l` are all free (`0 ≤ a ≤ b` < the line's length).
    #[inline]
    fn all_free(&self, l: i32, a: i32, b: i32) -> bool {
        let mut p0 = a;
        while p0 <= b {
            let n = (b - p0 + 1).min(64);
            let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
            if self.window(l, p0) & mask != 0 {
                return false;
            }
            p0 += 64;
        }
        true
    }

    fn heap_bytes(&self) -> usize {
        self.words.len() * 8
    }
}

/// The preprocessed grid of block JPS: the occupancy bits row by row and column by column,
/// padded so that 64-cell scans need no bounds checks.
///
/// Building it is O(cells) (a bit transpose); memory is about 2 bits per cell plus a copy of
/// the grid (1 bit per cell). Build it once per map and reuse it for every query.
///
/// ```
/// use pp_graph_search::JpsBlockMap;
/// use pp_grid::Grid2;
/// let map = JpsBlockMap::new(&Grid2::new(100, 50).unwrap()).unwrap();
/// assert_eq!(map.grid().width(), 100);
/// assert!(map.heap_bytes() < 100 * 50); // under a byte per cell
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JpsBlockMap {
    grid: Grid2,
    rows: Lines,
    cols: Lines,
}

impl JpsBlockMap {
    /// Preprocesses `grid` (copied) for [`jps_block`].
    ///
    /// # Errors
    /// [`SearchError::BadParameter`] when the grid has a cost layer (JPS assumes unit
    /// costs); [`SearchError::TooManyNodes`] past `u32::MAX - 1` cells.
    ///
    /// ```
    /// use pp_graph_search::JpsBlockMap;
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(4, 4).unwrap();
    /// g.set_cost(Cell2::new(1, 1), 2).unwrap();
    /// assert!(JpsBlockMap::new(&g).is_err());
    /// ```
    pub fn new(grid: &Grid2) -> Result<Self, SearchError> {
        check_grid(grid)?;
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let words = grid.blocked_words();
        let bit = |i: usize| (words[i >> 6] >> (i & 63)) & 1 == 1;
        let rows = Lines::build(h, w, |y, x| bit(y * w + x));
        let cols = Lines::build(w, h, |x, y| bit(y * w + x));
        Ok(JpsBlockMap { grid: grid.clone(), rows, cols })
    }

    /// The grid this map was built from.
    #[must_use]
    pub fn grid(&self) -> &Grid2 {
        &self.grid
    }

    /// Bytes of heap memory held (both bit layouts and the grid copy).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.rows.heap_bytes() + self.cols.heap_bytes() + self.grid.heap_bytes()
    }
}

impl JpsBlockMap {
    /// The straight jump from `(x, y)` in the axis direction `(dx, dy)`: the first jump
    /// point, or `goal` when it lies on the ray before it; `None` at an obstacle. Shared
    /// with the pruned search ([`crate::jps2()`]).
    #[inline(always)]
    pub(crate) fn straight(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        let (lines, l, p, g, dir) = if dy == 0 {
            (&self.rows, y, x, (goal.1 == y).then_some(goal.0), dx)
        } else {
            (&self.cols, x, y, (goal.0 == x).then_some(goal.1), dy)
        };
        let c = if dir > 0 { lines.scan_forward(l, p, g)? } else { lines.scan_backward(l, p, g)? };
        Some(if dy == 0 { (c, y) } else { (x, c) })
    }
}

impl JpsBlockMap {
    /// Whether every cell strictly after `(x, y)` up to `to` (inclusive) along the row or
    /// column they share is free (`to` differs from `(x, y)` in one coordinate only).
    #[inline]
    pub(crate) fn line_free(&self, x: i32, y: i32, to: (i32, i32)) -> bool {
        if to.1 == y {
            let (a, b) = if x < to.0 { (x + 1, to.0) } else { (to.0, x - 1) };
            self.rows.all_free(y, a, b)
        } else {
            let (a, b) = if y < to.1 { (y + 1, to.1) } else { (to.1, y - 1) };
            self.cols.all_free(x, a, b)
        }
    }
}

struct BlockJumper<'a> {
    map: &'a JpsBlockMap,
    occ: Occupancy<'a>,
}

impl Jumper for BlockJumper<'_> {
    fn grid(&self) -> &Grid2 {
        &self.map.grid
    }

    #[inline]
    fn jump(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        jump_with(&self.occ, x, y, dx, dy, goal, |x, y, dx, dy| self.map.straight(x, y, dx, dy, goal))
    }
}

/// Block-based Jump Point Search (Harabor and Grastien 2014): [`crate::jps()`] with every
/// straight jump done by bit-parallel scans of 64 cells per step (over the rows and a
/// transposed copy of the grid, prepared in a [`JpsBlockMap`]).
///
/// Same contract and results as [`crate::jps()`]: an optimal 8-connected path without corner
/// cutting, [`Path::nodes`] every cell of it (row-major indices), [`Path::cost`] its exact
/// length, [`SearchStats::expanded`] the jump points expanded. Expands the same jump points
/// as [`crate::jps()`]; only the scanning is faster.
///
/// # Complexity
/// As [`crate::jps()`], with straight scans costing O(length / 63) word operations.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked. No path is
/// `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{jps, jps_block, JpsBlockMap, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// ..........
/// ..######..
/// ..........
/// ").unwrap();
/// let map = JpsBlockMap::new(&grid).unwrap();
/// let mut state = SearchState::new();
/// let (s, t) = (Cell2::new(0, 2), Cell2::new(9, 0));
/// let (block, stats) = jps_block(&map, s, t, &mut state, &mut NoTrace).unwrap();
/// let (plain, plain_stats) = jps(&grid, s, t, &mut state, &mut NoTrace).unwrap();
/// let block = block.unwrap();
/// assert!((block.cost - (9.0 + 2f64.sqrt())).abs() < 1e-9);
/// assert_eq!(block, plain.unwrap());
/// assert_eq!(stats.expanded, plain_stats.expanded);
/// ```
pub fn jps_block<T: Trace>(
    map: &JpsBlockMap,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<Path>, SearchStats), SearchError> {
    let grid = &map.grid;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    let jumper = BlockJumper { map, occ: Occupancy::new(grid) };
    Ok(search(&jumper, start, goal, state, trace))
}
