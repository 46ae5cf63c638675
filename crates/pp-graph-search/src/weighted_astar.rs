//! Weighted A*.

use crate::best_first::{Priority, best_first};
use crate::{Goal, Graph, NodeHeuristic, NodePath, SearchError, SearchState, SearchStats, Trace};

/// A heuristic weight `w ≥ 1` (finite), validated once.
///
/// ```
/// use pp_graph_search::Weight;
/// assert_eq!(Weight::new(1.5).unwrap().get(), 1.5);
/// assert!(Weight::new(0.9).is_err());
/// assert!(Weight::new(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Weight(f64);

impl Weight {
    /// Validates `w`.
    ///
    /// # Errors
    /// [`SearchError::BadParameter`] named `weight` unless `1 ≤ w < ∞`.
    pub fn new(w: f64) -> Result<Self, SearchError> {
        if w.is_finite() && 1.0 <= w {
            Ok(Weight(w))
        } else {
            Err(SearchError::BadParameter { name: "weight", value: w, expected: "a finite number >= 1" })
        }
    }

    /// The value.
    #[must_use]
    pub fn get(self) -> f64 {
        self.0
    }
}

impl Default for Weight {
    /// 1.5.
    fn default() -> Self {
        Weight(1.5)
    }
}

struct Weighted<'h, H: ?Sized>(&'h H, f64);

impl<H: NodeHeuristic + ?Sized> Priority for Weighted<'_, H> {
    #[inline]
    fn priority(&self, node: usize, g: f64) -> f64 {
        g + self.1 * self.0.estimate(node)
    }
}

/// Weighted A* (Pohl 1970): A* with `f = g + w·h`, `w ≥ 1`. With a consistent heuristic
/// the returned cost is at most `w` times the optimal cost, even without reopening closed
/// nodes (Likhachev, Gordon and Thrun 2003); usually with far fewer expansions.
///
/// Input contract as [`crate::astar()`]. `w = 1` is A*.
///
/// # Complexity
/// O((V + E) log V) worst case.
///
/// # Panics
/// If `start >= graph.n_nodes()` or the graph yields an index out of range.
///
/// # Examples
/// ```
/// use pp_graph_search::{weighted_astar, dijkstra, GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, Weight};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ......
/// .####.
/// ......
/// ").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let goal = Cell2::new(5, 2);
/// let h = GridHeuristic::new(&g, Octile, std::slice::from_ref(&goal));
/// let mut s = SearchState::new();
/// let w = Weight::new(2.0).unwrap();
/// let (p, _) = weighted_astar(&g, 0, &grid.index(goal), &h, w, &mut s, &mut NoTrace);
/// let (best, _) = dijkstra(&g, 0, &grid.index(goal), &mut s, &mut NoTrace);
/// assert!(p.unwrap().cost <= 2.0 * best.unwrap().cost + 1e-9);
/// ```
pub fn weighted_astar<G, Q, H, T>(
    graph: &G,
    start: usize,
    goal: &Q,
    heuristic: &H,
    weight: Weight,
    state: &mut SearchState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: Graph + ?Sized,
    Q: Goal + ?Sized,
    H: NodeHeuristic + ?Sized,
    T: Trace,
{
    best_first(graph, start, goal, &Weighted(heuristic, weight.0), state, trace)
}
