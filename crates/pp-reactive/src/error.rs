//! The error type of this crate.

use pp_grid::GridError;

/// Bad input to a reactive planner. Failing to reach the goal is not an error: it is an
/// [`Outcome`](crate::Outcome) of the run.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ReactiveError {
    /// A coordinate of the start, the goal, a waypoint or a moving obstacle is NaN or infinite.
    #[error("{what} has a non-finite coordinate: {value}")]
    NonFinite {
        /// Which input it was ("start", "goal", "waypoint 3", "moving obstacle 1 velocity").
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A gain, radius, step, tolerance, resolution or count is out of its documented range
    /// (zero or negative gains, radii and steps; NaN anywhere).
    #[error("parameter {name} = {value} is out of range: {expected}")]
    InvalidParameter {
        /// The parameter's name (the config field or argument name).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the parameter must satisfy.
        expected: &'static str,
    },
    /// The start or the goal is in collision for the robot: inside or touching an obstacle
    /// (distance to it at most the robot radius), or outside the world's bounds.
    #[error("{what} {point:?} is in collision for a robot of radius {radius} (clearance {clearance})")]
    InCollision {
        /// Which point it was ("start" or "goal").
        what: &'static str,
        /// The offending point (cell coordinates `[x, y]` on a grid).
        point: [f64; 2],
        /// The robot radius used.
        radius: f64,
        /// Distance from the point to the nearest obstacle minus the robot radius (`≤ 0`), or
        /// `NaN` when the point is outside the bounds.
        clearance: f64,
    },
    /// A navigation function would be computed over more cells than its
    /// `NavigationConfig::max_cells` (a world too large for its resolution, or a grid too large).
    #[error(
        "the navigation function would cover {cells} cells, more than max_cells = {limit} (NavigationConfig::max_cells): coarsen the resolution or raise the limit"
    )]
    TooManyCells {
        /// Cells the lattice or grid has.
        cells: u64,
        /// The limit.
        limit: u64,
    },
    /// A global path for the local planner has no waypoint.
    #[error("the global path has no waypoint")]
    EmptyPath,
    /// A grid query failed (start or goal cell outside the grid, rasterisation too large).
    #[error(transparent)]
    Grid(#[from] GridError),
}
