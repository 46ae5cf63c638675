//! The engine of [`super::GridDStarLite`] and [`super::GridLpaStar`]: LPA*'s and D* Lite's
//! repair loop (the generic [`super::LpaStar`] / [`super::DStarLite`] with the same two
//! departures from the papers) specialised to 2D grids, one code for both directions.
//!
//! ```text
//! map     one byte per cell of a copy with a blocked border (0 = blocked, else the cost
//!         multiplier) and one byte per cell naming its free neighbours; a table turns that
//!         byte into the legal moves (R, L, D, U, DR, DL, UR, UL: pp-grid's order), so no
//!         bounds checks and no per-neighbour corner tests. Kept in sync by update_cells.
//!         Built word-wide: the byte map from the occupancy words, 64 cells per word and 8
//!         bytes per store; the free-neighbour bytes in vectorised loops over whole rows
//!         (about 7 instructions per cell, against about 90 for per-cell loops)
//! costs   exact integers in fixed point: orthogonal S = 2^k, diagonal D = round(√2 · 2^k),
//!         times the entered cell's multiplier; k ≤ 32 such that every finite g < 2⁶⁰
//!         (forward < 2⁵⁸, to fit the first search's words)
//! h       octile (Manhattan for 4-connected) in the same fixed point, unscaled (costs may
//!         change, every multiplier is ≥ 1): consistent and symmetric, exactly
//! state   20 bytes per cell (forward 28): !g and !rhs (16: a fresh cell is zeroed memory, so a new
//!         engine's state is mapped lazily as the search touches it), the node's queue
//!         stamp (4, zeroed too); forward also a word (8, zeroed) for the first search
//! queue   a bucket window over quantised k1 (1/64 of a step) in front of a radix heap on k1,
//!         with lazy deletion (`lazy_radix`): a key change is one push, stale entries are
//!         dropped when met.
//!         It holds the under- and overconsistent nodes of the generic planners' two
//!         queues, merged into one order that pops what they pop:
//!           (k1, kind, k2', node) ascending, kind 0 = under (k2' = g), 1 = over
//!           (k2' = 2⁶² − 1 − rhs: larger rhs first)
//! first   the first search is an A* on Dial's bucket queue (the grid fast path's), ties
//!         toward larger g, then smaller cell index: the generic first search's order; its
//!         open nodes are queued only when the search is next repaired (LPA*: with the
//!         nodes update_cells changed meanwhile, whose keys need no km), so LPA* restarted
//!         at the robot's cell never queues them. LPA*'s runs on one word per cell (state,
//!         g and arrival move) with the grid fast path's pruned relaxations, at its cost
//!         per expansion; its values move to g and rhs (`materialize`) only when the
//!         search is next repaired or changed, and its path is read off the words
//! km      D* Lite's key modifier in the same fixed point; past 2⁶¹ every queued key is
//!         recomputed with km = 0 (exact keys instead of lower bounds: the same expansions)
//! ```
//!
//! Direction: backward (D* Lite) the root (rhs = 0) is the goal and the target (where the
//! loop stops, what h is measured from) the start; `rhs(s)` is the least `c(s → t) + g(t)`.
//! Forward (LPA*) the root is the start and the target the goal; `rhs(s)` is the least
//! `g(p) + c(p → s)`. A step costs its length times the multiplier of the cell it enters,
//! and step legality is symmetric, so both directions read the same legal moves.
//!
//! In exact arithmetic the generic planners' rounding rules (`KEY_TOLERANCE`, keys rounded
//! to 2⁻⁴⁰) never fire, so on 4-connected grids, where the generic planners' `f64` sums
//! are exact integers too, the two expand exactly the same nodes (the tests check it). On
//! 8-connected grids sums of √2 in another order may differ in the last bit in `f64`, which
//! breaks some `k1`/`k2` ties differently there: the expansions may differ by such ties,
//! the path costs agree.

use super::lazy_radix::{Entry, LazyRadix, MAX_SHIFT};
use super::{CellChange, DynamicError, IncrementalTotals};
use crate::bucket_queue::BucketQueue;
use crate::{NodePath, SearchError, SearchStats};
use pp_grid::{Cell2, Connectivity2, Grid2, GridError, Movement2};

/// An infinite (unknown or unreachable) g or rhs.
const INF: u64 = u64::MAX;
/// The kind bit of an overconsistent node's `k2`.
const OVER: u64 = 1 << 62;
/// Every finite g (and h) is below `2^G_BITS`.
const G_BITS: u32 = 60;
/// When `km` passes this, every queued key is recomputed with `km = 0`.
pub(crate) const KM_LIMIT: u64 = 1 << 61;
/// Quanta in the repair queue's window (see [`Engine::queue_shift`]): 16 orthogonal steps
/// of 64 quanta at unit cost (4096 quanta covering 16 rises: 0.4–0.9% more instructions
/// in `compute_path` on street and wc3maps512; quanta of 1/256 or 1/1024 of a step: no
/// fewer, the levels are mostly exact ties of k1).
const QUEUE_RING: usize = 1024;
/// The repair queue's window covers this many of the largest rises of a pushed key.
const QUEUE_SPANS: u64 = 4;

/// LPA*'s first search keeps a cell's state in one word (`Engine::words`), as the grid fast
/// path does (`GridSearchState`), with a generation folded into the stored value, so a
/// discarded search is forgotten in O(1): each search has a top `T` (`Engine::word_top`)
/// and stores `(T − g) << W_SHIFT | m` for a cell open at g reached by move m (m = 8 for the
/// root), closed: that word `| W_CLOSED`. A search's tops lie more than any of its g
/// (`span`: n cells times the longest step) above the last search's, so every word of an
/// earlier search (or never written, 0) is below `Engine::word_floor` and every word of
/// this one at or above it; when the next top would not fit in 59 bits, the words are
/// cleared and the tops start again. A successor's word at g improves on the stored one
/// exactly when the stored word is below it: one load and one comparison (a closed cell's
/// g is exact, at most any later offer: the heuristic is consistent, exactly, so an equal
/// offer leaves it, by the closed bit, and no offer is below it).
const W_CLOSED: u64 = 1 << 4;
/// The stored value's shift (below it the closed bit and the move).
const W_SHIFT: u32 = 5;
/// The largest top: the stored value's 59 bits.
const W_TOP_MAX: u64 = (1 << (64 - W_SHIFT)) - 1;
/// Every finite g is below `2^W_G_BITS` forward (the scale is chosen so): a search's
/// `span` is below 2⁵⁸, so at least two searches fit between clears.
const W_G_BITS: u32 = 58;
/// The root's arrival move in its word: none.
const W_ROOT: u64 = 8;

/// Moves by bit, pp-grid's neighbour order: right, left, down, up, down-right, down-left,
/// up-right, up-left.
const MOVE_DX: [isize; 8] = [1, -1, 0, 0, 1, -1, 1, -1];
const MOVE_DY: [isize; 8] = [0, 0, 1, -1, 1, 1, -1, -1];

/// A cell's search values, decoded (see [`Engine::node`]).
#[derive(Debug, Clone, Copy)]
struct Node {
    g: u64,
    rhs: u64,
}

/// A cell's search values as stored: `[!g, !rhs]` (16 bytes, what the lookahead reads of a
/// neighbour in one place), so a fresh cell (both ∞) is zeroed memory and a new engine's
/// state is mapped lazily, page by page, as the search touches it.
const FRESH: [u64; 2] = [0, 0];

/// LPA* (`FORWARD`) or D* Lite (backward) on a prepared 2D grid.
#[derive(Debug, Clone)]
pub(crate) struct Engine<const FORWARD: bool> {
    grid: Grid2,
    movement: Movement2,
    /// Padded row length: `width + 2`.
    stride: usize,
    /// Per padded cell: 0 = blocked (and the border), else the cost multiplier.
    cells: Vec<u8>,
    /// Per padded cell: its free neighbours as move bits; 0 for a blocked cell.
    free: Vec<u8>,
    /// Legal moves from a free cell by its free-neighbour bits.
    legal: [u8; 256],
    /// Padded index offset of each move.
    offset: [isize; 8],
    /// Fixed-point length of each move.
    len: [u64; 8],
    orth: u64,
    diag: u64,
    eight: bool,
    max_cost: u64,
    /// `⌈2⁶⁴ / stride⌉`: row of a padded index by a multiply.
    row_magic: u64,
    /// `[!g, !rhs]` per padded cell (see [`FRESH`]).
    nodes: Vec<[u64; 2]>,
    /// The queued nodes with their keys.
    heap: LazyRadix,
    /// The most queued nodes since the last `compute_path` began.
    max_queued: usize,
    /// Capacity for the next path: the last path's length and some.
    path_hint: usize,
    /// The forward path reads' step costs, goal first (see [`Engine::read_cost`]).
    read_steps: Vec<f64>,
    /// The first search's open nodes are still to be queued (see `hand_over`).
    pending: bool,
    /// The node with rhs = 0: the goal backward, the start forward.
    pub(crate) root: usize,
    /// Where the loop stops and h is measured from: the start backward, the goal forward.
    pub(crate) target: usize,
    target_xy: (usize, usize),
    /// The target when km was last brought up to date.
    last: usize,
    km: u64,
    pub(crate) km_limit: u64,
    searched: bool,
    totals: IncrementalTotals,
    generated: usize,
    first: BucketQueue,
    /// Scratch of update_cells: probed nodes, their old out-edge costs, changed edges.
    probe: Vec<usize>,
    before: Vec<[u64; 8]>,
    edges: Vec<(usize, usize, u64, u64)>,
    /// Nodes generated by the first search (handed over to the queue after it), and
    /// (forward only) every node whose g or rhs may be finite, flagged in `marked`.
    open_list: Vec<usize>,
    touched: Vec<usize>,
    marked: Vec<bool>,
    /// Forward only: LPA*'s first search's state, one word per padded cell (see
    /// `W_CLOSED`); a word is the last search's when at least `word_floor`, else unseen.
    words: Vec<u64>,
    /// The last first search's top and its words' least value (see `W_CLOSED`).
    word_top: u64,
    word_floor: u64,
    /// The last first search's state is in `words` only, not yet in `nodes` (forward).
    compact: bool,
    /// Backward only: the last path read, kept for the next (see [`KeptPath`]).
    kept: KeptPath,
    /// Scratch of the path reads: the cells read afresh with their moves.
    fresh: Vec<(usize, usize)>,
}

