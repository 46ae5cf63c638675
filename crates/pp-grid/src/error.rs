//! The error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong when building, reading or querying a grid.
///
/// Errors about files carry the file, the 1-based line and what was expected, so a user
/// can fix the input without reading this crate's source.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum GridError {
    /// A grid dimension is zero.
    #[error("grid dimensions must be positive, got {dims:?}")]
    ZeroSize {
        /// The dimensions that were asked for.
        dims: Vec<u64>,
    },
    /// The grid would hold more cells than the configured limit; nothing was allocated.
    #[error("grid of {cells} cells exceeds the limit of {limit} cells (GridLimits::max_cells)")]
    TooLarge {
        /// Cells asked for.
        cells: u64,
        /// The limit in force.
        limit: u64,
    },
    /// A size, count or length read from a file exceeds a [`crate::GridLimits`] field;
    /// nothing was allocated for it.
    #[error("{}{}: {what}, above the limit of {limit} (GridLimits::{field})", file.display(), at_line(*line))]
    LimitExceeded {
        /// The file.
        file: PathBuf,
        /// 1-based line of the value; 0 for the file's length.
        line: usize,
        /// What was asked for, with its value (for example "a 512×512×500 grid has 131072000 cells").
        what: String,
        /// The limit in force.
        limit: u64,
        /// The [`crate::GridLimits`] field that holds the limit.
        field: &'static str,
    },
    /// A cell lies outside the grid.
    #[error("{what} {cell:?} is outside the grid of size {dims:?}")]
    OutOfBounds {
        /// What the cell was (for example "start" or "goal").
        what: &'static str,
        /// The offending coordinates.
        cell: Vec<i64>,
        /// The grid's dimensions.
        dims: Vec<u64>,
    },
    /// A cell that must be free is blocked.
    #[error("{what} {cell:?} is blocked")]
    Blocked {
        /// What the cell was (for example "start" or "goal").
        what: &'static str,
        /// The offending coordinates.
        cell: Vec<i64>,
    },
    /// A traversal cost outside 1..=255 was given.
    #[error("traversal cost {cost} is not in 1..=255")]
    BadCost {
        /// The cost that was given.
        cost: f64,
    },
    /// A parameter (radius, resolution, gain...) is out of its documented range.
    #[error("parameter `{name}` = {value} is invalid: {expected}")]
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// A file is malformed.
    #[error("{}:{line}: {message}", file.display())]
    Parse {
        /// The file (or a pseudo name such as `<ascii>` for in-memory text).
        file: PathBuf,
        /// 1-based line number; 0 when the problem is not tied to a line.
        line: usize,
        /// What was found and what was expected.
        message: String,
    },
    /// A scenario row does not fit its map (dimensions differ, start or goal outside).
    #[error("{}:{line}: {what}: {message}", file.display())]
    ScenarioMismatch {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the row in the scenario file.
        line: usize,
        /// Which check failed: "dimensions", "start" or "goal".
        what: &'static str,
        /// The values that disagree.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
}

/// `:N` for a 1-based line, nothing for 0 (a problem of the whole file).
fn at_line(line: usize) -> String {
    if line == 0 { String::new() } else { format!(":{line}") }
}

impl GridError {
    /// Builds a [`GridError::Parse`].
    ///
    /// ```
    /// use pp_grid::GridError;
    /// let e = GridError::parse("a.map", 3, "expected `map`");
    /// assert_eq!(e.to_string(), "a.map:3: expected `map`");
    /// ```
    pub fn parse(file: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        GridError::Parse { file: file.into(), line, message: message.into() }
    }

    /// Builds a [`GridError::Io`] from an I/O error.
    ///
    /// ```
    /// use pp_grid::GridError;
    /// let e = GridError::io("x.map", &std::io::Error::other("boom"));
    /// assert_eq!(e.to_string(), "x.map: boom");
    /// ```
    pub fn io(file: impl Into<PathBuf>, error: &std::io::Error) -> Self {
        GridError::Io { file: file.into(), message: error.to_string() }
    }
}
