//! JPS+ (Harabor and Grastien 2014, "Improving Jump Point Search"; Rabin and Silva 2015):
//! Jump Point Search with every jump distance precomputed, so a jump is O(1).
//!
//! ```text
//! per free cell c and direction d (the 8 of DIRS), a distance dist[c][d]:
//!   dist > 0   the cell dist steps away along d is a jump point (every step legal)
//!   dist ≤ 0   −dist legal steps are possible before an obstacle, no jump point among them
//! straight d:  next = c + d; 0 if next is blocked; 1 if next has a forced neighbour
//!              (arriving in direction d); else dist[next][d] ± 1 (away from 0)
//! diagonal d:  0 if the step c → c + d is illegal (no corner cutting); 1 if next's
//!              straight distances along d's two components are > 0; else dist[next][d] ± 1
//! query-time goal bounding (the goal is unknown while preprocessing):
//!   straight: the goal on the ray within |dist| steps is returned instead
//!   diagonal: with the goal in d's quadrant at k = min(|Δx|, |Δy|) ≤ |dist| steps,
//!             the cell k diagonal steps away (aligned with the goal) is returned as a
//!             jump point; it reaches the goal, or resumes the diagonal, when expanded
//! ```
//! storage: 8 × i16 per cell (16 bytes, one aligned half cache line); a distance beyond
//!   ±32767 is stored as CHAIN (i16::MIN): 32767 legal steps along d without a jump point,
//!   continue reading at c + 32767·d (along a run the distance changes by one per step, so
//!   dist[c] = sign(v)·(32767 + |v|) for v = dist[c + 32767·d]); only lines longer than 32767
//!   cells chain
//! The diagonal target jump point adds at most one node per diagonal that passes the goal's
//! row or column, so JPS+ can expand a few more nodes than [`crate::jps()`]; it remains optimal
//! because every added node is a point of a legal straight/diagonal segment whose successors
//! include the rest of that segment.

use crate::jps::{DIRS, Jumper, Occupancy, check_grid, dir_index, search};
use crate::{NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2};

/// The preprocessed grid of JPS+: eight jump distances per cell.
///
/// Building it is O(cells) (eight sweeps); memory is 16 bytes per cell plus a copy of the
/// grid. Build it once per map and reuse it; rebuild after any change to the grid.
///
/// ```
/// use pp_graph_search::JpsPlusMap;
/// use pp_grid::Grid2;
/// let map = JpsPlusMap::new(&Grid2::from_ascii("....\n.#..\n").unwrap()).unwrap();
/// assert_eq!(map.grid().n_blocked(), 1);
/// assert!(map.heap_bytes() >= 8 * 16);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JpsPlusMap {
    grid: Grid2,
    dist: Vec<[i16; 8]>,
}

/// The stored value that continues a distance past [`LINK`] steps (module docs).
const CHAIN: i16 = i16::MIN;
/// Steps covered by one [`CHAIN`] entry.
const LINK: i32 = i16::MAX as i32;

impl JpsPlusMap {
    /// Precomputes the jump distances of `grid` (copied) for [`jps_plus`].
    ///
    /// # Errors
    /// [`SearchError::BadParameter`] when the grid has a cost layer (JPS assumes unit
    /// costs); [`SearchError::TooManyNodes`] past `u32::MAX - 1` cells.
    ///
    /// ```
    /// use pp_graph_search::JpsPlusMap;
    /// use pp_grid::{Cell2, Grid2};
    /// let mut g = Grid2::new(3, 3).unwrap();
    /// g.set_cost(Cell2::new(0, 0), 4).unwrap();
    /// assert!(JpsPlusMap::new(&g).is_err());
    /// ```
    pub fn new(grid: &Grid2) -> Result<Self, SearchError> {
        check_grid(grid)?;
        let occ = Occupancy::new(grid);
        let (w, h) = (grid.width() as i32, grid.height() as i32);
        let mut dist = vec![[0i32; 8]; grid.n_cells()];
        let at = |x: i32, y: i32| y as usize * w as usize + x as usize;
        let extend = |d: i32| if 0 < d { d + 1 } else { d - 1 };
        // Straight directions: sweep each line against the direction of travel.
        for (k, &(dx, dy)) in DIRS[..4].iter().enumerate() {
            let (xs, ys) = (sweep(w, dx), sweep(h, dy));
            for &y in &ys {
                for &x in &xs {
                    let (nx, ny) = (x + dx, y + dy);
                    dist[at(x, y)][k] = if !occ.free(nx, ny) {
                        0
                    } else if occ.has_forced(nx, ny, dx, dy) {
                        1
                    } else {
                        extend(dist[at(nx, ny)][k])
                    };
                }
            }
        }
        // Diagonals: the next cell's straight distances are final, sweep against dy.
        for (k, &(dx, dy)) in DIRS.iter().enumerate().skip(4) {
            let (kx, ky) = (dir_index(dx, 0), dir_index(0, dy));
            for &y in &sweep(h, dy) {
                for x in 0..w {
                    let (nx, ny) = (x + dx, y + dy);
                    dist[at(x, y)][k] = if !occ.diagonal_ok(x, y, dx, dy) {
                        0
                    } else {
                        let next = &dist[at(nx, ny)];
                        if 0 < next[kx] || 0 < next[ky] { 1 } else { extend(next[k]) }
                    };
                }
            }
        }
        let dist =
            dist.iter().map(|d| d.map(|v| i16::try_from(v).ok().filter(|&v| v != CHAIN).unwrap_or(CHAIN))).collect();
        Ok(JpsPlusMap { grid: grid.clone(), dist })
    }

