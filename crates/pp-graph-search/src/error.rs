//! The error type of this crate.

use pp_grid::GridError;

/// Everything that can be wrong with the input of a search.
///
/// "No path" is not an error: searches return `None` for it.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SearchError {
    /// The start or a goal cell is outside the grid or blocked (checked with pp-grid's `check_free`).
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A node index is not below the graph's node count.
    #[error("{what} node {node} is out of range for a graph of {n_nodes} nodes")]
    NodeOutOfRange {
        /// What the node was ("start", "goal", "edge source", "edge target").
        what: &'static str,
        /// The offending index.
        node: usize,
        /// The graph's node count.
        n_nodes: usize,
    },
    /// An edge cost is negative, infinite or NaN (costs must be finite and non-negative).
    #[error("edge {from} -> {to} has cost {cost}, expected a finite cost >= 0")]
    BadEdgeCost {
        /// Source node of the edge.
        from: usize,
        /// Target node of the edge.
        to: usize,
        /// The cost that was given.
        cost: f64,
    },
    /// A graph has more nodes than a search state can index (`u32::MAX - 1`).
    #[error("graph of {n_nodes} nodes exceeds the search state limit of {limit} nodes")]
    TooManyNodes {
        /// The node count asked for.
        n_nodes: usize,
        /// The largest supported node count.
        limit: usize,
    },
    /// The list of goals is empty.
    #[error("no goal given: at least one goal is required")]
    NoGoal,
    /// A numeric parameter is out of its documented range.
    #[error("parameter `{name}` = {value} is invalid: {expected}")]
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// An algorithm or heuristic name is not known.
    #[error("unknown {what} `{name}`, expected one of: {expected}")]
    UnknownName {
        /// What was being named ("algorithm" or "heuristic").
        what: &'static str,
        /// The name that was given.
        name: String,
        /// The accepted names, comma-separated.
        expected: String,
    },
}
