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
use crate::jps2::JumpPoints;
use crate::{NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2};

/// Padded bit lines: the rows of a grid, or its columns, one bit per cell (1 = blocked),
/// read as unaligned little-endian 64-bit words at any byte.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Lines {
    bytes: Vec<u8>,
    /// Bytes per line ([`PAD_BEFORE`] pad bytes, the data bytes, [`PAD_AFTER`] pad bytes).
    stride: usize,
}

/// Blocked bytes before a line's data: position `p` is bit `p + 64` of its line.
const PAD_BEFORE: usize = 8;
/// Blocked bytes after a line's data: a forward window that can still stop inside the data
/// (or at its first pad bit) starts at most 7 bytes before that bit's byte and reads 8.
const PAD_AFTER: usize = 16;

impl Lines {
    /// `n_lines` lines of `len` positions; `blocked(line, pos)` gives the occupancy.
    fn build(n_lines: usize, len: usize, mut blocked: impl FnMut(usize, usize) -> bool) -> Lines {
        let data = len.div_ceil(8);
        let stride = PAD_BEFORE + data + PAD_AFTER;
        // Pad lines above and below.
        let mut bytes = vec![u8::MAX; (n_lines + 2) * stride];
        for l in 0..n_lines {
            let base = (l + 1) * stride + PAD_BEFORE;
            for k in 0..data {
                let mut byte = 0u8;
                for bit in 0..8 {
                    let pos = k * 8 + bit;
                    if len <= pos || blocked(l, pos) {
                        byte |= 1 << bit;
                    }
                }
                bytes[base + k] = byte;
            }
        }
        Lines { bytes, stride }
    }

    /// The bit index of position `p` of line `l` in `bytes` (`−1 ≤ l ≤ n_lines`, `−64 ≤ p`).
    #[inline(always)]
    fn bit_of(&self, l: i32, p: i32) -> usize {
        (l + 1) as usize * self.stride * 8 + (p + 64) as usize
    }

    /// The 64 bits at byte `b` (bit `i` is bit `8 b + i`).
    #[inline(always)]
    fn word_at(&self, b: usize) -> u64 {
        let mut w = [0u8; 8];
        w.copy_from_slice(&self.bytes[b..b + 8]);
        u64::from_le_bytes(w)
    }

    /// Whether position `p` of line `l` is blocked (`−1 ≤ l ≤ n_lines`, `−64 ≤ p` up to the
    /// pad after the data).
    #[inline(always)]
    fn blocked(&self, l: i32, p: i32) -> bool {
        self.blocked_at(self.bit_of(l, p))
    }

    /// Whether the cell at bit `q` ([`Lines::bit_of`]) is blocked.
    #[inline(always)]
    fn blocked_at(&self, q: usize) -> bool {
        (self.bytes[q >> 3] >> (q & 7)) & 1 == 1
    }

    /// Scans line `l` from position `p` toward larger positions: the first jump point, or
    /// `goal` (a position on this line) if it comes first; `None` at an obstacle.
    ///
    /// Windows of 64 bits start at byte boundaries and advance by 7 bytes, so each keeps the
    /// last byte of the previous one: the cells behind the first new bit are present.
    #[inline(always)]
    fn scan_forward(&self, l: i32, p: i32, goal: Option<i32>) -> Option<i32> {
        self.scan_forward_at(self.bit_of(l, p), p, goal)
    }

    /// [`Lines::scan_forward`] from position `p` at bit `q` ([`Lines::bit_of`]).
    #[inline(always)]
    fn scan_forward_at(&self, q: usize, p: i32, goal: Option<i32>) -> Option<i32> {
        let stride = self.stride;
        let mut b = q >> 3;
        // The first window: bits up to p (bit q & 7) are not candidates.
        let mut keep = u64::MAX << ((q & 7) + 1);
        loop {
            let (u, m, d) = (self.word_at(b - stride), self.word_at(b), self.word_at(b + stride));
            let stop = (((u << 1) & !u) | ((d << 1) & !d) | m) & keep;
            if stop != 0 {
                let i = stop.trailing_zeros();
                let c = p + (b * 8 + i as usize - q) as i32;
                if let Some(g) = goal
                    && p < g
                    && g <= c
                {
                    return Some(g);
                }
                return if (m >> i) & 1 == 1 { None } else { Some(c) };
            }
            b += 7;
            keep = u64::MAX << 8;
        }
    }

    /// As [`Lines::scan_forward`], toward smaller positions (windows end at p's byte and
    /// move back by 7 bytes).
    #[inline(always)]
    fn scan_backward(&self, l: i32, p: i32, goal: Option<i32>) -> Option<i32> {
        self.scan_backward_at(self.bit_of(l, p), p, goal)
    }

    /// [`Lines::scan_backward`] from position `p` at bit `q` ([`Lines::bit_of`]).
    #[inline(always)]
    fn scan_backward_at(&self, q: usize, p: i32, goal: Option<i32>) -> Option<i32> {
        let stride = self.stride;
        let mut b = (q >> 3) - 7;
        // The first window: bits from p (bit 56 + q & 7) on are not candidates.
        let mut keep = (1u64 << (56 + (q & 7))) - 1;
        loop {
            let (u, m, d) = (self.word_at(b - stride), self.word_at(b), self.word_at(b + stride));
            let stop = (((u >> 1) & !u) | ((d >> 1) & !d) | m) & keep;
            if stop != 0 {
                let i = 63 - stop.leading_zeros();
                let c = p - (q - (b * 8 + i as usize)) as i32;
                if let Some(g) = goal
                    && c <= g
                    && g < p
                {
                    return Some(g);
                }
                return if (m >> i) & 1 == 1 { None } else { Some(c) };
            }
            b -= 7;
            keep = (1u64 << 56) - 1;
        }
    }

