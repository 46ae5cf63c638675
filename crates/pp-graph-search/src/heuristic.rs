//! Heuristics: distance metrics as unit types, and the per-node estimates searches call.
//!
//! ```text
//! dx, dy, dz ≥ 0 are absolute coordinate differences; a ≥ b ≥ c the sorted ones
//! Manhattan  dx + dy + dz
//! Euclidean  √(dx² + dy² + dz²)
//! Octile     2D: max + (√2 − 1)·min;  3D: a + (√2 − 1)·b + (√3 − √2)·c
//! Chebyshev  max(dx, dy, dz)
//! Zero       0
//! ```
//!
//! Admissible (never above the true cost) and consistent, on grids whose every step costs
//! its length times a cell cost ≥ `min_cost`, once multiplied by `min_cost`:
//!
//! | heuristic | 2D Four | 2D Eight | 3D Six | 3D Eighteen | 3D TwentySix |
//! |-----------|---------|----------|--------|-------------|--------------|
//! | Manhattan | yes (exact in free space) | no | yes | no | no |
//! | Euclidean | yes | yes | yes | yes | yes |
//! | Octile    | yes | yes (exact in free space) | yes | yes | yes (exact in free space) |
//! | Chebyshev | yes | yes | yes | yes | yes |
//! | Zero      | yes | yes | yes | yes | yes |
//!
//! Corner cutting does not change the table: it only adds or removes diagonal moves whose
//! cost is still their length.

use pp_grid::{Connectivity2, Connectivity3, Movement2, Movement3};
use std::f64::consts::SQRT_2;

/// A distance metric over grid coordinate differences, used as an A* heuristic.
///
/// ```
/// use pp_graph_search::{Heuristic, Octile, Manhattan};
/// use pp_grid::Movement2;
/// assert!((Octile.distance2(3.0, 1.0) - (2.0 + 2f64.sqrt())).abs() < 1e-12);
/// assert!(!Manhattan.is_admissible2(Movement2::EIGHT));
/// ```
pub trait Heuristic: Copy + std::fmt::Debug {
    /// The kebab-case name (`manhattan`, `euclidean`, `octile`, `chebyshev`, `zero`).
    const NAME: &'static str;

    /// Distance for absolute differences `dx, dy ≥ 0` (in cells).
    fn distance2(&self, dx: f64, dy: f64) -> f64;

    /// Distance for absolute differences `dx, dy, dz ≥ 0` (in voxels).
    fn distance3(&self, dx: f64, dy: f64, dz: f64) -> f64;

    /// Whether the metric is admissible (and consistent) under a 2D movement model.
    fn is_admissible2(&self, movement: Movement2) -> bool;

    /// Whether the metric is admissible (and consistent) under a 3D movement model.
    fn is_admissible3(&self, movement: Movement3) -> bool;
}

/// `dx + dy (+ dz)`: the exact free-space distance of 4- and 6-connected grids; inadmissible
/// with diagonal moves.
///
/// ```
/// use pp_graph_search::{Heuristic, Manhattan};
/// assert_eq!(Manhattan.distance2(3.0, 4.0), 7.0);
/// assert!(Manhattan.is_admissible2(pp_grid::Movement2::FOUR));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Manhattan;

/// `√(dx² + dy² (+ dz²))`: admissible under every movement model.
///
/// ```
/// use pp_graph_search::{Euclidean, Heuristic};
/// assert_eq!(Euclidean.distance2(3.0, 4.0), 5.0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Euclidean;

/// Octile distance: the exact free-space distance of 8-connected grids (2D) and of
/// 26-connected grids (3D: `a + (√2 − 1)·b + (√3 − √2)·c` for sorted differences
/// `a ≥ b ≥ c`). Admissible under every movement model.
///
/// ```
/// use pp_graph_search::{Heuristic, Octile};
/// assert!((Octile.distance2(1.0, 1.0) - 2f64.sqrt()).abs() < 1e-12);
/// assert!((Octile.distance3(1.0, 1.0, 1.0) - 3f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Octile;

/// `max(dx, dy (, dz))`: admissible under every movement model, weaker than octile.
///
/// ```
/// use pp_graph_search::{Chebyshev, Heuristic};
/// assert_eq!(Chebyshev.distance3(1.0, 5.0, 2.0), 5.0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Chebyshev;

/// Always 0: turns A* into Dijkstra.
///
/// ```
/// use pp_graph_search::{Heuristic, Zero};
/// assert_eq!(Zero.distance2(9.0, 9.0), 0.0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Zero;

const SQRT_3: f64 = pp_grid::SQRT_3;

impl Heuristic for Manhattan {
    const NAME: &'static str = "manhattan";
    #[inline]
    fn distance2(&self, dx: f64, dy: f64) -> f64 {
        dx + dy
    }
    #[inline]
    fn distance3(&self, dx: f64, dy: f64, dz: f64) -> f64 {
        dx + dy + dz
    }
    fn is_admissible2(&self, movement: Movement2) -> bool {
        movement.connectivity == Connectivity2::Four
    }
    fn is_admissible3(&self, movement: Movement3) -> bool {
        movement.connectivity == Connectivity3::Six
    }
}

