//! A* and Dijkstra specialised to 3D voxel grids: the fast path for voxel queries (Moving AI
//! voxel maps, [`Grid3`]).
//!
//! ```text
//! map    VoxelAstarMap: one byte per voxel of a copy with a blocked border one voxel thick,
//!        0 = blocked, else the cost multiplier; successors need no bounds checks
//! block  per expansion the 27 free bits of the 3×3×3 block around the voxel (nine loads of
//!        three bytes); a move is legal when every voxel of its bounding box is free (the
//!        Moving AI rule; with cutting only its target): one mask test per move
//! skip   moves into voxels the parent reaches directly at no more cost (see `skip_entry`):
//!        plain A* would find no improvement there, so expansions and parents are unchanged
//! costs  exact integers in fixed point: face S = 2^k, edge D = round(√2 · 2^k), corner
//!        T = round(√3 · 2^k), times the entered voxel's multiplier
//! h      3D octile (Manhattan for 6-connected) in the same fixed point, times the least
//!        multiplier: consistent, so f never decreases along pops
//! open   Dial's bucket queue over f in quanta of 1/64 step (`bucket_queue`), ties toward
//!        larger g exactly
//! state  VoxelSearchState: 8 bytes per voxel (generation, g, arrival move in one word),
//!        O(1) reset
//! ```
//! Costs are those of [`crate::GridGraph3`] (`|step| · multiplier` of the voxel entered), and
//! the returned [`NodePath::cost`] is summed in `f64` along the path as the generic searches sum
//! it, so costs agree with [`crate::dijkstra()`] on a [`crate::GridGraph3`] (the proptests in
//! `tests/voxel_astar.rs` check it). `k` is the largest (up to 32) for which no g can reach
//! 2⁴⁹, the room a voxel's word has: `k = min(32, 49 − bits(2 · voxels · max multiplier))`, so
//! 25 on the 8 M voxel Moving AI `Complex` map (two path costs are ordered right unless they
//! differ by less than steps / 2²⁶ of a step).

use crate::bucket_queue::BucketQueue;
use crate::{NodePath, SearchError, SearchStats, Trace};
use pp_grid::{Cell3, Connectivity3, Grid3, Movement3};
use std::cell::RefCell;
use std::rc::Rc;

/// Index of the offset `(dx, dy, dz)` (each in −1..=1) in the 3×3×3 block: `(dz + 1) · 9 +
/// (dy + 1) · 3 + (dx + 1)`. The centre is 13; a move is named by its target's index.
const fn block_index(dx: i32, dy: i32, dz: i32) -> usize {
    ((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1)) as usize
}

/// The centre of the block, and the move of the start's word: none.
const CENTRE: usize = 13;

/// Offset of block index `n`.
const fn offset(n: usize) -> (i32, i32, i32) {
    ((n % 3) as i32 - 1, ((n / 3) % 3) as i32 - 1, (n / 9) as i32 - 1)
}

/// Non-zero coordinates of block index `n` (0 for the centre).
const fn order(n: usize) -> usize {
    let (x, y, z) = offset(n);
    (x != 0) as usize + (y != 0) as usize + (z != 0) as usize
}

/// Block bits of the voxels of the bounding box of the centre and `n`, the centre left out
/// (it is the voxel being expanded, free).
const fn bounding_box(n: usize) -> u32 {
    let (dx, dy, dz) = offset(n);
    let mut mask = 0;
    let mut sub = 1;
    while sub < 8 {
        let (ex, ey, ez) = (dx * (sub & 1), dy * ((sub >> 1) & 1), dz * ((sub >> 2) & 1));
        if ex != 0 || ey != 0 || ez != 0 {
            mask |= 1 << block_index(ex, ey, ez);
        }
        sub += 1;
    }
    mask
}

/// [`bounding_box`] of every block index; the centre's can never be met (bit 31).
const BOX: [u32; 27] = {
    let mut t = [0u32; 27];
    let mut n = 0;
    while n < 27 {
        t[n] = if n == CENTRE { 1 << 31 } else { bounding_box(n) };
        n += 1;
    }
    t
};

