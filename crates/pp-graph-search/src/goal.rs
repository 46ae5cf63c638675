//! Goal tests: one node, a set of nodes, or a predicate. A search stops at the first goal
//! it expands, whichever that is.

/// Which nodes end a search. Implemented by `usize` (one node), `[usize]` / `Vec<usize>`
/// (any node of the list) and [`GoalFn`] (a predicate).
///
/// ```
/// use pp_graph_search::{Goal, GoalFn};
/// assert!(7usize.is_goal(7) && !7usize.is_goal(8));
/// assert!([3usize, 9][..].is_goal(9));
/// assert!(GoalFn(|n: usize| n % 2 == 0).is_goal(4));
/// ```
pub trait Goal {
    /// Whether `node` is a goal.
    fn is_goal(&self, node: usize) -> bool;
}

impl Goal for usize {
    #[inline]
    fn is_goal(&self, node: usize) -> bool {
        *self == node
    }
}

/// A linear scan: fine for a handful of goals; for many, use a [`GoalFn`] over a bit set.
impl Goal for [usize] {
    #[inline]
    fn is_goal(&self, node: usize) -> bool {
        self.contains(&node)
    }
}

impl Goal for Vec<usize> {
    #[inline]
    fn is_goal(&self, node: usize) -> bool {
        self.contains(&node)
    }
}

impl<G: Goal + ?Sized> Goal for &G {
    #[inline]
    fn is_goal(&self, node: usize) -> bool {
        (**self).is_goal(node)
    }
}

/// A goal given by a predicate over node indices.
///
/// ```
/// use pp_graph_search::{bfs, AdjacencyGraph, GoalFn, NoTrace, SearchState};
/// let g = AdjacencyGraph::from_edges(4, &[(0, 1, 1.0), (1, 2, 1.0), (2, 3, 1.0)]).unwrap();
/// let (path, _) = bfs(&g, 0, &GoalFn(|n: usize| 2 <= n), &mut SearchState::new(), &mut NoTrace);
/// assert_eq!(path.unwrap().nodes, vec![0, 1, 2]);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GoalFn<F>(pub F);

impl<F: Fn(usize) -> bool> Goal for GoalFn<F> {
    #[inline]
    fn is_goal(&self, node: usize) -> bool {
        (self.0)(node)
    }
}