impl Heuristic for Euclidean {
    const NAME: &'static str = "euclidean";
    #[inline]
    fn distance2(&self, dx: f64, dy: f64) -> f64 {
        (dx * dx + dy * dy).sqrt()
    }
    #[inline]
    fn distance3(&self, dx: f64, dy: f64, dz: f64) -> f64 {
        (dx * dx + dy * dy + dz * dz).sqrt()
    }
    fn is_admissible2(&self, _movement: Movement2) -> bool {
        true
    }
    fn is_admissible3(&self, _movement: Movement3) -> bool {
        true
    }
}

impl Heuristic for Octile {
    const NAME: &'static str = "octile";
    #[inline]
    fn distance2(&self, dx: f64, dy: f64) -> f64 {
        let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
        hi + (SQRT_2 - 1.0) * lo
    }
    #[inline]
    fn distance3(&self, dx: f64, dy: f64, dz: f64) -> f64 {
        let hi = dx.max(dy).max(dz);
        let lo = dx.min(dy).min(dz);
        let mid = dx + dy + dz - hi - lo;
        hi + (SQRT_2 - 1.0) * mid + (SQRT_3 - SQRT_2) * lo
    }
    fn is_admissible2(&self, _movement: Movement2) -> bool {
        true
    }
    fn is_admissible3(&self, _movement: Movement3) -> bool {
        true
    }
}

impl Heuristic for Chebyshev {
    const NAME: &'static str = "chebyshev";
    #[inline]
    fn distance2(&self, dx: f64, dy: f64) -> f64 {
        dx.max(dy)
    }
    #[inline]
    fn distance3(&self, dx: f64, dy: f64, dz: f64) -> f64 {
        dx.max(dy).max(dz)
    }
    fn is_admissible2(&self, _movement: Movement2) -> bool {
        true
    }
    fn is_admissible3(&self, _movement: Movement3) -> bool {
        true
    }
}

impl Heuristic for Zero {
    const NAME: &'static str = "zero";
    #[inline]
    fn distance2(&self, _dx: f64, _dy: f64) -> f64 {
        0.0
    }
    #[inline]
    fn distance3(&self, _dx: f64, _dy: f64, _dz: f64) -> f64 {
        0.0
    }
    fn is_admissible2(&self, _movement: Movement2) -> bool {
        true
    }
    fn is_admissible3(&self, _movement: Movement3) -> bool {
        true
    }
}

/// A per-node estimate of the remaining cost to the goal(s): what the searches call.
///
/// Contract: finite and ≥ 0. A* returns optimal paths when the estimate is consistent
/// (`h(u) ≤ c(u, v) + h(v)` for every edge, and `h = 0` at goals), which the grid heuristics
/// are under the movement models marked admissible in the [module table](self). Any
/// `Fn(usize) -> f64` is a `NodeHeuristic`.
///
/// ```
/// use pp_graph_search::NodeHeuristic;
/// let h = |node: usize| (10 - node.min(10)) as f64;
/// assert_eq!(h.estimate(7), 3.0);
/// ```
pub trait NodeHeuristic {
    /// Estimated cost from `node` to the nearest goal.
    fn estimate(&self, node: usize) -> f64;
}

impl<F: Fn(usize) -> f64> NodeHeuristic for F {
    #[inline]
    fn estimate(&self, node: usize) -> f64 {
        self(node)
    }
}

/// The distance-metric heuristic on a grid: `min_cost · min over targets of H(node, target)`.
///
/// With several goals it is the minimum over them (consistent when each one is).
///
/// ```
/// use pp_graph_search::{GridGraph2, GridHeuristic, NodeHeuristic, Octile};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::new(10, 10).unwrap();
/// let graph = GridGraph2::new(&grid, Movement2::EIGHT);
/// let goals = [Cell2::new(9, 0), Cell2::new(0, 2)];
/// let h = GridHeuristic::new(&graph, Octile, &goals);
/// assert_eq!(h.estimate(grid.index(Cell2::new(0, 0))), 2.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GridHeuristic<'a, G: crate::GridCoords, H: Heuristic> {
    graph: &'a G,
    metric: H,
    targets: &'a [G::Cell],
    scale: f64,
}

impl<'a, G: crate::GridCoords, H: Heuristic> GridHeuristic<'a, G, H> {
    /// The heuristic toward `targets`, scaled by the graph's smallest step-cost multiplier.
    #[must_use]
    pub fn new(graph: &'a G, metric: H, targets: &'a [G::Cell]) -> Self {
        GridHeuristic { graph, metric, targets, scale: graph.min_cost_multiplier() }
    }
}

impl<G: crate::GridCoords, H: Heuristic> NodeHeuristic for GridHeuristic<'_, G, H> {
    #[inline]
    fn estimate(&self, node: usize) -> f64 {
        let mut best = f64::INFINITY;
        for &t in self.targets {
            best = best.min(self.graph.distance(&self.metric, node, t));
        }
        if best.is_finite() { self.scale * best } else { 0.0 }
    }
}