/// Whether a move of `order` non-zero coordinates is one of `connectivity`'s.
const fn allowed(connectivity: Connectivity3, order: usize) -> bool {
    let most = match connectivity {
        Connectivity3::Six => 1,
        Connectivity3::Eighteen => 2,
        Connectivity3::TwentySix => 3,
    };
    0 < order && order <= most
}

/// Per arrival move, the moves a voxel reached by it need not relax, each with the block bits
/// that must be free for the skip to hold: `masks[k]` is tested against the free bits and, when
/// all are free, `bits[k]` joins the skip set. Unused entries have mask 0 and bit 0.
#[derive(Debug, Clone, Copy)]
struct SkipTable {
    masks: [[u32; 26]; 27],
    bits: [[u32; 26]; 27],
}

/// Whether, and under which free voxels, a voxel `u` reached from its parent `p = u − a` by
/// move `a` may skip the move `d` to `v = u + d`: when `p` reaches `v` by one legal move
/// `e = a + d` at a cost below `c(p, u) + c(u, v)`, `v`'s g was already below what `u` offers
/// when `p` was expanded (before `u`), so plain A* would not improve it. `e = 0` is `p` itself
/// (closed). Without costs `|e| < |a| + |d|` always holds (strictly: √3 < 2), with costs
/// only `|e| ≤ |d|` is sure (`c(p, u) > 0`, and both steps into `v` pay its multiplier).
/// The bounding box of `p` and `v` lies in `u`'s block; the returned mask names it (the
/// target `v` is free, as `d` is legal).
const fn skip_entry(movement: Movement3, costs: bool, a: usize, d: usize) -> Option<u32> {
    let (ax, ay, az) = offset(a);
    let (dx, dy, dz) = offset(d);
    let (ex, ey, ez) = (ax + dx, ay + dy, az + dz);
    if ex.abs() > 1 || ey.abs() > 1 || ez.abs() > 1 {
        return None;
    }
    let e = block_index(ex, ey, ez);
    if e == CENTRE {
        return Some(0);
    }
    if !allowed(movement.connectivity, order(e)) || (costs && order(d) < order(e)) {
        return None;
    }
    if movement.corner_cutting {
        return Some(0);
    }
    // The voxels p + s for the sub-offsets s of e, in u's block: −a + s.
    let mut mask = 0;
    let mut sub = 1;
    while sub < 8 {
        let (sx, sy, sz) = (ex * (sub & 1), ey * ((sub >> 1) & 1), ez * ((sub >> 2) & 1));
        mask |= 1 << block_index(sx - ax, sy - ay, sz - az);
        sub += 1;
    }
    Some(mask)
}

const fn skip_table(movement: Movement3, costs: bool) -> SkipTable {
    let mut t = SkipTable { masks: [[0; 26]; 27], bits: [[0; 26]; 27] };
    let mut a = 0;
    while a < 27 {
        if a != CENTRE && allowed(movement.connectivity, order(a)) {
            let mut k = 0;
            let mut d = 0;
            while d < 27 {
                if d != CENTRE
                    && allowed(movement.connectivity, order(d))
                    && let Some(mask) = skip_entry(movement, costs, a, d)
                {
                    t.masks[a][k] = mask;
                    t.bits[a][k] = 1 << d;
                    k += 1;
                }
                d += 1;
            }
        }
        a += 1;
    }
    t
}

/// Movement models by index, for the static tables: `connectivity · 2 + cutting`.
const MOVEMENTS: [Movement3; 6] = [
    Movement3 { connectivity: Connectivity3::Six, corner_cutting: false },
    Movement3 { connectivity: Connectivity3::Six, corner_cutting: true },
    Movement3 { connectivity: Connectivity3::Eighteen, corner_cutting: false },
    Movement3 { connectivity: Connectivity3::Eighteen, corner_cutting: true },
    Movement3 { connectivity: Connectivity3::TwentySix, corner_cutting: false },
    Movement3 { connectivity: Connectivity3::TwentySix, corner_cutting: true },
];

