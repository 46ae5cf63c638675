//! Jump Point Search (Harabor and Grastien 2011) on 8-connected grids without corner
//! cutting, and the search loop it shares with block JPS and JPS+.
//!
//! ```text
//! movement: 8-connected, diagonal √2, a diagonal (x,y)→(x+dx,y+dy) needs (x+dx,y) and
//!           (x,y+dy) free (the Moving AI / GPPC rule); unit cell costs only
//! pruning (arrival direction d = sign(node − parent)):
//!   start             all 8 directions
//!   diagonal (dx,dy)  natural (dx,0), (0,dy), (dx,dy)            no forced neighbours:
//!                     arriving diagonally proves (x−dx,y), (x,y−dy) free
//!   straight (dx,0)   natural (dx,0); for s = ±1, when (x−dx,y+s) is blocked and
//!                     (x,y+s) free: forced (0,s) and (dx,s)
//! jump (straight)     step until blocked (no jump point), the goal, or a cell with a forced
//!                     neighbour
//! jump (diagonal)     step while the diagonal step is legal; stop at the goal or at a cell
//!                     whose straight jumps (dx,0) or (0,dy) reach a jump point
//! ```
//! This is the no-corner-cutting variant of the pruning rules (as in the JPS entry of the
//! 2012 Grid-Based Path Planning Competition): with corner cutting forbidden, a diagonal
//! arrival has no forced neighbours, and a straight one is forced where the cell behind on
//! a side is blocked but the side cell is free.
//!
//! Every edge of the jump-point graph is a straight or diagonal segment whose cost is its
//! octile length, so the octile heuristic stays consistent and closed nodes are never
//! reopened; the returned path is expanded back into every cell it crosses.

use crate::{Algorithm, JpsBlockMap, JpsPlusMap, NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2, Movement2};
use std::cell::RefCell;
use std::f64::consts::SQRT_2;
use std::rc::Rc;

/// The eight directions `(dx, dy)`, orthogonal first: bit `i` of a direction mask is
/// `DIRS[i]`.
pub(crate) const DIRS: [(i32, i32); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1)];

/// The index of `(dx, dy)` in [`DIRS`] (both components in −1..=1, not both 0).
#[inline(always)]
pub(crate) fn dir_index(dx: i32, dy: i32) -> usize {
    // Indexed by 3 (dy + 1) + (dx + 1); the centre entry (no move) is never read.
    const INDEX: [u8; 9] = [7, 3, 6, 1, 0, 0, 5, 2, 4];
    INDEX[(3 * (dy + 1) + (dx + 1)) as usize] as usize
}

/// Read-only occupancy lookups with "outside = blocked", straight on the grid's bit words.
#[derive(Clone, Copy)]
pub(crate) struct Occupancy<'a> {
    words: &'a [u64],
    width: u32,
    height: u32,
}

impl<'a> Occupancy<'a> {
    pub(crate) fn new(grid: &'a Grid2) -> Self {
        Occupancy { words: grid.blocked_words(), width: grid.width(), height: grid.height() }
    }

    /// Whether `(x, y)` is inside the grid and free.
    #[inline(always)]
    pub(crate) fn free(&self, x: i32, y: i32) -> bool {
        if (x as u32) < self.width && (y as u32) < self.height {
            let i = y as usize * self.width as usize + x as usize;
            (self.words[i >> 6] >> (i & 63)) & 1 == 0
        } else {
            false
        }
    }

    /// Whether the diagonal step from `(x, y)` by `(dx, dy)` is legal (target and both
    /// orthogonal neighbours free).
    #[inline(always)]
    pub(crate) fn diagonal_ok(&self, x: i32, y: i32, dx: i32, dy: i32) -> bool {
        self.free(x + dx, y) && self.free(x, y + dy) && self.free(x + dx, y + dy)
    }

    /// Whether a straight arrival at `(x, y)` in direction `(dx, dy)` has a forced neighbour.
    #[inline(always)]
    pub(crate) fn has_forced(&self, x: i32, y: i32, dx: i32, dy: i32) -> bool {
        if dy == 0 {
            (!self.free(x - dx, y - 1) && self.free(x, y - 1)) || (!self.free(x - dx, y + 1) && self.free(x, y + 1))
        } else {
            (!self.free(x - 1, y - dy) && self.free(x - 1, y)) || (!self.free(x + 1, y - dy) && self.free(x + 1, y))
        }
    }

