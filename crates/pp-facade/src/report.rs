//! The uniform result of running any planner on any scenario.

use std::collections::BTreeMap;

/// What one planner did on one query: the columns of every comparison table, plus what is
/// needed to draw and animate the run.
///
/// ```
/// let r = pp_facade::Report::default();
/// assert!(!r.solved && r.path.is_empty() && r.path_length == 0.0);
/// ```
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Report {
    /// The planner's registered name (`astar`, `rrt-connect`, ...).
    pub algorithm: String,
    /// Index of the query in the scenario.
    pub query: usize,
    /// Whether a path was found (for reactive planners: whether the goal was reached).
    pub solved: bool,
    /// The path, in the frame [`Report::frame`] says: cells `[x, y]` for grid planners
    /// (each consecutive pair one move, or a straight line-of-sight segment for any-angle
    /// planners), points otherwise.
    pub path: Vec<Vec<f64>>,
    /// What the coordinates of `path` and of the exploration are.
    pub frame: PathFrame,
    /// Cost of the path: its length in cells times cell costs on grids, its Euclidean
    /// length in continuous spaces. 0 when unsolved.
    pub path_length: f64,
    /// The path in metres, `[x, y]` in the map's world frame, for grid scenarios whose map
    /// has a resolution and origin (ROS maps, or any map given them); `None` otherwise.
    /// Each cell of `path` becomes its centre (`RosMapInfo::cell_to_world`), each point of
    /// a planner moving in the grid's plane `RosMapInfo::point_to_world` of it.
    pub path_m: Option<Vec<[f64; 2]>>,
    /// Length of the path in metres: its geometric length (segment by segment, centre to
    /// centre) times the resolution, when `path_m` is given; `None` otherwise or when
    /// unsolved. On a map with uniform costs it equals `path_length × resolution`; on a
    /// map with costs (a cost gradient, `scale` ROS maps) `path_length` stays the cost and
    /// this the distance travelled.
    pub length_m: Option<f64>,
    /// Nodes explored: grid cells expanded, or samples drawn by sampling planners, or
    /// steps taken by reactive planners.
    pub nodes_explored: usize,
    /// Nodes in the returned path.
    pub nodes_in_path: usize,
    /// Wall time of the planning call, microseconds.
    pub time_us: f64,
    /// The planner's own counters (generated, max_open, collision_checks, tree_size, ...).
    pub stats: BTreeMap<String, f64>,
    /// What the planner explored, in order, for pictures and animations (empty unless
    /// recording was asked for).
    #[serde(skip)]
    pub exploration: Exploration,
}

/// The order in which a planner explored, for drawing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exploration {
    /// Grid cell indices in expansion order (forward and backward searches interleaved as
    /// they happened).
    pub expanded: Vec<u32>,
    /// Tree edges of sampling planners, in insertion order.
    pub tree: Vec<([f64; 2], [f64; 2])>,
    /// The trajectory of reactive planners, one point per step.
    pub trajectory: Vec<[f64; 2]>,
    /// Force vectors `(position, force)` sampled over the world (potential fields).
    pub arrows: Vec<([f64; 2], [f64; 2])>,
    /// Best solution cost after each improvement (iteration, microseconds since the start,
    /// cost), for the convergence plots of the optimising sampling planners.
    pub cost_history: Vec<pp_sampling::CostPoint>,
}

/// The coordinates of a [`Report`]'s path.
///
/// ```
/// assert_eq!(pp_facade::PathFrame::default(), pp_facade::PathFrame::Cells);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathFrame {
    /// Integer grid cells `[x, y]`; the centre of a cell is `(x + 0.5, y + 0.5)`.
    #[default]
    Cells,
    /// Points of the plane. On a grid scenario, cell `(x, y)` covers `[x, x+1] × [y, y+1]`.
    Points,
}
