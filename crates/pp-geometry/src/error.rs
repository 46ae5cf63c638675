//! The error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong when building a world, an arm or reading a mesh file.
///
/// Each variant names the offending value and, for obstacles, the obstacle's index in
/// insertion order (rects, circles and polygons share one counter), so a user can fix the input.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum GeometryError {
    /// A coordinate, radius or length is NaN or infinite.
    #[error("{what} is not finite: {value}")]
    NonFinite {
        /// What the value was, e.g. "obstacle 3 vertex 1 x".
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A radius (obstacle, robot or link) is negative.
    #[error("{what} must be >= 0, got {value}")]
    NegativeRadius {
        /// What the radius belonged to, e.g. "obstacle 2 (circle)".
        what: String,
        /// The offending value.
        value: f64,
    },
    /// The bounds are empty: some `min >= max`.
    #[error("bounds must have min < max on every axis, got {bounds:?}")]
    EmptyBounds {
        /// The bounds as given (`[xmin, ymin, xmax, ymax]` or six numbers in 3D).
        bounds: Vec<f64>,
    },
    /// An axis-aligned rectangle or box has `min > max` on some axis.
    #[error("obstacle {index}: box min {min:?} exceeds max {max:?}")]
    InvertedBox {
        /// Obstacle index.
        index: usize,
        /// The min corner as given.
        min: Vec<f64>,
        /// The max corner as given.
        max: Vec<f64>,
    },
    /// A polygon has fewer than three vertices, a zero-length edge or zero area.
    #[error("obstacle {index}: degenerate polygon ({reason})")]
    DegeneratePolygon {
        /// Obstacle index.
        index: usize,
        /// What is degenerate.
        reason: String,
    },
    /// Two edges of a polygon intersect (the polygon is not simple).
    #[error("obstacle {index}: polygon edges {edge_a} and {edge_b} intersect")]
    SelfIntersectingPolygon {
        /// Obstacle index.
        index: usize,
        /// First edge (edge i joins vertex i and i + 1).
        edge_a: usize,
        /// Second edge.
        edge_b: usize,
    },
    /// A coordinate, span or count is beyond the range this crate supports (see
    /// `world2::MAX_COORDINATE`, `world2::MAX_POLYGON_VERTICES`).
    #[error("{what} is {}, beyond the limit of {}", short(*value), short(*limit))]
    OutOfRange {
        /// What the value was, e.g. "bounds span x" or "obstacle 3 (polygon) vertex count".
        what: String,
        /// The offending value.
        value: f64,
        /// The limit it exceeds (in magnitude).
        limit: f64,
    },
    /// A planar arm parameter is invalid (no links, negative length, lo > hi, wrong count).
    #[error("arm: {reason}")]
    InvalidArm {
        /// What is wrong, with the value.
        reason: String,
    },
    /// A parameter such as a resolution or an iteration count is out of range.
    #[error("{what} must be {expected}, got {value}")]
    InvalidParameter {
        /// Parameter name.
        what: &'static str,
        /// The accepted range.
        expected: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A query's start or goal is not a valid robot position (outside the bounds, in collision, or NaN).
    #[error("{what} {point:?} is not a valid position for a robot of radius {radius}: {reason}")]
    InvalidEndpoint {
        /// "start" or "goal".
        what: &'static str,
        /// The point as given.
        point: Vec<f64>,
        /// The robot radius used.
        radius: f64,
        /// "outside the bounds", "collides with obstacle N" or "not finite".
        reason: String,
    },
    /// A file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error text.
        message: String,
    },
    /// A file is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
}

/// A number for a message: integers up to 1e15 in full, anything else as `{:e}` (so 1e308
/// is not printed with 309 digits).
fn short(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{x}") } else { format!("{x:e}") }
}

/// Checks that `value` is finite, naming it in the error.
pub(crate) fn finite(what: impl FnOnce() -> String, value: f64) -> Result<f64, GeometryError> {
    if value.is_finite() { Ok(value) } else { Err(GeometryError::NonFinite { what: what(), value }) }
}

/// Checks that `value` is finite and at most `crate::world2::MAX_COORDINATE` in magnitude.
pub(crate) fn coordinate(what: impl Fn() -> String, value: f64) -> Result<f64, GeometryError> {
    finite(&what, value)?;
    let limit = crate::world2::MAX_COORDINATE;
    if limit < value.abs() {
        return Err(GeometryError::OutOfRange { what: what(), value, limit });
    }
    Ok(value)
}