    /// The directions to search from `(x, y)` reached in direction `arrival` (`None` for the
    /// start), as a bit mask over [`DIRS`].
    #[inline]
    pub(crate) fn successor_dirs(&self, x: i32, y: i32, arrival: Option<(i32, i32)>) -> u8 {
        successor_dirs_with(|x, y| self.free(x, y), x, y, arrival)
    }
}

/// [`Occupancy::successor_dirs`] over any occupancy test `free` (which must read cells
/// outside the grid as blocked): the natural and forced directions of the pruning rules.
#[inline(always)]
pub(crate) fn successor_dirs_with(free: impl Fn(i32, i32) -> bool, x: i32, y: i32, arrival: Option<(i32, i32)>) -> u8 {
    let Some((dx, dy)) = arrival else { return 0xff };
    let bit = |dx: i32, dy: i32| 1u8 << dir_index(dx, dy);
    if dx != 0 && dy != 0 {
        return bit(dx, 0) | bit(0, dy) | bit(dx, dy);
    }
    let mut mask = bit(dx, dy);
    for s in [-1, 1] {
        // (sx, sy): the side offset; (bx, by): the cell behind on that side.
        let (sx, sy, bx, by) = if dy == 0 { (0, s, -dx, s) } else { (s, 0, s, -dy) };
        if !free(x + bx, y + by) && free(x + sx, y + sy) {
            mask |= bit(sx, sy) | bit(dx + sx, dy + sy);
        }
    }
    mask
}

/// How a JPS variant finds the next jump point; the search loop is [`search`].
pub(crate) trait Jumper {
    /// The grid searched.
    fn grid(&self) -> &Grid2;

    /// From `(x, y)` move in direction `(dx, dy)`; the first jump point or `goal` reached,
    /// `None` when the ray ends at an obstacle first. `(x, y)` itself is not a candidate.
    fn jump(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)>;
}

/// A jump in direction `(dx, dy)` from `(x, y)` given the straight scan `straight(x, y, dx, dy)`
/// (first jump point or the goal along an axis, `None` at an obstacle): straight directions
/// scan once; a diagonal steps one cell at a time under the no-corner-cutting rule and stops
/// where the goal is reached or either of its two axis scans finds a jump point. Shared by
/// the cell-by-cell and the bit-parallel jumpers, which differ only in `straight`.
#[inline(always)]
pub(crate) fn jump_with(
    occ: &Occupancy<'_>,
    mut x: i32,
    mut y: i32,
    dx: i32,
    dy: i32,
    goal: (i32, i32),
    straight: impl Fn(i32, i32, i32, i32) -> Option<(i32, i32)>,
) -> Option<(i32, i32)> {
    if dx == 0 || dy == 0 {
        return straight(x, y, dx, dy);
    }
    loop {
        if !occ.diagonal_ok(x, y, dx, dy) {
            return None;
        }
        x += dx;
        y += dy;
        if (x, y) == goal || straight(x, y, dx, 0).is_some() || straight(x, y, 0, dy).is_some() {
            return Some((x, y));
        }
    }
}

/// The textbook jumps: one cell at a time.
struct CellJumper<'a> {
    grid: &'a Grid2,
    occ: Occupancy<'a>,
}