fn movement_index(m: Movement3) -> usize {
    let c = match m.connectivity {
        Connectivity3::Six => 0,
        Connectivity3::Eighteen => 1,
        Connectivity3::TwentySix => 2,
    };
    c * 2 + usize::from(m.corner_cutting)
}

/// The skip tables of every movement model, without (`[i][0]`) and with (`[i][1]`) costs.
static SKIP: [[SkipTable; 2]; 6] = {
    let mut t = [[SkipTable { masks: [[0; 26]; 27], bits: [[0; 26]; 27] }; 2]; 6];
    let mut i = 0;
    while i < 6 {
        t[i][0] = skip_table(MOVEMENTS[i], false);
        t[i][1] = skip_table(MOVEMENTS[i], true);
        i += 1;
    }
    t
};

/// A [`Grid3`] prepared for [`voxel_astar`] and [`voxel_dijkstra`]: its voxels with a blocked
/// border, one byte each (0 = blocked, else the cost multiplier), and the fixed-point step
/// costs. Built in O(voxels); rebuild it after the grid changes.
///
/// ```
/// use pp_graph_search::VoxelAstarMap;
/// use pp_grid::{Grid3, Movement3};
/// let grid = Grid3::new(4, 3, 2).unwrap();
/// let map = VoxelAstarMap::new(&grid, Movement3::TWENTY_SIX).unwrap();
/// assert_eq!(map.grid().dims(), [4, 3, 2]);
/// assert_eq!(map.movement(), Movement3::TWENTY_SIX);
/// assert!(map.heap_bytes() >= 6 * 5 * 4);
/// ```
#[derive(Debug, Clone)]
pub struct VoxelAstarMap {
    /// The grid it was built from (to recognise it again, see `search_cached`).
    grid: Grid3,
    /// Padded row length `x + 2` and plane size `(x + 2) · (y + 2)`.
    stride_y: usize,
    stride_z: usize,
    cells: Vec<u8>,
    movement: Movement3,
    /// Padded-index offset of each block index (the centre's is 0).
    offsets: [isize; 27],
    /// The largest cost multiplier.
    max_cost: u64,
    /// Fixed-point step lengths by order (index 0 unused): S, D, T.
    lens: [u64; 4],
    /// Heuristic step lengths: the above times the least multiplier.
    h_lens: [u64; 4],
    /// `⌈2⁶⁴ / stride_y⌉` and `⌈2⁶⁴ / (y + 2)⌉`: coordinates of a padded index by multiplies.
    row_magic: u64,
    plane_magic: u64,
    /// `y + 2`.
    rows: usize,
}

