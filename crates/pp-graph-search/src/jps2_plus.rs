//! JPS+ with intermediate-node pruning (Harabor and Grastien 2014, JPS+ (P)): the pruned
//! search of [`crate::jps2()`] over the precomputed jump distances of a [`JpsPlusMap`], so a
//! straight jump is one table read and a diagonal walk hops from turning cell to turning
//! cell.
//!
//! ```text
//! diagonal (dx, dy) from c, with D = dist[c][d] (the JpsPlusMap encoding):
//!   D ≤ 0: the diagonal ends (−D legal steps, no turning cell) → stop
//!   D > 0: c ← c + D·d, a turning cell: its straight distances along (dx,0) and (0,dy) that
//!          are > 0 give jump points → successors; repeat
//! straight (dx, dy) from c, S = dist[c][d]: S > 0 → the jump point S steps away; else none
//! the goal: never looked for by the scans; the goal shortcut of the shared search loop
//!   (the canonical path to the goal clear, by hops over the stored distances) finds it
//!   first whenever a scan would (crate::jps2's PrunedJumper docs)
//! ```
//! Every successor is the one the online scans of [`crate::jps2()`] find, so both expand the
//! same nodes; only the scanning is replaced by table reads.

use crate::jps::{DIRS, Occupancy, check_grid, dir_index};
use crate::jps2::{JumpPoints, PrunedJumper, search_pruned};
use crate::{JpsPlusMap, NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2};

/// The successor directions ([`crate::jps::successor_dirs_with`]) of a cell entered by the
/// move `DIRS[k]`, by the bits of its legal first steps (bit `i`: the distance along
/// `DIRS[i]` is not 0), as `SUCCESSORS[k][legal]`.
///
/// A side cell `(x, y + s)` of a straight arrival `(dx, 0)` is free when the step toward it
/// is legal, and the cell behind it, `(x − dx, y + s)`, is blocked when, in addition, the
/// diagonal step `(−dx, s)` is illegal: that step needs `(x − dx, y)` (the cell the node was
/// entered from, free), `(x, y + s)` and `(x − dx, y + s)`. Vertical arrivals mirror it; a
/// diagonal arrival has its three natural directions only.
static SUCCESSORS: [[u8; 256]; 8] = successor_table();

const fn successor_table() -> [[u8; 256]; 8] {
    const fn bit(dx: i32, dy: i32) -> u8 {
        const INDEX: [u8; 9] = [7, 3, 6, 1, 0, 0, 5, 2, 4];
        1 << INDEX[(3 * (dy + 1) + (dx + 1)) as usize]
    }
    let mut table = [[0u8; 256]; 8];
    let mut k = 0;
    while k < 8 {
        let (dx, dy) = DIRS[k];
        let mut legal = 0;
        while legal < 256 {
            table[k][legal] = if dx != 0 && dy != 0 {
                bit(dx, 0) | bit(0, dy) | bit(dx, dy)
            } else {
                let mut mask = bit(dx, dy);
                let mut s = -1;
                while s <= 1 {
                    // (sx, sy): the side offset; (bx, by): the cell behind on that side.
                    let (sx, sy, bx, by) = if dy == 0 { (0, s, -dx, s) } else { (s, 0, s, -dy) };
                    if legal as u8 & bit(sx, sy) != 0 && legal as u8 & bit(bx, by) == 0 {
                        mask |= bit(sx, sy) | bit(dx + sx, dy + sy);
                    }
                    s += 2;
                }
                mask
            };
            legal += 1;
        }
        k += 1;
    }
    table
}

struct PlusPruned<'a> {
    map: &'a JpsPlusMap,
    occ: Occupancy<'a>,
}

