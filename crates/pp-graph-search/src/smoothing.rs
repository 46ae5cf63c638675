//! Path smoothing by line of sight: shortcut a grid path (from Dijkstra, A*, JPS, ...)
//! into a polyline of fewer corners.
//!
//! ```text
//! out = [n0]; anchor = n0
//! for k = 1 .. len−2:  if ¬line_of_sight(anchor, n[k+1]):  out.push(n[k]); anchor = n[k]
//! out.push(n[last])
//! ```
//! Greedy string pulling ("post-smoothing" in the Theta* papers): each output segment
//! replaces a run of the input whose end is visible from its start, so by the triangle
//! inequality the result is never longer than the input.

use crate::jps::check_grid;
use crate::theta_star::{polyline_length, sight};
use crate::{NodePath, SearchError};
use pp_grid::Grid2;

/// Shortens a path on `grid` by line of sight: drops every node that the previous kept
/// node can see past ([`pp_grid::los::line_of_sight`], the supercover rule).
///
/// Computes a [`NodePath`] whose nodes are a subsequence of `path.nodes` (first and last kept)
/// and whose cost is the Euclidean length of the polyline through their cell centres. When
/// every consecutive pair of the input is in line of sight (true of every 8-connected grid
/// path without corner cutting), every consecutive pair of the output is too, and the
/// output is no longer than the input.
///
/// Input contract: node indices of `grid` (row-major), a grid without per-cell costs (the
/// result is measured in Euclidean length only, so a cost layer is refused rather than
/// ignored). An empty path is returned unchanged.
///
/// # Complexity
/// O(n · L) for n nodes and line-of-sight tests of length at most L.
///
/// # Errors
/// [`SearchError::NodeOutOfRange`] for a node index `>= grid.n_cells()`;
/// [`SearchError::BadParameter`] when the grid has a cost layer.
///
/// # Examples
/// ```
/// use pp_graph_search::{astar, smooth_path, GridGraph2, GridHeuristic, NoTrace, Octile, SearchState};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// ........
/// ........
/// ........
/// ").unwrap();
/// let graph = GridGraph2::new(&grid, Movement2::EIGHT);
/// let goal = Cell2::new(7, 2);
/// let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&goal));
/// let (path, _) = astar(&graph, 0, &grid.index(goal), &h, &mut SearchState::new(), &mut NoTrace);
/// let path = path.unwrap();
/// let smooth = smooth_path(&grid, &path).unwrap();
/// assert_eq!(smooth.nodes, vec![0, grid.index(goal)]);
/// assert!((smooth.cost - 53f64.sqrt()).abs() < 1e-12);
/// assert!(smooth.cost < path.cost);
/// ```
pub fn smooth_path(grid: &Grid2, path: &NodePath) -> Result<NodePath, SearchError> {
    check_grid(grid)?;
    let n_cells = grid.n_cells();
    if let Some(&node) = path.nodes.iter().find(|&&n| n_cells <= n) {
        return Err(SearchError::NodeOutOfRange { what: "path", node, n_nodes: n_cells });
    }
    let nodes = &path.nodes;
    let Some((&first, &last)) = nodes.first().zip(nodes.last()) else { return Ok(path.clone()) };
    let mut out = vec![first];
    let mut anchor = first;
    for k in 1..nodes.len().saturating_sub(1) {
        if !sight(grid, anchor, nodes[k + 1]) {
            out.push(nodes[k]);
            anchor = nodes[k];
        }
    }
    if 1 < nodes.len() {
        out.push(last);
    }
    let cost = polyline_length(grid.width() as usize, &out);
    Ok(NodePath { nodes: out, cost })
}
