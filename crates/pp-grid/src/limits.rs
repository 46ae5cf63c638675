//! Limits on what a grid, a file read or a file's contents may make this crate allocate.

use std::path::Path;

/// Limits checked before anything is allocated, so a corrupt or hostile file (a header
/// declaring billions of cells, a device such as `/dev/zero`, a scenario of millions of
/// rows) is refused with a typed error instead of exhausting memory.
///
/// ```
/// use pp_grid::{Grid2, GridError, GridLimits};
/// let limits = GridLimits { max_cells: 100, ..GridLimits::DEFAULT };
/// assert!(matches!(Grid2::with_limits(11, 10, limits), Err(GridError::TooLarge { .. })));
/// assert!(Grid2::with_limits(10, 10, limits).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridLimits {
    /// Largest number of cells (2D) or voxels (3D) a grid may have.
    /// Default: 2²⁷ = 134 217 728 (16 MiB of occupancy bits; the Moving AI `A1` voxel map
    /// has 89 M voxels).
    pub max_cells: u64,
    /// Largest file, in bytes, a reader loads into memory. Default: 2²⁸ = 256 MiB (the
    /// largest Moving AI file is 1.4 MB; a binary 8-bit PGM at `max_cells` is 128 MiB).
    /// Devices and sockets are refused whatever their size; pipes are read up to this cap.
    pub max_file_bytes: u64,
    /// Largest number of problems a scenario file (`.map.scen`, `.3dscen`) may hold.
    /// Default: 2²⁰ = 1 048 576 (the largest Moving AI scenario file has about 10 000).
    pub max_rows: u64,
}

impl GridLimits {
    /// The default limits (see each field).
    pub const DEFAULT: GridLimits = GridLimits { max_cells: 1 << 27, max_file_bytes: 1 << 28, max_rows: 1 << 20 };

    /// Checks a requested size against the limit.
    ///
    /// # Errors
    /// [`crate::GridError::ZeroSize`] when a dimension is zero and
    /// [`crate::GridError::TooLarge`] past the limit.
    ///
    /// ```
    /// use pp_grid::GridLimits;
    /// assert_eq!(GridLimits::DEFAULT.check(&[3, 4]), Ok(12));
    /// assert!(GridLimits::DEFAULT.check(&[0, 4]).is_err());
    /// ```
    pub fn check(&self, dims: &[u64]) -> Result<u64, crate::GridError> {
        if dims.contains(&0) {
            return Err(crate::GridError::ZeroSize { dims: dims.to_vec() });
        }
        let mut cells: u64 = 1;
        for &d in dims {
            cells = cells.saturating_mul(d);
        }
        if self.max_cells < cells {
            return Err(crate::GridError::TooLarge { cells, limit: self.max_cells });
        }
        Ok(cells)
    }

    /// [`GridLimits::check`] for a size read from a file: a size past the limit is a
    /// [`crate::GridError::LimitExceeded`] naming the file and line.
    ///
    /// # Errors
    /// [`crate::GridError::ZeroSize`] or [`crate::GridError::LimitExceeded`].
    ///
    /// ```
    /// use pp_grid::{GridError, GridLimits};
    /// let e = GridLimits::DEFAULT.check_in_file(&[100_000, 100_000], "big.map", 3).unwrap_err();
    /// assert!(matches!(e, GridError::LimitExceeded { line: 3, field: "max_cells", .. }));
    /// assert_eq!(
    ///     e.to_string(),
    ///     "big.map:3: a 100000×100000 grid has 10000000000 cells, above the limit of 134217728 (GridLimits::max_cells)"
    /// );
    /// ```
    pub fn check_in_file(&self, dims: &[u64], file: impl AsRef<Path>, line: usize) -> Result<u64, crate::GridError> {
        match self.check(dims) {
            Err(crate::GridError::TooLarge { cells, limit }) => {
                let shape: Vec<String> = dims.iter().map(u64::to_string).collect();
                Err(crate::GridError::LimitExceeded {
                    file: file.as_ref().to_path_buf(),
                    line,
                    what: format!("a {} grid has {cells} cells", shape.join("×")),
                    limit,
                    field: "max_cells",
                })
            }
            other => other,
        }
    }
}

impl Default for GridLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}
