//! The graph traits every search is generic over, and a user-defined adjacency graph.
//!
//! Contract for implementors:
//! ```text
//! nodes are dense indices 0..n_nodes
//! every successor / predecessor index is < n_nodes
//! every edge cost is finite and >= 0 (searches assume it and do not re-check)
//! for_each_predecessor(v) lists exactly the pairs (u, c) with (v, c) in for_each_successor(u)
//! ```

use crate::SearchError;

/// A directed graph over dense node indices `0..n_nodes()` with non-negative edge costs.
///
/// ```
/// use pp_graph_search::{AdjacencyGraph, Graph};
/// let g = AdjacencyGraph::from_edges(3, &[(0, 1, 2.0), (1, 2, 0.5)]).unwrap();
/// let mut out = Vec::new();
/// g.for_each_successor(1, |v, c| out.push((v, c)));
/// assert_eq!(out, vec![(2, 0.5)]);
/// assert_eq!(g.n_nodes(), 3);
/// ```
pub trait Graph {
    /// Number of nodes; node indices are `0..n_nodes()`.
    fn n_nodes(&self) -> usize;

    /// Calls `f(successor, cost)` for every edge out of `node`. Costs must be finite and
    /// non-negative.
    fn for_each_successor(&self, node: usize, f: impl FnMut(usize, f64));

    /// Whether `node` is a usable node: in range and, for graphs over grids, a free cell.
    /// The best-first searches (Dijkstra, A*, weighted A*, greedy) return no path from a
    /// start that is not. Default: `node < n_nodes()`.
    fn is_valid_node(&self, node: usize) -> bool {
        node < self.n_nodes()
    }
}

/// A graph that can also enumerate the edges into a node, for backward and bidirectional
/// search.
///
/// ```
/// use pp_graph_search::{AdjacencyGraph, ReverseGraph};
/// let g = AdjacencyGraph::from_edges(3, &[(0, 2, 2.0), (1, 2, 0.5)]).unwrap();
/// let mut into = Vec::new();
/// g.for_each_predecessor(2, |u, c| into.push((u, c)));
/// assert_eq!(into, vec![(0, 2.0), (1, 0.5)]);
/// ```
pub trait ReverseGraph: Graph {
    /// Calls `f(predecessor, cost)` for every edge `predecessor → node`, with that edge's cost.
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64));
}

impl<G: Graph + ?Sized> Graph for &G {
    #[inline]
    fn n_nodes(&self) -> usize {
        (**self).n_nodes()
    }

    #[inline]
    fn for_each_successor(&self, node: usize, f: impl FnMut(usize, f64)) {
        (**self).for_each_successor(node, f);
    }

    #[inline]
    fn is_valid_node(&self, node: usize) -> bool {
        (**self).is_valid_node(node)
    }
}

impl<G: ReverseGraph + ?Sized> ReverseGraph for &G {
    #[inline]
    fn for_each_predecessor(&self, node: usize, f: impl FnMut(usize, f64)) {
        (**self).for_each_predecessor(node, f);
    }
}

/// A validated user-defined directed graph in compressed sparse row form (forward and
/// reverse adjacency), built with [`AdjacencyGraphBuilder`] or [`AdjacencyGraph::from_edges`].
///
/// Memory: 12 bytes per edge and 4 bytes per node in each direction.
///
/// ```
/// use pp_graph_search::{dijkstra, AdjacencyGraph, NoTrace, SearchState};
/// let g = AdjacencyGraph::from_edges(4, &[(0, 1, 1.0), (1, 3, 1.0), (0, 2, 0.5), (2, 3, 0.7)]).unwrap();
/// let (path, _) = dijkstra(&g, 0, &3, &mut SearchState::new(), &mut NoTrace);
/// let path = path.unwrap();
/// assert_eq!(path.nodes, vec![0, 2, 3]);
/// assert!((path.cost - 1.2).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AdjacencyGraph {
    out_offsets: Vec<u32>,
    out_edges: Vec<(u32, f64)>,
    in_offsets: Vec<u32>,
    in_edges: Vec<(u32, f64)>,
}

impl AdjacencyGraph {
    /// Builds a graph of `n_nodes` nodes from directed edges `(from, to, cost)`.
    ///
    /// # Errors
    /// [`SearchError::NodeOutOfRange`] for an endpoint `>= n_nodes`,
    /// [`SearchError::BadEdgeCost`] for a negative, infinite or NaN cost,
    /// [`SearchError::TooManyNodes`] past `u32::MAX - 1` nodes or edges.
    ///
    /// ```
    /// use pp_graph_search::{AdjacencyGraph, SearchError};
    /// assert!(AdjacencyGraph::from_edges(2, &[(0, 1, 1.0)]).is_ok());
    /// assert!(matches!(
    ///     AdjacencyGraph::from_edges(2, &[(0, 1, -1.0)]),
    ///     Err(SearchError::BadEdgeCost { from: 0, to: 1, .. })
    /// ));
    /// assert!(matches!(AdjacencyGraph::from_edges(2, &[(0, 5, 1.0)]), Err(SearchError::NodeOutOfRange { node: 5, .. })));
    /// ```
    pub fn from_edges(n_nodes: usize, edges: &[(usize, usize, f64)]) -> Result<Self, SearchError> {
        let mut b = AdjacencyGraphBuilder::new(n_nodes)?;
        for &(from, to, cost) in edges {
            b.add_edge(from, to, cost)?;
        }
        b.build()
    }