    /// The grid this map was built from.
    #[must_use]
    pub fn grid(&self) -> &Grid2 {
        &self.grid
    }

    /// The jump distance from `(x, y)` along direction `k` of [`DIRS`] (module docs: > 0 a
    /// jump point that many steps away, ≤ 0 that many legal steps and no jump point).
    #[inline(always)]
    pub(crate) fn distance(&self, x: i32, y: i32, k: usize) -> i32 {
        let d = self.dist[y as usize * self.grid.width() as usize + x as usize][k];
        if d == CHAIN { self.chained(x, y, k) } else { i32::from(d) }
    }

    /// The free cell `(x, y)`'s eight stored distances (indexed as [`DIRS`]), as bits: which
    /// are not 0 (the first step along that direction is legal) and which may give a jump
    /// point (> 0, or [`CHAIN`], whose sign is only known further on). One read of the
    /// cell's 16-byte row, the one its jumps read next.
    #[inline(always)]
    pub(crate) fn step_bits(&self, x: i32, y: i32) -> (u8, u8) {
        let row = &self.dist[y as usize * self.grid.width() as usize + x as usize];
        let (mut legal, mut ahead) = (0u8, 0u8);
        for (k, &d) in row.iter().enumerate() {
            legal |= u8::from(d != 0) << k;
            // d > 0 or d = CHAIN (i16::MIN): exactly those with d − 1 ≥ 0 in wrapping i16.
            ahead |= u8::from(0 <= d.wrapping_sub(1)) << k;
        }
        (legal, ahead)
    }

    /// [`JpsPlusMap::distance`] of the cell `(x, y)` whose row-major index `i` the caller
    /// already has.
    #[inline(always)]
    pub(crate) fn distance_at(&self, i: usize, x: i32, y: i32, k: usize) -> i32 {
        let d = self.dist[i][k];
        if d == CHAIN { self.chained(x, y, k) } else { i32::from(d) }
    }

    /// [`JpsPlusMap::distance`] through [`CHAIN`] entries (lines over 32767 cells only).
    #[cold]
    fn chained(&self, mut x: i32, mut y: i32, k: usize) -> i32 {
        let (dx, dy) = DIRS[k];
        let mut skipped = 0;
        loop {
            let d = self.dist[y as usize * self.grid.width() as usize + x as usize][k];
            if d != CHAIN {
                let d = i32::from(d);
                return if 0 < d { d + skipped } else { d - skipped };
            }
            skipped += LINK;
            x += LINK * dx;
            y += LINK * dy;
        }
    }

    /// Bytes of heap memory held (the distance table and the grid copy).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.dist.len() * std::mem::size_of::<[i16; 8]>() + self.grid.heap_bytes()
    }
}

/// Coordinates `0..n` in the order that visits `c + step` before `c`.
fn sweep(n: i32, step: i32) -> Vec<i32> {
    if 0 < step { (0..n).rev().collect() } else { (0..n).collect() }
}

struct PlusJumper<'a> {
    map: &'a JpsPlusMap,
}

impl Jumper for PlusJumper<'_> {
    fn grid(&self) -> &Grid2 {
        &self.map.grid
    }

    #[inline]
    fn jump(&self, x: i32, y: i32, dx: i32, dy: i32, goal: (i32, i32)) -> Option<(i32, i32)> {
        let d = self.map.distance(x, y, dir_index(dx, dy));
        let reach = d.abs();
        // Steps to the goal along each axis of the direction (> 0: ahead).
        let (ax, ay) = ((goal.0 - x) * dx, (goal.1 - y) * dy);
        if dx == 0 || dy == 0 {
            let (along, across) = if dy == 0 { (ax, goal.1 - y) } else { (ay, goal.0 - x) };
            if across == 0 && 0 < along && along <= reach {
                return Some(goal);
            }
        } else if 0 < ax && 0 < ay {
            let k = ax.min(ay);
            if k <= reach {
                return Some((x + k * dx, y + k * dy));
            }
        }
        (0 < d).then_some((x + d * dx, y + d * dy))
    }
}

/// JPS+ : Jump Point Search over a [`JpsPlusMap`] of precomputed jump distances, so every
/// jump costs O(1) instead of a scan.
///
/// Same contract and results as [`crate::jps()`]: an optimal 8-connected path without corner
/// cutting, [`NodePath::nodes`] every cell of it (row-major indices), [`NodePath::cost`] its exact
/// length, [`SearchStats::expanded`] the jump points expanded (which may include the
/// goal-aligned points of the module docs, so it can exceed plain JPS's count by a few).
///
/// # Complexity
/// O(V log V) for V jump points, O(1) per jump; preprocessing O(cells) once per map.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked. No path is
/// `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{jps_plus, JpsPlusMap, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .#...
/// ...#.
/// ").unwrap();
/// let map = JpsPlusMap::new(&grid).unwrap();
/// let (path, _) = jps_plus(&map, Cell2::new(0, 3), Cell2::new(2, 2), &mut SearchState::new(), &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert_eq!(path.cost, 3.0); // (1, 3) → (2, 2) would cut the corner of (1, 2)
/// let cells: Vec<Cell2> = path.nodes.iter().map(|&n| grid.cell(n)).collect();
/// assert_eq!(cells, [Cell2::new(0, 3), Cell2::new(1, 3), Cell2::new(2, 3), Cell2::new(2, 2)]);
/// ```
pub fn jps_plus<T: Trace>(
    map: &JpsPlusMap,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let grid = &map.grid;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    Ok(search(&PlusJumper { map }, start, goal, state, trace))
}
