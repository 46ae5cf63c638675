//! Jump Point Search with intermediate-node pruning (Harabor and Grastien 2014, "Improving
//! Jump Point Search", JPS (B+P)): block JPS whose diagonal jump points never enter the open
//! list, and the search loop it shares with the precomputed variant ([`crate::jps2_plus()`]).
//!
//! ```text
//! plain JPS, expanding n, diagonal d = (dx, dy):
//!   n ─d─ c1 ─d─ c2 ─d─ j          j: a diagonal cell whose straight scan (dx,0) or (0,dy)
//!                      └─(dx,0)─ s     reaches a jump point s; j is pushed, expanded later,
//!                                      and only then s is pushed, with j as its parent
//! pruned (this file), expanding n:
//!   walk the whole diagonal c1, c2, ... while the step is legal; at every cell run both
//!   straight scans; every jump point s found is a successor of n itself:
//!     g(s) = g(n) + octile(n, s)      (the diagonal to the turning cell, then straight)
//!   diagonal cells are never pushed; the scans do not look for the goal (below)
//! goal shortcut: when the goal's direction (its octant's diagonal, or its axis) is among
//!   n's successor directions and the canonical path n → goal is clear, the goal is n's only
//!   successor: g(n) + octile(n, goal) = f(n) is the least f open, so it is popped next
//! arrival direction at s from its parent p: the last move of the canonical octile path
//!   |Δx| = |Δy|  diagonal (sign Δx, sign Δy)        (only the goal is reached so)
//!   |Δx| > |Δy|  (sign Δx, 0)     |Δx| < |Δy|  (0, sign Δy)
//! ```
//! Pruning and forced neighbours are those of [`crate::jps()`] (no corner cutting), applied
//! to that arrival direction; since every pushed node except the start and the goal is
//! reached by a straight last move, its successor set is what plain JPS computes for it.
//! The jump-point graph's edges are canonical octile paths of octile length, so the octile
//! heuristic stays consistent and closed nodes are never reopened. Compared with plain JPS
//! the open list holds roughly half the nodes on game maps (no diagonal jump points), at the
//! price of scanning a diagonal past the first turning cell in one expansion.

use crate::jps::{DIRS, DivWidth, check_grid, dir_index, expand_chain, octile, successor_dirs_with};
use crate::{JpsBlockMap, NodePath, SearchError, SearchState, SearchStats, Trace};
use pp_grid::{Cell2, Grid2};

/// How a pruned JPS variant scans; the search loop is [`search_pruned`].
///
/// No scan looks for the goal: whenever a scan in a successor direction `d` of a node `n`
/// would reach the goal, the goal's direction from `n` is `d` (the goal lies on `d`'s ray,
/// or on a straight scan from a cell of `d`'s diagonal, inside `d`'s octant) and the
/// canonical octile path to it is the scanned one, so the goal shortcut of the search loop
/// (`visible`) has already made the goal `n`'s only successor.
pub(crate) trait PrunedJumper {
    /// The grid searched.
    fn grid(&self) -> &Grid2;

    /// The successor directions of the free cell `(x, y)` reached by the move `arrival`
    /// (`None`: the start), a mask over [`DIRS`] ([`successor_dirs_with`]), and the subset
    /// of them whose scans can find a jump point (a jumper that knows, from what it reads
    /// anyway, that a direction ends before any jump point may leave it out; the goal test
    /// uses the whole mask).
    fn successor_dirs(&self, x: i32, y: i32, arrival: Option<(i32, i32)>) -> (u8, u8);

    /// The straight jump from `(x, y)` along the axis direction `(dx, dy)`: the first jump
    /// point, `None` at an obstacle.
    fn straight(&self, x: i32, y: i32, dx: i32, dy: i32) -> Option<(i32, i32)>;

    /// Walks the diagonal `(dx, dy)` from `(x, y)` while the step is legal and calls `found`
    /// with every straight jump point reached from a diagonal cell along `(dx, 0)` or
    /// `(0, dy)`.
    fn diagonal(&self, x: i32, y: i32, dx: i32, dy: i32, found: &mut impl JumpPoints);

    /// Whether the canonical octile path from `(x, y)` to `goal` (its diagonal steps first,
    /// all legal, then its straight cells, all free) is clear; `goal` ≠ `(x, y)`.
    fn visible(&self, x: i32, y: i32, goal: (i32, i32)) -> bool;
}

