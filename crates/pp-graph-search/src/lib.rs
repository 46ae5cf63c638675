//! Graph and grid search: BFS, DFS, Dijkstra, A*, weighted A*, bidirectional A* and greedy
//! best-first, generic over a small [`Graph`] trait with dense node indices.
//!
//! - Graphs: [`GridGraph2`], [`GridGraph3`] (pp-grid grids under a movement model) and
//!   [`AdjacencyGraph`] (user edges, validated); or implement [`Graph`] yourself.
//! - State: one [`SearchState`] (16 bytes per node, O(1) reset) reused across queries.
//! - Goals: a node, a list of nodes or a predicate ([`Goal`]); the first one expanded wins.
//! - Heuristics: unit types ([`Manhattan`], [`Euclidean`], [`Octile`], [`Chebyshev`],
//!   [`Zero`]) turned into per-node estimates by [`GridHeuristic`] (min over goals).
//! - Observers: [`NoTrace`] (free) or [`RecordTrace`] (expansion order, for animation).
//! - The 2D grid fast path: [`grid_astar()`] / [`grid_dijkstra()`] on a prepared [`GridAstarMap`]
//!   (exact fixed-point costs, a bucket queue, 8 bytes of [`GridSearchState`] per cell); two
//!   to four times as fast as [`astar()`] on a [`GridGraph2`], and what [`search_grid2`] runs
//!   for A* and Dijkstra to one goal.
//! - One call for the command line: [`search_grid2`] / [`search_grid3`] with an [`Algorithm`].
//! - One shape for every grid planner: [`grid_plan`] (`grid_plan::astar(&grid, start, goal,
//!   &options)` → `Result<Option<GridRoute>, SearchError>`, the path as cells), BFS to JPS+ and
//!   Theta*. The pp-grid types the API names are re-exported ([`Grid2`], [`Cell2`], ...).
//! - Features: `visibility` (default) adds [`visibility_graph`] over pp-geometry's obstacles;
//!   without it the crate compiles neither parry crate nor kiddo.
//!
//! ```
//! use pp_graph_search::{search_grid2, Algorithm, GridSearchParams, NoTrace, SearchState};
//! use pp_grid::{Cell2, Grid2, Movement2};
//! let grid = Grid2::from_ascii("S...\n###.\nG...\n").unwrap();
//! let (path, stats) = search_grid2(&grid, Movement2::EIGHT, Cell2::new(0, 0), &[Cell2::new(0, 2)],
//!     Algorithm::Astar, &GridSearchParams::default(), &mut SearchState::new(), &mut NoTrace).unwrap();
//! let path = path.unwrap();
//! assert_eq!(path.cost, 8.0); // around the wall: diagonals may not cut its corner
//! assert_eq!(stats.path_nodes, 9);
//! ```

mod best_first;

pub mod algorithm;
pub mod astar;
pub mod bfs;
pub mod bidirectional_astar;
pub mod dfs;
pub mod dijkstra;
pub mod error;
pub mod goal;
pub mod graph;
pub mod greedy;
pub mod grid_graph;
pub mod grid_plan;
pub mod grid_search;
pub mod heuristic;
pub mod hybrid_astar;
pub mod nbs;
pub mod path;
pub mod state;
pub mod stats;
pub mod trace;
pub mod weighted_astar;

pub use algorithm::{Algorithm, HeuristicKind};
pub use astar::astar;
pub use bfs::bfs;
pub use bidirectional_astar::bidirectional_astar;
pub use dfs::dfs;
pub use dijkstra::dijkstra;
pub use error::SearchError;
pub use goal::{Goal, GoalFn};
pub use graph::{AdjacencyGraph, AdjacencyGraphBuilder, Graph, ReverseGraph};
pub use greedy::greedy;
pub use grid_graph::{GridCoords, GridGraph2, GridGraph3};
pub use grid_plan::{GridOptions, GridRoute, SearchGrid};
pub use grid_search::{GridSearchParams, search_grid2, search_grid3};
// The pp-grid types this crate's API takes and returns, so a user names them from here.
pub use heuristic::{Chebyshev, Euclidean, GridHeuristic, Heuristic, Manhattan, NodeHeuristic, Octile, Zero};
pub use hybrid_astar::{
    HybridAstar, HybridAstarConfig, HybridAstarError, HybridAstarPath, HybridAstarStats, hybrid_astar,
};
pub use nbs::{NbsState, nbs};
pub use path::NodePath;
pub use pp_grid::{Cell2, Cell3, Grid2, Grid3, GridError, Movement2, Movement3};
pub use state::SearchState;
pub use stats::SearchStats;
pub use trace::{NoTrace, RecordTrace, Trace};
pub use weighted_astar::{Weight, weighted_astar};

// Fast grid planners (JPS family, any-angle).
mod bucket_queue;
pub mod grid_astar;
pub mod jps;
pub use grid_astar::{GridAstarMap, GridSearchState, grid_astar, grid_dijkstra};
pub mod voxel_astar;
pub use voxel_astar::{VoxelAstarMap, VoxelSearchState, voxel_astar, voxel_dijkstra};
pub mod jps_block;
pub mod jps_plus;
pub use jps::jps;
pub use jps_block::{JpsBlockMap, jps_block};
pub use jps_plus::{JpsPlusMap, jps_plus};
pub mod jps2;
pub mod jps2_plus;
pub use jps2::jps2;
pub use jps2_plus::jps2_plus;
pub mod lazy_theta_star;
pub mod smoothing;
pub mod theta_star;
pub use lazy_theta_star::lazy_theta_star;
pub use smoothing::smooth_path;
pub use theta_star::theta_star;
#[cfg(feature = "visibility")]
pub mod visibility_graph;

// Incremental replanning, moving targets and many goals (issue 5).
pub mod dynamic;
pub mod multi_goal;
