//! The peer that pp's voxel planners are timed against (`cargo xtask bench --voxel`): the
//! `pathfinding` crate's A* in its fastest configuration for Moving AI voxel maps.
//!
//! ```text
//! nodes      u32 indices into a copy of the grid with a blocked border one voxel thick,
//!            (x+2)×(y+2)×(z+2), so a successor needs no bounds check
//! moves      26-connected, a move legal when every voxel of its bounding box is free (the
//!            Moving AI voxel rule: no cutting)
//! costs      integers: face 10000, edge 14142, corner 17320 (√2, √3 · 10⁴ rounded down)
//! heuristic  the exact integer 3D octile distance (consistent)
//! successors a fixed array, no allocation per expansion
//! ```
//! The returned cost is recomputed exactly (1, √2, √3 per step) from the path, so it can be
//! checked against the benchmark's optimal lengths. The integer costs round √2 and √3 down,
//! so the peer may pick a path a hair longer than optimal: callers check pp's lengths only.

/// Integer step costs by the number of axes a move changes, times 10⁴ (rounded down).
const COSTS: [u32; 4] = [0, 10_000, 14_142, 17_320];

/// A voxel grid prepared for `pathfinding::directed::astar::astar`.
pub struct PeerGrid3 {
    dims: [usize; 3],
    free: Vec<bool>,
}

/// What one peer query returned.
pub struct Peer3Result {
    /// Exact length of the path found (1, √2 or √3 per step).
    pub cost: f64,
    /// Nodes expanded (successor calls, plus the goal).
    pub expanded: usize,
}

impl PeerGrid3 {
    /// Copies a grid of `dims` voxels given by `blocked(x, y, z)` into the padded layout.
    pub fn new(dims: [u32; 3], blocked: impl Fn(u32, u32, u32) -> bool) -> Self {
        let [x, y, z] = dims.map(|d| d as usize + 2);
        let mut free = vec![false; x * y * z];
        let [gx, gy, gz] = dims;
        for k in 0..gz {
            for j in 0..gy {
                for i in 0..gx {
                    free[((k as usize + 1) * y + j as usize + 1) * x + i as usize + 1] = !blocked(i, j, k);
                }
            }
        }
        PeerGrid3 { dims: [x, y, z], free }
    }

    /// The padded node index of voxel `(x, y, z)`.
    fn node(&self, (x, y, z): (u32, u32, u32)) -> u32 {
        (((z as usize + 1) * self.dims[1] + y as usize + 1) * self.dims[0] + x as usize + 1) as u32
    }

    fn coords(&self, n: u32) -> [i64; 3] {
        let n = n as usize;
        let (x, yz) = (n % self.dims[0], n / self.dims[0]);
        [x as i64, (yz % self.dims[1]) as i64, (yz / self.dims[1]) as i64]
    }

    /// Runs the peer's A* from `start` to `goal` (voxels as `(x, y, z)`); `None` when
    /// unreachable.
    pub fn astar(&self, start: (u32, u32, u32), goal: (u32, u32, u32)) -> Option<Peer3Result> {
        let (sx, sxy) = (self.dims[0] as i64, (self.dims[0] * self.dims[1]) as i64);
        let free = &self.free;
        let goal = self.node(goal);
        let gc = self.coords(goal);
        let mut expansions = 0usize;
        let successors = |&n: &u32| {
            expansions += 1;
            let n = i64::from(n);
            let f = |i: i64| free[i as usize];
            let mut out = [(0u32, 0u32); 26];
            let mut k = 0;
            for dz in -1..=1i64 {
                for dy in -1..=1i64 {
                    for dx in -1..=1i64 {
                        if (dx, dy, dz) == (0, 0, 0) {
                            continue;
                        }
                        // Every voxel of the move's bounding box: the sub-offsets of (dx, dy, dz).
                        let ok = (0..8).all(|b: i64| {
                            let (ex, ey, ez) = (dx * (b & 1), dy * ((b >> 1) & 1), dz * ((b >> 2) & 1));
                            f(n + ex + ey * sx + ez * sxy)
                        });
                        if ok {
                            let m = (n + dx + dy * sx + dz * sxy) as u32;
                            out[k] = (m, COSTS[(dx.abs() + dy.abs() + dz.abs()) as usize]);
                            k += 1;
                        }
                    }
                }
            }
            out.into_iter().take(k)
        };
        let heuristic = |&n: &u32| {
            let c = self.coords(n);
            let mut d = [0u32; 3];
            for a in 0..3 {
                d[a] = (c[a] - gc[a]).unsigned_abs() as u32;
            }
            d.sort_unstable();
            COSTS[3] * d[0] + COSTS[2] * (d[1] - d[0]) + COSTS[1] * (d[2] - d[1])
        };
        let (path, _) = pathfinding::directed::astar::astar(&self.node(start), successors, heuristic, |&n| n == goal)?;
        let cost: f64 = path
            .windows(2)
            .map(|w| {
                let (a, b) = (self.coords(w[0]), self.coords(w[1]));
                let axes = (0..3).filter(|&i| a[i] != b[i]).count();
                [0.0, 1.0, std::f64::consts::SQRT_2, 3f64.sqrt()][axes]
            })
            .sum();
        Some(Peer3Result { cost, expanded: expansions + 1 })
    }
}