/// D* Lite's last path, kept so that the next read copies what cannot have changed. A
/// cell's step on a path read is a function of its out-edges and its neighbours' g alone
/// (the least lookahead value, ties toward the root: the root stays), so a kept cell none
/// of whose 3 × 3 block changed its g or its out-edges since the last read (`dirty`) takes
/// the same step: from the root up to the first kept cell whose block changed, the kept
/// path is still the path, and a read from the robot's cell stops at the first such cell it
/// meets. Stored from the root: an entry's index is its steps to the root, which a read
/// through it keeps.
#[derive(Debug, Clone, Default)]
struct KeptPath {
    /// Padded cells from the root (the root first); empty when none is kept.
    cells: Vec<usize>,
    /// Their grid indices.
    index: Vec<usize>,
    /// Per entry: the multipliers of the cells entered on its way to the root, summed over
    /// the orthogonal steps and over the diagonal ones (the cost, exactly).
    sums: Vec<(u64, u64)>,
    /// Per padded cell: its entry's index, when `cells[at[p]] == p` (stale otherwise).
    at: Vec<u32>,
    /// Per padded cell: 1 when its g or its out-edges changed since the last read.
    dirty: Vec<u8>,
    /// The cells flagged in `dirty`.
    dirtied: Vec<usize>,
}

impl KeptPath {
    /// Clears the change flags.
    fn clear_flags(&mut self) {
        for &u in &self.dirtied {
            self.dirty[u] = 0;
        }
        self.dirtied.clear();
    }

    /// Drops the path (the flags stay).
    fn clear(&mut self) {
        self.cells.clear();
        self.index.clear();
        self.sums.clear();
    }
}