impl CellJumper<'_> {
    /// The straight scan of [`Occupancy::has_forced`] cell by cell, with the bounds and
    /// side tests hoisted out of the loop: the cell index moves by one step per cell, the
    /// two side lines' presence is fixed for the whole run, and the side cells "behind"
    /// (those of the previous cell) are carried over, so each cell reads three bits. The bit
    /// read is written out here rather than shared with [`Occupancy::free`]: routed through
    /// a shared helper the scan measured 0.80–0.90× on the Dragon Age maps.
    #[inline]
    fn straight(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        let occ = &self.occ;
        let (w, h) = (i64::from(occ.width), i64::from(occ.height));
        let blocked = |i: i64| (occ.words[(i >> 6) as usize] >> (i & 63)) & 1 == 1;
        // Along the run: position t (x or y) below `limit`, index i moving by `step`; the side
        // cells sit at i + side.0 and i + side.1 when that side line exists.
        let (mut t, limit, step, d, side, present) = if dy == 0 {
            (i64::from(x), w, i64::from(dx), i64::from(dx), (-w, w), (y > 0, i64::from(y) + 1 < h))
        } else {
            (i64::from(y), h, i64::from(dy) * w, i64::from(dy), (-1, 1), (x > 0, i64::from(x) + 1 < w))
        };
        let mut i = i64::from(y) * w + i64::from(x);
        let goal_i = i64::from(goal.1) * w + i64::from(goal.0);
        let side_blocked = |i: i64| (!present.0 || blocked(i + side.0), !present.1 || blocked(i + side.1));
        let mut behind = side_blocked(i);
        loop {
            t += d;
            i += step;
            if t < 0 || limit <= t || blocked(i) {
                return None;
            }
            let beside = side_blocked(i);
            // Forced: a side cell free whose neighbour behind it is blocked.
            if i == goal_i || (behind.0 && !beside.0) || (behind.1 && !beside.1) {
                let t = t as i32;
                return Some(if dy == 0 { (t, y) } else { (x, t) });
            }
            behind = beside;
        }
    }
}

impl Jumper for CellJumper<'_> {
    fn grid(&self) -> &Grid2 {
        self.grid
    }

    #[inline]
    fn jump(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        jump_with(&self.occ, x, y, dx, dy, goal, |x, y, dx, dy| self.straight(x, y, dx, dy, goal))
    }
}

/// Checks what every JPS variant requires of its input: a grid without per-cell costs and
/// a state that can index it.
pub(crate) fn check_grid(grid: &Grid2) -> Result<(), SearchError> {
    if grid.has_costs() {
        return Err(SearchError::BadParameter {
            name: "grid cost layer",
            value: f64::from(grid.min_cost()),
            expected: "a grid without per-cell costs (JPS, JPS+ and Theta* assume every cell costs 1; call Grid2::clear_costs or use A*)",
        });
    }
    // Coordinates are i32 in the jump loops (with room for the 64-cell scan windows).
    let side = grid.width().max(grid.height());
    if (i32::MAX as u32) / 2 < side {
        return Err(SearchError::BadParameter {
            name: "grid side",
            value: f64::from(side),
            expected: "a width and height of at most 2^30 cells for JPS, JPS+ and Theta*",
        });
    }
    crate::state::check_node_count(grid.n_cells())
}

/// Octile distance between two cells.
#[inline(always)]
pub(crate) fn octile(ax: i32, ay: i32, bx: i32, by: i32) -> f64 {
    let dx = (ax - bx).unsigned_abs();
    let dy = (ay - by).unsigned_abs();
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    f64::from(hi - lo) + SQRT_2 * f64::from(lo)
}

