//! The peer that pp's grid planners are timed against: the `pathfinding` crate's A* in its
//! fastest configuration for Moving AI grids.
//!
//! ```text
//! nodes      u32 indices into a copy of the grid with a blocked border (w+2)×(h+2), so a
//!            successor needs no bounds check
//! moves      8-connected, no corner cutting (a diagonal needs both orthogonal cells free)
//! costs      integers: orthogonal 10000, diagonal 14142 (√2 · 10⁴ rounded down)
//! heuristic  integer octile 10000·max + 4142·min (exact in free space, consistent)
//! successors a fixed array, no allocation per expansion
//! ties       pathfinding breaks f ties toward larger g, as pp does
//! ```
//! The returned cost is recomputed exactly (orthogonal steps + √2 · diagonal steps) from the
//! path, so it can be checked against the benchmark's optimal lengths. Shared by the divan
//! benches and `cargo xtask bench` so both time the same peer.

/// A grid prepared for `pathfinding::directed::astar::astar`.
pub struct PeerGrid {
    stride: usize,
    free: Vec<bool>,
}

/// What one peer query returned.
pub struct PeerResult {
    /// Exact length of the path found (orthogonal steps + √2 · diagonal steps).
    pub cost: f64,
    /// Nodes expanded (successor calls, plus the goal).
    pub expanded: usize,
}

const ORTHOGONAL: u32 = 10_000;
const DIAGONAL: u32 = 14_142;

impl PeerGrid {
    /// Copies a `width × height` grid given by `blocked(x, y)` into the padded layout.
    pub fn new(width: u32, height: u32, blocked: impl Fn(u32, u32) -> bool) -> Self {
        let stride = width as usize + 2;
        let mut free = vec![false; stride * (height as usize + 2)];
        for y in 0..height {
            for x in 0..width {
                free[(y as usize + 1) * stride + x as usize + 1] = !blocked(x, y);
            }
        }
        PeerGrid { stride, free }
    }

    /// The padded node index of cell `(x, y)`.
    fn node(&self, x: u32, y: u32) -> u32 {
        ((y as usize + 1) * self.stride + x as usize + 1) as u32
    }

    /// Runs the peer's A* from `start` to `goal` (cells as `(x, y)`); `None` when unreachable.
    pub fn astar(&self, start: (u32, u32), goal: (u32, u32)) -> Option<PeerResult> {
        let stride = self.stride as i64;
        let free = &self.free;
        let goal_node = self.node(goal.0, goal.1);
        let (gx, gy) = (goal_node as i64 % stride, goal_node as i64 / stride);
        let mut expansions = 0usize;
        let successors = |&n: &u32| {
            expansions += 1;
            let n = n as i64;
            let mut out = [(0u32, 0u32); 8];
            let mut k = 0;
            let f = |i: i64| free[i as usize];
            let (r, l, d, u) = (f(n + 1), f(n - 1), f(n + stride), f(n - stride));
            for (ok, m, c) in [
                (r, n + 1, ORTHOGONAL),
                (l, n - 1, ORTHOGONAL),
                (d, n + stride, ORTHOGONAL),
                (u, n - stride, ORTHOGONAL),
                (r && d && f(n + stride + 1), n + stride + 1, DIAGONAL),
                (l && d && f(n + stride - 1), n + stride - 1, DIAGONAL),
                (r && u && f(n - stride + 1), n - stride + 1, DIAGONAL),
                (l && u && f(n - stride - 1), n - stride - 1, DIAGONAL),
            ] {
                if ok {
                    out[k] = (m as u32, c);
                    k += 1;
                }
            }
            out.into_iter().take(k)
        };
        let heuristic = |&n: &u32| {
            let (x, y) = (n as i64 % stride, n as i64 / stride);
            let (dx, dy) = ((x - gx).unsigned_abs() as u32, (y - gy).unsigned_abs() as u32);
            ORTHOGONAL * dx.max(dy) + (DIAGONAL - ORTHOGONAL) * dx.min(dy)
        };
        let (path, _) =
            pathfinding::directed::astar::astar(&self.node(start.0, start.1), successors, heuristic, |&n| {
                n == goal_node
            })?;
        let step = |w: &[u32]| w[0].abs_diff(w[1]) as usize;
        let diagonal = path.windows(2).filter(|w| step(w) != 1 && step(w) != self.stride).count();
        let orthogonal = path.len() - 1 - diagonal;
        Some(PeerResult {
            cost: orthogonal as f64 + std::f64::consts::SQRT_2 * diagonal as f64,
            expanded: expansions + 1,
        })
    }
}
