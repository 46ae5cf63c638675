//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong while rendering. Bad input is reported, never panicked on.
///
/// # Examples
/// ```
/// use pp_viz::{GridScene, VizError};
/// let err = GridScene::new(3, 2, vec![false; 5]).unwrap_err();
/// assert!(matches!(err, VizError::LengthMismatch { expected: 6, actual: 5, .. }));
/// assert_eq!(err.to_string(), "GridScene::blocked has length 5, expected 6");
/// ```
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// Reading or writing a file failed; `path` names the file.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file that could not be read or written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A per-cell (or per-item) vector does not have the length its owner requires.
    #[error("{what} has length {actual}, expected {expected}")]
    LengthMismatch {
        /// Which input was wrong, e.g. `"GridScene::blocked"`.
        what: &'static str,
        /// The required length.
        expected: usize,
        /// The length that was given.
        actual: usize,
    },
    /// A cell index (or other index) is outside its valid range `0..len`.
    #[error("{what}: index {index} out of range 0..{len}")]
    IndexOutOfRange {
        /// Which input held the index, e.g. `"Overlay::explored"`.
        what: &'static str,
        /// The offending index.
        index: u64,
        /// The exclusive upper bound.
        len: u64,
    },
    /// A coordinate, size or value is NaN or infinite where a finite number is required.
    #[error("{what} is not finite: {value}")]
    NonFinite {
        /// Which input held the value.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A size or parameter is outside its allowed range (zero-sized map, inverted bounds, ...).
    #[error("invalid {what}: {detail}")]
    InvalidInput {
        /// Which input was wrong.
        what: &'static str,
        /// What was wrong with it, naming the value.
        detail: String,
    },
    /// The image would exceed what the format can hold (GIF sides are at most 65535 pixels).
    #[error("image of {width}x{height} pixels is too large (limit {limit} per side)")]
    ImageTooLarge {
        /// Requested width in pixels.
        width: u64,
        /// Requested height in pixels.
        height: u64,
        /// Largest allowed side in pixels.
        limit: u64,
    },
    /// The GIF encoder reported an error.
    #[error("GIF encoding failed: {0}")]
    Gif(String),
    /// The PNG encoder reported an error.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// plotters reported an error while drawing a chart.
    #[error("plot drawing failed: {0}")]
    Plot(String),
    /// A file name given to the HTML writer is not a plain relative path inside the out dir.
    #[error("link {link:?} is not a relative path inside the output directory")]
    BadLink {
        /// The rejected file name.
        link: String,
    },
}

/// Shorthand for `Result<T, VizError>`.
///
/// # Examples
/// ```
/// fn side(scene: &pp_viz::GridScene) -> pp_viz::Result<u32> {
///     scene.validate()?;
///     Ok(scene.width.max(scene.height))
/// }
/// assert_eq!(side(&pp_viz::GridScene::from_ascii("...").unwrap()).unwrap(), 3);
/// ```
pub type Result<T> = std::result::Result<T, VizError>;

/// Wraps an I/O error with the file it happened on.
pub(crate) fn io_err(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> VizError + '_ {
    move |source| VizError::Io { path: path.to_path_buf(), source }
}

/// Writes bytes to `path`, reporting the path on failure.
pub(crate) fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(io_err(path))
}