impl PrunedJumper for PlusPruned<'_> {
    fn grid(&self) -> &Grid2 {
        self.map.grid()
    }

    /// The pruning rules read off the cell's own row of distances ([`SUCCESSORS`]), and the
    /// directions whose distance is ≤ 0 (they end before a jump point) left out of the live
    /// set.
    #[inline(always)]
    fn successor_dirs(&self, x: i32, y: i32, arrival: Option<(i32, i32)>) -> (u8, u8) {
        let (legal, ahead) = self.map.step_bits(x, y);
        let mask = match arrival {
            None => 0xff,
            Some((dx, dy)) => SUCCESSORS[dir_index(dx, dy)][legal as usize],
        };
        debug_assert_eq!(mask, self.occ.successor_dirs(x, y, arrival), "pruning at ({x}, {y}) after {arrival:?}");
        (mask, mask & ahead)
    }

    #[inline(always)]
    fn straight(&self, x: i32, y: i32, dx: i32, dy: i32) -> Option<(i32, i32)> {
        let d = self.map.distance(x, y, dir_index(dx, dy));
        (0 < d).then_some((x + d * dx, y + d * dy))
    }

    #[inline]
    fn diagonal(&self, mut x: i32, mut y: i32, dx: i32, dy: i32, found: &mut impl JumpPoints) {
        let (k, kx, ky) = (dir_index(dx, dy), dir_index(dx, 0), dir_index(0, dy));
        // The cell's index moves with it (by `step` per diagonal step), so each hop reads
        // the rows without recomputing an index from the coordinates.
        let w = self.map.grid().width() as isize;
        let step = dy as isize * w + dx as isize;
        let mut i = y as usize * w as usize + x as usize;
        loop {
            let d = self.map.distance_at(i, x, y, k);
            if d <= 0 {
                return;
            }
            x += d * dx;
            y += d * dy;
            i = i.wrapping_add_signed(d as isize * step);
            let (sx, sy) = (self.map.distance_at(i, x, y, kx), self.map.distance_at(i, x, y, ky));
            if 0 < sx {
                found.found(x + sx * dx, y);
            }
            if 0 < sy {
                found.found(x, y + sy * dy);
            }
        }
    }

    #[inline]
    fn visible(&self, x: i32, y: i32, goal: (i32, i32)) -> bool {
        let (dx, dy) = ((goal.0 - x).signum(), (goal.1 - y).signum());
        let diagonal = (goal.0 - x).abs().min((goal.1 - y).abs());
        let Some((x, y)) = self.reach(x, y, dx, dy, diagonal) else { return false };
        let (sx, sy) = if goal.0 == x { (0, dy) } else { (dx, 0) };
        self.reach(x, y, sx, sy, (goal.0 - x).abs().max((goal.1 - y).abs())).is_some()
    }
}

impl PlusPruned<'_> {
    /// The cell `steps` legal steps along `(dx, dy)` from `(x, y)`, hopping over jump points
    /// by the stored distances; `None` when an obstacle (or an illegal diagonal step) comes
    /// first.
    #[inline]
    fn reach(&self, mut x: i32, mut y: i32, dx: i32, dy: i32, mut steps: i32) -> Option<(i32, i32)> {
        if steps == 0 {
            return Some((x, y));
        }
        let k = dir_index(dx, dy);
        loop {
            let d = self.map.distance(x, y, k);
            if steps <= d.abs() {
                return Some((x + steps * dx, y + steps * dy));
            }
            if d <= 0 {
                return None;
            }
            (x, y, steps) = (x + d * dx, y + d * dy, steps - d);
        }
    }
}

/// JPS+ with intermediate-node pruning, JPS+ (P) of Harabor and Grastien (2014): the search
/// of [`crate::jps2()`] over a [`JpsPlusMap`] of precomputed jump distances, so straight
/// jumps are O(1) and diagonals hop between turning cells (module docs).
///
/// Same contract and results as [`crate::jps2()`] (same expansions): an optimal 8-connected
/// path without corner cutting, [`NodePath::nodes`] every cell of it (row-major indices),
/// [`NodePath::cost`] its exact length, [`SearchStats::expanded`] the nodes expanded.
///
/// # Complexity
/// O(V log V) for V straight jump points; a diagonal costs O(1) per turning cell on it;
/// preprocessing O(cells) once per map.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked. No path is
/// `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{jps2_plus, JpsPlusMap, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .#...
/// ...#.
/// ").unwrap();
/// let map = JpsPlusMap::new(&grid).unwrap();
/// let (path, _) = jps2_plus(&map, Cell2::new(0, 3), Cell2::new(2, 2), &mut SearchState::new(), &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert_eq!(path.cost, 3.0); // (1, 3) → (2, 2) would cut the corner of (1, 2)
/// let cells: Vec<Cell2> = path.nodes.iter().map(|&n| grid.cell(n)).collect();
/// assert_eq!(cells, [Cell2::new(0, 3), Cell2::new(1, 3), Cell2::new(2, 3), Cell2::new(2, 2)]);
/// ```
pub fn jps2_plus<T: Trace>(
    map: &JpsPlusMap,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let grid = map.grid();
    check_grid(grid)?;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    let jumper = PlusPruned { map, occ: Occupancy::new(grid) };
    Ok(search_pruned(&jumper, start, goal, state, trace))
}