/// The JPS search loop over any [`Jumper`]: A* over jump points with the octile heuristic,
/// ties toward larger `g`. `start` and `goal` must be free cells of `jumper.grid()`.
pub(crate) fn search<J: Jumper, T: Trace>(
    jumper: &J,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats) {
    let grid = jumper.grid();
    let occ = Occupancy::new(grid);
    let w = grid.width() as usize;
    state.begin(grid.n_cells());
    let mut stats = SearchStats::default();
    let (s, t) = (grid.index(start), grid.index(goal));
    let (gx, gy) = (goal.x as i32, goal.y as i32);
    state.set(s, 0.0, None);
    state.push(s, octile(start.x as i32, start.y as i32, gx, gy), 0.0);
    stats.generated = 1;
    trace.generated(s);
    let mut found = false;
    while let Some(node) = state.pop_open() {
        state.close(node);
        stats.expanded += 1;
        trace.expanded(node);
        if node == t {
            found = true;
            break;
        }
        let (x, y) = ((node % w) as i32, (node / w) as i32);
        let g = state.g(node);
        let arrival = state.parent(node).map(|p| {
            let (px, py) = ((p % w) as i32, (p / w) as i32);
            ((x - px).signum(), (y - py).signum())
        });
        let mut mask = occ.successor_dirs(x, y, arrival);
        while mask != 0 {
            let (dx, dy) = DIRS[mask.trailing_zeros() as usize];
            mask &= mask - 1;
            let Some((jx, jy)) = jumper.jump(x, y, dx, dy, (gx, gy)) else { continue };
            let j = jy as usize * w + jx as usize;
            if state.is_closed(j) {
                continue;
            }
            let ng = g + octile(x, y, jx, jy);
            if ng < state.g(j) {
                state.set(j, ng, Some(node));
                state.push(j, ng + octile(jx, jy, gx, gy), ng);
                stats.generated += 1;
                trace.generated(j);
            }
        }
    }
    stats.max_open = state.max_open();
    if !found {
        return (None, stats);
    }
    let nodes = expand_chain(t, |n| state.parent(n), DivWidth::new(w));
    stats.path_nodes = nodes.len();
    (Some(NodePath { nodes, cost: state.g(t) }), stats)
}

/// Division by the grid's width without a divide instruction (Lemire, Kaser and Kurz 2019,
/// "Faster remainder by direct computation"): with `m = ⌊(2⁶⁴ − 1) / w⌋ + 1`, the quotient
/// of `i` by `w` is the high word of `m · i`, exact for all `i`, `w` < 2³² (node indices are
/// below `u32::MAX`, the search state's limit); `w = 1` wraps `m` to 0 and is the
/// identity.
#[derive(Clone, Copy)]
pub(crate) struct DivWidth {
    w: u64,
    m: u64,
}

impl DivWidth {
    pub(crate) fn new(w: usize) -> Self {
        let w = w as u64;
        DivWidth { w, m: (u64::MAX / w).wrapping_add(1) }
    }

    /// `(i % w, i / w)` as cell coordinates.
    #[inline(always)]
    pub(crate) fn xy(self, i: usize) -> (i32, i32) {
        let i = i as u64;
        let q = if self.m == 0 { i } else { ((u128::from(self.m) * u128::from(i)) >> 64) as u64 };
        ((i - q * self.w) as i32, q as i32)
    }
}

/// Expands the chain of cell indices ending at `last` (each entry's predecessor given by
/// `parent`, `None` at the first) into every cell in between, first entry first (row-major
/// indices, grid width `div`), joining consecutive entries by their canonical octile path:
/// diagonal steps first, then straight ones. Entries on a common row, column or diagonal are
/// joined by that line; the pruned search ([`crate::jps2()`]) also links a node to a
/// straight jump point found from a cell of its diagonal, which this path passes through.
///
/// Two walks of the chain: one counts the cells (a segment of `(Δx, Δy)` adds
/// `max(|Δx|, |Δy|)`), the other fills one allocation of that length from its end, so no
/// intermediate list of the chain is built and nothing is reversed.
pub(crate) fn expand_chain(last: usize, parent: impl Fn(usize) -> Option<usize>, div: DivWidth) -> Vec<usize> {
    let w = div.w as isize;
    let mut len = 1;
    let (mut at, mut xy) = (last, div.xy(last));
    while let Some(p) = parent(at) {
        let pxy = div.xy(p);
        len += (xy.0 - pxy.0).unsigned_abs().max((xy.1 - pxy.1).unsigned_abs()) as usize;
        (at, xy) = (p, pxy);
    }
    let mut out = vec![0; len];
    let mut k = len - 1;
    out[k] = last;
    let (mut at, mut xy) = (last, div.xy(last));
    while let Some(p) = parent(at) {
        let pxy = div.xy(p);
        let (dx, dy) = ((xy.0 - pxy.0) as isize, (xy.1 - pxy.1) as isize);
        let (sx, sy) = (dx.signum(), dy.signum());
        let diagonal = dx.abs().min(dy.abs());
        let (straight, step) =
            if dy.abs() < dx.abs() { (dx.abs() - diagonal, sx) } else { (dy.abs() - diagonal, sy * w) };
        // Backwards from `at`: the straight steps (the segment's last), then the diagonal
        // ones, down to `p` inclusive.
        let mut i = at as isize;
        for _ in 0..straight {
            i -= step;
            k -= 1;
            out[k] = i as usize;
        }
        for _ in 0..diagonal {
            i -= sx + sy * w;
            k -= 1;
            out[k] = i as usize;
        }
        (at, xy) = (p, pxy);
    }
    debug_assert_eq!(k, 0, "the chain's first entry lands at the path's start");
    out
}