impl VoxelAstarMap {
    /// Prepares `grid` for searches under `movement`.
    ///
    /// # Errors
    /// [`SearchError::TooManyNodes`] when the padded grid has more voxels than a `u32` index
    /// can address.
    ///
    /// ```
    /// use pp_graph_search::VoxelAstarMap;
    /// use pp_grid::{Grid3, Movement3};
    /// assert!(VoxelAstarMap::new(&Grid3::new(10, 10, 10).unwrap(), Movement3::SIX).is_ok());
    /// ```
    pub fn new(grid: &Grid3, movement: Movement3) -> Result<Self, SearchError> {
        let [x, y, z] = grid.dims().map(|d| d as usize);
        let (stride_y, rows) = (x + 2, y + 2);
        let stride_z = stride_y * rows;
        let n = stride_z * (z + 2);
        if crate::state::MAX_NODES < n {
            return Err(SearchError::TooManyNodes { n_nodes: n, limit: crate::state::MAX_NODES });
        }
        let mut cells = vec![0u8; n];
        let costs = grid.has_costs();
        for k in 0..z {
            for j in 0..y {
                let from = (k * y + j) * x;
                let to = (k + 1) * stride_z + (j + 1) * stride_y + 1;
                for i in 0..x {
                    if !grid.is_blocked_index(from + i) {
                        cells[to + i] = if costs { grid.cost_index(from + i) } else { 1 };
                    }
                }
            }
        }
        let max_cost = u64::from(cells.iter().copied().max().unwrap_or(1).max(1));
        let min_cost = if costs {
            u64::from((0..grid.n_cells()).map(|i| grid.cost_index(i)).min().unwrap_or(1).max(1))
        } else {
            1
        };
        // Largest possible g or h: every voxel entered by a corner step (< 2 S) at the largest
        // multiplier; keep it below 2^G_BITS so g fits a voxel's word (and g + h fits 64 bits).
        let bound = 2 * n as u128 * u128::from(max_cost);
        let bits = 128 - bound.leading_zeros();
        let k = 32.min(G_BITS.saturating_sub(bits));
        let s = 1u64 << k;
        let lens =
            [0, s, (std::f64::consts::SQRT_2 * s as f64).round() as u64, (pp_grid::SQRT_3 * s as f64).round() as u64];
        let mut offsets = [0isize; 27];
        for (b, o) in offsets.iter_mut().enumerate() {
            let (dx, dy, dz) = offset(b);
            *o = dx as isize + dy as isize * stride_y as isize + dz as isize * stride_z as isize;
        }
        Ok(VoxelAstarMap {
            grid: grid.clone(),
            stride_y,
            stride_z,
            cells,
            movement,
            offsets,
            max_cost,
            lens,
            h_lens: lens.map(|l| l * min_cost),
            row_magic: u64::MAX / stride_y as u64 + 1,
            plane_magic: u64::MAX / rows as u64 + 1,
            rows,
        })
    }

    /// The grid the map was built from.
    #[must_use]
    pub fn grid(&self) -> &Grid3 {
        &self.grid
    }

    /// The movement model.
    #[must_use]
    pub fn movement(&self) -> Movement3 {
        self.movement
    }

    /// Bytes of heap memory held (one per padded voxel, and the grid's copy).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.cells.capacity() + self.grid.heap_bytes()
    }

    /// Padded index of an in-bounds free voxel, or the error naming it.
    fn node(&self, what: &'static str, c: Cell3) -> Result<usize, SearchError> {
        let c = self.grid.check_free(what, i64::from(c.x), i64::from(c.y), i64::from(c.z))?;
        Ok((c.z as usize + 1) * self.stride_z + (c.y as usize + 1) * self.stride_y + c.x as usize + 1)
    }

    /// `(x, y, z)` in padded coordinates.
    #[inline(always)]
    fn xyz(&self, p: usize) -> (usize, usize, usize) {
        let row = ((u128::from(self.row_magic) * p as u128) >> 64) as usize;
        let z = ((u128::from(self.plane_magic) * row as u128) >> 64) as usize;
        (p - row * self.stride_y, row - z * self.rows, z)
    }

    /// The grid's voxel index of a padded index.
    #[inline(always)]
    fn grid_index(&self, p: usize) -> usize {
        let (x, y, z) = self.xyz(p);
        let [gx, gy, _] = self.grid.dims().map(|d| d as usize);
        ((z - 1) * gy + (y - 1)) * gx + (x - 1)
    }

    /// Step cost in `f64`, as [`crate::GridGraph3`] charges it.
    fn step_cost(&self, from: usize, to: usize) -> f64 {
        let m = f64::from(self.cells[to]);
        let (a, b) = (self.xyz(from), self.xyz(to));
        let n = usize::from(a.0 != b.0) + usize::from(a.1 != b.1) + usize::from(a.2 != b.2);
        [0.0, 1.0, std::f64::consts::SQRT_2, pp_grid::SQRT_3][n] * m
    }
}