impl<const FORWARD: bool> Engine<FORWARD> {
    /// An engine on `grid`; `root` and `target` are checked free (`root_what`,
    /// `target_what` name them in errors).
    pub(crate) fn new(
        grid: Grid2,
        movement: Movement2,
        (root, root_what): (Cell2, &'static str),
        (target, target_what): (Cell2, &'static str),
    ) -> Result<Self, DynamicError> {
        let (width, height) = (grid.width() as usize, grid.height() as usize);
        let stride = width + 2;
        let n = stride * (height + 2);
        if crate::state::MAX_NODES < n {
            return Err(SearchError::TooManyNodes { n_nodes: n, limit: crate::state::MAX_NODES }.into());
        }
        let mut cells = vec![0u8; n];
        fill_cells(&grid, &mut cells);
        // Largest finite g: fewer than n steps, each below 2 · 255 · S; forward it must fit
        // the first search's words.
        let bound = 2 * n as u128 * 255;
        let bits = 128 - bound.leading_zeros();
        let k = 32.min(if FORWARD { W_G_BITS } else { G_BITS } - bits);
        let orth = 1u64 << k;
        let diag = (std::f64::consts::SQRT_2 * orth as f64).round() as u64;
        let offset: [isize; 8] = std::array::from_fn(|m| MOVE_DY[m] * stride as isize + MOVE_DX[m]);
        let len: [u64; 8] = std::array::from_fn(|m| if m < 4 { orth } else { diag });
        let eight = movement.connectivity == Connectivity2::Eight;
        let legal = std::array::from_fn(|mask| legal_moves(movement, mask as u8));
        let max_cost = if grid.has_costs() { u64::from(cells.iter().copied().max().unwrap_or(1).max(1)) } else { 1 };
        let mut free = vec![0; n];
        fill_free(&cells, width, height, &mut free);
        let mut e = Engine {
            grid,
            movement,
            stride,
            cells,
            free,
            legal,
            offset,
            len,
            orth,
            diag,
            eight,
            max_cost,
            row_magic: u64::MAX / stride as u64 + 1,
            nodes: vec![FRESH; n],
            heap: LazyRadix::new(n),
            max_queued: 0,
            path_hint: 64,
            read_steps: Vec::new(),
            pending: false,
            root: 0,
            target: 0,
            target_xy: (0, 0),
            last: 0,
            km: 0,
            km_limit: KM_LIMIT,
            searched: false,
            totals: IncrementalTotals::default(),
            generated: 0,
            first: BucketQueue::default(),
            probe: Vec::new(),
            before: Vec::new(),
            edges: Vec::new(),
            open_list: Vec::new(),
            touched: Vec::new(),
            marked: if FORWARD { vec![false; n] } else { Vec::new() },
            words: if FORWARD { vec![0; n] } else { Vec::new() },
            word_top: 0,
            word_floor: 0,
            compact: false,
            kept: if FORWARD {
                KeptPath::default()
            } else {
                KeptPath { at: vec![0; n], dirty: vec![0; n], ..KeptPath::default() }
            },
            fresh: Vec::new(),
        };
        // The start is checked first, as the generic planners do.
        if FORWARD {
            e.root = e.free_node(root_what, root)?;
            e.target = e.free_node(target_what, target)?;
        } else {
            e.target = e.free_node(target_what, target)?;
            e.root = e.free_node(root_what, root)?;
        }
        e.target_xy = e.xy(e.target);
        e.last = e.target;
        e.reset();
        Ok(e)
    }

    /// The engine [`Engine::new`] would make on `grid` (the same size) with the same
    /// movement, reusing this one's memory: the cells that differ from the engine's grid
    /// (found a word of 64 cells at a time, or cell by cell when either grid has costs) are
    /// rewritten with the neighbour bytes around them, and the search is forgotten from
    /// the cells it touched (LPA*) or by clearing the state (D* Lite, whose state has no
    /// list of touched cells). The same checks and errors as `new` (nothing changes on an
    /// error), and a grid of another size is a [`DynamicError::SizeMismatch`].
    pub(crate) fn renew(
        &mut self,
        grid: &Grid2,
        (root, root_what): (Cell2, &'static str),
        (target, target_what): (Cell2, &'static str),
    ) -> Result<(), DynamicError> {
        let dims = |g: &Grid2| vec![u64::from(g.width()), u64::from(g.height())];
        if dims(grid) != dims(&self.grid) {
            return Err(DynamicError::SizeMismatch { first: dims(&self.grid), second: dims(grid) });
        }
        // The start is checked first, as `new` does.
        let check = |(c, what): (Cell2, &'static str)| grid.check_free(what, i64::from(c.x), i64::from(c.y));
        if FORWARD {
            check((root, root_what))?;
            check((target, target_what))?;
        } else {
            check((target, target_what))?;
            check((root, root_what))?;
        }
        let mut changed = std::mem::take(&mut self.probe);
        changed.clear();
        if grid.has_costs() || self.grid.has_costs() {
            for i in 0..grid.n_cells() {
                let state = |g: &Grid2| (g.is_blocked_index(i), g.cost_index(i));
                if state(grid) != state(&self.grid) {
                    changed.push(i);
                }
            }
        } else {
            for (w, (a, b)) in self.grid.blocked_words().iter().zip(grid.blocked_words()).enumerate() {
                let mut x = a ^ b;
                while x != 0 {
                    changed.push(w * 64 + x.trailing_zeros() as usize);
                    x &= x - 1;
                }
            }
        }
        self.grid.clone_from(grid);
        let width = self.stride - 2;
        let pad = |i: usize| (i / width + 1) * self.stride + i % width + 1;
        for &i in &changed {
            self.cells[pad(i)] = if grid.is_blocked_index(i) { 0 } else { grid.cost_index(i) };
        }
        for &i in &changed {
            let p = pad(i);
            for q in [p - self.stride - 1, p - 1, p + self.stride - 1] {
                for q in q..q + 3 {
                    self.free[q] = self.free_bits(q);
                }
            }
        }
        self.probe = changed;
        self.max_cost =
            if grid.has_costs() { u64::from(self.cells.iter().copied().max().unwrap_or(1).max(1)) } else { 1 };
        // Forget the search: LPA*'s touched cells (the root's among them), D* Lite's all.
        if FORWARD {
            self.nodes[self.root] = FRESH;
            self.mark(self.root);
        } else {
            self.nodes.fill(FRESH);
        }
        self.root = self.padded(root_what, root)?;
        self.target = self.padded(target_what, target)?;
        self.target_xy = self.xy(self.target);
        self.km_limit = KM_LIMIT;
        self.totals = IncrementalTotals::default();
        self.path_hint = 64;
        self.max_queued = 0;
        self.generated = 0;
        self.reset();
        Ok(())
    }

    /// The grid with every reported change applied.
    pub(crate) fn grid(&self) -> &Grid2 {
        &self.grid
    }

    pub(crate) fn movement(&self) -> Movement2 {
        self.movement
    }

    pub(crate) fn totals(&self) -> IncrementalTotals {
        self.totals
    }

    pub(crate) fn cell_of(&self, p: usize) -> Cell2 {
        let (x, y) = self.xy(p);
        Cell2::new(x as u32 - 1, y as u32 - 1)
    }

    /// Padded index of an in-bounds free cell, or the error naming it.
    pub(crate) fn free_node(&self, what: &'static str, c: Cell2) -> Result<usize, DynamicError> {
        let p = self.padded(what, c)?;
        if self.cells[p] == 0 {
            return Err(GridError::Blocked { what, cell: vec![i64::from(c.x), i64::from(c.y)] }.into());
        }
        Ok(p)
    }

    fn padded(&self, what: &'static str, c: Cell2) -> Result<usize, DynamicError> {
        if self.grid.width() <= c.x || self.grid.height() <= c.y {
            return Err(GridError::OutOfBounds {
                what,
                cell: vec![i64::from(c.x), i64::from(c.y)],
                dims: vec![u64::from(self.grid.width()), u64::from(self.grid.height())],
            }
            .into());
        }
        Ok((c.y as usize + 1) * self.stride + c.x as usize + 1)
    }

    #[inline(always)]
    fn xy(&self, p: usize) -> (usize, usize) {
        let y = ((u128::from(self.row_magic) * p as u128) >> 64) as usize;
        (p - y * self.stride, y)
    }

    /// The grid's row-major index of a padded index.
    #[inline]
    fn grid_index(&self, p: usize) -> usize {
        let (x, y) = self.xy(p);
        (y - 1) * (self.stride - 2) + (x - 1)
    }

    /// The free-neighbour bits of a padded cell (0 when it is blocked).
    fn free_bits(&self, p: usize) -> u8 {
        if self.cells[p] == 0 {
            return 0;
        }
        let mut bits = 0u8;
        for m in 0..8 {
            bits |= u8::from(self.cells[p.wrapping_add_signed(self.offset[m])] != 0) << m;
        }
        bits
    }

    /// The legal moves out of (and, symmetric, into) cell `p`.
    #[inline(always)]
    fn moves(&self, p: usize) -> u32 {
        u32::from(self.legal[usize::from(self.free[p])])
    }

    /// h between the target and `p`.
    #[inline(always)]
    fn h(&self, p: usize) -> u64 {
        let (x, y) = self.xy(p);
        self.h_xy(x, y)
    }

    /// h between the target and the padded cell `(x, y)`.
    #[inline(always)]
    fn h_xy(&self, x: usize, y: usize) -> u64 {
        let (dx, dy) = (x.abs_diff(self.target_xy.0) as u64, y.abs_diff(self.target_xy.1) as u64);
        if self.eight { dx.abs_diff(dy) * self.orth + dx.min(dy) * self.diag } else { (dx + dy) * self.orth }
    }

    /// h between two cells.
    fn h_between(&self, a: usize, b: usize) -> u64 {
        let ((ax, ay), (bx, by)) = (self.xy(a), self.xy(b));
        let (dx, dy) = (ax.abs_diff(bx) as u64, ay.abs_diff(by) as u64);
        if self.eight { dx.abs_diff(dy) * self.orth + dx.min(dy) * self.diag } else { (dx + dy) * self.orth }
    }

    /// The cost of the edge between `s` and its neighbour `t = s + offset[m]` that `s`'s
    /// lookahead uses: `c(s → t)` backward, `c(t → s)` forward (the entered cell's multiplier).
    #[inline(always)]
    fn look_cost(&self, s: usize, t: usize, m: usize) -> u64 {
        let head = if FORWARD { s } else { t };
        self.step(head, m)
    }

    /// The fixed-point cost of move `m` entering `head`. Every free cell's multiplier is 1
    /// while `max_cost` is (it only grows), and a legal move enters a free cell: then the
    /// length alone, without loading the entered cell.
    #[inline(always)]
    fn step(&self, head: usize, m: usize) -> u64 {
        if self.max_cost == 1 { self.len[m] } else { self.len[m] * u64::from(self.cells[head]) }
    }

    /// `rhs` from scratch: the least lookahead cost + g over the neighbours, and the
    /// neighbour (first listed on ties).
    #[inline]
    fn best(&self, s: usize) -> (usize, u64) {
        let (m, v) = self.best_move(s);
        if v == INF { (usize::MAX, INF) } else { (s.wrapping_add_signed(self.offset[m]), v) }
    }

    /// [`Engine::best`] as the move to the neighbour (8 when none is finite).
    #[inline]
    fn best_move(&self, s: usize) -> (usize, u64) {
        let mut best = (8, INF);
        let mut moves = self.moves(s);
        while moves != 0 {
            let m = moves.trailing_zeros() as usize;
            moves &= moves - 1;
            let t = s.wrapping_add_signed(self.offset[m]);
            let v = self.look_cost(s, t, m).saturating_add(self.g(t));
            if v < best.1 {
                best = (m, v);
            }
        }
        best
    }

    /// [`Engine::best_move`] for the path reads, branch-free: the least lookahead value
    /// out of the free cell `s` and every move that reaches it, as bits (none when the least
    /// is ∞). The eight neighbours' g are loaded from the 3 × 3 block around `s` (three
    /// fixed-size rows, no bounds check per move) and every move is scored whether legal or
    /// not (an illegal one as ∞): about half the instructions of the loop over the legal
    /// moves, whose branches and checks cost about 20 instructions a move.
    #[inline(always)]
    fn least_moves_around(&self, s: usize) -> (u64, u32) {
        let st = self.stride;
        let row = |a: usize| -> &[[u64; 2]; 3] { self.nodes[a..a + 3].try_into().expect("3 cells") };
        let (up, mid, down) = (row(s - st - 1), row(s - 1), row(s + st - 1));
        // By move: R, L, D, U, DR, DL, UR, UL (`MOVE_DX`, `MOVE_DY`).
        let g = [mid[2], mid[0], down[1], up[1], down[2], down[0], up[2], up[0]].map(|n| !n[0]);
        let legal = self.moves(s);
        let mut v = [INF; 8];
        if self.max_cost == 1 {
            for m in 0..8 {
                let x = self.len[m].saturating_add(g[m]);
                v[m] = if legal >> m & 1 == 1 { x } else { INF };
            }
        } else {
            for m in 0..8 {
                let t = s.wrapping_add_signed(self.offset[m]);
                let x = self.look_cost(s, t, m).saturating_add(g[m]);
                v[m] = if legal >> m & 1 == 1 { x } else { INF };
            }
        }
        let least = v.iter().copied().fold(INF, u64::min);
        let mut hits = 0u32;
        for (m, &x) in v.iter().enumerate() {
            hits |= u32::from(x == least) << m;
        }
        (least, if least == INF { 0 } else { hits })
    }

    /// Of move `first` and the later-listed moves `ties` out of `s`, the one pointing most
    /// directly at `(rx, ry)`, the first listed on equal cosines. The cosine is compared
    /// exactly as `sign(dot) · dot² / |move|²` (the common `|direction|²` dropped), doubled
    /// so that it is an integer: `|move|²` is 1 or 2. In `i64` when `|dx| + |dy| < 2³¹`
    /// (then `|dot| < 2³¹` and the doubled square below 2⁶³: every grid of fewer than 2³¹
    /// cells a side), else in `i128` (`|dot| < 2³⁵`: one widening multiply).
    #[inline]
    fn toward(&self, s: usize, (rx, ry): (i64, i64), first: usize, ties: u32) -> usize {
        let (x, y) = self.xy(s);
        let (dx, dy) = (rx - x as i64, ry - y as i64);
        let dot = |m: usize| MOVE_DX[m] as i64 * dx + MOVE_DY[m] as i64 * dy;
        if dx.unsigned_abs() + dy.unsigned_abs() < 1 << 31 {
            most(first, ties, |m| {
                let d = dot(m);
                let sq = (d * d) << u32::from(m < 4);
                if d < 0 { -sq } else { sq }
            })
        } else {
            most(first, ties, |m| {
                let d = dot(m);
                let a = u128::from(d.unsigned_abs());
                let sq = ((a * a) << u32::from(m < 4)) as i128;
                if d < 0 { -sq } else { sq }
            })
        }
    }

    /// The search values of `u`.
    #[inline(always)]
    fn node(&self, u: usize) -> Node {
        let [g, rhs] = self.nodes[u];
        Node { g: !g, rhs: !rhs }
    }

    #[inline(always)]
    fn g(&self, u: usize) -> u64 {
        !self.nodes[u][0]
    }

    #[inline(always)]
    fn rhs(&self, u: usize) -> u64 {
        !self.nodes[u][1]
    }

    #[inline(always)]
    fn set_g(&mut self, u: usize, g: u64) {
        self.nodes[u][0] = !g;
    }

    #[inline(always)]
    fn set_rhs(&mut self, u: usize, rhs: u64) {
        self.nodes[u][1] = !rhs;
    }

    /// The key of an inconsistent node (see the module doc).
    #[inline(always)]
    fn key(&self, u: usize) -> (u64, u64) {
        let n = self.node(u);
        let m = n.g.min(n.rhs);
        let k1 = m.saturating_add(self.h(u)).saturating_add(self.km);
        let k2 = if n.g < n.rhs { n.g } else { OVER + (OVER - 1 - n.rhs) };
        (k1, k2)
    }

    #[inline(always)]
    fn mark(&mut self, u: usize) {
        if FORWARD && !self.marked[u] {
            self.marked[u] = true;
            self.touched.push(u);
        }
    }

    /// Flags a change of `u`'s g or out-edges for the next path read (backward).
    #[inline(always)]
    fn touch(&mut self, u: usize) {
        if !FORWARD && self.kept.dirty[u] == 0 {
            self.kept.dirty[u] = 1;
            self.kept.dirtied.push(u);
        }
    }

    /// Drops the kept path (the next read starts afresh) and the change flags.
    fn forget_path(&mut self) {
        self.kept.clear_flags();
        self.kept.clear();
    }

    /// Queues an inconsistent node with its current key, removes a consistent one.
    #[inline]
    fn update_vertex(&mut self, u: usize) {
        let n = self.node(u);
        self.update_vertex_with(u, n);
    }

    /// [`Engine::update_vertex`] given `u`'s current values `n` (the repair's hot loop has
    /// them in registers: no reload, no call).
    #[inline(always)]
    fn update_vertex_with(&mut self, u: usize, n: Node) {
        self.mark(u);
        if n.g != n.rhs {
            let m = n.g.min(n.rhs);
            let k1 = m.saturating_add(self.h(u)).saturating_add(self.km);
            let k2 = if n.g < n.rhs { n.g } else { OVER + (OVER - 1 - n.rhs) };
            if self.heap.set(u, k1, k2) {
                self.generated += 1;
                self.max_queued = self.max_queued.max(self.heap.len());
            }
        } else {
            self.heap.remove(u);
        }
    }

    #[inline(always)]
    fn dequeue(&mut self, u: usize) {
        self.heap.remove(u);
    }

    /// The queued entry of least key.
    #[inline(always)]
    fn top(&mut self) -> Option<Entry> {
        self.heap.top()
    }

    /// Forgets the search: every g and rhs ∞ but the root's rhs, 0.
    fn reset(&mut self) {
        if std::mem::take(&mut self.compact) {
            // The first search's state never left its words, which the next search's
            // generation makes unseen.
            self.pending = false;
        }
        if std::mem::take(&mut self.pending) && FORWARD {
            // The open nodes were never queued (nor marked): forget their values too.
            for &s in &self.open_list {
                self.nodes[s] = FRESH;
            }
        }
        if FORWARD {
            for &s in &self.touched {
                self.nodes[s] = FRESH;
                self.marked[s] = false;
            }
            self.touched.clear();
        }
        self.heap.clear();
        self.forget_path();
        self.km = 0;
        self.last = self.target;
        self.searched = false;
        self.set_rhs(self.root, 0);
        self.update_vertex(self.root);
    }

    /// Moves the target (D* Lite's start); km catches up at the next key computation.
    pub(crate) fn set_target(&mut self, t: usize) {
        self.target = t;
    }

    /// Moves the root (LPA*'s start) and forgets the search.
    pub(crate) fn restart_at_root(&mut self, r: usize) {
        if r != self.root {
            self.nodes[self.root] = FRESH;
            self.mark(self.root);
            self.root = r;
            self.reset();
        }
    }

    /// Brings km up to date after the target moved (D* Lite), re-keying past the limit.
    fn sync_target(&mut self) {
        if self.target != self.last {
            self.km += self.h_between(self.last, self.target);
            self.last = self.target;
            self.target_xy = self.xy(self.target);
            if self.km_limit < self.km {
                self.rekey();
            }
        }
    }

    /// Recomputes every queued key with km = 0.
    fn rekey(&mut self) {
        self.km = 0;
        let mut heap = std::mem::take(&mut self.heap);
        heap.rekey(|u| self.key(u));
        self.heap = heap;
    }

    /// Applies checked changes and updates the nodes whose lookahead edges changed.
    pub(crate) fn update_cells(&mut self, changes: &[(Cell2, CellChange)]) -> Result<usize, DynamicError> {
        for &(c, ch) in changes {
            self.padded("changed cell", c)?;
            if ch == CellChange::Cost(0) {
                return Err(GridError::BadCost { cost: 0.0 }.into());
            }
        }
        // LPA* (forward) keys carry no km: a queued key is a function of the node's g and
        // rhs alone, so the queue after any sequence of updates is the inconsistent nodes
        // with their current keys, whatever the order. While the first search's open nodes
        // are still pending, the changed nodes join them and are queued together when the
        // search is next repaired; LPA* restarted at the robot's next cell never queues them.
        // D* Lite's keys depend on km when they are set, so it queues now.
        // LPA*'s first search's values move from its words to g and rhs before they change.
        self.materialize();
        let defer = FORWARD && self.pending;
        if !defer {
            self.hand_over();
        }
        let mut probe = std::mem::take(&mut self.probe);
        probe.clear();
        for &(c, _) in changes {
            let p = (c.y as usize + 1) * self.stride + c.x as usize + 1;
            for dy in 0..3 {
                for dx in 0..3 {
                    probe.push(p + dy * self.stride + dx - self.stride - 1);
                }
            }
        }
        probe.sort_unstable();
        probe.dedup();
        let mut before = std::mem::take(&mut self.before);
        before.clear();
        before.extend(probe.iter().map(|&u| self.out_costs(u)));
        for &(c, ch) in changes {
            let i = self.grid.index(c);
            let p = (c.y as usize + 1) * self.stride + c.x as usize + 1;
            match ch {
                CellChange::Block => self.grid.set_blocked(c, true),
                CellChange::Free => self.grid.set_blocked(c, false),
                CellChange::Cost(v) => {
                    // Checked above: v >= 1.
                    let _ = self.grid.set_cost(c, v);
                    self.max_cost = self.max_cost.max(u64::from(v));
                }
            }
            self.cells[p] = if self.grid.is_blocked_index(i) { 0 } else { self.grid.cost_index(i) };
            // A freed cell brings back its cost (a blocked cell's is not in the initial max).
            self.max_cost = self.max_cost.max(u64::from(self.cells[p]));
        }
        for &(c, _) in changes {
            let p = (c.y as usize + 1) * self.stride + c.x as usize + 1;
            for dy in 0..3 {
                for dx in 0..3 {
                    let q = p + dy * self.stride + dx - self.stride - 1;
                    self.free[q] = self.free_bits(q);
                }
            }
        }
        let mut edges = std::mem::take(&mut self.edges);
        edges.clear();
        for (&u, old) in probe.iter().zip(&before) {
            let new = self.out_costs(u);
            for m in 0..8 {
                if old[m] != new[m] {
                    edges.push((u, u.wrapping_add_signed(self.offset[m]), old[m], new[m]));
                }
            }
        }
        self.totals.cell_changes += changes.len();
        self.totals.edge_changes += edges.len();
        if !edges.is_empty() {
            self.sync_target();
        }
        // LPA* before its first search (after `new`, or `set_start`, which discards the
        // search): every g is ∞ and every rhs but the root's, which no edge changes, so the
        // updates below would change no value, and the first search clears the queue.
        let discarded = FORWARD && !self.searched;
        // The node whose lookahead an edge u → v is in (`s`), and the neighbour across it.
        let sides = |&(u, v, _, _): &(usize, usize, u64, u64)| if FORWARD { (v, u) } else { (u, v) };
        if FORWARD {
            // Backward the edges of one node are already together (its probe's moves).
            edges.sort_unstable_by_key(|e| sides(e).0);
        }
        // Once per node: its rhs falls to the least of its cheaper edges when that is below
        // it, else it is recomputed when an edge that gave it got dearer (rhs is the least
        // lookahead value, so an edge by edge update ends the same), and it is updated once.
        let mut i = if discarded { edges.len() } else { 0 };
        while i < edges.len() {
            let s = sides(&edges[i]).0;
            let rhs = self.rhs(s);
            let (mut cheaper, mut lost) = (INF, false);
            while let Some(e) = edges.get(i).filter(|e| sides(e).0 == s) {
                let (_, t) = sides(e);
                let (c_old, c_new) = (e.2, e.3);
                if c_new < c_old {
                    cheaper = cheaper.min(c_new.saturating_add(self.g(t)));
                } else if rhs == c_old.saturating_add(self.g(t)) {
                    lost = true;
                }
                i += 1;
            }
            self.touch(s);
            if s != self.root {
                if cheaper < rhs {
                    self.set_rhs(s, cheaper);
                } else if lost {
                    self.set_rhs(s, self.best(s).1);
                }
            }
            if defer {
                self.mark(s);
                self.open_list.push(s);
            } else {
                self.update_vertex(s);
            }
        }
        let n = edges.len();
        self.probe = probe;
        self.before = before;
        self.edges = edges;
        Ok(n)
    }

    /// Costs of the out-edges of `u` by move, ∞ for none.
    fn out_costs(&self, u: usize) -> [u64; 8] {
        let mut out = [INF; 8];
        let moves = if self.cells[u] == 0 { 0 } else { self.moves(u) };
        for (m, o) in out.iter_mut().enumerate() {
            if moves >> m & 1 == 1 {
                *o = self.len[m] * u64::from(self.cells[u.wrapping_add_signed(self.offset[m])]);
            }
        }
        out
    }

    /// Repairs the search and returns the path (root to target forward, target to root
    /// backward: start to goal either way) with this call's stats.
    pub(crate) fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.heap.set_window(self.queue_shift(), QUEUE_RING);
        self.hand_over();
        self.sync_target();
        self.max_queued = self.heap.len();
        let mut stats = SearchStats::default();
        self.generated = 0;
        if self.searched {
            self.repair(&mut stats);
        } else {
            self.searched = true;
            self.first_search(&mut stats);
        }
        stats.generated = self.generated;
        stats.max_open = stats.max_open.max(self.max_queued);
        let path = if self.compact { self.read_compact_path() } else { self.read_path() };
        stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
        self.totals.computes += 1;
        self.totals.expanded += stats.expanded;
        self.totals.generated += stats.generated;
        (path, stats)
    }

    /// The repair queue's quanta (see `lazy_radix`, `k1 >> shift`): 1/64 of an orthogonal step
    /// (`2^(k − 6)`), coarser where the costs are high, so that [`QUEUE_RING`] quanta cover
    /// [`QUEUE_SPANS`] times the most a pushed key rises above the popped one (a step's cost
    /// plus the heuristic's change, each at most the longest step: `2 · diag · max_cost`).
    /// It changes no pop, only how many entries go through the radix heap beyond it.
    fn queue_shift(&self) -> u32 {
        let span = 2 * self.diag * self.max_cost;
        let mut shift = self.orth.trailing_zeros().saturating_sub(6);
        while (QUEUE_RING as u64) / QUEUE_SPANS < span >> shift {
            shift += 1;
        }
        shift.min(MAX_SHIFT)
    }

    /// The generic planners' loop with the two queues merged (see the module doc).
    #[inline(never)]
    fn repair(&mut self, stats: &mut SearchStats) {
        let mut top = self.top();
        loop {
            let t = self.node(self.target);
            let kt1 = t.g.min(t.rhs).saturating_add(self.km);
            // The generic loop's test of a key against the target's.
            let below_target = |k1: u64, k2: u64| k1 < kt1 || (k1 == kt1 && k2 < OVER);
            let need = top.is_some_and(|e| below_target(e.k1, e.k2));
            if !(need || t.g != t.rhs) {
                break;
            }
            let Some(e) = top else { break };
            let u = e.node as usize;
            let k_new = self.key(u);
            // The entry leaves the queue now (u stays queued, without an entry, until it is
            // re-keyed or expanded), not as a stale entry at a later `top`.
            self.heap.pop_top();
            if (e.k1, e.k2) < k_new {
                // The generic loop pushes the new key and pops again: u comes back at once,
                // and is expanded, exactly when its new key is below the next entry's (one
                // live entry per node, popped in (k1, k2, node) order). Then u is expanded
                // here without the push and the later pop, after the same stopping test.
                let next = self.top();
                if next.is_some_and(|n| (n.k1, n.k2, n.node) < (k_new.0, k_new.1, e.node)) {
                    // `next` stays the top: u's key is above it.
                    self.heap.set(u, k_new.0, k_new.1);
                    top = next;
                    continue;
                }
                if !(below_target(k_new.0, k_new.1) || t.g != t.rhs) {
                    self.heap.set(u, k_new.0, k_new.1);
                    break;
                }
            }
            stats.expanded += 1;
            let n = self.node(u);
            let mut moves = self.moves(u);
            if n.rhs < n.g {
                let gu = n.rhs;
                self.set_g(u, gu);
                self.touch(u);
                self.dequeue(u);
                while moves != 0 {
                    let m = moves.trailing_zeros() as usize;
                    moves &= moves - 1;
                    let s = u.wrapping_add_signed(self.offset[m]);
                    // Only a lowered rhs changes s's state: an unchanged node keeps its
                    // queued key, a lower bound re-keyed lazily when popped, which is
                    // where the generic planner would re-key it too.
                    let v = self.offer(u, s, m).saturating_add(gu);
                    if s != self.root && v < self.rhs(s) {
                        self.set_rhs(s, v);
                        self.update_vertex_with(s, Node { g: self.g(s), rhs: v });
                    }
                }
            } else {
                let g_old = n.g;
                self.set_g(u, INF);
                self.touch(u);
                while moves != 0 {
                    let m = moves.trailing_zeros() as usize;
                    moves &= moves - 1;
                    let s = u.wrapping_add_signed(self.offset[m]);
                    // Only a recomputed rhs can change s's state (see the overconsistent case).
                    if s != self.root && self.rhs(s) == self.offer(u, s, m).saturating_add(g_old) {
                        self.set_rhs(s, self.best(s).1);
                        self.update_vertex(s);
                    }
                }
                if u != self.root {
                    self.set_rhs(u, self.best(u).1);
                }
                self.update_vertex(u);
            }
            top = self.top();
        }
    }

    /// The cost of the edge between the expanded `u` and its neighbour `s = u + offset[m]`
    /// in `s`'s lookahead: `c(s → u)` backward, `c(u → s)` forward.
    #[inline(always)]
    fn offer(&self, u: usize, s: usize, m: usize) -> u64 {
        let head = if FORWARD { s } else { u };
        self.step(head, m)
    }

    /// The first search: an A* from the root toward the target on the engine's own g and
    /// rhs, as the generic planners' `first_search` (see [`super::DStarLite`]), on Dial's
    /// bucket queue; every generated node not expanded goes into the queue after it.
    fn first_search(&mut self, stats: &mut SearchStats) {
        if FORWARD { self.first_search_compact(stats) } else { self.first_search_nodes(stats) }
    }

    /// [`Engine::first_search`] on g and rhs (D* Lite's; LPA*'s runs on words, see
    /// [`Engine::first_search_compact`]).
    #[inline(never)]
    fn first_search_nodes(&mut self, stats: &mut SearchStats) {
        self.dequeue(self.root);
        self.heap.clear();
        let f0 = self.h(self.root);
        // Open priorities lie within two of the longest steps above the least.
        let span = 2 * self.diag * self.max_cost;
        self.first.clear(self.orth.trailing_zeros().saturating_sub(6), span, f0);
        self.first.push(f0, 0, !(self.root as u32));
        let mut open_list = std::mem::take(&mut self.open_list);
        open_list.clear();
        let (mut open, mut max_open, mut generated) = (1usize, 1usize, 0usize);
        loop {
            let nodes = &self.nodes;
            let Some((code, _)) = self.first.pop_live(|c| nodes[!c as usize][0] == !INF /* g = ∞ */) else { break };
            let u = !code as usize;
            // Stale: expanded since (with its current, least value).
            if self.g(u) != INF {
                continue;
            }
            stats.expanded += 1;
            open -= 1;
            let gu = self.rhs(u);
            self.set_g(u, gu);
            let mut moves = self.moves(u);
            while moves != 0 {
                let m = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let s = u.wrapping_add_signed(self.offset[m]);
                let v = self.offer(u, s, m) + gu;
                let n = &mut self.nodes[s];
                // n = [!g, !rhs]: g = ∞ and v below rhs.
                if n[0] == !INF && v < !n[1] {
                    if n[1] == !INF {
                        generated += 1;
                        open += 1;
                        open_list.push(s);
                    }
                    n[1] = !v;
                    let f = v + self.h(s);
                    self.first.push(f, v, !(s as u32));
                }
            }
            max_open = max_open.max(open);
            if u == self.target {
                break;
            }
        }
        // The open nodes are queued when the search is next repaired (`hand_over`): LPA*
        // restarted at the robot's next cell never needs them.
        self.pending = true;
        self.open_list = open_list;
        self.generated += generated;
        stats.max_open = max_open;
    }

    /// Queues the first search's open nodes (every generated node not expanded) and, for
    /// LPA*, the nodes `update_cells` changed since (see there), each inconsistent one
    /// with its current key. The hand-over is no new generation.
    fn hand_over(&mut self) {
        self.materialize();
        if !std::mem::take(&mut self.pending) {
            return;
        }
        let open_list = std::mem::take(&mut self.open_list);
        for &s in &open_list {
            self.mark(s);
            let n = self.node(s);
            if n.g != n.rhs {
                let (k1, k2) = self.key(s);
                self.heap.set(s, k1, k2);
            }
        }
        self.open_list = open_list;
    }

    /// LPA*'s first search: [`Engine::first_search_nodes`]'s A* (the same order: f, then
    /// larger g, then smaller cell index; the same expansions, open nodes and values) on one
    /// word per cell (see [`W_CLOSED`]) instead of the 16-byte g and rhs, relaxing the moves of
    /// the grid fast path's table: legal, and not one that the expanded cell's parent side
    /// provably reaches at most as cheaply (`grid_astar`'s `SKIP_ORTH_FROM_PARENT` and
    /// `DOMINATED`, which skip exactly relaxations that cannot lower a value, so every
    /// value stays what the plain relaxation gives). The words move to g and rhs only when
    /// the search is repaired or changed ([`Engine::materialize`]); LPA* restarted at the
    /// robot's cell discards them first.
    #[inline(never)]
    fn first_search_compact(&mut self, stats: &mut SearchStats) {
        debug_assert!(FORWARD && !self.compact);
        self.dequeue(self.root);
        self.heap.clear();
        let f0 = self.h(self.root);
        // Open priorities lie within two of the longest steps above the least.
        let span = 2 * self.diag * self.max_cost;
        self.first.clear(self.orth.trailing_zeros().saturating_sub(6), span, f0);
        let table = crate::grid_astar::relax_table_of(self.movement, self.max_cost != 1);
        let mut open_list = std::mem::take(&mut self.open_list);
        let mut words = std::mem::take(&mut self.words);
        open_list.clear();
        // A new generation: every g of this search is below `span` (fewer than n steps).
        let n = words.len();
        let span = n as u64 * self.diag * self.max_cost;
        if W_TOP_MAX - self.word_top < span {
            words.fill(0);
            self.word_top = 0;
        }
        let floor = (self.word_top + 1) << W_SHIFT;
        self.word_top += span;
        self.word_floor = floor;
        // The word of an open cell at g is `base - (g << W_SHIFT)` plus its move.
        let base = self.word_top << W_SHIFT;
        let root = self.root;
        words[root] = base | W_ROOT;
        open_list.push(root);
        self.first.push(f0, 0, !(root as u32));
        let (mut open, mut max_open, mut generated) = (1usize, 1usize, 0usize);
        while let Some((code, gu)) = self.first.pop_live(|c| words[!c as usize] & W_CLOSED == 0) {
            let u = !code as usize;
            let word = words[u];
            // Stale: expanded since (with its current, least value).
            if word & W_CLOSED != 0 {
                continue;
            }
            words[u] = word | W_CLOSED;
            stats.expanded += 1;
            open -= 1;
            // Interior cell of the padded map: its neighbours are in bounds.
            assert!(self.stride < u && u + self.stride + 1 < n);
            let mut moves = u32::from(table[(word & 15) as usize][usize::from(self.free[u])]);
            while moves != 0 {
                let m = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let s = u.wrapping_add_signed(self.offset[m]);
                let v = self.offer(u, s, m) + gu;
                let new = base - (v << W_SHIFT);
                let old = words[s];
                if old < new {
                    if old < floor {
                        generated += 1;
                        open += 1;
                        open_list.push(s);
                    }
                    words[s] = new | m as u64;
                    self.first.push(v + self.h(s), v, !(s as u32));
                }
            }
            max_open = max_open.max(open);
            if u == self.target {
                break;
            }
        }
        self.pending = true;
        self.compact = true;
        self.open_list = open_list;
        self.words = words;
        self.generated += generated;
        stats.max_open = max_open;
    }

    /// The g a word of the last first search stores (see [`W_CLOSED`]).
    #[inline(always)]
    fn word_value(&self, w: u64) -> u64 {
        self.word_top - (w >> W_SHIFT)
    }

    /// g of a cell after [`Engine::first_search_compact`]: its value when closed, else ∞.
    #[inline(always)]
    fn word_g(&self, u: usize) -> u64 {
        let w = self.words[u];
        if w < self.word_floor || w & W_CLOSED == 0 { INF } else { self.word_value(w) }
    }

    /// Moves the compact first search's values into g and rhs (closed: g = rhs = its value;
    /// open: rhs = its value); the search is then as
    /// [`Engine::first_search_nodes`] leaves it. A no-op unless `compact`.
    ///
    /// The skipped relaxations are relaxed first: each offers at most what a cheaper way
    /// offers, but that way may run through a cell the search stopped before expanding (a
    /// diagonal arrival's cell two steps on, reached more cheaply through the arrival's
    /// orthogonal neighbour), so an open cell's rhs could still be above the least
    /// `g + c` over its expanded neighbours, or the cell unseen. After them every expanded
    /// cell has offered every legal move, as in the plain search, so every rhs is its least
    /// offer there too.
    fn materialize(&mut self) {
        if !std::mem::take(&mut self.compact) {
            return;
        }
        let table = crate::grid_astar::relax_table_of(self.movement, self.max_cost != 1);
        let (top, floor) = (self.word_top, self.word_floor);
        let base = top << W_SHIFT;
        for i in 0..self.open_list.len() {
            // Every listed cell is this search's.
            let u = self.open_list[i];
            let word = self.words[u];
            if word & W_CLOSED == 0 {
                continue;
            }
            let gu = self.word_value(word);
            let relaxed = u32::from(table[(word & 15) as usize][usize::from(self.free[u])]);
            let mut skipped = self.moves(u) & !relaxed;
            while skipped != 0 {
                let m = skipped.trailing_zeros() as usize;
                skipped &= skipped - 1;
                let s = u.wrapping_add_signed(self.offset[m]);
                let new = base - ((self.offer(u, s, m) + gu) << W_SHIFT);
                let old = self.words[s];
                if old < new {
                    if old < floor {
                        self.open_list.push(s);
                    }
                    self.words[s] = new | m as u64;
                }
            }
        }
        for &s in &self.open_list {
            let w = self.words[s];
            let v = !self.word_value(w);
            self.nodes[s] = if w & W_CLOSED != 0 { [v, v] } else { [FRESH[0], v] };
        }
    }

    /// [`Engine::read_path`] (forward) on the compact first search's words: from the goal,
    /// the neighbour of least `g + c` (first listed on ties), reversed; the same path. That
    /// least is the cell's own g (an expanded cell's g is exact, and its parent, one step
    /// back along its arrival move, gives it), so only the moves listed before the one to
    /// the parent are tried, for a tie.
    #[inline(never)]
    fn read_compact_path(&mut self) -> Option<NodePath> {
        /// The move back along each move.
        const BACK: [usize; 8] = [1, 0, 3, 2, 7, 6, 5, 4];
        if self.word_g(self.target) == INF {
            return None;
        }
        let w = self.stride as isize - 2;
        let mut index = self.grid_index(self.target);
        let mut nodes = Vec::with_capacity(self.path_hint);
        nodes.push(index);
        self.read_steps.clear();
        let mut at = self.target;
        while at != self.root {
            let word = self.words[at];
            let g = self.word_value(word);
            let mut m = BACK[(word & 15) as usize];
            let mut earlier = self.moves(at) & ((1 << m) - 1);
            while earlier != 0 {
                let e = earlier.trailing_zeros() as usize;
                earlier &= earlier - 1;
                let t = at.wrapping_add_signed(self.offset[e]);
                // `word_g` without the generation test: an earlier search's closed word
                // decodes to at least `span` above any g of this one (a field of at most
                // the last top, and no top is below a field), so it never ties.
                let wt = self.words[t];
                let gt = if wt & W_CLOSED != 0 { self.word_value(wt) } else { INF };
                if self.look_cost(at, t, e).saturating_add(gt) == g {
                    m = e;
                    break;
                }
            }
            self.read_steps.push(self.move_cost(m, at));
            at = at.wrapping_add_signed(self.offset[m]);
            index = index.wrapping_add_signed(MOVE_DY[m] * w + MOVE_DX[m]);
            nodes.push(index);
        }
        self.path_hint = nodes.len() + 16;
        nodes.reverse();
        Some(NodePath { nodes, cost: self.read_cost() })
    }

    /// The path read off g (start to goal); `None` when the target is unreachable. Forward
    /// (LPA*) from the goal, the neighbour of least `g + c`, first listed on ties, reversed,
    /// its cost summed in `f64` along it as the generic planners sum it; backward (D* Lite)
    /// see [`Engine::read_kept_path`].
    #[inline(never)]
    fn read_path(&mut self) -> Option<NodePath> {
        if !FORWARD {
            return self.read_kept_path();
        }
        if self.node(self.target).g == INF && self.target != self.root {
            return None;
        }
        // The grid index follows the moves (no division per node); room for the last path.
        let w = self.stride as isize - 2;
        let mut index = self.grid_index(self.target);
        let mut nodes = Vec::with_capacity(self.path_hint);
        nodes.push(index);
        self.read_steps.clear();
        let mut at = self.target;
        let limit = self.grid.n_cells();
        while at != self.root {
            if limit < nodes.len() {
                return None;
            }
            // LPA* reads its path back from the goal, first listed on ties (its walks are
            // kept as they were).
            let (least, moves) = self.least_moves_around(at);
            if least == INF {
                return None;
            }
            let m = moves.trailing_zeros() as usize;
            self.read_steps.push(self.move_cost(m, at));
            at = at.wrapping_add_signed(self.offset[m]);
            index = index.wrapping_add_signed(MOVE_DY[m] * w + MOVE_DX[m]);
            nodes.push(index);
        }
        self.path_hint = nodes.len() + 16;
        nodes.reverse();
        Some(NodePath { nodes, cost: self.read_cost() })
    }

    /// D* Lite's path read, from the robot (the target): the step of least lookahead value,
    /// ties broken toward the move pointing most directly at the root (the goal): the
    /// largest cosine between the move and the direction from the cell to the root, then
    /// the first listed (`toward`; [`super::DStarLite`] reads its path by the same rule, the
    /// cosines compared only when there are ties). The read stops at the first cell of the
    /// kept path from which the kept path cannot have changed (see [`KeptPath`]) and copies
    /// the rest; the cost is the exact sums of the entered cells' multipliers, orthogonal
    /// plus √2 times diagonal.
    #[inline(never)]
    fn read_kept_path(&mut self) -> Option<NodePath> {
        let mut kept = std::mem::take(&mut self.kept);
        let path = self.read_through(&mut kept);
        kept.clear_flags();
        if path.is_none() {
            kept.clear();
        }
        self.kept = kept;
        path
    }

    /// [`Engine::read_kept_path`] on the kept path taken out of the engine.
    #[inline(always)]
    fn read_through(&mut self, kept: &mut KeptPath) -> Option<NodePath> {
        if self.node(self.target).rhs == INF && self.target != self.root {
            return None;
        }
        if kept.cells.is_empty() {
            kept.cells.push(self.root);
            kept.index.push(self.grid_index(self.root));
            kept.sums.push((0, 0));
            kept.at[self.root] = 0;
        }
        // The kept entries before the first whose 3 × 3 block changed still step as kept.
        let st = self.stride;
        let dirty = &kept.dirty;
        let row = |a: usize| -> u8 {
            let r: &[u8; 3] = dirty[a..a + 3].try_into().expect("3 cells");
            r[0] | r[1] | r[2]
        };
        let clean = |q: usize| row(q - st - 1) | row(q - 1) | row(q + st - 1) == 0;
        let mut keep = 1;
        while keep < kept.cells.len() && clean(kept.cells[keep]) {
            keep += 1;
        }
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        let root_xy = self.xy(self.root);
        let root_xy = (root_xy.0 as i64, root_xy.1 as i64);
        let limit = self.grid.n_cells();
        let mut at = self.target;
        let join = loop {
            let k = kept.at[at] as usize;
            if k < keep && kept.cells[k] == at {
                break Some(k);
            }
            if limit < fresh.len() {
                break None;
            }
            let (least, moves) = self.least_moves_around(at);
            if least == INF {
                break None;
            }
            let (first, ties) = (moves.trailing_zeros() as usize, moves & (moves - 1));
            let m = if ties == 0 { first } else { self.toward(at, root_xy, first, ties) };
            fresh.push((at, m));
            at = at.wrapping_add_signed(self.offset[m]);
        };
        let path = join.map(|k| {
            kept.cells.truncate(k + 1);
            kept.index.truncate(k + 1);
            kept.sums.truncate(k + 1);
            // The cells read afresh join from the root's side: each steps by its move into
            // the entry before it.
            let w = self.stride as isize - 2;
            for &(c, m) in fresh.iter().rev() {
                let last = kept.cells.len() - 1;
                let (into, (orth, diag)) = (kept.cells[last], kept.sums[last]);
                let mult = u64::from(self.cells[into]);
                kept.at[c] = kept.cells.len() as u32;
                kept.cells.push(c);
                kept.index.push(kept.index[last].wrapping_add_signed(-(MOVE_DY[m] * w + MOVE_DX[m])));
                kept.sums.push(if m < 4 { (orth + mult, diag) } else { (orth, diag + mult) });
            }
            let (orth, diag) = kept.sums[kept.sums.len() - 1];
            let cost = orth as f64 + std::f64::consts::SQRT_2 * diag as f64;
            NodePath { nodes: kept.index.iter().rev().copied().collect(), cost }
        });
        self.fresh = fresh;
        path
    }

    /// The `f64` cost of the step into `to` that move `m` takes back from it (a forward
    /// read walks from the goal), as the generic planners' graphs charge it: the entered
    /// cell's multiplier, times √2 on a diagonal.
    #[inline(always)]
    fn move_cost(&self, m: usize, to: usize) -> f64 {
        let mult = f64::from(self.cells[to]);
        if m < 4 { mult } else { std::f64::consts::SQRT_2 * mult }
    }

    /// The cost of the path a forward read just walked, summed from its first node (the
    /// start) as the generic planners sum it: `read_steps` were pushed goal first. (It used to
    /// be summed over the nodes, two divisions per node to pad their indices: about a tenth
    /// of LPA*'s time on rooms in divisions.)
    fn read_cost(&self) -> f64 {
        self.read_steps.iter().rev().sum()
    }
}

/// Of move `first` and the later-listed moves `ties`, the one of largest `score`, the first
/// listed on equal scores.
#[inline(always)]
fn most<T: Ord>(first: usize, mut ties: u32, score: impl Fn(usize) -> T) -> usize {
    let mut best = (first, score(first));
    while ties != 0 {
        let m = ties.trailing_zeros() as usize;
        ties &= ties - 1;
        let c = score(m);
        if best.1 < c {
            best = (m, c);
        }
    }
    best.0
}

/// The legal moves out of a free cell whose free neighbours are `free` (move bits): an
/// orthogonal move when its cell is free, a diagonal when its cell is free and both
/// orthogonal cells beside it are (either, with corner cutting), none but orthogonal ones
/// 4-connected. pp-grid's rule, bounds included (the border is blocked).
fn legal_moves(movement: Movement2, free: u8) -> u8 {
    let mut moves = free & 0x0F;
    if movement.connectivity == Connectivity2::Eight {
        // (diagonal, its two orthogonal cells): DR (R, D), DL (L, D), UR (R, U), UL (L, U).
        for (m, a, b) in [(4, 0, 2), (5, 1, 2), (6, 0, 3), (7, 1, 3)] {
            let (a, b) = (free >> a & 1 == 1, free >> b & 1 == 1);
            let ok = if movement.corner_cutting { a || b } else { a && b };
            if free >> m & 1 == 1 && ok {
                moves |= 1 << m;
            }
        }
    }
    moves
}

/// `SPREAD[b]`: byte `i` is bit `i` of `b` (eight cells' free bits to eight 0/1 bytes).
const SPREAD: [u64; 256] = {
    let mut t = [0u64; 256];
    let mut b = 0;
    while b < 256 {
        let mut i = 0;
        while i < 8 {
            t[b] |= ((b as u64 >> i) & 1) << (8 * i);
            i += 1;
        }
        b += 1;
    }
    t
};

/// Fills the padded byte map (`cells`, zeroed, `(width + 2) · (height + 2)` bytes): 0 for a
/// blocked cell and the border, else the cell's cost multiplier. Reads the occupancy 64 cells
/// at a time from [`Grid2::blocked_words`] and writes 8 bytes per 8 cells (no per-cell calls).
fn fill_cells(grid: &Grid2, cells: &mut [u8]) {
    let (width, height) = (grid.width() as usize, grid.height() as usize);
    let stride = width + 2;
    let words = grid.blocked_words();
    // 64 occupancy bits from bit i on (bits past the grid's last word read as 0).
    let bits_at = |i: usize| -> u64 {
        let (w, s) = (i / 64, i % 64);
        let lo = words[w] >> s;
        if s == 0 { lo } else { lo | words.get(w + 1).map_or(0, |&x| x << (64 - s)) }
    };
    for y in 0..height {
        let row = &mut cells[(y + 1) * stride + 1..][..width];
        for (c, chunk) in row.chunks_mut(64).enumerate() {
            let k = chunk.len();
            let mask = if k == 64 { u64::MAX } else { (1u64 << k) - 1 };
            let free = !bits_at(y * width + 64 * c) & mask;
            for (j, bytes) in chunk.chunks_mut(8).enumerate() {
                let spread = SPREAD[(free >> (8 * j)) as u8 as usize].to_le_bytes();
                bytes.copy_from_slice(&spread[..bytes.len()]);
            }
        }
    }
    if grid.has_costs() {
        for y in 0..height {
            for x in 0..width {
                let p = (y + 1) * stride + x + 1;
                if cells[p] != 0 {
                    cells[p] = grid.cost_index(y * width + x);
                }
            }
        }
    }
}

/// Columns `x - 1`, `x`, `x + 1` of a padded row for the padded columns `x` in `1..=width`.
#[inline(always)]
fn three(r: &[u8], width: usize) -> (&[u8], &[u8], &[u8]) {
    (&r[..width], &r[1..][..width], &r[2..][..width])
}

/// Fills the free-neighbour bytes (`free`, zeroed, as `cells`) of every free cell from the
/// padded byte map, three rows in view, in straight loops over equal-length slices (no bounds
/// checks in the loop, so the compiler vectorises it: about a dozen SIMD operations per 16
/// cells).
fn fill_free(cells: &[u8], width: usize, height: usize, free: &mut [u8]) {
    let stride = width + 2;
    for y in 1..=height {
        let row = |y: usize| &cells[y * stride..][..stride];
        let (up, mid, down) = (row(y - 1), row(y), row(y + 1));
        let out = &mut free[y * stride + 1..][..width];
        let (ul, uc, ur) = three(up, width);
        let (ml, mc, mr) = three(mid, width);
        let (dl, dc, dr) = three(down, width);
        for i in 0..width {
            let b = |v: u8, bit: u8| if v != 0 { bit } else { 0 };
            // Bits in move order: R, L, D, U, DR, DL, UR, UL (`MOVE_DX`, `MOVE_DY`).
            let bits = b(mr[i], 1)
                | b(ml[i], 1 << 1)
                | b(dc[i], 1 << 2)
                | b(uc[i], 1 << 3)
                | b(dr[i], 1 << 4)
                | b(dl[i], 1 << 5)
                | b(ur[i], 1 << 6)
                | b(ul[i], 1 << 7);
            out[i] = if mc[i] != 0 { bits } else { 0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    use crate::grid_astar::{grid_case, random_cell};

    proptest! {
        /// LPA*'s first search on words with the fast path's pruned relaxations against the
        /// first search on g and rhs: the same expansions and path, and
        /// after the hand-over the same g and rhs in every cell and the same queue (so every
        /// later repair is the same too), on any movement, with and without costs.
        #[test]
        fn the_compact_first_search_equals_the_plain_one(
            case in grid_case(1..24),
        ) {
            let movement = case.movement;
            let (grid, start, goal, _) = case.problem();
            let mut words = Engine::<true>::new(grid.clone(), movement, (start, "start"), (goal, "goal")).unwrap();
            let mut plain = words.clone();
            let (got, got_stats) = words.compute_path();
            prop_assert!(words.compact);
            let mut want_stats = SearchStats::default();
            plain.generated = 0;
            plain.searched = true;
            plain.first_search_nodes(&mut want_stats);
            let want = plain.read_path();
            prop_assert_eq!(got, want);
            prop_assert_eq!(got_stats.expanded, want_stats.expanded);
            // The skipped relaxations are never generated (cells only they reach are
            // generated by the hand-over, see `materialize`).
            prop_assert!(words.generated <= plain.generated);
            words.hand_over();
            plain.hand_over();
            prop_assert_eq!(&words.nodes, &plain.nodes);
            let mut a = Vec::new();
            while let Some(e) = words.top() {
                a.push((e.node, e.k1, e.k2));
                words.dequeue(e.node as usize);
            }
            let mut b = Vec::new();
            while let Some(e) = plain.top() {
                b.push((e.node, e.k1, e.k2));
                plain.dequeue(e.node as usize);
            }
            prop_assert_eq!(a, b);
        }

        /// LPA*'s first searches one after another on the same words (the robot moving, cells
        /// changing in between), the tops starting near the largest so that the words are
        /// cleared and the tops start again on the way: each search the same path and
        /// expansions as a new engine's on the same grid.
        #[test]
        fn restarted_first_searches_forget_the_earlier_ones(
            case in grid_case(1..20),
            before_wrap in 0u64..4,
        ) {
            let movement = case.movement;
            let (grid, goal, mut start, mut next) = case.problem();
            let mut e = Engine::<true>::new(grid, movement, (start, "start"), (goal, "goal")).unwrap();
            let span = e.words.len() as u64 * e.diag * e.max_cost;
            e.word_top = W_TOP_MAX - before_wrap * span - next() % span;
            for _ in 0..8 {
                if next() % 2 == 0 {
                    let c = random_cell(e.grid(), &mut next);
                    if c != goal && c != start {
                        let change = if e.grid().is_blocked(c) { CellChange::Free } else { CellChange::Block };
                        e.update_cells(&[(c, change)]).unwrap();
                    }
                }
                // Restart at another free cell; else the search is repaired (the same cost).
                let c = random_cell(e.grid(), &mut next);
                let restarted = match e.free_node("start", c) {
                    Ok(r) if r != e.root => {
                        start = c;
                        e.restart_at_root(r);
                        true
                    }
                    _ => false,
                };
                let mut fresh = Engine::<true>::new(e.grid().clone(), movement, (start, "start"), (goal, "goal")).unwrap();
                let (got, got_stats) = e.compute_path();
                let (want, want_stats) = fresh.compute_path();
                if restarted {
                    prop_assert_eq!(got, want);
                    prop_assert_eq!(got_stats.expanded, want_stats.expanded);
                } else {
                    let cost = |p: &Option<NodePath>| p.as_ref().map(|p| p.cost);
                    match (cost(&got), cost(&want)) {
                        (Some(a), Some(b)) => prop_assert!((a - b).abs() <= 1e-9 * b.max(1.0)),
                        (a, b) => prop_assert_eq!(a, b),
                    }
                }
            }
        }

        /// D* Lite's path reads through the kept path against reads with nothing kept: the
        /// robot stepping along its path or jumping elsewhere, cells blocked, freed and
        /// (with costs) re-costed between the reads, on any movement: every read the same
        /// path and cost.
        #[test]
        fn the_kept_path_reads_equal_fresh_reads(
            case in grid_case(1..24),
        ) {
            let movement = case.movement;
            let (grid, goal, start, mut next) = case.problem();
            let mut e = Engine::<false>::new(grid, movement, (goal, "goal"), (start, "start")).unwrap();
            let mut robot = start;
            for _ in 0..24 {
                let (got, _) = e.compute_path();
                let mut fresh = e.clone();
                fresh.forget_path();
                prop_assert_eq!(&got, &fresh.read_path());
                // Two times in three a step or a few along the path, else a jump.
                let along = got.as_ref().filter(|p| 1 < p.nodes.len() && next() % 3 != 0);
                let to = match along {
                    Some(p) => e.grid().cell(p.nodes[1 + (next() % 3) as usize % (p.nodes.len() - 1)]),
                    None => random_cell(e.grid(), &mut next),
                };
                if let Ok(t) = e.free_node("start", to) {
                    robot = to;
                    e.set_target(t);
                }
                // Half of the changed cells next to the last path (where they change it).
                let mut changes = Vec::new();
                for _ in 0..next() % 4 {
                    let near = got.as_ref().filter(|_| next() % 2 == 0).and_then(|p| {
                        let c = e.grid().cell(p.nodes[(next() % p.nodes.len() as u64) as usize]);
                        let (dx, dy) = ((next() % 3) as i64 - 1, (next() % 3) as i64 - 1);
                        let (x, y) = (i64::from(c.x) + dx, i64::from(c.y) + dy);
                        e.grid().contains(x, y).then(|| Cell2::new(x as u32, y as u32))
                    });
                    let c = near.unwrap_or_else(|| random_cell(e.grid(), &mut next));
                    if c == goal || c == robot || changes.iter().any(|&(d, _)| d == c) {
                        continue;
                    }
                    let change = match next() % 3 {
                        0 if case.costs => CellChange::Cost((next() % 6 + 1) as u8),
                        _ if e.grid().is_blocked(c) => CellChange::Free,
                        _ => CellChange::Block,
                    };
                    changes.push((c, change));
                }
                e.update_cells(&changes).unwrap();
            }
        }

        /// The path reads' branch-free least lookahead against the loop over the legal moves
        /// (`best_move`): at every free cell, after a first search and after a repair of both
        /// engines (g partly finite, partly ∞), on any movement, with and without costs, the
        /// same least value, and the moves reaching it are exactly those of that value (the
        /// first of them `best_move`'s).
        #[test]
        fn the_path_reads_least_moves_equal_the_loops(
            case in grid_case(1..20),
        ) {
            let movement = case.movement;
            let (grid, a, b, mut next) = case.problem();
            let block = random_cell(&grid, &mut next);
            let changes = if block == a || block == b { vec![] } else { vec![(block, CellChange::Block)] };
            fn check<const F: bool>(e: &Engine<F>) -> Result<(), TestCaseError> {
                for s in 0..e.cells.len() {
                    if e.cells[s] == 0 {
                        continue;
                    }
                    let (least, moves) = e.least_moves_around(s);
                    let (m, v) = e.best_move(s);
                    prop_assert_eq!(least, v);
                    if v != INF {
                        prop_assert_eq!(moves.trailing_zeros() as usize, m);
                    }
                    for k in 0..8 {
                        let t = s.wrapping_add_signed(e.offset[k]);
                        let hit = e.moves(s) >> k & 1 == 1 && v != INF && e.look_cost(s, t, k).saturating_add(e.g(t)) == v;
                        prop_assert_eq!(moves >> k & 1 == 1, hit);
                    }
                }
                Ok(())
            }
            let mut back = Engine::<false>::new(grid.clone(), movement, (b, "goal"), (a, "start")).unwrap();
            back.compute_path();
            check(&back)?;
            back.update_cells(&changes).unwrap();
            back.compute_path();
            check(&back)?;
            let mut fwd = Engine::<true>::new(grid, movement, (a, "start"), (b, "goal")).unwrap();
            fwd.compute_path();
            fwd.update_cells(&changes).unwrap();
            fwd.compute_path();
            check(&fwd)?;
        }

        /// The word-wide map build against the per-cell definition: widths around the 8- and
        /// 64-cell chunk edges, any occupancy, with and without costs.
        /// `toward`'s two exact forms agree: a root far enough away that the cosines are
        /// compared in `i128` (`|dx| + |dy| ≥ 2³¹`) in the same direction as a near one (the
        /// `i64` form) gives the same move, and that move has the largest cosine by a direct
        /// floating-point computation (to a margin: exact ties pick the first listed).
        #[test]
        fn toward_picks_the_same_move_near_and_far(
            dx in -40i64..40,
            dy in -40i64..40,
            ties in 1u32..256,
        ) {
            prop_assume!(dx != 0 || dy != 0);
            let grid = Grid2::new(5, 5).unwrap();
            let e = Engine::<false>::new(grid, Movement2::EIGHT, (Cell2::new(0, 0), "goal"), (Cell2::new(4, 4), "start")).unwrap();
            let s = e.stride * 3 + 3;
            let (x, y) = e.xy(s);
            let (x, y) = (x as i64, y as i64);
            let first = ties.trailing_zeros() as usize;
            let rest = ties & (ties - 1);
            let scale = (1i64 << 31) / (dx.abs() + dy.abs()) + 1;
            let near = e.toward(s, (x + dx, y + dy), first, rest);
            let far = e.toward(s, (x + dx * scale, y + dy * scale), first, rest);
            prop_assert_eq!(near, far);
            let cos = |m: usize| {
                let (mx, my) = (MOVE_DX[m] as f64, MOVE_DY[m] as f64);
                (mx * dx as f64 + my * dy as f64) / (mx.hypot(my) * (dx as f64).hypot(dy as f64))
            };
            for m in 0..8 {
                if ties >> m & 1 == 1 {
                    prop_assert!(cos(m) <= cos(near) + 1e-12, "move {} beats {}", m, near);
                }
            }
        }

        #[test]
        fn the_map_build_matches_the_per_cell_definition(
            width in 1u32..140,
            height in 1u32..5,
            seed in any::<u64>(),
            costs in any::<bool>(),
        ) {
            let (grid, _) = crate::grid_astar::random_grid(width, height, seed, 3, costs.then_some((5, 255)));
            let (w, h) = (width as usize, height as usize);
            let stride = w + 2;
            let n = stride * (h + 2);
            let mut cells = vec![0u8; n];
            fill_cells(&grid, &mut cells);
            let mut want = vec![0u8; n];
            for y in 0..h {
                for x in 0..w {
                    let i = y * w + x;
                    if !grid.is_blocked_index(i) {
                        want[(y + 1) * stride + x + 1] = grid.cost_index(i);
                    }
                }
            }
            prop_assert_eq!(&cells, &want);
            let mut free = vec![0u8; n];
            fill_free(&cells, w, h, &mut free);
            for p in 0..n {
                let (px, py) = (p % stride, p / stride);
                let mut bits = 0u8;
                if cells[p] != 0 {
                    for m in 0..8 {
                        let (qx, qy) = (px as isize + MOVE_DX[m], py as isize + MOVE_DY[m]);
                        bits |= u8::from(cells[qy as usize * stride + qx as usize] != 0) << m;
                    }
                }
                prop_assert_eq!(free[p], bits, "cell {} of {}x{}", p, w, h);
            }
        }
    }
}