/// Jump Point Search (Harabor and Grastien 2011): an optimal 8-connected path from `start`
/// to `goal` without corner cutting, expanding only jump points.
///
/// Computes the same cost as A* / Dijkstra under the Moving AI rule (orthogonal step 1,
/// diagonal √2, a diagonal needs both orthogonal neighbours free) while expanding far fewer
/// nodes: symmetric paths are pruned and straight runs are scanned without touching the
/// open list. The pruning and forced-neighbour rules are the no-corner-cutting variant
/// (module docs). The result uses the crate's types: [`NodePath::nodes`] is every cell of the
/// path as a row-major index (`grid.index(cell)`), start first; [`NodePath::cost`] its exact
/// length; [`SearchStats::expanded`] counts jump points expanded (and the trace sees jump
/// points only).
///
/// Input contract: a grid without per-cell costs (JPS's pruning assumes uniform cost). The
/// state is reused across queries (O(1) reset).
///
/// # Complexity
/// O(V log V) worst case like A*, where V is the number of jump points (at most the
/// number of cells); each expansion scans at most the cells of its 8 rays.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked;
/// [`SearchError::BadParameter`] when the grid has a cost layer (or a side above 2³⁰ cells);
/// [`SearchError::TooManyNodes`] past `u32::MAX - 1` cells. No path is `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{jps, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// ......
/// .####.
/// ......
/// ").unwrap();
/// let (path, stats) = jps(&grid, Cell2::new(0, 2), Cell2::new(5, 0), &mut SearchState::new(), &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert!((path.cost - 7.0).abs() < 1e-9); // around the wall: no diagonal may cut its corners
/// assert_eq!(path.nodes.len(), 8); // every cell, start and goal included
/// assert_eq!(path.nodes[0], grid.index(Cell2::new(0, 2)));
/// assert!(stats.expanded <= 6);
/// ```
pub fn jps<T: Trace>(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    check_grid(grid)?;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    let jumper = CellJumper { grid, occ: Occupancy::new(grid) };
    Ok(search(&jumper, start, goal, state, trace))
}

thread_local! {
    static BLOCK_MAP: RefCell<Option<Rc<JpsBlockMap>>> = const { RefCell::new(None) };
    static PLUS_MAP: RefCell<Option<Rc<JpsPlusMap>>> = const { RefCell::new(None) };
}

/// The map cached in `slot` when `fits` accepts it (for a grid map: built from a grid equal
/// to the query's, an O(cells / 64) comparison), otherwise a new one from `build`, which
/// replaces it. Shared by the per-thread map caches behind [`crate::search_grid2`].
pub(crate) fn cached<M>(
    slot: &'static std::thread::LocalKey<RefCell<Option<Rc<M>>>>,
    fits: impl Fn(&M) -> bool,
    build: impl FnOnce() -> Result<M, SearchError>,
) -> Result<Rc<M>, SearchError> {
    slot.with(|cell| {
        if let Some(m) = cell.borrow().as_ref().filter(|m| fits(m)) {
            return Ok(Rc::clone(m));
        }
        let m = Rc::new(build()?);
        *cell.borrow_mut() = Some(Rc::clone(&m));
        Ok(m)
    })
}