    /// Whether positions `a ..= b` of line `l` are all free (`0 ≤ a ≤ b` < the line's length).
    #[inline]
    fn all_free(&self, l: i32, a: i32, b: i32) -> bool {
        let mut p0 = a;
        while p0 <= b {
            let q = self.bit_of(l, p0);
            let n = (b - p0 + 1).min(56);
            let bits = self.word_at(q >> 3) >> (q & 7);
            if bits & ((1u64 << n) - 1) != 0 {
                return false;
            }
            p0 += 56;
        }
        true
    }

    fn heap_bytes(&self) -> usize {
        self.bytes.len()
    }
}

/// The preprocessed grid of block JPS: the occupancy bits row by row and column by column,
/// padded so that 64-cell scans need no bounds checks.
///
/// Building it is O(cells) (a bit transpose); memory is 2 bits per cell, plus 24 pad bytes
/// per line and one pad line at each end of both directions (so scans need no bounds tests),
/// plus a copy of the grid. Build it once per map and reuse it for every query.
///
/// ```
/// use pp_graph_search::JpsBlockMap;
/// use pp_grid::Grid2;
/// let map = JpsBlockMap::new(&Grid2::new(100, 50).unwrap()).unwrap();
/// assert_eq!(map.grid().width(), 100);
/// // 52 row lines of 8 + 13 + 16 bytes, 102 column lines of 8 + 7 + 16 bytes.
/// assert_eq!(map.heap_bytes() - map.grid().heap_bytes(), 52 * 37 + 102 * 31);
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
    /// point, or `goal` when it lies on the ray before it; `None` at an obstacle.
    #[inline(always)]
    pub(crate) fn straight(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        self.straight_to(x, y, dx, dy, Some(goal))
    }

    /// [`JpsBlockMap::straight`] with the goal optional: without one the scan stops only
    /// at jump points and obstacles (the pruned search, [`crate::jps2()`], finds the goal
    /// by its own test).
    #[inline(always)]
    pub(crate) fn straight_to(&self, x: i32, y: i32, dx: i32, dy: i32, goal: Option<(i32, i32)>) -> Option<(i32, i32)> {
        let (lines, l, p, g, dir) = if dy == 0 {
            (&self.rows, y, x, goal.and_then(|g| (g.1 == y).then_some(g.0)), dx)
        } else {
            (&self.cols, x, y, goal.and_then(|g| (g.0 == x).then_some(g.1)), dy)
        };
        let c = if dir > 0 { lines.scan_forward(l, p, g)? } else { lines.scan_backward(l, p, g)? };
        Some(if dy == 0 { (c, y) } else { (x, c) })
    }

    /// Whether `(x, y)` is free, for `−1 ≤ x ≤ width` and `−1 ≤ y ≤ height` (the pad
    /// around the grid reads blocked, so callers need no bounds tests).
    #[inline(always)]
    pub(crate) fn free(&self, x: i32, y: i32) -> bool {
        !self.rows.blocked(y, x)
    }

    /// Walks the diagonal `(DX, DY)` from the free cell `(x, y)` while the step is legal (no
    /// corner cutting) and calls `found` with the jump point of every straight scan, along
    /// `(DX, 0)` and `(0, DY)`, from each diagonal cell reached. The cell's bit in the rows
    /// and in the columns moves by a fixed step per diagonal step, so the occupancy tests
    /// and the scans start from it without recomputing an index.
    #[inline(always)]
    pub(crate) fn diagonal_scans<const DX: i32, const DY: i32>(
        &self,
        mut x: i32,
        mut y: i32,
        found: &mut impl JumpPoints,
    ) {
        let (rows, cols) = (&self.rows, &self.cols);
        let (row_bits, col_bits) = ((rows.stride * 8) as isize, (cols.stride * 8) as isize);
        let (side_r, step_r) = (DY as isize * row_bits, DY as isize * row_bits + DX as isize);
        let step_c = DX as isize * col_bits + DY as isize;
        let (mut qr, mut qc) = (rows.bit_of(y, x), cols.bit_of(x, y));
        loop {
            let ahead = qr.wrapping_add_signed(DX as isize);
            if rows.blocked_at(ahead)
                || rows.blocked_at(qr.wrapping_add_signed(side_r))
                || rows.blocked_at(qr.wrapping_add_signed(step_r))
            {
                return;
            }
            (x, y) = (x + DX, y + DY);
            qr = qr.wrapping_add_signed(step_r);
            qc = qc.wrapping_add_signed(step_c);
            let along_x = if 0 < DX { rows.scan_forward_at(qr, x, None) } else { rows.scan_backward_at(qr, x, None) };
            if let Some(c) = along_x {
                found.found(c, y);
            }
            let along_y = if 0 < DY { cols.scan_forward_at(qc, y, None) } else { cols.scan_backward_at(qc, y, None) };
            if let Some(c) = along_y {
                found.found(x, c);
            }
        }
    }

    /// Whether the diagonal step from the free cell `(x, y)` by `(dx, dy)` is legal (target
    /// and both orthogonal neighbours free), on the padded rows.
    #[inline(always)]
    pub(crate) fn diagonal_ok(&self, x: i32, y: i32, dx: i32, dy: i32) -> bool {
        self.free(x + dx, y) && self.free(x, y + dy) && self.free(x + dx, y + dy)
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
/// cutting, [`NodePath::nodes`] every cell of it (row-major indices), [`NodePath::cost`] its exact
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
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let grid = &map.grid;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    let jumper = BlockJumper { map, occ: Occupancy::new(grid) };
    Ok(search(&jumper, start, goal, state, trace))
}
