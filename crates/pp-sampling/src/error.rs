//! The error type of this crate.

/// Bad input to a sampling planner. "No path found" is not an error: planners return `None` for it.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SamplingError {
    /// A coordinate of a state or of the bounds is NaN or infinite.
    #[error("{what} has a non-finite coordinate {value} at axis {axis}")]
    NonFinite {
        /// Which input it was ("start", "goal", "lower bound", "upper bound").
        what: &'static str,
        /// The axis (0-based) of the offending coordinate.
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// The space's bounds are empty on an axis (lower bound not below the upper bound).
    #[error("bounds are empty on axis {axis}: lower {lo} is not below upper {hi}")]
    EmptyBounds {
        /// The axis (0-based).
        axis: usize,
        /// The lower bound on that axis.
        lo: f64,
        /// The upper bound on that axis.
        hi: f64,
    },
    /// The start or the goal lies outside the space's bounds.
    #[error("{what} {state:?} is outside the bounds on axis {axis} ([{lo}, {hi}])")]
    OutOfBounds {
        /// Which state it was ("start" or "goal").
        what: &'static str,
        /// The offending state.
        state: Vec<f64>,
        /// The first axis on which it is out of bounds.
        axis: usize,
        /// The lower bound on that axis.
        lo: f64,
        /// The upper bound on that axis.
        hi: f64,
    },
    /// The start or the goal is in collision (the space says it is not a valid state).
    #[error("{what} {state:?} is in collision")]
    InCollision {
        /// Which state it was ("start" or "goal").
        what: &'static str,
        /// The offending state.
        state: Vec<f64>,
    },
    /// The steering step is zero, negative, not finite, or below 10⁻⁹ × the longest extent
    /// of the bounds.
    #[error("step must be positive, finite and at least 1e-9 x the longest extent of the bounds, got {0}")]
    InvalidStep(f64),
    /// The goal bias is outside [0, 1] or NaN.
    #[error("goal bias must lie in [0, 1], got {0}")]
    InvalidGoalBias(f64),
    /// The goal tolerance is negative or not finite.
    #[error("goal tolerance must be finite and non-negative, got {0}")]
    InvalidGoalTolerance(f64),
    /// Another numeric parameter is out of its documented range.
    #[error("parameter {name} = {value} is out of range: {expected}")]
    InvalidParameter {
        /// The config field's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the field must satisfy.
        expected: &'static str,
    },
    /// A path failed the re-check that every path gets before it is returned: a bug in the
    /// planner (or a space whose `is_valid` and `motion_valid` disagree), never returned as a path.
    #[error("{planner}: the path failed its final check at state or edge {index}: {reason}")]
    UncertifiedPath {
        /// The planner (or "shortcut").
        planner: &'static str,
        /// Index of the offending state, or of the edge's first state.
        index: usize,
        /// What was wrong.
        reason: &'static str,
    },
}