    /// Number of directed edges.
    ///
    /// ```
    /// let g = pp_graph_search::AdjacencyGraph::from_edges(2, &[(0, 1, 1.0), (1, 0, 1.0)]).unwrap();
    /// assert_eq!(g.n_edges(), 2);
    /// ```
    #[must_use]
    pub fn n_edges(&self) -> usize {
        self.out_edges.len()
    }
}

impl Graph for AdjacencyGraph {
    #[inline]
    fn n_nodes(&self) -> usize {
        self.out_offsets.len() - 1
    }

    #[inline]
    fn for_each_successor(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        let (a, b) = (self.out_offsets[node] as usize, self.out_offsets[node + 1] as usize);
        for &(v, c) in &self.out_edges[a..b] {
            f(v as usize, c);
        }
    }
}

impl ReverseGraph for AdjacencyGraph {
    #[inline]
    fn for_each_predecessor(&self, node: usize, mut f: impl FnMut(usize, f64)) {
        let (a, b) = (self.in_offsets[node] as usize, self.in_offsets[node + 1] as usize);
        for &(u, c) in &self.in_edges[a..b] {
            f(u as usize, c);
        }
    }
}

/// Collects validated edges for an [`AdjacencyGraph`]. Every edge is checked when added.
///
/// ```
/// use pp_graph_search::{AdjacencyGraphBuilder, Graph};
/// let mut b = AdjacencyGraphBuilder::new(3).unwrap();
/// b.add_edge(0, 1, 1.0).unwrap();
/// b.add_undirected_edge(1, 2, 2.5).unwrap();
/// assert!(b.add_edge(0, 1, f64::NAN).is_err());
/// let g = b.build().unwrap();
/// assert_eq!(g.n_edges(), 3);
/// assert_eq!(g.n_nodes(), 3);
/// ```
#[derive(Debug, Clone, Default)]
pub struct AdjacencyGraphBuilder {
    n_nodes: usize,
    edges: Vec<(u32, u32, f64)>,
}

impl AdjacencyGraphBuilder {
    /// A builder for a graph of `n_nodes` nodes and no edges yet.
    ///
    /// # Errors
    /// [`SearchError::TooManyNodes`] when `n_nodes > u32::MAX - 1`.
    ///
    /// ```
    /// assert!(pp_graph_search::AdjacencyGraphBuilder::new(10).is_ok());
    /// ```
    pub fn new(n_nodes: usize) -> Result<Self, SearchError> {
        crate::state::check_node_count(n_nodes)?;
        Ok(AdjacencyGraphBuilder { n_nodes, edges: Vec::new() })
    }

    /// Adds the directed edge `from → to`.
    ///
    /// # Errors
    /// [`SearchError::NodeOutOfRange`] or [`SearchError::BadEdgeCost`]; the edge is not added.
    pub fn add_edge(&mut self, from: usize, to: usize, cost: f64) -> Result<&mut Self, SearchError> {
        for (what, node) in [("edge source", from), ("edge target", to)] {
            if self.n_nodes <= node {
                return Err(SearchError::NodeOutOfRange { what, node, n_nodes: self.n_nodes });
            }
        }
        if !(cost.is_finite() && 0.0 <= cost) {
            return Err(SearchError::BadEdgeCost { from, to, cost });
        }
        if self.edges.len() + 1 >= u32::MAX as usize {
            return Err(SearchError::TooManyNodes { n_nodes: self.edges.len() + 1, limit: u32::MAX as usize - 1 });
        }
        // Normalise -0.0 so heap keys built from costs stay ordered.
        self.edges.push((from as u32, to as u32, cost + 0.0));
        Ok(self)
    }

    /// Adds `a → b` and `b → a` with the same cost.
    ///
    /// # Errors
    /// As [`AdjacencyGraphBuilder::add_edge`]; neither edge is added then.
    pub fn add_undirected_edge(&mut self, a: usize, b: usize, cost: f64) -> Result<&mut Self, SearchError> {
        self.add_edge(a, b, cost)?;
        self.add_edge(b, a, cost)
    }

    /// Builds the graph. Successors keep the order in which edges were added.
    ///
    /// # Errors
    /// None today (every edge was validated when added); kept fallible so limits can be
    /// added without breaking callers.
    pub fn build(self) -> Result<AdjacencyGraph, SearchError> {
        let n = self.n_nodes;
        let csr = |key: fn(&(u32, u32, f64)) -> (u32, u32)| {
            let mut offsets = vec![0u32; n + 1];
            for e in &self.edges {
                offsets[key(e).0 as usize + 1] += 1;
            }
            for i in 0..n {
                offsets[i + 1] += offsets[i];
            }
            let mut fill = offsets.clone();
            let mut out = vec![(0u32, 0.0f64); self.edges.len()];
            for e in &self.edges {
                let (k, other) = key(e);
                out[fill[k as usize] as usize] = (other, e.2);
                fill[k as usize] += 1;
            }
            (offsets, out)
        };
        let (out_offsets, out_edges) = csr(|e| (e.0, e.1));
        let (in_offsets, in_edges) = csr(|e| (e.1, e.0));
        Ok(AdjacencyGraph { out_offsets, out_edges, in_offsets, in_edges })
    }
}