/// Reusable state of [`voxel_astar`] and [`voxel_dijkstra`]: 8 bytes per padded voxel, reset in
/// O(1) per query (a generation stamp), and the open list. Keep one per thread and map.
///
/// ```text
/// word    u64 per voxel: generation << 54 | (G_MAX − g) << 5 | move
///         generation < open → unseen this query, open → open, open + 1 → closed
///         g      fixed point, < 2⁴⁹ (the map's step length is chosen so), G_MAX = 2⁴⁹ − 1
///         move   block index of the step that reached the voxel, 13 for the start
/// ```
/// A successor at cost `g` would get the word `open << 54 | (G_MAX − g) << 5`; it improves
/// exactly when the stored word is below that (older generation, or open with a larger g).
///
/// ```
/// use pp_graph_search::VoxelSearchState;
/// assert_eq!(VoxelSearchState::BYTES_PER_NODE, 8);
/// assert_eq!(VoxelSearchState::new().heap_bytes(), 0);
/// ```
#[derive(Debug, Clone, Default)]
pub struct VoxelSearchState {
    words: Vec<u64>,
    /// Open generation of this query; closed is `open + 1`.
    open: u64,
    queue: BucketQueue,
}

/// Bits of the generation, at the top of a voxel's word.
const GEN_BITS: u32 = 10;
const GEN_SHIFT: u32 = 64 - GEN_BITS;
/// Bits of the arrival move.
const MOVE_BITS: u32 = 5;
const MOVE_MASK: u64 = (1 << MOVE_BITS) - 1;
/// Bits of g in a voxel's word.
const G_BITS: u32 = GEN_SHIFT - MOVE_BITS;
const G_MAX: u64 = (1 << G_BITS) - 1;

