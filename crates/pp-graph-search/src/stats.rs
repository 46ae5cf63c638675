//! Counters every search reports.

/// What a search did, for comparison tables.
///
/// ```
/// let s = pp_graph_search::SearchStats::default();
/// assert_eq!((s.expanded, s.generated, s.max_open, s.path_nodes), (0, 0, 0, 0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SearchStats {
    /// Nodes expanded (removed from the open list and their successors enumerated; the goal
    /// counts when it is removed). Equals the length of a [`crate::RecordTrace`]'s expansions.
    pub expanded: usize,
    /// Nodes generated: insertions into the open list, counting re-insertions after a
    /// cheaper path was found (the start counts once).
    pub generated: usize,
    /// Largest number of nodes open at once (distinct nodes, not heap entries).
    pub max_open: usize,
    /// Nodes in the returned path (0 when no path was found).
    pub path_nodes: usize,
}