/// The last move of the canonical octile path (diagonal first, then straight) from `p` to
/// `(x, y)`: the arrival direction for pruning.
#[inline(always)]
fn last_move(px: i32, py: i32, x: i32, y: i32) -> (i32, i32) {
    let (ax, ay) = ((x - px).abs(), (y - py).abs());
    let (sx, sy) = ((x - px).signum(), (y - py).signum());
    if ax == ay {
        (sx, sy)
    } else if ay < ax {
        (sx, 0)
    } else {
        (0, sy)
    }
}

/// Where a diagonal walk reports the jump points it finds ([`PrunedJumper::diagonal`]).
pub(crate) trait JumpPoints {
    /// The jump point `(x, y)` is a successor of the node being expanded.
    fn found(&mut self, x: i32, y: i32);
}

/// What relaxing a successor of the node being expanded needs, with the relaxation forced
/// inline, so each scan that finds a jump point runs it in place (as a closure it stayed a
/// call, with its captures read through a pointer, at each of the scans' call sites).
struct Successor<'a, T: Trace> {
    state: &'a mut SearchState,
    stats: &'a mut SearchStats,
    trace: &'a mut T,
    w: usize,
    node: usize,
    g: f64,
    x: i32,
    y: i32,
    gx: i32,
    gy: i32,
}

impl<T: Trace> JumpPoints for Successor<'_, T> {
    /// Reaches `(jx, jy)` from the node at `g + octile`; pushes it when that is better.
    #[inline(always)]
    fn found(&mut self, jx: i32, jy: i32) {
        let j = jy as usize * self.w + jx as usize;
        let ng = self.g + octile(self.x, self.y, jx, jy);
        if self.state.relax(j, ng, self.node) {
            self.state.push(j, ng + octile(jx, jy, self.gx, self.gy), ng);
            self.stats.generated += 1;
            self.trace.generated(j);
        }
    }
}

/// The pruned JPS search loop over any [`PrunedJumper`]: A* over the straight jump points
/// with the octile heuristic, ties toward larger `g`. `start` and `goal` must be free cells
/// of `jumper.grid()`.
pub(crate) fn search_pruned<J: PrunedJumper, T: Trace>(
    jumper: &J,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats) {
    let grid = jumper.grid();
    let w = grid.width() as usize;
    let div = DivWidth::new(w);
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
        let (x, y) = div.xy(node);
        let g = state.g(node);
        let arrival = state.parent(node).map(|p| {
            let (px, py) = div.xy(p);
            last_move(px, py, x, y)
        });
        let (mask, mut live) = jumper.successor_dirs(x, y, arrival);
        // The goal's direction: its octant's diagonal, or the axis it lies on.
        let to_goal = dir_index((gx - x).signum(), (gy - y).signum());
        let mut successor =
            Successor { state: &mut *state, stats: &mut stats, trace: &mut *trace, w, node, g, x, y, gx, gy };
        if (mask >> to_goal) & 1 == 1 && jumper.visible(x, y, (gx, gy)) {
            // The goal is reached at f = f(node), the least f open: it is popped next
            // and no other successor of this node can matter.
            successor.found(gx, gy);
            continue;
        }
        while live != 0 {
            let (dx, dy) = DIRS[live.trailing_zeros() as usize];
            live &= live - 1;
            if dx == 0 || dy == 0 {
                if let Some((jx, jy)) = jumper.straight(x, y, dx, dy) {
                    successor.found(jx, jy);
                }
            } else {
                jumper.diagonal(x, y, dx, dy, &mut successor);
            }
        }
    }
    stats.max_open = state.max_open();
    if !found {
        return (None, stats);
    }
    let nodes = expand_chain(t, |n| state.parent(n), div);
    stats.path_nodes = nodes.len();
    (Some(NodePath { nodes, cost: state.g(t) }), stats)
}

/// The online jumper: straight runs by the 64-cell scans of a [`JpsBlockMap`], diagonals
/// cell by cell on its padded rows (no bounds tests).
struct BlockPruned<'a> {
    map: &'a JpsBlockMap,
}