impl VoxelSearchState {
    /// Bytes of per-voxel state.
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

/// A* on a prepared voxel grid: a cheapest path from `start` to `goal` under the map's
/// movement (3D octile heuristic, Manhattan for 6-connected moves, scaled by the least cost
/// multiplier), ties broken toward larger `g`. The same costs as [`crate::astar()`] on a
/// [`crate::GridGraph3`]; path nodes are the grid's voxel indices.
///
/// [`SearchStats::generated`] and [`SearchStats::max_open`] count this search's own
/// insertions: successors that cannot improve (see the module notes) are never inserted.
///
/// # Complexity
/// O(voxels) pushes and pops (a bucket queue over exact integer priorities); with the
/// heuristic far fewer voxels are expanded.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is out of bounds or blocked.
///
/// # Examples
/// ```
/// use pp_graph_search::{NoTrace, VoxelAstarMap, VoxelSearchState, voxel_astar};
/// use pp_grid::{Cell3, Grid3, Movement3};
/// let mut grid = Grid3::new(3, 3, 1).unwrap();
/// grid.set_blocked(Cell3::new(1, 1, 0), true);
/// let map = VoxelAstarMap::new(&grid, Movement3::TWENTY_SIX).unwrap();
/// let mut state = VoxelSearchState::new();
/// let (path, stats) = voxel_astar(&map, Cell3::new(0, 0, 0), Cell3::new(2, 2, 0), &mut state, &mut NoTrace).unwrap();
/// assert_eq!(path.unwrap().cost, 4.0); // around the blocked voxel: no edge cutting
/// assert_eq!(stats.path_nodes, 5);
/// assert!(voxel_astar(&map, Cell3::new(1, 1, 0), Cell3::new(2, 2, 0), &mut state, &mut NoTrace).is_err());
/// ```
pub fn voxel_astar<T: Trace>(
    map: &VoxelAstarMap,
    start: Cell3,
    goal: Cell3,
    state: &mut VoxelSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    search::<true, T>(map, start, goal, state, trace)
}

/// Dijkstra on a prepared voxel grid: [`voxel_astar`] without a heuristic (ties toward
/// larger `g`), the same costs as [`crate::dijkstra()`] on a [`crate::GridGraph3`].
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is out of bounds or blocked.
///
/// # Examples
/// ```
/// use pp_graph_search::{NoTrace, VoxelAstarMap, VoxelSearchState, voxel_dijkstra};
/// use pp_grid::{Cell3, Grid3, Movement3};
/// let mut grid = Grid3::new(3, 2, 1).unwrap();
/// grid.set_cost(Cell3::new(1, 0, 0), 5).unwrap();
/// let map = VoxelAstarMap::new(&grid, Movement3::SIX).unwrap();
/// let (path, _) = voxel_dijkstra(&map, Cell3::new(0, 0, 0), Cell3::new(2, 0, 0), &mut VoxelSearchState::new(), &mut NoTrace).unwrap();
/// assert_eq!(path.unwrap().cost, 4.0); // around the cost-5 voxel
/// ```
pub fn voxel_dijkstra<T: Trace>(
    map: &VoxelAstarMap,
    start: Cell3,
    goal: Cell3,
    state: &mut VoxelSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    search::<false, T>(map, start, goal, state, trace)
}

thread_local! {
    /// The map of the last grid and movement seen by [`search_cached`] on this thread.
    static MAP: RefCell<Option<Rc<VoxelAstarMap>>> = const { RefCell::new(None) };
}

/// [`voxel_astar`] (`heuristic`) or [`voxel_dijkstra`] behind [`crate::search_grid3`]: on the
/// map cached for this thread when it was built from a grid equal to `grid` under `movement`
/// (an O(voxels / 64) comparison without costs), otherwise on a new one, which replaces it.
pub(crate) fn search_cached<T: Trace>(
    grid: &Grid3,
    movement: Movement3,
    start: Cell3,
    goal: Cell3,
    heuristic: bool,
    state: &mut VoxelSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let map =
        crate::jps::cached(&MAP, |m| m.movement == movement && &m.grid == grid, || VoxelAstarMap::new(grid, movement))?;
    if heuristic {
        voxel_astar(&map, start, goal, state, trace)
    } else {
        voxel_dijkstra(&map, start, goal, state, trace)
    }
}

fn search<const HEURISTIC: bool, T: Trace>(
    map: &VoxelAstarMap,
    start: Cell3,
    goal: Cell3,
    state: &mut VoxelSearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let s = map.node("start", start)?;
    let t = map.node("goal", goal)?;
    let costs = map.grid.has_costs();
    let cutting = map.movement.corner_cutting;
    Ok(match (map.movement.connectivity, cutting, costs) {
        // Face steps need only their target free: cutting changes nothing.
        (Connectivity3::Six, _, false) => run::<HEURISTIC, SIX, false, false, T>(map, s, t, state, trace),
        (Connectivity3::Six, _, true) => run::<HEURISTIC, SIX, false, true, T>(map, s, t, state, trace),
        (Connectivity3::Eighteen, false, false) => run::<HEURISTIC, EIGHTEEN, false, false, T>(map, s, t, state, trace),
        (Connectivity3::Eighteen, true, false) => run::<HEURISTIC, EIGHTEEN, true, false, T>(map, s, t, state, trace),
        (Connectivity3::Eighteen, false, true) => run::<HEURISTIC, EIGHTEEN, false, true, T>(map, s, t, state, trace),
        (Connectivity3::Eighteen, true, true) => run::<HEURISTIC, EIGHTEEN, true, true, T>(map, s, t, state, trace),
        (Connectivity3::TwentySix, false, false) => {
            run::<HEURISTIC, TWENTY_SIX, false, false, T>(map, s, t, state, trace)
        }
        (Connectivity3::TwentySix, true, false) => {
            run::<HEURISTIC, TWENTY_SIX, true, false, T>(map, s, t, state, trace)
        }
        (Connectivity3::TwentySix, false, true) => {
            run::<HEURISTIC, TWENTY_SIX, false, true, T>(map, s, t, state, trace)
        }
        (Connectivity3::TwentySix, true, true) => run::<HEURISTIC, TWENTY_SIX, true, true, T>(map, s, t, state, trace),
    })
}

/// Connectivities as const parameters.
const SIX: u8 = 0;
const EIGHTEEN: u8 = 1;
const TWENTY_SIX: u8 = 2;

/// Block bits of the moves of a connectivity.
const fn moves_mask(moves: u8) -> u32 {
    let most = moves as usize + 1;
    let mut mask = 0;
    let mut n = 0;
    while n < 27 {
        if n != CENTRE && order(n) <= most {
            mask |= 1 << n;
        }
        n += 1;
    }
    mask
}

// Not inlined: one call per query, and each variant shows by itself in profiles.
#[inline(never)]
fn run<const HEURISTIC: bool, const MOVES: u8, const CUTTING: bool, const COSTS: bool, T: Trace>(
    map: &VoxelAstarMap,
    s: usize,
    t: usize,
    state: &mut VoxelSearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats) {
    let n = map.cells.len();
    let cells = &map.cells[..n];
    let (sy, sz) = (map.stride_y, map.stride_z);
    let offsets = map.offsets;
    let all_moves = moves_mask(MOVES);
    let skip = &SKIP[movement_index(map.movement)][usize::from(COSTS)];
    let (tx, ty, tz) = map.xyz(t);
    let [_, hs, hd, ht] = map.h_lens;
    let h_at = |x: usize, y: usize, z: usize| -> u64 {
        if !HEURISTIC {
            return 0;
        }
        let (a, b, c) = (x.abs_diff(tx) as u64, y.abs_diff(ty) as u64, z.abs_diff(tz) as u64);
        if MOVES == SIX {
            return (a + b + c) * hs;
        }
        let lo = a.min(b).min(c);
        let hi = a.max(b).max(c);
        let mid = a + b + c - lo - hi;
        lo * ht + (mid - lo) * hd + (hi - mid) * hs
    };
    let h = |p: usize| -> u64 {
        let (x, y, z) = map.xyz(p);
        h_at(x, y, z)
    };
    let longest = map.lens[(MOVES + 1) as usize] * map.max_cost;
    // Quanta of 1/64 of a face step; open priorities lie within two of the longest steps
    // above the least (f_v = g_u + c + h_v ≤ f_u + 2c, as h changes by at most c).
    state.begin(n, map.lens[1].trailing_zeros().saturating_sub(6), 2 * longest, h(s));
    let open = state.open;
    let base = open << GEN_SHIFT | G_MAX << MOVE_BITS;
    let unseen = open << GEN_SHIFT;
    let VoxelSearchState { words, queue, .. } = state;
    let words = &mut words[..n];
    let mut stats = SearchStats::default();
    words[s] = base | CENTRE as u64;
    queue.push(h(s), 0, s as u32);
    stats.generated = 1;
    trace.generated(map.grid_index(s));
    let mut open_count = 1usize;
    let mut max_open = 1usize;
    loop {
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
        // An interior voxel of the padded map: its whole block is inside.
        assert!(sz + sy < u && u + sz + sy + 1 < n);
        // The free bits of the block, nine rows of three.
        let mut free = 0u32;
        for (r, row) in [
            u - sz - sy - 1,
            u - sz - 1,
            u - sz + sy - 1,
            u - sy - 1,
            u - 1,
            u + sy - 1,
            u + sz - sy - 1,
            u + sz - 1,
            u + sz + sy - 1,
        ]
        .into_iter()
        .enumerate()
        {
            let bits =
                u32::from(cells[row] != 0) | u32::from(cells[row + 1] != 0) << 1 | u32::from(cells[row + 2] != 0) << 2;
            free |= bits << (3 * r);
        }
        let mut legal = if CUTTING {
            free & all_moves
        } else {
            let mut legal = 0u32;
            for (b, &m) in BOX.iter().enumerate() {
                legal |= u32::from(free & m == m) << b;
            }
            legal & all_moves
        };
        let arrived = (word & MOVE_MASK) as usize;
        let mut skipped = 0u32;
        for (&m, &bit) in skip.masks[arrived].iter().zip(&skip.bits[arrived]) {
            skipped |= if free & m == m { bit } else { 0 };
        }
        legal &= !skipped;
        let (xu, yu, zu) = map.xyz(u);
        let mut generated = 0;
        while legal != 0 {
            let b = legal.trailing_zeros() as usize;
            legal &= legal - 1;
            let v = u.wrapping_add_signed(offsets[b]);
            let m = if COSTS { u64::from(cells[v]) } else { 1 };
            let gv = gu + map.lens[order(b)] * m;
            let new = base - (gv << MOVE_BITS);
            let old = words[v];
            if old < new {
                open_count += usize::from(old < unseen);
                words[v] = new | b as u64;
                let (x, y, z) = (xu + b % 3 - 1, yu + (b / 3) % 3 - 1, zu + b / 9 - 1);
                queue.push(gv + h_at(x, y, z), gv, v as u32);
                generated += 1;
                trace.generated(map.grid_index(v));
            }
        }
        stats.generated += generated;
        max_open = max_open.max(open_count);
    }
    let mut padded = vec![t];
    let mut at = t;
    while (words[at] & MOVE_MASK) as usize != CENTRE {
        at = at.wrapping_add_signed(-offsets[(words[at] & MOVE_MASK) as usize]);
        padded.push(at);
    }
    padded.reverse();
    let cost = padded.windows(2).fold(0.0, |c, w| c + map.step_cost(w[0], w[1]));
    let nodes: Vec<usize> = padded.iter().map(|&p| map.grid_index(p)).collect();
    stats.path_nodes = nodes.len();
    stats.max_open = max_open;
    (Some(NodePath { nodes, cost }), stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoTrace;

    /// Every block index's bounding box holds exactly the voxels of the sub-offsets of its
    /// offset (2^order − 1 of them, the target included).
    #[test]
    fn bounding_boxes_hold_the_sub_offsets() {
        for (n, &mask) in BOX.iter().enumerate() {
            if n == CENTRE {
                continue;
            }
            assert_eq!(mask.count_ones(), (1 << order(n)) - 1, "block index {n}");
            assert!(mask & 1 << n != 0);
        }
    }

    /// The padded coordinates by multiplies equal division and remainder.
    #[test]
    fn coordinates_match_division() {
        let map = VoxelAstarMap::new(&Grid3::new(7, 5, 3).unwrap(), Movement3::TWENTY_SIX).unwrap();
        for p in 0..map.cells.len() {
            let want = (p % 9, (p / 9) % 7, p / 63);
            assert_eq!(map.xyz(p), want, "index {p}");
        }
    }

    /// One state serves maps of different sizes, and the 10-bit generation wraps without
    /// changing answers.
    #[test]
    fn state_is_shared_and_generation_wraps() {
        let big = VoxelAstarMap::new(&Grid3::new(12, 9, 7).unwrap(), Movement3::TWENTY_SIX).unwrap();
        let small = VoxelAstarMap::new(&Grid3::new(3, 2, 2).unwrap(), Movement3::SIX).unwrap();
        let mut state = VoxelSearchState::new();
        state.open = (1 << GEN_BITS) - 7;
        for _ in 0..4 {
            let (p, _) =
                voxel_astar(&big, Cell3::new(0, 0, 0), Cell3::new(11, 8, 6), &mut state, &mut NoTrace).unwrap();
            let want = 6.0 * pp_grid::SQRT_3 + 2.0 * std::f64::consts::SQRT_2 + 3.0;
            assert!((p.unwrap().cost - want).abs() < 1e-9);
            let (p, _) =
                voxel_dijkstra(&small, Cell3::new(0, 0, 0), Cell3::new(2, 1, 1), &mut state, &mut NoTrace).unwrap();
            assert_eq!(p.unwrap().cost, 4.0);
        }
        assert!(state.open < 20, "the generation did not wrap: {}", state.open);
    }

    /// A skip entry's mask names only voxels of the block, and for a face arrival without
    /// costs 17 of the 26 moves are skippable (those stepping back or sideways).
    #[test]
    fn skip_tables_have_the_expected_shape() {
        let t = &SKIP[movement_index(Movement3::TWENTY_SIX)][0];
        let a = block_index(1, 0, 0);
        let used = t.bits[a].iter().filter(|&&b| b != 0).count();
        assert_eq!(used, 17);
        for a in 0..27 {
            for &m in &t.masks[a] {
                assert!(m < 1 << 27);
            }
        }
    }
}