/// The [`Algorithm::UNIT_GRID2`] planners behind [`crate::search_grid2`]: checks the movement
/// model and the single goal, then runs the planner (block JPS and JPS+ on a per-thread
/// cached map of the last grid seen).
pub(crate) fn search_unit_grid2<T: Trace>(
    grid: &Grid2,
    movement: Movement2,
    start: Cell2,
    goals: &[Cell2],
    algorithm: Algorithm,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    if movement != Movement2::EIGHT {
        return Err(SearchError::UnknownName {
            what: "movement model",
            name: format!("{movement:?}"),
            expected: format!("Movement2::EIGHT (8-connected, no corner cutting) for {algorithm}"),
        });
    }
    let goal = match goals {
        [] => return Err(SearchError::NoGoal),
        [goal] => *goal,
        _ => {
            return Err(SearchError::BadParameter {
                name: "number of goals",
                value: goals.len() as f64,
                expected: "exactly one goal for jps, jps-block, jps-plus, jps2, jps2-plus, theta-star and lazy-theta-star",
            });
        }
    };
    match algorithm {
        Algorithm::JpsBlock => {
            let map = cached(&BLOCK_MAP, |m| m.grid() == grid, || JpsBlockMap::new(grid))?;
            crate::jps_block(&map, start, goal, state, trace)
        }
        Algorithm::JpsPlus => {
            let map = cached(&PLUS_MAP, |m| m.grid() == grid, || JpsPlusMap::new(grid))?;
            crate::jps_plus(&map, start, goal, state, trace)
        }
        Algorithm::Jps2 => {
            let map = cached(&BLOCK_MAP, |m| m.grid() == grid, || JpsBlockMap::new(grid))?;
            crate::jps2(&map, start, goal, state, trace)
        }
        Algorithm::Jps2Plus => {
            let map = cached(&PLUS_MAP, |m| m.grid() == grid, || JpsPlusMap::new(grid))?;
            crate::jps2_plus(&map, start, goal, state, trace)
        }
        Algorithm::ThetaStar => crate::theta_star(grid, start, goal, state, trace),
        Algorithm::LazyThetaStar => crate::lazy_theta_star(grid, start, goal, state, trace),
        _ => jps(grid, start, goal, state, trace),
    }
}

#[cfg(test)]
mod tests {
    use super::{DivWidth, expand_chain};

    /// [`expand_chain`] over a list of corners, first first. Corners may repeat (centre,
    /// target, centre), so the predecessor goes by position: each walk of the chain starts
    /// at the last corner, and reaching the first one (`None`) rewinds for the next walk.
    fn expand_segments(corners: &[usize], width: usize) -> Vec<usize> {
        let Some(&last) = corners.last() else { return Vec::new() };
        let at = std::cell::Cell::new(corners.len() - 1);
        let parent = |n: usize| {
            let i = at.get();
            assert_eq!(corners[i], n, "walked in chain order");
            if i == 0 {
                at.set(corners.len() - 1);
                return None;
            }
            at.set(i - 1);
            Some(corners[i - 1])
        };
        expand_chain(last, parent, DivWidth::new(width))
    }

    /// The cell-by-cell form: both axes step while they differ, then the longer one.
    fn stepwise(corners: &[usize], width: usize) -> Vec<usize> {
        let mut out: Vec<usize> = corners.first().copied().into_iter().collect();
        for pair in corners.windows(2) {
            let (mut x, mut y) = ((pair[0] % width) as i64, (pair[0] / width) as i64);
            let (bx, by) = ((pair[1] % width) as i64, (pair[1] / width) as i64);
            while (x, y) != (bx, by) {
                x += (bx - x).signum();
                y += (by - y).signum();
                out.push(y as usize * width + x as usize);
            }
        }
        out
    }

    #[test]
    fn expand_chain_joins_every_octant_by_its_canonical_path() {
        let w = 9;
        let centre = 4 * w + 4;
        // Every cell of a 9×9 grid from the centre and back: all octants, axes, diagonals.
        for target in 0..w * w {
            let corners = [centre, target, centre];
            let out = expand_segments(&corners, w);
            assert_eq!(out, stepwise(&corners, w), "centre -> {target} -> centre");
            let steps = (target % w).abs_diff(4).max((target / w).abs_diff(4));
            assert_eq!(out.len(), 1 + 2 * steps);
        }
        assert!(expand_segments(&[], w).is_empty());
        assert_eq!(expand_segments(&[7], w), vec![7]);
    }
}