impl PrunedJumper for BlockPruned<'_> {
    fn grid(&self) -> &Grid2 {
        self.map.grid()
    }

    #[inline(always)]
    fn successor_dirs(&self, x: i32, y: i32, arrival: Option<(i32, i32)>) -> (u8, u8) {
        let mask = successor_dirs_with(|x, y| self.map.free(x, y), x, y, arrival);
        (mask, mask)
    }

    #[inline(always)]
    fn straight(&self, x: i32, y: i32, dx: i32, dy: i32) -> Option<(i32, i32)> {
        self.map.straight_to(x, y, dx, dy, None)
    }

    #[inline]
    fn diagonal(&self, x: i32, y: i32, dx: i32, dy: i32, found: &mut impl JumpPoints) {
        match (dx, dy) {
            (1, 1) => self.map.diagonal_scans::<1, 1>(x, y, found),
            (-1, 1) => self.map.diagonal_scans::<-1, 1>(x, y, found),
            (1, -1) => self.map.diagonal_scans::<1, -1>(x, y, found),
            _ => self.map.diagonal_scans::<-1, -1>(x, y, found),
        }
    }

    #[inline]
    fn visible(&self, mut x: i32, mut y: i32, goal: (i32, i32)) -> bool {
        let (dx, dy) = ((goal.0 - x).signum(), (goal.1 - y).signum());
        for _ in 0..(goal.0 - x).abs().min((goal.1 - y).abs()) {
            if !self.map.diagonal_ok(x, y, dx, dy) {
                return false;
            }
            x += dx;
            y += dy;
        }
        (x, y) == goal || self.map.line_free(x, y, goal)
    }
}

/// Jump Point Search with intermediate-node pruning, JPS (B+P) of Harabor and Grastien
/// (2014): block JPS ([`crate::jps_block()`]) that generates the straight jump points found
/// along a diagonal as successors of the node the diagonal starts from, so diagonal jump
/// points never enter the open list (module docs).
///
/// Same contract as [`crate::jps()`]: an optimal 8-connected path without corner cutting,
/// [`NodePath::nodes`] every cell of it (row-major indices, start first), [`NodePath::cost`] its
/// exact length; [`SearchStats::expanded`] counts the nodes expanded, which are the start,
/// straight jump points and the goal (about half of plain JPS's count on game maps).
///
/// # Complexity
/// O(V log V) for V straight jump points; an expansion scans its diagonals to their ends,
/// with two O(length / 63) straight scans per diagonal cell.
///
/// # Errors
/// [`SearchError::Grid`] when `start` or `goal` is outside the grid or blocked. No path is
/// `Ok((None, _))`.
///
/// # Examples
/// ```
/// use pp_graph_search::{jps_block, jps2, JpsBlockMap, NoTrace, SearchState};
/// use pp_grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("\
/// ..........
/// .......#..
/// ..........
/// ..#.......
/// ..........
/// ").unwrap();
/// let map = JpsBlockMap::new(&grid).unwrap();
/// let mut state = SearchState::new();
/// let (s, t) = (Cell2::new(0, 0), Cell2::new(9, 4));
/// let (path, stats) = jps2(&map, s, t, &mut state, &mut NoTrace).unwrap();
/// let path = path.unwrap();
/// assert!((path.cost - (5.0 + 4.0 * 2f64.sqrt())).abs() < 1e-9);
/// assert_eq!(path.nodes.len(), 10); // every cell, start and goal included
/// let (_, block) = jps_block(&map, s, t, &mut state, &mut NoTrace).unwrap();
/// assert!(stats.expanded <= block.expanded);
/// ```
pub fn jps2<T: Trace>(
    map: &JpsBlockMap,
    start: Cell2,
    goal: Cell2,
    state: &mut SearchState,
    trace: &mut T,
) -> Result<(Option<NodePath>, SearchStats), SearchError> {
    let grid = map.grid();
    check_grid(grid)?;
    let start = grid.check_free("start", i64::from(start.x), i64::from(start.y))?;
    let goal = grid.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    Ok(search_pruned(&BlockPruned { map }, start, goal, state, trace))
}

#[cfg(test)]
mod tests {
    use crate::jps::DivWidth;

    #[test]
    fn div_width_is_exact_division() {
        let widths = [1usize, 2, 3, 7, 512, 768, 1000, 65_535, 65_536, 1 << 30, (1 << 31) - 1];
        let indices = [0usize, 1, 2, 511, 512, 513, 589_823, 1 << 31, u32::MAX as usize - 2, u32::MAX as usize - 1];
        for &w in &widths {
            let d = DivWidth::new(w);
            for &i in &indices {
                let (x, y) = ((i % w) as i32, (i / w) as i32);
                assert_eq!(d.xy(i), (x, y), "{i} / {w}");
            }
        }
    }
}
