//! The result of a successful search.

/// A path found by a search: node indices from the start to the goal reached, and its cost.
///
/// `nodes[0]` is the start and `nodes.last()` the goal that was reached; `cost` is the
/// sum of the edge costs along `nodes` as the search accumulated them.
///
/// ```
/// use pp_graph_search::NodePath;
/// let p = NodePath { nodes: vec![0, 1, 2], cost: 2.0 };
/// assert_eq!(p.len(), 3);
/// assert_eq!(p.goal(), Some(2));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NodePath {
    /// Node indices, start first, goal last.
    pub nodes: Vec<usize>,
    /// Total cost (sum of edge costs along `nodes`).
    pub cost: f64,
}

impl NodePath {
    /// Number of nodes (1 when start and goal coincide).
    ///
    /// ```
    /// assert_eq!(pp_graph_search::NodePath { nodes: vec![4], cost: 0.0 }.len(), 1);
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the path has no nodes (never the case for a path a search returns).
    ///
    /// ```
    /// assert!(pp_graph_search::NodePath::default().is_empty());
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The last node, the goal that was reached.
    ///
    /// ```
    /// assert_eq!(pp_graph_search::NodePath { nodes: vec![3, 9], cost: 1.0 }.goal(), Some(9));
    /// ```
    #[must_use]
    pub fn goal(&self) -> Option<usize> {
        self.nodes.last().copied()
    }
}
